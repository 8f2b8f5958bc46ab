// Copyright (c) 2026 CGAL_tubes developers.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_TUBES_INTERNAL_ACCURACY_DISTANCES_H
#define CGAL_TUBES_INTERNAL_ACCURACY_DISTANCES_H

// The two directions of `compute_tube_accuracy()` (DESIGN section 7), each on its own: distances
// from points of the mesh to the ideal surface, and from points of the ideal surface to the mesh.
// Figures are doubles: they are statistics for reports, not geometry.

#include <CGAL_tubes/Ideal_tube_surface.h>
#include <CGAL_tubes/Tube_accuracy.h>

#include <CGAL/AABB_face_graph_triangle_primitive.h>
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/Kernel_traits.h>
#include <CGAL/boost/graph/iterator.h>
#include <CGAL/number_utils.h>

#include <boost/property_map/property_map.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <random>
#include <vector>

namespace CGAL_tubes {
namespace internal {

/// Absolute distances, and those relative to the local radius (where it is positive).
struct Distance_samples
{
  std::vector<double> abs, rel;

  void add(double d, double radius)
  {
    abs.push_back(d);
    if(radius > 0) rel.push_back(d / radius);
  }
};

/// Uniform points on a triangle mesh: an area-weighted choice of the triangle, then a uniform point in it.
class Area_weighted_triangle_sampler
{
public:
  template <typename TriangleMesh, typename VPM>
  Area_weighted_triangle_sampler(const TriangleMesh& tm, const VPM& vpm)
  {
    for(auto f : faces(tm))
    {
      std::array<std::array<double, 3>, 3> t;
      int k = 0;
      for(auto v : CGAL::vertices_around_face(halfedge(f, tm), tm))
      {
        if(k == 3) break;
        const auto& p = get(vpm, v);
        t[k++] = {CGAL::to_double(p.x()), CGAL::to_double(p.y()), CGAL::to_double(p.z())};
      }
      const double u[3] = {t[1][0] - t[0][0], t[1][1] - t[0][1], t[1][2] - t[0][2]};
      const double w[3] = {t[2][0] - t[0][0], t[2][1] - t[0][1], t[2][2] - t[0][2]};
      const double c[3] = {u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]};
      total_ += 0.5 * std::sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]);
      tri_.push_back(t);
      cumulative_.push_back(total_);
    }
  }

  /// The total area; no point can be drawn when it is 0.
  double area() const { return total_; }

  /*!
    Calls `fn(x, y, z)` for `n` points drawn with a Mersenne twister seeded with `seed`
    (deterministic for a seed), two uniform numbers per point after the triangle's.
  */
  template <typename Fn>
  void draw(std::size_t n, unsigned seed, const Fn& fn) const
  {
    std::mt19937 rng(seed);
    auto uniform = [&rng]() { return (double(rng()) + 0.5) * (1.0 / 4294967296.0); };
    for(std::size_t s = 0; s < n; ++s)
    {
      std::size_t i = std::size_t(std::upper_bound(cumulative_.begin(), cumulative_.end(), uniform() * total_) -
                                  cumulative_.begin());
      if(i >= tri_.size()) i = tri_.size() - 1;
      const double r1 = std::sqrt(uniform()), r2 = uniform();
      const double a = 1 - r1, b = r1 * (1 - r2), c = r1 * r2;
      const auto& t = tri_[i];
      fn(a * t[0][0] + b * t[1][0] + c * t[2][0], a * t[0][1] + b * t[1][1] + c * t[2][1],
         a * t[0][2] + b * t[1][2] + c * t[2][2]);
    }
  }

private:
  std::vector<std::array<std::array<double, 3>, 3>> tri_;
  std::vector<double> cumulative_;
  double total_ = 0;
};

/*
  Mesh to ideal: the mesh's vertices, then `samples` points drawn on its triangles (seed `seed`);
  distance = |signed distance| to the union of round cones, relative to the attaining cone's radius.
*/
template <typename TriangleMesh, typename VPM, typename Kernel>
Distance_samples mesh_to_ideal_distances(const TriangleMesh& tm, const VPM& vpm, const Ideal_tube_surface<Kernel>& ideal,
                                         std::size_t samples, unsigned seed)
{
  using Ideal_point = typename Kernel::Point_3;
  Distance_samples out;
  auto measure = [&](double x, double y, double z) {
    const auto q = ideal.query(Ideal_point(x, y, z));
    out.add(std::abs(CGAL::to_double(q.signed_distance)), CGAL::to_double(q.local_radius));
  };
  for(auto v : vertices(tm))
  {
    const auto& p = get(vpm, v);
    measure(CGAL::to_double(p.x()), CGAL::to_double(p.y()), CGAL::to_double(p.z()));
  }
  const Area_weighted_triangle_sampler sampler(tm, vpm);
  if(sampler.area() > 0) sampler.draw(samples, seed, measure);
  return out;
}

/*
  Ideal to mesh: `samples` points of `ideal.sample_boundary()` (seed `seed`); distance to the mesh
  through a CGAL `AABB_tree` of its triangles, relative to the sample's local radius. Nothing for a
  mesh without faces.
*/
template <typename TriangleMesh, typename VPM, typename Kernel>
Distance_samples ideal_to_mesh_distances(const TriangleMesh& tm, const VPM& vpm, const Ideal_tube_surface<Kernel>& ideal,
                                         std::size_t samples, unsigned seed)
{
  using Mesh_point = typename boost::property_traits<VPM>::value_type;
  using MK = typename CGAL::Kernel_traits<Mesh_point>::Kernel;
  using Primitive = CGAL::AABB_face_graph_triangle_primitive<TriangleMesh, VPM>;
  using Tree = CGAL::AABB_tree<CGAL::AABB_traits<MK, Primitive>>;
  Distance_samples out;
  if(faces(tm).first == faces(tm).second) return out;
  Tree tree(faces(tm).first, faces(tm).second, tm, vpm);
  tree.accelerate_distance_queries();
  for(const auto& [p, r] : ideal.sample_boundary(samples, seed))
  {
    const Mesh_point q(CGAL::to_double(p.x()), CGAL::to_double(p.y()), CGAL::to_double(p.z()));
    out.add(std::sqrt(CGAL::to_double(tree.squared_distance(q))), CGAL::to_double(r));
  }
  return out;
}

/*
  The accuracy of the triangle mesh `tm` (points of `vpm`) against `ideal` in both directions, the
  worker of `compute_tube_accuracy()`: mesh samples use `seed`, ideal samples `seed + 1`.
*/
template <typename TriangleMesh, typename VPM, typename Kernel>
Tube_accuracy tube_accuracy(const TriangleMesh& tm, const VPM& vpm, const Ideal_tube_surface<Kernel>& ideal,
                            std::size_t samples_per_direction, unsigned seed)
{
  Distance_samples to_ideal = mesh_to_ideal_distances(tm, vpm, ideal, samples_per_direction, seed);
  Distance_samples to_mesh = ideal_to_mesh_distances(tm, vpm, ideal, samples_per_direction, seed + 1);
  Tube_accuracy acc;
  acc.mesh_to_ideal_abs = Distance_statistics::of(to_ideal.abs);
  acc.mesh_to_ideal_rel = Distance_statistics::of(to_ideal.rel);
  acc.ideal_to_mesh_abs = Distance_statistics::of(to_mesh.abs);
  acc.ideal_to_mesh_rel = Distance_statistics::of(to_mesh.rel);
  return acc;
}

} // namespace internal
} // namespace CGAL_tubes

#endif // CGAL_TUBES_INTERNAL_ACCURACY_DISTANCES_H
