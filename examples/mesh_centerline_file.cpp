// Copyright (c) 2026 CGAL_tubes developers.
// SPDX-License-Identifier: GPL-3.0-or-later
// Reads a centerline file of any supported format (SWC, VTK, VMV, GXL, CSV, .node/.edge), meshes
// it, prints the validation summary and writes the validated triangle mesh with its face labels,
// as `cgal_tubes mesh` does. Usage: [input] [output.off]
// Without an input, a small Y-shaped SWC centerline is written to the temp folder and read back.

#include <CGAL_tubes/IO/read_centerline.h>
#include <CGAL_tubes/IO/write_tube_mesh.h>
#include <CGAL_tubes/make_tube_mesh.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Mesh = CGAL::Surface_mesh<K::Point_3>;

int main(int argc, char** argv)
{
  std::string input = argc > 1 ? argv[1] : "";
  const std::string output = argc > 2 ? argv[2] : "out.off";
  if(input.empty())
  {
    // SWC: id type x y z radius parent. A trunk of radius 1 splitting into two branches of 0.8.
    input = (std::filesystem::temp_directory_path() / "cgal_tubes_example_y.swc").string();
    std::ofstream swc(input);
    swc << "1 1 0 0 0 1 -1\n";
    for(int i = 1; i <= 16; ++i) swc << i + 1 << " 3 0 0 " << 0.5 * i << " 1 " << i << "\n";
    for(int s = -1, id = 18; s <= 1; s += 2)
      for(int i = 1; i <= 12; ++i, ++id)
        swc << id << " 3 " << s * 0.35 * i << " 0 " << 8 + 0.35 * i << " 0.8 " << (i == 1 ? 17 : id - 1) << "\n";
  }
  try
  {
    const auto in = CGAL_tubes::IO::read_centerline<K>(input);
    for(const auto& w : in.warnings) std::cerr << input << ": warning: " << w << "\n";
    Mesh simplex, triangles;
    auto labels = triangles.add_property_map<Mesh::Face_index, CGAL_tubes::Tube_face_label>("f:label").first;
    const auto report = CGAL_tubes::make_tube_mesh(in.graph, simplex, triangles,
                                                   CGAL_tubes::parameters::roots(in.roots).triangle_patch_map(labels));
    std::cout << input << ": " << report.samples << " samples, " << report.links << " links\n"
              << report.validation.summary() << "status: " << CGAL_tubes::to_string(report.status) << "\n";
    if(!report.valid()) return 1;
    // The triangles, not the simplex polygons: they are what validation checked, whereas another
    // tool's triangulation of the non-planar polygons may intersect itself.
    CGAL_tubes::IO::write_tube_mesh(output, triangles, CGAL_tubes::IO::Write_options(), labels);
    std::cout << "wrote " << output << "\n";
    return 0;
  }
  catch(const std::exception& e) // Read_error and Write_error name the file
  {
    std::cerr << e.what() << "\n";
    return 1;
  }
}
