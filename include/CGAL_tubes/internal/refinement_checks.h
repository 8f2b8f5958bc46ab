// Copyright (c) 2026 CGAL_tubes developers.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_TUBES_INTERNAL_REFINEMENT_CHECKS_H
#define CGAL_TUBES_INTERNAL_REFINEMENT_CHECKS_H

// The tests the guards of stage 2 act on (paper 3.3, DESIGN.md 5): folds of the fan
// triangulation, self-intersections of the output triangulation, smallest angles.

#include <CGAL_tubes/internal/output_triangulation.h>
#include <CGAL_tubes/internal/point_conversion.h>
#include <CGAL_tubes/internal/polygon_triangulation.h>
#include <CGAL_tubes/internal/robust_kernel.h>
#include <CGAL_tubes/internal/self_intersection.h>

#include <CGAL/Surface_mesh.h>
#include <CGAL/boost/graph/Euler_operations.h>
#include <CGAL/boost/graph/helpers.h>
#include <CGAL/boost/graph/iterator.h>
#include <CGAL/boost/graph/properties.h>
#include <CGAL/number_utils.h>

#include <algorithm>
#include <array>
#include <cstddef>
#include <utility>
#include <vector>

namespace CGAL_tubes {
namespace internal {

/*!
  \brief The safety checks of the refinement (paper 3.3 does not need them: its meshes are
  regular; ours have junctions and creases, DESIGN.md 5).
  - Folds, at every iteration: on the fan triangulation (k - 2 triangles per k-gon, fanned from
    the face's first vertex), cheap and local.
  - Self-intersections, every `check_every` iterations and at the end: on the triangulation the
    caller outputs (`triangulate_output()` near `Deviation`, rebuilt for the current positions
    because its diagonals depend on the geometry), by the package's one self-intersection test
    (`output_self_intersections()`) on `CheckKernel`, a kernel with exact predicates
    (`Self_intersection_kernel`), so the answer can be trusted. Where the input's own tubes
    overlap, the caller may allow the intersections of some polygon pairs
    (`Allowed_self_intersections`): the checks then fail only on the others, as strictly as
    without, at the cost of listing every intersecting pair instead of stopping at the first.
  - The smallest angle, on the shape-only triangulation (`triangulate_output()` without a deviation).

  \tparam CheckKernel the kernel of the triangle meshes the checks build
  \tparam Deviation the `TriangleDeviation` the output triangulation follows, or
          `CGAL::internal_np::Param_not_found` for the shape-only output (see `Output_deviation`)
*/
template <typename CheckKernel, typename Deviation>
class Refinement_checks
{
public:
  using Mesh = CGAL::Surface_mesh<typename CheckKernel::Point_3>;
  using Vertex_index = typename Mesh::Vertex_index;
  using Face_index = typename Mesh::Face_index;

  /// `allowed`: the intersecting polygon pairs the checks accept (empty: none, every
  /// intersection fails them).
  Refinement_checks(std::size_t nv, const std::vector<std::vector<std::size_t>>& faces,
                    const Output_deviation<Deviation>& output,
                    const Allowed_self_intersections& allowed = Allowed_self_intersections())
    : output_(output), allowed_(allowed)
  {
    for(std::size_t i = 0; i < nv; ++i) vertex_.push_back(add_vertex(polygons_));
    face_first_.push_back(0);
    std::vector<Vertex_index> poly;
    for(const auto& f : faces)
    {
      poly.clear();
      for(std::size_t v : f) poly.push_back(vertex_[v]);
      // The faces come from a valid polygon mesh, so add_face cannot fail here.
      CGAL::Euler::add_face(poly, polygons_);
      for(std::size_t j = 1; j + 1 < f.size(); ++j) triangles_.push_back({{f[0], f[j], f[j + 1]}});
      face_first_.push_back(triangles_.size());
    }
  }

  /// Whether some intersections are allowed (the checks then list every intersecting pair).
  bool allows_intersections() const { return bool(allowed_); }

  /*!
    Orientation of a state: the vector area of every face (the sum of its fan triangles' normals)
    and whether each fan triangle agrees with its face (positive dot product), and does so by more
    than about 10 degrees (`guarded`). A triangle seen nearly edge-on from its face's normal (a
    strongly bent junction face, or a sliver between nearly collinear vertices) flips under the
    smallest motion; guarding it would freeze its face for good, while the output's own diagonals
    need not use it. The self-intersection checks still judge every result.
  */
  struct Orientation
  {
    std::vector<std::array<double, 3>> face_normal;
    std::vector<char> agrees, guarded;
    std::vector<std::array<double, 3>> triangle_normal; // scratch
  };

  template <typename Point_3>
  void orientation(const std::vector<Point_3>& x, Orientation& o) const
  {
    o.face_normal.assign(face_first_.size() - 1, std::array<double, 3>{{0, 0, 0}});
    o.agrees.resize(triangles_.size());
    o.guarded.resize(triangles_.size());
    o.triangle_normal.resize(triangles_.size());
    for(std::size_t f = 0; f + 1 < face_first_.size(); ++f)
    {
      auto& nf = o.face_normal[f];
      for(std::size_t t = face_first_[f]; t < face_first_[f + 1]; ++t)
      {
        const auto n = o.triangle_normal[t] = normal(x, t);
        for(int k = 0; k < 3; ++k) nf[k] += n[k];
      }
      for(std::size_t t = face_first_[f]; t < face_first_[f + 1]; ++t)
      {
        const auto& nt = o.triangle_normal[t];
        o.agrees[t] = dot(nt, nf) > 0;
        const double c = dot(nt, nf);
        o.guarded[t] = c > 0 && c * c > guard_cosine * guard_cosine * dot(nt, nt) * dot(nf, nf);
      }
    }
  }

  /*!
    Collects in `folded` the faces of `x` that fold with respect to the state of orientation `ref`:
    the face's vector area turned by more than 90 degrees, or a guarded fan triangle (see
    `Orientation`) no longer agrees with its face. A triangle that disagreed already (a non-convex
    face) may move freely, so the model can repair it. Returns true when some face folds.
  */
  template <typename Point_3>
  bool folds(const std::vector<Point_3>& x, const Orientation& ref, Orientation& o,
             std::vector<std::size_t>& folded) const
  {
    orientation(x, o);
    folded.clear();
    for(std::size_t f = 0; f < o.face_normal.size(); ++f)
    {
      // A face of zero area before has no orientation to lose; only its triangles are compared.
      const auto& r = ref.face_normal[f];
      const bool had_area = r[0] != 0 || r[1] != 0 || r[2] != 0;
      bool bad = had_area && !(dot(o.face_normal[f], r) > 0);
      for(std::size_t t = face_first_[f]; t < face_first_[f + 1] && !bad; ++t)
        bad = ref.guarded[t] && !o.agrees[t];
      if(bad) folded.push_back(f);
    }
    return !folded.empty();
  }

  /// The vertices of face `f` (its fan triangles' corners).
  template <typename Fn>
  void for_each_vertex_of_face(std::size_t f, const Fn& fn) const
  {
    fn(triangles_[face_first_[f]][0]);
    for(std::size_t t = face_first_[f]; t < face_first_[f + 1]; ++t) { fn(triangles_[t][1]); fn(triangles_[t][2]); }
  }

  /*!
    True when the output triangulation of `x` self-intersects (or cannot be built), counting only
    the intersections that are not allowed (see the constructor); `allowed_pairs`, when given,
    receives the number of intersecting polygon pairs that are (0 when nothing is allowed).
  */
  template <typename Point_3>
  bool self_intersects(const std::vector<Point_3>& x, std::size_t* allowed_pairs = nullptr)
  {
    if(allowed_pairs) *allowed_pairs = 0;
    if(!allowed_)
      return !output_self_intersections(polygons_at(x), get_const_property_map(CGAL::vertex_point, polygons_), false, 0,
                                        output_.get())
                .free_of_intersections();
    return disallowed_intersections(x, nullptr, allowed_pairs);
  }

  /*!
    Like `self_intersects()`, and collects in `faces` (sorted, once each) the polygons holding an
    intersecting triangle of a pair that is not allowed; `faces` stays empty when the
    triangulation cannot be built.
  */
  template <typename Point_3>
  bool intersecting_faces(const std::vector<Point_3>& x, std::vector<std::size_t>& faces)
  {
    faces.clear();
    if(allowed_) return disallowed_intersections(x, &faces, nullptr);
    const Output_self_intersections si = output_self_intersections(
      polygons_at(x), get_const_property_map(CGAL::vertex_point, polygons_), true, 0, output_.get());
    if(!si.triangulation_complete) return true;
    if(!si.intersects) return false;
    for(const auto& tp : si.triangle_pairs)
    {
      faces.push_back(si.triangle_to_polygon[tp.first]);
      faces.push_back(si.triangle_to_polygon[tp.second]);
    }
    std::sort(faces.begin(), faces.end());
    faces.erase(std::unique(faces.begin(), faces.end()), faces.end());
    return true;
  }

  /*!
    The smallest angle (degrees) of the shape-only triangulation of `x` (-1 when it cannot be built);
    the vertices of the polygons holding a triangle with an angle below `below` go to `low` (with
    repetitions): a polygon's diagonals depend on all its vertices, not just the thin triangle's.
  */
  template <typename Point_3>
  double min_angle(const std::vector<Point_3>& x, double below, std::vector<std::size_t>& low)
  {
    low.clear();
    Mesh tm;
    std::vector<std::size_t> polygon_of;
    // Shape-only, whatever the output uses: a triangulation near the surface has the same
    // smallest angle by construction, but its floor is that smallest angle, so one thin face
    // would let every face go down to it and be moved back.
    if(!triangulate_output(polygons_at(x), get_const_property_map(CGAL::vertex_point, polygons_), tm, &polygon_of))
      return -1;
    double best = 180;
    std::size_t triangle = 0;
    for(auto f : faces(tm))
    {
      const std::size_t polygon = polygon_of[triangle++];
      std::array<std::array<double, 3>, 3> q;
      int k = 0;
      for(auto w : CGAL::vertices_around_face(halfedge(f, tm), tm))
      {
        if(k == 3) break;
        q[k++] = to_array(tm.point(w));
      }
      const double a = internal::triangle_min_angle_deg(q);
      best = (std::min)(best, a);
      if(a < below) for_each_vertex_of_face(polygon, [&](std::size_t w) { low.push_back(w); });
    }
    return best;
  }

private:
  /*
    With some intersections allowed: every intersecting triangle pair is listed (not just the
    first found), and judged by its polygons (two triangles of one polygon as the pair (p, p)). A
    degenerate triangle (reported as (t, t)) is never allowed: no overlap of the input explains
    it. Collects in `faces` (when given) the polygons of the pairs not allowed and in
    `allowed_pairs` (when given) the number of allowed polygon pairs.
  */
  template <typename Point_3>
  bool disallowed_intersections(const std::vector<Point_3>& x, std::vector<std::size_t>* faces,
                                std::size_t* allowed_pairs)
  {
    const Output_self_intersections si = output_self_intersections(
      polygons_at(x), get_const_property_map(CGAL::vertex_point, polygons_), true, 0, output_.get());
    if(!si.triangulation_complete) return true;
    if(!si.intersects) return false;
    Triangle_pairs refused, allowed;
    for(const auto& tp : si.triangle_pairs)
    {
      const bool ok = tp.first != tp.second &&
                      allowed_((std::min)(si.triangle_to_polygon[tp.first], si.triangle_to_polygon[tp.second]),
                               (std::max)(si.triangle_to_polygon[tp.first], si.triangle_to_polygon[tp.second]));
      (ok ? allowed : refused).push_back(tp);
    }
    if(faces)
    {
      for(const auto& pp : internal::polygon_pairs(refused, si.triangle_to_polygon))
      {
        faces->push_back(pp.first);
        faces->push_back(pp.second);
      }
      std::sort(faces->begin(), faces->end());
      faces->erase(std::unique(faces->begin(), faces->end()), faces->end());
    }
    if(allowed_pairs) *allowed_pairs = internal::polygon_pairs(allowed, si.triangle_to_polygon).size();
    return !refused.empty();
  }

  /// The simplex mesh of the checks with the positions `x` (in `CheckKernel`).
  template <typename Point_3>
  const Mesh& polygons_at(const std::vector<Point_3>& x)
  {
    auto vpm = get(CGAL::vertex_point, polygons_);
    for(std::size_t i = 0; i < x.size(); ++i) put(vpm, vertex_[i], to_self_intersection_point<CheckKernel>(x[i]));
    return polygons_;
  }

  static constexpr double guard_cosine = 0.17; // about 10 degrees from edge-on

  static double dot(const std::array<double, 3>& a, const std::array<double, 3>& b)
  {
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
  }

  template <typename Point_3>
  std::array<double, 3> normal(const std::vector<Point_3>& x, std::size_t t) const
  {
    const auto& tr = triangles_[t];
    const auto u = x[tr[1]] - x[tr[0]], v = x[tr[2]] - x[tr[0]];
    const auto n = CGAL::cross_product(u, v);
    return to_array(n);
  }

  Output_deviation<Deviation> output_;
  Allowed_self_intersections allowed_;
  Mesh polygons_; // the simplex mesh itself, with points of CheckKernel
  std::vector<Vertex_index> vertex_;
  std::vector<std::array<std::size_t, 3>> triangles_;
  std::vector<std::size_t> face_first_; // fan triangles of face f: [face_first_[f], face_first_[f+1])
};

} // namespace internal
} // namespace CGAL_tubes

#endif // CGAL_TUBES_INTERNAL_REFINEMENT_CHECKS_H
