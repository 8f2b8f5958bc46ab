// Copyright (c) 2026 CGAL_tubes developers.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_TUBES_INTERNAL_ROBUST_KERNEL_H
#define CGAL_TUBES_INTERNAL_ROBUST_KERNEL_H

// The kernels the package chooses for itself, by type, in one place. The user's kernel is used
// wherever it can serve; Epick is taken where it cannot, and each choice says why. With the
// user's kernel = Epick (the package's usual kernel) every choice is Epick itself.
//
// - `Computing_kernel`: what the stages compute with (the pipeline converts the input once).
// - `Self_intersection_kernel`: what the guarantees ("no self-intersection") are checked with.
// - `Robust_kernel`: the few combinatorial steps on double input that need exact predicates (the
//   convex hull of a junction's directions, whose cap rings are coplanar by construction).

#include <CGAL/Algebraic_structure_traits.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Kernel_23/internal/Has_boolean_tags.h>
#include <CGAL/Kernel_traits.h>
#include <CGAL/number_utils.h>
#include <CGAL/tags.h>

#include <boost/property_map/property_map.hpp>

#include <type_traits>

namespace CGAL_tubes {
namespace internal {

/// Whether the predicates of `K` are exact: filtered (Epick, Epeck, any `Filtered_kernel`) or
/// evaluated on an exact number type.
template <typename K>
struct has_exact_predicates
  : std::bool_constant<CGAL::internal::Has_filtered_predicates<K>::value ||
                       bool(CGAL::Algebraic_structure_traits<typename K::FT>::Is_exact::value)>
{};

/*
  The kernel the stages compute with: the user's when its FT is a floating-point type (Epick,
  Simple_cartesian<double>), else Epick. A kernel with exact numbers (Epeck) would make every
  iteration of the deformable model (paper 3.3) build lazy-exact expression trees over hundreds
  of iterations and thousands of vertices: prohibitively slow, and nothing of the method needs
  exact constructions (its guarantees are checked by predicates).
*/
template <typename K>
struct Computing_kernel
{
  using type = std::conditional_t<std::is_floating_point<typename K::FT>::value, K,
                                  CGAL::Exact_predicates_inexact_constructions_kernel>;
};

/*
  The kernel of the self-intersection checks of points of `K`: `K` itself when its predicates are
  exact, else (e.g. `Simple_cartesian<double>`, whose predicates round) Epick, deliberately: its
  constructions are those of `double`, so the points convert without loss from a floating-point
  kernel, and its filtered predicates are exact, so a check cannot miss an intersection that
  rounding hides. `does_self_intersect` decides near-degenerate configurations (two triangles
  sharing a vertex, a vertex on a crease) and is only as trustworthy as its predicates.
*/
template <typename K>
struct Self_intersection_kernel
{
  using type = std::conditional_t<has_exact_predicates<K>::value, K, CGAL::Exact_predicates_inexact_constructions_kernel>;
};

/// The self-intersection kernel for the points of a vertex point map.
template <typename VPM>
using Self_intersection_kernel_of_map = typename Self_intersection_kernel<
  typename CGAL::Kernel_traits<typename boost::property_traits<VPM>::value_type>::Kernel>::type;

/// A point of any kernel as a point of the check kernel, through `double` (see above: the
/// conversion is exact from a floating-point kernel).
template <typename CheckKernel, typename Point_3>
typename CheckKernel::Point_3 to_self_intersection_point(const Point_3& p)
{
  using FT = typename CheckKernel::FT;
  return typename CheckKernel::Point_3(FT(CGAL::to_double(p.x())), FT(CGAL::to_double(p.y())),
                                       FT(CGAL::to_double(p.z())));
}

/*
  The kernel of the combinatorial steps on double input: `Kernel` when it has exact (filtered)
  predicates over a double FT, else Epick (Simple_cartesian<double>: inexact predicates; Epeck:
  exact, but lazy constructions the step does not need). The answers of exact predicates do not
  depend on which exact kernel gives them, so the choice changes speed, never results.
*/
template <typename Kernel>
struct Robust_kernel_selector
{
  static constexpr bool usable = CGAL::internal::Has_filtered_predicates<Kernel>::value &&
                                 std::is_same<typename Kernel::FT, double>::value;
  using type = std::conditional_t<usable, Kernel, CGAL::Exact_predicates_inexact_constructions_kernel>;
};

/// `Kernel` when it has exact predicates over double coordinates, else Epick.
template <typename Kernel>
using Robust_kernel = typename Robust_kernel_selector<Kernel>::type;

} // namespace internal
} // namespace CGAL_tubes

#endif // CGAL_TUBES_INTERNAL_ROBUST_KERNEL_H
