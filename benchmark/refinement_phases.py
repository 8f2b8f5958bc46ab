#!/usr/bin/env python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""Where stage 2 (the refinement) spends its CPU time: the samples of a `perf script` dump whose
stack is inside `Deformable_simplex_model` / `refine_simplex_mesh`, grouped by phase (the law of
motion, the guards, the surface fit, the periodic self-intersection checks), and by when they run
(the input's checks, the iterations, the periodic checks, the final check).

Usage (issue 15; the DS2-scale tree of `bench_tubes table2 --full`):

  taskset -c 0 perf record -e cpu-clock -F 500 --call-graph dwarf,48000 -o ds2.data \\
      BUILD/bin/bench_tubes table2 --full --csv=ds2.csv --tmp=BUILD/ds2
  perf script -i ds2.data -F comm,tid,ip,sym > ds2.txt
  benchmark/refinement_phases.py ds2.txt [--run=end_to_end|table2_row|all]

One core (`taskset`) on purpose: TBB then runs every task on the calling thread, so each sample's
stack says which phase it belongs to (on two cores a worker's stack starts at the task, and the
near-surface triangulation of a check cannot be told from the fit's). The shares are of CPU time
(`cpu-clock`), so a shared machine changes them little; the wall time on two cores is about half.
`--run=end_to_end` (default) keeps the samples of the command-line defaults run of `--full` (read
SWC, mesh, write OFF: 31 iterations on DS2), `table2_row` those of the rows' runs, `all` both.
"""

import collections
import sys

# (phase, substrings one frame must all contain), first match wins (most specific first).
RULES = [
    ("finish: keep_min_angle (shape-only smallest angle, rounds)", ["keep_min_angle"]),
    ("input's smallest angle (shape-only triangulation)", ["Refinement_checks", "::min_angle"]),
    ("fit: near-surface triangulation of the fit's triangles", ["near_surface_triangles"]),
    ("fit: samples (cone queries, 3 per fit triangle)", ["sample_facets"]),
    ("fit: normal equations (accumulate_fit)", ["accumulate_fit"]),
    ("fit: vertex signed distances", ["fit_vertex_distances"]),
    ("fit: normals and edge sums", ["fit_normals_and_edge_sums"]),
    ("fit: keep_unmoved", ["keep_unmoved"]),
    ("fit: local cone sets", ["Local_cone_sets"]),
    ("check: box intersection + face-pair test", ["self_intersections_involving"]),
    ("check: box intersection + face-pair test", ["triangle_mesh_self_intersects"]),
    ("check: box intersection + face-pair test", ["does_self_intersect"]),
    ("check: output triangulation (near-surface programme, Surface_mesh)", ["triangulate_polygon_mesh_near_surface"]),
    ("check: output triangulation (near-surface programme, Surface_mesh)", ["triangulate_output"]),
    ("check: bookkeeping (describe, retest_changed)", ["retest_changed"]),
    ("check: bookkeeping (describe, retest_changed)", ["Refinement_checks", "::test"]),
    ("angle guard (fattest face angles)", ["Min_angle_guard"]),
    ("angle guard (fattest face angles)", ["fattest_face_angle"]),
    ("law of motion (propose_steps)", ["propose_steps"]),
    ("vertex geometry (measure_vertices)", ["measure_vertices"]),
    ("fold test (orientation)", ["::folds"]),
    ("fold test (orientation)", ["::orientation"]),
    ("next_candidate", ["next_candidate"]),
    ("local settling", ["Local_settling"]),
    ("local restore", ["restore_locally"]),
]


def wanted(stack, run):
    in_table2 = any(f.endswith("::table2") for f in stack)
    in_row = any("table2_row" in f for f in stack)
    if run == "end_to_end":
        return in_table2 and not in_row
    if run == "table2_row":
        return in_row
    return True


def in_refinement(stack):
    return any("Deformable_simplex_model" in f or "refine_simplex_mesh" in f for f in stack)


def phase(stack):
    for name, subs in RULES:
        for f in stack:
            if all(s in f for s in subs):
                return name
    return "other"


def when(stack):
    if any(f.endswith(">::start") for f in stack):
        return "start (the input's checks)"
    if any(f.endswith(">::finish") for f in stack):
        return "finish (final check, keep_min_angle)"
    if any(f.endswith(">::checked_restore") for f in stack):
        return "periodic checks (check_every)"
    return "iterations (law of motion, guards, fit)"


def stacks(path):
    stack = []
    with open(path, errors="replace") as f:
        for line in f:
            if not line.strip():
                if stack:
                    yield stack
                stack = []
            elif line[0] in "\t ":
                parts = line.strip().split(None, 1)
                stack.append(parts[1] if len(parts) > 1 else "")
            else:
                if stack:
                    yield stack
                stack = []
    if stack:
        yield stack


def main(argv):
    if len(argv) < 2:
        print(__doc__)
        return 2
    run = "end_to_end"
    for a in argv[2:]:
        if a.startswith("--run="):
            run = a.split("=", 1)[1]
    phases, times = collections.Counter(), collections.Counter()
    outside = 0
    for s in stacks(argv[1]):
        if not wanted(s, run):
            continue
        if not in_refinement(s):
            outside += 1
            continue
        phases[phase(s)] += 1
        times[when(s)] += 1
    total = sum(phases.values())
    if total == 0:
        print("no refinement samples (was the dump made with --call-graph dwarf?)")
        return 1
    print(f"samples of the run: {total + outside}, in the refinement: {total} ({100.0 * total / (total + outside):.1f} %)")
    print("\n| phase | share of the refinement |\n|---|---:|")
    for k, v in phases.most_common():
        print(f"| {k} | {100.0 * v / total:.1f} % |")
    print("\n| when | share of the refinement |\n|---|---:|")
    for k, v in times.most_common():
        print(f"| {k} | {100.0 * v / total:.1f} % |")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
