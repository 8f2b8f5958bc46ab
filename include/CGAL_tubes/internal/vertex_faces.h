// Copyright (c) 2026 CGAL_tubes developers.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_TUBES_INTERNAL_VERTEX_FACES_H
#define CGAL_TUBES_INTERNAL_VERTEX_FACES_H

// The faces around each vertex of a polygon soup, as one flat array (compressed rows): the
// refinement's local convergence asks which faces a vertex shares, and the surface fit gathers each
// vertex's normal equations from its faces; both once per face change, not per iteration.

#include <algorithm>
#include <cstddef>
#include <vector>

namespace CGAL_tubes {
namespace internal {

/// The faces holding each vertex `v < nv`, in increasing order, each once (a face that lists a
/// vertex twice holds it once): `face_of[first[v] .. first[v + 1])`.
struct Vertex_faces
{
  std::vector<std::size_t> first, face_of;

  Vertex_faces() = default;
  Vertex_faces(std::size_t nv, const std::vector<std::vector<std::size_t>>& faces) { build(nv, faces); }

  void build(std::size_t nv, const std::vector<std::vector<std::size_t>>& faces)
  {
    first.assign(nv + 1, 0);
    for_each_incidence(nv, faces, [&](std::size_t v, std::size_t) { ++first[v + 1]; });
    for(std::size_t v = 0; v < nv; ++v) first[v + 1] += first[v];
    face_of.resize(first[nv]);
    std::vector<std::size_t> at(first.begin(), first.end() - 1);
    for_each_incidence(nv, faces, [&](std::size_t v, std::size_t f) { face_of[at[v]++] = f; });
  }

  std::size_t vertices() const { return first.empty() ? 0 : first.size() - 1; }
  const std::size_t* begin(std::size_t v) const { return face_of.data() + first[v]; }
  const std::size_t* end(std::size_t v) const { return face_of.data() + first[v + 1]; }

private:
  // fn(v, f) for each face f and each vertex v < nv of it, at its first place in f.
  template <typename Fn>
  static void for_each_incidence(std::size_t nv, const std::vector<std::vector<std::size_t>>& faces, Fn fn)
  {
    for(std::size_t f = 0; f < faces.size(); ++f)
      for(auto it = faces[f].begin(); it != faces[f].end(); ++it)
        if(*it < nv && std::find(faces[f].begin(), it, *it) == it) fn(*it, f);
  }
};

} // namespace internal
} // namespace CGAL_tubes

#endif // CGAL_TUBES_INTERNAL_VERTEX_FACES_H
