#!/bin/sh
# SPDX-License-Identifier: GPL-3.0-or-later
# The README's picture: the shipped DS1-like sample meshed by the command line (defaults), its
# simplex mesh (every vertex of degree 3; the validated output is its triangulation) rendered with
# the polygons' edges by doc/render_mesh.py (Python's standard library only).
#   doc/make_picture.sh [BUILD_DIR (default build)]
set -eu
source_dir=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-"$source_dir/build"}
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
"$build/bin/cgal_tubes" mesh "$source_dir/data/ds1_artificial.swc" -o "$tmp/ds1.off" --simplex-polygons --quiet
python3 "$source_dir/doc/render_mesh.py" "$tmp/ds1.off" "$source_dir/doc/ds1.png" --size=720,400 --view="${VIEW:-30,25}" --edges
echo "wrote $source_dir/doc/ds1.png"
