shallowbox_test(runs_run_directory_test SOURCES run_directory_test.cpp LIBS shallowbox::runs shallowbox::edmd shallowbox::lattice)
target_compile_definitions(runs_run_directory_test PRIVATE SHALLOWBOX_MODELS_DIR="${PROJECT_SOURCE_DIR}/models"
                           SHALLOWBOX_TEST_OUTPUT_DIR="${CMAKE_CURRENT_BINARY_DIR}/output")
