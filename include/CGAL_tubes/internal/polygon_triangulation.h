// Copyright (c) 2026 CGAL_tubes developers.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_TUBES_INTERNAL_POLYGON_TRIANGULATION_H
#define CGAL_TUBES_INTERNAL_POLYGON_TRIANGULATION_H

// The triangulation of one polygon without new vertices (DESIGN section 6), for the best shapes
// or, given a `TriangleDeviation`, closest to a surface; and the package's one min-angle formula.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <type_traits>
#include <utility>
#include <vector>

namespace CGAL_tubes {
namespace internal {

/*
  The smallest angle of the triangle (p0, p1, p2), in degrees (0 for a degenerate one). The one
  formula of the package for the reported minimum angle: validation, the pipeline's report and the
  refinement's angle guard all use it, so their figures agree exactly.
*/
inline double triangle_min_angle_deg(const std::array<std::array<double, 3>, 3>& p)
{
  double best = 180;
  for(int i = 0; i < 3; ++i)
  {
    const auto& a = p[i]; const auto& b = p[(i + 1) % 3]; const auto& c = p[(i + 2) % 3];
    const double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]}, v[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
    const double cr[3] = {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
    const double sn = std::sqrt(cr[0] * cr[0] + cr[1] * cr[1] + cr[2] * cr[2]);
    const double d = u[0] * v[0] + u[1] * v[1] + u[2] * v[2];
    best = std::min(best, (sn == 0 && d == 0) ? 0. : std::atan2(sn, d) * 180. / 3.14159265358979323846);
  }
  return best;
}

/*
  Quality of a candidate triangle (i, j, k) of a polygon with unit Newell normal N:
    - a triangle whose new edge already exists in the mesh elsewhere, or with a repeated vertex,
      cannot be added to a halfedge mesh: -3;
    - a degenerate triangle (zero area): -2;
    - a flipped triangle (normal opposite to N): -1 + small multiple of its min angle;
    - otherwise its smallest angle in radians, in (0, pi/3].
  The triangulation maximises the smallest quality (then the sum), so a valid, non-flipped
  triangulation with the fattest worst triangle is chosen whenever one exists.
*/
inline double triangle_quality(const std::array<double, 3>& p, const std::array<double, 3>& q,
                               const std::array<double, 3>& r, const std::array<double, 3>& N)
{
  auto sub = [](const std::array<double, 3>& a, const std::array<double, 3>& b) {
    return std::array<double, 3>{a[0] - b[0], a[1] - b[1], a[2] - b[2]};
  };
  auto dot = [](const std::array<double, 3>& a, const std::array<double, 3>& b) {
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
  };
  const auto u = sub(q, p), v = sub(r, p), w = sub(r, q);
  const std::array<double, 3> n{u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
  const double a2 = dot(n, n);
  const double lu = dot(u, u), lv = dot(v, v), lw = dot(w, w);
  if(!(a2 > 0) || !(lu > 0) || !(lv > 0) || !(lw > 0)) return -2;
  // Smallest angle is opposite the shortest edge: sin = 2 area / (product of the two other edges).
  const double area2 = std::sqrt(a2);
  double min_angle;
  if(lw <= lu && lw <= lv) min_angle = std::asin(std::min(1., area2 / std::sqrt(lu * lv)));
  else if(lu <= lv) min_angle = std::asin(std::min(1., area2 / std::sqrt(lv * lw)));
  else min_angle = std::asin(std::min(1., area2 / std::sqrt(lu * lw)));
  if(dot(n, N) <= 0) return -1 + 0.01 * min_angle;
  return min_angle;
}

/*
  The default of `triangulate_polygon`: no deviation is known, triangles are chosen for shape
  alone. A model of `TriangleDeviation` that says it is inactive (`active == false`), so that the
  second, deviation-driven pass is compiled out.
*/
struct No_triangle_deviation
{
  static constexpr bool active = false;
  double edge(const std::array<double, 3>&, const std::array<double, 3>&) const { return 0; }
  double interior(const std::array<double, 3>&, const std::array<double, 3>&, const std::array<double, 3>&) const
  {
    return 0;
  }
  std::array<double, 3> normal(const std::array<double, 3>&) const { return {0, 0, 0}; }
};


/*
  Whether T models `TriangleDeviation` (doc/Concepts/TriangleDeviation.h): it has the member
  `edge(a, b)`. Tells the overloads that take a deviation from those that take named parameters.
*/
template <typename T, typename = void>
struct is_triangle_deviation : std::false_type {};
template <typename T>
struct is_triangle_deviation<T, std::void_t<decltype(std::declval<const T&>().edge(
                                  std::declval<const std::array<double, 3>&>(),
                                  std::declval<const std::array<double, 3>&>()))>> : std::true_type {};

/*
  Whether the deviation is to be used: true for every model of `TriangleDeviation`, false only for
  a type that says `static constexpr bool active = false` (`No_triangle_deviation`, the shape-only
  default); the member is optional and not part of the concept.
*/
template <typename T, typename = void>
struct triangle_deviation_is_active : std::true_type {};
template <typename T>
struct triangle_deviation_is_active<T, std::void_t<decltype(T::active)>> : std::bool_constant<bool(T::active)> {};

/// The unit Newell normal of a polygon (zero for a degenerate one): robust for non-planar and
/// non-convex polygons, hence the reference normal of every quality figure of a polygon here.
inline std::array<double, 3> newell_unit_normal(const std::vector<std::array<double, 3>>& pts)
{
  const std::size_t k = pts.size();
  std::array<double, 3> N{{0, 0, 0}};
  for(std::size_t i = 0; i < k; ++i)
  {
    const auto& a = pts[i];
    const auto& b = pts[(i + 1) % k];
    N[0] += (a[1] - b[1]) * (a[2] + b[2]);
    N[1] += (a[2] - b[2]) * (a[0] + b[0]);
    N[2] += (a[0] - b[0]) * (a[1] + b[1]);
  }
  const double nl = std::sqrt(N[0] * N[0] + N[1] * N[1] + N[2] * N[2]);
  if(nl > 0) for(double& c : N) c /= nl;
  return N;
}

/*
  The floors for which a polygon's near-surface programme (`triangulate_polygon()` with a
  deviation) gives the triangles it gave: it sees the floor only through min(v, floor) and
  v >= floor of its candidate values v (qualities, angles), so every floor that leaves each of
  those values on the same side (below, or at or above) orders every key alike. `below` is the
  largest value under the floor it ran with, `above` the smallest at or over it.
*/
struct Floor_interval
{
  double below = -std::numeric_limits<double>::infinity();
  double above = std::numeric_limits<double>::infinity();
  bool exact = false; // a NaN among the values: only the floor it ran with

  void note(double v, double floor_q)
  {
    if(std::isnan(v)) exact = true;
    else if(v < floor_q) below = (std::max)(below, v);
    else above = (std::min)(above, v);
  }
  /// Whether `angle_floor_rad` (as passed to `triangulate_polygon()`) gives the same triangles.
  bool holds(double angle_floor_rad) const
  {
    const double floor_q = angle_floor_rad - 1e-12; // as the programme clamps
    return !exact && below < floor_q && floor_q <= above;
  }
};

/*
  Optimal triangulation of a polygon (indices 0..k-1, in face order) by dynamic programming over
  its O(k^2) sub-polygons: O(k^3), immaterial for the hexagons of a simplex mesh and still fast for
  the large cap polygons. `forbidden(i, j)` says the diagonal (i, j) is an existing mesh edge.
  With an active `deviation`, a second pass chooses, among the triangulations no thinner than
  min(angle_floor_rad, the best), the one that deviates least (see `triangulate_tube_mesh()`).
  Returns k - 2 triangles of local indices, each in the polygon's orientation. `floors`, when
  given, receives the floors that give the same triangles (`Floor_interval`; it starts unbounded).
*/
template <typename Forbidden, typename Deviation = No_triangle_deviation>
std::vector<std::array<std::size_t, 3>>
triangulate_polygon(const std::vector<std::array<double, 3>>& pts, const std::vector<std::size_t>& ids,
                    const Forbidden& forbidden, const Deviation& deviation = Deviation(),
                    double angle_floor_rad = 0, Floor_interval* floors = nullptr)
{
  const std::size_t k = pts.size();
  std::vector<std::array<std::size_t, 3>> out;
  if(k < 3) return out;
  if(k == 3) { out.push_back({0, 1, 2}); return out; }

  const std::array<double, 3> N = newell_unit_normal(pts);

  auto is_side = [k](std::size_t i, std::size_t j) { return j == i + 1 || (i == 0 && j == k - 1); };
  auto quality = [&](std::size_t i, std::size_t m, std::size_t j, const std::array<double, 3>& up) {
    if(ids[i] == ids[m] || ids[m] == ids[j] || ids[i] == ids[j]) return -3.;
    if((!is_side(i, m) && forbidden(i, m)) || (!is_side(m, j) && forbidden(m, j)) ||
       (!is_side(i, j) && forbidden(i, j)))
      return -3.;
    return triangle_quality(pts[i], pts[m], pts[j], up);
  };

  // best[i][j]: (min quality, sum of qualities) of the best triangulation of sub-polygon i..j.
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<std::pair<double, double>> best(k * k, {inf, 0.});
  std::vector<std::size_t> split(k * k, 0);
  auto at = [k](std::size_t i, std::size_t j) { return i * k + j; };
  std::vector<double> q_cache(k * k * k, inf);
  auto cached_quality = [&](std::size_t i, std::size_t m, std::size_t j) {
    double& q = q_cache[(i * k + m) * k + j];
    if(q == inf) q = quality(i, m, j, N);
    return q;
  };
  for(std::size_t len = 2; len < k; ++len)
    for(std::size_t i = 0; i + len < k; ++i)
    {
      const std::size_t j = i + len;
      std::pair<double, double> b{-inf, -inf};
      std::size_t bm = i + 1;
      for(std::size_t m = i + 1; m < j; ++m)
      {
        const double q = cached_quality(i, m, j);
        const auto& l = best[at(i, m)];
        const auto& r = best[at(m, j)];
        const std::pair<double, double> c{std::min({q, l.first, r.first}), q + l.second + r.second};
        // Lexicographic with a tolerance on the first key, so near-ties are decided by the sum.
        if(c.first > b.first + 1e-12 || (c.first >= b.first - 1e-12 && c.second > b.second))
        { b = c; bm = m; }
      }
      best[at(i, j)] = b;
      split[at(i, j)] = bm;
    }
  if constexpr(triangle_deviation_is_active<Deviation>::value)
  {
    // Second pass: among the triangulations whose worst triangle is no thinner than the floor (or
    // than the fattest possible worst triangle, if that is thinner), the one closest to the surface
    // the deviation measures: a diagonal along a crease instead of across it.
    // First key: the shape quality with everything above the floor alike (flipped, degenerate and
    // impossible triangles keep their order below zero); second: the smallest angle whatever the
    // orientation, clamped alike (a face that must hold a flipped ear keeps its other triangles
    // fat); then the worst and the summed deviation, then the summed quality.
    const double floor_q = angle_floor_rad - 1e-12;
    // Flipped means against the surface's normal at the triangle's centroid, where the deviation
    // knows it: a face that wraps around a crease corner is far from planar, and its Newell normal
    // calls the ear at that corner flipped although it lies flat on the surface (random_30: the ear
    // at 0.99 with the surface normal and -0.11 with the face's; the triangulation left instead
    // held a triangle standing across the surface, 0.39 radii off).
    std::vector<double> qs_cache(k * k * k, inf);
    auto surface_quality = [&](std::size_t i, std::size_t m, std::size_t j) {
      double& q = qs_cache[(i * k + m) * k + j];
      if(q == inf)
      {
        std::array<double, 3> c;
        for(int d = 0; d < 3; ++d) c[d] = (pts[i][d] + pts[m][d] + pts[j][d]) / 3;
        const std::array<double, 3> up = deviation.normal(c);
        q = quality(i, m, j, up[0] == 0 && up[1] == 0 && up[2] == 0 ? N : up);
      }
      return q;
    };
    auto angle = [&](std::size_t i, std::size_t m, std::size_t j) {
      return triangle_min_angle_deg({pts[i], pts[m], pts[j]}) * (3.14159265358979323846 / 180);
    };
    // Every value the floor clamps passes through here (see `Floor_interval`).
    auto clamp = [&](double v) {
      if(floors) floors->note(v, floor_q);
      return std::min(v, floor_q);
    };
    struct Key { double q, a, dev, dev_sum, sum; };
    std::vector<Key> best2(k * k, Key{inf, inf, 0., 0., 0.});
    std::vector<std::size_t> split2(k * k, 0);
    std::vector<double> d_cache(k * k * k, -1), e_cache(k * k, -1);
    auto edge_dev = [&](std::size_t a, std::size_t b) {
      double& e = e_cache[a * k + b];
      if(e < 0) e = deviation.edge(pts[a], pts[b]);
      return e;
    };
    auto better = [](const Key& a, const Key& b) {
      if(a.q != b.q) return a.q > b.q;
      if(a.a != b.a) return a.a > b.a;
      if(a.dev < b.dev - 1e-12) return true;
      if(a.dev > b.dev + 1e-12) return false;
      if(a.dev_sum < b.dev_sum - 1e-12) return true;
      if(a.dev_sum > b.dev_sum + 1e-12) return false;
      return a.sum > b.sum;
    };
    for(std::size_t len = 2; len < k; ++len)
      for(std::size_t i = 0; i + len < k; ++i)
      {
        const std::size_t j = i + len;
        Key b{-inf, -inf, inf, inf, -inf};
        std::size_t bm = i + 1;
        for(std::size_t m = i + 1; m < j; ++m)
        {
          const double q = surface_quality(i, m, j);
          const double a = q < 0 ? clamp(angle(i, m, j)) : clamp(q);
          double& d = d_cache[(i * k + m) * k + j];
          if(d < 0)
            d = a >= floor_q ? std::max({edge_dev(i, m), edge_dev(m, j), edge_dev(i, j),
                                         deviation.interior(pts[i], pts[m], pts[j])})
                             : 0.;
          const Key& l = best2[at(i, m)];
          const Key& r = best2[at(m, j)];
          const Key c{std::min({q < 0 ? q : clamp(q), l.q, r.q}), std::min({a, l.a, r.a}),
                      std::max({d, l.dev, r.dev}), d + l.dev_sum + r.dev_sum, q + l.sum + r.sum};
          if(better(c, b)) { b = c; bm = m; }
        }
        best2[at(i, j)] = b;
        split2[at(i, j)] = bm;
      }
    // The programme is exact for the first key only; the result is checked against the shape-only
    // one, which is kept if the other is worse in shape below the floor.
    auto worst_of = [&](const std::vector<std::size_t>& sp) {
      double q = inf, a = inf;
      std::vector<std::pair<std::size_t, std::size_t>> stack{{0, k - 1}};
      while(!stack.empty())
      {
        const auto [i, j] = stack.back();
        stack.pop_back();
        if(j < i + 2) continue;
        const std::size_t m = sp[at(i, j)];
        q = std::min(q, clamp(surface_quality(i, m, j)));
        a = std::min(a, clamp(angle(i, m, j)));
        stack.emplace_back(i, m);
        stack.emplace_back(m, j);
      }
      return std::make_pair(q, a);
    };
    const auto shape_only = worst_of(split), near = worst_of(split2);
    if(near.first >= shape_only.first && near.second >= shape_only.second) split.swap(split2);
  }
  std::vector<std::pair<std::size_t, std::size_t>> todo{{0, k - 1}};
  while(!todo.empty())
  {
    const auto [i, j] = todo.back();
    todo.pop_back();
    if(j < i + 2) continue;
    const std::size_t m = split[at(i, j)];
    out.push_back({i, m, j});
    todo.emplace_back(i, m);
    todo.emplace_back(m, j);
  }
  return out;
}

} // namespace internal
} // namespace CGAL_tubes

#endif // CGAL_TUBES_INTERNAL_POLYGON_TRIANGULATION_H
