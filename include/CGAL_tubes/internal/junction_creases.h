// Copyright (c) 2026 CGAL_tubes developers.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_TUBES_INTERNAL_JUNCTION_CREASES_H
#define CGAL_TUBES_INTERNAL_JUNCTION_CREASES_H

/*
  Junction vertices onto the concave creases of the junction (paper 3.2 "Connection of branches":
  where two tubes, or a tube and the node sphere, meet). Which piece a ray from the node centre
  leaves last decides which part of the surface a direction sees. A triangle whose corners see
  two different pieces straddles a crease, and its ray-placed vertex would sit on one side with
  its faces bridging the crease. Its vertex belongs on the crease, between the two points where
  the crease crosses the triangle's edges, so that neighbouring vertices along the crease keep the
  spacing of the triangles (a vertex moved towards one corner would meet its neighbour's there).
  The snapped vertices are then spread evenly along each crease, and the faces the snapping made
  too thin take their vertices back to the ray placement.
*/

#include <CGAL_tubes/Initial_mesh_parameters.h>
#include <CGAL_tubes/internal/cross_sections.h>
#include <CGAL_tubes/internal/junction_shape.h>
#include <CGAL_tubes/internal/polygon_triangulation.h>
#include <CGAL_tubes/internal/primal_triangulation.h>
#include <CGAL_tubes/internal/round_cone.h>
#include <CGAL_tubes/internal/vec3d.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <map>
#include <unordered_map>
#include <utility>
#include <vector>

namespace CGAL_tubes {
namespace internal {

class Junction_crease_snapping
{
public:
  /// `p` must outlive this object; `dual_faces` are the fans of `p` (dual_construction.h).
  Junction_crease_snapping(const Primal_triangulation& p, const std::vector<std::vector<std::size_t>>& dual_faces,
                           const Initial_mesh_parameters& parameters)
    : p_(p), dual_faces_(dual_faces), param_(parameters)
  {}

  /*!
    Moves the junction vertices of `dual_pos` (placed by rays: `ray`) whose triangle straddles a
    crease onto it, spreads them along their creases and rolls back those that leave slivers.
    Returns, per simplex vertex, whether it stays on a crease.
  */
  std::vector<bool> run(const std::vector<Vec3d>& ray, std::vector<Vec3d>& dual_pos)
  {
    std::vector<bool> snapped(p_.tris.size(), false);
    index_junctions_by_cell();
    classify_corners();
    snap_straddling_triangles(dual_pos, snapped);
    if(std::find(snapped.begin(), snapped.end(), true) == snapped.end()) return snapped;
    relax_along_creases(snapped, dual_pos);
    roll_back_slivers(ray, snapped, dual_pos);
    return snapped;
  }

private:
  const Junction_shape& junction_of(std::size_t f) const { return p_.junctions[p_.place[f].index]; }
  Vec3d junction_point_at(const Junction_shape& J, const Vec3d& dir) const
  {
    return junction_point(J, dir, param_.outward_offset);
  }

  /*
    The junctions by the cells of a uniform grid their reach (a box about the centre) touches: the
    crease checks against neighbouring junctions look only at those of the point's cell. Was a
    slab of junctions sorted by x, as wide as the largest reach (the root's): on a tree of 10^4
    branches a good part of all junctions per query (issue 15). The cell is twice the median
    reach; a junction that would touch more than `max_cells` cells (a soma among thin branches)
    is looked at for every point instead. Either way every junction whose reach holds the point
    is examined, and the check is whether any does: the same answer as before.
  */
  static constexpr double max_cells = 4096;
  using Cell = std::array<long long, 3>;
  struct Cell_hash
  {
    std::size_t operator()(const Cell& c) const
    {
      return std::size_t(c[0] * 73856093LL) ^ std::size_t(c[1] * 19349663LL) ^ std::size_t(c[2] * 83492791LL);
    }
  };
  Cell cell_of(const Vec3d& q) const
  {
    return {(long long)std::floor(q[0] / cell_), (long long)std::floor(q[1] / cell_), (long long)std::floor(q[2] / cell_)};
  }
  void index_junctions_by_cell()
  {
    std::vector<double> reach;
    for(const Junction_shape& J : p_.junctions) reach.push_back(J.reach);
    if(reach.empty()) return;
    std::nth_element(reach.begin(), reach.begin() + std::ptrdiff_t(reach.size() / 2), reach.end());
    cell_ = 2 * reach[reach.size() / 2];
    if(!(cell_ > 0) || !std::isfinite(cell_)) cell_ = 1;
    for(std::size_t j = 0; j < p_.junctions.size(); ++j)
    {
      const Junction_shape& J = p_.junctions[j];
      Vec3d lo, hi;
      for(int i = 0; i < 3; ++i) { lo[i] = J.centre[i] - J.reach; hi[i] = J.centre[i] + J.reach; }
      double cells = 1;
      for(int i = 0; i < 3; ++i) cells *= std::floor(hi[i] / cell_) - std::floor(lo[i] / cell_) + 1;
      if(!(cells <= max_cells)) { everywhere_.push_back(j); continue; }
      const Cell a = cell_of(lo), b = cell_of(hi);
      for(long long x = a[0]; x <= b[0]; ++x)
        for(long long y = a[1]; y <= b[1]; ++y)
          for(long long z = a[2]; z <= b[2]; ++z) junctions_in_cell_[{x, y, z}].push_back(j);
    }
  }

  // Which piece each corner of a junction triangle sees, once per junction and primal vertex.
  void classify_corners()
  {
    corner_piece_.assign(p_.tris.size(), {0, 0, 0});
    std::map<std::pair<std::size_t, std::size_t>, std::size_t> seen_by;
    for(std::size_t f = 0; f < p_.tris.size(); ++f)
    {
      const Placement& pl = p_.place[f];
      if(pl.kind != Placement_kind::JUNCTION) continue;
      const Junction_shape& J = p_.junctions[pl.index];
      for(int k = 0; k < 3; ++k)
      {
        const auto key = std::make_pair(pl.index, p_.tris[f][k]);
        auto it = seen_by.find(key);
        if(it == seen_by.end())
        {
          std::size_t piece = 0;
          exit_distance(J, normalized(sub3(p_.pos[p_.tris[f][k]], J.centre), pl.dir), &piece);
          it = seen_by.emplace(key, piece).first;
        }
        corner_piece_[f][k] = it->second;
      }
    }
  }

  void snap_straddling_triangles(std::vector<Vec3d>& dual_pos, std::vector<bool>& snapped) const
  {
    for(std::size_t f = 0; f < p_.tris.size(); ++f)
    {
      const Placement& pl = p_.place[f];
      if(pl.kind != Placement_kind::JUNCTION) continue;
      const Junction_shape& J = p_.junctions[pl.index];
      const Vec3d dir = crease_direction(J, p_.tris[f], pl.dir, corner_piece_[f]);
      if(dir == pl.dir) continue;
      dual_pos[f] = junction_point_at(J, dir);
      snapped[f] = true;
    }
  }

  /*
    The direction of the crease point of triangle `t` (corners seeing pieces `piece`), or
    `centre_dir` when it has none: left where it was when three pieces meet in the triangle, or
    where another piece or a neighbouring junction covers the crease.
  */
  Vec3d crease_direction(const Junction_shape& J, const std::array<std::size_t, 3>& t, const Vec3d& centre_dir,
                         const std::array<std::size_t, 3>& piece) const
  {
    Vec3d d[3];
    for(int k = 0; k < 3; ++k) d[k] = normalized(sub3(p_.pos[t[k]], J.centre), centre_dir);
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
    if(param_.surface_reference && param_.surface_reference(q) < -0.05) return centre_dir;
    if(covered_by_other_junction(J, q)) return centre_dir;
    return on;
  }

  // Whether a junction other than `J` holds `q` more than 2 % of J's radius deep. Only junctions
  // whose reach may hold q (by the grid: `index_junctions_by_cell`) are examined.
  bool covered_by_other_junction(const Junction_shape& J, const Vec3d& q) const
  {
    auto covers = [&](std::size_t j) {
      const Junction_shape& o = p_.junctions[j];
      if(&o == &J || norm3(sub3(q, o.centre)) > o.reach) return false;
      for(const Round_cone& c : o.cones)
        if(c.signed_distance(q) < -0.02 * J.radius) return true;
      return false;
    };
    // A point off the finite grid lies in no junction (its distances are not finite).
    if(!(std::isfinite(q[0]) && std::isfinite(q[1]) && std::isfinite(q[2]))) return false;
    for(std::size_t j : everywhere_) if(covers(j)) return true;
    const auto it = junctions_in_cell_.find(cell_of(q));
    if(it != junctions_in_cell_.end())
      for(std::size_t j : it->second) if(covers(j)) return true;
    return false;
  }

  // The crease between pieces pa and pb on the arc from a (which sees pa) to b (which sees pb).
  static Vec3d crease_crossing(const Junction_shape& J, Vec3d a, Vec3d b, std::size_t pa, std::size_t pb)
  {
    for(int i = 0; i < 32 && norm3(sub3(a, b)) > 1e-9; ++i)
    {
      const Vec3d m = normalized(add3(a, b), a);
      (group_exit(J, m, pa) >= group_exit(J, m, pb) ? a : b) = m;
    }
    return a;
  }

  // A snapped vertex on its crease: its direction, a corner direction on each side and the two
  // pieces there, and its neighbours on the same crease.
  struct Crease_node
  {
    std::size_t f;
    Vec3d dir, side[2];
    std::size_t piece[2];
    std::vector<std::size_t> nb;
  };

  std::vector<Crease_node> crease_nodes(const std::vector<bool>& snapped, const std::vector<Vec3d>& dual_pos) const
  {
    std::vector<Crease_node> nodes;
    for(std::size_t f = 0; f < p_.tris.size(); ++f)
    {
      if(!snapped[f]) continue;
      const Junction_shape& J = junction_of(f);
      Crease_node n;
      n.f = f;
      n.dir = normalized(sub3(dual_pos[f], J.centre), p_.place[f].dir);
      int sides = 0;
      for(int k = 0; k < 3 && sides < 2; ++k)
      {
        const Vec3d d = normalized(sub3(p_.pos[p_.tris[f][k]], J.centre), n.dir);
        const std::size_t pk = corner_piece_[f][k];
        if(sides == 1 && pk == n.piece[0]) continue;
        n.side[sides] = d;
        n.piece[sides++] = pk;
      }
      if(sides < 2) continue;
      nodes.push_back(n);
    }
    return nodes;
  }

  // Two crease nodes whose triangles share an edge, on the same crease of the same junction,
  // are neighbours.
  void link_crease_neighbours(std::vector<Crease_node>& nodes) const
  {
    std::map<std::size_t, std::size_t> node_of;
    for(std::size_t i = 0; i < nodes.size(); ++i) node_of[nodes[i].f] = i;
    std::map<std::pair<std::size_t, std::size_t>, std::vector<std::size_t>> by_edge;
    for(const Crease_node& n : nodes)
      for(int k = 0; k < 3; ++k)
      {
        const std::size_t a = p_.tris[n.f][k], b = p_.tris[n.f][(k + 1) % 3];
        by_edge[{std::min(a, b), std::max(a, b)}].push_back(node_of[n.f]);
      }
    auto same_crease = [&](const Crease_node& a, const Crease_node& b) {
      return p_.place[a.f].index == p_.place[b.f].index &&
             std::min(a.piece[0], a.piece[1]) == std::min(b.piece[0], b.piece[1]) &&
             std::max(a.piece[0], a.piece[1]) == std::max(b.piece[0], b.piece[1]);
    };
    for(const auto& e : by_edge)
      if(e.second.size() == 2 && same_crease(nodes[e.second[0]], nodes[e.second[1]]))
      {
        nodes[e.second[0]].nb.push_back(e.second[1]);
        nodes[e.second[1]].nb.push_back(e.second[0]);
      }
  }

  /*
    Where the crease passes near a corner of the junction triangulation, the triangles around
    that corner all meet it at about one point, and their vertices would leave slivers. Each
    vertex on a crease with a neighbour on the same crease at both sides moves halfway towards
    their midpoint and back onto the crease, a few times: vertices spread evenly along each crease
    and keep their order (a one-dimensional smoothing).
  */
  void relax_along_creases(const std::vector<bool>& snapped, std::vector<Vec3d>& dual_pos) const
  {
    std::vector<Crease_node> nodes = crease_nodes(snapped, dual_pos);
    link_crease_neighbours(nodes);
    for(int iteration = 0; iteration < param_.crease_relaxation; ++iteration)
    {
      std::vector<Vec3d> next(nodes.size());
      for(std::size_t i = 0; i < nodes.size(); ++i)
      {
        const Crease_node& n = nodes[i];
        next[i] = n.dir;
        if(n.nb.size() != 2) continue;
        const Junction_shape& J = junction_of(n.f);
        const Vec3d mid = mul3(add3(nodes[n.nb[0]].dir, nodes[n.nb[1]].dir), 0.5);
        const Vec3d m = normalized(add3(mul3(n.dir, 0.5), mul3(mid, 0.5)), n.dir);
        const std::size_t pa = n.piece[0], pb = n.piece[1];
        next[i] = group_exit(J, m, pa) >= group_exit(J, m, pb) ? crease_crossing(J, m, n.side[1], pa, pb)
                                                              : crease_crossing(J, n.side[0], m, pa, pb);
      }
      for(std::size_t i = 0; i < nodes.size(); ++i) nodes[i].dir = next[i];
    }
    for(const Crease_node& n : nodes) dual_pos[n.f] = junction_point_at(junction_of(n.f), n.dir);
  }

  // The smallest angle of the best triangulation of the dual face `cycle` with vertices at `at`.
  static double face_min_angle(const std::vector<std::size_t>& cycle, const std::vector<Vec3d>& at)
  {
    std::vector<std::array<double, 3>> pts;
    std::vector<std::size_t> ids;
    for(std::size_t f : cycle) { pts.push_back(at[f]); ids.push_back(f); }
    double worst = 180;
    for(const auto& tr : triangulate_polygon(pts, ids, [](std::size_t, std::size_t) { return false; }))
      worst = std::min(worst, triangle_min_angle_deg({pts[tr[0]], pts[tr[1]], pts[tr[2]]}));
    return worst;
  }

  /*
    Vertices moved onto a crease can come close together where the crease passes near a corner of
    the junction triangulation, and leave slivers: the faces whose best triangulation is thinner
    than the ray-placed mesh's thinnest (or than `crease_min_angle`, whichever is smaller) take
    their vertices back off the crease, until no such face is left.
  */
  void roll_back_slivers(const std::vector<Vec3d>& ray, std::vector<bool>& snapped, std::vector<Vec3d>& dual_pos) const
  {
    // The floor, over every face of the ray-placed mesh, is needed only for a face thinner than
    // `crease_min_angle` (the floor is at most that): found then, once (issue 15: triangulating
    // every face of the mesh was most of the snapping's cost where no face is that thin).
    double floor = param_.crease_min_angle;
    bool has_floor = false;
    auto below_floor = [&](double angle) {
      if(angle >= param_.crease_min_angle) return false;
      if(!has_floor)
      {
        for(const auto& cycle : dual_faces_) floor = std::min(floor, face_min_angle(cycle, ray));
        has_floor = true;
      }
      return !(angle >= floor);
    };
    for(bool changed = true; changed;)
    {
      changed = false;
      for(const auto& cycle : dual_faces_)
      {
        bool any = false;
        for(std::size_t f : cycle) any = any || snapped[f];
        if(!any || !below_floor(face_min_angle(cycle, dual_pos))) continue;
        for(std::size_t f : cycle)
          if(snapped[f]) { snapped[f] = false; dual_pos[f] = ray[f]; }
        changed = true;
      }
    }
  }

  const Primal_triangulation& p_;
  const std::vector<std::vector<std::size_t>>& dual_faces_;
  const Initial_mesh_parameters& param_;
  std::vector<std::array<std::size_t, 3>> corner_piece_; // per junction triangle: the piece each corner sees
  double cell_ = 1;                                       // the grid's cell size
  std::unordered_map<Cell, std::vector<std::size_t>, Cell_hash> junctions_in_cell_;
  std::vector<std::size_t> everywhere_;                   // junctions looked at for every point
};

} // namespace internal
} // namespace CGAL_tubes

#endif // CGAL_TUBES_INTERNAL_JUNCTION_CREASES_H
