// Copyright (c) 2026 CGAL_tubes developers.
// SPDX-License-Identifier: GPL-3.0-or-later
// The benchmark suite of issue 15, one subcommand per part (run_benchmarks.sh runs them all):
//   table2 [--full] --csv=FILE
//       The paper's Table 2 (Bornik et al. 2005): the `ds1` fixture (8 branches, 64 samples) and a
//       DS2-scale Murray tree (693 branches, 2680 samples, seed 1), refined at most the paper's
//       iteration counts (40, 10). With --full, DS2 also end to end as the command line runs it:
//       SWC read, defaults (100 iterations at most), OFF written.
//   furcations --cases=N [--seed=S] --csv=FILE
//       N furcation cases by Latin hypercube over order 2-16, angle 5-175 degrees, child/parent
//       radius ratio 0.05-1, distance between the two furcations 0.2-5 parent radii (bench_trees.h),
//       each meshed with the defaults; invalid outputs are printed loudly; a summary at the end.
//       --only=I runs case I alone, --swc=FILE also writes its input (to rerun it with the CLI).
//   scaling --branches=N [--samples-per-branch=4] [--iterations=0] [--seed=1] --csv=FILE
//       One random Murray tree in this process (run one size per process: the peak RSS is the
//       process's, getrusage ru_maxrss); appends one row to FILE (the header when FILE is new).
//   swc --branches=N --samples=S [--seed=1]
//       Writes that Murray tree as SWC on stdout (to time the command line on it).
// Times are single runs in ms from Tube_meshing_report::timings_ms (the machine may be shared);
// accuracy is relative to the local radius (Tube_accuracy.h), in the larger of both directions
// where one figure is given.

#include "bench_trees.h"

#include <CGAL_tubes/IO/read_centerline.h>
#include <CGAL_tubes/make_tube_mesh.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/IO/polygon_mesh_io.h>
#include <CGAL/Surface_mesh.h>

#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Mesh = CGAL::Surface_mesh<K::Point_3>;
using Clock = std::chrono::steady_clock;

namespace {

long peak_rss_kb()
{
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss; // kB on Linux
}

double ms_since(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

double timing(const CGAL_tubes::Tube_meshing_report& r, const std::string& key)
{
  const auto it = r.timings_ms.find(key);
  return it == r.timings_ms.end() ? 0.0 : it->second;
}

std::string option(int argc, char** argv, const std::string& name, const std::string& fallback)
{
  const std::string prefix = "--" + name + "=";
  for(int i = 2; i < argc; ++i)
    if(std::string(argv[i]).rfind(prefix, 0) == 0) return std::string(argv[i]).substr(prefix.size());
  return fallback;
}
bool flag(int argc, char** argv, const std::string& name)
{
  for(int i = 2; i < argc; ++i)
    if(std::string(argv[i]) == "--" + name) return true;
  return false;
}

CGAL_tubes::Centerline_topology<K> topology_of(const CGAL_tubes::Centerline_input<K>& in)
{
  return CGAL_tubes::make_centerline_topology(in.graph, CGAL_tubes::centerline_point_map(in.graph),
                                              CGAL_tubes::centerline_radius_map(in.graph), in.roots);
}

// Accuracy columns shared by every CSV: both directions' mean, p95, max (relative).
const char* accuracy_header = "m2i_mean_rel,m2i_p95_rel,m2i_max_rel,i2m_mean_rel,i2m_p95_rel,i2m_max_rel";
void write_accuracy(std::ostream& os, const CGAL_tubes::Tube_meshing_report& r)
{
  const auto& a = r.accuracy;
  if(!r.has_accuracy) { os << ",,,,,"; return; }
  os << a.mesh_to_ideal_rel.mean << ',' << a.mesh_to_ideal_rel.p95 << ',' << a.mesh_to_ideal_rel.max << ','
     << a.ideal_to_mesh_rel.mean << ',' << a.ideal_to_mesh_rel.p95 << ',' << a.ideal_to_mesh_rel.max;
}

const char* timings_header = "thinning_ms,initial_mesh_ms,refinement_ms,validation_ms,accuracy_ms,total_ms";
void write_timings(std::ostream& os, const CGAL_tubes::Tube_meshing_report& r)
{
  os << timing(r, "thinning") << ',' << timing(r, "initial_mesh") << ',' << timing(r, "refinement") << ','
     << timing(r, "validation") << ',' << timing(r, "accuracy") << ',' << timing(r, "total");
}

void write_swc(std::ostream& os, const fixtures::Fixture<K>& f)
{
  os.precision(17);
  for(std::size_t v = 0; v < f.parents.size(); ++v)
  {
    const auto& s = f.graph[v];
    os << v + 1 << " 3 " << s.point.x() << ' ' << s.point.y() << ' ' << s.point.z() << ' ' << s.radius << ' '
       << (f.parents[v] == fixtures::Fixture<K>::none ? -1 : (long long)(f.parents[v] + 1)) << '\n';
  }
}

// ---- table2 ---------------------------------------------------------------------------------

struct Paper_row { const char* name; int vertices, polygons, t_i, t_r, n; };

void table2_row(std::ostream& csv, const std::string& name, const std::string& run, const CGAL_tubes::Centerline_input<K>& in,
                std::size_t max_iterations, const Paper_row& paper, double end_to_end_ms)
{
  CGAL_tubes::Tube_meshing_parameters p;
  p.refinement.iterations = max_iterations;
  Mesh simplex, triangles;
  const auto r = CGAL_tubes::make_tube_mesh(topology_of(in), simplex, triangles, CGAL_tubes::parameters::meshing_parameters(p));
  const std::size_t it = r.refinement.iterations;
  std::vector<double> t;
  for(const auto& s : r.refinement.stats) t.push_back(s.time_ms);
  std::sort(t.begin(), t.end());
  const double t_i = timing(r, "thinning") + timing(r, "initial_mesh");
  const double t_r = it ? timing(r, "refinement") / double(it) : 0.0;
  csv << name << ',' << run << ',' << r.links << ',' << boost::num_vertices(in.graph) << ',' << r.thinning.samples_after << ','
      << r.vertices << ',' << r.faces << ',' << r.triangles << ',' << CGAL_tubes::to_string(r.status) << ',' << max_iterations
      << ',' << it << ',' << (r.refinement.converged ? "yes" : "no") << ',' << t_i << ',' << t_r << ','
      << (t.empty() ? 0.0 : t[t.size() / 2]) << ',' << (r.vertices && it ? t_r * 1e4 / double(r.vertices) : 0.0) << ',';
  write_timings(csv, r);
  csv << ',' << end_to_end_ms << ',';
  write_accuracy(csv, r);
  csv << ',' << r.validation.min_triangle_angle << ',' << peak_rss_kb() << ',' << paper.vertices << ','
      << paper.polygons << ',' << paper.t_i << ',' << paper.t_r << ',' << paper.n << std::endl;
  std::cout << name << " (" << run << "): " << r.vertices << " vertices (paper " << paper.vertices << "), " << r.faces
            << " polygons / " << r.triangles << " triangles (paper " << paper.polygons << "), t_i " << t_i << " ms (paper "
            << paper.t_i << "), t_r " << t_r << " ms (paper " << paper.t_r << "), " << it << " iterations (paper " << paper.n
            << "), " << CGAL_tubes::to_string(r.status) << std::endl;
}

// End to end as the command line does it: read the SWC, mesh with the defaults, write the OFF.
double end_to_end_ms(const fixtures::Fixture<K>& f, const std::string& stem)
{
  const std::string swc = stem + ".swc", off = stem + ".off";
  {
    std::ofstream os(swc);
    write_swc(os, f);
  }
  const auto t0 = Clock::now();
  const auto in = CGAL_tubes::IO::read_centerline<K>(swc);
  Mesh simplex, triangles;
  const auto r = CGAL_tubes::make_tube_mesh(topology_of(in), simplex, triangles);
  CGAL::IO::write_polygon_mesh(off, triangles, CGAL::parameters::stream_precision(17));
  const double ms = ms_since(t0);
  std::cout << "DS2-scale end to end (read SWC, defaults, write OFF): " << ms << " ms, " << CGAL_tubes::to_string(r.status)
            << ", " << r.refinement.iterations << " iterations" << std::endl;
  std::remove(swc.c_str());
  std::remove(off.c_str());
  return ms;
}

int table2(int argc, char** argv)
{
  std::ofstream csv(option(argc, argv, "csv", "table2.csv"));
  csv << "dataset,run,branches,samples,kept,vertices,polygons,triangles,status,max_iterations,iterations,converged,"
         "t_i_ms,t_r_ms,median_iteration_ms,t_r_ms_per_10k_vertices,"
      << timings_header << ",end_to_end_ms," << accuracy_header
      << ",min_angle,peak_rss_kb,paper_vertices,paper_polygons,paper_t_i_ms,paper_t_r_ms,paper_n\n";
  const Paper_row ds1{"DS1", 950, 477, 28, 25, 40}, ds2{"DS2", 24199, 48394, 527, 1738, 10};
  table2_row(csv, "DS1-like (ds1 fixture)", "paper_n", fixtures::make<K>("ds1"), 40, ds1, 0);
  const auto tree = bench::murray_tree<K>(693, 2680, 1);
  table2_row(csv, "DS2-scale (murray 693 branches seed 1)", "paper_n", tree, 10, ds2, 0);
  if(flag(argc, argv, "full"))
  {
    const double e2e = end_to_end_ms(tree, option(argc, argv, "tmp", "ds2_end_to_end"));
    table2_row(csv, "DS2-scale (murray 693 branches seed 1)", "cli_defaults", tree, 100, ds2, e2e);
  }
  return 0;
}

// ---- furcations -----------------------------------------------------------------------------

struct Furcation_totals
{
  std::size_t cases = 0, valid = 0, overlapping = 0, valid_of_clean = 0, clean = 0;
  double worst_mean = 0, worst_p95 = 0, worst_max = 0, min_angle = 180, sum_mean = 0;
  std::string worst_case;
};

int furcations(int argc, char** argv)
{
  const std::size_t n = std::size_t(std::atoi(option(argc, argv, "cases", "30").c_str()));
  const unsigned seed = unsigned(std::atoi(option(argc, argv, "seed", "1").c_str()));
  std::ofstream csv(option(argc, argv, "csv", "furcations.csv"));
  csv << "case,order,angle_deg,ratio,distance,overlapping_input,samples,vertices,triangles,status,output,valid,"
      << accuracy_header << ",mean_rel,p95_rel,max_rel,min_angle,iterations,converged,total_ms\n";
  Furcation_totals s;
  const auto cases = bench::furcation_cases(n, seed);
  const std::string only = option(argc, argv, "only", "");
  for(std::size_t i = 0; i < cases.size(); ++i)
  {
    if(!only.empty() && std::to_string(i) != only) continue;
    const auto& c = cases[i];
    bool overlapping = false;
    const auto f = bench::furcation_case<K>(c, &overlapping);
    if(!option(argc, argv, "swc", "").empty())
    {
      std::ofstream os(option(argc, argv, "swc", ""));
      write_swc(os, f);
    }
    Mesh simplex, triangles;
    CGAL_tubes::Tube_meshing_report r;
    std::string failure;
    const auto t0 = Clock::now();
    try { r = CGAL_tubes::make_tube_mesh(topology_of(f), simplex, triangles); }
    catch(const std::exception& e) { failure = e.what(); }
    const double ms = failure.empty() ? timing(r, "total") : ms_since(t0);
    const bool valid = failure.empty() && r.valid();
    const auto& a = r.accuracy;
    const double mean = std::max(a.mesh_to_ideal_rel.mean, a.ideal_to_mesh_rel.mean);
    const double p95 = std::max(a.mesh_to_ideal_rel.p95, a.ideal_to_mesh_rel.p95);
    csv << i << ',' << c.order << ',' << c.angle_deg << ',' << c.ratio << ',' << c.distance << ','
        << (overlapping ? "yes" : "no") << ',' << boost::num_vertices(f.graph) << ',' << r.vertices << ',' << r.triangles
        << ',' << (failure.empty() ? CGAL_tubes::to_string(r.status) : "exception") << ',' << r.output << ','
        << (valid ? "yes" : "no") << ',';
    write_accuracy(csv, r);
    csv << ',' << mean << ',' << p95 << ',' << a.max_rel() << ',' << r.validation.min_triangle_angle << ','
        << r.refinement.iterations << ',' << (r.refinement.converged ? "yes" : "no") << ',' << ms << std::endl;
    ++s.cases;
    s.overlapping += overlapping;
    s.clean += !overlapping;
    if(!valid)
    {
      std::cout << "!!!!! INVALID furcation case " << i << " (order " << c.order << ", angle " << c.angle_deg << " deg, ratio "
                << c.ratio << ", distance " << c.distance << (overlapping ? ", input overlaps itself" : "")
                << "): status " << (failure.empty() ? CGAL_tubes::to_string(r.status) : "exception") << ": "
                << (failure.empty() ? r.message : failure) << std::endl;
      continue;
    }
    ++s.valid;
    s.valid_of_clean += !overlapping;
    s.sum_mean += mean;
    if(mean > s.worst_mean) { s.worst_mean = mean; s.worst_case = std::to_string(i); }
    s.worst_p95 = std::max(s.worst_p95, p95);
    s.worst_max = std::max(s.worst_max, a.max_rel());
    s.min_angle = std::min(s.min_angle, r.validation.min_triangle_angle);
  }
  std::cout << "furcation suite: " << s.valid << " of " << s.cases << " valid (" << s.valid_of_clean << " of " << s.clean
            << " whose input does not overlap itself; " << s.overlapping << " overlap); over the valid ones: mean deviation avg "
            << (s.valid ? s.sum_mean / double(s.valid) : 0.0) << ", worst " << s.worst_mean << " (case " << s.worst_case
            << "), worst p95 " << s.worst_p95 << ", worst max " << s.worst_max << ", min angle " << s.min_angle << " deg"
            << std::endl;
  return 0;
}

// ---- scaling --------------------------------------------------------------------------------

int scaling(int argc, char** argv)
{
  const std::size_t branches = std::size_t(std::atol(option(argc, argv, "branches", "100").c_str()));
  const double per = std::atof(option(argc, argv, "samples-per-branch", "4").c_str());
  const std::size_t iterations = std::size_t(std::atol(option(argc, argv, "iterations", "0").c_str()));
  const unsigned seed = unsigned(std::atoi(option(argc, argv, "seed", "1").c_str()));
  const std::string path = option(argc, argv, "csv", "scaling.csv");
  const bool fresh = !std::ifstream(path).good();
  std::ofstream csv(path, std::ios::app);
  if(fresh)
    csv << "branches_asked,branches,samples,kept,vertices,triangles,status,iterations,generate_ms," << timings_header
        << ',' << accuracy_header << ",peak_rss_kb\n";
  const auto t0 = Clock::now();
  const auto f = bench::murray_tree<K>(branches, std::size_t(per * double(branches)), seed);
  const double generate = ms_since(t0);
  std::cout << "scaling: " << f.expected.links << " branches, " << boost::num_vertices(f.graph) << " samples generated in "
            << generate << " ms" << std::endl;
  CGAL_tubes::Tube_meshing_parameters p;
  p.refinement.iterations = iterations;
  Mesh simplex, triangles;
  const auto r = CGAL_tubes::make_tube_mesh(topology_of(f), simplex, triangles, CGAL_tubes::parameters::meshing_parameters(p));
  csv << branches << ',' << r.links << ',' << boost::num_vertices(f.graph) << ',' << r.thinning.samples_after << ','
      << r.vertices << ',' << r.triangles << ',' << CGAL_tubes::to_string(r.status) << ',' << r.refinement.iterations << ','
      << generate << ',';
  write_timings(csv, r);
  csv << ',';
  write_accuracy(csv, r);
  csv << ',' << peak_rss_kb() << std::endl;
  std::cout << "scaling " << branches << ": " << CGAL_tubes::to_string(r.status) << ", " << r.vertices << " vertices, total "
            << timing(r, "total") << " ms, peak RSS " << peak_rss_kb() / 1024 << " MiB" << std::endl;
  if(!r.valid()) std::cout << "!!!!! scaling " << branches << " NOT VALID: " << r.message << std::endl;
  return 0;
}

int swc(int argc, char** argv)
{
  const std::size_t branches = std::size_t(std::atol(option(argc, argv, "branches", "693").c_str()));
  const std::size_t samples = std::size_t(std::atol(option(argc, argv, "samples", "2680").c_str()));
  write_swc(std::cout, bench::murray_tree<K>(branches, samples, unsigned(std::atoi(option(argc, argv, "seed", "1").c_str()))));
  return 0;
}

} // namespace

int main(int argc, char** argv)
{
  const std::string command = argc > 1 ? argv[1] : "";
  try
  {
    if(command == "table2") return table2(argc, argv);
    if(command == "furcations") return furcations(argc, argv);
    if(command == "scaling") return scaling(argc, argv);
    if(command == "swc") return swc(argc, argv);
  }
  catch(const std::exception& e)
  {
    std::cerr << "bench_tubes " << command << ": " << e.what() << "\n";
    return 1;
  }
  std::cerr << "usage: bench_tubes table2|furcations|scaling|swc [--option=value...] (see the source's header)\n";
  return 2;
}
