// Copyright (c) 2026 CGAL_tubes developers.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_TUBES_REFINE_TUBE_MESH_H
#define CGAL_TUBES_REFINE_TUBE_MESH_H

// Stage 2 of the pipeline (paper 3.3, DESIGN.md section 5): the simplex mesh as a deformable model
// (Delingette 1999). Only vertex positions move; the topology of the input never changes.
//
// Law of motion (paper 3.3):
//   P(t+1) = P(t) + (1 - gamma) (P(t) - P(t-1)) + alpha_i F_int + beta_i F_ext
// Internal force (Delingette 1999, DESIGN.md 5), see internal/simplex_geometry.h for the notation:
//   F_int = (eps~1 P1 + eps~2 P2 + eps~3 P3 - F) + (L(r, d~, phi~) - h) N
// with h = (P - F).N = L(r, d, phi) (the identity holds whenever d <= r; using h itself keeps the
// force exact when the projection falls outside the circumcircle), d~ = |F~ - C|, F~ = sum eps~_j P_j,
// and phi~ the mean simplex angle over the `rigidity`-ring neighbourhood of the vertex.

#include <CGAL_tubes/internal/json.h>
#include <CGAL_tubes/internal/parallel_for.h>
#include <CGAL_tubes/internal/simplex_geometry.h>
#include <CGAL_tubes/triangulate_tube_mesh.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/boost/graph/Euler_operations.h>
#include <CGAL/boost/graph/helpers.h>
#include <CGAL/boost/graph/iterator.h>
#include <CGAL/boost/graph/named_params_helper.h>
#include <CGAL/Named_function_parameters.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <functional>
#include <ostream>
#include <stdexcept>
#include <type_traits>
#include <utility>
#include <vector>

namespace CGAL_tubes {

/*!
  \brief Sets the deformable model of stage 2 (paper 3.3, DESIGN.md 5).

  How the defaults were chosen (sweeps over alpha, beta, gamma, rigidity on a perturbed simplex
  sphere of 320 vertices, a bumpy sphere and a straight simplex tube of radius 0.8 pulled to the
  ideal radius 1; see test/test_refinement.cpp): alpha = 0.5, beta = 0.2, gamma = 0.65, rigidity = 1
  converge fastest on the sphere (about 25 iterations to a displacement below 1e-3 edge lengths),
  bring the tube to radius 1 within 1e-4 in its middle, and stay clear of the stability limit.

  Stability: on a honeycomb the stiffest mode of the shape force is the "checkerboard" (alternate
  vertices up and down); for rigidity 1 its gain is about 3 alpha per iteration, so with the
  inertia 1 - gamma the iteration is stable for alpha < 2 (2 - gamma) / 3 (0.9 at gamma = 0.65).
  Larger rigidities are more forgiving (gain about 1.2 alpha for rigidity 2). Beyond the limit the
  surface crumples; the safety checks still prevent folds and self-intersections.
*/
struct Refinement_parameters
{
  /// Weight alpha of the internal (regularising) force; see the stability note above.
  double alpha = 0.5;
  /// Weight beta of the external (data) force; 0.2 moves a vertex a fifth of the way to the data per step.
  double beta = 0.2;
  /// Damping gamma in [0, 1]: the inertia term is (1 - gamma)(P(t) - P(t-1)). 0.65 as in Delingette.
  double gamma = 0.65;
  /*!
    Neighbourhood size for the target simplex angle phi~: the unweighted mean of phi over every
    vertex at graph distance <= `rigidity` from the vertex (0 = the vertex alone, so phi~ = phi and
    the shape force only reacts to the metric change d -> d~; 1 = itself and its three neighbours;
    2 = up to ten vertices; ...). Larger values smooth the curvature at a larger scale.
  */
  std::size_t rigidity = 1;
  /// Target metric parameters eps~ (barycentric, summing to 1); (1/3,1/3,1/3) spaces vertices evenly.
  std::array<double, 3> target_metric{{1.0 / 3, 1.0 / 3, 1.0 / 3}};
  /// Maximal number of iterations (the paper runs 10 to 40).
  std::size_t iterations = 50;
  /// Convergence: stop when the largest displacement of an iteration is below
  /// `tolerance` times the mean edge length of the mesh.
  double tolerance = 1e-3;
  /// Each vertex moves at most this fraction of the mean length of its three edges per iteration.
  double max_step_fraction = 0.2;
  /*!
    The output triangulation is tested for self-intersections every `check_every` iterations and
    always at the end (0 = only at the end); folds are tested at every iteration. A full check costs
    about 30 iterations (about 15 ms for 5000 vertices), hence 10: the checks then cost about as
    much as the iterations, and a failed check loses at most 10 iterations.
  */
  std::size_t check_every = 10;
  /*!
    When a check fails, first put back only the vertices around the intersecting triangles (and
    halve their later steps), keeping that state if it passes a second check; false: always put
    back the whole mesh and halve every later step.
  */
  bool local_restores = true;
  /// Optional per-vertex alpha / beta, indexed like `vertices(mesh)` (empty = the uniform value).
  std::vector<double> alpha_per_vertex, beta_per_vertex;
  /*!
    Never lower the smallest angle of the output triangulation below the input's: at every
    iteration, the vertices of a face whose fattest triangulation would get thinner than that (and
    than it is) have their steps halved like those of a folding face; after the last iteration,
    vertices of triangles still thinner (the whole mesh's triangulation may forbid a face's best
    diagonal) are moved back towards their input positions. Off here, where the model is generic;
    the pipeline, `Tube_meshing_parameters`, turns it on.
  */
  bool keep_min_angle = false;
  /// When false the normal part of F_int is dropped (only the tangential, metric part acts).
  bool use_normal_internal_force = true;
  /// Compute forces with TBB when available (`CGAL_TUBES_HAS_TBB`); results are identical either way.
  bool parallel = true;
};

/*! \brief Records one iteration of the refinement, as the visitor receives it. */
struct Refinement_iteration_stats
{
  std::size_t iteration = 0;      ///< 1-based
  double max_displacement = 0;    ///< largest vertex displacement of the iteration (mesh units)
  double mean_displacement = 0;   ///< mean vertex displacement of the iteration
  double time_ms = 0;             ///< wall time of the iteration, checks included
};

/*! \brief Reports what `refine_tube_mesh()` did. */
struct Refinement_report
{
  std::size_t iterations = 0;         ///< iterations run
  bool converged = false;             ///< stopped because the displacement fell below the tolerance
  double max_displacement = 0;        ///< largest displacement of the last iteration
  double mean_edge_length = 0;        ///< of the returned mesh (the tolerance's unit)
  std::size_t back_offs = 0;          ///< all back-offs: `fold_back_offs + angle_back_offs + restored_states`
  std::size_t fold_back_offs = 0;     ///< rounds of local step halving (or freezing) because faces would fold
  /// rounds of local step halving because faces would get thinner than the input's thinnest
  /// triangle, and none would fold (`Refinement_parameters::keep_min_angle`)
  std::size_t angle_back_offs = 0;
  std::size_t restored_states = 0;    ///< returns to the last valid state after a self-intersection
  /// of those, the returns of the vertices around the intersecting triangles alone (the others kept their progress)
  std::size_t local_restores = 0;
  std::size_t pinned_vertices = 0;    ///< vertices held back by the fold or angle test three iterations in a row, then kept still
  std::size_t self_intersection_checks = 0;
  bool input_self_intersects = false; ///< the fan-triangulated input already self-intersected: nothing was moved
  /// Smallest angle (degrees) of the output triangulation before and after.
  double initial_min_angle = 0, min_angle = 0;
  /// Vertices moved back towards the input after the last iteration so that no triangle got
  /// thinner than the input's thinnest (what the per-iteration angle test could not prevent).
  std::size_t angle_restored_vertices = 0;
  /// The returned mesh passed the final check (no fold, and no self-intersection unless the input had one).
  bool valid = true;
  std::vector<Refinement_iteration_stats> stats;

  /// Writes the report as one JSON object (non-finite numbers become `null`).
  void write_json(std::ostream& os) const
  {
    using internal::write_json_number;
    os << "{\"iterations\":" << iterations << ",\"converged\":" << (converged ? "true" : "false")
       << ",\"max_displacement\":";
    write_json_number(os, max_displacement);
    os << ",\"mean_edge_length\":";
    write_json_number(os, mean_edge_length);
    os << ",\"back_offs\":" << back_offs << ",\"fold_back_offs\":" << fold_back_offs
       << ",\"angle_back_offs\":" << angle_back_offs
       << ",\"restored_states\":" << restored_states << ",\"local_restores\":" << local_restores << ",\"pinned_vertices\":" << pinned_vertices
       << ",\"self_intersection_checks\":" << self_intersection_checks << ",\"initial_min_angle_deg\":";
    write_json_number(os, initial_min_angle);
    os << ",\"min_angle_deg\":";
    write_json_number(os, min_angle);
    os << ",\"angle_restored_vertices\":" << angle_restored_vertices
       << ",\"input_self_intersects\":" << (input_self_intersects ? "true" : "false")
       << ",\"valid\":" << (valid ? "true" : "false") << ",\"stats\":[";
    for(std::size_t i = 0; i < stats.size(); ++i)
    {
      os << (i ? "," : "") << "{\"iteration\":" << stats[i].iteration << ",\"max_displacement\":";
      write_json_number(os, stats[i].max_displacement);
      os << ",\"mean_displacement\":";
      write_json_number(os, stats[i].mean_displacement);
      os << ",\"time_ms\":";
      write_json_number(os, stats[i].time_ms);
      os << "}";
    }
    os << "]}";
  }
};

namespace internal {

/*! \brief The two parts of F_int: along the plane of the neighbours (metric) and along N (shape). */
template <typename Kernel>
struct Internal_force
{
  typename Kernel::Vector_3 tangential, normal;
};

/*!
  \brief Computes Delingette's internal force at a vertex from its geometry `g`, its neighbours and
  the targets (metric parameters `eps_t`, simplex angle `phi_t`). See the top of this file.
*/
template <typename Kernel>
Internal_force<Kernel> simplex_internal_force(const Simplex_vertex_geometry<Kernel>& g,
                                              const typename Kernel::Point_3& p1,
                                              const typename Kernel::Point_3& p2,
                                              const typename Kernel::Point_3& p3,
                                              const std::array<double, 3>& eps_t,
                                              typename Kernel::FT phi_t)
{
  using FT = typename Kernel::FT;
  using Vector_3 = typename Kernel::Vector_3;
  const auto o = CGAL::ORIGIN;
  const typename Kernel::Point_3 ft = o + (FT(eps_t[0]) * (p1 - o) + FT(eps_t[1]) * (p2 - o)
                                           + FT(eps_t[2]) * (p3 - o));
  Internal_force<Kernel> f{ft - g.projection, Vector_3(0, 0, 0)};
  if(g.degenerate) return f; // no plane: only the metric (Laplacian-like) part acts
  const FT dt = std::sqrt(CGAL::squared_distance(ft, g.circumcenter));
  f.normal = (simplex_height(g.circumradius, dt, phi_t) - g.height) * g.normal;
  return f;
}

// The optional member of the ExternalForce concept (External_force.h): called once per iteration,
// from one thread, before the per-vertex calls.
template <typename Force, typename Point_3>
auto begin_force_iteration(const Force& f, const std::vector<Point_3>& x,
                           const std::vector<std::vector<std::size_t>>& faces, bool parallel)
  -> decltype(f.begin_iteration(x, faces, parallel), void())
{
  f.begin_iteration(x, faces, parallel);
}
template <typename Force, typename... Ignored>
void begin_force_iteration(const Force&, const Ignored&...) {}

// The optional member `triangulate_output(polygons, triangles, triangle_to_polygon)` of a force
// that knows how the pipeline will triangulate the result (`Centerline_external_force` with the
// fit near the surface): the self-intersection checks then judge those very triangles.
template <typename Mesh, typename Force>
auto output_triangulator(const Force& f, const Mesh&)
  -> decltype(f.triangulate_output(std::declval<const Mesh&>(), std::declval<Mesh&>(),
                                   std::declval<std::vector<std::size_t>*>()),
              std::function<bool(const Mesh&, Mesh&, std::vector<std::size_t>*)>())
{
  return [&f](const Mesh& in, Mesh& out, std::vector<std::size_t>* t2p) { return f.triangulate_output(in, out, t2p); };
}
template <typename Mesh, typename... Ignored>
std::function<bool(const Mesh&, Mesh&, std::vector<std::size_t>*)> output_triangulator(const Ignored&...)
{
  return [](const Mesh& in, Mesh& out, std::vector<std::size_t>* t2p) { return triangulate_tube_mesh(in, out, t2p); };
}


/*!
  \brief The safety checks of the refinement (DESIGN.md 5).
  - Folds, at every iteration: on the fan triangulation (k - 2 triangles per k-gon, fanned from
    the face's first vertex), cheap and local.
  - Self-intersections, every `check_every` iterations and at the end: on the triangulation the
    pipeline outputs (`triangulate_tube_mesh()`, rebuilt for the current positions because its
    diagonals depend on the geometry), with `does_self_intersect` on Epick whatever the user's
    kernel, so the predicates are filtered and exact.
*/
class Refinement_checks
{
public:
  using EK = CGAL::Exact_predicates_inexact_constructions_kernel;
  using Mesh = CGAL::Surface_mesh<EK::Point_3>;

  Refinement_checks(std::size_t nv, const std::vector<std::vector<std::size_t>>& faces)
  {
    for(std::size_t i = 0; i < nv; ++i) vertex_.push_back(add_vertex(polygons_));
    face_first_.push_back(0);
    std::vector<Mesh::Vertex_index> poly;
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

  /// True when the output triangulation of `x` self-intersects (or cannot be built).
  template <typename Point_3>
  bool self_intersects(const std::vector<Point_3>& x)
  {
    Mesh tm;
    if(!triangulation(x, tm)) return true;
    return CGAL::Polygon_mesh_processing::does_self_intersect(tm);
  }

  /*!
    Like `self_intersects()`, and collects in `faces` (sorted, once each) the polygons holding an
    intersecting triangle; `faces` stays empty when the triangulation cannot be built.
  */
  template <typename Point_3>
  bool intersecting_faces(const std::vector<Point_3>& x, std::vector<std::size_t>& faces)
  {
    faces.clear();
    Mesh tm;
    std::vector<std::size_t> polygon_of;
    if(!triangulation(x, tm, &polygon_of)) return true;
    if(!CGAL::Polygon_mesh_processing::does_self_intersect(tm)) return false;
    std::vector<std::pair<Mesh::Face_index, Mesh::Face_index>> pairs;
    CGAL::Polygon_mesh_processing::self_intersections(tm, std::back_inserter(pairs));
    for(const auto& fp : pairs)
    {
      faces.push_back(polygon_of[std::size_t(fp.first)]);
      faces.push_back(polygon_of[std::size_t(fp.second)]);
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
    if(!triangulation(x, tm, &polygon_of, true)) return -1;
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
        const EK::Point_3& pt = tm.point(w);
        q[k++] = {{pt.x(), pt.y(), pt.z()}};
      }
      const double a = internal::triangle_min_angle_deg(q);
      best = (std::min)(best, a);
      if(a < below) for_each_vertex_of_face(polygon, [&](std::size_t w) { low.push_back(w); });
    }
    return best;
  }

private:
  template <typename Point_3>
  bool triangulation(const std::vector<Point_3>& x, Mesh& tm, std::vector<std::size_t>* polygon_of = nullptr,
                     bool shape_only = false)
  {
    auto vpm = get(CGAL::vertex_point, polygons_);
    for(std::size_t i = 0; i < x.size(); ++i)
      put(vpm, vertex_[i],
          EK::Point_3(CGAL::to_double(x[i].x()), CGAL::to_double(x[i].y()), CGAL::to_double(x[i].z())));
    return shape_only ? triangulate_tube_mesh(polygons_, tm, polygon_of) : triangulate_(polygons_, tm, polygon_of);
  }

public:
  /// How the output is triangulated (shape-only unless the force says otherwise).
  std::function<bool(const Mesh&, Mesh&, std::vector<std::size_t>*)> triangulate_ =
    [](const Mesh& in, Mesh& out, std::vector<std::size_t>* t2p) { return triangulate_tube_mesh(in, out, t2p); };

private:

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
    return {{CGAL::to_double(n.x()), CGAL::to_double(n.y()), CGAL::to_double(n.z())}};
  }

  Mesh polygons_; // the simplex mesh itself, with Epick points
  std::vector<Mesh::Vertex_index> vertex_;
  std::vector<std::array<std::size_t, 3>> triangles_;
  std::vector<std::size_t> face_first_; // fan triangles of face f: [face_first_[f], face_first_[f+1])
};

/*!
  \brief The deformable model on plain arrays: positions, the three neighbours of every vertex in
  orientation order, and the faces (for the checks). `refine_tube_mesh()` fills it from a mesh.
*/
template <typename Kernel>
class Deformable_simplex_model
{
public:
  using FT = typename Kernel::FT;
  using Point_3 = typename Kernel::Point_3;
  using Vector_3 = typename Kernel::Vector_3;
  static_assert(std::is_floating_point<FT>::value,
                "refine_tube_mesh needs a kernel with a floating-point number type (e.g. Epick)");

  Deformable_simplex_model(std::vector<Point_3> positions,
                           std::vector<std::array<std::size_t, 3>> neighbors,
                           std::vector<std::vector<std::size_t>> faces)
    : x_(std::move(positions)), nbr_(std::move(neighbors)), faces_(std::move(faces)),
      check_(x_.size(), faces_)
  {}

  const std::vector<Point_3>& positions() const { return x_; }

  /// Geometry of every vertex in the current state.
  std::vector<Simplex_vertex_geometry<Kernel>> geometry(bool parallel = false) const
  {
    std::vector<Simplex_vertex_geometry<Kernel>> g(x_.size());
    for_each_index(x_.size(), parallel, [&](std::size_t i) {
      g[i] = simplex_vertex_geometry(x_[i], x_[nbr_[i][0]], x_[nbr_[i][1]], x_[nbr_[i][2]]);
    });
    return g;
  }

  /// Vertices within `rings` graph steps of each vertex (itself included), in CSR form.
  void build_neighborhoods(std::size_t rings)
  {
    const std::size_t n = x_.size();
    ring_start_.assign(1, 0);
    ring_.clear();
    std::vector<std::size_t> mark(n, std::size_t(-1)), frontier, next;
    for(std::size_t i = 0; i < n; ++i)
    {
      frontier.assign(1, i);
      mark[i] = i;
      ring_.push_back(i);
      for(std::size_t k = 0; k < rings && !frontier.empty(); ++k)
      {
        next.clear();
        for(std::size_t v : frontier)
          for(std::size_t w : nbr_[v])
            if(mark[w] != i) { mark[w] = i; next.push_back(w); ring_.push_back(w); }
        frontier.swap(next);
      }
      ring_start_.push_back(ring_.size());
    }
  }

  template <typename Force, typename Visitor>
  Refinement_report run(const Force& force, const Refinement_parameters& p, Visitor&& visitor)
  {
    const std::size_t n = x_.size();
    if(!p.alpha_per_vertex.empty() && p.alpha_per_vertex.size() != n)
      throw std::invalid_argument("refine_tube_mesh: alpha_per_vertex must have one value per vertex");
    if(!p.beta_per_vertex.empty() && p.beta_per_vertex.size() != n)
      throw std::invalid_argument("refine_tube_mesh: beta_per_vertex must have one value per vertex");
    build_neighborhoods(p.rigidity);
    check_.triangulate_ = output_triangulator<Refinement_checks::Mesh>(force, Refinement_checks::Mesh());

    Refinement_report report;
    std::vector<Point_3> prev = x_, next(n), valid = x_;
    std::vector<Vector_3> step(n);
    std::vector<Simplex_vertex_geometry<Kernel>> geo(n);
    std::vector<FT> phi_t(n), local_edge(n), disp(n);
    std::vector<FT> factor(n, FT(1));
    std::vector<unsigned char> pinned(n, 0);
    std::vector<int> fold_streak(n, 0);
    std::vector<std::size_t> folded;
    Refinement_checks::Orientation ref_orientation, new_orientation;
    check_.orientation(x_, ref_orientation); // updated with each accepted step

    const std::vector<Point_3> input = x_;
    std::vector<std::size_t> low;
    const double input_angle = check_.min_angle(x_, 0, low);
    report.initial_min_angle = report.min_angle = input_angle;
    // The angle guard's per-face figures (keep_min_angle): the current state's and a step's.
    std::vector<double> face_angle_now, face_angle_next;
    if(p.keep_min_angle) face_angles(x_, face_angle_now, p.parallel);
    report.input_self_intersects = check_.self_intersects(x_);
    ++report.self_intersection_checks;
    // An input that already intersects itself (branches that overlap in space) cannot be guarded
    // against new intersections: it is handed back unmoved rather than refined unchecked.
    if(report.input_self_intersects)
    {
      report.valid = false;
      report.mean_edge_length = CGAL::to_double(mean_edge_length());
      return report;
    }
    bool valid_is_current = true; // `valid` == x_ and x_ passed the self-intersection check
    FT scale = 1;                 // global step scale, halved after each restored state
    std::vector<FT> vertex_scale(n, FT(1)); // halved where a local restore put a vertex back
    std::vector<std::size_t> bad_faces;
    std::vector<unsigned char> mark(n, 0);

    for(std::size_t it = 1; it <= p.iterations; ++it)
    {
      const auto t0 = std::chrono::steady_clock::now();
      // Pass 1: geometry and local edge length of every vertex (reads x_ only).
      for_each_index(n, p.parallel, [&](std::size_t i) {
        const auto& q = nbr_[i];
        geo[i] = simplex_vertex_geometry(x_[i], x_[q[0]], x_[q[1]], x_[q[2]]);
        local_edge[i] = (std::sqrt(CGAL::squared_distance(x_[i], x_[q[0]]))
                         + std::sqrt(CGAL::squared_distance(x_[i], x_[q[1]]))
                         + std::sqrt(CGAL::squared_distance(x_[i], x_[q[2]]))) / 3;
      });
      // Mean edge length (the tolerance's unit): each edge is counted once per end, and
      // sum_i local_edge[i] = (2/3) sum_e |e| = (V/E) sum_e |e| since 2E = 3V.
      FT edge_sum = 0;
      for(std::size_t i = 0; i < n; ++i) edge_sum += local_edge[i];
      const FT mean_edge = n ? edge_sum / FT(n) : FT(0);
      // A force that looks at the whole surface (not just the vertex) sees the current state first.
      begin_force_iteration(force, x_, faces_, p.parallel);
      // Pass 2: the motion of every vertex (reads x_, prev, geo; writes step[i] only).
      for_each_index(n, p.parallel, [&](std::size_t i) {
        FT s = 0;
        for(std::size_t k = ring_start_[i]; k < ring_start_[i + 1]; ++k) s += geo[ring_[k]].phi;
        phi_t[i] = s / FT(ring_start_[i + 1] - ring_start_[i]);
        const auto& q = nbr_[i];
        const Internal_force<Kernel> fi =
          simplex_internal_force(geo[i], x_[q[0]], x_[q[1]], x_[q[2]], p.target_metric, phi_t[i]);
        const Vector_3 fint = p.use_normal_internal_force ? fi.tangential + fi.normal : fi.tangential;
        const Vector_3 fext = force(x_[i], geo[i].normal, i);
        const FT a = p.alpha_per_vertex.empty() ? FT(p.alpha) : FT(p.alpha_per_vertex[i]);
        const FT b = p.beta_per_vertex.empty() ? FT(p.beta) : FT(p.beta_per_vertex[i]);
        Vector_3 d = FT(1 - p.gamma) * (x_[i] - prev[i]) + a * fint + b * fext;
        // Bound the step by a fraction of the local edge length (DESIGN 5): no single iteration
        // can move a vertex across its neighbours.
        const FT len = std::sqrt(d.squared_length()), cap = FT(p.max_step_fraction) * local_edge[i];
        if(!(len <= cap)) d = (len > 0 && std::isfinite(len)) ? (cap / len) * d : Vector_3(0, 0, 0);
        step[i] = pinned[i] ? Vector_3(0, 0, 0) : (scale * vertex_scale[i]) * d;
      });

      // Fold check (every iteration, cheap), local: the vertices of a face that would fold get
      // their step halved, up to four times, then frozen; the other vertices keep theirs. The
      // frozen set only grows, so the loop ends (at worst with every vertex frozen).
      // With keep_min_angle, a face whose fattest triangulation would get thinner than the
      // input's smallest angle (and than it is now) is held back alike: a guard at the end alone
      // must move whole neighbourhoods back towards stage 1 (neuror_zero-diameter: 67 of 156
      // vertices, a fourfold mean deviation), where holding a few vertices back early costs little.
      std::fill(factor.begin(), factor.end(), FT(1));
      bool reduced = false;
      for(int attempt = 0;; ++attempt)
      {
        for(std::size_t i = 0; i < n; ++i) next[i] = x_[i] + factor[i] * step[i];
        bool folds = check_.folds(next, ref_orientation, new_orientation, folded);
        const bool geometric_fold = folds;
        if(p.keep_min_angle)
        {
          face_angles(next, face_angle_next, p.parallel);
          for(std::size_t f = 0; f < faces_.size(); ++f)
            if(face_angle_next[f] < input_angle && face_angle_next[f] < face_angle_now[f])
            {
              folded.push_back(f);
              folds = true;
            }
          std::sort(folded.begin(), folded.end());
          folded.erase(std::unique(folded.begin(), folded.end()), folded.end());
        }
        if(!folds) break;
        ++(geometric_fold ? report.fold_back_offs : report.angle_back_offs);
        reduced = true;
        bool changed = false;
        for(std::size_t f : folded)
          check_.for_each_vertex_of_face(f, [&](std::size_t v) {
            const FT g = attempt < 4 ? factor[v] / 2 : FT(0);
            changed = changed || g != factor[v];
            factor[v] = g;
          });
        if(!changed)
        {
          // Cannot happen (a face whose vertices all stand still keeps its orientation), but
          // never loop: stand still everywhere.
          std::fill(factor.begin(), factor.end(), FT(0));
          next = x_;
          check_.orientation(next, new_orientation);
          face_angle_next = face_angle_now;
          break;
        }
      }
      // A vertex held back three iterations in a row presses against the fold constraint: it is
      // pinned where it is for the rest of the run, so the others can settle (and the run converge).
      for(std::size_t i = 0; i < n; ++i)
      {
        fold_streak[i] = factor[i] < FT(1) ? fold_streak[i] + 1 : 0;
        if(fold_streak[i] >= 3 && !pinned[i]) { pinned[i] = 1; ++report.pinned_vertices; }
      }
      std::swap(ref_orientation, new_orientation);
      if(p.keep_min_angle) face_angle_now.swap(face_angle_next);
      bool moved = false;
      for(std::size_t i = 0; i < n && !moved; ++i) moved = factor[i] > 0 && step[i] != CGAL::NULL_VECTOR;
      prev.swap(x_);
      x_.swap(next);
      for(std::size_t i = 0; i < n; ++i)
        if(factor[i] == FT(0)) prev[i] = x_[i]; // a frozen vertex loses its velocity
      if(!moved) scale /= 2; // a stuck model stops below

      FT dmax = 0, dsum = 0;
      for(std::size_t i = 0; i < n; ++i)
      {
        disp[i] = std::sqrt(CGAL::squared_distance(x_[i], prev[i]));
        dmax = (std::max)(dmax, disp[i]);
        dsum += disp[i];
      }
      valid_is_current = valid_is_current && !moved;

      // Self-intersection check every `check_every` iterations. When it fails, the vertices
      // around the intersecting triangles go back to the last valid state and their later steps
      // are halved, the others keep their progress; if that state is not free of intersections
      // either, everything goes back and all later steps are halved. One local conflict once
      // halved every step of a large mesh, which then stopped short of the surface
      // (opencco_fig6_vascusynth: 7 restores, a step scale of 1/128 and a false convergence).
      bool restored = false;
      if(p.check_every > 0 && it % p.check_every == 0 && !report.input_self_intersects && !valid_is_current)
      {
        ++report.self_intersection_checks;
        if(check_.intersecting_faces(x_, bad_faces))
        {
          restored = true;
          ++report.restored_states;
          bool mended = false;
          if(p.local_restores && !bad_faces.empty())
          {
            // The mixed state must be free of intersections and, face by face, turned no more
            // than a step could turn it (a face with vertices from both states could fold):
            // up to three rounds, each putting back the faces still at fault, then everything.
            std::fill(mark.begin(), mark.end(), 0);
            for(int round = 0; round < 3 && !mended && !bad_faces.empty(); ++round)
            {
              for(std::size_t f : bad_faces)
                check_.for_each_vertex_of_face(f, [&](std::size_t v) {
                  if(mark[v] == 0) mark[v] = 1;
                  for(std::size_t w : nbr_[v]) if(mark[w] == 0) mark[w] = 1;
                });
              for(std::size_t v = 0; v < n; ++v)
                if(mark[v] == 1)
                {
                  x_[v] = valid[v];
                  prev[v] = valid[v];
                  vertex_scale[v] /= 2;
                  mark[v] = 2; // put back once
                }
              ++report.self_intersection_checks;
              if(check_.intersecting_faces(x_, bad_faces)) continue;
              mended = !check_.folds(x_, ref_orientation, new_orientation, bad_faces);
            }
          }
          if(mended)
          {
            ++report.local_restores;
            valid = x_;
          }
          else
          {
            x_ = valid;
            prev = valid;
            scale /= 2;
          }
          check_.orientation(x_, ref_orientation);
          if(p.keep_min_angle) face_angles(x_, face_angle_now, p.parallel);
        }
        else
          valid = x_;
        valid_is_current = true;
      }

      Refinement_iteration_stats st;
      st.iteration = it;
      st.max_displacement = CGAL::to_double(dmax);
      st.mean_displacement = n ? CGAL::to_double(dsum) / double(n) : 0.;
      st.time_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
      report.stats.push_back(st);
      report.iterations = it;
      report.max_displacement = st.max_displacement;
      if(!notify(visitor, st)) break;
      // Converged only on a full, unreduced step: a step cut by the safety checks says nothing.
      if(moved && !reduced && !restored && dmax < FT(p.tolerance) * mean_edge)
      {
        report.converged = true;
        break;
      }
      if(scale < FT(1) / 1024) break; // stalled: nothing can move safely any more
    }

    // Final check, always: never hand back a state that was not verified.
    if(!valid_is_current && !report.input_self_intersects)
    {
      ++report.self_intersection_checks;
      if(check_.self_intersects(x_))
      {
        ++report.restored_states;
        x_ = valid;
      }
    }
    if(p.keep_min_angle) keep_min_angle(input, input_angle, report);
    else report.min_angle = check_.min_angle(x_, 0, low);
    report.back_offs = report.fold_back_offs + report.angle_back_offs + report.restored_states;
    report.valid = !report.input_self_intersects;
    report.mean_edge_length = CGAL::to_double(mean_edge_length());
    return report;
  }

  FT mean_edge_length() const
  {
    FT s = 0;
    std::size_t c = 0;
    for(std::size_t i = 0; i < x_.size(); ++i)
      for(std::size_t j : nbr_[i])
        if(j > i) { s += std::sqrt(CGAL::squared_distance(x_[i], x_[j])); ++c; }
    return c ? s / FT(c) : FT(0);
  }

private:
  /*
    Per face, the smallest angle (degrees) of its fattest triangulation on its own (no diagonal
    forbidden, unlike the whole mesh's, where a diagonal may already be an edge elsewhere): what the
    angle guard watches at every iteration, with the same formula as the output's figure.
  */
  void face_angles(const std::vector<Point_3>& x, std::vector<double>& out, bool parallel) const
  {
    out.resize(faces_.size());
    for_each_index(faces_.size(), parallel, [&](std::size_t f) {
      const auto& fv = faces_[f];
      std::vector<std::array<double, 3>> pts;
      std::vector<std::size_t> ids;
      for(std::size_t i = 0; i < fv.size(); ++i)
      {
        const auto& q = x[fv[i]];
        pts.push_back({{CGAL::to_double(q.x()), CGAL::to_double(q.y()), CGAL::to_double(q.z())}});
        ids.push_back(i);
      }
      double a = 180;
      for(const auto& t : internal::triangulate_polygon(pts, ids, [](std::size_t, std::size_t) { return false; }))
        a = (std::min)(a, internal::triangle_min_angle_deg({pts[t[0]], pts[t[1]], pts[t[2]]}));
      out[f] = a;
    });
  }

  /*
    Triangle quality is never worse than the input's (DESIGN 5): while some output triangle has
    a smaller angle than the input's smallest, the vertices of those triangles are moved back
    towards their input positions (half of their displacement, up to four times, then all of it);
    if that does not do, or the result intersects itself, the input is handed back.
  */
  void keep_min_angle(const std::vector<Point_3>& input, double input_angle, Refinement_report& report)
  {
    const std::vector<Point_3> refined = x_;
    std::vector<FT> t(x_.size(), FT(1));
    std::vector<std::size_t> low;
    bool changed = false;
    for(int round = 0;; ++round)
    {
      const double a = check_.min_angle(x_, input_angle, low);
      report.min_angle = a;
      if(low.empty() && a >= 0) break;
      if(round == 24 || a < 0)
      {
        x_ = input;
        report.min_angle = input_angle;
        report.angle_restored_vertices = x_.size();
        return;
      }
      for(std::size_t v : low)
        if(t[v] > 0)
        {
          if(t[v] == FT(1)) ++report.angle_restored_vertices;
          t[v] = round < 4 ? t[v] / 2 : FT(0);
          x_[v] = input[v] + t[v] * (refined[v] - input[v]);
        }
      changed = true;
    }
    if(changed)
    {
      ++report.self_intersection_checks;
      if(check_.self_intersects(x_))
      {
        ++report.restored_states;
        x_ = input;
        report.min_angle = input_angle;
      }
    }
  }

  template <typename Visitor>
  static bool notify(Visitor& v, const Refinement_iteration_stats& s)
  {
    if constexpr(std::is_same<decltype(v(s)), bool>::value) return v(s);
    else { v(s); return true; }
  }

  std::vector<Point_3> x_;
  std::vector<std::array<std::size_t, 3>> nbr_;
  std::vector<std::vector<std::size_t>> faces_;
  std::vector<std::size_t> ring_start_, ring_;
  Refinement_checks check_;
};

/// The visitor used when none is given: ignores the statistics.
struct Default_refinement_visitor
{
  void operator()(const Refinement_iteration_stats&) const {}
};

} // namespace internal

/*!
  \brief Returns the three neighbours of the vertex `v` of a 2-simplex mesh in orientation order:
  on an outward-oriented mesh, (P2 - P1) x (P3 - P1) points outward.
  \pre `v` has degree 3.
*/
template <typename PolygonMesh>
std::array<typename boost::graph_traits<PolygonMesh>::vertex_descriptor, 3>
simplex_neighbors(typename boost::graph_traits<PolygonMesh>::vertex_descriptor v, const PolygonMesh& mesh)
{
  // halfedges_around_target visits the incoming halfedges clockwise seen from outside
  // (h, opposite(next(h)), ...), so the second and third are swapped.
  const auto h0 = halfedge(v, mesh);
  const auto h1 = opposite(next(h0, mesh), mesh);
  const auto h2 = opposite(next(h1, mesh), mesh);
  return {{source(h0, mesh), source(h2, mesh), source(h1, mesh)}};
}

/*!
  \brief Refines a closed 2-simplex mesh with the deformable model of paper 3.3 (DESIGN.md 5),
  moving its vertices only.

  \tparam PolygonMesh a model of `MutableFaceGraph`: closed, every vertex of degree 3, outward oriented
  \tparam ExternalForce a model of the `ExternalForce` concept (External_force.h): a callable
          `Vector_3 operator()(const Point_3& p, const Vector_3& n, std::size_t i) const`, with `i` the
          position of the vertex in `vertices(mesh)`; it must be safe to call concurrently when TBB is on.
  \param simplex_mesh the mesh to refine, modified in place
  \param force the external force
  \param p the parameters of the model
  \param np optional named parameters among
    - `vertex_point_map`: read/write property map of the points (default: the internal one)
    - `visitor`: a callable taking a `const Refinement_iteration_stats&` after each iteration;
      when it returns `bool`, `false` stops the refinement.

  Guarantees: the topology is unchanged; each step is bounded by `p.max_step_fraction` of the mean
  length of the vertex's edges; where a step would fold a face (its vector area turning by more
  than 90 degrees, or a fan triangle that agreed with its face turning over), the steps of that
  face's vertices are halved, up to four times, then cancelled (the rest of the mesh moves on), and a
  vertex held back three iterations in a row is pinned for the rest of the run; every `p.check_every` iterations and at the end, the triangulation of
  `triangulate_tube_mesh()` is tested with `CGAL::Polygon_mesh_processing::does_self_intersect`
  (Epick), and a failing state is replaced by the last state that passed (all later steps are then
  halved). So an input whose triangulation is free of self-intersections is returned free of them;
  when the input already self-intersects, `report.input_self_intersects` is set, the
  self-intersection guard is skipped and `report.valid` is false. All of it is counted in the report.

  Determinism: every vertex's new position depends only on the previous state, so the TBB run
  (`CGAL_TUBES_HAS_TBB`, `p.parallel`) is bit-identical to the sequential one.

  \throw std::invalid_argument if a vertex does not have degree 3, the mesh has a border, or a
         per-vertex parameter vector has the wrong size.
*/
template <typename PolygonMesh, typename ExternalForce,
          typename NamedParameters = CGAL::parameters::Default_named_parameters>
Refinement_report refine_tube_mesh(PolygonMesh& simplex_mesh, const ExternalForce& force,
                                   const Refinement_parameters& p = Refinement_parameters(),
                                   const NamedParameters& np = CGAL::parameters::default_values())
{
  using CGAL::parameters::choose_parameter;
  using CGAL::parameters::get_parameter;
  using VPM = typename CGAL::GetVertexPointMap<PolygonMesh, NamedParameters>::type;
  using Point_3 = typename boost::property_traits<VPM>::value_type;
  using K = typename CGAL::Kernel_traits<Point_3>::Kernel;
  using vertex_descriptor = typename boost::graph_traits<PolygonMesh>::vertex_descriptor;

  VPM vpm = choose_parameter(get_parameter(np, CGAL::internal_np::vertex_point),
                             get_property_map(CGAL::vertex_point, simplex_mesh));
  auto visitor = choose_parameter(get_parameter(np, CGAL::internal_np::visitor),
                                  internal::Default_refinement_visitor());

  const auto vindex = CGAL::get_initialized_vertex_index_map(simplex_mesh);
  std::vector<vertex_descriptor> verts;
  std::vector<Point_3> x;
  for(vertex_descriptor v : vertices(simplex_mesh)) { verts.push_back(v); x.push_back(get(vpm, v)); }
  // Work in the order of vertices(mesh): that is the index the force and the per-vertex vectors see.
  std::vector<std::size_t> pos(verts.size());
  for(std::size_t i = 0; i < verts.size(); ++i) pos[get(vindex, verts[i])] = i;

  for(auto h : halfedges(simplex_mesh))
    if(is_border(h, simplex_mesh))
      throw std::invalid_argument("refine_tube_mesh: the simplex mesh must be closed");
  if(verts.empty())
  {
    Refinement_report empty;
    empty.converged = true; // nothing to move
    return empty;
  }

  std::vector<std::array<std::size_t, 3>> nbr(verts.size());
  for(std::size_t i = 0; i < verts.size(); ++i)
  {
    if(CGAL::halfedges_around_target(verts[i], simplex_mesh).size() != 3)
      throw std::invalid_argument("refine_tube_mesh: every vertex of a 2-simplex mesh has degree 3");
    const auto q = simplex_neighbors(verts[i], simplex_mesh);
    for(int j = 0; j < 3; ++j) nbr[i][j] = pos[get(vindex, q[j])];
  }
  std::vector<std::vector<std::size_t>> face_list;
  for(auto f : faces(simplex_mesh))
  {
    face_list.emplace_back();
    for(vertex_descriptor v : CGAL::vertices_around_face(halfedge(f, simplex_mesh), simplex_mesh))
      face_list.back().push_back(pos[get(vindex, v)]);
  }

  internal::Deformable_simplex_model<K> model(std::move(x), std::move(nbr), std::move(face_list));
  Refinement_report report = model.run(force, p, visitor);
  for(std::size_t i = 0; i < verts.size(); ++i) put(vpm, verts[i], model.positions()[i]);
  return report;
}

} // namespace CGAL_tubes

#endif // CGAL_TUBES_REFINE_TUBE_MESH_H
