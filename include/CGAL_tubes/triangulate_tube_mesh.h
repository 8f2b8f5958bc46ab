// Copyright (c) 2026 CGAL_tubes developers.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_TUBES_TRIANGULATE_TUBE_MESH_H
#define CGAL_TUBES_TRIANGULATE_TUBE_MESH_H

// Triangulation of a simplex mesh without new vertices (DESIGN section 6): k - 2 triangles per
// k-gon, hence 2V - 4 triangles for a genus-0 simplex mesh (the paper's DS2 count, 48394 = 2 * 24199 - 4).
//
// The diagonals follow a surface when a model of `TriangleDeviation` (doc/Concepts/TriangleDeviation.h)
// is given. This header is the façade; the work is in internal/output_triangulation.h.

#include <CGAL_tubes/internal/output_triangulation.h>
#include <CGAL_tubes/internal/polygon_triangulation.h>
#include <CGAL_tubes/parameters.h>

#include <CGAL/boost/graph/named_params_helper.h>
#include <CGAL/Named_function_parameters.h>

#include <cstddef>
#include <type_traits>
#include <vector>

namespace CGAL_tubes {

/*!
  \brief Triangulates every face of a polygon mesh without new vertices (DESIGN section 6), for
  the best shapes or, given a `triangle_deviation`, closest to a surface.

  Vertex `i` of `out` is vertex `i` of `in` in `vertices(in)` order (vertices are added to `out`
  in that order, which Surface_mesh and Polyhedron_3 keep; `out` should be empty). A k-gon gives
  k - 2 triangles, so a closed genus-0 simplex mesh of V vertices gives 2V - 4 triangles.

  Choice of the diagonals: per face, a dynamic program over all triangulations of the polygon
  (O(k^3)) maximises the smallest triangle quality, where quality is the smallest angle for a
  triangle whose normal agrees with the face's Newell normal and negative for flipped, degenerate
  or impossible triangles (a diagonal that is already an edge of the mesh, which a halfedge mesh
  cannot hold twice). Why not a fixed fan or zigzag: simplex-mesh faces are not always convex or
  planar (refinement moves vertices, a straight vertex makes a fan ear degenerate), and the best of
  all triangulations is cheap for polygons this small. Why not
  `CGAL::Polygon_mesh_processing::triangulate_faces`: it works in place (vertex order and face
  provenance would have to be recovered) and may fall back to hole filling on non-planar faces.

  With a `triangle_deviation` (a model of `TriangleDeviation`, e.g. `Ideal_surface_triangle_deviation`),
  the diagonals follow the surface instead: per face, among the triangulations whose thinnest
  triangle is no thinner than the thinnest triangle of the shape-only triangulation of the whole
  mesh (or than the face's own best, if that is thinner), the one whose worst triangle deviates
  least (then the smallest sum of deviations, then the fattest) is chosen. Where a concave crease
  between two branches runs through a face, the shape-only diagonal may cross it and bridge the
  valley; the chosen one runs along it. The minimum angle of the result is therefore the
  shape-only one (with the same forbidden diagonals), while the angles above it may be lower.

  \tparam PolygonMesh a model of `FaceListGraph`
  \tparam TriangleMesh a model of `MutableFaceGraph` with an internal vertex point map whose value
          type is constructible from the input's points
  \param in the polygon mesh
  \param out the triangulation
  \param np optional named parameters (`CGAL_tubes::parameters::`, chainable with CGAL's):
    - `triangle_deviation(d)`: a model of `TriangleDeviation`, the surface the diagonals follow
      (default: none, the best shapes); it is copied;
    - `triangle_to_polygon(std::vector<std::size_t>*)`: if not null, receives for each face of
      `out` (in creation order, which is `faces(out)` order for a fresh Surface_mesh or
      Polyhedron_3) the index of its polygon in `faces(in)` order, so face labels can be carried
      over (default: null);
    - `vertex_point_map`: property map of `in`'s points (default: the internal one).
  \return true if every triangle was added; false if some could not be (only for an input that is
          not a valid polygon mesh, e.g. a face with a repeated vertex); `out` then holds the others.
*/
template <typename PolygonMesh, typename TriangleMesh,
          typename NamedParameters = parameters::Default_named_parameters,
          typename = internal::enable_if_named_parameters<NamedParameters>>
bool triangulate_tube_mesh(const PolygonMesh& in, TriangleMesh& out,
                           const NamedParameters& np = parameters::default_values())
{
  using parameters::choose_parameter;
  using parameters::get_parameter;
  const auto vpm = choose_parameter(get_parameter(np, CGAL::internal_np::vertex_point),
                                    get_const_property_map(CGAL::vertex_point, in));
  std::vector<std::size_t>* triangle_to_polygon =
    choose_parameter(get_parameter(np, internal_np::triangle_to_polygon), static_cast<std::vector<std::size_t>*>(nullptr));
  // A copy of the given deviation, or Param_not_found: then the best shapes.
  const auto deviation = get_parameter(np, internal_np::triangle_deviation);
  if constexpr(std::is_same<std::decay_t<decltype(deviation)>, CGAL::internal_np::Param_not_found>::value)
    return internal::triangulate_output(in, vpm, out, triangle_to_polygon);
  else
    return internal::triangulate_output(in, vpm, out, triangle_to_polygon, &deviation);
}

/*!
  \brief \deprecated The positional form near a surface:
  `triangulate_tube_mesh(in, out, np.triangle_deviation(deviation).triangle_to_polygon(triangle_to_polygon))`.
*/
template <typename PolygonMesh, typename TriangleMesh, typename Deviation,
          typename NamedParameters = CGAL::parameters::Default_named_parameters,
          typename = std::enable_if_t<internal::is_triangle_deviation<Deviation>::value>>
bool triangulate_tube_mesh(const PolygonMesh& in, TriangleMesh& out, const Deviation& deviation,
                           std::vector<std::size_t>* triangle_to_polygon = nullptr,
                           const NamedParameters& np = CGAL::parameters::default_values())
{
  const auto vpm = CGAL::parameters::choose_parameter(CGAL::parameters::get_parameter(np, CGAL::internal_np::vertex_point),
                                                      get_const_property_map(CGAL::vertex_point, in));
  return internal::triangulate_output(in, vpm, out, triangle_to_polygon, &deviation);
}

/*!
  \brief \deprecated The positional shape-only form:
  `triangulate_tube_mesh(in, out, np.triangle_to_polygon(triangle_to_polygon))`.
*/
template <typename PolygonMesh, typename TriangleMesh,
          typename NamedParameters = CGAL::parameters::Default_named_parameters>
bool triangulate_tube_mesh(const PolygonMesh& in, TriangleMesh& out,
                           std::vector<std::size_t>* triangle_to_polygon,
                           const NamedParameters& np = CGAL::parameters::default_values())
{
  const auto vpm = CGAL::parameters::choose_parameter(CGAL::parameters::get_parameter(np, CGAL::internal_np::vertex_point),
                                                      get_const_property_map(CGAL::vertex_point, in));
  return internal::triangulate_output(in, vpm, out, triangle_to_polygon);
}

} // namespace CGAL_tubes

#endif // CGAL_TUBES_TRIANGULATE_TUBE_MESH_H
