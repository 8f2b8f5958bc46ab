// Copyright (c) 2026 CGAL_tubes developers.
// SPDX-License-Identifier: GPL-3.0-or-later
// Stage 2 against a segmentation (paper 3.3, DESIGN 5, issue 16): volumes made from known shapes
// (elliptical, bent elliptical, flattened bifurcation, stenosis) on anisotropic, rotated grids
// with a non-zero origin; the refined mesh must follow the true surface far better than the
// centerline-only refinement, and stay valid. Then the placement errors, and the real aorta.

#include <CGAL_tubes/Centerline_graph.h>
#include <CGAL_tubes/Segmentation_external_force.h>
#include <CGAL_tubes/Segmentation_inside.h>
#include <CGAL_tubes/Segmentation_placement.h>
#include <CGAL_tubes/Volume_image.h>
#include <CGAL_tubes/internal/segmentation_distances.h>
#include <CGAL_tubes/internal/segmentation_search.h>
#include <CGAL_tubes/IO/read_centerline.h>
#include <CGAL_tubes/IO/read_volume.h>
#include <CGAL_tubes/IO/write_volume.h>
#include <CGAL_tubes/make_tube_mesh.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>

#include <catch2/catch.hpp>

#include "test_utilities.h"

#include <sys/wait.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <functional>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Mesh = CGAL::Surface_mesh<K::Point_3>;
using V3 = std::array<double, 3>;
using CGAL_tubes::Volume_image;

V3 add(const V3& a, const V3& b) { return {{a[0] + b[0], a[1] + b[1], a[2] + b[2]}}; }
V3 sub(const V3& a, const V3& b) { return {{a[0] - b[0], a[1] - b[1], a[2] - b[2]}}; }
V3 mul(const V3& a, double s) { return {{a[0] * s, a[1] * s, a[2] * s}}; }
double dot(const V3& a, const V3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
V3 cross(const V3& a, const V3& b)
{
  return {{a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]}};
}
V3 unit(const V3& a) { return mul(a, 1 / std::sqrt(dot(a, a))); }

/// A known shape: f < 0 inside (millimetres, about a signed distance near the surface), its
/// world box and a centerline with round radii.
struct Shape
{
  std::function<double(const V3&)> f;
  V3 lo, hi;
  CGAL_tubes::Centerline_graph<K> centerline;
};

/// An elliptical capsule around the segment a-b: semi-axes `major` along e1 and `minor` across,
/// its ends closed by half-ellipsoids of axial semi-axis sqrt(major minor), the round radius.
std::function<double(const V3&)> elliptic_capsule(V3 a, V3 b, V3 e1, double major, double minor)
{
  const V3 t = unit(sub(b, a));
  const V3 u = unit(sub(e1, mul(t, dot(e1, t))));
  const V3 w = cross(t, u);
  const double len = std::sqrt(dot(sub(b, a), sub(b, a))), round = std::sqrt(major * minor);
  return [=](const V3& p) {
    const V3 q = sub(p, a);
    const double s = dot(q, t), sc = std::clamp(s, 0.0, len);
    const V3 d = sub(q, mul(t, sc));
    const double x = dot(d, u) / major, y = dot(d, w) / minor, z = (s - sc) / round;
    return (std::sqrt(x * x + y * y + z * z) - 1) * minor;
  };
}

/// Adds a polyline of samples (x, y, z, r) to `g`, starting at vertex `from` if given.
std::size_t add_polyline(CGAL_tubes::Centerline_graph<K>& g, const std::vector<std::array<double, 4>>& s,
                         std::size_t from = std::size_t(-1))
{
  std::size_t last = from;
  for(const auto& x : s)
  {
    const auto v = add_vertex(g);
    g[v].point = K::Point_3(x[0], x[1], x[2]);
    g[v].radius = x[3];
    if(last != std::size_t(-1)) add_edge(last, v, g);
    last = v;
  }
  return last;
}

std::vector<std::array<double, 4>> segment_samples(V3 a, V3 b, double r, double step, bool include_a = true)
{
  std::vector<std::array<double, 4>> out;
  const double len = std::sqrt(dot(sub(b, a), sub(b, a)));
  const int n = int(std::ceil(len / step));
  for(int i = include_a ? 0 : 1; i <= n; ++i)
  {
    const V3 p = add(a, mul(sub(b, a), double(i) / n));
    out.push_back({{p[0], p[1], p[2], r}});
  }
  return out;
}

// The four shapes of the issue; every one about 20-25 mm long, 2-3 mm in radius.

Shape elliptic_tube()
{
  Shape s;
  const double major = 4, minor = 2;
  s.f = elliptic_capsule({{0, 0, -10}}, {{0, 0, 10}}, {{1, 0.3, 0}}, major, minor);
  s.lo = {{-5, -5, -14}};
  s.hi = {{5, 5, 14}};
  add_polyline(s.centerline, segment_samples({{0, 0, -10}}, {{0, 0, 10}}, std::sqrt(major * minor), 1.0));
  return s;
}

Shape bent_elliptic_tube()
{
  Shape s;
  const double R = 12, major = 3, minor = 1.5, round = std::sqrt(major * minor), span = M_PI / 2;
  // A quarter circle of radius R around the origin in the xy plane, flattened in the plane (the
  // minor axis radial, the major one along z).
  auto arc_point = [&](double phi) { return V3{{R * std::cos(phi), R * std::sin(phi), 0}}; };
  auto cap = [=](double phi, double outward) {
    const V3 e{{R * std::cos(phi), R * std::sin(phi), 0}};
    const V3 radial{{std::cos(phi), std::sin(phi), 0}};
    const V3 tangent{{-std::sin(phi) * outward, std::cos(phi) * outward, 0}};
    return [=](const V3& p) {
      const V3 q = sub(p, e);
      if(dot(q, tangent) < 0) return 1e9; // the half-ellipsoid beyond the end only
      const double x = dot(q, radial) / minor, y = q[2] / major, z = std::max(0.0, dot(q, tangent)) / round;
      return (std::sqrt(x * x + y * y + z * z) - 1) * minor;
    };
  };
  const auto start = cap(0, -1), end = cap(span, 1);
  s.f = [=](const V3& p) {
    const double phi = std::atan2(p[1], p[0]);
    double v = std::min(start(p), end(p));
    if(phi >= 0 && phi <= span)
    {
      const double u = (std::hypot(p[0], p[1]) - R) / minor, w = p[2] / major;
      v = std::min(v, (std::sqrt(u * u + w * w) - 1) * minor);
    }
    return v;
  };
  s.lo = {{-3, -3, -4}};
  s.hi = {{15, 15, 4}};
  std::vector<std::array<double, 4>> samples;
  for(int i = 0; i <= 24; ++i)
  {
    const V3 p = arc_point(span * i / 24);
    samples.push_back({{p[0], p[1], p[2], round}});
  }
  add_polyline(s.centerline, samples);
  return s;
}

Shape flattened_bifurcation()
{
  Shape s;
  const V3 j{{0, 0, 0}}, root{{0, 0, -10}};
  const double angle = M_PI / 6, len = 11, r0 = 2.2, major = 2.6, minor = 1.3;
  const V3 left{{-len * std::sin(angle), 0, len * std::cos(angle)}}, right{{len * std::sin(angle), 0, len * std::cos(angle)}};
  const auto parent = elliptic_capsule(root, j, {{1, 0, 0}}, r0, r0);
  // The children are flattened across the bifurcation's plane (their major axis along y).
  const auto a = elliptic_capsule(j, left, {{0, 1, 0}}, major, minor);
  const auto b = elliptic_capsule(j, right, {{0, 1, 0}}, major, minor);
  s.f = [=](const V3& p) { return std::min(parent(p), std::min(a(p), b(p))); };
  s.lo = {{-9, -4, -13}};
  s.hi = {{9, 4, 13}};
  const double rc = std::sqrt(major * minor);
  const std::size_t jv = add_polyline(s.centerline, segment_samples(root, j, r0, 1.0));
  add_polyline(s.centerline, segment_samples(j, left, rc, 1.0, false), jv);
  add_polyline(s.centerline, segment_samples(j, right, rc, 1.0, false), jv);
  return s;
}

/// A round tube of radius r whose radius halves over two radii of length (a cosine bump); the
/// centerline keeps the round radius r throughout: only the segmentation knows the stenosis.
Shape stenosis()
{
  Shape s;
  const double r = 2.5, half = 10;
  s.f = [=](const V3& p) {
    const double z = std::clamp(p[2], -half, half);
    const double narrowing = std::abs(z) < r ? 0.25 * (1 + std::cos(M_PI * z / r)) : 0;
    const double rz = r * (1 - narrowing);
    const double rho = std::hypot(p[0], p[1]), dz = p[2] - z;
    return std::sqrt(rho * rho + dz * dz) - rz;
  };
  s.lo = {{-4, -4, -14}};
  s.hi = {{4, 4, 14}};
  add_polyline(s.centerline, segment_samples({{0, 0, -half}}, {{0, 0, half}}, r, 1.0));
  return s;
}

/// The grid of every test: anisotropic, rotated (30 degrees about z, then 20 about x), its origin
/// wherever the shape's box puts voxel (0, 0, 0).
Volume_image grid_around(const Shape& s, std::array<double, 3> spacing, bool rotated)
{
  Volume_image v;
  v.spacing = spacing;
  const double a = rotated ? M_PI / 6 : 0, b = rotated ? M_PI / 9 : 0;
  const double rz[3][3] = {{std::cos(a), -std::sin(a), 0}, {std::sin(a), std::cos(a), 0}, {0, 0, 1}};
  const double rx[3][3] = {{1, 0, 0}, {0, std::cos(b), -std::sin(b)}, {0, std::sin(b), std::cos(b)}};
  for(int r = 0; r < 3; ++r)
    for(int c = 0; c < 3; ++c)
    {
      v.direction[r][c] = 0;
      for(int k = 0; k < 3; ++k) v.direction[r][c] += rz[r][k] * rx[k][c];
    }
  V3 lo{{1e300, 1e300, 1e300}}, hi{{-1e300, -1e300, -1e300}};
  for(int c = 0; c < 8; ++c)
  {
    const V3 w{{(c & 1) ? s.hi[0] : s.lo[0], (c & 2) ? s.hi[1] : s.lo[1], (c & 4) ? s.hi[2] : s.lo[2]}};
    const V3 ijk = v.index_of_world(w);
    for(int k = 0; k < 3; ++k) { lo[k] = std::min(lo[k], ijk[k]); hi[k] = std::max(hi[k], ijk[k]); }
  }
  const V3 first{{std::floor(lo[0]), std::floor(lo[1]), std::floor(lo[2])}};
  v.origin = v.world_of_index(first);
  for(int k = 0; k < 3; ++k) v.size[k] = std::size_t(std::ceil(hi[k]) - first[k]) + 1;
  v.values.assign(v.voxel_count(), 0.f);
  return v;
}

enum class Kind { binary, labels, fraction, level_set };

/// The shape sampled at voxel centres as a segmentation tool would write it.
Volume_image segmentation_of(const Shape& s, Kind kind, bool rotated = true)
{
  Volume_image v = grid_around(s, {{0.5, 0.6, 0.7}}, rotated);
  const double voxel = 0.5;
  for(std::size_t k = 0; k < v.size[2]; ++k)
    for(std::size_t j = 0; j < v.size[1]; ++j)
      for(std::size_t i = 0; i < v.size[0]; ++i)
      {
        const double f = s.f(v.world_of_index({{double(i), double(j), double(k)}}));
        float& x = v.values[v.linear_index(i, j, k)];
        switch(kind)
        {
          case Kind::binary: x = f < 0 ? 1.f : 0.f; break;
          case Kind::labels: x = f < 0 ? 3.f : (i < 3 && j < 3 ? 1.f : 0.f); break; // label 3; a stray label 1
          case Kind::fraction: x = float(std::clamp(0.5 - f / voxel, 0.0, 1.0)); break; // partial volume
          case Kind::level_set: x = float(f); break;
        }
      }
  v.pixel_type = kind == Kind::level_set || kind == Kind::fraction ? "float32" : "uint8";
  return v;
}

/// The true surface's points: zero crossings of the analytic f on the edges of a fine grid
/// (a tenth of a voxel; the linear root is then exact to a few thousandths of a voxel).
std::vector<V3> analytic_surface_points(const Shape& s)
{
  Volume_image fine;
  fine.spacing = {{0.1, 0.1, 0.1}};
  fine.origin = s.lo;
  for(int k = 0; k < 3; ++k) fine.size[k] = std::size_t((s.hi[k] - s.lo[k]) / 0.1) + 1;
  fine.values.resize(fine.voxel_count());
  for(std::size_t k = 0; k < fine.size[2]; ++k)
    for(std::size_t j = 0; j < fine.size[1]; ++j)
      for(std::size_t i = 0; i < fine.size[0]; ++i)
        fine.values[fine.linear_index(i, j, k)] = float(s.f(fine.world_of_index({{double(i), double(j), double(k)}})));
  CGAL_tubes::internal::World_box all;
  all.lo = s.lo;
  all.hi = s.hi;
  return CGAL_tubes::internal::segmentation_surface_points(fine, all, 20000);
}

struct Figures
{
  CGAL_tubes::Tube_meshing_report report;
  CGAL_tubes::Segmentation_distance truth; ///< against the analytic surface, voxel = 0.5 mm
};

Figures mesh_against(const Shape& s, const std::vector<V3>& truth_points, const Volume_image* volume,
                     CGAL_tubes::Segmentation_parameters sp = {})
{
  Mesh simplex, triangles;
  CGAL_tubes::Tube_meshing_parameters p;
  p.accuracy_samples = 2000;
  p.segmentation = sp;
  p.segmentation.distance_samples = 4000;
  if(volume) p.segmentation.volume = std::make_shared<const Volume_image>(*volume);
  Figures out;
  out.report = CGAL_tubes::make_tube_mesh(s.centerline, simplex, triangles, CGAL_tubes::parameters::meshing_parameters(p));
  out.truth = CGAL_tubes::internal::segmentation_distance(triangles, get(CGAL::vertex_point, triangles), s.f,
                                                          truth_points, 0.5, 3.0, 4000, 7);
  return out;
}

/// `v` written by the library's writer to `name` in the system's temporary folder and read back:
/// the same grid, geometry and values (what the segmentation force then reads).
Volume_image through_file(const Volume_image& v, const std::string& name)
{
  const std::string path = (std::filesystem::temp_directory_path() / ("cgal_tubes_test_segmentation_" + name)).string();
  CGAL_tubes::IO::write_volume(path, v);
  Volume_image r = CGAL_tubes::IO::read_volume(path);
  std::filesystem::remove(path);
  REQUIRE(r.size == v.size);
  REQUIRE(r.values == v.values);
  for(int a = 0; a < 3; ++a)
  {
    CHECK(r.spacing[a] == Approx(v.spacing[a]).epsilon(1e-5));
    CHECK(r.origin[a] == Approx(v.origin[a]).margin(1e-4));
    for(int c = 0; c < 3; ++c) CHECK(r.direction[a][c] == Approx(v.direction[a][c]).margin(1e-5));
  }
  return r;
}

/// The acceptance of issue 16 on one shape: valid, mean <= 0.5 voxel and p95 <= 1 voxel from the
/// true surface in both directions, and clearly better than the centerline-only refinement: at
/// most half its mean, or with `compare_p95` its 95th percentile (where the centerline's round
/// radii are right along most of the tube, as around a stenosis, the mean dilutes the difference).
void check_follows(const std::string& name, const Shape& s, const Volume_image& v,
                   const CGAL_tubes::Segmentation_parameters& sp, const std::string& expected_mode,
                   bool compare_p95 = false)
{
  const std::vector<V3> truth = analytic_surface_points(s);
  const Figures with = mesh_against(s, truth, &v, sp);
  const Figures without = mesh_against(s, truth, nullptr);
  std::cout << name << ": segmentation force mean/p95 " << with.truth.mean_voxels() << " / " << with.truth.p95_voxels()
            << " voxels; centerline only " << without.truth.mean_voxels() << " / " << without.truth.p95_voxels()
            << "; pulled " << with.report.segmentation.vertices_on_segmentation << " of "
            << with.report.segmentation.vertices << " vertices; report: "
            << with.report.segmentation.after.summary() << "\n";
  INFO(with.report.message);
  REQUIRE(with.report.valid());
  REQUIRE(without.report.valid());
  CHECK(with.report.segmentation.mode == expected_mode);
  CHECK(with.truth.unresolved == 0);
  CHECK(with.truth.mean_voxels() <= 0.5);
  CHECK(with.truth.p95_voxels() <= 1.0);
  if(compare_p95) CHECK(with.truth.p95_voxels() <= 0.5 * without.truth.p95_voxels());
  else CHECK(with.truth.mean_voxels() <= 0.5 * without.truth.mean_voxels());
  // The report's own figures, against the sampled segmentation, say the same.
  REQUIRE(with.report.segmentation.has_before);
  REQUIRE(with.report.segmentation.has_after);
  CHECK(with.report.segmentation.after.mean_voxels() < with.report.segmentation.before.mean_voxels());
  CHECK(with.report.segmentation.after.mean_voxels() <= 0.5);
}

} // namespace

TEST_CASE("the closest outward crossing is found sub-voxel, entries into other structures are not",
          "[segmentation][search]")
{
  // f = |x| - 1 along x: from x = 0.3 the outward crossing is at +0.7, and from x = -2 (outside,
  // the normal pointing to -x) the only outward crossing is at t = 1 (x = -1... entering at -1
  // going +x is inward, so none within reach 0.5).
  auto f = [](const V3& p) { return std::abs(p[0]) - 1; };
  const auto t = CGAL_tubes::internal::closest_crossing(f, {{0.3, 0, 0}}, {{1, 0, 0}}, 2.0, 0.5, true, 1e-6);
  REQUIRE(t);
  CHECK(*t == Approx(0.7).margin(1e-5));
  const auto back = CGAL_tubes::internal::closest_crossing(f, {{1.4, 0, 0}}, {{1, 0, 0}}, 2.0, 0.5, true, 1e-6);
  REQUIRE(back);
  CHECK(*back == Approx(-0.4).margin(1e-5));
  CHECK(!CGAL_tubes::internal::closest_crossing(f, {{-2, 0, 0}}, {{1, 0, 0}}, 1.5, 0.5, true, 1e-6));
  CHECK(CGAL_tubes::internal::closest_crossing(f, {{-2, 0, 0}}, {{1, 0, 0}}, 1.5, 0.5, false, 1e-6));
}

TEST_CASE("what is inside: detected from the values, each mode one sub-voxel function", "[segmentation][inside]")
{
  Volume_image v;
  v.size = {{4, 1, 1}};
  v.values = {0, 0, 1, 1};
  CGAL_tubes::Segmentation_parameters sp;
  const CGAL_tubes::Segmentation_inside binary(v, sp);
  CHECK(binary.mode() == CGAL_tubes::Segmentation_mode::nonzero);
  CHECK(binary.detected());
  CHECK(binary({{1.5, 0, 0}}) == Approx(0)); // the surface halfway between the voxel centres
  v.values = {-1.5f, -0.5f, 0.5f, 1.5f};
  const CGAL_tubes::Segmentation_inside level_set(v, sp);
  CHECK(level_set.mode() == CGAL_tubes::Segmentation_mode::level_set);
  CHECK(level_set({{1.25, 0, 0}}) == Approx(-0.25));
  v.values = {1, 0.75f, 0.25f, 0};
  const CGAL_tubes::Segmentation_inside fraction(v, sp);
  CHECK(fraction.mode() == CGAL_tubes::Segmentation_mode::threshold);
  CHECK(fraction({{1.5, 0, 0}}) == Approx(0));
  v.values = {0, 2, 5, 2};
  sp.mode = CGAL_tubes::Segmentation_mode::label;
  sp.label = 2;
  const CGAL_tubes::Segmentation_inside label(v, sp);
  CHECK(label({{1, 0, 0}}) < 0);
  CHECK(label({{2, 0, 0}}) > 0);
  v.values = {-100, 30, 1200, 40}; // a CT: whole numbers with negatives
  sp.mode = CGAL_tubes::Segmentation_mode::automatic;
  v.source = "ct.nii.gz";
  CHECK_THROWS_WITH(CGAL_tubes::Segmentation_inside(v, sp), Catch::Contains("ct.nii.gz") && Catch::Contains("say what is inside"));
}

TEST_CASE("segmentation force: elliptical tube (2:1), binary volume", "[segmentation][shapes]")
{
  const Shape s = elliptic_tube();
#ifdef CGAL_TUBES_HAS_NIFTI
  const std::string file = "elliptic.nii.gz";
#else
  const std::string file = "elliptic.mha";
#endif
  check_follows("elliptic tube", s, through_file(segmentation_of(s, Kind::binary), file), {}, "nonzero");
}

TEST_CASE("segmentation force: bent elliptical tube, level set", "[segmentation][shapes]")
{
  const Shape s = bent_elliptic_tube();
  check_follows("bent elliptic tube", s, through_file(segmentation_of(s, Kind::level_set), "bent.mha"), {}, "level_set");
}

TEST_CASE("segmentation force: bifurcation with flattened branches, fractional segmentation", "[segmentation][shapes]")
{
  const Shape s = flattened_bifurcation();
#ifdef CGAL_TUBES_HAS_NRRD
  const std::string file = "bifurcation.nrrd";
#else
  const std::string file = "bifurcation.mha";
#endif
  check_follows("flattened bifurcation", s, through_file(segmentation_of(s, Kind::fraction), file), {}, "threshold");
}

TEST_CASE("segmentation force: stenosis the centerline does not know, label volume", "[segmentation][shapes]")
{
  const Shape s = stenosis();
  CGAL_tubes::Segmentation_parameters sp;
  sp.mode = CGAL_tubes::Segmentation_mode::label;
  sp.label = 3;
  // INR stores no direction: this grid is anisotropic with a non-zero origin, not rotated.
  check_follows("stenosis", s, through_file(segmentation_of(s, Kind::labels, false), "stenosis.inr"), sp, "label", true);
}

TEST_CASE("segmentation placement: a volume beside the centerline, voxel indices, VMTK's frame",
          "[segmentation][errors]")
{
  const Shape s = stenosis();
  Volume_image v = segmentation_of(s, Kind::binary);
  v.source = "seg.nrrd";
  std::vector<V3> points;
  for(auto range = vertices(s.centerline); range.first != range.second; ++range.first)
  {
    const auto& q = s.centerline[*range.first].point;
    points.push_back(V3{{q.x(), q.y(), q.z()}});
  }
  using CGAL_tubes::Volume_direction_policy;
  const auto fine = CGAL_tubes::check_segmentation_placement(v, points, Volume_direction_policy::automatic);
  CHECK(fine.ok);
  CHECK(fine.frame == Volume_direction_policy::honour);
  CHECK(fine.fraction_in_volume == 1.0);

  // Moved 100 mm along world y: refused, naming the file, the axis and the gap.
  Volume_image beside = v;
  beside.origin[1] += 100;
  const auto far = CGAL_tubes::check_segmentation_placement(beside, points, Volume_direction_policy::automatic);
  CHECK(!far.ok);
  CHECK_THAT(far.message, Catch::Contains("seg.nrrd") && Catch::Contains("does not overlap") &&
                            Catch::Contains("along world axis y"));

  // The centerline in voxel indices of a volume far from the world origin.
  Volume_image shifted = v;
  shifted.origin = {{200, 200, 200}};
  std::vector<V3> as_indices;
  for(const auto& p : points) as_indices.push_back(add(mul(p, 0.2), {{10, 10, 10}}));
  const auto idx = CGAL_tubes::check_segmentation_placement(shifted, as_indices, Volume_direction_policy::automatic);
  CHECK(!idx.ok);
  CHECK_THAT(idx.message, Catch::Contains("voxel indices"));

  // VTK image coordinates: the centerline in origin + spacing * index, the direction ignored with a note.
  Volume_image flipped = v;
  flipped.direction = {{{{-1, 0, 0}}, {{0, -1, 0}}, {{0, 0, 1}}}};
  flipped.origin = {{-5, -5, -15}};
  const auto vmtk = CGAL_tubes::check_segmentation_placement(flipped, points, Volume_direction_policy::automatic);
  CHECK(vmtk.ok);
  CHECK(vmtk.frame == Volume_direction_policy::ignore);
  CHECK_THAT(vmtk.note, Catch::Contains("without its direction matrix") && Catch::Contains("seg.nrrd"));
  const auto strict = CGAL_tubes::check_segmentation_placement(flipped, points, Volume_direction_policy::honour);
  CHECK(!strict.ok);
  CHECK_THAT(strict.message, Catch::Contains("--volume-direction ignore"));

  // RAS against LPS (the shared VMTK aorta): the centerline with world x and y negated.
  std::vector<V3> ras;
  for(const auto& p : points) ras.push_back(V3{{-p[0] + 40, -p[1] + 40, p[2]}});
  Volume_image lps = v;
  for(int r = 0; r < 2; ++r) lps.origin[r] -= 40; // so that no frame but the negated one fits
  const auto negated = CGAL_tubes::check_segmentation_placement(lps, ras, Volume_direction_policy::automatic);
  CHECK(negated.ok);
  CHECK(negated.frame == Volume_direction_policy::negate_xy);
  CHECK_THAT(negated.note, Catch::Contains("x and y negated"));

  // Through the pipeline: INVALID_INPUT with that message, nothing built.
  Mesh simplex, triangles;
  const auto report = CGAL_tubes::make_tube_mesh(s.centerline, simplex, triangles,
                                                 CGAL_tubes::parameters::segmentation(beside));
  CHECK(report.status == CGAL_tubes::Tube_meshing_status::INVALID_INPUT);
  CHECK_THAT(report.message, Catch::Contains("along world axis y"));
  CHECK(num_faces(triangles) == 0);
}

TEST_CASE("segmentation force on the VMTK aorta and its level set", "[segmentation][real]")
{
  const std::string dir = std::string(CGAL_TUBES_SHARED_DATA);
  const std::string centerline = dir + "/vessels/vmtk_aorta-centerline.vtp";
  const std::string volume = dir + "/volumes/vmtk_aorta-final-levelset.mha";
  if(!std::filesystem::exists(centerline) || !std::filesystem::exists(volume))
  {
    WARN("shared data absent: " << centerline << ", " << volume);
    return;
  }
  const auto in = CGAL_tubes::IO::read_centerline<K>(centerline);
  CGAL_tubes::Tube_meshing_parameters p;
  p.accuracy_samples = 2000;
  p.segmentation.volume = std::make_shared<const Volume_image>(CGAL_tubes::IO::read_volume(volume));
  p.segmentation.distance_samples = 5000;
  Mesh simplex, triangles;
  const auto with = CGAL_tubes::make_tube_mesh(in.graph, simplex, triangles,
                                               CGAL_tubes::parameters::meshing_parameters(p).roots(in.roots));
  p.segmentation.pull = false;
  Mesh simplex0, triangles0;
  const auto without = CGAL_tubes::make_tube_mesh(in.graph, simplex0, triangles0,
                                                  CGAL_tubes::parameters::meshing_parameters(p).roots(in.roots));
  std::cout << "aorta: segmentation force " << with.segmentation.after.summary() << "\n       centerline only "
            << without.segmentation.after.summary() << "\n       note: " << with.segmentation.placement_note << "\n";
  INFO(with.message);
  REQUIRE(with.valid());
  REQUIRE(without.valid());
  CHECK(with.segmentation.mode == "level_set");
  CHECK(with.segmentation.placement == "xy_negated"); // the centerline in RAS, the MetaImage in LPS
  CHECK(with.segmentation.after.mean_voxels() <= 0.5);
  CHECK(with.segmentation.after.mean_voxels() < without.segmentation.after.mean_voxels());
}

TEST_CASE("cgal_tubes mesh --segmentation: errors exit 2 naming the file and the cause", "[segmentation][cli][errors]")
{
  test_utilities::Temp_dir dir("segmentation_cli");
  // The stenosis' centerline as SWC (id type x y z r parent), its volume written beside it, then moved.
  std::string swc;
  for(int i = 0; i <= 20; ++i)
    swc += std::to_string(i + 1) + " 3 0 0 " + std::to_string(i - 10) + " 2.5 " + (i == 0 ? "-1" : std::to_string(i)) + "\n";
  const std::string centerline = dir.write("stenosis.swc", swc);
  const Shape s = stenosis();
  Volume_image v = segmentation_of(s, Kind::binary);
  v.origin[1] += 100;
  const std::string moved = dir / "moved.mha";
  CGAL_tubes::IO::write_volume(moved, v);
  auto run = [&](const std::vector<std::string>& args, std::string& err) {
    std::string cmd = std::string("'") + CGAL_TUBES_CLI + "'";
    for(const auto& a : args) cmd += " '" + a + "'";
    const std::string err_file = dir / "stderr.txt";
    cmd += " >'" + (dir / "stdout.txt") + "' 2>'" + err_file + "'";
    const int status = std::system(cmd.c_str());
    err = test_utilities::read_file(err_file);
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  };
  std::string err;
  CHECK(run({"mesh", centerline, "--segmentation", moved, "-o", dir / "out.off"}, err) == 2);
  CHECK_THAT(err, Catch::Contains("moved.mha") && Catch::Contains("does not overlap") && Catch::Contains("along world axis y"));
  CHECK(!std::filesystem::exists(dir / "out.off"));
  CHECK(run({"mesh", centerline, "--segmentation", dir / "missing.nii.gz", "-o", dir / "out.off"}, err) == 2);
  CHECK_THAT(err, Catch::Contains("missing.nii.gz"));
  CHECK(run({"mesh", centerline, "--segmentation", moved, "--volume-direction", "sideways", "-o", dir / "out.off"}, err) == 1);
  CHECK_THAT(err, Catch::Contains("--volume-direction"));
}
