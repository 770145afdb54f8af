"""Geometry the add-on draws: node spheres, tubes along segments, colours, the SymCorr collection.

Everything drawn is real mesh geometry with a per-vertex colour attribute
``symcorr_color`` (made active, so Workbench's *Attribute* colouring shows it)
and materials reading the same attribute (Cycles / EEVEE). Faces of one colour
share a material whose viewport colour is that colour, so the default Solid
shading (*Material* colouring) shows the colours too. Objects carry a
``symcorr_role`` custom property so re-running an operator replaces exactly
what it drew before.
"""
import colorsys
import math

import numpy as np

from . import mesh_data

COLLECTION = "SymCorr"
COLOR_ATTRIBUTE = "symcorr_color"
MATERIAL = "SymCorr colour"

KIND_COLOURS = {
    "end": (1.0, 0.45, 0.05, 1.0),       # orange
    "junction": (0.1, 0.35, 1.0, 1.0),   # blue
    "regular": (0.2, 0.8, 0.3, 1.0),     # green: promoted by the diagnosis
}
SYMMETRY_COLOUR = (0.85, 0.2, 0.85, 1.0)
CORE_COLOUR = (1.0, 0.85, 0.1, 1.0)
WEAK_COLOUR = (0.9, 0.1, 0.1, 1.0)
HIGHLIGHT_COLOUR = (1.0, 1.0, 1.0, 1.0)


def hue(i):
    """Distinct saturated colour number ``i`` (golden-ratio hue steps)."""
    h = (0.13 + 0.61803398875 * i) % 1.0
    r, g, b = colorsys.hsv_to_rgb(h, 0.85, 0.95)
    return (r, g, b, 1.0)


def collection(context):
    """The ``SymCorr`` collection of the scene (created and linked when missing)."""
    import bpy

    coll = bpy.data.collections.get(COLLECTION)
    if coll is None:
        coll = bpy.data.collections.new(COLLECTION)
    scene = context.scene
    if coll.name not in scene.collection.children:
        scene.collection.children.link(coll)
    return coll


def remove_objects(predicate):
    """Delete every object for which ``predicate(obj)`` holds (and its now unused mesh/curve data)."""
    import bpy

    for obj in [o for o in bpy.data.objects if predicate(o)]:
        data = obj.data
        bpy.data.objects.remove(obj, do_unlink=True)
        if data is not None and data.users == 0:
            if isinstance(data, bpy.types.Mesh):
                bpy.data.meshes.remove(data)
            elif isinstance(data, bpy.types.Curve):
                bpy.data.curves.remove(data)


def colour_material():
    """Shared material that shows ``symcorr_color`` in Cycles / EEVEE."""
    import bpy

    mat = bpy.data.materials.get(MATERIAL)
    if mat is not None:
        return mat
    mat = bpy.data.materials.new(MATERIAL)
    mat.use_nodes = True
    nodes = mat.node_tree.nodes
    bsdf = next((n for n in nodes if n.type == 'BSDF_PRINCIPLED'), None)
    attr = nodes.new("ShaderNodeAttribute")
    attr.attribute_name = COLOR_ATTRIBUTE
    if bsdf is not None:
        mat.node_tree.links.new(attr.outputs["Color"], bsdf.inputs["Base Color"])
    return mat


def solid_colour_material(rgba):
    """Copy of ``colour_material()`` whose viewport (Solid) colour is ``rgba``; one per colour."""
    import bpy

    r, g, b = (round(float(x), 3) for x in rgba[:3])
    name = f"{MATERIAL} {r:.3f} {g:.3f} {b:.3f}"
    mat = bpy.data.materials.get(name)
    if mat is None:
        mat = colour_material().copy()
        mat.name = name
        mat.diffuse_color = (r, g, b, 1.0)
    return mat


def label_material(rgba):
    """Emissive material of colour ``rgba`` for text labels (readable in renders whatever the
    lighting; the same colour in Solid shading); one per colour."""
    import bpy

    r, g, b = (round(float(x), 3) for x in rgba[:3])
    name = f"SymCorr label {r:.3f} {g:.3f} {b:.3f}"
    mat = bpy.data.materials.get(name)
    if mat is not None:
        return mat
    mat = bpy.data.materials.new(name)
    mat.diffuse_color = (r, g, b, 1.0)
    mat.use_nodes = True
    nodes = mat.node_tree.nodes
    for n in list(nodes):
        nodes.remove(n)
    out = nodes.new("ShaderNodeOutputMaterial")
    em = nodes.new("ShaderNodeEmission")
    em.inputs["Color"].default_value = (r, g, b, 1.0)
    em.inputs["Strength"].default_value = 2.0
    mat.node_tree.links.new(em.outputs["Emission"], out.inputs["Surface"])
    return mat


def assign_solid_colours(mesh, F, C):
    """Give each face the material of its first corner's colour (``solid_colour_material``)."""
    F = np.asarray(F, dtype=np.int64).reshape(-1, 3)
    C = np.asarray(C, dtype=float).reshape(-1, 4)
    if not len(F) or len(C) < int(F.max()) + 1:
        mesh.materials.append(colour_material())
        return
    keys = [tuple(np.round(C[f, :3], 3)) for f in F[:, 0]]
    slot = {}
    for k in keys:
        if k not in slot:
            slot[k] = len(slot)
            mesh.materials.append(solid_colour_material(k))
    mesh.polygons.foreach_set("material_index", np.array([slot[k] for k in keys], dtype=np.int32))
    mesh.update()


# --- geometry ---------------------------------------------------------------------------------------

def _icosphere(subdivisions=1):
    t = (1.0 + math.sqrt(5.0)) / 2.0
    V = [(-1, t, 0), (1, t, 0), (-1, -t, 0), (1, -t, 0), (0, -1, t), (0, 1, t), (0, -1, -t), (0, 1, -t),
         (t, 0, -1), (t, 0, 1), (-t, 0, -1), (-t, 0, 1)]
    F = [(0, 11, 5), (0, 5, 1), (0, 1, 7), (0, 7, 10), (0, 10, 11), (1, 5, 9), (5, 11, 4), (11, 10, 2),
         (10, 7, 6), (7, 1, 8), (3, 9, 4), (3, 4, 2), (3, 2, 6), (3, 6, 8), (3, 8, 9), (4, 9, 5), (2, 4, 11),
         (6, 2, 10), (8, 6, 7), (9, 8, 1)]
    V = [np.array(v, dtype=float) / np.linalg.norm(v) for v in V]
    for _ in range(subdivisions):
        cache = {}

        def mid(a, b):
            key = (min(a, b), max(a, b))
            if key not in cache:
                m = V[a] + V[b]
                V.append(m / np.linalg.norm(m))
                cache[key] = len(V) - 1
            return cache[key]

        F = [f for a, b, c in F for f in ((a, mid(a, b), mid(a, c)), (b, mid(b, c), mid(a, b)),
                                          (c, mid(a, c), mid(b, c)), (mid(a, b), mid(b, c), mid(a, c)))]
    return np.array(V), np.array(F, dtype=np.int64)


_SPHERE = None


def spheres(centres, radius, colours):
    """Arrays ``(V, F, C)`` of one small sphere per centre, coloured per sphere."""
    global _SPHERE
    if _SPHERE is None:
        _SPHERE = _icosphere(1)
    sv, sf = _SPHERE
    centres = np.asarray(centres, dtype=float).reshape(-1, 3)
    n = len(centres)
    V = (centres[:, None, :] + radius * sv[None, :, :]).reshape(-1, 3)
    F = (sf[None, :, :] + (np.arange(n) * len(sv))[:, None, None]).reshape(-1, 3)
    C = np.repeat(np.asarray(colours, dtype=float).reshape(n, 4), len(sv), axis=0)
    return V, F, C


def tubes(segments, radius, colours, sides=8):
    """Arrays ``(V, F, C)`` of an open prism of ``sides`` sides around each segment (a, b)."""
    segments = np.asarray(segments, dtype=float).reshape(-1, 2, 3)
    colours = np.asarray(colours, dtype=float).reshape(-1, 4)
    Vs, Fs, Cs = [], [], []
    ang = np.linspace(0.0, 2.0 * math.pi, sides, endpoint=False)
    for k, (a, b) in enumerate(segments):
        d = b - a
        length = np.linalg.norm(d)
        if length < 1e-12:
            continue
        d /= length
        helper = np.array([1.0, 0.0, 0.0]) if abs(d[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
        u = np.cross(d, helper)
        u /= np.linalg.norm(u)
        w = np.cross(d, u)
        ring = radius * (np.cos(ang)[:, None] * u + np.sin(ang)[:, None] * w)
        base = sum(len(v) for v in Vs)
        Vs.append(np.vstack([a + ring, b + ring]))
        i = np.arange(sides)
        j = (i + 1) % sides
        Fs.append(np.column_stack([i, j, j + sides]) + base)
        Fs.append(np.column_stack([i, j + sides, i + sides]) + base)
        Cs.append(np.repeat(colours[k][None, :], 2 * sides, axis=0))
    if not Vs:
        return np.zeros((0, 3)), np.zeros((0, 3), dtype=np.int64), np.zeros((0, 4))
    return np.vstack(Vs), np.vstack(Fs), np.vstack(Cs)


def tube_start_mask(n_vertices, sides=8):
    """For the vertices ``V`` of ``tubes(..., sides)``: True on the ring at each segment's start
    (a), False on the ring at its end (b). Every tube emitted holds its start ring then its end ring."""
    ring = np.concatenate([np.ones(sides, dtype=bool), np.zeros(sides, dtype=bool)])
    return np.tile(ring, int(n_vertices) // (2 * sides))


def concat(*parts):
    """Concatenate several ``(V, F, C)`` triples into one."""
    Vs, Fs, Cs, base = [], [], [], 0
    for V, F, C in parts:
        Vs.append(V)
        Fs.append(np.asarray(F) + base)
        Cs.append(C)
        base += len(V)
    if not Vs:
        return np.zeros((0, 3)), np.zeros((0, 3), dtype=np.int64), np.zeros((0, 4))
    return np.vstack(Vs), np.vstack(Fs), np.vstack(Cs)


def coloured_object(name, V, F, C, coll, role, parent=None, edges=None):
    """Mesh object with the colour attribute and material; replaces an object of that name."""
    remove_objects(lambda o: o.name == name)
    obj = mesh_data.new_mesh_object(name, V, F if F is not None and len(F) else None, edges=edges, collection=coll)
    if len(V):
        mesh_data.set_point_colors(obj.data, COLOR_ATTRIBUTE, C)
    if F is not None and len(F) and len(V):
        assign_solid_colours(obj.data, F, C)
    else:
        obj.data.materials.append(colour_material())
    obj["symcorr_role"] = role
    if parent is not None:
        obj.parent = parent
        obj.matrix_parent_inverse.identity()
    obj.hide_select = role not in ("links",)
    return obj


def world_points(obj, points):
    """``obj.matrix_world`` applied to local points (#N×3)."""
    M = np.array(obj.matrix_world)
    P = np.asarray(points, dtype=float).reshape(-1, 3)
    return P @ M[:3, :3].T + M[:3, 3]


def object_size(obj):
    """World-space bounding-box diagonal of an object (for sizing drawn geometry)."""
    P = world_points(obj, [c[:] for c in obj.bound_box])
    return float(np.linalg.norm(P.max(axis=0) - P.min(axis=0))) or 1.0
