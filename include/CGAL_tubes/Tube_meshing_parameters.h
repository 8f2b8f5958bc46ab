// Copyright (c) 2026 CGAL_tubes developers.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_TUBES_TUBE_MESHING_PARAMETERS_H
#define CGAL_TUBES_TUBE_MESHING_PARAMETERS_H

// Every knob of the pipeline, with its default, in one place: `make_tube_mesh()` without
// parameters, the command line and the presets all start from `Tube_meshing_parameters()`.

#include <CGAL_tubes/Initial_mesh_parameters.h>
#include <CGAL_tubes/Refinement_parameters.h>
#include <CGAL_tubes/Segmentation_parameters.h>
#include <CGAL_tubes/Thinning_parameters.h>

#include <cstddef>
#include <functional>
#include <stdexcept>
#include <string>

namespace CGAL_tubes {

/*!
  \brief Every parameter of the pipeline, grouped by stage, at the values `make_tube_mesh()` and
  the command line use by default: each stage's defaults are those of its own parameters
  (`Thinning_parameters`, `Initial_mesh_parameters`, `Refinement_parameters`, documented there),
  so a stage function called alone and the pipeline run alike.

  Each named parameter of `make_tube_mesh()` overrides one member (see parameters.h);
  `meshing_parameters(p)` seeds them all from `p`.
*/
struct Tube_meshing_parameters
{
  Thinning_parameters thinning;
  Initial_mesh_parameters initial_mesh;
  Refinement_parameters refinement;      ///< `refinement.iterations == 0` skips stage 2
  /// Stage 2 pulls each vertex along its normal only (no tangential drift into creases).
  bool external_force_normal_only = true;
  /*!
    Stage 2 fits the surface, not its vertices, to the ideal surface
    (`Centerline_external_force::begin_iteration()`): on the furcation suite it lowers the mean
    deviation by about a quarter where pinning the vertices on the surface gains almost nothing
    (doc/benchmarks.md). false: each vertex is pulled to its closest point, lifted by
    `initial_mesh.outward_offset`.
  */
  bool fit_surface = true;
  /*!
    The output's diagonals follow the ideal surface (`Ideal_surface_triangle_deviation`, see
    `triangulate_tube_mesh()`) instead of the best shapes alone, and stage 2 fits those triangles
    (`Centerline_external_force::set_near_surface_fit()`); the minimum angle stays that of the
    shape-only triangulation. On the furcation suite, refined at the compact resolution, the mean
    deviation halves and the largest drops from 0.42 to 0.25 radii: shape-only diagonals cross the
    creases between neighbouring branches and bridge them (doc/benchmarks.md). Validity first:
    where those triangles of the initial mesh intersect each other, or those of the result do and
    the shape-only ones do not, the shape-only ones are used (`Tube_meshing_report::triangulation`).
  */
  bool triangulate_near_surface = true;
  /*!
    Stage 2 refines a mesh that intersects itself where the input's own tubes overlap (crossing
    branches, siblings running into each other, a second soma): the intersections between faces
    of overlapping parts (those the crossing diagnosis explains) are allowed, every other is
    guarded against as strictly as on any mesh, so the union of the overlapping tubes that
    follows starts from refined tubes. false: such a mesh is handed back unmoved
    (`Refinement_report::input_self_intersects`).
  */
  bool refine_overlaps = true;
  /*!
    Where stage 2 refines overlapping tubes (`refine_overlaps`), each tube is pulled to its own
    round cones and those of its end junctions, as if the tubes it overlaps were not there, and
    the union step resolves the overlap afterwards. false: every tube is pulled to the union of
    all cones, which folds the walls of one tube that lie inside another.
  */
  bool overlap_force_per_link = true;
  /*!
    Stage 2 pulls to a segmentation volume where one is given (`segmentation.volume`;
    `Segmentation_external_force`, the centerline force where its search finds nothing), and the
    report measures the distance to its surface before and after (`Tube_meshing_report::segmentation`).
  */
  Segmentation_parameters segmentation;

  /*!
    Where the input's own tubes overlap (branches crossing, siblings running into each other, a
    branch folding back, a second tree inside the first) and the output triangulation intersects
    itself there, output the union of the tubes instead: CGAL's exact autorefinement of the
    triangles, enclosed cavities removed, labels kept (`Tube_meshing_report::overlap_union`; the
    report's `output` becomes "union": only the triangles are valid then). false: such inputs end
    in `Tube_meshing_status::CROSSING_BRANCHES`, the link pairs named.
  */
  bool unite_overlaps = true;
  /*!
    Where the result at the compact resolution is a refusal a finer mesh may lift, mesh once more
    at the "fine" resolution (`set_tube_resolution()`, every other parameter and every check
    unchanged) and keep that result if it is a success (`Tube_meshing_report::resolution_retry`).
    Those refusals: `Tube_meshing_status::MISSES_INPUT` (a valid output that leaves out a feature
    thinner than the compact rings' sag, e.g. the cap of a short thin leaf pulled in by the
    surface fit) and a union refused because its genus is not the ideal union's certain genus
    (`Tube_union_report::genus_refused`: a crossing too shallow for the mesh to reach, e.g. 0.025
    radii deep between 8-vertex rings). Never more than once; only at the compact preset
    (`has_tube_resolution()`): not when the resolution is fine or has members of the caller's
    own, and `make_tube_mesh()`'s named parameter `resolution` turns it off unless `fine_retry`
    is given too. false: the first result is returned.
  */
  bool fine_retry = true;
  /// Measure the distances between the output and the ideal surface (`Tube_meshing_report::accuracy`).
  bool compute_accuracy = true;
  /*!
    The representation check (`Tube_representation_check`): a valid output is a success only when
    every sample centre of the input lies inside it or outside by at most this many local radii;
    else `Tube_meshing_status::MISSES_INPUT`. Default 1: every input ball (at its local scale)
    still meets the output; a represented tube's centre lies about a radius deep, and a part of
    the input the output leaves out lies outside by more. Negative: off.
  */
  double representation_tolerance = 1.0;
  /// Validity first: rounds of removing the cross-sections where the initial mesh intersects
  /// itself although the input's tubes do not overlap there (0 turns the repair off); counted
  /// again after a round that made a corner a junction, up to twice this (manual, section 5).
  std::size_t repair_rounds = 8;
  std::size_t accuracy_samples = 20000;  ///< per direction
  unsigned random_seed = 0;              ///< of the accuracy's surface samples
  /*!
    Output caps (0: none). Stage 1 does not start when its estimate exceeds `max_simplex_vertices`,
    or twice that (a simplex mesh of V vertices triangulates into 2V - 4 triangles) exceeds
    `max_triangles`. The estimate is from below (2m simplex vertices per ring of m, one ring per
    thinned sample, a junction one per incident link; the real count is 1 to 2.5 times it): a cap
    it exceeds is exceeded for sure. The real counts are checked again after stage 1 and after
    the triangulation. A breach ends with `Tube_meshing_status::OUTPUT_LIMIT_EXCEEDED` and empty
    meshes. 5 million simplex vertices (~10 million triangles, a few GB with the validation) is
    far above every public data set meshed so far.
  */
  std::size_t max_simplex_vertices = 5000000;
  std::size_t max_triangles = 10000000;  ///< see `max_simplex_vertices`
  /// Called after each refinement iteration (progress display); may be empty.
  std::function<void(const Refinement_iteration_stats&)> progress;
};

/*!
  \brief Sets the resolution of `p` to a named preset, leaving every other member as it is:
  "compact" (the default: 8-vertex rings, up to 12 on the thickest vessels, cross-sections at
  least one radius apart; about the paper's polygon counts) or "fine" (24-vertex rings,
  cross-sections at least half a radius apart: about 4 to 7 times the vertices; refined, a third
  of the compact mean deviation on the furcation suite).
  \throws std::invalid_argument for another name
*/
inline void set_tube_resolution(Tube_meshing_parameters& p, const std::string& name)
{
  const Tube_meshing_parameters defaults;
  if(name == "compact")
  {
    p.initial_mesh.relative_chord_tolerance = defaults.initial_mesh.relative_chord_tolerance;
    p.initial_mesh.absolute_chord_tolerance = defaults.initial_mesh.absolute_chord_tolerance;
    p.thinning.min_spacing_factor = defaults.thinning.min_spacing_factor;
    p.initial_mesh.straight_stretch_tolerance = defaults.initial_mesh.straight_stretch_tolerance;
    return;
  }
  if(name == "fine")
  {
    p.initial_mesh.relative_chord_tolerance = 0.0086; // m = ceil(pi / acos(1 - eps)) = 24
    p.initial_mesh.absolute_chord_tolerance = 0;
    p.thinning.min_spacing_factor = 0.5;
    p.initial_mesh.straight_stretch_tolerance = -1; // a ring on every kept cross-section
    return;
  }
  throw std::invalid_argument("unknown resolution preset '" + name + "' (compact, fine)");
}

/*!
  \brief Whether the resolution of `p` is that of the named preset (`set_tube_resolution()`):
  the members the preset sets are equal to its values.
*/
inline bool has_tube_resolution(const Tube_meshing_parameters& p, const std::string& name)
{
  Tube_meshing_parameters q = p;
  set_tube_resolution(q, name);
  return q.initial_mesh.relative_chord_tolerance == p.initial_mesh.relative_chord_tolerance &&
         q.initial_mesh.absolute_chord_tolerance == p.initial_mesh.absolute_chord_tolerance &&
         q.thinning.min_spacing_factor == p.thinning.min_spacing_factor;
}

/*!
  \brief Returns the default parameters at a named resolution preset (see `set_tube_resolution()`).
  \throws std::invalid_argument for another name
*/
inline Tube_meshing_parameters tube_meshing_preset(const std::string& name)
{
  Tube_meshing_parameters p;
  set_tube_resolution(p, name);
  return p;
}

} // namespace CGAL_tubes

#endif // CGAL_TUBES_TUBE_MESHING_PARAMETERS_H
