// Copyright (c) 2026 CGAL_tubes developers.
// SPDX-License-Identifier: GPL-3.0-or-later
// Runs the whole pipeline (thinning, initial mesh, refinement, validation, accuracy) on every
// fixture of test/fixtures.h, on random_1..random_20, and on each centerline file given on the
// command line. Prints one tab-separated line per input under a header line; lines starting with
// '#' are comments. Usage: [--repeat=N] [--iterations=N] [--resolution=compact|fine] [files...]
// Default parameters (`tube_meshing_preset`) with `--iterations` refinement iterations at most
// (default 0 here: stage 1 only, as the tables of doc/benchmarks.md; the library's and the command
// line's default is 100). With refinement the line also
// holds the accuracy before it, its iterations and convergence, and the minimum triangle angle
// before and after it.
// Each input is meshed N times (default 3) and every time is the minimum over the N runs, since
// the machine may be shared; the other figures are deterministic. Peak RSS is the process's VmHWM
// after the input (the running maximum over all inputs so far, not the input's own peak).

#include "fixtures.h"

#include <CGAL_tubes/IO/read_centerline.h>
#include <CGAL_tubes/make_tube_mesh.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Mesh = CGAL::Surface_mesh<K::Point_3>;

namespace {

long peak_rss_kb()
{
  std::ifstream in("/proc/self/status");
  std::string line;
  while(std::getline(in, line))
    if(line.rfind("VmHWM:", 0) == 0) return std::stol(line.substr(6));
  return -1;
}

double timing(const CGAL_tubes::Tube_meshing_report& r, const std::string& key)
{
  const auto it = r.timings_ms.find(key);
  return it == r.timings_ms.end() ? 0.0 : it->second;
}

void run(const std::string& name, const CGAL_tubes::Centerline_input<K>& in, int repeat,
         const CGAL_tubes::Tube_meshing_parameters& parameters)
{
  std::cout << name << '\t' << boost::num_vertices(in.graph) << '\t' << std::flush;
  try
  {
    const auto topology = CGAL_tubes::make_centerline_topology(in.graph, CGAL_tubes::centerline_point_map(in.graph),
                                                               CGAL_tubes::centerline_radius_map(in.graph), in.roots);
    CGAL_tubes::Tube_meshing_report r;
    const std::vector<std::string> keys = {"thinning", "initial_mesh", "refinement", "validation", "accuracy", "total"};
    std::vector<double> best(keys.size(), 1e300);
    for(int i = 0; i < repeat; ++i)
    {
      Mesh simplex, triangles;
      r = CGAL_tubes::make_tube_mesh(topology, simplex, triangles, CGAL_tubes::parameters::meshing_parameters(parameters));
      for(std::size_t k = 0; k < keys.size(); ++k) best[k] = std::min(best[k], timing(r, keys[k]));
    }
    const auto& a = r.accuracy;
    std::cout << r.links << '\t' << r.thinning.samples_after << '\t' << r.vertices << '\t' << r.triangles << '\t'
              << CGAL_tubes::to_string(r.status);
    for(double t : best) std::cout << '\t' << t;
    if(r.has_accuracy)
      for(const auto* s : {&a.mesh_to_ideal_rel, &a.ideal_to_mesh_rel}) std::cout << '\t' << s->mean << '\t' << s->p95 << '\t' << s->max;
    else
      std::cout << "\t-\t-\t-\t-\t-\t-";
    const auto& a0 = r.initial_accuracy;
    if(r.has_initial_accuracy)
      std::cout << '\t' << std::max(a0.mesh_to_ideal_rel.mean, a0.ideal_to_mesh_rel.mean) << '\t'
                << std::max(a0.mesh_to_ideal_rel.p95, a0.ideal_to_mesh_rel.p95) << '\t' << a0.max_rel();
    else
      std::cout << "\t-\t-\t-";
    if(r.refined)
      std::cout << '\t' << r.refinement.iterations << '\t' << (r.refinement.converged ? "yes" : "no") << '\t'
                << r.initial_min_triangle_angle << '\t' << r.validation.min_triangle_angle;
    else
      std::cout << "\t0\t-\t-\t" << r.validation.min_triangle_angle;
  }
  catch(const std::exception& e)
  {
    std::cout << "-\t-\t-\t-\texception\t-\t-\t-\t-\t-\t-\t-\t-\t-\t-\t-\t-\t-\t-\t-\t-\t-\t-\t-";
    std::cerr << name << ": " << e.what() << "\n";
  }
  std::cout << '\t' << peak_rss_kb() << std::endl;
}

} // namespace

int main(int argc, char** argv)
{
  int repeat = 3;
  std::size_t iterations = 0;
  std::string resolution = "compact";
  std::vector<std::string> files;
  for(int i = 1; i < argc; ++i)
  {
    const std::string arg = argv[i];
    if(arg.rfind("--repeat=", 0) == 0) repeat = std::max(1, std::atoi(arg.c_str() + 9));
    else if(arg.rfind("--iterations=", 0) == 0) iterations = std::size_t(std::max(0, std::atoi(arg.c_str() + 13)));
    else if(arg.rfind("--resolution=", 0) == 0) resolution = arg.substr(13);
    else files.push_back(arg);
  }
  CGAL_tubes::Tube_meshing_parameters parameters = CGAL_tubes::tube_meshing_preset(resolution);
  parameters.refinement.iterations = iterations;
  std::cout << "# bench_furcation_suite: Tube_meshing_parameters of the '" << resolution << "' preset, refinement "
            << iterations << " iterations at most, times in ms (best of " << repeat
            << "), accuracy relative to the local radius (m2i: mesh to ideal, i2m: ideal to mesh; init_*: the larger"
               " direction before refinement), min angles in degrees\n"
            << "name\tsamples\tlinks\tkept\tvertices\ttriangles\tstatus\tthinning_ms\tinitial_mesh_ms\trefinement_ms"
               "\tvalidation_ms\taccuracy_ms\ttotal_ms\tm2i_mean_rel\tm2i_p95_rel\tm2i_max_rel\ti2m_mean_rel\ti2m_p95_rel"
               "\ti2m_max_rel\tinit_mean_rel\tinit_p95_rel\tinit_max_rel\titerations\tconverged\tinit_min_angle"
               "\tmin_angle\tpeak_rss_kb\n";
  std::vector<std::string> names = fixtures::names();
  for(int seed = 1; seed <= 20; ++seed) names.push_back("random_" + std::to_string(seed));
  for(const auto& n : names) run(n, fixtures::make<K>(n), repeat, parameters);
  for(const std::string& file : files)
  {
    try
    {
      const auto in = CGAL_tubes::IO::read_centerline<K>(file);
      run(file, in, repeat, parameters);
    }
    catch(const std::exception& e)
    {
      std::cerr << e.what() << "\n";
      std::cout << file << "\t-\t-\t-\t-\t-\tread_error\t-\t-\t-\t-\t-\t-\t-\t-\t-\t-\t-\t-\t-\t-\t-\t-\t-\t-\t-\t"
                << peak_rss_kb() << std::endl;
    }
  }
  return 0;
}
