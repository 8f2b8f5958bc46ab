// Copyright (c) 2026 CGAL_tubes developers.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_TUBES_TUBE_MESHING_REPORT_H
#define CGAL_TUBES_TUBE_MESHING_REPORT_H

// What `make_tube_mesh()` returns: every figure, every check, where time went.

#include <CGAL_tubes/Initial_mesh_parameters.h>
#include <CGAL_tubes/Refinement_parameters.h>
#include <CGAL_tubes/Thinning_parameters.h>
#include <CGAL_tubes/Tube_accuracy.h>
#include <CGAL_tubes/Tube_mesh_validation.h>
#include <CGAL_tubes/Tube_meshing_status.h>
#include <CGAL_tubes/internal/json.h>
#include <CGAL_tubes/internal/validity_repair.h>

#include <cstddef>
#include <limits>
#include <map>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

namespace CGAL_tubes {

/*! \brief What the pipeline did: every figure, every check, where time went. */
struct Tube_meshing_report
{
  Tube_meshing_status status = Tube_meshing_status::SUCCESS;
  std::string message;
  std::size_t trees = 0, links = 0, samples = 0, cycle_rank = 0;
  Thinning_report thinning;
  Initial_mesh_report initial_mesh;
  /// Cross-sections removed so that the initial mesh does not intersect itself.
  internal::Validity_repair_report repair;
  bool refined = false;
  Refinement_report refinement;
  Tube_mesh_validation validation;
  bool has_accuracy = false, has_initial_accuracy = false;
  /// Smallest triangle angle (degrees) of the triangulation before refinement (NaN without it);
  /// the final one is `validation.min_triangle_angle`.
  double initial_min_triangle_angle = std::numeric_limits<double>::quiet_NaN();
  /// How the output was triangulated: "near_surface" or "shape" (see
  /// `Tube_meshing_parameters::triangulate_near_surface`).
  std::string triangulation = "shape";
  Tube_accuracy accuracy, initial_accuracy;
  /// Pairs of links whose ideal tubes overlap in space although they share no node.
  std::vector<std::pair<std::size_t, std::size_t>> crossing_links;
  std::size_t vertices = 0, edges = 0, faces = 0, triangles = 0;
  std::map<std::string, double> timings_ms;

  bool valid() const { return status == Tube_meshing_status::SUCCESS; }

  void write_json(std::ostream& os) const
  {
    using internal::write_json_number;
    using internal::write_json_string;
    os << "{\n  \"status\": ";
    write_json_string(os, to_string(status));
    os << ",\n  \"valid\": " << (valid() ? "true" : "false") << ",\n  \"message\": ";
    write_json_string(os, message);
    os << ",\n  \"input\": {\"trees\": " << trees << ", \"links\": " << links << ", \"samples\": " << samples
       << ", \"cycle_rank\": " << cycle_rank << "}";
    os << ",\n  \"counts\": {\"simplex_mesh\": {\"vertices\": " << vertices << ", \"edges\": " << edges
       << ", \"faces\": " << faces << "}, \"triangulation\": {\"vertices\": " << vertices
       << ", \"faces\": " << triangles << ", \"diagonals\": ";
    write_json_string(os, triangulation);
    os << "}}";
    os << ",\n  \"thinning\": ";
    thinning.write_json(os, 2);
    os << ",\n  \"initial_mesh\": {\"rings\": " << initial_mesh.rings << ", \"junctions\": " << initial_mesh.junctions
       << ", \"caps\": " << initial_mesh.caps << ", \"shrunk_caps\": " << initial_mesh.shrunk_caps
       << ", \"crease_vertices\": " << initial_mesh.crease_vertices
       << ", \"max_furcation_order\": " << initial_mesh.max_furcation_order << ", \"error\": ";
    write_json_string(os, initial_mesh.error);
    os << "}";
    os << ",\n  \"repair\": {\"rounds\": " << repair.rounds << ", \"removed_samples\": " << repair.removed_samples
       << ", \"links\": [";
    std::size_t k = 0;
    for(std::size_t l : repair.links) os << (k++ ? ", " : "") << l;
    os << "], \"merged_nodes\": " << repair.merged_nodes << ", \"unexplained_pairs\": " << repair.unexplained_pairs << "}";
    os << ",\n  \"refinement\": ";
    if(refined) refinement.write_json(os);
    else os << "null";
    os << ",\n  \"validation\": ";
    validation.write_json(os, 2);
    os << ",\n  \"crossing_links\": [";
    for(std::size_t i = 0; i < crossing_links.size(); ++i)
      os << (i ? ", " : "") << "[" << crossing_links[i].first << ", " << crossing_links[i].second << "]";
    os << "]";
    os << ",\n  \"accuracy\": ";
    if(has_accuracy) accuracy.write_json(os, 2);
    else os << "null";
    os << ",\n  \"initial_min_triangle_angle_deg\": ";
    write_json_number(os, initial_min_triangle_angle);
    os << ",\n  \"initial_accuracy\": ";
    if(has_initial_accuracy) initial_accuracy.write_json(os, 2);
    else os << "null";
    os << ",\n  \"timings_ms\": {";
    bool first = true;
    for(const auto& t : timings_ms)
    {
      os << (first ? "" : ", ");
      write_json_string(os, t.first);
      os << ": ";
      write_json_number(os, t.second);
      first = false;
    }
    os << "}\n}\n";
  }
};

} // namespace CGAL_tubes

#endif // CGAL_TUBES_TUBE_MESHING_REPORT_H
