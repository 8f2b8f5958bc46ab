// Copyright (c) 2026 CGAL_tubes developers.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_TUBES_SEGMENTATION_PLACEMENT_H
#define CGAL_TUBES_SEGMENTATION_PLACEMENT_H

// Whether a centerline and a segmentation volume are in the same frame, before any meshing:
// a volume beside the centerline, a centerline in voxel indices, or one written by VMTK in VTK
// image coordinates (origin + spacing * index, the MetaImage TransformMatrix ignored) would
// otherwise give a segmentation force that finds nothing and a "success" that used no image.

#include <CGAL_tubes/Segmentation_parameters.h>
#include <CGAL_tubes/Volume_image.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

namespace CGAL_tubes {

/*! \brief The verdict of `check_segmentation_placement()`. */
struct Segmentation_placement
{
  bool ok = false;
  /// How the volume is placed: `honour` (as stored), `ignore` (its direction ignored) or `negate_xy`.
  Volume_direction_policy frame = Volume_direction_policy::honour;
  double fraction_in_volume = 0; ///< of the centerline's points, those inside the volume as placed
  std::string message;           ///< why not `ok` (names the volume, the axis, the distance)
  std::string note;              ///< what was decided and why, when there is something to say
};

/// The frame's name as the report spells it.
inline const char* placement_name(Volume_direction_policy f)
{
  switch(f)
  {
    case Volume_direction_policy::ignore: return "direction_ignored";
    case Volume_direction_policy::negate_xy: return "xy_negated";
    default: return "as_stored";
  }
}

/// `v` placed in the frame `f` (`ignore`: identity direction; `negate_xy`: world x and y negated,
/// i.e. origin and the direction's first two rows negated); as stored otherwise.
inline Volume_image placed_volume(const Volume_image& v, Volume_direction_policy f)
{
  Volume_image p = v;
  if(f == Volume_direction_policy::ignore) p.direction = Volume_image().direction;
  if(f == Volume_direction_policy::negate_xy)
    for(int r = 0; r < 2; ++r)
    {
      p.origin[r] = -p.origin[r];
      for(int c = 0; c < 3; ++c) p.direction[r][c] = -p.direction[r][c];
    }
  return p;
}

namespace internal {

/// Of `points`, the fraction inside the volume's voxels (index box [-1/2, size - 1/2]), or read
/// as indices themselves (`as_indices`).
inline double fraction_inside(const Volume_image& v, const std::vector<std::array<double, 3>>& points, bool as_indices)
{
  if(points.empty()) return 0;
  std::size_t in = 0;
  for(const auto& p : points)
  {
    const std::array<double, 3> ijk = as_indices ? p : v.index_of_world(p);
    bool inside = true;
    for(int a = 0; a < 3; ++a) inside = inside && ijk[a] >= -0.5 && ijk[a] <= double(v.size[a]) - 0.5;
    in += inside ? 1 : 0;
  }
  return double(in) / double(points.size());
}

/// The world box of the volume's voxels (the corners of the index box, placed).
inline std::array<std::array<double, 3>, 2> volume_world_box(const Volume_image& v)
{
  std::array<std::array<double, 3>, 2> b;
  b[0].fill(std::numeric_limits<double>::infinity());
  b[1].fill(-std::numeric_limits<double>::infinity());
  for(int c = 0; c < 8; ++c)
  {
    std::array<double, 3> ijk;
    for(int a = 0; a < 3; ++a) ijk[a] = ((c >> a) & 1) ? double(v.size[a]) - 0.5 : -0.5;
    const auto w = v.world_of_index(ijk);
    for(int a = 0; a < 3; ++a) { b[0][a] = (std::min)(b[0][a], w[a]); b[1][a] = (std::max)(b[1][a], w[a]); }
  }
  return b;
}

inline std::array<std::array<double, 3>, 2> points_box(const std::vector<std::array<double, 3>>& points)
{
  std::array<std::array<double, 3>, 2> b;
  b[0].fill(std::numeric_limits<double>::infinity());
  b[1].fill(-std::numeric_limits<double>::infinity());
  for(const auto& p : points)
    for(int a = 0; a < 3; ++a) { b[0][a] = (std::min)(b[0][a], p[a]); b[1][a] = (std::max)(b[1][a], p[a]); }
  return b;
}

inline std::string box_text(const std::array<std::array<double, 3>, 2>& b)
{
  std::ostringstream os;
  os << "[" << b[0][0] << ", " << b[1][0] << "] x [" << b[0][1] << ", " << b[1][1] << "] x [" << b[0][2] << ", "
     << b[1][2] << "]";
  return os.str();
}

/// "they are 12.5 mm apart along world axis y": the axis of the largest gap between the boxes.
inline std::string gap_text(const std::array<std::array<double, 3>, 2>& a, const std::array<std::array<double, 3>, 2>& b)
{
  int axis = -1;
  double gap = 0;
  for(int k = 0; k < 3; ++k)
  {
    const double g = (std::max)(b[0][k] - a[1][k], a[0][k] - b[1][k]);
    if(g > gap) { gap = g; axis = k; }
  }
  std::ostringstream os;
  if(axis < 0) os << "their boxes overlap but no centerline point lies in a voxel";
  else os << "they are " << gap << " mm apart along world axis " << "xyz"[axis];
  return os.str();
}

inline std::string frame_text(Volume_direction_policy f)
{
  if(f == Volume_direction_policy::ignore)
    return "without its direction matrix (world = origin + spacing * index, VTK image coordinates)";
  return "with world x and y negated (the other anatomical frame: RAS against LPS; VMTK writes the centerlines of a"
         " MetaImage so)";
}

} // namespace internal

/*!
  \brief Checks that the centerline's `points` (world millimetres) lie in the volume, and decides
  in which frame (`policy`).

  With `Volume_direction_policy::automatic`, the volume is placed as stored unless more of the
  centerline lies in it in another frame: its direction ignored (VTK image coordinates) or world
  x and y negated (RAS against LPS: the VMTK aorta of the shared data, whose centerline is in RAS
  while its MetaImage is in LPS); `note` then says which and why. Not `ok` when no point lies in
  the volume; the message then says by how much and along which world axis the boxes miss each
  other, or that the centerline seems to be in voxel indices (it fits the index box, not the world
  box), or in which other frame it would fit when the policy forbids it.
*/
inline Segmentation_placement check_segmentation_placement(const Volume_image& v,
                                                           const std::vector<std::array<double, 3>>& points,
                                                           Volume_direction_policy policy)
{
  using F = Volume_direction_policy;
  Segmentation_placement r;
  const std::string name = v.source.empty() ? std::string("segmentation") : v.source;
  const F frames[3] = {F::honour, F::ignore, F::negate_xy};
  double fraction[3];
  for(int k = 0; k < 3; ++k) fraction[k] = internal::fraction_inside(placed_volume(v, frames[k]), points, false);
  int chosen = 0;
  if(policy == F::ignore) chosen = 1;
  else if(policy == F::negate_xy) chosen = 2;
  else if(policy == F::automatic)
    for(int k = 1; k < 3; ++k)
      if(fraction[k] > fraction[chosen] + 1e-12) chosen = k;
  r.frame = frames[chosen];
  r.fraction_in_volume = fraction[chosen];
  if(r.fraction_in_volume > 0)
  {
    r.ok = true;
    std::ostringstream os;
    if(chosen > 0 && policy == F::automatic)
      os << name << ": placed " << internal::frame_text(r.frame) << ": the centerline lies in the volume only so ("
         << 100 * fraction[chosen] << "% of its points inside, " << 100 * fraction[0]
         << "% as stored); --volume-direction honour refuses instead";
    if(r.fraction_in_volume < 0.999)
      os << (os.tellp() > 0 ? "; " : "") << name << ": only " << 100 * r.fraction_in_volume
         << "% of the centerline's points lie in the volume; elsewhere stage 2 pulls to the centerline's round cones";
    r.note = os.str();
    return r;
  }
  const auto vb = internal::volume_world_box(placed_volume(v, r.frame)), cb = internal::points_box(points);
  std::ostringstream os;
  os << name << ": the volume does not overlap the centerline: centerline box " << internal::box_text(cb)
     << " mm, volume box " << internal::box_text(vb) << " mm; " << internal::gap_text(cb, vb);
  if(internal::fraction_inside(v, points, true) > 0.9)
    os << ". The centerline fits the volume's index box [0, " << v.size[0] - 1 << "] x [0, " << v.size[1] - 1
       << "] x [0, " << v.size[2] - 1 << "]: it seems to be in voxel indices, not in world millimetres"
          " (convert it with the volume's spacing, origin and direction)";
  else
    for(int k = 1; k < 3; ++k)
      if(fraction[k] > 0)
      {
        os << ". Placed " << internal::frame_text(frames[k]) << ", " << 100 * fraction[k]
           << "% of its points would lie inside: use --volume-direction " << (k == 1 ? "ignore" : "negate-xy");
        break;
      }
  r.message = os.str();
  return r;
}

} // namespace CGAL_tubes

#endif // CGAL_TUBES_SEGMENTATION_PLACEMENT_H
