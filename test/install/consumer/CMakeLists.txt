# SPDX-License-Identifier: GPL-3.0-or-later
cmake_minimum_required(VERSION 3.16)
project(CGAL_tubes_consumer LANGUAGES CXX)
find_package(CGAL_tubes 0.1 REQUIRED)
add_executable(consumer consumer.cpp)
target_link_libraries(consumer PRIVATE CGAL_tubes::CGAL_tubes)
