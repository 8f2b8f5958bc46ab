// Copyright (c) 2026 CGAL_tubes developers.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_TUBES_INTERNAL_RING_PLANES_H
#define CGAL_TUBES_INTERNAL_RING_PLANES_H

/*
  Ring planes and corners of a link (paper 3.2: the cross-sections the rings are placed on).
  Between kept cross-sections the tube is a straight round cone, so a ring's plane bisects the two
  segments that meet there (a mitre; the smoothed tangent of the dense input can be far from it
  once thinning has removed samples). Where a long segment meets a corner, the simplex faces around
  the corner ring would span the whole segment and cut the corner through the tube; an extra ring
  perpendicular to the segment, 1.5 radii from the corner, keeps those faces short. Terminal rings
  at junctions bisect the way in from the node and the first segment.
*/

#include <CGAL_tubes/internal/cross_sections.h>
#include <CGAL_tubes/internal/round_cone.h>
#include <CGAL_tubes/internal/vec3d.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

namespace CGAL_tubes {
namespace internal {

/// Turns sharper than this are mitred as if they were this sharp (tan(theta / 2) stays finite).
constexpr double max_mitre_turn = 165 * pi_d / 180;

/// The unit directions of a link's segments and the turn (radians) at each station.
struct Segment_turns
{
  std::vector<Vec3d> dir;   ///< dir[k]: from station k to k + 1
  std::vector<double> turn; ///< turn[k]: between dir[k - 1] and dir[k] (0 at both ends)
};

inline Segment_turns measure_turns(const std::vector<Station>& st)
{
  Segment_turns m;
  const std::size_t n = st.size();
  m.dir.assign(n > 1 ? n - 1 : 0, Vec3d{0, 0, 1});
  m.turn.assign(n, 0.0);
  for(std::size_t k = 0; k + 1 < n; ++k) m.dir[k] = normalized(sub3(st[k + 1].c, st[k].c), st[k].n);
  for(std::size_t k = 1; k + 1 < n; ++k)
    m.turn[k] = std::acos(std::min(1., std::max(-1., dot3(m.dir[k - 1], m.dir[k]))));
  return m;
}

/// A corner station is dropped only when the round cone of its neighbours covers its ball but for
/// this fraction of its radius (as thinning's `coverage_tolerance`): no part of the input is lost.
constexpr double corner_drop_coverage = 0.25;

/// Whether the ball of interior station k lies in the round cone between its neighbours, within
/// `corner_drop_coverage` of its radius (the cone is convex, its signed distance exact inside).
inline bool covered_without(const std::vector<Station>& st, std::size_t k)
{
  Round_cone cone;
  cone.set(st[k - 1].c, st[k - 1].r, st[k + 1].c, st[k + 1].r);
  return cone.signed_distance(st[k].c) + st[k].r <= corner_drop_coverage * st[k].r;
}

/*
  Straight stretches (opt-in, off in both presets: `Initial_mesh_parameters::straight_stretch_tolerance`): a
  station is dropped when the round cone between its kept neighbours stands for it, its ball
  included: its centre lies within `tolerance` x its radius of that cone's axis, between the ends,
  and its radius within `tolerance` x itself of the linear interpolation of theirs. The union of
  the round cones through the dropped stations then lies within about that much of the one cone,
  so the initial mesh is as accurate there as with every station, with fewer rings. Greedy from
  the first station: each kept station reaches as far as the stations in between allow, at most
  `max_straight_span` stations and `max_straight_span_radii` radii. End stations always stay. A
  negative tolerance keeps every station.
*/
inline bool stands_for(const Station& a, const Station& b, const Station& s, double tolerance)
{
  const Vec3d ab = sub3(b.c, a.c);
  const double L2 = dot3(ab, ab);
  if(!(L2 > 0)) return false;
  const double t = dot3(sub3(s.c, a.c), ab) / L2;
  if(t <= 0 || t >= 1) return false;
  const Vec3d off = sub3(s.c, add3(a.c, mul3(ab, t)));
  const double r = a.r + t * (b.r - a.r);
  const double tol = tolerance * s.r;
  return norm3(off) <= tol && std::abs(s.r - r) <= tol;
}

/// How many stations one straight span may skip at most: keeps the greedy linear in a long link.
constexpr std::size_t max_straight_span = 32;
/// A straight span is at most this many radii (the larger end's) long: the simplex faces of one
/// strip stay short enough for the refinement (OpenCCO's long GXL segments lost half their
/// accuracy, 0.032 / 0.107 -> 0.067 / 0.234, with unbounded spans and junction ends).
constexpr double max_straight_span_radii = 8;

inline std::vector<Station> drop_straight_stations(const std::vector<Station>& st, double tolerance)
{
  if(tolerance < 0 || st.size() < 3) return st;
  std::vector<Station> out{st.front()};
  std::size_t a = 0;
  while(a + 1 < st.size())
  {
    // The farthest b such that the cone a-b stands for every station strictly between them.
    std::size_t b = a + 1;
    for(std::size_t c = a + 2; c < st.size() && c <= a + max_straight_span; ++c)
    {
      bool all = norm3(sub3(st[c].c, st[a].c)) <= max_straight_span_radii * std::max(st[a].r, st[c].r);
      for(std::size_t i = a + 1; i < c && all; ++i) all = stands_for(st[a], st[c], st[i], tolerance);
      if(!all) break;
      b = c;
    }
    out.push_back(st[b]);
    a = b;
  }
  return out;
}

/*
  The mitre of a turn theta reaches r tan(theta / 2) along each segment; where two mitres of one
  segment would cross, the segment is too short for both corners: drop the gentler one (the tube
  then turns once, by about the sum, at the other). Repeated until every segment has room. A
  station whose ball its neighbours' cone would not cover stays (the other one goes if it may, else
  both stay): a trunk of radius 1 turning by 125 degrees into a child of radius 0.09 (furcation
  case 3 of the benchmark) lost its end ball when the corner went.
*/
inline void drop_crowded_corners(std::vector<Station>& st, Segment_turns& m)
{
  for(bool changed = true; changed && st.size() > 2;)
  {
    changed = false;
    for(std::size_t k = 0; k + 1 < st.size() && !changed; ++k)
    {
      const double L = norm3(sub3(st[k + 1].c, st[k].c));
      const double ra = st[k].r, rb = st[k + 1].r;
      const double need = 1.1 * (ra * std::tan(0.5 * std::min(m.turn[k], max_mitre_turn)) +
                                 rb * std::tan(0.5 * std::min(m.turn[k + 1], max_mitre_turn)));
      if(L >= need) continue;
      const bool k_interior = k > 0, k1_interior = k + 2 < st.size();
      if(!k_interior && !k1_interior) continue;
      std::size_t drop = !k_interior ? k + 1 : !k1_interior ? k : (m.turn[k] <= m.turn[k + 1] ? k : k + 1);
      if(!covered_without(st, drop))
      {
        const std::size_t other = drop == k ? k + 1 : k;
        const bool other_interior = other == k ? k_interior : k1_interior;
        if(!other_interior || !covered_without(st, other)) continue;
        drop = other;
      }
      st.erase(st.begin() + long(drop));
      m = measure_turns(st);
      changed = true;
    }
  }
}

/*
  The ring planes: interior rings bisect their two segments, stretched into the mitre ellipse;
  end rings at caps are perpendicular to their segment; terminal rings at junctions bisect the
  way in from the node centre (`source_centre`, `target_centre`) and the first segment.
*/
inline std::vector<Station> mitre_rings(const std::vector<Station>& st, const Segment_turns& m, bool junction_first,
                                        bool junction_last, const Vec3d& source_centre, const Vec3d& target_centre)
{
  const std::size_t n = st.size();
  const std::vector<Vec3d>& dir = m.dir;
  std::vector<Station> out = st;
  for(std::size_t k = 0; k < n; ++k)
  {
    if(k > 0 && k + 1 < n)
    {
      out[k].n = normalized(add3(dir[k - 1], dir[k]), dir[k]);
      // The mitre of two straight tubes of radius r turning by theta is an ellipse with
      // semi-axes r and r / cos(theta / 2): the ring there is exactly where the two tubes meet,
      // so neither strip enters the other tube on the inner side of the bend.
      const Vec3d bend = sub3(dir[k], dir[k - 1]);
      if(norm3(bend) > 1e-9)
      {
        out[k].stretch_dir = normalized(bend, any_orthogonal(out[k].n));
        out[k].stretch = 1.0 / std::cos(0.5 * std::min(m.turn[k], max_mitre_turn));
      }
    }
    else if(k == 0 && !junction_first) out[k].n = dir[0];
    else if(k + 1 == n && !junction_last) out[k].n = dir[n - 2];
    else if(k == 0)
    {
      const Vec3d in = normalized(sub3(st[0].c, source_centre), dir[0]);
      out[0].n = normalized(add3(in, dir[0]), dir[0]);
    }
    else
    {
      const Vec3d out_dir = normalized(sub3(target_centre, st[n - 1].c), dir[n - 2]);
      out[n - 1].n = normalized(add3(dir[n - 2], out_dir), dir[n - 2]);
    }
  }
  return out;
}

/*
  Where a long segment meets a corner, the simplex faces around the mitre ring would span the
  whole segment; a ring perpendicular to the segment just past the mitre keeps them short. `st`
  are the stations before mitring (their geometry), `rings` after (what is kept).
*/
inline std::vector<Station> add_corner_rings(const std::vector<Station>& st, const std::vector<Station>& rings,
                                             const Segment_turns& m, bool junction_first, bool junction_last,
                                             const Vec3d& source_centre, const Vec3d& target_centre,
                                             bool straight_junction_ends)
{
  const double corner = 20 * pi_d / 180;
  const std::size_t n = st.size();
  const std::vector<Vec3d>& dir = m.dir;
  const std::vector<double>& turn = m.turn;
  std::vector<Station> result;
  for(std::size_t k = 0; k < n; ++k)
  {
    result.push_back(rings[k]);
    if(k + 1 == n) break;
    const double L = norm3(sub3(st[k + 1].c, st[k].c));
    const double ra = st[k].r, rb = st[k + 1].r;
    const double da = ra * (std::tan(0.5 * std::min(turn[k], max_mitre_turn)) + 1.0);
    const double db = rb * (std::tan(0.5 * std::min(turn[k + 1], max_mitre_turn)) + 1.0);
    if(L <= 1.5 * (da + db) || L <= 4 * std::max(ra, rb)) continue;
    auto at = [&](double d, std::size_t nearest) {
      Station x;
      const double t = d / L;
      x.c = add3(st[k].c, mul3(sub3(st[k + 1].c, st[k].c), t));
      x.r = ra + t * (rb - ra);
      x.n = dir[k];
      x.chain_index = st[nearest].chain_index;
      return x;
    };
    // A face around the mitre reaches a third of the segment; bent by theta there it strays by
    // about (L / 3) sin(theta / 2) from the tube: keep that below a fifth of the radius.
    const double corner_a = std::min(corner, 2 * std::asin(std::min(1., 0.6 * ra / L)));
    const double corner_b = std::min(corner, 2 * std::asin(std::min(1., 0.6 * rb / L)));
    // A terminal ring at a junction turns from the way in from the node; with the straight-stretch
    // rule on, a terminal ring on the line from the node (within the corner angle) is no corner
    // on a segment a straight span may be (`max_straight_span_radii`).
    auto junction_corner = [&](const Vec3d& way_in, double limit) {
      if(!straight_junction_ends || L > max_straight_span_radii * std::max(ra, rb)) return true;
      const Vec3d in = normalized(way_in, dir[k]);
      return std::acos(std::min(1., std::max(-1., dot3(in, dir[k])))) > limit;
    };
    if(turn[k] > corner_a || (k == 0 && junction_first && junction_corner(sub3(st[0].c, source_centre), corner_a)))
      result.push_back(at(da, k));
    if(turn[k + 1] > corner_b ||
       (k + 2 == n && junction_last && junction_corner(sub3(target_centre, st[n - 1].c), corner_b)))
      result.push_back(at(L - db, k + 1));
  }
  return result;
}

/// The rings of a link from its terminal stations `st`: straight stretches thinned (when
/// `straight_stretch_tolerance` >= 0; then a straight way in from a junction node is no corner
/// either), crowded corners dropped, mitred, and corner rings added (see the top of this file).
inline std::vector<Station> resolve_corners(std::vector<Station> st, bool junction_first, bool junction_last,
                                            const Vec3d& source_centre, const Vec3d& target_centre,
                                            double straight_stretch_tolerance = -1)
{
  st = drop_straight_stations(st, straight_stretch_tolerance);
  Segment_turns m = measure_turns(st);
  drop_crowded_corners(st, m);
  if(st.size() < 2) return st;
  const std::vector<Station> rings = mitre_rings(st, m, junction_first, junction_last, source_centre, target_centre);
  return add_corner_rings(st, rings, m, junction_first, junction_last, source_centre, target_centre,
                          straight_stretch_tolerance >= 0);
}

} // namespace internal
} // namespace CGAL_tubes

#endif // CGAL_TUBES_INTERNAL_RING_PLANES_H
