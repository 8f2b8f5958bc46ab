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

/// The triangles of every primal edge; throws when an edge is not shared by exactly two (the
/// triangulation must be a closed manifold).
inline Primal_edge_faces closed_edge_faces(const Primal_triangulation& p)
{
  Primal_edge_faces edge_faces;
  for(std::size_t f = 0; f < p.tris.size(); ++f)
    for(int k = 0; k < 3; ++k) edge_faces[undirected_edge(p.tris[f][k], p.tris[f][(k + 1) % 3])].push_back(f);
  for(const auto& ef : edge_faces)
    if(ef.second.size() != 2) throw std::runtime_error(describe_bad_edge(p, ef));
  return edge_faces;
}

inline bool has_directed_edge(const std::array<std::size_t, 3>& t, std::size_t a, std::size_t b)
{
  for(int k = 0; k < 3; ++k) if(t[k] == a && t[(k + 1) % 3] == b) return true;
  return false;
}

/// Flips triangles of the component of `seed` (breadth-first over shared edges) to agree with
/// `seed`, marks them in `component` and returns them.
inline std::vector<std::size_t> orient_component(Primal_triangulation& p, const Primal_edge_faces& edge_faces,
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
      const auto& fs = edge_faces.at(undirected_edge(a, b));
      const std::size_t g = fs[0] == f ? fs[1] : fs[0];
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
  const Primal_edge_faces edge_faces = closed_edge_faces(p);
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
  std::map<std::size_t, std::size_t> by_next;
  for(std::size_t f : around) by_next[p.tris[f][(corner_index(p.tris[f], v) + 1) % 3]] = f;
  std::vector<std::size_t> cycle;
  std::size_t f = around.front();
  for(std::size_t guard = 0; guard <= around.size(); ++guard)
  {
    cycle.push_back(f);
    auto it = by_next.find(p.tris[f][(corner_index(p.tris[f], v) + 2) % 3]);
    if(it == by_next.end()) throw std::runtime_error("internal error: open fan around a primal vertex");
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
