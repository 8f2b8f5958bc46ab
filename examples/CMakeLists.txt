# SPDX-License-Identifier: GPL-3.0-or-later
# Each example is a program of its own, as a user copies it. The tests run the README's
# (minimal_tube_mesh, against the command line, on the 8-branch sample); the others are built to
# check that they compile. Most of an example's compile time is CGAL's templates going through
# gcc's optimiser, so in a Release build the README's compiles at -O1 (two thirds of the CPU of
# -O2) and the others at -O0 (under half; doc/benchmarks.md, "CI time"). To build the examples
# for use at the build type's level: -DCGAL_TUBES_QUICK_EXAMPLES=OFF.
option(CGAL_TUBES_QUICK_EXAMPLES "Release: the examples the tests only compile at -O0, the README's at -O1" ON)
# Quick examples and gcc: the ones nothing runs are compiled by clang when a clang++ is installed
# (CI installs clang 14 for its sanitizer step), still at -O0 and still linked, in about half of
# gcc's CPU time (examples/compile_with_clang.sh; doc/benchmarks.md, "CI time"). gcc compiles the
# README's, whose output the tests compare with the command line's.
if(CGAL_TUBES_QUICK_EXAMPLES AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  find_program(CGAL_TUBES_EXAMPLES_CLANG NAMES clang++-14 clang++
               DOC "clang++ that compiles the examples the tests do not run; empty: the C++ compiler does")
  if(CGAL_TUBES_EXAMPLES_CLANG)
    message(STATUS "CGAL_tubes: the examples the tests do not run compiled by ${CGAL_TUBES_EXAMPLES_CLANG} at -O0")
  endif()
endif()
file(GLOB example_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
foreach(src IN LISTS example_sources)
  get_filename_component(name ${src} NAME_WE)
  add_executable(example_${name} ${src})
  target_link_libraries(example_${name} PRIVATE CGAL_tubes::CGAL_tubes)
  target_compile_options(example_${name} PRIVATE ${CGAL_TUBES_WARNINGS})
  if(CGAL_TUBES_QUICK_EXAMPLES)
    set(level -O0)
    if(name STREQUAL "minimal_tube_mesh")
      set(level -O1)
    endif()
    target_compile_options(example_${name} PRIVATE $<$<CONFIG:Release>:${level}>)
    if(CGAL_TUBES_EXAMPLES_CLANG AND NOT name STREQUAL "minimal_tube_mesh")
      set_target_properties(example_${name} PROPERTIES CXX_COMPILER_LAUNCHER
        "${CMAKE_CURRENT_SOURCE_DIR}/compile_with_clang.sh;${CGAL_TUBES_EXAMPLES_CLANG}")
    endif()
  endif()
endforeach()
