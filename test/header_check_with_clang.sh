#!/bin/sh
# SPDX-License-Identifier: GPL-3.0-or-later
# Compiler launcher of the header checks (test/CMakeLists.txt): runs CLANG on the command line CMake
# made for the C++ compiler, with -fsyntax-only, and leaves an empty object file (the check's
# target is an object library nothing links). A header check is front-end work only, and clang's
# front end does it in about half of gcc's CPU time (doc/benchmarks.md, "CI time"). The dialect is
# gcc 12's default, the one the rest of the build compiles in.
# Usage (as CXX_COMPILER_LAUNCHER): header_check_with_clang.sh CLANG COMPILER ARGS...
set -e
clang=$1
shift 2
out=
previous=
for a in "$@"; do
  if [ "${previous}" = "-o" ]; then out=$a; fi
  previous=$a
done
"${clang}" -std=gnu++17 -fsyntax-only "$@"
: > "${out}"
