#!/usr/bin/env bash
# The whole demo, headless: installs the packages and builds (scripts/setup.sh), takes two
# quadrupeds from Debian's CGAL sample meshes (package libcgal-demo: cow.off, camel.off),
# then in Blender: imports them, extracts their skeletons, matches them, draws the links,
# saves a .blend and renders a PNG. Output in demo_out/ (or the folder given as $1):
#   demo_out/demo.blend      open it in Blender (SymCorr collection: links; <name>.skeleton: editable skeletons)
#   demo_out/demo.png        the rendered picture
#   demo_out/match.json      the result (symcorr.match/1, docs/match_format.md)
#   demo_out/{cow,camel}.off the two input meshes
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
OUT="${1:-demo_out}"
SOURCE="${SYMCORR_DEMO_SOURCE:-cow}"
TARGET="${SYMCORR_DEMO_TARGET:-camel}"
mkdir -p "$OUT"
DATA=/usr/share/doc/libcgal-dev/data.tar.gz
tar -xzf "$DATA" -C "$OUT" --strip-components=2 "data/meshes/$SOURCE.off" "data/meshes/$TARGET.off"
blender -b --factory-startup -noaudio -P addon/symcorr_blender/cli.py -- \
  match "$OUT/$SOURCE.off" "$OUT/$TARGET.off" --up y \
  --out "$OUT/demo.blend" --json "$OUT/match.json" --render "$OUT/demo.png" 2>&1 \
  | grep -v "EGL\|surfaceless\|^$" || { echo "demo failed"; exit 1; }
test -s "$OUT/demo.png" || { echo "demo failed: no picture"; exit 1; }
echo "demo written to $OUT/: demo.png (picture), demo.blend (open in Blender), match.json (result)"
