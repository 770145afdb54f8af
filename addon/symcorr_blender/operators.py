"""Operators (``bpy.ops.symcorr.*``). Every one is undoable and guarded: any failure of
the input or the engine becomes an ``ERROR`` report (and the panel's last error),
never an uncaught exception in Blender's UI.
"""
import json
import os
import time
import traceback

import bpy
import numpy as np
from bpy.props import BoolProperty, IntProperty, StringProperty
from bpy_extras.io_utils import ExportHelper, ImportHelper

from . import (display, engine, inspection, links, mesh_data, native, rig_transfer, skeleton_object, structure,
               transfer)


def is_user_mesh(obj):
    """A mesh the artist made (not something this add-on drew, not a skeleton object)."""
    return obj is not None and obj.type == 'MESH' and obj.get("symcorr_role") is None


def _leave_edit_mode(context):
    obj = context.view_layer.objects.active if context.view_layer else None
    if obj is not None and obj.mode == 'EDIT':
        bpy.ops.object.mode_set(mode='OBJECT')


def selection(context):
    """Selected objects of the view layer, read from the selection flags themselves.

    ``context.selected_objects`` can lag behind ``select_set`` in scripts (right after loading
    a file it is empty until the next redraw); the flags are always current.
    """
    layer = context.view_layer
    return [o for o in layer.objects if o.select_get(view_layer=layer)] if layer else []


def has_selection(context):
    """Something to work on: selected objects, or the panel's Source and Target fields."""
    layer = context.view_layer
    if _explicit_pair_fields(context) != (None, None):
        return True
    return layer is not None and any(o.select_get(view_layer=layer) for o in layer.objects)


def _explicit_pair_fields(context):
    """The panel's (Source, Target) objects, each None when empty."""
    settings = getattr(context.scene, "symcorr", None) if context.scene is not None else None
    if settings is None:
        return None, None
    return getattr(settings, "source_object", None), getattr(settings, "target_object", None)


def _mesh_of(obj):
    """The mesh an object stands for: itself, or the parent of a skeleton object."""
    if obj is not None and obj.get("symcorr_role") == "skeleton" and obj.parent is not None:
        return obj.parent
    return obj


def _selected_meshes(context):
    objs = [_mesh_of(o) for o in selection(context)]
    seen, out = set(), []
    for o in objs:
        if o is not None and o.name not in seen:
            seen.add(o.name)
            out.append(o)
    return out


def _user_meshes(context):
    """Selected meshes to work on, and the names of selected objects that are skipped (lights, cameras, …).

    Raises InputError when nothing usable is selected.
    """
    meshes, skipped = [], []
    for obj in _selected_meshes(context):
        (meshes if is_user_mesh(obj) else skipped).append(obj)
    if not meshes:
        names = ", ".join(f"'{o.name}' ({o.type.lower()})" for o in skipped)
        raise mesh_data.InputError("select one or more mesh objects" + (f": {names} is not a mesh" if names else ""))
    return meshes, [o.name for o in skipped]


def _skipped_note(skipped):
    return f" (skipped, not meshes: {', '.join(skipped)})" if skipped else ""


def _active_mesh(context):
    """(mesh object, V, F) of the active object (a skeleton object stands for its mesh)."""
    _leave_edit_mode(context)
    obj = _mesh_of(context.active_object)
    V, F = mesh_data.mesh_arrays(obj)
    return obj, V, F


def _pair_with_result(context):
    """(source, target, stored result) of the selected pair; InputError when there is no match yet."""
    _leave_edit_mode(context)
    source, target = selected_pair(context)
    result = links.stored_result(source, target)
    if result is None:
        raise mesh_data.InputError(f"no stored match of '{source.name}' → '{target.name}': run Match Selected")
    return source, target, result


class NeedsSelection:
    @classmethod
    def poll(cls, context):
        return has_selection(context)


class NeedsActive:
    @classmethod
    def poll(cls, context):
        return context.active_object is not None


_ROLLBACK_KINDS = ("objects", "armatures", "meshes", "actions", "materials", "collections")


def _scene_snapshot():
    """What an operator may add: data-blocks by kind, and each mesh object's vertex groups,
    attributes and modifiers (by name)."""
    ids = {k: set(getattr(bpy.data, k).keys()) for k in _ROLLBACK_KINDS}
    parts = {}
    for o in bpy.data.objects:
        if o.type == 'MESH':
            parts[o.name] = ({g.name for g in o.vertex_groups}, {a.name for a in o.data.attributes},
                             {m.name for m in o.modifiers}, o.parent)
    return ids, parts


def _roll_back(snapshot):
    """Remove everything added since ``snapshot``, so that a failed operator leaves the scene as it
    was (objects first: they hold the other data-blocks)."""
    ids, parts = snapshot
    for kind in _ROLLBACK_KINDS:
        coll = getattr(bpy.data, kind)
        for name in [n for n in coll.keys() if n not in ids[kind]]:
            try:
                coll.remove(coll[name])
            except (ReferenceError, RuntimeError):
                pass
    for o in bpy.data.objects:
        if o.name not in parts:
            continue
        groups, attrs, mods, parent = parts[o.name]
        for g in [g for g in o.vertex_groups if g.name not in groups]:
            o.vertex_groups.remove(g)
        for name in [a.name for a in o.data.attributes if a.name not in attrs]:
            o.data.attributes.remove(o.data.attributes[name])
        for m in [m for m in o.modifiers if m.name not in mods]:
            o.modifiers.remove(m)
        if o.parent is not parent:
            o.parent = parent


class GuardedOperator:
    """Mixin: ``run(context)`` does the work; errors are reported, not raised, and whatever the
    failed run added to the scene is removed again."""

    bl_options = {'REGISTER', 'UNDO'}

    def execute(self, context):
        settings = context.scene.symcorr
        snapshot = _scene_snapshot()
        try:
            native.load()
            message = self.run(context)
        except (mesh_data.InputError, native.NativeModuleError) as exc:
            _roll_back(snapshot)
            return self._fail(settings, str(exc))
        except Exception as exc:  # engine errors (symcorr.Error and subclasses) and anything unexpected
            _roll_back(snapshot)
            sc = native._module
            if sc is None or not isinstance(exc, sc.Error):
                traceback.print_exc()
            return self._fail(settings, f"{type(exc).__name__}: {exc}")
        settings.last_error = ""
        if message:
            settings.last_message = message
            self.report({'INFO'}, message)
        return {'FINISHED'}

    def _fail(self, settings, text):
        settings.last_error = text
        self.report({'ERROR'}, text)
        return {'CANCELLED'}


class SYMCORR_OT_extract_skeleton(NeedsSelection, GuardedOperator, bpy.types.Operator):
    """Extract the curve skeleton of each selected mesh into an editable wire object <name>.skeleton"""

    bl_idname = "symcorr.extract_skeleton"
    bl_label = "Extract Skeleton"

    def run(self, context):
        _leave_edit_mode(context)
        meshes, skipped = _user_meshes(context)
        sc = engine.module()
        done = []
        progress = engine.Progress(context, [(m.name, 1) for m in meshes])
        try:
            for i, obj in enumerate(meshes):
                progress.begin_step(i)
                V, F = mesh_data.mesh_arrays(obj)
                t = time.monotonic()
                s, info = sc.extract_skeleton(V, F, progress=lambda stage, f: progress.update(f, stage))
                skeleton_object.write_skeleton_object(obj, s)
                done.append(f"{obj.name}: {s.n_nodes} nodes, {s.kinds.count('end')} ends, "
                            f"{s.kinds.count('junction')} junctions ({time.monotonic() - t:.2f} s)")
        finally:
            progress.end()
        return "skeleton " + "; ".join(done) + _skipped_note(skipped)


class SYMCORR_OT_update_skeleton(GuardedOperator, bpy.types.Operator):
    """Re-read the edited skeleton object: recompute node kinds and re-map the mesh vertices to the nodes"""

    bl_idname = "symcorr.update_skeleton"
    bl_label = "Update Skeleton"

    @classmethod
    def poll(cls, context):
        return has_selection(context) or context.active_object is not None

    def run(self, context):
        _leave_edit_mode(context)
        meshes = _selected_meshes(context) or [_mesh_of(context.active_object)]
        sc = engine.module()
        out = []
        for obj in meshes:
            if not is_user_mesh(obj):
                raise mesh_data.InputError(f"'{obj.name}' is not a mesh with a skeleton")
            V, F = mesh_data.mesh_arrays(obj)
            s, edited = skeleton_object.update_skeleton_object(obj, sc, V, F)
            out.append(f"{obj.name}: {s.n_nodes} nodes, {s.kinds.count('end')} ends, "
                       f"{s.kinds.count('junction')} junctions{' (edited)' if edited else ' (unchanged)'}")
        return "updated " + "; ".join(out)


class SYMCORR_OT_import_skeleton(NeedsActive, GuardedOperator, ImportHelper, bpy.types.Operator):
    """Import a skeleton file (symcorr.skeleton/1 JSON) for the active mesh"""

    bl_idname = "symcorr.import_skeleton"
    bl_label = "Import Skeleton"
    filename_ext = ".json"
    filter_glob: StringProperty(default="*.json", options={'HIDDEN'})

    def run(self, context):
        obj, V, F = _active_mesh(context)
        if not os.path.isfile(self.filepath):
            raise mesh_data.InputError(f"no such file: {self.filepath}")
        sc = engine.module()
        s = sc.read_skeleton(self.filepath)
        remapped = len(s.vertex_node) != len(V)
        if remapped:
            s.remap(V, F)
        s.validate(len(V))
        skeleton_object.write_skeleton_object(obj, s)
        return (f"{obj.name}: imported {s.n_nodes} nodes from {os.path.basename(self.filepath)}"
                + (" (vertex map recomputed for this mesh)" if remapped else ""))


class SYMCORR_OT_export_skeleton(NeedsActive, GuardedOperator, ExportHelper, bpy.types.Operator):
    """Export the (edited) skeleton of the active mesh as a symcorr.skeleton/1 JSON file"""

    bl_idname = "symcorr.export_skeleton"
    bl_label = "Export Skeleton"
    filename_ext = ".json"
    filter_glob: StringProperty(default="*.json", options={'HIDDEN'})

    def run(self, context):
        obj, V, F = _active_mesh(context)
        s, _ = skeleton_object.read_skeleton_object(obj, engine.module(), V, F)
        engine.module().write_skeleton(self.filepath, s, obj.name)
        return f"{obj.name}: wrote {s.n_nodes} nodes to {self.filepath}"


class SYMCORR_OT_show_structure(NeedsSelection, GuardedOperator, bpy.types.Operator):
    """Draw feature nodes (by kind), symmetry pairs, core paths and weak connecters of each selected mesh"""

    bl_idname = "symcorr.show_structure"
    bl_label = "Show Structure"

    def run(self, context):
        _leave_edit_mode(context)
        meshes, skipped = _user_meshes(context)
        settings = context.scene.symcorr
        out = []
        progress = engine.Progress(context, [(m.name, 1) for m in meshes])
        try:
            for i, obj in enumerate(meshes):
                progress.begin_step(i)
                prepared, _ = engine.prepared_shape(obj, "thesis", progress)
                structure.draw_structure(context, obj, prepared, settings.show_structure)
                out.append(f"{obj.name}: {prepared.n_features} features, {len(prepared.symmetry_pairs)} symmetry "
                           f"pairs, {len(prepared.core_paths)} core paths, "
                           f"{len(prepared.weak_connecters)} weak connecters")
        finally:
            progress.end()
        return "; ".join(out) + _skipped_note(skipped)


class SYMCORR_OT_match_selected(NeedsSelection, GuardedOperator, bpy.types.Operator):
    """Match the two selected meshes (the active one is the target) with the panel's options.
    From the interface the work runs beside it: progress in the status bar, Esc cancels"""

    bl_idname = "symcorr.match_selected"
    bl_label = "Match Selected"

    # Events that still reach the viewport while the match runs (looking around, not editing).
    _VIEW_EVENTS = {'MOUSEMOVE', 'INBETWEEN_MOUSEMOVE', 'MIDDLEMOUSE', 'WHEELUPMOUSE', 'WHEELDOWNMOUSE',
                    'TRACKPADPAN', 'TRACKPADZOOM', 'NDOF_MOTION'}

    def run(self, context):
        _leave_edit_mode(context)
        source, target = selected_pair(context)
        t = time.monotonic()
        result, text, notes = engine.match_objects(source, target, context.scene.symcorr, context)
        return self._finish(context, source, target, result, text, notes, time.monotonic() - t)

    def _finish(self, context, source, target, result, text, notes, seconds):
        settings = context.scene.symcorr
        links.store_result(source, target, text)
        if settings.draw_after_match:
            links.draw_links(context, source, target, result, settings.show_labels)
        n = len(result["matches"])
        msg = (f"{source.name} → {target.name}: {n} matches of {len(result['source']['feature_nodes'])} / "
               f"{len(result['target']['feature_nodes'])} feature nodes ({settings.mode}, {seconds:.2f} s)")
        if n == 0 and result.get("reason"):
            msg += f"; no match: {result['reason']}"
        if notes:
            msg += "; " + "; ".join(notes)
        return msg

    def invoke(self, context, event):
        import threading

        if bpy.app.background or context.window is None:
            return self.execute(context)
        settings = context.scene.symcorr
        self._snapshot = _scene_snapshot()
        try:
            native.load()
            _leave_edit_mode(context)
            self._pair = selected_pair(context)
            self._job = engine.MatchJob(*self._pair, settings)
        except Exception as exc:
            return self._failed(context, exc)
        self._progress = engine.SharedProgress(engine.MatchJob.STEPS)
        self._error = None
        self._t0 = time.monotonic()

        def work():
            try:
                self._job.compute(self._progress)
            except BaseException as exc:  # reported on the main thread
                self._error = exc

        self._thread = threading.Thread(target=work, name="symcorr match", daemon=True)
        wm = context.window_manager
        self._timer = wm.event_timer_add(0.1, window=context.window)
        wm.progress_begin(0, 100)
        wm.modal_handler_add(self)
        self._thread.start()
        return {'RUNNING_MODAL'}

    def modal(self, context, event):
        if event.type == 'ESC' and event.value == 'PRESS':
            self._progress.cancel = True
        if self._thread.is_alive():
            if event.type == 'TIMER':
                context.window_manager.progress_update(self._progress.value)
                state = "cancelling" if self._progress.cancel else "Esc to cancel"
                context.workspace.status_text_set(
                    f"SymCorr: {self._progress.stage} {self._progress.value:.0f} % ({state})")
            return {'PASS_THROUGH'} if event.type in self._VIEW_EVENTS else {'RUNNING_MODAL'}
        wm = context.window_manager
        wm.event_timer_remove(self._timer)
        wm.progress_end()
        context.workspace.status_text_set(None)
        if self._error is not None:
            if isinstance(self._error, engine.Cancelled):
                _roll_back(self._snapshot)
                context.scene.symcorr.last_message = "match cancelled"
                self.report({'WARNING'}, "SymCorr: match cancelled")
                return {'CANCELLED'}
            return self._failed(context, self._error)
        try:
            source, target = self._pair
            result, text, notes = self._job.apply()
            message = self._finish(context, source, target, result, text, notes, time.monotonic() - self._t0)
        except Exception as exc:  # an object deleted meanwhile, ...
            return self._failed(context, exc)
        settings = context.scene.symcorr
        settings.last_error = ""
        settings.last_message = message
        self.report({'INFO'}, message)
        return {'FINISHED'}

    def _failed(self, context, exc):
        _roll_back(getattr(self, "_snapshot", _scene_snapshot()))
        sc = native._module
        if not isinstance(exc, (mesh_data.InputError, native.NativeModuleError, ReferenceError)) and (
                sc is None or not isinstance(exc, sc.Error)):
            traceback.print_exception(type(exc), exc, exc.__traceback__)
        text = str(exc) if isinstance(exc, (mesh_data.InputError, native.NativeModuleError)) else \
            f"{type(exc).__name__}: {exc}"
        return self._fail(context.scene.symcorr, text)


def selected_pair(context):
    """(source, target): the panel's Source and Target fields when both are set, else the
    selection (exactly two meshes, the active one is the target)."""
    source, target = _explicit_pair_fields(context)
    if source is not None or target is not None:
        if source is None or target is None:
            raise mesh_data.InputError("set both Source and Target (or clear both to use the selection: "
                                       "the active mesh is the target)")
        if source == target:
            raise mesh_data.InputError(f"Source and Target are the same object '{source.name}'")
        for o in (source, target):
            if o.type != 'MESH':
                raise mesh_data.InputError(f"'{o.name}' is a {o.type.lower()} object, not a mesh")
            if o.name not in context.scene.objects:
                raise mesh_data.InputError(f"'{o.name}' is not in this scene")
        return source, target
    objs = []
    for o in selection(context):  # a selected skeleton object stands for its mesh
        o = _mesh_of(o)
        if o.get("symcorr_role") is None and o not in objs:
            objs.append(o)
    if len(objs) != 2:
        raise mesh_data.InputError(f"select exactly two mesh objects (source, then target as active); "
                                   f"{len(objs)} selected")
    for o in objs:
        if o.type != 'MESH':
            raise mesh_data.InputError(f"'{o.name}' is a {o.type.lower()} object, not a mesh")
    target = _mesh_of(context.view_layer.objects.active)
    if target not in objs:
        raise mesh_data.InputError("make one of the two selected meshes active: the active one is the target")
    source = objs[0] if objs[1] == target else objs[1]
    return source, target


class SYMCORR_OT_draw_links(NeedsSelection, GuardedOperator, bpy.types.Operator):
    """Draw the stored match of the two selected meshes as a links object in the SymCorr collection"""

    bl_idname = "symcorr.draw_links"
    bl_label = "Draw Links"

    def run(self, context):
        source, target, result = _pair_with_result(context)
        obj = links.draw_links(context, source, target, result, context.scene.symcorr.show_labels)
        return f"{obj.name}: {len(obj.data.edges)} links"


class SYMCORR_OT_inspect_link(NeedsActive, GuardedOperator, bpy.types.Operator):
    """Highlight one link's two nodes and show its score and kinds (index -1: the selected edge)"""

    bl_idname = "symcorr.inspect_link"
    bl_label = "Inspect Link"

    index: IntProperty(name="Link", default=-1, min=-1)

    def run(self, context):
        obj = context.active_object
        if obj.get("symcorr_role") == "links_display" and obj.parent is not None:
            obj = obj.parent
        if obj.get("symcorr_role") != "links":
            raise mesh_data.InputError("make a links object active (SymCorr collection)")
        _leave_edit_mode(context)
        index = self.index if self.index >= 0 else inspection.selected_edge(obj)
        if index < 0:
            raise mesh_data.InputError("select a link edge in Edit Mode, or give its index")
        if index >= len(obj.symcorr_links):
            raise mesh_data.InputError(f"link {index} does not exist ({len(obj.symcorr_links)} links)")
        obj.symcorr_active_link = index  # update callback draws the highlight
        inspection.highlight(context, obj, index)
        return inspection.describe(obj, index)


class SYMCORR_OT_remove_link(GuardedOperator, bpy.types.Operator):
    """Remove one link from the stored match (and redraw): transfers then ignore that pair"""

    bl_idname = "symcorr.remove_link"
    bl_label = "Remove Link"

    index: IntProperty(name="Link", default=-1, min=-1,
                       description="Link to remove (-1: the one selected in the list)")

    @classmethod
    def poll(cls, context):
        return links.links_object_for(context) is not None

    def run(self, context):
        obj = links.links_object_for(context)
        if obj is None:
            raise mesh_data.InputError("make a links object, or a matched mesh, active")
        pair = links.objects_of(obj)
        if pair is None:
            raise mesh_data.InputError(f"the meshes '{obj.name}' was drawn for no longer exist")
        source, target = pair
        result = links.stored_result(source, target)
        if result is None:
            raise mesh_data.InputError(f"no stored match of '{source.name}' → '{target.name}'")
        matches = result.get("matches", [])
        index = self.index if self.index >= 0 else obj.symcorr_active_link
        if not 0 <= index < len(matches):
            raise mesh_data.InputError(f"link {index} does not exist ({len(matches)} links)")
        gone = matches.pop(index)
        result.setdefault("messages", []).append(
            f"link {gone['source']}:{gone['target']} removed in Blender")
        links.store_result(source, target, json.dumps(result))
        drawn = links.draw_links(context, source, target, result, context.scene.symcorr.show_labels)
        if len(drawn.symcorr_links):
            drawn.symcorr_active_link = min(index, len(drawn.symcorr_links) - 1)
        return f"{drawn.name}: link {index} removed ({gone['source']} → {gone['target']}), {len(matches)} left"


class SYMCORR_OT_transfer(NeedsSelection, GuardedOperator, bpy.types.Operator):
    """Copy vertex groups (skin weights) and point attributes from the source to the target (active)
    through the stored match"""

    bl_idname = "symcorr.transfer"
    bl_label = "Transfer to Target"

    vertex_groups: BoolProperty(name="Vertex groups", default=True, description="Skin weights and other groups")
    attributes: BoolProperty(name="Attributes", default=True, description="Generic per-vertex attributes")
    uv_maps: BoolProperty(name="UV maps", default=True, description="UV maps, per face corner")
    reverse: BoolProperty(name="Reverse", default=False,
                          description="Copy from the target back onto the source, through the same match")

    def run(self, context):
        source, target, result = _pair_with_result(context)
        back, forward, how, *_ = transfer.surface_maps(engine.module(), source, target, result)
        vmap = back
        if self.reverse:  # the same map, read the other way: every source vertex's point on the target
            source, target, vmap = target, source, forward
        groups = transfer.transfer_vertex_groups(source, target, vmap) if self.vertex_groups else []
        attrs = transfer.transfer_attributes(source, target, vmap) if self.attributes else []
        uvs = transfer.transfer_uv_maps(source, target, vmap) if self.uv_maps else []
        if not groups and not attrs and not uvs:
            return f"'{source.name}' has no vertex groups, attributes or UV maps to transfer"
        return (f"{source.name} → {target.name}: {len(groups)} vertex groups, {len(attrs)} attributes, "
                f"{len(uvs)} UV maps (landmarks: {len(result['matches'])}; {how})")


class SYMCORR_OT_transfer_rig(NeedsSelection, GuardedOperator, bpy.types.Operator):
    """Copy the source's armature onto the target (joints moved through the match), with skin weights
    and the source rig's action"""

    bl_idname = "symcorr.transfer_rig"
    bl_label = "Transfer Rig"

    weights: BoolProperty(name="Skin weights", default=True, description="Copy the vertex groups too")
    motion: BoolProperty(name="Motion", default=True, description="Assign the source rig's action to the new rig")

    def run(self, context):
        source, target, result = _pair_with_result(context)
        rig, n_bones, groups = rig_transfer.transfer_rig(context, engine.module(), source, target, result,
                                                         self.weights, self.motion)
        action = rig.animation_data.action.name if rig.animation_data and rig.animation_data.action else "none"
        return f"{rig.name}: {n_bones} bones, {len(groups)} vertex groups, action {action}"


class SYMCORR_OT_clear(GuardedOperator, bpy.types.Operator):
    """Delete everything the add-on drew (structure, links, highlight); skeletons and results stay"""

    bl_idname = "symcorr.clear"
    bl_label = "Clear Drawings"

    def run(self, context):
        roles = {"structure", "links", "links_display", "highlight"}
        n = sum(1 for o in bpy.data.objects if o.get("symcorr_role") in roles)
        display.remove_objects(lambda o: o.get("symcorr_role") in roles)
        return f"removed {n} objects"


classes = (SYMCORR_OT_extract_skeleton, SYMCORR_OT_update_skeleton, SYMCORR_OT_import_skeleton,
           SYMCORR_OT_export_skeleton, SYMCORR_OT_show_structure, SYMCORR_OT_match_selected,
           SYMCORR_OT_draw_links, SYMCORR_OT_inspect_link, SYMCORR_OT_remove_link, SYMCORR_OT_transfer,
           SYMCORR_OT_transfer_rig, SYMCORR_OT_clear)


register, unregister = bpy.utils.register_classes_factory(classes)
