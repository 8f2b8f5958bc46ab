// Copyright (c) 2026 CGAL_tubes developers.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_TUBES_SEGMENTATION_DISTANCE_H
#define CGAL_TUBES_SEGMENTATION_DISTANCE_H

// What the report says of a mesh against a segmentation's surface (the zero set of
// `Segmentation_inside`), in both directions, in millimetres and in voxels; and what the
// segmentation force did (`Tube_meshing_report::segmentation`).

#include <CGAL_tubes/Tube_accuracy.h>
#include <CGAL_tubes/internal/json.h>

#include <algorithm>
#include <cstddef>
#include <sstream>
#include <string>

namespace CGAL_tubes {

/*!
  \brief Two-sided distances between a triangle mesh and a segmentation's surface, both measured
  sub-voxel: from points of the mesh (its vertices and area-weighted samples) to the closest zero
  crossing of f along its gradient and the three world axes (the shortest; a crossing along a line
  is never closer than the surface, so each figure is an upper bound that the gradient makes tight
  near the surface); and from the surface's points (the zero crossings of f along the grid's edges,
  exact on a trilinear edge) to the mesh, through CGAL's AABB tree. A voxel is the smallest spacing.
*/
struct Segmentation_distance
{
  Distance_statistics mesh_to_segmentation_mm, mesh_to_segmentation_voxels;
  Distance_statistics segmentation_to_mesh_mm, segmentation_to_mesh_voxels;
  /// Mesh points with no crossing within `reach` (left out of the figures: the segmentation says nothing there).
  std::size_t unresolved = 0;
  double voxel_size = 0; ///< millimetres per voxel unit
  double reach = 0;      ///< of the mesh-to-segmentation search, in millimetres

  /// The larger of the two directions' means, in voxels.
  double mean_voxels() const { return (std::max)(mesh_to_segmentation_voxels.mean, segmentation_to_mesh_voxels.mean); }
  /// The larger of the two directions' 95th percentiles, in voxels.
  double p95_voxels() const { return (std::max)(mesh_to_segmentation_voxels.p95, segmentation_to_mesh_voxels.p95); }

  void write_json(internal::Json_writer& w) const
  {
    auto stats = [&](const char* name, const Distance_statistics& s) { s.write_json(w, name); };
    w.begin_object();
    stats("mesh_to_segmentation_mm", mesh_to_segmentation_mm);
    stats("mesh_to_segmentation_voxels", mesh_to_segmentation_voxels);
    stats("segmentation_to_mesh_mm", segmentation_to_mesh_mm);
    stats("segmentation_to_mesh_voxels", segmentation_to_mesh_voxels);
    w.member("unresolved", unresolved);
    w.member("voxel_size_mm", voxel_size);
    w.member("reach_mm", reach);
    w.end_object();
  }

  /// One line: both directions' mean / p95 / max in mm and in voxels.
  std::string summary() const
  {
    std::ostringstream os;
    auto one = [&](const char* name, const Distance_statistics& mm, const Distance_statistics& vx) {
      os << name << " mean " << mm.mean << " / p95 " << mm.p95 << " / max " << mm.max << " mm (" << vx.mean << " / "
         << vx.p95 << " / " << vx.max << " voxels)";
    };
    one("mesh->segmentation", mesh_to_segmentation_mm, mesh_to_segmentation_voxels);
    os << "; ";
    one("segmentation->mesh", segmentation_to_mesh_mm, segmentation_to_mesh_voxels);
    if(unresolved > 0) os << "; " << unresolved << " mesh points without a surface within " << reach << " mm";
    return os.str();
  }
};

/*! \brief What the segmentation force did (`Tube_meshing_report::segmentation`). */
struct Segmentation_report
{
  std::string source;          ///< the volume's file (empty: made in memory)
  std::string mode;            ///< "nonzero", "label", "threshold", "level_set"
  bool mode_detected = false;  ///< detected from the values (else given)
  std::string mode_reason;     ///< why that mode was detected
  std::string placement = "as_stored"; ///< the volume's frame: "as_stored", "direction_ignored" or "xy_negated"
  std::string placement_note;  ///< what was decided about the placement, and why (empty: nothing to say)
  double fraction_in_volume = 0; ///< of the centerline's samples, those inside the volume as placed
  std::size_t vertices_on_segmentation = 0; ///< in the last iteration, vertices the segmentation pulled
  std::size_t vertices = 0;    ///< all vertices (the others: the centerline force)
  bool has_before = false, has_after = false;
  Segmentation_distance before, after; ///< of the stage-1 and of the output triangles

  void write_json(internal::Json_writer& w) const
  {
    w.begin_object();
    w.member("source", source);
    w.member("mode", mode);
    w.member("mode_detected", mode_detected);
    w.member("mode_reason", mode_reason);
    w.member("placement", placement);
    w.member("placement_note", placement_note);
    w.member("fraction_in_volume", fraction_in_volume);
    w.member("vertices_on_segmentation", vertices_on_segmentation);
    w.member("vertices", vertices);
    w.key("before");
    if(has_before) before.write_json(w);
    else w.null();
    w.key("after");
    if(has_after) after.write_json(w);
    else w.null();
    w.end_object();
  }
};

} // namespace CGAL_tubes

#endif // CGAL_TUBES_SEGMENTATION_DISTANCE_H
