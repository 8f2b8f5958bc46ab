// Copyright (c) 2026 CGAL_tubes developers.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_TUBES_IO_INTERNAL_HDF5_HANDLES_H
#define CGAL_TUBES_IO_INTERNAL_HDF5_HANDLES_H

// The few HDF5 C-library calls the morphology reader needs, behind handles that close themselves
// (an early throw must not leak an open file) and that silence the library's own printing to
// stderr while they live: our errors say what went wrong, in our words, naming the file.
// Only compiled when CMake found the HDF5 C library (CGAL_TUBES_HAS_HDF5).

#ifdef CGAL_TUBES_HAS_HDF5

#include <hdf5.h>

#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

namespace CGAL_tubes {
namespace IO {
namespace internal {

/// An HDF5 identifier closed by `close` when it goes out of scope; negative means "failed".
class H5_handle
{
public:
  H5_handle(hid_t id, herr_t (*close)(hid_t)) : id_(id), close_(close) {}
  ~H5_handle()
  {
    if(id_ >= 0) close_(id_);
  }
  H5_handle(const H5_handle&) = delete;
  H5_handle& operator=(const H5_handle&) = delete;
  hid_t get() const { return id_; }
  bool ok() const { return id_ >= 0; }

private:
  hid_t id_;
  herr_t (*close_)(hid_t);
};

/// Turns off HDF5's automatic error printing for its lifetime, then restores what was set.
class H5_silence
{
public:
  H5_silence()
  {
    H5Eget_auto2(H5E_DEFAULT, &function_, &data_);
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  }
  ~H5_silence() { H5Eset_auto2(H5E_DEFAULT, function_, data_); }
  H5_silence(const H5_silence&) = delete;
  H5_silence& operator=(const H5_silence&) = delete;

private:
  H5E_auto2_t function_ = nullptr;
  void* data_ = nullptr;
};

/// Whether `path` (relative to `location`) names an existing object.
inline bool h5_exists(hid_t location, const char* path)
{
  return H5Lexists(location, path, H5P_DEFAULT) > 0 && H5Oexists_by_name(location, path, H5P_DEFAULT) > 0;
}

/// The dimensions of a dataset or attribute space; empty when it cannot be read.
inline std::vector<hsize_t> h5_dimensions(hid_t space)
{
  const int rank = H5Sget_simple_extent_ndims(space);
  if(rank < 0) return {};
  std::vector<hsize_t> dims(static_cast<std::size_t>(rank));
  H5Sget_simple_extent_dims(space, dims.data(), nullptr);
  return dims;
}

/// Reads an integer attribute (plain or enumerated, any size) into `values`; false on failure.
inline bool h5_read_integer_attribute(hid_t attribute, std::vector<long long>& values)
{
  H5_handle space(H5Aget_space(attribute), H5Sclose);
  H5_handle file_type(H5Aget_type(attribute), H5Tclose);
  if(!space.ok() || !file_type.ok()) return false;
  const H5T_class_t c = H5Tget_class(file_type.get());
  if(c != H5T_INTEGER && c != H5T_ENUM) return false;
  const hssize_t n = H5Sget_simple_extent_npoints(space.get());
  if(n < 0) return false;
  // An enumeration is read in its native form, then its values as the integers they are.
  H5_handle native(H5Tget_native_type(file_type.get(), H5T_DIR_DEFAULT), H5Tclose);
  const std::size_t size = H5Tget_size(native.get());
  if(size == 0 || size > 8) return false;
  std::vector<unsigned char> raw(std::size_t(n) * size);
  if(H5Aread(attribute, native.get(), raw.data()) < 0) return false;
  H5_handle base(c == H5T_ENUM ? H5Tget_super(native.get()) : H5Tcopy(native.get()), H5Tclose);
  const bool is_signed = H5Tget_sign(base.get()) == H5T_SGN_2;
  values.clear();
  for(hssize_t i = 0; i < n; ++i)
  {
    const unsigned char* p = raw.data() + std::size_t(i) * size;
    long long v = 0;
    if(size == 1) v = is_signed ? (long long)(*(const std::int8_t*)p) : (long long)(*p);
    else if(size == 2) { std::int16_t s; std::uint16_t u; std::memcpy(&s, p, 2); std::memcpy(&u, p, 2); v = is_signed ? s : u; }
    else if(size == 4) { std::int32_t s; std::uint32_t u; std::memcpy(&s, p, 4); std::memcpy(&u, p, 4); v = is_signed ? s : u; }
    else { std::int64_t s; std::memcpy(&s, p, 8); v = s; }
    values.push_back(v);
  }
  return true;
}

} // namespace internal
} // namespace IO
} // namespace CGAL_tubes

#endif // CGAL_TUBES_HAS_HDF5

#endif // CGAL_TUBES_IO_INTERNAL_HDF5_HANDLES_H
