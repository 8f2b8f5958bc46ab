// Copyright (c) 2026 CGAL_tubes developers.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// Tests of IO/write_tube_mesh.h: every format written from Surface_mesh and Polyhedron_3, read back
// with CGAL's own readers (VTP with pugixml, since CGAL's VTP reader needs VTK), exact counts,
// bit-exact coordinates, labels, and the atomic-replacement guarantees.

#include "test_utilities.h"

#include <CGAL_tubes/IO/write_tube_mesh.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Simple_cartesian.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/Polyhedron_3.h>
#include <CGAL/boost/graph/Euler_operations.h>
#include <CGAL/boost/graph/IO/polygon_mesh_io.h>
#include <CGAL/IO/polygon_soup_io.h>
#include <CGAL/Surface_mesh/IO/PLY.h>

#include <catch2/catch.hpp>
#include <pugixml.hpp>

#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using CGAL_tubes::Tube_face_kind;
using CGAL_tubes::Tube_face_label;
using CGAL_tubes::IO::Write_error;
using CGAL_tubes::IO::Write_options;
using CGAL_tubes::IO::write_tube_mesh;

using Epick = CGAL::Exact_predicates_inexact_constructions_kernel;
using SC = CGAL::Simple_cartesian<double>;
using SM = CGAL::Surface_mesh<Epick::Point_3>;
using PH = CGAL::Polyhedron_3<Epick>;
using SM_sc = CGAL::Surface_mesh<SC::Point_3>;

namespace {

// ------------------------------------------------------------------------------------------------
// Fixtures: the expected soup (points and faces, in mesh order) and a mesh built from it.

struct Soup
{
  std::vector<std::array<double, 3>> points;
  std::vector<std::vector<std::size_t>> faces;
  std::vector<Tube_face_label> labels; // empty: none
};

Soup cube_quads()
{
  // Coordinates with long decimal expansions, so a writer with too few digits fails.
  const double xs[2] = {0.1, 1.0 / 3.0 + 1.0};
  const double ys[2] = {-2.5e-7, 3.141592653589793};
  const double zs[2] = {1e5 / 7.0, 12345.678901234567};
  Soup s;
  for(int k = 0; k < 2; ++k)
    for(int j = 0; j < 2; ++j)
      for(int i = 0; i < 2; ++i)
        s.points.push_back({xs[i], ys[j], zs[k]}); // index i + 2j + 4k
  s.faces = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  return s;
}

Soup cube_triangles()
{
  Soup q = cube_quads();
  Soup s;
  s.points = q.points;
  for(const auto& f : q.faces)
  {
    s.faces.push_back({f[0], f[1], f[2]});
    s.faces.push_back({f[0], f[2], f[3]});
  }
  return s;
}

// A 2-simplex hexagonal prism: two hexagonal caps, six quads, every vertex of degree 3.
Soup hexagonal_prism_with_labels()
{
  Soup s;
  const double pi = 3.141592653589793;
  for(int ring = 0; ring < 2; ++ring)
    for(int i = 0; i < 6; ++i)
      s.points.push_back({1.7 * std::cos(2 * pi * i / 6), 1.7 * std::sin(2 * pi * i / 6), ring * 2.9});
  s.faces.push_back({0, 5, 4, 3, 2, 1});
  s.labels.push_back({-1, 0, Tube_face_kind::ROOT_CAP});
  s.faces.push_back({6, 7, 8, 9, 10, 11});
  s.labels.push_back({-1, 1, Tube_face_kind::LEAF_CAP});
  for(std::size_t i = 0; i < 6; ++i)
  {
    const std::size_t j = (i + 1) % 6;
    s.faces.push_back({i, j, 6 + j, 6 + i});
    if(i == 3)
      s.labels.push_back({-1, 2, Tube_face_kind::JUNCTION});
    else
      s.labels.push_back({i < 3 ? 0 : 1, -1, Tube_face_kind::BRANCH});
  }
  return s;
}

// `s` with every face cut into a fan of triangles that keep its label: the shape of the CLI's
// default output (the validated triangulation, labelled like the simplex faces it came from).
Soup fan_triangulated(const Soup& s)
{
  Soup t;
  t.points = s.points;
  for(std::size_t f = 0; f < s.faces.size(); ++f)
    for(std::size_t k = 1; k + 1 < s.faces[f].size(); ++k)
    {
      t.faces.push_back({s.faces[f][0], s.faces[f][k], s.faces[f][k + 1]});
      if(!s.labels.empty())
        t.labels.push_back(s.labels[f]);
    }
  return t;
}

// Builds `mesh` from `s` with BGL free functions; returns the labels as a face property map.
template <typename Mesh>
auto build_mesh(const Soup& s, Mesh& mesh)
{
  using vertex_descriptor = typename boost::graph_traits<Mesh>::vertex_descriptor;
  using Point = typename boost::property_traits<
      typename boost::property_map<Mesh, CGAL::vertex_point_t>::type>::value_type;
  auto vpm = get(CGAL::vertex_point, mesh);
  std::vector<vertex_descriptor> vs;
  for(const auto& p : s.points)
  {
    vs.push_back(add_vertex(mesh));
    put(vpm, vs.back(), Point(p[0], p[1], p[2]));
  }
  auto labels = get(CGAL::dynamic_face_property_t<Tube_face_label>(), mesh);
  for(std::size_t f = 0; f < s.faces.size(); ++f)
  {
    std::vector<vertex_descriptor> face;
    for(std::size_t i : s.faces[f])
      face.push_back(vs[i]);
    const auto fd = CGAL::Euler::add_face(face, mesh);
    REQUIRE(fd != boost::graph_traits<Mesh>::null_face());
    if(!s.labels.empty())
      put(labels, fd, s.labels[f]);
  }
  REQUIRE(num_vertices(mesh) == s.points.size());
  REQUIRE(num_faces(mesh) == s.faces.size());
  return labels;
}

// ------------------------------------------------------------------------------------------------
// File helpers



double as_float(double x) { return static_cast<double>(static_cast<float>(x)); }

// Points and faces must equal the expected soup exactly (the same order, bit-identical doubles;
// `float32` compares with the float-rounded coordinates).
void check_soup(const std::vector<Epick::Point_3>& points, const std::vector<std::vector<std::size_t>>& faces,
                const Soup& expected, bool float32 = false)
{
  REQUIRE(points.size() == expected.points.size());
  REQUIRE(faces.size() == expected.faces.size());
  for(std::size_t i = 0; i < points.size(); ++i)
  {
    INFO("vertex " << i);
    for(int c = 0; c < 3; ++c)
      CHECK(points[i][c] == (float32 ? as_float(expected.points[i][std::size_t(c)]) : expected.points[i][std::size_t(c)]));
  }
  for(std::size_t f = 0; f < faces.size(); ++f)
    CHECK(faces[f] == expected.faces[f]);
}

// STL merges equal points in its own order: compare each triangle's corner coordinates instead.
void check_stl_soup(const std::vector<Epick::Point_3>& points, const std::vector<std::vector<std::size_t>>& faces,
                    const Soup& expected, bool float32)
{
  REQUIRE(points.size() == expected.points.size());
  REQUIRE(faces.size() == expected.faces.size());
  for(std::size_t f = 0; f < faces.size(); ++f)
  {
    REQUIRE(faces[f].size() == 3);
    for(std::size_t k = 0; k < 3; ++k)
    {
      const auto& p = points[faces[f][k]];
      const auto& q = expected.points[expected.faces[f][k]];
      for(int c = 0; c < 3; ++c)
        CHECK(p[c] == (float32 ? as_float(q[std::size_t(c)]) : q[std::size_t(c)]));
    }
  }
}

// PLY face properties, read back with CGAL's Surface_mesh PLY reader (it keeps unknown properties as
// property maps "f:<name>" of the file's type).
void check_ply_labels(const std::string& path, const Soup& expected)
{
  CGAL::Surface_mesh<Epick::Point_3> sm;
  std::ifstream is(path, std::ios::binary);
  std::string comments;
  REQUIRE(CGAL::IO::read_PLY(is, sm, comments, false));
  CHECK(comments.find("kind 0=branch 1=junction 2=root_cap 3=leaf_cap") != std::string::npos);
  REQUIRE(num_faces(sm) == expected.faces.size());
  using F = CGAL::Surface_mesh<Epick::Point_3>::Face_index;
  auto [link, has_link] = sm.property_map<F, std::int32_t>("f:link");
  auto [node, has_node] = sm.property_map<F, std::int32_t>("f:node");
  auto [kind, has_kind] = sm.property_map<F, std::uint8_t>("f:kind");
  REQUIRE(has_link);
  REQUIRE(has_node);
  REQUIRE(has_kind);
  std::size_t i = 0;
  for(F f : faces(sm))
  {
    INFO("face " << i);
    CHECK(link[f] == expected.labels[i].link);
    CHECK(node[f] == expected.labels[i].node);
    CHECK(int(kind[f]) == int(expected.labels[i].kind));
    ++i;
  }
}

// ---- VTP parsing for the test (pugixml + base64), independent of the writer's code --------------

std::string base64_decode(const std::string& text)
{
  auto value = [](char c) -> int {
    if(c >= 'A' && c <= 'Z') return c - 'A';
    if(c >= 'a' && c <= 'z') return c - 'a' + 26;
    if(c >= '0' && c <= '9') return c - '0' + 52;
    if(c == '+') return 62;
    if(c == '/') return 63;
    return -1;
  };
  std::string out;
  std::uint32_t acc = 0;
  int bits = 0;
  for(char c : text)
  {
    if(c == '=')
      break;
    const int v = value(c);
    if(v < 0)
      continue; // whitespace
    acc = (acc << 6) | std::uint32_t(v);
    bits += 6;
    if(bits >= 8)
    {
      bits -= 8;
      out.push_back(char((acc >> bits) & 0xFF));
    }
  }
  return out;
}

template <typename T>
std::vector<T> read_data_array(const pugi::xml_node& array)
{
  std::vector<T> values;
  const std::string format = array.attribute("format").value();
  const std::string text = array.child_value();
  if(format == "ascii")
  {
    std::istringstream is(text);
    is.imbue(std::locale::classic());
    if constexpr(std::is_floating_point<T>::value)
    {
      double d;
      while(is >> d)
        values.push_back(T(d));
    }
    else
    {
      long long x;
      while(is >> x)
        values.push_back(T(x));
    }
    return values;
  }
  REQUIRE(format == "binary");
  const std::string bytes = base64_decode(text);
  REQUIRE(bytes.size() >= 8);
  std::uint64_t size = 0;
  for(int i = 7; i >= 0; --i)
    size = (size << 8) | std::uint8_t(bytes[std::size_t(i)]);
  REQUIRE(size == bytes.size() - 8);
  REQUIRE(size % sizeof(T) == 0);
  values.resize(size / sizeof(T));
  std::memcpy(values.data(), bytes.data() + 8, size); // the test runs on a little-endian host
  return values;
}

pugi::xml_node find_array(const pugi::xml_node& parent, const char* name)
{
  for(pugi::xml_node a : parent.children("DataArray"))
    if(std::string(a.attribute("Name").value()) == name)
      return a;
  return {};
}

void check_vtp(const std::string& path, const Soup& expected)
{
  pugi::xml_document doc;
  const pugi::xml_parse_result ok = doc.load_file(path.c_str());
  INFO(ok.description());
  REQUIRE(ok);
  const pugi::xml_node root = doc.child("VTKFile");
  REQUIRE(root);
  CHECK(std::string(root.attribute("type").value()) == "PolyData");
  CHECK(std::string(root.attribute("version").value()) == "1.0");
  CHECK(std::string(root.attribute("byte_order").value()) == "LittleEndian");
  CHECK(std::string(root.attribute("header_type").value()) == "UInt64");
  const pugi::xml_node piece = root.child("PolyData").child("Piece");
  REQUIRE(piece);
  CHECK(piece.attribute("NumberOfPoints").as_ullong() == expected.points.size());
  CHECK(piece.attribute("NumberOfPolys").as_ullong() == expected.faces.size());

  const pugi::xml_node points = find_array(piece.child("Points"), "Points");
  REQUIRE(points);
  CHECK(std::string(points.attribute("type").value()) == "Float64");
  CHECK(points.attribute("NumberOfComponents").as_int() == 3);
  const auto xyz = read_data_array<double>(points);
  REQUIRE(xyz.size() == 3 * expected.points.size());
  for(std::size_t i = 0; i < xyz.size(); ++i)
    CHECK(xyz[i] == expected.points[i / 3][i % 3]);

  const pugi::xml_node conn = find_array(piece.child("Polys"), "connectivity");
  const pugi::xml_node offs = find_array(piece.child("Polys"), "offsets");
  REQUIRE(conn);
  REQUIRE(offs);
  CHECK(std::string(conn.attribute("type").value()) == "Int64");
  CHECK(std::string(offs.attribute("type").value()) == "Int64");
  std::vector<std::int64_t> expected_conn, expected_offs;
  for(const auto& f : expected.faces)
  {
    for(std::size_t i : f)
      expected_conn.push_back(std::int64_t(i));
    expected_offs.push_back(std::int64_t(expected_conn.size()));
  }
  CHECK(read_data_array<std::int64_t>(conn) == expected_conn);
  CHECK(read_data_array<std::int64_t>(offs) == expected_offs);

  const pugi::xml_node cell_data = piece.child("CellData");
  if(expected.labels.empty())
  {
    CHECK_FALSE(cell_data);
    return;
  }
  REQUIRE(cell_data);
  std::vector<std::int32_t> link, node, kind;
  for(const auto& l : expected.labels)
  {
    link.push_back(l.link);
    node.push_back(l.node);
    kind.push_back(static_cast<std::int32_t>(l.kind));
  }
  for(const char* name : {"link", "node", "kind"})
  {
    INFO("CellData " << name);
    const pugi::xml_node a = find_array(cell_data, name);
    REQUIRE(a);
    CHECK(std::string(a.attribute("type").value()) == "Int32");
    const auto values = read_data_array<std::int32_t>(a);
    CHECK(values == (std::string(name) == "link" ? link : std::string(name) == "node" ? node : kind));
  }
}

bool has_temporary_files(const test_utilities::Temp_dir& dir)
{
  for(const std::string& name : dir.listing())
    if(name.find(".tmp-") != std::string::npos)
      return true;
  return false;
}

// Writes `s` in every format and encoding and reads each file back.
template <typename Mesh>
void round_trip_all_formats(const Soup& s, bool with_labels)
{
  Mesh mesh;
  const auto labels = build_mesh(s, mesh);
  test_utilities::Temp_dir dir;
  const bool triangles = std::all_of(s.faces.begin(), s.faces.end(), [](const auto& f) { return f.size() == 3; });

  for(const std::string format : {"off", "obj", "ply", "stl", "vtp"})
    for(const bool binary : {true, false})
    {
      if(format == "stl" && !triangles)
        continue;
      const std::string path = dir.file(std::string("mesh_") + (binary ? "bin" : "ascii") + "." + format);
      INFO("file " << path);
      Write_options opt;
      opt.binary = binary;
      opt.comment = "written by test_writers\nsecond line";
      if(with_labels)
        write_tube_mesh(path, mesh, opt, labels);
      else
        write_tube_mesh(path, mesh, opt);
      REQUIRE(fs::exists(path));

      std::vector<Epick::Point_3> points;
      std::vector<std::vector<std::size_t>> faces;
      if(format == "vtp")
      {
        Soup expected = s;
        if(!with_labels)
          expected.labels.clear();
        check_vtp(path, expected);
        continue;
      }
      REQUIRE(CGAL::IO::read_polygon_soup(path, points, faces, CGAL::parameters::verbose(false)));
      if(format == "stl")
        check_stl_soup(points, faces, s, binary);
      else
        check_soup(points, faces, s);

      // And as a mesh of the type under test, through CGAL's generic reader.
      Mesh back;
      REQUIRE(CGAL::IO::read_polygon_mesh(path, back, CGAL::parameters::verbose(false)));
      CHECK(num_vertices(back) == s.points.size());
      CHECK(num_faces(back) == s.faces.size());

      if(format == "ply" && with_labels)
        check_ply_labels(path, s);
    }
  CHECK_FALSE(has_temporary_files(dir));
}

} // namespace

// ------------------------------------------------------------------------------------------------

TEMPLATE_TEST_CASE("every format round-trips through CGAL's readers", "[write_tube_mesh]", SM, PH)
{
  SECTION("cube of 6 quads") { round_trip_all_formats<TestType>(cube_quads(), false); }
  SECTION("triangulated cube") { round_trip_all_formats<TestType>(cube_triangles(), false); }
  SECTION("hexagonal prism simplex mesh with labels") { round_trip_all_formats<TestType>(hexagonal_prism_with_labels(), true); }
  SECTION("triangulated hexagonal prism with labels (all formats, STL included)")
  {
    round_trip_all_formats<TestType>(fan_triangulated(hexagonal_prism_with_labels()), true);
  }
  SECTION("hexagonal prism simplex mesh without labels")
  {
    Soup s = hexagonal_prism_with_labels();
    round_trip_all_formats<TestType>(s, false);
  }
}

TEST_CASE("a Simple_cartesian Surface_mesh and an explicit vertex_point_map", "[write_tube_mesh]")
{
  const Soup s = cube_quads();
  SM_sc mesh;
  build_mesh(s, mesh);
  // A second point map: the first vertex moved; the writer must use the map it is given.
  auto moved = mesh.add_property_map<SM_sc::Vertex_index, SC::Point_3>("v:moved").first;
  for(auto v : vertices(mesh))
    moved[v] = mesh.point(v);
  moved[*vertices(mesh).begin()] = SC::Point_3(-7.25, 8.5, 0.125);
  test_utilities::Temp_dir dir;
  write_tube_mesh(dir.file("moved.off"), mesh, Write_options(), CGAL::parameters::vertex_point_map(moved));
  write_tube_mesh(dir.file("moved_labels.off"), mesh, Write_options(), CGAL_tubes::IO::No_face_labels(),
                  CGAL::parameters::vertex_point_map(moved));
  for(const char* name : {"moved.off", "moved_labels.off"})
  {
    std::vector<Epick::Point_3> points;
    std::vector<std::vector<std::size_t>> faces;
    REQUIRE(CGAL::IO::read_OFF(dir.file(name), points, faces));
    Soup expected = s;
    expected.points[0] = {-7.25, 8.5, 0.125};
    check_soup(points, faces, expected);
  }
  write_tube_mesh(dir.file("internal.off"), mesh);
  std::vector<Epick::Point_3> points;
  std::vector<std::vector<std::size_t>> faces;
  REQUIRE(CGAL::IO::read_OFF(dir.file("internal.off"), points, faces));
  check_soup(points, faces, s);
}

TEST_CASE("file contents: headers, comments, groups", "[write_tube_mesh]")
{
  const Soup s = hexagonal_prism_with_labels();
  SM mesh;
  const auto labels = build_mesh(s, mesh);
  test_utilities::Temp_dir dir;
  Write_options opt;
  opt.comment = "tube 1 -- test";

  SECTION("PLY binary header declares the label properties and the kind legend")
  {
    write_tube_mesh(dir.file("a.ply"), mesh, opt, labels);
    const std::string bytes = test_utilities::read_file(dir.file("a.ply"));
    const std::string header = bytes.substr(0, bytes.find("end_header\n") + 11);
    CHECK(header ==
          "ply\nformat binary_little_endian 1.0\ncomment tube 1 -- test\n"
          "comment kind 0=branch 1=junction 2=root_cap 3=leaf_cap\n"
          "comment link and node index the Centerline_topology; -1 = none\n"
          "element vertex 12\nproperty double x\nproperty double y\nproperty double z\n"
          "element face 8\nproperty list uchar int vertex_indices\n"
          "property int link\nproperty int node\nproperty uchar kind\nend_header\n");
    // Exact size: 12 vertices * 24 bytes + faces (1 + 4k + 4 + 4 + 1 bytes): 2 hexagons, 6 quads.
    CHECK(bytes.size() == header.size() + 12 * 24 + 2 * (1 + 24 + 9) + 6 * (1 + 16 + 9));
  }
  SECTION("OBJ groups faces by label, in face order")
  {
    write_tube_mesh(dir.file("a.obj"), mesh, opt, labels);
    std::istringstream is(test_utilities::read_file(dir.file("a.obj")));
    std::vector<std::string> groups;
    std::string line;
    std::size_t faces_seen = 0, v_lines = 0;
    while(std::getline(is, line))
    {
      if(line.rfind("g ", 0) == 0)
        groups.push_back(line.substr(2));
      else if(line.rfind("f ", 0) == 0)
        ++faces_seen;
      else if(line.rfind("v ", 0) == 0)
        ++v_lines;
    }
    CHECK(v_lines == 12);
    CHECK(faces_seen == 8);
    CHECK(groups == std::vector<std::string>{"root_cap_0", "leaf_cap_1", "branch_0", "junction_2", "branch_1"});
    CHECK(test_utilities::read_file(dir.file("a.obj")).rfind("# tube 1 -- test\n", 0) == 0);
  }
  SECTION("OBJ groups a labelled triangle mesh like its polygons")
  {
    SM tri;
    const auto tri_labels = build_mesh(fan_triangulated(s), tri);
    write_tube_mesh(dir.file("t.obj"), tri, opt, tri_labels);
    std::istringstream is(test_utilities::read_file(dir.file("t.obj")));
    std::vector<std::string> groups;
    std::string line;
    std::size_t faces_seen = 0;
    while(std::getline(is, line))
    {
      if(line.rfind("g ", 0) == 0)
        groups.push_back(line.substr(2));
      else if(line.rfind("f ", 0) == 0)
        ++faces_seen;
    }
    CHECK(faces_seen == 2 * 4 + 6 * 2);  // hexagons: 4 triangles each, quads: 2
    CHECK(groups == std::vector<std::string>{"root_cap_0", "leaf_cap_1", "branch_0", "junction_2", "branch_1"});
  }
  SECTION("OFF keeps comments as # lines after the keyword")
  {
    write_tube_mesh(dir.file("a.off"), mesh, opt);
    CHECK(test_utilities::read_file(dir.file("a.off")).rfind("OFF\n# tube 1 -- test\n12 8 0\n", 0) == 0);
  }
  SECTION("VTP comment is valid XML even with '--'")
  {
    write_tube_mesh(dir.file("a.vtp"), mesh, opt, labels);
    check_vtp(dir.file("a.vtp"), s);
    CHECK(test_utilities::read_file(dir.file("a.vtp")).find("<!-- tube 1 - - test -->") != std::string::npos);
  }
  SECTION("binary STL header never starts with 'solid'")
  {
    SM tri;
    build_mesh(cube_triangles(), tri);
    opt.comment = "solid looking comment";
    write_tube_mesh(dir.file("a.stl"), tri, opt);
    const std::string bytes = test_utilities::read_file(dir.file("a.stl"));
    REQUIRE(bytes.size() == 84 + 12 * 50);
    CHECK(bytes.rfind("solid", 0) == std::string::npos);
    CHECK(bytes[80] == 12);
    std::vector<Epick::Point_3> points;
    std::vector<std::vector<std::size_t>> faces;
    REQUIRE(CGAL::IO::read_STL(dir.file("a.stl"), points, faces, CGAL::parameters::verbose(false)));
    CHECK(faces.size() == 12);
  }
}

TEST_CASE("format selection", "[write_tube_mesh]")
{
  SM mesh;
  build_mesh(cube_quads(), mesh);
  test_utilities::Temp_dir dir;

  SECTION("extensions are case-insensitive")
  {
    write_tube_mesh(dir.file("CUBE.OFF"), mesh);
    CHECK(test_utilities::read_file(dir.file("CUBE.OFF")).rfind("OFF\n", 0) == 0);
    write_tube_mesh(dir.file("cube.Ply"), mesh);
    CHECK(test_utilities::read_file(dir.file("cube.Ply")).rfind("ply\nformat binary_little_endian 1.0\n", 0) == 0);
  }
  SECTION("an explicit format overrides the extension")
  {
    Write_options opt;
    opt.format = "PLY";
    opt.binary = false;
    write_tube_mesh(dir.file("cube.dat"), mesh, opt);
    CHECK(test_utilities::read_file(dir.file("cube.dat")).rfind("ply\nformat ascii 1.0\n", 0) == 0);
    opt.format = ".vtp";
    write_tube_mesh(dir.file("cube.off"), mesh, opt);
    CHECK(test_utilities::read_file(dir.file("cube.off")).rfind("<?xml", 0) == 0);
  }
  SECTION("unknown extension: exception names the file and the formats, nothing created")
  {
    const std::string path = dir.file("cube.xyz");
    try
    {
      write_tube_mesh(path, mesh);
      FAIL("no exception");
    }
    catch(const Write_error& e)
    {
      const std::string what = e.what();
      CHECK(what.find(path) != std::string::npos);
      CHECK(what.find("off, obj, ply, stl, vtp") != std::string::npos);
      CHECK(e.file() == path);
    }
    CHECK_THROWS_AS(write_tube_mesh(dir.file("noextension"), mesh), Write_error);
    Write_options opt;
    opt.format = "gltf";
    CHECK_THROWS_WITH(write_tube_mesh(dir.file("cube.off"), mesh, opt), Catch::Contains("gltf"));
    CHECK(dir.listing().empty());
  }
  SECTION("supported_mesh_formats")
  {
    CHECK(CGAL_tubes::IO::supported_mesh_formats() == std::vector<std::string>{"off", "obj", "ply", "stl", "vtp"});
  }
  SECTION("resolve_mesh_format: the writer's choice, before anything is written")
  {
    using CGAL_tubes::IO::resolve_mesh_format;
    CHECK(resolve_mesh_format("a/b/CUBE.OFF") == "off");
    CHECK(resolve_mesh_format("cube.Ply") == "ply");
    Write_options opt;
    opt.format = ".VTP";
    CHECK(resolve_mesh_format("cube.off", opt) == "vtp");
    CHECK_THROWS_WITH(resolve_mesh_format("cube.xyz"), Catch::Contains("off, obj, ply, stl, vtp"));
    CHECK_THROWS_AS(resolve_mesh_format("noextension"), Write_error);
    opt.format = "gltf";
    CHECK_THROWS_WITH(resolve_mesh_format("cube.off", opt), Catch::Contains("unknown mesh format 'gltf'"));
    CHECK(dir.listing().empty());
  }
}

TEST_CASE("refused meshes and atomic replacement", "[write_tube_mesh]")
{
  test_utilities::Temp_dir dir;
  SM good;
  build_mesh(cube_quads(), good);

  SECTION("a path in a non-existent directory throws and creates nothing")
  {
    const fs::path missing = dir.path() / "no_such_dir";
    CHECK_THROWS_AS(write_tube_mesh((missing / "cube.off").string(), good), Write_error);
    CHECK_FALSE(fs::exists(missing));
    CHECK(dir.listing().empty());
  }
  SECTION("non-finite coordinates leave an existing file byte-identical")
  {
    const std::string path = dir.file("old.ply");
    {
      std::ofstream os(path, std::ios::binary);
      os << "old content\n";
    }
    for(const double bad : {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(),
                            -std::numeric_limits<double>::infinity()})
    {
      Soup s = cube_quads();
      s.points[5][1] = bad;
      PH mesh;
      build_mesh(s, mesh);
      try
      {
        write_tube_mesh(path, mesh);
        FAIL("no exception");
      }
      catch(const Write_error& e)
      {
        CHECK(std::string(e.what()).find("non-finite") != std::string::npos);
        CHECK(std::string(e.what()).find("vertex 5") != std::string::npos);
      }
      CHECK(test_utilities::read_file(path) == "old content\n");
      CHECK(dir.listing() == std::vector<std::string>{"old.ply"});
    }
  }
  SECTION("STL refuses polygons, and float overflow in binary STL")
  {
    CHECK_THROWS_WITH(write_tube_mesh(dir.file("cube.stl"), good), Catch::Contains("triangulate"));
    Soup s = cube_triangles();
    s.points[2][0] = 1e300;
    SM big;
    build_mesh(s, big);
    CHECK_THROWS_WITH(write_tube_mesh(dir.file("big.stl"), big), Catch::Contains("float range"));
    CHECK(dir.listing().empty());
    Write_options ascii;
    ascii.binary = false;
    write_tube_mesh(dir.file("big.stl"), big, ascii); // ASCII STL has the range of double
    std::vector<Epick::Point_3> points;
    std::vector<std::vector<std::size_t>> faces;
    REQUIRE(CGAL::IO::read_STL(dir.file("big.stl"), points, faces, CGAL::parameters::verbose(false)));
    check_stl_soup(points, faces, s, false);
  }
  SECTION("a successful write replaces the old file and leaves no temporary file")
  {
    const std::string path = dir.file("cube.off");
    {
      std::ofstream os(path);
      os << "old content that is longer than nothing\n";
    }
    fs::permissions(path, fs::perms::owner_read | fs::perms::owner_write, fs::perm_options::replace);
    write_tube_mesh(path, good);
    std::vector<Epick::Point_3> points;
    std::vector<std::vector<std::size_t>> faces;
    REQUIRE(CGAL::IO::read_OFF(path, points, faces));
    check_soup(points, faces, cube_quads());
    CHECK(dir.listing() == std::vector<std::string>{"cube.off"});
    CHECK((fs::status(path).permissions() & fs::perms::all) == (fs::perms::owner_read | fs::perms::owner_write));
  }
  SECTION("a directory as target throws and stays a directory")
  {
    fs::create_directory(dir.path() / "sub.off");
    CHECK_THROWS_WITH(write_tube_mesh(dir.file("sub.off"), good), Catch::Contains("directory"));
    CHECK(fs::is_directory(dir.path() / "sub.off"));
    CHECK(dir.listing() == std::vector<std::string>{"sub.off"});
  }
  SECTION("writing through a symbolic link replaces the link's target, keeps the link")
  {
    const std::string real = dir.file("real.off");
    const std::string link = dir.file("link.off");
    {
      std::ofstream os(real);
      os << "old\n";
    }
    fs::create_symlink(real, link);
    write_tube_mesh(link, good);
    CHECK(fs::is_symlink(link));
    CHECK(test_utilities::read_file(real).rfind("OFF\n", 0) == 0);
    CHECK(dir.listing() == std::vector<std::string>{"link.off", "real.off"});
  }
}

TEST_CASE("a failure in the middle of a write removes the temporary file", "[write_tube_mesh]")
{
  test_utilities::Temp_dir dir;
  const std::string path = dir.file("target.off");
  {
    std::ofstream os(path, std::ios::binary);
    os << "old content\n";
  }
  struct Disk_full
  {};
  CHECK_THROWS_AS(CGAL_tubes::internal::write_file_atomically(path,
                                                              [](std::ostream& os) {
                                                                os << "partial data";
                                                                throw Disk_full();
                                                              }),
                  Disk_full);
  CHECK(test_utilities::read_file(path) == "old content\n");
  CHECK(dir.listing() == std::vector<std::string>{"target.off"});
}

TEST_CASE("faces of more than 255 vertices use a wide PLY list count", "[write_tube_mesh]")
{
  // A two-faced disk: one 300-gon on each side, a closed (degenerate but valid) polygon mesh.
  Soup s;
  const double pi = 3.141592653589793;
  std::vector<std::size_t> up, down;
  for(std::size_t i = 0; i < 300; ++i)
  {
    s.points.push_back({std::cos(2 * pi * double(i) / 300), std::sin(2 * pi * double(i) / 300), 0.});
    up.push_back(i);
    down.push_back(299 - i);
  }
  s.faces = {up, down};
  SM mesh;
  build_mesh(s, mesh);
  test_utilities::Temp_dir dir;
  for(const bool binary : {true, false})
  {
    Write_options opt;
    opt.binary = binary;
    const std::string path = dir.file(binary ? "disk_bin.ply" : "disk_ascii.ply");
    write_tube_mesh(path, mesh, opt);
    CHECK(test_utilities::read_file(path).find("property list int int vertex_indices\n") != std::string::npos);
    std::vector<Epick::Point_3> points;
    std::vector<std::vector<std::size_t>> faces;
    REQUIRE(CGAL::IO::read_PLY(path, points, faces, CGAL::parameters::verbose(false)));
    check_soup(points, faces, s);
  }
}

TEST_CASE("a Surface_mesh with removed, uncollected elements", "[write_tube_mesh]")
{
  // The removed vertex comes first, so live indices run 1..8 while num_vertices() is 8: writers must
  // number vertices contiguously in vertices() order, not by idx().
  const Soup s = cube_quads();
  SM mesh;
  const SM::Vertex_index dummy = mesh.add_vertex(SM::Point(9, 9, 9));
  std::vector<SM::Vertex_index> vs;
  for(const auto& p : s.points)
    vs.push_back(mesh.add_vertex(SM::Point(p[0], p[1], p[2])));
  for(const auto& f : s.faces)
  {
    std::vector<SM::Vertex_index> face;
    for(std::size_t i : f)
      face.push_back(vs[i]);
    REQUIRE(CGAL::Euler::add_face(face, mesh) != SM::null_face());
  }
  mesh.remove_vertex(dummy);
  REQUIRE(mesh.has_garbage());
  test_utilities::Temp_dir dir;
  for(const char* name : {"g.off", "g.ply"})
  {
    write_tube_mesh(dir.file(name), mesh);
    std::vector<Epick::Point_3> points;
    std::vector<std::vector<std::size_t>> faces;
    REQUIRE(CGAL::IO::read_polygon_soup(dir.file(name), points, faces, CGAL::parameters::verbose(false)));
    check_soup(points, faces, s);
  }
}
