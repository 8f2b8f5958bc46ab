// Copyright (c) 2026 CGAL_tubes developers.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_TUBES_INTERNAL_SIMPLEX_MESH_BUILDER_H
#define CGAL_TUBES_INTERNAL_SIMPLEX_MESH_BUILDER_H

// The worker behind make_initial_tube_mesh() (paper 3.2). It builds the triangulation whose dual
// is the simplex mesh, then takes the dual, in these steps (each in its own header):
//  1. the chains of samples along each link (link_chains.h);
//  2. where each link's terminal ring stands at a junction (junction_clearance.h);
//  3. the primal triangulation (primal_triangulation.h): rings along every link with mitred
//     corners (ring_planes.h, cross_sections.h), strips between consecutive rings
//     (ring_stitching.h), a rounded cap at every end, and a junction polyhedron at every other
//     node (junctions.h) whose ideal surface is a union of pieces (junction_shape.h);
//  4. the dual (dual_construction.h): consistent outward orientation and one fan per vertex;
//  5. the placement of every simplex vertex onto its cone or along its junction ray
//     (cross_section_placement.h), then onto the junction creases (junction_creases.h).

#include <CGAL_tubes/Centerline_topology.h>
#include <CGAL_tubes/Initial_mesh_parameters.h>
#include <CGAL_tubes/Tube_mesh_labels.h>
#include <CGAL_tubes/internal/cross_section_placement.h>
#include <CGAL_tubes/internal/cross_sections.h>
#include <CGAL_tubes/internal/dual_construction.h>
#include <CGAL_tubes/internal/junction_clearance.h>
#include <CGAL_tubes/internal/junction_creases.h>
#include <CGAL_tubes/internal/junction_shape.h>
#include <CGAL_tubes/internal/junctions.h>
#include <CGAL_tubes/internal/link_chains.h>
#include <CGAL_tubes/internal/point_conversion.h>
#include <CGAL_tubes/internal/primal_triangulation.h>
#include <CGAL_tubes/internal/ring_planes.h>
#include <CGAL_tubes/internal/ring_stitching.h>
#include <CGAL_tubes/internal/round_cone.h>
#include <CGAL_tubes/internal/vec3d.h>

#include <CGAL/boost/graph/Euler_operations.h>
#include <CGAL/boost/graph/helpers.h>
#include <CGAL/number_utils.h>

#include <boost/graph/graph_traits.hpp>
#include <boost/property_map/property_map.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <exception>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace CGAL_tubes {
namespace internal {

/// The chord tolerance of the rings in length units: the parameter's, else half the relative one
/// times the input's largest radius (the rings of every builder, estimate and contact of `t`).
template <typename Kernel>
double absolute_chord_tolerance(const Initial_mesh_parameters& p, const Centerline_topology<Kernel>& t)
{
  return p.absolute_chord_tolerance >= 0 ? p.absolute_chord_tolerance : 0.5 * p.relative_chord_tolerance * largest_radius(t);
}

template <typename Kernel>
class Simplex_mesh_builder
{
  using Topo = Centerline_topology<Kernel>;
  static constexpr std::size_t none = Topo::none;

public:
  /// `hulls` (if not null) keeps the junction hulls across builds (junctions.h), with the same mesh.
  Simplex_mesh_builder(const Topo& topology, const Initial_mesh_parameters& parameters,
                       Junction_hull_memo* hulls = nullptr)
    : t_(topology), p_(parameters), hulls_(hulls)
  {}

  Initial_mesh_report build()
  {
    Initial_mesh_report report;
    try
    {
      prepare_chains();
      terminal_ = Junction_clearance<Kernel>(t_, chains_, p_.junction_clearance).run(report);
      build_primal(report);
      make_dual();
      report.crease_vertices = std::size_t(std::count(snapped_.begin(), snapped_.end(), true));
    }
    catch(const std::exception& e)
    {
      report.error = e.what();
    }
    return report;
  }

  template <typename PolygonMesh, typename VPM, typename FaceLabelMap, typename VertexOriginMap>
  void emit(PolygonMesh& mesh, VPM vpm, FaceLabelMap face_labels, VertexOriginMap vertex_origins,
            Initial_mesh_report& report) const
  {
    using vertex_descriptor = typename boost::graph_traits<PolygonMesh>::vertex_descriptor;
    using face_descriptor = typename boost::graph_traits<PolygonMesh>::face_descriptor;
    using Point = typename boost::property_traits<VPM>::value_type;
    using graph = boost::graph_traits<PolygonMesh>;
    // Room for all of it first (a closed mesh: an edge per two face corners): `add_face` then
    // grows no property array (on the DS2-scale tree a tenth of stage 1 went to that growth).
    std::size_t corners = 0;
    for(const auto& f : dual_faces_) corners += f.size();
    reserve(mesh, typename graph::vertices_size_type(num_vertices(mesh) + dual_pos_.size()),
            typename graph::edges_size_type(num_edges(mesh) + corners / 2),
            typename graph::faces_size_type(num_faces(mesh) + dual_faces_.size()));
    std::vector<vertex_descriptor> vd(dual_pos_.size());
    for(std::size_t i = 0; i < dual_pos_.size(); ++i)
    {
      vd[i] = add_vertex(mesh);
      put(vpm, vd[i], to_point<Point>(dual_pos_[i]));
      Tube_vertex_origin o = primal_.origin[i];
      if(o.link != none && o.sample != none) o.sample = chains_.origin[o.link][o.sample];
      put(vertex_origins, vd[i], o);
    }
    std::vector<vertex_descriptor> face;
    for(std::size_t f = 0; f < dual_faces_.size(); ++f)
    {
      face.clear();
      for(std::size_t v : dual_faces_[f]) face.push_back(vd[v]);
      const face_descriptor fd = CGAL::Euler::add_face(face, mesh);
      if(fd == boost::graph_traits<PolygonMesh>::null_face())
      {
        report.error = "internal error: the dual face of primal vertex " + std::to_string(f) +
                       " could not be added";
        clear(mesh);
        return;
      }
      put(face_labels, fd, primal_.label[f]);
    }
  }

private:
  bool is_end(std::size_t n) const { return is_end_node(t_, n); }
  Station station(std::size_t l, std::size_t i) const { return station_of(chains_.samples[l][i], i); }
  std::size_t ring_size_for(double r) const
  {
    return ring_size(r, p_.relative_chord_tolerance, abs_tol_, p_.min_ring_size, p_.max_ring_size);
  }

  // ---------------------------------------------------------------- step 1: the chains
  void prepare_chains()
  {
    abs_tol_ = absolute_chord_tolerance(p_, t_);
    add_midpoint_samples(t_);
    chains_ = make_link_chains(t_);
  }

  // ---------------------------------------------------------------- step 3: the primal triangulation
  void build_primal(Initial_mesh_report& report)
  {
    rings_.resize(t_.links.size());
    stations_.resize(t_.links.size());
    for(std::size_t l = 0; l < t_.links.size(); ++l) build_link(l, report);
    for(std::size_t n = 0; n < t_.nodes.size(); ++n)
    {
      if(is_end(n)) build_cap(n, report);
      else build_junction_at(n, report);
    }
  }

  // Strip triangles between loops `a` and `b`, their vertices placed onto `cone`.
  void add_strip(const std::vector<std::size_t>& a, const std::vector<std::size_t>& b, const Round_cone& cone,
                 const Tube_vertex_origin& origin)
  {
    std::vector<std::array<std::size_t, 3>> strip;
    stitch_loops(a, b, primal_.pos, strip);
    const std::size_t c = primal_.add_cone(cone);
    for(const auto& t : strip) primal_.add_triangle(t, {Placement_kind::CONE, c, {0, 0, 0}}, origin);
  }

  // The rings of link `l` between its terminal stations, narrowed where its junction caps are.
  std::vector<Station> link_rings(std::size_t l) const
  {
    std::vector<Station> st;
    for(std::size_t i = terminal_.first[l]; i <= terminal_.last[l]; ++i) st.push_back(station(l, i));
    // Narrowed junction caps narrow their ring too, so ring and cap stay one circle.
    // A single ring shared by two junctions takes the narrower of the two.
    if(st.size() == 1) st.front().r *= std::min(terminal_.shrink_first[l], terminal_.shrink_last[l]);
    else
    {
      st.front().r *= terminal_.shrink_first[l];
      st.back().r *= terminal_.shrink_last[l];
    }
    const auto& L = t_.links[l];
    return resolve_corners(st, !is_end(L.source), !is_end(L.target), to_array(t_.nodes[L.source].sample.point),
                           to_array(t_.nodes[L.target].sample.point), p_.straight_stretch_tolerance);
  }

  void build_link(std::size_t l, Initial_mesh_report& report)
  {
    const std::vector<Station> st = link_rings(l);
    Vec3d e1 = any_orthogonal(st.front().n);
    rings_[l].clear();
    for(std::size_t k = 0; k < st.size(); ++k)
    {
      if(k > 0) e1 = transport(e1, st[k - 1].n, st[k].n);
      const std::size_t m = ring_size_for(station(l, st[k].chain_index).r);
      std::vector<std::size_t> ring;
      for(const Vec3d& q : ring_points(st[k], e1, m))
        ring.push_back(primal_.add_vertex(q, Tube_face_label{int(l), -1, Tube_face_kind::BRANCH}));
      rings_[l].push_back(ring);
      ++report.rings;
      if(k > 0)
      {
        Tube_vertex_origin o;
        o.link = l;
        o.sample = st[k].chain_index;
        add_strip(rings_[l][k - 1], rings_[l][k], cone_between_stations(st[k - 1], st[k]), o);
      }
    }
    stations_[l] = st;
  }

  // Rounded cap (DESIGN 4.6): shrinking rings on the end sphere, then the pole.
  void build_cap(std::size_t n, Initial_mesh_report& report)
  {
    const std::size_t l = t_.nodes[n].links[0];
    const bool at_source = t_.links[l].source == n;
    const Station s = at_source ? stations_[l].front() : stations_[l].back();
    const std::vector<std::size_t>& ring = at_source ? rings_[l].front() : rings_[l].back();
    const Vec3d d = at_source ? mul3(s.n, -1.) : s.n;
    const bool root = t_.nodes[n].parent_link == none;
    const Tube_face_label label{int(l), int(n), root ? Tube_face_kind::ROOT_CAP : Tube_face_kind::LEAF_CAP};
    const Round_cone sphere = cone_between_stations(s, s);
    Tube_vertex_origin o;
    o.link = l;
    o.node = n;
    o.sample = s.chain_index;
    std::vector<std::size_t> previous = ring;
    const Vec3d e1 = sub3(primal_.pos[ring[0]], s.c);
    for(std::size_t k = 1; k <= p_.cap_rings; ++k)
    {
      const double theta = 0.5 * pi_d * double(k) / double(p_.cap_rings + 1);
      Station c;
      c.c = add3(s.c, mul3(d, s.r * std::sin(theta)));
      c.r = s.r * std::cos(theta);
      c.n = s.n;
      std::vector<std::size_t> next;
      for(const Vec3d& q : ring_points(c, normalized(e1, any_orthogonal(s.n)), ring.size(), 0.5 * double(k)))
        next.push_back(primal_.add_vertex(q, label));
      add_strip(previous, next, sphere, o);
      previous.swap(next);
    }
    const std::size_t pole = primal_.add_vertex(add3(s.c, mul3(d, s.r)), label);
    const std::size_t c = primal_.add_cone(sphere);
    for(std::size_t j = 0; j < previous.size(); ++j)
      primal_.add_triangle({previous[j], previous[(j + 1) % previous.size()], pole},
                           {Placement_kind::CONE, c, {0, 0, 0}}, o);
    ++report.caps;
  }

  /*
    The pieces of one link end at junction `J`: a tube of the ring's radius from the node centre
    to the ring, not a cone from the node sphere to the ring: near a furcation the ideal surface
    is the node sphere with the (thinner) branches leaving it, and a cone to a ring several
    samples out is far too fat. Both pieces contain the centre, so rays from it see one
    star-shaped surface. Beyond the link's first sample, its own segments: where thinning
    re-attached the children of a nearby furcation to this node, the tube from the centre straight
    to the terminal ring would cut their real crotch short.
    @todo For graphs whose links are single long segments (GXL trees: the node takes its parent
    edge's radius) the true first piece is a long taper from the node radius; adding that cone
    here halves their deviation but makes some OpenCCO junctions self-intersect.
  */
  void add_link_end_pieces(Junction_shape& J, std::size_t l, bool at_source, std::size_t group) const
  {
    const Station& s = at_source ? stations_[l].front() : stations_[l].back();
    const std::size_t ring_index = s.chain_index;
    const std::size_t first = at_source ? 1 : chains_.samples[l].size() - 2;
    const Station s1 = station(l, first);
    Round_cone cone;
    cone.set(J.centre, s.r, s1.c, s.r);
    J.cones.push_back(cone);
    J.group.push_back(group);
    for(std::size_t i = first; i != ring_index; i = at_source ? i + 1 : i - 1)
    {
      const Station a = station(l, i), b = station(l, at_source ? i + 1 : i - 1);
      J.cones.push_back(cone_between_stations(a, b));
      J.group.push_back(group);
      J.reach = std::max(J.reach, norm3(sub3(a.c, J.centre)) + a.r);
    }
    J.reach = std::max(J.reach, norm3(sub3(s.c, J.centre)) + s.r);
  }

  // The hull needs disjoint caps. Where the walk could not separate two rings (a short link, or
  // two links leaving almost together), narrow the caps on the sphere of directions only: the
  // hull's combinatorics then stay valid, and the placement (by rays onto the real cones) keeps
  // the geometry close. Links leaving in the same direction are an error (the input overlaps).
  static void separate_junction_caps(std::vector<Junction_cap>& caps, const std::vector<std::size_t>& cap_links,
                                     std::size_t n, Initial_mesh_report& report)
  {
    for(std::size_t i = 0; i < caps.size(); ++i)
      for(std::size_t j = i + 1; j < caps.size(); ++j)
      {
        const double sep = std::acos(std::min(1., std::max(-1., dot3(caps[i].axis, caps[j].axis))));
        if(sep < 1e-6)
        {
          report.overlapping_links.push_back({cap_links[i], cap_links[j]});
          std::ostringstream os;
          os << "branches " << cap_links[i] << " and " << cap_links[j] << " leave node " << n
             << " in the same direction (they overlap)";
          throw std::runtime_error(os.str());
        }
        const double sum = caps[i].angle + caps[j].angle;
        if(sum > 0.9 * sep)
        {
          const double f = 0.9 * sep / sum;
          caps[i].angle *= f;
          caps[j].angle *= f;
          ++report.shrunk_caps;
        }
      }
    // A cap too narrow for its ring's directions to be told apart (a ring of almost no radius
    // seen from the node): widen it to 1e-4 rad, at most 0.45 of its separation from each other
    // cap, narrowing that one if needed so that the pair stays within 0.9 of their separation.
    auto separation = [&](std::size_t i, std::size_t j) {
      return std::acos(std::min(1., std::max(-1., dot3(caps[i].axis, caps[j].axis))));
    };
    for(std::size_t i = 0; i < caps.size(); ++i)
    {
      if(caps[i].angle >= 1e-4) continue;
      double wide = 1e-4;
      for(std::size_t j = 0; j < caps.size(); ++j)
        if(j != i) wide = std::min(wide, 0.45 * separation(i, j));
      if(caps[i].angle >= wide) continue;
      caps[i].angle = wide;
      ++report.rebuilt_caps;
      for(std::size_t j = 0; j < caps.size(); ++j)
        if(j != i) caps[j].angle = std::min(caps[j].angle, 0.9 * separation(i, j) - wide);
    }
  }

  // The node sphere closes the pieces; then the index of each group's first piece.
  static void close_junction_shape(Junction_shape& J, std::size_t groups)
  {
    Round_cone sphere;
    sphere.set(J.centre, J.radius, J.centre, J.radius);
    J.cones.push_back(sphere);
    J.group.push_back(groups);
    for(std::size_t k = 0; k < J.group.size(); ++k)
      if(k == 0 || J.group[k] != J.group[k - 1]) J.group_begin.push_back(k);
    J.group_begin.push_back(J.group.size());
  }

  void build_junction_at(std::size_t n, Initial_mesh_report& report)
  {
    Junction_shape shape;
    shape.centre = to_array(t_.nodes[n].sample.point);
    shape.radius = CGAL::to_double(t_.nodes[n].sample.radius);
    shape.reach = shape.radius;
    std::vector<Junction_cap> caps;
    std::vector<std::size_t> cap_links;
    for(std::size_t l : t_.nodes[n].links)
      for(int side = 0; side < 2; ++side)
      {
        const bool at_source = side == 0;
        if((at_source ? t_.links[l].source : t_.links[l].target) != n) continue;
        Junction_cap cap;
        cap.loop = at_source ? rings_[l].front() : rings_[l].back();
        for(std::size_t v : cap.loop) cap.ring.push_back(primal_.pos[v]);
        const Cap_geometry g = cap_of(shape.centre, at_source ? stations_[l].front() : stations_[l].back(), 1.0);
        cap.axis = g.axis;
        cap.angle = g.angle;
        caps.push_back(cap);
        cap_links.push_back(l);
        add_link_end_pieces(shape, l, at_source, caps.size() - 1);
      }
    separate_junction_caps(caps, cap_links, n, report);
    close_junction_shape(shape, caps.size());
    const double spacing = 2 * pi_d / double(ring_size_for(shape.radius));
    std::vector<std::size_t> padding;
    std::vector<std::array<std::size_t, 3>> tris;
    std::vector<Vec3d> dirs;
    report.rebuilt_caps +=
      build_junction<Kernel>(shape.centre, shape.radius, spacing, caps, primal_.pos, padding, tris, dirs, hulls_);
    primal_.label.resize(primal_.pos.size(), Tube_face_label{-1, int(n), Tube_face_kind::JUNCTION});
    primal_.junctions.push_back(shape);
    Tube_vertex_origin o;
    o.node = n;
    for(std::size_t i = 0; i < tris.size(); ++i)
      primal_.add_triangle(tris[i], {Placement_kind::JUNCTION, primal_.junctions.size() - 1, dirs[i]}, o);
    ++report.junctions;
  }

  // ---------------------------------------------------------------- steps 4 and 5: the dual
  void make_dual()
  {
    orient_primal(primal_);
    dual_faces_ = dual_faces_of(primal_);
    const std::vector<Vec3d> ray = place_dual_vertices(primal_, p_.outward_offset);
    dual_pos_ = ray;
    if(p_.snap_to_creases) snapped_ = Junction_crease_snapping(primal_, dual_faces_, p_).run(ray, dual_pos_);
    else snapped_.assign(primal_.tris.size(), false);
  }

  Topo t_;
  const Initial_mesh_parameters& p_;
  Junction_hull_memo* hulls_ = nullptr;
  double abs_tol_ = 0;
  Link_chains<Kernel> chains_;
  Terminal_stations terminal_;
  std::vector<std::vector<Station>> stations_;                // per link: its rings' cross-sections
  std::vector<std::vector<std::vector<std::size_t>>> rings_;  // per link: its rings' primal vertices
  Primal_triangulation primal_;
  std::vector<Vec3d> dual_pos_;
  std::vector<std::vector<std::size_t>> dual_faces_;
  std::vector<bool> snapped_; // per dual vertex: placed on a junction crease
};

/*
  Stage 1 (paper 3.2) from a topology into a mesh, the worker of `make_initial_tube_mesh()`: builds
  the simplex mesh, clears `mesh` (only when not empty: clearing a Surface_mesh also drops the
  property maps a caller attached for the labels) and, when the construction succeeded, emits it
  with the points of `vpm` and the labels and origins of every face and vertex.
*/
template <typename Kernel, typename PolygonMesh, typename VPM, typename FaceLabelMap, typename VertexOriginMap>
Initial_mesh_report build_initial_tube_mesh(const Centerline_topology<Kernel>& topology, PolygonMesh& mesh,
                                            const Initial_mesh_parameters& parameters, VPM vpm,
                                            FaceLabelMap face_labels, VertexOriginMap vertex_origins)
{
  Simplex_mesh_builder<Kernel> builder(topology, parameters);
  Initial_mesh_report report = builder.build();
  if(!is_empty(mesh)) clear(mesh);
  if(!report.ok()) return report;
  builder.emit(mesh, vpm, face_labels, vertex_origins, report);
  return report;
}

} // namespace internal
} // namespace CGAL_tubes

#endif // CGAL_TUBES_INTERNAL_SIMPLEX_MESH_BUILDER_H
