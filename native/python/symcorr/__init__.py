"""symcorr: symmetry-aware partial shape correspondence (Python API).

The compiled core lives in ``symcorr._native``; this package re-exports it and
adds small conveniences. Every function raises a subclass of ``symcorr.Error``
on bad input (``InvalidInputError`` is also a ``ValueError``, ``IOError`` an
``OSError``) and never crashes the interpreter.
"""
import json as _json
import os

import numpy as _np

from . import _native
from ._native import (  # noqa: F401
    Error,
    PreparedShape,
    HeatMethodSolver,
    InvalidInputError,
    IOError,
    Skeleton,
    SolverError,
    TopologyError,
    extract_skeleton,
    default_tolerances,
    icd,
    landmark_map,
    landmark_maps,
    laplace_basis,
    dense_map,
    dense_map_prepared,
    dense_shape,
    DenseShape,
    matched_regions,
    make_shape,
    oriented_canonical_form,
    parse_mesh,
    read_mesh,
    read_skeleton,
    skeleton_distances,
    skeleton_shortest_path,
    validate_mesh,
    write_mesh,
    write_skeleton,
    write_skeleton_obj,
)

__version__ = "0.2.0"


def skeleton_of_file(path, **options):
    """Read a mesh file and extract its skeleton: returns (vertices, faces, Skeleton, info)."""
    vertices, faces = read_mesh(path)
    skeleton, info = extract_skeleton(vertices, faces, **options)
    return vertices, faces, skeleton, info


def prepare(mesh, mode="thesis", skeleton=None, symmetry=True, diagnosis=True, name="", progress=None, options=None,
            cache=None):
    """Per-shape preprocessing (skeleton, symmetry, structure, MDS, IC table), reusable across matches.

    ``mesh`` is a ``(vertices, faces)`` pair of arrays or a file path. Prepare with the
    same ``mode`` you match with: electors mode skips symmetry and diagnosis.
    ``progress(stage, fraction)`` is called as the stages advance (skeleton stages, then "prepare").
    ``options`` overrides numeric preparation options by name: canonical_samples,
    min_scoping_core_share, unity_length_tolerance, trunk_by_paired, ic_sigma_ratio, ...
    (see PrepareOptions in pipeline/prepare_shape.h; an unknown name is refused).
    ``cache`` is a prepared-shape cache directory (``symcorr prepare --cache``): a valid entry for
    this mesh, skeleton and options is read instead of preparing (about 1 % of the time); otherwise
    the shape is prepared and stored. An unusable entry (other format, corrupted) is replaced, with
    a ``RuntimeWarning`` saying why. ``shape.timings_ms["cache_read"]`` is set when it was read.
    """
    if cache is not None:
        if isinstance(mesh, (str, os.PathLike)):  # a file seen before is not even read (its entry is)
            shape, _hit, note = _native._prepare_file_cached(os.fspath(mesh), os.fspath(cache), mode, skeleton,
                                                             symmetry, diagnosis, name or os.fspath(mesh), progress,
                                                             dict(options or {}))
        else:
            vertices, faces = mesh
            shape, _hit, note = _native._prepare_cached(vertices, faces, os.fspath(cache), mode, skeleton, symmetry,
                                                        diagnosis, name, progress, dict(options or {}))
        if note:
            import warnings

            warnings.warn(note, RuntimeWarning, stacklevel=2)
        return shape
    if isinstance(mesh, (str, os.PathLike)):
        name = name or os.fspath(mesh)
        mesh = read_mesh(mesh)
    vertices, faces = mesh
    return _native._prepare(vertices, faces, mode, skeleton, symmetry, diagnosis, name, progress, dict(options or {}))


def match(source, target, mode="thesis", partial=True, orientation=True, max_tree_nodes=300000, disable=(),
          tolerances=None, cache=None):
    """Match two shapes; each is a PreparedShape, a (vertices, faces) pair or a file path.

    Returns the result as a dict with the fields of the ``symcorr.match/1`` JSON format;
    ``matches`` also comes as numpy arrays under ``match_pairs`` (#M×2 feature ids) and
    ``match_scores``. ``tolerances`` overrides numeric options by name: centricity,
    trunk_distance, path_length, path_radius, part_consistency, rotation_distortion, orientation_confidence,
    part_share, null_slack, max_candidates, min_length_ratio, min_vote_share, sa_iterations, profile_scale,
    icd_power, spatial_flat_volume, … (the full list: ``apply_tolerances`` in native/python/bind_match.cpp;
    see SearchOptions in correspondence_search.h and VotingOptions in weighted_voting.h; unknown names raise).
    ``cache``: prepared-shape cache directory for shapes given as paths or arrays (see ``prepare``).
    """
    if not isinstance(source, PreparedShape):
        source = prepare(source, mode=mode, cache=cache)
    if not isinstance(target, PreparedShape):
        target = prepare(target, mode=mode, cache=cache)
    text = _native._match_prepared(source, target, mode, partial, orientation, max_tree_nodes, list(disable),
                                   dict(tolerances or {}))
    result = _json.loads(text)
    m = result["matches"]
    result["match_pairs"] = _np.array([[x["source"], x["target"]] for x in m], dtype=int).reshape(-1, 2)
    result["match_scores"] = _np.array([x["score"] for x in m], dtype=float)
    return result


def candidates(source, target, mode="thesis", orientation=True, disable=(), tolerances=None):
    """The combinatorial search's candidate correspondences between two PreparedShapes (the tree's
    leaves that vote): a list of (pairs, icd), pairs as (source, target) feature ids, lowest
    normalized ICD first. For analysing the voting and SA stages."""
    return _native._candidates(source, target, mode, orientation, list(disable), dict(tolerances or {}))


def explain(source, target, pairs, mode="thesis", orientation=True, disable=(), tolerances=None):
    """Walk the search tree along a given correspondence (two PreparedShapes, (source, target)
    feature pairs): a list of dicts {source, target, level, failed} in search order, ``failed``
    naming the first pruning test that rejects the pair given the pairs before it ("" = passes).
    Says why a known correspondence is not found (the CLI's ``--check-pairs``)."""
    out = _native._explain(source, target, [(int(a), int(b)) for a, b in pairs], mode, orientation, list(disable),
                           dict(tolerances or {}))
    return [{"source": a, "target": b, "level": lv, "failed": f} for a, b, lv, f in out]
