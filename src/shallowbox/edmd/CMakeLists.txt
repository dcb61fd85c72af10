add_library(shallowbox_edmd cluster_probe.cpp collision_candidates.cpp periodic_hard_spheres.cpp gas_simulation.cpp heavy_cluster.cpp shallow_box.cpp
            simulation.cpp)
add_library(shallowbox::edmd ALIAS shallowbox_edmd)
find_package(OpenMP REQUIRED)
target_link_libraries(shallowbox_edmd PUBLIC shallowbox::core PRIVATE OpenMP::OpenMP_CXX shallowbox_warnings)
