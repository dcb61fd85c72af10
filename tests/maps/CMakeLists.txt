find_package(OpenMP REQUIRED)
shallowbox_test(maps_impact_map_test SOURCES impact_map_test.cpp LIBS shallowbox::maps)
shallowbox_test(maps_periodic_orbit_test SOURCES periodic_orbit_test.cpp LIBS shallowbox::maps)
target_compile_definitions(maps_periodic_orbit_test PRIVATE SHALLOWBOX_MODELS_DIR="${PROJECT_SOURCE_DIR}/models")
shallowbox_test(maps_continuation_test SOURCES continuation_test.cpp LIBS shallowbox::maps)
target_compile_definitions(maps_continuation_test PRIVATE SHALLOWBOX_MODELS_DIR="${PROJECT_SOURCE_DIR}/models")
shallowbox_test(maps_scan_test SOURCES scan_test.cpp LIBS shallowbox::maps OpenMP::OpenMP_CXX)
target_compile_definitions(maps_scan_test PRIVATE SHALLOWBOX_MODELS_DIR="${PROJECT_SOURCE_DIR}/models")
# The soft-contact tier against the hard-sphere map (convergence order), CVODE against Odeint.
shallowbox_test(maps_soft_contact_test SOURCES soft_contact_test.cpp LIBS shallowbox::maps)
target_compile_definitions(maps_soft_contact_test PRIVATE SHALLOWBOX_MODELS_DIR="${PROJECT_SOURCE_DIR}/models")
# Cross-tier: the bowl-drift theory against a lone grain in the simulator's bowl.
shallowbox_test(maps_bowl_drift_test SOURCES bowl_drift_test.cpp LIBS shallowbox::maps shallowbox::edmd)
target_compile_definitions(maps_bowl_drift_test PRIVATE SHALLOWBOX_MODELS_DIR="${PROJECT_SOURCE_DIR}/models")
