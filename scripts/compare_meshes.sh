#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# Same results? Runs benchmark/regression_meshes for two builds and compares what they wrote, byte
# for byte. Usage: scripts/compare_meshes.sh OLD NEW [regression_meshes options]
#   OLD and NEW are build directories, or folders of outputs that regression_meshes wrote before
#   (so a baseline is computed once), e.g. scripts/compare_meshes.sh ../baseline build --random=20
# With no files among the options, every supported file under ../shared/data is meshed too.
# Exit 0 when every output is identical; otherwise the differing names are listed.
set -euo pipefail
old=$1; new=$2; shift 2
args=("$@")
have_files=0
for a in "${args[@]}"; do [[ $a == --* ]] || have_files=1; done
if [ $have_files -eq 0 ]; then
  data=${CGAL_TUBES_SHARED_DATA:-$(dirname "$0")/../../shared/data}
  for f in "$data"/swc/*.swc "$data"/vessels/*.swc "$data"/vessels/*.vtp "$data"/vessels/*.vtk \
           "$data"/vessels/*.xml "$data"/vessels/*.node "$data"/vessels/*_edges.csv; do
    [ -e "$f" ] && args+=("$f")
  done
fi
out=$(mktemp -d)
for side in old new; do
  dir=$old; [ $side = new ] && dir=$new
  if [ -f "$dir/CMakeCache.txt" ]; then
    cmake --build "$dir" --target regression_meshes > /dev/null
    "$dir/bin/regression_meshes" "$out/$side" "${args[@]}" > "$out/$side.log"
  else
    ln -s "$(cd "$dir" && pwd)" "$out/$side"
  fi
done
# Only the inputs both sides meshed are compared (a baseline may hold more than a quick run).
status=0; n=0
for f in "$out/new"/*; do
  name=$(basename "$f"); n=$((n + 1))
  if ! cmp -s "$f" "$out/old/$name"; then echo "differs: $name"; status=1; fi
done
if [ $status -eq 0 ]; then
  echo "compare_meshes: all $n files identical"
  rm -rf "$out"
else
  echo "compare_meshes: differences (outputs kept in $out)"
  exit 1
fi
