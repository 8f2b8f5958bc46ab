// Copyright (c) 2026 CGAL_tubes developers.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_TUBES_INTERNAL_MEMORY_USAGE_H
#define CGAL_TUBES_INTERNAL_MEMORY_USAGE_H

// The process's resident memory, for the report: what a run over thousands of inputs, or one
// huge input, needs to know to size its machine. POSIX only; elsewhere both stay NaN.

#include <cstdio>
#include <limits>

#if defined(__unix__) || defined(__APPLE__)
#include <sys/resource.h>
#include <unistd.h>
#endif

namespace CGAL_tubes {
namespace internal {

struct Memory_usage
{
  /// Peak resident set of the process so far (getrusage's ru_maxrss), in MB (10^6 bytes).
  double peak_resident_mb = std::numeric_limits<double>::quiet_NaN();
  /// Resident set now (Linux: /proc/self/statm), in MB; NaN where it cannot be read cheaply.
  double current_resident_mb = std::numeric_limits<double>::quiet_NaN();
};

inline Memory_usage current_memory_usage()
{
  Memory_usage m;
#if defined(__unix__) || defined(__APPLE__)
  rusage u{};
  if(getrusage(RUSAGE_SELF, &u) == 0)
  {
#if defined(__APPLE__)
    m.peak_resident_mb = double(u.ru_maxrss) / 1e6;  // bytes on macOS
#else
    m.peak_resident_mb = double(u.ru_maxrss) * 1024 / 1e6;  // kilobytes on Linux and the BSDs
#endif
  }
  if(std::FILE* f = std::fopen("/proc/self/statm", "r"))
  {
    long pages = 0, resident = 0;
    if(std::fscanf(f, "%ld %ld", &pages, &resident) == 2)
      m.current_resident_mb = double(resident) * double(sysconf(_SC_PAGESIZE)) / 1e6;
    std::fclose(f);
  }
  // ru_maxrss is sampled by the kernel; the peak is at least what is resident now.
  if(m.current_resident_mb > m.peak_resident_mb) m.peak_resident_mb = m.current_resident_mb;
#endif
  return m;
}

} // namespace internal
} // namespace CGAL_tubes

#endif // CGAL_TUBES_INTERNAL_MEMORY_USAGE_H
