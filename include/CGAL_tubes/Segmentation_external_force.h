// Copyright (c) 2026 CGAL_tubes developers.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_TUBES_SEGMENTATION_EXTERNAL_FORCE_H
#define CGAL_TUBES_SEGMENTATION_EXTERNAL_FORCE_H

// The paper's second external force (3.3): "in case of a present binary segmentation ...,
// external forces are calculated by searching the closest boundary voxel in the direction of each
// vertex' normal" (DESIGN.md section 5). A model of the concept `ExternalForce`.

#include <CGAL_tubes/External_force.h>
#include <CGAL_tubes/Segmentation_inside.h>
#include <CGAL_tubes/internal/point_conversion.h>
#include <CGAL_tubes/internal/segmentation_search.h>

#include <CGAL/number_utils.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <memory>
#include <optional>
#include <utility>
#include <vector>

namespace CGAL_tubes {

/*!
  \brief Pulls each vertex along its normal to the closest inside -> outside transition of a
  segmentation (`Segmentation_inside`, sub-voxel), searched along +/- the normal up to
  max(`search_radii` local radii, `search_voxels` voxels) (`Segmentation_parameters`); where the
  search finds none (the segmentation ends, a gap, the vertex is too far), the centerline force
  `fallback` acts instead, so the mesh never drifts where the data says nothing.

  Only transitions where the function rises through zero along the normal count: a vertex pulled
  into a neighbouring vessel would have to cross its surface the other way.
  \tparam Kernel a CGAL kernel with a floating-point `FT`
*/
template <typename Kernel>
class Segmentation_external_force
{
public:
  using FT = typename Kernel::FT;
  using Point_3 = typename Kernel::Point_3;
  using Vector_3 = typename Kernel::Vector_3;

  Segmentation_external_force(std::shared_ptr<const Segmentation_inside> inside,
                              Centerline_external_force<Kernel> fallback, double search_radii, double search_voxels)
    : inside_(std::move(inside)), fallback_(std::move(fallback)), search_radii_(search_radii),
      search_voxels_(search_voxels)
  {}

  /// The force at `p` with unit normal `n`: t n to the transition at p + t n, else the fallback's.
  Vector_3 operator()(const Point_3& p, const Vector_3& n, std::size_t i) const
  {
    const std::optional<double> t = transition(p, n);
    if(i < found_storage_->size()) (*found_storage_)[i] = t ? 1 : 0;
    if(!t) return fallback_(p, n, i);
    return FT(*t) * n;
  }

  /// The signed distance along `n` from `p` to the transition, if the search finds one.
  std::optional<double> transition(const Point_3& p, const Vector_3& n) const
  {
    const internal::Vec3d u = internal::to_array(n);
    if(u[0] == 0 && u[1] == 0 && u[2] == 0) return std::nullopt;
    const double voxel = inside_->voxel_size();
    const double radius = CGAL::to_double(fallback_.surface().query(p).local_radius);
    const double reach = (std::max)(search_radii_ * (std::isfinite(radius) ? radius : 0.), search_voxels_ * voxel);
    return internal::closest_crossing(*inside_, internal::to_array(p), u, reach, 0.5 * voxel, true, 1e-3 * voxel);
  }

  /// Forwards to the fallback (its surface fit) and resets the count of vertices that found the segmentation.
  void begin_iteration(const std::vector<Point_3>& x, const std::vector<std::vector<std::size_t>>& faces,
                       bool parallel) const
  {
    found_storage_->assign(x.size(), 0);
    fallback_.begin_iteration(x, faces, parallel);
  }

  /// Of the last iteration's vertices, how many the segmentation pulled (the others: the fallback).
  std::size_t vertices_on_segmentation() const
  {
    return std::size_t(std::count(found_storage_->begin(), found_storage_->end(), char(1)));
  }
  std::size_t vertices() const { return found_storage_->size(); }

  const Segmentation_inside& inside() const { return *inside_; }
  const Centerline_external_force<Kernel>& fallback() const { return fallback_; }

private:
  std::shared_ptr<const Segmentation_inside> inside_;
  Centerline_external_force<Kernel> fallback_;
  double search_radii_, search_voxels_;
  // Per vertex of the current iteration: whether the segmentation pulled it. Each call writes its
  // own slot; begin_iteration() sizes it from one thread. Shared so that copies made by the
  // refinement still report to the caller's force.
  std::shared_ptr<std::vector<char>> found_storage_ = std::make_shared<std::vector<char>>();
};

} // namespace CGAL_tubes

#endif // CGAL_TUBES_SEGMENTATION_EXTERNAL_FORCE_H
