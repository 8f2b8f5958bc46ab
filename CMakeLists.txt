# SPDX-License-Identifier: GPL-3.0-or-later
cmake_minimum_required(VERSION 3.16)
project(CGAL_tubes VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Closed, manifold, intersection-free surface meshes of branching tubes from centerlines")

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
# -O2 rather than -O3: CGAL templates compile markedly faster and run about as fast.
set(CMAKE_CXX_FLAGS_RELEASE "-O2 -DNDEBUG" CACHE STRING "" FORCE)

# AddressSanitizer + UndefinedBehaviorSanitizer for every target of this build (doc/robustness.md);
# -O1 and line tables only (-g1) keep the instrumented CGAL units' compile time and run time moderate.
option(CGAL_TUBES_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
if(CGAL_TUBES_SANITIZE)
  add_compile_options(-O1 -g1 -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
  # GCC's flow analysis under the sanitizers reports Boost.Graph's empty optional in named_graph.hpp
  # as maybe uninitialised (a known false positive; the normal build does not warn).
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    add_compile_options(-Wno-maybe-uninitialized)
  endif()
endif()
# libFuzzer targets for the readers and the pipeline (clang only, test/fuzz/; doc/robustness.md).
option(CGAL_TUBES_FUZZ "Build the libFuzzer targets under test/fuzz (needs clang)" OFF)

set(CGAL_tubes_top_level OFF)
if(CMAKE_SOURCE_DIR STREQUAL PROJECT_SOURCE_DIR)
  set(CGAL_tubes_top_level ON)
endif()
option(CGAL_TUBES_BUILD_TOOLS "Build the cgal_tubes command-line program" ${CGAL_tubes_top_level})
option(CGAL_TUBES_BUILD_EXAMPLES "Build the examples" ${CGAL_tubes_top_level})
option(CGAL_TUBES_BUILD_TESTS "Build the tests" ${CGAL_tubes_top_level})
option(CGAL_TUBES_BUILD_BENCHMARKS "Build the benchmarks" ${CGAL_tubes_top_level})

set(CGAL_DO_NOT_WARN_ABOUT_CMAKE_BUILD_TYPE TRUE)
find_package(CGAL 5.5 REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Boost 1.70 REQUIRED)
find_package(pugixml REQUIRED)
find_package(ZLIB REQUIRED)
find_package(TBB QUIET)
# Optional: HDF5 morphologies (MorphIO / NeuroM .h5) are read only when the HDF5 C library is found.
option(CGAL_TUBES_WITH_HDF5 "Read HDF5 morphologies when the HDF5 C library is found" ON)
if(CGAL_TUBES_WITH_HDF5)
  enable_language(C) # FindHDF5's C component test-compiles a C file
  find_package(HDF5 COMPONENTS C QUIET)
endif()
# Optional volume formats (the segmentation of stage 2): NIfTI through nifti_clib and NRRD through
# teem, each on when its library is found. Found by path: Debian's NIFTIConfig.cmake names files
# outside the multiarch directory, and teem's config only wraps the one library.
option(CGAL_TUBES_WITH_NIFTI "Read and write NIfTI volumes when nifti_clib (libnifti2-dev) is found" ON)
option(CGAL_TUBES_WITH_NRRD "Read and write NRRD volumes when teem (libteem-dev) is found" ON)
if(CGAL_TUBES_WITH_NIFTI)
  find_path(NIFTI2_INCLUDE_DIR nifti2_io.h PATH_SUFFIXES nifti)
  find_library(NIFTI2_LIBRARY nifti2)
  find_library(ZNZ_LIBRARY znz)
endif()
if(CGAL_TUBES_WITH_NRRD)
  find_path(TEEM_INCLUDE_DIR teem/nrrd.h)
  find_library(TEEM_LIBRARY teem)
endif()

include(GNUInstallDirs) # before the target: its install include directory uses CMAKE_INSTALL_INCLUDEDIR
add_library(CGAL_tubes INTERFACE)
add_library(CGAL_tubes::CGAL_tubes ALIAS CGAL_tubes)
target_compile_features(CGAL_tubes INTERFACE cxx_std_17)
target_include_directories(CGAL_tubes INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(CGAL_tubes INTERFACE CGAL::CGAL Eigen3::Eigen Boost::boost pugixml::pugixml ZLIB::ZLIB)
if(TBB_FOUND)
  target_link_libraries(CGAL_tubes INTERFACE TBB::tbb)
  target_compile_definitions(CGAL_tubes INTERFACE CGAL_TUBES_HAS_TBB)
endif()
if(HDF5_FOUND AND TARGET hdf5::hdf5)
  target_link_libraries(CGAL_tubes INTERFACE hdf5::hdf5)
  target_compile_definitions(CGAL_tubes INTERFACE CGAL_TUBES_HAS_HDF5)
  message(STATUS "CGAL_tubes: HDF5 ${HDF5_VERSION} found, HDF5 morphologies can be read")
else()
  set(HDF5_FOUND FALSE)
  message(STATUS "CGAL_tubes: no HDF5 C library, HDF5 morphologies cannot be read (apt install libhdf5-dev)")
endif()
if(CGAL_TUBES_WITH_NIFTI AND NIFTI2_INCLUDE_DIR AND NIFTI2_LIBRARY AND ZNZ_LIBRARY)
  target_include_directories(CGAL_tubes SYSTEM INTERFACE ${NIFTI2_INCLUDE_DIR})
  target_link_libraries(CGAL_tubes INTERFACE ${NIFTI2_LIBRARY} ${ZNZ_LIBRARY} ZLIB::ZLIB m)
  target_compile_definitions(CGAL_tubes INTERFACE CGAL_TUBES_HAS_NIFTI)
  message(STATUS "CGAL_tubes: nifti_clib found (${NIFTI2_LIBRARY}), NIfTI volumes can be read")
else()
  message(STATUS "CGAL_tubes: no nifti_clib, NIfTI volumes cannot be read (apt install libnifti2-dev)")
endif()
if(CGAL_TUBES_WITH_NRRD AND TEEM_INCLUDE_DIR AND TEEM_LIBRARY)
  target_include_directories(CGAL_tubes SYSTEM INTERFACE ${TEEM_INCLUDE_DIR})
  target_link_libraries(CGAL_tubes INTERFACE ${TEEM_LIBRARY})
  target_compile_definitions(CGAL_tubes INTERFACE CGAL_TUBES_HAS_NRRD)
  message(STATUS "CGAL_tubes: teem found (${TEEM_LIBRARY}), NRRD volumes can be read")
else()
  message(STATUS "CGAL_tubes: no teem, NRRD volumes cannot be read (apt install libteem-dev)")
endif()
# INR volumes through CGAL's header-only ImageIO, with gzip (.inr.gz) through zlib.
target_compile_definitions(CGAL_tubes INTERFACE CGAL_USE_ZLIB=1)

# Warnings for our own targets only; they never leak to consumers through the INTERFACE target.
set(CGAL_TUBES_WARNINGS -Wall -Wextra)

include(CMakePackageConfigHelpers)
install(DIRECTORY include/CGAL_tubes DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS CGAL_tubes EXPORT CGAL_tubesTargets)
install(EXPORT CGAL_tubesTargets NAMESPACE CGAL_tubes::
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/CGAL_tubes)
configure_package_config_file(cmake/CGAL_tubesConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/CGAL_tubesConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/CGAL_tubes)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/CGAL_tubesConfigVersion.cmake
  COMPATIBILITY SameMinorVersion ARCH_INDEPENDENT)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/CGAL_tubesConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/CGAL_tubesConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/CGAL_tubes)

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

if(CGAL_TUBES_BUILD_TOOLS)
  add_executable(cgal_tubes tools/cgal_tubes.cpp)
  target_link_libraries(cgal_tubes PRIVATE CGAL_tubes::CGAL_tubes)
  target_compile_options(cgal_tubes PRIVATE ${CGAL_TUBES_WARNINGS})
endif()
if(CGAL_TUBES_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(CGAL_TUBES_BUILD_TESTS)
  enable_testing()
  add_subdirectory(test)
endif()
if(CGAL_TUBES_FUZZ)
  add_subdirectory(test/fuzz)
endif()
if(CGAL_TUBES_BUILD_BENCHMARKS)
  add_subdirectory(benchmark)
endif()
