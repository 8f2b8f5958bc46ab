// Copyright (c) 2026 CGAL_tubes developers.
// SPDX-License-Identifier: GPL-3.0-or-later
// Writes a fixture tree as Neurolucida ASC and as SWC, the same samples in the same order, so that
// the two readers can be compared sample for sample (and mesh for mesh). Numbers are written with
// 17 significant digits: they read back to the same doubles, and d = 2r halves back exactly.
#ifndef CGAL_TUBES_TEST_MORPHOLOGY_WRITERS_H
#define CGAL_TUBES_TEST_MORPHOLOGY_WRITERS_H

#include "fixtures.h"

#include <CGAL/number_utils.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

namespace morphology_writers {

/// A soma contour: `points` points on a circle of `radius` around `centre`, in a plane z = const.
struct Soma_contour
{
  std::size_t points = 0;  // 0: no soma
  double centre[3] = {0, 0, 0};
  double radius = 1;
};

inline std::string number(double v)
{
  char b[40];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}

template <typename K>
struct Tree_writer
{
  const fixtures::Fixture<K>& f;
  Soma_contour soma;
  std::vector<std::vector<std::size_t>> children;
  std::vector<std::size_t> order;  // the fixture's vertices in depth-first (ASC) order

  Tree_writer(const fixtures::Fixture<K>& fixture, const Soma_contour& s) : f(fixture), soma(s)
  {
    children.resize(f.parents.size());
    for(std::size_t v = 0; v < f.parents.size(); ++v)
      if(f.parents[v] != fixtures::Fixture<K>::none) children[f.parents[v]].push_back(v);
  }

  std::array<double, 4> contour_point(std::size_t k) const
  {
    const double a = 2 * 3.14159265358979323846 * double(k) / double(soma.points);
    return {soma.centre[0] + soma.radius * std::cos(a), soma.centre[1] + soma.radius * std::sin(a), soma.centre[2], 0.5};
  }

  std::string point(std::size_t v, const std::string& indent) const
  {
    const auto& p = f.graph[v].point;
    return indent + "(" + number(CGAL::to_double(p.x())) + " " + number(CGAL::to_double(p.y())) + " " +
           number(CGAL::to_double(p.z())) + " " + number(2 * CGAL::to_double(f.graph[v].radius)) + ")\n";
  }

  /// One section from `v`: its chain of points, then `( child | child ... )` at a furcation.
  void section(std::size_t v, const std::string& indent, std::string& out)
  {
    for(;;)
    {
      out += point(v, indent);
      order.push_back(v);
      if(children[v].size() != 1) break;
      v = children[v].front();
    }
    if(children[v].empty()) { out += indent + "Normal\n"; return; }
    out += indent + "(\n";
    for(std::size_t c = 0; c < children[v].size(); ++c)
    {
      if(c > 0) out += indent + "|\n";
      section(children[v][c], indent + "  ", out);
    }
    out += indent + ")\n";
  }

  std::string asc()
  {
    order.clear();
    std::string out = "; written by the tests of CGAL_tubes\n(ImageCoords Filename \"none\" Merge 65535 65535 65535 0)\n";
    if(soma.points > 0)
    {
      out += "(\"CellBody\"\n (Color Red)\n (CellBody)\n";
      for(std::size_t k = 0; k < soma.points; ++k)
      {
        const auto p = contour_point(k);
        out += " (" + number(p[0]) + " " + number(p[1]) + " " + number(p[2]) + " " + number(p[3]) + ")\n";
      }
      out += ")\n";
    }
    out += "( (Color Yellow)\n  (Dendrite)\n";
    section(0, "  ", out);
    out += ")  ; end of the tree\n";
    return out;
  }

  /// The SWC of the same samples: the contour first (type 1, chained), then `order` (type 3).
  std::string swc()
  {
    if(order.empty()) asc();
    std::string out = "# written by the tests of CGAL_tubes\n";
    for(std::size_t k = 0; k < soma.points; ++k)
    {
      const auto p = contour_point(k);
      out += std::to_string(k + 1) + " 1 " + number(p[0]) + " " + number(p[1]) + " " + number(p[2]) + " " +
             number(0.5 * p[3]) + " " + (k == 0 ? std::string("-1") : std::to_string(k)) + "\n";
    }
    std::vector<long long> id(f.parents.size(), -1);
    for(std::size_t j = 0; j < order.size(); ++j) id[order[j]] = (long long)(soma.points + j + 1);
    for(std::size_t v : order)
    {
      const auto& p = f.graph[v].point;
      const long long parent = f.parents[v] != fixtures::Fixture<K>::none ? id[f.parents[v]]
                               : soma.points > 0                           ? 1
                                                                           : -1;
      out += std::to_string(id[v]) + " 3 " + number(CGAL::to_double(p.x())) + " " + number(CGAL::to_double(p.y())) + " " +
             number(CGAL::to_double(p.z())) + " " + number(CGAL::to_double(f.graph[v].radius)) + " " +
             std::to_string(parent) + "\n";
    }
    return out;
  }
};

/// The soma the comparison tests give odd seeds: a 12-point contour under the trunk's base.
inline Soma_contour soma_for_seed(unsigned seed)
{
  Soma_contour s;
  if(seed % 2 == 1)
  {
    s.points = 12;
    s.centre[2] = -3.0;
    s.radius = 1.6;
  }
  return s;
}

} // namespace morphology_writers

#endif // CGAL_TUBES_TEST_MORPHOLOGY_WRITERS_H
