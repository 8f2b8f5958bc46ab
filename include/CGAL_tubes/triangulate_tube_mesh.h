// Copyright (c) 2026 CGAL_tubes developers.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_TUBES_TRIANGULATE_TUBE_MESH_H
#define CGAL_TUBES_TRIANGULATE_TUBE_MESH_H

// Triangulation of a simplex mesh without new vertices (DESIGN section 6): k - 2 triangles per
// k-gon, hence 2V - 4 triangles for a genus-0 simplex mesh (the paper's DS2 count, 48394 = 2 * 24199 - 4).
//
// Concept `TriangleDeviation` (the optional argument that makes the diagonals follow a surface):
//
//     static constexpr bool active;   // true (false only for the shape-only default)
//     double edge(const std::array<double, 3>& a, const std::array<double, 3>& b) const;
//     double interior(const std::array<double, 3>& a, const std::array<double, 3>& b,
//                     const std::array<double, 3>& c) const;
//     std::array<double, 3> normal(const std::array<double, 3>& p) const;
//
//   how far the open segment (a, b) and the inside of the triangle (a, b, c) stray from the
//   surface the mesh approximates (any non-negative measure, compared only with itself); a
//   triangle's deviation is the largest of its three edges' and its interior's. Edges are asked
//   once per pair of polygon vertices, which is where most of the cost goes. `normal(p)`: the
//   surface's outward unit normal near p, or (0, 0, 0) where it is unknown; a candidate triangle
//   whose normal points against it counts as flipped (against the face's Newell normal where it is
//   unknown), since a face wrapped around a crease corner is too far from planar for its Newell
//   normal to tell.
//   `Ideal_surface_triangle_deviation` is the package's model. Calls may be concurrent.

#include <CGAL/boost/graph/Euler_operations.h>
#include <CGAL/boost/graph/helpers.h>
#include <CGAL/boost/graph/iterator.h>
#include <CGAL/boost/graph/named_params_helper.h>
#include <CGAL/Named_function_parameters.h>
#include <CGAL/number_utils.h>

#include <CGAL_tubes/internal/polygon_triangulation.h>
#include <CGAL_tubes/internal/surface_triangulation.h>

#include <boost/graph/graph_traits.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <type_traits>
#include <utility>
#include <vector>

namespace CGAL_tubes {

/*!
  \brief Triangulates every face of a polygon mesh without new vertices (DESIGN section 6), for
  the best shapes (`triangulate_tube_mesh(in, out, triangle_to_polygon, np)`) or closest to a
  surface (`triangulate_tube_mesh(in, out, deviation, triangle_to_polygon, np)`).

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

  With a `deviation` (a model of `TriangleDeviation`, e.g. `Ideal_surface_triangle_deviation`),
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
  \param deviation (second form only) a model of `TriangleDeviation`
  \param triangle_to_polygon if not null, receives for each face of `out` (in creation order, which
         is `faces(out)` order for a fresh Surface_mesh or Polyhedron_3) the index of its polygon in
         `faces(in)` order, so face labels can be carried over
  \param np optional `vertex_point_map` of `in`
  \return true if every triangle was added; false if some could not be (only for an input that is
          not a valid polygon mesh, e.g. a face with a repeated vertex); `out` then holds the others.
*/
template <typename PolygonMesh, typename TriangleMesh, typename Deviation,
          typename NamedParameters = CGAL::parameters::Default_named_parameters,
          typename = std::enable_if_t<internal::is_triangle_deviation<Deviation>::value>>
bool triangulate_tube_mesh(const PolygonMesh& in, TriangleMesh& out, const Deviation& deviation,
                           std::vector<std::size_t>* triangle_to_polygon = nullptr,
                           const NamedParameters& np = CGAL::parameters::default_values())
{
  using CGAL::parameters::choose_parameter;
  using CGAL::parameters::get_parameter;
  using in_vertex = typename boost::graph_traits<PolygonMesh>::vertex_descriptor;
  using out_vertex = typename boost::graph_traits<TriangleMesh>::vertex_descriptor;
  using out_face = typename boost::graph_traits<TriangleMesh>::face_descriptor;

  auto vpm = choose_parameter(get_parameter(np, CGAL::internal_np::vertex_point),
                              get_const_property_map(CGAL::vertex_point, in));
  auto out_vpm = get(CGAL::vertex_point, out);
  using Out_point = typename boost::property_traits<decltype(out_vpm)>::value_type;

  // Plain arrays for the per-face programmes: vertex i is the i-th of vertices(in), as in `out`.
  auto index = get(CGAL::dynamic_vertex_property_t<std::size_t>(), in);
  std::vector<std::array<double, 3>> x;
  std::vector<out_vertex> out_of;
  for(in_vertex v : vertices(in))
  {
    const out_vertex w = add_vertex(out);
    const auto& p = get(vpm, v);
    put(out_vpm, w, Out_point(p.x(), p.y(), p.z()));
    put(index, v, x.size());
    x.push_back({CGAL::to_double(p.x()), CGAL::to_double(p.y()), CGAL::to_double(p.z())});
    out_of.push_back(w);
  }
  if(triangle_to_polygon) triangle_to_polygon->clear();

  std::vector<std::vector<std::size_t>> polygons;
  for(auto f : faces(in))
  {
    polygons.emplace_back();
    for(auto h : CGAL::halfedges_around_face(halfedge(f, in), in)) polygons.back().push_back(get(index, target(h, in)));
  }
  std::vector<std::size_t> face_of;
  const auto tris = internal::triangulate_faces_near_surface(x, polygons, deviation, true, face_of);
  bool complete = true;
  std::vector<std::size_t> per_face(polygons.size(), 0);
  for(std::size_t t = 0; t < tris.size(); ++t)
  {
    ++per_face[face_of[t]];
    const std::array<out_vertex, 3> tv{out_of[tris[t][0]], out_of[tris[t][1]], out_of[tris[t][2]]};
    const out_face nf = CGAL::Euler::add_face(tv, out);
    if(nf == boost::graph_traits<TriangleMesh>::null_face()) { complete = false; continue; }
    if(triangle_to_polygon) triangle_to_polygon->push_back(face_of[t]);
  }
  for(std::size_t f = 0; f < polygons.size(); ++f)
    if(per_face[f] + 2 != polygons[f].size()) complete = false;
  return complete;
}

/// The shape-only form of `triangulate_tube_mesh()` (documented above).
template <typename PolygonMesh, typename TriangleMesh,
          typename NamedParameters = CGAL::parameters::Default_named_parameters>
bool triangulate_tube_mesh(const PolygonMesh& in, TriangleMesh& out,
                           std::vector<std::size_t>* triangle_to_polygon = nullptr,
                           const NamedParameters& np = CGAL::parameters::default_values())
{
  using CGAL::parameters::choose_parameter;
  using CGAL::parameters::get_parameter;
  using in_vertex = typename boost::graph_traits<PolygonMesh>::vertex_descriptor;
  using out_vertex = typename boost::graph_traits<TriangleMesh>::vertex_descriptor;
  using out_face = typename boost::graph_traits<TriangleMesh>::face_descriptor;

  auto vpm = choose_parameter(get_parameter(np, CGAL::internal_np::vertex_point),
                              get_const_property_map(CGAL::vertex_point, in));
  auto out_vpm = get(CGAL::vertex_point, out);
  using Out_point = typename boost::property_traits<decltype(out_vpm)>::value_type;

  // Vertex correspondence in a dynamic map (no index map is assumed on the input).
  auto to_out = get(CGAL::dynamic_vertex_property_t<out_vertex>(), in);
  for(in_vertex v : vertices(in))
  {
    const out_vertex w = add_vertex(out);
    const auto& p = get(vpm, v);
    put(out_vpm, w, Out_point(p.x(), p.y(), p.z()));
    put(to_out, v, w);
  }
  if(triangle_to_polygon) triangle_to_polygon->clear();

  bool complete = true;
  std::size_t polygon = 0;
  std::vector<std::array<double, 3>> pts;
  std::vector<in_vertex> verts;
  std::vector<std::size_t> ids;
  for(auto f : faces(in))
  {
    pts.clear(); verts.clear(); ids.clear();
    for(auto h : CGAL::halfedges_around_face(halfedge(f, in), in))
    {
      const in_vertex v = target(h, in);
      const auto& p = get(vpm, v);
      verts.push_back(v);
      pts.push_back({CGAL::to_double(p.x()), CGAL::to_double(p.y()), CGAL::to_double(p.z())});
    }
    // Local ids detect repeated vertices within the face.
    for(std::size_t i = 0; i < verts.size(); ++i)
    {
      std::size_t id = i;
      for(std::size_t j = 0; j < i; ++j) if(verts[j] == verts[i]) { id = ids[j]; break; }
      ids.push_back(id);
    }
    const auto tris = internal::triangulate_polygon(pts, ids, [&](std::size_t i, std::size_t j) {
      // An edge of the input, or a diagonal an earlier face already created in `out`.
      return halfedge(verts[i], verts[j], in).second ||
             halfedge(get(to_out, verts[i]), get(to_out, verts[j]), out).second;
    });
    if(tris.size() + 2 != verts.size()) complete = false;
    for(const auto& t : tris)
    {
      const std::array<out_vertex, 3> tv{get(to_out, verts[t[0]]), get(to_out, verts[t[1]]),
                                         get(to_out, verts[t[2]])};
      const out_face nf = CGAL::Euler::add_face(tv, out);
      if(nf == boost::graph_traits<TriangleMesh>::null_face()) { complete = false; continue; }
      if(triangle_to_polygon) triangle_to_polygon->push_back(polygon);
    }
    ++polygon;
  }
  return complete;
}

} // namespace CGAL_tubes

#endif // CGAL_TUBES_TRIANGULATE_TUBE_MESH_H
