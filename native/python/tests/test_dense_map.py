"""The dense surface map (symcorr.dense_map, symcorr match --dense)."""
import json
import subprocess

import numpy as np
import pytest


def points(V, F, face, bary):
    return (V[F[face]] * bary[:, :, None]).sum(axis=1)


def test_dense_map_across_resolutions_is_precise_and_well_formed(symcorr):
    # One body contoured at two resolutions: each coarse vertex's truth is its own position.
    VA, FA = symcorr.make_shape("quadruped", 0.035)
    VB, FB = symcorr.make_shape("quadruped", 0.028)
    picked = [0]
    d = np.linalg.norm(VA - VA[0], axis=1)
    while len(picked) < 7:
        picked.append(int(np.argmax(d)))
        d = np.minimum(d, np.linalg.norm(VA - VA[picked[-1]], axis=1))
    pairs = [(a, int(np.argmin(np.linalg.norm(VB - VA[a], axis=1)))) for a in picked]
    r = symcorr.dense_map(VA, FA, VB, FB, pairs, basis_size=60, samples=800)
    fwd, back = r["to_target"], r["to_source"]
    assert fwd["face"].shape == (len(VA),) and fwd["barycentric"].shape == (len(VA), 3)
    assert back["face"].shape == (len(VB),) and back["vertex"].shape == (len(VB),)
    assert np.all(fwd["face"] >= 0) and np.all(fwd["face"] < len(FB))
    assert np.allclose(fwd["barycentric"].sum(axis=1), 1.0) and fwd["barycentric"].min() >= 0.0
    err = np.linalg.norm(points(VB, FB, fwd["face"], fwd["barycentric"]) - VA, axis=1)
    _, lm = symcorr.landmark_maps(VA, FA, VB, FB, pairs)
    lm_err = np.linalg.norm(VB[lm] - VA, axis=1)
    extent = np.linalg.norm(VA.max(axis=0) - VA.min(axis=0))
    assert np.mean(err) < 0.01 * extent
    assert np.mean(err) < 0.7 * np.mean(lm_err)
    assert set(r["timings_ms"]) >= {"shapes", "landmark_map", "zoomout", "projection"}


def test_dense_map_errors(symcorr):
    V, F = symcorr.make_shape("quadruped", 0.035)
    with pytest.raises(ValueError, match="at least"):
        symcorr.dense_map(V, F, V, F, [(0, 0), (1, 1)])
    with pytest.raises(ValueError, match="basis_size"):
        symcorr.dense_map(V, F, V, F, [(0, 0), (10, 10), (20, 20)], basis_size=1)
    with pytest.raises(ValueError, match="out of range"):
        symcorr.dense_map(V, F, V, F, [(0, 0), (10, 10), (len(V), 20)])


def test_laplace_basis_is_mass_orthonormal(symcorr):
    V, F = symcorr.make_shape("humanoid", 0.035)
    evals, evecs, mass = symcorr.laplace_basis(V, F, 12)
    assert evals.shape == (12,) and evecs.shape == (len(V), 12)
    assert abs(evals[0]) < 1e-6 and np.all(np.diff(evals) >= -1e-9)
    assert np.allclose(evecs.T @ (mass[:, None] * evecs), np.eye(12), atol=1e-8)


def test_cli_match_dense_writes_a_vertex_map(symcorr, cli, tmp_path):
    V, F = symcorr.make_shape("humanoid", 0.035)
    a = tmp_path / "a.off"
    symcorr.write_mesh(str(a), V, F)
    out = tmp_path / "r.json"
    r = subprocess.run([cli, "match", str(a), str(a), "-o", str(out), "--dense"], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    d = json.loads(out.read_text())
    assert len(d["matches"]) >= 3
    vm = d["vertex_map"]
    assert len(vm) == d["source"]["vertex_count"] == len(V)
    rows = np.array(vm, dtype=float)
    assert np.all(rows[:, 0] >= 0) and np.all(rows[:, 0] < len(F))
    assert np.allclose(rows[:, 1:].sum(axis=1), 1.0)
    # Matched to itself: every vertex lands on itself, to a small fraction of the body's size.
    err = np.linalg.norm(points(V, F, rows[:, 0].astype(int), rows[:, 1:]) - V, axis=1)
    assert np.mean(err) < 0.01 * np.linalg.norm(V.max(axis=0) - V.min(axis=0))
    assert "projection" in d["dense_timings_ms"]


def test_matched_regions_leave_a_prop_unmapped(symcorr):
    VH, FH = symcorr.make_shape("humanoid", 0.035)
    VS, FS = symcorr.make_shape("stick", 0.035)
    VS = np.column_stack([1.0 + VS[:, 1], -0.3 + VS[:, 2], 0.6 + VS[:, 0]])  # beside the body
    VC = np.vstack([VH, VS])
    FC = np.vstack([FH, FS + len(VH)]).astype(np.int32)
    P, Q = symcorr.prepare((VC, FC)), symcorr.prepare((VH, FH))
    r = symcorr.match(P, Q)
    pairs = [(int(a), int(b)) for a, b in r["match_pairs"]]
    assert len(pairs) >= 3
    rs, rt = symcorr.matched_regions(P, Q, pairs)
    rs = np.asarray(rs)
    assert rs[:len(VH)].all() and not rs[len(VH):].any() and np.asarray(rt).all()
    sv = {f["id"]: f["surface_vertex"] for f in r["source"]["feature_nodes"]}
    tv = {f["id"]: f["surface_vertex"] for f in r["target"]["feature_nodes"]}
    d = symcorr.dense_map(VC, FC, VH, FH, [(sv[a], tv[b]) for a, b in pairs], basis_size=60, samples=800,
                          source_region=rs, target_region=rt)
    face = d["to_target"]["face"]
    assert np.all(face[len(VH):] == -1) and np.mean(face[:len(VH)] >= 0) > 0.98
    with pytest.raises(ValueError, match="out of range"):
        symcorr.matched_regions(P, Q, [(0, 999)])


def test_prepared_dense_shapes_give_the_same_map(symcorr):
    VA, FA = symcorr.make_shape("quadruped", 0.035)
    VB, FB = symcorr.make_shape("quadruped", 0.03)
    pairs = [(a, int(np.argmin(np.linalg.norm(VB - VA[a], axis=1)))) for a in (0, 400, 800, 1200, 1600, 2000)]
    direct = symcorr.dense_map(VA, FA, VB, FB, pairs, basis_size=50, samples=700)
    A, B = symcorr.dense_shape(VA, FA, basis_size=50), symcorr.dense_shape(VB, FB, basis_size=50)
    assert isinstance(A, symcorr.DenseShape) and A.n_vertices == len(VA) and A.basis_size == 50
    assert not A.decimated and A.prepare_ms > 0
    again = symcorr.dense_map_prepared(A, B, pairs, samples=700)
    assert np.array_equal(direct["to_target"]["face"], again["to_target"]["face"])
    assert np.array_equal(direct["to_source"]["barycentric"], again["to_source"]["barycentric"])
    assert "shapes" in direct["timings_ms"] and "shapes" not in again["timings_ms"]
