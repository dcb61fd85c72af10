# The shallowbox executable: thin commands that parse, run a library algorithm, write.
add_executable(shallowbox
  shallowbox.cpp
  cli_common.cpp
  commands/check.cpp)
target_link_libraries(shallowbox PRIVATE shallowbox::core CLI11::CLI11 shallowbox_warnings)
target_compile_definitions(shallowbox PRIVATE SHALLOWBOX_VERSION="${PROJECT_VERSION}")
