// Copyright (c) 2026 CGAL_tubes developers.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_TUBES_INTERNAL_JSON_H
#define CGAL_TUBES_INTERNAL_JSON_H

// A tiny JSON writer so that reports (validation, accuracy, ...) print machine-readable output
// without another dependency (DESIGN section 6: "a report object ... printable as JSON").

#include <cmath>
#include <cstdio>
#include <cstddef>
#include <ostream>
#include <string>
#include <type_traits>
#include <vector>

#if defined(__has_include)
#if __has_include(<charconv>)
#include <charconv>
#endif
#endif

namespace CGAL_tubes {
namespace internal {

/// Writes `s` as a JSON string literal (quotes included), escaping quotes, backslashes and controls.
inline void write_json_string(std::ostream& os, const std::string& s)
{
  os << '"';
  for(const char ch : s)
  {
    const unsigned char c = static_cast<unsigned char>(ch);
    switch(c)
    {
      case '"': os << "\\\""; break;
      case '\\': os << "\\\\"; break;
      case '\b': os << "\\b"; break;
      case '\f': os << "\\f"; break;
      case '\n': os << "\\n"; break;
      case '\r': os << "\\r"; break;
      case '\t': os << "\\t"; break;
      default:
        if(c < 0x20)
        {
          char buf[8];
          std::snprintf(buf, sizeof(buf), "\\u%04x", unsigned(c));
          os << buf;
        }
        else os << ch; // UTF-8 bytes pass through unchanged (valid JSON)
    }
  }
  os << '"';
}

/// Writes a number in the shortest form that reads back exactly; NaN and infinities become `null`.
inline void write_json_number(std::ostream& os, double x)
{
  if(!std::isfinite(x)) { os << "null"; return; }
#if defined(__cpp_lib_to_chars) && __cpp_lib_to_chars >= 201611L
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof(buf), x);
  os.write(buf, r.ptr - buf);
#else
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.17g", x);
  os << buf;
#endif
}

/*
  Streaming writer: tracks commas and indentation. `step` spaces per nesting level (0 = one line);
  `base` spaces are prefixed to every line after the first, so a document can be embedded in an
  enclosing one that is already indented.
*/
class Json_writer
{
public:
  explicit Json_writer(std::ostream& os, int base = 0, int step = 2) : os_(os), base_(base), step_(step) {}

  void begin_object() { open('{'); }
  void end_object() { close('}'); }
  void begin_array() { open('['); }
  void end_array() { close(']'); }

  void key(const std::string& k)
  {
    separator();
    write_json_string(os_, k);
    os_ << (step_ > 0 ? ": " : ":");
    after_key_ = true;
  }

  void value(bool b) { separator(); os_ << (b ? "true" : "false"); }
  void value(double x) { separator(); write_json_number(os_, x); }
  void value(float x) { value(double(x)); }
  void value(const std::string& s) { separator(); write_json_string(os_, s); }
  void value(const char* s) { value(std::string(s)); }
  void null() { separator(); os_ << "null"; }
  template <typename Int, typename = std::enable_if_t<std::is_integral<Int>::value && !std::is_same<Int, bool>::value>>
  void value(Int i) { separator(); os_ << i; }
  template <typename T>
  void value(const std::vector<T>& v)
  {
    begin_array();
    for(const T& x : v) value(x);
    end_array();
  }

  template <typename T>
  void member(const std::string& k, const T& v) { key(k); value(v); }

private:
  std::ostream& os_;
  int base_, step_;
  std::vector<bool> first_; // per open container: no element written yet
  bool after_key_ = false;

  void newline()
  {
    if(step_ <= 0) return;
    os_ << '\n' << std::string(std::size_t(base_ + step_ * int(first_.size())), ' ');
  }
  void separator()
  {
    if(after_key_) { after_key_ = false; return; }
    if(first_.empty()) return;
    if(!first_.back()) os_ << ',';
    first_.back() = false;
    newline();
  }
  void open(char c)
  {
    separator();
    os_ << c;
    first_.push_back(true);
  }
  void close(char c)
  {
    const bool empty = first_.back();
    first_.pop_back();
    if(!empty) newline();
    os_ << c;
  }
};

} // namespace internal
} // namespace CGAL_tubes

#endif // CGAL_TUBES_INTERNAL_JSON_H
