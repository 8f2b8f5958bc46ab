// Copyright (c) 2026 CGAL_tubes developers.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_TUBES_INITIAL_TUBE_MESH_H
#define CGAL_TUBES_INITIAL_TUBE_MESH_H

// Stage 1 of the paper (section 3.2): the initial simplex mesh, built breadth-first from each
// root by connecting cross-section rings along the medial axis, with a junction polyhedron as the
// hot-spot region of every furcation and rounded caps at the ends.

#include <CGAL_tubes/Centerline_topology.h>
#include <CGAL_tubes/Tube_mesh_labels.h>

#include <CGAL/Kernel_traits.h>
#include <CGAL/Named_function_parameters.h>
#include <CGAL/boost/graph/named_params_helper.h>

#include <boost/property_map/property_map.hpp>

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
  std::size_t crease_vertices = 0; ///< junction vertices placed on a crease (`snap_to_creases`)
  std::size_t max_furcation_order = 0;
  std::string error;               ///< empty on success
  /// Links found to leave a node in the same direction (the input overlaps itself there).
  std::vector<std::pair<std::size_t, std::size_t>> overlapping_links;
  bool ok() const { return error.empty(); }
};

} // namespace CGAL_tubes

#include <CGAL_tubes/internal/Simplex_mesh_builder.h>

namespace CGAL_tubes {

/*!
  \brief Builds the initial simplex mesh of a (thinned) centerline topology into `mesh`.

  \tparam Kernel a CGAL kernel with floating-point `FT`
  \tparam PolygonMesh a model of `MutableFaceGraph`
  \param topology the centerline, usually after `thin_centerline()`
  \param mesh the output; cleared first when not empty (attach label maps to an empty mesh)
  \param np optional named parameters: `vertex_point_map`;
  \param face_labels writable property map face -> `Tube_face_label` (default: ignored)
  \param vertex_origins writable property map vertex -> `Tube_vertex_origin` (default: ignored)
  \return the construction report; on failure (`!ok()`) `mesh` holds nothing
*/
template <typename Kernel, typename PolygonMesh, typename FaceLabelMap = boost::dummy_property_map,
          typename VertexOriginMap = boost::dummy_property_map,
          typename NamedParameters = CGAL::parameters::Default_named_parameters>
Initial_mesh_report make_initial_tube_mesh(const Centerline_topology<Kernel>& topology, PolygonMesh& mesh,
                                           const Initial_mesh_parameters& parameters = {},
                                           FaceLabelMap face_labels = FaceLabelMap(),
                                           VertexOriginMap vertex_origins = VertexOriginMap(),
                                           const NamedParameters& np = CGAL::parameters::default_values())
{
  static_assert(!std::is_integral<typename Kernel::FT>::value, "a floating-point kernel is required");
  auto vpm = CGAL::parameters::choose_parameter(CGAL::parameters::get_parameter(np, CGAL::internal_np::vertex_point),
                                                get_property_map(CGAL::vertex_point, mesh));
  internal::Simplex_mesh_builder<Kernel> builder(topology, parameters);
  Initial_mesh_report report = builder.build();
  // Only a non-empty mesh is cleared: clearing a Surface_mesh also drops the property maps a
  // caller attached for the labels.
  if(!is_empty(mesh)) clear(mesh);
  if(!report.ok()) return report;
  builder.emit(mesh, vpm, face_labels, vertex_origins, report);
  return report;
}

} // namespace CGAL_tubes

#endif // CGAL_TUBES_INITIAL_TUBE_MESH_H
