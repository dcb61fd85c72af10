# The Python module's tests (pytest, Debian's python3-pytest): each function against the
# command line's output for the same scene, error translation, the GIL released in a scan.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME python.module
         COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(python.module PROPERTIES
  LABELS python
  ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;SHALLOWBOX_CLI=$<TARGET_FILE:shallowbox>;SHALLOWBOX_MODELS=${PROJECT_SOURCE_DIR}/models")
