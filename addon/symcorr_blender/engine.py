"""Bridge between Blender objects and the native engine.

``prepared_shape`` runs the per-shape work (``symcorr.prepare``) on a mesh object
and its skeleton object, with a small cache keyed by a digest of the arrays and
options, so matching one shape against several others or re-running with other
search options does the per-shape work once. ``match_objects`` runs the match and
returns the result as a dict in the ``symcorr.match/1`` layout.
"""
import hashlib
import json
import time

import numpy as np

from . import mesh_data, native, skeleton_object

_CACHE = {}
_CACHE_SIZE = 8

#: Folder of the native prepared-shape cache (``symcorr prepare --cache``), shared with the
#: ``symcorr`` tool and ``symcorr.batch``; None keeps prepared shapes in memory only. The headless
#: ``cli.py --cache DIR`` sets it, so a second run over a library reads every shape instead of
#: extracting and preparing it again.
DISK_CACHE = None


def module():
    """The native ``symcorr`` module (raises ``native.NativeModuleError`` with the reason)."""
    return native.load()


class Progress:
    """Status-bar progress over a sequence of weighted steps; also prints in background mode."""

    def __init__(self, context, steps):
        self.wm = getattr(context, "window_manager", None)
        self.steps = steps  # list of (name, weight)
        self.total = float(sum(w for _, w in steps)) or 1.0
        self.done = 0.0
        self.current = 0.0
        self.step = 0
        self.last_print = 0.0
        if self.wm is not None:
            self.wm.progress_begin(0, 100)

    def begin_step(self, index):
        self.done = sum(w for _, w in self.steps[:index])
        self.step = index
        self.update(0.0)

    def update(self, fraction, stage=""):
        w = self.steps[self.step][1] if self.steps else 0.0
        value = 100.0 * (self.done + w * min(max(fraction, 0.0), 1.0)) / self.total
        if self.wm is not None:
            self.wm.progress_update(value)
        now = time.monotonic()
        import bpy

        if bpy.app.background and now - self.last_print > 1.0:
            self.last_print = now
            print(f"[symcorr] {self.steps[self.step][0]} {stage} {value:5.1f}%", flush=True)

    def callback(self):
        """Native progress callback: skeleton stages fill the first 40% of a step, 'prepare' the rest."""
        def cb(stage, fraction):
            if stage == "prepare":
                self.update(0.4 + 0.6 * fraction, stage)
            else:
                self.update(0.4 * fraction, stage)
        return cb

    def end(self):
        if self.wm is not None:
            self.wm.progress_end()


def _key(V, F, skeleton, mode):
    h = hashlib.sha1()
    for a in (V, F, skeleton.positions, skeleton.edges, skeleton.radius, np.asarray(skeleton.vertex_node)):
        h.update(np.ascontiguousarray(a).tobytes())
    h.update(mode.encode())
    return h.hexdigest()


def ensure_skeleton(mesh_obj, V, F, progress_cb=None):
    """Skeleton of ``mesh_obj``: read from its skeleton object (re-mapped if edited) or extracted now.

    Returns ``(skeleton, note)``; ``note`` says what happened, for the operator's report.
    """
    sc = module()
    if skeleton_object.skeleton_object_of(mesh_obj) is not None:
        s, edited = skeleton_object.read_skeleton_object(mesh_obj, sc, V, F)
        if edited:
            skeleton_object.write_skeleton_object(mesh_obj, s)
            return s, f"'{mesh_obj.name}': edited skeleton re-read ({s.n_nodes} nodes)"
        return s, ""
    s, info = sc.extract_skeleton(V, F, progress=progress_cb)
    skeleton_object.write_skeleton_object(mesh_obj, s)
    return s, f"'{mesh_obj.name}': skeleton extracted ({s.n_nodes} nodes)"


def cache_folder(settings=None):
    """The prepared-shape cache in use: the headless ``--cache`` folder, else the panel's
    ``Cache folder`` (blend-relative paths resolved), else None."""
    if DISK_CACHE:
        return DISK_CACHE
    folder = getattr(settings, "cache_dir", "") if settings is not None else ""
    if not folder:
        return None
    import bpy

    return bpy.path.abspath(folder)


def prepared_shape(mesh_obj, mode="thesis", progress=None, cache=None):
    """PreparedShape of a mesh object (cached in memory, and in the folder ``cache`` when given);
    returns ``(prepared, notes)``."""
    sc = module()
    V, F = mesh_data.mesh_arrays(mesh_obj)
    cb = progress.callback() if progress is not None else None
    cache = cache or DISK_CACHE
    if cache and skeleton_object.skeleton_object_of(mesh_obj) is None:
        return _prepared_through_disk_cache(sc, mesh_obj, V, F, mode, cb, cache)
    skeleton, note = ensure_skeleton(mesh_obj, V, F, cb)
    key = _key(V, F, skeleton, mode)
    if key in _CACHE:
        return _CACHE[key], [note] if note else []
    prepared = sc.prepare((V, F), mode=mode, skeleton=skeleton, name=mesh_obj.name, progress=cb, cache=cache)
    _CACHE[key] = prepared
    while len(_CACHE) > _CACHE_SIZE:
        _CACHE.pop(next(iter(_CACHE)))
    notes = [note] if note else []
    notes += [f"'{mesh_obj.name}': {m}" for m in prepared.messages]
    return prepared, notes


def _prepared_through_disk_cache(sc, mesh_obj, V, F, mode, cb, cache):
    """A mesh object without a skeleton object, with the disk cache on: the cache entry of the
    mesh as extracted (skeleton included) is read, or the shape is extracted, prepared and stored;
    its skeleton then becomes the object's skeleton object, as an extraction would."""
    import warnings

    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        prepared = sc.prepare((V, F), mode=mode, name=mesh_obj.name, progress=cb, cache=cache)
    skeleton_object.write_skeleton_object(mesh_obj, prepared.skeleton)
    _CACHE[_key(V, F, prepared.skeleton, mode)] = prepared
    read = "cache_read" in prepared.timings_ms
    notes = [f"'{mesh_obj.name}': skeleton {'read from the cache' if read else 'extracted'} "
             f"({prepared.skeleton.n_nodes} nodes)"]
    notes += [f"'{mesh_obj.name}': {w.message}" for w in caught]
    if not read:
        notes += [f"'{mesh_obj.name}': {m}" for m in prepared.messages]
    return prepared, notes


def clear_cache():
    _CACHE.clear()


def match_objects(source, target, settings, context=None):
    """Match two mesh objects with the panel settings; returns ``(result_dict, json_text, notes)``."""
    sc = module()
    mode = settings.mode
    progress = Progress(context, [("prepare source", 45), ("prepare target", 45), ("match", 10)])
    try:
        progress.begin_step(0)
        P, notes_p = prepared_shape(source, mode, progress, cache_folder(settings))
        progress.begin_step(1)
        Q, notes_q = prepared_shape(target, mode, progress, cache_folder(settings))
        progress.begin_step(2)
        tolerances = {}
        if settings.custom_tolerances:  # otherwise the engine's defaults (docs/engine.md)
            tolerances = {
                "centricity": settings.centricity_tolerance,
                "trunk_distance": settings.trunk_tolerance,
                "path_length": settings.path_length_tolerance,
                "path_radius": settings.path_radius_tolerance,
                "rotation_distortion": settings.rotation_distortion_tolerance,
            }
        result = sc.match(P, Q, mode=mode, partial=settings.partial, orientation=settings.orientation,
                          max_tree_nodes=settings.max_tree_nodes, tolerances=tolerances)
        progress.update(1.0)
    finally:
        progress.end()
    result.pop("match_pairs", None)
    result.pop("match_scores", None)
    result["source"]["mesh"] = source.name
    result["target"]["mesh"] = target.name
    text = json.dumps(result, indent=1)
    return result, text, notes_p + notes_q
