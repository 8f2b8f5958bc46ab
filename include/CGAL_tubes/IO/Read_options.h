// Copyright (c) 2026 CGAL_tubes developers.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_TUBES_IO_READ_OPTIONS_H
#define CGAL_TUBES_IO_READ_OPTIONS_H

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace CGAL_tubes {
namespace IO {

/*!
  \brief Options shared by the centerline readers. Every default is what a user expects from the
  file as the tool that wrote it meant it; each option names the format it concerns.
*/
struct Read_options
{
  /// Format name ("swc", "asc", "h5", "vtp", "vtu", "vtk", "vmv", "gxl", "csv", "node", "pajek");
  /// empty: chosen by extension.
  std::string format;
  /// VTK: the point array holding the radius. Empty: `MaximumInscribedSphereRadius`, else the
  /// first point array whose name contains "radius" or "radii" (case-insensitive), else the only
  /// point array when there is exactly one (with a warning).
  std::string radius_array;
  /// SWC, ASC, HDF5: keep only samples of these structure types (1 soma, 2 axon, 3 basal dendrite, 4 apical
  /// dendrite, ...). The soma is kept whenever a kept sample hangs from it; a kept sample whose
  /// parent is dropped becomes a root. Empty: keep all.
  std::vector<int> swc_types;
  /// A negative radius is refused (naming the line) unless this is set: then |r| is used and the
  /// count is reported as a warning.
  bool repair_negative_radii = false;
  /// Consecutive samples at the same position are merged (reported as a warning with the count);
  /// with `strict` they are refused instead, naming both samples.
  bool strict = false;
  /// A zero radius (common at SWC tips and somata) becomes this fraction of the mean positive radius
  /// of the nearest samples along the graph; reported as a warning with the count.
  double zero_radius_fraction = 0.5;
  /// CSV: the edge file; empty: found beside the vertex file by the usual naming
  /// (`*_vertices.csv` or `*_nodes.csv` next to `*_edges.csv`, or `vertices.csv` next to `edges.csv`).
  std::string edges_file;
  /// VTK polylines: points closer than this are the same point when merging overlapping or
  /// touching polylines. Negative: 1e-6 times the bounding-box diagonal.
  double merge_tolerance = -1;

  // Input caps (every reader): a file beyond them is refused with a Read_error naming the cap and
  // its option, instead of exhausting the memory or reading forever (a broken or hostile file).
  /// Bytes read from one file at most (1 GiB; the largest public centerline files are ~100 MB).
  std::uint64_t max_input_bytes = std::uint64_t(1) << 30;
  /// Characters on one line at most in the line-based formats (SWC, ASC, VMV, CSV, node/edge,
  /// Pajek; 1 MiB, a sample line has under 200). XML and legacy VTK are capped by bytes only: a
  /// base64 array is one line.
  std::size_t max_line_length = std::size_t(1) << 20;
  /// Centerline samples at most (10 million, ~10x the largest public vessel graph).
  std::size_t max_samples = 10000000;
};

} // namespace IO
} // namespace CGAL_tubes

#endif // CGAL_TUBES_IO_READ_OPTIONS_H
