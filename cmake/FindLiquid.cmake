# FindLiquid: liquid-dsp (Debian package libliquid-dev), which ships no CMake or pkg-config file.
# Defines Liquid::liquid (imported) and Liquid_FOUND. Used by hydroid's build for the Butterworth
# design (ident/data/signal_filters.cc) and installed beside hydroidConfig.cmake, so a consumer of
# the static hydroid::ident finds the same library.
find_path(Liquid_INCLUDE_DIR liquid/liquid.h)
find_library(Liquid_LIBRARY NAMES liquid)
include(FindPackageHandleStandardArgs)
find_package_handle_standard_args(Liquid REQUIRED_VARS Liquid_LIBRARY Liquid_INCLUDE_DIR)
if(Liquid_FOUND AND NOT TARGET Liquid::liquid)
  add_library(Liquid::liquid UNKNOWN IMPORTED)
  set_target_properties(Liquid::liquid PROPERTIES
    IMPORTED_LOCATION "${Liquid_LIBRARY}"
    INTERFACE_INCLUDE_DIRECTORIES "${Liquid_INCLUDE_DIR}")
endif()
mark_as_advanced(Liquid_INCLUDE_DIR Liquid_LIBRARY)
