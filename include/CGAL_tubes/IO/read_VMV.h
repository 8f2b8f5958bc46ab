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
#include <unordered_map>
#include <utility>
#include <vector>

namespace CGAL_tubes {
namespace IO {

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

  enum class Block { none, param, verts, strands, other };
  Block block = Block::none;
  std::string other_name;
  long block_line = 0;
  long long num_verts = -1, num_strands = -1, num_attrib = -1;
  long num_verts_line = 0, num_strands_line = 0;
  bool seen_param = false, seen_verts = false, seen_strands = false;

  struct Vertex { double x, y, z, r; long long index; long line; };
  std::vector<Vertex> verts;
  std::unordered_map<long long, std::size_t> index_of;
  struct Strand { std::vector<long long> entries; long long index; long line; };
  std::vector<Strand> strands;
  std::size_t negative_radii = 0;
  long first_negative = 0;

  std::string line;
  long line_number = 0;
  std::vector<std::string_view> f;
  auto ends_with = [](std::string_view a, std::string_view b) {
    return a.size() >= b.size() && a.compare(a.size() - b.size(), b.size(), b) == 0;
  };
  while(internal::next_line(in, line, line_number))
  {
    std::string_view text(line);
    const std::size_t hash = text.find('#');
    if(hash != std::string_view::npos) text = text.substr(0, hash);
    internal::split_blanks(text, f);
    if(f.empty()) continue;
    const std::string_view head = f[0];
    if(!head.empty() && head.front() == '$' && (ends_with(head, "_BEGIN") || ends_with(head, "_END")) &&
       head.find("NUM_") == std::string_view::npos)
    {
      const bool begin = ends_with(head, "_BEGIN");
      const std::string name(head.substr(1, head.size() - (begin ? 7 : 5)));
      if(begin)
      {
        if(block != Block::none)
          throw Read_error(file_name, line_number, "'" + std::string(head) + "' inside an unfinished block opened on line " +
                                                     std::to_string(block_line));
        block_line = line_number;
        if(name == "PARAM") { block = Block::param; seen_param = true; }
        else if(name == "VERT_LIST") { block = Block::verts; seen_verts = true; }
        else if(name == "STRANDS_LIST") { block = Block::strands; seen_strands = true; }
        else { block = Block::other; other_name = name; }
      }
      else
      {
        const std::string open = block == Block::param ? "PARAM" : block == Block::verts ? "VERT_LIST"
                               : block == Block::strands ? "STRANDS_LIST" : block == Block::other ? other_name : "";
        if(name != open)
          throw Read_error(file_name, line_number, "'" + std::string(head) + "' does not close " +
                             (open.empty() ? std::string("any block") : "the block $" + open + "_BEGIN of line " +
                                                                            std::to_string(block_line)));
        if(block == Block::verts && num_verts >= 0 && (long long)verts.size() != num_verts)
          throw Read_error(file_name, line_number, "NUM_VERTS is " + std::to_string(num_verts) + " (line " +
                             std::to_string(num_verts_line) + ") but the vertex list has " +
                             std::to_string(verts.size()) + " vertices");
        if(block == Block::strands && num_strands >= 0 && (long long)strands.size() != num_strands)
          throw Read_error(file_name, line_number, "NUM_STRANDS is " + std::to_string(num_strands) + " (line " +
                             std::to_string(num_strands_line) + ") but the strand list has " +
                             std::to_string(strands.size()) + " strands");
        block = Block::none;
      }
      continue;
    }
    switch(block)
    {
      case Block::param:
      {
        std::string key(head);
        if(!key.empty() && key.front() == '$') key.erase(0, 1);
        if(key != "NUM_VERTS" && key != "NUM_STRANDS" && key != "NUM_ATTRIB_PER_VERT") break;
        if(f.size() < 2) throw Read_error(file_name, line_number, key + " has no value");
        const long long v = internal::read_integer(f[1], key, file_name, line_number);
        if(v < 0) throw Read_error(file_name, line_number, key + " is negative");
        if(key == "NUM_VERTS") { num_verts = v; num_verts_line = line_number; }
        else if(key == "NUM_STRANDS") { num_strands = v; num_strands_line = line_number; }
        else
        {
          if(v < 4)
            throw Read_error(file_name, line_number, "NUM_ATTRIB_PER_VERT is " + std::to_string(v) +
                                                       "; at least 4 (x y z radius) are needed");
          num_attrib = v;
        }
        break;
      }
      case Block::verts:
      {
        const std::size_t expected = num_attrib > 0 ? std::size_t(num_attrib) + 1 : 5;
        if(f.size() < expected || (num_attrib > 0 && f.size() != expected))
          throw Read_error(file_name, line_number, "a vertex line needs " + std::to_string(expected) +
                             " fields (index x y z radius" + (expected > 5 ? " + attributes" : "") +
                             "), found " + std::to_string(f.size()));
        Vertex v;
        v.line = line_number;
        v.index = internal::read_integer(f[0], "vertex index", file_name, line_number);
        v.x = internal::read_double(f[1], "x", file_name, line_number);
        v.y = internal::read_double(f[2], "y", file_name, line_number);
        v.z = internal::read_double(f[3], "z", file_name, line_number);
        v.r = internal::read_double(f[4], "radius", file_name, line_number);
        if(v.r < 0)
        {
          if(!options.repair_negative_radii)
            throw Read_error(file_name, line_number, "negative radius " + std::string(f[4]) + " of vertex " +
                                                       std::to_string(v.index));
          if(negative_radii++ == 0) first_negative = line_number;
          v.r = -v.r;
        }
        const auto ins = index_of.emplace(v.index, verts.size());
        if(!ins.second)
          throw Read_error(file_name, line_number, "duplicate vertex index " + std::to_string(v.index) +
                             " (first on line " + std::to_string(verts[ins.first->second].line) + ")");
        verts.push_back(v);
        break;
      }
      case Block::strands:
      {
        Strand st;
        st.line = line_number;
        st.index = internal::read_integer(f[0], "strand index", file_name, line_number);
        if(f.size() < 2)
          throw Read_error(file_name, line_number, "strand " + std::to_string(st.index) + " has no vertex");
        for(std::size_t k = 1; k < f.size(); ++k)
          st.entries.push_back(internal::read_integer(f[k], "vertex index " + std::to_string(k) + " of the strand",
                                                      file_name, line_number));
        strands.push_back(std::move(st));
        break;
      }
      case Block::other: break;
      case Block::none:
        throw Read_error(file_name, line_number, "'" + std::string(head) + "' outside any $..._BEGIN/$..._END block");
    }
  }
  if(block != Block::none)
    throw Read_error(file_name, block_line, "block not closed before the end of the file");
  if(!seen_param) throw Read_error(file_name, 0, "no $PARAM_BEGIN block");
  if(!seen_verts) throw Read_error(file_name, 0, "no $VERT_LIST_BEGIN block");
  if(!seen_strands) throw Read_error(file_name, 0, "no $STRANDS_LIST_BEGIN block");
  if(num_verts < 0) throw Read_error(file_name, 0, "the $PARAM block has no NUM_VERTS");
  if(num_strands < 0) throw Read_error(file_name, 0, "the $PARAM block has no NUM_STRANDS");
  if(negative_radii > 0)
    result.warnings.push_back(std::to_string(negative_radii) + " negative radi" + (negative_radii > 1 ? "i" : "us") +
                              " (first: line " + std::to_string(first_negative) + ") replaced by the absolute value");

  // Resolve the strands; keep only vertices some strand uses, in vertex-list order.
  const std::size_t none = std::numeric_limits<std::size_t>::max();
  long long lo = std::numeric_limits<long long>::max(), hi = std::numeric_limits<long long>::min();
  for(const Vertex& v : verts) { lo = std::min(lo, v.index); hi = std::max(hi, v.index); }
  std::vector<char> used(verts.size(), 0);
  std::vector<std::vector<std::size_t>> resolved(strands.size());
  for(std::size_t k = 0; k < strands.size(); ++k)
    for(long long e : strands[k].entries)
    {
      const auto it = index_of.find(e);
      if(it == index_of.end())
        throw Read_error(file_name, strands[k].line,
                         "strand " + std::to_string(strands[k].index) + " names vertex " + std::to_string(e) +
                           (verts.empty() ? std::string(", but the vertex list is empty")
                                          : ", out of the vertex list (indices " + std::to_string(lo) + ".." +
                                              std::to_string(hi) + ")"));
      resolved[k].push_back(it->second);
      used[it->second] = 1;
    }
  auto& g = result.graph;
  std::vector<std::size_t> vertex(verts.size(), none);
  std::size_t unused = 0;
  for(std::size_t i = 0; i < verts.size(); ++i)
  {
    if(!used[i]) { ++unused; continue; }
    Centerline_sample<K> smp;
    smp.point = typename K::Point_3(verts[i].x, verts[i].y, verts[i].z);
    smp.radius = verts[i].r;
    smp.id = verts[i].index;
    vertex[i] = add_vertex(smp, g);
  }
  if(unused > 0)
    result.warnings.push_back(std::to_string(unused) + " vertex" + (unused > 1 ? "es" : "") +
                              " in no strand; ignored");
  std::set<std::pair<std::size_t, std::size_t>> seen;
  for(const auto& st : resolved)
    for(std::size_t k = 1; k < st.size(); ++k)
    {
      std::size_t a = vertex[st[k - 1]], b = vertex[st[k]];
      if(a == b) continue;
      if(a > b) std::swap(a, b);
      if(seen.insert({a, b}).second) add_edge(a, b, g);
    }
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
