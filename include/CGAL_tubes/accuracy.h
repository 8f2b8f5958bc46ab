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

#include <CGAL/assertions.h>
#include <CGAL/boost/graph/helpers.h>
#include <CGAL/boost/graph/properties.h>

#include <cstddef>

namespace CGAL_tubes {

/*!
  \brief Measures the distances between a triangle mesh and the ideal tube surface in both directions.

  - Mesh to ideal: the mesh's vertices plus `samples_per_direction` points sampled uniformly by
    area on its triangles; distance = |signed distance| to the union of round cones
    (`Ideal_tube_surface::query()`), relative = distance / local radius of the attaining cone.
  - Ideal to mesh: `samples_per_direction` points of `ideal.sample_boundary()`; distance to the mesh
    through a CGAL `AABB_tree` of its triangles, relative = distance / the sample's local radius.
  Samples whose local radius is 0 (cone tips of zero radius) enter the absolute figures only.
  Deterministic for a seed (mesh samples use `seed`, ideal samples `seed + 1`).

  \tparam TriangleMesh a model of `FaceListGraph` whose faces are all triangles (triangulate a
          simplex mesh with `triangulate_tube_mesh()` first), with an internal vertex point map
  \pre `CGAL::is_triangle_mesh(tm)`
*/
template <typename TriangleMesh, typename Kernel>
Tube_accuracy compute_tube_accuracy(const TriangleMesh& tm, const Ideal_tube_surface<Kernel>& ideal,
                                    std::size_t samples_per_direction = 20000, unsigned seed = 0)
{
  CGAL_precondition(CGAL::is_triangle_mesh(tm));
  const auto vpm = get(CGAL::vertex_point, tm);
  return internal::tube_accuracy(tm, vpm, ideal, samples_per_direction, seed);
}

} // namespace CGAL_tubes

#endif // CGAL_TUBES_ACCURACY_H
