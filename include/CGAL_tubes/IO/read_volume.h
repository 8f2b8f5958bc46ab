// Copyright (c) 2026 CGAL_tubes developers.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_TUBES_IO_READ_VOLUME_H
#define CGAL_TUBES_IO_READ_VOLUME_H

// One entry point for every volume format, chosen by the file's extension (the counterpart of
// read_centerline() for the segmentation that stage 2 may follow).

#include <CGAL_tubes/IO/INR_volume.h>
#include <CGAL_tubes/IO/MetaImage_volume.h>
#include <CGAL_tubes/IO/NIfTI_volume.h>
#include <CGAL_tubes/IO/NRRD_volume.h>
#include <CGAL_tubes/IO/Read_error.h>
#include <CGAL_tubes/IO/internal/volume_common.h>
#include <CGAL_tubes/Volume_image.h>

#include <string>
#include <utility>
#include <vector>

namespace CGAL_tubes {
namespace IO {

/// The volume format names with the extensions that select them (and whether this build has them).
inline std::vector<std::pair<std::string, std::string>> volume_formats()
{
  return {{"nifti", std::string(".nii, .nii.gz (NIfTI-1/2") + (nifti_supported() ? ")" : "; not in this build: no nifti_clib)")},
          {"nrrd", std::string(".nrrd, .nhdr, .seg.nrrd (NRRD") + (nrrd_supported() ? ")" : "; not in this build: no teem)")},
          {"metaimage", ".mha, .mhd (MetaImage)"},
          {"inr", ".inr, .inr.gz (INRIA, CGAL ImageIO)"}};
}

/// The volume format of a path from its (lower-cased) extension, "" when it is not a volume.
inline std::string volume_format_of(const std::string& path)
{
  const std::string p = internal::lower_case(path);
  using internal::ends_with;
  if(ends_with(p, ".nii") || ends_with(p, ".nii.gz")) return "nifti";
  if(ends_with(p, ".nrrd") || ends_with(p, ".nhdr")) return "nrrd";
  if(ends_with(p, ".mha") || ends_with(p, ".mhd")) return "metaimage";
  if(ends_with(p, ".inr") || ends_with(p, ".inr.gz")) return "inr";
  return "";
}

/*!
  \brief Reads a volume of any supported format (by its extension) into a `Volume_image`: size,
  spacing, origin, direction and world frame as the file defines them, values as float.
  \throws Read_error naming the file (and the header key or element) on a missing, unreadable or
          invalid file, an unsupported pixel type, truncated data, an unknown extension, or a
          format this build has no library for.
*/
inline Volume_image read_volume(const std::string& path)
{
  const std::string format = volume_format_of(path);
  if(format == "nifti") return read_NIfTI(path);
  if(format == "nrrd") return read_NRRD(path);
  if(format == "metaimage") return read_MetaImage(path);
  if(format == "inr") return read_INR(path);
  std::string known;
  for(const auto& f : volume_formats()) known += (known.empty() ? "" : ", ") + f.second;
  throw Read_error(path, 0, "unknown volume file extension (supported: " + known + ")");
}

} // namespace IO
} // namespace CGAL_tubes

#endif // CGAL_TUBES_IO_READ_VOLUME_H
