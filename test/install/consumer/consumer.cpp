// Copyright (c) 2026 CGAL_tubes developers.
// SPDX-License-Identifier: GPL-3.0-or-later
// A consumer of the installed package: includes the public headers and derives a topology.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL_tubes/Centerline_graph.h>
#include <CGAL_tubes/Centerline_topology.h>

int main()
{
  using K = CGAL::Exact_predicates_inexact_constructions_kernel;
  CGAL_tubes::Centerline_graph<K> g;
  for(int i = 0; i < 3; ++i)
  {
    auto v = add_vertex(g);
    g[v].point = K::Point_3(i, 0, 0);
    g[v].radius = 0.5;
  }
  add_edge(0, 1, g);
  add_edge(1, 2, g);
  const auto t = CGAL_tubes::make_centerline_topology(g, CGAL_tubes::centerline_point_map(g),
                                                      CGAL_tubes::centerline_radius_map(g));
  return (t.nodes.size() == 2 && t.links.size() == 1 && t.links[0].samples.size() == 1) ? 0 : 1;
}
