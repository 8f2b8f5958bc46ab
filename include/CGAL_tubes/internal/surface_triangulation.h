// Copyright (c) 2026 CGAL_tubes developers.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_TUBES_INTERNAL_SURFACE_TRIANGULATION_H
#define CGAL_TUBES_INTERNAL_SURFACE_TRIANGULATION_H

// The triangulation of a polygon mesh whose diagonals follow a surface (see
// `triangulate_tube_mesh()` with a `TriangleDeviation`), on plain arrays: what the output, its
// validation and the surface fit of stage 2 (`Centerline_external_force`) all triangulate with,
// so that the fit works on the triangles that will be output.

#include <CGAL_tubes/internal/parallel_for.h>
#include <CGAL_tubes/internal/polygon_triangulation.h>

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <unordered_map>
#include <unordered_set>
#include <vector>

namespace CGAL_tubes {
namespace internal {

/*
  Triangulates every face (vertex indices into x, in orientation order) without new vertices.
  Returns the triangles face after face; face_of[t] is the face of triangle t. Faces are solved
  independently (in parallel when asked) with only the polygon edges forbidden as diagonals, then
  conflicts (a diagonal two faces want) are settled in face order: the result does not depend on
  the schedule.
*/
template <typename Deviation>
std::vector<std::array<std::size_t, 3>>
triangulate_faces_near_surface(const std::vector<std::array<double, 3>>& x,
                               const std::vector<std::vector<std::size_t>>& faces, const Deviation& deviation,
                               bool parallel, std::vector<std::size_t>& face_of)
{
  const std::uint64_t n = x.size();
  auto key = [n](std::size_t a, std::size_t b) {
    return a < b ? std::uint64_t(a) * n + b : std::uint64_t(b) * n + a;
  };
  std::unordered_set<std::uint64_t> edges;
  for(const auto& fv : faces)
    for(std::size_t j = 0; j < fv.size(); ++j) edges.insert(key(fv[j], fv[(j + 1) % fv.size()]));

  auto gather = [&](const std::vector<std::size_t>& fv, std::vector<std::array<double, 3>>& pts,
                    std::vector<std::size_t>& ids) {
    pts.clear(); ids.clear();
    for(std::size_t v : fv) pts.push_back(x[v]);
    // Local ids detect repeated vertices within the face.
    for(std::size_t i = 0; i < fv.size(); ++i)
    {
      std::size_t id = i;
      for(std::size_t j = 0; j < i; ++j) if(fv[j] == fv[i]) { id = ids[j]; break; }
      ids.push_back(id);
    }
  };

  // The floor: the thinnest triangle of the shape-only triangulation of the whole mesh.
  const double deg = 3.14159265358979323846 / 180;
  std::vector<double> face_floor(faces.size(), std::numeric_limits<double>::infinity());
  for_each_index(faces.size(), parallel, [&](std::size_t f) {
    std::vector<std::array<double, 3>> pts;
    std::vector<std::size_t> ids;
    const auto& fv = faces[f];
    gather(fv, pts, ids);
    for(const auto& t : triangulate_polygon(pts, ids, [&](std::size_t i, std::size_t j) {
          return edges.count(key(fv[i], fv[j])) > 0;
        }))
      face_floor[f] = std::min(face_floor[f], triangle_min_angle_deg({pts[t[0]], pts[t[1]], pts[t[2]]}) * deg);
  });
  double floor_rad = std::numeric_limits<double>::infinity();
  for(double a : face_floor) floor_rad = std::min(floor_rad, a);

  std::vector<std::vector<std::array<std::size_t, 3>>> local(faces.size());
  for_each_index(faces.size(), parallel, [&](std::size_t f) {
    std::vector<std::array<double, 3>> pts;
    std::vector<std::size_t> ids;
    const auto& fv = faces[f];
    gather(fv, pts, ids);
    local[f] = triangulate_polygon(pts, ids, [&](std::size_t i, std::size_t j) {
      return edges.count(key(fv[i], fv[j])) > 0;
    }, deviation, floor_rad);
  });

  // Diagonals, in face order. Two faces sharing two vertices that are not adjacent in either
  // cannot both join them: the later face takes another triangulation, unless that one is below
  // the floor, in which case the earlier faces give the diagonal up if they can stay above it.
  std::unordered_map<std::uint64_t, std::size_t> diagonal_owner;
  std::vector<std::array<double, 3>> pts;
  std::vector<std::size_t> ids;
  auto diagonals_of = [&](std::size_t f, const std::vector<std::array<std::size_t, 3>>& tris) {
    std::vector<std::uint64_t> d;
    const auto& fv = faces[f];
    for(const auto& t : tris)
      for(int e = 0; e < 3; ++e)
      {
        const std::uint64_t k = key(fv[t[e]], fv[t[(e + 1) % 3]]);
        if(edges.count(k) == 0) d.push_back(k);
      }
    std::sort(d.begin(), d.end());
    d.erase(std::unique(d.begin(), d.end()), d.end());
    return d;
  };
  auto solve = [&](std::size_t f, const std::unordered_set<std::uint64_t>& also) {
    const auto& fv = faces[f];
    gather(fv, pts, ids);
    return triangulate_polygon(pts, ids, [&](std::size_t i, std::size_t j) {
      const std::uint64_t k = key(fv[i], fv[j]);
      return edges.count(k) > 0 || diagonal_owner.count(k) > 0 || also.count(k) > 0;
    }, deviation, floor_rad);
  };
  auto above_floor = [&](std::size_t f, const std::vector<std::array<std::size_t, 3>>& tris) {
    const auto& fv = faces[f];
    for(const auto& t : tris)
      if(triangle_min_angle_deg({x[fv[t[0]]], x[fv[t[1]]], x[fv[t[2]]]}) * deg < floor_rad - 1e-9) return false;
    return true;
  };
  const std::unordered_set<std::uint64_t> none;
  for(std::size_t f = 0; f < faces.size(); ++f)
  {
    std::vector<std::size_t> owners;
    for(std::uint64_t k : diagonals_of(f, local[f]))
    {
      const auto it = diagonal_owner.find(k);
      if(it != diagonal_owner.end()) owners.push_back(it->second);
    }
    if(!owners.empty())
    {
      auto alternative = solve(f, none);
      bool keep = false;
      if(!above_floor(f, alternative))
      {
        // The earlier owners triangulate again without the diagonals f wants.
        std::sort(owners.begin(), owners.end());
        owners.erase(std::unique(owners.begin(), owners.end()), owners.end());
        const auto wanted = diagonals_of(f, local[f]);
        const std::unordered_set<std::uint64_t> also(wanted.begin(), wanted.end());
        std::vector<std::vector<std::array<std::size_t, 3>>> before;
        for(std::size_t g : owners)
        {
          before.push_back(local[g]);
          for(std::uint64_t k : diagonals_of(g, local[g])) diagonal_owner.erase(k);
        }
        keep = true;
        for(std::size_t i = 0; i < owners.size() && keep; ++i)
        {
          const std::size_t g = owners[i];
          local[g] = solve(g, also);
          keep = above_floor(g, local[g]) && local[g].size() + 2 == faces[g].size();
          for(std::uint64_t k : diagonals_of(g, local[g])) diagonal_owner[k] = g;
        }
        if(!keep)
          for(std::size_t i = 0; i < owners.size(); ++i)
          {
            const std::size_t g = owners[i];
            for(std::uint64_t k : diagonals_of(g, local[g]))
            {
              const auto it = diagonal_owner.find(k);
              if(it != diagonal_owner.end() && it->second == g) diagonal_owner.erase(it);
            }
            local[g] = before[i];
            for(std::uint64_t k : diagonals_of(g, local[g])) diagonal_owner[k] = g;
          }
      }
      if(!keep) local[f] = std::move(alternative);
    }
    for(std::uint64_t k : diagonals_of(f, local[f])) diagonal_owner[k] = f;
  }

  std::vector<std::array<std::size_t, 3>> out;
  face_of.clear();
  for(std::size_t f = 0; f < faces.size(); ++f)
    for(const auto& t : local[f])
    {
      out.push_back({faces[f][t[0]], faces[f][t[1]], faces[f][t[2]]});
      face_of.push_back(f);
    }
  return out;
}

} // namespace internal
} // namespace CGAL_tubes

#endif // CGAL_TUBES_INTERNAL_SURFACE_TRIANGULATION_H
