add_library(shallowbox_analysis spectrum.cpp events.cpp statistics.cpp run_statistics.cpp)
add_library(shallowbox::analysis ALIAS shallowbox_analysis)
target_link_libraries(shallowbox_analysis PUBLIC shallowbox::core PRIVATE GSL::gsl shallowbox_warnings)
