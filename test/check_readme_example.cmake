# SPDX-License-Identifier: GPL-3.0-or-later
# The README's library example is examples/minimal_tube_mesh.cpp (from its first #include on), so
# the code a reader copies is the code that is built and tested (test_pipeline runs it against the
# command line). Usage: cmake -DSOURCE_DIR=... -P check_readme_example.cmake
file(READ ${SOURCE_DIR}/README.md readme)
file(READ ${SOURCE_DIR}/examples/minimal_tube_mesh.cpp example)
string(FIND "${example}" "#include" start)
string(SUBSTRING "${example}" ${start} -1 body)
string(FIND "${readme}" "<!-- example: examples/minimal_tube_mesh.cpp" marker)
if(marker LESS 0)
  message(FATAL_ERROR "README.md has no example marker for examples/minimal_tube_mesh.cpp")
endif()
string(SUBSTRING "${readme}" ${marker} -1 rest)
string(FIND "${rest}" "```cpp\n" open)
math(EXPR open "${open} + 7")
string(SUBSTRING "${rest}" ${open} -1 rest)
string(FIND "${rest}" "```" close)
string(SUBSTRING "${rest}" 0 ${close} shown)
if(NOT shown STREQUAL body)
  message(FATAL_ERROR "README.md's example differs from examples/minimal_tube_mesh.cpp:\n--- README\n${shown}--- example\n${body}")
endif()
message(STATUS "README.md shows examples/minimal_tube_mesh.cpp as it is")
