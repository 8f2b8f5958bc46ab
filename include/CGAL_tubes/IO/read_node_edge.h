// Copyright (c) 2026 CGAL_tubes developers.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_TUBES_IO_READ_NODE_EDGE_H
#define CGAL_TUBES_IO_READ_NODE_EDGE_H

#include <CGAL_tubes/Centerline_graph.h>
#include <CGAL_tubes/IO/Read_error.h>
#include <CGAL_tubes/IO/Read_options.h>
#include <CGAL_tubes/IO/internal/centerline_repairs.h>
#include <CGAL_tubes/IO/internal/text_tokens.h>

#include <cstddef>
#include <fstream>
#include <istream>
#include <set>
#include <string>
#include <string_view>
#include <unordered_map>
#include <utility>
#include <vector>

namespace CGAL_tubes {
namespace IO {
namespace internal {

/// Next non-empty line of a Triangle/TetGen file, `#` comments removed; false at the end.
inline bool next_tokens(std::istream& in, std::string& line, long& line_number, std::vector<std::string_view>& f,
                        Input_limits& limits)
{
  while(next_line(in, line, line_number, limits))
  {
    std::string_view text(line);
    const std::size_t hash = text.find('#');
    if(hash != std::string_view::npos) text = text.substr(0, hash);
    split_blanks(text, f);
    if(!f.empty()) return true;
  }
  return false;
}

/// The token lines of one file of the pair, with the current line's number.
struct Token_lines
{
  Token_lines(std::istream& stream, const std::string& file, const Read_options& options)
    : in(stream), limits(file, options)
  {}
  bool next() { return next_tokens(in, line, number, fields, limits); }

  std::istream& in;
  Input_limits limits;
  std::string line;
  long number = 0;
  std::vector<std::string_view> fields;
};

/// The `.node` header `N dim nattr nmarker`, validated.
struct Node_header
{
  long long count = 0, dim = 3;
  long line = 0;
};

inline Node_header read_node_header(Token_lines& t, const std::string& node_file)
{
  if(!t.next()) throw Read_error(node_file, 0, "empty file (no header line)");
  const auto& f = t.fields;
  Node_header h;
  h.line = t.number;
  h.count = read_integer(f[0], "the node count", node_file, t.number);
  h.dim = f.size() > 1 ? read_integer(f[1], "the dimension", node_file, t.number) : 3;
  const long long nattr = f.size() > 2 ? read_integer(f[2], "the attribute count", node_file, t.number) : 0;
  const long long nmarker = f.size() > 3 ? read_integer(f[3], "the marker count", node_file, t.number) : 0;
  if(h.count < 0) throw Read_error(node_file, t.number, "negative node count");
  if(h.dim != 2 && h.dim != 3)
    throw Read_error(node_file, t.number, "dimension " + std::to_string(h.dim) + " (2 or 3 expected)");
  if(nattr < 1)
    throw Read_error(node_file, t.number, "no node attribute, so no radius (the first attribute is the radius)");
  if(nmarker < 0 || nmarker > 1) throw Read_error(node_file, t.number, "marker count must be 0 or 1");
  return h;
}

/// The nodes as read: the vertex of each node index, the line of each vertex, the negative radii.
struct Node_table
{
  std::unordered_map<long long, std::size_t> index_of;
  std::vector<long> lines;
  std::size_t negative_radii = 0;
  long first_negative = 0;
};

/// The sample of the current node line `i x y [z] radius ...`.
template <typename K>
Centerline_sample<K> read_node_line(const Token_lines& t, long long dim, const std::string& node_file,
                                    const Read_options& options, Node_table& table)
{
  const auto& f = t.fields;
  const std::size_t needed = std::size_t(1 + dim + 1);  // index, coordinates, radius
  if(f.size() < needed)
    throw Read_error(node_file, t.number, "a node line needs at least " + std::to_string(needed) + " fields (index, " +
                                            std::to_string(dim) + " coordinates, radius), found " +
                                            std::to_string(f.size()));
  Centerline_sample<K> smp;
  smp.id = read_integer(f[0], "the node index", node_file, t.number);
  double c[3] = {0, 0, 0};
  const char* axes[3] = {"x", "y", "z"};
  for(int a = 0; a < dim; ++a) c[a] = read_double(f[std::size_t(1 + a)], axes[a], node_file, t.number);
  double r = read_double(f[std::size_t(1 + dim)], "the radius (first attribute)", node_file, t.number);
  if(r < 0)
  {
    if(!options.repair_negative_radii)
      throw Read_error(node_file, t.number, "negative radius " + std::string(f[std::size_t(1 + dim)]) + " of node " +
                                              std::to_string(smp.id));
    if(table.negative_radii++ == 0) table.first_negative = t.number;
    r = -r;
  }
  smp.point = typename K::Point_3(c[0], c[1], c[2]);
  smp.radius = r;
  return smp;
}

/// Adds one vertex per node line; refuses a duplicate index and a count other than announced.
template <typename K>
Node_table read_nodes(Token_lines& t, const std::string& node_file, const Read_options& options,
                      Centerline_graph<K>& g)
{
  const Node_header h = read_node_header(t, node_file);
  Node_table table;
  while(t.next())
  {
    if((long long)table.lines.size() == h.count)
      throw Read_error(node_file, t.number, "more node lines than the " + std::to_string(h.count) +
                                              " announced on line " + std::to_string(h.line));
    const Centerline_sample<K> smp = read_node_line<K>(t, h.dim, node_file, options, table);
    const auto ins = table.index_of.emplace(smp.id, table.lines.size());
    if(!ins.second)
      throw Read_error(node_file, t.number, "duplicate node index " + std::to_string(smp.id) + " (first on line " +
                                              std::to_string(table.lines[ins.first->second]) + ")");
    add_vertex(smp, g);
    table.lines.push_back(t.number);
  }
  if((long long)table.lines.size() != h.count)
    throw Read_error(node_file, h.line, "announces " + std::to_string(h.count) + " nodes but the file has " +
                                          std::to_string(table.lines.size()));
  return table;
}

struct Skipped_edges { std::size_t loops = 0, duplicates = 0; };

/// The vertex the current edge line names in field `k` (1 or 2).
inline std::size_t read_edge_end(const Token_lines& t, std::size_t k, const Node_table& nodes,
                                 const std::string& edge_file, const std::string& node_file)
{
  const long long id = read_integer(t.fields[k], k == 1 ? "the first node" : "the second node", edge_file, t.number);
  const auto it = nodes.index_of.find(id);
  if(it == nodes.index_of.end())
    throw Read_error(edge_file, t.number, "unknown node index " + std::to_string(id) + " (not in " + node_file + ")");
  return it->second;
}

/// Adds one edge per edge line, skipping loops and repeated pairs; refuses a count other than announced.
template <typename K>
Skipped_edges read_edges(Token_lines& t, const std::string& edge_file, const std::string& node_file,
                         const Node_table& nodes, Centerline_graph<K>& g)
{
  if(!t.next()) throw Read_error(edge_file, 0, "empty file (no header line)");
  const long edge_header = t.number;
  const long long edge_count = read_integer(t.fields[0], "the edge count", edge_file, t.number);
  if(edge_count < 0) throw Read_error(edge_file, t.number, "negative edge count");
  long long read = 0;
  std::set<std::pair<std::size_t, std::size_t>> seen;
  Skipped_edges skipped;
  while(t.next())
  {
    if(read == edge_count)
      throw Read_error(edge_file, t.number, "more edge lines than the " + std::to_string(edge_count) +
                                              " announced on line " + std::to_string(edge_header));
    ++read;
    if(t.fields.size() < 3)
      throw Read_error(edge_file, t.number, "an edge line needs 3 fields (index, two node indices), found " +
                                              std::to_string(t.fields.size()));
    const std::size_t a = read_edge_end(t, 1, nodes, edge_file, node_file);
    const std::size_t b = read_edge_end(t, 2, nodes, edge_file, node_file);
    if(a == b) { ++skipped.loops; continue; }
    if(!seen.insert(std::minmax(a, b)).second) { ++skipped.duplicates; continue; }
    add_edge(a, b, g);
  }
  if(read != edge_count)
    throw Read_error(edge_file, edge_header, "announces " + std::to_string(edge_count) + " edges but the file has " +
                                               std::to_string(read));
  return skipped;
}

} // namespace internal

/*!
  \brief Reads a Triangle/TetGen `.node` + `.edge` pair (Chaste ships its airway trees so) from
  two streams; `node_file` and `edge_file` name them in errors.

  `.node`: a first line `N dim nattr nmarker` (the last two optional, 0 by default; dim 2 or 3,
  z = 0 for dim 2), then N lines `i x y [z] attr... [marker]`. The FIRST attribute is the radius
  (Chaste's convention), so `nattr` must be at least 1. `.edge`: a first line `M [nmarker]`, then
  M lines `i a b [marker]`, where a and b are node indices as the `.node` file writes them;
  indices may start at 0 or 1 (nodes are found by their index value). `#` starts a comment.
  An edge from a node to itself is skipped, an edge given twice kept once (with warnings). No
  roots are designated; the format name is "node".

  \throws Read_error (file, line, reason) on: a bad header, a count that disagrees with the lines,
  a line with too few fields, a non-numeric, NaN or infinite value, a negative radius (unless
  `options.repair_negative_radii`), a duplicate node index, an edge naming an unknown node.
*/
template <typename K>
Centerline_input<K> read_node_edge(std::istream& nodes, std::istream& edges, const std::string& node_file,
                                   const std::string& edge_file, const Read_options& options = {})
{
  Centerline_input<K> result;
  result.source = node_file;
  result.format = "node";
  internal::Token_lines node_lines(nodes, node_file, options), edge_lines(edges, edge_file, options);
  const internal::Node_table table = internal::read_nodes(node_lines, node_file, options, result.graph);
  const internal::Skipped_edges skipped = internal::read_edges(edge_lines, edge_file, node_file, table, result.graph);
  if(table.negative_radii > 0)
    result.warnings.push_back(std::to_string(table.negative_radii) + " negative radi" +
                              (table.negative_radii > 1 ? "i" : "us") + " (first: line " +
                              std::to_string(table.first_negative) + ") replaced by the absolute value");
  if(skipped.loops > 0) result.warnings.push_back(std::to_string(skipped.loops) + " edge(s) from a node to itself; skipped");
  if(skipped.duplicates > 0)
    result.warnings.push_back(std::to_string(skipped.duplicates) + " edge(s) given twice; kept once");
  internal::finish_centerline_input(result, options);
  return result;
}

/*!
  \brief Reads a `.node` + `.edge` pair; `path` is either file, or their common stem.
  \throws Read_error when either file cannot be opened (naming it); and as the stream overload.
*/
template <typename K>
Centerline_input<K> read_node_edge(const std::string& path, const Read_options& options = {})
{
  std::string stem = path;
  auto ends = [&](const char* ext) { return stem.size() >= 5 && stem.compare(stem.size() - 5, 5, ext) == 0; };
  if(ends(".node") || ends(".edge")) stem.resize(stem.size() - 5);
  const std::string node_file = stem + ".node", edge_file = stem + ".edge";
  std::ifstream nin = internal::open_for_reading(node_file);
  std::ifstream ein = internal::open_for_reading(edge_file, "the .edge file of the pair");
  return read_node_edge<K>(nin, ein, node_file, edge_file, options);
}

} // namespace IO
} // namespace CGAL_tubes

#endif // CGAL_TUBES_IO_READ_NODE_EDGE_H
