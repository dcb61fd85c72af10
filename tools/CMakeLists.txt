# The shallowbox executable: thin commands that parse, run a library algorithm, write.
add_executable(shallowbox
  shallowbox.cpp
  cli_common.cpp
  commands/check.cpp
  commands/fixed_point.cpp
  commands/continue.cpp
  commands/scan.cpp
  commands/simulate.cpp
  commands/picture.cpp
  commands/plot.cpp
  commands/analyze.cpp
  commands/lattice.cpp
  commands/ladder.cpp
  commands/calibrate.cpp
  commands/predict.cpp
  commands/validate.cpp
  commands/sweep.cpp
  commands/probe.cpp
  mpi_ranks.cpp)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(nlohmann_json 3 REQUIRED)
find_package(OpenMP REQUIRED)
find_package(MPI REQUIRED COMPONENTS CXX)
target_link_libraries(shallowbox PRIVATE shallowbox::core shallowbox::maps shallowbox::edmd shallowbox::analysis shallowbox::lattice shallowbox::calibration shallowbox::runs hdf5::hdf5 CLI11::CLI11 nlohmann_json::nlohmann_json
                      OpenMP::OpenMP_CXX MPI::MPI_CXX
                      shallowbox_warnings)
target_compile_definitions(shallowbox PRIVATE SHALLOWBOX_VERSION="${PROJECT_VERSION}")
# The plotting scripts the commands run (Debian's python3-matplotlib) travel with the
# executable: copied beside it in the build tree, installed to share/shallowbox/plots.
set(shallowbox_plot_scripts shallowbox_plots.py)
foreach(script IN LISTS shallowbox_plot_scripts)
  configure_file(plots/${script} ${CMAKE_CURRENT_BINARY_DIR}/plots/${script} COPYONLY)
  install(FILES plots/${script} DESTINATION share/shallowbox/plots)
endforeach()
install(TARGETS shallowbox RUNTIME DESTINATION bin)
# Build time: every command includes CLI11 and nlohmann::json (header-only, ~45 % of a
# command's compile time is parsing them), so they are parsed once.
if(NOT CMAKE_BUILD_TYPE STREQUAL "Sanitize")
  target_precompile_headers(shallowbox PRIVATE <CLI/CLI.hpp> <nlohmann/json.hpp> <Eigen/Dense> <filesystem> <string> <vector>)
endif()
# The commands only parse, call the libraries and write: optimising them lightly halves their
# compile time and costs nothing at run time (the libraries keep -O3). At -O1 g++ 12 reports
# null dereferences inside libstdc++'s std::string that are not there.
# In the sanitizer build they are not optimised (still instrumented) and not precompiled (g++
# refuses an optimised precompiled header in an -O0 compile): the fastest way to build them there.
if(CMAKE_BUILD_TYPE STREQUAL "Release")
  target_compile_options(shallowbox PRIVATE -O1 -Wno-null-dereference)
elseif(CMAKE_BUILD_TYPE STREQUAL "Sanitize")
  target_compile_options(shallowbox PRIVATE -O0)
endif()
set_target_properties(shallowbox PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 10)
