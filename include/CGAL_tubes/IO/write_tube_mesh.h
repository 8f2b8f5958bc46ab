// Copyright (c) 2026 CGAL_tubes developers.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_TUBES_IO_WRITE_TUBE_MESH_H
#define CGAL_TUBES_IO_WRITE_TUBE_MESH_H

// Writing tube meshes (DESIGN 6: the simplex mesh with its polygon faces, or its triangulation) for
// the tools users feed them to: OFF/OBJ/PLY for geometry tools, STL for printing and volume meshers,
// VTP for ParaView. Face labels (Tube_mesh_labels.h) are kept where the format can carry them, so a
// simulation set-up can still pick inlets (root caps) and outlets (leaf caps).

#include <CGAL_tubes/IO/Write_error.h>
#include <CGAL_tubes/IO/internal/write_mesh_formats.h>
#include <CGAL_tubes/Tube_mesh_labels.h>

#include <CGAL/Named_function_parameters.h>
#include <CGAL/boost/graph/named_params_helper.h>

#include <boost/graph/graph_traits.hpp>
#include <boost/property_map/property_map.hpp>

#include <algorithm>
#include <filesystem>
#include <ostream>
#include <string>
#include <type_traits>
#include <vector>

namespace CGAL_tubes {
namespace IO {

/*!
  \brief Tag type meaning "no face labels"; the default of `write_tube_mesh()`'s label map.
*/
struct No_face_labels
{};

/*!
  \brief Options of `write_tube_mesh()`.
*/
struct Write_options
{
  /// Format name, one of `supported_mesh_formats()` (case-insensitive, a leading dot is allowed);
  /// empty (the default): taken from the file extension.
  std::string format;
  /// PLY: `binary_little_endian` (true) or `ascii`; STL: binary (float32!) or ASCII;
  /// VTP: base64 `binary` (true) or `ascii` DataArrays. Ignored by OFF and OBJ, which are ASCII.
  bool binary = true;
  /// Free text stored where the format allows: `#` lines (OFF, OBJ), `comment` lines (PLY), the
  /// binary STL header (80 bytes, truncated) or the ASCII STL solid name (blanks become `_`), an XML
  /// comment (VTP). Lines are split at newlines.
  std::string comment;
};

/*!
  \brief Returns the names of the formats `write_tube_mesh()` writes, as file extensions without
  the dot: `off`, `obj`, `ply`, `stl`, `vtp`.
*/
inline std::vector<std::string> supported_mesh_formats()
{
  return {"off", "obj", "ply", "stl", "vtp"};
}

/*!
  \brief Returns the name of the format `write_tube_mesh(path, mesh, opt)` would write: `opt.format`
  when set (case-insensitive, a leading dot is allowed), else the extension of `path`, in lower
  case, one of `supported_mesh_formats()`. Lets a program refuse a bad output name before it
  meshes anything.
  \throws Write_error naming the file and the supported formats, for an unknown format or
          extension, or a path without extension when `opt.format` is empty.
*/
inline std::string resolve_mesh_format(const std::string& path, const Write_options& opt = Write_options())
{
  std::string format = opt.format;
  const bool from_extension = format.empty();
  if(from_extension)
    format = std::filesystem::path(path).extension().string();
  if(!format.empty() && format.front() == '.')
    format.erase(0, 1);
  format = CGAL_tubes::internal::lower_case_format_name(format);
  const std::vector<std::string> all = supported_mesh_formats();
  if(std::find(all.begin(), all.end(), format) != all.end())
    return format;
  std::string list;
  for(const std::string& f : all)
    list += (list.empty() ? "" : ", ") + f;
  if(!from_extension)
    throw Write_error(path, "unknown mesh format '" + opt.format + "'; supported: " + list);
  if(format.empty())
    throw Write_error(path, "no file extension to choose the mesh format from; supported: " + list);
  throw Write_error(path, "unknown mesh file extension '." + format + "'; supported: " + list);
}

/*!
  \brief Writes a polygon mesh (any face size, e.g. a simplex mesh's hexagons) to `path`, in the
  format named by `opt.format` or, when that is empty, by the file extension (case-insensitive).

  | format | encoding (`opt.binary` true / false) | face labels |
  |--------|--------------------------------------|-------------|
  | `off`  | ASCII                                | none |
  | `obj`  | ASCII                                | groups `g branch_<link>`, `g junction_<node>`, `g root_cap_<node>`, `g leaf_cap_<node>` |
  | `ply`  | `binary_little_endian` / `ascii`     | face properties `int link`, `int node`, `uchar kind` |
  | `stl`  | binary (float32 coordinates) / ASCII | none; triangles only |
  | `vtp`  | VTK XML PolyData, inline base64 `binary` / `ascii` | CellData Int32 `link`, `node`, `kind` |

  Kind is written as its integer value: 0 = branch, 1 = junction, 2 = root cap, 3 = leaf cap
  (`Tube_face_kind`). ASCII numbers carry `max_digits10` (17) significant digits, so doubles read
  back bit-identical; vertex and face order are the mesh's.

  The write is atomic: the data go to a temporary file `<path>.tmp-<pid>-<random>` next to the
  target, which replaces the target only after a complete, flushed and closed write. On failure the
  temporary file is removed and the target is left as it was.

  \tparam PolygonMesh a model of `FaceListGraph` (`CGAL::Surface_mesh`, `CGAL::Polyhedron_3`, ...)
  \tparam FaceLabelMap `No_face_labels` (no labels), or a model of `ReadablePropertyMap` with
          `face_descriptor` as key and `Tube_face_label` as value type
  \tparam NamedParameters a sequence of named parameters:
          `vertex_point_map` (a `ReadablePropertyMap` from `vertex_descriptor` to a point with
          `x()`, `y()`, `z()`; default: the internal point map of `mesh`)

  \throws Write_error (before anything is written) for an unknown format or extension, a
          non-finite coordinate, a face with fewer than three vertices, a non-triangle face for STL,
          a coordinate beyond float range for binary STL, an invalid label kind;
          and when the file cannot be created, written or moved into place.
*/
template <typename PolygonMesh, typename FaceLabelMap = No_face_labels,
          typename NamedParameters = CGAL::parameters::Default_named_parameters>
void write_tube_mesh(const std::string& path, const PolygonMesh& mesh, const Write_options& opt = Write_options(),
                     FaceLabelMap labels = FaceLabelMap(),
                     const NamedParameters& np = CGAL::parameters::default_values())
{
  constexpr bool with_labels = !std::is_same<FaceLabelMap, No_face_labels>::value;
  if constexpr(with_labels)
  {
    using face_descriptor = typename boost::graph_traits<PolygonMesh>::face_descriptor;
    using Value = typename boost::property_traits<FaceLabelMap>::value_type;
    static_assert(std::is_convertible<Value, Tube_face_label>::value,
                  "the face label map's value type must be CGAL_tubes::Tube_face_label");
    static_assert(std::is_convertible<face_descriptor, typename boost::property_traits<FaceLabelMap>::key_type>::value,
                  "the face label map's key type must be the mesh's face_descriptor");
  }
  const auto vpm = CGAL::parameters::choose_parameter(CGAL::parameters::get_parameter(np, CGAL::internal_np::vertex_point),
                                                      get_const_property_map(CGAL::vertex_point, mesh));

  const std::string format = resolve_mesh_format(path, opt);
  const CGAL_tubes::internal::Write_soup soup =
    CGAL_tubes::internal::make_write_soup<with_labels>(path, format, opt.binary, mesh, vpm, labels);

  CGAL_tubes::internal::write_file_atomically(path, [&](std::ostream& os) {
    namespace w = CGAL_tubes::internal;
    if(format == "off")
      w::write_OFF(os, soup, opt.comment);
    else if(format == "obj")
      w::write_OBJ(os, soup, opt.comment);
    else if(format == "ply")
      w::write_PLY(os, soup, opt.binary, opt.comment);
    else if(format == "stl")
      w::write_STL(os, soup, opt.binary, opt.comment);
    else
      w::write_VTP(os, soup, opt.binary, opt.comment);
  });
}

/*!
  \brief Writes `mesh` without face labels but with named parameters (e.g. `vertex_point_map`);
  otherwise the same as the overload above.
*/
template <typename PolygonMesh, typename NP_T, typename NP_Tag, typename NP_Base>
void write_tube_mesh(const std::string& path, const PolygonMesh& mesh, const Write_options& opt,
                     const CGAL::Named_function_parameters<NP_T, NP_Tag, NP_Base>& np)
{
  write_tube_mesh(path, mesh, opt, No_face_labels(), np);
}

} // namespace IO
} // namespace CGAL_tubes

#endif // CGAL_TUBES_IO_WRITE_TUBE_MESH_H
