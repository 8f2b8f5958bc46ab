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
#include <CGAL_tubes/parameters.h>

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
  \param np optional named parameters (`CGAL_tubes::parameters::`, chainable with CGAL's), with
         `p` the resulting `Initial_mesh_parameters`:
    - `initial_mesh_parameters(Initial_mesh_parameters)`: every option at once (default:
      `Initial_mesh_parameters()`, whose members state each default; the pipeline uses the same);
    - `ring_tolerance` (double): overrides `p.relative_chord_tolerance` (default: the seed's);
    - `snap_to_creases` (bool): overrides `p.snap_to_creases` (default: the seed's);
    - `vertex_point_map`: writable property map of `mesh`'s points (default: the internal one);
    - `face_patch_map`: writable property map face -> `Tube_face_label` (default: none);
    - `vertex_origin_map`: writable property map vertex -> `Tube_vertex_origin` (default: none).
  \return the construction report; on failure (`!ok()`) `mesh` holds nothing
*/
template <typename Kernel, typename PolygonMesh, typename NamedParameters = parameters::Default_named_parameters,
          typename = internal::enable_if_named_parameters<NamedParameters>>
Initial_mesh_report make_initial_tube_mesh(const Centerline_topology<Kernel>& topology, PolygonMesh& mesh,
                                           const NamedParameters& np = parameters::default_values())
{
  using parameters::choose_parameter;
  using parameters::get_parameter;
  Initial_mesh_parameters p = internal::seed_parameters<Initial_mesh_parameters>(np, internal_np::initial_mesh_parameters);
  internal::override_with(np, internal_np::ring_tolerance, p.relative_chord_tolerance);
  internal::override_with(np, internal_np::snap_to_creases, p.snap_to_creases);
  return internal::build_initial_tube_mesh(
    topology, mesh, p,
    choose_parameter(get_parameter(np, CGAL::internal_np::vertex_point), get_property_map(CGAL::vertex_point, mesh)),
    choose_parameter(get_parameter(np, CGAL::internal_np::face_patch), boost::dummy_property_map()),
    choose_parameter(get_parameter(np, internal_np::vertex_origin), boost::dummy_property_map()));
}

/*!
  \brief \deprecated The form before named parameters: `make_initial_tube_mesh(topology, mesh,
  parameters::initial_mesh_parameters(p).face_patch_map(face_labels).vertex_origin_map(vertex_origins))`.
*/
template <typename Kernel, typename PolygonMesh, typename FaceLabelMap = boost::dummy_property_map,
          typename VertexOriginMap = boost::dummy_property_map,
          typename NamedParameters = CGAL::parameters::Default_named_parameters>
Initial_mesh_report make_initial_tube_mesh(const Centerline_topology<Kernel>& topology, PolygonMesh& mesh,
                                           const Initial_mesh_parameters& p,
                                           FaceLabelMap face_labels = FaceLabelMap(),
                                           VertexOriginMap vertex_origins = VertexOriginMap(),
                                           const NamedParameters& np = CGAL::parameters::default_values())
{
  auto vpm = CGAL::parameters::choose_parameter(CGAL::parameters::get_parameter(np, CGAL::internal_np::vertex_point),
                                                get_property_map(CGAL::vertex_point, mesh));
  return internal::build_initial_tube_mesh(topology, mesh, p, vpm, face_labels, vertex_origins);
}

} // namespace CGAL_tubes

#endif // CGAL_TUBES_INITIAL_TUBE_MESH_H
