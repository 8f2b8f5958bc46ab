#!/usr/bin/env python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""Renders the CSVs of benchmark/results/ (written by run_benchmarks.sh) as the generated sections
of doc/benchmarks.md and draws the plots of doc/ with gnuplot.

Usage: benchmark/render_benchmarks.py RESULTS_DIR DOC_MD [--no-plots]

Only the blocks between `<!-- BEGIN generated:NAME -->` and `<!-- END generated:NAME -->` are
replaced (the rest of the file, e.g. the section "Where the time goes", is left as it is); a block
missing from the file is inserted before the heading "## Where the time goes"."""

import csv
import math
import os
import re
import shutil
import subprocess
import sys
import tempfile

PAPER = {"DS1": dict(vtx=950, pol=477, t_i=28, t_r=25, n=40), "DS2": dict(vtx=24199, pol=48394, t_i=527, t_r=1738, n=10)}


def read_csv(path):
    if not os.path.exists(path):
        return []
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def read_meta(path):
    meta = {}
    if os.path.exists(path):
        for line in open(path):
            if "=" in line:
                k, v = line.rstrip("\n").split("=", 1)
                meta[k] = v
    return meta


def num(v):
    try:
        return float(v)
    except (TypeError, ValueError):
        return None


def fmt(v, digits=3):
    x = num(v)
    if x is None:
        return str(v) if v not in (None, "") else "-"
    if x != x:
        return "-"
    if abs(x) >= 100:
        return "%.0f" % x
    return "%.*g" % (digits, x)


def table(header, rows):
    out = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    out += ["| " + " | ".join(str(c) for c in r) + " |" for r in rows]
    return "\n".join(out)


def fit_exponent(points):
    """Least-squares slope of log(y) against log(x)."""
    pts = [(math.log(x), math.log(y)) for x, y in points if x and y and x > 0 and y > 0]
    if len(pts) < 2:
        return None
    mx = sum(p[0] for p in pts) / len(pts)
    my = sum(p[1] for p in pts) / len(pts)
    sxx = sum((p[0] - mx) ** 2 for p in pts)
    return sum((p[0] - mx) * (p[1] - my) for p in pts) / sxx if sxx > 0 else None


def fit_line(points):
    """(a, b) of log(y) = a + b log(x) by least squares, or None."""
    b = fit_exponent(points)
    if b is None:
        return None
    pts = [(math.log(x), math.log(y)) for x, y in points if x > 0 and y > 0]
    a = sum(p[1] for p in pts) / len(pts) - b * sum(p[0] for p in pts) / len(pts)
    return a, b


# ---- sections ---------------------------------------------------------------------------------

def section_table2(rows):
    if not rows:
        return "Not run."
    out = []
    body = []
    for r in rows:
        p = PAPER["DS1" if r["dataset"].startswith("DS1") else "DS2"]
        body.append([r["dataset"] + (" (CLI defaults)" if r["run"] == "cli_defaults" else ""),
                     "%s / **%s**" % (r["vertices"], p["vtx"]),
                     "%s faces, %s triangles / **%s**" % (r["polygons"], r["triangles"], p["pol"]),
                     "%s / **%s**" % (fmt(r["t_i_ms"]), p["t_i"]),
                     "%s / **%s**" % (fmt(r["t_r_ms"]), p["t_r"]),
                     "%s of at most %s (%s) / **%s**" % (r["iterations"], r["max_iterations"],
                                                         "converged" if r["converged"] == "yes" else "limit", p["n"]),
                     r["status"], fmt(max(num(r["m2i_mean_rel"]) or 0, num(r["i2m_mean_rel"]) or 0)),
                     fmt(max(num(r["m2i_p95_rel"]) or 0, num(r["i2m_p95_rel"]) or 0)),
                     fmt(r["total_ms"]), fmt(r["end_to_end_ms"]) if num(r["end_to_end_ms"]) else "-"])
    out.append(table(["data set", "vertices (ours / paper)", "polygons (ours / paper)", "t_i ms (ours / paper)",
                      "t_r ms per iteration (ours / paper)", "iterations (ours / paper)", "status", "mean dev",
                      "p95 dev", "total ms", "end to end ms"], body))
    out.append("""
- `t_i` = thinning + initial mesh (stage 1 with its validity repair); `t_r` = the refinement stage's
  time / iterations run (its self-intersection checks included); both from `timings_ms`. The paper's
  figures are on 2005 hardware. Our runs stop when converged, so "iterations" may be below the paper's.
- The paper counts polygons inconsistently: DS1's 477 is the simplex mesh's faces (V/2 + 2), DS2's
  48394 = 2V - 4 is a triangle count; both of ours are given.
- DS1-like is the `ds1` fixture (8 branches, 64 samples) and DS2-scale a random Murray tree of 693
  branches and 2680 samples (`bench_trees.h`, seed 1): same sizes as the paper's, **not the same
  geometry** (the paper's data are not available).
- `end to end` (full mode only): SWC written, read back with `read_centerline`, meshed with the
  command line's defaults (at most 100 iterations), OFF written, in one process; a separate run
  from the row's other figures, so on a loaded machine it can even be below the row's `total ms`.""")
    return "\n".join(out)


def section_furcations(rows):
    if not rows:
        return "Not run."
    valid = [r for r in rows if r["valid"] == "yes"]
    clean = [r for r in rows if r["overlapping_input"] == "no"]
    within = [r for r in valid if num(r["mean_rel"]) <= 0.03 and num(r["p95_rel"]) <= 0.10]
    invalid = [r for r in rows if r["valid"] != "yes"]
    out = []
    worst = max(valid, key=lambda r: num(r["mean_rel"])) if valid else None
    worst95 = max(valid, key=lambda r: num(r["p95_rel"])) if valid else None
    worstmax = max(valid, key=lambda r: num(r["max_rel"])) if valid else None
    out.append("**%d of %d cases valid** (%d of the %d whose input does not overlap itself); %d of the valid ones "
               "within the compact accuracy targets (mean <= 0.03, p95 <= 0.10)." %
               (len(valid), len(rows), len([r for r in clean if r["valid"] == "yes"]), len(clean), len(within)))
    if invalid:
        out.append("\n**INVALID cases:**\n")
        out.append(table(["case", "order", "angle", "ratio", "distance", "overlapping input", "status"],
                         [[r["case"], r["order"], fmt(r["angle_deg"]), fmt(r["ratio"]), fmt(r["distance"]),
                           r["overlapping_input"], "**%s**" % r["status"]] for r in invalid]))
    if valid:
        def avg(k):
            return sum(num(r[k]) for r in valid) / len(valid)
        out.append("")
        out.append(table(["over the valid cases", "mean dev", "p95 dev", "max dev", "triangles", "min angle (deg)",
                          "time ms", "iterations"],
                         [["average", fmt(avg("mean_rel")), fmt(avg("p95_rel")), fmt(avg("max_rel")),
                           fmt(avg("triangles")), fmt(avg("min_angle")), fmt(avg("total_ms")), fmt(avg("iterations"))],
                          ["worst", "%s (case %s)" % (fmt(worst["mean_rel"]), worst["case"]),
                           "%s (case %s)" % (fmt(worst95["p95_rel"]), worst95["case"]),
                           "%s (case %s)" % (fmt(worstmax["max_rel"]), worstmax["case"]),
                           fmt(max(num(r["triangles"]) for r in valid)), fmt(min(num(r["min_angle"]) for r in valid)),
                           fmt(max(num(r["total_ms"]) for r in valid)), fmt(max(num(r["iterations"]) for r in valid))]]))
    outside = sorted([r for r in valid if r not in within], key=lambda r: -num(r["mean_rel"]))
    if outside:
        out.append("\nValid but outside the compact targets (worst first):\n")
        out.append(table(["case", "order", "angle", "ratio", "distance", "overlapping input", "triangles", "mean dev",
                          "p95 dev", "max dev", "min angle"],
                         [[r["case"], r["order"], fmt(r["angle_deg"]), fmt(r["ratio"]), fmt(r["distance"]),
                           r["overlapping_input"], r["triangles"], fmt(r["mean_rel"]), fmt(r["p95_rel"]),
                           fmt(r["max_rel"]), fmt(r["min_angle"])] for r in outside[:15]]))
    out.append("""
Each case (`bench_trees.h`, `furcation_case`): a trunk of radius 1 whose end furcates into `order`
children at `angle` from it, evenly spread in azimuth, of radius `ratio`; the first child is
`distance` trunk radii long and furcates again the same way. Cases by Latin hypercube (ratio and
distance log-uniform, seed 1), meshed with the defaults (compact, at most 100 iterations).
"overlapping input": non-adjacent tubes of the case meet, or siblings still meet along their far
halves (no tube mesh without a union represents such input). Deviations are relative to the local
radius, in the larger of both directions. All rows: `benchmark/results/furcations.csv`.""")
    return "\n".join(out)


def scaling_rows(rows, meta):
    by = {}
    for r in rows:
        by[int(r["branches_asked"])] = r
    unfinished = {}
    for item in meta.get("scaling_unfinished", "").split():
        n, why = item.split(":", 1)
        unfinished[int(n)] = why
    return by, unfinished


def section_scaling(rows, meta):
    by, unfinished = scaling_rows(rows, meta)
    if not by and not unfinished:
        return "Not run."
    body = []
    for n in sorted(set(by) | set(unfinished)):
        if n in by:
            r = by[n]
            other = num(r["total_ms"]) - sum(num(r[k]) or 0 for k in ("thinning_ms", "initial_mesh_ms", "refinement_ms",
                                                                        "validation_ms", "accuracy_ms"))
            body.append([n, r["branches"], r["samples"], r["vertices"], r["status"], fmt(r["thinning_ms"]),
                         fmt(r["initial_mesh_ms"]), fmt(r["validation_ms"]), fmt(r["accuracy_ms"]), fmt(other),
                         fmt(r["total_ms"]),
                         "%.0f" % (num(r["peak_rss_kb"]) / 1024)])
        else:
            body.append([n, "-", "-", "-", "**did not finish: %s**" % unfinished[n].replace("_", " ")] + ["-"] * 7)
    out = [table(["branches asked", "branches", "samples", "vertices", "status", "thinning ms",
                  "initial mesh ms (repair included)", "validation ms", "accuracy ms", "other ms", "total ms",
                  "peak RSS MiB"], body)]
    lines = []
    for key in ("initial_mesh_ms", "validation_ms", "accuracy_ms", "total_ms"):
        for lo, hi in ((1000, 100000), (100, 1000000)):
            pts = [(num(by[n]["vertices"]) and n, num(by[n][key])) for n in by if lo <= n <= hi and by[n]["status"] == "success"]
            if len(pts) >= 2 and all(lo <= n <= hi for n, _ in pts):
                sizes = sorted(n for n, _ in pts)
                b = fit_exponent(pts)
                lines.append("- `%s`: exponent **%.2f** (log-log least squares over %s branches)" %
                             (key, b, ", ".join(str(s) for s in sizes)))
                break
    out.append("\nFitted exponents (time ~ branches^e):\n")
    out.append("\n".join(lines) if lines else "- fewer than two finished sizes")
    out.append("""
Random Murray trees (`bench_trees.h`, `murray_tree`, seed 1, 4 samples per branch as the issue's
20 000-branch tree), stage 1 + validation + accuracy (`--iterations 0`; "other" = total minus the
listed stages, i.e. what `Tube_mesher::run` does untimed: `choose_output_triangulation` and the overlap
check before the union), each size in its own
process (`bench_tubes scaling`) so that the peak RSS (getrusage `ru_maxrss`) is that size's; each size
under a time cap (`timeout`) and an address-space limit of 8 GiB (`ulimit -v`). All rows:
`benchmark/results/scaling.csv`.""")
    return "\n".join(out)


def baseline_ratios(rows):
    """Per fixture and baseline method: triangles and time needed to reach ours (compact), by a
    log-log fit of the method's runs (mean deviation against triangles; time against triangles)."""
    out = []
    fixtures = []
    for r in rows:
        if r["fixture"] not in fixtures:
            fixtures.append(r["fixture"])
    for fx in fixtures:
        ours = [r for r in rows if r["fixture"] == fx and r["method"] == "ours_compact"]
        if not ours:
            continue
        o = ours[0]
        target = num(o["mean_rel"])
        for m in ("mesh_3", "alpha_wrap"):
            runs = [r for r in rows if r["fixture"] == fx and r["method"] == m]
            if len(runs) < 2:
                continue
            acc = fit_line([(num(r["triangles"]), num(r["mean_rel"])) for r in runs])
            tim = fit_line([(num(r["triangles"]), num(r["time_ms"])) for r in runs])
            best = min(runs, key=lambda r: num(r["mean_rel"]))
            need = None
            if acc and acc[1] < 0:
                need = math.exp((math.log(target) - acc[0]) / acc[1])
            t_need = math.exp(tim[0] + tim[1] * math.log(need)) if need and tim else None
            reached = any(num(r["mean_rel"]) <= target for r in runs)
            out.append(dict(fixture=fx, method=m, ours_tri=num(o["triangles"]), ours_mean=target,
                            ours_ms=num(o["time_ms"]), best_mean=num(best["mean_rel"]), best_tri=num(best["triangles"]),
                            best_ms=num(best["time_ms"]), need=need, t_need=t_need, reached=reached))
    return out


def section_baselines(rows):
    if not rows:
        return "Not run."
    out = [table(["fixture", "method", "c", "triangles", "closed", "time ms", "mean dev", "p95 dev", "max dev"],
                 [[r["fixture"], r["method"], fmt(r["c"]), r["triangles"], r["closed"], fmt(r["time_ms"]),
                   fmt(r["mean_rel"]), fmt(r["p95_rel"]), fmt(r["max_rel"])] for r in rows])]
    ratios = baseline_ratios(rows)
    if ratios:
        out.append("\nTo reach our compact mesh's mean deviation (log-log fit of each method's runs; "
                   "\"extrapolated\" when no run of the method got there):\n")
        out.append(table(["fixture", "method", "ours: triangles / mean dev / ms", "triangles needed", "x ours",
                          "time needed ms", "x ours"],
                         [[q["fixture"], q["method"], "%s / %s / %s" % (fmt(q["ours_tri"]), fmt(q["ours_mean"]), fmt(q["ours_ms"])),
                           (fmt(q["need"]) + ("" if q["reached"] else " (extrapolated)")) if q["need"] else "no fit",
                           ("**%.1f**" % (q["need"] / q["ours_tri"])) if q["need"] else "-",
                           fmt(q["t_need"]) if q["t_need"] else "-",
                           ("%.2f" % (q["t_need"] / q["ours_ms"])) if q["t_need"] and q["ours_ms"] else "-"]
                          for q in ratios]))
    out.append("""
- `ours_compact` / `ours_fine`: `make_tube_mesh` with the defaults at that preset (c = 1 / 2 only
  labels them); time = the report's total minus the accuracy, validation included.
- `mesh_3`: `CGAL::make_mesh_3` on `Labeled_mesh_domain_3::create_implicit_mesh_domain` of the
  union's signed distance (`Ideal_tube_surface::signed_distance`), facet angle 25, facet size c x the
  local radius and facet distance c/20 x it (a sizing field, graded like ours), no perturbation or
  exudation; the surface is the complex's boundary facets. Its time includes the tetrahedra.
- `alpha_wrap`: `CGAL::alpha_wrap_3` on points sampled on the ideal surface (10 per alpha^2 of
  area, sampling time included), alpha = c x the smallest radius, offset alpha/30.
- Accuracy of every row by our own code (`compute_tube_accuracy`, 20000 samples each way, relative to
  the local radius); the baselines are not validated (only `closed` is checked).""")
    return "\n".join(out)


def section_targets(t2, scaling, meta):
    by, unfinished = scaling_rows(scaling, meta)
    ds2 = [r for r in t2 if r["dataset"].startswith("DS2") and r["run"] == "paper_n"]
    cli = [r for r in t2 if r["dataset"].startswith("DS2") and r["run"] == "cli_defaults"]
    rows = []

    def verdict(value, limit, unit, lower_is_better=True, fmt_value=None):
        if value is None:
            return ["-", "not measured"]
        ok = value <= limit if lower_is_better else value >= limit
        fv = fmt_value(value) if fmt_value else fmt(value) + unit
        return [fv, ("**met**" if ok else "**missed**") + " (%.2fx the target)" % (value / limit)]

    e2e = num(cli[0]["end_to_end_ms"]) / 1000 if cli else None
    rows.append(["DS2-scale end to end <= 1.5 s"] + verdict(e2e, 1.5, " s") +
                ([""] if cli else ["full mode only"]))
    # Single runs on a shared machine: the best of the DS2 rows (paper's n, CLI defaults).
    every = ds2 + cli
    t_i = min(num(r["t_i_ms"]) for r in every) / 1000 if every else None
    rows.append(["DS2-scale stage 1 <= 0.2 s"] + verdict(t_i, 0.2, " s") + ["t_i of Table 2, best of its DS2 rows"])
    per10k = min(num(r["t_r_ms_per_10k_vertices"]) for r in every) if every else None
    rows.append(["refinement iteration <= 10 ms per 10 000 vertices"] + verdict(per10k, 10, " ms") +
                ["DS2-scale, t_r / vertices x 10^4, best of its DS2 rows"])
    n20 = [r for r in meta.get("scaling_20k", "").split(",") if r]
    v20 = num(meta.get("scaling_20k_total_ms")) / 1000 if num(meta.get("scaling_20k_total_ms")) else None
    rows.append(["20 000-branch tree end to end <= 30 s"] + verdict(v20, 30, " s") +
                [meta.get("scaling_20k_note", "full mode only")])
    big = by.get(1000000)
    if big:
        gib = num(big["peak_rss_kb"]) / 1024 / 1024
        rows.append(["10^6 branches completes within 8 GiB", "%s, %.2f GiB" % (big["status"], gib),
                     ("**met**" if big["status"] == "success" and gib <= 8 else "**missed**"), ""])
    else:
        rows.append(["10^6 branches completes within 8 GiB", unfinished.get(1000000, "not run").replace("_", " "),
                     "**missed**" if 1000000 in unfinished else "not measured", "full mode only"])
    pts = [(n, num(by[n]["total_ms"])) for n in by if 1000 <= n <= 100000 and by[n]["status"] == "success"]
    b = fit_exponent(pts)
    span = ", ".join(str(n) for n, _ in sorted(pts))
    if b is not None:
        full = 100000 in by
        rows.append(["time exponent <= 1.15 from 10^3 to 10^5", "%.2f" % b,
                     ("**met**" if b <= 1.15 else "**missed**") + " (%+.2f)" % (b - 1.15),
                     "over %s branches%s" % (span, "" if full else " only (10^5 not run or not finished)")])
    else:
        rows.append(["time exponent <= 1.15 from 10^3 to 10^5", "-", "not measured", ""])
    # The accuracy of the run with the command line's defaults when there is one (refined to convergence).
    acc_row = cli or ds2
    v = num(acc_row[0]["vertices"]) if acc_row else None
    if acc_row:
        mean = max(num(acc_row[0]["m2i_mean_rel"]), num(acc_row[0]["i2m_mean_rel"]))
        p95 = max(num(acc_row[0]["m2i_p95_rel"]), num(acc_row[0]["i2m_p95_rel"]))
        ok = v <= 1.5 * 24199 and mean <= 0.03 and p95 <= 0.10
        rows.append(["DS2 <= 1.5 x 24 199 vertices (compact), within mean 0.03 / p95 0.10",
                     "%d vertices (%.2fx the paper's), mean %s, p95 %s" % (v, v / 24199, fmt(mean), fmt(p95)),
                     ("**met**" if ok else "**missed**") + " (%.2fx the 36 299 allowed)" % (v / 36298.5),
                     "CLI defaults run" if cli else "after the paper's 10 iterations"])
    rows.append(["every file of ../shared/data that meshes today <= 15 s", "-", "not measured by this suite",
                 "see real-data.md (`doc/real_data_table.sh`)"])
    rows.append([".ci/run from a clean clone <= 20 min", "-", "not measured by this suite", "the coordinator's CI run"])
    return table(["target (issue 15)", "measured", "verdict", "note"], rows)


def section_setup(meta):
    lines = ["- **Commit:** `%s`; run %s in **%s mode**, %s s for the whole command (build excluded)." %
             (meta.get("commit", "?"), meta.get("date", "?"), meta.get("mode", "?"), meta.get("runtime_s", "?")),
             "- **Machine:** %s. **Shared with other jobs** (load `uptime` before: %s; after: %s): times are "
             "indicative only; the counts, accuracies and statuses are deterministic." %
             (meta.get("machine", "?"), meta.get("load_before", "?"), meta.get("load_after", "?")),
             "- **Command:** `benchmark/run_benchmarks.sh %sBUILD_DIR`" % ("--quick " if meta.get("mode") == "quick" else "")]
    if meta.get("extra"):
        lines.append("- **Besides:** " + meta["extra"])
    return "\n".join(lines)


def section_plots(meta):
    return ("![accuracy against triangles](benchmark-accuracy.png)\n\n![time against size](benchmark-scaling.png)\n\n"
            "Drawn by `benchmark/render_benchmarks.py` with gnuplot from the CSVs of this run (commit `%s`)." %
            meta.get("commit", "?"))


# ---- plots ------------------------------------------------------------------------------------

def plots(results, doc_dir, meta, baselines, scaling):
    stamp = "commit %s, %s, %s" % (meta.get("commit", "?"), meta.get("date", "?"), meta.get("machine", "?"))
    stamp = stamp.replace('"', "'")
    data = tempfile.mkdtemp(prefix="cgal_tubes_plots_")
    series = []
    for fx in sorted(set(r["fixture"] for r in baselines)):
        for m in ("ours_compact+ours_fine", "mesh_3", "alpha_wrap"):
            runs = [r for r in baselines if r["fixture"] == fx and r["method"] in m.split("+")]
            if not runs:
                continue
            name = "%s_%s.dat" % (fx, m.split("+")[0].replace("ours_compact", "ours"))
            with open(os.path.join(data, name), "w") as f:
                for r in sorted(runs, key=lambda r: num(r["triangles"])):
                    f.write("%s %s\n" % (r["triangles"], r["mean_rel"]))
            series.append((os.path.join(data, name), "%s, %s" % (m.split("+")[0].replace("ours_compact", "ours"), fx)))
    gp = ['set terminal pngcairo size 1000,700 noenhanced', 'set logscale xy', 'set grid',
          'set key outside right', 'set bmargin 5', 'set label 1 "%s" at screen 0.01,0.012 font ",8"' % stamp]
    if series:
        gp += ['set output "%s"' % os.path.join(doc_dir, "benchmark-accuracy.png"),
               'set title "Mean deviation / local radius against triangles (lower left is better)"',
               'set xlabel "triangles"', 'set ylabel "mean deviation / local radius (larger direction)"',
               "plot " + ", ".join('"%s" using 1:2 with linespoints title "%s"' % s for s in series)]
    pts = sorted((int(r["branches_asked"]), r) for r in scaling)
    if pts:
        path = os.path.join(data, "scaling.dat")
        with open(path, "w") as f:
            for n, r in pts:
                f.write("%s %s %s %s %s\n" % (r["branches"], r["initial_mesh_ms"], r["validation_ms"], r["total_ms"],
                                              num(r["peak_rss_kb"]) / 1024))
        gp += ['set output "%s"' % os.path.join(doc_dir, "benchmark-scaling.png"),
               'set title "Stage 1 + validation on random Murray trees (one process per size)"',
               'set xlabel "branches"', 'set ylabel "time (ms)"', 'set y2label "peak RSS (MiB)"',
               'set logscale y2', 'set y2tics',
               'plot "%s" using 1:2 w lp title "initial mesh", "%s" using 1:3 w lp title "validation", '
               '"%s" using 1:4 w lp title "total", "%s" using 1:5 axes x1y2 w lp dt 2 title "peak RSS (right)"'
               % (path, path, path, path)]
    try:
        subprocess.run(["gnuplot"], input="\n".join(gp) + "\n", text=True, check=True)
    finally:
        shutil.rmtree(data, ignore_errors=True)


# ---- the markdown file ------------------------------------------------------------------------

def replace_block(text, name, heading, body):
    block = "<!-- BEGIN generated:%s -->\n%s\n\n%s\n<!-- END generated:%s -->" % (name, heading, body.strip(), name)
    pattern = re.compile(r"<!-- BEGIN generated:%s -->.*?<!-- END generated:%s -->" % (name, name), re.S)
    if pattern.search(text):
        return pattern.sub(lambda _: block, text)
    anchor = text.find("## Where the time goes")
    if anchor < 0:
        return text.rstrip() + "\n\n" + block + "\n"
    return text[:anchor] + block + "\n\n" + text[anchor:]


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    results, doc = sys.argv[1], sys.argv[2]
    meta = read_meta(os.path.join(results, "meta.txt"))
    t2 = read_csv(os.path.join(results, "table2.csv"))
    fu = read_csv(os.path.join(results, "furcations.csv"))
    sc = read_csv(os.path.join(results, "scaling.csv"))
    bl = read_csv(os.path.join(results, "baselines.csv"))
    text = open(doc).read() if os.path.exists(doc) else "# Benchmarks\n\n## Where the time goes\n"
    for name, heading, body in [
            ("setup", "## Setup of the issue-15 suite", section_setup(meta)),
            ("targets", "## Targets (issue 15)", section_targets(t2, sc, meta)),
            ("table2", "## The paper's Table 2", section_table2(t2)),
            ("furcations", "## Furcation benchmark", section_furcations(fu)),
            ("scaling", "## Scaling", section_scaling(sc, meta)),
            ("baselines", "## Baselines on the same ideal surface", section_baselines(bl)),
            ("plots", "## Plots", section_plots(meta))]:
        text = replace_block(text, name, heading, body)
    open(doc, "w").write(text)
    if "--no-plots" not in sys.argv:
        plots(results, os.path.dirname(os.path.abspath(doc)), meta, bl, sc)


if __name__ == "__main__":
    main()
