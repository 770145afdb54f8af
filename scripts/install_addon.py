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
                         capture_output=True, text=True, check=True).stdout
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


def enable(blender):
    code = ("import addon_utils, bpy; m = addon_utils.enable('%s', default_set=True, handle_error=None); "
            "assert m is not None, 'enable failed'; bpy.ops.wm.save_userpref(); print('ENABLED')" % PACKAGE)
    out = subprocess.run([blender, "-b", "-noaudio", "--python-expr", code], capture_output=True, text=True)
    if "ENABLED" not in out.stdout:
        raise SystemExit("error: enabling failed:\n" + out.stdout[-2000:] + out.stderr[-2000:])


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--zip", help="write an installable zip instead of installing")
    p.add_argument("--target", help="add-on folder to install into (default: Blender's user add-on folder)")
    p.add_argument("--no-enable", action="store_true", help="do not enable the add-on in the user preferences")
    p.add_argument("--blender", default=shutil.which("blender") or "blender")
    p.add_argument("--build", default=os.path.join(ROOT, "build", "python"), help="folder holding symcorr/")
    a = p.parse_args(argv)
    files = package_files(a.build)
    if a.zip:
        print(f"wrote {build_zip(a.zip, files)} ({len(files)} files)")
        return 0
    target = a.target or blender_user_addons(a.blender)
    dest = install(target, files)
    print(f"installed {len(files)} files into {dest}")
    if not a.no_enable and not a.target:
        enable(a.blender)
        print("enabled in Blender's user preferences (3D View > Sidebar > SymCorr)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
