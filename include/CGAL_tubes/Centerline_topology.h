// Copyright (c) 2026 CGAL_tubes developers.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_TUBES_CENTERLINE_TOPOLOGY_H
#define CGAL_TUBES_CENTERLINE_TOPOLOGY_H

// The paper's view of the centerline (section 3.1): nodes are branching points and endpoints,
// links are the chains of samples between them. It is derived from any Boost graph of samples.

#include <CGAL/Kernel_traits.h>
#include <CGAL/squared_distance_3.h>
#include <CGAL/number_utils.h>

#include <boost/graph/graph_traits.hpp>
#include <boost/graph/properties.hpp>
#include <boost/property_map/property_map.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <deque>
#include <limits>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace CGAL_tubes {

/*!
  \brief Nodes, links and trees of a centerline graph, as the meshing stages see it (paper 3.1).

  - A node is a sample whose degree is not 2 (branching point or endpoint), or the chosen root.
  - A link is the chain of samples between two nodes; `samples` holds the intermediate ones only,
    ordered from `source` to `target`. In a tree, `source` is the node nearer the root.
  - A tree is a connected component; a component with cycles keeps every link, and the links that
    close a cycle are marked `closes_cycle` (outside the breadth-first spanning tree; it is meshed
    as one surface of genus `cycle_rank`, the marks only decide which end of a link is its source).
  Every sample carries a unit cross-section normal: the input's where given, else the smoothed
  centerline tangent, oriented from the root outwards.
*/
template <typename Kernel>
struct Centerline_topology
{
  using FT = typename Kernel::FT;
  using Point_3 = typename Kernel::Point_3;
  using Vector_3 = typename Kernel::Vector_3;
  static constexpr std::size_t none = std::numeric_limits<std::size_t>::max();

  struct Sample
  {
    Point_3 point;
    FT radius = 0;
    Vector_3 normal = Vector_3(0, 0, 1);
    std::size_t vertex = none; ///< index of the sample in the input graph
  };
  struct Node
  {
    Sample sample;
    std::vector<std::size_t> links; ///< incident links, parent link first in a tree
    std::size_t tree = none;
    std::size_t parent_link = none; ///< `none` at a root
  };
  struct Link
  {
    std::size_t source = none, target = none;
    std::vector<Sample> samples;  ///< intermediate samples, from source to target
    bool closes_cycle = false;    ///< a link not in the BFS spanning tree
  };
  struct Tree
  {
    std::size_t root = none;
    std::vector<std::size_t> nodes;      ///< in breadth-first order from the root
    std::vector<std::size_t> links;      ///< in breadth-first order (parent before children)
    std::size_t cycle_rank = 0;          ///< independent cycles: E - V + 1 of the component
  };

  std::vector<Node> nodes;
  std::vector<Link> links;
  std::vector<Tree> trees;
  /// Input samples merged into a neighbour's twin by `make_centerline_topology()` (a leg that
  /// retraces another one: out-and-back spikes, siblings leaving from one point).
  std::size_t merged_retraced_samples = 0;
  /// Two neighbours of one sample closer than this fraction of their smaller radius are the same
  /// place (`make_centerline_topology()`).
  static constexpr double retrace_tolerance = 0.1;

  /// The children links of a node in a tree (all incident links but the parent one and cycle links).
  std::vector<std::size_t> children(std::size_t node) const
  {
    std::vector<std::size_t> out;
    for(std::size_t l : nodes[node].links)
      if(l != nodes[node].parent_link && !links[l].closes_cycle && links[l].source == node)
        out.push_back(l);
    return out;
  }
  /// Source node sample, intermediate samples, target node sample: the whole chain of a link.
  std::vector<Sample> chain(std::size_t link) const
  {
    const Link& L = links[link];
    std::vector<Sample> out;
    out.reserve(L.samples.size() + 2);
    out.push_back(nodes[L.source].sample);
    out.insert(out.end(), L.samples.begin(), L.samples.end());
    out.push_back(nodes[L.target].sample);
    return out;
  }
  std::size_t number_of_samples() const
  {
    std::size_t n = nodes.size();
    for(const Link& l : links) n += l.samples.size();
    return n;
  }
  std::size_t cycle_rank() const
  {
    std::size_t c = 0;
    for(const Tree& t : trees) c += t.cycle_rank;
    return c;
  }
  /// Number of children of a node (the furcation order when at least 2).
  std::size_t number_of_children(std::size_t node) const { return children(node).size(); }

  // Declared here, defined below, so the struct reads as a data model.
  void orient_from_roots(const std::vector<std::size_t>& root_nodes);
  void compute_normals(bool keep_given_normals);
};

namespace internal {

template <typename Vector_3>
Vector_3 unit_or(const Vector_3& v, const Vector_3& fallback)
{
  const double l2 = CGAL::to_double(v.squared_length());
  if(!(l2 > 0) || !std::isfinite(l2)) return fallback;
  return v / std::sqrt(l2);
}

/// Whether the sorted neighbour lists `a` and `b` share a vertex other than `x`.
inline bool share_other_neighbour(const std::vector<std::size_t>& a, const std::vector<std::size_t>& b, std::size_t x)
{
  for(std::size_t y : a)
    if(y != x && std::binary_search(b.begin(), b.end(), y)) return true;
  return false;
}

/// Replaces `from` by `to` in the sorted list `v`, keeping it sorted.
inline void replace_sorted(std::vector<std::size_t>& v, std::size_t from, std::size_t to)
{
  v.erase(std::remove(v.begin(), v.end(), from), v.end());
  v.insert(std::upper_bound(v.begin(), v.end(), to), to);
}

/*
  Beyond the paper: a sample x two of whose neighbours a and b lie at one place (`same_place`) while
  x lies outside both their balls (`outside`). Either the centerline runs out to x and back
  (an out-and-back spike: snt_AA0002's SWC samples 529 -> 530 -> 531, 531 on 529, 530 3.8 away at
  radius 1) or two siblings leave x from one point. The two legs' tubes are then the same tube
  twice, which the overlap classification counts as the input's own and CGAL's union of two
  coincident tubes does not resolve: the spike's tip went missing and the union got false handles.
  b is merged into a, as for zero-length segments: x becomes a leaf of a (spike) or its branch
  runs through a (siblings), and b's other neighbours hang from a. Repeated until stable, so a
  chain retracing itself over several samples folds one sample at a time. Refused where it would
  change the cycle rank (a and b adjacent or sharing another neighbour) and where both are roots
  (a root is never the one dropped). A sample x near a or b (a near-zero-length section) is left
  to thinning, whose sphere and covered-leaf rules handle it. Returns the merges; `gone` marks the
  dropped samples, `radius` keeps the larger radius of each merged pair.
*/
template <typename FT, typename SamePlace, typename Outside>
std::size_t merge_retraced_neighbours(std::vector<std::vector<std::size_t>>& adj, std::vector<FT>& radius,
                                      std::vector<char>& gone, const std::vector<char>& is_root,
                                      const SamePlace& same_place, const Outside& outside)
{
  // Returns whether b was merged into a (or a into b, to keep a root).
  auto try_merge = [&](std::size_t x, std::size_t a, std::size_t b) {
    if(!same_place(a, b) || !outside(x, a) || !outside(x, b)) return false;
    if(std::binary_search(adj[a].begin(), adj[a].end(), b) || share_other_neighbour(adj[a], adj[b], x)) return false;
    if(is_root[b]) { if(is_root[a]) return false; std::swap(a, b); }
    for(std::size_t y : adj[b])
      if(y != x) { replace_sorted(adj[y], b, a); adj[a].insert(std::upper_bound(adj[a].begin(), adj[a].end(), y), y); }
    adj[x].erase(std::remove(adj[x].begin(), adj[x].end(), b), adj[x].end());
    adj[b].clear();
    gone[b] = 1;
    if(radius[a] < radius[b]) radius[a] = radius[b];
    return true;
  };
  std::size_t merges = 0;
  for(bool changed = true; changed;)
  {
    changed = false;
    for(std::size_t x = 0; x < adj.size(); ++x)
      for(std::size_t i = 0; i < adj[x].size(); ++i)
        for(std::size_t j = i + 1; j < adj[x].size(); ++j)
          if(try_merge(x, adj[x][i], adj[x][j])) { ++merges; changed = true; i = adj[x].size(); break; }
  }
  return merges;
}

} // namespace internal

/// Unit direction of a link from its source to its target (first to last sample of the chain).
template <typename K>
typename K::Vector_3 link_direction(const Centerline_topology<K>& t, std::size_t l)
{
  const auto& L = t.links[l];
  return internal::unit_or(t.nodes[L.target].sample.point - t.nodes[L.source].sample.point,
                           typename K::Vector_3(0, 0, 1));
}

/*!
  \brief Orients every link away from its tree's root, fills `trees` in breadth-first order and
  marks the links that close cycles.

  \param root_nodes preferred roots (node indices); a component without one gets the endpoint of
  largest radius (the usual inlet of a vessel tree), or its first node.
*/
template <typename K>
void Centerline_topology<K>::orient_from_roots(const std::vector<std::size_t>& root_nodes)
{
  trees.clear();
  for(Node& n : nodes) { n.tree = none; n.parent_link = none; }
  for(Link& l : links) l.closes_cycle = false;

  // Components first, so that each gets exactly one root.
  std::vector<std::size_t> component(nodes.size(), none);
  std::vector<std::vector<std::size_t>> members;
  for(std::size_t s = 0; s < nodes.size(); ++s)
  {
    if(component[s] != none) continue;
    const std::size_t c = members.size();
    members.emplace_back();
    std::deque<std::size_t> q{s};
    component[s] = c;
    while(!q.empty())
    {
      const std::size_t n = q.front(); q.pop_front();
      members[c].push_back(n);
      for(std::size_t l : nodes[n].links)
      {
        const std::size_t m = links[l].source == n ? links[l].target : links[l].source;
        if(component[m] == none) { component[m] = c; q.push_back(m); }
      }
    }
  }
  std::vector<std::size_t> root_of(members.size(), none);
  for(std::size_t r : root_nodes)
    if(r < nodes.size() && root_of[component[r]] == none) root_of[component[r]] = r;
  for(std::size_t c = 0; c < members.size(); ++c)
  {
    if(root_of[c] != none) continue;
    double best = -1;
    for(std::size_t n : members[c])
    {
      if(nodes[n].links.size() > 1) continue;
      const double r = CGAL::to_double(nodes[n].sample.radius);
      if(r > best) { best = r; root_of[c] = n; }
    }
    if(root_of[c] == none) root_of[c] = members[c].front();
  }

  std::vector<char> link_done(links.size(), 0);
  for(std::size_t c = 0; c < members.size(); ++c)
  {
    Tree tree;
    tree.root = root_of[c];
    const std::size_t id = trees.size();
    std::deque<std::size_t> q{tree.root};
    nodes[tree.root].tree = id;
    std::size_t edges = 0;
    while(!q.empty())
    {
      const std::size_t n = q.front(); q.pop_front();
      tree.nodes.push_back(n);
      for(std::size_t l : nodes[n].links)
      {
        if(link_done[l]) continue;
        link_done[l] = 1;
        ++edges;
        Link& L = links[l];
        if(L.target == n && L.source != n)
        {
          // Flip so the link runs away from the root.
          std::swap(L.source, L.target);
          std::reverse(L.samples.begin(), L.samples.end());
        }
        const std::size_t m = L.target;
        if(nodes[m].tree == none)
        {
          nodes[m].tree = id;
          nodes[m].parent_link = l;
          tree.links.push_back(l);
          q.push_back(m);
        }
        else
        {
          L.closes_cycle = true;
          tree.links.push_back(l);
        }
      }
    }
    tree.cycle_rank = edges + 1 - tree.nodes.size();
    trees.push_back(std::move(tree));
  }
  // Parent link first in each node's list: stage 1 reads it that way.
  for(Node& n : nodes)
    if(n.parent_link != none)
    {
      auto it = std::find(n.links.begin(), n.links.end(), n.parent_link);
      std::rotate(n.links.begin(), it, it + 1);
    }
}

/*!
  \brief Sets every sample's normal to the smoothed tangent (central differences averaged over a
  window of two samples each side), oriented along the link; node normals follow the parent link
  (the first child link at a root, and (0, 0, 1) at an isolated sample). Given normals are kept
  when `keep_given_normals` and non-null.
*/
template <typename K>
void Centerline_topology<K>::compute_normals(bool keep_given_normals)
{
  auto given = [&](const Sample& s) {
    return keep_given_normals && CGAL::to_double(s.normal.squared_length()) > 0;
  };
  for(std::size_t l = 0; l < links.size(); ++l)
  {
    std::vector<Sample> c = chain(l);
    const std::size_t n = c.size();
    std::vector<Vector_3> tangent(n);
    for(std::size_t i = 0; i < n; ++i)
    {
      const std::size_t a = i == 0 ? 0 : i - 1, b = i + 1 < n ? i + 1 : n - 1;
      tangent[i] = internal::unit_or(c[b].point - c[a].point, link_direction(*this, l));
    }
    for(std::size_t i = 0; i < n; ++i)
    {
      Vector_3 s(0, 0, 0);
      for(std::size_t j = (i >= 2 ? i - 2 : 0); j <= std::min(n - 1, i + 2); ++j) s = s + tangent[j];
      const Vector_3 t = internal::unit_or(s, tangent[i]);
      if(i > 0 && i + 1 < n)
      {
        Sample& smp = links[l].samples[i - 1];
        if(!given(smp)) smp.normal = t;
      }
      else if(i + 1 == n)
      {
        Node& tgt = nodes[links[l].target];
        if(tgt.parent_link == l && !given(tgt.sample)) tgt.sample.normal = t;
      }
      else
      {
        // At a root, follow its first child link; a link closing a cycle only when there is none
        // (a pure ring), since a cycle link's direction says nothing about the tree's axis.
        const std::size_t source = links[l].source;
        Node& src = nodes[source];
        if(src.parent_link == none && !given(src.sample))
        {
          const std::vector<std::size_t> kids = children(source);
          if((kids.empty() ? src.links.front() : kids.front()) == l) src.sample.normal = t;
        }
      }
    }
  }
  // An isolated sample has no link to take a tangent from; the documented default keeps every
  // normal a unit vector.
  for(Node& n : nodes)
    if(n.links.empty() && !given(n.sample)) n.sample.normal = Vector_3(0, 0, 1);
}

/*!
  \brief Derives the paper's node/link view from any Boost graph of centerline samples.

  \tparam Graph a model of `VertexListGraph` and `AdjacencyGraph` with a vertex index map
  \tparam PointMap readable property map from vertices to a CGAL `Point_3`
  \tparam RadiusMap readable property map from vertices to a number
  \tparam NormalMap readable property map from vertices to a `Vector_3` (null = not given)
  \param roots preferred root vertices (graph vertex indices); see `orient_from_roots()`
  Self-loops and repeated edges of the input are ignored (they carry no geometry). A sample two of
  whose neighbours lie at one place (within `retrace_tolerance` of their smaller radius) while it
  lies outside both their balls, the tip of an out-and-back spike or the start of two siblings, has
  the second neighbour merged into the first (counted in `merged_retraced_samples`; the merged
  sample keeps the larger radius and the lower index, a root is kept).
*/
template <typename Graph, typename PointMap, typename RadiusMap, typename NormalMap>
Centerline_topology<typename CGAL::Kernel_traits<
  typename boost::property_traits<PointMap>::value_type>::Kernel>
make_centerline_topology(const Graph& g, PointMap points, RadiusMap radii, NormalMap normals,
                         const std::vector<std::size_t>& roots = {})
{
  using K = typename CGAL::Kernel_traits<typename boost::property_traits<PointMap>::value_type>::Kernel;
  using Topo = Centerline_topology<K>;
  using vertex_descriptor = typename boost::graph_traits<Graph>::vertex_descriptor;
  const auto vindex = get(boost::vertex_index, g);
  const std::size_t nv = num_vertices(g);

  std::vector<vertex_descriptor> vertex_of(nv);
  std::vector<std::vector<std::size_t>> adj(nv);
  for(auto v : boost::make_iterator_range(vertices(g)))
  {
    const std::size_t i = get(vindex, v);
    vertex_of[i] = v;
    // out_edges + target, not adjacent_vertices: CGAL's generic FaceGraph adjacent_vertices is
    // found by argument-dependent lookup when the kernel is a template argument of the graph.
    for(auto e : boost::make_iterator_range(out_edges(v, g)))
    {
      const std::size_t j = get(vindex, target(e, g));
      if(j != i) adj[i].push_back(j);
    }
  }
  for(auto& a : adj) { std::sort(a.begin(), a.end()); a.erase(std::unique(a.begin(), a.end()), a.end()); }

  Topo t;
  std::vector<char> is_root(nv, 0), gone(nv, 0);
  for(std::size_t r : roots) if(r < nv) is_root[r] = 1;
  std::vector<typename Topo::FT> radius(nv);
  for(std::size_t i = 0; i < nv; ++i) radius[i] = get(radii, vertex_of[i]);
  auto distance = [&](std::size_t a, std::size_t b) {
    return std::sqrt(CGAL::to_double(CGAL::squared_distance(get(points, vertex_of[a]), get(points, vertex_of[b]))));
  };
  t.merged_retraced_samples = internal::merge_retraced_neighbours(
    adj, radius, gone, is_root,
    [&](std::size_t a, std::size_t b) {
      return distance(a, b) <= Topo::retrace_tolerance * CGAL::to_double((std::min)(radius[a], radius[b]));
    },
    [&](std::size_t x, std::size_t a) { return distance(x, a) > CGAL::to_double(radius[a]); });

  auto sample_of = [&](std::size_t i) {
    typename Topo::Sample s;
    s.point = get(points, vertex_of[i]);
    s.radius = radius[i];
    s.normal = get(normals, vertex_of[i]);
    s.vertex = i;
    return s;
  };
  std::vector<std::size_t> node_of(nv, Topo::none);
  for(std::size_t i = 0; i < nv; ++i)
    if(!gone[i] && (adj[i].size() != 2 || is_root[i]))
    {
      node_of[i] = t.nodes.size();
      typename Topo::Node n;
      n.sample = sample_of(i);
      t.nodes.push_back(n);
    }

  // Walk every chain from each node; mark each traversed graph edge through its interior vertices.
  std::vector<char> interior_done(nv, 0);
  std::map<std::pair<std::size_t, std::size_t>, char> direct_done; // node-node edges
  auto add_link = [&](std::size_t a, std::size_t b, std::vector<typename Topo::Sample>&& mid) {
    typename Topo::Link L;
    L.source = node_of[a];
    L.target = node_of[b];
    L.samples = std::move(mid);
    const std::size_t id = t.links.size();
    t.links.push_back(std::move(L));
    t.nodes[node_of[a]].links.push_back(id);
    if(node_of[b] != node_of[a]) t.nodes[node_of[b]].links.push_back(id);
  };
  for(std::size_t i = 0; i < nv; ++i)
  {
    if(node_of[i] == Topo::none) continue;
    for(std::size_t first : adj[i])
    {
      if(node_of[first] != Topo::none)
      {
        auto key = std::make_pair(std::min(i, first), std::max(i, first));
        if(direct_done[key]) continue;
        direct_done[key] = 1;
        add_link(i, first, {});
        continue;
      }
      if(interior_done[first]) continue;
      std::vector<typename Topo::Sample> mid;
      std::size_t prev = i, cur = first;
      while(node_of[cur] == Topo::none)
      {
        interior_done[cur] = 1;
        mid.push_back(sample_of(cur));
        const std::size_t next = adj[cur][0] == prev ? adj[cur][1] : adj[cur][0];
        prev = cur;
        cur = next;
      }
      add_link(i, cur, std::move(mid));
    }
  }
  // Pure cycles (every vertex of degree 2, no root given): promote one vertex to a node.
  for(std::size_t i = 0; i < nv; ++i)
  {
    if(gone[i] || interior_done[i] || node_of[i] != Topo::none) continue;
    node_of[i] = t.nodes.size();
    typename Topo::Node n;
    n.sample = sample_of(i);
    t.nodes.push_back(n);
    std::vector<typename Topo::Sample> mid;
    std::size_t prev = i, cur = adj[i][0];
    while(cur != i)
    {
      interior_done[cur] = 1;
      mid.push_back(sample_of(cur));
      const std::size_t next = adj[cur][0] == prev ? adj[cur][1] : adj[cur][0];
      prev = cur;
      cur = next;
    }
    add_link(i, i, std::move(mid));
  }

  std::vector<std::size_t> root_nodes;
  for(std::size_t r : roots) if(r < nv && node_of[r] != Topo::none) root_nodes.push_back(node_of[r]);
  t.orient_from_roots(root_nodes);
  t.compute_normals(true);
  return t;
}

/// Overload without a normal map: every normal is the smoothed tangent.
template <typename Graph, typename PointMap, typename RadiusMap>
auto make_centerline_topology(const Graph& g, PointMap points, RadiusMap radii,
                              const std::vector<std::size_t>& roots = {})
{
  using Vector_3 = typename CGAL::Kernel_traits<
    typename boost::property_traits<PointMap>::value_type>::Kernel::Vector_3;
  return make_centerline_topology(g, points, radii,
                                  boost::static_property_map<Vector_3>(Vector_3(0, 0, 0)), roots);
}

} // namespace CGAL_tubes

#endif // CGAL_TUBES_CENTERLINE_TOPOLOGY_H
