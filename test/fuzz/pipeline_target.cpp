// Copyright (c) 2026 CGAL_tubes developers.
// SPDX-License-Identifier: GPL-3.0-or-later
// The libFuzzer target for the pipeline (stage 1 and the validation on a decoded graph).

#include "fuzz_pipeline.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
  return cgal_tubes_fuzz::pipeline(data, size);
}
