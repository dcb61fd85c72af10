# One target per module, in dependency order (a module links only the ones above it).
add_subdirectory(core)
add_subdirectory(maps)
add_subdirectory(edmd)
add_subdirectory(lattice)
add_subdirectory(analysis)
add_subdirectory(runs)
add_subdirectory(calibration)
