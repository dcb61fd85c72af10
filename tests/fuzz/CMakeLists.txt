# Fuzzing (issue 17): mutated inputs against the readers.  In the default run and under the
# sanitizers with a few thousand cases; the `fuzz` label (also `slow`, so not in the default
# run) repeats them with SHALLOWBOX_FUZZ_ITERATIONS ~100 times larger:  ctest -L fuzz
shallowbox_test(fuzz_scene_test SOURCES scene_fuzz_test.cpp LIBS shallowbox::core)
target_compile_definitions(fuzz_scene_test PRIVATE SHALLOWBOX_MODELS_DIR="${PROJECT_SOURCE_DIR}/models")
shallowbox_test(fuzz_checkpoint_test SOURCES checkpoint_fuzz_test.cpp LIBS shallowbox::edmd)
target_compile_definitions(fuzz_checkpoint_test PRIVATE SHALLOWBOX_MODELS_DIR="${PROJECT_SOURCE_DIR}/models")
add_test(NAME fuzz.scene_long COMMAND fuzz_scene_test)
add_test(NAME fuzz.checkpoint_long COMMAND fuzz_checkpoint_test)
set_tests_properties(fuzz.scene_long PROPERTIES LABELS "slow;fuzz" ENVIRONMENT SHALLOWBOX_FUZZ_ITERATIONS=400000)
set_tests_properties(fuzz.checkpoint_long PROPERTIES LABELS "slow;fuzz" ENVIRONMENT SHALLOWBOX_FUZZ_ITERATIONS=30000)
# The HDF5 readers through the commands that use them (Debian's python3 drives them): 60
# mutated files, 30 under the sanitizers (where each command takes ten times as long and this
# test was the run's last to finish); the long form has 5000.
set(hdf5_fuzz_cases 60)
if(CMAKE_BUILD_TYPE STREQUAL "Sanitize")
  set(hdf5_fuzz_cases 30)
endif()
add_test(NAME fuzz.hdf5_readers
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/hdf5_fuzz_test.py $<TARGET_FILE:shallowbox> ${PROJECT_SOURCE_DIR}/models/S2_A0.062.toml ${CMAKE_CURRENT_BINARY_DIR}/hdf5 ${hdf5_fuzz_cases})
set_tests_properties(fuzz.hdf5_readers PROPERTIES LABELS fast)
add_test(NAME fuzz.hdf5_readers_long
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/hdf5_fuzz_test.py $<TARGET_FILE:shallowbox> ${PROJECT_SOURCE_DIR}/models/S2_A0.062.toml ${CMAKE_CURRENT_BINARY_DIR}/hdf5_long 5000)
set_tests_properties(fuzz.hdf5_readers_long PROPERTIES LABELS "slow;fuzz")
