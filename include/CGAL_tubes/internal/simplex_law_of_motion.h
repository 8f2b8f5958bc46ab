// Copyright (c) 2026 CGAL_tubes developers.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_TUBES_INTERNAL_SIMPLEX_LAW_OF_MOTION_H
#define CGAL_TUBES_INTERNAL_SIMPLEX_LAW_OF_MOTION_H

// The law of motion of the simplex mesh as a deformable model (paper 3.3, Delingette 1999,
// DESIGN.md 5), for one vertex P with neighbours P1, P2, P3; the notation is that of
// internal/simplex_geometry.h (F the projection of P on the plane of its neighbours, N its normal,
// C the circumcentre and r the circumradius of the neighbours, phi the simplex angle):
//
//   P(t+1) = P(t) + (1 - gamma) (P(t) - P(t-1)) + alpha F_int + beta F_ext          (paper 3.3)
//   F_int  = (eps~1 P1 + eps~2 P2 + eps~3 P3 - F) + (L(r, d~, phi~) - h) N           (Delingette)
//
// with h = (P - F).N = L(r, d, phi) (the identity holds whenever d <= r; using h itself keeps the
// force exact when the projection falls outside the circumcircle), d~ = |F~ - C|, F~ = sum eps~_j P_j,
// and phi~ the mean simplex angle over the `rigidity`-ring neighbourhood of the vertex.
// The guards that bound, hold back or undo these steps are in internal/refinement_guards.h.

#include <CGAL_tubes/internal/simplex_geometry.h>

#include <CGAL/Kernel/global_functions.h>
#include <CGAL/Origin.h>
#include <CGAL/squared_distance_3.h>

#include <array>
#include <cmath>
#include <cstddef>
#include <vector>

namespace CGAL_tubes {
namespace internal {

/*! \brief The two parts of F_int: along the plane of the neighbours (metric) and along N (shape). */
template <typename Kernel>
struct Internal_force
{
  typename Kernel::Vector_3 tangential, normal;
};

/*!
  \brief Computes Delingette's internal force F_int at a vertex from its geometry `g`, its
  neighbours and the targets (metric parameters `eps_t`, simplex angle `phi_t`); see the top of
  this file.
*/
template <typename Kernel>
Internal_force<Kernel> simplex_internal_force(const Simplex_vertex_geometry<Kernel>& g,
                                              const typename Kernel::Point_3& p1,
                                              const typename Kernel::Point_3& p2,
                                              const typename Kernel::Point_3& p3,
                                              const std::array<double, 3>& eps_t,
                                              typename Kernel::FT phi_t)
{
  using FT = typename Kernel::FT;
  using Vector_3 = typename Kernel::Vector_3;
  const auto o = CGAL::ORIGIN;
  // F~ = eps~1 P1 + eps~2 P2 + eps~3 P3: where the metric parameters want the projection.
  const typename Kernel::Point_3 ft = o + (FT(eps_t[0]) * (p1 - o) + FT(eps_t[1]) * (p2 - o)
                                           + FT(eps_t[2]) * (p3 - o));
  Internal_force<Kernel> f{ft - g.projection, Vector_3(0, 0, 0)};
  if(g.degenerate) return f; // no plane: only the metric (Laplacian-like) part acts
  // (L(r, d~, phi~) - h) N: the height the target angle asks for over the target projection.
  const FT dt = std::sqrt(CGAL::squared_distance(ft, g.circumcenter));
  f.normal = (simplex_height(g.circumradius, dt, phi_t) - g.height) * g.normal;
  return f;
}

/*!
  \brief The `rigidity`-ring neighbourhoods of the vertices (each vertex itself, then every vertex
  at graph distance <= rings), over which the target simplex angle phi~ is averaged (paper 3.3).
*/
class Rigidity_neighborhoods
{
public:
  /// Vertices within `rings` graph steps of each vertex (itself included), in CSR form.
  void build(const std::vector<std::array<std::size_t, 3>>& neighbors, std::size_t rings)
  {
    const std::size_t n = neighbors.size();
    start_.assign(1, 0);
    ring_.clear();
    std::vector<std::size_t> mark(n, std::size_t(-1)), frontier, next;
    for(std::size_t i = 0; i < n; ++i)
    {
      frontier.assign(1, i);
      mark[i] = i;
      ring_.push_back(i);
      for(std::size_t k = 0; k < rings && !frontier.empty(); ++k)
      {
        next.clear();
        for(std::size_t v : frontier)
          for(std::size_t w : neighbors[v])
            if(mark[w] != i) { mark[w] = i; next.push_back(w); ring_.push_back(w); }
        frontier.swap(next);
      }
      start_.push_back(ring_.size());
    }
  }

  /// phi~ of vertex `i`: the unweighted mean of the simplex angles `geo[j].phi` over its neighbourhood.
  template <typename Kernel>
  typename Kernel::FT target_simplex_angle(std::size_t i, const std::vector<Simplex_vertex_geometry<Kernel>>& geo) const
  {
    using FT = typename Kernel::FT;
    FT s = 0;
    for(std::size_t k = start_[i]; k < start_[i + 1]; ++k) s += geo[ring_[k]].phi;
    return s / FT(start_[i + 1] - start_[i]);
  }

private:
  std::vector<std::size_t> start_, ring_;
};

/*!
  \brief The displacement P(t+1) - P(t) of the law of motion (paper 3.3):
  (1 - gamma) (P(t) - P(t-1)) + alpha F_int + beta F_ext, before any guard acts.
*/
template <typename Kernel>
typename Kernel::Vector_3 law_of_motion_displacement(const typename Kernel::Point_3& current,
                                                     const typename Kernel::Point_3& previous,
                                                     const typename Kernel::Vector_3& f_int,
                                                     const typename Kernel::Vector_3& f_ext,
                                                     typename Kernel::FT alpha, typename Kernel::FT beta,
                                                     double gamma)
{
  using FT = typename Kernel::FT;
  return FT(1 - gamma) * (current - previous) + alpha * f_int + beta * f_ext;
}

} // namespace internal
} // namespace CGAL_tubes

#endif // CGAL_TUBES_INTERNAL_SIMPLEX_LAW_OF_MOTION_H
