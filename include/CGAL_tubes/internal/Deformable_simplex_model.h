// Copyright (c) 2026 CGAL_tubes developers.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_TUBES_INTERNAL_DEFORMABLE_SIMPLEX_MODEL_H
#define CGAL_TUBES_INTERNAL_DEFORMABLE_SIMPLEX_MODEL_H

// The worker of stage 2 (paper 3.3, DESIGN.md 5; `refine_tube_mesh()` is its facade): the
// simplex mesh as a deformable model on plain arrays. Each iteration applies the law of motion
// (internal/simplex_law_of_motion.h) to every vertex, then lets the guards
// (internal/refinement_guards.h) bound, hold back or undo the steps, judged by the checks
// (internal/refinement_checks.h).

#include <CGAL_tubes/Refinement_parameters.h>
#include <CGAL_tubes/internal/keep_min_angle.h>
#include <CGAL_tubes/internal/parallel_for.h>
#include <CGAL_tubes/internal/refinement_checks.h>
#include <CGAL_tubes/internal/refinement_guards.h>
#include <CGAL_tubes/internal/robust_kernel.h>
#include <CGAL_tubes/internal/self_intersection.h>
#include <CGAL_tubes/internal/simplex_geometry.h>
#include <CGAL_tubes/internal/simplex_law_of_motion.h>

#include <CGAL/Kernel/global_functions.h>
#include <CGAL/Origin.h>
#include <CGAL/squared_distance_3.h>
#include <CGAL/number_utils.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <type_traits>
#include <utility>
#include <vector>

namespace CGAL_tubes {
namespace internal {

// The optional member `begin_iteration(x, faces, parallel)` of the ExternalForce concept
// (doc/Concepts/ExternalForce.h): called once per iteration, from one thread, before the
// per-vertex calls; a force without it is called per vertex only.
template <typename Force, typename Point_3>
auto begin_force_iteration(const Force& f, const std::vector<Point_3>& x,
                           const std::vector<std::vector<std::size_t>>& faces, bool parallel)
  -> decltype(f.begin_iteration(x, faces, parallel), void())
{
  f.begin_iteration(x, faces, parallel);
}
template <typename Force, typename... Ignored>
void begin_force_iteration(const Force&, const Ignored&...) {}

/// The visitor used when none is given: ignores the statistics.
struct Default_refinement_visitor
{
  void operator()(const Refinement_iteration_stats&) const {}
};

/*!
  \brief The deformable model on plain arrays: positions, the three neighbours of every vertex in
  orientation order, and the faces (for the checks). `refine_tube_mesh()` fills it from a mesh.

  \tparam Kernel the kernel of the positions, with a floating-point `FT`
  \tparam Deviation the `TriangleDeviation` of the output triangulation the checks judge, or
          `CGAL::internal_np::Param_not_found` for the shape-only one (see `Refinement_checks`)
*/
template <typename Kernel, typename Deviation>
class Deformable_simplex_model
{
public:
  using FT = typename Kernel::FT;
  using Point_3 = typename Kernel::Point_3;
  using Vector_3 = typename Kernel::Vector_3;
  using Checks = Refinement_checks<typename Self_intersection_kernel<Kernel>::type, Deviation>;
  static_assert(std::is_floating_point<FT>::value,
                "refine_tube_mesh needs a kernel with a floating-point number type (e.g. Epick)");

  Deformable_simplex_model(std::vector<Point_3> positions,
                           std::vector<std::array<std::size_t, 3>> neighbors,
                           std::vector<std::vector<std::size_t>> faces,
                           const Output_deviation<Deviation>& output = Output_deviation<Deviation>(),
                           const Allowed_self_intersections& allowed = Allowed_self_intersections())
    : x_(std::move(positions)), nbr_(std::move(neighbors)), faces_(std::move(faces)),
      check_(x_.size(), faces_, output, allowed)
  {}

  const std::vector<Point_3>& positions() const { return x_; }

  /// Geometry of every vertex in the current state.
  std::vector<Simplex_vertex_geometry<Kernel>> geometry(bool parallel = false) const
  {
    std::vector<Simplex_vertex_geometry<Kernel>> g(x_.size());
    for_each_index(x_.size(), parallel, [&](std::size_t i) {
      g[i] = simplex_vertex_geometry(x_[i], x_[nbr_[i][0]], x_[nbr_[i][1]], x_[nbr_[i][2]]);
    });
    return g;
  }

  /// Runs the refinement with the external force `force` (a model of `ExternalForce`).
  template <typename Force, typename Visitor>
  Refinement_report run(const Force& force, const Refinement_parameters& p, Visitor&& visitor)
  {
    check_per_vertex_sizes(p);
    Run r(x_, faces_, p);
    Refinement_report report;
    start(r, report);
    // An input that already intersects itself (branches that overlap in space) where that is not
    // allowed cannot be guarded against new intersections: it is handed back unmoved rather than
    // refined unchecked.
    if(report.input_self_intersects)
    {
      report.valid = false;
      report.allowed_intersections = report.initial_allowed_intersections;
      report.mean_edge_length = CGAL::to_double(mean_edge_length());
      return report;
    }
    for(std::size_t it = 1; it <= p.iterations; ++it)
    {
      const auto t0 = std::chrono::steady_clock::now();
      const FT mean_edge = measure_vertices(r);
      // A force that looks at the whole surface (not just the vertex) sees the current state first.
      begin_force_iteration(force, x_, faces_, p.parallel);
      propose_steps(r, force);
      const bool reduced = hold_back_folding_faces(r, report);
      report.pinned_vertices += r.pinning.update(r.factor);
      const bool moved = take_steps(r, reduced);
      const std::pair<FT, FT> d = displacements(r); // largest and sum
      const bool restored = p.check_every > 0 && it % p.check_every == 0 && checked_restore(r, report);
      r.settling.update(r.displacement, FT(p.tolerance) * mean_edge, r.disturbed);

      if(!notify(visitor, record_iteration(it, d.first, d.second, t0, report))) break;
      // Converged only on a full, unreduced step: a step cut by the safety checks says nothing.
      // Nothing moved and nothing was held back: every vertex free to move has settled.
      if((moved || r.settling.any()) && !reduced && !restored && d.first < FT(p.tolerance) * mean_edge)
      {
        report.converged = true;
        break;
      }
      if(r.restore.stalled()) break; // nothing can move safely any more
    }
    finish(r, report);
    return report;
  }

  FT mean_edge_length() const
  {
    FT s = 0;
    std::size_t c = 0;
    for(std::size_t i = 0; i < x_.size(); ++i)
      for(std::size_t j : nbr_[i])
        if(j > i) { s += std::sqrt(CGAL::squared_distance(x_[i], x_[j])); ++c; }
    return c ? s / FT(c) : FT(0);
  }

private:
  using Orientation = typename Checks::Orientation;

  // The state of one run besides the current positions x_.
  struct Run
  {
    Run(const std::vector<Point_3>& x, const std::vector<std::vector<std::size_t>>& faces,
        const Refinement_parameters& p)
      : p(p), input(x), prev(x), next(x.size()), step(x.size()), geo(x.size()), local_edge(x.size()),
        factor(x.size(), FT(1)), displacement(x.size(), FT(0)), angle_guard(faces, p.keep_min_angle),
        pinning(x.size()), settling(x.size(), faces, p.settle_iterations), restore(x)
    {}

    const Refinement_parameters& p;
    const std::vector<Point_3> input;
    std::vector<Point_3> prev, next;         // P(t-1); the candidate P(t+1)
    std::vector<Vector_3> step;              // the guarded law-of-motion step of every vertex
    std::vector<Simplex_vertex_geometry<Kernel>> geo;
    std::vector<FT> local_edge;              // mean length of the vertex's three edges
    std::vector<FT> factor;                  // the back-off of the fold and angle tests
    std::vector<FT> displacement;            // of every vertex in the last iteration
    std::vector<unsigned char> disturbed;    // the vertices the last restore put back (empty: none), see checked_restore()
    std::vector<Point_3> before_check;       // scratch of checked_restore()
    std::vector<std::size_t> folded, bad_faces;
    std::vector<char> moved;                 // scratch of next_candidate()
    std::vector<std::size_t> stale;          // the faces next_candidate() changed
    Orientation reference, candidate;        // of the accepted state; of the candidate
    double input_angle = 0;                  // the input's smallest triangle angle (degrees)
    Min_angle_guard angle_guard;
    Vertex_pinning pinning;
    Local_settling settling;
    Restore_guard<Point_3, FT> restore;
  };

  void check_per_vertex_sizes(const Refinement_parameters& p) const
  {
    const std::size_t n = x_.size();
    if(!p.alpha_per_vertex.empty() && p.alpha_per_vertex.size() != n)
      throw std::invalid_argument("refine_tube_mesh: alpha_per_vertex must have one value per vertex");
    if(!p.beta_per_vertex.empty() && p.beta_per_vertex.size() != n)
      throw std::invalid_argument("refine_tube_mesh: beta_per_vertex must have one value per vertex");
  }

  // What the guards compare with: the input's orientation, smallest angle and self-intersections.
  void start(Run& r, Refinement_report& report)
  {
    rings_.build(nbr_, r.p.rigidity);
    check_.set_parallel(r.p.parallel);
    check_.orientation(x_, r.reference); // updated with each accepted step
    std::vector<std::size_t> low;
    r.input_angle = check_.min_angle(x_, 0, low);
    report.initial_min_angle = report.min_angle = r.input_angle;
    r.angle_guard.start(x_, r.input_angle, r.p.parallel);
    report.input_self_intersects = check_.self_intersects(x_, &report.initial_allowed_intersections);
    ++report.self_intersection_checks;
  }

  // Pass 1: the geometry and the local edge length of every vertex (reads x_ only); returns the
  // mean edge length, the tolerance's unit: each edge is counted once per end, and
  // sum_i local_edge[i] = (2/3) sum_e |e| = (V/E) sum_e |e| since 2E = 3V.
  FT measure_vertices(Run& r) const
  {
    const std::size_t n = x_.size();
    for_each_index(n, r.p.parallel, [&](std::size_t i) {
      const auto& q = nbr_[i];
      r.geo[i] = simplex_vertex_geometry(x_[i], x_[q[0]], x_[q[1]], x_[q[2]]);
      r.local_edge[i] = (std::sqrt(CGAL::squared_distance(x_[i], x_[q[0]]))
                         + std::sqrt(CGAL::squared_distance(x_[i], x_[q[1]]))
                         + std::sqrt(CGAL::squared_distance(x_[i], x_[q[2]]))) / 3;
    });
    FT edge_sum = 0;
    for(std::size_t i = 0; i < n; ++i) edge_sum += r.local_edge[i];
    return n ? edge_sum / FT(n) : FT(0);
  }

  // Pass 2: the law of motion of every vertex (paper 3.3), bounded and scaled by the guards
  // (reads x_, prev, geo; writes step[i] only).
  template <typename Force>
  void propose_steps(Run& r, const Force& force) const
  {
    const Refinement_parameters& p = r.p;
    for_each_index(x_.size(), p.parallel, [&](std::size_t i) {
      if(r.pinning.pinned(i) || r.settling.settled(i))
      {
        r.step[i] = Vector_3(0, 0, 0);
        return;
      }
      const FT phi_t = rings_.target_simplex_angle(i, r.geo);
      const auto& q = nbr_[i];
      const Internal_force<Kernel> fi =
        simplex_internal_force(r.geo[i], x_[q[0]], x_[q[1]], x_[q[2]], p.target_metric, phi_t);
      const Vector_3 fint = p.use_normal_internal_force ? fi.tangential + fi.normal : fi.tangential;
      const Vector_3 fext = force(x_[i], r.geo[i].normal, i);
      const FT a = p.alpha_per_vertex.empty() ? FT(p.alpha) : FT(p.alpha_per_vertex[i]);
      const FT b = p.beta_per_vertex.empty() ? FT(p.beta) : FT(p.beta_per_vertex[i]);
      const Vector_3 d = bound_step(law_of_motion_displacement<Kernel>(x_[i], r.prev[i], fint, fext, a, b, p.gamma),
                                    r.local_edge[i], p.max_step_fraction);
      r.step[i] = r.restore.step_scale(i) * d;
    });
  }

  /*
    The fold test (every iteration, cheap) and the angle test, local: the vertices of a face that
    would fold, or get too thin, get their step halved, up to four times, then frozen; the other
    vertices keep theirs. The frozen set only grows, so the loop ends (at worst with every vertex
    frozen). Leaves the candidate state in r.next; returns whether some step was reduced.
  */
  bool hold_back_folding_faces(Run& r, Refinement_report& report)
  {
    std::fill(r.factor.begin(), r.factor.end(), FT(1));
    bool reduced = false;
    for(int attempt = 0;; ++attempt)
    {
      next_candidate(r, attempt == 0);
      const bool geometric_fold = check_.folds(r.next, r.reference, r.candidate, r.folded, r.p.parallel);
      const bool thinner = r.angle_guard.flag_thinner_faces(r.next, r.p.parallel, r.folded, r.stale, attempt == 0);
      if(!geometric_fold && !thinner) break;
      ++(geometric_fold ? report.fold_back_offs : report.angle_back_offs);
      reduced = true;
      if(!halve_steps_of_faces(r.folded, attempt, check_, r.factor))
      {
        // Cannot happen (a face whose vertices all stand still keeps its orientation), but
        // never loop: stand still everywhere.
        std::fill(r.factor.begin(), r.factor.end(), FT(0));
        r.next = x_;
        check_.orientation(r.next, r.candidate);
        r.angle_guard.stand_still();
        break;
      }
    }
    return reduced;
  }

  // The candidate state of the back-off's next attempt in r.next, and in r.stale the faces with a
  // point that differs (bit for bit) from the current state (`first`) or from the last attempt's:
  // only those need their angle again (a later attempt moves only the vertices it holds back).
  void next_candidate(Run& r, bool first)
  {
    const std::size_t n = x_.size();
    r.moved.assign(n, 0);
    for(std::size_t i = 0; i < n; ++i)
    {
      const Point_3 c = x_[i] + r.factor[i] * r.step[i];
      r.moved[i] = !same_bits(c, first ? x_[i] : r.next[i]);
      r.next[i] = c;
    }
    r.stale.clear();
    for(std::size_t f = 0; f < faces_.size(); ++f)
      if(std::any_of(faces_[f].begin(), faces_[f].end(), [&](std::size_t v) { return r.moved[v] != 0; }))
        r.stale.push_back(f);
  }

  // The candidate becomes the current state; a frozen vertex loses its velocity. Returns whether
  // some vertex moved (a stuck model, where the back-off held back everything that had not
  // settled, halves its steps and stops once stalled).
  bool take_steps(Run& r, bool reduced)
  {
    const std::size_t n = x_.size();
    std::swap(r.reference, r.candidate);
    r.angle_guard.accept();
    bool moved = false;
    for(std::size_t i = 0; i < n && !moved; ++i) moved = r.factor[i] > 0 && r.step[i] != CGAL::NULL_VECTOR;
    r.prev.swap(x_);
    x_.swap(r.next);
    for(std::size_t i = 0; i < n; ++i)
      if(r.factor[i] == FT(0)) r.prev[i] = x_[i];
    if(!moved && (reduced || !r.settling.any())) r.restore.halve_all_steps();
    r.restore.step_taken(moved);
    return moved;
  }

  // The largest and the sum of the displacements of the iteration (each in r.displacement).
  std::pair<FT, FT> displacements(Run& r) const
  {
    FT dmax = 0, dsum = 0;
    for(std::size_t i = 0; i < x_.size(); ++i)
    {
      const FT d = r.displacement[i] = std::sqrt(CGAL::squared_distance(x_[i], r.prev[i]));
      dmax = (std::max)(dmax, d);
      dsum += d;
    }
    return {dmax, dsum};
  }

  // check_and_restore(), marking in r.disturbed the vertices a restore put back (for
  // `Local_settling`). The marks stay until the next check (this runs at the checks only): a vertex
  // put back, its later steps halved, does not settle before a check has passed the state again.
  bool checked_restore(Run& r, Refinement_report& report)
  {
    r.disturbed.clear();
    if(r.p.settle_iterations > 0) r.before_check = x_;
    if(!check_and_restore(r, report)) return false;
    if(r.p.settle_iterations > 0)
    {
      r.disturbed.assign(x_.size(), 0);
      for(std::size_t i = 0; i < x_.size(); ++i) r.disturbed[i] = !same_bits(x_[i], r.before_check[i]);
    }
    return true;
  }

  // The periodic self-intersection check (`check_every`) of a state not checked yet, and the
  // restore policy when it fails (`Restore_guard`). Returns whether the state was restored.
  bool check_and_restore(Run& r, Refinement_report& report)
  {
    if(r.restore.verified()) return false;
    ++report.self_intersection_checks;
    if(!check_.intersecting_faces(x_, r.bad_faces))
    {
      r.restore.accept(x_);
      return false;
    }
    ++report.restored_states;
    if(r.p.local_restores &&
       r.restore.restore_locally(x_, r.prev, r.bad_faces, nbr_, check_, r.reference, r.candidate,
                                 report.self_intersection_checks))
      ++report.local_restores;
    else
      r.restore.restore_globally(x_, r.prev);
    check_.orientation(x_, r.reference);
    r.angle_guard.restart(x_, r.p.parallel);
    return true;
  }

  // The statistics of iteration `it` (begun at `t0`), added to the report and returned for the visitor.
  const Refinement_iteration_stats& record_iteration(std::size_t it, FT dmax, FT dsum,
                                                     std::chrono::steady_clock::time_point t0,
                                                     Refinement_report& report) const
  {
    Refinement_iteration_stats st;
    st.iteration = it;
    st.max_displacement = CGAL::to_double(dmax);
    st.mean_displacement = x_.empty() ? 0. : CGAL::to_double(dsum) / double(x_.size());
    st.time_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    report.stats.push_back(st);
    report.iterations = it;
    report.max_displacement = st.max_displacement;
    return report.stats.back();
  }

  // The final check, always (never hand back a state that was not verified), then the final
  // angle guard and the report's figures.
  void finish(Run& r, Refinement_report& report)
  {
    if(!r.restore.verified())
    {
      ++report.self_intersection_checks;
      if(check_.self_intersects(x_))
      {
        ++report.restored_states;
        x_ = r.restore.valid_state();
      }
    }
    std::vector<std::size_t> low;
    if(r.p.keep_min_angle) keep_min_angle(x_, r.input, r.input_angle, check_, report);
    else report.min_angle = check_.min_angle(x_, 0, low);
    report.back_offs = report.fold_back_offs + report.angle_back_offs + report.restored_states;
    report.settled_vertices = r.settling.count();
    report.valid = true; // the input was free of self-intersections, and so is every state handed back
    if(check_.allows_intersections())
    {
      // The allowed intersections that remain, counted (and the verdict checked once more).
      ++report.self_intersection_checks;
      report.valid = !check_.self_intersects(x_, &report.allowed_intersections);
    }
    report.mean_edge_length = CGAL::to_double(mean_edge_length());
  }

  template <typename Visitor>
  static bool notify(Visitor& v, const Refinement_iteration_stats& s)
  {
    if constexpr(std::is_same<decltype(v(s)), bool>::value) return v(s);
    else { v(s); return true; }
  }

  std::vector<Point_3> x_;
  std::vector<std::array<std::size_t, 3>> nbr_;
  std::vector<std::vector<std::size_t>> faces_;
  Rigidity_neighborhoods rings_;
  Checks check_;
};

} // namespace internal
} // namespace CGAL_tubes

#endif // CGAL_TUBES_INTERNAL_DEFORMABLE_SIMPLEX_MODEL_H
