shallowbox_test(core_waveform_test SOURCES waveform_test.cpp LIBS shallowbox::core)
shallowbox_test(core_contact_time_test SOURCES contact_time_test.cpp LIBS shallowbox::core
  REPEATED "FirstPlateContact.AgreesWithBruteForceOnRandomFlightsForBothWaveforms:FirstPlateContact.FindsEveryGrazingContactAndStepsOverNearMisses")
shallowbox_test(core_collision_test SOURCES collision_test.cpp LIBS shallowbox::core)
shallowbox_test(core_scene_test SOURCES scene_test.cpp LIBS shallowbox::core)
target_compile_definitions(core_scene_test PRIVATE SHALLOWBOX_MODELS_DIR="${PROJECT_SOURCE_DIR}/models")
shallowbox_test(core_cluster_area_test SOURCES cluster_area_test.cpp LIBS shallowbox::core)
