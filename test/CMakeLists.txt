# SPDX-License-Identifier: GPL-3.0-or-later
find_package(Catch2 2 REQUIRED)
include(Catch)

# The public data set lives beside the repository (never copied into it); tests skip when absent.
# Random trees per property family (8 families): 625 in the normal build (5 000 trees).
if(CGAL_TUBES_SANITIZE)
  set(CGAL_TUBES_PROPERTY_TREES_PER_FAMILY 25 CACHE STRING "Random trees per property family")
else()
  set(CGAL_TUBES_PROPERTY_TREES_PER_FAMILY 625 CACHE STRING "Random trees per property family")
endif()
set(CGAL_TUBES_SHARED_DATA "${PROJECT_SOURCE_DIR}/../shared/data" CACHE PATH "Folder of the shared test data")

# One Catch2 main compiled once; each module's tests are one translation unit, because CGAL
# templates compile slowly and every extra unit costs minutes on two cores.
add_library(cgal_tubes_catch_main STATIC test_main.cpp)
target_link_libraries(cgal_tubes_catch_main PUBLIC Catch2::Catch2)
# Catch's runner costs nothing measurable at run time next to the cases; at -O0 it compiles in
# about half the CPU of -O2 (and of the sanitizer build's -O1).
target_compile_options(cgal_tubes_catch_main PRIVATE $<$<CONFIG:Release>:-O0>)

# Test files compiled as one translation unit with another's (CMake's unity build; one executable,
# named after the first): files that instantiate the same CGAL templates (the whole pipeline on
# Epick and Surface_mesh, stage 1, the refinement) compile them once (doc/benchmarks.md, "CI
# time"). Each file keeps its own ctest names (`test_initial_mesh: ...`): its cases are found by
# Catch's file-name tag (`-#`, "[#test_initial_mesh]"). One list per unit, the host first.
set(cgal_tubes_shared_units
  "test_pipeline test_refinement test_initial_mesh"
  "test_cycles test_union test_segmentation test_validation")
# test_pipeline's cases include the robustness cases (a header) and the readers' corpus replay (below).
set(cgal_tubes_cases_of_test_pipeline robustness_cases test_robustness_readers)

function(cgal_tubes_add_test name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE CGAL_tubes::CGAL_tubes cgal_tubes_catch_main)
  target_compile_options(${name} PRIVATE ${CGAL_TUBES_WARNINGS})
  target_compile_definitions(${name} PRIVATE
    CGAL_TUBES_SHARED_DATA="${CGAL_TUBES_SHARED_DATA}"
    CGAL_TUBES_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    CGAL_TUBES_CLI="$<TARGET_FILE:cgal_tubes>")
  add_dependencies(${name} cgal_tubes)
  set(files)
  foreach(unit IN LISTS cgal_tubes_shared_units)
    separate_arguments(unit_files UNIX_COMMAND "${unit}")
    list(GET unit_files 0 host)
    if(host STREQUAL name)
      set(files ${unit_files})
    endif()
  endforeach()
  if(NOT files)
    catch_discover_tests(${name} TEST_PREFIX "${name}: ")
    return()
  endif()
  list(SUBLIST files 1 -1 guests)
  list(TRANSFORM guests APPEND .cpp)
  target_sources(${name} PRIVATE ${guests})
  set_target_properties(${name} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 0)
  foreach(file IN LISTS files)
    # A file's cases, and those of the files it brings into its unit (cgal_tubes_cases_of_<file>);
    # not the hidden ones (`[.]`), which a spec would otherwise select.
    set(spec "[#${file}]~[.]")
    foreach(other IN LISTS cgal_tubes_cases_of_${file})
      string(APPEND spec ",[#${other}]~[.]")
    endforeach()
    # `-#` in the spec: Catch lists the cases with the spec only (the extra arguments are the runs').
    catch_discover_tests(${name} TEST_SPEC "-#" "${spec}" TEST_PREFIX "${file}: " TEST_LIST ${file}_TESTS)
  endforeach()
endfunction()

set(cgal_tubes_guest_tests)
foreach(unit IN LISTS cgal_tubes_shared_units)
  separate_arguments(unit_files UNIX_COMMAND "${unit}")
  list(SUBLIST unit_files 1 -1 guests)
  list(APPEND cgal_tubes_guest_tests ${guests})
endforeach()
foreach(t IN ITEMS test_centerline test_readers test_thinning test_initial_mesh
                 test_validation test_refinement test_writers test_cli test_pipeline test_cycles
                 test_union test_segmentation)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${t}.cpp AND NOT t IN_LIST cgal_tubes_guest_tests)
    cgal_tubes_add_test(${t})
  endif()
endforeach()

# Units of several files: each file stays a test file of its own, but they compile as one
# translation unit (CMake's unity build), so that their common headers and their common reader
# instantiations are compiled once (doc/benchmarks.md, "CI time"). The readers, the XML readers,
# the broken files and the volumes all instantiate the readers; test_pipeline already instantiates
# every reader's fuzz target for its robustness cases, so the readers' corpus replay costs it nothing.
function(cgal_tubes_add_to_unit exe)
  if(TARGET ${exe})
    target_sources(${exe} PRIVATE ${ARGN})
    set_target_properties(${exe} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 0)
  endif()
endfunction()
cgal_tubes_add_to_unit(test_readers test_readers_xml.cpp test_broken_files.cpp test_volumes.cpp)
cgal_tubes_add_to_unit(test_pipeline test_robustness_readers.cpp)
# test_union meshes a case of the furcation benchmark, built by the benchmark's generator
# (benchmark/bench_trees.h, which includes the tests' fixtures.h).
if(TARGET test_cycles)
  target_include_directories(test_cycles PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/benchmark)
endif()

# Optimisation per unit (Release; doc/benchmarks.md, "CI time"): most of a unit's compile time is
# CGAL's templates going through gcc's optimiser. The units whose cases read and write small
# files build at -O0, those that mesh small inputs in a few seconds at -O1; the units of the long
# cases (the refined trees, the property families, the initial meshes of 200 trees) keep the build
# type's level. Measured CPU of each unit's build and run is in doc/benchmarks.md.
set(cgal_tubes_test_optimization
  test_centerline -O0
  test_readers -O0
  test_writers -O0
  test_cli -O0
  test_thinning -O1
  test_validation -O1
  test_cycles -O1
  test_union -O1
  test_segmentation -O1)
list(LENGTH cgal_tubes_test_optimization n)
math(EXPR last "${n} - 1")
foreach(i RANGE 0 ${last} 2)
  math(EXPR j "${i} + 1")
  list(GET cgal_tubes_test_optimization ${i} exe)
  list(GET cgal_tubes_test_optimization ${j} level)
  if(TARGET ${exe})
    target_compile_options(${exe} PRIVATE $<$<CONFIG:Release>:${level}>)
  endif()
endforeach()

# The pipeline's robustness cases (its corpus replay, the property tests) alone, for the sanitizer
# build (the sanitizer step of .ci/run; doc/robustness.md). Not part of `all`: the normal build
# runs the same cases in test_pipeline, without the cost of another CGAL translation unit.
add_executable(test_robustness EXCLUDE_FROM_ALL test_robustness.cpp)
target_link_libraries(test_robustness PRIVATE CGAL_tubes::CGAL_tubes cgal_tubes_catch_main)
target_compile_options(test_robustness PRIVATE ${CGAL_TUBES_WARNINGS})
target_compile_definitions(test_robustness PRIVATE CGAL_TUBES_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                           CGAL_TUBES_PROPERTY_TREES_PER_FAMILY=${CGAL_TUBES_PROPERTY_TREES_PER_FAMILY})

# The readers' fuzz corpus replayed alone (readers only), by hand or in a sanitizer build: `all` runs
# the same case in test_pipeline (above), and the sanitizer step in test_robustness (below).
add_executable(test_robustness_readers EXCLUDE_FROM_ALL test_robustness_readers.cpp)
target_link_libraries(test_robustness_readers PRIVATE CGAL_tubes::CGAL_tubes cgal_tubes_catch_main)
target_compile_options(test_robustness_readers PRIVATE ${CGAL_TUBES_WARNINGS})
target_compile_definitions(test_robustness_readers PRIVATE CGAL_TUBES_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# The sanitizer step's one instrumented unit: the pipeline's cases and the readers' corpus replay.
cgal_tubes_add_to_unit(test_robustness test_robustness_readers.cpp)

# find_package(CGAL_tubes) from a fresh install prefix, in a consumer project of its own.
add_test(NAME install_and_consume
  COMMAND ${CMAKE_COMMAND}
    -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/install_test
    -DCMAKE_COMMAND_PATH=${CMAKE_COMMAND}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/install/run_install_test.cmake)
# The README's minimal example is run against the command line.
if(TARGET test_pipeline AND TARGET example_minimal_tube_mesh)
  target_compile_definitions(test_pipeline PRIVATE CGAL_TUBES_MINIMAL_EXAMPLE="$<TARGET_FILE:example_minimal_tube_mesh>")
  add_dependencies(test_pipeline example_minimal_tube_mesh)
endif()

if(TARGET test_pipeline)
  target_compile_definitions(test_pipeline PRIVATE CGAL_TUBES_PROPERTY_TREES_PER_FAMILY=${CGAL_TUBES_PROPERTY_TREES_PER_FAMILY})
endif()

# COST: started among the first under ctest -j2 (about 19 s; test/ctest_costs.cmake has the others).
set_tests_properties(install_and_consume PROPERTIES TIMEOUT 900 COST 19)

# Every header compiles on its own: one translation unit per header (built with `all`, so a header
# that does not include what it uses breaks the build, naming itself). Each is included twice to
# check its include guard.
file(GLOB_RECURSE cgal_tubes_headers CONFIGURE_DEPENDS RELATIVE ${PROJECT_SOURCE_DIR}/include
     ${PROJECT_SOURCE_DIR}/include/CGAL_tubes/*.h)
set(header_check_sources)
foreach(h IN LISTS cgal_tubes_headers)
  string(MAKE_C_IDENTIFIER "${h}" id)
  set(src ${CMAKE_CURRENT_BINARY_DIR}/header_check/${id}.cpp)
  set(text "// Generated: ${h} alone.\n#include <${h}>\n#include <${h}>\n")
  if(EXISTS ${src})
    file(READ ${src} old)
  else()
    set(old "")
  endif()
  if(NOT old STREQUAL text)
    file(WRITE ${src} "${text}")
  endif()
  list(APPEND header_check_sources ${src})
endforeach()
add_library(cgal_tubes_header_check OBJECT ${header_check_sources})
target_link_libraries(cgal_tubes_header_check PRIVATE CGAL_tubes::CGAL_tubes)
target_compile_options(cgal_tubes_header_check PRIVATE ${CGAL_TUBES_WARNINGS})
# With gcc, the checks run clang's front end (-fsyntax-only) on the same command line when a clang++
# is installed (CI installs clang 14 for its sanitizer step): a check is front-end work only, and
# clang does it in about half of gcc's CPU time (doc/benchmarks.md, "CI time"). Each header is
# still its own translation unit, with the same include paths, definitions and warnings.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  find_program(CGAL_TUBES_HEADER_CHECK_CLANG NAMES clang++-14 clang++
               DOC "clang++ that checks each header alone (-fsyntax-only); empty: the C++ compiler does")
endif()
if(CGAL_TUBES_HEADER_CHECK_CLANG)
  set_target_properties(cgal_tubes_header_check PROPERTIES CXX_COMPILER_LAUNCHER
    "${CMAKE_CURRENT_SOURCE_DIR}/header_check_with_clang.sh;${CGAL_TUBES_HEADER_CHECK_CLANG}")
  message(STATUS "CGAL_tubes: headers checked alone by ${CGAL_TUBES_HEADER_CHECK_CLANG} -fsyntax-only")
endif()

# Dependency direction: nothing under internal/ includes a public algorithm header.
add_test(NAME internal_headers_include_no_algorithm_header
  COMMAND ${CMAKE_COMMAND} -DINCLUDE_DIR=${PROJECT_SOURCE_DIR}/include -P ${CMAKE_CURRENT_SOURCE_DIR}/check_header_dependencies.cmake)

# The README's library example is the example that is built and run (test_pipeline compares its
# output with the command line's).
add_test(NAME readme_example_is_the_example
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/check_readme_example.cmake)

# The long cases first under `ctest -j2` on a fresh clone (no cost data yet): test/ctest_costs.cmake,
# read by ctest after every discovered test (so appended last).
set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${CMAKE_CURRENT_SOURCE_DIR}/ctest_costs.cmake)
