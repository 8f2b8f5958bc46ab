// Copyright (c) 2026 CGAL_tubes developers.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_TUBES_MAKE_TUBE_MESH_H
#define CGAL_TUBES_MAKE_TUBE_MESH_H

// The pipeline, top-down: thin (paper 3.1) -> initial simplex mesh (3.2) -> refine (3.3) ->
// validate with CGAL (DESIGN 6) -> measure against the ideal surface (DESIGN 7). This header reads
// the named parameters once and hands plain values to the worker, internal/Tube_mesher.h.

#include <CGAL_tubes/Centerline_graph.h>
#include <CGAL_tubes/Centerline_topology.h>
#include <CGAL_tubes/Tube_mesh_labels.h>
#include <CGAL_tubes/Tube_meshing_parameters.h>
#include <CGAL_tubes/Tube_meshing_report.h>
#include <CGAL_tubes/Tube_meshing_status.h>
#include <CGAL_tubes/internal/Tube_mesher.h>
#include <CGAL_tubes/internal/tube_kernels.h>
#include <CGAL_tubes/parameters.h>

#include <CGAL/Kernel_traits.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/boost/graph/helpers.h>
#include <CGAL/boost/graph/properties.h>

#include <boost/graph/graph_traits.hpp>
#include <boost/property_map/property_map.hpp>

#include <chrono>
#include <cstddef>
#include <memory>
#include <optional>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace CGAL_tubes {
namespace internal {

template <typename T>
using enable_if_mesh = enable_if_not_named_parameters<T>;

/// The parameters of a call: `meshing_parameters` (default: `Tube_meshing_parameters()`), at the
/// `resolution` preset if given, with each knob given individually overriding its member.
template <typename NP>
Tube_meshing_parameters tube_meshing_parameters_from(const NP& np)
{
  using parameters::choose_parameter;
  using parameters::get_parameter;
  Tube_meshing_parameters p =
    choose_parameter(get_parameter(np, internal_np::meshing_parameters), Tube_meshing_parameters());
  if constexpr(!parameters::is_default_parameter<NP, internal_np::resolution_t>::value)
  {
    set_tube_resolution(p, std::string(parameters::get_parameter_reference(np, internal_np::resolution)));
    p.fine_retry = false; // a resolution asked for is kept (`fine_retry` given too turns it back on)
  }
  override_with(np, internal_np::thinning_parameters, p.thinning);
  override_with(np, internal_np::initial_mesh_parameters, p.initial_mesh);
  override_with(np, internal_np::refinement_parameters, p.refinement);
  override_with(np, internal_np::influence_factor, p.thinning.influence_factor);
  override_with(np, internal_np::ring_tolerance, p.initial_mesh.relative_chord_tolerance);
  override_with(np, internal_np::snap_to_creases, p.initial_mesh.snap_to_creases);
  override_with(np, internal_np::repair_rounds, p.repair_rounds);
  override_with(np, CGAL::internal_np::number_of_iterations, p.refinement.iterations);
  override_with(np, internal_np::alpha, p.refinement.alpha);
  override_with(np, internal_np::beta, p.refinement.beta);
  override_with(np, internal_np::gamma, p.refinement.gamma);
  override_with(np, internal_np::rigidity, p.refinement.rigidity);
  override_with(np, internal_np::keep_min_angle, p.refinement.keep_min_angle);
  override_with(np, internal_np::fit_surface, p.fit_surface);
  override_with(np, internal_np::segmentation_parameters, p.segmentation);
  if constexpr(!parameters::is_default_parameter<NP, internal_np::segmentation_t>::value)
    p.segmentation.volume =
      std::make_shared<const Volume_image>(parameters::get_parameter_reference(np, internal_np::segmentation));
  override_with(np, internal_np::triangulate_near_surface, p.triangulate_near_surface);
  override_with(np, internal_np::unite_overlaps, p.unite_overlaps);
  override_with(np, internal_np::fine_retry, p.fine_retry);
  override_with(np, internal_np::compute_accuracy, p.compute_accuracy);
  override_with(np, internal_np::accuracy_samples, p.accuracy_samples);
  override_with(np, CGAL::internal_np::random_seed, p.random_seed);
  override_with(np, internal_np::max_simplex_vertices, p.max_simplex_vertices);
  override_with(np, internal_np::max_triangles, p.max_triangles);
  if constexpr(!parameters::is_default_parameter<NP, CGAL::internal_np::visitor_t>::value)
  {
    auto visitor = get_parameter(np, CGAL::internal_np::visitor);
    p.progress = [visitor](const Refinement_iteration_stats& s) mutable { visitor(s); };
  }
  return p;
}

/// What a graph other than `Centerline_graph` has as its default point and radius maps: none.
struct No_default_map {};

/// The maps of our own `Centerline_graph`, the default `vertex_point_map` / `vertex_radius_map`.
template <typename Graph>
struct Default_centerline_maps
{
  static No_default_map points(const Graph&) { return {}; }
  static No_default_map radii(const Graph&) { return {}; }
};
template <typename K>
struct Default_centerline_maps<Centerline_graph<K>>
{
  static auto points(const Centerline_graph<K>& g) { return centerline_point_map(g); }
  static auto radii(const Centerline_graph<K>& g) { return centerline_radius_map(g); }
};

/// The graph's paper view (3.1): samples from the named maps, oriented from the named roots.
template <typename CenterlineGraph, typename NP>
auto centerline_topology_from(const CenterlineGraph& g, const NP& np)
{
  using parameters::choose_parameter;
  using parameters::get_parameter;
  using Defaults = Default_centerline_maps<CenterlineGraph>;
  const auto points = choose_parameter(get_parameter(np, CGAL::internal_np::vertex_point), Defaults::points(g));
  const auto radii = choose_parameter(get_parameter(np, internal_np::vertex_radius_map), Defaults::radii(g));
  static_assert(!std::is_same<std::decay_t<decltype(points)>, No_default_map>::value &&
                  !std::is_same<std::decay_t<decltype(radii)>, No_default_map>::value,
                "make_tube_mesh: pass vertex_point_map(...) and vertex_radius_map(...) for a graph other than "
                "CGAL_tubes::Centerline_graph");
  using Point_3 = typename boost::property_traits<std::decay_t<decltype(points)>>::value_type;
  using Kernel = typename CGAL::Kernel_traits<Point_3>::Kernel;
  using Geom_traits =
    typename CGAL::internal_np::Lookup_named_param_def<CGAL::internal_np::geom_traits_t, NP, Kernel>::type;
  static_assert(std::is_same<Geom_traits, Kernel>::value,
                "make_tube_mesh: geom_traits must be the kernel of the centerline's points");
  // Given normals are kept; without them every cross-section is normal to the smoothed tangent.
  const auto normals = choose_parameter(get_parameter(np, CGAL::internal_np::vertex_normal_map),
                                        boost::static_property_map<typename Kernel::Vector_3>(
                                          typename Kernel::Vector_3(0, 0, 0)));
  const std::vector<std::size_t> roots =
    choose_parameter(get_parameter(np, internal_np::roots), std::vector<std::size_t>());
  return make_centerline_topology(g, points, radii, normals, roots);
}

/*
  Runs the worker in the computing kernel (`Computing_kernel`). With an exact kernel (Epeck) the
  input is converted once to Epick and the meshes are built in Epick scratch meshes, then copied
  into the user's with their points converted back: the deformable model's hundreds of iterations
  over lazy exact numbers would be prohibitively slow, and the guarantees are checked by
  predicates, which the converted doubles satisfy as they are.
  `ideal_topology`: the ideal union's topology of this input if known (used, not computed again);
  on return, that of the run where it computed it (it depends on the input alone).
*/
template <typename Kernel, typename PolygonMesh, typename TriangleMesh, typename FaceLabelMap,
          typename TriangleLabelMap>
Tube_meshing_report mesh_once_in_computing_kernel(const Centerline_topology<Kernel>& topology, PolygonMesh& mesh,
                                                  TriangleMesh& triangles, const Tube_meshing_parameters& p,
                                                  FaceLabelMap face_labels, TriangleLabelMap triangle_labels,
                                                  std::optional<Ideal_union_topology>& ideal_topology)
{
  using Computing = typename Computing_kernel<Kernel>::type;
  if constexpr(std::is_same<Computing, Kernel>::value)
  {
    Tube_mesher<Kernel, PolygonMesh, TriangleMesh> mesher(topology, p, ideal_topology);
    Tube_meshing_report report = mesher.run(mesh, triangles, face_labels, triangle_labels);
    ideal_topology = mesher.known_ideal_topology();
    return report;
  }
  else
  {
    using Scratch = CGAL::Surface_mesh<typename Computing::Point_3>;
    const Centerline_topology<Computing> converted = convert_topology<Computing>(topology);
    Scratch s_mesh, s_triangles;
    auto s_labels = get(CGAL::dynamic_face_property_t<Tube_face_label>(), s_mesh);
    auto s_triangle_labels = get(CGAL::dynamic_face_property_t<Tube_face_label>(), s_triangles);
    Tube_mesher<Computing, Scratch, Scratch> mesher(converted, p, ideal_topology);
    const Tube_meshing_report report = mesher.run(s_mesh, s_triangles, s_labels, s_triangle_labels);
    ideal_topology = mesher.known_ideal_topology();
    if(report.status == Tube_meshing_status::INVALID_INPUT) return report; // nothing was built
    auto copy_back = [](const Scratch& from, auto& to, auto from_labels, auto to_labels) {
      if(!is_empty(to)) clear(to);
      const auto copies = copy_mesh_converting_points(from, to);
      std::size_t i = 0;
      for(auto f : faces(from)) put(to_labels, copies[i++], get(from_labels, f));
    };
    copy_back(s_mesh, mesh, s_labels, face_labels);
    if(report.initial_mesh.ok()) copy_back(s_triangles, triangles, s_triangle_labels, triangle_labels);
    return report;
  }
}

/*
  Whether the fine resolution may lift a refusal, as the mesher itself reported it: a valid
  output that leaves out part of the input (`misses_input`: a feature thinner than the compact
  rings' sag, e.g. the cap of a short thin leaf the surface fit pulls in, furcation case 18), or a
  union refused for its genus (`Tube_union_report::genus_refused`: a crossing too shallow for the
  compact rings to reach, so a handle the input certainly has is missing, case 39). Every other
  refusal is not: invalid input, output caps (a finer mesh is larger), construction failures,
  self-intersections no overlap explains and unions that failed otherwise (a finer mesh did not
  help on the cases measured, manual section 13), and `crossing_branches`, which is either asked
  for (`unite_overlaps(false)`) or a union that failed.
*/
inline bool fine_resolution_may_help(const Tube_meshing_report& r)
{
  return r.status == Tube_meshing_status::MISSES_INPUT ||
         (r.status == Tube_meshing_status::VALIDATION_FAILED && r.overlap_union.genus_refused);
}

/*
  Meshes once; where the result is a refusal the fine resolution may lift
  (fine_resolution_may_help()) and the resolution is the compact preset, meshes once more at the
  fine one, every other parameter and every check unchanged, into scratch meshes, and keeps that
  result only if it is a success (Tube_meshing_parameters::fine_retry). Bounded: one retry at most
  (the retry has `fine_retry` off), none at any other resolution (fine already, or chosen by the
  caller: a ring tolerance of its own, or the `resolution` named parameter, which turns the retry
  off unless `fine_retry` is given too). The ideal union's topology, which depends on the input
  alone, is computed at most once for both.
*/
template <typename Kernel, typename PolygonMesh, typename TriangleMesh, typename FaceLabelMap,
          typename TriangleLabelMap>
Tube_meshing_report mesh_in_computing_kernel(const Centerline_topology<Kernel>& topology, PolygonMesh& mesh,
                                             TriangleMesh& triangles, const Tube_meshing_parameters& p,
                                             FaceLabelMap face_labels, TriangleLabelMap triangle_labels)
{
  const auto start = std::chrono::steady_clock::now();
  std::optional<Ideal_union_topology> ideal_topology;
  Tube_meshing_report first =
    mesh_once_in_computing_kernel(topology, mesh, triangles, p, face_labels, triangle_labels, ideal_topology);
  if(!p.fine_retry || !fine_resolution_may_help(first) || !has_tube_resolution(p, "compact")) return first;
  Tube_meshing_parameters fine = p;
  set_tube_resolution(fine, "fine");
  fine.fine_retry = false;
  const auto t0 = std::chrono::steady_clock::now();
  using Computing = typename Computing_kernel<Kernel>::type;
  using Scratch = CGAL::Surface_mesh<typename Computing::Point_3>;
  Scratch s_mesh, s_triangles;
  auto s_labels = get(CGAL::dynamic_face_property_t<Tube_face_label>(), s_mesh);
  auto s_triangle_labels = get(CGAL::dynamic_face_property_t<Tube_face_label>(), s_triangles);
  Tube_meshing_report retry =
    mesh_once_in_computing_kernel(topology, s_mesh, s_triangles, fine, s_labels, s_triangle_labels, ideal_topology);
  if(!retry.valid())
  {
    first.resolution_retry_failure = std::string("at the fine resolution: ") + to_string(retry.status) + ": " + retry.message;
    first.timings_ms["fine_retry"] = elapsed_ms(t0);
    first.timings_ms["total"] = elapsed_ms(start);
    return first;
  }
  replace_with_labelled_copy(s_mesh, s_labels, mesh, face_labels);
  replace_with_labelled_copy(s_triangles, s_triangle_labels, triangles, triangle_labels);
  retry.resolution_retry = "fine";
  retry.resolution_retry_failure = std::string("at the compact resolution: ") + to_string(first.status) + ": " + first.message;
  retry.message += std::string(" (meshed again at the fine resolution: the compact result was ") +
                   (first.status == Tube_meshing_status::MISSES_INPUT ? "misses_input"
                                                                      : "a union refused for its genus") + ")";
  // The ideal union's topology was computed once, in the compact attempt (part of its time).
  const auto topology_ms = first.timings_ms.find("union_topology");
  if(topology_ms != first.timings_ms.end() && !retry.timings_ms.count("union_topology"))
    retry.timings_ms["union_topology"] = topology_ms->second;
  retry.timings_ms["compact_attempt"] = first.timings_ms["total"];
  retry.timings_ms["fine_retry"] = elapsed_ms(t0);
  retry.timings_ms["total"] = elapsed_ms(start);
  return retry;
}

} // namespace internal

/*!
  \brief Meshes a centerline into a closed, 2-manifold, intersection-free simplex mesh and its
  triangulation: thinning (paper 3.1), initial simplex mesh (3.2), refinement (3.3), then
  validation with CGAL's own checks and the accuracy against the ideal surface (the union of the
  round cones of the input).

  \tparam CenterlineGraph a model of `VertexListGraph` and `AdjacencyGraph` with a vertex index map
          (e.g. `Centerline_graph`, a `boost::adjacency_list`, CGAL's skeleton); a connected
          component with c independent cycles becomes one closed surface of genus c
  \tparam PolygonMesh, TriangleMesh models of `MutableFaceGraph` with an internal point map
          (e.g. `Surface_mesh`, `Polyhedron_3`), of any kernel: an exact one (Epeck) is converted
          to Epick for the computation and back
  \param centerline the samples and their segments
  \param mesh the simplex mesh (every vertex of degree 3); always filled when stage 1 succeeded,
         even when a check fails (the status says so: callers must not present such a mesh as valid)
  \param triangles its triangulation without new vertices (2V - 4 + 4g triangles per
         component of genus g; the three-argument form drops it), or the union of overlapping
         tubes (below)
  \param np optional named parameters (`CGAL_tubes::parameters::`, chainable with CGAL's):
    - the centerline: `vertex_point_map` and `vertex_radius_map` (defaults: the maps of a
      `Centerline_graph`; any other graph must pass both), `vertex_normal_map` (cross-section
      normals, a null vector for none; default: none, the smoothed tangents are used), `roots`
      (a `std::vector<std::size_t>` of preferred root vertices, e.g. `Centerline_input::roots`;
      default: none), `geom_traits` (must be the kernel of the points, which is deduced from them);
    - the outputs: `face_patch_map` and `triangle_patch_map`, writable maps face ->
      `Tube_face_label` of `mesh` and `triangles` (default: none);
    - `visitor`: a callable taking a `const Refinement_iteration_stats&` after each refinement
      iteration (progress display; its return value is ignored);
    - the method's knobs: `meshing_parameters(Tube_meshing_parameters)` seeds every one (default:
      `Tube_meshing_parameters()`, which documents each default), then `resolution` ("compact" or
      "fine", `set_tube_resolution()`), then a stage's whole struct `thinning_parameters`,
      `initial_mesh_parameters`, `refinement_parameters` (replacing `thinning`, `initial_mesh`,
      `refinement`), then each knob given individually:
      `influence_factor` (`thinning.influence_factor`), `ring_tolerance`
      (`initial_mesh.relative_chord_tolerance`), `snap_to_creases` (`initial_mesh.snap_to_creases`),
      `repair_rounds`, `number_of_iterations` (`refinement.iterations`; 0 skips stage 2), `alpha`,
      `beta`, `gamma`, `rigidity`, `keep_min_angle` (`refinement.*`), `fit_surface`,
      `segmentation_parameters` (`segmentation`), `segmentation` (a `Volume_image`, copied into
      `segmentation.volume`: stage 2 pulls to it, `Segmentation_external_force`), `triangulate_near_surface`,
      `unite_overlaps`, `fine_retry`, `compute_accuracy`, `accuracy_samples`, `random_seed`, `max_simplex_vertices`,
      `max_triangles` (the output caps).

  Where the input's own tubes overlap and `unite_overlaps` is on (the default), `triangles` is the
  union of the tubes (CGAL's exact autorefinement, labels kept, enclosed cavities removed) and the
  report's `output` is "union": the status and `validation` speak of `triangles` only, and `mesh`
  is the simplex mesh before the union, which intersects itself where the tubes overlap.
  \return the report: the status, every figure and check, the timings
*/
template <typename CenterlineGraph, typename PolygonMesh, typename TriangleMesh,
          typename NamedParameters = parameters::Default_named_parameters,
          typename = internal::enable_if_mesh<TriangleMesh>,
          typename = internal::enable_if_named_parameters<NamedParameters>>
Tube_meshing_report make_tube_mesh(const CenterlineGraph& centerline, PolygonMesh& mesh, TriangleMesh& triangles,
                                   const NamedParameters& np = parameters::default_values())
{
  return make_tube_mesh(internal::centerline_topology_from(centerline, np), mesh, triangles, np);
}

/*!
  \brief Meshes a centerline already in the paper's node/link view (see the form above; the
  centerline's named parameters do not apply).
*/
template <typename Kernel, typename PolygonMesh, typename TriangleMesh,
          typename NamedParameters = parameters::Default_named_parameters,
          typename = internal::enable_if_mesh<TriangleMesh>,
          typename = internal::enable_if_named_parameters<NamedParameters>>
Tube_meshing_report make_tube_mesh(const Centerline_topology<Kernel>& topology, PolygonMesh& mesh,
                                   TriangleMesh& triangles, const NamedParameters& np = parameters::default_values())
{
  using parameters::choose_parameter;
  using parameters::get_parameter;
  const Tube_meshing_parameters p = internal::tube_meshing_parameters_from(np);
  const auto face_labels = choose_parameter(get_parameter(np, CGAL::internal_np::face_patch), boost::dummy_property_map());
  const auto triangle_labels = choose_parameter(get_parameter(np, internal_np::triangle_patch), boost::dummy_property_map());
  return internal::mesh_in_computing_kernel(topology, mesh, triangles, p, face_labels, triangle_labels);
}

/*!
  \brief Meshes a centerline into a simplex mesh only (see the four-argument form). The union of
  overlapping tubes is a triangle mesh, which this form does not return: it refuses such inputs
  (`crossing_branches`), as with `unite_overlaps(false)`, so that a success always means `mesh`.
*/
template <typename CenterlineGraph, typename PolygonMesh,
          typename NamedParameters = parameters::Default_named_parameters,
          typename = internal::enable_if_named_parameters<NamedParameters>>
Tube_meshing_report make_tube_mesh(const CenterlineGraph& centerline, PolygonMesh& mesh,
                                   const NamedParameters& np = parameters::default_values())
{
  PolygonMesh triangles;
  // The first parameter of a chain wins: this one overrides any `unite_overlaps` given.
  const Named_function_parameters<bool, internal_np::unite_overlaps_t, NamedParameters> no_union(false, np);
  return make_tube_mesh(centerline, mesh, triangles, no_union);
}

/*!
  \brief The form before named parameters, kept for existing callers:
  `make_tube_mesh(topology, mesh, triangles, parameters::meshing_parameters(p).face_patch_map(face_labels).triangle_patch_map(triangle_labels))`.
*/
template <typename Kernel, typename PolygonMesh, typename TriangleMesh, typename FaceLabelMap = boost::dummy_property_map,
          typename TriangleLabelMap = boost::dummy_property_map>
Tube_meshing_report make_tube_mesh(const Centerline_topology<Kernel>& topology, PolygonMesh& mesh,
                                   TriangleMesh& triangles, const Tube_meshing_parameters& p,
                                   FaceLabelMap face_labels = FaceLabelMap(),
                                   TriangleLabelMap triangle_labels = TriangleLabelMap())
{
  return internal::mesh_in_computing_kernel(topology, mesh, triangles, p, face_labels, triangle_labels);
}

} // namespace CGAL_tubes

#endif // CGAL_TUBES_MAKE_TUBE_MESH_H
