// Copyright (c) 2026 CGAL_tubes developers.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_TUBES_EXTERNAL_FORCE_H
#define CGAL_TUBES_EXTERNAL_FORCE_H

// External forces of the deformable model of stage 2 (paper 3.3, DESIGN.md section 5).
//
// Concept `ExternalForce` (what `refine_tube_mesh()` calls), for a kernel K:
//
//     K::Vector_3 operator()(const K::Point_3& p, const K::Vector_3& n, std::size_t i) const;
//
//   p  the current position of the vertex,
//   n  its unit normal (the outward normal of the plane of its three neighbours; the null vector
//      when the neighbours are collinear),
//   i  its index: the position of the vertex in `vertices(mesh)` (the index of the per-vertex
//      parameter vectors of `Refinement_parameters`).
//   Returns the force (a displacement towards the data, in mesh units: the model scales it by beta).
//   It is called once per vertex and iteration, concurrently from several threads when TBB is used,
//   so it must be const-callable without data races. Any lambda with this signature is a model.

#include <CGAL_tubes/Centerline_topology.h>
#include <CGAL_tubes/Ideal_tube_surface.h>

#include <cmath>
#include <cstddef>
#include <memory>

namespace CGAL_tubes {

/*!
  \brief Pulls each vertex towards the ideal surface of a centerline (the union of round cones,
  DESIGN.md section 7): F_ext = closest - P, or its component along the vertex normal.

  The surface is shared (a `std::shared_ptr`), so copies of the force are cheap and a force made
  from a topology owns what it needs. Queries are const and thread-safe.
  \tparam Kernel a CGAL kernel with a floating-point `FT`
*/
template <typename Kernel>
class Centerline_external_force
{
public:
  using FT = typename Kernel::FT;
  using Point_3 = typename Kernel::Point_3;
  using Vector_3 = typename Kernel::Vector_3;

  /// Builds the ideal surface of `topo`. With `normal_only`, only the component along N acts.
  explicit Centerline_external_force(const Centerline_topology<Kernel>& topo, bool normal_only = false)
    : surface_(std::make_shared<const Ideal_tube_surface<Kernel>>(topo)), normal_only_(normal_only)
  {}
  /// Uses an existing ideal surface.
  explicit Centerline_external_force(std::shared_ptr<const Ideal_tube_surface<Kernel>> surface,
                                     bool normal_only = false)
    : surface_(std::move(surface)), normal_only_(normal_only)
  {}

  /// Returns the force at `p` with unit normal `n` (the index is unused).
  Vector_3 operator()(const Point_3& p, const Vector_3& n, std::size_t /*i*/) const
  {
    const auto q = surface_->query(p);
    if(!std::isfinite(CGAL::to_double(q.signed_distance))) return Vector_3(0, 0, 0); // no cone
    Vector_3 f = q.closest - p;
    if(offset_ != 0)
    {
      // Aim `offset_` local radii outside the surface: the flat facets between vertices then
      // straddle the ideal surface instead of lying inside it (DESIGN 4.4).
      const double len = std::sqrt(CGAL::to_double(f.squared_length()));
      if(len > 0)
      {
        const Vector_3 out = (CGAL::to_double(q.signed_distance) > 0 ? -f : f) / len;
        f = f + out * (offset_ * q.local_radius);
      }
    }
    return normal_only_ ? (f * n) * n : f;
  }

  /// Sets the target offset, in local radii outside the ideal surface (0 = on it).
  void set_offset(FT offset) { offset_ = offset; }

  const Ideal_tube_surface<Kernel>& surface() const { return *surface_; }
  bool normal_only() const { return normal_only_; }

private:
  std::shared_ptr<const Ideal_tube_surface<Kernel>> surface_;
  bool normal_only_;
  FT offset_ = 0;
};

/*! \brief A model of `ExternalForce` that exerts no force: the refinement then only regularises. */
template <typename Kernel>
struct Null_external_force
{
  typename Kernel::Vector_3 operator()(const typename Kernel::Point_3&, const typename Kernel::Vector_3&,
                                       std::size_t) const
  {
    return typename Kernel::Vector_3(0, 0, 0);
  }
};

} // namespace CGAL_tubes

#endif // CGAL_TUBES_EXTERNAL_FORCE_H
