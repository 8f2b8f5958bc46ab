// Copyright (c) 2026 CGAL_tubes developers.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_TUBES_INTERNAL_THINNING_H
#define CGAL_TUBES_INTERNAL_THINNING_H

// The worker of stage 0, thinning (paper 3.1, Fig. 1; DESIGN.md section 3): the cross-section
// disk tests and the class that restructures and thins a Centerline_topology in place.
// thin_centerline.h is its public face.

#include <CGAL_tubes/Centerline_topology.h>
#include <CGAL_tubes/Thinning_parameters.h>
#include <CGAL_tubes/internal/point_conversion.h>
#include <CGAL_tubes/internal/round_cone.h>
#include <CGAL_tubes/internal/vec3d.h>

#include <CGAL/number_utils.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <iterator>
#include <limits>
#include <utility>
#include <vector>

namespace CGAL_tubes {
namespace internal {

/// A cross-section: the closed disk of radius `r` centred at `c` in the plane of unit normal `n`.
struct Disk
{
  Vec3d c{0, 0, 0}, n{0, 0, 1};
  double r = 0;
};

template <typename Sample>
Disk disk_of(const Sample& s)
{
  Disk d;
  d.c = to_array(s.point);
  const Vec3d n = to_array(s.normal);
  const double l = std::sqrt(dot3(n, n));
  d.n = l > 0 && std::isfinite(l) ? Vec3d{n[0] / l, n[1] / l, n[2] / l} : Vec3d{0, 0, 1};
  d.r = CGAL::to_double(s.radius);
  return d;
}

/// Distance from point p to the disk (0 when p lies on it).
inline double distance_point_disk(const Vec3d& p, const Disk& d)
{
  const Vec3d v = sub3(p, d.c);
  const double h = dot3(v, d.n);
  const Vec3d in{v[0] - h * d.n[0], v[1] - h * d.n[1], v[2] - h * d.n[2]};
  const double q = std::sqrt(dot3(in, in));
  return q <= d.r ? std::abs(h) : std::sqrt(h * h + (q - d.r) * (q - d.r));
}

/// Does the disk (radius scaled by 1 + margin) meet the closed ball (radius scaled by 1 + margin)?
inline bool disk_meets_ball(Disk d, const Vec3d& centre, double radius, double margin)
{
  d.r *= 1 + margin;
  return distance_point_disk(centre, d) <= radius * (1 + margin);
}

/*!
  Do two closed disks in 3D meet (radii scaled by 1 + margin)? Non-parallel planes: each disk cuts
  the planes' common line in an interval (or not at all); the disks meet iff the intervals overlap.
  Parallel planes: they meet only when coplanar (up to rounding) and the centres are closer than
  the sum of the radii.
*/
inline bool disks_intersect(Disk a, Disk b, double margin)
{
  a.r *= 1 + margin;
  b.r *= 1 + margin;
  const Vec3d u = cross3(a.n, b.n);
  const double s2 = dot3(u, u);
  const Vec3d ab = sub3(b.c, a.c);
  const double scale = std::max(a.r, b.r);
  if(s2 < 1e-18)
  {
    if(std::abs(dot3(ab, a.n)) > 1e-9 * scale) return false;
    const double d = std::sqrt(dot3(ab, ab));
    return d <= a.r + b.r;
  }
  // Quick reject: the disks lie in the balls of their radii around their centres.
  if(dot3(ab, ab) > (a.r + b.r) * (a.r + b.r)) return false;
  // A point x0 of both planes: n_a.x = n_a.c_a, n_b.x = n_b.c_b, nearest to c_a.
  // x0 = c_a + alpha n_a + beta n_b with the 2x2 system of the plane equations.
  const double k = dot3(a.n, b.n);
  const double ha = 0, hb = dot3(b.n, ab); // plane offsets relative to c_a
  const double det = 1 - k * k;            // = s2 for unit normals
  const double alpha = (ha - k * hb) / det, beta = (hb - k * ha) / det;
  const Vec3d x0{a.c[0] + alpha * a.n[0] + beta * b.n[0], a.c[1] + alpha * a.n[1] + beta * b.n[1],
                 a.c[2] + alpha * a.n[2] + beta * b.n[2]};
  const double ul = std::sqrt(s2);
  const Vec3d dir{u[0] / ul, u[1] / ul, u[2] / ul};
  auto interval = [&](const Disk& d, double& lo, double& hi) {
    const Vec3d w = sub3(d.c, x0);
    const double t = dot3(w, dir);
    const double h2 = dot3(w, w) - t * t; // squared distance from the centre to the line
    if(h2 > d.r * d.r) return false;
    const double half = std::sqrt(std::max(0.0, d.r * d.r - h2));
    lo = t - half;
    hi = t + half;
    return true;
  };
  double la, ua, lb, ub;
  if(!interval(a, la, ua) || !interval(b, lb, ub)) return false;
  return la <= ub && lb <= ua;
}

/*
  Whether link `l` closes a cycle on its own between the same two nodes: a self-loop, or one of
  several links joining the same pair of nodes. Straight from node to node it would be a point
  or the very tube of its parallel link (beyond the paper, whose inputs are trees): the validity
  repair never removes its last interior sample.
*/
template <typename K>
bool link_needs_interior_sample(const Centerline_topology<K>& topo, std::size_t l)
{
  const auto& L = topo.links[l];
  if(L.source == L.target) return true;
  for(std::size_t m : topo.nodes[L.source].links)
    if(m != l && ((topo.links[m].source == L.source && topo.links[m].target == L.target) ||
                  (topo.links[m].source == L.target && topo.links[m].target == L.source)))
      return true;
  return false;
}

/*
  Whether contracting link `l` (its target merged into its source) would leave two links between
  the same two nodes: another link joins them already, or they have a neighbour in common (a
  triangle of the graph, whose two other links would become parallel). On a tree neither happens;
  on a graph with cycles such links would leave the merged junction side by side.
*/
template <typename K>
bool contraction_makes_parallel_links(const Centerline_topology<K>& topo, std::size_t l)
{
  const auto& L = topo.links[l];
  auto neighbours = [&](std::size_t n, std::size_t skip) {
    std::vector<std::size_t> out;
    for(std::size_t m : topo.nodes[n].links)
      if(m != l) out.push_back(topo.links[m].source == n ? topo.links[m].target : topo.links[m].source);
    out.erase(std::remove(out.begin(), out.end(), skip), out.end());
    std::sort(out.begin(), out.end());
    return out;
  };
  if(link_needs_interior_sample(topo, l)) return true;
  const std::vector<std::size_t> a = neighbours(L.source, L.target), b = neighbours(L.target, L.source);
  std::vector<std::size_t> common;
  std::set_intersection(a.begin(), a.end(), b.begin(), b.end(), std::back_inserter(common));
  return !common.empty();
}

/*
  How far the centre of link `l`'s target T lies outside what is left of the tubes around it once
  the validity repair contracts `l` (merge_link_targets()), in units of T's radius (<= 0: inside).
  The merged junction stays at the source P and T's other links start there, so T's centre is
  left to P's ball and the round cones from P to the next sample of every link at P or T. On
  vesselvio_vesselgraph (manual section 13) the contraction of a bare link of 17 units between
  junctions of radius 2.3 and 1.95 left T's centre 1.74 radii outside them (3.5 units outside the
  output), which the representation check then refused.
*/
template <typename K>
double contraction_uncovered_excess(const Centerline_topology<K>& topo, std::size_t l)
{
  const auto& L = topo.links[l];
  const auto& P = topo.nodes[L.source].sample;
  const auto& T = topo.nodes[L.target].sample;
  const Vec3d c = to_array(T.point);
  double outside = norm3(sub3(c, to_array(P.point))) - CGAL::to_double(P.radius);
  for(std::size_t n : {L.source, L.target})
    for(std::size_t m : topo.nodes[n].links)
    {
      if(m == l) continue;
      const auto& M = topo.links[m];
      // The sample next to n along m (for a self-loop at n, from its source end).
      const auto& next = M.source == n ? (M.samples.empty() ? topo.nodes[M.target].sample : M.samples.front())
                                       : (M.samples.empty() ? topo.nodes[M.source].sample : M.samples.back());
      outside = std::min(outside, round_cone_between(P, next).signed_distance(c));
    }
  const double r = CGAL::to_double(T.radius);
  return r > 0 ? outside / r : (outside > 0 ? std::numeric_limits<double>::infinity() : 0.);
}

/// The index of the sample of link `l` farthest from the segment between its nodes (from the
/// node of a self-loop): the one that gives the link its own course.
template <typename K>
std::size_t farthest_interior_sample(const Centerline_topology<K>& topo, std::size_t l)
{
  const auto& L = topo.links[l];
  const Vec3d a = to_array(topo.nodes[L.source].sample.point), b = to_array(topo.nodes[L.target].sample.point);
  const Vec3d ab = sub3(b, a);
  const double len2 = dot3(ab, ab);
  std::size_t best = 0;
  double best_d = -1;
  for(std::size_t i = 0; i < L.samples.size(); ++i)
  {
    const Vec3d p = to_array(L.samples[i].point);
    const double t = len2 > 0 ? std::min(1., std::max(0., dot3(sub3(p, a), ab) / len2)) : 0.;
    const Vec3d q = sub3(p, add3(a, mul3(ab, t)));
    if(dot3(q, q) > best_d) { best_d = dot3(q, q); best = i; }
  }
  return best;
}

/*
  Whether a node owns an influence sphere (paper 3.1): every node of degree >= 3 (a furcation,
  counting cycle links, a self-loop twice) and a root with at least two links (a soma-like root).
  The public `has_influence_sphere()` answers with this.
*/
template <typename K>
bool owns_influence_sphere(const Centerline_topology<K>& topo, std::size_t node)
{
  const auto& n = topo.nodes[node];
  std::size_t degree = 0;
  for(std::size_t l : n.links) degree += topo.links[l].source == topo.links[l].target ? 2 : 1;
  return degree >= 3 || (n.parent_link == Centerline_topology<K>::none && degree >= 2);
}

/*
  The worker behind thin_centerline() (paper 3.1, Fig. 1): restructuring at influence spheres,
  then the greedy walk along every link. Also merges chosen links' targets into their sources for
  the pipeline's validity repair.
*/
template <typename K>
class Centerline_thinner
{
  using Topo = Centerline_topology<K>;
  static constexpr std::size_t none = Topo::none;

public:
  Centerline_thinner(Topo& t, const Thinning_parameters& p, Thinning_report& r) : topo(t), param(p), report(r) {}

  void run()
  {
    report.samples_before = topo.number_of_samples();
    report.merged_retraced_samples = topo.merged_retraced_samples; // done when the topology was built
    std::vector<std::size_t> roots;
    for(const auto& tree : topo.trees) roots.push_back(tree.root);
    if(param.restructure) restructure(roots);
    for(std::size_t l = 0; l < topo.links.size(); ++l) thin_link(l);
    drop_duplicate_links();
    report.samples_after = topo.number_of_samples();
  }

  // Validity repair (internal/validity_repair.h): the target node of each link is merged into its
  // source, the link dropped and the target's other links re-attached, as for close furcations
  // (a leaf target simply disappears with its link). Links of cycles too: the cycle rank stays.
  // Deterministic, so two topologies of the same structure get the same new numbering.
  std::size_t merge_link_targets(const std::vector<std::size_t>& ls)
  {
    node_alive.assign(topo.nodes.size(), 1);
    link_alive.assign(topo.links.size(), 1);
    std::vector<std::size_t> roots;
    for(const auto& tree : topo.trees) roots.push_back(tree.root);
    std::size_t merged = 0;
    for(std::size_t l : ls)
    {
      if(l >= topo.links.size() || !link_alive[l]) continue;
      const std::size_t P = topo.links[l].source, T = topo.links[l].target;
      // Contracting a link keeps the cycle rank (one node and one link fewer); it is refused
      // where it would leave a self-loop or parallel links at the merged junction.
      if(P == T || !node_alive[P] || !node_alive[T] || contraction_makes_parallel_links(topo, l)) continue;
      reattach_links(T, P, l);
      drop_link_and_end(P, l, T);
      ++merged;
      // A dropped leaf can leave P with one parent and one child: no branching point any more.
      if(topo.nodes[P].links.size() == 2) try_dissolve(P);
    }
    if(merged > 0) compact(roots);
    return merged;
  }

private:
  Topo& topo;
  const Thinning_parameters& param;
  Thinning_report& report;
  std::vector<char> node_alive, link_alive;

  double sphere_radius(std::size_t n) const
  {
    return std::max(1.0, param.influence_factor) * CGAL::to_double(topo.nodes[n].sample.radius);
  }
  Vec3d centre(std::size_t n) const { return disk_of(topo.nodes[n].sample).c; }
  bool meets_sphere(const typename Topo::Sample& s, std::size_t n) const
  {
    return disk_meets_ball(disk_of(s), centre(n), sphere_radius(n), param.safety_margin);
  }
  bool has_cycle_link(std::size_t n) const
  {
    for(std::size_t l : topo.nodes[n].links)
      if(topo.links[l].closes_cycle) return true;
    return false;
  }
  void erase_link_from(std::size_t n, std::size_t l)
  {
    auto& v = topo.nodes[n].links;
    v.erase(std::remove(v.begin(), v.end(), l), v.end());
  }
  // T's links other than l move to P, in order, appended after P's own (T is about to merge into P).
  void reattach_links(std::size_t T, std::size_t P, std::size_t l)
  {
    for(std::size_t m : topo.nodes[T].links)
    {
      if(m == l) continue;
      auto& M = topo.links[m];
      // Both ends of a self-loop at T move.
      if(M.source == T) M.source = P;
      if(M.target == T) M.target = P;
      topo.nodes[P].links.push_back(m);
    }
  }
  // Link l leaves node P; its other end T goes with it (T's remaining links are already elsewhere).
  void drop_link_and_end(std::size_t P, std::size_t l, std::size_t T)
  {
    erase_link_from(P, l);
    topo.nodes[T].links.clear();
    link_alive[l] = 0;
    node_alive[T] = 0;
  }

  // Paper Fig. 1a: a child branch whose end cross-section meets the parent's influence sphere is
  // inside it. Testing the end disk (not only its centre) is what guarantees that every child
  // link's first cross-section lies outside the sphere once its intermediate samples are thinned.
  bool try_collapse_child(std::size_t P, std::size_t l)
  {
    const std::size_t T = topo.links[l].target;
    if(T == P) return false;
    bool close_furcation = false;
    if(param.merge_close_furcations > 0 && topo.nodes[T].links.size() > 1)
    {
      const Vec3d d = sub3(centre(T), centre(P));
      const double rp = CGAL::to_double(topo.nodes[P].sample.radius), rt = CGAL::to_double(topo.nodes[T].sample.radius);
      close_furcation = std::sqrt(dot3(d, d)) < param.merge_close_furcations * (rp + rt);
    }
    if(!close_furcation && !meets_sphere(topo.nodes[T].sample, P)) return false;
    // No restructuring across cycles: their links keep their end nodes.
    if(has_cycle_link(T)) return false;
    if(close_furcation && collapse_leaves_inside(T)) return true;
    const std::size_t mid = topo.links[l].samples.size();
    if(topo.nodes[T].links.size() == 1)
    {
      report.removed_leaves += mid + 1;
      ++report.removed_leaf_branches;
    }
    else
    {
      reattach_links(T, P, l);
      report.removed_child_branches += mid + 1;
      ++report.merged_nodes;
    }
    drop_link_and_end(P, l, T);
    return true;
  }

  /*
    Before a close furcation T merges into its parent P, the leaves of T inside T's own influence
    sphere go (paper Fig. 1a at T): merged into P, they would start at P's centre and run, thin and
    side by side, to their ends around T, their caps crowded on P's sphere of directions where T's
    ball subtends a small angle (a 15-furcation of children 0.003 thick, 1.1 from a trunk node of
    radius 1: the strips and caps folded into each other, 324 intersecting pairs; furcation
    benchmark, case 18). T's ball covers them. Where T keeps one other link it is dissolved, as
    restructure() does after removing leaves; with more it merges as before. Returns whether
    anything changed (the caller then looks at P's children again).
  */
  bool collapse_leaves_inside(std::size_t T)
  {
    if(!owns_influence_sphere(topo, T)) return false;
    bool removed = false;
    for(bool again = true; again;)
    {
      again = false;
      for(std::size_t m : topo.children(T))
        if(topo.nodes[topo.links[m].target].links.size() == 1 && try_collapse_child(T, m)) { again = removed = true; break; }
    }
    if(removed) try_dissolve(T);
    return removed;
  }

  // A leaf branch without intermediate samples whose end ball lies inside the end ball of a sibling
  // leaf branch of the same kind: its round cone lies inside the sibling's (both are hulls of the
  // same node ball and a ball containing the other), so dropping it leaves the union unchanged.
  // SWC files list neurite stubs that start at one point this way; meshed apart they would be
  // tubes leaving the node in exactly the same direction.
  bool try_remove_covered_leaf(std::size_t P, std::size_t l)
  {
    const auto& L = topo.links[l];
    const std::size_t T = L.target;
    if(T == P || !L.samples.empty() || topo.nodes[T].links.size() != 1 || L.closes_cycle) return false;
    const Vec3d c = centre(T);
    const double r = CGAL::to_double(topo.nodes[T].sample.radius);
    for(std::size_t m : topo.children(P))
    {
      const auto& M = topo.links[m];
      const std::size_t U = M.target;
      if(m == l || U == P || !M.samples.empty() || topo.nodes[U].links.size() != 1) continue;
      const Vec3d d = sub3(centre(U), c);
      const double R = CGAL::to_double(topo.nodes[U].sample.radius);
      // Ties (the same ball twice) keep the first link.
      if(std::sqrt(dot3(d, d)) + r <= R && (r < R || m < l))
      {
        report.removed_leaves += 1;
        ++report.removed_leaf_branches;
        drop_link_and_end(P, l, T);
        return true;
      }
    }
    return false;
  }

  // The symmetric case at the top of a tree: a root leaf inside its child's sphere disappears and
  // the branching node becomes the root.
  bool try_remove_root_leaf(std::size_t P, std::vector<std::size_t>& roots)
  {
    const std::size_t a = topo.nodes[P].parent_link;
    if(a == none || topo.links[a].closes_cycle) return false;
    const std::size_t G = topo.links[a].source;
    if(G == P || topo.nodes[G].parent_link != none || topo.nodes[G].links.size() != 1) return false;
    if(!meets_sphere(topo.nodes[G].sample, P)) return false;
    report.removed_leaves += topo.links[a].samples.size() + 1;
    ++report.removed_leaf_branches;
    drop_link_and_end(P, a, G);
    topo.nodes[P].parent_link = none;
    for(std::size_t& r : roots) if(r == G) r = P;
    return true;
  }

  // A non-root node left with one parent and one child is no branching point any more
  // (Centerline_topology: nodes have degree != 2): it becomes an intermediate sample.
  void try_dissolve(std::size_t P)
  {
    auto& node = topo.nodes[P];
    if(node.parent_link == none || node.links.size() != 2 || has_cycle_link(P)) return;
    const std::size_t a = node.parent_link;
    const std::size_t b = node.links[0] == a ? node.links[1] : node.links[0];
    if(a == b || topo.links[b].source != P) return;
    const std::size_t C = topo.links[b].target;
    if(C == P) return;
    auto& A = topo.links[a];
    A.samples.push_back(node.sample);
    A.samples.insert(A.samples.end(), topo.links[b].samples.begin(), topo.links[b].samples.end());
    A.target = C;
    for(std::size_t& m : topo.nodes[C].links) if(m == b) m = a;
    if(topo.nodes[C].parent_link == b) topo.nodes[C].parent_link = a;
    node.links.clear();
    link_alive[b] = 0;
    node_alive[P] = 0;
    ++report.dissolved_nodes;
  }

  /*
    Links without samples that join the same two nodes are one round cone (the hull of the two
    node balls) meshed twice, leaving both nodes in exactly the same direction: one is kept, and
    a node left with two links is dissolved. They come from vessels running between two
    overlapping node balls whose samples thinning removed (microvesselchaste_tapmeier_network:
    three vessels between two nodes). The union has one cycle fewer per dropped link, as the
    shape has.
  */
  void drop_duplicate_links()
  {
    node_alive.assign(topo.nodes.size(), 1);
    link_alive.assign(topo.links.size(), 1);
    std::vector<std::size_t> roots;
    for(const auto& tree : topo.trees) roots.push_back(tree.root);
    std::vector<std::pair<std::size_t, std::size_t>> seen;
    for(std::size_t l = 0; l < topo.links.size(); ++l)
    {
      const auto& L = topo.links[l];
      if(!L.samples.empty() || L.source == L.target) continue;
      const std::pair<std::size_t, std::size_t> key(std::min(L.source, L.target), std::max(L.source, L.target));
      if(std::find(seen.begin(), seen.end(), key) == seen.end())
      {
        seen.push_back(key);
        continue;
      }
      erase_link_from(L.source, l);
      erase_link_from(L.target, l);
      link_alive[l] = 0;
      ++report.removed_duplicate_links;
    }
    if(report.removed_duplicate_links == 0) return;
    compact(roots); // re-orients: parent links are what try_dissolve reads
    roots.clear();
    for(const auto& tree : topo.trees) roots.push_back(tree.root);
    node_alive.assign(topo.nodes.size(), 1);
    link_alive.assign(topo.links.size(), 1);
    for(std::size_t n = 0; n < topo.nodes.size(); ++n)
      if(topo.nodes[n].links.size() == 2 && std::find(roots.begin(), roots.end(), n) == roots.end()) try_dissolve(n);
    compact(roots);
  }

  void restructure(std::vector<std::size_t>& roots)
  {
    node_alive.assign(topo.nodes.size(), 1);
    link_alive.assign(topo.links.size(), 1);
    // Merged links bring new children into a sphere: iterate until nothing changes.
    for(bool changed = true; changed;)
    {
      changed = false;
      for(std::size_t P = 0; P < topo.nodes.size(); ++P)
      {
        if(!node_alive[P]) continue;
        bool removed_leaf = false;
        for(bool again = true; again && owns_influence_sphere(topo, P);)
        {
          again = false;
          for(std::size_t l : topo.children(P))
          {
            const bool leaf = topo.nodes[topo.links[l].target].links.size() == 1;
            if(try_collapse_child(P, l)) { again = changed = true; removed_leaf |= leaf; break; }
          }
          if(!again && try_remove_root_leaf(P, roots)) again = changed = true;
        }
        // Not only at nodes with an influence sphere: coincident stubs leave any node.
        for(bool again = true; again;)
        {
          again = false;
          for(std::size_t l : topo.children(P))
            if(try_remove_covered_leaf(P, l)) { again = changed = removed_leaf = true; break; }
        }
        if(removed_leaf) try_dissolve(P);
      }
    }
    compact(roots);
  }

  // Drops dead nodes and links, renumbers, and rebuilds trees with the (updated) roots.
  void compact(std::vector<std::size_t>& roots)
  {
    std::vector<std::size_t> node_id(topo.nodes.size(), none), link_id(topo.links.size(), none);
    std::vector<typename Topo::Node> nodes;
    std::vector<typename Topo::Link> links;
    for(std::size_t i = 0; i < topo.nodes.size(); ++i)
      if(node_alive[i]) { node_id[i] = nodes.size(); nodes.push_back(std::move(topo.nodes[i])); }
    for(std::size_t i = 0; i < topo.links.size(); ++i)
      if(link_alive[i]) { link_id[i] = links.size(); links.push_back(std::move(topo.links[i])); }
    for(auto& n : nodes)
    {
      std::vector<std::size_t> ls;
      for(std::size_t l : n.links) if(link_id[l] != none) ls.push_back(link_id[l]);
      n.links = std::move(ls);
    }
    std::vector<std::size_t> old_source;
    for(auto& L : links)
    {
      L.source = node_id[L.source];
      L.target = node_id[L.target];
      old_source.push_back(L.source);
    }
    std::vector<std::size_t> new_roots;
    for(std::size_t r : roots) if(r < node_id.size() && node_id[r] != none) new_roots.push_back(node_id[r]);
    topo.nodes = std::move(nodes);
    topo.links = std::move(links);
    topo.orient_from_roots(new_roots);
    // orient_from_roots reverses a link that now runs towards its root; its normals must follow
    // (they point away from the root, Centerline_topology).
    for(std::size_t l = 0; l < topo.links.size(); ++l)
      if(topo.links[l].source != old_source[l] && topo.links[l].source != topo.links[l].target)
        for(auto& s : topo.links[l].samples) s.normal = -s.normal;
  }

  /*
    How far the ball of `s` sticks out of the round cone between `a` and `b` (the hull of their
    balls), in units of its radius: <= 0 when the cone covers it. The cone is convex and its signed
    distance exact inside, so the ball is covered iff its centre lies at least its radius deep.
  */
  static double excess_over_cone(const typename Topo::Sample& s, const typename Topo::Sample& a,
                                 const typename Topo::Sample& b)
  {
    const double r = CGAL::to_double(s.radius);
    const double out = round_cone_between(a, b).signed_distance(to_array(s.point)) + r;
    return r > 0 ? out / r : (out > 0 ? std::numeric_limits<double>::infinity() : 0.);
  }

  /*
    The rules of thin_link() judge a sample by its disk and its predecessor only, so a bend can
    lose what lay between two kept samples: the round cone that replaces the removed ones need not
    cover their balls (a trunk whose end node was dissolved into a 125-degree bend towards a thin
    child lost its end ball). Between consecutive kept samples of `chain` (ends always kept), the
    removed sample sticking out farthest beyond `coverage_tolerance` of its radius is kept again,
    and both halves are looked at anew (as Douglas-Peucker), until every removed ball is covered.
    Samples removed inside an influence sphere (`near_node`, indexed as `keep`) are not brought
    back: that room belongs to the junction (paper 3.1), which stage 1 builds from the node.
  */
  void keep_uncovered(const std::vector<typename Topo::Sample>& chain, const std::vector<char>& near_node,
                      std::vector<char>& keep) const
  {
    if(!(param.coverage_tolerance >= 0)) return; // negative or NaN: off
    std::vector<std::pair<std::size_t, std::size_t>> gaps;
    std::size_t prev = 0;
    for(std::size_t i = 1; i < chain.size(); ++i)
      if(keep[i]) { if(i > prev + 1) gaps.emplace_back(prev, i); prev = i; }
    while(!gaps.empty())
    {
      const auto [a, b] = gaps.back();
      gaps.pop_back();
      std::size_t worst = a;
      double worst_excess = param.coverage_tolerance;
      for(std::size_t i = a + 1; i < b; ++i)
      {
        if(near_node[i]) continue;
        const double e = excess_over_cone(chain[i], chain[a], chain[b]);
        if(e > worst_excess) { worst_excess = e; worst = i; }
      }
      if(worst == a) continue;
      keep[worst] = 1;
      if(worst > a + 1) gaps.emplace_back(a, worst);
      if(b > worst + 1) gaps.emplace_back(worst, b);
    }
  }

  // Paper Fig. 1b plus the near-node rule of Fig. 1a, on one link (cycle links included), then
  // the coverage rule (keep_uncovered()).
  void thin_link(std::size_t l)
  {
    auto& L = topo.links[l];
    const std::size_t S = L.source, T = L.target;
    const bool sphere_s = owns_influence_sphere(topo, S), sphere_t = owns_influence_sphere(topo, T);
    const Disk end = disk_of(topo.nodes[T].sample);
    Disk last = disk_of(topo.nodes[S].sample);
    // keep[i + 1] and near_node[i + 1] for sample i; the two end nodes are kept.
    std::vector<char> near_node(L.samples.size() + 2, 0);
    std::vector<char> keep(L.samples.size() + 2, 0);
    keep.front() = keep.back() = 1;
    for(std::size_t i = 0; i < L.samples.size(); ++i)
    {
      const auto& s = L.samples[i];
      if((sphere_s && meets_sphere(s, S)) || (sphere_t && meets_sphere(s, T)))
      {
        near_node[i + 1] = 1;
        continue;
      }
      const Disk d = disk_of(s);
      const Vec3d gap = sub3(d.c, last.c);
      const bool too_close = param.min_spacing_factor > 0 &&
        std::sqrt(dot3(gap, gap)) < param.min_spacing_factor * std::max(d.r, last.r);
      if(too_close || disks_intersect(d, last, param.safety_margin) || disks_intersect(d, end, param.safety_margin))
        continue;
      keep[i + 1] = 1;
      last = d;
    }
    const std::vector<char> greedy = keep;
    keep_uncovered(topo.chain(l), near_node, keep);
    std::vector<typename Topo::Sample> kept;
    for(std::size_t i = 0; i < L.samples.size(); ++i)
    {
      if(keep[i + 1]) kept.push_back(L.samples[i]);
      else ++(near_node[i + 1] ? report.removed_near_nodes : report.removed_in_branches);
      if(keep[i + 1] && !greedy[i + 1]) ++report.kept_for_coverage;
    }
    // A self-loop keeps one sample, or it would be a link from its node to itself without a
    // course. (That all its samples went means the loop is small against its radii: its tube
    // overlaps itself, which stage 1 then reports, as it does for a parallel link left straight.)
    if(kept.empty() && !L.samples.empty() && S == T)
    {
      const std::size_t i = farthest_interior_sample(topo, l);
      kept.push_back(L.samples[i]);
      --(near_node[i + 1] ? report.removed_near_nodes : report.removed_in_branches);
    }
    L.samples = std::move(kept);
  }
};

} // namespace internal
} // namespace CGAL_tubes

#endif // CGAL_TUBES_INTERNAL_THINNING_H
