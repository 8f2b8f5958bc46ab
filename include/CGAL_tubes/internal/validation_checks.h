// Copyright (c) 2026 CGAL_tubes developers.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_TUBES_INTERNAL_VALIDATION_CHECKS_H
#define CGAL_TUBES_INTERNAL_VALIDATION_CHECKS_H

// The checks of `validate_tube_mesh()` (DESIGN section 6), one function each, and
// `run_validation_checks()`, which runs them in report order and fills the report. The
// combinatorial checks work on the polygon mesh, the geometric ones (degeneracy, minimum angle,
// self-intersection, orientation) on its output triangulation.

#include <CGAL_tubes/Tube_mesh_validation.h>
#include <CGAL_tubes/internal/output_triangulation.h>
#include <CGAL_tubes/internal/point_conversion.h>
#include <CGAL_tubes/internal/polygon_triangulation.h>
#include <CGAL_tubes/internal/self_intersection.h>
#include <CGAL_tubes/internal/vec3d.h>

#include <CGAL/AABB_face_graph_triangle_primitive.h>
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/Dynamic_property_map.h>
#include <CGAL/Kernel_traits.h>
#include <CGAL/Polygon_mesh_processing/connected_components.h>
#include <CGAL/Polygon_mesh_processing/manifoldness.h>
#include <CGAL/Polygon_mesh_processing/orientation.h>
#include <CGAL/Polygon_mesh_processing/shape_predicates.h>
#include <CGAL/Side_of_triangle_mesh.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/boost/graph/Euler_operations.h>
#include <CGAL/boost/graph/helpers.h>
#include <CGAL/boost/graph/iterator.h>
#include <CGAL/number_utils.h>

#include <boost/graph/graph_traits.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <iterator>
#include <limits>
#include <string>
#include <utility>
#include <vector>

namespace CGAL_tubes {
namespace internal {

// The pointer integrity part of CGAL::is_valid_halfedge_graph, without the count of halfedges
// around each vertex (which fails at a non-manifold vertex).
template <typename PolygonMesh>
bool halfedge_pointers_are_sound(const PolygonMesh& pm)
{
  using GT = boost::graph_traits<PolygonMesh>;
  for(auto h : halfedges(pm))
  {
    const auto n = next(h, pm), o = opposite(h, pm);
    if(n == GT::null_halfedge() || o == GT::null_halfedge() || o == h || opposite(o, pm) != h) return false;
    if(prev(n, pm) != h || target(h, pm) == GT::null_vertex()) return false;
    if(target(h, pm) != source(n, pm)) return false;
  }
  for(auto f : faces(pm))
  {
    const auto h = halfedge(f, pm);
    if(h == GT::null_halfedge() || face(h, pm) != f) return false;
    std::size_t k = 0;
    for(auto g : CGAL::halfedges_around_face(h, pm))
    {
      if(face(g, pm) != f || ++k > std::size_t(num_halfedges(pm))) return false;
    }
  }
  for(auto v : vertices(pm))
  {
    const auto h = halfedge(v, pm);
    if(h != GT::null_halfedge() && target(h, pm) != v) return false;
  }
  return true;
}

/// The number of elements of a range (num_faces() of a Surface_mesh includes removed elements).
template <typename Range>
std::size_t range_size(const Range& range)
{
  return std::size_t(std::distance(range.begin(), range.end()));
}

/// Indices of vertices and faces in iteration order: the ids of the report refer to them.
template <typename PolygonMesh>
struct Validation_ids
{
  using face_descriptor = typename boost::graph_traits<PolygonMesh>::face_descriptor;
  using Vertex_ids = decltype(get(CGAL::dynamic_vertex_property_t<std::size_t>(), std::declval<const PolygonMesh&>()));
  using Face_ids = decltype(get(CGAL::dynamic_face_property_t<std::size_t>(), std::declval<const PolygonMesh&>()));

  Vertex_ids vid;
  Face_ids fid;
  std::vector<face_descriptor> face_of; // by face id

  explicit Validation_ids(const PolygonMesh& pm)
    : vid(get(CGAL::dynamic_vertex_property_t<std::size_t>(), pm)),
      fid(get(CGAL::dynamic_face_property_t<std::size_t>(), pm))
  {
    std::size_t i = 0;
    for(auto v : vertices(pm)) put(vid, v, i++);
    for(face_descriptor f : faces(pm)) { put(fid, f, face_of.size()); face_of.push_back(f); }
  }
};

/// The connected components of the faces, as numbered by `PMP::connected_components`.
template <typename PolygonMesh>
struct Face_components
{
  using Labels = decltype(get(CGAL::dynamic_face_property_t<std::size_t>(), std::declval<const PolygonMesh&>()));
  Labels of;
  std::size_t count = 0;
};

/// The counts of the report (figures, not checks).
template <typename PolygonMesh>
void count_elements(const PolygonMesh& pm, Tube_mesh_validation& r)
{
  r.number_of_vertices = range_size(vertices(pm));
  r.number_of_edges = range_size(edges(pm));
  r.number_of_faces = range_size(faces(pm));
}

/*
  `CGAL::is_valid_polygon_mesh`. Returns whether the other checks may run: CGAL also calls a mesh
  with a pinched (non-manifold) vertex invalid, because the vertex's umbrella does not reach all
  its halfedges. When the pointers themselves are sound, the other checks are still safe and say
  where the problem is; otherwise nothing else is evaluated (and every other check says so).
*/
template <typename PolygonMesh>
bool check_halfedge_structure(const PolygonMesh& pm, Tube_mesh_validation& r)
{
  r.valid_polygon_mesh.evaluated = true;
  r.valid_polygon_mesh.passed = CGAL::is_valid_polygon_mesh(pm);
  if(r.valid_polygon_mesh.passed) return true;
  if(!halfedge_pointers_are_sound(pm))
  {
    const std::string why = "not evaluated: invalid halfedge structure";
    for(Tube_mesh_validation::Check* c : std::vector<Tube_mesh_validation::Check*>{
          &r.closed, &r.manifold, &r.vertex_degree, &r.connected_components, &r.euler, &r.self_intersection,
          &r.orientation, &r.degenerate_faces})
      c->note = why;
    return false;
  }
  r.valid_polygon_mesh.note = "halfedge pointers are consistent, but some vertex's halfedge cycle "
                              "misses some of its halfedges (a non-manifold vertex)";
  return true;
}

/// Closed: border halfedges and the cycles they form. Returns one halfedge per border cycle.
template <typename PolygonMesh>
std::vector<typename boost::graph_traits<PolygonMesh>::halfedge_descriptor>
check_closed(const PolygonMesh& pm, Tube_mesh_validation::Closed_check& check)
{
  using halfedge_descriptor = typename boost::graph_traits<PolygonMesh>::halfedge_descriptor;
  auto border_seen = get(CGAL::dynamic_halfedge_property_t<bool>(), pm);
  for(halfedge_descriptor h : halfedges(pm)) put(border_seen, h, false);
  std::vector<halfedge_descriptor> border_cycle_starts;
  for(halfedge_descriptor h : halfedges(pm))
  {
    if(!is_border(h, pm)) continue;
    ++check.border_halfedges;
    if(get(border_seen, h)) continue;
    border_cycle_starts.push_back(h);
    halfedge_descriptor g = h;
    do { put(border_seen, g, true); g = next(g, pm); } while(g != h);
  }
  check.border_cycles = border_cycle_starts.size();
  check.evaluated = true;
  check.passed = CGAL::is_closed(pm) && check.border_halfedges == 0;
  return border_cycle_starts;
}

/// Manifold vertices: PMP returns one halfedge per umbrella of each non-manifold vertex.
template <typename PolygonMesh, typename Vertex_ids>
void check_manifold_vertices(const PolygonMesh& pm, const Vertex_ids& vid, Tube_mesh_validation::Manifold_check& check)
{
  using halfedge_descriptor = typename boost::graph_traits<PolygonMesh>::halfedge_descriptor;
  std::vector<halfedge_descriptor> nm;
  CGAL::Polygon_mesh_processing::non_manifold_vertices(pm, std::back_inserter(nm));
  std::vector<std::size_t> ids;
  for(halfedge_descriptor h : nm) ids.push_back(get(vid, target(h, pm)));
  std::sort(ids.begin(), ids.end());
  ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
  check.non_manifold_vertices = ids.size();
  if(ids.size() > Tube_mesh_validation::max_listed) ids.resize(Tube_mesh_validation::max_listed);
  check.vertex_ids = ids;
  check.evaluated = true;
  check.passed = check.non_manifold_vertices == 0;
}

/*
  The degree of every vertex, by vertex id. Counted over all halfedges rather than around the
  vertex, so that a non-manifold vertex gets its full degree.
*/
template <typename PolygonMesh, typename Vertex_ids>
std::vector<std::size_t> vertex_degrees(const PolygonMesh& pm, const Vertex_ids& vid, std::size_t number_of_vertices)
{
  std::vector<std::size_t> degree(number_of_vertices, 0);
  for(auto h : halfedges(pm)) ++degree[get(vid, target(h, pm))];
  return degree;
}

/// Degree 3 everywhere (a simplex mesh, paper 3.2).
template <typename PolygonMesh, typename Vertex_ids>
void check_vertex_degree(const PolygonMesh& pm, const Vertex_ids& vid, const std::vector<std::size_t>& degree,
                         Tube_mesh_validation::Degree_check& check)
{
  for(auto v : vertices(pm))
  {
    const std::size_t d = degree[get(vid, v)];
    if(d == 3) continue;
    if(check.vertex_ids.size() < Tube_mesh_validation::max_listed)
    {
      check.vertex_ids.push_back(get(vid, v));
      check.degrees.push_back(d);
    }
    ++check.wrong_degree_vertices;
  }
  check.evaluated = true;
  check.passed = check.wrong_degree_vertices == 0;
}

/*
  One closed surface per tree of the centerline: `PMP::connected_components` finds as many as
  expected (set in `check.expected`), and no vertex is isolated (of degree 0, in no component).
*/
template <typename PolygonMesh, typename Face_ids>
Face_components<PolygonMesh> check_components(const PolygonMesh& pm, const Face_ids& fid,
                                              const std::vector<std::size_t>& degree,
                                              Tube_mesh_validation::Components_check& check)
{
  Face_components<PolygonMesh> c{get(CGAL::dynamic_face_property_t<std::size_t>(), pm), 0};
  check.isolated_vertices = std::size_t(std::count(degree.begin(), degree.end(), std::size_t(0)));
  c.count = faces(pm).first == faces(pm).second
              ? 0
              : CGAL::Polygon_mesh_processing::connected_components(pm, c.of, CGAL::parameters::face_index_map(fid));
  check.found = c.count;
  check.evaluated = true;
  check.passed = c.count == check.expected && check.isolated_vertices == 0;
  if(check.isolated_vertices > 0)
    check.note = std::to_string(check.isolated_vertices) + " isolated vertices belong to no component";
  return c;
}

/// Vertices, edges, faces and border cycles of every component.
template <typename PolygonMesh>
std::vector<Tube_mesh_validation::Component> count_component_elements(
  const PolygonMesh& pm, const Face_components<PolygonMesh>& comps,
  const std::vector<typename boost::graph_traits<PolygonMesh>::halfedge_descriptor>& border_cycle_starts)
{
  using GT = boost::graph_traits<PolygonMesh>;
  const std::size_t ncomp = comps.count;
  std::vector<Tube_mesh_validation::Component> components(ncomp);
  auto component_of_halfedge = [&](typename GT::halfedge_descriptor h) {
    auto f = face(h, pm);
    if(f == GT::null_face()) f = face(opposite(h, pm), pm);
    return f == GT::null_face() ? ncomp : get(comps.of, f);
  };
  for(auto f : faces(pm)) ++components[get(comps.of, f)].faces;
  for(auto e : edges(pm))
  {
    const std::size_t c = component_of_halfedge(halfedge(e, pm));
    if(c < ncomp) ++components[c].edges;
  }
  for(auto v : vertices(pm))
  {
    const auto h = halfedge(v, pm);
    if(h == GT::null_halfedge()) continue;
    const std::size_t c = component_of_halfedge(h);
    if(c < ncomp) ++components[c].vertices;
  }
  for(auto h : border_cycle_starts)
  {
    const std::size_t c = component_of_halfedge(h);
    if(c < ncomp) ++components[c].border_cycles;
  }
  return components;
}

/*
  V - E + F == 2 - 2 g for every component, g its genus: the components' genera, as a multiset,
  are `expected_genera` (one per tree: its cycle rank, 0 for a tree). Components are numbered by
  the mesh and trees by the graph, so a mesh whose genus moved from one component to another
  would pass; the total and each count of genera must still agree.
*/
inline void check_euler_characteristic(Tube_mesh_validation& r, std::vector<long long> expected_genera)
{
  r.euler.euler_characteristic = (long long)r.number_of_vertices - (long long)r.number_of_edges +
                                 (long long)r.number_of_faces;
  std::sort(expected_genera.begin(), expected_genera.end());
  r.euler.expected_genera = expected_genera;
  r.euler.expected_genus = 0;
  for(long long g : expected_genera) r.euler.expected_genus += g;
  std::vector<long long> genera;
  bool closed = true;
  r.euler.genus = 0;
  for(auto& c : r.components)
  {
    c.euler_characteristic = (long long)c.vertices - (long long)c.edges + (long long)c.faces;
    c.genus = (2 - c.euler_characteristic - (long long)c.border_cycles) / 2;
    closed = closed && c.border_cycles == 0 && c.euler_characteristic % 2 == 0;
    genera.push_back(c.genus);
    r.euler.genus += c.genus;
  }
  std::sort(genera.begin(), genera.end());
  r.euler.evaluated = true;
  r.euler.passed = closed && genera == expected_genera &&
                   r.euler.euler_characteristic == r.expected_euler_characteristic();
}

/// Every component a sphere (genus 0), however many there are: a forest's expectation.
inline void check_euler_characteristic(Tube_mesh_validation& r)
{
  check_euler_characteristic(r, std::vector<long long>(r.components.size(), 0));
}

/// The output triangulation the geometric checks judge, with its polygon of each triangle.
template <typename Point>
struct Checked_triangulation
{
  CGAL::Surface_mesh<Point> mesh;
  std::vector<std::size_t> triangle_to_polygon;
  bool complete = false;
};

/// Degenerate faces: triangles (CGAL's exact predicate) and polygons (repeated vertex or collinear).
template <typename PolygonMesh, typename VPM, typename GT, typename Face_ids, typename Point>
void check_degenerate_faces(const PolygonMesh& pm, const VPM& vpm, const GT& gt, const Face_ids& fid,
                            const Checked_triangulation<Point>& tri, Tube_mesh_validation::Degenerate_check& check)
{
  using vertex_descriptor = typename boost::graph_traits<PolygonMesh>::vertex_descriptor;
  std::vector<std::size_t> bad;
  for(auto f : faces(tri.mesh))
    if(CGAL::Polygon_mesh_processing::is_degenerate_triangle_face(f, tri.mesh, CGAL::parameters::geom_traits(gt)))
    {
      ++check.degenerate_triangles;
      bad.push_back(tri.triangle_to_polygon[std::size_t(f)]);
    }
  const auto collinear = gt.collinear_3_object();
  for(auto f : faces(pm))
  {
    std::vector<vertex_descriptor> vs;
    for(auto h : CGAL::halfedges_around_face(halfedge(f, pm), pm)) vs.push_back(target(h, pm));
    std::vector<vertex_descriptor> sorted = vs;
    std::sort(sorted.begin(), sorted.end());
    bool degenerate = std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end() || vs.size() < 3;
    if(!degenerate)
    {
      // Zero area: all points on one line (or one point).
      const Point& p0 = get(vpm, vs[0]);
      std::size_t a = 1;
      while(a < vs.size() && get(vpm, vs[a]) == p0) ++a;
      degenerate = true;
      if(a < vs.size())
        for(std::size_t j = a + 1; j < vs.size() && degenerate; ++j)
          if(!collinear(p0, get(vpm, vs[a]), get(vpm, vs[j]))) degenerate = false;
    }
    if(degenerate)
    {
      ++check.degenerate_polygons;
      bad.push_back(get(fid, f));
    }
  }
  std::sort(bad.begin(), bad.end());
  bad.erase(std::unique(bad.begin(), bad.end()), bad.end());
  if(bad.size() > Tube_mesh_validation::max_listed) bad.resize(Tube_mesh_validation::max_listed);
  check.polygon_ids = bad;
  check.evaluated = true;
  check.passed = check.degenerate_triangles == 0 && check.degenerate_polygons == 0;
}

/// The smallest angle of the triangulation in degrees (a figure, not a check); NaN without triangles.
template <typename Point>
double triangulation_min_angle(const CGAL::Surface_mesh<Point>& tm)
{
  double min_angle = std::numeric_limits<double>::infinity();
  for(auto f : faces(tm))
  {
    std::array<std::array<double, 3>, 3> p;
    int k = 0;
    for(auto v : CGAL::vertices_around_face(halfedge(f, tm), tm))
    {
      p[k++] = to_array(tm.point(v));
    }
    min_angle = std::min(min_angle, triangle_min_angle_deg(p));
  }
  return std::isfinite(min_angle) ? min_angle : std::numeric_limits<double>::quiet_NaN();
}

/*
  Self-intersections of the triangulation (`triangle_mesh_self_intersects()`, at most `pair_limit`
  pairs), mapped back to polygon ids. An incomplete triangulation fails the check: the missing
  triangles were not tested. `known` (if not null) is the caller's `output_self_intersections()`
  of this very triangulation with every pair: when it has fewer than `pair_limit` pairs, those are
  all the pairs the limited search finds too, so they are used instead of a second search.
*/
template <typename Point, typename GT>
void check_self_intersections(const Checked_triangulation<Point>& tri, const GT& gt,
                              Tube_mesh_validation::Self_intersection_check& check,
                              const Output_self_intersections* known = nullptr)
{
  using Check = Tube_mesh_validation::Self_intersection_check;
  check.evaluated = true;
  Triangle_pairs pairs;
  const bool reuse = known && known->triangle_pairs.size() < Check::pair_limit;
  if(reuse) pairs = known->triangle_pairs;
  const bool any = reuse ? known->intersects : triangle_mesh_self_intersects(tri.mesh, gt, &pairs, Check::pair_limit);
  if(any)
  {
    check.intersecting_pairs = pairs.size();
    check.truncated = pairs.size() >= Check::pair_limit;
    std::vector<std::pair<std::size_t, std::size_t>> ids = polygon_pairs(pairs, tri.triangle_to_polygon);
    if(ids.size() > Tube_mesh_validation::max_listed) ids.resize(Tube_mesh_validation::max_listed);
    check.face_pairs = ids;
    if(check.intersecting_pairs == 0) check.intersecting_pairs = 1;
  }
  check.passed = !any && tri.complete;
  if(!tri.complete) check.note = "triangulation incomplete: some triangles could not be added";
}

/// The triangulation split by the component of each triangle's polygon, vertices copied as used.
template <typename Point, typename PolygonMesh, typename Face_of>
std::vector<CGAL::Surface_mesh<Point>> split_by_component(const Checked_triangulation<Point>& tri,
                                                          const Face_components<PolygonMesh>& comps,
                                                          const Face_of& face_of)
{
  using Tri_mesh = CGAL::Surface_mesh<Point>;
  using tri_vertex = typename boost::graph_traits<Tri_mesh>::vertex_descriptor;
  const Tri_mesh& tm = tri.mesh;
  const std::size_t ncomp = comps.count;
  std::vector<Tri_mesh> parts(ncomp);
  std::vector<std::size_t> local(num_vertices(tm), std::numeric_limits<std::size_t>::max());
  std::vector<std::size_t> owner(num_vertices(tm), ncomp);
  for(auto f : faces(tm))
  {
    const std::size_t c = get(comps.of, face_of[tri.triangle_to_polygon[std::size_t(f)]]);
    std::array<tri_vertex, 3> vs;
    int k = 0;
    for(auto v : CGAL::vertices_around_face(halfedge(f, tm), tm))
    {
      const std::size_t i = std::size_t(v);
      if(owner[i] != c)
      {
        owner[i] = c;
        local[i] = std::size_t(parts[c].add_vertex(tm.point(v)));
      }
      vs[k++] = tri_vertex(typename Tri_mesh::size_type(local[i]));
    }
    CGAL::Euler::add_face(vs, parts[c]);
  }
  return parts;
}

/// The signed volume of a closed triangle mesh (positive when outward), in doubles.
template <typename Point>
double signed_volume(const CGAL::Surface_mesh<Point>& part)
{
  double vol = 0;
  for(auto f : faces(part))
  {
    std::array<std::array<double, 3>, 3> q;
    int k = 0;
    for(auto v : CGAL::vertices_around_face(halfedge(f, part), part))
    {
      q[k++] = to_array(part.point(v));
    }
    vol += (q[0][0] * (q[1][1] * q[2][2] - q[1][2] * q[2][1]) - q[0][1] * (q[1][0] * q[2][2] - q[1][2] * q[2][0]) +
            q[0][2] * (q[1][0] * q[2][1] - q[1][1] * q[2][0])) / 6.;
  }
  return vol;
}

/*
  Outward orientation, per component, on closed triangulations only (the precondition of
  `PMP::is_outward_oriented`): needs the closed and manifold checks passed and a complete,
  closed triangulation. Fills each component's signed volume and outward flag.
*/
template <typename Point, typename PolygonMesh, typename Face_of, typename GT>
void check_orientation(const Checked_triangulation<Point>& tri, const Face_components<PolygonMesh>& comps,
                       const Face_of& face_of, const GT& gt, Tube_mesh_validation& r)
{
  if(!(r.closed.passed && r.manifold.passed && tri.complete && CGAL::is_closed(tri.mesh)))
  {
    r.orientation.note = "not evaluated: needs a closed, manifold mesh with a complete triangulation";
    return;
  }
  const std::vector<CGAL::Surface_mesh<Point>> parts = split_by_component(tri, comps, face_of);
  r.orientation.evaluated = true;
  bool all = true;
  for(std::size_t c = 0; c < comps.count; ++c)
  {
    r.components[c].signed_volume = signed_volume(parts[c]);
    r.components[c].outward = CGAL::is_closed(parts[c]) &&
                              CGAL::Polygon_mesh_processing::is_outward_oriented(parts[c], CGAL::parameters::geom_traits(gt));
    if(!r.components[c].outward)
    {
      all = false;
      if(r.orientation.inward_components.size() < Tube_mesh_validation::max_listed)
        r.orientation.inward_components.push_back(c);
    }
  }
  r.orientation.passed = all;
}

/*
  The combinatorial checks both entry points share: closed, manifold vertices, degree 3 (where
  `degree_3` applies: simplex meshes), connected components and their element counts. Returns
  the components, which the orientation check needs.
*/
template <typename Mesh>
Face_components<Mesh> check_combinatorics(const Mesh& m, const Validation_ids<Mesh>& ids, bool degree_3,
                                          Tube_mesh_validation& r)
{
  const auto border_cycle_starts = check_closed(m, r.closed);
  check_manifold_vertices(m, ids.vid, r.manifold);
  const std::vector<std::size_t> degree = vertex_degrees(m, ids.vid, r.number_of_vertices);
  if(degree_3) check_vertex_degree(m, ids.vid, degree, r.vertex_degree);
  Face_components<Mesh> comps = check_components(m, ids.fid, degree, r.connected_components);
  r.components = count_component_elements(m, comps, border_cycle_starts);
  return comps;
}

/// The counts of the triangulation the geometric checks judge.
template <typename Point>
void count_triangulation(const Checked_triangulation<Point>& tri, Tube_mesh_validation& r)
{
  r.triangulation_complete = tri.complete;
  r.triangulation_vertices = range_size(vertices(tri.mesh));
  r.triangulation_edges = range_size(edges(tri.mesh));
  r.triangulation_faces = range_size(faces(tri.mesh));
}

/*
  Runs every check of `validate_tube_mesh()` in report order and fills the report: the
  combinatorial ones on `pm`, then the geometric ones on its output triangulation near `deviation`
  (`triangulate_output()`), in the points of `vpm`. `known` (if not null): the self-intersections
  of that triangulation with every pair, `output_self_intersections(pm, vpm, true, 0, &deviation)`,
  which the pipeline computes once for this check and its crossing diagnosis.
*/
template <typename PolygonMesh, typename Deviation, typename VPM, typename GT>
Tube_mesh_validation run_validation_checks(const PolygonMesh& pm, std::size_t expected_components,
                                           const Deviation& deviation, const VPM& vpm, const GT& gt,
                                           const Output_self_intersections* known = nullptr,
                                           const std::vector<long long>& expected_genera = {})
{
  using Point = typename boost::property_traits<VPM>::value_type;
  Tube_mesh_validation r;
  r.connected_components.expected = expected_components;
  count_elements(pm, r);
  if(!check_halfedge_structure(pm, r)) return r;

  const Validation_ids<PolygonMesh> ids(pm);
  const Face_components<PolygonMesh> comps = check_combinatorics(pm, ids, true, r);
  // Without genera given, every component is a sphere (a forest).
  if(expected_genera.empty()) check_euler_characteristic(r);
  else check_euler_characteristic(r, expected_genera);

  // The triangulation without new vertices: self-intersection, orientation and degeneracy live there.
  Checked_triangulation<Point> tri;
  tri.complete = triangulate_output(pm, vpm, tri.mesh, &tri.triangle_to_polygon, &deviation);
  count_triangulation(tri, r);

  check_degenerate_faces(pm, vpm, gt, ids.fid, tri, r.degenerate_faces);
  r.min_triangle_angle = triangulation_min_angle(tri.mesh);
  check_self_intersections(tri, gt, r.self_intersection, known);
  check_orientation(tri, comps, ids.face_of, gt, r);
  return r;
}

/*
  The Euler check of a mesh whose genus is not predicted (a union of overlapping tubes): every
  component is a closed orientable surface, chi = 2 - 2g with g >= 0; the genus is reported.
*/
inline void check_closed_orientable_surfaces(Tube_mesh_validation& r)
{
  check_euler_characteristic(r);
  r.euler.genus_predicted = false;
  bool all = true;
  for(const auto& c : r.components)
    if(c.border_cycles != 0 || c.euler_characteristic > 2 || c.euler_characteristic % 2 != 0) all = false;
  r.euler.passed = all && !r.components.empty();
  r.euler.note = "genus not predicted (a union): reported per component";
}

/*
  The Euler check of a union whose genus is predicted: the certified genera of the ideal union of
  round cones (internal/union_topology.h, one per component, outer surfaces), compared as
  multisets with the output's components, as for trees.
*/
inline void check_genera_of_ideal_union(Tube_mesh_validation& r, const std::vector<long long>& ideal_genera)
{
  check_euler_characteristic(r, ideal_genera);
  r.euler.genus_predicted = true;
  if(r.euler.passed)
  {
    r.euler.note = "the genera of the ideal union of round cones (certified)";
    return;
  }
  std::vector<long long> genera;
  for(const auto& c : r.components) genera.push_back(c.genus);
  std::sort(genera.begin(), genera.end());
  auto list = [](const std::vector<long long>& g) {
    std::string s;
    for(long long x : g) s += (s.empty() ? "" : ", ") + std::to_string(x);
    return "(" + s + ")";
  };
  r.euler.note = "the union has genus " + std::to_string(r.euler.genus) + " " + list(genera) +
                 " per component, the ideal union of round cones genus " + std::to_string(r.euler.expected_genus) + " " +
                 list(r.euler.expected_genera) + " (certified)";
}

/// The triangles of a triangle mesh as they are, each its own "polygon" (the ids agree).
template <typename TriangleMesh, typename VPM, typename Vertex_ids>
Checked_triangulation<typename boost::property_traits<VPM>::value_type>
triangles_as_they_are(const TriangleMesh& tm, const VPM& vpm, const Vertex_ids& vid)
{
  using Point = typename boost::property_traits<VPM>::value_type;
  using Tri_mesh = CGAL::Surface_mesh<Point>;
  Checked_triangulation<Point> tri;
  for(auto v : vertices(tm)) tri.mesh.add_vertex(get(vpm, v));
  tri.complete = true;
  for(auto f : faces(tm))
  {
    std::vector<typename Tri_mesh::Vertex_index> vs;
    for(auto v : CGAL::vertices_around_face(halfedge(f, tm), tm))
      vs.push_back(typename Tri_mesh::Vertex_index(typename Tri_mesh::size_type(get(vid, v))));
    if(vs.size() != 3 || tri.mesh.add_face(vs) == Tri_mesh::null_face()) tri.complete = false;
    else tri.triangle_to_polygon.push_back(tri.triangle_to_polygon.size());
  }
  return tri;
}

/*
  The checks of `run_validation_checks()` on a triangle mesh judged as it is, for the union of
  overlapping tubes (internal/tube_union.h): its own triangles are the ones tested for
  self-intersection, orientation and degeneracy. "Every vertex of degree 3" is a property of
  simplex meshes: not applicable here. The genus of a union depends on how the tubes overlap: the
  Euler check asks for closed orientable components and reports their genus.
*/
template <typename TriangleMesh, typename VPM, typename GT>
Tube_mesh_validation run_triangle_mesh_validation_checks(const TriangleMesh& tm, std::size_t expected_components,
                                                         const VPM& vpm, const GT& gt)
{
  using Point = typename boost::property_traits<VPM>::value_type;
  Tube_mesh_validation r;
  r.connected_components.expected = expected_components;
  r.vertex_degree.applicable = false;
  r.vertex_degree.passed = true;
  r.vertex_degree.note = "not applicable: a triangle mesh (degree 3 is a simplex-mesh property)";
  count_elements(tm, r);
  if(!check_halfedge_structure(tm, r)) return r;

  const Validation_ids<TriangleMesh> ids(tm);
  const Face_components<TriangleMesh> comps = check_combinatorics(tm, ids, false, r);
  check_closed_orientable_surfaces(r);

  const Checked_triangulation<Point> tri = triangles_as_they_are(tm, vpm, ids.vid);
  count_triangulation(tri, r);
  if(!tri.complete)
  {
    r.self_intersection.note = r.orientation.note = "not evaluated: some face is not a triangle or cannot be added";
    return r;
  }
  check_degenerate_faces(tm, vpm, gt, ids.fid, tri, r.degenerate_faces);
  r.min_triangle_angle = triangulation_min_angle(tri.mesh);
  check_self_intersections(tri, gt, r.self_intersection);
  check_orientation(tri, comps, ids.face_of, gt, r);
  return r;
}

/*
  The local radius of every sample of one link's chain (source node, samples, target node): the
  largest radius among the chain's balls closer to its own than twice the sum of their radii.
  Walking outwards stops at the first ball farther away. Near a junction that is the node's
  radius: stage 1 builds the junction at the node's scale (its polyhedron spans the influence
  sphere, paper 3.2), and thinning removes leaves ending in that sphere (3.1), so a thin branch's
  centre a little outside the junction is judged against the node's radius, not its own.
*/
template <typename Sample>
std::vector<double> chain_local_radii(const std::vector<Sample>& chain)
{
  const double grow = 2;
  std::vector<double> scale(chain.size(), 0.);
  auto meets = [&](std::size_t i, std::size_t j) {
    const Vec3d d = sub3(to_array(chain[i].point), to_array(chain[j].point));
    return norm3(d) <= grow * (CGAL::to_double(chain[i].radius) + CGAL::to_double(chain[j].radius));
  };
  for(std::size_t i = 0; i < chain.size(); ++i)
  {
    double r = CGAL::to_double(chain[i].radius);
    for(std::size_t j = i + 1; j < chain.size() && meets(i, j); ++j) r = std::max(r, CGAL::to_double(chain[j].radius));
    for(std::size_t j = i; j-- > 0 && meets(i, j);) r = std::max(r, CGAL::to_double(chain[j].radius));
    scale[i] = r;
  }
  return scale;
}

/*
  Does the closed triangle mesh `tm` represent the centerline `input` (before thinning)? Every
  sample centre must lie inside it (`CGAL::Side_of_triangle_mesh`, exact predicates, through one
  AABB tree) or outside by at most `tolerance` times its local radius (chain_local_radii()).
  O((n + m) log m) for n samples and m triangles. The invariant "no success unless the output
  represents the input" is checked with it (DESIGN 6).
*/
template <typename TriangleMesh, typename VPM, typename Topology>
Tube_representation_check check_representation(const TriangleMesh& tm, const VPM& vpm, const Topology& input,
                                               double tolerance)
{
  using Point = typename boost::property_traits<VPM>::value_type;
  using K = typename CGAL::Kernel_traits<Point>::Kernel;
  using Primitive = CGAL::AABB_face_graph_triangle_primitive<TriangleMesh, VPM>;
  using Tree = CGAL::AABB_tree<CGAL::AABB_traits<K, Primitive>>;
  using Sample = typename Topology::Sample;
  Tube_representation_check r;
  r.tolerance = tolerance;
  if(faces(tm).first == faces(tm).second)
  {
    r.note = "not evaluated: the output has no triangles";
    return r;
  }
  Tree tree(faces(tm).first, faces(tm).second, tm, vpm);
  tree.accelerate_distance_queries();
  const CGAL::Side_of_triangle_mesh<TriangleMesh, K, VPM, Tree> side(tree);
  r.evaluated = true;
  auto check = [&](const Sample& s, double scale) {
    ++r.samples_checked;
    const Point p(CGAL::to_double(s.point.x()), CGAL::to_double(s.point.y()), CGAL::to_double(s.point.z()));
    if(side(p) != CGAL::ON_UNBOUNDED_SIDE) return;
    ++r.samples_outside;
    const double d = std::sqrt(CGAL::to_double(tree.squared_distance(p)));
    const double rel = scale > 0 ? d / scale : std::numeric_limits<double>::infinity();
    r.max_outside_rel = std::max(r.max_outside_rel, rel);
    if(!(rel > tolerance)) return;
    ++r.samples_missed;
    r.missed.push_back({s.vertex, CGAL::to_double(p.x()), CGAL::to_double(p.y()), CGAL::to_double(p.z()),
                        CGAL::to_double(s.radius), d, rel});
  };
  // Nodes belong to several chains: their scale is the largest, and they are checked once.
  std::vector<double> node_scale(input.nodes.size(), 0.);
  for(std::size_t n = 0; n < input.nodes.size(); ++n) node_scale[n] = CGAL::to_double(input.nodes[n].sample.radius);
  for(std::size_t l = 0; l < input.links.size(); ++l)
  {
    const std::vector<Sample> chain = input.chain(l);
    const std::vector<double> scale = chain_local_radii(chain);
    for(std::size_t i = 1; i + 1 < chain.size(); ++i) check(chain[i], scale[i]);
    node_scale[input.links[l].source] = std::max(node_scale[input.links[l].source], scale.front());
    node_scale[input.links[l].target] = std::max(node_scale[input.links[l].target], scale.back());
  }
  for(std::size_t n = 0; n < input.nodes.size(); ++n) check(input.nodes[n].sample, node_scale[n]);
  std::sort(r.missed.begin(), r.missed.end(), [](const auto& a, const auto& b) { return a.outside_rel > b.outside_rel; });
  if(r.missed.size() > Tube_representation_check::max_listed) r.missed.resize(Tube_representation_check::max_listed);
  r.passed = r.samples_missed == 0;
  return r;
}

} // namespace internal
} // namespace CGAL_tubes

#endif // CGAL_TUBES_INTERNAL_VALIDATION_CHECKS_H
