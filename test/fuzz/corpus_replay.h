// Copyright (c) 2026 CGAL_tubes developers.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_TUBES_TEST_FUZZ_CORPUS_REPLAY_H
#define CGAL_TUBES_TEST_FUZZ_CORPUS_REPLAY_H

// Replays a fuzz corpus through a fuzzer's entry point with an ordinary build (doc/robustness.md):
// what test_robustness_readers (the readers) and robustness_cases.h (the pipeline) run. Needs
// CGAL_TUBES_SOURCE_DIR.

#include "fuzz_contract.h"

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

namespace robustness {

/// Calls `entry` on every file of test/fuzz/corpus/<target>; returns how many.
inline std::size_t replay_corpus(const std::string& target, cgal_tubes_fuzz::Entry entry,
                                 const std::string& kind = "corpus")
{
  const std::filesystem::path folder = std::filesystem::path(CGAL_TUBES_SOURCE_DIR) / "test/fuzz" / kind / target;
  std::vector<std::filesystem::path> files;
  if(!std::filesystem::is_directory(folder)) return 0;
  for(const auto& f : std::filesystem::directory_iterator(folder))
    if(f.is_regular_file()) files.push_back(f.path());
  std::sort(files.begin(), files.end()); // a fixed order, so a failure replays the same way
  for(const auto& f : files)
  {
    std::ifstream in(f, std::ios::binary);
    const std::string bytes{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
    // A broken contract aborts (as under libFuzzer), naming this file.
    cgal_tubes_fuzz::current_input() = f.string();
    entry(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
  }
  return files.size();
}

} // namespace robustness

#endif // CGAL_TUBES_TEST_FUZZ_CORPUS_REPLAY_H
