// Copyright (c) 2026 CGAL_tubes developers.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_TUBES_INTERNAL_OUTPUT_TRIANGULATION_H
#define CGAL_TUBES_INTERNAL_OUTPUT_TRIANGULATION_H

// The triangulation of a polygon mesh without new vertices (DESIGN section 6), from a mesh into a
// mesh: the workers of `triangulate_tube_mesh()`, and `triangulate_output()`, the one place that
// says which of them makes the output (shape-only, or near a surface given a `TriangleDeviation`).

#include <CGAL_tubes/internal/polygon_triangulation.h>
#include <CGAL_tubes/internal/surface_triangulation.h>

#include <CGAL/boost/graph/Euler_operations.h>
#include <CGAL/boost/graph/helpers.h>
#include <CGAL/boost/graph/iterator.h>
#include <CGAL/boost/graph/properties.h>
#include <CGAL/Dynamic_property_map.h>
#include <CGAL/Named_function_parameters.h>
#include <CGAL/number_utils.h>

#include <boost/graph/graph_traits.hpp>
#include <boost/property_map/property_map.hpp>

#include <array>
#include <cstddef>
#include <vector>

namespace CGAL_tubes {
namespace internal {

/*
  Adds the vertices of `in` to `out` in `vertices(in)` order, with the points of `vpm` (converted
  by the output point's constructor from x(), y(), z()), and calls `visit(v, w, p)` for each input
  vertex v, its copy w and its point p.
*/
template <typename PolygonMesh, typename VPM, typename TriangleMesh, typename Visit>
void copy_vertices_in_order(const PolygonMesh& in, const VPM& vpm, TriangleMesh& out, const Visit& visit)
{
  using out_vertex = typename boost::graph_traits<TriangleMesh>::vertex_descriptor;
  auto out_vpm = get(CGAL::vertex_point, out);
  using Out_point = typename boost::property_traits<decltype(out_vpm)>::value_type;
  for(auto v : vertices(in))
  {
    const out_vertex w = add_vertex(out);
    const auto& p = get(vpm, v);
    put(out_vpm, w, Out_point(p.x(), p.y(), p.z()));
    visit(v, w, p);
  }
}

/*
  The triangulation near a surface (`triangulate_tube_mesh()` with a deviation): the faces go to
  `triangulate_faces_near_surface()` as plain arrays, the triangles come back into `out`.
*/
template <typename PolygonMesh, typename VPM, typename TriangleMesh, typename Deviation>
bool triangulate_polygon_mesh_near_surface(const PolygonMesh& in, const VPM& vpm, TriangleMesh& out,
                                           const Deviation& deviation, std::vector<std::size_t>* triangle_to_polygon)
{
  using out_vertex = typename boost::graph_traits<TriangleMesh>::vertex_descriptor;
  using out_face = typename boost::graph_traits<TriangleMesh>::face_descriptor;

  // Plain arrays for the per-face programmes: vertex i is the i-th of vertices(in), as in `out`.
  auto index = get(CGAL::dynamic_vertex_property_t<std::size_t>(), in);
  std::vector<std::array<double, 3>> x;
  std::vector<out_vertex> out_of;
  copy_vertices_in_order(in, vpm, out, [&](auto v, out_vertex w, const auto& p) {
    put(index, v, x.size());
    x.push_back({CGAL::to_double(p.x()), CGAL::to_double(p.y()), CGAL::to_double(p.z())});
    out_of.push_back(w);
  });
  if(triangle_to_polygon) triangle_to_polygon->clear();

  std::vector<std::vector<std::size_t>> polygons;
  for(auto f : faces(in))
  {
    polygons.emplace_back();
    for(auto h : CGAL::halfedges_around_face(halfedge(f, in), in)) polygons.back().push_back(get(index, target(h, in)));
  }
  std::vector<std::size_t> face_of;
  const auto tris = triangulate_faces_near_surface(x, polygons, deviation, true, face_of);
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

/*
  The shape-only triangulation (`triangulate_tube_mesh()` without a deviation): face after face,
  each diagonal forbidden that is an edge of `in` or that an earlier face already created in `out`.
*/
template <typename PolygonMesh, typename VPM, typename TriangleMesh>
bool triangulate_polygon_mesh_for_shape(const PolygonMesh& in, const VPM& vpm, TriangleMesh& out,
                                        std::vector<std::size_t>* triangle_to_polygon)
{
  using in_vertex = typename boost::graph_traits<PolygonMesh>::vertex_descriptor;
  using out_vertex = typename boost::graph_traits<TriangleMesh>::vertex_descriptor;
  using out_face = typename boost::graph_traits<TriangleMesh>::face_descriptor;

  // Vertex correspondence in a dynamic map (no index map is assumed on the input).
  auto to_out = get(CGAL::dynamic_vertex_property_t<out_vertex>(), in);
  copy_vertices_in_order(in, vpm, out, [&](in_vertex v, out_vertex w, const auto&) { put(to_out, v, w); });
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
    const auto tris = triangulate_polygon(pts, ids, [&](std::size_t i, std::size_t j) {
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

/*
  The output triangulation of `in` (DESIGN section 6), the one decision of which triangulation the
  package outputs: near the surface `*deviation` measures when `deviation` is given, for shape
  alone when it is null or omitted (a literal `nullptr` does not deduce a type: omit it instead).
  Vertex i of `out` is the i-th of `vertices(in)`; `triangle_to_polygon` (if not null) receives
  each triangle's polygon index in `faces(in)` order. Returns true if every k-gon gave its k - 2
  triangles. The pipeline, the refinement's checks and the validation call
  this with the deviation the output uses, so they all judge the very triangles that are output.
*/
template <typename PolygonMesh, typename VPM, typename TriangleMesh, typename Deviation = No_triangle_deviation>
bool triangulate_output(const PolygonMesh& in, const VPM& vpm, TriangleMesh& out,
                        std::vector<std::size_t>* triangle_to_polygon, const Deviation* deviation = nullptr)
{
  return deviation ? triangulate_polygon_mesh_near_surface(in, vpm, out, *deviation, triangle_to_polygon)
                   : triangulate_polygon_mesh_for_shape(in, vpm, out, triangle_to_polygon);
}

/*
  The deviation the output triangulation follows, in the form `triangulate_output()` takes it
  (`get()`): a copy of a model of `TriangleDeviation`, or none (a null pointer: the shape-only
  triangulation) for `CGAL::internal_np::Param_not_found`, what the named parameter
  `output_triangle_deviation` reads as when it is not given.
*/
template <typename Deviation>
struct Output_deviation
{
  Deviation deviation;
  const Deviation* get() const { return &deviation; }
};

/// The marker of the shape-only output for `Output_deviation` and the stage-2 worker.
using Shape_only_output = CGAL::internal_np::Param_not_found;

template <>
struct Output_deviation<Shape_only_output>
{
  Output_deviation() = default;
  explicit Output_deviation(Shape_only_output) {}
  const No_triangle_deviation* get() const { return nullptr; }
};

} // namespace internal
} // namespace CGAL_tubes

#endif // CGAL_TUBES_INTERNAL_OUTPUT_TRIANGULATION_H
