# SPDX-License-Identifier: GPL-3.0-or-later
# libFuzzer targets (clang; doc/robustness.md). CI does not run them: it replays their corpus
# (test/fuzz/corpus/<target>) through the same entry points in test_robustness.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "CGAL_TUBES_FUZZ needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++-14")
endif()
set(cgal_tubes_fuzz_flags -fsanitize=fuzzer,address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)

set(cgal_tubes_fuzz_readers swc asc vmv pajek vtp vtk_legacy gxl csv_pair node_edge volume)
if(HDF5_FOUND)
  list(APPEND cgal_tubes_fuzz_readers hdf5)
endif()
foreach(r IN LISTS cgal_tubes_fuzz_readers)
  add_executable(fuzz_${r} reader_target.cpp)
  target_compile_definitions(fuzz_${r} PRIVATE CGAL_TUBES_FUZZ_READER=${r})
  list(APPEND cgal_tubes_fuzz_targets fuzz_${r})
endforeach()
add_executable(fuzz_pipeline pipeline_target.cpp)
list(APPEND cgal_tubes_fuzz_targets fuzz_pipeline)
foreach(t IN LISTS cgal_tubes_fuzz_targets)
  target_link_libraries(${t} PRIVATE CGAL_tubes::CGAL_tubes)
  target_compile_options(${t} PRIVATE -g ${cgal_tubes_fuzz_flags})
  target_link_options(${t} PRIVATE ${cgal_tubes_fuzz_flags})
endforeach()
