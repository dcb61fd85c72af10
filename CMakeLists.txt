cmake_minimum_required(VERSION 3.25)
project(shallowbox VERSION 0.1.0 LANGUAGES C CXX  # C: FindHDF5 probes with it
        DESCRIPTION "Vibrated shallow granular mixtures: impact maps, lattice model, event-driven simulator")

# Release by default; "Sanitize" = AddressSanitizer + UndefinedBehaviorSanitizer with
# internal assertions on (tools/bootstrap.sh test runs the fast tests in it).
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

set(CMAKE_CXX_FLAGS_SANITIZE
    "-O1 -g1 -fno-omit-frame-pointer -fsanitize=address,undefined -fno-sanitize-recover=undefined"
    CACHE STRING "Flags of the Sanitize build type" FORCE)
set(CMAKE_EXE_LINKER_FLAGS_SANITIZE "-fsanitize=address,undefined" CACHE STRING "" FORCE)
set(CMAKE_SHARED_LINKER_FLAGS_SANITIZE "-fsanitize=address,undefined" CACHE STRING "" FORCE)
# Build time (CI has 2 cores): the sanitizer build compiles each library as unity batches of
# up to four sources, so the headers (Eigen, GSL, SUNDIALS, toml++) are parsed and their
# templates instantiated once per batch rather than once per file.  Release keeps one object
# per source: its optimised code and the measured speeds in docs/PERFORMANCE.md stay as they were.
if(CMAKE_BUILD_TYPE STREQUAL "Sanitize")
  set(CMAKE_UNITY_BUILD ON)
  set(CMAKE_UNITY_BUILD_BATCH_SIZE 4)
endif()

option(SHALLOWBOX_WERROR "Treat warnings as errors" ON)
add_library(shallowbox_warnings INTERFACE)
target_compile_options(shallowbox_warnings INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion -Wnon-virtual-dtor
  -Wold-style-cast -Woverloaded-virtual -Wnull-dereference -Wdouble-promotion
  $<$<BOOL:${SHALLOWBOX_WERROR}>:-Werror>)
# No errno from sqrt & co.: lets sqrt be one instruction on the event engines' hot paths
# (nothing in shallowbox reads errno).  Value-safe: results are unchanged.
add_compile_options(-fno-math-errno)
# No fused multiply-add, whatever -march a build adds: the gas engine's pair filter has an
# AVX2 and a baseline path that must round alike (collision_candidates.hpp), and results
# should not depend on the machine.
add_compile_options(-ffp-contract=off)

option(SHALLOWBOX_PYTHON "Build the Python module (pybind11)" ON)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(GSL REQUIRED)

enable_testing()
add_subdirectory(src/shallowbox)
# The Python module (docs/python.md); not in the sanitizer build (an instrumented module needs
# an instrumented interpreter).  Its libraries are then compiled as position-independent code.
# Debian's Python (/usr/bin/python3, the notebooks' too), whatever python3 comes first on PATH.
if(EXISTS /usr/bin/python3 AND NOT SHALLOWBOX_PYTHON_EXECUTABLE)
  set(Python3_EXECUTABLE /usr/bin/python3)
elseif(SHALLOWBOX_PYTHON_EXECUTABLE)
  set(Python3_EXECUTABLE ${SHALLOWBOX_PYTHON_EXECUTABLE})
endif()
if(SHALLOWBOX_PYTHON AND NOT CMAKE_BUILD_TYPE STREQUAL "Sanitize")
  add_subdirectory(src/python)
endif()
add_subdirectory(tools)
add_subdirectory(tests)
option(SHALLOWBOX_BENCHMARKS "Build the benchmarks (bench/)" ON)
if(SHALLOWBOX_BENCHMARKS)
  add_subdirectory(bench)
endif()
