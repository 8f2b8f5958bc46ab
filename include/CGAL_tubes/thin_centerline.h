// Copyright (c) 2026 CGAL_tubes developers.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_TUBES_THIN_CENTERLINE_H
#define CGAL_TUBES_THIN_CENTERLINE_H

// Stage 0 of the method: preprocessing by thinning (paper 3.1, Fig. 1; DESIGN.md section 3).
// Cross-sections that would make the initial mesh overlap are removed, child branches swallowed by
// a branching node's influence sphere are restructured away, and the rest is reported. The work is
// done by internal/thinning.h; the options and the report are in Thinning_parameters.h.

#include <CGAL_tubes/Centerline_topology.h>
#include <CGAL_tubes/Thinning_parameters.h>
#include <CGAL_tubes/internal/thinning.h>
#include <CGAL_tubes/parameters.h>

#include <cstddef>

namespace CGAL_tubes {

/*!
  \brief Tells whether a node owns an influence sphere: every node of degree >= 3 (a furcation,
  counting cycle links, a self-loop twice) and a root with at least two links (a soma-like root).
*/
template <typename K>
bool has_influence_sphere(const Centerline_topology<K>& topo, std::size_t node)
{
  return internal::owns_influence_sphere(topo, node);
}

/*!
  \brief Thins a centerline in place before meshing (paper 3.1, Fig. 1; DESIGN.md section 3).

  1. Restructuring (when `p.restructure`): at every node owning an influence sphere
     (`has_influence_sphere()`, radius `p.influence_factor` x node radius), a child branch whose end
     cross-section meets the sphere is inside it: a leaf branch disappears; otherwise the child node
     is merged into the parent node and its children are re-attached to it. A root leaf inside its
     child's sphere disappears likewise (the branching node becomes the root); a node left with one
     parent and one child becomes an intermediate sample. At any node, a leaf branch without
     intermediate samples whose end ball lies inside a sibling leaf's end ball is dropped (its
     tube lies inside the sibling's: the union is unchanged). Repeated until stable; links that close a
     cycle are never restructured across. Trees are then rebuilt with `orient_from_roots()` from the
     existing roots.
  2. Every link: intermediate samples whose disk meets the sphere of either end node are removed;
     then a greedy walk from the source keeps a sample only if its disk meets neither the last kept
     disk (the source node's at first) nor the target node's disk.

  Guarantee afterwards (with zero margin): every kept intermediate disk meets neither its
  neighbouring kept disks along the link (end nodes included) nor the influence sphere of either end
  node of its link; the first cross-section of every child link of a sphere-owning node lies outside
  that sphere, unless the child node carries a cycle link (not restructured).

  \pre `topo` comes from `make_centerline_topology()` (normals set, trees oriented)
  \param topo the centerline, thinned in place
  \param np optional named parameters (`CGAL_tubes::parameters::`), with `p` the resulting
         `Thinning_parameters`:
    - `thinning_parameters(Thinning_parameters)`: every option at once (default:
      `Thinning_parameters()`, whose members state and explain each default; the pipeline uses
      the same);
    - `influence_factor` (double): overrides `p.influence_factor` (default: the seed's, 1).
  \return what was removed, in samples
*/
template <typename K, typename NamedParameters = parameters::Default_named_parameters,
          typename = internal::enable_if_named_parameters<NamedParameters>>
Thinning_report thin_centerline(Centerline_topology<K>& topo, const NamedParameters& np = parameters::default_values())
{
  Thinning_parameters p = internal::seed_parameters<Thinning_parameters>(np, internal_np::thinning_parameters);
  internal::override_with(np, internal_np::influence_factor, p.influence_factor);
  Thinning_report report;
  internal::Centerline_thinner<K>(topo, p, report).run();
  return report;
}

/*!
  \brief \deprecated The form before named parameters:
  `thin_centerline(topo, parameters::thinning_parameters(p))`.
*/
template <typename K>
Thinning_report thin_centerline(Centerline_topology<K>& topo, const Thinning_parameters& p)
{
  return thin_centerline(topo, parameters::thinning_parameters(p));
}

} // namespace CGAL_tubes

#endif // CGAL_TUBES_THIN_CENTERLINE_H
