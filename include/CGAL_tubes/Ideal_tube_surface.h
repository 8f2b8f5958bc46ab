// Copyright (c) 2026 CGAL_tubes developers.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_TUBES_IDEAL_TUBE_SURFACE_H
#define CGAL_TUBES_IDEAL_TUBE_SURFACE_H

// The reference surface for centerline input (DESIGN section 7): the boundary of the union of the
// round cones between consecutive samples of every link. Stage 2's external force pulls towards it
// (DESIGN section 5) and the accuracy metrics measure against it.

// Centerline_topology.h uses boost::vertex_index without including it (reported to the lead).
#include <boost/graph/properties.hpp>
#include <CGAL_tubes/Centerline_topology.h>
#include <CGAL_tubes/internal/parallel_for.h>
#include <CGAL_tubes/internal/point_conversion.h>
#include <CGAL_tubes/internal/round_cone.h>

#include <CGAL/Bbox_3.h>
#include <CGAL/number_utils.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <numeric>
#include <random>
#include <type_traits>
#include <utility>
#include <vector>

namespace CGAL_tubes {

namespace internal {

/*
  A bounding-volume hierarchy over the cones' boxes, with the maximal radius per node. It supports
  the one query CGAL's AABB_tree does not: the minimum of a *signed* distance. A box gives a lower
  bound of the signed distance of every cone in it: the distance to the box when the point is
  outside it (the cones lie in the box), else minus the smaller of the largest radius in it (no
  point is deeper in a cone than its largest ball) and the distance to the box's boundary (a ball
  inside a cone is inside the box). Nodes whose bound is not below the best value found are pruned,
  so a far-away point still gets the exact minimum.
*/
class Cone_hierarchy
{
public:
  void build(const std::vector<Round_cone>& cones)
  {
    nodes_.clear();
    order_.resize(cones.size());
    std::iota(order_.begin(), order_.end(), std::size_t(0));
    boxes_.resize(cones.size());
    centres_.resize(cones.size());
    for(std::size_t i = 0; i < cones.size(); ++i)
    {
      boxes_[i] = cones[i].bbox();
      for(int k = 0; k < 3; ++k) centres_[i][k] = 0.5 * (boxes_[i][k] + boxes_[i][k + 3]);
    }
    if(!cones.empty()) build_node(cones, 0, cones.size());
  }

  /// Every cone (the default filter of `nearest()` and `cones_within()`).
  struct Any_cone
  {
    bool operator()(std::size_t) const { return true; }
  };

  /// Index of the cone of minimal signed distance at p among those `allowed` accepts (none if
  /// there is none) and that distance. The bounds of a box hold for any subset of its cones.
  template <typename Allowed = Any_cone>
  std::pair<std::size_t, double> nearest(const std::vector<Round_cone>& cones, const Vec3d& p,
                                         const Allowed& allowed = Allowed()) const
  {
    std::size_t best_i = std::numeric_limits<std::size_t>::max();
    double best = std::numeric_limits<double>::infinity();
    if(nodes_.empty()) return {best_i, best};
    // A fixed stack: the tree is balanced (median splits), so its depth is about log2(n / 4) and a
    // depth-first walk holds at most one pending sibling per level. No allocation per query.
    std::array<std::pair<std::size_t, double>, 2 * max_depth + 2> stack;
    std::size_t top = 0;
    stack[top++] = {0, lower_bound(nodes_[0], p)};
    while(top > 0)
    {
      const auto [n, lb] = stack[--top];
      if(lb >= best) continue;
      const Node& node = nodes_[n];
      if(node.leaf)
      {
        for(std::size_t k = node.first; k < node.last; ++k)
        {
          const std::size_t i = order_[k];
          if(!allowed(i)) continue;
          const double sd = cones[i].signed_distance(p);
          if(sd < best || (sd == best && i < best_i)) { best = sd; best_i = i; }
        }
        continue;
      }
      const double l0 = lower_bound(nodes_[node.first], p), l1 = lower_bound(nodes_[node.last], p);
      // Push the farther child first so the nearer one is explored first (tightens `best` early).
      if(l0 <= l1) { stack[top++] = {node.last, l1}; stack[top++] = {node.first, l0}; }
      else { stack[top++] = {node.first, l0}; stack[top++] = {node.last, l1}; }
    }
    return {best_i, best};
  }

  /// True if some cone j with lower bound <= bound satisfies pred(j); stops at the first.
  template <typename Pred>
  bool any_near(const Vec3d& p, double bound, const Pred& pred) const
  {
    if(nodes_.empty()) return false;
    std::vector<std::size_t> stack{0};
    while(!stack.empty())
    {
      const Node& node = nodes_[stack.back()];
      stack.pop_back();
      if(lower_bound(node, p) > bound) continue;
      if(node.leaf)
      {
        for(std::size_t k = node.first; k < node.last; ++k)
          if(pred(order_[k])) return true;
        continue;
      }
      stack.push_back(node.first);
      stack.push_back(node.last);
    }
    return false;
  }

  /// Appends to `out` the cones `allowed` accepts whose signed distance at p is at most `bound`, in index order.
  template <typename Allowed = Any_cone>
  void cones_within(const std::vector<Round_cone>& cones, const Vec3d& p, double bound,
                    std::vector<std::size_t>& out, const Allowed& allowed = Allowed()) const
  {
    const std::size_t first = out.size();
    if(nodes_.empty()) return;
    std::vector<std::size_t> stack{0};
    while(!stack.empty())
    {
      const Node& node = nodes_[stack.back()];
      stack.pop_back();
      if(lower_bound(node, p) > bound) continue;
      if(node.leaf)
      {
        for(std::size_t k = node.first; k < node.last; ++k)
          if(allowed(order_[k]) && cones[order_[k]].signed_distance(p) <= bound) out.push_back(order_[k]);
        continue;
      }
      stack.push_back(node.first);
      stack.push_back(node.last);
    }
    std::sort(out.begin() + long(first), out.end());
  }

private:
  // Median splits halve the count: depth <= log2(n) + 1, far below this for any feasible n.
  static constexpr std::size_t max_depth = 64;
  struct Node
  {
    std::array<double, 6> box;
    double r_max = 0;
    bool leaf = false;
    std::size_t first = 0, last = 0; // leaf: range in order_; inner: children indices
  };
  std::vector<Node> nodes_;
  std::vector<std::size_t> order_;
  std::vector<std::array<double, 6>> boxes_;
  std::vector<Vec3d> centres_;

  static double lower_bound(const Node& n, const Vec3d& p)
  {
    double d2 = 0;
    for(int k = 0; k < 3; ++k)
    {
      const double lo = n.box[k] - p[k], hi = p[k] - n.box[k + 3];
      const double e = std::max(0., std::max(lo, hi));
      d2 += e * e;
    }
    if(d2 > 0) return std::sqrt(d2);
    // Inside the box: no cone in it holds a ball around p larger than the box does.
    double inner = n.r_max;
    for(int k = 0; k < 3; ++k) inner = std::min(inner, std::min(p[k] - n.box[k], n.box[k + 3] - p[k]));
    return -inner;
  }

  std::size_t build_node(const std::vector<Round_cone>& cones, std::size_t first, std::size_t last)
  {
    const std::size_t id = nodes_.size();
    nodes_.emplace_back();
    Node node;
    node.box = {std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
                std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity(),
                -std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()};
    std::array<double, 6> cbox = node.box;
    for(std::size_t k = first; k < last; ++k)
    {
      const std::size_t i = order_[k];
      for(int j = 0; j < 3; ++j)
      {
        node.box[j] = std::min(node.box[j], boxes_[i][j]);
        node.box[j + 3] = std::max(node.box[j + 3], boxes_[i][j + 3]);
        cbox[j] = std::min(cbox[j], centres_[i][j]);
        cbox[j + 3] = std::max(cbox[j + 3], centres_[i][j]);
      }
      node.r_max = std::max(node.r_max, cones[i].r_max);
    }
    if(last - first <= 4)
    {
      node.leaf = true;
      node.first = first;
      node.last = last;
      nodes_[id] = node;
      return id;
    }
    // Median split along the longest extent of the centres.
    int axis = 0;
    for(int j = 1; j < 3; ++j)
      if(cbox[j + 3] - cbox[j] > cbox[axis + 3] - cbox[axis]) axis = j;
    const std::size_t mid = first + (last - first) / 2;
    std::nth_element(order_.begin() + first, order_.begin() + mid, order_.begin() + last,
                     [&](std::size_t x, std::size_t y) {
                       return centres_[x][axis] < centres_[y][axis] ||
                              (centres_[x][axis] == centres_[y][axis] && x < y);
                     });
    node.leaf = false;
    node.first = build_node(cones, first, mid);
    node.last = build_node(cones, mid, last);
    nodes_[id] = node;
    return id;
  }
};

/*
  A subset of the cones of an ideal surface, as sorted cone indices: what one tube of an
  overlapping input is refined towards (its own link and its end junctions, see
  `link_cone_groups()` in internal/tube_overlap.h), so that it keeps its own round shape where
  another tube runs through it and the union step resolves the overlap afterwards.
*/
struct Cone_subset
{
  const std::vector<std::size_t>* cones = nullptr; ///< sorted; null: every cone
  bool operator()(std::size_t i) const { return !cones || std::binary_search(cones->begin(), cones->end(), i); }
};

/// Per polygon of a mesh, the cones its points are pulled to: `groups[of_polygon[f]]` (sorted
/// cone indices); a polygon beyond `of_polygon`, or of group `none`, sees every cone.
struct Polygon_cone_groups
{
  static constexpr std::size_t none = std::numeric_limits<std::size_t>::max();
  std::vector<std::vector<std::size_t>> groups;
  std::vector<std::size_t> of_polygon;
  Cone_subset of(std::size_t f) const
  {
    if(f >= of_polygon.size() || of_polygon[f] >= groups.size()) return Cone_subset();
    return Cone_subset{&groups[of_polygon[f]]};
  }
};

} // namespace internal

/*!
  \brief Computes distances to the ideal surface of a centerline: the boundary of the union of the
  round cones (convex hull of the two spheres at consecutive samples) of every link chain, plus one
  sphere per node without links (DESIGN section 7).

  The signed distance of the union is the minimum of the exact per-cone signed distances (negative
  inside). It is exact outside the union and on its boundary; inside, it is minus the depth in the
  deepest single cone, which can underestimate the depth in the union where cones overlap (only the
  interior of joints is affected; the zero level set is exact). Queries use a bounding-volume hierarchy with a signed lower bound per box, so each
  query examines only nearby cones and remains exact for far-away points.

  \tparam Kernel a CGAL kernel with a floating-point `FT`; computations are done in `double`.
*/
template <typename Kernel>
class Ideal_tube_surface
{
public:
  using FT = typename Kernel::FT;
  using Point_3 = typename Kernel::Point_3;
  static_assert(std::is_floating_point<FT>::value,
                "Ideal_tube_surface requires a kernel with a floating-point FT (e.g. Epick)");

  /// Value of `Query::link` for the sphere of a node without links (then `segment` is the node).
  static constexpr std::size_t no_link = std::numeric_limits<std::size_t>::max();

  /*!
    \brief Builds the cones of every link of `topo` (in link order, each chain from source to target)
    and a sphere for each node without links. Negative radii are treated as 0.
  */
  explicit Ideal_tube_surface(const Centerline_topology<Kernel>& topo)
    : cones_(internal::topology_round_cones(topo, no_link))
  {
    tree_.build(cones_);
  }

  /*!
    \brief Result of a query.
    `signed_distance`: the union's signed distance (minimum over cones, negative inside; +infinity
    when there is no cone). `closest`: the closest point on the surface of the cone attaining it.
    `local_radius`: that cone's radius interpolated at the projection of the point on its axis
    (clamped to the axis segment). `link`, `segment`: that cone's link and index in `topo.chain(link)`
    (segment i joins chain samples i and i + 1); `link == no_link` for a node sphere, `segment` is then
    the node index.
  */
  struct Query
  {
    FT signed_distance;
    Point_3 closest;
    FT local_radius;
    std::size_t link;
    std::size_t segment;
  };

  /// Returns the signed distance, the closest point and the local radius at `p` (see `Query`),
  /// among the cones of `subset` (default: every cone).
  Query query(const Point_3& p, const internal::Cone_subset& subset = internal::Cone_subset()) const
  {
    const internal::Vec3d q = internal::to_array(p);
    const auto [i, sd] = subset.cones ? tree_.nearest(cones_, q, subset) : tree_.nearest(cones_, q);
    if(i >= cones_.size())
      return Query{FT(std::numeric_limits<double>::infinity()), p, FT(0), no_link, no_link};
    const internal::Round_cone_eval e = cones_[i].evaluate(q);
    (void)sd;
    return Query{FT(e.signed_distance), internal::to_point<Point_3>(e.closest), FT(e.local_radius), cones_[i].link,
                 cones_[i].segment};
  }

  /*
    The cones that can be nearest somewhere in a box (`candidates_in_box()`), by increasing signed
    distance at the box's centre (then by index): a cone's signed distance at p is at least its
    distance at the centre minus |p - centre| (1-Lipschitz), so a query can stop at the first cone
    whose bound exceeds the best distance found (with a margin for rounding): the cones it skips
    are strictly farther, and cannot even tie.
  */
  struct Cone_candidates
  {
    internal::Vec3d centre{{0, 0, 0}};
    std::vector<std::size_t> cones;
    std::vector<double> at_centre; ///< the signed distance of each of `cones` at `centre`
    double tolerance = 0;          ///< rounding margin of the bound
    internal::Cone_subset subset;  ///< the cones these were chosen among (a search falls back to them)
    bool empty() const { return cones.empty(); }
  };

  /*
    The cones that can be nearest (minimal signed distance) at some point of the box [lo, hi]: a
    signed distance is 1-Lipschitz, so with h the box's half diagonal and S the minimum at its
    centre, a cone nearest somewhere in the box is within S + 2h at the centre (with a margin for
    rounding: a superset is harmless). For `query_among()`, which then costs a few cone
    evaluations instead of a search of the hierarchy. Empty when there is no cone.
  */
  Cone_candidates candidates_in_box(const std::array<double, 3>& lo, const std::array<double, 3>& hi,
                                    const internal::Cone_subset& subset = internal::Cone_subset()) const
  {
    Cone_candidates out;
    out.subset = subset;
    if(subset.cones && subset.cones->empty()) return out;
    const internal::Vec3d centre{0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1]), 0.5 * (lo[2] + hi[2])};
    const double h = 0.5 * std::sqrt((hi[0] - lo[0]) * (hi[0] - lo[0]) + (hi[1] - lo[1]) * (hi[1] - lo[1]) +
                                     (hi[2] - lo[2]) * (hi[2] - lo[2]));
    const double S = subset.cones ? tree_.nearest(cones_, centre, subset).second : tree_.nearest(cones_, centre).second;
    if(!std::isfinite(S) || !std::isfinite(h)) return out;
    const double scale = std::abs(S) + 2 * h + std::abs(centre[0]) + std::abs(centre[1]) + std::abs(centre[2]);
    std::vector<std::size_t> found;
    if(subset.cones) tree_.cones_within(cones_, centre, S + 2 * h + 1e-9 * scale + 1e-300, found, subset);
    else tree_.cones_within(cones_, centre, S + 2 * h + 1e-9 * scale + 1e-300, found);
    std::vector<std::pair<double, std::size_t>> order;
    for(std::size_t i : found) order.emplace_back(cones_[i].signed_distance(centre), i);
    std::sort(order.begin(), order.end());
    out.centre = centre;
    out.tolerance = 1e-9 * scale + 1e-300;
    for(const auto& o : order) { out.at_centre.push_back(o.first); out.cones.push_back(o.second); }
    return out;
  }

  /*
    `query(p)` for a point where one of `candidates` (from `candidates_in_box()` of a box holding
    p) is nearest: the same result. A unique minimum among them is the hierarchy's answer too
    (every other cone is farther); where two cones tie exactly (symmetric inputs), which one the
    hierarchy's search returns depends on its pruning, so the search itself answers.
  */
  Query query_among(const Cone_candidates& candidates, const Point_3& p) const
  {
    if(candidates.empty()) return query(p, candidates.subset);
    const internal::Vec3d q = internal::to_array(p);
    const std::size_t best_i = nearest_listed(q, candidates.centre, candidates.tolerance, candidates.at_centre.data(),
                                              candidates.cones.data(), candidates.cones.size());
    if(best_i >= cones_.size()) return query(p, candidates.subset);
    return query_of(best_i, q);
  }

  /*
    The cones of a `Cone_candidates` that can be nearest within distance r of a point c (e.g. the
    quadrature points of one small triangle of a face, around its centroid), by increasing signed
    distance at c (then by index), at most `capacity` of them. With S the minimum at c, a cone
    whose distance at c exceeds S + 2r (plus a rounding margin) is, at every such point, strictly
    farther than the cone nearest at c (1-Lipschitz), so it can neither be nearest nor tie there.
    `usable` is false where the list would not fit or is not finite: the candidates answer then.
  */
  struct Ball_candidates
  {
    static constexpr std::size_t capacity = 16;
    bool usable = false;
    internal::Vec3d centre{{0, 0, 0}};
    double tolerance = 0;
    std::size_t size = 0;
    std::array<double, capacity> at_centre{};
    std::array<std::size_t, capacity> cones{};
  };

  /// The `Ball_candidates` of the ball (c, r) among `candidates` (see there).
  Ball_candidates candidates_in_ball(const Cone_candidates& candidates, const internal::Vec3d& c, double r) const
  {
    Ball_candidates out;
    if(candidates.empty() || !std::isfinite(r) || !std::isfinite(c[0] + c[1] + c[2])) return out;
    const double dc = internal::norm3(internal::sub3(c, candidates.centre));
    const double margin = candidates.tolerance + 1e-9 * (dc + r);
    std::array<std::pair<double, std::size_t>, Ball_candidates::capacity> found;
    std::size_t n = 0;
    double best = std::numeric_limits<double>::infinity();
    for(std::size_t k = 0; k < candidates.cones.size(); ++k)
    {
      // This cone and the rest are farther than best + 2r at c (the candidates' own bound).
      if(candidates.at_centre[k] - dc > best + 2 * r + 2 * margin) break;
      const std::size_t i = candidates.cones[k];
      const double sd = cones_[i].signed_distance(c);
      if(!std::isfinite(sd)) return out;
      best = (std::min)(best, sd);
      if(sd > best + 2 * r + margin) continue; // already farther than the bound
      if(n == found.size()) return out;
      found[n++] = {sd, i};
    }
    if(n == 0 || !std::isfinite(best)) return out;
    std::sort(found.begin(), found.begin() + long(n));
    out.centre = c;
    out.tolerance = margin;
    for(std::size_t k = 0; k < n; ++k)
    {
      if(found[k].first > best + 2 * r + margin) break; // kept before `best` fell to its minimum
      out.at_centre[out.size] = found[k].first;
      out.cones[out.size] = found[k].second;
      ++out.size;
    }
    out.usable = true;
    return out;
  }

  /*
    `query_among(candidates, p)` for a point p within the radius that `ball` was made for
    (`candidates_in_ball()` of `candidates`): the same result, from fewer cone evaluations. The cones
    left out are strictly farther at p than the nearest one, so the minimum, and whether it is a tie
    (then the hierarchy's search answers, as there), are the same.
  */
  Query query_among(const Cone_candidates& candidates, const Ball_candidates& ball, const Point_3& p) const
  {
    if(!ball.usable) return query_among(candidates, p);
    const internal::Vec3d q = internal::to_array(p);
    const std::size_t best_i = nearest_listed(q, ball.centre, ball.tolerance, ball.at_centre.data(), ball.cones.data(), ball.size);
    if(best_i >= cones_.size()) return query(p, candidates.subset);
    return query_of(best_i, q);
  }

  /// Returns the signed distance of `p` to the union (negative inside) of the cones of `subset`
  /// (default: every cone).
  FT signed_distance(const Point_3& p, const internal::Cone_subset& subset = internal::Cone_subset()) const
  {
    const internal::Vec3d q = internal::to_array(p);
    return FT(subset.cones ? tree_.nearest(cones_, q, subset).second : tree_.nearest(cones_, q).second);
  }

  /*
    `signed_distance(p)` for a point where one of `candidates` (from `candidates_in_box()` of a
    box holding p) is nearest: the same value, the minimum of the same per-cone distances.
  */
  FT signed_distance_among(const Cone_candidates& candidates, const Point_3& p) const
  {
    if(candidates.empty()) return signed_distance(p, candidates.subset);
    const internal::Vec3d q = internal::to_array(p);
    const double dist = internal::norm3(internal::sub3(q, candidates.centre));
    const double margin = candidates.tolerance + 1e-9 * dist;
    double best = std::numeric_limits<double>::infinity();
    for(std::size_t k = 0; k < candidates.cones.size(); ++k)
    {
      if(candidates.at_centre[k] - dist > best + margin) break;
      const double sd = cones_[candidates.cones[k]].signed_distance(q);
      if(sd < best) best = sd;
    }
    return FT(best);
  }

  /// Returns the number of cones (link segments plus isolated-node spheres).
  std::size_t number_of_cones() const { return cones_.size(); }
  /// The link of cone `i` (`no_link` for a node sphere) and its segment in the link's chain (or the node).
  std::pair<std::size_t, std::size_t> cone_origin(std::size_t i) const { return {cones_[i].link, cones_[i].segment}; }

  /// Returns the bounding box of the union (an empty box when there is no cone).
  CGAL::Bbox_3 bbox() const
  {
    CGAL::Bbox_3 b;
    for(const auto& c : cones_)
    {
      const auto x = c.bbox();
      b += CGAL::Bbox_3(x[0], x[1], x[2], x[3], x[4], x[5]);
    }
    return b;
  }

  /*!
    \brief Returns `n` points sampled uniformly by area on the boundary of the union, each with its
    local radius (of the cone it was drawn on, at its axis projection). Deterministic for a seed.

    A cone is drawn with probability proportional to its boundary area, then a point uniformly on
    it; the point is rejected when it lies inside another cone by more than a tolerance (1e-8 times
    the cone's radius), or lies on the surface of a cone of lower index (shared sphere caps at the
    joints would otherwise be sampled twice). At most 1000 + 200 n draws are made, so fewer than
    `n` points are returned only when almost no cone surface is exposed.
  */
  std::vector<std::pair<Point_3, FT>> sample_boundary(std::size_t n, unsigned seed) const
  {
    std::vector<std::pair<Point_3, FT>> out;
    if(cones_.empty() || n == 0) return out;
    std::vector<double> cumulative(cones_.size());
    double total = 0;
    for(std::size_t i = 0; i < cones_.size(); ++i) cumulative[i] = (total += cones_[i].area());
    if(!(total > 0)) return out;
    out.reserve(n);
    std::mt19937 rng(seed);
    // mt19937 output is specified by the standard, std::uniform_real_distribution is not: map by hand.
    auto uniform = [&rng]() { return (double(rng()) + 0.5) * (1.0 / 4294967296.0); };
    const std::size_t max_draws = 1000 + 200 * n;
    for(std::size_t draw = 0; draw < max_draws && out.size() < n; ++draw)
    {
      const double pick = uniform() * total;
      std::size_t i = std::size_t(std::upper_bound(cumulative.begin(), cumulative.end(), pick) - cumulative.begin());
      if(i >= cones_.size()) i = cones_.size() - 1;
      const internal::Round_cone& c = cones_[i];
      const double u0 = uniform(), u1 = uniform(), u2 = uniform();
      const internal::Vec3d p = c.sample(u0, u1, u2);
      const double tol = 1e-8 * std::max(c.r_max, std::numeric_limits<double>::min());
      const bool hidden = tree_.any_near(p, tol, [&](std::size_t j) {
        if(j == i) return false;
        const double sd = cones_[j].signed_distance(p);
        return sd < -tol || (sd <= tol && j < i);
      });
      if(hidden) continue;
      out.emplace_back(internal::to_point<Point_3>(p), FT(c.local_radius(p)));
    }
    return out;
  }

private:
  /*
    The nearest to q of `n` cones listed in ascending order of their distance `at_centre` to
    `centre`, or an out-of-range index where two tie exactly (then the hierarchy's search answers):
    a cone whose distance at the centre exceeds the best one's at q by more than |q - centre| (and
    the rounding `tolerance`) is farther at q, and so are the rest of the list.
  */
  std::size_t nearest_listed(const internal::Vec3d& q, const internal::Vec3d& centre, double tolerance,
                             const double* at_centre, const std::size_t* cones, std::size_t n) const
  {
    const double dist = internal::norm3(internal::sub3(q, centre));
    const double margin = tolerance + 1e-9 * dist;
    std::size_t best_i = std::numeric_limits<std::size_t>::max();
    double best = std::numeric_limits<double>::infinity();
    bool tie = false;
    for(std::size_t k = 0; k < n; ++k)
    {
      if(at_centre[k] - dist > best + margin) break; // this one and the rest are farther
      const std::size_t i = cones[k];
      const double sd = cones_[i].signed_distance(q);
      if(sd < best) { best = sd; best_i = i; tie = false; }
      else if(sd == best) tie = true;
    }
    return tie ? std::numeric_limits<std::size_t>::max() : best_i;
  }

  Query query_of(std::size_t i, const internal::Vec3d& q) const
  {
    const internal::Round_cone_eval e = cones_[i].evaluate(q);
    return Query{FT(e.signed_distance), internal::to_point<Point_3>(e.closest), FT(e.local_radius), cones_[i].link,
                 cones_[i].segment};
  }

  std::vector<internal::Round_cone> cones_;
  internal::Cone_hierarchy tree_;
};

namespace internal {

/*
  Per face of a mesh that moves a little at a time (stage 2's surface fit), the cones that can be
  nearest somewhere in a box around the face (`Ideal_tube_surface::candidates_in_box()`), kept
  while the face stays inside that box: the queries at the face's points then evaluate a few
  cones instead of searching the hierarchy, and the box is searched again only when the face
  leaves it. Any superset of the cones nearest in a box gives the hierarchy's answers there
  (`query_among()`, `signed_distance_among()`), so the results do not depend on when the sets were
  made. A face's box is its bounding box grown by a quarter of its largest extent on every side.
*/
template <typename Kernel>
class Local_cone_sets
{
public:
  /// The sets for the faces of `faces` (vertex indices into `x`), made again where a face left its box.
  /// With `groups` (null: none), the sets of face f are chosen among the cones of `groups->of(f)`.
  template <typename Point_3>
  void update(const Ideal_tube_surface<Kernel>& surface, const std::vector<Point_3>& x,
              const std::vector<std::vector<std::size_t>>& faces, bool parallel,
              const Polygon_cone_groups* groups = nullptr)
  {
    if(surface_ != &surface || groups != groups_ || faces != faces_ || vertex_face_.size() != x.size())
      reset(surface, x.size(), faces, groups);
    for_each_index(faces.size(), parallel, [&](std::size_t f) {
      const auto& fv = faces[f];
      if(fv.empty()) return;
      std::array<double, 3> lo = to_array(x[fv[0]]), hi = lo;
      for(std::size_t v : fv)
      {
        const Vec3d p = to_array(x[v]);
        for(int k = 0; k < 3; ++k) { lo[k] = (std::min)(lo[k], p[k]); hi[k] = (std::max)(hi[k], p[k]); }
      }
      Slot& s = slots_[f];
      if(s.made && contains(s, lo, hi)) return;
      const double m = 0.25 * (std::max)({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]});
      for(int k = 0; k < 3; ++k) { s.lo[k] = lo[k] - m; s.hi[k] = hi[k] + m; }
      s.cones = groups ? surface.candidates_in_box(s.lo, s.hi, groups->of(f)) : surface.candidates_in_box(s.lo, s.hi);
      s.made = true;
    });
  }

  /// The cones of face `f` (empty: search them all).
  const typename Ideal_tube_surface<Kernel>::Cone_candidates& of_face(std::size_t f) const { return f < slots_.size() ? slots_[f].cones : none_; }
  /// The cones of the first face holding vertex `v` (empty: search them all).
  const typename Ideal_tube_surface<Kernel>::Cone_candidates& of_vertex(std::size_t v) const
  {
    return v < vertex_face_.size() ? of_face(vertex_face_[v]) : none_;
  }

private:
  struct Slot
  {
    bool made = false;
    std::array<double, 3> lo{{0, 0, 0}}, hi{{0, 0, 0}};
    typename Ideal_tube_surface<Kernel>::Cone_candidates cones;
  };
  const Ideal_tube_surface<Kernel>* surface_ = nullptr;
  const Polygon_cone_groups* groups_ = nullptr;
  std::vector<std::vector<std::size_t>> faces_;
  std::vector<Slot> slots_;
  std::vector<std::size_t> vertex_face_;
  typename Ideal_tube_surface<Kernel>::Cone_candidates none_;

  static bool contains(const Slot& s, const std::array<double, 3>& lo, const std::array<double, 3>& hi)
  {
    for(int k = 0; k < 3; ++k)
      if(!(s.lo[k] <= lo[k] && hi[k] <= s.hi[k])) return false;
    return true;
  }

  void reset(const Ideal_tube_surface<Kernel>& surface, std::size_t nv, const std::vector<std::vector<std::size_t>>& faces,
             const Polygon_cone_groups* groups)
  {
    surface_ = &surface;
    groups_ = groups;
    faces_ = faces;
    slots_.assign(faces.size(), Slot());
    vertex_face_.assign(nv, std::size_t(-1));
    for(std::size_t f = faces.size(); f-- > 0;)
      for(std::size_t v : faces[f])
        if(v < nv) vertex_face_[v] = f;
  }
};

} // namespace internal

/*!
  \brief A model of `TriangleDeviation` (see `triangulate_tube_mesh()`): how far a triangle strays
  from an ideal tube surface, as the largest |signed distance| / local radius over the points of
  the degree-4 lattice of the triangle other than its corners (3 on each side, 3 inside).

  Why so many points: a concave crease between two branches is a narrow valley, and a triangle
  whose corners, centroid and side midpoints all lie near the surface can still bridge it half a
  radius high between them (fan8_coplanar: 0.58 radii, while those four points said 0.13).
  The surface must outlive the functor; calls are const and thread-safe.
*/
template <typename Kernel>
class Ideal_surface_triangle_deviation
{
public:
  static constexpr bool active = true;

  explicit Ideal_surface_triangle_deviation(const Ideal_tube_surface<Kernel>& surface) : surface_(&surface) {}

  /// The largest relative deviation at 1/4, 1/2 and 3/4 of the segment (a, b).
  double edge(const std::array<double, 3>& a, const std::array<double, 3>& b) const
  {
    double worst = 0;
    for(double t : {0.25, 0.5, 0.75}) worst = (std::max)(worst, at(a, b, a, 1 - t, t, 0));
    return worst;
  }

  /// The largest relative deviation at the three inner points (1/2, 1/4, 1/4) and permutations.
  double interior(const std::array<double, 3>& a, const std::array<double, 3>& b,
                  const std::array<double, 3>& c) const
  {
    return (std::max)({at(a, b, c, 0.5, 0.25, 0.25), at(a, b, c, 0.25, 0.5, 0.25), at(a, b, c, 0.25, 0.25, 0.5)});
  }

  /// The outward normal of the nearest cone at p ((0, 0, 0) on the surface itself or far from every cone).
  std::array<double, 3> normal(const std::array<double, 3>& p) const
  {
    const auto q = query(p);
    const double sd = CGAL::to_double(q.signed_distance);
    const std::array<double, 3> d = internal::sub3(p, internal::to_array(q.closest));
    const double l = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    // Inside, the closest point lies outward of p: the sign of sd turns the difference outward.
    if(!std::isfinite(sd) || !(l > 0) || sd == 0) return {0, 0, 0};
    const double s = sd > 0 ? 1 / l : -1 / l;
    return {d[0] * s, d[1] * s, d[2] * s};
  }

  /*
    The same deviation, for points in the bounding box of `pts` only (a polygon's corners: the
    points a triangulation of it asks about are convex combinations of them): the cones that can
    be nearest there are found once (`Ideal_tube_surface::candidates_in_box()`), so that each
    query evaluates those instead of searching the whole hierarchy. Same values.
  */
  Ideal_surface_triangle_deviation restricted_to(const std::vector<std::array<double, 3>>& pts) const
  {
    Ideal_surface_triangle_deviation d(*surface_);
    if(pts.empty()) return d;
    std::array<double, 3> lo = pts[0], hi = pts[0];
    for(const auto& p : pts)
      for(int k = 0; k < 3; ++k) { lo[k] = (std::min)(lo[k], p[k]); hi[k] = (std::max)(hi[k], p[k]); }
    d.candidates_ = surface_->candidates_in_box(lo, hi);
    return d;
  }

private:
  const Ideal_tube_surface<Kernel>* surface_;
  typename Ideal_tube_surface<Kernel>::Cone_candidates candidates_; ///< empty: every cone (`restricted_to()`)

  typename Ideal_tube_surface<Kernel>::Query query(const std::array<double, 3>& p) const
  {
    const auto q = internal::to_point<typename Kernel::Point_3>(p);
    return candidates_.empty() ? surface_->query(q) : surface_->query_among(candidates_, q);
  }

  double at(const std::array<double, 3>& a, const std::array<double, 3>& b, const std::array<double, 3>& c,
            double u, double v, double w) const
  {
    const internal::Vec3d x{u * a[0] + v * b[0] + w * c[0], u * a[1] + v * b[1] + w * c[1],
                            u * a[2] + v * b[2] + w * c[2]};
    const auto q = query(x);
    const double sd = CGAL::to_double(q.signed_distance), r = CGAL::to_double(q.local_radius);
    return std::isfinite(sd) && r > 0 ? std::abs(sd) / r : 0.;
  }
};

} // namespace CGAL_tubes

#endif // CGAL_TUBES_IDEAL_TUBE_SURFACE_H
