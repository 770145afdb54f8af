"""Drawing a match result as geometry: the links object, its tubes, node spheres and labels.

``<source>→<target> links`` holds one edge per matched feature pair, from the
source node to the target node in world space (vertices 2k and 2k+1 for link k),
with per-edge attributes ``score``, ``source_feature``, ``target_feature`` and a
per-vertex colour (one hue per link). Children: ``… links.tubes`` (the same
segments as thin tubes, so they render) and ``… nodes`` (a sphere on each matched
node in the link's hue, grey spheres on unmatched feature nodes); optional text
labels. Re-drawing replaces all of them.
"""
import json

import numpy as np

from . import display, mesh_data

UNMATCHED_COLOUR = (0.12, 0.12, 0.14, 1.0)  # dark grey: feature nodes left unmatched


def links_name(source, target):
    return f"{source.name}→{target.name} links"


def stored_result(source, target):
    """The stored result of matching ``source`` to ``target`` (dict), or None."""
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
    for obj in (source, target):
        obj["symcorr_match"] = text
        obj["symcorr_partner"] = target.name if obj is source else source.name


def find_links_object(source, target):
    import bpy

    return bpy.data.objects.get(links_name(source, target))


def remove_links(source, target):
    name = links_name(source, target)
    display.remove_objects(lambda o: o.name == name or o.get("symcorr_links_of") == name)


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

    size = max(display.object_size(source), display.object_size(target))
    tube = display.coloured_object(f"{name}.tubes", *display.tubes(np.stack([sp, tp], axis=1), 0.006 * size, colours),
                                   coll, "links_display", parent=obj)
    tube["symcorr_links_of"] = name
    tube.show_in_front = True

    matched_s = {m["source"] for m in matches}
    matched_t = {m["target"] for m in matches}
    other_s = [f["position"] for f in S if f["id"] not in matched_s]
    other_t = [f["position"] for f in T if f["id"] not in matched_t]
    parts = [display.spheres(np.vstack([sp, tp]), 0.016 * size, np.vstack([colours, colours]))] if k else []
    if other_s:
        parts.append(display.spheres(display.world_points(source, other_s), 0.009 * size,
                                     [UNMATCHED_COLOUR] * len(other_s)))
    if other_t:
        parts.append(display.spheres(display.world_points(target, other_t), 0.009 * size,
                                     [UNMATCHED_COLOUR] * len(other_t)))
    nodes = display.coloured_object(f"{source.name}→{target.name} nodes", *display.concat(*parts), coll,
                                    "links_display", parent=obj)
    nodes["symcorr_links_of"] = name
    nodes.show_in_front = True

    if labels:
        for i in range(k):
            curve = bpy.data.curves.new(f"{name} label {i}", type='FONT')
            curve.body = f"{i}  {matches[i]['score']:.2f}"
            curve.size = 0.03 * size
            text = bpy.data.objects.new(f"{name} label {i}", curve)
            coll.objects.link(text)
            text.location = (sp[i] + tp[i]) / 2.0
            text.parent = obj
            text["symcorr_role"] = "links_display"
            text["symcorr_links_of"] = name
            text.color = colours[i]
    return obj
