#!/usr/bin/env python3
"""Install the SymCorr Blender add-on with its compiled module, or build an installable zip.

    python3 scripts/install_addon.py                 # into Blender's user add-on folder, then enable it
    python3 scripts/install_addon.py --zip dist/symcorr_blender.zip   # for Edit > Preferences > Add-ons > Install
    python3 scripts/install_addon.py --target DIR --no-enable         # into DIR/symcorr_blender

The package is addon/symcorr_blender plus build/python/symcorr copied to
symcorr_blender/lib/symcorr (run scripts/setup.sh first). The add-on finds the
module there by itself. Enabling runs Blender once in the background and saves
the user preferences with the add-on switched on.
"""
import argparse
import os
import shutil
import subprocess
import sys
import zipfile

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), ".."))
PACKAGE = "symcorr_blender"
ADDON_SRC = os.path.join(ROOT, "addon", PACKAGE)


def package_files(build_python):
    """(source path, path inside the package folder) of every file to ship."""
    native = os.path.join(build_python, "symcorr")
    if not os.path.isdir(native) or not any(f.startswith("_native") for f in os.listdir(native)):
        raise SystemExit(f"error: no compiled module in {native}: run `bash scripts/setup.sh` first")
    files = []
    for name in sorted(os.listdir(ADDON_SRC)):
        if name.endswith((".py", ".toml")):
            files.append((os.path.join(ADDON_SRC, name), name))
    for name in sorted(os.listdir(native)):
        if name.endswith(".py") or name.startswith("_native"):
            files.append((os.path.join(native, name), os.path.join("lib", "symcorr", name)))
    return files


def blender_user_addons(blender):
    out = subprocess.run([blender, "-b", "--factory-startup", "-noaudio", "--python-expr",
                          "import bpy; print('ADDONS=' + bpy.utils.user_resource('SCRIPTS', path='addons', create=True))"],
                         capture_output=True, text=True, check=True, env=blender_env()).stdout
    for line in out.splitlines():
        if line.startswith("ADDONS="):
            return line[len("ADDONS="):]
    raise SystemExit("error: could not ask Blender for its user add-on folder")


def install(target, files):
    dest = os.path.join(target, PACKAGE)
    if os.path.isdir(dest):
        shutil.rmtree(dest)
    for src, rel in files:
        os.makedirs(os.path.dirname(os.path.join(dest, rel)), exist_ok=True)
        shutil.copy2(src, os.path.join(dest, rel))
    return dest


def build_zip(path, files):
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    with zipfile.ZipFile(path, "w", zipfile.ZIP_DEFLATED) as z:
        for src, rel in files:
            z.write(src, os.path.join(PACKAGE, rel))
    return path


def blender_env():
    """The environment Blender is started in: this script's own interpreter may come first on PATH
    (pyenv, a virtual environment), and Blender's embedded Python then takes that interpreter's
    library folders instead of its own and loses numpy. Drop its folder from PATH, and the
    variables that point Python elsewhere."""
    env = dict(os.environ)
    own = os.path.dirname(os.path.realpath(sys.executable))
    env["PATH"] = os.pathsep.join(d for d in env.get("PATH", "").split(os.pathsep)
                                  if d and os.path.realpath(d) != own)
    for var in ("PYTHONHOME", "VIRTUAL_ENV"):
        env.pop(var, None)
    return env


def check_blender_python(blender, build_python):
    """What Blender's own Python can import, checked before anything is copied: the native module
    must match its version and numpy must be importable there (not in the Python running this
    script). Returns an error message, or None when all is well."""
    code = ("import sys, importlib.util as u; print('SYMCORR_PY=%d.%d %d %s' % (sys.version_info[0], "
            "sys.version_info[1], u.find_spec('numpy') is not None, sys.executable))")
    try:
        out = subprocess.run([blender, "-b", "--factory-startup", "-noaudio", "--python-expr", code],
                             capture_output=True, text=True, timeout=120, env=blender_env())
    except (OSError, subprocess.TimeoutExpired) as exc:
        return f"cannot run Blender ({blender}): {exc}; give its path with --blender"
    line = next((l for l in out.stdout.splitlines() if l.startswith("SYMCORR_PY=")), None)
    if line is None:
        return f"'{blender}' did not run a Python expression (is it Blender?); give its path with --blender"
    version, has_numpy, executable = line[len("SYMCORR_PY="):].split(" ", 2)
    tag = "cpython-" + version.replace(".", "")
    natives = [f for f in os.listdir(os.path.join(build_python, "symcorr")) if f.startswith("_native")]
    if natives and not any(tag in f for f in natives):
        return (f"Blender runs Python {version} but the native module was built for another Python "
                f"({natives[0]}): rebuild it for Blender's Python (cmake -DPython_EXECUTABLE=<a Python {version}>)")
    if has_numpy != "1":
        return (f"Blender's Python ({executable}, {version}) cannot import numpy, which the add-on needs: "
                f"install it for that Python (Debian's Blender: apt-get install python3-numpy; a Blender "
                f"from blender.org: '{executable}' -m pip install numpy)")
    return None


def enable(blender):
    code = ("import addon_utils, bpy; m = addon_utils.enable('%s', default_set=True, handle_error=None); "
            "assert m is not None, 'enable failed'; bpy.ops.wm.save_userpref(); print('ENABLED')" % PACKAGE)
    out = subprocess.run([blender, "-b", "-noaudio", "--python-expr", code], capture_output=True, text=True,
                         env=blender_env())
    if "ENABLED" not in out.stdout:
        raise SystemExit("error: enabling failed:\n" + out.stdout[-2000:] + out.stderr[-2000:])


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--zip", help="write an installable zip instead of installing")
    p.add_argument("--target", help="add-on folder to install into (default: Blender's user add-on folder)")
    p.add_argument("--no-enable", action="store_true", help="do not enable the add-on in the user preferences")
    p.add_argument("--blender", default=shutil.which("blender") or "blender")
    p.add_argument("--build", default=os.path.join(ROOT, "build", "python"), help="folder holding symcorr/")
    p.add_argument("--no-check", action="store_true", help="do not check what Blender's Python can import")
    a = p.parse_args(argv)
    files = package_files(a.build)
    if a.zip:
        print(f"wrote {build_zip(a.zip, files)} ({len(files)} files)")
        return 0
    if not a.no_check:
        problem = check_blender_python(a.blender, a.build)
        if problem:
            print(f"error: {problem}; nothing was installed", file=sys.stderr)
            return 2
    target = a.target or blender_user_addons(a.blender)
    dest = install(target, files)
    print(f"installed {len(files)} files into {dest}")
    if not a.no_enable and not a.target:
        enable(a.blender)
        print("enabled in Blender's user preferences (3D View > Sidebar > SymCorr)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
