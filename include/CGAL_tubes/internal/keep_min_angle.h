// Copyright (c) 2026 CGAL_tubes developers.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_TUBES_INTERNAL_KEEP_MIN_ANGLE_H
#define CGAL_TUBES_INTERNAL_KEEP_MIN_ANGLE_H

// The last guard of stage 2 (DESIGN.md 5, `Refinement_parameters::keep_min_angle`): what the
// per-iteration angle test (internal/refinement_guards.h) could not prevent is undone after the
// last iteration, so that triangle quality is never worse than the input's.

#include <CGAL_tubes/Refinement_parameters.h>

#include <CGAL/Kernel_traits.h>

#include <cstddef>
#include <vector>

namespace CGAL_tubes {
namespace internal {

/*!
  \brief While some triangle of the shape-only triangulation of `x` has a smaller angle than
  `input_angle` (the input's smallest), the vertices of those triangles' polygons are moved back
  towards their positions in `input` (half of their displacement, up to four times, then all of
  it); if that does not do within 24 rounds, or the result intersects itself, `x` becomes the
  input. Sets `report.min_angle` and `report.angle_restored_vertices`, and counts the check (and a
  restore) it runs.
  \tparam Checks `Refinement_checks`
*/
template <typename Checks, typename Point_3>
void keep_min_angle(std::vector<Point_3>& x, const std::vector<Point_3>& input, double input_angle,
                    Checks& checks, Refinement_report& report)
{
  using FT = typename CGAL::Kernel_traits<Point_3>::Kernel::FT;
  const std::vector<Point_3> refined = x;
  std::vector<FT> t(x.size(), FT(1));
  std::vector<std::size_t> low;
  bool changed = false;
  for(int round = 0;; ++round)
  {
    const double a = checks.min_angle(x, input_angle, low);
    report.min_angle = a;
    if(low.empty() && a >= 0) break;
    if(round == 24 || a < 0)
    {
      x = input;
      report.min_angle = input_angle;
      report.angle_restored_vertices = x.size();
      return;
    }
    for(std::size_t v : low)
      if(t[v] > 0)
      {
        if(t[v] == FT(1)) ++report.angle_restored_vertices;
        t[v] = round < 4 ? t[v] / 2 : FT(0);
        x[v] = input[v] + t[v] * (refined[v] - input[v]);
      }
    changed = true;
  }
  if(changed)
  {
    ++report.self_intersection_checks;
    if(checks.self_intersects(x))
    {
      ++report.restored_states;
      x = input;
      report.min_angle = input_angle;
    }
  }
}

} // namespace internal
} // namespace CGAL_tubes

#endif // CGAL_TUBES_INTERNAL_KEEP_MIN_ANGLE_H
