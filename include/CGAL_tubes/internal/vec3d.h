// Copyright (c) 2026 CGAL_tubes developers.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_TUBES_INTERNAL_VEC3D_H
#define CGAL_TUBES_INTERNAL_VEC3D_H

// The library's own double triples. Stage 1 and the ideal surface compute in double on purpose:
// they are constructions whose results are rounded to the output mesh anyway, and plain arrays keep
// the hot loops (ray casting, signed distances) free of kernel overhead. Kernel points enter and
// leave through internal/point_conversion.h only.

#include <array>
#include <cmath>

namespace CGAL_tubes {
namespace internal {

using Vec3d = std::array<double, 3>;
constexpr double pi_d = 3.14159265358979323846;

inline Vec3d sub3(const Vec3d& a, const Vec3d& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
inline Vec3d add3(const Vec3d& a, const Vec3d& b) { return {a[0] + b[0], a[1] + b[1], a[2] + b[2]}; }
inline Vec3d mul3(const Vec3d& a, double s) { return {a[0] * s, a[1] * s, a[2] * s}; }
inline double dot3(const Vec3d& a, const Vec3d& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
inline double norm3(const Vec3d& a) { return std::sqrt(dot3(a, a)); }
inline Vec3d cross3(const Vec3d& a, const Vec3d& b)
{
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}

/// A unit vector orthogonal to the unit vector `u`, chosen deterministically.
inline Vec3d any_orthogonal(const Vec3d& u)
{
  // Cross with the coordinate axis least aligned with u: never close to parallel.
  const double ax = std::abs(u[0]), ay = std::abs(u[1]), az = std::abs(u[2]);
  Vec3d e = (ax <= ay && ax <= az) ? Vec3d{1, 0, 0} : (ay <= az ? Vec3d{0, 1, 0} : Vec3d{0, 0, 1});
  Vec3d w = cross3(u, e);
  return mul3(w, 1. / norm3(w));
}

} // namespace internal
} // namespace CGAL_tubes

#endif // CGAL_TUBES_INTERNAL_VEC3D_H
