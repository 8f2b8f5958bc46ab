// Copyright (c) 2026 CGAL_tubes developers.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_TUBES_IO_INTERNAL_BASE64_H
#define CGAL_TUBES_IO_INTERNAL_BASE64_H

// RFC 4648 base64 decoding as the VTK XML formats use it (binary inline data and
// `<AppendedData encoding="base64">`). VTK encodes a compressed array's header and its data as two
// separately padded streams, so decoding works on a character range and reports errors instead of
// guessing.

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

namespace CGAL_tubes {
namespace IO {
namespace internal {

/// Thrown by `base64_decode` with a reason; the readers turn it into a `Read_error` with a location.
struct Base64_error : std::runtime_error
{
  using std::runtime_error::runtime_error;
};

/// Removes the white space VTK writers put around (never inside) the encoded text.
inline std::string strip_whitespace(const std::string& s)
{
  std::string out;
  out.reserve(s.size());
  for(char c : s)
    if(c != ' ' && c != '\n' && c != '\r' && c != '\t') out.push_back(c);
  return out;
}

/// The number of base64 characters encoding `bytes` bytes with padding.
inline std::size_t base64_length(std::size_t bytes) { return 4 * ((bytes + 2) / 3); }

inline int base64_value(char c)
{
  if(c >= 'A' && c <= 'Z') return c - 'A';
  if(c >= 'a' && c <= 'z') return c - 'a' + 26;
  if(c >= '0' && c <= '9') return c - '0' + 52;
  if(c == '+') return 62;
  if(c == '/') return 63;
  return -1;
}

/*!
  Decodes `count` characters of `text` from `first` (no white space; a multiple of 4 characters,
  '=' padding only in the last group). Throws `Base64_error` on a bad character or length.
*/
inline std::string base64_decode(const std::string& text, std::size_t first, std::size_t count)
{
  if(first > text.size() || count > text.size() - first)
    throw Base64_error("base64 data ends early (" + std::to_string(text.size() - std::min(first, text.size())) +
                       " characters left, " + std::to_string(count) + " needed)");
  if(count % 4 != 0)
    throw Base64_error("base64 data length " + std::to_string(count) + " is not a multiple of 4");
  std::string out;
  out.reserve(count / 4 * 3);
  for(std::size_t i = first; i < first + count; i += 4)
  {
    int v[4];
    int pad = 0;
    for(int k = 0; k < 4; ++k)
    {
      const char c = text[i + k];
      if(c == '=' && i + 4 == first + count && k >= 2) { v[k] = 0; ++pad; continue; }
      if(pad > 0 || (v[k] = base64_value(c)) < 0)
        throw Base64_error(std::string("bad base64 character '") + (c >= 32 && c < 127 ? std::string(1, c) : "\\x" + std::to_string(int(static_cast<unsigned char>(c)))) +
                           "' at position " + std::to_string(i + k));
    }
    const std::uint32_t w = (std::uint32_t(v[0]) << 18) | (std::uint32_t(v[1]) << 12) |
                            (std::uint32_t(v[2]) << 6) | std::uint32_t(v[3]);
    out.push_back(char((w >> 16) & 0xff));
    if(pad < 2) out.push_back(char((w >> 8) & 0xff));
    if(pad < 1) out.push_back(char(w & 0xff));
  }
  return out;
}

/// Decodes a whole string (white space removed first).
inline std::string base64_decode(const std::string& text)
{
  const std::string s = strip_whitespace(text);
  return base64_decode(s, 0, s.size());
}

} // namespace internal
} // namespace IO
} // namespace CGAL_tubes

#endif // CGAL_TUBES_IO_INTERNAL_BASE64_H
