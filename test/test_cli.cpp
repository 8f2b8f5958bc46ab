// Copyright (c) 2026 CGAL_tubes developers.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// End-to-end tests of the command-line program tools/cgal_tubes.cpp, run as a child process
// (std::system, stdout and stderr captured into files of a fresh temporary directory per test).
// Outputs are read back with CGAL's own readers, independent of the writers under test, and the
// `info` counts are compared with expectations derived here from the files themselves (SWC) or
// from the shared data's SOURCES.md (other formats).
//
// Exit codes under test (tools/cgal_tubes.cpp): 0 ok, 1 usage, 2 bad input, 3 validation failed,
// 4 write error; anything >= 5 (internal error) or >= 128 (signal) is a defect.

// PMP::triangulate_faces builds a constrained Delaunay triangulation per polygon; without this its
// CDT prints a performance hint on every non-planar hexagon it cannot triangulate.
#define CGAL_NO_CDT_2_WARNING

#include "fixtures.h"
#include "test_utilities.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/Surface_mesh/IO/PLY.h>
#include <CGAL/boost/graph/IO/polygon_mesh_io.h>
#include <CGAL/boost/graph/helpers.h>
#include <CGAL/IO/polygon_soup_io.h>
#include <CGAL/Polygon_mesh_processing/manifoldness.h>
#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/repair_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Polygon_mesh_processing/triangulate_faces.h>

#include <catch2/catch.hpp>
#include <pugixml.hpp>

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <locale>
#include <map>
#include <numeric>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;
namespace PMP = CGAL::Polygon_mesh_processing;

namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Mesh = CGAL::Surface_mesh<K::Point_3>;

const std::string cli = CGAL_TUBES_CLI;
const std::string shared_data = CGAL_TUBES_SHARED_DATA;
const std::string source_dir = CGAL_TUBES_SOURCE_DIR;

/// A fresh directory, removed with its content at the end of the test.


// What follows `"key":` and the whitespace after it in a JSON report (the first occurrence), for
// reading one figure whatever the layout.
std::string json_after(const std::string& json, const std::string& key)
{
  const std::string k = "\"" + key + "\":";
  const std::size_t at = json.find(k);
  REQUIRE(at != std::string::npos);
  return json.substr(json.find_first_not_of(" \n\t\r", at + k.size()));
}

// A JSON document without the whitespace outside its strings: what a report says, not its layout.
std::string compact_json(const std::string& json)
{
  std::string out;
  bool in_string = false, escaped = false;
  for(const char ch : json)
  {
    if(in_string)
    {
      if(escaped) escaped = false;
      else if(ch == '\\') escaped = true;
      else if(ch == '"') in_string = false;
    }
    else if(ch == '"') in_string = true;
    else if(ch == ' ' || ch == '\n' || ch == '\t' || ch == '\r') continue;
    out += ch;
  }
  return out;
}

void spit(const std::string& path, const std::string& text)
{
  std::ofstream out(path, std::ios::binary);
  out << text;
}

std::string quote(const std::string& s)
{
  std::string q = "'";
  for(char c : s)
  {
    if(c == '\'') q += "'\\''";
    else q += c;
  }
  return q + "'";
}

struct Result
{
  int code = -1;  // exit code; 128 + signal when killed
  std::string out, err;
  std::string all() const { return out + err; }
};

/// Runs the CLI with `args` (quoted one by one); the captured streams go to files in `dir`.
Result run(const std::vector<std::string>& args, const test_utilities::Temp_dir& dir)
{
  static int counter = 0;  // unique capture names inside one test's directory
  const std::string tag = std::to_string(++counter);
  const std::string out = dir / ("stdout-" + tag + ".txt"), err = dir / ("stderr-" + tag + ".txt");
  std::string cmd = quote(cli);
  for(const auto& a : args) cmd += " " + quote(a);
  cmd += " >" + quote(out) + " 2>" + quote(err);
  const int status = std::system(cmd.c_str());
  Result r;
  if(status == -1) r.code = -1;
  else if(WIFEXITED(status)) r.code = WEXITSTATUS(status);
  else if(WIFSIGNALED(status)) r.code = 128 + WTERMSIG(status);
  r.out = test_utilities::read_file(out);
  r.err = test_utilities::read_file(err);
  fs::remove(out);
  fs::remove(err);
  return r;
}

/// The number after `key` in the `info` output, or -1 when the key is absent.
long field(const std::string& text, const std::string& key)
{
  std::size_t q = text.rfind(key, 0) == 0 ? 0 : text.find("\n" + key);
  if(q == std::string::npos) return -1;
  if(q != 0) ++q;
  const char* s = text.c_str() + q + key.size();
  char* end = nullptr;
  const long v = std::strtol(s, &end, 10);
  return end == s ? -1 : v;
}

bool has_tmp_file(const test_utilities::Temp_dir& dir)
{
  for(const auto& n : dir.listing())
    if(n.find(".tmp-") != std::string::npos) return true;
  return false;
}

bool ends_with(const std::string& s, const std::string& e)
{
  return s.size() >= e.size() && s.compare(s.size() - e.size(), e.size(), e) == 0;
}

std::vector<std::string> files_in(const std::string& dir, const std::vector<std::string>& extensions)
{
  std::vector<std::string> out;
  if(!fs::is_directory(dir)) return out;
  for(const auto& e : fs::directory_iterator(dir))
    for(const auto& x : extensions)
      if(ends_with(e.path().filename().string(), x)) { out.push_back(e.path().string()); break; }
  std::sort(out.begin(), out.end());
  return out;
}

// ---------------------------------------------------------------------------------------------
// Independent SWC expectations: counted from the text, not through the library's reader.

struct SWC_expectation
{
  long lines = 0;            // sample lines
  long roots = 0;            // parent < 0
  long collapsed = 0;        // soma samples minus soma groups (each group becomes one sample)
  long zero_len_plain = 0;   // child at the parent's exact position, neither of type 1
  long zero_len_soma = 0;    // the same with a soma sample involved (the soma node moves)
};

SWC_expectation swc_expectation(const std::string& path)
{
  struct Rec { long long id, type, parent; double x, y, z; };
  std::vector<Rec> recs;
  std::ifstream in(path, std::ios::binary);
  std::string line;
  while(std::getline(in, line))
  {
    const std::size_t hash = line.find('#');
    if(hash != std::string::npos) line.resize(hash);
    std::istringstream ls(line);
    Rec r;
    double radius;
    if(!(ls >> r.id >> r.type >> r.x >> r.y >> r.z >> radius >> r.parent)) continue;  // blank line
    recs.push_back(r);
  }
  SWC_expectation e;
  e.lines = long(recs.size());
  std::map<long long, std::size_t> index;
  for(std::size_t i = 0; i < recs.size(); ++i) index[recs[i].id] = i;
  std::vector<std::size_t> rep(recs.size());
  std::iota(rep.begin(), rep.end(), std::size_t(0));
  auto find = [&](std::size_t v) {
    while(rep[v] != v) v = rep[v] = rep[rep[v]];
    return v;
  };
  long soma = 0, merges = 0;
  for(std::size_t i = 0; i < recs.size(); ++i)
  {
    const Rec& r = recs[i];
    if(r.type == 1) ++soma;
    if(r.parent < 0) { ++e.roots; continue; }
    const Rec& p = recs[index.at(r.parent)];
    if(r.type == 1 && p.type == 1)
    {
      const std::size_t a = find(i), b = find(index.at(r.parent));
      if(a != b) { rep[a] = b; ++merges; }
      continue;
    }
    if(r.x == p.x && r.y == p.y && r.z == p.z) (r.type == 1 || p.type == 1 ? e.zero_len_soma : e.zero_len_plain)++;
  }
  e.collapsed = merges;
  (void)soma;
  return e;
}

long merged_zero_length(const std::string& info_out)
{
  static const std::regex re("([0-9]+) zero-length segment");
  std::smatch m;
  return std::regex_search(info_out, m, re) ? std::stol(m[1]) : 0;
}

/// Checks every `info` field is present and the counts hold together: segments - samples + trees
/// is the cycle rank, and each non-root node has one parent link (plus one per cycle).
void check_info_consistency(const Result& r, const std::string& file)
{
  INFO(file << "\n" << r.all());
  REQUIRE(r.code == 0);
  const long samples = field(r.out, "samples:"), segments = field(r.out, "segments:"),
             trees = field(r.out, "trees:"), nodes = field(r.out, "nodes:"), branches = field(r.out, "branches:"),
             cycles = field(r.out, "cycles:");
  REQUIRE(samples > 0);
  REQUIRE(segments >= 0);
  REQUIRE(trees >= 1);
  REQUIRE(nodes >= 1);
  REQUIRE(branches >= 0);
  REQUIRE(cycles >= 0);
  CHECK(segments - samples + trees == cycles);
  CHECK(branches == nodes - trees + cycles);
  CHECK(nodes <= samples);
}

// ---------------------------------------------------------------------------------------------
// Mesh read-back with CGAL.

struct Mesh_check
{
  bool read = false, valid = false, closed = false, manifold = false;
  std::size_t vertices = 0, faces = 0, max_degree = 0, min_degree = 0;
};

Mesh_check check_mesh(const Mesh& m)
{
  Mesh_check c;
  c.read = true;
  c.valid = CGAL::is_valid_polygon_mesh(m);
  c.closed = CGAL::is_closed(m);
  // All at once: PMP::is_non_manifold_vertex walks every halfedge of the mesh per call.
  std::vector<Mesh::Halfedge_index> umbrellas;
  PMP::non_manifold_vertices(m, std::back_inserter(umbrellas));
  c.manifold = umbrellas.empty();
  c.vertices = num_vertices(m);
  c.faces = num_faces(m);
  c.min_degree = std::numeric_limits<std::size_t>::max();
  for(auto v : vertices(m))
  {
    const std::size_t d = CGAL::degree(v, m);
    c.max_degree = std::max(c.max_degree, d);
    c.min_degree = std::min(c.min_degree, d);
  }
  return c;
}

/// OFF, OBJ, PLY: shared vertices, so CGAL's BGL reader builds the mesh directly (it refuses a
/// non-manifold or badly oriented input instead of repairing it).
Mesh_check read_indexed(const std::string& path, Mesh& m)
{
  m.clear();
  if(!CGAL::IO::read_polygon_mesh(path, m, CGAL::parameters::verbose(false))) return {};
  return check_mesh(m);
}

/// STL has no shared vertices: read the soup, merge duplicate points, orient, and build. An
/// orientation that has to duplicate points means the surface was not a 2-manifold.
Mesh_check read_stl(const std::string& path, Mesh& m, bool* oriented_without_split = nullptr)
{
  m.clear();
  std::vector<K::Point_3> points;
  std::vector<std::array<std::size_t, 3>> triangles;
  if(!CGAL::IO::read_polygon_soup(path, points, triangles)) return {};
  const std::size_t read_triangles = triangles.size();
  PMP::repair_polygon_soup(points, triangles);
  const bool ok = PMP::orient_polygon_soup(points, triangles);
  if(oriented_without_split) *oriented_without_split = ok;
  if(!PMP::is_polygon_soup_a_polygon_mesh(triangles)) return {};
  PMP::polygon_soup_to_polygon_mesh(points, triangles, m);
  Mesh_check c = check_mesh(m);
  if(read_triangles != c.faces) c.valid = false;  // the repair dropped degenerate or duplicate triangles
  return c;
}

/// The kinds found in a PLY's face property `kind` (CGAL's Surface_mesh PLY reader keeps unknown
/// face properties as maps "f:<name>"); every face must also carry `link` and `node`.
std::set<int> ply_face_kinds(const std::string& path, std::size_t expected_faces)
{
  Mesh m;
  std::ifstream is(path, std::ios::binary);
  std::string comments;
  REQUIRE(CGAL::IO::read_PLY(is, m, comments, false));
  CHECK(num_faces(m) == expected_faces);
  CHECK(m.property_map<Mesh::Face_index, std::int32_t>("f:link").second);
  CHECK(m.property_map<Mesh::Face_index, std::int32_t>("f:node").second);
  const auto kind = m.property_map<Mesh::Face_index, std::uint8_t>("f:kind");
  REQUIRE(kind.second);
  std::set<int> kinds;
  for(const auto f : faces(m)) kinds.insert(int(kind.first[f]));
  return kinds;
}

/// The label kinds of an OBJ's groups `g <kind>_<index>`; every face must follow a group line.
std::set<std::string> obj_group_kinds(const std::string& path)
{
  std::ifstream in(path);
  std::string line;
  std::set<std::string> kinds;
  bool grouped = false, face_outside_group = false;
  while(std::getline(in, line))
  {
    if(line.rfind("g ", 0) == 0)
    {
      grouped = true;
      kinds.insert(line.substr(2, line.rfind('_') - 2));
    }
    else if(line.rfind("f ", 0) == 0 && !grouped) face_outside_group = true;
  }
  CHECK_FALSE(face_outside_group);
  return kinds;
}

/// What a tool that triangulates polygons its own way gets from a written mesh: CGAL's reader, then
/// PMP::triangulate_faces (a no-op on triangles), then CGAL's checks on that triangulation. This is
/// the acceptance's independent check of issue 14: it shares no code with our validation.
struct Foreign_check
{
  bool read = false, all_triangles = false, triangulated = false, closed = false, manifold = false;
  bool self_intersects = true;
  std::size_t faces = 0, triangles = 0;
  bool ok() const { return read && triangulated && closed && manifold && !self_intersects; }
};

Foreign_check triangulate_like_another_tool(const std::string& path)
{
  Foreign_check c;
  Mesh m;
  if(!CGAL::IO::read_polygon_mesh(path, m, CGAL::parameters::verbose(false))) return c;
  c.read = true;
  c.faces = num_faces(m);
  c.all_triangles = CGAL::is_triangle_mesh(m);
  // triangulate_faces returns false, leaving the polygon as it is, when the polygon's projection
  // cannot be triangulated without crossing itself.
  c.triangulated = PMP::triangulate_faces(m) && CGAL::is_triangle_mesh(m);
  c.triangles = num_faces(m);
  c.closed = CGAL::is_closed(m);
  std::vector<Mesh::Halfedge_index> umbrellas;
  PMP::non_manifold_vertices(m, std::back_inserter(umbrellas));
  c.manifold = umbrellas.empty();
  if(c.triangulated) c.self_intersects = PMP::does_self_intersect(m);
  return c;
}

/// The checks of `triangulate_like_another_tool` on the file, each named in the failure message.
Foreign_check check_foreign_triangulation(const std::string& path, bool expect_intersection_free = true)
{
  const Foreign_check c = triangulate_like_another_tool(path);
  INFO(path << ": " << c.faces << " faces read, " << c.triangles << " after PMP::triangulate_faces");
  REQUIRE(c.read);
  CHECK(c.all_triangles);  // the default output: nothing left for another tool to choose
  CHECK(c.triangulated);
  CHECK(c.closed);
  CHECK(c.manifold);
  if(expect_intersection_free) CHECK_FALSE(c.self_intersects);
  return c;
}

/// A fixture of test/fixtures.h as an SWC file (every sample of type 3, so no soma rule applies;
/// 17 significant digits, so the CLI reads the fixture's own coordinates).
std::string fixture_swc(const fixtures::Fixture<K>& f)
{
  std::ostringstream os;
  os.imbue(std::locale::classic());
  os << std::setprecision(17) << "# fixture " << f.source << "\n";
  for(std::size_t v = 0; v < f.parents.size(); ++v)
  {
    const auto& s = f.graph[v];
    const long long parent = f.parents[v] == fixtures::Fixture<K>::none ? -1 : static_cast<long long>(f.parents[v] + 1);
    os << v + 1 << " 3 " << s.point.x() << " " << s.point.y() << " " << s.point.z() << " " << s.radius << " "
       << parent << "\n";
  }
  return os.str();
}

const std::string ds1 = source_dir + "/data/ds1_artificial.swc";

/// Two straight tubes crossing at the origin, as two separate trees: no intersection-free surface
/// exists without their union, so `mesh --no-union` must end with exit code 3 (crossing branches).
const std::string crossing_swc = "1 2 -5 0 0 1 -1\n2 2 0 0 0 1 1\n3 2 5 0 0 1 2\n"
                                 "4 2 0 -5 0 1 -1\n5 2 0 0 0.5 1 4\n6 2 0 5 0 1 5\n";

/// A three-point polyline with a radius array, ASCII VTK XML PolyData.
const std::string small_vtp =
  "<?xml version=\"1.0\"?>\n"
  "<VTKFile type=\"PolyData\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
  "  <PolyData>\n"
  "    <Piece NumberOfPoints=\"3\" NumberOfVerts=\"0\" NumberOfLines=\"1\" NumberOfStrips=\"0\" NumberOfPolys=\"0\">\n"
  "      <PointData>\n"
  "        <DataArray type=\"Float64\" Name=\"Radius\" format=\"ascii\">1 1.5 1</DataArray>\n"
  "      </PointData>\n"
  "      <Points>\n"
  "        <DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">0 0 0 0 0 5 0 0 10</DataArray>\n"
  "      </Points>\n"
  "      <Lines>\n"
  "        <DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">0 1 2</DataArray>\n"
  "        <DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">3</DataArray>\n"
  "      </Lines>\n"
  "    </Piece>\n"
  "  </PolyData>\n"
  "</VTKFile>\n";

} // namespace

// =============================================================================================
// 1. info on the shared data

TEST_CASE("info: every shared SWC file, counts derived from the file", "[cli][info]")
{
  const auto files = files_in(shared_data + "/swc", {".swc"});
  const auto vessel_swc = files_in(shared_data + "/vessels", {".swc"});
  if(files.empty())
  {
    WARN("shared data folder " << shared_data << "/swc absent: skipped");
    return;
  }
  test_utilities::Temp_dir dir;
  std::vector<std::string> all = files;
  all.insert(all.end(), vessel_swc.begin(), vessel_swc.end());
  for(const auto& f : all)
  {
    const Result r = run({"info", f}, dir);
    check_info_consistency(r, f);
    const SWC_expectation e = swc_expectation(f);
    const long merged = merged_zero_length(r.out);
    INFO(f << "\n" << r.out << "lines " << e.lines << ", collapsed soma samples " << e.collapsed
           << ", zero-length " << e.zero_len_plain << " + " << e.zero_len_soma << " at a soma, merged " << merged);
    CHECK(field(r.out, "samples:") == e.lines - e.collapsed - merged);
    // Every zero-length segment between non-soma samples is merged; those at a soma only when the
    // collapsed soma node still coincides with the child.
    CHECK(merged >= e.zero_len_plain);
    CHECK(merged <= e.zero_len_plain + e.zero_len_soma);
    // A soma group and a merge stay inside their tree: one tree per root line.
    CHECK(field(r.out, "trees:") == e.roots);
    CHECK(field(r.out, "cycles:") == 0);
    CHECK(field(r.out, "segments:") == field(r.out, "samples:") - e.roots);
  }
}

TEST_CASE("info: every shared vessel file in a supported format", "[cli][info]")
{
  const std::string v = shared_data + "/vessels";
  const auto files = files_in(v, {".vtp", ".vtk", ".gxl.xml", ".csv", ".node", ".edge"});
  if(files.empty())
  {
    WARN("shared data folder " << v << " absent: skipped");
    return;
  }
  // Expected counts from SOURCES.md (computed there by other tools), -1: not stated.
  struct Expect { long samples, segments, trees, cycles, branches; };
  const std::map<std::string, Expect> expected = {
    {"chaste_top_of_tree.node", {31, 30, 1, 0, -1}},
    {"chaste_top_of_tree.edge", {31, 30, 1, 0, -1}},
    {"dbihar_721A_Centreline.vtk", {357, 356, 1, 0, 3}},
    {"dbihar_fullSynthetic1.vtk", {3601, 3600, 1, 0, 11}},
    {"microvesselchaste_tapmeier_network.vtp", {-1, -1, 5, 4, -1}},
    {"opencco_fig6_tree_3D.gxl.xml", {1990, 1989, 1, 0, -1}},
    {"opencco_fig6_vascusynth_tree_structure.gxl.xml", {400, 399, 1, 0, -1}},
    {"simpyint_centerlines.vtp", {2325, 2324, 1, 0, 9}},  // 4 junctions + 6 ends = 10 nodes
    {"vesselvio_vesselgraph_vertices.csv", {3197, 3249, 1, 53, -1}},
    {"vesselvio_vesselgraph_edges.csv", {3197, 3249, 1, 53, -1}},
    {"vmtk_aorta-centerline.vtp", {346, 345, 1, 0, 3}},
    {"vmtk_aorta-centerline-branches.vtp", {350, 349, 1, 0, 3}},
  };
  test_utilities::Temp_dir dir;
  for(const auto& f : files)
  {
    const std::string name = fs::path(f).filename().string();
    if(name == "dbihar_SyntheticBifurcation_2.vtk") continue;  // below
    const Result r = run({"info", f}, dir);
    check_info_consistency(r, f);
    INFO(f << "\n" << r.out);
    const auto it = expected.find(name);
    if(it == expected.end())
    {
      WARN("no expected counts for " << name);
      continue;
    }
    const Expect& e = it->second;
    if(e.samples >= 0) CHECK(field(r.out, "samples:") == e.samples);
    if(e.segments >= 0) CHECK(field(r.out, "segments:") == e.segments);
    CHECK(field(r.out, "trees:") == e.trees);
    CHECK(field(r.out, "cycles:") == e.cycles);
    if(e.branches >= 0) CHECK(field(r.out, "branches:") == e.branches);
    if(name == "microvesselchaste_tapmeier_network.vtp")
    {
      // 806 points after merging coincident polyline ends; a few near-coincident ones merge too.
      CHECK(field(r.out, "samples:") <= 806);
      CHECK(field(r.out, "samples:") >= 796);
    }
  }
  CHECK(files.size() >= 13);
}

TEST_CASE("info: a VTK file whose only point array is 'scalars' reads it as the radius", "[cli][info]")
{
  const std::string f = shared_data + "/vessels/dbihar_SyntheticBifurcation_2.vtk";
  if(!fs::exists(f))
  {
    WARN(f << " absent: skipped");
    return;
  }
  test_utilities::Temp_dir dir;
  // Its only point array is used as the radius, with a warning that names it.
  const Result plain = run({"info", f}, dir);
  INFO(plain.all());
  CHECK(plain.code == 0);
  CHECK(plain.out.find("'scalars'") != std::string::npos);
  CHECK(field(plain.out, "samples:") == 601);

  const Result good = run({"info", f, "--radius-array", "scalars"}, dir);
  check_info_consistency(good, f);
  INFO(good.out);
  CHECK(field(good.out, "samples:") == 601);  // SOURCES.md: 601 points, 3 lines, one bifurcation
  CHECK(field(good.out, "branches:") == 3);
  CHECK(field(good.out, "trees:") == 1);
  CHECK(field(good.out, "cycles:") == 0);

  const Result missing = run({"info", f, "--radius-array", "no_such_array"}, dir);
  INFO(missing.all());
  CHECK(missing.code == 2);
  CHECK(missing.err.find("no_such_array") != std::string::npos);
}

TEST_CASE("info: small files written here, exact counts", "[cli][info]")
{
  test_utilities::Temp_dir dir;
  spit(dir / "ok.vtp", small_vtp);
  const Result r = run({"info", dir / "ok.vtp"}, dir);
  check_info_consistency(r, "ok.vtp");
  CHECK(field(r.out, "samples:") == 3);
  CHECK(field(r.out, "segments:") == 2);
  CHECK(field(r.out, "branches:") == 1);
  CHECK(field(r.out, "trees:") == 1);

  // A 3-point soma collapses into one sample; the neurite keeps its 3 samples.
  spit(dir / "soma.swc", "# three-point soma\n1 1 0 0 0 2 -1\n2 1 0 -2 0 2 1\n3 1 0 2 0 2 1\n"
                         "4 3 2 0 0 0.5 1\n5 3 4 0 0 0.5 4\n6 3 6 0 0 0.5 5\n");
  const Result s = run({"info", dir / "soma.swc"}, dir);
  check_info_consistency(s, "soma.swc");
  CHECK(field(s.out, "samples:") == 4);
  CHECK(field(s.out, "branches:") == 1);
  CHECK(field(s.out, "nodes:") == 2);

  // Neurolucida ASC: a contour soma (one sample) and a dendrite that bifurcates.
  spit(dir / "n.asc", "(\"CellBody\" (1 0 0 1) (0 1 0 1) (-1 0 0 1))\n"
                      "( (Dendrite) (0 3 0 1) (0 6 0 1) ( (1 7 0 1) | (-1 7 0 1) ) )\n");
  const Result a = run({"info", dir / "n.asc"}, dir);
  check_info_consistency(a, "n.asc");
  CHECK(a.out.find("(asc)") != std::string::npos);
  CHECK(field(a.out, "samples:") == 5);
  CHECK(field(a.out, "branches:") == 3);
  CHECK(field(a.out, "trees:") == 1);

  // Pajek: a triangle of vessels, one cycle, read and reported (not refused).
  spit(dir / "g.net", "*Vertices 3\n1 \"a\" pos \"[0 0 0]\" r 1\n2 \"b\" pos \"[10 0 0]\" r 1\n"
                      "3 \"c\" pos \"[5 8 0]\" r 1\n*Edges\n1 2\n2 3\n3 1\n");
  const Result p = run({"info", dir / "g.net"}, dir);
  check_info_consistency(p, "g.net");
  CHECK(p.out.find("(pajek)") != std::string::npos);
  CHECK(field(p.out, "samples:") == 3);
  CHECK(field(p.out, "cycles:") == 1);
}

// =============================================================================================
// 2. bad input

TEST_CASE("bad input: info and mesh exit 2, name the file and line, write nothing", "[cli][bad]")
{
  test_utilities::Temp_dir dir;
  struct Bad { std::string name, text, located; };
  const std::string ok1 = "1 1 0 0 0 1 -1\n", ok2 = "2 3 0 0 1 1 1\n";
  const std::vector<Bad> cases = {
    {"nonnumeric.swc", ok1 + ok2 + "3 3 0 abc 2 1 2\n", ":3:"},
    {"missing.swc", ok1 + ok2 + "3 3 0 0 2 1\n", ":3:"},
    {"negative.swc", ok1 + ok2 + "3 3 0 0 2 -1 2\n", ":3:"},
    {"parent.swc", ok1 + ok2 + "3 3 0 0 2 1 7\n", ":3:"},
    {"cycle.swc", ok1 + "# a cycle 2 -> 4 -> 3 -> 2\n" + "2 3 0 0 1 1 4\n3 3 0 0 2 1 2\n4 3 0 0 3 1 3\n", ":3:"},
    {"nan.swc", ok1 + ok2 + "3 3 0 nan 2 1 2\n", ":3:"},
    {"inf.swc", ok1 + ok2 + "3 3 0 0 2 inf 2\n", ":3:"},
    {"duplicate.swc", ok1 + ok2 + "2 3 0 0 2 1 1\n", ":3:"},
    {"empty.swc", "", ""},
    {"comments_only.swc", "# nothing\n\n# here\n", ""},
    {"truncated.vtp", small_vtp.substr(0, small_vtp.size() / 2), ""},
    {"garbage.vtk", "not a vtk file at all\n", ""},
    {"unknown.xyz", ok1 + ok2, ""},
    {"no_extension", ok1 + ok2, ""},
    {"three_numbers.asc", "( (Axon)\n(0 0 1) )\n", ":2:1:"},
    {"unclosed.asc", "( (Axon)\n(0 0 0 1)\n", ":1:1:"},
    {"radius.net", "*Vertices 1\n1 0 0 0 r x\n", ":2:"},
  };
  for(const auto& c : cases)
  {
    const std::string in = dir / c.name;
    spit(in, c.text);
    const Result i = run({"info", in}, dir);
    INFO(c.name << "\ninfo stdout:\n" << i.out << "info stderr:\n" << i.err);
    CHECK(i.code == 2);
    CHECK(i.code < 128);
    CHECK(i.err.find(in + (c.located.empty() ? std::string(":") : c.located)) != std::string::npos);
    CHECK(i.err.find("internal error") == std::string::npos);

    const std::string out = dir / (c.name + ".off");
    const Result m = run({"mesh", in, "-o", out, "--report", dir / (c.name + ".json")}, dir);
    INFO("mesh stdout:\n" << m.out << "mesh stderr:\n" << m.err);
    CHECK(m.code == 2);
    CHECK(m.err.find(in + (c.located.empty() ? std::string(":") : c.located)) != std::string::npos);
    CHECK_FALSE(fs::exists(out));
    CHECK_FALSE(fs::exists(dir / (c.name + ".json")));
    CHECK_FALSE(has_tmp_file(dir));
  }
  // The reasons, for a few: the named field, the value.
  CHECK(run({"info", dir / "nonnumeric.swc"}, dir).err.find("'y'") != std::string::npos);
  CHECK(run({"info", dir / "negative.swc"}, dir).err.find("negative radius") != std::string::npos);
  CHECK(run({"info", dir / "unknown.xyz"}, dir).err.find("unknown file extension") != std::string::npos);
  // --repair-negative-radii turns the refusal into a warning.
  const Result repaired = run({"info", dir / "negative.swc", "--repair-negative-radii"}, dir);
  INFO(repaired.all());
  CHECK(repaired.code == 0);
  CHECK(field(repaired.out, "samples:") == 3);
  CHECK(repaired.out.find("negative radius") != std::string::npos);
  // A missing input file is bad input too.
  const Result absent = run({"info", dir / "does_not_exist.swc"}, dir);
  CHECK(absent.code == 2);
  CHECK(absent.err.find(dir / "does_not_exist.swc") != std::string::npos);
}

// =============================================================================================
// 3. mesh on the shipped sample

TEST_CASE("mesh: --straight-tolerance 0.02 leaves out the rings of ds1's straight stretches", "[cli][mesh]")
{
  REQUIRE(fs::exists(ds1));
  test_utilities::Temp_dir dir;
  static const std::regex counts("simplex mesh: ([0-9]+) vertices");
  std::smatch m;
  // The straight-stretch rule at 0.02 leaves 14 of the 20 rings ds1 gets without it (its branches
  // are straight): 516 simplex vertices; by default, one ring per kept cross-section: 624.
  const Result compact = run({"mesh", ds1, "-o", dir / "a.off", "--iterations", "0", "--straight-tolerance", "0.02"}, dir);
  INFO(compact.all());
  REQUIRE(compact.code == 0);
  REQUIRE(std::regex_search(compact.out, m, counts));
  CHECK(std::stoul(m[1]) == 516);
  const Result every = run({"mesh", ds1, "-o", dir / "b.off", "--iterations", "0"}, dir);
  INFO(every.all());
  REQUIRE(every.code == 0);
  REQUIRE(std::regex_search(every.out, m, counts));
  CHECK(std::stoul(m[1]) == 624);
  const Result bad = run({"mesh", ds1, "-o", dir / "c.off", "--straight-tolerance", "straight"}, dir);
  CHECK(bad.code == 1);
  CHECK(bad.err.find("straight") != std::string::npos);
}

TEST_CASE("mesh: ds1_artificial.swc in every format, read back with CGAL", "[cli][mesh]")
{
  REQUIRE(fs::exists(ds1));
  test_utilities::Temp_dir dir;
  // Counts printed by the CLI: "simplex mesh: V vertices, E edges, F faces; triangulation: T triangles".
  const Result r = run({"mesh", ds1, "-o", dir / "ds1.off", "--report", dir / "ds1.json"}, dir);
  INFO(r.all());
  REQUIRE(r.code == 0);
  CHECK(r.out.find("success:") != std::string::npos);
  CHECK(r.out.find("wrote " + dir / "ds1.off") != std::string::npos);
  static const std::regex counts("simplex mesh: ([0-9]+) vertices, ([0-9]+) edges, ([0-9]+) faces; "
                                 "triangulation: ([0-9]+) triangles");
  std::smatch m;
  REQUIRE(std::regex_search(r.out, m, counts));
  const std::size_t V = std::stoul(m[1]), E = std::stoul(m[2]), F = std::stoul(m[3]), T = std::stoul(m[4]);
  CHECK(2 * E == 3 * V);       // simplex mesh: every vertex has 3 neighbours
  CHECK(V - E + F == 2);       // ds1 is one tree: a sphere
  CHECK(T == 2 * V - 4);       // its dual-free triangulation keeps the V vertices of a sphere

  // The default output: the validated triangles (2V - 4 of them: no vertex added), which leave
  // nothing for another tool to triangulate.
  Mesh mesh;
  const Mesh_check off = read_indexed(dir / "ds1.off", mesh);
  REQUIRE(off.read);
  CHECK(off.valid);
  CHECK(off.closed);
  CHECK(off.manifold);
  CHECK(CGAL::is_triangle_mesh(mesh));
  CHECK(off.vertices == V);
  CHECK(off.faces == T);
  CHECK(r.out.find("wrote " + dir / "ds1.off" + " (" + std::to_string(T) + " triangles)") != std::string::npos);
  check_foreign_triangulation(dir / "ds1.off");

  // --simplex-polygons: the simplex mesh itself, every vertex of degree 3.
  const Result rp = run({"mesh", ds1, "-o", dir / "ds1_poly.off", "--simplex-polygons"}, dir);
  INFO(rp.all());
  REQUIRE(rp.code == 0);
  CHECK(rp.out.find(" (" + std::to_string(F) + " simplex polygons)") != std::string::npos);
  Mesh poly;
  const Mesh_check poff = read_indexed(dir / "ds1_poly.off", poly);
  REQUIRE(poff.read);
  CHECK(poff.valid);
  CHECK(poff.closed);
  CHECK(poff.manifold);
  CHECK(poff.vertices == V);
  CHECK(poff.faces == F);
  CHECK(poff.min_degree == 3);
  CHECK(poff.max_degree == 3);

  // The report.
  const std::string json = test_utilities::read_file(dir / "ds1.json");
  INFO(json);
  CHECK(json.find("\"status\": \"success\"") != std::string::npos);
  CHECK(json.find("\"valid\": true") != std::string::npos);
  const std::size_t t = json.find("\"timings_ms\": {");
  REQUIRE(t != std::string::npos);
  const std::string timings = json.substr(t, json.find('}', t) - t);
  for(const char* key : {"read", "thinning", "initial_mesh", "refinement", "validation", "write", "total"})
  {
    INFO("timing key " << key);
    const std::string k = std::string("\"") + key + "\": ";
    const std::size_t p = timings.find(k);
    CHECK(p != std::string::npos);
    if(p != std::string::npos) CHECK(std::strtod(timings.c_str() + p + k.size(), nullptr) >= 0);
  }
  CHECK(compact_json(json).find("\"simplex_mesh\":{\"vertices\":" + std::to_string(V) + ",") != std::string::npos);
  CHECK(json.find("\"faces\": " + std::to_string(T)) != std::string::npos);
  // Balanced braces, ends with the closing brace: a complete JSON object.
  CHECK(std::count(json.begin(), json.end(), '{') == std::count(json.begin(), json.end(), '}'));
  CHECK(json.find_last_not_of(" \n") == json.rfind('}'));

  // --triangulate, deprecated, is accepted and changes nothing: the same file byte for byte.
  const Result rt = run({"mesh", ds1, "-o", dir / "ds1_tri.off", "--triangulate", "--quiet"}, dir);
  INFO(rt.all());
  REQUIRE(rt.code == 0);
  CHECK(rt.out.empty());  // --quiet
  const std::string default_off = test_utilities::read_file(dir / "ds1.off");
  CHECK(default_off.find("validated triangle mesh") != std::string::npos);  // the comment says which mesh
  CHECK(test_utilities::read_file(dir / "ds1_tri.off") == default_off);

  // STL: triangles always.
  const Result rs = run({"mesh", ds1, "-o", dir / "ds1.stl"}, dir);
  INFO(rs.all());
  REQUIRE(rs.code == 0);
  Mesh stl;
  const Mesh_check s = read_stl(dir / "ds1.stl", stl);
  REQUIRE(s.read);
  CHECK(s.valid);
  CHECK(s.closed);
  CHECK(s.manifold);
  CHECK(s.faces == T);
  CHECK(s.vertices == V);
  // The same STL through CGAL's one-call reader (it repairs the soup itself).
  Mesh stl2;
  REQUIRE(CGAL::IO::read_polygon_mesh(dir / "ds1.stl", stl2, CGAL::parameters::verbose(false)));
  CHECK(CGAL::is_closed(stl2));
  CHECK(num_faces(stl2) == T);
  // ASCII STL too.
  REQUIRE(run({"mesh", ds1, "-o", dir / "ds1_ascii.stl", "--ascii"}, dir).code == 0);
  CHECK(test_utilities::read_file(dir / "ds1_ascii.stl").rfind("solid", 0) == 0);
  Mesh stl3;
  const Mesh_check s3 = read_stl(dir / "ds1_ascii.stl", stl3);
  CHECK(s3.closed);
  CHECK(s3.faces == T);

  // PLY and OBJ: the triangles, readable by CGAL, and their labels (face properties, groups).
  for(const char* ext : {"ply", "obj"})
  {
    const std::string out = dir / (std::string("ds1.") + ext);
    const Result rf = run({"mesh", ds1, "-o", out}, dir);
    INFO(ext << "\n" << rf.all());
    REQUIRE(rf.code == 0);
    Mesh pm;
    const Mesh_check c = read_indexed(out, pm);
    REQUIRE(c.read);
    CHECK(c.valid);
    CHECK(c.closed);
    CHECK(CGAL::is_triangle_mesh(pm));
    CHECK(c.vertices == V);
    CHECK(c.faces == T);
    check_foreign_triangulation(out);
  }
  CHECK(ply_face_kinds(dir / "ds1.ply", T) == std::set<int>{0, 1, 2, 3});
  CHECK(obj_group_kinds(dir / "ds1.obj") == std::set<std::string>{"branch", "junction", "root_cap", "leaf_cap"});
  // The polygons keep their labels too.
  REQUIRE(run({"mesh", ds1, "-o", dir / "ds1_poly.ply", "--simplex-polygons"}, dir).code == 0);
  CHECK(ply_face_kinds(dir / "ds1_poly.ply", F) == std::set<int>{0, 1, 2, 3});
  REQUIRE(run({"mesh", ds1, "-o", dir / "ds1_poly.obj", "--simplex-polygons", "--quiet"}, dir).code == 0);
  CHECK(obj_group_kinds(dir / "ds1_poly.obj") == std::set<std::string>{"branch", "junction", "root_cap", "leaf_cap"});

  // VTP (CGAL's VTP reader needs VTK): parse the XML and compare the counts, cell labels included.
  for(const bool polygons : {false, true})
  {
    const std::string out = dir / (polygons ? "ds1_poly.vtp" : "ds1.vtp");
    std::vector<std::string> args{"mesh", ds1, "-o", out};
    if(polygons) args.push_back("--simplex-polygons");
    const Result rv = run(args, dir);
    INFO(rv.all());
    REQUIRE(rv.code == 0);
    pugi::xml_document doc;
    REQUIRE(doc.load_file(out.c_str()));
    const pugi::xml_node piece = doc.child("VTKFile").child("PolyData").child("Piece");
    REQUIRE(piece);
    CHECK(piece.attribute("NumberOfPoints").as_ullong() == V);
    CHECK(piece.attribute("NumberOfPolys").as_ullong() == (polygons ? F : T));
    std::set<std::string> arrays;
    for(const pugi::xml_node a : piece.child("CellData").children("DataArray")) arrays.insert(a.attribute("Name").value());
    CHECK(arrays == std::set<std::string>{"link", "node", "kind"});
  }

  // STL holds triangles only: asking it for polygons is a usage error, before any meshing.
  const Result bad = run({"mesh", ds1, "-o", dir / "poly.stl", "--simplex-polygons"}, dir);
  INFO(bad.all());
  CHECK(bad.code == 1);
  CHECK(bad.err.find("STL") != std::string::npos);
  CHECK_FALSE(fs::exists(dir / "poly.stl"));

  CHECK_FALSE(has_tmp_file(dir));
}

TEST_CASE("mesh: refinement iterations still give a closed simplex mesh", "[cli][mesh]")
{
  test_utilities::Temp_dir dir;
  const Result r = run({"mesh", ds1, "-o", dir / "ds1.off", "--iterations", "5", "--no-accuracy",
                        "--simplex-polygons", "--report", dir / "r.json"}, dir);
  INFO(r.all());
  REQUIRE(r.code == 0);
  Mesh mesh;
  const Mesh_check c = read_indexed(dir / "ds1.off", mesh);
  CHECK(c.closed);
  CHECK(c.valid);
  CHECK(c.min_degree == 3);
  CHECK(c.max_degree == 3);
  CHECK(r.out.find("refinement: 5 iterations") != std::string::npos);
  CHECK(r.out.find("min angle") != std::string::npos);
  const std::string json = test_utilities::read_file(dir / "r.json");
  CHECK(json.find("\"refinement\": null") == std::string::npos);  // refinement ran and is reported
  CHECK(json.find("\"accuracy\": null") != std::string::npos);    // --no-accuracy
}

TEST_CASE("mesh: --repair-rounds 0 turns the validity repair off", "[cli][mesh][repair]")
{
  // A thin tube turning by about 147 degrees where its radius halves: its tubes do not overlap, but
  // the strips around the corner intersect unless the repair removes the cross-sections there.
  test_utilities::Temp_dir dir;
  spit(dir / "corner.swc", "# sharp corner\n1 3 0 0 0 0.275 -1\n2 3 2 0 0 0.275 1\n3 3 4 0 0 0.275 2\n"
                           "4 3 5.8 0 0 0.14 3\n5 3 3.9542 1.199 0 0.275 4\n6 3 1.9542 2.199 0 0.275 5\n");
  const Result off = run({"mesh", dir / "corner.swc", "-o", dir / "plain.off", "--repair-rounds", "0",
                          "--no-accuracy", "--report", dir / "plain.json"}, dir);
  INFO(off.all());
  CHECK(off.code == 3);
  CHECK(off.all().find("validation_failed") != std::string::npos);
  CHECK_FALSE(fs::exists(dir / "plain.off"));
  CHECK(compact_json(test_utilities::read_file(dir / "plain.json")).find("\"repair\":{\"rounds\":0,\"removed_samples\":0,") != std::string::npos);
  // With the repair the corner, narrowed to the floor without becoming valid, is made a junction
  // of its two legs (manual, section 5): a valid surface that keeps every sample.
  const Result on = run({"mesh", dir / "corner.swc", "-o", dir / "repaired.off", "--no-accuracy",
                         "--simplex-polygons", "--report", dir / "repaired.json"}, dir);
  INFO(on.all());
  CHECK(on.code == 0);
  CHECK(on.all().find("success") != std::string::npos);
  const std::string repaired = compact_json(test_utilities::read_file(dir / "repaired.json"));
  CHECK(repaired.find("\"removed_samples\":0,") != std::string::npos);
  CHECK(repaired.find("\"split_corners\":1,") != std::string::npos);
  Mesh mesh;
  const Mesh_check c = read_indexed(dir / "repaired.off", mesh);
  CHECK(c.closed);
  CHECK(c.min_degree == 3);
  CHECK(c.max_degree == 3);
  CHECK(run({"mesh", dir / "corner.swc", "-o", dir / "x.off", "--repair-rounds", "many"}, dir).code == 1);
}

TEST_CASE("mesh: --no-fine-retry and a named --resolution keep furcation case 18's misses_input", "[cli][mesh][fine_retry]")
{
  // At the compact resolution 8 input centres of case 18 lie outside the output (manual, section
  // 13); by default the fine retry makes it valid (test_pipeline). --no-fine-retry, and the
  // compact resolution asked for by name, return the compact refusal: exit 3, nothing written,
  // and the report names no retry.
  test_utilities::Temp_dir dir;
  const std::string swc = source_dir + "/data/furcation_case18.swc";
  for(const std::vector<std::string>& how : {std::vector<std::string>{"--no-fine-retry"},
                                             std::vector<std::string>{"--resolution", "compact"}})
  {
    std::vector<std::string> args = {"mesh", swc, "-o", dir / "out.off", "--no-accuracy", "--report", dir / "out.json"};
    args.insert(args.end(), how.begin(), how.end());
    const Result r = run(args, dir);
    INFO(how.front() << "\n" << r.all());
    CHECK(r.code == 3);
    CHECK(r.all().find("misses_input") != std::string::npos);
    CHECK_FALSE(fs::exists(dir / "out.off"));
    const std::string json = compact_json(test_utilities::read_file(dir / "out.json"));
    CHECK(json.find("\"status\":\"misses_input\"") != std::string::npos);
    CHECK(json.find("\"samples_missed\":8") != std::string::npos);
    CHECK(json.find("resolution_retry") == std::string::npos);
    CHECK(json.find("\"fine_retry\"") == std::string::npos);
  }
}

TEST_CASE("mesh: --fit surface (the default) is closer to the ideal surface than --fit vertices", "[cli][mesh]")
{
  test_utilities::Temp_dir dir;
  // The relative mean deviation of the refined mesh in one direction, from the JSON report.
  auto mean_of = [](const std::string& json, const std::string& direction) {
    std::size_t at = json.find("\"accuracy\": {");
    REQUIRE(at != std::string::npos);
    at = json.find("\"" + direction + "\"", at);
    REQUIRE(at != std::string::npos);
    at = json.find("\"mean\": ", at);
    REQUIRE(at != std::string::npos);
    return std::stod(json.substr(at + 8));
  };
  const Result fit = run({"mesh", ds1, "-o", dir / "fit.off", "--report", dir / "fit.json"}, dir);
  const Result pin = run({"mesh", ds1, "-o", dir / "pin.off", "--fit", "vertices", "--report", dir / "pin.json"}, dir);
  INFO(fit.all() << pin.all());
  REQUIRE(fit.code == 0);
  REQUIRE(pin.code == 0);
  const std::string a = test_utilities::read_file(dir / "fit.json"), b = test_utilities::read_file(dir / "pin.json");
  for(const std::string direction : {"mesh_to_ideal_rel", "ideal_to_mesh_rel"})
  {
    INFO(direction << ": surface fit " << mean_of(a, direction) << ", vertices " << mean_of(b, direction));
    CHECK(mean_of(a, direction) < 0.95 * mean_of(b, direction));
  }
  CHECK(run({"mesh", ds1, "-o", dir / "x.off", "--fit", "both"}, dir).code == 1);
  CHECK_FALSE(fs::exists(dir / "x.off"));
}

TEST_CASE("mesh: --creases snap (the default) is closer than --creases off and reports its crease vertices", "[cli][mesh]")
{
  test_utilities::Temp_dir dir;
  auto number_after = [](const std::string& json, const std::string& key) { return std::stod(json_after(json, key)); };
  // ds1's stage-1 mesh: the crease vertices act on its junctions before any refinement.
  const Result snap = run({"mesh", ds1, "-o", dir / "snap.off", "--iterations", "0", "--report", dir / "snap.json"}, dir);
  const Result off = run({"mesh", ds1, "-o", dir / "off.off", "--iterations", "0", "--creases", "off",
                          "--report", dir / "off.json"}, dir);
  INFO(snap.all() << off.all());
  REQUIRE(snap.code == 0);
  REQUIRE(off.code == 0);
  const std::string a = test_utilities::read_file(dir / "snap.json"), b = test_utilities::read_file(dir / "off.json");
  CHECK(number_after(a, "crease_vertices") > 0);
  CHECK(number_after(b, "crease_vertices") == 0);
  const std::size_t acc_a = a.find("\"accuracy\": {"), acc_b = b.find("\"accuracy\": {");
  REQUIRE(acc_a != std::string::npos);
  REQUIRE(acc_b != std::string::npos);
  CHECK(number_after(a.substr(acc_a), "mean") < number_after(b.substr(acc_b), "mean"));
  CHECK(run({"mesh", ds1, "-o", dir / "x.off", "--creases", "maybe"}, dir).code == 1);
  CHECK_FALSE(fs::exists(dir / "x.off"));
}

TEST_CASE("mesh: --diagonals near (the default) is closer than --diagonals shape at the same smallest angle", "[cli][mesh]")
{
  test_utilities::Temp_dir dir;
  const auto& after = json_after;
  const Result near = run({"mesh", ds1, "-o", dir / "near.off", "--report", dir / "near.json"}, dir);
  const Result shape = run({"mesh", ds1, "-o", dir / "shape.off", "--diagonals", "shape", "--report", dir / "shape.json"}, dir);
  INFO(near.all() << shape.all());
  REQUIRE(near.code == 0);
  REQUIRE(shape.code == 0);
  const std::string a = test_utilities::read_file(dir / "near.json"), b = test_utilities::read_file(dir / "shape.json");
  CHECK(after(a, "diagonals").rfind("\"near_surface\"", 0) == 0);
  CHECK(after(b, "diagonals").rfind("\"shape\"", 0) == 0);
  const std::string acc_a = after(a, "accuracy"), acc_b = after(b, "accuracy");
  CHECK(std::stod(after(acc_a, "mean")) < 0.8 * std::stod(after(acc_b, "mean")));
  // The near-surface triangles are never thinner than the shape-only minimum of the same mesh;
  // here both runs start from the same stage-1 mesh and keep stage 1's thinnest triangle.
  CHECK(std::stod(after(a, "min_triangle_angle_deg")) >= std::stod(after(a, "initial_min_triangle_angle_deg")) - 1e-9);
  CHECK(run({"mesh", ds1, "-o", dir / "x.off", "--diagonals", "fan"}, dir).code == 1);
  CHECK_FALSE(fs::exists(dir / "x.off"));
}

// =============================================================================================
// 4. no partial or clobbered output

TEST_CASE("mesh: a failure leaves a pre-existing output byte-identical", "[cli][atomic]")
{
  test_utilities::Temp_dir dir;
  const std::string precious = "precious user data\n\x01\x02 not a mesh\n";
  spit(dir / "bad.swc", "1 2 0 0 0 1 -1\n2 2 0 0 x 1 1\n");
  spit(dir / "cross.swc", crossing_swc);
  for(const char* ext : {"off", "stl", "ply", "obj", "vtp"})
  {
    const std::string out = dir / (std::string("user.") + ext);
    spit(out, precious);
    const Result bad = run({"mesh", dir / "bad.swc", "-o", out}, dir);
    INFO(ext << "\n" << bad.all());
    CHECK(bad.code == 2);
    CHECK(test_utilities::read_file(out) == precious);

    const Result invalid = run({"mesh", dir / "cross.swc", "-o", out, "--report", dir / "cross.json", "--no-union"}, dir);
    INFO(invalid.all());
    CHECK(invalid.code == 3);
    CHECK(invalid.err.find("nothing written") != std::string::npos);
    CHECK(test_utilities::read_file(out) == precious);
    // The report of a failed run is written and says why.
    const std::string json = test_utilities::read_file(dir / "cross.json");
    CHECK(json.find("\"valid\": false") != std::string::npos);
    CHECK(json.find("\"status\": \"success\"") == std::string::npos);
    CHECK_FALSE(has_tmp_file(dir));
  }
  // --keep-invalid writes the invalid mesh but still exits 3.
  const Result kept = run({"mesh", dir / "cross.swc", "-o", dir / "user.off", "--keep-invalid", "--no-union"}, dir);
  INFO(kept.all());
  CHECK(kept.code == 3);
  CHECK(kept.err.find("INVALID, kept by --keep-invalid") != std::string::npos);
  Mesh m;
  const Mesh_check c = read_indexed(dir / "user.off", m);
  CHECK(c.read);
  CHECK(c.faces > 0);
  CHECK(CGAL::is_triangle_mesh(m));
  // ... and so does it with --simplex-polygons: the polygons, every vertex of degree 3.
  // The union is valid as triangles only: its simplex polygons (before the union) are not written...
  spit(dir / "user.ply", precious);
  const Result union_polygons = run({"mesh", dir / "cross.swc", "-o", dir / "user.ply", "--simplex-polygons"}, dir);
  INFO(union_polygons.all());
  CHECK(union_polygons.code == 3);
  CHECK(union_polygons.err.find("nothing written: the input's tubes overlap") != std::string::npos);
  CHECK(test_utilities::read_file(dir / "user.ply") == precious);
  // ... unless --keep-invalid asks for them.
  const Result kept_polygons = run({"mesh", dir / "cross.swc", "-o", dir / "user.ply", "--keep-invalid",
                                    "--simplex-polygons"}, dir);
  INFO(kept_polygons.all());
  CHECK(kept_polygons.code == 3);
  CHECK(kept_polygons.err.find("simplex polygons; INVALID, kept by --keep-invalid") != std::string::npos);
  const Mesh_check p = read_indexed(dir / "user.ply", m);
  CHECK(p.read);
  CHECK(p.closed);
  CHECK(p.min_degree == 3);
  CHECK(p.max_degree == 3);
  CHECK_FALSE(has_tmp_file(dir));
}

TEST_CASE("mesh: success replaces the file and leaves no temporary behind", "[cli][atomic]")
{
  test_utilities::Temp_dir dir;
  const std::string out = dir / "out.off";
  spit(out, "old content\n");
  const Result r = run({"mesh", ds1, "-o", out, "--report", dir / "out.json"}, dir);
  INFO(r.all());
  REQUIRE(r.code == 0);
  CHECK(test_utilities::read_file(out).rfind("OFF", 0) == 0);
  CHECK_FALSE(has_tmp_file(dir));
  const auto names = dir.listing();
  CHECK(names == std::vector<std::string>{"out.json", "out.off"});
}

TEST_CASE("mesh: an unwritable output exits 4 and leaves nothing", "[cli][atomic]")
{
  test_utilities::Temp_dir dir;
  const std::string out = dir / "no_such_dir/out.off";
  const Result r = run({"mesh", ds1, "-o", out}, dir);
  INFO(r.all());
  CHECK(r.code == 4);
  CHECK(r.err.find(out) != std::string::npos);
  CHECK_FALSE(fs::exists(out));
  const Result rep = run({"mesh", ds1, "-o", dir / "ok.off", "--report", dir / "no_such_dir/r.json"}, dir);
  INFO(rep.all());
  CHECK(rep.code == 4);
  CHECK(dir.listing() == std::vector<std::string>{"ok.off"});  // the mesh came first, then the report failed
  // An unknown output extension is a usage error, refused before the input is even read (the
  // input here does not exist: exit 1, not 2).
  const Result ext = run({"mesh", dir / "absent.swc", "-o", dir / "out.xyz"}, dir);
  INFO(ext.all());
  CHECK(ext.code == 1);
  CHECK(ext.err.find("'.xyz'") != std::string::npos);
  CHECK_FALSE(fs::exists(dir / "out.xyz"));
}

// =============================================================================================
// 5. mesh on real SWC data

namespace {

struct Mesh_row { std::string file; int code; std::string status; bool off_ok, stl_ok, no_mesh = false; };

std::string status_line(const Result& r)
{
  static const std::regex re("(^|\n)((success|invalid_input|construction_failed|crossing_branches|"
                             "validation_failed): [^\n]*)");
  std::smatch m;
  const std::string all = r.out + r.err;
  if(std::regex_search(all, m, re)) return m[2].str().substr(0, 110);
  const std::size_t nl = r.err.find('\n');
  return r.err.substr(0, std::min<std::size_t>(nl, 110));
}

// An independent reader (CGAL's) loads the OFF (the default output: triangles) as a closed manifold
// triangle mesh, free of self-intersections after PMP::triangulate_faces when the run succeeded
// (a kept invalid mesh of crossing branches does intersect), and the STL soup as a closed manifold
// that orients without splitting.
void read_back(const std::string& off, const std::string& stl, bool valid_run, Mesh_row& row)
{
  Mesh m, sm;
  const Mesh_check c = read_indexed(off, m);
  CHECK(c.read);
  CHECK(c.valid);
  CHECK(c.closed);
  CHECK(c.manifold);
  CHECK(CGAL::is_triangle_mesh(m));
  const Foreign_check f = check_foreign_triangulation(off, valid_run);
  row.off_ok = c.read && c.valid && c.closed && c.manifold && (valid_run ? f.ok() : f.closed && f.manifold);
  bool no_split = false;
  const Mesh_check s = read_stl(stl, sm, &no_split);
  CHECK(s.read);
  CHECK(s.valid);
  CHECK(s.closed);
  CHECK(s.manifold);
  CHECK(no_split);
  row.stl_ok = s.read && s.valid && s.closed && s.manifold && no_split;
}

void mesh_files(const std::vector<std::string>& files)
{
  test_utilities::Temp_dir dir;
  std::vector<Mesh_row> rows;
  const auto start = std::chrono::steady_clock::now();
  for(const auto& f : files)
  {
    const std::string name = fs::path(f).filename().string();
    const std::string off = dir / (name + ".off"), stl = dir / (name + ".stl");
    // Stages 0 + 1 (the initial mesh is what must be valid on every tree); refinement is tested elsewhere,
    // the union of overlapping tubes in test_union.
    const Result r = run({"mesh", f, "-o", off, "--no-accuracy", "--iterations", "0", "--no-union"}, dir);
    Mesh_row row{name, r.code, status_line(r), false, false};
    INFO(f << "\n" << r.all());
    // Success, or the honest refusal of an input whose tubes overlap in space, naming the branches.
    CHECK((r.code == 0 || (r.code == 3 && row.status.rfind("crossing_branches: branches of the input overlap", 0) == 0)));
    if(r.code == 0)
    {
      const Result rs = run({"mesh", f, "-o", stl, "--no-accuracy", "--iterations", "0", "--no-union", "--quiet"}, dir);
      INFO(rs.all());
      CHECK(rs.code == 0);
      read_back(off, stl, true, row);
    }
    else
    {
      CHECK_FALSE(fs::exists(off));
      // An overlapping input still has a closed manifold tube mesh, only not an intersection-free
      // one: --keep-invalid writes it (exit code still 3), and both formats read back closed.
      const Result k = run({"mesh", f, "-o", off, "--no-accuracy", "--iterations", "0", "--no-union", "--keep-invalid", "--quiet"}, dir);
      const Result ks = run({"mesh", f, "-o", stl, "--no-accuracy", "--iterations", "0", "--no-union", "--keep-invalid", "--quiet"}, dir);
      INFO(k.all() << ks.all());
      CHECK(k.code == 3);
      CHECK(ks.code == 3);
      // Two branches leaving a node in exactly the same direction stop the construction itself:
      // there is no mesh to keep, and the message says why.
      if(!fs::exists(off) && r.all().find("in the same direction") != std::string::npos)
      {
        row.no_mesh = true;
        CHECK_FALSE(fs::exists(stl));
        rows.push_back(row);
        continue;
      }
      read_back(off, stl, false, row);
    }
    fs::remove(off);
    fs::remove(stl);
    rows.push_back(row);
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::ostringstream table;
  std::size_t ok = 0;
  table << "mesh on " << rows.size() << " SWC files (" << std::fixed << std::setprecision(1) << seconds << " s)\n";
  for(const auto& row : rows)
  {
    if(row.code == 0) ++ok;
    // One short row per file (Catch wraps WARN text at 80 columns).
    std::string status = row.status.substr(0, row.status.find(':'));
    if(row.code == 0) status += row.off_ok && row.stl_ok ? " (off+stl read back ok)" : " (READ-BACK FAILED)";
    else if(row.no_mesh) status += " (no mesh: same direction)";
    else if(row.status.rfind("crossing_branches", 0) == 0)
      status += row.off_ok && row.stl_ok ? " (kept: off+stl closed)" : " (KEPT MESH NOT CLOSED)";
    else if(row.status.find("internal error:") != std::string::npos) status += ": internal error";
    else if(row.status.find("convex position") != std::string::npos) status += ": caps overlap";
    table << std::left << std::setw(46) << row.file.substr(0, 45) << row.code << " " << status << "\n";
  }
  std::size_t crossing = 0;
  for(const auto& row : rows) crossing += row.code == 3 && row.status.rfind("crossing_branches", 0) == 0;
  table << ok << " succeeded, " << crossing << " refused as crossing/overlapping branches, "
        << rows.size() - ok - crossing << " other failures";
  WARN(table.str());
  CHECK_FALSE(has_tmp_file(dir));
}

} // namespace

TEST_CASE("mesh: every shared SWC file is meshed validly or refused as overlapping", "[cli][mesh][real]")
{
  auto files = files_in(shared_data + "/swc", {".swc"});
  const auto vessels = files_in(shared_data + "/vessels", {".swc"});
  files.insert(files.end(), vessels.begin(), vessels.end());
  if(files.empty())
  {
    WARN("shared data folder " << shared_data << " absent: skipped");
    return;
  }
  mesh_files(files);
}

// =============================================================================================
// 6. the independent check of issue 14: what another tool gets from the written files

namespace {

/// The triangle count of a JSON report (counts.triangulation.faces).
std::size_t reported_triangles(const std::string& json)
{
  return std::stoul(json_after(json_after(compact_json(json), "triangulation"), "faces"));
}

/// A thin neurite (radius 0.5) from a soma-sized root (3) to a fat end (13): after refinement, some
/// simplex polygons at the fat end are so far from planar that PMP::triangulate_faces gives up on
/// them (as on neurom_fat_end.swc, morphio_simple-windows-eol.swc and 3 other shared files).
const std::string fat_end_swc = "# thin neurite with a fat end\n1 3 0 0 0 3 -1\n2 3 0 0 2 0.5 1\n3 3 0 0 3 0.5 2\n"
                                "4 3 0 0 4 0.5 3\n5 3 0 0 5 0.5 4\n6 3 0 0 6 0.5 5\n7 3 0 0 7 0.5 6\n"
                                "8 3 0 0 8 0.5 7\n9 3 0 0 9 13 8\n";

/// The acceptance's independent check on fixtures of the furcation suite, each written as SWC and
/// meshed by the CLI with default settings (refinement included; --no-accuracy only skips a
/// measurement): the file read back is a closed, manifold triangle mesh free of self-intersections,
/// with the report's triangle count.
void check_fixtures_independently(const std::vector<std::string>& names)
{
  test_utilities::Temp_dir dir;
  for(const std::string& name : names)
  {
    const std::string swc = dir.write(name + ".swc", fixture_swc(fixtures::make<K>(name)));
    const std::string off = dir / (name + ".off"), json = dir / (name + ".json");
    const Result r = run({"mesh", swc, "-o", off, "--no-accuracy", "--quiet", "--report", json}, dir);
    INFO(name << "\n" << r.all());
    REQUIRE(r.code == 0);
    const Foreign_check c = check_foreign_triangulation(off);
    CHECK(c.faces == reported_triangles(test_utilities::read_file(json)));
    fs::remove(off);
  }
}

// The suite's many-fold junctions and the soma with ten neurites (about 6 s of refinement alone).
const std::vector<std::string> heavy_fixtures = {"fan8_coplanar", "furcation8", "furcation12", "furcation16", "soma10"};

} // namespace

// The suite in two test cases of about 6 s each (one would exceed the 10 s a test case may take).
TEST_CASE("mesh: the furcation suite's default output passes the independent check (up to 6 branches)",
          "[cli][mesh][independent]")
{
  std::vector<std::string> names;
  for(const std::string& name : fixtures::names())
    if(std::find(heavy_fixtures.begin(), heavy_fixtures.end(), name) == heavy_fixtures.end()) names.push_back(name);
  REQUIRE(names.size() + heavy_fixtures.size() == fixtures::names().size());
  check_fixtures_independently(names);
}

TEST_CASE("mesh: the furcation suite's default output passes the independent check (many-fold junctions)",
          "[cli][mesh][independent]")
{
  check_fixtures_independently(heavy_fixtures);
}

TEST_CASE("mesh: small shared files, default settings, pass the independent check", "[cli][mesh][real][independent]")
{
  // The files under 2 kB of the shared SWC folder (11 small neurons, well under 1 s each); the
  // whole folder is checked at stage 1 by "every shared SWC file is meshed validly".
  std::vector<std::string> files;
  for(const std::string& f : files_in(shared_data + "/swc", {".swc"}))
    if(fs::file_size(f) < 2000) files.push_back(f);
  if(files.empty())
  {
    WARN("shared data folder " << shared_data << " absent: skipped");
    return;
  }
  test_utilities::Temp_dir dir;
  for(const std::string& f : files)
  {
    const std::string off = dir / (fs::path(f).filename().string() + ".off");
    const Result r = run({"mesh", f, "-o", off, "--no-accuracy", "--quiet"}, dir);
    INFO(f << "\n" << r.all());
    CHECK((r.code == 0 || (r.code == 3 && status_line(r).rfind("crossing_branches", 0) == 0)));
    if(r.code == 0) check_foreign_triangulation(off);
  }
}

TEST_CASE("mesh: why triangles are the default: a fat end whose polygons another tool cannot triangulate",
          "[cli][mesh][independent]")
{
  test_utilities::Temp_dir dir;
  const std::string swc = dir.write("fat_end.swc", fat_end_swc);
  // Our triangles: what validation checked, and CGAL agrees from the file.
  const Result r = run({"mesh", swc, "-o", dir / "fat_end.off", "--no-accuracy"}, dir);
  INFO(r.all());
  REQUIRE(r.code == 0);
  check_foreign_triangulation(dir / "fat_end.off");
  // The same run's simplex polygons: a valid 2-simplex mesh ...
  const Result rp = run({"mesh", swc, "-o", dir / "fat_end_poly.off", "--no-accuracy", "--simplex-polygons"}, dir);
  INFO(rp.all());
  REQUIRE(rp.code == 0);
  Mesh poly;
  const Mesh_check p = read_indexed(dir / "fat_end_poly.off", poly);
  CHECK(p.closed);
  CHECK(p.manifold);
  CHECK(p.min_degree == 3);
  CHECK(p.max_degree == 3);
  // ... whose triangulation by PMP::triangulate_faces is not a valid closed surface: it leaves
  // polygons it could not triangulate without crossings (CGAL 5.5; deterministic here).
  const Foreign_check f = triangulate_like_another_tool(dir / "fat_end_poly.off");
  INFO(f.faces << " polygons, " << f.triangles << " faces after PMP::triangulate_faces");
  CHECK(f.read);
  CHECK_FALSE(f.ok());
  CHECK_FALSE(f.triangulated);
}

// =============================================================================================
// 7. usage errors

TEST_CASE("usage: exit 1 with the usage text, --help exits 0", "[cli][usage]")
{
  test_utilities::Temp_dir dir;
  spit(dir / "a.swc", "1 2 0 0 0 1 -1\n2 2 0 0 5 1 1\n");
  const Result none = run({}, dir);
  CHECK(none.code == 1);
  CHECK(none.err.find("usage:") != std::string::npos);

  const Result unknown_option = run({"info", dir / "a.swc", "--bogus"}, dir);
  CHECK(unknown_option.code == 1);
  CHECK(unknown_option.err.find("--bogus") != std::string::npos);
  CHECK(unknown_option.err.find("usage:") != std::string::npos);

  const Result no_output = run({"mesh", dir / "a.swc"}, dir);
  CHECK(no_output.code == 1);
  CHECK(no_output.err.find("-o") != std::string::npos);
  CHECK(dir.listing() == std::vector<std::string>{"a.swc"});

  const Result no_input = run({"info"}, dir);
  CHECK(no_input.code == 1);
  const Result unknown_command = run({"frobnicate", dir / "a.swc"}, dir);
  CHECK(unknown_command.code == 1);
  CHECK(unknown_command.err.find("frobnicate") != std::string::npos);
  const Result missing_value = run({"mesh", dir / "a.swc", "-o"}, dir);
  CHECK(missing_value.code == 1);
  const Result bad_number = run({"mesh", dir / "a.swc", "-o", dir / "a.off", "--iterations", "many"}, dir);
  CHECK(bad_number.code == 1);
  CHECK(bad_number.err.find("many") != std::string::npos);
  // Counts must be whole and non-negative: -1 once meant 2^64 - 1 refinement iterations.
  for(const char* v : {"-1", "1.5", "1e30", "nan"})
  {
    const Result r = run({"mesh", dir / "a.swc", "-o", dir / "a.off", "--iterations", v}, dir);
    INFO("--iterations " << v << "\n" << r.all());
    CHECK(r.code == 1);
    CHECK(r.err.find("--iterations") != std::string::npos);
  }
  CHECK(run({"mesh", dir / "a.swc", "-o", dir / "a.off", "--rigidity", "-2"}, dir).code == 1);
  CHECK(run({"info", dir / "a.swc", "--types", "2,x"}, dir).code == 1);
  const Result two_inputs = run({"info", dir / "a.swc", dir / "a.swc"}, dir);
  CHECK(two_inputs.code == 1);
  CHECK_FALSE(fs::exists(dir / "a.off"));

  for(const char* h : {"--help", "-h", "help"})
  {
    const Result help = run({h}, dir);
    INFO(h);
    CHECK(help.code == 0);
    CHECK(help.out.find("usage:") != std::string::npos);
    CHECK(help.out.find("cgal_tubes mesh INPUT -o OUTPUT") != std::string::npos);
    CHECK(help.out.find("--simplex-polygons") != std::string::npos);
    CHECK(help.out.find("--triangulate            deprecated") != std::string::npos);
    CHECK(help.err.empty());
  }
  const Result version = run({"--version"}, dir);
  CHECK(version.code == 0);
  CHECK(version.out.rfind("cgal_tubes ", 0) == 0);
}
