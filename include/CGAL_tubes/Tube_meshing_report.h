// Copyright (c) 2026 CGAL_tubes developers.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_TUBES_TUBE_MESHING_REPORT_H
#define CGAL_TUBES_TUBE_MESHING_REPORT_H

// What `make_tube_mesh()` returns: every figure, every check, where time went.

#include <CGAL_tubes/Initial_mesh_parameters.h>
#include <CGAL_tubes/Refinement_parameters.h>
#include <CGAL_tubes/Segmentation_distance.h>
#include <CGAL_tubes/Thinning_parameters.h>
#include <CGAL_tubes/Tube_accuracy.h>
#include <CGAL_tubes/Tube_mesh_validation.h>
#include <CGAL_tubes/Tube_meshing_status.h>
#include <CGAL_tubes/internal/json.h>
#include <CGAL_tubes/internal/memory_usage.h>
#include <CGAL_tubes/internal/validity_repair.h>

#include <cstddef>
#include <limits>
#include <map>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

namespace CGAL_tubes {

/*!
  \brief What the union of overlapping tubes did (`Tube_meshing_parameters::unite_overlaps`;
  manual, section "Union of overlapping tubes").
*/
struct Tube_union_report
{
  bool attempted = false;                ///< the output triangulation intersected itself where the input overlaps
  bool united = false;                   ///< CGAL found a union whose doubles pass its checks
  std::size_t united_link_pairs = 0;     ///< pairs of links whose overlapping tubes were united
  std::size_t intersecting_pairs = 0;    ///< intersecting triangle pairs before the union
  std::size_t unexplained_pairs = 0;     ///< of those, pairs no overlap of the input explains (construction failures)
  std::size_t cavities_removed = 0;      ///< inward components (voids enclosed between tubes) removed
  double cavity_volume = 0;              ///< their total volume
  std::size_t strays_removed = 0;        ///< outward components holding no point of the input's axes (bubbles of folded faces) removed
  double stray_volume = 0;               ///< their total volume
  std::size_t perturbation_attempts = 0; ///< unions recomputed from vertices moved by 1e-7 local radii
  std::size_t expected_components = 0;   ///< connected groups of trees (trees whose tubes overlap are one)
  std::size_t triangles_before = 0, vertices = 0, triangles = 0;
  std::vector<long long> genus, euler_characteristic; ///< per component of the union (as `validation.components`)
  std::string failure;                   ///< why no union was found (empty when `united`)
  std::string method;                    ///< the last classification tried: "autorefine_and_remove" (CGAL's) or "winding_number"
  std::size_t patches = 0, patches_kept = 0; ///< of the winding-number classification (0 when not used)
  std::size_t pinches_separated = 0;     ///< vertices where kept patches touched only, split and moved apart
  /// Contacts of the tubes shallower than their polygons' sagittae (internal/tube_contacts.h),
  /// and the wall vertices moved so that the meshes meet there before the union.
  std::size_t shallow_contacts = 0, contact_vertices_moved = 0;
  /// Why the union with those vertices moved failed, when the output is then the union of the
  /// unmoved tubes (empty otherwise).
  std::string contacts_failure;
  /// Why the union of the refined tubes failed, when the output is then the union of the stage-1
  /// tubes (empty otherwise; written only when not empty).
  std::string refined_union_failure;
  /// The topology of the ideal union of round cones, computed from the input alone
  /// (internal/union_topology.h): per component the genus of its outer surface, sorted.
  /// `ideal_genus_certain`: the same with every radius scaled by 1 - epsilon and 1 + epsilon
  /// (epsilon = 1%), then the output's genera must be these; otherwise they are only reported.
  bool ideal_genus_evaluated = false;
  bool ideal_genus_certain = false;
  std::vector<long long> ideal_genera;
  long long ideal_genus = 0;             ///< the sum of `ideal_genera`
  std::size_t ideal_balls = 0;           ///< balls of the computation (per scale)
  std::string ideal_genus_note;          ///< why it is not certain or not evaluated (empty otherwise)
  /// The union was refused because its genus is not the certain ideal one (the status is then
  /// `validation_failed`): set by that refusal alone, so that a caller (the fine retry,
  /// `Tube_meshing_parameters::fine_retry`) needs no copy of its condition.
  bool genus_refused = false;

  void write_json(internal::Json_writer& w) const
  {
    w.begin_object();
    w.member("attempted", attempted);
    w.member("united", united);
    w.member("united_link_pairs", united_link_pairs);
    w.member("intersecting_pairs", intersecting_pairs);
    w.member("unexplained_pairs", unexplained_pairs);
    w.member("cavities_removed", cavities_removed);
    w.member("cavity_volume", cavity_volume);
    w.member("strays_removed", strays_removed);
    w.member("stray_volume", stray_volume);
    w.member("perturbation_attempts", perturbation_attempts);
    w.member("method", method);
    w.member("patches", patches);
    w.member("patches_kept", patches_kept);
    w.member("pinches_separated", pinches_separated);
    w.member("shallow_contacts", shallow_contacts);
    w.member("contact_vertices_moved", contact_vertices_moved);
    if(!contacts_failure.empty()) w.member("contacts_failure", contacts_failure);
    if(!refined_union_failure.empty()) w.member("refined_union_failure", refined_union_failure);
    w.member("expected_components", expected_components);
    w.member("triangles_before", triangles_before);
    w.member("vertices", vertices);
    w.member("triangles", triangles);
    w.member("genus", genus);
    w.member("euler_characteristic", euler_characteristic);
    if(!failure.empty()) w.member("failure", failure);
    w.member("ideal_genus_evaluated", ideal_genus_evaluated);
    w.member("ideal_genus_certain", ideal_genus_certain);
    w.member("ideal_genus", ideal_genus);
    w.member("ideal_genera", ideal_genera);
    w.member("ideal_balls", ideal_balls);
    if(!ideal_genus_note.empty()) w.member("ideal_genus_note", ideal_genus_note);
    w.member("genus_refused", genus_refused);
    w.end_object();
  }
};

/*! \brief What the pipeline did: every figure, every check, where time went. */
struct Tube_meshing_report
{
  Tube_meshing_status status = Tube_meshing_status::SUCCESS;
  std::string message;
  std::size_t trees = 0, links = 0, samples = 0, cycle_rank = 0;
  Thinning_report thinning;
  Initial_mesh_report initial_mesh;
  /// Cross-sections removed so that the initial mesh does not intersect itself.
  internal::Validity_repair_report repair;
  bool refined = false;
  Refinement_report refinement;
  Tube_mesh_validation validation;
  /// Whether the output represents the input (evaluated on outputs that passed every check).
  Tube_representation_check representation;
  bool has_accuracy = false, has_initial_accuracy = false;
  /// Smallest triangle angle (degrees) of the triangulation before refinement (NaN without it);
  /// the final one is `validation.min_triangle_angle`.
  double initial_min_triangle_angle = std::numeric_limits<double>::quiet_NaN();
  /// How the output was triangulated: "near_surface" or "shape" (see
  /// `Tube_meshing_parameters::triangulate_near_surface`).
  std::string triangulation = "shape";
  /// With "near_surface": the polygons triangulated for shape alone all the same, where the
  /// near-surface diagonals fold a union's tube onto itself (the per-face choice, doc/manual.md
  /// section 6); 0 elsewhere.
  std::size_t shape_only_polygons = 0;
  /// Where the per-polygon choice was made and its output was no success: that output's message;
  /// the output is then the one of shape-only diagonals everywhere (`shape_only_polygons` 0).
  std::string per_polygon_diagonals_failure;
  Tube_accuracy accuracy, initial_accuracy;
  /// Pairs of links whose ideal tubes overlap in space although they share no node.
  std::vector<std::pair<std::size_t, std::size_t>> crossing_links;
  /// Which output the status and `validation` speak of: "simplex" (the simplex mesh and its
  /// triangulation) or "union" (only the triangles are valid: the union of overlapping tubes; the
  /// simplex mesh is the self-intersecting one before the union).
  std::string output = "simplex";
  Tube_union_report overlap_union;
  /// What the segmentation force did and the distances to the segmentation's surface (with a segmentation).
  bool has_segmentation = false;
  Segmentation_report segmentation;
  std::size_t vertices = 0, edges = 0, faces = 0, triangles = 0;
  /// "fine" when the first result, at the compact resolution, was `misses_input` or a union
  /// refused for its genus (`Tube_union_report::genus_refused`) and the mesh was made again at
  /// the fine resolution (`Tube_meshing_parameters::fine_retry`), and that result is this
  /// report; empty otherwise (written only when not empty, as `resolution_retry_failure`).
  std::string resolution_retry;
  /// The first result's message when `resolution_retry` is "fine"; when the fine mesh was tried
  /// and not kept (no success), its status and message, this report being the first result's.
  std::string resolution_retry_failure;
  std::map<std::string, double> timings_ms;
  /// The process's memory when the pipeline ended (see `internal::Memory_usage`).
  internal::Memory_usage memory;

  bool valid() const { return status == Tube_meshing_status::SUCCESS; }

  /// Writes the whole report as one JSON object at the writer's position; the stages' reports
  /// are nested objects, a stage that did not run (refinement, accuracy) is `null`.
  void write_json(internal::Json_writer& w) const
  {
    w.begin_object();
    w.member("status", to_string(status));
    w.member("valid", valid());
    w.member("message", message);
    write_input(w);
    write_counts(w);
    w.key("thinning");
    thinning.write_json(w);
    w.key("initial_mesh");
    initial_mesh.write_json(w);
    write_repair(w);
    w.key("refinement");
    if(refined) refinement.write_json(w);
    else w.null();
    w.key("validation");
    validation.write_json(w);
    w.key("representation");
    representation.write_json(w);
    w.key("crossing_links");
    write_pairs(w, crossing_links);
    w.member("output", output);
    w.key("union");
    write_union(w);
    w.key("accuracy");
    if(has_accuracy) accuracy.write_json(w);
    else w.null();
    w.member("initial_min_triangle_angle_deg", initial_min_triangle_angle);
    w.key("initial_accuracy");
    if(has_initial_accuracy) initial_accuracy.write_json(w);
    else w.null();
    w.key("segmentation");
    if(has_segmentation) segmentation.write_json(w);
    else w.null();
    if(!resolution_retry.empty()) w.member("resolution_retry", resolution_retry);
    if(!resolution_retry_failure.empty()) w.member("resolution_retry_failure", resolution_retry_failure);
    w.key("timings_ms");
    w.begin_object();
    for(const auto& t : timings_ms) w.member(t.first, t.second);
    w.end_object();
    w.key("memory");
    w.begin_object();
    w.member("peak_resident_mb", memory.peak_resident_mb);
    w.member("current_resident_mb", memory.current_resident_mb);
    w.end_object();
    w.end_object();
  }

  /// Writes the whole report as one JSON document, ending with a newline.
  void write_json(std::ostream& os) const
  {
    internal::Json_writer w(os);
    write_json(w);
    os << '\n';
  }

private:
  void write_input(internal::Json_writer& w) const
  {
    w.key("input");
    w.begin_object();
    w.member("trees", trees);
    w.member("links", links);
    w.member("samples", samples);
    w.member("cycle_rank", cycle_rank);
    w.end_object();
  }
  void write_counts(internal::Json_writer& w) const
  {
    w.key("counts");
    w.begin_object();
    w.key("simplex_mesh");
    w.begin_object();
    w.member("vertices", vertices);
    w.member("edges", edges);
    w.member("faces", faces);
    w.end_object();
    // The genus of the output (sum over its components) and the one the input's cycles predict.
    w.member("genus", validation.euler.genus);
    w.member("expected_genus", validation.euler.expected_genus);
    w.key("triangulation"); // the triangles output: the union's when there is one
    w.begin_object();
    w.member("vertices", output == "union" ? overlap_union.vertices : vertices);
    w.member("faces", triangles);
    w.member("diagonals", triangulation);
    w.member("shape_only_polygons", shape_only_polygons);
    if(!per_polygon_diagonals_failure.empty()) w.member("per_polygon_failure", per_polygon_diagonals_failure);
    w.end_object();
    w.end_object();
  }
  void write_repair(internal::Json_writer& w) const
  {
    w.key("repair");
    w.begin_object();
    w.member("rounds", repair.rounds);
    w.member("removed_samples", repair.removed_samples);
    w.member("kept_for_coverage", repair.kept_for_coverage);
    w.member("split_corners", repair.split_corners);
    w.member("united_corners", repair.united_corners.size());
    w.member("narrowed_samples", repair.narrowed_samples);
    w.key("links");
    w.begin_array();
    for(std::size_t l : repair.links) w.value(l);
    w.end_array();
    w.member("merged_nodes", repair.merged_nodes);
    w.member("unexplained_pairs", repair.unexplained_pairs);
    if(repair.fell_back_to_round > 0)
    {
      w.member("fell_back_to_round", repair.fell_back_to_round);
      w.member("last_round_failure", repair.last_round_failure);
    }
    w.end_object();
  }
  /// The union's report, with the genus and Euler characteristic of each component of the output.
  void write_union(internal::Json_writer& w) const
  {
    if(!overlap_union.attempted) { w.null(); return; }
    overlap_union.write_json(w);
  }
  static void write_pairs(internal::Json_writer& w, const std::vector<std::pair<std::size_t, std::size_t>>& pairs)
  {
    w.begin_array();
    for(const auto& p : pairs)
    {
      w.begin_array();
      w.value(p.first);
      w.value(p.second);
      w.end_array();
    }
    w.end_array();
  }
};

} // namespace CGAL_tubes

#endif // CGAL_TUBES_TUBE_MESHING_REPORT_H
