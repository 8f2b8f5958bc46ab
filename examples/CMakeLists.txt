# SPDX-License-Identifier: GPL-3.0-or-later
file(GLOB example_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
foreach(src IN LISTS example_sources)
  get_filename_component(name ${src} NAME_WE)
  add_executable(example_${name} ${src})
  target_link_libraries(example_${name} PRIVATE CGAL_tubes::CGAL_tubes)
  target_compile_options(example_${name} PRIVATE ${CGAL_TUBES_WARNINGS})
endforeach()
