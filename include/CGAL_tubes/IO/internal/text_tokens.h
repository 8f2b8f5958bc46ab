// Copyright (c) 2026 CGAL_tubes developers.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_TUBES_IO_INTERNAL_TEXT_TOKENS_H
#define CGAL_TUBES_IO_INTERNAL_TEXT_TOKENS_H

// Line splitting and number parsing shared by the text readers (SWC, VMV, CSV, node/edge).
// Numbers go through std::from_chars: locale-independent (a German locale must not turn
// "1.5" into 1) and strict about trailing garbage ("1.5x" is not a number).

#include <CGAL_tubes/IO/Read_error.h>
#include <CGAL_tubes/IO/Read_options.h>

#include <charconv>
#include <cstdint>
#include <limits>
#include <fstream>
#include <cmath>
#include <istream>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

namespace CGAL_tubes {
namespace IO {
namespace internal {

/// Opens `path` for reading (binary: line ends are handled by the readers), or throws Read_error
/// naming it; `which` says which file of a pair it is.
inline std::ifstream open_for_reading(const std::string& path, const std::string& which = "")
{
  std::ifstream in(path, std::ios::binary);
  if(!in) throw Read_error(path, 0, "cannot open the file for reading" + (which.empty() ? std::string() : " (" + which + ")"));
  return in;
}

/// The caps of Read_options applied while reading one stream, with the bytes read so far.
struct Input_limits
{
  Input_limits(const std::string& file_name, const Read_options& options, bool lines = true)
    : file(file_name), max_bytes(options.max_input_bytes),
      max_line(lines ? options.max_line_length : std::numeric_limits<std::size_t>::max())
  {}
  std::string file;
  std::uint64_t max_bytes;
  std::size_t max_line;
  std::uint64_t bytes = 0;

  [[noreturn]] void too_many_bytes(long line) const
  {
    throw Read_error(file, line, "the input is larger than the limit of " + std::to_string(max_bytes) +
                                   " bytes (Read_options::max_input_bytes, --max-input-bytes)");
  }
  [[noreturn]] void too_long(long line) const
  {
    throw Read_error(file, line, "line longer than the limit of " + std::to_string(max_line) +
                                   " characters (Read_options::max_line_length, --max-line-length): "
                                   "not a text centerline file, or a broken one");
  }
};

/// Refuses an input with more samples than Read_options::max_samples.
[[noreturn]] inline void samples_over_limit(const std::string& file, long line, std::size_t max_samples)
{
  throw Read_error(file, line, "more than " + std::to_string(max_samples) +
                                 " samples, the limit (Read_options::max_samples, --max-samples)");
}

/// Reads the next line, dropping a trailing '\r' (CRLF files) and a UTF-8 byte-order mark on the
/// first line. Counts lines from 1. Returns false at the end of the stream. Refuses a line or an
/// input beyond `limits` as soon as it is reached, so that a stream of endless characters (a
/// broken file, a device) neither hangs nor fills the memory.
inline bool next_line(std::istream& in, std::string& line, long& line_number, Input_limits& limits)
{
  using T = std::char_traits<char>;
  line.clear();
  std::streambuf* sb = in.rdbuf();
  if(sb == nullptr || !in.good()) { in.setstate(std::ios::failbit); return false; }
  bool any = false;
  for(;;)
  {
    const T::int_type c = sb->sbumpc();
    if(T::eq_int_type(c, T::eof()))
    {
      in.setstate(any ? std::ios::eofbit : (std::ios::eofbit | std::ios::failbit));
      if(!any) return false;
      break;
    }
    any = true;
    if(++limits.bytes > limits.max_bytes) limits.too_many_bytes(line_number + 1);
    if(T::to_char_type(c) == '\n') break;
    if(line.size() >= limits.max_line) limits.too_long(line_number + 1);
    line.push_back(T::to_char_type(c));
  }
  ++line_number;
  if(!line.empty() && line.back() == '\r') line.pop_back();
  if(line_number == 1 && line.size() >= 3 && line.compare(0, 3, "\xEF\xBB\xBF") == 0) line.erase(0, 3);
  return true;
}

/// The whole stream as bytes, refused beyond `limits` (bytes, and line length unless disabled),
/// in 64 KiB chunks so that the cap is checked before the memory is taken.
inline std::string read_all_bytes(std::istream& in, Input_limits& limits)
{
  std::string out;
  std::streambuf* sb = in.rdbuf();
  if(sb == nullptr) return out;
  char chunk[1 << 16];
  long line = 1;
  std::size_t since_newline = 0;
  for(;;)
  {
    const std::streamsize n = sb->sgetn(chunk, sizeof chunk);
    if(n <= 0) break;
    limits.bytes += std::uint64_t(n);
    if(limits.bytes > limits.max_bytes) limits.too_many_bytes(0);
    for(std::streamsize k = 0; k < n; ++k)
    {
      if(chunk[k] == '\n') { ++line; since_newline = 0; }
      else if(++since_newline > limits.max_line) limits.too_long(line);
    }
    out.append(chunk, std::size_t(n));
  }
  return out;
}

inline bool is_blank(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }

/// Removes leading and trailing blanks.
inline std::string_view trim(std::string_view s)
{
  while(!s.empty() && is_blank(s.front())) s.remove_prefix(1);
  while(!s.empty() && is_blank(s.back())) s.remove_suffix(1);
  return s;
}

/// Splits on runs of blanks (spaces, tabs).
inline void split_blanks(std::string_view s, std::vector<std::string_view>& out)
{
  out.clear();
  std::size_t i = 0;
  while(i < s.size())
  {
    while(i < s.size() && is_blank(s[i])) ++i;
    const std::size_t b = i;
    while(i < s.size() && !is_blank(s[i])) ++i;
    if(i > b) out.push_back(s.substr(b, i - b));
  }
}

/// Splits on one separator character; each field is trimmed and loses enclosing double quotes.
/// @todo quoted fields holding the separator are not supported (no known vessel CSV has them).
inline void split_on(std::string_view s, char separator, std::vector<std::string_view>& out)
{
  out.clear();
  std::size_t b = 0;
  for(std::size_t i = 0; i <= s.size(); ++i)
  {
    if(i < s.size() && s[i] != separator) continue;
    std::string_view f = trim(s.substr(b, i - b));
    if(f.size() >= 2 && f.front() == '"' && f.back() == '"') f = trim(f.substr(1, f.size() - 2));
    out.push_back(f);
    b = i + 1;
  }
}

enum class Number_status { ok, not_a_number, not_finite, not_an_integer };

/// Parses a whole token as a double (a leading '+' is accepted).
inline Number_status parse_double(std::string_view s, double& value)
{
  if(!s.empty() && s.front() == '+') s.remove_prefix(1);
  if(s.empty()) return Number_status::not_a_number;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), value);
  if(r.ec == std::errc::result_out_of_range) return Number_status::not_finite;
  if(r.ec != std::errc() || r.ptr != s.data() + s.size()) return Number_status::not_a_number;
  return std::isfinite(value) ? Number_status::ok : Number_status::not_finite;
}

/// Parses a whole token as an integer; an integral decimal ("3.0", written by some tools for
/// ids and types) is accepted too.
inline Number_status parse_integer(std::string_view s, long long& value)
{
  if(!s.empty() && s.front() == '+') s.remove_prefix(1);
  if(s.empty()) return Number_status::not_a_number;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), value);
  if(r.ec == std::errc() && r.ptr == s.data() + s.size()) return Number_status::ok;
  double d = 0;
  const Number_status st = parse_double(s, d);
  if(st != Number_status::ok) return st;
  if(d != std::floor(d) || std::abs(d) > 9.0e15) return Number_status::not_an_integer;
  value = static_cast<long long>(d);
  return Number_status::ok;
}

/// `text` for a message: at most `max` bytes, control and non-ASCII bytes as \xNN, so that a
/// binary file gives a readable message and never a megabyte one.
inline std::string printable(std::string_view text, std::size_t max = 40)
{
  static const char* hex = "0123456789abcdef";
  std::string out;
  for(std::size_t i = 0; i < text.size() && i < max; ++i)
  {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    if(c >= 32 && c < 127) out.push_back(char(c));
    else { out += "\\x"; out.push_back(hex[c >> 4]); out.push_back(hex[c & 15]); }
  }
  if(text.size() > max) out += "...";
  return out;
}

/// The reason a field failed to parse, naming the field and quoting its text.
inline std::string number_error(Number_status st, const std::string& field, std::string_view text)
{
  const std::string quoted = "'" + printable(text) + "'";
  switch(st)
  {
    case Number_status::not_finite: return field + " is not a finite number: " + quoted;
    case Number_status::not_an_integer: return field + " is not an integer: " + quoted;
    default: return field + " is not a number: " + quoted;
  }
}

/// Parses a double or throws a Read_error naming the file, line and field.
inline double read_double(std::string_view text, const std::string& field, const std::string& file,
                          long line)
{
  double v = 0;
  const Number_status st = parse_double(text, v);
  if(st != Number_status::ok) throw Read_error(file, line, number_error(st, field, text));
  return v;
}

/// Parses an integer or throws a Read_error naming the file, line and field.
inline long long read_integer(std::string_view text, const std::string& field, const std::string& file,
                              long line)
{
  long long v = 0;
  const Number_status st = parse_integer(text, v);
  if(st != Number_status::ok) throw Read_error(file, line, number_error(st, field, text));
  return v;
}

/// Lower-cases and drops '_', ' ', '-', '.' so that "pos_x", "Pos X" and "posx" compare equal.
inline std::string normalized_name(std::string_view s)
{
  std::string out;
  for(char c : s)
  {
    if(c == '_' || c == ' ' || c == '-' || c == '.' || c == '"') continue;
    out.push_back((c >= 'A' && c <= 'Z') ? char(c - 'A' + 'a') : c);
  }
  return out;
}

} // namespace internal
} // namespace IO
} // namespace CGAL_tubes

#endif // CGAL_TUBES_IO_INTERNAL_TEXT_TOKENS_H
