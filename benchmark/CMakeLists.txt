# SPDX-License-Identifier: GPL-3.0-or-later
# Benchmarks build on demand (`cmake --build build --target benchmarks`), not with `all`,
# so the test command stays quick.
add_custom_target(benchmarks)
file(GLOB benchmark_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
foreach(src IN LISTS benchmark_sources)
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} EXCLUDE_FROM_ALL ${src})
  target_link_libraries(${name} PRIVATE CGAL_tubes::CGAL_tubes)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/test)
  target_compile_options(${name} PRIVATE ${CGAL_TUBES_WARNINGS})
  add_dependencies(benchmarks ${name})
endforeach()
