shallowbox_test(calibration_burst_statistics_test SOURCES burst_statistics_test.cpp LIBS shallowbox::calibration)
shallowbox_test(calibration_lattice_calibration_test SOURCES lattice_calibration_test.cpp
                LIBS shallowbox::calibration shallowbox::lattice
                REPEATED "LatticeCalibration.BootstrapIntervalBracketsTheEstimate:LatticeCalibration.RecoversTheParametersOfASyntheticRunWithinItsUncertainty:LatticeCalibration.GlobalMethodThenPolishReachesTheSameMinimumRegion")
target_compile_definitions(calibration_lattice_calibration_test PRIVATE SHALLOWBOX_MODELS_DIR="${PROJECT_SOURCE_DIR}/models")
# The workflows on real run directories and scenes (run_targets, validation, scene_answer,
# ladder): one program, so that the sanitizer build links one more executable, not two.
shallowbox_test(calibration_workflows_test SOURCES run_targets_test.cpp scene_answer_test.cpp run_keys_test.cpp
                LIBS shallowbox::calibration shallowbox::runs shallowbox::lattice shallowbox::edmd shallowbox::maps)
target_compile_definitions(calibration_workflows_test PRIVATE SHALLOWBOX_MODELS_DIR="${PROJECT_SOURCE_DIR}/models"
                           SHALLOWBOX_TEST_OUTPUT_DIR="${CMAKE_CURRENT_BINARY_DIR}/output")
