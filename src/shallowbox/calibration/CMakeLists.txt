add_library(shallowbox_calibration burst_statistics.cpp calibration_report.cpp ladder.cpp lattice_calibration.cpp prediction.cpp run_keys.cpp run_targets.cpp scene_answer.cpp validation.cpp)
add_library(shallowbox::calibration ALIAS shallowbox_calibration)
find_package(NLopt REQUIRED CONFIG)
find_package(OpenMP REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
target_link_libraries(shallowbox_calibration PUBLIC shallowbox::core shallowbox::analysis Eigen3::Eigen nlohmann_json::nlohmann_json
                      PRIVATE shallowbox::lattice shallowbox::maps shallowbox::edmd shallowbox::runs NLopt::nlopt OpenMP::OpenMP_CXX shallowbox_warnings)
