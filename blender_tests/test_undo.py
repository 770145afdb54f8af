"""Undo works for every operator. Undo needs a window, so this runs Blender with its UI under Xvfb."""
import json
import os
import shutil
import subprocess

import bpy
import pytest

from conftest import ROOT

DATA_CHANGING = ["extract_skeleton", "show_structure", "match_selected", "inspect_link", "clear", "draw_links",
                 "import_skeleton", "transfer_rig"]


@pytest.mark.skipif(not bpy.app.binary_path, reason="needs a Blender executable with its UI; the bpy module has none")
def test_undo_restores_the_scene_after_every_operator(tmp_path):
    xvfb = shutil.which("xvfb-run")
    assert xvfb, "xvfb-run is missing: run scripts/setup.sh (package xvfb)"
    start = tmp_path / "start.blend"
    bpy.ops.wm.save_as_mainfile(filepath=str(start))  # opening a file keeps the splash screen away
    r = subprocess.run([xvfb, "-a", "-s", "-screen 0 1280x800x24", bpy.app.binary_path, "--factory-startup",
                        "-noaudio", str(start), "-P", os.path.join(ROOT, "blender_tests", "ui", "undo_steps.py"),
                        "--", str(tmp_path)], capture_output=True, text=True, timeout=300)
    lines = [line for line in r.stdout.splitlines() if line.startswith("UNDO ")]
    assert r.returncode == 0 and lines, r.stdout[-3000:] + r.stderr[-3000:]
    report = json.loads(lines[0][5:])
    for name in DATA_CHANGING:
        assert report[name]["changed"], (name, report)
        assert report[name]["restored"], (name, report)
    assert report["export_skeleton"]["restored"]
    assert report["update_skeleton"]["restored"]
