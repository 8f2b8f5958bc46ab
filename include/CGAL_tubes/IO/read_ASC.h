// Copyright (c) 2026 CGAL_tubes developers.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_TUBES_IO_READ_ASC_H
#define CGAL_TUBES_IO_READ_ASC_H

#include <CGAL_tubes/Centerline_graph.h>
#include <CGAL_tubes/IO/Read_error.h>
#include <CGAL_tubes/IO/Read_options.h>
#include <CGAL_tubes/IO/internal/asc_lexer.h>
#include <CGAL_tubes/IO/internal/text_tokens.h>
#include <CGAL_tubes/IO/read_SWC.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstddef>
#include <fstream>
#include <istream>
#include <iterator>
#include <limits>
#include <map>
#include <sstream>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

namespace CGAL_tubes {
namespace IO {
namespace internal {

/// The SWC structure type a Neurolucida neurite word names (1 for the cell body), 0 for none.
inline int asc_neurite_type(const std::string& lower_words)
{
  if(lower_words == "axon") return 2;
  if(lower_words == "dendrite") return 3;
  if(lower_words == "apical") return 4;
  if(lower_words == "cellbody") return 1;
  return 0;
}

/// Whether a word names a Neurolucida marker (`Dot`, `Cross`, `FilledCircle`, ... with an
/// optional number), the list MorphIO recognises.
inline bool asc_is_marker(std::string_view w)
{
  static const char* const names[] = {
    "Dot", "Plus", "Cross", "Splat", "Flower", "Circle", "TriStar", "OpenStar", "Asterisk", "SnowFlake",
    "OpenCircle", "ShadedStar", "FilledStar", "TexacoStar", "MoneyGreen", "DarkYellow", "OpenSquare",
    "OpenDiamond", "CircleArrow", "CircleCross", "OpenQuadStar", "DoubleCircle", "FilledSquare", "MalteseCross",
    "FilledCircle", "FilledDiamond", "FilledQuadStar", "OpenUpTriangle", "FilledUpTriangle", "OpenDownTriangle",
    "FilledDownTriangle"};
  while(!w.empty() && w.back() >= '0' && w.back() <= '9') w.remove_suffix(1);
  return std::find(std::begin(names), std::end(names), w) != std::end(names);
}

/// Whether a bare word ends a branch (`Normal`, `Incomplete`, ...): a tracing annotation.
inline bool asc_is_end_token(std::string_view w)
{
  return w == "Generated" || w == "High" || w == "Low" || w == "Normal" || w == "Incomplete" || w == "Midpoint" ||
         w == "Origin";
}

inline std::string asc_lower(std::string_view s)
{
  std::string out;
  for(char c : s)
    if(c != ' ') out.push_back((c >= 'A' && c <= 'Z') ? char(c - 'A' + 'a') : c);
  return out;
}

/// What the reader skipped, reported as one warning.
struct ASC_ignored
{
  std::size_t markers = 0, spines = 0, end_tokens = 0, untyped_blocks = 0, negative = 0;
  std::map<std::string, std::size_t> properties;  // by name: Color, Name, Resolution, ...
  long first_negative = 0;
};

/// Parses a Neurolucida file into SWC records: samples numbered 1.. in file order, each tree's
/// points chained, each branch's first point hanging from the point before the branch; soma
/// contour points are type-1 records chained along the contour.
class ASC_parser
{
public:
  ASC_parser(std::string_view text, const std::string& file, const Read_options& options)
    : lex_(text, file), options_(options)
  {}

  std::vector<SWC_record> records;
  std::vector<std::size_t> tree_roots;             // records of the trees' first points
  std::vector<std::vector<std::size_t>> contours;  // records of each soma contour
  ASC_ignored ignored;

  void parse()
  {
    for(;;)
    {
      const ASC_token t = lex_.next();
      if(t.kind == ASC_token::end) return;
      if(t.kind == ASC_token::open) top_block(t);
      else if(t.kind == ASC_token::close) lex_.fail(t, "')' without a matching '('");
      else lex_.fail(t, "'" + std::string(t.text) + "' outside any block (expected '(')");
    }
  }

private:
  static constexpr std::size_t none = std::numeric_limits<std::size_t>::max();
  static constexpr int max_depth = 2000;  // far beyond any neuron's branch order; bounds the recursion

  /// Where a section's points go: its type (0: a block without neurite type, whose points are
  /// dropped), the record its first point hangs from, the last point so far.
  struct Section
  {
    int type = 0;
    std::size_t parent = none, last = none;
    bool has_points = false, branched = false;
    int depth = 0;
  };

  /// A top-level block: a tree, a soma contour, or something else (property list, marker set,
  /// another contour) that is skipped and counted.
  void top_block(const ASC_token& open)
  {
    const ASC_token first = lex_.peek();
    if(first.kind == ASC_token::word)
    {
      if(asc_is_marker(first.text)) ++ignored.markers;
      else ++ignored.properties[std::string(first.text)];
      lex_.skip_balanced(open);
      return;
    }
    if(first.kind == ASC_token::number) lex_.fail(first, "a point outside any tree or contour");
    Section s;
    s.type = -1;  // not known yet: set by "CellBody" or (Axon) ... before the first point
    const std::size_t contour_begin = records.size();
    const ASC_token::Kind k = items(s, open, true);
    if(k == ASC_token::pipe) lex_.fail(open, "'|' outside a branch in the block opened here");
    if(s.type == 1 && records.size() > contour_begin)
      contours.emplace_back(std::vector<std::size_t>());
    if(s.type == 1)
      for(std::size_t r = contour_begin; r < records.size(); ++r) contours.back().push_back(r);
    if(s.type <= 0 && s.has_points) ++ignored.untyped_blocks;
  }

  /// The items of a section up to the `)` or `|` that ends it (returned, consumed).
  ASC_token::Kind items(Section& s, const ASC_token& open, bool top)
  {
    for(;;)
    {
      const ASC_token t = lex_.next();
      switch(t.kind)
      {
        case ASC_token::end: lex_.fail(open, "the '(' opened here is never closed (end of file reached)");
        case ASC_token::close: return ASC_token::close;
        case ASC_token::pipe:
          if(top) lex_.fail(t, "'|' outside a branch (siblings are separated by '|' inside '( ... )')");
          return ASC_token::pipe;
        case ASC_token::open: list(s, t, top); break;
        case ASC_token::spine_open: lex_.skip_spine(t); ++ignored.spines; break;
        case ASC_token::string:
          if(top && !s.has_points && asc_neurite_type(asc_lower(t.text)) == 1) s.type = 1;
          break;
        case ASC_token::word: word(t); break;
        case ASC_token::number: lex_.fail(t, "number '" + std::string(t.text) + "' outside a point '( ... )'");
        default: lex_.fail(t, "unexpected '" + std::string(t.text) + "'");
      }
    }
  }

  /// A bare word in a section: an end-of-branch annotation, else an error.
  void word(const ASC_token& t)
  {
    if(!asc_is_end_token(t.text))
      lex_.fail(t, "unexpected word '" + std::string(t.text) +
                     "' (expected a point, a branch, a marker, a property list or an end of branch such as Normal)");
    ++ignored.end_tokens;
    if(t.text == "Incomplete")
    {
      const ASC_token& n = lex_.peek();
      if(n.kind != ASC_token::close && n.kind != ASC_token::pipe)
        lex_.fail(n, "'Incomplete' must end its branch (expected ')' or '|' after it)");
    }
  }

  /// A parenthesised item whose `(` was consumed: a point, a branch, a neurite type, a marker or a
  /// property list.
  void list(Section& s, const ASC_token& open, bool top)
  {
    const ASC_token t = lex_.peek();
    if(t.kind == ASC_token::number) { point(s, open); return; }
    if(t.kind == ASC_token::open || t.kind == ASC_token::spine_open || t.kind == ASC_token::pipe)
    {
      branch(s, open);
      return;
    }
    if(t.kind == ASC_token::word)
    {
      const ASC_token w = lex_.next();
      if(asc_is_marker(w.text)) { ++ignored.markers; lex_.skip_balanced(open); return; }
      std::string name = asc_lower(w.text);
      if(name == "cell" && lex_.peek().kind == ASC_token::word) name += asc_lower(lex_.next().text);
      const int type = asc_neurite_type(name);
      // "(NaN 0 1 1)" is a point with a non-finite x, not a property list named NaN.
      if(type == 0 && is_non_finite_word(w.text) && lex_.peek().kind == ASC_token::number)
        lex_.fail(w, number_error(Number_status::not_finite, "x", w.text));
      if(type == 0)
      {
        ++ignored.properties[std::string(w.text)];
        lex_.skip_balanced(open);
        return;
      }
      if(!top) lex_.fail(w, "neurite type '" + std::string(w.text) + "' inside a branch (it belongs at the start of a tree)");
      if(s.has_points) lex_.fail(w, "neurite type '" + std::string(w.text) + "' after the block's first point");
      s.type = type;
      const ASC_token c = lex_.next();
      if(c.kind != ASC_token::close) lex_.fail(c, "expected ')' after the neurite type '" + std::string(w.text) + "'");
      return;
    }
    ++ignored.properties[t.kind == ASC_token::string ? "\"" + std::string(t.text) + "\"" : std::string("()")];
    lex_.skip_balanced(open);
  }

  /// `( section | section ... )`: every section hangs from the current last point.
  void branch(Section& s, const ASC_token& open)
  {
    if(s.type == 1) lex_.fail(open, "a CellBody contour cannot branch");
    if(s.depth + 1 > max_depth) lex_.fail(open, "branches nested deeper than " + std::to_string(max_depth));
    for(;;)
    {
      Section child;
      child.type = s.type;
      child.parent = child.last = s.has_points ? s.last : s.parent;
      child.depth = s.depth + 1;
      if(items(child, open, false) == ASC_token::close) break;
    }
    s.branched = true;
  }

  static bool is_non_finite_word(std::string_view w)
  {
    std::string l;
    for(char c : w) l.push_back(char(std::tolower(static_cast<unsigned char>(c))));
    if(!l.empty() && (l[0] == '+' || l[0] == '-')) l.erase(0, 1);
    return l == "nan" || l == "inf" || l == "infinity";
  }

  /// `(x y z d)`, optionally followed by a word (a section name such as S1); the `(` is consumed.
  void point(Section& s, const ASC_token& open)
  {
    double v[4] = {0, 0, 0, 0};
    std::string_view diameter;
    std::size_t n = 0;
    const char* names[4] = {"x", "y", "z", "the diameter"};
    for(;;)
    {
      const ASC_token t = lex_.next();
      if(t.kind == ASC_token::close) break;
      if(t.kind == ASC_token::end) lex_.fail(open, "the '(' of this point is never closed (end of file reached)");
      // NaN and infinities are words to the lexer: name them as numbers, not as a section name.
      if(t.kind == ASC_token::word && n < 4 && is_non_finite_word(t.text))
        lex_.fail(t, number_error(Number_status::not_finite, names[n], t.text));
      if(t.kind == ASC_token::word && n >= 3 && lex_.peek().kind == ASC_token::close) continue;
      if(t.kind != ASC_token::number)
        lex_.fail(t, "'" + printable(t.text) + "' in a point: expected a number (x y z diameter)");
      if(n == 4) lex_.fail(t, "a point has 4 numbers (x y z diameter); this is a fifth");
      double d = 0;
      const Number_status st = parse_double(t.text, d);
      if(st != Number_status::ok) lex_.fail(t, number_error(st, names[n], t.text));
      if(n == 3) diameter = t.text;
      v[n++] = d;
    }
    if(s.type == -1 || s.type == 0) { s.type = 0; s.has_points = true; return; }  // marker or contour points
    if(n != 4)
      lex_.fail(open, "a point needs 4 numbers (x y z diameter), found " + std::to_string(n));
    if(s.branched) lex_.fail(open, "a point after the branches of its section (a section ends where it branches)");
    if(v[3] < 0)
    {
      if(!options_.repair_negative_radii)
        lex_.fail(open, "negative diameter " + std::string(diameter));
      if(ignored.negative++ == 0) ignored.first_negative = open.line;
      v[3] = -v[3];
    }
    SWC_record r;
    r.id = (long long)records.size() + 1;
    r.type = s.type;
    r.x = v[0]; r.y = v[1]; r.z = v[2]; r.r = 0.5 * v[3];
    r.line = open.line;
    const std::size_t from = s.has_points ? s.last : s.parent;
    r.parent = from == none ? -1 : records[from].id;
    if(from == none && s.type != 1) tree_roots.push_back(records.size());
    s.last = records.size();
    s.has_points = true;
    records.push_back(r);
  }

  ASC_lexer lex_;
  const Read_options& options_;
};

/// Hangs each tree from the soma contour whose centroid is nearest its first point.
inline void asc_attach_trees(ASC_parser& p)
{
  if(p.contours.empty()) return;
  std::vector<std::array<double, 3>> centre;
  for(const auto& c : p.contours)
  {
    std::array<double, 3> m{0, 0, 0};
    for(std::size_t r : c) { m[0] += p.records[r].x; m[1] += p.records[r].y; m[2] += p.records[r].z; }
    for(double& x : m) x /= double(c.size());
    centre.push_back(m);
  }
  for(std::size_t root : p.tree_roots)
  {
    const SWC_record& r = p.records[root];
    std::size_t best = 0;
    double best_d = std::numeric_limits<double>::infinity();
    for(std::size_t c = 0; c < centre.size(); ++c)
    {
      const double d = (r.x - centre[c][0]) * (r.x - centre[c][0]) + (r.y - centre[c][1]) * (r.y - centre[c][1]) +
                       (r.z - centre[c][2]) * (r.z - centre[c][2]);
      if(d < best_d) { best_d = d; best = c; }
    }
    p.records[root].parent = p.records[p.contours[best].front()].id;
  }
}

/// The one warning that counts what was skipped.
inline std::string asc_ignored_warning(const ASC_ignored& ig)
{
  std::ostringstream os;
  const char* sep = "";
  auto item = [&](std::size_t n, const char* one, const char* many) {
    if(n == 0) return;
    os << sep << n << " " << (n > 1 ? many : one);
    sep = ", ";
  };
  item(ig.markers, "marker", "markers");
  item(ig.spines, "spine", "spines");
  item(ig.end_tokens, "end-of-branch word (Normal, Incomplete, ...)", "end-of-branch words (Normal, Incomplete, ...)");
  item(ig.untyped_blocks, "block of points without a neurite type (a contour or marker set)",
       "blocks of points without a neurite type (contours or marker sets)");
  std::size_t properties = 0;
  for(const auto& p : ig.properties) properties += p.second;
  if(properties > 0)
  {
    os << sep << properties << " property list" << (properties > 1 ? "s" : "") << " (";
    std::size_t k = 0;
    for(const auto& p : ig.properties)
    {
      if(k++ == 6) { os << ", ..."; break; }
      os << (k > 1 ? ", " : "") << p.first;
    }
    os << ")";
  }
  return os.str().empty() ? std::string() : "ignored: " + os.str();
}

} // namespace internal

/*!
  \brief Reads a Neurolucida ASC morphology (the format most neuron reconstructions are traced
  in; MorphIO and NeuroM read it) from a stream.

  The file is a list of blocks `( ... )`; `;` starts a comment. What becomes the centerline:
  - a tree: a block holding `(Axon)`, `(Dendrite)` or `(Apical)` (SWC types 2, 3, 4) before its
    first point, then points `(x y z d)` (d the diameter; a trailing word such as `S1` is
    allowed) joined in order, and branches `( section | section ... )` whose sections all start
    at the point before the branch (a section ends where it branches: a point after its branches
    is refused);
  - a soma contour: a block labelled `"CellBody"` or holding `(CellBody)` / `(Cell Body)`. Its
    points become type-1 samples, so the soma rule of read_SWC() applies: one soma sphere per
    contour, at the centroid, radius the mean distance to it. Each tree hangs from the contour
    whose centroid is nearest its first point; without a contour, each tree's first point is a
    root.

  Skipped, with one warning counting them: markers (`(Dot ...)`, `(Cross ...)`,
  `(FilledCircle ...)`, ...), spines `<( ... )>`, property lists (`(Color ...)`, `(Name ...)`,
  `(Resolution ...)`, `(ImageCoords ...)`, ...), the end-of-branch words `Normal`, `High`, `Low`,
  `Generated`, `Incomplete`, `Midpoint`, `Origin`, and blocks of points without a neurite type
  (other contours, marker sets). Samples are numbered 1, 2, ... in file order (the `id` of each
  vertex). The type filter, zero-radius and zero-length repairs are those of read_SWC().

  \throws Read_error (file, line, column, reason) on: unbalanced parentheses, a string never
  closed, a character that is no token, a point with other than 4 numbers or a non-number in it,
  a negative diameter (unless `options.repair_negative_radii`), a point after its section's
  branches, a CellBody contour that branches, a neurite type after a point or inside a branch,
  `|` outside a branch, `Incomplete` not ending its branch, an unknown bare word, and a file with
  no tree and no soma contour.
*/
template <typename K>
Centerline_input<K> read_ASC(std::istream& in, const std::string& file_name, const Read_options& options = {})
{
  Centerline_input<K> result;
  result.source = file_name;
  result.format = "asc";
  internal::Input_limits limits(file_name, options);
  const std::string text = internal::read_all_bytes(in, limits);
  internal::ASC_parser p(text, file_name, options);
  p.parse();
  const std::string ignored = internal::asc_ignored_warning(p.ignored);
  if(p.records.empty())
    throw Read_error(file_name, 0, "no tree and no soma contour in the file" +
                                     (ignored.empty() ? std::string() : " (" + ignored + ")"));
  internal::asc_attach_trees(p);
  if(p.contours.size() > 1)
    result.warnings.push_back(std::to_string(p.contours.size()) +
                              " soma contours, each a soma sphere; every tree hangs from the nearest");
  if(!ignored.empty()) result.warnings.push_back(ignored);
  if(p.ignored.negative > 0)
    result.warnings.push_back(std::to_string(p.ignored.negative) + " negative diameter(s) (first: line " +
                              std::to_string(p.ignored.first_negative) + ") replaced by the absolute value");
  std::unordered_map<long long, std::size_t> index_of;
  for(std::size_t i = 0; i < p.records.size(); ++i) index_of.emplace(p.records[i].id, i);
  internal::swc_records_to_input(p.records, index_of, options, result);
  return result;
}

/*!
  \brief Reads a Neurolucida ASC file; see the stream overload for the format and the rules.
  \throws Read_error `(path, 0, "cannot open ...")` when the file cannot be read.
*/
template <typename K>
Centerline_input<K> read_ASC(const std::string& path, const Read_options& options = {})
{
  std::ifstream in = internal::open_for_reading(path);
  return read_ASC<K>(in, path, options);
}

} // namespace IO
} // namespace CGAL_tubes

#endif // CGAL_TUBES_IO_READ_ASC_H
