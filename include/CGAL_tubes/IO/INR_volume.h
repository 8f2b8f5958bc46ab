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

#include <algorithm>
#include <cmath>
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

/// ImageIO refuses a bad key with one word for all ("refused") or takes a default in silence:
/// the header's keys are checked here first, each refusal naming its line and key.
inline void check_inr_header(const std::string& path, const std::string& head)
{
  const std::size_t end = head.find("##}\n");
  std::size_t at = head.find('\n') + 1;
  bool has_x = false, has_y = false;
  for(long line = 2; at < end; ++line)
  {
    const std::size_t eol = std::min(head.find('\n', at), end);
    const std::string text = head.substr(at, eol - at);
    at = eol + 1;
    if(text.empty() || text[0] == '#') continue;
    const std::size_t eq = text.find('=');
    if(eq == std::string::npos) throw Read_error(path, line, "not an INR header line (KEY=value): '" + printable(text) + "'");
    const std::string key = text.substr(0, eq), value = text.substr(eq + 1);
    double x = 0;
    const bool number = parse_double(value, x) == Number_status::ok;
    const auto refuse = [&](const std::string& expected) {
      throw Read_error(path, line, "header key " + printable(key) + ": '" + printable(value) + "' (" + expected + " expected)");
    };
    if(key == "XDIM" || key == "YDIM" || key == "ZDIM" || key == "VDIM")
    {
      if(!number || !(x >= 1) || x != std::floor(x) || x > 2147483647.0) refuse("a positive integer");
      has_x = has_x || key == "XDIM";
      has_y = has_y || key == "YDIM";
    }
    else if((key == "VX" || key == "VY" || key == "VZ") && (!number || !(x > 0))) refuse("a positive finite voxel size");
    else if((key == "TX" || key == "TY" || key == "TZ") && !number) refuse("a finite offset");
    else if(key == "TYPE" && value != "float" && value != "signed fixed" && value != "unsigned fixed")
      refuse("float, signed fixed or unsigned fixed");
    else if(key == "PIXSIZE" && value != "8 bits" && value != "16 bits" && value != "32 bits" && value != "64 bits")
      refuse("8, 16, 32 or 64 bits");
  }
  if(!has_x || !has_y) throw Read_error(path, 0, std::string("header key ") + (has_x ? "YDIM" : "XDIM") + ": missing");
}

} // namespace internal

/*!
  \brief Reads an INR volume (`.inr`, `.inr.gz`) with CGAL's ImageIO.

  INR stores voxel sizes (`VX`, `VY`, `VZ`) and an offset (`TX`, `TY`, `TZ`, the origin), no
  orientation and no world frame (`space` = "").
  \throws Read_error for a missing, empty or unreadable file, truncated data, corrupt gzip, a
          vector image (VDIM > 1), a rotation (RX, RY, RZ), or an unsupported pixel type.
*/
inline Volume_image read_INR(const std::string& path)
{
  internal::check_volume_file(path);
  // ImageIO reads short data without complaint when gzipped: compare the (gunzipped) length with
  // the header's promise first; the header is the text up to "##}\n", a multiple of 256 bytes.
  std::string head;
  const std::uintmax_t length = internal::inflated_length(path, &head, 1 << 16);
  // ImageIO picks its reader by the content, not the name (GIS, ANALYZE, PNM, BMP, ...): only
  // INR goes through, so that a .inr file is read as INR or refused.
  const std::string magic = "#INRIMAGE-4#{";
  if(head.compare(0, magic.size(), magic) != 0)
    throw Read_error(path, 1, "'" + internal::printable(head.substr(0, magic.size())) + "' (an INR file starts with '#INRIMAGE-4#{')");
  if(head.find("##}\n") == std::string::npos)
    throw Read_error(path, 0, "truncated header: no '##}' end of header in the first " + std::to_string(head.size()) + " bytes");
  internal::check_inr_header(path, head);
  internal::Image_ptr im(::_readImageHeader(path.c_str()));
  if(!im || im->openMode == OM_CLOSE) throw Read_error(path, 0, "not a readable INR header (CGAL ImageIO refused it)");
  Volume_image v;
  v.source = path;
  if(im->vdim != 1)
    throw Read_error(path, "header key VDIM", std::to_string(im->vdim) + " (vector images are not supported; one component)");
  if(im->rx != 0 || im->ry != 0 || im->rz != 0)
    throw Read_error(path, "header keys RX, RY, RZ", "a rotated INR image is not supported");
  v.pixel_type = internal::pixel_type_of_image(*im);
  if(v.pixel_type.empty())
    throw Read_error(path, "header key TYPE", "unsupported pixel type (" + std::to_string(im->wdim * 8) + "-bit words)");
  const std::size_t end = head.find("##}\n");
  const std::uintmax_t header_bytes = end == std::string::npos ? 256 : end + 4;
  v.spacing = {{im->vx, im->vy, im->vz}};
  v.origin = {{im->tx, im->ty, im->tz}};
  internal::check_volume_geometry(path, "header keys VX, VY, VZ, TX, TY, TZ", v);
  internal::check_data_length(path, length > header_bytes ? length - header_bytes : 0,
                              internal::checked_byte_count(path, 0, "header keys XDIM, YDIM, ZDIM",
                                                           {{im->xdim, im->ydim, im->zdim}}, im->wdim));
  if(::_readImageData(im.get()) < 0 || im->data == nullptr)
    throw Read_error(path, 0, "unreadable data (CGAL ImageIO refused them)");
  ::ImageIO_close(im.get());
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
  // Built with zlib, ImageIO gzips even a file named .inr: write .inr.gz, then gunzip for .inr.
  const bool gz = internal::ends_with(internal::lower_case(path), ".gz");
  const std::string written = gz ? staging.staged_target() : staging.staged_target() + ".gz";
  if(::_writeImage(im.get(), written.c_str()) != ImageIO_NO_ERROR)
    throw Write_error(path, "CGAL ImageIO could not write the file");
  if(!gz)
  {
    internal::gunzip_file(written, staging.staged_target(), path);
    std::filesystem::remove(written);
  }
  staging.commit(std::filesystem::path(path).filename().string());
}

} // namespace IO
} // namespace CGAL_tubes

#endif // CGAL_TUBES_IO_INR_VOLUME_H
