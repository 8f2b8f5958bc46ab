// Copyright (c) 2026 CGAL_tubes developers.
// SPDX-License-Identifier: GPL-3.0-or-later
// Meshes a Y bifurcation (Murray radii, branches at +-30 degrees) with the deformable refinement
// of paper 3.3 and prints the accuracy against the ideal surface before and after.
// Usage: [iterations, default 20]

#include <CGAL_tubes/Centerline_graph.h>
#include <CGAL_tubes/make_tube_mesh.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>

#include <cmath>
#include <cstdlib>
#include <iostream>

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Mesh = CGAL::Surface_mesh<K::Point_3>;

int main(int argc, char** argv)
{
  CGAL_tubes::Centerline_graph<K> g;
  auto add = [&](double x, double z, double r, std::size_t parent) {
    const auto v = boost::add_vertex(CGAL_tubes::Centerline_sample<K>{K::Point_3(x, 0, z), r, {0, 0, 0}, 0, -1}, g);
    if(parent != std::size_t(-1)) boost::add_edge(parent, v, g);
    return v;
  };
  std::size_t node = add(0, -8, 1.0, std::size_t(-1));
  for(int i = 1; i <= 16; ++i) node = add(0, -8 + 0.5 * i, 1.0, node);
  const double rc = std::cbrt(0.5), s = std::sin(0.5236), c = std::cos(0.5236);
  for(int side = -1; side <= 1; side += 2)
    for(std::size_t i = 1, prev = node; i <= 20; ++i) prev = add(side * 0.4 * i * s, 0.4 * i * c, rc, prev);

  const std::size_t iterations = argc > 1 ? std::size_t(std::atoi(argv[1])) : 20;
  Mesh simplex, triangles;
  const auto report =
    CGAL_tubes::make_tube_mesh(g, simplex, triangles, CGAL_tubes::parameters::number_of_iterations(iterations));
  std::cout << report.vertices << " vertices, " << report.refinement.iterations << " iterations run"
            << (report.refinement.converged ? " (converged)" : "") << ", status "
            << CGAL_tubes::to_string(report.status) << "\n";
  // Relative distances are in units of the local radius (DESIGN 7), the larger of both directions.
  if(report.has_initial_accuracy)
    std::cout << "initial mean_rel " << report.initial_accuracy.mean_rel() << ", max_rel "
              << report.initial_accuracy.max_rel() << "\n";
  std::cout << "refined mean_rel " << report.accuracy.mean_rel() << ", max_rel " << report.accuracy.max_rel() << "\n";
  return report.valid() ? 0 : 1;
}
