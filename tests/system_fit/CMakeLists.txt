# The toy cylinder's fit entry (toy_cylinder.h), compiled once for the tests of this folder that
# fit the toy instead of in each of them.
add_library(hydroid_toy_system_fit STATIC toy_cylinder_fit.cc)
target_link_libraries(hydroid_toy_system_fit PUBLIC hydroid_ident)
foreach(name config_test sensor_filter_fit_test shooting_test toy_fit_test)
  target_link_libraries(system_fit_${name} PRIVATE hydroid_toy_system_fit)
endforeach()
