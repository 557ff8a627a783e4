# SPDX-License-Identifier: MIT
# Each module lives in its own folder with its own CMakeLists.txt; adding a folder adds the module.
sketchmo_add_modules()
