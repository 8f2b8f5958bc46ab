// Copyright (c) 2026 CGAL_tubes developers.
// SPDX-License-Identifier: GPL-3.0-or-later

/*!
\ingroup PkgCGALTubesConcepts
\cgalConcept

The concept `ExternalForce` describes the external force F_ext of the deformable model of stage 2
(paper 3.3, `CGAL_tubes::refine_tube_mesh()`): in the law of motion

  P(t+1) = P(t) + (1 - gamma) (P(t) - P(t-1)) + alpha F_int + beta F_ext

it is what pulls each vertex towards the data, while the internal force F_int regularises.
`refine_tube_mesh()` calls it once per vertex and iteration, with the vertex's current position
and normal; the returned vector is scaled by beta (`Refinement_parameters::beta` or
`beta_per_vertex`), bounded with the rest of the step and subject to the refinement's guards.

Below, `Kernel` is the kernel of the points of the refined mesh (the value type of its vertex
point map), whose `FT` is a floating-point type.

\cgalRefines{CopyConstructible}

\cgalHasModel `CGAL_tubes::Centerline_external_force<Kernel>`
\cgalHasModel `CGAL_tubes::Null_external_force<Kernel>`
\cgalHasModel `CGAL_tubes::Segmentation_external_force<Kernel>` (with `begin_iteration()`)
\cgalHasModel any function object (e.g. a lambda) with the call operator below

\sa `CGAL_tubes::refine_tube_mesh()`
\sa `TriangleDeviation` (for the named parameter `output_triangle_deviation` of `refine_tube_mesh()`)
*/
class ExternalForce
{
public:
  /// \name Required operation
  /// @{

  /*!
    Returns the force at a vertex: a displacement towards the data, in mesh units (the model
    scales it by beta, so a force of `q - p` with `q` on the data moves the vertex the fraction
    beta of the way per iteration).

    \param p the current position of the vertex
    \param n its unit normal: the outward normal of the plane of its three neighbours, or the null
           vector when the neighbours are collinear
    \param i its index: the position of the vertex in `vertices(mesh)`, which is also the index of
           the per-vertex vectors of `Refinement_parameters` and of `x` in `begin_iteration()`

    The call operator is const and is called concurrently from several threads when the
    refinement runs in parallel (`Refinement_parameters::parallel` with TBB), so it must be free of
    data races; it must be deterministic for the refinement to be (the sequential and the parallel
    runs are bit-identical for a deterministic force).
  */
  Kernel::Vector_3 operator()(const Kernel::Point_3& p, const Kernel::Vector_3& n, std::size_t i) const;

  /// @}

  /// \name Optional operation
  /// @{

  /*!
    For forces that judge the surface rather than the vertex alone (e.g. the surface fit of
    `Centerline_external_force`): when a force has this member, `refine_tube_mesh()` calls it once
    per iteration, from one thread, before the per-vertex calls of that iteration; what it stores
    (in `mutable` members) the per-vertex calls may then read concurrently. A force without it is
    called per vertex only.

    \param x the positions of every vertex, indexed as `i` above
    \param faces the vertex indices of every face of the mesh, in `faces(mesh)` order, each in
           orientation order
    \param parallel whether the force may use threads itself
  */
  void begin_iteration(const std::vector<Kernel::Point_3>& x,
                       const std::vector<std::vector<std::size_t>>& faces, bool parallel) const;

  /// @}
};
