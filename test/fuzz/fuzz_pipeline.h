// Copyright (c) 2026 CGAL_tubes developers.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_TUBES_TEST_FUZZ_FUZZ_PIPELINE_H
#define CGAL_TUBES_TEST_FUZZ_FUZZ_PIPELINE_H

// The pipeline's fuzz entry point and the contract it checks, shared by the libFuzzer target, the
// corpus replay and the property tests (doc/robustness.md): make_tube_mesh() on any centerline
// either reports a success whose written triangles pass CGAL's checks run here independently of
// the library's own validation (closed, no non-manifold vertex, no self-intersection), or reports
// a refusal (a status other than success) with a message. It never crashes or throws.

#include "fuzz_contract.h"

#include <CGAL_tubes/Centerline_graph.h>
#include <CGAL_tubes/make_tube_mesh.h>
#include <CGAL_tubes/parameters.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/manifoldness.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/boost/graph/helpers.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <iterator>
#include <string>
#include <vector>

namespace cgal_tubes_fuzz {

using Pipeline_kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Pipeline_mesh = CGAL::Surface_mesh<Pipeline_kernel::Point_3>;

/// Empty when the triangle mesh is closed, manifold and free of self-intersections; else what is not.
inline std::string independent_mesh_failure(const Pipeline_mesh& triangles)
{
  namespace PMP = CGAL::Polygon_mesh_processing;
  if(num_faces(triangles) == 0) return "no triangle";
  if(!CGAL::is_triangle_mesh(triangles)) return "not a triangle mesh";
  if(!CGAL::is_closed(triangles)) return "not closed";
  std::vector<Pipeline_mesh::Halfedge_index> pinched;
  PMP::non_manifold_vertices(triangles, std::back_inserter(pinched));
  if(!pinched.empty()) return "non-manifold at vertex " + std::to_string(std::size_t(target(pinched.front(), triangles)));
  if(PMP::does_self_intersect(triangles)) return "self-intersecting";
  return std::string();
}

/// What one run of the pipeline gave, judged by the contract.
struct Pipeline_verdict
{
  bool success = false;
  std::string status, message;
  std::string broken; ///< empty when the contract holds, else how it is broken
};

/// The pipeline's knobs for a fuzz or property run: stage 1 (+ `iterations` of stage 2) and the
/// validation, without the union (overlapping tubes are refused, cheaply) nor the accuracy. The
/// default near-surface triangulation costs half of a stage-1 run: it is kept for refined runs
/// only; the others write the shape-only triangulation (both are validated the same way).
inline CGAL_tubes::Tube_meshing_parameters checked_run_parameters(std::size_t iterations)
{
  CGAL_tubes::Tube_meshing_parameters p;
  p.refinement.iterations = iterations;
  p.triangulate_near_surface = iterations > 0;
  p.unite_overlaps = false;
  p.compute_accuracy = false;
  return p;
}

/// Runs make_tube_mesh() on `graph` and judges the outcome.
inline Pipeline_verdict run_checked_pipeline(const CGAL_tubes::Centerline_graph<Pipeline_kernel>& graph,
                                             const std::vector<std::size_t>& roots, std::size_t iterations)
{
  Pipeline_verdict v;
  Pipeline_mesh mesh, triangles;
  try
  {
    const auto report = CGAL_tubes::make_tube_mesh(
      graph, mesh, triangles,
      CGAL_tubes::parameters::roots(roots).meshing_parameters(checked_run_parameters(iterations)));
    v.success = report.valid();
    v.status = CGAL_tubes::to_string(report.status);
    v.message = report.message;
    if(v.success)
    {
      const std::string failure = independent_mesh_failure(triangles);
      if(!failure.empty()) v.broken = "reported valid but the triangles are " + failure;
    }
    else if(report.message.empty())
      v.broken = std::string("refusal without a message (status ") + v.status + ")";
  }
  catch(const std::exception& e)
  {
    v.broken = std::string("make_tube_mesh threw: ") + e.what();
  }
  return v;
}

/*
  Decodes a small centerline from fuzz bytes, so that positions, radii and topology are all the
  fuzzer's: byte 0 the sample count (2 to 17); then per sample 8 bytes: its parent (a byte below
  the sample's index is a parent among the earlier samples, otherwise the sample starts a new
  tree), x, y, z as signed 16-bit integers over 64 (a coarse grid, so that coincident and
  collinear samples are common), and a radius byte on a log scale from 0.01 to about 40; then
  pairs of bytes add edges between any two samples (cycles, multi-edges, self-loops). Missing
  bytes read as zero.
*/
inline CGAL_tubes::Centerline_graph<Pipeline_kernel> decode_graph(const std::uint8_t* d, std::size_t n)
{
  std::size_t at = 0;
  auto next = [&]() -> std::uint8_t { return at < n ? d[at++] : std::uint8_t(0); };
  auto coordinate = [&]() {
    const int hi = next(), lo = next();
    return double(std::int16_t(std::uint16_t(hi << 8 | lo))) / 64.0;
  };
  CGAL_tubes::Centerline_graph<Pipeline_kernel> g;
  const std::size_t samples = 2 + next() % 16;
  for(std::size_t i = 0; i < samples; ++i)
  {
    const std::size_t parent = next();
    const double x = coordinate(), y = coordinate(), z = coordinate();
    const double r = 0.01 * std::pow(2.0, double(next()) / 21.0);
    CGAL_tubes::Centerline_sample<Pipeline_kernel> s;
    s.point = Pipeline_kernel::Point_3(x, y, z);
    s.radius = r;
    s.id = static_cast<long long>(i) + 1;
    boost::add_vertex(s, g);
    if(parent < i) boost::add_edge(parent, i, g);
  }
  while(at + 1 < n)
  {
    const std::size_t a = next() % samples, b = next() % samples;
    boost::add_edge(a, b, g);
  }
  return g;
}

/// The pipeline target: stage 1 and the validation on a decoded graph.
inline int pipeline(const std::uint8_t* d, std::size_t n)
{
  const Pipeline_verdict v = run_checked_pipeline(decode_graph(d, n), {}, 0);
  if(!v.broken.empty()) fuzz_failure(v.broken);
  return 0;
}

} // namespace cgal_tubes_fuzz

#endif // CGAL_TUBES_TEST_FUZZ_FUZZ_PIPELINE_H
