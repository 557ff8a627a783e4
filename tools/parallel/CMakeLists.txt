# SPDX-License-Identifier: MIT
# ParallelFor, shared by the bundle builder and the feature selection.
sketchmo_add_library(sketchmo_parallel PUBLIC Threads::Threads)
