// Copyright (c) 2026 CGAL_tubes developers.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_TUBES_IO_READ_VTK_CENTERLINES_H
#define CGAL_TUBES_IO_READ_VTK_CENTERLINES_H

#include <CGAL_tubes/Centerline_graph.h>
#include <CGAL_tubes/IO/Read_error.h>
#include <CGAL_tubes/IO/Read_options.h>
#include <CGAL_tubes/IO/internal/centerline_repairs.h>
#include <CGAL_tubes/IO/internal/polyline_merging.h>
#include <CGAL_tubes/IO/internal/vtk_legacy.h>
#include <CGAL_tubes/IO/internal/vtk_xml.h>

#include <fstream>
#include <istream>
#include <string>

namespace CGAL_tubes {
namespace IO {

namespace internal {

template <typename K>
Centerline_input<K> finish_vtk(Vtk_polylines&& lines, const std::string& path, const std::string& format,
                               const Read_options& options, const Polyline_merge_options& merging)
{
  Centerline_input<K> out;
  out.source = path;
  out.format = format;
  out.warnings = std::move(lines.warnings);
  Polyline_merge_options m = merging;
  if(m.merge_tolerance < 0) m.merge_tolerance = options.merge_tolerance;
  out.graph = merge_polylines<K>(lines, m, out.warnings);
  finish_centerline_input(out, options);
  return out;
}

} // namespace internal

/*!
  \brief Reads the centerlines of an XML PolyData file (.vtp): the `<Lines>` of every piece with a
  point radius array, merged into one graph (see `read_VTK_centerlines`).
  \throws Read_error naming the file and the XML element (with its line) on any defect.
*/
template <typename K>
Centerline_input<K> read_VTP_centerlines(const std::string& path, const Read_options& options = {},
                                         const Polyline_merge_options& merging = {})
{
  std::string format;
  internal::Vtk_polylines lines =
    internal::read_vtk_xml_polylines(internal::read_file_bytes(path, options), path, options, format);
  return internal::finish_vtk<K>(std::move(lines), path, format, options, merging);
}

/*!
  \brief Reads the line cells (VTK_LINE, VTK_POLY_LINE) of an XML UnstructuredGrid file (.vtu); other
  cells are ignored with a warning (see `read_VTK_centerlines`).
*/
template <typename K>
Centerline_input<K> read_VTU_centerlines(const std::string& path, const Read_options& options = {},
                                         const Polyline_merge_options& merging = {})
{
  return read_VTP_centerlines<K>(path, options, merging);  // the VTKFile type decides
}

/*!
  \brief Reads a legacy VTK file (.vtk, ASCII or big-endian BINARY): POLYDATA with LINES, or
  UNSTRUCTURED_GRID with line cells; the radius from POINT_DATA SCALARS or FIELD arrays
  (see `read_VTK_centerlines`).
  \throws Read_error naming the file and the line.
*/
template <typename K>
Centerline_input<K> read_legacy_VTK_centerlines(const std::string& path, const Read_options& options = {},
                                                const Polyline_merge_options& merging = {})
{
  internal::Vtk_polylines lines =
    internal::read_vtk_legacy_polylines(internal::read_file_bytes(path, options), path, options);
  return internal::finish_vtk<K>(std::move(lines), path, "vtk", options, merging);
}

/*!
  \brief Reads VTK centerlines (.vtp, .vtu, legacy .vtk) into a `Centerline_graph`, without VTK.

  The format is `options.format` ("vtp", "vtu", "vtk") or else the file extension; an unknown
  extension is decided by the content (`# vtk DataFile` or `<VTKFile`).

  Encodings: XML DataArrays in ascii, binary (base64, optionally vtkZLibDataCompressor blocks) and
  appended (raw or base64) with header_type UInt32/UInt64, either byte order, every numeric type;
  legacy ASCII and BINARY (big-endian), classic and version-5.1 cell layouts.

  Radius: the point array `options.radius_array` when given; else `MaximumInscribedSphereRadius`
  (VMTK, SimVascular); else the first point array whose name contains "radius" or "radii"
  (case-insensitive). Missing or multi-component arrays are refused, listing the arrays present.
  Non-finite radii are refused; negative ones too unless `options.repair_negative_radii`.

  Polylines: points within `options.merge_tolerance` (default 1e-6 x bounding-box diagonal) are
  one vertex, so paths that repeat a trunk point for point (VMTK), two-point cells (SimVascular)
  and polylines whose ends coincide (networks) become one graph with junction vertices of degree
  >= 3 and no duplicate edge; a path that runs along an earlier one with a different sampling is
  snapped onto it (`Polyline_merge_options`). Merges are reported in `warnings`. Then
  `finish_centerline_input` refuses an empty result, merges zero-length segments and replaces zero
  radii, with warnings. Vertex `id`s are the VTK point indices.

  \tparam K a CGAL kernel with a floating-point `FT`
  \throws Read_error with the file and the XML element path (or the legacy line): malformed XML,
  missing Points, wrong value counts, bad base64, zlib failure, out-of-range connectivity,
  decreasing offsets, NaN/Inf coordinates, bad radius, no line cells.
*/
template <typename K>
Centerline_input<K> read_VTK_centerlines(std::istream& in, const std::string& file_name, const Read_options& options = {},
                                         const Polyline_merge_options& merging = {})
{
  std::string text = internal::read_stream_bytes(in, file_name, options);
  std::string format = internal::lower(options.format);
  if(format.empty())
  {
    const std::size_t dot = file_name.find_last_of('.');
    const std::string ext = dot == std::string::npos ? "" : internal::lower(file_name.substr(dot + 1));
    if(ext == "vtp" || ext == "vtu" || ext == "vtk") format = ext;
    else
    {
      const std::string head = text.substr(0, 512);
      if(head.compare(0, 14, "# vtk DataFile") == 0) format = "vtk";
      else if(head.find("<VTKFile") != std::string::npos) format = "vtp";
      else throw Read_error(file_name, 0, "not a VTK file (extension '" + ext + "', neither '# vtk DataFile' nor <VTKFile>)");
    }
  }
  internal::Vtk_polylines lines;
  if(format == "vtp" || format == "vtu")
    lines = internal::read_vtk_xml_polylines(std::move(text), file_name, options, format);
  else if(format == "vtk") lines = internal::read_vtk_legacy_polylines(text, file_name, options);
  else throw Read_error(file_name, 0, "unknown VTK format '" + options.format + "' (vtp, vtu or vtk)");
  return internal::finish_vtk<K>(std::move(lines), file_name, format, options, merging);
}

/*!
  \brief Reads a VTK centerline file; see the stream overload for the formats and the rules.
  \throws Read_error `(path, 0, "cannot open ...")` when the file cannot be read.
*/
template <typename K>
Centerline_input<K> read_VTK_centerlines(const std::string& path, const Read_options& options = {},
                                         const Polyline_merge_options& merging = {})
{
  std::ifstream in(path, std::ios::binary);
  if(!in) throw Read_error(path, 0, "cannot open the file");
  return read_VTK_centerlines<K>(in, path, options, merging);
}

} // namespace IO
} // namespace CGAL_tubes

#endif // CGAL_TUBES_IO_READ_VTK_CENTERLINES_H
