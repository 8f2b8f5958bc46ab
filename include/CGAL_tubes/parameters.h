// Copyright (c) 2026 CGAL_tubes developers.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_TUBES_PARAMETERS_H
#define CGAL_TUBES_PARAMETERS_H

// Named parameters, the CGAL way. CGAL 5.5's chainable list is closed: the members of
// `CGAL::Named_function_parameters` are generated from CGAL's own list, so
// `CGAL::parameters::number_of_iterations(5).alpha(0.1)` cannot exist. But the tag of a
// `CGAL::Named_function_parameters<T, Tag, Base>` may be any type, and `get_parameter()` /
// `choose_parameter()` look tags up along the `Base` chain whatever they are. So our class derives
// from CGAL's, adds the members of our own list (internal/parameters_interface.h) and regenerates
// CGAL's members so that each returns our class again: a chain may mix both lists in any order,
// and every function of CGAL accepts it as its own named parameters.

#include <CGAL/Named_function_parameters.h>

#include <type_traits>
#include <utility>

namespace CGAL_tubes {
namespace internal_np {

// The tags of our own parameters (CGAL's are in `CGAL::internal_np`).
#define CGAL_TUBES_add_named_parameter(X, Y, Z) enum X { Y };
#include <CGAL_tubes/internal/parameters_interface.h>
#undef CGAL_TUBES_add_named_parameter

} // namespace internal_np

/*!
  \brief A chain of named parameters: CGAL's (`vertex_point_map`, `geom_traits`,
  `number_of_iterations`, `visitor`, `face_patch_map`, `random_seed`, ...) and CGAL_tubes' own
  (`vertex_radius_map`, `roots`, `meshing_parameters`, `alpha`, ...), chainable in any order.

  It is a `CGAL::Named_function_parameters`, so CGAL's functions accept it, and
  `CGAL::parameters::get_parameter()` finds every parameter of the chain.
*/
template <typename T, typename Tag, typename Base = CGAL::internal_np::No_property>
struct Named_function_parameters : CGAL::Named_function_parameters<T, Tag, Base>
{
  using CGAL_parameters = CGAL::Named_function_parameters<T, Tag, Base>;
  using self = Named_function_parameters<T, Tag, Base>;

  Named_function_parameters() : CGAL_parameters() {}
  Named_function_parameters(const T& v) : CGAL_parameters(v) {}
  Named_function_parameters(const T& v, const Base& b) : CGAL_parameters(v, b) {}

#define CGAL_TUBES_NP_MEMBER(TAG, NAME)                                       \
  template <typename V>                                                       \
  Named_function_parameters<V, TAG, self> NAME(const V& v) const              \
  {                                                                           \
    return Named_function_parameters<V, TAG, self>(v, *this);                 \
  }
#define CGAL_add_named_parameter(X, Y, Z) CGAL_TUBES_NP_MEMBER(CGAL::internal_np::X, Z)
#include <CGAL/STL_Extension/internal/parameters_interface.h>
#undef CGAL_add_named_parameter
#define CGAL_TUBES_add_named_parameter(X, Y, Z) CGAL_TUBES_NP_MEMBER(CGAL_tubes::internal_np::X, Z)
#include <CGAL_tubes/internal/parameters_interface.h>
#undef CGAL_TUBES_add_named_parameter
#undef CGAL_TUBES_NP_MEMBER
};

namespace parameters {

/*! \brief The empty chain: every parameter at its default. */
using Default_named_parameters = Named_function_parameters<bool, CGAL::internal_np::all_default_t>;

/*! \brief Returns the empty chain (every parameter at its default); chainable like any other. */
inline Default_named_parameters default_values() { return Default_named_parameters(); }

// `CGAL_tubes::parameters::X(v)` starts a chain with any parameter, CGAL's or ours.
#define CGAL_TUBES_NP_FUNCTION(TAG, NAME)                                     \
  template <typename V>                                                       \
  Named_function_parameters<V, TAG> NAME(const V& v)                          \
  {                                                                           \
    return Named_function_parameters<V, TAG>(v);                              \
  }
#define CGAL_add_named_parameter(X, Y, Z) CGAL_TUBES_NP_FUNCTION(CGAL::internal_np::X, Z)
#include <CGAL/STL_Extension/internal/parameters_interface.h>
#undef CGAL_add_named_parameter
#define CGAL_TUBES_add_named_parameter(X, Y, Z) CGAL_TUBES_NP_FUNCTION(CGAL_tubes::internal_np::X, Z)
#include <CGAL_tubes/internal/parameters_interface.h>
#undef CGAL_TUBES_add_named_parameter
#undef CGAL_TUBES_NP_FUNCTION

// Reading a chain: CGAL's own functions (they work on any tag).
using CGAL::parameters::choose_parameter;
using CGAL::parameters::get_parameter;
using CGAL::parameters::get_parameter_reference;
using CGAL::parameters::is_default_parameter;

} // namespace parameters

namespace internal {

/// Whether `T` is a chain of named parameters (CGAL's or ours): what tells the named-parameter
/// form of a function from its older positional forms.
template <typename T>
struct is_named_function_parameters
{
  template <typename A, typename B, typename C>
  static std::true_type test(const CGAL::Named_function_parameters<A, B, C>*);
  static std::false_type test(...);
  static constexpr bool value = decltype(test(std::declval<const T*>()))::value;
};

template <typename T>
using enable_if_named_parameters = std::enable_if_t<is_named_function_parameters<T>::value>;
template <typename T>
using enable_if_not_named_parameters = std::enable_if_t<!is_named_function_parameters<T>::value>;

/// `value` overridden by the named parameter `tag` when `np` has it.
template <typename NP, typename Tag, typename T>
void override_with(const NP& np, Tag tag, T& value)
{
  value = static_cast<T>(parameters::choose_parameter(parameters::get_parameter(np, tag), value));
}

/// The struct given as the named parameter `tag` (a stage's seed), else `Struct()`.
template <typename Struct, typename NP, typename Tag>
Struct seed_parameters(const NP& np, Tag tag)
{
  return parameters::choose_parameter(parameters::get_parameter(np, tag), Struct());
}

} // namespace internal
} // namespace CGAL_tubes

#endif // CGAL_TUBES_PARAMETERS_H
