// Copyright (c) 2026 CGAL_tubes developers.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_TUBES_INITIAL_MESH_PARAMETERS_H
#define CGAL_TUBES_INITIAL_MESH_PARAMETERS_H

// The options and the report of stage 1, the initial simplex mesh (paper 3.2): on their own, so
// the worker (internal/Simplex_mesh_builder.h) and the pipeline can use them without the algorithm
// header.

#include <CGAL_tubes/internal/json.h>

#include <array>
#include <cstddef>
#include <functional>
#include <string>
#include <utility>
#include <vector>

namespace CGAL_tubes {

/*!
  \brief Parameters of stage 1 (DESIGN 4.4): the resolution of the rings and the shape of the caps.

  The ring size follows the radius: m = ceil(pi / acos(1 - eps)) with eps the tighter of
  `relative_chord_tolerance` and `absolute_chord_tolerance / r`, clamped to
  [`min_ring_size`, `max_ring_size`]. The default relative tolerance gives 8-vertex rings on
  vessels up to half the largest radius of the input and up to 12 on the thickest (the automatic
  absolute tolerance), the paper's compact resolution (DS1: 624 vertices here, 950 in the paper).
*/
struct Initial_mesh_parameters
{
  double relative_chord_tolerance = 0.077;
  /// Absolute chord tolerance (in input units); 0: none; negative: half the relative tolerance
  /// times the largest radius of the input, so the thickest vessels get finer rings.
  double absolute_chord_tolerance = -1;
  std::size_t min_ring_size = 6;
  std::size_t max_ring_size = 64;
  /*!
    Straight stretches: a cross-section whose ball the round cone between its kept neighbours
    stands for (centre within this fraction of its radius of the cone's axis, radius within this
    fraction of the linear interpolation) gets no ring (`ring_planes.h`), so a straight tube of
    linearly varying radius is one round cone whatever its sampling; the initial mesh there is as
    accurate as with every ring. Negative (the default, both presets): every kept cross-section
    gets a ring. Opt-in: at 0.02 the DS2-scale tree has 35 542 simplex vertices instead of 46 150
    within the compact targets, but the refinement tests of furcation16 and of crossing tubes
    no longer meet their bounds, because of the spans of up to 8 radii (at most 3 pass them and
    save little on DS2: manual, section 4).
  */
  double straight_stretch_tolerance = -1;
  /// Shrinking rings between the last cross-section and the pole of a rounded end cap.
  std::size_t cap_rings = 1;
  /// Vertices are placed this fraction of the local radius outside the ideal surface, so the
  /// flat facets between them (which lie inside a convex surface) straddle it (DESIGN 4.4).
  double outward_offset = 0.012;
  /// Two caps at a junction must be this much (relative to their angular radii) apart.
  double junction_clearance = 0.2;
  /// Junction vertices whose triangle straddles a concave crease of the junction (two tubes, or a
  /// tube and the node sphere, meeting) are placed on the crease instead of on one side of it.
  bool snap_to_creases = true;
  /// Smoothing passes spreading the vertices on each crease evenly along it.
  int crease_relaxation = 10;
  /// Faces whose best triangulation would have an angle (degrees) below this, or below the
  /// smallest angle without snapping if that is smaller, keep their vertices off the creases.
  double crease_min_angle = 3;
  /*!
    Optional: the signed distance from a point to the surface the mesh stands for, relative to
    the local radius (negative inside), e.g. from `Ideal_tube_surface` of the unthinned input. A
    crease point deeper than 5 % inside it is not a crease of that surface (a fat first segment
    of a graph whose links are single segments fills the crease in) and is not snapped to.
    `make_tube_mesh()` sets it.
  */
  std::function<double(const std::array<double, 3>&)> surface_reference;
};

/// Figures of the initial mesh construction.
struct Initial_mesh_report
{
  std::size_t rings = 0;           ///< cross-section rings placed
  std::size_t junctions = 0;       ///< junction polyhedra (furcations, somata, isolated samples)
  std::size_t caps = 0;            ///< rounded end caps
  std::size_t shrunk_caps = 0;     ///< junction caps narrowed because links leave too close together
  /// Junction caps whose circle of directions was rebuilt because it was degenerate: a ring too
  /// small, or too close to the node, to give distinct directions in ring order.
  std::size_t rebuilt_caps = 0;
  std::size_t crease_vertices = 0; ///< junction vertices placed on a crease (`snap_to_creases`)
  std::size_t max_furcation_order = 0;
  std::string error;               ///< empty on success
  /// Links found to leave a node in the same direction (the input overlaps itself there).
  std::vector<std::pair<std::size_t, std::size_t>> overlapping_links;
  bool ok() const { return error.empty(); }

  /// Writes the figures and the error (not `overlapping_links`) as one JSON object at the
  /// writer's position.
  void write_json(internal::Json_writer& w) const
  {
    w.begin_object();
    w.member("rings", rings);
    w.member("junctions", junctions);
    w.member("caps", caps);
    w.member("shrunk_caps", shrunk_caps);
    w.member("rebuilt_caps", rebuilt_caps);
    w.member("crease_vertices", crease_vertices);
    w.member("max_furcation_order", max_furcation_order);
    w.member("error", error);
    w.end_object();
  }
};

} // namespace CGAL_tubes

#endif // CGAL_TUBES_INITIAL_MESH_PARAMETERS_H
