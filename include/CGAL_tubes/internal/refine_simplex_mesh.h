// Copyright (c) 2026 CGAL_tubes developers.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_TUBES_INTERNAL_REFINE_SIMPLEX_MESH_H
#define CGAL_TUBES_INTERNAL_REFINE_SIMPLEX_MESH_H

// Stage 2 (paper 3.3, DESIGN.md 5) from a mesh to a mesh, the worker of `refine_tube_mesh()`:
// the mesh is read once into plain arrays for `Deformable_simplex_model`, and the moved positions
// are written back. The pipeline (internal/Tube_mesher.h) calls it directly.

#include <CGAL_tubes/Refinement_parameters.h>
#include <CGAL_tubes/internal/Deformable_simplex_model.h>
#include <CGAL_tubes/internal/output_triangulation.h>
#include <CGAL_tubes/internal/self_intersection.h>

#include <CGAL/Kernel_traits.h>
#include <CGAL/boost/graph/helpers.h>
#include <CGAL/boost/graph/iterator.h>
#include <CGAL/boost/graph/named_params_helper.h>

#include <boost/graph/graph_traits.hpp>
#include <boost/property_map/property_map.hpp>

#include <array>
#include <cstddef>
#include <stdexcept>
#include <utility>
#include <vector>

namespace CGAL_tubes {
namespace internal {

/*
  The three neighbours of the vertex `v` of a 2-simplex mesh in orientation order (see the public
  `simplex_neighbors()`): on an outward-oriented mesh, (P2 - P1) x (P3 - P1) points outward.
*/
template <typename PolygonMesh>
std::array<typename boost::graph_traits<PolygonMesh>::vertex_descriptor, 3>
simplex_neighbors(typename boost::graph_traits<PolygonMesh>::vertex_descriptor v, const PolygonMesh& mesh)
{
  // halfedges_around_target visits the incoming halfedges clockwise seen from outside
  // (h, opposite(next(h)), ...), so the second and third are swapped.
  const auto h0 = halfedge(v, mesh);
  const auto h1 = opposite(next(h0, mesh), mesh);
  const auto h2 = opposite(next(h1, mesh), mesh);
  return {{source(h0, mesh), source(h2, mesh), source(h1, mesh)}};
}

/// The simplex mesh as the model sees it: plain arrays indexed in the order of `vertices(mesh)`.
template <typename Point_3>
struct Simplex_mesh_arrays
{
  std::vector<Point_3> points;
  std::vector<std::array<std::size_t, 3>> neighbors; // in orientation order (`simplex_neighbors()`)
  std::vector<std::vector<std::size_t>> faces;       // in `faces(mesh)` order
};

/*
  Reads `mesh` into arrays, and its vertices into `verts`, in the order of `vertices(mesh)`: the
  index the force and the per-vertex parameter vectors see.
  Throws std::invalid_argument if the mesh has a border or a vertex not of degree 3.
*/
template <typename PolygonMesh, typename VertexPointMap>
Simplex_mesh_arrays<typename boost::property_traits<VertexPointMap>::value_type>
simplex_mesh_arrays(const PolygonMesh& mesh, VertexPointMap vpm,
                    std::vector<typename boost::graph_traits<PolygonMesh>::vertex_descriptor>& verts)
{
  using vertex_descriptor = typename boost::graph_traits<PolygonMesh>::vertex_descriptor;
  Simplex_mesh_arrays<typename boost::property_traits<VertexPointMap>::value_type> a;
  const auto vindex = CGAL::get_initialized_vertex_index_map(mesh);
  verts.clear();
  for(vertex_descriptor v : vertices(mesh)) { verts.push_back(v); a.points.push_back(get(vpm, v)); }
  std::vector<std::size_t> pos(verts.size());
  for(std::size_t i = 0; i < verts.size(); ++i) pos[get(vindex, verts[i])] = i;

  for(auto h : halfedges(mesh))
    if(is_border(h, mesh))
      throw std::invalid_argument("refine_tube_mesh: the simplex mesh must be closed");
  a.neighbors.resize(verts.size());
  for(std::size_t i = 0; i < verts.size(); ++i)
  {
    if(CGAL::halfedges_around_target(verts[i], mesh).size() != 3)
      throw std::invalid_argument("refine_tube_mesh: every vertex of a 2-simplex mesh has degree 3");
    const auto q = simplex_neighbors(verts[i], mesh);
    for(int j = 0; j < 3; ++j) a.neighbors[i][j] = pos[get(vindex, q[j])];
  }
  for(auto f : faces(mesh))
  {
    a.faces.emplace_back();
    for(vertex_descriptor v : CGAL::vertices_around_face(halfedge(f, mesh), mesh))
      a.faces.back().push_back(pos[get(vindex, v)]);
  }
  return a;
}

/*
  Refines the closed 2-simplex mesh `mesh` (points in `vpm`, read and written) with the deformable
  model (paper 3.3), the contract of `refine_tube_mesh()`: `visitor` is called after each
  iteration, and the self-intersection checks judge the output triangulation near
  `output_deviation` (a model of `TriangleDeviation`, or `CGAL::internal_np::Param_not_found` for
  the shape-only one; see `Output_deviation`). The checks accept the intersections of the polygon
  pairs (in `faces(mesh)` order) that `allowed` allows (empty: none, the checks of the input too).
*/
template <typename PolygonMesh, typename VertexPointMap, typename ExternalForce, typename Visitor, typename Deviation>
Refinement_report refine_simplex_mesh(PolygonMesh& mesh, VertexPointMap vpm, const ExternalForce& force,
                                      const Refinement_parameters& p, Visitor visitor, const Deviation& output_deviation,
                                      const Allowed_self_intersections& allowed = Allowed_self_intersections())
{
  using Point_3 = typename boost::property_traits<VertexPointMap>::value_type;
  using K = typename CGAL::Kernel_traits<Point_3>::Kernel;
  using vertex_descriptor = typename boost::graph_traits<PolygonMesh>::vertex_descriptor;

  std::vector<vertex_descriptor> verts;
  Simplex_mesh_arrays<Point_3> a = simplex_mesh_arrays(mesh, vpm, verts);
  if(verts.empty())
  {
    Refinement_report empty;
    empty.converged = true; // nothing to move
    return empty;
  }
  Deformable_simplex_model<K, Deviation> model(std::move(a.points), std::move(a.neighbors), std::move(a.faces),
                                               Output_deviation<Deviation>{output_deviation}, allowed);
  Refinement_report report = model.run(force, p, visitor);
  for(std::size_t i = 0; i < verts.size(); ++i) put(vpm, verts[i], model.positions()[i]);
  return report;
}

} // namespace internal
} // namespace CGAL_tubes

#endif // CGAL_TUBES_INTERNAL_REFINE_SIMPLEX_MESH_H
