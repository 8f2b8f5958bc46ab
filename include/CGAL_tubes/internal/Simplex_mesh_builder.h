// Copyright (c) 2026 CGAL_tubes developers.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_TUBES_INTERNAL_SIMPLEX_MESH_BUILDER_H
#define CGAL_TUBES_INTERNAL_SIMPLEX_MESH_BUILDER_H

// The worker behind make_initial_tube_mesh() (paper 3.2). It builds the triangulation whose dual
// is the simplex mesh: rings along every link (cross_sections.h), strips between consecutive rings
// (ring_stitching.h), a junction polyhedron at every node that is not an end (junctions.h) and a
// rounded cap at every end. Every simplex vertex is the dual of one triangle and is placed at the
// barycentre of that triangle (paper 3.2: "placing additional vertices at the barycenter of the
// triangles formed by the base edge of the polygon to connect to and the connecting cross-section
// vertex"), moved onto the round cone of its segment, or along the ray from the node centre onto
// the junction's cones: both projections are radial graphs over convex pieces, so the placed
// surface follows the ideal one without folding.

#include <CGAL_tubes/Centerline_topology.h>
#include <CGAL_tubes/Tube_mesh_labels.h>
#include <CGAL_tubes/internal/cross_sections.h>
#include <CGAL_tubes/internal/junctions.h>
#include <CGAL_tubes/internal/ring_stitching.h>
#include <CGAL_tubes/internal/round_cone.h>
#include <CGAL_tubes/triangulate_tube_mesh.h>

#include <CGAL/boost/graph/Euler_operations.h>
#include <CGAL/boost/graph/helpers.h>
#include <CGAL/boost/graph/iterator.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <map>
#include <numeric>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace CGAL_tubes {
namespace internal {

template <typename Kernel>
class Simplex_mesh_builder
{
  using Topo = Centerline_topology<Kernel>;
  using Sample = typename Topo::Sample;
  static constexpr std::size_t none = Topo::none;

  enum class Placement_kind { CONE, JUNCTION };
  struct Placement
  {
    Placement_kind kind = Placement_kind::CONE;
    std::size_t index = 0; // cone index, or junction index
    Vec3d dir{0, 0, 0};    // junction: ray direction from the node centre
  };
  struct Junction_shape
  {
    Vec3d centre{0, 0, 0};
    double radius = 0;
    std::vector<Round_cone> cones; // the pieces: per link end, then the node sphere
    std::vector<std::size_t> group; // per piece: the link end it belongs to (the sphere: its own)
    std::vector<std::size_t> group_begin; // pieces of group g: [group_begin[g], group_begin[g + 1])
    double reach = 0;
  };
  // A link end at a junction node: which link, which end, current terminal chain index.
  struct End
  {
    std::size_t link;
    bool at_source;
    std::size_t index;
    double shrink = 1;
  };

public:
  Simplex_mesh_builder(const Topo& topology, const Initial_mesh_parameters& parameters)
    : t_(topology), p_(parameters)
  {}

  Initial_mesh_report build()
  {
    Initial_mesh_report report;
    try
    {
      prepare();
      choose_terminal_stations(report);
      for(std::size_t l = 0; l < t_.links.size(); ++l) build_link(l, report);
      for(std::size_t n = 0; n < t_.nodes.size(); ++n)
      {
        if(is_end(n)) build_cap(n, report);
        else build_junction_at(n, report);
      }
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
    std::vector<vertex_descriptor> vd(dual_pos_.size());
    for(std::size_t i = 0; i < dual_pos_.size(); ++i)
    {
      vd[i] = add_vertex(mesh);
      put(vpm, vd[i], Point(dual_pos_[i][0], dual_pos_[i][1], dual_pos_[i][2]));
      Tube_vertex_origin o = origin_[i];
      if(o.link != none && o.sample != none) o.sample = chain_origin_[o.link][o.sample];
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
      put(face_labels, fd, vlabel_[f]);
    }
  }

private:
  // ---------------------------------------------------------------- topology helpers
  bool is_end(std::size_t n) const
  {
    const auto& N = t_.nodes[n];
    return N.links.size() == 1 && t_.links[N.links[0]].source != t_.links[N.links[0]].target;
  }
  static Vec3d v3(const typename Kernel::Point_3& p)
  {
    return {CGAL::to_double(p.x()), CGAL::to_double(p.y()), CGAL::to_double(p.z())};
  }
  static Vec3d v3(const typename Kernel::Vector_3& p)
  {
    return {CGAL::to_double(p.x()), CGAL::to_double(p.y()), CGAL::to_double(p.z())};
  }
  Station station(std::size_t l, std::size_t i) const
  {
    const Sample& s = chains_[l][i];
    Station st;
    st.c = v3(s.point);
    st.r = CGAL::to_double(s.radius);
    st.n = normalized(v3(s.normal), {0, 0, 1});
    st.chain_index = i;
    return st;
  }
  std::size_t ring_size_for(double r) const
  {
    return ring_size(r, p_.relative_chord_tolerance, abs_tol_, p_.min_ring_size, p_.max_ring_size);
  }

  void prepare()
  {
    double r_max = 0;
    for(const auto& n : t_.nodes) r_max = std::max(r_max, CGAL::to_double(n.sample.radius));
    for(const auto& l : t_.links)
      for(const auto& s : l.samples) r_max = std::max(r_max, CGAL::to_double(s.radius));
    abs_tol_ = p_.absolute_chord_tolerance >= 0 ? p_.absolute_chord_tolerance
                                                : 0.5 * p_.relative_chord_tolerance * r_max;
    // A link between two junctions needs at least one sample of its own for the ring both
    // junctions share: give one, at the midpoint, to those that have none.
    for(std::size_t l = 0; l < t_.links.size(); ++l)
    {
      auto& L = t_.links[l];
      if(!L.samples.empty() || is_end(L.source) || is_end(L.target)) continue;
      const Sample& a = t_.nodes[L.source].sample;
      const Sample& b = t_.nodes[L.target].sample;
      Sample m;
      m.point = CGAL::midpoint(a.point, b.point);
      m.radius = (a.radius + b.radius) / 2;
      m.normal = link_direction(t_, l);
      m.vertex = none;
      L.samples.push_back(m);
    }
    // Where the first segment from a junction is long, the walk below could only put the
    // terminal ring on the far sample, perhaps a sharp corner, with the junction polyhedron
    // spanning the whole segment. Candidates on the segment itself, just clear of the node
    // sphere, let the terminal ring stand where the tube leaves the junction.
    chains_.resize(t_.links.size());
    chain_origin_.resize(t_.links.size());
    for(std::size_t l = 0; l < t_.links.size(); ++l)
    {
      chains_[l] = t_.chain(l);
      std::vector<std::size_t>& origin = chain_origin_[l];
      origin.resize(chains_[l].size());
      for(std::size_t i = 0; i < origin.size(); ++i) origin[i] = i;
      for(int side = 0; side < 2; ++side)
      {
        const auto& L = t_.links[l];
        const std::size_t node = side == 0 ? L.source : L.target;
        std::vector<Sample>& c = chains_[l];
        if(is_end(node) || c.size() < 3) continue;
        const Sample& a = side == 0 ? c.front() : c.back();
        const Sample& b = side == 0 ? c[1] : c[c.size() - 2];
        const double R = CGAL::to_double(a.radius), rb = CGAL::to_double(b.radius);
        const Vec3d pa = v3(a.point), pb = v3(b.point);
        const double len = norm3(sub3(pb, pa));
        std::vector<Sample> extra;
        for(double f : {1.25, 1.75, 2.5, 3.5})
        {
          const double d = f * std::max(R, rb);
          if(d > len - 1.5 * std::max(R, rb)) break;
          Sample m = b;
          const double t = d / len;
          m.point = a.point + (b.point - a.point) * t;
          m.radius = a.radius + (b.radius - a.radius) * t;
          m.normal = (b.point - a.point) / (side == 0 ? len : -len);
          m.vertex = none;
          extra.push_back(m);
        }
        if(extra.empty()) continue;
        const std::size_t near = side == 0 ? 0 : origin.back();
        if(side == 0)
        {
          c.insert(c.begin() + 1, extra.begin(), extra.end());
          origin.insert(origin.begin() + 1, extra.size(), near);
        }
        else
        {
          c.insert(c.end() - 1, extra.rbegin(), extra.rend());
          origin.insert(origin.end() - 1, extra.size(), near);
        }
      }
    }
    first_.assign(t_.links.size(), 0);
    last_.assign(t_.links.size(), 0);
    shrink_first_.assign(t_.links.size(), 1.);
    shrink_last_.assign(t_.links.size(), 1.);
    for(std::size_t l = 0; l < t_.links.size(); ++l) last_[l] = chains_[l].size() - 1;
  }

  // ---------------------------------------------------------------- junction clearance
  // The cap a ring at `st` (radius scaled by `shrink`) makes on the sphere of directions of a node.
  struct Cap_geometry { Vec3d axis; double angle; double nearest; };
  Cap_geometry cap_of(const Vec3d& centre, const Station& st, double shrink) const
  {
    Cap_geometry g;
    g.axis = normalized(sub3(st.c, centre), st.n);
    g.angle = 0;
    g.nearest = std::numeric_limits<double>::infinity();
    Station s = st;
    s.r *= shrink;
    for(const Vec3d& q : ring_points(s, any_orthogonal(s.n), 24))
    {
      const Vec3d d = sub3(q, centre);
      const double len = norm3(d);
      g.nearest = std::min(g.nearest, len);
      g.angle = std::max(g.angle, std::acos(std::min(1., std::max(-1., dot3(d, g.axis) / len))));
    }
    return g;
  }

  // Whether the terminal ring of end `a` has a point inside the tube of end `b` near the node: the
  // cone from the node to b's terminal ring, and b's segments beyond it.
  bool ring_inside_tube(const Vec3d& centre, double R, const End& a, const End& b) const
  {
    Station s = station(a.link, a.index);
    s.r *= a.shrink;
    const std::vector<Vec3d> ring = ring_points(s, any_orthogonal(s.n), 16);
    const Station sb = station(b.link, b.index);
    std::vector<Round_cone> tube(1);
    tube[0].set(centre, R, sb.c, sb.r * b.shrink);
    const std::size_t N = chains_[b.link].size();
    for(std::size_t k = 0; k < 24; ++k)
    {
      const std::size_t i0 = b.at_source ? b.index + k : b.index - k;
      const std::size_t i1 = b.at_source ? i0 + 1 : i0 - 1;
      if(b.at_source ? i1 >= N : (b.index < k + 1)) break;
      const Station p = station(b.link, i0), q = station(b.link, i1);
      Round_cone c;
      c.set(p.c, p.r, q.c, q.r);
      tube.push_back(c);
    }
    for(const Vec3d& q : ring)
      for(const Round_cone& c : tube)
        if(c.signed_distance(q) < 0.05 * s.r) return true;
    return false;
  }

  // Candidate chain indices for the terminal ring of a link end at a junction.
  std::pair<std::size_t, std::size_t> candidate_range(const End& e) const
  {
    const std::size_t N = chains_[e.link].size();
    const auto& L = t_.links[e.link];
    if(e.at_source) return {1, is_end(L.target) ? N - 1 : N - 2};
    return {is_end(L.source) ? 0 : 1, N - 2};
  }

  /*
    Walks every link end at each junction outwards until its ring lies outside the node sphere
    and its cap is clear of the other caps (thinning already removed the cross-sections inside the
    influence sphere; this adds what a junction polyhedron needs: separate patches per link).
    When a ring cannot move further, both caps of a conflicting pair are narrowed.
  */
  void choose_terminal_stations(Initial_mesh_report& report)
  {
    for(std::size_t n = 0; n < t_.nodes.size(); ++n)
    {
      if(is_end(n)) continue;
      const Vec3d centre = v3(t_.nodes[n].sample.point);
      const double R = CGAL::to_double(t_.nodes[n].sample.radius);
      std::vector<End> ends;
      for(std::size_t l : t_.nodes[n].links)
      {
        if(t_.links[l].source == n) ends.push_back({l, true, 1});
        if(t_.links[l].target == n) ends.push_back({l, false, chains_[l].size() - 2});
      }
      for(End& e : ends) e.index = e.at_source ? candidate_range(e).first : candidate_range(e).second;
      auto can_advance = [&](const End& e) {
        const auto range = candidate_range(e);
        return e.at_source ? e.index < range.second : e.index > range.first;
      };
      auto advance = [&](End& e) { e.index = e.at_source ? e.index + 1 : e.index - 1; };
      for(int iteration = 0; iteration < 10000; ++iteration)
      {
        std::vector<Cap_geometry> caps;
        for(const End& e : ends) caps.push_back(cap_of(centre, station(e.link, e.index), e.shrink));
        bool changed = false;
        for(std::size_t i = 0; i < ends.size() && !changed; ++i)
          if(caps[i].nearest < 1.02 * R && can_advance(ends[i])) { advance(ends[i]); changed = true; }
        // A ring still inside a sibling's tube would make the two tubes interpenetrate.
        for(std::size_t i = 0; i < ends.size() && !changed; ++i)
          for(std::size_t j = 0; j < ends.size() && !changed; ++j)
          {
            if(i == j || ends[i].link == ends[j].link || !can_advance(ends[i])) continue;
            if(ring_inside_tube(centre, R, ends[i], ends[j])) { advance(ends[i]); changed = true; }
          }
        for(std::size_t i = 0; i < ends.size() && !changed; ++i)
          for(std::size_t j = i + 1; j < ends.size() && !changed; ++j)
          {
            const double sep = std::acos(std::min(1., std::max(-1., dot3(caps[i].axis, caps[j].axis))));
            if(sep >= (caps[i].angle + caps[j].angle) * (1 + p_.junction_clearance)) continue;
            const std::size_t big = caps[i].angle >= caps[j].angle ? i : j, small = big == i ? j : i;
            if(can_advance(ends[big])) advance(ends[big]);
            else if(can_advance(ends[small])) advance(ends[small]);
            else
            {
              ends[i].shrink *= 0.9;
              ends[j].shrink *= 0.9;
              ++report.shrunk_caps;
            }
            changed = true;
          }
        if(!changed) break;
      }
      for(const End& e : ends)
      {
        if(e.at_source) { first_[e.link] = e.index; shrink_first_[e.link] = e.shrink; }
        else { last_[e.link] = e.index; shrink_last_[e.link] = e.shrink; }
      }
      std::size_t children = 0;
      for(std::size_t l : t_.nodes[n].links) if(t_.links[l].source == n) ++children;
      report.max_furcation_order = std::max(report.max_furcation_order, children);
    }
    // Ends walked past each other on a short link: one ring, shared by both sides.
    for(std::size_t l = 0; l < t_.links.size(); ++l)
      if(first_[l] > last_[l])
      {
        last_[l] = first_[l];
        shrink_last_[l] = shrink_first_[l] = std::min(shrink_first_[l], shrink_last_[l]);
      }
  }

  // ---------------------------------------------------------------- primal construction
  std::size_t add_primal(const Vec3d& p, const Tube_face_label& label)
  {
    pos_.push_back(p);
    vlabel_.push_back(label);
    return pos_.size() - 1;
  }
  // A cone of link `l` at position `key` along it (segment index; -1 and stations for the caps).
  void add_cone(const Round_cone& cone, std::size_t l, long key)
  {
    cones_.push_back(cone);
    cone_link_.push_back(l);
    cone_key_.push_back(key);
    if(link_cones_.size() < t_.links.size()) link_cones_.resize(t_.links.size());
    link_cones_[l].push_back(cones_.size() - 1);
  }
  void add_strip(const std::vector<std::size_t>& a, const std::vector<std::size_t>& b,
                 const Round_cone& cone, const Tube_vertex_origin& origin, long key)
  {
    const std::size_t first = tris_.size();
    stitch_loops(a, b, pos_, tris_);
    add_cone(cone, origin.link, key);
    for(std::size_t i = first; i < tris_.size(); ++i)
    {
      place_.push_back({Placement_kind::CONE, cones_.size() - 1, {0, 0, 0}});
      origin_.push_back(origin);
    }
  }

  /*
    Ring planes and corners. Between kept cross-sections the tube is a straight round cone, so a
    ring's plane bisects the two segments that meet there (a mitre; the smoothed tangent of the
    dense input can be far from it once thinning has removed samples). Where a long segment meets
    a corner, the simplex faces around the corner ring would span the whole segment and cut the
    corner through the tube; an extra ring perpendicular to the segment, 1.5 radii from the corner,
    keeps those faces short. Terminal rings at junctions keep the normal the junction walk used.
  */
  std::vector<Station> resolve_corners(std::size_t l, std::vector<Station> st) const
  {
    const bool junction_first = !is_end(t_.links[l].source), junction_last = !is_end(t_.links[l].target);
    std::vector<Vec3d> dir;
    std::vector<double> turn;
    auto measure = [&]() {
      const std::size_t n = st.size();
      dir.assign(n > 1 ? n - 1 : 0, Vec3d{0, 0, 1});
      turn.assign(n, 0.0);
      for(std::size_t k = 0; k + 1 < n; ++k) dir[k] = normalized(sub3(st[k + 1].c, st[k].c), st[k].n);
      for(std::size_t k = 1; k + 1 < n; ++k)
        turn[k] = std::acos(std::min(1., std::max(-1., dot3(dir[k - 1], dir[k]))));
    };
    // The mitre of a turn theta reaches r tan(theta / 2) along each segment; where two mitres of one
    // segment would cross, the segment is too short for both corners: drop the gentler one (the
    // tube then turns once, by about the sum, at the other).
    const double max_turn = 165 * pi_d / 180;
    measure();
    for(bool changed = true; changed && st.size() > 2;)
    {
      changed = false;
      for(std::size_t k = 0; k + 1 < st.size() && !changed; ++k)
      {
        const double L = norm3(sub3(st[k + 1].c, st[k].c));
        const double ra = st[k].r, rb = st[k + 1].r;
        const double need = 1.1 * (ra * std::tan(0.5 * std::min(turn[k], max_turn)) +
                                   rb * std::tan(0.5 * std::min(turn[k + 1], max_turn)));
        if(L >= need) continue;
        const bool k_interior = k > 0, k1_interior = k + 2 < st.size();
        if(!k_interior && !k1_interior) continue;
        const std::size_t drop = !k_interior ? k + 1 : !k1_interior ? k : (turn[k] <= turn[k + 1] ? k : k + 1);
        st.erase(st.begin() + long(drop));
        measure();
        changed = true;
      }
    }
    const std::size_t n = st.size();
    if(n < 2) return st;
    std::vector<Station> out = st;
    for(std::size_t k = 0; k < n; ++k)
    {
      if(k > 0 && k + 1 < n)
      {
        out[k].n = normalized(add3(dir[k - 1], dir[k]), dir[k]);
        // The mitre of two straight tubes of radius r turning by theta is an ellipse with
        // semi-axes r and r / cos(theta / 2): the ring there is exactly where the two tubes meet,
        // so neither strip enters the other tube on the inner side of the bend.
        const Vec3d bend = sub3(dir[k], dir[k - 1]);
        if(norm3(bend) > 1e-9)
        {
          out[k].stretch_dir = normalized(bend, any_orthogonal(out[k].n));
          out[k].stretch = 1.0 / std::cos(0.5 * std::min(turn[k], max_turn));
        }
      }
      else if(k == 0 && !junction_first) out[k].n = dir[0];
      else if(k + 1 == n && !junction_last) out[k].n = dir[n - 2];
      else if(k == 0)
      {
        // A terminal ring at a junction bisects the way in from the node and the first segment.
        const Vec3d in = normalized(sub3(st[0].c, v3(t_.nodes[t_.links[l].source].sample.point)), dir[0]);
        out[0].n = normalized(add3(in, dir[0]), dir[0]);
      }
      else
      {
        const Vec3d out_dir = normalized(sub3(v3(t_.nodes[t_.links[l].target].sample.point), st[n - 1].c), dir[n - 2]);
        out[n - 1].n = normalized(add3(dir[n - 2], out_dir), dir[n - 2]);
      }
    }
    // Where a long segment meets a corner, the simplex faces around the mitre ring would span the
    // whole segment; a ring perpendicular to the segment just past the mitre keeps them short.
    const double corner = 20 * pi_d / 180;
    std::vector<Station> result;
    for(std::size_t k = 0; k < n; ++k)
    {
      result.push_back(out[k]);
      if(k + 1 == n) break;
      const double L = norm3(sub3(st[k + 1].c, st[k].c));
      const double ra = st[k].r, rb = st[k + 1].r;
      const double da = ra * (std::tan(0.5 * std::min(turn[k], max_turn)) + 1.0);
      const double db = rb * (std::tan(0.5 * std::min(turn[k + 1], max_turn)) + 1.0);
      if(L <= 1.5 * (da + db) || L <= 4 * std::max(ra, rb)) continue;
      auto at = [&](double d, std::size_t nearest) {
        Station x;
        const double t = d / L;
        x.c = add3(st[k].c, mul3(sub3(st[k + 1].c, st[k].c), t));
        x.r = ra + t * (rb - ra);
        x.n = dir[k];
        x.chain_index = st[nearest].chain_index;
        return x;
      };
      // A face around the mitre reaches a third of the segment; bent by theta there it strays by
      // about (L / 3) sin(theta / 2) from the tube: keep that below a fifth of the radius.
      const double corner_a = std::min(corner, 2 * std::asin(std::min(1., 0.6 * ra / L)));
      const double corner_b = std::min(corner, 2 * std::asin(std::min(1., 0.6 * rb / L)));
      if(turn[k] > corner_a || (k == 0 && junction_first)) result.push_back(at(da, k));
      if(turn[k + 1] > corner_b || (k + 2 == n && junction_last)) result.push_back(at(L - db, k + 1));
    }
    return result;
  }

  void build_link(std::size_t l, Initial_mesh_report& report)
  {
    std::vector<Station> st;
    for(std::size_t i = first_[l]; i <= last_[l]; ++i) st.push_back(station(l, i));
    // Narrowed junction caps narrow their ring too, so ring and cap stay one circle.
    // A single ring shared by two junctions takes the narrower of the two.
    if(st.size() == 1) st.front().r *= std::min(shrink_first_[l], shrink_last_[l]);
    else
    {
      st.front().r *= shrink_first_[l];
      st.back().r *= shrink_last_[l];
    }
    st = resolve_corners(l, st);
    Vec3d e1 = any_orthogonal(st.front().n);
    rings_.resize(t_.links.size());
    rings_[l].clear();
    for(std::size_t k = 0; k < st.size(); ++k)
    {
      if(k > 0) e1 = transport(e1, st[k - 1].n, st[k].n);
      const std::size_t m = ring_size_for(station(l, st[k].chain_index).r);
      std::vector<std::size_t> ring;
      for(const Vec3d& q : ring_points(st[k], e1, m))
        ring.push_back(add_primal(q, Tube_face_label{int(l), -1, Tube_face_kind::BRANCH}));
      rings_[l].push_back(ring);
      ++report.rings;
      if(k > 0)
      {
        Round_cone cone;
        cone.set(st[k - 1].c, st[k - 1].r, st[k].c, st[k].r);
        Tube_vertex_origin o;
        o.link = l;
        o.sample = st[k].chain_index;
        add_strip(rings_[l][k - 1], rings_[l][k], cone, o, long(k) - 1);
      }
    }
    stations_.resize(t_.links.size());
    stations_[l] = st;
  }

  void build_cap(std::size_t n, Initial_mesh_report& report)
  {
    const std::size_t l = t_.nodes[n].links[0];
    const bool at_source = t_.links[l].source == n;
    const Station s = at_source ? stations_[l].front() : stations_[l].back();
    const std::vector<std::size_t>& ring = at_source ? rings_[l].front() : rings_[l].back();
    const Vec3d d = at_source ? mul3(s.n, -1.) : s.n;
    const bool root = t_.nodes[n].parent_link == none;
    const Tube_face_label label{int(l), int(n), root ? Tube_face_kind::ROOT_CAP : Tube_face_kind::LEAF_CAP};
    Round_cone sphere;
    sphere.set(s.c, s.r, s.c, s.r);
    Tube_vertex_origin o;
    o.link = l;
    o.node = n;
    o.sample = s.chain_index;
    const long cap_key = at_source ? -1 : long(stations_[l].size()) - 1;
    // Rounded cap (DESIGN 4.6): shrinking rings on the end sphere, then the pole.
    std::vector<std::size_t> previous = ring;
    const Vec3d e1 = sub3(pos_[ring[0]], s.c);
    for(std::size_t k = 1; k <= p_.cap_rings; ++k)
    {
      const double theta = 0.5 * pi_d * double(k) / double(p_.cap_rings + 1);
      Station c;
      c.c = add3(s.c, mul3(d, s.r * std::sin(theta)));
      c.r = s.r * std::cos(theta);
      c.n = s.n;
      std::vector<std::size_t> next;
      for(const Vec3d& q : ring_points(c, normalized(e1, any_orthogonal(s.n)), ring.size(), 0.5 * double(k)))
        next.push_back(add_primal(q, label));
      add_strip(previous, next, sphere, o, cap_key);
      previous.swap(next);
    }
    const std::size_t pole = add_primal(add3(s.c, mul3(d, s.r)), label);
    add_cone(sphere, l, cap_key);
    for(std::size_t j = 0; j < previous.size(); ++j)
    {
      tris_.push_back({previous[j], previous[(j + 1) % previous.size()], pole});
      place_.push_back({Placement_kind::CONE, cones_.size() - 1, {0, 0, 0}});
      origin_.push_back(o);
    }
    ++report.caps;
  }

  void build_junction_at(std::size_t n, Initial_mesh_report& report)
  {
    Junction_shape shape;
    shape.centre = v3(t_.nodes[n].sample.point);
    shape.radius = CGAL::to_double(t_.nodes[n].sample.radius);
    shape.reach = shape.radius;
    std::vector<Junction_cap> caps;
    std::vector<std::size_t> cap_links;
    for(std::size_t l : t_.nodes[n].links)
    {
      for(int side = 0; side < 2; ++side)
      {
        const bool at_source = side == 0;
        if((at_source ? t_.links[l].source : t_.links[l].target) != n) continue;
        const Station& s = at_source ? stations_[l].front() : stations_[l].back();
        Junction_cap cap;
        cap.loop = at_source ? rings_[l].front() : rings_[l].back();
        for(std::size_t v : cap.loop) cap.ring.push_back(pos_[v]);
        const Cap_geometry g = cap_of(shape.centre, s, 1.0);
        cap.axis = g.axis;
        cap.angle = g.angle;
        caps.push_back(cap);
        cap_links.push_back(l);
        // A tube of the ring's radius from the node centre to the ring, not a cone from the node
        // sphere to the ring: near a furcation the ideal surface is the node sphere with the
        // (thinner) branches leaving it, and a cone to a ring several samples out is far too fat.
        // Both pieces contain the centre, so rays from it see one star-shaped surface.
        // @todo For graphs whose links are single long segments (GXL trees: the node takes its
        // parent edge's radius) the true first piece is a long taper from the node radius; adding
        // that cone here halves their deviation but makes some OpenCCO junctions self-intersect.
        // Beyond the link's first sample, its own segments: where thinning re-attached the
        // children of a nearby furcation to this node, the tube from the centre straight to the
        // terminal ring would cut their real crotch short.
        const std::size_t group = caps.size() - 1;
        const std::size_t ring_index = s.chain_index;
        const std::size_t first = at_source ? 1 : chains_[l].size() - 2;
        const Station s1 = station(l, first);
        Round_cone cone;
        cone.set(shape.centre, s.r, s1.c, s.r);
        shape.cones.push_back(cone);
        shape.group.push_back(group);
        for(std::size_t i = first; i != ring_index; i = at_source ? i + 1 : i - 1)
        {
          const Station a = station(l, i), b = station(l, at_source ? i + 1 : i - 1);
          cone.set(a.c, a.r, b.c, b.r);
          shape.cones.push_back(cone);
          shape.group.push_back(group);
          shape.reach = std::max(shape.reach, norm3(sub3(a.c, shape.centre)) + a.r);
        }
        shape.reach = std::max(shape.reach, norm3(sub3(s.c, shape.centre)) + s.r);
      }
    }
    // The hull needs disjoint caps. Where the walk could not separate two rings (a short link, or
    // two links leaving almost together), narrow the caps on the sphere of directions only: the
    // hull's combinatorics then stay valid, and the placement (by rays onto the real cones) keeps
    // the geometry close.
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
    Round_cone sphere;
    sphere.set(shape.centre, shape.radius, shape.centre, shape.radius);
    shape.cones.push_back(sphere);
    shape.group.push_back(caps.size());
    for(std::size_t k = 0; k < shape.group.size(); ++k)
      if(k == 0 || shape.group[k] != shape.group[k - 1]) shape.group_begin.push_back(k);
    shape.group_begin.push_back(shape.group.size());
    const double spacing = 2 * pi_d / double(ring_size_for(shape.radius));
    std::vector<std::size_t> padding;
    std::vector<std::array<std::size_t, 3>> tris;
    std::vector<Vec3d> dirs;
    build_junction(shape.centre, shape.radius, spacing, caps, pos_, padding, tris, dirs);
    vlabel_.resize(pos_.size(), Tube_face_label{-1, int(n), Tube_face_kind::JUNCTION});
    junctions_.push_back(shape);
    Tube_vertex_origin o;
    o.node = n;
    for(std::size_t i = 0; i < tris.size(); ++i)
    {
      tris_.push_back(tris[i]);
      place_.push_back({Placement_kind::JUNCTION, junctions_.size() - 1, dirs[i]});
      origin_.push_back(o);
    }
    ++report.junctions;
  }

  // ---------------------------------------------------------------- the dual
  Vec3d place(std::size_t f) const
  {
    const auto& t = tris_[f];
    const Placement& pl = place_[f];
    if(pl.kind == Placement_kind::CONE)
    {
      const Vec3d bary = mul3(add3(add3(pos_[t[0]], pos_[t[1]]), pos_[t[2]]), 1. / 3);
      const Round_cone& cone = cones_[pl.index];
      if(!cone.is_sphere)
      {
        // Radially from the segment's axis line, not to the nearest point of the round cone: at a
        // mitre ring the strip reaches past the segment's end on the outer side of a bend.
        const double x = dot3(sub3(bary, cone.a), cone.u);
        const double t01 = std::min(1., std::max(0., x / cone.L));
        const double r = cone.ra + t01 * (cone.rb - cone.ra);
        const Vec3d axis = add3(cone.a, mul3(cone.u, x));
        const Vec3d radial = normalized(sub3(bary, axis), cone.e1);
        return add3(axis, mul3(radial, r * (1 + p_.outward_offset)));
      }
      const Round_cone_eval e = cone.evaluate(bary);
      const Vec3d out = normalized(sub3(e.closest, bary), normalized(sub3(bary, cone.a), {0, 0, 1}));
      // The closest point lies along the cone's outward normal from inside points.
      const Vec3d normal = e.signed_distance < 0 ? out : mul3(out, -1.);
      return add3(e.closest, mul3(normal, p_.outward_offset * e.local_radius));
    }
    return junction_point(junctions_[pl.index], pl.dir);
  }

  // Where the ray from the junction's centre in direction `dir` leaves the junction, lifted by
  // the outward offset.
  Vec3d junction_point(const Junction_shape& J, const Vec3d& dir) const
  {
    return add3(J.centre, mul3(dir, exit_distance(J, dir, nullptr) + p_.outward_offset * J.radius));
  }

  /*
    Which piece a ray leaves last decides which part of the surface a direction sees. A triangle
    whose corners see two different pieces straddles a concave crease (two tubes, or a tube and
    the node sphere, meeting), and its ray-placed vertex would sit on one side with its faces
    bridging the crease. Its vertex belongs on the crease, between the two points where the crease
    crosses the triangle's edges, so that neighbouring vertices along the crease keep the spacing
    of the triangles (a vertex moved towards one corner would meet its neighbour's there). Left
    where it was when three pieces meet in the triangle, or where a neighbouring junction covers
    the crease.
  */
  Vec3d crease_direction(const Junction_shape& J, const std::array<std::size_t, 3>& t, const Vec3d& centre_dir,
                         const std::array<std::size_t, 3>& piece) const
  {
    Vec3d d[3];
    for(int k = 0; k < 3; ++k) d[k] = normalized(sub3(pos_[t[k]], J.centre), centre_dir);
    if(piece[0] == piece[1] && piece[1] == piece[2]) return centre_dir;
    if(piece[0] != piece[1] && piece[1] != piece[2] && piece[0] != piece[2]) return centre_dir;
    // The two pieces; the corners seeing each.
    const std::size_t pa = piece[0], pb = piece[1] != pa ? piece[1] : piece[2];
    std::vector<Vec3d> cross;
    for(int k = 0; k < 3; ++k)
    {
      const int n = (k + 1) % 3;
      if(piece[k] != piece[n])
        cross.push_back(piece[k] == pa ? crease_crossing(J, d[k], d[n], pa, pb) : crease_crossing(J, d[n], d[k], pa, pb));
    }
    // The mean of the two crease points is off the crease by its curvature: back onto it along
    // the arc towards a corner on the other side.
    const Vec3d m = normalized(add3(cross[0], cross[1]), centre_dir);
    const bool m_sees_a = group_exit(J, m, pa) >= group_exit(J, m, pb);
    Vec3d on = m;
    for(int k = 0; k < 3; ++k)
      if((piece[k] == pa) != m_sees_a) { on = m_sees_a ? crease_crossing(J, m, d[k], pa, pb) : crease_crossing(J, d[k], m, pa, pb); break; }
    // A third piece covering the crease point, or a neighbouring junction covering it: the
    // surface there is not this crease.
    std::size_t seen = 0;
    const double rho = exit_distance(J, on, &seen);
    if(seen != pa && seen != pb) return centre_dir;
    const Vec3d q = add3(J.centre, mul3(on, rho));
    if(p_.surface_reference && p_.surface_reference(q) < -0.05) return centre_dir;
    // Junctions whose centre is within the largest reach of q along x (sorted by x), not all.
    const auto first = std::lower_bound(junctions_by_x_.begin(), junctions_by_x_.end(), q[0] - max_reach_,
                                        [&](std::size_t j, double x) { return junctions_[j].centre[0] < x; });
    for(auto it = first; it != junctions_by_x_.end() && junctions_[*it].centre[0] <= q[0] + max_reach_; ++it)
    {
      const Junction_shape& o = junctions_[*it];
      if(&o == &J || norm3(sub3(q, o.centre)) > o.reach) continue;
      for(const Round_cone& c : o.cones)
        if(c.signed_distance(q) < -0.02 * J.radius) return centre_dir;
    }
    return on;
  }

  // The crease between pieces pa and pb on the arc from a (which sees pa) to b (which sees pb).
  Vec3d crease_crossing(const Junction_shape& J, Vec3d a, Vec3d b, std::size_t pa, std::size_t pb) const
  {
    for(int i = 0; i < 32 && norm3(sub3(a, b)) > 1e-9; ++i)
    {
      const Vec3d m = normalized(add3(a, b), a);
      (group_exit(J, m, pa) >= group_exit(J, m, pb) ? a : b) = m;
    }
    return a;
  }

  /*
    Where the crease passes near a corner of the junction triangulation, the triangles around
    that corner all meet it at about one point, and their vertices would leave slivers. Each
    vertex on a crease with a neighbour on the same crease at both sides moves halfway towards
    their midpoint and back onto the crease, a few times: vertices spread evenly along each crease
    and keep their order (a one-dimensional smoothing).
  */
  void relax_along_creases(const std::vector<bool>& snapped)
  {
    struct Node { std::size_t f; Vec3d dir, side[2]; std::size_t piece[2]; std::vector<std::size_t> nb; };
    std::vector<Node> nodes;
    std::map<std::size_t, std::size_t> node_of;
    for(std::size_t f = 0; f < tris_.size(); ++f)
    {
      if(!snapped[f]) continue;
      const Junction_shape& J = junctions_[place_[f].index];
      Node n;
      n.f = f;
      n.dir = normalized(sub3(dual_pos_[f], J.centre), place_[f].dir);
      int sides = 0;
      for(int k = 0; k < 3 && sides < 2; ++k)
      {
        const Vec3d d = normalized(sub3(pos_[tris_[f][k]], J.centre), n.dir);
        const std::size_t pk = corner_piece_[f][k];
        if(sides == 1 && pk == n.piece[0]) continue;
        n.side[sides] = d;
        n.piece[sides++] = pk;
      }
      if(sides < 2) continue;
      node_of[f] = nodes.size();
      nodes.push_back(n);
    }
    std::map<std::pair<std::size_t, std::size_t>, std::vector<std::size_t>> by_edge;
    for(const Node& n : nodes)
      for(int k = 0; k < 3; ++k)
      {
        const std::size_t a = tris_[n.f][k], b = tris_[n.f][(k + 1) % 3];
        by_edge[{std::min(a, b), std::max(a, b)}].push_back(node_of[n.f]);
      }
    auto same_crease = [&](const Node& a, const Node& b) {
      return place_[a.f].index == place_[b.f].index &&
             std::min(a.piece[0], a.piece[1]) == std::min(b.piece[0], b.piece[1]) &&
             std::max(a.piece[0], a.piece[1]) == std::max(b.piece[0], b.piece[1]);
    };
    for(const auto& e : by_edge)
      if(e.second.size() == 2 && same_crease(nodes[e.second[0]], nodes[e.second[1]]))
      {
        nodes[e.second[0]].nb.push_back(e.second[1]);
        nodes[e.second[1]].nb.push_back(e.second[0]);
      }
    for(int iteration = 0; iteration < p_.crease_relaxation; ++iteration)
    {
      std::vector<Vec3d> next(nodes.size());
      for(std::size_t i = 0; i < nodes.size(); ++i)
      {
        const Node& n = nodes[i];
        next[i] = n.dir;
        if(n.nb.size() != 2) continue;
        const Junction_shape& J = junctions_[place_[n.f].index];
        const Vec3d mid = mul3(add3(nodes[n.nb[0]].dir, nodes[n.nb[1]].dir), 0.5);
        const Vec3d m = normalized(add3(mul3(n.dir, 0.5), mul3(mid, 0.5)), n.dir);
        const std::size_t pa = n.piece[0], pb = n.piece[1];
        next[i] = group_exit(J, m, pa) >= group_exit(J, m, pb) ? crease_crossing(J, m, n.side[1], pa, pb)
                                                              : crease_crossing(J, n.side[0], m, pa, pb);
      }
      for(std::size_t i = 0; i < nodes.size(); ++i) nodes[i].dir = next[i];
    }
    for(const Node& n : nodes) dual_pos_[n.f] = junction_point(junctions_[place_[n.f].index], n.dir);
  }

  // The farthest point along the ray from the junction's centre in direction `dir` (unit) that
  // piece group `g` (a link's tube, or the node sphere) may hold: the far intersections with its
  // pieces' bounding spheres (0 when the ray misses them all).
  double group_bound(const Junction_shape& J, const Vec3d& dir, std::size_t g) const
  {
    double far = 0;
    for(std::size_t k = J.group_begin[g]; k < J.group_begin[g + 1]; ++k)
    {
      const Round_cone& c = J.cones[k];
      const Vec3d m = sub3(mul3(add3(c.a, c.b), 0.5), J.centre);
      const double rad = 0.5 * norm3(sub3(c.b, c.a)) + std::max(c.ra, c.rb);
      const double along = dot3(m, dir), off2 = dot3(m, m) - along * along;
      if(off2 <= rad * rad) far = std::max(far, along + std::sqrt(rad * rad - off2));
    }
    return far;
  }

  // Where a ray from `o` in direction `d` (unit) leaves a sphere or a cylinder-with-round-ends
  // (ra == rb) starting at `o`: closed form, the hot path of the crease search. -1 otherwise.
  static double exit_from_start(const Round_cone& c, const Vec3d& o, const Vec3d& d)
  {
    if(c.is_sphere && norm3(sub3(c.a, o)) == 0) return c.ra;
    if(c.is_sphere || c.ra != c.rb || norm3(sub3(c.a, o)) != 0) return -1;
    const double r = c.ra, du = dot3(d, c.u), side2 = std::max(0., 1 - du * du);
    if(du <= 0) return r; // backwards: through the start's sphere
    // Sideways through the cylinder, when that point lies before the far end.
    if(side2 > 0 && du * r <= c.L * std::sqrt(side2)) return r / std::sqrt(side2);
    // Through the far end's sphere (the larger root of |t d - L u|^2 = r^2).
    const double bl = du * c.L, disc = bl * bl - (c.L * c.L - r * r);
    return disc >= 0 ? bl + std::sqrt(disc) : r;
  }

  // How far a ray from the junction's centre stays inside piece group `g` (each group contains
  // the centre, so it is one interval); `hi` bounds it from above.
  double group_exit(const Junction_shape& J, const Vec3d& dir, std::size_t g, double hi = -1) const
  {
    // The first piece of every group starts at the centre; the segments beyond it (rare) need a
    // bisection over the whole group, from the first piece's exit outwards.
    const std::size_t first = J.group_begin[g], end = J.group_begin[g + 1];
    double lo = exit_from_start(J.cones[first], J.centre, dir);
    if(lo >= 0 && end == first + 1) return lo;
    auto inside = [&](double rho) {
      const Vec3d q = add3(J.centre, mul3(dir, rho));
      for(std::size_t k = first; k < end; ++k)
        if(J.cones[k].signed_distance(q) < 0) return true;
      return false;
    };
    if(hi < 0) hi = group_bound(J, dir, g);
    if(lo < 0) lo = 0;
    if(hi <= lo || (!inside(0.5 * (lo + hi)) && !inside(lo + 1e-9 * J.reach))) return lo;
    for(int i = 0; i < 48 && hi - lo > 1e-13 * J.reach; ++i)
    {
      const double mid = 0.5 * (lo + hi);
      (inside(mid) ? lo : hi) = mid;
    }
    return lo;
  }

  // How far a ray from the junction's centre stays inside the union of its pieces (each group
  // contains the centre, so the union is star-shaped from it), and which group it leaves last.
  double exit_distance(const Junction_shape& J, const Vec3d& dir, std::size_t* piece) const
  {
    // Ties go to the sphere, then to the first link: a tube as wide as the node coincides with
    // the sphere over a whole hemisphere, and rounding must not make a crease of it.
    const std::size_t groups = J.group_begin.size() - 1;
    double best = group_exit(J, dir, groups - 1);
    if(piece) *piece = groups - 1;
    for(std::size_t g = 0; g + 1 < groups; ++g)
    {
      const double bound = group_bound(J, dir, g);
      if(bound <= best + 1e-9 * J.radius) continue;
      const double rho = group_exit(J, dir, g, bound);
      if(rho > best + 1e-9 * J.radius) { best = rho; if(piece) *piece = g; }
    }
    return best;
  }

  void make_dual()
  {
    const std::size_t nv = pos_.size(), nf = tris_.size();
    // Orientation: make each triangle agree with its neighbours, then each component outward.
    // Strips, caps and hulls are stitched with orientations of their own; a breadth-first pass
    // over shared edges reconciles them (the triangulation is a closed orientable manifold).
    std::map<std::pair<std::size_t, std::size_t>, std::vector<std::size_t>> edge_faces;
    for(std::size_t f = 0; f < nf; ++f)
      for(int k = 0; k < 3; ++k)
      {
        const std::size_t a = tris_[f][k], b = tris_[f][(k + 1) % 3];
        edge_faces[{std::min(a, b), std::max(a, b)}].push_back(f);
      }
    for(const auto& ef : edge_faces)
      if(ef.second.size() != 2)
      {
        std::ostringstream os;
        const Tube_face_label& a = vlabel_[ef.first.first];
        os << "internal error: primal edge (" << ef.first.first << ", " << ef.first.second << ") has "
           << ef.second.size() << " triangles (" << to_string(a.kind) << " of link " << a.link
           << ", node " << a.node << "; triangles from";
        for(std::size_t f : ef.second)
          os << " [" << (place_[f].kind == Placement_kind::CONE ? "strip" : "junction") << " link "
             << long(origin_[f].link == none ? -1 : long(origin_[f].link)) << " node "
             << long(origin_[f].node == none ? -1 : long(origin_[f].node)) << "]";
        os << ")";
        throw std::runtime_error(os.str());
      }
    auto has_directed = [&](std::size_t f, std::size_t a, std::size_t b) {
      for(int k = 0; k < 3; ++k) if(tris_[f][k] == a && tris_[f][(k + 1) % 3] == b) return true;
      return false;
    };
    std::vector<int> component(nf, -1);
    int components = 0;
    for(std::size_t seed = 0; seed < nf; ++seed)
    {
      if(component[seed] >= 0) continue;
      std::vector<std::size_t> stack{seed}, members;
      component[seed] = components;
      while(!stack.empty())
      {
        const std::size_t f = stack.back(); stack.pop_back();
        members.push_back(f);
        for(int k = 0; k < 3; ++k)
        {
          const std::size_t a = tris_[f][k], b = tris_[f][(k + 1) % 3];
          const auto& fs = edge_faces[{std::min(a, b), std::max(a, b)}];
          const std::size_t g = fs[0] == f ? fs[1] : fs[0];
          if(component[g] >= 0)
          {
            if(has_directed(g, a, b)) throw std::runtime_error("internal error: non-orientable primal");
            continue;
          }
          if(has_directed(g, a, b)) std::swap(tris_[g][0], tris_[g][1]);
          component[g] = components;
          stack.push_back(g);
        }
      }
      // Outward: positive signed volume of the placed primal surface.
      double volume = 0;
      for(std::size_t f : members)
      {
        const Vec3d& p0 = pos_[tris_[f][0]];
        volume += dot3(p0, cross3(pos_[tris_[f][1]], pos_[tris_[f][2]]));
      }
      if(volume < 0) for(std::size_t f : members) std::swap(tris_[f][0], tris_[f][1]);
      ++components;
    }
    // Dual faces: the triangles around each primal vertex, in rotation order.
    std::vector<std::vector<std::size_t>> around(nv);
    for(std::size_t f = 0; f < nf; ++f) for(int k = 0; k < 3; ++k) around[tris_[f][k]].push_back(f);
    dual_faces_.assign(nv, {});
    for(std::size_t v = 0; v < nv; ++v)
    {
      if(around[v].empty()) throw std::runtime_error("internal error: unused primal vertex");
      std::map<std::size_t, std::size_t> by_next;
      for(std::size_t f : around[v])
      {
        int k = 0;
        while(tris_[f][k] != v) ++k;
        by_next[tris_[f][(k + 1) % 3]] = f;
      }
      std::vector<std::size_t> cycle;
      std::size_t f = around[v].front();
      for(std::size_t guard = 0; guard <= around[v].size(); ++guard)
      {
        cycle.push_back(f);
        int k = 0;
        while(tris_[f][k] != v) ++k;
        auto it = by_next.find(tris_[f][(k + 2) % 3]);
        if(it == by_next.end()) throw std::runtime_error("internal error: open fan around a primal vertex");
        f = it->second;
        if(f == cycle.front()) break;
      }
      if(cycle.size() != around[v].size())
        throw std::runtime_error("internal error: non-manifold primal vertex");
      // (v, a, b) is followed by (v, b, c): the fan turns counter-clockwise about the outward
      // normal, as the dual face must.
      dual_faces_[v] = cycle;
    }
    dual_pos_.resize(nf);
    std::vector<bool>& snapped = snapped_;
    snapped.assign(nf, false);
    std::vector<Vec3d> ray(nf);
    for(std::size_t f = 0; f < nf; ++f) dual_pos_[f] = ray[f] = place(f);
    if(!p_.snap_to_creases) return;
    // Which piece each corner of a junction triangle sees, once per junction and primal vertex.
    corner_piece_.assign(nf, {0, 0, 0});
    std::map<std::pair<std::size_t, std::size_t>, std::size_t> seen_by;
    junctions_by_x_.resize(junctions_.size());
    std::iota(junctions_by_x_.begin(), junctions_by_x_.end(), std::size_t(0));
    std::sort(junctions_by_x_.begin(), junctions_by_x_.end(),
              [&](std::size_t a, std::size_t b) { return junctions_[a].centre[0] < junctions_[b].centre[0]; });
    max_reach_ = 0;
    for(const Junction_shape& J : junctions_) max_reach_ = std::max(max_reach_, J.reach);
    for(std::size_t f = 0; f < nf; ++f)
    {
      const Placement& pl = place_[f];
      if(pl.kind != Placement_kind::JUNCTION) continue;
      const Junction_shape& J = junctions_[pl.index];
      for(int k = 0; k < 3; ++k)
      {
        const auto key = std::make_pair(pl.index, tris_[f][k]);
        auto it = seen_by.find(key);
        if(it == seen_by.end())
        {
          std::size_t piece = 0;
          exit_distance(J, normalized(sub3(pos_[tris_[f][k]], J.centre), pl.dir), &piece);
          it = seen_by.emplace(key, piece).first;
        }
        corner_piece_[f][k] = it->second;
      }
      const Vec3d dir = crease_direction(J, tris_[f], pl.dir, corner_piece_[f]);
      if(dir == pl.dir) continue;
      dual_pos_[f] = junction_point(J, dir);
      snapped[f] = true;
    }
    if(std::find(snapped.begin(), snapped.end(), true) == snapped.end()) return;
    relax_along_creases(snapped);
    // Vertices moved onto a crease can come close together where the crease passes near a
    // corner of the junction triangulation, and leave slivers: the faces whose best
    // triangulation is thinner than the ray-placed mesh's thinnest (or than
    // `crease_min_angle`, whichever is smaller) take their vertices back off the crease.
    auto face_min_angle = [&](const std::vector<std::size_t>& cycle, const std::vector<Vec3d>& at) {
      std::vector<std::array<double, 3>> pts;
      std::vector<std::size_t> ids;
      for(std::size_t f : cycle) { pts.push_back(at[f]); ids.push_back(f); }
      double worst = 180;
      for(const auto& tr : triangulate_polygon(pts, ids, [](std::size_t, std::size_t) { return false; }))
        worst = std::min(worst, triangle_min_angle_deg({pts[tr[0]], pts[tr[1]], pts[tr[2]]}));
      return worst;
    };
    double floor = p_.crease_min_angle;
    for(const auto& cycle : dual_faces_) floor = std::min(floor, face_min_angle(cycle, ray));
    for(bool changed = true; changed;)
    {
      changed = false;
      for(const auto& cycle : dual_faces_)
      {
        bool any = false;
        for(std::size_t f : cycle) any = any || snapped[f];
        if(!any || face_min_angle(cycle, dual_pos_) >= floor) continue;
        for(std::size_t f : cycle)
          if(snapped[f]) { snapped[f] = false; dual_pos_[f] = ray[f]; }
        changed = true;
      }
    }
  }

  Topo t_;
  const Initial_mesh_parameters& p_;
  double abs_tol_ = 0;
  std::vector<std::vector<Sample>> chains_;
  std::vector<std::vector<std::size_t>> chain_origin_; // chains_ index -> index in t_'s chain
  std::vector<std::size_t> first_, last_;
  std::vector<double> shrink_first_, shrink_last_;
  std::vector<std::vector<Station>> stations_;
  std::vector<std::vector<std::vector<std::size_t>>> rings_;
  std::vector<Vec3d> pos_;
  std::vector<Tube_face_label> vlabel_;
  std::vector<std::array<std::size_t, 3>> tris_;
  std::vector<Placement> place_;
  std::vector<Tube_vertex_origin> origin_;
  std::vector<Round_cone> cones_;
  std::vector<std::size_t> cone_link_;
  std::vector<long> cone_key_;
  std::vector<std::vector<std::size_t>> link_cones_;
  std::vector<Junction_shape> junctions_;
  std::vector<Vec3d> dual_pos_;
  std::vector<std::vector<std::size_t>> dual_faces_;
  std::vector<bool> snapped_; // per dual vertex: placed on a junction crease
  std::vector<std::array<std::size_t, 3>> corner_piece_; // per junction triangle: the piece each corner sees
  std::vector<std::size_t> junctions_by_x_;               // junction indices by centre x (crease checks)
  double max_reach_ = 0;
};

} // namespace internal
} // namespace CGAL_tubes

#endif // CGAL_TUBES_INTERNAL_SIMPLEX_MESH_BUILDER_H
