# SPDX-License-Identifier: GPL-3.0-or-later
# Fails when a header under internal/ (or IO/internal/) includes a public algorithm header.
# Algorithm headers are named, as in CGAL, in lower case after the function they declare
# (make_tube_mesh.h, refine_tube_mesh.h, validation.h, IO/read_SWC.h ...); class, concept,
# parameter and report headers start with a capital letter (Centerline_topology.h,
# Initial_mesh_parameters.h) and may be included anywhere. parameters.h declares named parameters
# only. Usage: cmake -DINCLUDE_DIR=.../include -P check_header_dependencies.cmake
get_filename_component(INCLUDE_DIR "${INCLUDE_DIR}" ABSOLUTE)
file(GLOB_RECURSE internal_headers ${INCLUDE_DIR}/CGAL_tubes/internal/*.h ${INCLUDE_DIR}/CGAL_tubes/IO/internal/*.h)
set(violations 0)
foreach(h IN LISTS internal_headers)
  file(STRINGS ${h} includes REGEX "^[ \t]*#[ \t]*include[ \t]*<CGAL_tubes/")
  foreach(line IN LISTS includes)
    string(REGEX REPLACE ".*<(CGAL_tubes/[^>]*)>.*" "\\1" target "${line}")
    if(target MATCHES "/internal/" OR target STREQUAL "CGAL_tubes/parameters.h")
      continue()
    endif()
    get_filename_component(name ${target} NAME)
    if(name MATCHES "^[a-z]")
      file(RELATIVE_PATH rel ${INCLUDE_DIR} ${h})
      message(SEND_ERROR "${rel} includes the algorithm header ${target}")
      math(EXPR violations "${violations} + 1")
    endif()
  endforeach()
endforeach()
list(LENGTH internal_headers n)
if(violations GREATER 0)
  message(FATAL_ERROR "${violations} include(s) of public algorithm headers from internal headers")
endif()
message(STATUS "${n} internal headers checked: none includes a public algorithm header")
