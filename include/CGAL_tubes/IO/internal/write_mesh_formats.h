// Copyright (c) 2026 CGAL_tubes developers.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_TUBES_IO_INTERNAL_WRITE_MESH_FORMATS_H
#define CGAL_TUBES_IO_INTERNAL_WRITE_MESH_FORMATS_H

// The format writers behind IO/write_tube_mesh.h. They work on a flat polygon soup that
// `make_write_soup()` extracts from any FaceGraph and validates first, so that (1) every check
// happens before a single byte is written and (2) the writers have no templates on the mesh type:
// each is compiled once, whatever the mesh.

#include <CGAL_tubes/IO/Write_error.h>
#include <CGAL_tubes/Tube_mesh_labels.h>

#include <CGAL/boost/graph/iterator.h>
#include <CGAL/number_utils.h>

#include <boost/functional/hash.hpp>
#include <boost/graph/graph_traits.hpp>
#include <boost/property_map/property_map.hpp>

#include <algorithm>
#include <array>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <locale>
#include <ostream>
#include <random>
#include <sstream>
#include <string>
#include <system_error>
#include <unordered_map>
#include <vector>

#if defined(_WIN32)
#include <process.h>
#else
#include <fcntl.h>
#include <unistd.h>
#endif

namespace CGAL_tubes {
namespace internal {

/// The mesh as the writers see it: points, faces as CSR arrays (VTK's own layout), optional labels.
struct Write_soup
{
  std::vector<std::array<double, 3>> points;
  std::vector<std::int64_t> connectivity; ///< vertex indices of all faces, face after face
  std::vector<std::int64_t> offsets;      ///< end of each face in `connectivity` (VTK convention)
  std::vector<Tube_face_label> labels;    ///< empty when the caller passed no label map
  std::size_t max_face_size = 0;

  std::size_t number_of_faces() const { return offsets.size(); }
  std::int64_t face_begin(std::size_t f) const { return f == 0 ? 0 : offsets[f - 1]; }
  std::int64_t face_end(std::size_t f) const { return offsets[f]; }
  bool has_labels() const { return !labels.empty(); }
};

/// The format name in lower case (format names are case-insensitive).
inline std::string lower_case_format_name(std::string s)
{
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return s;
}

// ---------------------------------------------------------------------------------------------
// From a mesh to the soup

/*
  Copies `mesh` into a Write_soup, in the mesh's vertex and face order, and checks everything a
  format will need, so that nothing at all is written when a check fails. `labels` is read only
  `with_labels`.
*/
template <bool with_labels, typename PolygonMesh, typename VertexPointMap, typename FaceLabelMap>
Write_soup make_write_soup(const std::string& path, const std::string& format, bool binary, const PolygonMesh& mesh,
                           VertexPointMap vpm, const FaceLabelMap& labels)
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

    if constexpr(with_labels)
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

// ---------------------------------------------------------------------------------------------
// Low-level output helpers

/// Sets a stream up for ASCII numbers: C locale (a user's global locale must not turn the decimal
/// point into a comma) and max_digits10, so every double reads back bit-identical.
inline void setup_ascii_stream(std::ostream& os)
{
  os.imbue(std::locale::classic());
  os.precision(std::numeric_limits<double>::max_digits10);
}

/// Collects little-endian bytes and hands them to the stream in large blocks. Bytes are composed by
/// shifts, so the output is little-endian on any host.
class Binary_buffer
{
public:
  explicit Binary_buffer(std::ostream& os) : os_(os) { buffer_.reserve(capacity); }
  ~Binary_buffer() { flush(); }
  Binary_buffer(const Binary_buffer&) = delete;
  Binary_buffer& operator=(const Binary_buffer&) = delete;

  template <typename T>
  void put(T value)
  {
    static_assert(std::is_arithmetic<T>::value, "arithmetic types only");
    using U = std::conditional_t<sizeof(T) == 1, std::uint8_t,
              std::conditional_t<sizeof(T) == 2, std::uint16_t,
              std::conditional_t<sizeof(T) == 4, std::uint32_t, std::uint64_t>>>;
    static_assert(sizeof(U) == sizeof(T), "unsupported size");
    U bits;
    std::memcpy(&bits, &value, sizeof(T));
    for(std::size_t i = 0; i < sizeof(T); ++i)
      buffer_.push_back(static_cast<char>((bits >> (8 * i)) & 0xFFu));
    if(buffer_.size() >= capacity)
      flush();
  }
  void put_bytes(const char* data, std::size_t n)
  {
    buffer_.insert(buffer_.end(), data, data + n);
    if(buffer_.size() >= capacity)
      flush();
  }
  void flush()
  {
    if(!buffer_.empty())
      os_.write(buffer_.data(), static_cast<std::streamsize>(buffer_.size()));
    buffer_.clear();
  }

private:
  static constexpr std::size_t capacity = 1 << 16;
  std::ostream& os_;
  std::vector<char> buffer_;
};

/// Splits a free-text comment into lines (for formats whose comments are line based).
inline std::vector<std::string> comment_lines(const std::string& comment)
{
  std::vector<std::string> lines;
  std::string line;
  for(char c : comment)
  {
    if(c == '\n')
    {
      lines.push_back(line);
      line.clear();
    }
    else if(c != '\r')
      line.push_back(c);
  }
  if(!line.empty())
    lines.push_back(line);
  return lines;
}

inline std::array<double, 3> face_unit_normal(const Write_soup& soup, std::size_t f)
{
  const auto& a = soup.points[std::size_t(soup.connectivity[std::size_t(soup.face_begin(f))])];
  const auto& b = soup.points[std::size_t(soup.connectivity[std::size_t(soup.face_begin(f)) + 1])];
  const auto& c = soup.points[std::size_t(soup.connectivity[std::size_t(soup.face_begin(f)) + 2])];
  const double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
  const double v[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
  std::array<double, 3> n = {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
  const double len = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
  if(len > 0 && std::isfinite(len))
    for(double& x : n)
      x /= len;
  else
    n = {0., 0., 0.}; // degenerate triangle: STL readers take a zero normal as "compute it yourself"
  return n;
}

/// OBJ group name of a label: `branch_<link>`, `junction_<node>`, `root_cap_<node>`, `leaf_cap_<node>`.
inline std::string obj_group_name(const Tube_face_label& l)
{
  const int id = (l.kind == Tube_face_kind::BRANCH) ? l.link : l.node;
  return std::string(to_string(l.kind)) + "_" + std::to_string(id);
}

// ---------------------------------------------------------------------------------------------
// The formats

/// OFF (ASCII only). Comment lines `# ...` follow the `OFF` keyword, where CGAL's and most readers
/// accept them. No labels: OFF has no face attributes beyond colours.
inline void write_OFF(std::ostream& os, const Write_soup& soup, const std::string& comment)
{
  setup_ascii_stream(os);
  os << "OFF\n";
  for(const std::string& line : comment_lines(comment))
    os << "# " << line << '\n';
  os << soup.points.size() << ' ' << soup.number_of_faces() << " 0\n";
  for(const auto& p : soup.points)
    os << p[0] << ' ' << p[1] << ' ' << p[2] << '\n';
  for(std::size_t f = 0; f < soup.number_of_faces(); ++f)
  {
    os << (soup.face_end(f) - soup.face_begin(f));
    for(std::int64_t i = soup.face_begin(f); i < soup.face_end(f); ++i)
      os << ' ' << soup.connectivity[std::size_t(i)];
    os << '\n';
  }
}

/// Wavefront OBJ (ASCII only). Labels become groups (`g branch_3`, `g junction_1`, ...), emitted
/// whenever the label changes along the face order, so the face order stays the mesh's (OBJ allows a
/// group to be reopened).
inline void write_OBJ(std::ostream& os, const Write_soup& soup, const std::string& comment)
{
  setup_ascii_stream(os);
  for(const std::string& line : comment_lines(comment))
    os << "# " << line << '\n';
  for(const auto& p : soup.points)
    os << "v " << p[0] << ' ' << p[1] << ' ' << p[2] << '\n';
  std::string current_group;
  for(std::size_t f = 0; f < soup.number_of_faces(); ++f)
  {
    if(soup.has_labels())
    {
      std::string group = obj_group_name(soup.labels[f]);
      if(group != current_group)
      {
        os << "g " << group << '\n';
        current_group = std::move(group);
      }
    }
    os << 'f';
    for(std::int64_t i = soup.face_begin(f); i < soup.face_end(f); ++i)
      os << ' ' << (soup.connectivity[std::size_t(i)] + 1); // OBJ indices are 1-based
    os << '\n';
  }
}

/// PLY 1.0, `binary_little_endian` or `ascii`. Vertices `double x y z`; faces
/// `list uchar int vertex_indices` (`list int int` when a face has more than 255 vertices), then,
/// with labels, `int link`, `int node`, `uchar kind` and a header comment giving kind's meaning.
inline void write_PLY(std::ostream& os, const Write_soup& soup, bool binary, const std::string& comment)
{
  setup_ascii_stream(os);
  const bool wide_lists = soup.max_face_size > 255;
  os << "ply\n" << (binary ? "format binary_little_endian 1.0\n" : "format ascii 1.0\n");
  for(const std::string& line : comment_lines(comment))
    os << "comment " << line << '\n';
  if(soup.has_labels())
    os << "comment kind 0=branch 1=junction 2=root_cap 3=leaf_cap\n"
       << "comment link and node index the Centerline_topology; -1 = none\n";
  os << "element vertex " << soup.points.size() << '\n'
     << "property double x\nproperty double y\nproperty double z\n"
     << "element face " << soup.number_of_faces() << '\n'
     << (wide_lists ? "property list int int vertex_indices\n" : "property list uchar int vertex_indices\n");
  if(soup.has_labels())
    os << "property int link\nproperty int node\nproperty uchar kind\n";
  os << "end_header\n";

  if(binary)
  {
    Binary_buffer out(os);
    for(const auto& p : soup.points)
      for(double x : p)
        out.put(x);
    for(std::size_t f = 0; f < soup.number_of_faces(); ++f)
    {
      const std::int64_t n = soup.face_end(f) - soup.face_begin(f);
      if(wide_lists)
        out.put(static_cast<std::int32_t>(n));
      else
        out.put(static_cast<std::uint8_t>(n));
      for(std::int64_t i = soup.face_begin(f); i < soup.face_end(f); ++i)
        out.put(static_cast<std::int32_t>(soup.connectivity[std::size_t(i)]));
      if(soup.has_labels())
      {
        out.put(static_cast<std::int32_t>(soup.labels[f].link));
        out.put(static_cast<std::int32_t>(soup.labels[f].node));
        out.put(static_cast<std::uint8_t>(soup.labels[f].kind));
      }
    }
    return;
  }
  for(const auto& p : soup.points)
    os << p[0] << ' ' << p[1] << ' ' << p[2] << '\n';
  for(std::size_t f = 0; f < soup.number_of_faces(); ++f)
  {
    os << (soup.face_end(f) - soup.face_begin(f));
    for(std::int64_t i = soup.face_begin(f); i < soup.face_end(f); ++i)
      os << ' ' << soup.connectivity[std::size_t(i)];
    if(soup.has_labels())
      os << ' ' << soup.labels[f].link << ' ' << soup.labels[f].node << ' ' << static_cast<int>(soup.labels[f].kind);
    os << '\n';
  }
}

/// STL, binary (80-byte header, float32 normals and vertices) or ASCII (full double precision).
/// Triangles only; the public function has checked that. The binary header never starts with
/// "solid", which readers (CGAL's included) take as the mark of an ASCII file.
inline void write_STL(std::ostream& os, const Write_soup& soup, bool binary, const std::string& comment)
{
  std::string text;
  for(const std::string& line : comment_lines(comment))
    text += (text.empty() ? "" : " ") + line;
  if(binary)
  {
    std::string header = "CGAL_tubes binary STL" + (text.empty() ? std::string() : ": " + text);
    header.resize(80, ' ');
    Binary_buffer out(os);
    out.put_bytes(header.data(), 80);
    out.put(static_cast<std::uint32_t>(soup.number_of_faces()));
    for(std::size_t f = 0; f < soup.number_of_faces(); ++f)
    {
      for(double x : face_unit_normal(soup, f))
        out.put(static_cast<float>(x));
      for(std::int64_t i = soup.face_begin(f); i < soup.face_end(f); ++i)
        for(double x : soup.points[std::size_t(soup.connectivity[std::size_t(i)])])
          out.put(static_cast<float>(x));
      out.put(std::uint16_t(0)); // attribute byte count
    }
    return;
  }
  // The solid name is one token on most readers' terms: the comment with blanks made underscores.
  std::string name = text.empty() ? std::string("cgal_tubes") : text;
  for(char& c : name)
    if(c == ' ' || c == '\t')
      c = '_';
  setup_ascii_stream(os);
  os << "solid " << name << '\n';
  for(std::size_t f = 0; f < soup.number_of_faces(); ++f)
  {
    const auto n = face_unit_normal(soup, f);
    os << "facet normal " << n[0] << ' ' << n[1] << ' ' << n[2] << "\n  outer loop\n";
    for(std::int64_t i = soup.face_begin(f); i < soup.face_end(f); ++i)
    {
      const auto& p = soup.points[std::size_t(soup.connectivity[std::size_t(i)])];
      os << "    vertex " << p[0] << ' ' << p[1] << ' ' << p[2] << '\n';
    }
    os << "  endloop\nendfacet\n";
  }
  os << "endsolid " << name << '\n';
}

/// Base64 (RFC 4648, with padding) of a byte string.
inline std::string base64_encode(const std::string& bytes)
{
  static const char table[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for(; i + 2 < bytes.size(); i += 3)
  {
    const std::uint32_t v = (std::uint32_t(std::uint8_t(bytes[i])) << 16) |
                            (std::uint32_t(std::uint8_t(bytes[i + 1])) << 8) | std::uint8_t(bytes[i + 2]);
    out += table[(v >> 18) & 63];
    out += table[(v >> 12) & 63];
    out += table[(v >> 6) & 63];
    out += table[v & 63];
  }
  if(i < bytes.size())
  {
    std::uint32_t v = std::uint32_t(std::uint8_t(bytes[i])) << 16;
    if(i + 1 < bytes.size())
      v |= std::uint32_t(std::uint8_t(bytes[i + 1])) << 8;
    out += table[(v >> 18) & 63];
    out += table[(v >> 12) & 63];
    out += (i + 1 < bytes.size()) ? table[(v >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}

/// One VTK XML DataArray. Binary: base64 of the UInt64 byte count followed by the little-endian
/// values, encoded as ONE stream — what vtkXMLDataParser::ReadUncompressedData expects (it seeks
/// to `header size + offset` in the decoded stream, so header and data must not be padded apart).
template <typename Out, typename Range>
void write_VTP_data_array(std::ostream& os, const char* type, const char* name, int components,
                          const Range& values, std::size_t count, bool binary)
{
  os << "        <DataArray type=\"" << type << "\" Name=\"" << name << '"';
  if(components > 1)
    os << " NumberOfComponents=\"" << components << '"';
  os << " format=\"" << (binary ? "binary" : "ascii") << "\">\n          ";
  if(binary)
  {
    std::ostringstream raw(std::ios::binary);
    {
      Binary_buffer out(raw);
      out.put(static_cast<std::uint64_t>(count * sizeof(Out)));
      for(std::size_t i = 0; i < count; ++i)
        out.put(static_cast<Out>(values(i)));
    }
    os << base64_encode(raw.str());
  }
  else
  {
    for(std::size_t i = 0; i < count; ++i)
    {
      if(i > 0)
        os << ((i % (components > 1 ? 3 * components : 12) == 0) ? "\n          " : " ");
      if(sizeof(Out) == 1)
        os << static_cast<int>(values(i));
      else
        os << static_cast<Out>(values(i));
    }
  }
  os << "\n        </DataArray>\n";
}

/// XML comments may not contain "--" nor end with '-'.
inline std::string xml_comment_text(const std::string& comment)
{
  std::string out;
  for(char c : comment)
  {
    if(c == '-' && !out.empty() && out.back() == '-')
      out += ' ';
    out += c;
  }
  return out;
}

/// VTK XML PolyData (.vtp), `version="1.0"`, little-endian, UInt64 headers; DataArrays inline, in
/// base64 `binary` or `ascii` format. Points Float64 x3; Polys `connectivity` and `offsets` Int64;
/// with labels, CellData Int32 arrays `link`, `node`, `kind` (kind: 0=branch 1=junction
/// 2=root_cap 3=leaf_cap). The comment goes into an XML comment before the root element.
inline void write_VTP(std::ostream& os, const Write_soup& soup, bool binary, const std::string& comment)
{
  setup_ascii_stream(os);
  os << "<?xml version=\"1.0\"?>\n";
  if(!comment.empty())
    os << "<!-- " << xml_comment_text(comment) << " -->\n";
  os << "<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n"
     << "  <PolyData>\n"
     << "    <Piece NumberOfPoints=\"" << soup.points.size() << "\" NumberOfVerts=\"0\" NumberOfLines=\"0\""
     << " NumberOfStrips=\"0\" NumberOfPolys=\"" << soup.number_of_faces() << "\">\n";
  if(soup.has_labels())
  {
    os << "      <CellData Scalars=\"kind\">\n";
    write_VTP_data_array<std::int32_t>(os, "Int32", "link", 1,
                                       [&](std::size_t i) { return soup.labels[i].link; }, soup.labels.size(), binary);
    write_VTP_data_array<std::int32_t>(os, "Int32", "node", 1,
                                       [&](std::size_t i) { return soup.labels[i].node; }, soup.labels.size(), binary);
    write_VTP_data_array<std::int32_t>(os, "Int32", "kind", 1,
                                       [&](std::size_t i) { return static_cast<int>(soup.labels[i].kind); },
                                       soup.labels.size(), binary);
    os << "      </CellData>\n";
  }
  os << "      <Points>\n";
  write_VTP_data_array<double>(os, "Float64", "Points", 3,
                               [&](std::size_t i) { return soup.points[i / 3][i % 3]; }, 3 * soup.points.size(), binary);
  os << "      </Points>\n      <Polys>\n";
  write_VTP_data_array<std::int64_t>(os, "Int64", "connectivity", 1,
                                     [&](std::size_t i) { return soup.connectivity[i]; }, soup.connectivity.size(), binary);
  write_VTP_data_array<std::int64_t>(os, "Int64", "offsets", 1,
                                     [&](std::size_t i) { return soup.offsets[i]; }, soup.offsets.size(), binary);
  os << "      </Polys>\n    </Piece>\n  </PolyData>\n</VTKFile>\n";
}

// ---------------------------------------------------------------------------------------------
// Atomic file replacement

inline long current_process_id()
{
#if defined(_WIN32)
  return static_cast<long>(_getpid());
#else
  return static_cast<long>(::getpid());
#endif
}

/*
  Writes `path` through `body` so that the target is either the complete new file or untouched:
  the bytes go to "<path>.tmp-<pid>-<random>" in the target's directory (same file system, so the
  final rename is atomic), which is created exclusively, flushed, closed (and fsync'ed on POSIX),
  then renamed over the target. On any failure the temporary file is removed and Write_error is
  thrown. A symbolic link as target is followed (the link stays, its target is replaced), and an
  existing target's permission bits are carried over to the new file.
*/
inline void write_file_atomically(const std::string& path, const std::function<void(std::ostream&)>& body)
{
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::path target(path);
  if(fs::is_symlink(target, ec))
  {
    const fs::path resolved = fs::canonical(target, ec);
    if(!ec)
      target = resolved;
  }
  const fs::file_status target_status = fs::status(target, ec);
  const bool target_exists = fs::exists(target_status);
  if(fs::is_directory(target_status))
    throw IO::Write_error(path, "is a directory");

  // A fresh random_device per call: the name only needs to be unlikely to collide; no global RNG.
  std::random_device rd;
  std::string tmp;
  for(int attempt = 0;; ++attempt)
  {
    const std::uint64_t r = (std::uint64_t(rd()) << 32) ^ std::uint64_t(rd());
    char hex[17];
    std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(r));
    tmp = target.string() + ".tmp-" + std::to_string(current_process_id()) + "-" + hex;
    // "x": exclusive creation (C11 / C++17 fopen), so we never clobber someone else's file.
    errno = 0;
    if(std::FILE* f = std::fopen(tmp.c_str(), "wbx"))
    {
      std::fclose(f);
      break;
    }
    if(errno != EEXIST || attempt >= 16)
    {
      const std::string reason = errno != 0 ? std::strerror(errno) : "unknown error";
      throw IO::Write_error(path, "cannot create a temporary file in the target directory: " + reason);
    }
  }

  try
  {
    if(target_exists)
      fs::permissions(tmp, target_status.permissions(), fs::perm_options::replace, ec); // best effort
    {
      std::ofstream os(tmp, std::ios::binary | std::ios::trunc);
      if(!os)
        throw IO::Write_error(path, "cannot open the temporary file " + tmp);
      body(os);
      os.flush();
      if(!os)
        throw IO::Write_error(path, "write failed (disk full?)");
      os.close();
      if(os.fail())
        throw IO::Write_error(path, "closing the file failed");
    }
#if !defined(_WIN32)
    // Make the data durable before the rename publishes it: a crash then leaves old or new, never a
    // renamed empty file.
    const int fd = ::open(tmp.c_str(), O_RDONLY);
    if(fd >= 0)
    {
      const int rc = ::fsync(fd);
      ::close(fd);
      if(rc != 0)
        throw IO::Write_error(path, std::string("fsync failed: ") + std::strerror(errno));
    }
#endif
    fs::rename(tmp, target, ec); // replaces an existing file atomically (MoveFileEx on Windows)
    if(ec)
      throw IO::Write_error(path, "cannot replace the file: " + ec.message());
  }
  catch(...)
  {
    std::error_code ignored;
    fs::remove(tmp, ignored);
    throw;
  }
}

} // namespace internal
} // namespace CGAL_tubes

#endif // CGAL_TUBES_IO_INTERNAL_WRITE_MESH_FORMATS_H
