// Copyright (c) 2026 CGAL_tubes developers.
// SPDX-License-Identifier: GPL-3.0-or-later
// The time of the ideal union's genus (internal/union_topology.h) on centerline files, without
// the size cap: per file the balls, the genera at both radius scales, certain or not, and the
// wall time. The union's genus check of the command line runs the same computation
// (`timings_ms.union_topology` of its report).
// With --reference, each scale is also computed through CGAL's Fixed_alpha_shape_3
// (test/alpha_shape_reference.h) and both the times and the counts are compared.
// With --scales=S1,S2,... (e.g. 0.90,0.95,1.00,1.05,1.10) each file's ideal union is also computed
// with every radius multiplied by each S (no cap), and the total genus and the time per scale are
// printed: how far the ideal genus moves with the radii, i.e. what a rule "the output's genus must lie
// within the ideal genera over a range of scales" would accept, and what it would cost.
// usage: bench_union_topology [--reference] [--scales=S1,S2,...] FILE...

#include <CGAL_tubes/Centerline_topology.h>
#include <CGAL_tubes/IO/read_centerline.h>
#include <CGAL_tubes/internal/union_topology.h>

#include "alpha_shape_reference.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <chrono>
#include <cstdio>
#include <exception>
#include <iostream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

int main(int argc, char** argv)
{
  using K = CGAL::Exact_predicates_inexact_constructions_kernel;
  if(argc < 2)
  {
    std::cerr << "usage: bench_union_topology FILE...\n";
    return 2;
  }
  auto genera_text = [](const std::vector<long long>& g) {
    long long sum = 0;
    for(long long x : g) sum += x;
    std::string s = std::to_string(sum) + " (" + std::to_string(g.size()) + " components)";
    return s;
  };
  std::printf("%-70s %9s %6s %22s %22s %8s %10s\n", "file", "balls", "voids", "genus x0.99", "genus x1.01", "certain",
              "ms");
  bool reference = false;
  std::vector<double> scales;
  for(int i = 1; i < argc; ++i)
  {
    if(std::string(argv[i]) == "--reference")
    {
      reference = true;
      continue;
    }
    if(std::string(argv[i]).rfind("--scales=", 0) == 0)
    {
      std::istringstream list(std::string(argv[i]).substr(9));
      scales.clear();
      for(std::string item; std::getline(list, item, ',');) scales.push_back(std::stod(item));
      continue;
    }
    try
    {
      const auto in = CGAL_tubes::IO::read_centerline<K>(argv[i]);
      const auto& g = in.graph;
      const auto topo = CGAL_tubes::make_centerline_topology(g, CGAL_tubes::centerline_point_map(g),
                                                             CGAL_tubes::centerline_radius_map(g), in.roots);
      const auto t0 = std::chrono::steady_clock::now();
      const auto r = CGAL_tubes::internal::ideal_union_topology(topo, 0.01, 0.2, std::numeric_limits<std::size_t>::max());
      const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
      std::printf("%-70s %9zu %6zu %22s %22s %8s %10.0f\n", argv[i], r.balls, r.voids, genera_text(r.genera).c_str(),
                  genera_text(r.genera_larger).c_str(), r.certain ? "yes" : "no", ms);
      if(!r.note.empty()) std::printf("  note: %s\n", r.note.c_str());
      for(double scale : scales)
      {
        const auto s0 = std::chrono::steady_clock::now();
        const auto u = CGAL_tubes::internal::ball_union_topology(CGAL_tubes::internal::ideal_surface_balls(topo, scale, 0.2, 20000));
        const double ms_scale = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - s0).count();
        std::printf("  scale %.3f: genus %s, %zu voids, %.0f ms\n", scale, genera_text(u.genera).c_str(), u.voids, ms_scale);
        std::fflush(stdout);
      }
      if(reference)
        for(double scale : {0.99, 1.01})
        {
          const auto balls = CGAL_tubes::internal::ideal_surface_balls(topo, scale, 0.2, 20000);
          auto s0 = std::chrono::steady_clock::now();
          const auto direct = CGAL_tubes::internal::ball_union_topology(balls);
          const double ms_direct = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - s0).count();
          s0 = std::chrono::steady_clock::now();
          const auto unfilled = CGAL_tubes::internal::ball_union_topology(balls, false);
          const double ms_unfilled = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - s0).count();
          std::printf("  scale %.2f: with %zu filling points %.0f ms, %zu cells; without %.0f ms, %zu cells; genus %s / %s\n",
                      scale, direct.fillers, ms_direct, direct.cells, ms_unfilled, unfilled.cells,
                      genera_text(direct.genera).c_str(), genera_text(unfilled.genera).c_str());
          s0 = std::chrono::steady_clock::now();
          const auto ref = test_reference::ball_union_topology_by_fixed_alpha_shape(balls);
          const double ms_ref = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - s0).count();
          const bool same = direct.genera == ref.genera && direct.vertices + 4 == ref.vertices && direct.voids == ref.voids &&
                            unfilled.genera == ref.genera && unfilled.cells == ref.cells;
          std::printf("  scale %.2f: direct %.0f ms, Fixed_alpha_shape_3 %.0f ms; genus %s / %s, vertices %zu / %zu, "
                      "cells %zu / %zu, voids %zu / %zu: %s\n",
                      scale, ms_direct, ms_ref, genera_text(direct.genera).c_str(), genera_text(ref.genera).c_str(),
                      direct.vertices, ref.vertices, direct.cells, ref.cells, direct.voids, ref.voids,
                      same ? "same" : "DIFFERENT");
        }
      std::fflush(stdout);
    }
    catch(const std::exception& e)
    {
      std::printf("%-70s error: %s\n", argv[i], e.what());
    }
  }
  return 0;
}
