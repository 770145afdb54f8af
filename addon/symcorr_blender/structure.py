"""Show structure: feature nodes, symmetry pairs, core paths and weak connecters of one shape.

Four objects parented to the mesh (local coordinates, so they follow it):
``<mesh>.features`` (spheres coloured by kind: end orange, junction blue, node
promoted by the diagnosis green), ``<mesh>.symmetry`` (magenta tubes between
symmetric feature nodes), ``<mesh>.core`` (yellow tubes along the core paths)
and ``<mesh>.weak`` (red tubes on weak connecters). All carry the role
``structure`` and are toggled by *Show structure*.
"""
import numpy as np

from . import display


def structure_names(mesh_obj):
    return [f"{mesh_obj.name}.{part}" for part in ("features", "symmetry", "core", "weak")]


def draw_structure(context, mesh_obj, prepared, visible=True):
    """Create (or replace) the structure objects of ``mesh_obj`` from a PreparedShape; returns them."""
    coll = display.collection(context)
    sk = prepared.skeleton
    P = np.asarray(sk.positions)
    kinds = sk.kinds
    local_size = float(np.linalg.norm(P.max(axis=0) - P.min(axis=0))) if len(P) else 1.0
    mesh_size = float(np.linalg.norm(np.ptp(np.array([c[:] for c in mesh_obj.bound_box]), axis=0))) or local_size
    r_node, r_tube = 0.012 * mesh_size, 0.003 * mesh_size
    feats = list(prepared.feature_nodes)
    names = structure_names(mesh_obj)
    out = []

    colours = [display.KIND_COLOURS.get(kinds[n], display.KIND_COLOURS["regular"]) for n in feats]
    out.append(display.coloured_object(names[0], *display.spheres(P[feats], r_node, colours), coll, "structure",
                                       parent=mesh_obj))
    pairs = [(P[feats[a]], P[feats[b]]) for a, b in prepared.symmetry_pairs]
    out.append(display.coloured_object(names[1], *display.tubes(pairs, r_tube, [display.SYMMETRY_COLOUR] * len(pairs)),
                                       coll, "structure", parent=mesh_obj))
    core = [(P[p[i]], P[p[i + 1]]) for p in prepared.core_paths for i in range(len(p) - 1)]
    out.append(display.coloured_object(names[2], *display.tubes(core, 1.5 * r_tube, [display.CORE_COLOUR] * len(core)),
                                       coll, "structure", parent=mesh_obj))
    weak = [(P[a], P[b]) for a, b in prepared.weak_connecters]
    out.append(display.coloured_object(names[3], *display.tubes(weak, 2.5 * r_tube, [display.WEAK_COLOUR] * len(weak)),
                                       coll, "structure", parent=mesh_obj))
    for obj in out:
        obj.show_in_front = True
        obj.hide_viewport = not visible
        obj.hide_render = not visible
    return out
