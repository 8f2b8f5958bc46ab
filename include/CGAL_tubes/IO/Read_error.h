// Copyright (c) 2026 CGAL_tubes developers.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_TUBES_IO_READ_ERROR_H
#define CGAL_TUBES_IO_READ_ERROR_H

#include <stdexcept>
#include <string>

namespace CGAL_tubes {
namespace IO {

/*!
  \brief Thrown by every reader on input it refuses.

  `what()` reads `FILE:LINE: REASON` (`FILE:LINE:COLUMN: REASON` for formats whose items are not
  one per line, such as Neurolucida ASC; `FILE: REASON` when no line applies, `FILE: ELEMENT: REASON`
  for XML formats), the form compilers use, so editors can jump to the line.
*/
class Read_error : public std::runtime_error
{
public:
  Read_error(const std::string& file, long line, const std::string& reason)
    : std::runtime_error(compose(file, line, reason)), file_(file), line_(line), reason_(reason)
  {}
  Read_error(const std::string& file, long line, long column, const std::string& reason)
    : std::runtime_error(compose(file, line, reason, column)), file_(file), line_(line), column_(column),
      reason_(reason)
  {}
  Read_error(const std::string& file, const std::string& element, const std::string& reason)
    : std::runtime_error(file + ": " + element + ": " + reason), file_(file), line_(0),
      element_(element), reason_(reason)
  {}

  const std::string& file() const { return file_; }
  /// 1-based line number, 0 when the problem is not tied to one line.
  long line() const { return line_; }
  /// 1-based column (in bytes) when the format gives one, else 0.
  long column() const { return column_; }
  /// XML element (or other location) when the problem is not tied to one line.
  const std::string& element() const { return element_; }
  const std::string& reason() const { return reason_; }

private:
  static std::string compose(const std::string& file, long line, const std::string& reason, long column = 0)
  {
    if(line <= 0) return file + ": " + reason;
    return file + ":" + std::to_string(line) + (column > 0 ? ":" + std::to_string(column) : std::string()) + ": " +
           reason;
  }
  std::string file_;
  long line_;
  long column_ = 0;
  std::string element_;
  std::string reason_;
};

} // namespace IO
} // namespace CGAL_tubes

#endif // CGAL_TUBES_IO_READ_ERROR_H
