// Copyright (c) 2026 CGAL_tubes developers.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_TUBES_TEST_FUZZ_FUZZ_CONTRACT_H
#define CGAL_TUBES_TEST_FUZZ_FUZZ_CONTRACT_H

// How a fuzz entry point reports a broken contract: a message, then abort(), which libFuzzer
// records as a crash (saving the input) and which fails the corpus replay test.

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

namespace cgal_tubes_fuzz {

/// A fuzz entry point: what LLVMFuzzerTestOneInput calls.
using Entry = int (*)(const std::uint8_t*, std::size_t);

/// The corpus file being replayed (empty under libFuzzer, which names its inputs itself).
inline std::string& current_input()
{
  static std::string name;
  return name;
}

/// Reports a broken contract and aborts (libFuzzer saves the input as a crash reproducer).
[[noreturn]] inline void fuzz_failure(const std::string& what)
{
  std::fprintf(stderr, "cgal_tubes fuzz: contract broken%s%s: %s\n", current_input().empty() ? "" : " by ",
               current_input().c_str(), what.c_str());
  std::fflush(stderr);
  std::abort();
}

} // namespace cgal_tubes_fuzz

#endif // CGAL_TUBES_TEST_FUZZ_FUZZ_CONTRACT_H
