// Copyright (c) 2026 CGAL_tubes developers.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_TUBES_INTERNAL_SURFACE_TRIANGULATION_H
#define CGAL_TUBES_INTERNAL_SURFACE_TRIANGULATION_H

// The triangulation of a polygon mesh whose diagonals follow a surface (see
// `triangulate_tube_mesh()` with a `TriangleDeviation`), on plain arrays: what the output, its
// validation and the surface fit of stage 2 (`Centerline_external_force`) all triangulate with,
// so that the fit works on the triangles that will be output.

#include <CGAL_tubes/internal/parallel_for.h>
#include <CGAL_tubes/internal/polygon_triangulation.h>

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>
#include <memory>
#include <mutex>
#include <type_traits>
#include <utility>
#include <unordered_map>
#include <unordered_set>
#include <vector>

namespace CGAL_tubes {
namespace internal {

using Local_triangles = std::vector<std::array<std::size_t, 3>>;

/*
  The triangulation of a whole polygon mesh near a surface, in three steps: the floor (the
  thinnest triangle of the shape-only triangulation of the whole mesh), each face solved alone
  with only the polygon edges forbidden as diagonals (in parallel when asked), then the conflicts
  (a diagonal two faces want) settled in face order, so that the result does not depend on the
  schedule.
*/
/// Whether the deviation offers `restricted_to(points)`: the same deviation near those points only, cheaper per query.
template <typename T, typename = void>
struct has_restricted_deviation : std::false_type {};
template <typename T>
struct has_restricted_deviation<T, std::void_t<decltype(std::declval<const T&>().restricted_to(
                                       std::declval<const std::vector<std::array<double, 3>>&>()))>> : std::true_type {};

/*
  One near-surface triangulation of a whole mesh with what its steps found per face: the input
  (points, faces), the result, and per face its shape-only floor (step 1) and its triangles near
  the surface alone (step 2, before the conflicts). A face's two programmes depend on its points,
  the polygon edges among its vertices and (step 2) the mesh's floor only, with the same
  deviation: where the points and edges are the same bit for bit, and (step 2) the floor is
  within the face's `Floor_interval` (the floors that give the same triangles), the next
  triangulation takes them from here instead of solving them again (issue 15: a refinement
  check costs what moved; the floor is the thinnest triangle of the whole mesh, which moves).
*/
struct Near_surface_triangulation_record
{
  std::vector<std::array<double, 3>> x;
  std::vector<std::vector<std::size_t>> faces;
  std::vector<std::array<std::size_t, 3>> triangles; // the result, face after face
  std::vector<std::size_t> face_of;                  // the face of each triangle
  std::vector<double> face_floor;                    // per face, step 1 (radians)
  double floor_rad = std::numeric_limits<double>::quiet_NaN(); // the floor step 2 solved with
  std::vector<Local_triangles> alone;                // per face, step 2 (local indices)
  std::vector<Floor_interval> alone_floors;          // per face, the floors giving `alone`
  std::size_t reused_floors = 0, reused_faces = 0;   // what this run took from the previous record
};

template <typename Deviation>
class Near_surface_triangulation
{
public:
  /// `shape_only` (null, or one entry per face): the faces triangulated for shape alone, the
  /// others near the surface (`Near_surface_triangulation_memo::set_shape_only_faces()`).
  Near_surface_triangulation(const std::vector<std::array<double, 3>>& x,
                             const std::vector<std::vector<std::size_t>>& faces, const Deviation& deviation,
                             const std::vector<char>* shape_only = nullptr)
    : x_(x), faces_(faces), deviation_(deviation), n_(x.size()),
      shape_only_(shape_only && shape_only->size() == faces.size() ? shape_only : nullptr)
  {
    index_edges();
  }

  /// The triangles face after face (global vertex indices); face_of[t] is the face of triangle t.
  std::vector<std::array<std::size_t, 3>> run(bool parallel, std::vector<std::size_t>& face_of)
  {
    floor_rad_ = shape_only_floor(parallel);
    solve_each_face(parallel);
    settle_conflicts();
    return collect(face_of);
  }

  /*
    The same triangulation, taking from `last` (a record of the same deviation, or null) the
    per-face results of the faces that are the same (`same_as_last()`), and recording this one.
    The result is the one `run()` gives: each reused entry is what its programme returns again.
  */
  Near_surface_triangulation_record run_recorded(bool parallel, const Near_surface_triangulation_record* last)
  {
    last_ = last;
    mark_unchanged_faces();
    Near_surface_triangulation_record rec;
    rec.triangles = run(parallel, rec.face_of);
    rec.x = x_;
    rec.faces = faces_;
    rec.face_floor = std::move(face_floor_);
    rec.floor_rad = floor_rad_;
    rec.alone = std::move(alone_);
    rec.alone_floors = std::move(alone_floors_);
    rec.reused_floors = reused_floors_;
    rec.reused_faces = reused_faces_;
    return rec;
  }

private:
  static constexpr double deg = 3.14159265358979323846 / 180;

  const std::vector<std::array<double, 3>>& x_;
  const std::vector<std::vector<std::size_t>>& faces_;
  const Deviation& deviation_;
  const std::uint64_t n_;
  const std::vector<char>* shape_only_;                    // per face: for shape alone (null: none)
  std::vector<std::size_t> edge_first_, edge_end_;         // the polygon edges: vertex v's neighbours are
  std::vector<std::size_t> edge_other_;                    // edge_other_[edge_first_[v] .. edge_end_[v])
  double floor_rad_ = std::numeric_limits<double>::infinity();
  std::vector<Local_triangles> local_;                     // per face, local indices
  std::unordered_map<std::uint64_t, std::size_t> diagonal_owner_;
  std::vector<std::array<double, 3>> pts_;                 // scratch of the sequential steps
  std::vector<std::size_t> ids_;
  const Near_surface_triangulation_record* last_ = nullptr; // see run_recorded()
  std::vector<char> unchanged_;                            // per face: same as in last_ (empty: none)
  std::vector<double> face_floor_;                         // step 1 per face
  std::vector<Local_triangles> alone_;                     // step 2 per face, before the conflicts
  std::vector<Floor_interval> alone_floors_;               // the floors giving each of alone_
  std::size_t reused_floors_ = 0, reused_faces_ = 0;

  // A face is the same as in last_ when the whole face list is (so are the polygon edges among
  // its vertices) and each of its points is, bit for bit (-0 and 0 differ to the programme).
  void mark_unchanged_faces()
  {
    unchanged_.clear();
    if(!last_ || last_->x.size() != x_.size() || last_->faces != faces_ ||
       last_->face_floor.size() != faces_.size() || last_->alone.size() != faces_.size() ||
       last_->alone_floors.size() != faces_.size())
      return;
    std::vector<char> same_point(x_.size());
    for(std::size_t v = 0; v < x_.size(); ++v)
      same_point[v] = std::memcmp(x_[v].data(), last_->x[v].data(), sizeof(x_[v])) == 0;
    unchanged_.assign(faces_.size(), 0);
    for(std::size_t f = 0; f < faces_.size(); ++f)
      unchanged_[f] = std::all_of(faces_[f].begin(), faces_[f].end(), [&](std::size_t v) { return same_point[v] != 0; });
  }
  bool same_as_last(std::size_t f) const { return !unchanged_.empty() && unchanged_[f]; }

  std::uint64_t key(std::size_t a, std::size_t b) const
  {
    return a < b ? std::uint64_t(a) * n_ + b : std::uint64_t(b) * n_ + a;
  }

  // The polygon edges as per-vertex neighbour lists (both directions): a lookup scans a vertex's
  // few neighbours (three in a 2-simplex mesh) where a hash set of all edges missed the cache, a
  // twentieth of the refinement's time (DS2-scale). The same set of edges, so the same answers.
  void index_edges()
  {
    std::size_t nv = n_;
    for(const auto& fv : faces_)
      for(std::size_t v : fv) nv = (std::max)(nv, v + 1);
    std::vector<std::size_t> degree(nv + 1, 0);
    for(const auto& fv : faces_)
      for(std::size_t j = 0; j < fv.size(); ++j) { ++degree[fv[j]]; ++degree[fv[(j + 1) % fv.size()]]; }
    edge_first_.assign(nv, 0);
    for(std::size_t v = 1; v < nv; ++v) edge_first_[v] = edge_first_[v - 1] + degree[v - 1];
    edge_end_ = edge_first_;
    edge_other_.assign(nv ? edge_first_[nv - 1] + degree[nv - 1] : 0, 0);
    for(const auto& fv : faces_)
      for(std::size_t j = 0; j < fv.size(); ++j)
      {
        const std::size_t a = fv[j], b = fv[(j + 1) % fv.size()];
        edge_other_[edge_end_[a]++] = b;
        edge_other_[edge_end_[b]++] = a;
      }
  }

  bool is_edge(std::size_t a, std::size_t b) const
  {
    for(std::size_t e = edge_first_[a]; e < edge_end_[a]; ++e)
      if(edge_other_[e] == b) return true;
    return false;
  }

  // Which corner pairs (i, j) of face fv `taken(a, b)` forbids as diagonals (a, b the vertices),
  // asked once per pair: the programme asks for the three sides of every candidate triangle,
  // O(k^3) lookups that were a tenth of stage 1 (DS2-scale).
  template <typename Taken>
  std::vector<char> forbidden_pairs(const std::vector<std::size_t>& fv, const Taken& taken) const
  {
    const std::size_t k = fv.size();
    std::vector<char> m(k * k, 0);
    for(std::size_t i = 0; i < k; ++i)
      for(std::size_t j = i + 1; j < k; ++j) m[i * k + j] = m[j * k + i] = taken(fv[i], fv[j]) ? 1 : 0;
    return m;
  }

  std::vector<char> polygon_edge_pairs(const std::vector<std::size_t>& fv) const
  {
    return forbidden_pairs(fv, [&](std::size_t a, std::size_t b) { return is_edge(a, b); });
  }

  void gather(const std::vector<std::size_t>& fv, std::vector<std::array<double, 3>>& pts,
              std::vector<std::size_t>& ids) const
  {
    pts.clear(); ids.clear();
    for(std::size_t v : fv) pts.push_back(x_[v]);
    // Local ids detect repeated vertices within the face.
    for(std::size_t i = 0; i < fv.size(); ++i)
    {
      std::size_t id = i;
      for(std::size_t j = 0; j < i; ++j) if(fv[j] == fv[i]) { id = ids[j]; break; }
      ids.push_back(id);
    }
  }

  // One face near the surface, with the deviation restricted to the face's box where it can be;
  // a face marked shape-only (`shape_only_`) for shape alone, under the same floor and conflicts.
  template <typename Forbidden>
  Local_triangles near_surface(std::size_t f, const std::vector<std::array<double, 3>>& pts,
                               const std::vector<std::size_t>& ids, const Forbidden& forbidden,
                               Floor_interval* floors = nullptr) const
  {
    if(shape_only_ && (*shape_only_)[f])
      return triangulate_polygon(pts, ids, forbidden, No_triangle_deviation(), floor_rad_, floors);
    if constexpr(has_restricted_deviation<Deviation>::value)
      return triangulate_polygon(pts, ids, forbidden, deviation_.restricted_to(pts), floor_rad_, floors);
    else
      return triangulate_polygon(pts, ids, forbidden, deviation_, floor_rad_, floors);
  }

  // Step 1, the floor: the thinnest triangle of the shape-only triangulation of the whole mesh.
  double shape_only_floor(bool parallel)
  {
    face_floor_.assign(faces_.size(), std::numeric_limits<double>::infinity());
    for_each_index(faces_.size(), parallel, [&](std::size_t f) {
      if(same_as_last(f)) { face_floor_[f] = last_->face_floor[f]; return; }
      std::vector<std::array<double, 3>> pts;
      std::vector<std::size_t> ids;
      const auto& fv = faces_[f];
      gather(fv, pts, ids);
      const std::vector<char> edge = polygon_edge_pairs(fv);
      const std::size_t k = fv.size();
      for(const auto& t : triangulate_polygon(pts, ids, [&](std::size_t i, std::size_t j) { return edge[i * k + j] != 0; }))
        face_floor_[f] = std::min(face_floor_[f], triangle_min_angle_deg({pts[t[0]], pts[t[1]], pts[t[2]]}) * deg);
    });
    if(!unchanged_.empty()) reused_floors_ = std::size_t(std::count(unchanged_.begin(), unchanged_.end(), 1));
    double floor_rad = std::numeric_limits<double>::infinity();
    for(double a : face_floor_) floor_rad = std::min(floor_rad, a);
    return floor_rad;
  }

  // Step 2: every face near the surface, alone (kept in alone_ before step 3 changes local_).
  void solve_each_face(bool parallel)
  {
    local_.assign(faces_.size(), Local_triangles());
    alone_floors_.assign(faces_.size(), Floor_interval());
    std::vector<char> reused(faces_.size(), 0);
    const bool same_floor = !unchanged_.empty() && std::memcmp(&floor_rad_, &last_->floor_rad, sizeof(double)) == 0;
    for_each_index(faces_.size(), parallel, [&](std::size_t f) {
      if(same_as_last(f) && (same_floor || last_->alone_floors[f].holds(floor_rad_)))
      {
        local_[f] = last_->alone[f];
        alone_floors_[f] = last_->alone_floors[f];
        reused[f] = 1;
        return;
      }
      std::vector<std::array<double, 3>> pts;
      std::vector<std::size_t> ids;
      const auto& fv = faces_[f];
      gather(fv, pts, ids);
      const std::vector<char> edge = polygon_edge_pairs(fv);
      const std::size_t k = fv.size();
      local_[f] = near_surface(f, pts, ids, [&](std::size_t i, std::size_t j) { return edge[i * k + j] != 0; },
                               &alone_floors_[f]);
    });
    reused_faces_ = std::size_t(std::count(reused.begin(), reused.end(), 1));
    alone_ = local_;
  }

  // The diagonals (not polygon edges) of face f's triangles, sorted, once each.
  std::vector<std::uint64_t> diagonals_of(std::size_t f, const Local_triangles& tris) const
  {
    std::vector<std::uint64_t> d;
    const auto& fv = faces_[f];
    for(const auto& t : tris)
      for(int e = 0; e < 3; ++e)
      {
        const std::size_t a = fv[t[e]], b = fv[t[(e + 1) % 3]];
        if(!is_edge(a, b)) d.push_back(key(a, b));
      }
    std::sort(d.begin(), d.end());
    d.erase(std::unique(d.begin(), d.end()), d.end());
    return d;
  }

  // Face f triangulated again without the diagonals other faces own nor those in `also`.
  Local_triangles solve(std::size_t f, const std::unordered_set<std::uint64_t>& also)
  {
    const auto& fv = faces_[f];
    gather(fv, pts_, ids_);
    const std::vector<char> taken = forbidden_pairs(fv, [&](std::size_t a, std::size_t b) {
      const std::uint64_t k = key(a, b);
      return is_edge(a, b) || diagonal_owner_.count(k) > 0 || also.count(k) > 0;
    });
    const std::size_t k = fv.size();
    return near_surface(f, pts_, ids_, [&](std::size_t i, std::size_t j) { return taken[i * k + j] != 0; });
  }

  bool above_floor(std::size_t f, const Local_triangles& tris) const
  {
    const auto& fv = faces_[f];
    for(const auto& t : tris)
      if(triangle_min_angle_deg({x_[fv[t[0]]], x_[fv[t[1]]], x_[fv[t[2]]]}) * deg < floor_rad_ - 1e-9) return false;
    return true;
  }

  void own_diagonals(std::size_t f)
  {
    for(std::uint64_t k : diagonals_of(f, local_[f])) diagonal_owner_[k] = f;
  }

  // Step 3: diagonals, in face order. Two faces sharing two vertices that are not adjacent in
  // either cannot both join them: the later face takes another triangulation, unless that one is
  // below the floor, in which case the earlier faces give the diagonal up if they can stay above it.
  void settle_conflicts()
  {
    const std::unordered_set<std::uint64_t> none;
    for(std::size_t f = 0; f < faces_.size(); ++f)
    {
      std::vector<std::size_t> owners;
      for(std::uint64_t k : diagonals_of(f, local_[f]))
      {
        const auto it = diagonal_owner_.find(k);
        if(it != diagonal_owner_.end()) owners.push_back(it->second);
      }
      if(!owners.empty())
      {
        auto alternative = solve(f, none);
        const bool keep = !above_floor(f, alternative) && owners_give_up(f, owners);
        if(!keep) local_[f] = std::move(alternative);
      }
      own_diagonals(f);
    }
  }

  // The earlier owners triangulate again without the diagonals f wants; true if they all stay
  // complete and above the floor, else they get their triangles back.
  bool owners_give_up(std::size_t f, std::vector<std::size_t> owners)
  {
    std::sort(owners.begin(), owners.end());
    owners.erase(std::unique(owners.begin(), owners.end()), owners.end());
    const auto wanted = diagonals_of(f, local_[f]);
    const std::unordered_set<std::uint64_t> also(wanted.begin(), wanted.end());
    std::vector<Local_triangles> before;
    for(std::size_t g : owners)
    {
      before.push_back(local_[g]);
      for(std::uint64_t k : diagonals_of(g, local_[g])) diagonal_owner_.erase(k);
    }
    bool keep = true;
    for(std::size_t i = 0; i < owners.size() && keep; ++i)
    {
      const std::size_t g = owners[i];
      local_[g] = solve(g, also);
      keep = above_floor(g, local_[g]) && local_[g].size() + 2 == faces_[g].size();
      own_diagonals(g);
    }
    if(!keep)
      for(std::size_t i = 0; i < owners.size(); ++i)
      {
        const std::size_t g = owners[i];
        for(std::uint64_t k : diagonals_of(g, local_[g]))
        {
          const auto it = diagonal_owner_.find(k);
          if(it != diagonal_owner_.end() && it->second == g) diagonal_owner_.erase(it);
        }
        local_[g] = before[i];
        own_diagonals(g);
      }
    return keep;
  }

  std::vector<std::array<std::size_t, 3>> collect(std::vector<std::size_t>& face_of) const
  {
    std::vector<std::array<std::size_t, 3>> out;
    face_of.clear();
    for(std::size_t f = 0; f < faces_.size(); ++f)
      for(const auto& t : local_[f])
      {
        out.push_back({faces_[f][t[0]], faces_[f][t[1]], faces_[f][t[2]]});
        face_of.push_back(f);
      }
    return out;
  }
};

/*
  Triangulates every face (vertex indices into x, in orientation order) without new vertices.
  Returns the triangles face after face; face_of[t] is the face of triangle t (see
  `Near_surface_triangulation`).
*/
/*
  The last near-surface triangulation, for the next caller that asks for the same one: the
  pipeline triangulates one mesh near the surface up to five times (the choice of the output's
  diagonals, its self-intersections, the validation, the output, the accuracy; and the
  refinement's last check before them), and those per-face programmes were half of stage 1.
  Exact: a hit needs the same points, bit for bit, and the same faces, and the computation is
  deterministic, so the triangles are those it would give again. On a miss the next
  triangulation still takes the per-face results of the faces that did not change
  (`Near_surface_triangulation_record`): between two refinement checks most faces of a mesh
  that settles locally have not moved. Thread-safe.
*/
class Near_surface_triangulation_memo
{
public:
  using Triangles = std::vector<std::array<std::size_t, 3>>;
  using Record = Near_surface_triangulation_record;

  bool find(const std::vector<std::array<double, 3>>& x, const std::vector<std::vector<std::size_t>>& faces,
            Triangles& tris, std::vector<std::size_t>& face_of) const
  {
    const std::shared_ptr<const Record> r = last();
    if(!r || x.size() != r->x.size() || faces != r->faces) return false;
    // Bitwise: -0 and 0, or two NaNs, are not the same input to the programme.
    if(!x.empty() && std::memcmp(x.data(), r->x.data(), x.size() * sizeof(x[0])) != 0) return false;
    tris = r->triangles;
    face_of = r->face_of;
    return true;
  }

  /// The last triangulation stored, with its per-face results (null: none yet).
  std::shared_ptr<const Record> last() const
  {
    std::lock_guard<std::mutex> lock(mutex_);
    return last_;
  }

  /*
    The faces (one entry per face, in the order of the faces triangulated; null or another size:
    none) that every triangulation through this memo makes for shape alone, the others near the
    surface: the per-face choice of a union's output (`Tube_mesher::choose_output_triangulation()`),
    where the near-surface diagonals of a few faces fold a tube onto itself. Carried by the memo
    because the memo is what the output, its checks and the fit of stage 2 share. Forgets the last
    triangulation, made with the faces before.
  */
  void set_shape_only_faces(std::shared_ptr<const std::vector<char>> faces)
  {
    std::lock_guard<std::mutex> lock(mutex_);
    shape_only_ = std::move(faces);
    last_.reset();
  }
  std::shared_ptr<const std::vector<char>> shape_only_faces() const
  {
    std::lock_guard<std::mutex> lock(mutex_);
    return shape_only_;
  }

  void store(Record record)
  {
    auto r = std::make_shared<const Record>(std::move(record));
    std::lock_guard<std::mutex> lock(mutex_);
    last_ = std::move(r);
  }

private:
  mutable std::mutex mutex_;
  std::shared_ptr<const Record> last_; // immutable once stored: readers keep theirs while it is replaced
  std::shared_ptr<const std::vector<char>> shape_only_; // see set_shape_only_faces()
};

/*
  A `TriangleDeviation` that is `Deviation` and remembers its last near-surface triangulation
  (`Near_surface_triangulation_memo`), shared by its copies: what the pipeline hands to every
  triangulation of its output.
*/
template <typename Deviation>
struct Memoized_triangle_deviation : Deviation
{
  explicit Memoized_triangle_deviation(const Deviation& d)
    : Deviation(d), memo(std::make_shared<Near_surface_triangulation_memo>())
  {}
  std::shared_ptr<Near_surface_triangulation_memo> memo;
};

template <typename Deviation>
Near_surface_triangulation_memo* triangulation_memo_of(const Deviation&) { return nullptr; }
template <typename Deviation>
Near_surface_triangulation_memo* triangulation_memo_of(const Memoized_triangle_deviation<Deviation>& d)
{
  return d.memo.get();
}

template <typename Deviation>
std::vector<std::array<std::size_t, 3>>
triangulate_faces_near_surface(const std::vector<std::array<double, 3>>& x,
                               const std::vector<std::vector<std::size_t>>& faces, const Deviation& deviation,
                               bool parallel, std::vector<std::size_t>& face_of)
{
  Near_surface_triangulation_memo* memo = triangulation_memo_of(deviation);
  std::vector<std::array<std::size_t, 3>> tris;
  if(!memo) return Near_surface_triangulation<Deviation>(x, faces, deviation).run(parallel, face_of);
  if(memo->find(x, faces, tris, face_of)) return tris;
  const auto last = memo->last();
  const auto shape_only = memo->shape_only_faces();
  auto record = Near_surface_triangulation<Deviation>(x, faces, deviation, shape_only.get()).run_recorded(parallel, last.get());
  tris = record.triangles;
  face_of = record.face_of;
  memo->store(std::move(record));
  return tris;
}

} // namespace internal
} // namespace CGAL_tubes

#endif // CGAL_TUBES_INTERNAL_SURFACE_TRIANGULATION_H
