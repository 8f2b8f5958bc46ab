// Copyright (c) 2026 CGAL_tubes developers.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_TUBES_IO_READ_SWC_H
#define CGAL_TUBES_IO_READ_SWC_H

#include <CGAL_tubes/Centerline_graph.h>
#include <CGAL_tubes/IO/Read_error.h>
#include <CGAL_tubes/IO/Read_options.h>
#include <CGAL_tubes/IO/internal/centerline_repairs.h>
#include <CGAL_tubes/IO/internal/text_tokens.h>

#include <CGAL/number_utils.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <fstream>
#include <istream>
#include <limits>
#include <numeric>
#include <sstream>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

namespace CGAL_tubes {
namespace IO {
namespace internal {

struct SWC_record
{
  long long id, type, parent;
  double x, y, z, r;
  long line;
};

inline std::size_t swc_find(std::vector<std::size_t>& rep, std::size_t v)
{
  while(rep[v] != v) { rep[v] = rep[rep[v]]; v = rep[v]; }
  return v;
}

/// Throws when the parent relation has a cycle (SWC files describe forests). Iterative walk with
/// per-start stamps: O(n) and no recursion, so 100k-sample chains are fine.
inline void swc_check_acyclic(const std::vector<SWC_record>& s, const std::vector<std::size_t>& parent,
                              const std::string& file)
{
  const std::size_t none = std::numeric_limits<std::size_t>::max();
  std::vector<std::size_t> stamp(s.size(), none);
  std::vector<char> done(s.size(), 0);
  std::vector<std::size_t> path;
  for(std::size_t start = 0; start < s.size(); ++start)
  {
    if(done[start]) continue;
    path.clear();
    std::size_t v = start;
    while(v != none && !done[v] && stamp[v] != start)
    {
      stamp[v] = start;
      path.push_back(v);
      v = parent[v];
    }
    if(v != none && !done[v] && stamp[v] == start)
    {
      // v is on the cycle: list it from v around.
      std::vector<std::size_t> cycle{v};
      for(std::size_t w = parent[v]; w != v; w = parent[w]) cycle.push_back(w);
      long first_line = s[cycle.front()].line;
      for(std::size_t w : cycle) first_line = std::min(first_line, s[w].line);
      std::ostringstream os;
      os << "the parent relation has a cycle (SWC describes trees): samples ";
      const std::size_t shown = std::min<std::size_t>(cycle.size(), 12);
      for(std::size_t k = 0; k < shown; ++k) os << s[cycle[k]].id << " -> ";
      if(shown < cycle.size()) os << "... (" << cycle.size() << " samples) -> ";
      os << s[cycle.front()].id;
      throw Read_error(file, first_line, os.str());
    }
    for(std::size_t w : path) done[w] = 1;
  }
}

/// Whether a three-sample soma is NeuroMorpho's three-point soma: a centre `top` with two
/// children at +-r (along y in the standard, any direction accepted), 5% tolerance for the
/// rounding of the writers.
inline bool swc_is_three_point_soma(const std::vector<SWC_record>& s, const std::vector<std::size_t>& members,
                                    std::size_t top, const std::vector<std::size_t>& parent)
{
  const SWC_record& c = s[top];
  if(members.size() != 3 || !(c.r > 0)) return false;
  std::vector<std::size_t> kids;
  for(std::size_t m : members)
    if(m != top && parent[m] == top) kids.push_back(m);
  if(kids.size() != 2) return false;
  const SWC_record& a = s[kids[0]];
  const SWC_record& b = s[kids[1]];
  auto dist = [&](const SWC_record& p) {
    return std::sqrt((p.x - c.x) * (p.x - c.x) + (p.y - c.y) * (p.y - c.y) + (p.z - c.z) * (p.z - c.z));
  };
  const double mx = 0.5 * (a.x + b.x) - c.x, my = 0.5 * (a.y + b.y) - c.y, mz = 0.5 * (a.z + b.z) - c.z;
  const double tol = 0.05 * c.r;
  return std::abs(dist(a) - c.r) <= tol && std::abs(dist(b) - c.r) <= tol && std::sqrt(mx * mx + my * my + mz * mz) <= tol;
}

/// The sphere of a soma group of any other shape: see read_SWC() for the contour/stack rule.
template <typename K>
void swc_group_soma_sphere(const std::vector<SWC_record>& s, const std::vector<std::size_t>& members,
                           Centerline_sample<K>& out)
{
  double cx = 0, cy = 0, cz = 0, max_r = 0;
  for(std::size_t m : members) { cx += s[m].x; cy += s[m].y; cz += s[m].z; max_r = std::max(max_r, s[m].r); }
  const double n = double(members.size());
  cx /= n; cy /= n; cz /= n;
  auto d2 = [&](std::size_t i, double x, double y, double z) {
    return (s[i].x - x) * (s[i].x - x) + (s[i].y - y) * (s[i].y - y) + (s[i].z - z) * (s[i].z - z);
  };
  double mean_d = 0;
  for(std::size_t m : members) mean_d += std::sqrt(d2(m, cx, cy, cz));
  mean_d /= n;
  // Contour or stack? A stack of cylinders lies along an axis; a contour spreads in a plane.
  // Axis: a = the sample farthest from the centroid, b = the sample farthest from a.
  std::size_t a = members.front(), b = members.front();
  for(std::size_t m : members) if(d2(m, cx, cy, cz) > d2(a, cx, cy, cz)) a = m;
  for(std::size_t m : members) if(d2(m, s[a].x, s[a].y, s[a].z) > d2(b, s[a].x, s[a].y, s[a].z)) b = m;
  const double ux = s[b].x - s[a].x, uy = s[b].y - s[a].y, uz = s[b].z - s[a].z;
  const double length = std::sqrt(ux * ux + uy * uy + uz * uz);
  double off_axis = 0;
  if(length > 0)
    for(std::size_t m : members)
    {
      const double vx = s[m].x - s[a].x, vy = s[m].y - s[a].y, vz = s[m].z - s[a].z;
      const double cxp = vy * uz - vz * uy, cyp = vz * ux - vx * uz, czp = vx * uy - vy * ux;
      off_axis = std::max(off_axis, std::sqrt(cxp * cxp + cyp * cyp + czp * czp) / length);
    }
  const bool contour = length > 0 && off_axis > 0.25 * length;
  out.point = typename K::Point_3(cx, cy, cz);
  out.radius = contour ? std::max(max_r, mean_d) : max_r;
}

/// Collapses one soma (connected type-1 samples, `members` in file order, `top` the one whose
/// parent is outside the group) into a sphere: see read_SWC() for the rule.
template <typename K>
Centerline_sample<K> swc_soma_sample(const std::vector<SWC_record>& s, const std::vector<std::size_t>& members,
                                     std::size_t top, const std::vector<std::size_t>& parent)
{
  Centerline_sample<K> out;
  out.type = 1;
  out.id = s[top].id;
  const SWC_record& c = s[top];
  if(members.size() == 1 || swc_is_three_point_soma(s, members, top, parent))
  {
    out.point = typename K::Point_3(c.x, c.y, c.z);
    out.radius = c.r;
  }
  else swc_group_soma_sphere(s, members, out);
  return out;
}

/// The record of one sample line; refuses missing fields, a non-number and a negative id.
inline SWC_record swc_parse_record(const std::vector<std::string_view>& f, const std::string& file_name,
                                   long line_number)
{
  static const char* const names[] = {"id", "type", "x", "y", "z", "radius", "parent"};
  if(f.size() < 7)
  {
    std::ostringstream os;
    os << "missing fields: expected 7 (id type x y z radius parent), found " << f.size()
       << "; the first missing is '" << names[f.size()] << "'";
    throw Read_error(file_name, line_number, os.str());
  }
  SWC_record r;
  r.line = line_number;
  r.id = read_integer(f[0], "field 'id'", file_name, line_number);
  r.type = read_integer(f[1], "field 'type'", file_name, line_number);
  r.x = read_double(f[2], "field 'x'", file_name, line_number);
  r.y = read_double(f[3], "field 'y'", file_name, line_number);
  r.z = read_double(f[4], "field 'z'", file_name, line_number);
  r.r = read_double(f[5], "field 'radius'", file_name, line_number);
  r.parent = read_integer(f[6], "field 'parent'", file_name, line_number);
  if(r.id < 0) throw Read_error(file_name, line_number, "negative sample id " + std::to_string(r.id));
  return r;
}

/// Reads the sample lines `id type x y z radius parent`; refuses a negative or repeated id.
/// `index_of` gets the record of each id; the extra-column and negative-radius repairs are reported.
inline std::vector<SWC_record> swc_read_records(std::istream& in, const std::string& file_name,
                                                const Read_options& options,
                                                std::unordered_map<long long, std::size_t>& index_of,
                                                std::vector<std::string>& warnings)
{
  std::vector<SWC_record> s;
  std::string line;
  long line_number = 0;
  std::vector<std::string_view> f;
  std::size_t extra_columns = 0, negative_radii = 0;
  long first_extra = 0, first_negative = 0;
  Input_limits limits(file_name, options);
  while(next_line(in, line, line_number, limits))
  {
    std::string_view text(line);
    const std::size_t hash = text.find('#');
    if(hash != std::string_view::npos) text = text.substr(0, hash);
    split_blanks(text, f);
    if(f.empty()) continue;
    SWC_record r = swc_parse_record(f, file_name, line_number);
    if(f.size() > 7 && extra_columns++ == 0) first_extra = line_number;
    if(r.r < 0)
    {
      if(!options.repair_negative_radii)
        throw Read_error(file_name, line_number,
                         "negative radius " + std::string(f[5]) + " of sample " + std::to_string(r.id));
      if(negative_radii++ == 0) first_negative = line_number;
      r.r = -r.r;
    }
    const auto ins = index_of.emplace(r.id, s.size());
    if(!ins.second)
      throw Read_error(file_name, line_number,
                       "duplicate sample id " + std::to_string(r.id) + " (first defined on line " +
                         std::to_string(s[ins.first->second].line) + ")");
    if(s.size() == options.max_samples) samples_over_limit(file_name, line_number, options.max_samples);
    s.push_back(r);
  }
  if(s.empty()) throw Read_error(file_name, 0, "no SWC sample in the file");
  if(extra_columns > 0)
    warnings.push_back(std::to_string(extra_columns) + " sample line" + (extra_columns > 1 ? "s" : "") +
                       " with more than 7 columns (first: line " + std::to_string(first_extra) +
                       "); the extra columns were ignored");
  if(negative_radii > 0)
    warnings.push_back(std::to_string(negative_radii) + " negative radi" + (negative_radii > 1 ? "i" : "us") +
                       " (first: line " + std::to_string(first_negative) + ") replaced by " +
                       (negative_radii > 1 ? "their" : "its") + " absolute value");
  return s;
}

constexpr std::size_t swc_none = std::numeric_limits<std::size_t>::max();

/// The record index of each sample's parent (swc_none for a root); refuses a sample that is its
/// own parent and a parent id that no sample has.
inline std::vector<std::size_t> swc_parent_indices(const std::vector<SWC_record>& s,
                                                   const std::unordered_map<long long, std::size_t>& index_of,
                                                   const std::string& file_name)
{
  std::vector<std::size_t> parent(s.size(), swc_none);
  for(std::size_t i = 0; i < s.size(); ++i)
  {
    if(s[i].parent < 0) continue;
    if(s[i].parent == s[i].id)
      throw Read_error(file_name, s[i].line, "sample " + std::to_string(s[i].id) + " is its own parent");
    const auto it = index_of.find(s[i].parent);
    if(it == index_of.end())
      throw Read_error(file_name, s[i].line,
                       "parent " + std::to_string(s[i].parent) + " of sample " + std::to_string(s[i].id) +
                         " does not exist");
    parent[i] = it->second;
  }
  return parent;
}

inline double swc_distance(const SWC_record& a, const SWC_record& b)
{
  return std::sqrt((a.x - b.x) * (a.x - b.x) + (a.y - b.y) * (a.y - b.y) + (a.z - b.z) * (a.z - b.z));
}

/// Whether a group of connected type-1 samples (`m`, more than one) is one soma as a whole: see
/// read_SWC() for the rule.
inline bool swc_group_is_compact(const std::vector<SWC_record>& s, const std::vector<std::size_t>& m,
                                 double& extent, double& max_r)
{
  SWC_record c{0, 0, 0, 0, 0, 0, 0, 0};
  max_r = 0;
  for(std::size_t i : m) { c.x += s[i].x; c.y += s[i].y; c.z += s[i].z; max_r = std::max(max_r, s[i].r); }
  c.x /= double(m.size()); c.y /= double(m.size()); c.z /= double(m.size());
  extent = 0;
  double mean = 0;
  for(std::size_t i : m) { extent = std::max(extent, swc_distance(s[i], c)); mean += swc_distance(s[i], c); }
  mean /= double(m.size());
  // Three samples or fewer: a point, two-point (arbor) or three-point (NeuroMorpho) soma, a frustum.
  if(m.size() <= 3 || extent <= 3 * max_r) return true;  // a cluster, or a stack of cylinders
  // A contour: the samples trace the soma's outline, all about as far from its centre.
  for(std::size_t i : m)
    if(swc_distance(s[i], c) < 0.5 * mean || swc_distance(s[i], c) > 1.5 * mean) return false;
  return true;
}

/*
  The soma part of a group that is not compact (a whole cell written with type 1, as the TREES
  toolbox does): the samples connected to `top` through samples within 1.5 R of it, R the largest
  radius among them. R only grows from `top`'s radius, so the search stops; a sample farther out
  is beyond the soma sphere enlarged by half: a neurite sample.
*/
inline std::vector<std::size_t> swc_soma_core(const std::vector<SWC_record>& s, const std::vector<std::size_t>& parent,
                                              const std::vector<std::vector<std::size_t>>& type1_children,
                                              std::size_t top)
{
  double R = s[top].r;
  std::vector<std::size_t> core;
  std::vector<char> seen(s.size(), 0);  // @speed O(n) per non-compact group: there is one per cell
  for(;;)
  {
    for(std::size_t i : core) seen[i] = 0;
    core.assign(1, top);
    seen[top] = 1;
    for(std::size_t k = 0; k < core.size(); ++k)
    {
      std::vector<std::size_t> next = type1_children[core[k]];
      if(parent[core[k]] != swc_none && s[parent[core[k]]].type == 1) next.push_back(parent[core[k]]);
      for(std::size_t w : next)
        if(!seen[w] && swc_distance(s[w], s[top]) <= 1.5 * R) { seen[w] = 1; core.push_back(w); }
    }
    double grown = R;
    for(std::size_t i : core) grown = std::max(grown, s[i].r);
    if(!(grown > R)) break;
    R = grown;
  }
  std::sort(core.begin(), core.end());
  return core;
}

/// Which type-1 samples are soma samples (see read_SWC()); notes each group split into a soma
/// and type-1 neurite samples.
inline std::vector<char> swc_soma_samples(const std::vector<SWC_record>& s, const std::vector<std::size_t>& parent,
                                          std::vector<std::string>& notes)
{
  const std::size_t n = s.size();
  std::vector<std::size_t> rep(n);
  std::iota(rep.begin(), rep.end(), std::size_t(0));
  std::vector<std::vector<std::size_t>> type1_children(n);
  for(std::size_t i = 0; i < n; ++i)
    if(s[i].type == 1 && parent[i] != swc_none && s[parent[i]].type == 1)
    {
      rep[swc_find(rep, i)] = swc_find(rep, parent[i]);
      type1_children[parent[i]].push_back(i);
    }
  std::vector<std::vector<std::size_t>> members(n);
  for(std::size_t i = 0; i < n; ++i)
    if(s[i].type == 1) members[swc_find(rep, i)].push_back(i);
  std::vector<char> soma(n, 0);
  for(std::size_t g = 0; g < n; ++g)
  {
    const std::vector<std::size_t>& m = members[g];
    if(m.empty()) continue;
    double extent = 0, max_r = 0;
    if(m.size() == 1 || swc_group_is_compact(s, m, extent, max_r))
    {
      for(std::size_t i : m) soma[i] = 1;
      continue;
    }
    std::size_t top = m.front();
    for(std::size_t i : m)
      if(parent[i] == swc_none || s[parent[i]].type != 1) { top = i; break; }
    const std::vector<std::size_t> core = swc_soma_core(s, parent, type1_children, top);
    for(std::size_t i : core) soma[i] = 1;
    std::ostringstream os;
    os << m.size() << " connected type-1 samples from sample " << s[top].id << " (line " << s[top].line
       << ") spread over " << extent << ", more than 3 x their largest radius " << max_r
       << " and not a contour: " << core.size() << " of them (within 1.5 x the soma radius of sample "
       << s[top].id << ") form the soma, the other " << m.size() - core.size() << " are neurite samples";
    notes.push_back(os.str());
  }
  return soma;
}

/// The soma groups: soma samples joined by parent links, as a union-find forest over records.
class SWC_soma_groups
{
public:
  SWC_soma_groups(const std::vector<char>& soma, const std::vector<std::size_t>& parent)
    : soma_(soma), rep_(soma.size())
  {
    std::iota(rep_.begin(), rep_.end(), std::size_t(0));
    for(std::size_t i = 0; i < soma.size(); ++i)
      if(soma[i] && parent[i] != swc_none && soma[parent[i]])
        rep_[swc_find(rep_, i)] = swc_find(rep_, parent[i]);
  }
  /// Whether record `i` is a soma sample.
  bool is_soma(std::size_t i) const { return soma_[i] != 0; }
  /// The group of a soma sample (a record index); swc_none for other samples.
  std::size_t operator()(std::size_t i) { return soma_[i] ? swc_find(rep_, i) : swc_none; }

private:
  const std::vector<char>& soma_;
  std::vector<std::size_t> rep_;
};

/// Which records the type filter keeps (all without one): see read_SWC() for the soma rule.
inline std::vector<char> swc_kept_samples(const std::vector<SWC_record>& s, const std::vector<std::size_t>& parent,
                                          SWC_soma_groups& group, const Read_options& options,
                                          const std::string& file_name)
{
  const std::size_t n = s.size();
  std::vector<char> keep(n, 1);
  if(options.swc_types.empty()) return keep;
  auto listed = [&](long long t) {
    return std::find(options.swc_types.begin(), options.swc_types.end(), int(t)) != options.swc_types.end();
  };
  std::vector<char> soma_needed(n, 0);
  for(std::size_t i = 0; i < n; ++i)
    if(!group.is_soma(i) && listed(s[i].type) && parent[i] != swc_none && group.is_soma(parent[i]))
      soma_needed[group(parent[i])] = 1;
  for(std::size_t i = 0; i < n; ++i)
    keep[i] = group.is_soma(i) ? char(listed(1) || soma_needed[group(i)]) : char(listed(s[i].type));
  if(std::find(keep.begin(), keep.end(), char(1)) == keep.end())
  {
    std::ostringstream os;
    os << "no sample of the requested types {";
    for(std::size_t k = 0; k < options.swc_types.size(); ++k) os << (k ? "," : "") << options.swc_types[k];
    os << "}";
    throw Read_error(file_name, 0, os.str());
  }
  return keep;
}

/// The graph vertex of each kept record, and which vertices are soma nodes.
struct SWC_vertices
{
  std::vector<std::size_t> of_record;
  std::vector<char> is_soma;
};

/// The note of a soma collapsed into one node: how many samples, over what extent.
template <typename K>
std::string swc_soma_note(const std::vector<SWC_record>& s, const std::vector<std::size_t>& m,
                          const Centerline_sample<K>& node)
{
  const SWC_record c{0, 0, 0, CGAL::to_double(node.point.x()), CGAL::to_double(node.point.y()),
                     CGAL::to_double(node.point.z()), 0, 0};
  double extent = 0;
  for(std::size_t i : m) extent = std::max(extent, swc_distance(s[i], c));
  std::ostringstream os;
  os << "soma of sample " << node.id << ": " << m.size() << " type-1 samples collapsed into one node of radius "
     << CGAL::to_double(node.radius) << " (the farthest lay " << extent << " from its centre)";
  return os.str();
}

/// Adds the vertices in file order; a soma group gets one vertex, at its first sample, and a note.
template <typename K>
SWC_vertices swc_add_vertices(const std::vector<SWC_record>& s, const std::vector<std::size_t>& parent,
                              SWC_soma_groups& group, const std::vector<char>& keep, Centerline_graph<K>& g,
                              std::vector<std::string>& notes)
{
  const std::size_t n = s.size();
  SWC_vertices out;
  out.of_record.assign(n, swc_none);
  std::vector<std::vector<std::size_t>> members(n);
  for(std::size_t i = 0; i < n; ++i)
    if(keep[i] && group.is_soma(i)) members[group(i)].push_back(i);
  for(std::size_t i = 0; i < n; ++i)
  {
    if(!keep[i] || out.of_record[i] != swc_none) continue;
    if(group.is_soma(i))
    {
      const auto& m = members[group(i)];
      std::size_t top = m.front();
      for(std::size_t k : m)
        if(parent[k] == swc_none || !group.is_soma(parent[k])) { top = k; break; }
      const Centerline_sample<K> node = swc_soma_sample<K>(s, m, top, parent);
      if(m.size() > 1) notes.push_back(swc_soma_note<K>(s, m, node));
      const std::size_t v = add_vertex(node, g);
      for(std::size_t k : m) out.of_record[k] = v;
      out.is_soma.push_back(1);
    }
    else
    {
      Centerline_sample<K> smp;
      smp.point = typename K::Point_3(s[i].x, s[i].y, s[i].z);
      smp.radius = s[i].r;
      smp.type = int(s[i].type);
      smp.id = s[i].id;
      out.of_record[i] = add_vertex(smp, g);
      out.is_soma.push_back(0);
    }
  }
  return out;
}

/// Adds the edges child -> parent and returns one root per component: the first soma node, else
/// the first sample without a kept parent; sorted.
template <typename K>
std::vector<std::size_t> swc_add_edges_and_roots(const std::vector<std::size_t>& parent, const std::vector<char>& keep,
                                                 const SWC_vertices& vertices, Centerline_graph<K>& g)
{
  std::vector<char> root_candidate(num_vertices(g), 0);
  std::vector<std::size_t> comp(num_vertices(g));
  std::iota(comp.begin(), comp.end(), std::size_t(0));
  for(std::size_t i = 0; i < parent.size(); ++i)
  {
    if(!keep[i]) continue;
    const std::size_t v = vertices.of_record[i];
    if(parent[i] == swc_none || !keep[parent[i]]) { root_candidate[v] = 1; continue; }
    const std::size_t w = vertices.of_record[parent[i]];
    if(v == w) continue;  // inside one soma
    add_edge(v, w, g);
    comp[swc_find(comp, v)] = swc_find(comp, w);
  }
  std::vector<std::size_t> chosen(num_vertices(g), swc_none);
  for(int pass = 0; pass < 2; ++pass)
    for(std::size_t v = 0; v < num_vertices(g); ++v)
    {
      const bool wanted = pass == 0 ? bool(vertices.is_soma[v]) : bool(root_candidate[v]);
      const std::size_t c = swc_find(comp, v);
      if(wanted && chosen[c] == swc_none) chosen[c] = v;
    }
  std::vector<std::size_t> roots;
  for(std::size_t v = 0; v < num_vertices(g); ++v)
    if(chosen[v] != swc_none) roots.push_back(chosen[v]);
  std::sort(roots.begin(), roots.end());
  return roots;
}

/// The graph of parsed samples, by the rules of read_SWC() (soma, type filter, repairs). The
/// other morphology readers (ASC, HDF5) convert their files to such records and call this, so that
/// a neuron gets the same graph whatever the format it comes in.
template <typename K>
void swc_records_to_input(const std::vector<SWC_record>& s, const std::unordered_map<long long, std::size_t>& index_of,
                          const Read_options& options, Centerline_input<K>& result)
{
  const std::string& file_name = result.source;
  const std::vector<std::size_t> parent = swc_parent_indices(s, index_of, file_name);
  swc_check_acyclic(s, parent, file_name);
  const std::vector<char> soma = swc_soma_samples(s, parent, result.notes);
  SWC_soma_groups group(soma, parent);
  const std::vector<char> keep = swc_kept_samples(s, parent, group, options, file_name);
  const SWC_vertices vertices = swc_add_vertices(s, parent, group, keep, result.graph, result.notes);
  result.roots = swc_add_edges_and_roots(parent, keep, vertices, result.graph);
  finish_centerline_input(result, options);
}

} // namespace internal

/*!
  \brief Reads an SWC morphology (neurons, and vessel trees exported as SWC) from a stream.

  Format: one sample per line, `id type x y z radius parent`, separated by any blanks; `#` starts
  a comment (whole line or trailing); blank lines and CRLF endings are accepted. Ids may come in
  any order, start at 0 or 1 and have gaps; a parent may come after its child. A negative parent
  (usually -1) marks a root; there may be several. Columns after the seventh (for example the
  extra columns of Vaa3D's eSWC) are ignored, with one warning giving the count and first line.

  Soma (type 1): every soma, a set of type-1 samples connected by parent links, becomes ONE node.
  Such a group is a soma as a whole when it is compact: it has at most three samples, or its
  extent (the largest distance of a sample from the group's centroid) is at most 3 times its
  largest sample radius (a cluster, a stack of cylinders), or it is a contour (every sample at
  0.5 to 1.5 times the mean distance from the centroid). Otherwise the file writes neurites with
  type 1 too (the TREES toolbox, some tracing tools): the soma is then the samples connected to
  the group's top sample (the one whose parent is not of type 1) through samples within 1.5 R
  of it, with R the largest radius among them (grown from the top sample's radius until it no
  longer changes), and the other type-1 samples are ordinary (neurite) samples of type 1; a
  note says how many samples went where. A soma node is made as follows:
  - a single sample keeps its position and radius;
  - NeuroMorpho's three-point soma (a centre with two type-1 children at distance r on opposite
    sides, 5% tolerance) becomes the centre with radius r;
  - any other group becomes a node at the centroid of its samples. Its radius depends on the
    group's shape. With a = the sample farthest from the centroid, b = the sample farthest from a,
    and h = the largest distance of a sample to the line ab:
    - h > |ab| / 4: a contour (samples around the soma's outline, spread in a plane): the radius
      is the mean distance of the samples to the centroid (at least the largest sample radius);
    - otherwise a stack of cylinders or frustums along an axis (MorphIO, morph-tool, arbor's
      two-point soma, TREES' branching soma): the radius is the largest sample radius, the
      largest cross-section, so the node's sphere is never wider than the soma was.
  Every child of a soma sample hangs from that node, and the node is the root of its tree (in
  `roots`; a component keeps one root, a soma node before a parent -1 sample). Each soma of more
  than one sample adds a note (`notes`) with the number of samples collapsed and the largest
  distance of one of them from the node's centre.

  Type filter (`options.swc_types` non-empty): only samples of those types are kept. A soma is
  kept when type 1 is listed or when a kept sample hangs directly from one of its samples. A kept
  sample whose parent is dropped becomes a root.

  Each vertex carries the file's `id` and `type` (a soma node: those of its top sample). After
  parsing, the shared repairs run: zero-length segments are merged (refused with `strict`) and
  zero radii replaced, each with a warning.

  \throws Read_error (file, line, reason) on: missing fields, a non-numeric field (named), NaN or
  infinite values, a negative radius (unless `options.repair_negative_radii`: |r| with a
  warning), a negative or duplicate id (naming the line of the first occurrence), a parent that
  does not exist, a sample that is its own parent, a cycle in the parent relation (naming the
  sample ids on it), and a file with no sample (or none of the requested types).
*/
template <typename K>
Centerline_input<K> read_SWC(std::istream& in, const std::string& file_name, const Read_options& options = {})
{
  Centerline_input<K> result;
  result.source = file_name;
  result.format = "swc";
  std::unordered_map<long long, std::size_t> index_of;
  const std::vector<internal::SWC_record> s =
    internal::swc_read_records(in, file_name, options, index_of, result.warnings);
  internal::swc_records_to_input(s, index_of, options, result);
  return result;
}

/*!
  \brief Reads an SWC file; see the stream overload for the format and the rules.
  \throws Read_error `(path, 0, "cannot open ...")` when the file cannot be read.
*/
template <typename K>
Centerline_input<K> read_SWC(const std::string& path, const Read_options& options = {})
{
  std::ifstream in = internal::open_for_reading(path);
  return read_SWC<K>(in, path, options);
}

} // namespace IO
} // namespace CGAL_tubes

#endif // CGAL_TUBES_IO_READ_SWC_H
