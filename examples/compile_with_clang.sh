#!/bin/sh
# SPDX-License-Identifier: GPL-3.0-or-later
# Compiler launcher of the examples that the tests only compile (examples/CMakeLists.txt): runs
# CLANG on the command line CMake made for gcc, in gcc 12's default dialect, so that each example
# is still compiled and linked (by the C++ compiler's driver, against the same libstdc++), at the
# same -O0, in about half of gcc's CPU time (doc/benchmarks.md, "CI time").
# Usage (as CXX_COMPILER_LAUNCHER): compile_with_clang.sh CLANG COMPILER ARGS...
set -e
clang=$1
shift 2
exec "${clang}" -std=gnu++17 "$@"
