// Copyright (c) 2026 CGAL_tubes developers.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_TUBES_TUBE_MESH_VALIDATION_H
#define CGAL_TUBES_TUBE_MESH_VALIDATION_H

// The report of `validate_tube_mesh()` (validation.h), on its own so that code which fills or
// reads it (the pipeline, the CLI, the checks in internal/validation_checks.h) need not include
// the algorithm.

#include <CGAL_tubes/internal/json.h>

#include <cstddef>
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
  and `passed == false`, with the reason in `note`. A check that does not apply to the mesh
  validated (degree 3 on a triangle mesh: the union of overlapping tubes) has
  `applicable == false`, `evaluated == false` and `passed == true`, with the reason in `note`.
*/
struct Tube_mesh_validation
{
  static constexpr std::size_t max_listed = 20;

  /// Common part of every check.
  struct Check
  {
    bool passed = false;
    bool evaluated = false;
    bool applicable = true;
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
  /// The genus of every component: as expected (`expected_genera`, one per tree of the
  /// centerline: its cycle rank; all 0 for a forest), compared as multisets since components are
  /// numbered by the mesh, trees by the graph. For a union, whose genus is not predicted
  /// (`genus_predicted == false`), each component must be a closed orientable surface (even chi <= 2).
  struct Euler_check : Check
  {
    long long euler_characteristic = 0;
    std::vector<long long> expected_genera; ///< sorted
    long long genus = 0, expected_genus = 0; ///< sums over the components, over the trees
    bool genus_predicted = true;
  };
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
  Euler_check euler;                  ///< V - E + F == 2 - 2 g, g the expected genus of each component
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
    write_json(w);
  }

  /// Writes the report as one JSON object at the writer's position (see above).
  void write_json(internal::Json_writer& w) const
  {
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
      if(!c.applicable) w.member("applicable", false);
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
    if(euler.genus_predicted)
    {
      w.member("expected", expected_euler_characteristic());
      w.member("genus", euler.genus);
      w.member("expected_genus", euler.expected_genus);
      w.member("expected_genera", euler.expected_genera);
    }
    else
    {
      w.member("genus_predicted", false);
      w.member("genus", euler.genus);
    }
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

  /// V - E + F the expected genera give: the sum of 2 - 2 g over the trees.
  long long expected_euler_characteristic() const
  {
    return 2 * (long long)euler.expected_genera.size() - 2 * euler.expected_genus;
  }

  /// Returns a few human-readable lines: the counts, then one line per failed check.
  std::string summary() const
  {
    std::ostringstream s;
    s << (vertex_degree.applicable ? "simplex mesh: " : "triangle mesh: ") << number_of_vertices << " vertices, "
      << number_of_edges << " edges, " << number_of_faces << " faces, " << components.size() << " component(s)";
    if(!euler.genus_predicted)
    {
      s << ", genus";
      for(const Component& c : components) s << ' ' << c.genus;
    }
    s << '\n';
    s << "triangulation: " << triangulation_faces << " triangles"
      << (triangulation_complete ? "" : " (incomplete)") << ", min angle " << min_triangle_angle << " deg\n";
    if(euler.genus != 0 || euler.expected_genus != 0)
      s << "genus: " << euler.genus << " (expected " << euler.expected_genus << ", the cycle rank of the graph)\n";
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
      if(euler.genus_predicted)
      {
        std::ostringstream genera;
        for(std::size_t c = 0; c < components.size() && c < max_listed; ++c) genera << (c ? " " : "") << components[c].genus;
        std::ostringstream expected;
        for(std::size_t c = 0; c < euler.expected_genera.size() && c < max_listed; ++c)
          expected << (c ? " " : "") << euler.expected_genera[c];
        line(euler, "euler_characteristic", "V - E + F = " + std::to_string(euler.euler_characteristic) + " (expected " +
                                              std::to_string(expected_euler_characteristic()) + "), genus " +
                                              std::to_string(euler.genus) + " (expected " +
                                              std::to_string(euler.expected_genus) + "); component genera: " +
                                              genera.str() + "; expected: " + expected.str());
      }
      else
      {
        std::vector<std::size_t> bad; // not a closed orientable surface: odd chi or chi > 2
        for(std::size_t c = 0; c < components.size() && bad.size() < max_listed; ++c)
          if(components[c].euler_characteristic % 2 != 0 || components[c].euler_characteristic > 2) bad.push_back(c);
        line(euler, "euler_characteristic", "V - E + F = " + std::to_string(euler.euler_characteristic) + ", genus " +
                                              std::to_string(euler.genus) + " (not predicted: a union)" +
                                              (bad.empty() ? "" : "; components not closed orientable surfaces: " + list(bad)));
      }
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

/*!
  \brief Whether the output represents the input: every sample centre of the input centerline
  (before thinning) must lie inside the closed output, or outside it by at most `tolerance` times
  its local radius (the largest radius of the balls along its link, end nodes included, closer to
  its own than twice the sum of their radii). Centres are tested, not the balls' surfaces: a centre lies a whole radius
  inside the ideal surface, deeper than any approximation of it, and the centres of tiny leaves
  that thinning removes inside a parent (paper 3.1) still lie inside the parent.
  `Tube_meshing_status::MISSES_INPUT` when it fails.
*/
struct Tube_representation_check
{
  static constexpr std::size_t max_listed = 20;
  /// An input sample whose centre lies outside the output beyond the tolerance.
  struct Missed_sample
  {
    std::size_t vertex = 0;         ///< index of the sample in the input graph
    double x = 0, y = 0, z = 0;     ///< its centre
    double radius = 0;              ///< its radius
    double outside = 0;             ///< distance from the centre to the output (it lies outside)
    double outside_rel = 0;         ///< `outside` / the sample's local radius
  };
  bool evaluated = false;  ///< false when not run (another check failed first, or turned off)
  bool passed = true;
  double tolerance = 0;                ///< the one used (`Tube_meshing_parameters::representation_tolerance`)
  std::size_t samples_checked = 0;     ///< every sample of the input: nodes and intermediate samples
  std::size_t samples_outside = 0;     ///< centres outside the output at all
  std::size_t samples_missed = 0;      ///< of those, beyond the tolerance
  double max_outside_rel = 0;          ///< the largest `outside_rel` (0 when every centre is inside)
  std::vector<Missed_sample> missed;   ///< the worst `max_listed` missed samples, worst first
  std::string note;

  void write_json(internal::Json_writer& w) const
  {
    w.begin_object();
    w.member("evaluated", evaluated);
    w.member("passed", passed);
    w.member("tolerance", tolerance);
    w.member("samples_checked", samples_checked);
    w.member("samples_outside", samples_outside);
    w.member("samples_missed", samples_missed);
    w.member("max_outside_rel", max_outside_rel);
    w.key("missed");
    w.begin_array();
    for(const Missed_sample& m : missed)
    {
      w.begin_object();
      w.member("vertex", m.vertex);
      w.key("position");
      w.begin_array();
      w.value(m.x);
      w.value(m.y);
      w.value(m.z);
      w.end_array();
      w.member("radius", m.radius);
      w.member("outside", m.outside);
      w.member("outside_rel", m.outside_rel);
      w.end_object();
    }
    w.end_array();
    if(!note.empty()) w.member("note", note);
    w.end_object();
  }
};

} // namespace CGAL_tubes

#endif // CGAL_TUBES_TUBE_MESH_VALIDATION_H
