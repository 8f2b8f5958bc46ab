// Copyright (c) 2026 CGAL_tubes developers.
// SPDX-License-Identifier: GPL-3.0-or-later
// The command-line program: `cgal_tubes info INPUT` and `cgal_tubes mesh INPUT -o OUTPUT`.
// Exit codes: 0 success, 1 usage error, 2 bad input (message names file and line), 3 the mesh
// failed validation or leaves out part of the input (misses_input; nothing written unless
// --keep-invalid) or the output would exceed
// --max-triangles / --max-simplex-vertices, 4 an output could not be written. The input caps
// (--max-input-bytes, --max-line-length, --max-samples) are bad input: exit 2.

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>

#include <CGAL_tubes/Centerline_topology.h>
#include <CGAL_tubes/IO/Write_error.h>
#include <CGAL_tubes/IO/read_centerline.h>
#include <CGAL_tubes/IO/read_volume.h>
#include <CGAL_tubes/IO/write_tube_mesh.h>
#include <CGAL_tubes/make_tube_mesh.h>

#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <limits>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Mesh = CGAL::Surface_mesh<K::Point_3>;

const char* usage_text =
  "usage:\n"
  "  cgal_tubes info INPUT [reader options]\n"
  "  cgal_tubes info VOLUME   (.nii .nii.gz .nrrd .nhdr .seg.nrrd .mha .mhd .inr .inr.gz: size, geometry,\n"
  "                           pixel type, value range, foreground count, world bounding box)\n"
  "  cgal_tubes mesh INPUT -o OUTPUT [options] [reader options]\n"
  "\n"
  "mesh options:\n"
  "  -o, --output FILE        .off .obj .ply .stl .vtp: the validated triangle mesh, with face labels\n"
  "                           (.obj groups, .ply and .vtp face arrays link, node, kind)\n"
  "  --iterations N           refinement iterations at most (stage 2; default 100, stops when converged;\n"
  "                           0: the initial mesh of stage 1 only)\n"
  "  --settle N               a vertex calm N refinement iterations in a row stands still while its\n"
  "                           faces do (default 3; 0: every vertex moves until the run ends)\n"
  "  --alpha A --beta B --gamma G --rigidity R   deformable-model parameters (defaults 0, 0.5, 0.4, 1;\n"
  "                           alpha > 0 adds Delingette's internal force: smoother, further from the data)\n"
  "  --fit F                  stage 2 fits the surface (default) or its vertices to the ideal surface\n"
  "  --creases C              snap (default): junction vertices on the creases where branches meet (closer,\n"
  "                           triangles down to 3 degrees there); off: along rays from the node (fatter)\n"
  "  --diagonals D            near (default): the output's diagonals follow the ideal surface (along the\n"
  "                           creases between branches; same smallest angle); shape: the fattest triangles\n"
  "  --resolution R           compact (default: about the paper's polygon counts) or fine (24-vertex rings,\n"
  "                           denser cross-sections; give it before the options it should not override);\n"
  "                           given, it is kept: no fine retry\n"
  "  --ring-tolerance E       relative chord tolerance of the rings (default 0.077: 8-vertex rings)\n"
  "  --straight-tolerance E   no ring inside a straight stretch its end cone stands for within E radii\n"
  "                           (default -1: a ring on every kept cross-section; 0.02: fewer vertices)\n"
  "  --influence-factor F     thinning: influence sphere radius / node radius (default 1)\n"
  "  --coverage-tolerance C   thinning keeps a sample whose ball sticks out of the cone replacing it by\n"
  "                           more than C of its radius (default 0.25; negative: off)\n"
  "  --representation-tolerance T\n"
  "                           refuse (misses_input, exit 3) an output that an input sample centre lies\n"
  "                           outside of by more than T local radii (default 1; negative: off)\n"
  "  --no-union               refuse inputs whose tubes overlap (crossing_branches, exit 3) instead of\n"
  "                           writing the union of the tubes (a triangle mesh)\n"
  "  --no-refine-overlaps     stage 2 leaves a mesh whose tubes overlap unmoved (the union then unites\n"
  "                           the stage-1 tubes; faster on large crossing inputs)\n"
  "  --no-fine-retry          return the compact result where it is misses_input or a union refused for a\n"
  "                           genus not the input's certain one (validation_failed), instead of meshing\n"
  "                           once more at --resolution fine and keeping that if valid (default: retry\n"
  "                           once, only without --resolution and --ring-tolerance)\n"
  "  --union-force            stage 2 pulls overlapping tubes to the union of all tubes rather than each\n"
  "                           to its own link and end junctions (the behaviour before 2026-12-17)\n"
  "  --repair-rounds N        validity repair: rounds of removing the cross-sections where the initial\n"
  "                           mesh intersects itself without an overlap of the input (default 8; 0: off)\n"
  "  --segmentation VOLUME    stage 2 pulls to this segmentation (.nii .nii.gz .nrrd .mha .mhd .inr): each\n"
  "                           vertex to the closest inside->outside transition along its normal, within\n"
  "                           max(1 local radius, 3 voxels); the centerline force where none; the report\n"
  "                           gives the distance to its surface before and after (mm and voxels)\n"
  "  --label L | --threshold T | --level-set | --nonzero   what is inside the segmentation (default:\n"
  "                           detected: negative reals a level set, whole numbers non-zero, [0,1] T=0.5)\n"
  "  --segmentation-measure-only   stage 2 pulls to the centerline alone; the segmentation is only measured\n"
  "  --volume-direction D     auto (default): the volume as stored, unless the centerline lies in it only\n"
  "                           without its direction matrix (ignore) or with world x, y negated (negate-xy:\n"
  "                           RAS against LPS, VMTK's aorta); then that, with a note; honour: as stored\n"
  "  --report FILE.json       write the full report (counts, checks, accuracy, timings) as JSON\n"
  "  --simplex-polygons       write the simplex mesh (degree-3 polygons, labelled) instead of its validated\n"
  "                           triangulation (.off .obj .ply .vtp); another tool's triangulation of these\n"
  "                           non-planar polygons is not checked and may intersect itself\n"
  "  --triangulate            deprecated, does nothing: triangles are the default output\n"
  "  --keep-invalid           write the mesh even when a validation check fails (exit code stays 3)\n"
  "  --no-accuracy            skip the accuracy measurement against the ideal surface\n"
  "  --ascii                  ASCII instead of binary for .ply .stl .vtp\n"
  "  --quiet                  print only errors\n"
  "reader options:\n"
  "  --format F               swc asc h5 vtp vtu vtk vmv gxl csv node pajek (default: from the extension:\n"
  "                           .asc Neurolucida, .h5 MorphIO/NeuroM HDF5, .net/.pajek Pajek)\n"
  "  --radius-array NAME      VTK: the point array holding the radius\n"
  "  --types T1,T2,...        SWC, ASC, HDF5: keep only these structure types (the soma is kept)\n"
  "  --edges FILE             CSV: the edge file of the pair\n"
  "  --repair-negative-radii  use |r| for negative radii instead of refusing the file\n"
  "  --strict                 refuse zero-length segments instead of merging them\n"
  "limits (0: none; a breached input cap is bad input, exit 2; an output cap exits 3):\n"
  "  --max-input-bytes N      bytes read from one file at most (default 1073741824, 1 GiB)\n"
  "  --max-line-length N      characters on one line of a text format at most (default 1048576)\n"
  "  --max-samples N          centerline samples at most (default 10000000)\n"
  "  --max-simplex-vertices N simplex mesh vertices at most, estimated before stage 1 (default 5000000)\n"
  "  --max-triangles N        output triangles at most, estimated before stage 1 (default 10000000)\n";

struct Usage_error : std::runtime_error { using std::runtime_error::runtime_error; };

struct Arguments
{
  std::string command, input, output, report, segmentation;
  CGAL_tubes::IO::Read_options read;
  CGAL_tubes::Tube_meshing_parameters mesh; // the library's defaults, which the options override
  bool simplex_polygons = false, keep_invalid = false, ascii = false, quiet = false;
};

double number(const std::string& flag, const std::string& value)
{
  char* end = nullptr;
  const double v = std::strtod(value.c_str(), &end);
  if(value.empty() || *end != '\0' || !std::isfinite(v)) throw Usage_error(flag + " needs a number, got '" + value + "'");
  return v;
}

/// A non-negative whole number (iterations, rigidity, SWC types): refused otherwise, because a cast
/// of -1 to std::size_t would silently ask for 2^64 - 1 refinement iterations.
std::size_t count(const std::string& flag, const std::string& value)
{
  const double v = number(flag, value);
  if(v < 0 || v != std::floor(v) || v > 1e9)
    throw Usage_error(flag + " needs a whole number between 0 and 1e9, got '" + value + "'");
  return std::size_t(v);
}

/// A cap (bytes, samples, triangles): a whole number, 0 meaning no cap.
std::uint64_t cap(const std::string& flag, const std::string& value)
{
  const double v = number(flag, value);
  if(v < 0 || v != std::floor(v) || v > 1e18)
    throw Usage_error(flag + " needs a whole number between 0 (no limit) and 1e18, got '" + value + "'");
  return v == 0 ? std::numeric_limits<std::uint64_t>::max() : std::uint64_t(v);
}
std::size_t size_cap(const std::string& flag, const std::string& value)
{
  return std::size_t(std::min<std::uint64_t>(cap(flag, value), std::numeric_limits<std::size_t>::max()));
}

/// The output caps of Tube_meshing_parameters, where 0 itself means no cap.
std::size_t output_cap(const std::string& flag, const std::string& value)
{
  const std::size_t v = size_cap(flag, value);
  return v == std::numeric_limits<std::size_t>::max() ? 0 : v;
}

Arguments parse(int argc, char** argv)
{
  Arguments a;
  if(argc < 2) throw Usage_error("no command");
  a.command = argv[1];
  for(int i = 2; i < argc; ++i)
  {
    const std::string arg = argv[i];
    auto value = [&]() -> std::string {
      if(i + 1 >= argc) throw Usage_error(arg + " needs a value");
      return argv[++i];
    };
    if(arg == "-o" || arg == "--output") a.output = value();
    else if(arg == "--report") a.report = value();
    else if(arg == "--segmentation") a.segmentation = value();
    else if(arg == "--label")
    {
      a.mesh.segmentation.mode = CGAL_tubes::Segmentation_mode::label;
      a.mesh.segmentation.label = number(arg, value());
    }
    else if(arg == "--threshold")
    {
      a.mesh.segmentation.mode = CGAL_tubes::Segmentation_mode::threshold;
      a.mesh.segmentation.threshold = number(arg, value());
    }
    else if(arg == "--level-set") a.mesh.segmentation.mode = CGAL_tubes::Segmentation_mode::level_set;
    else if(arg == "--nonzero") a.mesh.segmentation.mode = CGAL_tubes::Segmentation_mode::nonzero;
    else if(arg == "--segmentation-measure-only") a.mesh.segmentation.pull = false;
    else if(arg == "--volume-direction")
    {
      const std::string how = value();
      using D = CGAL_tubes::Volume_direction_policy;
      if(how == "auto") a.mesh.segmentation.direction = D::automatic;
      else if(how == "honour") a.mesh.segmentation.direction = D::honour;
      else if(how == "ignore") a.mesh.segmentation.direction = D::ignore;
      else if(how == "negate-xy") a.mesh.segmentation.direction = D::negate_xy;
      else throw Usage_error("--volume-direction takes auto, honour, ignore or negate-xy, got '" + how + "'");
    }
    else if(arg == "--iterations") a.mesh.refinement.iterations = count(arg, value());
    else if(arg == "--settle") a.mesh.refinement.settle_iterations = count(arg, value());
    else if(arg == "--alpha") a.mesh.refinement.alpha = number(arg, value());
    else if(arg == "--beta") a.mesh.refinement.beta = number(arg, value());
    else if(arg == "--gamma") a.mesh.refinement.gamma = number(arg, value());
    else if(arg == "--rigidity") a.mesh.refinement.rigidity = count(arg, value());
    else if(arg == "--fit")
    {
      const std::string how = value();
      if(how != "surface" && how != "vertices") throw Usage_error("--fit takes surface or vertices, got '" + how + "'");
      a.mesh.fit_surface = how == "surface";
    }
    else if(arg == "--creases")
    {
      const std::string how = value();
      if(how != "snap" && how != "off") throw Usage_error("--creases takes snap or off, got '" + how + "'");
      a.mesh.initial_mesh.snap_to_creases = how == "snap";
    }
    else if(arg == "--diagonals")
    {
      const std::string how = value();
      if(how != "near" && how != "shape") throw Usage_error("--diagonals takes near or shape, got '" + how + "'");
      a.mesh.triangulate_near_surface = how == "near";
    }
    else if(arg == "--resolution")
    {
      const std::string name = value();
      if(name != "compact" && name != "fine") throw Usage_error("--resolution takes compact or fine, got '" + name + "'");
      const std::size_t iterations = a.mesh.refinement.iterations;
      a.mesh = CGAL_tubes::tube_meshing_preset(name);
      a.mesh.refinement.iterations = iterations;
      a.mesh.fine_retry = false; // the resolution asked for is the one used (no fine retry)
    }
    else if(arg == "--ring-tolerance") a.mesh.initial_mesh.relative_chord_tolerance = number(arg, value());
    else if(arg == "--straight-tolerance") a.mesh.initial_mesh.straight_stretch_tolerance = number(arg, value());
    else if(arg == "--influence-factor") a.mesh.thinning.influence_factor = number(arg, value());
    else if(arg == "--coverage-tolerance") a.mesh.thinning.coverage_tolerance = number(arg, value());
    else if(arg == "--representation-tolerance") a.mesh.representation_tolerance = number(arg, value());
    else if(arg == "--repair-rounds") a.mesh.repair_rounds = count(arg, value());
    else if(arg == "--simplex-polygons") a.simplex_polygons = true;
    else if(arg == "--triangulate") {} // deprecated: the triangles it asked for are now the default
    else if(arg == "--no-union") a.mesh.unite_overlaps = false;
    else if(arg == "--no-refine-overlaps") a.mesh.refine_overlaps = false;
    else if(arg == "--no-fine-retry") a.mesh.fine_retry = false;
    else if(arg == "--union-force") a.mesh.overlap_force_per_link = false;
    else if(arg == "--keep-invalid") a.keep_invalid = true;
    else if(arg == "--no-accuracy") a.mesh.compute_accuracy = false;
    else if(arg == "--ascii") a.ascii = true;
    else if(arg == "--quiet") a.quiet = true;
    else if(arg == "--format") a.read.format = value();
    else if(arg == "--radius-array") a.read.radius_array = value();
    else if(arg == "--edges") a.read.edges_file = value();
    else if(arg == "--repair-negative-radii") a.read.repair_negative_radii = true;
    else if(arg == "--strict") a.read.strict = true;
    else if(arg == "--max-input-bytes") a.read.max_input_bytes = cap(arg, value());
    else if(arg == "--max-line-length") a.read.max_line_length = size_cap(arg, value());
    else if(arg == "--max-samples") a.read.max_samples = size_cap(arg, value());
    else if(arg == "--max-simplex-vertices") a.mesh.max_simplex_vertices = output_cap(arg, value());
    else if(arg == "--max-triangles") a.mesh.max_triangles = output_cap(arg, value());
    else if(arg == "--types")
    {
      std::stringstream ss(value());
      std::string t;
      while(std::getline(ss, t, ',')) a.read.swc_types.push_back(int(count("--types", t)));
    }
    else if(!arg.empty() && arg[0] == '-') throw Usage_error("unknown option " + arg);
    else if(a.input.empty()) a.input = arg;
    else throw Usage_error("unexpected argument " + arg);
  }
  if(a.input.empty()) throw Usage_error("no INPUT file");
  if(a.command == "mesh" && a.output.empty()) throw Usage_error("mesh needs -o OUTPUT");
  if(a.command == "mesh")
  {
    // Refuse an unknown output extension now, not after minutes of meshing.
    std::string format;
    try { format = CGAL_tubes::IO::resolve_mesh_format(a.output); }
    catch(const CGAL_tubes::IO::Write_error& e) { throw Usage_error(e.what()); }
    if(a.simplex_polygons && format == "stl")
      throw Usage_error("--simplex-polygons: STL stores triangles only; write .off .obj .ply or .vtp");
  }
  return a;
}

/// Writes text to `path` through a temporary and a rename: a failure never leaves a partial file.
void write_text_atomically(const std::string& path, const std::string& text)
{
  const std::string tmp = path + ".tmp-" + std::to_string(::getpid());
  {
    std::ofstream out(tmp, std::ios::binary);
    out << text;
    out.close();
    if(!out)
    {
      std::remove(tmp.c_str());
      throw CGAL_tubes::IO::Write_error(path, "cannot write the file");
    }
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if(ec)
  {
    std::remove(tmp.c_str());
    throw CGAL_tubes::IO::Write_error(path, ec.message());
  }
}

/// `info` on a volume: what a user checks before handing it to the segmentation force (does the
/// world box cover the centerline, is it a label map or a level set).
int info_volume(const Arguments& a)
{
  const CGAL_tubes::Volume_image v = CGAL_tubes::IO::read_volume(a.input);
  float lo = std::numeric_limits<float>::infinity(), hi = -lo;
  std::size_t nonzero = 0, negative = 0;
  for(float x : v.values)
  {
    lo = std::min(lo, x);
    hi = std::max(hi, x);
    nonzero += x != 0;
    negative += x < 0;
  }
  std::array<double, 3> bmin, bmax;
  bmin.fill(std::numeric_limits<double>::infinity());
  bmax.fill(-std::numeric_limits<double>::infinity());
  for(int c = 0; c < 8; ++c)
  {
    const std::array<double, 3> ijk{{(c & 1) ? double(v.size[0] - 1) : 0.0, (c & 2) ? double(v.size[1] - 1) : 0.0,
                                     (c & 4) ? double(v.size[2] - 1) : 0.0}};
    const auto w = v.world_of_index(ijk);
    for(int r = 0; r < 3; ++r) { bmin[r] = std::min(bmin[r], w[r]); bmax[r] = std::max(bmax[r], w[r]); }
  }
  const double total = double(v.voxel_count());
  std::cout << "file:        " << a.input << " (" << CGAL_tubes::IO::volume_format_of(a.input) << " volume)\n"
            << "size:        " << v.size[0] << " x " << v.size[1] << " x " << v.size[2] << " (" << v.voxel_count()
            << " voxels)\n"
            << "spacing:     " << v.spacing[0] << " " << v.spacing[1] << " " << v.spacing[2] << "\n"
            << "origin:      " << v.origin[0] << " " << v.origin[1] << " " << v.origin[2] << " (centre of voxel 0)\n"
            << "direction:  ";
  for(int c = 0; c < 3; ++c)
    std::cout << " " << "ijk"[c] << " (" << v.direction[0][c] << ", " << v.direction[1][c] << ", " << v.direction[2][c] << ")";
  std::cout << "\nworld frame: " << (v.space.empty() ? "none given by the file" : v.space) << "\n"
            << "pixel type:  " << v.pixel_type << "\n"
            << "values:      " << lo << " .. " << hi << "\n"
            << "foreground:  " << nonzero << " non-zero voxels (" << std::setprecision(3) << 100.0 * double(nonzero) / total
            << "%)" << std::setprecision(6) << "\n";
  if(v.pixel_type.compare(0, 5, "float") == 0)
    std::cout << "negative:    " << negative << " voxels (the inside of a level set)\n";
  std::cout << "world box:   [" << bmin[0] << ", " << bmax[0] << "] x [" << bmin[1] << ", " << bmax[1] << "] x ["
            << bmin[2] << ", " << bmax[2] << "] (voxel centres)\n";
  return 0;
}

int info(const Arguments& a)
{
  if(!CGAL_tubes::IO::volume_format_of(a.input).empty()) return info_volume(a);
  const auto in = CGAL_tubes::IO::read_centerline<K>(a.input, a.read);
  const auto& g = in.graph;
  const auto t = CGAL_tubes::make_centerline_topology(g, CGAL_tubes::centerline_point_map(g),
                                                      CGAL_tubes::centerline_radius_map(g), in.roots);
  std::map<std::size_t, std::size_t> orders;
  std::size_t branching = 0, ends = 0;
  for(std::size_t n = 0; n < t.nodes.size(); ++n)
  {
    const std::size_t deg = t.nodes[n].links.size();
    if(deg == 1) ++ends;
    const std::size_t c = t.number_of_children(n);
    if(c >= 2) { ++orders[c]; ++branching; }
  }
  double rmin = std::numeric_limits<double>::infinity(), rmax = 0;
  for(std::size_t v = 0; v < num_vertices(g); ++v)
  {
    rmin = std::min(rmin, CGAL::to_double(g[v].radius));
    rmax = std::max(rmax, CGAL::to_double(g[v].radius));
  }
  std::cout << "file:        " << a.input << " (" << in.format << ")\n"
            << "samples:     " << num_vertices(g) << "\n"
            << "segments:    " << num_edges(g) << "\n"
            << "trees:       " << t.trees.size() << "\n"
            << "nodes:       " << t.nodes.size() << " (" << branching << " furcations, " << ends << " ends)\n"
            << "branches:    " << t.links.size() << "\n"
            << "furcations:  ";
  if(orders.empty()) std::cout << "none";
  for(const auto& o : orders) std::cout << o.second << " of order " << o.first << "  ";
  std::cout << "\nradius:      " << rmin << " .. " << rmax << "\n"
            << "cycles:      " << t.cycle_rank() << (t.cycle_rank() ? " (the graph is not a tree)" : "") << "\n";
  if(t.merged_retraced_samples > 0)
    std::cout << "retraced:    " << t.merged_retraced_samples
              << " sample(s) on a neighbour's twin merged into it (out-and-back spikes; manual section 2)\n";
  std::cout << "problems:    " << (in.warnings.empty() ? "none" : std::to_string(in.warnings.size())) << "\n";
  for(const auto& w : in.warnings) std::cout << "  warning: " << w << "\n";
  for(const auto& w : in.notes) std::cout << "note:        " << w << "\n";
  return 0;
}

/// What the segmentation force did: the mode and why, the placement decision, the distances.
void print_segmentation(std::ostream& out, const CGAL_tubes::Segmentation_report& s)
{
  out << "segmentation " << s.source << ": " << s.mode << (s.mode_detected ? " (detected: " + s.mode_reason + ")" : "")
      << "; ";
  if(s.vertices == 0) out << "measured only (stage 2 pulled to the centerline)\n";
  else out << s.vertices_on_segmentation << " of " << s.vertices << " vertices pulled to it in the last iteration\n";
  if(!s.placement_note.empty()) out << "note: " << s.placement_note << "\n";
  if(s.has_before) out << "  before refinement: " << s.before.summary() << "\n";
  if(s.has_after) out << "  after:             " << s.after.summary() << "\n";
}

int mesh(const Arguments& a)
{
  using clock = std::chrono::steady_clock;
  const auto start = clock::now();
  auto ms = [](clock::time_point s) { return std::chrono::duration<double, std::milli>(clock::now() - s).count(); };
  const auto in = CGAL_tubes::IO::read_centerline<K>(a.input, a.read);
  const double read_ms = ms(start);
  if(!a.quiet) for(const auto& w : in.warnings) std::cerr << a.input << ": warning: " << w << "\n";
  if(!a.quiet) for(const auto& w : in.notes) std::cerr << a.input << ": note: " << w << "\n";
  const auto& g = in.graph;
  Mesh simplex, triangles;
  auto labels = simplex.add_property_map<Mesh::Face_index, CGAL_tubes::Tube_face_label>("f:label").first;
  auto tri_labels = triangles.add_property_map<Mesh::Face_index, CGAL_tubes::Tube_face_label>("f:label").first;
  CGAL_tubes::Tube_meshing_parameters p = a.mesh;
  if(!a.segmentation.empty())
    p.segmentation.volume = std::make_shared<const CGAL_tubes::Volume_image>(CGAL_tubes::IO::read_volume(a.segmentation));
  if(!a.quiet && p.refinement.iterations >= 20)
    p.progress = [&](const CGAL_tubes::Refinement_iteration_stats& s) {
      if(s.iteration % 10 == 0 || s.iteration == p.refinement.iterations)
        std::cerr << "refinement: iteration " << s.iteration << "/" << p.refinement.iterations
                  << ", max displacement " << s.max_displacement << "\n";
    };
  namespace params = CGAL_tubes::parameters;
  CGAL_tubes::Tube_meshing_report report = CGAL_tubes::make_tube_mesh(
    g, simplex, triangles,
    params::meshing_parameters(p).roots(in.roots).face_patch_map(labels).triangle_patch_map(tri_labels));
  report.timings_ms["read"] = read_ms;
  if(report.status == CGAL_tubes::Tube_meshing_status::INVALID_INPUT)
  {
    std::cerr << report.message << "\n";
    return 2; // bad input (the segmentation's placement or contents): nothing was built
  }

  // A union is valid as triangles only: the simplex mesh is the one before it, which intersects
  // itself where the input's tubes overlap.
  const bool simplex_polygons = a.simplex_polygons;
  const bool polygons_invalid = simplex_polygons && report.output == "union";
  const bool write = (report.valid() && !polygons_invalid) || a.keep_invalid;
  // Over an output cap there is no mesh at all, not even an invalid one to keep.
  const bool over_limit = report.status == CGAL_tubes::Tube_meshing_status::OUTPUT_LIMIT_EXCEEDED;
  const auto w0 = clock::now();
  if(write && !over_limit && report.initial_mesh.ok())
  {
    // The triangles are what validation checked; the polygons are only as good as the
    // triangulation a reader chooses for them (non-planar hexagons), hence opt-in.
    CGAL_tubes::IO::Write_options wo;
    wo.binary = !a.ascii;
    wo.comment = std::string("CGAL_tubes ") +
                 (simplex_polygons ? polygons_invalid ? "simplex mesh (polygons) before the union, INVALID"
                                                      : "simplex mesh (polygons)"
                                     : report.valid() ? "validated triangle mesh" : "triangle mesh that FAILED validation") +
                 " of " + a.input;
    if(simplex_polygons) CGAL_tubes::IO::write_tube_mesh(a.output, simplex, wo, labels);
    else CGAL_tubes::IO::write_tube_mesh(a.output, triangles, wo, tri_labels);
  }
  report.timings_ms["write"] = ms(w0);
  report.timings_ms["total"] = ms(start);
  report.memory = CGAL_tubes::internal::current_memory_usage();  // with the writing
  if(!a.report.empty())
  {
    std::ostringstream os;
    report.write_json(os);
    write_text_atomically(a.report, os.str());
  }
  if(!a.quiet || !report.valid() || polygons_invalid)
  {
    std::ostream& out = report.valid() && !polygons_invalid ? std::cout : std::cerr;
    out << a.input << ": " << report.trees << " tree" << (report.trees > 1 ? "s" : "") << ", " << report.links
        << " branches, " << report.samples << " samples (" << report.thinning.samples_after << " after thinning)\n";
    if(report.initial_mesh.ok() && !over_limit)
    {
      out << "simplex mesh: " << report.vertices << " vertices, " << report.edges << " edges, " << report.faces
          << " faces; triangulation: " << report.triangles << " triangles\n";
      if(report.refined)
      {
        const auto& r = report.refinement;
        if(r.input_self_intersects)
          out << "refinement: not run (the stage-1 mesh intersects itself)\n";
        else
        {
          out << "refinement: " << r.iterations << " iterations, "
              << (r.converged ? "converged" : "not converged") << " (last max displacement "
              << r.max_displacement / r.mean_edge_length << " mean edge lengths), " << r.back_offs
              << " back-offs, " << r.pinned_vertices << " pinned vertices, " << r.settled_vertices
              << " settled";
          if(r.initial_allowed_intersections > 0)
            out << ", " << r.initial_allowed_intersections << " -> " << r.allowed_intersections
                << " intersecting polygon pairs allowed where the input overlaps";
          if(report.has_initial_accuracy && report.has_accuracy)
            out << "; mean deviation " << report.initial_accuracy.mean_rel() << " -> " << report.accuracy.mean_rel();
          out << "; min angle " << report.initial_min_triangle_angle << " -> " << report.validation.min_triangle_angle
              << " deg\n";
        }
      }
      if(report.overlap_union.attempted)
      {
        const auto& u = report.overlap_union;
        out << "union: " << (u.united ? "" : "FAILED, ") << u.united_link_pairs << " overlapping link pair(s), "
            << report.validation.components.size() << " component(s), genus";
        for(long long g : u.genus) out << ' ' << g;
        out << ", " << u.cavities_removed << " cavit" << (u.cavities_removed == 1 ? "y" : "ies") << " removed, ";
        if(u.strays_removed > 0) out << u.strays_removed << " stray piece(s) of folded faces removed, ";
        out << u.triangles << " triangles (written as triangles)\n";
      }
      out << report.validation.summary();
      if(report.has_accuracy) out << report.accuracy.summary();
      if(report.has_segmentation) print_segmentation(out, report.segmentation);
    }
    out << to_string(report.status) << ": " << report.message << "\n";
    if(write && !over_limit && report.initial_mesh.ok())
      out << "wrote " << a.output << " (" << (a.simplex_polygons ? num_faces(simplex) : num_faces(triangles))
          << (a.simplex_polygons ? " simplex polygons" : " triangles")
          << (report.valid() && !polygons_invalid ? "" : "; INVALID, kept by --keep-invalid") << ")\n";
    else if(!report.initial_mesh.ok() || over_limit)
      out << "nothing written (no mesh was built)\n";
    else if(polygons_invalid)
      out << "nothing written: the input's tubes overlap, its valid mesh is their union, a triangle mesh;"
             " the simplex polygons before the union intersect themselves (write without --simplex-polygons,"
             " or add --keep-invalid to write them anyway)\n";
    else if(!report.valid()) out << "nothing written (use --keep-invalid to write it anyway)\n";
  }
  return report.valid() && !polygons_invalid ? 0 : 3;
}

} // namespace

int main(int argc, char** argv)
{
  try
  {
    if(argc >= 2 && (std::string(argv[1]) == "--help" || std::string(argv[1]) == "-h" || std::string(argv[1]) == "help"))
    {
      std::cout << usage_text;
      return 0;
    }
    if(argc >= 2 && std::string(argv[1]) == "--version")
    {
      std::cout << "cgal_tubes 0.1.0\n";
      return 0;
    }
    const Arguments a = parse(argc, argv);
    if(a.command == "info") return info(a);
    if(a.command == "mesh") return mesh(a);
    throw Usage_error("unknown command '" + a.command + "'");
  }
  catch(const Usage_error& e)
  {
    std::cerr << "cgal_tubes: " << e.what() << "\n\n" << usage_text;
    return 1;
  }
  catch(const CGAL_tubes::IO::Read_error& e)
  {
    std::cerr << e.what() << "\n";
    return 2;
  }
  catch(const CGAL_tubes::IO::Write_error& e)
  {
    std::cerr << e.what() << "\n";
    return 4;
  }
  catch(const std::bad_alloc&)
  {
    std::cerr << "cgal_tubes: out of memory\n";
    return 5;
  }
  catch(const std::exception& e)
  {
    std::cerr << "cgal_tubes: internal error: " << e.what() << "\n";
    return 5;
  }
}
