// Copyright (c) 2026 CGAL_tubes developers.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_TUBES_INTERNAL_SELF_INTERSECTION_KERNEL_H
#define CGAL_TUBES_INTERNAL_SELF_INTERSECTION_KERNEL_H

// Which kernel the guarantees are checked with: the self-intersection test
// (`CGAL::Polygon_mesh_processing::does_self_intersect`) decides orientation and intersection
// predicates on nearly touching triangles, where a floating-point evaluation may answer wrongly.
// The guarantee "no self-intersection" is only as good as those predicates, so they must be exact.

#include <CGAL/Algebraic_structure_traits.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Kernel_23/internal/Has_boolean_tags.h>
#include <CGAL/number_utils.h>
#include <CGAL/tags.h>

#include <type_traits>

namespace CGAL_tubes {
namespace internal {

/*!
  \brief A kernel with exact predicates for the self-intersection checks of points of `Kernel`.

  `Kernel` itself when its predicates are exact: filtered (Epick, Epeck, any `Filtered_kernel`) or
  evaluated on an exact number type. Otherwise (e.g. `Simple_cartesian<double>`, whose predicates
  round) `Epick`, deliberately: its constructions are those of `double`, so the points convert
  without loss from a floating-point kernel, and its filtered predicates are exact, so the check
  cannot miss an intersection that rounding hides. With `Kernel = Epick` the type is `Epick` itself
  and nothing is converted differently.
*/
template <typename Kernel>
struct Self_intersection_kernel
{
  static constexpr bool has_exact_predicates =
    CGAL::internal::Has_filtered_predicates<Kernel>::value ||
    std::is_same<typename CGAL::Algebraic_structure_traits<typename Kernel::FT>::Is_exact, CGAL::Tag_true>::value;
  using type = std::conditional_t<has_exact_predicates, Kernel, CGAL::Exact_predicates_inexact_constructions_kernel>;
};

/// The point of the self-intersection kernel of `Kernel` for a point `p` of any kernel, through `double`.
template <typename CheckKernel, typename Point_3>
typename CheckKernel::Point_3 to_self_intersection_point(const Point_3& p)
{
  using FT = typename CheckKernel::FT;
  return typename CheckKernel::Point_3(FT(CGAL::to_double(p.x())), FT(CGAL::to_double(p.y())),
                                       FT(CGAL::to_double(p.z())));
}

} // namespace internal
} // namespace CGAL_tubes

#endif // CGAL_TUBES_INTERNAL_SELF_INTERSECTION_KERNEL_H
