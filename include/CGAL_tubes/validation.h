// Copyright (c) 2026 CGAL_tubes developers.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_TUBES_VALIDATION_H
#define CGAL_TUBES_VALIDATION_H

// Validation of every output (DESIGN section 6): the guarantees we sell -- closed, manifold, simplex
// (degree 3), one component per tree of the genus its cycles give (0 for a tree), no
// self-intersection, outward, no degenerate face --
// checked with CGAL's own predicates, unconditionally (not asserts), and reported figure by figure.
// This header is the façade: the report is in Tube_mesh_validation.h, one function per check in
// internal/validation_checks.h.

#include <CGAL_tubes/Tube_mesh_validation.h>
#include <CGAL_tubes/internal/polygon_triangulation.h>
#include <CGAL_tubes/internal/validation_checks.h>
#include <CGAL_tubes/parameters.h>

#include <CGAL/boost/graph/named_params_helper.h>
#include <CGAL/Named_function_parameters.h>

#include <cstddef>
#include <type_traits>
#include <vector>

namespace CGAL_tubes {

/*!
  \brief Validates a simplex mesh as DESIGN section 6 requires and returns the report.

  Every check is computed unconditionally (none is an assertion), on the polygon mesh for the
  combinatorial ones and on its triangulation without new vertices (`triangulate_tube_mesh()`) for
  self-intersection, orientation and degeneracy. When `CGAL::is_valid_polygon_mesh` fails only
  because of a non-manifold vertex (sound pointers), the other checks still run and locate it; when
  the pointers themselves are broken, nothing else is evaluated. Orientation is evaluated only for
  a closed, manifold mesh whose triangulation is complete. Note that `PMP::self_intersections` reports a degenerate triangle as intersecting
  itself, so a degenerate face also fails the self-intersection check.

  \tparam PolygonMesh a model of `FaceListGraph` (e.g. `Surface_mesh`, `Polyhedron_3`)
  \param pm the simplex mesh
  \param expected_components the number of trees (connected components) of the centerline, one
         closed surface each
  \param np optional named parameters (`CGAL_tubes::parameters::`, chainable with CGAL's):
    - `triangle_deviation(d)`: the `TriangleDeviation` the output triangulation follows, as given
      to `triangulate_tube_mesh()`: the checks then see the very triangles that were output
      (default: none, the shape-only triangulation); it is copied;
    - `vertex_point_map`: property map of `pm`'s points (default: the internal one);
    - `geom_traits`: the kernel of the checks (default: the points' kernel);
    - `expected_genera`: a `std::vector<long long>`, the genus of each closed surface, one per
      tree (its cycle rank `Centerline_topology::Tree::cycle_rank`); compared as a multiset with
      the components' genera (default: every component a sphere, genus 0).
  \note `does_self_intersect` is only trustworthy with exact predicates: with a kernel whose
        predicates are inexact (`Simple_cartesian<double>`), the self-intersection check runs on a
        copy of the triangulation in `Exact_predicates_inexact_constructions_kernel` (the same
        doubles); the degeneracy and orientation checks use the given kernel.
*/
template <typename PolygonMesh, typename NamedParameters = parameters::Default_named_parameters,
          typename = internal::enable_if_named_parameters<NamedParameters>>
Tube_mesh_validation validate_tube_mesh(const PolygonMesh& pm, std::size_t expected_components,
                                        const NamedParameters& np = parameters::default_values())
{
  using parameters::choose_parameter;
  using parameters::get_parameter;
  using GT = typename CGAL::GetGeomTraits<PolygonMesh, NamedParameters>::type;
  const GT gt = choose_parameter<GT>(get_parameter(np, CGAL::internal_np::geom_traits));
  const auto vpm = choose_parameter(get_parameter(np, CGAL::internal_np::vertex_point),
                                    get_const_property_map(CGAL::vertex_point, pm));
  const std::vector<long long> genera =
    choose_parameter(get_parameter(np, internal_np::expected_genera), std::vector<long long>());
  // A copy of the given deviation, or Param_not_found: then the shape-only triangulation.
  const auto deviation = get_parameter(np, internal_np::triangle_deviation);
  if constexpr(std::is_same<std::decay_t<decltype(deviation)>, CGAL::internal_np::Param_not_found>::value)
    return internal::run_validation_checks(pm, expected_components, internal::No_triangle_deviation(), vpm, gt, nullptr,
                                           genera);
  else
    return internal::run_validation_checks(pm, expected_components, deviation, vpm, gt, nullptr, genera);
}

/*!
  \brief \deprecated The form before named parameters:
  `validate_tube_mesh(pm, expected_components, np.triangle_deviation(deviation))`.
*/
template <typename PolygonMesh, typename Deviation,
          typename NamedParameters = CGAL::parameters::Default_named_parameters,
          typename = std::enable_if_t<internal::is_triangle_deviation<Deviation>::value>>
Tube_mesh_validation validate_tube_mesh(const PolygonMesh& pm, std::size_t expected_components,
                                        const Deviation& deviation,
                                        const NamedParameters& np = CGAL::parameters::default_values())
{
  using CGAL::parameters::choose_parameter;
  using CGAL::parameters::get_parameter;
  using GT = typename CGAL::GetGeomTraits<PolygonMesh, NamedParameters>::type;
  const GT gt = choose_parameter<GT>(get_parameter(np, CGAL::internal_np::geom_traits));
  const auto vpm = choose_parameter(get_parameter(np, CGAL::internal_np::vertex_point),
                                    get_const_property_map(CGAL::vertex_point, pm));
  return internal::run_validation_checks(pm, expected_components, deviation, vpm, gt);
}

} // namespace CGAL_tubes

#endif // CGAL_TUBES_VALIDATION_H
