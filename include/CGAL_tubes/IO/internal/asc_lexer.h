// Copyright (c) 2026 CGAL_tubes developers.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_TUBES_IO_INTERNAL_ASC_LEXER_H
#define CGAL_TUBES_IO_INTERNAL_ASC_LEXER_H

// The tokens of a Neurolucida ASC file (an S-expression dialect), with their line and column:
// a file puts many items on one line or one item over many, so errors need both.

#include <CGAL_tubes/IO/Read_error.h>

#include <cstddef>
#include <cstdio>
#include <string>
#include <string_view>

namespace CGAL_tubes {
namespace IO {
namespace internal {

struct ASC_token
{
  enum Kind { end, open, close, spine_open, spine_close, pipe, comma, string, number, word };
  Kind kind = end;
  std::string_view text;  // a string's text without its quotes
  long line = 0, column = 0;
};

/// Splits the text into tokens; `;` starts a comment that runs to the end of the line. Skipped
/// blocks (property lists, markers, spines) are skipped character by character, so that what
/// they hold need not be valid tokens.
class ASC_lexer
{
public:
  ASC_lexer(std::string_view text, const std::string& file) : s_(text), file_(file)
  {
    if(s_.substr(0, 3) == "\xEF\xBB\xBF") pos_ = 3;
  }

  const std::string& file() const { return file_; }

  const ASC_token& peek()
  {
    if(!has_peek_) { peek_ = scan(); has_peek_ = true; }
    return peek_;
  }
  ASC_token next()
  {
    peek();
    has_peek_ = false;
    return peek_;
  }

  [[noreturn]] void fail(const ASC_token& at, const std::string& reason) const
  {
    throw Read_error(file_, at.line, at.column, reason);
  }

  /// Skips to the `)` that closes `open`, already consumed (a `(` or `<(`).
  void skip_balanced(const ASC_token& open)
  {
    long depth = 1;
    if(has_peek_)
    {
      has_peek_ = false;
      if(peek_.kind == ASC_token::open || peek_.kind == ASC_token::spine_open) ++depth;
      if(peek_.kind == ASC_token::close || peek_.kind == ASC_token::spine_close) --depth;
      if(peek_.kind == ASC_token::end) unclosed(open);
    }
    while(depth > 0)
    {
      if(pos_ >= s_.size()) unclosed(open);
      const char c = s_[pos_];
      if(c == '"') { skip_string(); continue; }
      if(c == ';') { skip_comment(); continue; }
      if(c == '(') ++depth;
      if(c == ')') --depth;
      advance();
    }
  }

  /// Skips a spine `<( ... )>` whose `<(` was consumed: to the next `)>`, as MorphIO does.
  void skip_spine(const ASC_token& open)
  {
    has_peek_ = false;  // a peeked token inside the spine is skipped with it
    while(pos_ + 1 < s_.size() && !(s_[pos_] == ')' && s_[pos_ + 1] == '>'))
    {
      if(s_[pos_] == '"') { skip_string(); continue; }
      if(s_[pos_] == ';') { skip_comment(); continue; }
      advance();
    }
    if(pos_ + 1 >= s_.size()) fail(open, "the spine '<(' opened here is never closed by ')>'");
    advance();
    advance();
  }

private:
  [[noreturn]] void unclosed(const ASC_token& open) const
  {
    fail(open, "the '(' opened here is never closed (end of file reached)");
  }
  void advance()
  {
    if(s_[pos_] == '\n') { ++line_; column_ = 1; }
    else ++column_;
    ++pos_;
  }
  void skip_comment()
  {
    while(pos_ < s_.size() && s_[pos_] != '\n') advance();
  }
  void skip_string()
  {
    ASC_token t = here(ASC_token::string);
    advance();
    while(pos_ < s_.size() && s_[pos_] != '"') advance();
    if(pos_ >= s_.size()) fail(t, "the string opened here is never closed by '\"'");
    advance();
  }
  ASC_token here(ASC_token::Kind k) const
  {
    ASC_token t;
    t.kind = k;
    t.line = line_;
    t.column = column_;
    return t;
  }
  static bool is_word_char(char c)
  {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_';
  }
  static bool is_number_char(char c) { return is_word_char(c) || c == '+' || c == '-' || c == '.'; }

  ASC_token run(ASC_token t, bool (*accept)(char))
  {
    const std::size_t b = pos_;
    while(pos_ < s_.size() && accept(s_[pos_])) advance();
    t.text = s_.substr(b, pos_ - b);
    return t;
  }

  ASC_token scan()
  {
    while(pos_ < s_.size())
    {
      const char c = s_[pos_];
      if(c == ';') skip_comment();
      else if(c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f' || c == '\v') advance();
      else break;
    }
    ASC_token t = here(ASC_token::end);
    if(pos_ >= s_.size()) return t;
    const char c = s_[pos_];
    auto single = [&](ASC_token::Kind k) { t.kind = k; t.text = s_.substr(pos_, 1); advance(); return t; };
    if(c == '(') return single(ASC_token::open);
    if(c == '|') return single(ASC_token::pipe);
    if(c == ',') return single(ASC_token::comma);
    if(c == ')')
    {
      if(pos_ + 1 < s_.size() && s_[pos_ + 1] == '>') { advance(); return single(ASC_token::spine_close); }
      return single(ASC_token::close);
    }
    if(c == '<')
    {
      advance();
      while(pos_ < s_.size() && (s_[pos_] == ' ' || s_[pos_] == '\t' || s_[pos_] == '\r')) advance();
      if(pos_ >= s_.size() || s_[pos_] != '(') fail(t, "'<' not followed by '(' (a spine starts with '<(')");
      return single(ASC_token::spine_open);
    }
    if(c == '"')
    {
      t.kind = ASC_token::string;
      const std::size_t b = pos_ + 1;
      skip_string();
      t.text = s_.substr(b, pos_ - 1 - b);
      return t;
    }
    if((c >= '0' && c <= '9') || c == '+' || c == '-' || c == '.')
      return run(here(ASC_token::number), is_number_char);
    if(is_word_char(c)) return run(here(ASC_token::word), is_word_char);
    char shown[8];
    if(c >= 32 && c < 127) std::snprintf(shown, sizeof shown, "'%c'", c);
    else std::snprintf(shown, sizeof shown, "\\x%02X", unsigned(static_cast<unsigned char>(c)));
    fail(t, std::string("unexpected character ") + shown);
  }

  std::string_view s_;
  std::string file_;
  std::size_t pos_ = 0;
  long line_ = 1, column_ = 1;
  bool has_peek_ = false;
  ASC_token peek_;
};

} // namespace internal
} // namespace IO
} // namespace CGAL_tubes

#endif // CGAL_TUBES_IO_INTERNAL_ASC_LEXER_H
