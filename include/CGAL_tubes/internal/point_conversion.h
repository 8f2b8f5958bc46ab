// Copyright (c) 2026 CGAL_tubes developers.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_TUBES_INTERNAL_POINT_CONVERSION_H
#define CGAL_TUBES_INTERNAL_POINT_CONVERSION_H

// The one place where kernel points and vectors become the library's double triples (Vec3d) and
// back. Where a computation runs in double on purpose (internal/vec3d.h says why), its inputs and
// outputs go through these helpers, so a reader finds every kernel <-> double crossing here.

#include <CGAL_tubes/internal/vec3d.h>

#include <CGAL/Kernel_traits.h>
#include <CGAL/number_utils.h>

#include <cstring>

namespace CGAL_tubes {
namespace internal {

/// The coordinates of a kernel `Point_3` or `Vector_3` (anything with x(), y(), z()) as doubles.
template <typename PointOrVector>
Vec3d to_array(const PointOrVector& p)
{
  return {CGAL::to_double(p.x()), CGAL::to_double(p.y()), CGAL::to_double(p.z())};
}

/// Whether two points are the same bit for bit (so that anything computed from one holds for the
/// other: the refinement's kept fit samples and settled vertices rely on it).
template <typename Point_3>
bool same_bits(const Point_3& p, const Point_3& q)
{
  const Vec3d a = to_array(p), b = to_array(q);
  return std::memcmp(a.data(), b.data(), sizeof(double) * 3) == 0;
}

/// The kernel point with the coordinates `v` (each converted to the point's `FT`).
template <typename Point_3>
Point_3 to_point(const Vec3d& v)
{
  using FT = typename CGAL::Kernel_traits<Point_3>::Kernel::FT;
  return Point_3(FT(v[0]), FT(v[1]), FT(v[2]));
}

/// The kernel vector with the coordinates `v` (each converted to the vector's `FT`).
template <typename Vector_3>
Vector_3 to_vector(const Vec3d& v)
{
  using FT = typename CGAL::Kernel_traits<Vector_3>::Kernel::FT;
  return Vector_3(FT(v[0]), FT(v[1]), FT(v[2]));
}

} // namespace internal
} // namespace CGAL_tubes

#endif // CGAL_TUBES_INTERNAL_POINT_CONVERSION_H
