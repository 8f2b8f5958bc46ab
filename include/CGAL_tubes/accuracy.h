// Copyright (c) 2026 CGAL_tubes developers.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_TUBES_ACCURACY_H
#define CGAL_TUBES_ACCURACY_H

// Accuracy of a tube mesh against the ideal surface (DESIGN section 7): distances from points
// sampled on the mesh to the union of round cones and from points sampled on that union to the
// mesh, absolute and relative to the local radius. This is what the tests and the benchmark
// measure, and what makes a comparison with other meshers fair (equal accuracy, then size and time).

#include <CGAL_tubes/Ideal_tube_surface.h>
#include <CGAL_tubes/internal/json.h>

#include <CGAL/AABB_face_graph_triangle_primitive.h>
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/Kernel_traits.h>
#include <CGAL/boost/graph/helpers.h>
#include <CGAL/boost/graph/iterator.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <ostream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace CGAL_tubes {

/*!
  \brief Mean, 95th percentile (nearest rank) and maximum of a set of distances.
  All zero when `samples == 0`.
*/
struct Distance_statistics
{
  double mean = 0, p95 = 0, max = 0;
  std::size_t samples = 0;

  /// Returns the statistics of `values` (the vector is reordered).
  static Distance_statistics of(std::vector<double>& values)
  {
    Distance_statistics s;
    s.samples = values.size();
    if(values.empty()) return s;
    std::sort(values.begin(), values.end());
    double sum = 0;
    for(double v : values) sum += v;
    s.mean = sum / double(values.size());
    const std::size_t rank = std::size_t(std::ceil(0.95 * double(values.size())));
    s.p95 = values[std::min(values.size(), std::max<std::size_t>(rank, 1)) - 1];
    s.max = values.back();
    return s;
  }
};

/*!
  \brief Two-sided distances between a mesh and the ideal tube surface, absolute and relative to
  the local radius (DESIGN section 7).
*/
struct Tube_accuracy
{
  Distance_statistics mesh_to_ideal_abs, mesh_to_ideal_rel, ideal_to_mesh_abs, ideal_to_mesh_rel;

  /// Returns the largest relative distance in either direction.
  double max_rel() const { return std::max(mesh_to_ideal_rel.max, ideal_to_mesh_rel.max); }
  /// Returns the largest absolute distance in either direction (a sampled Hausdorff distance).
  double max_abs() const { return std::max(mesh_to_ideal_abs.max, ideal_to_mesh_abs.max); }
  /// Returns the larger of the two directions' mean relative distances.
  double mean_rel() const { return std::max(mesh_to_ideal_rel.mean, ideal_to_mesh_rel.mean); }

  /*!
    \brief Writes the four statistics as a JSON object.
    \param indent spaces prefixed to every line after the first (for embedding).
  */
  void write_json(std::ostream& os, int indent = 0) const
  {
    internal::Json_writer w(os, indent);
    auto stats = [&](const char* name, const Distance_statistics& s) {
      w.key(name);
      w.begin_object();
      w.member("mean", s.mean);
      w.member("p95", s.p95);
      w.member("max", s.max);
      w.member("samples", s.samples);
      w.end_object();
    };
    w.begin_object();
    stats("mesh_to_ideal_abs", mesh_to_ideal_abs);
    stats("mesh_to_ideal_rel", mesh_to_ideal_rel);
    stats("ideal_to_mesh_abs", ideal_to_mesh_abs);
    stats("ideal_to_mesh_rel", ideal_to_mesh_rel);
    w.member("max_rel", max_rel());
    w.member("max_abs", max_abs());
    w.end_object();
  }

  /// Returns one human-readable line per direction (relative figures in percent).
  std::string summary() const
  {
    std::ostringstream s;
    auto line = [&](const char* name, const Distance_statistics& a, const Distance_statistics& r) {
      s << name << ": mean " << a.mean << " (" << 100 * r.mean << " %), p95 " << a.p95 << " (" << 100 * r.p95
        << " %), max " << a.max << " (" << 100 * r.max << " %), " << a.samples << " samples\n";
    };
    line("mesh to ideal", mesh_to_ideal_abs, mesh_to_ideal_rel);
    line("ideal to mesh", ideal_to_mesh_abs, ideal_to_mesh_rel);
    return s.str();
  }
};

/*!
  \brief Measures the distances between a triangle mesh and the ideal tube surface in both directions.

  - Mesh to ideal: the mesh's vertices plus `samples_per_direction` points sampled uniformly by
    area on its triangles; distance = |signed distance| to the union of round cones
    (`Ideal_tube_surface::query()`), relative = distance / local radius of the attaining cone.
  - Ideal to mesh: `samples_per_direction` points of `ideal.sample_boundary()`; distance to the mesh
    through a CGAL `AABB_tree` of its triangles, relative = distance / the sample's local radius.
  Samples whose local radius is 0 (cone tips of zero radius) enter the absolute figures only.
  Deterministic for a seed (mesh samples use `seed`, ideal samples `seed + 1`).

  \tparam TriangleMesh a model of `FaceListGraph` whose faces are all triangles (triangulate a
          simplex mesh with `triangulate_tube_mesh()` first), with an internal vertex point map
  \pre `CGAL::is_triangle_mesh(tm)`
*/
template <typename TriangleMesh, typename Kernel>
Tube_accuracy compute_tube_accuracy(const TriangleMesh& tm, const Ideal_tube_surface<Kernel>& ideal,
                                    std::size_t samples_per_direction = 20000, unsigned seed = 0)
{
  CGAL_precondition(CGAL::is_triangle_mesh(tm));
  using VPM = typename boost::property_map<TriangleMesh, CGAL::vertex_point_t>::const_type;
  using Mesh_point = typename boost::property_traits<VPM>::value_type;
  using MK = typename CGAL::Kernel_traits<Mesh_point>::Kernel;
  using Primitive = CGAL::AABB_face_graph_triangle_primitive<TriangleMesh, VPM>;
  using Tree = CGAL::AABB_tree<CGAL::AABB_traits<MK, Primitive>>;
  using Ideal_point = typename Kernel::Point_3;

  const VPM vpm = get(CGAL::vertex_point, tm);
  Tube_accuracy acc;

  // Mesh to ideal.
  {
    std::vector<double> abs_d, rel_d;
    auto measure = [&](double x, double y, double z) {
      const auto q = ideal.query(Ideal_point(x, y, z));
      const double d = std::abs(CGAL::to_double(q.signed_distance));
      abs_d.push_back(d);
      const double r = CGAL::to_double(q.local_radius);
      if(r > 0) rel_d.push_back(d / r);
    };
    for(auto v : vertices(tm))
    {
      const Mesh_point& p = get(vpm, v);
      measure(CGAL::to_double(p.x()), CGAL::to_double(p.y()), CGAL::to_double(p.z()));
    }
    // Area-weighted choice of the triangle, then a uniform point in it.
    std::vector<std::array<std::array<double, 3>, 3>> tri;
    std::vector<double> cumulative;
    double total = 0;
    for(auto f : faces(tm))
    {
      std::array<std::array<double, 3>, 3> t;
      int k = 0;
      for(auto v : CGAL::vertices_around_face(halfedge(f, tm), tm))
      {
        if(k == 3) break;
        const Mesh_point& p = get(vpm, v);
        t[k++] = {CGAL::to_double(p.x()), CGAL::to_double(p.y()), CGAL::to_double(p.z())};
      }
      const double u[3] = {t[1][0] - t[0][0], t[1][1] - t[0][1], t[1][2] - t[0][2]};
      const double w[3] = {t[2][0] - t[0][0], t[2][1] - t[0][1], t[2][2] - t[0][2]};
      const double c[3] = {u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]};
      total += 0.5 * std::sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]);
      tri.push_back(t);
      cumulative.push_back(total);
    }
    if(total > 0)
    {
      std::mt19937 rng(seed);
      auto uniform = [&rng]() { return (double(rng()) + 0.5) * (1.0 / 4294967296.0); };
      for(std::size_t s = 0; s < samples_per_direction; ++s)
      {
        std::size_t i = std::size_t(std::upper_bound(cumulative.begin(), cumulative.end(), uniform() * total) -
                                    cumulative.begin());
        if(i >= tri.size()) i = tri.size() - 1;
        const double r1 = std::sqrt(uniform()), r2 = uniform();
        const double a = 1 - r1, b = r1 * (1 - r2), c = r1 * r2;
        const auto& t = tri[i];
        measure(a * t[0][0] + b * t[1][0] + c * t[2][0], a * t[0][1] + b * t[1][1] + c * t[2][1],
                a * t[0][2] + b * t[1][2] + c * t[2][2]);
      }
    }
    acc.mesh_to_ideal_abs = Distance_statistics::of(abs_d);
    acc.mesh_to_ideal_rel = Distance_statistics::of(rel_d);
  }

  // Ideal to mesh.
  if(faces(tm).first != faces(tm).second)
  {
    Tree tree(faces(tm).first, faces(tm).second, tm, vpm);
    tree.accelerate_distance_queries();
    std::vector<double> abs_d, rel_d;
    for(const auto& [p, r] : ideal.sample_boundary(samples_per_direction, seed + 1))
    {
      const Mesh_point q(CGAL::to_double(p.x()), CGAL::to_double(p.y()), CGAL::to_double(p.z()));
      const double d = std::sqrt(CGAL::to_double(tree.squared_distance(q)));
      abs_d.push_back(d);
      const double rr = CGAL::to_double(r);
      if(rr > 0) rel_d.push_back(d / rr);
    }
    acc.ideal_to_mesh_abs = Distance_statistics::of(abs_d);
    acc.ideal_to_mesh_rel = Distance_statistics::of(rel_d);
  }
  return acc;
}

} // namespace CGAL_tubes

#endif // CGAL_TUBES_ACCURACY_H
