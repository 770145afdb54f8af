"""The headless entry (cli.py in a separate Blender process) and installing the add-on from the build."""
import json
import os
import subprocess
import sys
import zipfile

import bpy
import numpy as np
import pytest

from conftest import ROOT, shape_arrays

CLI = os.path.join(ROOT, "addon", "symcorr_blender", "cli.py")
BLENDER = bpy.app.binary_path  # empty under the bpy module (Blender as a Python module)
needs_executable = pytest.mark.skipif(not BLENDER, reason="needs a Blender executable; the bpy module has none")


def run_blender(args, env=None, timeout=300):
    cmd = [BLENDER, "-b", "--factory-startup", "-noaudio", *args]
    return subprocess.run(cmd, capture_output=True, text=True, timeout=timeout, env=env)


def run_cli(args, env=None, timeout=300):
    """The headless entry as pipelines run it: ``blender -b -P cli.py -- …`` in a Blender executable,
    ``python cli.py …`` with the interpreter that has the bpy module."""
    if BLENDER:
        return run_blender(["-P", CLI, "--", *args], env=env, timeout=timeout)
    return subprocess.run([sys.executable, CLI, *args], capture_output=True, text=True, timeout=timeout, env=env)


@pytest.fixture(scope="module")
def shape_files(tmp_path_factory):
    import symcorr

    d = tmp_path_factory.mktemp("shapes")
    V, F = shape_arrays("quadruped")
    paths = {}
    for ext in ("obj", "off", "ply", "stl"):
        paths[ext] = str(d / f"quadruped.{ext}")
        symcorr.write_mesh(paths[ext], V, F)
    V2, F2 = shape_arrays("quadruped", voxel=0.035)
    paths["other"] = str(d / "quadruped_coarse.off")
    symcorr.write_mesh(paths["other"], V2, F2)
    return paths


def test_cli_match_writes_blend_json_and_render(shape_files, tmp_path):
    out = tmp_path / "result.blend"
    js = tmp_path / "result.json"
    png = tmp_path / "result.png"
    r = run_cli(["match", shape_files["obj"], shape_files["other"], "--out", str(out),
                     "--json", str(js), "--render", str(png), "--resolution", "480x270", "--structure"])
    assert r.returncode == 0, r.stdout[-3000:] + r.stderr[-3000:]
    result = json.loads(js.read_text())
    assert result["format"] == "symcorr.match/1"
    assert len(result["matches"]) >= 6
    assert result["source"]["vertex_count"] == len(shape_arrays("quadruped")[0])
    assert out.stat().st_size > 0
    img = bpy.data.images.load(str(png))
    try:
        w, h = img.size
        assert (w, h) == (480, 270)
        px = np.empty(w * h * 4, dtype=np.float32)
        img.pixels.foreach_get(px)
        rgb = px.reshape(-1, 4)[:, :3]
        background = rgb[0]  # a corner pixel
        differs = np.abs(rgb - background).max(axis=1) > 0.1
        assert differs.mean() > 0.05  # not blank: shapes and links cover part of the picture
        assert rgb.std() > 0.02
        # some pixels carry the link colours (saturated), not only greys
        sat = rgb.max(axis=1) - rgb.min(axis=1)
        assert (sat > 0.15).mean() > 0.002
    finally:
        bpy.data.images.remove(img)


@pytest.mark.parametrize("ext", ["off", "ply", "stl"])
def test_cli_reads_every_format(shape_files, tmp_path, ext):
    js = tmp_path / f"r_{ext}.json"
    r = run_cli(["match", shape_files[ext], shape_files["obj"], "--out",
                     str(tmp_path / f"r_{ext}.blend"), "--json", str(js)])
    assert r.returncode == 0, r.stdout[-2000:] + r.stderr[-2000:]
    result = json.loads(js.read_text())
    if ext != "stl":  # STL stores no shared vertices: the reader welds them, the count may differ
        assert result["source"]["vertex_count"] == result["target"]["vertex_count"]
    assert len(result["matches"]) >= 6


def test_cli_exit_codes(shape_files, tmp_path):
    r = run_cli(["match", str(tmp_path / "missing.off"), shape_files["obj"], "--out",
                     str(tmp_path / "x.blend")])
    assert r.returncode == 2 and "no such file" in r.stderr
    r = run_cli(["match", shape_files["obj"]])
    assert r.returncode == 1 and "usage" in r.stderr
    bad = tmp_path / "nan.off"
    bad.write_text("OFF\n3 1 0\n0 0 0\nnan 1 0\n0 0 1\n3 0 1 2\n")
    r = run_cli(["match", str(bad), shape_files["obj"], "--out", str(tmp_path / "x.blend")])
    assert r.returncode == 2 and "nan" in r.stderr.lower()
    assert not (tmp_path / "x.blend").exists()
    # Outputs in a missing folder are refused before the work, not with a traceback after it.
    r = run_cli(["match", shape_files["obj"], shape_files["off"], "--out",
                     str(tmp_path / "x.blend"), "--json", str(tmp_path / "missing" / "r.json")])
    assert r.returncode == 2 and "does not exist" in r.stderr and "Traceback" not in r.stderr
    assert not (tmp_path / "x.blend").exists()
    # A truncated file names the line where it ends.
    cut = tmp_path / "cut.off"
    text = open(shape_files["off"]).read()
    cut.write_text(text[: len(text) * 3 // 4])  # a quarter of the face rows missing
    r = run_cli(["match", str(cut), shape_files["obj"], "--out", str(tmp_path / "x.blend")])
    assert r.returncode == 2 and "line" in r.stderr
    assert not (tmp_path / "x.blend").exists()


@needs_executable
def test_install_into_user_scripts_and_enable(tmp_path):
    """Install with scripts/install_addon.py into a scratch user-scripts folder, then enable it in a fresh Blender."""
    scripts = tmp_path / "scripts"
    addons = scripts / "addons"
    r = subprocess.run([sys.executable, os.path.join(ROOT, "scripts", "install_addon.py"), "--target", str(addons)],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stdout + r.stderr
    assert (addons / "symcorr_blender" / "lib" / "symcorr" / "__init__.py").exists()
    env = dict(os.environ, BLENDER_USER_SCRIPTS=str(scripts))
    env.pop("PYTHONPATH", None)
    check = ("import bpy, symcorr, sys; assert hasattr(bpy.ops.symcorr, 'match_selected'); "
             "print('MODULE=' + symcorr.__file__); sys.stdout.flush()")
    r = run_blender(["--addons", "symcorr_blender", "--python-expr", check], env=env)
    assert "MODULE=" in r.stdout, r.stdout[-2000:] + r.stderr[-2000:]
    module_path = r.stdout.split("MODULE=")[1].split()[0]
    assert module_path.startswith(str(addons)), module_path  # the copy beside the add-on, not the build tree
    # the installed cli.py works too
    V, F = shape_arrays("quadruped")
    import symcorr

    mesh = str(tmp_path / "q.off")
    symcorr.write_mesh(mesh, V, F)
    r = run_blender(["-P", str(addons / "symcorr_blender" / "cli.py"), "--", "match", mesh, mesh, "--out",
                     str(tmp_path / "i.blend"), "--json", str(tmp_path / "i.json")], env=env)
    assert r.returncode == 0, r.stdout[-2000:] + r.stderr[-2000:]
    assert len(json.loads((tmp_path / "i.json").read_text())["matches"]) >= 6


@needs_executable
def test_zip_is_installable(tmp_path):
    z = tmp_path / "symcorr_blender.zip"
    r = subprocess.run([sys.executable, os.path.join(ROOT, "scripts", "install_addon.py"), "--zip", str(z)],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stdout + r.stderr
    names = zipfile.ZipFile(z).namelist()
    assert "symcorr_blender/__init__.py" in names and "symcorr_blender/blender_manifest.toml" in names
    assert any(n.startswith("symcorr_blender/lib/symcorr/_native") for n in names)
    scripts = tmp_path / "scripts"
    env = dict(os.environ, BLENDER_USER_SCRIPTS=str(scripts))
    env.pop("PYTHONPATH", None)
    code = (f"import bpy, addon_utils; bpy.ops.preferences.addon_install(filepath={str(z)!r}); "
            "addon_utils.enable('symcorr_blender', default_set=True); "
            "print('OPS=' + str(hasattr(bpy.ops.symcorr, 'extract_skeleton')))")
    r = run_blender(["--python-expr", code], env=env)
    assert "OPS=True" in r.stdout, r.stdout[-2000:] + r.stderr[-2000:]


@needs_executable
def test_missing_or_foreign_native_module_is_reported(tmp_path):
    """An installed add-on whose module was built for another Python says so; operators report it, no crash."""
    scripts = tmp_path / "scripts"
    addons = scripts / "addons"
    r = subprocess.run([sys.executable, os.path.join(ROOT, "scripts", "install_addon.py"), "--target", str(addons)],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stdout + r.stderr
    lib = addons / "symcorr_blender" / "lib" / "symcorr"
    so = next(p for p in lib.iterdir() if p.name.startswith("_native"))
    so.rename(lib / "_native.cpython-39-x86_64-linux-gnu.so")  # as if built for Python 3.9
    env = dict(os.environ, BLENDER_USER_SCRIPTS=str(scripts))
    env.pop("PYTHONPATH", None)
    code = ("import bpy, addon_utils; addon_utils.enable('symcorr_blender'); "
            "from symcorr_blender import native; print('MSG=' + str(native.error_message())); "
            "bpy.ops.mesh.primitive_cube_add()\n"
            "try:\n    bpy.ops.symcorr.extract_skeleton()\nexcept RuntimeError as e:\n    print('OPERR=' + str(e))")
    r = run_blender(["--python-expr", code], env=env)
    out = r.stdout
    assert "MSG=" in out and "OPERR=" in out, out[-2000:] + r.stderr[-2000:]
    msg = out.split("MSG=")[1].splitlines()[0]
    assert "cpython-39" in msg and "cpython-311" in msg and "rebuild" in msg, msg
    assert "native module not available" in out.split("OPERR=")[1]


def test_cli_batch_one_source_many_targets(shape_files, tmp_path):
    out = tmp_path / "batch"
    r = run_cli(["batch", shape_files["off"], shape_files["other"], shape_files["obj"],
                     str(tmp_path / "missing.off"), "--out-dir", str(out), "--blend"])
    assert r.returncode == 3, r.stdout[-3000:] + r.stderr[-3000:]  # one target failed, the others ran
    assert "no such file" in r.stderr
    results = sorted(p.name for p in out.glob("*.json") if not p.name.endswith(".skeleton.json"))
    assert results == ["quadruped__quadruped.json", "quadruped__quadruped_coarse.json"]
    assert (out / "quadruped.skeleton.json").exists() and (out / "quadruped__quadruped.blend").exists()
    # the source skeleton is extracted for the first target only, then read back
    reports = [line for line in r.stdout.splitlines() if line.startswith("[symcorr]") and "matches of" in line]
    assert len(reports) == 2
    assert sum("'quadruped': skeleton extracted" in line for line in reports) == 1
    table = [line for line in r.stdout.splitlines() if line.startswith("| ")]
    assert len(table) == 1 + 3 and "exit 2" in table[-1]
    for name in results:
        assert len(json.loads((out / name).read_text())["matches"]) >= 6


def test_cli_batch_with_the_cache_prepares_each_shape_once_across_runs(shape_files, tmp_path):
    """`--cache DIR`: the first run extracts and prepares every shape into the prepared-shape cache
    (shared with `symcorr prepare` / `symcorr batch`), the second only reads them, with the same
    matches."""
    cache = tmp_path / "cache"
    runs = []
    for k in range(2):
        out = tmp_path / f"batch{k}"
        r = run_cli(["batch", shape_files["off"], shape_files["other"], shape_files["obj"], "--out-dir", str(out),
                     "--cache", str(cache)])
        assert r.returncode == 0, r.stdout[-3000:] + r.stderr[-3000:]
        runs.append((r.stdout, {p.name: json.loads(p.read_text())["matches"] for p in out.glob("*.json")}))
    entries = list(cache.glob("*.symprep"))
    assert len(entries) == 2  # the .off and the .obj hold the same mesh: one entry
    first, second = runs[0][0], runs[1][0]
    reports = lambda out: [line for line in out.splitlines() if line.startswith("[symcorr]") and "matches of" in line]
    assert len(reports(first)) == len(reports(second)) == 2
    # run 1: both shapes of the first pair extracted; the .obj target is the .off's mesh: read back
    assert reports(first)[0].count("skeleton extracted") == 2
    assert "skeleton read from the cache" in reports(first)[1]
    assert all(r.count("skeleton read from the cache") == 2 for r in reports(second))
    assert runs[0][1] == runs[1][1] and len(runs[0][1]) == 2
