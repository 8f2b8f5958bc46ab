#!/bin/sh
# SPDX-License-Identifier: GPL-3.0-or-later
# The benchmark suite in one command: builds the benchmark programs (Release) in BUILD_DIR, runs
# them, writes the CSVs of benchmark/results/, regenerates the generated sections of
# doc/benchmarks.md and draws the plots doc/benchmark-*.png (benchmark/render_benchmarks.py, gnuplot).
#   benchmark/run_benchmarks.sh [--quick] [BUILD_DIR (default build-release)] [centerline files...]
# Parts (bench_tubes.cpp, bench_baselines.cpp): the paper's Table 2 (DS1-like, DS2-scale), the
# furcation sweep (--quick: 10 cases, else 200), scaling on random Murray trees, one process per size
# (--quick: 10^2 to 10^4, else to 10^6; each size under a time cap, said when it did not finish, and
# an 8 GiB address-space limit), and CGAL's Mesh_3 / alpha wrap beside ours on the same ideal surface.
# The full mode also reruns the older suite (bench_furcation_suite on the fixtures, random trees and
# the files given; bench_refinement) into benchmark/results/older_suite.tsv (raw, not rendered), and times a 20 000-branch tree
# end to end. JOBS sets the build parallelism (default 1). Times are single runs: record the load.
set -eu
quick=no
if [ "${1:-}" = "--quick" ]; then quick=yes; shift; fi
source_dir=$(cd "$(dirname "$0")/.." && pwd)
build_dir=${1:-"$source_dir/build-release"}
if [ $# -gt 0 ]; then shift; fi
results="$source_dir/benchmark/results"
doc="$source_dir/doc"
bin="$build_dir/bin"

cmake -S "$source_dir" -B "$build_dir" -DCMAKE_BUILD_TYPE=Release >/dev/null
if [ "$quick" = yes ]; then targets="bench_tubes bench_baselines"; else targets="benchmarks"; fi
for t in $targets; do cmake --build "$build_dir" --target "$t" -j"${JOBS:-1}"; done

commit=$(git -C "$source_dir" rev-parse --short HEAD 2>/dev/null || echo unknown)
git -C "$source_dir" diff --quiet HEAD -- include benchmark ':!benchmark/results' 2>/dev/null ||
  commit="$commit + uncommitted changes"
mkdir -p "$results"
rm -f "$results"/*.csv "$results/meta.txt" "$results/older_suite.tsv"
start=$(date +%s)
cpu=$(sed -n 's/^model name[[:space:]]*: //p' /proc/cpuinfo | head -1)
mem=$(awk '/MemTotal/ { printf "%.0f GiB RAM", $2 / 1048576 }' /proc/meminfo)
meta="$results/meta.txt"
{
  echo "commit=$commit"
  echo "date=$(date -u '+%Y-%m-%d %H:%M UTC')"
  if [ "$quick" = yes ]; then echo "mode=quick"; else echo "mode=full"; fi
  echo "machine=$(nproc) cores, $cpu, $mem"
  echo "load_before=$(uptime | sed 's/.*load average: //')"
} >"$meta"

# run_capped SECONDS COMMAND...: the command under a time cap and an 8 GiB address-space limit, its
# output on stderr; prints "finished", "time_cap_SECONDSs" or "failed_rc_N" on stdout.
run_capped() {
  cap=$1; shift
  set +e
  (ulimit -v 8388608; exec timeout "$cap" "$@" >&2)
  rc=$?
  set -e
  if [ $rc -eq 0 ]; then echo finished; elif [ $rc -eq 124 ]; then echo "time_cap_${cap}s"; else echo "failed_rc_$rc"; fi
}

echo "== Table 2"
if [ "$quick" = yes ]; then
  "$bin/bench_tubes" table2 --csv="$results/table2.csv"
else
  "$bin/bench_tubes" table2 --full --csv="$results/table2.csv" --tmp="$build_dir/ds2_end_to_end"
fi

echo "== furcation sweep"
if [ "$quick" = yes ]; then cases=10; else cases=200; fi
"$bin/bench_tubes" furcations --cases=$cases --csv="$results/furcations.csv"

echo "== scaling"
if [ "$quick" = yes ]; then sizes="100:60 1000:120 10000:150"; else sizes="100:300 1000:600 10000:1800 100000:3600 1000000:7200"; fi
unfinished=""
for s in $sizes; do
  n=${s%%:*}; cap=${s#*:}
  outcome=$(run_capped "$cap" "$bin/bench_tubes" scaling --branches="$n" --csv="$results/scaling.csv")
  [ "$outcome" = finished ] || { unfinished="$unfinished $n:$outcome"; echo "!!!!! scaling $n branches did not finish: $outcome"; }
done
echo "scaling_unfinished=${unfinished# }" >>"$meta"
if [ "$quick" = no ]; then
  outcome=$(run_capped 1800 "$bin/bench_tubes" scaling --branches=20000 --iterations=100 --csv="$results/scaling_20k.csv")
  if [ "$outcome" = finished ]; then
    echo "scaling_20k_total_ms=$(awk -F, 'NR == 2 { print $15 }' "$results/scaling_20k.csv")" >>"$meta"
    echo "scaling_20k_note=in process, defaults (at most 100 iterations), no file I/O" >>"$meta"
  else
    echo "scaling_20k_note=did not finish: $outcome" >>"$meta"
  fi
fi

echo "== baselines"
if [ "$quick" = yes ]; then
  "$bin/bench_baselines" --quick --csv="$results/baselines.csv" ds1 y_symmetric
else
  "$bin/bench_baselines" --csv="$results/baselines.csv" ds1 y_symmetric furcation6
fi

if [ "$quick" = no ]; then
  echo "== older suite -> benchmark/results/older_suite.tsv"
  tmp="$results/older_suite.tsv.tmp"
  {
    echo "# commit $commit, $(date -u '+%Y-%m-%d %H:%M UTC'), $(nproc) cores"
    "$bin/bench_furcation_suite" "$@"
    echo
    "$bin/bench_furcation_suite" --iterations=100 --repeat=1
    echo
    "$bin/bench_furcation_suite" --iterations=100 --resolution=fine --repeat=1
    echo
    "$bin/bench_refinement"
  } >"$tmp"
  mv "$tmp" "$results/older_suite.tsv"
fi

{
  echo "load_after=$(uptime | sed 's/.*load average: //')"
  echo "runtime_s=$(( $(date +%s) - start ))"
} >>"$meta"
python3 "$source_dir/benchmark/render_benchmarks.py" "$results" "$doc/benchmarks.md"
echo "wrote $results/*.csv, $doc/benchmarks.md, $doc/benchmark-accuracy.png, $doc/benchmark-scaling.png"
