// Copyright (c) 2026 CGAL_tubes developers.
// SPDX-License-Identifier: GPL-3.0-or-later
// Closed triangle mesh (argv[1], default: an ellipsoid of semi-axes 1, 1, 5) -> CGAL mean curvature flow
// skeleton -> radius per skeleton vertex (mean distance to the input points contracted into it) -> tube mesh.
#include <CGAL_tubes/make_tube_mesh.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/triangulate_faces.h>
#include <CGAL/Subdivision_method_3/subdivision_methods_3.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/boost/graph/IO/polygon_mesh_io.h>
#include <CGAL/boost/graph/generators.h>
#include <CGAL/extract_mean_curvature_flow_skeleton.h>
#include <boost/property_map/vector_property_map.hpp>
#include <cmath>
#include <iostream>
using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Mesh = CGAL::Surface_mesh<K::Point_3>;
using Skeleton = CGAL::Mean_curvature_flow_skeletonization<Mesh>::Skeleton;
int main(int argc, char** argv)
{
  Mesh input, simplex, triangles;
  if(argc > 1 && !CGAL::IO::read_polygon_mesh(argv[1], input))
    return (std::cerr << "cannot read " << argv[1] << "\n", 1);
  if(argc <= 1)
  {
    CGAL::make_icosahedron(input, K::Point_3(0, 0, 0), 1.0);
    CGAL::Subdivision_method_3::Loop_subdivision(input, CGAL::parameters::number_of_iterations(4));
    for(auto v : vertices(input)) // back onto the unit sphere, then stretched along z
    {
      const K::Vector_3 d = input.point(v) - CGAL::ORIGIN;
      input.point(v) = CGAL::ORIGIN + K::Vector_3(d.x(), d.y(), 5 * d.z()) / std::sqrt(d.squared_length());
    }
  }
  CGAL::Polygon_mesh_processing::triangulate_faces(input); // the skeletonization needs triangles
  Skeleton skeleton; // vertices hold `point` and `vertices` (the input vertices contracted into it)
  CGAL::extract_mean_curvature_flow_skeleton(input, skeleton);
  boost::vector_property_map<double> radii;
  for(auto s : CGAL::make_range(vertices(skeleton)))
  {
    double sum = 0;
    for(auto v : skeleton[s].vertices) sum += std::sqrt(CGAL::squared_distance(skeleton[s].point, input.point(v)));
    radii[s] = skeleton[s].vertices.empty() ? 0.0 : sum / double(skeleton[s].vertices.size());
  }
  for(std::size_t pass = 0; pass < num_vertices(skeleton); ++pass) // no correspondent: neighbours' mean
    for(auto s : CGAL::make_range(vertices(skeleton)))
    {
      double sum = 0, n = 0;
      for(auto e : CGAL::make_range(out_edges(s, skeleton)))
        if(radii[target(e, skeleton)] > 0) { sum += radii[target(e, skeleton)]; ++n; }
      if(radii[s] == 0 && n > 0) radii[s] = sum / n;
    }
  const auto report = CGAL_tubes::make_tube_mesh(
    skeleton, simplex, triangles,
    CGAL_tubes::parameters::vertex_point_map(get(&Skeleton::vertex_property_type::point, skeleton)).vertex_radius_map(radii));
  std::cout << num_vertices(input) << " input vertices, skeleton: " << num_vertices(skeleton) << " vertices, "
            << report.links << " links\n" << report.validation.summary()
            << "status: " << CGAL_tubes::to_string(report.status) << ": " << report.message << "\n";
  return report.valid() ? 0 : 1;
}
