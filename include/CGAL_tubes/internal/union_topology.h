// Copyright (c) 2026 CGAL_tubes developers.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_TUBES_INTERNAL_UNION_TOPOLOGY_H
#define CGAL_TUBES_INTERNAL_UNION_TOPOLOGY_H

// The topology of the ideal surface (DESIGN section 7: the union of the round cones of every link)
// computed from the input alone, so that the genus of a union of overlapping tubes
// (internal/tube_union.h) can be checked instead of merely reported (issue 13).
//
// A round cone is exactly the union of the balls whose centre and radius are interpolated linearly
// between its two end balls (internal/round_cone.h). A chain of such balls, a small fraction of the
// local radius apart, is therefore a union of balls inside the cone that misses only thin dents
// between consecutive balls. The union of finitely many balls is homotopy-equivalent to its weighted
// alpha complex at alpha = 0 (Edelsbrunner, "The union of balls and its dual shape", 1995), a
// subcomplex of the regular triangulation whose simplices CGAL's `Fixed_alpha_shape_3` classifies
// with exact predicates. Its counts give the Betti numbers of each component, hence the genus of its
// outer boundary surface (the surface a union outputs: enclosed cavities are removed).

#include <CGAL_tubes/internal/parallel_for.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Hidden_point_memory_policy.h>
#include <CGAL/Regular_triangulation_3.h>
#include <CGAL/Regular_triangulation_cell_base_3.h>
#include <CGAL/Regular_triangulation_vertex_base_3.h>
#include <CGAL/Triangulation_cell_base_with_info_3.h>
#include <CGAL/Triangulation_vertex_base_with_info_3.h>
#include <CGAL/number_utils.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <iterator>
#include <numeric>
#include <random>
#include <string>
#include <utility>
#include <vector>

namespace CGAL_tubes {
namespace internal {

/// A ball of the union: centre and radius.
struct Union_ball
{
  std::array<double, 3> centre;
  double radius;
};

/*
  Balls whose union is the round cone between (a, ra) and (b, rb) up to dents between consecutive
  balls: centres and radii interpolated linearly, consecutive centres at most `spacing` times the
  smaller end radius apart (at most `max_balls` of them). Balls h apart of radius r leave dents
  of depth r - sqrt(r^2 - h^2 / 4) ~ h^2 / (8 r): 0.005 r for h = 0.2 r. When one end ball holds
  the other, the cone is that ball. A zero end radius uses 5% of the larger one as the scale.
*/
inline void append_cone_balls(const std::array<double, 3>& a, double ra, const std::array<double, 3>& b, double rb,
                              double spacing, std::size_t max_balls, std::vector<Union_ball>& balls)
{
  ra = std::max(0., ra);
  rb = std::max(0., rb);
  const double length = std::sqrt(CGAL::square(b[0] - a[0]) + CGAL::square(b[1] - a[1]) + CGAL::square(b[2] - a[2]));
  if(!(length > std::abs(ra - rb)))
  {
    balls.push_back(ra >= rb ? Union_ball{a, ra} : Union_ball{b, rb});
    return;
  }
  const double scale = std::max(std::min(ra, rb), 0.05 * std::max(ra, rb));
  const double wanted = scale > 0 ? std::ceil(length / (spacing * scale)) : 1.;
  const std::size_t steps = !(wanted >= 1) ? 1 : wanted > double(max_balls) ? max_balls : std::size_t(wanted);
  for(std::size_t k = 0; k <= steps; ++k)
  {
    const double t = double(k) / double(steps);
    balls.push_back({{a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1]), a[2] + t * (b[2] - a[2])},
                     ra + t * (rb - ra)});
  }
}

/*
  Ball centres interpolated along a straight axis are collinear up to rounding, the worst case of
  the triangulation's filtered predicates (each such test falls back to exact arithmetic: nmv_BG001,
  84 000 balls, took 54 s). Each centre is moved by a pseudo-random vector of length `fraction`
  of its radius, and the radius reduced by as much, so every ball stays inside the one it was
  (the union still lies in the cones; the dents grow by `fraction` of a radius). Seeded: the same
  balls give the same result.
*/
inline void move_centres_inside(std::vector<Union_ball>& balls, double fraction, unsigned seed = 1)
{
  std::mt19937 random(seed);
  std::uniform_real_distribution<double> unit(-1., 1.);
  for(Union_ball& b : balls)
  {
    std::array<double, 3> d{unit(random), unit(random), unit(random)};
    const double n = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    if(!(n > 1e-3)) continue;
    const double step = fraction * b.radius;
    for(std::size_t k = 0; k < 3; ++k) b.centre[k] += step * d[k] / n;
    b.radius -= step;
  }
}

/*
  The balls of the ideal surface of `topology` (every link's chain, every isolated node), their
  radii multiplied by `radius_factor` (the ball centres and the interpolation do not change, so
  the union is that of the cones with scaled radii, up to the dents).
*/
template <typename Topology>
std::vector<Union_ball> ideal_surface_balls(const Topology& topology, double radius_factor, double spacing,
                                            std::size_t max_balls_per_cone)
{
  std::vector<Union_ball> balls;
  auto array_of = [](const auto& p) {
    return std::array<double, 3>{CGAL::to_double(p.x()), CGAL::to_double(p.y()), CGAL::to_double(p.z())};
  };
  for(std::size_t l = 0; l < topology.links.size(); ++l)
  {
    const auto chain = topology.chain(l);
    for(std::size_t i = 0; i + 1 < chain.size(); ++i)
      append_cone_balls(array_of(chain[i].point), radius_factor * CGAL::to_double(chain[i].radius),
                        array_of(chain[i + 1].point), radius_factor * CGAL::to_double(chain[i + 1].radius), spacing,
                        max_balls_per_cone, balls);
    if(chain.size() == 1) balls.push_back({array_of(chain[0].point), radius_factor * CGAL::to_double(chain[0].radius)});
  }
  for(const auto& node : topology.nodes)
    if(node.links.empty())
      balls.push_back({array_of(node.sample.point), radius_factor * CGAL::to_double(node.sample.radius)});
  move_centres_inside(balls, 1e-3);
  return balls;
}

/// The topology of a union of balls, per connected component.
struct Ball_union_topology
{
  std::vector<long long> genera; ///< sorted: the genus of each component's outer boundary surface
  std::size_t voids = 0;         ///< bounded components of the complement (cavities, filled before counting)
  std::size_t balls = 0, vertices = 0, cells = 0; ///< balls given; balls that are vertices of the filled complex; finite cells of the triangulation
  std::size_t fillers = 0; ///< points of negative weight added around the balls (`space_filling_points()`)
};

/*
  Points that fill the space around `balls` (the centres of the leaves of an octree of the balls'
  bounding cube, split while a cell is within about its own edge of a ball less than 1/48 of that
  edge in radius), so that the power cells of the balls do not reach far across empty space: the
  regular triangulation of ball chains along curves is close to that of points on skew lines,
  of superlinear size (nmv_BG001: 33 cells per ball without these points).
  Given a negative weight they change nothing in the alpha complex of the balls at alpha 0: at a
  point x of the union some ball has power <= 0 at x, while such a point q has power
  |x - q|^2 - weight > 0, so it owns no point of the union (its restricted cell is empty, no
  simplex of the complex has it, and every ball's restricted cell is what it was: the same nerve).
*/
inline std::vector<std::array<double, 3>> space_filling_points(const std::vector<Union_ball>& balls)
{
  std::vector<std::array<double, 3>> points;
  if(balls.empty()) return points;
  std::array<double, 3> lo{balls[0].centre}, hi{balls[0].centre};
  for(const Union_ball& b : balls)
    for(std::size_t k = 0; k < 3; ++k)
    {
      lo[k] = std::min(lo[k], b.centre[k] - b.radius);
      hi[k] = std::max(hi[k], b.centre[k] + b.radius);
    }
  double edge = std::max({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]});
  if(!(edge > 0)) return points;
  edge *= 1.5; // a margin of leaves around the balls
  const std::array<double, 3> centre{0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1]), 0.5 * (lo[2] + hi[2])};
  std::vector<std::size_t> all(balls.size());
  std::iota(all.begin(), all.end(), std::size_t(0));
  // Depth first; each cell keeps the balls within one edge of it that still ask for a split.
  struct Cell
  {
    std::array<double, 3> centre;
    double edge;
    int depth;
    std::vector<std::size_t> near;
  };
  // Leaves of at least 24 radii: measured on nmv_BG001 (84 000 balls, both scales), 7.6 s of CPU
  // and 0.50 GB with them, 10.1 s and 0.70 GB without; leaves down to 2 radii (4.6 points per
  // ball) made it slower than without.
  const double split_factor = 48;
  std::vector<Cell> stack{{centre, edge, 0, std::move(all)}};
  while(!stack.empty())
  {
    Cell cell = std::move(stack.back());
    stack.pop_back();
    if(cell.near.empty() || cell.depth >= 20)
    {
      points.push_back(cell.centre);
      continue;
    }
    const double child = 0.5 * cell.edge;
    for(int octant = 0; octant < 8; ++octant)
    {
      Cell c{cell.centre, child, cell.depth + 1, {}};
      for(int k = 0; k < 3; ++k) c.centre[std::size_t(k)] += ((octant >> k) & 1 ? 0.25 : -0.25) * cell.edge;
      for(const std::size_t i : cell.near)
      {
        const Union_ball& b = balls[i];
        if(!(split_factor * b.radius < child)) continue;
        bool within = true; // the centre within one child edge of the child cell (a box test)
        for(std::size_t k = 0; k < 3 && within; ++k) within = std::abs(b.centre[k] - c.centre[k]) <= 1.5 * child;
        if(within) c.near.push_back(i);
      }
      stack.push_back(std::move(c));
    }
  }
  return points;
}

/// Four corners of a tetrahedron far from every ball of `balls` (not empty), and the largest
/// radius. Centres in one plane (a ring, a planar tree) or on one line give a triangulation of
/// dimension 2 or 1: points of weight 0 at these corners make it 3-dimensional, and no ball
/// reaches them.
struct Far_tetrahedron
{
  std::array<std::array<double, 3>, 4> corners;
  double r_max = 0;
};

inline Far_tetrahedron far_tetrahedron(const std::vector<Union_ball>& balls)
{
  Far_tetrahedron t;
  std::array<double, 3> lo{balls[0].centre}, hi{balls[0].centre};
  for(const Union_ball& b : balls)
  {
    for(std::size_t k = 0; k < 3; ++k)
    {
      lo[k] = std::min(lo[k], b.centre[k]);
      hi[k] = std::max(hi[k], b.centre[k]);
    }
    t.r_max = std::max(t.r_max, b.radius);
  }
  const double far = 2 * (std::sqrt(CGAL::square(hi[0] - lo[0]) + CGAL::square(hi[1] - lo[1]) + CGAL::square(hi[2] - lo[2])) +
                          4 * t.r_max) + 1;
  const std::array<std::array<double, 3>, 4> directions{{{1, 1, 1}, {1, -1, -1}, {-1, 1, -1}, {-1, -1, 1}}};
  for(std::size_t i = 0; i < 4; ++i)
    for(std::size_t k = 0; k < 3; ++k) t.corners[i][k] = 0.5 * (lo[k] + hi[k]) + far * directions[i][k];
  return t;
}

/*
  The genus of the outer boundary of each component of the union of `balls`, from its weighted
  alpha complex K at alpha = 0 (weights r^2). Every void (tetrahedra outside K joined through
  triangles outside it, reaching no infinite cell) is filled: its tetrahedra and their faces join
  the complex. The filled complex K' has a connected complement, so b2 = 0 and, per component,
  b1 = 1 - chi(K'); by Alexander duality b1 is the genus of the component's boundary surface.
  (A cavity with a handle of its own would otherwise count in b1 of the unfilled union.)

  K is classified here directly on CGAL's `Regular_triangulation_3`, with the rule of
  `Fixed_alpha_shape_3` (Edelsbrunner 1995; CGAL's Alpha_shape_3 manual): a simplex is in K when a
  simplex having it as a face is, or when its smallest orthogonal sphere has squared radius <= 0
  (`Compare_weighted_squared_radius_3`) and no vertex of a simplex around it lies inside that sphere
  (`Power_side_of_bounded_power_sphere_3`, the Gabriel test of `Regular_triangulation_3`). Same
  exact (filtered) predicates, same complex, as `Fixed_alpha_shape_3` (test_union checks the counts
  against it); but `Fixed_alpha_shape_3` spent two thirds of the time in its edge iterator and
  its edge map (perf on neurom_Neuron: the TDS edge iterator's canonical-edge walk 31 %, the
  edge classification 36 %), so the edges are visited here from the star of their lower-numbered
  end, each once: 2.2 times less CPU on neurom_Neuron. Points of negative weight fill the space
  around the balls (`space_filling_points()`, `fill_space`), which leaves the complex as it is.
*/
inline Ball_union_topology ball_union_topology(const std::vector<Union_ball>& balls, bool fill_space = true)
{
  using K = CGAL::Exact_predicates_inexact_constructions_kernel;
  using Vb = CGAL::Triangulation_vertex_base_with_info_3<std::size_t, K, CGAL::Regular_triangulation_vertex_base_3<K>>;
  // Hidden balls (inside the power cells of others) never bound the union's topology: discarded.
  using Rcb = CGAL::Regular_triangulation_cell_base_3<K, CGAL::Triangulation_cell_base_3<K>, CGAL::Discard_hidden_points>;
  using Cb = CGAL::Triangulation_cell_base_with_info_3<std::size_t, K, Rcb>;
  using Tds = CGAL::Triangulation_data_structure_3<Vb, Cb>;
  using Rt = CGAL::Regular_triangulation_3<K, Tds>;
  using Weighted_point = Rt::Weighted_point;
  using Cell_handle = Rt::Cell_handle;
  using Vertex_handle = Rt::Vertex_handle;

  Ball_union_topology result;
  result.balls = balls.size();
  if(balls.empty()) return result;
  const std::size_t nb = balls.size();
  std::vector<std::pair<Weighted_point, std::size_t>> points;
  points.reserve(nb + 4);
  for(std::size_t i = 0; i < nb; ++i)
  {
    const Union_ball& b = balls[i];
    points.emplace_back(Weighted_point(K::Point_3(b.centre[0], b.centre[1], b.centre[2]), b.radius * b.radius), i);
  }
  // Numbered from nb; no simplex of K has one, so they are left out of the counts.
  const Far_tetrahedron far = far_tetrahedron(balls);
  const double r_max = far.r_max;
  for(const std::array<double, 3>& c : far.corners)
    points.emplace_back(Weighted_point(K::Point_3(c[0], c[1], c[2]), 0.), points.size());
  if(fill_space)
    for(const std::array<double, 3>& q : space_filling_points(balls))
      points.emplace_back(Weighted_point(K::Point_3(q[0], q[1], q[2]), -1e-6 * r_max * r_max), points.size());
  result.fillers = points.size() - nb - 4;
  // The range insertion sorts the points along a Hilbert curve (spatial_sort) first.
  const Rt rt(points.begin(), points.end());
  CGAL_assertion(rt.dimension() == 3);
  const auto radius_above = [&rt](const auto&... p) {
    return rt.geom_traits().compare_weighted_squared_radius_3_object()(p..., 0.) == CGAL::POSITIVE;
  };
  const auto attaches = [&rt](const auto&... p) {
    return rt.geom_traits().power_side_of_bounded_power_sphere_3_object()(p...) == CGAL::ON_BOUNDED_SIDE;
  };
  const Vertex_handle infinite = rt.infinite_vertex();

  // Cells numbered; a cell is in K when its orthosphere has squared radius <= 0.
  enum Region : char { unknown = 0, inside = 1, outside = 2, in_void = 3 };
  std::size_t n_cells = 0;
  for(auto c = rt.all_cells_begin(); c != rt.all_cells_end(); ++c) c->info() = n_cells++;
  std::vector<char> region(n_cells, char(unknown));
  std::vector<unsigned char> facet_in(n_cells, 0); // bit i: the facet opposite vertex i is in K
  for(auto c = rt.all_cells_begin(); c != rt.all_cells_end(); ++c)
    if(rt.is_infinite(c))
      region[c->info()] = char(outside);
    else
    {
      ++result.cells;
      if(!radius_above(c->vertex(0)->point(), c->vertex(1)->point(), c->vertex(2)->point(), c->vertex(3)->point()))
        region[c->info()] = char(inside);
    }
  // Facets, each once (from the lower-numbered cell): in K with a cell of K, or by their own sphere.
  for(auto c = rt.all_cells_begin(); c != rt.all_cells_end(); ++c)
    for(int i = 0; i < 4; ++i)
    {
      const Cell_handle n = c->neighbor(i);
      if(n->info() < c->info() || rt.is_infinite(c, i)) continue;
      const int j = n->index(Cell_handle(c));
      bool in = region[c->info()] == inside || region[n->info()] == inside;
      if(!in)
      {
        const auto& p = c->vertex(Rt::vertex_triple_index(i, 0))->point();
        const auto& q = c->vertex(Rt::vertex_triple_index(i, 1))->point();
        const auto& r = c->vertex(Rt::vertex_triple_index(i, 2))->point();
        in = !radius_above(p, q, r) && !(c->vertex(i) != infinite && attaches(p, q, r, c->vertex(i)->point())) &&
             !(n->vertex(j) != infinite && attaches(p, q, r, n->vertex(j)->point()));
      }
      if(!in) continue;
      facet_in[c->info()] |= (unsigned char)(1u << i);
      facet_in[n->info()] |= (unsigned char)(1u << j);
    }
  // Cells outside K: outside (joined to an infinite cell through facets outside K) or in a void.
  for(auto c = rt.finite_cells_begin(); c != rt.finite_cells_end(); ++c)
  {
    if(region[c->info()] != unknown) continue;
    std::vector<Cell_handle> stack{c}, seen{c};
    region[c->info()] = in_void;
    bool reaches_infinity = false;
    while(!stack.empty())
    {
      const Cell_handle x = stack.back();
      stack.pop_back();
      for(int i = 0; i < 4; ++i)
      {
        if(facet_in[x->info()] & (1u << i)) continue;
        const Cell_handle y = x->neighbor(i);
        char& ry = region[y->info()];
        if(ry == outside) reaches_infinity = true;
        if(ry != unknown) continue;
        ry = in_void;
        stack.push_back(y);
        seen.push_back(y);
      }
    }
    if(reaches_infinity)
      for(const Cell_handle x : seen) region[x->info()] = outside;
    else
      ++result.voids;
  }
  auto filled = [&](Cell_handle c) {
    const char r = region[c->info()];
    return r == inside || r == in_void;
  };

  // Edges of K', each from the star of its lower-numbered end: in K' with a filled cell or a facet
  // of K around it, or (two balls) by its own sphere with no vertex around it inside. Components by
  // union-find. A point that is no ball (numbered from nb) is in K' only as a corner of a void's
  // cell (a filling point inside a cavity): only those are visited.
  const std::size_t np = points.size();
  std::vector<char> touches_void(np, 0);
  for(auto c = rt.finite_cells_begin(); c != rt.finite_cells_end(); ++c)
    if(region[c->info()] == in_void)
      for(int i = 0; i < 4; ++i) touches_void[c->vertex(i)->info()] = 1;
  std::vector<std::size_t> parent(np);
  std::iota(parent.begin(), parent.end(), std::size_t(0));
  auto find = [&](std::size_t x) {
    while(parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  std::vector<char> vertex_in(np, 0);
  std::vector<long long> edges_of(np, 0); // edges of K' counted at their lower-numbered end
  struct Around
  {
    std::size_t other;
    Cell_handle cell;
    int iv, iu;
  };
  std::vector<Cell_handle> star;
  std::vector<Around> around;
  for(auto v = rt.finite_vertices_begin(); v != rt.finite_vertices_end(); ++v)
  {
    const std::size_t a = v->info();
    const bool ball = a < nb;
    if(!ball && !touches_void[a]) continue;
    star.clear();
    around.clear();
    rt.incident_cells(v, std::back_inserter(star));
    bool attached = false;
    for(const Cell_handle c : star)
    {
      const int iv = c->index(Vertex_handle(v));
      for(int k = 0; k < 4; ++k)
      {
        if(k == iv) continue;
        const Vertex_handle u = c->vertex(k);
        if(u == infinite) continue;
        if(ball && !attached && !vertex_in[a] && attaches(v->point(), u->point())) attached = true;
        if(u->info() > a) around.push_back({u->info(), c, iv, k});
      }
    }
    std::sort(around.begin(), around.end(), [](const Around& x, const Around& y) { return x.other < y.other; });
    for(std::size_t s = 0; s < around.size();)
    {
      std::size_t e = s;
      while(e < around.size() && around[e].other == around[s].other) ++e;
      bool in = false;
      for(std::size_t t = s; t < e && !in; ++t)
      {
        const Around& x = around[t];
        const unsigned others = 15u & ~(1u << x.iv) & ~(1u << x.iu);
        in = filled(x.cell) || (facet_in[x.cell->info()] & others) != 0;
      }
      if(!in && ball && around[s].other < nb)
      {
        const auto& p = v->point();
        const auto& q = around[s].cell->vertex(around[s].iu)->point();
        in = !radius_above(p, q);
        for(std::size_t t = s; t < e && in; ++t)
          for(int k = 0; k < 4 && in; ++k)
          {
            const Around& x = around[t];
            if(k == x.iv || k == x.iu || x.cell->vertex(k) == infinite) continue;
            in = !attaches(p, q, x.cell->vertex(k)->point());
          }
      }
      if(in)
      {
        const std::size_t b = around[s].other;
        parent[find(a)] = find(b);
        ++edges_of[a];
        vertex_in[a] = vertex_in[b] = 1;
      }
      s = e;
    }
    // A ball on no edge of K is in K when its centre lies in its own power cell (unattached).
    if(ball && !vertex_in[a] && !attached) vertex_in[a] = 1;
  }

  // chi = V - E + F - T of K' per component.
  std::vector<long long> chi(np, 0);
  for(std::size_t id = 0; id < np; ++id)
  {
    if(vertex_in[id]) chi[find(id)] += 1;
    if(edges_of[id]) chi[find(id)] -= edges_of[id];
  }
  for(auto c = rt.finite_cells_begin(); c != rt.finite_cells_end(); ++c)
  {
    if(filled(c)) chi[find(c->vertex(0)->info())] -= 1;
    for(int i = 0; i < 4; ++i)
    {
      const Cell_handle n = c->neighbor(i);
      if((n->info() < c->info() && !rt.is_infinite(n)) || rt.is_infinite(c, i)) continue;
      if(!(facet_in[c->info()] & (1u << i)) && !filled(c) && !filled(n)) continue;
      chi[find(c->vertex((i + 1) % 4)->info())] += 1;
    }
  }
  result.vertices = std::size_t(std::count(vertex_in.begin(), vertex_in.begin() + std::ptrdiff_t(nb), char(1)));
  // Every component of K' has a ball (a void's cells are bounded by simplices of K).
  for(std::size_t id = 0; id < np; ++id)
    if(vertex_in[id] && find(id) == id) result.genera.push_back(1 - chi[id]);
  std::sort(result.genera.begin(), result.genera.end());
  return result;
}

/// The topology of the ideal surface, certified where it does not change within a radius tolerance.
struct Ideal_union_topology
{
  bool evaluated = false;  ///< false above the size cap (`note` says so)
  bool certain = false;    ///< the radii scaled by 1 - epsilon and 1 + epsilon give the same genera
  std::vector<long long> genera;         ///< sorted, per component (those of the smaller radii when not certain)
  std::vector<long long> genera_larger;  ///< those of the larger radii
  double epsilon = 0;
  std::size_t balls = 0, voids = 0;
  std::string note;
};

/*
  The genus of each component of the ideal surface of `topology`, certified: the union is computed
  with every radius scaled by 1 - epsilon and by 1 + epsilon. The ball chains lie inside their
  cones, and with `spacing` 0.2 their dents are at most 0.5% of a radius (0.6% with the moved
  centres, `move_centres_inside()`), less than epsilon = 1%:
  so the union at scale 1 - epsilon lies inside the ideal union, which lies inside the union at
  scale 1 + epsilon. When both give the same genera the ideal union's topology is taken to be
  theirs (tubes that come within epsilon of a radius of touching, or of separating, can change it
  in between: then it is not certain). Radii in the input files are given to about three digits,
  so a finer epsilon would certify what the data does not say. Above `max_balls` balls per scale it
  is not evaluated (a note says so). The two scales run as two tasks (`parallel`). Cost, CPU of
  both scales on the project machine (session 16, under load): nmv_BG001, 84 000 balls, 7.6 s
  (about 45 us per ball and scale); neurom_Neuron, 14 000 balls, 0.8 s. The largest real neuron,
  arbor_pyramidal, has 194 000 balls: the cap of 300 000 keeps every real file evaluated.
*/
template <typename Topology>
Ideal_union_topology ideal_union_topology(const Topology& topology, double epsilon = 0.01, double spacing = 0.2,
                                          std::size_t max_balls = 300000, bool parallel = true)
{
  Ideal_union_topology r;
  r.epsilon = epsilon;
  const std::size_t per_cone = 20000;
  const std::vector<Union_ball> smaller = ideal_surface_balls(topology, 1 - epsilon, spacing, per_cone);
  r.balls = smaller.size();
  if(smaller.size() > max_balls)
  {
    r.note = "not evaluated: " + std::to_string(smaller.size()) + " balls, above the cap of " + std::to_string(max_balls);
    return r;
  }
  // The two scales are independent triangulations: two tasks (internal/parallel_for.h).
  Ball_union_topology a, b;
  invoke_both(
    parallel, [&] { a = ball_union_topology(smaller); },
    [&] { b = ball_union_topology(ideal_surface_balls(topology, 1 + epsilon, spacing, per_cone)); });
  r.evaluated = true;
  r.genera = a.genera;
  r.genera_larger = b.genera;
  r.voids = a.voids;
  r.certain = a.genera == b.genera;
  if(!r.certain) r.note = "not certain: the genera differ with the radii scaled by 1 - epsilon and 1 + epsilon (tubes within epsilon of touching)";
  return r;
}

} // namespace internal
} // namespace CGAL_tubes

#endif // CGAL_TUBES_INTERNAL_UNION_TOPOLOGY_H
