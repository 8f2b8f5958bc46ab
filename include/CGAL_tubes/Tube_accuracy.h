// Copyright (c) 2026 CGAL_tubes developers.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_TUBES_TUBE_ACCURACY_H
#define CGAL_TUBES_TUBE_ACCURACY_H

// The report of `compute_tube_accuracy()` (accuracy.h), on its own so that code which stores or
// prints it need not include the algorithm.

#include <CGAL_tubes/internal/json.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <ostream>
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

  /// Writes `"name": {mean, p95, max, samples}` at the writer's position (inside an object).
  void write_json(internal::Json_writer& w, const char* name) const
  {
    w.key(name);
    w.begin_object();
    w.member("mean", mean);
    w.member("p95", p95);
    w.member("max", max);
    w.member("samples", samples);
    w.end_object();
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
    write_json(w);
  }

  /// Writes the four statistics as one JSON object at the writer's position.
  void write_json(internal::Json_writer& w) const
  {
    auto stats = [&](const char* name, const Distance_statistics& s) { s.write_json(w, name); };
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

} // namespace CGAL_tubes

#endif // CGAL_TUBES_TUBE_ACCURACY_H
