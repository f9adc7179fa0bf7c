#!/usr/bin/env bash
# Compares the centerlines two lumen builds extract, byte for byte, on lumen-synth meshes
# (helix, irregular helix, colon open and closed, Y and tree open and closed, hairpin) and on
# every mesh in ../shared/data/real (where present), with both methods and --trunk.
#
#   benches/scripts/compare_centerlines.sh OLD/lumen NEW/lumen [WORKDIR]
#
# A speed-up must not move a point: prints one line per case and exits 1 if any differs.
set -euo pipefail
old=$1 new=$2
work=${3:-$(mktemp -d)}
real=${LUMEN_REAL_DATA:-$(dirname "$0")/../../../shared/data/real}
mkdir -p "$work"

synth() { "$new" synth "$@" -q; }
synth helix --triangles 50000 -o "$work/helix.ply"
synth helix --irregular --triangles 50000 -o "$work/helix_irregular.ply"
synth colon --triangles 300000 --seed 1 -o "$work/colon.ply"
synth colon --triangles 300000 --seed 2 --closed -o "$work/colon_closed.ply"
synth y --triangles 100000 -o "$work/y.ply"
synth y --triangles 100000 --closed -o "$work/y_closed.ply"
synth tree --triangles 100000 -o "$work/tree.ply"
synth tree --triangles 100000 --closed -o "$work/tree_closed.ply"
synth hairpin -o "$work/hairpin.ply"
synth hairpin --closed -o "$work/hairpin_closed.ply"

inputs=("$work"/*.ply)
if [ -d "$real" ]; then
  inputs+=("$real"/*.ply "$real"/gca00060/*.vtk)
else
  echo "note: $real not found; synthetic meshes only" >&2
fi

status=0
for mesh in "${inputs[@]}"; do
  for options in "" "--method paper" "--trunk"; do
    name=$(basename "$mesh")
    a="$work/old_${name}_${options// /}.csv" b="$work/new_${name}_${options// /}.csv"
    # A failure must fail the same way in both builds.
    ra=0 rb=0
    "$old" extract "$mesh" -o "$a" -q $options 2>/dev/null || ra=$?
    "$new" extract "$mesh" -o "$b" -q $options 2>/dev/null || rb=$?
    if [ "$ra" != "$rb" ]; then
      echo "DIFFERS  $name $options: exit $ra, now $rb"; status=1
    elif [ "$ra" != 0 ]; then
      echo "same     $name $options (both exit $ra)"
    elif cmp -s "$a" "$b"; then
      echo "same     $name $options"
    else
      echo "DIFFERS  $name $options"; status=1
    fi
  done
done
exit $status
