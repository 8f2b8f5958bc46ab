// Copyright (c) 2026 CGAL_tubes developers.
// SPDX-License-Identifier: GPL-3.0-or-later
// Meshes a plain boost::adjacency_list of samples whose points and radii live in separate property
// maps, as a user of CGAL::Mean_curvature_flow_skeletonization would have them, into a Polyhedron_3.
// Usage: [number of branches, default 3]
#include <CGAL_tubes/make_tube_mesh.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polyhedron_3.h>
#include <CGAL/boost/graph/graph_traits_Polyhedron_3.h>
#include <boost/graph/adjacency_list.hpp>
#include <boost/property_map/property_map.hpp>
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <vector>

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Graph = boost::adjacency_list<boost::vecS, boost::vecS, boost::undirectedS>;

int main(int argc, char** argv)
{
  const int branches = argc > 1 ? std::max(2, std::min(6, std::atoi(argv[1]))) : 3;
  Graph g;
  std::vector<K::Point_3> point; // the user's own storage, indexed by the vecS vertex index
  std::vector<double> radius;
  auto add = [&](double x, double y, double z, double r) {
    point.emplace_back(x, y, z);
    radius.push_back(r);
    return boost::add_vertex(g);
  };
  auto trunk = add(0, 0, -8, 1.0);
  for(int i = 1; i <= 16; ++i) { const auto v = add(0, 0, -8 + 0.5 * i, 1.0); boost::add_edge(trunk, v, g); trunk = v; }
  const double r = std::cbrt(1.0 / branches); // Murray's law
  for(int b = 0; b < branches; ++b)
  {
    const double az = 2 * 3.14159265358979 * b / branches, s = std::sin(0.6), c = std::cos(0.6);
    auto prev = trunk;
    for(int i = 1; i <= 16; ++i)
    {
      const double t = 0.4 * i;
      const auto v = add(t * s * std::cos(az), t * s * std::sin(az), t * c, r);
      boost::add_edge(prev, v, g);
      prev = v;
    }
  }
  const auto index = get(boost::vertex_index, g);
  namespace params = CGAL_tubes::parameters;
  // Any MutableFaceGraph works, e.g. CGAL::Surface_mesh<K::Point_3> for both meshes.
  CGAL::Polyhedron_3<K> simplex, triangles;
  const auto report = CGAL_tubes::make_tube_mesh(
    g, simplex, triangles,
    params::vertex_point_map(boost::make_iterator_property_map(point.begin(), index))
      .vertex_radius_map(boost::make_iterator_property_map(radius.begin(), index)));
  std::cout << boost::num_vertices(g) << " samples, " << report.links << " links, "
            << report.thinning.samples_after << " kept cross-sections\n"
            << "simplex mesh: " << report.vertices << " vertices, " << report.faces << " faces; "
            << report.triangles << " triangles; " << CGAL_tubes::to_string(report.status) << "\n";
  return report.valid() ? 0 : 1;
}
