// Copyright (c) 2026 CGAL_tubes developers.
// SPDX-License-Identifier: GPL-3.0-or-later
// Stage 2 (paper 3.3) cost and effect: for a few fixtures, two weight configurations and 10, 20,
// 40 refinement iterations, prints one tab-separated line per run: wall time per iteration (and
// normalised per 10k vertices), and the accuracy against the ideal surface before and after
// refinement. Configurations: `pipeline` = Refinement_parameters(), the library's defaults (data-led,
// alpha 0, beta 0.5, gamma 0.4, keep_min_angle); `delingette` = the generic model's weights (alpha
// 0.5, beta 0.2, gamma 0.65, no keep_min_angle; called `refinement_defaults` before they stopped
// being the defaults). Both use the pipeline's external force (the surface fit along the normal),
// as make_tube_mesh.h sets it up.
// Usage: [--repeat=N] [fixture names...] (default y_symmetric furcation8 ds1 random_3). Each
// configuration runs N times (default 3); times are the minimum over the runs (shared machines),
// the other figures are deterministic.

#include "fixtures.h"

#include <CGAL_tubes/make_tube_mesh.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>

#include <algorithm>
#include <cstdlib>
#include <iostream>
#include <string>
#include <vector>

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Mesh = CGAL::Surface_mesh<K::Point_3>;

int main(int argc, char** argv)
{
  int repeat = 3;
  std::vector<std::string> names;
  for(int i = 1; i < argc; ++i)
  {
    const std::string arg = argv[i];
    if(arg.rfind("--repeat=", 0) == 0) repeat = std::max(1, std::atoi(arg.c_str() + 9));
    else names.push_back(arg);
  }
  if(names.empty()) names = {"y_symmetric", "furcation8", "ds1", "random_3"};
  const CGAL_tubes::Tube_meshing_parameters pipeline_defaults;
  // Delingette's weights for a generic deformable model (Refinement_parameters documents them).
  CGAL_tubes::Refinement_parameters delingette;
  delingette.alpha = 0.5;
  delingette.beta = 0.2;
  delingette.gamma = 0.65;
  delingette.keep_min_angle = false;
  std::cout << "# bench_refinement: default Tube_meshing_parameters except refinement.iterations (config pipeline: alpha "
            << pipeline_defaults.refinement.alpha << ", beta " << pipeline_defaults.refinement.beta
            << ") or Delingette's weights (config delingette: alpha "
            << delingette.alpha << ", beta " << delingette.beta
            << "); external force normal only = " << (pipeline_defaults.external_force_normal_only ? "yes" : "no")
            << ", surface fit = " << (pipeline_defaults.fit_surface ? "yes" : "no") << "; times in ms, best of " << repeat
            << "; "
               "mean_rel/max_rel = larger of both directions, relative to the local radius\n"
            << "name\tconfig\tvertices\titerations\titerations_run\tconverged\tback_offs\tstatus\tinitial_mesh_ms"
               "\trefinement_ms\tms_per_iteration\tms_per_iteration_per_10k_vertices\tmedian_iteration_ms"
               "\tinitial_mean_rel\tinitial_max_rel\trefined_mean_rel\trefined_max_rel\n";
  for(const auto& name : names)
  {
    const auto f = fixtures::make<K>(name);
    const auto topology = CGAL_tubes::make_centerline_topology(f.graph, CGAL_tubes::centerline_point_map(f.graph),
                                                               CGAL_tubes::centerline_radius_map(f.graph), f.roots);
    for(const std::string config : {"pipeline", "delingette"})
    for(std::size_t iterations : {10, 20, 40})
    {
      CGAL_tubes::Tube_meshing_parameters p;
      if(config == "delingette") p.refinement = delingette;
      p.refinement.iterations = iterations;
      CGAL_tubes::Tube_meshing_report r;
      double total = 1e300, initial = 1e300, median = 1e300;
      for(int i = 0; i < repeat; ++i)
      {
        Mesh simplex, triangles;
        r = CGAL_tubes::make_tube_mesh(topology, simplex, triangles, p);
        total = std::min(total, r.timings_ms.at("refinement"));
        initial = std::min(initial, r.timings_ms.at("initial_mesh"));
        std::vector<double> t;
        for(const auto& s : r.refinement.stats) t.push_back(s.time_ms);
        std::sort(t.begin(), t.end());
        median = std::min(median, t.empty() ? 0.0 : t[t.size() / 2]);
      }
      const std::size_t run = r.refinement.iterations;
      const double per = run ? total / double(run) : 0.0;
      std::cout << name << '\t' << config << '\t' << r.vertices << '\t' << iterations << '\t' << run << '\t'
                << (r.refinement.converged ? "yes" : "no") << '\t' << r.refinement.back_offs << '\t'
                << CGAL_tubes::to_string(r.status) << '\t' << initial << '\t' << total << '\t'
                << per << '\t' << (r.vertices ? per * 10000.0 / double(r.vertices) : 0.0) << '\t'
                << median << '\t' << r.initial_accuracy.mean_rel() << '\t'
                << r.initial_accuracy.max_rel() << '\t' << r.accuracy.mean_rel() << '\t' << r.accuracy.max_rel()
                << std::endl;
    }
  }
  return 0;
}
