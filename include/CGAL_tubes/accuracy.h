// Copyright (c) 2026 CGAL_tubes developers.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_TUBES_ACCURACY_H
#define CGAL_TUBES_ACCURACY_H

// Accuracy of a tube mesh against the ideal surface (DESIGN section 7): distances from points
// sampled on the mesh to the union of round cones and from points sampled on that union to the
// mesh, absolute and relative to the local radius. This is what the tests and the benchmark
// measure, and what makes a comparison with other meshers fair (equal accuracy, then size and time).
// This header is the façade: the report is in Tube_accuracy.h, the two directions in
// internal/accuracy_distances.h.

#include <CGAL_tubes/Ideal_tube_surface.h>
#include <CGAL_tubes/Tube_accuracy.h>
#include <CGAL_tubes/internal/accuracy_distances.h>
#include <CGAL_tubes/parameters.h>

#include <CGAL/assertions.h>
#include <CGAL/boost/graph/helpers.h>
#include <CGAL/boost/graph/properties.h>
#include <CGAL/boost/graph/named_params_helper.h>

#include <cstddef>

namespace CGAL_tubes {

/*!
  \brief Measures the distances between a triangle mesh and the ideal tube surface in both directions.

  - Mesh to ideal: the mesh's vertices plus `accuracy_samples` points sampled uniformly by
    area on its triangles; distance = |signed distance| to the union of round cones
    (`Ideal_tube_surface::query()`), relative = distance / local radius of the attaining cone.
  - Ideal to mesh: `accuracy_samples` points of `ideal.sample_boundary()`; distance to the mesh
    through a CGAL `AABB_tree` of its triangles, relative = distance / the sample's local radius.
  Samples whose local radius is 0 (cone tips of zero radius) enter the absolute figures only.
  Deterministic for a seed (mesh samples use `random_seed`, ideal samples `random_seed + 1`).

  \tparam TriangleMesh a model of `FaceListGraph` whose faces are all triangles (triangulate a
          simplex mesh with `triangulate_tube_mesh()` first)
  \param tm the triangle mesh
  \param ideal the ideal surface
  \param np optional named parameters (`CGAL_tubes::parameters::`, chainable with CGAL's):
    - `accuracy_samples` (`std::size_t`): points sampled per direction (default 20000, as
      `Tube_meshing_parameters::accuracy_samples`);
    - `random_seed` (unsigned): the seed of the samples (default 0);
    - `vertex_point_map`: property map of `tm`'s points (default: the internal one).
  \pre `CGAL::is_triangle_mesh(tm)`
*/
template <typename TriangleMesh, typename Kernel, typename NamedParameters = parameters::Default_named_parameters,
          typename = internal::enable_if_named_parameters<NamedParameters>>
Tube_accuracy compute_tube_accuracy(const TriangleMesh& tm, const Ideal_tube_surface<Kernel>& ideal,
                                    const NamedParameters& np = parameters::default_values())
{
  using parameters::choose_parameter;
  using parameters::get_parameter;
  const auto vpm = choose_parameter(get_parameter(np, CGAL::internal_np::vertex_point),
                                    get_const_property_map(CGAL::vertex_point, tm));
  const std::size_t samples = choose_parameter(get_parameter(np, internal_np::accuracy_samples), std::size_t(20000));
  const unsigned seed = choose_parameter(get_parameter(np, CGAL::internal_np::random_seed), 0u);
  return internal::tube_accuracy(tm, vpm, ideal, samples, seed);
}

/*!
  \brief \deprecated The positional form:
  `compute_tube_accuracy(tm, ideal, parameters::accuracy_samples(samples_per_direction).random_seed(seed))`.
*/
template <typename TriangleMesh, typename Kernel>
Tube_accuracy compute_tube_accuracy(const TriangleMesh& tm, const Ideal_tube_surface<Kernel>& ideal,
                                    std::size_t samples_per_direction, unsigned seed = 0)
{
  return internal::tube_accuracy(tm, get(CGAL::vertex_point, tm), ideal, samples_per_direction, seed);
}

} // namespace CGAL_tubes

#endif // CGAL_TUBES_ACCURACY_H
