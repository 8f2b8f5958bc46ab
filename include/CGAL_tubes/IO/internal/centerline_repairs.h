// Copyright (c) 2026 CGAL_tubes developers.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_TUBES_IO_INTERNAL_CENTERLINE_REPAIRS_H
#define CGAL_TUBES_IO_INTERNAL_CENTERLINE_REPAIRS_H

// Repairs every reader applies after parsing, so that the same input defect gets the same
// treatment and the same warning whatever the format.

#include <CGAL_tubes/Centerline_graph.h>
#include <CGAL_tubes/IO/Read_error.h>
#include <CGAL_tubes/IO/Read_options.h>
#include <CGAL_tubes/IO/internal/text_tokens.h>

#include <CGAL/number_utils.h>

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <numeric>
#include <sstream>
#include <string>
#include <vector>

namespace CGAL_tubes {
namespace IO {
namespace internal {

/// A user-facing name of a sample: its id in the file when it has one, else its position.
template <typename K>
std::string sample_name(const Centerline_graph<K>& g, std::size_t v)
{
  std::ostringstream os;
  if(g[v].id >= 0) os << "sample " << g[v].id;
  else os << "point " << v;
  return os.str();
}

/*!
  Replaces zero radii by `fraction` times the mean positive radius of the nearest samples
  (breadth-first along the graph through zero-radius samples, the first ring that has any),
  falling back to the smallest positive radius of the file for a component without one. A file
  with no positive radius at all is refused: it gives no tube size to infer one from.

  One breadth-first search from all positive samples at once, each zero sample summing the
  (sum, count) its neighbours of the previous ring carry: O(V + E), where one search per zero
  sample took quadratic time on a long run of zeros (a broken file; 10^5 zeros: minutes).
*/
template <typename K>
void replace_zero_radii(Centerline_input<K>& in, double fraction)
{
  auto& g = in.graph;
  const std::size_t n = num_vertices(g), unreached = std::numeric_limits<std::size_t>::max();
  double min_positive = std::numeric_limits<double>::infinity();
  std::vector<std::size_t> zeros, level(n, unreached), ring;
  std::vector<double> sum(n, 0), count(n, 0);
  for(std::size_t v = 0; v < n; ++v)
  {
    const double r = CGAL::to_double(g[v].radius);
    if(r > 0) { min_positive = std::min(min_positive, r); level[v] = 0; sum[v] = r; count[v] = 1; ring.push_back(v); }
    else zeros.push_back(v);
  }
  if(zeros.empty()) return;
  if(!std::isfinite(min_positive))
    throw Read_error(in.source, 0, "no sample has a positive radius (all " + std::to_string(n) +
                                     " are zero): the file gives no tube size");
  for(std::size_t d = 1; !ring.empty(); ++d)
  {
    std::vector<std::size_t> next;
    for(std::size_t v : ring)
      for(auto e : boost::make_iterator_range(out_edges(v, g)))
      {
        const std::size_t w = target(e, g);
        if(level[w] < d) continue;  // a positive sample or an earlier ring
        if(level[w] == unreached) { level[w] = d; next.push_back(w); }
        sum[w] += sum[v];
        count[w] += count[v];
      }
    ring.swap(next);
  }
  std::vector<double> replacement(zeros.size(), min_positive * fraction);
  for(std::size_t z = 0; z < zeros.size(); ++z)
    if(count[zeros[z]] > 0) replacement[z] = fraction * sum[zeros[z]] / count[zeros[z]];
  for(std::size_t z = 0; z < zeros.size(); ++z) g[zeros[z]].radius = replacement[z];
  std::ostringstream os;
  os << zeros.size() << " sample" << (zeros.size() > 1 ? "s" : "") << " with a zero radius (first: "
     << sample_name(g, zeros.front()) << "); replaced by " << fraction
     << " x the mean radius of the nearest samples";
  in.warnings.push_back(os.str());
}

/*!
  Merges samples joined by an edge that sit at the same position (zero-length segments): the
  merged sample keeps the larger radius and every edge of both. Roots follow the merge. With
  `strict`, refuses the file instead, naming both samples.
*/
template <typename K>
void merge_coincident_samples(Centerline_input<K>& in, bool strict)
{
  auto& g = in.graph;
  const std::size_t n = num_vertices(g);
  std::vector<std::size_t> rep(n);
  std::iota(rep.begin(), rep.end(), std::size_t(0));
  auto find = [&](std::size_t v) {
    while(rep[v] != v) { rep[v] = rep[rep[v]]; v = rep[v]; }
    return v;
  };
  std::size_t merged = 0;
  std::string first;
  for(auto e : boost::make_iterator_range(edges(g)))
  {
    const std::size_t a = source(e, g), b = target(e, g);
    if(a == b || g[a].point != g[b].point) continue;
    if(strict)
      throw Read_error(in.source, 0, sample_name(g, a) + " and " + sample_name(g, b) +
                                         " are consecutive samples at the same position");
    const std::size_t ra = find(a), rb = find(b);
    if(ra == rb) continue;
    if(first.empty()) first = sample_name(g, a) + " and " + sample_name(g, b);
    // Keep the smaller index: it is the one nearer the file's beginning, usually the parent.
    const std::size_t keep = std::min(ra, rb), drop = std::max(ra, rb);
    rep[drop] = keep;
    if(g[drop].radius > g[keep].radius) g[keep].radius = g[drop].radius;
    ++merged;
  }
  if(merged == 0) return;

  Centerline_graph<K> out;
  std::vector<std::size_t> index(n, std::numeric_limits<std::size_t>::max());
  for(std::size_t v = 0; v < n; ++v)
    if(find(v) == v) { index[v] = add_vertex(g[v], out); }
  for(auto e : boost::make_iterator_range(edges(g)))
  {
    const std::size_t a = index[find(source(e, g))], b = index[find(target(e, g))];
    if(a != b && !edge(a, b, out).second) add_edge(a, b, out);
  }
  for(std::size_t& r : in.roots) r = index[find(r)];
  std::sort(in.roots.begin(), in.roots.end());
  in.roots.erase(std::unique(in.roots.begin(), in.roots.end()), in.roots.end());
  g.swap(out);
  std::ostringstream os;
  os << merged << " zero-length segment" << (merged > 1 ? "s" : "") << " (first: " << first
     << "); their samples were merged";
  in.warnings.push_back(os.str());
}

/// Refuses an input with no sample, then applies the repairs every reader shares.
template <typename K>
void finish_centerline_input(Centerline_input<K>& in, const Read_options& options)
{
  if(num_vertices(in.graph) == 0) throw Read_error(in.source, 0, "no centerline sample in the file");
  if(num_vertices(in.graph) > options.max_samples) samples_over_limit(in.source, 0, options.max_samples);
  merge_coincident_samples(in, options.strict);
  replace_zero_radii(in, options.zero_radius_fraction);
}

} // namespace internal
} // namespace IO
} // namespace CGAL_tubes

#endif // CGAL_TUBES_IO_INTERNAL_CENTERLINE_REPAIRS_H
