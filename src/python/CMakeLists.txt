# The Python module (docs/python.md): `import shallowbox` from the build tree
# (PYTHONPATH=BUILD/python) or, after `cmake --install`, from Debian's Python.  Built with
# pybind11 against Debian's python3 (/usr/bin/python3, the notebooks' interpreter).
find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.10 CONFIG REQUIRED)
find_package(OpenMP REQUIRED)
# NO_EXTRAS: no link-time optimisation (a serial LTO link would add minutes to every build).
pybind11_add_module(shallowbox_python MODULE NO_EXTRAS module.cpp)
set_target_properties(shallowbox_python PROPERTIES OUTPUT_NAME _shallowbox
                      LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python/shallowbox)
target_compile_definitions(shallowbox_python PRIVATE SHALLOWBOX_VERSION="${PROJECT_VERSION}")
target_link_libraries(shallowbox_python PRIVATE shallowbox::core shallowbox::maps shallowbox::lattice shallowbox::analysis
                      shallowbox::calibration shallowbox::runs OpenMP::OpenMP_CXX)
# The package around it, beside it in the build tree.
configure_file(shallowbox/__init__.py ${PROJECT_BINARY_DIR}/python/shallowbox/__init__.py COPYONLY)
# Debian's Python looks in PREFIX/lib/python3.X/dist-packages for both /usr and /usr/local.
set(shallowbox_python_dir lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/dist-packages)
install(TARGETS shallowbox_python LIBRARY DESTINATION ${shallowbox_python_dir}/shallowbox)
install(FILES shallowbox/__init__.py DESTINATION ${shallowbox_python_dir}/shallowbox)
