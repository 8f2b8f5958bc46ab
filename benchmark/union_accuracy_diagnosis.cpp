// Copyright (c) 2026 CGAL_tubes developers.
// SPDX-License-Identifier: GPL-3.0-or-later
// Where the deviation of a mesh from the ideal surface comes from: meshes a centerline file as
// the command line does, then classifies the accuracy's samples (both directions) by where they
// lie: near a seam (the surface of another, non-adjacent tube within a local radius), near a
// junction or a tip (within 3 node radii of a node of degree >= 3 or 1), on a tube that overlaps
// another one, at a small radius (the lowest tenth of the input's), on a steep cone (radius
// changing by more than 0.3 of the length), outside the ideal surface. Prints, per class, the
// share of samples and of the summed deviation, and the share among the worst 5%; and the figures
// relative to the larger of the two radii at a seam (is the measure fair where a thin branch
// crosses a thick one?).
// usage: union_accuracy_diagnosis FILE [iterations=100 | MESH.off] [samples=20000]
// (with MESH.off, e.g. the command line's output, that mesh is measured instead of meshing FILE)

#include <CGAL_tubes/Centerline_topology.h>
#include <CGAL_tubes/IO/read_centerline.h>
#include <CGAL_tubes/Ideal_tube_surface.h>
#include <CGAL_tubes/internal/accuracy_distances.h>
#include <CGAL_tubes/make_tube_mesh.h>
#include <CGAL_tubes/parameters.h>

#include <CGAL/AABB_face_graph_triangle_primitive.h>
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/boost/graph/IO/polygon_mesh_io.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <map>
#include <set>
#include <string>
#include <vector>

namespace {
using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Mesh = CGAL::Surface_mesh<K::Point_3>;
using Topo = CGAL_tubes::Centerline_topology<K>;
using Ideal = CGAL_tubes::Ideal_tube_surface<K>;

struct Sample_info
{
  double rel = 0, abs = 0, r = 0;
  std::size_t link = 0;
  bool seam = false, junction = false, tip = false, overlapping = false, small = false, inside_other = false;
  bool steep = false;   ///< the attaining cone's radius changes by more than 0.3 of its length
  bool outside = false; ///< the point lies outside the ideal surface
  double rel_big_r = 0; ///< relative to the largest radius of the cones near the point
};

struct Classifier
{
  const Topo& topo;
  const Ideal& ideal;
  std::vector<std::vector<std::size_t>> others; // per link: cones of non-adjacent links
  std::vector<char> overlapping;                // per link
  double small_radius = 0;

  Classifier(const Topo& t, const Ideal& i) : topo(t), ideal(i)
  {
    const std::size_t nl = topo.links.size();
    others.resize(nl);
    for(std::size_t l = 0; l < nl; ++l)
    {
      std::set<std::size_t> near{l};
      for(std::size_t n : {topo.links[l].source, topo.links[l].target})
        for(std::size_t m : topo.nodes[n].links) near.insert(m);
      for(std::size_t c = 0; c < ideal.number_of_cones(); ++c)
      {
        const std::size_t m = ideal.cone_origin(c).first;
        if(m == Ideal::no_link || !near.count(m)) others[l].push_back(c);
      }
    }
    overlapping.assign(nl, 0);
    std::vector<double> radii;
    for(std::size_t l = 0; l < nl; ++l)
      for(const auto& s : topo.chain(l))
      {
        radii.push_back(s.radius);
        const double sd = ideal.signed_distance(s.point, CGAL_tubes::internal::Cone_subset{&others[l]});
        if(sd < s.radius) overlapping[l] = 1;
      }
    std::sort(radii.begin(), radii.end());
    small_radius = radii.empty() ? 0 : radii[radii.size() / 10];
  }

  Sample_info classify(const K::Point_3& p, double abs) const
  {
    Sample_info s;
    const auto q = ideal.query(p);
    s.abs = abs;
    s.r = q.local_radius;
    s.link = q.link;
    s.rel = s.r > 0 ? abs / s.r : 0;
    if(q.link == Ideal::no_link) return s;
    const auto qo = ideal.query(p, CGAL_tubes::internal::Cone_subset{&others[q.link]});
    s.seam = std::isfinite(qo.signed_distance) && std::abs(qo.signed_distance) < std::max(s.r, double(qo.local_radius));
    s.inside_other = std::isfinite(qo.signed_distance) && qo.signed_distance < 0;
    double big = s.r;
    if(s.seam) big = std::max(big, double(qo.local_radius));
    s.rel_big_r = big > 0 ? abs / big : 0;
    for(std::size_t n : {topo.links[q.link].source, topo.links[q.link].target})
    {
      const auto& node = topo.nodes[n];
      const double d = std::sqrt(CGAL::squared_distance(p, node.sample.point));
      if(d > 3 * node.sample.radius + s.r) continue;
      if(node.links.size() >= 3 || (node.links.size() == 2 && node.parent_link == Topo::none)) s.junction = true;
      if(node.links.size() == 1) s.tip = true;
    }
    s.overlapping = overlapping[q.link];
    s.outside = q.signed_distance > 0;
    {
      const auto chain = topo.chain(q.link);
      if(q.segment + 1 < chain.size())
      {
        const double len = std::sqrt(CGAL::squared_distance(chain[q.segment].point, chain[q.segment + 1].point));
        s.steep = std::abs(chain[q.segment].radius - chain[q.segment + 1].radius) > 0.3 * len;
      }
    }
    s.small = s.r <= small_radius;
    return s;
  }
};

void summarise(const char* title, std::vector<Sample_info> v)
{
  std::sort(v.begin(), v.end(), [](const Sample_info& a, const Sample_info& b) { return a.rel > b.rel; });
  const std::size_t worst = std::max<std::size_t>(1, v.size() / 20);
  double total = 0, total_big = 0;
  for(const auto& s : v) { total += s.rel; total_big += s.rel_big_r; }
  std::vector<double> rels, bigs;
  for(const auto& s : v) { rels.push_back(s.rel); bigs.push_back(s.rel_big_r); }
  std::sort(rels.begin(), rels.end());
  std::sort(bigs.begin(), bigs.end());
  auto p95 = [](const std::vector<double>& x) { return x.empty() ? 0 : x[std::size_t(0.95 * double(x.size() - 1))]; };
  std::printf("%s: %zu samples, mean %.4f p95 %.4f; relative to the larger radius at seams: mean %.4f p95 %.4f\n", title,
              v.size(), total / double(v.size()), p95(rels), total_big / double(v.size()), p95(bigs));
  const char* names[] = {"seam", "inside_other", "junction", "tip", "overlapping_link", "small_radius", "none_of_these",
                         "steep_cone", "mesh_outside"};
  for(int c = 0; c < 9; ++c)
  {
    auto in = [&](const Sample_info& s) {
      switch(c)
      {
      case 0: return s.seam;
      case 1: return s.inside_other;
      case 2: return s.junction;
      case 3: return s.tip;
      case 4: return s.overlapping;
      case 5: return s.small;
      case 7: return s.steep;
      case 8: return s.outside;
      default: return !s.seam && !s.junction && !s.tip && !s.small;
      }
    };
    std::size_t n = 0, nw = 0;
    double sum = 0;
    for(std::size_t i = 0; i < v.size(); ++i)
      if(in(v[i]))
      {
        ++n;
        sum += v[i].rel;
        if(i < worst) ++nw;
      }
    std::printf("  %-17s %5.1f%% of samples, %5.1f%% of the summed deviation, %5.1f%% of the worst 5%%, mean %.4f\n",
                names[c], 100. * double(n) / double(v.size()), 100. * sum / total, 100. * double(nw) / double(worst),
                n ? sum / double(n) : 0.);
  }
  std::map<std::size_t, std::pair<double, std::size_t>> per_link;
  for(const auto& s : v) { per_link[s.link].first += s.rel; per_link[s.link].second++; }
  std::vector<std::pair<double, std::size_t>> order;
  for(const auto& [l, x] : per_link) order.push_back({x.first, l});
  std::sort(order.rbegin(), order.rend());
  for(std::size_t i = 0; i < std::min<std::size_t>(12, v.size()); ++i)
    std::printf("  worst %zu: rel %.3f abs %.3f r %.3f link %zu%s%s%s%s%s%s\n", i, v[i].rel, v[i].abs, v[i].r, v[i].link,
                v[i].seam ? " seam" : "", v[i].inside_other ? " inside_other" : "", v[i].junction ? " junction" : "",
                v[i].tip ? " tip" : "", v[i].overlapping ? " overlapping" : "", v[i].small ? " small" : "");
  std::printf("  links of the largest summed deviation:");
  for(std::size_t i = 0; i < std::min<std::size_t>(8, order.size()); ++i)
    std::printf(" %zu (%.1f%%, n %zu, mean %.3f)", order[i].second, 100. * order[i].first / total,
                per_link[order[i].second].second, order[i].first / double(per_link[order[i].second].second));
  std::printf("\n");
}
} // namespace

int main(int argc, char** argv)
{
  if(argc < 2) return (std::cerr << "usage: union_accuracy_diagnosis FILE [iterations] [samples]\n", 1);
  const std::string second = argc > 2 ? argv[2] : "";
  const bool given = second.size() > 4 && second.substr(second.size() - 4) == ".off";
  const std::size_t iterations = argc > 2 && !given ? std::size_t(std::atol(argv[2])) : 100;
  const std::size_t samples = argc > 3 ? std::size_t(std::atol(argv[3])) : 20000;
  const auto in = CGAL_tubes::IO::read_centerline<K>(argv[1]);
  Mesh mesh, triangles;
  if(given)
  {
    if(!CGAL::IO::read_polygon_mesh(second, triangles)) return (std::cerr << "cannot read " << second << "\n", 1);
  }
  else
  {
  const auto t0 = std::chrono::steady_clock::now();
  const auto report = CGAL_tubes::make_tube_mesh(
    in.graph, mesh, triangles,
    CGAL_tubes::parameters::roots(in.roots).number_of_iterations(iterations).accuracy_samples(samples));
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  std::printf("status %s, output %s, %zu triangles, %.0f ms, iterations %zu%s\n", to_string(report.status),
              report.output.c_str(), std::size_t(triangles.number_of_faces()), ms, report.refinement.iterations,
              report.refinement.converged ? " (converged)" : "");
  std::printf("report accuracy: %s", report.accuracy.summary().c_str());
  }
  const Topo topo = CGAL_tubes::make_centerline_topology(in.graph, CGAL_tubes::centerline_point_map(in.graph),
                                                         CGAL_tubes::centerline_radius_map(in.graph),
                                                         CGAL_tubes::centerline_normal_map(in.graph), in.roots);
  const Ideal ideal(topo);
  const Classifier cls(topo, ideal);
  std::size_t nover = 0;
  for(char c : cls.overlapping) nover += c;
  std::printf("%zu links, %zu overlap a non-adjacent link; small radius <= %.3f\n", topo.links.size(), nover,
              cls.small_radius);

  std::vector<Sample_info> to_ideal, to_mesh;
  auto vpm = get(CGAL::vertex_point, triangles);
  for(auto v : vertices(triangles))
  {
    const auto p = get(vpm, v);
    to_ideal.push_back(cls.classify(p, std::abs(ideal.signed_distance(p))));
  }
  const CGAL_tubes::internal::Area_weighted_triangle_sampler sampler(triangles, vpm);
  sampler.draw(samples, 0, [&](double x, double y, double z) {
    const K::Point_3 p(x, y, z);
    to_ideal.push_back(cls.classify(p, std::abs(ideal.signed_distance(p))));
  });
  using Primitive = CGAL::AABB_face_graph_triangle_primitive<Mesh>;
  CGAL::AABB_tree<CGAL::AABB_traits<K, Primitive>> tree(faces(triangles).first, faces(triangles).second, triangles);
  tree.accelerate_distance_queries();
  for(const auto& [p, r] : ideal.sample_boundary(samples, 1))
  {
    Sample_info s = cls.classify(p, std::sqrt(tree.squared_distance(p)));
    s.r = r;
    s.rel = s.abs / r;
    to_mesh.push_back(s);
  }
  summarise("mesh to ideal", to_ideal);
  summarise("ideal to mesh", to_mesh);
  return 0;
}
