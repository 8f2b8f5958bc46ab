// Copyright (c) 2026 CGAL_tubes developers.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_TUBES_TEST_ROBUSTNESS_CASES_H
#define CGAL_TUBES_TEST_ROBUSTNESS_CASES_H

// Robustness test cases (doc/robustness.md), included by test_pipeline.cpp in the normal build and
// by test_robustness.cpp in the sanitizer build, so that both run the same cases without a new
// translation unit in the normal build:
//  - the fuzz corpus replayed through the fuzzers' own entry points (test/fuzz/);
//  - property tests: thousands of random trees from seeds, each meshed (stage 1 + validation,
//    refinement for a sample) and judged by the contract of fuzz_pipeline.h: a success whose
//    written triangles pass CGAL's checks run independently here, or a refusal with a message.
// Needs CGAL_TUBES_SOURCE_DIR. CGAL_TUBES_PROPERTY_TREES_PER_FAMILY sets the trees per family
// (default 625, 8 families: 5 000 trees; the sanitizer build runs fewer).

#include "fixtures.h"
#include "fuzz/fuzz_pipeline.h"
#include "fuzz/corpus_replay.h"
#include "fuzz/fuzz_readers.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#ifndef CGAL_TUBES_PROPERTY_TREES_PER_FAMILY
#define CGAL_TUBES_PROPERTY_TREES_PER_FAMILY 625
#endif

namespace robustness {

/// Trees per property family: the environment's CGAL_TUBES_PROPERTY_TREES (to run more or fewer
/// by hand), else CGAL_TUBES_PROPERTY_TREES_PER_FAMILY.
inline std::size_t trees_per_family()
{
  if(const char* e = std::getenv("CGAL_TUBES_PROPERTY_TREES")) return std::size_t(std::strtoul(e, nullptr, 10));
  return CGAL_TUBES_PROPERTY_TREES_PER_FAMILY;
}

/// What a property family spans; each tree draws its figures uniformly in these ranges.
struct Family
{
  std::string name;
  double min_angle = 25, max_angle = 70;           ///< child direction from the parent's, degrees
  double min_ratio = 0.5, max_ratio = 0.9;         ///< child radius / parent radius
  double min_length = 4, max_length = 8;           ///< link length, in the link's radius
  double spacing = 0.5;                            ///< sample spacing, in the link's radius
  std::size_t max_order = 3;                       ///< children per furcation, at most
  double u_turn_probability = 0;                   ///< a child bends back by 180 degrees
  std::size_t min_branches = 2, max_branches = 8;  ///< links of the tree
};

inline std::vector<Family> families()
{
  std::vector<Family> f(8);
  f[0].name = "angles_1_to_179";
  f[0].min_angle = 1, f[0].max_angle = 179;
  f[1].name = "radius_ratio_to_0.01";
  f[1].min_ratio = 0.01, f[1].max_ratio = 1.0;
  f[2].name = "short_links";
  f[2].min_length = 0.05, f[2].max_length = 2;
  f[3].name = "long_links";
  f[3].min_length = 30, f[3].max_length = 150, f[3].spacing = 2.0;
  f[4].name = "dense_sampling";
  f[4].spacing = 0.02, f[4].min_length = 2, f[4].max_length = 4, f[4].max_branches = 4;
  f[5].name = "furcation_order_to_16";
  f[5].max_order = 16, f[5].min_ratio = 0.1, f[5].max_ratio = 0.4, f[5].max_branches = 17;
  f[6].name = "u_turns";
  f[6].u_turn_probability = 0.6;
  f[7].name = "everything";
  f[7].min_angle = 1, f[7].max_angle = 179, f[7].min_ratio = 0.01, f[7].max_ratio = 1.0, f[7].min_length = 0.05,
  f[7].max_length = 60, f[7].spacing = 0.1, f[7].max_order = 16, f[7].u_turn_probability = 0.2,
  f[7].max_branches = 12;
  return f;
}

/// A random tree of the family from `seed`: no crossing avoidance, so overlapping tubes occur and
/// must be refused (crossing_branches) rather than meshed invalidly.
inline fixtures::Fixture<cgal_tubes_fuzz::Pipeline_kernel> random_tree(const Family& fam, unsigned seed)
{
  using namespace fixtures::detail;
  using K = cgal_tubes_fuzz::Pipeline_kernel;
  std::mt19937 g(seed);
  auto in = [&](double a, double b) { return a + (b - a) * uniform(g); };
  Builder<K> b(fam.name + "_" + std::to_string(seed));
  const std::size_t target = fam.min_branches + std::size_t(uniform(g) * double(fam.max_branches - fam.min_branches + 1));
  auto intervals = [&](double length, double r) {
    return std::max<std::size_t>(1, std::size_t(std::lround(length / (fam.spacing * r))));
  };
  struct Tip { std::size_t vertex; V3 at, dir; double r; };
  const double R = 1.0, L0 = R * in(fam.min_length, fam.max_length);
  const std::size_t root = b.root(V3{0, 0, 0}, R);
  std::vector<Tip> tips{Tip{b.straight(root, V3{0, 0, L0}, R, intervals(L0, R)), V3{0, 0, L0}, V3{0, 0, 1}, R}};
  std::size_t links = 1;
  for(std::size_t t = 0; t < tips.size() && links < target; ++t)
  {
    const Tip tip = tips[t];
    const std::size_t k = std::min(target - links, 2 + std::size_t(uniform(g) * double(fam.max_order - 1)));
    if(k < 2 && links + 1 < target) continue;
    const double az0 = 2 * pi * uniform(g);
    for(std::size_t c = 0; c < std::max<std::size_t>(k, 1); ++c)
    {
      const double r = tip.r * in(fam.min_ratio, fam.max_ratio);
      const V3 d = unit(direction_around(tip.dir, deg(in(fam.min_angle, fam.max_angle)),
                                         az0 + 2 * pi * double(c) / double(k) + deg(20) * (uniform(g) - 0.5)));
      const double length = r * in(fam.min_length, fam.max_length);
      std::size_t end;
      V3 to, dir = d;
      if(uniform(g) < fam.u_turn_probability)
      {
        // Out along d, a half circle of radius ~2r, back parallel to d: a U-turn.
        const V3 a = tip.at, side = orthogonal(d);
        const double bend = r * in(1.2, 4.0), reach = std::max(length, 2 * r);
        auto curve = [=](double s) {
          if(s < 1.0 / 3) return a + (3 * s * reach) * d;
          if(s < 2.0 / 3)
          {
            const double phi = pi * (3 * s - 1);
            return a + (reach + bend * std::sin(phi)) * d + (bend * (1 - std::cos(phi))) * side;
          }
          return a + ((3 - 3 * s) * reach) * d + (2 * bend) * side;
        };
        end = b.curve(tip.vertex, curve, r);
        to = curve(1.0);
        dir = -1.0 * d;
      }
      else
      {
        to = tip.at + length * d;
        end = b.straight(tip.vertex, to, r, intervals(length, r));
      }
      tips.push_back(Tip{end, to, dir, r});
      ++links;
    }
  }
  return b.done(1, links, {});
}

/// Outcomes of one family, for the test's log and its checks.
struct Tally
{
  std::size_t trees = 0, refined = 0;
  std::map<std::string, std::size_t> by_status;
};

/// Meshes `count` trees of the family from `first_seed` on; every `refine_every`-th is also refined.
inline Tally run_family(const Family& fam, unsigned first_seed, std::size_t count, std::size_t refine_every = 50)
{
  Tally t;
  for(std::size_t i = 0; i < count; ++i)
  {
    const unsigned seed = first_seed + unsigned(i);
    const auto tree = random_tree(fam, seed);
    const bool refine = refine_every != 0 && i % refine_every == 0;
    const cgal_tubes_fuzz::Pipeline_verdict v = cgal_tubes_fuzz::run_checked_pipeline(tree.graph, tree.roots, refine ? 10 : 0);
    INFO("family " << fam.name << ", seed " << seed << (refine ? " (refined)" : "") << ": " << v.status << " " << v.message);
    REQUIRE(v.broken.empty());
    ++t.trees;
    t.refined += refine;
    ++t.by_status[v.status];
  }
  return t;
}

inline std::string describe(const Tally& t)
{
  std::ostringstream os;
  os << t.trees << " trees (" << t.refined << " refined):";
  for(const auto& s : t.by_status) os << " " << s.first << " " << s.second;
  return os.str();
}

} // namespace robustness

TEST_CASE("fuzz corpus: the pipeline corpus replays without a broken contract", "[robustness][corpus]")
{
  CHECK(robustness::replay_corpus("pipeline", cgal_tubes_fuzz::pipeline) > 0);
}

namespace robustness {
/// One family's property test (a test case each, so that ctest -j runs the families side by side).
inline void check_family(std::size_t index)
{
  const auto fam = families().at(index);
  const std::size_t count = trees_per_family();
  const auto t = run_family(fam, 1000u, count);
  WARN(fam.name << ": " << describe(t));
  CHECK(t.trees == count);
  // Not all refused: a family whose every tree were refused would test the refusals only.
  CHECK(t.by_status.count("success") == 1);
}
} // namespace robustness

TEST_CASE("property 1: angles 1 to 179 degrees mesh validly or are refused with a message", "[robustness][property]") { robustness::check_family(0); }
TEST_CASE("property 2: radius ratios down to 0.01 mesh validly or are refused with a message", "[robustness][property]") { robustness::check_family(1); }
TEST_CASE("property 3: very short links mesh validly or are refused with a message", "[robustness][property]") { robustness::check_family(2); }
TEST_CASE("property 4: very long links mesh validly or are refused with a message", "[robustness][property]") { robustness::check_family(3); }
TEST_CASE("property 5: dense sampling meshes validly or is refused with a message", "[robustness][property]") { robustness::check_family(4); }
TEST_CASE("property 6: furcations of order up to 16 mesh validly or are refused with a message", "[robustness][property]") { robustness::check_family(5); }
TEST_CASE("property 7: U-turns mesh validly or are refused with a message", "[robustness][property]") { robustness::check_family(6); }
TEST_CASE("property 8: all extremes at once mesh validly or are refused with a message", "[robustness][property]") { robustness::check_family(7); }

// Hidden: reproducers of findings fixed elsewhere (another branch) or not yet, test/fuzz/known/<target>
// (doc/robustness.md lists them). Move a file to the corpus once its fix has landed.
TEST_CASE("fuzz known failures: the reproducers not fixed on this branch", "[robustness][.known]")
{
  std::size_t files = 0;
  for(const auto& target : cgal_tubes_fuzz::reader_targets()) files += robustness::replay_corpus(target.first, target.second, "known");
  files += robustness::replay_corpus("pipeline", cgal_tubes_fuzz::pipeline, "known");
  // Once every finding is fixed the folders are empty: nothing to replay is not a failure (a
  // reproducer that breaks its contract still aborts the replay above).
  if(files == 0) WARN("test/fuzz/known holds no reproducer");
}

// Hidden (run by hand in the sanitizer build, where LeakSanitizer reports any leak at exit):
// build-sanitize/bin/test_robustness "[.leak]". A large Murray tree through the whole pipeline.
TEST_CASE("leak check: a 2 000-branch random tree through the whole pipeline", "[robustness][.leak]")
{
  fixtures::Random_tree_parameters p;
  p.max_depth = 40;
  p.max_links = 2000;
  p.leaf_probability = 0.02;
  p.min_length = 3, p.max_length = 5;
  const auto tree = fixtures::random_tree<cgal_tubes_fuzz::Pipeline_kernel>(7u, p);
  const auto v = cgal_tubes_fuzz::run_checked_pipeline(tree.graph, tree.roots, 3);
  WARN(tree.expected.links << " links, " << boost::num_vertices(tree.graph) << " samples: " << v.status << " "
                           << v.message);
  CHECK(v.broken.empty());
}

#endif // CGAL_TUBES_TEST_ROBUSTNESS_CASES_H
