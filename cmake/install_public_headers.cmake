# Installs the public headers of hydroid::ident (README "Layout", public and internal headers):
# every ident/ header that apps/ or the installed-package consumer (tests/install/consumer)
# includes, and every ident/ header those include in turn. The rest (report plumbing, component
# fit internals, readers, solver helpers) is internal and stays in the source tree.
#
# Run at install time from ident/CMakeLists.txt (install(CODE)), so the set follows the sources
# without a re-configure. Inputs: HYDROID_SOURCE_DIR; HYDROID_HEADER_DESTINATION, relative to the
# install prefix (e.g. include/hydroid). With HYDROID_LIST_ONLY, prints the list instead:
#   cmake -DHYDROID_SOURCE_DIR=. -DHYDROID_LIST_ONLY=ON -P cmake/install_public_headers.cmake

cmake_policy(PUSH)
cmake_policy(VERSION 3.18)

# The ident/ headers that `file` includes ("ident/..." paths, as the sources write them).
function(hydroid_ident_includes file out)
  file(STRINGS "${file}" lines REGEX "^[ \t]*#[ \t]*include[ \t]+\"ident/[^\"]+\\.h\"")
  set(found "")
  foreach(line IN LISTS lines)
    string(REGEX REPLACE "^[ \t]*#[ \t]*include[ \t]+\"(ident/[^\"]+\\.h)\".*$" "\\1" header "${line}")
    list(APPEND found "${header}")
  endforeach()
  set(${out} "${found}" PARENT_SCOPE)
endfunction()

file(GLOB_RECURSE seeds "${HYDROID_SOURCE_DIR}/apps/*.cc" "${HYDROID_SOURCE_DIR}/apps/*.h"
     "${HYDROID_SOURCE_DIR}/tests/install/consumer/*.cc")
set(pending "")
foreach(seed IN LISTS seeds)
  hydroid_ident_includes("${seed}" headers)
  list(APPEND pending ${headers})
endforeach()

set(public "")
while(pending)
  list(POP_FRONT pending header)
  if(header IN_LIST public)
    continue()
  endif()
  if(NOT EXISTS "${HYDROID_SOURCE_DIR}/${header}")
    message(FATAL_ERROR "public header ${header} is included but does not exist")
  endif()
  list(APPEND public "${header}")
  hydroid_ident_includes("${HYDROID_SOURCE_DIR}/${header}" headers)
  list(APPEND pending ${headers})
endwhile()
list(SORT public)

if(HYDROID_LIST_ONLY)
  list(LENGTH public count)
  message("${count} public ident headers:")
  foreach(header IN LISTS public)
    message("  ${header}")
  endforeach()
else()
  foreach(header IN LISTS public)
    get_filename_component(directory "${header}" DIRECTORY)
    file(INSTALL DESTINATION "${CMAKE_INSTALL_PREFIX}/${HYDROID_HEADER_DESTINATION}/${directory}" TYPE FILE
         FILES "${HYDROID_SOURCE_DIR}/${header}")
  endforeach()
endif()
cmake_policy(POP)
