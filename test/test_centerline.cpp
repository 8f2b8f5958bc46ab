// Copyright (c) 2026 CGAL_tubes developers.
// SPDX-License-Identifier: GPL-3.0-or-later

// Tests of Centerline_graph.h and Centerline_topology.h: the paper's node/link view of a
// centerline (section 3.1). Every graph here is small and axis-aligned, so the expected nodes,
// links, orders and normals are derived by hand and compared exactly.

#include <CGAL_tubes/Centerline_graph.h>
#include <CGAL_tubes/Centerline_topology.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Simple_cartesian.h>
#include <CGAL/property_map.h>

#include <boost/graph/adjacency_list.hpp>
#include <boost/property_map/property_map.hpp>

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <type_traits>
#include <utility>
#include <vector>

namespace {

using Epick = CGAL::Exact_predicates_inexact_constructions_kernel;
using SC = CGAL::Simple_cartesian<double>;
constexpr std::size_t none = CGAL_tubes::Centerline_topology<Epick>::none;

/// A Centerline_graph built sample by sample.
template <typename K>
struct Builder
{
  CGAL_tubes::Centerline_graph<K> g;

  std::size_t add(double x, double y, double z, double r,
                  typename K::Vector_3 normal = typename K::Vector_3(0, 0, 0))
  {
    CGAL_tubes::Centerline_sample<K> s;
    s.point = typename K::Point_3(x, y, z);
    s.radius = r;
    s.normal = normal;
    return boost::add_vertex(s, g);
  }
  void edge(std::size_t a, std::size_t b) { boost::add_edge(a, b, g); }
  void path(const std::vector<std::size_t>& vs)
  {
    for(std::size_t i = 0; i + 1 < vs.size(); ++i) edge(vs[i], vs[i + 1]);
  }

  CGAL_tubes::Centerline_topology<K> topology(const std::vector<std::size_t>& roots = {}) const
  {
    return CGAL_tubes::make_centerline_topology(g, CGAL_tubes::centerline_point_map(g),
                                                CGAL_tubes::centerline_radius_map(g), roots);
  }
  CGAL_tubes::Centerline_topology<K> topology_with_normals(const std::vector<std::size_t>& roots = {}) const
  {
    return CGAL_tubes::make_centerline_topology(g, CGAL_tubes::centerline_point_map(g),
                                                CGAL_tubes::centerline_radius_map(g),
                                                CGAL_tubes::centerline_normal_map(g), roots);
  }
};

template <typename K>
std::size_t node_of_vertex(const CGAL_tubes::Centerline_topology<K>& t, std::size_t v)
{
  for(std::size_t n = 0; n < t.nodes.size(); ++n)
    if(t.nodes[n].sample.vertex == v) return n;
  return none;
}

template <typename K>
std::vector<std::size_t> sample_vertices(const CGAL_tubes::Centerline_topology<K>& t, std::size_t l)
{
  std::vector<std::size_t> out;
  for(const auto& s : t.links[l].samples) out.push_back(s.vertex);
  return out;
}

template <typename K>
std::size_t count_cycle_links(const CGAL_tubes::Centerline_topology<K>& t)
{
  return static_cast<std::size_t>(std::count_if(t.links.begin(), t.links.end(),
                                                [](const auto& l) { return l.closes_cycle; }));
}

/// Invariants every topology must satisfy, whatever the input: checked on every case below.
template <typename K>
void check_invariants(const CGAL_tubes::Centerline_topology<K>& t, std::size_t num_vertices)
{
  CHECK(t.number_of_samples() == num_vertices);
  // Every input vertex appears exactly once, as a node or as an intermediate sample.
  std::vector<int> seen(num_vertices, 0);
  for(const auto& n : t.nodes) ++seen.at(n.sample.vertex);
  for(const auto& l : t.links)
    for(const auto& s : l.samples) ++seen.at(s.vertex);
  CHECK(std::count(seen.begin(), seen.end(), 1) == static_cast<long>(num_vertices));

  std::size_t cycle_links = 0;
  for(std::size_t ti = 0; ti < t.trees.size(); ++ti)
  {
    const auto& tree = t.trees[ti];
    REQUIRE(!tree.nodes.empty());
    CHECK(tree.nodes.front() == tree.root);
    CHECK(t.nodes[tree.root].parent_link == none);
    std::vector<std::size_t> rank(t.nodes.size(), none), lrank(t.links.size(), none);
    for(std::size_t i = 0; i < tree.nodes.size(); ++i) rank[tree.nodes[i]] = i;
    for(std::size_t i = 0; i < tree.links.size(); ++i) lrank[tree.links[i]] = i;
    for(std::size_t n : tree.nodes)
    {
      CHECK(t.nodes[n].tree == ti);
      if(n == tree.root) continue;
      const std::size_t p = t.nodes[n].parent_link;
      REQUIRE(p != none);
      CHECK(t.links[p].target == n);
      CHECK(!t.links[p].closes_cycle);
      CHECK(t.nodes[n].links.front() == p); // parent link first
    }
    std::size_t tree_cycle_links = 0;
    for(std::size_t l : tree.links)
    {
      const auto& L = t.links[l];
      CHECK(rank[L.source] != none);
      CHECK(rank[L.target] != none);
      if(L.closes_cycle) { ++tree_cycle_links; continue; }
      // BFS: the source is nearer the root, and the parent's own link comes first.
      CHECK(rank[L.source] < rank[L.target]);
      const std::size_t pp = t.nodes[L.source].parent_link;
      if(pp != none) CHECK(lrank[pp] < lrank[l]);
    }
    CHECK(tree_cycle_links == tree.cycle_rank);
    cycle_links += tree_cycle_links;
  }
  CHECK(cycle_links == count_cycle_links(t));
  CHECK(t.cycle_rank() == cycle_links);

  // Every sample carries a unit normal (class documentation).
  auto unit = [](const auto& s) { return std::abs(CGAL::to_double(s.normal.squared_length()) - 1) < 1e-12; };
  for(const auto& n : t.nodes) CHECK(unit(n.sample));
  for(const auto& l : t.links)
    for(const auto& s : l.samples) CHECK(unit(s));
}

// A straight chain of 5 samples along +x, radius growing to vertex 4.
template <typename K>
Builder<K> chain5()
{
  Builder<K> b;
  const double r[5] = {1.0, 1.2, 1.4, 1.6, 2.0};
  for(int i = 0; i < 5; ++i) b.add(i, 0, 0, r[i]);
  b.path({0, 1, 2, 3, 4});
  return b;
}

// A Y: center 0 at the origin, three arms of 3 samples along -x (trunk, root end radius 2), +y, +z.
template <typename K>
Builder<K> y_shape()
{
  Builder<K> b;
  b.add(0, 0, 0, 1.5);                                           // 0
  b.add(-1, 0, 0, 1.8); b.add(-2, 0, 0, 1.9); b.add(-3, 0, 0, 2); // 1 2 3
  b.add(0, 1, 0, 1); b.add(0, 2, 0, 1); b.add(0, 3, 0, 1);        // 4 5 6
  b.add(0, 0, 1, 1); b.add(0, 0, 2, 1); b.add(0, 0, 3, 1);        // 7 8 9
  b.path({0, 1, 2, 3});
  b.path({0, 4, 5, 6});
  b.path({0, 7, 8, 9});
  return b;
}

} // namespace

TEMPLATE_TEST_CASE("straight chain: two nodes, one link, root of largest radius", "[topology]", Epick, SC)
{
  using K = TestType;
  using V = typename K::Vector_3;
  using P = typename K::Point_3;
  const auto b = chain5<K>();
  const auto t = b.topology();
  check_invariants(t, 5);

  REQUIRE(t.nodes.size() == 2);
  REQUIRE(t.links.size() == 1);
  REQUIRE(t.trees.size() == 1);
  CHECK(t.nodes[0].sample.vertex == 0);
  CHECK(t.nodes[1].sample.vertex == 4);
  // Root: the endpoint of largest radius (vertex 4), so the link runs 4 -> 0.
  CHECK(t.trees[0].root == 1);
  CHECK(t.trees[0].cycle_rank == 0);
  const auto& L = t.links[0];
  CHECK(L.source == 1);
  CHECK(L.target == 0);
  CHECK(!L.closes_cycle);
  CHECK(sample_vertices(t, 0) == std::vector<std::size_t>{3, 2, 1});
  CHECK(L.samples[0].point == P(3, 0, 0));
  CHECK(L.samples[2].point == P(1, 0, 0));
  CHECK(L.samples[1].radius == 1.4);
  CHECK(t.nodes[0].parent_link == 0);
  CHECK(t.children(1) == std::vector<std::size_t>{0});
  CHECK(t.children(0).empty());
  CHECK(t.trees[0].nodes == std::vector<std::size_t>{1, 0});
  CHECK(t.trees[0].links == std::vector<std::size_t>{0});
  const auto c = t.chain(0);
  REQUIRE(c.size() == 5);
  for(int i = 0; i < 5; ++i)
  {
    CHECK(c[i].point == P(4 - i, 0, 0));
    CHECK(c[i].normal == V(-1, 0, 0)); // unit tangent away from the root
  }
  CHECK(CGAL_tubes::link_direction(t, 0) == V(-1, 0, 0));

  SECTION("a given endpoint root is honoured")
  {
    const auto t0 = b.topology({0});
    check_invariants(t0, 5);
    REQUIRE(t0.links.size() == 1);
    CHECK(t0.trees[0].root == 0);
    CHECK(t0.links[0].source == 0);
    CHECK(t0.links[0].target == 1);
    CHECK(sample_vertices(t0, 0) == std::vector<std::size_t>{1, 2, 3});
    for(const auto& s : t0.chain(0)) CHECK(s.normal == V(1, 0, 0));
  }
  SECTION("a given root of degree 2 becomes a node")
  {
    const auto t2 = b.topology({2});
    check_invariants(t2, 5);
    REQUIRE(t2.nodes.size() == 3);
    REQUIRE(t2.links.size() == 2);
    const std::size_t r = node_of_vertex(t2, 2);
    REQUIRE(r != none);
    CHECK(t2.trees[0].root == r);
    CHECK(t2.nodes[r].links.size() == 2);
    CHECK(t2.children(r).size() == 2);
    for(std::size_t l = 0; l < 2; ++l)
    {
      CHECK(t2.links[l].source == r);
      REQUIRE(t2.links[l].samples.size() == 1);
      const auto& s = t2.links[l].samples[0];
      const double x = CGAL::to_double(s.point.x());
      // Both links run away from x = 2.
      CHECK(s.normal == (x < 2 ? V(-1, 0, 0) : V(1, 0, 0)));
      CHECK(t2.nodes[t2.links[l].target].sample.normal == s.normal);
    }
  }
  SECTION("roots beyond the vertex range are ignored")
  {
    const auto tx = b.topology({17});
    CHECK(tx.trees[0].root == 1);
  }
}

TEMPLATE_TEST_CASE("Y: one branching node, three links in BFS order", "[topology]", Epick, SC)
{
  using K = TestType;
  using V = typename K::Vector_3;
  using P = typename K::Point_3;
  const auto b = y_shape<K>();
  const auto t = b.topology();
  check_invariants(t, 10);

  REQUIRE(t.nodes.size() == 4);
  REQUIRE(t.links.size() == 3);
  REQUIRE(t.trees.size() == 1);
  const std::size_t center = node_of_vertex(t, 0), root = node_of_vertex(t, 3);
  const std::size_t end_y = node_of_vertex(t, 6), end_z = node_of_vertex(t, 9);
  REQUIRE(center != none);
  REQUIRE(root != none);
  REQUIRE(end_y != none);
  REQUIRE(end_z != none);
  CHECK(t.nodes[center].links.size() == 3);
  CHECK(t.nodes[root].links.size() == 1);
  CHECK(t.trees[0].root == root);
  CHECK(t.trees[0].cycle_rank == 0);
  CHECK(t.trees[0].nodes.size() == 4);
  CHECK(t.trees[0].nodes[0] == root);
  CHECK(t.trees[0].nodes[1] == center);

  const std::size_t trunk = t.nodes[root].links.front();
  CHECK(t.trees[0].links.front() == trunk);
  CHECK(t.nodes[center].parent_link == trunk);
  CHECK(t.links[trunk].source == root);
  CHECK(t.links[trunk].target == center);
  CHECK(sample_vertices(t, trunk) == std::vector<std::size_t>{2, 1});
  CHECK(t.links[trunk].samples[0].point == P(-2, 0, 0));
  CHECK(t.links[trunk].samples[1].point == P(-1, 0, 0));

  const auto kids = t.children(center);
  REQUIRE(kids.size() == 2);
  CHECK(t.number_of_children(center) == 2);
  CHECK(t.number_of_children(root) == 1);
  for(std::size_t l : kids)
  {
    CHECK(t.links[l].source == center);
    CHECK(t.links[l].samples.size() == 2);
    CHECK(t.nodes[t.links[l].target].parent_link == l);
  }
  const std::size_t ly = t.nodes[end_y].parent_link, lz = t.nodes[end_z].parent_link;
  CHECK(sample_vertices(t, ly) == std::vector<std::size_t>{4, 5});
  CHECK(sample_vertices(t, lz) == std::vector<std::size_t>{7, 8});
  CHECK(t.links[ly].samples[0].point == P(0, 1, 0));
  CHECK(t.links[ly].samples[1].point == P(0, 2, 0));
  CHECK(t.links[lz].samples[0].point == P(0, 0, 1));
  CHECK(t.links[lz].samples[1].point == P(0, 0, 2));

  // Normals: tangents away from the root; the branching node follows its parent (trunk) link.
  for(const auto& s : t.chain(trunk)) CHECK(s.normal == V(1, 0, 0));
  for(const auto& s : t.links[ly].samples) CHECK(s.normal == V(0, 1, 0));
  for(const auto& s : t.links[lz].samples) CHECK(s.normal == V(0, 0, 1));
  CHECK(t.nodes[end_y].sample.normal == V(0, 1, 0));
  CHECK(t.nodes[end_z].sample.normal == V(0, 0, 1));

  SECTION("a given root of degree 2 inside an arm")
  {
    const auto t5 = b.topology({5});
    check_invariants(t5, 10);
    REQUIRE(t5.nodes.size() == 5);
    REQUIRE(t5.links.size() == 4);
    const std::size_t r = node_of_vertex(t5, 5);
    REQUIRE(r != none);
    CHECK(t5.trees[0].root == r);
    CHECK(t5.nodes[t5.trees[0].nodes[0]].sample.vertex == 5);
    // BFS from vertex 5: its two neighbours' nodes (center via vertex 4, end 6 directly), then the rest.
    CHECK(t5.trees[0].nodes.size() == 5);
    const std::size_t c5 = node_of_vertex(t5, 0);
    const auto& ln = t5.nodes[c5];
    const std::size_t up = ln.parent_link;
    REQUIRE(up != none);
    CHECK(t5.links[up].source == r);
    CHECK(sample_vertices(t5, up) == std::vector<std::size_t>{4});
    CHECK(t5.links[up].samples[0].normal == V(0, -1, 0));
    CHECK(t5.children(c5).size() == 2);
    const std::size_t e6 = node_of_vertex(t5, 6);
    CHECK(t5.links[t5.nodes[e6].parent_link].source == r);
    CHECK(t5.links[t5.nodes[e6].parent_link].samples.empty());
    // The trunk now runs from the center outwards to vertex 3.
    const std::size_t tr = t5.nodes[node_of_vertex(t5, 3)].parent_link;
    CHECK(t5.links[tr].source == c5);
    CHECK(sample_vertices(t5, tr) == std::vector<std::size_t>{1, 2});
    for(const auto& s : t5.links[tr].samples) CHECK(s.normal == V(-1, 0, 0));
  }
  SECTION("a given root at a branch end")
  {
    const auto t9 = b.topology({9});
    check_invariants(t9, 10);
    CHECK(t9.nodes.size() == 4);
    CHECK(t9.trees[0].root == node_of_vertex(t9, 9));
    const std::size_t l = t9.nodes[node_of_vertex(t9, 0)].parent_link;
    CHECK(sample_vertices(t9, l) == std::vector<std::size_t>{8, 7});
    for(const auto& s : t9.chain(l)) CHECK(s.normal == V(0, 0, -1));
  }
}

TEMPLATE_TEST_CASE("forest: one tree per component, isolated sample is a node", "[topology]", Epick, SC)
{
  using K = TestType;
  Builder<K> b;
  b.add(0, 0, 0, 1); b.add(1, 0, 0, 2); b.add(2, 0, 0, 3); // 0 1 2: chain, root 2
  b.add(0, 5, 0, 2); b.add(1, 5, 0, 1);                    // 3 4: one edge, root 3
  b.add(0, 9, 0, 0.5);                                     // 5: isolated
  b.path({0, 1, 2});
  b.edge(3, 4);
  const auto t = b.topology();
  check_invariants(t, 6);

  REQUIRE(t.nodes.size() == 5);
  REQUIRE(t.links.size() == 2);
  REQUIRE(t.trees.size() == 3);
  std::vector<std::size_t> root_vertices;
  for(const auto& tree : t.trees) root_vertices.push_back(t.nodes[tree.root].sample.vertex);
  CHECK(root_vertices == std::vector<std::size_t>{2, 3, 5});
  CHECK(t.trees[0].nodes.size() == 2);
  CHECK(t.trees[1].nodes.size() == 2);
  CHECK(t.trees[0].links.size() == 1);
  CHECK(t.trees[1].links.size() == 1);
  CHECK(t.links[t.trees[1].links[0]].samples.empty());

  const std::size_t iso = node_of_vertex(t, 5);
  REQUIRE(iso != none);
  CHECK(t.nodes[iso].links.empty());
  CHECK(t.nodes[iso].parent_link == none);
  CHECK(t.nodes[iso].tree == 2);
  CHECK(t.trees[2].nodes == std::vector<std::size_t>{iso});
  CHECK(t.trees[2].links.empty());
  CHECK(t.children(iso).empty());
  CHECK(t.cycle_rank() == 0);

  SECTION("given roots: at most one per component, the first wins")
  {
    const auto tr = b.topology({0, 2, 4});
    check_invariants(tr, 6);
    std::vector<std::size_t> rv;
    for(const auto& tree : tr.trees) rv.push_back(tr.nodes[tree.root].sample.vertex);
    CHECK(rv == std::vector<std::size_t>{0, 4, 5});
  }
}

TEMPLATE_TEST_CASE("cycles: rank, closes_cycle and self-loop links", "[topology][cycles]", Epick, SC)
{
  using K = TestType;

  SECTION("square with a tail: rank 1")
  {
    Builder<K> b;
    b.add(0, 0, 0, 1); b.add(1, 0, 0, 1); b.add(1, 1, 0, 1); b.add(0, 1, 0, 1); // 0..3 square
    b.add(-1, 0, 0, 1); b.add(-2, 0, 0, 1);                                    // 4 5 tail
    b.path({0, 1, 2, 3, 0});
    b.path({0, 4, 5});
    const auto t = b.topology();
    check_invariants(t, 6);
    REQUIRE(t.nodes.size() == 2);
    REQUIRE(t.links.size() == 2);
    CHECK(t.trees.size() == 1);
    CHECK(t.trees[0].cycle_rank == 1);
    CHECK(count_cycle_links(t) == 1);
    const std::size_t root = node_of_vertex(t, 5), hub = node_of_vertex(t, 0);
    CHECK(t.trees[0].root == root);
    CHECK(t.nodes[hub].links.size() == 2);
    // The square is one self-loop link at the degree-3 vertex, with the 3 other corners inside.
    const std::size_t loop = t.nodes[hub].links.back();
    CHECK(t.links[loop].closes_cycle);
    CHECK(t.links[loop].source == hub);
    CHECK(t.links[loop].target == hub);
    CHECK(t.links[loop].samples.size() == 3);
    CHECK(t.children(hub).empty());
    CHECK(sample_vertices(t, t.nodes[hub].parent_link) == std::vector<std::size_t>{4});
  }
  SECTION("two squares joined by a bridge: rank 2")
  {
    Builder<K> b;
    b.add(0, 0, 0, 1); b.add(0, 1, 0, 1); b.add(-1, 1, 0, 1); b.add(-1, 0, 0, 1); // 0..3
    b.add(2, 0, 0, 1); b.add(2, 1, 0, 1); b.add(3, 1, 0, 1); b.add(3, 0, 0, 1);   // 4..7
    b.add(1, 0, 0, 1);                                                           // 8 bridge
    b.path({0, 1, 2, 3, 0});
    b.path({4, 5, 6, 7, 4});
    b.path({0, 8, 4});
    const auto t = b.topology();
    check_invariants(t, 9);
    REQUIRE(t.nodes.size() == 2);
    REQUIRE(t.links.size() == 3);
    CHECK(t.trees.size() == 1);
    CHECK(t.trees[0].cycle_rank == 2);
    CHECK(t.cycle_rank() == 2);
    CHECK(count_cycle_links(t) == 2);
    for(const auto& l : t.links) CHECK(l.closes_cycle == (l.source == l.target));
    const std::size_t a = node_of_vertex(t, 0);
    // No endpoint: the root is the first node; its normal follows the bridge (its child link),
    // not the cycle link.
    CHECK(t.trees[0].root == a);
    const auto kids = t.children(a);
    REQUIRE(kids.size() == 1);
    CHECK(sample_vertices(t, kids[0]) == std::vector<std::size_t>{8});
    CHECK(t.nodes[a].sample.normal == typename K::Vector_3(1, 0, 0));
  }
  SECTION("theta with a tail: rank 2, cycle links between distinct nodes")
  {
    Builder<K> b;
    b.add(0, 0, 0, 1); b.add(2, 0, 0, 1);                    // 0 1: the two branching nodes
    b.add(1, 1, 0, 1); b.add(1, 0, 0, 1); b.add(1, -1, 0, 1); // 2 3 4: one per path
    b.add(-1, 0, 0, 2);                                      // 5 tail, the root
    b.path({0, 2, 1});
    b.path({0, 3, 1});
    b.path({0, 4, 1});
    b.edge(0, 5);
    const auto t = b.topology();
    check_invariants(t, 6);
    REQUIRE(t.nodes.size() == 3);
    REQUIRE(t.links.size() == 4);
    CHECK(t.trees[0].root == node_of_vertex(t, 5));
    CHECK(t.trees[0].cycle_rank == 2);
    CHECK(count_cycle_links(t) == 2);
    const std::size_t n0 = node_of_vertex(t, 0), n1 = node_of_vertex(t, 1);
    CHECK(t.nodes[n0].links.size() == 4);
    CHECK(t.nodes[n1].links.size() == 3);
    CHECK(t.children(n0).size() == 1);
    for(const auto& l : t.links)
      if(l.closes_cycle)
      {
        CHECK(l.source == n0);
        CHECK(l.target == n1);
      }
  }
  SECTION("complete graph K4: every edge a direct node-node link, rank 3")
  {
    Builder<K> b;
    b.add(0, 0, 0, 1); b.add(1, 0, 0, 1); b.add(0, 1, 0, 1); b.add(0, 0, 1, 1);
    for(std::size_t i = 0; i < 4; ++i)
      for(std::size_t j = i + 1; j < 4; ++j) b.edge(i, j);
    const auto t = b.topology();
    check_invariants(t, 4);
    CHECK(t.nodes.size() == 4);
    CHECK(t.links.size() == 6);
    CHECK(t.trees[0].cycle_rank == 3);
    CHECK(count_cycle_links(t) == 3);
  }
  SECTION("pure ring: one node promoted, a self-loop link")
  {
    Builder<K> b;
    b.add(0, 0, 0, 1); b.add(1, 0, 0, 1); b.add(1, 1, 0, 1); b.add(0, 1, 0, 1); b.add(-1, 1, 0, 1);
    b.path({0, 1, 2, 3, 4, 0});
    const auto t = b.topology();
    check_invariants(t, 5);
    REQUIRE(t.nodes.size() == 1);
    REQUIRE(t.links.size() == 1);
    CHECK(t.nodes[0].sample.vertex == 0);
    CHECK(t.links[0].source == 0);
    CHECK(t.links[0].target == 0);
    CHECK(t.links[0].closes_cycle);
    CHECK(t.links[0].samples.size() == 4);
    CHECK(t.trees[0].root == 0);
    CHECK(t.trees[0].cycle_rank == 1);
    CHECK(t.nodes[0].links == std::vector<std::size_t>{0});
    // Consecutive samples along the ring: each is a unit step from the previous.
    const auto c = t.chain(0);
    REQUIRE(c.size() == 6);
    CHECK(c.front().vertex == c.back().vertex);
    for(std::size_t i = 0; i + 1 < c.size(); ++i)
    {
      const double d = CGAL::to_double(CGAL::squared_distance(c[i].point, c[i + 1].point));
      CHECK((d == 1 || d == 2));
    }
  }
  SECTION("pure ring with a given root: that vertex is the node")
  {
    Builder<K> b;
    b.add(0, 0, 0, 1); b.add(1, 0, 0, 1); b.add(1, 1, 0, 1); b.add(0, 1, 0, 1);
    b.path({0, 1, 2, 3, 0});
    const auto t = b.topology({2});
    check_invariants(t, 4);
    REQUIRE(t.nodes.size() == 1);
    REQUIRE(t.links.size() == 1);
    CHECK(t.nodes[0].sample.vertex == 2);
    CHECK(t.trees[0].root == 0);
    CHECK(t.links[0].source == 0);
    CHECK(t.links[0].target == 0);
    CHECK(t.links[0].samples.size() == 3);
    CHECK(t.cycle_rank() == 1);
  }
}

TEMPLATE_TEST_CASE("normals: given ones kept, null ones replaced by the tangent", "[topology][normals]", Epick, SC)
{
  using K = TestType;
  using V = typename K::Vector_3;
  Builder<K> b;
  b.add(0, 0, 0, 2, V(0, 0, 1)); // 0: root, given normal
  b.add(1, 0, 0, 1);              // 1
  b.add(2, 0, 0, 1, V(0, 1, 0)); // 2: given
  b.add(3, 0, 0, 1);              // 3
  b.add(4, 0, 0, 1, V(0, 0, -1)); // 4: end, given
  b.path({0, 1, 2, 3, 4});

  const auto t = b.topology_with_normals();
  check_invariants(t, 5);
  REQUIRE(t.links.size() == 1);
  CHECK(t.trees[0].root == node_of_vertex(t, 0));
  const auto c = t.chain(0);
  REQUIRE(c.size() == 5);
  CHECK(c[0].normal == V(0, 0, 1));
  CHECK(c[1].normal == V(1, 0, 0));
  CHECK(c[2].normal == V(0, 1, 0));
  CHECK(c[3].normal == V(1, 0, 0));
  CHECK(c[4].normal == V(0, 0, -1));

  SECTION("without the normal map every normal is the tangent")
  {
    for(const auto& s : b.topology().chain(0)) CHECK(s.normal == V(1, 0, 0));
  }
  SECTION("compute_normals(false) replaces given normals")
  {
    auto t2 = t;
    t2.compute_normals(false);
    for(const auto& s : t2.chain(0)) CHECK(s.normal == V(1, 0, 0));
  }
}

TEMPLATE_TEST_CASE("self-loops and duplicate edges of the input are ignored", "[topology]", Epick, SC)
{
  using K = TestType;
  auto b = chain5<K>();
  b.edge(1, 2);       // duplicate
  b.edge(2, 1);       // duplicate, reversed
  b.edge(2, 2);       // self-loop on an interior vertex
  b.edge(4, 4);       // self-loop on an endpoint
  b.edge(0, 1);       // duplicate of a node-interior edge
  REQUIRE(boost::num_edges(b.g) == 9);
  const auto t = b.topology();
  check_invariants(t, 5);
  REQUIRE(t.nodes.size() == 2);
  REQUIRE(t.links.size() == 1);
  CHECK(t.cycle_rank() == 0);
  CHECK(t.trees[0].root == node_of_vertex(t, 4));
  CHECK(sample_vertices(t, 0) == std::vector<std::size_t>{3, 2, 1});

  SECTION("duplicate node-node edges give one link")
  {
    Builder<K> d;
    d.add(0, 0, 0, 1); d.add(1, 0, 0, 2);
    d.edge(0, 1); d.edge(1, 0); d.edge(0, 1); d.edge(0, 0);
    const auto td = d.topology();
    check_invariants(td, 2);
    CHECK(td.nodes.size() == 2);
    CHECK(td.links.size() == 1);
    CHECK(td.links[0].samples.empty());
    CHECK(td.trees[0].root == 1);
  }
}

/// The input vertices the topology holds, as nodes or intermediate samples, sorted.
template <typename K>
std::vector<std::size_t> held_vertices(const CGAL_tubes::Centerline_topology<K>& t)
{
  std::vector<std::size_t> out;
  for(const auto& n : t.nodes) out.push_back(n.sample.vertex);
  for(const auto& l : t.links)
    for(const auto& s : l.samples) out.push_back(s.vertex);
  std::sort(out.begin(), out.end());
  return out;
}

TEMPLATE_TEST_CASE("a leg retracing another is merged into it: spikes become leaves", "[topology][retrace]", Epick, SC)
{
  using K = TestType;
  SECTION("out and back: 4 on 2, the tip 3 three radii away becomes a leaf of 2")
  {
    Builder<K> b;
    for(double x : {0., 2., 4.}) b.add(x, 0, 0, 1);
    b.add(4, 3, 0, 1);
    for(double x : {4., 6., 8.}) b.add(x, 0, 0, 1);
    b.path({0, 1, 2, 3, 4, 5, 6});
    const auto t = b.topology({0});
    CHECK(t.merged_retraced_samples == 1);
    CHECK(held_vertices(t) == std::vector<std::size_t>{0, 1, 2, 3, 5, 6});
    REQUIRE(t.nodes.size() == 4);
    REQUIRE(t.links.size() == 3);
    CHECK(t.cycle_rank() == 0);
    const std::size_t fork = node_of_vertex(t, 2), tip = node_of_vertex(t, 3);
    REQUIRE(fork != none);
    REQUIRE(tip != none);
    CHECK(t.nodes[fork].links.size() == 3);
    CHECK(t.number_of_children(fork) == 2);
    CHECK(t.links[t.nodes[tip].parent_link].source == fork);
    CHECK(t.links[t.nodes[tip].parent_link].samples.empty());
    CHECK(t.links[t.nodes[node_of_vertex(t, 6)].parent_link].samples.size() == 1);
  }
  SECTION("a chain retracing itself over two samples folds up: 5 on 3, then 6 on 2")
  {
    Builder<K> b;
    for(double x : {0., 2., 4.}) b.add(x, 0, 0, 1);
    b.add(4, 2, 0, 1); b.add(4, 4, 0, 1); b.add(4, 2, 0, 1);
    for(double x : {4., 6., 8.}) b.add(x, 0, 0, 1);
    b.path({0, 1, 2, 3, 4, 5, 6, 7, 8});
    const auto t = b.topology({0});
    CHECK(t.merged_retraced_samples == 2);
    CHECK(held_vertices(t) == std::vector<std::size_t>{0, 1, 2, 3, 4, 7, 8});
    REQUIRE(t.nodes.size() == 4);
    const std::size_t fork = node_of_vertex(t, 2);
    REQUIRE(fork != none);
    CHECK(t.number_of_children(fork) == 2);
    const std::size_t tip = node_of_vertex(t, 4);
    REQUIRE(tip != none);
    CHECK(sample_vertices(t, t.nodes[tip].parent_link) == std::vector<std::size_t>{3});
  }
  SECTION("two siblings leaving from one point: one branch to it, then the fork")
  {
    Builder<K> b;
    b.add(0, 0, 0, 1); b.add(2, 0, 0, 1); b.add(4, 0, 0, 1); b.add(4, 0, 0, 1.5);
    b.add(6, 1, 0, 1); b.add(6, -1, 0, 1);
    b.path({0, 1, 2, 4});
    b.path({1, 3, 5});
    const auto t = b.topology({0});
    CHECK(t.merged_retraced_samples == 1);
    CHECK(held_vertices(t) == std::vector<std::size_t>{0, 1, 2, 4, 5});
    const std::size_t fork = node_of_vertex(t, 2);
    REQUIRE(fork != none);
    CHECK(t.number_of_children(fork) == 2);
    CHECK(t.nodes[fork].sample.radius == 1.5); // the larger of the two
    CHECK(node_of_vertex(t, 1) == none);       // no longer a branching point
  }
  SECTION("left alone: a tip inside a neighbour's ball, and a merge that would drop a cycle")
  {
    Builder<K> b;
    for(double x : {0., 2., 4.}) b.add(x, 0, 0, 1);
    b.add(4, 0.8, 0, 1);
    for(double x : {4., 6.}) b.add(x, 0, 0, 1);
    b.path({0, 1, 2, 3, 4, 5});
    const auto t = b.topology({0});
    CHECK(t.merged_retraced_samples == 0);
    check_invariants(t, 6);

    Builder<K> c; // x = 0 with neighbours 1 and 2 at one place, themselves joined: a triangle
    c.add(0, 3, 0, 1); c.add(0, 0, 0, 1); c.add(0.05, 0, 0, 1); c.add(-2, 0, 0, 1);
    c.path({0, 1, 2, 0});
    c.edge(1, 3);
    const auto tc = c.topology();
    CHECK(tc.merged_retraced_samples == 0);
    CHECK(tc.cycle_rank() == 1);
    check_invariants(tc, 4);
  }
}

namespace {

// What a CGAL::Mean_curvature_flow_skeletonization user holds: a plain Boost graph whose vertices
// carry the point (the skeleton's Skeleton_vertex_info) and a radius vector of their own.
template <typename K>
struct Skeleton_vertex_info
{
  typename K::Point_3 point;
  std::vector<std::size_t> vertices;
};

template <typename K>
void check_generic_input()
{
  using P = typename K::Point_3;
  using Plain = boost::adjacency_list<boost::vecS, boost::vecS, boost::undirectedS>;
  // The Y of y_shape(), rebuilt on a property-less graph.
  const std::vector<P> pts = {P(0, 0, 0), P(-1, 0, 0), P(-2, 0, 0), P(-3, 0, 0), P(0, 1, 0),
                              P(0, 2, 0), P(0, 3, 0), P(0, 0, 1), P(0, 0, 2), P(0, 0, 3)};
  const std::vector<double> radii = {1.5, 1.8, 1.9, 2, 1, 1, 1, 1, 1, 1};
  Plain g(pts.size());
  for(auto e : {std::make_pair(0, 1), std::make_pair(1, 2), std::make_pair(2, 3), std::make_pair(0, 4),
                std::make_pair(4, 5), std::make_pair(5, 6), std::make_pair(0, 7), std::make_pair(7, 8),
                std::make_pair(8, 9)})
    boost::add_edge(e.first, e.second, g);

  auto expect_y = [&](const auto& t) {
    check_invariants(t, 10);
    CHECK(t.nodes.size() == 4);
    CHECK(t.links.size() == 3);
    CHECK(t.trees.size() == 1);
    CHECK(t.nodes[t.trees[0].root].sample.vertex == 3);
    CHECK(t.number_of_children(node_of_vertex(t, 0)) == 2);
  };
  {
    const auto vi = get(boost::vertex_index, g);
    const auto t = CGAL_tubes::make_centerline_topology(g, boost::make_iterator_property_map(pts.begin(), vi),
                                                        boost::make_iterator_property_map(radii.begin(), vi));
    static_assert(std::is_same<std::decay_t<decltype(t)>, CGAL_tubes::Centerline_topology<K>>::value,
                  "kernel deduced from the point map");
    expect_y(t);
  }
  {
    const auto t = CGAL_tubes::make_centerline_topology(g, CGAL::make_property_map(pts),
                                                        CGAL::make_property_map(radii));
    expect_y(t);
    const auto t6 = CGAL_tubes::make_centerline_topology(g, CGAL::make_property_map(pts),
                                                         CGAL::make_property_map(radii),
                                                         std::vector<std::size_t>{6});
    check_invariants(t6, 10);
    CHECK(t6.nodes[t6.trees[0].root].sample.vertex == 6);
  }
  {
    using Skeleton = boost::adjacency_list<boost::vecS, boost::vecS, boost::undirectedS,
                                           Skeleton_vertex_info<K>>;
    Skeleton s;
    for(const P& p : pts)
    {
      Skeleton_vertex_info<K> info;
      info.point = p;
      boost::add_vertex(info, s);
    }
    for(auto e : boost::make_iterator_range(boost::edges(g)))
      boost::add_edge(boost::source(e, g), boost::target(e, g), s);
    const auto t = CGAL_tubes::make_centerline_topology(s, boost::get(&Skeleton_vertex_info<K>::point, s),
                                                        CGAL::make_property_map(radii));
    expect_y(t);
  }
}

} // namespace

TEMPLATE_TEST_CASE("generic input: plain Boost graph with separate property maps", "[topology][generic]", Epick, SC)
{
  check_generic_input<TestType>();
}

TEST_CASE("Centerline_graph property maps read and write the bundled sample", "[graph]")
{
  CGAL_tubes::Centerline_graph<Epick> g;
  CGAL_tubes::Centerline_sample<Epick> s;
  CHECK(s.point == Epick::Point_3(0, 0, 0));
  CHECK(s.radius == 0);
  CHECK(s.normal == Epick::Vector_3(0, 0, 0));
  CHECK(s.id == -1);
  s.point = Epick::Point_3(1, 2, 3);
  s.radius = 0.25;
  const auto v = boost::add_vertex(s, g);
  auto pm = CGAL_tubes::centerline_point_map(g);
  auto rm = CGAL_tubes::centerline_radius_map(g);
  CHECK(get(pm, v) == Epick::Point_3(1, 2, 3));
  CHECK(get(rm, v) == 0.25);
  put(rm, v, 0.5);
  CHECK(g[v].radius == 0.5);
  const auto& cg = g;
  CHECK(get(CGAL_tubes::centerline_point_map(cg), v) == Epick::Point_3(1, 2, 3));
  CHECK(get(CGAL_tubes::centerline_normal_map(cg), v) == Epick::Vector_3(0, 0, 0));
}
