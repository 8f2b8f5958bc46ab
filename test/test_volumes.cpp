// Copyright (c) 2026 CGAL_tubes developers.
// SPDX-License-Identifier: GPL-3.0-or-later
// The volume readers and writers (IO/read_volume.h, IO/write_volume.h): round trips through each
// format's reference library (same values bit for bit, same geometry), NIfTI's qform/sform rule,
// refusals with their messages, the shared real volumes, and `cgal_tubes info VOLUME`.

#include <CGAL_tubes/IO/read_volume.h>
#include <CGAL_tubes/IO/write_volume.h>

#include "test_utilities.h"

#if defined(CGAL_TUBES_HAS_NIFTI)
#include <nifti2_io.h>
#endif

#include <catch2/catch.hpp>

#include <sys/wait.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using CGAL_tubes::Volume_image;
using CGAL_tubes::IO::Read_error;
using CGAL_tubes::IO::Write_error;
using CGAL_tubes::IO::Volume_write_options;

namespace {

// A rotation with no zero entry (about z, then about x, by the 3-4-5 angles), so that a reader
// that transposes the matrix or drops an axis's sign is caught.
std::array<std::array<double, 3>, 3> rotated_direction()
{
  const double c = 0.6, s = 0.8;
  const double rz[3][3] = {{c, -s, 0}, {s, c, 0}, {0, 0, 1}};
  const double rx[3][3] = {{1, 0, 0}, {0, c, -s}, {0, s, c}};
  std::array<std::array<double, 3>, 3> d{};
  for(int r = 0; r < 3; ++r)
    for(int k = 0; k < 3; ++k)
      for(int m = 0; m < 3; ++m) d[r][k] += rx[r][m] * rz[m][k];
  return d;
}

// 5 x 4 x 3 voxels, anisotropic spacing, non-zero origin, rotated axes; values that use the
// whole range of the type (negative ones for the signed types, fractions for float).
Volume_image small_volume(const std::string& pixel_type, bool rotated = true)
{
  Volume_image v;
  v.size = {{5, 4, 3}};
  v.spacing = {{0.75, 1.25, 2.5}};
  v.origin = {{-12.5, 7.25, 3}};
  if(rotated) v.direction = rotated_direction();
  v.space = "LPS";
  v.pixel_type = pixel_type;
  for(std::size_t k = 0; k < 3; ++k)
    for(std::size_t j = 0; j < 4; ++j)
      for(std::size_t i = 0; i < 5; ++i)
      {
        const double n = double(i + 5 * (j + 4 * k));
        if(pixel_type == "uint8") v.values.push_back(float(std::fmod(n * 37, 256)));
        else if(pixel_type == "int16") v.values.push_back(float(n * 523 - 30000));
        else v.values.push_back(float(std::sin(n) * 1e3 - 0.125));
      }
  return v;
}

void check_same_geometry(const Volume_image& a, const Volume_image& b, double tolerance)
{
  CHECK(a.size == b.size);
  for(int r = 0; r < 3; ++r)
  {
    CHECK(std::abs(a.spacing[r] - b.spacing[r]) <= tolerance * a.spacing[r]);
    CHECK(std::abs(a.origin[r] - b.origin[r]) <= tolerance * 20);
    for(int c = 0; c < 3; ++c) CHECK(std::abs(a.direction[r][c] - b.direction[r][c]) <= tolerance);
  }
  // The far corner: spacing, direction and origin together.
  const std::array<double, 3> far{{4, 3, 2}};
  const auto wa = a.world_of_index(far), wb = b.world_of_index(far);
  for(int r = 0; r < 3; ++r) CHECK(std::abs(wa[r] - wb[r]) <= tolerance * 20);
}

bool same_bits(const std::vector<float>& a, const std::vector<float>& b)
{
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(float)) == 0;
}

bool format_available(const std::string& ext)
{
  const std::string f = CGAL_tubes::IO::volume_format_of(ext);
  return (f != "nifti" || CGAL_tubes::IO::nifti_supported()) && (f != "nrrd" || CGAL_tubes::IO::nrrd_supported());
}

std::string read_error_of(const std::string& path)
{
  try
  {
    CGAL_tubes::IO::read_volume(path);
  }
  catch(const Read_error& e)
  {
    return e.what();
  }
  return "(no error)";
}

void truncate_by(const std::string& path, std::uintmax_t bytes) { fs::resize_file(path, fs::file_size(path) - bytes); }

} // namespace

TEST_CASE("every volume format round-trips values bit for bit and the geometry", "[volumes][round_trip]")
{
  const std::string type = GENERATE(as<std::string>{}, "uint8", "int16", "float32");
  const std::string ext = GENERATE(as<std::string>{}, ".nii", ".nii.gz", ".nrrd", ".nhdr", ".seg.nrrd", ".mha",
                                   ".mhd", ".inr", ".inr.gz");
  const bool compress = GENERATE(false, true);
  if(!format_available(ext)) return;
  INFO("format " << ext << ", " << type << (compress ? ", compressed" : ""));
  test_utilities::Temp_dir dir("volumes");
  const bool inr = CGAL_tubes::IO::volume_format_of(ext) == "inr";
  Volume_image v = small_volume(type, !inr);
  if(inr) v.space = "";
  Volume_write_options o;
  o.compress = compress;
  const std::string path = dir / ("v" + ext);
  CGAL_tubes::IO::write_volume(path, v, o);
  const Volume_image back = CGAL_tubes::IO::read_volume(path);
  CHECK(back.pixel_type == type);
  CHECK(back.source == path);
  CHECK(same_bits(back.values, v.values));
  // NIfTI is RAS: the reader keeps the file's frame, so compare in the original one.
  CHECK(back.space == (inr ? "" : CGAL_tubes::IO::volume_format_of(ext) == "nifti" ? "RAS" : "LPS"));
  const Volume_image same_frame = CGAL_tubes::IO::internal::in_frame(back, v.space);
  // NIfTI-1 keeps its transforms in float; the others print 17 digits (INR: 6, our values have fewer).
  check_same_geometry(v, same_frame, CGAL_tubes::IO::volume_format_of(ext) == "nifti" ? 1e-6 : 1e-12);
  // The staging directory is gone; only the file (and a detached data file) remain.
  CHECK(dir.listing().size() == (ext == ".nhdr" || ext == ".mhd" ? 2u : 1u));
  // Compressed exactly when asked (or named by the extension): the raw samples appear verbatim in
  // the written files only when they are not compressed.
  const bool gz = ext == ".nii.gz" || ext == ".inr.gz" || (compress && !inr && CGAL_tubes::IO::volume_format_of(ext) != "nifti");
  std::string written;
  for(const auto& name : dir.listing()) written += test_utilities::read_file(dir / name);
  const auto raw = CGAL_tubes::IO::internal::samples_of(v, type, path);
  if(gz) CHECK((written.find("\x1f\x8b\x08") != std::string::npos || written.find("\x78\x9c") != std::string::npos));
  else CHECK(written.find(std::string(raw.begin(), raw.end())) != std::string::npos);
}

#if defined(CGAL_TUBES_HAS_NIFTI)
TEST_CASE("NIfTI: the sform wins over the qform, the qform over pixdim; NIfTI-2; scaling", "[volumes][nifti]")
{
  test_utilities::Temp_dir dir("volumes");
  const Volume_image v = small_volume("int16");
  for(const std::string forms : {"qform", "sform"})
  {
    INFO("forms " << forms);
    Volume_write_options o;
    o.nifti_forms = forms;
    const std::string path = dir / (forms + ".nii");
    CGAL_tubes::IO::write_volume(path, v, o);
    check_same_geometry(v, CGAL_tubes::IO::internal::in_frame(CGAL_tubes::IO::read_volume(path), "LPS"), 1e-6);
  }
  // Shift the sform alone: the reader must follow it; then clear its code: the qform again.
  const std::string both = dir / "both.nii";
  CGAL_tubes::IO::write_volume(both, v);
  {
    nifti_image* n = nifti_image_read(both.c_str(), 1);
    REQUIRE(n != nullptr);
    n->sto_xyz.m[0][3] += 10;
    n->scl_slope = 2;
    n->scl_inter = -1;
    nifti_set_filenames(n, (dir / "shifted.nii").c_str(), 0, 1);
    nifti_image_write(n);
    n->sform_code = 0;
    nifti_set_filenames(n, (dir / "qform_only.nii").c_str(), 0, 1);
    nifti_image_write(n);
    n->qform_code = 0;
    nifti_set_filenames(n, (dir / "no_form.nii").c_str(), 0, 1);
    nifti_image_write(n);
    nifti_image_free(n);
  }
  const Volume_image ras = CGAL_tubes::IO::internal::in_frame(v, "RAS");
  const Volume_image shifted = CGAL_tubes::IO::read_volume(dir / "shifted.nii");
  CHECK(shifted.origin[0] == Approx(ras.origin[0] + 10).margin(1e-5));
  const Volume_image qform = CGAL_tubes::IO::read_volume(dir / "qform_only.nii");
  CHECK(qform.origin[0] == Approx(ras.origin[0]).margin(1e-5));
  const Volume_image none = CGAL_tubes::IO::read_volume(dir / "no_form.nii");
  CHECK(none.space == "");
  CHECK(none.origin == std::array<double, 3>{{0, 0, 0}});
  CHECK(none.spacing[2] == Approx(2.5));
  CHECK(none.direction[0][1] == 0);
  // scl_slope 2, scl_inter -1 applied to the stored values.
  REQUIRE(shifted.values.size() == v.values.size());
  for(std::size_t i = 0; i < v.values.size(); ++i) CHECK(shifted.values[i] == 2 * v.values[i] - 1);

  Volume_write_options two;
  two.nifti_version = 2;
  const std::string n2 = dir / "v2.nii";
  CGAL_tubes::IO::write_volume(n2, v, two);
  const std::string head = test_utilities::read_file(n2).substr(0, 4);
  std::int32_t sizeof_hdr = 0;
  std::memcpy(&sizeof_hdr, head.data(), 4);
  CHECK(sizeof_hdr == 540);
  const Volume_image back2 = CGAL_tubes::IO::read_volume(n2);
  CHECK(same_bits(back2.values, v.values));
  check_same_geometry(v, CGAL_tubes::IO::internal::in_frame(back2, "LPS"), 1e-12); // NIfTI-2: doubles

  // A shear cannot be a qform.
  Volume_image sheared = v;
  sheared.direction[0][1] = 0.3;
  Volume_write_options q;
  q.nifti_forms = "qform";
  CHECK_THROWS_WITH(CGAL_tubes::IO::write_volume(dir / "shear.nii", sheared, q), Catch::Contains("not a rotation"));
}
#endif

TEST_CASE("volume readers refuse bad files with the file and the problem", "[volumes][errors]")
{
  test_utilities::Temp_dir dir("volumes");
  using Catch::Contains;
  for(const std::string ext : {".nii.gz", ".nrrd", ".mha", ".inr"})
  {
    if(!format_available(ext)) continue;
    INFO(ext);
    CHECK_THAT(read_error_of(dir / ("missing" + ext)), Contains("missing" + ext) && Contains("no such file"));
    CHECK_THAT(read_error_of(dir.write("empty" + ext, "")), Contains("empty file (0 bytes)"));
  }
  CHECK_THAT(read_error_of(dir.write("v.xyz", "x")), Contains("unknown volume file extension"));

  const Volume_image v = small_volume("float32");
  const std::string mha = dir / "v.mha";
  CGAL_tubes::IO::write_volume(mha, v);
  const std::string text = test_utilities::read_file(mha);
  auto edited = [&](const std::string& from, const std::string& to) {
    std::string t = text;
    const auto at = t.find(from);
    REQUIRE(at != std::string::npos);
    return dir.write("edited.mha", t.replace(at, from.size(), to));
  };
  CHECK_THAT(read_error_of(edited("DimSize = 5 4 3", "DimSize = 5 x 3")), Contains("edited.mha:") && Contains("header key DimSize"));
  CHECK_THAT(read_error_of(edited("ElementType = MET_FLOAT", "ElementType = MET_FLOAT_ARRAY")),
             Contains("header key ElementType: unsupported pixel type 'MET_FLOAT_ARRAY'"));
  CHECK_THAT(read_error_of(edited("ElementType", "ElementNumberOfChannels = 3\nElementType")),
             Contains("ElementNumberOfChannels: 3 (vector or RGB"));
  CHECK_THAT(read_error_of(edited("ElementType = MET_FLOAT\n", "")), Contains("header key ElementType: missing"));
  truncate_by(mha, 10);
  CHECK_THAT(read_error_of(mha), Contains("truncated data: 230 bytes of samples, 240 expected"));

  Volume_write_options z;
  z.compress = true;
  const std::string zmha = dir / "z.mha";
  CGAL_tubes::IO::write_volume(zmha, v, z);
  std::string zt = test_utilities::read_file(zmha);
  const std::string corrupt = zt;
  for(std::size_t i = zt.size() - 40; i < zt.size() - 20; ++i) zt[i] = char(zt[i] ^ 0x5a);
  CHECK_THAT(read_error_of(dir.write("corrupt.mha", zt)), Contains("corrupt compressed data (zlib"));
  CHECK_THAT(read_error_of(dir.write("short.mha", corrupt.substr(0, corrupt.size() - 30))), Contains("truncated compressed data"));

  const std::string inr = dir / "v.inr";
  CGAL_tubes::IO::write_volume(inr, small_volume("uint8", false));
  truncate_by(inr, 7);
  CHECK_THAT(read_error_of(inr), Contains("v.inr: truncated data: 53 bytes of samples, 60 expected"));
#if defined(CGAL_TUBES_HAS_NIFTI)
  const std::string nii = dir / "v.nii";
  CGAL_tubes::IO::write_volume(nii, v);
  truncate_by(nii, 8);
  CHECK_THAT(read_error_of(nii), Contains("v.nii: truncated data: 232 bytes of samples, 240 expected"));
  const std::string niigz = dir / "v.nii.gz";
  CGAL_tubes::IO::write_volume(niigz, v);
  std::string gz = test_utilities::read_file(niigz);
  for(std::size_t i = gz.size() - 30; i < gz.size() - 8; ++i) gz[i] = char(gz[i] ^ 0x33); // samples, not header
  CHECK_THAT(read_error_of(dir.write("corrupt.nii.gz", gz)), Contains("corrupt.nii.gz: corrupt compressed data (zlib"));
  {
    const std::int64_t dims[8] = {3, 2, 2, 2, 1, 1, 1, 1};
    nifti_image* n = nifti_make_new_nim(dims, DT_RGB24, 1);
    nifti_set_filenames(n, (dir / "rgb.nii").c_str(), 0, 1);
    nifti_image_write(n);
    nifti_image_free(n);
  }
  CHECK_THAT(read_error_of(dir / "rgb.nii"), Contains("header field datatype: unsupported pixel type RGB24"));
#endif
#if defined(CGAL_TUBES_HAS_NRRD)
  const std::string header = "NRRD0004\ntype: float\ndimension: 3\nsizes: 2 2 2\nencoding: raw\nendian: little\n\n";
  CHECK_THAT(read_error_of(dir.write("short.nrrd", header + std::string(20, '\0'))), Contains("short.nrrd: NRRD:"));
  CHECK_THAT(read_error_of(dir.write("badkey.nrrd", "NRRD0004\ntype: float\ndimension: 3\nsizes: 2 x 2\nencoding: raw\n\n" +
                                                          std::string(32, '\0'))),
             Contains("badkey.nrrd: NRRD:") && Contains("sizes"));
  CHECK_THAT(read_error_of(dir.write("layers.seg.nrrd", "NRRD0004\ntype: uchar\ndimension: 4\nsizes: 3 2 2 2\nencoding: raw\n\n" +
                                                              std::string(24, '\0'))),
             Contains("header field dimension: 4 (sizes 3x2x2x2)") && Contains("several layers"));
  CHECK_THAT(read_error_of(dir.write("block.nrrd", "NRRD0004\ntype: block\nblock size: 3\ndimension: 3\nsizes: 2 2 2\nencoding: raw\nendian: little\n\n" +
                                                         std::string(24, '\0'))),
             Contains("header field type: unsupported pixel type block"));
#endif
}

TEST_CASE("volume writers refuse what the format cannot hold and leave the target untouched", "[volumes][errors]")
{
  test_utilities::Temp_dir dir("volumes");
  const std::string path = dir / "v.mha";
  Volume_image v = small_volume("uint8");
  CGAL_tubes::IO::write_volume(path, v);
  const std::string before = test_utilities::read_file(path);
  v.values[3] = 300;
  CHECK_THROWS_WITH(CGAL_tubes::IO::write_volume(path, v), Catch::Contains("v.mha: a value does not fit pixel type uint8"));
  CHECK(test_utilities::read_file(path) == before);
  CHECK_THROWS_WITH(CGAL_tubes::IO::write_volume(dir / "r.inr", small_volume("uint8")), Catch::Contains("INR stores no orientation"));
  CHECK(dir.listing() == std::vector<std::string>{"v.mha"});
}

TEST_CASE("the shared real volumes are read with their documented sizes and counts", "[volumes][real]")
{
  const std::string data = std::string(CGAL_TUBES_SHARED_DATA) + "/volumes/";
  struct Expected
  {
    std::string file;
    std::array<std::size_t, 3> size;
    double spacing0;
    std::size_t nonzero, negative;
    std::string space;
  };
  for(const Expected& e : {Expected{"vmtk_aorta-final-levelset.mha", {{157, 393, 34}}, 0.878906, 2097834, 11590, "LPS"},
                           Expected{"vmtk_binarize_simple_threshold.mha", {{157, 393, 34}}, 0.878906, 195829, 0, "LPS"},
                           Expected{"poreture_h61_vessel_tree.nii.gz", {{250, 250, 300}}, 0.035866, 31689, 0, "RAS"}})
  {
    if(!fs::exists(data + e.file) || !format_available(e.file))
    {
      WARN("skipped: " << data + e.file << " absent or its format not in this build");
      continue;
    }
    INFO(e.file);
    const Volume_image v = CGAL_tubes::IO::read_volume(data + e.file);
    CHECK(v.size == e.size);
    CHECK(v.spacing[0] == Approx(e.spacing0).epsilon(1e-5));
    CHECK(v.space == e.space);
    std::size_t nonzero = 0, negative = 0;
    for(float x : v.values)
    {
      nonzero += x != 0;
      negative += x < 0;
    }
    CHECK(nonzero == e.nonzero);
    CHECK(negative == e.negative);
  }
  // Every volume of the folder, also those added after this test was written, is read.
  if(!fs::is_directory(data)) return;
  for(const auto& entry : fs::directory_iterator(data))
  {
    const std::string f = entry.path().string();
    if(CGAL_tubes::IO::volume_format_of(f).empty() || !format_available(f)) continue;
    INFO(f);
    Volume_image v;
    CHECK_NOTHROW(v = CGAL_tubes::IO::read_volume(f));
    CHECK(v.values.size() == v.voxel_count());
    CHECK(v.voxel_count() > 0);
  }
}

TEST_CASE("cgal_tubes info describes a volume, and exits 2 on a bad one", "[volumes][cli]")
{
  test_utilities::Temp_dir dir("volumes");
  const auto run = [&](const std::string& input) {
    const std::string out = dir / "out.txt";
    const int status = std::system(("'" + std::string(CGAL_TUBES_CLI) + "' info '" + input + "' >'" + out + "' 2>&1").c_str());
    return std::make_pair(WIFEXITED(status) ? WEXITSTATUS(status) : -1, test_utilities::read_file(out));
  };
  const std::string small = dir / "small.nrrd";
  if(format_available(small))
  {
    CGAL_tubes::IO::write_volume(small, small_volume("int16"));
    const auto r = run(small);
    CHECK(r.first == 0);
    CHECK_THAT(r.second, Catch::Contains("size:        5 x 4 x 3 (60 voxels)") && Catch::Contains("world frame: LPS") &&
                           Catch::Contains("pixel type:  int16") && Catch::Contains("values:      -30000 .. 857") &&
                           Catch::Contains("foreground:  60 non-zero voxels"));
  }
  const auto bad = run(dir.write("bad.mha", "NDims = 3\nElementDataFile = LOCAL\n"));
  CHECK(bad.first == 2);
  CHECK_THAT(bad.second, Catch::Contains("bad.mha: header key DimSize: missing"));

  const std::string data = std::string(CGAL_TUBES_SHARED_DATA) + "/volumes/";
  const std::string aorta = data + "vmtk_aorta-final-levelset.mha";
  if(!fs::exists(aorta)) return;
  const auto r = run(aorta);
  CHECK(r.first == 0);
  CHECK_THAT(r.second, Catch::Contains("size:        157 x 393 x 34") && Catch::Contains("negative:    11590 voxels") &&
                         Catch::Contains("pixel type:  float32") && Catch::Contains("world frame: LPS"));
  for(const std::string f : {"vmtk_binarize_simple_threshold.mha", "poreture_h61_vessel_tree.nii.gz"})
  {
    if(!format_available(f)) continue;
    const auto s = run(data + f);
    CHECK(s.first == 0);
    CHECK_THAT(s.second, Catch::Contains(f == "poreture_h61_vessel_tree.nii.gz" ? "foreground:  31689 non-zero"
                                                                                : "foreground:  195829 non-zero"));
  }
}
