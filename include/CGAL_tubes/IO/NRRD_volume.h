// Copyright (c) 2026 CGAL_tubes developers.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_TUBES_IO_NRRD_VOLUME_H
#define CGAL_TUBES_IO_NRRD_VOLUME_H

// NRRD volumes (.nrrd, .nhdr, .seg.nrrd; raw or gzip, attached or detached samples) through
// teem's nrrd library (Debian libteem-dev), the format's reference implementation.

#include <CGAL_tubes/IO/Read_error.h>
#include <CGAL_tubes/IO/Volume_write_options.h>
#include <CGAL_tubes/IO/Write_error.h>
#include <CGAL_tubes/IO/internal/volume_common.h>
#include <CGAL_tubes/Volume_image.h>

#if defined(CGAL_TUBES_HAS_NRRD)
#include <teem/nrrd.h>
#endif

#include <algorithm>
#include <array>
#include <iterator>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <system_error>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>
#include <string>
#include <vector>

namespace CGAL_tubes {
namespace IO {

/// Whether this build reads and writes NRRD (teem found at configure time).
inline bool nrrd_supported()
{
#if defined(CGAL_TUBES_HAS_NRRD)
  return true;
#else
  return false;
#endif
}

#if defined(CGAL_TUBES_HAS_NRRD)
namespace internal {

inline std::string trim_spaces(const std::string& s)
{
  const auto b = s.find_first_not_of(" \t");
  return b == std::string::npos ? std::string() : s.substr(b, s.find_last_not_of(" \t") - b + 1);
}

/// teem's accumulated error text (biff), on one line.
inline std::string teem_error()
{
  char* err = biffGetDone(NRRD);
  std::string s = err ? err : "";
  std::free(err);
  // biff stacks one line per calling function, the innermost (the cause) last, each naming the
  // file again: keep the last two lines without their "[nrrd] function:" prefixes.
  std::vector<std::string> lines;
  std::size_t at = 0;
  while(at < s.size())
  {
    const std::size_t end = std::min(s.find('\n', at), s.size());
    std::string line = trim_spaces(s.substr(at, end - at));
    const std::size_t colon = line.rfind("[nrrd] ", 0) == 0 ? line.find(": ") : std::string::npos;
    if(colon != std::string::npos) line = line.substr(colon + 2);
    if(!line.empty()) lines.push_back(line);
    at = end + 1;
  }
  std::string out;
  for(std::size_t i = lines.size() > 2 ? lines.size() - 2 : 0; i < lines.size(); ++i)
    out += (out.empty() ? "" : "; ") + lines[i];
  return printable(out, 240);
}

/// Refuses a header line that is neither a comment, a key/value pair nor a field of the format
/// (teem leaks on some unknown fields); false when the lines that follow are data file names.
inline bool check_nrrd_field(const std::string& path, long line, const std::string& text)
{
  static const char* known[] = {"content", "number", "type", "block size", "blocksize", "dimension", "space",
                                "space dimension", "sizes", "space directions", "spacings", "thicknesses",
                                "axis mins", "axismins", "axis maxs", "axismaxs", "centers", "centerings", "kinds",
                                "labels", "units", "min", "max", "old min", "oldmin", "old max", "oldmax", "endian",
                                "encoding", "line skip", "lineskip", "byte skip", "byteskip", "data file", "datafile",
                                "sample units", "sampleunits", "space units", "space origin", "measurement frame"};
  if(text[0] == '#' || text.find(":=") != std::string::npos) return true;
  const std::size_t colon = text.find(": ");
  if(colon == std::string::npos)
    throw Read_error(path, line, "not a NRRD header line ('field: value' expected): '" + printable(text) + "'");
  const std::string field = text.substr(0, colon);
  if(std::find(std::begin(known), std::end(known), field) == std::end(known))
    throw Read_error(path, line, "unknown NRRD field '" + printable(field) + "'");
  return !((field == "data file" || field == "datafile") && text.compare(colon + 2, 4, "LIST") == 0);
}

/// Refuses a file that is no NRRD, and a header line longer than teem's line buffer takes (it aborts on a 10^7-character line).
inline void check_nrrd_lines(const std::string& path)
{
  std::ifstream in(path, std::ios::binary);
  // teem reads other formats too (PNM, VTK, text tables) by their content, and leaks on some of
  // their error paths: a .nrrd or .nhdr must be a NRRD.
  char magic[8] = {};
  in.read(magic, 8);
  const std::string first(magic, std::size_t(in.gcount()));
  if(first.compare(0, 7, "NRRD000") != 0)
    throw Read_error(path, 1, "'" + printable(first) + "' (a NRRD file starts with NRRD0001 to NRRD0005)");
  in.seekg(0);
  std::string text;
  std::vector<std::string> fields;
  long line = 0;
  constexpr std::size_t max_length = 1 << 16;
  while(true)
  {
    text.clear();
    int c = in.get();
    for(; c != EOF && c != '\n'; c = in.get())
    {
      text.push_back(char(c));
      if(text.size() > max_length)
        throw Read_error(path, line + 1, "a header line longer than " + std::to_string(max_length) + " characters");
    }
    ++line;
    if(!text.empty() && text.back() == '\r') text.pop_back();
    const bool end = line > 1 && text.empty(); // the blank line ending the header
    if(!end && line > 1)
    {
      if(!check_nrrd_field(path, line, text)) return;
      fields.push_back(text.substr(0, text.find(": ")));
    }
    if(end || c == EOF)
    {
      // teem leaks the comments it has read when a required field is missing: say it first.
      for(const char* required : {"type", "dimension", "sizes", "encoding"})
        if(std::find(fields.begin(), fields.end(), required) == fields.end())
          throw Read_error(path, "header field " + std::string(required), "missing");
      return;
    }
  }
}

/// Inflates gzip-encoded samples with zlib first: teem leaks its gzip state when the stream is
/// corrupt. Attached samples follow the blank line ending the header; detached ones fill their file.
inline void check_nrrd_gzip(const std::string& path, const NrrdIoState& io)
{
  if(io.encoding != nrrdEncodingGzip) return;
  if(io.dataFNArr && io.dataFNArr->len > 0)
  {
    for(unsigned i = 0; i < io.dataFNArr->len; ++i)
    {
      std::filesystem::path data = io.dataFN[i] ? io.dataFN[i] : "";
      if(data.is_relative() && io.path) data = std::filesystem::path(io.path) / data;
      try { inflated_length(data.string()); }
      catch(const Read_error& e) { throw Read_error(path, "header field data file", printable(e.reason(), 200)); }
    }
    return;
  }
  std::ifstream in(path, std::ios::binary);
  const std::string file((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::size_t at = file.find("\n\n");
  const std::size_t crlf = file.find("\r\n\r\n");
  at = crlf < at ? crlf + 4 : at == std::string::npos ? at : at + 2;
  if(at == std::string::npos) return; // teem says what is missing
  z_stream zs{};
  if(inflateInit2(&zs, 15 + 32) != Z_OK) return;
  std::vector<unsigned char> out(1 << 16);
  zs.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(file.data() + at));
  zs.avail_in = uInt(file.size() - at);
  int rc = Z_OK;
  while(rc == Z_OK)
  {
    zs.next_out = out.data();
    zs.avail_out = uInt(out.size());
    rc = inflate(&zs, Z_NO_FLUSH);
    if(rc == Z_BUF_ERROR && zs.avail_in == 0) break; // cut short: teem reports the missing samples
  }
  const std::string message = zs.msg ? zs.msg : std::to_string(rc);
  inflateEnd(&zs);
  if(rc == Z_DATA_ERROR || rc == Z_NEED_DICT || rc == Z_MEM_ERROR || rc == Z_STREAM_ERROR)
    throw Read_error(path, "header field encoding", "gzip: corrupt compressed data (zlib: " + printable(message, 80) + ")");
}

/// The bytes the data of a header describes, refused (before teem allocates them) when they
/// overflow or cannot come from the files present: raw data takes its bytes, text at least one
/// character a sample, gzip and bzip2 compress at most about 1032:1.
inline void check_nrrd_size(const std::string& path, const Nrrd& n, const NrrdIoState& io)
{
  std::uintmax_t elements = 1;
  for(unsigned a = 0; a < n.dim; ++a)
  {
    const std::size_t s = n.axis[a].size;
    if(s == 0) throw Read_error(path, "header field sizes", "axis " + std::to_string(a) + " has 0 samples");
    if(elements > std::numeric_limits<std::uintmax_t>::max() / 16 / s)
      throw Read_error(path, "header field sizes", "the sample count overflows 64 bits");
    elements *= s;
  }
  std::uintmax_t present = 0;
  std::error_code ec;
  present += std::filesystem::file_size(path, ec);
  for(unsigned i = 0; io.dataFNArr && i < io.dataFNArr->len; ++i)
  {
    std::filesystem::path data = io.dataFN[i] ? io.dataFN[i] : "";
    if(data.is_relative() && io.path) data = std::filesystem::path(io.path) / data;
    const auto bytes = std::filesystem::file_size(data, ec);
    if(!ec) present += bytes;
  }
  const bool raw = io.encoding == nrrdEncodingRaw;
  const bool compressed = io.encoding == nrrdEncodingGzip || io.encoding == nrrdEncodingBzip2;
  const std::uintmax_t needed = raw || compressed ? elements * std::uintmax_t(nrrdTypeSize[n.type] > 0 ? nrrdTypeSize[n.type] : 1) : elements;
  if(needed / (compressed ? 1032 : 1) > present + 64)
    throw Read_error(path, "header field sizes", std::to_string(elements) + " samples (" + std::to_string(needed) +
                                                   " bytes) cannot come from the " + std::to_string(present) + " bytes of the files");
}

struct Nrrd_deleter
{
  void operator()(Nrrd* n) const { nrrdNuke(n); }
};

inline std::string pixel_type_of_nrrd(int type)
{
  switch(type)
  {
  case nrrdTypeChar: return "int8";
  case nrrdTypeUChar: return "uint8";
  case nrrdTypeShort: return "int16";
  case nrrdTypeUShort: return "uint16";
  case nrrdTypeInt: return "int32";
  case nrrdTypeUInt: return "uint32";
  case nrrdTypeLLong: return "int64";
  case nrrdTypeULLong: return "uint64";
  case nrrdTypeFloat: return "float32";
  case nrrdTypeDouble: return "float64";
  default: return "";
  }
}

inline int nrrd_type_of(const std::string& t)
{
  if(t == "int8") return nrrdTypeChar;
  if(t == "uint8") return nrrdTypeUChar;
  if(t == "int16") return nrrdTypeShort;
  if(t == "uint16") return nrrdTypeUShort;
  if(t == "int32") return nrrdTypeInt;
  if(t == "uint32") return nrrdTypeUInt;
  if(t == "float32") return nrrdTypeFloat;
  if(t == "float64") return nrrdTypeDouble;
  return nrrdTypeUnknown;
}

inline std::string space_name_of_nrrd(int space)
{
  if(space == nrrdSpaceRightAnteriorSuperior) return "RAS";
  if(space == nrrdSpaceLeftPosteriorSuperior) return "LPS";
  if(space == nrrdSpaceUnknown) return "";
  return airEnumStr(nrrdSpace, space);
}

/// Size, spacing, origin and direction from `space directions` and `space origin`, or from the
/// per-axis `spacings` when the file defines no space.
inline void nrrd_geometry(const std::string& path, const Nrrd& n, Volume_image& v)
{
  for(unsigned a = 0; a < 3; ++a) v.size[a] = a < n.dim ? n.axis[a].size : 1;
  if(n.spaceDim == 0)
  {
    for(unsigned a = 0; a < n.dim; ++a)
      v.spacing[a] = std::isnan(n.axis[a].spacing) ? 1.0 : n.axis[a].spacing; // NaN: "no spacing" in teem
    v.space = "";
    return;
  }
  if(n.spaceDim != 3)
    throw Read_error(path, "header field space dimension", std::to_string(n.spaceDim) + " (3 expected)");
  std::array<std::array<double, 3>, 3> columns{};
  for(unsigned a = 0; a < 3; ++a)
    for(int r = 0; r < 3; ++r)
    {
      const double d = a < n.dim ? n.axis[a].spaceDirection[r] : (int(a) == r ? 1.0 : 0.0);
      if(!std::isfinite(d))
        throw Read_error(path, "header field space directions", "axis " + std::to_string(a) + " has no direction (none)");
      columns[r][a] = d;
    }
  set_axes_from_columns(columns, v);
  for(int r = 0; r < 3; ++r) v.origin[r] = std::isfinite(n.spaceOrigin[r]) ? n.spaceOrigin[r] : 0.0;
  v.space = space_name_of_nrrd(n.space);
}

} // namespace internal
#endif

/*!
  \brief Reads a NRRD volume (`.nrrd`, `.nhdr` with its detached data, `.seg.nrrd`) with teem.

  The geometry is `space directions` and `space origin` (`space` = "LPS" for
  left-posterior-superior, "RAS" for right-anterior-superior, teem's name for other spaces); a
  file without a space gives its `spacings` and the origin 0 (`space` = ""). A 3D Slicer
  `.seg.nrrd` is read when it is one layer (a 3-D label map); a 4-D file (several layers, or any
  non-spatial axis of more than one sample) is refused with the number of layers.
  \throws Read_error for a missing, empty or unreadable file (with teem's message), a 4-D volume,
          an unsupported pixel type, truncated data, or a build without NRRD support.
*/
inline Volume_image read_NRRD(const std::string& path)
{
  internal::check_volume_file(path);
#if !defined(CGAL_TUBES_HAS_NRRD)
  throw Read_error(path, 0, "NRRD support is not compiled in (install teem: apt install libteem-dev, and reconfigure)");
#else
  struct Io_nix
  {
    void operator()(NrrdIoState* s) const { nrrdIoStateNix(s); }
  };
  {
    // The header alone first (teem allocates the samples the header announces before reading).
    std::unique_ptr<Nrrd, internal::Nrrd_deleter> header(nrrdNew());
    std::unique_ptr<NrrdIoState, Io_nix> io(nrrdIoStateNew());
    io->skipData = AIR_TRUE;
    internal::check_nrrd_lines(path);
    if(nrrdLoad(header.get(), path.c_str(), io.get())) throw Read_error(path, 0, "NRRD: " + internal::teem_error());
    if(header->type > nrrdTypeUnknown && header->type < nrrdTypeBlock) internal::check_nrrd_size(path, *header, *io);
    internal::check_nrrd_gzip(path, *io);
  }
  std::unique_ptr<Nrrd, internal::Nrrd_deleter> n(nrrdNew());
  if(nrrdLoad(n.get(), path.c_str(), nullptr)) throw Read_error(path, 0, "NRRD: " + internal::teem_error());
  if(n->dim < 2 || n->dim > 3)
  {
    std::string axes;
    for(unsigned a = 0; a < n->dim; ++a) axes += (a ? "x" : "") + std::to_string(n->axis[a].size);
    throw Read_error(path, "header field dimension",
                     std::to_string(n->dim) + " (sizes " + axes + "): only 2-D and 3-D scalar volumes are read" +
                       (n->dim == 4 ? "; a .seg.nrrd with several layers: export one segment as a label map" : ""));
  }
  Volume_image v;
  v.source = path;
  v.pixel_type = internal::pixel_type_of_nrrd(n->type);
  if(v.pixel_type.empty())
    throw Read_error(path, "header field type",
                     std::string("unsupported pixel type ") + airEnumStr(nrrdType, n->type) + " (scalar integer or float volumes are read)");
  internal::nrrd_geometry(path, *n, v);
  internal::check_volume_geometry(path, n->spaceDim ? "header fields space directions, space origin" : "header field spacings", v);
  // teem has swapped the samples to this machine's byte order.
  internal::samples_to_float(v.pixel_type, n->data, v.voxel_count(), false, v.values);
  return v;
#endif
}

/*!
  \brief Writes `volume` as NRRD with teem: `.nrrd` and `.seg.nrrd` attached, `.nhdr` with the
  samples in a detached `<name>.raw` (`.raw.gz` when compressed); gzip when `options.compress`.
  The `space` is written as the volume's (left-posterior-superior, right-anterior-superior, or
  a space dimension of 3 when it has none).
  \throws Write_error when the file cannot be written, a value does not fit the pixel type, or
          the build has no NRRD support.
*/
inline void write_NRRD(const std::string& path, const Volume_image& volume, const Volume_write_options& options = {})
{
  internal::check_writable(volume, path);
#if !defined(CGAL_TUBES_HAS_NRRD)
  (void)options;
  throw Write_error(path, "NRRD support is not compiled in (install teem: apt install libteem-dev, and reconfigure)");
#else
  const Volume_image& v = volume;
  const std::string type = internal::pixel_type_to_write(v);
  const int nrrd_type = internal::nrrd_type_of(type);
  if(nrrd_type == nrrdTypeUnknown) throw Write_error(path, "NRRD: cannot write pixel type " + type);
  std::vector<unsigned char> samples = internal::samples_of(v, type, path);
  struct Nix
  {
    void operator()(Nrrd* n) const { nrrdNix(n); } // the samples stay ours
  };
  std::unique_ptr<Nrrd, Nix> n(nrrdNew());
  const std::size_t sizes[3] = {v.size[0], v.size[1], v.size[2]};
  bool failed = nrrdWrap_nva(n.get(), samples.data(), nrrd_type, 3, sizes) != 0;
  if(v.space == "LPS") failed = failed || nrrdSpaceSet(n.get(), nrrdSpaceLeftPosteriorSuperior) != 0;
  else if(v.space == "RAS") failed = failed || nrrdSpaceSet(n.get(), nrrdSpaceRightAnteriorSuperior) != 0;
  else failed = failed || nrrdSpaceDimensionSet(n.get(), 3) != 0;
  failed = failed || nrrdSpaceOriginSet(n.get(), v.origin.data()) != 0;
  if(failed) throw Write_error(path, "NRRD: " + internal::teem_error());
  double directions[NRRD_DIM_MAX][NRRD_SPACE_DIM_MAX];
  int kinds[NRRD_DIM_MAX];
  for(int c = 0; c < 3; ++c)
  {
    for(int r = 0; r < NRRD_SPACE_DIM_MAX; ++r) directions[c][r] = r < 3 ? v.direction[r][c] * v.spacing[c] : AIR_NAN;
    kinds[c] = nrrdKindSpace;
  }
  nrrdAxisInfoSet_nva(n.get(), nrrdAxisInfoSpaceDirection, directions);
  nrrdAxisInfoSet_nva(n.get(), nrrdAxisInfoKind, kinds);

  struct Io_nix
  {
    void operator()(NrrdIoState* s) const { nrrdIoStateNix(s); }
  };
  std::unique_ptr<NrrdIoState, Io_nix> io(nrrdIoStateNew());
  io->encoding = options.compress ? nrrdEncodingGzip : nrrdEncodingRaw;
  internal::Staged_write staging(path);
  if(nrrdSave(staging.staged_target().c_str(), n.get(), io.get()))
    throw Write_error(path, "NRRD: " + internal::teem_error());
  staging.commit(std::filesystem::path(path).filename().string());
#endif
}

} // namespace IO
} // namespace CGAL_tubes

#endif // CGAL_TUBES_IO_NRRD_VOLUME_H
