// Copyright (c) 2026 CGAL_tubes developers.
// SPDX-License-Identifier: GPL-3.0-or-later

/*!
\ingroup PkgCGAL_tubesConcepts
\cgalConcept

The concept `TriangleDeviation` describes how far a candidate triangle of the output
triangulation strays from the surface the mesh approximates. Given a model,
`CGAL_tubes::triangulate_tube_mesh()` chooses, in every face of a simplex mesh, the diagonals
that follow that surface instead of the best shapes alone (DESIGN section 6: where a concave crease
between two branches runs through a face, the shape-only diagonal may bridge the valley; the
chosen one runs along it), and `CGAL_tubes::validate_tube_mesh()` judges those very triangles.

Points are passed as `std::array<double, 3>` (x, y, z). A deviation is any non-negative measure:
it is only compared with itself, so its unit does not matter (the package's model measures in local
radii). A candidate triangle's deviation is the largest of its three edges' and its interior's.

`edge()` is asked once per pair of polygon vertices, and is where most of the cost goes. Calls may
be concurrent (faces are triangulated in parallel), so every member must be thread-safe for
concurrent const calls.

\cgalHasModel `CGAL_tubes::Ideal_surface_triangle_deviation`

\sa `CGAL_tubes::triangulate_tube_mesh()`
\sa `CGAL_tubes::validate_tube_mesh()`
*/
class TriangleDeviation
{
public:
  /*!
    returns how far the open segment `(a, b)` strays from the surface (0 if it lies in it).
  */
  double edge(const std::array<double, 3>& a, const std::array<double, 3>& b) const;

  /*!
    returns how far the inside of the triangle `(a, b, c)` (its points other than those of its
    sides) strays from the surface.
  */
  double interior(const std::array<double, 3>& a, const std::array<double, 3>& b,
                  const std::array<double, 3>& c) const;

  /*!
    returns the surface's outward unit normal near `p`, or `(0, 0, 0)` where it is unknown.
    A candidate triangle whose normal points against it counts as flipped; where it is unknown,
    flips are judged against the face's Newell normal instead. The surface's normal is needed
    because a face wrapped around a crease corner is too far from planar for its Newell normal to
    tell which side is out.
  */
  std::array<double, 3> normal(const std::array<double, 3>& p) const;
};
