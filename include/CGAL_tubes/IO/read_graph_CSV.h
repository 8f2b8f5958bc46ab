// Copyright (c) 2026 CGAL_tubes developers.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_TUBES_IO_READ_GRAPH_CSV_H
#define CGAL_TUBES_IO_READ_GRAPH_CSV_H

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
namespace internal {

/// A delimited table: header names (as written), rows with their line numbers.
struct CSV_table
{
  std::vector<std::string> header;
  long header_line = 0;
  std::vector<std::vector<std::string>> rows;
  std::vector<long> lines;
};

inline CSV_table read_csv_table(std::istream& in, const std::string& file, const Read_options& options)
{
  Input_limits limits(file, options);
  CSV_table t;
  std::string line;
  long line_number = 0;
  char sep = 0;
  std::vector<std::string_view> f;
  while(next_line(in, line, line_number, limits))
  {
    if(trim(line).empty()) continue;
    if(sep == 0)
    {
      // The separator is the most frequent of ';' ',' tab in the header line.
      const char candidates[] = {';', ',', '\t'};
      std::size_t best = 0;
      for(char c : candidates)
      {
        const std::size_t k = std::size_t(std::count(line.begin(), line.end(), c));
        if(k > best) { best = k; sep = c; }
      }
      if(sep == 0) throw Read_error(file, line_number, "no separator (';', ',' or tab) in the header line");
      split_on(line, sep, f);
      for(auto s : f) t.header.emplace_back(s);
      t.header_line = line_number;
      continue;
    }
    split_on(line, sep, f);
    t.rows.emplace_back(f.begin(), f.end());
    t.lines.push_back(line_number);
  }
  if(t.header.empty()) throw Read_error(file, 0, "empty file (no header line)");
  return t;
}

/// Column whose normalized name is that of the first of `names` present; -1 when none.
inline int csv_column(const CSV_table& t, const std::vector<std::string>& names)
{
  for(const std::string& n : names)
    for(std::size_t c = 0; c < t.header.size(); ++c)
      if(normalized_name(t.header[c]) == normalized_name(n)) return int(c);
  return -1;
}

inline std::string csv_list(const std::vector<std::string>& names)
{
  std::string s;
  for(std::size_t k = 0; k < names.size(); ++k) s += (k ? ", " : "") + names[k];
  return s;
}

/// The radius column: an exact name by priority, else a diameter name (halved), else the first
/// column naming an average radius, else the first naming a radius; never a deviation ("std").
struct CSV_radius_column { int column = -1; double scale = 1; };
inline CSV_radius_column csv_radius_column(const CSV_table& t)
{
  static const std::vector<std::string> radius_names = {
    "radius", "r", "avgradiusavg", "avgradius", "meanradius", "radiusavg", "radiusmean",
    "averageradius", "maximuminscribedsphereradius"};
  static const std::vector<std::string> diameter_names = {"diameter", "d", "diam", "avgdiameter",
                                                          "meandiameter", "averagediameter"};
  CSV_radius_column out;
  if((out.column = csv_column(t, radius_names)) >= 0) return out;
  if((out.column = csv_column(t, diameter_names)) >= 0) { out.scale = 0.5; return out; }
  for(int pass = 0; pass < 2; ++pass)
    for(std::size_t c = 0; c < t.header.size(); ++c)
    {
      const std::string n = normalized_name(t.header[c]);
      if(n.find("radius") == std::string::npos || n.find("std") != std::string::npos) continue;
      if(pass == 0 && n.find("avg") == std::string::npos && n.find("mean") == std::string::npos) continue;
      out.column = int(c);
      return out;
    }
  return out;
}

inline const std::string& csv_field(const CSV_table& t, std::size_t row, int column, const std::string& file)
{
  const auto& r = t.rows[row];
  if(std::size_t(column) >= r.size())
    throw Read_error(file, t.lines[row], "missing field '" + t.header[std::size_t(column)] + "' (the row has " +
                                           std::to_string(r.size()) + " fields, the header " +
                                           std::to_string(t.header.size()) + ")");
  return r[std::size_t(column)];
}

inline bool ends_with_ci(const std::string& s, const std::string& suffix)
{
  if(s.size() < suffix.size()) return false;
  for(std::size_t k = 0; k < suffix.size(); ++k)
  {
    char c = s[s.size() - suffix.size() + k];
    if(c >= 'A' && c <= 'Z') c = char(c - 'A' + 'a');
    if(c != suffix[k]) return false;
  }
  return true;
}

inline bool file_exists(const std::string& path) { return bool(std::ifstream(path)); }

/// The node table's columns, found by name; refuses a table without x, y or z.
struct CSV_node_columns
{
  int id = -1;  ///< -1: the 0-based row index is the id
  int xyz[3] = {-1, -1, -1};
  CSV_radius_column radius;
};

inline CSV_node_columns csv_node_columns(const CSV_table& nt, const std::string& vertex_file)
{
  static const std::vector<std::string> id_names = {"id", "node_id", "node", "vertex_id", "vertex", "index", "idx"};
  std::vector<std::string> xyz_names[3];
  const char* axes[3] = {"x", "y", "z"};
  for(int a = 0; a < 3; ++a)
    for(const char* pattern : {"%", "pos_%", "position_%", "coord_%", "%_coord", "%_pos", "p%", "center_%", "centre_%"})
    {
      std::string n(pattern);
      n.replace(n.find('%'), 1, axes[a]);
      xyz_names[a].push_back(n);
    }
  CSV_node_columns out;
  out.id = csv_column(nt, id_names);
  for(int a = 0; a < 3; ++a)
    if((out.xyz[a] = csv_column(nt, xyz_names[a])) < 0)
      throw Read_error(vertex_file, nt.header_line, std::string("no ") + axes[a] +
                         " column in the header (looked for: " + csv_list(xyz_names[a]) + ")");
  out.radius = csv_radius_column(nt);
  return out;
}

/// The edge table's columns: the first pair of end names present; refuses a table without one.
struct CSV_edge_columns
{
  int end[2] = {-1, -1};
  CSV_radius_column radius;
};

inline CSV_edge_columns csv_edge_columns(const CSV_table& et, const std::string& edge_file)
{
  static const std::vector<std::pair<std::string, std::string>> end_names = {
    {"node1id", "node2id"}, {"node1", "node2"}, {"source", "target"}, {"source_id", "target_id"},
    {"from", "to"}, {"u", "v"}, {"start", "end"}, {"start_node", "end_node"}, {"n1", "n2"}, {"v1", "v2"}};
  CSV_edge_columns out;
  for(const auto& p : end_names)
  {
    const int a = csv_column(et, {p.first}), b = csv_column(et, {p.second});
    if(a >= 0 && b >= 0) { out.end[0] = a; out.end[1] = b; break; }
  }
  if(out.end[0] < 0)
  {
    std::string looked;
    for(const auto& p : end_names) looked += (looked.empty() ? "" : ", ") + p.first + "/" + p.second;
    throw Read_error(edge_file, et.header_line, "no pair of edge end columns in the header (looked for: " + looked + ")");
  }
  out.radius = csv_radius_column(et);
  return out;
}

/// Reads radius fields of both tables, applying the negative-radius option; counts the repairs
/// across both tables so that one warning names the first.
class CSV_radius_reader
{
public:
  explicit CSV_radius_reader(const Read_options& options) : options_(options) {}

  double operator()(const CSV_table& t, std::size_t row, const CSV_radius_column& column, const std::string& file)
  {
    const std::string& text = csv_field(t, row, column.column, file);
    const std::string& name = t.header[std::size_t(column.column)];
    const long line = t.lines[row];
    double r = read_double(text, "field '" + name + "'", file, line) * column.scale;
    if(r < 0)
    {
      if(!options_.repair_negative_radii)
        throw Read_error(file, line, "negative radius " + text + " in column '" + name + "'");
      if(negative_radii_++ == 0) first_negative_ = file + ":" + std::to_string(line);
      r = -r;
    }
    return r;
  }

  void report(std::vector<std::string>& warnings) const
  {
    if(negative_radii_ > 0)
      warnings.push_back(std::to_string(negative_radii_) + " negative radi" + (negative_radii_ > 1 ? "i" : "us") +
                         " (first: " + first_negative_ + ") replaced by the absolute value");
  }

private:
  const Read_options& options_;
  std::size_t negative_radii_ = 0;
  std::string first_negative_;
};

/// The node rows as read: ids, row of each id, and the node radius column's values (-1 without one).
struct CSV_nodes
{
  std::unordered_map<long long, std::size_t> index_of;
  std::vector<long long> ids;
  std::vector<double> radius;
};

/// Adds one vertex per node row, in row order; refuses a duplicate id.
template <typename K>
CSV_nodes csv_add_nodes(const CSV_table& nt, const CSV_node_columns& columns, const std::string& vertex_file,
                        CSV_radius_reader& radius_of, Centerline_graph<K>& g)
{
  const std::size_t n = nt.rows.size();
  CSV_nodes nodes;
  nodes.ids.resize(n);
  nodes.radius.assign(n, -1);
  for(std::size_t i = 0; i < n; ++i)
  {
    const long line = nt.lines[i];
    Centerline_sample<K> smp;
    nodes.ids[i] = columns.id >= 0 ? read_integer(csv_field(nt, i, columns.id, vertex_file),
                                                  "field '" + nt.header[std::size_t(columns.id)] + "'", vertex_file, line)
                                   : (long long)i;
    double c[3];
    for(int a = 0; a < 3; ++a)
      c[a] = read_double(csv_field(nt, i, columns.xyz[a], vertex_file),
                         "field '" + nt.header[std::size_t(columns.xyz[a])] + "'", vertex_file, line);
    if(columns.radius.column >= 0) nodes.radius[i] = radius_of(nt, i, columns.radius, vertex_file);
    const auto ins = nodes.index_of.emplace(nodes.ids[i], i);
    if(!ins.second)
      throw Read_error(vertex_file, line, "duplicate node id " + std::to_string(nodes.ids[i]) + " (first on line " +
                                            std::to_string(nt.lines[ins.first->second]) + ")");
    smp.point = typename K::Point_3(c[0], c[1], c[2]);
    smp.id = nodes.ids[i];
    add_vertex(smp, g);
  }
  return nodes;
}

/// The vertex an edge row's end column names; refuses an id the node table does not have.
inline std::size_t csv_edge_end(const CSV_table& et, std::size_t row, int column, const CSV_nodes& nodes,
                                const std::string& edge_file, const std::string& vertex_file)
{
  const std::string& name = et.header[std::size_t(column)];
  const long line = et.lines[row];
  const long long id = read_integer(csv_field(et, row, column, edge_file), "field '" + name + "'", edge_file, line);
  const auto it = nodes.index_of.find(id);
  if(it == nodes.index_of.end())
    throw Read_error(edge_file, line, "unknown node id " + std::to_string(id) + " in column '" + name + "' (not in " +
                                        vertex_file + ")");
  return it->second;
}

/// What the edge rows gave besides the edges: each node's largest incident edge radius (-1:
/// none), and the skipped loops and duplicates with the line of the first of each.
struct CSV_edge_summary
{
  std::vector<double> incident_max;
  std::size_t loops = 0, duplicates = 0;
  long first_loop = 0, first_duplicate = 0;
};

/// Adds one edge per edge row, skipping loops and repeated pairs. A repeated pair still gives its
/// radius to its nodes, so the largest incident radius does not depend on which row comes first.
template <typename K>
CSV_edge_summary csv_add_edges(const CSV_table& et, const CSV_edge_columns& columns, const CSV_nodes& nodes,
                               const std::string& edge_file, const std::string& vertex_file,
                               CSV_radius_reader& radius_of, Centerline_graph<K>& g)
{
  CSV_edge_summary out;
  out.incident_max.assign(nodes.ids.size(), -1);
  std::set<std::pair<std::size_t, std::size_t>> seen;
  for(std::size_t e = 0; e < et.rows.size(); ++e)
  {
    const long line = et.lines[e];
    std::size_t end[2];
    for(int k = 0; k < 2; ++k) end[k] = csv_edge_end(et, e, columns.end[k], nodes, edge_file, vertex_file);
    const double r = columns.radius.column >= 0 ? radius_of(et, e, columns.radius, edge_file) : -1;
    if(end[0] == end[1]) { if(out.loops++ == 0) out.first_loop = line; continue; }
    for(int k = 0; k < 2; ++k) out.incident_max[end[k]] = std::max(out.incident_max[end[k]], r);
    const auto key = std::minmax(end[0], end[1]);
    if(!seen.insert(key).second) { if(out.duplicates++ == 0) out.first_duplicate = line; continue; }
    add_edge(end[0], end[1], g);
  }
  return out;
}

/// The radius rule of read_graph_CSV(): the node column when there is one, else the largest
/// incident edge radius; refuses a node left without either.
template <typename K>
void csv_assign_radii(const CSV_table& nt, bool node_column, const CSV_nodes& nodes,
                      const std::vector<double>& incident_max, const std::string& vertex_file, Centerline_graph<K>& g)
{
  for(std::size_t i = 0; i < nodes.ids.size(); ++i)
  {
    if(node_column) { g[i].radius = nodes.radius[i]; continue; }
    if(incident_max[i] < 0)
      throw Read_error(vertex_file, nt.lines[i], "node " + std::to_string(nodes.ids[i]) +
                         " has no radius: the node table has no radius column and no edge with a radius touches it");
    g[i].radius = incident_max[i];
  }
}

inline void csv_report_skipped_edges(const CSV_edge_summary& s, const std::string& edge_file,
                                     std::vector<std::string>& warnings)
{
  if(s.loops > 0)
    warnings.push_back(std::to_string(s.loops) + " edge" + (s.loops > 1 ? "s" : "") + " from a node to itself (first: " +
                       edge_file + ":" + std::to_string(s.first_loop) + "); skipped");
  if(s.duplicates > 0)
    warnings.push_back(std::to_string(s.duplicates) + " edge" + (s.duplicates > 1 ? "s" : "") +
                       " given twice (first: " + edge_file + ":" + std::to_string(s.first_duplicate) + "); kept once");
}

} // namespace internal

/*!
  \brief Reads a vessel graph given as a node table and an edge table (VesselGraph, VesselVio,
  and similar CSV exports) from two streams; `vertex_file` and `edge_file` name them in errors.

  Separator: the most frequent of `;` `,` tab in each header line. Header names are compared
  case-insensitively, ignoring `_`, `-`, `.` and blanks:
  - node id: `id`, `node_id`, `node`, `vertex_id`, `vertex`, `index`, `idx`; without one, the
    0-based row index is the id;
  - position: `x`/`pos_x`/`position_x`/`coord_x`/`x_coord`/`x_pos`/`px`/`center_x` (same for y, z);
  - edge ends: `node1id`/`node2id`, `node1`/`node2`, `source`/`target`, `source_id`/`target_id`,
    `from`/`to`, `u`/`v`, `start`/`end`, `start_node`/`end_node`, `n1`/`n2`, `v1`/`v2`;
  - radius (either table): by priority `radius`, `r`, `avgRadiusAvg`, `avgRadius`, `meanRadius`,
    `radiusAvg`, `radiusMean`, `averageRadius`, `MaximumInscribedSphereRadius`; else a diameter
    (`diameter`, `d`, `diam`, `avgDiameter`, ...) halved; else the first column whose name holds
    "radius" and "avg" or "mean"; else the first holding "radius"; never one holding "std".
    VesselGraph's `avgRadiusAvg` (mean over the edge of the mean radius of its cross-sections)
    is preferred over `minRadiusAvg`/`maxRadiusAvg`: it is what the tube's volume agrees with.
  Other columns are ignored.

  Radius rule: a node radius column wins. Without one, a node takes the LARGEST radius of its
  incident edges, so in a tree whose radii shrink outwards each node carries its parent
  edge's radius and a junction is as wide as its widest vessel. A node with no radius and no
  incident edge is refused, naming it.

  An edge from a node to itself is skipped, an edge given twice is kept once (each with a
  warning). No roots are designated. Then the shared repairs run (zero-length edges merged, zero
  radii replaced).

  \throws Read_error (file, line, reason) on: a missing column (listing the names looked for),
  a row with too few fields, a non-numeric, NaN or infinite value, a negative radius (unless
  `options.repair_negative_radii`), a duplicate node id (naming the first line), an edge naming an
  unknown node, a node without radius, an empty table.
*/
template <typename K>
Centerline_input<K> read_graph_CSV(std::istream& vertices, std::istream& edges, const std::string& vertex_file,
                                   const std::string& edge_file, const Read_options& options = {})
{
  Centerline_input<K> result;
  result.source = vertex_file;
  result.format = "csv";
  const internal::CSV_table nt = internal::read_csv_table(vertices, vertex_file, options);
  const internal::CSV_table et = internal::read_csv_table(edges, edge_file, options);
  if(nt.rows.empty()) throw Read_error(vertex_file, 0, "no node row in the file");
  const internal::CSV_node_columns node_columns = internal::csv_node_columns(nt, vertex_file);
  const internal::CSV_edge_columns edge_columns = internal::csv_edge_columns(et, edge_file);
  if(node_columns.radius.column < 0 && edge_columns.radius.column < 0)
    throw Read_error(vertex_file, 0, "no radius column, neither here nor in " + edge_file +
                                       " (looked for: radius, r, avgRadiusAvg, avgRadius, meanRadius, "
                                       "radiusAvg, diameter, ... or any name holding 'radius')");

  internal::CSV_radius_reader radius_of(options);
  const internal::CSV_nodes nodes = internal::csv_add_nodes(nt, node_columns, vertex_file, radius_of, result.graph);
  const internal::CSV_edge_summary edge_summary =
    internal::csv_add_edges(et, edge_columns, nodes, edge_file, vertex_file, radius_of, result.graph);
  internal::csv_assign_radii(nt, node_columns.radius.column >= 0, nodes, edge_summary.incident_max, vertex_file,
                             result.graph);
  radius_of.report(result.warnings);
  internal::csv_report_skipped_edges(edge_summary, edge_file, result.warnings);
  internal::finish_centerline_input(result, options);
  return result;
}

/*!
  \brief Reads a node/edge CSV pair; `path` is EITHER file of the pair.

  The other file is `options.edges_file` when set (then `path` is the node file), else found
  beside `path` by the usual naming: `X_edges.csv` pairs with `X_vertices.csv` or `X_nodes.csv`,
  and `edges.csv` with `vertices.csv` or `nodes.csv` (any prefix, suffix matched case-insensitively).
  See the stream overload for the columns and the radius rule.
  \throws Read_error when a file cannot be opened, when `path` is not named like either file of a
  pair, or when the other file is not found (naming the names tried); and as the stream overload.
*/
template <typename K>
Centerline_input<K> read_graph_CSV(const std::string& path, const Read_options& options = {})
{
  std::string vertex_file, edge_file;
  const std::size_t slash = path.find_last_of("/\\");
  const std::string dir = slash == std::string::npos ? std::string() : path.substr(0, slash + 1);
  const std::string base = path.substr(dir.size());
  auto first_existing = [&](const std::vector<std::string>& tried, const std::string& what) {
    for(const std::string& t : tried)
      if(internal::file_exists(t)) return t;
    throw Read_error(path, 0, "cannot find the " + what + " file of the pair: tried " + internal::csv_list(tried));
  };
  if(!options.edges_file.empty()) { vertex_file = path; edge_file = options.edges_file; }
  else if(internal::ends_with_ci(base, "edges.csv"))
  {
    edge_file = path;
    const std::string prefix = dir + base.substr(0, base.size() - 9);
    vertex_file = first_existing({prefix + "vertices.csv", prefix + "nodes.csv"}, "node");
  }
  else
  {
    std::size_t cut = 0;
    if(internal::ends_with_ci(base, "vertices.csv")) cut = 12;
    else if(internal::ends_with_ci(base, "nodes.csv")) cut = 9;
    else
      throw Read_error(path, 0, "cannot tell which file of a node/edge pair this is: the name ends in neither "
                                "vertices.csv, nodes.csv nor edges.csv (set Read_options::edges_file)");
    vertex_file = path;
    edge_file = first_existing({dir + base.substr(0, base.size() - cut) + "edges.csv"}, "edge");
  }
  std::ifstream vin = internal::open_for_reading(vertex_file), ein = internal::open_for_reading(edge_file);
  return read_graph_CSV<K>(vin, ein, vertex_file, edge_file, options);
}

} // namespace IO
} // namespace CGAL_tubes

#endif // CGAL_TUBES_IO_READ_GRAPH_CSV_H
