// Copyright (c) 2026 CGAL_tubes developers.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_TUBES_VALIDATION_H
#define CGAL_TUBES_VALIDATION_H

// Validation of every output (DESIGN section 6): the guarantees we sell -- closed, manifold, simplex
// (degree 3), one genus-0 component per tree, no self-intersection, outward, no degenerate face --
// checked with CGAL's own predicates, unconditionally (not asserts), and reported figure by figure.

#include <CGAL_tubes/internal/json.h>
#include <CGAL_tubes/triangulate_tube_mesh.h>

#include <CGAL/Polygon_mesh_processing/connected_components.h>
#include <CGAL/Polygon_mesh_processing/manifoldness.h>
#include <CGAL/Polygon_mesh_processing/orientation.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Polygon_mesh_processing/shape_predicates.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/boost/graph/helpers.h>
#include <CGAL/boost/graph/iterator.h>
#include <CGAL/boost/graph/named_params_helper.h>
#include <CGAL/Named_function_parameters.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <iterator>
#include <limits>
#include <ostream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace CGAL_tubes {

/*!
  \brief The report of `validate_tube_mesh()`: one entry per check, each with its own result and
  figures, plus the counts of the simplex mesh and of its triangulation.

  Vertex ids are indices in `vertices(mesh)` order, face ids indices in `faces(mesh)` order.
  Lists of offending elements hold at most `max_listed` entries; the counts are complete.
  A check that could not be evaluated (e.g. orientation of an open mesh) has `evaluated == false`
  and `passed == false`, with the reason in `note`.
*/
struct Tube_mesh_validation
{
  static constexpr std::size_t max_listed = 20;

  /// Common part of every check.
  struct Check
  {
    bool passed = false;
    bool evaluated = false;
    std::string note;
  };
  /// Figures of one connected component (components numbered as by `PMP::connected_components`).
  struct Component
  {
    std::size_t vertices = 0, edges = 0, faces = 0, border_cycles = 0;
    long long euler_characteristic = 0;
    long long genus = 0;        ///< (2 - chi - border_cycles) / 2
    double signed_volume = 0;   ///< of its triangulation (positive when outward); 0 if not closed
    bool outward = false;       ///< `PMP::is_outward_oriented` on its triangulation (when evaluated)
  };
  struct Closed_check : Check { std::size_t border_halfedges = 0, border_cycles = 0; };
  struct Manifold_check : Check { std::size_t non_manifold_vertices = 0; std::vector<std::size_t> vertex_ids; };
  struct Degree_check : Check
  {
    std::size_t wrong_degree_vertices = 0;
    std::vector<std::size_t> vertex_ids, degrees; ///< parallel lists
  };
  struct Components_check : Check { std::size_t found = 0, expected = 0, isolated_vertices = 0; };
  struct Euler_check : Check { long long euler_characteristic = 0; };
  struct Self_intersection_check : Check
  {
    std::size_t intersecting_pairs = 0; ///< triangle pairs found (at most `pair_limit`)
    bool truncated = false;             ///< the search stopped at `pair_limit`
    std::vector<std::pair<std::size_t, std::size_t>> face_pairs; ///< polygon face ids, distinct
    static constexpr std::size_t pair_limit = 1000;
  };
  struct Orientation_check : Check { std::vector<std::size_t> inward_components; };
  struct Degenerate_check : Check
  {
    std::size_t degenerate_triangles = 0, degenerate_polygons = 0;
    std::vector<std::size_t> polygon_ids; ///< polygons that are degenerate or hold a degenerate triangle
  };

  // Counts (figures, not checks).
  std::size_t number_of_vertices = 0, number_of_edges = 0, number_of_faces = 0;
  std::size_t triangulation_vertices = 0, triangulation_edges = 0, triangulation_faces = 0;
  bool triangulation_complete = false; ///< every k-gon gave k - 2 triangles
  double min_triangle_angle = std::numeric_limits<double>::quiet_NaN(); ///< degrees, over the triangulation

  // The checks, in the order DESIGN section 6 lists them.
  Check valid_polygon_mesh;           ///< `CGAL::is_valid_polygon_mesh`
  Closed_check closed;                ///< `CGAL::is_closed`
  Manifold_check manifold;            ///< `PMP::non_manifold_vertices` finds none
  Degree_check vertex_degree;         ///< every vertex has degree 3 (simplex mesh)
  Components_check connected_components; ///< `PMP::connected_components` == expected
  Euler_check euler;                  ///< V - E + F == 2 for every component
  Self_intersection_check self_intersection; ///< `PMP::does_self_intersect` false on the triangulation
  Orientation_check orientation;      ///< `PMP::is_outward_oriented` for every component's triangulation
  Degenerate_check degenerate_faces;  ///< no degenerate triangle nor polygon
  std::vector<Component> components;

  /// Returns true if every check passed.
  bool valid() const
  {
    return valid_polygon_mesh.passed && closed.passed && manifold.passed && vertex_degree.passed &&
           connected_components.passed && euler.passed && self_intersection.passed &&
           orientation.passed && degenerate_faces.passed;
  }

  /// Returns the names of the checks that failed, in report order.
  std::vector<std::string> failed_checks() const
  {
    std::vector<std::string> out;
    auto add = [&](const Check& c, const char* name) { if(!c.passed) out.push_back(name); };
    add(valid_polygon_mesh, "valid_polygon_mesh");
    add(closed, "closed");
    add(manifold, "manifold");
    add(vertex_degree, "vertex_degree_3");
    add(connected_components, "connected_components");
    add(euler, "euler_characteristic");
    add(self_intersection, "self_intersection");
    add(orientation, "outward_oriented");
    add(degenerate_faces, "no_degenerate_face");
    return out;
  }

  /*!
    \brief Writes the report as a JSON object: `valid`, `counts`, `checks` (each with `name`,
    `passed`, `evaluated`, its figures, and `note` when set) and `components`.
    \param indent spaces prefixed to every line after the first, to embed the object in an
           enclosing document (nesting adds 2 spaces per level).
  */
  void write_json(std::ostream& os, int indent = 0) const
  {
    internal::Json_writer w(os, indent);
    w.begin_object();
    w.member("valid", valid());
    w.key("counts");
    w.begin_object();
    w.member("vertices", number_of_vertices);
    w.member("edges", number_of_edges);
    w.member("faces", number_of_faces);
    w.member("triangulation_vertices", triangulation_vertices);
    w.member("triangulation_edges", triangulation_edges);
    w.member("triangulation_faces", triangulation_faces);
    w.member("triangulation_complete", triangulation_complete);
    w.member("min_triangle_angle_deg", min_triangle_angle);
    w.end_object();
    w.key("checks");
    w.begin_array();
    auto head = [&](const Check& c, const char* name) {
      w.begin_object();
      w.member("name", name);
      w.member("passed", c.passed);
      w.member("evaluated", c.evaluated);
      if(!c.note.empty()) w.member("note", c.note);
    };
    head(valid_polygon_mesh, "valid_polygon_mesh");
    w.end_object();
    head(closed, "closed");
    w.member("border_halfedges", closed.border_halfedges);
    w.member("border_cycles", closed.border_cycles);
    w.end_object();
    head(manifold, "manifold");
    w.member("non_manifold_vertices", manifold.non_manifold_vertices);
    w.member("vertex_ids", manifold.vertex_ids);
    w.end_object();
    head(vertex_degree, "vertex_degree_3");
    w.member("wrong_degree_vertices", vertex_degree.wrong_degree_vertices);
    w.member("vertex_ids", vertex_degree.vertex_ids);
    w.member("degrees", vertex_degree.degrees);
    w.end_object();
    head(connected_components, "connected_components");
    w.member("found", connected_components.found);
    w.member("expected", connected_components.expected);
    w.member("isolated_vertices", connected_components.isolated_vertices);
    w.end_object();
    head(euler, "euler_characteristic");
    w.member("euler_characteristic", euler.euler_characteristic);
    w.member("expected", 2 * (long long)(components.size()));
    w.end_object();
    head(self_intersection, "self_intersection");
    w.member("intersecting_pairs", self_intersection.intersecting_pairs);
    w.member("truncated", self_intersection.truncated);
    w.key("face_pairs");
    w.begin_array();
    for(const auto& p : self_intersection.face_pairs)
    {
      w.begin_array(); w.value(p.first); w.value(p.second); w.end_array();
    }
    w.end_array();
    w.end_object();
    head(orientation, "outward_oriented");
    w.member("inward_components", orientation.inward_components);
    w.end_object();
    head(degenerate_faces, "no_degenerate_face");
    w.member("degenerate_triangles", degenerate_faces.degenerate_triangles);
    w.member("degenerate_polygons", degenerate_faces.degenerate_polygons);
    w.member("polygon_ids", degenerate_faces.polygon_ids);
    w.end_object();
    w.end_array();
    w.key("components");
    w.begin_array();
    for(const Component& c : components)
    {
      w.begin_object();
      w.member("vertices", c.vertices);
      w.member("edges", c.edges);
      w.member("faces", c.faces);
      w.member("border_cycles", c.border_cycles);
      w.member("euler_characteristic", c.euler_characteristic);
      w.member("genus", c.genus);
      w.member("signed_volume", c.signed_volume);
      w.member("outward", c.outward);
      w.end_object();
    }
    w.end_array();
    w.end_object();
  }

  /// Returns a few human-readable lines: the counts, then one line per failed check.
  std::string summary() const
  {
    std::ostringstream s;
    s << "simplex mesh: " << number_of_vertices << " vertices, " << number_of_edges << " edges, "
      << number_of_faces << " faces, " << components.size() << " component(s)\n";
    s << "triangulation: " << triangulation_faces << " triangles"
      << (triangulation_complete ? "" : " (incomplete)") << ", min angle " << min_triangle_angle << " deg\n";
    if(valid()) { s << "valid: all checks passed\n"; return s.str(); }
    auto list = [&](const std::vector<std::size_t>& v) {
      std::ostringstream l;
      for(std::size_t i = 0; i < v.size(); ++i) l << (i ? " " : "") << v[i];
      return l.str();
    };
    auto line = [&](const Check& c, const char* name, const std::string& details) {
      if(c.passed) return;
      s << "FAILED " << name << ": " << (c.evaluated ? details : c.note) << '\n';
    };
    line(valid_polygon_mesh, "valid_polygon_mesh", "invalid halfedge structure");
    line(closed, "closed", std::to_string(closed.border_cycles) + " border cycle(s), " +
                           std::to_string(closed.border_halfedges) + " border halfedge(s)");
    line(manifold, "manifold", std::to_string(manifold.non_manifold_vertices) +
                               " non-manifold vertices: " + list(manifold.vertex_ids));
    line(vertex_degree, "vertex_degree_3", std::to_string(vertex_degree.wrong_degree_vertices) +
                                           " vertices of degree != 3: " + list(vertex_degree.vertex_ids));
    line(connected_components, "connected_components",
         std::to_string(connected_components.found) + " found, " +
           std::to_string(connected_components.expected) + " expected");
    {
      std::vector<std::size_t> bad;
      for(std::size_t c = 0; c < components.size() && bad.size() < max_listed; ++c)
        if(components[c].euler_characteristic != 2) bad.push_back(c);
      line(euler, "euler_characteristic", "V - E + F = " + std::to_string(euler.euler_characteristic) +
                                            ", components with chi != 2: " + list(bad));
    }
    {
      std::ostringstream p;
      p << self_intersection.intersecting_pairs << (self_intersection.truncated ? "+" : "")
        << " intersecting triangle pair(s); polygon pairs:";
      for(const auto& fp : self_intersection.face_pairs) p << " (" << fp.first << "," << fp.second << ")";
      if(!triangulation_complete) p << "; triangulation incomplete";
      line(self_intersection, "self_intersection", p.str());
    }
    line(orientation, "outward_oriented", "inward components: " + list(orientation.inward_components));
    line(degenerate_faces, "no_degenerate_face",
         std::to_string(degenerate_faces.degenerate_polygons) + " degenerate polygon(s), " +
           std::to_string(degenerate_faces.degenerate_triangles) + " degenerate triangle(s); polygons: " +
           list(degenerate_faces.polygon_ids));
    return s.str();
  }
};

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

} // namespace internal

/*!
  \brief Validates a simplex mesh as DESIGN section 6 requires and returns the report.

  Every check is computed unconditionally (none is an assertion), on the polygon mesh for the
  combinatorial ones and on its triangulation without new vertices (`triangulate_tube_mesh()`) for
  self-intersection, orientation and degeneracy. When `CGAL::is_valid_polygon_mesh` fails only
  because of a non-manifold vertex (sound pointers), the other checks still run and locate it; when
  the pointers themselves are broken, nothing else is evaluated. Orientation is evaluated only for a closed, manifold mesh whose triangulation
  is complete. Note that `PMP::self_intersections` reports a degenerate triangle as intersecting
  itself, so a degenerate face also fails the self-intersection check.

  \tparam PolygonMesh a model of `FaceListGraph` (e.g. `Surface_mesh`, `Polyhedron_3`)
  \param expected_components the number of trees of the centerline (one closed surface each)
  \param deviation (optional) the `TriangleDeviation` the triangulation follows, as given to
         `triangulate_tube_mesh()`: the checks then see the very triangles that were output
  \param np optional `vertex_point_map` and `geom_traits`.
  \warning `does_self_intersect` is only trustworthy with filtered (exact) predicates, as in
           `Exact_predicates_inexact_constructions_kernel`; with `Simple_cartesian<double>` the
           report compiles and runs but near-degenerate configurations may be misjudged.
*/
template <typename PolygonMesh, typename Deviation,
          typename NamedParameters = CGAL::parameters::Default_named_parameters,
          typename = std::enable_if_t<internal::is_triangle_deviation<Deviation>::value>>
Tube_mesh_validation validate_tube_mesh(const PolygonMesh& pm, std::size_t expected_components,
                                        const Deviation& deviation,
                                        const NamedParameters& np = CGAL::parameters::default_values())
{
  namespace PMP = CGAL::Polygon_mesh_processing;
  using CGAL::parameters::choose_parameter;
  using CGAL::parameters::get_parameter;
  using GT = typename CGAL::GetGeomTraits<PolygonMesh, NamedParameters>::type;
  using VPM = typename CGAL::GetVertexPointMap<PolygonMesh, NamedParameters>::const_type;
  using vertex_descriptor = typename boost::graph_traits<PolygonMesh>::vertex_descriptor;
  using halfedge_descriptor = typename boost::graph_traits<PolygonMesh>::halfedge_descriptor;
  using face_descriptor = typename boost::graph_traits<PolygonMesh>::face_descriptor;
  using Point = typename boost::property_traits<VPM>::value_type;
  using Tri_mesh = CGAL::Surface_mesh<Point>;
  using Report = Tube_mesh_validation;

  const GT gt = choose_parameter<GT>(get_parameter(np, CGAL::internal_np::geom_traits));
  const VPM vpm = choose_parameter(get_parameter(np, CGAL::internal_np::vertex_point),
                                   get_const_property_map(CGAL::vertex_point, pm));

  Report r;
  r.connected_components.expected = expected_components;
  // Counted over the ranges: num_faces() of a Surface_mesh includes removed elements.
  auto count = [](const auto& range) { return std::size_t(std::distance(range.begin(), range.end())); };
  r.number_of_vertices = count(vertices(pm));
  r.number_of_edges = count(edges(pm));
  r.number_of_faces = count(faces(pm));

  r.valid_polygon_mesh.evaluated = true;
  r.valid_polygon_mesh.passed = CGAL::is_valid_polygon_mesh(pm);
  if(!r.valid_polygon_mesh.passed)
  {
    // CGAL also calls a mesh with a pinched (non-manifold) vertex invalid, because the vertex's
    // umbrella does not reach all its halfedges. When the pointers themselves are sound, the other
    // checks are still safe and say where the problem is; otherwise nothing else is evaluated.
    if(!internal::halfedge_pointers_are_sound(pm))
    {
      const std::string why = "not evaluated: invalid halfedge structure";
      for(Report::Check* c : std::vector<Report::Check*>{&r.closed, &r.manifold, &r.vertex_degree,
            &r.connected_components, &r.euler, &r.self_intersection, &r.orientation, &r.degenerate_faces})
        c->note = why;
      return r;
    }
    r.valid_polygon_mesh.note = "halfedge pointers are consistent, but some vertex's halfedge cycle "
                                "misses some of its halfedges (a non-manifold vertex)";
  }

  // Indices in iteration order: ids in the report refer to them.
  auto vid = get(CGAL::dynamic_vertex_property_t<std::size_t>(), pm);
  auto fid = get(CGAL::dynamic_face_property_t<std::size_t>(), pm);
  std::vector<face_descriptor> face_of;
  {
    std::size_t i = 0;
    for(vertex_descriptor v : vertices(pm)) put(vid, v, i++);
    for(face_descriptor f : faces(pm)) { put(fid, f, face_of.size()); face_of.push_back(f); }
  }

  // Closed: border halfedges and the cycles they form.
  auto border_seen = get(CGAL::dynamic_halfedge_property_t<bool>(), pm);
  for(halfedge_descriptor h : halfedges(pm)) put(border_seen, h, false);
  std::vector<halfedge_descriptor> border_cycle_starts;
  for(halfedge_descriptor h : halfedges(pm))
  {
    if(!is_border(h, pm)) continue;
    ++r.closed.border_halfedges;
    if(get(border_seen, h)) continue;
    border_cycle_starts.push_back(h);
    halfedge_descriptor g = h;
    do { put(border_seen, g, true); g = next(g, pm); } while(g != h);
  }
  r.closed.border_cycles = border_cycle_starts.size();
  r.closed.evaluated = true;
  r.closed.passed = CGAL::is_closed(pm) && r.closed.border_halfedges == 0;

  // Manifold vertices: PMP returns one halfedge per umbrella of each non-manifold vertex.
  {
    std::vector<halfedge_descriptor> nm;
    PMP::non_manifold_vertices(pm, std::back_inserter(nm));
    std::vector<std::size_t> ids;
    for(halfedge_descriptor h : nm) ids.push_back(get(vid, target(h, pm)));
    std::sort(ids.begin(), ids.end());
    ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
    r.manifold.non_manifold_vertices = ids.size();
    if(ids.size() > Report::max_listed) ids.resize(Report::max_listed);
    r.manifold.vertex_ids = ids;
    r.manifold.evaluated = true;
    r.manifold.passed = r.manifold.non_manifold_vertices == 0;
  }

  // Degree 3 everywhere (simplex mesh, paper 3.2). Counted over all halfedges rather than around
  // the vertex, so that a non-manifold vertex gets its full degree.
  std::vector<std::size_t> degree(r.number_of_vertices, 0);
  for(halfedge_descriptor h : halfedges(pm)) ++degree[get(vid, target(h, pm))];
  for(vertex_descriptor v : vertices(pm))
  {
    const std::size_t d = degree[get(vid, v)];
    if(d == 0) ++r.connected_components.isolated_vertices;
    if(d != 3)
    {
      if(r.vertex_degree.vertex_ids.size() < Report::max_listed)
      {
        r.vertex_degree.vertex_ids.push_back(get(vid, v));
        r.vertex_degree.degrees.push_back(d);
      }
      ++r.vertex_degree.wrong_degree_vertices;
    }
  }
  r.vertex_degree.evaluated = true;
  r.vertex_degree.passed = r.vertex_degree.wrong_degree_vertices == 0;

  // Components and Euler characteristic per component.
  auto fcc = get(CGAL::dynamic_face_property_t<std::size_t>(), pm);
  const std::size_t ncomp = face_of.empty() ? 0
    : PMP::connected_components(pm, fcc, CGAL::parameters::face_index_map(fid));
  r.connected_components.found = ncomp;
  r.connected_components.evaluated = true;
  r.connected_components.passed = ncomp == expected_components && r.connected_components.isolated_vertices == 0;
  if(r.connected_components.isolated_vertices > 0)
    r.connected_components.note = std::to_string(r.connected_components.isolated_vertices) +
                                  " isolated vertices belong to no component";
  r.components.assign(ncomp, Report::Component());
  auto component_of_halfedge = [&](halfedge_descriptor h) {
    face_descriptor f = face(h, pm);
    if(f == boost::graph_traits<PolygonMesh>::null_face()) f = face(opposite(h, pm), pm);
    return f == boost::graph_traits<PolygonMesh>::null_face() ? ncomp : get(fcc, f);
  };
  for(face_descriptor f : faces(pm)) ++r.components[get(fcc, f)].faces;
  for(auto e : edges(pm))
  {
    const std::size_t c = component_of_halfedge(halfedge(e, pm));
    if(c < ncomp) ++r.components[c].edges;
  }
  for(vertex_descriptor v : vertices(pm))
  {
    const halfedge_descriptor h = halfedge(v, pm);
    if(h == boost::graph_traits<PolygonMesh>::null_halfedge()) continue;
    const std::size_t c = component_of_halfedge(h);
    if(c < ncomp) ++r.components[c].vertices;
  }
  for(halfedge_descriptor h : border_cycle_starts)
  {
    const std::size_t c = component_of_halfedge(h);
    if(c < ncomp) ++r.components[c].border_cycles;
  }
  r.euler.euler_characteristic = (long long)r.number_of_vertices - (long long)r.number_of_edges +
                                 (long long)r.number_of_faces;
  bool all_spheres = true;
  for(auto& c : r.components)
  {
    c.euler_characteristic = (long long)c.vertices - (long long)c.edges + (long long)c.faces;
    c.genus = (2 - c.euler_characteristic - (long long)c.border_cycles) / 2;
    if(c.euler_characteristic != 2) all_spheres = false;
  }
  r.euler.evaluated = true;
  r.euler.passed = all_spheres && r.euler.euler_characteristic == 2 * (long long)ncomp;

  // The triangulation without new vertices: self-intersection, orientation and degeneracy live there.
  Tri_mesh tm;
  std::vector<std::size_t> t2p;
  r.triangulation_complete = triangulate_tube_mesh(pm, tm, deviation, &t2p, CGAL::parameters::vertex_point_map(vpm));
  r.triangulation_vertices = count(vertices(tm));
  r.triangulation_edges = count(edges(tm));
  r.triangulation_faces = count(faces(tm));

  // Degenerate faces: triangles (CGAL's exact predicate) and polygons (repeated vertex or collinear).
  {
    std::vector<std::size_t> bad;
    for(auto f : faces(tm))
      if(PMP::is_degenerate_triangle_face(f, tm, CGAL::parameters::geom_traits(gt)))
      {
        ++r.degenerate_faces.degenerate_triangles;
        bad.push_back(t2p[std::size_t(f)]);
      }
    const auto collinear = gt.collinear_3_object();
    for(face_descriptor f : faces(pm))
    {
      std::vector<vertex_descriptor> vs;
      for(halfedge_descriptor h : CGAL::halfedges_around_face(halfedge(f, pm), pm)) vs.push_back(target(h, pm));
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
        ++r.degenerate_faces.degenerate_polygons;
        bad.push_back(get(fid, f));
      }
    }
    std::sort(bad.begin(), bad.end());
    bad.erase(std::unique(bad.begin(), bad.end()), bad.end());
    if(bad.size() > Report::max_listed) bad.resize(Report::max_listed);
    r.degenerate_faces.polygon_ids = bad;
    r.degenerate_faces.evaluated = true;
    r.degenerate_faces.passed =
      r.degenerate_faces.degenerate_triangles == 0 && r.degenerate_faces.degenerate_polygons == 0;
  }

  // Minimum angle of the triangulation (a figure, not a check).
  {
    double min_angle = std::numeric_limits<double>::infinity();
    for(auto f : faces(tm))
    {
      std::array<std::array<double, 3>, 3> p;
      int k = 0;
      for(auto v : CGAL::vertices_around_face(halfedge(f, tm), tm))
      {
        const Point& q = tm.point(v); // Tri_mesh is our own Surface_mesh
        p[k++] = {CGAL::to_double(q.x()), CGAL::to_double(q.y()), CGAL::to_double(q.z())};
      }
      min_angle = std::min(min_angle, internal::triangle_min_angle_deg(p));
    }
    if(std::isfinite(min_angle)) r.min_triangle_angle = min_angle;
  }

  // Self-intersections of the triangulation, mapped back to polygon ids.
  {
    r.self_intersection.evaluated = true;
    bool any = false;
    if(num_faces(tm) > 0) any = PMP::does_self_intersect(tm, CGAL::parameters::geom_traits(gt));
    if(any)
    {
      using tri_face = typename boost::graph_traits<Tri_mesh>::face_descriptor;
      std::vector<std::pair<tri_face, tri_face>> pairs;
      PMP::self_intersections(tm, std::back_inserter(pairs),
                              CGAL::parameters::maximum_number(unsigned(Report::Self_intersection_check::pair_limit))
                                .geom_traits(gt));
      r.self_intersection.intersecting_pairs = pairs.size();
      r.self_intersection.truncated = pairs.size() >= Report::Self_intersection_check::pair_limit;
      std::vector<std::pair<std::size_t, std::size_t>> ids;
      for(const auto& p : pairs)
      {
        std::size_t a = t2p[std::size_t(p.first)], b = t2p[std::size_t(p.second)];
        if(b < a) std::swap(a, b);
        ids.emplace_back(a, b);
      }
      std::sort(ids.begin(), ids.end());
      ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
      if(ids.size() > Report::max_listed) ids.resize(Report::max_listed);
      r.self_intersection.face_pairs = ids;
      if(r.self_intersection.intersecting_pairs == 0) r.self_intersection.intersecting_pairs = 1;
    }
    r.self_intersection.passed = !any && r.triangulation_complete;
    if(!r.triangulation_complete) r.self_intersection.note = "triangulation incomplete: some triangles could not be added";
  }

  // Orientation, per component, on closed triangulations only (the precondition of is_outward_oriented).
  if(r.closed.passed && r.manifold.passed && r.triangulation_complete && CGAL::is_closed(tm))
  {
    using tri_vertex = typename boost::graph_traits<Tri_mesh>::vertex_descriptor;
    std::vector<Tri_mesh> parts(ncomp);
    std::vector<std::size_t> local(num_vertices(tm), std::numeric_limits<std::size_t>::max());
    std::vector<std::size_t> owner(num_vertices(tm), ncomp);
    for(auto f : faces(tm))
    {
      const std::size_t c = get(fcc, face_of[t2p[std::size_t(f)]]);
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
    r.orientation.evaluated = true;
    bool all = true;
    for(std::size_t c = 0; c < ncomp; ++c)
    {
      double vol = 0;
      for(auto f : faces(parts[c]))
      {
        std::array<std::array<double, 3>, 3> q;
        int k = 0;
        for(auto v : CGAL::vertices_around_face(halfedge(f, parts[c]), parts[c]))
        {
          const Point& x = parts[c].point(v);
          q[k++] = {CGAL::to_double(x.x()), CGAL::to_double(x.y()), CGAL::to_double(x.z())};
        }
        vol += (q[0][0] * (q[1][1] * q[2][2] - q[1][2] * q[2][1]) - q[0][1] * (q[1][0] * q[2][2] - q[1][2] * q[2][0]) +
                q[0][2] * (q[1][0] * q[2][1] - q[1][1] * q[2][0])) / 6.;
      }
      r.components[c].signed_volume = vol;
      r.components[c].outward = CGAL::is_closed(parts[c]) && PMP::is_outward_oriented(parts[c], CGAL::parameters::geom_traits(gt));
      if(!r.components[c].outward)
      {
        all = false;
        if(r.orientation.inward_components.size() < Report::max_listed) r.orientation.inward_components.push_back(c);
      }
    }
    r.orientation.passed = all;
  }
  else
    r.orientation.note = "not evaluated: needs a closed, manifold mesh with a complete triangulation";

  return r;
}

/// Validates with the shape-only triangulation (the form above without a deviation).
template <typename PolygonMesh, typename NamedParameters = CGAL::parameters::Default_named_parameters,
          typename = std::enable_if_t<!internal::is_triangle_deviation<NamedParameters>::value>>
Tube_mesh_validation validate_tube_mesh(const PolygonMesh& pm, std::size_t expected_components,
                                        const NamedParameters& np = CGAL::parameters::default_values())
{
  return validate_tube_mesh(pm, expected_components, internal::No_triangle_deviation(), np);
}

} // namespace CGAL_tubes

#endif // CGAL_TUBES_VALIDATION_H
