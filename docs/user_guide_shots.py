"""Screenshots of the add-on for docs/user_guide.md, taken by Blender itself under Xvfb.

    bash docs/make_user_guide_figures.sh      # runs this in a virtual X display

Blender runs with its normal UI (not -b); a timer walks through the steps of the
guide on the cow and camel of Debian's CGAL sample meshes and saves one window
screenshot per step into docs/images/ug_*.png. The SymCorr sidebar tab is opened
with a simulated click (Blender runs with --enable-event-simulate).
"""
import math
import os
import sys
import traceback

import bpy

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), ".."))
args = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
MESHES = args[0]
OUT = args[1] if len(args) > 1 else os.path.join(ROOT, "docs", "images")


def view3d():
    for window in bpy.context.window_manager.windows:
        for area in window.screen.areas:
            if area.type == 'VIEW_3D':
                region = next(r for r in area.regions if r.type == 'WINDOW')
                return window, area, region
    raise RuntimeError("no 3D view")


def override():
    window, area, region = view3d()
    return {"window": window, "screen": window.screen, "area": area, "region": region}


def look(direction=(0.35, -1.0, 0.45), distance_scale=1.0):
    """Frame everything from a direction."""
    from mathutils import Vector

    window, area, region = view3d()
    space = area.spaces.active
    space.show_region_ui = True
    space.overlay.show_floor = True
    space.shading.type = 'SOLID'
    space.shading.color_type = 'VERTEX'
    space.shading.show_xray = True
    space.shading.xray_alpha = 0.6
    r3d = space.region_3d
    d = Vector(direction).normalized()
    r3d.view_rotation = (-d).to_track_quat('-Z', 'Y')
    r3d.view_perspective = 'PERSP'
    with bpy.context.temp_override(**override()):
        bpy.ops.view3d.view_all(center=False)
    r3d.view_distance *= distance_scale


def shot(name):
    path = os.path.join(OUT, name)
    with bpy.context.temp_override(**override()):
        bpy.ops.screen.screenshot(filepath=path)
    print(f"[shots] wrote {path}", flush=True)


def open_symcorr_tab():
    """Click the sidebar's SymCorr tab (Blender 3.4 has no Python access to the active tab).

    Needs ``--enable-event-simulate``. Tabs run down the sidebar's right edge: Item, then
    Tool, View, then the add-on tabs: SymCorr is the fourth in a factory setup.
    """
    window, area, _ = view3d()
    ui = next(r for r in area.regions if r.type == 'UI')
    x = ui.x + ui.width - 10
    y = ui.y + ui.height - 170
    window.event_simulate(type='MOUSEMOVE', value='NOTHING', x=x, y=y)
    window.event_simulate(type='LEFTMOUSE', value='PRESS', x=x, y=y)
    window.event_simulate(type='LEFTMOUSE', value='RELEASE', x=x, y=y)


def select(objs, active):
    for o in bpy.context.view_layer.objects:
        o.select_set(False)
    for o in objs:
        o.select_set(True)
    bpy.context.view_layer.objects.active = active


def preferences_shot(name):
    """Edit > Preferences > Add-ons filtered to SymCorr, as a separate window's screenshot."""
    import addon_utils

    bpy.context.preferences.active_section = 'ADDONS'
    bpy.context.window_manager.addon_search = "SymCorr"
    for mod in addon_utils.modules():
        if mod.__name__ == "symcorr_blender":
            addon_utils.module_bl_info(mod)["show_expanded"] = True
    bpy.ops.screen.userpref_show()
    yield 1.5
    window = bpy.context.window_manager.windows[-1]
    area = window.screen.areas[0]
    with bpy.context.temp_override(window=window, screen=window.screen, area=area):
        bpy.ops.screen.screenshot(filepath=os.path.join(OUT, name))
    print(f"[shots] wrote {os.path.join(OUT, name)}", flush=True)
    with bpy.context.temp_override(window=window):
        bpy.ops.wm.window_close()
    yield 0.5


def steps():
    import addon_utils

    if addon_utils.enable("symcorr_blender", default_set=True) is None:  # the installed copy
        raise RuntimeError("the add-on is not installed in BLENDER_USER_SCRIPTS")
    import symcorr_blender
    from symcorr_blender import cli

    yield 1.0
    yield from preferences_shot("ug_install.png")
    for o in list(bpy.data.objects):
        bpy.data.objects.remove(o)
    sc = symcorr_blender.native.load()
    cow = cli.import_mesh(os.path.join(MESHES, "cow.off"), "cow", "y", sc)
    camel = cli.import_mesh(os.path.join(MESHES, "camel.off"), "camel", "y", sc)
    cli.place_side_by_side(cow, camel)
    select([cow, camel], camel)
    look()
    yield 1.0
    open_symcorr_tab()
    yield 1.0
    shot("ug_panel.png")

    # 1. extract skeletons, edit one in Edit Mode (tail branch selected)
    bpy.ops.symcorr.extract_skeleton()
    sk = bpy.data.objects["cow.skeleton"]
    select([sk], sk)
    bpy.ops.object.mode_set(mode='EDIT')
    bpy.ops.mesh.select_all(action='DESELECT')
    bpy.ops.object.mode_set(mode='OBJECT')
    kinds = [d.value for d in sk.data.attributes["kind"].data]
    M = sk.matrix_world
    ends = [i for i, k in enumerate(kinds) if k == 1]
    foot = min(ends, key=lambda i: (M @ sk.data.vertices[i].co).z)
    nbrs = {i: [] for i in range(len(sk.data.vertices))}
    for e in sk.data.edges:
        a, b = e.vertices
        nbrs[a].append(b)
        nbrs[b].append(a)
    prev, cur = -1, foot
    while len(nbrs[cur]) <= 2:  # walk the branch up to its junction
        sk.data.vertices[cur].select = True
        nxt = [n for n in nbrs[cur] if n != prev]
        if not nxt:
            break
        prev, cur = cur, nxt[0]
    bpy.ops.object.mode_set(mode='EDIT')
    with bpy.context.temp_override(**override()):
        bpy.ops.view3d.view_selected()
    look(distance_scale=0.55)
    window, area, region = view3d()
    area.spaces.active.region_3d.view_location = cow.matrix_world.translation
    yield 1.0
    shot("ug_skeleton_edit.png")
    bpy.ops.object.mode_set(mode='OBJECT')

    # 2. structure of the camel
    select([camel], camel)
    bpy.ops.symcorr.show_structure()
    look(direction=(0.2, -1.0, 0.3), distance_scale=0.6)
    window, area, region = view3d()
    area.spaces.active.region_3d.view_location = camel.matrix_world.translation
    yield 1.0
    shot("ug_structure.png")
    bpy.context.scene.symcorr.show_structure = False

    # 3. match, links, inspect one link
    select([cow, camel], camel)
    bpy.ops.symcorr.match_selected()
    links = next(o for o in bpy.data.objects if o.get("symcorr_role") == "links")
    select([links], links)
    bpy.ops.symcorr.inspect_link(index=0)
    look(distance_scale=0.8)
    yield 1.0
    shot("ug_match.png")


def main():
    it = steps()

    def tick():
        try:
            return next(it)
        except StopIteration:
            bpy.ops.wm.quit_blender()
            return None
        except Exception:
            traceback.print_exc()
            os._exit(1)

    bpy.app.timers.register(tick, first_interval=2.0)


main()
