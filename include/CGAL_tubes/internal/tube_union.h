// Copyright (c) 2026 CGAL_tubes developers.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_TUBES_INTERNAL_TUBE_UNION_H
#define CGAL_TUBES_INTERNAL_TUBE_UNION_H

// The union of overlapping tubes (issue 13, item 1): where the input's own tubes overlap, the
// triangulated tube mesh intersects itself, and no mesh of one tube per branch can be free of
// intersections. CGAL resolves it exactly: `autorefine_and_remove_self_intersections` (CGAL 5.5,
// corefinement.h) splits the triangles along their intersections in an exact-construction kernel
// and keeps the faces on the boundary of the union. Closed components of that boundary that face
// inward are the walls of voids enclosed between tubes: they are removed, the outer surface is
// what users mesh volumes from. Closed components that hold no point of the input's axes are
// bubbles of folded faces, no part of the tubes: they are removed too. Rounding the exact points back to doubles can make triangles meet
// again; then the union is computed once more from vertices moved by a tiny, seeded amount.
// CGAL 5.5's choice of the faces to keep is checked against the winding number of the input, and
// where it is wrong or fails (navis_722817260: it keeps 5 small inner patches of 6, dropping the
// outer surface) the faces are chosen by that winding number, patch by patch (`unite_by_winding`).
// Where the patches it keeps touch at a vertex only (snt_AA0002, vesselvio_vesselgraph: the tube
// mesh folds there), the vertex is split and its copies moved apart (`separate_pinches`).

#include <CGAL_tubes/Tube_mesh_labels.h>
#include <CGAL_tubes/internal/self_intersection.h>

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Bbox_3.h>
#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/connected_components.h>
#include <CGAL/Polygon_mesh_processing/corefinement.h>
#include <CGAL/Polygon_mesh_processing/manifoldness.h>
#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Polygon_mesh_processing/shape_predicates.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/boost/graph/helpers.h>
#include <CGAL/boost/graph/iterator.h>
#include <CGAL/number_utils.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <exception>
#include <functional>
#include <iterator>
#include <limits>
#include <map>
#include <memory>
#include <random>
#include <set>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace CGAL_tubes {
namespace internal {

/// A triangle soup with a label per triangle: what the union reads and returns, in doubles.
struct Labelled_triangles
{
  std::vector<std::array<double, 3>> points;
  std::vector<std::array<std::size_t, 3>> triangles;
  std::vector<Tube_face_label> labels; ///< one per triangle
  /// Of an input: points of the axes its tubes are built around (sample centres and points
  /// between them; may be empty). A component of the union that holds none of them is no part
  /// of the tubes (`remove_strays`).
  std::vector<std::array<double, 3>> axis_points;
};

/// What the union did.
struct Tube_union_outcome
{
  bool united = false;                  ///< a union was found whose doubles pass the checks below
  std::size_t cavities_removed = 0;     ///< inward components removed (voids enclosed between tubes)
  double cavity_volume = 0;             ///< their total volume (positive)
  std::size_t strays_removed = 0;       ///< outward components that hold no axis point, removed (`remove_strays`)
  double stray_volume = 0;              ///< their total volume
  std::size_t perturbation_attempts = 0; ///< unions recomputed from perturbed vertices
  std::string failure;                  ///< why the last attempt was refused, when not `united`
  /// The failure is of the kinds tiny moves of the vertices can change: CGAL's refusal or
  /// exception, a non-manifold vertex, intersections and degeneracies made by rounding to
  /// doubles (not a union that faces inward).
  bool perturbation_may_help = false;
  /// Which classification of the autorefined patches gave the union: "autorefine_and_remove"
  /// (CGAL's) or "winding_number" (ours, tried when CGAL's fails; see `unite_by_winding`).
  std::string method;
  std::size_t patches = 0, patches_kept = 0; ///< of the winding-number union
  /// Vertices of the winding-number union where kept patches met at the vertex only, each copy
  /// moved apart (`separate_pinches`).
  std::size_t pinches_separated = 0;
};

using Exact_union_kernel = CGAL::Exact_predicates_exact_constructions_kernel;
using Exact_union_mesh = CGAL::Surface_mesh<Exact_union_kernel::Point_3>;
using Exact_face = Exact_union_mesh::Face_index;
using Exact_label_map = Exact_union_mesh::Property_map<Exact_face, Tube_face_label>;

/// Gives each sub-face the label of the face it was split from (corefinement visitor).
struct Label_keeping_visitor : CGAL::Polygon_mesh_processing::Corefinement::Default_visitor<Exact_union_mesh>
{
  Exact_label_map labels;
  std::shared_ptr<Tube_face_label> current = std::make_shared<Tube_face_label>(); // visitors are copied

  explicit Label_keeping_visitor(Exact_label_map l) : labels(l) {}
  void before_subface_creations(Exact_face split, Exact_union_mesh&) { *current = labels[split]; }
  void after_subface_created(Exact_face created, Exact_union_mesh&) { labels[created] = *current; }
};

/// The soup as an exact mesh with its labels, each vertex moved by `offsets` (may be empty).
inline Exact_union_mesh exact_mesh(const Labelled_triangles& in, const std::vector<std::array<double, 3>>& offsets,
                                   Exact_label_map& labels)
{
  Exact_union_mesh m;
  labels = m.add_property_map<Exact_face, Tube_face_label>("f:tube_label").first;
  for(std::size_t i = 0; i < in.points.size(); ++i)
  {
    std::array<double, 3> p = in.points[i];
    if(!offsets.empty())
      for(int k = 0; k < 3; ++k) p[k] += offsets[i][k];
    m.add_vertex(Exact_union_kernel::Point_3(p[0], p[1], p[2]));
  }
  for(std::size_t t = 0; t < in.triangles.size(); ++t)
  {
    const auto& tr = in.triangles[t];
    const Exact_face f = m.add_face(Exact_union_mesh::Vertex_index(Exact_union_mesh::size_type(tr[0])),
                                    Exact_union_mesh::Vertex_index(Exact_union_mesh::size_type(tr[1])),
                                    Exact_union_mesh::Vertex_index(Exact_union_mesh::size_type(tr[2])));
    if(f == Exact_union_mesh::null_face()) throw std::runtime_error("the triangulation is not a valid mesh");
    labels[f] = in.labels[t];
  }
  return m;
}

/*
  Removes the closed components whose volume is negative and whose bounding box lies inside that
  of a component of positive volume: on the boundary of a union, a component facing inward bounds
  a void that the other encloses. An inward component enclosed by nothing is no cavity (the union
  went wrong): it stays, counted in `unenclosed`; `outward` counts the components of positive
  volume. Returns the count and volume removed.
*/
/*
  The winding number of the closed, outward soup `in` about a point: along a ray from the point,
  each triangle the ray leaves through counts +1, each it enters through -1 (exact predicates on
  the doubles). A ray through an edge or a vertex counts wrongly, so three rays in unrelated
  directions vote.
*/
class Winding_number
{
  using K = CGAL::Exact_predicates_inexact_constructions_kernel;
  using Triangles = std::vector<K::Triangle_3>;
  using Primitive = CGAL::AABB_triangle_primitive<K, Triangles::const_iterator>;
  using Tree = CGAL::AABB_tree<CGAL::AABB_traits<K, Primitive>>;
  Triangles triangles_;
  Tree tree_;

  int along(const K::Point_3& p, const K::Vector_3& d) const
  {
    std::vector<Primitive::Id> hit;
    tree_.all_intersected_primitives(K::Ray_3(p, d), std::back_inserter(hit));
    int w = 0;
    for(const auto& t : hit)
    {
      const double s = CGAL::cross_product(t->vertex(1) - t->vertex(0), t->vertex(2) - t->vertex(0)) * d;
      w += s > 0 ? 1 : (s < 0 ? -1 : 0);
    }
    return w;
  }

public:
  explicit Winding_number(const Labelled_triangles& in)
  {
    for(const auto& t : in.triangles)
    {
      const K::Point_3 a(in.points[t[0]][0], in.points[t[0]][1], in.points[t[0]][2]);
      const K::Point_3 b(in.points[t[1]][0], in.points[t[1]][1], in.points[t[1]][2]);
      const K::Point_3 c(in.points[t[2]][0], in.points[t[2]][1], in.points[t[2]][2]);
      if(!CGAL::collinear(a, b, c)) triangles_.emplace_back(a, b, c);
    }
    tree_.insert(triangles_.begin(), triangles_.end());
    tree_.build();
  }

  int operator()(const std::array<double, 3>& q) const
  {
    const K::Point_3 p(q[0], q[1], q[2]);
    const int a = along(p, K::Vector_3(0.3141, 0.7712, 0.5537));
    const int b = along(p, K::Vector_3(-0.8305, 0.2129, 0.5147));
    if(a == b) return a;
    const int c = along(p, K::Vector_3(0.1213, -0.6447, -0.7548));
    return c == b ? b : a;
  }
};

/// The closed components of an exact union mesh: per face its component, per component its
/// signed volume and bounding box.
struct Union_components
{
  Exact_union_mesh::Property_map<Exact_face, std::size_t> of_face;
  std::size_t count = 0;
  std::vector<double> volume;
  std::vector<CGAL::Bbox_3> box;
};

/// A triangle of `m` in doubles.
inline std::array<std::array<double, 3>, 3> double_triangle(const Exact_union_mesh& m, Exact_face f)
{
  std::array<std::array<double, 3>, 3> q;
  std::size_t k = 0;
  for(auto v : CGAL::vertices_around_face(m.halfedge(f), m))
  {
    const auto& p = m.point(v);
    if(k < 3) q[k++] = {CGAL::to_double(p.x()), CGAL::to_double(p.y()), CGAL::to_double(p.z())};
  }
  return q;
}

/// Adds the property map "f:union_component" to `m` (the caller removes it).
inline Union_components union_components(Exact_union_mesh& m)
{
  namespace PMP = CGAL::Polygon_mesh_processing;
  Union_components c;
  c.of_face = m.add_property_map<Exact_face, std::size_t>("f:union_component").first;
  c.count = PMP::connected_components(m, c.of_face);
  // In doubles: a sum of lazy exact volumes over every face would build a DAG as deep as the
  // mesh is large, and the sign of a component's volume is far from rounding.
  c.volume.assign(c.count, 0.);
  c.box.assign(c.count, CGAL::Bbox_3());
  for(Exact_face f : m.faces())
  {
    const auto q = double_triangle(m, f);
    for(const auto& p : q) c.box[c.of_face[f]] += CGAL::Bbox_3(p[0], p[1], p[2], p[0], p[1], p[2]);
    c.volume[c.of_face[f]] += (q[0][0] * (q[1][1] * q[2][2] - q[1][2] * q[2][1]) -
                               q[0][1] * (q[1][0] * q[2][2] - q[1][2] * q[2][0]) +
                               q[0][2] * (q[1][0] * q[2][1] - q[1][1] * q[2][0])) / 6.;
  }
  return c;
}

inline std::pair<std::size_t, double> remove_cavities(Exact_union_mesh& m, std::size_t& unenclosed, std::size_t& outward)
{
  namespace PMP = CGAL::Polygon_mesh_processing;
  const Union_components comps = union_components(m);
  auto component = comps.of_face;
  const std::size_t n = comps.count;
  const std::vector<double>& volume = comps.volume;
  const std::vector<CGAL::Bbox_3>& box = comps.box;
  auto inside = [](const CGAL::Bbox_3& a, const CGAL::Bbox_3& b) {
    return b.xmin() <= a.xmin() && a.xmax() <= b.xmax() && b.ymin() <= a.ymin() && a.ymax() <= b.ymax() &&
           b.zmin() <= a.zmin() && a.zmax() <= b.zmax();
  };
  std::vector<std::size_t> cavities;
  double removed = 0;
  for(std::size_t c = 0; c < n; ++c)
  {
    if(volume[c] >= 0)
    {
      ++outward;
      continue;
    }
    bool enclosed = false;
    for(std::size_t d = 0; d < n && !enclosed; ++d) enclosed = volume[d] > -volume[c] && inside(box[c], box[d]);
    if(!enclosed)
    {
      ++unenclosed;
      continue;
    }
    cavities.push_back(c);
    removed -= volume[c];
  }
  if(!cavities.empty())
  {
    PMP::remove_connected_components(m, cavities, component);
    m.collect_garbage();
  }
  m.remove_property_map(component);
  return {cavities.size(), removed};
}

/// The faces of each component marked in `wanted` as a soup, in doubles (one pass over the faces).
inline std::vector<Labelled_triangles> component_soups(const Exact_union_mesh& m, const Union_components& comps,
                                                       const std::vector<char>& wanted)
{
  std::vector<Labelled_triangles> soups(comps.count);
  for(Exact_face f : m.faces())
  {
    const std::size_t c = comps.of_face[f];
    if(!wanted[c]) continue;
    Labelled_triangles& soup = soups[c];
    const std::size_t base = soup.points.size();
    for(const auto& p : double_triangle(m, f)) soup.points.push_back(p);
    soup.triangles.push_back({base, base + 1, base + 2});
  }
  return soups;
}

/// Those of `points` in `box`.
inline std::vector<std::array<double, 3>> points_in(const CGAL::Bbox_3& b, const std::vector<std::array<double, 3>>& points)
{
  std::vector<std::array<double, 3>> in;
  for(const auto& p : points)
    if(b.xmin() <= p[0] && p[0] <= b.xmax() && b.ymin() <= p[1] && p[1] <= b.ymax() && b.zmin() <= p[2] && p[2] <= b.zmax())
      in.push_back(p);
  return in;
}

/// Whether one of `candidates` lies inside the closed outward soup `component` (its winding number).
inline bool holds_a_point(const Labelled_triangles& component, const std::vector<std::array<double, 3>>& candidates)
{
  if(candidates.empty()) return false;
  const Winding_number winding(component);
  for(const auto& p : candidates)
    if(winding(p) != 0) return true;
  return false;
}

/*
  Removes the closed components of positive volume that hold none of `axis_points` (points of the
  axes the tubes are built around; none given, nothing is removed). Each component of a union of
  round cones holds the axes of its cones, so a component without an axis point is no part of the
  tubes' union: it is a bubble bounded by faces of the tube mesh that fold over one another, whose
  winding number is 1 inside (snt_AA0002's stage-1 tubes: a tetrahedron of 4 faces 0.04 from the
  surface), or such a bubble that touched the surface at a vertex only and was split off there
  (`separate_pinches`; two of 8 and 12 faces on snt_AA0002). Returns the count and volume removed.
*/
inline std::pair<std::size_t, double> remove_strays(Exact_union_mesh& m,
                                                   const std::vector<std::array<double, 3>>& axis_points)
{
  namespace PMP = CGAL::Polygon_mesh_processing;
  if(axis_points.empty()) return {0, 0.};
  Union_components comps = union_components(m);
  // Only components of positive volume with axis points in their box need their winding number.
  std::vector<std::vector<std::array<double, 3>>> candidates(comps.count);
  std::vector<char> tested(comps.count, 0);
  for(std::size_t c = 0; c < comps.count; ++c)
    if(comps.volume[c] > 0)
    {
      candidates[c] = points_in(comps.box[c], axis_points);
      tested[c] = !candidates[c].empty();
    }
  const std::vector<Labelled_triangles> soups = component_soups(m, comps, tested);
  std::vector<std::size_t> strays;
  double removed = 0;
  for(std::size_t c = 0; c < comps.count; ++c)
    if(comps.volume[c] > 0 && !holds_a_point(soups[c], candidates[c]))
    {
      strays.push_back(c);
      removed += comps.volume[c];
    }
  if(!strays.empty())
  {
    PMP::remove_connected_components(m, strays, comps.of_face);
    m.collect_garbage();
  }
  m.remove_property_map(comps.of_face);
  return {strays.size(), removed};
}

/// The exact mesh rounded to doubles, with its labels.
/*
  The union's triangles in doubles, in an order fixed by their geometry: points sorted by their
  coordinates, each triangle rotated to start at its least point index (orientation kept), the
  triangles sorted. CGAL's autorefinement creates its vertices and faces in an order that depends
  on the heap: its box intersection breaks ties between equal coordinates by box address
  (ID_FROM_BOX_ADDRESS), across the separate arrays of face and edge boxes, and where the heap puts
  them depends on which thread freed what before (furcation case 25 of bench_tubes gave one union
  in two vertex orders on two cores, and so two accuracies, the sampling going by triangle).
  Points that round to the same doubles keep CGAL's order among themselves.
*/
inline Labelled_triangles rounded(const Exact_union_mesh& m, const Exact_label_map& labels)
{
  Labelled_triangles out;
  std::vector<std::size_t> index(m.number_of_vertices() + m.number_of_removed_vertices(), 0);
  std::vector<std::array<double, 3>> points;
  for(auto v : m.vertices())
  {
    index[std::size_t(v)] = points.size();
    const auto& p = m.point(v);
    points.push_back({CGAL::to_double(p.x()), CGAL::to_double(p.y()), CGAL::to_double(p.z())});
  }
  std::vector<std::size_t> order(points.size());
  for(std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return points[a] < points[b]; });
  std::vector<std::size_t> rank(points.size());
  for(std::size_t i = 0; i < order.size(); ++i)
  {
    rank[order[i]] = i;
    out.points.push_back(points[order[i]]);
  }
  std::vector<std::pair<std::array<std::size_t, 3>, Tube_face_label>> faces;
  for(Exact_face f : m.faces())
  {
    std::array<std::size_t, 3> t;
    int k = 0;
    for(auto v : CGAL::vertices_around_face(m.halfedge(f), m)) t[k++] = rank[index[std::size_t(v)]];
    std::rotate(t.begin(), std::min_element(t.begin(), t.end()), t.end());
    faces.emplace_back(t, labels[f]);
  }
  std::stable_sort(faces.begin(), faces.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  for(const auto& f : faces)
  {
    out.triangles.push_back(f.first);
    out.labels.push_back(f.second);
  }
  return out;
}

/// Why the rounded union cannot be output as it is (empty: it can): CGAL's checks in doubles.
inline std::string rounding_defect(const Labelled_triangles& t)
{
  namespace PMP = CGAL::Polygon_mesh_processing;
  using K = CGAL::Exact_predicates_inexact_constructions_kernel;
  CGAL::Surface_mesh<K::Point_3> m;
  for(const auto& p : t.points) m.add_vertex(K::Point_3(p[0], p[1], p[2]));
  using V = CGAL::Surface_mesh<K::Point_3>::Vertex_index;
  using S = CGAL::Surface_mesh<K::Point_3>::size_type;
  for(const auto& tr : t.triangles)
    if(m.add_face(V(S(tr[0])), V(S(tr[1])), V(S(tr[2]))) == CGAL::Surface_mesh<K::Point_3>::null_face())
      return "the rounded union is not a valid mesh";
  for(auto f : m.faces())
    if(PMP::is_degenerate_triangle_face(f, m)) return "rounding to doubles made a triangle degenerate";
  if(PMP::does_self_intersect(m)) return "rounding to doubles made triangles intersect";
  return {};
}

/*
  What every union does once its faces are chosen: cavities and strays removed, checked for non-manifold
  vertices in exact arithmetic and for intersections after rounding to doubles.
*/
inline bool finish_union(Exact_union_mesh& m, const Exact_label_map& labels,
                         const std::vector<std::array<double, 3>>& axis_points, Labelled_triangles& out,
                         Tube_union_outcome& outcome)
{
  namespace PMP = CGAL::Polygon_mesh_processing;
  std::size_t unenclosed = 0, outward = 0;
  const std::pair<std::size_t, double> cavities = remove_cavities(m, unenclosed, outward);
  outcome.cavities_removed = cavities.first;
  outcome.cavity_volume = cavities.second;
  const std::pair<std::size_t, double> strays = remove_strays(m, axis_points);
  outcome.strays_removed = strays.first;
  outcome.stray_volume = strays.second;
  if(unenclosed > 0)
  {
    outcome.failure = std::to_string(unenclosed) + " component(s) of the union face inward and enclose nothing";
    if(outward == 0) outcome.failure += " (the outer surface was dropped)";
    return false;
  }
  // Closed, or no union: an open result (patches kept on one side of an intersection curve and
  // not on the other) would only fail the validation's closed, Euler and outward checks after
  // the rounding, with the cause lost; refused here, the next method is tried.
  std::size_t border = 0;
  for(auto h : m.halfedges()) border += std::size_t(m.is_border(h));
  if(border > 0)
  {
    outcome.failure = "the union is not closed (" + std::to_string(border) + " border edge(s))";
    return false;
  }
  std::vector<Exact_union_mesh::Halfedge_index> pinched;
  PMP::non_manifold_vertices(m, std::back_inserter(pinched));
  if(!pinched.empty())
  {
    outcome.failure = std::to_string(pinched.size()) + " non-manifold vertex umbrella(s) in the union";
    outcome.perturbation_may_help = true;
    return false;
  }
  out = rounded(m, labels);
  outcome.failure = rounding_defect(out);
  outcome.perturbation_may_help = !outcome.failure.empty();
  return outcome.failure.empty();
}

/// One attempt of CGAL's union: the soup with its vertices moved by `offsets` (may be empty).
inline bool unite_once(const Labelled_triangles& in, const std::vector<std::array<double, 3>>& offsets,
                       Labelled_triangles& out, Tube_union_outcome& outcome)
{
  namespace PMP = CGAL::Polygon_mesh_processing;
  Exact_label_map labels;
  Exact_union_mesh m = exact_mesh(in, offsets, labels);
  bool fixed = false;
  try
  {
    outcome.method = "autorefine_and_remove";
    fixed = PMP::experimental::autorefine_and_remove_self_intersections(
      m, CGAL::parameters::visitor(Label_keeping_visitor(labels)));
  }
  catch(const std::exception& e)
  {
    outcome.failure = std::string("autorefinement threw: ") + e.what();
    outcome.perturbation_may_help = true;
    return false;
  }
  if(!fixed)
  {
    outcome.failure = "CGAL could not remove every self-intersection (non-manifold configuration)";
    outcome.perturbation_may_help = true; // coincidences of the input can cause it
    return false;
  }
  return finish_union(m, labels, in.axis_points, out, outcome);
}

/// Offsets of `scale(p) * relative` in seeded random directions, one per point.
inline std::vector<std::array<double, 3>> perturbation(const Labelled_triangles& in,
                                                       const std::function<double(const std::array<double, 3>&)>& scale,
                                                       double relative, unsigned seed)
{
  std::mt19937 random(seed);
  std::normal_distribution<double> normal;
  std::vector<std::array<double, 3>> offsets;
  offsets.reserve(in.points.size());
  for(const auto& p : in.points)
  {
    std::array<double, 3> d{normal(random), normal(random), normal(random)};
    const double n = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    const double s = n > 0 ? relative * scale(p) / n : 0;
    for(double& x : d) x *= s;
    offsets.push_back(d);
  }
  return offsets;
}

/// Per patch (faces between intersection curves), its largest face: the one whose sides are
/// sampled, as the farthest from other surfaces a face of the patch is likely to be.
struct Patch_sample
{
  double area = -1;
  std::array<double, 3> centroid{}, unit_normal{};
};

/// Area, centroid and unit normal of a triangle, in doubles.
inline Patch_sample triangle_sample(const std::array<double, 3>& a, const std::array<double, 3>& b,
                                    const std::array<double, 3>& c)
{
  std::array<double, 3> u, w;
  Patch_sample s;
  for(std::size_t i = 0; i < 3; ++i)
  {
    u[i] = b[i] - a[i];
    w[i] = c[i] - a[i];
    s.centroid[i] = (a[i] + b[i] + c[i]) / 3;
  }
  const std::array<double, 3> n{u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]};
  const double len = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
  s.area = len / 2;
  for(std::size_t i = 0; i < 3; ++i) s.unit_normal[i] = len > 0 ? n[i] / len : 0;
  return s;
}

inline std::vector<Patch_sample> patch_samples(const Exact_union_mesh& m,
                                               const Exact_union_mesh::Property_map<Exact_face, std::size_t>& patch,
                                               std::size_t n)
{
  std::vector<Patch_sample> sample(n);
  for(Exact_face f : m.faces())
  {
    std::array<std::array<double, 3>, 3> q;
    std::size_t k = 0;
    for(auto v : CGAL::vertices_around_face(m.halfedge(f), m))
    {
      const auto& p = m.point(v);
      q[k++] = {CGAL::to_double(p.x()), CGAL::to_double(p.y()), CGAL::to_double(p.z())};
    }
    const Patch_sample s = triangle_sample(q[0], q[1], q[2]);
    if(s.area > sample[patch[f]].area) sample[patch[f]] = s;
  }
  return sample;
}

/// Whether the input winds 0 times about the outer side of a face (area `area`, centroid and
/// unit normal given) and once about its inner side: the face is on the union's boundary.
inline bool on_union_boundary(const Winding_number& winding, double area, const std::array<double, 3>& centroid,
                              const std::array<double, 3>& unit_normal)
{
  const double off = 1e-3 * std::sqrt(area); // well within the face's own neighbourhood
  std::array<double, 3> outer, inner;
  for(std::size_t i = 0; i < 3; ++i)
  {
    outer[i] = centroid[i] + off * unit_normal[i];
    inner[i] = centroid[i] - off * unit_normal[i];
  }
  return winding(outer) == 0 && winding(inner) == 1;
}

/*
  The number of connected components of a union whose largest face is not on the union's
  boundary by the winding number of the input: CGAL's classification keeps components that no
  intersection touches, such as a tube wholly inside another.
*/
inline std::size_t misplaced_components(const Labelled_triangles& u, const Winding_number& winding)
{
  std::vector<std::size_t> parent(u.points.size());
  for(std::size_t i = 0; i < parent.size(); ++i) parent[i] = i;
  std::function<std::size_t(std::size_t)> root = [&](std::size_t i) { return parent[i] == i ? i : parent[i] = root(parent[i]); };
  for(const auto& t : u.triangles)
    for(std::size_t k = 1; k < 3; ++k) parent[root(t[k])] = root(t[0]);
  std::map<std::size_t, Patch_sample> largest;
  for(const auto& t : u.triangles)
  {
    const Patch_sample s = triangle_sample(u.points[t[0]], u.points[t[1]], u.points[t[2]]);
    Patch_sample& l = largest[root(t[0])];
    if(s.area > l.area) l = s;
  }
  std::size_t misplaced = 0;
  for(const auto& c : largest) misplaced += !on_union_boundary(winding, c.second.area, c.second.centroid, c.second.unit_normal);
  return misplaced;
}

/// What CGAL's soup orienter found in the kept faces: edges of more than two faces or of two
/// faces of one orientation (not a closed surface), and the vertices it split.
struct Kept_soup_visitor : CGAL::Polygon_mesh_processing::Default_orientation_visitor
{
  std::shared_ptr<std::size_t> bad_edges = std::make_shared<std::size_t>(0), reversed = std::make_shared<std::size_t>(0);
  std::shared_ptr<std::vector<std::pair<std::size_t, std::size_t>>> copies =
    std::make_shared<std::vector<std::pair<std::size_t, std::size_t>>>(); // (vertex, its new copy)

  void non_manifold_edge(std::size_t, std::size_t, std::size_t) { ++*bad_edges; }
  void polygon_orientation_reversed(std::size_t) { ++*reversed; }
  void duplicated_vertex(std::size_t v, std::size_t copy) { copies->emplace_back(v, copy); }
};

/// The bounding box of the faces around `v`.
inline CGAL::Bbox_3 fan_box(const Exact_union_mesh& m, Exact_union_mesh::Vertex_index v)
{
  CGAL::Bbox_3 box;
  for(auto h : CGAL::halfedges_around_target(m.halfedge(v), m)) box += m.point(m.source(h)).bbox();
  return box;
}

/// Candidate places for a copy of a split vertex, nearest first: a small step along each of its
/// own edges (its faces on that edge keep their planes) or against the sum of its faces' normals.
inline std::vector<Exact_union_kernel::Point_3> pinch_moves(const Exact_union_mesh& m, Exact_union_mesh::Vertex_index v)
{
  using P = Exact_union_kernel::Point_3;
  const P& p = m.point(v);
  std::vector<P> moves;
  Exact_union_kernel::Vector_3 normal(0, 0, 0);
  double shortest = std::numeric_limits<double>::infinity();
  for(auto h : CGAL::halfedges_around_target(m.halfedge(v), m))
  {
    const P& a = m.point(m.source(h));
    shortest = std::min(shortest, std::sqrt(CGAL::to_double(CGAL::squared_distance(p, a))));
    if(!m.is_border(h)) normal = normal + CGAL::normal(p, m.point(m.target(m.next(h))), m.point(m.source(h)));
  }
  const double len = std::sqrt(CGAL::to_double(normal.squared_length()));
  for(double t : {1e-4, 1e-3, 1e-2})
  {
    for(auto h : CGAL::halfedges_around_target(m.halfedge(v), m))
      moves.push_back(p + (m.point(m.source(h)) - p) * t); // exact: on the edge itself
    if(len > 0) moves.push_back(p - normal * (t * shortest / len));
  }
  return moves;
}

/*
  Moves the copies of the split vertices apart. Where the winding number is 1 on one side of two
  umbrellas that touch at one vertex only (snt_AA0002, vesselvio_vesselgraph: the tube mesh
  folds there, the faces around the vertex crossing each other along curves from it), the
  union is pinched there; split, the copies coincide and their faces would touch. Every copy
  but the first is moved to the first of `pinch_moves` after which no face near the vertex
  intersects another or is degenerate (CGAL's exact predicates on the faces whose boxes meet
  the umbrellas'). The rounded mesh is checked again as every union is. False when some copy
  has no such place.
*/
inline bool separate_pinches(Exact_union_mesh& m, const std::vector<std::vector<Exact_union_mesh::Vertex_index>>& groups)
{
  namespace PMP = CGAL::Polygon_mesh_processing;
  std::set<Exact_union_mesh::Vertex_index> pending; // copies still where their vertex is
  for(const auto& group : groups) pending.insert(std::next(group.begin()), group.end());
  for(const auto& group : groups)
  {
    CGAL::Bbox_3 box;
    for(auto v : group) box += fan_box(m, v);
    const double margin = std::max({box.xmax() - box.xmin(), box.ymax() - box.ymin(), box.zmax() - box.zmin()});
    const CGAL::Bbox_3 near(box.xmin() - margin, box.ymin() - margin, box.zmin() - margin, box.xmax() + margin,
                            box.ymax() + margin, box.zmax() + margin);
    std::vector<Exact_face> local;
    for(Exact_face f : m.faces())
    {
      CGAL::Bbox_3 fb;
      for(auto x : CGAL::vertices_around_face(m.halfedge(f), m)) fb += m.point(x).bbox();
      if(CGAL::do_overlap(fb, near)) local.push_back(f);
    }
    for(std::size_t k = 1; k < group.size(); ++k)
    {
      pending.erase(group[k]);
      std::set<Exact_face> unmoved; // they still touch their first copies: not checked yet
      for(auto v : pending)
        for(auto f : CGAL::faces_around_target(m.halfedge(v), m)) unmoved.insert(f);
      std::vector<Exact_face> checked;
      for(Exact_face f : local)
        if(!unmoved.count(f)) checked.push_back(f);
      const Exact_union_kernel::Point_3 origin = m.point(group[k]);
      bool placed = false;
      for(const auto& q : pinch_moves(m, group[k]))
      {
        m.point(group[k]) = q;
        bool degenerate = false;
        for(auto f : CGAL::faces_around_target(m.halfedge(group[k]), m))
          degenerate = degenerate || (f != Exact_union_mesh::null_face() && PMP::is_degenerate_triangle_face(f, m));
        if((placed = !degenerate && !PMP::does_self_intersect(checked, m))) break;
      }
      if(!placed)
      {
        m.point(group[k]) = origin;
        return false;
      }
    }
  }
  return true;
}

/*
  The kept faces of the autorefined mesh as an exact mesh, the copies of each intersection
  point (autorefinement gives every patch its own) merged into one vertex. Vertices where kept
  patches meet at the vertex only are split by CGAL's soup orienter (`orient_polygon_soup`,
  which must reverse no face and find no edge of more than two faces) and their copies moved
  apart (`separate_pinches`, counted in `pinches`). False, with `why`, when the kept faces do
  not form a closed surface or a copy cannot be moved.
*/
inline bool kept_faces_mesh(const Exact_union_mesh& m, const Exact_label_map& labels,
                            const std::function<bool(Exact_face)>& keep, Exact_union_mesh& out,
                            Exact_label_map& out_labels, std::size_t& pinches, std::string& why)
{
  namespace PMP = CGAL::Polygon_mesh_processing;
  std::map<Exact_union_kernel::Point_3, std::size_t> index; // exact comparison: copies coincide exactly
  std::vector<Exact_union_kernel::Point_3> points;
  std::vector<std::vector<std::size_t>> triangles;
  std::vector<Tube_face_label> face_labels;
  std::map<std::size_t, std::vector<Exact_union_mesh::Vertex_index>> pinched; // vertex: its copies
  for(Exact_face f : m.faces())
  {
    if(!keep(f)) continue;
    std::vector<std::size_t> t;
    for(auto v : CGAL::vertices_around_face(m.halfedge(f), m))
    {
      const auto inserted = index.emplace(m.point(v), points.size());
      if(inserted.second) points.push_back(m.point(v));
      t.push_back(inserted.first->second);
    }
    triangles.push_back(t);
    face_labels.push_back(labels[f]);
  }
  if(!PMP::is_polygon_soup_a_polygon_mesh(triangles))
  {
    Kept_soup_visitor visitor;
    PMP::orient_polygon_soup(points, triangles, CGAL::parameters::visitor(visitor));
    if(*visitor.bad_edges > 0 || *visitor.reversed > 0)
    {
      why = "the patches on the union's boundary do not form a closed surface (" + std::to_string(*visitor.bad_edges) +
            " edge(s) of more than two faces or of two faces of one orientation)";
      return false;
    }
    for(const auto& c : *visitor.copies) pinched[c.first].push_back(Exact_union_mesh::Vertex_index(Exact_union_mesh::size_type(c.second)));
  }
  out_labels = out.add_property_map<Exact_face, Tube_face_label>("f:tube_label").first;
  for(const auto& p : points) out.add_vertex(p);
  using V = Exact_union_mesh::Vertex_index;
  using S = Exact_union_mesh::size_type;
  for(std::size_t t = 0; t < triangles.size(); ++t)
  {
    const Exact_face f = out.add_face(V(S(triangles[t][0])), V(S(triangles[t][1])), V(S(triangles[t][2])));
    if(f == Exact_union_mesh::null_face())
    {
      why = "the patches on the union's boundary do not form a manifold mesh";
      return false;
    }
    out_labels[f] = face_labels[t];
  }
  std::vector<std::vector<Exact_union_mesh::Vertex_index>> groups;
  for(const auto& p : pinched)
  {
    groups.push_back({Exact_union_mesh::Vertex_index(Exact_union_mesh::size_type(p.first))});
    groups.back().insert(groups.back().end(), p.second.begin(), p.second.end());
  }
  pinches = groups.size();
  if(!separate_pinches(out, groups))
  {
    why = "the copies of a vertex where kept patches touch could not be moved apart without intersections";
    return false;
  }
  return true;
}

/*
  The union by our own classification, for where CGAL's fails (issue 13; on navis_722817260 CGAL
  5.5 keeps 8 inward faces): `experimental::autorefine` splits the triangles exactly along their
  intersection curves; each patch, a connected set of faces between those curves, lies wholly
  inside or outside the other tubes, so the winding number of the input about a point just off
  its largest face decides it: a patch is on the union's boundary when the input winds 0 times
  about its outer side and once about its inner side.
*/
inline bool unite_by_winding(const Labelled_triangles& in, const Winding_number& winding, Labelled_triangles& out,
                             Tube_union_outcome& outcome)
{
  namespace PMP = CGAL::Polygon_mesh_processing;
  outcome.method = "winding_number";
  Exact_label_map labels;
  Exact_union_mesh m = exact_mesh(in, {}, labels);
  auto curve = m.add_property_map<Exact_union_mesh::Edge_index, bool>("e:intersection", false).first;
  try
  {
    PMP::experimental::autorefine(m, CGAL::parameters::visitor(Label_keeping_visitor(labels)).edge_is_constrained_map(curve));
  }
  catch(const std::exception& e)
  {
    outcome.failure = std::string("autorefinement threw: ") + e.what();
    return false;
  }
  auto patch = m.add_property_map<Exact_face, std::size_t>("f:patch").first;
  outcome.patches = PMP::connected_components(m, patch, CGAL::parameters::edge_is_constrained_map(curve));
  const std::vector<Patch_sample> sample = patch_samples(m, patch, outcome.patches);
  std::vector<char> kept(outcome.patches, 0);
  for(std::size_t c = 0; c < outcome.patches; ++c)
  {
    kept[c] = on_union_boundary(winding, sample[c].area, sample[c].centroid, sample[c].unit_normal);
    outcome.patches_kept += std::size_t(kept[c]);
  }
  Exact_union_mesh u;
  Exact_label_map u_labels;
  if(!kept_faces_mesh(m, labels, [&](Exact_face f) { return kept[patch[f]] != 0; }, u, u_labels,
                      outcome.pinches_separated, outcome.failure))
    return false;
  return finish_union(u, u_labels, in.axis_points, out, outcome);
}

/*
  The union of the volumes a closed, outward, self-intersecting triangle soup bounds, as a
  triangle soup whose labels are those of the triangles each new one was split from: first from
  the points as they are, then, while the failure is of a kind tiny moves can change, up to
  `attempts` times from points moved by `relative` times `scale(p)` (the local tube radius) in
  directions drawn from `seed` (on snt_AA0002, where CGAL drops the outer surface, moving the
  vertices by 1e-6 did not change the result: such failures are not retried). `out` holds the last
  attempt's result; it is a union only when `united` (the pipeline validates it again anyway).
*/
inline Tube_union_outcome unite_triangles(const Labelled_triangles& in, Labelled_triangles& out,
                                          const std::function<double(const std::array<double, 3>&)>& scale,
                                          unsigned seed, std::size_t attempts = 3, double relative = 1e-7)
{
  Tube_union_outcome outcome;
  outcome.united = unite_once(in, {}, out, outcome);
  for(std::size_t a = 0; a < attempts && !outcome.united && outcome.perturbation_may_help; ++a)
  {
    ++outcome.perturbation_attempts;
    outcome.perturbation_may_help = false;
    outcome.united = unite_once(in, perturbation(in, scale, relative, seed + unsigned(a)), out, outcome);
  }
  // CGAL's union is tried first so that every union it found before stays the same; it is
  // checked against the winding number of the input, and ours replaces it where it is wrong.
  const Winding_number winding(in);
  std::size_t misplaced = 0;
  if(outcome.united && (misplaced = misplaced_components(out, winding)) == 0) return outcome;
  if(misplaced > 0) outcome.failure = std::to_string(misplaced) + " component(s) of CGAL's union are not on its boundary";
  Tube_union_outcome own;
  own.perturbation_attempts = outcome.perturbation_attempts;
  own.united = unite_by_winding(in, winding, out, own);
  if(!own.united) own.failure = outcome.failure + "; with the winding-number classification: " + own.failure;
  return own;
}

} // namespace internal
} // namespace CGAL_tubes

#endif // CGAL_TUBES_INTERNAL_TUBE_UNION_H
