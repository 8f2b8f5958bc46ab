# SPDX-License-Identifier: GPL-3.0-or-later
# Installs CGAL_tubes into a fresh prefix, then configures and builds a consumer against it.
file(REMOVE_RECURSE ${WORK_DIR})
file(MAKE_DIRECTORY ${WORK_DIR})
function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "command failed (${rc}): ${ARGN}\n${out}\n${err}")
  endif()
endfunction()
# Only the library: tools, tests, examples and benchmarks are off, so this stays quick.
run(${CMAKE_COMMAND} -S ${SOURCE_DIR} -B ${WORK_DIR}/build -DCMAKE_INSTALL_PREFIX=${WORK_DIR}/prefix
    -DCGAL_TUBES_BUILD_TOOLS=OFF -DCGAL_TUBES_BUILD_TESTS=OFF -DCGAL_TUBES_BUILD_EXAMPLES=OFF
    -DCGAL_TUBES_BUILD_BENCHMARKS=OFF)
run(${CMAKE_COMMAND} --install ${WORK_DIR}/build)
if(NOT EXISTS ${WORK_DIR}/prefix/include/CGAL_tubes/Centerline_graph.h)
  message(FATAL_ERROR "headers were not installed")
endif()
run(${CMAKE_COMMAND} -S ${SOURCE_DIR}/test/install/consumer -B ${WORK_DIR}/consumer
    -DCMAKE_PREFIX_PATH=${WORK_DIR}/prefix -DCMAKE_BUILD_TYPE=Release)
run(${CMAKE_COMMAND} --build ${WORK_DIR}/consumer)
run(${WORK_DIR}/consumer/consumer)
message(STATUS "consumer built and ran against ${WORK_DIR}/prefix")
