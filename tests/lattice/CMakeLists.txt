shallowbox_test(lattice_chain_reaction_test SOURCES chain_reaction_test.cpp LIBS shallowbox::lattice shallowbox::analysis)
target_compile_definitions(lattice_chain_reaction_test PRIVATE SHALLOWBOX_MODELS_DIR="${PROJECT_SOURCE_DIR}/models")
