// Copyright (c) 2026 CGAL_tubes developers.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_TUBES_TEST_FUZZ_FUZZ_READERS_H
#define CGAL_TUBES_TEST_FUZZ_FUZZ_READERS_H

// One fuzz entry point per centerline reader (doc/robustness.md). The libFuzzer targets
// (fuzz_target.cpp) and the corpus replay of the normal and the sanitizer builds call these same
// functions, so a reproducer replays exactly as it was found.
//
// The contract checked on any input: the reader either returns a usable centerline (at least one
// sample, finite points, finite positive radii, edges and roots within range) or throws a
// `Read_error` whose message starts with the file name. Anything else (another exception, a
// crash, a sanitizer report) is a finding: `fuzz_failure` aborts, which libFuzzer records.

#include "fuzz_contract.h"

#include <CGAL_tubes/IO/Read_error.h>
#include <CGAL_tubes/IO/read_ASC.h>
#include <CGAL_tubes/IO/read_GXL.h>
#include <CGAL_tubes/IO/read_HDF5_morphology.h>
#include <CGAL_tubes/IO/read_Pajek.h>
#include <CGAL_tubes/IO/read_SWC.h>
#include <CGAL_tubes/IO/read_VMV.h>
#include <CGAL_tubes/IO/read_VTK_centerlines.h>
#include <CGAL_tubes/IO/read_graph_CSV.h>
#include <CGAL_tubes/IO/read_node_edge.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <stdlib.h> // mkdtemp (POSIX)

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace cgal_tubes_fuzz {

using Epick = CGAL::Exact_predicates_inexact_constructions_kernel;
using Input = CGAL_tubes::Centerline_input<Epick>;

/// The bytes, as a string (readers take streams or files).
inline std::string bytes(const std::uint8_t* data, std::size_t size)
{
  return std::string(reinterpret_cast<const char*>(data), size);
}

/// Splits a two-file input (CSV pair, node/edge pair) at the first "\n%%\n": vertex file, edge file.
inline std::pair<std::string, std::string> split_pair(const std::string& s)
{
  const std::size_t k = s.find("\n%%\n");
  if(k == std::string::npos) return {s, std::string()};
  return {s.substr(0, k + 1), s.substr(k + 4)};
}

/// One scratch folder per process for the readers that take a path (VTK, GXL, HDF5).
inline const std::filesystem::path& scratch_folder()
{
  static const std::filesystem::path folder = [] {
    std::string name = (std::filesystem::temp_directory_path() / "cgal_tubes_fuzz_XXXXXX").string();
    if(::mkdtemp(name.data()) == nullptr) fuzz_failure("mkdtemp failed for " + name);
    return std::filesystem::path(name);
  }();
  return folder;
}

/// Writes the bytes to `scratch/name` and returns the path.
inline std::string scratch_file(const std::string& name, const std::string& text)
{
  const std::string path = (scratch_folder() / name).string();
  std::ofstream(path, std::ios::binary | std::ios::trunc) << text;
  return path;
}

/// The usable-centerline half of the contract.
inline void check_centerline(const Input& in, const std::string& file)
{
  const std::size_t n = boost::num_vertices(in.graph);
  if(n == 0) fuzz_failure(file + ": a reader returned an empty graph");
  for(std::size_t v = 0; v < n; ++v)
  {
    const auto& s = in.graph[v];
    if(!std::isfinite(s.point.x()) || !std::isfinite(s.point.y()) || !std::isfinite(s.point.z()))
      fuzz_failure(file + ": non-finite point at vertex " + std::to_string(v));
    if(!std::isfinite(s.radius) || !(s.radius > 0))
      fuzz_failure(file + ": radius " + std::to_string(s.radius) + " at vertex " + std::to_string(v));
  }
  for(auto e : boost::make_iterator_range(boost::edges(in.graph)))
    if(boost::source(e, in.graph) >= n || boost::target(e, in.graph) >= n) fuzz_failure(file + ": edge out of range");
  for(std::size_t r : in.roots)
    if(r >= n) fuzz_failure(file + ": root " + std::to_string(r) + " out of range");
}

/// Runs one reader: a centerline that passes `check_centerline`, or a `Read_error` naming `file`
/// (or `other_file`, the second file of a pair).
template <typename Read>
int run_reader(const std::string& file, Read read, const std::string& other_file = std::string())
{
  try
  {
    check_centerline(read(), file);
  }
  catch(const CGAL_tubes::IO::Read_error& e)
  {
    const std::string what = e.what();
    auto starts_with = [&](const std::string& f) { return !f.empty() && what.compare(0, f.size(), f) == 0; };
    if(!starts_with(file) && !starts_with(other_file))
      fuzz_failure("Read_error does not start with the file name: " + what);
  }
  catch(const std::exception& e)
  {
    fuzz_failure(file + ": exception other than Read_error: " + e.what());
  }
  return 0;
}

inline int swc(const std::uint8_t* d, std::size_t n)
{
  std::istringstream in(bytes(d, n));
  return run_reader("fuzz.swc", [&] { return CGAL_tubes::IO::read_SWC<Epick>(in, "fuzz.swc"); });
}

inline int asc(const std::uint8_t* d, std::size_t n)
{
  std::istringstream in(bytes(d, n));
  return run_reader("fuzz.asc", [&] { return CGAL_tubes::IO::read_ASC<Epick>(in, "fuzz.asc"); });
}

inline int vmv(const std::uint8_t* d, std::size_t n)
{
  std::istringstream in(bytes(d, n));
  return run_reader("fuzz.vmv", [&] { return CGAL_tubes::IO::read_VMV<Epick>(in, "fuzz.vmv"); });
}

inline int pajek(const std::uint8_t* d, std::size_t n)
{
  std::istringstream in(bytes(d, n));
  return run_reader("fuzz.net", [&] { return CGAL_tubes::IO::read_Pajek<Epick>(in, "fuzz.net"); });
}

/// VTK XML (.vtp and .vtu: the VTKFile type decides, so one target serves both) and legacy VTK.
inline int vtk_file(const std::string& name, const std::uint8_t* d, std::size_t n)
{
  const std::string path = scratch_file(name, bytes(d, n));
  return run_reader(path, [&] { return CGAL_tubes::IO::read_VTK_centerlines<Epick>(path); });
}
inline int vtp(const std::uint8_t* d, std::size_t n) { return vtk_file("fuzz.vtp", d, n); }
inline int vtk_legacy(const std::uint8_t* d, std::size_t n) { return vtk_file("fuzz.vtk", d, n); }

inline int gxl(const std::uint8_t* d, std::size_t n)
{
  const std::string path = scratch_file("fuzz.gxl", bytes(d, n));
  return run_reader(path, [&] { return CGAL_tubes::IO::read_GXL<Epick>(path); });
}

/// The node/edge CSV pair: vertex rows, "\n%%\n", edge rows.
inline int csv_pair(const std::uint8_t* d, std::size_t n)
{
  const auto files = split_pair(bytes(d, n));
  std::istringstream v(files.first), e(files.second);
  return run_reader("fuzz_vertices.csv", [&] {
    return CGAL_tubes::IO::read_graph_CSV<Epick>(v, e, "fuzz_vertices.csv", "fuzz_edges.csv");
  }, "fuzz_edges.csv");
}

/// The Triangle/TetGen .node/.edge pair: node file, "\n%%\n", edge file.
inline int node_edge(const std::uint8_t* d, std::size_t n)
{
  const auto files = split_pair(bytes(d, n));
  std::istringstream v(files.first), e(files.second);
  return run_reader("fuzz.node", [&] {
    return CGAL_tubes::IO::read_node_edge<Epick>(v, e, "fuzz.node", "fuzz.edge");
  }, "fuzz.edge");
}

#ifdef CGAL_TUBES_HAS_HDF5
/// HDF5 morphologies go through a file: the reader opens a path (H5Fopen).
inline int hdf5(const std::uint8_t* d, std::size_t n)
{
  const std::string path = scratch_file("fuzz.h5", bytes(d, n));
  return run_reader(path, [&] { return CGAL_tubes::IO::read_HDF5_morphology<Epick>(path); });
}
#endif

/// Every reader target by the name of its corpus folder (test/fuzz/corpus/<name>).
inline std::vector<std::pair<std::string, Entry>> reader_targets()
{
  return {{"swc", swc}, {"asc", asc}, {"vmv", vmv}, {"pajek", pajek}, {"vtp", vtp}, {"vtk_legacy", vtk_legacy},
          {"gxl", gxl}, {"csv_pair", csv_pair}, {"node_edge", node_edge}
#ifdef CGAL_TUBES_HAS_HDF5
          , {"hdf5", hdf5}
#endif
  };
}

} // namespace cgal_tubes_fuzz

#endif // CGAL_TUBES_TEST_FUZZ_FUZZ_READERS_H
