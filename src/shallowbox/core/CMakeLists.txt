add_library(shallowbox_core
  waveform.cpp
  contact_time.cpp
  collision.cpp
  scene.cpp
  scene_schema.cpp
  output.cpp
  cluster_area.cpp)
add_library(shallowbox::core ALIAS shallowbox_core)
target_include_directories(shallowbox_core PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(shallowbox_core
  PUBLIC Eigen3::Eigen GSL::gsl
  PRIVATE tomlplusplus::tomlplusplus shallowbox_warnings)
# Internal invariants (SB_ASSERT) are checked in every build but Release.
target_compile_definitions(shallowbox_core PUBLIC $<$<NOT:$<CONFIG:Release>>:SHALLOWBOX_CHECKS=1>)
