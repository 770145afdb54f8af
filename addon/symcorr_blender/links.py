"""Drawing a match result as geometry: the links object, its tubes, node spheres and labels.

``<source>→<target> links`` holds one edge per matched feature pair, from the
source node to the target node in world space (vertices 2k and 2k+1 for link k),
with per-edge attributes ``score``, ``source_feature``, ``target_feature`` and a
per-vertex colour (one hue per link). Children: ``… links.tubes`` (the same
segments as thin tubes, so they render) and ``… nodes`` (a sphere on each matched
node in the link's hue, grey spheres on unmatched feature nodes); optional text
labels. Re-drawing replaces all of them.

The drawn geometry follows the two objects: the vertices at the source end of
every link, tube and sphere are in the vertex group ``symcorr source`` with a Hook
modifier to the source object, the others in ``symcorr target`` hooked to the
target, bound at draw time. Moving, rotating or scaling either object afterwards
moves its ends of the links (the mesh data keeps the draw-time world positions;
the evaluated mesh follows).
"""
import json
import math

import numpy as np

from . import display, mesh_data

UNMATCHED_COLOUR = (0.12, 0.12, 0.14, 1.0)  # dark grey: feature nodes left unmatched


def links_name(source, target):
    return f"{source.name}→{target.name} links"


def object_id(obj):
    """The object's stable identity (custom property ``symcorr_id``, made on first use): results
    are kept by it, so renaming an object keeps its matches. A duplicated object carries the
    original's id; it gets a new one here when the id is already taken by another object."""
    import uuid

    import bpy

    oid = obj.get("symcorr_id")
    if oid and not any(o is not obj and o.get("symcorr_id") == oid for o in bpy.data.objects):
        return oid
    oid = uuid.uuid4().hex
    obj["symcorr_id"] = oid
    return oid


def pair_key(source, target):
    """Key of the ordered pair (source, target): one stored result per ordered pair."""
    return f"{object_id(source)}>{object_id(target)}"


def _results(obj):
    try:
        d = json.loads(obj.get("symcorr_results", "{}"))
    except ValueError:
        return {}
    return d if isinstance(d, dict) else {}


def stored_result(source, target):
    """The stored result of matching ``source`` to ``target`` (dict), or None."""
    key = pair_key(source, target)
    for holder in (target, source):
        text = _results(holder).get(key)
        if text:
            try:
                return json.loads(text)
            except ValueError:
                pass
    # Files saved before results were kept by identity: the latest result, by object names.
    for holder in (target, source):
        text = holder.get("symcorr_match")
        if not text:
            continue
        try:
            result = json.loads(text)
        except ValueError:
            continue
        if result.get("source", {}).get("mesh") == source.name and result.get("target", {}).get("mesh") == target.name:
            return result
    return None


def store_result(source, target, text):
    """Keep ``text`` as the result of (source, target) on both objects, beside the results of
    their other pairs (including the reverse order); ``symcorr_match`` holds the latest one."""
    key = pair_key(source, target)
    for obj in (source, target):
        d = _results(obj)
        d[key] = text
        obj["symcorr_results"] = json.dumps(d)
        obj["symcorr_match"] = text
        partner = target if obj is source else source
        obj["symcorr_partner"] = partner.name
        obj["symcorr_partner_id"] = object_id(partner)


def find_links_object(source, target):
    import bpy

    key = pair_key(source, target)
    for o in bpy.data.objects:
        if o.get("symcorr_role") == "links" and o.get("symcorr_pair") == key:
            return o
    return bpy.data.objects.get(links_name(source, target))


def remove_links(source, target):
    name, key = links_name(source, target), pair_key(source, target)
    display.remove_objects(lambda o: o.get("symcorr_pair") == key or o.name == name or
                           o.get("symcorr_links_of") == name)


def follow_objects(obj, source, target, on_source):
    """Hook the vertices of ``obj`` flagged in ``on_source`` to ``source`` and the others to
    ``target`` (``obj`` must have the identity world matrix, its vertices in world space)."""
    on_source = np.asarray(on_source, dtype=bool)
    for name, holder, flags in (("symcorr source", source, on_source), ("symcorr target", target, ~on_source)):
        idx = np.flatnonzero(flags).tolist()
        if not idx or holder is None:
            continue
        group = obj.vertex_groups.new(name=name)
        group.add(idx, 1.0, 'REPLACE')
        hook = obj.modifiers.new(name, 'HOOK')
        hook.object = holder
        hook.vertex_group = name
        hook.falloff_type = 'NONE'
        # Identity at draw time: the hook applies holder.matrix_world · matrix_inverse.
        hook.matrix_inverse = holder.matrix_world.inverted()


def links_object_for(context):
    """The links object the panel shows: the active links object (or its tubes), or the one drawn
    for a pair of the active mesh; None."""
    import bpy

    obj = context.active_object
    if obj is None:
        return None
    if obj.get("symcorr_role") in ("links_display",) and obj.parent is not None:
        obj = obj.parent
    if obj.get("symcorr_role") == "links":
        return obj
    if obj.type == 'MESH' and obj.get("symcorr_role") is None:
        oid = obj.get("symcorr_id")

        def of_obj(o):  # drawn for one of this object's pairs (by identity: renaming keeps it)
            return not oid or oid in o.get("symcorr_pair", "").split(">")

        # By name first (a dictionary look-up on every redraw); the scan only after a rename.
        partner = obj.get("symcorr_partner")
        for name in (f"{partner}→{obj.name} links", f"{obj.name}→{partner} links"):
            if partner and name in bpy.data.objects and of_obj(bpy.data.objects[name]):
                return bpy.data.objects[name]
        if oid:
            for o in bpy.data.objects:
                if o.get("symcorr_role") == "links" and of_obj(o):
                    return o
    return None


def objects_of(links_obj):
    """(source, target) objects a links object was drawn for, found by identity; None when gone."""
    import bpy

    ids = links_obj.get("symcorr_pair", "").split(">")
    if len(ids) != 2:
        return None
    by_id = {o.get("symcorr_id"): o for o in bpy.data.objects if o.get("symcorr_id") in ids}
    if ids[0] not in by_id or ids[1] not in by_id:
        return None
    return by_id[ids[0]], by_id[ids[1]]


def draw_links(context, source, target, result, labels=False):
    """Create (or replace) the links object of ``result``; returns it."""
    import bpy

    remove_links(source, target)
    coll = display.collection(context)
    name = links_name(source, target)
    S = result["source"]["feature_nodes"]
    T = result["target"]["feature_nodes"]
    matches = result.get("matches", [])
    sp = display.world_points(source, [S[m["source"]]["position"] for m in matches]) if matches else np.zeros((0, 3))
    tp = display.world_points(target, [T[m["target"]]["position"] for m in matches]) if matches else np.zeros((0, 3))
    k = len(matches)
    V = np.empty((2 * k, 3))
    V[0::2] = sp
    V[1::2] = tp
    E = np.arange(2 * k).reshape(-1, 2)
    colours = np.array([display.hue(i) for i in range(k)]).reshape(-1, 4)
    C = np.repeat(colours, 2, axis=0)
    obj = display.coloured_object(name, V, None, C, coll, "links", edges=E)
    obj.show_in_front = True
    me = obj.data
    mesh_data.set_edge_attribute(me, "score", [m["score"] for m in matches])
    mesh_data.set_edge_attribute(me, "source_feature", [m["source"] for m in matches], 'INT')
    mesh_data.set_edge_attribute(me, "target_feature", [m["target"] for m in matches], 'INT')
    obj["symcorr_source"] = source.name
    obj["symcorr_target"] = target.name
    obj["symcorr_pair"] = pair_key(source, target)
    obj["symcorr_match"] = json.dumps(result)
    obj.symcorr_links.clear()
    for i, m in enumerate(matches):
        item = obj.symcorr_links.add()
        item.source = m["source"]
        item.target = m["target"]
        item.score = m["score"]
        item.source_kind = S[m["source"]]["kind"]
        item.target_kind = T[m["target"]]["kind"]
        item.source_position = sp[i]
        item.target_position = tp[i]
    obj.symcorr_active_link = -1
    follow_objects(obj, source, target, np.arange(2 * k) % 2 == 0)

    size = max(display.object_size(source), display.object_size(target))
    TV, TF, TC = display.tubes(np.stack([sp, tp], axis=1), 0.006 * size, colours)
    tube = display.coloured_object(f"{name}.tubes", TV, TF, TC, coll, "links_display", parent=obj)
    tube["symcorr_links_of"] = name
    tube.show_in_front = True
    follow_objects(tube, source, target, display.tube_start_mask(len(TV)))  # source end = start ring

    matched_s = {m["source"] for m in matches}
    matched_t = {m["target"] for m in matches}
    other_s = [f["position"] for f in S if f["id"] not in matched_s]
    other_t = [f["position"] for f in T if f["id"] not in matched_t]
    parts, sides = [], []
    if k:
        parts.append(display.spheres(np.vstack([sp, tp]), 0.016 * size, np.vstack([colours, colours])))
        sides.append(np.repeat(np.arange(2 * k) < k, len(parts[-1][0]) // (2 * k)))
    if other_s:
        parts.append(display.spheres(display.world_points(source, other_s), 0.009 * size,
                                     [UNMATCHED_COLOUR] * len(other_s)))
        sides.append(np.ones(len(parts[-1][0]), dtype=bool))
    if other_t:
        parts.append(display.spheres(display.world_points(target, other_t), 0.009 * size,
                                     [UNMATCHED_COLOUR] * len(other_t)))
        sides.append(np.zeros(len(parts[-1][0]), dtype=bool))
    nodes = display.coloured_object(f"{source.name}→{target.name} nodes", *display.concat(*parts), coll,
                                    "links_display", parent=obj)
    nodes["symcorr_links_of"] = name
    nodes.show_in_front = True
    if sides:
        follow_objects(nodes, source, target, np.concatenate(sides))

    if labels:
        camera = context.scene.camera
        for i in range(k):
            curve = bpy.data.curves.new(f"{name} label {i}", type='FONT')
            curve.body = f"{i}  {matches[i]['score']:.2f}"
            curve.size = 0.05 * size
            curve.align_x = 'CENTER'
            curve.extrude = 0.002 * size
            curve.offset = 0.001 * size  # a little bolder
            curve.materials.append(display.label_material(colours[i]))
            text = bpy.data.objects.new(f"{name} label {i}", curve)
            coll.objects.link(text)
            text.location = (sp[i] + tp[i]) / 2.0
            text.parent = obj
            text["symcorr_role"] = "links_display"
            text["symcorr_links_of"] = name
            text.color = colours[i]
            text.show_in_front = True
            if camera is not None:  # the text faces the scene camera, so renders can read it
                track = text.constraints.new('TRACK_TO')
                track.target = camera
                track.track_axis = 'TRACK_Z'
                track.up_axis = 'UP_Y'
            else:  # no camera: upright in the x–z plane, read from the front (−y)
                text.rotation_euler = (math.pi / 2, 0.0, 0.0)
    for child in bpy.data.objects:  # tubes, node spheres, labels: removed with their links object
        if child.get("symcorr_links_of") == name:
            child["symcorr_pair"] = obj["symcorr_pair"]
    return obj
