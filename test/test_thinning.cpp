// Copyright (c) 2026 CGAL_tubes developers.
// SPDX-License-Identifier: GPL-3.0-or-later

// Tests of the furcation fixtures (test/fixtures.h) and of stage 0, thin_centerline (paper 3.1).

#include "fixtures.h"

#include <CGAL_tubes/Centerline_topology.h>
#include <CGAL_tubes/IO/read_SWC.h>
#include <CGAL_tubes/internal/ring_planes.h>
#include <CGAL_tubes/thin_centerline.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Simple_cartesian.h>

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <sstream>

namespace {

using Epick = CGAL::Exact_predicates_inexact_constructions_kernel;
using SC = CGAL::Simple_cartesian<double>;
using Topo = CGAL_tubes::Centerline_topology<Epick>;
using CGAL_tubes::internal::Disk;
using CGAL_tubes::internal::disk_meets_ball;
using CGAL_tubes::internal::disk_of;
using CGAL_tubes::internal::disks_intersect;
using fixtures::detail::V3;
namespace params = CGAL_tubes::parameters;

// The paper's thinning (3.1): intersecting cross-sections only, without the library's minimum
// spacing (1 radius) nor its merging of close furcations (1.1); the exact counts below assume it.
CGAL_tubes::Thinning_parameters paper_thinning()
{
  CGAL_tubes::Thinning_parameters p;
  p.min_spacing_factor = 0;
  p.merge_close_furcations = 0;
  p.coverage_tolerance = -1; // the paper judges cross-sections only, not what the cones cover
  return p;
}

template <typename K>
CGAL_tubes::Thinning_report thin_as_paper(CGAL_tubes::Centerline_topology<K>& t)
{
  return CGAL_tubes::thin_centerline(t, params::thinning_parameters(paper_thinning()));
}

template <typename K>
CGAL_tubes::Centerline_topology<K> topology_of(const fixtures::Fixture<K>& f)
{
  return CGAL_tubes::make_centerline_topology(f.graph, CGAL_tubes::centerline_point_map(f.graph),
                                              CGAL_tubes::centerline_radius_map(f.graph), f.roots);
}

template <typename K>
std::vector<std::size_t> furcation_orders(const CGAL_tubes::Centerline_topology<K>& t)
{
  std::vector<std::size_t> out;
  for(std::size_t n = 0; n < t.nodes.size(); ++n)
    if(t.number_of_children(n) >= 2) out.push_back(t.number_of_children(n));
  std::sort(out.begin(), out.end(), std::greater<std::size_t>());
  return out;
}

// Written here, not taken from the header, so the test states the rule independently.
template <typename K>
bool owns_sphere(const CGAL_tubes::Centerline_topology<K>& t, std::size_t n)
{
  std::size_t d = 0;
  for(std::size_t l : t.nodes[n].links) d += t.links[l].source == t.links[l].target ? 2 : 1;
  return d >= 3 || (t.nodes[n].parent_link == CGAL_tubes::Centerline_topology<K>::none && d >= 2);
}

// The guarantees stage 1 relies on, checked with zero margin. Returns the number of violations
// and describes the first one.
template <typename K>
std::size_t guarantee_violations(const CGAL_tubes::Centerline_topology<K>& t, double factor, std::string& what)
{
  std::size_t bad = 0;
  auto fail = [&](const std::string& s) { if(bad++ == 0) what = s; };
  auto ball_hit = [&](const Disk& d, std::size_t n) {
    const Disk c = disk_of(t.nodes[n].sample);
    return disk_meets_ball(d, c.c, factor * c.r, 0.0);
  };
  for(std::size_t l = 0; l < t.links.size(); ++l)
  {
    const auto chain = t.chain(l);
    std::vector<Disk> d;
    for(const auto& s : chain) d.push_back(disk_of(s));
    for(std::size_t i = 1; i + 1 < d.size(); ++i)
    {
      if(disks_intersect(d[i], d[i - 1], 0.0)) fail("link " + std::to_string(l) + " sample " + std::to_string(i) + " meets previous");
      if(disks_intersect(d[i], d[i + 1], 0.0)) fail("link " + std::to_string(l) + " sample " + std::to_string(i) + " meets next");
      for(std::size_t n : {t.links[l].source, t.links[l].target})
        if(owns_sphere(t, n) && ball_hit(d[i], n))
          fail("link " + std::to_string(l) + " sample " + std::to_string(i) + " meets sphere of node " + std::to_string(n));
    }
  }
  for(std::size_t n = 0; n < t.nodes.size(); ++n)
    if(owns_sphere(t, n))
      for(std::size_t l : t.children(n))
        if(ball_hit(disk_of(t.chain(l)[1]), n)) fail("first cross-section of child link " + std::to_string(l) + " inside sphere");
  return bad;
}

template <typename K>
void check_thinning(const fixtures::Fixture<K>& f, const CGAL_tubes::Thinning_parameters& p)
{
  auto t = topology_of(f);
  const std::size_t before = t.number_of_samples();
  const auto rep = CGAL_tubes::thin_centerline(t, params::thinning_parameters(p));
  CHECK(rep.samples_before == before);
  CHECK(rep.samples_before == boost::num_vertices(f.graph));
  CHECK(rep.samples_after == t.number_of_samples());
  CHECK(rep.samples_before - rep.samples_after == rep.removed_total());
  std::string what;
  CHECK(guarantee_violations(t, std::max(1.0, p.influence_factor), what) == 0);
  INFO(what);
  CHECK(what.empty());
  CHECK(t.trees.size() == f.expected.trees);
  CHECK(t.cycle_rank() == 0);
  CHECK(t.links.size() + t.trees.size() == t.nodes.size());
}

struct Swc_line { long long id; int type; double x, y, z, r; long long parent; };

// A deliberately minimal SWC parser (the library reader is written separately).
std::vector<Swc_line> parse_swc(const std::string& file)
{
  std::ifstream in(file);
  std::vector<Swc_line> out;
  for(std::string line; std::getline(in, line);)
  {
    if(line.empty() || line[0] == '#') continue;
    std::istringstream is(line);
    Swc_line s;
    if(is >> s.id >> s.type >> s.x >> s.y >> s.z >> s.r >> s.parent) out.push_back(s);
  }
  return out;
}

// Builds a topology from a polyline list of (point, radius), root = first vertex.
fixtures::Fixture<Epick> polyline(const std::vector<V3>& pts, double r)
{
  fixtures::detail::Builder<Epick> b("polyline");
  std::size_t prev = b.root(pts.front(), r);
  for(std::size_t i = 1; i < pts.size(); ++i) prev = b.vertex(pts[i], r, prev);
  return b.done(1, 1, {});
}

} // namespace

// ---------------------------------------------------------------------------------------------
// Fixtures

TEST_CASE("every fixture builds with its expected topology", "[fixtures]")
{
  for(const std::string& name : fixtures::names())
  {
    INFO("fixture " << name);
    const auto f = fixtures::make<Epick>(name);
    CHECK(f.source == name);
    CHECK(f.format == "fixture");
    CHECK(f.parents.size() == boost::num_vertices(f.graph));
    const auto t = topology_of(f);
    CHECK(t.trees.size() == f.expected.trees);
    CHECK(t.links.size() == f.expected.links);
    CHECK(furcation_orders(t) == f.expected.furcation_orders);
    CHECK(t.cycle_rank() == 0);
    // Real-data-like sampling: consecutive samples 0.5 local radius apart (links with several samples).
    for(std::size_t l = 0; l < t.links.size(); ++l)
    {
      const auto c = t.chain(l);
      for(std::size_t i = 1; i + 1 < c.size(); ++i)
      {
        const double gap = std::sqrt(CGAL::to_double(CGAL::squared_distance(c[i].point, c[i + 1].point)));
        const double r = CGAL::to_double(c[i].radius);
        CHECK(gap <= 0.6 * r);
        CHECK(gap >= 0.35 * r); // short links are quantised: 0.7 long at r = 0.9 -> 2 x 0.35
      }
    }
  }
  CHECK_THROWS_AS(fixtures::make<Epick>("no_such_fixture"), std::invalid_argument);
  CHECK_THROWS_AS(fixtures::make<Epick>("furcation5"), std::invalid_argument);
  CHECK_THROWS_AS(fixtures::make<Epick>("random_x"), std::invalid_argument);
  CHECK(fixtures::make<SC>("ds1").expected.links == 8);
}

TEST_CASE("fixture shapes: sample counts, roots, radii", "[fixtures]")
{
  const auto ds1 = fixtures::make<Epick>("ds1");
  CHECK(boost::num_vertices(ds1.graph) == 64);
  CHECK(ds1.roots == std::vector<std::size_t>{0});
  const auto soma = topology_of(fixtures::make<Epick>("soma10"));
  REQUIRE(soma.trees.size() == 1);
  CHECK(soma.nodes[soma.trees[0].root].sample.radius == 5.0);
  CHECK(soma.number_of_children(soma.trees[0].root) == 10);
  CHECK(fixtures::make<Epick>("two_trees").roots.size() == 2);
  // 1 : 0.1 radius ratio at the bifurcation.
  const auto bif = topology_of(fixtures::make<Epick>("bifurcation_1_to_0.1"));
  std::vector<double> child_radii;
  for(std::size_t n = 0; n < bif.nodes.size(); ++n)
    for(std::size_t l : bif.children(n))
      if(bif.number_of_children(n) == 2) child_radii.push_back(CGAL::to_double(bif.links[l].samples.front().radius));
  std::sort(child_radii.begin(), child_radii.end());
  CHECK(child_radii == std::vector<double>{0.1, 1.0});
  // child_inside_sphere: the short leaf is shorter than the node radius.
  const auto cis = topology_of(fixtures::make<Epick>("child_inside_sphere"));
  std::size_t short_leaves = 0;
  for(std::size_t l = 0; l < cis.links.size(); ++l)
  {
    const auto& L = cis.links[l];
    const double len = std::sqrt(CGAL::to_double(CGAL::squared_distance(cis.nodes[L.source].sample.point, cis.nodes[L.target].sample.point)));
    if(len < CGAL::to_double(cis.nodes[L.source].sample.radius)) ++short_leaves;
  }
  CHECK(short_leaves == 1);
}

TEST_CASE("random trees: deterministic, Murray radii, no crossing branches", "[fixtures]")
{
  const auto a = fixtures::random_tree<Epick>(7), b = fixtures::make<Epick>("random_7");
  REQUIRE(boost::num_vertices(a.graph) == boost::num_vertices(b.graph));
  for(std::size_t v = 0; v < boost::num_vertices(a.graph); ++v) CHECK(a.graph[v].point == b.graph[v].point);
  std::size_t with_furcations = 0;
  for(unsigned seed = 1; seed <= 200; ++seed)
  {
    INFO("seed " << seed);
    const auto f = fixtures::random_tree<Epick>(seed);
    const auto t = topology_of(f);
    CHECK(t.trees.size() == 1);
    CHECK(t.links.size() == f.expected.links);
    CHECK(furcation_orders(t) == f.expected.furcation_orders);
    if(!f.expected.furcation_orders.empty()) ++with_furcations;
    // Murray's law at every furcation: r_parent^3 = sum r_child^3 (radii of the links' samples).
    auto link_radius = [&](std::size_t l) {
      const auto& L = t.links[l];
      return CGAL::to_double(L.samples.empty() ? t.nodes[L.target].sample.radius : L.samples.front().radius);
    };
    for(std::size_t n = 0; n < t.nodes.size(); ++n)
    {
      const auto ch = t.children(n);
      if(ch.size() < 2) continue;
      double sum = 0;
      for(std::size_t l : ch) sum += std::pow(link_radius(l), 3);
      CHECK(std::pow(link_radius(t.nodes[n].parent_link), 3) == Approx(sum).epsilon(1e-9));
    }
    // Non-adjacent links keep (r1 + r2) apart (their straight end-to-end segments).
    for(std::size_t i = 0; i < t.links.size(); ++i)
      for(std::size_t j = i + 1; j < t.links.size(); ++j)
      {
        const auto &A = t.links[i], &B = t.links[j];
        if(A.source == B.source || A.source == B.target || A.target == B.source || A.target == B.target) continue;
        auto p = [&](std::size_t n) { const auto& q = t.nodes[n].sample.point; return V3{q.x(), q.y(), q.z()}; };
        const double d = fixtures::detail::segment_distance(p(A.source), p(A.target), p(B.source), p(B.target));
        CHECK(d >= link_radius(i) + link_radius(j));
      }
  }
  CHECK(with_furcations >= 190);
}

TEST_CASE("high-order furcations: children do not overlap outside the node sphere", "[fixtures]")
{
  for(const std::string name : {"furcation3", "furcation4", "furcation6", "furcation8", "furcation12",
                                "furcation16", "fan8_coplanar", "soma10", "ds1"})
  {
    INFO("fixture " << name);
    const auto t = topology_of(fixtures::make<Epick>(name));
    for(std::size_t n = 0; n < t.nodes.size(); ++n)
    {
      const auto ch = t.children(n);
      if(ch.size() < 3) continue;
      const auto& c = t.nodes[n].sample;
      const double R = CGAL::to_double(c.radius);
      // Samples of two sibling links, both outside the node sphere, are further apart than r1 + r2.
      for(std::size_t i = 0; i < ch.size(); ++i)
        for(std::size_t j = i + 1; j < ch.size(); ++j)
          for(const auto& a : t.chain(ch[i]))
            for(const auto& b : t.chain(ch[j]))
            {
              if(CGAL::squared_distance(a.point, c.point) <= R * R || CGAL::squared_distance(b.point, c.point) <= R * R) continue;
              CHECK(std::sqrt(CGAL::to_double(CGAL::squared_distance(a.point, b.point))) > CGAL::to_double(a.radius + b.radius));
            }
    }
  }
}

TEST_CASE("data/ds1_artificial.swc matches the ds1 fixture", "[fixtures][swc]")
{
  const auto rows = parse_swc(std::string(CGAL_TUBES_SOURCE_DIR) + "/data/ds1_artificial.swc");
  const auto f = fixtures::make<Epick>("ds1");
  REQUIRE(rows.size() == 64);
  REQUIRE(rows.size() == boost::num_vertices(f.graph));
  for(std::size_t v = 0; v < rows.size(); ++v)
  {
    INFO("SWC line of id " << rows[v].id);
    const auto& s = f.graph[v];
    CHECK(rows[v].id == static_cast<long long>(v + 1));
    CHECK(rows[v].x == Approx(s.point.x()).margin(1e-6));
    CHECK(rows[v].y == Approx(s.point.y()).margin(1e-6));
    CHECK(rows[v].z == Approx(s.point.z()).margin(1e-6));
    CHECK(rows[v].r == Approx(s.radius).margin(1e-6));
    const long long parent = f.parents[v] == fixtures::Fixture<Epick>::none ? -1 : static_cast<long long>(f.parents[v] + 1);
    CHECK(rows[v].parent == parent);
  }
}

// ---------------------------------------------------------------------------------------------
// Geometry primitives

TEST_CASE("disk-disk and disk-ball intersection", "[thinning][geometry]")
{
  using CGAL_tubes::internal::Vec3d;
  auto disk = [](Vec3d c, Vec3d n, double r) { Disk d; d.c = c; d.n = n; d.r = r; return d; };
  const Vec3d z{0, 0, 1}, x{1, 0, 0}, y{0, 1, 0};
  // Parallel planes never meet unless coplanar.
  CHECK_FALSE(disks_intersect(disk({0, 0, 0}, z, 1), disk({0, 0, 0.01}, z, 1), 0.0));
  CHECK_FALSE(disks_intersect(disk({0, 0, 0}, z, 1), disk({0.3, 0, 0.01}, Vec3d{0, 0, -1}, 5), 0.0));
  CHECK(disks_intersect(disk({0, 0, 0}, z, 1), disk({1.9, 0, 0}, z, 1), 0.0));
  CHECK_FALSE(disks_intersect(disk({0, 0, 0}, z, 1), disk({2.1, 0, 0}, z, 1), 0.0));
  // Perpendicular disks: the unit disk in z=0 and a disk in x = a.
  CHECK(disks_intersect(disk({0, 0, 0}, z, 1), disk({0.5, 0, 0.5}, x, 0.6), 0.0));  // line x=0.5,z=0 within both
  CHECK_FALSE(disks_intersect(disk({0, 0, 0}, z, 1), disk({0.5, 0, 0.7}, x, 0.6), 0.0)); // too high
  CHECK(disks_intersect(disk({0, 0, 0}, z, 1), disk({0.5, 0, 0.7}, x, 0.6), 0.2));  // within the margin (0.72)
  CHECK_FALSE(disks_intersect(disk({0, 0, 0}, z, 1), disk({1.2, 0, 0}, x, 1), 0.0)); // plane x=1.2 misses the unit disk
  // Perpendicular disks whose chords on the common line are disjoint: z=0 unit disk at the origin and
  // a disk in the plane y=0 centred at (3, 0, 0) with radius 2.5 cuts the line y=z=0 in [0.5, 5.5]
  // while the first one cuts it in [-1, 1]: they meet; at (3.6, 0, 0) the chords [1.1, 6.1], [-1, 1] miss.
  CHECK(disks_intersect(disk({0, 0, 0}, z, 1), disk({3, 0, 0}, y, 2.5), 0.0));
  CHECK_FALSE(disks_intersect(disk({0, 0, 0}, z, 1), disk({3.6, 0, 0}, y, 2.5), 0.0));
  // Tilted: both planes contain the y axis at distance 1.5 from the centres (a bend of radius 1.5): no.
  const double a = 0.3;
  CHECK_FALSE(disks_intersect(disk({1.5, 0, 0}, y, 1), disk({1.5 * std::cos(a), 1.5 * std::sin(a), 0},
                                                             Vec3d{-std::sin(a), std::cos(a), 0}, 1), 0.0));
  // Same with a bend radius 0.6: the chords on the common axis coincide.
  CHECK(disks_intersect(disk({0.6, 0, 0}, y, 1), disk({0.6 * std::cos(a), 0.6 * std::sin(a), 0},
                                                       Vec3d{-std::sin(a), std::cos(a), 0}, 1), 0.0));
  // Symmetric.
  CHECK(disks_intersect(disk({0.5, 0, 0.5}, x, 0.6), disk({0, 0, 0}, z, 1), 0.0));
  // Disk against ball.
  CHECK(disk_meets_ball(disk({0, 0, 1}, z, 0.3), {0, 0, 0}, 1.0, 0.0));
  CHECK_FALSE(disk_meets_ball(disk({0, 0, 1.1}, z, 0.3), {0, 0, 0}, 1.0, 0.0));
  CHECK(disk_meets_ball(disk({0, 0, 1.04}, z, 0.3), {0, 0, 0}, 1.0, 0.05));
  CHECK(disk_meets_ball(disk({2, 0, 0}, z, 1.5), {0, 0, 0}, 0.6, 0.0));        // rim at distance 0.5
  CHECK_FALSE(disk_meets_ball(disk({2, 0, 0.5}, z, 1.5), {0, 0, 0}, 0.6, 0.0)); // rim at distance ~0.707
}

// ---------------------------------------------------------------------------------------------
// Thinning: exact counts on small cases

TEST_CASE("straight tube sampled every 0.25 r: nothing to thin", "[thinning]")
{
  std::vector<V3> pts;
  for(int i = 0; i <= 40; ++i) pts.push_back(V3{0, 0, 0.25 * i});
  const auto f = polyline(pts, 1.0);
  auto t = topology_of(f);
  const auto rep = thin_as_paper(t);
  CHECK(rep.samples_before == 41);
  CHECK(rep.samples_after == 41);
  CHECK(rep.removed_total() == 0);
  // The fixture (spacing 0.5 r) too.
  auto s = topology_of(fixtures::make<Epick>("straight"));
  CHECK(thin_as_paper(s).removed_total() == 0);
}

TEST_CASE("y_symmetric: samples removed near the node only, exact counts", "[thinning]")
{
  const auto f = fixtures::make<Epick>("y_symmetric");
  {
    // Trunk (r = 1, spacing 0.5): disks at distance 0.5 and 1.0 <= 1.05 go; each child (r = 0.794,
    // spacing 0.397, disks perpendicular to the child): distances 0.397, 0.794 go, 1.19 stays.
    auto t = topology_of(f);
    const auto rep = thin_as_paper(t);
    CHECK(rep.removed_near_nodes == 6);
    CHECK(rep.removed_in_branches == 0);
    CHECK(rep.removed_child_branches + rep.removed_leaves == 0);
    CHECK(rep.samples_after == rep.samples_before - 6);
  }
  {
    // Factor 2: trunk distances <= 2.1: 4; children 5 x 0.397 = 1.98 <= 2.1 < 2.38: 5 each.
    auto t = topology_of(f);
    CHECK(CGAL_tubes::thin_centerline(t, params::thinning_parameters(paper_thinning()).influence_factor(2.0))
            .removed_near_nodes == 14);
  }
}

TEST_CASE("bends: 1.5 r bend keeps its samples, 0.6 r bend loses them", "[thinning]")
{
  {
    // Exact tangent disks along a circular bend all contain the bend axis, 1.5 r away from their
    // centres: they cannot meet, however dense the sampling.
    auto t = topology_of(fixtures::make<Epick>("bend180"));
    const auto rep = thin_as_paper(t);
    CHECK(rep.removed_in_branches == 0);
    std::string what;
    CHECK(guarantee_violations(t, 1.0, what) == 0);
  }
  {
    // Bend radius 0.6 r, sampled every 0.25 r: every pair of arc disks meets on the bend axis, so
    // at most one arc sample survives.
    const double Rb = 0.6;
    std::vector<V3> pts;
    for(int i = 0; i <= 12; ++i) pts.push_back(V3{0, 0, 0.25 * i});
    const int arc = int(std::lround(fixtures::detail::pi * Rb / 0.25));
    for(int i = 1; i <= arc; ++i)
    {
      const double th = fixtures::detail::pi * i / arc;
      pts.push_back(V3{Rb - Rb * std::cos(th), 0, 3 + Rb * std::sin(th)});
    }
    for(int i = 1; i <= 12; ++i) pts.push_back(V3{2 * Rb, 0, 3 - 0.25 * i});
    auto t = topology_of(polyline(pts, 1.0));
    const auto rep = thin_as_paper(t);
    CHECK(rep.removed_in_branches >= std::size_t(arc - 2));
    CHECK(rep.samples_before - rep.samples_after == rep.removed_in_branches);
    std::string what;
    CHECK(guarantee_violations(t, 1.0, what) == 0);
    INFO(what);
  }
}

TEST_CASE("child inside the sphere: a leaf disappears, the node stays a bifurcation", "[thinning]")
{
  auto t = topology_of(fixtures::make<Epick>("child_inside_sphere"));
  const auto rep = thin_as_paper(t);
  // The leaf link: 0.6 long, r = 0.3, spacing 0.15: 3 intermediate samples + the leaf node.
  CHECK(rep.removed_leaves == 4);
  CHECK(rep.removed_leaf_branches == 1);
  CHECK(rep.merged_nodes == 0);
  CHECK(t.links.size() == 3);
  CHECK(furcation_orders(t) == std::vector<std::size_t>{2});
  std::size_t degree3 = 0;
  for(const auto& n : t.nodes) degree3 += n.links.size() == 3;
  CHECK(degree3 == 1);
}

TEST_CASE("close furcations: the inner node is merged and its children re-attached", "[thinning]")
{
  auto t = topology_of(fixtures::make<Epick>("close_furcations"));
  const auto rep = thin_as_paper(t);
  // B (z = 0.7, r = 0.9) lies in A's unit sphere; C (z = 1.4, disk at distance 1.4) does not.
  CHECK(rep.merged_nodes == 1);
  CHECK(rep.removed_child_branches == 2); // one intermediate sample of A->B, and B itself
  CHECK(rep.removed_leaves == 0);
  CHECK(t.links.size() == 6);
  CHECK(furcation_orders(t) == std::vector<std::size_t>{3, 2});
  std::size_t degree4 = 0;
  for(std::size_t n = 0; n < t.nodes.size(); ++n)
    if(t.nodes[n].links.size() == 4)
    {
      ++degree4;
      CHECK(CGAL::to_double(t.nodes[n].sample.point.z()) == 0.0); // the merged node is A
      CHECK(t.nodes[n].parent_link != Topo::none);
    }
  CHECK(degree4 == 1);
  std::string what;
  CHECK(guarantee_violations(t, 1.0, what) == 0);
}

TEST_CASE("a leaf removal leaves a degree-2 node: it becomes an intermediate sample", "[thinning]")
{
  fixtures::detail::Builder<Epick> b("dissolve");
  const std::size_t r = b.root(V3{0, 0, -6}, 1.0);
  const std::size_t n = b.straight(r, V3{0, 0, 0}, 1.0);
  b.straight(n, V3{0, 0, 6}, 1.0);
  b.straight(n, V3{0.5, 0, 0}, 0.2); // leaf 0.5 long, 5 intervals: 4 samples + leaf
  auto t = topology_of(b.done(1, 3, {2}));
  REQUIRE(t.links.size() == 3);
  const auto rep = thin_as_paper(t);
  CHECK(rep.removed_leaves == 5);
  CHECK(rep.dissolved_nodes == 1);
  CHECK(t.links.size() == 1);
  CHECK(t.nodes.size() == 2);
  // No sphere any more: the straight tube keeps all of its 24 intermediate samples + the old node.
  CHECK(t.links[0].samples.size() == 23);
  CHECK(rep.samples_before - rep.samples_after == rep.removed_total());
}

TEST_CASE("leaf stubs covered by a sibling stub's ball are dropped, the others kept", "[thinning]")
{
  // SWC files list neurite stubs that start at one point: without intermediate samples, a stub whose
  // end ball lies in a sibling stub's end ball has its whole round cone inside the sibling's.
  fixtures::detail::Builder<Epick> b("stubs");
  const std::size_t r = b.root(V3{0, 0, -6}, 1.0);
  const std::size_t n = b.straight(r, V3{0, 0, 0}, 1.0);
  b.straight(n, V3{0, 0, 6}, 1.0);
  b.straight(n, V3{3, 0, 0}, 0.5, 1);   // A: kept
  b.straight(n, V3{3, 0, 0}, 0.5, 1);   // B: at A's place, merged into A with the topology (a retraced leg)
  b.straight(n, V3{3, 0.1, 0}, 0.1, 1); // C: inside A's ball (0.1 + 0.1 <= 0.5), dropped
  b.straight(n, V3{3, 1, 0}, 0.3, 1);   // D: 1 + 0.3 > 0.5, kept
  auto t = topology_of(b.done(1, 6, {5}));
  CHECK(t.merged_retraced_samples == 1);
  REQUIRE(t.links.size() == 5);
  const auto rep = thin_as_paper(t);
  CHECK(rep.removed_leaf_branches == 1);
  CHECK(rep.removed_leaves == 1);
  CHECK(t.links.size() == 4);
  REQUIRE(t.trees.size() == 1);
  std::vector<double> stub_radii;
  for(const auto& L : t.links)
    if(L.samples.empty() && t.nodes[L.target].links.size() == 1)
      stub_radii.push_back(CGAL::to_double(t.nodes[L.target].sample.radius));
  std::sort(stub_radii.begin(), stub_radii.end());
  CHECK(stub_radii == std::vector<double>{0.3, 0.5});
}

TEST_CASE("a root leaf inside the sphere of the first furcation disappears", "[thinning]")
{
  fixtures::detail::Builder<Epick> b("root_leaf");
  const std::size_t r = b.root(V3{0, 0, -0.6}, 0.5);
  const std::size_t n = b.straight(r, V3{0, 0, 0}, 1.0, 2); // one intermediate sample, node r = 1
  b.straight(n, 6.0 * V3{std::sin(0.6), 0, std::cos(0.6)}, 0.7);
  b.straight(n, 6.0 * V3{-std::sin(0.6), 0, std::cos(0.6)}, 0.7);
  auto t = topology_of(b.done(1, 3, {2}));
  REQUIRE(t.links.size() == 3);
  const auto rep = thin_as_paper(t);
  CHECK(rep.removed_leaves == 2);
  CHECK(rep.removed_leaf_branches == 1);
  REQUIRE(t.trees.size() == 1);
  CHECK(t.links.size() == 2);
  CHECK(t.nodes[t.trees[0].root].sample.point == Epick::Point_3(0, 0, 0));
  CHECK(t.number_of_children(t.trees[0].root) == 2);
  std::string what;
  CHECK(guarantee_violations(t, 1.0, what) == 0);
}

TEST_CASE("cycles: samples thinned, no restructuring across the cycle link", "[thinning]")
{
  SECTION("two paths between two junctions")
  {
    // Tail up to n1 = (0,0,0), two half circles of radius 3 (tube r = 0.5) to n2 = (0,0,6), tail on.
    fixtures::detail::Builder<Epick> b("loop");
    const std::size_t r = b.root(V3{0, 0, -5}, 0.5);
    const std::size_t n1 = b.straight(r, V3{0, 0, 0}, 0.5);
    const std::size_t n2 = b.curve(n1, [](double t) {
      const double th = fixtures::detail::pi * t;
      return V3{3 * std::sin(th), 0, 3 - 3 * std::cos(th)};
    }, 0.5);
    // The other half circle: the first one mirrored (x -> -x), closing on n2.
    std::size_t prev = n1;
    for(std::size_t v = n1 + 1; v < n2; ++v)
    {
      const V3 p = b.position(v);
      prev = b.vertex(V3{-p.x, p.y, p.z}, 0.5, prev);
    }
    boost::add_edge(prev, n2, b.f.graph);
    b.straight(n2, V3{0, 0, 11}, 0.5);
    auto t = topology_of(b.f);
    REQUIRE(t.cycle_rank() == 1);
    REQUIRE(t.links.size() == 4);
    const auto rep = thin_as_paper(t);
    CHECK(t.cycle_rank() == 1);
    CHECK(t.trees.size() == 1);
    CHECK(t.links.size() == 4);
    CHECK(rep.merged_nodes + rep.removed_leaf_branches + rep.dissolved_nodes == 0);
    // Each of the four links at a junction (r = 0.5, spacing ~0.5) loses its sample at distance ~0.5 there.
    CHECK(rep.removed_near_nodes >= 6);
    CHECK(rep.samples_before - rep.samples_after == rep.removed_total());
    std::string what;
    CHECK(guarantee_violations(t, 1.0, what) == 0);
    INFO(what);
  }
  SECTION("a ring closing on its junction (self-loop link)")
  {
    // A ring of radius 4 (tube r = 0.5) with a tail: one link from the junction to itself.
    fixtures::detail::Builder<Epick> b("ring");
    const std::size_t r = b.root(V3{0, 0, -6}, 0.5);
    const std::size_t n = b.straight(r, V3{0, 0, -4}, 0.5);
    std::size_t prev = n;
    const int m = 50;
    for(int i = 1; i < m; ++i)
    {
      const double th = 2 * fixtures::detail::pi * i / m;
      prev = b.vertex(V3{4 * std::sin(th), 0, -4 * std::cos(th)}, 0.5, prev);
    }
    boost::add_edge(prev, n, b.f.graph);
    auto t = topology_of(b.f);
    REQUIRE(t.cycle_rank() == 1);
    const std::size_t before = t.number_of_samples();
    const auto rep = thin_as_paper(t);
    CHECK(t.cycle_rank() == 1);
    CHECK(t.trees.size() == 1);
    CHECK(rep.samples_before == before);
    CHECK(rep.merged_nodes + rep.removed_leaf_branches == 0);
    // The junction has degree 3 (the loop counts twice): the loop's first and last samples
    // (~0.50 from it) and the tail's last two (spacing 0.25: 0.25 and 0.5 <= 0.525) go.
    CHECK(rep.removed_near_nodes == 4);
    CHECK(rep.samples_before - rep.samples_after == rep.removed_total());
    std::string what;
    CHECK(guarantee_violations(t, 1.0, what) == 0);
  }
}

// ---------------------------------------------------------------------------------------------
// Thinning: invariants on the whole suite

TEST_CASE("the guarantee check fails on unthinned input", "[thinning]")
{
  // Sampled every 0.5 r from the node centre, every furcation fixture has disks inside its spheres.
  for(const std::string name : {"y_symmetric", "furcation8", "child_inside_sphere", "soma10", "ds1"})
  {
    INFO("fixture " << name);
    std::string what;
    CHECK(guarantee_violations(topology_of(fixtures::make<Epick>(name)), 1.0, what) > 0);
    CHECK_FALSE(what.empty());
  }
}

TEST_CASE("thinning every fixture keeps the guarantees", "[thinning]")
{
  for(double factor : {1.0, 1.5, 2.5})
    for(const std::string& name : fixtures::names())
    {
      INFO("fixture " << name << ", influence factor " << factor);
      CGAL_tubes::Thinning_parameters p = paper_thinning();
      p.influence_factor = factor;
      check_thinning(fixtures::make<Epick>(name), p);
    }
}

TEST_CASE("thinning random trees (seeds 1..200) keeps the guarantees and the trees", "[thinning]")
{
  std::size_t removed = 0;
  for(unsigned seed = 1; seed <= 200; ++seed)
  {
    INFO("seed " << seed);
    const auto f = fixtures::random_tree<Epick>(seed);
    check_thinning(f, paper_thinning());
    auto t = topology_of(f);
    removed += thin_as_paper(t).removed_near_nodes;
  }
  CHECK(removed > 0);
}

TEST_CASE("high-order furcations keep their order; every child starts outside the sphere", "[thinning]")
{
  for(std::size_t k : {3, 4, 6, 8, 12, 16})
  {
    const auto f = fixtures::make<Epick>("furcation" + std::to_string(k));
    auto t = topology_of(f);
    const auto rep = thin_as_paper(t);
    INFO("furcation " << k);
    CHECK(furcation_orders(t) == std::vector<std::size_t>{k});
    CHECK(rep.removed_near_nodes >= 2 * k); // children spaced 0.5 r_c start in a unit sphere
  }
  auto soma = topology_of(fixtures::make<Epick>("soma10"));
  CGAL_tubes::Thinning_parameters p = paper_thinning();
  p.safety_margin = 0.02;
  const auto rep = CGAL_tubes::thin_centerline(soma, params::thinning_parameters(p));
  // Each neurite (r = 0.5, spacing 0.25, 48 intervals) loses the samples within 5 x 1.02 of the
  // centre: distances 0.25 .. 5.0 = 20 samples.
  CHECK(rep.removed_near_nodes == 200);
  CHECK(furcation_orders(soma) == std::vector<std::size_t>{10});
}

TEST_CASE("both kernels give the same report; the report prints as JSON", "[thinning]")
{
  for(const std::string name : {"ds1", "close_furcations", "helix", "random_3"})
  {
    auto a = topology_of(fixtures::make<Epick>(name));
    auto b = topology_of(fixtures::make<SC>(name));
    const auto ra = thin_as_paper(a), rb = thin_as_paper(b);
    std::ostringstream ja, jb;
    ra.write_json(ja);
    rb.write_json(jb, 2);
    CHECK(ra.samples_after == rb.samples_after);
    CHECK(ra.removed_near_nodes == rb.removed_near_nodes);
    CHECK(ra.removed_in_branches == rb.removed_in_branches);
    CHECK(ja.str().find("\"removed_near_nodes\": " + std::to_string(ra.removed_near_nodes) + ",") != std::string::npos);
    CHECK(jb.str().find("\n  }") != std::string::npos);
  }
  // Disabling restructuring leaves the graph's nodes alone.
  auto t = topology_of(fixtures::make<Epick>("child_inside_sphere"));
  CGAL_tubes::Thinning_parameters p = paper_thinning();
  p.restructure = false;
  const auto r = CGAL_tubes::thin_centerline(t, params::thinning_parameters(p));
  CHECK(r.removed_leaves == 0);
  CHECK(t.links.size() == 4);
}

TEST_CASE("min_spacing_factor thins a densely sampled straight tube", "[thinning]")
{
  std::vector<V3> pts;
  for(int i = 0; i <= 40; ++i) pts.push_back(V3{0, 0, 0.25 * i});
  auto t = topology_of(polyline(pts, 1.0));
  CGAL_tubes::Thinning_parameters p = paper_thinning();
  p.min_spacing_factor = 0.9; // keep every 4th sample (spacing 1.0 >= 0.9)
  const auto rep = CGAL_tubes::thin_centerline(t, params::thinning_parameters(p));
  // Of the 39 intermediate samples (z = 0.25 .. 9.75) those at z = 1, 2, ..., 9 are kept.
  CHECK(t.links[0].samples.size() == 9);
  CHECK(rep.removed_in_branches == 30);
}

TEST_CASE("the default thinning is the pipeline's: one radius of spacing, close furcations merged", "[thinning]")
{
  std::vector<V3> pts;
  for(int i = 0; i <= 40; ++i) pts.push_back(V3{0, 0, 0.25 * i});
  auto a = topology_of(polyline(pts, 1.0));
  auto b = a;
  const auto ra = CGAL_tubes::thin_centerline(a);
  CGAL_tubes::Thinning_parameters p = paper_thinning();
  p.min_spacing_factor = 1.0;
  p.merge_close_furcations = 1.1;
  const auto rb = CGAL_tubes::thin_centerline(b, params::thinning_parameters(p));
  CHECK(ra.samples_after == rb.samples_after);
  CHECK(ra.removed_in_branches == rb.removed_in_branches);
  CHECK(ra.removed_in_branches > 0); // samples 0.25 r apart: three of every four go
}

namespace {
/// How far the input ball of vertex `v` sticks out of the thinned round cones, in its radius
/// (<= 0: one cone covers it). Computed from the cones themselves, not from the thinner's rule.
double excess_over_thinned(const CGAL_tubes::Centerline_input<Epick>& in, std::size_t v, const Topo& thinned)
{
  const auto& s = in.graph[v];
  const double r = s.radius;
  const CGAL_tubes::internal::Vec3d c{s.point.x(), s.point.y(), s.point.z()};
  double best = std::numeric_limits<double>::infinity();
  for(const auto& cone : CGAL_tubes::internal::topology_round_cones(thinned, std::size_t(-1)))
    best = std::min(best, cone.signed_distance(c) + r);
  return best / r;
}
} // namespace

// Furcation case 3 of the benchmark (data/furcation_case3.swc; doc/manual.md section 13): thinning
// drops the inner child and a tiny leaf and dissolves both furcations, so the trunk runs on into
// the thin child across a 125-degree bend, and the child into the other tiny leaf. The link rules
// alone dropped the child's dissolved furcation, whose ball then stuck out of the cone between its
// neighbours by half its radius; the coverage rule keeps it, so every input ball is covered.
TEST_CASE("furcation case 3: after thinning every input ball lies in the thinned cones", "[thinning][coverage]")
{
  const auto in = CGAL_tubes::IO::read_SWC<Epick>(std::string(CGAL_TUBES_SOURCE_DIR) + "/data/furcation_case3.swc");
  REQUIRE(boost::num_vertices(in.graph) == 97);
  auto thin = [&](double tolerance, CGAL_tubes::Thinning_report& report) {
    Topo t = CGAL_tubes::make_centerline_topology(in.graph, CGAL_tubes::centerline_point_map(in.graph),
                                                  CGAL_tubes::centerline_radius_map(in.graph), in.roots);
    CGAL_tubes::Thinning_parameters p;
    p.coverage_tolerance = tolerance;
    report = CGAL_tubes::thin_centerline(t, params::thinning_parameters(p));
    return t;
  };
  const double tolerance = CGAL_tubes::Thinning_parameters().coverage_tolerance;
  CGAL_tubes::Thinning_report without, with;
  const Topo lost = thin(-1, without), kept = thin(tolerance, with);
  for(const auto* r : {&without, &with})
  {
    CHECK(r->removed_leaf_branches == 2);
    CHECK(r->dissolved_nodes == 2);
    CHECK(r->samples_before - r->samples_after == r->removed_total());
  }
  REQUIRE(lost.links.size() == 1);
  REQUIRE(kept.links.size() == 1);
  CHECK(without.kept_for_coverage == 0);
  CHECK(with.kept_for_coverage == 1);
  CHECK(with.samples_after == without.samples_after + 1);
  const std::size_t child_furcation = 54; // SWC id 55, radius 0.087, where the child forked
  CHECK(excess_over_thinned(in, child_furcation, lost) > 0.45);
  CHECK(excess_over_thinned(in, child_furcation, kept) <= 1e-9);
  double worst = -1;
  for(std::size_t v = 0; v < boost::num_vertices(in.graph); ++v) worst = std::max(worst, excess_over_thinned(in, v, kept));
  CHECK(worst <= tolerance);
  // The trunk's end (SWC id 13, at the origin) is a kept sample either way: what lost it was
  // stage 1's corner rule (next case).
  const auto has_origin = [](const Topo& t) {
    for(const auto& s : t.chain(0))
      if(s.point == Epick::Point_3(0, 0, 0) && s.radius == 1) return true;
    return false;
  };
  CHECK(has_origin(lost));
  CHECK(has_origin(kept));
}

// Stage 1's rings (internal/ring_planes.h) on the same chain: the segment from the 125-degree
// corner at the trunk's end to the child is too short for the corner's mitre. Dropping the gentler
// corner, as before, dropped the child's stations and then the trunk's end itself; now a station
// goes only when the cone of its neighbours covers its ball.
TEST_CASE("furcation case 3: stage 1's crowded-corner rule keeps the trunk's end", "[thinning][coverage][rings]")
{
  using CGAL_tubes::internal::Station;
  const auto in = CGAL_tubes::IO::read_SWC<Epick>(std::string(CGAL_TUBES_SOURCE_DIR) + "/data/furcation_case3.swc");
  Topo t = CGAL_tubes::make_centerline_topology(in.graph, CGAL_tubes::centerline_point_map(in.graph),
                                                CGAL_tubes::centerline_radius_map(in.graph), in.roots);
  CGAL_tubes::thin_centerline(t);
  REQUIRE(t.links.size() == 1);
  std::vector<Station> st;
  for(const auto& s : t.chain(0))
  {
    Station x;
    x.c = {s.point.x(), s.point.y(), s.point.z()};
    x.r = s.radius;
    x.n = {s.normal.x(), s.normal.y(), s.normal.z()};
    x.chain_index = st.size();
    st.push_back(x);
  }
  const std::vector<Station> before = st;
  auto turns = CGAL_tubes::internal::measure_turns(st);
  CGAL_tubes::internal::drop_crowded_corners(st, turns);
  CHECK(st.size() < before.size()); // corners were crowded: some stations went
  bool origin = false;
  for(const Station& x : st) origin = origin || (x.c == CGAL_tubes::internal::Vec3d{0, 0, 0} && x.r == 1);
  CHECK(origin);
  // Every station that went lies in the cones of those that stayed, within a quarter radius.
  for(const Station& x : before)
  {
    double best = std::numeric_limits<double>::infinity();
    for(std::size_t k = 0; k + 1 < st.size(); ++k)
    {
      CGAL_tubes::internal::Round_cone cone;
      cone.set(st[k].c, st[k].r, st[k + 1].c, st[k + 1].r);
      best = std::min(best, cone.signed_distance(x.c) + x.r);
    }
    CHECK(best <= CGAL_tubes::internal::corner_drop_coverage * x.r);
  }
}

// ------------------------------------------------------------------------------------------------
// Deep trees: nothing on the path from the reader through stage 0 recurses (a recursion per
// sample overflows the 8 MB stack at about 10^5 levels).

namespace {
/// The SWC text of a chain of `n` samples 0.5 apart (radius 1) along a slow helix, children first.
std::string deep_chain_swc(int n)
{
  std::string s;
  s.reserve(std::size_t(n) * 40);
  char line[96];
  for(int i = n; i >= 1; --i)
  {
    std::snprintf(line, sizeof line, "%d 3 %.4f %.4f %.1f 1 %d\n", i, 5 * std::cos(i * 1e-4), 5 * std::sin(i * 1e-4),
                  0.5 * i, i > 1 ? i - 1 : -1);
    s += line;
  }
  return s;
}
/// A path of `n` nodes 4 apart, each with a two-sample side branch turning by the golden angle.
std::string deep_path_swc(int n)
{
  std::string s = "1 3 0 0 0 1 -1\n";
  char line[96];
  int id = 2, previous = 1;
  for(int k = 1; k < n; ++k)
  {
    const double z = 4.0 * k, a = 2.399963 * k;
    const int node = id++;
    std::snprintf(line, sizeof line, "%d 3 0 0 %.1f 1 %d\n", node, z, previous);
    s += line;
    std::snprintf(line, sizeof line, "%d 3 %.4f %.4f %.1f 0.5 %d\n", id, 2.5 * std::cos(a), 2.5 * std::sin(a), z + 0.5, node);
    s += line;
    ++id;
    std::snprintf(line, sizeof line, "%d 3 %.4f %.4f %.1f 0.5 %d\n", id, 4.5 * std::cos(a), 4.5 * std::sin(a), z + 1, id - 1);
    s += line;
    ++id;
    previous = node;
  }
  return s;
}
} // namespace

TEST_CASE("a 10^6-sample chain: reader, topology and thinning without recursion", "[thinning][deep]")
{
  std::istringstream in(deep_chain_swc(1000000));
  const auto input = CGAL_tubes::IO::read_SWC<Epick>(in, "chain.swc");
  REQUIRE(num_vertices(input.graph) == 1000000);
  Topo t = CGAL_tubes::make_centerline_topology(input.graph, CGAL_tubes::centerline_point_map(input.graph),
                                                CGAL_tubes::centerline_radius_map(input.graph), input.roots);
  CHECK(t.nodes.size() == 2);
  CHECK(t.links.size() == 1);
  CHECK(t.number_of_samples() == 1000000);
  const CGAL_tubes::Thinning_report r = CGAL_tubes::thin_centerline(t);
  CHECK(t.links.size() == 1);
  // Spacing 0.5, radius 1: thinning keeps about one sample per radius (the manual, section 3).
  CHECK(t.number_of_samples() < 600000);
  CHECK(t.number_of_samples() > 200000);
  CHECK(r.samples_after == t.number_of_samples());
}

TEST_CASE("a 10^5-deep path with a side branch at every node: reader, topology and thinning", "[thinning][deep]")
{
  const int n = 100000;
  std::istringstream in(deep_path_swc(n));
  const auto input = CGAL_tubes::IO::read_SWC<Epick>(in, "path.swc");
  REQUIRE(num_vertices(input.graph) == std::size_t(3 * n - 2));
  Topo t = CGAL_tubes::make_centerline_topology(input.graph, CGAL_tubes::centerline_point_map(input.graph),
                                                CGAL_tubes::centerline_radius_map(input.graph), input.roots);
  REQUIRE(t.trees.size() == 1);
  // Nodes: the root, n - 2 furcations, n - 1 branch ends (the last path sample has degree 2).
  CHECK(t.nodes.size() == std::size_t(2 * n - 2));
  CHECK(t.links.size() == std::size_t(2 * n - 3));
  std::size_t furcations = 0;
  for(std::size_t v = 0; v < t.nodes.size(); ++v) furcations += t.number_of_children(v) == 2;
  CHECK(furcations == std::size_t(n - 2));
  CGAL_tubes::thin_centerline(t);
  CHECK(t.trees.size() == 1);
  CHECK(t.links.size() <= std::size_t(2 * n - 3));
}
