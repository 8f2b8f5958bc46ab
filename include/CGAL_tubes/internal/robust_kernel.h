// Copyright (c) 2026 CGAL_tubes developers.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_TUBES_INTERNAL_ROBUST_KERNEL_H
#define CGAL_TUBES_INTERNAL_ROBUST_KERNEL_H

// The kernel for the few combinatorial steps that need exact predicates on double input (the
// convex hull of a junction's directions, whose cap rings are coplanar by construction). The
// user's kernel is used when it already has exact (filtered) predicates over a double FT (Epick
// and kernels like it); otherwise (Simple_cartesian<double>: inexact predicates; Epeck: exact,
// but lazy constructions the step does not need) Epick is used. The answers of exact predicates
// do not depend on which exact kernel gives them, so the choice changes speed, never results.

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Kernel_23/internal/Has_boolean_tags.h>

#include <type_traits>

namespace CGAL_tubes {
namespace internal {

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
