// Copyright (c) 2026 CGAL_tubes developers.
// SPDX-License-Identifier: GPL-3.0-or-later
// Tests of stage 1, the initial simplex mesh (paper 3.2, DESIGN 4.4 - 4.6), alone and through the
// pipeline: exact counts derived from the construction, the furcation suite, random trees, both
// FaceGraph models and both kernels, labels, determinism.

#include <CGAL_tubes/Centerline_graph.h>
#include <CGAL_tubes/Centerline_topology.h>
#include <CGAL_tubes/IO/read_SWC.h>
#include <CGAL_tubes/Ideal_tube_surface.h>
#include <CGAL_tubes/Tube_mesh_labels.h>
#include <CGAL_tubes/initial_tube_mesh.h>
#include <CGAL_tubes/internal/point_conversion.h>
#include <CGAL_tubes/internal/robust_kernel.h>
#include <CGAL_tubes/internal/round_cone.h>
#include <CGAL_tubes/internal/self_intersection.h>
#include <CGAL_tubes/internal/validity_repair.h>
#include <CGAL_tubes/make_tube_mesh.h>
#include <CGAL_tubes/thin_centerline.h>
#include <CGAL_tubes/validation.h>

#include "fixtures.h"

#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polyhedron_3.h>
#include <CGAL/Simple_cartesian.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/boost/graph/generators.h>
#include <CGAL/boost/graph/graph_traits_Polyhedron_3.h>
#include <CGAL/boost/graph/properties_Polyhedron_3.h>

#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <iterator>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

using Epick = CGAL::Exact_predicates_inexact_constructions_kernel;
using SC = CGAL::Simple_cartesian<double>;
using Mesh = CGAL::Surface_mesh<Epick::Point_3>;
namespace params = CGAL_tubes::parameters;

namespace {

template <typename K>
CGAL_tubes::Centerline_topology<K> topology_of(const fixtures::Fixture<K>& f)
{
  return CGAL_tubes::make_centerline_topology(f.graph, CGAL_tubes::centerline_point_map(f.graph),
                                              CGAL_tubes::centerline_radius_map(f.graph), f.roots);
}

// A straight tube along +z: `samples` samples (2 nodes + samples - 2 intermediate), `spacing` apart.
template <typename K>
CGAL_tubes::Centerline_topology<K> straight_tube(std::size_t samples, double spacing, double radius)
{
  CGAL_tubes::Centerline_graph<K> g;
  for(std::size_t i = 0; i < samples; ++i)
  {
    CGAL_tubes::Centerline_sample<K> s;
    s.point = typename K::Point_3(0, 0, spacing * double(i));
    s.radius = radius;
    add_vertex(s, g);
    if(i > 0) add_edge(i - 1, i, g);
  }
  return CGAL_tubes::make_centerline_topology(g, CGAL_tubes::centerline_point_map(g),
                                              CGAL_tubes::centerline_radius_map(g), {0});
}

// Ring size rule of DESIGN 4.4, written here independently of cross_sections.h.
std::size_t expected_ring_size(double r, double rel, double abs_tol, std::size_t lo, std::size_t hi)
{
  double eps = rel;
  if(abs_tol > 0) eps = std::min(eps, abs_tol / r);
  const std::size_t m = std::size_t(std::ceil(CGAL_PI / std::acos(1 - eps) - 1e-9));
  return std::min(hi, std::max(lo, m));
}

template <typename PolygonMesh>
std::size_t vertices_not_of_degree_3(const PolygonMesh& pm)
{
  std::size_t bad = 0;
  for(auto v : vertices(pm))
    if(degree(v, pm) != 3) ++bad;
  return bad;
}

template <typename PolygonMesh>
std::map<std::size_t, std::size_t> face_degree_histogram(const PolygonMesh& pm)
{
  std::map<std::size_t, std::size_t> h;
  for(auto f : faces(pm)) ++h[degree(f, pm)];
  return h;
}

template <typename PolygonMesh>
std::vector<double> coordinates(const PolygonMesh& pm)
{
  std::vector<double> out;
  for(auto v : vertices(pm))
  {
    const auto& p = get(CGAL::vertex_point, pm, v);
    out.push_back(CGAL::to_double(p.x()));
    out.push_back(CGAL::to_double(p.y()));
    out.push_back(CGAL::to_double(p.z()));
  }
  return out;
}

// The vertex positions as a sorted list: equal for two meshes that differ only in vertex order.
template <typename PolygonMesh>
std::vector<std::array<double, 3>> sorted_points(const PolygonMesh& pm)
{
  std::vector<std::array<double, 3>> out;
  for(auto v : vertices(pm))
  {
    const auto& p = get(CGAL::vertex_point, pm, v);
    out.push_back({CGAL::to_double(p.x()), CGAL::to_double(p.y()), CGAL::to_double(p.z())});
  }
  std::sort(out.begin(), out.end());
  return out;
}

// Number of entries that differ, and the largest difference.
inline std::pair<std::size_t, double> compare(const std::vector<double>& a, const std::vector<double>& b)
{
  std::size_t n = 0;
  double d = 0;
  for(std::size_t i = 0; i < std::min(a.size(), b.size()); ++i)
    if(a[i] != b[i]) { ++n; d = std::max(d, std::abs(a[i] - b[i])); }
  return {n, d};
}
inline std::vector<double> flat(const std::vector<std::array<double, 3>>& p)
{
  std::vector<double> out;
  for(const auto& q : p) out.insert(out.end(), q.begin(), q.end());
  return out;
}

bool is_end(const CGAL_tubes::Centerline_topology<Epick>& t, std::size_t n)
{
  const auto& N = t.nodes[n];
  return N.links.size() == 1 && t.links[N.links[0]].source != t.links[N.links[0]].target;
}

// The thinning make_tube_mesh() applies with its default parameters (the library's).
CGAL_tubes::Centerline_topology<Epick> thinned_like_pipeline(const CGAL_tubes::Centerline_topology<Epick>& t)
{
  CGAL_tubes::Centerline_topology<Epick> out = t;
  CGAL_tubes::thin_centerline(out);
  return out;
}

struct Pipeline_run
{
  CGAL_tubes::Tube_meshing_report report;
  Mesh mesh;
  std::size_t trees = 0;
};

Pipeline_run run_pipeline(const std::string& name, bool accuracy)
{
  Pipeline_run run;
  const auto f = fixtures::make<Epick>(name);
  const auto topo = topology_of(f);
  run.trees = topo.trees.size();
  Mesh triangles;
  CGAL_tubes::Tube_meshing_parameters p;
  p.compute_accuracy = accuracy;
  p.refinement.iterations = 0; // stages 0 and 1 only: what these tests check
  run.report = CGAL_tubes::make_tube_mesh(topo, run.mesh, triangles, p);
  return run;
}

// The properties every valid pipeline output has, checked independently of validate_tube_mesh.
void check_valid_run(const std::string& name, const Pipeline_run& run)
{
  const auto& r = run.report;
  INFO(name << ": status " << CGAL_tubes::to_string(r.status) << " (" << r.message << ")");
  CHECK(r.status == CGAL_tubes::Tube_meshing_status::SUCCESS);
  CHECK(r.validation.valid());
  for(const std::string& c : r.validation.failed_checks()) INFO("failed check: " << c);
  CHECK(r.validation.connected_components.found == run.trees);
  REQUIRE(r.validation.components.size() == run.trees);
  for(const auto& c : r.validation.components) CHECK(c.euler_characteristic == 2);
  CHECK(vertices_not_of_degree_3(run.mesh) == 0);
  const long long V = (long long)num_vertices(run.mesh), E = (long long)num_edges(run.mesh),
                  F = (long long)num_faces(run.mesh);
  CHECK(V - E + F == 2 * (long long)run.trees);
  CHECK(2 * E == 3 * V);
  CHECK(r.vertices == std::size_t(V));
}

} // namespace

// ------------------------------------------------------------------------------------------------
// 1. Exact counts of a straight tube (derived from the builder's rules).
//
// Primal triangulation: R rings of m vertices, a cap at each end with `cap_rings` rings of m
// vertices and a pole: Vp = R m + 2 (cap_rings m + 1). Both nodes are ends, so every one of the K
// chain samples is a station: R = K by default. The tube is straight with one radius, so the
// straight-stretch rule (`straight_stretch_tolerance` 0.02, opt-in) keeps the two ends and, the
// samples being 2 radii apart and a span at most 8 radii long, every fourth one between:
// R = 1 + ceil((K - 1) / 4) (K = 2, 3, 6: R = 2, 2, 3). A closed genus-0 triangulation has
// Fp = 2 Vp - 4 triangles.
// The simplex mesh is the dual: V = Fp, F = Vp, E = 3 V / 2 (every vertex of degree 3).
// Face degrees (valence of primal vertices): strips between equal rings alternate strictly, so a
// ring vertex has 3 triangles per adjacent strip (hexagon), the last cap ring 3 + 2 (pentagon),
// each pole m: 2 m-gons, 2 m pentagons, the rest hexagons (sum (6 - deg) = 12).
TEST_CASE("straight tube: exact counts of the initial mesh", "[initial_mesh][counts]")
{
  struct Case { double rel; std::size_t lo, hi, cap_rings, m; };
  // m = ceil(pi / acos(1 - eps)): 0.077 -> 7.94 -> 8; 0.0385 -> 11.28 -> 12; 0.2 -> 4.88 -> 5 -> floor 6;
  // 0.077 with floor 10 -> 10; 0.0385 with ceiling 9 -> 9; 0.01 -> 22.2 -> 23.
  const std::vector<Case> cases = {
    {0.077, 6, 64, 1, 8},  {0.0385, 6, 64, 1, 12}, {0.2, 6, 64, 1, 6},  {0.077, 10, 64, 1, 10},
    {0.0385, 6, 9, 1, 9},  {0.01, 6, 64, 1, 23},   {0.077, 6, 64, 0, 8}, {0.077, 6, 64, 2, 8},
    {0.077, 6, 64, 3, 8},  {0.0385, 6, 64, 4, 12}, {0.2, 3, 64, 1, 5},
  };
  for(const std::size_t K : {2u, 3u, 6u})
    for(const Case& c : cases)
    {
      INFO("K = " << K << ", rel = " << c.rel << ", ring sizes [" << c.lo << ", " << c.hi << "], cap_rings = " << c.cap_rings);
      REQUIRE(expected_ring_size(1.0, c.rel, 0, c.lo, c.hi) == c.m);
      const auto topo = straight_tube<Epick>(K, 2.0, 1.0);
      REQUIRE(topo.nodes.size() == 2);
      REQUIRE(topo.links.size() == 1);
      REQUIRE(topo.links[0].samples.size() == K - 2);
      CGAL_tubes::Initial_mesh_parameters p;
      p.relative_chord_tolerance = c.rel;
      p.absolute_chord_tolerance = 0;
      p.min_ring_size = c.lo;
      p.max_ring_size = c.hi;
      p.cap_rings = c.cap_rings;
      Mesh mesh;
      const auto report = CGAL_tubes::make_initial_tube_mesh(topo, mesh, params::initial_mesh_parameters(p));
      REQUIRE(report.ok());
      const std::size_t m = c.m;
      const std::size_t Vp = K * m + 2 * (c.cap_rings * m + 1), Fp = 2 * Vp - 4;
      CHECK(report.rings == K);
      const std::size_t R = 1 + (K - 1 + 3) / 4;
      CGAL_tubes::Initial_mesh_parameters straight = p;
      straight.straight_stretch_tolerance = 0.02;
      Mesh fewer;
      const auto straight_report = CGAL_tubes::make_initial_tube_mesh(topo, fewer, params::initial_mesh_parameters(straight));
      REQUIRE(straight_report.ok());
      CHECK(straight_report.rings == R);
      CHECK(num_vertices(fewer) == 2 * (R * m + 2 * (c.cap_rings * m + 1)) - 4);
      CHECK(report.caps == 2);
      CHECK(report.junctions == 0);
      CHECK(report.max_furcation_order == 0);
      CHECK(num_vertices(mesh) == Fp);
      CHECK(num_faces(mesh) == Vp);
      CHECK(2 * num_edges(mesh) == 3 * Fp);
      CHECK((long long)num_vertices(mesh) - (long long)num_edges(mesh) + (long long)num_faces(mesh) == 2);
      CHECK(vertices_not_of_degree_3(mesh) == 0);
      std::map<std::size_t, std::size_t> expected_faces;
      expected_faces[m] += 2;
      expected_faces[5] += 2 * m;
      if(Vp > 2 + 2 * m) expected_faces[6] += Vp - 2 - 2 * m;
      CHECK(face_degree_histogram(mesh) == expected_faces);
      const auto v = CGAL_tubes::validate_tube_mesh(mesh, 1);
      for(const std::string& f : v.failed_checks()) INFO("failed check: " << f);
      CHECK(v.valid());
    }
}

TEST_CASE("straight tube: default parameters follow the absolute tolerance of the thickest radius",
          "[initial_mesh][counts]")
{
  // Default: absolute tolerance = half the relative one times the largest radius, so at that radius
  // eps = 0.0385 and m = 12 (not 8); 5 rings, cap_rings 1: Vp = 5*12 + 2*13 = 86, V = 168.
  const auto topo = straight_tube<Epick>(5, 2.0, 1.0);
  Mesh mesh;
  const auto report = CGAL_tubes::make_initial_tube_mesh(topo, mesh);
  REQUIRE(report.ok());
  CHECK(num_faces(mesh) == 86);
  CHECK(num_vertices(mesh) == 168);
  // Same through the pipeline: samples 2 radii apart survive the thinning (min spacing 1 radius).
  Mesh pm, tri;
  const auto pr = CGAL_tubes::make_tube_mesh(topo, pm, tri, params::number_of_iterations(0));
  CHECK(pr.valid());
  CHECK(pr.thinning.samples_after == 5);
  CHECK(pr.initial_mesh.rings == 5);
  CHECK(pr.vertices == 168);
  CHECK(pr.faces == 86);
  CHECK(pr.triangles == 2 * 168 - 4);
}

TEST_CASE("straight tube: face labels and vertex origins", "[initial_mesh][labels]")
{
  using namespace CGAL_tubes;
  for(const std::size_t cap_rings : {0u, 1u, 3u})
  {
    INFO("cap_rings = " << cap_rings);
    const std::size_t K = 4, m = 8;
    const auto topo = straight_tube<Epick>(K, 2.0, 1.0);
    Initial_mesh_parameters p;
    p.absolute_chord_tolerance = 0;
    p.cap_rings = cap_rings;
    Mesh mesh;
    auto labels = get(CGAL::dynamic_face_property_t<Tube_face_label>(), mesh);
    auto origins = get(CGAL::dynamic_vertex_property_t<Tube_vertex_origin>(), mesh);
    REQUIRE(make_initial_tube_mesh(topo, mesh, parameters::initial_mesh_parameters(p).face_patch_map(labels).vertex_origin_map(origins)).ok());
    std::map<Tube_face_kind, std::size_t> kinds;
    for(auto f : faces(mesh))
    {
      const Tube_face_label l = get(labels, f);
      ++kinds[l.kind];
      CHECK(l.link == 0);
      if(l.kind == Tube_face_kind::ROOT_CAP) CHECK(l.node == int(topo.trees[0].root));
      if(l.kind == Tube_face_kind::LEAF_CAP) CHECK(l.node != int(topo.trees[0].root));
      if(l.kind == Tube_face_kind::BRANCH) CHECK(l.node == -1);
    }
    // Every ring vertex is a branch face; each cap: cap_rings rings of m and a pole.
    CHECK(kinds[Tube_face_kind::BRANCH] == K * m);
    CHECK(kinds[Tube_face_kind::ROOT_CAP] == cap_rings * m + 1);
    CHECK(kinds[Tube_face_kind::LEAF_CAP] == cap_rings * m + 1);
    CHECK(kinds[Tube_face_kind::JUNCTION] == 0);
    for(auto v : vertices(mesh))
    {
      const Tube_vertex_origin o = get(origins, v);
      CHECK(o.link == 0);
      CHECK(o.sample < K);
    }
  }
}

// ------------------------------------------------------------------------------------------------
// 2. The furcation suite through the pipeline.
//
// Accuracy target (DESIGN 7 / the issue): mean relative deviation <= 0.08 and 95th percentile <= 0.25,
// in both directions, on every fixture of the suite before any refinement (since the terminal rings
// of junctions stand on the first segment, the 16-furcation reaches p95 0.10 and close_furcations 0.16).
namespace {
struct Accuracy_bounds { double m2i_mean, m2i_p95, i2m_mean, i2m_p95; };
const Accuracy_bounds target{0.08, 0.25, 0.08, 0.25};
void check_accuracy(const std::string& name, const CGAL_tubes::Tube_accuracy& a, const Accuracy_bounds& b)
{
  INFO(name << ": mesh->ideal rel mean " << a.mesh_to_ideal_rel.mean << " p95 " << a.mesh_to_ideal_rel.p95 << " max "
            << a.mesh_to_ideal_rel.max << "; ideal->mesh rel mean " << a.ideal_to_mesh_rel.mean << " p95 "
            << a.ideal_to_mesh_rel.p95 << " max " << a.ideal_to_mesh_rel.max);
  CHECK(a.mesh_to_ideal_rel.samples > 0);
  CHECK(a.ideal_to_mesh_rel.samples > 0);
  CHECK(a.mesh_to_ideal_rel.mean <= b.m2i_mean);
  CHECK(a.mesh_to_ideal_rel.p95 <= b.m2i_p95);
  CHECK(a.ideal_to_mesh_rel.mean <= b.i2m_mean);
  CHECK(a.ideal_to_mesh_rel.p95 <= b.i2m_p95);
}
} // namespace

TEST_CASE("furcation suite through make_tube_mesh: valid, genus 0 per tree, accurate", "[initial_mesh][pipeline]")
{
  for(const std::string& name : fixtures::names())
  {
    const Pipeline_run run = run_pipeline(name, true);
    check_valid_run(name, run);
    // Valid as built: the validity repair (which trades accuracy) is not what makes them pass.
    CHECK(run.report.repair.removed_samples == 0);
    REQUIRE(run.report.has_accuracy);
    check_accuracy(name, run.report.accuracy, target);
  }
}


// ------------------------------------------------------------------------------------------------
// 3. Random trees.
namespace {
void check_random_trees(unsigned first, unsigned last)
{
  for(unsigned seed = first; seed <= last; ++seed)
  {
    const std::string name = "random_" + std::to_string(seed);
    const bool accuracy = seed % 20 == 0;
    const Pipeline_run run = run_pipeline(name, accuracy);
    check_valid_run(name, run);
    if(accuracy)
    {
      const auto& a = run.report.accuracy;
      check_accuracy(name, a, target);
    }
  }
}
} // namespace

// Seeds 1..200 take about 12 s (Release), under the 40 s budget: all in the default run.
TEST_CASE("random trees 1..200 through make_tube_mesh", "[initial_mesh][pipeline][random]")
{
  check_random_trees(1, 200);
}

// ------------------------------------------------------------------------------------------------
// 4. Polyhedron_3 and a second kernel.
TEST_CASE("Polyhedron_3 output and Simple_cartesian topology give the Surface_mesh counts",
          "[initial_mesh][polyhedron][kernel]")
{
  using Polyhedron = CGAL::Polyhedron_3<Epick>;
  using SC_mesh = CGAL::Surface_mesh<SC::Point_3>;
  for(const std::string name : {"straight", "y_symmetric", "furcation4", "ds1", "two_trees"})
  {
    INFO(name);
    const auto topo = thinned_like_pipeline(topology_of(fixtures::make<Epick>(name)));
    Mesh sm;
    REQUIRE(CGAL_tubes::make_initial_tube_mesh(topo, sm).ok());
    Polyhedron poly;
    const auto pr = CGAL_tubes::make_initial_tube_mesh(topo, poly);
    REQUIRE(pr.ok());
    CHECK(num_vertices(poly) == num_vertices(sm));
    CHECK(num_edges(poly) == num_edges(sm));
    CHECK(num_faces(poly) == num_faces(sm));
    CHECK(face_degree_histogram(poly) == face_degree_histogram(sm));
    CHECK(vertices_not_of_degree_3(poly) == 0);
    const auto v = CGAL_tubes::validate_tube_mesh(poly, topo.trees.size());
    for(const std::string& f : v.failed_checks()) INFO("failed check: " << f);
    CHECK(v.valid());
    CHECK(v.connected_components.found == topo.trees.size());

    // The same centerline in Simple_cartesian<double>.
    auto sct = topology_of(fixtures::make<SC>(name));
    CGAL_tubes::thin_centerline(sct);
    CHECK(sct.number_of_samples() == topo.number_of_samples());
    SC_mesh scm;
    const auto sr = CGAL_tubes::make_initial_tube_mesh(sct, scm);
    REQUIRE(sr.ok());
    CHECK(num_vertices(scm) == num_vertices(sm));
    CHECK(num_edges(scm) == num_edges(sm));
    CHECK(num_faces(scm) == num_faces(sm));
    CHECK(face_degree_histogram(scm) == face_degree_histogram(sm));
    // Both kernels construct in double with the same operations: the same points (the order of
    // junction vertices is not stable, see the determinism test).
    const auto a = flat(sorted_points(sm)), b = flat(sorted_points(scm));
    REQUIRE(a.size() == b.size());
    const auto d = compare(a, b);
    INFO(d.first << " of " << a.size() << " sorted coordinates differ, by up to " << d.second);
    CHECK(d.second <= 1e-9);
  }
}

// ------------------------------------------------------------------------------------------------
// 5. Labels on the whole suite (stage 1 called directly, so indices refer to a topology we hold).
TEST_CASE("face labels and vertex origins on the furcation suite", "[initial_mesh][labels]")
{
  using namespace CGAL_tubes;
  std::vector<std::string> names = fixtures::names();
  names.push_back("random_7");
  names.push_back("random_20");
  for(const std::size_t cap_rings : {1u, 2u})
    for(const std::string& name : names)
    {
      INFO(name << ", cap_rings = " << cap_rings);
      const auto topo = thinned_like_pipeline(topology_of(fixtures::make<Epick>(name)));
      Initial_mesh_parameters p;
      p.cap_rings = cap_rings;
      Mesh mesh;
      auto labels = get(CGAL::dynamic_face_property_t<Tube_face_label>(), mesh);
      auto origins = get(CGAL::dynamic_vertex_property_t<Tube_vertex_origin>(), mesh);
      const auto report =
        make_initial_tube_mesh(topo, mesh, parameters::initial_mesh_parameters(p).face_patch_map(labels).vertex_origin_map(origins));
      REQUIRE(report.ok());
      // The default absolute tolerance: half the relative one times the largest radius.
      double r_max = 0;
      for(const auto& n : topo.nodes) r_max = std::max(r_max, n.sample.radius);
      for(const auto& l : topo.links)
        for(const auto& s : l.samples) r_max = std::max(r_max, s.radius);
      const double abs_tol = 0.5 * p.relative_chord_tolerance * r_max;

      std::size_t ends = 0, junction_nodes = 0;
      for(std::size_t n = 0; n < topo.nodes.size(); ++n) (is_end(topo, n) ? ends : junction_nodes) += 1;
      CHECK(report.caps == ends);
      CHECK(report.junctions == junction_nodes);

      std::map<std::size_t, std::size_t> cap_faces; // node -> faces
      std::size_t root_caps = 0, leaf_caps = 0;
      for(auto f : faces(mesh))
      {
        const Tube_face_label l = get(labels, f);
        switch(l.kind)
        {
          case Tube_face_kind::BRANCH:
            CHECK(l.link >= 0);
            CHECK(std::size_t(l.link) < topo.links.size());
            CHECK(l.node == -1);
            break;
          case Tube_face_kind::JUNCTION:
            REQUIRE(l.node >= 0);
            REQUIRE(std::size_t(l.node) < topo.nodes.size());
            CHECK(!is_end(topo, std::size_t(l.node)));
            CHECK(l.link == -1);
            break;
          case Tube_face_kind::ROOT_CAP:
          case Tube_face_kind::LEAF_CAP:
          {
            REQUIRE(l.node >= 0);
            REQUIRE(std::size_t(l.node) < topo.nodes.size());
            const std::size_t n = std::size_t(l.node);
            CHECK(is_end(topo, n));
            CHECK(l.link == int(topo.nodes[n].links[0]));
            const bool root = topo.nodes[n].parent_link == Centerline_topology<Epick>::none;
            CHECK((l.kind == Tube_face_kind::ROOT_CAP) == root);
            ++cap_faces[n];
            (root ? root_caps : leaf_caps) += 1;
            break;
          }
          default: FAIL("face without a kind: " << int(l.kind));
        }
      }
      // Each cap: cap_rings rings of the end ring's size and a pole.
      std::size_t expected_root = 0, expected_leaf = 0;
      for(std::size_t n = 0; n < topo.nodes.size(); ++n)
      {
        if(!is_end(topo, n)) { CHECK(cap_faces.count(n) == 0); continue; }
        const std::size_t m = expected_ring_size(topo.nodes[n].sample.radius, p.relative_chord_tolerance, abs_tol,
                                                 p.min_ring_size, p.max_ring_size);
        INFO("end node " << n << ", radius " << topo.nodes[n].sample.radius << ", m = " << m);
        CHECK(cap_faces[n] == cap_rings * m + 1);
        (topo.nodes[n].parent_link == Centerline_topology<Epick>::none ? expected_root : expected_leaf) +=
          cap_rings * m + 1;
      }
      CHECK(root_caps == expected_root);
      CHECK(leaf_caps == expected_leaf);

      std::size_t unset = 0, bad = 0;
      for(auto v : vertices(mesh))
      {
        const Tube_vertex_origin o = get(origins, v);
        if(o.link == Tube_vertex_origin::none && o.node == Tube_vertex_origin::none) ++unset;
        if(o.link != Tube_vertex_origin::none &&
           (o.link >= topo.links.size() || o.sample == Tube_vertex_origin::none ||
            o.sample >= topo.links[o.link].samples.size() + 2))
          ++bad;
        if(o.node != Tube_vertex_origin::none && o.node >= topo.nodes.size()) ++bad;
      }
      CHECK(unset == 0);
      CHECK(bad == 0);
    }
}

// ------------------------------------------------------------------------------------------------
// 6 - 8. DS1 size, determinism, furcation order.
TEST_CASE("ds1: vertex count of the paper's order", "[initial_mesh][ds1]")
{
  const Pipeline_run run = run_pipeline("ds1", false);
  check_valid_run("ds1", run);
  WARN("ds1: " << run.report.vertices << " simplex vertices, " << run.report.faces << " faces, "
               << run.report.initial_mesh.rings << " rings, " << run.report.thinning.samples_after
               << " samples kept of " << run.report.thinning.samples_before << " (paper: 950 vertices, 64 cross-sections)");
  CHECK(run.report.vertices >= 400);
  CHECK(run.report.vertices <= 2000);
}

// The mesh is the same up to the order of the junction vertices and the last bits of their
// coordinates: CGAL::convex_hull_3 lists the hull's faces (and each face's first corner) in an
// order that depends on memory addresses, junctions.h keeps that order, and the direction of a
// junction vertex is a sum of three directions taken in that order.
TEST_CASE("two runs give the same vertex positions", "[initial_mesh][determinism]")
{
  for(const std::string name : {"ds1", "furcation8", "random_13"})
  {
    INFO(name);
    const Pipeline_run a = run_pipeline(name, false), b = run_pipeline(name, false);
    const auto pa = flat(sorted_points(a.mesh)), pb = flat(sorted_points(b.mesh));
    REQUIRE(pa.size() == pb.size());
    const auto d = compare(pa, pb);
    INFO(d.first << " of " << pa.size() << " sorted coordinates differ, by up to " << d.second);
    CHECK(d.second <= 1e-12);
    CHECK(face_degree_histogram(a.mesh) == face_degree_histogram(b.mesh));
    CHECK(num_edges(a.mesh) == num_edges(b.mesh));
  }
}

// Known defect (reported): the vertex order of junctions varies between runs. Remove [!mayfail]
// once the junction triangles are put in a canonical order.
TEST_CASE("two runs give identical coordinates in the same order", "[initial_mesh][determinism][!mayfail]")
{
  for(const std::string name : {"straight", "ds1", "furcation8", "random_13"})
  {
    INFO(name);
    const Pipeline_run a = run_pipeline(name, false), b = run_pipeline(name, false);
    const auto ca = coordinates(a.mesh), cb = coordinates(b.mesh);
    REQUIRE(ca.size() == cb.size());
    const auto d = compare(ca, cb);
    INFO(d.first << " of " << ca.size() << " coordinates differ, by up to " << d.second);
    CHECK(d.first == 0);
  }
}

TEST_CASE("furcation orders are reported", "[initial_mesh][furcation]")
{
  const std::vector<std::pair<std::string, std::size_t>> cases = {
    {"straight", 0}, {"y_symmetric", 2}, {"furcation3", 3}, {"furcation8", 8}, {"furcation12", 12},
    {"furcation16", 16}, {"fan8_coplanar", 8}, {"soma10", 10}, {"ds1", 3}};
  for(const auto& c : cases)
  {
    INFO(c.first);
    const auto topo = thinned_like_pipeline(topology_of(fixtures::make<Epick>(c.first)));
    Mesh mesh;
    const auto r = CGAL_tubes::make_initial_tube_mesh(topo, mesh);
    REQUIRE(r.ok());
    CHECK(r.max_furcation_order == c.second);
  }
  const Pipeline_run run = run_pipeline("furcation16", false);
  CHECK(run.report.valid());
  CHECK(run.report.initial_mesh.max_furcation_order == 16);
}

TEST_CASE("junction vertices on creases: closer to the ideal surface, still valid, no sliver", "[initial_mesh][crease]")
{
  // Stage 1 only. Acute, backward and 6-fold junctions are where ray-placed junction vertices left
  // faces bridging the concave crease between two branches (or a branch and the node sphere).
  // The largest deviation drops on each; the mean on the three together (acute15's alone is 4%
  // higher since the diagonals judge flips by the surface's normal: its ray-placed faces gained most).
  double mean_on = 0, mean_off = 0;
  for(const std::string name : {"acute15", "backward150", "furcation6"})
  {
    INFO("fixture " << name);
    const auto f = fixtures::make<Epick>(name);
    const auto topo = topology_of(f);
    auto run = [&](bool snap) {
      CGAL_tubes::Tube_meshing_parameters p;
      p.refinement.iterations = 0; // stage 1's creases, unrefined
      p.initial_mesh.snap_to_creases = snap;
      Mesh mesh, triangles;
      return CGAL_tubes::make_tube_mesh(topo, mesh, triangles, p);
    };
    const auto on = run(true), off = run(false);
    auto max_of = [](const CGAL_tubes::Tube_accuracy& a) { return std::max(a.mesh_to_ideal_rel.max, a.ideal_to_mesh_rel.max); };
    INFO("mean " << off.accuracy.mean_rel() << " -> " << on.accuracy.mean_rel() << ", max " << max_of(off.accuracy)
         << " -> " << max_of(on.accuracy) << ", min angle " << off.validation.min_triangle_angle << " -> "
         << on.validation.min_triangle_angle << ", " << on.initial_mesh.crease_vertices << " crease vertices");
    CHECK(on.valid());
    CHECK(off.valid());
    CHECK(on.initial_mesh.crease_vertices > 0);
    CHECK(off.initial_mesh.crease_vertices == 0);
    CHECK(on.vertices == off.vertices); // the same combinatorics, other positions
    CHECK(max_of(on.accuracy) < max_of(off.accuracy));
    // The angle floor: never below the ray-placed mesh's thinnest or crease_min_angle.
    CHECK(on.validation.min_triangle_angle >=
          std::min(off.validation.min_triangle_angle, CGAL_tubes::Initial_mesh_parameters().crease_min_angle) - 1e-9);
    mean_on += on.accuracy.mean_rel();
    mean_off += off.accuracy.mean_rel();
  }
  INFO("summed mean " << mean_off << " -> " << mean_on);
  CHECK(mean_on < 0.95 * mean_off);
}

// Not a check: the figures of the suite, for the report (run with "[.report]").
TEST_CASE("accuracy figures of the furcation suite", "[initial_mesh][.report]")
{
  for(const std::string& name : fixtures::names())
  {
    const Pipeline_run run = run_pipeline(name, true);
    const auto& a = run.report.accuracy;
    WARN(name << " " << CGAL_tubes::to_string(run.report.status) << " V " << run.report.vertices << " m2i mean "
              << a.mesh_to_ideal_rel.mean << " p95 " << a.mesh_to_ideal_rel.p95 << " max " << a.mesh_to_ideal_rel.max
              << " | i2m mean " << a.ideal_to_mesh_rel.mean << " p95 " << a.ideal_to_mesh_rel.p95 << " max "
              << a.ideal_to_mesh_rel.max << " | shrunk caps " << run.report.initial_mesh.shrunk_caps
              << " junctions " << run.report.initial_mesh.junctions << " caps " << run.report.initial_mesh.caps);
  }
}

// The pipeline's face labels index the topology after thinning (which make_tube_mesh keeps to
// itself): the same labels as stage 1 on a copy thinned with the pipeline's parameters.
TEST_CASE("make_tube_mesh face labels are those of stage 1 on the thinned topology", "[initial_mesh][labels]")
{
  using namespace CGAL_tubes;
  for(const std::string name : {"ds1", "close_furcations", "child_inside_sphere"})
  {
    INFO(name);
    const auto topo = topology_of(fixtures::make<Epick>(name));
    Mesh mesh, triangles;
    auto labels = get(CGAL::dynamic_face_property_t<Tube_face_label>(), mesh);
    Tube_meshing_parameters p;
    p.compute_accuracy = false;
    p.refinement.iterations = 0; // stage 1 against stage 1
    const auto report = make_tube_mesh(topo, mesh, triangles, p, labels);
    REQUIRE(report.valid());
    const auto thinned = thinned_like_pipeline(topo);
    Mesh direct;
    auto direct_labels = get(CGAL::dynamic_face_property_t<Tube_face_label>(), direct);
    REQUIRE(make_initial_tube_mesh(thinned, direct, params::initial_mesh_parameters(p.initial_mesh).face_patch_map(direct_labels)).ok());
    std::map<std::array<int, 3>, std::size_t> a, b;
    for(auto f : faces(mesh)) { const auto l = get(labels, f); ++a[{l.link, l.node, int(l.kind)}]; }
    for(auto f : faces(direct)) { const auto l = get(direct_labels, f); ++b[{l.link, l.node, int(l.kind)}]; }
    CHECK(a == b);
  }
}

TEST_CASE("sharp corners and hairpins: mitre rings keep the tube from entering itself", "[initial_mesh][corners]")
{
  // One corner of `turn` degrees between two straight segments of `spacing` radii (radius 1):
  // the mitre ellipse where the segments meet, and the extra rings beside it, must give a valid
  // surface up to hairpins of 170 degrees.
  const double turn_deg = GENERATE(30.0, 60.0, 90.0, 120.0, 150.0, 170.0);
  const double spacing = GENERATE(2.0, 4.0, 8.0);
  INFO("turn " << turn_deg << " degrees, segments of " << spacing << " radii");
  const double t = turn_deg * 3.14159265358979323846 / 180;
  CGAL_tubes::Centerline_graph<Epick> g;
  const std::array<Epick::Point_3, 3> pts = {Epick::Point_3(-spacing, 0, 0), Epick::Point_3(0, 0, 0),
                                             Epick::Point_3(spacing * std::cos(t), spacing * std::sin(t), 0)};
  for(const auto& p : pts)
  {
    const auto v = add_vertex(g);
    g[v].point = p;
    g[v].radius = 1;
  }
  add_edge(0, 1, g);
  add_edge(1, 2, g);
  const auto topo = CGAL_tubes::make_centerline_topology(g, CGAL_tubes::centerline_point_map(g),
                                                         CGAL_tubes::centerline_radius_map(g));
  CGAL_tubes::Tube_meshing_parameters p;
  p.compute_accuracy = false;
  p.refinement.iterations = 0; // stage 1's mitre rings
  Mesh mesh, triangles;
  const auto report = CGAL_tubes::make_tube_mesh(topo, mesh, triangles, p);
  INFO(report.message);
  // Where the validity repair has to remove the corner's cross-section (170 degrees at 4 and 8
  // radii), the output cuts the corner and leaves its ball out: that is refused as misses_input,
  // never called a success (manual, section 13). Every other case is a success.
  const bool corner_cut = report.status == CGAL_tubes::Tube_meshing_status::MISSES_INPUT &&
                          report.repair.removed_samples > 0;
  CHECK((report.valid() || corner_cut));
  CHECK(report.validation.valid());
  CHECK(report.validation.self_intersection.passed);
}

namespace {

// A chain of samples (x, y, z, r) as a one-tree topology.
CGAL_tubes::Centerline_topology<Epick> chain_topology(const std::vector<std::array<double, 4>>& samples)
{
  const auto g = fixtures::polyline_graph<Epick>({samples});
  return CGAL_tubes::make_centerline_topology(g, CGAL_tubes::centerline_point_map(g),
                                              CGAL_tubes::centerline_radius_map(g));
}

} // namespace

TEST_CASE("tube overlap certificates: ball gaps of round cones", "[initial_mesh][crossing]")
{
  using CGAL_tubes::internal::Tube_segment;
  using CGAL_tubes::internal::tube_segment_gap;
  // Two skew segments one unit apart at their closest points (x axis at z = 0, y axis at z = 1).
  const Tube_segment a{{-1, 0, 0}, {1, 0, 0}, 0.3, 0.3}, b{{0, -1, 1}, {0, 1, 1}, 0.4, 0.4};
  const auto g = tube_segment_gap(a, b);
  CHECK(g.gap == Approx(1 - 0.7).margin(1e-6));
  CHECK(g.s == Approx(0.5).margin(1e-4));
  CHECK(g.t == Approx(0.5).margin(1e-4));
  // Radii growing towards the ends move the minimum there: at s = 1 the gap is sqrt(2) - 2.
  const Tube_segment c{{-1, 0, 0}, {1, 0, 0}, 0, 1}, d{{1, 1, 0}, {1, 2, 0}, 1, 1};
  CHECK(tube_segment_gap(c, d).gap == Approx(1 - 2).margin(1e-6));
  // Restricted to s <= 0.5 the closest point is (0, 0, 0), radius 0.5: sqrt(2) - 1.5.
  CHECK(tube_segment_gap(c, d, 0, 0.5).gap == Approx(std::sqrt(2.) - 1.5).margin(1e-6));

  // A hairpin whose legs overlap is certified; a single sharp corner is not (a mitre meshes it);
  // a straight tube is not.
  const auto hairpin = chain_topology({{0, 0, 0, 1}, {10, 0, 0, 1}, {11, 0.9, 0, 1}, {10, 1.8, 0, 1}, {0, 1.8, 0, 1}});
  CHECK(CGAL_tubes::internal::tubes_overlap(hairpin, 0, 0));
  const auto corner = chain_topology({{0, 0, 0, 1}, {4, 0, 0, 1}, {4 - 4 * std::cos(0.3), 4 * std::sin(0.3), 0, 1}});
  CHECK_FALSE(CGAL_tubes::internal::tubes_overlap(corner, 0, 0));
  const auto straight = chain_topology({{0, 0, 0, 1}, {1, 0, 0, 1}, {2, 0, 0, 1}, {3, 0, 0, 1}, {4, 0, 0, 1}});
  CHECK_FALSE(CGAL_tubes::internal::tubes_overlap(straight, 0, 0));
}

TEST_CASE("validity repair: a sharp corner the construction cannot mesh as sampled", "[initial_mesh][repair]")
{
  // A thin tube turning by about 147 degrees where its radius halves (seen on traced dendrites):
  // its tubes do not overlap, but the strips around the mitre would intersect. Without the
  // repair the result is not valid; with it, narrowing does not help, and the corner becomes a
  // junction of its two legs (it used to be removed, leaving the thin end's centres outside by up
  // to 11 local radii: misses_input).
  const double c = 0.839, s = 0.545;
  const auto topo = chain_topology({{0, 0, 0, 0.275}, {2, 0, 0, 0.275}, {4, 0, 0, 0.275}, {5.8, 0, 0, 0.14},
                                    {5.8 - 2.2 * c, 2.2 * s, 0, 0.275}, {5.8 - 2.2 * c - 2, 2.2 * s + 1, 0, 0.275}});
  REQUIRE_FALSE(CGAL_tubes::internal::tubes_overlap(topo, 0, 0));
  CGAL_tubes::Tube_meshing_parameters p;
  p.compute_accuracy = false;
  p.refinement.iterations = 0; // the repair of stage 1
  p.repair_rounds = 0;
  Mesh mesh, triangles;
  const auto plain = CGAL_tubes::make_tube_mesh(topo, mesh, triangles, p);
  CHECK(plain.status == CGAL_tubes::Tube_meshing_status::VALIDATION_FAILED);
  CHECK_FALSE(plain.validation.self_intersection.passed);
  CHECK(plain.repair.rounds == 0);

  p = CGAL_tubes::Tube_meshing_parameters();
  p.compute_accuracy = false;
  p.refinement.iterations = 0;
  const auto repaired = CGAL_tubes::make_tube_mesh(topo, mesh, triangles, p);
  INFO(repaired.message);
  CHECK(repaired.validation.valid());
  CHECK(repaired.status == CGAL_tubes::Tube_meshing_status::SUCCESS);
  CHECK(repaired.repair.split_corners == 1);
  CHECK(repaired.repair.removed_samples == 0);
  CHECK(repaired.repair.links == std::set<std::size_t>{0});
  CHECK(repaired.repair.unexplained_pairs == 0);
  REQUIRE(repaired.representation.evaluated);
  CHECK(repaired.representation.samples_outside == 0);
  std::ostringstream json;
  repaired.write_json(json);
  const std::size_t repair = json.str().find("\"repair\": {");
  REQUIRE(repair != std::string::npos);
  CHECK(json.str().find("\"rounds\": ", repair) == json.str().find('"', repair + 11));

}

namespace {

// Two icosahedra as one fresh mesh: the first at the origin with vertex 0 moved by `bump`, the
// second at `offset` (radius 1 each).
Mesh two_icosahedra(const Epick::Vector_3& offset, const Epick::Vector_3& bump)
{
  Mesh m;
  CGAL::make_icosahedron(m, Epick::Point_3(0, 0, 0), 1.0);
  CGAL::make_icosahedron(m, Epick::Point_3(0, 0, 0) + offset, 1.0);
  const auto v0 = *vertices(m).begin();
  m.point(v0) = m.point(v0) + bump;
  return m;
}

// The pairs as sets of (smaller, larger), what the repair reads of them.
std::set<std::pair<std::size_t, std::size_t>> pair_set(const CGAL_tubes::internal::Triangle_pairs& pairs)
{
  std::set<std::pair<std::size_t, std::size_t>> s;
  for(const auto& p : pairs) s.insert({std::min(p.first, p.second), std::max(p.first, p.second)});
  return s;
}

} // namespace

TEST_CASE("the repair's incremental self-intersection test finds PMP's pairs", "[initial_mesh][repair][self_intersection]")
{
  // A sequence like the repair's rounds: each mesh fresh, changed in places; each answer must be
  // the whole test's, whatever was carried over from the last one.
  using V = Epick::Vector_3;
  CGAL_tubes::internal::Incremental_self_intersections tests;
  const std::vector<std::pair<V, V>> rounds = {
    {V(5, 0, 0), V(0, 0, 0)},       // apart: no pair (a whole test)
    {V(1.5, 0, 0), V(0, 0, 0)},     // the second overlaps the first: all of its triangles changed
    {V(1.5, 0, 0), V(0, 0, 0.05)},  // one vertex of the first moved: the other overlaps carried
    {V(1.5, 0, 0), V(0, 0, 0.05)},  // nothing changed
    {V(1.5, 0, 0), V(0.6, 0, 0)},   // that vertex moved further: its triangles tested again
    {V(5, 0, 0), V(0, 0, 0)},       // apart again: the carried pairs must not survive
  };
  std::size_t intersecting = 0;
  for(std::size_t i = 0; i < rounds.size(); ++i)
  {
    INFO("round " << i);
    const Mesh m = two_icosahedra(rounds[i].first, rounds[i].second);
    CGAL_tubes::internal::Triangle_pairs whole, incremental;
    const bool expected = CGAL_tubes::internal::triangle_mesh_self_intersects(m, Epick(), &whole);
    CHECK(tests.run(m, Epick(), incremental) == expected);
    CHECK(pair_set(incremental) == pair_set(whole));
    CHECK(incremental.size() == whole.size());
    if(expected) ++intersecting;
  }
  CHECK(intersecting == 4);
  // Two vertices at one point: the verdicts depend on the descriptors, so the whole test runs.
  Mesh pinched = two_icosahedra(V(1.5, 0, 0), V(0, 0, 0));
  const auto v = vertices(pinched).begin();
  pinched.point(*std::next(v, 12)) = pinched.point(*v);
  CGAL_tubes::internal::Triangle_pairs whole, incremental;
  CGAL_tubes::internal::triangle_mesh_self_intersects(pinched, Epick(), &whole);
  tests.run(pinched, Epick(), incremental);
  CHECK(pair_set(incremental) == pair_set(whole));
}

TEST_CASE("the self-intersection tests in two tasks answer as PMP's", "[initial_mesh][repair][self_intersection]")
{
  // The split at the median x (one task L with L and L with R, the other R with R) must test every
  // pair once: the verdict and the set of pairs are PMP's, on meshes apart, overlapping, pinched.
  using V = Epick::Vector_3;
  namespace PMP = CGAL::Polygon_mesh_processing;
  std::size_t intersecting = 0;
  for(const auto& shift : {V(5, 0, 0), V(1.5, 0, 0), V(0.6, 0.1, 0), V(0, 0, 0.05)})
  {
    INFO("shift " << shift);
    Mesh m = two_icosahedra(shift, V(0, 0, 0));
    for(int pinch = 0; pinch < 2; ++pinch)
    {
      if(pinch) m.point(*std::next(vertices(m).begin(), 12)) = m.point(*vertices(m).begin());
      const bool expected = PMP::does_self_intersect(m);
      CHECK(CGAL_tubes::internal::does_self_intersect_in_two_tasks(m, Epick(), 0) == expected);
      std::vector<std::pair<Mesh::Face_index, Mesh::Face_index>> found;
      PMP::self_intersections(m, std::back_inserter(found));
      CGAL_tubes::internal::Triangle_pairs whole, two;
      for(const auto& fp : found) whole.emplace_back(std::size_t(fp.first), std::size_t(fp.second));
      CGAL_tubes::internal::self_intersections_in_two_tasks(m, Epick(), two, 0);
      CHECK(pair_set(two) == pair_set(whole));
      CHECK(two.size() == whole.size());
      if(expected) ++intersecting;
    }
  }
  CHECK(intersecting >= 6);
}

TEST_CASE("one round-cone builder, one point conversion, a robust kernel by trait", "[initial_mesh][kernel]")
{
  using CGAL_tubes::internal::Robust_kernel;
  // The junction hull runs on the user's kernel when it has exact predicates over double.
  static_assert(std::is_same<Robust_kernel<Epick>, Epick>::value, "Epick is used as it is");
  static_assert(std::is_same<Robust_kernel<SC>, Epick>::value, "inexact predicates: Epick");
  static_assert(std::is_same<Robust_kernel<CGAL::Epeck>, Epick>::value, "lazy constructions: Epick");

  const Epick::Point_3 p(0.1, -2.5, 1e-300);
  CHECK(CGAL_tubes::internal::to_point<Epick::Point_3>(CGAL_tubes::internal::to_array(p)) == p);

  const auto topo = topology_of(fixtures::make<Epick>("furcation3"));
  const std::size_t no_link = CGAL_tubes::Ideal_tube_surface<Epick>::no_link;
  const auto cones = CGAL_tubes::internal::topology_round_cones(topo, no_link);
  CHECK(cones.size() == CGAL_tubes::Ideal_tube_surface<Epick>(topo).number_of_cones());
  std::size_t k = 0;
  for(std::size_t l = 0; l < topo.links.size(); ++l)
    for(const auto& c : CGAL_tubes::internal::link_round_cones(topo, l))
    {
      REQUIRE(k < cones.size());
      CHECK(cones[k].link == l);
      CHECK(cones[k].a == c.a);
      CHECK(cones[k].b == c.b);
      CHECK(cones[k].ra == c.ra);
      ++k;
    }
  CHECK(k == cones.size());
}

// ------------------------------------------------------------------------------------------------
// Issue 14: inputs the readers accept, as a new user has them.
namespace {
struct Swc_run
{
  Pipeline_run run;
  std::size_t links = 0;
};

Swc_run run_swc(const std::string& text,
                std::size_t repair_rounds = CGAL_tubes::Tube_meshing_parameters().repair_rounds)
{
  std::istringstream in(text);
  const auto input = CGAL_tubes::IO::read_SWC<Epick>(in, "mem.swc");
  const auto topo = CGAL_tubes::make_centerline_topology(input.graph, CGAL_tubes::centerline_point_map(input.graph),
                                                         CGAL_tubes::centerline_radius_map(input.graph), input.roots);
  Swc_run r;
  r.links = topo.links.size();
  r.run.trees = topo.trees.size();
  Mesh triangles;
  CGAL_tubes::Tube_meshing_parameters p;
  p.compute_accuracy = false;
  p.refinement.iterations = 0;
  p.repair_rounds = repair_rounds;
  r.run.report = CGAL_tubes::make_tube_mesh(topo, r.run.mesh, triangles, p);
  return r;
}
} // namespace

// Failure 3: the caps of a junction whose children leave a few degrees apart, with zero radii
// and zero-length segments clustered there and radii of 1 beside 5, overlapped until a ring of
// radius 0 gave coinciding directions: "junction directions not in convex position". Reduced
// from random files of that shape (the first one: the NeuroM-like case, 17 samples).
TEST_CASE("junctions of clustered zero radii and zero-length segments are built", "[initial_mesh][junction][issue14]")
{
  const std::vector<std::string> inputs = {
    "1 1 0 0 0 5 -1\n5 3 12 0 0 1 1\n9 3 18 -0.2 -0.2 1 5\n10 3 18 -0.2 -0.2 5 9\n11 3 18.5 -0.2 -0.2 0 10\n"
    "16 3 21 -0.3 -0.3 0.2 11\n20 3 25 -0.2 -0.4 0 16\n27 3 25 -0.2 -0.2 0 16\n42 3 18.5 -0.2 -0.3 0 9\n"
    "43 3 19 -0.3 -0.3 0 42\n75 3 18.4 -0.2 -0.2 5 9\n87 3 12.5 0 0 0 5\n112 3 18.5 -0 0.4 5 87\n"
    "117 3 14.5 0 0 5 87\n126 3 12.5 0 -0 0 5\n140 3 15 0.2 -0.1 5 126\n162 3 37 0.3 -0.3 5 126\n",
    // Two children at 3 degrees, radii 0.01, beside one of radius 5; zero radii at the junction.
    "1 1 0 0 0 5 -1\n2 3 6 0 0 2 1\n3 3 12 0 0 2 2\n4 3 20 0 0 2 3\n5 3 20 0 0 0 4\n6 3 24 0 0 0 5\n"
    "7 3 28 0 0 0.01 6\n8 3 32 0 0 0.01 7\n9 3 20 0 0 0 4\n10 3 23.995 0.209 0 0 9\n11 3 27.989 0.419 0 0.01 10\n"
    "12 3 31.984 0.628 0 0.01 11\n13 3 20 0 0 0 4\n14 3 23.064 -2.571 0 0 13\n15 3 26.128 -5.142 0 5 14\n"
    "16 3 29.193 -7.713 0 5 15\n",
    // A zero-radius soma; 0.15 from it a junction of six children within 6 degrees; zero radii, 0.01 beside 5.
    "1 1 0 0 0 0 -1\n11 3 0.149791 0.004245 0.004881 0 1\n25 3 8.420441 0.386473 1.152118 0 11\n"
    "50 3 6.422659 -0.102107 0.558410 1 11\n90 3 14.352937 0.746326 1.421228 5 11\n"
    "93 3 10.483492 0.718312 0.929762 0 11\n94 3 10.582620 0.729183 0.937201 1 93\n"
    "96 3 12.372930 0.799158 1.115168 5 11\n98 3 10.394238 0.708991 0.922601 0 11\n"
    "99 3 10.404114 0.710541 0.922879 0 98\n104 3 0.050000 0.000000 0.000000 5 1\n"
    "142 3 20.041418 0.512489 0.920461 0.01 104\n144 3 27.985619 1.034485 1.706075 0 142\n"};
  for(std::size_t k = 0; k < inputs.size(); ++k)
  {
    const Swc_run r = run_swc(inputs[k]);
    const auto& report = r.run.report;
    INFO("input " << k << ": " << CGAL_tubes::to_string(report.status) << " (" << report.message << ")");
    REQUIRE(report.status != CGAL_tubes::Tube_meshing_status::CONSTRUCTION_FAILED);
    if(report.status == CGAL_tubes::Tube_meshing_status::CROSSING_BRANCHES)
      CHECK_FALSE(report.crossing_links.empty());  // the input's tubes overlap: the pair is named
    else if(k == 0 && report.status == CGAL_tubes::Tube_meshing_status::MISSES_INPUT)
    {
      // The validity repair removes the cross-sections of a fat leaf's end (radius 5 at x = 37):
      // a valid surface that leaves that ball out, refused as misses_input (manual, section 13).
      CHECK(report.validation.valid());
      CHECK(report.repair.removed_samples > 0);
    }
    else
      check_valid_run("input " + std::to_string(k), r.run);
  }
  CHECK(run_swc(inputs[0]).run.report.initial_mesh.shrunk_caps > 0);
}

// Failure 1 through stage 1: an all-type-1 neuron meshes with every branch.
TEST_CASE("an all-type-1 neuron meshes with every branch", "[initial_mesh][soma][issue14]")
{
  std::ostringstream os;
  os << "1 1 0 0 0 8 -1\n2 1 0 8 0 8 1\n3 1 0 -8 0 8 1\n";
  long id = 4;
  for(int d = 0; d < 3; ++d)
  {
    long p = 1;
    for(int k = 0; k < 12; ++k, p = id++)
    {
      const double r = 13 + 4 * k, a = 2 * CGAL_PI * d / 3;
      os << id << " 1 " << r * std::cos(a) << " " << r * std::sin(a) << " " << 0.5 * k << " 1 " << p << "\n";
    }
  }
  const Swc_run r = run_swc(os.str());
  CHECK(r.links == 3);
  CHECK(r.run.report.links == 3);
  check_valid_run("all type 1", r.run);
}

// Manual, sections 4 and 13: a junction's clearance walked a thin twig's terminal ring, one sample
// per move, along the whole twig against a sibling's larger cap that could not move, and one
// straight strip from the junction to the leaf cut the twig's bend off (5 centres outside, up to
// 3.3 local radii). Reduced from navis_722817260 (21 of its samples, the twig is 3004 - 3009,
// radius 11 - 20, beside the link 2274 - 2275 of radius 33 - 49, at a merged junction of radius
// 99): the ring now moves past a sample only when the junction still covers that sample's ball,
// else the caps narrow first.
TEST_CASE("junction clearance keeps a thin twig that bends away beside a large cap", "[initial_mesh][junction][coverage]")
{
  const std::string swc =
    "608 3 210.5 188.5 192.7 63.9883 -1\n610 3 94 116 84 99 608\n611 3 72 116 62 91.3305 610\n"
    "613 3 -38 182 -70 77 611\n983 3 6 116 194 51.2254 610\n984 3 -38 94 238 33 983\n"
    "1729 3 144.6 -35.8 106 49.958 610\n2274 3 0 0 0 49 611\n2275 3 -24.8 -16 -65.6 33 2274\n"
    "2277 3 -60 -38 -114 11 2275\n3004 3 72 -60 -26 20.1127 2274\n3005 3 72 -82 -48 20.1127 3004\n"
    "3006 3 72 -82 -70 11 3005\n3007 3 94 -82 -92 20.1127 3006\n3008 3 94 -60 -114 11 3007\n"
    "3009 3 116 -38 -136 11 3008\n3630 3 -104 28 172 38.1935 983\n3642 3 182 270 128 11 608\n"
    "3965 3 -104 -38 -26 38.1935 2275\n3974 3 116 -170 62 33 1729\n3989 3 226 -38 128 11 1729\n";
  const Swc_run r = run_swc(swc);
  const auto& report = r.run.report;
  check_valid_run("navis twig", r.run);
  CHECK(report.repair.removed_samples == 0); // the clearance alone, not the repair
  REQUIRE(report.representation.evaluated);
  CHECK(report.representation.samples_missed == 0);
  CHECK(report.representation.max_outside_rel < 0.25); // 3.3 with the walk
}

// Manual, section 5: the validity repair cut the tip off a hairpin spike of a thin dendrite (7
// samples of radius 0.31 - 0.62, the tip 6 units from the stem; reduced from nmv_BG001.CNG, input
// vertices 1007 - 1015), leaving 4 centres outside by up to 3.2 local radii. No cross-section of
// the tip can go without leaving its ball out: they are narrowed instead, and the tip stays.
TEST_CASE("validity repair narrows a hairpin's tip instead of cutting it off", "[initial_mesh][repair][coverage]")
{
  const Swc_run r = run_swc("1008 3 3.1 6.82 -6.2 0.31 -1\n1009 3 3.1 6.2 -4.96 0.31 1008\n"
                            "1010 3 2.48 5.58 -3.72 0.31 1009\n1011 3 0.31 -0.62 -2.48 0.62 1010\n"
                            "1012 3 0 -0.62 -1.24 0.31 1011\n1013 3 0 0 0 0.31 1012\n"
                            "1014 3 -0.31 -1.24 -0.62 0.62 1013\n1015 3 4.03 3.41 -3.1 0.31 1014\n"
                            "1016 3 5.89 3.72 -4.34 0.62 1015\n");
  const auto& report = r.run.report;
  check_valid_run("nmv spike", r.run);
  CHECK(report.repair.narrowed_samples > 0);
  CHECK(report.repair.removed_samples == 0); // 4 without the coverage rule
  REQUIRE(report.representation.evaluated);
  CHECK(report.representation.samples_missed == 0);
}

// Manual, section 5: a hairpin of a thin dendrite that turns by 159 degrees at a sample of radius
// 0.15 between legs of 0.13 and 0.32 (reduced from morphio_nrn_ordering, input vertices 692 - 696).
// The tip's mitre ring and its strips fold across the crease between the legs at any scale, so
// narrowing to the floor did not help, and the repair removed the tip (1.9 units, 12.9 local
// radii outside). The tip becomes a junction of its two legs instead, which cannot fold.
TEST_CASE("validity repair makes a hairpin's tip a junction where narrowing does not help", "[initial_mesh][repair][coverage]")
{
  const Swc_run r = run_swc("1 3 286.2883 447.6358 69.991 0.2389 -1\n2 3 286.0 448.3302 68.5292 0.1271 1\n"
                            "3 3 285.9851 449.0463 66.6526 0.1473 2\n4 3 285.5424 448.9216 68.5896 0.3173 3\n"
                            "5 3 285.3113 449.314 70.56 0.3201 4\n");
  const auto& report = r.run.report;
  check_valid_run("nrn_ordering hairpin", r.run);
  CHECK(report.repair.split_corners == 1);
  CHECK(report.repair.removed_samples == 0); // 2 before: the tip and its fat neighbour
  REQUIRE(report.representation.evaluated);
  CHECK(report.representation.samples_outside == 0);
}

// Manual, section 5: a spike of a thin dendrite next to a junction (reduced from nmv_C040600B3.CNG,
// input vertices 4985 - 4998: the tip, radius 0.14, turns by 150 degrees 2.2 units before the
// junction of radius 0.275; a second spike beyond the junction). Narrowing did not help and the
// tip next to the junction was not split, so it was removed and its centre left 10 local radii
// out (misses_input). The link from the junction to the tip has room for both caps: split.
TEST_CASE("validity repair makes a spike next to a junction a junction too", "[initial_mesh][repair][coverage]")
{
  const std::string swc = "4986 3 -3.71 -26.69 -32.23 0.275 -1\n4987 3 -5.07 -27.04 -32.06 0.275 4986\n"
                          "4988 3 -6.45 -27.38 -32.67 0.415 4987\n4989 3 -7.82 -27.46 -33.62 0.14 4988\n"
                          "4990 3 -8.93 -27.52 -33.62 0.275 4989\n4991 3 -10.28 -28.42 -35 0.275 4990\n"
                          "4992 3 -12.17 -29.36 -40.46 0.14 4991\n4993 3 -12.72 -29.39 -38.3 0.275 4992\n"
                          "4994 3 -14.11 -29.18 -40.55 0.14 4993\n4995 3 -14.98 -28.66 -41.33 0.275 4994\n"
                          "4996 3 -15.56 -28.14 -46.27 0.14 4995\n4997 3 -16.39 -28.19 -40.98 0.275 4996\n"
                          "4998 3 -12.91 -31.06 -39.34 0.14 4993\n4999 3 -13.15 -31.62 -39.34 0.415 4998\n";
  const Swc_run r = run_swc(swc);
  const auto& report = r.run.report;
  check_valid_run("nmv_C040600B3 spike", r.run);
  CHECK(report.repair.split_corners == 2); // the spike before the junction and the one beyond it
  CHECK(report.repair.removed_samples == 0); // 1 before: the tip
  REQUIRE(report.representation.evaluated);
  CHECK(report.representation.samples_outside == 0);
}

// Which corners next to a junction may become junctions (`leaves_room_for_junction`): the spike
// above (2.2 units from a junction of radius 0.275, legs of 0.275) may; the hairpin of
// nmv_BG001.CNG (input vertices 1729 - 1742: 2.0 units from a junction of radius 0.62, turning by
// 148 degrees, legs of 0.62) may not (its link without cross-sections met the junction).
TEST_CASE("a corner next to a junction is split only where both caps have room", "[initial_mesh][repair]")
{
  auto corner_of = [](const std::string& text, std::size_t vertex) {
    std::istringstream in(text);
    const auto input = CGAL_tubes::IO::read_SWC<Epick>(in, "mem.swc");
    const auto t = CGAL_tubes::make_centerline_topology(input.graph, CGAL_tubes::centerline_point_map(input.graph),
                                                        CGAL_tubes::centerline_radius_map(input.graph), input.roots);
    for(std::size_t l = 0; l < t.links.size(); ++l)
      for(std::size_t i = 0; i < t.links[l].samples.size(); ++i)
        if(t.links[l].samples[i].vertex == vertex)
          return std::make_pair(i + 1, CGAL_tubes::internal::sharpest_turn(t, l, {i + 1}));
    return std::make_pair(std::size_t(0), std::size_t(0));
  };
  const std::string spike = "1 3 -10.28 -28.42 -35 0.275 -1\n2 3 -12.17 -29.36 -40.46 0.14 1\n"
                            "3 3 -12.72 -29.39 -38.3 0.275 2\n4 3 -14.11 -29.18 -40.55 0.14 3\n"
                            "5 3 -12.91 -31.06 -39.34 0.14 3\n";
  const auto s = corner_of(spike, 1);
  CHECK(s.first == 1);
  CHECK(s.second == s.first);
  const std::string hairpin = "1 3 27.28 39.37 112.22 0.93 -1\n2 3 31 35.96 111.6 0.62 1\n"
                              "3 3 31.62 36.27 110.98 0.31 2\n4 3 29.76 36.89 112.84 0.31 2\n"
                              "5 3 34.1 33.48 112.22 0.62 4\n";
  const auto h = corner_of(hairpin, 3);
  CHECK(h.first == 1);
  CHECK(h.second == CGAL_tubes::Centerline_topology<Epick>::none);
}

// Manual, section 5: the hairpin of nmv_BG001.CNG (input vertices 1729 - 1742): a dendrite of
// radius 0.31 - 0.62 leaves a junction of radius 0.62, turns back by 148 degrees 2.0 units out
// (too close to split) and runs back through the crease between its parent and its own first
// segment, 0.02 units from the parent's tube. The junction polyhedron fills that crease, so the
// mesh intersects itself there; removing the corner left its centre 1.1 local radii out
// (misses_input). The corner is left to the union instead, which meshes the touching tubes.
TEST_CASE("validity repair leaves a hairpin too close to its junction to the union", "[initial_mesh][repair][coverage]")
{
  const std::string swc = "1730 3 25.11 40.92 111.6 0.6944 -1\n1731 3 27.28 39.37 112.22 0.93 1730\n"
                          "1732 3 31 35.96 111.6 0.62 1731\n1733 3 31.62 36.27 110.98 0.31 1732\n"
                          "1734 3 31.62 36.58 110.36 0.62 1733\n1735 3 33.48 35.65 109.12 0.31 1734\n"
                          "1736 3 35.34 35.03 107.88 0.31 1735\n1737 3 37.82 35.65 107.26 0.31 1736\n"
                          "1738 3 38.75 36.58 106.64 0.31 1737\n1739 3 39.99 38.44 105.4 0.31 1738\n"
                          "1740 3 29.76 36.89 112.84 0.31 1732\n1741 3 34.1 33.48 112.22 0.62 1740\n"
                          "1742 3 36.58 32.24 113.46 0.62 1741\n1743 3 40.92 32.24 114.7 0.62 1742\n";
  const Swc_run r = run_swc(swc);
  const auto& report = r.run.report;
  INFO("status " << CGAL_tubes::to_string(report.status) << " (" << report.message << ")");
  CHECK(report.status == CGAL_tubes::Tube_meshing_status::SUCCESS);
  CHECK(report.validation.valid());
  CHECK(report.output == "union");
  CHECK(report.repair.united_corners.size() == 1);
  CHECK(report.repair.removed_samples == 0); // 2 before: the corner and its neighbour
  CHECK(report.repair.unexplained_pairs == 0);
  REQUIRE(report.overlap_union.united);
  CHECK(report.overlap_union.genus == std::vector<long long>{0});
  REQUIRE(report.representation.evaluated);
  CHECK(report.representation.samples_outside == 0);
}

// Manual, section 5: the corner split takes the rounds its narrowing schedule needs. A dendrite of
// radius 0.455 that turns back at one sample (reduced from arbor_pyramidal, input vertices 309 -
// 321): its blamed cross-sections are narrowed round after round to the floor, the sixth round
// makes the tip a junction, and the seventh shows it valid. In arbor_pyramidal corners were split
// in rounds 5 and 6 of 8, their legs needed narrowing anew, the repair ran out of rounds, the one
// without splits was kept, and it removed the corner (4 centres outside by up to 1.75 local
// radii). Here with 6 rounds, the split in the last one: the count starts again after a split, so
// the split is kept (before: 4 samples removed, by the retry without the coverage rule). Every
// centre stays inside.
TEST_CASE("validity repair counts its rounds again after a corner split", "[initial_mesh][repair][coverage]")
{
  const std::string swc = "312 3 -37.59 -65.08 -7.26 0.455 -1\n313 3 -38.15 -66.27 -7.26 0.455 312\n"
                          "314 3 -37.78 -66.21 -7.26 0.455 313\n315 3 -37.78 -67.49 -7.26 0.455 314\n"
                          "316 3 -37.57 -67.64 -7.26 0.455 315\n317 3 -37.51 -68.01 -7.26 0.455 316\n"
                          "318 3 -37.61 -69.87 -7.26 0.455 317\n319 3 -37.73 -70.25 -7.26 0.455 318\n"
                          "320 3 -37.88 -70.45 -7.26 0.455 319\n321 3 -37.58 -70.04 -7.26 0.455 320\n"
                          "322 3 -38.29 -71.43 -8.73 0.455 321\n323 3 -38.24 -71.8 -8.73 0.455 322\n"
                          "324 3 -40.08 -75.57 -8.73 0.455 323\n";
  const Swc_run r = run_swc(swc, 6);
  const auto& report = r.run.report;
  check_valid_run("arbor_pyramidal fold", r.run);
  CHECK(report.repair.split_corners == 1);
  CHECK(report.repair.rounds == 7); // one more than asked
  CHECK(report.repair.removed_samples == 1); // next to the new junction; 4 before
  REQUIRE(report.representation.evaluated);
  CHECK(report.representation.samples_outside == 0);
}

// Manual, section 3 (close furcations): case 18 of the furcation benchmark (bench_trees.h's
// `furcation_case`, parameters from its SWC): a trunk of radius 1 whose end furcates into 15
// children of radius 0.0544 at 105.6 degrees, the first 1.108 long, furcating again into 15
// children of radius 0.0030, 0.033 long, all inside the ball of their node. The two furcations
// are close (1.108 < 1.1 (1 + 0.0544)) and thinning merged the second into the first: its
// children then ran from the trunk's centre side by side to their ends 1.1 away, and their strips
// and caps folded (324 intersecting pairs the repair could not remove, validation failed). Now
// those children go first (inside their node's ball), the first child ends in a leaf, and the
// trunk's node (its 14 other children inside its ball) becomes the corner of one link. Stage 1
// only: refined at the compact defaults, 8 of the removed children's centres (radius 0.003) end
// up to 2.5 of their radii outside (misses_input; fine resolution and --fit vertices succeed).
TEST_CASE("a close furcation's leaves inside its own ball go before it merges", "[initial_mesh][thinning][furcation]")
{
  using fixtures::detail::V3;
  const std::size_t order = 15;
  const double angle = 105.63505100476323 * CGAL_PI / 180, ratio = 0.054400668989776503, distance = 1.108423056760023;
  fixtures::detail::Builder<Epick> b("furcation case 18");
  const std::size_t node = b.straight(b.root(V3{0, 0, -6}, 1.0), V3{0, 0, 0}, 1.0);
  auto fan = [&](std::size_t at, V3 p, V3 axis, double r, bool first_is_short) {
    const double sep = 2 * std::asin(std::sin(angle) * std::sin(CGAL_PI / double(order)));
    const double clear = r / std::sin(sep / 2);
    std::size_t first_end = at;
    V3 first_dir = axis;
    for(std::size_t i = 0; i < order; ++i)
    {
      const V3 d = fixtures::detail::unit(fixtures::detail::direction_around(axis, angle, 2 * CGAL_PI * double(i) / double(order)));
      const double len = (i == 0 && first_is_short) ? distance * (r / ratio) : std::min(6 * r + clear, 60.0 * r);
      const std::size_t intervals = std::max<std::size_t>(1, std::size_t(std::lround(len / (0.5 * r))));
      const std::size_t end = b.straight(at, p + len * d, r, intervals);
      if(i == 0) { first_end = end; first_dir = d; }
    }
    return std::make_pair(first_end, first_dir);
  };
  const auto second = fan(node, V3{0, 0, 0}, V3{0, 0, 1}, ratio, true);
  fan(second.first, b.position(second.first), second.second, ratio * ratio, false);
  const auto f = b.done(1, 1 + 2 * order, {order, order});
  Pipeline_run run;
  const auto topo = topology_of(f);
  run.trees = topo.trees.size();
  Mesh triangles;
  CGAL_tubes::Tube_meshing_parameters p;
  p.compute_accuracy = false;
  p.refinement.iterations = 0;
  run.report = CGAL_tubes::make_tube_mesh(topo, run.mesh, triangles, p);
  check_valid_run("furcation case 18", run);
  const auto& r = run.report;
  CHECK(r.validation.euler.genus == 0);
  CHECK(r.thinning.merged_nodes == 0);
  CHECK(r.repair.unexplained_pairs == 0);
  REQUIRE(r.representation.evaluated);
  CHECK(r.representation.samples_missed == 0);
}
