"""Bridge between Blender objects and the native engine.

``prepared_shape`` runs the per-shape work (``symcorr.prepare``) on a mesh object
and its skeleton object, with a small cache keyed by a digest of the arrays and
options, so matching one shape against several others or re-running with other
search options does the per-shape work once. ``match_objects`` runs the match and
returns the result as a dict in the ``symcorr.match/1`` layout.

Both are split into a job made on the main thread (it reads the objects), a
``compute`` step that touches no Blender data (so it may run on a worker thread
while the interface stays live; the native calls release the GIL) and an
``apply`` step on the main thread (``ShapeJob``, ``MatchJob``).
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


class Cancelled(Exception):
    """The user stopped the work (Esc); raised from the native progress callback."""


class SharedProgress(Progress):
    """``Progress`` for work on another thread: keeps the value and the stage for the main thread
    to show (``value``, ``stage``) instead of touching the window manager, and stops the native
    work with ``Cancelled`` once ``cancel`` is set."""

    def __init__(self, steps):
        super().__init__(None, steps)  # no window manager: nothing shown from this thread
        self.value = 0.0
        self.stage = steps[0][0] if steps else ""
        self.cancel = False

    def update(self, fraction, stage=""):
        if self.cancel:
            raise Cancelled()
        w = self.steps[self.step][1] if self.steps else 0.0
        self.value = 100.0 * (self.done + w * min(max(fraction, 0.0), 1.0)) / self.total
        self.stage = self.steps[self.step][0] if self.steps else stage

    def end(self):
        pass


class ShapeJob:
    """The per-shape work of a mesh object, split so that only ``compute`` runs native code:
    made on the main thread (reads the object), ``compute`` anywhere (touches no Blender data),
    ``apply`` on the main thread (writes an extracted skeleton back as the skeleton object)."""

    def __init__(self, mesh_obj, mode="thesis", cache=None):
        self.obj = mesh_obj
        self.name = mesh_obj.name
        self.mode = mode
        self.V, self.F = mesh_data.mesh_arrays(mesh_obj)
        self.cache = cache or DISK_CACHE
        self.notes = []
        self.skeleton = None       # given (from the skeleton object) or extracted by compute
        self.extracted = False
        self.prepared = None
        has_skeleton = skeleton_object.skeleton_object_of(mesh_obj) is not None
        self.through_disk = self.cache and not has_skeleton
        if has_skeleton:
            sc = module()
            self.skeleton, edited = skeleton_object.read_skeleton_object(mesh_obj, sc, self.V, self.F)
            if edited:
                skeleton_object.write_skeleton_object(mesh_obj, self.skeleton)
                self.notes.append(f"'{self.name}': edited skeleton re-read ({self.skeleton.n_nodes} nodes)")
            key = _key(self.V, self.F, self.skeleton, mode)
            if key in _CACHE:
                self.prepared = _CACHE[key]

    def compute(self, progress=None):
        if self.prepared is not None:
            return self
        sc = module()
        cb = progress.callback() if progress is not None else None
        if self.through_disk:
            import warnings

            with warnings.catch_warnings(record=True) as caught:
                warnings.simplefilter("always")
                self.prepared = sc.prepare((self.V, self.F), mode=self.mode, name=self.name, progress=cb,
                                           cache=self.cache)
            self.skeleton, self.extracted = self.prepared.skeleton, True
            read = "cache_read" in self.prepared.timings_ms
            self.notes.append(f"'{self.name}': skeleton {'read from the cache' if read else 'extracted'} "
                              f"({self.skeleton.n_nodes} nodes)")
            self.notes += [f"'{self.name}': {w.message}" for w in caught]
            if not read:
                self.notes += [f"'{self.name}': {m}" for m in self.prepared.messages]
            return self
        if self.skeleton is None:
            self.skeleton, _ = sc.extract_skeleton(self.V, self.F, progress=cb)
            self.extracted = True
            self.notes.append(f"'{self.name}': skeleton extracted ({self.skeleton.n_nodes} nodes)")
        self.prepared = sc.prepare((self.V, self.F), mode=self.mode, skeleton=self.skeleton, name=self.name,
                                   progress=cb, cache=self.cache)
        self.notes += [f"'{self.name}': {m}" for m in self.prepared.messages]
        return self

    def apply(self):
        if self.extracted:
            skeleton_object.write_skeleton_object(self.obj, self.skeleton)
        if self.prepared is not None:
            _CACHE[_key(self.V, self.F, self.prepared.skeleton, self.mode)] = self.prepared
            while len(_CACHE) > _CACHE_SIZE:
                _CACHE.pop(next(iter(_CACHE)))
        return self.prepared, self.notes


def prepared_shape(mesh_obj, mode="thesis", progress=None, cache=None):
    """PreparedShape of a mesh object (cached in memory, and in the folder ``cache`` when given);
    returns ``(prepared, notes)``."""
    return ShapeJob(mesh_obj, mode, cache).compute(progress).apply()


def clear_cache():
    _CACHE.clear()


class MatchJob:
    """Matching two mesh objects with the panel settings, in the three steps of ``ShapeJob``."""

    STEPS = [("prepare source", 45), ("prepare target", 45), ("match", 10)]

    def __init__(self, source, target, settings):
        self.source, self.target = source, target
        self.source_name, self.target_name = source.name, target.name
        self.mode = settings.mode
        cache = cache_folder(settings)
        self.jobs = [ShapeJob(source, self.mode, cache), ShapeJob(target, self.mode, cache)]
        self.options = dict(mode=self.mode, partial=settings.partial, orientation=settings.orientation,
                            max_tree_nodes=settings.max_tree_nodes, tolerances={})
        if settings.custom_tolerances:  # otherwise the engine's defaults (docs/engine.md)
            self.options["tolerances"] = {
                "centricity": settings.centricity_tolerance,
                "trunk_distance": settings.trunk_tolerance,
                "path_length": settings.path_length_tolerance,
                "path_radius": settings.path_radius_tolerance,
                "rotation_distortion": settings.rotation_distortion_tolerance,
            }
        self.result = None

    def compute(self, progress):
        sc = module()
        for k, job in enumerate(self.jobs):
            progress.begin_step(k)
            job.compute(progress)
        progress.begin_step(2)
        P, Q = self.jobs[0].prepared, self.jobs[1].prepared
        self.result = sc.match(P, Q, **self.options)
        progress.update(1.0)
        return self

    def apply(self):
        """``(result_dict, json_text, notes)``; writes extracted skeletons back."""
        notes = []
        for job in self.jobs:
            notes += job.apply()[1]
        result = self.result
        result.pop("match_pairs", None)
        result.pop("match_scores", None)
        result["source"]["mesh"] = self.source_name
        result["target"]["mesh"] = self.target_name
        return result, json.dumps(result, indent=1), notes


def match_objects(source, target, settings, context=None):
    """Match two mesh objects with the panel settings; returns ``(result_dict, json_text, notes)``."""
    job = MatchJob(source, target, settings)
    progress = Progress(context, MatchJob.STEPS)
    try:
        job.compute(progress)
    finally:
        progress.end()
    return job.apply()
