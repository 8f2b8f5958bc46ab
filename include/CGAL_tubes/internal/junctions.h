// Copyright (c) 2026 CGAL_tubes developers.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_TUBES_INTERNAL_JUNCTIONS_H
#define CGAL_TUBES_INTERNAL_JUNCTIONS_H

// The hot-spot region of a furcation (paper 3.2 "Connection of branches", DESIGN 4.5) as a small
// closed junction polyhedron. On the sphere of directions around the node, each incident link owns
// a cap: the directions of its terminal cross-section ring. The convex hull of the cap rings and of
// padding directions elsewhere is a triangulation of the sphere in which every cap ring is a loop
// of hull edges (its points are coplanar: the cap is a plane section of the sphere); removing the
// triangles inside each cap leaves one hole per link, bounded by that link's own ring. Since every
// link owns a separate patch of the sphere, connections cannot cross each other, for any number of
// children (bi-, tri-, ..., 16-furcations and SWC somata alike).

#include <CGAL_tubes/internal/point_conversion.h>
#include <CGAL_tubes/internal/robust_kernel.h>
#include <CGAL_tubes/internal/vec3d.h>

#include <CGAL/Surface_mesh.h>
#include <CGAL/convex_hull_3.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <map>
#include <stdexcept>
#include <unordered_map>
#include <utility>
#include <vector>

namespace CGAL_tubes {
namespace internal {

/// One link's cap on the node's sphere of directions.
struct Junction_cap
{
  Vec3d axis{0, 0, 1};                 ///< unit direction of the cap centre
  double angle = 0;                    ///< angular radius
  std::vector<std::size_t> loop;       ///< primal vertices of the terminal ring, in ring order
  std::vector<Vec3d> ring;             ///< their 3D positions
};

/// Padding directions: a Fibonacci sphere, deterministic, with about `n` points.
inline std::vector<Vec3d> fibonacci_directions(std::size_t n)
{
  std::vector<Vec3d> out;
  const double golden = pi_d * (3 - std::sqrt(5.0));
  for(std::size_t i = 0; i < n; ++i)
  {
    const double z = 1 - (2 * double(i) + 1) / double(n);
    const double rho = std::sqrt(std::max(0., 1 - z * z));
    const double t = golden * double(i) + 0.5; // offset: avoid aligning with coordinate axes
    out.push_back({rho * std::cos(t), rho * std::sin(t), z});
  }
  return out;
}

/// The points of the junction's hull, as directions from the node centre: per point its primal
/// vertex and its cap (-1 for padding).
struct Junction_directions
{
  std::vector<Vec3d> dir;
  std::vector<std::size_t> id;
  std::vector<int> cap_of;

  void add(const Vec3d& d, std::size_t primal_vertex, int cap)
  {
    dir.push_back(d);
    id.push_back(primal_vertex);
    cap_of.push_back(cap);
  }
};

inline double angle_between(const Vec3d& a, const Vec3d& b)
{
  return std::acos(std::min(1., std::max(-1., dot3(a, b))));
}

/// New primal vertices at `centre + radius * d` for padding directions: appended to `pos`, their
/// ids to `padding`.
struct Junction_padding
{
  const Vec3d& centre;
  double radius;
  std::vector<Vec3d>& pos;
  std::vector<std::size_t>& padding;

  void add(Junction_directions& dirs, const Vec3d& d) const
  {
    padding.push_back(pos.size());
    pos.push_back(add3(centre, mul3(d, radius)));
    dirs.add(d, padding.back(), -1);
  }
};

// The angle of each ring point around its cap's axis. A ring that stands (almost) around the node
// centre, or is tiny, can give angles out of ring order or equal ones: then (and always with
// `even`) the ring's points are spread evenly around the circle in ring order, from the first
// one's angle, turning the way the ring turns. Returns whether the angles were not the ring's own.
inline bool cap_ring_angles(const Vec3d& centre, const Junction_cap& cap, const Vec3d& e1, const Vec3d& e2, bool even,
                            std::vector<double>& t)
{
  const std::size_t m = cap.loop.size();
  t.resize(m);
  for(std::size_t j = 0; j < m; ++j)
  {
    const Vec3d v = sub3(cap.ring[j], centre);
    t[j] = std::atan2(dot3(v, e2), dot3(v, e1));
  }
  double turn = 0;
  std::vector<double> step(m);
  for(std::size_t j = 0; j < m; ++j)
  {
    double d = t[(j + 1) % m] - t[j];
    while(d > pi_d) d -= 2 * pi_d;
    while(d <= -pi_d) d += 2 * pi_d;
    step[j] = d;
    turn += d;
  }
  const double sense = turn < 0 ? -1. : 1.;
  bool ordered = m >= 3 && std::abs(std::abs(turn) - 2 * pi_d) < 1e-6;
  for(std::size_t j = 0; j < m && ordered; ++j) ordered = sense * step[j] > 1e-9;
  if(ordered && !even) return false;
  for(std::size_t j = 1; j < m; ++j) t[j] = t[0] + sense * 2 * pi_d * double(j) / double(m);
  return !ordered;
}

// Cap ring directions are placed on their cap's circle at the angle their 3D point has around the
// cap axis, so the ring order is kept (see cap_ring_angles). Returns how many caps' circles had to
// be rebuilt.
inline std::size_t add_cap_ring_directions(Junction_directions& dirs, const Vec3d& centre,
                                           const std::vector<Junction_cap>& caps, bool even = false)
{
  std::size_t rebuilt = 0;
  std::vector<double> t;
  for(std::size_t c = 0; c < caps.size(); ++c)
  {
    const Junction_cap& cap = caps[c];
    const Vec3d e1 = any_orthogonal(cap.axis), e2 = cross3(cap.axis, e1);
    if(cap_ring_angles(centre, cap, e1, e2, even, t)) ++rebuilt;
    const double ca = std::cos(cap.angle), sa = std::sin(cap.angle);
    for(std::size_t j = 0; j < cap.loop.size(); ++j)
      dirs.add(add3(mul3(cap.axis, ca), add3(mul3(e1, sa * std::cos(t[j])), mul3(e2, sa * std::sin(t[j])))),
               cap.loop[j], int(c));
  }
  return rebuilt;
}

/*
  Graded collars: a thin branch's cap is far smaller than the padding spacing, and the faces
  joining its ring to the padding would be long slivers stretched along the branch's first
  segment. Up to three circles of directions around the cap, as many points as its ring, each
  about one ring edge wider (within half the gap to the nearest other cap), bridge the scales.
  One circle already removes most of the error on the furcation suite; three keep the junction
  trees of OpenCCO and VascuSynth free of self-intersections. Returns per cap the angular radius
  its collars reach (the cap's own without collars).
*/
inline std::vector<double> add_graded_collars(Junction_directions& dirs, const Junction_padding& padding,
                                              const std::vector<Junction_cap>& caps, double spacing)
{
  std::vector<double> outer(caps.size());
  for(std::size_t c = 0; c < caps.size(); ++c)
  {
    const Junction_cap& cap = caps[c];
    double limit = cap.angle + spacing;
    for(std::size_t o = 0; o < caps.size(); ++o)
      if(o != c) // half of the gap between the two caps
        limit = std::min(limit, cap.angle + 0.5 * (angle_between(cap.axis, caps[o].axis) - cap.angle - caps[o].angle));
    limit = std::min(limit, 0.5 * pi_d);
    const std::size_t m = cap.loop.size();
    const Vec3d e1 = any_orthogonal(cap.axis), e2 = cross3(cap.axis, e1);
    double a = cap.angle;
    outer[c] = a;
    // Only thin branches need it: a cap of about the padding's size meets the padding directly.
    const int circles = cap.angle < 0.5 * spacing ? 3 : 0;
    for(int k = 1; k <= circles; ++k)
    {
      const double step = std::max(2 * pi_d * std::sin(a) / double(m), 0.02);
      if(a + step > limit - 0.3 * step) break;
      a += step;
      outer[c] = a;
      for(std::size_t j = 0; j < m; ++j)
      {
        const double t = 2 * pi_d * (double(j) + 0.5 * double(k % 2)) / double(m);
        padding.add(dirs, add3(mul3(cap.axis, std::cos(a)),
                               add3(mul3(e1, std::sin(a) * std::cos(t)), mul3(e2, std::sin(a) * std::sin(t)))));
      }
    }
  }
  return outer;
}

// Padding: enough directions for edges of about `spacing` radians (hexagonal packing), away from
// the caps and their collars (`outer`).
inline void add_padding_directions(Junction_directions& dirs, const Junction_padding& padding,
                                   const std::vector<Junction_cap>& caps, const std::vector<double>& outer,
                                   double spacing)
{
  const std::size_t n_pad = std::max<std::size_t>(12, std::size_t(4 * pi_d / (0.866 * spacing * spacing)));
  for(const Vec3d& d : fibonacci_directions(n_pad))
  {
    bool free = true;
    for(std::size_t c = 0; c < caps.size(); ++c)
      if(angle_between(d, caps[c].axis) < outer[c] + 0.5 * spacing) { free = false; break; }
    if(free) padding.add(dirs, d);
  }
}

/*
  The convex hull of the directions, as triangles of indices into `dir`, each rotated to start at
  its smallest index and sorted: convex_hull_3 lists faces in an address-dependent order, and
  this makes the output (and every coordinate) the same on every run. The hull needs exact
  predicates (each cap ring is coplanar by construction): it runs on `Robust_kernel<Kernel>`, the
  user's kernel when it has them (robust_kernel.h). Empty when a direction is not a hull vertex.
*/
template <typename Kernel>
std::vector<std::array<std::size_t, 3>> hull_of_directions(const std::vector<Vec3d>& dir)
{
  using P = typename Robust_kernel<Kernel>::Point_3;
  std::vector<P> pts;
  std::map<std::array<double, 3>, std::size_t> index_of;
  for(std::size_t i = 0; i < dir.size(); ++i)
  {
    pts.push_back(to_point<P>(dir[i]));
    index_of[dir[i]] = i;
  }
  CGAL::Surface_mesh<P> hull;
  CGAL::convex_hull_3(pts.begin(), pts.end(), hull);
  if(num_vertices(hull) != pts.size()) return {};
  std::vector<std::size_t> hull_to_input(num_vertices(hull));
  for(auto v : vertices(hull)) hull_to_input[std::size_t(v)] = index_of.at(to_array(hull.point(v)));
  std::vector<std::array<std::size_t, 3>> hull_tris;
  for(auto f : faces(hull))
  {
    std::array<std::size_t, 3> t;
    int k = 0;
    for(auto v : vertices_around_face(halfedge(f, hull), hull)) t[k++] = hull_to_input[std::size_t(v)];
    while(t[0] > t[1] || t[0] > t[2]) t = {t[1], t[2], t[0]};
    hull_tris.push_back(t);
  }
  std::sort(hull_tris.begin(), hull_tris.end());
  return hull_tris;
}

/*
  Hulls of junction directions already computed, by the directions themselves (compared exactly):
  the validity repair builds the whole mesh again each round (and again without crease snapping),
  and most of its junctions are the same each time; their hull, with exact predicates, was a fifth
  of a round (issue 15). The hull is a function of the directions alone (`hull_of_directions`
  sorts its output), so a hit gives the very triangles a new hull would. Lives as long as its
  owner (the pipeline's stage 1), which clears it.
*/
class Junction_hull_memo
{
public:
  using Hull = std::vector<std::array<std::size_t, 3>>;

  /// At most `capacity` directions are kept in all (about 50 bytes each with their triangles);
  /// past that, hulls are computed and not kept.
  explicit Junction_hull_memo(std::size_t capacity = std::size_t(1) << 21) : capacity_(capacity) {}

  bool find(const std::vector<Vec3d>& dir, Hull& hull) const
  {
    const auto it = hulls_.find(dir);
    if(it == hulls_.end()) return false;
    hull.clear();
    for(const auto& t : it->second) hull.push_back({t[0], t[1], t[2]});
    return true;
  }
  void insert(const std::vector<Vec3d>& dir, const Hull& hull)
  {
    if(stored_ + dir.size() > capacity_ || dir.size() > std::size_t(UINT32_MAX)) return;
    std::vector<std::array<std::uint32_t, 3>> compact;
    compact.reserve(hull.size());
    for(const auto& t : hull) compact.push_back({std::uint32_t(t[0]), std::uint32_t(t[1]), std::uint32_t(t[2])});
    if(hulls_.emplace(dir, std::move(compact)).second) stored_ += dir.size();
  }
  void clear()
  {
    hulls_ = decltype(hulls_)();
    stored_ = 0;
  }

private:
  // std::hash<double> gives 0.0 and -0.0 the same hash, as operator== finds them equal.
  struct Hash
  {
    std::size_t operator()(const std::vector<Vec3d>& dir) const
    {
      std::size_t h = dir.size();
      for(const Vec3d& d : dir)
        for(double c : d) h ^= std::hash<double>()(c) + 0x9e3779b9u + (h << 6) + (h >> 2);
      return h;
    }
  };
  std::unordered_map<std::vector<Vec3d>, std::vector<std::array<std::uint32_t, 3>>, Hash> hulls_;
  std::size_t capacity_, stored_ = 0;
};

/// `hull_of_directions`, from `memo` when it has these directions (null: no memo).
template <typename Kernel>
std::vector<std::array<std::size_t, 3>> memoized_hull_of_directions(const std::vector<Vec3d>& dir, Junction_hull_memo* memo)
{
  if(!memo) return hull_of_directions<Kernel>(dir);
  std::vector<std::array<std::size_t, 3>> hull;
  if(memo->find(dir, hull)) return hull;
  hull = hull_of_directions<Kernel>(dir);
  memo->insert(dir, hull);
  return hull;
}

// One construction of the junction triangulation (see build_junction); `safe`: without collars,
// caps halved, rings spread evenly. False, with `pos` and `padding` as they were, when a direction
// is not a hull vertex; else the number of caps whose circle was rebuilt, in `rebuilt`.
template <typename Kernel>
bool try_build_junction(const Vec3d& centre, double radius, double spacing, std::vector<Junction_cap> caps, bool safe,
                        std::vector<Vec3d>& pos, std::vector<std::size_t>& padding,
                        std::vector<std::array<std::size_t, 3>>& tris, std::vector<Vec3d>& dirs, std::size_t& rebuilt,
                        Junction_hull_memo* memo = nullptr)
{
  const std::size_t first_padding = padding.size(), first_pos = pos.size();
  Junction_directions d;
  const Junction_padding pad{centre, radius, pos, padding};
  if(safe)
    for(Junction_cap& c : caps) c.angle *= 0.5;
  rebuilt = add_cap_ring_directions(d, centre, caps, safe);
  std::vector<double> outer(caps.size());
  if(!safe) outer = add_graded_collars(d, pad, caps, spacing);
  else for(std::size_t c = 0; c < caps.size(); ++c) outer[c] = caps[c].angle;
  add_padding_directions(d, pad, caps, outer, spacing);
  if(d.dir.size() < 4) throw std::runtime_error("junction with fewer than four directions");
  const std::vector<std::array<std::size_t, 3>> hull = memoized_hull_of_directions<Kernel>(d.dir, memo);
  if(hull.empty())
  {
    pos.resize(first_pos);
    padding.resize(first_padding);
    return false;
  }
  for(const auto& t : hull)
  {
    // A triangle with its three corners on one cap ring lies in the cap's plane: it is the cap.
    if(d.cap_of[t[0]] >= 0 && d.cap_of[t[0]] == d.cap_of[t[1]] && d.cap_of[t[0]] == d.cap_of[t[2]]) continue;
    tris.push_back({d.id[t[0]], d.id[t[1]], d.id[t[2]]});
    const Vec3d sum = add3(add3(d.dir[t[0]], d.dir[t[1]]), d.dir[t[2]]);
    dirs.push_back(mul3(sum, 1. / norm3(sum)));
  }
  return true;
}

/*!
  Builds the junction triangulation: the hull of the cap ring directions, their collars and
  padding directions elsewhere, without the triangles inside the caps. Padding directions are
  appended to `pos` (at `centre + radius * direction`) as new primal vertices, their ids returned
  in `padding`. Triangles go to `tris` with, for each, the unit direction of its centre in `dirs`.
  Returns how many caps' circles of directions were rebuilt (see cap_ring_angles). When a
  direction is still not a hull vertex (caps so close that collar or padding directions fall
  between them), the junction is built again without collars, the caps halved on the sphere of
  directions and their rings spread evenly: fewer, well separated directions, in convex position
  (the placement, by rays onto the real pieces, keeps the geometry); every cap then counts as
  rebuilt. Throws std::runtime_error only if that fails too. `memo` (if not null) gives the hulls of
  directions met before.
*/
template <typename Kernel>
std::size_t build_junction(const Vec3d& centre, double radius, double spacing, const std::vector<Junction_cap>& caps,
                           std::vector<Vec3d>& pos, std::vector<std::size_t>& padding,
                           std::vector<std::array<std::size_t, 3>>& tris, std::vector<Vec3d>& dirs,
                           Junction_hull_memo* memo = nullptr)
{
  std::size_t rebuilt = 0;
  for(const bool safe : {false, true})
    if(try_build_junction<Kernel>(centre, radius, spacing, caps, safe, pos, padding, tris, dirs, rebuilt, memo))
      return safe ? caps.size() : rebuilt;
  throw std::runtime_error("junction directions not in convex position (caps overlap)");
}

} // namespace internal
} // namespace CGAL_tubes

#endif // CGAL_TUBES_INTERNAL_JUNCTIONS_H
