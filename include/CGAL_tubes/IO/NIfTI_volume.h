// Copyright (c) 2026 CGAL_tubes developers.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_TUBES_IO_NIFTI_VOLUME_H
#define CGAL_TUBES_IO_NIFTI_VOLUME_H

// NIfTI-1 and NIfTI-2 volumes (.nii, .nii.gz) through nifti_clib (Debian libnifti2-dev), the
// reference implementation: it reads both header versions, gunzips through znzlib and swaps bytes.

#include <CGAL_tubes/IO/Read_error.h>
#include <CGAL_tubes/IO/Volume_write_options.h>
#include <CGAL_tubes/IO/Write_error.h>
#include <CGAL_tubes/IO/internal/volume_common.h>
#include <CGAL_tubes/Volume_image.h>

#if defined(CGAL_TUBES_HAS_NIFTI)
#include <nifti2_io.h>
#endif

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <memory>
#include <string>
#include <system_error>
#include <vector>

namespace CGAL_tubes {
namespace IO {

/// Whether this build reads and writes NIfTI (nifti_clib found at configure time).
inline bool nifti_supported()
{
#if defined(CGAL_TUBES_HAS_NIFTI)
  return true;
#else
  return false;
#endif
}

#if defined(CGAL_TUBES_HAS_NIFTI)
namespace internal {

struct Nifti_deleter
{
  void operator()(nifti_image* n) const { nifti_image_free(n); }
};
using Nifti_ptr = std::unique_ptr<nifti_image, Nifti_deleter>;

inline std::string pixel_type_of_nifti(int datatype)
{
  switch(datatype)
  {
  case DT_UINT8: return "uint8";
  case DT_INT8: return "int8";
  case DT_UINT16: return "uint16";
  case DT_INT16: return "int16";
  case DT_UINT32: return "uint32";
  case DT_INT32: return "int32";
  case DT_UINT64: return "uint64";
  case DT_INT64: return "int64";
  case DT_FLOAT32: return "float32";
  case DT_FLOAT64: return "float64";
  default: return "";
  }
}

inline int nifti_datatype_of(const std::string& t)
{
  if(t == "uint8") return DT_UINT8;
  if(t == "int8") return DT_INT8;
  if(t == "uint16") return DT_UINT16;
  if(t == "int16") return DT_INT16;
  if(t == "uint32") return DT_UINT32;
  if(t == "int32") return DT_INT32;
  if(t == "float32") return DT_FLOAT32;
  if(t == "float64") return DT_FLOAT64;
  return 0;
}

/// The NIfTI standard's choice of transform: the sform when its code is set, else the qform, else
/// the voxel sizes alone ("method 1", no world frame).
inline void nifti_geometry(const nifti_image& n, Volume_image& v)
{
  const nifti_dmat44* m = n.sform_code > 0 ? &n.sto_xyz : n.qform_code > 0 ? &n.qto_xyz : nullptr;
  if(m == nullptr)
  {
    const double d[3] = {n.dx, n.dy, n.dz};
    for(int a = 0; a < 3; ++a) v.spacing[a] = d[a] > 0 ? d[a] : (d[a] < 0 ? -d[a] : d[a] == 0 ? 1.0 : d[a]);
    v.space = "";
    return;
  }
  std::array<std::array<double, 3>, 3> columns;
  for(int r = 0; r < 3; ++r)
  {
    for(int c = 0; c < 3; ++c) columns[r][c] = m->m[r][c];
    v.origin[r] = m->m[r][3];
  }
  set_axes_from_columns(columns, v);
  v.space = "RAS";
}

/// The NIfTI header's fields that nifti_clib either refuses with a word on stderr only or mends
/// in silence (a NaN offset or quaternion becomes 0): checked here, in the file's byte order
/// (sizeof_hdr tells it), so that each refusal names its field. `head`: the first 540 bytes.
class Nifti_header_check
{
public:
  Nifti_header_check(const std::string& path, const std::string& head, std::uintmax_t length) : path_(path), head_(head)
  {
    if(head.size() < 4) throw Read_error(path, 0, "truncated header: " + std::to_string(length) + " bytes (348 at least)");
    const std::uint32_t le = std::uint32_t(get_int(0, 4));
    swap_ = !(le == 348 || le == 540);
    const std::uint32_t size = std::uint32_t(get_int(0, 4));
    if(size != 348 && size != 540)
      throw Read_error(path, "header field sizeof_hdr", "'" + printable(head.substr(0, 4)) +
                                                          "' (348 or 540 in either byte order expected: not a NIfTI file)");
    if(length < size)
      throw Read_error(path, 0, "truncated header: " + std::to_string(length) + " bytes, " + std::to_string(size) + " expected");
    version2_ = size == 540;
    check_dims_and_type();
    if(!version2_) check_nifti1_floats();
  }

private:
  long long get_int(std::size_t at, int bytes) const
  {
    unsigned long long u = 0;
    for(int i = 0; i < bytes; ++i)
      u |= (unsigned long long)(unsigned char)head_[at + std::size_t(swap_ ? bytes - 1 - i : i)] << (8 * i);
    if(bytes < 8 && (u >> (8 * bytes - 1)) & 1) u |= ~0ull << (8 * bytes); // sign
    return (long long)u;
  }
  float get_float(std::size_t at) const
  {
    const std::uint32_t u = std::uint32_t(get_int(at, 4));
    float f;
    std::memcpy(&f, &u, 4);
    return f;
  }
  void check_dims_and_type() const
  {
    const std::size_t dim_at = version2_ ? 16 : 40;
    const int dim_bytes = version2_ ? 8 : 2;
    const long long rank = get_int(dim_at, dim_bytes);
    if(rank < 1 || rank > 7)
      throw Read_error(path_, "header field dim[0]", std::to_string(rank) + " (1 to 7 dimensions expected)");
    for(long long d = 1; d <= rank; ++d)
    {
      const long long n = get_int(dim_at + std::size_t(d) * std::size_t(dim_bytes), dim_bytes);
      if(n < 1) throw Read_error(path_, "header field dim[" + std::to_string(d) + "]", std::to_string(n) + " (positive sizes expected)");
    }
    const int datatype = int(get_int(version2_ ? 12 : 70, 2));
    if(pixel_type_of_nifti(datatype).empty())
      throw Read_error(path_, "header field datatype", std::string("unsupported pixel type ") + nifti_datatype_string(datatype) +
                                                         " (code " + std::to_string(datatype) + "; scalar integer or float volumes are read)");
  }
  void check_finite(std::size_t at, const std::string& field) const
  {
    if(!std::isfinite(get_float(at))) throw Read_error(path_, "header field " + field, "not finite");
  }
  void check_nifti1_floats() const
  {
    for(int i = 1; i <= 3; ++i) check_finite(76 + 4 * std::size_t(i), "pixdim[" + std::to_string(i) + "]");
    const char* quatern[6] = {"quatern_b", "quatern_c", "quatern_d", "qoffset_x", "qoffset_y", "qoffset_z"};
    if(get_int(252, 2) > 0)
      for(std::size_t i = 0; i < 6; ++i) check_finite(256 + 4 * i, quatern[i]);
    const char* rows[3] = {"srow_x", "srow_y", "srow_z"};
    if(get_int(254, 2) > 0)
      for(std::size_t i = 0; i < 12; ++i) check_finite(280 + 4 * i, std::string(rows[i / 4]) + "[" + std::to_string(i % 4) + "]");
  }

  const std::string& path_;
  const std::string& head_;
  bool swap_ = false, version2_ = false;
};

inline void apply_nifti_scaling(const nifti_image& n, Volume_image& v)
{
  // The standard: a slope of 0 means "no scaling".
  if(n.scl_slope == 0 || (n.scl_slope == 1 && n.scl_inter == 0)) return;
  for(float& x : v.values) x = float(n.scl_slope * double(x) + n.scl_inter);
}

/*
  NIfTI-2 single file: nifti_clib 3.0.1 (Debian 12) computes a zero vox_offset for NIfTI-2 and
  writes the samples without the header, so the library makes the 540-byte header
  (nifti_convert_nim2n2hdr) and we write it, the 4-byte extension flag and the samples (gzipped for
  .nii.gz), as nifti_image_write would.
*/
inline void write_nifti2(nifti_image& n, const std::vector<unsigned char>& samples, const std::string& file,
                         const std::string& path)
{
  n.nifti_type = NIFTI_FTYPE_NIFTI2_1;
  nifti_2_header h;
  if(nifti_convert_nim2n2hdr(&n, &h) != 0) throw Write_error(path, "nifti_clib cannot make the NIfTI-2 header");
  const char extension[4] = {0, 0, 0, 0};
  h.vox_offset = int64_t(sizeof h + sizeof extension);
  std::string bytes(reinterpret_cast<const char*>(&h), sizeof h);
  bytes.append(extension, sizeof extension);
  bytes.append(samples.begin(), samples.end());
  const bool gz = ends_with(lower_case(file), ".gz");
  gzFile f = gzopen(file.c_str(), gz ? "wb" : "wbT"); // "T": zlib writes it as it is
  const bool ok = f != nullptr && gzwrite(f, bytes.data(), unsigned(bytes.size())) == int(bytes.size());
  if(f == nullptr || gzclose(f) != Z_OK || !ok) throw Write_error(path, "cannot write the NIfTI-2 file");
}

} // namespace internal
#endif

/*!
  \brief Reads a NIfTI-1 or NIfTI-2 volume (`.nii`, `.nii.gz`) with nifti_clib.

  World coordinates are NIfTI's RAS (`space` = "RAS") from the sform when `sform_code > 0`, else
  from the qform when `qform_code > 0`; with neither, the voxel sizes alone (`space` = ""). The
  stored values are scaled by `scl_slope` and `scl_inter` when the slope is non-zero.
  \throws Read_error for a missing, empty or unreadable file, a volume with more than one time
          point or component, an unsupported pixel type (RGB, complex, ...) or truncated data; and
          when the build has no NIfTI support.
*/
inline Volume_image read_NIfTI(const std::string& path)
{
  internal::check_volume_file(path);
#if !defined(CGAL_TUBES_HAS_NIFTI)
  throw Read_error(path, 0, "NIfTI support is not compiled in (install nifti_clib: apt install libnifti2-dev, and reconfigure)");
#else
  // First the whole (gunzipped) length: a corrupt gzip stream gets zlib's word, and short data are
  // caught (nifti_clib would fill the missing samples with zeros).
  std::string head;
  const std::uintmax_t length = internal::inflated_length(path, &head, 540);
  internal::Nifti_header_check(path, head, length);
  internal::Nifti_ptr n(nifti_image_read(path.c_str(), 0));
  if(!n) throw Read_error(path, 0, "not a readable NIfTI-1/NIfTI-2 header (nifti_clib refused it)");
  for(int d = 4; d <= 7; ++d)
    if(n->dim[0] >= d && n->dim[d] > 1)
      throw Read_error(path, "header field dim[" + std::to_string(d) + "]",
                       std::to_string(n->dim[d]) + " (a " + std::to_string(n->dim[0]) +
                         "-D volume: only 3-D scalar volumes are read; extract one time point or component)");
  Volume_image v;
  v.source = path;
  v.pixel_type = internal::pixel_type_of_nifti(n->datatype);
  if(v.pixel_type.empty())
    throw Read_error(path, "header field datatype",
                     std::string("unsupported pixel type ") + nifti_datatype_string(n->datatype) +
                       " (scalar integer or float volumes are read)");
  v.size = {{std::size_t(std::max<int64_t>(n->nx, 1)), std::size_t(std::max<int64_t>(n->ny, 1)),
             std::size_t(std::max<int64_t>(n->nz, 1))}};
  internal::nifti_geometry(*n, v);
  internal::check_volume_geometry(path, n->sform_code > 0 ? "header field srow_x/y/z (sform)" :
                                        n->qform_code > 0 ? "header fields quatern, pixdim (qform)" : "header field pixdim", v);
  const std::uintmax_t bytes = internal::checked_byte_count(path, 0, "header field dim", v.size, std::uintmax_t(std::max(n->nbyper, 1)));
  internal::check_data_length(path, length > std::uintmax_t(n->iname_offset) ? length - std::uintmax_t(n->iname_offset) : 0, bytes);
  if(nifti_image_load(n.get()) < 0 || n->data == nullptr)
    throw Read_error(path, 0, "truncated or unreadable data: " + std::to_string(v.voxel_count()) + " voxels of " +
                                std::to_string(n->nbyper) + " bytes expected (nifti_clib could not read them)");
  // nifti_image_load has swapped the bytes to this machine's order.
  internal::samples_to_float(v.pixel_type, n->data, v.voxel_count(), false, v.values);
  internal::apply_nifti_scaling(*n, v);
  return v;
#endif
}

/*!
  \brief Writes `volume` as NIfTI (`.nii`, or gzipped `.nii.gz`) with nifti_clib: version 1 or 2
  and the sform and/or qform as `options` say, in RAS (an LPS volume is converted).
  \throws Write_error when the file cannot be written, a value does not fit the pixel type, a
          qform is asked for a direction that is not a rotation, or the build has no NIfTI support.
*/
inline void write_NIfTI(const std::string& path, const Volume_image& volume, const Volume_write_options& options = {})
{
  internal::check_writable(volume, path);
#if !defined(CGAL_TUBES_HAS_NIFTI)
  (void)options;
  throw Write_error(path, "NIfTI support is not compiled in (install nifti_clib: apt install libnifti2-dev, and reconfigure)");
#else
  const Volume_image v = internal::in_frame(volume, "RAS");
  const std::string type = internal::pixel_type_to_write(v);
  const int datatype = internal::nifti_datatype_of(type);
  if(datatype == 0) throw Write_error(path, "NIfTI: cannot write pixel type " + type);
  const bool sform = options.nifti_forms == "both" || options.nifti_forms == "sform";
  const bool qform = options.nifti_forms == "both" || options.nifti_forms == "qform";
  if(!sform && !qform) throw Write_error(path, "nifti_forms must be both, sform or qform, not '" + options.nifti_forms + "'");
  const std::vector<unsigned char> samples = internal::samples_of(v, type, path);

  const int64_t dims[8] = {3, int64_t(v.size[0]), int64_t(v.size[1]), int64_t(v.size[2]), 1, 1, 1, 1};
  internal::Nifti_ptr n(nifti_make_new_nim(dims, datatype, 1));
  if(!n) throw Write_error(path, "nifti_clib: cannot make the image");
  std::memcpy(n->data, samples.data(), samples.size());
  n->dx = n->pixdim[1] = v.spacing[0];
  n->dy = n->pixdim[2] = v.spacing[1];
  n->dz = n->pixdim[3] = v.spacing[2];
  n->xyz_units = NIFTI_UNITS_MM;
  nifti_dmat44 m;
  for(int r = 0; r < 4; ++r)
    for(int c = 0; c < 4; ++c) m.m[r][c] = r == 3 ? (c == 3 ? 1 : 0) : c == 3 ? v.origin[r] : v.direction[r][c] * v.spacing[c];
  if(sform)
  {
    n->sform_code = NIFTI_XFORM_ALIGNED_ANAT;
    n->sto_xyz = m;
  }
  if(qform)
  {
    double dx, dy, dz;
    n->qform_code = NIFTI_XFORM_SCANNER_ANAT;
    nifti_dmat44_to_quatern(m, &n->quatern_b, &n->quatern_c, &n->quatern_d, &n->qoffset_x, &n->qoffset_y,
                            &n->qoffset_z, &dx, &dy, &dz, &n->qfac);
    const nifti_dmat44 back = nifti_quatern_to_dmat44(n->quatern_b, n->quatern_c, n->quatern_d, n->qoffset_x,
                                                      n->qoffset_y, n->qoffset_z, dx, dy, dz, n->qfac);
    for(int r = 0; r < 3; ++r)
      for(int c = 0; c < 3; ++c)
        if(std::abs(back.m[r][c] - m.m[r][c]) > 1e-6 * v.spacing[c])
          throw Write_error(path, "NIfTI qform: the direction matrix is not a rotation (write an sform)");
  }
  internal::Staged_write staging(path);
  if(nifti_set_filenames(n.get(), staging.staged_target().c_str(), 0, 1) != 0)
    throw Write_error(path, "nifti_clib refuses the file name (extension .nii or .nii.gz expected)");
  if(options.nifti_version == 2) internal::write_nifti2(*n, samples, staging.staged_target(), path);
  else nifti_image_write(n.get());
  std::error_code ec;
  if(!std::filesystem::exists(staging.staged_target(), ec)) throw Write_error(path, "nifti_clib could not write the file");
  staging.commit(std::filesystem::path(path).filename().string());
#endif
}

} // namespace IO
} // namespace CGAL_tubes

#endif // CGAL_TUBES_IO_NIFTI_VOLUME_H
