// Copyright (c) 2026 CGAL_tubes developers.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_TUBES_TRIANGULATE_TUBE_MESH_H
#define CGAL_TUBES_TRIANGULATE_TUBE_MESH_H

// Triangulation of a simplex mesh without new vertices (DESIGN section 6): k - 2 triangles per
// k-gon, hence 2V - 4 triangles for a genus-0 simplex mesh (the paper's DS2 count, 48394 = 2 * 24199 - 4).

#include <CGAL/boost/graph/Euler_operations.h>
#include <CGAL/boost/graph/helpers.h>
#include <CGAL/boost/graph/iterator.h>
#include <CGAL/boost/graph/named_params_helper.h>
#include <CGAL/Named_function_parameters.h>
#include <CGAL/number_utils.h>

#include <boost/graph/graph_traits.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <utility>
#include <vector>

namespace CGAL_tubes {
namespace internal {

/*
  The smallest angle of the triangle (p0, p1, p2), in degrees (0 for a degenerate one). The one
  formula of the package for the reported minimum angle: validation, the pipeline's report and the
  refinement's angle guard all use it, so their figures agree exactly.
*/
inline double triangle_min_angle_deg(const std::array<std::array<double, 3>, 3>& p)
{
  double best = 180;
  for(int i = 0; i < 3; ++i)
  {
    const auto& a = p[i]; const auto& b = p[(i + 1) % 3]; const auto& c = p[(i + 2) % 3];
    const double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]}, v[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
    const double cr[3] = {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
    const double sn = std::sqrt(cr[0] * cr[0] + cr[1] * cr[1] + cr[2] * cr[2]);
    const double d = u[0] * v[0] + u[1] * v[1] + u[2] * v[2];
    best = std::min(best, (sn == 0 && d == 0) ? 0. : std::atan2(sn, d) * 180. / 3.14159265358979323846);
  }
  return best;
}

/*
  Quality of a candidate triangle (i, j, k) of a polygon with unit Newell normal N:
    - a triangle whose new edge already exists in the mesh elsewhere, or with a repeated vertex,
      cannot be added to a halfedge mesh: -3;
    - a degenerate triangle (zero area): -2;
    - a flipped triangle (normal opposite to N): -1 + small multiple of its min angle;
    - otherwise its smallest angle in radians, in (0, pi/3].
  The triangulation maximises the smallest quality (then the sum), so a valid, non-flipped
  triangulation with the fattest worst triangle is chosen whenever one exists.
*/
inline double triangle_quality(const std::array<double, 3>& p, const std::array<double, 3>& q,
                               const std::array<double, 3>& r, const std::array<double, 3>& N)
{
  auto sub = [](const std::array<double, 3>& a, const std::array<double, 3>& b) {
    return std::array<double, 3>{a[0] - b[0], a[1] - b[1], a[2] - b[2]};
  };
  auto dot = [](const std::array<double, 3>& a, const std::array<double, 3>& b) {
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
  };
  const auto u = sub(q, p), v = sub(r, p), w = sub(r, q);
  const std::array<double, 3> n{u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
  const double a2 = dot(n, n);
  const double lu = dot(u, u), lv = dot(v, v), lw = dot(w, w);
  if(!(a2 > 0) || !(lu > 0) || !(lv > 0) || !(lw > 0)) return -2;
  // Smallest angle is opposite the shortest edge: sin = 2 area / (product of the two other edges).
  const double area2 = std::sqrt(a2);
  double min_angle;
  if(lw <= lu && lw <= lv) min_angle = std::asin(std::min(1., area2 / std::sqrt(lu * lv)));
  else if(lu <= lv) min_angle = std::asin(std::min(1., area2 / std::sqrt(lv * lw)));
  else min_angle = std::asin(std::min(1., area2 / std::sqrt(lu * lw)));
  if(dot(n, N) <= 0) return -1 + 0.01 * min_angle;
  return min_angle;
}

/*
  Optimal triangulation of a polygon (indices 0..k-1, in face order) by dynamic programming over
  its O(k^2) sub-polygons: O(k^3), immaterial for the hexagons of a simplex mesh and still fast for
  the large cap polygons. `forbidden(i, j)` says the diagonal (i, j) is an existing mesh edge.
  Returns k - 2 triangles of local indices, each in the polygon's orientation.
*/
template <typename Forbidden>
std::vector<std::array<std::size_t, 3>>
triangulate_polygon(const std::vector<std::array<double, 3>>& pts, const std::vector<std::size_t>& ids,
                    const Forbidden& forbidden)
{
  const std::size_t k = pts.size();
  std::vector<std::array<std::size_t, 3>> out;
  if(k < 3) return out;
  if(k == 3) { out.push_back({0, 1, 2}); return out; }

  // Newell normal: robust for non-planar and non-convex polygons.
  std::array<double, 3> N{0, 0, 0};
  for(std::size_t i = 0; i < k; ++i)
  {
    const auto& a = pts[i];
    const auto& b = pts[(i + 1) % k];
    N[0] += (a[1] - b[1]) * (a[2] + b[2]);
    N[1] += (a[2] - b[2]) * (a[0] + b[0]);
    N[2] += (a[0] - b[0]) * (a[1] + b[1]);
  }
  const double nl = std::sqrt(N[0] * N[0] + N[1] * N[1] + N[2] * N[2]);
  if(nl > 0) for(double& x : N) x /= nl;

  auto is_side = [k](std::size_t i, std::size_t j) { return j == i + 1 || (i == 0 && j == k - 1); };
  auto quality = [&](std::size_t i, std::size_t m, std::size_t j) {
    if(ids[i] == ids[m] || ids[m] == ids[j] || ids[i] == ids[j]) return -3.;
    if((!is_side(i, m) && forbidden(i, m)) || (!is_side(m, j) && forbidden(m, j)) ||
       (!is_side(i, j) && forbidden(i, j)))
      return -3.;
    return triangle_quality(pts[i], pts[m], pts[j], N);
  };

  // best[i][j]: (min quality, sum of qualities) of the best triangulation of sub-polygon i..j.
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<std::pair<double, double>> best(k * k, {inf, 0.});
  std::vector<std::size_t> split(k * k, 0);
  auto at = [k](std::size_t i, std::size_t j) { return i * k + j; };
  for(std::size_t len = 2; len < k; ++len)
    for(std::size_t i = 0; i + len < k; ++i)
    {
      const std::size_t j = i + len;
      std::pair<double, double> b{-inf, -inf};
      std::size_t bm = i + 1;
      for(std::size_t m = i + 1; m < j; ++m)
      {
        const double q = quality(i, m, j);
        const auto& l = best[at(i, m)];
        const auto& r = best[at(m, j)];
        const std::pair<double, double> c{std::min({q, l.first, r.first}), q + l.second + r.second};
        // Lexicographic with a tolerance on the first key, so near-ties are decided by the sum.
        if(c.first > b.first + 1e-12 || (c.first >= b.first - 1e-12 && c.second > b.second))
        { b = c; bm = m; }
      }
      best[at(i, j)] = b;
      split[at(i, j)] = bm;
    }
  std::vector<std::pair<std::size_t, std::size_t>> todo{{0, k - 1}};
  while(!todo.empty())
  {
    const auto [i, j] = todo.back();
    todo.pop_back();
    if(j < i + 2) continue;
    const std::size_t m = split[at(i, j)];
    out.push_back({i, m, j});
    todo.emplace_back(i, m);
    todo.emplace_back(m, j);
  }
  return out;
}

} // namespace internal

/*!
  \brief Triangulates every face of a polygon mesh without new vertices (DESIGN section 6).

  Vertex `i` of `out` is vertex `i` of `in` in `vertices(in)` order (vertices are added to `out`
  in that order, which Surface_mesh and Polyhedron_3 keep; `out` should be empty). A k-gon gives
  k - 2 triangles, so a closed genus-0 simplex mesh of V vertices gives 2V - 4 triangles.

  Choice of the diagonals: per face, a dynamic program over all triangulations of the polygon
  (O(k^3)) maximises the smallest triangle quality, where quality is the smallest angle for a
  triangle whose normal agrees with the face's Newell normal and negative for flipped, degenerate
  or impossible triangles (a diagonal that is already an edge of the mesh, which a halfedge mesh
  cannot hold twice). Why not a fixed fan or zigzag: simplex-mesh faces are not always convex or
  planar (refinement moves vertices, a straight vertex makes a fan ear degenerate), and the best of
  all triangulations is cheap for polygons this small. Why not
  `CGAL::Polygon_mesh_processing::triangulate_faces`: it works in place (vertex order and face
  provenance would have to be recovered) and may fall back to hole filling on non-planar faces.

  \tparam PolygonMesh a model of `FaceListGraph`
  \tparam TriangleMesh a model of `MutableFaceGraph` with an internal vertex point map whose value
          type is constructible from the input's points
  \param triangle_to_polygon if not null, receives for each face of `out` (in creation order, which
         is `faces(out)` order for a fresh Surface_mesh or Polyhedron_3) the index of its polygon in
         `faces(in)` order, so face labels can be carried over
  \param np optional `vertex_point_map` of `in`
  \return true if every triangle was added; false if some could not be (only for an input that is
          not a valid polygon mesh, e.g. a face with a repeated vertex); `out` then holds the others.
*/
template <typename PolygonMesh, typename TriangleMesh,
          typename NamedParameters = CGAL::parameters::Default_named_parameters>
bool triangulate_tube_mesh(const PolygonMesh& in, TriangleMesh& out,
                           std::vector<std::size_t>* triangle_to_polygon = nullptr,
                           const NamedParameters& np = CGAL::parameters::default_values())
{
  using CGAL::parameters::choose_parameter;
  using CGAL::parameters::get_parameter;
  using in_vertex = typename boost::graph_traits<PolygonMesh>::vertex_descriptor;
  using out_vertex = typename boost::graph_traits<TriangleMesh>::vertex_descriptor;
  using out_face = typename boost::graph_traits<TriangleMesh>::face_descriptor;

  auto vpm = choose_parameter(get_parameter(np, CGAL::internal_np::vertex_point),
                              get_const_property_map(CGAL::vertex_point, in));
  auto out_vpm = get(CGAL::vertex_point, out);
  using Out_point = typename boost::property_traits<decltype(out_vpm)>::value_type;

  // Vertex correspondence in a dynamic map (no index map is assumed on the input).
  auto to_out = get(CGAL::dynamic_vertex_property_t<out_vertex>(), in);
  for(in_vertex v : vertices(in))
  {
    const out_vertex w = add_vertex(out);
    const auto& p = get(vpm, v);
    put(out_vpm, w, Out_point(p.x(), p.y(), p.z()));
    put(to_out, v, w);
  }
  if(triangle_to_polygon) triangle_to_polygon->clear();

  bool complete = true;
  std::size_t polygon = 0;
  std::vector<std::array<double, 3>> pts;
  std::vector<in_vertex> verts;
  std::vector<std::size_t> ids;
  for(auto f : faces(in))
  {
    pts.clear(); verts.clear(); ids.clear();
    for(auto h : CGAL::halfedges_around_face(halfedge(f, in), in))
    {
      const in_vertex v = target(h, in);
      const auto& p = get(vpm, v);
      verts.push_back(v);
      pts.push_back({CGAL::to_double(p.x()), CGAL::to_double(p.y()), CGAL::to_double(p.z())});
    }
    // Local ids detect repeated vertices within the face.
    for(std::size_t i = 0; i < verts.size(); ++i)
    {
      std::size_t id = i;
      for(std::size_t j = 0; j < i; ++j) if(verts[j] == verts[i]) { id = ids[j]; break; }
      ids.push_back(id);
    }
    const auto tris = internal::triangulate_polygon(pts, ids, [&](std::size_t i, std::size_t j) {
      // An edge of the input, or a diagonal an earlier face already created in `out`.
      return halfedge(verts[i], verts[j], in).second ||
             halfedge(get(to_out, verts[i]), get(to_out, verts[j]), out).second;
    });
    if(tris.size() + 2 != verts.size()) complete = false;
    for(const auto& t : tris)
    {
      const std::array<out_vertex, 3> tv{get(to_out, verts[t[0]]), get(to_out, verts[t[1]]),
                                         get(to_out, verts[t[2]])};
      const out_face nf = CGAL::Euler::add_face(tv, out);
      if(nf == boost::graph_traits<TriangleMesh>::null_face()) { complete = false; continue; }
      if(triangle_to_polygon) triangle_to_polygon->push_back(polygon);
    }
    ++polygon;
  }
  return complete;
}

} // namespace CGAL_tubes

#endif // CGAL_TUBES_TRIANGULATE_TUBE_MESH_H
