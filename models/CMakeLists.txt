# hydroid::models: header-only, scalar-generic physics (double in simulation, ceres::Jet in residuals).
add_library(hydroid_models INTERFACE)
add_library(hydroid::models ALIAS hydroid_models)
set_target_properties(hydroid_models PROPERTIES EXPORT_NAME models)
target_include_directories(hydroid_models INTERFACE
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/hydroid>)
target_link_libraries(hydroid_models INTERFACE Eigen3::Eigen Boost::headers)
target_compile_features(hydroid_models INTERFACE cxx_std_17)
install(TARGETS hydroid_models EXPORT hydroidTargets)
install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/hydroid/models
        FILES_MATCHING PATTERN "*.h")
