// Copyright (c) 2026 CGAL_tubes developers.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_TUBES_SEGMENTATION_INSIDE_H
#define CGAL_TUBES_SEGMENTATION_INSIDE_H

// What is inside a segmentation, as one implicit function f(p) < 0 inside, built on the volume's
// trilinear interpolation so that its surface is a sub-voxel level set in every mode (paper 3.3
// searches "the closest boundary voxel"; a voxel-accurate boundary would cap the accuracy at
// half a voxel).

#include <CGAL_tubes/Segmentation_parameters.h>
#include <CGAL_tubes/Volume_image.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>

namespace CGAL_tubes {

/// The mode detected from a volume, and why (the report's `segmentation.mode_reason`).
struct Segmentation_mode_detection
{
  Segmentation_mode mode = Segmentation_mode::automatic; ///< `automatic`: undecidable (`reason` says why)
  std::string reason;
};

/*!
  \brief Detects what is inside from the values: negative floats -> a level set (VMTK's
  convention); whole numbers without negatives (binary or labels) -> any non-zero voxel; floats
  in [0, 1] -> a fractional segmentation at the threshold 0.5. Anything else (an intensity image,
  negative labels) is undecidable: `mode` stays `automatic` and the caller must say.
*/
inline Segmentation_mode_detection detect_segmentation_mode(const Volume_image& v)
{
  Segmentation_mode_detection d;
  if(v.values.empty()) { d.reason = "the volume has no voxel"; return d; }
  const auto mm = std::minmax_element(v.values.begin(), v.values.end());
  const double lo = *mm.first, hi = *mm.second;
  bool whole = true;
  std::set<float> labels;
  for(float x : v.values)
  {
    if(x != std::floor(x)) { whole = false; break; }
    if(labels.size() < 256) labels.insert(x);
  }
  std::ostringstream os;
  os << "values in [" << lo << ", " << hi << "]";
  if(whole && lo >= 0)
  {
    d.mode = Segmentation_mode::nonzero;
    os << ", whole numbers (" << (labels.size() >= 256 ? "256 or more" : std::to_string(labels.size()))
       << " distinct): a binary or label volume, every non-zero voxel inside";
  }
  else if(!whole && lo < 0)
  {
    d.mode = Segmentation_mode::level_set;
    os << ", negative reals: a level set, negative inside";
  }
  else if(!whole && lo >= 0 && hi <= 1)
  {
    d.mode = Segmentation_mode::threshold;
    os << " (reals): a fractional segmentation, inside from 0.5";
  }
  else
    os << ": neither a label volume, a fractional segmentation in [0, 1] nor a level set with negative reals;"
          " say what is inside (label, threshold or level set)";
  d.reason = os.str();
  return d;
}

/*!
  \brief The implicit function of a segmentation: `operator()(p) < 0` inside, > 0 outside, the
  surface its zero set, at world points (millimetres).

  The volume's values are mapped once per voxel (level set: f = v; threshold: f = T - v; label:
  f = 1/2 - [v == L]; nonzero: f = 1/2 - [v != 0]) and then interpolated trilinearly, so the
  surface of a binary volume is the 1/2 iso-surface of its interpolated indicator, between voxel
  centres. Outside the grid the nearest boundary voxel's value holds (`Volume_image::interpolate()`).
*/
class Segmentation_inside
{
public:
  /*!
    \param v the volume
    \param p the mode (`automatic`: detected), label and threshold
    (placed as the volume says; `placed_volume()` places it in another frame)
    \throws std::invalid_argument when the mode is `automatic` and cannot be detected
  */
  Segmentation_inside(const Volume_image& v, const Segmentation_parameters& p)
  {
    mode_ = p.mode;
    if(mode_ == Segmentation_mode::automatic)
    {
      const Segmentation_mode_detection d = detect_segmentation_mode(v);
      if(d.mode == Segmentation_mode::automatic)
        throw std::invalid_argument((v.source.empty() ? std::string("segmentation") : v.source) + ": " + d.reason);
      mode_ = d.mode;
      detected_ = true;
      reason_ = d.reason;
    }
    field_.size = v.size;
    field_.spacing = v.spacing;
    field_.origin = v.origin;
    field_.direction = v.direction;
    field_.pixel_type = "float32";
    field_.source = v.source;
    field_.values.resize(v.values.size());
    const double L = p.label, T = p.threshold;
    std::transform(v.values.begin(), v.values.end(), field_.values.begin(), [&](float x) -> float {
      switch(mode_)
      {
        case Segmentation_mode::level_set: return x;
        case Segmentation_mode::threshold: return float(T - double(x));
        case Segmentation_mode::label: return double(x) == L ? -0.5f : 0.5f;
        default: return x != 0 ? -0.5f : 0.5f;
      }
    });
    voxel_ = *std::min_element(v.spacing.begin(), v.spacing.end());
  }

  /// f at the world point `p`: negative inside.
  double operator()(const std::array<double, 3>& p) const { return field_.interpolate(p); }

  Segmentation_mode mode() const { return mode_; }
  /// Whether the mode was detected from the data (else given).
  bool detected() const { return detected_; }
  /// Why that mode was detected (empty when given).
  const std::string& reason() const { return reason_; }
  /// The voxel size the search steps and the report's voxel units use: the smallest spacing.
  double voxel_size() const { return voxel_; }
  /// The mapped volume.
  const Volume_image& field() const { return field_; }

private:
  Volume_image field_;
  Segmentation_mode mode_ = Segmentation_mode::automatic;
  bool detected_ = false;
  std::string reason_;
  double voxel_ = 1;
};

} // namespace CGAL_tubes

#endif // CGAL_TUBES_SEGMENTATION_INSIDE_H
