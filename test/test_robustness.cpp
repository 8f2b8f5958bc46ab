// Copyright (c) 2026 CGAL_tubes developers.
// SPDX-License-Identifier: GPL-3.0-or-later
// The robustness cases alone: the corpus replay and the property tests, for the sanitizer build
// (.ci/run; doc/robustness.md). The normal build runs the same cases in test_pipeline.

#include "robustness_cases.h"
