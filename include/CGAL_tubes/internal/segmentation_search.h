// Copyright (c) 2026 CGAL_tubes developers.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_TUBES_INTERNAL_SEGMENTATION_SEARCH_H
#define CGAL_TUBES_INTERNAL_SEGMENTATION_SEARCH_H

// The search of the segmentation force (paper 3.3: "searching the closest boundary voxel in the
// direction of each vertex' normal"): along a line, the closest zero crossing of an implicit
// function f, bracketed by steps of at most half a voxel and then located by false position to a
// small fraction of a voxel.

#include <array>
#include <cmath>
#include <cstddef>
#include <optional>

namespace CGAL_tubes {
namespace internal {

/// The point p + t u.
inline std::array<double, 3> along(const std::array<double, 3>& p, const std::array<double, 3>& u, double t)
{
  return {{p[0] + t * u[0], p[1] + t * u[1], p[2] + t * u[2]}};
}

/// The root of f(p + t u) in [a, b] where f(a) = fa and f(b) = fb have opposite signs (Illinois
/// false position: superlinear on a trilinear segment, never leaves the bracket).
template <typename F>
double bracketed_root(const F& f, const std::array<double, 3>& p, const std::array<double, 3>& u, double a,
                      double fa, double b, double fb, double tolerance)
{
  int side = 0;
  for(int it = 0; it < 60 && b - a > tolerance; ++it)
  {
    const double t = (fa == fb) ? 0.5 * (a + b) : (a * fb - b * fa) / (fb - fa);
    const double ft = f(along(p, u, t));
    if(ft == 0) return t;
    if((ft < 0) == (fa < 0))
    {
      a = t; fa = ft;
      if(side == -1) fb *= 0.5;
      side = -1;
    }
    else
    {
      b = t; fb = ft;
      if(side == 1) fa *= 0.5;
      side = 1;
    }
  }
  return (fa == fb) ? 0.5 * (a + b) : (a * fb - b * fa) / (fb - fa);
}

/*!
  The closest t in [-reach, reach] where f(p + t u) crosses zero, stepping by at most `step`
  outward from t = 0 in both directions. With `outward_only`, only crossings where f rises
  through zero with t (inside at smaller t, outside at larger t: the surface that a vertex with
  outward normal u belongs on) count; an entry into another structure does not. Crossings closer
  than a step apart can be missed (features thinner than half a voxel).
*/
template <typename F>
std::optional<double> closest_crossing(const F& f, const std::array<double, 3>& p, const std::array<double, 3>& u,
                                       double reach, double step, bool outward_only, double tolerance)
{
  if(!(reach > 0) || !(step > 0)) return std::nullopt;
  const std::size_t n = std::size_t(std::ceil(reach / step));
  const double h = reach / double(n);
  const double f0 = f(p);
  if(f0 == 0) return 0.0;
  double fwd = f0, bwd = f0; // f at the last forward and backward points
  for(std::size_t k = 1; k <= n; ++k)
  {
    const double tf = h * double(k), tb = -h * double(k);
    const double ff = f(along(p, u, tf)), fb = f(along(p, u, tb));
    auto crosses = [&](double lo_value, double hi_value) { // values at the smaller and larger t
      if(outward_only) return lo_value < 0 && hi_value >= 0;
      return (lo_value < 0) != (hi_value < 0);
    };
    std::optional<double> forward, backward;
    if(crosses(fwd, ff)) forward = bracketed_root(f, p, u, tf - h, fwd, tf, ff, tolerance);
    if(crosses(fb, bwd)) backward = bracketed_root(f, p, u, tb, fb, tb + h, bwd, tolerance);
    if(forward && backward) return std::abs(*forward) <= std::abs(*backward) ? forward : backward;
    if(forward) return forward;
    if(backward) return backward;
    fwd = ff;
    bwd = fb;
  }
  return std::nullopt;
}

} // namespace internal
} // namespace CGAL_tubes

#endif // CGAL_TUBES_INTERNAL_SEGMENTATION_SEARCH_H
