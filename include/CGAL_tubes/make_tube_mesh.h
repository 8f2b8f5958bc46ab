// Copyright (c) 2026 CGAL_tubes developers.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_TUBES_MAKE_TUBE_MESH_H
#define CGAL_TUBES_MAKE_TUBE_MESH_H

// The pipeline, top-down: thin (paper 3.1) -> initial simplex mesh (3.2) -> refine (3.3) ->
// validate with CGAL (DESIGN 6) -> measure against the ideal surface (DESIGN 7).

#include <CGAL_tubes/Centerline_graph.h>
#include <CGAL_tubes/Centerline_topology.h>
#include <CGAL_tubes/External_force.h>
#include <CGAL_tubes/Ideal_tube_surface.h>
#include <CGAL_tubes/Tube_mesh_labels.h>
#include <CGAL_tubes/accuracy.h>
#include <CGAL_tubes/initial_tube_mesh.h>
#include <CGAL_tubes/internal/json.h>
#include <CGAL_tubes/internal/tube_overlap.h>
#include <CGAL_tubes/internal/validity_repair.h>
#include <CGAL_tubes/refine_tube_mesh.h>
#include <CGAL_tubes/thin_centerline.h>
#include <CGAL_tubes/triangulate_tube_mesh.h>
#include <CGAL_tubes/validation.h>

#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Surface_mesh.h>

#include <boost/property_map/property_map.hpp>

#include <array>
#include <chrono>
#include <limits>
#include <cstddef>
#include <functional>
#include <map>
#include <memory>
#include <ostream>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace CGAL_tubes {

/*! \brief How the pipeline ended. */
enum class Tube_meshing_status
{
  SUCCESS = 0,          ///< the mesh passed every validation check
  INVALID_INPUT,        ///< e.g. a graph with cycles (their meshing is a separate feature)
  CONSTRUCTION_FAILED,  ///< stage 1 could not build a closed mesh (internal error, reported)
  CROSSING_BRANCHES,    ///< branches of the input overlap in space: no intersection-free genus-0 surface exists
  VALIDATION_FAILED     ///< a validation check failed (see the report)
};

inline const char* to_string(Tube_meshing_status s)
{
  switch(s)
  {
    case Tube_meshing_status::SUCCESS: return "success";
    case Tube_meshing_status::INVALID_INPUT: return "invalid_input";
    case Tube_meshing_status::CONSTRUCTION_FAILED: return "construction_failed";
    case Tube_meshing_status::CROSSING_BRANCHES: return "crossing_branches";
    case Tube_meshing_status::VALIDATION_FAILED: return "validation_failed";
  }
  return "unknown";
}

/*! \brief Every parameter of the pipeline, grouped by stage. */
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
  bool compute_accuracy = true;
  /// Validity first: rounds of removing the cross-sections where the initial mesh intersects
  /// itself although the input's tubes do not overlap there (0 turns the repair off).
  std::size_t repair_rounds = 8;
  std::size_t accuracy_samples = 20000;  ///< per direction
  unsigned random_seed = 0;
  /// Called after each refinement iteration (progress display); may be empty.
  std::function<void(const Refinement_iteration_stats&)> progress;

  Tube_meshing_parameters()
  {
    // Compactness (paper 3.1): consecutive kept cross-sections at least one radius apart.
    thinning.min_spacing_factor = 1.0;
    // Furcations whose node spheres overlap become one junction (stage 1 needs a ring between two).
    thinning.merge_close_furcations = 1.1;
    refinement.iterations = 0;
    // Measured on the furcation suite (doc/benchmarks.md): with the initial mesh already on the
    // ideal surface, Delingette's internal force trades accuracy for smoothness at every weight
    // tried (alpha 0.01 to 0.5), so the pipeline lets the data force lead; --alpha adds it back.
    refinement.alpha = 0.0;
    // With the surface fit, whose step cannot overshoot on smooth modes: every fixture of the suite
    // converges within 50 iterations at beta 0.5 and inertia 0.6 (gamma 0.4); at 0.3 / 0.65 three
    // of them do not.
    refinement.beta = 0.5;
    refinement.gamma = 0.4;
    // Triangle quality not worse than stage 1's (the refinement issue's acceptance).
    refinement.keep_min_angle = true;
  }
};

/*!
  \brief Returns the parameters of a named resolution preset: "compact" (the default: 8-vertex rings,
  up to 12 on the thickest vessels, cross-sections at least one radius apart; about the paper's
  polygon counts) or "fine" (24-vertex rings, cross-sections at least half a radius apart: about
  4 to 7 times the vertices; refined, a third of the compact mean deviation on the furcation suite).
  \throws std::invalid_argument for another name
*/
inline Tube_meshing_parameters tube_meshing_preset(const std::string& name)
{
  Tube_meshing_parameters p;
  if(name == "compact") return p;
  if(name == "fine")
  {
    p.initial_mesh.relative_chord_tolerance = 0.0086; // m = ceil(pi / acos(1 - eps)) = 24
    p.initial_mesh.absolute_chord_tolerance = 0;
    p.thinning.min_spacing_factor = 0.5;
    return p;
  }
  throw std::invalid_argument("unknown resolution preset '" + name + "' (compact, fine)");
}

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
  bool has_accuracy = false, has_initial_accuracy = false;
  /// Smallest triangle angle (degrees) of the triangulation before refinement (NaN without it);
  /// the final one is `validation.min_triangle_angle`.
  double initial_min_triangle_angle = std::numeric_limits<double>::quiet_NaN();
  /// How the output was triangulated: "near_surface" or "shape" (see
  /// `Tube_meshing_parameters::triangulate_near_surface`).
  std::string triangulation = "shape";
  Tube_accuracy accuracy, initial_accuracy;
  /// Pairs of links whose ideal tubes overlap in space although they share no node.
  std::vector<std::pair<std::size_t, std::size_t>> crossing_links;
  std::size_t vertices = 0, edges = 0, faces = 0, triangles = 0;
  std::map<std::string, double> timings_ms;

  bool valid() const { return status == Tube_meshing_status::SUCCESS; }

  void write_json(std::ostream& os) const
  {
    using internal::write_json_number;
    using internal::write_json_string;
    os << "{\n  \"status\": ";
    write_json_string(os, to_string(status));
    os << ",\n  \"valid\": " << (valid() ? "true" : "false") << ",\n  \"message\": ";
    write_json_string(os, message);
    os << ",\n  \"input\": {\"trees\": " << trees << ", \"links\": " << links << ", \"samples\": " << samples
       << ", \"cycle_rank\": " << cycle_rank << "}";
    os << ",\n  \"counts\": {\"simplex_mesh\": {\"vertices\": " << vertices << ", \"edges\": " << edges
       << ", \"faces\": " << faces << "}, \"triangulation\": {\"vertices\": " << vertices
       << ", \"faces\": " << triangles << ", \"diagonals\": ";
    write_json_string(os, triangulation);
    os << "}}";
    os << ",\n  \"thinning\": ";
    thinning.write_json(os, 2);
    os << ",\n  \"initial_mesh\": {\"rings\": " << initial_mesh.rings << ", \"junctions\": " << initial_mesh.junctions
       << ", \"caps\": " << initial_mesh.caps << ", \"shrunk_caps\": " << initial_mesh.shrunk_caps
       << ", \"crease_vertices\": " << initial_mesh.crease_vertices
       << ", \"max_furcation_order\": " << initial_mesh.max_furcation_order << ", \"error\": ";
    write_json_string(os, initial_mesh.error);
    os << "}";
    os << ",\n  \"repair\": {\"rounds\": " << repair.rounds << ", \"removed_samples\": " << repair.removed_samples
       << ", \"links\": [";
    std::size_t k = 0;
    for(std::size_t l : repair.links) os << (k++ ? ", " : "") << l;
    os << "], \"merged_nodes\": " << repair.merged_nodes << ", \"unexplained_pairs\": " << repair.unexplained_pairs << "}";
    os << ",\n  \"refinement\": ";
    if(refined) refinement.write_json(os);
    else os << "null";
    os << ",\n  \"validation\": ";
    validation.write_json(os, 2);
    os << ",\n  \"crossing_links\": [";
    for(std::size_t i = 0; i < crossing_links.size(); ++i)
      os << (i ? ", " : "") << "[" << crossing_links[i].first << ", " << crossing_links[i].second << "]";
    os << "]";
    os << ",\n  \"accuracy\": ";
    if(has_accuracy) accuracy.write_json(os, 2);
    else os << "null";
    os << ",\n  \"initial_min_triangle_angle_deg\": ";
    write_json_number(os, initial_min_triangle_angle);
    os << ",\n  \"initial_accuracy\": ";
    if(has_initial_accuracy) initial_accuracy.write_json(os, 2);
    else os << "null";
    os << ",\n  \"timings_ms\": {";
    bool first = true;
    for(const auto& t : timings_ms)
    {
      os << (first ? "" : ", ");
      write_json_string(os, t.first);
      os << ": ";
      write_json_number(os, t.second);
      first = false;
    }
    os << "}\n}\n";
  }
};

namespace internal {

inline double elapsed_ms(std::chrono::steady_clock::time_point since)
{
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - since).count();
}

} // namespace internal

/*!
  \brief Meshes a centerline topology: thinning, initial simplex mesh, optional refinement, then
  validation with CGAL's own checks and accuracy against the ideal surface.

  \tparam PolygonMesh a model of `MutableFaceGraph` with an internal point map
  \param topology the centerline as read (the ideal surface is built from it, before thinning)
  \param mesh the simplex mesh; always filled when stage 1 succeeded, even when a check fails
         (the status says so: callers must not present such a mesh as valid)
  \param triangles its triangulation without new vertices (2V - 4 triangles per genus-0 component)
  \param face_labels, triangle_labels writable maps face -> `Tube_face_label` (or dummies)
*/
template <typename Kernel, typename PolygonMesh, typename TriangleMesh,
          typename FaceLabelMap = boost::dummy_property_map,
          typename TriangleLabelMap = boost::dummy_property_map>
Tube_meshing_report make_tube_mesh(const Centerline_topology<Kernel>& topology, PolygonMesh& mesh,
                                   TriangleMesh& triangles,
                                   const Tube_meshing_parameters& parameters = Tube_meshing_parameters(),
                                   FaceLabelMap face_labels = FaceLabelMap(),
                                   TriangleLabelMap triangle_labels = TriangleLabelMap())
{
  using clock = std::chrono::steady_clock;
  const auto start = clock::now();
  Tube_meshing_report report;
  report.trees = topology.trees.size();
  report.links = topology.links.size();
  report.samples = topology.number_of_samples();
  report.cycle_rank = topology.cycle_rank();
  if(report.cycle_rank > 0)
  {
    std::ostringstream os;
    for(std::size_t l = 0; l < topology.links.size(); ++l)
      if(topology.links[l].closes_cycle)
      {
        os << "the centerline graph has " << report.cycle_rank << " independent cycle"
           << (report.cycle_rank > 1 ? "s" : "") << "; one closes at the link between samples "
           << topology.nodes[topology.links[l].source].sample.vertex << " and "
           << topology.nodes[topology.links[l].target].sample.vertex
           << " (graph vertex indices); meshing graphs with cycles is not supported yet";
        break;
      }
    report.status = Tube_meshing_status::INVALID_INPUT;
    report.message = os.str();
    return report;
  }

  // Stage 0 (paper 3.1).
  auto t0 = clock::now();
  Centerline_topology<Kernel> thinned = topology;
  report.thinning = thin_centerline(thinned, parameters.thinning);
  report.timings_ms["thinning"] = internal::elapsed_ms(t0);

  // Stage 1 (paper 3.2).
  t0 = clock::now();
  // Labels are kept internally too: crossing detection needs them whatever the caller passes.
  // A reused mesh is cleared before they are attached (clearing drops a Surface_mesh's maps).
  if(!is_empty(mesh)) clear(mesh);
  auto labels = get(CGAL::dynamic_face_property_t<Tube_face_label>(), mesh);
  auto vertex_origins = get(CGAL::dynamic_vertex_property_t<Tube_vertex_origin>(), mesh);
  // The repair removes cross-sections from a copy only: `thinned` stays the reference for what
  // overlaps in the input (junction merges are applied to both, so their numbering agrees).
  Centerline_topology<Kernel> built = thinned;
  // The ideal surface of the unthinned input: what junction creases are checked against here,
  // what refinement pulls to and what accuracy is measured against below.
  auto ideal = std::make_shared<const Ideal_tube_surface<Kernel>>(topology);
  const Ideal_surface_triangle_deviation<Kernel> deviation(*ideal);
  auto triangulate = [&deviation](const PolygonMesh& in, TriangleMesh& out, std::vector<std::size_t>* t2p,
                                  bool near_surface) {
    return near_surface ? triangulate_tube_mesh(in, out, deviation, t2p) : triangulate_tube_mesh(in, out, t2p);
  };
  Initial_mesh_parameters initial_parameters = parameters.initial_mesh;
  if(!initial_parameters.surface_reference)
    initial_parameters.surface_reference = [ideal](const std::array<double, 3>& p) {
      const auto q = ideal->query(typename Kernel::Point_3(p[0], p[1], p[2]));
      return CGAL::to_double(q.signed_distance) / std::max(1e-300, CGAL::to_double(q.local_radius));
    };
  if(parameters.repair_rounds > 0)
  {
    // Kept only for the retry below (the repair edits both topologies).
    const Centerline_topology<Kernel> before_repair =
      initial_parameters.snap_to_creases ? thinned : Centerline_topology<Kernel>();
    report.repair = internal::repair_unexplained_self_intersections(thinned, built, initial_parameters,
                                                                    parameters.repair_rounds);
    // Vertices on junction creases sit closer to neighbouring branches: where the mesh needed
    // repairs with them, the same repair without them is tried, and the one that intersects
    // itself less (then removes fewer cross-sections) is kept.
    auto cost = [](const internal::Validity_repair_report& r) { return r.removed_samples + r.merged_nodes; };
    if(initial_parameters.snap_to_creases && (report.repair.unexplained_pairs > 0 || cost(report.repair) > 0))
    {
      Initial_mesh_parameters off = initial_parameters;
      off.snap_to_creases = false;
      Centerline_topology<Kernel> reference_off = before_repair, built_off = before_repair;
      const internal::Validity_repair_report r_off =
        internal::repair_unexplained_self_intersections(reference_off, built_off, off, parameters.repair_rounds);
      if(r_off.unexplained_pairs < report.repair.unexplained_pairs ||
         (r_off.unexplained_pairs == report.repair.unexplained_pairs && cost(r_off) < cost(report.repair)))
      {
        thinned = std::move(reference_off);
        built = std::move(built_off);
        report.repair = r_off;
        initial_parameters = off;
      }
    }
    report.timings_ms["repair"] = internal::elapsed_ms(t0);
  }
  report.initial_mesh = make_initial_tube_mesh(built, mesh, initial_parameters, labels, vertex_origins);
  for(auto f : faces(mesh)) put(face_labels, f, get(labels, f));
  report.timings_ms["initial_mesh"] = internal::elapsed_ms(t0);
  if(!report.initial_mesh.ok())
  {
    report.status = Tube_meshing_status::CONSTRUCTION_FAILED;
    report.message = "the initial mesh could not be built: " + report.initial_mesh.error;
    if(!report.initial_mesh.overlapping_links.empty())
    {
      // Two branches leaving a node in exactly the same direction overlap: say so, by name.
      report.status = Tube_meshing_status::CROSSING_BRANCHES;
      report.crossing_links = report.initial_mesh.overlapping_links;
      report.message = "branches of the input overlap in space: " + report.initial_mesh.error;
    }
    report.timings_ms["total"] = internal::elapsed_ms(start);
    return report;
  }

  // Diagonals near the surface only where they keep the initial mesh free of self-intersections
  // (at junctions of the fine preset they can reach a neighbouring sheet): otherwise stage 2 would
  // refuse to move a mesh whose shape-only triangles are fine, and should not fit triangles that
  // will not be output.
  bool near_surface = parameters.triangulate_near_surface;
  if(near_surface)
  {
    CGAL::Surface_mesh<CGAL::Exact_predicates_inexact_constructions_kernel::Point_3> check;
    near_surface = triangulate_tube_mesh(mesh, check, deviation) &&
                   !CGAL::Polygon_mesh_processing::does_self_intersect(check);
  }

  // Stage 2 (paper 3.3).
  t0 = clock::now();
  if(parameters.refinement.iterations > 0)
  {
    if(parameters.compute_accuracy)
    {
      // What refinement is judged against (its minimum angle comes with the refinement's report).
      TriangleMesh tm;
      triangulate(mesh, tm, nullptr, near_surface);
      report.initial_accuracy = compute_tube_accuracy(tm, *ideal, parameters.accuracy_samples, parameters.random_seed);
      report.has_initial_accuracy = true;
    }
    t0 = clock::now();
    Centerline_external_force<Kernel> force(ideal, parameters.external_force_normal_only);
    force.set_offset(parameters.initial_mesh.outward_offset);
    force.set_surface_fit(parameters.fit_surface);
    if(near_surface) force.set_near_surface_fit(5, 15);
    auto visitor = [&](const Refinement_iteration_stats& s) {
      if(parameters.progress) parameters.progress(s);
      return true;
    };
    // The checks judge the triangles near the surface where the fit aims at them (as before the
    // triangulation became an explicit parameter), else the shape-only ones.
    if(near_surface && parameters.fit_surface)
      report.refinement = refine_tube_mesh(mesh, force, parameters.refinement,
                                           CGAL_tubes::parameters::output_triangle_deviation(deviation).visitor(visitor));
    else
      report.refinement = refine_tube_mesh(mesh, force, parameters.refinement, CGAL::parameters::visitor(visitor));
    report.initial_min_triangle_angle = report.refinement.initial_min_angle;
    report.refined = true;
  }
  report.timings_ms["refinement"] = internal::elapsed_ms(t0);

  // Validation (DESIGN 6): CGAL's checks, on every output.
  t0 = clock::now();
  std::vector<std::size_t> triangle_to_polygon;
  // Validity first: the triangles that are output are the ones validated; where the diagonals
  // near the surface make them intersect and the shape-only ones do not, the latter are output.
  if(near_surface)
  {
    report.validation = validate_tube_mesh(mesh, topology.trees.size(), deviation);
    if(!report.validation.valid())
    {
      Tube_mesh_validation shape = validate_tube_mesh(mesh, topology.trees.size());
      if(shape.valid())
      {
        report.validation = std::move(shape);
        near_surface = false;
      }
    }
  }
  else
    report.validation = validate_tube_mesh(mesh, topology.trees.size());
  report.triangulation = near_surface ? "near_surface" : "shape";
  if(!is_empty(triangles)) clear(triangles); // clearing a Surface_mesh drops its property maps
  triangulate(mesh, triangles, &triangle_to_polygon, near_surface);
  {
    std::vector<typename boost::graph_traits<PolygonMesh>::face_descriptor> polygon;
    for(auto f : faces(mesh)) polygon.push_back(f);
    std::size_t i = 0;
    for(auto f : faces(triangles)) put(triangle_labels, f, get(labels, polygon[triangle_to_polygon[i++]]));
  }
  report.timings_ms["validation"] = internal::elapsed_ms(t0);
  report.vertices = num_vertices(mesh);
  report.edges = num_edges(mesh);
  report.faces = num_faces(mesh);
  report.triangles = num_faces(triangles);

  if(parameters.compute_accuracy)
  {
    t0 = clock::now();
    report.accuracy = compute_tube_accuracy(triangles, *ideal, parameters.accuracy_samples, parameters.random_seed);
    report.has_accuracy = true;
    report.timings_ms["accuracy"] = internal::elapsed_ms(t0);
  }

  if(report.validation.valid())
  {
    report.status = Tube_meshing_status::SUCCESS;
    report.message = "valid: closed, manifold, genus 0 per tree, no self-intersection, outward";
    if(report.repair.removed_samples > 0 || report.repair.merged_nodes > 0)
      report.message += " (after removing " + std::to_string(report.repair.removed_samples) +
                        " cross-sections and merging " + std::to_string(report.repair.merged_nodes) +
                        " nodes where the construction intersected itself)";
  }
  else
  {
    report.status = Tube_meshing_status::VALIDATION_FAILED;
    report.message = "validation failed";
    // Crossing branches (DESIGN 6): where the mesh self-intersects, look whether the input's own
    // tubes overlap there (two branches crossing, siblings running into each other beyond their
    // junction, a branch folding back onto itself). Such inputs have no intersection-free tube
    // mesh without a union step; the report names the branches instead of just failing.
    if(!report.validation.self_intersection.passed)
    {
      namespace PMP = CGAL::Polygon_mesh_processing;
      std::vector<std::pair<typename boost::graph_traits<TriangleMesh>::face_descriptor,
                            typename boost::graph_traits<TriangleMesh>::face_descriptor>> tri_pairs;
      try
      {
        PMP::self_intersections(triangles, std::back_inserter(tri_pairs));
      }
      catch(...) { tri_pairs.clear(); }
      std::vector<typename boost::graph_traits<TriangleMesh>::face_descriptor> tri_faces;
      for(auto f : faces(triangles)) tri_faces.push_back(f);
      std::map<typename boost::graph_traits<TriangleMesh>::face_descriptor, std::size_t> tri_index;
      for(std::size_t i = 0; i < tri_faces.size(); ++i) tri_index[tri_faces[i]] = i;
      std::vector<typename boost::graph_traits<PolygonMesh>::face_descriptor> polygon;
      for(auto f : faces(mesh)) polygon.push_back(f);
      std::map<std::pair<long, long>, bool> verdict;
      auto label_of = [&](typename boost::graph_traits<TriangleMesh>::face_descriptor f) {
        return get(labels, polygon[triangle_to_polygon[tri_index[f]]]);
      };
      const internal::Intersection_classification c =
        internal::classify_self_intersections(thinned, tri_pairs, label_of, verdict);
      const std::set<std::pair<std::size_t, std::size_t>>& crossing = c.crossing;
      const std::size_t explained = c.explained;
      report.crossing_links.assign(crossing.begin(), crossing.end());
      if(!report.crossing_links.empty())
      {
        report.status = Tube_meshing_status::CROSSING_BRANCHES;
        std::ostringstream os;
        os << "branches of the input overlap in space (" << report.crossing_links.size() << " pair"
           << (report.crossing_links.size() > 1 ? "s" : "") << " of links, first: " << report.crossing_links[0].first
           << " and " << report.crossing_links[0].second << "); " << explained << " of the " << tri_pairs.size()
           << " intersecting triangle pairs lie there. A tube mesh of such an input cannot be intersection-free"
              " without a union of the overlapping parts";
        if(explained < tri_pairs.size())
          os << "; the other " << tri_pairs.size() - explained
             << " pairs are where the construction itself failed (see repair.unexplained_pairs)";
        report.message = os.str();
      }
    }
  }
  report.timings_ms["total"] = internal::elapsed_ms(start);
  return report;
}

} // namespace CGAL_tubes

#endif // CGAL_TUBES_MAKE_TUBE_MESH_H
