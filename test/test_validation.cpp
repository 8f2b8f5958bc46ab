// Copyright (c) 2026 CGAL_tubes developers.
// SPDX-License-Identifier: GPL-3.0-or-later
// Tests of the ideal surface, the triangulation, the validation report and the accuracy metrics
// (DESIGN sections 6 and 7).

#include <CGAL_tubes/Ideal_tube_surface.h>
#include <CGAL_tubes/Centerline_graph.h>
#include <CGAL_tubes/Centerline_topology.h>
#include <CGAL_tubes/parameters.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Simple_cartesian.h>

#include <catch2/catch.hpp>

#include <chrono>
#include <cmath>
#include <random>
#include <type_traits>
#include <utility>
#include <vector>

using Epick = CGAL::Exact_predicates_inexact_constructions_kernel;
using SC = CGAL::Simple_cartesian<double>;
namespace params = CGAL_tubes::parameters;

namespace {

// A centerline graph from polylines of (point, radius); each polyline shares no vertex with others
// unless given the same index through `shared`.
template <typename K>
struct Polyline_builder
{
  CGAL_tubes::Centerline_graph<K> g;
  std::size_t add(double x, double y, double z, double r)
  {
    CGAL_tubes::Centerline_sample<K> s;
    s.point = typename K::Point_3(x, y, z);
    s.radius = r;
    return add_vertex(s, g);
  }
  void edge(std::size_t a, std::size_t b) { add_edge(a, b, g); }
  CGAL_tubes::Centerline_topology<K> topology() const
  {
    return CGAL_tubes::make_centerline_topology(g, CGAL_tubes::centerline_point_map(g),
                                                CGAL_tubes::centerline_radius_map(g));
  }
};

// One round cone between two spheres, as a centerline of one link.
template <typename K>
CGAL_tubes::Centerline_topology<K> one_cone(double ax, double ay, double az, double ra, double bx, double by,
                                            double bz, double rb)
{
  Polyline_builder<K> b;
  const auto i = b.add(ax, ay, az, ra), j = b.add(bx, by, bz, rb);
  b.edge(i, j);
  return b.topology();
}

// Reference: the round cone is the union of the balls lerped between its end balls, and its signed
// distance is min_t |p - c(t)| - r(t) everywhere (inside too: every interior point's nearest
// boundary point is on the ball that is tangent there). The function is convex in t.
double brute_cone_sd(const std::array<double, 3>& p, const std::array<double, 3>& a, double ra,
                     const std::array<double, 3>& b, double rb)
{
  auto f = [&](double t) {
    double d2 = 0;
    for(int k = 0; k < 3; ++k) { const double c = a[k] + t * (b[k] - a[k]) - p[k]; d2 += c * c; }
    return std::sqrt(d2) - (ra + t * (rb - ra));
  };
  double lo = 0, hi = 1;
  for(int it = 0; it < 100; ++it)
  {
    const double m1 = lo + (hi - lo) / 3, m2 = hi - (hi - lo) / 3;
    if(f(m1) < f(m2)) hi = m2; else lo = m1;
  }
  return std::min({f(0), f(1), f(0.5 * (lo + hi))});
}

template <typename P>
double dist(const P& p, const P& q) { return std::sqrt(CGAL::to_double(CGAL::squared_distance(p, q))); }

} // namespace

// ---------------------------------------------------------------------------------------------
// Ideal surface

TEMPLATE_TEST_CASE("round cone signed distance: hand-computed values", "[ideal]", Epick, SC)
{
  using K = TestType;
  using P = typename K::Point_3;
  SECTION("cylinder of radius 1 from (0,0,0) to (10,0,0)")
  {
    const CGAL_tubes::Ideal_tube_surface<K> s(one_cone<K>(0, 0, 0, 1, 10, 0, 0, 1));
    REQUIRE(s.number_of_cones() == 1);
    auto q = s.query(P(5, 0, 0)); // on the axis
    CHECK(q.signed_distance == Approx(-1));
    CHECK(dist(q.closest, P(5, 0, 0)) == Approx(1));
    CHECK(CGAL::to_double(q.closest.x()) == Approx(5));
    CHECK(q.local_radius == Approx(1));
    CHECK(q.link == 0);
    CHECK(q.segment == 0);
    q = s.query(P(5, 2, 0)); // outside the side
    CHECK(q.signed_distance == Approx(1));
    CHECK(dist(q.closest, P(5, 1, 0)) == Approx(0).margin(1e-12));
    CHECK(s.query(P(3, 0, 1)).signed_distance == Approx(0).margin(1e-12)); // on the surface
    CHECK(s.query(P(7, 0.3, 0.4)).signed_distance == Approx(-0.5));
    q = s.query(P(-2, 0, 0)); // beyond the cap at a
    CHECK(q.signed_distance == Approx(1));
    CHECK(dist(q.closest, P(-1, 0, 0)) == Approx(0).margin(1e-12));
    CHECK(q.local_radius == Approx(1));
    CHECK(s.query(P(12, 0, 0)).signed_distance == Approx(1));
    CHECK(s.query(P(-1, 1, 0)).signed_distance == Approx(std::sqrt(2.) - 1)); // cap region, diagonal
    CHECK(s.query(P(10.3, 0, 0.4)).signed_distance == Approx(-0.5));         // inside the cap at b
    CHECK(s.signed_distance(P(5, 0, 3)) == Approx(2));
    const CGAL::Bbox_3 bb = s.bbox();
    CHECK(bb.xmin() == Approx(-1));
    CHECK(bb.xmax() == Approx(11));
    CHECK(bb.ymin() == Approx(-1));
    CHECK(bb.zmax() == Approx(1));
  }
  SECTION("tapered cone: ra = 2 at the origin, rb = 1 at (10,0,0)")
  {
    const CGAL_tubes::Ideal_tube_surface<K> s(one_cone<K>(0, 0, 0, 2, 10, 0, 0, 1));
    const double sn = 0.1, cs = std::sqrt(0.99);
    // Side region: distance to the tangent line through (ra sn, ra cs) with normal (sn, cs).
    auto q = s.query(P(5, 5, 0));
    CHECK(q.signed_distance == Approx((5 - 2 * sn) * sn + (5 - 2 * cs) * cs));
    CHECK(q.local_radius == Approx(1.5)); // axis projection at x = 5
    CHECK(dist(q.closest, P(5, 5, 0)) == Approx(CGAL::to_double(q.signed_distance)));
    CHECK(s.query(P(5, 0, 0)).signed_distance == Approx(5 * sn - 2)); // on the axis: -(distance to the side)
    CHECK(s.query(P(-3, 0, 0)).signed_distance == Approx(1));          // cap of the big sphere
    CHECK(s.query(P(13, 0, 0)).signed_distance == Approx(2));          // cap of the small sphere
    CHECK(s.query(P(13, 0, 0)).local_radius == Approx(1));
    // Tangent point on the small sphere is on the surface.
    CHECK(s.query(P(10 + 1 * sn, 1 * cs, 0)).signed_distance == Approx(0).margin(1e-12));
    // Growing cone (ra < rb) is the mirror image.
    const CGAL_tubes::Ideal_tube_surface<K> m(one_cone<K>(10, 0, 0, 1, 0, 0, 0, 2));
    CHECK(m.query(P(5, 5, 0)).signed_distance == Approx(CGAL::to_double(q.signed_distance)));
  }
  SECTION("one sphere contains the other: the bigger sphere")
  {
    const CGAL_tubes::Ideal_tube_surface<K> s(one_cone<K>(0, 0, 0, 3, 1, 0, 0, 1));
    CHECK(s.query(P(5, 0, 0)).signed_distance == Approx(2));
    CHECK(s.query(P(0, -5, 0)).signed_distance == Approx(2));
    CHECK(s.query(P(0, 0, 0)).signed_distance == Approx(-3));
    CHECK(s.query(P(0, 0, 0)).local_radius == Approx(3));
    const CGAL_tubes::Ideal_tube_surface<K> t(one_cone<K>(0, 0, 0, 1, 0, 1, 0, 3)); // b contains a
    CHECK(t.query(P(0, 5, 0)).signed_distance == Approx(1));
    CHECK(t.query(P(0, -3, 0)).signed_distance == Approx(1));
    CHECK(t.query(P(0, -3, 0)).closest.y() == Approx(-2));
  }
  SECTION("zero-length axis and isolated node")
  {
    Polyline_builder<K> b;
    b.add(1, 2, 3, 0.5); // a node with no link: a sphere
    const auto i = b.add(0, 0, 0, 1), j = b.add(0, 0, 0, 2);
    b.edge(i, j); // coincident samples: the bigger sphere
    const CGAL_tubes::Ideal_tube_surface<K> s(b.topology());
    CHECK(s.number_of_cones() == 2);
    CHECK(s.query(P(0, 0, -5)).signed_distance == Approx(3));
    auto q = s.query(P(1, 2, 3.75));
    CHECK(q.signed_distance == Approx(0.25));
    CHECK(q.link == CGAL_tubes::Ideal_tube_surface<K>::no_link);
    CHECK(q.local_radius == Approx(0.5));
  }
  SECTION("empty")
  {
    const CGAL_tubes::Ideal_tube_surface<K> s{CGAL_tubes::Centerline_topology<K>{}};
    CHECK(s.number_of_cones() == 0);
    CHECK(std::isinf(CGAL::to_double(s.signed_distance(P(0, 0, 0)))));
    CHECK(s.sample_boundary(10, 1).empty());
  }
}

TEST_CASE("round cone signed distance matches the brute-force reference", "[ideal]")
{
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> U(-1, 1), R(0, 2);
  int checked = 0;
  for(int c = 0; c < 200; ++c)
  {
    std::array<double, 3> a{U(rng), U(rng), U(rng)}, b{U(rng) * 3, U(rng) * 3, U(rng) * 3};
    double ra = R(rng), rb = (c % 5 == 0) ? ra : R(rng); // every fifth is a cylinder
    if(c % 7 == 0) rb = 0;                                // some cones end in a point
    if(c % 11 == 0) b = a;                                // zero-length axis
    const CGAL_tubes::Ideal_tube_surface<Epick> s(one_cone<Epick>(a[0], a[1], a[2], ra, b[0], b[1], b[2], rb));
    for(int k = 0; k < 30; ++k)
    {
      const std::array<double, 3> p{U(rng) * 5, U(rng) * 5, U(rng) * 5};
      const auto q = s.query(Epick::Point_3(p[0], p[1], p[2]));
      const double ref = brute_cone_sd(p, a, ra, b, rb);
      INFO("cone " << c << " point " << k);
      REQUIRE(q.signed_distance == Approx(ref).margin(1e-9));
      // The closest point is at |sd| and on the surface.
      REQUIRE(dist(q.closest, Epick::Point_3(p[0], p[1], p[2])) == Approx(std::abs(ref)).margin(1e-9));
      REQUIRE(s.signed_distance(q.closest) == Approx(0).margin(1e-9));
      ++checked;
    }
  }
  CHECK(checked == 6000);
}

TEST_CASE("union of many cones: the hierarchy returns the exact minimum", "[ideal]")
{
  // A random forest of polylines; compare each query with the minimum over all cones, near and far.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> U(-1, 1);
  Polyline_builder<Epick> b;
  struct C { std::array<double, 3> a, b; double ra, rb; };
  std::vector<C> all;
  for(int line = 0; line < 30; ++line)
  {
    std::array<double, 3> p{U(rng) * 20, U(rng) * 20, U(rng) * 20};
    double r = 0.5 + 0.4 * U(rng);
    std::size_t prev = b.add(p[0], p[1], p[2], r);
    for(int k = 0; k < 20; ++k)
    {
      std::array<double, 3> q{p[0] + U(rng), p[1] + U(rng), p[2] + U(rng)};
      const double rq = std::max(0.05, r + 0.2 * U(rng));
      const std::size_t cur = b.add(q[0], q[1], q[2], rq);
      b.edge(prev, cur);
      all.push_back({p, q, r, rq});
      p = q; r = rq; prev = cur;
    }
  }
  const CGAL_tubes::Ideal_tube_surface<Epick> s(b.topology());
  REQUIRE(s.number_of_cones() == all.size());
  for(int k = 0; k < 300; ++k)
  {
    const double scale = (k % 4 == 0) ? 200 : 25; // some points far outside
    const std::array<double, 3> p{U(rng) * scale, U(rng) * scale, U(rng) * scale};
    double ref = std::numeric_limits<double>::infinity();
    for(const C& c : all) ref = std::min(ref, brute_cone_sd(p, c.a, c.ra, c.b, c.rb));
    REQUIRE(CGAL::to_double(s.signed_distance(Epick::Point_3(p[0], p[1], p[2]))) == Approx(ref).margin(1e-8));
  }
}

TEMPLATE_TEST_CASE("boundary samples lie on the union's boundary, uniformly", "[ideal]", Epick, SC)
{
  using K = TestType;
  SECTION("capsule: cylinder of radius 1, length 10, with hemispherical caps")
  {
    const CGAL_tubes::Ideal_tube_surface<K> s(one_cone<K>(0, 0, 0, 1, 10, 0, 0, 1));
    const auto pts = s.sample_boundary(20000, 3);
    REQUIRE(pts.size() == 20000);
    std::size_t on_side = 0;
    for(const auto& [p, r] : pts)
    {
      REQUIRE(s.signed_distance(p) == Approx(0).margin(1e-9));
      REQUIRE(r == Approx(1));
      if(p.x() >= 0 && p.x() <= 10) ++on_side;
    }
    // Area fractions: side 20 pi, caps 4 pi -> 5/6 on the side (binomial sd ~ 0.0026).
    CHECK(double(on_side) / pts.size() == Approx(5. / 6.).margin(0.012));
    // Deterministic for a seed, different for another seed.
    const auto again = s.sample_boundary(20000, 3);
    CHECK(again.front().first == pts.front().first);
    CHECK(again.back().first == pts.back().first);
    CHECK(s.sample_boundary(10, 4).front().first != pts.front().first);
  }
  SECTION("polyline with a bend: no sample is inside the union, shared caps counted once")
  {
    Polyline_builder<K> b;
    const auto i = b.add(0, 0, 0, 1), j = b.add(5, 0, 0, 1), k = b.add(5, 5, 0, 1);
    b.edge(i, j);
    b.edge(j, k);
    const auto topo = b.topology();
    const CGAL_tubes::Ideal_tube_surface<K> s(topo);
    REQUIRE(s.number_of_cones() == 2);
    const auto pts = s.sample_boundary(30000, 11);
    REQUIRE(pts.size() == 30000);
    std::size_t quarter = 0; // the outer quarter sphere at the bend: x > 5, y < 0
    for(const auto& [p, r] : pts)
    {
      REQUIRE(s.signed_distance(p) == Approx(0).margin(1e-9));
      if(p.x() > 5 && p.y() < 0) ++quarter;
    }
    // Exposed area: two side walls 2 * 10 pi, two end caps 2 * 2 pi, the outer quarter sphere pi.
    CHECK(double(quarter) / pts.size() == Approx(1. / 25.).margin(0.005));
  }
}

TEST_CASE("ideal surface query cost: 100k points against 10k cones", "[ideal]")
{
  Polyline_builder<Epick> b;
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> U(-1, 1);
  for(int line = 0; line < 100; ++line)
  {
    double x = 100 * U(rng), y = 100 * U(rng), z = 100 * U(rng);
    std::size_t prev = b.add(x, y, z, 1);
    for(int k = 0; k < 100; ++k)
    {
      x += U(rng); y += U(rng); z += U(rng);
      const std::size_t cur = b.add(x, y, z, 0.5 + 0.2 * U(rng));
      b.edge(prev, cur);
      prev = cur;
    }
  }
  const auto t0 = std::chrono::steady_clock::now();
  const auto topology = b.topology();
  const CGAL_tubes::Ideal_tube_surface<Epick> s(topology);
  // A walk that steps out and back onto the sample two steps behind is an out-and-back spike,
  // whose return leg the topology merges (one cone fewer each; seed 5 has one such return).
  CHECK(topology.merged_retraced_samples == 1);
  REQUIRE(s.number_of_cones() + topology.merged_retraced_samples == 10000);
  const auto pts = s.sample_boundary(100000, 1);
  REQUIRE(pts.size() == 100000);
  const auto t1 = std::chrono::steady_clock::now();
  double sum = 0;
  for(const auto& pr : pts)
  {
    // Perturb so the queries are off the surface, both sides.
    const auto q = s.query(Epick::Point_3(pr.first.x() + 0.1 * U(rng), pr.first.y(), pr.first.z()));
    sum += std::abs(q.signed_distance);
  }
  const auto t2 = std::chrono::steady_clock::now();
  CHECK(sum > 0);
  WARN("build + 100k boundary samples: " << std::chrono::duration<double>(t1 - t0).count()
       << " s; 100k queries: " << std::chrono::duration<double>(t2 - t1).count() << " s");
}

// ---------------------------------------------------------------------------------------------
// Triangulation and validation

#include <CGAL_tubes/triangulate_tube_mesh.h>
#include <CGAL_tubes/validation.h>
#include <CGAL_tubes/internal/self_intersection.h>

#include <CGAL/Polyhedron_3.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/boost/graph/Euler_operations.h>
#include <CGAL/boost/graph/graph_traits_Polyhedron_3.h>
#include <CGAL/Polygon_mesh_processing/orientation.h>
#include <CGAL/Polygon_mesh_processing/shape_predicates.h>

#include <map>
#include <sstream>

using SM = CGAL::Surface_mesh<Epick::Point_3>;
using PH = CGAL::Polyhedron_3<Epick>;
using SM_sc = CGAL::Surface_mesh<SC::Point_3>;
using PH_sc = CGAL::Polyhedron_3<SC>;

namespace {

template <typename Mesh>
using Point_of = typename boost::property_traits<
  typename boost::property_map<Mesh, CGAL::vertex_point_t>::type>::value_type;

// Builds meshes with BGL free functions only, so the same fixture serves every mesh type.
template <typename Mesh>
struct Mesh_builder
{
  using vertex_descriptor = typename boost::graph_traits<Mesh>::vertex_descriptor;
  Mesh& m;
  std::vector<vertex_descriptor> v;
  explicit Mesh_builder(Mesh& mesh) : m(mesh) {}
  std::size_t point(double x, double y, double z)
  {
    const vertex_descriptor w = add_vertex(m);
    put(get(CGAL::vertex_point, m), w, Point_of<Mesh>(x, y, z));
    v.push_back(w);
    return v.size() - 1;
  }
  bool face(const std::vector<std::size_t>& ids)
  {
    std::vector<vertex_descriptor> f;
    for(std::size_t i : ids) f.push_back(v[i]);
    return CGAL::Euler::add_face(f, m) != boost::graph_traits<Mesh>::null_face();
  }
};

// An n-gon prism: a closed simplex mesh of 2n vertices (bottom ring 0..n-1, top ring n..2n-1),
// n + 2 faces (top n-gon is face 0, bottom n-gon face 1, then the side quads), outward oriented.
template <typename Mesh>
void make_prism(Mesh& m, std::size_t n, double dx = 0, double radius = 1, double height = 2)
{
  Mesh_builder<Mesh> b(m);
  const std::size_t base = num_vertices(m);
  for(int level = 0; level < 2; ++level)
    for(std::size_t i = 0; i < n; ++i)
      b.point(dx + radius * std::cos(2 * CGAL_PI * i / n), radius * std::sin(2 * CGAL_PI * i / n), level * height);
  // Builder indices count from the first vertex this call added; `base` offsets nothing there.
  (void)base;
  std::vector<std::size_t> top, bottom;
  for(std::size_t i = 0; i < n; ++i) { top.push_back(n + i); bottom.push_back(n - 1 - i); }
  REQUIRE(b.face(top));
  REQUIRE(b.face(bottom));
  for(std::size_t i = 0; i < n; ++i) REQUIRE(b.face({i, (i + 1) % n, n + (i + 1) % n, n + i}));
}

// The dual of a subdivided icosahedron: a closed genus-0 simplex mesh on the unit sphere
// (subdivision 0: the dodecahedron, 20 vertices, 12 pentagons; each subdivision quadruples V).
template <typename Mesh>
void make_dual_icosphere(Mesh& m, int subdivisions)
{
  using Tri = CGAL::Surface_mesh<Epick::Point_3>;
  using P = Epick::Point_3;
  Tri t;
  const double g = (1 + std::sqrt(5.)) / 2;
  const double xyz[12][3] = {{-1, g, 0}, {1, g, 0}, {-1, -g, 0}, {1, -g, 0}, {0, -1, g}, {0, 1, g},
                             {0, -1, -g}, {0, 1, -g}, {g, 0, -1}, {g, 0, 1}, {-g, 0, -1}, {-g, 0, 1}};
  const int tris[20][3] = {{0, 11, 5}, {0, 5, 1}, {0, 1, 7}, {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
                           {11, 10, 2}, {10, 7, 6}, {7, 1, 8}, {3, 9, 4}, {3, 4, 2}, {3, 2, 6}, {3, 6, 8},
                           {3, 8, 9}, {4, 9, 5}, {2, 4, 11}, {6, 2, 10}, {8, 6, 7}, {9, 8, 1}};
  std::vector<P> pts;
  std::vector<std::array<std::size_t, 3>> faces;
  auto unit = [](double x, double y, double z) { const double l = std::sqrt(x * x + y * y + z * z); return P(x / l, y / l, z / l); };
  for(auto& p : xyz) pts.push_back(unit(p[0], p[1], p[2]));
  for(auto& f : tris) faces.push_back({std::size_t(f[0]), std::size_t(f[1]), std::size_t(f[2])});
  for(int s = 0; s < subdivisions; ++s)
  {
    std::map<std::pair<std::size_t, std::size_t>, std::size_t> mid;
    auto midpoint = [&](std::size_t a, std::size_t b) {
      const auto key = std::make_pair(std::min(a, b), std::max(a, b));
      auto it = mid.find(key);
      if(it != mid.end()) return it->second;
      pts.push_back(unit(pts[a].x() + pts[b].x(), pts[a].y() + pts[b].y(), pts[a].z() + pts[b].z()));
      return mid[key] = pts.size() - 1;
    };
    std::vector<std::array<std::size_t, 3>> next;
    for(const auto& f : faces)
    {
      const std::size_t a = midpoint(f[0], f[1]), b = midpoint(f[1], f[2]), c = midpoint(f[2], f[0]);
      next.push_back({f[0], a, c}); next.push_back({f[1], b, a}); next.push_back({f[2], c, b}); next.push_back({a, b, c});
    }
    faces.swap(next);
  }
  std::vector<Tri::Vertex_index> tv;
  for(const P& p : pts) tv.push_back(t.add_vertex(p));
  for(const auto& f : faces) REQUIRE(t.add_face(tv[f[0]], tv[f[1]], tv[f[2]]) != Tri::null_face());
  // Dual: one vertex per triangle at its centroid pushed to the sphere, one face per vertex.
  Mesh_builder<Mesh> b(m);
  for(auto f : t.faces())
  {
    double c[3] = {0, 0, 0};
    for(auto v : CGAL::vertices_around_face(t.halfedge(f), t))
    { c[0] += t.point(v).x(); c[1] += t.point(v).y(); c[2] += t.point(v).z(); }
    const P p = unit(c[0], c[1], c[2]);
    b.point(p.x(), p.y(), p.z());
  }
  for(auto v : t.vertices())
  {
    std::vector<std::size_t> ids;
    for(auto f : CGAL::faces_around_target(t.halfedge(v), t)) ids.push_back(std::size_t(f));
    // faces_around_target turns clockwise seen from outside: reverse for an outward face.
    std::reverse(ids.begin(), ids.end());
    REQUIRE(b.face(ids));
  }
}

template <typename Mesh>
void square_pyramid(Mesh& m)
{
  Mesh_builder<Mesh> b(m);
  b.point(0, 0, 0); b.point(1, 0, 0); b.point(1, 1, 0); b.point(0, 1, 0); b.point(0.5, 0.5, 1);
  REQUIRE(b.face({0, 3, 2, 1}));
  REQUIRE(b.face({0, 1, 4}));
  REQUIRE(b.face({1, 2, 4}));
  REQUIRE(b.face({2, 3, 4}));
  REQUIRE(b.face({3, 0, 4}));
}

// Expected outcome of every check, in report order.
struct Expect
{
  bool valid = true, closed = true, manifold = true, degree = true, components = true, euler = true,
       self_intersection = true, orientation = true, degenerate = true;
};
void check_outcome(const CGAL_tubes::Tube_mesh_validation& r, const Expect& e)
{
  INFO(r.summary());
  CHECK(r.valid_polygon_mesh.passed == e.valid);
  CHECK(r.closed.passed == e.closed);
  CHECK(r.manifold.passed == e.manifold);
  CHECK(r.vertex_degree.passed == e.degree);
  CHECK(r.connected_components.passed == e.components);
  CHECK(r.euler.passed == e.euler);
  CHECK(r.self_intersection.passed == e.self_intersection);
  CHECK(r.orientation.passed == e.orientation);
  CHECK(r.degenerate_faces.passed == e.degenerate);
  CHECK(r.valid() == (e.valid && e.closed && e.manifold && e.degree && e.components && e.euler &&
                      e.self_intersection && e.orientation && e.degenerate));
}

} // namespace

TEMPLATE_TEST_CASE("triangulation keeps the vertices and gives k - 2 triangles per k-gon", "[triangulate]",
                   SM, PH, SM_sc, PH_sc)
{
  using Mesh = TestType;
  SECTION("octagonal prism")
  {
    Mesh m;
    make_prism(m, 8);
    REQUIRE(num_vertices(m) == 16);
    SM out;
    std::vector<std::size_t> t2p;
    REQUIRE(CGAL_tubes::triangulate_tube_mesh(m, out, params::triangle_to_polygon(&t2p)));
    CHECK(num_vertices(out) == 16);
    CHECK(num_faces(out) == 28); // 2V - 4
    CHECK(num_edges(out) == 42);
    REQUIRE(t2p.size() == 28);
    std::vector<std::size_t> per_polygon(10, 0);
    for(std::size_t p : t2p) ++per_polygon[p];
    CHECK(per_polygon[0] == 6); // top octagon
    CHECK(per_polygon[1] == 6);
    for(std::size_t i = 2; i < 10; ++i) CHECK(per_polygon[i] == 2);
    // Same vertex order.
    std::size_t i = 0;
    auto vpm = get(CGAL::vertex_point, m);
    std::vector<Point_of<Mesh>> in_pts;
    for(auto v : vertices(m)) in_pts.push_back(get(vpm, v));
    for(auto v : vertices(out))
    {
      CHECK(CGAL::to_double(out.point(v).x()) == CGAL::to_double(in_pts[i].x()));
      CHECK(CGAL::to_double(out.point(v).z()) == CGAL::to_double(in_pts[i].z()));
      ++i;
    }
    CHECK(CGAL::is_closed(out));
    CHECK(CGAL::Polygon_mesh_processing::is_outward_oriented(out));
  }
  SECTION("a straight vertex: the triangulation avoids the degenerate ear")
  {
    Mesh m;
    make_prism(m, 8);
    // Put top vertex 9 on the segment of its neighbours 8 and 10: the top octagon has a 180-degree corner.
    auto vpm = get(CGAL::vertex_point, m);
    std::vector<typename boost::graph_traits<Mesh>::vertex_descriptor> vs(vertices(m).begin(), vertices(m).end());
    const auto a = get(vpm, vs[8]), c = get(vpm, vs[10]);
    put(vpm, vs[9], CGAL::midpoint(a, c));
    SM out;
    REQUIRE(CGAL_tubes::triangulate_tube_mesh(m, out));
    CHECK(num_faces(out) == 28);
    for(auto f : faces(out)) CHECK_FALSE(CGAL::Polygon_mesh_processing::is_degenerate_triangle_face(f, out));
  }
  SECTION("dual icosphere: 2V - 4 triangles")
  {
    Mesh m;
    make_dual_icosphere(m, 2);
    REQUIRE(num_vertices(m) == 320);
    Mesh out; // the same type as output too
    std::vector<std::size_t> t2p;
    REQUIRE(CGAL_tubes::triangulate_tube_mesh(m, out, params::triangle_to_polygon(&t2p)));
    CHECK(num_faces(out) == 2 * 320 - 4);
    CHECK(t2p.size() == 636);
    CHECK(CGAL::is_closed(out));
  }
}

TEST_CASE("triangulation of non-planar and non-convex polygons", "[triangulate]")
{
  // A hexagon twisted out of plane and a non-convex (L-shaped) hexagon, as open one-face meshes.
  SM m;
  Mesh_builder<SM> b(m);
  b.point(0, 0, 0); b.point(2, 0, 0.3); b.point(2, 1, -0.3); b.point(1, 1, 0.3); b.point(1, 2, -0.3); b.point(0, 2, 0.3);
  REQUIRE(b.face({0, 1, 2, 3, 4, 5}));
  SM out;
  REQUIRE(CGAL_tubes::triangulate_tube_mesh(m, out));
  REQUIRE(num_faces(out) == 4);
  // A diagonal leaving the L (e.g. 1-4 passes outside the reflex corner 3) would give a triangle
  // facing -z; every triangle's normal must agree with the polygon's (+z).
  for(auto f : faces(out))
  {
    const auto n = CGAL::Polygon_mesh_processing::compute_face_normal(f, out);
    CHECK(n.z() > 0);
  }
}

namespace {
// A V-shaped valley z = |x - y|: the deviation of a point is its height above or below it.
struct Valley_deviation
{
  static constexpr bool active = true;
  static double at(const std::array<double, 3>& p) { return std::abs(p[2] - std::abs(p[0] - p[1])); }
  double edge(const std::array<double, 3>& a, const std::array<double, 3>& b) const
  {
    return std::max({at(lerp(a, b, 0.25)), at(lerp(a, b, 0.5)), at(lerp(a, b, 0.75))});
  }
  double interior(const std::array<double, 3>& a, const std::array<double, 3>& b, const std::array<double, 3>& c) const
  {
    const auto g = lerp(lerp(a, b, 0.5), c, 1. / 3);
    return at(g);
  }
  static std::array<double, 3> lerp(const std::array<double, 3>& a, const std::array<double, 3>& b, double t)
  {
    return {a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1]), a[2] + t * (b[2] - a[2])};
  }
  // Unknown: flips are judged against the face's Newell normal.
  std::array<double, 3> normal(const std::array<double, 3>&) const { return {0, 0, 0}; }
};

// A deviation that hides its surface's normal.
template <typename Deviation>
struct Without_normal
{
  const Deviation* d;
  static constexpr bool active = true;
  double edge(const std::array<double, 3>& a, const std::array<double, 3>& b) const { return d->edge(a, b); }
  double interior(const std::array<double, 3>& a, const std::array<double, 3>& b, const std::array<double, 3>& c) const
  {
    return d->interior(a, b, c);
  }
  std::array<double, 3> normal(const std::array<double, 3>&) const { return {0, 0, 0}; }
};
} // namespace

TEST_CASE("triangulation near a surface: the diagonal along the crease, never a thinner minimum", "[triangulate]")
{
  // A quad over the valley z = |x - y| whose corners 0 and 2 lie in its bottom: the diagonal 0-2
  // lies in the surface, the diagonal 1-3 bridges the valley 0.5 high. Shape alone prefers 1-3
  // (smallest angles 50.8 vs 41.2 degrees). A separate thin triangle (about 11 degrees) sets the
  // mesh's minimum, which the near-surface triangulation may not go below.
  SM m;
  Mesh_builder<SM> b(m);
  b.point(0, 0, 0); b.point(1, 0, 0.5); b.point(1.2, 1.2, 0); b.point(0, 1, 0.5);
  b.point(5, 0, 0); b.point(7, 0, 0); b.point(5, 0.4, 0);
  REQUIRE(b.face({0, 1, 2, 3}));
  REQUIRE(b.face({4, 5, 6}));
  auto has_edge = [](const SM& t, unsigned i, unsigned j) {
    return halfedge(SM::Vertex_index(i), SM::Vertex_index(j), t).second;
  };
  auto min_angle = [](const SM& t) { return CGAL_tubes::validate_tube_mesh(t, 2).min_triangle_angle; };
  SM shape, near;
  std::vector<std::size_t> t2p_shape, t2p_near;
  REQUIRE(CGAL_tubes::triangulate_tube_mesh(m, shape, params::triangle_to_polygon(&t2p_shape)));
  REQUIRE(CGAL_tubes::triangulate_tube_mesh(m, near, params::triangle_deviation(Valley_deviation()).triangle_to_polygon(&t2p_near)));
  CHECK(has_edge(shape, 1, 3));
  CHECK_FALSE(has_edge(shape, 0, 2));
  CHECK(has_edge(near, 0, 2));
  CHECK_FALSE(has_edge(near, 1, 3));
  CHECK(num_faces(near) == 3);
  CHECK(t2p_near == t2p_shape);
  CHECK(min_angle(near) == Approx(min_angle(shape)));
  // The validation judges the triangles the deviation chooses (same counts, same minimum here).
  const auto v = CGAL_tubes::validate_tube_mesh(m, 2, params::triangle_deviation(Valley_deviation()));
  CHECK(v.triangulation_faces == 3);
  CHECK(v.min_triangle_angle == Approx(min_angle(shape)));

  // Without the thin triangle, the quad's own shape-only minimum is the floor: 0-2 would be
  // thinner, so the shape-only diagonal stays.
  SM alone, alone_near;
  Mesh_builder<SM> c(alone);
  c.point(0, 0, 0); c.point(1, 0, 0.5); c.point(1.2, 1.2, 0); c.point(0, 1, 0.5);
  REQUIRE(c.face({0, 1, 2, 3}));
  REQUIRE(CGAL_tubes::triangulate_tube_mesh(alone, alone_near, params::triangle_deviation(Valley_deviation())));
  CHECK(has_edge(alone_near, 1, 3));
}

TEST_CASE("triangulation near a surface: flips judged against the surface's normal", "[triangulate][ideal]")
{
  // A 9-gon on the unit cylinder around z that wraps 250 degrees: two rows at angles 100, 30, -40,
  // -100 (z = 1 and z = 0) and a tip at 150 degrees, z = 0.5 (as a face wraps around a crease
  // corner between two branches). Against the face's Newell normal (about angle 0) the ear at the
  // tip is flipped, so a Newell-judged triangulation cuts across the tube instead (0.50 radii off);
  // against the surface's normal it lies flat, and the strip of 70-degree chords is left (sag
  // 1 - cos 35 = 0.18).
  const CGAL_tubes::Ideal_tube_surface<Epick> s(one_cone<Epick>(0, 0, -10, 1, 0, 0, 10, 1));
  const CGAL_tubes::Ideal_surface_triangle_deviation<Epick> d(s);
  SM m;
  Mesh_builder<SM> b(m);
  auto at = [&](double deg, double z) { b.point(std::cos(deg * CGAL_PI / 180), std::sin(deg * CGAL_PI / 180), z); };
  for(double a : {100, 30, -40, -100}) at(a, 1);
  for(double a : {-100, -40, 30, 100}) at(a, 0);
  at(150, 0.5);
  REQUIRE(b.face({0, 1, 2, 3, 4, 5, 6, 7, 8}));
  auto worst = [&](const SM& t, double& outward) {
    double w = 0;
    outward = 1;
    for(auto f : faces(t))
    {
      std::vector<std::array<double, 3>> p;
      for(auto v : vertices_around_face(halfedge(f, t), t)) p.push_back({t.point(v).x(), t.point(v).y(), t.point(v).z()});
      w = std::max({w, d.edge(p[0], p[1]), d.edge(p[1], p[2]), d.edge(p[2], p[0]), d.interior(p[0], p[1], p[2])});
      const auto n = CGAL::Polygon_mesh_processing::compute_face_normal(f, t);
      const auto c = CGAL::centroid(t.point(target(halfedge(f, t), t)), t.point(source(halfedge(f, t), t)),
                                    t.point(target(next(halfedge(f, t), t), t)));
      outward = std::min(outward, (n.x() * c.x() + n.y() * c.y()) / std::sqrt(c.x() * c.x() + c.y() * c.y()));
    }
    return w;
  };
  SM with, without;
  REQUIRE(CGAL_tubes::triangulate_tube_mesh(m, with, params::triangle_deviation(d)));
  REQUIRE(CGAL_tubes::triangulate_tube_mesh(m, without, params::triangle_deviation(Without_normal<decltype(d)>{&d})));
  double out_with, out_without;
  CHECK(worst(with, out_with) == Approx(1 - std::cos(35 * CGAL_PI / 180)).epsilon(0.02));
  CHECK(out_with > 0.95);
  CHECK(halfedge(SM::Vertex_index(7), SM::Vertex_index(0), with).second);
  CHECK(worst(without, out_without) > 0.3);
  CHECK(out_without < 0.8);
}

namespace {
// The minimal model of TriangleDeviation (doc/Concepts/TriangleDeviation.h): the three required
// members and nothing else (no `active`, no state). The deviation of a point is its height |z|
// above the plane z = 0; the normal is unknown (flips are judged against each face's own normal).
struct Minimal_triangle_deviation
{
  double edge(const std::array<double, 3>& a, const std::array<double, 3>& b) const
  {
    return std::abs(0.5 * (a[2] + b[2]));
  }
  double interior(const std::array<double, 3>& a, const std::array<double, 3>& b, const std::array<double, 3>& c) const
  {
    return std::abs((a[2] + b[2] + c[2]) / 3);
  }
  std::array<double, 3> normal(const std::array<double, 3>&) const { return {0, 0, 0}; }
};
} // namespace

TEST_CASE("TriangleDeviation: a minimal model drives triangulate_tube_mesh and validate_tube_mesh", "[triangulate][concept]")
{
  static_assert(CGAL_tubes::internal::is_triangle_deviation<Minimal_triangle_deviation>::value,
                "the three members make a TriangleDeviation");
  static_assert(CGAL_tubes::internal::triangle_deviation_is_active<Minimal_triangle_deviation>::value,
                "a model without `active` is used");
  // A quad whose corners 0 and 2 lie in the plane z = 0 and 1, 3 above it: the diagonal 0-2 lies
  // in the plane. Shape alone prefers 1-3 (see the valley test above); the model picks 0-2.
  // A thin triangle sets the floor, so the near-plane diagonal is allowed.
  SM m;
  Mesh_builder<SM> b(m);
  b.point(0, 0, 0); b.point(1, 0, 0.5); b.point(1.2, 1.2, 0); b.point(0, 1, 0.5);
  b.point(5, 0, 0); b.point(7, 0, 0); b.point(5, 0.4, 0);
  REQUIRE(b.face({0, 1, 2, 3}));
  REQUIRE(b.face({4, 5, 6}));
  SM near;
  std::vector<std::size_t> t2p;
  REQUIRE(CGAL_tubes::triangulate_tube_mesh(m, near, params::triangle_deviation(Minimal_triangle_deviation()).triangle_to_polygon(&t2p)));
  CHECK(num_faces(near) == 3);
  CHECK(t2p == std::vector<std::size_t>{0, 0, 1});
  CHECK(halfedge(SM::Vertex_index(0), SM::Vertex_index(2), near).second);
  const auto v = CGAL_tubes::validate_tube_mesh(m, 2, params::triangle_deviation(Minimal_triangle_deviation()));
  CHECK(v.triangulation_faces == 3);
  CHECK(v.triangulation_complete);
  CHECK(v.self_intersection.passed);

  // On a closed simplex mesh, every check runs and passes with the model as with the shape-only default.
  SM prism;
  make_prism(prism, 6);
  const auto with = CGAL_tubes::validate_tube_mesh(prism, 1, params::triangle_deviation(Minimal_triangle_deviation()));
  INFO(with.summary());
  CHECK(with.valid());
  CHECK(with.triangulation_faces == CGAL_tubes::validate_tube_mesh(prism, 1).triangulation_faces);
}

TEST_CASE("the ideal surface's triangle deviation on a cylinder", "[triangulate][ideal]")
{
  // Radius 1 along x: a chord between two surface points 90 degrees apart sags 1 - cos 45 at its
  // middle, the deepest of the side's sample points (1/4 and 3/4 sag less).
  using K = CGAL::Exact_predicates_inexact_constructions_kernel;
  const CGAL_tubes::Ideal_tube_surface<K> s(one_cone<K>(-10, 0, 0, 1, 10, 0, 0, 1));
  const CGAL_tubes::Ideal_surface_triangle_deviation<K> d(s);
  const std::array<double, 3> a{0, 1, 0}, b{0, 0, 1}, c{0, -1, 0}, far_a{3, 1, 0};
  CHECK(d.edge(a, b) == Approx(1 - std::cos(CGAL_PI / 4)));
  // Along a generator the segment lies in the surface.
  CHECK(d.edge(a, far_a) == Approx(0).margin(1e-12));
  // Inside the triangle (a, b, c), the deepest of the points (1/2, 1/4, 1/4) and permutations is
  // (0, 0.25, 0.25) (and its mirror), 1 - sqrt(1/8) radii deep; (0, 0, 0.5) is only 0.5 deep.
  CHECK(d.interior(a, b, c) == Approx(1 - std::sqrt(0.125)));
  // The outward normal, outside and inside alike; unknown on the surface itself.
  using A = std::array<double, 3>;
  auto close = [](const A& u, const A& v) {
    return std::abs(u[0] - v[0]) < 1e-12 && std::abs(u[1] - v[1]) < 1e-12 && std::abs(u[2] - v[2]) < 1e-12;
  };
  CHECK(close(d.normal({0, 0, 3}), A{0, 0, 1}));
  CHECK(close(d.normal({0, 0.3, -0.4}), A{0, 0.6, -0.8}));
  CHECK(close(d.normal({1, 0, 0.5}), A{0, 0, 1}));
  CHECK(close(d.normal(b), A{0, 0, 0}));
}

TEMPLATE_TEST_CASE("validation of good simplex meshes", "[validation]", SM, PH, SM_sc, PH_sc)
{
  using Mesh = TestType;
  SECTION("octagonal prism: exact counts")
  {
    Mesh m;
    make_prism(m, 8);
    const auto r = CGAL_tubes::validate_tube_mesh(m, 1);
    check_outcome(r, Expect{});
    CHECK(r.number_of_vertices == 16);
    CHECK(r.number_of_edges == 24);
    CHECK(r.number_of_faces == 10);
    CHECK(r.triangulation_vertices == 16);
    CHECK(r.triangulation_edges == 42);
    CHECK(r.triangulation_faces == 28);
    CHECK(r.triangulation_complete);
    CHECK(r.euler.euler_characteristic == 2);
    REQUIRE(r.components.size() == 1);
    CHECK(r.components[0].genus == 0);
    CHECK(r.components[0].vertices == 16);
    CHECK(r.components[0].edges == 24);
    CHECK(r.components[0].faces == 10);
    // Volume of the prism: 8 triangles of the unit octagon (area 2 sqrt 2) times height 2.
    CHECK(r.components[0].signed_volume == Approx(4 * std::sqrt(2.)));
    CHECK(r.min_triangle_angle > 0);
    CHECK(r.min_triangle_angle < 60);
    CHECK(r.failed_checks().empty());
    // Wrong expectation of the number of trees: only that check fails.
    Expect e;
    e.components = false;
    check_outcome(CGAL_tubes::validate_tube_mesh(m, 2), e);
  }
  SECTION("dual icosphere")
  {
    Mesh m;
    make_dual_icosphere(m, 1);
    const auto r = CGAL_tubes::validate_tube_mesh(m, 1);
    check_outcome(r, Expect{});
    CHECK(r.number_of_vertices == 80);
    CHECK(r.number_of_edges == 120);
    CHECK(r.number_of_faces == 42);
    CHECK(r.triangulation_faces == 156);
  }
  SECTION("two disjoint prisms are two components")
  {
    Mesh m;
    make_prism(m, 6);
    make_prism(m, 6, 5.0);
    const auto r = CGAL_tubes::validate_tube_mesh(m, 2);
    check_outcome(r, Expect{});
    CHECK(r.connected_components.found == 2);
    CHECK(r.euler.euler_characteristic == 4);
  }
}

TEMPLATE_TEST_CASE("validation of broken meshes: each check fails exactly when it should", "[validation]", SM, PH)
{
  using Mesh = TestType;
  SECTION("open: a face removed")
  {
    Mesh m;
    make_prism(m, 8);
    CGAL::Euler::remove_face(halfedge(*faces(m).begin(), m), m); // the top octagon
    const auto r = CGAL_tubes::validate_tube_mesh(m, 1);
    Expect e;
    e.closed = false;
    e.euler = false;
    e.orientation = false;
    check_outcome(r, e);
    CHECK(r.closed.border_halfedges == 8);
    CHECK(r.closed.border_cycles == 1);
    CHECK(r.number_of_faces == 9);
    CHECK(r.euler.euler_characteristic == 1);
    REQUIRE(r.components.size() == 1);
    CHECK(r.components[0].border_cycles == 1);
    CHECK(r.components[0].genus == 0);
    CHECK_FALSE(r.orientation.evaluated);
    CHECK(r.triangulation_faces == 22);
  }
  SECTION("two overlapping copies: self-intersections")
  {
    Mesh m;
    make_prism(m, 8);
    make_prism(m, 8, 0.5);
    const auto r = CGAL_tubes::validate_tube_mesh(m, 2);
    Expect e;
    e.self_intersection = false;
    check_outcome(r, e);
    CHECK(r.self_intersection.intersecting_pairs > 0);
    REQUIRE_FALSE(r.self_intersection.face_pairs.empty());
    // Every pair joins a face of the first copy (ids 0..9) to one of the second (10..19).
    for(const auto& p : r.self_intersection.face_pairs)
    {
      CHECK(p.first < 10);
      CHECK(p.second >= 10);
    }
  }
  SECTION("inverted orientation")
  {
    Mesh m;
    make_prism(m, 8);
    CGAL::Polygon_mesh_processing::reverse_face_orientations(m);
    const auto r = CGAL_tubes::validate_tube_mesh(m, 1);
    Expect e;
    e.orientation = false;
    check_outcome(r, e);
    CHECK(r.orientation.inward_components == std::vector<std::size_t>{0});
    CHECK(r.components[0].signed_volume == Approx(-4 * std::sqrt(2.)));
  }
  SECTION("one of two components inverted")
  {
    Mesh m;
    make_prism(m, 6);
    Mesh other;
    make_prism(other, 6, 5.0);
    CGAL::Polygon_mesh_processing::reverse_face_orientations(other);
    CGAL::copy_face_graph(other, m);
    const auto r = CGAL_tubes::validate_tube_mesh(m, 2);
    Expect e;
    e.orientation = false;
    check_outcome(r, e);
    REQUIRE(r.orientation.inward_components.size() == 1);
    CHECK(r.components[r.orientation.inward_components[0]].signed_volume < 0);
  }
  SECTION("a vertex of degree 4")
  {
    Mesh m;
    square_pyramid(m);
    const auto r = CGAL_tubes::validate_tube_mesh(m, 1);
    Expect e;
    e.degree = false;
    check_outcome(r, e);
    CHECK(r.vertex_degree.wrong_degree_vertices == 1);
    CHECK(r.vertex_degree.vertex_ids == std::vector<std::size_t>{4});
    CHECK(r.vertex_degree.degrees == std::vector<std::size_t>{4});
    CHECK(r.triangulation_faces == 6);
  }
  SECTION("coincident vertices: degenerate triangles")
  {
    Mesh m;
    make_prism(m, 8);
    auto vpm = get(CGAL::vertex_point, m);
    std::vector<typename boost::graph_traits<Mesh>::vertex_descriptor> vs(vertices(m).begin(), vertices(m).end());
    put(vpm, vs[9], get(vpm, vs[8])); // top vertices 8 and 9 at the same place
    const auto r = CGAL_tubes::validate_tube_mesh(m, 1);
    Expect e;
    e.degenerate = false;
    e.self_intersection = false; // CGAL reports a degenerate triangle as intersecting itself
    check_outcome(r, e);
    CHECK(r.degenerate_faces.degenerate_triangles == 2);
    CHECK(r.degenerate_faces.degenerate_polygons == 0);
    // The top octagon (face 0) and the side quad on edge 8-9 (face 2 + 0).
    CHECK(r.degenerate_faces.polygon_ids == std::vector<std::size_t>{0, 2});
    CHECK(r.min_triangle_angle == 0);
  }
  SECTION("a zero-area polygon")
  {
    // A flat tetrahedron: face 0 has three collinear vertices.
    Mesh m;
    Mesh_builder<Mesh> b(m);
    b.point(0, 0, 0); b.point(1, 0, 0); b.point(2, 0, 0); b.point(0, 1, 1);
    REQUIRE(b.face({0, 2, 1}));
    REQUIRE(b.face({0, 1, 3}));
    REQUIRE(b.face({1, 2, 3}));
    REQUIRE(b.face({2, 0, 3}));
    const auto r = CGAL_tubes::validate_tube_mesh(m, 1);
    INFO(r.summary());
    CHECK(r.closed.passed);
    CHECK(r.vertex_degree.passed);
    CHECK(r.euler.passed);
    CHECK_FALSE(r.degenerate_faces.passed);
    CHECK(r.degenerate_faces.degenerate_polygons == 1);
    CHECK(r.degenerate_faces.degenerate_triangles == 1);
    CHECK(r.degenerate_faces.polygon_ids == std::vector<std::size_t>{0});
    CHECK_FALSE(r.valid());
  }
}

TEMPLATE_TEST_CASE("the one self-intersection test: kernel choice and triangle pairs", "[validation][self_intersection]",
                   SM, SM_sc, PH)
{
  using Mesh = TestType;
  using Point = Point_of<Mesh>;
  using K = typename CGAL::Kernel_traits<Point>::Kernel;
  using EK = typename CGAL_tubes::internal::Self_intersection_kernel<K>::type;
  // Exact predicates are kept; inexact ones (Simple_cartesian<double>) become Epick.
  static_assert(std::is_same<EK, Epick>::value, "Epick for both Epick and Simple_cartesian<double>");
  static_assert(CGAL_tubes::internal::has_exact_predicates<Epick>::value, "");
  static_assert(!CGAL_tubes::internal::has_exact_predicates<SC>::value, "");

  Mesh one;
  make_prism(one, 8);
  const auto vpm1 = get_const_property_map(CGAL::vertex_point, one);
  const auto clean = CGAL_tubes::internal::output_self_intersections(one, vpm1, true);
  CHECK(clean.triangulation_complete);
  CHECK_FALSE(clean.intersects);
  CHECK(clean.free_of_intersections());
  CHECK(clean.triangle_pairs.empty());
  CHECK(clean.triangle_to_polygon.size() == 2 * 16 - 4);

  Mesh two;
  make_prism(two, 8);
  make_prism(two, 8, 0.5);
  const auto vpm2 = get_const_property_map(CGAL::vertex_point, two);
  const auto crossed = CGAL_tubes::internal::output_self_intersections(two, vpm2, true);
  CHECK(crossed.triangulation_complete);
  CHECK(crossed.intersects);
  CHECK_FALSE(crossed.free_of_intersections());
  REQUIRE_FALSE(crossed.triangle_pairs.empty());
  for(const auto& p : crossed.polygon_pairs())
  {
    CHECK(p.first < 10);
    CHECK(p.second >= 10);
  }
  // Without the list, the same verdict; with a limit, at most that many pairs.
  CHECK(CGAL_tubes::internal::output_self_intersections(two, vpm2, false).intersects);
  CHECK(CGAL_tubes::internal::output_self_intersections(two, vpm2, false).triangle_pairs.empty());
  CHECK(CGAL_tubes::internal::output_self_intersections(two, vpm2, true, 3).triangle_pairs.size() <= 3);
  // Near a surface: the deviation's triangulation is the one tested.
  const CGAL_tubes::internal::No_triangle_deviation none;
  const auto near = CGAL_tubes::internal::output_self_intersections(two, vpm2, true, 0, &none);
  CHECK(near.intersects);
  // The validation reports the same polygon pairs (up to its listing limit).
  const auto r = CGAL_tubes::validate_tube_mesh(two, 2);
  auto expected = near.polygon_pairs();
  if(expected.size() > CGAL_tubes::Tube_mesh_validation::max_listed)
    expected.resize(CGAL_tubes::Tube_mesh_validation::max_listed);
  CHECK(r.self_intersection.face_pairs == expected);
}

TEST_CASE("validation: non-manifold vertex", "[validation]")
{
  // Two tetrahedra pinched at one vertex. Euler::add_face refuses to create this, so build them
  // apart and redirect the second apex's halfedges to the first (Surface_mesh low-level API).
  SM m;
  Mesh_builder<SM> b(m);
  b.point(0, 0, 0); b.point(1, 0, 0); b.point(0, 1, 0); b.point(0, 0, 1);
  b.point(0, 0, 0); b.point(-1, 0, 0); b.point(0, -1, 0); b.point(0, 0, -1);
  for(std::size_t o : {std::size_t(0), std::size_t(4)})
  {
    REQUIRE(b.face({o + 0, o + 2, o + 1}));
    REQUIRE(b.face({o + 0, o + 1, o + 3}));
    REQUIRE(b.face({o + 0, o + 3, o + 2}));
    REQUIRE(b.face({o + 1, o + 2, o + 3}));
  }
  const auto apex = b.v[0], twin = b.v[4];
  std::vector<SM::Halfedge_index> into_twin;
  for(auto h : CGAL::halfedges_around_target(m.halfedge(twin), m)) into_twin.push_back(h);
  for(auto h : into_twin) m.set_target(h, apex);
  m.remove_vertex(twin);
  const auto r = CGAL_tubes::validate_tube_mesh(m, 2);
  INFO(r.summary());
  CHECK_FALSE(r.valid_polygon_mesh.passed); // CGAL's own verdict on a pinched vertex
  CHECK_FALSE(r.manifold.passed);
  CHECK(r.manifold.non_manifold_vertices == 1);
  CHECK(r.manifold.vertex_ids == std::vector<std::size_t>{0});
  CHECK(r.number_of_vertices == 7);
  CHECK(r.connected_components.found == 2);
  CHECK(r.connected_components.passed);
  CHECK_FALSE(r.vertex_degree.passed);
  CHECK(r.vertex_degree.vertex_ids == std::vector<std::size_t>{0});
  CHECK(r.vertex_degree.degrees == std::vector<std::size_t>{6});
  CHECK(r.euler.euler_characteristic == 3); // 7 - 12 + 8
  CHECK_FALSE(r.euler.passed);
  CHECK(r.closed.passed);
  CHECK_FALSE(r.orientation.evaluated);
  CHECK(r.degenerate_faces.passed);
}

TEST_CASE("validation of a larger simplex mesh", "[validation]")
{
  // Dual of a 4-times subdivided icosahedron: 5120 vertices, 2562 faces.
  SM m;
  make_dual_icosphere(m, 4);
  const auto t0 = std::chrono::steady_clock::now();
  const auto r = CGAL_tubes::validate_tube_mesh(m, 1);
  const auto t1 = std::chrono::steady_clock::now();
  INFO(r.summary());
  CHECK(r.valid());
  CHECK(r.number_of_vertices == 5120);
  CHECK(r.number_of_faces == 2562);
  CHECK(r.triangulation_faces == 2 * 5120 - 4);
  CHECK(r.min_triangle_angle > 20);
  WARN("validation of 5120 simplex vertices: " << std::chrono::duration<double>(t1 - t0).count() << " s");
}

TEST_CASE("validation report prints valid JSON-like output and a summary", "[validation]")
{
  SM m;
  make_prism(m, 8);
  CGAL::Euler::remove_face(halfedge(*faces(m).begin(), m), m);
  const auto r = CGAL_tubes::validate_tube_mesh(m, 1);
  std::ostringstream os;
  r.write_json(os);
  const std::string j = os.str();
  CHECK(j.find("\"valid\": false") != std::string::npos);
  CHECK(j.find("\"name\": \"closed\"") != std::string::npos);
  CHECK(j.find("\"border_halfedges\": 8") != std::string::npos);
  CHECK(j.find("\"triangulation_faces\": 22") != std::string::npos);
  // Balanced brackets and braces, outside strings.
  int depth = 0; bool in_string = false, escaped = false, balanced = true;
  for(char ch : j)
  {
    if(in_string) { if(escaped) escaped = false; else if(ch == '\\') escaped = true; else if(ch == '"') in_string = false; continue; }
    if(ch == '"') in_string = true;
    else if(ch == '{' || ch == '[') ++depth;
    else if(ch == '}' || ch == ']') { if(--depth < 0) balanced = false; }
  }
  CHECK(balanced);
  CHECK(depth == 0);
  CHECK_FALSE(in_string);
  const std::string s = r.summary();
  CHECK(s.find("FAILED closed") != std::string::npos);
  CHECK(s.find("FAILED euler_characteristic") != std::string::npos);
  CHECK(s.find("FAILED self_intersection") == std::string::npos);
  CHECK(r.failed_checks() == std::vector<std::string>{"closed", "euler_characteristic", "outward_oriented"});
  // Named parameters: an explicit vertex_point_map and geom_traits give the same report.
  const auto r2 = CGAL_tubes::validate_tube_mesh(m, 1, CGAL::parameters::vertex_point_map(get(CGAL::vertex_point, m)).geom_traits(Epick()));
  std::ostringstream os2;
  r2.write_json(os2);
  CHECK(os2.str() == j);
}

TEST_CASE("json helper escapes strings and writes non-finite numbers as null", "[json]")
{
  std::ostringstream os;
  CGAL_tubes::internal::write_json_string(os, std::string("a\"b\\c\n\t\x01"));
  CHECK(os.str() == "\"a\\\"b\\\\c\\n\\t\\u0001\"");
  std::ostringstream n;
  CGAL_tubes::internal::write_json_number(n, std::numeric_limits<double>::quiet_NaN());
  n << ' ';
  CGAL_tubes::internal::write_json_number(n, std::numeric_limits<double>::infinity());
  n << ' ';
  CGAL_tubes::internal::write_json_number(n, 0.1);
  CHECK(n.str() == "null null 0.1");
  std::ostringstream w;
  CGAL_tubes::internal::Json_writer jw(w, 0, 0);
  jw.begin_object(); jw.member("a", 1); jw.key("b"); jw.begin_array(); jw.value(true); jw.null(); jw.end_array();
  jw.member("c", std::vector<std::size_t>{}); jw.end_object();
  CHECK(w.str() == "{\"a\":1,\"b\":[true,null],\"c\":[]}");
}

// ---------------------------------------------------------------------------------------------
// Accuracy

#include <CGAL_tubes/accuracy.h>

namespace {

// A closed triangulated capsule of radius R around the segment (0,0,0)-(L,0,0), every vertex on it:
// N vertices per ring, M rings per quarter circle of each cap, S segments along the cylinder.
template <typename Mesh>
void make_capsule(Mesh& m, double R, double L, std::size_t N, std::size_t M, std::size_t S)
{
  std::vector<std::pair<double, double>> profile; // (x, rho), from pole to pole without the poles
  for(std::size_t k = 1; k <= M; ++k)
  {
    const double phi = 0.5 * CGAL_PI * double(k) / double(M);
    profile.emplace_back(-R * std::cos(phi), R * std::sin(phi));
  }
  for(std::size_t j = 1; j < S; ++j) profile.emplace_back(L * double(j) / double(S), R);
  for(std::size_t k = M; k >= 1; --k)
  {
    const double phi = 0.5 * CGAL_PI * double(k) / double(M);
    profile.emplace_back(L + R * std::cos(phi), R * std::sin(phi));
  }
  Mesh_builder<Mesh> b(m);
  const std::size_t pa = b.point(-R, 0, 0);
  for(const auto& [x, rho] : profile)
    for(std::size_t i = 0; i < N; ++i)
      b.point(x, rho * std::cos(2 * CGAL_PI * double(i) / double(N)), rho * std::sin(2 * CGAL_PI * double(i) / double(N)));
  const std::size_t pb = b.point(L + R, 0, 0);
  auto ring = [&](std::size_t r, std::size_t i) { return 1 + r * N + (i % N); };
  const std::size_t nr = profile.size();
  for(std::size_t i = 0; i < N; ++i)
  {
    REQUIRE(b.face({pa, ring(0, i + 1), ring(0, i)}));
    for(std::size_t r = 0; r + 1 < nr; ++r)
    {
      REQUIRE(b.face({ring(r, i), ring(r, i + 1), ring(r + 1, i + 1)}));
      REQUIRE(b.face({ring(r, i), ring(r + 1, i + 1), ring(r + 1, i)}));
    }
    REQUIRE(b.face({pb, ring(nr - 1, i), ring(nr - 1, i + 1)}));
  }
}

} // namespace

TEMPLATE_TEST_CASE("accuracy of capsule meshes against a straight cylinder topology", "[accuracy]", SM, PH, SM_sc)
{
  using Mesh = TestType;
  using K = typename CGAL::Kernel_traits<Point_of<Mesh>>::Kernel;
  // Two nodes, radius 1, length 10: the ideal surface is a capsule.
  const auto topo = one_cone<K>(0, 0, 0, 1, 10, 0, 0, 1);
  const CGAL_tubes::Ideal_tube_surface<K> ideal(topo);
  // Chord error of a ring of N vertices: sagitta 1 - cos(pi / N).
  const std::size_t N = 128;
  const double sagitta = 1 - std::cos(CGAL_PI / N);
  SECTION("the ideal surface's own dense triangulation: errors below the sagitta")
  {
    Mesh m;
    make_capsule(m, 1, 10, N, 32, 40);
    REQUIRE(CGAL::Polygon_mesh_processing::is_outward_oriented(m));
    const auto a = CGAL_tubes::compute_tube_accuracy(m, ideal, params::random_seed(1));
    CHECK(a.mesh_to_ideal_abs.samples == num_vertices(m) + 20000);
    CHECK(a.ideal_to_mesh_abs.samples == 20000);
    // Worst triangles are the caps' near-square ones: a quad (2 pi / N) by (pi / 2M) split on its
    // diagonal; a triangle of circumradius c is at most c^2 / 2 below the sphere.
    const double c2 = ((2 * CGAL_PI / N) * (2 * CGAL_PI / N) + (CGAL_PI / 64) * (CGAL_PI / 64)) / 4;
    const double bound = 1.02 * std::max(sagitta, c2 / 2);
    CHECK(a.mesh_to_ideal_rel.max <= bound);
    CHECK(a.ideal_to_mesh_rel.max <= bound);
    CHECK(a.mesh_to_ideal_rel.mean < 0.7 * sagitta);
    CHECK(a.mesh_to_ideal_rel.mean > 0.1 * sagitta);
    CHECK(a.max_rel() <= bound);
  }
  SECTION("scaled radially by 1.1: relative error about 0.1")
  {
    Mesh m;
    make_capsule(m, 1.1, 10, N, 32, 40);
    const auto a = CGAL_tubes::compute_tube_accuracy(m, ideal, params::random_seed(1));
    CHECK(a.mesh_to_ideal_rel.mean == Approx(0.1).margin(1e-3));
    CHECK(a.mesh_to_ideal_rel.max == Approx(0.1).margin(1e-9));
    CHECK(a.mesh_to_ideal_rel.p95 <= a.mesh_to_ideal_rel.max);
    CHECK(a.mesh_to_ideal_rel.p95 >= a.mesh_to_ideal_rel.mean);
    CHECK(a.mesh_to_ideal_abs.mean == Approx(0.1).margin(1e-3)); // radius 1: abs == rel
    CHECK(a.ideal_to_mesh_rel.mean == Approx(0.1 - 1.1 * sagitta * 0.5).margin(1.1 * sagitta * 0.5));
    CHECK(a.ideal_to_mesh_rel.max <= 0.1 + 1e-9);
    CHECK(a.max_rel() == Approx(0.1).margin(1e-9));
    // Deterministic for a seed.
    const auto b = CGAL_tubes::compute_tube_accuracy(m, ideal, 20000, 1); // the deprecated positional form
    CHECK(b.mesh_to_ideal_rel.mean == a.mesh_to_ideal_rel.mean);
    CHECK(b.ideal_to_mesh_rel.p95 == a.ideal_to_mesh_rel.p95);
    const auto c = CGAL_tubes::compute_tube_accuracy(m, ideal, params::accuracy_samples(std::size_t(20000)).random_seed(2));
    CHECK(c.mesh_to_ideal_rel.mean != a.mesh_to_ideal_rel.mean);
    std::ostringstream os;
    a.write_json(os, 2);
    CHECK(os.str().find("\"mesh_to_ideal_rel\": {") != std::string::npos);
    CHECK(os.str().find("\"samples\": 20000") != std::string::npos);
  }
}

TEST_CASE("accuracy: relative distances are divided by the local radius", "[accuracy]")
{
  // Ideal: a capsule of radius 2; mesh: a capsule of radius 2.2. Absolute 0.2, relative 0.1.
  const CGAL_tubes::Ideal_tube_surface<Epick> ideal(one_cone<Epick>(0, 0, 0, 2, 10, 0, 0, 2));
  SM m;
  make_capsule(m, 2.2, 10, 128, 32, 40);
  const auto a = CGAL_tubes::compute_tube_accuracy(m, ideal, params::accuracy_samples(std::size_t(5000)).random_seed(3));
  CHECK(a.mesh_to_ideal_abs.max == Approx(0.2).margin(1e-9));
  CHECK(a.mesh_to_ideal_rel.max == Approx(0.1).margin(1e-9));
  CHECK(a.mesh_to_ideal_abs.mean == Approx(0.2).margin(2e-3));
  CHECK(a.mesh_to_ideal_rel.mean == Approx(0.1).margin(1e-3));
  CHECK(a.ideal_to_mesh_rel.mean == Approx(a.ideal_to_mesh_abs.mean / 2));
}
