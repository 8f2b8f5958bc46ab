#!/bin/sh
# SPDX-License-Identifier: GPL-3.0-or-later
# Builds the `benchmarks` target (Release) in BUILD_DIR and runs both benchmarks, writing their
# tab-separated output to doc/benchmark-results.txt: the suite (and the files given) with stage 1
# only, the suite refined as the command line does it (at most 100 iterations) at the compact and
# at the fine resolution (one run each: the figures are deterministic, the times a single run), and
# the refinement benchmark. Usage:
#   benchmark/run_benchmarks.sh [BUILD_DIR (default build-release)] [centerline files for bench_furcation_suite...]
# JOBS sets the build parallelism (default 1).
set -eu
source_dir=$(cd "$(dirname "$0")/.." && pwd)
build_dir=${1:-"$source_dir/build-release"}
if [ $# -gt 0 ]; then shift; fi
out="$source_dir/doc/benchmark-results.txt"
cmake -S "$source_dir" -B "$build_dir" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$build_dir" --target benchmarks -j"${JOBS:-1}"
mkdir -p "$source_dir/doc"
tmp="$out.tmp"
{
  commit=$(git -C "$source_dir" rev-parse --short HEAD 2>/dev/null || echo unknown)
  git -C "$source_dir" diff --quiet HEAD -- include 2>/dev/null || commit="$commit + uncommitted changes in include/"
  echo "# commit $commit, $(date -u '+%Y-%m-%d %H:%M UTC'), $(nproc) cores"
  "$build_dir/bin/bench_furcation_suite" "$@"
  echo
  "$build_dir/bin/bench_furcation_suite" --iterations=100 --repeat=1
  echo
  "$build_dir/bin/bench_furcation_suite" --iterations=100 --resolution=fine --repeat=1
  echo
  "$build_dir/bin/bench_refinement"
} >"$tmp"
mv "$tmp" "$out"
echo "wrote $out"
