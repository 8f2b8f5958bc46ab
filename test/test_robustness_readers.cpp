// Copyright (c) 2026 CGAL_tubes developers.
// SPDX-License-Identifier: GPL-3.0-or-later
// The fuzz corpus of every reader replayed through the fuzzers' entry points (doc/robustness.md).
// Readers only, so that it builds in about a minute in every build; the sanitizer step of .ci/run
// runs it under AddressSanitizer and UndefinedBehaviorSanitizer, beside test_robustness (the
// pipeline's half, a few minutes to build under the sanitizers).

#include "fuzz/corpus_replay.h"
#include "fuzz/fuzz_readers.h"

#include <catch2/catch.hpp>

TEST_CASE("fuzz corpus: every reader's corpus replays without a broken contract", "[robustness][corpus]")
{
  for(const auto& target : cgal_tubes_fuzz::reader_targets())
  {
    INFO("target " << target.first);
    CHECK(robustness::replay_corpus(target.first, target.second) > 0);
  }
}

