// Copyright (c) 2026 CGAL_tubes developers.
// SPDX-License-Identifier: GPL-3.0-or-later
// A libFuzzer target for one reader: CGAL_TUBES_FUZZ_READER names its entry in fuzz_readers.h.

#include "fuzz_readers.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
  return cgal_tubes_fuzz::CGAL_TUBES_FUZZ_READER(data, size);
}
