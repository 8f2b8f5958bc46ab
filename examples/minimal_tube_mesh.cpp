// Copyright (c) 2026 CGAL_tubes developers.
// SPDX-License-Identifier: GPL-3.0-or-later
// The README's minimal example: reads a centerline file (SWC, VTK, ...), meshes it with the
// library's defaults (stages 0, 1 and 2) and prints what `cgal_tubes mesh` prints of the checks.
#include <CGAL_tubes/IO/read_centerline.h>
#include <CGAL_tubes/make_tube_mesh.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>
#include <iostream>

using K = CGAL::Exact_predicates_inexact_constructions_kernel;

int main(int argc, char** argv)
{
  if(argc < 2) return (std::cerr << "usage: minimal_tube_mesh FILE\n", 1);
  const auto in = CGAL_tubes::IO::read_centerline<K>(argv[1]);
  CGAL::Surface_mesh<K::Point_3> mesh;
  const auto report = CGAL_tubes::make_tube_mesh(in.graph, mesh, CGAL_tubes::parameters::roots(in.roots));
  std::cout << report.validation.summary() << report.accuracy.summary();
  return report.valid() ? 0 : 1;
}
