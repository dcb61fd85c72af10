# One target per module, in dependency order (a module links only the ones above it).
add_subdirectory(core)
add_subdirectory(maps)
# lattice, edmd, analysis, calibration: added by their issues (#4-#7).
