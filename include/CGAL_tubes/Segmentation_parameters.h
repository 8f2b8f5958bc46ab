// Copyright (c) 2026 CGAL_tubes developers.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_TUBES_SEGMENTATION_PARAMETERS_H
#define CGAL_TUBES_SEGMENTATION_PARAMETERS_H

// The knobs of stage 2's segmentation force (paper 3.3, "in case of a present binary
// segmentation"; DESIGN.md section 5), each default stated here once.

#include <CGAL_tubes/Volume_image.h>

#include <cstddef>
#include <memory>
#include <string>

namespace CGAL_tubes {

/// What is inside a segmentation volume (`Segmentation_inside`).
enum class Segmentation_mode
{
  automatic, ///< detected from the values (`detect_segmentation_mode()`)
  nonzero,   ///< a binary or label volume: any non-zero voxel is inside
  label,     ///< a label volume: voxels equal to `Segmentation_parameters::label` are inside
  threshold, ///< a fractional (partial-volume) segmentation: values >= `threshold` are inside
  level_set  ///< a level set, negative inside (VMTK's convention): the zero crossing is the surface
};

/// The mode's name as the report and the command line spell it.
inline const char* to_string(Segmentation_mode m)
{
  switch(m)
  {
    case Segmentation_mode::automatic: return "automatic";
    case Segmentation_mode::nonzero: return "nonzero";
    case Segmentation_mode::label: return "label";
    case Segmentation_mode::threshold: return "threshold";
    case Segmentation_mode::level_set: return "level_set";
  }
  return "?";
}

/// In which frame the centerline sees the volume (`check_segmentation_placement()`).
enum class Volume_direction_policy
{
  automatic, ///< as stored, unless the centerline lies in the volume only in one of the frames below (then that one, with a note)
  honour,    ///< as stored: world = origin + D * (spacing * index)
  ignore,    ///< the direction matrix ignored: world = origin + spacing * index (VTK image coordinates)
  negate_xy  ///< world x and y negated: the other anatomical frame (RAS against LPS), e.g. VMTK's centerlines of a MetaImage
};

/*!
  \brief The segmentation force of stage 2 (`Segmentation_external_force`): which volume, what is
  inside it, how far each vertex looks for its surface.

  Without `volume` (the default) stage 2 pulls to the centerline's round cones only.
*/
struct Segmentation_parameters
{
  /// The segmentation; empty: no segmentation force.
  std::shared_ptr<const Volume_image> volume;
  Segmentation_mode mode = Segmentation_mode::automatic;
  double label = 1;        ///< the inside label (`Segmentation_mode::label`)
  double threshold = 0.5;  ///< the inside threshold (`Segmentation_mode::threshold`)
  /*!
    Each vertex searches along +/- its normal up to max(`search_radii` local radii,
    `search_voxels` voxels) for the closest inside -> outside transition (the voxel: the smallest
    spacing). Further, the segmentation is taken for another structure and the centerline force acts.
  */
  double search_radii = 1.0;
  double search_voxels = 3.0;
  Volume_direction_policy direction = Volume_direction_policy::automatic;
  /// false: stage 2 pulls to the centerline alone and the segmentation is only measured against
  /// (the centerline-only figures of the same input; CLI `--segmentation-measure-only`).
  bool pull = true;
  /// Points per direction of the distance to the segmentation's surface (the report's `segmentation`).
  std::size_t distance_samples = 20000;
};

} // namespace CGAL_tubes

#endif // CGAL_TUBES_SEGMENTATION_PARAMETERS_H
