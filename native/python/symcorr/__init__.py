"""symcorr: symmetry-aware partial shape correspondence (Python API).

The compiled core lives in ``symcorr._native``; this package re-exports it and
adds small conveniences. Every function raises a subclass of ``symcorr.Error``
on bad input (``InvalidInputError`` is also a ``ValueError``, ``IOError`` an
``OSError``) and never crashes the interpreter.
"""
from ._native import (  # noqa: F401
    Error,
    HeatMethodSolver,
    InvalidInputError,
    IOError,
    Skeleton,
    SolverError,
    TopologyError,
    extract_skeleton,
    read_mesh,
    read_skeleton,
    skeleton_distances,
    validate_mesh,
    write_mesh,
    write_skeleton,
    write_skeleton_obj,
)

__version__ = "0.1.0"


def skeleton_of_file(path, **options):
    """Read a mesh file and extract its skeleton: returns (vertices, faces, Skeleton, info)."""
    vertices, faces = read_mesh(path)
    skeleton, info = extract_skeleton(vertices, faces, **options)
    return vertices, faces, skeleton, info
