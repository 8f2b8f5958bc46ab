// Copyright (c) 2026 CGAL_tubes developers.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_TUBES_IO_INTERNAL_METAIMAGE_IO_H
#define CGAL_TUBES_IO_INTERNAL_METAIMAGE_IO_H

// MetaImage (.mha, .mhd) by hand: Debian has no MetaIO library outside the whole of ITK, and the
// format is a `Key = Value` text header followed (or accompanied) by raw or zlib-deflated samples.
// The keys and their meaning follow ITK's MetaIO (metaImage.cxx, metaObject.cxx); the samples are
// inflated by zlib.

#include <CGAL_tubes/IO/Read_error.h>
#include <CGAL_tubes/IO/Volume_write_options.h>
#include <CGAL_tubes/IO/Write_error.h>
#include <CGAL_tubes/IO/internal/volume_common.h>
#include <CGAL_tubes/Volume_image.h>

#include <zlib.h>

#include <algorithm>
#include <cctype>
#include <cstdint>
#include <string_view>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <locale>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace CGAL_tubes {
namespace IO {
namespace internal {

struct MetaImage_header
{
  std::map<std::string, std::string> keys;
  std::map<std::string, long> lines;
  std::size_t data_offset = 0; // of LOCAL data, in the header file
};

inline std::string trim(const std::string& s)
{
  const auto b = s.find_first_not_of(" \t\r");
  if(b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t\r") - b + 1);
}

/// Reads `Key = Value` lines up to and including `ElementDataFile` (the last key by the format's rule).
inline MetaImage_header parse_metaimage_header(const std::string& path, const std::string& bytes)
{
  MetaImage_header h;
  std::size_t pos = 0;
  long line = 0;
  while(pos < bytes.size())
  {
    const std::size_t end = bytes.find('\n', pos);
    const std::string text = bytes.substr(pos, end == std::string::npos ? std::string::npos : end - pos);
    ++line;
    pos = end == std::string::npos ? bytes.size() : end + 1;
    if(trim(text).empty()) continue;
    const auto eq = text.find('=');
    if(eq == std::string::npos || line > 200)
      throw Read_error(path, line, "not a MetaImage header line (expected 'Key = Value'): '" + printable(trim(text), 60) + "'");
    const std::string key = trim(text.substr(0, eq));
    if(!std::all_of(key.begin(), key.end(), [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == ' '; }))
      throw Read_error(path, line, "not a MetaImage header key: '" + printable(key) + "' (letters, digits and '_' expected)");
    if(key.empty()) throw Read_error(path, line, "a header line without a key: '" + printable(trim(text), 60) + "'");
    if(h.keys.count(key))
      throw Read_error(path, line, "header key " + printable(key) + ": given twice (first on line " + std::to_string(h.lines.at(key)) + ")");
    h.keys[key] = trim(text.substr(eq + 1));
    h.lines[key] = line;
    if(key == "ElementDataFile")
    {
      h.data_offset = pos;
      return h;
    }
  }
  throw Read_error(path, line, "header key ElementDataFile: missing (the header must end with it)");
}

inline std::vector<double> metaimage_numbers(const std::string& path, const MetaImage_header& h, const std::string& key,
                                             std::size_t count)
{
  // Token by token: a stream stops silently at a number it cannot hold (10^7 digits, 1e400).
  std::vector<std::string_view> tokens;
  split_blanks(h.keys.at(key), tokens);
  std::vector<double> v;
  bool ok = tokens.size() == count;
  for(std::size_t i = 0; ok && i < tokens.size(); ++i)
  {
    double x = 0;
    ok = parse_double(tokens[i], x) == Number_status::ok;
    v.push_back(x);
  }
  if(!ok)
    throw Read_error(path, h.lines.at(key), "header key " + key + ": expected " + std::to_string(count) +
                                              " finite numbers, got '" + printable(h.keys.at(key), 80) + "'");
  return v;
}

inline bool metaimage_bool(const std::string& path, const MetaImage_header& h, const std::string& key, bool def)
{
  const auto it = h.keys.find(key);
  if(it == h.keys.end()) return def;
  const std::string v = lower_case(it->second);
  if(v == "true" || v == "1") return true;
  if(v == "false" || v == "0") return false;
  throw Read_error(path, h.lines.at(key), "header key " + key + ": expected True or False, got '" + printable(it->second) + "'");
}

/// The Volume_image pixel type of a MetaIO element type, "" when we do not read it.
inline std::string pixel_type_of_met(const std::string& met)
{
  static const std::map<std::string, std::string> types = {
    {"MET_CHAR", "int8"},     {"MET_UCHAR", "uint8"},   {"MET_SHORT", "int16"},        {"MET_USHORT", "uint16"},
    {"MET_INT", "int32"},     {"MET_UINT", "uint32"},   {"MET_LONG", "int32"},         {"MET_ULONG", "uint32"},
    {"MET_LONG_LONG", "int64"}, {"MET_ULONG_LONG", "uint64"}, {"MET_FLOAT", "float32"}, {"MET_DOUBLE", "float64"}};
  const auto it = types.find(met);
  return it == types.end() ? "" : it->second;
}

inline std::string met_of_pixel_type(const std::string& t)
{
  static const std::map<std::string, std::string> types = {
    {"int8", "MET_CHAR"}, {"uint8", "MET_UCHAR"}, {"int16", "MET_SHORT"}, {"uint16", "MET_USHORT"},
    {"int32", "MET_INT"}, {"uint32", "MET_UINT"}, {"float32", "MET_FLOAT"}, {"float64", "MET_DOUBLE"}};
  const auto it = types.find(t);
  return it == types.end() ? "" : it->second;
}

/// Inflates a zlib or gzip stream into exactly `expected` bytes.
inline std::string inflate_exactly(const std::string& path, const std::string& in, std::size_t expected)
{
  std::string out(expected, '\0');
  z_stream zs{};
  if(inflateInit2(&zs, 15 + 32) != Z_OK) throw Read_error(path, 0, "zlib: cannot initialise inflate");
  zs.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(in.data()));
  std::size_t in_left = in.size(), out_done = 0;
  int rc = Z_OK;
  // zlib counts in uInt: feed and drain in chunks so that volumes over 4 GB work.
  const std::size_t chunk = std::size_t(1) << 30;
  while(rc == Z_OK && out_done < expected)
  {
    if(zs.avail_in == 0 && in_left > 0)
    {
      zs.avail_in = uInt(std::min(in_left, chunk));
      in_left -= zs.avail_in;
    }
    zs.next_out = reinterpret_cast<Bytef*>(&out[out_done]);
    zs.avail_out = uInt(std::min(expected - out_done, chunk));
    const uInt before = zs.avail_out;
    rc = inflate(&zs, Z_NO_FLUSH);
    out_done += before - zs.avail_out;
    if(rc == Z_BUF_ERROR && zs.avail_in == 0 && in_left == 0) break;
  }
  const std::string message = zs.msg ? zs.msg : "";
  inflateEnd(&zs);
  if(rc == Z_DATA_ERROR || rc == Z_NEED_DICT || rc == Z_MEM_ERROR || rc == Z_STREAM_ERROR)
    throw Read_error(path, 0, "corrupt compressed data (zlib: " + (message.empty() ? std::to_string(rc) : message) + ")");
  if(out_done < expected)
    throw Read_error(path, 0, "truncated compressed data: it inflates to " + std::to_string(out_done) + " bytes, " +
                                std::to_string(expected) + " expected");
  return out;
}

inline std::string read_whole_file(const std::string& path, const std::string& for_file)
{
  std::ifstream is(path, std::ios::binary);
  if(!is) throw Read_error(for_file, 0, "cannot open the data file " + path);
  return std::string(std::istreambuf_iterator<char>(is), std::istreambuf_iterator<char>());
}

/// The size, spacing, origin and direction of a MetaImage header.
inline void metaimage_geometry(const std::string& path, const MetaImage_header& h, Volume_image& v)
{
  for(const char* k : {"NDims", "DimSize", "ElementType"})
    if(!h.keys.count(k)) throw Read_error(path, 0, std::string("header key ") + k + ": missing");
  const auto nd = metaimage_numbers(path, h, "NDims", 1);
  const int n = nd[0] == 2 ? 2 : nd[0] == 3 ? 3 : 0; // compared first: int(1e300) is undefined
  if(n == 0)
    throw Read_error(path, h.lines.at("NDims"), "header key NDims: " + printable(h.keys.at("NDims")) + " (only 2-D and 3-D images are read)");
  const auto dims = metaimage_numbers(path, h, "DimSize", n);
  for(int a = 0; a < 3; ++a)
  {
    const double d = a < n ? dims[a] : 1;
    if(!(d >= 1) || d != std::floor(d) || d > 9007199254740992.0) // 2^53: beyond, not an integer a double holds
      throw Read_error(path, h.lines.at("DimSize"), "header key DimSize: '" + printable(h.keys.at("DimSize"), 80) + "' (positive integers expected)");
    v.size[a] = std::size_t(d);
  }
  const char* spacing_key = h.keys.count("ElementSpacing") ? "ElementSpacing" : h.keys.count("ElementSize") ? "ElementSize" : nullptr;
  if(spacing_key)
  {
    const auto s = metaimage_numbers(path, h, spacing_key, n);
    for(int a = 0; a < n; ++a)
    {
      if(!(s[a] > 0) || !std::isfinite(s[a]))
        throw Read_error(path, h.lines.at(spacing_key), std::string("header key ") + spacing_key + ": spacing must be positive and finite");
      v.spacing[a] = s[a];
    }
  }
  for(const char* k : {"Offset", "Origin", "Position"})
    if(h.keys.count(k))
    {
      const auto o = metaimage_numbers(path, h, k, n);
      for(int a = 0; a < n; ++a)
      {
        if(!std::isfinite(o[a])) throw Read_error(path, h.lines.at(k), std::string("header key ") + k + ": the origin is not finite");
        v.origin[a] = o[a];
      }
      break;
    }
  for(const char* k : {"TransformMatrix", "Rotation", "Orientation"})
    if(h.keys.count(k))
    {
      // MetaIO stores the direction of index axis c as the c-th run of n numbers (ITK's
      // MetaImageIO: SetDirection(c, matrix[c * n .. c * n + n - 1])), i.e. column by column.
      const auto m = metaimage_numbers(path, h, k, std::size_t(n * n));
      for(int c = 0; c < n; ++c)
        for(int r = 0; r < n; ++r) v.direction[r][c] = m[std::size_t(c * n + r)];
      check_volume_geometry(path, std::string("header key ") + k, v);
      break;
    }
  v.space = "LPS";
}

/// The stored bytes of a MetaImage's samples, decompressed: exactly `bytes` of them.
inline std::string metaimage_samples(const std::string& path, const std::string& file, const MetaImage_header& h,
                                     std::size_t bytes)
{
  const std::string data_file = h.keys.at("ElementDataFile");
  const long data_line = h.lines.at("ElementDataFile");
  const bool compressed = metaimage_bool(path, h, "CompressedData", false);
  std::string raw;
  if(data_file == "LOCAL")
    raw = file.substr(h.data_offset);
  else
  {
    if(data_file.find('%') != std::string::npos || lower_case(data_file).rfind("list", 0) == 0 || data_file.empty())
      throw Read_error(path, data_line, "header key ElementDataFile: '" + data_file +
                                          "' (a list or pattern of slice files is not supported; LOCAL or one file)");
    // The data file lies beside the header or below it: a header must not make us read any file
    // of the machine ("/etc/shadow", "../../x").
    const std::filesystem::path relative(data_file);
    bool outside = relative.is_absolute();
    for(const auto& part : relative) outside = outside || part == "..";
    if(outside)
      throw Read_error(path, data_line, "header key ElementDataFile: '" + printable(data_file, 80) +
                                          "' lies outside the header's folder (a file beside the header or below it is read)");
    const std::filesystem::path p = std::filesystem::path(path).parent_path() / relative;
    std::error_code ec;
    if(!std::filesystem::is_regular_file(p, ec))
      throw Read_error(path, data_line, "header key ElementDataFile: the data file '" + printable(data_file, 80) +
                                          "' is missing or not a regular file");
    raw = read_whole_file(p.string(), path);
    if(!compressed && h.keys.count("HeaderSize"))
    {
      const double header_size = metaimage_numbers(path, h, "HeaderSize", 1)[0];
      if(!(header_size >= -1) || header_size != std::floor(header_size) || header_size > double(raw.size()))
        throw Read_error(path, h.lines.at("HeaderSize"), "header key HeaderSize: " + printable(h.keys.at("HeaderSize")) +
                                                           " (-1, 0, or a byte count within the " +
                                                           std::to_string(raw.size()) + "-byte data file expected)");
      const long skip = long(header_size);
      if(skip == -1) raw = raw.size() >= bytes ? raw.substr(raw.size() - bytes) : raw;
      else if(skip > 0) raw = std::size_t(skip) <= raw.size() ? raw.substr(std::size_t(skip)) : std::string();
    }
  }
  if(compressed)
  {
    if(h.keys.count("CompressedDataSize"))
    {
      const double declared = metaimage_numbers(path, h, "CompressedDataSize", 1)[0];
      if(!(declared >= 1) || declared != std::floor(declared))
        throw Read_error(path, h.lines.at("CompressedDataSize"), "header key CompressedDataSize: " +
                                                                   printable(h.keys.at("CompressedDataSize")) + " (a positive byte count expected)");
      if(declared > double(raw.size()))
        throw Read_error(path, 0, "truncated compressed data: CompressedDataSize = " + printable(h.keys.at("CompressedDataSize")) +
                                    ", " + std::to_string(raw.size()) + " bytes present");
      raw.resize(std::size_t(declared));
    }
    // deflate compresses at most 1032:1: a header asking for more than that from the bytes
    // present is refused before the output is allocated.
    if(bytes / 1032 > raw.size() + 64)
      throw Read_error(path, data_line, "header keys DimSize, ElementType: " + std::to_string(bytes) +
                                          " bytes of samples cannot come from " + std::to_string(raw.size()) + " compressed bytes");
    return inflate_exactly(path, raw, bytes);
  }
  if(raw.size() < bytes)
    throw Read_error(path, 0, "truncated data: " + std::to_string(raw.size()) + " bytes of samples, " +
                                std::to_string(bytes) + " expected");
  raw.resize(bytes);
  return raw;
}

inline Volume_image read_metaimage(const std::string& path)
{
  check_volume_file(path);
  const std::string file = read_whole_file(path, path);
  const MetaImage_header h = parse_metaimage_header(path, file);
  Volume_image v;
  v.source = path;
  if(h.keys.count("ObjectType") && lower_case(h.keys.at("ObjectType")) != "image")
    throw Read_error(path, h.lines.at("ObjectType"), "header key ObjectType: '" + printable(h.keys.at("ObjectType")) + "' (Image expected)");
  metaimage_geometry(path, h, v);
  const std::string met = h.keys.at("ElementType");
  v.pixel_type = pixel_type_of_met(met);
  if(v.pixel_type.empty())
    throw Read_error(path, h.lines.at("ElementType"), "header key ElementType: unsupported pixel type '" + printable(met) +
                                                        "' (MET_CHAR, MET_UCHAR, ..., MET_FLOAT, MET_DOUBLE scalars are read)");
  if(h.keys.count("ElementNumberOfChannels") && metaimage_numbers(path, h, "ElementNumberOfChannels", 1)[0] != 1)
    throw Read_error(path, h.lines.at("ElementNumberOfChannels"), "header key ElementNumberOfChannels: " +
                                                                    printable(h.keys.at("ElementNumberOfChannels")) +
                                                                    " (vector or RGB images are not supported; one channel)");
  if(!metaimage_bool(path, h, "BinaryData", true))
    throw Read_error(path, h.lines.count("BinaryData") ? h.lines.at("BinaryData") : 0,
                     "header key BinaryData: False (ASCII samples are not supported)");
  const bool msb = metaimage_bool(path, h, "BinaryDataByteOrderMSB", metaimage_bool(path, h, "ElementByteOrderMSB", false));
  const std::uint16_t probe = 1;
  const bool little_endian_machine = *reinterpret_cast<const unsigned char*>(&probe) == 1;
  const std::uintmax_t byte_count = checked_byte_count(path, h.lines.at("DimSize"), "header key DimSize",
                                                       v.size, pixel_type_size(v.pixel_type));
  if(byte_count > std::uintmax_t(std::numeric_limits<std::size_t>::max() / 2))
    throw Read_error(path, h.lines.at("DimSize"), "header key DimSize: too many voxels for this machine");
  const std::size_t n = v.voxel_count();
  const std::string bytes = metaimage_samples(path, file, h, std::size_t(byte_count));
  samples_to_float(v.pixel_type, bytes.data(), n, msb == little_endian_machine, v.values);
  return v;
}

inline std::string format_numbers(const double* x, std::size_t n)
{
  std::ostringstream os;
  os.imbue(std::locale::classic());
  os.precision(std::numeric_limits<double>::max_digits10);
  for(std::size_t i = 0; i < n; ++i) os << (i ? " " : "") << x[i];
  return os.str();
}

inline std::string deflate_all(const std::string& path, const std::vector<unsigned char>& in)
{
  uLongf size = compressBound(uLong(in.size()));
  std::string out(size, '\0');
  if(compress2(reinterpret_cast<Bytef*>(&out[0]), &size, in.data(), uLong(in.size()), Z_DEFAULT_COMPRESSION) != Z_OK)
    throw Write_error(path, "zlib: compression failed");
  out.resize(size);
  return out;
}

/// Writes `.mha` (samples after the header) or `.mhd` (samples in `<base>.raw` / `<base>.zraw`),
/// in ITK's key order, with the world frame converted to LPS (what ITK assumes).
inline void write_metaimage(const std::string& path, const Volume_image& volume, const Volume_write_options& options)
{
  check_writable(volume, path);
  const Volume_image v = in_frame(volume, "LPS");
  const std::string type = pixel_type_to_write(v);
  const std::string met = met_of_pixel_type(type);
  if(met.empty()) throw Write_error(path, "MetaImage: cannot write pixel type " + type);
  const std::vector<unsigned char> samples = samples_of(v, type, path);
  const std::string data = options.compress ? deflate_all(path, samples) : std::string(samples.begin(), samples.end());
  const bool local = ends_with(lower_case(path), ".mha");
  const std::string stem = std::filesystem::path(path).stem().string();
  const std::string data_name = stem + (options.compress ? ".zraw" : ".raw");

  const std::uint16_t probe = 1;
  const bool little_endian_machine = *reinterpret_cast<const unsigned char*>(&probe) == 1;
  double matrix[9];
  for(int c = 0; c < 3; ++c)
    for(int r = 0; r < 3; ++r) matrix[c * 3 + r] = v.direction[r][c];
  const double dims[3] = {double(v.size[0]), double(v.size[1]), double(v.size[2])};
  std::ostringstream h;
  h << "ObjectType = Image\nNDims = 3\nBinaryData = True\nBinaryDataByteOrderMSB = "
    << (little_endian_machine ? "False" : "True") << "\nCompressedData = " << (options.compress ? "True" : "False") << "\n";
  if(options.compress) h << "CompressedDataSize = " << data.size() << "\n";
  h << "TransformMatrix = " << format_numbers(matrix, 9) << "\nOffset = " << format_numbers(v.origin.data(), 3)
    << "\nElementSpacing = " << format_numbers(v.spacing.data(), 3) << "\nDimSize = " << format_numbers(dims, 3)
    << "\nElementType = " << met << "\nElementDataFile = " << (local ? "LOCAL" : data_name) << "\n";

  Staged_write staging(path);
  const auto put = [&](const std::string& file, const std::string& a, const std::string& b) {
    std::ofstream os(file, std::ios::binary);
    os << a << b;
    os.close();
    if(!os) throw Write_error(path, "write failed (disk full?)");
  };
  if(local)
    put(staging.staged_target(), h.str(), data);
  else
  {
    put(staging.staged(data_name), data, "");
    put(staging.staged_target(), h.str(), "");
  }
  staging.commit(std::filesystem::path(path).filename().string());
}

} // namespace internal
} // namespace IO
} // namespace CGAL_tubes

#endif // CGAL_TUBES_IO_INTERNAL_METAIMAGE_IO_H
