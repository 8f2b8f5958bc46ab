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

#include <CGAL_tubes/Centerline_topology.h>
#include <CGAL_tubes/Tube_mesh_labels.h>
#include <CGAL_tubes/initial_tube_mesh.h>
#include <CGAL_tubes/thin_centerline.h>
#include <CGAL_tubes/internal/tube_overlap.h>
#include <CGAL_tubes/triangulate_tube_mesh.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Surface_mesh.h>

#include <cstddef>
#include <map>
#include <set>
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
  std::size_t merged_nodes = 0;      ///< junctions merged into a neighbour (a link without samples between them)
  std::set<std::size_t> links;       ///< links that lost cross-sections (final numbering: merging junctions renumbers, and the list restarts)
  std::size_t unexplained_pairs = 0; ///< intersecting pairs no overlap explains, after the last round
};

/*
  Builds the initial mesh of `built` (a copy of the thinned topology) into a scratch mesh, finds
  the triangle pairs that intersect where `reference` (the thinned topology, before any repair)
  has no overlap, and removes the interior cross-sections their vertices came from; then again,
  at most `max_rounds` times. Where the faces belong to a link without cross-sections between two
  junctions, or to a stub from a junction to a leaf, the junctions become one or the stub goes: in
  both topologies alike, so their numbering stays the same and `reference` still tells what
  overlaps. The final mesh is left to the caller, who builds it from `built`.
*/
template <typename K>
Validity_repair_report repair_unexplained_self_intersections(Centerline_topology<K>& reference,
                                                             Centerline_topology<K>& built,
                                                             const Initial_mesh_parameters& parameters,
                                                             std::size_t max_rounds)
{
  namespace PMP = CGAL::Polygon_mesh_processing;
  using Scratch = CGAL::Surface_mesh<CGAL::Epick::Point_3>;
  using face = Scratch::Face_index;
  using vertex = Scratch::Vertex_index;
  Validity_repair_report report;
  std::map<std::pair<long, long>, bool> verdict;
  for(std::size_t round = 0; round < max_rounds; ++round)
  {
    Scratch mesh;
    auto labels = mesh.add_property_map<face, Tube_face_label>("f:tube_label").first;
    auto origins = mesh.add_property_map<vertex, Tube_vertex_origin>("v:tube_origin").first;
    ++report.rounds;
    if(!make_initial_tube_mesh(built, mesh, parameters, labels, origins).ok()) return report;
    Scratch tri;
    std::vector<std::size_t> to_polygon;
    triangulate_tube_mesh(mesh, tri, &to_polygon);
    std::vector<std::pair<face, face>> pairs;
    try
    {
      if(!PMP::does_self_intersect(tri)) { report.unexplained_pairs = 0; return report; }
      PMP::self_intersections(tri, std::back_inserter(pairs));
    }
    catch(...) { return report; }
    // Triangulation keeps the vertices, in order, and lists triangles polygon by polygon.
    const std::vector<face> polygon(mesh.faces().begin(), mesh.faces().end());
    const std::vector<vertex> vertex_of(mesh.vertices().begin(), mesh.vertices().end());
    auto label_of = [&](face f) { return labels[polygon[to_polygon[std::size_t(f)]]]; };
    const Intersection_classification c = classify_self_intersections(reference, pairs, label_of, verdict);
    std::map<std::size_t, std::set<std::size_t>> doomed; // link -> chain indices to remove
    std::set<std::size_t> contract;                       // sample-less links between junctions
    auto branching = [&](std::size_t n) { return built.nodes[n].links.size() >= 2; };
    // A link without cross-sections between two junctions, or from a junction to a leaf (a stub
    // whose cap runs into the junction): the junctions become one, the stub goes.
    auto bare_link = [&](std::size_t l) {
      const auto& L = built.links[l];
      return L.samples.empty() && !L.closes_cycle && branching(L.source) &&
             (branching(L.target) || built.nodes[L.target].links.size() == 1);
    };
    report.unexplained_pairs = 0;
    for(std::size_t i = 0; i < pairs.size(); ++i)
    {
      if(c.is_explained[i]) continue;
      ++report.unexplained_pairs;
      const Tube_face_label la = label_of(pairs[i].first), lb = label_of(pairs[i].second);
      for(const Tube_face_label& x : {la, lb})
        if(x.link >= 0 && bare_link(std::size_t(x.link))) contract.insert(std::size_t(x.link));
      if(la.kind == Tube_face_kind::JUNCTION && lb.kind == Tube_face_kind::JUNCTION && la.node >= 0 && lb.node >= 0)
        for(std::size_t l : built.nodes[std::size_t(la.node)].links)
          if(bare_link(l) && (built.links[l].source == std::size_t(lb.node) || built.links[l].target == std::size_t(lb.node)))
            contract.insert(l);
      // A junction polyhedron meeting a link of its own: the link's nearest cross-section to
      // the node goes, so the tube leaves the junction straighter and its ring stands further out.
      for(const auto& xy : {std::make_pair(la, lb), std::make_pair(lb, la)})
      {
        if(xy.first.kind != Tube_face_kind::JUNCTION || xy.first.node < 0 || xy.second.link < 0) continue;
        const auto& L = built.links[std::size_t(xy.second.link)];
        if(L.samples.empty()) continue;
        if(L.source == std::size_t(xy.first.node)) doomed[std::size_t(xy.second.link)].insert(1);
        if(L.target == std::size_t(xy.first.node)) doomed[std::size_t(xy.second.link)].insert(L.samples.size());
      }
      for(face f : {pairs[i].first, pairs[i].second})
        for(auto v : vertices_around_face(halfedge(f, tri), tri))
        {
          const Tube_vertex_origin& o = origins[vertex_of[std::size_t(v)]];
          if(o.link == Tube_vertex_origin::none || o.sample == Tube_vertex_origin::none) continue;
          // Interior cross-sections only: chain index 0 and size - 1 are the link's nodes; a face
          // standing at a node gives up the cross-section next to it instead.
          const std::size_t n = built.links[o.link].samples.size();
          if(n == 0) continue;
          doomed[o.link].insert(std::min(std::max<std::size_t>(o.sample, 1), n));
        }
    }
    if(doomed.empty() && contract.empty()) return report;
    for(const auto& d : doomed)
    {
      auto& samples = built.links[d.first].samples;
      for(auto it = d.second.rbegin(); it != d.second.rend(); ++it) samples.erase(samples.begin() + long(*it - 1));
      report.removed_samples += d.second.size();
      report.links.insert(d.first);
    }
    if(!contract.empty())
    {
      // Link numbers change: what was said of links so far refers to the old numbering.
      const std::vector<std::size_t> ls(contract.begin(), contract.end());
      const Thinning_parameters unused;
      Thinning_report ignored;
      const std::size_t merged = Centerline_thinner<K>(built, unused, ignored).merge_link_targets(ls);
      Centerline_thinner<K>(reference, unused, ignored).merge_link_targets(ls);
      report.merged_nodes += merged;
      report.links.clear();
      verdict.clear();
    }
  }
  return report;
}

} // namespace internal
} // namespace CGAL_tubes

#endif // CGAL_TUBES_INTERNAL_VALIDITY_REPAIR_H
