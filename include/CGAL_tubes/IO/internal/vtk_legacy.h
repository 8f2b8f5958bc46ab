// Copyright (c) 2026 CGAL_tubes developers.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_TUBES_IO_INTERNAL_VTK_LEGACY_H
#define CGAL_TUBES_IO_INTERNAL_VTK_LEGACY_H

// The legacy VTK format (.vtk), POLYDATA with LINES (and UNSTRUCTURED_GRID with line cells),
// ASCII or BINARY. Binary data are big-endian and start right after the keyword line's newline.
// Cells come in the classic layout `LINES n size` + n lists "k i1 .. ik", or in the layout of
// file version 5.1: `LINES noffsets nconn` + `OFFSETS type` (with a leading 0) + `CONNECTIVITY type`.
// Point arrays: POINT_DATA's SCALARS (with LOOKUP_TABLE) and FIELD arrays; the other attribute
// sections are read past.

#include <CGAL_tubes/IO/Read_error.h>
#include <CGAL_tubes/IO/internal/vtk_arrays.h>
#include <CGAL_tubes/IO/internal/vtk_xml.h>

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <string>
#include <vector>

namespace CGAL_tubes {
namespace IO {
namespace internal {

/// A cursor over a legacy file that knows its line number (binary bytes count too, as in an editor).
class Legacy_vtk_cursor
{
public:
  Legacy_vtk_cursor(const std::string& file, const std::string& text) : file_(file), s_(text) {}

  long line() const { return line_; }
  bool at_end() { skip_space(); return pos_ >= s_.size(); }

  /// The next non-blank line, split into tokens; its line number in `line`.
  std::vector<std::string> line_tokens(long& line)
  {
    std::vector<std::string> tokens;
    while(tokens.empty() && pos_ < s_.size())
    {
      line = line_;
      std::string current;
      while(pos_ < s_.size() && s_[pos_] != '\n')
      {
        const char c = s_[pos_++];
        if(c == ' ' || c == '\t' || c == '\r')
        {
          if(!current.empty()) tokens.push_back(current), current.clear();
        }
        else current.push_back(c);
      }
      if(!current.empty()) tokens.push_back(current);
      if(pos_ < s_.size()) { ++pos_; ++line_; }
    }
    return tokens;
  }

  /// The raw text of the next line (header lines: version, title, ASCII/BINARY).
  std::string raw_line()
  {
    const std::size_t end = s_.find('\n', pos_);
    std::string l = s_.substr(pos_, end == std::string::npos ? std::string::npos : end - pos_);
    if(!l.empty() && l.back() == '\r') l.pop_back();
    pos_ = end == std::string::npos ? s_.size() : end + 1;
    ++line_;
    return l;
  }

  /// `count` numbers of `type`; ASCII tokens or big-endian binary. `what` names the section.
  std::vector<double> values(std::size_t count, const std::string& type, bool binary, const std::string& what, long header_line)
  {
    std::vector<double> out;
    out.reserve(std::min<std::size_t>(count, std::size_t(1) << 24));
    if(legacy_type_size(type) == 0)
      throw Read_error(file_, header_line, "unknown data type '" + printable(type) + "' in " + what +
                                             " (float, double, int, ... as in the VTK file format)");
    if(binary)
    {
      const std::size_t size = legacy_type_size(type);
      if(size == 0) throw Read_error(file_, header_line, "unsupported binary data type '" + type + "' in " + what);
      if(count > (s_.size() - pos_) / size)
        throw Read_error(file_, header_line, "wrong number of values: " + what + " needs " + std::to_string(count) +
                                                 " binary " + type + " values, the file ends before");
      const std::string xml_type = legacy_to_xml_type(type);
      out = convert_values(s_, pos_, count, xml_type, true);
      for(std::size_t i = pos_; i < pos_ + count * size; ++i) if(s_[i] == '\n') ++line_;
      pos_ += count * size;
      return out;
    }
    for(std::size_t i = 0; i < count; ++i)
    {
      skip_space();
      if(pos_ >= s_.size())
        throw Read_error(file_, line_, "wrong number of values: " + what + " (line " + std::to_string(header_line) +
                                           ") needs " + std::to_string(count) + ", the file ends after " + std::to_string(i));
      const char* p = s_.c_str() + pos_;
      char* end = nullptr;
      const double v = std::strtod(p, &end);
      const bool separated = end != p && (*end == '\0' || *end == ' ' || *end == '\n' || *end == '\r' || *end == '\t');
      if(!separated)
      {
        std::size_t e = pos_;
        while(e < s_.size() && !std::isspace(static_cast<unsigned char>(s_[e]))) ++e;
        throw Read_error(file_, line_, "wrong number of values or bad number: " + what + " (line " +
                                           std::to_string(header_line) + ") needs " + std::to_string(count) +
                                           " numbers, found '" + s_.substr(pos_, e - pos_) + "' after " + std::to_string(i));
      }
      out.push_back(v);
      pos_ = std::size_t(end - s_.c_str());
    }
    return out;
  }

  /// Skips a METADATA block (VTK 8+ writers): everything up to the next blank line.
  void skip_metadata()
  {
    while(pos_ < s_.size())
    {
      const std::string l = raw_line();
      if(l.find_first_not_of(" \t\r") == std::string::npos) return;
    }
  }

  /// Whether the next token is `word`. Only peeks: in binary mode the bytes that follow a
  /// keyword line may look like white space and must not be consumed.
  bool next_is(const std::string& word) const
  {
    std::size_t p = pos_;
    while(p < s_.size() && std::isspace(static_cast<unsigned char>(s_[p]))) ++p;
    return s_.compare(p, word.size(), word) == 0;
  }

  static std::size_t legacy_type_size(const std::string& t)
  {
    const std::string xml = legacy_to_xml_type(t);
    return xml.empty() ? 0 : vtk_type_size(xml);
  }
  static std::string legacy_to_xml_type(const std::string& t)
  {
    if(t == "unsigned_char") return "UInt8";
    if(t == "char") return "Int8";
    if(t == "unsigned_short") return "UInt16";
    if(t == "short") return "Int16";
    if(t == "unsigned_int") return "UInt32";
    if(t == "int" || t == "vtkIdType") return "Int32";  // vtkDataWriter writes ids as 32-bit ints
    if(t == "unsigned_long" || t == "vtktypeuint64") return "UInt64";
    if(t == "long" || t == "vtktypeint64") return "Int64";
    if(t == "float") return "Float32";
    if(t == "double") return "Float64";
    return "";
  }

private:
  void skip_space()
  {
    while(pos_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[pos_])))
      if(s_[pos_++] == '\n') ++line_;
  }

  std::string file_;
  const std::string& s_;
  std::size_t pos_ = 0;
  long line_ = 1;
};

/// The cells of file version 5.1: `OFFSETS type` (with a leading 0), then `CONNECTIVITY type`.
inline std::vector<std::vector<std::size_t>> read_legacy_offset_cells(Legacy_vtk_cursor& c, long long n, long long size,
                                                                      bool binary, std::size_t np,
                                                                      const std::string& file)
{
  std::vector<std::vector<std::size_t>> cells;
  long ol = 0;
  const std::vector<std::string> oh = c.line_tokens(ol);
  if(oh.size() < 2) throw Read_error(file, ol, "OFFSETS needs a data type");
  std::vector<double> offsets = c.values(std::size_t(n), oh[1], binary, "OFFSETS", ol);
  long cl = 0;
  const std::vector<std::string> ch = c.line_tokens(cl);
  if(ch.size() < 2 || ch[0] != "CONNECTIVITY") throw Read_error(file, cl, "CONNECTIVITY expected after OFFSETS");
  const std::vector<double> conn = c.values(std::size_t(size), ch[1], binary, "CONNECTIVITY", cl);
  if(offsets.empty()) return cells;
  if(offsets.front() != 0) throw Read_error(file, ol, "offsets are not increasing: the first offset must be 0");
  offsets.erase(offsets.begin());
  split_cells(conn, offsets, 0, np, 0, file, {"", cl}, {"", ol}, cells);
  return cells;
}

/// The cells of the classic layout: `size` integers holding n lists "k i1 .. ik".
inline std::vector<std::vector<std::size_t>> read_legacy_list_cells(Legacy_vtk_cursor& c, const std::vector<std::string>& head,
                                                                    long head_line, long long n, long long size,
                                                                    bool binary, std::size_t np, const std::string& file)
{
  std::vector<std::vector<std::size_t>> cells;
  const std::vector<double> v = c.values(std::size_t(size), "int", binary, head[0], head_line);
  std::size_t at = 0;
  for(long long k = 0; k < n; ++k)
  {
    if(at >= v.size() || v[at] < 0 || at + 1 + std::size_t(v[at]) > v.size())
      throw Read_error(file, head_line, head[0] + " size " + std::to_string(size) + " does not match its " +
                                            std::to_string(n) + " cells (cell " + std::to_string(k) + ")");
    const std::size_t len = std::size_t(v[at]);
    std::vector<std::size_t> cell;
    for(std::size_t i = 0; i < len; ++i)
    {
      const double id = v[at + 1 + i];
      if(!(id >= 0) || id >= double(np))
        throw Read_error(file, head_line, "connectivity index " + number_text(id) + " (cell " + std::to_string(k) +
                                              ") is out of range: " + std::to_string(np) + " points");
      cell.push_back(std::size_t(id));
    }
    cells.push_back(std::move(cell));
    at += 1 + len;
  }
  if(at != v.size())
    throw Read_error(file, head_line, head[0] + " size " + std::to_string(size) + " does not match its " +
                                          std::to_string(n) + " cells (" + std::to_string(at) + " values used)");
  return cells;
}

/// Reads the cells of LINES / VERTICES / POLYGONS / TRIANGLE_STRIPS / CELLS (both layouts).
inline std::vector<std::vector<std::size_t>> read_legacy_cells(Legacy_vtk_cursor& c, const std::vector<std::string>& head,
                                                               long head_line, bool binary, std::size_t np,
                                                               const std::string& file)
{
  if(head.size() < 3) throw Read_error(file, head_line, head[0] + " needs two counts");
  const long long n = std::atoll(head[1].c_str()), size = std::atoll(head[2].c_str());
  if(n < 0 || size < 0) throw Read_error(file, head_line, "bad counts in " + head[0]);
  if(c.next_is("OFFSETS")) return read_legacy_offset_cells(c, n, size, binary, np, file);
  return read_legacy_list_cells(c, head, head_line, n, size, binary, np, file);
}

/// Reads the sections of a legacy file, one keyword line at a time, into points, line cells and
/// the candidate radius arrays (the point arrays).
class Legacy_vtk_reader
{
public:
  Legacy_vtk_reader(const std::string& path, const std::string& text) : path_(path), c_(path, text) {}

  Vtk_polylines read(const Read_options& options)
  {
    binary_ = read_header();
    while(!c_.at_end())
    {
      long hl = 0;
      const std::vector<std::string> h = c_.line_tokens(hl);
      if(h.empty()) break;
      section(h, hl);
    }
    return finish(options);
  }

private:
  enum Attribute { NONE, POINT, CELL };

  /// The three header lines; returns whether the data are binary.
  bool read_header()
  {
    const std::string version = c_.raw_line();
    if(version.compare(0, 14, "# vtk DataFile") != 0)
      throw Read_error(path_, 1, "not a legacy VTK file: the first line must start with '# vtk DataFile'");
    c_.raw_line();  // title
    std::string mode = c_.raw_line();
    mode.erase(mode.find_last_not_of(" \t") + 1);
    if(mode != "ASCII" && mode != "BINARY") throw Read_error(path_, 3, "line 3 must be ASCII or BINARY, not '" + mode + "'");
    return mode == "BINARY";
  }

  void section(const std::vector<std::string>& h, long hl)
  {
    const std::string& key = h[0];
    if(key == "DATASET") dataset_section(h, hl);
    else if(key == "POINTS") points_section(h, hl);
    else if(key == "LINES" || key == "VERTICES" || key == "POLYGONS" || key == "TRIANGLE_STRIPS" || key == "CELLS")
      cells_section(h, hl);
    else if(key == "CELL_TYPES")
    {
      need(h, hl, 2);
      const std::vector<double> t = c_.values(count_arg(h, hl, 1), "int", binary_, "CELL_TYPES", hl);
      ugrid_types_.assign(t.begin(), t.end());
    }
    else if(key == "POINT_DATA" || key == "CELL_DATA") attribute_section(h, hl);
    else if(key == "SCALARS") scalars_section(h, hl);
    else if(key == "LOOKUP_TABLE" || key == "COLOR_SCALARS" || key == "VECTORS" || key == "NORMALS" ||
            key == "TENSORS" || key == "TEXTURE_COORDINATES")
      skip_attribute_values(h, hl);
    else if(key == "FIELD") field_section(h, hl);
    else if(key == "METADATA") c_.skip_metadata();
    else throw Read_error(path_, hl, "unexpected '" + key + "' (unknown keyword or too many values above)");
  }

  void need(const std::vector<std::string>& h, long hl, std::size_t k) const
  {
    if(h.size() < k) throw Read_error(path_, hl, h[0] + " needs " + std::to_string(k - 1) + " arguments");
  }

  std::size_t count_arg(const std::vector<std::string>& h, long hl, std::size_t i) const
  {
    const long long v = std::atoll(h[i].c_str());
    if(v < 0 || h[i].find_first_not_of("0123456789") != std::string::npos)
      throw Read_error(path_, hl, "bad count '" + h[i] + "' in " + h[0]);
    return std::size_t(v);
  }

  void dataset_section(const std::vector<std::string>& h, long hl)
  {
    need(h, hl, 2);
    dataset_ = h[1];
    if(dataset_ != "POLYDATA" && dataset_ != "UNSTRUCTURED_GRID")
      throw Read_error(path_, hl, "DATASET " + dataset_ + " has no line cells; expected POLYDATA or UNSTRUCTURED_GRID");
  }

  void points_section(const std::vector<std::string>& h, long hl)
  {
    need(h, hl, 3);
    np_ = count_arg(h, hl, 1);
    const std::vector<double> xyz = c_.values(3 * np_, h[2], binary_, "POINTS", hl);
    for(std::size_t i = 0; i < np_; ++i) out_.points.push_back({xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]});
    check_points(out_.points, 0, path_, {"", hl});
    have_points_ = true;
  }

  // Only LINES are centerlines in POLYDATA; an unstructured grid's CELLS are sorted by CELL_TYPES
  // at the end, as the types may come after the cells.
  void cells_section(const std::vector<std::string>& h, long hl)
  {
    const std::string& key = h[0];
    if(!have_points_) throw Read_error(path_, hl, key + " before POINTS (missing Points)");
    auto cells = read_legacy_cells(c_, h, hl, binary_, np_, path_);
    if(key == "LINES") out_.lines.insert(out_.lines.end(), cells.begin(), cells.end());
    else if(key == "CELLS") ugrid_cells_ = std::move(cells);
    else if(!cells.empty())
      out_.warnings.push_back(std::to_string(cells.size()) + " " + key + " cells ignored: only LINES are centerlines");
  }

  void attribute_section(const std::vector<std::string>& h, long hl)
  {
    need(h, hl, 2);
    attribute_ = h[0] == "POINT_DATA" ? POINT : CELL;
    attribute_count_ = count_arg(h, hl, 1);
    if(attribute_ == POINT) point_data_line_ = hl;
    if(attribute_ == POINT && attribute_count_ != np_)
      throw Read_error(path_, hl, "POINT_DATA " + std::to_string(attribute_count_) + " but the file has " +
                                    std::to_string(np_) + " points");
  }

  void scalars_section(const std::vector<std::string>& h, long hl)
  {
    need(h, hl, 3);
    const int comps = h.size() > 3 ? std::atoi(h[3].c_str()) : 1;
    if(comps < 1) throw Read_error(path_, hl, "bad number of components in SCALARS");
    if(c_.next_is("LOOKUP_TABLE")) { long l = 0; c_.line_tokens(l); }
    else if(binary_) throw Read_error(path_, hl, "binary SCALARS need a LOOKUP_TABLE line");
    std::vector<double> v = c_.values(attribute_count_ * std::size_t(comps), h[2], binary_, "SCALARS " + h[1], hl);
    if(attribute_ == POINT) { arrays_.push_back({h[1], comps, {"", hl}}); array_values_.push_back(std::move(v)); }
  }

  /// Reads past the attribute sections that cannot hold a radius.
  void skip_attribute_values(const std::vector<std::string>& h, long hl)
  {
    const std::string& key = h[0];
    if(key == "LOOKUP_TABLE")
    {
      need(h, hl, 3);
      c_.values(4 * count_arg(h, hl, 2), binary_ ? "unsigned_char" : "float", binary_, "LOOKUP_TABLE", hl);
    }
    else if(key == "COLOR_SCALARS")
    {
      need(h, hl, 3);
      c_.values(attribute_count_ * count_arg(h, hl, 2), binary_ ? "unsigned_char" : "float", binary_, "COLOR_SCALARS", hl);
    }
    else if(key == "TEXTURE_COORDINATES")
    {
      need(h, hl, 4);
      c_.values(attribute_count_ * count_arg(h, hl, 2), h[3], binary_, key, hl);
    }
    else  // VECTORS, NORMALS, TENSORS
    {
      need(h, hl, 3);
      c_.values(attribute_count_ * (key == "TENSORS" ? 9 : 3), h[2], binary_, key, hl);
    }
  }

  void field_section(const std::vector<std::string>& h, long hl)
  {
    need(h, hl, 3);
    const std::size_t n = count_arg(h, hl, 2);
    for(std::size_t a = 0; a < n; ++a)
    {
      long al = 0;
      const std::vector<std::string> ah = c_.line_tokens(al);
      if(ah.size() < 4) throw Read_error(path_, al, "FIELD array needs: name components tuples type");
      const long long comps = std::atoll(ah[1].c_str()), tuples = std::atoll(ah[2].c_str());
      if(comps < 1 || tuples < 0) throw Read_error(path_, al, "bad FIELD array counts");
      std::vector<double> v = c_.values(std::size_t(comps * tuples), ah[3], binary_, "FIELD array " + ah[0], al);
      if(c_.next_is("METADATA")) c_.skip_metadata();
      if(attribute_ == POINT && std::size_t(tuples) == np_)
      {
        arrays_.push_back({ah[0], int(comps), {"", al}});
        array_values_.push_back(std::move(v));
      }
    }
  }

  /// Checks what the whole file must have, keeps the grid's line cells, chooses the radius.
  Vtk_polylines finish(const Read_options& options)
  {
    if(dataset_.empty()) throw Read_error(path_, 0, "no DATASET line");
    if(!have_points_) throw Read_error(path_, 0, "missing Points (no POINTS section)");
    if(dataset_ == "UNSTRUCTURED_GRID")
    {
      if(ugrid_types_.size() != ugrid_cells_.size())
        throw Read_error(path_, 0, "CELL_TYPES has " + std::to_string(ugrid_types_.size()) + " values for " +
                                     std::to_string(ugrid_cells_.size()) + " cells");
      keep_line_cells(ugrid_cells_, ugrid_types_, 0, out_.warnings);
      out_.lines = std::move(ugrid_cells_);
    }
    if(out_.lines.empty()) throw Read_error(path_, 0, "no line cells (no LINES section, or it is empty)");
    const std::size_t chosen = select_radius_array(arrays_, options, path_, {"", point_data_line_}, &out_.warnings);
    out_.radii = std::move(array_values_[chosen]);
    check_radii(out_.radii, 0, arrays_[chosen].name, options, path_, arrays_[chosen].where, out_.warnings);
    return std::move(out_);
  }

  const std::string& path_;
  Legacy_vtk_cursor c_;
  bool binary_ = false;
  Vtk_polylines out_;
  std::vector<Vtk_array_info> arrays_;
  std::vector<std::vector<double>> array_values_;
  std::string dataset_;
  bool have_points_ = false;
  std::size_t np_ = 0;
  std::vector<std::vector<std::size_t>> ugrid_cells_;
  std::vector<int> ugrid_types_;
  Attribute attribute_ = NONE;
  std::size_t attribute_count_ = 0;
  long point_data_line_ = 0;
};

/// Reads the points, line cells and radius of a legacy .vtk file.
inline Vtk_polylines read_vtk_legacy_polylines(const std::string& text, const std::string& path,
                                              const Read_options& options)
{
  return Legacy_vtk_reader(path, text).read(options);
}

} // namespace internal
} // namespace IO
} // namespace CGAL_tubes

#endif // CGAL_TUBES_IO_INTERNAL_VTK_LEGACY_H
