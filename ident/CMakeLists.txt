# hydroid::ident: dataset I/O, parameter files, residuals, fits, frequency-domain identification.
# Sources are collected per area folder (data/, params/, frequency/, fit/, ...).
file(GLOB_RECURSE HYDROID_IDENT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(hydroid_ident ${HYDROID_IDENT_SOURCES})
add_library(hydroid::ident ALIAS hydroid_ident)
set_target_properties(hydroid_ident PROPERTIES EXPORT_NAME ident POSITION_INDEPENDENT_CODE ON)
target_include_directories(hydroid_ident PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/hydroid>)
target_link_libraries(hydroid_ident
  PUBLIC hydroid_models Ceres::ceres Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE NLopt::nlopt PkgConfig::MATIO fmt::fmt OpenSSL::Crypto Liquid::liquid)
target_compile_definitions(hydroid_ident PUBLIC HYDROID_VERSION="${PROJECT_VERSION}")
install(TARGETS hydroid_ident EXPORT hydroidTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
# Only the public headers: those apps/ and tests/install/consumer include, and what those include
# (cmake/install_public_headers.cmake, run at install time; README "Public and internal headers").
install(CODE "set(HYDROID_SOURCE_DIR \"${PROJECT_SOURCE_DIR}\")
set(HYDROID_HEADER_DESTINATION \"${CMAKE_INSTALL_INCLUDEDIR}/hydroid\")
include(\"${PROJECT_SOURCE_DIR}/cmake/install_public_headers.cmake\")")
