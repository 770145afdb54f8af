"""Headless entry point of the SymCorr add-on.

    blender -b --factory-startup -P <addon>/symcorr_blender/cli.py -- match A B --out result.blend \
        [--json result.json] [--render result.png] [--mode thesis|electors] [--no-orientation] [--no-partial]
    blender -b --factory-startup -P <addon>/symcorr_blender/cli.py -- batch A B C D --out-dir results/ \
        [--blend] [--render] [--cache DIR]  # one source against many targets, each shape prepared once
    (--cache DIR: the prepared-shape cache of ``symcorr prepare`` / ``symcorr batch``, kept across runs)

The same runs under the ``bpy`` module (Blender as a Python module, e.g. the wheel from the Python
package registry), without ``--``:

    <venv>/bin/python <addon>/symcorr_blender/cli.py match A B --out result.blend

Works from the source tree (``addon/symcorr_blender/cli.py`` finds ``build/python``)
and from an installed add-on (``lib/`` beside this file). Meshes (OBJ, OFF, PLY, STL)
are read through the native reader, so vertex ids in the JSON are file vertex ids.
Exit codes as the ``symcorr`` tool: 0 ok, 1 usage error, 2 bad input, 3 processing
failure, 4 internal error.
"""
import argparse
import os
import sys
import time
import traceback

USAGE_ERROR, BAD_INPUT, FAILURE, INTERNAL = 1, 2, 3, 4


def _import_addon():
    """The add-on package this file belongs to (whatever its folder is called once installed)."""
    import importlib

    if __package__:
        return importlib.import_module(__package__)
    here = os.path.dirname(os.path.abspath(__file__))
    parent = os.path.dirname(here)
    if parent not in sys.path:
        sys.path.insert(0, parent)
    return importlib.import_module(os.path.basename(here))


def _sub(name):
    """A submodule of the add-on package (``_sub("links")``)."""
    import importlib

    return importlib.import_module(f"{_import_addon().__name__}.{name}")


class _Parser(argparse.ArgumentParser):
    def error(self, message):
        self.print_usage(sys.stderr)
        print(f"symcorr-blender: error: {message}", file=sys.stderr)
        raise SystemExit(USAGE_ERROR)


def parse(argv):
    p = _Parser(prog="blender -b -P cli.py --", description="SymCorr in headless Blender.")
    sub = p.add_subparsers(dest="command", required=True)
    m = sub.add_parser("match", help="match two mesh files, draw the links, save a .blend")
    m.add_argument("source")
    m.add_argument("target")
    m.add_argument("--out", required=True, help="output .blend")
    m.add_argument("--json", help="write the result (symcorr.match/1 JSON)")
    m.add_argument("--render", help="render a PNG (Workbench)")
    m.add_argument("--mode", choices=["thesis", "electors"], default="thesis")
    m.add_argument("--no-orientation", action="store_true", help="switch the orientation test off")
    m.add_argument("--no-partial", action="store_true", help="every feature node must be matched")
    m.add_argument("--source-skeleton", help="skeleton JSON of the source (default: extracted)")
    m.add_argument("--target-skeleton", help="skeleton JSON of the target (default: extracted)")
    m.add_argument("--up", choices=["x", "y", "z"], default="z", help="up axis of the files (default z)")
    m.add_argument("--no-align", action="store_true",
                   help="keep the file orientation (default: turn each shape's long axis along x for display)")
    m.add_argument("--structure", action="store_true", help="also draw the structure of both shapes")
    m.add_argument("--labels", action="store_true", help="number the links")
    m.add_argument("--resolution", default="1280x720", help="render size WxH")
    m.add_argument("--cache", help="prepared-shape cache folder, shared with 'symcorr prepare/batch' "
                                   "(a shape found there is neither extracted nor prepared again)")
    b = sub.add_parser("batch", help="match one source against many targets (per-shape work done once)")
    b.add_argument("source")
    b.add_argument("targets", nargs="+")
    b.add_argument("--out-dir", required=True, help="folder for <source>__<target>.json (and .blend / .png)")
    b.add_argument("--blend", action="store_true", help="also save a .blend per pair")
    b.add_argument("--render", action="store_true", help="also render a PNG per pair")
    for a in ("--mode",):
        b.add_argument(a, choices=["thesis", "electors"], default="thesis")
    b.add_argument("--no-orientation", action="store_true")
    b.add_argument("--no-partial", action="store_true")
    b.add_argument("--up", choices=["x", "y", "z"], default="z")
    b.add_argument("--resolution", default="1280x720")
    b.add_argument("--cache", help="prepared-shape cache folder (as for match); a second run over the same "
                                   "shapes only matches")
    return p.parse_args(argv)


def import_mesh(path, name, up, sc):
    """Read a mesh file through the native reader into a new object (file vertex order)."""
    import math

    mesh_data = _sub("mesh_data")
    V, F = sc.read_mesh(path)
    obj = mesh_data.new_mesh_object(name, V, F)
    if len(obj.data.vertices) != len(V):
        raise RuntimeError(f"Blender changed the vertex count of {path} ({len(V)} → {len(obj.data.vertices)})")
    if up == "y":
        obj.rotation_euler = (math.pi / 2, 0.0, 0.0)
    elif up == "x":
        obj.rotation_euler = (0.0, -math.pi / 2, 0.0)
    for p in obj.data.polygons:
        p.use_smooth = True
    return obj


def align_long_axis(obj):
    """Turn ``obj`` about the world z axis so its longest horizontal extent runs along x (display only)."""
    import bpy
    import numpy as np
    from mathutils import Matrix

    display = _sub("display")
    bpy.context.view_layer.update()
    n = len(obj.data.vertices)
    P = np.empty(n * 3)
    obj.data.vertices.foreach_get("co", P)
    W = display.world_points(obj, P.reshape(-1, 3))[:, :2]
    W = W - W.mean(axis=0)
    _, vecs = np.linalg.eigh(W.T @ W)
    major = vecs[:, -1]
    angle = float(np.arctan2(major[1], major[0]))
    obj.matrix_world = Matrix.Rotation(-angle, 4, 'Z') @ obj.matrix_world


def place_side_by_side(source, target, align=True):
    """Put the two objects next to each other along x, both standing on z = 0."""
    import bpy
    import numpy as np

    display = _sub("display")
    if align:
        align_long_axis(source)
        align_long_axis(target)
    bpy.context.view_layer.update()
    boxes = []
    for obj in (source, target):
        P = display.world_points(obj, [c[:] for c in obj.bound_box])
        boxes.append((P.min(axis=0), P.max(axis=0)))
    gap = 0.25 * max(np.linalg.norm(b[1] - b[0]) for b in boxes)
    x = 0.0
    for obj, (lo, hi) in zip((source, target), boxes):
        obj.location.x += x - lo[0]
        obj.location.y -= (lo[1] + hi[1]) / 2
        obj.location.z -= lo[2]
        x += (hi[0] - lo[0]) + gap
    bpy.context.view_layer.update()


def render(path, resolution):
    """Workbench render of the whole scene from a camera framing every visible object."""
    import bpy
    import numpy as np
    from mathutils import Vector

    display = _sub("display")
    scene = bpy.context.scene
    pts = np.vstack([display.world_points(o, [c[:] for c in o.bound_box])
                     for o in scene.objects if o.type == 'MESH' and not o.hide_render])
    lo, hi = pts.min(axis=0), pts.max(axis=0)
    centre = (lo + hi) / 2
    w, h = (int(x) for x in resolution.lower().split("x"))
    cam_data = bpy.data.cameras.new("SymCorr camera")
    cam_data.type = 'ORTHO'
    cam = bpy.data.objects.new("SymCorr camera", cam_data)
    scene.collection.objects.link(cam)
    direction = Vector((0.35, -1.0, 0.45)).normalized()
    extent = float(np.linalg.norm(hi - lo))
    cam.location = Vector(centre) + direction * 3.0 * extent
    cam.rotation_euler = (-direction).to_track_quat('-Z', 'Y').to_euler()
    span_x = (hi[0] - lo[0]) * 1.08
    span_z = (hi[2] - lo[2]) * 1.25
    cam_data.ortho_scale = max(span_x, span_z * w / h, 1e-3)
    cam_data.clip_end = 10.0 * extent
    scene.camera = cam
    scene.render.engine = 'BLENDER_WORKBENCH'
    scene.render.resolution_x, scene.render.resolution_y = w, h
    scene.render.resolution_percentage = 100
    shading = scene.display.shading
    shading.light = 'STUDIO'
    shading.color_type = 'VERTEX'
    shading.show_xray = True
    shading.xray_alpha = 0.6
    shading.show_cavity = False
    scene.display.render_aa = '8'
    scene.render.film_transparent = False
    if scene.world is None:
        scene.world = bpy.data.worlds.new("SymCorr world")
    scene.world.color = (0.012, 0.014, 0.018)
    scene.view_settings.view_transform = 'Standard'
    scene.render.image_settings.file_format = 'PNG'
    scene.render.filepath = os.path.abspath(path)
    bpy.ops.render.render(write_still=True)


def _output_problem(paths):
    """Why one of the output ``paths`` (None entries skipped) cannot be written, or None."""
    for path in paths:
        if not path:
            continue
        if os.path.isdir(path):
            return f"output {path} is a directory"
        folder = os.path.dirname(os.path.abspath(path))
        if not os.path.isdir(folder):
            return f"output folder {folder} does not exist (for {path})"
        if not os.access(folder, os.W_OK):
            return f"output folder {folder} is not writable (for {path})"
    return None


def _write_atomically(path, text):
    """Write ``text`` to ``path`` through a temporary file in the same folder: a failure never
    leaves a half-written file nor clobbers an earlier one."""
    tmp = f"{path}.part-{os.getpid()}"
    try:
        with open(tmp, "w") as f:
            f.write(text)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.remove(tmp)


def run_match(args):
    import bpy

    addon = _import_addon()
    if not hasattr(bpy.types.Scene, "symcorr"):
        addon.register()
    links, native, skeleton_object = _sub("links"), _sub("native"), _sub("skeleton_object")

    sc = native.load()
    for path in (args.source, args.target, args.source_skeleton, args.target_skeleton):
        if path and not os.path.isfile(path):
            what = "a directory, not a file" if os.path.isdir(path) else "no such file"
            print(f"symcorr-blender: error: {what}: {path}", file=sys.stderr)
            return BAD_INPUT
    problem = _output_problem([args.json, args.out, args.render])
    if problem:  # checked before the work, not after it
        print(f"symcorr-blender: error: {problem}", file=sys.stderr)
        return BAD_INPUT
    if args.cache:
        try:
            os.makedirs(args.cache, exist_ok=True)
        except OSError as exc:
            print(f"symcorr-blender: error: cannot create --cache {args.cache}: {exc.strerror}", file=sys.stderr)
            return BAD_INPUT
    _sub("engine").DISK_CACHE = args.cache or None
    t0 = time.monotonic()
    bpy.ops.wm.read_homefile(use_empty=True)
    try:
        src = import_mesh(args.source, os.path.splitext(os.path.basename(args.source))[0], args.up, sc)
        tgt_name = os.path.splitext(os.path.basename(args.target))[0]
        if tgt_name == src.name:
            tgt_name += ".target"
        tgt = import_mesh(args.target, tgt_name, args.up, sc)
        for obj, sk_path in ((src, args.source_skeleton), (tgt, args.target_skeleton)):
            if sk_path:
                s = sc.read_skeleton(sk_path)
                V, F = _sub("mesh_data").mesh_arrays(obj)  # the mesh just imported, not the file again
                if len(s.vertex_node) != len(V):
                    s.remap(V, F)
                skeleton_object.write_skeleton_object(obj, s)
    except sc.Error as exc:
        print(f"symcorr-blender: error: {exc}", file=sys.stderr)
        return BAD_INPUT
    place_side_by_side(src, tgt, align=not args.no_align)
    settings = bpy.context.scene.symcorr
    settings.mode = args.mode
    settings.orientation = not args.no_orientation
    settings.partial = not args.no_partial
    settings.show_labels = args.labels
    for obj in bpy.context.view_layer.objects:
        obj.select_set(obj in (src, tgt))
    bpy.context.view_layer.objects.active = tgt
    if args.structure:
        if "FINISHED" not in bpy.ops.symcorr.show_structure():
            return FAILURE
    try:
        bpy.ops.symcorr.match_selected()
    except RuntimeError as exc:  # the operator's ERROR report
        print(f"symcorr-blender: error: {str(exc).strip()}", file=sys.stderr)
        return FAILURE
    print(f"[symcorr] {settings.last_message}")
    result = links.stored_result(src, tgt)
    if args.json:
        _write_atomically(args.json, src["symcorr_match"])
        print(f"[symcorr] wrote {args.json}")
    if args.out:
        bpy.ops.wm.save_as_mainfile(filepath=os.path.abspath(args.out))
        print(f"[symcorr] wrote {args.out}")
    if args.render:
        render(args.render, args.resolution)
        print(f"[symcorr] wrote {args.render}")
    print(f"[symcorr] {len(result['matches'])} matches, total {time.monotonic() - t0:.1f} s")
    return 0


def run_batch(args):
    """One source against many targets; the source's skeleton is extracted once and reused."""
    import argparse as _argparse

    try:
        os.makedirs(args.out_dir, exist_ok=True)
    except OSError as exc:
        print(f"symcorr-blender: error: cannot create --out-dir {args.out_dir}: {exc.strerror}", file=sys.stderr)
        return BAD_INPUT
    stem = os.path.splitext(os.path.basename(args.source))[0]
    skeleton_json = os.path.join(args.out_dir, f"{stem}.skeleton.json")
    rows, failures = [], 0
    for target in args.targets:
        name = f"{stem}__{os.path.splitext(os.path.basename(target))[0]}"
        one = _argparse.Namespace(
            source=args.source, target=target, json=os.path.join(args.out_dir, name + ".json"),
            out=os.path.join(args.out_dir, name + ".blend") if args.blend else None,
            render=os.path.join(args.out_dir, name + ".png") if args.render else None,
            mode=args.mode, no_orientation=args.no_orientation, no_partial=args.no_partial,
            source_skeleton=skeleton_json if not args.cache and os.path.exists(skeleton_json) else None,
            target_skeleton=None, up=args.up, no_align=False, structure=False, labels=False,
            resolution=args.resolution, cache=args.cache)
        t = time.monotonic()
        code = run_match(one)
        n = "—"
        if code == 0:
            import json

            with open(one.json) as f:
                n = len(json.load(f)["matches"])
            if one.source_skeleton is None and not args.cache:
                import bpy

                src = next(o for o in bpy.data.objects if o.get("symcorr_partner") and o.name == stem)
                s, _ = _sub("skeleton_object").read_skeleton_object(
                    src, _sub("native").load(), *_sub("mesh_data").mesh_arrays(src))
                _sub("native").load().write_skeleton(skeleton_json, s, stem)
        else:
            failures += 1
        rows.append((os.path.basename(target), n, time.monotonic() - t, "ok" if code == 0 else f"exit {code}"))
    print("| target | matches | seconds | status |\n|---|---:|---:|---|")
    for r in rows:
        print(f"| {r[0]} | {r[1]} | {r[2]:.2f} | {r[3]} |")
    return FAILURE if failures else 0


def main(argv):
    try:
        args = parse(argv)
    except SystemExit as exc:
        return int(exc.code or 0)
    try:
        if args.command == "match":
            return run_match(args)
        if args.command == "batch":
            return run_batch(args)
    except Exception:  # never leave Blender with a traceback and exit code 0
        traceback.print_exc()
        return INTERNAL
    return USAGE_ERROR


def _arguments():
    """The tool's arguments: after ``--`` inside a Blender executable (``blender -b -P cli.py -- …``),
    all of them under the ``bpy`` module (``python cli.py …``)."""
    if "--" in sys.argv:
        return sys.argv[sys.argv.index("--") + 1:]
    try:
        import bpy

        in_executable = bool(bpy.app.binary_path)
    except ImportError:
        in_executable = False
    return [] if in_executable else sys.argv[1:]


if __name__ == "__main__":
    argv = _arguments()
    code = main(argv)
    sys.stdout.flush()
    sys.stderr.flush()
    os._exit(code)
