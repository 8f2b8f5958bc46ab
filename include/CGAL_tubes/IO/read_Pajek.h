// Copyright (c) 2026 CGAL_tubes developers.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_TUBES_IO_READ_PAJEK_H
#define CGAL_TUBES_IO_READ_PAJEK_H

#include <CGAL_tubes/Centerline_graph.h>
#include <CGAL_tubes/IO/Read_error.h>
#include <CGAL_tubes/IO/Read_options.h>
#include <CGAL_tubes/IO/internal/centerline_repairs.h>
#include <CGAL_tubes/IO/internal/text_tokens.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>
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

struct Pajek_field
{
  std::string_view text;
  bool quoted = false;
};

/// Splits a Pajek line into fields: blanks separate, `"..."` and `[...]` are one field each.
inline void pajek_fields(std::string_view s, std::vector<Pajek_field>& out, const std::string& file, long line)
{
  out.clear();
  std::size_t i = 0;
  while(i < s.size())
  {
    while(i < s.size() && is_blank(s[i])) ++i;
    if(i >= s.size()) break;
    const char close = s[i] == '"' ? '"' : s[i] == '[' ? ']' : 0;
    if(close != 0)
    {
      const std::size_t end = s.find(close, i + 1);
      if(end == std::string_view::npos)
        throw Read_error(file, line, std::string("a '") + s[i] + "' that is not closed by '" + close + "' on its line");
      out.push_back({s.substr(i + 1, end - i - 1), true});
      i = end + 1;
      continue;
    }
    const std::size_t b = i;
    while(i < s.size() && !is_blank(s[i])) ++i;
    out.push_back({s.substr(b, i - b), false});
  }
}

/// One vertex as its line gave it.
struct Pajek_vertex
{
  double xyz[3] = {0, 0, 0};
  double radius = -1;  // -1: none given
  bool has_position = false;
  long line = 0;
  long long id = 0;
};

/// Parses "x y z", "[x, y, z]" or "x,y" (a `pos` value) into `xyz`; false unless 2 or 3 numbers.
inline bool pajek_parse_position(std::string_view text, double xyz[3])
{
  std::string s(text);
  for(char& c : s)
    if(c == ',' || c == '[' || c == ']' || c == '(' || c == ')') c = ' ';
  std::vector<std::string_view> f;
  split_blanks(s, f);
  if(f.size() < 2 || f.size() > 3) return false;
  xyz[2] = 0;
  for(std::size_t k = 0; k < f.size(); ++k)
    if(parse_double(f[k], xyz[k]) != Number_status::ok) return false;
  return true;
}

/// What the attribute parsing counts for the warnings: ignored attributes, repaired negative radii.
struct Pajek_counts
{
  bool repair_negative = false;
  std::size_t ignored = 0, negative = 0;
  long first_negative = 0;
};

/// The radius an attribute gives (`r`, `radius`, or half of `d`, `diameter`), -1 for another key.
inline double pajek_radius_attribute(const std::string& key, const Pajek_field& value, Pajek_counts& counts,
                                     const std::string& file, long line)
{
  const bool radius = key == "r" || key == "radius" || key == "radii" || key == "rad";
  const bool diameter = key == "d" || key == "diameter" || key == "diam";
  if(!radius && !diameter) return -1;
  double v = read_double(value.text, "attribute '" + key + "'", file, line);
  if(v < 0)
  {
    if(!counts.repair_negative)
      throw Read_error(file, line, "negative " + std::string(radius ? "radius " : "diameter ") + std::string(value.text));
    if(counts.negative++ == 0) counts.first_negative = line;
    v = -v;
  }
  return radius ? v : 0.5 * v;
}

/// Reads the key/value attributes from field `k` on: position and radius kept, others counted.
inline void pajek_attributes(const std::vector<Pajek_field>& f, std::size_t k, Pajek_vertex& v, Pajek_counts& counts,
                             const std::string& file, long line)
{
  static const char* const shapes[] = {"ellipse", "box", "diamond", "triangle", "cross", "empty", "man", "woman"};
  for(; k < f.size(); ++k)
  {
    const std::string key = normalized_name(f[k].text);
    if(std::find(std::begin(shapes), std::end(shapes), key) != std::end(shapes)) continue;
    if(k + 1 >= f.size()) throw Read_error(file, line, "attribute '" + std::string(f[k].text) + "' without a value");
    const Pajek_field& value = f[++k];
    if(key == "pos" || key == "position" || key == "coords" || key == "xyz")
    {
      if(!pajek_parse_position(value.text, v.xyz))
        throw Read_error(file, line, "attribute '" + std::string(f[k - 1].text) + "' needs 2 or 3 numbers, got '" +
                                       std::string(value.text.substr(0, 60)) + "'");
      v.has_position = true;
      continue;
    }
    const double r = pajek_radius_attribute(key, value, counts, file, line);
    if(r >= 0) v.radius = r;
    else ++counts.ignored;
  }
}

/// A vertex line `id [label] [x y [z]] [key value]...`; returns its id.
inline long long pajek_vertex_line(const std::vector<Pajek_field>& f, long long count, Pajek_vertex& v,
                                   Pajek_counts& counts, const std::string& file, long line)
{
  const long long id = read_integer(f[0].text, "the vertex id", file, line);
  if(id < 1 || id > count)
    throw Read_error(file, line, "vertex id " + std::to_string(id) + " outside 1.." + std::to_string(count) +
                                   " (the count of the *Vertices line)");
  std::size_t k = 1;
  double probe = 0;
  if(k < f.size() && (f[k].quoted || parse_double(f[k].text, probe) != Number_status::ok)) ++k;  // the label
  std::size_t coordinates = 0;
  while(k < f.size() && coordinates < 3 && !f[k].quoted)
  {
    const Number_status st = parse_double(f[k].text, v.xyz[coordinates]);
    if(st == Number_status::not_finite)  // 1e400, nan: a coordinate, not an attribute name
      throw Read_error(file, line, number_error(st, std::string(1, "xyz"[coordinates]) + " of vertex " + std::to_string(id),
                                                f[k].text));
    if(st != Number_status::ok) break;
    ++coordinates;
    ++k;
  }
  if(coordinates == 1) throw Read_error(file, line, "vertex " + std::to_string(id) + " has one coordinate (2 or 3 expected)");
  v.has_position = coordinates >= 2;
  v.line = line;
  v.id = id;
  pajek_attributes(f, k, v, counts, file, line);
  return id;
}

/// What the edge sections gave: the pairs, each vertex's largest incident edge radius, skips.
/// Keyed by the vertex index (id - 1) and as large as the edge lines read, not the announced count.
struct Pajek_edges
{
  std::vector<std::pair<std::size_t, std::size_t>> pairs;
  std::unordered_map<std::size_t, double> largest_radius;
  std::size_t loops = 0, duplicates = 0;
  std::set<std::pair<std::size_t, std::size_t>> seen;
};

inline std::size_t pajek_edge_end(const Pajek_field& f, long long count, const std::string& file, long line)
{
  const long long id = read_integer(f.text, "the vertex id", file, line);
  if(id < 1 || id > count)
    throw Read_error(file, line, "edge names vertex " + std::to_string(id) + ", not in 1.." + std::to_string(count));
  return std::size_t(id - 1);
}

inline void pajek_add_edge(Pajek_edges& e, std::size_t a, std::size_t b, double radius)
{
  if(radius >= 0)
    for(std::size_t v : {a, b})
    {
      const auto r = e.largest_radius.emplace(v, radius).first;
      r->second = std::max(r->second, radius);
    }
  if(a == b) { ++e.loops; return; }
  if(!e.seen.insert(std::minmax(a, b)).second) { ++e.duplicates; return; }
  e.pairs.emplace_back(a, b);
}

/// An `*Edges`/`*Arcs` line `a b [weight] [key value]...` or an `*Edgeslist` line `a b c ...`.
inline void pajek_edge_line(const std::vector<Pajek_field>& f, bool list, long long count, Pajek_edges& e,
                            Pajek_counts& counts, const std::string& file, long line)
{
  if(f.size() < 2) throw Read_error(file, line, "an edge line needs two vertex ids, found " + std::to_string(f.size()) + " field");
  const std::size_t a = pajek_edge_end(f[0], count, file, line);
  if(list)
  {
    for(std::size_t k = 1; k < f.size(); ++k) pajek_add_edge(e, a, pajek_edge_end(f[k], count, file, line), -1);
    return;
  }
  const std::size_t b = pajek_edge_end(f[1], count, file, line);
  std::size_t k = 2;
  double weight = 0;
  if(k < f.size() && !f[k].quoted && parse_double(f[k].text, weight) == Number_status::ok) ++k;
  Pajek_vertex attributes;
  pajek_attributes(f, k, attributes, counts, file, line);
  pajek_add_edge(e, a, b, attributes.radius);
}

/// The vertex lines read, in the order read; the ids seen, so that a huge announced count costs
/// nothing before its lines exist (a fuzzed `*Vertices 58888888` allocated 2.8 GB up front).
struct Pajek_vertex_lines
{
  std::vector<Pajek_vertex> read;
  std::unordered_map<long long, long> line_of;  // id -> the line that gave it

  void add(const Pajek_vertex& v, const std::string& file)
  {
    const auto slot = line_of.emplace(v.id, v.line);
    if(!slot.second)
      throw Read_error(file, v.line, "vertex " + std::to_string(v.id) + " given twice (first on line " +
                                       std::to_string(slot.first->second) + ")");
    read.push_back(v);
  }
};

/// The graph of the read vertices and edges; refuses a vertex without a line, a position or a radius.
/// The ids are distinct and in 1..count, so once sorted, the i-th line read is vertex i + 1 unless
/// a vertex before it has no line.
template <typename K>
void pajek_build_graph(Pajek_vertex_lines& lines, long long count, const Pajek_edges& edges, long count_line,
                       const std::string& file, Centerline_graph<K>& g)
{
  std::vector<Pajek_vertex>& vertices = lines.read;
  std::sort(vertices.begin(), vertices.end(), [](const Pajek_vertex& a, const Pajek_vertex& b) { return a.id < b.id; });
  for(std::size_t i = 0; i < std::size_t(count); ++i)
  {
    const std::string name = "vertex " + std::to_string(i + 1);
    if(i >= vertices.size() || vertices[i].id != (long long)i + 1)
      throw Read_error(file, count_line, name + " of the " + std::to_string(count) +
                                           " announced has no line, so no position");
    Pajek_vertex& v = vertices[i];
    if(!v.has_position) throw Read_error(file, v.line, name + " has no position (x y z after the label, or pos \"[x y z]\")");
    if(v.radius < 0)
    {
      const auto r = edges.largest_radius.find(i);
      if(r != edges.largest_radius.end()) v.radius = r->second;
    }
    if(v.radius < 0)
      throw Read_error(file, v.line, name + " has no radius (an 'r' or 'radius' attribute on the vertex or on one of its edges)");
    Centerline_sample<K> s;
    s.point = typename K::Point_3(v.xyz[0], v.xyz[1], v.xyz[2]);
    s.radius = v.radius;
    s.id = (long long)i + 1;
    add_vertex(s, g);
  }
  for(const auto& e : edges.pairs) add_edge(e.first, e.second, g);
}

enum class Pajek_section { none, vertices, edges, edge_list, other };

/// The section a `*` line opens; refuses the ones that cannot describe a centerline.
inline Pajek_section pajek_section(const std::vector<Pajek_field>& f, const std::string& file, long line)
{
  const std::string name = normalized_name(f[0].text.substr(1));
  if(name == "vertices") return Pajek_section::vertices;
  if(name == "edges" || name == "arcs") return Pajek_section::edges;
  if(name == "edgeslist" || name == "edgelist" || name == "arcslist" || name == "arclist") return Pajek_section::edge_list;
  if(name == "network") return Pajek_section::none;
  if(name == "matrix")
    throw Read_error(file, line, "*Matrix sections are not supported (write the edges as *Edges lines)");
  return Pajek_section::other;
}

} // namespace internal

/*!
  \brief Reads a Pajek graph (`.net`, `.pajek`; VascularGraph and VesselVio export vessel
  networks so) from a stream.

  `*Vertices n` is followed by lines `id [label] [x y [z]] [key value]...` with ids 1..n; a
  position is the numbers after the label or a `pos` attribute (`pos "[x y z]"`, which wins), a
  radius the attribute `r` or `radius` (or half of `d`, `diameter`). `*Edges` and `*Arcs` lines
  are `a b [weight] [key value]...`, `*Edgeslist` / `*Arcslist` lines `a b c ...` (a joined to
  each); an edge's `r` or `radius` gives a radius to a vertex that has none (the largest of its
  edges). Arcs are edges (direction is dropped); an edge from a vertex to itself is skipped and a
  pair given twice kept once, with warnings. Lines starting with `%` are comments; `*Network`
  lines are skipped; the first section of another kind (`*Partition`, `*Vector`, ...) ends the
  network, with a warning. Pajek's drawing attributes (shapes, colours, `x_fact`, ...) are
  ignored, with a count. Graphs may have cycles. No roots are designated; the format name is
  "pajek".

  \throws Read_error (file, line, reason) on: a line before `*Vertices`, a bad vertex count, a
  vertex id outside 1..n or given twice, a non-numeric value, a `pos` without 2 or 3 numbers, an
  attribute without a value, a quote or bracket not closed on its line, a negative radius (unless
  `options.repair_negative_radii`: |r| with a warning), an edge
  with fewer than two ids or naming an unknown vertex, a `*Matrix` section, and a vertex without a
  position or without a radius (naming it).
*/
template <typename K>
Centerline_input<K> read_Pajek(std::istream& in, const std::string& file, const Read_options& options = {})
{
  using namespace internal;
  Centerline_input<K> result;
  result.source = file;
  result.format = "pajek";
  Pajek_vertex_lines vertices;
  Pajek_edges edges;
  Pajek_counts counts;
  counts.repair_negative = options.repair_negative_radii;
  long long count = -1;
  long count_line = 0;
  Pajek_section section = Pajek_section::none;
  std::string line, stopped_at;
  long number = 0;
  std::vector<Pajek_field> f;
  Input_limits limits(file, options);
  while(stopped_at.empty() && next_line(in, line, number, limits))
  {
    const std::string_view text = trim(line);
    if(text.empty() || text.front() == '%') continue;
    pajek_fields(text, f, file, number);
    if(f[0].text.front() == '*' && !f[0].quoted)
    {
      section = pajek_section(f, file, number);
      if(section == Pajek_section::vertices)
      {
        if(count >= 0) throw Read_error(file, number, "a second *Vertices line (the first is line " + std::to_string(count_line) + ")");
        if(f.size() < 2) throw Read_error(file, number, "*Vertices without a vertex count");
        count = read_integer(f[1].text, "the vertex count", file, number);
        if(count < 0) throw Read_error(file, number, "negative vertex count");
        if(std::uint64_t(count) > options.max_samples)
          throw Read_error(file, number, "vertex count " + std::to_string(count) + " is more than the limit of " +
                                           std::to_string(options.max_samples) +
                                           " samples (Read_options::max_samples, --max-samples)");
        count_line = number;
      }
      else if(section == Pajek_section::other) stopped_at = std::string(f[0].text) + " on line " + std::to_string(number);
      else if(count < 0 && section != Pajek_section::none)
        throw Read_error(file, number, std::string(f[0].text) + " before the *Vertices line");
      continue;
    }
    if(section == Pajek_section::none)
      throw Read_error(file, number, "a data line outside any section (a Pajek network starts with '*Vertices n')");
    if(section == Pajek_section::vertices)
    {
      Pajek_vertex v;
      pajek_vertex_line(f, count, v, counts, file, number);
      vertices.add(v, file);
    }
    else pajek_edge_line(f, section == Pajek_section::edge_list, count, edges, counts, file, number);
  }
  if(count < 0) throw Read_error(file, 0, "no *Vertices line (not a Pajek network)");
  pajek_build_graph(vertices, count, edges, count_line, file, result.graph);
  if(!stopped_at.empty()) result.warnings.push_back("the network ends at " + stopped_at + "; the rest of the file was ignored");
  if(counts.ignored > 0)
    result.warnings.push_back(std::to_string(counts.ignored) + " attribute(s) other than position and radius ignored");
  if(counts.negative > 0)
    result.warnings.push_back(std::to_string(counts.negative) + " negative radi" + (counts.negative > 1 ? "i" : "us") +
                              " (first: line " + std::to_string(counts.first_negative) + ") replaced by the absolute value");
  if(edges.loops > 0) result.warnings.push_back(std::to_string(edges.loops) + " edge(s) from a vertex to itself; skipped");
  if(edges.duplicates > 0) result.warnings.push_back(std::to_string(edges.duplicates) + " edge(s) given twice; kept once");
  finish_centerline_input(result, options);
  return result;
}

/*!
  \brief Reads a Pajek file; see the stream overload for the format and the rules.
  \throws Read_error `(path, 0, "cannot open ...")` when the file cannot be read.
*/
template <typename K>
Centerline_input<K> read_Pajek(const std::string& path, const Read_options& options = {})
{
  std::ifstream in = internal::open_for_reading(path);
  return read_Pajek<K>(in, path, options);
}

} // namespace IO
} // namespace CGAL_tubes

#endif // CGAL_TUBES_IO_READ_PAJEK_H
