// Copyright (c) 2026 CGAL_tubes developers.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_TUBES_INTERNAL_DUAL_CONSTRUCTION_H
#define CGAL_TUBES_INTERNAL_DUAL_CONSTRUCTION_H

// The simplex mesh as the topological dual of the primal triangulation (paper 3.2, Delingette
// 1999): every triangle becomes a vertex of degree 3, every primal vertex the face through the
// triangles around it. Strips, caps and junction hulls are stitched with orientations of their
// own, so the triangulation is first oriented consistently and outward, then each fan is read in
// rotation order (counter-clockwise about the outward normal, as a dual face must turn).

#include <CGAL_tubes/Tube_mesh_labels.h>
#include <CGAL_tubes/internal/primal_triangulation.h>
#include <CGAL_tubes/internal/vec3d.h>

#include <algorithm>
#include <array>
#include <cstddef>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace CGAL_tubes {
namespace internal {

/// Per undirected primal edge (smaller index first): the triangles that share it.
using Primal_edge_faces = std::map<std::pair<std::size_t, std::size_t>, std::vector<std::size_t>>;

inline std::pair<std::size_t, std::size_t> undirected_edge(std::size_t a, std::size_t b)
{
  return {std::min(a, b), std::max(a, b)};
}

// What went wrong, for the internal error of an edge that is not shared by exactly two triangles.
inline std::string describe_bad_edge(const Primal_triangulation& p, const Primal_edge_faces::value_type& ef)
{
  const std::size_t none = Tube_vertex_origin::none;
  std::ostringstream os;
  const Tube_face_label& a = p.label[ef.first.first];
  os << "internal error: primal edge (" << ef.first.first << ", " << ef.first.second << ") has "
     << ef.second.size() << " triangles (" << to_string(a.kind) << " of link " << a.link
     << ", node " << a.node << "; triangles from";
  for(std::size_t f : ef.second)
    os << " [" << (p.place[f].kind == Placement_kind::CONE ? "strip" : "junction") << " link "
       << long(p.origin[f].link == none ? -1 : long(p.origin[f].link)) << " node "
       << long(p.origin[f].node == none ? -1 : long(p.origin[f].node)) << "]";
  os << ")";
  return os.str();
}

/*
  Per triangle, its three undirected edges with the other triangle on each: from one sort of the
  triangles' corners (issue 15: a map of edges to vectors of triangles was 7 % of a repair round).
  Throws, with the edge that is first in (smaller, larger) order, when an edge is not shared by
  exactly two triangles (the triangulation must be a closed manifold).
*/
struct Primal_edge_neighbours
{
  using Edge = std::pair<std::size_t, std::size_t>;
  std::vector<std::array<std::pair<Edge, std::size_t>, 3>> of; // per triangle: (edge, other triangle)

  /// The triangle across edge (a, b) from `f`.
  std::size_t across(std::size_t f, std::size_t a, std::size_t b) const
  {
    const Edge e = undirected_edge(a, b);
    for(const auto& en : of[f]) if(en.first == e) return en.second;
    throw std::runtime_error("internal error: primal edge not found");
  }
};

inline Primal_edge_neighbours closed_edge_neighbours(const Primal_triangulation& p)
{
  using Edge = Primal_edge_neighbours::Edge;
  std::vector<std::pair<Edge, std::size_t>> corners; // (edge, 3 f + k), sorted: by edge, then by triangle
  corners.reserve(3 * p.tris.size());
  for(std::size_t f = 0; f < p.tris.size(); ++f)
    for(std::size_t k = 0; k < 3; ++k) corners.push_back({undirected_edge(p.tris[f][k], p.tris[f][(k + 1) % 3]), 3 * f + k});
  std::sort(corners.begin(), corners.end());
  Primal_edge_neighbours out;
  out.of.resize(p.tris.size());
  for(std::size_t i = 0; i < corners.size();)
  {
    std::size_t j = i;
    while(j < corners.size() && corners[j].first == corners[i].first) ++j;
    if(j - i != 2)
    {
      Primal_edge_faces::value_type ef{corners[i].first, {}};
      for(std::size_t c = i; c < j; ++c) ef.second.push_back(corners[c].second / 3);
      throw std::runtime_error(describe_bad_edge(p, ef));
    }
    const std::size_t a = corners[i].second, b = corners[i + 1].second;
    out.of[a / 3][a % 3] = {corners[i].first, b / 3};
    out.of[b / 3][b % 3] = {corners[i].first, a / 3};
    i = j;
  }
  return out;
}

inline bool has_directed_edge(const std::array<std::size_t, 3>& t, std::size_t a, std::size_t b)
{
  for(int k = 0; k < 3; ++k) if(t[k] == a && t[(k + 1) % 3] == b) return true;
  return false;
}

/// Flips triangles of the component of `seed` (depth-first over shared edges) to agree with
/// `seed`, marks them in `component` and returns them.
inline std::vector<std::size_t> orient_component(Primal_triangulation& p, const Primal_edge_neighbours& edge_faces,
                                                 std::size_t seed, int id, std::vector<int>& component)
{
  std::vector<std::size_t> stack{seed}, members;
  component[seed] = id;
  while(!stack.empty())
  {
    const std::size_t f = stack.back(); stack.pop_back();
    members.push_back(f);
    for(int k = 0; k < 3; ++k)
    {
      const std::size_t a = p.tris[f][k], b = p.tris[f][(k + 1) % 3];
      const std::size_t g = edge_faces.across(f, a, b);
      if(component[g] >= 0)
      {
        if(has_directed_edge(p.tris[g], a, b)) throw std::runtime_error("internal error: non-orientable primal");
        continue;
      }
      if(has_directed_edge(p.tris[g], a, b)) std::swap(p.tris[g][0], p.tris[g][1]);
      component[g] = id;
      stack.push_back(g);
    }
  }
  return members;
}

/// Outward: flips the component `members` when the signed volume of its placed primal surface
/// is negative.
inline void orient_outward(Primal_triangulation& p, const std::vector<std::size_t>& members)
{
  double volume = 0;
  for(std::size_t f : members)
  {
    const Vec3d& p0 = p.pos[p.tris[f][0]];
    volume += dot3(p0, cross3(p.pos[p.tris[f][1]], p.pos[p.tris[f][2]]));
  }
  if(volume < 0) for(std::size_t f : members) std::swap(p.tris[f][0], p.tris[f][1]);
}

/// Orients every triangle consistently with its neighbours, then each component outward.
inline void orient_primal(Primal_triangulation& p)
{
  const Primal_edge_neighbours edge_faces = closed_edge_neighbours(p);
  std::vector<int> component(p.tris.size(), -1);
  int components = 0;
  for(std::size_t seed = 0; seed < p.tris.size(); ++seed)
  {
    if(component[seed] >= 0) continue;
    orient_outward(p, orient_component(p, edge_faces, seed, components, component));
    ++components;
  }
}

inline int corner_index(const std::array<std::size_t, 3>& t, std::size_t v)
{
  int k = 0;
  while(t[k] != v) ++k;
  return k;
}

/// The triangles around primal vertex `v` (`around`, any order) in rotation order: (v, a, b) is
/// followed by (v, b, c).
inline std::vector<std::size_t> fan_around(const Primal_triangulation& p, std::size_t v,
                                           const std::vector<std::size_t>& around)
{
  if(around.empty()) throw std::runtime_error("internal error: unused primal vertex");
  // (next corner, triangle) pairs, searched from the back: the last triangle with a given next
  // corner wins, as it did in the map this replaces (a fan has a handful of triangles).
  std::vector<std::pair<std::size_t, std::size_t>> by_next;
  by_next.reserve(around.size());
  for(std::size_t f : around) by_next.push_back({p.tris[f][(corner_index(p.tris[f], v) + 1) % 3], f});
  auto find_next = [&](std::size_t w) {
    for(auto it = by_next.rbegin(); it != by_next.rend(); ++it) if(it->first == w) return it;
    return by_next.rend();
  };
  std::vector<std::size_t> cycle;
  std::size_t f = around.front();
  for(std::size_t guard = 0; guard <= around.size(); ++guard)
  {
    cycle.push_back(f);
    auto it = find_next(p.tris[f][(corner_index(p.tris[f], v) + 2) % 3]);
    if(it == by_next.rend()) throw std::runtime_error("internal error: open fan around a primal vertex");
    f = it->second;
    if(f == cycle.front()) break;
  }
  if(cycle.size() != around.size()) throw std::runtime_error("internal error: non-manifold primal vertex");
  return cycle;
}

/// The dual faces of an oriented primal triangulation: per primal vertex, its fan of triangles
/// (= simplex vertices), counter-clockwise about the outward normal.
inline std::vector<std::vector<std::size_t>> dual_faces_of(const Primal_triangulation& p)
{
  const std::size_t nv = p.pos.size();
  std::vector<std::vector<std::size_t>> around(nv);
  for(std::size_t f = 0; f < p.tris.size(); ++f) for(int k = 0; k < 3; ++k) around[p.tris[f][k]].push_back(f);
  std::vector<std::vector<std::size_t>> faces(nv);
  for(std::size_t v = 0; v < nv; ++v) faces[v] = fan_around(p, v, around[v]);
  return faces;
}

} // namespace internal
} // namespace CGAL_tubes

#endif // CGAL_TUBES_INTERNAL_DUAL_CONSTRUCTION_H
