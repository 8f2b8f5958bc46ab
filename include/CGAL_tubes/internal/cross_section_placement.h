// Copyright (c) 2026 CGAL_tubes developers.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_TUBES_INTERNAL_CROSS_SECTION_PLACEMENT_H
#define CGAL_TUBES_INTERNAL_CROSS_SECTION_PLACEMENT_H

// Where each simplex vertex goes (paper 3.2: "placing additional vertices at the barycenter of the
// triangles formed by the base edge of the polygon to connect to and the connecting cross-section
// vertex"). The barycentre of its triangle is moved onto the round cone of its segment (radially
// from the axis) or, at a junction, along the ray from the node centre onto the junction's pieces:
// both projections are radial graphs over convex pieces, so the placed surface follows the ideal
// one without folding. Every vertex is lifted by the outward offset, so the flat facets between
// vertices straddle the surface.

#include <CGAL_tubes/internal/cross_sections.h>
#include <CGAL_tubes/internal/junction_shape.h>
#include <CGAL_tubes/internal/primal_triangulation.h>
#include <CGAL_tubes/internal/round_cone.h>
#include <CGAL_tubes/internal/vec3d.h>

#include <algorithm>
#include <array>
#include <cstddef>
#include <vector>

namespace CGAL_tubes {
namespace internal {

/// The barycentre `bary` of a strip or cap triangle moved onto `cone` and lifted by
/// `outward_offset` times the local radius.
inline Vec3d place_on_cone(const Round_cone& cone, const Vec3d& bary, double outward_offset)
{
  if(!cone.is_sphere)
  {
    // Radially from the segment's axis line, not to the nearest point of the round cone: at a
    // mitre ring the strip reaches past the segment's end on the outer side of a bend.
    const double x = dot3(sub3(bary, cone.a), cone.u);
    const double t01 = std::min(1., std::max(0., x / cone.L));
    const double r = cone.ra + t01 * (cone.rb - cone.ra);
    const Vec3d axis = add3(cone.a, mul3(cone.u, x));
    const Vec3d radial = normalized(sub3(bary, axis), cone.e1);
    return add3(axis, mul3(radial, r * (1 + outward_offset)));
  }
  const Round_cone_eval e = cone.evaluate(bary);
  const Vec3d out = normalized(sub3(e.closest, bary), normalized(sub3(bary, cone.a), {0, 0, 1}));
  // The closest point lies along the cone's outward normal from inside points.
  const Vec3d normal = e.signed_distance < 0 ? out : mul3(out, -1.);
  return add3(e.closest, mul3(normal, outward_offset * e.local_radius));
}

/// The position of the simplex vertex dual to triangle `f`, as its placement says.
inline Vec3d place_dual_vertex(const Primal_triangulation& p, std::size_t f, double outward_offset)
{
  const std::array<std::size_t, 3>& t = p.tris[f];
  const Placement& pl = p.place[f];
  if(pl.kind == Placement_kind::JUNCTION) return junction_point(p.junctions[pl.index], pl.dir, outward_offset);
  const Vec3d bary = mul3(add3(add3(p.pos[t[0]], p.pos[t[1]]), p.pos[t[2]]), 1. / 3);
  return place_on_cone(p.cones[pl.index], bary, outward_offset);
}

/// Every simplex vertex placed (one per triangle, in triangle order).
inline std::vector<Vec3d> place_dual_vertices(const Primal_triangulation& p, double outward_offset)
{
  std::vector<Vec3d> at(p.tris.size());
  for(std::size_t f = 0; f < p.tris.size(); ++f) at[f] = place_dual_vertex(p, f, outward_offset);
  return at;
}

} // namespace internal
} // namespace CGAL_tubes

#endif // CGAL_TUBES_INTERNAL_CROSS_SECTION_PLACEMENT_H
