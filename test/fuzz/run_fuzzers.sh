#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# Runs the libFuzzer targets, each for SECONDS, on a scratch copy of its committed corpus, then
# minimises what it found back into test/fuzz/corpus/<target> (-set_cover_merge=1). Crash reproducers are
# left in the scratch folder (printed). Usage, from a build configured with
#   cmake -S . -B build-fuzz -DCMAKE_CXX_COMPILER=clang++-14 -DCMAKE_C_COMPILER=clang-14 -DCGAL_TUBES_FUZZ=ON
#   cmake --build build-fuzz -j2 --target fuzz_swc ...   (or all the fuzz_* targets)
#   test/fuzz/run_fuzzers.sh build-fuzz 300 [TARGET...]   (default: every built target)
# FUZZ_WORK=DIR keeps the scratch folder (a later run resumes from it); FUZZ_FLAGS adds libFuzzer
# flags (e.g. "-fork=1 -ignore_crashes=1" to go on after a finding).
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
  # Each log line is prefixed by the seconds since the start, for the coverage at half time.
  start=$SECONDS
  nice -n 10 "$build/bin/fuzz_$t" "$work/$t" "$corpus" -max_total_time="$seconds" -max_len=$max_len \
    -timeout=20 -rss_limit_mb=2048 -artifact_prefix="$work/$t.crashes/" -print_final_stats=1 ${FUZZ_FLAGS:-} 2>&1 |
    while IFS= read -r l; do printf '%s %s\n' "$((SECONDS - start))" "$l"; done > "$work/$t.log"
  progress() { grep -E '^[0-9]+ #[0-9]+.*(INITED|DONE|pulse|NEW|REDUCE)' "$work/$t.log"; }
  echo "$t: start $(grep -E '^[0-9]+ #[0-9]+.*INITED' "$work/$t.log")"
  echo "$t: half  $(progress | awk -v h=$((seconds / 2)) '$1 <= h' | tail -1)"
  echo "$t: end   $(progress | tail -1)"
  grep -h "stat::number_of_executed_units" "$work/$t.log" | sed "s/^/$t: /"
  ls "$work/$t.crashes" | sed "s|^|$t: reproducer $work/$t.crashes/|"
  # Minimise: a small set of inputs with the same edge coverage (greedy set cover, no hit counters).
  rm -rf "$work/$t.min" && mkdir -p "$work/$t.min"
  nice -n 10 "$build/bin/fuzz_$t" -set_cover_merge=1 -use_counters=0 "$work/$t.min" "$corpus" "$work/$t" > "$work/$t.merge.log" 2>&1 &&
    rm -f "$corpus"/* && cp "$work/$t.min"/* "$corpus"/
  echo "$t: corpus $(ls "$corpus" | wc -l) files, $(du -sk "$corpus" | cut -f1) KB"
done
