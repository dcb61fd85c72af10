# The run directory's format (docs/simulator.md "Outputs"): HDF5 tables and snapshots, the
# observables' schema with units, summaries, the directory lock, a run's analysis record.
add_library(shallowbox_runs run_files.cpp run_directory.cpp run_analysis.cpp simulation_run.cpp)
add_library(shallowbox::runs ALIAS shallowbox_runs)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(nlohmann_json 3 REQUIRED)
target_link_libraries(shallowbox_runs PUBLIC shallowbox::core shallowbox::edmd shallowbox::lattice shallowbox::analysis nlohmann_json::nlohmann_json
                      Eigen3::Eigen PRIVATE shallowbox::maps hdf5::hdf5 shallowbox_warnings)
