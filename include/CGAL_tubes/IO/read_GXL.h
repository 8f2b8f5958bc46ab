// Copyright (c) 2026 CGAL_tubes developers.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_TUBES_IO_READ_GXL_H
#define CGAL_TUBES_IO_READ_GXL_H

#include <CGAL_tubes/Centerline_graph.h>
#include <CGAL_tubes/IO/Read_error.h>
#include <CGAL_tubes/IO/Read_options.h>
#include <CGAL_tubes/IO/internal/centerline_repairs.h>
#include <CGAL_tubes/IO/internal/vtk_xml.h>

#include <pugixml.hpp>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <istream>
#include <string>
#include <unordered_map>
#include <vector>

namespace CGAL_tubes {
namespace IO {

namespace internal {

/// Trims spaces, tabs and line ends (an XML value may span lines). Not named `trim`: with
/// text_tokens.h included first, a call with a `const char*` would be ambiguous.
inline std::string gxl_trim(const std::string& s)
{
  const std::size_t b = s.find_first_not_of(" \t\r\n");
  if(b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t\r\n") - b + 1);
}

/// The `<attr>` child of `element` whose trimmed name is `name` (GXL writers pad names with spaces).
inline pugi::xml_node gxl_attr(pugi::xml_node element, const std::string& name)
{
  for(pugi::xml_node a = element.child("attr"); a; a = a.next_sibling("attr"))
    if(gxl_trim(a.attribute("name").as_string()) == name) return a;
  return pugi::xml_node();
}

/// Parses a whole trimmed number; false if it is not one.
inline bool parse_number(const std::string& text, double& v)
{
  const std::string t = gxl_trim(text);
  if(t.empty()) return false;
  char* end = nullptr;
  v = std::strtod(t.c_str(), &end);
  return end == t.c_str() + t.size();
}

/// Parses a GXL file into `d` (kept for its text's line numbers); returns its `<graph>`.
inline pugi::xml_node gxl_parse(std::string bytes, const std::string& path, Vtk_xml_document& d)
{
  d.file = path;
  d.text = std::move(bytes);
  const pugi::xml_parse_result r = d.doc.load_buffer(d.text.data(), d.text.size(), pugi::parse_default);
  if(!r) throw Read_error(path, line_of_offset(d.text, r.offset), std::string("malformed XML: ") + r.description());
  pugi::xml_node graph = d.doc.child("gxl").child("graph");
  if(!graph) throw Read_error(path, 0, "not a GXL file: no <gxl><graph> element");
  return graph;
}

/// An element for messages: its name, its id when it has one, its line.
inline std::string gxl_where(const Vtk_xml_document& d, pugi::xml_node n)
{
  const std::string id = n.attribute("id").as_string("");
  return std::string(n.name()) + (id.empty() ? "" : " '" + id + "'") + " (line " +
         std::to_string(line_of_offset(d.text, n.offset_debug())) + ")";
}

/// The position of a node, lifted to z = 0 when it has two coordinates.
inline std::vector<double> gxl_position(const Vtk_xml_document& d, pugi::xml_node n)
{
  pugi::xml_node tup = gxl_attr(n, "position").child("tup");
  if(!tup) throw Read_error(d.file, gxl_where(d, n), "node without a position (<attr name=\"position\"><tup>)");
  std::vector<double> c;
  for(pugi::xml_node f = tup.first_child(); f; f = f.next_sibling())
  {
    if(f.type() != pugi::node_element) continue;
    double v = 0;
    if(!parse_number(f.child_value(), v))
      throw Read_error(d.file, gxl_where(d, n), "non-numeric position coordinate '" + gxl_trim(f.child_value()) + "'");
    if(!std::isfinite(v)) throw Read_error(d.file, gxl_where(d, n), "position coordinate is not finite (NaN or Inf)");
    c.push_back(v);
  }
  if(c.size() != 2 && c.size() != 3)
    throw Read_error(d.file, gxl_where(d, n), "position has " + std::to_string(c.size()) + " coordinates (2 or 3 expected)");
  if(c.size() == 2) c.push_back(0);
  return c;
}

/// The vertex of each node id, and the vertices labelled "root node".
struct Gxl_nodes
{
  std::unordered_map<std::string, std::size_t> index;
  std::vector<std::size_t> labelled_roots;
};

/// Adds one vertex per `<node>`, in file order; refuses a node without id or with a repeated one.
template <typename K>
Gxl_nodes gxl_add_nodes(const Vtk_xml_document& d, pugi::xml_node graph, Centerline_graph<K>& g)
{
  Gxl_nodes nodes;
  for(pugi::xml_node n = graph.child("node"); n; n = n.next_sibling("node"))
  {
    const std::string id = n.attribute("id").as_string("");
    if(id.empty()) throw Read_error(d.file, gxl_where(d, n), "node without an id");
    if(nodes.index.count(id)) throw Read_error(d.file, gxl_where(d, n), "duplicate node id '" + id + "'");
    const std::vector<double> c = gxl_position(d, n);
    Centerline_sample<K> s;
    s.point = typename K::Point_3(c[0], c[1], c[2]);
    s.id = (long long)nodes.index.size();
    nodes.index[id] = add_vertex(s, g);
    if(gxl_trim(gxl_attr(n, "nodeType").child("string").child_value()) == "root node")
      nodes.labelled_roots.push_back(nodes.index[id]);
  }
  return nodes;
}

/// The vertex an edge's `from` (k = 0) or `to` (k = 1) attribute names.
inline std::size_t gxl_edge_end(const Vtk_xml_document& d, pugi::xml_node e, int k, const Gxl_nodes& nodes)
{
  const char* names[2] = {"from", "to"};
  const std::string id = e.attribute(names[k]).as_string("");
  auto it = nodes.index.find(id);
  if(it == nodes.index.end())
    throw Read_error(d.file, gxl_where(d, e), std::string(id.empty() ? "missing '" : "unknown node '") +
                                                (id.empty() ? std::string(names[k]) + "' attribute"
                                                            : id + "' in '" + names[k] + "'"));
  return it->second;
}

/// What the edges gave besides the edges: the incoming edges of each vertex (sized lazily: empty
/// when no edge joins two nodes) and the repairs.
struct Gxl_edge_summary
{
  std::vector<std::size_t> incoming;
  std::size_t duplicates = 0, loops = 0, negative = 0;
  std::string first_negative;
};

/// The radius of an edge; a negative one is refused or, with the option, made positive and counted.
inline double gxl_edge_radius(const Vtk_xml_document& d, pugi::xml_node e, const Read_options& options,
                              Gxl_edge_summary& summary)
{
  pugi::xml_node ra = gxl_attr(e, "radius");
  pugi::xml_node value = ra.first_child();
  while(value && value.type() != pugi::node_element) value = value.next_sibling();
  double radius = 0;
  if(!ra || !value) throw Read_error(d.file, gxl_where(d, e), "edge without a radius (<attr name=\"radius\">)");
  if(!parse_number(value.child_value(), radius))
    throw Read_error(d.file, gxl_where(d, e), "non-numeric radius '" + gxl_trim(value.child_value()) + "'");
  if(!std::isfinite(radius)) throw Read_error(d.file, gxl_where(d, e), "radius is not finite (NaN or Inf)");
  if(radius < 0)
  {
    if(!options.repair_negative_radii)
      throw Read_error(d.file, gxl_where(d, e), "negative radius " + std::to_string(radius) +
                                                  " (set repair_negative_radii to use its absolute value)");
    if(summary.negative++ == 0) summary.first_negative = gxl_where(d, e);
    radius = -radius;
  }
  return radius;
}

/// Adds one edge per `<edge>` (a repeated pair once) and gives each node the largest radius of
/// its incident edges. A repeated edge still counts as incoming and gives its radius.
template <typename K>
Gxl_edge_summary gxl_add_edges(const Vtk_xml_document& d, pugi::xml_node graph, const Gxl_nodes& nodes,
                               const Read_options& options, Centerline_graph<K>& g)
{
  Gxl_edge_summary summary;
  for(pugi::xml_node e = graph.child("edge"); e; e = e.next_sibling("edge"))
  {
    const std::size_t ends[2] = {gxl_edge_end(d, e, 0, nodes), gxl_edge_end(d, e, 1, nodes)};
    const double radius = gxl_edge_radius(d, e, options, summary);
    if(ends[0] == ends[1]) { ++summary.loops; continue; }
    if(summary.incoming.size() < num_vertices(g)) summary.incoming.resize(num_vertices(g), 0);
    ++summary.incoming[ends[1]];
    for(std::size_t v : ends)
      if(radius > g[v].radius) g[v].radius = radius;
    if(edge(ends[0], ends[1], g).second) ++summary.duplicates;
    else add_edge(ends[0], ends[1], g);
  }
  return summary;
}

/// The roots rule of read_GXL(): by edge direction in a directed graph, by label otherwise.
template <typename K>
std::vector<std::size_t> gxl_roots(bool directed, const Gxl_nodes& nodes, const std::vector<std::size_t>& incoming,
                                   const Centerline_graph<K>& g)
{
  if(!directed) return nodes.labelled_roots;
  std::vector<std::size_t> roots;
  for(std::size_t v = 0; v < incoming.size(); ++v)
    if(incoming[v] == 0 && out_degree(v, g) > 0) roots.push_back(v);
  return roots;
}

} // namespace internal

/*!
  \brief Reads a GXL graph (VascuSynth, OpenCCO trees) into a `Centerline_graph`.

  Nodes carry `<attr name="position"><tup><float>x</float><float>y</float>[<float>z</float>]</tup>`
  (two coordinates: a 2-D tree, lifted to z = 0); edges `from`/`to` with `<attr name="radius">`
  (other attributes such as flow are ignored). Attribute names are compared after trimming.

  Radius rule (shared with the CSV reader): radii are given per edge; each node takes the LARGEST
  radius of its incident edges, so in a tree whose radii shrink outwards every node carries its
  parent edge's radius and the junction is as wide as the widest vessel entering it. A node
  without edges gets radius 0, which `finish_centerline_input` replaces (with a warning).
  Roots: in a directed graph (GXL's default, edgemode="directed") the nodes with edges but no
  incoming edge; in an undirected one the nodes whose nodeType is "root node". (The edge
  direction is the reliable one: OpenCCO's tree_3D labels a degree-3 node "root node".) Vertex `id`s are the node order in the file;
  duplicate edges are added once and reported.

  \tparam K a CGAL kernel with a floating-point `FT`
  \throws Read_error naming the file, the element (with its id and line) and the reason:
  malformed XML, no `<graph>`, a node without id, a duplicate node id, an edge with an unknown
  node, a missing or non-numeric position or radius, NaN/Inf values, a negative radius (unless
  `options.repair_negative_radii`).
*/
template <typename K>
Centerline_input<K> read_GXL(std::istream& in, const std::string& path, const Read_options& options = {})
{
  internal::Vtk_xml_document d;  // only for the parsed text and its line numbers
  const pugi::xml_node graph = internal::gxl_parse(internal::read_stream_bytes(in, path, options), path, d);
  Centerline_input<K> out;
  out.source = path;
  out.format = "gxl";
  const bool directed = internal::gxl_trim(graph.attribute("edgemode").as_string("directed")) != "undirected";
  const internal::Gxl_nodes nodes = internal::gxl_add_nodes(d, graph, out.graph);
  const internal::Gxl_edge_summary edges = internal::gxl_add_edges(d, graph, nodes, options, out.graph);
  out.roots = internal::gxl_roots(directed, nodes, edges.incoming, out.graph);
  if(edges.negative > 0)
    out.warnings.push_back(std::to_string(edges.negative) + " negative radi" + (edges.negative > 1 ? "i" : "us") +
                           " (first: " + edges.first_negative + ") replaced by their absolute value");
  if(edges.duplicates > 0) out.warnings.push_back(std::to_string(edges.duplicates) + " duplicate edges added once");
  if(edges.loops > 0) out.warnings.push_back(std::to_string(edges.loops) + " edges from a node to itself ignored");
  internal::finish_centerline_input(out, options);
  return out;
}

/*!
  \brief Reads a GXL file; see the stream overload.
  \throws Read_error `(path, 0, "cannot open ...")` when the file cannot be read.
*/
template <typename K>
Centerline_input<K> read_GXL(const std::string& path, const Read_options& options = {})
{
  std::ifstream in(path, std::ios::binary);
  if(!in) throw Read_error(path, 0, "cannot open the file");
  return read_GXL<K>(in, path, options);
}

} // namespace IO
} // namespace CGAL_tubes

#endif // CGAL_TUBES_IO_READ_GXL_H
