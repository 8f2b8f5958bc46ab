// Copyright (c) 2026 CGAL_tubes developers.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_TUBES_INTERNAL_TUBE_OVERLAP_H
#define CGAL_TUBES_INTERNAL_TUBE_OVERLAP_H

// Crossing branches (DESIGN 6): certificates that the input's own ideal tubes overlap in space,
// so that no intersection-free mesh of one tube per branch exists without a union step. Every
// test here is sound in one direction: it answers true only when two balls of the ideal surface
// (a sample sphere, or the ball of a round cone at an interpolated point) really overlap.

#include <CGAL_tubes/Centerline_topology.h>
#include <CGAL_tubes/internal/point_conversion.h>
#include <CGAL_tubes/internal/round_cone.h>
#include <CGAL_tubes/internal/vec3d.h>

#include <CGAL/number_utils.h>

#include <algorithm>
#include <cstddef>
#include <map>
#include <vector>

namespace CGAL_tubes {
namespace internal {

/// A piece of ideal tube: the balls centred on the segment p0 p1 with radii lerped from r0 to r1.
struct Tube_segment
{
  Vec3d p0, p1;
  double r0, r1;
  Vec3d at(double s) const { return add3(p0, mul3(sub3(p1, p0), s)); }
  double radius(double s) const { return r0 + s * (r1 - r0); }
  double length() const { return norm3(sub3(p1, p0)); }
};

struct Tube_gap
{
  double gap; // |P - Q| - rP - rQ at the minimum: negative when the two balls there overlap
  double s, t;
};

/*
  The smallest |P(s) - Q(t)| - rP(s) - rQ(t) over s in [s_lo, s_hi], t in [t_lo, t_hi]. The distance of two affine
  points is jointly convex in (s, t) and the radii are linear, so the function is convex: a
  nested golden-section search converges to its minimum (to well below a radius in 40 steps).
*/
inline Tube_gap tube_segment_gap(const Tube_segment& a, const Tube_segment& b, double s_lo = 0, double s_hi = 1,
                                 double t_lo = 0, double t_hi = 1)
{
  auto f = [&](double s, double t) {
    return norm3(sub3(a.at(s), b.at(t))) - a.radius(s) - b.radius(t);
  };
  const double g = 0.5 * (std::sqrt(5.) - 1.);
  auto inner = [&](double s, double& t_best) {
    double lo = t_lo, hi = t_hi;
    double x1 = hi - g * (hi - lo), x2 = lo + g * (hi - lo);
    double f1 = f(s, x1), f2 = f(s, x2);
    for(int k = 0; k < 40; ++k)
    {
      if(f1 <= f2) { hi = x2; x2 = x1; f2 = f1; x1 = hi - g * (hi - lo); f1 = f(s, x1); }
      else { lo = x1; x1 = x2; f1 = f2; x2 = lo + g * (hi - lo); f2 = f(s, x2); }
    }
    t_best = 0.5 * (lo + hi);
    return f(s, t_best);
  };
  double lo = s_lo, hi = s_hi, t1 = 0, t2 = 0;
  double x1 = hi - g * (hi - lo), x2 = lo + g * (hi - lo);
  double f1 = inner(x1, t1), f2 = inner(x2, t2);
  for(int k = 0; k < 40; ++k)
  {
    if(f1 <= f2) { hi = x2; x2 = x1; f2 = f1; t2 = t1; x1 = hi - g * (hi - lo); f1 = inner(x1, t1); }
    else { lo = x1; x1 = x2; f1 = f2; t1 = t2; x2 = lo + g * (hi - lo); f2 = inner(x2, t2); }
  }
  Tube_gap out;
  out.s = 0.5 * (lo + hi);
  out.gap = inner(out.s, out.t);
  return out;
}

/*
  Whether the ideal tubes of links `a` and `b` overlap away from where they are joined:
  - different links: two balls of their tubes overlap, neither within 2.5 radii of a node the
    links share (the junction itself, where tubes merge by design; the radius is the largest of
    the node's and of the first cross-sections of both links, as tubes wider than their node
    merge further out). The search runs on the parts of the segments outside that zone, so the
    overlap every pair has at the node itself does not hide one further out;
  - the same link (the tube folds back onto itself: a hairpin with overlapping legs, a loop that
    comes back to touch itself): two balls overlap and the centerline between them strays from
    their midpoint by more than twice the sum of their radii. A single sharp corner does not
    qualify (its overlapping balls lie close to the corner, and a mitre meshes it), nor does a
    straight or gently bent tube, where overlapping balls are neighbours.
*/
template <typename K>
bool tubes_overlap(const Centerline_topology<K>& t, std::size_t a, std::size_t b)
{
  auto segments = [&](std::size_t l) {
    const auto c = t.chain(l);
    std::vector<Tube_segment> out;
    for(std::size_t i = 0; i + 1 < c.size(); ++i)
      out.push_back({to_array(c[i].point), to_array(c[i + 1].point), CGAL::to_double(c[i].radius),
                     CGAL::to_double(c[i + 1].radius)});
    return out;
  };
  const std::vector<Tube_segment> sa = segments(a), sb = a == b ? sa : segments(b);
  // Junction zones: centre and radius of each node the two links share.
  // The radius of link l's first cross-section away from its end node n (chains have >= 2 samples).
  auto next_radius = [&](const std::vector<Tube_segment>& s, std::size_t l, std::size_t n) {
    return n == t.links[l].source ? s.front().r1 : s.back().r0;
  };
  std::vector<std::pair<Vec3d, double>> zones;
  for(std::size_t na : {t.links[a].source, t.links[a].target})
    for(std::size_t nb : {t.links[b].source, t.links[b].target})
      if(a != b && na == nb && t.nodes[na].links.size() >= 2)
      {
        const double r = std::max({CGAL::to_double(t.nodes[na].sample.radius), next_radius(sa, a, na),
                                   next_radius(sb, b, na)});
        zones.push_back({to_array(t.nodes[na].sample.point), 2.5 * r});
      }
  // The parameter intervals of a segment outside every zone (at most two per zone crossing).
  auto outside = [&](const Tube_segment& x) {
    std::vector<std::pair<double, double>> parts{{0., 1.}};
    for(const auto& z : zones)
    {
      // |p0 + u d - c|^2 = Z^2: the segment is inside the zone for u between the roots.
      const Vec3d d = sub3(x.p1, x.p0), w = sub3(x.p0, z.first);
      const double A = dot3(d, d), B = 2 * dot3(d, w), C = dot3(w, w) - z.second * z.second;
      const double disc = B * B - 4 * A * C;
      if(A <= 0 || disc <= 0) continue;
      const double u0 = (-B - std::sqrt(disc)) / (2 * A), u1 = (-B + std::sqrt(disc)) / (2 * A);
      std::vector<std::pair<double, double>> next;
      for(const auto& p : parts)
      {
        if(p.first < std::min(u0, p.second)) next.push_back({p.first, std::min(u0, p.second)});
        if(std::max(u1, p.first) < p.second) next.push_back({std::max(u1, p.first), p.second});
      }
      parts.swap(next);
    }
    return parts;
  };
  for(std::size_t i = 0; i < sa.size(); ++i)
    for(std::size_t j = (a == b ? i + 2 : 0); j < sb.size(); ++j)
    {
      const Tube_segment &x = sa[i], &y = sb[j];
      // Bounding spheres first: most pairs are far apart.
      const double reach = 0.5 * (x.length() + y.length()) + std::max(x.r0, x.r1) + std::max(y.r0, y.r1);
      if(norm3(sub3(x.at(0.5), y.at(0.5))) >= reach) continue;
      if(a == b)
      {
        const Tube_gap g = tube_segment_gap(x, y);
        if(g.gap >= 0) continue;
        const Vec3d P = x.at(g.s), Q = y.at(g.t);
        const Vec3d M = mul3(add3(P, Q), 0.5);
        const double limit = 2 * (x.radius(g.s) + y.radius(g.t));
        auto leaves = [&](std::size_t from, std::size_t to) {
          for(std::size_t k = from; k <= to; ++k)
            if(norm3(sub3(sa[k].p0, M)) > limit) return true;
          return false;
        };
        // A self-loop closes at its node: its first and last segments are neighbours the other
        // way round, and only a fold that leaves on both ways is an overlap.
        const bool loop = t.links[a].source == t.links[a].target;
        if(leaves(i + 1, j) && (!loop || (j + 1 < sa.size() && leaves(j + 1, sa.size() - 1)) || leaves(0, i)))
          return true;
        continue;
      }
      for(const auto& px : outside(x))
        for(const auto& py : outside(y))
          if(tube_segment_gap(x, y, px.first, px.second, py.first, py.second).gap < 0) return true;
    }
  return false;
}

/// Whether the sphere of node `n` meets the ideal tube of link `l` (its round cones, the one
/// builder of internal/round_cone.h).
template <typename K>
bool sphere_meets_link(const Centerline_topology<K>& t, std::size_t n, std::size_t l)
{
  const Vec3d centre = to_array(t.nodes[n].sample.point);
  const double R = CGAL::to_double(t.nodes[n].sample.radius);
  for(const Round_cone& cone : link_round_cones(t, l))
    if(cone.signed_distance(centre) < R) return true;
  return false;
}

/*
  What each tube of an overlapping input is refined towards (stage 2 with `refine_overlaps`): per
  link of `built` (the thinned, repaired topology the mesh is built from) its own cones and those
  of its two end junctions, per node of `built` (its junction and cap faces) the cones of its
  links. Cones are numbered as `topology_round_cones(input)` numbers them (link by link, segment
  by segment, then a sphere per node without links): the ideal surface of `input`.

  Thinning merges and renumbers links and nodes, so `built`'s are matched to `input`'s by the
  input vertex each sample came from (`Sample::vertex`): an intermediate sample names its input
  link, a node sample its input node (a dissolved node inside a built link adds the input links
  at it). A junction's cones are those of its links' segments with an end within `reach` node radii
  of its centre, so that a branch keeps its junction but not the far end of a sibling that may
  cross it. Returns groups `0 .. built.links.size()-1` for the links, then one per node; a group
  is empty where no sample carries a vertex (a topology made by hand): such polygons see every cone.
*/
template <typename K>
std::vector<std::vector<std::size_t>> link_cone_groups(const Centerline_topology<K>& input,
                                                       const Centerline_topology<K>& built, double reach = 3)
{
  using Topo = Centerline_topology<K>;
  const std::size_t none = Topo::none;
  std::vector<std::size_t> first(input.links.size() + 1, 0); // cone index of each link's segment 0
  for(std::size_t l = 0; l < input.links.size(); ++l) first[l + 1] = first[l] + input.links[l].samples.size() + 1;
  std::vector<std::size_t> sphere(input.nodes.size(), none);
  for(std::size_t n = 0, c = first.back(); n < input.nodes.size(); ++n)
    if(input.nodes[n].links.empty()) sphere[n] = c++;
  std::map<std::size_t, std::size_t> node_of, link_of; // input vertex -> input node / link
  for(std::size_t n = 0; n < input.nodes.size(); ++n)
    if(input.nodes[n].sample.vertex != none) node_of[input.nodes[n].sample.vertex] = n;
  for(std::size_t l = 0; l < input.links.size(); ++l)
    for(const auto& s : input.links[l].samples)
      if(s.vertex != none) link_of[s.vertex] = l;
  auto input_node = [&](std::size_t built_node) {
    const auto it = node_of.find(built.nodes[built_node].sample.vertex);
    return it == node_of.end() ? none : it->second;
  };
  auto add_link = [&](std::size_t l, std::vector<std::size_t>& out) {
    for(std::size_t c = first[l]; c < first[l + 1]; ++c) out.push_back(c);
  };
  // The input links a built link runs along: those of its samples, and a sample-free input link
  // between two of its nodes.
  std::vector<std::vector<std::size_t>> own(built.links.size());
  for(std::size_t b = 0; b < built.links.size(); ++b)
  {
    std::vector<std::size_t> nodes{input_node(built.links[b].source), input_node(built.links[b].target)};
    for(const auto& s : built.links[b].samples)
    {
      if(link_of.count(s.vertex)) own[b].push_back(link_of[s.vertex]);
      if(node_of.count(s.vertex)) nodes.push_back(node_of[s.vertex]);
    }
    for(std::size_t i = 2; i < nodes.size(); ++i) // a dissolved node: its links are this one's
      for(std::size_t l : input.nodes[nodes[i]].links) own[b].push_back(l);
    auto is_node = [&](std::size_t n) { return n != none && std::find(nodes.begin(), nodes.end(), n) != nodes.end(); };
    if(nodes[0] != none)
      for(std::size_t l : input.nodes[nodes[0]].links)
        if(input.links[l].samples.empty() && is_node(input.links[l].source) && is_node(input.links[l].target) &&
           input.links[l].source != input.links[l].target)
          own[b].push_back(l);
    std::sort(own[b].begin(), own[b].end());
    own[b].erase(std::unique(own[b].begin(), own[b].end()), own[b].end());
  }
  // The segments of the input links at input node n (and of `extra` links) with an end within reach of it.
  auto junction = [&](std::size_t n, const std::vector<std::size_t>& extra, std::vector<std::size_t>& out) {
    const Vec3d c = to_array(input.nodes[n].sample.point);
    const double r = reach * CGAL::to_double(input.nodes[n].sample.radius);
    std::vector<std::size_t> ls = input.nodes[n].links;
    ls.insert(ls.end(), extra.begin(), extra.end());
    for(std::size_t l : ls)
    {
      const auto chain = input.chain(l);
      for(std::size_t i = 0; i + 1 < chain.size(); ++i)
        if((std::min)(norm3(sub3(to_array(chain[i].point), c)), norm3(sub3(to_array(chain[i + 1].point), c))) <= r)
          out.push_back(first[l] + i);
    }
    if(sphere[n] != none) out.push_back(sphere[n]);
  };
  std::vector<std::vector<std::size_t>> groups(built.links.size() + built.nodes.size());
  for(std::size_t b = 0; b < built.links.size(); ++b)
  {
    if(own[b].empty()) continue;
    for(std::size_t l : own[b]) add_link(l, groups[b]);
    for(std::size_t end : {built.links[b].source, built.links[b].target})
    {
      std::vector<std::size_t> at_end;
      for(std::size_t m : built.nodes[end].links) at_end.insert(at_end.end(), own[m].begin(), own[m].end());
      if(input_node(end) != none) junction(input_node(end), at_end, groups[b]);
    }
  }
  for(std::size_t n = 0; n < built.nodes.size(); ++n)
  {
    std::vector<std::size_t>& g = groups[built.links.size() + n];
    for(std::size_t m : built.nodes[n].links)
      for(std::size_t l : own[m]) add_link(l, g);
    const std::size_t in = input_node(n);
    if(in != none)
    {
      for(std::size_t l : input.nodes[in].links) add_link(l, g);
      if(sphere[in] != none) g.push_back(sphere[in]);
    }
  }
  for(auto& g : groups)
  {
    std::sort(g.begin(), g.end());
    g.erase(std::unique(g.begin(), g.end()), g.end());
  }
  return groups;
}

} // namespace internal
} // namespace CGAL_tubes

#endif // CGAL_TUBES_INTERNAL_TUBE_OVERLAP_H
