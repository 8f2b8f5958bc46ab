// Copyright (c) 2026 CGAL_tubes developers.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_TUBES_IO_INTERNAL_VOLUME_COMMON_H
#define CGAL_TUBES_IO_INTERNAL_VOLUME_COMMON_H

// What every volume reader and writer shares: the checks made before a library sees the file (so
// that a missing or empty file gets our message, not a library's), the conversion of stored
// samples to float, the frame changes between LPS and RAS, and the staged write that leaves the
// target untouched on failure.

#include <CGAL_tubes/IO/Read_error.h>
#include <CGAL_tubes/IO/Write_error.h>
#include <CGAL_tubes/Volume_image.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <limits>
#include <random>
#include <string>
#include <system_error>
#include <vector>

namespace CGAL_tubes {
namespace IO {
namespace internal {

inline std::string lower_case(std::string s)
{
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return s;
}

inline bool ends_with(const std::string& s, const std::string& e)
{
  return s.size() >= e.size() && s.compare(s.size() - e.size(), e.size(), e) == 0;
}

/// Refuses a path that is not a readable, non-empty regular file, with our wording.
inline void check_volume_file(const std::string& path)
{
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if(!fs::exists(st)) throw Read_error(path, 0, "cannot open the file: no such file");
  if(fs::is_directory(st)) throw Read_error(path, 0, "cannot open the file: is a directory");
  const auto bytes = fs::file_size(path, ec);
  if(!ec && bytes == 0) throw Read_error(path, 0, "empty file (0 bytes)");
}

/// The size in bytes of a pixel type name of Volume_image::pixel_type, 0 when unknown.
inline std::size_t pixel_type_size(const std::string& t)
{
  if(t == "uint8" || t == "int8") return 1;
  if(t == "uint16" || t == "int16") return 2;
  if(t == "uint32" || t == "int32" || t == "float32") return 4;
  if(t == "uint64" || t == "int64" || t == "float64") return 8;
  return 0;
}

template <typename T>
void append_as_float(const unsigned char* bytes, std::size_t n, bool swap, std::vector<float>& out)
{
  out.resize(n);
  for(std::size_t i = 0; i < n; ++i)
  {
    unsigned char b[sizeof(T)];
    std::memcpy(b, bytes + i * sizeof(T), sizeof(T));
    if(swap) std::reverse(b, b + sizeof(T));
    T v;
    std::memcpy(&v, b, sizeof(T));
    out[i] = static_cast<float>(v);
  }
}

/// Converts `n` stored samples of type `pixel_type` (in the byte order given by `swap` relative to
/// this machine) to float; false for an unknown type.
inline bool samples_to_float(const std::string& pixel_type, const void* data, std::size_t n, bool swap,
                             std::vector<float>& out)
{
  const auto* b = static_cast<const unsigned char*>(data);
  if(pixel_type == "uint8") append_as_float<std::uint8_t>(b, n, swap, out);
  else if(pixel_type == "int8") append_as_float<std::int8_t>(b, n, swap, out);
  else if(pixel_type == "uint16") append_as_float<std::uint16_t>(b, n, swap, out);
  else if(pixel_type == "int16") append_as_float<std::int16_t>(b, n, swap, out);
  else if(pixel_type == "uint32") append_as_float<std::uint32_t>(b, n, swap, out);
  else if(pixel_type == "int32") append_as_float<std::int32_t>(b, n, swap, out);
  else if(pixel_type == "uint64") append_as_float<std::uint64_t>(b, n, swap, out);
  else if(pixel_type == "int64") append_as_float<std::int64_t>(b, n, swap, out);
  else if(pixel_type == "float32") append_as_float<float>(b, n, swap, out);
  else if(pixel_type == "float64") append_as_float<double>(b, n, swap, out);
  else return false;
  return true;
}

template <typename T>
bool store_samples(const std::vector<float>& values, std::vector<unsigned char>& out)
{
  out.resize(values.size() * sizeof(T));
  for(std::size_t i = 0; i < values.size(); ++i)
  {
    const float f = values[i];
    T v = static_cast<T>(f);
    // Integers must hold the value exactly: a writer never rounds or clamps silently.
    if(std::numeric_limits<T>::is_integer &&
       (!std::isfinite(f) || double(f) < double(std::numeric_limits<T>::lowest()) ||
        double(f) > double(std::numeric_limits<T>::max()) || static_cast<float>(v) != f))
      return false;
    std::memcpy(out.data() + i * sizeof(T), &v, sizeof(T));
  }
  return true;
}

/// The values of `volume` stored as `pixel_type` in this machine's byte order.
/// \throws Write_error for an unknown type or a value the type cannot hold exactly.
inline std::vector<unsigned char> samples_of(const Volume_image& volume, const std::string& pixel_type,
                                             const std::string& path)
{
  std::vector<unsigned char> out;
  bool ok = true;
  if(pixel_type == "uint8") ok = store_samples<std::uint8_t>(volume.values, out);
  else if(pixel_type == "int8") ok = store_samples<std::int8_t>(volume.values, out);
  else if(pixel_type == "uint16") ok = store_samples<std::uint16_t>(volume.values, out);
  else if(pixel_type == "int16") ok = store_samples<std::int16_t>(volume.values, out);
  else if(pixel_type == "uint32") ok = store_samples<std::uint32_t>(volume.values, out);
  else if(pixel_type == "int32") ok = store_samples<std::int32_t>(volume.values, out);
  else if(pixel_type == "float32") ok = store_samples<float>(volume.values, out);
  else if(pixel_type == "float64") ok = store_samples<double>(volume.values, out);
  else throw Write_error(path, "cannot write pixel type '" + pixel_type + "' (uint8, int8, uint16, int16, uint32, int32, float32, float64)");
  if(!ok) throw Write_error(path, "a value does not fit pixel type " + pixel_type + " exactly");
  return out;
}

/// Checks what every writer needs: a size matching the values, positive spacing.
inline void check_writable(const Volume_image& v, const std::string& path)
{
  if(v.voxel_count() == 0 || v.values.size() != v.voxel_count())
    throw Write_error(path, "the volume has " + std::to_string(v.values.size()) + " values for " +
                              std::to_string(v.size[0]) + "x" + std::to_string(v.size[1]) + "x" +
                              std::to_string(v.size[2]) + " voxels");
  for(double s : v.spacing)
    if(!(s > 0) || !std::isfinite(s)) throw Write_error(path, "spacing must be positive and finite");
}

/// The pixel type a writer uses: the volume's own, float32 for a volume made in memory.
inline std::string pixel_type_to_write(const Volume_image& v) { return v.pixel_type.empty() ? "float32" : v.pixel_type; }

/// `v` with its world coordinates expressed in `frame` ("LPS" or "RAS"); LPS and RAS differ by the
/// sign of the first two world axes. A volume with no frame is taken as it is.
inline Volume_image in_frame(const Volume_image& v, const std::string& frame)
{
  Volume_image w = v;
  if(v.space.empty() || v.space == frame) { w.space = frame; return w; }
  for(int r = 0; r < 2; ++r)
  {
    w.origin[r] = -w.origin[r];
    for(int c = 0; c < 3; ++c) w.direction[r][c] = -w.direction[r][c];
  }
  w.space = frame;
  return w;
}

inline bool is_identity_direction(const Volume_image& v)
{
  for(int r = 0; r < 3; ++r)
    for(int c = 0; c < 3; ++c)
      if(v.direction[r][c] != (r == c ? 1.0 : 0.0)) return false;
  return true;
}

/// Splits a 4x3 "index to world" linear part (columns = D * spacing) into spacing and direction.
inline void set_axes_from_columns(const std::array<std::array<double, 3>, 3>& columns, Volume_image& v)
{
  for(int c = 0; c < 3; ++c)
  {
    const double n = std::sqrt(columns[0][c] * columns[0][c] + columns[1][c] * columns[1][c] +
                               columns[2][c] * columns[2][c]);
    v.spacing[c] = n;
    for(int r = 0; r < 3; ++r) v.direction[r][c] = n > 0 ? columns[r][c] / n : (r == c ? 1.0 : 0.0);
  }
}

/*
  A write through a library that writes to a file name (nifti_clib, teem, CGAL ImageIO), made
  atomic: the library writes into a fresh directory next to the target, under the target's own
  file names (a detached NRRD or MetaImage header names its data file, so the names must be the
  final ones); then the data files and the header last are renamed into place. On failure the
  directory is removed and the targets are untouched.
*/
class Staged_write
{
public:
  explicit Staged_write(const std::string& path) : path_(path)
  {
    namespace fs = std::filesystem;
    const fs::path target(path);
    std::error_code ec;
    if(fs::is_directory(target, ec)) throw Write_error(path, "is a directory");
    std::random_device rd;
    for(int attempt = 0;; ++attempt)
    {
      dir_ = target.parent_path() / (target.filename().string() + ".tmp-" + std::to_string(rd()));
      if(fs::create_directory(dir_, ec)) break;
      if(ec || attempt >= 16)
        throw Write_error(path, "cannot create a temporary directory next to the file: " + ec.message());
    }
  }
  Staged_write(const Staged_write&) = delete;
  Staged_write& operator=(const Staged_write&) = delete;
  ~Staged_write()
  {
    std::error_code ignored;
    std::filesystem::remove_all(dir_, ignored);
  }

  /// Where the library writes the file that will become `name` in the target's directory.
  std::string staged(const std::string& name) const { return (dir_ / name).string(); }
  std::string staged_target() const { return staged(std::filesystem::path(path_).filename().string()); }

  /// Moves every staged file into place, `last` (the header) after the others.
  void commit(const std::string& last)
  {
    namespace fs = std::filesystem;
    const fs::path parent = fs::path(path_).parent_path();
    std::vector<fs::path> files;
    for(const auto& e : fs::directory_iterator(dir_)) files.push_back(e.path());
    std::stable_partition(files.begin(), files.end(), [&](const fs::path& p) { return p.filename() != last; });
    for(const auto& f : files)
    {
      std::error_code ec;
      fs::rename(f, parent / f.filename(), ec);
      if(ec) throw Write_error(path_, "cannot move " + f.filename().string() + " into place: " + ec.message());
    }
  }

private:
  std::string path_;
  std::filesystem::path dir_;
};

} // namespace internal
} // namespace IO
} // namespace CGAL_tubes

#endif // CGAL_TUBES_IO_INTERNAL_VOLUME_COMMON_H
