# SPDX-License-Identifier: GPL-3.0-or-later
# Read by ctest after the tests that catch_discover_tests found (test/CMakeLists.txt appends it to
# TEST_INCLUDE_FILES last). A fresh clone has no CTestCostData.txt, so `ctest -j2` would start the
# long cases in the order of their executables and leave one core idle through the last of them;
# a COST makes ctest start them first. Costs are CPU seconds measured on the CI machine
# (doc/benchmarks.md, "CI time"; the initial-mesh and CLI figures from an older fresh-clone log);
# only their order matters. Each entry: a test name's beginning,
# then its cost. A name that matches nothing sets nothing (a renamed case only loses its priority).
set(cgal_tubes_long_tests
  "test_refinement:the default refinement keeps 200 random trees" 223
  "test_pipeline:property 8: all extremes" 161
  "test_pipeline:property 4: very long links" 52
  "test_initial_mesh:random trees 1..200 through make_tube_mesh" 48
  "test_refinement:the fine preset refined" 6
  "test_pipeline:property 7: U-turns" 32
  "test_pipeline:property 1: angles 1 to 179" 26
  "test_pipeline:property 6: furcations of order up to 16" 15
  "test_refinement:the default refinement of the furcation suite" 2
  "test_cli:mesh: the furcation suite's default output" 9
  "test_pipeline:property 2: radius ratios down to 0.01" 9
  "test_cli:mesh: ds1_artificial.swc in every format" 8
  "test_pipeline:property 5: dense sampling" 8)

set(cgal_tubes_all_tests)
foreach(exe IN ITEMS test_refinement test_pipeline test_initial_mesh test_cli)
  list(APPEND cgal_tubes_all_tests ${${exe}_TESTS})
endforeach()
list(LENGTH cgal_tubes_long_tests n)
math(EXPR last "${n} - 1")
foreach(i RANGE 0 ${last} 2)
  math(EXPR j "${i} + 1")
  list(GET cgal_tubes_long_tests ${i} prefix)
  list(GET cgal_tubes_long_tests ${j} cost)
  foreach(t IN LISTS cgal_tubes_all_tests)
    string(FIND "${t}" "${prefix}" at)
    if(at EQUAL 0)
      set_tests_properties("${t}" PROPERTIES COST ${cost})
    endif()
  endforeach()
endforeach()
