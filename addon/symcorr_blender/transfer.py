"""Transfer per-vertex data from source to target through the match.

The matched feature nodes' surface vertices are landmarks; ``symcorr.landmark_map``
turns them into a dense map (each target vertex → the source vertex with the most
similar geodesic distances to the landmarks). Through it we copy vertex groups
(skin weights) and generic point attributes (float, int, vector, colour, bool).
"""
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


def transfer_vertex_groups(source, target, vmap):
    """Copy every vertex group of ``source`` onto ``target`` (replacing groups of the same name)."""
    ns = len(source.data.vertices)
    weights = {g.index: np.zeros(ns, dtype=np.float32) for g in source.vertex_groups}
    for v in source.data.vertices:
        for ge in v.groups:
            if ge.group in weights:
                weights[ge.group][v.index] = ge.weight
    names = []
    for g in source.vertex_groups:
        w = weights[g.index][vmap]
        old = target.vertex_groups.get(g.name)
        if old is not None:
            target.vertex_groups.remove(old)
        tg = target.vertex_groups.new(name=g.name)
        nz = np.flatnonzero(w > 0.0)
        # one add() call per distinct weight value (skin weights have few: 1.0, 0.5, …)
        values, inverse = np.unique(w[nz], return_inverse=True)
        for k, value in enumerate(values):
            tg.add(nz[inverse == k].tolist(), float(value), 'REPLACE')
        names.append(g.name)
    return names


def transfer_attributes(source, target, vmap):
    """Copy generic point attributes of ``source`` onto ``target``; returns their names."""
    names = []
    for attr in source.data.attributes:
        if attr.domain != 'POINT' or attr.name in _SKIP or attr.name.startswith(".") or attr.data_type not in _FIELDS:
            continue
        field, width, dtype = _FIELDS[attr.data_type]
        values = np.empty(len(attr.data) * width, dtype=dtype)
        attr.data.foreach_get(field, values)
        values = values.reshape(-1, width)[vmap]
        old = target.data.attributes.get(attr.name)
        if old is not None:
            target.data.attributes.remove(old)
        new = target.data.attributes.new(attr.name, attr.data_type, 'POINT')
        new.data.foreach_set(field, values.ravel())
        names.append(attr.name)
    return names
