// Copyright (c) 2026 CGAL_tubes developers.
// SPDX-License-Identifier: GPL-3.0-or-later

// Text-format centerline readers: SWC, VMV, node/edge CSV, Triangle .node/.edge, Neurolucida ASC,
// Pajek; and the HDF5 morphologies (whose files the tests write with the HDF5 library).

#include "morphology_writers.h"
#include "test_utilities.h"

#include <CGAL_tubes/IO/read_ASC.h>
#include <CGAL_tubes/IO/read_HDF5_morphology.h>
#include <CGAL_tubes/IO/read_Pajek.h>
#include <CGAL_tubes/IO/read_SWC.h>
#include <CGAL_tubes/IO/read_centerline.h>
#include <CGAL_tubes/IO/read_VMV.h>
#include <CGAL_tubes/IO/read_graph_CSV.h>
#include <CGAL_tubes/IO/read_node_edge.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Simple_cartesian.h>

#include <catch2/catch.hpp>

#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <numeric>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace {

using Epick = CGAL::Exact_predicates_inexact_constructions_kernel;
using SC = CGAL::Simple_cartesian<double>;
using CGAL_tubes::Centerline_input;
using CGAL_tubes::IO::Read_error;
using CGAL_tubes::IO::Read_options;
namespace fs = std::filesystem;

template <typename K = Epick>
Centerline_input<K> swc(const std::string& text, const Read_options& o = {})
{
  std::istringstream in(text);
  return CGAL_tubes::IO::read_SWC<K>(in, "mem.swc", o);
}

template <typename K = Epick>
Centerline_input<K> vmv(const std::string& text, const Read_options& o = {})
{
  std::istringstream in(text);
  return CGAL_tubes::IO::read_VMV<K>(in, "mem.vmv", o);
}

template <typename K = Epick>
Centerline_input<K> csv(const std::string& nodes, const std::string& edges, const Read_options& o = {})
{
  std::istringstream n(nodes), e(edges);
  return CGAL_tubes::IO::read_graph_CSV<K>(n, e, "v.csv", "e.csv", o);
}

template <typename K = Epick>
Centerline_input<K> node_edge(const std::string& nodes, const std::string& edges, const Read_options& o = {})
{
  std::istringstream n(nodes), e(edges);
  return CGAL_tubes::IO::read_node_edge<K>(n, e, "t.node", "t.edge", o);
}

/// Runs `f`, which must throw a Read_error for `file` at `line` whose text holds every word.
template <typename F>
void check_error(F&& f, const std::string& file, long line, const std::vector<std::string>& words)
{
  try
  {
    f();
    FAIL("no Read_error thrown (expected " << file << ":" << line << ")");
  }
  catch(const Read_error& e)
  {
    const std::string w = e.what();
    INFO("what(): " << w);
    CHECK(e.file() == file);
    CHECK(e.line() == line);
    const std::string prefix = line > 0 ? file + ":" + std::to_string(line) + ": " : file + ": ";
    CHECK(w.compare(0, prefix.size(), prefix) == 0);
    for(const std::string& k : words) CHECK(w.find(k) != std::string::npos);
  }
}

template <typename K>
std::size_t vertex_with_id(const CGAL_tubes::Centerline_graph<K>& g, long long id)
{
  for(std::size_t v = 0; v < num_vertices(g); ++v)
    if(g[v].id == id) return v;
  FAIL("no vertex with id " << id);
  return 0;
}

template <typename K>
bool adjacent(const CGAL_tubes::Centerline_graph<K>& g, std::size_t a, std::size_t b)
{
  return edge(a, b, g).second;
}

bool has_warning(const std::vector<std::string>& w, const std::string& word)
{
  return std::any_of(w.begin(), w.end(), [&](const std::string& s) { return s.find(word) != std::string::npos; });
}


} // namespace

// ------------------------------------------------------------------------------------------------
// SWC conventions
// ------------------------------------------------------------------------------------------------

TEMPLATE_TEST_CASE("SWC: layout conventions", "[read_SWC]", Epick, SC)
{
  // Tabs, several spaces, CRLF, blank lines, comments (whole-line and trailing), ids out of
  // order, parents after children, gaps in ids.
  const std::string text = "# header comment\r\n"
                           "\r\n"
                           "7\t3\t0 0 3   1.0   5  # trailing comment\r\n"
                           "   5 3 0 0 2 1.0 1\r\n"
                           "1 1 0 0 0 2.0 -1\r\n"
                           "\t\r\n"
                           "10 2 0 0 -2 0.5 1\r\n";
  const auto in = swc<TestType>(text);
  const auto& g = in.graph;
  REQUIRE(num_vertices(g) == 4);
  CHECK(num_edges(g) == 3);
  CHECK(in.format == "swc");
  CHECK(in.source == "mem.swc");
  const std::size_t s1 = vertex_with_id(g, 1), s5 = vertex_with_id(g, 5), s7 = vertex_with_id(g, 7),
                    s10 = vertex_with_id(g, 10);
  CHECK(adjacent(g, s7, s5));
  CHECK(adjacent(g, s5, s1));
  CHECK(adjacent(g, s10, s1));
  CHECK_FALSE(adjacent(g, s7, s1));
  CHECK(g[s1].type == 1);
  CHECK(g[s7].type == 3);
  CHECK(g[s10].type == 2);
  CHECK(g[s10].radius == 0.5);
  CHECK(g[s7].point == typename TestType::Point_3(0, 0, 3));
  CHECK(in.roots == std::vector<std::size_t>{s1});
  CHECK(in.warnings.empty());
}

TEST_CASE("SWC: 0-based ids, several roots, any negative parent", "[read_SWC]")
{
  const auto in = swc("0 2 0 0 0 1 -1\n1 2 1 0 0 1 0\n2 2 5 0 0 1 -2\n3 2 6 0 0 1 2\n");
  const auto& g = in.graph;
  REQUIRE(num_vertices(g) == 4);
  CHECK(num_edges(g) == 2);
  CHECK(adjacent(g, vertex_with_id(g, 0), vertex_with_id(g, 1)));
  CHECK(adjacent(g, vertex_with_id(g, 2), vertex_with_id(g, 3)));
  CHECK(in.roots == std::vector<std::size_t>{vertex_with_id(g, 0), vertex_with_id(g, 2)});
}

TEST_CASE("SWC: extra columns are ignored with a warning", "[read_SWC]")
{
  const auto in = swc("1 1 0 0 0 1 -1 7 8\n2 3 0 0 1 1 1\n3 3 0 0 2 1 2 0 0 0\n");
  CHECK(num_vertices(in.graph) == 3);
  REQUIRE(in.warnings.size() == 1);
  CHECK(in.warnings[0].find("2 sample lines with more than 7 columns (first: line 1)") != std::string::npos);
}

TEST_CASE("SWC: single-point soma", "[read_SWC][soma]")
{
  const auto in = swc("1 1 0 0 0 3 -1\n2 3 0 0 4 1 1\n3 3 0 0 8 1 2\n");
  const auto& g = in.graph;
  REQUIRE(num_vertices(g) == 3);
  const std::size_t s = vertex_with_id(g, 1);
  CHECK(g[s].radius == 3);
  CHECK(g[s].point == Epick::Point_3(0, 0, 0));
  CHECK(in.roots == std::vector<std::size_t>{s});
}

TEST_CASE("SWC: NeuroMorpho three-point soma collapses to its centre", "[read_SWC][soma]")
{
  // Centre (1,1,1) r = 2, two soma children at +-r along y, then a dendrite from each of them
  // and an axon from the centre.
  const auto in = swc("1 1 1 1 1 2 -1\n"
                      "2 1 1 3 1 2 1\n"
                      "3 1 1 -1 1 2 1\n"
                      "4 3 1 6 1 0.5 2\n"
                      "5 3 1 -4 1 0.5 3\n"
                      "6 2 5 1 1 0.5 1\n");
  const auto& g = in.graph;
  REQUIRE(num_vertices(g) == 4);
  CHECK(num_edges(g) == 3);
  const std::size_t s = vertex_with_id(g, 1);
  CHECK(g[s].point == Epick::Point_3(1, 1, 1));
  CHECK(g[s].radius == 2);
  CHECK(g[s].type == 1);
  for(long long id : {4, 5, 6}) CHECK(adjacent(g, s, vertex_with_id(g, id)));
  CHECK(in.roots == std::vector<std::size_t>{s});
}

TEST_CASE("SWC: soma contour collapses to the centroid, radius = mean distance", "[read_SWC][soma]")
{
  // 8 contour points on a circle of radius 5 around (10,0,0), small radii, then a neurite.
  std::ostringstream os;
  os.precision(17);
  const double pi = std::acos(-1.0);
  for(int k = 0; k < 8; ++k)
    os << k + 1 << " 1 " << 10 + 5 * std::cos(k * pi / 4) << " " << 5 * std::sin(k * pi / 4) << " 0 0.1 "
       << (k == 0 ? -1 : k) << "\n";
  os << "9 3 20 0 0 1 3\n10 3 25 0 0 1 9\n";
  const auto in = swc(os.str());
  const auto& g = in.graph;
  REQUIRE(num_vertices(g) == 3);
  const std::size_t s = vertex_with_id(g, 1);
  CHECK(g[s].point.x() == Approx(10).margin(1e-9));
  CHECK(g[s].point.y() == Approx(0).margin(1e-9));
  CHECK(g[s].radius == Approx(5).epsilon(1e-6));
  CHECK(adjacent(g, s, vertex_with_id(g, 9)));
  CHECK(in.roots == std::vector<std::size_t>{s});
}

TEST_CASE("SWC: cylinder-stack soma: centroid, largest cross-section", "[read_SWC][soma]")
{
  // morphio's soma_cylinders layout: 4 samples along x, radius 40; the axon starts at a middle
  // soma sample and its first two samples coincide (a zero-length segment, merged).
  const auto in = swc("1 1 0 0 0 40 -1\n2 1 1 0 0 40 1\n3 1 2 0 0 40 2\n4 1 3 0 0 40 3\n"
                      "5 2 0 0 0 40 2\n6 2 0 0 0 40 5\n7 2 0 0 -100 10 6\n");
  const auto& g = in.graph;
  REQUIRE(num_vertices(g) == 3);  // soma, axon start (5 and 6 merged), 7
  CHECK(num_edges(g) == 2);
  const std::size_t s = vertex_with_id(g, 1);
  CHECK(g[s].point == Epick::Point_3(1.5, 0, 0));
  CHECK(g[s].radius == 40);
  CHECK(adjacent(g, s, vertex_with_id(g, 5)));
  CHECK(has_warning(in.warnings, "1 zero-length segment"));
  CHECK(in.roots == std::vector<std::size_t>{s});
}

TEST_CASE("SWC: a two-point cylinder soma is not mistaken for a contour", "[read_SWC][soma]")
{
  // arbor's single_cell_detailed layout: a cylinder 40 long of radius 2 along x; a dendrite from
  // its distal end, an axon from its proximal end.
  const auto in = swc("1 1 0 0 0 2 -1\n2 1 40 0 0 2 1\n3 3 40 0 0 0.8 2\n4 3 80 0 0 0.8 3\n5 2 -70 0 0 0.4 1\n");
  const auto& g = in.graph;
  REQUIRE(num_vertices(g) == 4);
  const std::size_t s = vertex_with_id(g, 1);
  CHECK(g[s].point == Epick::Point_3(20, 0, 0));
  CHECK(g[s].radius == 2);
  CHECK(adjacent(g, s, vertex_with_id(g, 3)));
  CHECK(adjacent(g, s, vertex_with_id(g, 5)));
}

TEST_CASE("SWC: a soma that branches and several somata", "[read_SWC][soma]")
{
  // Soma 1-2-3 with 3 also a child of 1 (branching soma): one node. A second, separate soma 10.
  const auto in = swc("1 1 0 0 0 1 -1\n2 1 1 0 0 1 1\n3 1 0 1 0 1 1\n4 3 0 5 0 1 3\n"
                      "10 1 50 0 0 2 -1\n11 3 55 0 0 1 10\n");
  const auto& g = in.graph;
  REQUIRE(num_vertices(g) == 4);
  const std::size_t a = vertex_with_id(g, 1), b = vertex_with_id(g, 10);
  CHECK(g[a].point.x() == Approx(1.0 / 3));
  CHECK(g[a].point.y() == Approx(1.0 / 3));
  CHECK(adjacent(g, a, vertex_with_id(g, 4)));
  CHECK(adjacent(g, b, vertex_with_id(g, 11)));
  CHECK(in.roots == std::vector<std::size_t>{a, b});
}

namespace {
// An all-type-1 neuron (TREES layout): a three-point soma of radius 8 at the origin and four
// branches of 25 samples (radius 1, 3 apart, the first 13 from the centre) along +-x and +-z, the
// +x one with a 10-sample side branch: 113 samples, all type 1.
std::string all_type1_neuron()
{
  std::ostringstream os;
  os << "1 1 0 0 0 8 -1\n2 1 0 8 0 8 1\n3 1 0 -8 0 8 1\n";
  long id = 4;
  const int dirs[4][3] = {{1, 0, 0}, {-1, 0, 0}, {0, 0, 1}, {0, 0, -1}};
  for(const auto& d : dirs)
  {
    long p = 1;
    for(int k = 0; k < 25; ++k)
    {
      const double r = 13 + 3 * k;
      os << id << " 1 " << d[0] * r << " " << 0.3 * k << " " << d[2] * r << " 1 " << p << "\n";
      p = id++;
      if(k == 12 && d[0] == 1)
      {
        long q = p;
        for(int j = 0; j < 10; ++j, q = id++) os << id << " 1 " << r + 0.5 * j << " " << 3 * (j + 1) << " 0 0.8 " << q << "\n";
      }
    }
  }
  return os.str();
}

// Links of a forest: every maximal path between vertices of degree != 2.
template <typename G>
std::size_t number_of_links(const G& g)
{
  std::size_t sum = 0;
  for(std::size_t v = 0; v < num_vertices(g); ++v)
    if(out_degree(v, g) != 2) sum += out_degree(v, g);
  return sum / 2;
}
} // namespace

TEST_CASE("SWC: an all-type-1 neuron keeps its branches; only the compact soma collapses", "[read_SWC][soma]")
{
  const auto in = swc(all_type1_neuron());
  const auto& g = in.graph;
  REQUIRE(num_vertices(g) == 113 - 2);  // the three soma samples are one node
  CHECK(num_edges(g) == 110);
  CHECK(number_of_links(g) == 6);       // 4 branches, the +x one split by its side branch, the side branch
  const std::size_t s = vertex_with_id(g, 1);
  CHECK(g[s].point == Epick::Point_3(0, 0, 0));
  CHECK(g[s].radius == 8);
  CHECK(out_degree(s, g) == 4);
  CHECK(in.roots == std::vector<std::size_t>{s});
  CHECK(g[vertex_with_id(g, 4)].type == 1);  // a neurite sample keeps its type
  CHECK(in.warnings.empty());
  REQUIRE(in.notes.size() == 2);
  CHECK_THAT(in.notes[0], Catch::Contains("113 connected type-1 samples from sample 1") &&
                            Catch::Contains("3 of them") && Catch::Contains("the other 110 are neurite samples"));
  CHECK_THAT(in.notes[1], Catch::Contains("3 type-1 samples collapsed into one node of radius 8") &&
                            Catch::Contains("the farthest lay 8 from its centre"));
  // With type 3 the same cell is an ordinary neuron: the same graph.
  std::string typed = all_type1_neuron();
  std::istringstream lines(typed);
  std::ostringstream retyped;
  for(std::string line; std::getline(lines, line);)
  {
    std::istringstream ls(line);
    long long id;
    std::string type, rest;
    ls >> id >> type;
    std::getline(ls, rest);
    retyped << id << " " << (id <= 3 ? "1" : "3") << rest << "\n";
  }
  const auto ref = swc(retyped.str());
  CHECK(num_vertices(ref.graph) == num_vertices(g));
  CHECK(number_of_links(ref.graph) == 6);
}

TEST_CASE("SWC: every soma collapse is noted with its extent", "[read_SWC][soma]")
{
  const auto in = swc("1 1 0 0 0 40 -1\n2 1 1 0 0 40 1\n3 1 2 0 0 40 2\n4 1 3 0 0 40 3\n5 2 0 0 -50 5 1\n");
  REQUIRE(in.notes.size() == 1);
  CHECK_THAT(in.notes[0], Catch::Contains("soma of sample 1: 4 type-1 samples collapsed into one node of radius 40") &&
                            Catch::Contains("the farthest lay 1.5 from its centre"));
  CHECK(swc("1 1 0 0 0 3 -1\n2 3 0 0 4 1 1\n").notes.empty());
}

TEST_CASE("SWC: type filter", "[read_SWC][filter]")
{
  // 1 soma; 2,3 axon; 4,5 basal; 6 apical hanging from basal 5; 20 a separate soma.
  const std::string text = "1 1 0 0 0 2 -1\n2 2 0 -5 0 1 1\n3 2 0 -9 0 1 2\n4 3 0 5 0 1 1\n"
                           "5 3 0 9 0 1 4\n6 4 0 13 0 1 5\n20 1 40 0 0 3 -1\n";
  SECTION("axon only: the soma it hangs from is kept, the isolated soma is not")
  {
    Read_options o;
    o.swc_types = {2};
    const auto in = swc(text, o);
    const auto& g = in.graph;
    REQUIRE(num_vertices(g) == 3);
    CHECK(num_edges(g) == 2);
    CHECK(adjacent(g, vertex_with_id(g, 1), vertex_with_id(g, 2)));
    CHECK(in.roots == std::vector<std::size_t>{vertex_with_id(g, 1)});
  }
  SECTION("apical only: its parent is dropped, it becomes a root")
  {
    Read_options o;
    o.swc_types = {4};
    const auto in = swc(text, o);
    REQUIRE(num_vertices(in.graph) == 1);
    CHECK(in.graph[0].id == 6);
    CHECK(in.roots == std::vector<std::size_t>{0});
  }
  SECTION("dendrites {3,4} and the soma listed explicitly")
  {
    Read_options o;
    o.swc_types = {1, 3, 4};
    const auto in = swc(text, o);
    const auto& g = in.graph;
    REQUIRE(num_vertices(g) == 5);  // 1, 4, 5, 6, 20
    CHECK(num_edges(g) == 3);
    CHECK(in.roots == std::vector<std::size_t>{vertex_with_id(g, 1), vertex_with_id(g, 20)});
  }
  SECTION("no sample of the types")
  {
    Read_options o;
    o.swc_types = {7};
    check_error([&] { swc(text, o); }, "mem.swc", 0, {"no sample of the requested types {7}"});
  }
}

TEST_CASE("SWC: zero radius is repaired, zero-length segments merged or refused", "[read_SWC][repairs]")
{
  const std::string text = "1 1 0 0 0 1 -1\n2 3 0 0 1 1 1\n3 3 0 0 2 0 2\n";
  const auto in = swc(text);
  REQUIRE(num_vertices(in.graph) == 3);
  CHECK(in.graph[vertex_with_id(in.graph, 3)].radius == Approx(0.5));
  CHECK(has_warning(in.warnings, "zero radius"));

  const std::string dup = "1 1 0 0 0 1 -1\n2 3 0 0 1 1 1\n3 3 0 0 1 2 2\n4 3 0 0 3 1 3\n";
  const auto merged = swc(dup);
  CHECK(num_vertices(merged.graph) == 3);
  CHECK(num_edges(merged.graph) == 2);
  CHECK(has_warning(merged.warnings, "zero-length"));
  Read_options strict;
  strict.strict = true;
  check_error([&] { swc(dup, strict); }, "mem.swc", 0, {"sample 2", "sample 3", "same position"});
}

TEST_CASE("SWC: negative radius is refused or repaired", "[read_SWC][errors]")
{
  const std::string text = "1 1 0 0 0 1 -1\n2 3 0 0 1 -1.5 1\n3 3 0 0 2 -1 2\n";
  check_error([&] { swc(text); }, "mem.swc", 2, {"negative radius", "-1.5", "sample 2"});
  Read_options o;
  o.repair_negative_radii = true;
  const auto in = swc(text, o);
  CHECK(in.graph[vertex_with_id(in.graph, 2)].radius == 1.5);
  CHECK(has_warning(in.warnings, "2 negative radii"));
}

TEST_CASE("SWC: errors name file, line and reason", "[read_SWC][errors]")
{
  check_error([] { swc("# c\n1 1 0 0 0 1 -1\n2 3 0 0 1\n"); }, "mem.swc", 3,
              {"missing fields", "found 5", "'radius'"});
  check_error([] { swc("1 1 0 0 0 1 -1\n2 3 0 abc 1 1 1\n"); }, "mem.swc", 2, {"field 'y'", "not a number", "abc"});
  check_error([] { swc("1 1 0 0 0 1 -1\n2 x 0 0 1 1 1\n"); }, "mem.swc", 2, {"field 'type'", "not a number"});
  check_error([] { swc("1 1 0 0 0 1 -1\n2 3 0 0 1 1 1.5\n"); }, "mem.swc", 2, {"field 'parent'", "not an integer"});
  check_error([] { swc("1 1 0 0 0 1 -1\n2 3 nan 0 1 1 1\n"); }, "mem.swc", 2, {"field 'x'", "not a finite"});
  check_error([] { swc("1 1 0 0 0 1 -1\n\n2 3 0 0 inf 1 1\n"); }, "mem.swc", 3, {"field 'z'", "not a finite"});
  check_error([] { swc("1 1 0 0 0 1 -1\n2 3 0 0 1 1e999 1\n"); }, "mem.swc", 2, {"field 'radius'", "not a finite"});
  check_error([] { swc("1 1 0 0 0 1 -1\n2 3 0 0 1 1 1\n# x\n2 3 0 0 2 1 1\n"); }, "mem.swc", 4,
              {"duplicate sample id 2", "first defined on line 2"});
  check_error([] { swc("1 1 0 0 0 1 -1\n2 3 0 0 1 1 1\n3 3 0 0 2 1 9\n"); }, "mem.swc", 3,
              {"parent 9", "sample 3", "does not exist"});
  check_error([] { swc("1 1 0 0 0 1 -1\n2 3 0 0 1 1 2\n"); }, "mem.swc", 2, {"sample 2 is its own parent"});
  check_error([] { swc("1 1 0 0 0 1 -1\n5 3 0 0 1 1 7\n6 3 0 0 2 1 5\n7 3 0 0 3 1 6\n"); }, "mem.swc", 2,
              {"cycle", "5 -> 7 -> 6 -> 5"});
  check_error([] { swc("-3 1 0 0 0 1 -1\n"); }, "mem.swc", 1, {"negative sample id"});
  check_error([] { swc(""); }, "mem.swc", 0, {"no SWC sample"});
  check_error([] { swc("# only comments\n\n   \n"); }, "mem.swc", 0, {"no SWC sample"});
  check_error([] { CGAL_tubes::IO::read_SWC<Epick>("/nonexistent/dir/x.swc"); }, "/nonexistent/dir/x.swc", 0,
              {"cannot open"});
}

TEST_CASE("SWC: 100k samples, reversed order, and a 100k cycle, without recursion", "[read_SWC]")
{
  const int n = 100000;
  std::string chain, cycle;
  chain.reserve(std::size_t(n) * 24);
  for(int i = n; i >= 1; --i)  // children before parents
    chain += std::to_string(i) + " 3 0 0 " + std::to_string(i) + " 1 " + std::to_string(i == 1 ? -1 : i - 1) + "\n";
  const auto in = swc(chain);
  CHECK(num_vertices(in.graph) == std::size_t(n));
  CHECK(num_edges(in.graph) == std::size_t(n - 1));
  REQUIRE(in.roots.size() == 1);
  CHECK(in.graph[in.roots[0]].id == 1);

  cycle.reserve(std::size_t(n) * 24);
  cycle += "100001 1 0 0 -5 1 -1\n";
  for(int i = 1; i <= n; ++i)
    cycle += std::to_string(i) + " 3 0 0 " + std::to_string(i) + " 1 " + std::to_string(i == 1 ? n : i - 1) + "\n";
  check_error([&] { swc(cycle); }, "mem.swc", 2, {"cycle", "(100000 samples)"});
}

// ------------------------------------------------------------------------------------------------
// VMV
// ------------------------------------------------------------------------------------------------

TEMPLATE_TEST_CASE("VMV: Ultraliser layout, junctions shared by strands", "[read_VMV]", Epick, SC)
{
  // As Ultraliser's exportSkeletonVMV writes it: "%lu %f %f %f %f" vertices, strands with a
  // trailing blank, 1-based indices; a Y: trunk 1-2-3, branches 3-4 and 3-5.
  const std::string text = "$PARAM_BEGIN\n$NUM_VERTS 5\n$NUM_STRANDS 3\n$PARAM_END\n\n"
                           "$VERT_LIST_BEGIN\n"
                           "1 0.000000 0.000000 0.000000 2.000000\n"
                           "2 0.000000 0.000000 5.000000 2.000000\n"
                           "3 0.000000 0.000000 10.000000 1.500000\n"
                           "4 5.000000 0.000000 15.000000 1.000000\n"
                           "5 -5.000000 0.000000 15.000000 1.000000\n"
                           "$VERT_LIST_END\n\n"
                           "$STRANDS_LIST_BEGIN\n1 1 2 3 \n2 3 4 \n3 3 5 \n$STRANDS_LIST_END\n";
  const auto in = vmv<TestType>(text);
  const auto& g = in.graph;
  REQUIRE(num_vertices(g) == 5);
  CHECK(num_edges(g) == 4);
  const std::size_t j = vertex_with_id(g, 3);
  CHECK(degree(j, g) == 3);
  CHECK(g[j].radius == 1.5);
  CHECK(adjacent(g, j, vertex_with_id(g, 4)));
  CHECK(adjacent(g, j, vertex_with_id(g, 5)));
  CHECK(in.roots.empty());
  CHECK(in.format == "vmv");
  CHECK(in.warnings.empty());
}

TEST_CASE("VMV: Python writer layout (tabs, NUM_ATTRIB_PER_VERT, no final newline), other blocks", "[read_VMV]")
{
  const std::string text = "$PARAM_BEGIN\nNUM_VERTS\t4\nNUM_STRANDS\t2\nNUM_ATTRIB_PER_VERT\t4\n$PARAM_END\n\n"
                           "$VERT_LIST_BEGIN\n"
                           "1\t0.000000\t0.000000\t0.000000\t1.000000\n"
                           "2\t1.000000\t0.000000\t0.000000\t1.000000\n"
                           "3\t2.000000\t0.000000\t0.000000\t1.000000\n"
                           "4\t9.000000\t9.000000\t9.000000\t1.000000\n"
                           "$VERT_LIST_END\n\n"
                           "$STRANDS_LIST_BEGIN\n1\t1\t2\n2\t2\t3\t2\n$STRANDS_LIST_END\n\n"
                           "$CONNECTIVITY_LIST_BEGIN\n1 None 2\n2 1 None\n$CONNECTIVITY_LIST_END";
  const auto in = vmv(text);
  REQUIRE(num_vertices(in.graph) == 3);  // vertex 4 is in no strand
  CHECK(num_edges(in.graph) == 2);       // 2-3 given twice
  CHECK(has_warning(in.warnings, "1 vertex in no strand"));
}

TEST_CASE("VMV: errors name file, line and reason", "[read_VMV][errors]")
{
  const std::string head = "$PARAM_BEGIN\n$NUM_VERTS 2\n$NUM_STRANDS 1\n$PARAM_END\n$VERT_LIST_BEGIN\n";  // lines 1-5
  const std::string v1 = "1 0 0 0 1\n", v2 = "2 0 0 1 1\n";
  const std::string strands = "$VERT_LIST_END\n$STRANDS_LIST_BEGIN\n1 1 2\n$STRANDS_LIST_END\n";
  CHECK(num_vertices(vmv(head + v1 + v2 + strands).graph) == 2);
  check_error([&] { vmv(head + v1 + v2 + "3 0 0 2 1\n" + strands); }, "mem.vmv", 9,
              {"NUM_VERTS is 2 (line 2)", "3 vertices"});
  check_error([&] { vmv(head + v1 + v2 + "$VERT_LIST_END\n$STRANDS_LIST_BEGIN\n1 1 2\n2 2 1\n$STRANDS_LIST_END\n"); },
              "mem.vmv", 12, {"NUM_STRANDS is 1 (line 3)", "2 strands"});
  check_error([&] { vmv(head + v1 + v2 + "$VERT_LIST_END\n$STRANDS_LIST_BEGIN\n1 1 3\n$STRANDS_LIST_END\n"); },
              "mem.vmv", 10, {"strand 1", "vertex 3", "out of the vertex list", "1..2"});
  check_error([&] { vmv(head + v1 + "2 0 zz 1 1\n" + strands); }, "mem.vmv", 7, {"y is not a number", "zz"});
  check_error([&] { vmv(head + v1 + "2 0 0 nan 1\n" + strands); }, "mem.vmv", 7, {"z is not a finite"});
  check_error([&] { vmv(head + v1 + "2 0 0 1 -2\n" + strands); }, "mem.vmv", 7, {"negative radius", "vertex 2"});
  check_error([&] { vmv(head + v1 + "2 0 0 1\n" + strands); }, "mem.vmv", 7, {"needs 5 fields", "found 4"});
  check_error([&] { vmv(head + v1 + "1 0 0 1 1\n" + strands); }, "mem.vmv", 7,
              {"duplicate vertex index 1", "first on line 6"});
  check_error([&] { vmv(head + v1 + v2 + "$VERT_LIST_END\n$STRANDS_LIST_BEGIN\n1 1 x\n$STRANDS_LIST_END\n"); },
              "mem.vmv", 10, {"vertex index 2 of the strand", "not a number"});
  check_error([&] { vmv(head + v1 + v2 + "$VERT_LIST_END\n"); }, "mem.vmv", 0, {"no $STRANDS_LIST_BEGIN"});
  check_error([&] { vmv(head + v1 + v2); }, "mem.vmv", 5, {"not closed"});
  check_error([&] { vmv("$PARAM_BEGIN\n$NUM_STRANDS 1\n$PARAM_END\n$VERT_LIST_BEGIN\n1 0 0 0 1\n$VERT_LIST_END\n"
                        "$STRANDS_LIST_BEGIN\n1 1\n$STRANDS_LIST_END\n"); },
              "mem.vmv", 0, {"no NUM_VERTS"});
}

// ------------------------------------------------------------------------------------------------
// node / edge CSV
// ------------------------------------------------------------------------------------------------

TEMPLATE_TEST_CASE("CSV: VesselGraph layout, radius per edge", "[read_graph_CSV]", Epick, SC)
{
  // A Y whose radii shrink outwards: every node carries the largest radius of its edges.
  const std::string nodes = "id;pos_x;pos_y;pos_z;degree\n0;0;0;0;1\n1;0;0;10;3\n2;5;0;15;1\n3;-5;0;15;1\n";
  const std::string edges = "id;node1id;node2id;length;minRadiusAvg;avgRadiusAvg;avgRadiusStd\r\n"
                            "0;0;1;10;1.5;3;0.1\r\n1;1;2;7;0.5;2;0.1\r\n2;3;1;7;0.5;1;0.1\r\n";
  const auto in = csv<TestType>(nodes, edges);
  const auto& g = in.graph;
  REQUIRE(num_vertices(g) == 4);
  CHECK(num_edges(g) == 3);
  CHECK(g[vertex_with_id(g, 0)].radius == 3);
  CHECK(g[vertex_with_id(g, 1)].radius == 3);
  CHECK(g[vertex_with_id(g, 2)].radius == 2);
  CHECK(g[vertex_with_id(g, 3)].radius == 1);
  CHECK(g[vertex_with_id(g, 2)].point == typename TestType::Point_3(5, 0, 15));
  CHECK(in.format == "csv");
  CHECK(in.roots.empty());
}

TEST_CASE("CSV: separators, header names, row index ids, node radius, diameter", "[read_graph_CSV]")
{
  SECTION("comma, upper case, no id column (0-based row index), node radius wins")
  {
    const auto in = csv("X,Y,Z,Radius\n0,0,0,4\n1,0,0,5\n2,0,0,6\n", "Source,Target,radius\n0,1,1\n1,2,1\n");
    REQUIRE(num_vertices(in.graph) == 3);
    CHECK(num_edges(in.graph) == 2);
    CHECK(in.graph[2].radius == 6);
    CHECK(in.graph[2].id == 2);
  }
  SECTION("tab, quoted names, from/to, edge diameter halved, self loop and duplicate edge")
  {
    const auto in = csv("\"node_id\"\t\"x\"\t\"y\"\t\"z\"\n10\t0\t0\t0\n20\t0\t0\t1\n30\t0\t0\t2\n",
                        "from\tto\tdiameter\n10\t20\t4\n20\t30\t2\n20\t20\t9\n30\t20\t2\n");
    REQUIRE(num_vertices(in.graph) == 3);
    CHECK(num_edges(in.graph) == 2);
    CHECK(in.graph[vertex_with_id(in.graph, 10)].radius == 2);
    CHECK(in.graph[vertex_with_id(in.graph, 30)].radius == 1);
    CHECK(has_warning(in.warnings, "from a node to itself"));
    CHECK(has_warning(in.warnings, "given twice"));
  }
}

TEST_CASE("CSV: errors name file, line and reason", "[read_graph_CSV][errors]")
{
  const std::string nodes = "id;x;y;z\n0;0;0;0\n1;0;0;1\n2;0;0;2\n";
  const std::string edges = "node1id;node2id;radius\n0;1;1\n1;2;1\n";
  CHECK(num_vertices(csv(nodes, edges).graph) == 3);
  check_error([&] { csv(nodes, "node1id;node2id;radius\n0;1;1\n1;7;1\n"); }, "e.csv", 3,
              {"unknown node id 7", "node2id"});
  check_error([&] { csv("id;x;y;z\n0;0;0;0\n1;0;0;1\n0;0;0;2\n", edges); }, "v.csv", 4,
              {"duplicate node id 0", "first on line 2"});
  check_error([&] { csv("id;x;y;height\n0;0;0;0\n", edges); }, "v.csv", 1, {"no z column", "pos_z", "z"});
  check_error([&] { csv(nodes, "a;b;radius\n0;1;1\n"); }, "e.csv", 1, {"edge end columns", "node1id/node2id", "source/target"});
  check_error([&] { csv("id;x;y;z\n0;0;0;0\n1;0;q;1\n", edges); }, "v.csv", 3, {"field 'y'", "not a number"});
  check_error([&] { csv("id;x;y;z\n0;0;0;0\n1;0;0;NaN\n", edges); }, "v.csv", 3, {"field 'z'", "not a finite"});
  check_error([&] { csv(nodes, "node1id;node2id;radius\n0;1;1\n1;2;-1\n"); }, "e.csv", 3,
              {"negative radius", "'radius'"});
  check_error([&] { csv("id;x;y;z\n0;0;0;0\n1;0;0;1\n2;0;0;2\n3;5;5;5\n", edges); }, "v.csv", 5,
              {"node 3 has no radius"});
  check_error([&] { csv(nodes, "node1id;node2id;length\n0;1;1\n"); }, "v.csv", 0, {"no radius column", "avgRadiusAvg"});
  check_error([&] { csv("id;x;y;z\n0;0;0\n", edges); }, "v.csv", 2, {"missing field 'z'"});
  Read_options o;
  o.repair_negative_radii = true;
  const auto repaired = csv(nodes, "node1id;node2id;radius\n0;1;1\n1;2;-3\n", o);
  CHECK(repaired.graph[2].radius == 3);
  CHECK(has_warning(repaired.warnings, "negative radius"));
}

TEST_CASE("CSV: the pair is found from either file", "[read_graph_CSV]")
{
  test_utilities::Temp_dir dir("readers_csv");
  const std::string nodes = "id,x,y,z\n0,0,0,0\n1,0,0,1\n", edges = "source,target,radius\n0,1,2\n";
  const std::string v = dir.write("tree_vertices.csv", nodes), e = dir.write("tree_edges.csv", edges);
  for(const std::string& p : {v, e})
  {
    const auto in = CGAL_tubes::IO::read_graph_CSV<Epick>(p);
    CHECK(num_vertices(in.graph) == 2);
    CHECK(num_edges(in.graph) == 1);
    CHECK(in.source == v);
  }
  const std::string n2 = dir.write("nodes.csv", nodes), e2 = dir.write("edges.csv", edges);
  CHECK(num_vertices(CGAL_tubes::IO::read_graph_CSV<Epick>(e2).graph) == 2);
  CHECK(num_vertices(CGAL_tubes::IO::read_graph_CSV<Epick>(n2).graph) == 2);
  Read_options o;
  o.edges_file = dir.write("links.txt", edges);
  CHECK(num_edges(CGAL_tubes::IO::read_graph_CSV<Epick>(dir.write("points.csv", nodes), o).graph) == 1);

  const std::string lonely = dir.write("lonely_edges.csv", edges);
  check_error([&] { CGAL_tubes::IO::read_graph_CSV<Epick>(lonely); }, lonely, 0,
              {"cannot find the node file", "lonely_vertices.csv", "lonely_nodes.csv"});
  const std::string alone = dir.write("alone_nodes.csv", nodes);
  check_error([&] { CGAL_tubes::IO::read_graph_CSV<Epick>(alone); }, alone, 0,
              {"cannot find the edge file", "alone_edges.csv"});
  const std::string other = dir.write("graph.csv", nodes);
  check_error([&] { CGAL_tubes::IO::read_graph_CSV<Epick>(other); }, other, 0, {"cannot tell", "edges_file"});
}

// ------------------------------------------------------------------------------------------------
// Triangle / TetGen .node + .edge
// ------------------------------------------------------------------------------------------------

TEST_CASE("node/edge: 1-based and 0-based, first attribute is the radius", "[read_node_edge]")
{
  const auto one = node_edge("# comment\n3 3 2 1\n1 0 0 0 2.5 7 1\n2 0 0 5 2 7 0\n3 0 3 9 1 7 0\n",
                             "2 0\n1 1 2\n2 2 3\n");
  REQUIRE(num_vertices(one.graph) == 3);
  CHECK(num_edges(one.graph) == 2);
  CHECK(one.graph[vertex_with_id(one.graph, 1)].radius == 2.5);
  CHECK(one.format == "node");
  const auto zero = node_edge<SC>("2 3 1 0\n0 0 0 0 1\n1 0 0 1 1\n", "1 1\n0 0 1 -1\n");
  CHECK(num_edges(zero.graph) == 1);
  CHECK(zero.graph[1].point == SC::Point_3(0, 0, 1));
}

TEST_CASE("node/edge: errors name file, line and reason", "[read_node_edge][errors]")
{
  const std::string nodes = "2 3 1 0\n1 0 0 0 1\n2 0 0 1 1\n";
  check_error([&] { node_edge(nodes, "1 0\n1 1 5\n"); }, "t.edge", 2, {"unknown node index 5"});
  check_error([&] { node_edge(nodes, "2 0\n1 1 2\n"); }, "t.edge", 1, {"announces 2 edges", "has 1"});
  check_error([&] { node_edge("3 3 1 0\n1 0 0 0 1\n2 0 0 1 1\n", "1 0\n1 1 2\n"); }, "t.node", 1,
              {"announces 3 nodes", "has 2"});
  check_error([&] { node_edge("2 3 0 0\n1 0 0 0\n2 0 0 1\n", "1 0\n1 1 2\n"); }, "t.node", 1, {"no node attribute"});
  check_error([&] { node_edge("2 3 1 0\n1 0 0 0 1\n2 0 0 1 -1\n", "1 0\n1 1 2\n"); }, "t.node", 3, {"negative radius"});
  check_error([&] { node_edge("2 3 1 0\n1 0 0 0 1\n2 0 0 inf 1\n", "1 0\n1 1 2\n"); }, "t.node", 3, {"z is not a finite"});
  check_error([&] { node_edge("2 3 1 0\n1 0 0 0 1\n1 0 0 1 1\n", "1 0\n1 1 2\n"); }, "t.node", 3,
              {"duplicate node index 1", "first on line 2"});
  check_error([] { CGAL_tubes::IO::read_node_edge<Epick>("/nonexistent/t.edge"); }, "/nonexistent/t.node", 0,
              {"cannot open"});
}

// ------------------------------------------------------------------------------------------------
// Shared data: every file reads, with counts from an independent trivial parser
// ------------------------------------------------------------------------------------------------

namespace {

struct Raw_sample { long long id, type, parent; double x, y, z; };

std::vector<Raw_sample> trivial_swc_parse(const std::string& path)
{
  std::vector<Raw_sample> out;
  std::ifstream in(path);
  std::string line;
  while(std::getline(in, line))
  {
    const auto h = line.find('#');
    if(h != std::string::npos) line.resize(h);
    std::istringstream ls(line);
    Raw_sample s;
    double r;
    if(ls >> s.id >> s.type >> s.x >> s.y >> s.z >> r >> s.parent) out.push_back(s);
  }
  return out;
}

// Rows from SOURCES.md: samples, roots, zero-length (-1 = not listed), soma samples.
struct Swc_stats { long samples, roots, zero_len, soma; };
const std::map<std::string, Swc_stats>& sources_table()
{
  static const std::map<std::string, Swc_stats> t = {
    {"neurom_simple.swc", {9, 1, 2, 1}}, {"neurom_Neuron.swc", {847, 1, 4, 3}},
    {"neurom_Neuron_disconnected_components.swc", {843, 5, 4, 3}}, {"neurom_multiple_somata.swc", {10, 2, 2, 2}},
    {"neurom_soma_zero_radius.swc", {9, 1, 2, 1}}, {"neurom_Neuron_zero_length_sections.swc", {847, 1, 23, 3}},
    {"neurom_Neuron_small_radius.swc", {847, 1, 8, 3}}, {"neurom_fat_end.swc", {10, 1, 1, 1}},
    {"morphio_complexe.swc", {30, 1, 0, 21}}, {"morphio_simple-windows-eol.swc", {9, 1, 2, 1}},
    {"morphio_soma_cylinders.swc", {6, 1, 1, 4}}, {"morphio_soma_single_frustum.swc", {2, 1, 0, 2}},
    {"morphio_nrn_ordering.swc", {3783, 1, 0, 1}}, {"morphio_disconnected_neurite.swc", {10, 2, 2, 1}},
    {"morphtool_circle_contour.swc", {23, 1, 0, 21}}, {"arbor_pyramidal.swc", {5799, 1, 0, 3}},
    {"arbor_single_cell_detailed.swc", {14, 1, 2, 2}}, {"arbor_flywire_720575940661205633.swc", {2777, 1, 0, 1}},
    {"navis_1734350788.swc", {4465, 1, 0, 1}}, {"navis_722817260.swc", {4332, 1, 0, 0}},
    {"nmv_C040600B3.CNG.swc", {5543, 1, 0, 1}}, {"nmv_BG001.CNG.swc", {2810, 1, 0, 1}},
    {"allen_Ctgf-2A-dgCre-D_Ai14_BT_-245170.06.06.01_539748835_m_pia.swc", {2497, 1, 0, 1}},
    {"snt_OP_1-gs.swc", {1544, 1, 48, 0}}, {"snt_21dpi_contra_infra_01.swc", {2195, 1, 0, 14}},
    {"snt_AA0002.swc", {2685, 1, 0, 1}}, {"neuror_zero-diameter-beginning-of-neurite.swc", {6, 1, 3, 1}},
    {"vascgraph_GraphValidation_exp.swc", {692, 1, -1, 0}}, {"vascgraph_GraphValidationtrue.swc", {12420, 1, -1, 0}}};
  return t;
}

std::size_t uf_find(std::vector<std::size_t>& p, std::size_t v)
{
  while(p[v] != v) v = p[v] = p[p[v]];
  return v;
}

} // namespace

TEST_CASE("shared data: every SWC file reads with the expected counts", "[read_SWC][data]")
{
  const fs::path root(CGAL_TUBES_SHARED_DATA);
  if(!fs::is_directory(root / "swc"))
  {
    WARN("shared data folder absent (" << root.string() << "); skipped");
    return;
  }
  std::vector<fs::path> files;
  for(const char* sub : {"swc", "vessels"})
    for(const auto& e : fs::directory_iterator(root / sub))
      if(e.path().extension() == ".swc") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  CHECK(files.size() == sources_table().size());
  for(const fs::path& p : files)
  {
    const std::string name = p.filename().string();
    INFO("file: " << name);
    const std::vector<Raw_sample> raw = trivial_swc_parse(p.string());
    const std::size_t n = raw.size();
    std::map<long long, std::size_t> at;
    for(std::size_t i = 0; i < n; ++i) at[raw[i].id] = i;
    std::vector<std::size_t> par(n, n);
    long roots = 0, soma = 0, zero_len_raw = 0;
    for(std::size_t i = 0; i < n; ++i)
    {
      if(raw[i].type == 1) ++soma;
      if(raw[i].parent < 0) { ++roots; continue; }
      par[i] = at.at(raw[i].parent);
      const Raw_sample& q = raw[par[i]];
      if(raw[i].x == q.x && raw[i].y == q.y && raw[i].z == q.z) ++zero_len_raw;
    }
    // Cross-check the trivial parser against SOURCES.md.
    const auto it = sources_table().find(name);
    REQUIRE(it != sources_table().end());
    CHECK(long(n) == it->second.samples);
    CHECK(roots == it->second.roots);
    CHECK(soma == it->second.soma);
    if(it->second.zero_len >= 0) CHECK(zero_len_raw == it->second.zero_len);

    // Soma groups (type-1 samples joined by parent links) become one node at their centroid.
    std::vector<std::size_t> grp(n);
    std::iota(grp.begin(), grp.end(), std::size_t(0));
    for(std::size_t i = 0; i < n; ++i)
      if(par[i] < n && raw[i].type == 1 && raw[par[i]].type == 1) grp[uf_find(grp, i)] = uf_find(grp, par[i]);
    std::map<std::size_t, std::vector<std::size_t>> groups;
    for(std::size_t i = 0; i < n; ++i)
      if(raw[i].type == 1) groups[uf_find(grp, i)].push_back(i);
    std::vector<std::array<double, 3>> pos(n);
    long collapsed = 0;
    for(std::size_t i = 0; i < n; ++i) pos[i] = {raw[i].x, raw[i].y, raw[i].z};
    for(const auto& kv : groups)
    {
      collapsed += long(kv.second.size()) - 1;
      std::array<double, 3> c{0, 0, 0};
      for(std::size_t i : kv.second)
        for(int a = 0; a < 3; ++a) c[a] += pos[i][a];
      for(int a = 0; a < 3; ++a) c[a] /= double(kv.second.size());
      for(std::size_t i : kv.second) pos[i] = c;
    }
    long zero_len = 0;  // after the collapse
    for(std::size_t i = 0; i < n; ++i)
    {
      if(par[i] >= n || (raw[i].type == 1 && raw[par[i]].type == 1)) continue;
      if(std::abs(pos[i][0] - pos[par[i]][0]) + std::abs(pos[i][1] - pos[par[i]][1]) +
           std::abs(pos[i][2] - pos[par[i]][2]) == 0)
        ++zero_len;
    }
    const auto in = CGAL_tubes::IO::read_SWC<Epick>(p.string());
    const std::size_t expected = n - std::size_t(collapsed) - std::size_t(zero_len);
    CHECK(num_vertices(in.graph) == expected);
    CHECK(num_edges(in.graph) == expected - std::size_t(roots));
    CHECK(in.roots.size() == std::size_t(roots));
    CHECK(has_warning(in.warnings, "zero-length") == (zero_len > 0));
    bool positive = true;
    for(std::size_t v = 0; v < num_vertices(in.graph); ++v) positive = positive && in.graph[v].radius > 0;
    CHECK(positive);
  }
}

TEST_CASE("shared data: VesselGraph CSV pair", "[read_graph_CSV][data]")
{
  const fs::path dir = fs::path(CGAL_TUBES_SHARED_DATA) / "vessels";
  const fs::path vpath = dir / "vesselvio_vesselgraph_vertices.csv", epath = dir / "vesselvio_vesselgraph_edges.csv";
  if(!fs::exists(vpath) || !fs::exists(epath))
  {
    WARN("VesselGraph CSV pair absent; skipped");
    return;
  }
  // Independent count: split on ';', positions by node id, zero-length edges merged.
  auto rows = [](const fs::path& p) {
    std::vector<std::vector<std::string>> out;
    std::ifstream in(p);
    std::string line;
    std::getline(in, line);
    while(std::getline(in, line))
    {
      if(!line.empty() && line.back() == '\r') line.pop_back();
      if(line.empty()) continue;
      std::vector<std::string> f;
      std::stringstream ls(line);
      std::string s;
      while(std::getline(ls, s, ';')) f.push_back(s);
      out.push_back(f);
    }
    return out;
  };
  const auto nodes = rows(vpath), edges = rows(epath);
  CHECK(nodes.size() == 3197);  // SOURCES.md
  CHECK(edges.size() == 3249);
  std::map<long long, std::size_t> at;
  for(std::size_t i = 0; i < nodes.size(); ++i) at[std::stoll(nodes[i][0])] = i;
  std::vector<std::size_t> cls(nodes.size());
  std::iota(cls.begin(), cls.end(), std::size_t(0));
  std::vector<double> rmax(nodes.size(), 0);
  for(const auto& e : edges)
  {
    const std::size_t a = at.at(std::stoll(e[1])), b = at.at(std::stoll(e[2]));
    const double r = std::stod(e[10]);  // avgRadiusAvg
    rmax[a] = std::max(rmax[a], r);
    rmax[b] = std::max(rmax[b], r);
    if(nodes[a][1] == nodes[b][1] && nodes[a][2] == nodes[b][2] && nodes[a][3] == nodes[b][3])
      cls[uf_find(cls, a)] = uf_find(cls, b);
  }
  std::set<std::size_t> reps;
  for(std::size_t i = 0; i < nodes.size(); ++i) reps.insert(uf_find(cls, i));
  std::set<std::pair<std::size_t, std::size_t>> links;
  for(const auto& e : edges)
  {
    const std::size_t a = uf_find(cls, at.at(std::stoll(e[1]))), b = uf_find(cls, at.at(std::stoll(e[2])));
    if(a != b) links.insert(std::minmax(a, b));
  }

  const auto in = CGAL_tubes::IO::read_graph_CSV<Epick>(epath.string());
  CHECK(in.source == vpath.string());
  CHECK(num_vertices(in.graph) == reps.size());
  CHECK(num_edges(in.graph) == links.size());
  if(reps.size() == nodes.size())
  {
    // 53 independent cycles, one component (SOURCES.md).
    CHECK(long(num_edges(in.graph)) - long(num_vertices(in.graph)) + 1 == 53);
    for(std::size_t i : {std::size_t(0), std::size_t(1), std::size_t(1000), nodes.size() - 1})
      CHECK(in.graph[vertex_with_id(in.graph, std::stoll(nodes[i][0]))].radius == Approx(rmax[i]));
  }
}

TEST_CASE("shared data: Chaste airway .node/.edge pair", "[read_node_edge][data]")
{
  const fs::path stem = fs::path(CGAL_TUBES_SHARED_DATA) / "vessels" / "chaste_top_of_tree";
  if(!fs::exists(stem.string() + ".node"))
  {
    WARN("Chaste node/edge pair absent; skipped");
    return;
  }
  auto data_lines = [](const std::string& p) {
    std::ifstream in(p);
    std::string line;
    long count = -1;  // the header line is not data
    while(std::getline(in, line))
      if(line.find_first_not_of(" \t\r") != std::string::npos && line[line.find_first_not_of(" \t\r")] != '#') ++count;
    return count;
  };
  const long nodes = data_lines(stem.string() + ".node"), edges = data_lines(stem.string() + ".edge");
  CHECK(nodes == 31);  // SOURCES.md
  CHECK(edges == 30);
  for(const std::string ext : {".node", ".edge"})
  {
    const auto in = CGAL_tubes::IO::read_node_edge<Epick>(stem.string() + ext);
    CHECK(num_vertices(in.graph) == std::size_t(nodes));
    CHECK(num_edges(in.graph) == std::size_t(edges));
    CHECK(in.warnings.empty());
    CHECK(in.graph[vertex_with_id(in.graph, 1)].radius == Approx(8.8));
    std::size_t tips = 0, bifurcations = 0;
    for(std::size_t v = 0; v < num_vertices(in.graph); ++v)
    {
      if(degree(v, in.graph) == 1) ++tips;
      if(degree(v, in.graph) == 3) ++bifurcations;
    }
    CHECK(tips == 16);  // degree-1 nodes (SOURCES.md: 16 tips, inlet included)
    CHECK(bifurcations == 14);
  }
}

// ------------------------------------------------------------------------------------------------
// Neurolucida ASC
// ------------------------------------------------------------------------------------------------

namespace {

template <typename K = Epick>
Centerline_input<K> asc(const std::string& text, const Read_options& o = {})
{
  std::istringstream in(text);
  return CGAL_tubes::IO::read_ASC<K>(in, "mem.asc", o);
}

/// The message of the Read_error that reading `text` with `read` throws ("" when none is thrown).
template <typename Read>
std::string error_of(Read&& read, const std::string& text)
{
  try
  {
    read(text);
  }
  catch(const Read_error& e)
  {
    return e.what();
  }
  return "";
}

std::string asc_error(const std::string& text) { return error_of([](const std::string& t) { asc(t); }, text); }

/// Whether two inputs are the same graph: same samples (position, radius, type, id) in the same
/// order, same edges, same roots.
template <typename K>
bool same_graph(const Centerline_input<K>& a, const Centerline_input<K>& b)
{
  const auto& g = a.graph;
  const auto& h = b.graph;
  if(num_vertices(g) != num_vertices(h) || num_edges(g) != num_edges(h) || a.roots != b.roots) return false;
  for(std::size_t v = 0; v < num_vertices(g); ++v)
    if(g[v].point != h[v].point || g[v].radius != h[v].radius || g[v].type != h[v].type || g[v].id != h[v].id)
      return false;
  for(auto e : boost::make_iterator_range(edges(g)))
    if(!edge(source(e, g), target(e, g), h).second) return false;
  return true;
}

const char* const asc_grammar =
  "; Neurolucida file, hand-written for the tests\n"                                         // 1
  "(Description \"a test\"\n"                                                                 // 2
  ")  ;  End of description\n"                                                                // 3
  "(ImageCoords Filename \"C:\\data\\x.jpg\" Merge 65535 65535 65535 0 Coords 0.1 0.1 0 0 0)\n"  // 4
  "(Sections S1 0 10 0 10 -1 1)\n"                                                            // 5
  "(\"CellBody\"\n"                                                                           // 6
  "  (Color Red)\n"                                                                           // 7
  "  (CellBody)\n"                                                                            // 8
  "  ( 1 0 0 1)\n"                                                                            // 9
  "  ( 0 1 0 1)\n"                                                                            // 10
  "  (-1 0 0 1)\n"                                                                            // 11
  "  ( 0 -1 0 1)\n"                                                                           // 12
  ")\n"                                                                                       // 13
  "(Dot (Color Green) (Name \"Marker 1\") (5 5 5 1) (6 6 6 1))\n"                             // 14
  "( (Color Cyan)\n"                                                                          // 15
  "  (Name \"axon 1\")\n"                                                                     // 16
  "  (Axon)\n"                                                                                // 17
  "  (0 2 0 1 S1)\n"                                                                          // 18
  "  (0 4 0 1)\n"                                                                             // 19
  "  (\n"                                                                                     // 20
  "    (1 5 0 0.8)\n"                                                                         // 21
  "    (2 6 0 0.8)\n"                                                                         // 22
  "    <(2.5 6.5 0 0.2)>\n"                                                                   // 23
  "    Normal\n"                                                                              // 24
  "  |\n"                                                                                     // 25
  "    (-1 5 0 0.8)\n"                                                                        // 26
  "    (FilledCircle (Color Red) (Name \"Marker 3\") (-1.5 5.5 0 0.5))\n"                     // 27
  "    (-2 6 0 0.8)\n"                                                                        // 28
  "    (\n"                                                                                   // 29
  "      (-2 8 0 0.6)\n"                                                                      // 30
  "      Incomplete\n"                                                                        // 31
  "    |\n"                                                                                   // 32
  "      (-4 6 0 0.6)\n"                                                                      // 33
  "      High\n"                                                                              // 34
  "    )\n"                                                                                   // 35
  "  )\n"                                                                                     // 36
  ")\n"                                                                                       // 37
  "( (Dendrite)\n"                                                                            // 38
  "  (Resolution 1)\n"                                                                        // 39
  "  (0 -2 0 1) (0 -4 0 1) (0 -6 0 1)\n"                                                      // 40
  "  Generated\n"                                                                             // 41
  ")\n"                                                                                       // 42
  "( (Apical) (2 0 0 2) (4 0 0 2) )\r\n"                                                      // 43
  "(\"Pia\" (Closed) (MBFObjectType 5) (10 10 0 1) (20 10 0 1))\n";                           // 44

} // namespace

TEMPLATE_TEST_CASE("ASC: soma contour, trees, nested branches; markers, spines, properties ignored with a count",
                   "[read_ASC]", Epick, SC)
{
  const auto in = asc<TestType>(asc_grammar);
  const auto& g = in.graph;
  CHECK(in.format == "asc");
  // The soma's 4 contour points become one vertex; 8 axon, 3 dendrite and 2 apical samples.
  REQUIRE(num_vertices(g) == 14);
  CHECK(num_edges(g) == 13);
  REQUIRE(in.roots.size() == 1);
  const std::size_t soma = in.roots.front();
  CHECK(g[soma].id == 1);
  CHECK(g[soma].type == 1);
  CHECK(g[soma].point == typename TestType::Point_3(0, 0, 0));
  CHECK(g[soma].radius == 1.0);  // a contour: the mean distance of its points to the centroid
  // Ids are the points' order in the file (contour points 1-4, axon 5-12, dendrite 13-15, apical 16-17).
  for(long long id : {5, 13, 16}) CHECK(adjacent(g, soma, vertex_with_id(g, id)));
  CHECK(g[vertex_with_id(g, 5)].point == typename TestType::Point_3(0, 2, 0));
  CHECK(g[vertex_with_id(g, 5)].radius == 0.5);
  const std::size_t fork = vertex_with_id(g, 6);  // (0 4 0): both sections of the branch start here
  CHECK(adjacent(g, fork, vertex_with_id(g, 7)));
  CHECK(adjacent(g, fork, vertex_with_id(g, 9)));
  const std::size_t inner = vertex_with_id(g, 10);  // (-2 6 0): the nested branch
  CHECK(adjacent(g, inner, vertex_with_id(g, 11)));
  CHECK(adjacent(g, inner, vertex_with_id(g, 12)));
  CHECK(g[vertex_with_id(g, 11)].radius == Approx(0.3));
  CHECK(degree(inner, g) == 3);
  for(long long id : {5, 8, 12}) CHECK(g[vertex_with_id(g, id)].type == 2);
  for(long long id : {13, 15}) CHECK(g[vertex_with_id(g, id)].type == 3);
  for(long long id : {16, 17}) CHECK(g[vertex_with_id(g, id)].type == 4);
  CHECK(adjacent(g, vertex_with_id(g, 13), vertex_with_id(g, 14)));  // three points on one line
  REQUIRE(in.warnings.size() == 1);
  CHECK(in.warnings[0] ==
        "ignored: 2 markers, 1 spine, 4 end-of-branch words (Normal, Incomplete, ...), 1 block of points without a "
        "neurite type (a contour or marker set), 9 property lists (Closed, Color, Description, ImageCoords, "
        "MBFObjectType, Name, ...)");
}

TEST_CASE("ASC: no soma, 'Cell Body', type filter, several contours", "[read_ASC]")
{
  SECTION("without a soma, each tree's first point is a root")
  {
    const auto in = asc("((Dendrite)(0 0 0 2)(0 5 0 2))\n((Axon)(0 0 1 2)(0 -5 1 2)(\n(1 -6 1 1)|(-1 -6 1 1)))");
    CHECK(num_vertices(in.graph) == 6);
    CHECK(in.roots.size() == 2);
    CHECK(in.warnings.empty());
  }
  SECTION("a tree that starts with a branch: both sections are roots")
  {
    const auto in = asc("( (Dendrite) ( (0 0 0 2) (0 5 0 2) | (0 0 1 2) (0 -5 1 2) ) )");
    CHECK(num_vertices(in.graph) == 4);
    CHECK(num_edges(in.graph) == 2);
    CHECK(in.roots.size() == 2);
  }
  SECTION("'Cell Body' in two words; --types keeps the soma of the kept trees")
  {
    const std::string text = "((Cell Body)(1 0 0 1)(0 1 0 1)(-1 0 0 1)(0 -1 0 1))\n"
                             "((Dendrite)(0 3 0 1)(0 6 0 1))\n((Axon)(0 -3 0 1)(0 -6 0 1))\n";
    CHECK(num_vertices(asc(text).graph) == 5);
    Read_options o;
    o.swc_types = {3};
    const auto in = asc(text, o);
    CHECK(num_vertices(in.graph) == 3);
    CHECK(in.graph[in.roots.at(0)].type == 1);
  }
  SECTION("two contours: two soma spheres, each tree on the nearest")
  {
    const auto in = asc("(\"CellBody\"(1 0 0 1)(0 1 0 1)(-1 0 0 1))\n(\"CellBody\"(21 0 0 1)(20 1 0 1)(19 0 0 1))\n"
                        "((Dendrite)(19 5 0 1)(19 8 0 1))\n((Dendrite)(1 5 0 1)(1 8 0 1))\n");
    REQUIRE(in.roots.size() == 2);
    CHECK(num_edges(in.graph) == 4);
    CHECK(has_warning(in.warnings, "2 soma contours"));
    const std::size_t first_tree = vertex_with_id(in.graph, 7);
    CHECK(in.graph[*adjacent_vertices(first_tree, in.graph).first].point.x() == Approx(20));
  }
  SECTION("a negative diameter is repaired on request")
  {
    Read_options o;
    o.repair_negative_radii = true;
    const auto in = asc("((Axon)(0 0 0 -2)(0 5 0 2))", o);
    CHECK(in.graph[0].radius == 1.0);
    CHECK(has_warning(in.warnings, "1 negative diameter(s) (first: line 1)"));
  }
}

TEST_CASE("ASC: what Neurolucida writes besides points: multi-line spines, text, RGB colours, Sections", "[read_ASC]")
{
  const auto in = asc(";\tV3 text file written for MicroBrightField products.\n"
                      "(Sections S1 \"slice_01\" 3 100 0\n S2 \"slice_02\" 103 100 0\n) ; End of Sections\n"
                      "( (Color White)\n  (Font \"MS Sans Serif\" 12)\n  (  7.5  -0.5  -4.0)\n  \"a note\"\n)  ;  End of text\n"
                      "(\"layer 1\"\n  (Color RGB (255, 251, 255))\n  (GUID \"0123ABCD\")\n  (  9 4 0 0.1)\n  ( 12 4 0 0.1)\n)\n"
                      "( (Color Magenta)\n  (Dendrite)\n  (  3.0  -1.0  150.0  1.0)  ; Root\n"
                      "  (  5.0  -2.0  150.0  1.0)  ; 1, R\n    <  (Class 4 \"none\")\n  (Color MediumGray)\n"
                      "  (Generated 0)\n(  5.5  -1.5  150.0  0.5)>  ; Spine\n  (  7.0  -3.0  150.0  1.0)  ; 2\n   Normal\n)\n");
  CHECK(num_vertices(in.graph) == 3);
  CHECK(num_edges(in.graph) == 2);
  REQUIRE(in.warnings.size() == 1);
  CHECK(in.warnings[0] ==
        "ignored: 1 spine, 1 end-of-branch word (Normal, Incomplete, ...), 2 blocks of points without a neurite type "
        "(contours or marker sets), 6 property lists (Color, Font, GUID, Sections)");
}

TEST_CASE("ASC: errors name file, line, column and problem", "[read_ASC][errors]")
{
  CHECK(asc_error("( (Axon)\n (0 0 0 1)\n") == "mem.asc:1:1: the '(' opened here is never closed (end of file reached)");
  CHECK(asc_error("( (Axon) (0 0 0 1) )\n)\n") == "mem.asc:2:1: ')' without a matching '('");
  CHECK(asc_error("( (Axon)\n (0 0 1)\n)") == "mem.asc:2:2: a point needs 4 numbers (x y z diameter), found 3");
  CHECK(asc_error("( (Axon)\n  (0 0 1 1 2)\n)") == "mem.asc:2:12: a point has 4 numbers (x y z diameter); this is a fifth");
  CHECK(asc_error("( (Axon) (0 0 1.2.3 1) )") == "mem.asc:1:15: z is not a number: '1.2.3'");
  CHECK(asc_error("( (Axon) (0 0 zz 1) )") == "mem.asc:1:15: 'zz' in a point: expected a number (x y z diameter)");
  CHECK(asc_error("( (Axon) (0 0 0 -1) )") == "mem.asc:1:10: negative diameter -1");
  CHECK(asc_error("( (Axon)\n (0 0 0 1)\n ( (1 1 0 1) | (-1 1 0 1) )\n (0 5 0 1)\n)") ==
        "mem.asc:4:2: a point after the branches of its section (a section ends where it branches)");
  CHECK(asc_error("(\"CellBody\"\n (0 0 0 1)\n ( (1 0 0 1) | (0 1 0 1) )\n)") ==
        "mem.asc:3:2: a CellBody contour cannot branch");
  CHECK(asc_error("( (Axon)\n (0 0 0 1)\n |\n (1 0 0 1)\n)") ==
        "mem.asc:3:2: '|' outside a branch (siblings are separated by '|' inside '( ... )')");
  CHECK(asc_error("( (Axon)\n (0 0 0 1)\n Incomplete\n (1 0 0 1)\n)") ==
        "mem.asc:4:2: 'Incomplete' must end its branch (expected ')' or '|' after it)");
  CHECK(asc_error("( (Axon)\n (0 0 0 1)\n Bogus\n)") ==
        "mem.asc:3:2: unexpected word 'Bogus' (expected a point, a branch, a marker, a property list or an end of "
        "branch such as Normal)");
  CHECK(asc_error("( (Axon) (0 0 0 1) { )") == "mem.asc:1:20: unexpected character '{'");
  CHECK(asc_error("(\"CellBody\n (0 0 0 1)\n)") == "mem.asc:1:2: the string opened here is never closed by '\"'");
  CHECK(asc_error("( (Axon) (0 0 0 1) <(1 1 1 1) )") == "mem.asc:1:20: the spine '<(' opened here is never closed by ')>'");
  CHECK(asc_error("( (0 0 0 1) (Axon) )") == "mem.asc:1:14: neurite type 'Axon' after the block's first point");
  CHECK(asc_error("( (Axon) (0 0 0 1) ( (Dendrite) (1 1 1 1) | (2 2 2 2) ) )") ==
        "mem.asc:1:23: neurite type 'Dendrite' inside a branch (it belongs at the start of a tree)");
  CHECK(asc_error("( (Axon) 5 )") == "mem.asc:1:10: number '5' outside a point '( ... )'");
  CHECK(asc_error("(1 2 3 4)") == "mem.asc:1:2: a point outside any tree or contour");
  CHECK(asc_error("(Description \"x\")\n(\"Pia\" (1 1 1 1) (2 2 2 2))") ==
        "mem.asc: no tree and no soma contour in the file (ignored: 1 block of points without a neurite type (a "
        "contour or marker set), 1 property list (Description))");
  CHECK(asc_error("") == "mem.asc: no tree and no soma contour in the file");
  std::string deep = "((Axon)(0 0 0 1)";
  for(int k = 0; k < 2100; ++k) deep += "((1 1 1 1)";
  CHECK(asc_error(deep) == "mem.asc:1:" + std::to_string(16 + 2000 * 10 + 1) + ": branches nested deeper than 2000");
  check_error([] { CGAL_tubes::IO::read_ASC<Epick>("no/such/file.asc"); }, "no/such/file.asc", 0, {"cannot open"});
}

TEST_CASE("ASC: 200 random trees written as ASC and as SWC read to the same graph", "[read_ASC][random]")
{
  for(unsigned seed = 1; seed <= 200; ++seed)
  {
    INFO("seed " << seed);
    const auto tree = fixtures::random_tree<Epick>(seed);
    morphology_writers::Tree_writer<Epick> w(tree, morphology_writers::soma_for_seed(seed));
    const std::string a = w.asc(), s = w.swc();
    const auto from_asc = asc(a);
    const auto from_swc = swc(s);
    CHECK(from_asc.warnings.size() == 1);  // the ImageCoords line and the Color lists
    REQUIRE(same_graph(from_asc, from_swc));
    // ... and the graph is the fixture's (plus the soma sphere and its edge).
    const std::size_t soma = seed % 2 == 1 ? 1 : 0;
    CHECK(num_vertices(from_asc.graph) == num_vertices(tree.graph) + soma);
    CHECK(num_edges(from_asc.graph) == num_edges(tree.graph) + soma);
  }
}

TEST_CASE("shared data: morph-tool's circle contour, ASC and its SWC twin, read to the same neuron", "[read_ASC][data]")
{
  const fs::path dir = fs::path(CGAL_TUBES_SHARED_DATA) / "swc";
  if(!fs::exists(dir / "morphtool_circle_contour.asc"))
  {
    WARN("shared data absent; skipped");
    return;
  }
  const auto a = CGAL_tubes::IO::read_ASC<Epick>((dir / "morphtool_circle_contour.asc").string());
  const auto s = CGAL_tubes::IO::read_SWC<Epick>((dir / "morphtool_circle_contour.swc").string());
  REQUIRE(num_vertices(a.graph) == 3);
  REQUIRE(num_vertices(s.graph) == 3);
  CHECK(num_edges(a.graph) == 2);
  CHECK(num_edges(s.graph) == 2);
  REQUIRE(a.roots.size() == 1);
  REQUIRE(s.roots.size() == 1);
  // The soma: a 200-point circle of radius 1 in the ASC, a 21-cylinder stack of it in the SWC
  // (morph-tool's conversion): the same sphere within the stack's sampling.
  const auto& sa = a.graph[a.roots[0]];
  const auto& ss = s.graph[s.roots[0]];
  CHECK(sa.type == 1);
  CHECK(ss.type == 1);
  CHECK(CGAL::squared_distance(sa.point, ss.point) < 1e-5);
  CHECK(sa.radius == Approx(1.0).margin(1e-9));
  CHECK(ss.radius == Approx(sa.radius).margin(1e-3));
  for(std::size_t v = 0; v < 3; ++v)
    if(v != a.roots[0])
    {
      CHECK(a.graph[v].type == 2);
      CHECK(a.graph[v].radius == 2.0);
      CHECK(a.graph[v].point == s.graph[v].point);
      CHECK(degree(v, a.graph) == degree(v, s.graph));
    }
}

// ------------------------------------------------------------------------------------------------
// Pajek
// ------------------------------------------------------------------------------------------------

namespace {

template <typename K = Epick>
Centerline_input<K> pajek(const std::string& text, const Read_options& o = {})
{
  std::istringstream in(text);
  return CGAL_tubes::IO::read_Pajek<K>(in, "mem.net", o);
}

std::string pajek_error(const std::string& text) { return error_of([](const std::string& t) { pajek(t); }, text); }

} // namespace

TEMPLATE_TEST_CASE("Pajek: positions and radii as VesselVio writes them, edges, arcs, edge lists, a cycle",
                   "[read_Pajek]", Epick, SC)
{
  const std::string text =
    "% a vessel network exported for the tests\n"  // 1
    "*Network vessels\n"                            // 2
    "*Vertices 5\n"                                 // 3
    "1 \"a\" pos \"[0 0 0]\" r 1.0\n"               // 4
    "2 \"b\" 10 0 0 r 0.8 ic Red\n"                 // 5
    "3 c 10 10 0 radius 0.7 ellipse\n"              // 6
    "4 \"d\" pos \"[0, 10, 0]\" diameter 1.2\n"     // 7
    "5 \"e\" 5 5 8\n"                               // 8: its radius comes from its edges
    "*Edges\n"                                      // 9
    "1 2 1.5\n"                                     // 10
    "2 3\n"                                         // 11
    "% comment\n"                                   // 12
    "3 4\n"                                         // 13
    "4 1\n"                                         // 14
    "*Arcs\n"                                       // 15
    "5 1 1 r 0.5\n"                                 // 16
    "1 5 1 r 0.4\n"                                 // 17: the same pair again
    "5 5\n"                                         // 18: a loop
    "*Edgeslist\n"                                  // 19
    "5 3 2\n"                                       // 20
    "*Partition parts\n"                            // 21
    "5\n1\n1\n2\n2\n2\n";
  const auto in = pajek<TestType>(text);
  const auto& g = in.graph;
  CHECK(in.format == "pajek");
  REQUIRE(num_vertices(g) == 5);
  CHECK(num_edges(g) == 7);  // the square 1-2-3-4, 5-1, 5-3, 5-2: three independent cycles
  CHECK(in.roots.empty());
  CHECK(g[0].point == typename TestType::Point_3(0, 0, 0));
  CHECK(g[1].point == typename TestType::Point_3(10, 0, 0));
  CHECK(g[2].point == typename TestType::Point_3(10, 10, 0));
  CHECK(g[3].point == typename TestType::Point_3(0, 10, 0));
  CHECK(g[4].point == typename TestType::Point_3(5, 5, 8));
  CHECK(g[0].radius == 1.0);
  CHECK(g[1].radius == 0.8);
  CHECK(g[2].radius == 0.7);
  CHECK(g[3].radius == 0.6);
  CHECK(g[4].radius == 0.5);  // the largest radius of its edges
  CHECK(g[4].id == 5);
  CHECK(adjacent(g, 3, 0));
  CHECK(adjacent(g, 4, 1));
  CHECK(adjacent(g, 4, 2));
  REQUIRE(in.warnings.size() == 4);
  CHECK(in.warnings[0] == "the network ends at *Partition on line 21; the rest of the file was ignored");
  CHECK(in.warnings[1] == "1 attribute(s) other than position and radius ignored");
  CHECK(in.warnings[2] == "1 edge(s) from a vertex to itself; skipped");
  CHECK(in.warnings[3] == "1 edge(s) given twice; kept once");
}

TEST_CASE("Pajek: errors name file, line and problem", "[read_Pajek][errors]")
{
  const std::string two = "*Vertices 2\n1 0 0 0 r 1\n2 1 0 0 r 1\n*Edges\n";
  CHECK(pajek_error("1 2\n") == "mem.net:1: a data line outside any section (a Pajek network starts with '*Vertices n')");
  CHECK(pajek_error("*Edges\n") == "mem.net:1: *Edges before the *Vertices line");
  CHECK(pajek_error("*Vertices x\n") == "mem.net:1: the vertex count is not a number: 'x'");
  CHECK(pajek_error("*Vertices 2\n3 0 0 0 r 1\n") == "mem.net:2: vertex id 3 outside 1..2 (the count of the *Vertices line)");
  CHECK(pajek_error("*Vertices 2\n1 0 0 0 r 1\n1 1 0 0 r 1\n") == "mem.net:3: vertex 1 given twice (first on line 2)");
  CHECK(pajek_error("*Vertices 1\n1 0 0 0 r big\n") == "mem.net:2: attribute 'r' is not a number: 'big'");
  CHECK(pajek_error("*Vertices 1\n1 \"a\" pos \"[1 2 3 4]\" r 1\n") ==
        "mem.net:2: attribute 'pos' needs 2 or 3 numbers, got '[1 2 3 4]'");
  CHECK(pajek_error("*Vertices 1\n1 0 0 0 r\n") == "mem.net:2: attribute 'r' without a value");
  CHECK(pajek_error("*Vertices 1\n1 \"a 0 0 0 r 1\n") == "mem.net:2: a '\"' that is not closed by '\"' on its line");
  CHECK(pajek_error("*Vertices 1\n1 0 0 0 r -1\n") == "mem.net:2: negative radius -1");
  Read_options repair;
  repair.repair_negative_radii = true;
  const auto repaired = pajek("*Vertices 1\n1 0 0 0 d -3\n", repair);
  CHECK(repaired.graph[0].radius == 1.5);
  CHECK(has_warning(repaired.warnings, "1 negative radius (first: line 2) replaced by the absolute value"));
  CHECK(pajek_error("*Vertices 1\n1 \"a\" 5 r 1\n") == "mem.net:2: vertex 1 has one coordinate (2 or 3 expected)");
  CHECK(pajek_error(two + "1 3\n") == "mem.net:5: edge names vertex 3, not in 1..2");
  CHECK(pajek_error(two + "1\n") == "mem.net:5: an edge line needs two vertex ids, found 1 field");
  CHECK(pajek_error("*Vertices 1\n1 0 0 0 r 1\n*Matrix\n") ==
        "mem.net:3: *Matrix sections are not supported (write the edges as *Edges lines)");
  CHECK(pajek_error("*Vertices 2\n1 0 0 0 r 1\n") == "mem.net:1: vertex 2 of the 2 announced has no line, so no position");
  CHECK(pajek_error("*Vertices 1\n1 \"a\" r 1\n") ==
        "mem.net:2: vertex 1 has no position (x y z after the label, or pos \"[x y z]\")");
  CHECK(pajek_error("*Vertices 2\n1 0 0 0\n2 1 0 0\n*Edges\n1 2\n") ==
        "mem.net:2: vertex 1 has no radius (an 'r' or 'radius' attribute on the vertex or on one of its edges)");
  CHECK(pajek_error("% only a comment\n") == "mem.net: no *Vertices line (not a Pajek network)");
  CHECK(pajek_error("*Vertices 1\n1 0 0 0 r 1\n*Vertices 1\n") == "mem.net:3: a second *Vertices line (the first is line 1)");
}

// ------------------------------------------------------------------------------------------------
// HDF5 morphologies
// ------------------------------------------------------------------------------------------------

#ifdef CGAL_TUBES_HAS_HDF5

namespace {

/// What the test writes as a MorphIO HDF5 file; the defaults are a valid version 1.1 neuron: a
/// 4-point soma contour, an axon that bifurcates (children repeat the fork point, MorphIO's
/// convention) and a dendrite.
struct H5_file
{
  std::vector<std::array<double, 4>> points = {
    {1, 0, 0, 1},  {0, 1, 0, 1},    {-1, 0, 0, 1},    {0, -1, 0, 1},                // 0-3 soma
    {0, 2, 0, 1},  {0, 4, 0, 1},                                                   // 4-5 axon
    {0, 4, 0, 0.8}, {1, 5, 0, 0.8}, {2, 6, 0, 0.8},                                // 6-8 first child
    {0, 4, 0, 0.8}, {-1, 5, 0, 0.8},                                               // 9-10 second child
    {0, -2, 0, 1}, {0, -4, 0, 1}};                                                 // 11-12 dendrite
  std::vector<std::array<int, 3>> structure = {{0, 1, -1}, {4, 2, 0}, {6, 2, 1}, {9, 2, 1}, {11, 3, 0}};
  int point_columns = 4;
  bool float32 = true;  // MorphIO writes float32; float64 keeps a test's doubles exact
  bool points_dataset = true, metadata = true, version_attribute = true, enum_family = false, v2_group = false;
  std::array<unsigned, 2> version{1, 1};
  int cell_family = 0;

  void write(const std::string& path) const
  {
    const hid_t f = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
    REQUIRE(f >= 0);
    if(points_dataset)
    {
      std::vector<double> p;
      for(const auto& r : points)
        for(int c = 0; c < point_columns; ++c) p.push_back(r[std::size_t(c)]);
      table(f, "points", float32 ? H5T_IEEE_F32LE : H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, points.size(), hsize_t(point_columns), p.data());
    }
    std::vector<int> s;
    for(const auto& r : structure) s.insert(s.end(), r.begin(), r.end());
    table(f, "structure", H5T_STD_I32LE, H5T_NATIVE_INT, structure.size(), 3, s.data());
    if(metadata) write_metadata(f);
    if(v2_group) H5Gclose(H5Gcreate2(f, "neuron1", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));
    H5Fclose(f);
  }

private:
  static void table(hid_t f, const char* name, hid_t file_type, hid_t memory_type, std::size_t rows, hsize_t columns,
                    const void* data)
  {
    const hsize_t dims[2] = {hsize_t(rows), columns};
    const hid_t space = H5Screate_simple(2, dims, nullptr);
    const hid_t d = H5Dcreate2(f, name, file_type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    if(rows > 0) H5Dwrite(d, memory_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data);
    H5Dclose(d);
    H5Sclose(space);
  }
  void write_metadata(hid_t f) const
  {
    const hid_t g = H5Gcreate2(f, "metadata", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    if(version_attribute)
    {
      const hsize_t two = 2;
      const hid_t space = H5Screate_simple(1, &two, nullptr);
      const hid_t a = H5Acreate2(g, "version", H5T_STD_U32LE, space, H5P_DEFAULT, H5P_DEFAULT);
      H5Awrite(a, H5T_NATIVE_UINT, version.data());
      H5Aclose(a);
      H5Sclose(space);
    }
    const hid_t scalar = H5Screate(H5S_SCALAR);
    hid_t type = H5Tcopy(H5T_STD_U32LE);
    hid_t memory = H5Tcopy(H5T_NATIVE_UINT);
    if(enum_family)  // MorphIO writes cell_family as an enumeration
    {
      H5Tclose(type);
      H5Tclose(memory);
      type = H5Tenum_create(H5T_NATIVE_INT);
      for(int v = 0; v < 3; ++v) H5Tenum_insert(type, v == 0 ? "NEURON" : v == 1 ? "GLIA" : "SPINE", &v);
      memory = H5Tcopy(type);
    }
    const hid_t a = H5Acreate2(g, "cell_family", type, scalar, H5P_DEFAULT, H5P_DEFAULT);
    H5Awrite(a, memory, &cell_family);
    H5Aclose(a);
    H5Tclose(type);
    H5Tclose(memory);
    H5Sclose(scalar);
    H5Gclose(g);
  }
};

std::string h5_error(const test_utilities::Temp_dir& dir, const H5_file& f)
{
  const std::string path = dir / "m.h5";
  f.write(path);
  return error_of([](const std::string& p) { CGAL_tubes::IO::read_HDF5_morphology<Epick>(p); }, path);
}

} // namespace

TEST_CASE("HDF5: MorphIO layout 1.0 to 1.3, soma, sections, repeated fork points", "[read_HDF5]")
{
  test_utilities::Temp_dir dir("h5");
  H5_file f;
  for(int variant = 0; variant < 3; ++variant)
  {
    INFO("variant " << variant);
    f.metadata = variant != 1;       // 1: version 1.0, no /metadata
    f.enum_family = variant == 2;    // 2: cell_family as MorphIO's enumeration, version 1.3
    if(variant == 2) f.version = {1, 3};
    const std::string path = dir / ("m" + std::to_string(variant) + ".h5");
    f.write(path);
    const auto in = CGAL_tubes::IO::read_centerline<Epick>(path);
    const auto& g = in.graph;
    CHECK(in.format == "h5");
    REQUIRE(num_vertices(g) == 8);  // the soma, 2 + 2 + 1 axon samples (repeats dropped), 2 dendrite
    CHECK(num_edges(g) == 7);
    REQUIRE(in.roots.size() == 1);
    const std::size_t soma = in.roots[0];
    CHECK(g[soma].id == 0);
    CHECK(g[soma].radius == 1.0);
    CHECK(g[soma].point == Epick::Point_3(0, 0, 0));
    CHECK(adjacent(g, soma, vertex_with_id(g, 4)));
    CHECK(adjacent(g, soma, vertex_with_id(g, 11)));
    const std::size_t fork = vertex_with_id(g, 5);
    CHECK(adjacent(g, fork, vertex_with_id(g, 7)));
    CHECK(adjacent(g, fork, vertex_with_id(g, 10)));
    CHECK(g[fork].radius == 0.5);  // the fork keeps the parent's radius
    CHECK(g[vertex_with_id(g, 8)].radius == Approx(0.4));
    CHECK(g[vertex_with_id(g, 12)].type == 3);
    CHECK(in.warnings.empty());
  }
  // The same neuron as ASC gives the same graph but for the ids.
  const auto a = asc("(\"CellBody\"(1 0 0 1)(0 1 0 1)(-1 0 0 1)(0 -1 0 1))\n"
                     "((Axon)(0 2 0 1)(0 4 0 1)((1 5 0 0.8)(2 6 0 0.8)|(-1 5 0 0.8)))\n((Dendrite)(0 -2 0 1)(0 -4 0 1))");
  const auto h = CGAL_tubes::IO::read_HDF5_morphology<Epick>(dir / "m0.h5");
  REQUIRE(num_vertices(a.graph) == num_vertices(h.graph));
  for(std::size_t v = 0; v < num_vertices(a.graph); ++v)
  {
    CHECK(a.graph[v].point == h.graph[v].point);
    CHECK(a.graph[v].radius == Approx(h.graph[v].radius));  // the file stores float32
    CHECK(degree(v, a.graph) == degree(v, h.graph));
  }
}

namespace {

/// The fixture tree as MorphIO would write it: the soma contour as section 0, then one section per
/// branch in depth-first order, each child's points led by its parent's last point.
H5_file h5_of_tree(const fixtures::Fixture<Epick>& tree, const morphology_writers::Soma_contour& soma)
{
  morphology_writers::Tree_writer<Epick> w(tree, soma);
  H5_file h;
  h.points.clear();
  h.structure.clear();
  h.float32 = false;
  if(soma.points > 0)
  {
    h.structure.push_back({0, 1, -1});
    for(std::size_t k = 0; k < soma.points; ++k) h.points.push_back(w.contour_point(k));
  }
  auto sample = [&](std::size_t v) {
    const auto& p = tree.graph[v].point;
    return std::array<double, 4>{p.x(), p.y(), p.z(), 2 * tree.graph[v].radius};
  };
  struct Todo { std::size_t start; int parent; };
  std::vector<Todo> stack{{0, soma.points > 0 ? 0 : -1}};
  while(!stack.empty())
  {
    const Todo t = stack.back();
    stack.pop_back();
    const int section = int(h.structure.size());
    h.structure.push_back({int(h.points.size()), 3, t.parent});
    if(t.parent >= 0 && !(soma.points > 0 && t.parent == 0)) h.points.push_back(sample(tree.parents[t.start]));
    std::size_t v = t.start;
    for(;;)
    {
      h.points.push_back(sample(v));
      if(w.children[v].size() != 1) break;
      v = w.children[v].front();
    }
    for(auto c = w.children[v].rbegin(); c != w.children[v].rend(); ++c) stack.push_back({*c, section});
  }
  return h;
}

} // namespace

TEST_CASE("HDF5: 50 random trees written as MorphIO would read to the SWC graph", "[read_HDF5][random]")
{
  test_utilities::Temp_dir dir("h5");
  for(unsigned seed = 1; seed <= 50; ++seed)
  {
    INFO("seed " << seed);
    const auto tree = fixtures::random_tree<Epick>(seed);
    const auto soma = morphology_writers::soma_for_seed(seed);
    const std::string path = dir / "tree.h5";
    h5_of_tree(tree, soma).write(path);
    const auto h = CGAL_tubes::IO::read_HDF5_morphology<Epick>(path);
    morphology_writers::Tree_writer<Epick> w(tree, soma);
    const auto s = swc(w.swc());
    REQUIRE(num_vertices(h.graph) == num_vertices(s.graph));
    REQUIRE(num_edges(h.graph) == num_edges(s.graph));
    CHECK(h.roots == s.roots);
    bool same = true;
    for(std::size_t v = 0; v < num_vertices(s.graph); ++v)
      same = same && h.graph[v].point == s.graph[v].point && h.graph[v].radius == s.graph[v].radius &&
             h.graph[v].type == s.graph[v].type;
    for(auto e : boost::make_iterator_range(edges(s.graph)))
      same = same && edge(source(e, s.graph), target(e, s.graph), h.graph).second;
    CHECK(same);
    CHECK(h.warnings.empty());
  }
}

TEST_CASE("HDF5: errors name file, dataset or row, and problem", "[read_HDF5][errors]")
{
  test_utilities::Temp_dir dir("h5");
  const std::string m = dir / "m.h5";
  H5_file f;
  f.points_dataset = false;
  CHECK(h5_error(dir, f) == m + ": /points: missing dataset (a MorphIO morphology has /points and /structure)");
  f = H5_file();
  f.point_columns = 3;
  CHECK(h5_error(dir, f) == m + ": /points: shape 13 x 3, expected n x 4");
  f = H5_file();
  f.structure[2][2] = 5;
  CHECK(h5_error(dir, f) == m + ": /structure row 2: parent section 5 of section 2 does not come before it");
  f = H5_file();
  f.structure[2][2] = -2;
  CHECK(h5_error(dir, f) == m + ": /structure row 2: parent section -2 of section 2 (-1 or an earlier section expected)");
  f = H5_file();
  f.structure[3][1] = 1;
  CHECK(h5_error(dir, f) == m + ": /structure row 3: a soma section (type 1) that is not the first section");
  f = H5_file();
  f.structure[2][0] = 9;
  CHECK(h5_error(dir, f) == m + ": /structure row 2: section 2 has no point (points 9 to 8 of 13)");
  f = H5_file();
  f.structure[4][1] = 0;
  CHECK(h5_error(dir, f) == m + ": /structure row 4: section type 0 (1 soma, 2 axon, 3 dendrite, ...)");
  f = H5_file();
  f.version = {2, 0};
  CHECK(h5_error(dir, f) == m + ": /metadata: unsupported version 2.0 (1.0 to 1.3 are read)");
  f = H5_file();
  f.version_attribute = false;
  CHECK(h5_error(dir, f) == m + ": /metadata: no 'version' attribute");
  f = H5_file();
  f.cell_family = 7;
  CHECK(h5_error(dir, f) == m + ": /metadata: attribute 'cell_family' is not 0 (neuron), 1 (glia) or 2 (spine)");
  f = H5_file();
  f.points[5][3] = -1;
  CHECK(h5_error(dir, f) == m + ": /points row 5: negative diameter -1");
  f = H5_file();
  f.points_dataset = false;
  f.v2_group = true;
  CHECK(h5_error(dir, f) == m + ": /neuron1: the old HDF5 v2 layout is not read (convert with `morph-tool convert`)");
  const std::string text = dir.write("text.h5", "not hdf5\n");
  CHECK(error_of([](const std::string& p) { CGAL_tubes::IO::read_HDF5_morphology<Epick>(p); }, text) ==
        text + ": not an HDF5 file");
}

#else

TEST_CASE("HDF5: a build without HDF5 names the converter", "[read_HDF5][errors]")
{
  check_error([] { CGAL_tubes::IO::read_centerline<Epick>("cell.h5"); }, "cell.h5", 0,
              {"this build has no HDF5 support", "morph-tool convert cell.h5 file.swc"});
}

#endif

TEST_CASE("read_centerline: .asc, .net and .pajek by extension", "[read_ASC][read_Pajek]")
{
  test_utilities::Temp_dir dir("formats");
  CHECK(CGAL_tubes::IO::read_centerline<Epick>(dir.write("n.ASC", "((Axon)(0 0 0 1)(0 5 0 1))")).format == "asc");
  const std::string net = "*Vertices 2\n1 0 0 0 r 1\n2 5 0 0 r 1\n*Edges\n1 2\n";
  CHECK(CGAL_tubes::IO::read_centerline<Epick>(dir.write("g.net", net)).format == "pajek");
  CHECK(CGAL_tubes::IO::read_centerline<Epick>(dir.write("g.pajek", net)).format == "pajek");
}
