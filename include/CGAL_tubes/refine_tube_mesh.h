// Copyright (c) 2026 CGAL_tubes developers.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_TUBES_REFINE_TUBE_MESH_H
#define CGAL_TUBES_REFINE_TUBE_MESH_H

// Stage 2 of the pipeline (paper 3.3, DESIGN.md section 5): the simplex mesh as a deformable model
// (Delingette 1999). Only vertex positions move; the topology of the input never changes.
// This is the facade: it reads the mesh and the named parameters once and hands plain arrays to the
// worker, internal/Deformable_simplex_model.h (the law of motion is in
// internal/simplex_law_of_motion.h, the guards in internal/refinement_guards.h).

#include <CGAL_tubes/Refinement_parameters.h>
#include <CGAL_tubes/parameters.h>
#include <CGAL_tubes/internal/Deformable_simplex_model.h>
#include <CGAL_tubes/triangulate_tube_mesh.h>

#include <CGAL/Kernel_traits.h>
#include <CGAL/boost/graph/helpers.h>
#include <CGAL/boost/graph/iterator.h>
#include <CGAL/boost/graph/named_params_helper.h>
#include <CGAL/Named_function_parameters.h>

#include <boost/graph/graph_traits.hpp>

#include <array>
#include <cstddef>
#include <stdexcept>
#include <type_traits>
#include <utility>
#include <vector>

namespace CGAL_tubes {

namespace internal {

/*!
  \brief The triangulations the refinement's checks judge (the `Triangulations` parameter of
  `Refinement_checks`): the output's, `triangulate_tube_mesh()` with the deviation given by the
  named parameter `output_triangle_deviation` (shape-only when `Deviation` is
  `CGAL::internal_np::Param_not_found`, i.e. none was given), and the shape-only one.
*/
template <typename Deviation>
struct Refinement_triangulations
{
  Deviation deviation;

  template <typename PolygonMesh, typename TriangleMesh>
  bool output(const PolygonMesh& in, TriangleMesh& out, std::vector<std::size_t>* triangle_to_polygon) const
  {
    if constexpr(std::is_same<Deviation, CGAL::internal_np::Param_not_found>::value)
      return triangulate_tube_mesh(in, out, triangle_to_polygon);
    else
      return triangulate_tube_mesh(in, out, deviation, triangle_to_polygon);
  }

  template <typename PolygonMesh, typename TriangleMesh>
  bool shape_only(const PolygonMesh& in, TriangleMesh& out, std::vector<std::size_t>* triangle_to_polygon) const
  {
    return triangulate_tube_mesh(in, out, triangle_to_polygon);
  }
};

} // namespace internal

/*!
  \brief Returns the three neighbours of the vertex `v` of a 2-simplex mesh in orientation order:
  on an outward-oriented mesh, (P2 - P1) x (P3 - P1) points outward.
  \pre `v` has degree 3.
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

namespace internal {

/// The simplex mesh as the model sees it: plain arrays indexed in the order of `vertices(mesh)`.
template <typename Point_3>
struct Simplex_mesh_arrays
{
  std::vector<Point_3> points;
  std::vector<std::array<std::size_t, 3>> neighbors; // in orientation order (`simplex_neighbors()`)
  std::vector<std::vector<std::size_t>> faces;       // in `faces(mesh)` order
};

/*!
  \brief Reads `mesh` into arrays, and its vertices into `verts`, in the order of `vertices(mesh)`:
  the index the force and the per-vertex parameter vectors see.
  \throw std::invalid_argument if the mesh has a border or a vertex not of degree 3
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

} // namespace internal

namespace internal {

/// Stage 2 with the model's parameters resolved: what every form of `refine_tube_mesh()` calls;
/// `np` gives the maps, the visitor and the output triangulation.
template <typename PolygonMesh, typename ExternalForce, typename NamedParameters>
Refinement_report refine_tube_mesh_impl(PolygonMesh& simplex_mesh, const ExternalForce& force,
                                        const Refinement_parameters& p, const NamedParameters& np)
{
  using CGAL::parameters::choose_parameter;
  using CGAL::parameters::get_parameter;
  using VPM = typename CGAL::GetVertexPointMap<PolygonMesh, NamedParameters>::type;
  using Point_3 = typename boost::property_traits<VPM>::value_type;
  using K = typename CGAL::Kernel_traits<Point_3>::Kernel;
  using vertex_descriptor = typename boost::graph_traits<PolygonMesh>::vertex_descriptor;

  VPM vpm = choose_parameter(get_parameter(np, CGAL::internal_np::vertex_point),
                             get_property_map(CGAL::vertex_point, simplex_mesh));
  auto visitor = choose_parameter(get_parameter(np, CGAL::internal_np::visitor),
                                  Default_refinement_visitor());
  // Param_not_found when no deviation is given: the shape-only triangulation is the output.
  const auto deviation = get_parameter(np, internal_np::output_triangle_deviation);
  using Triangulations = Refinement_triangulations<std::decay_t<decltype(deviation)>>;

  std::vector<vertex_descriptor> verts;
  Simplex_mesh_arrays<Point_3> a = simplex_mesh_arrays(simplex_mesh, vpm, verts);
  if(verts.empty())
  {
    Refinement_report empty;
    empty.converged = true; // nothing to move
    return empty;
  }
  Deformable_simplex_model<K, Triangulations> model(std::move(a.points), std::move(a.neighbors),
                                                    std::move(a.faces), Triangulations{deviation});
  Refinement_report report = model.run(force, p, visitor);
  for(std::size_t i = 0; i < verts.size(); ++i) put(vpm, verts[i], model.positions()[i]);
  return report;
}

} // namespace internal

/*!
  \brief Refines a closed 2-simplex mesh with the deformable model of paper 3.3 (DESIGN.md 5),
  moving its vertices only.

  \tparam PolygonMesh a model of `MutableFaceGraph`: closed, every vertex of degree 3, outward oriented
  \tparam ExternalForce a model of the `ExternalForce` concept (doc/Concepts/ExternalForce.h): a
          callable `Vector_3 operator()(const Point_3& p, const Vector_3& n, std::size_t i) const`,
          with `i` the position of the vertex in `vertices(mesh)`; it must be safe to call
          concurrently when TBB is on.
  \param simplex_mesh the mesh to refine, modified in place
  \param force the external force
  \param np optional named parameters (`CGAL_tubes::parameters::`, chainable with CGAL's), with
         `p` the resulting `Refinement_parameters`:
    - `refinement_parameters(Refinement_parameters)`: every parameter of the model at once
      (default: `Refinement_parameters()`, whose members state and explain each default; the
      pipeline uses the same);
    - `number_of_iterations` (`p.iterations`), `alpha`, `beta`, `gamma`, `rigidity`,
      `keep_min_angle` (`p.*`): each overrides its member (default: the seed's);
    - `vertex_point_map`: read/write property map of the points (default: the internal one);
    - `visitor`: a callable taking a `const Refinement_iteration_stats&` after each iteration;
      when it returns `bool`, `false` stops the refinement (default: none);
    - `output_triangle_deviation(d)`: the caller will output
      `triangulate_tube_mesh(mesh, out, parameters::triangle_deviation(d))`, whose diagonals
      follow a surface, so the self-intersection checks judge those triangles (default: the
      shape-only `triangulate_tube_mesh(mesh, out)`). `d` is a model of `TriangleDeviation` and
      is copied.

  Guarantees: the topology is unchanged; each step is bounded by `p.max_step_fraction` of the mean
  length of the vertex's edges; where a step would fold a face (its vector area turning by more
  than 90 degrees, or a fan triangle that agreed with its face turning over), the steps of that
  face's vertices are halved, up to four times, then cancelled (the rest of the mesh moves on), and a
  vertex held back three iterations in a row is pinned for the rest of the run; every
  `p.check_every` iterations and at the end, the output triangulation (see
  `output_triangle_deviation`) is tested with `CGAL::Polygon_mesh_processing::does_self_intersect`
  on a kernel with exact predicates (the points' own kernel when its predicates are exact, else
  Epick), and a failing state is replaced by the last state that passed (all later steps are then
  halved). So an input whose triangulation is free of self-intersections is returned free of them;
  when the input already self-intersects, `report.input_self_intersects` is set, the
  self-intersection guard is skipped and `report.valid` is false. All of it is counted in the report.

  Determinism: every vertex's new position depends only on the previous state, so the TBB run
  (`CGAL_TUBES_HAS_TBB`, `p.parallel`) is bit-identical to the sequential one.

  \throw std::invalid_argument if a vertex does not have degree 3, the mesh has a border, or a
         per-vertex parameter vector has the wrong size.
*/
template <typename PolygonMesh, typename ExternalForce,
          typename NamedParameters = parameters::Default_named_parameters,
          typename = internal::enable_if_named_parameters<NamedParameters>>
Refinement_report refine_tube_mesh(PolygonMesh& simplex_mesh, const ExternalForce& force,
                                   const NamedParameters& np = parameters::default_values())
{
  Refinement_parameters p = internal::seed_parameters<Refinement_parameters>(np, internal_np::refinement_parameters);
  internal::override_with(np, CGAL::internal_np::number_of_iterations, p.iterations);
  internal::override_with(np, internal_np::alpha, p.alpha);
  internal::override_with(np, internal_np::beta, p.beta);
  internal::override_with(np, internal_np::gamma, p.gamma);
  internal::override_with(np, internal_np::rigidity, p.rigidity);
  internal::override_with(np, internal_np::keep_min_angle, p.keep_min_angle);
  return internal::refine_tube_mesh_impl(simplex_mesh, force, p, np);
}

/*!
  \brief \deprecated The form before named parameters for the model:
  `refine_tube_mesh(mesh, force, parameters::refinement_parameters(p)...)`; `np` gives the maps,
  the visitor and the output triangulation only.
*/
template <typename PolygonMesh, typename ExternalForce,
          typename NamedParameters = CGAL::parameters::Default_named_parameters>
Refinement_report refine_tube_mesh(PolygonMesh& simplex_mesh, const ExternalForce& force,
                                   const Refinement_parameters& p,
                                   const NamedParameters& np = CGAL::parameters::default_values())
{
  return internal::refine_tube_mesh_impl(simplex_mesh, force, p, np);
}

} // namespace CGAL_tubes

#endif // CGAL_TUBES_REFINE_TUBE_MESH_H
