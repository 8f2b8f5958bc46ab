// Copyright (c) 2026 CGAL_tubes developers.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_TUBES_TUBE_MESH_LABELS_H
#define CGAL_TUBES_TUBE_MESH_LABELS_H

#include <cstddef>
#include <limits>

namespace CGAL_tubes {

/*! \brief What part of the tube a face belongs to; simulation set-ups pick inlets and outlets by it. */
enum class Tube_face_kind : int
{
  BRANCH = 0,   ///< side wall of a link
  JUNCTION = 1, ///< the region of a furcation node (or of a root sphere)
  ROOT_CAP = 2, ///< end cap at a tree's root: the inlet
  LEAF_CAP = 3  ///< end cap at a leaf: an outlet
};

inline const char* to_string(Tube_face_kind k)
{
  switch(k)
  {
    case Tube_face_kind::BRANCH: return "branch";
    case Tube_face_kind::JUNCTION: return "junction";
    case Tube_face_kind::ROOT_CAP: return "root_cap";
    case Tube_face_kind::LEAF_CAP: return "leaf_cap";
  }
  return "unknown";
}

/*!
  \brief Per-face label of a tube mesh: the link (branch) and node it comes from, and its kind.
  `link` is -1 on junction faces, `node` is -1 on plain branch faces. Indices refer to the
  `Centerline_topology` the mesh was built from.
*/
struct Tube_face_label
{
  int link = -1;
  int node = -1;
  Tube_face_kind kind = Tube_face_kind::BRANCH;
};

/*!
  \brief Per-vertex record of where a simplex-mesh vertex came from (paper 3.2; used by stage 2 and
  the accuracy metrics): the link and the index of its cross-section in the link's chain
  (0 = source node, chain size - 1 = target node), or the node for junction and cap vertices.
*/
struct Tube_vertex_origin
{
  static constexpr std::size_t none = std::numeric_limits<std::size_t>::max();
  std::size_t link = none;
  std::size_t sample = none;
  std::size_t node = none;
};

} // namespace CGAL_tubes

#endif // CGAL_TUBES_TUBE_MESH_LABELS_H
