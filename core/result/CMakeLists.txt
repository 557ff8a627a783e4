# SPDX-License-Identifier: MIT
sketchmo_add_library(sketchmo_result)
