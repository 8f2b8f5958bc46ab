// Copyright (c) 2026 CGAL_tubes developers.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_TUBES_INTERNAL_CROSS_SECTIONS_H
#define CGAL_TUBES_INTERNAL_CROSS_SECTIONS_H

// Cross-section rings of stage 1 (paper 3.2, DESIGN 4.4): how many vertices a ring gets and where
// they sit, with frames transported along a link so consecutive rings do not twist.

#include <CGAL_tubes/internal/point_conversion.h>
#include <CGAL_tubes/internal/round_cone.h>
#include <CGAL_tubes/internal/vec3d.h>

#include <CGAL/number_utils.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

namespace CGAL_tubes {
namespace internal {

/// A cross-section: centre, radius, unit normal, and the index of its sample in the link's chain.
struct Station
{
  Vec3d c{0, 0, 0};
  double r = 0;
  Vec3d n{0, 0, 1};
  std::size_t chain_index = 0;
  /// A mitre ring at a corner is an ellipse: stretched by `stretch` along `stretch_dir` (in its plane).
  Vec3d stretch_dir{0, 0, 0};
  double stretch = 1;
};

/*!
  Ring size from the chord (sagitta) tolerance: r (1 - cos(pi/m)) <= eps r gives
  m = ceil(pi / acos(1 - eps)) (DESIGN 4.4); the tolerance is the tighter of the relative one and
  the absolute one divided by the radius, so thick trunks get more vertices than thin twigs.
*/
inline std::size_t ring_size(double radius, double relative_tolerance, double absolute_tolerance,
                             std::size_t floor_size, std::size_t ceiling_size)
{
  double eps = relative_tolerance;
  if(absolute_tolerance > 0 && radius > 0) eps = std::min(eps, absolute_tolerance / radius);
  eps = std::min(std::max(eps, 1e-6), 1.0);
  const double m = std::ceil(pi_d / std::acos(1 - eps) - 1e-9);
  return std::min(ceiling_size, std::max(floor_size, std::size_t(std::max(3.0, m))));
}

inline Vec3d normalized(const Vec3d& v, const Vec3d& fallback)
{
  const double l = norm3(v);
  return (l > 0 && std::isfinite(l)) ? mul3(v, 1. / l) : fallback;
}

/// The cross-section of a centerline sample (anything with `point`, `radius`, `normal`) at index
/// `chain_index` of its link's chain; a null normal becomes (0, 0, 1).
template <typename Sample>
Station station_of(const Sample& s, std::size_t chain_index)
{
  Station st;
  st.c = to_array(s.point);
  st.r = CGAL::to_double(s.radius);
  st.n = normalized(to_array(s.normal), {0, 0, 1});
  st.chain_index = chain_index;
  return st;
}

/// The round cone between two cross-sections (their centres and radii).
inline Round_cone cone_between_stations(const Station& a, const Station& b)
{
  Round_cone cone;
  cone.set(a.c, a.r, b.c, b.r);
  return cone;
}

/// Rotates the unit vector `e` by the smallest rotation taking unit `from` to unit `to`
/// (parallel transport of the ring frame: no twist is introduced along a link).
inline Vec3d transport(const Vec3d& e, const Vec3d& from, const Vec3d& to)
{
  const Vec3d axis = cross3(from, to);
  const double s = norm3(axis), c = dot3(from, to);
  Vec3d out;
  if(s < 1e-12) out = c > 0 ? e : mul3(e, -1.);
  else
  {
    const Vec3d k = mul3(axis, 1. / s);
    // Rodrigues' formula.
    out = add3(add3(mul3(e, c), mul3(cross3(k, e), s)), mul3(k, dot3(k, e) * (1 - c)));
  }
  // Re-orthogonalise against the new normal: keeps the frame exact over long links.
  out = sub3(out, mul3(to, dot3(out, to)));
  return normalized(out, any_orthogonal(to));
}

/// The m points of a ring: c + r (cos t e1 + sin t e2), t = 2 pi (j + phase) / m.
inline std::vector<Vec3d> ring_points(const Station& s, const Vec3d& e1, std::size_t m, double phase = 0)
{
  const Vec3d e2 = cross3(s.n, e1);
  std::vector<Vec3d> out(m);
  for(std::size_t j = 0; j < m; ++j)
  {
    const double t = 2 * pi_d * (double(j) + phase) / double(m);
    Vec3d v = add3(mul3(e1, s.r * std::cos(t)), mul3(e2, s.r * std::sin(t)));
    if(s.stretch != 1) v = add3(v, mul3(s.stretch_dir, (s.stretch - 1) * dot3(v, s.stretch_dir)));
    out[j] = add3(s.c, v);
  }
  return out;
}

} // namespace internal
} // namespace CGAL_tubes

#endif // CGAL_TUBES_INTERNAL_CROSS_SECTIONS_H
