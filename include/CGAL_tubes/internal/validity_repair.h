// Copyright (c) 2026 CGAL_tubes developers.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_TUBES_INTERNAL_VALIDITY_REPAIR_H
#define CGAL_TUBES_INTERNAL_VALIDITY_REPAIR_H

// Validity first (DESIGN 6): where the initial mesh of a tree intersects itself although the
// input's tubes do not overlap there, the construction met a configuration it cannot mesh as
// sampled (a hairpin of a thin dendrite, a sharp corner next to a junction, a short segment
// between two turns). Removing the cross-sections those faces came from and building again
// trades a little accuracy, measured and reported, for a valid surface. Faces where the tubes
// really overlap are left alone: they are named as crossing branches instead.
// The repair itself is a step of the pipeline (`Tube_mesher::repair()`, internal/Tube_mesher.h);
// here are what it reports and the classification it shares with the crossing-branch diagnosis.

#include <CGAL_tubes/Centerline_topology.h>
#include <CGAL_tubes/Tube_mesh_labels.h>
#include <CGAL_tubes/internal/point_conversion.h>
#include <CGAL_tubes/internal/ring_planes.h>
#include <CGAL_tubes/internal/round_cone.h>
#include <CGAL_tubes/internal/tube_overlap.h>

#include <CGAL/Distance_3/Point_3_Point_3.h>
#include <CGAL/number_utils.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <map>
#include <set>
#include <string>
#include <utility>
#include <vector>

namespace CGAL_tubes {
namespace internal {

/// Which self-intersecting triangle pairs the input's own overlaps explain.
struct Intersection_classification
{
  std::size_t explained = 0;
  std::set<std::pair<std::size_t, std::size_t>> crossing; // link pairs (l, l) for a link with itself
  std::vector<bool> is_explained;                         // per pair
};

/*
  `label_of` maps a triangle to the label of the simplex face it triangulates. A pair is explained
  when the links of its two faces (all links of the node for a junction face) have overlapping
  ideal tubes, or a lone sphere (an SWC soma without neurites) meets the other face's link.
*/
template <typename K, typename FacePairs, typename LabelOf>
Intersection_classification classify_self_intersections(const Centerline_topology<K>& t, const FacePairs& pairs,
                                                        LabelOf label_of,
                                                        std::map<std::pair<long, long>, bool>& verdict)
{
  Intersection_classification out;
  auto links_of = [&](const Tube_face_label& x) {
    std::vector<std::size_t> links;
    if(x.kind == Tube_face_kind::JUNCTION && x.node >= 0) links = t.nodes[std::size_t(x.node)].links;
    else if(x.link >= 0) links.push_back(std::size_t(x.link));
    return links;
  };
  for(const auto& fp : pairs)
  {
    const Tube_face_label a = label_of(fp.first), b = label_of(fp.second);
    bool found = false;
    // A node sphere (a soma, a junction) meeting a link that does not end there, or the sphere
    // of another node it is not linked to: two trees, or two parts of one, overlap there.
    auto incident = [&](std::size_t n, std::size_t l) { return t.links[l].source == n || t.links[l].target == n; };
    for(const auto& xy : {std::make_pair(a, b), std::make_pair(b, a)})
    {
      if(found || xy.first.kind != Tube_face_kind::JUNCTION || xy.first.node < 0) continue;
      const std::size_t n = std::size_t(xy.first.node);
      const std::size_t own = t.nodes[n].links.empty() ? std::size_t(-1) : t.nodes[n].links.front();
      if(xy.second.kind == Tube_face_kind::JUNCTION && xy.second.node >= 0 && xy.second.node != xy.first.node)
      {
        const std::size_t m = std::size_t(xy.second.node);
        bool linked = false;
        for(std::size_t l : t.nodes[n].links) linked = linked || incident(m, l);
        const double d = CGAL::to_double(CGAL::squared_distance(t.nodes[n].sample.point, t.nodes[m].sample.point));
        const double R = CGAL::to_double(t.nodes[n].sample.radius + t.nodes[m].sample.radius);
        if(!linked && d < R * R)
        {
          found = true;
          const std::size_t other = t.nodes[m].links.empty() ? own : t.nodes[m].links.front();
          if(own != std::size_t(-1) && other != std::size_t(-1)) out.crossing.insert({std::min(own, other), std::max(own, other)});
        }
        continue;
      }
      for(std::size_t l : links_of(xy.second))
        if(!found && !incident(n, l) && sphere_meets_link(t, n, l))
        {
          found = true;
          out.crossing.insert(own == std::size_t(-1) ? std::make_pair(l, l) : std::make_pair(std::min(own, l), std::max(own, l)));
        }
    }
    for(std::size_t la : links_of(a))
      for(std::size_t lb : links_of(b))
      {
        if(found) break;
        const auto key = std::make_pair(long(std::min(la, lb)), long(std::max(la, lb)));
        auto it = verdict.find(key);
        if(it == verdict.end()) it = verdict.emplace(key, tubes_overlap(t, la, lb)).first;
        if(it->second)
        {
          found = true;
          out.crossing.insert({std::min(la, lb), std::max(la, lb)});
        }
      }
    out.is_explained.push_back(found);
    if(found) ++out.explained;
  }
  return out;
}

/// What the repair did: rounds of building, and the cross-sections it removed.
struct Validity_repair_report
{
  std::size_t rounds = 0;            ///< builds checked (0: repair off)
  std::size_t removed_samples = 0;   ///< cross-sections removed in all
  std::size_t kept_for_coverage = 0; ///< blamed cross-sections kept because their ball would be left out (a neighbour went instead, or they were narrowed)
  std::size_t narrowed_samples = 0;  ///< narrowings of such cross-sections (each by `repair_narrowing`)
  std::size_t merged_nodes = 0;      ///< junctions merged into a neighbour (a link without samples between them)
  std::size_t split_corners = 0;     ///< cross-sections made junctions, where narrowing did not make the mesh valid and removal would leave their ball out
  std::set<std::size_t> united_corners; ///< input vertices of corners next to a junction left to the union (too close to split, and removal would leave their ball out)
  std::set<std::size_t> links;       ///< links that lost cross-sections (final numbering: merging junctions renumbers, and the list restarts)
  std::size_t unexplained_pairs = 0; ///< intersecting pairs no overlap explains, after the last round
  /// The round whose topology the output was built from instead of the repair's last one (0: the
  /// last one): the last round whose mesh still had explained overlaps, where the mesh of the last
  /// round had none and failed validation without a union (manual, section 5).
  std::size_t fell_back_to_round = 0;
  std::string last_round_failure; ///< with `fell_back_to_round`: the status and message of the last round's output
};

/// Whether the ball of `s` lies in the round cone between `a` and `b` within `corner_drop_coverage`
/// of its radius: the test of `covered_without` (ring_planes.h) and of thinning.
template <typename Sample>
bool ball_in_cone(const Sample& a, const Sample& b, const Sample& s)
{
  const double r = CGAL::to_double(s.radius);
  return round_cone_between(a, b).signed_distance(to_array(s.point)) + r <= corner_drop_coverage * r;
}

/*
  Whether link `l` of `built` can lose its cross-sections at the chain indices `gone` (1 to its
  number of samples) and still cover the link of `reference` (the thinned topology, whose chain
  holds `built`'s as a subsequence: the repair only removes samples from `built`): every ball of
  `reference` between two cross-sections left in `built` lies in their round cone. Counting what
  earlier rounds removed keeps a run of removals from drifting off the input (manual, section 5).
*/
template <typename K>
bool removal_keeps_coverage(const Centerline_topology<K>& reference, const Centerline_topology<K>& built,
                            std::size_t l, const std::set<std::size_t>& gone)
{
  using Sample = typename Centerline_topology<K>::Sample;
  const std::vector<Sample> ref = reference.chain(l), cur = built.chain(l);
  // Which reference samples stay: `cur` matched into `ref` in order, by input vertex and point.
  std::vector<char> kept(ref.size(), 0);
  std::size_t j = 0;
  for(std::size_t i = 0; i < cur.size(); ++i, ++j)
  {
    while(j < ref.size() && !(ref[j].vertex == cur[i].vertex && ref[j].point == cur[i].point)) ++j;
    if(j == ref.size()) return false; // not a subsequence: no removal is known to be safe
    kept[j] = gone.count(i) == 0;
  }
  if(!kept.front() || !kept.back()) return false;
  for(std::size_t a = 0, b = 1; b < ref.size(); ++b)
  {
    if(!kept[b]) continue;
    for(std::size_t k = a + 1; k < b; ++k)
      if(!ball_in_cone(ref[a], ref[b], ref[k])) return false;
    a = b;
  }
  return true;
}

/// Cross-sections of the repair are narrowed by this factor a round, down to this fraction of
/// their thinned radius (manual, section 5).
constexpr double repair_narrowing = 0.7, repair_narrowest = 0.2;

/*
  Narrows cross-section `k` (chain index) of link `l` in `built` by `repair_narrowing`, unless that
  would take it below `repair_narrowest` of its radius in `reference`. A narrower tube needs a
  shorter mitre and bends in less room, and its centre stays inside it: what a hairpin's tip needs.
*/
template <typename K>
bool narrow_cross_section(const Centerline_topology<K>& reference, Centerline_topology<K>& built, std::size_t l,
                          std::size_t k)
{
  auto& s = built.links[l].samples[k - 1];
  for(const auto& ref : reference.links[l].samples)
    if(ref.vertex == s.vertex && ref.point == s.point)
    {
      if(!(CGAL::to_double(s.radius) * repair_narrowing >= repair_narrowest * CGAL::to_double(ref.radius))) return false;
      s.radius = s.radius * repair_narrowing;
      return true;
    }
  return false;
}

/*
  What link `l` gives up in one round of the repair for the cross-sections its intersecting faces
  blame (`doomed`, chain indices), keeping its input covered (manual, section 5). Each goes if the
  link then still covers its input (`removal_keeps_coverage`); one that cannot go gives way to its
  nearer interior neighbour that can (a corner keeps its ball and gets a longer segment on that
  side, which is what its mitre needed), else it is narrowed (`narrow_cross_section`). Where none
  of that is possible the blamed cross-sections go all the same: validity first, and the
  representation check (manual, section 8) then says whether the output still stands for the
  input. Returns the chain indices to remove.
*/
template <typename K>
std::set<std::size_t> covering_removals(const Centerline_topology<K>& reference, Centerline_topology<K>& built,
                                        std::size_t l, const std::set<std::size_t>& doomed,
                                        Validity_repair_report& report)
{
  const std::size_t n = built.links[l].samples.size();
  std::set<std::size_t> gone;
  bool narrowed = false;
  auto try_remove = [&](std::size_t c) {
    if(c < 1 || c > n || gone.count(c)) return false;
    std::set<std::size_t> with = gone;
    with.insert(c);
    if(!removal_keeps_coverage(reference, built, l, with)) return false;
    gone = std::move(with);
    return true;
  };
  auto alive = [&](std::size_t c, int step) {
    for(c += step; c >= 1 && c <= n; c += step)
      if(!gone.count(c)) return c;
    return std::size_t(0);
  };
  for(std::size_t k : doomed)
  {
    if(gone.count(k) || try_remove(k)) continue;
    ++report.kept_for_coverage;
    if(try_remove(alive(k, -1)) || try_remove(alive(k, +1))) continue;
    if(narrow_cross_section(reference, built, l, k)) { ++report.narrowed_samples; narrowed = true; }
  }
  return gone.empty() && !narrowed ? doomed : gone;
}

/*
  How many rounds the repair may build, after `round` (0-based) made corners junctions: counted
  again from there, up to twice the `repair_rounds` asked for. A split gives its link the thinned
  radii back, and the cross-sections next to the new junction may need the whole narrowing
  schedule again (four rounds from 1 to 0.24 of their radius, then a removal or a split, then the
  build that shows it worked). With a fixed budget arbor_pyramidal's corners, split in rounds 5
  and 6 of 8, ran out of rounds, and the repair without splits, which removes the corners, was
  kept (manual, section 5).
*/
inline std::size_t rounds_after_split(std::size_t limit, std::size_t round, std::size_t repair_rounds)
{
  return std::max(limit, std::min(round + 1 + repair_rounds, 2 * repair_rounds));
}

/*
  Whether the corner at chain index `k` of link `l`, whose turn has cosine `c`, stands far enough
  from a junction next to it (chain index 0 or last, a node of two or more links) for both to keep
  their caps once the corner is a node: the two legs' tubes part only at r / sin(a / 2) from the
  corner (a the angle between the legs, r the largest radius of the corner and its two
  neighbours), and the junction's own cap needs its radius. Closer, the link without
  cross-sections between them gets a strip that meets the junction, which the repair can neither
  thin nor contract without leaving the corner's ball out (nmv_BG001.CNG, manual section 5); a
  leaf next to the corner is fine (a stub). Reduced from nmv_C040600B3.CNG: a spike 2.2 units
  from its junction, radii 0.14 - 0.275, turning by 150 degrees, has room.
*/
template <typename K>
bool leaves_room_for_junction(const Centerline_topology<K>& t, std::size_t l, std::size_t k, double c)
{
  const auto chain = t.chain(l);
  const bool after_junction = k == 1 && t.nodes[t.links[l].source].links.size() >= 2;
  const bool before_junction = k + 2 == chain.size() && t.nodes[t.links[l].target].links.size() >= 2;
  if(!after_junction && !before_junction) return true;
  const double r = std::max({CGAL::to_double(chain[k - 1].radius), CGAL::to_double(chain[k].radius),
                             CGAL::to_double(chain[k + 1].radius)});
  const double half_angle_sine = std::sqrt(std::max(0., (1 + c) / 2)); // sin(a / 2), a = pi - turn
  for(const std::size_t j : {k - 1, k + 1})
  {
    if(!(j == 0 ? after_junction : j + 1 == chain.size() && before_junction)) continue;
    const double d = std::sqrt(CGAL::to_double(CGAL::squared_distance(chain[k].point, chain[j].point)));
    if(!(half_angle_sine * (d - CGAL::to_double(chain[j].radius)) > r)) return false;
  }
  return true;
}

/*
  The chain index among `candidates` where link `l` turns most, by more than a right angle (the
  corner of a hairpin: the mitre ring of a gentler turn is short), among those that leave room
  for a junction next to them (`leaves_room_for_junction`). `none` when there is no candidate.
*/
template <typename K>
std::size_t sharpest_turn(const Centerline_topology<K>& t, std::size_t l, const std::set<std::size_t>& candidates,
                          bool need_room = true)
{
  const auto chain = t.chain(l);
  std::size_t best = Centerline_topology<K>::none;
  double lowest = 0; // the cosine of the turn: a right angle
  for(std::size_t k : candidates)
  {
    if(k < 1 || k + 1 >= chain.size()) continue;
    const auto u = chain[k].point - chain[k - 1].point, v = chain[k + 1].point - chain[k].point;
    const double uu = CGAL::to_double(u.squared_length()), vv = CGAL::to_double(v.squared_length());
    const double c = uu > 0 && vv > 0 ? CGAL::to_double(u * v) / std::sqrt(uu * vv) : 1;
    if(c < lowest && (!need_room || leaves_room_for_junction(t, l, k, c))) { lowest = c; best = k; }
  }
  return best;
}

/*
  Makes the sample of `built`'s link `l` at chain index `k` a node of two links, in `reference` as
  well (the same sample, found by input vertex and point, so both keep one numbering): `l` runs to
  the new node, and a new last link from it to `l`'s old target. Only in a tree (the orientation
  from the roots then stays as it was); false, and nothing changed, elsewhere.
*/
template <typename K>
bool split_link_at(Centerline_topology<K>& t, std::size_t l, const typename Centerline_topology<K>::Sample& at)
{
  using Topology = Centerline_topology<K>;
  typename Topology::Link& L = t.links[l];
  const auto it = std::find_if(L.samples.begin(), L.samples.end(),
                               [&](const auto& s) { return s.vertex == at.vertex && s.point == at.point; });
  const std::size_t tree = t.nodes[L.source].tree;
  if(it == L.samples.end() || L.source == L.target || L.closes_cycle || tree >= t.trees.size() ||
     t.trees[tree].cycle_rank != 0)
    return false;
  const std::size_t node = t.nodes.size(), tail = t.links.size();
  typename Topology::Node n;
  n.sample = *it;
  n.links = {l, tail};
  typename Topology::Link T;
  T.source = node;
  T.target = L.target;
  T.samples.assign(it + 1, L.samples.end());
  L.samples.erase(it, L.samples.end());
  L.target = node;
  std::replace(t.nodes[T.target].links.begin(), t.nodes[T.target].links.end(), l, tail);
  t.nodes.push_back(std::move(n));
  t.links.push_back(std::move(T));
  std::vector<std::size_t> roots;
  for(const auto& tr : t.trees) roots.push_back(tr.root);
  t.orient_from_roots(roots);
  return true;
}

/*
  A corner that no narrowing let the strips mesh (`covering_removals` gave up: the blamed
  cross-sections would go and leave their balls out) becomes a junction instead, at the sharpest
  turn of the blamed cross-sections: at a hairpin whose legs differ in radius the mitre ring and
  its strips fold across the crease between the legs at any scale (narrowing keeps the shape),
  whereas a junction polyhedron is star-shaped about the node centre and cannot fold (manual,
  section 5). In both topologies; false where the link cannot be split (a cycle, a self-loop).
*/
template <typename K>
bool split_at_corner(Centerline_topology<K>& reference, Centerline_topology<K>& built, std::size_t l,
                     const std::set<std::size_t>& doomed)
{
  const std::size_t k = sharpest_turn(built, l, doomed);
  if(k == Centerline_topology<K>::none) return false;
  const auto at = built.links[l].samples[k - 1];
  const auto ref_at = std::find_if(reference.links[l].samples.begin(), reference.links[l].samples.end(),
                                   [&](const auto& s) { return s.vertex == at.vertex && s.point == at.point; });
  if(ref_at == reference.links[l].samples.end()) return false;
  Centerline_topology<K> r = reference, b = built;
  // The narrowings of this link did not help: its cross-sections, the new node's ball among them,
  // get back their thinned radii.
  for(auto& s : b.links[l].samples)
    for(const auto& ref : reference.links[l].samples)
      if(ref.vertex == s.vertex && ref.point == s.point) s.radius = ref.radius;
  if(!split_link_at(r, l, *ref_at) || !split_link_at(b, l, at)) return false;
  reference = std::move(r);
  built = std::move(b);
  return true;
}

/*
  A corner that could not be split only because it stands too close to its junction
  (`leaves_room_for_junction`) and whose removal would leave its ball out is left to the union
  instead (manual, section 5): there a leg of the hairpin runs back through the crease that the
  junction's convex polyhedron fills (nmv_BG001.CNG: 0.02 units from the parent's tube, 0.06 of
  its own radius), which no narrowing, removal or split meshes apart while keeping the corner.
  Returns the corner's input vertex, `none` where the corner is not such a one; the link gets its
  thinned radii back (the narrowings did not help).
*/
template <typename K>
std::size_t leave_corner_to_union(const Centerline_topology<K>& reference, Centerline_topology<K>& built, std::size_t l,
                                  const std::set<std::size_t>& doomed)
{
  using Topology = Centerline_topology<K>;
  if(sharpest_turn(built, l, doomed) != Topology::none) return Topology::none; // it can be split
  const std::size_t k = sharpest_turn(built, l, doomed, false);
  const auto& L = built.links[l];
  const std::size_t tree = built.nodes[L.source].tree;
  if(k == Topology::none || L.closes_cycle || tree >= built.trees.size() || built.trees[tree].cycle_rank != 0)
    return Topology::none;
  for(auto& s : built.links[l].samples)
    for(const auto& ref : reference.links[l].samples)
      if(ref.vertex == s.vertex && ref.point == s.point) s.radius = ref.radius;
  return built.links[l].samples[k - 1].vertex;
}

/// Marks the links of `t` that hold a corner left to the union as overlapping themselves, in the
/// verdicts `classify_self_intersections` caches: the union then resolves their intersections.
template <typename K>
void seed_united_corners(const Centerline_topology<K>& t, const std::set<std::size_t>& corners,
                         std::map<std::pair<long, long>, bool>& verdict)
{
  if(corners.empty()) return;
  for(std::size_t l = 0; l < t.links.size(); ++l)
    for(const auto& s : t.links[l].samples)
      if(corners.count(s.vertex)) verdict[std::make_pair(long(l), long(l))] = true;
}

} // namespace internal
} // namespace CGAL_tubes

#endif // CGAL_TUBES_INTERNAL_VALIDITY_REPAIR_H
