// Copyright (c) 2026 CGAL_tubes developers.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_TUBES_INTERNAL_SIMPLEX_GEOMETRY_H
#define CGAL_TUBES_INTERNAL_SIMPLEX_GEOMETRY_H

// Per-vertex geometry of a 2-simplex mesh (Delingette 1999, "General object reconstruction based
// on simplex meshes", sections 2-4; DESIGN.md section 5). Stage 2 (paper 3.3) is built on it:
// the internal force compares the current geometry of a vertex with a target one.
//
// Notation for a vertex P with neighbours P1, P2, P3 (in orientation order):
//   N    unit normal of the plane P1P2P3, N = normalize((P2-P1) x (P3-P1))
//   F    orthogonal projection of P onto that plane; h = (P-F).N the height of P
//   eps  barycentric coordinates of F in P1P2P3 (the metric parameters), F = sum eps_j P_j
//   C, r centre and radius of the circle through P1, P2, P3; d = |F-C|
//   R    radius of the sphere through P, P1, P2, P3
//   phi  the simplex angle: sin(phi) = (r/R) sign(h), |phi| > pi/2 when P lies beyond the
//        hemisphere (farther from the plane than the sphere centre).
//
// Writing the sphere centre as O = C + t N, |P-O| = R gives h^2 - 2 h t + d^2 - r^2 = 0, and
// sin(phi) = r sign(h)/R, cos(phi) = -t sign(h)/R. Hence (2 r h, r^2 - d^2 - h^2) is a positive
// multiple of (sin phi, cos phi): phi = atan2(2 r h, r^2 - d^2 - h^2). This form is stable for
// every configuration (no R, no division by h) and is what we use.

#include <CGAL/Kernel/global_functions.h>
#include <CGAL/Kernel_traits.h>
#include <CGAL/number_utils.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <type_traits>

namespace CGAL_tubes {
namespace internal {

/*!
  \brief Evaluates Delingette's height function
  L(r, d, phi) = (r^2 - d^2) tan(phi) / (chi sqrt(r^2 + (r^2 - d^2) tan^2(phi)) + r),
  chi = 1 if |phi| < pi/2 else -1: the height above the plane P1P2P3 of the vertex whose projection
  lies at distance `d` from the circumcentre, for a circumradius `r` and a simplex angle `phi`.

  Evaluated in an equivalent form without tan (finite at phi = +-pi/2):
  with Q = r^2 cos^2(phi) + (r^2 - d^2) sin^2(phi),
  L = (r^2 - d^2) sin(phi) / (sqrt(Q) + r cos(phi)) = (sqrt(Q) - r cos(phi)) / sin(phi);
  the first form is used when cos(phi) >= 0, the second otherwise, so no cancellation occurs.

  Validity: the identity h = L(r, d, phi) holds whenever d <= r (F inside the circumcircle, true in
  particular when F lies inside the triangle). For d > r the line through F along N meets the sphere
  twice on the same side and phi cannot tell the two apart; L returns the point farther from the
  plane when |phi| > pi/2. Q < 0 (the line misses the sphere) is clamped to 0. At phi = +-pi exactly
  with d < r the height is infinite; the result is then capped at `1e6 * r` to stay finite.
*/
template <typename FT>
FT simplex_height(FT r, FT d, FT phi)
{
  using std::cos; using std::sin; using std::sqrt; using std::abs;
  const FT s = sin(phi), c = cos(phi);
  const FT k = r * r - d * d;
  FT q = r * r * c * c + k * s * s;
  if(!(q > FT(0))) q = FT(0);
  const FT sq = sqrt(q);
  if(c >= FT(0))
  {
    const FT den = sq + r * c;
    if(den > FT(0)) return k * s / den;
    // cos(phi) = 0 and d >= r: the second form is exact there (sin(phi) = +-1).
    return s != FT(0) ? (sq - r * c) / s : FT(0);
  }
  const FT cap = FT(1e6) * r;
  if(abs(s) * cap > abs(sq - r * c)) return (sq - r * c) / s;
  return s >= FT(0) ? cap : -cap;
}

/*!
  \brief Literal transcription of Delingette's formula with tan(phi) (DESIGN.md section 5).
  Used by the tests to show that `simplex_height()` is the same function; not for production
  (undefined at phi = +-pi/2 and 0/0 at d = r in the obtuse case).
*/
template <typename FT>
FT simplex_height_tan_form(FT r, FT d, FT phi)
{
  const FT pi = FT(3.14159265358979323846);
  const FT chi = std::abs(phi) < pi / 2 ? FT(1) : FT(-1);
  const FT t = std::tan(phi);
  return (r * r - d * d) * t / (chi * std::sqrt(r * r + (r * r - d * d) * t * t) + r);
}

/*!
  \brief The geometry of one simplex-mesh vertex relative to its three neighbours (see the notation
  at the top of this file).

  Degenerate configurations never produce NaN:
  - neighbours (nearly) collinear: `degenerate` is true, N = 0, F = P, h = 0, phi = 0,
    eps = (1/3, 1/3, 1/3), C = centroid of the neighbours, r = largest distance from C to a
    neighbour, R = +infinity;
  - P in the plane of its neighbours (h = 0): phi = 0 and R = +infinity.
*/
template <typename Kernel>
struct Simplex_vertex_geometry
{
  using FT = typename Kernel::FT;
  using Point_3 = typename Kernel::Point_3;
  using Vector_3 = typename Kernel::Vector_3;

  Vector_3 normal = Vector_3(0, 0, 0);      ///< N
  Point_3 projection = Point_3(0, 0, 0);    ///< F
  std::array<FT, 3> eps{{FT(1) / 3, FT(1) / 3, FT(1) / 3}}; ///< metric parameters
  Point_3 circumcenter = Point_3(0, 0, 0);  ///< C
  FT circumradius = 0;                      ///< r
  FT sphere_radius = std::numeric_limits<FT>::infinity(); ///< R
  FT phi = 0;                               ///< simplex angle in [-pi, pi]
  FT d = 0;                                 ///< |F - C|
  FT height = 0;                            ///< h = (P - F).N
  bool degenerate = false;                  ///< neighbours collinear (N undefined)
};

/*!
  \brief Computes the simplex geometry of the vertex `p` with neighbours `p1, p2, p3` in orientation
  order (on an outward-oriented mesh, (p2-p1) x (p3-p1) points outward).
*/
template <typename Point_3>
Simplex_vertex_geometry<typename CGAL::Kernel_traits<Point_3>::Kernel>
simplex_vertex_geometry(const Point_3& p, const Point_3& p1, const Point_3& p2, const Point_3& p3)
{
  using K = typename CGAL::Kernel_traits<Point_3>::Kernel;
  using FT = typename K::FT;
  using Vector_3 = typename K::Vector_3;
  static_assert(std::is_floating_point<FT>::value,
                "simplex geometry needs a kernel with a floating-point number type");
  Simplex_vertex_geometry<K> g;

  const Vector_3 a = p1 - p3, b = p2 - p3;
  const Vector_3 n = CGAL::cross_product(a, b); // = (p2-p1) x (p3-p1)
  const FT n2 = n.squared_length();
  const FT aa = a.squared_length(), bb = b.squared_length(), cc = (p2 - p1).squared_length();
  const FT scale2 = (std::max)(aa, (std::max)(bb, cc));
  // |a x b|^2 = |a|^2 |b|^2 sin^2: relative test on sin^2 of the largest angle's complement.
  if(!(n2 > FT(1e-24) * scale2 * scale2))
  {
    g.degenerate = true;
    g.projection = p;
    g.circumcenter = CGAL::centroid(p1, p2, p3);
    g.circumradius = std::sqrt((std::max)((g.circumcenter - p1).squared_length(),
                                          (std::max)((g.circumcenter - p2).squared_length(),
                                                     (g.circumcenter - p3).squared_length())));
    g.d = std::sqrt((p - g.circumcenter).squared_length());
    return g;
  }

  const FT nl = std::sqrt(n2);
  g.normal = n / nl;
  g.height = (p - p1) * g.normal;
  g.projection = p - g.height * g.normal;

  // Barycentric coordinates of F from signed sub-areas (the sub-triangle normals along n).
  const Point_3& f = g.projection;
  g.eps[0] = CGAL::cross_product(p2 - f, p3 - f) * n / n2;
  g.eps[1] = CGAL::cross_product(p3 - f, p1 - f) * n / n2;
  g.eps[2] = FT(1) - g.eps[0] - g.eps[1];

  // Circumcentre of p1 p2 p3 in 3D: p3 + ((|a|^2 b - |b|^2 a) x (a x b)) / (2 |a x b|^2).
  g.circumcenter = p3 + CGAL::cross_product(aa * b - bb * a, n) / (FT(2) * n2);
  g.circumradius = std::sqrt(aa * bb * cc) / (FT(2) * nl);
  g.d = std::sqrt((f - g.circumcenter).squared_length());

  const FT r = g.circumradius, h = g.height, d = g.d;
  if(h == FT(0)) return g; // flat: phi = 0, R infinite
  const FT y = FT(2) * r * h, x = r * r - d * d - h * h;
  g.phi = std::atan2(y, x);
  // R = sqrt(r^2 + t^2), t = (d^2 + h^2 - r^2) / (2h) = -x / (2h).
  g.sphere_radius = std::sqrt(y * y + x * x) / (FT(2) * std::abs(h));
  return g;
}

} // namespace internal
} // namespace CGAL_tubes

#endif // CGAL_TUBES_INTERNAL_SIMPLEX_GEOMETRY_H
