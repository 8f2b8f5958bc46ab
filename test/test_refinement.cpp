// Copyright (c) 2026 CGAL_tubes developers.
// SPDX-License-Identifier: GPL-3.0-or-later

// Stage 2 (paper 3.3, DESIGN.md 5): simplex geometry, the deformable model, external forces.

#include <CGAL_tubes/Centerline_graph.h>
#include <CGAL_tubes/Centerline_topology.h>
#include <CGAL_tubes/accuracy.h>
#include <CGAL_tubes/External_force.h>
#include <CGAL_tubes/IO/read_node_edge.h>
#include <CGAL_tubes/initial_tube_mesh.h>
#include <CGAL_tubes/make_tube_mesh.h>
#include <CGAL_tubes/thin_centerline.h>
#include <CGAL_tubes/internal/self_intersection.h>
#include <CGAL_tubes/internal/simplex_geometry.h>
#include <CGAL_tubes/refine_tube_mesh.h>
#include <CGAL_tubes/triangulate_tube_mesh.h>
#include <CGAL_tubes/validation.h>

#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Polyhedron_3.h>
#include <CGAL/Simple_cartesian.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/boost/graph/Euler_operations.h>
#include <CGAL/boost/graph/generators.h>
#include <CGAL/boost/graph/helpers.h>
#include <CGAL/boost/graph/iterator.h>

#include <catch2/catch.hpp>

#include "fixtures.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <map>
#include <memory>
#include <random>
#include <set>
#include <type_traits>
#include <sstream>
#include <string>
#include <vector>

namespace {

using Epick = CGAL::Exact_predicates_inexact_constructions_kernel;
using SC = CGAL::Simple_cartesian<double>;
using Epick_SM = CGAL::Surface_mesh<Epick::Point_3>;
using Epick_PH = CGAL::Polyhedron_3<Epick>;
using SC_SM = CGAL::Surface_mesh<SC::Point_3>;
namespace params = CGAL_tubes::parameters;

// The deformable model on its own (Delingette's weights, 50 iterations, no minimum-angle guard):
// what the sweeps on the sphere and the tube below found for a mesh far from its data
// (`Refinement_parameters` documents them), not the pipeline's defaults, which the library's
// are. The tests of the model assume these.
CGAL_tubes::Refinement_parameters generic_model_parameters()
{
  CGAL_tubes::Refinement_parameters p;
  p.alpha = 0.5;
  p.beta = 0.2;
  p.gamma = 0.65;
  p.iterations = 50;
  p.keep_min_angle = false;
  return p;
}
const double pi = 3.14159265358979323846;

template <typename Mesh>
using Point_of = typename boost::property_traits<
  typename boost::property_map<Mesh, CGAL::vertex_point_t>::type>::value_type;
template <typename Mesh>
using Kernel_of = typename CGAL::Kernel_traits<Point_of<Mesh>>::Kernel;

// ---------- fixtures: simplex meshes as duals of closed oriented triangle meshes ----------

struct Tri_mesh
{
  std::vector<std::array<double, 3>> points;
  std::vector<std::array<int, 3>> triangles; // counter-clockwise seen from outside
};

// Subdivided icosahedron on the unit sphere.
Tri_mesh icosphere(int subdivisions)
{
  Tri_mesh m;
  const double t = (1 + std::sqrt(5.0)) / 2;
  m.points = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
              {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  m.triangles = {{0, 11, 5}, {0, 5, 1}, {0, 1, 7}, {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
                 {11, 10, 2}, {10, 7, 6}, {7, 1, 8}, {3, 9, 4}, {3, 4, 2}, {3, 2, 6}, {3, 6, 8},
                 {3, 8, 9}, {4, 9, 5}, {2, 4, 11}, {6, 2, 10}, {8, 6, 7}, {9, 8, 1}};
  auto normalize = [](std::array<double, 3> p) {
    const double l = std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
    return std::array<double, 3>{{p[0] / l, p[1] / l, p[2] / l}};
  };
  for(auto& p : m.points) p = normalize(p);
  for(int s = 0; s < subdivisions; ++s)
  {
    std::map<std::pair<int, int>, int> mid;
    auto midpoint = [&](int a, int b) {
      const auto key = std::make_pair(std::min(a, b), std::max(a, b));
      auto it = mid.find(key);
      if(it != mid.end()) return it->second;
      const auto& p = m.points[a];
      const auto& q = m.points[b];
      m.points.push_back(normalize({{p[0] + q[0], p[1] + q[1], p[2] + q[2]}}));
      return mid[key] = int(m.points.size()) - 1;
    };
    std::vector<std::array<int, 3>> next;
    for(const auto& tr : m.triangles)
    {
      const int a = midpoint(tr[0], tr[1]), b = midpoint(tr[1], tr[2]), c = midpoint(tr[2], tr[0]);
      next.push_back({{tr[0], a, c}});
      next.push_back({{tr[1], b, a}});
      next.push_back({{tr[2], c, b}});
      next.push_back({{a, b, c}});
    }
    m.triangles = next;
  }
  return m;
}

// Closed cylinder of radius 1 along z in [0, length]: `rings` rings of n vertices (each ring turned
// by half a step), a flat fan at each end.
Tri_mesh capped_cylinder(int n, int rings, double length)
{
  Tri_mesh m;
  for(int k = 0; k < rings; ++k)
    for(int j = 0; j < n; ++j)
    {
      const double a = 2 * pi * (j + 0.5 * k) / n;
      m.points.push_back({{std::cos(a), std::sin(a), length * k / (rings - 1)}});
    }
  const int bottom = int(m.points.size());
  m.points.push_back({{0, 0, 0}});
  const int top = int(m.points.size());
  m.points.push_back({{0, 0, length}});
  auto v = [n](int k, int j) { return k * n + (j % n); };
  for(int k = 0; k + 1 < rings; ++k)
    for(int j = 0; j < n; ++j)
    {
      m.triangles.push_back({{v(k, j), v(k, j + 1), v(k + 1, j)}});
      m.triangles.push_back({{v(k, j + 1), v(k + 1, j + 1), v(k + 1, j)}});
    }
  for(int j = 0; j < n; ++j)
  {
    m.triangles.push_back({{bottom, v(0, j + 1), v(0, j)}});
    m.triangles.push_back({{top, v(rings - 1, j), v(rings - 1, j + 1)}});
  }
  return m;
}

// The dual simplex mesh: one vertex per triangle (placed by `place(centroid)`), one face per vertex.
template <typename Mesh, typename Place>
void make_dual(const Tri_mesh& t, Mesh& mesh, const Place& place)
{
  using P = Point_of<Mesh>;
  using vd = typename boost::graph_traits<Mesh>::vertex_descriptor;
  auto vpm = get(CGAL::vertex_point, mesh);
  std::vector<vd> dual;
  std::map<std::pair<int, int>, int> tri_of_edge; // directed edge -> triangle
  std::vector<int> some_tri(t.points.size(), -1);
  for(std::size_t i = 0; i < t.triangles.size(); ++i)
  {
    const auto& tr = t.triangles[i];
    std::array<double, 3> c{{0, 0, 0}};
    for(int j = 0; j < 3; ++j)
    {
      for(int k = 0; k < 3; ++k) c[k] += t.points[tr[j]][k] / 3;
      tri_of_edge[{tr[j], tr[(j + 1) % 3]}] = int(i);
      some_tri[tr[j]] = int(i);
    }
    const std::array<double, 3> q = place(c);
    dual.push_back(add_vertex(mesh));
    put(vpm, dual.back(), P(q[0], q[1], q[2]));
  }
  for(std::size_t v = 0; v < t.points.size(); ++v)
  {
    // Around v: triangle (v, x, y) is followed by the triangle holding the directed edge (v, y).
    std::vector<vd> face;
    const int first = some_tri[v];
    int cur = first;
    do
    {
      face.push_back(dual[cur]);
      const auto& tr = t.triangles[cur];
      int j = 0;
      while(tr[j] != int(v)) ++j;
      cur = tri_of_edge.at({int(v), tr[(j + 2) % 3]});
    } while(cur != first);
    REQUIRE(CGAL::Euler::add_face(face, mesh) != boost::graph_traits<Mesh>::null_face());
  }
}

template <typename Mesh>
void simplex_sphere(Mesh& mesh, int subdivisions, double radius = 1)
{
  make_dual(icosphere(subdivisions), mesh, [&](std::array<double, 3> c) {
    const double l = std::sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]);
    return std::array<double, 3>{{radius * c[0] / l, radius * c[1] / l, radius * c[2] / l}};
  });
}

// A closed simplex tube of radius `radius`: hexagons on the side, an n-gon at each end.
template <typename Mesh>
void simplex_tube(Mesh& mesh, int n, int rings, double length, double radius)
{
  make_dual(capped_cylinder(n, rings, length), mesh, [&](std::array<double, 3> c) {
    const double l = std::hypot(c[0], c[1]);
    const bool cap = c[2] < 1e-9 || c[2] > length - 1e-9;
    const double s = cap ? radius : radius / l; // side vertices on the cylinder
    return std::array<double, 3>{{s * c[0], s * c[1], c[2]}};
  });
}

template <typename Mesh>
void perturb(Mesh& mesh, double amplitude, unsigned seed)
{
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-amplitude, amplitude);
  auto vpm = get(CGAL::vertex_point, mesh);
  for(auto v : vertices(mesh))
  {
    const auto p = get(vpm, v);
    const double dx = u(rng), dy = u(rng), dz = u(rng);
    put(vpm, v, Point_of<Mesh>(p.x() + dx, p.y() + dy, p.z() + dz));
  }
}

template <typename Mesh>
std::vector<Point_of<Mesh>> positions(const Mesh& mesh)
{
  std::vector<Point_of<Mesh>> out;
  for(auto v : vertices(mesh)) out.push_back(get(CGAL::vertex_point, mesh, v));
  return out;
}

// Independent check: fan-triangulate into an Epick Surface_mesh and ask PMP.
template <typename Mesh>
bool fan_self_intersects(const Mesh& mesh)
{
  Epick_SM tm;
  std::map<typename boost::graph_traits<Mesh>::vertex_descriptor, Epick_SM::Vertex_index> vmap;
  for(auto v : vertices(mesh))
  {
    const auto p = get(CGAL::vertex_point, mesh, v);
    vmap[v] = tm.add_vertex(Epick::Point_3(p.x(), p.y(), p.z()));
  }
  for(auto f : faces(mesh))
  {
    std::vector<Epick_SM::Vertex_index> poly;
    for(auto v : CGAL::vertices_around_face(halfedge(f, mesh), mesh)) poly.push_back(vmap[v]);
    for(std::size_t j = 1; j + 1 < poly.size(); ++j) tm.add_face(poly[0], poly[j], poly[j + 1]);
  }
  return CGAL::Polygon_mesh_processing::does_self_intersect(tm);
}

// The triangulation the pipeline outputs must be free of self-intersections too.
template <typename Mesh>
bool output_self_intersects(const Mesh& mesh)
{
  Epick_SM tm;
  REQUIRE(CGAL_tubes::triangulate_tube_mesh(mesh, tm));
  return CGAL::Polygon_mesh_processing::does_self_intersect(tm);
}

template <typename Mesh>
bool all_degree_3(const Mesh& mesh)
{
  for(auto v : vertices(mesh))
    if(CGAL::halfedges_around_target(v, mesh).size() != 3) return false;
  return true;
}

// Geometry of every vertex, for statistics.
template <typename Mesh>
std::vector<CGAL_tubes::internal::Simplex_vertex_geometry<Kernel_of<Mesh>>> all_geometry(const Mesh& mesh)
{
  std::vector<CGAL_tubes::internal::Simplex_vertex_geometry<Kernel_of<Mesh>>> out;
  for(auto v : vertices(mesh))
  {
    const auto q = CGAL_tubes::simplex_neighbors(v, mesh);
    auto P = [&](auto w) { return get(CGAL::vertex_point, mesh, w); };
    out.push_back(CGAL_tubes::internal::simplex_vertex_geometry(P(v), P(q[0]), P(q[1]), P(q[2])));
  }
  return out;
}

template <typename G>
double phi_variance(const std::vector<G>& g)
{
  double m = 0, s = 0;
  for(const auto& x : g) m += x.phi;
  m /= double(g.size());
  for(const auto& x : g) s += (x.phi - m) * (x.phi - m);
  return s / double(g.size());
}

// Pulls every vertex onto the sphere of radius `radius` centred at the origin.
template <typename K>
struct Sphere_force
{
  double radius = 1;
  typename K::Vector_3 operator()(const typename K::Point_3& p, const typename K::Vector_3&, std::size_t) const
  {
    const typename K::Vector_3 v = p - CGAL::ORIGIN;
    const double l = std::sqrt(v.squared_length());
    return (radius / l - 1) * v;
  }
};

// A bumpy sphere: radius 1 + a sin(k x) sin(k y) sin(k z) along each ray (the "data").
template <typename K>
struct Bumpy_sphere_force
{
  double a = 0.08, k = 7;
  double radius_at(const typename K::Vector_3& u) const
  {
    return 1 + a * std::sin(k * u.x()) * std::sin(k * u.y()) * std::sin(k * u.z());
  }
  typename K::Vector_3 operator()(const typename K::Point_3& p, const typename K::Vector_3&, std::size_t) const
  {
    const typename K::Vector_3 v = p - CGAL::ORIGIN;
    const double l = std::sqrt(v.squared_length());
    return (radius_at(v / l) / l - 1) * v;
  }
  double error(const typename K::Point_3& p) const
  {
    const typename K::Vector_3 v = p - CGAL::ORIGIN;
    const double l = std::sqrt(v.squared_length());
    return std::abs(l - radius_at(v / l));
  }
};

template <typename Mesh>
std::pair<double, double> radius_error(const Mesh& mesh, double radius) // (mean, max) of |r - radius|
{
  double s = 0, mx = 0;
  std::size_t n = 0;
  for(const auto& p : positions(mesh))
  {
    const double e = std::abs(std::sqrt(CGAL::to_double((p - CGAL::ORIGIN).squared_length())) - radius);
    s += e;
    mx = std::max(mx, e);
    ++n;
  }
  return {s / double(n), mx};
}

} // namespace

using CGAL_tubes::internal::simplex_height;
using CGAL_tubes::internal::simplex_height_tan_form;
using CGAL_tubes::internal::simplex_vertex_geometry;

// ------------------------------------ simplex geometry ------------------------------------

TEST_CASE("simplex geometry of a regular tetrahedral corner", "[simplex_geometry]")
{
  using P = Epick::Point_3;
  const P p1(1, 0, 0), p2(std::cos(2 * pi / 3), std::sin(2 * pi / 3), 0),
    p3(std::cos(4 * pi / 3), std::sin(4 * pi / 3), 0);
  const P p(0, 0, std::sqrt(2.0)); // apex of the regular tetrahedron of edge sqrt(3)
  const auto g = simplex_vertex_geometry(p, p1, p2, p3);
  CHECK_FALSE(g.degenerate);
  CHECK(g.normal.z() == Approx(1));
  CHECK(g.normal.x() == Approx(0).margin(1e-15));
  CHECK(g.projection.z() == Approx(0).margin(1e-15));
  for(int j = 0; j < 3; ++j) CHECK(g.eps[j] == Approx(1.0 / 3));
  CHECK(g.circumradius == Approx(1));
  CHECK(std::sqrt(CGAL::squared_distance(g.circumcenter, P(0, 0, 0))) == Approx(0).margin(1e-15));
  CHECK(g.d == Approx(0).margin(1e-15));
  CHECK(g.height == Approx(std::sqrt(2.0)));
  CHECK(g.sphere_radius == Approx(3 * std::sqrt(2.0) / 4)); // circumradius of the tetrahedron
  CHECK(g.phi == Approx(std::acos(-1.0 / 3)));              // obtuse: 109.47 degrees
  CHECK(simplex_height(g.circumradius, g.d, g.phi) == Approx(g.height));
  CHECK(simplex_height_tan_form(g.circumradius, g.d, g.phi) == Approx(g.height));
  // Reversed orientation: the normal flips, P lies below, phi changes sign.
  const auto h = simplex_vertex_geometry(p, p1, p3, p2);
  CHECK(h.normal.z() == Approx(-1));
  CHECK(h.height == Approx(-std::sqrt(2.0)));
  CHECK(h.phi == Approx(-std::acos(-1.0 / 3)));
  CHECK(simplex_height(h.circumradius, h.d, h.phi) == Approx(h.height));
}

TEST_CASE("simplex geometry of a flat vertex", "[simplex_geometry]")
{
  using P = Epick::Point_3;
  const P p1(1, 0, 0), p2(-0.5, std::sqrt(3.0) / 2, 0), p3(-0.5, -std::sqrt(3.0) / 2, 0);
  const P p(0.1, 0.2, 0);
  const auto g = simplex_vertex_geometry(p, p1, p2, p3);
  CHECK(g.phi == 0);
  CHECK(g.height == 0);
  CHECK(std::isinf(g.sphere_radius));
  CHECK(g.projection == p);
  CHECK(g.eps[0] == Approx(0.4));
  CHECK(g.eps[1] == Approx(0.3 + 0.2 / std::sqrt(3.0)));
  CHECK(g.eps[2] == Approx(0.3 - 0.2 / std::sqrt(3.0)));
  CHECK(g.d == Approx(std::sqrt(0.05)));
  CHECK(simplex_height(g.circumradius, g.d, g.phi) == 0);
  // Outside the circumcircle, still in the plane: phi = 0 by definition, no NaN.
  const auto o = simplex_vertex_geometry(P(3, 1, 0), p1, p2, p3);
  CHECK(o.phi == 0);
  CHECK(o.height == 0);
  CHECK(simplex_height(o.circumradius, o.d, o.phi) == 0);
}

TEST_CASE("simplex geometry of a vertex on a sphere", "[simplex_geometry]")
{
  using P = Epick::Point_3;
  const double rho = 2, s3 = std::sqrt(3.0);
  auto on_circle = [&](double deg, double z) {
    return P(s3 * std::cos(deg * pi / 180), s3 * std::sin(deg * pi / 180), z);
  };
  const double th = 20 * pi / 180, az = 40 * pi / 180;
  const P p(rho * std::sin(th) * std::cos(az), rho * std::sin(th) * std::sin(az), rho * std::cos(th));
  SECTION("acute: the neighbours' plane cuts the sphere above its centre")
  {
    // Circle z = 1 of the sphere |x| = 2 (radius sqrt 3); a scalene triangle on it.
    const auto g = simplex_vertex_geometry(p, on_circle(0, 1), on_circle(100, 1), on_circle(230, 1));
    CHECK(g.sphere_radius == Approx(rho));
    CHECK(g.circumradius == Approx(s3));
    CHECK(g.circumcenter.z() == Approx(1));
    CHECK(g.circumcenter.x() == Approx(0).margin(1e-14));
    CHECK(g.phi == Approx(pi / 3)); // sin phi = sqrt(3)/2, centre on the other side of the plane
    CHECK(g.height == Approx(rho * std::cos(th) - 1));
    CHECK(g.d == Approx(rho * std::sin(th)));
    CHECK(g.eps[0] + g.eps[1] + g.eps[2] == Approx(1));
    const auto f = CGAL::ORIGIN + (g.eps[0] * (on_circle(0, 1) - CGAL::ORIGIN)
                                   + g.eps[1] * (on_circle(100, 1) - CGAL::ORIGIN)
                                   + g.eps[2] * (on_circle(230, 1) - CGAL::ORIGIN));
    CHECK(std::sqrt(CGAL::squared_distance(f, g.projection)) == Approx(0).margin(1e-14));
    CHECK(simplex_height(g.circumradius, g.d, g.phi) == Approx(g.height));
  }
  SECTION("obtuse: P beyond the hemisphere")
  {
    const auto g = simplex_vertex_geometry(p, on_circle(0, -1), on_circle(100, -1), on_circle(230, -1));
    CHECK(g.sphere_radius == Approx(rho));
    CHECK(g.phi == Approx(2 * pi / 3));
    CHECK(g.height == Approx(rho * std::cos(th) + 1));
    CHECK(simplex_height(g.circumradius, g.d, g.phi) == Approx(g.height));
    CHECK(simplex_height_tan_form(g.circumradius, g.d, g.phi) == Approx(g.height));
  }
}

TEST_CASE("L(r, d, phi) reproduces the height whenever F is inside the circumcircle", "[simplex_geometry]")
{
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  using P = Epick::Point_3;
  int tested = 0, obtuse = 0;
  for(int i = 0; i < 2000; ++i)
  {
    const P p1(u(rng), u(rng), u(rng)), p2(u(rng), u(rng), u(rng)), p3(u(rng), u(rng), u(rng));
    const P p(u(rng) * 2, u(rng) * 2, u(rng) * 2);
    const auto g = simplex_vertex_geometry(p, p1, p2, p3);
    if(g.degenerate || g.d > g.circumradius) continue;
    ++tested;
    if(std::abs(g.phi) > pi / 2) ++obtuse;
    INFO("r " << g.circumradius << " d " << g.d << " phi " << g.phi);
    CHECK(simplex_height(g.circumradius, g.d, g.phi) == Approx(g.height).margin(1e-9));
    if(std::abs(std::abs(g.phi) - pi / 2) > 1e-3)
      CHECK(simplex_height_tan_form(g.circumradius, g.d, g.phi) == Approx(g.height).margin(1e-9));
    // sin(phi) = (r / R) sign(h)
    CHECK(std::sin(g.phi) == Approx(g.circumradius / g.sphere_radius * (g.height > 0 ? 1 : -1)).margin(1e-12));
  }
  CHECK(tested > 200);
  CHECK(obtuse > 20);
  // phi = +-pi/2 (P on the hemisphere) is finite, where the tan form is not usable.
  CHECK(simplex_height(1.0, 0.6, pi / 2) == Approx(0.8));
  CHECK(simplex_height(1.0, 1.0, pi / 2) == 0);
  CHECK(std::isfinite(simplex_height(1.0, 0.5, pi)));
  CHECK(std::isfinite(simplex_height(1.0, 2.0, 2.5)));
}

TEST_CASE("degenerate neighbours give finite geometry", "[simplex_geometry]")
{
  using P = Epick::Point_3;
  const auto g = simplex_vertex_geometry(P(0, 1, 0), P(0, 0, 0), P(1, 0, 0), P(2, 0, 0));
  CHECK(g.degenerate);
  CHECK(g.phi == 0);
  CHECK(g.normal == Epick::Vector_3(0, 0, 0));
  CHECK(std::isfinite(g.circumradius));
  const auto z = simplex_vertex_geometry(P(0, 0, 0), P(0, 0, 0), P(0, 0, 0), P(0, 0, 0));
  CHECK(z.degenerate);
  CHECK(std::isfinite(z.d));
  // The internal force stays finite (metric part only).
  const auto f = CGAL_tubes::internal::simplex_internal_force(g, P(0, 0, 0), P(1, 0, 0), P(2, 0, 0),
                                                              {{1.0 / 3, 1.0 / 3, 1.0 / 3}}, 0.0);
  CHECK(f.tangential == Epick::Vector_3(1, -1, 0));
  CHECK(f.normal == Epick::Vector_3(0, 0, 0));
}

TEST_CASE("neighbour order gives outward normals", "[simplex_geometry]")
{
  Epick_SM sm;
  simplex_sphere(sm, 2);
  for(const auto& g : all_geometry(sm)) REQUIRE(g.phi > 0); // convex everywhere
  Epick_PH ph;
  simplex_tube(ph, 10, 6, 4.0, 1.0);
  std::size_t positive = 0, n = 0;
  for(auto v : vertices(ph))
  {
    const auto q = CGAL_tubes::simplex_neighbors(v, ph);
    const auto p = v->point();
    const auto g = simplex_vertex_geometry(p, q[0]->point(), q[1]->point(), q[2]->point());
    const Epick::Vector_3 radial(p.x(), p.y(), 0);
    if(p.z() > 0.5 && p.z() < 3.5) { ++n; if(g.normal * radial > 0) ++positive; }
  }
  CHECK(n > 0);
  CHECK(positive == n);
}

// ------------------------------------ internal force ------------------------------------

TEST_CASE("the normal part of the internal force acts", "[internal_force]")
{
  using P = Epick::Point_3;
  // A vertex sticking out of a flat neighbourhood: its target angle (mean over a flat ring) is
  // smaller than its own, so the normal force pulls it back towards the plane.
  const P p1(1, 0, 0), p2(-0.5, std::sqrt(3.0) / 2, 0), p3(-0.5, -std::sqrt(3.0) / 2, 0);
  const P p(0.05, 0, 0.5);
  const auto g = simplex_vertex_geometry(p, p1, p2, p3);
  const double phi_t = g.phi / 4;
  const auto f = CGAL_tubes::internal::simplex_internal_force(g, p1, p2, p3, {{1.0 / 3, 1.0 / 3, 1.0 / 3}}, phi_t);
  CHECK(f.normal.z() < -0.1);
  // Exactly: L(1, 0, phi/4) - h, since the target projection is the circumcentre.
  CHECK(f.normal.z() == Approx(std::tan(phi_t / 2) - 0.5));
  CHECK(f.tangential.x() == Approx(-0.05));
  // With the target angle equal to the vertex's own and F~ = F (d~ = d), the normal force vanishes.
  const auto g2 = simplex_vertex_geometry(P(0, 0, 0.5), p1, p2, p3);
  const auto f2 = CGAL_tubes::internal::simplex_internal_force(g2, p1, p2, p3, {{1.0 / 3, 1.0 / 3, 1.0 / 3}}, g2.phi);
  CHECK(std::sqrt(f2.normal.squared_length()) == Approx(0).margin(1e-14));
}

// ------------------------------------ the deformable model ------------------------------------

TEMPLATE_TEST_CASE("a perturbed simplex sphere converges to the sphere", "[refine]", Epick_SM, Epick_PH, SC_SM)
{
  using K = Kernel_of<TestType>;
  TestType mesh;
  simplex_sphere(mesh, 2); // 320 vertices
  const std::size_t nv = num_vertices(mesh), ne = num_edges(mesh), nf = num_faces(mesh);
  perturb(mesh, 0.04, 3);
  const double before = radius_error(mesh, 1).first;
  CGAL_tubes::Refinement_parameters p = generic_model_parameters();
  std::vector<CGAL_tubes::Refinement_iteration_stats> seen;
  const auto report = CGAL_tubes::refine_tube_mesh(
    mesh, Sphere_force<K>{1.0},
    params::refinement_parameters(p).visitor([&](const CGAL_tubes::Refinement_iteration_stats& s) { seen.push_back(s); }));
  INFO("iterations " << report.iterations << " max displacement " << report.max_displacement);
  CHECK(report.converged);
  CHECK(report.iterations <= p.iterations);
  CHECK(report.max_displacement < p.tolerance * report.mean_edge_length);
  CHECK(report.valid);
  CHECK(seen.size() == report.iterations);
  CHECK(report.stats.size() == report.iterations);
  const auto after = radius_error(mesh, 1);
  CHECK(after.first < before / 10);
  CHECK(after.second < 0.01);
  // Topology untouched, still a closed simplex mesh, no self-intersection.
  CHECK(num_vertices(mesh) == nv);
  CHECK(num_edges(mesh) == ne);
  CHECK(num_faces(mesh) == nf);
  CHECK(all_degree_3(mesh));
  CHECK(CGAL::is_valid_polygon_mesh(mesh));
  CHECK(CGAL::is_closed(mesh));
  CHECK_FALSE(fan_self_intersects(mesh));
  CHECK_FALSE(output_self_intersects(mesh));
}

// ------------------------------ the concepts, with minimal models ------------------------------

// A minimal model of ExternalForce (doc/Concepts/ExternalForce.h): the required call operator only,
// pulling each vertex radially onto the unit sphere.
template <typename K>
struct Minimal_external_force
{
  typename K::Vector_3 operator()(const typename K::Point_3& p, const typename K::Vector_3&, std::size_t) const
  {
    const typename K::Vector_3 r = p - CGAL::ORIGIN;
    const double l = std::sqrt(CGAL::to_double(r.squared_length()));
    return l > 0 ? r * typename K::FT(1 / l - 1) : r;
  }
};

// A model with the optional member too: begin_iteration() is called once per iteration, before
// the per-vertex calls, with every position and face.
template <typename K>
struct Counting_external_force : Minimal_external_force<K>
{
  mutable std::size_t iterations = 0, vertices = 0, faces = 0;
  void begin_iteration(const std::vector<typename K::Point_3>& x, const std::vector<std::vector<std::size_t>>& f,
                       bool) const
  {
    ++iterations;
    vertices = x.size();
    faces = f.size();
  }
};

// A minimal model of TriangleDeviation (triangulate_tube_mesh.h), as the named parameter
// output_triangle_deviation of refine_tube_mesh() takes it: no surface is known.
struct Minimal_triangle_deviation
{
  static constexpr bool active = true;
  double edge(const std::array<double, 3>&, const std::array<double, 3>&) const { return 0; }
  double interior(const std::array<double, 3>&, const std::array<double, 3>&, const std::array<double, 3>&) const
  {
    return 0;
  }
  std::array<double, 3> normal(const std::array<double, 3>&) const { return {{0, 0, 0}}; }
};

TEMPLATE_TEST_CASE("refine_tube_mesh runs with a minimal model of ExternalForce", "[refine][concepts]", Epick_SM, SC_SM)
{
  using K = Kernel_of<TestType>;
  TestType mesh;
  simplex_sphere(mesh, 1); // 80 vertices
  perturb(mesh, 0.04, 5);
  const double before = radius_error(mesh, 1).first;
  CGAL_tubes::Refinement_parameters p = generic_model_parameters();
  p.iterations = 20;
  const auto report = CGAL_tubes::refine_tube_mesh(mesh, Minimal_external_force<K>(), p);
  CHECK(report.iterations > 0);
  CHECK(report.valid);
  CHECK(report.self_intersection_checks > 0);
  CHECK(radius_error(mesh, 1).first < before);
  CHECK(all_degree_3(mesh));
  CHECK_FALSE(output_self_intersects(mesh));

  Counting_external_force<K> counting;
  TestType again;
  simplex_sphere(again, 1);
  perturb(again, 0.04, 5);
  const auto counted = CGAL_tubes::refine_tube_mesh(again, counting, p);
  CHECK(counting.iterations == counted.iterations);
  CHECK(counting.vertices == num_vertices(again));
  CHECK(counting.faces == num_faces(again));
}

TEST_CASE("the output triangulation is an explicit named parameter", "[refine][concepts]")
{
  Epick_SM mesh;
  simplex_sphere(mesh, 1);
  perturb(mesh, 0.04, 5);
  CGAL_tubes::Refinement_parameters p = generic_model_parameters();
  p.iterations = 20;
  std::size_t visited = 0;
  const auto report = CGAL_tubes::refine_tube_mesh(
    mesh, Minimal_external_force<Epick>(), p,
    CGAL_tubes::parameters::output_triangle_deviation(Minimal_triangle_deviation())
      .visitor([&](const CGAL_tubes::Refinement_iteration_stats&) { ++visited; }));
  CHECK(report.valid);
  CHECK(visited == report.iterations);
  Epick_SM triangles;
  REQUIRE(CGAL_tubes::triangulate_tube_mesh(mesh, triangles, Minimal_triangle_deviation()));
  CHECK_FALSE(CGAL::Polygon_mesh_processing::does_self_intersect(triangles));
}

TEST_CASE("the self-intersection checks use a kernel with exact predicates", "[refine][concepts]")
{
  using CGAL_tubes::internal::Self_intersection_kernel;
  STATIC_REQUIRE(std::is_same<Self_intersection_kernel<Epick>::type, Epick>::value);
  STATIC_REQUIRE(std::is_same<Self_intersection_kernel<SC>::type, Epick>::value);
  STATIC_REQUIRE(std::is_same<Self_intersection_kernel<CGAL::Epeck>::type, CGAL::Epeck>::value);
}

TEST_CASE("regularisation evens out the vertices", "[refine]")
{
  // No data force: the metric part pulls each vertex over the centroid of its neighbours.
  Epick_SM mesh;
  simplex_sphere(mesh, 2);
  perturb(mesh, 0.03, 11);
  auto spread = [](const Epick_SM& m) {
    double s = 0;
    for(const auto& g : all_geometry(m))
      for(double e : g.eps) s += (e - 1.0 / 3) * (e - 1.0 / 3);
    return s;
  };
  const double before = spread(mesh);
  CGAL_tubes::Refinement_parameters p = generic_model_parameters();
  p.iterations = 30;
  CGAL_tubes::refine_tube_mesh(mesh, CGAL_tubes::Null_external_force<Epick>(), p);
  CHECK(spread(mesh) < before / 4);
}

TEST_CASE("alpha, beta and rigidity act in the expected direction", "[refine]")
{
  // Data = a bumpy sphere. More alpha or more rigidity: smoother (lower variance of phi).
  // More beta: closer to the data.
  const Bumpy_sphere_force<Epick> data;
  auto run = [&](double alpha, double beta, std::size_t rigidity) {
    Epick_SM mesh;
    simplex_sphere(mesh, 2);
    CGAL_tubes::Refinement_parameters p = generic_model_parameters();
    p.alpha = alpha;
    p.beta = beta;
    p.rigidity = rigidity;
    p.iterations = 150;
    CGAL_tubes::refine_tube_mesh(mesh, data, p);
    double err = 0;
    for(const auto& x : positions(mesh)) err += data.error(x);
    return std::make_pair(phi_variance(all_geometry(mesh)), err / double(num_vertices(mesh)));
  };
  const auto base = run(0.3, 0.2, 1);
  const auto stiff = run(0.6, 0.2, 1);
  const auto rigid = run(0.3, 0.2, 3);
  const auto greedy = run(0.3, 0.6, 1);
  const auto loose = run(0.3, 0.2, 0); // phi~ = phi: no curvature smoothing at all
  INFO("base " << base.first << " " << base.second << " stiff " << stiff.first << " " << stiff.second
       << " rigid " << rigid.first << " " << rigid.second << " greedy " << greedy.first << " " << greedy.second);
  CHECK(stiff.first < base.first);
  CHECK(rigid.first < base.first);
  CHECK(greedy.second < base.second);
  CHECK(stiff.second > base.second);
  CHECK(loose.first > 2 * base.first);
  CHECK(loose.second < base.second);
}

TEST_CASE("the normal internal force changes the result", "[refine]")
{
  const Bumpy_sphere_force<Epick> data;
  auto run = [&](bool normal) {
    Epick_SM mesh;
    simplex_sphere(mesh, 2);
    CGAL_tubes::Refinement_parameters p = generic_model_parameters();
    p.use_normal_internal_force = normal;
    p.iterations = 100;
    CGAL_tubes::refine_tube_mesh(mesh, data, p);
    return std::make_pair(positions(mesh), phi_variance(all_geometry(mesh)));
  };
  const auto with = run(true), without = run(false);
  double diff = 0;
  for(std::size_t i = 0; i < with.first.size(); ++i)
    diff = std::max(diff, std::sqrt(CGAL::squared_distance(with.first[i], without.first[i])));
  INFO("max difference " << diff << " phi variance with " << with.second << " without " << without.second);
  CHECK(diff > 1e-3);
  CHECK(with.second < without.second); // the shape term smooths
}

TEST_CASE("sequential and parallel runs are identical", "[refine]")
{
  auto run = [](bool parallel) {
    Epick_SM mesh;
    simplex_sphere(mesh, 3); // 1280 vertices: several TBB chunks
    perturb(mesh, 0.01, 5);
    CGAL_tubes::Refinement_parameters p = generic_model_parameters();
    p.parallel = parallel;
    p.iterations = 20;
    p.tolerance = 0;
    CGAL_tubes::refine_tube_mesh(mesh, Bumpy_sphere_force<Epick>(), p);
    return positions(mesh);
  };
  const auto a = run(false), b = run(true);
  REQUIRE(a.size() == b.size());
  std::size_t same = 0;
  for(std::size_t i = 0; i < a.size(); ++i)
    if(a[i].x() == b[i].x() && a[i].y() == b[i].y() && a[i].z() == b[i].z()) ++same;
  CHECK(same == a.size());
}

TEST_CASE("an adversarial force cannot fold or self-intersect the mesh", "[refine][safety]")
{
  // Flattening the sphere onto z = 0 would make the two caps meet; random kicks fold faces.
  Epick_SM mesh;
  simplex_sphere(mesh, 2);
  const auto flatten = [](const Epick::Point_3& p, const Epick::Vector_3&, std::size_t) {
    return Epick::Vector_3(0, 0, -4 * p.z());
  };
  CGAL_tubes::Refinement_parameters p = generic_model_parameters();
  p.iterations = 200;
  p.alpha = 0.05;
  p.beta = 1;
  p.max_step_fraction = 0.5;
  p.check_every = 3;
  const auto r = CGAL_tubes::refine_tube_mesh(mesh, flatten, p);
  INFO("fold back-offs " << r.fold_back_offs << " restored " << r.restored_states << " iterations " << r.iterations);
  CHECK(r.fold_back_offs > 0);
  CHECK(r.restored_states > 0); // both guards were needed (16 and 9 when written)
  CHECK(r.angle_back_offs == 0); // keep_min_angle is off
  CHECK(r.local_restores <= r.restored_states);
  CHECK(r.back_offs == r.fold_back_offs + r.restored_states);
  CHECK(r.valid);
  // The guarantee is on the output's triangulation, which the checks judge: with local restores
  // the flattened caps end closer, and a fan of their non-planar faces may cross (it did here).
  CHECK_FALSE(output_self_intersects(mesh));
  CHECK(all_degree_3(mesh));

  Epick_SM mesh2;
  simplex_sphere(mesh2, 2);
  std::vector<Epick::Vector_3> kick;
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(-1, 1);
  for(std::size_t i = 0; i < num_vertices(mesh2); ++i) kick.emplace_back(u(rng), u(rng), u(rng));
  const auto random_kick = [&](const Epick::Point_3&, const Epick::Vector_3&, std::size_t i) { return kick[i]; };
  p.alpha = 0;
  p.iterations = 40;
  p.check_every = 0; // only the final check
  const auto r2 = CGAL_tubes::refine_tube_mesh(mesh2, random_kick, p);
  CHECK(r2.back_offs > 0);
  CHECK_FALSE(fan_self_intersects(mesh2));
  CHECK_FALSE(output_self_intersects(mesh2));
  std::ostringstream os;
  r2.write_json(os);
  CHECK(os.str().find("\"back_offs\": " + std::to_string(r2.back_offs) + ",") != std::string::npos);
}

TEST_CASE("per-vertex weights and input checks", "[refine]")
{
  Epick_SM mesh;
  simplex_sphere(mesh, 1);
  perturb(mesh, 0.05, 2);
  const auto start = positions(mesh);
  CGAL_tubes::Refinement_parameters p = generic_model_parameters();
  p.alpha_per_vertex.assign(num_vertices(mesh), 0.0);
  p.beta_per_vertex.assign(num_vertices(mesh), 0.0);
  p.gamma = 1;
  p.alpha_per_vertex[7] = 0.5; // only vertex 7 may move
  p.iterations = 5;
  CGAL_tubes::refine_tube_mesh(mesh, Sphere_force<Epick>{1.0}, p);
  const auto end = positions(mesh);
  for(std::size_t i = 0; i < end.size(); ++i)
    if(i == 7) CHECK(end[i] != start[i]);
    else CHECK(end[i] == start[i]);
  p.beta_per_vertex.resize(3);
  CHECK_THROWS_AS(CGAL_tubes::refine_tube_mesh(mesh, Sphere_force<Epick>{1.0}, p), std::invalid_argument);
  // A triangle mesh is not a simplex mesh (degree 6 vertices).
  Epick_SM tri;
  CGAL::make_icosahedron<Epick_SM, Epick::Point_3>(tri);
  CHECK_THROWS_AS(CGAL_tubes::refine_tube_mesh(tri, Sphere_force<Epick>{1.0}), std::invalid_argument);
  // An open mesh is refused too; an empty one is trivially done.
  Epick_SM open = mesh;
  CGAL::Euler::remove_face(halfedge(*faces(open).begin(), open), open);
  CHECK_THROWS_AS(CGAL_tubes::refine_tube_mesh(open, Sphere_force<Epick>{1.0}), std::invalid_argument);
  Epick_SM empty;
  const auto r = CGAL_tubes::refine_tube_mesh(empty, Sphere_force<Epick>{1.0});
  CHECK(r.converged);
  CHECK(r.iterations == 0);
}

TEST_CASE("vertex_point_map is honoured and a visitor can stop", "[refine]")
{
  Epick_SM mesh;
  simplex_sphere(mesh, 1);
  auto other = mesh.add_property_map<Epick_SM::Vertex_index, Epick::Point_3>("v:other").first;
  for(auto v : vertices(mesh)) other[v] = Epick::Point_3(0, 0, 0) + 2 * (mesh.point(v) - CGAL::ORIGIN);
  const auto internal_before = positions(mesh);
  std::size_t calls = 0;
  const auto r = CGAL_tubes::refine_tube_mesh(
    mesh, Sphere_force<Epick>{1.0},
    params::refinement_parameters(generic_model_parameters()).vertex_point_map(other).visitor(
      [&](const CGAL_tubes::Refinement_iteration_stats&) { return ++calls < 3; }));
  CHECK(calls == 3);
  CHECK(r.iterations == 3);
  CHECK_FALSE(r.converged);
  CHECK(positions(mesh) == internal_before);   // the internal points did not move
  double mean = 0;
  for(auto v : vertices(mesh)) mean += std::sqrt((other[v] - CGAL::ORIGIN).squared_length());
  CHECK(mean / double(num_vertices(mesh)) < 2); // the radius-2 copy moved towards radius 1
}

TEST_CASE("each named knob of refine_tube_mesh overrides its member of the seed", "[refine]")
{
  Epick_SM a, b;
  simplex_sphere(a, 1);
  perturb(a, 0.04, 3);
  b = a;
  CGAL_tubes::Refinement_parameters p = generic_model_parameters();
  p.iterations = 7;
  p.alpha = 0.3;
  p.beta = 0.25;
  p.gamma = 0.5;
  p.rigidity = 2;
  p.keep_min_angle = true;
  const auto ra = CGAL_tubes::refine_tube_mesh(a, Sphere_force<Epick>{1.0}, params::refinement_parameters(p));
  const auto rb = CGAL_tubes::refine_tube_mesh(
    b, Sphere_force<Epick>{1.0},
    params::number_of_iterations(7).alpha(0.3).beta(0.25).gamma(0.5).rigidity(std::size_t(2)).keep_min_angle(true)
      .refinement_parameters(generic_model_parameters()));
  CHECK(ra.iterations == rb.iterations);
  CHECK(positions(a) == positions(b));
  // Without parameters: the library's defaults, the pipeline's.
  const CGAL_tubes::Refinement_parameters d;
  const CGAL_tubes::Tube_meshing_parameters pipeline;
  CHECK(d.iterations == pipeline.refinement.iterations);
  CHECK(d.alpha == pipeline.refinement.alpha);
  CHECK(d.keep_min_angle == pipeline.refinement.keep_min_angle);
}

TEMPLATE_TEST_CASE("a straight tube of radius 0.8 converges to the ideal radius 1", "[refine][centerline]",
                   Epick_SM, Epick_PH, SC_SM)
{
  using K = Kernel_of<TestType>;
  CGAL_tubes::Centerline_graph<K> g;
  const double length = 6;
  const auto a = add_vertex(g), b = add_vertex(g);
  g[a].point = typename K::Point_3(0, 0, 0);
  g[b].point = typename K::Point_3(0, 0, length);
  g[a].radius = g[b].radius = 1;
  add_edge(a, b, g);
  const auto topo = CGAL_tubes::make_centerline_topology(g, CGAL_tubes::centerline_point_map(g),
                                                         CGAL_tubes::centerline_radius_map(g));
  REQUIRE(topo.links.size() == 1);
  TestType mesh;
  simplex_tube(mesh, 16, 17, length, 0.8);
  const std::size_t nv = num_vertices(mesh);
  const CGAL_tubes::Centerline_external_force<K> force(topo);
  const auto report = CGAL_tubes::refine_tube_mesh(mesh, force, generic_model_parameters());
  INFO("iterations " << report.iterations << " converged " << report.converged);
  double mean = 0, worst = 0;
  std::size_t n = 0;
  for(const auto& p : positions(mesh))
    if(p.z() > 0.25 * length && p.z() < 0.75 * length)
    {
      const double r = std::hypot(p.x(), p.y());
      mean += r;
      worst = std::max(worst, std::abs(r - 1));
      ++n;
    }
  REQUIRE(n > 0);
  mean /= double(n);
  INFO("mean radius " << mean << " worst " << worst);
  CHECK(mean == Approx(1).margin(0.01));
  CHECK(worst < 0.03);
  CHECK(num_vertices(mesh) == nv);
  CHECK(all_degree_3(mesh));
  CHECK_FALSE(fan_self_intersects(mesh));
  CHECK_FALSE(output_self_intersects(mesh));
  // The normal-only variant moves the side the same way.
  TestType mesh2;
  simplex_tube(mesh2, 16, 17, length, 0.8);
  CGAL_tubes::refine_tube_mesh(mesh2, CGAL_tubes::Centerline_external_force<K>(topo, true),
                               generic_model_parameters());
  double mean2 = 0;
  std::size_t n2 = 0;
  for(const auto& p : positions(mesh2))
    if(p.z() > 0.25 * length && p.z() < 0.75 * length) { mean2 += std::hypot(p.x(), p.y()); ++n2; }
  CHECK(mean2 / double(n2) == Approx(1).margin(0.02));
}

TEST_CASE("the surface fit lets a tube's facets straddle the ideal surface", "[refine][centerline]")
{
  // A straight tube of 8-vertex rings: with its vertices on the ideal surface (pinned), every
  // facet lies inside it; the fit lifts the vertices so that the facets straddle it, and the mean
  // deviation of the surface (not of the vertices) drops. Sequential and TBB runs agree exactly.
  CGAL_tubes::Centerline_graph<Epick> g;
  const double length = 6;
  const auto a = add_vertex(g), b = add_vertex(g);
  g[a].point = Epick::Point_3(0, 0, 0);
  g[b].point = Epick::Point_3(0, 0, length);
  g[a].radius = g[b].radius = 1;
  add_edge(a, b, g);
  const auto topo = CGAL_tubes::make_centerline_topology(g, CGAL_tubes::centerline_point_map(g),
                                                         CGAL_tubes::centerline_radius_map(g));
  const auto ideal = std::make_shared<const CGAL_tubes::Ideal_tube_surface<Epick>>(topo);
  auto run = [&](bool fit, bool parallel, double& mean_radius) {
    Epick_SM mesh;
    simplex_tube(mesh, 8, 13, length, 1.0);
    CGAL_tubes::Centerline_external_force<Epick> force(ideal, true);
    force.set_surface_fit(fit);
    CGAL_tubes::Refinement_parameters p = generic_model_parameters();
    p.alpha = 0;
    p.beta = 0.5;
    p.gamma = 0.4;
    p.parallel = parallel;
    const auto r = CGAL_tubes::refine_tube_mesh(mesh, force, p);
    CHECK(r.valid);
    CHECK(r.converged);
    mean_radius = 0;
    std::size_t n = 0;
    for(const auto& q : positions(mesh))
      if(q.z() > 0.25 * length && q.z() < 0.75 * length) { mean_radius += std::hypot(q.x(), q.y()); ++n; }
    mean_radius /= double(n);
    Epick_SM tm;
    REQUIRE(CGAL_tubes::triangulate_tube_mesh(mesh, tm));
    return std::make_pair(CGAL_tubes::compute_tube_accuracy(tm, *ideal, 20000), positions(mesh));
  };
  double r_pinned = 0, r_fit = 0, r_fit_parallel = 0;
  const auto pinned = run(false, false, r_pinned);
  const auto fit = run(true, false, r_fit);
  const auto fit_parallel = run(true, true, r_fit_parallel);
  INFO("mean vertex radius pinned " << r_pinned << " fit " << r_fit << "; mean deviation pinned "
       << pinned.first.mesh_to_ideal_rel.mean << " / " << pinned.first.ideal_to_mesh_rel.mean << " fit "
       << fit.first.mesh_to_ideal_rel.mean << " / " << fit.first.ideal_to_mesh_rel.mean);
  CHECK(r_pinned == Approx(1).margin(0.005));
  // The chords of an 8-gon sag by 1 - cos(22.5 deg) = 0.076: straddling lifts the vertices by
  // several percent, but never past that sag.
  CHECK(r_fit > 1.02);
  CHECK(r_fit < 1.076);
  CHECK(fit.first.mesh_to_ideal_rel.mean < 0.7 * pinned.first.mesh_to_ideal_rel.mean);
  CHECK(fit.first.ideal_to_mesh_rel.mean < 0.7 * pinned.first.ideal_to_mesh_rel.mean);
  CHECK(fit.second == fit_parallel.second);
}

namespace {
// A fixture through the pipeline with `p` (by default refined as the command line does it).
CGAL_tubes::Tube_meshing_report mesh_fixture(const std::string& name, CGAL_tubes::Tube_meshing_parameters p, Epick_SM& mesh)
{
  const auto fx = fixtures::make<Epick>(name);
  const auto topo = CGAL_tubes::make_centerline_topology(fx.graph, CGAL_tubes::centerline_point_map(fx.graph),
                                                         CGAL_tubes::centerline_radius_map(fx.graph), fx.roots);
  Epick_SM triangles;
  return CGAL_tubes::make_tube_mesh(topo, mesh, triangles, p);
}
} // namespace

TEST_CASE("the default refinement of the furcation suite: valid, converged, closer, no thinner triangle", "[refine][pipeline]")
{
  // Stage 0 + 1 + 2 through the pipeline with its defaults (what the command line runs), on every
  // fixture of the suite: the compact targets of the refinement issue for the mean (0.03) and the
  // 95th percentile (0.10) and the maximum (0.30), in the larger of the two directions; the
  // output's diagonals follow the ideal surface, and the validation judged those triangles.
  const std::string name = GENERATE(from_range(fixtures::names()));
  INFO("fixture " << name);
  Epick_SM mesh;
  const auto report = mesh_fixture(name, CGAL_tubes::Tube_meshing_parameters(), mesh);
  REQUIRE(report.refined);
  REQUIRE(report.has_initial_accuracy);
  const auto& a0 = report.initial_accuracy;
  const auto& a1 = report.accuracy;
  INFO("mesh->ideal mean " << a0.mesh_to_ideal_rel.mean << " -> " << a1.mesh_to_ideal_rel.mean << ", p95 "
       << a0.mesh_to_ideal_rel.p95 << " -> " << a1.mesh_to_ideal_rel.p95 << "; ideal->mesh mean "
       << a0.ideal_to_mesh_rel.mean << " -> " << a1.ideal_to_mesh_rel.mean << ", p95 " << a0.ideal_to_mesh_rel.p95
       << " -> " << a1.ideal_to_mesh_rel.p95 << "; iterations " << report.refinement.iterations << "; min angle "
       << report.initial_min_triangle_angle << " -> " << report.validation.min_triangle_angle);
  CHECK(report.valid());
  CHECK(report.refinement.valid);
  CHECK(report.refinement.converged);
  CHECK(a1.mesh_to_ideal_rel.mean < a0.mesh_to_ideal_rel.mean);
  CHECK(a1.ideal_to_mesh_rel.mean < a0.ideal_to_mesh_rel.mean);
  CHECK(a1.mean_rel() <= 0.03);
  CHECK(std::max(a1.mesh_to_ideal_rel.p95, a1.ideal_to_mesh_rel.p95) <= 0.10);
  CHECK(std::max(a1.mesh_to_ideal_rel.max, a1.ideal_to_mesh_rel.max) <= 0.30);
  CHECK(report.triangulation == "near_surface");
  CHECK(report.validation.min_triangle_angle >= report.initial_min_triangle_angle - 1e-9);
  CHECK(report.refinement.min_angle == Approx(report.validation.min_triangle_angle).margin(1e-6));
  CHECK(all_degree_3(mesh));
  CHECK(CGAL::is_closed(mesh));
}

TEST_CASE("the fine preset refined: mean <= 0.01 and p95 <= 0.04 on the furcation suite", "[refine][pipeline][fine]")
{
  // The refinement issue's fine targets, on every fixture (about 20 s in all).
  const std::string name = GENERATE(from_range(fixtures::names()));
  INFO("fixture " << name);
  Epick_SM mesh;
  const auto report = mesh_fixture(name, CGAL_tubes::tube_meshing_preset("fine"), mesh);
  const auto& a = report.accuracy;
  INFO("mean " << a.mean_rel() << " p95 " << std::max(a.mesh_to_ideal_rel.p95, a.ideal_to_mesh_rel.p95)
       << " iterations " << report.refinement.iterations);
  CHECK(report.valid());
  CHECK(report.refinement.converged);
  CHECK(a.mean_rel() <= 0.01);
  CHECK(std::max(a.mesh_to_ideal_rel.p95, a.ideal_to_mesh_rel.p95) <= 0.04);
  CHECK(report.validation.min_triangle_angle >= report.initial_min_triangle_angle - 1e-9);
}

TEST_CASE("diagonals near the surface: closer output, same minimum angle, schedule-independent", "[refine][pipeline][triangulate]")
{
  // fan8_coplanar refined: eight branches in a plane, whose neighbours meet in concave creases
  // that shape-only diagonals bridge (doc/benchmarks.md: max 0.58 radii on one such triangle).
  Epick_SM mesh;
  const auto report = mesh_fixture("fan8_coplanar", CGAL_tubes::Tube_meshing_parameters(), mesh);
  REQUIRE(report.valid());
  const auto fx = fixtures::make<Epick>("fan8_coplanar");
  const auto topo = CGAL_tubes::make_centerline_topology(fx.graph, CGAL_tubes::centerline_point_map(fx.graph),
                                                         CGAL_tubes::centerline_radius_map(fx.graph), fx.roots);
  const CGAL_tubes::Ideal_tube_surface<Epick> ideal(topo);
  const CGAL_tubes::Ideal_surface_triangle_deviation<Epick> deviation(ideal);
  Epick_SM shape, near;
  REQUIRE(CGAL_tubes::triangulate_tube_mesh(mesh, shape));
  REQUIRE(CGAL_tubes::triangulate_tube_mesh(mesh, near, deviation));
  CHECK(num_faces(near) == num_faces(shape));
  const auto a_shape = CGAL_tubes::compute_tube_accuracy(shape, ideal, 20000, 0);
  const auto a_near = CGAL_tubes::compute_tube_accuracy(near, ideal, 20000, 0);
  INFO("shape-only mean " << a_shape.mean_rel() << " max " << a_shape.mesh_to_ideal_rel.max << "; near mean "
       << a_near.mean_rel() << " max " << a_near.mesh_to_ideal_rel.max);
  CHECK(a_near.mean_rel() < 0.9 * a_shape.mean_rel());
  CHECK(a_near.mesh_to_ideal_rel.max < a_shape.mesh_to_ideal_rel.max);
  const auto v_shape = CGAL_tubes::validate_tube_mesh(mesh, 1), v_near = CGAL_tubes::validate_tube_mesh(mesh, 1, deviation);
  CHECK(v_near.valid());
  CHECK(v_near.min_triangle_angle == Approx(v_shape.min_triangle_angle).margin(1e-9));
  CHECK(report.validation.min_triangle_angle == Approx(v_near.min_triangle_angle).margin(1e-9));
  // The pipeline's triangles are these very ones.
  std::vector<std::array<double, 3>> x;
  for(auto v : vertices(mesh)) x.push_back({mesh.point(v).x(), mesh.point(v).y(), mesh.point(v).z()});
  std::vector<std::vector<std::size_t>> polygons;
  for(auto f : faces(mesh))
  {
    polygons.emplace_back();
    for(auto v : CGAL::vertices_around_face(halfedge(f, mesh), mesh)) polygons.back().push_back(std::size_t(v));
  }
  std::vector<std::size_t> face_seq, face_par;
  const auto seq = CGAL_tubes::internal::triangulate_faces_near_surface(x, polygons, deviation, false, face_seq);
  const auto par = CGAL_tubes::internal::triangulate_faces_near_surface(x, polygons, deviation, true, face_par);
  CHECK(seq == par);
  CHECK(face_seq == face_par);
  std::size_t t = 0;
  bool same = true;
  for(auto f : faces(near))
  {
    std::array<std::size_t, 3> tri;
    int k = 0;
    for(auto v : CGAL::vertices_around_face(halfedge(f, near), near)) tri[k++] = std::size_t(v);
    // add_face keeps the given cyclic order, possibly rotated
    const auto& e = seq[t++];
    bool match = false;
    for(int r = 0; r < 3; ++r) match = match || (tri[r] == e[0] && tri[(r + 1) % 3] == e[1] && tri[(r + 2) % 3] == e[2]);
    same = same && match;
  }
  CHECK(same);
}

namespace {
// The pipeline as the command line runs it (its defaults), with `configure` applied.
template <typename Topology, typename Configure>
CGAL_tubes::Tube_meshing_report run_command_line_pipeline(const Topology& topo, const Configure& configure)
{
  CGAL_tubes::Tube_meshing_parameters p;
  configure(p);
  Epick_SM mesh, triangles;
  return CGAL_tubes::make_tube_mesh(topo, mesh, triangles, p);
}
} // namespace

TEST_CASE("keep_min_angle holds back the vertices of faces getting thinner than the input's", "[refine][pipeline]")
{
  // close_furcations: the fit alone thins a junction triangle (about 2.1 -> 1.1 degrees).
  const auto fx = fixtures::make<Epick>("close_furcations");
  const auto topo = CGAL_tubes::make_centerline_topology(fx.graph, CGAL_tubes::centerline_point_map(fx.graph),
                                                         CGAL_tubes::centerline_radius_map(fx.graph), fx.roots);
  auto run = [&](bool keep) {
    return run_command_line_pipeline(topo, [&](CGAL_tubes::Tube_meshing_parameters& p) {
      p.refinement.keep_min_angle = keep;
      p.compute_accuracy = false;
    });
  };
  const auto loose = run(false), kept = run(true);
  INFO("min angle " << loose.initial_min_triangle_angle << " -> " << loose.validation.min_triangle_angle
       << " without, " << kept.validation.min_triangle_angle << " with (" << kept.refinement.angle_back_offs
       << " rounds of held-back steps, " << kept.refinement.angle_restored_vertices << " vertices moved back)");
  CHECK(loose.valid());
  CHECK(kept.valid());
  CHECK(loose.validation.min_triangle_angle < loose.initial_min_triangle_angle - 0.5);
  CHECK(kept.validation.min_triangle_angle >= kept.initial_min_triangle_angle - 1e-9);
  CHECK(kept.refinement.angle_back_offs + kept.refinement.angle_restored_vertices > 0);
  CHECK(loose.refinement.angle_back_offs == 0);
  CHECK(loose.refinement.angle_restored_vertices == 0);
}

TEST_CASE("the default refinement keeps 200 random trees valid and within the compact targets",
          "[refine][pipeline][random]")
{
  std::size_t converged = 0;
  double worst_p95 = 0, worst_max = 0;
  for(int seed = 1; seed <= 200; ++seed)
  {
    const std::string name = "random_" + std::to_string(seed);
    INFO(name);
    const auto fx = fixtures::make<Epick>(name);
    const auto topo = CGAL_tubes::make_centerline_topology(fx.graph, CGAL_tubes::centerline_point_map(fx.graph),
                                                           CGAL_tubes::centerline_radius_map(fx.graph), fx.roots);
    const auto report = run_command_line_pipeline(topo, [](CGAL_tubes::Tube_meshing_parameters&) {});
    for(const std::string& f : report.validation.failed_checks()) INFO("failed check: " << f);
    CHECK(report.valid());
    CHECK(report.refinement.valid);
    // The refinement issue's targets at the compact resolution, both directions.
    const auto& a = report.accuracy;
    const double mean = std::max(a.mesh_to_ideal_rel.mean, a.ideal_to_mesh_rel.mean);
    const double p95 = std::max(a.mesh_to_ideal_rel.p95, a.ideal_to_mesh_rel.p95);
    const double max = std::max(a.mesh_to_ideal_rel.max, a.ideal_to_mesh_rel.max);
    INFO("mean " << mean << " p95 " << p95 << " max " << max);
    CHECK(mean <= 0.03);
    CHECK(p95 <= 0.10);
    CHECK(max <= 0.30);
    // Closer than the initial mesh in both directions.
    REQUIRE(report.has_initial_accuracy);
    CHECK(a.mesh_to_ideal_rel.mean < report.initial_accuracy.mesh_to_ideal_rel.mean);
    CHECK(a.ideal_to_mesh_rel.mean < report.initial_accuracy.ideal_to_mesh_rel.mean);
    worst_p95 = std::max(worst_p95, p95);
    worst_max = std::max(worst_max, max);
    // 1e-9 degrees: the refinement and the validation compute angles by different formulas.
    CHECK(report.validation.min_triangle_angle >= report.initial_min_triangle_angle - 1e-9);
    if(report.refinement.converged) ++converged;
  }
  INFO("worst p95 " << worst_p95 << ", worst max " << worst_max);
  CHECK(converged == 200);
}

TEST_CASE("local restores keep the progress away from a self-intersection", "[refine][pipeline][data]")
{
  // chaste_top_of_tree (an airway tree of the shared data): nearly every self-intersection check
  // of its refinement fails somewhere. Putting the whole mesh back and halving every step each
  // time left it far from the surface; putting back only the vertices around the intersecting
  // triangles lets the rest converge.
  const std::string path = std::string(CGAL_TUBES_SHARED_DATA) + "/vessels/chaste_top_of_tree.node";
  if(!std::filesystem::exists(path))
  {
    WARN(path << " absent: skipped");
    return;
  }
  const auto in = CGAL_tubes::IO::read_node_edge<Epick>(path);
  const auto topo = CGAL_tubes::make_centerline_topology(in.graph, CGAL_tubes::centerline_point_map(in.graph),
                                                         CGAL_tubes::centerline_radius_map(in.graph), in.roots);
  auto run = [&](bool local) {
    return run_command_line_pipeline(topo, [&](CGAL_tubes::Tube_meshing_parameters& p) {
      p.refinement.local_restores = local;
    });
  };
  const auto global = run(false), local = run(true);
  INFO("mean " << global.initial_accuracy.mean_rel() << " -> " << global.accuracy.mean_rel() << " with global restores ("
       << global.refinement.restored_states << "), " << local.accuracy.mean_rel() << " with local ones ("
       << local.refinement.local_restores << " of " << local.refinement.restored_states << ")");
  CHECK(global.valid());
  CHECK(local.valid());
  CHECK(global.refinement.local_restores == 0);
  CHECK(global.refinement.restored_states > 0);
  CHECK(local.refinement.local_restores > 0);
  CHECK(local.refinement.local_restores <= local.refinement.restored_states);
  CHECK(local.accuracy.mean_rel() < 0.8 * global.accuracy.mean_rel());
  CHECK(local.validation.min_triangle_angle >= local.initial_min_triangle_angle - 1e-9);
}

TEST_CASE("Delingette's default weights keep stage-1 meshes valid and their topology", "[refine][pipeline]")
{
  const std::string name = GENERATE(as<std::string>{}, "y_symmetric", "furcation8");
  INFO("fixture " << name);
  const auto fx = fixtures::make<Epick>(name);
  auto topo = CGAL_tubes::make_centerline_topology(fx.graph, CGAL_tubes::centerline_point_map(fx.graph),
                                                   CGAL_tubes::centerline_radius_map(fx.graph), fx.roots);
  const auto ideal = std::make_shared<const CGAL_tubes::Ideal_tube_surface<Epick>>(topo);
  // The paper's thinning (intersecting cross-sections only), as this test was written for.
  CGAL_tubes::Thinning_parameters paper_thinning;
  paper_thinning.min_spacing_factor = 0;
  paper_thinning.merge_close_furcations = 0;
  CGAL_tubes::thin_centerline(topo, params::thinning_parameters(paper_thinning));
  Epick_SM mesh;
  REQUIRE(CGAL_tubes::make_initial_tube_mesh(topo, mesh).ok());
  const std::size_t nv = num_vertices(mesh), nf = num_faces(mesh);
  const auto r = CGAL_tubes::refine_tube_mesh(mesh, CGAL_tubes::Centerline_external_force<Epick>(ideal),
                                              generic_model_parameters());
  CHECK(r.valid);
  CHECK(num_vertices(mesh) == nv);
  CHECK(num_faces(mesh) == nf);
  CHECK(all_degree_3(mesh));
  CHECK(CGAL::is_closed(mesh));
  CHECK_FALSE(output_self_intersects(mesh));
}

TEST_CASE("refinement leaves an already self-intersecting mesh unmoved unless its overlaps are allowed",
          "[refinement][safety][overlap]")
{
  // Two straight tubes crossing at the origin, as two trees: the initial mesh intersects itself
  // where the input overlaps. Without `refine_overlaps` no step could be checked against new
  // intersections; with it (the default), the intersections across the crossing are allowed.
  const auto g = fixtures::polyline_graph<Epick>({{{-5, 0, 0, 1}, {0, 0, 0, 1}, {5, 0, 0, 1}},
                                                   {{0, -5, 0.2, 1}, {0, 0, 0.2, 1}, {0, 5, 0.2, 1}}});
  const auto topo = CGAL_tubes::make_centerline_topology(g, CGAL_tubes::centerline_point_map(g),
                                                         CGAL_tubes::centerline_radius_map(g));
  CGAL_tubes::Tube_meshing_parameters p;
  p.compute_accuracy = false;
  p.refine_overlaps = false;
  p.unite_overlaps = false; // the refusal: the union is tested in test_union
  Epick_SM initial, refined, triangles;
  CGAL_tubes::make_tube_mesh(topo, initial, triangles, p);
  p.refinement.iterations = 10;
  const auto report = CGAL_tubes::make_tube_mesh(topo, refined, triangles, p);
  CHECK(report.status == CGAL_tubes::Tube_meshing_status::CROSSING_BRANCHES);
  CHECK(report.refinement.input_self_intersects);
  CHECK_FALSE(report.refinement.valid);
  CHECK(report.refinement.iterations == 0);
  REQUIRE(num_vertices(initial) == num_vertices(refined));
  auto a = initial.vertices().begin();
  for(auto v : refined.vertices()) CHECK(refined.point(v) == initial.point(*a++));

  p.refine_overlaps = true;
  const auto allowed = CGAL_tubes::make_tube_mesh(topo, refined, triangles, p);
  CHECK(allowed.status == CGAL_tubes::Tube_meshing_status::CROSSING_BRANCHES); // no union yet
  CHECK_FALSE(allowed.refinement.input_self_intersects);
  CHECK(allowed.refinement.valid);
  CHECK(allowed.refinement.iterations == 10);
  CHECK(allowed.refinement.initial_allowed_intersections > 0);
  CHECK(allowed.refinement.allowed_intersections > 0);
  CHECK(allowed.crossing_links == std::vector<std::pair<std::size_t, std::size_t>>{{0, 1}});
}

namespace {
// A stage-1 mesh that intersects itself where the input's tubes overlap: the mesh, the label of
// each polygon (in `faces(mesh)` order) and the ideal surface of the unthinned input.
struct Crossing_tubes
{
  std::shared_ptr<const CGAL_tubes::Ideal_tube_surface<Epick>> ideal;
  Epick_SM mesh;
  std::vector<CGAL_tubes::Tube_face_label> label;
  int last_link = -1;

  // The bifurcation y_symmetric, one of whose branches a second tree (a straight tube of radius
  // 0.6 along y) crosses at `crossing()`.
  static Crossing_tubes crossed_y()
  {
    fixtures::detail::Builder<Epick> b("crossed_y");
    fixtures::detail::add_y(b, {0, 0, -8});
    b.straight(b.root({2.1, -6, 3.4}, 0.6), {2.1, 6, 3.4}, 0.6);
    const auto fx = b.done(2, 4, {2});
    return Crossing_tubes(fx.graph, fx.roots);
  }
  static Epick::Point_3 crossing() { return {2.1, 0, 3.4}; }

  // Two straight tubes of radius 1 crossing at the origin, 0.2 apart in z, as two trees.
  static Crossing_tubes x()
  {
    const auto g = fixtures::polyline_graph<Epick>({{{-6, 0, 0, 1}, {-3, 0, 0, 1}, {0, 0, 0, 1}, {3, 0, 0, 1}, {6, 0, 0, 1}},
                                                     {{0, -6, 0.2, 1}, {0, -3, 0.2, 1}, {0, 0, 0.2, 1}, {0, 3, 0.2, 1}, {0, 6, 0.2, 1}}});
    return Crossing_tubes(g, {});
  }

  template <typename Graph>
  Crossing_tubes(const Graph& g, const std::vector<std::size_t>& roots)
  {
    auto topo = CGAL_tubes::make_centerline_topology(g, CGAL_tubes::centerline_point_map(g),
                                                     CGAL_tubes::centerline_radius_map(g), roots);
    ideal = std::make_shared<const CGAL_tubes::Ideal_tube_surface<Epick>>(topo);
    CGAL_tubes::thin_centerline(topo);
    last_link = int(topo.links.size()) - 1;
    auto labels = get(CGAL::dynamic_face_property_t<CGAL_tubes::Tube_face_label>(), mesh);
    REQUIRE(CGAL_tubes::make_initial_tube_mesh(topo, mesh, params::face_patch_map(labels)).ok());
    for(auto f : faces(mesh)) label.push_back(get(labels, f));
  }

  // The force of the pipeline: along the normal, fitting the surface to the ideal one.
  CGAL_tubes::Centerline_external_force<Epick> force() const
  {
    CGAL_tubes::Centerline_external_force<Epick> f(ideal, true);
    f.set_surface_fit(true);
    return f;
  }

  // A face of the second tree (a single link: the last one) and a face of the first may intersect.
  CGAL_tubes::internal::Allowed_self_intersections across_trees() const
  {
    return [this](std::size_t a, std::size_t b) { return (label[a].link == last_link) != (label[b].link == last_link); };
  }
};

// The intersecting polygon pairs of the shape-only output triangulation.
std::vector<std::pair<std::size_t, std::size_t>> intersecting_polygon_pairs(const Epick_SM& mesh)
{
  return CGAL_tubes::internal::output_self_intersections(mesh, get(CGAL::vertex_point, mesh), true).polygon_pairs();
}

// The accuracy of the output's triangles whose corners all pass `keep`, from mesh to ideal
// surface (the other direction needs the whole mesh).
template <typename Keep>
CGAL_tubes::Tube_accuracy accuracy_where(const Epick_SM& mesh, const CGAL_tubes::Ideal_tube_surface<Epick>& ideal,
                                         const Keep& keep)
{
  Epick_SM tm, part;
  REQUIRE(CGAL_tubes::triangulate_tube_mesh(mesh, tm));
  std::map<Epick_SM::Vertex_index, Epick_SM::Vertex_index> copy;
  for(auto f : faces(tm))
  {
    std::vector<Epick_SM::Vertex_index> corners;
    for(auto v : CGAL::vertices_around_face(halfedge(f, tm), tm)) corners.push_back(v);
    if(!std::all_of(corners.begin(), corners.end(), [&](Epick_SM::Vertex_index v) { return keep(tm.point(v)); }))
      continue;
    for(auto& v : corners)
    {
      auto it = copy.find(v);
      if(it == copy.end()) it = copy.emplace(v, part.add_vertex(tm.point(v))).first;
      v = it->second;
    }
    part.add_face(corners);
  }
  REQUIRE(num_faces(part) > 0);
  return CGAL_tubes::compute_tube_accuracy(part, ideal);
}

CGAL_tubes::Tube_accuracy whole_accuracy(const Epick_SM& mesh, const CGAL_tubes::Ideal_tube_surface<Epick>& ideal)
{
  Epick_SM tm;
  REQUIRE(CGAL_tubes::triangulate_tube_mesh(mesh, tm));
  return CGAL_tubes::compute_tube_accuracy(tm, ideal);
}
} // namespace

TEST_CASE("refinement of crossing tubes where their intersections are allowed", "[refine][overlap]")
{
  Crossing_tubes x = Crossing_tubes::crossed_y();
  const std::vector<Epick::Point_3> initial = positions(x.mesh);
  const auto away = [](const Epick::Point_3& p) {
    return CGAL::squared_distance(p, Crossing_tubes::crossing()) > 2.5 * 2.5;
  };
  const auto before = accuracy_where(x.mesh, *x.ideal, away);
  const auto whole_before = whole_accuracy(x.mesh, *x.ideal);

  // Without a predicate, today's behaviour: the mesh intersects itself, nothing moves.
  Epick_SM unmoved = x.mesh;
  const auto r0 = CGAL_tubes::refine_tube_mesh(unmoved, x.force());
  CHECK(r0.input_self_intersects);
  CHECK(r0.iterations == 0);
  CHECK(r0.initial_allowed_intersections == 0);
  CHECK(positions(unmoved) == initial);

  // Allowed across the trees: refined, and only allowed pairs intersect in the result. Away from
  // the crossing it gets as close as the bifurcation alone (0.016 -> 0.013 when written); the
  // ideal surface is as close everywhere, the crossing included (the other direction counts the
  // walls inside the other tube, which the union removes).
  const auto allowed = x.across_trees();
  const auto r = CGAL_tubes::refine_tube_mesh(x.mesh, x.force(), params::allowed_self_intersections(allowed));
  const auto after = accuracy_where(x.mesh, *x.ideal, away);
  const auto whole_after = whole_accuracy(x.mesh, *x.ideal);
  INFO("iterations " << r.iterations << ", allowed pairs " << r.initial_allowed_intersections << " -> "
       << r.allowed_intersections << "; away from the crossing, mesh->ideal mean " << before.mesh_to_ideal_rel.mean
       << " -> " << after.mesh_to_ideal_rel.mean << ", p95 " << before.mesh_to_ideal_rel.p95 << " -> "
       << after.mesh_to_ideal_rel.p95 << "; ideal->mesh mean " << whole_before.ideal_to_mesh_rel.mean << " -> "
       << whole_after.ideal_to_mesh_rel.mean << ", p95 " << whole_before.ideal_to_mesh_rel.p95 << " -> "
       << whole_after.ideal_to_mesh_rel.p95);
  CHECK_FALSE(r.input_self_intersects);
  CHECK(r.valid);
  CHECK(r.iterations > 0);
  CHECK(r.converged);
  CHECK(r.initial_allowed_intersections > 0);
  const auto pairs = intersecting_polygon_pairs(x.mesh);
  CHECK(pairs.size() == r.allowed_intersections);
  for(const auto& pp : pairs) CHECK(allowed(pp.first, pp.second));
  CHECK(after.mesh_to_ideal_rel.mean < 0.9 * before.mesh_to_ideal_rel.mean);
  CHECK(after.mesh_to_ideal_rel.p95 < 0.9 * before.mesh_to_ideal_rel.p95);
  CHECK(whole_after.ideal_to_mesh_rel.mean < 0.9 * whole_before.ideal_to_mesh_rel.mean);
  CHECK(after.mesh_to_ideal_rel.mean <= 0.03);
  CHECK(after.mesh_to_ideal_rel.p95 <= 0.10);
  CHECK(whole_after.ideal_to_mesh_rel.mean <= 0.03);
  CHECK(whole_after.ideal_to_mesh_rel.p95 <= 0.10);
  CHECK(all_degree_3(x.mesh));
  CHECK(CGAL::is_closed(x.mesh));
  std::ostringstream os;
  r.write_json(os);
  CHECK(os.str().find("\"allowed_intersections\": " + std::to_string(r.allowed_intersections)) != std::string::npos);
}

TEST_CASE("a predicate that allows nothing guards as strictly as none", "[refine][overlap][safety]")
{
  // The adversarial flattening of a sphere needs restores; with every intersection refused by a
  // predicate (the path that lists every pair), each decision and so each position is the same.
  const auto flatten = [](const Epick::Point_3& p, const Epick::Vector_3&, std::size_t) {
    return Epick::Vector_3(0, 0, -4 * p.z());
  };
  CGAL_tubes::Refinement_parameters p = generic_model_parameters();
  p.iterations = 60;
  p.alpha = 0.05;
  p.beta = 1;
  p.max_step_fraction = 0.5;
  p.check_every = 3;
  Epick_SM none, nothing;
  simplex_sphere(none, 2);
  simplex_sphere(nothing, 2);
  const auto r0 = CGAL_tubes::refine_tube_mesh(none, flatten, p);
  const CGAL_tubes::internal::Allowed_self_intersections refuse_all = [](std::size_t, std::size_t) { return false; };
  const auto r1 = CGAL_tubes::refine_tube_mesh(nothing, flatten, params::refinement_parameters(p).allowed_self_intersections(refuse_all));
  CHECK(r0.restored_states > 0);
  CHECK(r1.restored_states == r0.restored_states);
  CHECK(r1.local_restores == r0.local_restores);
  CHECK(r1.iterations == r0.iterations);
  CHECK(r1.allowed_intersections == 0);
  CHECK(r1.valid);
  CHECK(positions(nothing) == positions(none));
  CHECK_FALSE(output_self_intersects(nothing));
}

TEST_CASE("the refinement's self-intersection check re-tests what moved and answers as a whole test", "[refine][safety]")
{
  // One checks object sees a sequence of states, each re-tested against the last (only the polygons
  // with a moved vertex); a fresh object tests each state whole (CGAL's test of every triangle).
  Epick_SM mesh;
  simplex_sphere(mesh, 2);
  std::vector<Epick_SM::Vertex_index> verts;
  const auto a = CGAL_tubes::internal::simplex_mesh_arrays(mesh, get(CGAL::vertex_point, mesh), verts);
  using Checks = CGAL_tubes::internal::Refinement_checks<Epick, CGAL_tubes::internal::Shape_only_output>;
  const CGAL_tubes::internal::Output_deviation<CGAL_tubes::internal::Shape_only_output> shape;
  const CGAL_tubes::internal::Allowed_self_intersections all = [](std::size_t, std::size_t) { return true; };
  Checks incremental(a.points.size(), a.faces, shape), incremental_allowing(a.points.size(), a.faces, shape, all);
  const auto whole = [&](const std::vector<Epick::Point_3>& x, std::vector<std::size_t>& faces) {
    return Checks(a.points.size(), a.faces, shape).intersecting_faces(x, faces);
  };
  const auto allowed_pairs = [&](const std::vector<Epick::Point_3>& x) {
    std::size_t n = 0;
    Checks(a.points.size(), a.faces, shape, all).self_intersects(x, &n);
    return n;
  };
  std::vector<Epick::Point_3> x = a.points;
  std::vector<std::size_t> got, expected;
  std::size_t n = 0;
  CHECK_FALSE(incremental.intersecting_faces(x, got));
  CHECK_FALSE(incremental_allowing.self_intersects(x, &n));
  CHECK(n == 0);
  // One vertex pushed through the far side of the sphere: its three faces cross others.
  x[0] = Epick::Point_3(-1.5 * x[0].x(), -1.5 * x[0].y(), -1.5 * x[0].z());
  REQUIRE(whole(x, expected));
  CHECK(incremental.intersecting_faces(x, got));
  CHECK(got == expected);
  CHECK_FALSE(incremental_allowing.self_intersects(x, &n));
  CHECK(n == allowed_pairs(x));
  CHECK(n > 0);
  // Another vertex nudged: the pairs of the first stay known from the last test.
  x[7] = x[7] + 0.01 * (x[7] - CGAL::ORIGIN);
  REQUIRE(whole(x, expected));
  CHECK(incremental.intersecting_faces(x, got));
  CHECK(got == expected);
  CHECK_FALSE(incremental_allowing.self_intersects(x, &n));
  CHECK(n == allowed_pairs(x));
  // Back in place: free again.
  x[0] = a.points[0];
  CHECK_FALSE(incremental.intersecting_faces(x, got));
  CHECK(got.empty());
  CHECK_FALSE(incremental_allowing.self_intersects(x, &n));
  CHECK(n == 0);
}

TEST_CASE("allowing one link pair still refuses the intersections a step creates elsewhere", "[refine][overlap][safety]")
{
  // Squashing both tubes towards z = 0.1 makes each tube's top meet its own bottom. Allowing
  // every pair of distinct polygons lets those intersections in (the force does create them);
  // allowing only the pairs across the two tubes refuses them, so the result keeps those alone.
  const auto squash = [](const Epick::Point_3& p, const Epick::Vector_3&, std::size_t) {
    return Epick::Vector_3(0, 0, -4 * (p.z() - 0.1));
  };
  CGAL_tubes::Refinement_parameters p = generic_model_parameters();
  p.iterations = 30;
  p.alpha = 0.05;
  p.beta = 1;
  p.max_step_fraction = 0.5;
  p.check_every = 3;
  Crossing_tubes loose = Crossing_tubes::x(), guarded = Crossing_tubes::x();
  const CGAL_tubes::internal::Allowed_self_intersections all = [](std::size_t, std::size_t) { return true; };
  const auto r_all = CGAL_tubes::refine_tube_mesh(loose.mesh, squash, params::refinement_parameters(p).allowed_self_intersections(all));
  const auto across = guarded.across_trees();
  const auto r = CGAL_tubes::refine_tube_mesh(guarded.mesh, squash, params::refinement_parameters(p).allowed_self_intersections(across));
  std::size_t within_a_tube = 0;
  for(const auto& pp : intersecting_polygon_pairs(loose.mesh)) within_a_tube += !across(pp.first, pp.second);
  INFO("pairs within a tube when all are allowed: " << within_a_tube << "; restored states " << r.restored_states
       << " (" << r.local_restores << " locally)");
  CHECK(r_all.valid);
  CHECK(within_a_tube > 0);
  CHECK_FALSE(r.input_self_intersects);
  CHECK(r.valid);
  CHECK(r.restored_states > 0);
  for(const auto& pp : intersecting_polygon_pairs(guarded.mesh)) CHECK(across(pp.first, pp.second));
}

TEST_CASE("the fit's per-face ball of cones answers as the face's candidates", "[refine][centerline][ideal]")
{
  // The surface fit queries each face's quadrature points among the cones that can be nearest
  // within their largest distance from the centroid (`candidates_in_ball()`): every answer must be
  // the face's candidates' own, bit for bit (ties included: fan8_coplanar is symmetric), from fewer cones.
  using Surface = CGAL_tubes::Ideal_tube_surface<Epick>;
  std::size_t queries = 0, usable = 0, faces = 0, box_cones = 0, ball_cones = 0;
  for(const char* name : {"fan8_coplanar", "random_3", "close_furcations"})
  {
    const auto fx = fixtures::make<Epick>(name);
    const auto topo = CGAL_tubes::make_centerline_topology(fx.graph, CGAL_tubes::centerline_point_map(fx.graph),
                                                           CGAL_tubes::centerline_radius_map(fx.graph), fx.roots);
    const Surface ideal(topo);
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> U(-1, 1), W(0, 1);
    for(const auto& [p0, radius] : ideal.sample_boundary(400, 5))
    {
      // A small triangle around a surface point (up to 0.4 local radii across), its box grown as
      // Local_cone_sets grows it, and points inside it as the fan's quadrature points are.
      const double s = 0.4 * radius * W(rng);
      std::array<std::array<double, 3>, 3> corner;
      for(auto& c : corner)
        c = {{p0.x() + s * U(rng), p0.y() + s * U(rng), p0.z() + s * U(rng)}};
      std::array<double, 3> lo = corner[0], hi = corner[0], c{{0, 0, 0}};
      for(const auto& q : corner)
        for(int k = 0; k < 3; ++k) { lo[k] = std::min(lo[k], q[k]); hi[k] = std::max(hi[k], q[k]); c[k] += q[k] / 3; }
      const double m = 0.25 * std::max({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]});
      for(int k = 0; k < 3; ++k) { lo[k] -= m; hi[k] += m; }
      const auto cand = ideal.candidates_in_box(lo, hi);
      std::vector<Epick::Point_3> pts;
      double r = 0;
      for(int i = 0; i < 9; ++i)
      {
        double b0 = W(rng), b1 = W(rng) * (1 - b0);
        const double b2 = 1 - b0 - b1;
        const Epick::Point_3 p(b0 * corner[0][0] + b1 * corner[1][0] + b2 * corner[2][0],
                               b0 * corner[0][1] + b1 * corner[1][1] + b2 * corner[2][1],
                               b0 * corner[0][2] + b1 * corner[1][2] + b2 * corner[2][2]);
        r = std::max(r, CGAL_tubes::internal::norm3(CGAL_tubes::internal::sub3(CGAL_tubes::internal::to_array(p), c)));
        pts.push_back(p);
      }
      const Surface::Ball_candidates ball = ideal.candidates_in_ball(cand, c, r);
      ++faces;
      usable += ball.usable;
      box_cones += cand.cones.size();
      ball_cones += ball.usable ? ball.size : cand.cones.size();
      for(const auto& p : pts)
      {
        const auto a = ideal.query_among(cand, p), b = ideal.query_among(cand, ball, p);
        ++queries;
        REQUIRE(a.signed_distance == b.signed_distance);
        REQUIRE(a.closest == b.closest);
        REQUIRE(a.local_radius == b.local_radius);
        REQUIRE(a.link == b.link);
        REQUIRE(a.segment == b.segment);
      }
    }
  }
  INFO(faces << " faces, " << usable << " balls usable, cones per face: box " << box_cones << ", ball " << ball_cones);
  CHECK(queries == 9 * faces);
  CHECK(usable > faces * 9 / 10);
  CHECK(ball_cones < box_cones);
}

TEST_CASE("the surface fit keeps the samples of unmoved faces: the same steps as a fresh fit", "[refine][centerline][settle]")
{
  // One force sees a sequence of states where only some vertices move (as settled vertices stand
  // still); a fresh force fits each state whole. Every step must be the same, bit for bit, with
  // the fan fit and with the near-surface one.
  for(const bool near_surface : {false, true})
  {
    const auto fx = fixtures::make<Epick>("random_3");
    auto topo = CGAL_tubes::make_centerline_topology(fx.graph, CGAL_tubes::centerline_point_map(fx.graph),
                                                     CGAL_tubes::centerline_radius_map(fx.graph), fx.roots);
    const auto ideal = std::make_shared<const CGAL_tubes::Ideal_tube_surface<Epick>>(topo);
    Epick_SM mesh;
    REQUIRE(CGAL_tubes::make_initial_tube_mesh(topo, mesh).ok());
    std::vector<Epick_SM::Vertex_index> verts;
    const auto a = CGAL_tubes::internal::simplex_mesh_arrays(mesh, get(CGAL::vertex_point, mesh), verts);
    const auto make = [&] {
      CGAL_tubes::Centerline_external_force<Epick> f(ideal);
      f.set_surface_fit(true);
      if(near_surface) f.set_near_surface_fit(5, 15);
      return f;
    };
    const auto kept = make();
    std::vector<Epick::Point_3> x = a.points;
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> U(-0.02, 0.02);
    std::size_t compared = 0;
    for(int it = 0; it < 4; ++it)
    {
      if(it > 0) // a tenth of the vertices move
        for(std::size_t v = 0; v < x.size(); v += 10)
          x[(v + std::size_t(it)) % x.size()] = x[(v + std::size_t(it)) % x.size()] + Epick::Vector_3(U(rng), U(rng), U(rng));
      auto fresh = make();
      // The fresh force must be at the same iteration of its near-surface schedule.
      for(int k = 0; k < it; ++k) fresh.begin_iteration(a.points, a.faces, false);
      kept.begin_iteration(x, a.faces, true);
      fresh.begin_iteration(x, a.faces, false);
      for(std::size_t v = 0; v < x.size(); ++v)
      {
        const Epick::Vector_3 n(0, 0, 1);
        REQUIRE(kept(x[v], n, v) == fresh(x[v], n, v));
        ++compared;
      }
    }
    CHECK(compared == 4 * x.size());
  }
}

TEST_CASE("the near-surface triangulation reuses the faces that did not move: the same triangles as a fresh one", "[refine][triangulate][settle]")
{
  // A memoized deviation triangulates a sequence of states (a few vertices moved each time;
  // once none: the whole-result hit; last, one vertex pulled onto a neighbour, which makes the
  // mesh's floor thinner, so that step 2 reuses a face only where its floor interval holds);
  // a plain one triangulates each state fresh. The triangles and their faces must be the same,
  // bit for bit, and the records must show the reuse.
  const auto fx = fixtures::make<Epick>("random_3");
  auto topo = CGAL_tubes::make_centerline_topology(fx.graph, CGAL_tubes::centerline_point_map(fx.graph),
                                                   CGAL_tubes::centerline_radius_map(fx.graph), fx.roots);
  const CGAL_tubes::Ideal_tube_surface<Epick> ideal(topo);
  const CGAL_tubes::Ideal_surface_triangle_deviation<Epick> plain(ideal);
  const CGAL_tubes::internal::Memoized_triangle_deviation<CGAL_tubes::Ideal_surface_triangle_deviation<Epick>> memoized(plain);
  Epick_SM mesh;
  REQUIRE(CGAL_tubes::make_initial_tube_mesh(topo, mesh).ok());
  std::vector<Epick_SM::Vertex_index> verts;
  const auto a = CGAL_tubes::internal::simplex_mesh_arrays(mesh, get(CGAL::vertex_point, mesh), verts);
  std::vector<std::array<double, 3>> x;
  for(const auto& p : a.points) x.push_back({p.x(), p.y(), p.z()});
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> U(-0.01, 0.01);
  double last_floor = 0;
  for(int it = 0; it < 5; ++it)
  {
    if(it == 1 || it == 3) // a twentieth of the vertices move a little
      for(std::size_t v = std::size_t(it); v < x.size(); v += 20)
        for(double& c : x[v]) c += U(rng);
    if(it == 4)
    {
      // Within a thousandth of the edge: the triangle on the edge left is then far thinner than
      // the mesh's thinnest elsewhere (floor 4.4 -> 0.05 degrees with a ring on every
      // cross-section, 3.4 -> 0.19 with `straight_stretch_tolerance` 0.02). At 0.98 the state did
      // not exist with the straight-stretch rule: the face here is then a 7-gon whose pulled edge
      // is its longest (0.43; the next one 0.12), so the 0.0086 left faces at most
      // 0.0086 / 0.12 rad = 4.1 degrees, and the floor stayed at 3.4.
      const auto& f = a.faces[a.faces.size() / 2];
      for(int d = 0; d < 3; ++d) x[f[0]][d] = 0.999 * x[f[1]][d] + 0.001 * x[f[0]][d];
    }
    std::vector<std::size_t> face_fresh, face_kept;
    const auto fresh = CGAL_tubes::internal::triangulate_faces_near_surface(x, a.faces, plain, true, face_fresh);
    const auto kept = CGAL_tubes::internal::triangulate_faces_near_surface(x, a.faces, memoized, true, face_kept);
    INFO("state " << it);
    REQUIRE(kept == fresh);
    REQUIRE(face_kept == face_fresh);
    const auto rec = memoized.memo->last();
    REQUIRE(rec);
    INFO("faces " << a.faces.size() << ", floors reused " << rec->reused_floors << ", faces reused " << rec->reused_faces);
    if(it == 0) CHECK(rec->reused_floors == 0);
    if(it == 1 || it == 3)
    {
      CHECK(rec->reused_floors > a.faces.size() / 2);
      CHECK(rec->reused_floors < a.faces.size());
      CHECK(rec->reused_faces > 0);
    }
    if(it == 4)
    {
      CHECK(rec->floor_rad < last_floor); // the floor moved: reuse only through the intervals
      CHECK(rec->reused_faces > 0);
    }
    last_floor = rec->floor_rad;
  }
}

TEST_CASE("local convergence: settled vertices stand still, the furcation fixtures stay within the targets", "[refine][pipeline][settle]")
{
  // The default (settle_iterations 3) against every vertex moving to the end (0), through the
  // pipeline: both valid and converged within the compact targets; with settling some vertices
  // stand still at the end, without none does, and the two results differ by less than a tenth of
  // an edge.
  const std::string name = GENERATE(as<std::string>{}, "y_symmetric", "close_furcations", "random_3");
  INFO("fixture " << name);
  CGAL_tubes::Tube_meshing_parameters p;
  REQUIRE(p.refinement.settle_iterations == 3);
  Epick_SM settled, moving;
  const auto rs = mesh_fixture(name, p, settled);
  p.refinement.settle_iterations = 0;
  const auto rm = mesh_fixture(name, p, moving);
  INFO("iterations " << rs.refinement.iterations << " / " << rm.refinement.iterations << ", settled "
       << rs.refinement.settled_vertices << ", mean " << rs.accuracy.mean_rel() << " / " << rm.accuracy.mean_rel());
  for(const auto* r : {&rs, &rm})
  {
    CHECK(r->valid());
    CHECK(r->refinement.converged);
    CHECK(r->accuracy.mean_rel() <= 0.03);
    CHECK(std::max(r->accuracy.mesh_to_ideal_rel.p95, r->accuracy.ideal_to_mesh_rel.p95) <= 0.10);
  }
  CHECK(rs.refinement.settled_vertices > 0);
  CHECK(rm.refinement.settled_vertices == 0);
  const auto xs = positions(settled), xm = positions(moving);
  REQUIRE(xs.size() == xm.size());
  double worst = 0;
  for(std::size_t i = 0; i < xs.size(); ++i) worst = std::max(worst, std::sqrt(CGAL::squared_distance(xs[i], xm[i])));
  INFO("largest vertex difference " << worst << ", mean edge " << rm.refinement.mean_edge_length);
  CHECK(worst < 0.1 * rm.refinement.mean_edge_length);
}
