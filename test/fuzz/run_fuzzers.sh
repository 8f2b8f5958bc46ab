#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# Runs the libFuzzer targets, each for SECONDS, on a scratch copy of its committed corpus, then
# minimises what it found back into test/fuzz/corpus/<target> (-set_cover_merge=1). Crash reproducers are
# left in the scratch folder (printed). Usage, from a build configured with
#   cmake -S . -B build-fuzz -DCMAKE_CXX_COMPILER=clang++-14 -DCMAKE_C_COMPILER=clang-14 -DCGAL_TUBES_FUZZ=ON
#   cmake --build build-fuzz -j2 --target fuzz_swc ...   (or all the fuzz_* targets)
#   test/fuzz/run_fuzzers.sh build-fuzz 300 [TARGET...]   (default: every built target)
set -uo pipefail
src=$(cd "$(dirname "$0")/../.." && pwd)
build=$(cd "$1" && pwd)
seconds=$2
shift 2
targets=("$@")
if [ ${#targets[@]} -eq 0 ]; then
  for f in "$build"/bin/fuzz_*; do targets+=("$(basename "$f" | sed 's/^fuzz_//')"); done
fi
work=${FUZZ_WORK:-$(mktemp -d -t cgal_tubes_fuzz_run_XXXXXX)}
echo "scratch folder: $work"
for t in "${targets[@]}"; do
  corpus=$src/test/fuzz/corpus/$t
  mkdir -p "$work/$t" "$work/$t.crashes" "$corpus"
  max_len=16384
  [ "$t" = pipeline ] && max_len=512
  # One job, niced: the machine may be shared. A crash stops this target's run (its input is saved).
  nice -n 10 "$build/bin/fuzz_$t" "$work/$t" "$corpus" -max_total_time="$seconds" -max_len=$max_len \
    -timeout=20 -rss_limit_mb=2048 -artifact_prefix="$work/$t.crashes/" -print_final_stats=1 \
    > "$work/$t.log" 2>&1
  echo "$t: $(grep -E '^#[0-9]+.*(DONE|pulse|NEW|REDUCE)' "$work/$t.log" | tail -1)"
  grep -h "stat::number_of_executed_units" "$work/$t.log" | sed "s/^/$t: /"
  ls "$work/$t.crashes" | sed "s|^|$t: reproducer $work/$t.crashes/|"
  # Minimise: a small set of inputs with the same edge coverage (greedy set cover, no hit counters).
  rm -rf "$work/$t.min" && mkdir -p "$work/$t.min"
  nice -n 10 "$build/bin/fuzz_$t" -set_cover_merge=1 -use_counters=0 "$work/$t.min" "$corpus" "$work/$t" > "$work/$t.merge.log" 2>&1 &&
    rm -f "$corpus"/* && cp "$work/$t.min"/* "$corpus"/
  echo "$t: corpus $(ls "$corpus" | wc -l) files, $(du -sk "$corpus" | cut -f1) KB"
done
