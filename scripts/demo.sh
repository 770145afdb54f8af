#!/usr/bin/env bash
# Sets up (packages + build) and runs the main job on an embedded default:
# generates two shapes, extracts their skeletons and writes files you can open:
#   demo_out/{quadruped,humanoid}.obj            the meshes
#   demo_out/*.skeleton.json / *.skeleton.obj    the skeletons (JSON format: docs/skeleton_format.md)
#   demo_out/*.png                               pictures of mesh + skeleton
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
OUT="${1:-demo_out}"
./build/bin/symcorr demo --out "$OUT" --verbose
for name in quadruped humanoid; do
  PYTHONPATH=build/python /usr/bin/python3 scripts/plot_skeleton.py "$OUT/$name.obj" "$OUT/$name.skeleton.json" \
    "$OUT/$name.png" --title "$name" --views front,side,top
done
echo "demo written to $OUT/ (open the .png files, or the .obj files in Blender / MeshLab)"
