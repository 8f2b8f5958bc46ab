// Copyright (c) 2026 CGAL_tubes developers.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_TUBES_THINNING_PARAMETERS_H
#define CGAL_TUBES_THINNING_PARAMETERS_H

// The options and the report of stage 0, thinning (paper 3.1): on their own, so the worker
// (internal/thinning.h) and the pipeline can use them without the algorithm header.

#include <CGAL_tubes/internal/json.h>

#include <cstddef>
#include <ostream>

namespace CGAL_tubes {

/*! \brief Options of `thin_centerline()`. */
struct Thinning_parameters
{
  /// Influence sphere radius = `influence_factor` x node radius (paper 3.1); must be >= 1 so the
  /// node's own cross-section lies inside its sphere.
  double influence_factor = 1.0;
  /// Relative safety margin of every intersection test: disk radii and sphere radii are scaled by
  /// (1 + margin), so kept cross-sections are separated by a little more than touching.
  double safety_margin = 0.05;
  /*!
    Also drop a sample whose centre is closer than this factor x the larger of the two radii to
    the last kept one (0 = off: the paper removes only intersecting cross-sections). Default 1:
    compactness (paper 3.1), consecutive kept cross-sections at least one radius apart (the
    "compact" resolution; "fine" sets 0.5, see `set_tube_resolution()`).
  */
  double min_spacing_factor = 1.0;
  /// Merge child branches lying inside an influence sphere (paper Fig. 1a, arrows).
  bool restructure = true;
  /*!
    Also merge a branching child node into its branching parent when their distance is below this
    factor times the sum of their radii (0 = off). Default 1.1: furcations whose node spheres
    overlap become one junction, since stage 1 needs room for a ring between two.
  */
  double merge_close_furcations = 1.1;
  /*!
    Keep a sample the link rules would remove when its ball sticks out of the round cone between
    the kept samples around it by more than this fraction of its radius (so no part of the input
    is lost at a bend); negative = off. Default 0.25: a straight or gently curved tube loses
    nothing to it, a bend keeps the samples that carry its outer side.
  */
  double coverage_tolerance = 0.25;
};

/*!
  \brief What `thin_centerline()` did. The `removed_*` counts are in samples (nodes and
  intermediate samples), so `samples_before - samples_after == removed_total()`.
*/
struct Thinning_report
{
  std::size_t samples_before = 0, samples_after = 0;
  std::size_t removed_near_nodes = 0;     ///< intermediate samples whose disk hit an influence sphere
  std::size_t removed_in_branches = 0;    ///< intermediate samples whose disk hit the last kept disk or the end node's disk
  std::size_t removed_child_branches = 0; ///< samples of child branches inside a sphere whose children were re-attached (link samples + merged node)
  std::size_t removed_leaves = 0;         ///< samples of leaf branches inside a sphere (link samples + leaf node)
  std::size_t merged_nodes = 0;           ///< child nodes merged into their parent node
  std::size_t removed_leaf_branches = 0;  ///< leaf branches (a root leaf included) that disappeared
  std::size_t dissolved_nodes = 0;        ///< nodes left with one parent and one child, turned into an intermediate sample
  std::size_t removed_duplicate_links = 0; ///< links without samples joining the same two nodes as another one (the same tube twice)
  std::size_t kept_for_coverage = 0;      ///< samples the link rules would remove, kept because the cone around them would not cover their ball
  std::size_t merged_retraced_samples = 0; ///< input samples merged into a neighbour's twin before thinning (a leg retracing another: out-and-back spikes; Centerline_topology), not in `samples_before`

  /// Sum of every removal, in samples.
  std::size_t removed_total() const
  {
    return removed_near_nodes + removed_in_branches + removed_child_branches + removed_leaves;
  }
  /// Writes the report as one JSON object at the writer's position.
  void write_json(internal::Json_writer& w) const
  {
    w.begin_object();
    w.member("samples_before", samples_before);
    w.member("samples_after", samples_after);
    w.member("removed_near_nodes", removed_near_nodes);
    w.member("removed_in_branches", removed_in_branches);
    w.member("removed_child_branches", removed_child_branches);
    w.member("removed_leaves", removed_leaves);
    w.member("merged_nodes", merged_nodes);
    w.member("removed_leaf_branches", removed_leaf_branches);
    w.member("dissolved_nodes", dissolved_nodes);
    w.member("removed_duplicate_links", removed_duplicate_links);
    w.member("kept_for_coverage", kept_for_coverage);
    w.member("merged_retraced_samples", merged_retraced_samples);
    w.end_object();
  }
  /// Writes the report as one JSON object; `indent` spaces before each line after the first.
  void write_json(std::ostream& os, int indent = 0) const
  {
    internal::Json_writer w(os, indent);
    write_json(w);
  }
};

} // namespace CGAL_tubes

#endif // CGAL_TUBES_THINNING_PARAMETERS_H
