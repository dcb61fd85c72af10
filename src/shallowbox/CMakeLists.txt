# The libraries are linked into the Python module too (a shared object, src/python): there they
# are position-independent code, without semantic interposition so that calls within a library
# still inline as before.
if(SHALLOWBOX_PYTHON AND NOT CMAKE_BUILD_TYPE STREQUAL "Sanitize")
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
  add_compile_options(-fno-semantic-interposition)
endif()
# One target per module, in dependency order (a module links only the ones above it).
add_subdirectory(core)
add_subdirectory(maps)
add_subdirectory(edmd)
add_subdirectory(lattice)
add_subdirectory(analysis)
add_subdirectory(runs)
add_subdirectory(calibration)
