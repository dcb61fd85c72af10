add_library(shallowbox_maps
  single_grain.cpp
  impact_map.cpp
  closed_form.cpp
  stability.cpp
  periodic_orbit.cpp
  continuation.cpp
  scan.cpp
  soft_contact.cpp
  bowl_drift.cpp)
add_library(shallowbox::maps ALIAS shallowbox_maps)
find_package(OpenMP REQUIRED)
find_package(SUNDIALS REQUIRED CONFIG)
find_package(Boost REQUIRED)
target_link_libraries(shallowbox_maps PUBLIC shallowbox::core
                      PRIVATE OpenMP::OpenMP_CXX SUNDIALS::cvode_shared Boost::headers shallowbox_warnings)
