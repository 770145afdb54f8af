"""Blender mesh objects <-> the numpy arrays the native core reads.

The engine always works in the mesh's *local* coordinates (object data), so
object transforms never change a result; world positions are computed only
when links are drawn. Vertex ``i`` of the arrays is vertex ``i`` of the
Blender mesh, so ``surface_vertex`` ids index ``mesh.vertices`` directly.
"""
import numpy as np


class InputError(ValueError):
    """Unusable selection or mesh; the message is shown to the artist as is."""


def mesh_arrays(obj):
    """Return ``(V, F)``: #V×3 float64 local positions and #F×3 int32 triangles of a mesh object.

    Polygons are triangulated with Blender's own loop triangles (the same split the
    viewport shows). Raises ``InputError`` for non-mesh objects, meshes without
    faces and non-finite coordinates.
    """
    if obj is None:
        raise InputError("no object given")
    if obj.type != 'MESH':
        raise InputError(f"'{obj.name}' is a {obj.type.lower()} object, not a mesh")
    me = obj.data
    n = len(me.vertices)
    if n == 0:
        raise InputError(f"mesh '{obj.name}' is empty (no vertices)")
    if len(me.polygons) == 0:
        raise InputError(f"mesh '{obj.name}' has no faces (only {n} vertices, {len(me.edges)} edges)")
    V = np.empty(n * 3, dtype=np.float64)
    me.vertices.foreach_get("co", V)
    V = V.reshape(n, 3)
    bad = ~np.isfinite(V).all(axis=1)
    if bad.any():
        i = int(np.flatnonzero(bad)[0])
        raise InputError(f"mesh '{obj.name}' has {int(bad.sum())} vertices with NaN or infinite coordinates "
                         f"(first: vertex {i})")
    me.calc_loop_triangles()
    F = np.empty(len(me.loop_triangles) * 3, dtype=np.int32)
    me.loop_triangles.foreach_get("vertices", F)
    return V, F.reshape(-1, 3)


def new_mesh_object(name, V, F=None, edges=None, collection=None):
    """Create a mesh object from arrays (vertex order kept) and link it to ``collection``."""
    import bpy

    me = bpy.data.meshes.new(name)
    V = np.asarray(V, dtype=np.float64).reshape(-1, 3)
    faces = [] if F is None else np.asarray(F, dtype=np.int64).reshape(-1, 3).tolist()
    E = [] if edges is None else np.asarray(edges, dtype=np.int64).reshape(-1, 2).tolist()
    me.from_pydata(V.tolist(), E, faces)
    me.validate(verbose=False)
    me.update()
    obj = bpy.data.objects.new(name, me)
    (collection or bpy.context.scene.collection).objects.link(obj)
    return obj


_ATTRIBUTE_DTYPES = {'FLOAT': np.float32, 'INT': np.int32, 'BOOLEAN': bool}


def set_attribute(me, name, values, kind='FLOAT', domain='POINT'):
    """Create or replace an attribute (``FLOAT``, ``INT`` or ``BOOLEAN``) on ``POINT`` or ``EDGE``."""
    old = me.attributes.get(name)
    if old is not None:
        me.attributes.remove(old)
    attr = me.attributes.new(name, kind, domain)
    attr.data.foreach_set("value", np.asarray(values, dtype=_ATTRIBUTE_DTYPES[kind]).ravel())
    return attr


def set_point_attribute(me, name, values, kind='FLOAT'):
    """Per-vertex attribute (see ``set_attribute``)."""
    return set_attribute(me, name, values, kind, 'POINT')


def set_edge_attribute(me, name, values, kind='FLOAT'):
    """Per-edge attribute (see ``set_attribute``)."""
    return set_attribute(me, name, values, kind, 'EDGE')


def get_attribute(me, name, domain='POINT'):
    """Values of an attribute as a numpy array, or None when it is missing or on another domain."""
    attr = me.attributes.get(name)
    if attr is None or attr.domain != domain:
        return None
    count = len(attr.data)
    if attr.data_type not in _ATTRIBUTE_DTYPES:
        return None
    out = np.empty(count, dtype=_ATTRIBUTE_DTYPES[attr.data_type])
    attr.data.foreach_get("value", out)
    return out


def set_point_colors(me, name, rgba):
    """Per-vertex colour attribute (FLOAT_COLOR), made the active one (Workbench 'Attribute' colouring)."""
    old = me.color_attributes.get(name)
    if old is not None:
        me.color_attributes.remove(old)
    attr = me.color_attributes.new(name, 'FLOAT_COLOR', 'POINT')
    attr.data.foreach_set("color", np.asarray(rgba, dtype=np.float32).ravel())
    try:
        me.color_attributes.active_color = attr
    except AttributeError:  # Blender < 3.4
        pass
    return attr
