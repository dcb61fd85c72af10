# Notebooks are executed (Debian's Jupyter, /usr/bin/python3) on data the toolkit makes
# first; label "notebook" (part of the default run, not of the sanitizer run).  They import the
# toolkit's Python module from this build (SHALLOWBOX_PYTHON).
find_program(JUPYTER jupyter PATHS /usr/bin NO_DEFAULT_PATH)
function(shallowbox_notebook name)
  set(data ${CMAKE_BINARY_DIR}/notebooks/${name})
  add_test(NAME notebook.${name}.data
           COMMAND bash ${PROJECT_SOURCE_DIR}/notebooks/data/${name}.sh $<TARGET_FILE:shallowbox> ${data}
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(notebook.${name}.data PROPERTIES FIXTURES_SETUP ${name}_data LABELS notebook)
  add_test(NAME notebook.${name}
           COMMAND ${CMAKE_COMMAND} -E env SHALLOWBOX_NOTEBOOK_DATA=${data} MPLBACKEND=Agg
                   SHALLOWBOX_PYTHON=${PROJECT_BINARY_DIR}/python
                   ${JUPYTER} nbconvert --to notebook --execute --ExecutePreprocessor.timeout=600
                   --output-dir ${CMAKE_BINARY_DIR}/notebooks --output ${name}.executed.ipynb
                   ${PROJECT_SOURCE_DIR}/notebooks/${name}.ipynb)
  set_tests_properties(notebook.${name} PROPERTIES FIXTURES_REQUIRED ${name}_data LABELS notebook)
endfunction()
if(JUPYTER AND NOT TARGET shallowbox_python)
  message(STATUS "notebooks not tested: they use the Python module (SHALLOWBOX_PYTHON is off)")
elseif(JUPYTER)
  shallowbox_notebook(fixed_points)
  shallowbox_notebook(lattice_regularity)
  shallowbox_notebook(paper_figures)
  shallowbox_notebook(speed_accuracy)
  shallowbox_notebook(validation)
else()
  message(WARNING "jupyter not found in /usr/bin: notebooks are not tested (tools/bootstrap.sh installs it)")
endif()
