// Copyright (c) 2026 CGAL_tubes developers.
// SPDX-License-Identifier: GPL-3.0-or-later

// Tests of the VTK centerline readers (.vtp, .vtu, legacy .vtk) and the GXL reader. Inputs are
// written by a small VTK encoder of the test's own (base64, zlib blocks, headers, byte orders),
// written from the VTK file-format description independently of the reader.

#include "test_utilities.h"

#include <CGAL_tubes/IO/read_GXL.h>
#include <CGAL_tubes/IO/read_VTK_centerlines.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Simple_cartesian.h>

#include <catch2/catch.hpp>
#include <zlib.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using Epick = CGAL::Exact_predicates_inexact_constructions_kernel;
using SC = CGAL::Simple_cartesian<double>;
using CGAL_tubes::Centerline_input;
using CGAL_tubes::IO::Read_error;
using CGAL_tubes::IO::Read_options;

namespace {

// ------------------------------------------------------------------------------------------------
// Files


const test_utilities::Temp_dir& temp()
{
  static test_utilities::Temp_dir dir("readers_xml");  // one per test run, removed at exit
  return dir;
}

// ------------------------------------------------------------------------------------------------
// Graph invariants, computed here without the library.

struct Stats
{
  std::size_t vertices = 0, edges = 0, components = 0, branching = 0, ends = 0, max_degree = 0;
  long cycle_rank = 0;
};

template <typename G>
Stats stats(const G& g)
{
  Stats s;
  s.vertices = num_vertices(g);
  s.edges = num_edges(g);
  std::vector<int> seen(s.vertices, 0);
  for(std::size_t v = 0; v < s.vertices; ++v)
  {
    const std::size_t d = out_degree(v, g);
    s.max_degree = std::max(s.max_degree, d);
    if(d >= 3) ++s.branching;
    if(d == 1) ++s.ends;
    if(seen[v]) continue;
    ++s.components;
    std::vector<std::size_t> stack{v};
    seen[v] = 1;
    while(!stack.empty())
    {
      const std::size_t u = stack.back();
      stack.pop_back();
      for(auto w : boost::make_iterator_range(adjacent_vertices(u, g)))
        if(!seen[w]) seen[w] = 1, stack.push_back(w);
    }
  }
  s.cycle_rank = long(s.edges) - long(s.vertices) + long(s.components);
  return s;
}

template <typename G>
bool has_duplicate_edges(const G& g)
{
  std::set<std::pair<std::size_t, std::size_t>> seen;
  for(auto e : boost::make_iterator_range(edges(g)))
  {
    std::size_t a = source(e, g), b = target(e, g);
    if(a == b) return true;
    if(a > b) std::swap(a, b);
    if(!seen.insert({a, b}).second) return true;
  }
  return false;
}

bool any_warning(const std::vector<std::string>& w, const std::string& needle)
{
  return std::any_of(w.begin(), w.end(), [&](const std::string& s) { return s.find(needle) != std::string::npos; });
}

std::string join(const std::vector<std::string>& w)
{
  std::string s;
  for(const auto& x : w) s += "[" + x + "] ";
  return s;
}

// ------------------------------------------------------------------------------------------------
// A VTK encoder (independent of the reader).

const char* b64 = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";

std::string base64(const std::string& in)
{
  std::string out;
  std::size_t i = 0;
  for(; i + 2 < in.size(); i += 3)
  {
    const unsigned a = (unsigned char)in[i], b = (unsigned char)in[i + 1], c = (unsigned char)in[i + 2];
    out += b64[a >> 2];
    out += b64[((a & 3) << 4) | (b >> 4)];
    out += b64[((b & 15) << 2) | (c >> 6)];
    out += b64[c & 63];
  }
  if(in.size() - i == 1)
  {
    const unsigned a = (unsigned char)in[i];
    out += b64[a >> 2];
    out += b64[(a & 3) << 4];
    out += "==";
  }
  else if(in.size() - i == 2)
  {
    const unsigned a = (unsigned char)in[i], b = (unsigned char)in[i + 1];
    out += b64[a >> 2];
    out += b64[((a & 3) << 4) | (b >> 4)];
    out += b64[(b & 15) << 2];
    out += '=';
  }
  return out;
}

/// An unsigned integer of `size` bytes in the given byte order.
std::string word(std::uint64_t v, std::size_t size, bool big)
{
  std::string s(size, '\0');
  for(std::size_t i = 0; i < size; ++i) s[big ? size - 1 - i : i] = char((v >> (8 * i)) & 0xff);
  return s;
}

std::size_t type_size(const std::string& t)
{
  if(t == "Int8" || t == "UInt8") return 1;
  if(t == "Int16" || t == "UInt16") return 2;
  if(t == "Int32" || t == "UInt32" || t == "Float32") return 4;
  return 8;
}

std::string value_bytes(const std::vector<double>& values, const std::string& type, bool big)
{
  std::string out;
  const std::size_t size = type_size(type);
  for(double v : values)
  {
    std::uint64_t bits = 0;
    if(type == "Float32") { float f = float(v); std::uint32_t u; std::memcpy(&u, &f, 4); bits = u; }
    else if(type == "Float64") std::memcpy(&bits, &v, 8);
    else bits = std::uint64_t(std::int64_t(v));  // two's complement, truncated by word()
    out += word(bits, size, big);
  }
  return out;
}

struct Encoding
{
  std::string format = "ascii";   ///< ascii, binary, appended
  std::string appended = "raw";   ///< raw, base64
  bool compressed = false;
  bool uint64_header = false;
  bool big_endian = false;
  std::size_t block_size = 40;    ///< small, so arrays span several blocks and end in a partial one

  std::string name() const
  {
    return format + (format == "appended" ? "/" + appended : "") + (compressed ? "+zlib" : "") +
           (uint64_header ? " UInt64" : " UInt32") + (big_endian ? " BE" : " LE");
  }
};

/// Writes DataArrays, collecting the appended section.
struct Vtk_xml_writer
{
  Encoding enc;
  std::string appended;  // raw bytes or base64 text

  std::string header_and_blocks(const std::string& data, std::string& header) const
  {
    const std::size_t hb = enc.uint64_header ? 8 : 4;
    if(!enc.compressed)
    {
      header = word(data.size(), hb, enc.big_endian);
      return data;
    }
    std::vector<std::string> blocks;
    for(std::size_t at = 0; at < data.size(); at += enc.block_size)
    {
      const std::string plain = data.substr(at, enc.block_size);
      uLongf n = compressBound(uLong(plain.size()));
      std::string z(n, '\0');
      REQUIRE(compress2(reinterpret_cast<Bytef*>(&z[0]), &n, reinterpret_cast<const Bytef*>(plain.data()),
                        uLong(plain.size()), 6) == Z_OK);
      z.resize(n);
      blocks.push_back(z);
    }
    header = word(blocks.size(), hb, enc.big_endian) + word(enc.block_size, hb, enc.big_endian) +
             word(data.size() % enc.block_size, hb, enc.big_endian);
    std::string packed;
    for(const auto& b : blocks) header += word(b.size(), hb, enc.big_endian), packed += b;
    return packed;
  }

  std::string array(const std::string& name, const std::string& type, int comps, const std::vector<double>& v)
  {
    std::ostringstream os;
    os << "<DataArray type=\"" << type << "\" Name=\"" << name << "\"";
    if(comps != 1) os << " NumberOfComponents=\"" << comps << "\"";
    if(enc.format == "ascii")
    {
      os << " format=\"ascii\">\n";
      for(double x : v) os << std::setprecision(17) << x << ' ';
      os << "\n</DataArray>\n";
      return os.str();
    }
    std::string header;
    const std::string body = header_and_blocks(value_bytes(v, type, enc.big_endian), header);
    if(enc.format == "binary")
    {
      // Uncompressed: one base64 stream of header + data. Compressed: header and data separately.
      const std::string text = enc.compressed ? base64(header) + base64(body) : base64(header + body);
      os << " format=\"binary\">\n  " << text << "\n</DataArray>\n";
      return os.str();
    }
    os << " format=\"appended\" offset=\"" << appended.size() << "\"/>\n";
    if(enc.appended == "raw") appended += header + body;
    else appended += enc.compressed ? base64(header) + base64(body) : base64(header + body);
    return os.str();
  }

  std::string root_open(const std::string& type) const
  {
    std::string s = "<?xml version=\"1.0\"?>\n<VTKFile type=\"" + type + "\" version=\"1.0\" byte_order=\"" +
                    (enc.big_endian ? "BigEndian" : "LittleEndian") + "\" header_type=\"" +
                    (enc.uint64_header ? "UInt64" : "UInt32") + "\"";
    if(enc.compressed) s += " compressor=\"vtkZLibDataCompressor\"";
    return s + ">\n";
  }

  std::string root_close() const
  {
    std::string s;
    if(enc.format == "appended") s += "<AppendedData encoding=\"" + enc.appended + "\">\n   _" + appended + "\n</AppendedData>\n";
    return s + "</VTKFile>\n";
  }
};

struct Array
{
  std::string name;
  int comps = 1;
  std::vector<double> values;
  std::string type = "Float64";
};

struct Polydata
{
  std::vector<std::array<double, 3>> points;
  std::vector<std::vector<std::size_t>> lines;
  std::vector<Array> arrays;
  std::string point_type = "Float32";
  std::string index_type = "Int64";
};

std::vector<double> flat(const std::vector<std::array<double, 3>>& p)
{
  std::vector<double> v;
  for(const auto& q : p) v.insert(v.end(), q.begin(), q.end());
  return v;
}

void cells(const std::vector<std::vector<std::size_t>>& lines, std::vector<double>& conn, std::vector<double>& offs)
{
  for(const auto& l : lines)
  {
    conn.insert(conn.end(), l.begin(), l.end());
    offs.push_back(double(conn.size()));
  }
}

std::string vtp(const Polydata& pd, const Encoding& enc)
{
  Vtk_xml_writer w{enc, {}};
  std::vector<double> conn, offs;
  cells(pd.lines, conn, offs);
  std::ostringstream os;
  os << w.root_open("PolyData") << "<PolyData>\n<Piece NumberOfPoints=\"" << pd.points.size()
     << "\" NumberOfVerts=\"0\" NumberOfLines=\"" << pd.lines.size() << "\" NumberOfStrips=\"0\" NumberOfPolys=\"0\">\n";
  os << "<PointData>\n";
  for(const auto& a : pd.arrays) os << w.array(a.name, a.type, a.comps, a.values);
  os << "</PointData>\n<Points>\n" << w.array("Points", pd.point_type, 3, flat(pd.points)) << "</Points>\n";
  os << "<Lines>\n" << w.array("connectivity", pd.index_type, 1, conn) << w.array("offsets", pd.index_type, 1, offs)
     << "</Lines>\n</Piece>\n</PolyData>\n" << w.root_close();
  return os.str();
}

std::string vtu(const Polydata& pd, const std::vector<int>& types, const Encoding& enc)
{
  Vtk_xml_writer w{enc, {}};
  std::vector<double> conn, offs;
  cells(pd.lines, conn, offs);
  std::ostringstream os;
  os << w.root_open("UnstructuredGrid") << "<UnstructuredGrid>\n<Piece NumberOfPoints=\"" << pd.points.size()
     << "\" NumberOfCells=\"" << pd.lines.size() << "\">\n<PointData>\n";
  for(const auto& a : pd.arrays) os << w.array(a.name, a.type, a.comps, a.values);
  os << "</PointData>\n<Points>\n" << w.array("Points", pd.point_type, 3, flat(pd.points)) << "</Points>\n<Cells>\n"
     << w.array("connectivity", pd.index_type, 1, conn) << w.array("offsets", pd.index_type, 1, offs)
     << w.array("types", "UInt8", 1, std::vector<double>(types.begin(), types.end())) << "</Cells>\n</Piece>\n</UnstructuredGrid>\n"
     << w.root_close();
  return os.str();
}

/// Legacy .vtk; binary data big-endian; `v51` uses the OFFSETS/CONNECTIVITY layout; radius as SCALARS or FIELD.
std::string legacy(const Polydata& pd, bool binary, bool v51, bool field)
{
  std::ostringstream os;
  os << "# vtk DataFile Version " << (v51 ? "5.1" : "3.0") << "\ntest\n" << (binary ? "BINARY" : "ASCII")
     << "\nDATASET POLYDATA\n";
  auto values = [&](const std::vector<double>& v, const std::string& xml_type) {
    if(binary) os << value_bytes(v, xml_type, true) << "\n";
    else
    {
      for(std::size_t i = 0; i < v.size(); ++i) os << std::setprecision(17) << v[i] << ((i % 9 == 8) ? "\n" : " ");
      os << "\n";
    }
  };
  os << "POINTS " << pd.points.size() << " double\n";
  values(flat(pd.points), "Float64");
  std::vector<double> conn, offs;
  cells(pd.lines, conn, offs);
  if(v51)
  {
    os << "LINES " << pd.lines.size() + 1 << " " << conn.size() << "\nOFFSETS vtktypeint64\n";
    offs.insert(offs.begin(), 0.0);
    values(offs, "Int64");
    os << "CONNECTIVITY vtktypeint64\n";
    values(conn, "Int64");
  }
  else
  {
    std::vector<double> classic;
    for(const auto& l : pd.lines)
    {
      classic.push_back(double(l.size()));
      classic.insert(classic.end(), l.begin(), l.end());
    }
    os << "LINES " << pd.lines.size() << " " << classic.size() << "\n";
    values(classic, "Int32");
  }
  os << "CELL_DATA " << pd.lines.size() << "\nSCALARS cellid int 1\nLOOKUP_TABLE default\n";
  std::vector<double> ids(pd.lines.size());
  for(std::size_t i = 0; i < ids.size(); ++i) ids[i] = double(i);
  values(ids, "Int32");
  os << "POINT_DATA " << pd.points.size() << "\n";
  if(field)
  {
    os << "FIELD FieldData " << pd.arrays.size() << "\n";
    for(const auto& a : pd.arrays)
    {
      os << a.name << " " << a.comps << " " << pd.points.size() << " double\n";
      values(a.values, "Float64");
    }
  }
  else
    for(const auto& a : pd.arrays)
    {
      os << "SCALARS " << a.name << " double " << a.comps << "\nLOOKUP_TABLE default\n";
      values(a.values, "Float64");
    }
  os << "VECTORS dir float\n";
  values(std::vector<double>(3 * pd.points.size(), 0.5), "Float32");
  return os.str();
}

// ------------------------------------------------------------------------------------------------
// Fixtures

/// VMTK layout: two inlet-to-outlet paths repeating the trunk t0..t4 point for point.
Polydata vmtk_y()
{
  Polydata pd;
  auto add = [&](double x, double y) { pd.points.push_back({x, y, 0.5}); return pd.points.size() - 1; };
  std::vector<std::size_t> a, b;
  for(int i = 0; i < 5; ++i) a.push_back(add(i, 0));
  for(int i = 1; i <= 3; ++i) a.push_back(add(4 + i, i));
  for(int i = 0; i < 5; ++i) b.push_back(add(i, 0));
  for(int i = 1; i <= 3; ++i) b.push_back(add(4 + i, -i));
  pd.lines = {a, b};
  std::vector<double> r, other;
  for(std::size_t i = 0; i < pd.points.size(); ++i) r.push_back(0.25 + 0.125 * double(i % 8)), other.push_back(7);
  pd.arrays = {{"Other", 1, other}, {"MaximumInscribedSphereRadius", 1, r}};
  return pd;
}

template <typename K>
void check_vmtk_y(const Centerline_input<K>& in)
{
  const Stats s = stats(in.graph);
  CHECK(s.vertices == 11);
  CHECK(s.edges == 10);
  CHECK(s.components == 1);
  CHECK(s.branching == 1);
  CHECK(s.ends == 3);
  CHECK(s.cycle_rank == 0);
  CHECK_FALSE(has_duplicate_edges(in.graph));
  // The junction is the last trunk point (4, 0, 0.5) with the radius of point 4.
  bool found = false;
  for(std::size_t v = 0; v < num_vertices(in.graph); ++v)
    if(out_degree(v, in.graph) == 3)
    {
      found = true;
      CHECK(in.graph[v].point == typename K::Point_3(4, 0, 0.5));
      CHECK(in.graph[v].radius == 0.25 + 0.125 * 4);
      CHECK(in.graph[v].id == 4);
    }
  CHECK(found);
  // Radii were read from MaximumInscribedSphereRadius, not the first array.
  for(std::size_t v = 0; v < num_vertices(in.graph); ++v) CHECK(in.graph[v].radius < 7);
  CHECK(any_warning(in.warnings, "2 polylines overlapping along 5 points were merged"));
}

std::vector<Encoding> all_encodings()
{
  std::vector<Encoding> out;
  for(const char* f : {"ascii", "binary", "appended/raw", "appended/base64"})
    for(bool z : {false, true})
      for(bool h64 : {false, true})
        for(bool be : {false, true})
        {
          const std::string fs = f;
          if(fs == "ascii" && (z || h64 || be)) continue;
          Encoding e;
          e.format = fs.substr(0, fs.find('/'));
          if(e.format == "appended") e.appended = fs.substr(fs.find('/') + 1);
          e.compressed = z;
          e.uint64_header = h64;
          e.big_endian = be;
          out.push_back(e);
        }
  return out;
}

template <typename F>
std::string error_of(F&& f)
{
  try { f(); }
  catch(const Read_error& e) { return e.what(); }
  return "(no error)";
}

std::string shared(const std::string& name) { return std::string(CGAL_TUBES_SHARED_DATA) + "/vessels/" + name; }

bool shared_data_present()
{
  if(fs::exists(shared("vmtk_aorta-centerline.vtp"))) return true;
  WARN("shared data folder absent (" << CGAL_TUBES_SHARED_DATA << "): skipped");
  return false;
}

} // namespace

// ================================================================================================
// Encodings and layouts

TEMPLATE_TEST_CASE("VTP in every DataArray encoding gives the VMTK Y tree", "[vtk][encoding]", Epick, SC)
{
  for(const Encoding& e : all_encodings())
  {
    INFO("encoding: " << e.name());
    const std::string path = temp().write("y.vtp", vtp(vmtk_y(), e));
    const auto in = CGAL_tubes::IO::read_VTK_centerlines<TestType>(path);
    CHECK(in.format == "vtp");
    CHECK(in.source == path);
    check_vmtk_y(in);
  }
}

TEST_CASE("VTP with every numeric type and a block size that divides the data", "[vtk][encoding]")
{
  for(const char* it : {"Int8", "UInt8", "Int16", "UInt16", "Int32", "UInt32", "Int64", "UInt64"})
    for(const char* pt : {"Float32", "Float64"})
    {
      Polydata pd = vmtk_y();
      pd.index_type = it;
      pd.point_type = pt;
      pd.arrays[1].type = pt;
      Encoding e;
      e.format = "binary";
      e.compressed = true;
      e.block_size = 8;  // the 16-byte Int64 offsets are exactly two blocks: lastblocksize 0
      INFO(it << " " << pt);
      const auto in = CGAL_tubes::IO::read_VTK_centerlines<Epick>(temp().write("t.vtp", vtp(pd, e)));
      check_vmtk_y(in);
    }
  // Negative values of signed types are sign-extended: a negative radius in Int16 is seen as negative.
  Polydata pd = vmtk_y();
  pd.arrays[1].type = "Int16";
  pd.arrays[1].values.assign(pd.points.size(), 2);
  pd.arrays[1].values[3] = -3;
  Encoding e;
  e.format = "binary";
  e.big_endian = true;
  const std::string path = temp().write("neg16.vtp", vtp(pd, e));
  const std::string what = error_of([&] { CGAL_tubes::IO::read_VTK_centerlines<Epick>(path); });
  CHECK_THAT(what, Catch::Contains("negative radius -3") && Catch::Contains("point 3"));
  Read_options repair;
  repair.repair_negative_radii = true;
  const auto in = CGAL_tubes::IO::read_VTK_centerlines<Epick>(path, repair);
  CHECK(any_warning(in.warnings, "1 negative radius"));
  for(std::size_t v = 0; v < num_vertices(in.graph); ++v) CHECK(in.graph[v].radius == (in.graph[v].id == 3 ? 3 : 2));
}

TEST_CASE("VTU keeps line and poly-line cells, ignores or refuses the others", "[vtk][vtu]")
{
  Polydata pd = vmtk_y();
  pd.lines.push_back({0, 1, 2});  // a triangle, ignored
  for(const Encoding& e : all_encodings())
  {
    if(e.big_endian || e.uint64_header) continue;
    INFO(e.name());
    Polydata two = pd;
    // The first path as VTK_LINE pieces would be a different layout: keep polylines (type 4) and
    // split the second path into a VTK_LINE (3) and a VTK_POLY_LINE (4) sharing a point.
    two.lines = {pd.lines[0], {pd.lines[1][0], pd.lines[1][1]}, std::vector<std::size_t>(pd.lines[1].begin() + 1, pd.lines[1].end()), pd.lines[2]};
    const auto in = CGAL_tubes::IO::read_VTK_centerlines<SC>(temp().write("y.vtu", vtu(two, {4, 3, 4, 5}, e)));
    CHECK(in.format == "vtu");
    const Stats s = stats(in.graph);
    CHECK(s.vertices == 11);
    CHECK(s.edges == 10);
    CHECK(s.branching == 1);
    CHECK(s.ends == 3);
    CHECK(any_warning(in.warnings, "1 cell of type 5 (VTK_TRIANGLE) ignored"));
  }
  Polydata tri = pd;
  tri.lines = {{0, 1, 2}, {2, 3, 4, 5}};
  const std::string path = temp().write("tri.vtu", vtu(tri, {5, 9}, Encoding{}));
  const std::string what = error_of([&] { CGAL_tubes::IO::read_VTK_centerlines<Epick>(path); });
  CHECK_THAT(what, Catch::Contains(path) && Catch::Contains("no line cells") && Catch::Contains("UnstructuredGrid"));
}

TEST_CASE("legacy VTK, ASCII and big-endian BINARY, classic and 5.1 cells, SCALARS and FIELD", "[vtk][legacy]")
{
  for(bool binary : {false, true})
    for(bool v51 : {false, true})
      for(bool field : {false, true})
      {
        INFO("binary " << binary << " v5.1 " << v51 << " field " << field);
        const std::string path = temp().write("y.vtk", legacy(vmtk_y(), binary, v51, field));
        const auto in = CGAL_tubes::IO::read_VTK_centerlines<Epick>(path);
        CHECK(in.format == "vtk");
        check_vmtk_y(in);
      }
}

TEST_CASE("two-point cells (SimVascular) and polylines joined at their ends", "[vtk][layout]")
{
  // A T made of two-point cells; the stem leaves at a small angle so that its first samples lie
  // within 0.1 radius of the bar: they must not be snapped (two-point cells never are).
  Polydata pd;
  for(int i = 0; i <= 10; ++i) pd.points.push_back({double(i), 0, 0});
  for(int i = 1; i <= 6; ++i) pd.points.push_back({5.0 + i, 0.01 * i * i, 0});
  for(int i = 0; i < 10; ++i) pd.lines.push_back({std::size_t(i), std::size_t(i + 1)});
  pd.lines.push_back({5, 11});
  for(int i = 11; i < 16; ++i) pd.lines.push_back({std::size_t(i), std::size_t(i + 1)});
  pd.arrays = {{"Radius", 1, std::vector<double>(pd.points.size(), 1.0)}};
  const auto in = CGAL_tubes::IO::read_VTK_centerlines<Epick>(temp().write("t.vtp", vtp(pd, Encoding{})));
  const Stats s = stats(in.graph);
  CHECK(s.vertices == 17);
  CHECK(s.edges == 16);
  CHECK(s.branching == 1);
  CHECK(s.ends == 3);
  CHECK_FALSE(any_warning(in.warnings, "overlapping"));

  // Three polylines forming a loop plus a tail, each point written once per polyline.
  Polydata loop;
  auto add = [&](double x, double y) { loop.points.push_back({x, y, 0}); return loop.points.size() - 1; };
  loop.lines.push_back({add(0, 0), add(1, 0), add(2, 0)});
  loop.lines.push_back({add(2, 0), add(2, 1), add(1, 2)});
  loop.lines.push_back({add(1, 2), add(0, 1), add(0, 0)});
  loop.lines.push_back({add(2, 0), add(3, -1), add(4, -2)});
  loop.arrays = {{"vessel_radius", 1, std::vector<double>(loop.points.size(), 0.1)}};
  const auto l = CGAL_tubes::IO::read_VTK_centerlines<Epick>(temp().write("loop.vtp", vtp(loop, Encoding{})));
  const Stats ls = stats(l.graph);
  CHECK(ls.vertices == 8);
  CHECK(ls.edges == 8);
  CHECK(ls.components == 1);
  CHECK(ls.cycle_rank == 1);
  CHECK(ls.branching == 1);
  CHECK(ls.ends == 1);
  CHECK_FALSE(has_duplicate_edges(l.graph));
}

TEST_CASE("merge tolerance decides which end points are one point", "[vtk][layout]")
{
  Polydata pd;
  pd.points = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {2.001, 0, 0}, {3, 0, 0}, {4, 0, 0}};
  pd.lines = {{0, 1, 2}, {3, 4, 5}};
  pd.arrays = {{"Radius", 1, std::vector<double>(6, 0.5)}};
  const std::string path = temp().write("tol.vtp", vtp(pd, Encoding{}));
  CHECK(stats(CGAL_tubes::IO::read_VTK_centerlines<Epick>(path).graph).components == 2);
  Read_options o;
  o.merge_tolerance = 0.01;
  const auto in = CGAL_tubes::IO::read_VTK_centerlines<Epick>(path, o);
  const Stats s = stats(in.graph);
  CHECK(s.components == 1);
  CHECK(s.vertices == 5);
  CHECK(s.ends == 2);
}

TEST_CASE("a path running along an earlier one with another sampling is snapped onto it", "[vtk][layout]")
{
  // Path A: x = 0..10 step 1. Path B: from the same inlet, x = 0..6.3 step 0.7 at y = 0.004 (within
  // 0.02 radius of A), then up to (6.3, 5). Expected: A once, B's tail hanging from a junction on A.
  Polydata pd;
  std::vector<std::size_t> a, b;
  for(int i = 0; i <= 10; ++i) pd.points.push_back({double(i), 0, 0}), a.push_back(pd.points.size() - 1);
  pd.points.push_back({0, 0, 0});
  b.push_back(pd.points.size() - 1);
  for(int i = 1; i <= 9; ++i) pd.points.push_back({0.7 * i, 0.004, 0}), b.push_back(pd.points.size() - 1);
  for(int i = 1; i <= 5; ++i) pd.points.push_back({6.3, 0.004 + i, 0}), b.push_back(pd.points.size() - 1);
  pd.lines = {a, b};
  pd.arrays = {{"MaximumInscribedSphereRadius", 1, std::vector<double>(pd.points.size(), 0.5)}};
  const auto in = CGAL_tubes::IO::read_VTK_centerlines<Epick>(temp().write("snap.vtp", vtp(pd, Encoding{})));
  INFO(join(in.warnings));
  const Stats s = stats(in.graph);
  CHECK(s.components == 1);
  CHECK(s.cycle_rank == 0);
  CHECK(s.branching == 1);
  CHECK(s.ends == 3);
  CHECK(s.vertices == 11 + 1 + 5);  // A, the split vertex at the departure, B's tail
  CHECK_FALSE(has_duplicate_edges(in.graph));
  for(std::size_t v = 0; v < num_vertices(in.graph); ++v)
    if(out_degree(v, in.graph) == 3)
    {
      CHECK(in.graph[v].point.x() == Approx(6.3));
      CHECK(in.graph[v].point.y() == 0);
    }
  CHECK(any_warning(in.warnings, "snapped"));
  // Without snapping B stays a second path (a cycle through the shared inlet).
  CGAL_tubes::IO::Polyline_merge_options none;
  none.snap_fraction = 0;
  const auto raw = CGAL_tubes::IO::read_VTK_centerlines<Epick>(temp().write("snap.vtp", vtp(pd, Encoding{})), {}, none);
  CHECK(stats(raw.graph).vertices == 11 + 14);
}

// Issue 14, failure 2: merging points closer than the tolerance must never invent a cycle. The
// cells share point indices (one connected tree, as an airway VTU); proximity alone must not
// join two of its points, only an edge shorter than the tolerance may be contracted.
TEST_CASE("a tree given by shared indices stays a tree whatever the merge tolerance", "[vtk][layout][topology]")
{
  SECTION("two branches passing within the tolerance of each other")
  {
    // Root 0 at the origin; branch A along +x then up, branch B along +y then across, B's
    // point 8 lying 1e-4 from A's point 3 (tolerance 1e-3): two-point cells sharing indices.
    Polydata pd;
    pd.point_type = "Float64";
    pd.points = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {2, 1, 0}, {2, 2, 0},
                 {0, 1, 0}, {0, 2, 0}, {1, 1.5, 0}, {2 - 1e-4, 1, 0}, {3, 1, 0}};
    pd.lines = {{0, 1}, {1, 2}, {2, 3}, {3, 4}, {0, 5}, {5, 6}, {6, 7}, {7, 8}, {8, 9}};
    pd.arrays = {{"Radius", 1, std::vector<double>(pd.points.size(), 0.05)}};
    Read_options o;
    o.merge_tolerance = 1e-3;
    const auto in = CGAL_tubes::IO::read_VTK_centerlines<Epick>(temp().write("pass.vtu", vtu(pd, std::vector<int>(9, 3), Encoding{})), o);
    const Stats s = stats(in.graph);
    CHECK(s.vertices == 10);
    CHECK(s.cycle_rank == 0);
    CHECK(s.components == 1);
    CHECK(s.ends == 2);
  }
  SECTION("chains of edges far shorter than the tolerance, at a junction and along a branch")
  {
    // A Y: stem 0-1-2, then a chain of three edges of 1e-5 (2-3-4-5) at the junction, children
    // 5-6-7 and 5-8-9; a second chain 6-10-11 of 1e-5 inside a child (then 11-12). Tolerance 1e-3.
    Polydata pd;
    pd.point_type = "Float64";
    pd.points = {{-2, 0, 0}, {-1, 0, 0}, {0, 0, 0}, {1e-5, 0, 0}, {2e-5, 0, 0}, {2e-5, 1e-5, 0},
                 {1, 1, 0}, {2, 2, 0}, {1, -1, 0}, {2, -2, 0}, {1, 1 + 1e-5, 0}, {1 + 1e-5, 1 + 1e-5, 0}, {1, 3, 0}};
    pd.lines = {{0, 1, 2}, {2, 3, 4, 5}, {5, 6, 7}, {5, 8, 9}, {6, 10, 11, 12}};
    pd.arrays = {{"Radius", 1, std::vector<double>(pd.points.size(), 0.1)}};
    Read_options o;
    o.merge_tolerance = 1e-3;
    const auto in = CGAL_tubes::IO::read_VTK_centerlines<Epick>(temp().write("short.vtp", vtp(pd, Encoding{})), o);
    INFO(join(in.warnings));
    const Stats s = stats(in.graph);
    CHECK(s.cycle_rank == 0);
    CHECK(s.vertices == 13 - 5);  // the five short edges contracted
    CHECK(s.ends == 4);           // 0, 7, 9, 12
    CHECK(s.branching == 2);      // the junction and 6
    CHECK(any_warning(in.warnings, "5 zero-length segments"));
  }
}

TEST_CASE("a 12 000-point random tree with many very short edges stays a tree", "[vtk][layout][topology]")
{
  // As the airway tree of issue 14: two-point cells sharing indices, long chains (half the points
  // hang from the previous one), half the inner points 0.5 to 1.5 tolerances from their parent in
  // a random direction, so that chains of them fold back within the tolerance of points they are
  // not joined to, and meet at junctions (a simulation of merging by proximity alone, the former
  // rule, on such a tree: 26 cycles).
  std::mt19937 rng(14);
  std::uniform_real_distribution<double> u(-1, 1);
  const std::size_t n = 12000;
  const double tolerance = 1e-3;
  std::vector<std::size_t> parent(n, 0);
  std::vector<int> children(n, 0);
  for(std::size_t i = 1; i < n; ++i)
  {
    parent[i] = i <= 2 ? 0
                : u(rng) < 0 ? i - 1
                             : std::uniform_int_distribution<std::size_t>(i > 200 ? i - 200 : 1, i - 1)(rng);
    ++children[parent[i]];
  }
  Polydata pd;
  pd.point_type = "Float64";
  pd.points.resize(n);
  std::size_t short_edges = 0;
  for(std::size_t i = 1; i < n; ++i)
  {
    const auto& q = pd.points[parent[i]];
    const bool short_edge = i > 2 && children[i] > 0 && u(rng) < 0;
    std::array<double, 3> d{u(rng), u(rng), u(rng)};
    const double len = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]) + 1e-12;
    const double step = short_edge ? tolerance * (1.0 + 0.5 * u(rng)) : 1.0;
    short_edges += short_edge;
    pd.points[i] = {q[0] + step * d[0] / len, q[1] + step * d[1] / len, q[2] + step * d[2] / len};
    pd.lines.push_back({parent[i], i});
  }
  std::size_t leaves = 0;
  for(std::size_t i = 1; i < n; ++i) leaves += children[i] == 0;
  pd.arrays = {{"Radius", 1, std::vector<double>(n, 0.1)}};
  Read_options o;
  o.merge_tolerance = tolerance;
  const auto in = CGAL_tubes::IO::read_VTK_centerlines<Epick>(
    temp().write("random_tree.vtu", vtu(pd, std::vector<int>(n - 1, 3), Encoding{})), o);
  const Stats s = stats(in.graph);
  CHECK(short_edges > 1500);
  CHECK(s.cycle_rank == 0);
  CHECK(s.components == 1);
  CHECK(s.vertices < n);
  CHECK(s.vertices >= n - short_edges);
  CHECK(s.ends == leaves);
}

TEST_CASE("radius array choice", "[vtk][radius]")
{
  Polydata pd = vmtk_y();
  pd.arrays = {{"Pressure", 1, std::vector<double>(16, 3)}, {"Normals", 3, std::vector<double>(48, 1)},
               {"vessel_RADIUS_mm", 1, std::vector<double>(16, 2)}, {"thickness", 1, std::vector<double>(16, 5)}};
  const std::string path = temp().write("r.vtp", vtp(pd, Encoding{}));
  auto in = CGAL_tubes::IO::read_VTK_centerlines<Epick>(path);
  CHECK(in.graph[0].radius == 2);
  Read_options o;
  o.radius_array = "thickness";
  in = CGAL_tubes::IO::read_VTK_centerlines<Epick>(path, o);
  CHECK(in.graph[0].radius == 5);
  o.radius_array = "Diameter";
  std::string what = error_of([&] { CGAL_tubes::IO::read_VTK_centerlines<Epick>(path, o); });
  CHECK_THAT(what, Catch::Contains(path) && Catch::Contains("PointData") && Catch::Contains("'Diameter'") &&
                       Catch::Contains("'Pressure', 'Normals' (3 components), 'vessel_RADIUS_mm', 'thickness'"));
  o.radius_array = "Normals";
  what = error_of([&] { CGAL_tubes::IO::read_VTK_centerlines<Epick>(path, o); });
  CHECK_THAT(what, Catch::Contains("DataArray[Name=\"Normals\"]") && Catch::Contains("3 components"));
  // A single one-value array is taken as the radius, with a warning naming it.
  pd.arrays = {{"Pressure", 1, std::vector<double>(16, 3)}};
  const std::string single = temp().write("single.vtp", vtp(pd, Encoding{}));
  in = CGAL_tubes::IO::read_VTK_centerlines<Epick>(single);
  CHECK(in.graph[0].radius == 3);
  CHECK_THAT(join(in.warnings), Catch::Contains("'Pressure'") && Catch::Contains("used as the radius"));
  // Two arrays, none named as a radius: refused, listing them.
  pd.arrays = {{"Pressure", 1, std::vector<double>(16, 3)}, {"Flow", 1, std::vector<double>(16, 4)}};
  const std::string none = temp().write("none.vtp", vtp(pd, Encoding{}));
  what = error_of([&] { CGAL_tubes::IO::read_VTK_centerlines<Epick>(none); });
  CHECK_THAT(what, Catch::Contains("no radius array") && Catch::Contains("'Pressure'"));
  // Legacy: the message names the POINT_DATA line.
  const std::string lpath = temp().write("none.vtk", legacy(pd, false, false, false));
  what = error_of([&] { CGAL_tubes::IO::read_VTK_centerlines<Epick>(lpath); });
  CHECK_THAT(what, Catch::Contains(lpath + ":") && Catch::Contains("no radius array") && Catch::Contains("'Pressure'"));
}

TEST_CASE("zero radii are replaced with a warning", "[vtk][radius]")
{
  Polydata pd = vmtk_y();
  pd.arrays[1].values[7] = 0;
  pd.arrays[1].values[15] = 0;
  const auto in = CGAL_tubes::IO::read_VTK_centerlines<Epick>(temp().write("z.vtp", vtp(pd, Encoding{})));
  CHECK(any_warning(in.warnings, "2 samples with a zero radius"));
  for(std::size_t v = 0; v < num_vertices(in.graph); ++v) CHECK(in.graph[v].radius > 0);
}

// ================================================================================================
// Errors

namespace {
std::string replace(std::string s, const std::string& from, const std::string& to)
{
  const std::size_t at = s.find(from);
  REQUIRE(at != std::string::npos);
  return s.replace(at, from.size(), to);
}
/// 1-based line of the first occurrence of `needle`.
long line_of(const std::string& s, const std::string& needle)
{
  return 1 + long(std::count(s.begin(), s.begin() + std::ptrdiff_t(s.find(needle)), '\n'));
}
std::string vtp_error(const std::string& name, const std::string& content, const Read_options& o = {})
{
  const std::string path = temp().write(name, content);
  const std::string what = error_of([&] { CGAL_tubes::IO::read_VTK_centerlines<Epick>(path, o); });
  CHECK_THAT(what, Catch::StartsWith(path));
  return what;
}
} // namespace

TEST_CASE("VTK XML errors name the file, the element and the reason", "[vtk][errors]")
{
  const std::string ascii = vtp(vmtk_y(), Encoding{});
  {
    const std::string bad = replace(ascii, "</Points>", "</Pointz>");
    CHECK_THAT(vtp_error("bad.vtp", bad), Catch::Contains(":" + std::to_string(line_of(bad, "</Pointz>")) + ": malformed XML"));
  }
  CHECK_THAT(vtp_error("nopoints.vtp", replace(replace(ascii, "<Points>", "<Pts>"), "</Points>", "</Pts>")),
             Catch::Contains("VTKFile/PolyData/Piece (line 4)") && Catch::Contains("missing <Points>"));
  CHECK_THAT(vtp_error("count.vtp", replace(ascii, "NumberOfPoints=\"16\"", "NumberOfPoints=\"17\"")),
             Catch::Contains("DataArray[Name=\"Points\"]") && Catch::Contains("wrong number of values: 48 found, 51 expected"));
  CHECK_THAT(vtp_error("nan.vtp", replace(ascii, "\n0 0 0.5 1 0 0.5", "\n0 0 0.5 nan 0 0.5")),
             Catch::Contains("Points") && Catch::Contains("point 1 has a non-finite coordinate"));
  CHECK_THAT(vtp_error("word.vtp", replace(ascii, "\n0 0 0.5 1 0 0.5", "\n0 0 0.5 x1 0 0.5")),
             Catch::Contains("bad number 'x1'"));
  {
    Polydata pd = vmtk_y();
    pd.lines[1][3] = 16;
    CHECK_THAT(vtp_error("range.vtp", vtp(pd, Encoding{})),
               Catch::Contains("DataArray[Name=\"connectivity\"]") && Catch::Contains("connectivity index 16") &&
                   Catch::Contains("out of range"));
  }
  {
    std::string s = replace(ascii, "8 16 \n</DataArray>", "9 8 \n</DataArray>");
    CHECK_THAT(vtp_error("offsets.vtp", s), Catch::Contains("DataArray[Name=\"offsets\"]") && Catch::Contains("not increasing"));
  }
  {
    Polydata pd = vmtk_y();
    pd.arrays[1].values[2] = -1;
    const std::string what = vtp_error("neg.vtp", vtp(pd, Encoding{}));
    CHECK_THAT(what, Catch::Contains("DataArray[Name=\"MaximumInscribedSphereRadius\"]") &&
                         Catch::Contains("negative radius") && Catch::Contains("point 2"));
  }
  CHECK_THAT(vtp_error("nolines.vtp", replace(ascii, "NumberOfLines=\"2\"", "NumberOfLines=\"0\"")),
             Catch::Contains("PolyData") && Catch::Contains("no line cells"));
  Encoding bin;
  bin.format = "binary";
  {
    // Only the arrays used are decoded: corrupt the radius array.
    std::string s = vtp(vmtk_y(), bin);
    const std::size_t at = s.find("format=\"binary\">\n  ", s.find("Name=\"MaximumInscribedSphereRadius\"")) + 19;
    s[at + 9] = '*';
    CHECK_THAT(vtp_error("b64.vtp", s), Catch::Contains("DataArray[Name=\"MaximumInscribedSphereRadius\"]") &&
                                             Catch::Contains("bad base64 character '*'"));
  }
  {
    // Drop the last value of the binary point array: the header promises more bytes than exist.
    Polydata pd = vmtk_y();
    std::string s = vtp(pd, bin);
    Encoding e = bin;
    Vtk_xml_writer w{e, {}};
    const std::string full = w.array("Points", "Float32", 3, flat(pd.points));
    std::vector<double> shorter = flat(pd.points);
    shorter.resize(shorter.size() - 3);
    const std::string cut = w.array("Points", "Float32", 3, shorter);
    s = replace(s, full, cut);
    CHECK_THAT(vtp_error("short.vtp", s), Catch::Contains("DataArray[Name=\"Points\"]") &&
                                               Catch::Contains("wrong number of values: 45 found, 48 expected"));
  }
  {
    Encoding z = bin;
    z.compressed = true;
    Polydata pd = vmtk_y();
    std::string s = vtp(pd, z);
    // Corrupt the compressed bytes of the points, after their separately encoded header:
    // 192 bytes in blocks of 40 = 5 blocks, a header of 8 UInt32 = 32 bytes = 44 characters.
    const std::size_t at = s.find("format=\"binary\">\n  ", s.find("Name=\"Points\"")) + 19;
    const std::size_t data = at + 44;
    REQUIRE(s[data - 1] == '=');  // the header stream's padding
    s[data + 8] = s[data + 8] == 'A' ? 'B' : 'A';
    s[data + 9] = s[data + 9] == 'A' ? 'B' : 'A';
    CHECK_THAT(vtp_error("zlib.vtp", s), Catch::Contains("DataArray[Name=\"Points\"]") && Catch::Contains("zlib failure"));
  }
  {
    Encoding ap;
    ap.format = "appended";
    std::string s = vtp(vmtk_y(), ap);
    s = replace(s, "   _", "   ");
    CHECK_THAT(vtp_error("marker.vtp", s), Catch::Contains("no '_' marker"));
  }
  CHECK_THAT(vtp_error("ugrid.vtp", replace(ascii, "type=\"PolyData\"", "type=\"ImageData\"")),
             Catch::Contains("VTKFile (line 2)") && Catch::Contains("ImageData"));
  CHECK_THAT(error_of([] { CGAL_tubes::IO::read_VTK_centerlines<Epick>("/nonexistent/x.vtp"); }),
             Catch::Contains("/nonexistent/x.vtp") && Catch::Contains("cannot open"));
}

TEST_CASE("legacy VTK errors name the file and the line", "[vtk][errors][legacy]")
{
  Polydata pd = vmtk_y();
  const std::string ascii = legacy(pd, false, false, false);
  // POINTS is on line 5; 16 points are 48 values on lines 6..11.
  CHECK_THAT(vtp_error("count.vtk", replace(ascii, "POINTS 16", "POINTS 17")),
             Catch::Contains("count.vtk:12: wrong number of values") && Catch::Contains("POINTS (line 5) needs 51"));
  CHECK_THAT(vtp_error("nan.vtk", replace(ascii, "POINTS 16 double\n0 0 0.5", "POINTS 16 double\n0 inf 0.5")),
             Catch::Contains("nan.vtk:5: point 0 has a non-finite coordinate"));
  CHECK_THAT(vtp_error("range.vtk", replace(ascii, "LINES 2 18\n8 0 1", "LINES 2 18\n8 0 99")),
             Catch::Contains("range.vtk:12: connectivity index 99"));
  CHECK_THAT(vtp_error("size.vtk", replace(ascii, "LINES 2 18", "LINES 2 17")),
             Catch::Contains("size.vtk:12: LINES size 17 does not match its 2 cells"));
  CHECK_THAT(vtp_error("nolines.vtk", replace(replace(ascii, "LINES 2 18", "POLYGONS 2 18"), "CELL_DATA 2", "CELL_DATA 2")),
             Catch::Contains("no line cells"));
  CHECK_THAT(vtp_error("noheader.vtk", "hello\n"), Catch::Contains("noheader.vtk:1: not a legacy VTK file"));
  CHECK_THAT(vtp_error("nopoints.vtk", "# vtk DataFile Version 3.0\nx\nASCII\nDATASET POLYDATA\nLINES 1 3\n2 0 1\n"),
             Catch::Contains("nopoints.vtk:5: LINES before POINTS (missing Points)"));
  {
    Polydata neg = pd;
    neg.arrays[1].values[5] = -0.5;
    const std::string what = vtp_error("neg.vtk", legacy(neg, true, true, false));
    CHECK_THAT(what, Catch::Contains("negative radius -0.5") && Catch::Contains("point 5"));
  }
  {
    const std::string s = legacy(pd, false, true, false);
    CHECK_THAT(vtp_error("off.vtk", replace(s, "OFFSETS vtktypeint64\n0 8 16", "OFFSETS vtktypeint64\n0 9 8")),
               Catch::Contains("off.vtk:") && Catch::Contains("not increasing"));
  }
}

// ================================================================================================
// GXL

namespace {
std::string gxl_node(const std::string& id, const std::string& pos, const std::string& type = "bifurication")
{
  std::string s = "  <node id=\"" + id + "\">\n    <attr name=\" nodeType\"><string> " + type + " </string></attr>\n";
  if(!pos.empty()) s += "    <attr name=\" position\"><tup>" + pos + "</tup></attr>\n";
  return s + "  </node>\n";
}
std::string f(double x) { std::ostringstream os; os << "<float>" << x << "</float>"; return os.str(); }
std::string gxl_edge(const std::string& id, const std::string& from, const std::string& to, const std::string& radius)
{
  return "  <edge id=\"" + id + "\" to=\"" + to + "\" from=\"" + from + "\">\n    <attr name=\" flow\"><float>1</float></attr>\n" +
         (radius.empty() ? "" : "    <attr name=\" radius\"><float>" + radius + "</float></attr>\n") + "  </edge>\n";
}
std::string gxl(const std::string& body)
{
  return "<gxl><graph id=\"t\" edgeids=\" true\" edgemode=\" directed\" hypergraph=\" false\">\n" + body + "</graph></gxl>\n";
}
/// A 2-D Y tree: root n0 - n1, n1 - n2, n1 - n3, radii shrinking outwards.
std::string gxl_y_body()
{
  return gxl_node("n0", f(0) + f(0), "root node") + gxl_node("n1", f(0) + f(2)) + gxl_node("n2", f(-1) + f(3), "terminal node") +
         gxl_node("n3", f(1) + f(3), "terminal node") + gxl_edge("e1", "n0", "n1", "0.5") + gxl_edge("e2", "n1", "n2", "0.25") +
         gxl_edge("e3", "n1", "n3", "0.375");
}
} // namespace

TEMPLATE_TEST_CASE("GXL: a 2-D tree lifted to z = 0, node radius = largest incident edge radius", "[gxl]", Epick, SC)
{
  const std::string path = temp().write("y.gxl", gxl(gxl_y_body()));
  const auto in = CGAL_tubes::IO::read_GXL<TestType>(path);
  CHECK(in.format == "gxl");
  const Stats s = stats(in.graph);
  CHECK(s.vertices == 4);
  CHECK(s.edges == 3);
  CHECK(s.branching == 1);
  CHECK(s.ends == 3);
  REQUIRE(in.roots == std::vector<std::size_t>{0});
  CHECK(in.graph[0].radius == 0.5);
  CHECK(in.graph[1].radius == 0.5);
  CHECK(in.graph[2].radius == 0.25);
  CHECK(in.graph[3].radius == 0.375);
  CHECK(in.graph[2].point == typename TestType::Point_3(-1, 3, 0));
  CHECK(in.warnings.empty());
}

TEST_CASE("GXL errors name the file, the element with its id, and the reason", "[gxl][errors]")
{
  auto err = [](const std::string& name, const std::string& content, const Read_options& o = {}) {
    const std::string path = temp().write(name, content);
    const std::string what = error_of([&] { CGAL_tubes::IO::read_GXL<Epick>(path, o); });
    CHECK_THAT(what, Catch::StartsWith(path));
    return what;
  };
  const std::string y = gxl_y_body();
  CHECK_THAT(err("noid.gxl", gxl(replace(y, "<node id=\"n2\"", "<node"))), Catch::Contains("node (line 10)") && Catch::Contains("node without an id"));
  CHECK_THAT(err("dup.gxl", gxl(replace(y, "<node id=\"n2\"", "<node id=\"n1\""))), Catch::Contains("node 'n1'") && Catch::Contains("duplicate node id"));
  CHECK_THAT(err("unknown.gxl", gxl(replace(y, "from=\"n1\">", "from=\"n9\">"))), Catch::Contains("edge 'e2'") && Catch::Contains("unknown node 'n9'"));
  CHECK_THAT(err("nopos.gxl", gxl(y + gxl_node("n4", ""))), Catch::Contains("node 'n4'") && Catch::Contains("without a position"));
  CHECK_THAT(err("badpos.gxl", gxl(y + gxl_node("n4", f(1) + "<float>abc</float>"))), Catch::Contains("node 'n4'") && Catch::Contains("non-numeric position coordinate 'abc'"));
  CHECK_THAT(err("nanpos.gxl", gxl(y + gxl_node("n4", f(1) + "<float>nan</float>" + f(1)))), Catch::Contains("node 'n4'") && Catch::Contains("not finite"));
  CHECK_THAT(err("1d.gxl", gxl(y + gxl_node("n4", f(1)))), Catch::Contains("1 coordinates"));
  CHECK_THAT(err("norad.gxl", gxl(y + gxl_node("n4", f(1) + f(1)) + gxl_edge("e4", "n3", "n4", ""))), Catch::Contains("edge 'e4'") && Catch::Contains("without a radius"));
  CHECK_THAT(err("badrad.gxl", gxl(replace(y, "<float>0.25</float>", "<float>wide</float>"))), Catch::Contains("edge 'e2'") && Catch::Contains("non-numeric radius 'wide'"));
  CHECK_THAT(err("nanrad.gxl", gxl(replace(y, "<float>0.25</float>", "<float>NaN</float>"))), Catch::Contains("edge 'e2'") && Catch::Contains("not finite"));
  CHECK_THAT(err("negrad.gxl", gxl(replace(y, "<float>0.25</float>", "<float>-0.25</float>"))), Catch::Contains("edge 'e2'") && Catch::Contains("negative radius"));
  CHECK_THAT(err("xml.gxl", gxl(replace(y, "</node>", "</nod>"))), Catch::Contains("xml.gxl:") && Catch::Contains("malformed XML"));
  CHECK_THAT(err("empty.gxl", gxl("")), Catch::Contains("no centerline sample"));
  Read_options repair;
  repair.repair_negative_radii = true;
  const auto in = CGAL_tubes::IO::read_GXL<Epick>(temp().write("neg.gxl", gxl(replace(y, "<float>0.25</float>", "<float>-0.25</float>"))), repair);
  CHECK(in.graph[2].radius == 0.25);
  CHECK(any_warning(in.warnings, "1 negative radius"));
}

// ================================================================================================
// Shared data

namespace {
/// Counts `needle` in a file, for expectations derived from the text and not from the reader.
std::size_t count_in_file(const std::string& path, const std::string& needle)
{
  std::ifstream in(path);
  const std::string s((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::size_t n = 0;
  for(std::size_t at = s.find(needle); at != std::string::npos; at = s.find(needle, at + 1)) ++n;
  return n;
}
} // namespace

TEST_CASE("shared VTK centerlines", "[vtk][shared]")
{
  if(!shared_data_present()) return;
  SECTION("VMTK aorta: two overlapping paths give a Y tree")
  {
    const auto in = CGAL_tubes::IO::read_VTK_centerlines<Epick>(shared("vmtk_aorta-centerline.vtp"));
    INFO(join(in.warnings));
    const Stats s = stats(in.graph);
    CHECK(s.vertices == 346);
    CHECK(s.edges == 345);
    CHECK(s.components == 1);
    CHECK(s.branching == 1);
    CHECK(s.max_degree == 3);
    CHECK(s.ends == 3);
    CHECK_FALSE(has_duplicate_edges(in.graph));
    // 409 points = 346 distinct + 62 trunk points repeated by the second path + 1 point repeated
    // consecutively (a zero-length segment).
    CHECK(any_warning(in.warnings, "2 polylines overlapping along 62 points were merged"));
    CHECK(any_warning(in.warnings, "1 zero-length segment"));
  }
  SECTION("VMTK aorta branches")
  {
    const auto in = CGAL_tubes::IO::read_VTK_centerlines<Epick>(shared("vmtk_aorta-centerline-branches.vtp"));
    INFO(join(in.warnings));
    const Stats s = stats(in.graph);
    CHECK(s.vertices == 350);
    CHECK(s.cycle_rank == 0);
    CHECK(s.components == 1);
    CHECK(s.branching == 1);
    CHECK(s.ends == 3);
  }
  SECTION("DBiharMesher 721A: legacy ASCII, three lines sharing a junction")
  {
    const auto in = CGAL_tubes::IO::read_VTK_centerlines<SC>(shared("dbihar_721A_Centreline.vtk"));
    INFO(join(in.warnings));
    const Stats s = stats(in.graph);
    CHECK(s.vertices == 357);
    CHECK(s.edges == 356);
    CHECK(s.branching == 1);
    CHECK(s.max_degree == 3);
    CHECK(s.ends == 3);
    CHECK(s.components == 1);
    CHECK(in.graph[0].radius == Approx(2.56268));
  }
  SECTION("DBiharMesher fullSynthetic1: 11 lines, 5 bifurcations")
  {
    const auto in = CGAL_tubes::IO::read_VTK_centerlines<Epick>(shared("dbihar_fullSynthetic1.vtk"));
    INFO(join(in.warnings));
    const Stats s = stats(in.graph);
    CHECK(s.branching == 5);
    CHECK(s.max_degree == 3);
    CHECK(s.ends == 7);
    CHECK(s.components == 1);
    CHECK(s.cycle_rank == 0);
  }
  SECTION("DBiharMesher SyntheticBifurcation_2: its only point array, 'scalars', is the radius")
  {
    const std::string path = shared("dbihar_SyntheticBifurcation_2.vtk");
    // Its only point array is taken as the radius, with a warning; naming it gives the same.
    const auto by_default = CGAL_tubes::IO::read_VTK_centerlines<Epick>(path);
    CHECK_THAT(join(by_default.warnings), Catch::Contains("'scalars'") && Catch::Contains("used as the radius"));
    CHECK(num_vertices(by_default.graph) == 601);
    Read_options o;
    o.radius_array = "scalars";
    const auto in = CGAL_tubes::IO::read_VTK_centerlines<Epick>(path, o);
    INFO(join(in.warnings));
    const Stats s = stats(in.graph);
    CHECK(s.branching == 1);
    CHECK(s.ends == 3);
    CHECK(s.cycle_rank == 0);
  }
  SECTION("MicrovesselChaste network: polylines joined at their ends, with loops")
  {
    // 883 points, 807 distinct coordinates. Vessel tips taper to radius ~1e-5 with samples
    // ~3e-5 apart (the float32 resolution at coordinates ~600): the default tolerance, 1e-6 of the
    // diagonal (~8e-4), merges 5 such consecutive pairs; an exact merge keeps them.
    Read_options exact;
    exact.merge_tolerance = 0;
    const auto ex = CGAL_tubes::IO::read_VTK_centerlines<Epick>(shared("microvesselchaste_tapmeier_network.vtp"), exact);
    CHECK(stats(ex.graph).vertices == 807);
    CHECK(stats(ex.graph).cycle_rank == 4);
    const auto in = CGAL_tubes::IO::read_VTK_centerlines<Epick>(shared("microvesselchaste_tapmeier_network.vtp"));
    INFO(join(in.warnings));
    const Stats s = stats(in.graph);
    CHECK(s.vertices == 802);
    CHECK(any_warning(in.warnings, "5 zero-length segments"));
    CHECK(s.components == 5);
    CHECK(s.cycle_rank == 4);
    CHECK(s.max_degree == 4);
    CHECK_FALSE(has_duplicate_edges(in.graph));
    CHECK(any_warning(in.warnings, "15 samples with a zero radius"));
  }
  SECTION("SimPyInt: two-point cells")
  {
    const auto in = CGAL_tubes::IO::read_VTK_centerlines<Epick>(shared("simpyint_centerlines.vtp"));
    INFO(join(in.warnings));
    const Stats s = stats(in.graph);
    CHECK(s.vertices == 2325);
    CHECK(s.edges == 2324);
    CHECK(s.branching == 4);
    CHECK(s.ends == 6);
    CHECK(s.components == 1);
  }
}

TEST_CASE("shared GXL trees", "[gxl][shared]")
{
  if(!shared_data_present()) return;
  // Degree-1 counts from the edge lists (counted with a script): tree_3D labels only 994 nodes
  // "terminal node" but has 995 leaves besides the inlet n0, and calls the degree-3 node n1 its
  // "root node"; the edge directions make n0 (no incoming edge) the root in both files.
  struct Case { const char* file; std::size_t nodes, ends; };
  for(const Case c : {Case{"opencco_fig6_tree_3D.gxl.xml", 1990, 996}, Case{"opencco_fig6_vascusynth_tree_structure.gxl.xml", 400, 201}})
  {
    INFO(c.file);
    const std::string path = shared(c.file);
    const auto in = CGAL_tubes::IO::read_GXL<Epick>(path);
    const Stats s = stats(in.graph);
    CHECK(s.vertices == c.nodes);
    CHECK(s.vertices == count_in_file(path, "<node "));
    CHECK(s.edges == c.nodes - 1);
    CHECK(s.edges == count_in_file(path, "<edge "));
    CHECK(s.components == 1);
    CHECK(s.cycle_rank == 0);
    CHECK(s.ends == c.ends);
    CHECK(s.branching == s.ends - 2);  // a binary tree
    REQUIRE(in.roots == std::vector<std::size_t>{0});
    CHECK(out_degree(in.roots[0], in.graph) == 1);
    CHECK(in.warnings.empty());
  }
}
