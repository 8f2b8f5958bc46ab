// Copyright (c) 2026 CGAL_tubes developers.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_TUBES_INTERNAL_REFINEMENT_GUARDS_H
#define CGAL_TUBES_INTERNAL_REFINEMENT_GUARDS_H

// The guards of stage 2 (DESIGN.md 5): what bounds, holds back or undoes the steps of the law of
// motion (internal/simplex_law_of_motion.h, paper 3.3) so that the refined mesh keeps what the
// initial one had: no fold, no self-intersection, no thinner triangle. Each policy is one small
// piece; `Deformable_simplex_model::run` calls them in order:
//   bound_step                 a step is at most a fraction of the vertex's edges
//   halve_steps_of_faces       the vertices of a face that would fold (or get thinner) slow down
//   Min_angle_guard            which faces would get thinner than the input's thinnest triangle
//   Vertex_pinning             a vertex held back three iterations in a row stands still for good
//   Restore_guard              the last state that passed the self-intersection check, and the way
//                              back to it (locally around the intersecting faces, or everywhere)

#include <CGAL_tubes/internal/parallel_for.h>
#include <CGAL_tubes/internal/point_conversion.h>
#include <CGAL_tubes/internal/polygon_triangulation.h>
#include <CGAL_tubes/internal/vertex_faces.h>

#include <CGAL/number_utils.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <vector>

namespace CGAL_tubes {
namespace internal {

/*!
  \brief The step bound: the displacement `d` shortened to at most `max_step_fraction` times the
  mean length `local_edge` of the vertex's edges (a non-finite one becomes null), so that no single
  iteration can move a vertex across its neighbours.
*/
template <typename Vector_3, typename FT>
Vector_3 bound_step(const Vector_3& d, FT local_edge, double max_step_fraction)
{
  const FT len = std::sqrt(d.squared_length()), cap = FT(max_step_fraction) * local_edge;
  if(!(len <= cap)) return (len > 0 && std::isfinite(len)) ? (cap / len) * d : Vector_3(0, 0, 0);
  return d;
}

/*!
  \brief The back-off of the fold and angle tests: the step factors of the vertices of the faces
  in `faces` are halved (from the fifth `attempt` on, cancelled). Returns whether some factor
  changed; when none does, nothing more can be held back.
  \tparam Checks provides `for_each_vertex_of_face(f, fn)` (`Refinement_checks`)
*/
template <typename Checks, typename FT>
bool halve_steps_of_faces(const std::vector<std::size_t>& faces, int attempt, const Checks& checks,
                          std::vector<FT>& factor)
{
  bool changed = false;
  for(std::size_t f : faces)
    checks.for_each_vertex_of_face(f, [&](std::size_t v) {
      const FT g = attempt < 4 ? factor[v] / 2 : FT(0);
      changed = changed || g != factor[v];
      factor[v] = g;
    });
  return changed;
}

/*!
  \brief Per face, the smallest angle (degrees) of its fattest triangulation on its own (no
  diagonal forbidden, unlike the whole mesh's, where a diagonal may already be an edge elsewhere),
  with the same formula as the output's figure.
*/
template <typename Point_3>
double fattest_face_angle(const std::vector<std::size_t>& fv, const std::vector<Point_3>& x)
{
  std::vector<std::array<double, 3>> pts;
  std::vector<std::size_t> ids;
  for(std::size_t i = 0; i < fv.size(); ++i)
  {
    const auto& q = x[fv[i]];
    pts.push_back({{CGAL::to_double(q.x()), CGAL::to_double(q.y()), CGAL::to_double(q.z())}});
    ids.push_back(i);
  }
  double a = 180;
  for(const auto& t : triangulate_polygon(pts, ids, [](std::size_t, std::size_t) { return false; }))
    a = (std::min)(a, triangle_min_angle_deg({pts[t[0]], pts[t[1]], pts[t[2]]}));
  return a;
}

/*!
  \brief `fattest_face_angle()` where it is below `floor` (degrees); elsewhere it may be any value
  at least `floor`. The fan from the face's first vertex is one of the triangulations the
  programme ranks (by `triangle_quality()`, the smallest angle of triangles that agree with the
  face's Newell normal): when its worst triangle agrees and is above `floor` by a margin far
  larger than the programme's tolerance (1e-12 radians per comparison, at most k^2 of them for a
  k-gon: 1e-3 degrees covers k up to 4 000), so is the programme's worst triangle, and the fan's
  figure is returned without running the programme.
*/
template <typename Point_3>
double fattest_face_angle_or_above(const std::vector<std::size_t>& fv, const std::vector<Point_3>& x, double floor)
{
  const std::size_t k = fv.size();
  if(k > 3)
  {
    std::vector<std::array<double, 3>> pts(k);
    for(std::size_t i = 0; i < k; ++i)
    {
      const auto& q = x[fv[i]];
      pts[i] = {{CGAL::to_double(q.x()), CGAL::to_double(q.y()), CGAL::to_double(q.z())}};
    }
    // The programme's own reference normal.
    const std::array<double, 3> N = newell_unit_normal(pts);
    double q = std::numeric_limits<double>::infinity();
    for(std::size_t j = 1; j + 1 < k; ++j) q = (std::min)(q, triangle_quality(pts[0], pts[j], pts[j + 1], N));
    const double deg = q * (180 / 3.14159265358979323846);
    if(q > 0 && deg >= floor + 1e-3) return deg;
  }
  return fattest_face_angle(fv, x);
}

/// `fattest_face_angle()` of every face.
template <typename Point_3>
void fattest_face_angles(const std::vector<std::vector<std::size_t>>& faces, const std::vector<Point_3>& x,
                         std::vector<double>& out, bool parallel)
{
  out.resize(faces.size());
  for_each_index(faces.size(), parallel, [&](std::size_t f) { out[f] = fattest_face_angle(faces[f], x); });
}

/*!
  \brief The minimum-angle test of every iteration (`Refinement_parameters::keep_min_angle`): a
  face whose fattest triangulation (`fattest_face_angles()`) would get thinner than the input's
  smallest angle, and than it is now, is held back like a folding face. A guard at the end alone
  must move whole neighbourhoods back towards stage 1 (neuror_zero-diameter: 67 of 156 vertices,
  a fourfold mean deviation), where holding a few vertices back early costs little.
  When off, every member does nothing.
*/
class Min_angle_guard
{
public:
  Min_angle_guard(const std::vector<std::vector<std::size_t>>& faces, bool on) : faces_(&faces), on_(on) {}

  /// Starts from the input `x`, whose triangulation's smallest angle (degrees) is `floor`.
  template <typename Point_3>
  void start(const std::vector<Point_3>& x, double floor, bool parallel)
  {
    floor_ = floor;
    restart(x, parallel);
  }

  /// Takes `x` as the current state (after a restore).
  template <typename Point_3>
  void restart(const std::vector<Point_3>& x, bool parallel)
  {
    if(on_) figures(x, now_, parallel);
  }

  /*!
    Adds to `faces` (sorted, once each, on return) the faces that would get too thin in the state
    `next`; returns whether there were any.
  */
  template <typename Point_3>
  bool flag_thinner_faces(const std::vector<Point_3>& next, bool parallel, std::vector<std::size_t>& faces)
  {
    if(!on_) return false;
    figures(next, next_, parallel);
    return collect_thinner(faces);
  }

  /*!
    Like `flag_thinner_faces()`, recomputing only the faces in `stale`: the others have the points,
    bit for bit, of the current state (`from_current`) or of the state last passed here, so their
    figures are those (what the back-off's later attempts, which move a few vertices, need: the
    answer is the same, for a fraction of the work).
  */
  template <typename Point_3>
  bool flag_thinner_faces(const std::vector<Point_3>& next, bool parallel, std::vector<std::size_t>& faces,
                          const std::vector<std::size_t>& stale, bool from_current)
  {
    if(!on_) return false;
    if(from_current || next_.size() != faces_->size()) next_ = now_;
    for_each_index(stale.size(), parallel, [&](std::size_t i) {
      next_[stale[i]] = fattest_face_angle_or_above((*faces_)[stale[i]], next, floor_);
    });
    return collect_thinner(faces);
  }

  /// The state last passed to `flag_thinner_faces()` becomes the current one.
  void accept()
  {
    if(on_) now_.swap(next_);
  }

  /// The next state is the current one (every vertex stands still).
  void stand_still() { next_ = now_; }

private:
  // Per face, its figure (`fattest_face_angle_or_above()`): a face is flagged when its figure is
  // below the floor and below its current one, and a current figure at or above the floor makes
  // the second test follow from the first, so its exact value is never needed.
  template <typename Point_3>
  void figures(const std::vector<Point_3>& x, std::vector<double>& out, bool parallel) const
  {
    out.resize(faces_->size());
    for_each_index(faces_->size(), parallel, [&](std::size_t f) { out[f] = fattest_face_angle_or_above((*faces_)[f], x, floor_); });
  }

  bool collect_thinner(std::vector<std::size_t>& faces) const
  {
    bool any = false;
    for(std::size_t f = 0; f < faces_->size(); ++f)
      if(next_[f] < floor_ && next_[f] < now_[f])
      {
        faces.push_back(f);
        any = true;
      }
    std::sort(faces.begin(), faces.end());
    faces.erase(std::unique(faces.begin(), faces.end()), faces.end());
    return any;
  }

  const std::vector<std::vector<std::size_t>>* faces_;
  bool on_;
  double floor_ = 0;
  std::vector<double> now_, next_; // per face: the current state's figure and a step's
};

/*!
  \brief Pinning: a vertex held back (step factor below 1) by the fold or angle test three
  iterations in a row presses against the constraint; it is kept where it is for the rest of the
  run, so the others can settle (and the run converge).
*/
class Vertex_pinning
{
public:
  explicit Vertex_pinning(std::size_t n) : pinned_(n, 0), streak_(n, 0) {}

  bool pinned(std::size_t i) const { return pinned_[i] != 0; }

  /// Counts the iteration's step factors in; returns the number of vertices pinned by it.
  template <typename FT>
  std::size_t update(const std::vector<FT>& factor)
  {
    std::size_t newly = 0;
    for(std::size_t i = 0; i < factor.size(); ++i)
    {
      streak_[i] = factor[i] < FT(1) ? streak_[i] + 1 : 0;
      if(streak_[i] >= 3 && !pinned_[i]) { pinned_[i] = 1; ++newly; }
    }
    return newly;
  }

private:
  std::vector<unsigned char> pinned_;
  std::vector<int> streak_;
};

/*!
  \brief Local convergence (`Refinement_parameters::settle_iterations`, issue 15: "stop early where
  the mesh has converged locally"): a vertex whose displacement has stayed below the convergence
  bound (`tolerance` times the mean edge length, the global test's) for `iterations` iterations in
  a row, and none of whose faces' vertices moved more than that in the last one, stands still: the
  state around it is the one its last steps were computed from, so its next step would be about
  as small. It moves again as soon as a vertex of one of its faces moves more than the bound (a
  vertex a restore put back counts as moving until the next check). Standing still keeps its points bit for bit, so the work that depends
  on them alone (the force's samples, the guards' figures) can be kept (`Centerline_external_force`).
  `iterations == 0`: off, no vertex ever settles.
*/
class Local_settling
{
public:
  Local_settling(std::size_t nv, const std::vector<std::vector<std::size_t>>& faces, std::size_t iterations)
    : iterations_(iterations), calm_(nv, 0), settled_(nv, 0), small_(nv, 0)
  {
    if(iterations_ == 0) return;
    around_.build(nv, faces);
    faces_ = &faces;
  }

  bool settled(std::size_t v) const { return settled_[v] != 0; }
  /// Whether some vertex stands still now.
  bool any() const { return count_ > 0; }
  std::size_t count() const { return count_; }

  /*!
    Counts the last iteration in: `displacement[v]` of each vertex against `bound`; the vertices
    marked in `disturbed` (when not empty: put back by a restore) count as moving.
  */
  template <typename FT>
  void update(const std::vector<FT>& displacement, FT bound, const std::vector<unsigned char>& disturbed)
  {
    if(iterations_ == 0) return;
    const std::size_t n = calm_.size();
    for(std::size_t v = 0; v < n; ++v)
    {
      small_[v] = displacement[v] < bound && (disturbed.empty() || !disturbed[v]);
      calm_[v] = small_[v] ? calm_[v] + 1 : 0;
    }
    count_ = 0;
    for(std::size_t v = 0; v < n; ++v)
    {
      settled_[v] = calm_[v] >= iterations_ && quiet_around(v);
      count_ += settled_[v];
    }
  }

private:
  // No vertex of v's faces moved more than the bound in the last iteration.
  bool quiet_around(std::size_t v) const
  {
    for(const std::size_t* f = around_.begin(v); f != around_.end(v); ++f)
      for(std::size_t w : (*faces_)[*f])
        if(!small_[w]) return false;
    return true;
  }

  std::size_t iterations_;
  std::vector<std::size_t> calm_;            // per vertex: small displacements in a row
  std::vector<unsigned char> settled_, small_;
  Vertex_faces around_;                      // the faces of each vertex
  const std::vector<std::vector<std::size_t>>* faces_ = nullptr;
  std::size_t count_ = 0;
};

/*!
  \brief The restore policy: keeps the last state that passed the self-intersection check and the
  step scales, and goes back to that state when a check fails.

  When a check fails, the vertices around the intersecting triangles go back to the last valid
  state and their later steps are halved, the others keep their progress (`restore_locally()`); if
  that state is not free of intersections either, everything goes back and all later steps are
  halved (`restore_globally()`). One local conflict once halved every step of a large mesh, which
  then stopped short of the surface (opencco_fig6_vascusynth: 7 restores, a step scale of 1/128
  and a false convergence).
*/
template <typename Point_3, typename FT>
class Restore_guard
{
public:
  /// `x` is the input, checked free of self-intersections.
  explicit Restore_guard(const std::vector<Point_3>& x)
    : valid_(x), vertex_scale_(x.size(), FT(1)), mark_(x.size(), 0)
  {}

  /// The factor of every step of vertex `i`: the global scale times the vertex's own.
  FT step_scale(std::size_t i) const { return scale_ * vertex_scale_[i]; }
  /// A stuck model (no vertex could move) halves every later step; it stops once stalled.
  void halve_all_steps() { scale_ /= 2; }
  /// Nothing can move safely any more.
  bool stalled() const { return scale_ < FT(1) / 1024; }

  /// Whether the current state is the last valid one (so it needs no check).
  bool verified() const { return verified_; }
  /// The current state changed (`moved`) or not.
  void step_taken(bool moved) { verified_ = verified_ && !moved; }

  const std::vector<Point_3>& valid_state() const { return valid_; }
  /// The current state `x` passed the check.
  void accept(const std::vector<Point_3>& x)
  {
    valid_ = x;
    verified_ = true;
  }

  /*!
    Puts back the vertices of the faces in `bad_faces` and their neighbours (position and velocity)
    and halves their later steps; the mixed state must be free of intersections and, face by face,
    turned no more than a step could turn it (a face with vertices from both states could fold):
    up to three rounds, each putting back the faces still at fault. Returns whether that worked
    (the state is then the valid one); `checks_run` counts the self-intersection checks.
    \tparam Checks `Refinement_checks`
  */
  template <typename Checks, typename Orientation>
  bool restore_locally(std::vector<Point_3>& x, std::vector<Point_3>& prev, std::vector<std::size_t>& bad_faces,
                       const std::vector<std::array<std::size_t, 3>>& neighbors, Checks& checks,
                       const Orientation& reference, Orientation& scratch, std::size_t& checks_run)
  {
    if(bad_faces.empty()) return false;
    bool mended = false;
    std::fill(mark_.begin(), mark_.end(), 0);
    for(int round = 0; round < 3 && !mended && !bad_faces.empty(); ++round)
    {
      for(std::size_t f : bad_faces)
        checks.for_each_vertex_of_face(f, [&](std::size_t v) {
          if(mark_[v] == 0) mark_[v] = 1;
          for(std::size_t w : neighbors[v]) if(mark_[w] == 0) mark_[w] = 1;
        });
      for(std::size_t v = 0; v < x.size(); ++v)
        if(mark_[v] == 1)
        {
          x[v] = valid_[v];
          prev[v] = valid_[v];
          vertex_scale_[v] /= 2;
          mark_[v] = 2; // put back once
        }
      ++checks_run;
      if(checks.intersecting_faces(x, bad_faces)) continue;
      mended = !checks.folds(x, reference, scratch, bad_faces);
    }
    if(mended) accept(x);
    return mended;
  }

  /// Puts the whole mesh back (positions and velocities) and halves every later step.
  void restore_globally(std::vector<Point_3>& x, std::vector<Point_3>& prev)
  {
    x = valid_;
    prev = valid_;
    scale_ /= 2;
    verified_ = true;
  }

private:
  std::vector<Point_3> valid_;       // the last state that passed the check
  bool verified_ = true;             // valid_ == the current state, and it passed the check
  FT scale_ = 1;                     // global step scale, halved after each global restore
  std::vector<FT> vertex_scale_;     // halved where a local restore put a vertex back
  std::vector<unsigned char> mark_;  // scratch of restore_locally()
};

} // namespace internal
} // namespace CGAL_tubes

#endif // CGAL_TUBES_INTERNAL_REFINEMENT_GUARDS_H
