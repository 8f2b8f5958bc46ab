// Copyright (c) 2026 CGAL_tubes developers.
// SPDX-License-Identifier: GPL-3.0-or-later
// Inputs of the benchmark programs that test/fixtures.h does not have: random Murray trees of any
// size (10^2 to 10^6 branches; fixtures::random_tree tests every new branch against every earlier
// one, which is quadratic) and the furcation cases of the parameter sweep. Deterministic for a seed
// (std::mt19937 mapped by hand, as fixtures.h does).
#ifndef CGAL_TUBES_BENCHMARK_BENCH_TREES_H
#define CGAL_TUBES_BENCHMARK_BENCH_TREES_H

#include "fixtures.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <string>
#include <unordered_map>
#include <vector>

namespace bench {

using fixtures::detail::V3;

/// A straight tube segment with its radius (the larger of its ends).
struct Tube_segment
{
  V3 a, b;
  double r;
};

/*
  Segments in a hash grid of several levels (cell size doubling per level, each segment in the level
  whose cells are at least its padded box), so that a branch is tested against its neighbours only:
  the generator stays linear in the number of branches whatever the spread of radii.
*/
class Segment_grid
{
public:
  explicit Segment_grid(double finest_cell) : h0_(finest_cell) {}

  void insert(const Tube_segment& s, std::size_t owner)
  {
    const Box b = box(s, 1.05 * s.r);
    const int level = level_of(b);
    const std::size_t id = segments_.size();
    segments_.push_back(s);
    owners_.push_back(owner);
    if(level >= int(levels_.size())) levels_.resize(std::size_t(level) + 1);
    levels_[std::size_t(level)].count += 1;
    for_cells(b, level, [&](std::uint64_t key) { levels_[std::size_t(level)].cells[key].push_back(id); });
  }

  /// True when `s` comes within 1.05 (r_s + r_o) of a stored segment whose owner is not `skip_a`/`skip_b`.
  bool near(const Tube_segment& s, std::size_t skip_a, std::size_t skip_b) const
  {
    const Box q = box(s, 1.05 * s.r);
    for(std::size_t level = 0; level < levels_.size(); ++level)
    {
      const Level& L = levels_[level];
      if(L.count == 0) continue;
      bool hit = false;
      auto test = [&](std::size_t id) {
        if(hit || owners_[id] == skip_a || owners_[id] == skip_b) return;
        const Tube_segment& o = segments_[id];
        if(fixtures::detail::segment_distance(s.a, s.b, o.a, o.b) < 1.05 * (s.r + o.r)) hit = true;
      };
      const double h = h0_ * std::ldexp(1.0, int(level));
      double cells = 1;
      for(int k = 0; k < 3; ++k) cells *= std::floor(q.hi[k] / h) - std::floor(q.lo[k] / h) + 1;
      if(cells > double(L.count))
      {
        for(const auto& c : L.cells)
          for(std::size_t id : c.second) test(id);
      }
      else
        for_cells(q, int(level), [&](std::uint64_t key) {
          const auto it = L.cells.find(key);
          if(it != L.cells.end())
            for(std::size_t id : it->second) test(id);
        });
      if(hit) return true;
    }
    return false;
  }

private:
  struct Box { double lo[3], hi[3]; };
  struct Level
  {
    std::size_t count = 0;
    std::unordered_map<std::uint64_t, std::vector<std::size_t>> cells;
  };

  static Box box(const Tube_segment& s, double pad)
  {
    Box b;
    const double a[3] = {s.a.x, s.a.y, s.a.z}, c[3] = {s.b.x, s.b.y, s.b.z};
    for(int k = 0; k < 3; ++k)
    {
      b.lo[k] = std::min(a[k], c[k]) - pad;
      b.hi[k] = std::max(a[k], c[k]) + pad;
    }
    return b;
  }
  int level_of(const Box& b) const
  {
    const double size = std::max({b.hi[0] - b.lo[0], b.hi[1] - b.lo[1], b.hi[2] - b.lo[2]});
    return std::max(0, int(std::ceil(std::log2(std::max(size / h0_, 1.0)))));
  }
  template <typename F>
  void for_cells(const Box& b, int level, F&& f) const
  {
    const double h = h0_ * std::ldexp(1.0, level);
    long lo[3], hi[3];
    for(int k = 0; k < 3; ++k)
    {
      lo[k] = long(std::floor(b.lo[k] / h));
      hi[k] = long(std::floor(b.hi[k] / h));
    }
    for(long i = lo[0]; i <= hi[0]; ++i)
      for(long j = lo[1]; j <= hi[1]; ++j)
        for(long k = lo[2]; k <= hi[2]; ++k)
          f((std::uint64_t(i & 0x1fffff) << 42) | (std::uint64_t(j & 0x1fffff) << 21) | std::uint64_t(k & 0x1fffff));
  }

  double h0_;
  std::vector<Tube_segment> segments_;
  std::vector<std::size_t> owners_;
  std::vector<Level> levels_;
};

/*
  A random tree of exactly `branches` branches (fewer only when no more fit: the generator says so
  through the fixture's expected link count) with Murray's-law radii, grown breadth first like
  fixtures::random_tree (bifurcations, 20 % trifurcations, children 25 to 70 degrees off their
  parent, siblings at least 45 degrees apart, branches 4 to 8 of their radii long, no branch within
  1.05 (r1 + r2) of a non-adjacent one), with `samples` centerline samples in all: each branch gets
  the same number of intervals, give or take one (the paper's DS2: 693 branches, 2680 samples).
*/
template <typename K = CGAL::Exact_predicates_inexact_constructions_kernel>
fixtures::Fixture<K> murray_tree(std::size_t branches, std::size_t samples, unsigned seed)
{
  using namespace fixtures::detail;
  using fixtures::detail::pi; // not a `pi` of the file that includes this one (the tests' unity builds)
  std::mt19937 g(seed);
  Builder<K> b("murray_" + std::to_string(branches) + "_" + std::to_string(seed));
  const std::size_t intervals = std::max<std::size_t>(samples, branches + 1) - 1;
  auto intervals_of = [&](std::size_t link) { return intervals / branches + (link < intervals % branches ? 1 : 0); };
  struct Todo { std::size_t vertex; V3 at, dir; double r; std::size_t link; };
  Segment_grid grid(0.01);
  const double R0 = 1.0, L0 = R0 * (4.0 + 4.0 * uniform(g));
  const std::size_t root = b.root(V3{0, 0, 0}, R0);
  const std::size_t first = b.straight(root, V3{0, 0, L0}, R0, intervals_of(0));
  grid.insert(Tube_segment{V3{0, 0, 0}, V3{0, 0, L0}, R0}, 0);
  std::vector<Todo> queue{Todo{first, V3{0, 0, L0}, V3{0, 0, 1}, R0, 0}};
  std::size_t links = 1;
  std::vector<std::size_t> orders;
  for(std::size_t qi = 0; qi < queue.size() && links < branches; ++qi)
  {
    const Todo t = queue[qi];
    const std::size_t k = std::min<std::size_t>(uniform(g) < 0.2 ? 3 : 2, branches - links);
    if(k < 2) break;
    std::vector<double> w(k);
    double sum = 0;
    for(double& x : w) { x = 0.3 + uniform(g); sum += x; }
    std::vector<Tube_segment> kids;
    const double az0 = 2 * pi * uniform(g);
    for(std::size_t c = 0; c < k; ++c)
    {
      const double r = t.r * std::cbrt(w[c] / sum);
      for(int attempt = 0; attempt < 30; ++attempt)
      {
        const double polar = deg(25.0 + 45.0 * uniform(g));
        const double az = az0 + 2 * pi * double(c) / double(k) + deg(40.0) * (uniform(g) - 0.5);
        const V3 d = unit(direction_around(t.dir, polar, az));
        const Tube_segment s{t.at, t.at + (r * (4.0 + 4.0 * uniform(g))) * d, r};
        bool ok = !grid.near(s, t.link, std::size_t(-1));
        for(const Tube_segment& o : kids)
          ok = ok && std::acos(std::clamp(dot(unit(o.b - o.a), d), -1.0, 1.0)) >= deg(45.0);
        if(ok) { kids.push_back(s); break; }
      }
      if(kids.size() != c + 1) break;
    }
    if(kids.size() != k) continue; // this node stays a leaf
    for(const Tube_segment& s : kids)
    {
      const std::size_t end = b.straight(t.vertex, s.b, s.r, intervals_of(links));
      grid.insert(s, links);
      queue.push_back(Todo{end, s.b, unit(s.b - s.a), s.r, links});
      ++links;
    }
    orders.push_back(k);
  }
  return b.done(1, links, orders);
}

/// Parameters of one furcation case (the sweep's four dimensions).
struct Furcation_case
{
  std::size_t order = 2;      ///< children per furcation
  double angle_deg = 45;      ///< each child's angle from its parent's direction
  double ratio = 0.7;         ///< child radius / parent radius
  double distance = 2;        ///< between the two furcations, in parent radii
};

/*
  A trunk of radius 1 (6 long) whose end furcates into `order` children at `angle_deg` from the
  trunk, evenly spread in azimuth, of radius `ratio`; the first child is `distance` long and
  furcates again the same way (children of radius ratio^2, around its own direction), the others
  are 6 of their radii plus the length at which they clear their siblings. Samples half a radius
  apart (at least one interval per branch). The case can overlap itself (non-adjacent tubes that
  meet): `overlapping_input` says whether it does, so the sweep can tell failures on valid input
  from input that no tube mesh can represent without a union.
*/
template <typename K = CGAL::Exact_predicates_inexact_constructions_kernel>
fixtures::Fixture<K> furcation_case(const Furcation_case& c, bool* overlapping_input = nullptr)
{
  using namespace fixtures::detail;
  using fixtures::detail::pi; // not a `pi` of the file that includes this one (the tests' unity builds)
  Builder<K> b("furcation_case");
  const double R = 1.0;
  const std::size_t node = b.straight(b.root(V3{0, 0, -6}, R), V3{0, 0, 0}, R);
  struct Link { V3 a, b; double r; int parent; }; // parent: index of the link it starts from, -1 trunk
  std::vector<Link> all{Link{V3{0, 0, -6}, V3{0, 0, 0}, R, -2}};
  auto fan = [&](std::size_t at, V3 p, V3 axis, double r, int parent_link, bool first_is_short) {
    const double sep = c.order > 1 ? 2 * std::asin(std::min(1.0, std::sin(deg(c.angle_deg)) * std::sin(pi / double(c.order)))) : pi;
    const double clear = r / std::max(std::sin(std::max(sep, deg(1.0)) / 2), 1e-3);
    std::size_t first_end = at;
    V3 first_dir = axis;
    for(std::size_t i = 0; i < c.order; ++i)
    {
      const V3 d = unit(direction_around(axis, deg(c.angle_deg), 2 * pi * double(i) / double(c.order)));
      const double len = (i == 0 && first_is_short) ? c.distance * (r / c.ratio) : std::min(6 * r + clear, 60.0 * r);
      const std::size_t intervals = std::max<std::size_t>(1, std::size_t(std::lround(len / (0.5 * r))));
      const std::size_t end = b.straight(at, p + len * d, r, intervals);
      all.push_back(Link{p, p + len * d, r, parent_link});
      if(i == 0) { first_end = end; first_dir = d; }
    }
    return std::make_pair(first_end, first_dir);
  };
  const auto [second, dir] = fan(node, V3{0, 0, 0}, V3{0, 0, 1}, c.ratio * R, 0, true);
  const std::size_t first_child = 1;
  fan(second, b.position(second), dir, c.ratio * c.ratio * R, int(first_child), false);
  if(overlapping_input)
  {
    // Links are adjacent when they share a node: same parent (siblings), or one is the other's parent.
    auto node_of_start = [&](std::size_t i) { return all[i].parent; };
    *overlapping_input = false;
    for(std::size_t i = 0; i < all.size(); ++i)
      for(std::size_t j = i + 1; j < all.size(); ++j)
      {
        const bool adjacent = node_of_start(i) == node_of_start(j) || node_of_start(j) == int(i) ||
                              node_of_start(i) == int(j) || (i == 0 && node_of_start(j) == 0);
        const bool siblings = node_of_start(i) == node_of_start(j);
        if(adjacent && !siblings) continue;
        // Siblings meet at their node by construction; they overlap when their far halves still meet.
        const V3 ai = siblings ? 0.5 * (all[i].a + all[i].b) : all[i].a;
        const V3 aj = siblings ? 0.5 * (all[j].a + all[j].b) : all[j].a;
        if(segment_distance(ai, all[i].b, aj, all[j].b) < all[i].r + all[j].r) *overlapping_input = true;
      }
  }
  return b.done(1, 1 + 2 * c.order, {c.order, c.order});
}

/// `n` cases spread over the four ranges by Latin hypercube sampling (ratio and distance log-uniform).
inline std::vector<Furcation_case> furcation_cases(std::size_t n, unsigned seed)
{
  std::mt19937 g(seed);
  auto u = [&]() { return fixtures::detail::uniform(g); };
  std::vector<std::vector<double>> strata(4);
  for(auto& s : strata)
  {
    for(std::size_t i = 0; i < n; ++i) s.push_back((double(i) + u()) / double(n));
    for(std::size_t i = n; i > 1; --i) std::swap(s[i - 1], s[std::size_t(u() * double(i))]);
  }
  std::vector<Furcation_case> out;
  for(std::size_t i = 0; i < n; ++i)
  {
    Furcation_case c;
    c.order = std::min<std::size_t>(16, 2 + std::size_t(strata[0][i] * 15.0));
    c.angle_deg = 5.0 + 170.0 * strata[1][i];
    c.ratio = 0.05 * std::pow(1.0 / 0.05, strata[2][i]);
    c.distance = 0.2 * std::pow(5.0 / 0.2, strata[3][i]);
    out.push_back(c);
  }
  return out;
}

} // namespace bench

#endif // CGAL_TUBES_BENCHMARK_BENCH_TREES_H
