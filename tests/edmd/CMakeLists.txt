shallowbox_test(edmd_periodic_hard_spheres_test SOURCES periodic_hard_spheres_test.cpp LIBS shallowbox::edmd
  REPEATED "PeriodicHardSpheres.CollisionRateAtPackingFractionPointTwoMatchesEnskogWithinTwoPercent:PeriodicHardSpheres.ElasticGasConservesEnergyOverAMillionCollisionsAndMomentumExactly")
# Cross-tier: the simulator's single grain against the maps tier's fixed point.
shallowbox_test(edmd_shallow_box_test SOURCES shallow_box_test.cpp LIBS shallowbox::edmd shallowbox::maps)
shallowbox_test(edmd_shallow_box_slow_test SOURCES shallow_box_slow_test.cpp LIBS shallowbox::edmd shallowbox::maps LABEL slow)
target_compile_definitions(edmd_shallow_box_slow_test PRIVATE SHALLOWBOX_MODELS_DIR="${PROJECT_SOURCE_DIR}/models")
target_compile_definitions(edmd_shallow_box_test PRIVATE SHALLOWBOX_MODELS_DIR="${PROJECT_SOURCE_DIR}/models")
shallowbox_test(edmd_simulation_test SOURCES simulation_test.cpp LIBS shallowbox::edmd)
target_compile_definitions(edmd_simulation_test PRIVATE SHALLOWBOX_MODELS_DIR="${PROJECT_SOURCE_DIR}/models")
shallowbox_test(edmd_gas_simulation_test SOURCES gas_simulation_test.cpp LIBS shallowbox::edmd)
target_compile_definitions(edmd_gas_simulation_test PRIVATE SHALLOWBOX_MODELS_DIR="${PROJECT_SOURCE_DIR}/models")
shallowbox_test(edmd_collision_candidates_test SOURCES collision_candidates_test.cpp LIBS shallowbox::edmd)
shallowbox_test(edmd_heavy_cluster_test SOURCES heavy_cluster_test.cpp LIBS shallowbox::edmd)
# Cross-tier: the probe's reference energy against the maps tier's heavy fixed point.
shallowbox_test(edmd_cluster_probe_test SOURCES cluster_probe_test.cpp LIBS shallowbox::edmd shallowbox::maps)
target_compile_definitions(edmd_cluster_probe_test PRIVATE SHALLOWBOX_MODELS_DIR="${PROJECT_SOURCE_DIR}/models")
