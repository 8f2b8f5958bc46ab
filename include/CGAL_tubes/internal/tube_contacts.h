// Copyright (c) 2026 CGAL_tubes developers.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_TUBES_INTERNAL_TUBE_CONTACTS_H
#define CGAL_TUBES_INTERNAL_TUBE_CONTACTS_H

// Shallow contacts of the ideal tubes (issue 13). Where two tubes of the input overlap by less
// than the sagitta of their polygons (r (1 - cos(pi / m)) with m-vertex rings: 0.076 r at the
// compact resolution's 8), the flat facets of the two meshes lie inside the ideal surfaces and
// need not meet: the union then misses the handle the true shape has there
// (vascgraph_GraphValidationtrue, manual section 13). `tube_contacts()` finds the places where
// the ideal tubes overlap away from where the centerline joins them; `reach_contacts()` moves the
// triangle vertices of both tubes there radially outwards, towards the other tube, by the
// polygon's excess over the round tube (r (1 / cos(pi / m) - 1)), so that the two meshes
// intersect and their union has the contact. Each test is sound in the direction of
// internal/tube_overlap.h: a contact is only reported where two balls of the ideal surface overlap.

#include <CGAL_tubes/Centerline_topology.h>
#include <CGAL_tubes/internal/point_conversion.h>
#include <CGAL_tubes/internal/tube_overlap.h>
#include <CGAL_tubes/internal/vec3d.h>

#include <CGAL/Bbox_3.h>
#include <CGAL/box_intersection_d.h>
#include <CGAL/number_utils.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <deque>
#include <functional>
#include <limits>
#include <map>
#include <unordered_map>
#include <vector>

namespace CGAL_tubes {
namespace internal {

/// Two overlapping balls of the ideal tubes of segments `x` and `y` (their deepest overlap).
struct Tube_contact
{
  Tube_segment x, y;
  std::size_t link_x = 0, link_y = 0; ///< the links of x and y
  double s = 0, t = 0; ///< the parameters of the two balls on x and y
  double gap = 0;      ///< |P - Q| - rP - rQ (negative)
  Vec3d P() const { return x.at(s); }
  Vec3d Q() const { return y.at(t); }
};

/*
  Every pair of segments of `t` whose ideal tubes overlap where the centerline does not join them
  nearby: the centerline path between the two segments leaves the ball of radius
  max(2 (rP + rQ), 2.5 r) around the midpoint of the overlapping balls (r: the radius of each
  sample on the path; the 2.5 node radii are tube_overlap.h's junction zone). A junction, a bend
  or neighbouring segments do not qualify; a hairpin, a loop that comes back to touch itself or
  two branches that run into each other do. Only contacts with `-gap < max_depth(rP, rQ)` are
  returned (the shallow ones; `max_depth` returning infinity gives all), and of those only the
  ones with no deeper contact within 2 (rP + rQ) of their midpoint (the flanks of a crossing).
*/
template <typename K>
std::vector<Tube_contact> tube_contacts(const Centerline_topology<K>& t,
                                        const std::function<double(double, double)>& max_depth)
{
  // Samples as graph vertices: nodes first, then each link's interior samples.
  const std::size_t N = t.nodes.size();
  std::vector<std::size_t> first(t.links.size() + 1, N);
  for(std::size_t l = 0; l < t.links.size(); ++l) first[l + 1] = first[l] + t.links[l].samples.size();
  std::vector<Vec3d> where(first.back());
  std::vector<double> radius(first.back());
  std::vector<std::vector<std::size_t>> next(first.back());
  struct Seg
  {
    Tube_segment s;
    std::size_t u, v; // graph vertices of its ends
    std::size_t link;
  };
  std::vector<Seg> segs;
  for(std::size_t n = 0; n < N; ++n)
  {
    where[n] = to_array(t.nodes[n].sample.point);
    radius[n] = CGAL::to_double(t.nodes[n].sample.radius);
  }
  for(std::size_t l = 0; l < t.links.size(); ++l)
  {
    const auto c = t.chain(l);
    std::vector<std::size_t> id(c.size());
    id.front() = t.links[l].source;
    id.back() = t.links[l].target;
    for(std::size_t k = 1; k + 1 < c.size(); ++k)
    {
      id[k] = first[l] + k - 1;
      where[id[k]] = to_array(c[k].point);
      radius[id[k]] = CGAL::to_double(c[k].radius);
    }
    for(std::size_t k = 0; k + 1 < c.size(); ++k)
    {
      segs.push_back({{to_array(c[k].point), to_array(c[k + 1].point), CGAL::to_double(c[k].radius),
                       CGAL::to_double(c[k + 1].radius)},
                      id[k], id[k + 1], l});
      next[id[k]].push_back(id[k + 1]);
      next[id[k + 1]].push_back(id[k]);
    }
  }
  // Candidate pairs: boxes of the segments grown by their radii.
  using Box = CGAL::Box_intersection_d::Box_with_info_d<double, 3, std::size_t>;
  std::vector<Box> boxes;
  boxes.reserve(segs.size());
  for(std::size_t i = 0; i < segs.size(); ++i)
  {
    const Tube_segment& s = segs[i].s;
    const double r = std::max(s.r0, s.r1);
    double lo[3], hi[3];
    for(int k = 0; k < 3; ++k)
    {
      lo[k] = std::min(s.p0[k], s.p1[k]) - r;
      hi[k] = std::max(s.p0[k], s.p1[k]) + r;
    }
    boxes.push_back(Box(CGAL::Bbox_3(lo[0], lo[1], lo[2], hi[0], hi[1], hi[2]), i));
  }
  std::vector<std::pair<std::size_t, std::size_t>> candidates;
  CGAL::box_self_intersection_d(boxes.begin(), boxes.end(), [&](const Box& a, const Box& b) {
    candidates.push_back({std::min(a.info(), b.info()), std::max(a.info(), b.info())});
  });
  std::sort(candidates.begin(), candidates.end());
  // Whether the centerline joins the ends of segments i and j inside the ball (M, R(r)).
  auto joined_near = [&](const Seg& a, const Seg& b, const Vec3d& M, double lim) {
    std::deque<std::size_t> queue{a.u, a.v};
    std::map<std::size_t, bool> seen{{a.u, true}, {a.v, true}};
    while(!queue.empty())
    {
      const std::size_t x = queue.front();
      queue.pop_front();
      if(x == b.u || x == b.v) return true;
      for(std::size_t y : next[x])
      {
        if(seen.count(y)) continue;
        seen[y] = true;
        // The ends of the other segment are reached whatever their distance (neighbours).
        if(y == b.u || y == b.v || norm3(sub3(where[y], M)) <= std::max(lim, 2.5 * radius[y])) queue.push_back(y);
      }
    }
    return false;
  };
  std::vector<Tube_contact> all;
  std::vector<bool> shallow;
  for(const auto& c : candidates)
  {
    const Seg &a = segs[c.first], &b = segs[c.second];
    if(a.u == b.u || a.u == b.v || a.v == b.u || a.v == b.v) continue;
    const Tube_gap g = tube_segment_gap(a.s, b.s);
    if(!(g.gap < 0)) continue;
    const double rP = a.s.radius(g.s), rQ = b.s.radius(g.t);
    const Vec3d M = mul3(add3(a.s.at(g.s), b.s.at(g.t)), 0.5);
    if(joined_near(a, b, M, 2 * (rP + rQ))) continue;
    Tube_contact k;
    k.x = a.s;
    k.y = b.s;
    k.link_x = a.link;
    k.link_y = b.link;
    k.s = g.s;
    k.t = g.t;
    k.gap = g.gap;
    all.push_back(k);
    shallow.push_back(-g.gap < max_depth(rP, rQ));
  }
  // The segment pairs next to a deep overlap (a crossing) overlap shallowly too: they are part of
  // that overlap, which the meshes already reach, not a contact of their own.
  std::vector<Tube_contact> out;
  for(std::size_t i = 0; i < all.size(); ++i)
  {
    if(!shallow[i]) continue;
    const Vec3d M = mul3(add3(all[i].P(), all[i].Q()), 0.5);
    const double reach = 2 * (all[i].x.radius(all[i].s) + all[i].y.radius(all[i].t));
    bool next_to_deep = false;
    for(std::size_t j = 0; j < all.size() && !next_to_deep; ++j)
      next_to_deep = !shallow[j] && norm3(sub3(mul3(add3(all[j].P(), all[j].Q()), 0.5), M)) < reach;
    if(!next_to_deep) out.push_back(all[i]);
  }
  return out;
}

/*
  Moves each side of the contacts (found on the input's topology) onto the nearest segment of
  `built`'s (the thinned, repaired topology the mesh is built from, whose link numbers the faces
  carry): the segment whose axis passes closest to the contact's ball centre, and the parameter
  of that centre's projection on it. The contact's gap stays the input's.
*/
template <typename K>
void attach_contacts(std::vector<Tube_contact>& contacts, const Centerline_topology<K>& built)
{
  struct Seg
  {
    Tube_segment s;
    std::size_t link;
  };
  std::vector<Seg> segs;
  for(std::size_t l = 0; l < built.links.size(); ++l)
  {
    const auto c = built.chain(l);
    for(std::size_t k = 0; k + 1 < c.size(); ++k)
      segs.push_back({{to_array(c[k].point), to_array(c[k + 1].point), CGAL::to_double(c[k].radius),
                       CGAL::to_double(c[k + 1].radius)},
                      l});
  }
  auto project = [](const Tube_segment& x, const Vec3d& p) {
    const Vec3d d = sub3(x.p1, x.p0);
    const double len2 = dot3(d, d);
    return len2 > 0 ? std::min(1., std::max(0., dot3(sub3(p, x.p0), d) / len2)) : 0.;
  };
  for(Tube_contact& c : contacts)
    for(int side = 0; side < 2; ++side)
    {
      const Vec3d p = side == 0 ? c.P() : c.Q();
      double best = std::numeric_limits<double>::infinity();
      for(const Seg& g : segs)
      {
        const double u = project(g.s, p), d = norm3(sub3(g.s.at(u), p));
        if(d < best)
        {
          best = d;
          (side == 0 ? c.x : c.y) = g.s;
          (side == 0 ? c.s : c.t) = u;
          (side == 0 ? c.link_x : c.link_y) = g.link;
        }
      }
    }
}

/*
  Moves the vertices `points` of the tube walls at each contact radially away from their tube's
  axis, towards the other tube: a vertex of x's link (`point_link`: the link of every face at the
  vertex, a wall's or a cap's; anything else for a vertex of a junction or of two links) on the
  surface of segment x (within a quarter of the
  local radius of it) near the contact ball P moves by excess(r) w, with w = (1 - (d / L)^2)^2
  (d: distance along the axis from P, L = 1.5 (rP + rQ)) times the cosine of its angle to the
  direction of Q (0 on the far side). excess(r) is what the mesh's polygons lack to contain the
  round tube of radius r. A vertex near several contacts takes the largest move. The moves are
  radial and smooth, so each tube stays a tube; where both meshes now reach the other's ideal
  surface they intersect and the union has the contact. Returns the number of vertices moved.
*/
inline std::size_t reach_contacts(std::vector<std::array<double, 3>>& points, const std::vector<std::size_t>& point_link,
                                  const std::vector<Tube_contact>& contacts, const std::function<double(double)>& excess)
{
  if(contacts.empty() || points.empty()) return 0;
  double cell = 0;
  for(const Tube_contact& c : contacts) cell = std::max(cell, 2 * (std::max(c.x.r0, c.x.r1) + std::max(c.y.r0, c.y.r1)));
  auto key = [cell](const std::array<double, 3>& p) {
    return std::array<long, 3>{long(std::floor(p[0] / cell)), long(std::floor(p[1] / cell)), long(std::floor(p[2] / cell))};
  };
  std::map<std::array<long, 3>, std::vector<std::size_t>> grid;
  for(std::size_t i = 0; i < points.size(); ++i) grid[key(points[i])].push_back(i);
  std::vector<Vec3d> move(points.size(), Vec3d{0, 0, 0});
  std::vector<double> size(points.size(), 0);
  for(const Tube_contact& c : contacts)
    for(int side = 0; side < 2; ++side)
    {
      const Tube_segment& x = side == 0 ? c.x : c.y;
      const std::size_t link = side == 0 ? c.link_x : c.link_y;
      const double s0 = side == 0 ? c.s : c.t;
      const Vec3d P = x.at(s0), Q = side == 0 ? c.Q() : c.P();
      const double L = 1.5 * (c.x.radius(c.s) + c.y.radius(c.t));
      const Vec3d axis = sub3(x.p1, x.p0);
      const double len2 = dot3(axis, axis);
      // The direction from P to Q across the axis.
      Vec3d toward = sub3(Q, P);
      if(len2 > 0) toward = sub3(toward, mul3(axis, dot3(toward, axis) / len2));
      const double tn = norm3(toward);
      if(!(tn > 0)) continue;
      toward = mul3(toward, 1. / tn);
      const auto k = key(P);
      for(long dx = -1; dx <= 1; ++dx)
        for(long dy = -1; dy <= 1; ++dy)
          for(long dz = -1; dz <= 1; ++dz)
          {
            const auto it = grid.find({k[0] + dx, k[1] + dy, k[2] + dz});
            if(it == grid.end()) continue;
            for(std::size_t i : it->second)
            {
              if(point_link[i] != link) continue;
              const Vec3d v = points[i];
              double u = len2 > 0 ? dot3(sub3(v, x.p0), axis) / len2 : 0;
              u = std::min(1., std::max(0., u));
              const Vec3d a = x.at(u);
              const double r = x.radius(u), rho = norm3(sub3(v, a));
              if(!(rho > 0) || std::abs(rho - r) > 0.25 * r) continue;
              const double d = norm3(sub3(a, P));
              if(d >= L) continue;
              const Vec3d radial = mul3(sub3(v, a), 1. / rho);
              const double facing = dot3(radial, toward);
              if(facing <= 0) continue;
              const double w = CGAL::square(1 - CGAL::square(d / L)) * facing;
              const double m = w * excess(r);
              if(m > size[i])
              {
                size[i] = m;
                move[i] = mul3(radial, m);
              }
            }
          }
    }
  std::size_t moved = 0;
  for(std::size_t i = 0; i < points.size(); ++i)
    if(size[i] > 0)
    {
      points[i] = add3(points[i], move[i]);
      ++moved;
    }
  return moved;
}

} // namespace internal
} // namespace CGAL_tubes

#endif // CGAL_TUBES_INTERNAL_TUBE_CONTACTS_H
