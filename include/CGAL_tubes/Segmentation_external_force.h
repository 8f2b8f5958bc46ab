// Copyright (c) 2026 CGAL_tubes developers.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_TUBES_SEGMENTATION_EXTERNAL_FORCE_H
#define CGAL_TUBES_SEGMENTATION_EXTERNAL_FORCE_H

// The paper's second external force (3.3): "in case of a present binary segmentation ...,
// external forces are calculated by searching the closest boundary voxel in the direction of each
// vertex' normal" (DESIGN.md section 5). A model of the concept `ExternalForce`.

#include <CGAL_tubes/External_force.h>
#include <CGAL_tubes/Segmentation_inside.h>
#include <CGAL_tubes/internal/parallel_for.h>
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

  With `set_surface_fit(true)` (what the pipeline uses with `Tube_meshing_parameters::fit_surface`)
  the facets, not the vertices, are pulled to the surface, as `Centerline_external_force` does
  with the ideal surface: vertices on the surface leave the flat facets inside it (test
  test_segmentation.cpp: a mean distance of 0.25 voxel on the elliptical tube and 0.27 on the
  stenosis, against 0.15 and 0.22 with the fit).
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
    if(surface_fit_ && i < fit_->b.size()) return fit_step(p, n, i);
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
    return internal::closest_crossing(*inside_, internal::to_array(p), u, reach_at(p), 0.5 * voxel, true, 1e-3 * voxel);
  }

  /// How far the search looks from `p`: max(search_radii local radii, search_voxels voxels).
  double reach_at(const Point_3& p) const
  {
    const double radius = CGAL::to_double(fallback_.surface().query(p).local_radius);
    return (std::max)(search_radii_ * (std::isfinite(radius) ? radius : 0.), search_voxels_ * inside_->voxel_size());
  }

  /// Fits the facets instead of the vertices to the segmentation (see `begin_iteration()`).
  void set_surface_fit(bool on) { surface_fit_ = on; }

  /// Forwards to the fallback (its surface fit) and resets the count of vertices that found the segmentation.
  void begin_iteration(const std::vector<Point_3>& x, const std::vector<std::vector<std::size_t>>& faces,
                       bool parallel) const
  {
    found_storage_->assign(x.size(), 0);
    fallback_.begin_iteration(x, faces, parallel);
    if(surface_fit_) fit_facets(x, faces, parallel);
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
  // The surface fit (the scheme of `Centerline_external_force::begin_iteration()`, paper 3.3 with
  // the segmentation as the data): each face is fanned from its centroid; at the three quadrature
  // points of each fan triangle the signed distance d to the segmentation's surface is the
  // outward transition found along the triangle's normal g (d = -t for the surface at p + t g);
  // samples without one weigh nothing. Per vertex b = sum(w lambda d g) and M = sum(w lambda g g^T),
  // and the step along the vertex's normal n is delta = -n.b / n^T M n (Gauss-Newton, no overshoot).
  struct Fit
  {
    std::vector<std::array<double, 3>> b, n;
    std::vector<std::array<double, 6>> m;
    std::vector<double> reach;
  };
  struct Sample { double w = 0, d = 0; std::array<double, 3> g{{0, 0, 0}}; };
  static constexpr double bary_[3][3] = {{2. / 3, 1. / 6, 1. / 6}, {1. / 6, 2. / 3, 1. / 6}, {1. / 6, 1. / 6, 2. / 3}};

  void fit_facets(const std::vector<Point_3>& x, const std::vector<std::vector<std::size_t>>& faces, bool parallel) const
  {
    Fit& fit = *fit_;
    fit.b.assign(x.size(), std::array<double, 3>{{0, 0, 0}});
    fit.n.assign(x.size(), std::array<double, 3>{{0, 0, 0}});
    fit.m.assign(x.size(), std::array<double, 6>{{0, 0, 0, 0, 0, 0}});
    fit.reach.assign(x.size(), 0.);
    std::vector<internal::Vec3d> xd(x.size());
    for(std::size_t v = 0; v < x.size(); ++v) xd[v] = internal::to_array(x[v]);
    internal::for_each_index(x.size(), parallel, [&](std::size_t v) { fit.reach[v] = reach_at(x[v]); });
    std::vector<std::size_t> first(faces.size() + 1, 0);
    for(std::size_t f = 0; f < faces.size(); ++f) first[f + 1] = first[f] + 3 * faces[f].size();
    std::vector<Sample> samples(first.back());
    internal::for_each_index(faces.size(), parallel, [&](std::size_t f) { sample_face(xd, faces[f], fit.reach, &samples[first[f]]); });
    for(std::size_t f = 0; f < faces.size(); ++f) accumulate(faces[f], &samples[first[f]], xd);
    for(auto& nv : fit.n)
    {
      const double l = std::sqrt(nv[0] * nv[0] + nv[1] * nv[1] + nv[2] * nv[2]);
      if(l > 0) for(int t = 0; t < 3; ++t) nv[t] /= l;
    }
  }

  // The 3k samples of a k-gon's fan (each face writes its own slots: safe in parallel).
  void sample_face(const std::vector<internal::Vec3d>& x, const std::vector<std::size_t>& fv,
                   const std::vector<double>& reach, Sample* out) const
  {
    const std::size_t k = fv.size();
    internal::Vec3d c{{0, 0, 0}};
    double face_reach = 0;
    for(std::size_t v : fv)
    {
      for(int t = 0; t < 3; ++t) c[t] += x[v][t] / double(k);
      face_reach = (std::max)(face_reach, reach[v]);
    }
    const double voxel = inside_->voxel_size();
    for(std::size_t j = 0; j < k; ++j)
    {
      const internal::Vec3d& a = x[fv[j]];
      const internal::Vec3d& b = x[fv[(j + 1) % k]];
      const internal::Vec3d u{{a[0] - c[0], a[1] - c[1], a[2] - c[2]}}, w{{b[0] - c[0], b[1] - c[1], b[2] - c[2]}};
      const internal::Vec3d tn{{u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]}};
      const double twice_area = std::sqrt(tn[0] * tn[0] + tn[1] * tn[1] + tn[2] * tn[2]);
      if(!(twice_area > 0)) continue;
      const internal::Vec3d g{{tn[0] / twice_area, tn[1] / twice_area, tn[2] / twice_area}};
      for(int q = 0; q < 3; ++q)
      {
        internal::Vec3d sp;
        for(int t = 0; t < 3; ++t) sp[t] = bary_[q][0] * c[t] + bary_[q][1] * a[t] + bary_[q][2] * b[t];
        const auto hit = internal::closest_crossing(*inside_, sp, g, face_reach, 0.5 * voxel, true, 1e-3 * voxel);
        if(!hit) continue;
        out[3 * j + std::size_t(q)] = Sample{twice_area / 6, -*hit, g};
      }
    }
  }

  // One face's samples into the normal equations of its vertices (the centroid's share spread
  // evenly), and its vector area into their normals.
  void accumulate(const std::vector<std::size_t>& fv, const Sample* s, const std::vector<internal::Vec3d>& x) const
  {
    Fit& fit = *fit_;
    auto add = [&](std::size_t v, double wl, const Sample& sm) {
      for(int t = 0; t < 3; ++t) fit.b[v][t] += wl * sm.d * sm.g[t];
      auto& m = fit.m[v];
      m[0] += wl * sm.g[0] * sm.g[0]; m[1] += wl * sm.g[0] * sm.g[1]; m[2] += wl * sm.g[0] * sm.g[2];
      m[3] += wl * sm.g[1] * sm.g[1]; m[4] += wl * sm.g[1] * sm.g[2]; m[5] += wl * sm.g[2] * sm.g[2];
    };
    const std::size_t k = fv.size();
    internal::Vec3d nf{{0, 0, 0}};
    for(std::size_t j = 0; j < k; ++j)
    {
      const internal::Vec3d& pa = x[fv[j]];
      const internal::Vec3d& pb = x[fv[(j + 1) % k]];
      nf[0] += (pa[1] - pb[1]) * (pa[2] + pb[2]);
      nf[1] += (pa[2] - pb[2]) * (pa[0] + pb[0]);
      nf[2] += (pa[0] - pb[0]) * (pa[1] + pb[1]);
      for(int q = 0; q < 3; ++q)
      {
        const Sample& sm = s[3 * j + std::size_t(q)];
        if(sm.w == 0) continue;
        for(std::size_t v : fv) add(v, sm.w * bary_[q][0] / double(k), sm);
        add(fv[j], sm.w * bary_[q][1], sm);
        add(fv[(j + 1) % k], sm.w * bary_[q][2], sm);
      }
    }
    for(std::size_t v : fv)
      for(int t = 0; t < 3; ++t) fit.n[v][t] += nf[t];
  }

  // The fit's step of vertex i; the fallback's where none of its samples found the segmentation.
  Vector_3 fit_step(const Point_3& p, const Vector_3& model_normal, std::size_t i) const
  {
    const Fit& fit = *fit_;
    const auto& m = fit.m[i];
    const double trace = m[0] + m[3] + m[5];
    if(!(trace > 0)) return fallback_(p, model_normal, i);
    (*found_storage_)[i] = 1;
    const auto& nd = fit.n[i];
    if(nd[0] == 0 && nd[1] == 0 && nd[2] == 0) return Vector_3(0, 0, 0);
    const double nx = nd[0], ny = nd[1], nz = nd[2];
    const double nb = nx * fit.b[i][0] + ny * fit.b[i][1] + nz * fit.b[i][2];
    const double nmn = m[0] * nx * nx + m[3] * ny * ny + m[5] * nz * nz + 2 * (m[1] * nx * ny + m[2] * nx * nz + m[4] * ny * nz);
    // A normal nearly tangent to every sample's facet would slide the vertex along the surface.
    if(!(nmn > 0.1 * trace)) return Vector_3(0, 0, 0);
    const double delta = std::clamp(-nb / nmn, -fit.reach[i], fit.reach[i]);
    return FT(delta) * internal::to_vector<Vector_3>(nd);
  }

  bool surface_fit_ = false;
  std::shared_ptr<Fit> fit_ = std::make_shared<Fit>();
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
