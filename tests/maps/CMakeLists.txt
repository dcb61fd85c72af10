shallowbox_test(maps_impact_map_test SOURCES impact_map_test.cpp LIBS shallowbox::maps)
shallowbox_test(maps_periodic_orbit_test SOURCES periodic_orbit_test.cpp LIBS shallowbox::maps)
target_compile_definitions(maps_periodic_orbit_test PRIVATE SHALLOWBOX_MODELS_DIR="${PROJECT_SOURCE_DIR}/models")
