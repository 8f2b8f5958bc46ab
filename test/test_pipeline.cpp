// Copyright (c) 2026 CGAL_tubes developers.
// SPDX-License-Identifier: GPL-3.0-or-later
// make_tube_mesh(): the named parameters (ours chained with CGAL's), the kernels and mesh types it
// accepts, the README's minimal example against the command line, and the meshes of one neuron
// read from the formats that describe neurons (ASC and SWC).

#include "fixtures.h"
#include "morphology_writers.h"

#include <CGAL_tubes/IO/read_ASC.h>
#include <CGAL_tubes/IO/read_SWC.h>

#include <CGAL_tubes/make_tube_mesh.h>
#include <CGAL_tubes/parameters.h>

#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/bbox.h>
#include <CGAL/Polygon_mesh_processing/connected_components.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Polyhedron_3.h>
#include <CGAL/Side_of_triangle_mesh.h>
#include <CGAL/Simple_cartesian.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/boost/graph/graph_traits_Polyhedron_3.h>
#include <CGAL/boost/graph/helpers.h>

#include <catch2/catch.hpp>

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace params = CGAL_tubes::parameters;
namespace np = CGAL_tubes::internal_np;
using Epick = CGAL::Exact_predicates_inexact_constructions_kernel;
using Epeck = CGAL::Exact_predicates_exact_constructions_kernel;
using SC = CGAL::Simple_cartesian<double>;
using Epick_SM = CGAL::Surface_mesh<Epick::Point_3>;

} // namespace

TEST_CASE("a chain mixes CGAL's named parameters and ours, and get_parameter finds each", "[parameters]")
{
  const auto chain = params::alpha(0.25).number_of_iterations(7).beta(0.5).random_seed(3u).geom_traits(Epick())
                       .resolution(std::string("fine")).vertex_point_map(1);
  CHECK(params::get_parameter(chain, np::alpha) == 0.25);
  CHECK(params::get_parameter(chain, CGAL::internal_np::number_of_iterations) == 7);
  CHECK(params::get_parameter(chain, np::beta) == 0.5);
  CHECK(params::get_parameter(chain, CGAL::internal_np::random_seed) == 3u);
  CHECK(params::get_parameter(chain, CGAL::internal_np::vertex_point) == 1);
  CHECK(params::get_parameter(chain, np::resolution) == "fine");
  STATIC_REQUIRE(params::is_default_parameter<decltype(chain), np::gamma_t>::value);
  CHECK(params::choose_parameter(params::get_parameter(chain, np::gamma), 0.4) == 0.4);
  // CGAL's own chains are read the same way.
  CHECK(params::get_parameter(CGAL::parameters::number_of_iterations(3), CGAL::internal_np::number_of_iterations) == 3);
}

TEST_CASE("defaults are Tube_meshing_parameters(); meshing_parameters seeds, each knob overrides", "[parameters]")
{
  using CGAL_tubes::internal::tube_meshing_parameters_from;
  const CGAL_tubes::Tube_meshing_parameters defaults;
  CHECK(defaults.refinement.iterations == 100); // stage 2 runs by default, as on the command line
  CHECK(defaults.refinement.alpha == 0.0);
  CHECK(defaults.refinement.beta == 0.5);
  CHECK(defaults.refinement.gamma == 0.4);
  CHECK(defaults.refinement.keep_min_angle);
  const auto d = tube_meshing_parameters_from(params::default_values());
  CHECK(d.refinement.iterations == defaults.refinement.iterations);
  CHECK(d.initial_mesh.relative_chord_tolerance == defaults.initial_mesh.relative_chord_tolerance);

  CGAL_tubes::Tube_meshing_parameters seed;
  seed.refinement.iterations = 12;
  seed.repair_rounds = 2;
  const auto p = tube_meshing_parameters_from(params::meshing_parameters(seed).alpha(0.3).resolution("fine"));
  CHECK(p.refinement.iterations == 12);
  CHECK(p.repair_rounds == 2);
  CHECK(p.refinement.alpha == 0.3);
  CHECK(p.initial_mesh.relative_chord_tolerance == CGAL_tubes::tube_meshing_preset("fine").initial_mesh.relative_chord_tolerance);
  CHECK(tube_meshing_parameters_from(params::number_of_iterations(0)).refinement.iterations == 0);

  // The fine retry runs at the compact preset only, and not where a resolution is asked for by
  // name (make_tube_mesh.h, manual section 8), unless fine_retry is given too.
  CHECK(defaults.fine_retry);
  CHECK(d.fine_retry);
  CHECK(CGAL_tubes::has_tube_resolution(defaults, "compact"));
  CHECK_FALSE(CGAL_tubes::has_tube_resolution(defaults, "fine"));
  CHECK(CGAL_tubes::has_tube_resolution(p, "fine"));
  CHECK_FALSE(CGAL_tubes::has_tube_resolution(p, "compact"));
  CHECK_FALSE(p.fine_retry);
  CHECK_FALSE(tube_meshing_parameters_from(params::resolution("compact")).fine_retry);
  CHECK(tube_meshing_parameters_from(params::resolution("compact").fine_retry(true)).fine_retry);
  CHECK_FALSE(tube_meshing_parameters_from(params::fine_retry(false)).fine_retry);
  const auto own_rings = tube_meshing_parameters_from(params::ring_tolerance(0.05));
  CHECK(own_rings.fine_retry);
  CHECK_FALSE(CGAL_tubes::has_tube_resolution(own_rings, "compact"));
  CHECK_FALSE(CGAL_tubes::has_tube_resolution(own_rings, "fine"));
}

TEST_CASE("every documented named parameter compiles once and is honoured", "[parameters][make_tube_mesh]")
{
  const auto in = fixtures::make<Epick>("y_symmetric");
  Epick_SM mesh, triangles;
  auto labels = mesh.add_property_map<Epick_SM::Face_index, CGAL_tubes::Tube_face_label>("f:label").first;
  auto triangle_labels = triangles.add_property_map<Epick_SM::Face_index, CGAL_tubes::Tube_face_label>("f:label").first;
  std::size_t visited = 0;
  auto count = [&visited](const CGAL_tubes::Refinement_iteration_stats&) { ++visited; };
  const auto report = CGAL_tubes::make_tube_mesh(
    in.graph, mesh, triangles,
    params::vertex_point_map(CGAL_tubes::centerline_point_map(in.graph))
      .vertex_radius_map(CGAL_tubes::centerline_radius_map(in.graph))
      .vertex_normal_map(CGAL_tubes::centerline_normal_map(in.graph))
      .roots(in.roots)
      .geom_traits(Epick())
      .face_patch_map(labels)
      .triangle_patch_map(triangle_labels)
      .visitor(count)
      .meshing_parameters(CGAL_tubes::Tube_meshing_parameters())
      .resolution("compact")
      .influence_factor(1.0)
      .ring_tolerance(0.077)
      .snap_to_creases(true)
      .repair_rounds(8)
      .number_of_iterations(3)
      .alpha(0.0)
      .beta(0.5)
      .gamma(0.4)
      .rigidity(1)
      .fit_surface(true)
      .triangulate_near_surface(true)
      .compute_accuracy(true)
      .accuracy_samples(500)
      .random_seed(1u));
  REQUIRE(report.valid());
  CHECK(report.refined);
  CHECK(report.refinement.iterations <= 3);
  CHECK(visited == report.refinement.iterations);
  CHECK(report.has_accuracy);
  CHECK(report.accuracy.ideal_to_mesh_rel.samples == 500);
  std::size_t junction_faces = 0, junction_triangles = 0;
  for(auto f : faces(mesh)) junction_faces += labels[f].kind == CGAL_tubes::Tube_face_kind::JUNCTION;
  for(auto f : faces(triangles)) junction_triangles += triangle_labels[f].kind == CGAL_tubes::Tube_face_kind::JUNCTION;
  CHECK(junction_faces > 0);
  CHECK(junction_triangles > 0);

  SECTION("number_of_iterations(0) skips stage 2, compute_accuracy(false) the measurement")
  {
    Epick_SM m;
    const auto r = CGAL_tubes::make_tube_mesh(in.graph, m, params::number_of_iterations(0).compute_accuracy(false));
    CHECK(r.valid());
    CHECK(!r.refined);
    CHECK(!r.has_accuracy);
  }
}

TEST_CASE("the library's defaults are those of Tube_meshing_parameters(), in every form", "[make_tube_mesh]")
{
  const auto in = fixtures::make<Epick>("t_junction");
  const auto topology = CGAL_tubes::make_centerline_topology(in.graph, CGAL_tubes::centerline_point_map(in.graph),
                                                             CGAL_tubes::centerline_radius_map(in.graph), in.roots);
  Epick_SM a, b, ta, tb;
  const auto ra = CGAL_tubes::make_tube_mesh(in.graph, a, ta, params::roots(in.roots));
  const auto rb = CGAL_tubes::make_tube_mesh(topology, b, tb, CGAL_tubes::Tube_meshing_parameters());
  CHECK(ra.refined);
  CHECK(ra.refinement.iterations == rb.refinement.iterations);
  REQUIRE(a.number_of_vertices() == b.number_of_vertices());
  bool same = true;
  for(std::size_t i = 0; i < a.number_of_vertices(); ++i)
    same = same && a.point(Epick_SM::Vertex_index(i)) == b.point(Epick_SM::Vertex_index(i));
  CHECK(same);
}

namespace {

template <typename K, template <typename> class Mesh_of>
struct Configuration
{
  using Kernel = K;
  using Mesh = Mesh_of<K>;
};
template <typename K> using Surface_mesh_of = CGAL::Surface_mesh<typename K::Point_3>;
template <typename K> using Polyhedron_of = CGAL::Polyhedron_3<K>;

template <typename Mesh>
long long euler_characteristic(const Mesh& m)
{
  return (long long)num_vertices(m) - (long long)num_edges(m) + (long long)num_faces(m);
}

} // namespace

TEMPLATE_TEST_CASE("make_tube_mesh works with Epick, Epeck, Simple_cartesian and Surface_mesh, Polyhedron_3",
                   "[make_tube_mesh][kernels]", (Configuration<Epick, Surface_mesh_of>),
                   (Configuration<Epick, Polyhedron_of>), (Configuration<Epeck, Surface_mesh_of>),
                   (Configuration<Epeck, Polyhedron_of>), (Configuration<SC, Surface_mesh_of>),
                   (Configuration<SC, Polyhedron_of>))
{
  using K = typename TestType::Kernel;
  using Mesh = typename TestType::Mesh;
  const auto in = fixtures::make<K>("y_symmetric");
  Mesh mesh, triangles;
  const auto report = CGAL_tubes::make_tube_mesh(in.graph, mesh, triangles,
                                                 params::roots(in.roots).number_of_iterations(5).compute_accuracy(false));
  INFO(report.message);
  REQUIRE(report.valid());
  CHECK(report.refined);
  CHECK(CGAL::is_closed(mesh));
  CHECK(CGAL::is_triangle_mesh(triangles));
  CHECK(euler_characteristic(mesh) == 2 * (long long)report.trees);
  CHECK(euler_characteristic(triangles) == 2 * (long long)report.trees);
  CHECK(num_vertices(triangles) == num_vertices(mesh));
  // Judged in Epick whatever the kernel (filtered predicates), on the very coordinates.
  CGAL::Surface_mesh<Epick::Point_3> check;
  CGAL_tubes::internal::copy_mesh_converting_points(triangles, check);
  CHECK(!CGAL::Polygon_mesh_processing::does_self_intersect(check));
}

namespace {

/// The initial mesh (stage 1 only, cheap) of a read neuron, its status in `message`.
Epick_SM initial_mesh(const CGAL_tubes::Centerline_input<Epick>& in, std::string& message)
{
  Epick_SM mesh;
  const auto r = CGAL_tubes::make_tube_mesh(in.graph, mesh,
                                            params::roots(in.roots).number_of_iterations(0).compute_accuracy(false));
  message = r.message;
  return mesh;
}

bool same_vertices(const Epick_SM& a, const Epick_SM& b)
{
  if(num_vertices(a) != num_vertices(b) || num_faces(a) != num_faces(b)) return false;
  auto pb = b.points().begin();
  for(const auto& p : a.points())
    if(p != *pb++) return false;
  return true;
}

} // namespace

TEST_CASE("random trees written as ASC and as SWC give the same meshes", "[make_tube_mesh][read_ASC]")
{
  // 6 small trees meshed (stage 1 and the checks take about 0.4 s a mesh); test_readers compares
  // the read graphs of 200, sample for sample, which is what decides the mesh.
  fixtures::Random_tree_parameters small;
  small.max_links = 12;
  for(unsigned seed = 1; seed <= 6; ++seed)
  {
    INFO("seed " << seed);
    const auto tree = fixtures::random_tree<Epick>(seed, small);
    morphology_writers::Tree_writer<Epick> w(tree, morphology_writers::soma_for_seed(seed));
    std::istringstream asc_text(w.asc()), swc_text(w.swc());
    std::string asc_message, swc_message;
    const Epick_SM a = initial_mesh(CGAL_tubes::IO::read_ASC<Epick>(asc_text, "tree.asc"), asc_message);
    const Epick_SM s = initial_mesh(CGAL_tubes::IO::read_SWC<Epick>(swc_text, "tree.swc"), swc_message);
    INFO(asc_message);
    CHECK(asc_message == swc_message);
    CHECK(num_vertices(a) > 0);
    CHECK(CGAL::is_closed(a));
    CHECK(same_vertices(a, s));
  }
}

TEST_CASE("shared data: morph-tool's circle contour meshes alike from ASC and from SWC", "[make_tube_mesh][read_ASC][data]")
{
  const std::string dir = std::string(CGAL_TUBES_SHARED_DATA) + "/swc/";
  if(!std::ifstream(dir + "morphtool_circle_contour.asc"))
  {
    WARN("shared data absent; skipped");
    return;
  }
  std::string asc_message, swc_message;
  const Epick_SM a = initial_mesh(CGAL_tubes::IO::read_ASC<Epick>(dir + "morphtool_circle_contour.asc"), asc_message);
  const Epick_SM s = initial_mesh(CGAL_tubes::IO::read_SWC<Epick>(dir + "morphtool_circle_contour.swc"), swc_message);
  INFO(asc_message);
  CHECK(asc_message == swc_message);
  REQUIRE(num_vertices(a) == num_vertices(s));
  CHECK(num_faces(a) == num_faces(s));
  CHECK(CGAL::is_closed(a));
  // The SWC's soma is morph-tool's 21-cylinder stack of the ASC's circle: centre 0.001 and
  // radius 0.0003 away. The rings turn with that (vertices do not pair up), the shape does not.
  const CGAL::Bbox_3 ba = CGAL::Polygon_mesh_processing::bbox(a), bs = CGAL::Polygon_mesh_processing::bbox(s);
  for(int k = 0; k < 3; ++k)
  {
    CHECK(std::abs(ba.min(k) - bs.min(k)) < 0.01);
    CHECK(std::abs(ba.max(k) - bs.max(k)) < 0.01);
  }
}

#ifdef CGAL_TUBES_MINIMAL_EXAMPLE // built with the examples (test/CMakeLists.txt)
namespace {

std::string slurp(const std::string& path)
{
  std::ifstream in(path, std::ios::binary);
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

/// Runs a command line, returns its standard output (its exit code in `code`).
std::string run(const std::string& command, const std::string& out_file, int& code)
{
  const int status = std::system((command + " > '" + out_file + "' 2>/dev/null").c_str());
  code = status != -1 && WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return slurp(out_file);
}

} // namespace

TEST_CASE("the README's minimal example prints the figures of cgal_tubes mesh", "[make_tube_mesh][example][cli]")
{
  namespace fs = std::filesystem;
  const std::string input = std::string(CGAL_TUBES_SOURCE_DIR) + "/data/ds1_artificial.swc";
  const fs::path dir = fs::temp_directory_path() / ("cgal_tubes_pipeline_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  int example_code = -1, cli_code = -1;
  const std::string example =
    run(std::string("'") + CGAL_TUBES_MINIMAL_EXAMPLE + "' '" + input + "'", (dir / "example.txt").string(), example_code);
  const std::string cli = run(std::string("'") + CGAL_TUBES_CLI + "' mesh '" + input + "' -o '" + (dir / "x.off").string() + "'",
                              (dir / "cli.txt").string(), cli_code);
  fs::remove_all(dir);
  CHECK(example_code == 0);
  CHECK(cli_code == 0);
  // The example prints the validation and accuracy summaries; the CLI prints them in the same words.
  REQUIRE(example.find("valid: all checks passed") != std::string::npos);
  REQUIRE(example.find("ideal to mesh:") != std::string::npos);
  CHECK(cli.find(example) != std::string::npos);
}
#endif // CGAL_TUBES_MINIMAL_EXAMPLE

namespace {

/// The pipeline on data/furcation_case3.swc (doc/manual.md section 13), stage 1 and 5 iterations.
CGAL_tubes::Tube_meshing_report mesh_furcation_case3(const CGAL_tubes::Tube_meshing_parameters& p, Epick_SM& triangles)
{
  const auto in = CGAL_tubes::IO::read_SWC<Epick>(std::string(CGAL_TUBES_SOURCE_DIR) + "/data/furcation_case3.swc");
  Epick_SM mesh;
  return CGAL_tubes::make_tube_mesh(in.graph, mesh, triangles,
                                    params::meshing_parameters(p).roots(in.roots).number_of_iterations(5).compute_accuracy(false));
}

/// A straight tube of radius 1 along +z from 0 to `length`, samples 1 apart.
CGAL_tubes::Centerline_topology<Epick> straight_tube(int length)
{
  fixtures::detail::Builder<Epick> b("straight");
  const std::size_t root = b.root(fixtures::detail::V3{0, 0, 0}, 1.0);
  b.straight(root, fixtures::detail::V3{0, 0, double(length)}, 1.0, std::size_t(length));
  const auto f = b.done(1, 1, {});
  return CGAL_tubes::make_centerline_topology(f.graph, CGAL_tubes::centerline_point_map(f.graph),
                                              CGAL_tubes::centerline_radius_map(f.graph), f.roots);
}

} // namespace

// The invariant "no success unless the output represents the input" on the case that broke it:
// stage 1's crowded-corner rule dropped the trunk's end (a ball of radius 1 at the origin) and
// every CGAL check passed. Now the output contains it, and the representation check agrees.
TEST_CASE("furcation case 3: the output contains the trunk's end and represents the input", "[make_tube_mesh][representation]")
{
  Epick_SM triangles;
  const auto ok = mesh_furcation_case3(CGAL_tubes::Tube_meshing_parameters(), triangles);
  INFO(ok.message);
  REQUIRE(ok.status == CGAL_tubes::Tube_meshing_status::SUCCESS);
  CHECK(ok.representation.evaluated);
  CHECK(ok.representation.passed);
  CHECK(ok.representation.samples_checked == 97);
  CHECK(ok.representation.samples_missed == 0);
  const CGAL::Side_of_triangle_mesh<Epick_SM, Epick> inside(triangles);
  CHECK(inside(Epick::Point_3(0, 0, 0)) == CGAL::ON_BOUNDED_SIDE);    // the trunk's end node
  CHECK(inside(Epick::Point_3(0, 0, 0.75)) == CGAL::ON_BOUNDED_SIDE); // 3/4 of its ball's radius beyond
}

// A valid mesh that leaves out part of its input is refused: with influence spheres of 3 radii,
// thinning drops a fat leaf 2.5 radii long as lying "inside" the node's sphere (paper 3.1); its
// end lies 1.5 radii outside the output. The default sphere keeps it, and the output succeeds.
TEST_CASE("a valid output that misses a leaf is refused as misses_input", "[make_tube_mesh][representation]")
{
  using fixtures::detail::V3;
  fixtures::detail::Builder<Epick> b("fat_leaf");
  const std::size_t root = b.root(V3{0, 0, -6}, 1.0);
  const std::size_t node = b.straight(root, V3{0, 0, 0}, 1.0);
  const std::size_t leaf_end = b.straight(node, V3{2.5, 0, 0}, 1.0, 5);
  b.straight(node, V3{-6, 0, 6}, 1.0);
  const auto f = b.done(1, 3, {2});
  auto mesh_with = [&](double influence, Epick_SM& triangles) {
    Epick_SM mesh;
    return CGAL_tubes::make_tube_mesh(f.graph, mesh, triangles,
                                      params::roots(f.roots).influence_factor(influence).number_of_iterations(0).compute_accuracy(false));
  };
  Epick_SM kept, lost;
  const auto ok = mesh_with(1.0, kept);
  INFO(ok.message);
  CHECK(ok.status == CGAL_tubes::Tube_meshing_status::SUCCESS);
  CHECK(ok.representation.passed);
  const auto refused = mesh_with(3.0, lost);
  INFO(refused.message);
  CHECK(refused.thinning.removed_leaf_branches == 1);
  CHECK(refused.validation.valid()); // every CGAL check passed: only the representation fails
  CHECK(refused.status == CGAL_tubes::Tube_meshing_status::MISSES_INPUT);
  CHECK(!refused.valid());
  CHECK(std::string(CGAL_tubes::to_string(refused.status)) == "misses_input");
  CHECK(refused.message.find("leaves out part of the input") != std::string::npos);
  REQUIRE(!refused.representation.missed.empty());
  const auto& worst = refused.representation.missed.front();
  CHECK(worst.vertex == leaf_end);
  CHECK(worst.outside == Approx(1.5).margin(0.25));
  CHECK(refused.representation.samples_missed == refused.representation.missed.size());
}

// The check alone: the mesh of a tube of length 10 against the input it was made from and against
// a longer one. Its cap reaches z = 11; of the longer input's samples 1 apart, those at 12, 13
// and 14 lie 1, 2 and 3 radii beyond it.
// The fine retry (manual, section 8) on furcation case 18 (data/furcation_case18.swc, section 13):
// at the compact resolution the surface fit pulls in the cap of the first child's short leaf, and
// the tips of the thin grandchildren inside it end up outside (misses_input: 8 of the 692 input
// centres, up to 2.5 of their radii). Meshed again at the fine resolution the output represents
// the input and passes every check: that result is kept. Without the retry, or with the compact
// resolution asked for by name, the refusal stands.
TEST_CASE("the fine retry makes a misses_input at the compact resolution valid (furcation case 18)",
          "[make_tube_mesh][fine_retry][representation]")
{
  const auto in = CGAL_tubes::IO::read_SWC<Epick>(std::string(CGAL_TUBES_SOURCE_DIR) + "/data/furcation_case18.swc");
  Epick_SM mesh, triangles, compact_mesh, compact_triangles, named_mesh, named_triangles;
  const auto r = CGAL_tubes::make_tube_mesh(in.graph, mesh, triangles, params::roots(in.roots).compute_accuracy(false));
  INFO(r.message << "\n" << r.resolution_retry_failure);
  REQUIRE(r.valid());
  CHECK(r.resolution_retry == "fine");
  CHECK(r.resolution_retry_failure.rfind("at the compact resolution: misses_input: ", 0) == 0);
  CHECK(r.message.find("meshed again at the fine resolution: the compact result was misses_input") != std::string::npos);
  CHECK(r.timings_ms.count("compact_attempt") == 1);
  CHECK(r.timings_ms.count("fine_retry") == 1);
  CHECK(r.output == "simplex");
  CHECK(r.validation.valid());
  CHECK(r.validation.euler.genus == 0);
  REQUIRE(r.representation.evaluated);
  CHECK(r.representation.samples_checked == 692);
  CHECK(r.representation.samples_missed == 0);
  // The meshes handed back are the fine ones, checked here directly: a closed sphere, no self-intersection.
  CHECK(CGAL::is_closed(triangles));
  CHECK(CGAL::is_triangle_mesh(triangles));
  CHECK(euler_characteristic(triangles) == 2);
  CHECK(euler_characteristic(mesh) == 2);
  CHECK(num_faces(triangles) == r.triangles);
  CHECK(!CGAL::Polygon_mesh_processing::does_self_intersect(triangles));

  const auto refused = CGAL_tubes::make_tube_mesh(in.graph, compact_mesh, compact_triangles,
                                                  params::roots(in.roots).compute_accuracy(false).fine_retry(false));
  INFO(refused.message);
  CHECK(refused.status == CGAL_tubes::Tube_meshing_status::MISSES_INPUT);
  CHECK(refused.validation.valid());
  CHECK(refused.representation.samples_missed == 8);
  CHECK(refused.resolution_retry.empty());
  CHECK(refused.resolution_retry_failure.empty());
  CHECK(refused.timings_ms.count("fine_retry") == 0);
  CHECK(r.triangles > 2 * refused.triangles); // the fine rings: 24 vertices against 8

  // A resolution asked for by name is kept: no retry.
  const auto named = CGAL_tubes::make_tube_mesh(in.graph, named_mesh, named_triangles,
                                                params::roots(in.roots).compute_accuracy(false).resolution("compact"));
  CHECK(named.status == CGAL_tubes::Tube_meshing_status::MISSES_INPUT);
  CHECK(named.resolution_retry_failure.empty());
  CHECK(named.triangles == refused.triangles);
}

TEST_CASE("the representation check refuses a mesh shorter than its input and passes its own", "[validation][representation]")
{
  const auto short_tube = straight_tube(10), long_tube = straight_tube(14);
  Epick_SM mesh, triangles;
  const auto report = CGAL_tubes::make_tube_mesh(short_tube, mesh, triangles, CGAL_tubes::Tube_meshing_parameters());
  REQUIRE(report.valid());
  const auto vpm = get(CGAL::vertex_point, triangles);
  const auto own = CGAL_tubes::internal::check_representation(triangles, vpm, short_tube, 0.5);
  CHECK(own.evaluated);
  CHECK(own.passed);
  CHECK(own.samples_checked == 11);
  CHECK(own.samples_outside == 0);
  const auto longer = CGAL_tubes::internal::check_representation(triangles, vpm, long_tube, 0.5);
  CHECK(longer.samples_checked == 15);
  CHECK(!longer.passed);
  CHECK(longer.samples_missed == 3);
  REQUIRE(longer.missed.size() == 3);
  CHECK(longer.missed[0].z == 14);
  CHECK(longer.missed[0].outside == Approx(3).margin(0.1));
  CHECK(longer.missed[2].z == 12);
  CHECK(longer.missed[2].outside_rel == Approx(1).margin(0.1));
  std::ostringstream json;
  CGAL_tubes::internal::Json_writer w(json, 0, 0); // compact
  longer.write_json(w);
  CHECK(json.str().find("\"samples_missed\":3") != std::string::npos);
}

// The corpus replay of the fuzzers and the property tests (doc/robustness.md), here rather than in
// a translation unit of their own: they instantiate the same pipeline.
#include "robustness_cases.h"
