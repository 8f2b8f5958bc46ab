// Copyright (c) 2026 CGAL_tubes developers.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_TUBES_IO_INTERNAL_VTK_XML_H
#define CGAL_TUBES_IO_INTERNAL_VTK_XML_H

// The VTK XML formats (.vtp PolyData, .vtu UnstructuredGrid), read without VTK.
//
// DataArray encodings, as vtkXMLWriter / vtkXMLDataParser define them:
// - format="ascii": white-space separated numbers.
// - format="binary": base64 text inside the element. Uncompressed, ONE base64 stream holds
//   [nbytes][data], nbytes a UInt32 or UInt64 (VTKFile header_type, default UInt32).
//   With compressor="vtkZLibDataCompressor" the header [nblocks][blocksize][lastblocksize]
//   [compressed size of each block] is base64-encoded on its own (padded), followed by a second
//   base64 stream of the concatenated zlib blocks. lastblocksize 0 means the last block is full.
// - format="appended": the bytes live in <AppendedData> after a '_' marker; the DataArray's
//   offset counts from just after it, in bytes (encoding="raw") or in base64 characters
//   (encoding="base64"), and the layout at that offset is the same as for "binary".
// Header words and values follow byte_order (LittleEndian or BigEndian).

#include <CGAL_tubes/IO/Read_error.h>
#include <CGAL_tubes/IO/Read_options.h>
#include <CGAL_tubes/IO/internal/text_tokens.h>
#include <CGAL_tubes/IO/internal/base64.h>
#include <CGAL_tubes/IO/internal/vtk_arrays.h>

#include <pugixml.hpp>
#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>
#include <string>
#include <vector>

namespace CGAL_tubes {
namespace IO {
namespace internal {

/// Reads a whole stream as bytes, refused beyond `options.max_input_bytes` (no line cap: a
/// base64 array or a binary block is one "line").
inline std::string read_stream_bytes(std::istream& in, const std::string& file, const Read_options& options)
{
  Input_limits limits(file, options, false);
  return read_all_bytes(in, limits);
}

/// Reads a whole file as bytes; refuses a missing file and one beyond `options.max_input_bytes`.
inline std::string read_file_bytes(const std::string& path, const Read_options& options = {})
{
  std::ifstream in(path, std::ios::binary);
  if(!in) throw Read_error(path, 0, "cannot open the file");
  return read_stream_bytes(in, path, options);
}

/// 1-based line of a byte offset.
inline long line_of_offset(const std::string& text, std::ptrdiff_t offset)
{
  const auto end = text.begin() + std::min<std::ptrdiff_t>(std::max<std::ptrdiff_t>(offset, 0), std::ptrdiff_t(text.size()));
  return 1 + long(std::count(text.begin(), end, '\n'));
}

/// A parsed VTK XML document: the tree, with the appended bytes cut out (they are not XML).
struct Vtk_xml_document
{
  std::string file;
  std::string text;  ///< the XML text given to pugixml (appended data removed)
  pugi::xml_document doc;
  bool big_endian = false;
  std::size_t header_bytes = 4;
  bool compressed = false;
  bool has_appended = false;
  bool appended_base64 = false;
  std::string appended;  ///< bytes (raw) or base64 characters without white space, after the '_'
};

/// The element path of `node` for messages: VTKFile/PolyData/Piece/Points/DataArray[Name="Points"] (line 12).
inline std::string xml_path(const Vtk_xml_document& d, pugi::xml_node node)
{
  std::vector<std::string> parts;
  for(pugi::xml_node n = node; n && n.type() == pugi::node_element; n = n.parent())
  {
    std::string p = n.name();
    if(n.attribute("Name")) p += "[Name=\"" + std::string(n.attribute("Name").value()) + "\"]";
    else
    {
      int index = 0, count = 0;
      for(pugi::xml_node s = n.parent().child(n.name()); s; s = s.next_sibling(n.name()))
      {
        ++count;
        if(s == n) index = count;
      }
      if(count > 1) p += "[" + std::to_string(index) + "]";
    }
    parts.push_back(p);
  }
  std::string out;
  for(auto it = parts.rbegin(); it != parts.rend(); ++it) out += (out.empty() ? "" : "/") + *it;
  return out + " (line " + std::to_string(line_of_offset(d.text, node.offset_debug())) + ")";
}

inline Vtk_location xml_location(const Vtk_xml_document& d, pugi::xml_node node) { return {xml_path(d, node), 0}; }

/// Parses the file; refuses malformed XML with the line of the problem.
inline void parse_vtk_xml(std::string bytes, const std::string& path, Vtk_xml_document& d)
{
  d.file = path;
  // Cut out the appended block before parsing: raw bytes may contain '<', '&' or NUL.
  const std::size_t tag = bytes.find("<AppendedData");
  if(tag != std::string::npos)
  {
    const std::size_t open_end = bytes.find('>', tag);
    const std::size_t close = bytes.rfind("</AppendedData>");
    if(open_end == std::string::npos || close == std::string::npos || close < open_end)
      throw Read_error(path, line_of_offset(bytes, std::ptrdiff_t(tag)), "malformed XML: <AppendedData> is not closed");
    const std::size_t marker = bytes.find('_', open_end);
    if(marker == std::string::npos || marker > close)
      throw Read_error(path, line_of_offset(bytes, std::ptrdiff_t(tag)),
                       "<AppendedData> has no '_' marker before its data");
    d.has_appended = true;
    d.appended = bytes.substr(marker + 1, close - marker - 1);
    d.text = bytes.substr(0, open_end + 1) + bytes.substr(close);
  }
  else d.text = std::move(bytes);
  const pugi::xml_parse_result r = d.doc.load_buffer(d.text.data(), d.text.size(), pugi::parse_default);
  if(!r)
    throw Read_error(path, line_of_offset(d.text, r.offset), std::string("malformed XML: ") + r.description());
  pugi::xml_node root = d.doc.child("VTKFile");
  if(!root) throw Read_error(path, 0, "not a VTK XML file: no <VTKFile> root element");
  const std::string order = root.attribute("byte_order").as_string("LittleEndian");
  if(order != "LittleEndian" && order != "BigEndian")
    throw Read_error(path, xml_path(d, root), "unknown byte_order '" + order + "'");
  d.big_endian = order == "BigEndian";
  const std::string header = root.attribute("header_type").as_string("UInt32");
  if(header != "UInt32" && header != "UInt64")
    throw Read_error(path, xml_path(d, root), "unknown header_type '" + header + "' (UInt32 or UInt64)");
  d.header_bytes = header == "UInt64" ? 8 : 4;
  const std::string compressor = root.attribute("compressor").as_string("");
  if(!compressor.empty() && compressor != "vtkZLibDataCompressor")
    throw Read_error(path, xml_path(d, root), "unsupported compressor '" + compressor + "' (only vtkZLibDataCompressor)");
  d.compressed = !compressor.empty();
  if(d.has_appended)
  {
    pugi::xml_node app = root.child("AppendedData");
    const std::string enc = app.attribute("encoding").as_string("raw");
    if(enc != "raw" && enc != "base64")
      throw Read_error(path, xml_path(d, app), "unknown AppendedData encoding '" + enc + "'");
    d.appended_base64 = enc == "base64";
    if(d.appended_base64) d.appended = strip_whitespace(d.appended);
  }
}

inline std::size_t vtk_type_size(const std::string& type)
{
  if(type == "Int8" || type == "UInt8" || type == "Char" || type == "UChar") return 1;
  if(type == "Int16" || type == "UInt16") return 2;
  if(type == "Int32" || type == "UInt32" || type == "Float32") return 4;
  if(type == "Int64" || type == "UInt64" || type == "Float64") return 8;
  return 0;
}

/// Reads an unsigned word of `size` bytes at `p` in the file's byte order.
inline std::uint64_t read_word(const char* p, std::size_t size, bool big_endian)
{
  std::uint64_t v = 0;
  for(std::size_t i = 0; i < size; ++i)
  {
    const std::size_t k = big_endian ? i : size - 1 - i;
    v = (v << 8) | static_cast<unsigned char>(p[k]);
  }
  return v;
}

/// Converts `count` values of `type` from raw bytes to doubles.
inline std::vector<double> convert_values(const std::string& bytes, std::size_t first, std::size_t count,
                                          const std::string& type, bool big_endian)
{
  const std::size_t size = vtk_type_size(type);
  std::vector<double> out(count);
  for(std::size_t i = 0; i < count; ++i)
  {
    const std::uint64_t w = read_word(bytes.data() + first + i * size, size, big_endian);
    double v = 0;
    if(type == "Float32") { std::uint32_t u = std::uint32_t(w); float f; std::memcpy(&f, &u, 4); v = f; }
    else if(type == "Float64") { std::memcpy(&v, &w, 8); }
    else if(type[0] == 'U') v = double(w);
    else
    {
      // Sign-extend the two's-complement value of `size` bytes.
      const int shift = int(64 - 8 * size);
      v = double(std::int64_t(w << shift) >> shift);
    }
    out[i] = v;
  }
  return out;
}

/// Refuses an array whose non-zero values are mostly subnormal: no coordinate or radius is within
/// 1e-308 (float: 1e-38) of zero without being zero, but doubles or floats read in the wrong byte
/// order mostly are. A few (rounding noise near zero) are accepted.
inline void refuse_subnormal(const std::vector<double>& values, const std::string& type, const Vtk_xml_document& d,
                             const Vtk_location& where)
{
  if(type != "Float32" && type != "Float64") return;
  std::size_t nonzero = 0, tiny = 0, first = 0;
  for(std::size_t i = 0; i < values.size(); ++i)
  {
    const double v = values[i];
    if(v == 0) continue;
    ++nonzero;
    const bool sub = type == "Float32" ? std::abs(v) < double(std::numeric_limits<float>::min())
                                       : std::fpclassify(v) == FP_SUBNORMAL;
    if(sub && tiny++ == 0) first = i;
  }
  if(2 * tiny > nonzero)
    throw vtk_error(d.file, where, std::to_string(tiny) + " of the " + std::to_string(nonzero) +
                                       " non-zero values are subnormal (the first: value " + std::to_string(first) + ", " +
                                       number_text(values[first]) + "): the data is not in the byte_order the file declares (" +
                                       (d.big_endian ? "BigEndian" : "LittleEndian") + ")");
}

/// The bytes of a binary or appended array at `offset` of `stream` (base64 characters or raw bytes).
inline std::string vtk_binary_bytes(const Vtk_xml_document& d, const std::string& stream, std::size_t offset,
                                    bool base64, const Vtk_location& where)
{
  const std::size_t hb = d.header_bytes;
  try
  {
    // Takes `n` bytes of a stream starting at character/byte `at`; returns them and the characters used.
    auto take = [&](std::size_t at, std::size_t n, std::size_t& used) -> std::string {
      if(base64)
      {
        used = base64_length(n);
        std::string s = base64_decode(stream, at, used);
        s.resize(n);
        return s;
      }
      used = n;
      if(at > stream.size() || n > stream.size() - at)
        throw vtk_error(d.file, where, "binary data ends early (" + std::to_string(n) + " bytes needed at offset " +
                                           std::to_string(at) + ", " + std::to_string(stream.size()) + " available)");
      return stream.substr(at, n);
    };
    // In base64 the first word must be decoded from the start of its padded group.
    auto first_word = [&](std::size_t at) -> std::uint64_t {
      std::size_t used = 0;
      std::string s;
      if(base64) s = base64_decode(stream, at, std::min(base64_length(hb), stream.size() >= at ? (stream.size() - at) / 4 * 4 : 0));
      else s = take(at, hb, used);
      if(s.size() < hb) throw vtk_error(d.file, where, "binary data ends before its header");
      return read_word(s.data(), hb, d.big_endian);
    };
    if(!d.compressed)
    {
      const std::uint64_t nbytes = first_word(offset);
      if(nbytes > std::uint64_t(1) << 40) throw vtk_error(d.file, where, "implausible data size in the header");
      std::size_t used = 0;
      std::string all = take(offset, hb + std::size_t(nbytes), used);
      return all.substr(hb);
    }
    const std::uint64_t nblocks = first_word(offset);
    if(nblocks > (std::uint64_t(1) << 32)) throw vtk_error(d.file, where, "implausible number of compressed blocks");
    std::size_t used = 0;
    const std::string header = take(offset, hb * (3 + std::size_t(nblocks)), used);
    const std::uint64_t block = read_word(header.data() + hb, hb, d.big_endian);
    const std::uint64_t last = read_word(header.data() + 2 * hb, hb, d.big_endian);
    std::uint64_t total_compressed = 0;
    std::vector<std::uint64_t> sizes(nblocks);
    for(std::size_t b = 0; b < nblocks; ++b)
    {
      sizes[b] = read_word(header.data() + (3 + b) * hb, hb, d.big_endian);
      total_compressed += sizes[b];
    }
    if(total_compressed > stream.size() || block > (std::uint64_t(1) << 32) || last > block)
      throw vtk_error(d.file, where, "implausible compression header");
    std::size_t data_used = 0;
    const std::string packed = take(offset + used, std::size_t(total_compressed), data_used);
    std::string out;
    std::size_t at = 0;
    for(std::size_t b = 0; b < nblocks; ++b)
    {
      uLongf expected = uLongf(b + 1 == nblocks && last != 0 ? last : block);
      // Deflate expands 1032:1 at most: a larger claim is a broken header (or a zip bomb), refused
      // before its buffer is allocated.
      if(expected > 1032 * sizes[b] + 1024)
        throw vtk_error(d.file, where, "implausible compression header: block " + std::to_string(b) + " claims " +
                                           std::to_string(expected) + " bytes from " + std::to_string(sizes[b]) +
                                           " compressed (zlib expands 1032:1 at most)");
      std::string plain(expected, '\0');
      uLongf got = expected;
      const int rc = uncompress(reinterpret_cast<Bytef*>(&plain[0]), &got,
                                reinterpret_cast<const Bytef*>(packed.data() + at), uLong(sizes[b]));
      if(rc != Z_OK || got != expected)
        throw vtk_error(d.file, where, "zlib failure in compressed block " + std::to_string(b) + " (zlib code " +
                                           std::to_string(rc) + ", " + std::to_string(got) + " of " +
                                           std::to_string(expected) + " bytes)");
      out += plain;
      at += std::size_t(sizes[b]);
    }
    return out;
  }
  catch(const Base64_error& e)
  {
    throw vtk_error(d.file, where, std::string("bad base64 data: ") + e.what());
  }
}

/*!
  Decodes a DataArray into doubles, refusing a count other than `expected` (when not npos).
*/
inline std::vector<double> read_data_array(const Vtk_xml_document& d, pugi::xml_node node, std::size_t expected)
{
  const Vtk_location where = xml_location(d, node);
  const std::string type = node.attribute("type").as_string("");
  if(vtk_type_size(type) == 0) throw vtk_error(d.file, where, "unknown or missing DataArray type '" + type + "'");
  const std::string format = node.attribute("format").as_string("ascii");
  std::vector<double> values;
  if(format == "ascii")
  {
    const std::string text = node.child_value();
    const char* p = text.c_str();
    while(true)
    {
      while(*p == ' ' || *p == '\n' || *p == '\r' || *p == '\t') ++p;
      if(*p == '\0') break;
      char* end = nullptr;
      const double v = std::strtod(p, &end);
      if(end == p || (*end != '\0' && *end != ' ' && *end != '\n' && *end != '\r' && *end != '\t'))
      {
        const char* e = p;
        while(*e && *e != ' ' && *e != '\n' && *e != '\r' && *e != '\t') ++e;
        throw vtk_error(d.file, where, "bad number '" + std::string(p, e) + "' (value " + std::to_string(values.size()) + ")");
      }
      values.push_back(v);
      p = end;
    }
  }
  else
  {
    std::string bytes;
    if(format == "binary")
      bytes = vtk_binary_bytes(d, strip_whitespace(node.child_value()), 0, true, where);
    else if(format == "appended")
    {
      if(!d.has_appended) throw vtk_error(d.file, where, "format=\"appended\" but the file has no <AppendedData>");
      if(!node.attribute("offset")) throw vtk_error(d.file, where, "appended DataArray without an offset");
      const long long offset = node.attribute("offset").as_llong(-1);
      if(offset < 0) throw vtk_error(d.file, where, "bad offset '" + std::string(node.attribute("offset").value()) + "'");
      bytes = vtk_binary_bytes(d, d.appended, std::size_t(offset), d.appended_base64, where);
    }
    else throw vtk_error(d.file, where, "unknown DataArray format '" + format + "'");
    const std::size_t size = vtk_type_size(type);
    if(bytes.size() % size != 0)
      throw vtk_error(d.file, where, "wrong number of values: " + std::to_string(bytes.size()) +
                                         " bytes is not a whole number of " + type + " values");
    values = convert_values(bytes, 0, bytes.size() / size, type, d.big_endian);
    refuse_subnormal(values, type, d, where);
  }
  if(expected != std::size_t(-1) && values.size() != expected)
    throw vtk_error(d.file, where, "wrong number of values: " + std::to_string(values.size()) + " found, " +
                                       std::to_string(expected) + " expected");
  return values;
}

/// The DataArray child of `parent` named `name` (or the first DataArray when `name` is empty).
inline pugi::xml_node find_data_array(pugi::xml_node parent, const std::string& name)
{
  for(pugi::xml_node a = parent.child("DataArray"); a; a = a.next_sibling("DataArray"))
    if(name.empty() || name == a.attribute("Name").as_string()) return a;
  return pugi::xml_node();
}

inline std::size_t piece_count(const Vtk_xml_document& d, pugi::xml_node piece, const char* attribute)
{
  const pugi::xml_attribute a = piece.attribute(attribute);
  if(!a) return 0;
  long long n = -1;
  if(parse_integer(trim(a.value()), n) != Number_status::ok || n < 0)
    throw vtk_error(d.file, xml_location(d, piece), std::string("bad ") + attribute + " '" + printable(a.value()) +
                                                          "' (a whole number >= 0 expected)");
  return std::size_t(n);
}

inline const char* vtk_cell_type_name(int t)
{
  switch(t)
  {
  case 1: return "VTK_VERTEX"; case 2: return "VTK_POLY_VERTEX"; case 3: return "VTK_LINE";
  case 4: return "VTK_POLY_LINE"; case 5: return "VTK_TRIANGLE"; case 6: return "VTK_TRIANGLE_STRIP";
  case 7: return "VTK_POLYGON"; case 8: return "VTK_PIXEL"; case 9: return "VTK_QUAD"; case 10: return "VTK_TETRA";
  case 12: return "VTK_HEXAHEDRON"; case 13: return "VTK_WEDGE"; case 14: return "VTK_PYRAMID";
  case 21: return "VTK_QUADRATIC_EDGE";
  default: return "a non-line cell type";
  }
}

/// Keeps the line cells (types 3 and 4) of an unstructured grid; reports what else was ignored.
inline void keep_line_cells(std::vector<std::vector<std::size_t>>& cells, const std::vector<int>& types,
                            std::size_t first_cell, std::vector<std::string>& warnings)
{
  std::vector<std::vector<std::size_t>> kept(cells.begin(), cells.begin() + std::ptrdiff_t(first_cell));
  std::vector<std::size_t> ignored(80, 0);
  for(std::size_t c = first_cell; c < cells.size(); ++c)
  {
    const int t = types[c - first_cell];
    if(t == 3 || t == 4) kept.push_back(std::move(cells[c]));
    else ++ignored[std::size_t(std::clamp(t, 0, 79))];
  }
  for(int t = 0; t < 80; ++t)
    if(ignored[std::size_t(t)] > 0)
      warnings.push_back(std::to_string(ignored[std::size_t(t)]) + " cell" + (ignored[std::size_t(t)] > 1 ? "s" : "") +
                         " of type " + std::to_string(t) + " (" + vtk_cell_type_name(t) +
                         ") ignored: only line cells (VTK_LINE, VTK_POLY_LINE) are centerlines");
  cells.swap(kept);
}

/// Appends a piece's points; returns its NumberOfPoints.
inline std::size_t read_piece_points(const Vtk_xml_document& d, pugi::xml_node piece, Vtk_polylines& out)
{
  const std::size_t np = piece_count(d, piece, "NumberOfPoints");
  const std::size_t base = out.points.size();
  pugi::xml_node points = piece.child("Points");
  pugi::xml_node points_array = find_data_array(points, "");
  if(!points || !points_array) throw vtk_error(d.file, xml_location(d, piece), "missing <Points> (with a DataArray)");
  if(points_array.attribute("NumberOfComponents").as_int(1) != 3)
    throw vtk_error(d.file, xml_location(d, points_array), "points must have 3 components");
  const std::vector<double> xyz = read_data_array(d, points_array, 3 * np);
  for(std::size_t i = 0; i < np; ++i) out.points.push_back({xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]});
  check_points(out.points, base, d.file, xml_location(d, points_array));
  return np;
}

/// Appends a PolyData piece's Lines (its points start at `base`); reports the other cells as ignored.
inline void read_piece_lines(const Vtk_xml_document& d, pugi::xml_node piece, std::size_t np, std::size_t base,
                             Vtk_polylines& out)
{
  for(const char* other : {"Verts", "Strips", "Polys"})
  {
    const std::size_t n = piece_count(d, piece, (std::string("NumberOf") + other).c_str());
    if(n > 0)
      out.warnings.push_back(std::to_string(n) + " " + other + " cell" + (n > 1 ? "s" : "") +
                             " ignored: only Lines are centerlines");
  }
  const std::size_t nl = piece_count(d, piece, "NumberOfLines");
  pugi::xml_node lines = piece.child("Lines");
  if(nl == 0) return;
  if(!lines) throw vtk_error(d.file, xml_location(d, piece), "NumberOfLines is " + std::to_string(nl) + " but <Lines> is missing");
  pugi::xml_node conn = find_data_array(lines, "connectivity"), offs = find_data_array(lines, "offsets");
  if(!conn || !offs) throw vtk_error(d.file, xml_location(d, lines), "<Lines> needs DataArrays 'connectivity' and 'offsets'");
  const std::vector<double> offsets = read_data_array(d, offs, nl);
  const std::vector<double> connectivity = read_data_array(d, conn, std::size_t(-1));
  split_cells(connectivity, offsets, 0, np, base, d.file, xml_location(d, conn), xml_location(d, offs), out.lines);
}

/// Appends an UnstructuredGrid piece's line cells (its points start at `base`).
inline void read_piece_line_cells(const Vtk_xml_document& d, pugi::xml_node piece, std::size_t np, std::size_t base,
                                  Vtk_polylines& out)
{
  const std::size_t first_cell = out.lines.size();
  const std::size_t nc = piece_count(d, piece, "NumberOfCells");
  pugi::xml_node cells = piece.child("Cells");
  if(nc == 0) return;
  if(!cells) throw vtk_error(d.file, xml_location(d, piece), "NumberOfCells is " + std::to_string(nc) + " but <Cells> is missing");
  pugi::xml_node conn = find_data_array(cells, "connectivity"), offs = find_data_array(cells, "offsets"),
                 types = find_data_array(cells, "types");
  if(!conn || !offs || !types)
    throw vtk_error(d.file, xml_location(d, cells), "<Cells> needs DataArrays 'connectivity', 'offsets' and 'types'");
  const std::vector<double> offsets = read_data_array(d, offs, nc);
  const std::vector<double> connectivity = read_data_array(d, conn, std::size_t(-1));
  const std::vector<double> tv = read_data_array(d, types, nc);
  split_cells(connectivity, offsets, 0, np, base, d.file, xml_location(d, conn), xml_location(d, offs), out.lines);
  std::vector<int> t(tv.begin(), tv.end());
  keep_line_cells(out.lines, t, first_cell, out.warnings);
}

/// Appends a piece's radii. The first piece chooses the array (`radius_name` empty), the later
/// pieces must have the array of that name, so that every piece's radii mean the same.
inline void read_piece_radii(const Vtk_xml_document& d, pugi::xml_node piece, std::size_t np, std::size_t base,
                             const Read_options& options, std::string& radius_name, Vtk_polylines& out)
{
  pugi::xml_node point_data = piece.child("PointData");
  std::vector<Vtk_array_info> arrays;
  std::vector<pugi::xml_node> nodes;
  for(pugi::xml_node a = point_data.child("DataArray"); a; a = a.next_sibling("DataArray"))
  {
    arrays.push_back({a.attribute("Name").as_string(""), a.attribute("NumberOfComponents").as_int(1), xml_location(d, a)});
    nodes.push_back(a);
  }
  const Vtk_location where = point_data ? xml_location(d, point_data) : xml_location(d, piece);
  std::size_t chosen = arrays.size();
  if(radius_name.empty())
  {
    chosen = select_radius_array(arrays, options, d.file, where, &out.warnings);
    radius_name = arrays[chosen].name;
  }
  else
  {
    Read_options by_name = options;
    by_name.radius_array = radius_name;
    chosen = select_radius_array(arrays, by_name, d.file, where);
  }
  const std::vector<double> r = read_data_array(d, nodes[chosen], np);
  out.radii.insert(out.radii.end(), r.begin(), r.end());
  check_radii(out.radii, base, radius_name, options, d.file, arrays[chosen].where, out.warnings);
}

/*!
  Reads the points, line cells and chosen radius array of a .vtp or .vtu file, every piece.
  `format` becomes "vtp" or "vtu" from the VTKFile type.
*/
inline Vtk_polylines read_vtk_xml_polylines(std::string bytes, const std::string& path, const Read_options& options,
                                           std::string& format)
{
  Vtk_xml_document d;
  parse_vtk_xml(std::move(bytes), path, d);
  pugi::xml_node root = d.doc.child("VTKFile");
  const std::string type = root.attribute("type").as_string("");
  if(type != "PolyData" && type != "UnstructuredGrid")
    throw Read_error(path, xml_path(d, root), "VTKFile type '" + type +
                                                  "' has no line cells; expected PolyData or UnstructuredGrid");
  format = type == "PolyData" ? "vtp" : "vtu";
  pugi::xml_node dataset = root.child(type.c_str());
  if(!dataset) throw Read_error(path, xml_path(d, root), "missing <" + type + "> element");
  Vtk_polylines out;
  std::string radius_name;
  std::size_t pieces = 0;
  for(pugi::xml_node piece = dataset.child("Piece"); piece; piece = piece.next_sibling("Piece"))
  {
    ++pieces;
    const std::size_t base = out.points.size();
    const std::size_t np = read_piece_points(d, piece, out);
    if(type == "PolyData") read_piece_lines(d, piece, np, base, out);
    else read_piece_line_cells(d, piece, np, base, out);
    read_piece_radii(d, piece, np, base, options, radius_name, out);
  }
  if(pieces == 0) throw Read_error(path, xml_path(d, dataset), "no <Piece> element");
  if(out.lines.empty())
    throw Read_error(path, xml_path(d, dataset), "no line cells (a centerline file needs " +
                                                      std::string(type == "PolyData" ? "<Lines>" : "cells of type 3 or 4") + ")");
  return out;
}

} // namespace internal
} // namespace IO
} // namespace CGAL_tubes

#endif // CGAL_TUBES_IO_INTERNAL_VTK_XML_H
