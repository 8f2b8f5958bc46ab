// Copyright (c) 2026 CGAL_tubes developers.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_TUBES_EXTERNAL_FORCE_H
#define CGAL_TUBES_EXTERNAL_FORCE_H

// External forces of the deformable model of stage 2 (paper 3.3, DESIGN.md section 5): models of
// the concept `ExternalForce` (doc/Concepts/ExternalForce.h), what `refine_tube_mesh()` calls.

#include <CGAL_tubes/Centerline_topology.h>
#include <CGAL_tubes/Ideal_tube_surface.h>
#include <CGAL_tubes/internal/parallel_for.h>
#include <CGAL_tubes/internal/point_conversion.h>
#include <CGAL_tubes/internal/surface_triangulation.h>
#include <CGAL_tubes/internal/vec3d.h>
#include <CGAL_tubes/internal/vertex_faces.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <memory>
#include <vector>

namespace CGAL_tubes {

/*!
  \brief Pulls each vertex towards the ideal surface of a centerline (the union of round cones,
  DESIGN.md section 7): F_ext = closest - P, or its component along the vertex normal; or, with
  `set_surface_fit(true)` (what `make_tube_mesh()` uses), pulls the surface: each vertex moves
  along its normal so that the facets around it fit the ideal surface (`begin_iteration()`).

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

  /// Returns the force at `p` with unit normal `n` (`i` is used by the surface fit only).
  Vector_3 operator()(const Point_3& p, const Vector_3& n, std::size_t i) const
  {
    if(surface_fit_) return fit_step(n, i);
    const auto q = surface_->query(p, vertex_subset(i));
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

  /*!
    \brief With the surface fit on, gathers what the steps of the iteration about to run need (the
    optional member `ExternalForce::begin_iteration()`; `refine_tube_mesh()` calls it from one thread).

    The fit pulls the surface, not the vertices, to the ideal surface: the vertices' own distances
    say little once they lie on it, since the flat facets between them cut inside a convex tube
    and bridge over a concave crease. The signed distance d and its gradient g (the unit normal of
    the ideal surface at the closest point) are sampled at the three degree-2 quadrature points
    (barycentrics (2/3, 1/6, 1/6) and permutations) of each triangle, weighted by a third of its
    area: of each face that is a triangle (the near-surface triangles of
    `set_near_surface_fit()`, what `make_tube_mesh()` fits), where a sample's weight for corner v_m
    is its barycentric lambda_m; and of each triangle (c, v_j, v_j+1) of the fan of a larger face
    from its centroid c (the output's own diagonals depend on the geometry; the fan is close to
    them and independent of it), where lambda_m = b_c / k + b_j [m = j] + b_j+1 [m = j+1]. (A
    triangle was fanned too, nine points instead of three; the three-point rule is exact for the
    same quadratic distances, costs a third and fits within a few per cent as closely:
    doc/manual.md, "External force".)
    Moving a vertex by delta along its
    normal n (the sum of its faces' vector areas, normalised; the model's normal only where that
    vanishes) changes d by about lambda delta (n.g); each vertex takes the delta that, applied to
    it and the vertices around it alike, minimises the weighted squared distances of its samples:
      delta = -sum(w lambda d (n.g)) / sum(w lambda (n.g)^2)
    (a Gauss-Newton step that cannot overshoot on a smooth mode, since the lambdas of a sample sum
    to 1). Weighting by n.g keeps a vertex whose normal runs along the surface (at a crease) from
    chasing distances it cannot change. Per vertex the sums are kept as b = sum(w lambda d g) and
    M = sum(w lambda g g^T), so that the call operator gets delta = -n.b / n^T M n for its n.
  */
  void begin_iteration(const std::vector<Point_3>& x, const std::vector<std::vector<std::size_t>>& faces,
                       bool parallel) const
  {
    if(groups_) vertex_groups(x.size(), faces);
    if(!surface_fit_) return;
    // The quadrature points of a face, and its vertices, lie in its bounding box.
    local_cones_.update(*surface_, x, faces, parallel, groups_.get());
    if(near_surface_refresh_ > 0)
    {
      // Fit the triangles the output will have (diagonals along the creases), not a fan.
      if(iteration_ <= near_surface_until_ && iteration_ % near_surface_refresh_ == 0)
        fit_triangles_ = near_surface_triangles(x, faces, parallel, fit_triangle_face_);
      ++iteration_;
      fit_polygons(x, fit_triangles_, &fit_triangle_face_, parallel);
      return;
    }
    fit_polygons(x, faces, nullptr, parallel);
  }

  /*!
    \brief Makes the surface fit work on the triangles the output will have: each face's
    triangulation near the ideal surface (`triangulate_tube_mesh()` with
    `Ideal_surface_triangle_deviation`) instead of a fan from its centroid, rebuilt every `every`
    iterations up to iteration `until` and then kept (`every == 0`: the fan).

    Why it matters: where a concave crease runs through a face the output's diagonal follows it,
    and a fan-fitted face sits too high there; fitted to its own triangles it comes down. Why the
    triangles are frozen: a diagonal that flips between two near-equal choices changes the fit's
    target, and the run would not settle (with a rebuild at every iteration, 4 fixtures of the
    suite did not converge within 100 iterations; with rebuilds up to iteration 15, none fails).
    `make_tube_mesh()` uses (5, 15). The refinement's checks are told separately which
    triangulation will be output (`CGAL_tubes::parameters::output_triangle_deviation`).
  */
  void set_near_surface_fit(std::size_t every, std::size_t until)
  {
    near_surface_refresh_ = every;
    near_surface_until_ = until;
    iteration_ = 0;
  }

  /*!
    \brief Pulls the points of each polygon f (in the order of the `faces` of `begin_iteration()`)
    to the union of the cones of its group `groups->of(f)` only, instead of every cone (null: every
    cone, the default). Meant for overlapping tubes: each tube is pulled to its own round cones
    and those of its end junctions, as if the others were not there, and not to the union, whose
    surface would fold the walls of one tube that lie inside another (the union step resolves the
    overlap afterwards). A vertex follows the group of the first polygon holding it.
  */
  void set_polygon_cone_groups(std::shared_ptr<const internal::Polygon_cone_groups> groups)
  {
    groups_ = std::move(groups);
    vertex_group_.clear();
    kept_.x.clear(); // nothing kept: the samples depend on the groups
  }

  /*!
    \brief Shares the near-surface triangulations of the fit (`set_near_surface_fit()`) with those
    of `memo` (`internal::Near_surface_triangulation_memo`), the pipeline's: the refinement's checks
    triangulate the same state the fit triangulates next (the input before iteration 1, the state
    checked at iteration 10 before iteration 11), and a hit needs the same points, bit for bit,
    and the same faces, so the triangles are the ones the fit would make (null: none shared).
  */
  void set_triangulation_memo(std::shared_ptr<internal::Near_surface_triangulation_memo> memo)
  {
    memo_ = std::move(memo);
  }

private:
  mutable std::size_t iteration_ = 0;
  std::size_t near_surface_refresh_ = 0, near_surface_until_ = 0;
  mutable std::vector<std::vector<std::size_t>> fit_triangles_;
  mutable std::vector<std::size_t> fit_triangle_face_; // the polygon of each of fit_triangles_
  mutable internal::Local_cone_sets<Kernel> local_cones_; // per polygon, what its queries search
  std::shared_ptr<const internal::Polygon_cone_groups> groups_; // null: every polygon sees every cone
  mutable std::vector<std::size_t> vertex_group_;               // per vertex, the polygon it follows
  std::shared_ptr<internal::Near_surface_triangulation_memo> memo_; // shared with the checks (null: none)

  // The polygon whose group each vertex follows: the first holding it.
  void vertex_groups(std::size_t nv, const std::vector<std::vector<std::size_t>>& faces) const
  {
    if(vertex_group_.size() == nv) return;
    vertex_group_.assign(nv, std::size_t(-1));
    for(std::size_t f = faces.size(); f-- > 0;)
      for(std::size_t v : faces[f])
        if(v < nv) vertex_group_[v] = f;
  }

  internal::Cone_subset vertex_subset(std::size_t v) const
  {
    return groups_ && v < vertex_group_.size() ? groups_->of(vertex_group_[v]) : internal::Cone_subset();
  }

  std::vector<std::vector<std::size_t>> near_surface_triangles(const std::vector<Point_3>& x,
                                                               const std::vector<std::vector<std::size_t>>& faces,
                                                               bool parallel, std::vector<std::size_t>& face_of) const
  {
    std::vector<std::array<double, 3>> xd(x.size());
    for(std::size_t i = 0; i < x.size(); ++i)
      xd[i] = internal::to_array(x[i]);
    const Ideal_surface_triangle_deviation<Kernel> deviation(*surface_);
    std::vector<std::array<std::size_t, 3>> tris;
    if(memo_)
    {
      internal::Memoized_triangle_deviation<Ideal_surface_triangle_deviation<Kernel>> memoized(deviation);
      memoized.memo = memo_;
      tris = internal::triangulate_faces_near_surface(xd, faces, memoized, parallel, face_of);
    }
    else
      tris = internal::triangulate_faces_near_surface(xd, faces, deviation, parallel, face_of);
    std::vector<std::vector<std::size_t>> out;
    out.reserve(tris.size());
    for(const auto& t : tris) out.push_back({t[0], t[1], t[2]});
    return out;
  }

  // Quadrature points of a triangle (a, b, c), or (c, a, b) of a face fan: barycentrics
  // (2/3, 1/6, 1/6) and permutations (row q puts 2/3 on corner q).
  static constexpr double fit_bary_[3][3] = {{2. / 3, 1. / 6, 1. / 6}, {1. / 6, 2. / 3, 1. / 6}, {1. / 6, 1. / 6, 2. / 3}};
  // One quadrature point: its weight (a third of its triangle's area), signed distance and the
  // distance's gradient.
  struct Fit_sample { double w, d; std::array<double, 3> g; };

  // What begin_iteration() does, on the given faces (the polygons, or the near-surface triangles,
  // with `polygon_of` their polygons; null: the faces are the polygons): the least-squares fit of
  // the facets to the surface, accumulated per vertex.
  void fit_polygons(const std::vector<Point_3>& x, const std::vector<std::vector<std::size_t>>& faces,
                    const std::vector<std::size_t>* polygon_of, bool parallel) const
  {
    std::vector<std::size_t> first(faces.size() + 1, 0);
    for(std::size_t f = 0; f < faces.size(); ++f) first[f + 1] = first[f] + samples_of(faces[f].size());
    keep_unmoved(x, faces);
    sample_facets(x, faces, polygon_of, first, parallel, kept_.samples);
    const std::vector<Fit_sample>& samples = kept_.samples;
    std::vector<double> edge_count(x.size(), 0.);
    fit_normals_and_edge_sums(x, faces, edge_count);
    fit_vertex_distances(x, edge_count, parallel);
    accumulate_fit(x.size(), faces, first, samples, parallel);
  }

  /*
    What the last fit computed from the points alone, kept for the faces and vertices whose points
    did not move (bit for bit: `Local_settling` keeps settled vertices so), since a sample depends
    on its face's points only (its cone is the nearest one, whatever candidate set found it) and a
    vertex's distance on its point only: the same values, without the cone evaluations.
  */
  struct Kept_samples
  {
    std::vector<std::vector<std::size_t>> faces; // the faces the samples are of
    std::vector<Point_3> x;                      // the points they were computed at
    std::vector<Fit_sample> samples;             // per face, from first[f] (`fit_polygons()`)
    std::vector<double> vertex_sd;               // per vertex, its signed distance (finite, or 0)
    std::vector<unsigned char> moved;            // per vertex: differs from `x` (all, when nothing is kept)
    std::vector<unsigned char> face_moved;       // per face: a vertex of it moved
    std::size_t version = 0;                     // counts the changes of `faces`
  };
  mutable Kept_samples kept_;

  // Marks in kept_ what moved since the last fit (everything when the faces or sizes differ), and
  // makes `x` the kept points.
  void keep_unmoved(const std::vector<Point_3>& x, const std::vector<std::vector<std::size_t>>& faces) const
  {
    const bool same = kept_.x.size() == x.size() && kept_.faces == faces;
    kept_.moved.assign(x.size(), 1);
    if(same)
      for(std::size_t v = 0; v < x.size(); ++v) kept_.moved[v] = !internal::same_bits(x[v], kept_.x[v]);
    kept_.face_moved.assign(faces.size(), 1);
    if(same)
      for(std::size_t f = 0; f < faces.size(); ++f)
        kept_.face_moved[f] = std::any_of(faces[f].begin(), faces[f].end(), [&](std::size_t v) { return kept_.moved[v] != 0; });
    else
    {
      kept_.faces = faces;
      kept_.vertex_sd.assign(x.size(), 0.);
      ++kept_.version;
    }
    kept_.x = x;
  }

  // The signed distance and its gradient at the three quadrature points of every triangle face,
  // or of every triangle of a larger face's fan around its centroid, where the face moved (`kept_.face_moved`; the others
  // keep theirs); face f's samples start at first[f] (in parallel: each face writes its own
  // slots). Each face's points query the cones of its polygon's box.
  void sample_facets(const std::vector<Point_3>& x, const std::vector<std::vector<std::size_t>>& faces,
                     const std::vector<std::size_t>* polygon_of, const std::vector<std::size_t>& first, bool parallel,
                     std::vector<Fit_sample>& samples) const
  {
    samples.resize(first.back());
    const auto o = CGAL::ORIGIN;
    internal::for_each_index(faces.size(), parallel, [&](std::size_t f) {
      if(!kept_.face_moved[f]) return;
      const auto& fv = faces[f];
      const std::size_t polygon = !polygon_of ? f : f < polygon_of->size() ? (*polygon_of)[f] : std::size_t(-1);
      const auto& cones = local_cones_.of_face(polygon);
      const std::size_t k = fv.size();
      if(k == 3)
      {
        // A triangle: its own three points, their cones found once.
        const Fan_triangle t = own_triangle(x, fv);
        const internal::Vec3d cd = internal::to_array(t.centroid);
        double r = 0;
        for(int q = 0; q < 3; ++q) r = (std::max)(r, internal::norm3(internal::sub3(internal::to_array(t.sp[q]), cd)));
        const auto nearby = surface_->candidates_in_ball(cones, cd, r);
        for(int q = 0; q < 3; ++q)
          samples[first[f] + std::size_t(q)] = surface_sample(cones, nearby, t.sp[q], t.tn, t.twice_area);
        return;
      }
      Vector_3 sum(0, 0, 0);
      for(std::size_t v : fv) sum = sum + (x[v] - o);
      const Point_3 c = o + sum / FT(k);
      if(k > max_fan_)
      {
        const typename Ideal_tube_surface<Kernel>::Ball_candidates none; // unusable: the face's candidates answer
        for(std::size_t j = 0; j < k; ++j)
        {
          const Fan_triangle t = fan_triangle(x, fv, c, j);
          for(int q = 0; q < 3; ++q)
            samples[first[f] + 3 * j + std::size_t(q)] = surface_sample(cones, none, t.sp[q], t.tn, t.twice_area);
        }
        return;
      }
      // All the face's quadrature points first: the cones that can be nearest within their
      // largest distance from the centroid are then found once for all of them.
      std::array<Fan_triangle, max_fan_> t;
      const internal::Vec3d cd = internal::to_array(c);
      double r = 0;
      for(std::size_t j = 0; j < k; ++j)
      {
        t[j] = fan_triangle(x, fv, c, j);
        for(int q = 0; q < 3; ++q) r = (std::max)(r, internal::norm3(internal::sub3(internal::to_array(t[j].sp[q]), cd)));
      }
      const auto nearby = surface_->candidates_in_ball(cones, cd, r);
      for(std::size_t j = 0; j < k; ++j)
        for(int q = 0; q < 3; ++q)
          samples[first[f] + 3 * j + std::size_t(q)] = surface_sample(cones, nearby, t[j].sp[q], t[j].tn, t[j].twice_area);
    });
  }

  // The faces of up to this many vertices find their samples' cones once per face (`sample_facets()`).
  static constexpr std::size_t max_fan_ = 16;
  // The number of samples of a face of k vertices: a triangle's three, or three per fan triangle.
  static std::size_t samples_of(std::size_t k) { return k == 3 ? 3 : 3 * k; }

  // A sampled triangle (of a face's fan, or a triangle face itself): its vector area (tn / 2) and its
  // quadrature points.
  struct Fan_triangle
  {
    std::array<double, 3> tn{{0, 0, 0}};
    double twice_area = 0;
    std::array<Point_3, 3> sp;
    Point_3 centroid = CGAL::ORIGIN; // own_triangle() only
  };
  // The triangle (p0, p1, p2): its vector area (tn / 2) and its quadrature points, p0 weighted by
  // the rule's first barycentric.
  static Fan_triangle sampled_triangle(const Point_3& p0, const Point_3& p1, const Point_3& p2)
  {
    const auto o = CGAL::ORIGIN;
    const Vector_3 u = p1 - p0, v = p2 - p0;
    Fan_triangle t;
    t.tn = {{CGAL::to_double(u.y() * v.z() - u.z() * v.y()), CGAL::to_double(u.z() * v.x() - u.x() * v.z()),
             CGAL::to_double(u.x() * v.y() - u.y() * v.x())}};
    t.twice_area = std::sqrt(t.tn[0] * t.tn[0] + t.tn[1] * t.tn[1] + t.tn[2] * t.tn[2]);
    for(int q = 0; q < 3; ++q)
      t.sp[q] = o + (FT(fit_bary_[q][0]) * (p0 - o) + FT(fit_bary_[q][1]) * (p1 - o) + FT(fit_bary_[q][2]) * (p2 - o));
    return t;
  }

  // The triangle (c, v_j, v_j+1) of a face's fan.
  static Fan_triangle fan_triangle(const std::vector<Point_3>& x, const std::vector<std::size_t>& fv, const Point_3& c,
                                   std::size_t j)
  {
    return sampled_triangle(c, x[fv[j]], x[fv[(j + 1) % fv.size()]]);
  }

  // A triangle face (a, b, c) itself, with its centroid.
  static Fan_triangle own_triangle(const std::vector<Point_3>& x, const std::vector<std::size_t>& fv)
  {
    const auto o = CGAL::ORIGIN;
    const Point_3& a = x[fv[0]];
    const Point_3& b = x[fv[1]];
    const Point_3& c = x[fv[2]];
    Fan_triangle t = sampled_triangle(a, b, c);
    t.centroid = o + ((a - o) + (b - o) + (c - o)) / FT(3);
    return t;
  }

  // One quadrature point at `sp` of a triangle with vector area tn / 2, in the box of the cones
  // `cones` (and within the ball of `nearby`, when usable); weight 0 where the distance is not finite or the triangle is degenerate.
  Fit_sample surface_sample(const typename Ideal_tube_surface<Kernel>::Cone_candidates& cones,
                            const typename Ideal_tube_surface<Kernel>::Ball_candidates& nearby, const Point_3& sp,
                            const std::array<double, 3>& tn, double twice_area) const
  {
    const auto r = surface_->query_among(cones, nearby, sp);
    const double sd = CGAL::to_double(r.signed_distance);
    Fit_sample out{0, 0, {{0, 0, 0}}};
    if(!std::isfinite(sd) || !(twice_area > 0)) return out;
    // The gradient of the signed distance points away from the closest point, outward.
    const Vector_3 e = sp - r.closest;
    const double len = std::sqrt(CGAL::to_double(e.squared_length()));
    const double sign = sd < 0 ? -1 : 1;
    if(len > 1e-9 * (std::max)(CGAL::to_double(r.local_radius), std::abs(sd)))
      out.g = {{sign * CGAL::to_double(e.x()) / len, sign * CGAL::to_double(e.y()) / len,
                sign * CGAL::to_double(e.z()) / len}};
    else // on the surface: its normal there is (nearly) the facet's
      out.g = {{tn[0] / twice_area, tn[1] / twice_area, tn[2] / twice_area}};
    out.w = twice_area / 6;
    out.d = sd;
    return out;
  }

  // Per vertex: the direction of motion and the sum (and count) of its face edges' lengths.
  void fit_normals_and_edge_sums(const std::vector<Point_3>& x, const std::vector<std::vector<std::size_t>>& faces,
                                 std::vector<double>& edge_count) const
  {
    // The vertex's own signed distance and the mean length of its face edges bound its target.
    fit_sd_.assign(x.size(), 0.);
    fit_edge_.assign(x.size(), 0.);
    // The direction of motion: the sum of the vector areas (Newell) of the vertex's faces. The
    // plane of the three neighbours, the model's normal, turns over where a vertex and its
    // neighbour nearly meet; two such vertices would be pushed apart and back forever.
    fit_n_.assign(x.size(), std::array<double, 3>{{0, 0, 0}});
    for(const auto& fv : faces)
    {
      std::array<double, 3> nf{{0, 0, 0}};
      for(std::size_t j = 0; j < fv.size(); ++j)
      {
        const std::size_t a = fv[j], b = fv[(j + 1) % fv.size()];
        const double l = std::sqrt(CGAL::to_double((x[b] - x[a]).squared_length()));
        fit_edge_[a] += l; fit_edge_[b] += l;
        edge_count[a] += 1; edge_count[b] += 1;
        const internal::Vec3d pa = internal::to_array(x[a]), pb = internal::to_array(x[b]);
        nf[0] += (pa[1] - pb[1]) * (pa[2] + pb[2]);
        nf[1] += (pa[2] - pb[2]) * (pa[0] + pb[0]);
        nf[2] += (pa[0] - pb[0]) * (pa[1] + pb[1]);
      }
      for(std::size_t v : fv)
        for(int t = 0; t < 3; ++t) fit_n_[v][t] += nf[t];
    }
    for(auto& nv : fit_n_)
    {
      const double l = std::sqrt(nv[0] * nv[0] + nv[1] * nv[1] + nv[2] * nv[2]);
      if(l > 0) for(int t = 0; t < 3; ++t) nv[t] /= l;
    }
  }

  // Per vertex: the mean length of its face edges and its own signed distance.
  void fit_vertex_distances(const std::vector<Point_3>& x, const std::vector<double>& edge_count, bool parallel) const
  {
    internal::for_each_index(x.size(), parallel, [&](std::size_t v) {
      if(edge_count[v] > 0) fit_edge_[v] /= edge_count[v];
      if(kept_.moved[v])
      {
        const double sd = CGAL::to_double(surface_->signed_distance_among(local_cones_.of_vertex(v), x[v]));
        kept_.vertex_sd[v] = std::isfinite(sd) ? sd : 0.;
      }
      fit_sd_[v] = kept_.vertex_sd[v];
    });
  }

  /*
    The normal equations of the fit: each sample adds to the vertices its point depends on, with
    the barycentric weight of each (the centroid's share spread over the face's vertices). Each
    vertex gathers its own sums (in parallel), adding its terms in face order, then sample order,
    then centroid share before corner shares: the order of one pass over the faces, so the sums do
    not depend on the schedule. A vertex none of whose faces moved keeps the sums it has (the same
    terms in the same order).
  */
  void accumulate_fit(std::size_t nv, const std::vector<std::vector<std::size_t>>& faces,
                      const std::vector<std::size_t>& first, const std::vector<Fit_sample>& samples, bool parallel) const
  {
    const bool rebuilt = vertex_faces(nv, faces);
    fit_b_.resize(nv, std::array<double, 3>{{0, 0, 0}});
    fit_m_.resize(nv, std::array<double, 6>{{0, 0, 0, 0, 0, 0}});
    internal::for_each_index(nv, parallel, [&](std::size_t v) {
      const std::size_t* fb = fit_vertex_faces_.begin(v);
      const std::size_t* fe = fit_vertex_faces_.end(v);
      if(!rebuilt && std::none_of(fb, fe, [&](std::size_t f) { return kept_.face_moved[f] != 0; })) return;
      std::array<double, 3> b{{0, 0, 0}};
      std::array<double, 6> m{{0, 0, 0, 0, 0, 0}};
      auto add = [&](double wl, const Fit_sample& sm) {
        for(int t = 0; t < 3; ++t) b[t] += wl * sm.d * sm.g[t];
        m[0] += wl * sm.g[0] * sm.g[0]; m[1] += wl * sm.g[0] * sm.g[1]; m[2] += wl * sm.g[0] * sm.g[2];
        m[3] += wl * sm.g[1] * sm.g[1]; m[4] += wl * sm.g[1] * sm.g[2]; m[5] += wl * sm.g[2] * sm.g[2];
      };
      for(const std::size_t* it = fb; it != fe; ++it)
      {
        const std::size_t f = *it;
        const auto& fv = faces[f];
        const std::size_t k = fv.size();
        if(k == 3)
        {
          for(int q = 0; q < 3; ++q)
          {
            const Fit_sample& sm = samples[first[f] + std::size_t(q)];
            if(sm.w == 0) continue;
            for(int m = 0; m < 3; ++m)
              if(fv[std::size_t(m)] == v) add(sm.w * fit_bary_[q][m], sm);
          }
          continue;
        }
        const std::size_t own = std::size_t(std::count(fv.begin(), fv.end(), v));
        for(std::size_t j = 0; j < k; ++j)
          for(int q = 0; q < 3; ++q)
          {
            const Fit_sample& sm = samples[first[f] + 3 * j + std::size_t(q)];
            if(sm.w == 0) continue;
            for(std::size_t c = 0; c < own; ++c) add(sm.w * fit_bary_[q][0] / double(k), sm);
            if(fv[j] == v) add(sm.w * fit_bary_[q][1], sm);
            if(fv[(j + 1) % k] == v) add(sm.w * fit_bary_[q][2], sm);
          }
      }
      fit_b_[v] = b;
      fit_m_[v] = m;
    });
  }

  // The faces of each vertex (`internal::Vertex_faces`), made again when the faces changed;
  // returns whether they were.
  bool vertex_faces(std::size_t nv, const std::vector<std::vector<std::size_t>>& faces) const
  {
    if(fit_vertex_faces_.vertices() == nv && fit_faces_version_ == kept_.version) return false;
    fit_vertex_faces_.build(nv, faces);
    fit_faces_version_ = kept_.version;
    return true;
  }
  mutable internal::Vertex_faces fit_vertex_faces_;
  mutable std::size_t fit_faces_version_ = std::size_t(-1);

public:
  /// Sets the target offset, in local radii outside the ideal surface (0 = on it; unused by the fit).
  void set_offset(FT offset) { offset_ = offset; }
  /// Fits the surface instead of the vertices to the ideal surface (see `begin_iteration()`).
  void set_surface_fit(bool on) { surface_fit_ = on; }
  bool surface_fit() const { return surface_fit_; }

  const Ideal_tube_surface<Kernel>& surface() const { return *surface_; }
  bool normal_only() const { return normal_only_; }

private:
  std::shared_ptr<const Ideal_tube_surface<Kernel>> surface_;
  bool normal_only_;
  FT offset_ = 0;
  bool surface_fit_ = false;
  // The sums of the current iteration (surface fit): written by begin_iteration() alone, before
  // the concurrent per-vertex calls that only read them.
  mutable std::vector<std::array<double, 3>> fit_b_;
  mutable std::vector<std::array<double, 6>> fit_m_;
  mutable std::vector<double> fit_sd_, fit_edge_;
  mutable std::vector<std::array<double, 3>> fit_n_;

  Vector_3 fit_step(const Vector_3& model_normal, std::size_t i) const
  {
    if(i >= fit_b_.size()) return Vector_3(0, 0, 0);
    const bool own = fit_n_[i][0] != 0 || fit_n_[i][1] != 0 || fit_n_[i][2] != 0;
    const Vector_3 n = own ? internal::to_vector<Vector_3>(fit_n_[i]) : model_normal;
    const internal::Vec3d nd = internal::to_array(n);
    const double nx = nd[0], ny = nd[1], nz = nd[2];
    const auto& b = fit_b_[i];
    const auto& m = fit_m_[i];
    const double nb = nx * b[0] + ny * b[1] + nz * b[2];
    const double nmn = m[0] * nx * nx + m[3] * ny * ny + m[5] * nz * nz
                       + 2 * (m[1] * nx * ny + m[2] * nx * nz + m[4] * ny * nz);
    // sum(w lambda) = trace(M), so n^T M n / trace(M) is the mean squared cosine between n and the
    // samples' surface normals. Near the surface (within a tenth of an edge), below 1/2 (more than
    // about 45 degrees apart), moving along n mostly slides the vertex along the surface: it would
    // travel far for little fit (at the fine resolution such vertices ran into other sheets and
    // made the run restore and stall), so it stays. Further away (a flat cap inside a round one)
    // it must come closer whatever the angle, unless n is nearly tangent to every sample's surface.
    const double trace = m[0] + m[3] + m[5];
    const double min_cos2 = std::abs(fit_sd_[i]) < 0.1 * fit_edge_[i] ? 0.5 : 1e-2;
    if(!(nmn > min_cos2 * trace)) return Vector_3(0, 0, 0);
    double delta = -nb / nmn;
    // A vertex never aims further from the ideal surface than a fraction of its edges: enough
    // for facets to straddle a convex tube or come down into a crease, not enough for the two
    // sides of a narrow crease to be pulled through each other.
    const double bound = 0.5 * fit_edge_[i];
    delta = (std::min)(delta, bound - fit_sd_[i]);
    delta = (std::max)(delta, -bound - fit_sd_[i]);
    return FT(delta) * n;
  }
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
