// Copyright (c) 2026 CGAL_tubes developers.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_TUBES_IO_READ_VMV_H
#define CGAL_TUBES_IO_READ_VMV_H

#include <CGAL_tubes/Centerline_graph.h>
#include <CGAL_tubes/IO/Read_error.h>
#include <CGAL_tubes/IO/Read_options.h>
#include <CGAL_tubes/IO/internal/centerline_repairs.h>
#include <CGAL_tubes/IO/internal/text_tokens.h>

#include <algorithm>
#include <cstddef>
#include <fstream>
#include <istream>
#include <limits>
#include <set>
#include <sstream>
#include <string>
#include <string_view>
#include <unordered_map>
#include <utility>
#include <vector>

namespace CGAL_tubes {
namespace IO {

namespace internal {

/// The vertex and strand lists of a VMV file, as written.
struct Vmv_lists
{
  struct Vertex { double x, y, z, r; long long index; long line; };
  struct Strand { std::vector<long long> entries; long long index; long line; };
  std::vector<Vertex> verts;
  std::unordered_map<long long, std::size_t> index_of;
  std::vector<Strand> strands;
  std::size_t negative_radii = 0;
  long first_negative = 0;
};

/// Reads the blocks of a VMV file line by line: the block markers, the counts of $PARAM, the
/// vertex and strand lists; other blocks are read past.
class Vmv_block_reader
{
public:
  Vmv_block_reader(const std::string& file, const Read_options& options) : file_(file), options_(options) {}

  void read(std::istream& in)
  {
    std::string line;
    long line_number = 0;
    std::vector<std::string_view> f;
    Input_limits limits(file_, options_);
    while(next_line(in, line, line_number, limits))
    {
      std::string_view text(line);
      const std::size_t hash = text.find('#');
      if(hash != std::string_view::npos) text = text.substr(0, hash);
      split_blanks(text, f);
      if(f.empty()) continue;
      if(is_marker(f[0])) marker(f[0], line_number);
      else content(f, line_number);
    }
    check_complete();
  }

  const Vmv_lists& lists() const { return lists_; }

private:
  enum class Block { none, param, verts, strands, other };

  static bool ends_with(std::string_view a, std::string_view b)
  {
    return a.size() >= b.size() && a.compare(a.size() - b.size(), b.size(), b) == 0;
  }
  // "$NUM_..." lines hold counts, not markers, even when a name ends in _BEGIN or _END.
  static bool is_marker(std::string_view head)
  {
    return !head.empty() && head.front() == '$' && (ends_with(head, "_BEGIN") || ends_with(head, "_END")) &&
           head.find("NUM_") == std::string_view::npos;
  }

  void marker(std::string_view head, long line_number)
  {
    const bool begin = ends_with(head, "_BEGIN");
    const std::string name(head.substr(1, head.size() - (begin ? 7 : 5)));
    if(begin) open_block(head, name, line_number);
    else close_block(head, name, line_number);
  }

  void open_block(std::string_view head, const std::string& name, long line_number)
  {
    if(block_ != Block::none)
      throw Read_error(file_, line_number, "'" + printable(head) + "' inside an unfinished block opened on line " +
                                             std::to_string(block_line_));
    block_line_ = line_number;
    if(name == "PARAM") { block_ = Block::param; seen_param_ = true; }
    else if(name == "VERT_LIST") { block_ = Block::verts; seen_verts_ = true; }
    else if(name == "STRANDS_LIST") { block_ = Block::strands; seen_strands_ = true; }
    else { block_ = Block::other; other_name_ = name; }
  }

  void close_block(std::string_view head, const std::string& name, long line_number)
  {
    const std::string open = block_ == Block::param ? "PARAM" : block_ == Block::verts ? "VERT_LIST"
                           : block_ == Block::strands ? "STRANDS_LIST" : block_ == Block::other ? other_name_ : "";
    if(name != open)
      throw Read_error(file_, line_number, "'" + printable(head) + "' does not close " +
                         (open.empty() ? std::string("any block") : "the block $" + open + "_BEGIN of line " +
                                                                        std::to_string(block_line_)));
    if(block_ == Block::verts && num_verts_ >= 0 && (long long)lists_.verts.size() != num_verts_)
      throw Read_error(file_, line_number, "NUM_VERTS is " + std::to_string(num_verts_) + " (line " +
                         std::to_string(num_verts_line_) + ") but the vertex list has " +
                         std::to_string(lists_.verts.size()) + " vertices");
    if(block_ == Block::strands && num_strands_ >= 0 && (long long)lists_.strands.size() != num_strands_)
      throw Read_error(file_, line_number, "NUM_STRANDS is " + std::to_string(num_strands_) + " (line " +
                         std::to_string(num_strands_line_) + ") but the strand list has " +
                         std::to_string(lists_.strands.size()) + " strands");
    block_ = Block::none;
  }

  void content(const std::vector<std::string_view>& f, long line_number)
  {
    switch(block_)
    {
      case Block::param: param_line(f, line_number); break;
      case Block::verts: vertex_line(f, line_number); break;
      case Block::strands: strand_line(f, line_number); break;
      case Block::other: break;
      case Block::none:
        throw Read_error(file_, line_number, "'" + printable(f[0]) + "' outside any $..._BEGIN/$..._END block");
    }
  }

  void param_line(const std::vector<std::string_view>& f, long line_number)
  {
    std::string key(f[0]);
    if(!key.empty() && key.front() == '$') key.erase(0, 1);
    if(key != "NUM_VERTS" && key != "NUM_STRANDS" && key != "NUM_ATTRIB_PER_VERT") return;
    if(f.size() < 2) throw Read_error(file_, line_number, key + " has no value");
    const long long v = read_integer(f[1], key, file_, line_number);
    if(v < 0) throw Read_error(file_, line_number, key + " is negative");
    if(key == "NUM_VERTS") { num_verts_ = v; num_verts_line_ = line_number; }
    else if(key == "NUM_STRANDS") { num_strands_ = v; num_strands_line_ = line_number; }
    else
    {
      if(v < 4)
        throw Read_error(file_, line_number, "NUM_ATTRIB_PER_VERT is " + std::to_string(v) +
                                               "; at least 4 (x y z radius) are needed");
      num_attrib_ = v;
    }
  }

  void vertex_line(const std::vector<std::string_view>& f, long line_number)
  {
    const std::size_t expected = num_attrib_ > 0 ? std::size_t(num_attrib_) + 1 : 5;
    if(f.size() < expected || (num_attrib_ > 0 && f.size() != expected))
      throw Read_error(file_, line_number, "a vertex line needs " + std::to_string(expected) +
                         " fields (index x y z radius" + (expected > 5 ? " + attributes" : "") + "), found " +
                         std::to_string(f.size()));
    Vmv_lists::Vertex v;
    v.line = line_number;
    v.index = read_integer(f[0], "vertex index", file_, line_number);
    if(v.index < 0) throw Read_error(file_, line_number, "vertex index " + std::to_string(v.index) + " is negative");
    v.x = read_double(f[1], "x", file_, line_number);
    v.y = read_double(f[2], "y", file_, line_number);
    v.z = read_double(f[3], "z", file_, line_number);
    v.r = read_double(f[4], "radius", file_, line_number);
    if(v.r < 0)
    {
      if(!options_.repair_negative_radii)
        throw Read_error(file_, line_number, "negative radius " + std::string(f[4]) + " of vertex " +
                                               std::to_string(v.index));
      if(lists_.negative_radii++ == 0) lists_.first_negative = line_number;
      v.r = -v.r;
    }
    const auto ins = lists_.index_of.emplace(v.index, lists_.verts.size());
    if(!ins.second)
      throw Read_error(file_, line_number, "duplicate vertex index " + std::to_string(v.index) + " (first on line " +
                                             std::to_string(lists_.verts[ins.first->second].line) + ")");
    lists_.verts.push_back(v);
  }

  void strand_line(const std::vector<std::string_view>& f, long line_number)
  {
    Vmv_lists::Strand st;
    st.line = line_number;
    st.index = read_integer(f[0], "strand index", file_, line_number);
    if(f.size() < 2) throw Read_error(file_, line_number, "strand " + std::to_string(st.index) + " has no vertex");
    for(std::size_t k = 1; k < f.size(); ++k)
      st.entries.push_back(read_integer(f[k], "vertex index " + std::to_string(k) + " of the strand", file_,
                                        line_number));
    lists_.strands.push_back(std::move(st));
  }

  void check_complete() const
  {
    if(block_ != Block::none) throw Read_error(file_, block_line_, "block not closed before the end of the file");
    if(!seen_param_) throw Read_error(file_, 0, "no $PARAM_BEGIN block");
    if(!seen_verts_) throw Read_error(file_, 0, "no $VERT_LIST_BEGIN block");
    if(!seen_strands_) throw Read_error(file_, 0, "no $STRANDS_LIST_BEGIN block");
    if(num_verts_ < 0) throw Read_error(file_, 0, "the $PARAM block has no NUM_VERTS");
    if(num_strands_ < 0) throw Read_error(file_, 0, "the $PARAM block has no NUM_STRANDS");
  }

  const std::string& file_;
  const Read_options& options_;
  Vmv_lists lists_;
  Block block_ = Block::none;
  std::string other_name_;
  long block_line_ = 0;
  long long num_verts_ = -1, num_strands_ = -1, num_attrib_ = -1;
  long num_verts_line_ = 0, num_strands_line_ = 0;
  bool seen_param_ = false, seen_verts_ = false, seen_strands_ = false;
};

/// Each strand as positions in the vertex list; `used` marks the vertices some strand names.
inline std::vector<std::vector<std::size_t>> vmv_resolve_strands(const Vmv_lists& l, const std::string& file,
                                                                 std::vector<char>& used)
{
  long long lo = std::numeric_limits<long long>::max(), hi = std::numeric_limits<long long>::min();
  for(const auto& v : l.verts) { lo = std::min(lo, v.index); hi = std::max(hi, v.index); }
  used.assign(l.verts.size(), 0);
  std::vector<std::vector<std::size_t>> resolved(l.strands.size());
  for(std::size_t k = 0; k < l.strands.size(); ++k)
    for(long long e : l.strands[k].entries)
    {
      const auto it = l.index_of.find(e);
      if(it == l.index_of.end())
        throw Read_error(file, l.strands[k].line,
                         "strand " + std::to_string(l.strands[k].index) + " names vertex " + std::to_string(e) +
                           (l.verts.empty() ? std::string(", but the vertex list is empty")
                                            : ", out of the vertex list (indices " + std::to_string(lo) + ".." +
                                                std::to_string(hi) + ")"));
      resolved[k].push_back(it->second);
      used[it->second] = 1;
    }
  return resolved;
}

/// Adds the used vertices in vertex-list order; returns the graph vertex of each list position.
template <typename K>
std::vector<std::size_t> vmv_add_vertices(const Vmv_lists& l, const std::vector<char>& used, Centerline_input<K>& result)
{
  std::vector<std::size_t> vertex(l.verts.size(), std::numeric_limits<std::size_t>::max());
  std::size_t unused = 0;
  for(std::size_t i = 0; i < l.verts.size(); ++i)
  {
    if(!used[i]) { ++unused; continue; }
    Centerline_sample<K> smp;
    smp.point = typename K::Point_3(l.verts[i].x, l.verts[i].y, l.verts[i].z);
    smp.radius = l.verts[i].r;
    smp.id = l.verts[i].index;
    vertex[i] = add_vertex(smp, result.graph);
  }
  if(unused > 0)
    result.warnings.push_back(std::to_string(unused) + " vertex" + (unused > 1 ? "es" : "") + " in no strand; ignored");
  return vertex;
}

/// Consecutive entries of each strand become edges, each pair once.
template <typename K>
void vmv_add_edges(const std::vector<std::vector<std::size_t>>& resolved, const std::vector<std::size_t>& vertex,
                   Centerline_graph<K>& g)
{
  std::set<std::pair<std::size_t, std::size_t>> seen;
  for(const auto& st : resolved)
    for(std::size_t k = 1; k < st.size(); ++k)
    {
      std::size_t a = vertex[st[k - 1]], b = vertex[st[k]];
      if(a == b) continue;
      if(a > b) std::swap(a, b);
      if(seen.insert({a, b}).second) add_edge(a, b, g);
    }
}

} // namespace internal

/*!
  \brief Reads a VMV vasculature morphology (VessMorphoVis, Ultraliser, NeuroMorphoVis) from a stream.

  Layout, as those tools write it:
  \code
  $PARAM_BEGIN
  $NUM_VERTS 4            (Ultraliser; the Python writers write "NUM_VERTS<tab>4")
  $NUM_STRANDS 2
  NUM_ATTRIB_PER_VERT 4   (optional: x y z r)
  $PARAM_END
  $VERT_LIST_BEGIN
  1 x y z r               (index, then the attributes)
  ...
  $VERT_LIST_END
  $STRANDS_LIST_BEGIN
  1 1 2 3                 (strand index, then the vertex indices along the strand)
  2 2 4
  $STRANDS_LIST_END
  \endcode
  Every writer numbers vertices 1..N in list order and VessMorphoVis resolves a strand entry k
  as the k-th vertex (1-based). This reader resolves it through the vertex's index field, which
  is the same for those files and stays right for a file numbered from 0. A vertex listed in
  several strands is a junction (one sample, shared). Consecutive entries of a strand become
  edges; an edge given twice is kept once. Other blocks (`$CONNECTIVITY_LIST_BEGIN`, simulation
  data, ...) are skipped, `#` starts a comment. Vertices that belong to no strand are dropped
  with a warning. No roots are designated.

  \throws Read_error (file, line, reason) on: a missing block or count, a count that disagrees
  with its list (NUM_VERTS, NUM_STRANDS), a vertex line with too few fields, a non-numeric,
  NaN or infinite value, a negative radius (unless `options.repair_negative_radii`), a
  duplicate vertex index, a strand entry naming no vertex, a strand with no vertex.
*/
template <typename K>
Centerline_input<K> read_VMV(std::istream& in, const std::string& file_name, const Read_options& options = {})
{
  Centerline_input<K> result;
  result.source = file_name;
  result.format = "vmv";
  internal::Vmv_block_reader reader(file_name, options);
  reader.read(in);
  const internal::Vmv_lists& lists = reader.lists();
  if(lists.negative_radii > 0)
    result.warnings.push_back(std::to_string(lists.negative_radii) + " negative radi" +
                              (lists.negative_radii > 1 ? "i" : "us") + " (first: line " +
                              std::to_string(lists.first_negative) + ") replaced by the absolute value");
  std::vector<char> used;
  const auto resolved = internal::vmv_resolve_strands(lists, file_name, used);
  const std::vector<std::size_t> vertex = internal::vmv_add_vertices(lists, used, result);
  internal::vmv_add_edges(resolved, vertex, result.graph);
  internal::finish_centerline_input(result, options);
  return result;
}

/*!
  \brief Reads a VMV file; see the stream overload.
  \throws Read_error `(path, 0, "cannot open ...")` when the file cannot be read.
*/
template <typename K>
Centerline_input<K> read_VMV(const std::string& path, const Read_options& options = {})
{
  std::ifstream in = internal::open_for_reading(path);
  return read_VMV<K>(in, path, options);
}

} // namespace IO
} // namespace CGAL_tubes

#endif // CGAL_TUBES_IO_READ_VMV_H
