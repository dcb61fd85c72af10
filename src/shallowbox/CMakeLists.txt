# One target per module, in dependency order (a module links only the ones above it).
add_subdirectory(core)
add_subdirectory(maps)
add_subdirectory(edmd)  # engine core only so far (issue 4)
# lattice, analysis, calibration: added by their issues (#5-#7).
