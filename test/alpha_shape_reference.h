// Copyright (c) 2026 CGAL_tubes developers.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_TUBES_TEST_ALPHA_SHAPE_REFERENCE_H
#define CGAL_TUBES_TEST_ALPHA_SHAPE_REFERENCE_H

// The reference for internal/union_topology.h's direct classification of the weighted alpha
// complex: the same counts through CGAL's `Fixed_alpha_shape_3` (the implementation before
// session 16, about seven times slower). Used by test_union and benchmark/bench_union_topology.

#include <CGAL_tubes/internal/union_topology.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Fixed_alpha_shape_3.h>
#include <CGAL/Fixed_alpha_shape_cell_base_3.h>
#include <CGAL/Fixed_alpha_shape_vertex_base_3.h>
#include <CGAL/Regular_triangulation_3.h>
#include <CGAL/Triangulation_cell_base_with_info_3.h>
#include <CGAL/Triangulation_vertex_base_with_info_3.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <numeric>
#include <utility>
#include <vector>

namespace test_reference {

inline CGAL_tubes::internal::Ball_union_topology ball_union_topology_by_fixed_alpha_shape(const std::vector<CGAL_tubes::internal::Union_ball>& balls)
{
  using K = CGAL::Exact_predicates_inexact_constructions_kernel;
  using Vbb = CGAL::Regular_triangulation_vertex_base_3<K>;
  // Fixed_alpha_shape_3: one alpha, classified with exact predicates (Epick's filtered ones).
  using Vb = CGAL::Triangulation_vertex_base_with_info_3<std::size_t, K, CGAL::Fixed_alpha_shape_vertex_base_3<K, Vbb>>;
  using Rcb = CGAL::Regular_triangulation_cell_base_3<K>;
  using Cb = CGAL::Triangulation_cell_base_with_info_3<char, K, CGAL::Fixed_alpha_shape_cell_base_3<K, Rcb>>;
  using Tds = CGAL::Triangulation_data_structure_3<Vb, Cb>;
  using Rt = CGAL::Regular_triangulation_3<K, Tds>;
  using Alpha_shape = CGAL::Fixed_alpha_shape_3<Rt>;
  using Weighted_point = Rt::Weighted_point;
  using Cell_handle = Alpha_shape::Cell_handle;

  CGAL_tubes::internal::Ball_union_topology result;
  result.balls = balls.size();
  if(balls.empty()) return result;
  std::vector<Weighted_point> points;
  points.reserve(balls.size() + 4);
  for(const CGAL_tubes::internal::Union_ball& b : balls)
    points.emplace_back(K::Point_3(b.centre[0], b.centre[1], b.centre[2]), b.radius * b.radius);
  // Each far corner is a component of its own (a point of weight 0, outside the complex at
  // alpha 0 anyway), dropped from the result.
  std::vector<K::Point_3> sentinels;
  for(const std::array<double, 3>& c : CGAL_tubes::internal::far_tetrahedron(balls).corners)
  {
    sentinels.emplace_back(c[0], c[1], c[2]);
    points.emplace_back(sentinels.back(), 0.);
  }
  const Alpha_shape shape(points.begin(), points.end(), 0);
  const auto exterior = Alpha_shape::EXTERIOR;

  // Vertices numbered; a component per vertex to start with.
  CGAL_assertion(shape.dimension() == 3);
  std::size_t n = 0;
  for(auto v = shape.finite_vertices_begin(); v != shape.finite_vertices_end(); ++v) v->info() = n++;
  auto vertex_id = [](const auto& v) { return v->info(); };
  std::vector<std::size_t> parent(n);
  std::iota(parent.begin(), parent.end(), std::size_t(0));
  auto find = [&](std::size_t x) {
    while(parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };

  // Cells: in the complex, outside (reaching an infinite cell) or in a void.
  enum Region : char { unknown = 0, inside = 1, outside = 2, in_void = 3 };
  auto region = [](Cell_handle c) -> char& { return c->info(); };
  for(auto c = shape.all_cells_begin(); c != shape.all_cells_end(); ++c)
    region(c) = shape.is_infinite(c) ? char(outside) : shape.classify(Cell_handle(c)) == exterior ? char(unknown) : char(inside);
  for(auto c = shape.finite_cells_begin(); c != shape.finite_cells_end(); ++c)
  {
    ++result.cells;
    if(region(c) != unknown) continue;
    // Flood the region of exterior cells joined through exterior facets.
    std::vector<Cell_handle> stack{c}, seen{c};
    region(c) = in_void;
    bool reaches_infinity = false;
    while(!stack.empty())
    {
      const Cell_handle x = stack.back();
      stack.pop_back();
      for(int i = 0; i < 4; ++i)
      {
        if(shape.classify(std::make_pair(x, i)) != exterior) continue;
        const Cell_handle y = x->neighbor(i);
        char& ry = region(y);
        if(ry == outside) reaches_infinity = true;
        if(ry != unknown) continue;
        ry = in_void;
        stack.push_back(y);
        seen.push_back(y);
      }
    }
    if(reaches_infinity)
      for(const Cell_handle x : seen) region(x) = outside;
    else
      ++result.voids;
  }
  auto filled = [&](Cell_handle c) {
    const char r = region(c);
    return r == inside || r == in_void;
  };
  // Vertices of the filled complex: those of the alpha complex (not a ball that others cover
  // while its power cell lies outside the union: EXTERIOR) and those of filled cells.
  std::vector<char> vertex_in(n, 0);
  for(auto v = shape.finite_vertices_begin(); v != shape.finite_vertices_end(); ++v)
    if(shape.classify(v) != exterior) vertex_in[v->info()] = 1;
  for(auto c = shape.finite_cells_begin(); c != shape.finite_cells_end(); ++c)
    if(filled(c))
      for(int i = 0; i < 4; ++i) vertex_in[c->vertex(i)->info()] = 1;

  // The filled complex: its edges join components; then V - E + F - T per component.
  std::vector<std::array<std::size_t, 2>> edges;
  for(auto e = shape.finite_edges_begin(); e != shape.finite_edges_end(); ++e)
  {
    bool in = shape.classify(*e) != exterior;
    if(!in)
    {
      auto c = shape.incident_cells(*e), done = c;
      do in = filled(c); while(!in && ++c != done);
    }
    if(!in) continue;
    const std::size_t a = vertex_id(e->first->vertex(e->second)), b = vertex_id(e->first->vertex(e->third));
    parent[find(a)] = find(b);
    edges.push_back({a, b});
  }
  std::map<std::size_t, long long> chi;
  for(std::size_t id = 0; id < n; ++id)
    if(vertex_in[id]) chi[find(id)] += 1;
  for(const auto& e : edges) chi[find(e[0])] -= 1;
  for(auto f = shape.finite_facets_begin(); f != shape.finite_facets_end(); ++f)
    if(shape.classify(*f) != exterior || filled(f->first) || filled(f->first->neighbor(f->second)))
      chi[find(vertex_id(f->first->vertex((f->second + 1) % 4)))] += 1;
  for(auto c = shape.finite_cells_begin(); c != shape.finite_cells_end(); ++c)
    if(filled(c)) chi[find(vertex_id(c->vertex(0)))] -= 1;
  std::vector<std::size_t> sentinel_roots;
  for(auto v = shape.finite_vertices_begin(); v != shape.finite_vertices_end(); ++v)
    if(std::find(sentinels.begin(), sentinels.end(), v->point().point()) != sentinels.end())
      sentinel_roots.push_back(find(v->info()));
  result.vertices = std::size_t(std::count(vertex_in.begin(), vertex_in.end(), char(1)));
  for(const auto& [root, x] : chi)
    if(std::find(sentinel_roots.begin(), sentinel_roots.end(), root) == sentinel_roots.end()) result.genera.push_back(1 - x);
  std::sort(result.genera.begin(), result.genera.end());
  return result;
}

} // namespace test_reference

#endif // CGAL_TUBES_TEST_ALPHA_SHAPE_REFERENCE_H
