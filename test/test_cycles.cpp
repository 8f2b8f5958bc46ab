// Copyright (c) 2026 CGAL_tubes developers.
// SPDX-License-Identifier: GPL-3.0-or-later
// Graphs with cycles (beyond the paper): a connected centerline graph with c independent cycles
// becomes one closed simplex mesh of genus c. Rings, ladders, a theta, grid graphs and random
// cyclic graphs with known cycle ranks; the cyclic vessel networks of the shared data when present.

#include "test_utilities.h"

#include <CGAL_tubes/Centerline_graph.h>
#include <CGAL_tubes/Centerline_topology.h>
#include <CGAL_tubes/IO/read_centerline.h>
#include <CGAL_tubes/internal/thinning.h>
#include <CGAL_tubes/make_tube_mesh.h>
#include <CGAL_tubes/parameters.h>
#include <CGAL_tubes/validation.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/orientation.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/boost/graph/helpers.h>

#include <catch2/catch.hpp>

#include <sys/wait.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <numeric>
#include <random>
#include <string>
#include <utility>
#include <vector>

namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Graph = CGAL_tubes::Centerline_graph<K>;
using Mesh = CGAL::Surface_mesh<K::Point_3>;
using P3 = std::array<double, 3>;
namespace params = CGAL_tubes::parameters;
constexpr double pi = 3.14159265358979323846;

/// A centerline graph built from nodes and the curves between them, sampled about every half
/// radius as real data is (so that thinning has work to do).
class Cyclic_graph
{
public:
  std::size_t node(const P3& p, double r) { return sample(p, r); }

  /// A straight tube from node `a` to node `b`, radii interpolated.
  void edge(std::size_t a, std::size_t b)
  {
    const P3 pa = point(a), pb = point(b);
    curve(a, b, [&](double t) { return P3{pa[0] + t * (pb[0] - pa[0]), pa[1] + t * (pb[1] - pa[1]), pa[2] + t * (pb[2] - pa[2])}; });
  }

  /// A tube along `c` (c(0) at node `a`, c(1) at node `b`, which may be `a`).
  void curve(std::size_t a, std::size_t b, const std::function<P3(double)>& c)
  {
    const double ra = g[a].radius, rb = g[b].radius;
    double length = 0;
    const int fine = 400;
    for(int i = 1; i <= fine; ++i) length += distance(c(double(i - 1) / fine), c(double(i) / fine));
    const std::size_t n = std::max<std::size_t>(2, std::size_t(std::lround(length / (0.5 * std::min(ra, rb)))));
    std::size_t previous = a;
    for(std::size_t i = 1; i < n; ++i)
    {
      const double t = double(i) / double(n);
      const std::size_t v = sample(c(t), ra + t * (rb - ra));
      boost::add_edge(previous, v, g);
      previous = v;
    }
    boost::add_edge(previous, b, g);
    ++edges_;
  }

  Graph g;
  /// E - V + 1 of the node graph (connected): the genus the mesh must have.
  long long cycle_rank(std::size_t nodes) const { return (long long)edges_ - (long long)nodes + 1; }

private:
  std::size_t sample(const P3& p, double r)
  {
    const auto v = boost::add_vertex(g);
    g[v].point = K::Point_3(p[0], p[1], p[2]);
    g[v].radius = r;
    return v;
  }
  P3 point(std::size_t v) const { return {g[v].point.x(), g[v].point.y(), g[v].point.z()}; }
  static double distance(const P3& a, const P3& b)
  {
    return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]));
  }
  std::size_t edges_ = 0;
};

/// A circle of radius R in the xy plane, tube radius r: one pure cycle.
Graph ring(double R, double r)
{
  Cyclic_graph c;
  const std::size_t n = std::size_t(std::lround(2 * pi * R / (0.5 * r)));
  std::vector<std::size_t> v;
  for(std::size_t i = 0; i < n; ++i)
  {
    const double t = 2 * pi * double(i) / double(n);
    v.push_back(c.node({R * std::cos(t), R * std::sin(t), 0}, r));
  }
  for(std::size_t i = 0; i < n; ++i) boost::add_edge(v[i], v[(i + 1) % n], c.g);
  return c.g;
}

/// Two circles of radius R in perpendicular planes through one node: two self-loops at a node of
/// degree 4, genus 2.
Graph figure_eight(double R, double r)
{
  Cyclic_graph c;
  const std::size_t node = c.node({0, 0, 0}, r);
  for(int plane = 0; plane < 2; ++plane)
    c.curve(node, node, [&](double t) {
      const double x = R - R * std::cos(2 * pi * t), y = R * std::sin(2 * pi * t);
      return plane == 0 ? P3{x, y, 0} : P3{-x, 0, y};
    });
  return c.g;
}

/// Two rails joined by k + 1 rungs (k cells: genus k); the rails stick out beyond the end rungs,
/// so that every rung end is a three-way junction.
std::pair<Graph, long long> ladder(int k)
{
  Cyclic_graph c;
  const double L = 6, W = 6, r = 1;
  std::vector<std::size_t> nodes;
  std::array<std::size_t, 2> previous{};
  for(int side = 0; side < 2; ++side)
  {
    previous[side] = c.node({-0.5 * L, side * W, 0}, r);
    nodes.push_back(previous[side]);
  }
  for(int i = 0; i <= k; ++i)
  {
    std::array<std::size_t, 2> at{};
    for(int side = 0; side < 2; ++side)
    {
      at[side] = c.node({i * L, side * W, 0}, r);
      nodes.push_back(at[side]);
      c.edge(previous[side], at[side]);
    }
    c.edge(at[0], at[1]);
    previous = at;
  }
  for(int side = 0; side < 2; ++side)
  {
    const std::size_t end = c.node({(k + 0.5) * L, side * W, 0}, r);
    nodes.push_back(end);
    c.edge(previous[side], end);
  }
  return {c.g, c.cycle_rank(nodes.size())};
}

/// Two nodes joined by three arcs in one plane, with a tail at each node: genus 2.
Graph theta()
{
  Cyclic_graph c;
  const double r = 1, R = 8;
  const std::size_t a = c.node({-R, 0, 0}, 1.2 * r), b = c.node({R, 0, 0}, 1.2 * r);
  c.curve(a, b, [&](double t) { return P3{-R * std::cos(pi * t), R * std::sin(pi * t), 0}; });
  c.curve(a, b, [&](double t) { return P3{-R * std::cos(pi * t), -R * std::sin(pi * t), 0}; });
  c.edge(a, b);
  c.edge(c.node({-R - 6, 0, 0}, r), a);
  c.edge(b, c.node({R + 6, 0, 0}, r));
  return c.g;
}

/// microvesselchaste_tapmeier_network's defect, reduced: three vessels between two nodes whose
/// balls overlap, a tail at each node (cycle rank 2).
Graph parallel_vessels()
{
  Cyclic_graph c;
  const std::size_t a = c.node({0, 0, 0}, 3.2), b = c.node({5.8, 0, 0}, 2.7);
  c.edge(a, b);
  c.curve(a, b, [](double t) { return P3{5.8 * t, 0.5 * std::sin(pi * t), 0}; });
  c.curve(a, b, [](double t) { return P3{5.8 * t, -0.4 * std::sin(pi * t), 0.3 * std::sin(pi * t)}; });
  c.edge(c.node({-12, 0, 0}, 1.5), a);
  c.edge(b, c.node({16, 0, 0}, 1.2));
  return c.g;
}

/// The n x n x n grid graph, spacing 6 radii, with jittered nodes and radii when `seed` > 0;
/// `keep` (if given) chooses the edges beyond a spanning tree, which is always kept so that the
/// graph stays connected.
std::pair<Graph, long long> grid(int n, unsigned seed = 0, double keep_extra = 1.0)
{
  Cyclic_graph c;
  std::mt19937 rng(seed);
  auto uniform = [&](double lo, double hi) { return lo + (hi - lo) * (double(rng()) / 4294967296.0); };
  const double L = 6;
  std::vector<std::size_t> id(std::size_t(n * n * n));
  auto index = [n](int i, int j, int k) { return std::size_t((i * n + j) * n + k); };
  for(int i = 0; i < n; ++i)
    for(int j = 0; j < n; ++j)
      for(int k = 0; k < n; ++k)
      {
        const double jitter = seed ? 0.6 : 0;
        const double r = seed ? uniform(0.7, 1.1) : 1.0;
        id[index(i, j, k)] = c.node({i * L + uniform(-jitter, jitter), j * L + uniform(-jitter, jitter),
                                     k * L + uniform(-jitter, jitter)}, r);
      }
  std::vector<std::pair<std::size_t, std::size_t>> all;
  for(int i = 0; i < n; ++i)
    for(int j = 0; j < n; ++j)
      for(int k = 0; k < n; ++k)
      {
        if(i + 1 < n) all.push_back({index(i, j, k), index(i + 1, j, k)});
        if(j + 1 < n) all.push_back({index(i, j, k), index(i, j + 1, k)});
        if(k + 1 < n) all.push_back({index(i, j, k), index(i, j, k + 1)});
      }
  if(seed) std::shuffle(all.begin(), all.end(), rng);
  // Kruskal: a spanning tree first, then each other edge with probability keep_extra.
  std::vector<std::size_t> parent(id.size());
  std::iota(parent.begin(), parent.end(), 0);
  std::function<std::size_t(std::size_t)> find = [&](std::size_t x) { return parent[x] == x ? x : parent[x] = find(parent[x]); };
  std::vector<std::pair<std::size_t, std::size_t>> kept, extra;
  for(const auto& e : all)
  {
    const std::size_t a = find(e.first), b = find(e.second);
    if(a != b) { parent[a] = b; kept.push_back(e); }
    else extra.push_back(e);
  }
  for(const auto& e : extra) if(uniform(0, 1) < keep_extra) kept.push_back(e);
  for(const auto& e : kept) c.edge(id[e.first], id[e.second]);
  return {c.g, c.cycle_rank(id.size())};
}

struct Outcome
{
  CGAL_tubes::Tube_meshing_report report;
  Mesh mesh, triangles;
};

Outcome mesh_of(const Graph& g, int iterations = 0, bool accuracy = false)
{
  Outcome o;
  o.report = CGAL_tubes::make_tube_mesh(g, o.mesh, o.triangles,
                                        params::number_of_iterations(iterations).compute_accuracy(accuracy)
                                          .accuracy_samples(4000));
  return o;
}

/// Every check, and the genus: from the report (CGAL's checks) and again on the output triangles.
void require_valid_of_genus(const Outcome& o, long long genus)
{
  const auto& r = o.report;
  INFO(r.message << "\n" << r.validation.summary());
  REQUIRE(r.valid());
  CHECK(r.validation.valid());
  CHECK(r.validation.vertex_degree.passed);
  CHECK(r.validation.components.size() == 1);
  CHECK(r.validation.euler.expected_genus == genus);
  CHECK(r.validation.euler.genus == genus);
  REQUIRE(r.validation.components.size() == 1);
  CHECK(r.validation.components[0].genus == genus);
  CHECK(r.cycle_rank == std::size_t(genus));
  // The triangulation written: closed, V - E + F = 2 - 2g, no self-intersection, outward.
  const Mesh& t = o.triangles;
  CHECK(CGAL::is_closed(t));
  CHECK((long long)num_vertices(t) - (long long)num_edges(t) + (long long)num_faces(t) == 2 - 2 * genus);
  CHECK_FALSE(CGAL::Polygon_mesh_processing::does_self_intersect(t));
  CHECK(CGAL::Polygon_mesh_processing::is_outward_oriented(t));
  for(auto v : vertices(o.mesh)) if(degree(v, o.mesh) != 3) { FAIL("a vertex of degree " << degree(v, o.mesh)); break; }
}

std::string shared(const std::string& name) { return std::string(CGAL_TUBES_SHARED_DATA) + "/" + name; }

} // namespace

TEST_CASE("a ring is one closed simplex mesh of genus 1", "[cycles]")
{
  const Outcome o = mesh_of(ring(8, 1));
  require_valid_of_genus(o, 1);
}

TEST_CASE("two self-loops at one node (a figure eight in two planes) have genus 2", "[cycles]")
{
  require_valid_of_genus(mesh_of(figure_eight(5, 1)), 2);
}

TEST_CASE("a ladder of k cells has genus k", "[cycles]")
{
  const int k = GENERATE(1, 2, 3, 4);
  INFO("k = " << k);
  const auto in = ladder(k);
  REQUIRE(in.second == k);
  require_valid_of_genus(mesh_of(in.first), k);
}

TEST_CASE("a theta graph with tails has genus 2, refined within the compact targets", "[cycles][refine]")
{
  const Outcome o = mesh_of(theta(), 30, true);
  require_valid_of_genus(o, 2);
  REQUIRE(o.report.has_accuracy);
  const auto& a = o.report.accuracy;
  INFO("mean " << a.mean_rel() << ", p95 " << a.mesh_to_ideal_rel.p95 << " / " << a.ideal_to_mesh_rel.p95);
  CHECK(a.mean_rel() <= 0.03);
  CHECK(a.mesh_to_ideal_rel.p95 <= 0.10);
  CHECK(a.ideal_to_mesh_rel.p95 <= 0.10);
}

TEST_CASE("vessels between two overlapping node balls: the duplicate links are dropped, one tube of genus 0",
          "[cycles][thinning]")
{
  // Thinning removes every sample of the three vessels (their disks meet the node balls): three
  // links without samples between the same nodes, one round cone, which stage 1 could only refuse
  // as links leaving in the same direction. Two are dropped; the shape has no hole.
  Outcome o = mesh_of(parallel_vessels());
  INFO(o.report.message);
  CHECK(o.report.cycle_rank == 2);
  CHECK(o.report.thinning.removed_duplicate_links == 2);
  REQUIRE(o.report.valid());
  CHECK(o.report.validation.euler.expected_genus == 0);
  CHECK(o.report.validation.euler.genus == 0);
  const Mesh& t = o.triangles;
  CHECK(CGAL::is_closed(t));
  CHECK((long long)num_vertices(t) - (long long)num_edges(t) + (long long)num_faces(t) == 2);
  CHECK_FALSE(CGAL::Polygon_mesh_processing::does_self_intersect(t));
}

TEST_CASE("the 3x3x3 grid graph has genus E - V + 1 = 28", "[cycles]")
{
  const auto in = grid(3);
  REQUIRE(in.second == 28);
  require_valid_of_genus(mesh_of(in.first), 28);
}

TEST_CASE("the 5x5x5 grid graph has genus E - V + 1 = 176", "[cycles]")
{
  const auto in = grid(5);
  REQUIRE(in.second == 300 - 125 + 1);
  require_valid_of_genus(mesh_of(in.first), 176);
}

TEST_CASE("a tight ring (ring radius 1.5 tube radii, a hole of 0.5) has genus 1", "[cycles]")
{
  // Thinning keeps few samples on so short a circle: the polygonal walls facing the hole come
  // close to each other (at 1.35 and 1.2 radii they cross: manual, known limits).
  require_valid_of_genus(mesh_of(ring(1.5, 1)), 1);
}

TEST_CASE("random cyclic graphs (a spanning tree of a jittered grid plus random edges)", "[cycles]")
{
  const unsigned seed = GENERATE(1u, 2u, 3u, 4u);
  INFO("seed " << seed);
  const auto in = grid(3, seed, 0.35);
  INFO("cycle rank " << in.second);
  require_valid_of_genus(mesh_of(in.first), in.second);
}

TEST_CASE("the repair's contraction keeps the cycle rank and never makes parallel links", "[cycles][thinning]")
{
  // A polygon of n junctions (each with a tail), tube radius 1, sides 8: contract one side.
  auto polygon = [](int n) {
    Cyclic_graph c;
    std::vector<std::size_t> corner;
    for(int i = 0; i < n; ++i)
    {
      const double t = 2 * pi * i / n, R = 8 / (2 * std::sin(pi / n));
      corner.push_back(c.node({R * std::cos(t), R * std::sin(t), 0}, 1));
      c.edge(corner.back(), c.node({(R + 6) * std::cos(t), (R + 6) * std::sin(t), 0}, 1));
    }
    for(int i = 0; i < n; ++i) c.edge(corner[i], corner[(i + 1) % n]);
    return std::make_pair(c.g, corner);
  };
  auto contract_side = [](const Graph& g, std::size_t a, std::size_t b) {
    auto t = CGAL_tubes::make_centerline_topology(g, CGAL_tubes::centerline_point_map(g), CGAL_tubes::centerline_radius_map(g));
    std::size_t side = t.links.size();
    for(std::size_t l = 0; l < t.links.size(); ++l)
    {
      const std::size_t u = t.nodes[t.links[l].source].sample.vertex, v = t.nodes[t.links[l].target].sample.vertex;
      if((u == a && v == b) || (u == b && v == a)) side = l;
    }
    REQUIRE(side < t.links.size());
    const std::size_t nodes = t.nodes.size(), rank = t.cycle_rank();
    CGAL_tubes::Thinning_report ignored;
    const CGAL_tubes::Thinning_parameters unused;
    const std::size_t merged = CGAL_tubes::internal::Centerline_thinner<K>(t, unused, ignored).merge_link_targets({side});
    CHECK(t.cycle_rank() == rank);
    CHECK(t.nodes.size() == nodes - merged);
    return merged;
  };
  {
    const auto square = polygon(4);
    INFO("square");
    CHECK(contract_side(square.first, square.second[0], square.second[1]) == 1);
  }
  {
    // In a triangle the other two sides would become parallel tubes: refused.
    const auto triangle = polygon(3);
    INFO("triangle");
    CHECK(contract_side(triangle.first, triangle.second[0], triangle.second[1]) == 0);
  }
}

TEST_CASE("the repair contracts no bare link whose target's centre would be left outside", "[cycles][thinning]")
{
  // vesselvio_vesselgraph (manual section 13): a junction T of radius 2 joined to a junction P of
  // radius 2.3 by a bare link of 17 units, with a stub of 9 units and a bare link of 18 units
  // going on. Merged into P, T's centre is left to P's ball and the cones from P to T's other
  // neighbours: 2.4 radii outside (the cone to the stub's end passes 6.65 units from it, with a
  // radius of 1.94 there), where the representation check refuses anything beyond 1. A neighbour
  // 2 units away (balls overlapping) lies inside P's ball and the cone to its far neighbour.
  auto excess = [](double far) {
    Graph g;
    auto node = [&](const P3& p, double r) {
      const auto v = boost::add_vertex(g);
      g[v].point = K::Point_3(p[0], p[1], p[2]);
      g[v].radius = r;
      return v;
    };
    const auto p = node({0, 0, 0}, 2.3), t = node({far, 0, 0}, 2);
    boost::add_edge(p, t, g);
    boost::add_edge(p, node({0, -6, 0}, 2.3), g);
    boost::add_edge(p, node({0, 6, 0}, 2.3), g);
    boost::add_edge(t, node({far + 3, 8.5, 0}, 1.8), g);
    boost::add_edge(t, node({far + 12, -14, 0}, 2), g);
    const auto topo = CGAL_tubes::make_centerline_topology(g, CGAL_tubes::centerline_point_map(g), CGAL_tubes::centerline_radius_map(g));
    for(std::size_t l = 0; l < topo.links.size(); ++l)
      if(topo.nodes[topo.links[l].source].sample.vertex == p && topo.nodes[topo.links[l].target].sample.vertex == t)
        return CGAL_tubes::internal::contraction_uncovered_excess(topo, l);
    FAIL("no link from p to t");
    return 0.;
  };
  const double tolerance = CGAL_tubes::Tube_meshing_parameters().representation_tolerance;
  const double far = excess(17), near = excess(2);
  INFO("excess at 17 units " << far << ", at 2 units " << near);
  CHECK(far > tolerance);
  CHECK(far == Approx((6.65 - 1.94) / 2).margin(0.05));
  CHECK(near < 0);
}

TEST_CASE("the validation expects the genera it is given", "[cycles][validation]")
{
  const Outcome o = mesh_of(ring(8, 1));
  REQUIRE(o.report.valid());
  // Judged as a tree (genus 0) the same mesh fails the Euler check, and only it.
  const auto as_tree = CGAL_tubes::validate_tube_mesh(o.mesh, 1);
  CHECK_FALSE(as_tree.euler.passed);
  CHECK(as_tree.euler.genus == 1);
  CHECK(as_tree.euler.expected_genus == 0);
  CHECK(as_tree.failed_checks() == std::vector<std::string>{"euler_characteristic"});
  const auto as_ring = CGAL_tubes::validate_tube_mesh(o.mesh, 1, params::expected_genera(std::vector<long long>{1}));
  CHECK(as_ring.valid());
  CHECK(as_ring.euler.expected_genus == 1);
}

TEST_CASE("the command line meshes a cyclic CSV pair and reports its genus", "[cycles][cli]")
{
  test_utilities::Temp_dir dir("cycles");
  // A square loop with a tail at one corner (SWC cannot express cycles).
  dir.write("loop_vertices.csv", "x,y,z,radius\n0,0,0,1\n10,0,0,1\n10,10,0,1\n0,10,0,1\n-8,-8,0,1\n");
  dir.write("loop_edges.csv", "source,target\n0,1\n1,2\n2,3\n3,0\n0,4\n");
  const std::string cmd = std::string("'") + CGAL_TUBES_CLI + "' mesh '" + dir / "loop_vertices.csv" + "' -o '" +
                          dir / "loop.off" + "' --report '" + dir / "loop.json" + "' --iterations 0 >'" +
                          dir / "out.txt" + "' 2>&1";
  const int status = std::system(cmd.c_str());
  const std::string out = test_utilities::read_file(dir / "out.txt");
  INFO(out);
  REQUIRE(WIFEXITED(status));
  CHECK(WEXITSTATUS(status) == 0);
  CHECK(std::filesystem::exists(dir / "loop.off"));
  CHECK(out.find("genus: 1 (expected 1") != std::string::npos);
  const std::string json = test_utilities::read_file(dir / "loop.json");
  CHECK(json.find("\"expected_genus\": 1") != std::string::npos);
}

TEST_CASE("every reader that carries cycles feeds the cyclic path", "[cycles][readers]")
{
  // One square loop with a tail at a corner, in each format that can hold a cycle: genus 1.
  test_utilities::Temp_dir dir("cycle_readers");
  const std::vector<std::string> files{
    dir.write("loop.vtk", "# vtk DataFile Version 3.0\nloop\nASCII\nDATASET POLYDATA\nPOINTS 5 float\n"
                          "0 0 0\n10 0 0\n10 10 0\n0 10 0\n-8 -8 0\nLINES 2 9\n5 0 1 2 3 0\n2 0 4\n"
                          "POINT_DATA 5\nSCALARS Radius float 1\nLOOKUP_TABLE default\n1\n1\n1\n1\n1\n"),
    dir.write("loop.vtp", "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"0.1\" byte_order=\"LittleEndian\">"
                          "<PolyData><Piece NumberOfPoints=\"5\" NumberOfLines=\"2\"><PointData Scalars=\"Radius\">"
                          "<DataArray type=\"Float32\" Name=\"Radius\" format=\"ascii\">1 1 1 1 1</DataArray></PointData>"
                          "<Points><DataArray type=\"Float32\" NumberOfComponents=\"3\" format=\"ascii\">"
                          "0 0 0 10 0 0 10 10 0 0 10 0 -8 -8 0</DataArray></Points><Lines>"
                          "<DataArray type=\"Int32\" Name=\"connectivity\" format=\"ascii\">0 1 2 3 0 0 4</DataArray>"
                          "<DataArray type=\"Int32\" Name=\"offsets\" format=\"ascii\">5 7</DataArray></Lines>"
                          "</Piece></PolyData></VTKFile>\n"),
    dir.write("loop.vmv", "$PARAM_BEGIN\n$NUM_VERTS 5\n$NUM_STRANDS 2\nNUM_ATTRIB_PER_VERT 4\n$PARAM_END\n"
                          "$VERT_LIST_BEGIN\n1 0 0 0 1\n2 10 0 0 1\n3 10 10 0 1\n4 0 10 0 1\n5 -8 -8 0 1\n"
                          "$VERT_LIST_END\n$STRANDS_LIST_BEGIN\n1 1 2 3 4 1\n2 1 5\n$STRANDS_LIST_END\n"),
    dir.write("loop.gxl", "<gxl><graph id=\"loop\" edgemode=\"directed\">"
                          "<node id=\"n0\"><attr name=\" position\"><tup><float>0</float><float>0</float><float>0</float></tup></attr></node>"
                          "<node id=\"n1\"><attr name=\" position\"><tup><float>10</float><float>0</float><float>0</float></tup></attr></node>"
                          "<node id=\"n2\"><attr name=\" position\"><tup><float>10</float><float>10</float><float>0</float></tup></attr></node>"
                          "<node id=\"n3\"><attr name=\" position\"><tup><float>0</float><float>10</float><float>0</float></tup></attr></node>"
                          "<node id=\"n4\"><attr name=\" position\"><tup><float>-8</float><float>-8</float><float>0</float></tup></attr></node>"
                          "<edge id=\"e0\" from=\"n0\" to=\"n1\"><attr name=\" radius\"><float>1</float></attr></edge>"
                          "<edge id=\"e1\" from=\"n1\" to=\"n2\"><attr name=\" radius\"><float>1</float></attr></edge>"
                          "<edge id=\"e2\" from=\"n2\" to=\"n3\"><attr name=\" radius\"><float>1</float></attr></edge>"
                          "<edge id=\"e3\" from=\"n3\" to=\"n0\"><attr name=\" radius\"><float>1</float></attr></edge>"
                          "<edge id=\"e4\" from=\"n0\" to=\"n4\"><attr name=\" radius\"><float>1</float></attr></edge>"
                          "</graph></gxl>\n"),
    dir.write("loop.node", "5 3 1 0\n1 0 0 0 1\n2 10 0 0 1\n3 10 10 0 1\n4 0 10 0 1\n5 -8 -8 0 1\n")};
  dir.write("loop.edge", "5 0\n1 1 2\n2 2 3\n3 3 4\n4 4 1\n5 1 5\n");
  dir.write("loop_vertices.csv", "x,y,z,radius\n0,0,0,1\n10,0,0,1\n10,10,0,1\n0,10,0,1\n-8,-8,0,1\n");
  dir.write("loop_edges.csv", "source,target\n0,1\n1,2\n2,3\n3,0\n0,4\n");
  std::vector<std::string> all = files;
  all.push_back(dir / "loop_vertices.csv");
  for(const std::string& file : all)
  {
    INFO(file);
    const auto in = CGAL_tubes::IO::read_centerline<K>(file);
    Outcome o;
    o.report = CGAL_tubes::make_tube_mesh(in.graph, o.mesh, o.triangles,
                                          params::roots(in.roots).number_of_iterations(0).compute_accuracy(false));
    require_valid_of_genus(o, 1);
  }
}

TEST_CASE("the cyclic vessel network of the shared data is meshed: genus 2 once its duplicate links are dropped",
          "[cycles][data]")
{
  // microvesselchaste_tapmeier_network (cycle rank 4): three vessels join two nodes whose balls
  // overlap; thinning leaves them as three links without samples between the same nodes, one
  // round cone, and drops two (parallel_vessels above is the reduced form). (The
  // vesselvio_vesselgraph pair, cycle rank 53, takes minutes: measured in real-data.md, not here.)
  const std::string path = shared("vessels/microvesselchaste_tapmeier_network.vtp");
  if(!std::filesystem::exists(path))
  {
    WARN(path << " absent: skipped");
    return;
  }
  const auto in = CGAL_tubes::IO::read_centerline<K>(path);
  Mesh mesh, triangles;
  const auto r = CGAL_tubes::make_tube_mesh(in.graph, mesh, triangles,
                                            params::roots(in.roots).number_of_iterations(0).compute_accuracy(false));
  INFO(to_string(r.status) << ": " << r.message);
  CHECK(r.cycle_rank == 4);
  CHECK(r.thinning.removed_duplicate_links == 2);
  REQUIRE(r.valid());
  CHECK(r.validation.euler.expected_genus == 2);
  CHECK(r.validation.euler.genus == 2);
}
