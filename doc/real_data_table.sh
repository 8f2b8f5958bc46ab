#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# Meshes every supported file of the shared data set with the CLI and prints a markdown table
# (file, exit code, status, output, genus, the ideal union's genus for a union, triangles, accuracy,
# iterations, time).
# Usage: doc/real_data_table.sh BUILD_DIR DATA_DIR [FILE...]
# With FILEs (names under DATA_DIR, e.g. swc/snt_AA0002.swc), only their rows are made.
set -u
build=${1:-build}; data=${2:-../shared/data}
shift 2 2>/dev/null || shift $#
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
echo "| file | exit | status | output | genus | ideal genus | triangles | mean / p95 rel. deviation, stage 1 | final | iterations | union ms | total ms |"
echo "|---|---|---|---|---|---|---|---|---|---|---|---|"
files=()
for f in "$@"; do files+=("$data/$f"); done
[ ${#files[@]} -gt 0 ] || files=("$data"/swc/*.swc "$data"/swc/*.asc "$data"/vessels/*.swc "$data"/vessels/*.vtp "$data"/vessels/*.vtk \
                                 "$data"/vessels/*.xml "$data"/vessels/*.node "$data"/vessels/*_edges.csv)
for f in "${files[@]}"; do
  [ -e "$f" ] || continue
  "$build/bin/cgal_tubes" mesh "$f" -o "$tmp/out.off" --report "$tmp/r.json" --quiet > "$tmp/log" 2>&1
  rc=$?
  # One row's figures from the report, read with a JSON parser (the report's layout may change):
  # status | output | genus | ideal genus (unions: certain, not certain, not evaluated) | triangles | stage-1 accuracy | final accuracy | iterations | union ms | total ms.
  row=$(python3 - "$tmp/r.json" <<'PY' 2>/dev/null
import json,sys
r=json.load(open(sys.argv[1]))
def f(a):  # the larger of the two directions
  if not a: return ""
  m=max(a["mesh_to_ideal_rel"]["mean"], a["ideal_to_mesh_rel"]["mean"])
  p=max(a["mesh_to_ideal_rel"]["p95"], a["ideal_to_mesh_rel"]["p95"])
  return "%.3f / %.3f" % (m, p)
ref=r.get("refinement") or {}
if ref.get("input_self_intersects"): it="not run (the mesh intersects itself)"
else: it="%s%s" % (ref.get("iterations", ""), "" if ref.get("converged", True) else " (not converged)")
t=r.get("timings_ms", {})
comps=(r.get("validation") or {}).get("components") or []
genus=" ".join(str(c.get("genus", "")) for c in comps) if len(comps) <= 4 else "%d components" % len(comps)
tri=(r.get("counts") or {}).get("triangulation", {}).get("faces", "")
ms=lambda k: "" if k not in t else str(int(t[k]))
u=r.get("union") or {}
if r.get("output") != "union" or "ideal_genus_evaluated" not in u: ideal=""
elif not u["ideal_genus_evaluated"]: ideal="not evaluated (%d balls)" % u.get("ideal_balls", 0)
else: ideal="%s (%s)" % (" ".join(str(g) for g in u.get("ideal_genera", [])) if len(u.get("ideal_genera", [])) <= 4 else "%d components" % len(u["ideal_genera"]),
                          "certain" if u.get("ideal_genus_certain") else "not certain")
print(" | ".join([r["status"], r.get("output", "simplex"), genus, ideal, str(tri),
                  f(r.get("initial_accuracy")) or f(r.get("accuracy")),
                  f(r.get("accuracy")) if r.get("initial_accuracy") else "", it, ms("union"), ms("total")]))
PY
)
  # No report (the input was refused): the last line of the log says why.
  [ -n "$row" ] || row="$(tail -1 "$tmp/log" | sed "s|$data/||g" | cut -c1-60) | | | | | | | | | "
  echo "| $(basename "$f") | $rc | $row |"
  rm -f "$tmp/r.json"
done
