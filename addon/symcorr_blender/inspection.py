"""Inspecting one link: highlight its two nodes and describe it in the panel."""
import numpy as np

from . import display

HIGHLIGHT = "SymCorr highlight"


def describe(links_obj, index):
    """One-line description of link ``index`` of a links object."""
    item = links_obj.symcorr_links[index]
    return (f"link {index}: source {item.source} ({item.source_kind}) → target {item.target} "
            f"({item.target_kind}), score {item.score:.3f}")


def selected_edge(links_obj):
    """Index of the first selected edge of the links object (object data; call after leaving Edit Mode)."""
    for e in links_obj.data.edges:
        if e.select:
            return e.index
    return -1


def _link_ends(context, links_obj):
    """World positions of the link ends (#2L×3: source, target per link) as they are now: from the
    evaluated links mesh, whose Hook modifiers follow the objects; the positions stored at draw
    time when the mesh does not have them."""
    items = links_obj.symcorr_links
    try:
        ev = links_obj.evaluated_get(context.evaluated_depsgraph_get())
        M = np.array(ev.matrix_world)
        P = np.array([v.co[:] for v in ev.data.vertices], dtype=float)
        if len(P) == 2 * len(items):
            return P @ M[:3, :3].T + M[:3, 3]
    except (AttributeError, RuntimeError, ReferenceError):
        pass
    return np.array([list(x.source_position) + list(x.target_position) for x in items], dtype=float).reshape(-1, 3)


def highlight(context, links_obj, index):
    """Draw (or clear, for index < 0) the highlight spheres of one link."""
    display.remove_objects(lambda o: o.name == HIGHLIGHT)
    if links_obj is None or index < 0 or index >= len(links_obj.symcorr_links):
        return None
    extent = _link_ends(context, links_obj)
    a, b = extent[2 * index], extent[2 * index + 1]
    size = max(float(np.linalg.norm(b - a)), 1e-6)
    ends = np.array([a, b])
    scale = float(np.linalg.norm(extent.max(axis=0) - extent.min(axis=0))) or size
    V, F, C = display.concat(
        display.spheres(ends, 0.02 * scale, [display.HIGHLIGHT_COLOUR] * 2),
        display.tubes(ends[None, :, :], 0.006 * scale, [display.HIGHLIGHT_COLOUR]))
    obj = display.coloured_object(HIGHLIGHT, V, F, C, display.collection(context), "highlight")
    obj.show_in_front = True
    obj["symcorr_link"] = index
    obj["symcorr_links_of"] = links_obj.name
    return obj
