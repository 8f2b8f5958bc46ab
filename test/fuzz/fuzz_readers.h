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
#include <CGAL_tubes/IO/read_volume.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#ifdef CGAL_TUBES_HAS_HDF5
#include <hdf5.h>
#endif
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
/// Writes a 2-D dataset `name` of `rows` x `columns` values (converted to `file_type`).
inline void h5_write_table(hid_t f, const char* name, hid_t file_type, hid_t memory_type, hsize_t rows,
                           hsize_t columns, const void* values)
{
  const hsize_t dims[2] = {rows, columns};
  const hid_t space = H5Screate_simple(2, dims, nullptr);
  const hid_t d = H5Dcreate2(f, name, file_type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  if(rows > 0) H5Dwrite(d, memory_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, values);
  H5Dclose(d);
  H5Sclose(space);
}

/// Writes the metadata group: a `version` attribute (major, minor) and a `cell_family`.
inline void h5_write_metadata(hid_t f, unsigned major, unsigned minor, int family)
{
  const hid_t g = H5Gcreate2(f, "metadata", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  const hsize_t two = 2;
  const unsigned version[2] = {major, minor};
  hid_t space = H5Screate_simple(1, &two, nullptr);
  hid_t a = H5Acreate2(g, "version", H5T_STD_U32LE, space, H5P_DEFAULT, H5P_DEFAULT);
  H5Awrite(a, H5T_NATIVE_UINT, version);
  H5Aclose(a);
  H5Sclose(space);
  space = H5Screate(H5S_SCALAR);
  a = H5Acreate2(g, "cell_family", H5T_STD_I32LE, space, H5P_DEFAULT, H5P_DEFAULT);
  H5Awrite(a, H5T_NATIVE_INT, &family);
  H5Aclose(a);
  H5Sclose(space);
  H5Gclose(g);
}

/*
  HDF5 morphologies, structure-aware: raw bytes would mostly exercise libhdf5's own parser, so the
  fuzz bytes choose the content of a well-formed file that our reader interprets: byte 0 flags
  (bit 0 float32 points, bit 1 a /metadata group, bit 2 no /points, bit 3 a v2 /neuron1 group,
  bits 4-5 the point columns 3, 4 or 5), byte 1 the version (major 1 + bit 7, minor low bits),
  byte 2 the cell family, bytes 3 and 4 the point and structure row counts (below 64 and 32); then
  the points (16-bit integers over 16) and the structure rows (start: 8 bits unsigned; type,
  parent: 8 bits signed). Missing bytes read as zero.
*/
inline int hdf5(const std::uint8_t* d, std::size_t n)
{
  std::size_t at = 0;
  auto next = [&]() -> std::uint8_t { return at < n ? d[at++] : std::uint8_t(0); };
  const std::uint8_t flags = next(), version = next(), family = next();
  const hsize_t point_rows = next() % 64, structure_rows = next() % 32, columns = 3 + (flags >> 4) % 3;
  std::vector<double> points;
  for(hsize_t i = 0; i < point_rows * columns; ++i)
  {
    const int hi = next(), lo = next();
    points.push_back(double(std::int16_t(std::uint16_t(hi << 8 | lo))) / 16.0);
  }
  std::vector<int> structure;
  for(hsize_t i = 0; i < structure_rows; ++i)
  {
    structure.push_back(next());
    structure.push_back(std::int8_t(next()));
    structure.push_back(std::int8_t(next()));
  }
  const std::string path = (scratch_folder() / "fuzz.h5").string();
  const hid_t f = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  if(f < 0) fuzz_failure("cannot create " + path);
  if(!(flags & 4))
    h5_write_table(f, "points", (flags & 1) ? H5T_IEEE_F32LE : H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, point_rows, columns,
                   points.data());
  h5_write_table(f, "structure", H5T_STD_I32LE, H5T_NATIVE_INT, structure_rows, 3, structure.data());
  if(flags & 2) h5_write_metadata(f, 1u + (version >> 7), version & 7u, int(std::int8_t(family)) % 4);
  if(flags & 8) H5Gclose(H5Gcreate2(f, "neuron1", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));
  H5Fclose(f);
  return run_reader(path, [&] { return CGAL_tubes::IO::read_HDF5_morphology<Epick>(path); });
}
#endif

/// The volume half of the contract: a volume whose values match its size, with a finite positive
/// spacing and a finite origin (what the segmentation force relies on).
inline void check_volume(const CGAL_tubes::Volume_image& v, const std::string& file)
{
  if(v.voxel_count() == 0 || v.values.size() != v.voxel_count())
    fuzz_failure(file + ": a volume of " + std::to_string(v.values.size()) + " values for " + std::to_string(v.voxel_count()) + " voxels");
  for(int a = 0; a < 3; ++a)
    if(!std::isfinite(v.spacing[a]) || !(v.spacing[a] > 0) || !std::isfinite(v.origin[a]))
      fuzz_failure(file + ": spacing or origin not finite and positive on axis " + std::to_string(a));
}

/// The volume readers: the same bytes under each extension (the extension picks the reader, and
/// each must refuse the others' files as cleanly as its own broken ones).
inline int volume(const std::uint8_t* d, std::size_t n)
{
  const std::string text = bytes(d, n);
  for(const char* name : {"fuzz.mha", "fuzz.nii", "fuzz.nrrd", "fuzz.inr"})
  {
    const std::string path = scratch_file(name, text);
    try
    {
      check_volume(CGAL_tubes::IO::read_volume(path), path);
    }
    catch(const CGAL_tubes::IO::Read_error& e)
    {
      if(std::string(e.what()).compare(0, path.size(), path) != 0)
        fuzz_failure("Read_error does not start with the file name: " + std::string(e.what()));
    }
    catch(const std::exception& e)
    {
      fuzz_failure(path + ": exception other than Read_error: " + e.what());
    }
  }
  return 0;
}

/// Every reader target by the name of its corpus folder (test/fuzz/corpus/<name>).
inline std::vector<std::pair<std::string, Entry>> reader_targets()
{
  return {{"swc", swc}, {"asc", asc}, {"vmv", vmv}, {"pajek", pajek}, {"vtp", vtp}, {"vtk_legacy", vtk_legacy},
          {"gxl", gxl}, {"csv_pair", csv_pair}, {"node_edge", node_edge}, {"volume", volume}
#ifdef CGAL_TUBES_HAS_HDF5
          , {"hdf5", hdf5}
#endif
  };
}

} // namespace cgal_tubes_fuzz

#endif // CGAL_TUBES_TEST_FUZZ_FUZZ_READERS_H
