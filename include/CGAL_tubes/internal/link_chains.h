// Copyright (c) 2026 CGAL_tubes developers.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_TUBES_INTERNAL_LINK_CHAINS_H
#define CGAL_TUBES_INTERNAL_LINK_CHAINS_H

// The samples stage 1 walks along each link (paper 3.2): the link's chain, with extra candidate
// cross-sections where a long first segment leaves a junction, and a midpoint sample for a link
// between two junctions that has none. Also the one topology question every step asks: is this
// node an end (a cap), or a junction?

#include <CGAL_tubes/Centerline_topology.h>
#include <CGAL_tubes/internal/point_conversion.h>
#include <CGAL_tubes/internal/vec3d.h>

#include <CGAL/Kernel/global_functions.h>
#include <CGAL/number_utils.h>

#include <algorithm>
#include <cstddef>
#include <limits>
#include <vector>

namespace CGAL_tubes {
namespace internal {

/// Whether node `n` is the end of a tube (one link, not a self-loop): it gets a cap, every other
/// node a junction.
template <typename Kernel>
bool is_end_node(const Centerline_topology<Kernel>& t, std::size_t n)
{
  const auto& N = t.nodes[n];
  return N.links.size() == 1 && t.links[N.links[0]].source != t.links[N.links[0]].target;
}

/// The largest radius of the input (nodes and intermediate samples).
template <typename Kernel>
double largest_radius(const Centerline_topology<Kernel>& t)
{
  double r_max = 0;
  for(const auto& n : t.nodes) r_max = std::max(r_max, CGAL::to_double(n.sample.radius));
  for(const auto& l : t.links)
    for(const auto& s : l.samples) r_max = std::max(r_max, CGAL::to_double(s.radius));
  return r_max;
}

/// A link between two junctions needs at least one sample of its own for the ring both junctions
/// share: gives one, at the midpoint, to those that have none.
template <typename Kernel>
void add_midpoint_samples(Centerline_topology<Kernel>& t)
{
  using Sample = typename Centerline_topology<Kernel>::Sample;
  for(std::size_t l = 0; l < t.links.size(); ++l)
  {
    auto& L = t.links[l];
    if(!L.samples.empty() || is_end_node(t, L.source) || is_end_node(t, L.target)) continue;
    const Sample& a = t.nodes[L.source].sample;
    const Sample& b = t.nodes[L.target].sample;
    Sample m;
    m.point = CGAL::midpoint(a.point, b.point);
    m.radius = (a.radius + b.radius) / 2;
    m.normal = link_direction(t, l);
    m.vertex = Centerline_topology<Kernel>::none;
    L.samples.push_back(m);
  }
}

/// Every link's chain as stage 1 walks it, and for each of its samples the index in the
/// topology's own chain it stands for (an inserted candidate: the junction end's).
template <typename Kernel>
struct Link_chains
{
  using Sample = typename Centerline_topology<Kernel>::Sample;
  std::vector<std::vector<Sample>> samples;
  std::vector<std::vector<std::size_t>> origin;
};

/*
  Where the first segment from a junction is long, the terminal-station walk could only put the
  terminal ring on the far sample, perhaps a sharp corner, with the junction polyhedron spanning
  the whole segment. Candidates on the segment itself, just clear of the node sphere (1.25 to 3.5
  radii out, while 1.5 radii stay before the far sample), let the terminal ring stand where the
  tube leaves the junction. `side` 0 is the source end of chain `c`, 1 the target end.
*/
template <typename Sample>
std::vector<Sample> junction_candidates(const std::vector<Sample>& c, int side)
{
  const Sample& a = side == 0 ? c.front() : c.back();
  const Sample& b = side == 0 ? c[1] : c[c.size() - 2];
  const double R = CGAL::to_double(a.radius), rb = CGAL::to_double(b.radius);
  const Vec3d pa = to_array(a.point), pb = to_array(b.point);
  const double len = norm3(sub3(pb, pa));
  std::vector<Sample> extra;
  for(double f : {1.25, 1.75, 2.5, 3.5})
  {
    const double d = f * std::max(R, rb);
    if(d > len - 1.5 * std::max(R, rb)) break;
    Sample m = b;
    const double t = d / len;
    m.point = a.point + (b.point - a.point) * t;
    m.radius = a.radius + (b.radius - a.radius) * t;
    m.normal = (b.point - a.point) / (side == 0 ? len : -len);
    m.vertex = std::numeric_limits<std::size_t>::max(); // no input vertex
    extra.push_back(m);
  }
  return extra;
}

/// The chains of every link of `t` with the junction candidates of `junction_candidates()`
/// inserted next to each junction end (chains of three samples or more).
template <typename Kernel>
Link_chains<Kernel> make_link_chains(const Centerline_topology<Kernel>& t)
{
  using Sample = typename Centerline_topology<Kernel>::Sample;
  Link_chains<Kernel> chains;
  chains.samples.resize(t.links.size());
  chains.origin.resize(t.links.size());
  for(std::size_t l = 0; l < t.links.size(); ++l)
  {
    std::vector<Sample>& c = chains.samples[l];
    std::vector<std::size_t>& origin = chains.origin[l];
    c = t.chain(l);
    origin.resize(c.size());
    for(std::size_t i = 0; i < origin.size(); ++i) origin[i] = i;
    for(int side = 0; side < 2; ++side)
    {
      const std::size_t node = side == 0 ? t.links[l].source : t.links[l].target;
      if(is_end_node(t, node) || c.size() < 3) continue;
      const std::vector<Sample> extra = junction_candidates(c, side);
      if(extra.empty()) continue;
      if(side == 0)
      {
        c.insert(c.begin() + 1, extra.begin(), extra.end());
        origin.insert(origin.begin() + 1, extra.size(), 0);
      }
      else
      {
        const std::size_t near = origin.back();
        c.insert(c.end() - 1, extra.rbegin(), extra.rend());
        origin.insert(origin.end() - 1, extra.size(), near);
      }
    }
  }
  return chains;
}

} // namespace internal
} // namespace CGAL_tubes

#endif // CGAL_TUBES_INTERNAL_LINK_CHAINS_H
