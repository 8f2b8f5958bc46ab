// Copyright (c) 2026 CGAL_tubes developers.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_TUBES_INTERNAL_ROUND_CONE_H
#define CGAL_TUBES_INTERNAL_ROUND_CONE_H

// Exact signed distance to a round cone: the convex hull of two spheres (a, ra) and (b, rb), the
// piece of the ideal tube surface between two consecutive centerline samples (DESIGN section 7).
// Everything is computed in double: the ideal surface is a measuring device, not a predicate.
// At the end: the one builder that turns a centerline's samples into its cones.

#include <CGAL_tubes/internal/point_conversion.h>
#include <CGAL_tubes/internal/vec3d.h>

#include <CGAL/number_utils.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <vector>

namespace CGAL_tubes {
namespace internal {

/// Result of evaluating one round cone at a point.
struct Round_cone_eval
{
  double signed_distance;
  Vec3d closest;
  double local_radius;
};

/*
  The round cone, reduced to the plane of its axis and the query point (DESIGN section 7).
  In axis coordinates (x along the axis from a, y >= 0 the distance to the axis), the two circles
  are (0, ra) and (L, rb); with s = (ra - rb) / L and c = sqrt(1 - s^2) the common outer tangent has
  the outward normal n = (s, c) and touches the circles at ra n and (L, 0) + rb n. The coordinate
  w = (x, y) . (c, -s) along the tangent splits the plane: w < 0 is sphere a's cap, w > L c is
  sphere b's cap, in between the tangent line. This is exact inside as well: every interior point
  lies in the ball (of the lerped family) whose boundary is nearest to it.
  When one sphere contains the other (L <= |ra - rb|, including L = 0) the cone is that sphere.
*/
struct Round_cone
{
  Vec3d a{0, 0, 0}, b{0, 0, 0};
  double ra = 0, rb = 0;
  // Derived
  bool is_sphere = false; // one sphere contains the other: centre `a`, radius `ra` after set()
  Vec3d u{0, 0, 1};       // unit axis
  Vec3d e1{1, 0, 0}, e2{0, 1, 0}; // orthonormal frame around the axis (sampling, axis points)
  double L = 0, s = 0, c = 1;
  // Original radii for local_radius interpolation (kept even when reduced to a sphere).
  double r_max = 0;
  std::size_t link = 0, segment = 0;

  void set(const Vec3d& pa, double rpa, const Vec3d& pb, double rpb)
  {
    a = pa; b = pb;
    ra = std::max(0., rpa); rb = std::max(0., rpb);
    const Vec3d ab = sub3(b, a);
    L = norm3(ab);
    r_max = std::max(ra, rb);
    if(!(L > std::abs(ra - rb)))
    {
      // Degenerate: the bigger sphere (zero-length axis, or one ball inside the other).
      is_sphere = true;
      if(rb > ra) { a = b; ra = rb; }
      b = a; rb = ra;
      u = Vec3d{0, 0, 1};
      L = 0; s = 0; c = 1;
    }
    else
    {
      is_sphere = false;
      u = mul3(ab, 1. / L);
      s = (ra - rb) / L;
      c = std::sqrt(std::max(0., 1. - s * s));
    }
    e1 = any_orthogonal(u);
    e2 = cross3(u, e1);
  }

  std::array<double, 6> bbox() const
  {
    return {std::min(a[0] - ra, b[0] - rb), std::min(a[1] - ra, b[1] - rb), std::min(a[2] - ra, b[2] - rb),
            std::max(a[0] + ra, b[0] + rb), std::max(a[1] + ra, b[1] + rb), std::max(a[2] + ra, b[2] + rb)};
  }

  /// Signed distance only (the hot path of the nearest search).
  double signed_distance(const Vec3d& p) const
  {
    const Vec3d v = sub3(p, a);
    if(is_sphere) return norm3(v) - ra;
    const double x = dot3(v, u);
    // |v - x u| rather than sqrt(|v|^2 - x^2): the latter loses half the digits near the axis.
    const double y = norm3(sub3(v, mul3(u, x)));
    const double w = x * c - y * s;
    if(w < 0) return std::sqrt(x * x + y * y) - ra;
    if(w > L * c) return std::sqrt((x - L) * (x - L) + y * y) - rb;
    return x * s + y * c - ra;
  }

  Round_cone_eval evaluate(const Vec3d& p) const
  {
    Round_cone_eval r;
    const Vec3d v = sub3(p, a);
    if(is_sphere)
    {
      const double d = norm3(v);
      r.signed_distance = d - ra;
      r.closest = add3(a, mul3(d > 0 ? mul3(v, 1. / d) : e1, ra));
      r.local_radius = ra;
      return r;
    }
    const double x = dot3(v, u);
    const Vec3d perp = sub3(v, mul3(u, x));
    const double y = norm3(perp);
    // On the axis every direction is as close: take the frame's e1 (deterministic).
    const Vec3d ey = y > 0 ? mul3(perp, 1. / y) : e1;
    const double w = x * c - y * s;
    double cx, cy;
    if(w < 0)
    {
      const double d = std::sqrt(x * x + y * y);
      r.signed_distance = d - ra;
      if(d > 0) { cx = ra * x / d; cy = ra * y / d; }
      else { cx = ra * s; cy = ra * c; }
    }
    else if(w > L * c)
    {
      const double dx = x - L, d = std::sqrt(dx * dx + y * y);
      r.signed_distance = d - rb;
      if(d > 0) { cx = L + rb * dx / d; cy = rb * y / d; }
      else { cx = L + rb * s; cy = rb * c; }
    }
    else
    {
      r.signed_distance = x * s + y * c - ra;
      cx = x - r.signed_distance * s;
      cy = y - r.signed_distance * c;
    }
    r.closest = add3(a, add3(mul3(u, cx), mul3(ey, cy)));
    const double t = std::min(1., std::max(0., x / L));
    r.local_radius = ra + (rb - ra) * t;
    return r;
  }

  /// Radius interpolated at the projection of `p` on the axis (clamped to the segment).
  double local_radius(const Vec3d& p) const
  {
    if(is_sphere) return ra;
    const double t = std::min(1., std::max(0., dot3(sub3(p, a), u) / L));
    return ra + (rb - ra) * t;
  }

  // Areas of the three surface pieces of the cone's own boundary (Archimedes: a sphere zone's area
  // is 2 pi r times its height; the side is a frustum of slant length L c).
  double cap_a_area() const { return is_sphere ? 4 * pi_d * ra * ra : 2 * pi_d * ra * ra * (1 + s); }
  double cap_b_area() const { return is_sphere ? 0. : 2 * pi_d * rb * rb * (1 - s); }
  double side_area() const { return is_sphere ? 0. : pi_d * (ra + rb) * c * L * c; }
  double area() const { return cap_a_area() + cap_b_area() + side_area(); }

  /// A point of the cone's boundary from three uniform numbers in [0,1), uniform by area.
  Vec3d sample(double u0, double u1, double u2) const
  {
    const double total = area();
    const double phi = 2 * pi_d * u2;
    const Vec3d radial = add3(mul3(e1, std::cos(phi)), mul3(e2, std::sin(phi)));
    const double pick = u0 * total;
    if(is_sphere || pick < cap_a_area())
    {
      // Uniform in the axial coordinate on a sphere zone: x in [-ra, ra s].
      const double hi = is_sphere ? ra : ra * s;
      const double x = -ra + u1 * (hi + ra);
      const double y = std::sqrt(std::max(0., ra * ra - x * x));
      return add3(a, add3(mul3(u, x), mul3(radial, y)));
    }
    if(pick < cap_a_area() + cap_b_area())
    {
      const double x = rb * s + u1 * (rb - rb * s);
      const double y = std::sqrt(std::max(0., rb * rb - x * x));
      return add3(b, add3(mul3(u, x), mul3(radial, y)));
    }
    // Frustum between the tangent circles: density along the slant proportional to the radius.
    const double r0 = ra * c, r1 = rb * c;
    double tau;
    if(std::abs(r1 - r0) < 1e-12 * std::max(r0, r1)) tau = u1;
    else tau = (std::sqrt(r0 * r0 + (r1 * r1 - r0 * r0) * u1) - r0) / (r1 - r0);
    const double x0 = ra * s, x1 = L + rb * s;
    const double x = x0 + (x1 - x0) * tau, y = r0 + (r1 - r0) * tau;
    return add3(a, add3(mul3(u, x), mul3(radial, y)));
  }
};

/*
  The one way the radius becomes round cones (the ideal surface of DESIGN section 7):
  the cone between two consecutive samples (anything with `point` and `radius`), the cones of a
  link's chain, and the cones of a whole topology. The ideal surface, the stage-1 builder and the
  pipeline's overlap checks all build their cones here.
*/
template <typename Sample>
Round_cone round_cone_between(const Sample& a, const Sample& b)
{
  Round_cone cone;
  cone.set(to_array(a.point), CGAL::to_double(a.radius), to_array(b.point), CGAL::to_double(b.radius));
  return cone;
}

/// The cones between consecutive samples of `chain`, tagged with `link` and their segment index.
template <typename Sample>
void append_chain_cones(const std::vector<Sample>& chain, std::size_t link, std::vector<Round_cone>& cones)
{
  for(std::size_t i = 0; i + 1 < chain.size(); ++i)
  {
    Round_cone cone = round_cone_between(chain[i], chain[i + 1]);
    cone.link = link;
    cone.segment = i;
    cones.push_back(cone);
  }
}

/// The cones of link `l` of a `Centerline_topology`, from source to target (segment i joins
/// `topology.chain(l)[i]` and `[i + 1]`).
template <typename Topology>
std::vector<Round_cone> link_round_cones(const Topology& topology, std::size_t l)
{
  std::vector<Round_cone> cones;
  append_chain_cones(topology.chain(l), l, cones);
  return cones;
}

/// The cones of every link of a `Centerline_topology` (in link order), then a sphere for each
/// node without links, tagged `link = no_link`, `segment = node`.
template <typename Topology>
std::vector<Round_cone> topology_round_cones(const Topology& topology, std::size_t no_link)
{
  std::vector<Round_cone> cones;
  for(std::size_t l = 0; l < topology.links.size(); ++l) append_chain_cones(topology.chain(l), l, cones);
  for(std::size_t n = 0; n < topology.nodes.size(); ++n)
  {
    if(!topology.nodes[n].links.empty()) continue;
    const auto& s = topology.nodes[n].sample;
    Round_cone cone = round_cone_between(s, s);
    cone.link = no_link;
    cone.segment = n;
    cones.push_back(cone);
  }
  return cones;
}

} // namespace internal
} // namespace CGAL_tubes

#endif // CGAL_TUBES_INTERNAL_ROUND_CONE_H
