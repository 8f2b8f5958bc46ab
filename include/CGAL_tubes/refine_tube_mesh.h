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
#include <CGAL_tubes/internal/refine_simplex_mesh.h>
#include <CGAL_tubes/internal/self_intersection.h>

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

/*!
  \brief Returns the three neighbours of the vertex `v` of a 2-simplex mesh in orientation order:
  on an outward-oriented mesh, (P2 - P1) x (P3 - P1) points outward.
  \pre `v` has degree 3.
*/
template <typename PolygonMesh>
std::array<typename boost::graph_traits<PolygonMesh>::vertex_descriptor, 3>
simplex_neighbors(typename boost::graph_traits<PolygonMesh>::vertex_descriptor v, const PolygonMesh& mesh)
{
  return internal::simplex_neighbors(v, mesh);
}

namespace internal {

/// Stage 2 with the model's parameters resolved: reads the maps, the visitor and the output
/// triangulation of `np`, then runs the worker (what every form of `refine_tube_mesh()` calls).
template <typename PolygonMesh, typename ExternalForce, typename NamedParameters>
Refinement_report refine_tube_mesh_impl(PolygonMesh& simplex_mesh, const ExternalForce& force,
                                        const Refinement_parameters& p, const NamedParameters& np)
{
  using CGAL::parameters::choose_parameter;
  using CGAL::parameters::get_parameter;
  using VPM = typename CGAL::GetVertexPointMap<PolygonMesh, NamedParameters>::type;

  VPM vpm = choose_parameter(get_parameter(np, CGAL::internal_np::vertex_point),
                             get_property_map(CGAL::vertex_point, simplex_mesh));
  auto visitor = choose_parameter(get_parameter(np, CGAL::internal_np::visitor), Default_refinement_visitor());
  // Param_not_found when no deviation is given: the shape-only triangulation is the output.
  const auto deviation = get_parameter(np, internal_np::output_triangle_deviation);
  const Allowed_self_intersections allowed(
    choose_parameter(get_parameter(np, internal_np::allowed_self_intersections), Allowed_self_intersections()));
  return refine_simplex_mesh(simplex_mesh, vpm, force, p, visitor, deviation, allowed);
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
      is copied;
    - `allowed_self_intersections(f)`: `f(a, b)`, for two polygons `a` <= `b` given by their
      positions in `faces(simplex_mesh)` (`a == b`: two triangles of one polygon), says whether
      their triangles may intersect (where the
      input's own tubes overlap, to be resolved by a union afterwards); the self-intersection
      checks then count only the other pairs, so such a mesh is refined instead of handed back
      unmoved. A callable convertible to `std::function<bool(std::size_t, std::size_t)>`, copied,
      called from one thread, a few thousand times per check: make it a cheap lookup (default:
      none, every intersection counts).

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
  when the input already self-intersects, `report.input_self_intersects` is set, nothing moves and
  `report.valid` is false. With `allowed_self_intersections`, "self-intersection" means everywhere
  "intersection of a pair that is not allowed": an input whose only intersections are allowed is
  refined, every returned state has no other, and `report.initial_allowed_intersections` /
  `allowed_intersections` count the allowed polygon pairs before and after (a degenerate
  triangle is never allowed). All of it is counted in the report.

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
