// Copyright (c) 2026 CGAL_tubes developers.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_TUBES_TEST_FIXTURES_H
#define CGAL_TUBES_TEST_FIXTURES_H

// The furcation test suite, generated in code (STYLE.md "procedural test fixtures"): every case
// is a centerline graph with radii, sampled every ~0.5 local radius like real data so that the
// thinning (paper 3.1) has work to do, together with the topology it must have. Shared by the
// tests and the benchmark.

#include <CGAL_tubes/Centerline_graph.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

namespace fixtures {

/*! \brief What `make_centerline_topology` must find on a fixture. */
struct Expected_topology
{
  std::size_t trees = 0;
  std::size_t links = 0;
  std::vector<std::size_t> furcation_orders; ///< children count of every node with >= 2 children, descending
};

/*!
  \brief A fixture: the centerline input (graph, roots, source = fixture name, format = "fixture"),
  the expected topology, and the parent of every vertex (`none` at roots) so it can be written as SWC.
*/
template <typename K>
struct Fixture : CGAL_tubes::Centerline_input<K>
{
  static constexpr std::size_t none = std::numeric_limits<std::size_t>::max();
  Expected_topology expected;
  std::vector<std::size_t> parents;
};

/*! \brief Knobs of `random_tree()`; the defaults give 10 to 40 links. */
struct Random_tree_parameters
{
  double root_radius = 1.0;
  int max_depth = 4;               ///< generations below the trunk
  std::size_t max_links = 40;
  double min_length = 4.0, max_length = 8.0;        ///< branch length, in branch radii
  double min_angle_deg = 25.0, max_angle_deg = 70.0; ///< child direction from the parent direction
  double min_sibling_angle_deg = 45.0;
  double trifurcation_probability = 0.2;
  double leaf_probability = 0.15;  ///< a non-trunk branch ends early
  int attempts = 60;               ///< direction resamples before a furcation is given up
};

namespace detail {

struct V3
{
  double x = 0, y = 0, z = 0;
};
inline V3 operator+(V3 a, V3 b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
inline V3 operator-(V3 a, V3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
inline V3 operator*(double s, V3 a) { return {s * a.x, s * a.y, s * a.z}; }
inline double dot(V3 a, V3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
inline V3 cross(V3 a, V3 b) { return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x}; }
inline double norm(V3 a) { return std::sqrt(dot(a, a)); }
inline V3 unit(V3 a) { return (1.0 / norm(a)) * a; }
inline double deg(double d) { return d * 3.14159265358979323846 / 180.0; }
constexpr double pi = 3.14159265358979323846;

/// Any unit vector orthogonal to the unit vector `a`.
inline V3 orthogonal(V3 a)
{
  const V3 t = std::abs(a.x) < 0.9 ? V3{1, 0, 0} : V3{0, 1, 0};
  return unit(cross(a, t));
}
/// The unit direction at `polar` from `axis`, rotated by `azimuth` around it.
inline V3 direction_around(V3 axis, double polar, double azimuth)
{
  const V3 u = orthogonal(axis), v = cross(axis, u);
  return std::cos(polar) * axis + (std::sin(polar) * std::cos(azimuth)) * u + (std::sin(polar) * std::sin(azimuth)) * v;
}

/// Shortest distance between segments [p0,p1] and [q0,q1] (clamped closest points).
inline double segment_distance(V3 p0, V3 p1, V3 q0, V3 q1)
{
  const V3 d1 = p1 - p0, d2 = q1 - q0, r = p0 - q0;
  const double a = dot(d1, d1), e = dot(d2, d2), f = dot(d2, r);
  double s = 0, t = 0;
  if(a <= 1e-300 && e <= 1e-300) return norm(r);
  if(a <= 1e-300) { t = std::clamp(f / e, 0.0, 1.0); }
  else
  {
    const double c = dot(d1, r);
    if(e <= 1e-300) { s = std::clamp(-c / a, 0.0, 1.0); }
    else
    {
      const double b = dot(d1, d2), den = a * e - b * b;
      s = den > 1e-14 * a * e ? std::clamp((b * f - c * e) / den, 0.0, 1.0) : 0.0;
      t = (b * s + f) / e;
      if(t < 0) { t = 0; s = std::clamp(-c / a, 0.0, 1.0); }
      else if(t > 1) { t = 1; s = std::clamp((b - c) / a, 0.0, 1.0); }
    }
  }
  return norm((p0 + s * d1) - (q0 + t * d2));
}

/// Equal-area Fibonacci directions on the cap of polar angle <= `max_polar` around `axis`.
inline std::vector<V3> cap_directions(std::size_t n, V3 axis, double max_polar)
{
  const double golden = pi * (3.0 - std::sqrt(5.0));
  std::vector<V3> out;
  for(std::size_t i = 0; i < n; ++i)
  {
    const double z = 1.0 - (double(i) + 0.5) / double(n) * (1.0 - std::cos(max_polar));
    out.push_back(direction_around(axis, std::acos(std::clamp(z, -1.0, 1.0)), golden * double(i)));
  }
  return out;
}
inline double min_separation(const std::vector<V3>& d)
{
  double m = pi;
  for(std::size_t i = 0; i < d.size(); ++i)
    for(std::size_t j = i + 1; j < d.size(); ++j)
      m = std::min(m, std::acos(std::clamp(dot(d[i], d[j]), -1.0, 1.0)));
  return m;
}
/// Child radius such that n children at minimal angular separation `sep` from a node of radius R
/// do not overlap outside the node sphere.
inline double furcation_child_radius(double R, double sep, double cap = 0.7)
{
  return std::min(cap * R, R * std::sin(sep / 2) * 0.8);
}

/// Builds a centerline graph branch by branch; every new vertex has an existing parent (SWC order).
template <typename K>
class Builder
{
public:
  explicit Builder(const std::string& name)
  {
    f.source = name;
    f.format = "fixture";
  }
  Fixture<K> f;

  std::size_t vertex(V3 p, double r, std::size_t parent = Fixture<K>::none)
  {
    CGAL_tubes::Centerline_sample<K> s;
    s.point = typename K::Point_3(p.x, p.y, p.z);
    s.radius = r;
    s.id = static_cast<long long>(boost::num_vertices(f.graph)) + 1;
    const std::size_t v = boost::add_vertex(s, f.graph);
    if(parent != Fixture<K>::none) boost::add_edge(parent, v, f.graph);
    f.parents.push_back(parent);
    pos.push_back(p);
    return v;
  }
  std::size_t root(V3 p, double r)
  {
    const std::size_t v = vertex(p, r);
    f.roots.push_back(v);
    return v;
  }
  /// Straight branch of radius r from vertex `from` to `to`, `intervals` samples apart
  /// (0: spacing 0.5 r). Returns the end vertex.
  std::size_t straight(std::size_t from, V3 to, double r, std::size_t intervals = 0)
  {
    const V3 a = pos[from];
    const double L = norm(to - a);
    if(intervals == 0) intervals = std::max<std::size_t>(1, std::size_t(std::lround(L / (0.5 * r))));
    std::size_t prev = from;
    for(std::size_t i = 1; i <= intervals; ++i)
      prev = vertex(a + (double(i) / double(intervals)) * (to - a), r, prev);
    return prev;
  }
  /// Branch along the curve c(t), t in [0,1], c(0) = position of `from`, spacing ~0.5 r by arc length.
  template <typename Curve>
  std::size_t curve(std::size_t from, const Curve& c, double r)
  {
    const int fine = 4000;
    std::vector<double> arc{0};
    for(int i = 1; i <= fine; ++i) arc.push_back(arc.back() + norm(c(double(i) / fine) - c(double(i - 1) / fine)));
    const std::size_t n = std::max<std::size_t>(1, std::size_t(std::lround(arc.back() / (0.5 * r))));
    std::size_t prev = from;
    int j = 0;
    for(std::size_t i = 1; i <= n; ++i)
    {
      const double target = arc.back() * double(i) / double(n);
      while(j < fine && arc[j + 1] < target) ++j;
      const double w = arc[j + 1] > arc[j] ? (target - arc[j]) / (arc[j + 1] - arc[j]) : 0.0;
      const double t = (double(j) + std::clamp(w, 0.0, 1.0)) / fine;
      prev = vertex(i == n ? c(1.0) : c(t), r, prev);
    }
    return prev;
  }
  V3 position(std::size_t v) const { return pos[v]; }
  Fixture<K> done(std::size_t trees, std::size_t links, std::vector<std::size_t> orders)
  {
    std::sort(orders.begin(), orders.end(), std::greater<std::size_t>());
    f.expected = Expected_topology{trees, links, orders};
    return f;
  }

private:
  std::vector<V3> pos;
};

/// A trunk of radius R along +z ending at `node_at`, then one straight child per direction.
template <typename K>
std::size_t trunk(Builder<K>& b, V3 node_at, double R, double length)
{
  const std::size_t r = b.root(node_at - V3{0, 0, length}, R);
  return b.straight(r, node_at, R);
}

template <typename K>
Fixture<K> furcation(const std::string& name, std::size_t n, bool coplanar)
{
  Builder<K> b(name);
  const double R = 1.0;
  const std::size_t node = trunk(b, V3{0, 0, 0}, R, 6.0);
  std::vector<V3> dirs;
  if(coplanar)
  {
    // All link directions in the xz-plane: a degenerate (flat) set of directions for junction code.
    for(std::size_t i = 0; i < n; ++i)
    {
      const double a = deg(-135.0 + 270.0 * double(i) / double(n - 1));
      dirs.push_back(V3{std::sin(a), 0, std::cos(a)});
    }
  }
  else
    dirs = cap_directions(n, V3{0, 0, 1}, deg(140.0));
  const double rc = furcation_child_radius(R, min_separation(dirs));
  for(const V3& d : dirs) b.straight(node, (3.0 * R + 10.0 * rc) * d, rc);
  return b.done(1, n + 1, {n});
}

/// Y-shaped bifurcation (Murray radii) whose trunk starts at `base`.
template <typename K>
void add_y(Builder<K>& b, V3 base)
{
  const double R = 1.0, rc = std::cbrt(0.5);
  const std::size_t r = b.root(base, R);
  const V3 n = base + V3{0, 0, 8};
  const std::size_t node = b.straight(r, n, R);
  b.straight(node, n + 8.0 * V3{std::sin(deg(30)), 0, std::cos(deg(30))}, rc);
  b.straight(node, n + 8.0 * V3{-std::sin(deg(30)), 0, std::cos(deg(30))}, rc);
}

inline double uniform(std::mt19937& g) { return double(g()) / 4294967296.0; } // portable, unlike std:: distributions

} // namespace detail

/*!
  \brief Returns a random tree with Murray's-law radii (r_parent^3 = sum r_child^3) grown from
  `seed`: bifurcations and some trifurcations, straight branches several radii long, child
  directions resampled until no branch passes within (r1 + r2) of a non-adjacent branch.
*/
template <typename K = CGAL::Exact_predicates_inexact_constructions_kernel>
Fixture<K> random_tree(unsigned seed, const Random_tree_parameters& p = {})
{
  using namespace detail;
  std::mt19937 g(seed);
  Builder<K> b("random_" + std::to_string(seed));
  struct Seg { V3 a, b; double r; std::size_t from_node, to_node; };
  std::vector<Seg> segs;   // accepted branches (straight), for the crossing test
  struct Todo { std::size_t vertex; V3 at, dir; double r; int depth; };
  std::size_t links = 1;
  std::vector<std::size_t> orders;

  const double R0 = p.root_radius;
  const std::size_t root = b.root(V3{0, 0, 0}, R0);
  const double L0 = R0 * (p.min_length + (p.max_length - p.min_length) * uniform(g));
  const std::size_t first = b.straight(root, V3{0, 0, L0}, R0);
  segs.push_back(Seg{V3{0, 0, 0}, V3{0, 0, L0}, R0, root, first});
  std::vector<Todo> queue{Todo{first, V3{0, 0, L0}, V3{0, 0, 1}, R0, 0}};

  for(std::size_t qi = 0; qi < queue.size(); ++qi)
  {
    const Todo t = queue[qi];
    if(t.depth >= p.max_depth || (t.depth > 0 && uniform(g) < p.leaf_probability)) continue;
    const std::size_t k = uniform(g) < p.trifurcation_probability ? 3 : 2;
    if(links + k > p.max_links) continue;
    // Murray's law with random flow split.
    std::vector<double> w(k);
    double sum = 0;
    for(double& x : w) { x = 0.3 + uniform(g); sum += x; }
    std::vector<double> radii;
    for(double x : w) radii.push_back(t.r * std::cbrt(x / sum));

    std::vector<Seg> kids;
    bool failed = false;
    const double az0 = 2 * pi * uniform(g);
    for(std::size_t c = 0; c < k && !failed; ++c)
    {
      bool ok = false;
      for(int attempt = 0; attempt < p.attempts && !ok; ++attempt)
      {
        const double polar = deg(p.min_angle_deg + (p.max_angle_deg - p.min_angle_deg) * uniform(g));
        const double az = az0 + 2 * pi * double(c) / double(k) + deg(40.0) * (uniform(g) - 0.5);
        const V3 d = unit(direction_around(t.dir, polar, az));
        const double len = radii[c] * (p.min_length + (p.max_length - p.min_length) * uniform(g));
        const Seg s{t.at, t.at + len * d, radii[c], t.vertex, Fixture<K>::none};
        ok = true;
        for(const Seg& o : kids)
          if(std::acos(std::clamp(dot(unit(o.b - o.a), d), -1.0, 1.0)) < deg(p.min_sibling_angle_deg)) ok = false;
        for(std::size_t i = 0; i < segs.size() && ok; ++i)
        {
          const Seg& o = segs[i];
          if(o.to_node == t.vertex || o.from_node == t.vertex) continue; // adjacent (parent, earlier siblings)
          if(segment_distance(s.a, s.b, o.a, o.b) < (s.r + o.r) * 1.05) ok = false;
        }
        if(ok) kids.push_back(s);
      }
      failed = !ok;
    }
    if(failed) continue; // this node stays a leaf
    for(std::size_t c = 0; c < k; ++c)
    {
      Seg s = kids[c];
      s.to_node = b.straight(t.vertex, s.b, s.r);
      segs.push_back(s);
      queue.push_back(Todo{s.to_node, s.b, unit(s.b - s.a), s.r, t.depth + 1});
    }
    links += k;
    orders.push_back(k);
  }
  return b.done(1, links, orders);
}

/*! \brief The names of the fixed fixtures (random trees are "random_<seed>", any seed). */
inline std::vector<std::string> names()
{
  return {"straight",   "bend180",     "helix",       "y_symmetric",   "bifurcation_1_to_0.1",
          "t_junction", "acute15",     "backward150", "furcation3",    "furcation4",
          "furcation6", "furcation8",  "furcation12", "furcation16",   "fan8_coplanar",
          "child_inside_sphere",       "close_furcations",             "ds1",
          "soma10",     "two_trees"};
}

/*!
  \brief Returns the fixture of that name (see `names()`, or "random_<seed>").
  \throws std::invalid_argument on an unknown name
*/
template <typename K = CGAL::Exact_predicates_inexact_constructions_kernel>
Fixture<K> make(const std::string& name)
{
  using namespace detail;
  Builder<K> b(name);
  if(name == "straight")
  {
    const std::size_t r = b.root(V3{0, 0, 0}, 1.0);
    b.straight(r, V3{0, 0, 10}, 1.0);
    return b.done(1, 1, {});
  }
  if(name == "bend180")
  {
    // Up 5, a half circle of bend radius 1.5 r in the xz-plane, down 5.
    const double r = 1.0, Rb = 1.5 * r;
    const std::size_t s = b.root(V3{0, 0, 0}, r);
    const std::size_t a = b.straight(s, V3{0, 0, 5}, r);
    const std::size_t c = b.curve(a, [&](double t) {
      const double th = pi * t;
      return V3{Rb - Rb * std::cos(th), 0, 5 + Rb * std::sin(th)};
    }, r);
    b.straight(c, V3{2 * Rb, 0, 0}, r);
    return b.done(1, 1, {});
  }
  if(name == "helix")
  {
    // Two turns, helix radius 3 r, pitch 4 r: coils 2 r apart, curvature radius ~3.1 r.
    const double r = 1.0, a = 3.0, pitch = 4.0;
    const std::size_t s = b.root(V3{a, 0, 0}, r);
    b.curve(s, [&](double t) {
      const double th = 4 * pi * t;
      return V3{a * std::cos(th), a * std::sin(th), pitch * th / (2 * pi)};
    }, r);
    return b.done(1, 1, {});
  }
  if(name == "y_symmetric")
  {
    add_y(b, V3{0, 0, -8});
    return b.done(1, 3, {2});
  }
  if(name == "bifurcation_1_to_0.1")
  {
    const std::size_t n = trunk(b, V3{0, 0, 0}, 1.0, 8.0);
    b.straight(n, V3{0, 0, 8}, 1.0);
    b.straight(n, 2.5 * V3{std::sin(deg(60)), 0, std::cos(deg(60))}, 0.1);
    return b.done(1, 3, {2});
  }
  if(name == "t_junction")
  {
    const std::size_t n = trunk(b, V3{0, 0, 0}, 1.0, 8.0);
    b.straight(n, V3{8, 0, 0}, 0.8);
    b.straight(n, V3{-8, 0, 0}, 0.8);
    return b.done(1, 3, {2});
  }
  if(name == "acute15" || name == "backward150")
  {
    const double angle = name == "acute15" ? 15.0 : 150.0;
    const std::size_t n = trunk(b, V3{0, 0, 0}, 1.0, 10.0);
    b.straight(n, V3{0, 0, 10}, 0.8);
    b.straight(n, 8.0 * V3{std::sin(deg(angle)), 0, std::cos(deg(angle))}, 0.5);
    return b.done(1, 3, {2});
  }
  if(name.rfind("furcation", 0) == 0 && name.size() > 9 && name.size() < 12 &&
     name.find_first_not_of("0123456789", 9) == std::string::npos)
  {
    const std::size_t k = std::stoul(name.substr(9));
    if(k == 3 || k == 4 || k == 6 || k == 8 || k == 12 || k == 16) return furcation<K>(name, k, false);
  }
  if(name == "fan8_coplanar") return furcation<K>(name, 8, true);
  if(name == "child_inside_sphere")
  {
    // A trifurcation whose third child (along +y) is a leaf 0.6 long: inside the unit node sphere.
    const std::size_t n = trunk(b, V3{0, 0, 0}, 1.0, 8.0);
    b.straight(n, 8.0 * V3{std::sin(deg(35)), 0, std::cos(deg(35))}, 0.7);
    b.straight(n, 8.0 * V3{-std::sin(deg(35)), 0, std::cos(deg(35))}, 0.7);
    b.straight(n, V3{0, 0.6, 0}, 0.3);
    return b.done(1, 4, {3});
  }
  if(name == "close_furcations")
  {
    // Bifurcations at z = 0, 0.7 and 1.4: the second lies inside the first one's unit sphere.
    const std::size_t a = trunk(b, V3{0, 0, 0}, 1.0, 8.0);
    const std::size_t bn = b.straight(a, V3{0, 0, 0.7}, 0.9);
    b.straight(a, 7.0 * V3{std::sin(deg(70)), 0, std::cos(deg(70))}, 0.5);
    const std::size_t c = b.straight(bn, V3{0, 0, 1.4}, 0.85);
    b.straight(bn, V3{0, 0, 0.7} + 7.0 * V3{-std::sin(deg(70)), 0, std::cos(deg(70))}, 0.5);
    b.straight(c, V3{0, 0, 1.4} + 8.0 * V3{0, std::sin(deg(35)), std::cos(deg(35))}, 0.7);
    b.straight(c, V3{0, 0, 1.4} + 8.0 * V3{0, -std::sin(deg(35)), std::cos(deg(35))}, 0.7);
    return b.done(1, 7, {2, 2, 2});
  }
  if(name == "ds1")
  {
    // Like the paper's DS1: 8 branches, 64 cross-sections. Trunk (root + 6 + node A), then every
    // link owns 7 intermediate samples and its end node: 8 + 7 * 8 = 64 samples.
    const std::size_t r = b.root(V3{0, 0, 0}, 2.0);
    const std::size_t A = b.straight(r, V3{0, 0, 7}, 2.0, 7);
    const V3 pa = b.position(A);
    const V3 dB = V3{std::sin(deg(35)), 0, std::cos(deg(35))}, dC = V3{-std::sin(deg(35)), 0, std::cos(deg(35))};
    const std::size_t B = b.straight(A, pa + 6.4 * dB, 1.6, 8); // to the trifurcation
    const std::size_t C = b.straight(A, pa + 5.6 * dC, 1.4, 8); // to the bifurcation
    for(int i = 0; i < 3; ++i)
      b.straight(B, b.position(B) + 3.6 * direction_around(dB, deg(60), deg(120.0 * i + 90.0)), 0.9, 8);
    for(int s = -1; s <= 1; s += 2)
      b.straight(C, b.position(C) + 4.4 * unit(dC + V3{0, 1.0 * s, 0}), 1.1, 8);
    return b.done(1, 8, {3, 2, 2});
  }
  if(name == "soma10")
  {
    // A soma of radius 5 (the root) with 10 thin primary neurites spread over the sphere.
    const std::size_t s = b.root(V3{0, 0, 0}, 5.0);
    for(const V3& d : cap_directions(10, V3{0, 0, 1}, pi)) b.straight(s, 12.0 * d, 0.5);
    return b.done(1, 10, {10});
  }
  if(name == "two_trees")
  {
    add_y(b, V3{0, 0, -8});
    add_y(b, V3{20, 0, -8});
    return b.done(2, 6, {2, 2});
  }
  if(name.rfind("random_", 0) == 0 && name.size() > 7 && name.size() < 17 &&
     name.find_first_not_of("0123456789", 7) == std::string::npos)
    return random_tree<K>(static_cast<unsigned>(std::stoul(name.substr(7))));
  throw std::invalid_argument("fixtures::make: unknown fixture '" + name + "'");
}

/*!
  \brief A graph of separate polylines, each given as samples (x, y, z, r) joined in order: small
  hand-made inputs (a sharp corner, two crossing tubes) for tests that need no fixture metadata.
*/
template <typename K>
CGAL_tubes::Centerline_graph<K> polyline_graph(const std::vector<std::vector<std::array<double, 4>>>& polylines)
{
  CGAL_tubes::Centerline_graph<K> g;
  for(const auto& line : polylines)
    for(std::size_t i = 0; i < line.size(); ++i)
    {
      const auto v = add_vertex(g);
      g[v].point = typename K::Point_3(line[i][0], line[i][1], line[i][2]);
      g[v].radius = line[i][3];
      if(i > 0) add_edge(v - 1, v, g);
    }
  return g;
}

} // namespace fixtures

#endif // CGAL_TUBES_TEST_FIXTURES_H
