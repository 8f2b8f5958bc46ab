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

function(cgal_tubes_add_test name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE CGAL_tubes::CGAL_tubes cgal_tubes_catch_main)
  target_compile_options(${name} PRIVATE ${CGAL_TUBES_WARNINGS})
  target_compile_definitions(${name} PRIVATE
    CGAL_TUBES_SHARED_DATA="${CGAL_TUBES_SHARED_DATA}"
    CGAL_TUBES_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    CGAL_TUBES_CLI="$<TARGET_FILE:cgal_tubes>")
  add_dependencies(${name} cgal_tubes)
  catch_discover_tests(${name} TEST_PREFIX "${name}: ")
endfunction()

foreach(t IN ITEMS test_centerline test_readers test_readers_xml test_broken_files test_thinning test_initial_mesh
                 test_validation test_refinement test_writers test_cli test_pipeline test_cycles
                 test_union test_volumes test_segmentation)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${t}.cpp)
    cgal_tubes_add_test(${t})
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

# The readers' fuzz corpus replayed (readers only: about a minute to build, no dependency on the
# command-line tool), in every build; the sanitizer step of .ci/run builds and runs it beside
# test_robustness.
add_executable(test_robustness_readers test_robustness_readers.cpp)
target_link_libraries(test_robustness_readers PRIVATE CGAL_tubes::CGAL_tubes cgal_tubes_catch_main)
target_compile_options(test_robustness_readers PRIVATE ${CGAL_TUBES_WARNINGS})
target_compile_definitions(test_robustness_readers PRIVATE CGAL_TUBES_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
catch_discover_tests(test_robustness_readers TEST_PREFIX "test_robustness_readers: ")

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
