// Copyright (c) 2026 CGAL_tubes developers.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_TUBES_INTERNAL_JUNCTION_CLEARANCE_H
#define CGAL_TUBES_INTERNAL_JUNCTION_CLEARANCE_H

// Where each link's terminal ring stands at a junction (paper 3.2 "Connection of branches"):
// thinning already removed the cross-sections inside the influence sphere; this adds what a
// junction polyhedron needs, separate patches per link on the node's sphere of directions.

#include <CGAL_tubes/Centerline_topology.h>
#include <CGAL_tubes/Initial_mesh_parameters.h>
#include <CGAL_tubes/internal/cross_sections.h>
#include <CGAL_tubes/internal/link_chains.h>
#include <CGAL_tubes/internal/point_conversion.h>
#include <CGAL_tubes/internal/ring_planes.h>
#include <CGAL_tubes/internal/round_cone.h>
#include <CGAL_tubes/internal/vec3d.h>

#include <CGAL/number_utils.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <utility>
#include <vector>

namespace CGAL_tubes {
namespace internal {

/// The cap a ring makes on the sphere of directions of a node: its axis, angular radius, and the
/// distance of its nearest point from the node centre.
struct Cap_geometry
{
  Vec3d axis;
  double angle;
  double nearest;
};

/// The cap the ring at `st` (radius scaled by `shrink`) makes on the sphere of directions around
/// `centre`, from 24 points of the ring.
inline Cap_geometry cap_of(const Vec3d& centre, const Station& st, double shrink)
{
  Cap_geometry g;
  g.axis = normalized(sub3(st.c, centre), st.n);
  g.angle = 0;
  g.nearest = std::numeric_limits<double>::infinity();
  Station s = st;
  s.r *= shrink;
  for(const Vec3d& q : ring_points(s, any_orthogonal(s.n), 24))
  {
    const Vec3d d = sub3(q, centre);
    const double len = norm3(d);
    g.nearest = std::min(g.nearest, len);
    g.angle = std::max(g.angle, std::acos(std::min(1., std::max(-1., dot3(d, g.axis) / len))));
  }
  return g;
}

/// The chain index of every link's terminal ring at each end, and how much each of those rings
/// is narrowed (1: not at all).
struct Terminal_stations
{
  std::vector<std::size_t> first, last;
  std::vector<double> shrink_first, shrink_last;
};

/*
  Walks every link end at each junction outwards until its ring lies outside the node sphere,
  outside the tubes of its siblings, and its cap is clear of the other caps. When a ring cannot
  move further, both caps of a conflicting pair are narrowed.
*/
template <typename Kernel>
class Junction_clearance
{
  using Topo = Centerline_topology<Kernel>;

  // A link end at a junction node: which link, which end, current terminal chain index.
  struct End
  {
    std::size_t link;
    bool at_source;
    std::size_t index;
    double shrink = 1;
  };

public:
  Junction_clearance(const Topo& topology, const Link_chains<Kernel>& chains, double clearance)
    : t_(topology), chains_(chains), clearance_(clearance)
  {}

  Terminal_stations run(Initial_mesh_report& report)
  {
    const std::size_t n_links = t_.links.size();
    out_.first.assign(n_links, 0);
    out_.last.assign(n_links, 0);
    out_.shrink_first.assign(n_links, 1.);
    out_.shrink_last.assign(n_links, 1.);
    for(std::size_t l = 0; l < n_links; ++l) out_.last[l] = chains_.samples[l].size() - 1;
    for(std::size_t n = 0; n < t_.nodes.size(); ++n)
      if(!is_end_node(t_, n)) clear_junction(n, report);
    share_crossed_rings();
    return out_;
  }

private:
  Station station(std::size_t l, std::size_t i) const { return station_of(chains_.samples[l][i], i); }

  // Candidate chain indices for the terminal ring of a link end at a junction.
  std::pair<std::size_t, std::size_t> candidate_range(const End& e) const
  {
    const std::size_t N = chains_.samples[e.link].size();
    const auto& L = t_.links[e.link];
    if(e.at_source) return {1, is_end_node(t_, L.target) ? N - 1 : N - 2};
    return {is_end_node(t_, L.source) ? 0 : 1, N - 2};
  }
  bool can_advance(const End& e) const
  {
    const auto range = candidate_range(e);
    return e.at_source ? e.index < range.second : e.index > range.first;
  }
  static void advance(End& e) { e.index = e.at_source ? e.index + 1 : e.index - 1; }

  std::vector<End> ends_at(std::size_t n) const
  {
    std::vector<End> ends;
    for(std::size_t l : t_.nodes[n].links)
    {
      if(t_.links[l].source == n) ends.push_back({l, true, 1});
      if(t_.links[l].target == n) ends.push_back({l, false, chains_.samples[l].size() - 2});
    }
    for(End& e : ends) e.index = e.at_source ? candidate_range(e).first : candidate_range(e).second;
    return ends;
  }

  void clear_junction(std::size_t n, Initial_mesh_report& report)
  {
    const Vec3d centre = to_array(t_.nodes[n].sample.point);
    const double R = CGAL::to_double(t_.nodes[n].sample.radius);
    std::vector<End> ends = ends_at(n);
    for(int iteration = 0; iteration < 10000; ++iteration)
    {
      // One move per iteration, by the first rule that applies; then everything is measured again.
      std::vector<Cap_geometry> caps;
      for(const End& e : ends) caps.push_back(cap_of(centre, station(e.link, e.index), e.shrink));
      if(leave_node_sphere(ends, caps, R)) continue;
      if(leave_sibling_tubes(ends, centre, R)) continue;
      if(!separate_caps(ends, caps, report)) break;
    }
    for(const End& e : ends)
    {
      if(e.at_source) { out_.first[e.link] = e.index; out_.shrink_first[e.link] = e.shrink; }
      else { out_.last[e.link] = e.index; out_.shrink_last[e.link] = e.shrink; }
    }
    std::size_t children = 0;
    for(std::size_t l : t_.nodes[n].links) if(t_.links[l].source == n) ++children;
    report.max_furcation_order = std::max(report.max_furcation_order, children);
  }

  // A ring reaching into the node sphere moves out.
  bool leave_node_sphere(std::vector<End>& ends, const std::vector<Cap_geometry>& caps, double R) const
  {
    for(std::size_t i = 0; i < ends.size(); ++i)
      if(caps[i].nearest < 1.02 * R && can_advance(ends[i])) { advance(ends[i]); return true; }
    return false;
  }

  // A ring still inside a sibling's tube would make the two tubes interpenetrate: it moves out.
  bool leave_sibling_tubes(std::vector<End>& ends, const Vec3d& centre, double R) const
  {
    for(std::size_t i = 0; i < ends.size(); ++i)
      for(std::size_t j = 0; j < ends.size(); ++j)
      {
        if(i == j || ends[i].link == ends[j].link || !can_advance(ends[i])) continue;
        if(ring_inside_tube(centre, R, ends[i], ends[j])) { advance(ends[i]); return true; }
      }
    return false;
  }

  // Two caps closer than their angular radii allow (with the clearance): the larger moves out,
  // else the smaller, else both narrow, down to `min_shrink` of their radius. A move past a
  // sample the junction would leave uncovered comes only after the narrowing (`keeps_covered`).
  // Narrowing does not separate every pair: a ring around the node centre (a link whose first segment is shorter than
  // the ring is wide) can keep a cap of about 90 degrees however narrow, and narrowing it without
  // end left rings of radius 0 whose directions coincide (issue 14: "not in convex position"). Past the floor the
  // builder narrows the caps on the sphere of directions only (separate_junction_caps).
  bool separate_caps(std::vector<End>& ends, const std::vector<Cap_geometry>& caps, Initial_mesh_report& report) const
  {
    constexpr double min_shrink = 0.1;
    for(std::size_t i = 0; i < ends.size(); ++i)
      for(std::size_t j = i + 1; j < ends.size(); ++j)
      {
        const double sep = std::acos(std::min(1., std::max(-1., dot3(caps[i].axis, caps[j].axis))));
        if(sep >= (caps[i].angle + caps[j].angle) * (1 + clearance_)) continue;
        const std::size_t big = caps[i].angle >= caps[j].angle ? i : j, small = big == i ? j : i;
        // A move that would leave a sample uncovered in the junction waits until both caps are
        // as narrow as they may be (navis_722817260: a twig's ring walked to its leaf end, one
        // sample per move, each barely widening the angle between the caps).
        const bool narrowest = ends[i].shrink <= min_shrink && ends[j].shrink <= min_shrink;
        if(can_advance(ends[big]) && (narrowest || keeps_covered(ends[big]))) advance(ends[big]);
        else if(can_advance(ends[small]) && (narrowest || keeps_covered(ends[small]))) advance(ends[small]);
        else if(ends[i].shrink > min_shrink || ends[j].shrink > min_shrink)
        {
          ends[i].shrink = std::max(min_shrink, 0.9 * ends[i].shrink);
          ends[j].shrink = std::max(min_shrink, 0.9 * ends[j].shrink);
          ++report.shrunk_caps;
        }
        else continue;
        return true;
      }
    return false;
  }

  /*
    Whether moving end `e` one sample out leaves the sample it stands at in the round cone from
    the node's ball to the next sample, within `corner_drop_coverage` of its radius (the test of
    `covered_without`, ring_planes.h): the junction polyhedron, which spans that cone, then still
    covers the sample's ball (manual, sections 4 and 13: navis_722817260's twig).
  */
  bool keeps_covered(const End& e) const
  {
    const auto& L = t_.links[e.link];
    const std::size_t n = e.at_source ? L.source : L.target;
    const Station here = station(e.link, e.index);
    const Station next = station(e.link, e.at_source ? e.index + 1 : e.index - 1);
    Round_cone cone;
    cone.set(to_array(t_.nodes[n].sample.point), CGAL::to_double(t_.nodes[n].sample.radius), next.c, next.r);
    return cone.signed_distance(here.c) + here.r <= corner_drop_coverage * here.r;
  }

  // Whether the terminal ring of end `a` has a point inside the tube of end `b` near the node: the
  // cone from the node to b's terminal ring, and b's segments beyond it.
  bool ring_inside_tube(const Vec3d& centre, double R, const End& a, const End& b) const
  {
    Station s = station(a.link, a.index);
    s.r *= a.shrink;
    const std::vector<Vec3d> ring = ring_points(s, any_orthogonal(s.n), 16);
    const Station sb = station(b.link, b.index);
    std::vector<Round_cone> tube(1);
    tube[0].set(centre, R, sb.c, sb.r * b.shrink);
    const std::vector<typename Topo::Sample>& chain = chains_.samples[b.link];
    for(std::size_t k = 0; k < 24; ++k)
    {
      const std::size_t i0 = b.at_source ? b.index + k : b.index - k;
      const std::size_t i1 = b.at_source ? i0 + 1 : i0 - 1;
      if(b.at_source ? i1 >= chain.size() : (b.index < k + 1)) break;
      tube.push_back(round_cone_between(chain[i0], chain[i1]));
    }
    for(const Vec3d& q : ring)
      for(const Round_cone& c : tube)
        if(c.signed_distance(q) < 0.05 * s.r) return true;
    return false;
  }

  // Ends walked past each other on a short link: one ring, shared by both sides.
  void share_crossed_rings()
  {
    for(std::size_t l = 0; l < t_.links.size(); ++l)
      if(out_.first[l] > out_.last[l])
      {
        out_.last[l] = out_.first[l];
        out_.shrink_last[l] = out_.shrink_first[l] = std::min(out_.shrink_first[l], out_.shrink_last[l]);
      }
  }

  const Topo& t_;
  const Link_chains<Kernel>& chains_;
  double clearance_;
  Terminal_stations out_;
};

} // namespace internal
} // namespace CGAL_tubes

#endif // CGAL_TUBES_INTERNAL_JUNCTION_CLEARANCE_H
