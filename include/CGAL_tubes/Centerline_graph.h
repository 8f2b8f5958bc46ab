// Copyright (c) 2026 CGAL_tubes developers.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_TUBES_CENTERLINE_GRAPH_H
#define CGAL_TUBES_CENTERLINE_GRAPH_H

#include <boost/graph/adjacency_list.hpp>
#include <boost/property_map/property_map.hpp>

#include <cstddef>
#include <string>
#include <vector>

namespace CGAL_tubes {

/*!
  \brief One centerline sample: a point of the medial axis with the radius of the tube there.

  `normal` is the cross-section normal when the input provides one; a null vector means
  "not given" and the derived view (`Centerline_topology`) then uses the smoothed tangent.
  `type` and `id` carry what a file said of the sample (SWC structure type, original id) so
  errors and labels can refer to the user's own numbering.
*/
template <typename Kernel>
struct Centerline_sample
{
  typename Kernel::Point_3 point = typename Kernel::Point_3(0, 0, 0);
  typename Kernel::FT radius = 0;
  typename Kernel::Vector_3 normal = typename Kernel::Vector_3(0, 0, 0);
  int type = 0;
  long long id = -1;
};

/*!
  \brief A ready model of the centerline input: an undirected Boost graph whose vertices are
  samples and whose edges join consecutive samples.

  Any other Boost graph with point and radius property maps is accepted by the algorithms too
  (for example the skeleton returned by `CGAL::Mean_curvature_flow_skeletonization`, with a radius
  map of the user's); this one is what the readers return.
*/
template <typename Kernel>
using Centerline_graph = boost::adjacency_list<boost::vecS, boost::vecS, boost::undirectedS,
                                               Centerline_sample<Kernel>>;

/*! \brief Returns the point property map of a `Centerline_graph`. */
template <typename Kernel>
auto centerline_point_map(const Centerline_graph<Kernel>& g)
{
  return boost::get(&Centerline_sample<Kernel>::point, g);
}
template <typename Kernel>
auto centerline_point_map(Centerline_graph<Kernel>& g)
{
  return boost::get(&Centerline_sample<Kernel>::point, g);
}

/*! \brief Returns the radius property map of a `Centerline_graph`. */
template <typename Kernel>
auto centerline_radius_map(const Centerline_graph<Kernel>& g)
{
  return boost::get(&Centerline_sample<Kernel>::radius, g);
}
template <typename Kernel>
auto centerline_radius_map(Centerline_graph<Kernel>& g)
{
  return boost::get(&Centerline_sample<Kernel>::radius, g);
}

/*! \brief Returns the normal property map of a `Centerline_graph` (null vector = not given). */
template <typename Kernel>
auto centerline_normal_map(const Centerline_graph<Kernel>& g)
{
  return boost::get(&Centerline_sample<Kernel>::normal, g);
}

/*!
  \brief What a reader returns: the graph, the roots the format designates, the warnings
  (zero radii replaced, repairs) that the caller should show to the user, and the notes (what the
  reader condensed without a defect of the file, e.g. an SWC soma collapsed into one node).
*/
template <typename Kernel>
struct Centerline_input
{
  Centerline_graph<Kernel> graph;
  /// Vertices the format designates as roots (SWC: the soma, or samples with parent -1).
  /// At most one per connected component is used; components without one get a chosen root.
  std::vector<std::size_t> roots;
  std::vector<std::string> warnings;
  std::vector<std::string> notes;
  std::string source;  ///< file name
  std::string format;  ///< "swc", "asc", "h5", "vtp", "vtu", "vtk", "vmv", "gxl", "csv", "node", "pajek"
};

} // namespace CGAL_tubes

#endif // CGAL_TUBES_CENTERLINE_GRAPH_H
