// Copyright (c) 2026 CGAL_tubes developers.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_TUBES_INTERNAL_JUNCTION_SHAPE_H
#define CGAL_TUBES_INTERNAL_JUNCTION_SHAPE_H

// The ideal surface around a junction as stage 1 sees it (paper 3.2 "Connection of branches"):
// the node sphere and, per link end, a tube from the node centre to the terminal ring plus the
// link's own segments out to it. Every piece group contains the centre, so the union is
// star-shaped from it and rays from the centre see one surface: junction vertices are placed
// where their ray leaves the union, and the group a ray leaves last tells creases apart.

#include <CGAL_tubes/internal/round_cone.h>
#include <CGAL_tubes/internal/vec3d.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

namespace CGAL_tubes {
namespace internal {

struct Junction_shape
{
  Vec3d centre{0, 0, 0};
  double radius = 0;
  std::vector<Round_cone> cones;        // the pieces: per link end, then the node sphere
  std::vector<std::size_t> group;       // per piece: the link end it belongs to (the sphere: its own)
  std::vector<std::size_t> group_begin; // pieces of group g: [group_begin[g], group_begin[g + 1])
  double reach = 0;                     // no piece reaches farther from the centre
};

// The farthest point along the ray from the junction's centre in direction `dir` (unit) that
// piece group `g` (a link's tube, or the node sphere) may hold: the far intersections with its
// pieces' bounding spheres (0 when the ray misses them all).
inline double group_bound(const Junction_shape& J, const Vec3d& dir, std::size_t g)
{
  double far = 0;
  for(std::size_t k = J.group_begin[g]; k < J.group_begin[g + 1]; ++k)
  {
    const Round_cone& c = J.cones[k];
    const Vec3d m = sub3(mul3(add3(c.a, c.b), 0.5), J.centre);
    const double rad = 0.5 * norm3(sub3(c.b, c.a)) + std::max(c.ra, c.rb);
    const double along = dot3(m, dir), off2 = dot3(m, m) - along * along;
    if(off2 <= rad * rad) far = std::max(far, along + std::sqrt(rad * rad - off2));
  }
  return far;
}

// Where a ray from `o` in direction `d` (unit) leaves a sphere or a cylinder-with-round-ends
// (ra == rb) starting at `o`: closed form, the hot path of the crease search. -1 otherwise.
inline double exit_from_start(const Round_cone& c, const Vec3d& o, const Vec3d& d)
{
  if(c.is_sphere && norm3(sub3(c.a, o)) == 0) return c.ra;
  if(c.is_sphere || c.ra != c.rb || norm3(sub3(c.a, o)) != 0) return -1;
  const double r = c.ra, du = dot3(d, c.u), side2 = std::max(0., 1 - du * du);
  if(du <= 0) return r; // backwards: through the start's sphere
  // Sideways through the cylinder, when that point lies before the far end.
  if(side2 > 0 && du * r <= c.L * std::sqrt(side2)) return r / std::sqrt(side2);
  // Through the far end's sphere (the larger root of |t d - L u|^2 = r^2).
  const double bl = du * c.L, disc = bl * bl - (c.L * c.L - r * r);
  return disc >= 0 ? bl + std::sqrt(disc) : r;
}

// How far a ray from the junction's centre stays inside piece group `g` (each group contains
// the centre, so it is one interval); `hi` bounds it from above.
inline double group_exit(const Junction_shape& J, const Vec3d& dir, std::size_t g, double hi = -1)
{
  // The first piece of every group starts at the centre; the segments beyond it (rare) need a
  // bisection over the whole group, from the first piece's exit outwards.
  const std::size_t first = J.group_begin[g], end = J.group_begin[g + 1];
  double lo = exit_from_start(J.cones[first], J.centre, dir);
  if(lo >= 0 && end == first + 1) return lo;
  auto inside = [&](double rho) {
    const Vec3d q = add3(J.centre, mul3(dir, rho));
    for(std::size_t k = first; k < end; ++k)
      if(J.cones[k].signed_distance(q) < 0) return true;
    return false;
  };
  if(hi < 0) hi = group_bound(J, dir, g);
  if(lo < 0) lo = 0;
  if(hi <= lo || (!inside(0.5 * (lo + hi)) && !inside(lo + 1e-9 * J.reach))) return lo;
  for(int i = 0; i < 48 && hi - lo > 1e-13 * J.reach; ++i)
  {
    const double mid = 0.5 * (lo + hi);
    (inside(mid) ? lo : hi) = mid;
  }
  return lo;
}

// How far a ray from the junction's centre stays inside the union of its pieces, and which group
// it leaves last (in `piece`, when not null).
inline double exit_distance(const Junction_shape& J, const Vec3d& dir, std::size_t* piece)
{
  // Ties go to the sphere, then to the first link: a tube as wide as the node coincides with
  // the sphere over a whole hemisphere, and rounding must not make a crease of it.
  const std::size_t groups = J.group_begin.size() - 1;
  double best = group_exit(J, dir, groups - 1);
  if(piece) *piece = groups - 1;
  for(std::size_t g = 0; g + 1 < groups; ++g)
  {
    const double bound = group_bound(J, dir, g);
    if(bound <= best + 1e-9 * J.radius) continue;
    const double rho = group_exit(J, dir, g, bound);
    if(rho > best + 1e-9 * J.radius) { best = rho; if(piece) *piece = g; }
  }
  return best;
}

// Where the ray from the junction's centre in direction `dir` leaves the junction, lifted by
// `outward_offset` times the node radius.
inline Vec3d junction_point(const Junction_shape& J, const Vec3d& dir, double outward_offset)
{
  return add3(J.centre, mul3(dir, exit_distance(J, dir, nullptr) + outward_offset * J.radius));
}

} // namespace internal
} // namespace CGAL_tubes

#endif // CGAL_TUBES_INTERNAL_JUNCTION_SHAPE_H
