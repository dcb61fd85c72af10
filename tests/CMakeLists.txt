# Tests mirror src/: tests/<module>/<file>_test.cpp.  Labels: "fast" (the default run and
# the sanitizer run), "slow" (validations, excluded from the default run: ctest -L slow).
find_package(GTest REQUIRED)
include(GoogleTest)

function(shallowbox_test name)
  cmake_parse_arguments(T "" "LABEL" "SOURCES;LIBS" ${ARGN})
  if(NOT T_LABEL)
    set(T_LABEL fast)
  endif()
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest_main shallowbox_warnings)
  gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST PROPERTIES LABELS ${T_LABEL})
endfunction()

add_subdirectory(core)
add_subdirectory(maps)
add_subdirectory(edmd)
add_subdirectory(analysis)
add_subdirectory(lattice)
add_subdirectory(calibration)
add_subdirectory(tools)
add_subdirectory(notebooks)
