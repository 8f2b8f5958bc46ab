// Copyright (c) 2026 CGAL_tubes developers.
// SPDX-License-Identifier: GPL-3.0-or-later
// What several test files need besides the fixtures: a temporary folder removed at the end, and
// reading a whole file. One copy, so that every test cleans up the same way.
#ifndef CGAL_TUBES_TEST_UTILITIES_H
#define CGAL_TUBES_TEST_UTILITIES_H

#include <stdlib.h> // mkdtemp (POSIX)

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <system_error>
#include <vector>

namespace test_utilities {

/*! \brief Creates a fresh folder under the system's temporary directory and removes it, with
    everything in it, when destroyed. mkdtemp makes the name unique across concurrent test runs. */
class Temp_dir
{
public:
  explicit Temp_dir(const std::string& tag = "test")
  {
    std::string name = (std::filesystem::temp_directory_path() / ("cgal_tubes_" + tag + "_XXXXXX")).string();
    if(::mkdtemp(name.data()) == nullptr) throw std::runtime_error("mkdtemp failed for " + name);
    path_ = name;
  }
  ~Temp_dir()
  {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  Temp_dir(const Temp_dir&) = delete;
  Temp_dir& operator=(const Temp_dir&) = delete;

  const std::filesystem::path& path() const { return path_; }
  /// The path of `name` inside the folder (the file need not exist).
  std::string file(const std::string& name) const { return (path_ / name).string(); }
  std::string operator/(const std::string& name) const { return file(name); }
  /// Writes `text` (bytes as they are) to `name` inside the folder and returns its path.
  std::string write(const std::string& name, const std::string& text) const
  {
    std::ofstream(path_ / name, std::ios::binary) << text;
    return file(name);
  }
  /// The names of the folder's entries, sorted.
  std::vector<std::string> listing() const
  {
    std::vector<std::string> names;
    for(const auto& e : std::filesystem::directory_iterator(path_)) names.push_back(e.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
  }

private:
  std::filesystem::path path_;
};

/// Returns the whole content of a file ("" when it cannot be read).
inline std::string read_file(const std::string& path)
{
  std::ifstream in(path, std::ios::binary);
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

} // namespace test_utilities

#endif // CGAL_TUBES_TEST_UTILITIES_H
