// Copyright (c) 2026 CGAL_tubes developers.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_TUBES_INTERNAL_PRIMAL_TRIANGULATION_H
#define CGAL_TUBES_INTERNAL_PRIMAL_TRIANGULATION_H

// The triangulation stage 1 builds (paper 3.2; its dual is the simplex mesh, Delingette 1999):
// primal vertices with the label their dual face will carry, and triangles with where their dual
// vertex goes (onto which round cone, or along which ray of which junction) and where it came from.

#include <CGAL_tubes/Tube_mesh_labels.h>
#include <CGAL_tubes/internal/junction_shape.h>
#include <CGAL_tubes/internal/round_cone.h>
#include <CGAL_tubes/internal/vec3d.h>

#include <array>
#include <cstddef>
#include <vector>

namespace CGAL_tubes {
namespace internal {

enum class Placement_kind { CONE, JUNCTION };

/// Where the dual vertex of a triangle is placed: radially onto a cone of `cones`, or along the
/// ray `dir` from the centre of a junction of `junctions`.
struct Placement
{
  Placement_kind kind = Placement_kind::CONE;
  std::size_t index = 0; // cone index, or junction index
  Vec3d dir{0, 0, 0};    // junction: ray direction from the node centre
};

struct Primal_triangulation
{
  // Per primal vertex (= simplex face).
  std::vector<Vec3d> pos;
  std::vector<Tube_face_label> label;
  // Per triangle (= simplex vertex).
  std::vector<std::array<std::size_t, 3>> tris;
  std::vector<Placement> place;
  std::vector<Tube_vertex_origin> origin;
  // What the placements refer to.
  std::vector<Round_cone> cones;
  std::vector<Junction_shape> junctions;

  std::size_t add_vertex(const Vec3d& p, const Tube_face_label& l)
  {
    pos.push_back(p);
    label.push_back(l);
    return pos.size() - 1;
  }
  void add_triangle(const std::array<std::size_t, 3>& t, const Placement& p, const Tube_vertex_origin& o)
  {
    tris.push_back(t);
    place.push_back(p);
    origin.push_back(o);
  }
  std::size_t add_cone(const Round_cone& cone)
  {
    cones.push_back(cone);
    return cones.size() - 1;
  }
};

} // namespace internal
} // namespace CGAL_tubes

#endif // CGAL_TUBES_INTERNAL_PRIMAL_TRIANGULATION_H
