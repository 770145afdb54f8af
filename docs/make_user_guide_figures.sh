#!/usr/bin/env bash
# Renders the user-guide screenshots (docs/images/ug_*.png) with Blender's real UI in a virtual
# X display (xvfb), on the cow and camel of Debian's CGAL sample meshes (package libcgal-demo).
set -euo pipefail
cd "$(dirname "$0")/.."
TMP="$(mktemp -d)"
trap 'rm -rf "$TMP"' EXIT
tar -xzf /usr/share/doc/libcgal-dev/data.tar.gz -C "$TMP" --strip-components=2 data/meshes/cow.off data/meshes/camel.off
# install the add-on (with its compiled module) into a scratch user-scripts folder, as a user would
/usr/bin/python3 scripts/install_addon.py --target "$TMP/scripts/addons" >/dev/null
export BLENDER_USER_SCRIPTS="$TMP/scripts"
# a .blend given on the command line keeps the splash screen away
blender -b --factory-startup -noaudio --python-expr "import bpy; bpy.ops.wm.save_as_mainfile(filepath='$TMP/start.blend')" >/dev/null
xvfb-run -a -s "-screen 0 1400x860x24" blender --factory-startup -noaudio --enable-event-simulate -p 0 0 1400 860 "$TMP/start.blend" \
  -P docs/user_guide_shots.py -- "$TMP" docs/images 2>&1 | grep "\[shots\]\|Error\|Traceback" || true
ls -la docs/images/ug_*.png
