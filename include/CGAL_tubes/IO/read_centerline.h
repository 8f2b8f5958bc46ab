// Copyright (c) 2026 CGAL_tubes developers.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_TUBES_IO_READ_CENTERLINE_H
#define CGAL_TUBES_IO_READ_CENTERLINE_H

// One entry point for every centerline format: the reader is chosen by the file's extension,
// or by Read_options::format.

#include <CGAL_tubes/IO/Read_error.h>
#include <CGAL_tubes/IO/Read_options.h>
#include <CGAL_tubes/IO/read_ASC.h>
#include <CGAL_tubes/IO/read_GXL.h>
#include <CGAL_tubes/IO/read_HDF5_morphology.h>
#include <CGAL_tubes/IO/read_Pajek.h>
#include <CGAL_tubes/IO/read_SWC.h>
#include <CGAL_tubes/IO/read_VMV.h>
#include <CGAL_tubes/IO/read_VTK_centerlines.h>
#include <CGAL_tubes/IO/read_graph_CSV.h>
#include <CGAL_tubes/IO/read_node_edge.h>

#include <algorithm>
#include <cctype>
#include <string>
#include <vector>

namespace CGAL_tubes {
namespace IO {

/// The format names `read_centerline()` accepts, with the extensions that select them.
inline std::vector<std::pair<std::string, std::string>> centerline_formats()
{
  return {{"swc", ".swc"},
          {"asc", ".asc (Neurolucida)"},
          {"h5", std::string(".h5 (MorphIO / NeuroM HDF5 morphology") +
                   (hdf5_morphology_supported() ? ")" : "; not in this build: no HDF5)")},
          {"vtp", ".vtp (VTK XML PolyData)"},
          {"vtu", ".vtu (VTK XML UnstructuredGrid)"},
          {"vtk", ".vtk (legacy VTK POLYDATA, ASCII or binary)"},
          {"vmv", ".vmv (VessMorphoVis / Ultraliser)"},
          {"gxl", ".gxl, .gxl.xml, .xml (VascuSynth / OpenCCO)"},
          {"csv", ".csv (node/edge pair)"},
          {"node", ".node, .edge (Triangle / TetGen pair)"},
          {"pajek", ".net, .pajek (Pajek graph with positions and radii)"}};
}

/// The format name for a path: lower-cased extension, with `.gxl.xml` and `.xml` as GXL.
inline std::string centerline_format_of(const std::string& path)
{
  std::string lower = path;
  std::transform(lower.begin(), lower.end(), lower.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  auto ends_with = [&](const std::string& e) {
    return lower.size() >= e.size() && lower.compare(lower.size() - e.size(), e.size(), e) == 0;
  };
  for(const char* e : {"swc", "asc", "h5", "vtp", "vtu", "vtk", "vmv", "gxl", "csv", "node", "pajek"})
    if(ends_with(std::string(".") + e)) return e;
  if(ends_with(".net")) return "pajek";
  if(ends_with(".xml")) return "gxl";
  if(ends_with(".edge")) return "node";
  return "";
}

/*!
  \brief Reads a centerline file of any supported format into a `Centerline_input`.
  \throws Read_error naming the file (and the line or element) on unreadable or invalid input,
          and on an unknown format.
*/
template <typename K>
Centerline_input<K> read_centerline(const std::string& path, const Read_options& options = {})
{
  std::string format = options.format;
  std::transform(format.begin(), format.end(), format.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  if(format.empty()) format = centerline_format_of(path);
  if(format == "swc") return read_SWC<K>(path, options);
  if(format == "asc") return read_ASC<K>(path, options);
  if(format == "h5") return read_HDF5_morphology<K>(path, options);
  if(format == "pajek") return read_Pajek<K>(path, options);
  if(format == "vtp" || format == "vtu" || format == "vtk")
  {
    Read_options o = options;
    o.format = format;
    return read_VTK_centerlines<K>(path, o);
  }
  if(format == "vmv") return read_VMV<K>(path, options);
  if(format == "gxl") return read_GXL<K>(path, options);
  if(format == "csv") return read_graph_CSV<K>(path, options);
  if(format == "node") return read_node_edge<K>(path, options);
  std::string known;
  for(const auto& f : centerline_formats()) known += (known.empty() ? "" : ", ") + f.first;
  throw Read_error(path, 0, (format.empty() ? std::string("unknown file extension")
                                            : "unknown format '" + format + "'") +
                              " (supported: " + known + "; choose one with --format)");
}

} // namespace IO
} // namespace CGAL_tubes

#endif // CGAL_TUBES_IO_READ_CENTERLINE_H
