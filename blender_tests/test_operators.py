"""Every operator of the add-on on generated shapes: poll, execute, what it creates."""
import json
import math
import os

import numpy as np
import pytest

from conftest import add_shape, select, shape_arrays

OPERATORS = ["extract_skeleton", "update_skeleton", "import_skeleton", "export_skeleton", "show_structure",
             "match_selected", "draw_links", "inspect_link", "remove_link", "transfer", "transfer_rig", "clear"]


def op(name):
    import bpy

    return getattr(bpy.ops.symcorr, name)


def world(obj, p):
    M = np.array(obj.matrix_world)
    return M[:3, :3] @ np.asarray(p, dtype=float) + M[:3, 3]


def test_every_operator_is_registered_and_undoable(addon):
    import bpy

    for name in OPERATORS:
        cls = getattr(bpy.types, f"SYMCORR_OT_{name}")
        assert "UNDO" in cls.bl_options and "REGISTER" in cls.bl_options, name


def test_polls_need_a_selection(addon):
    import bpy

    assert not op("extract_skeleton").poll()
    assert not op("match_selected").poll()
    assert not op("show_structure").poll()
    obj = add_shape("quadruped")
    select([obj], obj)
    assert op("extract_skeleton").poll()
    assert op("match_selected").poll()
    assert op("update_skeleton").poll()
    assert op("inspect_link").poll()
    assert bpy.context.active_object is obj


def test_extract_skeleton_object_matches_native_skeleton(addon):
    import bpy
    import symcorr
    from symcorr_blender import skeleton_object

    obj = add_shape("quadruped")
    select([obj], obj)
    assert op("extract_skeleton")() == {"FINISHED"}
    sk = bpy.data.objects[f"{obj.name}.skeleton"]
    assert sk.parent is obj and sk.get("symcorr_role") == "skeleton"
    assert len(sk.data.polygons) == 0 and len(sk.data.edges) > 0
    V, F = shape_arrays("quadruped")
    native, _ = symcorr.extract_skeleton(V, F)
    assert len(sk.data.vertices) == native.n_nodes
    assert len(sk.data.edges) == native.n_edges
    radius = np.array([d.value for d in sk.data.attributes["radius"].data])
    assert np.allclose(radius, native.radius, rtol=1e-5)
    kinds = [skeleton_object.KIND_NAMES[d.value] for d in sk.data.attributes["kind"].data]
    assert kinds == native.kinds
    assert kinds.count("end") == 6  # 4 feet, head, tail
    node = np.array([d.value for d in obj.data.attributes["symcorr_node"].data])
    assert np.array_equal(node, native.vertex_node)
    # world placement: the skeleton follows its mesh
    obj.location = (2.0, -1.0, 0.5)
    bpy.context.view_layer.update()
    assert np.allclose(world(sk, sk.data.vertices[0].co), world(obj, native.positions[0]), atol=1e-5)


def _delete_tail_branch(sk):
    """Delete the branch of the end node farthest back (-x, the tail) with bmesh; returns its end position."""
    import bmesh

    me = sk.data
    bm = bmesh.new()
    bm.from_mesh(me)
    bm.verts.ensure_lookup_table()
    kind = bm.verts.layers.int.get("kind")
    ends = [v for v in bm.verts if v[kind] == 1]
    tail = min(ends, key=lambda v: v.co.x)
    tip = tuple(tail.co)
    branch, prev, cur = [tail], None, tail
    while True:
        nxt = [e.other_vert(cur) for e in cur.link_edges if e.other_vert(cur) is not prev]
        if len(cur.link_edges) > 2 and cur is not tail or not nxt:
            break
        if len(nxt[0].link_edges) > 2:
            break
        prev, cur = cur, nxt[0]
        branch.append(cur)
    bmesh.ops.delete(bm, geom=branch, context='VERTS')
    bm.to_mesh(me)
    bm.free()
    me.update()
    return np.array(tip)


def test_edited_skeleton_changes_the_next_match(addon):
    import bpy

    a = add_shape("quadruped", "A")
    b = add_shape("quadruped", "B", location=(3, 0, 0))
    select([a, b], b)
    assert op("match_selected")() == {"FINISHED"}
    before = json.loads(b["symcorr_match"])
    ends_before = [f for f in before["source"]["feature_nodes"] if f["kind"] == "end"]
    assert len(ends_before) == 6
    sk = bpy.data.objects["A.skeleton"]
    tip = _delete_tail_branch(sk)
    assert op("match_selected")() == {"FINISHED"}
    after = json.loads(b["symcorr_match"])
    ends_after = [f for f in after["source"]["feature_nodes"] if f["kind"] == "end"]
    assert len(ends_after) == 5
    assert min(np.linalg.norm(np.array(f["position"]) - tip) for f in ends_after) > 0.1
    # the match re-read the edit: the skeleton object was rewritten with the new kinds, digest up to date
    from symcorr_blender import skeleton_object

    assert not skeleton_object.is_edited(bpy.data.objects["A.skeleton"])
    assert len(after["target"]["feature_nodes"]) == len(before["target"]["feature_nodes"])


def test_update_skeleton_recomputes_kinds_and_vertex_map(addon):
    import bpy
    from symcorr_blender import skeleton_object

    obj = add_shape("quadruped")
    select([obj], obj)
    op("extract_skeleton")()
    sk = bpy.data.objects["quadruped.skeleton"]
    n0 = len(sk.data.vertices)
    _delete_tail_branch(sk)
    select([sk], sk)
    assert op("update_skeleton")() == {"FINISHED"}
    sk = bpy.data.objects["quadruped.skeleton"]
    kinds = [d.value for d in sk.data.attributes["kind"].data]
    assert kinds.count(1) == 5
    assert len(sk.data.vertices) < n0
    node = np.array([d.value for d in obj.data.attributes["symcorr_node"].data])
    assert node.min() >= 0 and node.max() < len(sk.data.vertices)
    assert len(np.unique(node)) > len(sk.data.vertices) // 2  # vertices spread over the nodes
    assert "(edited)" in bpy.context.scene.symcorr.last_message
    assert skeleton_object.skeleton_object_of(obj) is sk


def test_export_then_import_skeleton(addon, tmp_path):
    import bpy

    obj = add_shape("quadruped")
    select([obj], obj)
    op("extract_skeleton")()
    n = len(bpy.data.objects["quadruped.skeleton"].data.vertices)
    path = str(tmp_path / "q.skeleton.json")
    assert op("export_skeleton")(filepath=path) == {"FINISHED"}
    with open(path) as f:
        data = json.load(f)
    assert data["format"] == "symcorr.skeleton/1"
    bpy.data.objects.remove(bpy.data.objects["quadruped.skeleton"])
    assert op("import_skeleton")(filepath=path) == {"FINISHED"}
    assert len(bpy.data.objects["quadruped.skeleton"].data.vertices) == n
    with pytest.raises(RuntimeError, match="no such file"):
        op("import_skeleton")(filepath=str(tmp_path / "missing.json"))


def test_show_structure_draws_and_toggles(addon):
    import bpy

    obj = add_shape("humanoid")
    select([obj], obj)
    assert op("show_structure")() == {"FINISHED"}
    feats = bpy.data.objects["humanoid.features"]
    assert feats.parent is obj and feats.users_collection[0].name == "SymCorr"
    n_feat = len(feats.data.vertices) // 42  # one icosphere (42 vertices) per feature node
    assert n_feat >= 7  # 5 ends + the two junctions
    sym = bpy.data.objects["humanoid.symmetry"]
    assert len(sym.data.polygons) == 2 * 16  # two symmetry pairs (arms, legs), one 16-face tube each
    core = bpy.data.objects["humanoid.core"]
    assert len(core.data.polygons) >= 16  # the symmetry axis (spine) as a chain of tubes
    assert "2 symmetry pairs" in bpy.context.scene.symcorr.last_message
    bpy.context.scene.symcorr.show_structure = False
    assert all(bpy.data.objects[f"humanoid.{p}"].hide_viewport for p in ("features", "symmetry", "core", "weak"))
    bpy.context.scene.symcorr.show_structure = True
    assert not feats.hide_viewport


def group_weights(obj, name):
    """Per-vertex weights of the vertex group ``name`` of ``obj`` (0 where a vertex is not in it)."""
    out = np.zeros(len(obj.data.vertices))
    gi = obj.vertex_groups[name].index
    for v in obj.data.vertices:
        for e in v.groups:
            if e.group == gi:
                out[v.index] = e.weight
    return out


def _match_pair(translate=True):
    import bpy

    a = add_shape("quadruped", "A")
    b = add_shape("quadruped", "B")
    if translate:
        a.location = (-1.0, 2.0, 0.5)
        a.rotation_euler = (0.3, -0.2, 0.9)
        a.scale = (1.5, 1.5, 1.5)
        b.location = (4.0, 0.0, -1.0)
        b.rotation_euler = (0.0, 0.0, math.pi / 2)
        b.scale = (0.7, 0.8, 0.9)
    bpy.context.view_layer.update()
    select([a, b], b)
    assert op("match_selected")() == {"FINISHED"}
    return a, b


def test_links_have_one_edge_per_match_at_world_positions(addon):
    import bpy

    a, b = _match_pair(translate=True)
    result = json.loads(b["symcorr_match"])
    links = bpy.data.objects["A→B links"]
    assert links.users_collection[0].name == "SymCorr"
    assert len(result["matches"]) >= 6
    assert len(links.data.edges) == len(result["matches"])
    ska, skb = bpy.data.objects["A.skeleton"], bpy.data.objects["B.skeleton"]
    S, T = result["source"]["feature_nodes"], result["target"]["feature_nodes"]
    for k, m in enumerate(result["matches"]):
        e = links.data.edges[k]
        p, q = (np.array(links.data.vertices[i].co) for i in e.vertices)
        assert np.allclose(p, world(a, S[m["source"]]["position"]), atol=1e-4)
        assert np.allclose(q, world(b, T[m["target"]]["position"]), atol=1e-4)
        # the same point as the skeleton object's node, through the parenting
        assert np.allclose(p, world(ska, ska.data.vertices[S[m["source"]]["skeleton_node"]].co), atol=1e-4)
        assert np.allclose(q, world(skb, skb.data.vertices[T[m["target"]]["skeleton_node"]].co), atol=1e-4)
    scores = [d.value for d in links.data.attributes["score"].data]
    assert np.allclose(scores, [m["score"] for m in result["matches"]], atol=1e-6)
    colours = np.array([d.color[:] for d in links.data.color_attributes["symcorr_color"].data])
    assert np.allclose(colours[0::2], colours[1::2])  # one hue per link, same at both ends
    assert len({tuple(np.round(c, 3)) for c in colours[0::2]}) == len(result["matches"])
    assert len(links.symcorr_links) == len(result["matches"])
    # The tubes show the same colours in the default Solid shading (material colour): one material
    # per link, whose viewport colour is the link's colour.
    tubes = bpy.data.objects["A→B links.tubes"]
    tube_colours = np.array([d.color[:] for d in tubes.data.color_attributes["symcorr_color"].data])
    assert len(tubes.data.materials) == len(result["matches"])
    for poly in list(tubes.data.polygons)[:: max(1, len(tubes.data.polygons) // 50)]:
        mat = tubes.data.materials[poly.material_index]
        assert np.allclose(mat.diffuse_color[:3], tube_colours[poly.vertices[0]][:3], atol=2e-3)


def _evaluated_points(obj):
    import bpy

    ev = obj.evaluated_get(bpy.context.evaluated_depsgraph_get())
    return np.array([v.co[:] for v in ev.data.vertices])


def test_links_follow_the_objects_after_drawing(addon):
    import bpy

    a, b = _match_pair(translate=True)
    links = bpy.data.objects["A→B links"]
    tubes = bpy.data.objects["A→B links.tubes"]
    nodes = bpy.data.objects["A→B nodes"]
    before = {o.name: _evaluated_points(o) for o in (links, tubes, nodes)}
    assert np.allclose(before[links.name], np.array([v.co[:] for v in links.data.vertices]), atol=1e-6)
    # Move and turn the target: the target ends follow its transform, the source ends stay.
    old = np.array(b.matrix_world)
    b.location = (b.location[0] + 2.0, b.location[1] - 1.0, b.location[2] + 0.5)
    b.rotation_euler = (0.4, 0.1, 1.2)
    bpy.context.view_layer.update()
    change = np.array(b.matrix_world) @ np.linalg.inv(old)

    def moved(P):
        return P @ change[:3, :3].T + change[:3, 3]

    after = _evaluated_points(links)
    assert np.allclose(after[0::2], before[links.name][0::2], atol=1e-5)
    assert np.allclose(after[1::2], moved(before[links.name][1::2]), atol=1e-4)
    result = json.loads(b["symcorr_match"])
    T = result["target"]["feature_nodes"]
    for k, m in enumerate(result["matches"]):
        assert np.allclose(after[2 * k + 1], world(b, T[m["target"]]["position"]), atol=1e-4)
    # Tubes and spheres: every vertex either stays (source side) or moves with the target.
    for obj in (tubes, nodes):
        P0, P1 = before[obj.name], _evaluated_points(obj)
        stayed = np.all(np.abs(P1 - P0) < 1e-5, axis=1)
        followed = np.all(np.abs(P1 - moved(P0)) < 1e-4, axis=1)
        assert np.all(stayed | followed), obj.name
        assert stayed.any() and followed.any(), obj.name
    # Each tube's start ring is its source end, its end ring the target end.
    from symcorr_blender import display

    start = display.tube_start_mask(len(before[tubes.name]))
    assert start.any() and (~start).any()
    P1 = _evaluated_points(tubes)
    assert np.allclose(P1[start], before[tubes.name][start], atol=1e-5)
    assert np.allclose(P1[~start], moved(before[tubes.name][~start]), atol=1e-4)
    # Moving the source moves the other ends.
    a.location = (a.location[0] - 3.0, a.location[1], a.location[2])
    bpy.context.view_layer.update()
    again = _evaluated_points(links)
    assert np.allclose(again[0::2], before[links.name][0::2] + np.array([-3.0, 0.0, 0.0]), atol=1e-4)


def test_object_transforms_do_not_change_the_result(addon):
    import bpy

    a, b = _match_pair(translate=False)
    plain = json.loads(b["symcorr_match"])["matches"]
    bpy.ops.wm.read_homefile(use_empty=True)
    a, b = _match_pair(translate=True)
    moved = json.loads(b["symcorr_match"])["matches"]
    assert [(m["source"], m["target"]) for m in plain] == [(m["source"], m["target"]) for m in moved]


def test_identical_shapes_match_identically(addon):
    a, b = _match_pair(translate=True)
    result = json.loads(b["symcorr_match"])
    S, T = result["source"]["feature_nodes"], result["target"]["feature_nodes"]
    assert len(result["matches"]) == len(S) == len(T)
    for m in result["matches"]:
        assert S[m["source"]]["surface_vertex"] == T[m["target"]]["surface_vertex"]


def test_redraw_replaces_and_clear_removes(addon):
    import bpy

    a, b = _match_pair(translate=False)
    n_objects = len(bpy.data.objects)
    assert op("draw_links")() == {"FINISHED"}
    assert len(bpy.data.objects) == n_objects
    assert op("clear")() == {"FINISHED"}
    assert "A→B links" not in bpy.data.objects
    assert "A.skeleton" in bpy.data.objects and b.get("symcorr_match")
    assert op("draw_links")() == {"FINISHED"}
    assert "A→B links" in bpy.data.objects


def test_labels(addon):
    import bpy

    bpy.context.scene.symcorr.show_labels = True
    a, b = _match_pair(translate=False)
    labels = [o for o in bpy.data.objects if o.type == 'FONT' and o.parent is bpy.data.objects["A→B links"]]
    assert len(labels) == len(json.loads(b["symcorr_match"])["matches"])
    colours = {tuple(np.round(o.color[:3], 3)) for o in labels}
    assert len(colours) == len(labels)
    for o in labels:  # emissive in the link's colour (renders), upright without a camera, in front
        mat = o.data.materials[0]
        assert np.allclose(mat.diffuse_color[:3], o.color[:3], atol=2e-3)
        assert any(n.type == 'EMISSION' for n in mat.node_tree.nodes)
        assert o.show_in_front and abs(o.rotation_euler[0] - math.pi / 2) < 1e-6
    # With a scene camera the labels face it.
    cam = bpy.data.objects.new("Cam", bpy.data.cameras.new("Cam"))
    bpy.context.scene.collection.objects.link(cam)
    bpy.context.scene.camera = cam
    assert op("draw_links")() == {"FINISHED"}
    labels = [o for o in bpy.data.objects if o.type == 'FONT' and o.parent is bpy.data.objects["A→B links"]]
    assert labels and all(c.type == 'TRACK_TO' and c.target is cam for o in labels for c in o.constraints)


def test_inspect_link_highlights_its_nodes(addon):
    import bpy

    a, b = _match_pair(translate=True)
    links = bpy.data.objects["A→B links"]
    select([links], links)
    assert op("inspect_link")(index=2) == {"FINISHED"}
    hl = bpy.data.objects["SymCorr highlight"]
    item = links.symcorr_links[2]
    V = np.array([v.co[:] for v in hl.data.vertices])
    centres = [V[:42].mean(axis=0), V[42:84].mean(axis=0)]
    assert np.allclose(centres[0], item.source_position, atol=1e-4)
    assert np.allclose(centres[1], item.target_position, atol=1e-4)
    assert "score" in bpy.context.scene.symcorr.last_message
    # selecting an edge (as in Edit Mode) and inspecting without an index
    for e in links.data.edges:
        e.select = e.index == 1
    assert op("inspect_link")() == {"FINISHED"}
    assert links.symcorr_active_link == 1
    assert bpy.data.objects["SymCorr highlight"]["symcorr_link"] == 1
    with pytest.raises(RuntimeError, match="does not exist"):
        op("inspect_link")(index=999)
    # After the target moves, the highlight sits on the link's moved end.
    b.location = (b.location[0] + 1.5, b.location[1], b.location[2])
    bpy.context.view_layer.update()
    select([links], links)
    assert op("inspect_link")(index=2) == {"FINISHED"}
    V = np.array([v.co[:] for v in bpy.data.objects["SymCorr highlight"].data.vertices])
    assert np.allclose(V[:42].mean(axis=0), item.source_position, atol=1e-4)
    assert np.allclose(V[42:84].mean(axis=0), np.array(item.target_position) + [1.5, 0.0, 0.0], atol=1e-4)


def test_source_and_target_fields_replace_the_selection(addon):
    import bpy

    a = add_shape("quadruped", "A")
    b = add_shape("humanoid", "B")
    s = bpy.context.scene.symcorr
    # Nothing selected: the fields alone say what to match, in their order.
    for o in bpy.context.view_layer.objects:
        o.select_set(False)
    s.source_object, s.target_object = b, a
    assert op("match_selected")() == {"FINISHED"}
    result = json.loads(a["symcorr_match"])
    assert result["source"]["feature_nodes"] and "B→A links" in bpy.data.objects
    assert op("draw_links")() == {"FINISHED"}
    # The fields win over a selection that says the opposite.
    select([a, b], b)
    assert op("draw_links")() == {"FINISHED"}
    assert "A→B links" not in bpy.data.objects
    # One field alone is an error that says what to do; cleared fields give back the selection.
    s.target_object = None
    with pytest.raises(RuntimeError, match="set both Source and Target"):
        op("match_selected")()
    s.source_object = None
    assert op("match_selected")() == {"FINISHED"}
    assert "A→B links" in bpy.data.objects


def test_remove_link_edits_the_stored_match_and_the_drawing(addon):
    import bpy

    a, b = _match_pair(translate=True)
    before = json.loads(b["symcorr_match"])["matches"]
    links_obj = bpy.data.objects["A→B links"]
    bpy.context.view_layer.objects.active = links_obj
    links_obj.symcorr_active_link = 1
    assert op("remove_link")() == {"FINISHED"}
    after = json.loads(b["symcorr_match"])
    assert after["matches"] == before[:1] + before[2:]
    assert json.loads(a["symcorr_match"])["matches"] == after["matches"]  # both meshes keep it
    assert any("removed in Blender" in m for m in after["messages"])
    drawn = bpy.data.objects["A→B links"]
    assert len(drawn.data.edges) == len(before) - 1 == len(drawn.symcorr_links)
    # From the target mesh, by index; an index past the end is an error.
    bpy.context.view_layer.objects.active = b
    assert op("remove_link")(index=0) == {"FINISHED"}
    assert json.loads(b["symcorr_match"])["matches"] == before[2:]
    with pytest.raises(RuntimeError, match="does not exist"):
        op("remove_link")(index=99)
    # The transfer goes through the edited match.
    select([a, b], b)
    assert op("transfer")() == {"FINISHED"}


def test_custom_tolerances_start_at_the_engines_defaults(addon):
    import bpy
    from symcorr_blender import native

    defaults = native.load().default_tolerances()
    s = bpy.context.scene.symcorr
    for prop, key in (("centricity_tolerance", "centricity"), ("trunk_tolerance", "trunk_distance"),
                      ("path_length_tolerance", "path_length"), ("path_radius_tolerance", "path_radius"),
                      ("rotation_distortion_tolerance", "rotation_distortion")):
        assert getattr(s, prop) == pytest.approx(defaults[key], abs=1e-6), prop
    # Ticking the box alone gives the same result as the defaults.
    a, b = _match_pair(translate=False)
    plain = [(m["source"], m["target"]) for m in json.loads(b["symcorr_match"])["matches"]]
    s.custom_tolerances = True
    a, b = _match_pair(translate=False)
    custom = [(m["source"], m["target"]) for m in json.loads(b["symcorr_match"])["matches"]]
    assert custom == plain


def test_electors_mode_and_options(addon):
    import bpy

    s = bpy.context.scene.symcorr
    s.mode = "electors"
    s.partial = False
    s.custom_tolerances = True
    s.rotation_distortion_tolerance = 2.0
    a, b = _match_pair(translate=False)
    result = json.loads(b["symcorr_match"])
    assert result["mode"] == "electors"
    assert len(result["matches"]) > 0


def test_save_and_reload_keep_results(addon, tmp_path):
    import bpy

    a, b = _match_pair(translate=True)
    text = b["symcorr_match"]
    n_links = len(bpy.data.objects["A→B links"].data.edges)
    path = str(tmp_path / "saved.blend")
    bpy.ops.wm.save_as_mainfile(filepath=path)
    bpy.ops.wm.read_homefile(use_empty=True)
    assert "B" not in bpy.data.objects
    bpy.ops.wm.open_mainfile(filepath=path)
    b = bpy.data.objects["B"]
    assert json.loads(b["symcorr_match"]) == json.loads(text)
    links = bpy.data.objects["A→B links"]
    assert len(links.data.edges) == n_links and len(links.symcorr_links) == n_links
    assert "radius" in bpy.data.objects["A.skeleton"].data.attributes
    # the reloaded skeleton is used as is (not edited)
    from symcorr_blender import skeleton_object

    assert not skeleton_object.is_edited(bpy.data.objects["A.skeleton"])
    select([bpy.data.objects["A"], b], b)
    assert op("match_selected")() == {"FINISHED"}
    assert json.loads(b["symcorr_match"])["matches"] == json.loads(text)["matches"]


def test_transfer_skin_weights_and_attributes(addon):
    """Identical shapes, one moved and turned: weights and attributes arrive on the same vertices."""
    import bpy
    from symcorr_blender import mesh_data

    a, b = _match_pair(translate=True)
    V = np.array([v.co[:] for v in a.data.vertices])
    left = a.vertex_groups.new(name="left")  # the +y half (the quadruped is mirror-symmetric about y = 0)
    left.add([int(i) for i in np.flatnonzero(V[:, 1] > 0.05)], 1.0, 'REPLACE')
    head = a.vertex_groups.new(name="head")
    head.add([int(i) for i in np.flatnonzero(V[:, 0] > 0.8)], 0.5, 'REPLACE')
    mesh_data.set_point_attribute(a.data, "height", V[:, 2])
    select([a, b], b)
    assert op("transfer")() == {"FINISHED"}
    W = np.array([v.co[:] for v in b.data.vertices])  # b's local coordinates equal a's (same mesh)
    got_left = np.zeros(len(W))
    got_head = np.zeros(len(W))
    for v in b.data.vertices:
        for g in v.groups:
            if b.vertex_groups[g.group].name == "left":
                got_left[v.index] = g.weight
            if b.vertex_groups[g.group].name == "head":
                got_head[v.index] = g.weight
    assert np.mean(got_left == (W[:, 1] > 0.05)) > 0.97  # left stays left: no mirror flip
    assert np.mean(np.isclose(got_head, np.where(W[:, 0] > 0.8, 0.5, 0.0))) > 0.97
    height = np.array([d.value for d in b.data.attributes["height"].data])
    assert np.median(np.abs(height - W[:, 2])) < 0.01
    assert "2 vertex groups, 1 attributes, 0 UV maps" in bpy.context.scene.symcorr.last_message


def test_weights_and_uvs_are_interpolated_across_resolutions(addon):
    """The same body at two resolutions: a smooth weight and a UV map arrive smooth (interpolated
    over the source triangles, not copied from a nearest vertex) and close to the known answer."""
    import bpy
    from symcorr_blender import mesh_data

    a = add_shape("quadruped", "A", voxel=0.035)
    b = add_shape("quadruped", "B", voxel=0.027)
    select([a, b], b)
    assert op("match_selected")() == {"FINISHED"}
    VA = np.array([v.co[:] for v in a.data.vertices])
    VB = np.array([v.co[:] for v in b.data.vertices])
    lo, hi = VA[:, 2].min(), VA[:, 2].max()
    g = a.vertex_groups.new(name="height")
    for i, z in enumerate(VA[:, 2]):
        g.add([i], float((z - lo) / (hi - lo)), 'REPLACE')
    uv = a.data.uv_layers.new(name="UVMap")
    loop_vertex = np.array([lp.vertex_index for lp in a.data.loops])
    uv.data.foreach_set("uv", VA[loop_vertex][:, [0, 2]].astype(np.float32).ravel())
    select([a, b], b)
    assert op("transfer")() == {"FINISHED"}
    assert "surface map" in bpy.context.scene.symcorr.last_message
    got = group_weights(b, "height")
    truth = np.clip((VB[:, 2] - lo) / (hi - lo), 0.0, 1.0)
    assert np.median(np.abs(got - truth)) < 0.02
    assert len(np.unique(np.round(got, 4))) > 0.5 * len(VB)  # smooth, not a few blocks
    buv = np.empty(len(b.data.loops) * 2, dtype=np.float64)
    b.data.uv_layers["UVMap"].data.foreach_get("uv", buv)
    buv = buv.reshape(-1, 2)
    bl = np.array([lp.vertex_index for lp in b.data.loops])
    size = np.linalg.norm(VA.max(axis=0) - VA.min(axis=0))
    assert np.median(np.linalg.norm(buv - VB[bl][:, [0, 2]], axis=1)) < 0.01 * size


def _posed_humanoid(name, angle):
    """The generated humanoid with feet (they point forward, so its left and right differ: a
    mirror-symmetric body without them has two equally right answers) with its +x arm lowered by
    ``angle`` (radians) about the shoulder, blended over the shoulder so the surface stays smooth:
    the same vertices in another pose."""
    from symcorr_blender import mesh_data

    V, F = shape_arrays("humanoid_feet", 0.03)
    V = np.array(V, dtype=float)
    t = np.clip((V[:, 0] - 0.22) / 0.12, 0.0, 1.0)
    a = angle * t * t * (3 - 2 * t)  # smoothstep over the shoulder
    pivot = np.array([0.25, 0.0, 1.3])
    d = V - pivot
    posed = V.copy()
    posed[:, 0] = pivot[0] + np.cos(a) * d[:, 0] + np.sin(a) * d[:, 2]
    posed[:, 2] = pivot[2] - np.sin(a) * d[:, 0] + np.cos(a) * d[:, 2]
    return mesh_data.new_mesh_object(name, posed, F)


def test_weights_transfer_between_two_poses_and_back(addon):
    """Two poses of one character (same vertex ids, so the answer is known): a weight graded across
    the body arrives with a bounded error, source → target and target → source (Reverse)."""
    import bpy

    a = _posed_humanoid("A", 0.0)
    b = _posed_humanoid("B", math.radians(50))
    select([a, b], b)
    assert op("match_selected")() == {"FINISHED"}
    V = np.array([v.co[:] for v in a.data.vertices])
    truth = np.clip((V[:, 0] + 0.75) / 1.5, 0.0, 1.0)  # 0 at the -x hand, 1 at the +x hand
    g = a.vertex_groups.new(name="grade")
    for i, w in enumerate(truth):
        g.add([i], float(w), 'REPLACE')
    select([a, b], b)
    assert op("transfer")() == {"FINISHED"}
    got = group_weights(b, "grade")
    err = np.abs(got - truth)
    assert np.median(err) < 0.02 and np.percentile(err, 95) < 0.08, (np.median(err), np.percentile(err, 95))
    # Back: a group made on the posed target lands on the source's same vertices.
    h = b.vertex_groups.new(name="back")
    for i, w in enumerate(truth):
        h.add([i], float(1.0 - w), 'REPLACE')
    assert op("transfer")(reverse=True) == {"FINISHED"}
    assert "B → A" in bpy.context.scene.symcorr.last_message
    back = group_weights(a, "back")
    err = np.abs(back - (1.0 - truth))
    assert np.median(err) < 0.02 and np.percentile(err, 95) < 0.08, (np.median(err), np.percentile(err, 95))


def test_transfer_falls_back_on_the_landmark_map_and_says_so(addon, monkeypatch):
    import bpy
    from symcorr_blender import engine

    a, b = _match_pair(translate=False)
    g = a.vertex_groups.new(name="all")
    g.add(list(range(len(a.data.vertices))), 1.0, 'REPLACE')
    sc = engine.module()

    def broken(*args, **kwargs):
        raise sc.SolverError("Laplace basis: the eigensolver did not converge")

    monkeypatch.setattr(sc, "dense_map_prepared", broken)
    select([a, b], b)
    assert op("transfer")() == {"FINISHED"}
    message = bpy.context.scene.symcorr.last_message
    assert "landmark map" in message and "did not converge" in message
    assert all(len(v.groups) == 1 for v in b.data.vertices)


def test_transfer_needs_a_match(addon):
    a = add_shape("quadruped", "A")
    b = add_shape("quadruped", "B")
    select([a, b], b)
    with pytest.raises(RuntimeError, match="no stored match"):
        op("transfer")()


def test_selected_skeleton_objects_stand_for_their_meshes(addon):
    import bpy

    a = add_shape("quadruped", "A")
    b = add_shape("quadruped", "B")
    select([a, b], b)
    op("extract_skeleton")()
    select([bpy.data.objects["A.skeleton"], bpy.data.objects["B.skeleton"]], bpy.data.objects["B.skeleton"])
    assert op("match_selected")() == {"FINISHED"}
    assert "A→B links" in bpy.data.objects


def test_results_are_kept_by_identity_and_per_ordered_pair(addon):
    import bpy

    a = add_shape("quadruped", "A")
    b = add_shape("quadruped", "B", location=(3, 0, 0), voxel=0.035)
    select([a, b], b)
    assert op("match_selected")() == {"FINISHED"}
    forward = json.loads(b["symcorr_match"])
    # Renaming both objects keeps the match: Draw Links and Transfer still find it.
    a.name, b.name = "Hero", "Villain"
    g = a.vertex_groups.new(name="tail")
    g.add(list(range(40)), 1.0, 'REPLACE')
    select([a, b], b)
    assert op("transfer")() == {"FINISHED"}
    assert "tail" in b.vertex_groups
    assert op("draw_links")() == {"FINISHED"}
    links = [o for o in bpy.data.objects if o.get("symcorr_role") == "links"]
    assert len(links) == 1  # redrawn in place of the old one, not beside it
    # Matching the other way round keeps both results, one per ordered pair.
    select([a, b], a)
    assert op("match_selected")() == {"FINISHED"}
    from symcorr_blender import links as links_module

    back = links_module.stored_result(b, a)
    again = links_module.stored_result(a, b)
    assert back is not None and again is not None
    assert again["matches"] == forward["matches"]
    assert len([o for o in bpy.data.objects if o.get("symcorr_role") == "links"]) == 2


def test_the_cache_folder_of_the_panel_prepares_each_shape_once(addon, tmp_path):
    """With a Cache folder set, a shape prepared once (in this file or another, or by `symcorr
    prepare`) is read back: new objects of the same mesh get their skeleton from the cache."""
    import bpy

    engine = __import__(addon.__name__ + ".engine", fromlist=["engine"])
    bpy.context.scene.symcorr.cache_dir = str(tmp_path / "cache")
    try:
        a, b = _match_pair(translate=False)
        first = json.loads(b["symcorr_match"])["matches"]
        assert len(list((tmp_path / "cache").glob("*.symprep"))) == 1  # A and B are one mesh
        engine.clear_cache()
        bpy.ops.wm.read_homefile(use_empty=True)
        bpy.context.scene.symcorr.cache_dir = str(tmp_path / "cache")
        a, b = _match_pair(translate=False)
        assert "skeleton read from the cache" in bpy.context.scene.symcorr.last_message
        assert "A.skeleton" in bpy.data.objects  # the skeleton object comes from the cache entry
        assert json.loads(b["symcorr_match"])["matches"] == first
    finally:
        bpy.context.scene.symcorr.cache_dir = ""


def test_match_work_runs_off_the_main_thread_and_esc_cancels_it(addon):
    # What the interactive Match does: the job is made from the objects, computed on a worker
    # thread (no Blender data touched there) while the progress advances, and applied afterwards;
    # a cancel request stops the native work through the progress callback.
    import threading

    import bpy
    from symcorr_blender import engine

    a = add_shape("quadruped", "A")
    b = add_shape("quadruped", "B")
    settings = bpy.context.scene.symcorr
    job = engine.MatchJob(a, b, settings)
    progress = engine.SharedProgress(engine.MatchJob.STEPS)
    seen, errors = [], []

    def work():
        try:
            job.compute(progress)
        except BaseException as exc:
            errors.append(exc)

    thread = threading.Thread(target=work)
    thread.start()
    while thread.is_alive():
        seen.append(progress.value)
        thread.join(0.01)
    assert not errors and progress.value == pytest.approx(100.0)
    assert seen == sorted(seen) and len(set(seen)) > 2  # it advanced while the thread ran
    assert "A.skeleton" not in bpy.data.objects  # nothing written before apply
    result, text, notes = job.apply()
    assert "A.skeleton" in bpy.data.objects and len(result["matches"]) >= 6
    select([a, b], b)
    assert op("match_selected")() == {"FINISHED"}
    assert json.loads(b["symcorr_match"])["matches"] == result["matches"]  # same as the synchronous match
    # Without a window (background, scripts) invoking runs the match in place.
    assert op("match_selected")('INVOKE_DEFAULT') == {"FINISHED"}

    # Cancelled on the way, inside the native skeleton extraction: the worker ends with Cancelled
    # soon after and nothing was written.
    import time

    c = add_shape("humanoid", "C")
    job = engine.MatchJob(c, b, settings)
    progress = engine.SharedProgress(engine.MatchJob.STEPS)
    errors.clear()
    thread = threading.Thread(target=work)
    thread.start()
    while thread.is_alive() and progress.value <= 0.0:
        time.sleep(0.001)
    progress.cancel = True
    t = time.monotonic()
    thread.join(60)
    assert not thread.is_alive() and time.monotonic() - t < 5.0
    assert len(errors) == 1 and isinstance(errors[0], engine.Cancelled)
    assert "C.skeleton" not in bpy.data.objects
