// Copyright (c) 2026 CGAL_tubes developers.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_TUBES_IO_INTERNAL_POLYLINE_MERGING_H
#define CGAL_TUBES_IO_INTERNAL_POLYLINE_MERGING_H

// Turns the polylines of a VTK centerline file into one undirected graph in which every vessel
// segment appears once and junctions are vertices of degree >= 3, whatever the tool's layout:
// - VMTK: one polyline per inlet-to-outlet path; the paths repeat the shared trunk point for point;
// - SimVascular: one two-point cell per segment;
// - networks (MicrovesselChaste): separate polylines whose end points coincide;
// - paths that run along an earlier one with a slightly different sampling.
// The rule is documented on `Polyline_merge_options` and in read_VTK_centerlines.h.

#include <CGAL_tubes/Centerline_graph.h>
#include <CGAL_tubes/IO/internal/vtk_arrays.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <numeric>
#include <set>
#include <sstream>
#include <string>
#include <unordered_map>
#include <unordered_set>
#include <vector>

namespace CGAL_tubes {
namespace IO {

/*!
  \brief Sets how the VTK readers merge polylines that share or follow each other.

  1. Points closer than `merge_tolerance` are one point (a spatial hash grid, so linear time),
     with one exception that keeps the topology the file gives: the cells already join the points
     they share by index, and within one such connected set two points merge only along a cell
     edge (the edge is contracted: a tree stays a tree, however short and however many its edges
     are). Points of different sets merge by proximity alone (separate polylines whose end points
     or repeated trunks coincide), and so do points at identical coordinates (a point written
     twice, e.g. to close a loop), so that two branches of one tree passing within the tolerance
     of each other stay apart.
  2. Polylines are then added in file order. A point of a polyline that is not one of the points
     already placed is *near* the graph built from the earlier polylines when its distance to it is
     below `snap_fraction` times the smaller of its radius and the radius interpolated there.
     A run of consecutive points that are each shared or near, with at least `min_snapped_run`
     near ones, runs along the earlier graph: its points are dropped and the polyline is joined to
     the graph where the run begins and ends (splitting the earlier segment at the projection).
     Shorter runs are kept as they are, so that the first samples of a branch leaving its parent
     at a small angle, or one two-point cell, do not move the junction. A run is never snapped
     onto a segment of its own connected set (the file already says how they connect).

  Why 0.02 and 3: resampling a smooth centerline moves its points off the old chords by about
  s^2 k / 8 (s the spacing, k the curvature), below 0.01 r even for s = r/2 in a bend of radius 5r,
  while two VMTK paths that part at a bifurcation stay within 0.1 r of each other for several
  samples (8 in the VMTK aorta test case, 2 within 0.02 r): a larger fraction would move its
  junction downstream.
*/
struct Polyline_merge_options
{
  /// Points closer than this are one point; negative: 1e-6 times the bounding-box diagonal.
  double merge_tolerance = -1;
  /// A point within this fraction of the local radius of an earlier polyline runs along it; 0 disables.
  double snap_fraction = 0.02;
  /// The fewest near (not shared) points a run needs to be snapped.
  std::size_t min_snapped_run = 3;
};

namespace internal {

struct Grid_key_hash
{
  std::size_t operator()(const std::array<long long, 3>& k) const
  {
    std::uint64_t h = 1469598103934665603ull;
    for(long long v : k) h = (h ^ std::uint64_t(v)) * 1099511628211ull;
    return std::size_t(h);
  }
};

template <typename V>
using Grid = std::unordered_map<std::array<long long, 3>, std::vector<V>, Grid_key_hash>;

using Vec3 = std::array<double, 3>;

inline double dist2(const Vec3& a, const Vec3& b)
{
  const double x = a[0] - b[0], y = a[1] - b[1], z = a[2] - b[2];
  return x * x + y * y + z * z;
}

/// The parameter in [0,1] of the projection of `p` on segment [a,b].
inline double project(const Vec3& p, const Vec3& a, const Vec3& b)
{
  const Vec3 ab{b[0] - a[0], b[1] - a[1], b[2] - a[2]};
  const double l2 = ab[0] * ab[0] + ab[1] * ab[1] + ab[2] * ab[2];
  if(l2 == 0) return 0;
  const double t = ((p[0] - a[0]) * ab[0] + (p[1] - a[1]) * ab[1] + (p[2] - a[2]) * ab[2]) / l2;
  return std::clamp(t, 0.0, 1.0);
}

inline Vec3 lerp(const Vec3& a, const Vec3& b, double t)
{
  return {a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1]), a[2] + t * (b[2] - a[2])};
}

/// The incremental builder behind `merge_polylines` (one object per file).
class Polyline_merger
{
public:
  struct Vertex
  {
    Vec3 p;
    double r;
    long long point;  ///< first VTK point index, -1 for a vertex made by splitting
    long long line;   ///< first polyline using it; -1: made by splitting (always "earlier")
  };

  Polyline_merger(const Vtk_polylines& in, const Polyline_merge_options& o) : in_(in), opt_(o) {}

  void run(std::vector<std::string>& warnings)
  {
    weld();
    prepare_segment_grid();
    for(std::size_t l = 0; l < in_.lines.size(); ++l) add_line(l);
    report(warnings);
  }

  std::vector<Vertex> vertices;
  std::vector<std::array<std::size_t, 2>> edges;
  std::vector<char> edge_alive;
  std::vector<std::size_t> parent;  ///< dropped (snapped) vertices point to their replacement

  std::size_t find(std::size_t v)
  {
    while(parent[v] != v) { parent[v] = parent[parent[v]]; v = parent[v]; }
    return v;
  }

  double tolerance = 0;

private:
  static constexpr std::size_t npos = std::numeric_limits<std::size_t>::max();

  std::array<long long, 3> cell(const Vec3& p, double h) const
  {
    return {(long long)std::floor(p[0] / h), (long long)std::floor(p[1] / h), (long long)std::floor(p[2] / h)};
  }

  // The sets of points the cells join by shared indices, and each point's neighbours along them.
  void index_cell_connectivity()
  {
    const std::size_t n = in_.points.size();
    point_set_.resize(n);
    std::iota(point_set_.begin(), point_set_.end(), std::size_t(0));
    point_neighbours_.assign(n, {});
    auto find_set = [&](std::size_t v) {
      while(point_set_[v] != v) { point_set_[v] = point_set_[point_set_[v]]; v = point_set_[v]; }
      return v;
    };
    for(const auto& line : in_.lines)
      for(std::size_t i = 1; i < line.size(); ++i)
      {
        if(line[i - 1] == line[i]) continue;
        point_neighbours_[line[i - 1]].push_back(line[i]);
        point_neighbours_[line[i]].push_back(line[i - 1]);
        point_set_[find_set(line[i - 1])] = find_set(line[i]);
      }
    for(std::size_t v = 0; v < n; ++v) point_set_[v] = find_set(v);
  }

  // Whether point `p` may merge into vertex `v` (see Polyline_merge_options, rule 1): along a cell
  // edge, or when `v` holds no point of `p`'s connected set.
  bool weldable(std::size_t p, std::size_t v) const
  {
    for(std::size_t q : point_neighbours_[p])
      if(point_vertex_[q] == v) return true;
    const auto& sets = vertex_sets_[v];
    return std::find(sets.begin(), sets.end(), point_set_[p]) == sets.end();
  }

  void weld()
  {
    index_cell_connectivity();
    point_vertex_.assign(in_.points.size(), npos);
    Vec3 lo{1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300};
    for(const auto& line : in_.lines)
      for(std::size_t p : line)
        for(int k = 0; k < 3; ++k) lo[k] = std::min(lo[k], in_.points[p][k]), hi[k] = std::max(hi[k], in_.points[p][k]);
    const double diag = lo[0] <= hi[0] ? std::sqrt(dist2(lo, hi)) : 0;
    tolerance = opt_.merge_tolerance >= 0 ? opt_.merge_tolerance : 1e-6 * diag;
    // With a zero tolerance only identical points merge; any cell size works then.
    const double h = tolerance > 0 ? tolerance : (diag > 0 ? diag * 1e-6 : 1.0);
    const double t2 = tolerance * tolerance;
    Grid<std::size_t> grid;
    for(std::size_t l = 0; l < in_.lines.size(); ++l)
      for(std::size_t p : in_.lines[l])
      {
        if(point_vertex_[p] != npos) continue;
        const Vec3& q = in_.points[p];
        const auto c = cell(q, h);
        std::size_t best = npos;
        double best_d = std::numeric_limits<double>::infinity();
        for(long long dx = -1; dx <= 1; ++dx)
          for(long long dy = -1; dy <= 1; ++dy)
            for(long long dz = -1; dz <= 1; ++dz)
            {
              auto it = grid.find({c[0] + dx, c[1] + dy, c[2] + dz});
              if(it == grid.end()) continue;
              for(std::size_t v : it->second)
              {
                const double d = dist2(q, vertices[v].p);
                if(d <= t2 && d < best_d && (d == 0 || weldable(p, v))) best_d = d, best = v;
              }
            }
        if(best == npos)
        {
          best = add_vertex_(q, in_.radii[p], (long long)p, (long long)l);
          grid[c].push_back(best);
        }
        else
          vertices[best].r = std::max(vertices[best].r, in_.radii[p]);  // keep the larger, as merge_coincident_samples
        auto& sets = vertex_sets_[best];
        if(std::find(sets.begin(), sets.end(), point_set_[p]) == sets.end()) sets.push_back(point_set_[p]);
        point_vertex_[p] = best;
      }
    for(std::size_t p = 0; p < in_.points.size(); ++p) if(point_vertex_[p] == npos) ++unused_;
  }

  std::size_t add_vertex_(const Vec3& p, double r, long long point, long long line)
  {
    vertices.push_back({p, r, point, line});
    vertex_sets_.emplace_back();
    parent.push_back(parent.size());
    component_.push_back(component_.size());
    return vertices.size() - 1;
  }

  std::size_t component(std::size_t v)
  {
    while(component_[v] != v) { component_[v] = component_[component_[v]]; v = component_[v]; }
    return v;
  }

  static std::uint64_t edge_key(std::size_t a, std::size_t b)
  {
    if(a > b) std::swap(a, b);
    return (std::uint64_t(a) << 32) ^ std::uint64_t(b);
  }

  /// Adds edge {a,b} unless it is a loop or exists; returns whether it was added.
  bool add_edge_(std::size_t a, std::size_t b, std::size_t set)
  {
    if(a == b || !edge_keys_.insert(edge_key(a, b)).second) return false;
    edges.push_back({a, b});
    edge_set_.push_back(set);
    edge_alive.push_back(1);
    component_[component(a)] = component(b);
    return true;
  }

  void prepare_segment_grid()
  {
    double rmax = 0;
    std::vector<double> lengths;
    for(const auto& line : in_.lines)
      for(std::size_t i = 0; i < line.size(); ++i)
      {
        rmax = std::max(rmax, in_.radii[line[i]]);
        if(i > 0) lengths.push_back(std::sqrt(dist2(in_.points[line[i - 1]], in_.points[line[i]])));
      }
    reach_ = opt_.snap_fraction * rmax;
    snapping_ = reach_ > 0 && opt_.min_snapped_run > 0;
    if(!snapping_) return;
    double median = 0, longest = 0;
    if(!lengths.empty())
    {
      std::nth_element(lengths.begin(), lengths.begin() + std::ptrdiff_t(lengths.size() / 2), lengths.end());
      median = lengths[lengths.size() / 2];
      longest = *std::max_element(lengths.begin(), lengths.end());
    }
    // Cells no smaller than the search reach and the typical segment, and few per long segment.
    cell_ = std::max({2 * reach_, median, longest / 16, tolerance, 1e-300});
  }

  void index_edge(std::size_t e)
  {
    if(!snapping_) return;
    const Vec3& a = vertices[edges[e][0]].p;
    const Vec3& b = vertices[edges[e][1]].p;
    Vec3 lo, hi;
    for(int k = 0; k < 3; ++k) lo[k] = std::min(a[k], b[k]) - reach_, hi[k] = std::max(a[k], b[k]) + reach_;
    const auto c0 = cell(lo, cell_), c1 = cell(hi, cell_);
    for(long long x = c0[0]; x <= c1[0]; ++x)
      for(long long y = c0[1]; y <= c1[1]; ++y)
        for(long long z = c0[2]; z <= c1[2]; ++z) segment_grid_[{x, y, z}].push_back(e);
  }

  /// The nearest live indexed segment to `p`: edge, parameter, distance (edge npos if none in reach).
  std::size_t nearest_segment(const Vec3& p, double& t, double& d)
  {
    std::size_t best = npos;
    d = std::numeric_limits<double>::infinity();
    auto it = segment_grid_.find(cell(p, cell_));
    if(it == segment_grid_.end()) return best;
    for(std::size_t e : it->second)
    {
      if(!edge_alive[e]) continue;
      const Vec3& a = vertices[edges[e][0]].p;
      const Vec3& b = vertices[edges[e][1]].p;
      const double s = project(p, a, b);
      const double dd = std::sqrt(dist2(p, lerp(a, b, s)));
      if(dd < d) d = dd, t = s, best = e;
    }
    return best;
  }

  /// Whether the vertex at position `v` lies along the earlier graph (see Polyline_merge_options).
  bool near(std::size_t v)
  {
    if(!snapping_) return false;
    double t = 0, d = 0;
    const std::size_t e = nearest_segment(vertices[v].p, t, d);
    if(e == npos || edge_set_[e] == point_set_[std::size_t(vertices[v].point)]) return false;
    const double r = (1 - t) * vertices[edges[e][0]].r + t * vertices[edges[e][1]].r;
    return d < opt_.snap_fraction * std::min(r, vertices[v].r);
  }

  /// The vertex of the earlier graph where `p` attaches: a segment end, or a new vertex splitting it.
  std::size_t attach(const Vec3& p, bool split)
  {
    double t = 0, d = 0;
    const std::size_t e = nearest_segment(p, t, d);
    if(e == npos) return npos;
    const std::size_t a = edges[e][0], b = edges[e][1];
    const Vec3 q = lerp(vertices[a].p, vertices[b].p, t);
    const double tol2 = std::max(tolerance * tolerance, 0.0);
    if(!split) return t <= 0.5 ? a : b;
    if(dist2(q, vertices[a].p) <= tol2) return a;
    if(dist2(q, vertices[b].p) <= tol2) return b;
    const std::size_t m = add_vertex_(q, (1 - t) * vertices[a].r + t * vertices[b].r, -1, -1);
    vertex_sets_[m] = vertex_sets_[a];
    edge_alive[e] = 0;
    edge_keys_.erase(edge_key(a, b));
    if(add_edge_(a, m, edge_set_[e])) index_edge(edges.size() - 1);
    if(add_edge_(m, b, edge_set_[e])) index_edge(edges.size() - 1);
    ++splits_;
    return m;
  }

  void add_line(std::size_t l)
  {
    const auto& line = in_.lines[l];
    std::vector<std::size_t> seq;
    for(std::size_t p : line)
    {
      const std::size_t v = find(point_vertex_[p]);
      if(!seq.empty() && seq.back() == v) { ++zero_length_; continue; }
      seq.push_back(v);
    }
    const std::size_t first_edge = edges.size();
    enum Status { NEW, SHARED, NEAR };
    std::vector<Status> status(seq.size(), NEW);
    for(std::size_t i = 0; i < seq.size(); ++i)
    {
      const Vertex& v = vertices[seq[i]];
      if(v.line < (long long)l) status[i] = SHARED;
      else if(v.line == (long long)l && v.point >= 0 && near(seq[i])) status[i] = NEAR;
    }
    // Overlap statistics: runs that share an edge with the earlier graph or are snapped onto it
    // (a single shared point is a joint, not an overlap).
    bool overlapped = false;
    std::vector<std::size_t> items;  // the vertices to chain, with the snapped runs collapsed
    std::vector<char> bridge;        // items[k-1]..items[k] joins a snapped run's entry and exit
    for(std::size_t i = 0; i < seq.size();)
    {
      if(status[i] == NEW) { items.push_back(seq[i]); bridge.push_back(0); ++i; continue; }
      std::size_t j = i;
      std::size_t near_count = 0;
      while(j < seq.size() && status[j] != NEW) near_count += status[j] == NEAR, ++j;
      const bool snap = near_count > 0 && near_count >= opt_.min_snapped_run;
      const std::size_t len = j - i;
      bool shares_edge = false;
      for(std::size_t k = i; k + 1 < j && !shares_edge; ++k)
        shares_edge = status[k] == SHARED && status[k + 1] == SHARED && edge_keys_.count(edge_key(seq[k], seq[k + 1])) > 0;
      if(shares_edge || snap)
      {
        overlapped = true;
        overlap_points_ += snap ? len : len - near_count;  // unsnapped near points stay apart
        for(std::size_t k = i; k < j; ++k)
          if(status[k] == SHARED && vertices[seq[k]].line >= 0) overlapped_lines_.insert(std::size_t(vertices[seq[k]].line));
      }
      if(!snap)
      {
        for(std::size_t k = i; k < j; ++k) items.push_back(seq[k]), bridge.push_back(0);
        i = j;
        continue;
      }
      // Snap the run: inner near points go to the nearest end of their segment; the run's ends attach.
      const std::size_t entry = status[i] == SHARED ? seq[i] : attach(vertices[seq[i]].p, true);
      for(std::size_t k = i + 1; k + 1 < j; ++k)
        if(status[k] == NEAR) parent[seq[k]] = attach(vertices[seq[k]].p, false), ++snapped_;
      const std::size_t exit = status[j - 1] == SHARED ? seq[j - 1] : attach(vertices[seq[j - 1]].p, true);
      if(status[i] == NEAR) parent[seq[i]] = entry, ++snapped_;
      if(status[j - 1] == NEAR && j - 1 != i) parent[seq[j - 1]] = exit, ++snapped_;
      items.push_back(entry), bridge.push_back(0);
      items.push_back(exit), bridge.push_back(1);
      i = j;
    }
    if(snapped_ > snapped_before_) { ++snapped_lines_; snapped_before_ = snapped_; }
    for(std::size_t k = 1; k < items.size(); ++k)
    {
      const std::size_t a = find(items[k - 1]), b = find(items[k]);
      // A snapped run's entry and exit are already joined along the earlier graph, unless the run
      // crossed from one component to another: then the run itself is the missing link.
      if(bridge[k] && component(a) == component(b)) continue;
      add_edge_(a, b, line.empty() ? 0 : point_set_[line.front()]);
    }
    if(overlapped) { overlapping_lines_.insert(l); }
    for(std::size_t e = first_edge; e < edges.size(); ++e)
      if(edge_alive[e]) index_edge(e);
  }

  void report(std::vector<std::string>& warnings)
  {
    if(!overlapping_lines_.empty())
    {
      std::set<std::size_t> involved(overlapping_lines_.begin(), overlapping_lines_.end());
      involved.insert(overlapped_lines_.begin(), overlapped_lines_.end());
      std::ostringstream os;
      os << involved.size() << " polylines overlapping along " << overlap_points_ << " points were merged";
      if(snapped_ > 0)
        os << " (" << snapped_ << " points of " << snapped_lines_ << " polylines lay within " << opt_.snap_fraction
           << " x radius of earlier ones with a different sampling and were snapped onto them)";
      warnings.push_back(os.str());
    }
    if(zero_length_ > 0)
      warnings.push_back(std::to_string(zero_length_) + " zero-length segment" + (zero_length_ > 1 ? "s" : "") +
                         " (consecutive points closer than the merge tolerance) were merged");
    if(unused_ > 0)
      warnings.push_back(std::to_string(unused_) + " point" + (unused_ > 1 ? "s" : "") +
                         " not used by any line cell ignored");
  }

  const Vtk_polylines& in_;
  Polyline_merge_options opt_;
  std::vector<std::size_t> point_vertex_;
  std::vector<std::size_t> point_set_;                       ///< per point: its connected set in the file
  std::vector<std::vector<std::size_t>> point_neighbours_;   ///< per point: its neighbours along the cells
  std::vector<std::vector<std::size_t>> vertex_sets_;        ///< per vertex: the sets of its points
  std::vector<std::size_t> edge_set_;                        ///< per edge: the set of the cell that made it
  std::vector<std::size_t> component_;
  std::unordered_set<std::uint64_t> edge_keys_;
  Grid<std::size_t> segment_grid_;
  double reach_ = 0, cell_ = 1;
  bool snapping_ = false;
  std::size_t unused_ = 0, zero_length_ = 0, snapped_ = 0, snapped_before_ = 0, snapped_lines_ = 0, splits_ = 0,
              overlap_points_ = 0;
  std::set<std::size_t> overlapping_lines_, overlapped_lines_;
};

/*!
  Merges the polylines into a `Centerline_graph` (see `Polyline_merge_options`); each vertex keeps
  the first VTK point index that produced it as its `id`.
*/
template <typename K>
Centerline_graph<K> merge_polylines(const Vtk_polylines& in, const Polyline_merge_options& options,
                                    std::vector<std::string>& warnings)
{
  Polyline_merger m(in, options);
  m.run(warnings);
  std::vector<char> keep(m.vertices.size(), 0);
  for(std::size_t e = 0; e < m.edges.size(); ++e)
    if(m.edge_alive[e]) keep[m.edges[e][0]] = keep[m.edges[e][1]] = 1;
  for(std::size_t v = 0; v < m.vertices.size(); ++v)
    if(m.find(v) == v && m.vertices[v].line >= 0) keep[v] = 1;  // isolated one-point lines stay
  Centerline_graph<K> g;
  std::vector<std::size_t> index(m.vertices.size(), std::numeric_limits<std::size_t>::max());
  for(std::size_t v = 0; v < m.vertices.size(); ++v)
  {
    if(!keep[v] || m.find(v) != v) continue;
    Centerline_sample<K> s;
    const auto& p = m.vertices[v].p;
    s.point = typename K::Point_3(p[0], p[1], p[2]);
    s.radius = m.vertices[v].r;
    s.id = m.vertices[v].point;
    index[v] = add_vertex(s, g);
  }
  for(std::size_t e = 0; e < m.edges.size(); ++e)
    if(m.edge_alive[e]) add_edge(index[m.edges[e][0]], index[m.edges[e][1]], g);
  return g;
}

} // namespace internal
} // namespace IO
} // namespace CGAL_tubes

#endif // CGAL_TUBES_IO_INTERNAL_POLYLINE_MERGING_H
