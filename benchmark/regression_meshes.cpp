// Copyright (c) 2026 CGAL_tubes developers.
// SPDX-License-Identifier: GPL-3.0-or-later
// Writes what the pipeline makes, with the library's defaults (the command line's), for a set of inputs, so that
// two commits can be compared byte for byte (`scripts/compare_meshes.sh`): a refactoring that
// claims "same results" must leave every file here unchanged.
// Usage: regression_meshes OUT_DIR [--random=N] [--only=NAME] [files...]
// For each input NAME it writes NAME.off (the simplex mesh), NAME.tri.off (the output
// triangulation) and NAME.txt (status, message, counts, refinement and accuracy figures), all
// numbers at 17 significant digits; timings are left out. Inputs: every fixture of
// test/fixtures.h, random_1 .. random_N (default 200), then each file given.

#include "fixtures.h"

#include <CGAL_tubes/IO/read_centerline.h>
#include <CGAL_tubes/make_tube_mesh.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <string>
#include <vector>

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Mesh = CGAL::Surface_mesh<K::Point_3>;

namespace {

void write_off(const Mesh& m, const std::string& path)
{
  std::ofstream os(path);
  os << std::setprecision(17) << "OFF\n" << m.number_of_vertices() << ' ' << m.number_of_faces() << " 0\n";
  for(auto v : m.vertices()) os << m.point(v) << '\n';
  for(auto f : m.faces())
  {
    os << m.degree(f);
    for(auto v : vertices_around_face(m.halfedge(f), m)) os << ' ' << std::size_t(v);
    os << '\n';
  }
}

void write_figures(const CGAL_tubes::Tube_meshing_report& r, const std::string& path)
{
  std::ofstream os(path);
  os << std::setprecision(17);
  os << "status " << CGAL_tubes::to_string(r.status) << "\nmessage " << r.message << "\ncounts " << r.vertices << ' '
     << r.edges << ' ' << r.faces << ' ' << r.triangles << "\ntriangulation " << r.triangulation << "\nrepair "
     << r.repair.rounds << ' ' << r.repair.removed_samples << ' ' << r.repair.merged_nodes << ' '
     << r.repair.unexplained_pairs << "\ncrossing_links";
  for(const auto& c : r.crossing_links) os << ' ' << c.first << '-' << c.second;
  os << "\nrefined " << r.refined;
  if(r.refined)
    os << "\nrefinement " << r.refinement.iterations << ' ' << r.refinement.converged << ' '
       << r.refinement.initial_min_angle << ' ' << r.refinement.min_angle << ' ' << r.refinement.back_offs << ' ' << r.refinement.restored_states;
  os << "\nmin_angle " << r.validation.min_triangle_angle << "\nvalid " << r.validation.valid();
  for(const auto* a : {&r.initial_accuracy, &r.accuracy})
    for(const auto* s : {&a->mesh_to_ideal_rel, &a->ideal_to_mesh_rel})
      os << "\naccuracy " << s->mean << ' ' << s->p95 << ' ' << s->max;
  os << '\n';
}

void run(const std::string& name, const CGAL_tubes::Centerline_input<K>& in, const std::string& dir)
{
  const auto start = std::chrono::steady_clock::now();
  Mesh simplex, triangles;
  // The library's defaults, which are the command line's.
  const auto r = CGAL_tubes::make_tube_mesh(in.graph, simplex, triangles, CGAL_tubes::parameters::roots(in.roots));
  write_off(simplex, dir + "/" + name + ".off");
  write_off(triangles, dir + "/" + name + ".tri.off");
  write_figures(r, dir + "/" + name + ".txt");
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::cout << name << '\t' << CGAL_tubes::to_string(r.status) << '\t' << r.vertices << '\t' << s << " s" << std::endl;
}

} // namespace

int main(int argc, char** argv)
{
  if(argc < 2)
  {
    std::cerr << "usage: regression_meshes OUT_DIR [--random=N] [--only=NAME] [files...]\n";
    return 1;
  }
  const std::string dir = argv[1];
  int random = 200;
  std::string only;
  std::vector<std::string> files;
  for(int i = 2; i < argc; ++i)
  {
    const std::string arg = argv[i];
    if(arg.rfind("--random=", 0) == 0) random = std::atoi(arg.c_str() + 9);
    else if(arg.rfind("--only=", 0) == 0) only = arg.substr(7);
    else files.push_back(arg);
  }
  std::filesystem::create_directories(dir);
  std::vector<std::string> names = fixtures::names();
  for(int seed = 1; seed <= random; ++seed) names.push_back("random_" + std::to_string(seed));
  for(const auto& n : names)
    if(only.empty() || only == n) run(n, fixtures::make<K>(n), dir);
  for(const std::string& file : files)
  {
    const std::string name = std::filesystem::path(file).filename().string();
    if(!only.empty() && only != name) continue;
    try
    {
      run(name, CGAL_tubes::IO::read_centerline<K>(file), dir);
    }
    catch(const std::exception& e)
    {
      std::ofstream(dir + "/" + name + ".txt") << "error " << e.what() << '\n';
      std::cout << name << "\terror" << std::endl;
    }
  }
  return 0;
}
