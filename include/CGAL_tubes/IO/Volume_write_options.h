// Copyright (c) 2026 CGAL_tubes developers.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_TUBES_IO_VOLUME_WRITE_OPTIONS_H
#define CGAL_TUBES_IO_VOLUME_WRITE_OPTIONS_H

#include <string>

namespace CGAL_tubes {
namespace IO {

/*!
  \brief Options of `write_volume()` and the per-format volume writers. The pixel type written is
  the volume's `pixel_type` (float32 when empty); `.nii.gz` and `.inr.gz` are compressed by their
  extension.
*/
struct Volume_write_options
{
  /// NRRD and MetaImage: gzip (NRRD) or zlib (MetaImage `CompressedData`) the samples.
  bool compress = false;
  /// NIfTI: 1 (348-byte header, what most tools write) or 2 (540-byte header, 64-bit sizes).
  int nifti_version = 1;
  /// NIfTI: which transforms to store: "both" (sform and qform, codes 2 and 1), "sform" or "qform".
  /// A qform can only hold a rotation (with a reflection of the third axis), not a shear.
  std::string nifti_forms = "both";
};

} // namespace IO
} // namespace CGAL_tubes

#endif // CGAL_TUBES_IO_VOLUME_WRITE_OPTIONS_H
