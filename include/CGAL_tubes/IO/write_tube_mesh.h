// Copyright (c) 2026 CGAL_tubes developers.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_TUBES_IO_WRITE_TUBE_MESH_H
#define CGAL_TUBES_IO_WRITE_TUBE_MESH_H

// Writing tube meshes (DESIGN 6: the simplex mesh with its polygon faces, or its triangulation) for
// the tools users feed them to: OFF/OBJ/PLY for geometry tools, STL for printing and volume meshers,
// VTP for ParaView. Face labels (Tube_mesh_labels.h) are kept where the format can carry them, so a
// simulation set-up can still pick inlets (root caps) and outlets (leaf caps).

#include <CGAL_tubes/IO/Write_error.h>
#include <CGAL_tubes/Tube_mesh_labels.h>
#include <CGAL_tubes/internal/write_mesh_formats.h>

#include <CGAL/Named_function_parameters.h>
#include <CGAL/boost/graph/helpers.h>
#include <CGAL/boost/graph/iterator.h>
#include <CGAL/boost/graph/named_params_helper.h>

#include <boost/functional/hash.hpp>
#include <boost/graph/graph_traits.hpp>
#include <boost/property_map/property_map.hpp>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <limits>
#include <string>
#include <type_traits>
#include <unordered_map>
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

} // namespace IO

namespace internal {

inline std::string lower_case_format_name(std::string s)
{
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return s;
}

inline std::string supported_mesh_format_list()
{
  std::string list;
  for(const std::string& f : IO::supported_mesh_formats())
    list += (list.empty() ? "" : ", ") + f;
  return list;
}

/// The format name for `path` and `opt`, or Write_error naming the file and the supported formats.
inline std::string resolve_mesh_format(const std::string& path, const IO::Write_options& opt)
{
  std::string format = opt.format;
  const bool from_extension = format.empty();
  if(from_extension)
    format = std::filesystem::path(path).extension().string();
  if(!format.empty() && format.front() == '.')
    format.erase(0, 1);
  format = lower_case_format_name(format);
  const std::vector<std::string> all = IO::supported_mesh_formats();
  if(std::find(all.begin(), all.end(), format) != all.end())
    return format;
  if(!from_extension)
    throw IO::Write_error(path, "unknown mesh format '" + opt.format + "'; supported: " + supported_mesh_format_list());
  if(format.empty())
    throw IO::Write_error(path, "no file extension to choose the mesh format from; supported: " + supported_mesh_format_list());
  throw IO::Write_error(path, "unknown mesh file extension '." + format + "'; supported: " + supported_mesh_format_list());
}

template <typename FaceLabelMap>
struct Has_face_labels : std::true_type
{};
template <>
struct Has_face_labels<IO::No_face_labels> : std::false_type
{};

/*
  Copies `mesh` into a Write_soup, in the mesh's vertex and face order, and checks everything a
  format will need, so that nothing at all is written when a check fails.
*/
template <typename PolygonMesh, typename VertexPointMap, typename FaceLabelMap>
Write_soup make_write_soup(const std::string& path, const std::string& format,
                                                 bool binary, const PolygonMesh& mesh, VertexPointMap vpm,
                                                 const FaceLabelMap& labels)
{
  using vertex_descriptor = typename boost::graph_traits<PolygonMesh>::vertex_descriptor;
  using face_descriptor = typename boost::graph_traits<PolygonMesh>::face_descriptor;

  Write_soup soup;
  soup.points.reserve(num_vertices(mesh));
  soup.offsets.reserve(num_faces(mesh));
  const bool float32 = (format == "stl" && binary);

  // A hash map, not a dynamic property map: CGAL 5.5.1's dynamic map of a const Surface_mesh is a
  // vector of num_vertices() entries indexed by idx(), which overflows when the mesh has removed
  // (not yet collected) elements. Files need contiguous indices 0..n-1 in vertices() order.
  std::unordered_map<vertex_descriptor, std::int64_t, boost::hash<vertex_descriptor>> index;
  index.reserve(num_vertices(mesh));
  std::int64_t n = 0;
  for(vertex_descriptor v : vertices(mesh))
  {
    const auto& p = get(vpm, v);
    const std::array<double, 3> xyz = {CGAL::to_double(p.x()), CGAL::to_double(p.y()), CGAL::to_double(p.z())};
    for(double x : xyz)
    {
      if(!std::isfinite(x))
        throw IO::Write_error(path, "vertex " + std::to_string(n) + " has a non-finite coordinate");
      // Binary STL stores float32: a double beyond its range would silently become infinite.
      if(float32 && std::abs(x) > double(std::numeric_limits<float>::max()))
        throw IO::Write_error(path, "vertex " + std::to_string(n) +
                                  " has a coordinate beyond the float range of binary STL; write ASCII STL");
    }
    soup.points.push_back(xyz);
    index.emplace(v, n++);
  }

  std::size_t f_index = 0;
  for(face_descriptor f : faces(mesh))
  {
    std::size_t size = 0;
    for(vertex_descriptor v : CGAL::vertices_around_face(halfedge(f, mesh), mesh))
    {
      soup.connectivity.push_back(index.at(v));
      ++size;
    }
    if(size < 3)
      throw IO::Write_error(path, "face " + std::to_string(f_index) + " has fewer than 3 vertices");
    if(format == "stl" && size != 3)
      throw IO::Write_error(path, "STL stores triangles only, but face " + std::to_string(f_index) + " has " +
                                std::to_string(size) + " vertices; triangulate the mesh first");
    soup.offsets.push_back(std::int64_t(soup.connectivity.size()));
    soup.max_face_size = (std::max)(soup.max_face_size, size);

    if constexpr(Has_face_labels<FaceLabelMap>::value)
    {
      const Tube_face_label label = get(labels, f);
      const int kind = static_cast<int>(label.kind);
      if(kind < 0 || kind > 3)
        throw IO::Write_error(path, "face " + std::to_string(f_index) + " has an invalid kind " + std::to_string(kind));
      soup.labels.push_back(label);
    }
    ++f_index;
  }
  if(format == "stl" && soup.offsets.size() > std::size_t((std::numeric_limits<std::uint32_t>::max)()))
    throw IO::Write_error(path, "too many triangles for binary STL");
  (void)labels;
  return soup;
}

} // namespace internal

namespace IO {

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
  if constexpr(CGAL_tubes::internal::Has_face_labels<FaceLabelMap>::value)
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

  const std::string format = CGAL_tubes::internal::resolve_mesh_format(path, opt);
  const CGAL_tubes::internal::Write_soup soup = CGAL_tubes::internal::make_write_soup(path, format, opt.binary, mesh, vpm, labels);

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
