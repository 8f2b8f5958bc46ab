// Copyright (c) 2026 CGAL_tubes developers.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_TUBES_INTERNAL_REFINEMENT_CHECKS_H
#define CGAL_TUBES_INTERNAL_REFINEMENT_CHECKS_H

// The tests the guards of stage 2 act on (paper 3.3, DESIGN.md 5): folds of the fan
// triangulation, self-intersections of the output triangulation, smallest angles.

#include <CGAL_tubes/internal/output_triangulation.h>
#include <CGAL_tubes/internal/parallel_for.h>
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
    because its diagonals depend on the geometry), by CGAL's face-pair test on `CheckKernel`, a
    kernel with exact predicates (`Self_intersection_kernel`), so the answer can be trusted: the
    whole mesh the first time, then only what changed since the last test (`test()`), with the
    same answer as `output_self_intersections()`. Where the input's own tubes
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

  /// Whether the self-intersection tests may use two threads (the answer is the same).
  void set_parallel(bool parallel) { parallel_ = parallel; }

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

  /// (In parallel when `parallel`: each face writes its own entries only.)
  template <typename Point_3>
  void orientation(const std::vector<Point_3>& x, Orientation& o, bool parallel = false) const
  {
    o.face_normal.assign(face_first_.size() - 1, std::array<double, 3>{{0, 0, 0}});
    o.agrees.resize(triangles_.size());
    o.guarded.resize(triangles_.size());
    o.triangle_normal.resize(triangles_.size());
    for_each_index(face_first_.size() - 1, parallel, [&](std::size_t f) {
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
    });
  }

  /*!
    Collects in `folded` the faces of `x` that fold with respect to the state of orientation `ref`:
    the face's vector area turned by more than 90 degrees, or a guarded fan triangle (see
    `Orientation`) no longer agrees with its face. A triangle that disagreed already (a non-convex
    face) may move freely, so the model can repair it. Returns true when some face folds.
  */
  template <typename Point_3>
  bool folds(const std::vector<Point_3>& x, const Orientation& ref, Orientation& o,
             std::vector<std::size_t>& folded, bool parallel = false) const
  {
    orientation(x, o, parallel);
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
    if(!allowed_) return !test(x).free_of_intersections();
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
    const Output_self_intersections& si = test(x);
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
    const Output_self_intersections& si = test(x);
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

  using Test_kernel = Self_intersection_kernel_of_map<
    decltype(get_const_property_map(CGAL::vertex_point, std::declval<const Mesh&>()))>;
  using Test_point = typename Test_kernel::Point_3;

  /*
    The last triangulation tested, complete, with every intersecting triangle pair it has (in
    its own triangle indices; (t, t) for a degenerate one): the next test re-tests only the
    polygons whose points or triangles differ from it (issue 15: check only what moved).
  */
  struct Tested_triangulation
  {
    bool known = false;
    std::vector<Test_point> points;                      // per vertex
    std::vector<std::array<std::size_t, 3>> triangles;   // vertices of each triangle, as `tm` has them
    std::vector<std::size_t> first;                      // polygon p: triangles [first[p], first[p + 1])
    Triangle_pairs pairs;
  };

  /*
    The self-intersections of the output triangulation of `x` (what `output_self_intersections()`
    finds, every pair listed, as a set), by re-testing only what changed since the last complete
    test: the triangles of the polygons with a moved vertex or other diagonals, against each other
    and against all others (`self_intersections_involving()`); a pair of two unchanged triangles
    intersects now exactly when it did then (same points, same topology), so it is taken from that
    test. The first test runs CGAL's whole-mesh test. An incomplete triangulation is not tested
    (every caller counts it as intersecting).
  */
  template <typename Point_3>
  const Output_self_intersections& test(const std::vector<Point_3>& x)
  {
    Output_self_intersections& r = result_;
    r = Output_self_intersections();
    CGAL::Surface_mesh<Test_point> tm;
    r.triangulation_complete = triangulate_output(polygons_at(x), get_const_property_map(CGAL::vertex_point, polygons_),
                                                  tm, &r.triangle_to_polygon, output_.get());
    if(!r.triangulation_complete) return r;
    Tested_triangulation now;
    describe(tm, r.triangle_to_polygon, now);
    if(!last_.known) triangle_mesh_self_intersects(tm, Test_kernel(), &now.pairs);
    else retest_changed(tm, r.triangle_to_polygon, now);
    r.triangle_pairs = now.pairs;
    r.intersects = !now.pairs.empty();
    last_ = std::move(now);
    return r;
  }

  // The points, triangles and per-polygon triangle ranges of the complete triangulation `tm`.
  void describe(const CGAL::Surface_mesh<Test_point>& tm, const std::vector<std::size_t>& polygon_of,
                Tested_triangulation& d) const
  {
    d.known = true;
    d.points.clear();
    for(auto v : vertices(tm)) d.points.push_back(tm.point(v));
    d.triangles.clear();
    for(auto f : faces(tm))
    {
      const auto h = halfedge(f, tm);
      d.triangles.push_back({{std::size_t(target(h, tm)), std::size_t(target(next(h, tm), tm)),
                              std::size_t(target(prev(h, tm), tm))}});
    }
    // The triangles come face after face (`triangulate_output()`), so each polygon's are a range.
    d.first.assign(face_first_.size(), 0);
    for(std::size_t p : polygon_of) ++d.first[p + 1];
    for(std::size_t p = 1; p < d.first.size(); ++p) d.first[p] += d.first[p - 1];
  }

  void retest_changed(const CGAL::Surface_mesh<Test_point>& tm, const std::vector<std::size_t>& polygon_of,
                      Tested_triangulation& now) const
  {
    const std::size_t np = face_first_.size() - 1;
    std::vector<char> moved(now.points.size());
    for(std::size_t v = 0; v < moved.size(); ++v) moved[v] = !(now.points[v] == last_.points[v]);
    std::vector<char> changed_polygon(np, 0);
    for(std::size_t p = 0; p < np; ++p)
    {
      const std::size_t b = now.first[p], e = now.first[p + 1], lb = last_.first[p];
      bool c = e - b != last_.first[p + 1] - lb;
      for(std::size_t t = b; t < e && !c; ++t)
      {
        const auto& tr = now.triangles[t];
        c = tr != last_.triangles[lb + (t - b)] || moved[tr[0]] || moved[tr[1]] || moved[tr[2]];
      }
      changed_polygon[p] = c;
    }
    std::vector<char> changed(now.triangles.size());
    for(std::size_t t = 0; t < changed.size(); ++t) changed[t] = changed_polygon[polygon_of[t]];
    self_intersections_involving(tm, Test_kernel(), changed, now.pairs, parallel_);
    // The pairs of two unchanged triangles, from the last test: its triangle t of polygon p is
    // now the triangle at the same place in p's range.
    std::vector<std::size_t> last_polygon(last_.triangles.size());
    for(std::size_t p = 0; p < np; ++p)
      for(std::size_t t = last_.first[p]; t < last_.first[p + 1]; ++t) last_polygon[t] = p;
    for(const auto& tp : last_.pairs)
    {
      const std::size_t pa = last_polygon[tp.first], pb = last_polygon[tp.second];
      if(changed_polygon[pa] || changed_polygon[pb]) continue;
      now.pairs.emplace_back(now.first[pa] + (tp.first - last_.first[pa]), now.first[pb] + (tp.second - last_.first[pb]));
    }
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
  Tested_triangulation last_;          // see `test()`
  Output_self_intersections result_;   // of the last `test()`
  bool parallel_ = false;
  std::vector<Vertex_index> vertex_;
  std::vector<std::array<std::size_t, 3>> triangles_;
  std::vector<std::size_t> face_first_; // fan triangles of face f: [face_first_[f], face_first_[f+1])
};

} // namespace internal
} // namespace CGAL_tubes

#endif // CGAL_TUBES_INTERNAL_REFINEMENT_CHECKS_H
