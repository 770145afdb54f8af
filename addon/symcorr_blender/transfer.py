"""Transfer per-vertex data from source to target through the match.

The matched feature nodes' surface vertices are landmarks; ``symcorr.dense_map`` turns them into
a dense surface map (docs/dense_map.md): every target vertex gets a point of the source surface,
a source triangle and barycentric weights. Through it we copy vertex groups (skin weights) and
float point attributes interpolated over that triangle, integer and boolean attributes from its
nearest corner, and UV maps per face corner (the corner's vertex's point, interpolated over the
source triangle's own UV corners). Meshes too small for the map's basis, or a map that cannot be
computed, fall back on the landmark map (``symcorr.landmark_maps``: the source vertex with the most
similar geodesic distances), said in the operator's message.
"""
import hashlib

import numpy as np

from . import mesh_data

_SKIP = {"position", "symcorr_node", "symcorr_color"}
_FIELDS = {'FLOAT': ("value", 1, np.float32), 'INT': ("value", 1, np.int32), 'BOOLEAN': ("value", 1, bool),
           'FLOAT_VECTOR': ("vector", 3, np.float32), 'FLOAT_COLOR': ("color", 4, np.float32),
           'BYTE_COLOR': ("color", 4, np.float32), 'FLOAT2': ("vector", 2, np.float32)}


def landmark_pairs(result):
    """(source surface vertex, target surface vertex) of every match."""
    S, T = result["source"]["feature_nodes"], result["target"]["feature_nodes"]
    return [(S[m["source"]]["surface_vertex"], T[m["target"]]["surface_vertex"]) for m in result["matches"]]


def _checked_inputs(source, target, result, what="a transfer"):
    """Landmark pairs and mesh arrays of a stored match; InputError when they no longer fit."""
    pairs = landmark_pairs(result)
    if len(pairs) < 3:
        raise mesh_data.InputError(f"the match has {len(pairs)} pairs: {what} needs at least 3")
    VS, FS = mesh_data.mesh_arrays(source)
    VT, FT = mesh_data.mesh_arrays(target)
    if result["source"].get("vertex_count", len(VS)) != len(VS) or \
            result["target"].get("vertex_count", len(VT)) != len(VT):
        raise mesh_data.InputError("the meshes changed since they were matched: run Match Selected again")
    return pairs, VS, FS, VT, FT


class PointMap:
    """Images of one mesh's vertices on another mesh: for each vertex, three corner vertices of the
    other mesh (``corners``, #n×3), their weights (``weights``, #n×3, sum 1), the nearest of them
    (``vertex``) and, when it came from the surface map, the triangle (``face``, index into the
    other mesh's loop triangles; -1 for a vertex-only map)."""

    def __init__(self, corners, weights, vertex, face):
        self.corners = np.asarray(corners, dtype=np.int64).reshape(-1, 3)
        self.weights = np.asarray(weights, dtype=np.float64).reshape(-1, 3)
        self.vertex = np.asarray(vertex, dtype=np.int64)
        self.face = np.asarray(face, dtype=np.int64)

    @classmethod
    def of_vertices(cls, vertex):
        v = np.asarray(vertex, dtype=np.int64)
        return cls(np.repeat(v[:, None], 3, axis=1), np.tile([1.0, 0.0, 0.0], (len(v), 1)), v, np.full(len(v), -1))

    @classmethod
    def of_surface(cls, side, F):
        face = np.asarray(side["face"], dtype=np.int64)
        vertex = np.asarray(side["vertex"], dtype=np.int64)
        bary = np.asarray(side["barycentric"], dtype=np.float64)
        corners = np.where(face[:, None] >= 0, F[np.maximum(face, 0)], vertex[:, None])
        bary = np.where(face[:, None] >= 0, bary, [1.0, 0.0, 0.0])
        return cls(corners, bary, vertex, face)

    def interpolate(self, values):
        """Per-vertex values of the other mesh (#m or #m×k) at this map's points."""
        values = np.asarray(values)
        if values.ndim == 1:
            return (values[self.corners] * self.weights).sum(axis=1)
        return (values[self.corners] * self.weights[:, :, None]).sum(axis=1)


def _basis_size(n):
    """Eigenfunctions for meshes of n vertices (the smaller of the two): 100, fewer on tiny meshes."""
    return int(min(100, max(2, n // 3)))


_DENSE_SHAPES = {}  # (mesh digest, basis size) -> symcorr.DenseShape, the few last used
_DENSE_SHAPES_KEPT = 4


def _dense_shape(sc, V, F, basis):
    """The mesh's dense-map data (proxy, basis: about half of a map's time), kept for the next
    transfer of an unchanged mesh."""
    key = (hashlib.sha1(np.ascontiguousarray(V).tobytes() + np.ascontiguousarray(F).tobytes()).hexdigest(), basis)
    shape = _DENSE_SHAPES.pop(key, None)
    if shape is None:
        shape = sc.dense_shape(V, F, basis_size=basis)
    _DENSE_SHAPES[key] = shape  # most recent last
    while len(_DENSE_SHAPES) > _DENSE_SHAPES_KEPT:
        _DENSE_SHAPES.pop(next(iter(_DENSE_SHAPES)))
    return shape


def surface_maps(sc, source, target, result, what="a transfer"):
    """``(target → source PointMap, source → target PointMap, how, VS, FS, VT, FT)``; ``how`` says
    which map was used ("surface map" or "landmark map (...why...)")."""
    pairs, VS, FS, VT, FT = _checked_inputs(source, target, result, what)
    try:
        basis = _basis_size(min(len(VS), len(VT)))
        d = sc.dense_map_prepared(_dense_shape(sc, VS, FS, basis), _dense_shape(sc, VT, FT, basis), pairs)
        return (PointMap.of_surface(d["to_source"], FS), PointMap.of_surface(d["to_target"], FT), "surface map",
                VS, FS, VT, FT)
    except (ValueError, sc.SolverError) as e:
        to_source, to_target = sc.landmark_maps(VS, FS, VT, FT, pairs)
        return (PointMap.of_vertices(to_source), PointMap.of_vertices(to_target), f"landmark map ({e})",
                VS, FS, VT, FT)


def vertex_map(sc, source, target, result):
    """Dense map target vertex → source vertex (numpy int array) and its residuals."""
    pairs, VS, FS, VT, FT = _checked_inputs(source, target, result)
    m, residual = sc.landmark_map(VS, FS, VT, FT, pairs)
    return np.asarray(m, dtype=np.int64), np.asarray(residual)


def vertex_maps(sc, source, target, result, what="a transfer"):
    """Both dense maps from one descriptor computation, plus the local mesh arrays:
    ``(target → source, source → target, VS, FS, VT, FT)``."""
    pairs, VS, FS, VT, FT = _checked_inputs(source, target, result, what)
    to_source, to_target = sc.landmark_maps(VS, FS, VT, FT, pairs)
    return np.asarray(to_source, dtype=np.int64), np.asarray(to_target, dtype=np.int64), VS, FS, VT, FT


def _as_point_map(vmap):
    return vmap if isinstance(vmap, PointMap) else PointMap.of_vertices(vmap)


def transfer_vertex_groups(source, target, vmap):
    """Copy every vertex group of ``source`` onto ``target`` (replacing groups of the same name),
    interpolated at the points of ``vmap`` (a ``PointMap``, or target → source vertex ids)."""
    pmap = _as_point_map(vmap)
    ns = len(source.data.vertices)
    weights = {g.index: np.zeros(ns, dtype=np.float32) for g in source.vertex_groups}
    for v in source.data.vertices:
        for ge in v.groups:
            if ge.group in weights:
                weights[ge.group][v.index] = ge.weight
    names = []
    for g in source.vertex_groups:
        w = pmap.interpolate(weights[g.index]).astype(np.float32)
        old = target.vertex_groups.get(g.name)
        if old is not None:
            target.vertex_groups.remove(old)
        tg = target.vertex_groups.new(name=g.name)
        nz = np.flatnonzero(w > 1e-6)
        # one add() call per distinct weight value (inside a uniform region most are equal)
        values, inverse = np.unique(w[nz], return_inverse=True)
        for k, value in enumerate(values):
            tg.add(nz[inverse == k].tolist(), float(value), 'REPLACE')
        names.append(g.name)
    return names


_INTERPOLATED = {'FLOAT', 'FLOAT_VECTOR', 'FLOAT_COLOR', 'BYTE_COLOR', 'FLOAT2'}


def transfer_attributes(source, target, vmap):
    """Copy generic point attributes of ``source`` onto ``target``: float kinds interpolated at the
    points of ``vmap``, integers and booleans from the nearest corner; returns their names."""
    pmap = _as_point_map(vmap)
    names = []
    for attr in source.data.attributes:
        if attr.domain != 'POINT' or attr.name in _SKIP or attr.name.startswith(".") or attr.data_type not in _FIELDS:
            continue
        field, width, dtype = _FIELDS[attr.data_type]
        values = np.empty(len(attr.data) * width, dtype=dtype)
        attr.data.foreach_get(field, values)
        values = values.reshape(-1, width)
        if attr.data_type in _INTERPOLATED:
            values = pmap.interpolate(values.astype(np.float64)).astype(dtype)
        else:
            values = values[pmap.vertex]
        old = target.data.attributes.get(attr.name)
        if old is not None:
            target.data.attributes.remove(old)
        new = target.data.attributes.new(attr.name, attr.data_type, 'POINT')
        new.data.foreach_set(field, values.ravel())
        names.append(attr.name)
    return names


def transfer_uv_maps(source, target, vmap):
    """Copy every UV map of ``source`` onto ``target`` (replacing maps of the same name): each
    target face corner takes the UV of its vertex's point on the source, interpolated over the UV
    corners of that point's source triangle (``vmap.face``: source loop triangles). A target vertex
    whose image is only a vertex takes the UV of one of that vertex's corners. Returns the names."""
    pmap = _as_point_map(vmap)
    src, dst = source.data, target.data
    if not src.uv_layers:
        return []
    src.calc_loop_triangles()
    n_tri = len(src.loop_triangles)
    tri_loops = np.empty(n_tri * 3, dtype=np.int64)
    src.loop_triangles.foreach_get("loops", tri_loops)
    tri_loops = tri_loops.reshape(-1, 3)
    loop_vertex = np.empty(len(src.loops), dtype=np.int64)
    src.loops.foreach_get("vertex_index", loop_vertex)
    any_loop = np.zeros(len(src.vertices), dtype=np.int64)  # one corner of each source vertex
    any_loop[loop_vertex[::-1]] = np.arange(len(loop_vertex))[::-1]
    target_loop_vertex = np.empty(len(dst.loops), dtype=np.int64)
    dst.loops.foreach_get("vertex_index", target_loop_vertex)
    names = []
    for layer in src.uv_layers:
        uv = np.empty(len(src.loops) * 2, dtype=np.float64)
        layer.data.foreach_get("uv", uv)
        uv = uv.reshape(-1, 2)
        face = pmap.face
        on_face = face >= 0
        per_vertex = uv[any_loop[pmap.vertex]]  # vertex-only images
        corners = tri_loops[np.maximum(face, 0)]
        interpolated = (uv[corners] * pmap.weights[:, :, None]).sum(axis=1)
        per_vertex[on_face] = interpolated[on_face]
        old = dst.uv_layers.get(layer.name)
        if old is not None:
            dst.uv_layers.remove(old)
        new = dst.uv_layers.new(name=layer.name)
        if new is None:
            raise mesh_data.InputError(f"'{target.name}' cannot take another UV map (Blender allows 8)")
        new.data.foreach_set("uv", per_vertex[target_loop_vertex].astype(np.float32).ravel())
        names.append(layer.name)
    return names
