#!/usr/bin/env bash
# Scores `lumen extract --trunk` on the real intestines of ../shared/data/real against the
# authors' midlines, with ../shared/tools/midline_coverage.py (each midline point's radius
# from the surface's own vertices; covered when the centerline passes within half of it), on
# each surface as given and subdivided K times (4^K the triangles; scored on the original),
# or, for a level rF, remeshed isotropically at about F times the triangles (remesh.py:
# another triangulation of the same anatomy; needs pymeshlab).
#
#   benches/scripts/real_coverage.sh LUMEN [K|rF...]      (default: 0 1 2)
#
# Prints one line per surface and K: coverage, length over the midline's. Needs numpy, scipy.
set -euo pipefail
lumen=$1; shift
levels=("${@:-0 1 2}")
here=$(cd "$(dirname "$0")" && pwd)
shared=${LUMEN_SHARED:-$here/../../../shared}
real=$shared/data/real g=$shared/data/real/gca00060
score=$shared/tools/midline_coverage.py
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
# name, surface, midline, its stretch for the surface (README.md of data/real)
cases=(
  "A-DSJ $g/large-intestine-A-DSJ.vtk $g/large_intestine_path.jsn 0 914"
  "DSJ-SF- $g/large-intestine-DSJ-SF-.vtk $g/large_intestine_path.jsn 910 1223"
  "SF+-HF- $g/large-intestine-SF+-HF-.vtk $g/large_intestine_path.jsn 1266 1352"
  "HF+-ICVc $g/large-intestine-HF+-ICVc.vtk $g/large_intestine_path.jsn 1394 1551"
  "ICVc-AO $g/large-intestine-ICVc-AO.vtk $g/large_intestine_path.jsn 1548 1608"
  "ICVi-I $g/small-intestine-ICVi-I.vtk $g/small_intestine_path.jsn 3 202"
  "00020-ileum $real/gca00020_small_intestine_ileum.ply $real/reference_centerlines/gca00020_small_intestine_path.jsn"
  # the whole large intestine's midline, clipped to its points nearest the segment's openings
  "00020-DSJ-SF- $real/gca00020_colon_descending_DSJ-SF-.ply $real/reference_centerlines/gca00020_large_intestine_path.jsn 1366 2361"
  "00090-large $real/gca00090_large_intestine_20k.ply $real/reference_centerlines/gca00090_large_intestine_path.jsn"
  "00090-small $real/gca00090_small_intestine_20k.ply $real/reference_centerlines/gca00090_small_intestine_path.jsn"
)
for k in ${levels[*]}; do
  for c in "${cases[@]}"; do
    read -r name surface midline lo hi <<<"$c"
    mesh=$surface label=4^$k
    if [[ $k == r* ]]; then
      label=$k
      python3 "$here/subdivide.py" "$surface" "$work/$name.ply" 0
      mesh=$work/$name-$k.ply
      python3 "$here/remesh.py" "$work/$name.ply" "$mesh" "${k#r}" >/dev/null
    elif [ "$k" != 0 ]; then
      mesh=$work/$name-$k.ply
      python3 "$here/subdivide.py" "$surface" "$mesh" "$k"
    fi
    "$lumen" extract "$mesh" --trunk -q -o "$work/$name.csv" 2>/dev/null
    range=()
    [ -n "${lo:-}" ] && range=(--range "$lo" "$hi")
    python3 "$score" "$surface" "$work/$name.csv" "$midline" "${range[@]}" |
      python3 -c "import json, sys; d = json.load(sys.stdin); print('%-12s $label  coverage %.3f  length %.3f' % ('$name', d['coverage'], d['length_ratio']))"
  done
done
