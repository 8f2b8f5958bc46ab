// Copyright (c) 2026 CGAL_tubes developers.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_TUBES_INTERNAL_TUBE_MESHER_H
#define CGAL_TUBES_INTERNAL_TUBE_MESHER_H

// The pipeline's worker (the façade is make_tube_mesh.h), one method per step, top-down:
// thin (paper 3.1) -> repair and build the initial simplex mesh (3.2) -> refine (3.3) ->
// validate with CGAL (DESIGN 6) -> triangulate the output -> measure against the ideal surface
// (DESIGN 7) -> name crossing branches, and unite their tubes where the input overlaps
// (internal/tube_union.h). It owns what several steps share: the one ideal surface
// (built once, from the unthinned input), the one choice of the output triangulation, and the one
// self-intersection result of the output.

#include <CGAL_tubes/Centerline_topology.h>
#include <CGAL_tubes/External_force.h>
#include <CGAL_tubes/Ideal_tube_surface.h>
#include <CGAL_tubes/Segmentation_external_force.h>
#include <CGAL_tubes/Segmentation_inside.h>
#include <CGAL_tubes/Segmentation_placement.h>
#include <CGAL_tubes/Tube_mesh_labels.h>
#include <CGAL_tubes/Tube_meshing_parameters.h>
#include <CGAL_tubes/Tube_meshing_report.h>
#include <CGAL_tubes/internal/Simplex_mesh_builder.h>
#include <CGAL_tubes/internal/accuracy_distances.h>
#include <CGAL_tubes/internal/cross_sections.h>
#include <CGAL_tubes/internal/memory_usage.h>
#include <CGAL_tubes/internal/output_triangulation.h>
#include <CGAL_tubes/internal/point_conversion.h>
#include <CGAL_tubes/internal/refine_simplex_mesh.h>
#include <CGAL_tubes/internal/ring_planes.h>
#include <CGAL_tubes/internal/segmentation_distances.h>
#include <CGAL_tubes/internal/self_intersection.h>
#include <CGAL_tubes/internal/thinning.h>
#include <CGAL_tubes/internal/tube_contacts.h>
#include <CGAL_tubes/internal/tube_kernels.h>
#include <CGAL_tubes/internal/tube_overlap.h>
#include <CGAL_tubes/internal/tube_union.h>
#include <CGAL_tubes/internal/union_topology.h>
#include <CGAL_tubes/internal/validation_checks.h>
#include <CGAL_tubes/internal/validity_repair.h>

#include <CGAL/Surface_mesh.h>
#include <CGAL/boost/graph/Euler_operations.h>
#include <CGAL/boost/graph/helpers.h>
#include <CGAL/boost/graph/named_params_helper.h>
#include <CGAL/boost/graph/properties.h>

#include <boost/graph/graph_traits.hpp>
#include <boost/property_map/property_map.hpp>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <initializer_list>
#include <numeric>
#include <iterator>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace CGAL_tubes {
namespace internal {

/// Empties a mesh; clearing a Surface_mesh would also drop its property maps (the caller's labels).
template <typename Mesh>
void remove_all_elements(Mesh& m)
{
  if(!is_empty(m)) clear(m);
}
template <typename Point>
void remove_all_elements(CGAL::Surface_mesh<Point>& m)
{
  m.clear_without_removing_property_maps();
}

/// Replaces `to`'s elements by a copy of `from` (points converted) with each face's label: a
/// retry's scratch result taking the place of the first result in the caller's meshes, whose label
/// maps must survive (no clear()).
template <typename FromMesh, typename ToMesh, typename FromLabels, typename ToLabels>
void replace_with_labelled_copy(const FromMesh& from, FromLabels from_labels, ToMesh& to, ToLabels to_labels)
{
  remove_all_elements(to);
  const auto copies = copy_mesh_converting_points(from, to);
  std::size_t i = 0;
  for(auto f : faces(from)) put(to_labels, copies[i++], get(from_labels, f));
}

inline double elapsed_ms(std::chrono::steady_clock::time_point since)
{
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - since).count();
}

/*
  Meshes one centerline topology into `PolygonMesh` (the simplex mesh) and `TriangleMesh` (its
  triangulation). `Kernel` is the computing kernel (a floating-point FT: `Computing_kernel`); the
  façade converts other kernels before and after.
*/
template <typename Kernel, typename PolygonMesh, typename TriangleMesh>
class Tube_mesher
{
public:
  using Topology = Centerline_topology<Kernel>;
  using clock = std::chrono::steady_clock;

  /// `ideal_topology`: the ideal union's topology of this same input where an earlier run computed
  /// it (it depends on the input alone, not on the parameters: make_tube_mesh.h's fine retry); the
  /// run then uses it instead of computing it again (expensive on large unions).
  Tube_mesher(const Topology& input, const Tube_meshing_parameters& parameters,
              std::optional<Ideal_union_topology> ideal_topology = std::nullopt)
    : input_(input), parameters(parameters), ideal_topology_(std::move(ideal_topology))
  {}

  /// The ideal union's topology, where the run computed it or was given it (none otherwise).
  const std::optional<Ideal_union_topology>& known_ideal_topology() const { return ideal_topology_; }

  /// Runs every step; `face_labels` and `triangle_labels` are writable maps face -> `Tube_face_label`.
  template <typename FaceLabelMap, typename TriangleLabelMap>
  Tube_meshing_report run(PolygonMesh& mesh, TriangleMesh& triangles, FaceLabelMap face_labels,
                          TriangleLabelMap triangle_labels)
  {
    start_ = clock::now();
    describe_input();
    if(!place_segmentation()) return finish();
    thin();
    if(!within_output_limits(estimated_simplex_vertices(), "estimated before stage 1")) return finish();
    if(!build(mesh, face_labels)) return finish();
    if(!within_output_limits(num_vertices(mesh), "after stage 1")) return discard(mesh, triangles);
    const auto t_choice = clock::now();
    choose_output_triangulation(mesh);
    // The per-polygon choice of a union's diagonals (choose_output_triangulation_per_polygon()) is
    // tried first; where its output is no success, the shape-only diagonals everywhere, from the
    // same stage-1 mesh, as before that choice existed.
    std::optional<Tube_meshing_report> before_refinement;
    std::vector<typename boost::property_traits<typename boost::property_map<PolygonMesh, CGAL::vertex_point_t>::const_type>::value_type> stage1;
    if(report_.shape_only_polygons > 0)
    {
      before_refinement = report_;
      for(auto v : vertices(mesh)) stage1.push_back(get(CGAL::vertex_point, mesh, v));
    }
    per_polygon_attempt_ = bool(before_refinement);
    if(!refine_and_output(mesh, triangles, triangle_labels)) return discard(mesh, triangles);
    per_polygon_attempt_ = false;
    if(before_refinement && report_.status != Tube_meshing_status::SUCCESS)
    {
      const double first_ms = elapsed_ms(t_choice);
      const std::string first = report_.message;
      report_ = std::move(*before_refinement);
      std::size_t i = 0;
      for(auto v : vertices(mesh)) put(get_property_map(CGAL::vertex_point, mesh), v, stage1[i++]);
      set_shape_only_polygons(nullptr);
      near_surface_ = false;
      near_surface_intersections_.reset();
      self_intersections_.reset();
      search_failed_ = false;
      explained_pairs_ = 0;
      remove_all_elements(triangles); // keeps the caller's label map, which clearing would drop
      if(!refine_and_output(mesh, triangles, triangle_labels)) return discard(mesh, triangles);
      report_.timings_ms["per_polygon_diagonals_attempt"] = first_ms;
      report_.per_polygon_diagonals_failure = first;
    }
    if(fallback_ && report_.status == Tube_meshing_status::VALIDATION_FAILED && !report_.overlap_union.attempted)
      fall_back_to_explained_round(mesh, triangles, face_labels, triangle_labels);
    return finish();
  }

private:
  /// Stage 2 and what follows it up to the verdict; false where the output exceeds `max_triangles`.
  template <typename TriangleLabelMap>
  bool refine_and_output(PolygonMesh& mesh, TriangleMesh& triangles, TriangleLabelMap triangle_labels)
  {
    refine(mesh);
    auto t0 = clock::now();
    validate(mesh);
    triangulate(mesh, triangles, triangle_labels);
    report_.timings_ms["validation"] = elapsed_ms(t0);
    if(!within_triangle_limit(num_faces(triangles))) return false;
    if(overlaps_to_unite(mesh)) unite(triangles, triangle_labels);
    if(refined_union_failed())
    {
      // The per-polygon attempt is retried with shape-only diagonals anyway where it is no
      // success (run()): its union of the stage-1 tubes, accuracy and representation would be
      // discarded, the retry has its own union of the stage-1 tubes (snt_AA0002: both unions of
      // the attempt failed, half of its time).
      if(per_polygon_attempt_)
      {
        conclude(mesh);
        return true;
      }
      unite_stage1_tubes(mesh, triangles, triangle_labels);
    }
    measure_accuracy(triangles);
    conclude(mesh);
    check_representation(triangles);
    return true;
  }

  using Check_kernel = typename Self_intersection_kernel<Kernel>::type;
  // Memoized: the triangulations of one mesh near the surface (the output's choice, its
  // self-intersections, the validation, the output, the accuracy) are computed once.
  using Output_triangle_deviation = Memoized_triangle_deviation<Ideal_surface_triangle_deviation<Kernel>>;
  /// The scratch meshes whose self-intersections are tested (filtered predicates, see the trait).
  using Check_mesh = CGAL::Surface_mesh<typename Check_kernel::Point_3>;
  using face_descriptor = typename boost::graph_traits<PolygonMesh>::face_descriptor;
  using Label_map = typename boost::property_map<PolygonMesh, CGAL::dynamic_face_property_t<Tube_face_label>>::type;

  // ---- the input --------------------------------------------------------------------------

  void describe_input()
  {
    report_.trees = input_.trees.size();
    report_.links = input_.links.size();
    report_.samples = input_.number_of_samples();
    report_.cycle_rank = input_.cycle_rank();
  }

  // ---- output caps (Tube_meshing_parameters::max_simplex_vertices, max_triangles) -----------

  /*
    Stage 1's vertex count before it runs, from below: a ring of m vertices between two
    cross-sections gives 2m simplex vertices (the simplex mesh is the dual of the rings'
    triangles), one ring per thinned sample and per midpoint stage 1 adds, a junction one ring per
    incident link, a cap one; with `straight_stretch_tolerance` on, only the samples its rule
    keeps on the link's whole chain (stage 1 applies it from the terminal rings, which can keep
    one ring more or fewer per straight stretch; the real count is checked after stage 1). Stage 1 places more rings than samples on long links, so the real
    count is 1 to 2.5 times this (DS1-like trees, the shared neurons): a cap this exceeds is
    exceeded for sure, and the real count is checked after stage 1.
  */
  std::size_t estimated_simplex_vertices() const
  {
    const Initial_mesh_parameters& p = parameters.initial_mesh;
    const double abs_tol = absolute_chord_tolerance(p, thinned_);
    auto ring = [&](const auto& s) {
      return ring_size(CGAL::to_double(s.radius), p.relative_chord_tolerance, abs_tol, p.min_ring_size, p.max_ring_size);
    };
    std::size_t v = 0;
    for(const auto& n : thinned_.nodes) v += ring(n.sample) * std::max<std::size_t>(1, n.links.size());
    for(const auto& l : thinned_.links)
    {
      if(p.straight_stretch_tolerance >= 0 && !l.samples.empty())
      {
        // Only the samples the straight-stretch rule keeps on the link's whole chain.
        std::vector<Station> chain{station_of(thinned_.nodes[l.source].sample, 0)};
        for(const auto& s : l.samples) chain.push_back(station_of(s, chain.size()));
        chain.push_back(station_of(thinned_.nodes[l.target].sample, chain.size()));
        const std::vector<Station> kept = drop_straight_stations(chain, p.straight_stretch_tolerance);
        for(std::size_t k = 1; k + 1 < kept.size(); ++k) v += ring(l.samples[kept[k].chain_index - 1]);
      }
      else
        for(const auto& s : l.samples) v += ring(s);
      const bool midpoint = l.samples.empty() && thinned_.nodes[l.source].links.size() > 1 &&
                            thinned_.nodes[l.target].links.size() > 1;  // add_midpoint_samples()
      if(midpoint) v += ring(thinned_.nodes[l.source].sample);
    }
    return 2 * v;
  }

  /// Whether `vertices` simplex vertices (and the 2V - 4 triangles they triangulate into) are
  /// within the caps; if not, the status says which cap, by how much, and when it was found.
  bool within_output_limits(std::size_t vertices, const char* when)
  {
    const std::size_t cap = parameters.max_simplex_vertices;
    if(cap > 0 && vertices > cap)
    {
      limit_exceeded(std::to_string(vertices) + " simplex vertices (" + when + ") exceed max_simplex_vertices = " +
                     std::to_string(cap) + " (--max-simplex-vertices)");
      return false;
    }
    return within_triangle_limit(vertices >= 2 ? 2 * vertices - 4 : 0, when);
  }
  bool within_triangle_limit(std::size_t triangles, const char* when = "in the output")
  {
    const std::size_t cap = parameters.max_triangles;
    if(cap == 0 || triangles <= cap) return true;
    limit_exceeded(std::to_string(triangles) + " triangles (" + when + ") exceed max_triangles = " +
                   std::to_string(cap) + " (--max-triangles)");
    return false;
  }
  void limit_exceeded(const std::string& what)
  {
    report_.status = Tube_meshing_status::OUTPUT_LIMIT_EXCEEDED;
    report_.message = "output size limit: " + what + "; raise the limit or coarsen the resolution";
  }
  /// Ends a run whose output broke a cap: no partial mesh is handed back.
  Tube_meshing_report discard(PolygonMesh& mesh, TriangleMesh& triangles)
  {
    remove_all_elements(mesh);
    remove_all_elements(triangles);
    return finish();
  }

  // ---- stage 0 (paper 3.1) ----------------------------------------------------------------

  void thin()
  {
    const auto t0 = clock::now();
    thinned_ = input_;
    Centerline_thinner<Kernel>(thinned_, parameters.thinning, report_.thinning).run();
    report_.timings_ms["thinning"] = elapsed_ms(t0);
  }

  // ---- stage 1 (paper 3.2) ----------------------------------------------------------------

  template <typename FaceLabelMap>
  bool build(PolygonMesh& mesh, FaceLabelMap face_labels)
  {
    const auto t0 = clock::now();
    // Labels are kept internally too: crossing detection needs them whatever the caller passes.
    // A reused mesh is cleared before they are attached (clearing drops a Surface_mesh's maps).
    if(!is_empty(mesh)) clear(mesh);
    labels_.emplace(get(CGAL::dynamic_face_property_t<Tube_face_label>(), mesh));
    auto vertex_origins = get(CGAL::dynamic_vertex_property_t<Tube_vertex_origin>(), mesh);
    build_ideal_surface();
    set_initial_mesh_parameters();
    const Topology& built = start_from_ ? start_from_round() : parameters.repair_rounds > 0 ? repair(t0) : thinned_;
    fallback_ = std::move(repaired_construction_.fallback);
    if(repaired_construction_) emit_repaired_construction(mesh, vertex_origins);
    else
      report_.initial_mesh = build_initial_tube_mesh(built, mesh, initial_parameters_,
                                                     get_property_map(CGAL::vertex_point, mesh), *labels_, vertex_origins);
    junction_hulls_.clear(); // stage 1 is done: its rounds' hulls are not needed again
    for(auto f : faces(mesh)) put(face_labels, f, get(*labels_, f));
    report_.timings_ms["initial_mesh"] = elapsed_ms(t0);
    if(report_.initial_mesh.ok()) return true;
    report_construction_failure();
    return false;
  }

  /// The ideal surface of the unthinned input: what junction creases are checked against, what
  /// refinement pulls to and what accuracy is measured against.
  void build_ideal_surface()
  {
    ideal_ = std::make_shared<const Ideal_tube_surface<Kernel>>(input_);
    deviation_.emplace(Ideal_surface_triangle_deviation<Kernel>(*ideal_));
  }

  /// Stage 1's parameters, with the ideal surface as the reference of its crease snapping.
  void set_initial_mesh_parameters()
  {
    initial_parameters_ = parameters.initial_mesh;
    if(!initial_parameters_.surface_reference)
    {
      auto ideal = ideal_;
      initial_parameters_.surface_reference = [ideal](const std::array<double, 3>& p) {
        const auto q = ideal->query(to_point<typename Kernel::Point_3>(p));
        return CGAL::to_double(q.signed_distance) / std::max(1e-300, CGAL::to_double(q.local_radius));
      };
    }
  }

  void report_construction_failure()
  {
    report_.status = Tube_meshing_status::CONSTRUCTION_FAILED;
    report_.message = "the initial mesh could not be built: " + report_.initial_mesh.error;
    if(!report_.initial_mesh.overlapping_links.empty())
    {
      // Two branches leaving a node in exactly the same direction overlap: say so, by name.
      report_.status = Tube_meshing_status::CROSSING_BRANCHES;
      report_.crossing_links = report_.initial_mesh.overlapping_links;
      report_.message = "branches of the input overlap in space: " + report_.initial_mesh.error;
    }
  }

  // ---- validity repair (DESIGN 6), before the final build ---------------------------------

  /// One round of the repair: the topologies its mesh was built from, and the report up to it.
  struct Repair_round
  {
    Topology reference, built;
    Validity_repair_report report;
    std::size_t round = 0; ///< 1 for the first build
  };

  /// A construction of stage 1 and what it reported (null: none kept).
  struct Kept_construction
  {
    std::unique_ptr<Simplex_mesh_builder<Kernel>> builder;
    Initial_mesh_report report;
    /// The repair's fallback (`fall_back_to_explained_round()`), carried with the repair it belongs to.
    std::optional<Repair_round> fallback;
    explicit operator bool() const { return bool(builder); }
  };

  /// The repair without crease snapping: its topologies, report and construction.
  struct Crease_free_repair
  {
    Topology reference, built;
    Validity_repair_report report;
    Kept_construction kept;
  };

  /*
    Validity first: where the initial mesh of a tree intersects itself although the input's tubes
    do not overlap there, remove the cross-sections those faces came from and build again. The
    repair removes cross-sections from a copy only (`built_`): `thinned_` stays the reference for
    what overlaps in the input (junction merges are applied to both, so their numbering agrees).
    Returns the topology to build from.
  */
  const Topology& repair(clock::time_point t0)
  {
    // Kept only for the retries below (the repair edits both topologies).
    const Topology before_repair = thinned_;
    const Initial_mesh_parameters given = initial_parameters_;
    repair_from(before_repair, true);
    if(report_.repair.unexplained_pairs > 0 && report_.repair.split_corners > 0)
      retry_without_corner_splits(before_repair, given);
    if(report_.repair.unexplained_pairs > 0 && report_.repair.kept_for_coverage > 0)
      retry_without_coverage(before_repair, given);
    report_.timings_ms["repair"] = elapsed_ms(t0);
    return built_;
  }

  /// The repair of `before` into `thinned_` and `built_`, with or without its coverage rule.
  void repair_from(const Topology& before, bool keep_coverage)
  {
    built_ = before;
    thinned_ = before;
    if(!initial_parameters_.snap_to_creases)
    {
      report_.repair = repair_rounds(thinned_, built_, initial_parameters_, repaired_construction_, keep_coverage);
      return;
    }
    // Vertices on junction creases sit closer to neighbouring branches: where the mesh needed
    // repairs with them, the same repair without them is tried, and the one that intersects
    // itself less (then removes fewer cross-sections) is kept.
    std::optional<Crease_free_repair> off;
    report_.repair = repair_rounds(thinned_, built_, initial_parameters_, repaired_construction_, keep_coverage,
                                   [&](const Validity_repair_report& on) { return crease_free_repair_wins(on, before, keep_coverage, off); });
    if(report_.repair.unexplained_pairs > 0 || repair_cost(report_.repair) > 0)
    {
      if(!off) off.emplace(repair_without_creases(before, keep_coverage));
      keep_crease_free_repair_if_better(std::move(*off));
    }
  }

  /*
    Called after each round of the repair with creases, once it changed the topology (`on`): whether
    its further rounds are wasted, because the repair without creases will be kept whatever they do
    (issue 15: on the 20 000-branch tree the rounds of the repair with creases were thrown away
    for the repair without creases, which builds once and finds nothing to repair; stopping after
    the first round took stage 1 from 161 to 95 s of CPU, with the same output). Once a round removed cross-sections or
    merged junctions, the repair without creases is certain to run (`repair_from`), so it is run now
    (`off`, kept for `repair_from`). It wins when it leaves no unexplained pair and costs less than
    `on` already does: the rounds to come only add to that cost, and where they stop at the last
    topology that built (`repair_rounds`) that one had unexplained pairs (it was repaired). So the
    repair kept, and the output, are the same as after all rounds.
  */
  bool crease_free_repair_wins(const Validity_repair_report& on, const Topology& before, bool keep_coverage,
                               std::optional<Crease_free_repair>& off)
  {
    if(repair_cost(on) == 0) return false;
    if(!off) off.emplace(repair_without_creases(before, keep_coverage));
    return off->report.unexplained_pairs == 0 && repair_cost(off->report) < repair_cost(on);
  }

  /*
    Keeping the input covered (manual, section 5) can leave the repair out of rounds, or out of
    removals, where removing what the intersecting faces blame would have made the mesh valid; and
    corners made junctions take rounds of their own (their links get their radii back). Where
    either rule leaves unexplained intersecting pairs, the repair is done again without it (as it
    was before that rule), and the one whose mesh intersects itself less is kept (the rule's on a
    tie). The kept construction refers to `initial_parameters_` or `retry_parameters_`, which both
    runs set to the same values.
  */
  void retry_without_coverage(const Topology& before, const Initial_mesh_parameters& given)
  {
    retry_keeping_fewer_pairs(given, [&] { repair_from(before, false); });
  }

  void retry_without_corner_splits(const Topology& before, const Initial_mesh_parameters& given)
  {
    retry_keeping_fewer_pairs(given, [&] {
      corner_splits_ = false;
      repair_from(before, true);
      corner_splits_ = true;
    });
  }

  template <class Repair>
  void retry_keeping_fewer_pairs(const Initial_mesh_parameters& given, Repair&& repair_again)
  {
    Topology thinned = thinned_, built = std::move(built_);
    const Validity_repair_report first = report_.repair;
    const Initial_mesh_parameters chosen = initial_parameters_;
    Kept_construction kept = std::move(repaired_construction_);
    initial_parameters_ = given;
    repair_again();
    if(report_.repair.unexplained_pairs < first.unexplained_pairs) return;
    thinned_ = std::move(thinned);
    built_ = std::move(built);
    report_.repair = first;
    initial_parameters_ = chosen;
    repaired_construction_ = std::move(kept);
  }

  static std::size_t repair_cost(const Validity_repair_report& r) { return r.removed_samples + r.merged_nodes; }

  Crease_free_repair repair_without_creases(const Topology& before_repair, bool keep_coverage)
  {
    // A member: the construction kept from the retry refers to its parameters.
    retry_parameters_ = initial_parameters_;
    retry_parameters_.snap_to_creases = false;
    Crease_free_repair off{before_repair, before_repair, Validity_repair_report(), Kept_construction()};
    off.report = repair_rounds(off.reference, off.built, retry_parameters_, off.kept, keep_coverage);
    return off;
  }

  void keep_crease_free_repair_if_better(Crease_free_repair&& off)
  {
    const Validity_repair_report& r_off = off.report;
    if(r_off.unexplained_pairs < report_.repair.unexplained_pairs ||
       (r_off.unexplained_pairs == report_.repair.unexplained_pairs && repair_cost(r_off) < repair_cost(report_.repair)))
    {
      thinned_ = std::move(off.reference);
      built_ = std::move(off.built);
      report_.repair = r_off;
      initial_parameters_ = retry_parameters_;
      repaired_construction_ = std::move(off.kept);
    }
  }

  /*
    `build_initial_tube_mesh()` in its two steps, the construction kept: the repair's last round
    usually built exactly what stage 1 builds (the final topology, the same parameters), and
    emitting that construction again costs a fraction of constructing it a second time, with the
    same mesh (the same emit, into the same empty mesh).
  */
  template <typename Mesh, typename LabelMap, typename OriginMap>
  std::unique_ptr<Simplex_mesh_builder<Kernel>> construct(const Topology& built, const Initial_mesh_parameters& p,
                                                          Mesh& mesh, LabelMap labels, OriginMap origins,
                                                          Initial_mesh_report& report) const
  {
    auto builder = std::make_unique<Simplex_mesh_builder<Kernel>>(built, p, &junction_hulls_);
    report = builder->build();
    Initial_mesh_report emitted = report;
    if(report.ok()) builder->emit(mesh, get_property_map(CGAL::vertex_point, mesh), labels, origins, emitted);
    if(!emitted.ok()) { report = emitted; builder.reset(); }
    return builder;
  }

  template <typename OriginMap>
  void emit_repaired_construction(PolygonMesh& mesh, OriginMap vertex_origins)
  {
    report_.initial_mesh = repaired_construction_.report;
    repaired_construction_.builder->emit(mesh, get_property_map(CGAL::vertex_point, mesh), *labels_, vertex_origins,
                                         report_.initial_mesh);
    repaired_construction_ = Kept_construction();
  }

  static bool never_stop(const Validity_repair_report&) { return false; }

  /*
    The repair removes what the unexplained pairs blame, round after round; at a furcation of many
    children those removals can leave a link bare, and its contraction moves tubes off the input's
    overlaps, so that the last round's mesh has no explained pair and no union is tried, while
    construction failures stay (furcation case 29: manual, section 13). The union resolves the
    construction failures of a mesh that also has explained overlaps (section 8): the last round
    whose mesh still had them (`Kept_construction::fallback`, the most repaired mesh that still
    has the input's overlaps) is meshed again by a second mesher from that round's topologies, with
    the same parameters, into scratch meshes, and its result replaces the first only where it is a
    success. Only where the output failed validation without a union: nothing is added elsewhere
    (the round is moved, not copied, out of the repair's copies).
  */
  template <typename FaceLabelMap, typename TriangleLabelMap>
  void fall_back_to_explained_round(PolygonMesh& mesh, TriangleMesh& triangles, FaceLabelMap face_labels,
                                    TriangleLabelMap triangle_labels)
  {
    const auto t0 = clock::now();
    Tube_mesher again(input_, parameters, ideal_topology_); // same input: its ideal union, once
    again.start_from_ = &*fallback_;
    again.start_snap_to_creases_ = initial_parameters_.snap_to_creases;
    PolygonMesh s_mesh;
    TriangleMesh s_triangles;
    auto s_labels = get(CGAL::dynamic_face_property_t<Tube_face_label>(), s_mesh);
    auto s_triangle_labels = get(CGAL::dynamic_face_property_t<Tube_face_label>(), s_triangles);
    Tube_meshing_report r = again.run(s_mesh, s_triangles, s_labels, s_triangle_labels);
    if(!ideal_topology_) ideal_topology_ = again.known_ideal_topology();
    const double ms = elapsed_ms(t0);
    if(r.status != Tube_meshing_status::SUCCESS)
    {
      report_.timings_ms["repair_fallback"] = ms;
      return;
    }
    replace_with_labelled_copy(s_mesh, s_labels, mesh, face_labels);
    replace_with_labelled_copy(s_triangles, s_triangle_labels, triangles, triangle_labels);
    r.repair.fell_back_to_round = fallback_->round;
    r.repair.last_round_failure = std::string(to_string(report_.status)) + ": " + report_.message;
    r.timings_ms["last_round_attempt"] = elapsed_ms(start_) - ms;
    r.timings_ms["repair_fallback"] = ms;
    report_ = std::move(r);
  }

  /// The start of the mesher of `fall_back_to_explained_round()`: the round's topologies and report, no repair.
  const Topology& start_from_round()
  {
    thinned_ = start_from_->reference;
    built_ = start_from_->built;
    report_.repair = start_from_->report;
    initial_parameters_.snap_to_creases = start_snap_to_creases_;
    return built_;
  }

  /// What one round of the repair removes: cross-sections per link, and bare links to contract.
  struct Repair_plan
  {
    std::map<std::size_t, std::set<std::size_t>> doomed; // link -> chain indices to remove
    std::set<std::size_t> contract;                       // sample-less links between junctions
    bool empty() const { return doomed.empty() && contract.empty(); }
  };

  /*
    Builds the initial mesh of `built` into a scratch mesh, finds the triangle pairs that
    intersect where `reference` has no overlap, and removes the interior cross-sections their
    vertices came from; then again, at most `repair_rounds` times. Where the faces belong to a link
    without cross-sections between two junctions, or to a stub from a junction to a leaf, the
    junctions become one or the stub goes: in both topologies alike, so their numbering stays the
    same and `reference` still tells what overlaps. The final mesh is built by `build()`.
  */
  template <typename Stop = bool (*)(const Validity_repair_report&)>
  Validity_repair_report repair_rounds(Topology& reference, Topology& built, const Initial_mesh_parameters& p,
                                       Kept_construction& kept, bool keep_coverage, Stop stop = &never_stop) const
  {
    using face = typename Check_mesh::Face_index;
    using vertex = typename Check_mesh::Vertex_index;
    Validity_repair_report report, last_report;
    std::map<std::pair<long, long>, bool> verdict;
    // The topologies before the last round's changes: where those made stage 1 fail (links
    // leaving a merged junction side by side), the repair stops at the last one that built.
    std::optional<std::pair<Topology, Topology>> last_built;
    // The construction of `built` as it stands (`kept`), and of the last one that built.
    Kept_construction last_construction;
    // Whether the mesh of `last_built` had explained pairs, and the last round whose mesh had them
    // where every round tested after it had none (`fall_back_to_explained_round()`): moved out of
    // `last_built`, which is copied anew each round anyway, so keeping it copies nothing.
    bool last_built_explained = false;
    std::optional<Repair_round> explained_round;
    auto done = [&](const Validity_repair_report& r) {
      kept.fallback = std::move(explained_round);
      return r;
    };
    kept.fallback.reset();
    std::size_t limit = parameters.repair_rounds;
    for(std::size_t round = 0; round < limit; ++round)
    {
      Check_mesh mesh;
      auto labels = mesh.template add_property_map<face, Tube_face_label>("f:tube_label").first;
      auto origins = mesh.template add_property_map<vertex, Tube_vertex_origin>("v:tube_origin").first;
      ++report.rounds;
      kept.builder = construct(built, p, mesh, labels, origins, kept.report);
      if(!kept.builder)
      {
        kept = Kept_construction();
        if(last_built)
        {
          reference = std::move(last_built->first);
          built = std::move(last_built->second);
          const std::size_t rounds = report.rounds;
          report = last_report;
          report.rounds = rounds;
          kept = std::move(last_construction);
        }
        return done(report);
      }
      // The shape-only triangulation (the output's is chosen after the repair), kept: the
      // cross-sections to remove are found from its triangles' vertices.
      Check_mesh tri;
      std::vector<std::size_t> to_polygon;
      triangulate_output(mesh, get_const_property_map(CGAL::vertex_point, mesh), tri, &to_polygon);
      Triangle_pairs pairs;
      try
      {
        if(!repair_tests_.run(tri, Check_kernel(), pairs)) { report.unexplained_pairs = 0; return done(report); }
      }
      catch(...) { return done(report); }
      // Triangulation keeps the vertices, in order, and lists triangles polygon by polygon.
      const std::vector<face> polygon(mesh.faces().begin(), mesh.faces().end());
      const std::vector<vertex> vertex_of(mesh.vertices().begin(), mesh.vertices().end());
      auto label_of = [&](std::size_t t) { return labels[polygon[to_polygon[t]]]; };
      auto origin_of = [&](typename Check_mesh::Vertex_index v) { return origins[vertex_of[std::size_t(v)]]; };
      seed_united_corners(reference, report.united_corners, verdict);
      const Intersection_classification c = classify_self_intersections(reference, pairs, label_of, verdict);
      const Repair_plan plan =
        plan_repair(built, tri, pairs, c, label_of, origin_of, parameters.representation_tolerance, report);
      if(c.explained > 0) explained_round.reset();
      else if(last_built_explained)
        explained_round = Repair_round{std::move(last_built->first), std::move(last_built->second), last_report, last_report.rounds};
      if(plan.empty()) return done(report);
      last_built.emplace(reference, built);
      last_report = report;
      last_built_explained = c.explained > 0;
      last_construction = std::move(kept);
      kept = Kept_construction();
      const std::size_t splits = report.split_corners;
      apply_repair(plan, reference, built, report, verdict, keep_coverage, corner_splits_);
      if(report.split_corners > splits) limit = rounds_after_split(limit, round, parameters.repair_rounds);
      // Abandoned (its result is not used): `kept` stays empty.
      if(stop(report)) return report;
    }
    // The last topology is built by stage 1 untested: the last round tested may be the fallback.
    if(last_built_explained)
      explained_round = Repair_round{std::move(last_built->first), std::move(last_built->second), last_report, last_report.rounds};
    return done(report);
  }

  /// Which cross-sections and bare links the unexplained pairs of one round blame.
  template <typename Pairs, typename LabelOf, typename OriginOf>
  static Repair_plan plan_repair(const Topology& built, const Check_mesh& tri, const Pairs& pairs,
                                 const Intersection_classification& c, LabelOf label_of, OriginOf origin_of,
                                 double representation_tolerance, Validity_repair_report& report)
  {
    Repair_plan plan;
    auto branching = [&](std::size_t n) { return built.nodes[n].links.size() >= 2; };
    // A link without cross-sections between two junctions, or from a junction to a leaf (a stub
    // whose cap runs into the junction): the junctions become one, the stub goes. Not where that
    // leaves the target's centre outside by more than the representation check allows (manual
    // section 13): the output would be refused, where the fold left in place may still be united.
    // A negative tolerance turns the check off, and this with it.
    auto bare_link = [&](std::size_t l) {
      const auto& L = built.links[l];
      return L.samples.empty() && !contraction_makes_parallel_links(built, l) && branching(L.source) &&
             (branching(L.target) || built.nodes[L.target].links.size() == 1) &&
             !(representation_tolerance >= 0 && contraction_uncovered_excess(built, l) > representation_tolerance);
    };
    report.unexplained_pairs = 0;
    for(std::size_t i = 0; i < pairs.size(); ++i)
    {
      if(c.is_explained[i]) continue;
      ++report.unexplained_pairs;
      const Tube_face_label la = label_of(pairs[i].first), lb = label_of(pairs[i].second);
      for(const Tube_face_label& x : {la, lb})
        if(x.link >= 0 && bare_link(std::size_t(x.link))) plan.contract.insert(std::size_t(x.link));
      if(la.kind == Tube_face_kind::JUNCTION && lb.kind == Tube_face_kind::JUNCTION && la.node >= 0 && lb.node >= 0)
        for(std::size_t l : built.nodes[std::size_t(la.node)].links)
          if(bare_link(l) && (built.links[l].source == std::size_t(lb.node) || built.links[l].target == std::size_t(lb.node)))
            plan.contract.insert(l);
      // A junction polyhedron meeting a link of its own: the link's nearest cross-section to
      // the node goes, so the tube leaves the junction straighter and its ring stands further out.
      for(const auto& xy : {std::make_pair(la, lb), std::make_pair(lb, la)})
      {
        if(xy.first.kind != Tube_face_kind::JUNCTION || xy.first.node < 0 || xy.second.link < 0) continue;
        const auto& L = built.links[std::size_t(xy.second.link)];
        if(L.samples.empty()) continue;
        if(L.source == std::size_t(xy.first.node)) plan.doomed[std::size_t(xy.second.link)].insert(1);
        if(L.target == std::size_t(xy.first.node)) plan.doomed[std::size_t(xy.second.link)].insert(L.samples.size());
      }
      for(std::size_t t : {pairs[i].first, pairs[i].second})
        for(auto v : vertices_around_face(halfedge(typename Check_mesh::Face_index(typename Check_mesh::size_type(t)), tri), tri))
        {
          const Tube_vertex_origin& o = origin_of(v);
          if(o.link == Tube_vertex_origin::none || o.sample == Tube_vertex_origin::none) continue;
          // Interior cross-sections only: chain index 0 and size - 1 are the link's nodes; a face
          // standing at a node gives up the cross-section next to it instead.
          const std::size_t n = built.links[o.link].samples.size();
          if(n == 0) continue;
          plan.doomed[o.link].insert(std::min(std::max<std::size_t>(o.sample, 1), n));
        }
    }
    return plan;
  }

  static void apply_repair(const Repair_plan& plan, Topology& reference, Topology& built,
                           Validity_repair_report& report, std::map<std::pair<long, long>, bool>& verdict,
                           bool keep_coverage, bool corner_splits)
  {
    std::vector<std::pair<std::size_t, std::set<std::size_t>>> corners;
    for(const auto& entry : plan.doomed)
    {
      // What the link may lose and still cover its input (manual, section 5), if asked.
      std::set<std::size_t> d =
          keep_coverage ? covering_removals(reference, built, entry.first, entry.second, report) : entry.second;
      // Narrowed to the floor and still blamed: the corner becomes a junction (after the loop:
      // the split appends a link and a node).
      if(corner_splits && keep_coverage && d == entry.second && !removal_keeps_coverage(reference, built, entry.first, d))
      {
        corners.emplace_back(entry.first, d);
        continue;
      }
      remove_cross_sections(built, entry.first, std::move(d), report);
    }
    apply_corner_splits(corners, reference, built, report, verdict);
    if(plan.contract.empty()) return;
    // Link numbers change: what was said of links so far refers to the old numbering.
    const std::vector<std::size_t> ls(plan.contract.begin(), plan.contract.end());
    const Thinning_parameters unused;
    Thinning_report ignored;
    const std::size_t merged = Centerline_thinner<Kernel>(built, unused, ignored).merge_link_targets(ls);
    Centerline_thinner<Kernel>(reference, unused, ignored).merge_link_targets(ls);
    report.merged_nodes += merged;
    report.links.clear();
    verdict.clear();
  }

  /// The corners `apply_repair` could neither narrow further nor remove: junctions instead, else
  /// removed as before (validity first).
  static void apply_corner_splits(const std::vector<std::pair<std::size_t, std::set<std::size_t>>>& corners,
                                  Topology& reference, Topology& built, Validity_repair_report& report,
                                  std::map<std::pair<long, long>, bool>& verdict)
  {
    for(const auto& c : corners)
    {
      if(split_at_corner(reference, built, c.first, c.second))
      {
        ++report.split_corners;
        report.links.insert(c.first);
        verdict.clear();
        continue;
      }
      const std::size_t united = leave_corner_to_union(reference, built, c.first, c.second);
      if(united != Topology::none)
      {
        report.united_corners.insert(united);
        continue;
      }
      remove_cross_sections(built, c.first, c.second, report);
    }
  }

  /// Removes the cross-sections at chain indices `d` of `built`'s link `l`.
  static void remove_cross_sections(Topology& built, std::size_t l, std::set<std::size_t> d, Validity_repair_report& report)
  {
    auto& samples = built.links[l].samples;
    // A self-loop or a link parallel to another keeps its course (a sample off the chord): a
    // cycle is never repaired away.
    if(d.size() >= samples.size() && link_needs_interior_sample(built, l))
      d.erase(farthest_interior_sample(built, l) + 1);
    if(d.empty()) return;
    for(auto it = d.rbegin(); it != d.rend(); ++it) samples.erase(samples.begin() + long(*it - 1));
    report.removed_samples += d.size();
    report.links.insert(l);
  }

  // ---- the output triangulation: one choice, three places decide it ----------------------

  /// Triangulates as the output is triangulated: near the ideal surface or for the best shapes.
  template <typename Out>
  bool triangulate_as_output(const PolygonMesh& in, Out& out, std::vector<std::size_t>* t2p) const
  {
    return triangulate_output(in, get_const_property_map(CGAL::vertex_point, in), out, t2p, output_deviation());
  }

  /// The deviation the output triangulation follows: the ideal surface's, or none (shape-only).
  const Output_triangle_deviation* output_deviation() const
  {
    return near_surface_ ? &*deviation_ : nullptr;
  }

  /*
    Diagonals near the surface only where they keep the initial mesh free of self-intersections
    (at junctions of the fine preset they can reach a neighbouring sheet): otherwise stage 2 would
    refuse to move a mesh whose shape-only triangles are fine, and should not fit triangles that
    will not be output.
  */
  void choose_output_triangulation(const PolygonMesh& mesh)
  {
    near_surface_intersections_.reset();
    set_shape_only_polygons(nullptr);
    near_surface_ = parameters.triangulate_near_surface;
    if(!near_surface_) return;
    if(parameters.refine_overlaps && parameters.unite_overlaps)
    {
      choose_output_triangulation_per_polygon(mesh);
      return;
    }
    const bool overlaps_may_stay = parameters.refine_overlaps && parameters.unite_overlaps;
    Output_self_intersections si = internal::output_self_intersections(mesh, get_const_property_map(CGAL::vertex_point, mesh),
                                                                       overlaps_may_stay, 0, &*deviation_);
    // Kept for a mesh the union step resolves anyway: one whose shape-only triangles intersect too
    // (else the shape-only ones keep it a simplex mesh, as before).
    near_surface_ = si.free_of_intersections() ||
                    (overlaps_may_stay && only_input_overlaps(mesh, si) &&
                     !internal::output_self_intersections(mesh, get_const_property_map(CGAL::vertex_point, mesh), false)
                        .free_of_intersections());
    // Without refinement the mesh validated is this one: its self-intersections are these (the
    // same call as `output_self_intersections()`'s, when all pairs were listed or there are none).
    if(near_surface_ && parameters.refinement.iterations == 0 && (overlaps_may_stay || !si.intersects))
    {
      self_intersections_ = si;
      search_failed_ = false;
    }
    if(near_surface_ && si.intersects) near_surface_intersections_.emplace(std::move(si));
  }

  /// The polygons (one entry per polygon of `faces(mesh)`) every triangulation near the surface
  /// makes for shape alone (null: none), through the memo the output, its checks and the fit share.
  void set_shape_only_polygons(std::shared_ptr<const std::vector<char>> polygons)
  {
    report_.shape_only_polygons = polygons ? std::size_t(std::count(polygons->begin(), polygons->end(), 1)) : 0;
    deviation_->memo->set_shape_only_faces(std::move(polygons));
  }

  /*
    The output triangulation where the union may resolve the input's overlaps (`refine_overlaps`
    and `unite_overlaps`), chosen per polygon: near the surface everywhere, except the polygons
    whose near-surface triangles intersect where the input's overlaps do not explain it
    (`classify_self_intersections()`: a tube folded onto itself, the diagonals of a face reaching
    a neighbouring sheet), which are triangulated for shape alone, with `ring` rings of
    neighbours in round `ring`; the whole triangulation is tested again after each round (the
    diagonals of a polygon can change those of its neighbours through the conflicts), until every
    intersecting pair is explained, or a round finds no culprit that is not made for shape yet. Were all the diagonals shape-only, unions were fitted and
    output away from the ideal surface everywhere, not only where a tube folds (neurom_Neuron:
    32 of 1571 pairs, navis_1734350788: 53 of 75). Deterministic: the polygons in mesh order, the
    rounds bounded; where they do not converge, or where the shape-only triangles do not intersect
    either (they keep the mesh a simplex mesh, as before), shape-only everywhere.
  */
  void choose_output_triangulation_per_polygon(const PolygonMesh& mesh)
  {
    const auto vpm = get_const_property_map(CGAL::vertex_point, mesh);
    Output_self_intersections si = internal::output_self_intersections(mesh, vpm, true, 0, &*deviation_);
    if(si.free_of_intersections()) return;
    near_surface_ = false;
    if(!si.triangulation_complete || internal::output_self_intersections(mesh, vpm, false).free_of_intersections())
      return;
    const std::vector<face_descriptor> polygon = polygons(mesh);
    std::map<face_descriptor, std::size_t> index;
    for(std::size_t i = 0; i < polygon.size(); ++i) index.emplace(polygon[i], i);
    auto shape_only = std::make_shared<std::vector<char>>(polygon.size(), 0);
    constexpr int rounds = 6;
    for(int ring = 0; ring <= rounds; ++ring)
    {
      if(!si.triangulation_complete) break;
      const std::vector<std::size_t> folded = unexplained_polygons(mesh, si);
      if(folded.empty())
      {
        near_surface_ = true;
        if(si.intersects) near_surface_intersections_.emplace(std::move(si));
        return;
      }
      // Every culprit already made for shape: the diagonals are not to blame, stage 1 intersects
      // itself there (navis_722817260: 2 polygons); more rings would not help.
      const bool stalled = std::all_of(folded.begin(), folded.end(), [&](std::size_t p) { return (*shape_only)[p] != 0; });
      if(ring == rounds || stalled) break;
      std::vector<std::size_t> front = folded;
      for(std::size_t p : front) (*shape_only)[p] = 1;
      for(int r = 0; r < ring; ++r)
      {
        std::vector<std::size_t> next;
        for(std::size_t p : front)
          for(auto h : CGAL::halfedges_around_face(halfedge(polygon[p], mesh), mesh))
          {
            const face_descriptor g = face(opposite(h, mesh), mesh);
            if(g == boost::graph_traits<PolygonMesh>::null_face()) continue;
            const std::size_t q = index.at(g);
            if(!(*shape_only)[q]) { (*shape_only)[q] = 1; next.push_back(q); }
          }
        front = std::move(next);
      }
      set_shape_only_polygons(std::make_shared<const std::vector<char>>(*shape_only));
      si = internal::output_self_intersections(mesh, vpm, true, 0, &*deviation_);
      if(si.free_of_intersections())
      {
        near_surface_ = true;
        return;
      }
    }
    set_shape_only_polygons(nullptr);
  }

  /// The polygons (indices in `faces(mesh)` order, sorted, once each) of the intersecting pairs
  /// of `si` that the input's overlaps do not explain (`classify_self_intersections()`).
  std::vector<std::size_t> unexplained_polygons(const PolygonMesh& mesh, const Output_self_intersections& si) const
  {
    const std::vector<face_descriptor> polygon = polygons(mesh);
    auto label_of = [&](std::size_t t) { return get(*labels_, polygon[si.triangle_to_polygon[t]]); };
    std::map<std::pair<long, long>, bool> verdict;
    seed_united_corners(thinned_, report_.repair.united_corners, verdict); // hairpins left to the union
    const Intersection_classification c = classify_self_intersections(thinned_, si.triangle_pairs, label_of, verdict);
    std::vector<std::size_t> out;
    for(std::size_t i = 0; i < si.triangle_pairs.size(); ++i)
      if(!c.is_explained[i])
      {
        out.push_back(si.triangle_to_polygon[si.triangle_pairs[i].first]);
        out.push_back(si.triangle_to_polygon[si.triangle_pairs[i].second]);
      }
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
    return out;
  }

  /*
    Whether every intersecting triangle pair of the complete triangulation `si` lies where the
    input's own tubes overlap (`classify_self_intersections()`). Then the diagonals near the surface
    are kept for a mesh the union step will resolve, and stage 2 fits and checks the triangles that
    will be output: without them an overlapping input lost the near-surface fit everywhere, not
    only where its tubes cross (the neuron-like tree of test_union: mean deviation 0.026 -> 0.010).
    Where the diagonals near the surface also fold a tube onto itself (neurom_Neuron: 32 of 1571
    pairs), the shape-only ones stay.
  */
  bool only_input_overlaps(const PolygonMesh& mesh, const Output_self_intersections& si) const
  {
    if(!si.triangulation_complete || si.triangle_pairs.empty()) return false;
    const std::vector<face_descriptor> polygon = polygons(mesh);
    auto label_of = [&](std::size_t t) { return get(*labels_, polygon[si.triangle_to_polygon[t]]); };
    std::map<std::pair<long, long>, bool> verdict;
    return classify_self_intersections(thinned_, si.triangle_pairs, label_of, verdict).explained == si.triangle_pairs.size();
  }

  // ---- stage 2 (paper 3.3) ----------------------------------------------------------------

  void refine(PolygonMesh& mesh)
  {
    auto t0 = clock::now();
    if(parameters.refinement.iterations > 0)
    {
      // What refinement is judged against (its minimum angle comes with the refinement's report).
      if(parameters.compute_accuracy) measure_initial_accuracy(mesh);
      t0 = clock::now();
      allow_input_overlaps(mesh);
      group_cones_per_link(mesh);
      keep_stage1_points(mesh);
      if(inside_ && parameters.segmentation.pull) refine_with_segmentation_force(mesh);
      else refine_with_centerline_force(mesh);
    }
    report_.timings_ms["refinement"] = elapsed_ms(t0);
  }

  // ---- the segmentation force (paper 3.3, DESIGN 5) ---------------------------------------

  /// With a segmentation: is it where the centerline is, what is inside (false: INVALID_INPUT, said why).
  bool place_segmentation()
  {
    const Segmentation_parameters& sp = parameters.segmentation;
    if(!sp.volume) return true;
    std::vector<std::array<double, 3>> points;
    for(const auto& node : input_.nodes) points.push_back(to_array(node.sample.point));
    for(const auto& link : input_.links)
      for(const auto& s : link.samples) points.push_back(to_array(s.point));
    const Segmentation_placement placement = check_segmentation_placement(*sp.volume, points, sp.direction);
    Segmentation_report& r = report_.segmentation;
    report_.has_segmentation = true;
    r.source = sp.volume->source;
    r.placement = placement_name(placement.frame);
    r.placement_note = placement.note;
    r.fraction_in_volume = placement.fraction_in_volume;
    if(!placement.ok) return refuse_segmentation(placement.message);
    try
    {
      inside_ = placement.frame == Volume_direction_policy::honour
                  ? std::make_shared<const Segmentation_inside>(*sp.volume, sp)
                  : std::make_shared<const Segmentation_inside>(placed_volume(*sp.volume, placement.frame), sp);
    }
    catch(const std::invalid_argument& e)
    {
      return refuse_segmentation(e.what());
    }
    r.mode = to_string(inside_->mode());
    r.mode_detected = inside_->detected();
    r.mode_reason = inside_->reason();
    return true;
  }

  bool refuse_segmentation(const std::string& why)
  {
    report_.status = Tube_meshing_status::INVALID_INPUT;
    report_.message = why;
    return false;
  }

  // Stage 2 (paper 3.3) pulled to the segmentation, the centerline force where it finds nothing.
  void refine_with_segmentation_force(PolygonMesh& mesh)
  {
    Segmentation_external_force<Kernel> force(inside_, centerline_force(), parameters.segmentation.search_radii,
                                              parameters.segmentation.search_voxels);
    force.set_surface_fit(parameters.fit_surface);
    run_refinement(mesh, force);
    report_.segmentation.vertices_on_segmentation = force.vertices_on_segmentation();
    report_.segmentation.vertices = force.vertices();
  }

  /// The distances of `tm` to the segmentation's surface (its points near the stage-1 mesh, found once).
  Segmentation_distance segmentation_distance_of(const TriangleMesh& tm)
  {
    const double voxel = inside_->voxel_size();
    const double reach = (parameters.segmentation.search_voxels + 2) * voxel;
    if(!segmentation_points_)
    {
      World_box box;
      box.lo.fill(std::numeric_limits<double>::infinity());
      box.hi.fill(-std::numeric_limits<double>::infinity());
      for(auto v : vertices(tm))
      {
        const auto p = to_array(get(CGAL::vertex_point, tm, v));
        for(int a = 0; a < 3; ++a) { box.lo[a] = (std::min)(box.lo[a], p[a] - reach); box.hi[a] = (std::max)(box.hi[a], p[a] + reach); }
      }
      segmentation_points_ = segmentation_surface_points(inside_->field(), box, parameters.segmentation.distance_samples);
    }
    return segmentation_distance(tm, get(CGAL::vertex_point, tm), *inside_, *segmentation_points_, voxel, reach,
                                 parameters.segmentation.distance_samples, parameters.random_seed);
  }

  void measure_initial_accuracy(const PolygonMesh& mesh)
  {
    TriangleMesh tm;
    triangulate_as_output(mesh, tm, nullptr);
    report_.initial_accuracy = accuracy_of(tm);
    report_.has_initial_accuracy = true;
    if(inside_)
    {
      report_.segmentation.before = segmentation_distance_of(tm);
      report_.segmentation.has_before = true;
    }
  }

  // Stage 2 (paper 3.3) pulled to the ideal surface.
  void refine_with_centerline_force(PolygonMesh& mesh) { run_refinement(mesh, centerline_force()); }

  Centerline_external_force<Kernel> centerline_force() const
  {
    Centerline_external_force<Kernel> force(ideal_, parameters.external_force_normal_only);
    force.set_offset(parameters.initial_mesh.outward_offset);
    force.set_surface_fit(parameters.fit_surface);
    if(near_surface_)
    {
      force.set_near_surface_fit(5, 15);
      // The fit triangulates states the refinement's checks have just triangulated (same surface).
      force.set_triangulation_memo(deviation_->memo);
    }
    if(cone_groups_) force.set_polygon_cone_groups(cone_groups_);
    return force;
  }

  /*
    Where stage 2 refines overlapping tubes (`allow_input_overlaps()` allowed their
    intersections), each tube is pulled to its own cones and those of its end junctions
    (`link_cone_groups()`), not to the union: pulled to the union, the walls of one tube inside
    another are drawn to the other's surface and fold (snt_AA0002: genus 51 from 19). The union
    step then resolves the overlap of round tubes. Inputs without overlaps are not affected.
  */
  void group_cones_per_link(const PolygonMesh& mesh)
  {
    cone_groups_.reset();
    if(!allowed_intersections_ || !parameters.overlap_force_per_link) return;
    const Topology& built = parameters.repair_rounds > 0 ? built_ : thinned_;
    auto groups = std::make_shared<Polygon_cone_groups>();
    groups->groups = link_cone_groups(input_, built);
    const std::size_t nl = built.links.size();
    for(face_descriptor f : faces(mesh))
    {
      const Tube_face_label l = get(*labels_, f);
      const std::size_t g = l.node >= 0 ? nl + std::size_t(l.node) : l.link >= 0 ? std::size_t(l.link) : Polygon_cone_groups::none;
      const bool usable = g < groups->groups.size() && !groups->groups[g].empty();
      groups->of_polygon.push_back(usable ? g : Polygon_cone_groups::none);
    }
    cone_groups_ = std::move(groups);
  }

  template <typename Force>
  void run_refinement(PolygonMesh& mesh, const Force& force)
  {
    auto visitor = [&](const Refinement_iteration_stats& s) {
      if(parameters.progress) parameters.progress(s);
      return true;
    };
    // The checks judge the triangles near the surface where the fit aims at them, else the
    // shape-only ones.
    const auto vpm = get_property_map(CGAL::vertex_point, mesh);
    if(refinement_checks_near_surface())
      report_.refinement = refine_simplex_mesh(mesh, vpm, force, parameters.refinement, visitor, *deviation_,
                                               allowed_intersections_);
    else
      report_.refinement = refine_simplex_mesh(mesh, vpm, force, parameters.refinement, visitor, Shape_only_output(),
                                               allowed_intersections_);
    report_.initial_min_triangle_angle = report_.refinement.initial_min_angle;
    report_.refined = true;
  }

  /// Whether stage 2's checks judge the triangles near the surface (else the shape-only ones).
  bool refinement_checks_near_surface() const { return near_surface_ && parameters.fit_surface; }

  // ---- the input's overlaps, allowed to intersect during stage 2 -------------------------

  /// A face label as a value: (link, node, kind).
  using Label_key = std::array<int, 3>;
  static Label_key label_key(const Tube_face_label& l) { return {{l.link, l.node, int(l.kind)}}; }

  /*
    Lets stage 2 refine a mesh that intersects itself where the input's own tubes overlap
    (`parameters.refine_overlaps`): finds the intersecting triangle pairs of the triangulation its
    checks judge, keeps those `classify_self_intersections()` explains, and allows from then on
    every pair of polygons whose labels are those of an explained pair. Allowed by label pair, not
    by the polygon pairs found now: the refinement moves the overlap region (faces of the two
    tubes enter and leave it as they move towards the ideal surface), so a list of polygon pairs
    would go stale at the first step and the guard would restore what it should accept. The price
    is coarseness: any intersection between faces of those two links (or that junction and that
    link) is allowed, also away from where they overlap; the union step resolves any of them, and
    the data force pulls both towards the ideal surface, which separates them there. Every other
    intersection (another link pair, an unexplained pair, a degenerate triangle) stays refused.
    It reads only the mesh, its labels, `thinned_` and what `choose_output_triangulation()` kept
    (the union step may call it).
  */
  void allow_input_overlaps(const PolygonMesh& mesh)
  {
    allowed_intersections_ = nullptr;
    if(!parameters.refine_overlaps) return;
    // The checks' triangles near the surface were chosen free of intersections, or intersecting
    // only where the input overlaps (`choose_output_triangulation()`): those pairs are allowed.
    if(refinement_checks_near_surface() && !near_surface_intersections_) return;
    std::optional<Output_self_intersections> si;
    try
    {
      if(refinement_checks_near_surface()) si = near_surface_intersections_;
      else si.emplace(internal::output_self_intersections(mesh, get_const_property_map(CGAL::vertex_point, mesh), true));
    }
    catch(...) { return; } // the refinement's own check says what it can
    if(!si->triangulation_complete || !si->intersects) return;
    const std::vector<face_descriptor> polygon = polygons(mesh);
    std::vector<Label_key> key_of;
    for(face_descriptor f : polygon) key_of.push_back(label_key(get(*labels_, f)));
    std::set<std::pair<std::size_t, std::size_t>> stuck;
    std::set<std::pair<Label_key, Label_key>> explained =
        explained_label_pairs(*si, polygon, key_of, parameters.unite_overlaps ? &stuck : nullptr);
    if(explained.empty()) return;
    allowed_intersections_ = [key_of = std::move(key_of), explained = std::move(explained),
                              stuck = std::move(stuck)](std::size_t a, std::size_t b) {
      return explained.count(std::minmax(key_of[a], key_of[b])) > 0 || stuck.count(std::minmax(a, b)) > 0;
    };
  }

  /*
    The label pairs (smaller, larger) of the intersecting triangle pairs of `si` that the input's
    overlaps explain (`classify_self_intersections()`); with `unexplained`, the polygon pairs
    (smaller, larger) of the others. Those are stage 1's own intersections that no choice of
    diagonals removes (`choose_output_triangulation_per_polygon()` stalled on them:
    navis_722817260, 2 pairs); the union unites them as it unites the overlaps (its report
    counts them, `unexplained_pairs`), so stage 2 keeps exactly those polygon pairs allowed rather
    than not refining the whole mesh. By polygon pair, not label pair: they are a few faces, and
    allowing every face pair of their links would let those fold anywhere.
  */
  std::set<std::pair<Label_key, Label_key>>
  explained_label_pairs(const Output_self_intersections& si, const std::vector<face_descriptor>& polygon,
                        const std::vector<Label_key>& key_of,
                        std::set<std::pair<std::size_t, std::size_t>>* unexplained = nullptr) const
  {
    auto label_of = [&](std::size_t t) { return get(*labels_, polygon[si.triangle_to_polygon[t]]); };
    std::map<std::pair<long, long>, bool> verdict;
    seed_united_corners(thinned_, report_.repair.united_corners, verdict);
    const Intersection_classification c = classify_self_intersections(thinned_, si.triangle_pairs, label_of, verdict);
    std::set<std::pair<Label_key, Label_key>> explained;
    for(std::size_t i = 0; i < si.triangle_pairs.size(); ++i)
    {
      const std::size_t a = si.triangle_to_polygon[si.triangle_pairs[i].first];
      const std::size_t b = si.triangle_to_polygon[si.triangle_pairs[i].second];
      if(c.is_explained[i]) explained.insert(std::minmax(key_of[a], key_of[b]));
      else if(unexplained) unexplained->insert(std::minmax(a, b));
    }
    return explained;
  }

  // ---- validation (DESIGN 6): CGAL's checks, on every output ------------------------------

  /*
    Validity first: the triangles that are output are the ones validated; where the diagonals
    near the surface make them intersect and the shape-only ones do not, the latter are output.
    Near the surface, the validated triangulation is the output's: its self-intersections are
    computed once, for the check and for the crossing diagnosis. The shape-only validation
    triangulates as `validate_tube_mesh()` without a deviation always has (the near-surface
    programme with no deviation), which may settle a diagonal two faces want differently from
    the shape-only output triangulation: there the diagnosis computes its own.
  */
  void validate(const PolygonMesh& mesh)
  {
    if(near_surface_)
    {
      report_.validation = validation(mesh, *deviation_, known_self_intersections(mesh));
      if(!report_.validation.valid())
      {
        Tube_mesh_validation shape = validation(mesh, No_triangle_deviation(), nullptr);
        if(shape.valid())
        {
          report_.validation = std::move(shape);
          near_surface_ = false;
          self_intersections_.reset(); // of the triangulation no longer output
        }
      }
    }
    else
      report_.validation = validation(mesh, No_triangle_deviation(), nullptr);
    report_.triangulation = near_surface_ ? "near_surface" : "shape";
  }

  /// CGAL's checks (DESIGN 6) on `mesh` and its triangulation near `deviation`.
  template <typename Deviation>
  Tube_mesh_validation validation(const PolygonMesh& mesh, const Deviation& deviation,
                                  const Output_self_intersections* known) const
  {
    using GT = typename CGAL::GetGeomTraits<PolygonMesh>::type;
    return run_validation_checks(mesh, input_.trees.size(), deviation, get_const_property_map(CGAL::vertex_point, mesh),
                                 GT(), known, expected_genera());
  }

  /// One closed surface per tree of the input, of its cycle rank as genus (a forest: all spheres):
  /// thinning and repair must not change the topology, and the output is judged against the input's.
  /// The one change of topology thinning makes on purpose is to drop duplicate links (the same
  /// round cone twice, internal/thinning.h): their cycles are not in the shape, so the thinned
  /// graph's cycle ranks are expected then.
  std::vector<long long> expected_genera() const
  {
    const bool duplicates = report_.thinning.removed_duplicate_links > 0 && thinned_.trees.size() == input_.trees.size();
    std::vector<long long> genera;
    for(const auto& tree : duplicates ? thinned_.trees : input_.trees) genera.push_back((long long)tree.cycle_rank);
    return genera;
  }

  /// The output's self-intersections for the validation, unless their search failed (the
  /// validation then searches itself, and its exception passes on as before).
  const Output_self_intersections* known_self_intersections(const PolygonMesh& mesh)
  {
    const Output_self_intersections& si = output_self_intersections(mesh);
    return search_failed_ ? nullptr : &si;
  }

  template <typename TriangleLabelMap>
  void triangulate(const PolygonMesh& mesh, TriangleMesh& triangles, TriangleLabelMap triangle_labels)
  {
    std::vector<std::size_t> triangle_to_polygon;
    if(!is_empty(triangles)) clear(triangles); // clearing a Surface_mesh drops its property maps
    triangulate_as_output(mesh, triangles, &triangle_to_polygon);
    const std::vector<face_descriptor> polygon = polygons(mesh);
    std::size_t i = 0;
    triangle_labels_.clear();
    for(auto f : faces(triangles))
    {
      triangle_labels_.push_back(get(*labels_, polygon[triangle_to_polygon[i++]]));
      put(triangle_labels, f, triangle_labels_.back());
    }
    report_.vertices = num_vertices(mesh);
    report_.edges = num_edges(mesh);
    report_.faces = num_faces(mesh);
    report_.triangles = num_faces(triangles);
  }

  static std::vector<face_descriptor> polygons(const PolygonMesh& mesh)
  {
    std::vector<face_descriptor> polygon;
    for(auto f : faces(mesh)) polygon.push_back(f);
    return polygon;
  }

  // ---- the union of overlapping tubes (internal/tube_union.h) -----------------------------

  /// Whether the output fails only by intersecting itself, and the input's tubes overlap there
  /// (named by `classify_crossings()`): what the union resolves.
  bool overlaps_to_unite(const PolygonMesh& mesh)
  {
    const Tube_mesh_validation& v = report_.validation;
    if(!parameters.unite_overlaps || v.self_intersection.passed || !v.triangulation_complete) return false;
    using Check = const Tube_mesh_validation::Check*;
    for(Check c : std::initializer_list<Check>{&v.valid_polygon_mesh, &v.closed, &v.manifold, &v.vertex_degree,
                                                 &v.connected_components, &v.euler, &v.orientation, &v.degenerate_faces})
      if(!c->passed) return false;
    classify_crossings(mesh);
    return !report_.crossing_links.empty();
  }

  /*
    Replaces `triangles` by the union of the tubes they bound (CGAL's exact autorefinement, the
    labels kept, enclosed cavities removed) and validates it as a triangle mesh. Where no union
    passes, `triangles` stay as they were and the refusal stands.
  */
  template <typename TriangleLabelMap>
  void unite(TriangleMesh& triangles, TriangleLabelMap triangle_labels)
  {
    const auto t0 = clock::now();
    Tube_union_report& u = report_.overlap_union;
    u.attempted = true;
    u.united_link_pairs = report_.crossing_links.size();
    u.intersecting_pairs = self_intersections_->triangle_pairs.size();
    u.unexplained_pairs = u.intersecting_pairs - explained_pairs_;
    u.expected_components = group_overlapping_trees();
    u.triangles_before = num_faces(triangles);
    Labelled_triangles united;
    auto ideal = ideal_;
    auto local_radius = [ideal](const std::array<double, 3>& p) {
      return CGAL::to_double(ideal->query(to_point<typename Kernel::Point_3>(p)).local_radius);
    };
    Labelled_triangles soup = labelled_triangles(triangles);
    std::vector<std::array<double, 3>> unmoved = soup.points;
    reach_shallow_contacts(soup);
    unite_soup(soup, united, local_radius, triangles, triangle_labels);
    // The move is made for contacts of the input, not checked against the union's genus: where it
    // gives a union that fails (nmv_BG001.CNG: a handle more than the certain ideal genus), the
    // union of the unmoved tubes is what the output would have been without it.
    if(u.contact_vertices_moved > 0 && !(u.united && report_.validation.valid()))
    {
      u.contacts_failure = why_union_failed();
      soup.points = std::move(unmoved);
      united = Labelled_triangles();
      unite_soup(soup, united, local_radius, triangles, triangle_labels);
    }
    report_.timings_ms["union"] = elapsed_ms(t0);
  }

  /// Why the union in the report is no success: its own failure, or the checks it failed.
  std::string why_union_failed() const
  {
    const Tube_union_report& u = report_.overlap_union;
    if(!u.united) return u.failure;
    std::string why = "the union failed validation:";
    for(const std::string& c : report_.validation.failed_checks()) why += " " + c;
    return why;
  }

  /// One union of `soup` into `triangles`, validated, its outcome in the report.
  template <typename LocalRadius, typename TriangleLabelMap>
  void unite_soup(const Labelled_triangles& soup, Labelled_triangles& united, const LocalRadius& local_radius,
                  TriangleMesh& triangles, TriangleLabelMap triangle_labels)
  {
    Tube_union_report& u = report_.overlap_union;
    const Tube_union_outcome o = unite_triangles(soup, united, local_radius, parameters.random_seed);
    u.united = o.united;
    u.cavities_removed = o.cavities_removed;
    u.cavity_volume = o.cavity_volume;
    u.strays_removed = o.strays_removed;
    u.stray_volume = o.stray_volume;
    u.perturbation_attempts = o.perturbation_attempts;
    u.failure = o.failure;
    u.method = o.method;
    u.patches = o.patches;
    u.patches_kept = o.patches_kept;
    u.pinches_separated = o.pinches_separated;
    if(o.united)
    {
      replace_triangles(united, triangles, triangle_labels);
      validate_union(triangles, united.labels);
    }
  }

  // ---- the union of the stage-1 tubes, where that of the refined ones fails ---------------

  /// Where stage 2 refines overlapping tubes, their stage-1 positions (`unite_stage1_tubes()`).
  void keep_stage1_points(const PolygonMesh& mesh)
  {
    stage1_points_.reset();
    if(!allowed_intersections_) return;
    stage1_points_.emplace();
    for(auto v : vertices(mesh)) stage1_points_->push_back(get(CGAL::vertex_point, mesh, v));
  }

  bool refined_union_failed() const
  {
    const Tube_union_report& u = report_.overlap_union;
    return stage1_points_ && report_.refined && u.attempted && !(u.united && report_.validation.valid());
  }

  /*
    Refinement of overlapping tubes can fold them where they run through each other (its checks
    allow intersections between those tubes), and the union of folded tubes can have a stray
    piece or fail (snt_AA0002, per-link force: a separate component of 38 triangles). The tubes of
    stage 1 do not fold: their union is tried next, from the mesh moved back to its stage-1
    positions, and the report says why the refined one failed (`refined_union_failure`). The
    refinement's report stays that of the run whose result was discarded.
  */
  template <typename TriangleLabelMap>
  void unite_stage1_tubes(PolygonMesh& mesh, TriangleMesh& triangles, TriangleLabelMap triangle_labels)
  {
    const std::string why = why_union_failed();
    const double first_ms = report_.timings_ms["union"];
    std::size_t i = 0;
    for(auto v : vertices(mesh)) put(get_property_map(CGAL::vertex_point, mesh), v, (*stage1_points_)[i++]);
    stage1_points_.reset();
    self_intersections_.reset();
    report_.overlap_union = Tube_union_report();
    report_.crossing_links.clear();
    report_.output = "simplex";
    explained_pairs_ = 0;
    auto t0 = clock::now();
    validate(mesh);
    remove_all_elements(triangles); // keeps the caller's label map, which clearing would drop
    triangulate(mesh, triangles, triangle_labels);
    report_.timings_ms["validation"] += elapsed_ms(t0);
    if(overlaps_to_unite(mesh)) unite(triangles, triangle_labels);
    report_.overlap_union.refined_union_failure = why;
    report_.timings_ms["union"] += first_ms;
  }

  /*
    Where the ideal tubes of two links touch by less than their polygons' sagitta, the flat facets
    of both meshes lie inside the ideal surfaces and the union would miss the contact and its
    handle (vascgraph_GraphValidationtrue: manual section 13). The wall vertices of both tubes
    there move towards each other by the polygon's excess over the round tube
    (internal/tube_contacts.h), so the union has the contact. Contacts are the input's, no deeper
    than twice the two polygons' sagittae (deeper ones meet), each side moved onto the nearest
    link of the topology the mesh is built from (whose numbers the faces carry).
  */
  void reach_shallow_contacts(Labelled_triangles& soup)
  {
    Tube_union_report& u = report_.overlap_union;
    const Topology& built = parameters.repair_rounds > 0 ? built_ : thinned_;
    const Initial_mesh_parameters& p = initial_parameters_;
    const double abs_tol = absolute_chord_tolerance(p, built);
    auto half_angle = [&](double r) {
      return pi_d / double(ring_size(r, p.relative_chord_tolerance, abs_tol, p.min_ring_size, p.max_ring_size));
    };
    auto sagitta = [&](double r) { return r * (1 - std::cos(half_angle(r))); };
    auto excess = [&](double r) { return r * (1 / std::cos(half_angle(r)) - 1); };
    std::vector<Tube_contact> contacts =
      tube_contacts(input_, [&](double rP, double rQ) { return 2 * (sagitta(rP) + sagitta(rQ)); });
    u.shallow_contacts = contacts.size();
    if(contacts.empty()) return;
    attach_contacts(contacts, built);
    // A vertex belongs to a link where every face at it is that link's wall or cap.
    const std::size_t none = Topology::none, mixed = none - 1;
    std::vector<std::size_t> point_link(soup.points.size(), none);
    for(std::size_t f = 0; f < soup.triangles.size(); ++f)
    {
      const Tube_face_label& l = soup.labels[f];
      const std::size_t link = l.kind == Tube_face_kind::JUNCTION || l.link < 0 ? mixed : std::size_t(l.link);
      for(std::size_t v : soup.triangles[f])
        point_link[v] = point_link[v] == none || point_link[v] == link ? link : mixed;
    }
    u.contact_vertices_moved = reach_contacts(soup.points, point_link, contacts, excess);
  }

  /// The output triangles as a soup, with their labels (`triangle_labels_`).
  Labelled_triangles labelled_triangles(const TriangleMesh& triangles) const
  {
    Labelled_triangles soup;
    auto index = get(CGAL::dynamic_vertex_property_t<std::size_t>(), triangles);
    const auto vpm = get_const_property_map(CGAL::vertex_point, triangles);
    for(auto v : vertices(triangles))
    {
      put(index, v, soup.points.size());
      soup.points.push_back(to_array(get(vpm, v)));
    }
    for(auto f : faces(triangles))
    {
      std::array<std::size_t, 3> t{};
      int k = 0;
      for(auto v : CGAL::vertices_around_face(halfedge(f, triangles), triangles))
        if(k < 3) t[std::size_t(k++)] = get(index, v);
      soup.triangles.push_back(t);
    }
    soup.labels = triangle_labels_;
    soup.axis_points = axis_points();
    return soup;
  }

  /*
    Points of the axes the tubes are built around, where every component of their union has some:
    each link's samples and points between consecutive ones, half the smaller radius apart (at
    most 64 a segment), so that a piece of a long link without samples holds some too.
  */
  std::vector<std::array<double, 3>> axis_points() const
  {
    const Topology& built = parameters.repair_rounds > 0 ? built_ : thinned_;
    std::vector<std::array<double, 3>> points;
    for(std::size_t l = 0; l < built.links.size(); ++l)
    {
      const auto chain = built.chain(l);
      for(std::size_t i = 0; i + 1 < chain.size(); ++i)
      {
        const std::array<double, 3> a = to_array(chain[i].point), b = to_array(chain[i + 1].point);
        const double r = std::min(CGAL::to_double(chain[i].radius), CGAL::to_double(chain[i + 1].radius));
        const double length = std::sqrt(CGAL::square(b[0] - a[0]) + CGAL::square(b[1] - a[1]) + CGAL::square(b[2] - a[2]));
        const double wanted = r > 0 ? std::ceil(length / (0.5 * r)) : 64.;
        const std::size_t steps = !(wanted >= 1) ? 1 : wanted > 64 ? 64 : std::size_t(wanted);
        for(std::size_t k = 0; k < steps; ++k)
        {
          const double t = double(k) / double(steps);
          points.push_back({a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1]), a[2] + t * (b[2] - a[2])});
        }
      }
      if(!chain.empty()) points.push_back(to_array(chain.back().point));
    }
    for(const auto& node : built.nodes) points.push_back(to_array(node.sample.point)); // isolated nodes too
    return points;
  }

  template <typename TriangleLabelMap>
  void replace_triangles(const Labelled_triangles& united, TriangleMesh& triangles, TriangleLabelMap triangle_labels)
  {
    using vertex = typename boost::graph_traits<TriangleMesh>::vertex_descriptor;
    remove_all_elements(triangles); // the caller's label map must survive
    auto vpm = get_property_map(CGAL::vertex_point, triangles);
    std::vector<vertex> vs;
    vs.reserve(united.points.size());
    for(const auto& p : united.points)
    {
      vs.push_back(add_vertex(triangles));
      put(vpm, vs.back(), typename Kernel::Point_3(p[0], p[1], p[2]));
    }
    for(std::size_t t = 0; t < united.triangles.size(); ++t)
    {
      const std::array<vertex, 3> tri{vs[united.triangles[t][0]], vs[united.triangles[t][1]], vs[united.triangles[t][2]]};
      const auto f = CGAL::Euler::add_face(tri, triangles);
      if(f != boost::graph_traits<TriangleMesh>::null_face()) put(triangle_labels, f, united.labels[t]);
    }
    triangle_labels_ = united.labels;
    report_.output = "union";
    report_.triangles = num_faces(triangles);
    report_.overlap_union.vertices = united.points.size();
    report_.overlap_union.triangles = united.triangles.size();
  }

  /*
    The trees whose tubes overlap (a crossing link pair, or an explained pair of intersecting faces,
    joins their trees) form one connected
    union: `tree_group_[tree]` numbers these groups. Returns their count, the number of
    components the union must have.
  */
  std::size_t group_overlapping_trees()
  {
    const std::size_t n = thinned_.trees.size();
    std::vector<std::size_t> parent(n);
    std::iota(parent.begin(), parent.end(), std::size_t(0));
    auto find = [&](std::size_t x) {
      while(parent[x] != x) x = parent[x] = parent[parent[x]];
      return x;
    };
    for(const auto& lp : report_.crossing_links)
      parent[find(tree_of_link(lp.first))] = find(tree_of_link(lp.second));
    for(const auto& tp : overlapping_trees_)
      if(tp.first < n && tp.second < n) parent[find(tp.first)] = find(tp.second);
    tree_group_.assign(n, 0);
    std::map<std::size_t, std::size_t> number;
    for(std::size_t t = 0; t < n; ++t)
      tree_group_[t] = number.emplace(find(t), number.size()).first->second;
    return number.size();
  }

  std::size_t tree_of_link(std::size_t l) const { return thinned_.nodes[thinned_.links[l].source].tree; }

  std::size_t tree_of(const Tube_face_label& x) const
  {
    if(x.link >= 0 && std::size_t(x.link) < thinned_.links.size()) return tree_of_link(std::size_t(x.link));
    if(x.node >= 0 && std::size_t(x.node) < thinned_.nodes.size()) return thinned_.nodes[std::size_t(x.node)].tree;
    return Topology::none;
  }

  /*
    CGAL's checks on exactly the triangles output (`run_triangle_mesh_validation_checks()`), and
    that the union represents the input: every group of overlapping trees has faces in it.
  */
  void validate_union(const TriangleMesh& triangles, const std::vector<Tube_face_label>& labels)
  {
    using GT = typename CGAL::GetGeomTraits<TriangleMesh>::type;
    Tube_union_report& u = report_.overlap_union;
    report_.validation = run_triangle_mesh_validation_checks(triangles, u.expected_components,
                                                             get_const_property_map(CGAL::vertex_point, triangles), GT());
    std::vector<bool> present(u.expected_components, false);
    for(const Tube_face_label& x : labels)
    {
      const std::size_t t = tree_of(x);
      if(t < tree_group_.size()) present[tree_group_[t]] = true;
    }
    const std::size_t absent = std::size_t(std::count(present.begin(), present.end(), false));
    if(absent > 0)
    {
      report_.validation.connected_components.passed = false;
      report_.validation.connected_components.note =
        std::to_string(absent) + " group(s) of overlapping trees have no face in the union";
    }
    u.genus.clear(); // of this union only (unite() may make a second one)
    u.euler_characteristic.clear();
    for(const auto& c : report_.validation.components)
    {
      u.genus.push_back(c.genus);
      u.euler_characteristic.push_back(c.euler_characteristic);
    }
    check_genus_of_union();
  }

  // ---- the genus of a union against that of the ideal union (internal/union_topology.h) ---

  /// The certified topology of the ideal union of round cones of the input, computed once.
  const Ideal_union_topology& ideal_topology()
  {
    if(!ideal_topology_)
    {
      const auto t0 = clock::now();
      ideal_topology_.emplace(ideal_union_topology(input_));
      report_.timings_ms["union_topology"] = elapsed_ms(t0);
    }
    return *ideal_topology_;
  }

  /*
    No union is a success unless it has the input's topology: where the ideal union's genera are
    certain, the Euler check asks each component of the output for them (multisets, as for trees);
    where they are not (tubes within 1% of a radius of touching), the genus is only reported.
  */
  void check_genus_of_union()
  {
    const Ideal_union_topology& t = ideal_topology();
    Tube_union_report& u = report_.overlap_union;
    u.ideal_genus_evaluated = t.evaluated;
    u.ideal_genus_certain = t.certain;
    u.ideal_genera = t.genera;
    u.ideal_genus = std::accumulate(t.genera.begin(), t.genera.end(), 0LL);
    u.ideal_balls = t.balls;
    u.ideal_genus_note = t.note;
    if(t.certain) check_genera_of_ideal_union(report_.validation, t.genera);
  }

  // ---- accuracy against the ideal surface (DESIGN 7) --------------------------------------

  void measure_accuracy(const TriangleMesh& triangles)
  {
    if(!parameters.compute_accuracy) return;
    const auto t0 = clock::now();
    report_.accuracy = accuracy_of(triangles);
    report_.has_accuracy = true;
    if(inside_)
    {
      report_.segmentation.after = segmentation_distance_of(triangles);
      report_.segmentation.has_after = true;
    }
    report_.timings_ms["accuracy"] = elapsed_ms(t0);
  }

  Tube_accuracy accuracy_of(const TriangleMesh& tm) const
  {
    return tube_accuracy(tm, get(CGAL::vertex_point, tm), *ideal_, parameters.accuracy_samples, parameters.random_seed);
  }

  // ---- the verdict, and crossing branches (DESIGN 6) --------------------------------------

  /*
    No success unless the output represents the input: a valid output whose triangles leave out a
    sample centre of the unthinned input (beyond `representation_tolerance` local radii) is
    refused. Checked last, on exactly the triangles output (the union's where it applies).
  */
  void check_representation(const TriangleMesh& triangles)
  {
    if(report_.status != Tube_meshing_status::SUCCESS || !(parameters.representation_tolerance >= 0)) return;
    const auto t0 = clock::now();
    report_.representation = internal::check_representation(triangles, get(CGAL::vertex_point, triangles), input_,
                                                            parameters.representation_tolerance);
    report_.timings_ms["representation"] = elapsed_ms(t0);
    const Tube_representation_check& r = report_.representation;
    if(!r.evaluated || r.passed) return;
    std::ostringstream os;
    os << "the output leaves out part of the input: " << r.samples_missed << " of the " << r.samples_checked
       << " input sample centres lie outside it by more than " << r.tolerance << " local radii";
    const auto& m = r.missed.front();
    os << " (worst: input vertex " << m.vertex << " at (" << m.x << ", " << m.y << ", " << m.z << "), radius "
       << m.radius << ", " << m.outside << " outside = " << m.outside_rel << " local radii); it was: " << report_.message;
    report_.status = Tube_meshing_status::MISSES_INPUT;
    report_.message = os.str();
  }

  void conclude(const PolygonMesh& mesh)
  {
    if(report_.overlap_union.attempted) return conclude_union();
    if(report_.validation.valid())
    {
      report_.status = Tube_meshing_status::SUCCESS;
      report_.message = report_.cycle_rank == 0
                          ? "valid: closed, manifold, genus 0 per tree, no self-intersection, outward"
                          : "valid: closed, manifold, genus " + std::to_string(report_.validation.euler.genus) +
                              " (the cycle rank of the graph), no self-intersection, outward";
      if(report_.repair.removed_samples > 0 || report_.repair.merged_nodes > 0)
        report_.message += " (after removing " + std::to_string(report_.repair.removed_samples) +
                           " cross-sections and merging " + std::to_string(report_.repair.merged_nodes) +
                           " nodes where the construction intersected itself)";
      return;
    }
    report_.status = Tube_meshing_status::VALIDATION_FAILED;
    report_.message = validation_failure_message(report_.validation);
    if(!report_.validation.self_intersection.passed) classify_crossings(mesh);
  }

  /// "validation failed: " and the checks that failed, with the self-intersection's pair count.
  static std::string validation_failure_message(const Tube_mesh_validation& v)
  {
    std::ostringstream os;
    os << "validation failed";
    const std::vector<std::string> failed = v.failed_checks();
    for(std::size_t i = 0; i < failed.size(); ++i)
    {
      os << (i ? ", " : ": ") << failed[i];
      if(failed[i] == "self_intersection" && v.self_intersection.evaluated)
        os << " (" << (v.self_intersection.truncated ? "at least " : "") << v.self_intersection.intersecting_pairs
           << " intersecting triangle pairs)";
    }
    return os.str();
  }

  /// The verdict on the union: success when its triangles pass every check, else the refusal stands.
  void conclude_union()
  {
    const Tube_union_report& u = report_.overlap_union;
    if(u.united && report_.validation.valid())
    {
      long long genus = 0;
      for(long long g : u.genus) genus += g;
      std::ostringstream os;
      os << "valid: union of " << u.united_link_pairs << " overlapping link pair" << (u.united_link_pairs == 1 ? "" : "s")
         << ", " << report_.validation.components.size() << " component" << (report_.validation.components.size() == 1 ? "" : "s")
         << ", genus " << genus << "; closed, manifold, no self-intersection, outward";
      if(u.cavities_removed > 0) os << "; " << u.cavities_removed << " enclosed cavit" << (u.cavities_removed == 1 ? "y" : "ies") << " removed";
      if(u.perturbation_attempts > 0) os << "; after " << u.perturbation_attempts << " perturbed attempt(s)";
      if(u.unexplained_pairs > 0)
        os << "; " << u.unexplained_pairs << " of the " << u.intersecting_pairs
           << " intersecting triangle pairs were not explained by overlaps of the input (construction failures), united too";
      os << ". Only the triangles are valid (output: union)";
      report_.status = Tube_meshing_status::SUCCESS;
      report_.message = os.str();
      return;
    }
    const std::string why = why_union_failed();
    if(refuse_union_of_wrong_genus(why)) return;
    report_.message += "; the union of the overlapping tubes was tried and failed: " + why;
  }

  /// A union that passes every check but has a genus the certified ideal union does not: the
  /// output does not represent the input's topology (validation_failed, both genera named).
  bool refuse_union_of_wrong_genus(const std::string& why)
  {
    const Tube_union_report& u = report_.overlap_union;
    const auto& e = report_.validation.euler;
    if(!u.united || !u.ideal_genus_certain || !e.evaluated || e.passed || !e.genus_predicted) return false;
    report_.overlap_union.genus_refused = true; // the fine retry's cue (make_tube_mesh.h)
    report_.status = Tube_meshing_status::VALIDATION_FAILED;
    report_.message = "validation failed: " + e.note + "; " + why;
    if(!u.refined_union_failure.empty()) report_.message += " (the union of the refined tubes failed too: " + u.refined_union_failure + ")";
    return true;
  }

  /// The self-intersections of the output triangulation, every pair, computed once (on a scratch
  /// copy with filtered predicates: `Self_intersection_kernel`); none when the search throws.
  const Output_self_intersections& output_self_intersections(const PolygonMesh& mesh)
  {
    if(self_intersections_) return *self_intersections_;
    const auto vpm = get_const_property_map(CGAL::vertex_point, mesh);
    try
    {
      self_intersections_.emplace(internal::output_self_intersections(mesh, vpm, true, 0, output_deviation()));
      search_failed_ = false;
    }
    catch(...)
    {
      Output_self_intersections none;
      Check_mesh tri;
      none.triangulation_complete = triangulate_as_output(mesh, tri, &none.triangle_to_polygon);
      self_intersections_.emplace(std::move(none));
      search_failed_ = true;
    }
    return *self_intersections_;
  }

  /*
    Where the mesh self-intersects, look whether the input's own tubes overlap there (two branches
    crossing, siblings running into each other beyond their junction, a branch folding back onto
    itself). Such inputs have no intersection-free tube mesh without a union step; the report
    names the branches instead of just failing.
  */
  void classify_crossings(const PolygonMesh& mesh)
  {
    const Output_self_intersections& si = output_self_intersections(mesh);
    const std::vector<face_descriptor> polygon = polygons(mesh);
    auto label_of = [&](std::size_t t) { return get(*labels_, polygon[si.triangle_to_polygon[t]]); };
    std::map<std::pair<long, long>, bool> verdict;
    seed_united_corners(thinned_, report_.repair.united_corners, verdict);
    const Intersection_classification c = classify_self_intersections(thinned_, si.triangle_pairs, label_of, verdict);
    report_.crossing_links.assign(c.crossing.begin(), c.crossing.end());
    if(report_.crossing_links.empty()) return;
    const std::size_t pairs = si.triangle_pairs.size(), explained = c.explained;
    explained_pairs_ = explained;
    // Which trees overlap, from the faces themselves: a lone soma has no link to name it by.
    overlapping_trees_.clear();
    for(std::size_t i = 0; i < pairs; ++i)
      if(c.is_explained[i])
        overlapping_trees_.insert({tree_of(label_of(si.triangle_pairs[i].first)), tree_of(label_of(si.triangle_pairs[i].second))});
    report_.status = Tube_meshing_status::CROSSING_BRANCHES;
    std::ostringstream os;
    os << "branches of the input overlap in space (" << report_.crossing_links.size() << " pair"
       << (report_.crossing_links.size() > 1 ? "s" : "") << " of links, first: " << report_.crossing_links[0].first
       << " and " << report_.crossing_links[0].second << "); " << explained << " of the " << pairs
       << " intersecting triangle pairs lie there. A tube mesh of such an input cannot be intersection-free"
          " without a union of the overlapping parts";
    if(explained < pairs)
      os << "; the other " << pairs - explained
         << " pairs are where the construction itself failed (see repair.unexplained_pairs)";
    report_.message = os.str();
  }

  Tube_meshing_report finish()
  {
    report_.timings_ms["total"] = elapsed_ms(start_);
    report_.memory = current_memory_usage();
    return report_;
  }

  const Topology& input_;
  const Tube_meshing_parameters& parameters;
  clock::time_point start_;
  Tube_meshing_report report_;
  Topology thinned_;                 ///< after stage 0; the reference for what overlaps in the input
  Topology built_;                   ///< the repaired copy the mesh is built from (with the repair on)
  Initial_mesh_parameters initial_parameters_;
  Initial_mesh_parameters retry_parameters_; ///< the repair's retry without creases
  bool per_polygon_attempt_ = false;         ///< stage 2 and the union of the per-polygon diagonals, retried if no success
  bool corner_splits_ = true;                ///< the repair makes corners junctions (off in its retry without)
  /// The repair's construction of `built_` with `initial_parameters_`, for stage 1 to emit (null: none).
  Kept_construction repaired_construction_;
  /// The repair's last round whose mesh had explained overlaps, where later ones had none (`fall_back_to_explained_round()`).
  std::optional<Repair_round> fallback_;
  const Repair_round* start_from_ = nullptr; ///< the round a fallback mesher starts from (null: thinning and repair)
  bool start_snap_to_creases_ = true;        ///< with `start_from_`: the repair's crease snapping
  /// The repair's self-intersection tests, each against the last (its rounds and retries rebuild
  /// the whole mesh but change it in places: only what changed is tested again, issue 15).
  mutable Incremental_self_intersections repair_tests_;
  /// The junction hulls of the repair's builds, for its later builds (most junctions do not change).
  mutable Junction_hull_memo junction_hulls_;
  std::shared_ptr<const Ideal_tube_surface<Kernel>> ideal_;
  std::optional<Ideal_union_topology> ideal_topology_; ///< of the ideal union, once a union is validated
  std::optional<Output_triangle_deviation> deviation_;
  bool near_surface_ = false;        ///< the output's diagonals follow the ideal surface
  /// The stage-1 mesh's intersections near the surface, where the input's overlaps explain them all
  /// (`choose_output_triangulation()`; empty: none, or the diagonals are shape-only).
  std::optional<Output_self_intersections> near_surface_intersections_;
  std::optional<Label_map> labels_;  ///< face labels of the simplex mesh
  std::shared_ptr<const Segmentation_inside> inside_; ///< the segmentation force's function (with a segmentation)
  std::optional<std::vector<std::array<double, 3>>> segmentation_points_; ///< its surface near the mesh
  /// Which intersecting polygon pairs stage 2 accepts (`allow_input_overlaps()`; empty: none).
  Allowed_self_intersections allowed_intersections_;
  /// Per polygon, the cones stage 2 pulls it to (`group_cones_per_link()`; null: every cone).
  std::shared_ptr<const Polygon_cone_groups> cone_groups_;
  /// The stage-1 positions of a mesh whose overlapping tubes stage 2 refines (`keep_stage1_points()`).
  std::optional<std::vector<typename boost::property_traits<
    typename boost::property_map<PolygonMesh, CGAL::vertex_point_t>::const_type>::value_type>> stage1_points_;
  std::optional<Output_self_intersections> self_intersections_; ///< of the output triangulation
  bool search_failed_ = false;       ///< the search for `self_intersections_` threw
  std::vector<Tube_face_label> triangle_labels_; ///< of the output triangles, in `faces(triangles)` order
  std::size_t explained_pairs_ = 0;  ///< of `self_intersections_`, those the input's overlaps explain
  std::vector<std::size_t> tree_group_; ///< per tree: its group of overlapping trees
  std::set<std::pair<std::size_t, std::size_t>> overlapping_trees_; ///< trees of the explained intersecting faces
};

} // namespace internal
} // namespace CGAL_tubes

#endif // CGAL_TUBES_INTERNAL_TUBE_MESHER_H
