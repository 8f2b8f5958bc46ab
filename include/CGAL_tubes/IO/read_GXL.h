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
#include <string>
#include <unordered_map>
#include <vector>

namespace CGAL_tubes {
namespace IO {

namespace internal {

inline std::string trim(const std::string& s)
{
  const std::size_t b = s.find_first_not_of(" \t\r\n");
  if(b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t\r\n") - b + 1);
}

/// The `<attr>` child of `element` whose trimmed name is `name` (GXL writers pad names with spaces).
inline pugi::xml_node gxl_attr(pugi::xml_node element, const std::string& name)
{
  for(pugi::xml_node a = element.child("attr"); a; a = a.next_sibling("attr"))
    if(trim(a.attribute("name").as_string()) == name) return a;
  return pugi::xml_node();
}

/// Parses a whole trimmed number; false if it is not one.
inline bool parse_number(const std::string& text, double& v)
{
  const std::string t = trim(text);
  if(t.empty()) return false;
  char* end = nullptr;
  v = std::strtod(t.c_str(), &end);
  return end == t.c_str() + t.size();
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
Centerline_input<K> read_GXL(const std::string& path, const Read_options& options = {})
{
  internal::Vtk_xml_document d;  // only for the parsed text and its line numbers
  d.file = path;
  d.text = internal::read_file_bytes(path);
  const pugi::xml_parse_result r = d.doc.load_buffer(d.text.data(), d.text.size(), pugi::parse_default);
  if(!r) throw Read_error(path, internal::line_of_offset(d.text, r.offset), std::string("malformed XML: ") + r.description());
  pugi::xml_node graph = d.doc.child("gxl").child("graph");
  if(!graph) throw Read_error(path, 0, "not a GXL file: no <gxl><graph> element");

  auto where = [&](pugi::xml_node n) {
    const std::string id = n.attribute("id").as_string("");
    return std::string(n.name()) + (id.empty() ? "" : " '" + id + "'") + " (line " +
           std::to_string(internal::line_of_offset(d.text, n.offset_debug())) + ")";
  };

  Centerline_input<K> out;
  out.source = path;
  out.format = "gxl";
  std::unordered_map<std::string, std::size_t> index;
  std::vector<std::size_t> labelled_roots;
  const bool directed = internal::trim(graph.attribute("edgemode").as_string("directed")) != "undirected";
  for(pugi::xml_node n = graph.child("node"); n; n = n.next_sibling("node"))
  {
    const std::string id = n.attribute("id").as_string("");
    if(id.empty()) throw Read_error(path, where(n), "node without an id");
    if(index.count(id)) throw Read_error(path, where(n), "duplicate node id '" + id + "'");
    pugi::xml_node tup = internal::gxl_attr(n, "position").child("tup");
    if(!tup) throw Read_error(path, where(n), "node without a position (<attr name=\"position\"><tup>)");
    std::vector<double> c;
    for(pugi::xml_node f = tup.first_child(); f; f = f.next_sibling())
    {
      if(f.type() != pugi::node_element) continue;
      double v = 0;
      if(!internal::parse_number(f.child_value(), v))
        throw Read_error(path, where(n), "non-numeric position coordinate '" + internal::trim(f.child_value()) + "'");
      if(!std::isfinite(v)) throw Read_error(path, where(n), "position coordinate is not finite (NaN or Inf)");
      c.push_back(v);
    }
    if(c.size() != 2 && c.size() != 3)
      throw Read_error(path, where(n), "position has " + std::to_string(c.size()) + " coordinates (2 or 3 expected)");
    if(c.size() == 2) c.push_back(0);
    Centerline_sample<K> s;
    s.point = typename K::Point_3(c[0], c[1], c[2]);
    s.id = (long long)index.size();
    index[id] = add_vertex(s, out.graph);
    if(internal::trim(internal::gxl_attr(n, "nodeType").child("string").child_value()) == "root node")
      labelled_roots.push_back(index[id]);
  }
  std::vector<std::size_t> incoming;
  std::size_t duplicates = 0, loops = 0, negative = 0;
  std::string first_negative;
  for(pugi::xml_node e = graph.child("edge"); e; e = e.next_sibling("edge"))
  {
    std::size_t ends[2];
    const char* names[2] = {"from", "to"};
    for(int k = 0; k < 2; ++k)
    {
      const std::string id = e.attribute(names[k]).as_string("");
      auto it = index.find(id);
      if(it == index.end())
        throw Read_error(path, where(e), std::string(id.empty() ? "missing '" : "unknown node '") +
                                            (id.empty() ? std::string(names[k]) + "' attribute" : id + "' in '" + names[k] + "'"));
      ends[k] = it->second;
    }
    pugi::xml_node ra = internal::gxl_attr(e, "radius");
    pugi::xml_node value = ra.first_child();
    while(value && value.type() != pugi::node_element) value = value.next_sibling();
    double radius = 0;
    if(!ra || !value) throw Read_error(path, where(e), "edge without a radius (<attr name=\"radius\">)");
    if(!internal::parse_number(value.child_value(), radius))
      throw Read_error(path, where(e), "non-numeric radius '" + internal::trim(value.child_value()) + "'");
    if(!std::isfinite(radius)) throw Read_error(path, where(e), "radius is not finite (NaN or Inf)");
    if(radius < 0)
    {
      if(!options.repair_negative_radii)
        throw Read_error(path, where(e), "negative radius " + std::to_string(radius) +
                                             " (set repair_negative_radii to use its absolute value)");
      if(negative++ == 0) first_negative = where(e);
      radius = -radius;
    }
    if(ends[0] == ends[1]) { ++loops; continue; }
    if(incoming.size() < num_vertices(out.graph)) incoming.resize(num_vertices(out.graph), 0);
    ++incoming[ends[1]];
    for(std::size_t v : ends)
      if(radius > out.graph[v].radius) out.graph[v].radius = radius;
    if(edge(ends[0], ends[1], out.graph).second) ++duplicates;
    else add_edge(ends[0], ends[1], out.graph);
  }
  if(directed)
  {
    for(std::size_t v = 0; v < incoming.size(); ++v)
      if(incoming[v] == 0 && out_degree(v, out.graph) > 0) out.roots.push_back(v);
  }
  else out.roots = labelled_roots;
  if(negative > 0)
    out.warnings.push_back(std::to_string(negative) + " negative radi" + (negative > 1 ? "i" : "us") + " (first: " +
                           first_negative + ") replaced by their absolute value");
  if(duplicates > 0) out.warnings.push_back(std::to_string(duplicates) + " duplicate edges added once");
  if(loops > 0) out.warnings.push_back(std::to_string(loops) + " edges from a node to itself ignored");
  internal::finish_centerline_input(out, options);
  return out;
}

} // namespace IO
} // namespace CGAL_tubes

#endif // CGAL_TUBES_IO_READ_GXL_H
