// Copyright (c) 2026 CGAL_tubes developers.
// SPDX-License-Identifier: GPL-3.0-or-later

// Broken files for every centerline reader, table-driven: each case is a file as a broken tool,
// a truncated download or a hostile user would hand it over, and the Read_error it must give
// (the file, the line or element, the words of the problem). Together with the error cases of
// test_readers.cpp and test_readers_xml.cpp, every reader has at least 30 (doc/robustness.md).
// Readers only: no meshing header, so that the unit compiles fast.

#include "test_utilities.h"

#include <CGAL_tubes/IO/read_ASC.h>
#include <CGAL_tubes/IO/read_GXL.h>
#include <CGAL_tubes/IO/read_HDF5_morphology.h>
#include <CGAL_tubes/IO/read_Pajek.h>
#include <CGAL_tubes/IO/read_SWC.h>
#include <CGAL_tubes/IO/read_VMV.h>
#include <CGAL_tubes/IO/read_VTK_centerlines.h>
#include <CGAL_tubes/IO/read_graph_CSV.h>
#include <CGAL_tubes/IO/read_node_edge.h>
#include <CGAL_tubes/IO/read_volume.h>
#include <CGAL_tubes/IO/write_volume.h>

#include <CGAL/Simple_cartesian.h>

#include <catch2/catch.hpp>
#include <zlib.h>

#include <sys/wait.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <limits>
#include <functional>
#include <sstream>
#include <streambuf>
#include <string>
#include <vector>

#ifdef CGAL_TUBES_HAS_HDF5
#include <hdf5.h>
#endif

namespace {

using K = CGAL::Simple_cartesian<double>;
using CGAL_tubes::IO::Read_error;
using CGAL_tubes::IO::Read_options;

/// A broken input and the error it must give. `line` < 0: the format names an element instead
/// (XML, HDF5), which `words` then holds.
struct Case
{
  std::string what;   // the kind of damage, for the failure message
  std::string text;   // the (first) file
  long line;
  std::vector<std::string> words;
  std::string second = "";  // the second file of a pair (CSV, node/edge); empty: a valid one
  bool in_second = false;   // the error is in the second file
};

/// Reads `text` (and `second`) with the reader under test; throws what the reader throws.
using Reader = std::function<void(std::istream& first, std::istream& second, const Read_options&)>;

/// Checks one Read_error: the file, then the line, then every word of the problem.
void check_error(const Read_error& e, const std::string& file, long line, const std::vector<std::string>& words)
{
  const std::string w = e.what();
  INFO("what(): " << w);
  CHECK(e.file() == file);
  CHECK(w.compare(0, file.size(), file) == 0);
  if(line >= 0)
  {
    CHECK(e.line() == line);
    if(line > 0) CHECK(w.compare(0, file.size() + 1 + std::to_string(line).size() + 1,
                                 file + ":" + std::to_string(line) + ":") == 0);
  }
  for(const std::string& k : words) CHECK(w.find(k) != std::string::npos);
  // Printable: a binary file's bytes are quoted as \xNN, not copied into the terminal.
  CHECK(std::none_of(w.begin(), w.end(), [](char c) { return (c >= 0 && c < 32) || c == 127; }));
  CHECK(w.size() < 400);  // a message quotes a field, never a whole megabyte line
}

void run_cases(const std::vector<Case>& cases, const std::string& first_file, const std::string& second_file,
               const Reader& read, const Read_options& options = {})
{
  for(const Case& c : cases)
  {
    INFO("case: " << c.what);
    std::istringstream a(c.text), b(c.second);
    try
    {
      read(a, b, options);
      FAIL_CHECK("no Read_error thrown");
    }
    catch(const Read_error& e)
    {
      check_error(e, c.in_second ? second_file : first_file, c.line, c.words);
    }
  }
}

/// `prefix`, then `count` copies of `fill` produced on demand, never stored: a line of 10^8
/// characters that costs no memory unless the reader keeps it.
class Endless_streambuf : public std::streambuf
{
public:
  Endless_streambuf(std::string prefix, std::size_t count, char fill)
    : prefix_(std::move(prefix)), left_(count), fill_(fill)
  {
    setg(&prefix_[0], &prefix_[0], &prefix_[0] + prefix_.size());
  }
  std::size_t produced() const { return produced_; }

protected:
  int_type underflow() override
  {
    if(left_ == 0) return traits_type::eof();
    const std::size_t n = std::min(left_, sizeof buffer_);
    std::memset(buffer_, fill_, n);
    left_ -= n;
    produced_ += n;
    setg(buffer_, buffer_, buffer_ + n);
    return traits_type::to_int_type(buffer_[0]);
  }

private:
  std::string prefix_;
  std::size_t left_;
  char fill_;
  char buffer_[1 << 16];
  std::size_t produced_ = 0;
};

constexpr std::size_t hundred_million = 100000000;

/// Reads an endless line through `read` and checks the error; the reader must stop at the cap.
void check_endless(const std::string& prefix, char fill, const std::string& file, long line,
                   const std::vector<std::string>& words, const std::function<void(std::istream&)>& read)
{
  Endless_streambuf buf(prefix, hundred_million, fill);
  std::istream in(&buf);
  try
  {
    read(in);
    FAIL_CHECK("no Read_error thrown");
  }
  catch(const Read_error& e)
  {
    check_error(e, file, line, words);
  }
  CHECK(buf.produced() < hundred_million / 5);  // stopped at the cap, not after reading it all
}

const std::vector<std::string> too_long = {"line longer than the limit of 1048576 characters", "max_line_length"};

std::string utf16le(const std::string& s)
{
  std::string out = "\xFF\xFE";
  for(char c : s) out += c, out += '\0';
  return out;
}

const std::string junk = std::string("\x00\x01\x02\xff\xfe\x7f\x80 \x1b[31m\x00\xc3\x28", 16);

} // namespace

// ================================================================================================
// SWC

namespace {
const Reader swc_reader = [](std::istream& in, std::istream&, const Read_options& o) { CGAL_tubes::IO::read_SWC<K>(in, "b.swc", o); };
const std::string swc_root = "1 1 0 0 0 1 -1\n";
} // namespace

TEST_CASE("broken SWC files", "[broken][read_SWC]")
{
  run_cases({
    {"truncated last line", swc_root + "2 3 0 0", 2, {"missing fields", "found 4", "'z'"}},
    {"truncated in a number", swc_root + "2 3 0 0 1 1", 2, {"missing fields", "found 6", "'parent'"}},
    {"binary junk", junk, 1, {"missing fields"}},
    {"binary junk after samples", swc_root + junk + " 1 2 3 4 5 6\n", 2, {"field 'id'", "not a number"}},
    {"1e400", swc_root + "2 3 1e400 0 1 1 1\n", 2, {"field 'x'", "not a finite number", "'1e400'"}},
    {"1e308*10", swc_root + "2 3 0 0 1 1e309 1\n", 2, {"field 'radius'", "not a finite number"}},
    {"-1e400", swc_root + "2 3 0 -1e400 1 1 1\n", 2, {"field 'y'", "not a finite number"}},
    {"NaN radius", swc_root + "2 3 0 0 1 NaN 1\n", 2, {"field 'radius'", "not a finite number", "'NaN'"}},
    {"inf radius", swc_root + "2 3 0 0 1 inf 1\n", 2, {"field 'radius'", "not a finite number"}},
    {"-inf radius", swc_root + "2 3 0 0 1 -inf 1\n", 2, {"field 'radius'", "not a finite number"}},
    {"all radii zero", "1 3 0 0 0 0 -1\n2 3 0 0 1 0 1\n", 0, {"no sample has a positive radius"}},
    {"two-sample cycle", "1 3 0 0 0 1 2\n2 3 0 0 1 1 1\n", 1, {"cycle", "1 -> 2 -> 1"}},
    {"cycle behind a valid tree", swc_root + "2 3 0 0 1 1 1\n3 3 0 0 2 1 4\n4 3 0 0 3 1 3\n", 3, {"cycle", "3 -> 4 -> 3"}},
    {"parent id beyond 64 bits", swc_root + "2 3 0 0 1 1 99999999999999999999\n", 2, {"field 'parent'", "not an integer"}},
    {"missing parent 0", "1 3 0 0 0 1 0\n", 1, {"parent 0 of sample 1 does not exist"}},
    {"duplicate id 0", "0 1 0 0 0 1 -1\n0 3 0 0 1 1 0\n", 2, {"duplicate sample id 0", "first defined on line 1"}},
    {"duplicate id written 2.0", swc_root + "2 3 0 0 1 1 1\n2.0 3 0 0 2 1 1\n", 3, {"duplicate sample id 2"}},
    {"fractional id", "1.5 1 0 0 0 1 -1\n", 1, {"field 'id'", "not an integer"}},
    {"parent a word", swc_root + "2 3 0 0 1 1 root\n", 2, {"field 'parent'", "not a number", "'root'"}},
    {"type 1e400", "1 1e400 0 0 0 1 -1\n", 1, {"field 'type'", "not a finite number"}},
    {"comma separated", "1,1,0,0,0,1,-1\n", 1, {"missing fields", "found 1"}},
    {"hexadecimal", swc_root + "2 3 0x10 0 1 1 1\n", 2, {"field 'x'", "not a number", "'0x10'"}},
    {"UTF-16 (wrong byte order of a text file)", utf16le(swc_root), 1, {"not a number"}},
    {"CRLF blank lines only", "\r\n\r\n  \r\n", 0, {"no SWC sample"}},
    {"comment marker only", "#", 0, {"no SWC sample"}},
    {"negative zero id then negative id", "-0 1 0 0 0 1 -1\n-1 3 0 0 1 1 0\n", 2, {"negative sample id -1"}},
  }, "b.swc", "", swc_reader);

  check_endless(swc_root, '7', "b.swc", 2, too_long, [](std::istream& in) { CGAL_tubes::IO::read_SWC<K>(in, "b.swc"); });
  check_endless(swc_root + "2 3 0 0 1 1 1 # ", 'x', "b.swc", 2, too_long,
                [](std::istream& in) { CGAL_tubes::IO::read_SWC<K>(in, "b.swc"); });
  Read_options cap;
  cap.max_samples = 2;
  run_cases({{"more samples than max_samples", swc_root + "2 3 0 0 1 1 1\n3 3 0 0 2 1 2\n", 3,
              {"more than 2 samples", "max_samples", "--max-samples"}}}, "b.swc", "", swc_reader, cap);
  Read_options bytes;
  bytes.max_input_bytes = 20;
  run_cases({{"more bytes than max_input_bytes", swc_root + "2 3 0 0 1 1 1\n", 2,
              {"larger than the limit of 20 bytes", "max_input_bytes", "--max-input-bytes"}}}, "b.swc", "", swc_reader, bytes);
}

// ================================================================================================
// VMV

namespace {
const Reader vmv_reader = [](std::istream& in, std::istream&, const Read_options& o) { CGAL_tubes::IO::read_VMV<K>(in, "b.vmv", o); };
// Lines 1-5, vertices on 6-7, lists end on 8-11.
const std::string vmv_head = "$PARAM_BEGIN\n$NUM_VERTS 2\n$NUM_STRANDS 1\n$PARAM_END\n$VERT_LIST_BEGIN\n";
const std::string vmv_v1 = "1 0 0 0 1\n";
const std::string vmv_tail = "$VERT_LIST_END\n$STRANDS_LIST_BEGIN\n1 1 2\n$STRANDS_LIST_END\n";
std::string vmv_with(const std::string& v2, const std::string& strand = "1 1 2")
{
  return vmv_head + vmv_v1 + v2 + "\n$VERT_LIST_END\n$STRANDS_LIST_BEGIN\n" + strand + "\n$STRANDS_LIST_END\n";
}
} // namespace

TEST_CASE("broken VMV files", "[broken][read_VMV]")
{
  run_cases({
    {"0-byte file", "", 0, {"no $PARAM_BEGIN"}},
    {"only comments", "# written by hand\n# nothing else\n", 0, {"no $PARAM_BEGIN"}},
    {"binary junk", junk, 1, {"'\\x00\\x01\\x02\\xff", "outside any $..._BEGIN/$..._END block"}},
    {"truncated vertex line", vmv_head + vmv_v1 + "2 0 0", 7, {"needs 5 fields", "found 3"}},
    {"truncated inside the strands", vmv_head + vmv_v1 + "2 0 0 1 1\n$VERT_LIST_END\n$STRANDS_LIST_BEGIN\n1 1", 9,
     {"not closed"}},
    {"1e400", vmv_with("2 0 1e400 1 1"), 7, {"y is not a finite number"}},
    {"1e308*10 radius", vmv_with("2 0 0 1 1e309"), 7, {"radius is not a finite number"}},
    {"NaN radius", vmv_with("2 0 0 1 nan"), 7, {"radius is not a finite number"}},
    {"inf radius", vmv_with("2 0 0 1 inf"), 7, {"radius is not a finite number"}},
    {"NUM_VERTS a word", "$PARAM_BEGIN\n$NUM_VERTS two\n", 2, {"NUM_VERTS", "not a number", "'two'"}},
    {"NUM_VERTS negative", "$PARAM_BEGIN\n$NUM_VERTS -2\n$NUM_STRANDS 1\n$PARAM_END\n", 2, {"NUM_VERTS", "negative"}},
    {"NUM_VERTS huge", "$PARAM_BEGIN\n$NUM_VERTS 99999999999999\n$NUM_STRANDS 1\n$PARAM_END\n$VERT_LIST_BEGIN\n" + vmv_v1 +
                         "$VERT_LIST_END\n", 7, {"NUM_VERTS is 99999999999999 (line 2)", "1 vertices"}},
    {"strand names vertex 0", vmv_with("2 0 0 1 1", "1 0 2"), 10, {"vertex 0", "out of the vertex list", "1..2"}},
    {"strand names vertex -1", vmv_with("2 0 0 1 1", "1 1 -1"), 10, {"vertex -1", "out of the vertex list"}},
    {"strand without vertex", vmv_with("2 0 0 1 1", "1"), 10, {"strand 1", "no vertex"}},
    {"negative vertex index", vmv_with("-2 0 0 1 1", "1 1 -2"), 7, {"vertex index", "negative"}},
    {"fractional strand entry", vmv_with("2 0 0 1 1", "1 1 1.5"), 10, {"vertex index 2 of the strand", "not an integer"}},
    {"vertex index a word", vmv_with("b 0 0 1 1"), 7, {"vertex index", "not a number"}},
    {"UTF-16 (wrong byte order)", utf16le(vmv_head), 1, {"'\\xff\\xfe$", "outside any"}},
    {"vertex list never closed", vmv_head + vmv_v1, 5, {"not closed"}},
  }, "b.vmv", "", vmv_reader);
  check_endless(vmv_head, '1', "b.vmv", 6, too_long, [](std::istream& in) { CGAL_tubes::IO::read_VMV<K>(in, "b.vmv"); });
  Read_options cap;
  cap.max_samples = 1;
  run_cases({{"more samples than max_samples", vmv_with("2 0 0 1 1"), 0, {"more than 1 samples", "--max-samples"}}},
            "b.vmv", "", vmv_reader, cap);
}

// ================================================================================================
// CSV pair

namespace {
const Reader csv_reader = [](std::istream& n, std::istream& e, const Read_options& o) {
  CGAL_tubes::IO::read_graph_CSV<K>(n, e, "v.csv", "e.csv", o);
};
const std::string csv_nodes = "id;x;y;z\n0;0;0;0\n1;0;0;1\n";
const std::string csv_edges = "node1id;node2id;radius\n0;1;1\n";
Case nodes_case(std::string what, std::string nodes, long line, std::vector<std::string> words)
{
  return {std::move(what), std::move(nodes), line, std::move(words), csv_edges, false};
}
Case edges_case(std::string what, std::string edges, long line, std::vector<std::string> words)
{
  return {std::move(what), csv_nodes, line, std::move(words), std::move(edges), true};
}
} // namespace

TEST_CASE("broken CSV pairs", "[broken][read_graph_CSV]")
{
  run_cases({
    nodes_case("0-byte vertex file", "", 0, {"empty", "no header"}),
    edges_case("0-byte edge file", "", 0, {"empty", "no header"}),
    nodes_case("header only", "id;x;y;z\n", 0, {"no node row"}),
    nodes_case("truncated row", "id;x;y;z\n0;0;0;0\n1;0", 3, {"missing field 'y'"}),
    nodes_case("binary junk", "id;x;y;z\n" + junk + ";0;0;0\n", 2, {"field 'id'", "not a number"}),
    nodes_case("binary junk header", junk + "\n", 1, {"no separator"}),
    nodes_case("1e400", "id;x;y;z\n0;0;0;0\n1;1e400;0;1\n", 3, {"field 'x'", "not a finite number"}),
    edges_case("1e308*10 radius", "node1id;node2id;radius\n0;1;1e309\n", 2, {"field 'radius'", "not a finite number"}),
    edges_case("NaN radius", "node1id;node2id;radius\n0;1;nan\n", 2, {"field 'radius'", "not a finite number"}),
    edges_case("inf radius", "node1id;node2id;radius\n0;1;inf\n", 2, {"field 'radius'", "not a finite number"}),
    edges_case("edge end a word", "node1id;node2id;radius\n0;one;1\n", 2, {"node2id", "not a number"}),
    edges_case("truncated edge row", "node1id;node2id;radius\n0;1;1\n1", 3, {"missing field"}),
    edges_case("edge to a negative id", "node1id;node2id;radius\n0;-1;1\n", 2, {"unknown node id -1"}),
    nodes_case("duplicate id written 1.0", "id;x;y;z\n0;0;0;0\n1;0;0;1\n1.0;0;0;2\n", 4, {"duplicate node id 1", "first on line 3"}),
    nodes_case("id beyond 64 bits", "id;x;y;z\n99999999999999999999;0;0;0\n", 2, {"field 'id'", "not an integer"}),
    nodes_case("rows with another separator", "id;x;y;z\n0,0,0,0\n", 2, {"field 'id' is not a number", "'0,0,0,0'"}),
    nodes_case("UTF-16 (wrong byte order)", utf16le(csv_nodes), 1, {"no x column"}),
    {"all radii zero", csv_nodes, 0, {"no sample has a positive radius"}, "node1id;node2id;radius\n0;1;0\n", false},
    edges_case("negative diameter", "node1id;node2id;diameter\n0;1;-2\n", 2, {"negative radius", "'diameter'"}),
  }, "v.csv", "e.csv", csv_reader);
  check_endless("id;x;y;z\n", '0', "v.csv", 2, too_long, [](std::istream& in) {
    std::istringstream e(csv_edges);
    CGAL_tubes::IO::read_graph_CSV<K>(in, e, "v.csv", "e.csv");
  });
  check_endless("node1id;node2id;radius\n", ';', "e.csv", 2, too_long, [](std::istream& in) {
    std::istringstream n(csv_nodes);
    CGAL_tubes::IO::read_graph_CSV<K>(n, in, "v.csv", "e.csv");
  });
  Read_options cap;
  cap.max_samples = 1;
  run_cases({nodes_case("more samples than max_samples", csv_nodes, 0, {"more than 1 samples", "--max-samples"})},
            "v.csv", "e.csv", csv_reader, cap);
}

// ================================================================================================
// node / edge pair

namespace {
const Reader node_edge_reader = [](std::istream& n, std::istream& e, const Read_options& o) {
  CGAL_tubes::IO::read_node_edge<K>(n, e, "t.node", "t.edge", o);
};
const std::string ne_nodes = "2 3 1 0\n1 0 0 0 1\n2 0 0 1 1\n";
const std::string ne_edges = "1 0\n1 1 2\n";
Case node_case(std::string what, std::string nodes, long line, std::vector<std::string> words)
{
  return {std::move(what), std::move(nodes), line, std::move(words), ne_edges, false};
}
Case edge_case(std::string what, std::string edges, long line, std::vector<std::string> words)
{
  return {std::move(what), ne_nodes, line, std::move(words), std::move(edges), true};
}
} // namespace

TEST_CASE("broken node/edge pairs", "[broken][read_node_edge]")
{
  run_cases({
    node_case("0-byte node file", "", 0, {"no header line"}),
    edge_case("0-byte edge file", "", 0, {"no header line"}),
    node_case("only comments", "# nodes\n# none\n", 0, {"no header line"}),
    node_case("header with one field", "2\n", 1, {"no node attribute, so no radius"}),
    node_case("dimension 4", "2 4 1 0\n1 0 0 0 0 1\n2 0 0 1 0 1\n", 1, {"dimension 4", "2 or 3"}),
    node_case("negative node count", "-1 3 1 0\n", 1, {"node count", "negative"}),
    node_case("huge node count", "99999999999999 3 1 0\n1 0 0 0 1\n", 1, {"announces 99999999999999 nodes", "has 1"}),
    node_case("node count a word", "two 3 1 0\n", 1, {"not a number", "'two'"}),
    node_case("truncated node line", "2 3 1 0\n1 0 0 0 1\n2 0 0", 3, {"needs at least 5 fields", "found 3"}),
    node_case("binary junk", "2 3 1 0\n" + junk + "\n", 2, {"a node line needs at least 5 fields", "found 2"}),
    node_case("1e400", "2 3 1 0\n1 0 0 0 1\n2 0 1e400 1 1\n", 3, {"y is not a finite number"}),
    node_case("1e308*10 radius", "2 3 1 0\n1 0 0 0 1\n2 0 0 1 1e309\n", 3, {"radius", "not a finite number"}),
    node_case("NaN radius", "2 3 1 0\n1 0 0 0 1\n2 0 0 1 nan\n", 3, {"radius", "not a finite number"}),
    node_case("inf radius", "2 3 1 0\n1 0 0 0 1\n2 0 0 1 inf\n", 3, {"radius", "not a finite number"}),
    node_case("fractional node index", "2 3 1 0\n1 0 0 0 1\n2.5 0 0 1 1\n", 3, {"not an integer"}),
    node_case("node index beyond 64 bits", "2 3 1 0\n1 0 0 0 1\n99999999999999999999 0 0 1 1\n", 3, {"not an integer"}),
    node_case("more node lines than announced", "1 3 1 0\n1 0 0 0 1\n2 0 0 1 1\n", 3, {"more node lines than the 1 announced on line 1"}),
    node_case("all radii zero", "2 3 1 0\n1 0 0 0 0\n2 0 0 1 0\n", 0, {"no sample has a positive radius"}),
    edge_case("edge count a word", "one 0\n1 1 2\n", 1, {"not a number"}),
    edge_case("negative edge count", "-1 0\n", 1, {"edge count", "negative"}),
    edge_case("truncated edge line", "1 0\n1 1", 2, {"needs 3 fields", "found 2"}),
    edge_case("edge to a negative index", "1 0\n1 1 -2\n", 2, {"unknown node index -2"}),
    edge_case("edge to node 0 of a 1-based file", "1 0\n1 0 2\n", 2, {"unknown node index 0"}),
    edge_case("edge index a word", "1 0\n1 a 2\n", 2, {"not a number"}),
    edge_case("more edge lines than announced", "1 0\n1 1 2\n2 2 1\n", 3, {"more edge lines than the 1 announced on line 1"}),
    node_case("UTF-16 (wrong byte order)", utf16le(ne_nodes), 1, {"not a number"}),
  }, "t.node", "t.edge", node_edge_reader);
  check_endless("2 3 1 0\n", '5', "t.node", 2, too_long, [](std::istream& in) {
    std::istringstream e(ne_edges);
    CGAL_tubes::IO::read_node_edge<K>(in, e, "t.node", "t.edge");
  });
  Read_options cap;
  cap.max_samples = 1;
  run_cases({node_case("more samples than max_samples", ne_nodes, 0, {"more than 1 samples", "--max-samples"})},
            "t.node", "t.edge", node_edge_reader, cap);
}

// ================================================================================================
// Pajek

namespace {
const Reader pajek_reader = [](std::istream& in, std::istream&, const Read_options& o) { CGAL_tubes::IO::read_Pajek<K>(in, "b.net", o); };
const std::string pajek_two = "*Vertices 2\n1 0 0 0 r 1\n";
} // namespace

TEST_CASE("broken Pajek files", "[broken][read_Pajek]")
{
  run_cases({
    {"0-byte file", "", 0, {"no *Vertices line"}},
    {"binary junk", junk, 1, {"outside any section"}},
    {"negative vertex count", "*Vertices -1\n", 1, {"vertex count", "negative"}},
    {"huge vertex count", "*Vertices 99999999999999\n1 0 0 0 r 1\n", 1, {"vertex count 99999999999999", "max_samples"}},
    // Just under the cap: refused at the end, without a table of 10^7 vertices (fuzz finding, session 9).
    {"count under the cap, one line", "*Vertices 9999999\n9999999 0 0 0 r 1\n", 1, {"vertex 1 of the 9999999 announced has no line"}},
    {"vertex ids in any order, one missing", "*Vertices 3\n3 0 0 0 r 1\n1 1 0 0 r 1\n", 1, {"vertex 2 of the 3 announced has no line"}},
    {"1e400 coordinate", pajek_two + "2 b 1e400 0 0 r 1\n", 3, {"x of vertex 2 is not a finite number: '1e400'"}},
    {"NaN coordinate", pajek_two + "2 b 0 nan 0 r 1\n", 3, {"y of vertex 2 is not a finite number: 'nan'"}},
    {"1e308*10 radius", pajek_two + "2 1 0 0 r 1e309\n", 3, {"attribute 'r'", "not a finite number"}},
    {"NaN radius", pajek_two + "2 1 0 0 r nan\n", 3, {"attribute 'r'", "not a finite number"}},
    {"inf radius", pajek_two + "2 1 0 0 r inf\n", 3, {"attribute 'r'", "not a finite number"}},
    {"edge id a word", pajek_two + "2 1 0 0 r 1\n*Edges\n1 two\n", 5, {"not a number", "'two'"}},
    {"edge to vertex 0", pajek_two + "2 1 0 0 r 1\n*Edges\n0 1\n", 5, {"vertex 0, not in 1..2"}},
    {"truncated vertex line", pajek_two + "2 1", 3, {"vertex 2 has one coordinate"}},
    {"UTF-16 (wrong byte order)", utf16le(pajek_two), 1, {"outside any section"}},
    {"all radii zero", "*Vertices 2\n1 0 0 0 r 0\n2 1 0 0 r 0\n*Edges\n1 2\n", 0, {"no sample has a positive radius"}},
  }, "b.net", "", pajek_reader);
  check_endless(pajek_two, '0', "b.net", 3, too_long, [](std::istream& in) { CGAL_tubes::IO::read_Pajek<K>(in, "b.net"); });
  Read_options cap;
  cap.max_samples = 1;
  run_cases({{"more samples than max_samples", pajek_two + "2 1 0 0 r 1\n", 1, {"vertex count 2 is more than the limit of 1 samples", "--max-samples"}}},
            "b.net", "", pajek_reader, cap);
}

// ================================================================================================
// Neurolucida ASC

namespace {
const Reader asc_reader = [](std::istream& in, std::istream&, const Read_options& o) { CGAL_tubes::IO::read_ASC<K>(in, "b.asc", o); };
} // namespace

TEST_CASE("broken Neurolucida ASC files", "[broken][read_ASC]")
{
  run_cases({
    {"binary junk", junk, 1, {"unexpected character"}},
    {"1e400 coordinate", "( (Axon) (0 0 0 1) (1e400 0 0 1) )", 1, {"x is not a finite number"}},
    {"1e308*10 diameter", "( (Axon) (0 0 0 1) (0 0 1 1e309) )", 1, {"diameter is not a finite number"}},
    {"NaN diameter", "( (Axon) (0 0 0 1) (0 0 1 nan) )", 1, {"the diameter is not a finite number: 'nan'"}},
    {"inf diameter", "( (Axon) (0 0 0 1) (0 0 1 inf) )", 1, {"the diameter is not a finite number: 'inf'"}},
    {"NaN coordinate", "( (Axon) (0 0 0 1) (NaN 0 1 1) )", 1, {"x is not a finite number: 'NaN'"}},
    {"1e400 in the first point", "( (Dendrite)\n (0 0 0 1e400) )", 2, {"the diameter is not a finite number: '1e400'"}},
    {"truncated in a point", "( (Axon)\n (0 0 0 1)\n (0 0", 3, {"the '(' of this point is never closed (end of file reached)"}},
    {"only comments", "; Neurolucida\n; nothing\n", 0, {"no tree and no soma contour"}},
    {"UTF-16 (wrong byte order)", utf16le("( (Axon) (0 0 0 1) )"), 1, {"unexpected character"}},
    {"all diameters zero", "( (Axon) (0 0 0 0) (0 0 1 0) )", 0, {"no sample has a positive radius"}},
  }, "b.asc", "", asc_reader);
  check_endless("( (Axon)\n (0 0 0 1)\n (", '1', "b.asc", 3, too_long,
                [](std::istream& in) { CGAL_tubes::IO::read_ASC<K>(in, "b.asc"); });
  Read_options cap;
  cap.max_samples = 1;
  run_cases({{"more samples than max_samples", "( (Axon) (0 0 0 1) (0 0 1 1) )", 0, {"more than 1 samples", "--max-samples"}}},
            "b.asc", "", asc_reader, cap);
}

// ================================================================================================
// VTK XML (.vtp, .vtu): ascii, base64 binary, zlib

namespace {
const Reader vtk_reader = [](std::istream& in, std::istream&, const Read_options& o) {
  CGAL_tubes::IO::read_VTK_centerlines<K>(in, "b.vtp", o);
};

std::string base64_of(const std::string& in)
{
  static const char* t = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  for(std::size_t i = 0; i < in.size(); i += 3)
  {
    const std::size_t n = std::min<std::size_t>(3, in.size() - i);
    std::uint32_t v = 0;
    for(std::size_t k = 0; k < 3; ++k) v = (v << 8) | (k < n ? std::uint8_t(in[i + k]) : 0u);
    for(std::size_t k = 0; k < 4; ++k) out += k <= n ? t[(v >> (18 - 6 * k)) & 63] : '=';
  }
  return out;
}
template <typename T>
std::string raw(const std::vector<T>& v, bool big_endian = false)
{
  std::string s(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
  if(big_endian)
    for(std::size_t i = 0; i < s.size(); i += sizeof(T)) std::reverse(s.begin() + long(i), s.begin() + long(i + sizeof(T)));
  return s;
}
std::string u32(std::uint32_t v) { return raw(std::vector<std::uint32_t>{v}); }
/// VTK's uncompressed binary: base64 of (byte count, data).
std::string binary(const std::string& data) { return base64_of(u32(std::uint32_t(data.size())) + data); }
/// VTK's zlib binary, one block: base64 of the header, then base64 of the compressed block.
std::string zlib_binary(const std::string& data)
{
  uLongf n = compressBound(uLong(data.size()));
  std::string z(n, '\0');
  compress2(reinterpret_cast<Bytef*>(&z[0]), &n, reinterpret_cast<const Bytef*>(data.data()), uLong(data.size()), 6);
  z.resize(n);
  return base64_of(u32(1) + u32(std::uint32_t(data.size())) + u32(std::uint32_t(data.size())) + u32(std::uint32_t(z.size()))) +
         base64_of(z);
}

struct Vtp
{
  std::string points = "<DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">0 0 0 0 0 1 0 0 2</DataArray>";
  std::string radius = "<DataArray type=\"Float64\" Name=\"Radius\" format=\"ascii\">1 1 1</DataArray>";
  std::string connectivity = "<DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">0 1 2</DataArray>";
  std::string offsets = "<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">3</DataArray>";
  std::string root = "type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt32\"";
  std::string piece = "NumberOfPoints=\"3\" NumberOfLines=\"1\"";
  std::string text() const
  {
    return "<?xml version=\"1.0\"?>\n<VTKFile " + root + ">\n<PolyData>\n<Piece " + piece + ">\n<PointData>\n" + radius +
           "\n</PointData>\n<Points>\n" + points + "\n</Points>\n<Lines>\n" + connectivity + "\n" + offsets +
           "\n</Lines>\n</Piece>\n</PolyData>\n</VTKFile>\n";
  }
};
std::string array(const std::string& type, const std::string& name, int components, const std::string& format,
                  const std::string& body)
{
  return "<DataArray type=\"" + type + "\"" + (name.empty() ? "" : " Name=\"" + name + "\"") +
         " NumberOfComponents=\"" + std::to_string(components) + "\" format=\"" + format + "\">" + body + "</DataArray>";
}
const std::vector<double> three_points = {0, 0, 0, 0, 0, 1, 0, 0, 2};
Vtp vtp_with(std::string Vtp::*member, const std::string& value)
{
  Vtp v;
  v.*member = value;
  return v;
}
Case vtp_case(std::string what, const Vtp& v, std::vector<std::string> words) { return {std::move(what), v.text(), -1, std::move(words)}; }

const std::string radius_element = "DataArray[Name=\"Radius\"]";
const std::string points_element = "Points/DataArray";
} // namespace

TEST_CASE("broken VTK XML files", "[broken][vtk]")
{
  const std::string good = Vtp().text();
  {
    std::istringstream in(good);
    CHECK(num_vertices(CGAL_tubes::IO::read_VTK_centerlines<K>(in, "b.vtp").graph) == 3);  // the base is valid
  }
  std::string bin_points = array("Float64", "", 3, "binary", binary(raw(three_points)));
  std::string zlib_points = array("Float64", "", 3, "binary", zlib_binary(raw(three_points)));
  {
    Vtp v = vtp_with(&Vtp::points, zlib_points);
    v.root += " compressor=\"vtkZLibDataCompressor\"";
    std::istringstream in(v.text());
    CHECK(num_vertices(CGAL_tubes::IO::read_VTK_centerlines<K>(in, "b.vtp").graph) == 3);
  }
  Vtp zlib_root;
  zlib_root.root += " compressor=\"vtkZLibDataCompressor\"";
  std::string corrupt_block = zlib_points;
  {
    const std::size_t at = corrupt_block.find('>') + 1 + 24 + 4;  // inside the compressed block's base64
    corrupt_block[at] = corrupt_block[at] == 'A' ? 'B' : 'A';
    corrupt_block[at + 1] = corrupt_block[at + 1] == 'A' ? 'B' : 'A';
  }
  Vtp zlib_corrupt = zlib_root;
  zlib_corrupt.points = corrupt_block;
  Vtp zlib_uncompressed = zlib_root;
  zlib_uncompressed.points = bin_points;
  std::string truncated_b64 = bin_points;
  truncated_b64.erase(truncated_b64.find("</DataArray>") - 5, 5);
  std::string bad_b64 = bin_points;
  bad_b64[bad_b64.find('>') + 3] = '!';
  Vtp big_endian_data = vtp_with(&Vtp::points, array("Float64", "", 3, "binary",
                                                     base64_of(u32(72) + raw(three_points, true))));
  Vtp wrong_order = vtp_with(&Vtp::points, array("Int64", "", 3, "binary", binary(raw(std::vector<std::int64_t>{
                                                  0, 0, 0, 0, 0, 1, 0, 0, 2}))));
  wrong_order.root = "type=\"PolyData\" version=\"1.0\" byte_order=\"BigEndian\" header_type=\"UInt32\"";
  run_cases({
    {"0-byte file", "", 1, {"malformed XML", "No document element"}},
    {"only a comment", "<!-- nothing -->\n", 2, {"malformed XML", "No document element"}},
    {"truncated file", good.substr(0, good.size() / 2), -1, {"malformed XML"}},
    {"binary junk", junk, -1, {"malformed XML"}},
    vtp_case("1e400 coordinate", vtp_with(&Vtp::points, array("Float64", "", 3, "ascii", "0 0 0 0 0 1e400 0 0 2")),
             {points_element, "point 1 has a non-finite coordinate"}),
    vtp_case("1e308*10 radius", vtp_with(&Vtp::radius, array("Float64", "Radius", 1, "ascii", "1 1e309 1")), {radius_element, "radius of point 1", "not finite"}),
    vtp_case("NaN radius", vtp_with(&Vtp::radius, array("Float64", "Radius", 1, "ascii", "1 nan 1")), {radius_element, "point 1", "not finite"}),
    vtp_case("inf radius", vtp_with(&Vtp::radius, array("Float64", "Radius", 1, "ascii", "1 1 inf")), {radius_element, "point 2", "not finite"}),
    vtp_case("base64 cut short", vtp_with(&Vtp::points, truncated_b64), {points_element, "base64"}),
    vtp_case("bad base64 character", vtp_with(&Vtp::points, bad_b64), {points_element, "bad base64 character '!'"}),
    vtp_case("corrupt zlib block", zlib_corrupt, {points_element, "zlib failure"}),
    vtp_case("uncompressed data in a compressed file", zlib_uncompressed, {points_element, "base64 data ends early"}),
    vtp_case("big-endian data read as little-endian", big_endian_data, {points_element, "subnormal", "byte_order", "LittleEndian"}),
    vtp_case("little-endian connectivity read as big-endian", wrong_order, {}),
    vtp_case("unknown byte order", vtp_with(&Vtp::root, "type=\"PolyData\" byte_order=\"MiddleEndian\""), {"VTKFile", "unknown byte_order 'MiddleEndian'"}),
    vtp_case("16-bit header", vtp_with(&Vtp::root, "type=\"PolyData\" header_type=\"UInt16\""), {"VTKFile", "unknown header_type 'UInt16'"}),
    vtp_case("unknown compressor", vtp_with(&Vtp::root, "type=\"PolyData\" compressor=\"vtkLZ4DataCompressor\""), {"VTKFile", "unsupported compressor"}),
    vtp_case("negative connectivity", vtp_with(&Vtp::connectivity, array("Int64", "connectivity", 1, "ascii", "0 -1 2")),
             {"DataArray[Name=\"connectivity\"]", "-1"}),
    vtp_case("offsets beyond the connectivity", vtp_with(&Vtp::offsets, array("Int64", "offsets", 1, "ascii", "7")),
             {"DataArray[Name=\"offsets\"]", "7"}),
    vtp_case("points with 2 components", vtp_with(&Vtp::points, array("Float64", "", 2, "ascii", "0 0 0 0 0 1")),
             {points_element, "points must have 3 components"}),
    vtp_case("radius with 3 components", vtp_with(&Vtp::radius, array("Float64", "Radius", 3, "ascii", "1 1 1 1 1 1 1 1 1")),
             {radius_element, "3 components"}),
    vtp_case("radius array too short", vtp_with(&Vtp::radius, array("Float64", "Radius", 1, "ascii", "1 1")),
             {radius_element, "wrong number of values: 2 found, 3 expected"}),
    vtp_case("unknown value type", vtp_with(&Vtp::points, "<DataArray type=\"Float33\" NumberOfComponents=\"3\" format=\"ascii\">0 0 0 0 0 1 0 0 2</DataArray>"),
             {points_element, "Float33"}),
    vtp_case("NumberOfPoints a word", vtp_with(&Vtp::piece, "NumberOfPoints=\"three\" NumberOfLines=\"1\""), {"Piece", "bad NumberOfPoints 'three'", "whole number"}),
    vtp_case("NumberOfPoints negative", vtp_with(&Vtp::piece, "NumberOfPoints=\"-3\" NumberOfLines=\"1\""), {"Piece", "NumberOfPoints", "-3"}),
    vtp_case("NumberOfPoints huge", vtp_with(&Vtp::piece, "NumberOfPoints=\"99999999999999\" NumberOfLines=\"1\""),
             {points_element, "wrong number of values: 9 found, 299999999999997 expected"}),
    vtp_case("unknown format", vtp_with(&Vtp::radius, array("Float64", "Radius", 1, "hex", "1 1 1")), {radius_element, "'hex'"}),
  }, "b.vtp", "", vtk_reader);
  check_endless("<VTKFile type=\"PolyData\"><PolyData><Piece NumberOfPoints=\"", '9', "b.vtp", 0,
                {"larger than the limit of 10000000 bytes", "--max-input-bytes"}, [](std::istream& in) {
                  Read_options o;
                  o.max_input_bytes = 10000000;
                  CGAL_tubes::IO::read_VTK_centerlines<K>(in, "b.vtp", o);
                });
}

// ================================================================================================
// Legacy VTK (ascii and binary)

namespace {
const Reader legacy_reader = [](std::istream& in, std::istream&, const Read_options& o) {
  CGAL_tubes::IO::read_VTK_centerlines<K>(in, "b.vtk", o);
};
const std::string legacy_head = "# vtk DataFile Version 3.0\ncenterline\nASCII\nDATASET POLYDATA\n";  // lines 1-4
std::string legacy_ascii(const std::string& points = "POINTS 3 double\n0 0 0 0 0 1 0 0 2\n",
                         const std::string& lines = "LINES 1 4\n3 0 1 2\n",
                         const std::string& data = "POINT_DATA 3\nSCALARS Radius double 1\nLOOKUP_TABLE default\n1 1 1\n")
{
  return legacy_head + points + lines + data;
}
std::string legacy_binary(bool big_endian, std::size_t cut = 0)
{
  std::string pts = raw(three_points, big_endian);
  std::string cells = raw(std::vector<std::int32_t>{3, 0, 1, 2}, big_endian);
  std::string radii = raw(std::vector<double>{1, 1, 1}, big_endian);
  std::string s = "# vtk DataFile Version 3.0\ncenterline\nBINARY\nDATASET POLYDATA\nPOINTS 3 double\n" + pts +
                  "\nLINES 1 4\n" + cells + "\nPOINT_DATA 3\nSCALARS Radius double 1\nLOOKUP_TABLE default\n" + radii + "\n";
  if(cut > 0) s.resize(cut);
  return s;
}
} // namespace

TEST_CASE("broken legacy VTK files", "[broken][vtk][legacy]")
{
  {
    std::istringstream a(legacy_ascii()), b(legacy_binary(true));
    CHECK(num_vertices(CGAL_tubes::IO::read_VTK_centerlines<K>(a, "b.vtk").graph) == 3);  // the bases are valid
    CHECK(num_vertices(CGAL_tubes::IO::read_VTK_centerlines<K>(b, "b.vtk").graph) == 3);
  }
  run_cases({
    {"0-byte file", "", 1, {"not a legacy VTK file"}},
    {"header only", "# vtk DataFile Version 3.0\n", 3, {"line 3 must be ASCII or BINARY"}},
    {"no encoding line", "# vtk DataFile Version 3.0\ncenterline\nUTF8\nDATASET POLYDATA\n", 3, {"ASCII or BINARY", "UTF8"}},
    {"structured points", "# vtk DataFile Version 3.0\nc\nASCII\nDATASET STRUCTURED_POINTS\n", 4, {"STRUCTURED_POINTS"}},
    {"truncated after POINTS", legacy_head + "POINTS 3 double\n", 6, {"wrong number of values", "POINTS (line 5) needs 9", "ends after 0"}},
    {"truncated in the points", legacy_head + "POINTS 3 double\n0 0 0 0 0", 6, {"wrong number of values"}},
    {"point count a word", legacy_head + "POINTS three double\n", 5, {"POINTS", "'three'"}},
    {"negative point count", legacy_head + "POINTS -3 double\n", 5, {"POINTS", "-3"}},
    {"huge point count", legacy_head + "POINTS 99999999999999 double\n0 0 0\n", 7, {"POINTS (line 5) needs 299999999999997", "ends after 3"}},
    {"unknown value type", legacy_head + "POINTS 3 quad\n0 0 0 0 0 1 0 0 2\n", 5, {"unknown data type 'quad' in POINTS"}},
    {"1e400 coordinate", legacy_ascii("POINTS 3 double\n0 0 0 0 0 1e400 0 0 2\n"), 5, {"point 1 has a non-finite coordinate"}},
    {"1e308*10 radius", legacy_ascii("POINTS 3 double\n0 0 0 0 0 1 0 0 2\n", "LINES 1 4\n3 0 1 2\n",
                                     "POINT_DATA 3\nSCALARS Radius double 1\nLOOKUP_TABLE default\n1 1e309 1\n"), 10,
     {"radius of point 1 in array 'Radius' is not finite (inf)"}},
    {"NaN radius", legacy_ascii("POINTS 3 double\n0 0 0 0 0 1 0 0 2\n", "LINES 1 4\n3 0 1 2\n",
                                "POINT_DATA 3\nSCALARS Radius double 1\nLOOKUP_TABLE default\n1 nan 1\n"), -1, {"point 1", "not finite"}},
    {"inf radius", legacy_ascii("POINTS 3 double\n0 0 0 0 0 1 0 0 2\n", "LINES 1 4\n3 0 1 2\n",
                                "POINT_DATA 3\nSCALARS Radius double 1\nLOOKUP_TABLE default\n1 1 inf\n"), -1, {"point 2", "not finite"}},
    {"radius with 3 components", legacy_ascii("POINTS 3 double\n0 0 0 0 0 1 0 0 2\n", "LINES 1 4\n3 0 1 2\n",
                                              "POINT_DATA 3\nSCALARS Radius double 3\nLOOKUP_TABLE default\n1 1 1 1 1 1 1 1 1\n"),
     -1, {"Radius", "3 components"}},
    {"POINT_DATA count mismatch", legacy_ascii("POINTS 3 double\n0 0 0 0 0 1 0 0 2\n", "LINES 1 4\n3 0 1 2\n",
                                               "POINT_DATA 2\nSCALARS Radius double 1\nLOOKUP_TABLE default\n1 1\n"),
     9, {"POINT_DATA 2 but the file has 3 points"}},
    {"negative connectivity", legacy_ascii("POINTS 3 double\n0 0 0 0 0 1 0 0 2\n", "LINES 1 4\n3 0 -1 2\n"), 7, {"connectivity index -1 (cell 0) is out of range: 3 points"}},
    {"cell longer than LINES size", legacy_ascii("POINTS 3 double\n0 0 0 0 0 1 0 0 2\n", "LINES 1 4\n9 0 1 2\n"), 7, {"LINES size 4 does not match its 1 cells"}},
    {"no radius array", legacy_head + "POINTS 3 double\n0 0 0 0 0 1 0 0 2\nLINES 1 4\n3 0 1 2\n", 0, {"no radius"}},
    {"binary cut in the points", legacy_binary(true, 100), 5, {"POINTS needs 9 binary double values, the file ends before"}},
    {"binary little-endian (wrong byte order)", legacy_binary(false), -1, {}},
    {"binary junk", junk, 1, {"not a legacy VTK file"}},
    {"binary cut in the radii", legacy_binary(true, legacy_binary(true).size() - 9), -1,
     {"needs 3 binary double values, the file ends before"}},
    {"a comma between numbers", legacy_head + "POINTS 3 double\n0,0,0 0 0 1 0 0 2\n", 6, {"bad number", "'0,0,0'"}},
    {"no DATASET line", "# vtk DataFile Version 3.0\nc\nASCII\n", 0, {"no DATASET line"}},
  }, "b.vtk", "", legacy_reader);
  Read_options bytes;
  bytes.max_input_bytes = 50;
  run_cases({{"more bytes than max_input_bytes", legacy_ascii(), 0, {"larger than the limit of 50 bytes", "--max-input-bytes"}}},
            "b.vtk", "", legacy_reader, bytes);
}

// ================================================================================================
// GXL

namespace {
const Reader gxl_reader = [](std::istream& in, std::istream&, const Read_options& o) { CGAL_tubes::IO::read_GXL<K>(in, "b.gxl", o); };
std::string gnode(const std::string& id, const std::string& pos)
{
  return "<node id=\"" + id + "\"><attr name=\"position\"><tup>" + pos + "</tup></attr></node>\n";
}
std::string gedge(const std::string& ends, const std::string& radius)
{
  return "<edge " + ends + "><attr name=\"radius\"><float>" + radius + "</float></attr></edge>\n";
}
const std::string fl = "<float>0</float><float>0</float><float>";
std::string gxl_file(const std::string& body) { return "<gxl><graph id=\"g\">\n" + body + "</graph></gxl>\n"; }
const std::string two_nodes = gnode("a", fl + "0</float>") + gnode("b", fl + "1</float>");
} // namespace

TEST_CASE("broken GXL files", "[broken][gxl]")
{
  {
    std::istringstream in(gxl_file(two_nodes + gedge("from=\"a\" to=\"b\"", "1")));
    CHECK(num_vertices(CGAL_tubes::IO::read_GXL<K>(in, "b.gxl").graph) == 2);  // the base is valid
  }
  const std::string good = gxl_file(two_nodes + gedge("from=\"a\" to=\"b\"", "1"));
  run_cases({
    {"0-byte file", "", 1, {"malformed XML"}},
    {"another XML root", "<graphml/>\n", 0, {"not a GXL file"}},
    {"truncated file", good.substr(0, good.size() / 2), -1, {"malformed XML"}},
    {"binary junk", junk, -1, {"malformed XML"}},
    {"1e400 position", gxl_file(gnode("a", fl + "1e400</float>")), -1, {"node 'a'", "not finite"}},
    {"1e308*10 radius", gxl_file(two_nodes + gedge("from=\"a\" to=\"b\"", "1e309")), -1, {"edge", "not finite"}},
    {"inf radius", gxl_file(two_nodes + gedge("from=\"a\" to=\"b\"", "inf")), -1, {"edge", "not finite"}},
    {"-inf radius", gxl_file(two_nodes + gedge("from=\"a\" to=\"b\"", "-inf")), -1, {"edge", "not finite"}},
    {"edge without from", gxl_file(two_nodes + gedge("to=\"b\"", "1")), -1, {"edge", "from"}},
    {"edge without to", gxl_file(two_nodes + gedge("from=\"a\"", "1")), -1, {"edge", "to"}},
    {"position with 4 coordinates", gxl_file(gnode("a", fl + "0</float><float>0</float>")), -1, {"node 'a'", "4 coordinates"}},
    {"empty position", gxl_file(gnode("a", "")), -1, {"node 'a'", "0 coordinates"}},
    {"two numbers in one float", gxl_file(gnode("a", "<float>1 2</float><float>0</float>")), -1, {"node 'a'", "'1 2'"}},
    {"all radii zero", gxl_file(two_nodes + gedge("from=\"a\" to=\"b\"", "0")), 0, {"no sample has a positive radius"}},
    {"no graph element", "<gxl></gxl>\n", 0, {"not a GXL file"}},
    {"radius a word", gxl_file(two_nodes + gedge("from=\"a\" to=\"b\"", "wide")), -1, {"non-numeric radius 'wide'"}},
    {"edge to an unknown node", gxl_file(two_nodes + gedge("from=\"a\" to=\"zz\"", "1")), -1, {"unknown node 'zz'"}},
  }, "b.gxl", "", gxl_reader);
  Read_options cap;
  cap.max_samples = 1;
  run_cases({{"more samples than max_samples", good, 0, {"more than 1 samples", "--max-samples"}}}, "b.gxl", "", gxl_reader, cap);
  Read_options bytes;
  bytes.max_input_bytes = 30;
  run_cases({{"more bytes than max_input_bytes", good, 0, {"larger than the limit of 30 bytes"}}}, "b.gxl", "", gxl_reader, bytes);
  check_endless("<gxl><graph id=\"", 'g', "b.gxl", 0, {"larger than the limit of 10000000 bytes"}, [](std::istream& in) {
    Read_options o;
    o.max_input_bytes = 10000000;
    CGAL_tubes::IO::read_GXL<K>(in, "b.gxl", o);
  });
}

// ================================================================================================
// HDF5 morphologies: the broken files are written with the HDF5 C API

#ifdef CGAL_TUBES_HAS_HDF5

namespace {

/// A MorphIO 1.1 file: a one-point soma and a two-section axon; each member is one way to break it.
struct H5_writer
{
  std::vector<double> points = {0, 0, 0, 2, 0, 1, 0, 1, 0, 2, 0, 1, 0, 2, 0, 1, 1, 3, 0, 1};  // 5 rows x 4
  hsize_t point_rows = 5, point_columns = 4;
  std::vector<int> structure = {0, 1, -1, 1, 2, 0, 3, 2, 1};  // 3 rows x 3
  hsize_t structure_rows = 3, structure_columns = 3;
  hid_t point_type = H5T_IEEE_F64LE;
  bool points_as_group = false, points_as_string = false, chunked_huge_points = false, one_d_structure = false;

  void write(const std::string& path) const
  {
    const hid_t f = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
    REQUIRE(f >= 0);
    if(points_as_group) H5Gclose(H5Gcreate2(f, "points", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));
    else if(points_as_string) string_dataset(f, "points");
    else if(chunked_huge_points) huge_chunked(f, "points");
    else table(f, "points", point_type, H5T_NATIVE_DOUBLE, {point_rows, point_columns}, points.data());
    if(one_d_structure) table(f, "structure", H5T_STD_I32LE, H5T_NATIVE_INT, {structure_rows * structure_columns}, structure.data());
    else table(f, "structure", H5T_STD_I32LE, H5T_NATIVE_INT, {structure_rows, structure_columns}, structure.data());
    H5Fclose(f);
  }
  static void table(hid_t f, const char* name, hid_t file_type, hid_t memory_type, std::vector<hsize_t> dims, const void* data)
  {
    const hid_t space = H5Screate_simple(int(dims.size()), dims.data(), nullptr);
    const hid_t d = H5Dcreate2(f, name, file_type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    if(dims[0] > 0) H5Dwrite(d, memory_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data);
    H5Dclose(d);
    H5Sclose(space);
  }
  static void string_dataset(hid_t f, const char* name)
  {
    const hsize_t dims[2] = {1, 4};
    const hid_t space = H5Screate_simple(2, dims, nullptr);
    const hid_t type = H5Tcopy(H5T_C_S1);
    H5Tset_size(type, 4);
    const char text[] = "abcdefghijklmnop";
    const hid_t d = H5Dcreate2(f, name, type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    H5Dwrite(d, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, text);
    H5Dclose(d);
    H5Tclose(type);
    H5Sclose(space);
  }
  /// 10^12 rows that the file does not hold (chunked, never written): a reader that allocates
  /// what the dataset declares asks for 32 TB.
  static void huge_chunked(hid_t f, const char* name)
  {
    const hsize_t dims[2] = {1000000000000ULL, 4}, chunk[2] = {1024, 4};
    const hid_t space = H5Screate_simple(2, dims, nullptr);
    const hid_t plist = H5Pcreate(H5P_DATASET_CREATE);
    H5Pset_chunk(plist, 2, chunk);
    const hid_t d = H5Dcreate2(f, name, H5T_IEEE_F64LE, space, H5P_DEFAULT, plist, H5P_DEFAULT);
    H5Dclose(d);
    H5Pclose(plist);
    H5Sclose(space);
  }
};

struct H5_case
{
  std::string what;
  std::function<void(H5_writer&)> damage;
  std::string element;  // the dataset or row the message names
  std::vector<std::string> words;
};

} // namespace

TEST_CASE("broken HDF5 morphologies", "[broken][read_HDF5]")
{
  test_utilities::Temp_dir dir("broken_h5");
  const std::string path = dir / "b.h5";
  H5_writer().write(path);
  CHECK(num_vertices(CGAL_tubes::IO::read_HDF5_morphology<K>(path).graph) == 4);  // the base is valid
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  const std::vector<H5_case> cases = {
    {"NaN coordinate", [&](H5_writer& w) { w.points[5] = nan; }, "/points row 1", {"y coordinate is not finite (nan)"}},
    {"inf diameter", [&](H5_writer& w) { w.points[11] = inf; }, "/points row 2", {"d (diameter) is not finite (inf)"}},
    {"1e308*10 (float32 overflow)", [](H5_writer& w) { w.point_type = H5T_IEEE_F32LE; w.points[9] = 1e300; }, "/points row 2",
     {"y coordinate is not finite (inf)"}},
    {"-inf coordinate", [&](H5_writer& w) { w.points[16] = -inf; }, "/points row 4", {"x coordinate is not finite (-inf)"}},
    {"structure with 2 columns", [](H5_writer& w) { w.structure = {0, 1, 1, 2, 3, 2}; w.structure_columns = 2; }, "/structure", {"shape 3 x 2, expected n x 3"}},
    {"structure one-dimensional", [](H5_writer& w) { w.one_d_structure = true; }, "/structure", {"shape 9, expected n x 3"}},
    {"points with 5 columns", [](H5_writer& w) { w.points.resize(25, 1); w.point_columns = 5; }, "/points", {"shape 5 x 5, expected n x 4"}},
    {"points a group", [](H5_writer& w) { w.points_as_group = true; }, "/points", {"not a dataset"}},
    {"points strings", [](H5_writer& w) { w.points_as_string = true; }, "/points", {"not a numeric dataset"}},
    {"no point rows", [](H5_writer& w) { w.points.clear(); w.point_rows = 0; }, "/points", {"no point (the dataset has no row)"}},
    {"no section", [](H5_writer& w) { w.structure.clear(); w.structure_rows = 0; }, "/structure", {"no section"}},
    {"first point beyond the points", [](H5_writer& w) { w.structure[6] = 99; }, "/structure row 2",
     {"section 2 starts at point 99, outside the 5 points (0 to 4)"}},
    {"negative first point", [](H5_writer& w) { w.structure[3] = -4; }, "/structure row 1", {"section 1 starts at point -4"}},
    {"first points decreasing", [](H5_writer& w) { w.structure[6] = 0; }, "/structure row 2",
     {"section 2 starts at point 0, not after section 1's first point 1"}},
    {"an empty section", [](H5_writer& w) { w.structure[6] = 1; }, "/structure row 1", {"section 1 has no point (points 1 to 0 of 5)"}},
    {"negative section type", [](H5_writer& w) { w.structure[4] = -2; }, "/structure row 1", {"section type -2"}},
    {"section is its own parent", [](H5_writer& w) { w.structure[8] = 2; }, "/structure row 2", {"parent section 2 of section 2"}},
    {"huge declared dataset", [](H5_writer& w) { w.chunked_huge_points = true; }, "/points", {"1000000000000 rows", "--max-samples"}},
    {"all diameters zero", [](H5_writer& w) { for(std::size_t r = 0; r < 5; ++r) w.points[4 * r + 3] = 0; }, "", {"no sample has a positive radius"}},
  };
  for(const H5_case& c : cases)
  {
    INFO("case: " << c.what);
    H5_writer w;
    c.damage(w);
    w.write(path);
    try
    {
      CGAL_tubes::IO::read_HDF5_morphology<K>(path);
      FAIL_CHECK("no Read_error thrown");
    }
    catch(const Read_error& e)
    {
      check_error(e, path, -1, c.words);
      if(!c.element.empty()) CHECK(std::string(e.what()).find(path + ": " + c.element + ": ") == 0);
    }
  }
  // Files that are not HDF5 at all, or no longer.
  H5_writer().write(path);
  const std::string whole = test_utilities::read_file(path);
  const std::vector<std::pair<std::string, std::string>> bytes = {
    {"0-byte file", ""}, {"binary junk", junk}, {"only the HDF5 signature", "\x89HDF\r\n\x1a\n"},
    {"truncated to half", whole.substr(0, whole.size() / 2)}, {"truncated to the superblock", whole.substr(0, 96)}};
  for(const auto& b : bytes)
  {
    INFO("case: " << b.first);
    const std::string p = dir.write("raw.h5", b.second);
    try
    {
      CGAL_tubes::IO::read_HDF5_morphology<K>(p);
      FAIL_CHECK("no Read_error thrown");
    }
    catch(const Read_error& e)
    {
      check_error(e, p, 0, {});
      CHECK_THAT(e.what(), Catch::Contains("not an HDF5 file") || Catch::Contains("cannot open the HDF5 file") ||
                             Catch::Contains("truncated"));
    }
  }
  Read_options small;
  small.max_input_bytes = 100;
  try
  {
    CGAL_tubes::IO::read_HDF5_morphology<K>(path, small);
    FAIL_CHECK("no Read_error thrown");
  }
  catch(const Read_error& e)
  {
    check_error(e, path, 0, {"larger than the limit of 100 bytes", "--max-input-bytes"});
  }
}

#endif // CGAL_TUBES_HAS_HDF5

// ================================================================================================
// The command line: exit 2 and the reader's message for one broken file per reader; the caps.

// ---- Volume readers (issue 16's): one table per format, on top of the error cases of
// test_volumes.cpp (missing and 0-byte files of every format, and the ones named there), which
// these do not repeat. Each file is written to disk (the volume readers take a path).

namespace {

struct Volume_case
{
  std::string what;
  std::string name;   // the file's name, its extension choosing the reader
  std::string bytes;
  long line;          // < 0: the format names an element (in `words`)
  std::vector<std::string> words;
};

void run_volume_cases(const std::vector<Volume_case>& cases, const test_utilities::Temp_dir& dir)
{
  for(const Volume_case& c : cases)
  {
    INFO("case: " << c.what);
    const std::string path = dir.write(c.name, c.bytes);
    try
    {
      CGAL_tubes::IO::read_volume(path);
      FAIL_CHECK("no Read_error thrown");
    }
    catch(const Read_error& e)
    {
      check_error(e, path, c.line, c.words);
    }
  }
}

std::string replaced(std::string text, const std::string& from, const std::string& to)
{
  const auto at = text.find(from);
  REQUIRE(at != std::string::npos);
  return text.replace(at, from.size(), to);
}

std::string gzipped(const std::string& s)
{
  uLongf size = compressBound(uLong(s.size())) + 32;
  std::string out(size, '\0');
  z_stream zs{};
  deflateInit2(&zs, Z_DEFAULT_COMPRESSION, Z_DEFLATED, 15 + 16, 8, Z_DEFAULT_STRATEGY);
  zs.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(s.data()));
  zs.avail_in = uInt(s.size());
  zs.next_out = reinterpret_cast<Bytef*>(&out[0]);
  zs.avail_out = uInt(out.size());
  deflate(&zs, Z_FINISH);
  out.resize(zs.total_out);
  deflateEnd(&zs);
  return out;
}

const std::string binary_junk("\x89\x00\xff\x13\x37\xde\xad\xbe\xef\x01\x02\x7f\x80\x90\xa0", 15);
const std::string utf16("\xff\xfeN\0D\0i\0m\0s\0 \0=\0 \x003\0\n\0", 22);

/// A MetaImage header of 5 x 4 x 3 floats, one key a line (line numbers in the comments).
std::string mha_header(const std::string& data_file = "LOCAL")
{
  return "ObjectType = Image\n"                       // 1
         "NDims = 3\n"                                // 2
         "BinaryData = True\n"                        // 3
         "BinaryDataByteOrderMSB = False\n"           // 4
         "CompressedData = False\n"                   // 5
         "TransformMatrix = 1 0 0 0 1 0 0 0 1\n"      // 6
         "Offset = 0 0 0\n"                           // 7
         "ElementSpacing = 1 1 1\n"                   // 8
         "DimSize = 5 4 3\n"                          // 9
         "ElementType = MET_FLOAT\n"                  // 10
         "ElementDataFile = " + data_file + "\n";     // 11
}

/// A valid NIfTI-1 file of the given size (floats, the sform and qform set by write_volume).
std::string nifti_bytes(const test_utilities::Temp_dir& dir, int version = 1)
{
  CGAL_tubes::Volume_image v;
  v.size = {{5, 4, 3}};
  v.values.assign(60, 1.f);
  CGAL_tubes::IO::Volume_write_options o;
  o.nifti_version = version;
  const std::string p = dir / (version == 1 ? "valid1.nii" : "valid2.nii");
  CGAL_tubes::IO::write_volume(p, v, o);
  return test_utilities::read_file(p);
}

template <typename T>
std::string poked(std::string s, std::size_t offset, T value)
{
  std::memcpy(&s[offset], &value, sizeof value);
  return s;
}

/// An INR header padded to 256 bytes.
std::string inr_header(const std::string& fields)
{
  std::string h = "#INRIMAGE-4#{\n" + fields;
  h.resize(252, '\n');
  return h + "##}\n";
}
const std::string inr_fields = "XDIM=5\nYDIM=4\nZDIM=3\nVDIM=1\nTYPE=float\nPIXSIZE=32 bits\nCPU=decm\nVX=1\nVY=1\nVZ=1\n";

} // namespace

TEST_CASE("broken MetaImage volumes", "[broken][volumes][metaimage]")
{
  test_utilities::Temp_dir dir("broken_mha");
  const std::string data(240, '\0');
  const std::string h = mha_header();
  const std::string long_line = "DimSize = 5 4 3 " + std::string(10000000, '7');
  dir.write("short.raw", std::string(100, '\0'));
  const std::vector<Volume_case> cases = {
    {"header only", "a.mha", h, 0, {"truncated data: 0 bytes of samples, 240 expected"}},
    {"truncated header", "a.mha", h.substr(0, 150), 7, {"header key ElementDataFile: missing"}},
    {"binary junk", "a.mha", binary_junk, 1, {"not a MetaImage header line", "\\x89"}},
    {"UTF-16 (wrong byte order mark)", "a.mha", utf16, 1, {"not a MetaImage header key", "\\xff\\xfe"}},
    {"huge DimSize", "a.mha", replaced(h, "DimSize = 5 4 3", "DimSize = 1e30 4 3") + data, 9, {"header key DimSize", "positive integers"}},
    {"negative DimSize", "a.mha", replaced(h, "DimSize = 5 4 3", "DimSize = 5 -4 3") + data, 9, {"header key DimSize", "positive integers"}},
    {"zero DimSize", "a.mha", replaced(h, "DimSize = 5 4 3", "DimSize = 5 0 3") + data, 9, {"header key DimSize"}},
    {"NaN DimSize", "a.mha", replaced(h, "DimSize = 5 4 3", "DimSize = nan 4 3") + data, 9, {"header key DimSize", "expected 3 finite numbers"}},
    {"DimSize product over 64 bits", "a.mha", replaced(h, "DimSize = 5 4 3", "DimSize = 4294967296 4294967296 4294967296") + data, 9,
     {"header key DimSize", "overflow 64 bits"}},
    {"10^15 voxels, raw", "a.mha", replaced(h, "DimSize = 5 4 3", "DimSize = 100000 100000 100000") + data, 0,
     {"truncated data: 240 bytes of samples, 4000000000000000 expected"}},
    {"10^15 voxels, compressed", "a.mha",
     replaced(replaced(h, "DimSize = 5 4 3", "DimSize = 100000 100000 100000"), "CompressedData = False", "CompressedData = True") + data,
     11, {"4000000000000000 bytes of samples cannot come from 240 compressed bytes"}},
    {"zero spacing", "a.mha", replaced(h, "ElementSpacing = 1 1 1", "ElementSpacing = 1 0 1") + data, 8, {"header key ElementSpacing", "positive"}},
    {"negative spacing", "a.mha", replaced(h, "ElementSpacing = 1 1 1", "ElementSpacing = -1 1 1") + data, 8, {"header key ElementSpacing", "positive"}},
    {"NaN spacing", "a.mha", replaced(h, "ElementSpacing = 1 1 1", "ElementSpacing = 1 NaN 1") + data, 8, {"header key ElementSpacing", "expected 3 finite numbers"}},
    {"1e400 spacing", "a.mha", replaced(h, "ElementSpacing = 1 1 1", "ElementSpacing = 1 1e400 1") + data, 8, {"header key ElementSpacing"}},
    {"a header line of 10^7 characters", "a.mha", replaced(h, "DimSize = 5 4 3", long_line) + data, 9, {"header key DimSize", "expected 3 finite numbers", "..."}},
    {"byte order flag not a boolean", "a.mha", replaced(h, "ByteOrderMSB = False", "ByteOrderMSB = Maybe") + data, 4,
     {"header key BinaryDataByteOrderMSB", "True or False", "Maybe"}},
    {"unknown element type", "a.mha", replaced(h, "MET_FLOAT", "MET_STRING") + data, 10, {"header key ElementType", "unsupported pixel type 'MET_STRING'"}},
    {"detached data file missing", "a.mhd", mha_header("gone.raw"), 11, {"header key ElementDataFile", "'gone.raw' is missing"}},
    {"ElementDataFile pointing outside (..)", "a.mhd", mha_header("../short.raw"), 11, {"header key ElementDataFile", "outside the header's folder"}},
    {"ElementDataFile absolute", "a.mhd", mha_header("/etc/passwd"), 11, {"header key ElementDataFile", "outside the header's folder"}},
    {"detached data file short", "a.mhd", mha_header("short.raw"), 0, {"truncated data: 100 bytes of samples, 240 expected"}},
    {"HeaderSize beyond the data file", "a.mhd", replaced(mha_header("short.raw"), "ElementType", "HeaderSize = 1e12\nElementType"), 10,
     {"header key HeaderSize", "within the 100-byte data file"}},
    {"NDims 2 with three sizes", "a.mha", replaced(h, "NDims = 3", "NDims = 2") + data, 9, {"header key DimSize", "expected 2 finite numbers"}},
    {"NDims 4", "a.mha", replaced(h, "NDims = 3", "NDims = 4") + data, 2, {"header key NDims: 4", "only 2-D and 3-D"}},
    {"NDims 1e300", "a.mha", replaced(h, "NDims = 3", "NDims = 1e300") + data, 2, {"header key NDims: 1e300"}},
    {"singular direction matrix", "a.mha", replaced(h, "TransformMatrix = 1 0 0 0 1 0 0 0 1", "TransformMatrix = 1 0 0 1 0 0 0 0 1") + data, -1,
     {"header key TransformMatrix", "singular"}},
    {"NaN direction matrix", "a.mha", replaced(h, "TransformMatrix = 1 0 0 0 1 0 0 0 1", "TransformMatrix = 1 0 0 0 nan 0 0 0 1") + data, 6,
     {"header key TransformMatrix", "expected 9 finite numbers"}},
    {"duplicate key", "a.mha", replaced(h, "ElementType", "DimSize = 6 4 3\nElementType") + data, 10, {"header key DimSize: given twice (first on line 9)"}},
    {"a line without a key", "a.mha", replaced(h, "ElementType", "= 3\nElementType") + data, 10, {"a header line without a key"}},
    {"a line without '='", "a.mha", replaced(h, "ElementType", "hello world\nElementType") + data, 10, {"not a MetaImage header line", "hello world"}},
    {"ObjectType not Image", "a.mha", replaced(h, "ObjectType = Image", "ObjectType = Mesh") + data, 1, {"header key ObjectType: 'Mesh'"}},
    {"negative CompressedDataSize", "a.mha",
     replaced(replaced(h, "CompressedData = False", "CompressedData = True\nCompressedDataSize = -5"), "", "") + data, 6,
     {"header key CompressedDataSize: -5"}},
    {"Offset with two numbers", "a.mha", replaced(h, "Offset = 0 0 0", "Offset = 0 0") + data, 7, {"header key Offset", "expected 3 finite numbers"}},
    {"ASCII samples", "a.mha", replaced(h, "BinaryData = True", "BinaryData = False") + data, 3, {"header key BinaryData: False"}},
  };
  run_volume_cases(cases, dir);
}

#if defined(CGAL_TUBES_HAS_NIFTI)
TEST_CASE("broken NIfTI volumes", "[broken][volumes][nifti]")
{
  test_utilities::Temp_dir dir("broken_nii");
  const std::string n1 = nifti_bytes(dir), n2 = nifti_bytes(dir, 2);
  const std::string no_forms = poked(poked(n1, 252, std::int16_t(0)), 254, std::int16_t(0));
  const auto dim = [&](int i, std::int16_t d) { return poked(n1, 40 + 2 * std::size_t(i), d); };
  const std::vector<Volume_case> cases = {
    {"header only", "a.nii", n1.substr(0, 352), 0, {"truncated data: 0 bytes of samples, 240 expected"}},
    {"truncated header", "a.nii", n1.substr(0, 200), 0, {"truncated header: 200 bytes, 348 expected"}},
    {"three bytes", "a.nii", n1.substr(0, 3), 0, {"truncated header: 3 bytes"}},
    {"binary junk", "a.nii", binary_junk + std::string(400, '\x01'), -1, {"header field sizeof_hdr", "\\x89", "not a NIfTI file"}},
    {"a text file", "a.nii", "hello world, this is not an image\n" + std::string(400, 'x'), -1, {"header field sizeof_hdr", "'hell'"}},
    {"10^7 bytes of text", "a.nii", std::string(10000000, 'a'), -1, {"header field sizeof_hdr", "'aaaa'"}},
    {"dim[1] zero", "a.nii", dim(1, 0), -1, {"header field dim[1]: 0 (positive sizes expected)"}},
    {"dim[2] negative", "a.nii", dim(2, -4), -1, {"header field dim[2]: -4"}},
    {"dim[0] 9", "a.nii", dim(0, 9), -1, {"header field dim[0]: 9 (1 to 7"}},
    {"huge dims", "a.nii", dim(3, 32767), 0, {"truncated data: 240 bytes of samples, 2621360 expected"}},
    {"4-D", "a.nii", poked(dim(0, 4), 48, std::int16_t(5)), -1, {"header field dim[4]", "5 (a 4-D volume"}},
    {"unknown datatype", "a.nii", poked(n1, 70, std::int16_t(9999)), -1, {"header field datatype", "code 9999"}},
    {"complex datatype", "a.nii", poked(poked(n1, 70, std::int16_t(32)), 72, std::int16_t(64)), -1,
     {"header field datatype", "unsupported pixel type COMPLEX64"}},
    {"float128 datatype", "a.nii", poked(poked(n1, 70, std::int16_t(1536)), 72, std::int16_t(128)), -1, {"header field datatype", "FLOAT128"}},
    {"NaN pixdim without forms", "a.nii", poked(no_forms, 80, std::numeric_limits<float>::quiet_NaN()), -1, {"header field pixdim[1]: not finite"}},
    {"infinite pixdim without forms", "a.nii", poked(no_forms, 84, std::numeric_limits<float>::infinity()), -1, {"header field pixdim[2]: not finite"}},
    {"NaN in the sform", "a.nii", poked(n1, 280, std::numeric_limits<float>::quiet_NaN()), -1, {"header field srow_x[0]: not finite"}},
    {"singular sform", "a.nii", poked(poked(poked(n1, 280, 0.f), 284, 0.f), 288, 0.f), -1, {"sform", "spacing of axis 0 is 0"}},
    {"NaN quaternion (qform only)", "a.nii", poked(poked(n1, 254, std::int16_t(0)), 256, std::numeric_limits<float>::quiet_NaN()), -1, {"header field quatern_b: not finite"}},
    {"infinite qoffset (qform only)", "a.nii", poked(poked(n1, 254, std::int16_t(0)), 268, std::numeric_limits<float>::infinity()), -1,
     {"header field qoffset_x: not finite"}},
    {"vox_offset beyond the file", "a.nii", poked(n1, 108, 1e6f), 0, {"truncated data: 0 bytes of samples, 240 expected"}},
    {"big-endian sizeof_hdr on little-endian fields", "a.nii", poked(n1, 0, std::int32_t(0x5c010000)), -1, {"header field dim[0]: 768"}},
    {"corrupt gzip header", "a.nii.gz", replaced(gzipped(n1), std::string("\x1f\x8b\x08", 3), std::string("\x1f\x8b\x09", 3)), 0, {"zlib"}},
    {"gzip cut short", "a.nii.gz", gzipped(n1).substr(0, 30), 0, {"truncated header"}},
    {"gzip of a header only", "a.nii.gz", gzipped(n1.substr(0, 352)), 0, {"truncated data: 0 bytes of samples, 240 expected"}},
    {"NIfTI-2 truncated header", "a.nii", n2.substr(0, 400), 0, {"truncated header: 400 bytes, 540 expected"}},
    {"NIfTI-2 header only", "a.nii", n2.substr(0, 544), 0, {"truncated data: 0 bytes of samples, 240 expected"}},
    {"NIfTI-2 dims over 64 bits", "a.nii",
     poked(poked(poked(n2, 24, std::int64_t(1) << 40), 32, std::int64_t(1) << 40), 40, std::int64_t(1) << 40), -1,
     {"header field dim", "overflow 64 bits"}},
    {"NIfTI-2 negative dim", "a.nii", poked(n2, 24, std::int64_t(-7)), -1, {"header field dim[1]: -7"}},
  };
  run_volume_cases(cases, dir);
}
#endif

#if defined(CGAL_TUBES_HAS_NRRD)
TEST_CASE("broken NRRD volumes", "[broken][volumes][nrrd]")
{
  test_utilities::Temp_dir dir("broken_nrrd");
  const std::string h = "NRRD0004\ntype: float\ndimension: 3\nsizes: 5 4 3\nencoding: raw\nendian: little\n";
  const std::string data(240, '\0');
  const auto with = [&](const std::string& from, const std::string& to) { return replaced(h, from, to) + "\n" + data; };
  const std::string space = "space: left-posterior-superior\nspace origin: (0,0,0)\n";
  dir.write("d.raw", data);
  const std::vector<Volume_case> cases = {
    {"magic only", "a.nrrd", "NRRD0004\n", -1, {"header field type: missing"}},
    {"comments hiding the sizes (teem leaked the comments)", "a.nrrd", replaced(h, "sizes", "# sizes") + "\n" + data, -1,
     {"header field sizes: missing"}},
    {"header cut in a field", "a.nrrd", h.substr(0, 40), 4, {"not a NRRD header line", "'sizes:'"}},
    {"header without data", "a.nrrd", h + "\n", -1, {"header field sizes", "240 bytes) cannot come from the 77 bytes"}},
    {"binary junk", "a.nrrd", binary_junk, 1, {"\\x89", "a NRRD file starts with NRRD0001"}},
    {"an INR file named .nrrd (teem's text-table reader leaked on it)", "a.nrrd", inr_header(inr_fields), 1, {"'#INRIMAG'", "NRRD0001"}},
    {"unknown magic", "a.nrrd", replaced(h, "NRRD0004", "NRRD9999") + "\n" + data, 1, {"'NRRD9999'", "NRRD0001 to NRRD0005"}},
    {"10^15 samples", "a.nrrd", with("sizes: 5 4 3", "sizes: 100000 100000 100000"), -1,
     {"header field sizes", "1000000000000000 samples", "cannot come from"}},
    {"10^15 samples, gzip", "a.nrrd", replaced(with("sizes: 5 4 3", "sizes: 100000 100000 100000"), "encoding: raw", "encoding: gzip"), -1,
     {"header field sizes", "cannot come from"}},
    {"sizes over 64 bits", "a.nrrd", with("sizes: 5 4 3", "sizes: 4294967296 4294967296 4294967296"), -1, {"sizes"}},
    {"zero size", "a.nrrd", with("sizes: 5 4 3", "sizes: 5 0 3"), 0, {"NRRD:", "size"}},
    {"negative size", "a.nrrd", with("sizes: 5 4 3", "sizes: 5 -4 3"), 0, {"NRRD:", "sizes"}},
    {"NaN size", "a.nrrd", with("sizes: 5 4 3", "sizes: 5 nan 3"), 0, {"NRRD:", "sizes"}},
    {"dimension 1", "a.nrrd", replaced(with("sizes: 5 4 3", "sizes: 60"), "dimension: 3", "dimension: 1"), -1, {"header field dimension: 1"}},
    {"dimension and sizes disagree", "a.nrrd", with("sizes: 5 4 3", "sizes: 5 4"), 0, {"NRRD:", "sizes"}},
    {"zero spacing", "a.nrrd", with("endian: little", "endian: little\nspacings: 1 0 1"), 0, {"NRRD:", "axis 1 spacing (0) invalid"}},
    {"negative spacing", "a.nrrd", with("endian: little", "endian: little\nspacings: -1 1 1"), -1, {"header field spacings", "spacing of axis 0"}},
    {"singular space directions", "a.nrrd", with("endian: little", "endian: little\n" + space + "space directions: (1,0,0) (1,0,0) (0,0,1)"), -1,
     {"space directions", "singular"}},
    {"zero space direction", "a.nrrd", with("endian: little", "endian: little\n" + space + "space directions: (1,0,0) (0,0,0) (0,0,1)"), -1,
     {"space directions", "spacing of axis 1 is 0"}},
    {"space direction none", "a.nrrd", with("endian: little", "endian: little\n" + space + "space directions: (1,0,0) none (0,0,1)"), -1,
     {"header field space directions", "axis 1 has no direction"}},
    {"wrong endian flag", "a.nrrd", with("endian: little", "endian: middle"), 0, {"NRRD:", "endian"}},
    {"no endian for raw floats", "a.nrrd", with("endian: little\n", ""), 0, {"NRRD:", "endian"}},
    {"unknown type", "a.nrrd", with("type: float", "type: quaternion"), 0, {"NRRD:", "type"}},
    {"unknown encoding", "a.nrrd", with("encoding: raw", "encoding: zip"), 0, {"NRRD:", "encoding"}},
    {"corrupt gzip data", "a.nrrd", replaced(h, "encoding: raw", "encoding: gzip") + "\n" + replaced(gzipped(data), std::string("\x1f\x8b\x08", 3), std::string("\x1f\x8b\x09", 3)), -1,
     {"header field encoding", "gzip: corrupt compressed data (zlib"}},
    {"detached data file missing", "a.nhdr", h + "data file: gone.raw\n", 0, {"NRRD:", "gone.raw"}},
    {"detached data file short", "a.nhdr", replaced(h, "sizes: 5 4 3", "sizes: 5 4 30") + "data file: d.raw\n", -1, {"header field sizes", "2400 bytes) cannot come from"}},
    {"a header line of 10^7 characters", "a.nrrd", with("sizes: 5 4 3", "sizes: 5 4 3 " + std::string(10000000, '3')), 4, {"a header line longer than 65536 characters"}},
    {"duplicate field", "a.nrrd", with("type: float", "type: float\ntype: uchar"), 0, {"NRRD:", "type"}},
    {"a line without a field", "a.nrrd", with("encoding: raw", "encoding: raw\nhello world"), 6, {"not a NRRD header line", "'hello world'"}},
    {"an unknown field (teem leaked on it)", "a.nrrd", with("endian: little", "endGian: little"), 6, {"unknown NRRD field 'endGian'"}},
    {"unknown space", "a.nrrd", with("endian: little", "endian: little\nspace: banana"), 0, {"NRRD:", "space"}},
    {"space dimension 4", "a.nrrd",
     with("endian: little", "endian: little\nspace dimension: 4\nspace directions: (1,0,0,0) (0,1,0,0) (0,0,1,0)"), -1,
     {"header field space dimension: 4 (3 expected)"}},
    {"ascii data that are words", "a.nrrd", replaced(h, "encoding: raw", "encoding: ascii") + "\none two three\n", 0, {"NRRD:"}},
  };
  run_volume_cases(cases, dir);
}
#endif

TEST_CASE("broken INR volumes", "[broken][volumes][inr]")
{
  test_utilities::Temp_dir dir("broken_inr");
  const std::string data(240, '\0');
  const std::string h = inr_header(inr_fields);
  const auto with = [&](const std::string& from, const std::string& to) { return inr_header(replaced(inr_fields, from, to)) + data; };
  const std::vector<Volume_case> cases = {
    {"header only", "a.inr", h, 0, {"truncated data: 0 bytes of samples, 240 expected"}},
    {"truncated header", "a.inr", h.substr(0, 100), 0, {"truncated header: no '##}'"}},
    {"magic only", "a.inr", "#INRIMAGE-4#{", 0, {"truncated header"}},
    {"binary junk", "a.inr", binary_junk, 1, {"\\x89", "an INR file starts with '#INRIMAGE-4#{'"}},
    {"a PNM image named .inr", "a.inr", "P5\n2 2\n255\n" + std::string(4, '\x10'), 1, {"'P5\\x0a2 2", "#INRIMAGE-4#{"}},
    {"UTF-16", "a.inr", utf16, 1, {"\\xff\\xfe"}},
    {"XDIM zero", "a.inr", with("XDIM=5", "XDIM=0"), 2, {"header key XDIM: '0' (a positive integer expected)"}},
    {"XDIM negative", "a.inr", with("XDIM=5", "XDIM=-5"), 2, {"header key XDIM: '-5'"}},
    {"XDIM a word", "a.inr", with("XDIM=5", "XDIM=five"), 2, {"header key XDIM: 'five'"}},
    {"10^15 voxels", "a.inr", with("XDIM=5\nYDIM=4\nZDIM=3", "XDIM=100000\nYDIM=100000\nZDIM=100000"), 0,
     {"truncated data: 240 bytes of samples, 4000000000000000 expected"}},
    {"dimensions over 64 bits", "a.inr", with("XDIM=5\nYDIM=4\nZDIM=3", "XDIM=2000000000\nYDIM=2000000000\nZDIM=2000000000"), 0,
     {"header keys XDIM, YDIM, ZDIM", "overflow 64 bits"}},
    {"zero spacing", "a.inr", with("VX=1", "VX=0"), 9, {"header key VX: '0' (a positive finite voxel size expected)"}},
    {"negative spacing", "a.inr", with("VY=1", "VY=-2"), 10, {"header key VY: '-2'"}},
    {"NaN spacing", "a.inr", with("VZ=1", "VZ=nan"), 11, {"header key VZ: 'nan'"}},
    {"NaN origin", "a.inr", with("VZ=1", "VZ=1\nTX=nan"), 12, {"header key TX: 'nan' (a finite offset expected)"}},
    {"vector image", "a.inr", with("VDIM=1", "VDIM=3"), -1, {"header key VDIM", "3 (vector images"}},
    {"unknown type", "a.inr", with("TYPE=float", "TYPE=quaternion"), 6, {"header key TYPE: 'quaternion'"}},
    {"7-bit pixels", "a.inr", with("TYPE=float\nPIXSIZE=32 bits", "TYPE=unsigned fixed\nPIXSIZE=7 bits"), 7, {"header key PIXSIZE: '7 bits'"}},
    {"16-bit floats", "a.inr", with("PIXSIZE=32 bits", "PIXSIZE=16 bits"), -1, {"header key TYPE", "16-bit words"}},
    {"unknown byte order", "a.inr", with("CPU=decm", "CPU=banana"), 0, {}},
    {"a rotation", "a.inr", with("VZ=1", "VZ=1\nRX=0.5"), -1, {"header keys RX, RY, RZ"}},
    {"a header line of 10^7 characters", "a.inr", "#INRIMAGE-4#{\nXDIM=" + std::string(10000000, '5') + "\n##}\n" + data, 0,
     {"truncated header: no '##}' end of header in the first 65536 bytes"}},
    {"corrupt gzip block", "a.inr.gz", replaced(gzipped(h + data), std::string("\x1f\x8b\x08", 3), std::string("\x1f\x8b\x09", 3)), 0, {"zlib"}},
    {"gzip cut short", "a.inr.gz", gzipped(h + data).substr(0, 60), 0, {}},
    {"gzip of a header only", "a.inr.gz", gzipped(h), 0, {"truncated data: 0 bytes of samples, 240 expected"}},
    {"no XDIM", "a.inr", with("XDIM=5\n", ""), 0, {"header key XDIM: missing"}},
    {"binary junk inside the header", "a.inr", inr_header(inr_fields + binary_junk) + data, 12, {"not an INR header line", "\\x89"}},
  };
  run_volume_cases(cases, dir);
}

namespace {

struct Cli_result
{
  int code = -1;
  std::string err;
};

Cli_result run_cli(const std::string& args, const test_utilities::Temp_dir& dir)
{
  const std::string err = dir / "stderr.txt";
  const std::string cmd = std::string("'") + CGAL_TUBES_CLI + "' " + args + " >/dev/null 2>'" + err + "'";
  const int status = std::system(cmd.c_str());
  Cli_result r;
  if(status != -1 && WIFEXITED(status)) r.code = WEXITSTATUS(status);
  r.err = test_utilities::read_file(err);
  return r;
}

} // namespace

TEST_CASE("the command line exits 2 with the reader's message on a broken file of each format", "[broken][cli]")
{
  test_utilities::Temp_dir dir("broken_cli");
  struct File { std::string name, text, message; };
  const std::vector<File> files = {
    {"b.swc", swc_root + "2 3 0 0 1 nan 1\n", ":2: field 'radius' is not a finite number"},
    {"b.asc", "( (Axon)\n (0 0 0 1)\n (0 0 1 1e309) )", ":3:"},
    {"b.vmv", vmv_with("2 0 0 1 -2"), ":7: negative radius"},
    {"b.csv", "id;x;y;z\n0;0;0;0\n1;0;q;1\n", ":3: field 'y' is not a number"},
    {"b.node", "2 3 1 0\n1 0 0 0 1\n2 0 0 1e400 1\n", ":3: z is not a finite number"},
    {"b.net", "*Vertices 2\n1 0 0 0 r 1\n3 0 0 0 r 1\n", ":3: vertex id 3 outside 1..2"},
    {"b.vtp", vtp_with(&Vtp::radius, array("Float64", "Radius", 1, "ascii", "1 1")).text(),
     "DataArray[Name=\"Radius\"]"},
    {"b.vtk", legacy_head + "POINTS -3 double\n", ":5:"},
    {"b.gxl", gxl_file(gnode("a", fl + "1e400</float>")), "node 'a'"},
  };
  dir.write("b_edges.csv", csv_edges);
  dir.write("b.edge", ne_edges);
  for(const File& f : files)
  {
    INFO("file: " << f.name);
    const std::string path = dir.write(f.name, f.text);
    const Cli_result r = run_cli("info '" + path + "'" + (f.name == "b.csv" ? " --edges '" + (dir / "b_edges.csv") + "'" : ""), dir);
    CHECK(r.code == 2);
    if(f.message.front() == ':') CHECK_THAT(r.err, Catch::Contains(path + f.message));
    else CHECK_THAT(r.err, Catch::Contains(path + ": ") && Catch::Contains(f.message));
  }
#ifdef CGAL_TUBES_HAS_HDF5
  {
    const std::string path = dir / "b.h5";
    H5_writer w;
    w.points[5] = std::numeric_limits<double>::quiet_NaN();
    w.write(path);
    const Cli_result r = run_cli("info '" + path + "'", dir);
    CHECK(r.code == 2);
    CHECK_THAT(r.err, Catch::Contains(path + ": /points row 1:") && Catch::Contains("not finite"));
  }
#endif
}

TEST_CASE("the command line's caps: input caps exit 2, output caps exit 3", "[broken][cli][limits]")
{
  test_utilities::Temp_dir dir("broken_cli_caps");
  const std::string swc_file = dir.write("y.swc", "1 1 0 0 0 2 -1\n2 3 0 0 4 1 1\n3 3 0 0 8 1 2\n4 3 3 0 11 1 3\n5 3 -3 0 11 1 3\n");
  Cli_result r = run_cli("info '" + swc_file + "' --max-samples 4", dir);
  CHECK(r.code == 2);
  CHECK_THAT(r.err, Catch::Contains(swc_file + ":5: more than 4 samples, the limit (Read_options::max_samples, --max-samples)"));
  r = run_cli("info '" + swc_file + "' --max-input-bytes 30", dir);
  CHECK(r.code == 2);
  CHECK_THAT(r.err, Catch::Contains(swc_file + ":3: the input is larger than the limit of 30 bytes"));
  r = run_cli("info '" + swc_file + "' --max-line-length 10", dir);
  CHECK(r.code == 2);
  CHECK_THAT(r.err, Catch::Contains(swc_file + ":1: line longer than the limit of 10 characters"));
  r = run_cli("info '" + swc_file + "' --max-samples -1", dir);
  CHECK(r.code == 1);
  const std::string out = dir / "y.off";
  r = run_cli("mesh '" + swc_file + "' -o '" + out + "' --iterations 0 --no-accuracy --max-triangles 50", dir);
  CHECK(r.code == 3);
  CHECK_THAT(r.err, Catch::Contains("output_limit_exceeded") && Catch::Contains("exceed max_triangles = 50 (--max-triangles)") &&
                        Catch::Contains("estimated before stage 1"));
  CHECK_FALSE(std::ifstream(out).good());
  r = run_cli("mesh '" + swc_file + "' -o '" + out + "' --iterations 0 --no-accuracy --max-simplex-vertices 30", dir);
  CHECK(r.code == 3);
  CHECK_THAT(r.err, Catch::Contains("simplex vertices") && Catch::Contains("exceed max_simplex_vertices = 30"));
  const std::string report = dir / "r.json";
  r = run_cli("mesh '" + swc_file + "' -o '" + out + "' --iterations 0 --no-accuracy --report '" + report + "'", dir);
  CHECK(r.code == 0);
  std::string json = test_utilities::read_file(report);
  json.erase(std::remove_if(json.begin(), json.end(), [](char c) { return c == ' ' || c == '\n'; }), json.end());
  CHECK_THAT(json, Catch::Contains("\"memory\":{\"peak_resident_mb\":"));
  CHECK_THAT(json, Catch::Contains("\"current_resident_mb\":"));
}

// Not a test: writes the seed corpus of the volume fuzz target (test/fuzz/corpus/volume) into the
// folder CGAL_TUBES_FUZZ_SEEDS names: small valid files of each format made by write_volume.
TEST_CASE("write the volume fuzz seeds", "[.seeds]")
{
  const char* folder = std::getenv("CGAL_TUBES_FUZZ_SEEDS");
  if(folder == nullptr)
  {
    WARN("set CGAL_TUBES_FUZZ_SEEDS to the folder to write the seeds in");
    return;
  }
  CGAL_tubes::Volume_image v;
  v.size = {{3, 2, 2}};
  v.spacing = {{0.5, 1, 2}};
  v.origin = {{1, -2, 3}};
  v.space = "LPS";
  for(std::size_t i = 0; i < 12; ++i) v.values.push_back(float(i % 5));
  for(const std::string type : {"uint8", "float32"})
  {
    v.pixel_type = type;
    for(const std::string ext : {".mha", ".nii", ".nrrd", ".inr"})
      for(bool compress : {false, true})
      {
        if(ext == ".inr" && compress) continue;
        CGAL_tubes::IO::Volume_write_options o;
        o.compress = compress;
        const std::string seed = std::string(folder) + "/seed_" + type + (compress ? "_z" : "") + ext;
        CGAL_tubes::IO::write_volume(seed, v, o);
        CHECK(CGAL_tubes::IO::read_volume(seed).values == v.values); // the checks above refuse no valid file
      }
  }
}
