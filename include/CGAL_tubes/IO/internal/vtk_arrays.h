// Copyright (c) 2026 CGAL_tubes developers.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_TUBES_IO_INTERNAL_VTK_ARRAYS_H
#define CGAL_TUBES_IO_INTERNAL_VTK_ARRAYS_H

// What the three VTK readers (XML PolyData, XML UnstructuredGrid, legacy) have in common once the
// bytes are decoded: points, line cells, point arrays; and the choice of the radius array, which
// must not depend on the encoding.

#include <CGAL_tubes/IO/Read_error.h>
#include <CGAL_tubes/IO/Read_options.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstddef>
#include <sstream>
#include <string>
#include <vector>

namespace CGAL_tubes {
namespace IO {
namespace internal {

/// Where a value came from, for error messages: an XML element path or a legacy line number.
struct Vtk_location
{
  std::string element;
  long line = 0;
};

inline Read_error vtk_error(const std::string& file, const Vtk_location& where, const std::string& reason)
{
  if(!where.element.empty()) return Read_error(file, where.element, reason);
  return Read_error(file, where.line, reason);
}

/// A point array: its name, number of components and location (values decoded on demand).
struct Vtk_array_info
{
  std::string name;
  int components = 1;
  Vtk_location where;
};

/// Polylines as a VTK file stores them, before merging.
struct Vtk_polylines
{
  std::vector<std::array<double, 3>> points;
  std::vector<std::vector<std::size_t>> lines;
  std::vector<double> radii;  ///< one per point
  std::vector<std::string> warnings;
};

inline std::string lower(std::string s)
{
  for(char& c : s) c = char(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

inline std::string list_arrays(const std::vector<Vtk_array_info>& arrays)
{
  if(arrays.empty()) return "the file has no point arrays";
  std::ostringstream os;
  os << "point arrays present: ";
  for(std::size_t i = 0; i < arrays.size(); ++i)
  {
    if(i > 0) os << ", ";
    os << '\'' << arrays[i].name << '\'';
    if(arrays[i].components != 1) os << " (" << arrays[i].components << " components)";
  }
  return os.str();
}

/*!
  Chooses the radius array (see `read_VTK_centerlines`): `options.radius_array` when given, else
  `MaximumInscribedSphereRadius` (VMTK, SimVascular), else the first array whose name contains
  "radius" or "radii" (case-insensitive), else the only point array when there is exactly one
  (with a warning). Refuses a missing array or one with several components,
  listing the arrays present. `where` locates the point data for the message.
*/
inline std::size_t select_radius_array(const std::vector<Vtk_array_info>& arrays, const Read_options& options,
                                       const std::string& file, const Vtk_location& where,
                                       std::vector<std::string>* warnings = nullptr)
{
  std::size_t chosen = arrays.size();
  std::string why;
  if(!options.radius_array.empty())
  {
    for(std::size_t i = 0; i < arrays.size() && chosen == arrays.size(); ++i)
      if(arrays[i].name == options.radius_array) chosen = i;
    if(chosen == arrays.size())
      throw vtk_error(file, where, "no point array named '" + options.radius_array + "' (the requested radius array); " +
                                       list_arrays(arrays));
  }
  else
  {
    for(std::size_t i = 0; i < arrays.size() && chosen == arrays.size(); ++i)
      if(arrays[i].name == "MaximumInscribedSphereRadius") chosen = i;
    for(std::size_t i = 0; i < arrays.size() && chosen == arrays.size(); ++i)
    {
      const std::string n = lower(arrays[i].name);
      if(n.find("radius") != std::string::npos || n.find("radii") != std::string::npos) chosen = i;
    }
    // A file with a single one-value-per-point array (tools often call it "scalars") means it as
    // the radius: use it, and say so.
    if(chosen == arrays.size() && arrays.size() == 1 && arrays[0].components == 1)
    {
      chosen = 0;
      if(warnings)
        warnings->push_back("no array named as a radius; the only point array, '" + arrays[0].name +
                            "', is used as the radius (choose another with --radius-array)");
    }
    if(chosen == arrays.size())
      throw vtk_error(file, where, "no radius array found (looked for 'MaximumInscribedSphereRadius', then a name "
                                   "containing 'radius' or 'radii', then a single point array; choose one with the "
                                   "radius_array option); " + list_arrays(arrays));
  }
  if(arrays[chosen].components != 1)
    throw vtk_error(file, arrays[chosen].where,
                    "point array '" + arrays[chosen].name + "' has " + std::to_string(arrays[chosen].components) +
                        " components and cannot be a radius (one value per point needed)");
  return chosen;
}

/// A number for a message, as short as it reads back ("-1", not "-1.000000").
inline std::string number_text(double v)
{
  std::ostringstream os;
  os.precision(17);
  os << v;
  return os.str();
}

/// Refuses non-finite coordinates.
inline void check_points(const std::vector<std::array<double, 3>>& points, std::size_t first,
                         const std::string& file, const Vtk_location& where)
{
  for(std::size_t i = first; i < points.size(); ++i)
    for(double c : points[i])
      if(!std::isfinite(c))
        throw vtk_error(file, where, "point " + std::to_string(i - first) + " has a non-finite coordinate (" +
                                         std::to_string(c) + ")");
}

/// Refuses NaN/Inf radii; refuses negative ones or takes |r| with a warning (`repair_negative_radii`).
inline void check_radii(std::vector<double>& radii, std::size_t first, const std::string& name, const Read_options& options,
                        const std::string& file, const Vtk_location& where, std::vector<std::string>& warnings)
{
  std::size_t negative = 0, first_negative = 0;
  for(std::size_t i = first; i < radii.size(); ++i)
  {
    if(!std::isfinite(radii[i]))
      throw vtk_error(file, where, "radius of point " + std::to_string(i - first) + " in array '" + name +
                                       "' is not finite (" + std::to_string(radii[i]) + ")");
    if(radii[i] < 0)
    {
      if(!options.repair_negative_radii)
        throw vtk_error(file, where, "negative radius " + std::to_string(radii[i]) + " at point " +
                                         std::to_string(i - first) + " in array '" + name +
                                         "' (set repair_negative_radii to use its absolute value)");
      if(negative++ == 0) first_negative = i - first;
      radii[i] = -radii[i];
    }
  }
  if(negative > 0)
    warnings.push_back(std::to_string(negative) + " negative radi" + (negative > 1 ? "i" : "us") + " in array '" +
                       name + "' (first: point " + std::to_string(first_negative) + ") replaced by their absolute value");
}

/// Splits VTK's (connectivity, end offsets) cell arrays into cells, checking indices and offsets.
inline void split_cells(const std::vector<double>& connectivity, const std::vector<double>& offsets,
                        std::size_t start_offset, std::size_t number_of_points, std::size_t point_base,
                        const std::string& file, const Vtk_location& conn_where, const Vtk_location& off_where,
                        std::vector<std::vector<std::size_t>>& cells)
{
  std::size_t begin = start_offset;
  for(std::size_t c = 0; c < offsets.size(); ++c)
  {
    const double o = offsets[c];
    if(!(o >= double(begin)) || o > double(connectivity.size()) || o != std::floor(o))
      throw vtk_error(file, off_where, "offsets are not increasing or out of range: offset " + std::to_string(c) +
                                           " is " + std::to_string(o) + " after " + std::to_string(begin) +
                                           " (connectivity has " + std::to_string(connectivity.size()) + " values)");
    const std::size_t end = std::size_t(o);
    std::vector<std::size_t> cell;
    cell.reserve(end - begin);
    for(std::size_t k = begin; k < end; ++k)
    {
      const double id = connectivity[k];
      if(!(id >= 0) || id >= double(number_of_points) || id != std::floor(id))
        throw vtk_error(file, conn_where, "connectivity index " + number_text(id) + " (value " + std::to_string(k) +
                                              ", cell " + std::to_string(c) + ") is out of range: " +
                                              std::to_string(number_of_points) + " points");
      cell.push_back(point_base + std::size_t(id));
    }
    cells.push_back(std::move(cell));
    begin = end;
  }
  if(begin != connectivity.size())
    throw vtk_error(file, off_where, "the last offset (" + std::to_string(begin) + ") is not the size of the connectivity (" +
                                         std::to_string(connectivity.size()) + " values)");
}

} // namespace internal
} // namespace IO
} // namespace CGAL_tubes

#endif // CGAL_TUBES_IO_INTERNAL_VTK_ARRAYS_H
