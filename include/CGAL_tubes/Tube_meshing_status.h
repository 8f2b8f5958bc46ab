// Copyright (c) 2026 CGAL_tubes developers.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_TUBES_TUBE_MESHING_STATUS_H
#define CGAL_TUBES_TUBE_MESHING_STATUS_H

namespace CGAL_tubes {

/*! \brief How the pipeline ended. */
enum class Tube_meshing_status
{
  SUCCESS = 0,          ///< the mesh passed every validation check
  INVALID_INPUT,        ///< the input cannot be meshed as given (not produced by the pipeline today)
  CONSTRUCTION_FAILED,  ///< stage 1 could not build a closed mesh (internal error, reported)
  CROSSING_BRANCHES,    ///< branches of the input overlap in space: no intersection-free genus-0 surface exists
  VALIDATION_FAILED,    ///< a validation check failed (see the report)
  OUTPUT_LIMIT_EXCEEDED, ///< the mesh would exceed `max_simplex_vertices` or `max_triangles` (nothing is output)
  MISSES_INPUT          ///< the mesh is valid but leaves out part of the input (`Tube_representation_check`)
};

/*! \brief Returns the name of a status as the report's JSON spells it ("success", ...). */
inline const char* to_string(Tube_meshing_status s)
{
  switch(s)
  {
    case Tube_meshing_status::SUCCESS: return "success";
    case Tube_meshing_status::INVALID_INPUT: return "invalid_input";
    case Tube_meshing_status::CONSTRUCTION_FAILED: return "construction_failed";
    case Tube_meshing_status::CROSSING_BRANCHES: return "crossing_branches";
    case Tube_meshing_status::VALIDATION_FAILED: return "validation_failed";
    case Tube_meshing_status::OUTPUT_LIMIT_EXCEEDED: return "output_limit_exceeded";
    case Tube_meshing_status::MISSES_INPUT: return "misses_input";
  }
  return "unknown";
}

} // namespace CGAL_tubes

#endif // CGAL_TUBES_TUBE_MESHING_STATUS_H
