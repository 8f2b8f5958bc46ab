// Copyright (c) 2026 CGAL_tubes developers.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_TUBES_INTERNAL_RING_STITCHING_H
#define CGAL_TUBES_INTERNAL_RING_STITCHING_H

// The polygon insertion of paper 3.2 (Fig. 2 and 3), on the triangulation side.
//
// A 2-simplex mesh is the topological dual of a triangulation (Delingette 1999). Inserting a
// cross-section Q of m vertices on top of a polygon f of k edges, with m new vertices S_j on the
// edges of f, adds k + m simplex vertices of degree 3 and changes no old degree: in the dual it is
// one triangle strip between two vertex loops of sizes k and m. Stage 1 therefore builds strips
// between loops and takes the dual once at the end; the same stitcher serves tubes, junctions and
// caps, and rings of different sizes are simply strips with more triangles on one side.

#include <CGAL_tubes/internal/round_cone.h>

#include <array>
#include <cstddef>
#include <limits>
#include <vector>

namespace CGAL_tubes {
namespace internal {

/*!
  Stitches loop `a` to loop `b` (both listed in the same rotational sense about the strip's axis)
  and appends the triangles, each oriented a[i] -> a[i+1] -> b[j] (or a[i] -> b[j+1] -> b[j]), to
  `out`. The cyclic shift of `b` minimises the total connection length (paper 3.2: "polygons are
  oriented so that the overall connection edge length is minimized"); the zipper then advances on
  the loop whose next diagonal is shorter. Returns the shift used.
*/
inline std::size_t stitch_loops(const std::vector<std::size_t>& a, const std::vector<std::size_t>& b,
                                const std::vector<Vec3d>& pos,
                                std::vector<std::array<std::size_t, 3>>& out)
{
  const std::size_t k = a.size(), m = b.size();
  // Best shift: pair a's vertices with b's at the same fraction of the loop.
  std::size_t best_shift = 0;
  double best = std::numeric_limits<double>::infinity();
  for(std::size_t s = 0; s < m; ++s)
  {
    double total = 0;
    const std::size_t n = std::max(k, m);
    for(std::size_t i = 0; i < n; ++i)
    {
      const std::size_t ia = (i * k) / n, ib = ((i * m) / n + s) % m;
      total += norm3(sub3(pos[a[ia]], pos[b[ib]]));
    }
    if(total < best) { best = total; best_shift = s; }
  }
  std::size_t i = 0, j = 0;
  while(i < k || j < m)
  {
    const std::size_t a0 = a[i % k], a1 = a[(i + 1) % k];
    const std::size_t b0 = b[(j + best_shift) % m], b1 = b[(j + 1 + best_shift) % m];
    bool advance_a;
    if(i == k) advance_a = false;
    else if(j == m) advance_a = true;
    else
    {
      // Keep the zipper proportional, and break ties by the shorter diagonal.
      const double da = norm3(sub3(pos[a1], pos[b0])), db = norm3(sub3(pos[a0], pos[b1]));
      const double fa = double(i + 1) / double(k), fb = double(j + 1) / double(m);
      if(std::abs(fa - fb) > 0.5 / double(std::min(k, m))) advance_a = fa < fb;
      else advance_a = da <= db;
    }
    if(advance_a) { out.push_back({a0, a1, b0}); ++i; }
    else { out.push_back({a0, b1, b0}); ++j; }
  }
  return best_shift;
}

} // namespace internal
} // namespace CGAL_tubes

#endif // CGAL_TUBES_INTERNAL_RING_STITCHING_H
