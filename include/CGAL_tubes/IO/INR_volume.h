// Copyright (c) 2026 CGAL_tubes developers.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_TUBES_IO_INR_VOLUME_H
#define CGAL_TUBES_IO_INR_VOLUME_H

// INRIA's INR volumes (.inr, .inr.gz) through CGAL's own ImageIO (header-only in CGAL 5.5; gzip
// through zlib when CGAL_USE_ZLIB is defined, which our CMake target does).

#include <CGAL_tubes/IO/Read_error.h>
#include <CGAL_tubes/IO/Volume_write_options.h>
#include <CGAL_tubes/IO/Write_error.h>
#include <CGAL_tubes/IO/internal/volume_common.h>
#include <CGAL_tubes/Volume_image.h>

#include <CGAL/ImageIO.h>

#include <cstring>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace CGAL_tubes {
namespace IO {
namespace internal {

struct Image_deleter
{
  void operator()(_image* im) const { ::_freeImage(im); }
};
using Image_ptr = std::unique_ptr<_image, Image_deleter>;

inline std::string pixel_type_of_image(const _image& im)
{
  const std::string bits = std::to_string(im.wdim * 8);
  if(im.wordKind == WK_FLOAT && (im.wdim == 4 || im.wdim == 8)) return "float" + bits;
  if(im.wordKind == WK_FIXED && (im.wdim == 1 || im.wdim == 2 || im.wdim == 4 || im.wdim == 8))
    return (im.sign == SGN_SIGNED ? "int" : "uint") + bits;
  return "";
}

} // namespace internal

/*!
  \brief Reads an INR volume (`.inr`, `.inr.gz`) with CGAL's ImageIO.

  INR stores voxel sizes (`VX`, `VY`, `VZ`) and an offset (`TX`, `TY`, `TZ`, the origin), no
  orientation and no world frame (`space` = "").
  \throws Read_error for a missing, empty or unreadable file (truncated data included: ImageIO
          then refuses the file), a vector image (VDIM > 1), a rotation (RX, RY, RZ), or an
          unsupported pixel type.
*/
inline Volume_image read_INR(const std::string& path)
{
  internal::check_volume_file(path);
  internal::Image_ptr im(::_readImage(path.c_str()));
  if(!im || im->data == nullptr)
    throw Read_error(path, 0, "not a readable INR image (CGAL ImageIO refused the header or the data: bad header or truncated data)");
  Volume_image v;
  v.source = path;
  if(im->vdim != 1)
    throw Read_error(path, "header key VDIM", std::to_string(im->vdim) + " (vector images are not supported; one component)");
  if(im->rx != 0 || im->ry != 0 || im->rz != 0)
    throw Read_error(path, "header keys RX, RY, RZ", "a rotated INR image is not supported");
  v.pixel_type = internal::pixel_type_of_image(*im);
  if(v.pixel_type.empty())
    throw Read_error(path, "header key TYPE", "unsupported pixel type (" + std::to_string(im->wdim * 8) + "-bit words)");
  v.size = {{im->xdim, im->ydim, im->zdim}};
  v.spacing = {{im->vx, im->vy, im->vz}};
  v.origin = {{im->tx, im->ty, im->tz}};
  v.space = "";
  // ImageIO has swapped the samples to this machine's byte order.
  internal::samples_to_float(v.pixel_type, im->data, v.voxel_count(), false, v.values);
  return v;
}

/*!
  \brief Writes `volume` as INR (`.inr`, gzipped `.inr.gz`) with CGAL's ImageIO.

  ImageIO prints the voxel sizes and the origin with 6 significant digits and stores the origin
  as `float`: a geometry finer than that is rounded. INR has no orientation, so a volume whose
  direction is not the identity is refused.
  \throws Write_error for a rotated volume, a value that does not fit the pixel type, or a file
          that cannot be written.
*/
inline void write_INR(const std::string& path, const Volume_image& volume, const Volume_write_options& = {})
{
  internal::check_writable(volume, path);
  if(!internal::is_identity_direction(volume))
    throw Write_error(path, "INR stores no orientation: the direction matrix must be the identity (write NIfTI, NRRD or MetaImage)");
  const std::string type = internal::pixel_type_to_write(volume);
  const std::size_t bytes = internal::pixel_type_size(type);
  if(bytes == 0) throw Write_error(path, "INR: cannot write pixel type " + type);
  const std::vector<unsigned char> samples = internal::samples_of(volume, type, path);
  const bool is_float = type.compare(0, 5, "float") == 0;
  const bool is_signed = type.compare(0, 3, "int") == 0 || is_float;
  internal::Image_ptr im(::_createImage(volume.size[0], volume.size[1], volume.size[2], 1, volume.spacing[0],
                                        volume.spacing[1], volume.spacing[2], bytes, is_float ? WK_FLOAT : WK_FIXED,
                                        is_signed ? SGN_SIGNED : SGN_UNSIGNED));
  if(!im || im->data == nullptr) throw Write_error(path, "CGAL ImageIO: cannot make the image");
  std::memcpy(im->data, samples.data(), samples.size());
  im->tx = float(volume.origin[0]);
  im->ty = float(volume.origin[1]);
  im->tz = float(volume.origin[2]);
  internal::Staged_write staging(path);
  if(::_writeImage(im.get(), staging.staged_target().c_str()) != ImageIO_NO_ERROR)
    throw Write_error(path, "CGAL ImageIO could not write the file");
  staging.commit(std::filesystem::path(path).filename().string());
}

} // namespace IO
} // namespace CGAL_tubes

#endif // CGAL_TUBES_IO_INR_VOLUME_H
