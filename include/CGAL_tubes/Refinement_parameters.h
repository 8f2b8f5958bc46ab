// Copyright (c) 2026 CGAL_tubes developers.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_TUBES_REFINEMENT_PARAMETERS_H
#define CGAL_TUBES_REFINEMENT_PARAMETERS_H

// The parameters and the report of stage 2 (paper 3.3, `refine_tube_mesh()`), apart from the
// algorithm so that the pipeline's parameters and the internal model can use them alone.

#include <CGAL_tubes/internal/json.h>

#include <CGAL/Named_function_parameters.h>

#include <array>
#include <cstddef>
#include <ostream>
#include <vector>

namespace CGAL_tubes {

/*!
  \brief Sets the deformable model of stage 2 (paper 3.3, DESIGN.md 5).

  The defaults are those of the pipeline (`make_tube_mesh()`, the command line), measured on the
  furcation suite with the initial mesh already on the ideal surface (doc/benchmarks.md): the data
  force leads (alpha 0, beta 0.5, gamma 0.4), at most 100 iterations, and no triangle gets thinner
  than stage 1's (`keep_min_angle`). Each member says why.

  A generic deformable model (a mesh far from its data, no ideal surface to fit) wants the internal
  force instead: sweeps over alpha, beta, gamma, rigidity on a perturbed simplex sphere of 320
  vertices, a bumpy sphere and a straight simplex tube of radius 0.8 pulled to the ideal radius 1
  (test/test_refinement.cpp, `generic_model_parameters()`) found alpha = 0.5, beta = 0.2,
  gamma = 0.65, rigidity = 1 fastest on the sphere (about 25 iterations to a displacement below
  1e-3 edge lengths), bringing the tube to radius 1 within 1e-4 in its middle, clear of the
  stability limit.

  Stability: on a honeycomb the stiffest mode of the shape force is the "checkerboard" (alternate
  vertices up and down); for rigidity 1 its gain is about 3 alpha per iteration, so with the
  inertia 1 - gamma the iteration is stable for alpha < 2 (2 - gamma) / 3 (0.9 at gamma = 0.65).
  Larger rigidities are more forgiving (gain about 1.2 alpha for rigidity 2). Beyond the limit the
  surface crumples; the safety checks still prevent folds and self-intersections.
*/
struct Refinement_parameters
{
  /*!
    Weight alpha of the internal (regularising) force; see the stability note above. Default 0:
    with the initial mesh already on the ideal surface, Delingette's internal force trades
    accuracy for smoothness at every weight tried on the furcation suite (0.01 to 0.5), so the
    data force leads (a generic model: 0.5).
  */
  double alpha = 0.0;
  /*!
    Weight beta of the external (data) force: the fraction of the way to the data a vertex moves
    per step. Default 0.5 with inertia 0.6 (gamma 0.4): with the surface fit, whose step cannot
    overshoot on smooth modes, every fixture of the furcation suite converges within 50
    iterations; at 0.3 / 0.65 three of them do not (a generic model: 0.2).
  */
  double beta = 0.5;
  /// Damping gamma in [0, 1]: the inertia term is (1 - gamma)(P(t) - P(t-1)). Default 0.4, see
  /// `beta` (Delingette's, for a generic model: 0.65).
  double gamma = 0.4;
  /*!
    Neighbourhood size for the target simplex angle phi~: the unweighted mean of phi over every
    vertex at graph distance <= `rigidity` from the vertex (0 = the vertex alone, so phi~ = phi and
    the shape force only reacts to the metric change d -> d~; 1 = itself and its three neighbours;
    2 = up to ten vertices; ...). Larger values smooth the curvature at a larger scale.
  */
  std::size_t rigidity = 1;
  /// Target metric parameters eps~ (barycentric, summing to 1); (1/3,1/3,1/3) spaces vertices evenly.
  std::array<double, 3> target_metric{{1.0 / 3, 1.0 / 3, 1.0 / 3}};
  /*!
    Maximal number of iterations (the paper runs 10 to 40; 0 skips stage 2). Default 100, stopping
    at convergence: about 20 on the furcation suite, up to 81 on the random trees, where
    self-intersection checks restored a state and halved the steps.
  */
  std::size_t iterations = 100;
  /// Convergence: stop when the largest displacement of an iteration is below
  /// `tolerance` times the mean edge length of the mesh.
  double tolerance = 1e-3;
  /*!
    Local convergence: a vertex whose displacement stayed below `tolerance` times the mean edge
    length for this many iterations in a row, with no vertex of its faces moving more than that in
    the last one, stands still until one of them does (`internal::Local_settling`); the run's work
    then follows the part of the mesh still moving. Default 3: a vertex settles only after passing
    the global convergence test three times on its own (0: off, every vertex moves until the run
    ends).
  */
  std::size_t settle_iterations = 3;
  /// Each vertex moves at most this fraction of the mean length of its three edges per iteration.
  double max_step_fraction = 0.2;
  /*!
    The output triangulation is tested for self-intersections every `check_every` iterations and
    always at the end (0 = only at the end); folds are tested at every iteration. A full check costs
    about 30 iterations (about 15 ms for 5000 vertices), hence 10: the checks then cost about as
    much as the iterations, and a failed check loses at most 10 iterations.
  */
  std::size_t check_every = 10;
  /*!
    When a check fails, first put back only the vertices around the intersecting triangles (and
    halve their later steps), keeping that state if it passes a second check; false: always put
    back the whole mesh and halve every later step.
  */
  bool local_restores = true;
  /// Optional per-vertex alpha / beta, indexed like `vertices(mesh)` (empty = the uniform value).
  std::vector<double> alpha_per_vertex, beta_per_vertex;
  /*!
    Never lower the smallest angle of the output triangulation below the input's: at every
    iteration, the vertices of a face whose fattest triangulation would get thinner than that (and
    than it is) have their steps halved like those of a folding face; after the last iteration,
    vertices of triangles still thinner (the whole mesh's triangulation may forbid a face's best
    diagonal) are moved back towards their input positions. Default true: triangle quality not
    worse than stage 1's (the refinement issue's acceptance); false for a generic model.
  */
  bool keep_min_angle = true;
  /// When false the normal part of F_int is dropped (only the tangential, metric part acts).
  bool use_normal_internal_force = true;
  /// Compute forces with TBB when available (`CGAL_TUBES_HAS_TBB`); results are identical either way.
  bool parallel = true;
};

/*! \brief Records one iteration of the refinement, as the visitor receives it. */
struct Refinement_iteration_stats
{
  std::size_t iteration = 0;      ///< 1-based
  double max_displacement = 0;    ///< largest vertex displacement of the iteration (mesh units)
  double mean_displacement = 0;   ///< mean vertex displacement of the iteration
  double time_ms = 0;             ///< wall time of the iteration, checks included
};

/*! \brief Reports what `refine_tube_mesh()` did. */
struct Refinement_report
{
  std::size_t iterations = 0;         ///< iterations run
  bool converged = false;             ///< stopped because the displacement fell below the tolerance
  double max_displacement = 0;        ///< largest displacement of the last iteration
  double mean_edge_length = 0;        ///< of the returned mesh (the tolerance's unit)
  std::size_t back_offs = 0;          ///< all back-offs: `fold_back_offs + angle_back_offs + restored_states`
  std::size_t fold_back_offs = 0;     ///< rounds of local step halving (or freezing) because faces would fold
  /// rounds of local step halving because faces would get thinner than the input's thinnest
  /// triangle, and none would fold (`Refinement_parameters::keep_min_angle`)
  std::size_t angle_back_offs = 0;
  std::size_t restored_states = 0;    ///< returns to the last valid state after a self-intersection
  /// of those, the returns of the vertices around the intersecting triangles alone (the others kept their progress)
  std::size_t local_restores = 0;
  std::size_t pinned_vertices = 0;    ///< vertices held back by the fold or angle test three iterations in a row, then kept still
  /// vertices standing still at the end because they and their faces had settled (`settle_iterations`)
  std::size_t settled_vertices = 0;
  std::size_t self_intersection_checks = 0;
  /// the input's output triangulation already self-intersected where that is not allowed
  /// (`allowed_self_intersections`): nothing was moved
  bool input_self_intersects = false;
  /// Intersecting polygon pairs that are allowed (`allowed_self_intersections`), in the input and
  /// in the returned mesh (0 when nothing is allowed).
  std::size_t initial_allowed_intersections = 0, allowed_intersections = 0;
  /// Smallest angle (degrees) of the output triangulation before and after.
  double initial_min_angle = 0, min_angle = 0;
  /// Vertices moved back towards the input after the last iteration so that no triangle got
  /// thinner than the input's thinnest (what the per-iteration angle test could not prevent).
  std::size_t angle_restored_vertices = 0;
  /// The returned mesh passed the final check (no fold, and no self-intersection that is not
  /// allowed unless the input had one).
  bool valid = true;
  std::vector<Refinement_iteration_stats> stats;

  /// Writes the report as one JSON object at the writer's position (non-finite numbers become `null`).
  void write_json(internal::Json_writer& w) const
  {
    w.begin_object();
    w.member("iterations", iterations);
    w.member("converged", converged);
    w.member("max_displacement", max_displacement);
    w.member("mean_edge_length", mean_edge_length);
    w.member("back_offs", back_offs);
    w.member("fold_back_offs", fold_back_offs);
    w.member("angle_back_offs", angle_back_offs);
    w.member("restored_states", restored_states);
    w.member("local_restores", local_restores);
    w.member("pinned_vertices", pinned_vertices);
    w.member("settled_vertices", settled_vertices);
    w.member("self_intersection_checks", self_intersection_checks);
    w.member("initial_min_angle_deg", initial_min_angle);
    w.member("min_angle_deg", min_angle);
    w.member("angle_restored_vertices", angle_restored_vertices);
    w.member("input_self_intersects", input_self_intersects);
    w.member("initial_allowed_intersections", initial_allowed_intersections);
    w.member("allowed_intersections", allowed_intersections);
    w.member("valid", valid);
    w.key("stats");
    w.begin_array();
    for(const Refinement_iteration_stats& s : stats)
    {
      w.begin_object();
      w.member("iteration", s.iteration);
      w.member("max_displacement", s.max_displacement);
      w.member("mean_displacement", s.mean_displacement);
      w.member("time_ms", s.time_ms);
      w.end_object();
    }
    w.end_array();
    w.end_object();
  }
  /// Writes the report as one JSON object; `indent` spaces before each line after the first.
  void write_json(std::ostream& os, int indent = 0) const
  {
    internal::Json_writer w(os, indent);
    write_json(w);
  }
};


} // namespace CGAL_tubes

#endif // CGAL_TUBES_REFINEMENT_PARAMETERS_H
