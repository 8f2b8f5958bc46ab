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
#include <CGAL_tubes/IO/internal/text_tokens.h>
#include <CGAL_tubes/Volume_image.h>

#include <zlib.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdio>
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

/*
  The length of a file's content after gunzip (of the file itself when it is not gzipped: zlib
  reads it through), and its first `prefix_bytes` bytes. The libraries we call do not all notice
  short data (nifti_clib fills the missing samples with zeros, ImageIO reads what there is), so the
  readers compare this length with what the header promises.
*/
inline std::uintmax_t inflated_length(const std::string& path, std::string* prefix = nullptr, std::size_t prefix_bytes = 0)
{
  gzFile f = gzopen(path.c_str(), "rb");
  if(f == nullptr) throw Read_error(path, 0, "cannot open the file");
  std::uintmax_t total = 0;
  std::vector<char> buffer(1 << 16);
  for(;;)
  {
    const int n = gzread(f, buffer.data(), unsigned(buffer.size()));
    if(n < 0)
    {
      int code = 0;
      const std::string message = gzerror(f, &code);
      gzclose(f);
      throw Read_error(path, 0, "corrupt compressed data (zlib: " + message + ")");
    }
    if(n == 0) break;
    if(prefix && prefix->size() < prefix_bytes)
      prefix->append(buffer.data(), std::min<std::size_t>(std::size_t(n), prefix_bytes - prefix->size()));
    total += std::uintmax_t(n);
  }
  gzclose(f);
  return total;
}

/// The length of a file's content: gunzipped for a `.gz` file (which also checks the stream).
inline std::uintmax_t content_length(const std::string& path)
{
  if(ends_with(lower_case(path), ".gz")) return inflated_length(path);
  std::error_code ec;
  const std::uintmax_t n = std::filesystem::file_size(path, ec);
  if(ec) throw Read_error(path, 0, "cannot open the file: " + ec.message());
  return n;
}

/// Copies the gunzipped content of `from` to `to` (for ImageIO, which gzips every file it writes
/// when built with zlib).
inline void gunzip_file(const std::string& from, const std::string& to, const std::string& path)
{
  gzFile in = gzopen(from.c_str(), "rb");
  std::FILE* out = std::fopen(to.c_str(), "wb");
  bool ok = in != nullptr && out != nullptr;
  std::vector<char> buffer(1 << 16);
  while(ok)
  {
    const int n = gzread(in, buffer.data(), unsigned(buffer.size()));
    if(n <= 0) { ok = n == 0; break; }
    ok = std::fwrite(buffer.data(), 1, std::size_t(n), out) == std::size_t(n);
  }
  if(in) gzclose(in);
  if(out && std::fclose(out) != 0) ok = false;
  if(!ok) throw Write_error(path, "cannot write the uncompressed file");
}

inline void check_data_length(const std::string& path, std::uintmax_t present, std::uintmax_t expected)
{
  if(present < expected)
    throw Read_error(path, 0, "truncated data: " + std::to_string(present) + " bytes of samples, " +
                                std::to_string(expected) + " expected");
}

/// The bytes `sizes` x `bytes_per_sample` of a header, refused when the product overflows 64
/// bits: a broken header must not wrap around to a small count that passes the length checks.
inline std::uintmax_t checked_byte_count(const std::string& path, long line, const std::string& element,
                                         const std::array<std::size_t, 3>& sizes, std::uintmax_t bytes_per_sample)
{
  std::uintmax_t n = bytes_per_sample;
  for(std::size_t s : sizes)
  {
    if(s == 0) throw Read_error(path, line, element + ": a size of 0 voxels");
    if(n > std::numeric_limits<std::uintmax_t>::max() / s)
      throw Read_error(path, line, element + ": " + std::to_string(sizes[0]) + " x " + std::to_string(sizes[1]) + " x " +
                                        std::to_string(sizes[2]) + " voxels overflow 64 bits");
    n *= std::uintmax_t(s);
  }
  return n;
}

/// Refuses a geometry no image can have: non-finite or non-positive spacing, a non-finite origin,
/// a non-finite or singular direction matrix (the segmentation force inverts it).
inline void check_volume_geometry(const std::string& path, const std::string& element, const Volume_image& v)
{
  for(int a = 0; a < 3; ++a)
    if(!std::isfinite(v.spacing[a]) || !(v.spacing[a] > 0))
      throw Read_error(path, element, "spacing of axis " + std::to_string(a) + " is " + std::to_string(v.spacing[a]) +
                                        " (positive and finite expected)");
  for(int a = 0; a < 3; ++a)
    if(!std::isfinite(v.origin[a]))
      throw Read_error(path, element, "origin coordinate " + std::to_string(a) + " is not finite");
  const auto& d = v.direction;
  for(int r = 0; r < 3; ++r)
    for(int c = 0; c < 3; ++c)
      if(!std::isfinite(d[r][c])) throw Read_error(path, element, "the direction matrix is not finite");
  const double det = d[0][0] * (d[1][1] * d[2][2] - d[1][2] * d[2][1]) - d[0][1] * (d[1][0] * d[2][2] - d[1][2] * d[2][0]) +
                     d[0][2] * (d[1][0] * d[2][1] - d[1][1] * d[2][0]);
  if(!(std::abs(det) > 1e-6))
    throw Read_error(path, element, "the direction matrix is singular (determinant " + std::to_string(det) + ")");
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
