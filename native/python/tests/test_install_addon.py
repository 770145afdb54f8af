"""scripts/install_addon.py checks what Blender's own Python can import before copying anything."""
import os
import stat
import subprocess
import sys

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..", ".."))
INSTALLER = os.path.join(ROOT, "scripts", "install_addon.py")


def fake_blender(tmp_path, line):
    """An executable that answers the installer's probe like a Blender whose Python prints `line`."""
    p = tmp_path / "blender"
    p.write_text(f"#!/bin/sh\necho '{line}'\n")
    p.chmod(p.stat().st_mode | stat.S_IEXEC)
    return str(p)


def run(tmp_path, blender):
    target = tmp_path / "addons"
    r = subprocess.run([sys.executable, INSTALLER, "--target", str(target), "--blender", blender],
                       capture_output=True, text=True)
    return r, target


def test_a_blender_python_without_numpy_is_reported_before_copying(tmp_path):
    tag = "%d.%d" % sys.version_info[:2]
    r, target = run(tmp_path, fake_blender(tmp_path, f"SYMCORR_PY={tag} 0 /opt/blender/python/bin/python3"))
    assert r.returncode == 2 and "cannot import numpy" in r.stderr and "pip install numpy" in r.stderr
    assert not target.exists()


def test_a_blender_python_of_another_version_is_reported(tmp_path):
    r, target = run(tmp_path, fake_blender(tmp_path, "SYMCORR_PY=3.9 1 /opt/blender/python/bin/python3.9"))
    assert r.returncode == 2 and "Python 3.9" in r.stderr and "rebuild" in r.stderr
    assert not target.exists()


def test_something_that_is_not_blender_is_reported(tmp_path):
    r, target = run(tmp_path, fake_blender(tmp_path, "hello"))
    assert r.returncode == 2 and "is it Blender" in r.stderr
    assert not target.exists()
