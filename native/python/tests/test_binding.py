"""The Python binding: I/O, validation errors, skeleton extraction, geodesics."""
import json
import math

import numpy as np
import pytest


def box(n=1.0):
    V = np.array([[x, y, z] for x in (0, n) for y in (0, n) for z in (0, n)], float)
    F = np.array([[0, 1, 3], [0, 3, 2], [4, 6, 7], [4, 7, 5], [0, 4, 5], [0, 5, 1],
                  [2, 3, 7], [2, 7, 6], [0, 2, 6], [0, 6, 4], [1, 5, 7], [1, 7, 3]])
    return V, F


def test_exceptions_are_a_hierarchy(symcorr):
    assert issubclass(symcorr.InvalidInputError, symcorr.Error)
    assert issubclass(symcorr.InvalidInputError, ValueError)
    assert issubclass(symcorr.IOError, OSError)
    assert issubclass(symcorr.Error, RuntimeError)


def test_read_missing_file_raises_oserror(symcorr):
    with pytest.raises(OSError):
        symcorr.read_mesh("/nonexistent/mesh.off")


def test_round_trip_preserves_vertex_order(symcorr, tmp_path):
    V, F = box()
    perm = np.array([5, 2, 7, 0, 3, 6, 1, 4])
    V2 = np.empty_like(V)
    V2[perm] = V
    F2 = perm[F]
    p = str(tmp_path / "box.obj")
    symcorr.write_mesh(p, V2, F2)
    Vr, Fr = symcorr.read_mesh(p)
    assert np.allclose(Vr, V2)
    assert (Fr == F2).all()


@pytest.mark.parametrize("bad", ["nan", "index", "shape", "empty"])
def test_bad_arrays_raise_value_error(symcorr, bad):
    V, F = box()
    if bad == "nan":
        V[2, 1] = np.nan
    elif bad == "index":
        F[0, 0] = 99
    elif bad == "shape":
        V = V[:, :2]
    elif bad == "empty":
        F = np.zeros((0, 3), int)
    with pytest.raises(ValueError):
        symcorr.validate_mesh(V, F)
    with pytest.raises(ValueError):
        symcorr.extract_skeleton(V, F)


def test_validate_reports_open_mesh(symcorr):
    V, F = box()
    r = symcorr.validate_mesh(V, F[1:])
    assert r["n_boundary_edges"] == 3 and not r["is_closed"]


def test_heat_method_on_box_is_bounded_by_edge_paths(symcorr):
    V, F = box()
    solver = symcorr.HeatMethodSolver(V, F)
    d = solver.distance([0])
    assert d[0] == pytest.approx(0.0, abs=1e-9)
    # Opposite corner of a unit cube: geodesic sqrt(5) ~ 2.236 (unfolded), edge path <= 3.
    assert math.sqrt(3) - 1e-9 <= d[7] <= 3.0
    D = solver.distances([0, 7])
    assert D.shape == (8, 2)
    with pytest.raises(ValueError):
        solver.distance([100])


def test_skeleton_of_generated_shape_from_cli_demo(symcorr, cli, tmp_path):
    import subprocess

    out = tmp_path / "demo"
    r = subprocess.run([cli, "demo", "--out", str(out)], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    V, F = symcorr.read_mesh(str(out / "quadruped.obj"))
    sk, info = symcorr.extract_skeleton(V, F)
    assert sk.kinds.count("end") == 6
    assert len(sk.vertex_node) == len(V)
    assert set(info["timings_ms"]) >= {"validate", "contract"}
    assert set(info["cleanup"]) == {"merged_nodes", "removed_spurs", "removed_nodes", "merged_junctions"}
    assert all(v >= 0 for v in info["cleanup"].values())
    assert info["cleanup"]["removed_nodes"] >= info["cleanup"]["removed_spurs"]
    # Same skeleton as the CLI wrote (determinism across processes).
    with open(out / "quadruped.skeleton.json") as f:
        cli_sk = json.load(f)
    assert len(cli_sk["nodes"]) == sk.n_nodes
    assert cli_sk["vertex_node"] == list(sk.vertex_node)
    # JSON round trip through the binding.
    sk2 = symcorr.Skeleton.from_json(sk.to_json())
    assert sk2.n_nodes == sk.n_nodes and (sk2.edges == sk.edges).all()
    # All-pairs skeleton distances are symmetric and zero on the diagonal.
    D = symcorr.skeleton_distances(sk)
    assert np.allclose(D, D.T) and np.allclose(np.diag(D), 0)
    # A shortest path runs along edges and is as long as the distance between its ends.
    ends = [i for i, k in enumerate(sk.kinds) if k == "end"]
    path = list(symcorr.skeleton_shortest_path(sk, ends[0], ends[1]))
    assert path[0] == ends[0] and path[-1] == ends[1]
    edges = {tuple(sorted(e)) for e in np.asarray(sk.edges).tolist()}
    assert all(tuple(sorted(e)) in edges for e in zip(path, path[1:]))
    P = np.asarray(sk.positions)
    assert np.isclose(np.linalg.norm(np.diff(P[path], axis=0), axis=1).sum(), D[ends[0], ends[1]])
    assert list(symcorr.skeleton_shortest_path(sk, ends[0], ends[0])) == [ends[0]]


def test_progress_callback_is_called(symcorr, tmp_path, cli):
    import subprocess

    out = tmp_path / "demo"
    subprocess.run([cli, "demo", "--out", str(out)], check=True, capture_output=True)
    V, F = symcorr.read_mesh(str(out / "humanoid.obj"))
    seen = []
    sk, _ = symcorr.extract_skeleton(V, F, progress=lambda stage, f: seen.append((stage, f)))
    assert seen and seen[-1][1] == 1.0
    assert sk.kinds.count("end") == 5


def test_edited_skeleton_remaps_vertices(symcorr):
    V, F = box(2.0)
    sk = symcorr.Skeleton.from_json(json.dumps({
        "nodes": [{"id": 0, "position": [1, 1, 0.2]}, {"id": 1, "position": [1, 1, 1.8]}],
        "edges": [[0, 1]]}))
    sk.remap(V, F)
    vn = np.array(sk.vertex_node)
    assert (vn[V[:, 2] == 0] == 0).all() and (vn[V[:, 2] == 2] == 1).all()
    assert np.all(np.array(sk.radius) > 0)


CGAL_DATA = "/usr/share/doc/libcgal-dev/data.tar.gz"  # Debian's libcgal-demo sample meshes


@pytest.mark.skipif(not __import__("os").path.exists(CGAL_DATA), reason="libcgal-demo is not installed")
def test_heat_method_recovers_where_the_heat_vanishes(symcorr, tmp_path):
    # From the thin tail tip of CGAL's cow the heat at t = h^2 falls below rounding far away;
    # before the retry with a larger time step 2785 of 2904 vertices came out at distance 0.
    import tarfile

    with tarfile.open(CGAL_DATA) as tar:
        member = tar.getmember("data/meshes/cow.off")
        (tmp_path / "cow.off").write_bytes(tar.extractfile(member).read())
    V, F = symcorr.read_mesh(str(tmp_path / "cow.off"))
    tip = int(np.argmin(V[:, 0]))
    H = symcorr.HeatMethodSolver(V, F)
    d = np.asarray(H.distance([tip])).ravel()
    euclid = np.linalg.norm(V - V[tip], axis=1)
    assert (d == 0).sum() == 1
    assert np.all(d >= euclid - 0.02)  # a geodesic is never much shorter than the straight line
    assert H.n_retried_columns >= 1
    # The batched path retries the same column and leaves the healthy ones alone.
    D = np.asarray(H.distances([tip, 0]))
    assert np.allclose(D[:, 0], d) and (D[:, 1] == 0).sum() == 1
    # A healthy mesh is never retried.
    B = symcorr.HeatMethodSolver(*symcorr.make_shape("quadruped", 0.03))
    B.distances(list(range(0, 3000, 300)))
    assert B.n_retried_columns == 0


def _cgal_mesh(symcorr, tmp_path, name):
    import tarfile

    with tarfile.open(CGAL_DATA) as tar:
        (tmp_path / name).write_bytes(tar.extractfile(tar.getmember("data/meshes/" + name)).read())
    return symcorr.read_mesh(str(tmp_path / name))


def _rotation(a, b, c):
    ca, sa, cb, sb, cc, sc = np.cos(a), np.sin(a), np.cos(b), np.sin(b), np.cos(c), np.sin(c)
    Rz = np.array([[ca, -sa, 0], [sa, ca, 0], [0, 0, 1]])
    Ry = np.array([[cb, 0, sb], [0, 1, 0], [-sb, 0, cb]])
    Rx = np.array([[1, 0, 0], [0, cc, -sc], [0, sc, cc]])
    return Rz @ Ry @ Rx


@pytest.mark.skipif(not __import__("os").path.exists(CGAL_DATA), reason="libcgal-demo is not installed")
def test_rigid_motions_and_scale_do_not_change_the_match(symcorr, tmp_path):
    # CGAL's cow, rotated, moved and scaled, against the camel: the same skeleton and the same
    # matches (as surface vertices). Before the skeleton ran in the surface's own frame a rotated
    # cow got 200 skeleton nodes instead of 226 and another set of matches.
    V, F = _cgal_mesh(symcorr, tmp_path, "cow.off")
    VC, FC = _cgal_mesh(symcorr, tmp_path, "camel.off")
    camel = symcorr.prepare((VC, FC), name="camel")

    def run(Vx):
        P = symcorr.prepare((Vx, F), name="cow")
        r = symcorr.match(P, camel)
        sv = {f["id"]: f["surface_vertex"] for f in r["source"]["feature_nodes"]}
        tv = {f["id"]: f["surface_vertex"] for f in r["target"]["feature_nodes"]}
        return P.skeleton.n_nodes, sorted((sv[m["source"]], tv[m["target"]]) for m in r["matches"])

    ref_nodes, ref = run(V)
    assert len(ref) >= 5
    for k, (angles, scale) in enumerate((((0.4, -1.2, 2.1), 1.0), ((2.9, 0.3, -0.8), 40.0), ((-1.7, 1.1, 0.2), 1e-3))):
        Vx = scale * (V @ _rotation(*angles).T) + scale * np.array([0.7, -3.0, 1.5])
        nodes, pairs = run(Vx)
        assert nodes == ref_nodes, "copy %d" % k
        assert pairs == ref, "copy %d" % k
