// Copyright (c) 2026 CGAL_tubes developers.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_TUBES_VOLUME_IMAGE_H
#define CGAL_TUBES_VOLUME_IMAGE_H

// A scalar volume on a regular grid placed in world coordinates: what the volume readers
// (NIfTI, NRRD, MetaImage, INR) produce and what the segmentation force of stage 2 samples
// (paper 3.3, "in case of a present binary segmentation"; DESIGN.md section 5).

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

namespace CGAL_tubes {

/*!
  \brief A scalar volume: `size[0] x size[1] x size[2]` voxels with values stored with index i
  fastest, then j, then k, placed in world coordinates (millimetres, the centerline's frame) by

      world(i, j, k) = origin + D * (spacing[0] i, spacing[1] j, spacing[2] k)^T,

  where D = `direction` is the orientation matrix whose *columns* are the world directions of the
  index axes (`direction[r][c]` = component r of axis c; the ITK / MetaImage / NRRD convention).
  `origin` is the world position of the centre of voxel (0, 0, 0).

  Values are kept as `float` whatever the file stores (`pixel_type` says what it stored): labels
  up to 2^24 and every 8- and 16-bit value are exact.
*/
struct Volume_image
{
  std::array<std::size_t, 3> size{{0, 0, 0}};
  std::array<double, 3> spacing{{1, 1, 1}};
  std::array<double, 3> origin{{0, 0, 0}};
  std::array<std::array<double, 3>, 3> direction{{{{1, 0, 0}}, {{0, 1, 0}}, {{0, 0, 1}}}};
  /// What the file stored: "uint8", "int8", "uint16", "int16", "uint32", "int32", "float32", "float64", ...
  std::string pixel_type;
  /// The world frame the file defines its coordinates in: "LPS" (ITK, MetaImage, DICOM; NRRD's
  /// `left-posterior-superior`), "RAS" (NIfTI's qform/sform; NRRD's `right-anterior-superior`), or
  /// "" when the file names none (INR, NIfTI without qform/sform, NRRD without `space`). Readers keep
  /// the coordinates as the file defines them (no conversion), so that a centerline made from that
  /// file by another tool is in the same frame; writers convert only where the format has a fixed frame.
  std::string space;
  /// The file it was read from (for messages); empty for a volume made in memory.
  std::string source;
  std::vector<float> values;

  std::size_t voxel_count() const { return size[0] * size[1] * size[2]; }
  std::size_t linear_index(std::size_t i, std::size_t j, std::size_t k) const
  {
    return i + size[0] * (j + size[1] * k);
  }
  float value(std::size_t i, std::size_t j, std::size_t k) const { return values[linear_index(i, j, k)]; }

  /// The world position of the (continuous) index (i, j, k).
  std::array<double, 3> world_of_index(const std::array<double, 3>& ijk) const
  {
    std::array<double, 3> w = origin;
    for(int r = 0; r < 3; ++r)
      for(int c = 0; c < 3; ++c) w[r] += direction[r][c] * spacing[c] * ijk[c];
    return w;
  }

  /// The continuous index of the world point `p` (the inverse of `world_of_index()`; the
  /// direction matrix is inverted, not assumed orthogonal, since some files store sheared ones).
  std::array<double, 3> index_of_world(const std::array<double, 3>& p) const
  {
    const auto& d = direction;
    const double det = d[0][0] * (d[1][1] * d[2][2] - d[1][2] * d[2][1]) -
                       d[0][1] * (d[1][0] * d[2][2] - d[1][2] * d[2][0]) +
                       d[0][2] * (d[1][0] * d[2][1] - d[1][1] * d[2][0]);
    std::array<std::array<double, 3>, 3> inv;
    inv[0][0] = (d[1][1] * d[2][2] - d[1][2] * d[2][1]) / det;
    inv[0][1] = (d[0][2] * d[2][1] - d[0][1] * d[2][2]) / det;
    inv[0][2] = (d[0][1] * d[1][2] - d[0][2] * d[1][1]) / det;
    inv[1][0] = (d[1][2] * d[2][0] - d[1][0] * d[2][2]) / det;
    inv[1][1] = (d[0][0] * d[2][2] - d[0][2] * d[2][0]) / det;
    inv[1][2] = (d[0][2] * d[1][0] - d[0][0] * d[1][2]) / det;
    inv[2][0] = (d[1][0] * d[2][1] - d[1][1] * d[2][0]) / det;
    inv[2][1] = (d[0][1] * d[2][0] - d[0][0] * d[2][1]) / det;
    inv[2][2] = (d[0][0] * d[1][1] - d[0][1] * d[1][0]) / det;
    const std::array<double, 3> q{{p[0] - origin[0], p[1] - origin[1], p[2] - origin[2]}};
    std::array<double, 3> ijk{{0, 0, 0}};
    for(int r = 0; r < 3; ++r)
    {
      for(int c = 0; c < 3; ++c) ijk[r] += inv[r][c] * q[c];
      ijk[r] /= spacing[r];
    }
    return ijk;
  }

  /// Trilinear interpolation at the continuous index `ijk`, clamped to the grid (a point outside
  /// takes the value of the nearest boundary voxel).
  double interpolate_at_index(const std::array<double, 3>& ijk) const
  {
    std::array<std::size_t, 3> lo;
    std::array<double, 3> t;
    for(int a = 0; a < 3; ++a)
    {
      const double hi = double(size[a] - 1);
      const double x = std::min(std::max(ijk[a], 0.0), hi);
      const double f = std::floor(x);
      lo[a] = std::size_t(f);
      t[a] = x - f;
      if(lo[a] + 1 >= size[a]) { lo[a] = size[a] > 1 ? size[a] - 2 : 0; t[a] = size[a] > 1 ? 1.0 : 0.0; }
    }
    double v = 0;
    for(int c = 0; c < 8; ++c)
    {
      const std::size_t di = c & 1, dj = (c >> 1) & 1, dk = (c >> 2) & 1;
      const double w = (di ? t[0] : 1 - t[0]) * (dj ? t[1] : 1 - t[1]) * (dk ? t[2] : 1 - t[2]);
      if(w == 0) continue;
      v += w * value(std::min(lo[0] + di, size[0] - 1), std::min(lo[1] + dj, size[1] - 1),
                     std::min(lo[2] + dk, size[2] - 1));
    }
    return v;
  }

  /// Trilinear interpolation at the world point `p`.
  double interpolate(const std::array<double, 3>& p) const { return interpolate_at_index(index_of_world(p)); }
};

} // namespace CGAL_tubes

#endif // CGAL_TUBES_VOLUME_IMAGE_H
