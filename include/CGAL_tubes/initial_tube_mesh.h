// Copyright (c) 2026 CGAL_tubes developers.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_TUBES_INITIAL_TUBE_MESH_H
#define CGAL_TUBES_INITIAL_TUBE_MESH_H

// Stage 1 of the paper (section 3.2): the initial simplex mesh, built breadth-first from each
// root by connecting cross-section rings along the medial axis, with a junction polyhedron as the
// hot-spot region of every furcation and rounded caps at the ends. The work is done by
// internal/Simplex_mesh_builder.h; the options and the report are in Initial_mesh_parameters.h.

#include <CGAL_tubes/Centerline_topology.h>
#include <CGAL_tubes/Initial_mesh_parameters.h>
#include <CGAL_tubes/Tube_mesh_labels.h>
#include <CGAL_tubes/internal/Simplex_mesh_builder.h>

#include <CGAL/Named_function_parameters.h>
#include <CGAL/boost/graph/helpers.h>
#include <CGAL/boost/graph/named_params_helper.h>

#include <boost/property_map/property_map.hpp>

#include <type_traits>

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
  return internal::build_initial_tube_mesh(topology, mesh, parameters, vpm, face_labels, vertex_origins);
}

} // namespace CGAL_tubes

#endif // CGAL_TUBES_INITIAL_TUBE_MESH_H
