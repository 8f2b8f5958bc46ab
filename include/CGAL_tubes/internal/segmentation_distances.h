// Copyright (c) 2026 CGAL_tubes developers.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_TUBES_INTERNAL_SEGMENTATION_DISTANCES_H
#define CGAL_TUBES_INTERNAL_SEGMENTATION_DISTANCES_H

// The two directions of `Segmentation_distance`, sub-voxel both: a measure that snapped to voxel
// centres would report half a voxel of error for a mesh on the exact surface.

#include <CGAL_tubes/Segmentation_distance.h>
#include <CGAL_tubes/Tube_accuracy.h>
#include <CGAL_tubes/Volume_image.h>
#include <CGAL_tubes/internal/accuracy_distances.h>
#include <CGAL_tubes/internal/segmentation_search.h>

#include <CGAL/AABB_face_graph_triangle_primitive.h>
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/Kernel_traits.h>
#include <CGAL/number_utils.h>

#include <boost/property_map/property_map.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <optional>
#include <vector>

namespace CGAL_tubes {
namespace internal {

/// An axis-aligned world box.
struct World_box
{
  std::array<double, 3> lo{{0, 0, 0}}, hi{{0, 0, 0}};
  bool contains(const std::array<double, 3>& p) const
  {
    for(int a = 0; a < 3; ++a)
      if(p[a] < lo[a] || p[a] > hi[a]) return false;
    return true;
  }
};

/*!
  The segmentation's surface points: on every edge between two neighbouring voxel centres where
  the field changes sign, the root of the linear interpolation (trilinear interpolation is linear
  there, so the point is on the interpolated surface), kept where it lies in `box`; every
  `stride`-th when there are more than `at_most`.
*/
inline std::vector<std::array<double, 3>> segmentation_surface_points(const Volume_image& field, const World_box& box,
                                                                      std::size_t at_most)
{
  std::vector<std::array<double, 3>> out;
  const auto& s = field.size;
  for(std::size_t k = 0; k < s[2]; ++k)
    for(std::size_t j = 0; j < s[1]; ++j)
      for(std::size_t i = 0; i < s[0]; ++i)
      {
        const double v = field.value(i, j, k);
        const std::size_t idx[3] = {i, j, k};
        for(int a = 0; a < 3; ++a)
        {
          if(idx[a] + 1 >= s[a]) continue;
          std::size_t n[3] = {i, j, k};
          ++n[a];
          const double w = field.value(n[0], n[1], n[2]);
          if((v < 0) == (w < 0)) continue;
          std::array<double, 3> ijk{{double(i), double(j), double(k)}};
          ijk[a] += v / (v - w);
          const auto p = field.world_of_index(ijk);
          if(box.contains(p)) out.push_back(p);
        }
      }
  if(at_most > 0 && out.size() > at_most)
  {
    const std::size_t stride = (out.size() + at_most - 1) / at_most;
    std::vector<std::array<double, 3>> kept;
    for(std::size_t t = 0; t < out.size(); t += stride) kept.push_back(out[t]);
    out.swap(kept);
  }
  return out;
}

/// The shortest distance from `p` to a zero crossing of f along its (central-difference)
/// gradient or a world axis, within `reach`; none if no line finds one.
template <typename F>
std::optional<double> distance_to_zero_set(const F& f, const std::array<double, 3>& p, double voxel, double reach)
{
  const double h = 0.25 * voxel;
  std::array<double, 3> g{{0, 0, 0}};
  for(int a = 0; a < 3; ++a)
  {
    std::array<double, 3> e{{0, 0, 0}};
    e[a] = 1;
    g[a] = f(along(p, e, h)) - f(along(p, e, -h));
  }
  const double gl = std::sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]);
  std::optional<double> best;
  auto try_line = [&](const std::array<double, 3>& u) {
    const auto t = closest_crossing(f, p, u, best ? std::min(reach, std::abs(*best)) : reach, h, false, 1e-3 * voxel);
    if(t && (!best || std::abs(*t) < *best)) best = std::abs(*t);
  };
  if(gl > 0) try_line({{g[0] / gl, g[1] / gl, g[2] / gl}});
  for(int a = 0; a < 3; ++a)
  {
    std::array<double, 3> e{{0, 0, 0}};
    e[a] = 1;
    try_line(e);
  }
  return best;
}

/*!
  The distances between the triangle mesh `tm` and the zero set of `f` (negative inside): mesh
  points (vertices, then `samples` area-weighted points with `seed`) to the zero set, and the
  zero set's points `surface` to the mesh (AABB tree). `voxel` converts to voxels.
*/
template <typename TriangleMesh, typename VPM, typename F>
Segmentation_distance segmentation_distance(const TriangleMesh& tm, const VPM& vpm, const F& f,
                                            const std::vector<std::array<double, 3>>& surface, double voxel,
                                            double reach, std::size_t samples, unsigned seed)
{
  Segmentation_distance out;
  out.voxel_size = voxel;
  out.reach = reach;
  std::vector<double> to_seg;
  auto measure = [&](double x, double y, double z) {
    const auto d = distance_to_zero_set(f, {{x, y, z}}, voxel, reach);
    if(d) to_seg.push_back(*d);
    else ++out.unresolved;
  };
  for(auto v : vertices(tm))
  {
    const auto& p = get(vpm, v);
    measure(CGAL::to_double(p.x()), CGAL::to_double(p.y()), CGAL::to_double(p.z()));
  }
  const Area_weighted_triangle_sampler sampler(tm, vpm);
  if(sampler.area() > 0) sampler.draw(samples, seed, measure);
  std::vector<double> to_seg_vx(to_seg);
  for(double& d : to_seg_vx) d /= voxel;
  out.mesh_to_segmentation_mm = Distance_statistics::of(to_seg);
  out.mesh_to_segmentation_voxels = Distance_statistics::of(to_seg_vx);

  using Mesh_point = typename boost::property_traits<VPM>::value_type;
  using MK = typename CGAL::Kernel_traits<Mesh_point>::Kernel;
  using Primitive = CGAL::AABB_face_graph_triangle_primitive<TriangleMesh, VPM>;
  using Tree = CGAL::AABB_tree<CGAL::AABB_traits<MK, Primitive>>;
  if(faces(tm).first == faces(tm).second) return out;
  Tree tree(faces(tm).first, faces(tm).second, tm, vpm);
  tree.accelerate_distance_queries();
  std::vector<double> to_mesh, to_mesh_vx;
  for(const auto& p : surface)
  {
    const double d = std::sqrt(CGAL::to_double(tree.squared_distance(Mesh_point(p[0], p[1], p[2]))));
    to_mesh.push_back(d);
    to_mesh_vx.push_back(d / voxel);
  }
  out.segmentation_to_mesh_mm = Distance_statistics::of(to_mesh);
  out.segmentation_to_mesh_voxels = Distance_statistics::of(to_mesh_vx);
  return out;
}

} // namespace internal
} // namespace CGAL_tubes

#endif // CGAL_TUBES_INTERNAL_SEGMENTATION_DISTANCES_H
