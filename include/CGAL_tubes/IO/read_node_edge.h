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
#include <unordered_map>
#include <utility>
#include <vector>

namespace CGAL_tubes {
namespace IO {
namespace internal {

/// Next non-empty line of a Triangle/TetGen file, `#` comments removed; false at the end.
inline bool next_tokens(std::istream& in, std::string& line, long& line_number, std::vector<std::string_view>& f)
{
  while(next_line(in, line, line_number))
  {
    std::string_view text(line);
    const std::size_t hash = text.find('#');
    if(hash != std::string_view::npos) text = text.substr(0, hash);
    split_blanks(text, f);
    if(!f.empty()) return true;
  }
  return false;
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
  std::string line;
  long line_number = 0;
  std::vector<std::string_view> f;

  // .node
  if(!internal::next_tokens(nodes, line, line_number, f)) throw Read_error(node_file, 0, "empty file (no header line)");
  const long header_line = line_number;
  const long long count = internal::read_integer(f[0], "the node count", node_file, line_number);
  const long long dim = f.size() > 1 ? internal::read_integer(f[1], "the dimension", node_file, line_number) : 3;
  const long long nattr = f.size() > 2 ? internal::read_integer(f[2], "the attribute count", node_file, line_number) : 0;
  const long long nmarker = f.size() > 3 ? internal::read_integer(f[3], "the marker count", node_file, line_number) : 0;
  if(count < 0) throw Read_error(node_file, line_number, "negative node count");
  if(dim != 2 && dim != 3)
    throw Read_error(node_file, line_number, "dimension " + std::to_string(dim) + " (2 or 3 expected)");
  if(nattr < 1)
    throw Read_error(node_file, line_number, "no node attribute, so no radius (the first attribute is the radius)");
  if(nmarker < 0 || nmarker > 1) throw Read_error(node_file, line_number, "marker count must be 0 or 1");
  const std::size_t needed = std::size_t(1 + dim + 1);  // index, coordinates, radius
  std::unordered_map<long long, std::size_t> index_of;
  std::vector<long> lines;
  auto& g = result.graph;
  std::size_t negative_radii = 0;
  long first_negative = 0;
  while(internal::next_tokens(nodes, line, line_number, f))
  {
    if((long long)lines.size() == count)
      throw Read_error(node_file, line_number, "more node lines than the " + std::to_string(count) +
                                                 " announced on line " + std::to_string(header_line));
    if(f.size() < needed)
      throw Read_error(node_file, line_number, "a node line needs at least " + std::to_string(needed) +
                                                 " fields (index, " + std::to_string(dim) +
                                                 " coordinates, radius), found " + std::to_string(f.size()));
    Centerline_sample<K> smp;
    smp.id = internal::read_integer(f[0], "the node index", node_file, line_number);
    double c[3] = {0, 0, 0};
    const char* axes[3] = {"x", "y", "z"};
    for(int a = 0; a < dim; ++a) c[a] = internal::read_double(f[std::size_t(1 + a)], axes[a], node_file, line_number);
    double r = internal::read_double(f[std::size_t(1 + dim)], "the radius (first attribute)", node_file, line_number);
    if(r < 0)
    {
      if(!options.repair_negative_radii)
        throw Read_error(node_file, line_number, "negative radius " + std::string(f[std::size_t(1 + dim)]) +
                                                   " of node " + std::to_string(smp.id));
      if(negative_radii++ == 0) first_negative = line_number;
      r = -r;
    }
    const auto ins = index_of.emplace(smp.id, lines.size());
    if(!ins.second)
      throw Read_error(node_file, line_number, "duplicate node index " + std::to_string(smp.id) + " (first on line " +
                                                 std::to_string(lines[ins.first->second]) + ")");
    smp.point = typename K::Point_3(c[0], c[1], c[2]);
    smp.radius = r;
    add_vertex(smp, g);
    lines.push_back(line_number);
  }
  if((long long)lines.size() != count)
    throw Read_error(node_file, header_line, "announces " + std::to_string(count) + " nodes but the file has " +
                                               std::to_string(lines.size()));

  // .edge
  line_number = 0;
  if(!internal::next_tokens(edges, line, line_number, f)) throw Read_error(edge_file, 0, "empty file (no header line)");
  const long edge_header = line_number;
  const long long edge_count = internal::read_integer(f[0], "the edge count", edge_file, line_number);
  if(edge_count < 0) throw Read_error(edge_file, line_number, "negative edge count");
  long long read = 0;
  std::set<std::pair<std::size_t, std::size_t>> seen;
  std::size_t loops = 0, duplicates = 0;
  while(internal::next_tokens(edges, line, line_number, f))
  {
    if(read == edge_count)
      throw Read_error(edge_file, line_number, "more edge lines than the " + std::to_string(edge_count) +
                                                 " announced on line " + std::to_string(edge_header));
    ++read;
    if(f.size() < 3)
      throw Read_error(edge_file, line_number, "an edge line needs 3 fields (index, two node indices), found " +
                                                 std::to_string(f.size()));
    std::size_t end[2];
    for(int k = 0; k < 2; ++k)
    {
      const long long id = internal::read_integer(f[std::size_t(1 + k)], k == 0 ? "the first node" : "the second node",
                                                  edge_file, line_number);
      const auto it = index_of.find(id);
      if(it == index_of.end())
        throw Read_error(edge_file, line_number, "unknown node index " + std::to_string(id) + " (not in " + node_file + ")");
      end[k] = it->second;
    }
    if(end[0] == end[1]) { ++loops; continue; }
    if(!seen.insert(std::minmax(end[0], end[1])).second) { ++duplicates; continue; }
    add_edge(end[0], end[1], g);
  }
  if(read != edge_count)
    throw Read_error(edge_file, edge_header, "announces " + std::to_string(edge_count) + " edges but the file has " +
                                               std::to_string(read));
  if(negative_radii > 0)
    result.warnings.push_back(std::to_string(negative_radii) + " negative radi" + (negative_radii > 1 ? "i" : "us") +
                              " (first: line " + std::to_string(first_negative) + ") replaced by the absolute value");
  if(loops > 0) result.warnings.push_back(std::to_string(loops) + " edge(s) from a node to itself; skipped");
  if(duplicates > 0) result.warnings.push_back(std::to_string(duplicates) + " edge(s) given twice; kept once");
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
