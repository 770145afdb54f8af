"""The editable skeleton object ``<mesh>.skeleton``.

A wire mesh (vertices + edges only) parented to its mesh with an identity
parent inverse, so its local coordinates are the mesh's local coordinates.
Per-vertex attributes: ``radius`` (float) and ``kind`` (int: 0 regular,
1 end, 2 junction); per-edge ``joint`` (bool: edges that join separate mesh
components). The mesh keeps the vertex → node map as the integer attribute
``symcorr_node``. A digest of positions and edges, stored on the skeleton
object, tells whether the artist edited it since the last extract/update.
"""
import hashlib

import numpy as np

from . import mesh_data

ROLE = "symcorr_role"
KIND_CODES = {"regular": 0, "end": 1, "junction": 2}
KIND_NAMES = {v: k for k, v in KIND_CODES.items()}
NODE_ATTRIBUTE = "symcorr_node"


def skeleton_object_of(mesh_obj):
    """The skeleton object of ``mesh_obj`` (a child with role 'skeleton'), or None."""
    for child in mesh_obj.children:
        if child.get(ROLE) == "skeleton" and child.type == 'MESH':
            return child
    return None


def _wire_arrays(skel_obj):
    me = skel_obj.data
    n = len(me.vertices)
    P = np.empty(n * 3, dtype=np.float64)
    me.vertices.foreach_get("co", P)
    E = np.empty(len(me.edges) * 2, dtype=np.int64)
    me.edges.foreach_get("vertices", E)
    return P.reshape(n, 3), E.reshape(-1, 2)


def digest(P, E):
    """Stable digest of node positions (float32) and edges."""
    h = hashlib.sha1()
    h.update(np.ascontiguousarray(P, dtype=np.float32).tobytes())
    h.update(np.ascontiguousarray(E, dtype=np.int64).tobytes())
    return h.hexdigest()


def write_skeleton_object(mesh_obj, skeleton):
    """Create or replace ``<mesh>.skeleton`` from a native Skeleton; store the vertex map on the mesh."""
    import bpy

    P = np.asarray(skeleton.positions, dtype=np.float64).reshape(-1, 3)
    E = np.asarray(skeleton.edges, dtype=np.int64).reshape(-1, 2)
    old = skeleton_object_of(mesh_obj)
    name = f"{mesh_obj.name}.skeleton"
    if old is not None:
        old_mesh = old.data
        bpy.data.objects.remove(old, do_unlink=True)
        if old_mesh.users == 0:
            bpy.data.meshes.remove(old_mesh)
    collection = mesh_obj.users_collection[0] if mesh_obj.users_collection else bpy.context.scene.collection
    obj = mesh_data.new_mesh_object(name, P, edges=E, collection=collection)
    me = obj.data
    mesh_data.set_point_attribute(me, "radius", np.asarray(skeleton.radius, dtype=np.float32))
    mesh_data.set_point_attribute(me, "kind", [KIND_CODES.get(k, 0) for k in skeleton.kinds], 'INT')
    joint = np.zeros(len(E), dtype=bool)
    joint[list(skeleton.joint_edges)] = True
    mesh_data.set_edge_attribute(me, "joint", joint, 'BOOLEAN')
    obj.parent = mesh_obj
    obj.matrix_parent_inverse.identity()
    obj.display_type = 'WIRE'
    obj.show_in_front = True
    obj[ROLE] = "skeleton"
    obj["symcorr_digest"] = digest(*_wire_arrays(obj))
    vertex_node = np.asarray(skeleton.vertex_node, dtype=np.int32)
    if len(vertex_node) == len(mesh_obj.data.vertices):
        mesh_data.set_point_attribute(mesh_obj.data, NODE_ATTRIBUTE, vertex_node, 'INT')
    return obj


def is_edited(skel_obj):
    """True when positions or edges changed since the object was written."""
    return skel_obj.get("symcorr_digest") != digest(*_wire_arrays(skel_obj))


def read_skeleton_object(mesh_obj, symcorr, V, F):
    """Native Skeleton from the (possibly edited) skeleton object of ``mesh_obj``.

    Returns ``(skeleton, edited)``. An unedited object is read back exactly (radii and the
    stored vertex map). An edited one is normalized (kinds recomputed), isolated vertices
    left by deleting edges are dropped, and mesh vertices are re-mapped to the nodes
    (radii recomputed). Raises ``InputError`` when there is no usable skeleton.
    """
    skel_obj = skeleton_object_of(mesh_obj)
    if skel_obj is None:
        raise mesh_data.InputError(f"'{mesh_obj.name}' has no skeleton: run Extract Skeleton first")
    P, E = _wire_arrays(skel_obj)
    if len(P) == 0:
        raise mesh_data.InputError(f"skeleton '{skel_obj.name}' has no vertices")
    if not np.isfinite(P).all():
        raise mesh_data.InputError(f"skeleton '{skel_obj.name}' has NaN or infinite vertex positions")
    joint_attr = mesh_data.get_attribute(skel_obj.data, "joint", 'EDGE')
    joint = np.zeros(len(E), dtype=bool) if joint_attr is None else joint_attr.astype(bool)
    edited = is_edited(skel_obj)
    radius = mesh_data.get_attribute(skel_obj.data, "radius")
    vertex_node = mesh_data.get_attribute(mesh_obj.data, NODE_ATTRIBUTE)
    if not edited and (radius is None or vertex_node is None or len(vertex_node) != len(V)
                       or (len(vertex_node) and (vertex_node.min() < 0 or vertex_node.max() >= len(P)))):
        edited = True  # the stored data does not fit any more: treat like an edit
    if edited and len(E) > 0:
        used = np.zeros(len(P), dtype=bool)
        used[E.ravel()] = True
        if not used.all():
            remap = -np.ones(len(P), dtype=np.int64)
            remap[used] = np.arange(int(used.sum()))
            P = P[used]
            E = remap[E]
    if len(E) == 0 and len(P) > 1:
        raise mesh_data.InputError(f"skeleton '{skel_obj.name}' has {len(P)} vertices but no edges")
    s = symcorr.Skeleton()
    s.positions = P
    s.edges = E.astype(np.int32).reshape(-1, 2)
    s.joint_edges = [int(e) for e in np.flatnonzero(joint)]
    if edited:
        s.radius = np.zeros(len(P))
        s.normalize()
        s.remap(V, F)
    else:
        s.radius = radius.astype(np.float64)
        s.vertex_node = vertex_node.astype(np.int64).tolist()
        s.normalize()
    s.validate(len(V))
    return s, edited


def update_skeleton_object(mesh_obj, symcorr, V, F):
    """Re-read an edited skeleton object, re-map the mesh and rewrite the object (kinds, radii, digest)."""
    s, edited = read_skeleton_object(mesh_obj, symcorr, V, F)
    write_skeleton_object(mesh_obj, s)
    return s, edited
