// Copyright (c) 2026 CGAL_tubes developers.
// SPDX-License-Identifier: GPL-3.0-or-later
// What CGAL's general-purpose surface meshers give on the same ideal surface (the union of round
// cones, Ideal_tube_surface.h), measured with our own accuracy code (both ways, relative to the
// local radius), beside our pipeline:
//   ours        make_tube_mesh with the defaults at the compact and at the fine preset;
//   mesh_3      CGAL::make_mesh_3 on the implicit domain of the union's signed distance, facet size
//               c times the local radius and facet distance c/20 times it (a sizing field, so it is
//               graded like ours), facet angle 25 degrees; the boundary facets are the surface;
//   alpha_wrap  CGAL::alpha_wrap_3 on points sampled uniformly on that surface (10 per alpha^2 of
//               area), alpha c times the smallest radius, offset alpha / 30 (CGAL's default ratio).
// One CSV row per run: fixture, method, parameter c, vertices, triangles, closed, time (the
// meshing, without our validation or accuracy), accuracy. Usage:
//   bench_baselines [--quick] --csv=FILE [fixture names or centerline files...]
// (default fixtures: ds1 y_symmetric furcation6; --quick: fewer sizes per method).

#include "fixtures.h"

#include <CGAL_tubes/IO/read_centerline.h>
#include <CGAL_tubes/Ideal_tube_surface.h>
#include <CGAL_tubes/accuracy.h>
#include <CGAL_tubes/make_tube_mesh.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Labeled_mesh_domain_3.h>
#include <CGAL/Mesh_complex_3_in_triangulation_3.h>
#include <CGAL/Mesh_criteria_3.h>
#include <CGAL/Mesh_triangulation_3.h>
#include <CGAL/Polygon_mesh_processing/measure.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/alpha_wrap_3.h>
#include <CGAL/boost/graph/helpers.h>
#include <CGAL/facets_in_complex_3_to_triangle_mesh.h>
#include <CGAL/make_mesh_3.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <functional>
#include <iostream>
#include <string>
#include <vector>

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Mesh = CGAL::Surface_mesh<K::Point_3>;
using Ideal = CGAL_tubes::Ideal_tube_surface<K>;
using Clock = std::chrono::steady_clock;

using Domain = CGAL::Labeled_mesh_domain_3<K>;
using Tr = CGAL::Mesh_triangulation_3<Domain, CGAL::Default, CGAL::Sequential_tag>::type;
using C3t3 = CGAL::Mesh_complex_3_in_triangulation_3<Tr>;
using Criteria = CGAL::Mesh_criteria_3<Tr>;

namespace {

double ms_since(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

struct Run
{
  std::string fixture, method;
  double c = 0, ms = 0;
  const Mesh* mesh = nullptr;
};

void write_row(std::ostream& csv, const Run& run, const Ideal& ideal)
{
  const auto a = CGAL_tubes::compute_tube_accuracy(*run.mesh, ideal, 20000, 0);
  csv << run.fixture << ',' << run.method << ',' << run.c << ',' << run.mesh->number_of_vertices() << ','
      << run.mesh->number_of_faces() << ',' << (CGAL::is_closed(*run.mesh) ? "yes" : "no") << ',' << run.ms << ','
      << a.mesh_to_ideal_rel.mean << ',' << a.mesh_to_ideal_rel.p95 << ',' << a.mesh_to_ideal_rel.max << ','
      << a.ideal_to_mesh_rel.mean << ',' << a.ideal_to_mesh_rel.p95 << ',' << a.ideal_to_mesh_rel.max << ','
      << a.mean_rel() << ',' << std::max(a.mesh_to_ideal_rel.p95, a.ideal_to_mesh_rel.p95) << ',' << a.max_rel()
      << std::endl;
  std::cout << run.fixture << ' ' << run.method << " c=" << run.c << ": " << run.mesh->number_of_faces() << " triangles, "
            << run.ms << " ms, mean deviation " << a.mean_rel() << std::endl;
}

// Local radius as a Mesh_3 sizing field: facets graded like the tubes, c radii across.
struct Radius_field
{
  using FT = K::FT;
  using Point_3 = K::Point_3;
  using Index = Domain::Index;
  const Ideal* ideal;
  double c;
  FT operator()(const Point_3& p, int, const Index&) const
  {
    return FT(c * std::max(1e-6, double(ideal->query(p).local_radius)));
  }
};

Mesh mesh_3(const Ideal& ideal, double c, double& ms)
{
  const auto t0 = Clock::now();
  const CGAL::Bbox_3 b = ideal.bbox();
  const double pad = 0.1 * std::max({b.xmax() - b.xmin(), b.ymax() - b.ymin(), b.zmax() - b.zmin()});
  const K::Iso_cuboid_3 box(b.xmin() - pad, b.ymin() - pad, b.zmin() - pad, b.xmax() + pad, b.ymax() + pad, b.zmax() + pad);
  std::function<K::FT(const K::Point_3&)> f = [&ideal](const K::Point_3& p) { return ideal.signed_distance(p); };
  Domain domain = Domain::create_implicit_mesh_domain(f, box, CGAL::parameters::relative_error_bound = 1e-6);
  const Criteria criteria(CGAL::parameters::facet_angle = 25, CGAL::parameters::facet_size = Radius_field{&ideal, c},
                          CGAL::parameters::facet_distance = Radius_field{&ideal, c / 20.0});
  const C3t3 c3t3 = CGAL::make_mesh_3<C3t3>(domain, criteria, CGAL::parameters::no_perturb(), CGAL::parameters::no_exude());
  Mesh m;
  CGAL::facets_in_complex_3_to_triangle_mesh(c3t3, m);
  ms = ms_since(t0);
  return m;
}

Mesh alpha_wrap(const Ideal& ideal, double area, double alpha, double& ms)
{
  const auto t0 = Clock::now();
  const std::size_t n = std::min<std::size_t>(3000000, std::size_t(std::ceil(10.0 * area / (alpha * alpha))));
  std::vector<K::Point_3> points;
  for(const auto& s : ideal.sample_boundary(n, 7)) points.push_back(s.first);
  Mesh m;
  CGAL::alpha_wrap_3(points, alpha, alpha / 30.0, m);
  ms = ms_since(t0);
  return m;
}

double smallest_radius(const CGAL_tubes::Centerline_input<K>& in)
{
  double r = 1e300;
  for(auto v : CGAL::make_range(boost::vertices(in.graph)))
    if(in.graph[v].radius > 0) r = std::min(r, double(in.graph[v].radius));
  return r;
}

void run_fixture(std::ostream& csv, const std::string& name, const CGAL_tubes::Centerline_input<K>& in, bool quick)
{
  const auto topology = CGAL_tubes::make_centerline_topology(in.graph, CGAL_tubes::centerline_point_map(in.graph),
                                                              CGAL_tubes::centerline_radius_map(in.graph), in.roots);
  const Ideal ideal(topology);
  double area = 0;
  for(const std::string preset : {"compact", "fine"})
  {
    Mesh simplex, triangles;
    const auto r = CGAL_tubes::make_tube_mesh(topology, simplex, triangles,
                                              CGAL_tubes::parameters::meshing_parameters(CGAL_tubes::tube_meshing_preset(preset)));
    const double ms = r.timings_ms.at("total") - (r.timings_ms.count("accuracy") ? r.timings_ms.at("accuracy") : 0.0);
    if(!r.valid()) std::cout << "!!!!! " << name << " ours (" << preset << ") NOT VALID: " << r.message << std::endl;
    if(preset == std::string("compact")) area = CGAL::Polygon_mesh_processing::area(triangles);
    write_row(csv, Run{name, "ours_" + std::string(preset), preset == std::string("compact") ? 1.0 : 2.0, ms, &triangles}, ideal);
  }
  const std::vector<double> sizes = quick ? std::vector<double>{1.0, 0.5} : std::vector<double>{1.2, 0.8, 0.5, 0.35};
  for(double c : sizes)
  {
    double ms = 0;
    const Mesh m = mesh_3(ideal, c, ms);
    write_row(csv, Run{name, "mesh_3", c, ms, &m}, ideal);
  }
  const double r_min = smallest_radius(in);
  const std::vector<double> alphas = quick ? std::vector<double>{0.5, 0.25} : std::vector<double>{0.6, 0.4, 0.25, 0.15};
  for(double c : alphas)
  {
    double ms = 0;
    const Mesh m = alpha_wrap(ideal, area, c * r_min, ms);
    write_row(csv, Run{name, "alpha_wrap", c, ms, &m}, ideal);
  }
}

} // namespace

int main(int argc, char** argv)
{
  bool quick = false;
  std::string path = "baselines.csv";
  std::vector<std::string> inputs;
  for(int i = 1; i < argc; ++i)
  {
    const std::string arg = argv[i];
    if(arg == "--quick") quick = true;
    else if(arg.rfind("--csv=", 0) == 0) path = arg.substr(6);
    else inputs.push_back(arg);
  }
  if(inputs.empty()) inputs = {"ds1", "y_symmetric", "furcation6"};
  std::ofstream csv(path);
  csv << "fixture,method,c,vertices,triangles,closed,time_ms,m2i_mean_rel,m2i_p95_rel,m2i_max_rel,i2m_mean_rel,"
         "i2m_p95_rel,i2m_max_rel,mean_rel,p95_rel,max_rel\n";
  for(const std::string& name : inputs)
  {
    try
    {
      const bool file = name.find('.') != std::string::npos || name.find('/') != std::string::npos;
      const auto in = file ? CGAL_tubes::IO::read_centerline<K>(name) : CGAL_tubes::Centerline_input<K>(fixtures::make<K>(name));
      run_fixture(csv, file ? name.substr(name.find_last_of('/') + 1) : name, in, quick);
    }
    catch(const std::exception& e)
    {
      std::cerr << "bench_baselines: " << name << ": " << e.what() << "\n";
    }
  }
  return 0;
}
