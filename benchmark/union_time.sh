#!/bin/sh
# SPDX-License-Identifier: GPL-3.0-or-later
# Times the union of overlapping tubes against stage 1 on real files (issue 13's budget: the union
# must not make a file slower than 3x its stage-1 time). For each file, one run of the command
# line with stage 1 only (--iterations 0) and one with the defaults; prints tab-separated rows:
# file, run, status, components, genus, united link pairs, and the report's timings (ms):
# thinning, initial_mesh (stage 1 with its repair), refinement, union, validation, total.
# Usage: benchmark/union_time.sh BUILD_DIR FILE...
set -eu
build=$1; shift
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
printf 'file\trun\tstatus\tcomponents\tgenus\tunited_pairs\tthinning_ms\tinitial_mesh_ms\trefinement_ms\tunion_ms\tvalidation_ms\ttotal_ms\tunion_over_stage1\n'
for f in "$@"; do
  for run in stage1 default; do
    extra=""; [ "$run" = stage1 ] && extra="--iterations 0"
    # shellcheck disable=SC2086
    "$build/bin/cgal_tubes" mesh "$f" -o "$tmp/out.off" --report "$tmp/r.json" --quiet $extra >/dev/null 2>&1 || true
    python3 - "$tmp/r.json" "$(basename "$f")" "$run" <<'PY'
import json, sys
try: r = json.load(open(sys.argv[1]))
except Exception: print("%s\t%s\tno report" % (sys.argv[2], sys.argv[3])); sys.exit(0)
t = r.get("timings_ms", {})
u = r.get("union") or {}
comps = (r.get("validation") or {}).get("components") or []
genus = ",".join(str(c.get("genus", "")) for c in comps) if isinstance(comps, list) else ""
def g(k): return "%.0f" % t[k] if k in t else ""
stage1 = t.get("thinning", 0) + t.get("initial_mesh", 0)
ratio = "%.2f" % (t["union"] / stage1) if "union" in t and stage1 > 0 else ""
print("\t".join([sys.argv[2], sys.argv[3], r.get("status", ""), str(len(comps)) if isinstance(comps, list) else "",
                 genus, str(u.get("united_link_pairs", "")), g("thinning"), g("initial_mesh"),
                 g("refinement"), g("union"), g("validation"), g("total"), ratio]))
PY
    rm -f "$tmp/r.json"
  done
done
