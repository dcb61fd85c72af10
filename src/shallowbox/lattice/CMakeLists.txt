add_library(shallowbox_lattice chain_reaction.cpp lattice_scene.cpp)
add_library(shallowbox::lattice ALIAS shallowbox_lattice)
target_link_libraries(shallowbox_lattice PUBLIC shallowbox::core PRIVATE shallowbox::maps shallowbox_warnings)
