// Copyright (c) 2026 CGAL_tubes developers.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_TUBES_INTERNAL_SELF_INTERSECTION_H
#define CGAL_TUBES_INTERNAL_SELF_INTERSECTION_H

// The one self-intersection test of the package (DESIGN section 6: "no self-intersection" is
// judged on the output triangulation): does this triangulation of this polygon mesh intersect
// itself, and which triangle pairs. The kernel is chosen once, here: CGAL's self-intersection
// predicates are only trustworthy when exact, so a kernel with inexact predicates
// (`Simple_cartesian<double>`) is replaced by `Epick` (the same doubles, filtered exact predicates).

#include <CGAL_tubes/internal/output_triangulation.h>
#include <CGAL_tubes/internal/parallel_for.h>
#include <CGAL_tubes/internal/polygon_triangulation.h>
#include <CGAL_tubes/internal/robust_kernel.h>

#include <CGAL/Algebraic_structure_traits.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Kernel_23/internal/Has_boolean_tags.h>
#include <CGAL/Kernel_traits.h>
#include <CGAL/Named_function_parameters.h>
// GCC 12 at -O2 flags a temporary of CGAL's face-pair test as maybe uninitialised once the test is
// inlined into a face-range query on an exact mesh (the union's pinch separation): a false
// positive inside CGAL, silenced for that header only.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif
#include <CGAL/Surface_mesh.h>
#include <CGAL/box_intersection_d.h>
#include <CGAL/boost/graph/iterator.h>
#include <CGAL/number_utils.h>

#include <boost/iterator/function_output_iterator.hpp>
#include <boost/property_map/property_map.hpp>

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstring>
#include <cstddef>
#include <functional>
#include <iterator>
#include <type_traits>
#include <utility>
#include <vector>

namespace CGAL_tubes {
namespace internal {

/// Triangle pairs, as indices of the triangles in `faces(tm)` order.
using Triangle_pairs = std::vector<std::pair<std::size_t, std::size_t>>;

/// Which intersecting polygon pairs (indices in `faces(mesh)` order) are expected, because the
/// input's own tubes overlap there and the union step will resolve them (empty: none is).
using Allowed_self_intersections = std::function<bool(std::size_t polygon_a, std::size_t polygon_b)>;

/*
  The box pairs of `boxes` (of triangles of `tm`) whose triangles PMP's own face-pair test
  (`Strict_intersect_faces`, on `gt`) finds intersecting, each pair once, in two tasks at once (both
  cores with TBB; issue 15: PMP's parallel route needs CGAL_LINKED_WITH_TBB, which the package does
  not set): the boxes are split at the median of their centres' x into a left half L and a right
  half R; one task tests L with L and L with R into `left`, the other R with R into `right`. Each
  task's output is in an order fixed by its boxes, whatever the schedule. A task whose output
  throws `Throw_at_output_exception` (PMP's early out) stops and says so in `stopped`.
*/
template <typename Box, typename Mesh, typename GT, typename Out>
void intersecting_box_pairs_in_two_tasks(const Mesh& tm, const GT& gt, const std::vector<Box>& boxes, Out left_out,
                                         Out right_out, bool (&stopped)[2])
{
  using Point = typename Mesh::Point;
  using Test = CGAL::Polygon_mesh_processing::internal::Strict_intersect_faces<
    Box, Mesh, typename Mesh::template Property_map<typename Mesh::Vertex_index, Point>, GT, Out>;
  std::vector<const Box*> left;
  left.reserve(boxes.size());
  for(const Box& b : boxes) left.push_back(&b);
  const auto half = left.begin() + std::ptrdiff_t(left.size() / 2);
  std::nth_element(left.begin(), half, left.end(), [](const Box* a, const Box* b) {
    const double ca = a->min_coord(0) + a->max_coord(0), cb = b->min_coord(0) + b->max_coord(0);
    return ca < cb || (ca == cb && a < b);
  });
  // Each task sorts its own pointers (the box intersection reorders its ranges).
  std::vector<const Box*> right(half, left.end()), right_copy(half, left.end());
  left.erase(half, left.end());
  const std::ptrdiff_t cutoff = 2000; // PMP's
  stopped[0] = stopped[1] = false;
  const auto until_stopped = [](bool& stop, const auto& test) {
    try { test(); }
    catch(const CGAL::internal::Throw_at_output_exception&) { stop = true; }
  };
  invoke_both(
    true,
    [&] {
      until_stopped(stopped[0], [&] {
        const Test test(tm, tm.points(), gt, left_out);
        CGAL::box_self_intersection_d<CGAL::Sequential_tag>(left.begin(), left.end(), test, cutoff);
        CGAL::box_intersection_d<CGAL::Sequential_tag>(left.begin(), left.end(), right_copy.begin(), right_copy.end(),
                                                       test, cutoff);
      });
    },
    [&] {
      until_stopped(stopped[1], [&] {
        const Test test(tm, tm.points(), gt, right_out);
        CGAL::box_self_intersection_d<CGAL::Sequential_tag>(right.begin(), right.end(), test, cutoff);
      });
    });
}

/// The boxes of the triangles of `tm` as PMP makes them (none for a degenerate triangle, which
/// `degenerate` gets instead, in face order).
template <typename Box, typename Point>
std::vector<Box> triangle_boxes(const CGAL::Surface_mesh<Point>& tm, std::vector<std::size_t>& degenerate)
{
  std::vector<Box> boxes;
  boxes.reserve(num_faces(tm));
  for(auto f : faces(tm))
  {
    const auto h = halfedge(f, tm);
    const Point &p = tm.point(target(h, tm)), &q = tm.point(target(next(h, tm), tm)), &r = tm.point(target(prev(h, tm), tm));
    if(CGAL::collinear(p, q, r)) degenerate.push_back(std::size_t(f));
    else boxes.push_back(Box(p.bbox() + q.bbox() + r.bbox(), f));
  }
  return boxes;
}

/// Below this many triangles one task is as fast as two: PMP's own calls run.
constexpr std::size_t two_task_self_intersection_size = 20000;

/*
  `PMP::does_self_intersect(tm)`, the same verdict (a degenerate triangle, or a pair of boxes whose
  triangles PMP's face-pair test finds intersecting), on both cores with TBB from
  `one_task_below` triangles (`intersecting_box_pairs_in_two_tasks()`).
*/
template <typename Point, typename GT>
bool does_self_intersect_in_two_tasks(const CGAL::Surface_mesh<Point>& tm, const GT& gt,
                                      std::size_t one_task_below = two_task_self_intersection_size)
{
  namespace PMP = CGAL::Polygon_mesh_processing;
#ifdef CGAL_TUBES_HAS_TBB
  if(num_faces(tm) >= one_task_below)
  {
    using face = typename boost::graph_traits<CGAL::Surface_mesh<Point>>::face_descriptor;
    using Box = CGAL::Box_intersection_d::Box_with_info_d<double, 3, face, CGAL::Box_intersection_d::ID_FROM_BOX_ADDRESS>;
    std::vector<std::size_t> degenerate;
    const std::vector<Box> boxes = triangle_boxes<Box>(tm, degenerate);
    if(!degenerate.empty()) return true;
    using Throwing = boost::function_output_iterator<CGAL::internal::Throw_at_output>;
    bool stopped[2];
    intersecting_box_pairs_in_two_tasks(tm, gt, boxes, Throwing(), Throwing(), stopped);
    return stopped[0] || stopped[1];
  }
#else
  (void)one_task_below;
#endif
  return PMP::does_self_intersect(tm, CGAL::parameters::geom_traits(gt));
}

/*
  The pairs `PMP::self_intersections(tm)` reports, the same set (degenerate triangles as (t, t)
  first, in face order, as PMP; the box pairs in another order, fixed), on both cores with TBB
  from `one_task_below` triangles.
*/
template <typename Point, typename GT>
void self_intersections_in_two_tasks(const CGAL::Surface_mesh<Point>& tm, const GT& gt, Triangle_pairs& pairs,
                                     std::size_t one_task_below = two_task_self_intersection_size)
{
  using face = typename boost::graph_traits<CGAL::Surface_mesh<Point>>::face_descriptor;
#ifdef CGAL_TUBES_HAS_TBB
  if(num_faces(tm) >= one_task_below)
  {
    using Box = CGAL::Box_intersection_d::Box_with_info_d<double, 3, face, CGAL::Box_intersection_d::ID_FROM_BOX_ADDRESS>;
    std::vector<std::size_t> degenerate;
    const std::vector<Box> boxes = triangle_boxes<Box>(tm, degenerate);
    for(std::size_t f : degenerate) pairs.emplace_back(f, f);
    struct Append // copy-assignable, as an output iterator's function must be
    {
      Triangle_pairs* pairs;
      void operator()(const std::pair<face, face>& fp) const { pairs->emplace_back(std::size_t(fp.first), std::size_t(fp.second)); }
    };
    using Out = boost::function_output_iterator<Append>;
    Triangle_pairs right;
    bool stopped[2];
    intersecting_box_pairs_in_two_tasks(tm, gt, boxes, Out(Append{&pairs}), Out(Append{&right}), stopped);
    pairs.insert(pairs.end(), right.begin(), right.end());
    return;
  }
#else
  (void)one_task_below;
#endif
  std::vector<std::pair<face, face>> found;
  CGAL::Polygon_mesh_processing::self_intersections(tm, std::back_inserter(found), CGAL::parameters::geom_traits(gt));
  for(const auto& fp : found) pairs.emplace_back(std::size_t(fp.first), std::size_t(fp.second));
}

/*
  Whether the triangle mesh `tm` (a fresh Surface_mesh: face indices are creation order)
  intersects itself, by `PMP::does_self_intersect`; when it does and `pairs` is not null, the
  intersecting triangle pairs by `PMP::self_intersections`, in the order it reports them (a
  degenerate triangle comes as (t, t)), at most `maximum_pairs` of them (0: all). The test runs on
  `Self_intersection_kernel` of `gt`: on `tm` itself with `gt` when its predicates are exact, else
  on a copy in `Epick`. Exceptions of PMP pass through.
*/
template <typename Point, typename GT>
bool triangle_mesh_self_intersects(const CGAL::Surface_mesh<Point>& tm, const GT& gt, Triangle_pairs* pairs = nullptr,
                                   std::size_t maximum_pairs = 0)
{
  namespace PMP = CGAL::Polygon_mesh_processing;
  using Mesh = CGAL::Surface_mesh<Point>;
  if constexpr(!has_exact_predicates<GT>::value)
  {
    using EK = typename Self_intersection_kernel<GT>::type;
    CGAL::Surface_mesh<typename EK::Point_3> copy;
    for(auto v : vertices(tm))
    {
      const Point& p = tm.point(v);
      copy.add_vertex(typename EK::Point_3(CGAL::to_double(p.x()), CGAL::to_double(p.y()), CGAL::to_double(p.z())));
    }
    for(auto f : faces(tm))
    {
      std::vector<typename CGAL::Surface_mesh<typename EK::Point_3>::Vertex_index> vs;
      for(auto v : CGAL::vertices_around_face(halfedge(f, tm), tm))
        vs.emplace_back(typename CGAL::Surface_mesh<typename EK::Point_3>::size_type(std::size_t(v)));
      copy.add_face(vs);
    }
    return triangle_mesh_self_intersects(copy, EK(), pairs, maximum_pairs);
  }
  else
  {
    if(pairs) pairs->clear();
    if(num_faces(tm) == 0 || !does_self_intersect_in_two_tasks(tm, gt)) return false;
    if(!pairs) return true;
    using face = typename boost::graph_traits<Mesh>::face_descriptor;
    std::vector<std::pair<face, face>> found;
    // The limit only when asked for: PMP takes another path when `maximum_number` is given.
    if(maximum_pairs > 0)
      PMP::self_intersections(tm, std::back_inserter(found),
                              CGAL::parameters::maximum_number(unsigned(maximum_pairs)).geom_traits(gt));
    else
      PMP::self_intersections(tm, std::back_inserter(found), CGAL::parameters::geom_traits(gt));
    for(const auto& fp : found) pairs->emplace_back(std::size_t(fp.first), std::size_t(fp.second));
    return true;
  }
}

/*
  The intersecting triangle pairs of `tm` (a fresh Surface_mesh, face indices in creation order)
  that involve a triangle `changed[t]` marks, appended to `pairs`, each once, by the face-pair test
  of `PMP::self_intersections()` itself (`Strict_intersect_faces`, on `gt` with exact predicates):
  the marked triangles' boxes against each other and against the unmarked ones' (CGAL's box
  intersection), and, like PMP, a degenerate marked triangle as (t, t) without a box. Together with
  the pairs among unmarked triangles, known from an earlier test of the same triangles, this is the
  set `PMP::self_intersections()` reports (in another order): what lets the refinement re-test only
  what moved (issue 15).
*/
template <typename Point, typename GT>
void self_intersections_involving(const CGAL::Surface_mesh<Point>& tm, const GT& gt, const std::vector<char>& changed,
                                  Triangle_pairs& pairs, bool parallel = false)
{
  static_assert(has_exact_predicates<GT>::value, "the face-pair test is only trustworthy with exact predicates");
  using Mesh = CGAL::Surface_mesh<Point>;
  using face = typename boost::graph_traits<Mesh>::face_descriptor;
  using Box = CGAL::Box_intersection_d::Box_with_info_d<double, 3, face, CGAL::Box_intersection_d::ID_FROM_BOX_ADDRESS>;
  std::vector<Box> marked, others;
  for(face f : faces(tm))
  {
    const auto h = halfedge(f, tm);
    const Point &p = tm.point(target(h, tm)), &q = tm.point(target(next(h, tm), tm)), &r = tm.point(target(prev(h, tm), tm));
    // As in PMP: a degenerate triangle is reported alone and gets no box.
    if(CGAL::collinear(p, q, r))
    {
      if(changed[std::size_t(f)]) pairs.emplace_back(std::size_t(f), std::size_t(f));
      continue;
    }
    (changed[std::size_t(f)] ? marked : others).push_back(Box(p.bbox() + q.bbox() + r.bbox(), f));
  }
  struct Append // copy-assignable, unlike a lambda, as an output iterator's function must be
  {
    Triangle_pairs* pairs;
    void operator()(const std::pair<face, face>& fp) const { pairs->emplace_back(std::size_t(fp.first), std::size_t(fp.second)); }
  };
  using Out = boost::function_output_iterator<Append>;
  using Test = CGAL::Polygon_mesh_processing::internal::Strict_intersect_faces<
    Box, Mesh, typename Mesh::template Property_map<typename Mesh::Vertex_index, Point>, GT, Out>;
  // Two tasks, each with its own box pointers (the box intersection sorts them) and output: the
  // marked boxes split into halves A and B, task 1 tests A with A, B and the others, task 2 B
  // with B and the others. Every pair is tested once, in one of them; the union is the same set
  // whatever the schedule.
  const std::size_t half = marked.size() / 2;
  Triangle_pairs second;
  const auto pointers = [](const std::vector<Box>& boxes, std::size_t b, std::size_t e, std::vector<const Box*>& out) {
    for(std::size_t i = b; i < e; ++i) out.push_back(&boxes[i]);
  };
  const std::ptrdiff_t cutoff = 2000; // PMP's
  const auto test_range = [&](std::size_t b, std::size_t e, bool with_later_marked, Triangle_pairs& found) {
    std::vector<const Box*> mp, op;
    pointers(marked, b, e, mp);
    if(with_later_marked) pointers(marked, e, marked.size(), op);
    pointers(others, 0, others.size(), op);
    const Test test(tm, tm.points(), gt, Out(Append{&found}));
    CGAL::box_self_intersection_d<CGAL::Sequential_tag>(mp.begin(), mp.end(), test, cutoff);
    if(!mp.empty() && !op.empty())
      CGAL::box_intersection_d<CGAL::Sequential_tag>(mp.begin(), mp.end(), op.begin(), op.end(), test, cutoff);
  };
  invoke_both(parallel, [&] { test_range(0, half, true, pairs); }, [&] { test_range(half, marked.size(), false, second); });
  pairs.insert(pairs.end(), second.begin(), second.end());
}

/*
  The self-intersections of a sequence of triangulations that differ in places (the rounds of the
  validity repair and its retries, issue 15: each round rebuilds the mesh, but only the links and
  junctions it changed move). Each triangulation is compared with the last one tested, triangle by
  triangle (the same three points, bit for bit, in the same cyclic order); only the triangles it
  does not share with it are tested, against all (`self_intersections_involving()`), and the pairs
  among shared triangles are the last test's. When no two vertices of either triangulation share a
  point, PMP's verdict on a pair (it tells shared vertices by their descriptors) depends on the six
  points alone, so the union is the set `PMP::self_intersections()` reports, in another order.
  Where points repeat, or there is no last test, the whole test runs.
*/
class Incremental_self_intersections
{
public:
  /// The intersecting pairs of `tm` (a fresh Surface_mesh; as `triangle_mesh_self_intersects()`
  /// with all pairs) into `pairs`; whether there are any. Exceptions of PMP pass through (and the
  /// next test is a whole one).
  template <typename Point, typename GT>
  bool run(const CGAL::Surface_mesh<Point>& tm, const GT& gt, Triangle_pairs& pairs)
  {
    static_assert(has_exact_predicates<GT>::value, "the face-pair test is only trustworthy with exact predicates");
    Snapshot now = snapshot(tm);
    const bool incremental = has_last_ && now.distinct;
    has_last_ = false;
    pairs.clear();
    if(incremental) test_changed(tm, gt, now, pairs);
    else whole_test(tm, gt, pairs);
    if(now.distinct)
    {
      last_ = std::move(now);
      last_pairs_ = pairs;
      has_last_ = true;
    }
    return !pairs.empty();
  }

private:
  /// `triangle_mesh_self_intersects()`'s pairs (the same set, on both cores), without its first,
  /// early-out pass (the repair does not read their order).
  template <typename Point, typename GT>
  static void whole_test(const CGAL::Surface_mesh<Point>& tm, const GT& gt, Triangle_pairs& pairs)
  {
    if(num_faces(tm) == 0) return;
    self_intersections_in_two_tasks(tm, gt, pairs);
  }

  using Point_bits = std::array<std::uint64_t, 3>;        // a point, bit for bit
  using Triangle = std::array<std::uint32_t, 3>;          // vertex indices, the least first
  /// What a later test compares with: the points sorted (with their vertices), the triangles
  /// sorted (with their faces). Sorted vectors, not hash tables: a few allocations per test.
  struct Snapshot
  {
    std::vector<std::pair<Point_bits, std::uint32_t>> points;
    std::vector<std::pair<Triangle, std::uint32_t>> triangles;
    bool distinct = true; // no two vertices at one point
  };

  template <typename Point>
  static Point_bits bits_of(const Point& p)
  {
    Point_bits b;
    const double c[3] = {CGAL::to_double(p.x()), CGAL::to_double(p.y()), CGAL::to_double(p.z())};
    for(int i = 0; i < 3; ++i) std::memcpy(&b[std::size_t(i)], &c[i], sizeof(double));
    return b;
  }

  // The same triangle from another first halfedge: rotated, the least vertex first.
  static Triangle canonical(Triangle t)
  {
    std::rotate(t.begin(), std::min_element(t.begin(), t.end()), t.end());
    return t;
  }

  template <typename Point>
  static Snapshot snapshot(const CGAL::Surface_mesh<Point>& tm)
  {
    Snapshot s;
    s.points.reserve(num_vertices(tm));
    for(auto v : vertices(tm)) s.points.emplace_back(bits_of(tm.point(v)), std::uint32_t(v));
    std::sort(s.points.begin(), s.points.end());
    for(std::size_t i = 1; i < s.points.size() && s.distinct; ++i)
      s.distinct = s.points[i].first != s.points[i - 1].first;
    s.triangles.reserve(num_faces(tm));
    for(auto f : faces(tm))
    {
      Triangle t{0, 0, 0};
      std::size_t i = 0;
      for(auto v : CGAL::vertices_around_face(halfedge(f, tm), tm))
        if(i < 3) t[i++] = std::uint32_t(v);
      s.triangles.emplace_back(canonical(t), std::uint32_t(f));
    }
    std::sort(s.triangles.begin(), s.triangles.end());
    return s;
  }

  /// Per vertex of `now`, the vertex of the last test at the same point (or `none`).
  std::vector<std::uint32_t> last_vertices(const Snapshot& now, std::size_t n) const
  {
    std::vector<std::uint32_t> of(n, none);
    auto it = last_.points.begin();
    for(const auto& p : now.points)
    {
      while(it != last_.points.end() && it->first < p.first) ++it;
      if(it != last_.points.end() && it->first == p.first) of[p.second] = it->second;
    }
    return of;
  }

  template <typename Point, typename GT>
  void test_changed(const CGAL::Surface_mesh<Point>& tm, const GT& gt, const Snapshot& now, Triangle_pairs& pairs) const
  {
    const std::vector<std::uint32_t> old_vertex = last_vertices(now, num_vertices(tm));
    std::vector<std::size_t> now_of_last(last_.triangles.size(), std::size_t(-1));
    std::vector<char> changed(num_faces(tm), 1);
    for(const auto& t : now.triangles)
    {
      Triangle o{old_vertex[t.first[0]], old_vertex[t.first[1]], old_vertex[t.first[2]]};
      if(o[0] == none || o[1] == none || o[2] == none) continue;
      o = canonical(o);
      const auto it = std::lower_bound(last_.triangles.begin(), last_.triangles.end(), std::make_pair(o, std::uint32_t(0)));
      if(it == last_.triangles.end() || it->first != o || now_of_last[it->second] != std::size_t(-1)) continue;
      now_of_last[it->second] = t.second;
      changed[t.second] = 0;
    }
    for(const auto& p : last_pairs_)
    {
      const std::size_t a = now_of_last[p.first], b = now_of_last[p.second];
      if(a != std::size_t(-1) && b != std::size_t(-1)) pairs.emplace_back(a, b);
    }
    self_intersections_involving(tm, gt, changed, pairs);
  }

  static constexpr std::uint32_t none = std::uint32_t(-1);
  Snapshot last_;
  Triangle_pairs last_pairs_;
  bool has_last_ = false;
};

/// The polygons of triangle pairs, each pair (smaller, larger), sorted, once each.
inline std::vector<std::pair<std::size_t, std::size_t>>
polygon_pairs(const Triangle_pairs& triangle_pairs, const std::vector<std::size_t>& triangle_to_polygon)
{
  std::vector<std::pair<std::size_t, std::size_t>> ids;
  for(const auto& p : triangle_pairs)
  {
    std::size_t a = triangle_to_polygon[p.first], b = triangle_to_polygon[p.second];
    if(b < a) std::swap(a, b);
    ids.emplace_back(a, b);
  }
  std::sort(ids.begin(), ids.end());
  ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
  return ids;
}

/// What `output_self_intersections()` finds.
struct Output_self_intersections
{
  bool triangulation_complete = false; ///< every k-gon gave k - 2 triangles
  bool intersects = false;             ///< the triangles that could be added intersect
  Triangle_pairs triangle_pairs;       ///< when asked for; indices of triangles of the output triangulation
  std::vector<std::size_t> triangle_to_polygon; ///< polygon index (in `faces(pm)` order) of each triangle

  /// What the refinement and the pipeline ask: a complete triangulation that does not intersect itself.
  bool free_of_intersections() const { return triangulation_complete && !intersects; }

  /// The polygons of the pairs, each pair (smaller, larger), sorted, once each.
  std::vector<std::pair<std::size_t, std::size_t>> polygon_pairs() const
  {
    return internal::polygon_pairs(triangle_pairs, triangle_to_polygon);
  }
};

/*
  Does the output triangulation of the polygon mesh `pm` (`triangulate_output()`: near the surface
  of `*deviation`, shape-only when it is null or omitted) intersect itself, and (when `list_pairs`)
  which triangle pairs, at most `maximum_pairs` (0: all). The triangulation is built in
  `Self_intersection_kernel_of_map<VPM>` points. The triangles are tested even when the
  triangulation is incomplete (only for an invalid polygon mesh), so callers that count an
  incomplete triangulation as intersecting look at `free_of_intersections()`. Exceptions of PMP
  pass through.
*/
template <typename PolygonMesh, typename VPM, typename Deviation = No_triangle_deviation>
Output_self_intersections output_self_intersections(const PolygonMesh& pm, const VPM& vpm, bool list_pairs,
                                                    std::size_t maximum_pairs = 0,
                                                    const Deviation* deviation = nullptr)
{
  using EK = Self_intersection_kernel_of_map<VPM>;
  Output_self_intersections r;
  CGAL::Surface_mesh<typename EK::Point_3> tm;
  r.triangulation_complete = triangulate_output(pm, vpm, tm, &r.triangle_to_polygon, deviation);
  r.intersects = triangle_mesh_self_intersects(tm, EK(), list_pairs ? &r.triangle_pairs : nullptr, maximum_pairs);
  return r;
}

} // namespace internal
} // namespace CGAL_tubes

#endif // CGAL_TUBES_INTERNAL_SELF_INTERSECTION_H
