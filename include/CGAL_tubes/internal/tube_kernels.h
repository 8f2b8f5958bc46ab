// Copyright (c) 2026 CGAL_tubes developers.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_TUBES_INTERNAL_TUBE_KERNELS_H
#define CGAL_TUBES_INTERNAL_TUBE_KERNELS_H

// Which kernel the pipeline computes with, which one judges self-intersections, and the two
// conversions between the user's kernel and the computing one.

#include <CGAL_tubes/Centerline_topology.h>
#include <CGAL_tubes/internal/robust_kernel.h>

#include <CGAL/Cartesian_converter.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/boost/graph/Euler_operations.h>
#include <CGAL/boost/graph/iterator.h>
#include <CGAL/boost/graph/properties.h>

#include <boost/graph/graph_traits.hpp>
#include <boost/property_map/property_map.hpp>

#include <array>
#include <type_traits>
#include <vector>

namespace CGAL_tubes {
namespace internal {

/// The topology with every number converted to kernel `K2` (`CGAL::Cartesian_converter`).
template <typename K2, typename K1>
Centerline_topology<K2> convert_topology(const Centerline_topology<K1>& in)
{
  const CGAL::Cartesian_converter<K1, K2> to;
  auto sample = [&to](const typename Centerline_topology<K1>::Sample& s) {
    typename Centerline_topology<K2>::Sample out;
    out.point = to(s.point);
    out.radius = to(s.radius);
    out.normal = to(s.normal);
    out.vertex = s.vertex;
    return out;
  };
  Centerline_topology<K2> out;
  for(const auto& n : in.nodes)
  {
    typename Centerline_topology<K2>::Node m;
    m.sample = sample(n.sample);
    m.links = n.links;
    m.tree = n.tree;
    m.parent_link = n.parent_link;
    out.nodes.push_back(m);
  }
  for(const auto& l : in.links)
  {
    typename Centerline_topology<K2>::Link m;
    m.source = l.source;
    m.target = l.target;
    m.closes_cycle = l.closes_cycle;
    for(const auto& s : l.samples) m.samples.push_back(sample(s));
    out.links.push_back(m);
  }
  for(const auto& t : in.trees)
  {
    typename Centerline_topology<K2>::Tree m;
    m.root = t.root;
    m.nodes = t.nodes;
    m.links = t.links;
    m.cycle_rank = t.cycle_rank;
    out.trees.push_back(m);
  }
  return out;
}

/*
  Appends `in` to `out` with its points converted by `CGAL::Cartesian_converter`, vertices in
  `vertices(in)` order and faces in `faces(in)` order (which `CGAL::copy_face_graph` does not keep
  for vertices: it creates them edge by edge), and returns the new faces in that order.
*/
template <typename SourceMesh, typename TargetMesh>
std::vector<typename boost::graph_traits<TargetMesh>::face_descriptor>
copy_mesh_converting_points(const SourceMesh& in, TargetMesh& out)
{
  using source_vertex = typename boost::graph_traits<SourceMesh>::vertex_descriptor;
  using target_vertex = typename boost::graph_traits<TargetMesh>::vertex_descriptor;
  const auto in_vpm = get(CGAL::vertex_point, in);
  auto out_vpm = get(CGAL::vertex_point, out);
  using K1 = typename CGAL::Kernel_traits<typename boost::property_traits<decltype(in_vpm)>::value_type>::Kernel;
  using K2 = typename CGAL::Kernel_traits<typename boost::property_traits<decltype(out_vpm)>::value_type>::Kernel;
  const CGAL::Cartesian_converter<K1, K2> to;
  auto copy_of = get(CGAL::dynamic_vertex_property_t<target_vertex>(), in);
  for(source_vertex v : vertices(in))
  {
    const target_vertex w = add_vertex(out);
    put(out_vpm, w, to(get(in_vpm, v)));
    put(copy_of, v, w);
  }
  std::vector<typename boost::graph_traits<TargetMesh>::face_descriptor> new_faces;
  std::vector<target_vertex> polygon;
  for(auto f : faces(in))
  {
    polygon.clear();
    for(source_vertex v : CGAL::vertices_around_face(halfedge(f, in), in)) polygon.push_back(get(copy_of, v));
    new_faces.push_back(CGAL::Euler::add_face(polygon, out));
  }
  return new_faces;
}

} // namespace internal
} // namespace CGAL_tubes

#endif // CGAL_TUBES_INTERNAL_TUBE_KERNELS_H
