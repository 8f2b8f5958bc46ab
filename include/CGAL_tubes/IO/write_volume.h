// Copyright (c) 2026 CGAL_tubes developers.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_TUBES_IO_WRITE_VOLUME_H
#define CGAL_TUBES_IO_WRITE_VOLUME_H

// Writes a Volume_image in the format its extension names, through the same libraries the
// readers use (nifti_clib, teem, CGAL ImageIO; MetaImage by our writer with zlib).

#include <CGAL_tubes/IO/INR_volume.h>
#include <CGAL_tubes/IO/MetaImage_volume.h>
#include <CGAL_tubes/IO/NIfTI_volume.h>
#include <CGAL_tubes/IO/NRRD_volume.h>
#include <CGAL_tubes/IO/Volume_write_options.h>
#include <CGAL_tubes/IO/Write_error.h>
#include <CGAL_tubes/IO/read_volume.h>
#include <CGAL_tubes/Volume_image.h>

#include <string>

namespace CGAL_tubes {
namespace IO {

/*!
  \brief Writes `volume` to `path` in the format of its extension (.nii, .nii.gz, .nrrd, .nhdr,
  .seg.nrrd, .mha, .mhd, .inr, .inr.gz), in the volume's pixel type (float32 when empty).
  The write is atomic: the library writes into a temporary directory next to the target and the
  files are renamed into place after a complete write; on failure the target is untouched.
  \throws Write_error naming the file and the problem.
*/
inline void write_volume(const std::string& path, const Volume_image& volume, const Volume_write_options& options = {})
{
  const std::string format = volume_format_of(path);
  if(format == "nifti") return write_NIfTI(path, volume, options);
  if(format == "nrrd") return write_NRRD(path, volume, options);
  if(format == "metaimage") return write_MetaImage(path, volume, options);
  if(format == "inr") return write_INR(path, volume, options);
  throw Write_error(path, "unknown volume file extension (.nii .nii.gz .nrrd .nhdr .seg.nrrd .mha .mhd .inr .inr.gz)");
}

} // namespace IO
} // namespace CGAL_tubes

#endif // CGAL_TUBES_IO_WRITE_VOLUME_H
