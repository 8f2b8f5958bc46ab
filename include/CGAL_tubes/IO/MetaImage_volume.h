// Copyright (c) 2026 CGAL_tubes developers.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_TUBES_IO_METAIMAGE_VOLUME_H
#define CGAL_TUBES_IO_METAIMAGE_VOLUME_H

// MetaImage volumes (.mha, .mhd), what ITK, VMTK and 3D Slicer write. Debian has no MetaIO
// library outside the whole of ITK, so the text header is parsed here and the samples inflated
// with zlib (internal/metaimage_io.h).

#include <CGAL_tubes/IO/Volume_write_options.h>
#include <CGAL_tubes/IO/internal/metaimage_io.h>
#include <CGAL_tubes/Volume_image.h>

#include <string>

namespace CGAL_tubes {
namespace IO {

/*!
  \brief Reads a MetaImage volume: `.mha` (`ElementDataFile = LOCAL`) or `.mhd` with its data
  file; raw or `CompressedData = True` (zlib); either byte order (`BinaryDataByteOrderMSB`);
  `ElementType` MET_CHAR ... MET_DOUBLE.

  `DimSize`, `ElementSpacing`, `Offset` (the origin) and `TransformMatrix` (the direction of
  index axis c is its c-th triple, as ITK reads it) give the geometry, in ITK's LPS frame
  (`space` = "LPS"). VMTK writes its centerlines in VTK image coordinates, origin + spacing *
  index, which ignore the `TransformMatrix`: those coordinates are `origin` and `spacing` with
  an identity `direction`.
  \throws Read_error naming the file, the header line and key, and the problem: missing key,
          malformed value, unsupported element type or channel count, truncated or corrupt data.
*/
inline Volume_image read_MetaImage(const std::string& path) { return internal::read_metaimage(path); }

/*!
  \brief Writes `volume` as MetaImage: `.mha` with the samples after the header, `.mhd` with them
  in `<name>.raw` (`<name>.zraw` when compressed); zlib-compressed when `options.compress`;
  converted to LPS when the volume is RAS.
  \throws Write_error when the file cannot be written or a value does not fit the pixel type.
*/
inline void write_MetaImage(const std::string& path, const Volume_image& volume, const Volume_write_options& options = {})
{
  internal::write_metaimage(path, volume, options);
}

} // namespace IO
} // namespace CGAL_tubes

#endif // CGAL_TUBES_IO_METAIMAGE_VOLUME_H
