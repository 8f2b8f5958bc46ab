// Copyright (c) 2026 CGAL_tubes developers.
// SPDX-License-Identifier: GPL-3.0-or-later
// Placeholder main; the subcommands are being written.
#include <iostream>
int main() { std::cerr << "cgal_tubes: under construction\n"; return 1; }
