// Copyright (c) 2026 CGAL_tubes developers.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_TUBES_INTERNAL_PARALLEL_FOR_H
#define CGAL_TUBES_INTERNAL_PARALLEL_FOR_H

// The parallel loop of the package: fn(i) for i in [0, n), with TBB when the build has it
// (CGAL_TUBES_HAS_TBB) and `parallel` is set. Callers write only to slot i, so results do not
// depend on the schedule. And two tasks at once (`invoke_both()`).

#ifdef CGAL_TUBES_HAS_TBB
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_invoke.h>
#endif

#include <cstddef>

namespace CGAL_tubes {
namespace internal {

template <typename Fn>
void for_each_index(std::size_t n, bool parallel, const Fn& fn)
{
#ifdef CGAL_TUBES_HAS_TBB
  if(parallel)
  {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 256),
                      [&](const tbb::blocked_range<std::size_t>& r) {
                        for(std::size_t i = r.begin(); i != r.end(); ++i) fn(i);
                      });
    return;
  }
#else
  (void)parallel;
#endif
  for(std::size_t i = 0; i < n; ++i) fn(i);
}

/// a() and b(), at the same time with TBB when the build has it and `parallel` is set; each writes
/// only to what it owns, so results do not depend on the schedule.
template <typename A, typename B>
void invoke_both(bool parallel, const A& a, const B& b)
{
#ifdef CGAL_TUBES_HAS_TBB
  if(parallel)
  {
    tbb::parallel_invoke(a, b);
    return;
  }
#else
  (void)parallel;
#endif
  a();
  b();
}

} // namespace internal
} // namespace CGAL_tubes

#endif // CGAL_TUBES_INTERNAL_PARALLEL_FOR_H
