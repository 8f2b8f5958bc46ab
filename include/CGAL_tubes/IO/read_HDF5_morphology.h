// Copyright (c) 2026 CGAL_tubes developers.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_TUBES_IO_READ_HDF5_MORPHOLOGY_H
#define CGAL_TUBES_IO_READ_HDF5_MORPHOLOGY_H

#include <CGAL_tubes/Centerline_graph.h>
#include <CGAL_tubes/IO/Read_error.h>
#include <CGAL_tubes/IO/Read_options.h>
#include <CGAL_tubes/IO/internal/hdf5_handles.h>
#include <CGAL_tubes/IO/internal/text_tokens.h>
#include <CGAL_tubes/IO/read_SWC.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <unordered_map>
#include <vector>

namespace CGAL_tubes {
namespace IO {

/// Whether this build reads HDF5 morphologies (CMake found the HDF5 C library).
constexpr bool hdf5_morphology_supported()
{
#ifdef CGAL_TUBES_HAS_HDF5
  return true;
#else
  return false;
#endif
}

namespace internal {

/// The two datasets of a MorphIO HDF5 morphology: `/points` rows (x y z d), `/structure` rows
/// (first point, section type, parent section).
struct H5_morphology
{
  std::vector<double> points;    // 4 per row
  std::vector<long long> structure;  // 3 per row
  std::size_t point_rows = 0, sections = 0;
  std::string version = "1.0";
};

#ifdef CGAL_TUBES_HAS_HDF5

/// Reads a two-dimensional dataset with `columns` columns, converted to `memory_type`.
template <typename T>
std::vector<T> h5_read_table(hid_t file, const char* name, hsize_t columns, hid_t memory_type, std::size_t& rows,
                             const std::string& path, std::size_t max_rows)
{
  const std::string element = std::string("/") + name;
  if(!h5_exists(file, name))
    throw Read_error(path, element, "missing dataset (a MorphIO morphology has /points and /structure)");
  H5_handle data(H5Dopen2(file, name, H5P_DEFAULT), H5Dclose);
  if(!data.ok()) throw Read_error(path, element, "not a dataset");
  H5_handle space(H5Dget_space(data.get()), H5Sclose);
  const std::vector<hsize_t> dims = h5_dimensions(space.get());
  if(dims.size() != 2 || dims[1] != columns)
  {
    std::string shape;
    for(hsize_t d : dims) shape += (shape.empty() ? "" : " x ") + std::to_string(d);
    throw Read_error(path, element, "shape " + (shape.empty() ? std::string("scalar") : shape) + ", expected n x " +
                                      std::to_string(columns));
  }
  H5_handle type(H5Dget_type(data.get()), H5Tclose);
  const H5T_class_t c = H5Tget_class(type.get());
  if(c != H5T_INTEGER && c != H5T_FLOAT) throw Read_error(path, element, "not a numeric dataset");
  // A chunked dataset may declare far more rows than the file holds: check before allocating.
  if(dims[0] > hsize_t(max_rows))
    throw Read_error(path, element, std::to_string(dims[0]) + " rows, more than the limit of " +
                                      std::to_string(max_rows) + " samples (Read_options::max_samples, --max-samples)");
  rows = std::size_t(dims[0]);
  std::vector<T> values(rows * std::size_t(columns));
  if(!values.empty() && H5Dread(data.get(), memory_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()) < 0)
    throw Read_error(path, element, "cannot read the dataset");
  return values;
}

/// The format version from `/metadata`: 1.0 without the group, else its `version` attribute
/// (1.1 to 1.3 accepted), and a `cell_family` of 0 (neuron), 1 (glia) or 2 (spine).
inline std::string h5_read_version(hid_t file, const std::string& path)
{
  if(!h5_exists(file, "metadata")) return "1.0";
  H5_handle group(H5Gopen2(file, "metadata", H5P_DEFAULT), H5Gclose);
  if(!group.ok()) throw Read_error(path, "/metadata", "not a group");
  std::vector<long long> v;
  if(H5Aexists(group.get(), "version") <= 0) throw Read_error(path, "/metadata", "no 'version' attribute");
  {
    H5_handle a(H5Aopen(group.get(), "version", H5P_DEFAULT), H5Aclose);
    if(!h5_read_integer_attribute(a.get(), v) || v.size() != 2)
      throw Read_error(path, "/metadata", "attribute 'version' is not two integers (major, minor)");
  }
  const std::string version = std::to_string(v[0]) + "." + std::to_string(v[1]);
  if(v[0] != 1 || v[1] < 1 || v[1] > 3)
    throw Read_error(path, "/metadata", "unsupported version " + version + " (1.0 to 1.3 are read)");
  if(H5Aexists(group.get(), "cell_family") > 0)
  {
    H5_handle a(H5Aopen(group.get(), "cell_family", H5P_DEFAULT), H5Aclose);
    if(!h5_read_integer_attribute(a.get(), v) || v.size() != 1 || v[0] < 0 || v[0] > 2)
      throw Read_error(path, "/metadata", "attribute 'cell_family' is not 0 (neuron), 1 (glia) or 2 (spine)");
  }
  return version;
}

inline H5_morphology h5_read_morphology(const std::string& path, const Read_options& options)
{
  std::ifstream probe = open_for_reading(path);  // a missing file is "cannot open", not "not an HDF5 file"
  probe.seekg(0, std::ios::end);
  if(std::uint64_t(std::streamoff(probe.tellg())) > options.max_input_bytes)
    throw Read_error(path, 0, "the input is larger than the limit of " + std::to_string(options.max_input_bytes) +
                                " bytes (Read_options::max_input_bytes, --max-input-bytes)");
  H5_silence silence;
  if(H5Fis_hdf5(path.c_str()) <= 0) throw Read_error(path, 0, "not an HDF5 file");
  H5_handle file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  if(!file.ok()) throw Read_error(path, 0, "cannot open the HDF5 file");
  if(h5_exists(file.get(), "neuron1") && !h5_exists(file.get(), "points"))
    throw Read_error(path, "/neuron1", "the old HDF5 v2 layout is not read (convert with `morph-tool convert`)");
  H5_morphology m;
  m.version = h5_read_version(file.get(), path);
  m.points = h5_read_table<double>(file.get(), "points", 4, H5T_NATIVE_DOUBLE, m.point_rows, path,
                                          options.max_samples);
  m.structure = h5_read_table<long long>(file.get(), "structure", 3, H5T_NATIVE_LLONG, m.sections, path,
                                              options.max_samples);
  return m;
}

#endif // CGAL_TUBES_HAS_HDF5

/// Checks one `/structure` row against the layout: points in order, parents before children,
/// the soma (type 1) only as the first section.
inline void h5_check_section(const H5_morphology& m, std::size_t i, const std::string& path)
{
  const long long* row = &m.structure[3 * i];
  const std::string element = "/structure row " + std::to_string(i);
  const long long end = i + 1 < m.sections ? m.structure[3 * (i + 1)] : (long long)m.point_rows;
  if(m.point_rows == 0) throw Read_error(path, "/points", "no point (the dataset has no row)");
  if(i == 0 && row[0] != 0)
    throw Read_error(path, element, "the first section starts at point " + std::to_string(row[0]) + ", not 0");
  // Each row's first point, this one's and the next one's (which ends this section), in range.
  for(std::size_t j = i; j <= i + 1 && j < m.sections; ++j)
  {
    const long long first = m.structure[3 * j];
    if(first < 0 || first >= (long long)m.point_rows)
      throw Read_error(path, "/structure row " + std::to_string(j),
                       "section " + std::to_string(j) + " starts at point " + std::to_string(first) + ", outside the " +
                         std::to_string(m.point_rows) + " points (0 to " + std::to_string((long long)m.point_rows - 1) + ")");
  }
  if(i + 1 < m.sections && end < row[0])  // equal: section i is empty, said below
    throw Read_error(path, "/structure row " + std::to_string(i + 1),
                     "section " + std::to_string(i + 1) + " starts at point " + std::to_string(end) + ", not after section " +
                       std::to_string(i) + "'s first point " + std::to_string(row[0]) + " (sections are stored in point order)");
  if(row[0] < 0 || row[0] >= end || end > (long long)m.point_rows)
    throw Read_error(path, element, "section " + std::to_string(i) + " has no point (points " + std::to_string(row[0]) +
                                      " to " + std::to_string(end - 1) + " of " + std::to_string(m.point_rows) + ")");
  if(row[1] < 1) throw Read_error(path, element, "section type " + std::to_string(row[1]) + " (1 soma, 2 axon, 3 dendrite, ...)");
  if(row[1] == 1 && i != 0) throw Read_error(path, element, "a soma section (type 1) that is not the first section");
  if(row[2] < -1 || row[2] >= (long long)i)
    throw Read_error(path, element, "parent section " + std::to_string(row[2]) + " of section " + std::to_string(i) +
                                      (row[2] < -1 ? " (-1 or an earlier section expected)" : " does not come before it"));
}

/// The SWC records of a checked morphology: the soma's points chained as type-1 samples, each
/// section's points chained from its parent's last point (MorphIO repeats that point as the
/// child's first: the repetition is dropped), a root section's first point a root. Sample ids
/// are the rows of `/points`.
inline std::vector<SWC_record> h5_records(const H5_morphology& m, const Read_options& options, const std::string& path,
                                          std::size_t& negative)
{
  constexpr std::size_t none = std::numeric_limits<std::size_t>::max();
  std::vector<SWC_record> records;
  std::vector<std::size_t> last(m.sections, none);
  const bool has_soma = m.sections > 0 && m.structure[1] == 1;
  for(std::size_t i = 0; i < m.sections; ++i)
  {
    const long long* row = &m.structure[3 * i];
    const std::size_t end = i + 1 < m.sections ? std::size_t(m.structure[3 * (i + 1)]) : m.point_rows;
    std::size_t from = row[2] < 0 ? none : last[std::size_t(row[2])];
    if(has_soma && row[2] == 0) from = 0;  // a neurite hangs from the soma, not from its last contour point
    for(std::size_t p = std::size_t(row[0]); p < end; ++p)
    {
      const double* q = &m.points[4 * p];
      if(p == std::size_t(row[0]) && from != none && !(has_soma && row[2] == 0) && records[from].x == q[0] &&
         records[from].y == q[1] && records[from].z == q[2])
        continue;
      SWC_record r;
      r.id = (long long)p;
      r.type = row[1];
      r.x = q[0]; r.y = q[1]; r.z = q[2]; r.r = 0.5 * q[3];
      r.line = 0;
      for(int c = 0; c < 4; ++c)
        if(!std::isfinite(q[c]))
        {
          std::ostringstream os;
          os << "xyzd"[c] << (c < 3 ? " coordinate" : " (diameter)") << " is not finite (" << q[c] << ")";
          throw Read_error(path, "/points row " + std::to_string(p), os.str());
        }
      if(r.r < 0)
      {
        if(!options.repair_negative_radii)
        {
          std::ostringstream os;
          os << "negative diameter " << q[3];
          throw Read_error(path, "/points row " + std::to_string(p), os.str());
        }
        ++negative;
        r.r = -r.r;
      }
      r.parent = from == none ? -1 : records[from].id;
      from = records.size();
      records.push_back(r);
    }
    last[i] = from;
  }
  return records;
}

} // namespace internal

/*!
  \brief Reads a MorphIO / NeuroM HDF5 morphology (`.h5`, layout version 1.0 to 1.3).

  Datasets: `/points`, n rows `x y z d` (d the diameter), and `/structure`, one row per section
  `first_point type parent`: section i owns the points from its `first_point` to the next
  section's. Type 1 (soma) may only be the first section: its points are the soma contour or
  stack, collapsed by the soma rule of read_SWC(). A parent of -1 marks a root section. A child
  section's first point repeats its parent's last point (MorphIO's convention): the repetition is
  dropped, so the child continues from the parent's last sample. `/metadata` (versions 1.1+)
  carries `version` (two integers) and `cell_family` (0 neuron, 1 glia, 2 spine); without it
  the file is version 1.0. Other groups (perimeters, organelles) are not read. Sample ids are the
  rows of `/points` (from 0). The type filter and repairs are those of read_SWC().

  Needs the HDF5 C library at build time (see `hdf5_morphology_supported()`).

  \throws Read_error (file, dataset or row, reason) on: a file that is not HDF5, a missing or
  non-numeric `/points` or `/structure`, a shape other than n x 4 and m x 3, an unsupported
  `version`, a bad `cell_family`, the old v2 layout, a section without points or whose points do
  not follow the previous one's, a type below 1, a soma section that is not first, a parent that
  is not -1 or an earlier section, a negative diameter (unless `options.repair_negative_radii`);
  and, in a build without HDF5, on every call, naming the converter to use.
*/
template <typename K>
Centerline_input<K> read_HDF5_morphology(const std::string& path, const Read_options& options = {})
{
#ifdef CGAL_TUBES_HAS_HDF5
  Centerline_input<K> result;
  result.source = path;
  result.format = "h5";
  const internal::H5_morphology m = internal::h5_read_morphology(path, options);
  if(m.sections == 0) throw Read_error(path, "/structure", "no section");
  for(std::size_t i = 0; i < m.sections; ++i) internal::h5_check_section(m, i, path);
  std::size_t negative = 0;
  const std::vector<internal::SWC_record> records = internal::h5_records(m, options, path, negative);
  if(negative > 0)
    result.warnings.push_back(std::to_string(negative) + " negative diameter(s) replaced by the absolute value");
  std::unordered_map<long long, std::size_t> index_of;
  for(std::size_t i = 0; i < records.size(); ++i) index_of.emplace(records[i].id, i);
  internal::swc_records_to_input(records, index_of, options, result);
  return result;
#else
  (void)options;
  throw Read_error(path, 0, "this build has no HDF5 support; convert with `morph-tool convert " + path +
                              " file.swc` and read the SWC, or rebuild with the HDF5 C library (libhdf5-dev)");
#endif
}

} // namespace IO
} // namespace CGAL_tubes

#endif // CGAL_TUBES_IO_READ_HDF5_MORPHOLOGY_H
