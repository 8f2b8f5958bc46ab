// Copyright (c) 2026 CGAL_tubes developers.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_TUBES_IO_WRITE_ERROR_H
#define CGAL_TUBES_IO_WRITE_ERROR_H

#include <stdexcept>
#include <string>

namespace CGAL_tubes {
namespace IO {

/*!
  \brief Thrown by every writer when it refuses its input or cannot write the file.

  `what()` reads `FILE: REASON`, the form `Read_error` uses. When a writer throws, the target file
  is untouched: writers build the output in a temporary file and move it over the target only
  after a complete write.
*/
class Write_error : public std::runtime_error
{
public:
  Write_error(const std::string& file, const std::string& reason)
    : std::runtime_error(file + ": " + reason), file_(file), reason_(reason)
  {}

  const std::string& file() const { return file_; }
  const std::string& reason() const { return reason_; }

private:
  std::string file_;
  std::string reason_;
};

} // namespace IO
} // namespace CGAL_tubes

#endif // CGAL_TUBES_IO_WRITE_ERROR_H
