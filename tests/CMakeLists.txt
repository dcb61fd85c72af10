# Tests mirror src/: tests/<module>/<file>_test.cpp.  Labels: "fast" (the default run and
# the sanitizer run), "slow" (validations, excluded from the default run: ctest -L slow),
# "statistical" (in the default run but not the sanitizer run: a statistical or numerical
# property checked over 10^4-10^6 repeats of code that "fast" tests run too; under the
# sanitizers they took half the run's time). A test executable names its statistical tests
# with REPEATED "Suite.Test:Suite.*".
find_package(GTest REQUIRED)
include(GoogleTest)

# GoogleTest and Eigen parsed once for every test executable (build time).
# (Every test is built with OpenMP so that all share the header's compile flags.)
find_package(OpenMP REQUIRED)
# In the sanitizer build the test code itself is instrumented but not optimised (the libraries
# it calls keep -O1): half the sanitizer build's compile time was the tests' own objects.
if(CMAKE_BUILD_TYPE STREQUAL "Sanitize")
  add_compile_options(-O0)
endif()
add_library(shallowbox_test_pch OBJECT test_pch.cpp)
target_link_libraries(shallowbox_test_pch PRIVATE GTest::gtest Eigen3::Eigen OpenMP::OpenMP_CXX shallowbox_warnings)
target_precompile_headers(shallowbox_test_pch PRIVATE <gtest/gtest.h> <Eigen/Dense> <cmath> <string> <vector>)

function(shallowbox_test name)
  cmake_parse_arguments(T "" "LABEL;REPEATED" "SOURCES;LIBS" ${ARGN})
  if(NOT T_LABEL)
    set(T_LABEL fast)
  endif()
  add_executable(${name} ${T_SOURCES})
  if(T_LABEL STREQUAL "slow" AND CMAKE_BUILD_TYPE STREQUAL "Sanitize")
    set_target_properties(${name} PROPERTIES EXCLUDE_FROM_ALL ON)  # the sanitizer run is -L fast
  endif()
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest_main OpenMP::OpenMP_CXX shallowbox_warnings)
  target_precompile_headers(${name} REUSE_FROM shallowbox_test_pch)
  if(T_REPEATED)
    gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST TEST_FILTER "-${T_REPEATED}" TEST_LIST ${name}_other
                         PROPERTIES LABELS ${T_LABEL})
    gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST TEST_FILTER "${T_REPEATED}" TEST_LIST ${name}_repeated
                         PROPERTIES LABELS statistical)
  else()
    gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST PROPERTIES LABELS ${T_LABEL})
  endif()
endfunction()

add_subdirectory(core)
add_subdirectory(maps)
add_subdirectory(edmd)
add_subdirectory(analysis)
add_subdirectory(lattice)
add_subdirectory(runs)
add_subdirectory(calibration)
add_subdirectory(tools)
add_subdirectory(fuzz)
add_subdirectory(notebooks)
if(TARGET shallowbox_python)
  add_subdirectory(python)
endif()
