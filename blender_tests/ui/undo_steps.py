"""Runs inside Blender with its UI (under Xvfb; undo needs a window): every operator, then Ctrl Z.

Operators are called with ``undo=True`` (second positional argument), which pushes an undo step
exactly like a click on the button. Prints one line ``UNDO <json>`` with, per operator, whether it
changed the scene and whether undo brought back the state from before it; exits 0.
"""
import json
import os
import sys
import traceback

import bpy

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
sys.path.insert(0, os.path.join(ROOT, "addon"))
sys.path.insert(0, os.path.join(ROOT, "build", "python"))
TMP = sys.argv[sys.argv.index("--") + 1]


def ctx():
    w = bpy.context.window_manager.windows[0]
    area = next(a for a in w.screen.areas if a.type == 'VIEW_3D')
    return dict(window=w, screen=w.screen, area=area, region=next(r for r in area.regions if r.type == 'WINDOW'))


def state():
    objs = {}
    for o in bpy.data.objects:
        objs[o.name] = [len(o.data.vertices) if o.type == 'MESH' else 0, "symcorr_match" in o,
                        len(o.symcorr_links), o.hide_viewport]
    return objs


def select(names, active):
    for o in bpy.context.view_layer.objects:
        o.select_set(o.name in names)
    bpy.context.view_layer.objects.active = bpy.data.objects[active]


def steps():
    import symcorr
    import symcorr_blender
    from symcorr_blender import mesh_data

    symcorr_blender.register()
    V, F = symcorr.make_shape("quadruped", 0.03)
    V2, F2 = symcorr.make_shape("quadruped", 0.035)  # another mesh: importing A's skeleton onto B changes B
    with bpy.context.temp_override(**ctx()):
        for o in list(bpy.data.objects):
            bpy.data.objects.remove(o)
        mesh_data.new_mesh_object("A", V, F)
        mesh_data.new_mesh_object("B", V2, F2)
        arm = bpy.data.objects.new("Rig", bpy.data.armatures.new("Rig"))  # a one-bone rig on A
        bpy.context.scene.collection.objects.link(arm)
        select(["Rig"], "Rig")
        bpy.ops.object.mode_set(mode='EDIT')
        bone = arm.data.edit_bones.new("body")
        bone.head, bone.tail = (-0.5, 0, 0.75), (0.5, 0, 0.75)
        bpy.ops.object.mode_set(mode='OBJECT')
        bpy.data.objects["A"].modifiers.new("Armature", 'ARMATURE').object = arm
        bpy.ops.ed.undo_push(message="setup")
    yield 0.1
    path = os.path.join(TMP, "A.skeleton.json")
    plan = [
        ("extract_skeleton", ["A", "B"], "B", {}),
        ("show_structure", ["A"], "A", {}),
        ("match_selected", ["A", "B"], "B", {}),
        ("inspect_link", ["A→B links"], "A→B links", {"index": 0}),
        ("clear", ["A"], "A", {}),
        ("draw_links", ["A", "B"], "B", {}),
        ("export_skeleton", ["A"], "A", {"filepath": path}),
        ("import_skeleton", ["B"], "B", {"filepath": path}),
        ("update_skeleton", ["A"], "A", {}),
        ("transfer", ["A", "B"], "B", {}),
        ("transfer_rig", ["A", "B"], "B", {}),
    ]
    report = {}
    for name, sel, active, kw in plan:
        with bpy.context.temp_override(**ctx()):
            select(sel, active)
            before = state()
            getattr(bpy.ops.symcorr, name)('EXEC_DEFAULT', True, **kw)
            changed = state() != before
        yield 0.1
        with bpy.context.temp_override(**ctx()):
            bpy.ops.ed.undo()
        yield 0.1
        restored = state() == before
        report[name] = {"changed": changed, "restored": restored}
        with bpy.context.temp_override(**ctx()):
            bpy.ops.ed.redo()
        yield 0.1
    print("UNDO " + json.dumps(report), flush=True)


it = steps()


def tick():
    try:
        return next(it)
    except StopIteration:
        os._exit(0)
    except Exception:
        traceback.print_exc()
        sys.stdout.flush()
        os._exit(1)


bpy.app.timers.register(tick, first_interval=1.0)
