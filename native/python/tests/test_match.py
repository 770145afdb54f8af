"""Matching through the Python API and the CLI."""
import json
import subprocess

import numpy as np
import pytest


@pytest.fixture(scope="module")
def demo(cli, tmp_path_factory):
    out = tmp_path_factory.mktemp("demo")
    subprocess.run([cli, "demo", "--out", str(out)], check=True, capture_output=True)
    return out


def test_prepare_once_match_many(symcorr, demo):
    A = symcorr.prepare(str(demo / "humanoid.obj"))
    assert A.n_features == len(A.surface_vertices) >= 7
    assert len(A.symmetry_pairs) == 2 and len(A.core_nodes) == 2
    r = symcorr.match(A, A)
    pairs = r["match_pairs"]
    assert len(pairs) == A.n_features
    assert (pairs[:, 0] == pairs[:, 1]).all()  # identity
    assert r["format"] == "symcorr.match/1"
    assert np.all((r["match_scores"] > 0) & (r["match_scores"] <= 1))


def test_side_relations_and_limb_bends_are_exposed(symcorr, demo):
    A = symcorr.prepare(str(demo / "humanoid.obj"))
    R = np.asarray(A.side_relation)
    F = A.n_features
    assert R.shape == (F, F)
    assert (R == R.T).all() and (np.diag(R) == 0).all()
    assert set(np.unique(R)) <= {-1, 0, 1}
    for f, g in A.symmetry_pairs:  # partners are on opposite sides
        assert R[f, g] == -1
    assert len(A.limb_bend) == F
    paired = {f for pair in A.symmetry_pairs for f in pair}
    assert all(A.limb_bend[f] == 0 for f in range(F) if f not in paired)


def test_default_tolerances_are_the_defaults(symcorr, demo):
    A = symcorr.prepare(str(demo / "humanoid.obj"))
    B = symcorr.prepare(str(demo / "quadruped.obj"))
    d = symcorr.default_tolerances()
    assert {"centricity", "trunk_distance", "path_length", "path_radius", "rotation_distortion"} <= set(d)
    plain, explicit = symcorr.match(A, B), symcorr.match(A, B, tolerances=d)
    assert plain["matches"] == explicit["matches"]
    # ... and each of them is an option match() accepts and uses.
    assert plain["matches"]
    moved = symcorr.match(A, B, tolerances={"centricity": 0.0})
    assert moved["matches"] != plain["matches"]


def test_modes_and_bad_options(symcorr, demo):
    V, F = symcorr.read_mesh(str(demo / "quadruped.obj"))
    E = symcorr.prepare((V, F), mode="electors")
    r = symcorr.match(E, E, mode="electors")
    assert r["mode"] == "electors" and len(r["matches"]) > 0
    with pytest.raises(ValueError):
        symcorr.match(E, E, mode="nonsense")
    with pytest.raises(ValueError):
        symcorr.match(E, E, disable=["no_such_test"])


def test_cli_match_writes_documented_json(cli, demo, tmp_path):
    out = tmp_path / "m.json"
    r = subprocess.run([cli, "match", str(demo / "humanoid.obj"), str(demo / "humanoid.obj"), "-o", str(out),
                        "--explain"], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert "pruned:" in r.stdout and "timings:" in r.stdout
    j = json.loads(out.read_text())
    assert {"source", "target", "matches", "timings_ms"} <= set(j)
    assert all(m["source"] == m["target"] for m in j["matches"])
    st = j["stats"]  # the fields docs/match_format.md documents
    assert {"tree_nodes_visited", "pruned", "leaves", "budget_hit", "candidates", "electors", "sa_iterations",
            "sa_accepted", "sa_initial_paths", "icd"} <= set(st)
    assert 1 <= st["sa_initial_paths"] <= st["electors"] <= st["candidates"] <= st["leaves"]
    assert "initial paths" in r.stdout
    bad = subprocess.run([cli, "match", str(demo / "humanoid.obj")], capture_output=True, text=True)
    assert bad.returncode == 1
    missing = subprocess.run([cli, "match", "nope.off", "nope2.off"], capture_output=True, text=True)
    assert missing.returncode == 2


def test_explain_walks_a_given_correspondence(symcorr, demo):
    A = symcorr.prepare(str(demo / "humanoid.obj"))
    identity = [(f, f) for f in range(A.n_features)]
    verdicts = symcorr.explain(A, A, identity)
    assert sorted(v["source"] for v in verdicts) == list(range(A.n_features))
    assert all(v["failed"] == "" for v in verdicts)  # the identity passes every test
    assert sorted(v["level"] for v in verdicts) == list(range(A.n_features))
    # A cyclic shift of the features is rejected somewhere; with every test disabled nothing fails.
    n = A.n_features
    swapped = [(f, (f + 1) % n) for f in range(n)]
    assert any(v["failed"] for v in symcorr.explain(A, A, swapped))
    tests = ["kind", "centricity", "trunk_distance", "path_length", "path_radius", "topology", "symmetry",
             "spatial", "orientation", "bound", "icd_bound"]
    assert not any(v["failed"] for v in symcorr.explain(A, A, swapped, disable=tests))
    with pytest.raises(symcorr.Error):
        symcorr.explain(A, A, identity, tolerances={"no_such_option": 1.0})


def test_prepare_options_are_applied_and_checked(symcorr, demo):
    V, F = symcorr.read_mesh(str(demo / "humanoid.obj"))
    A = symcorr.prepare((V, F))
    B = symcorr.prepare((V, F), options={"canonical_samples": 36, "min_scoping_core_share": 0.0})
    assert B.n_features == A.n_features
    assert symcorr.match(B, B)["match_pairs"].shape[0] == B.n_features
    with pytest.raises(symcorr.Error):
        symcorr.prepare((V, F), options={"canonical_samples": -1.0})
    with pytest.raises(symcorr.Error):
        symcorr.prepare((V, F), options={"no_such_option": 1.0})


def test_candidates_are_sorted_and_contain_the_identity(symcorr, demo):
    A = symcorr.prepare(str(demo / "humanoid.obj"))
    cands = symcorr.candidates(A, A)
    assert cands, "the search found no candidate"
    icds = [icd for _, icd in cands]
    assert icds == sorted(icds) and all(x >= 0 for x in icds)
    for pairs, _ in cands:
        assert len({a for a, _ in pairs}) == len(pairs) == len({b for _, b in pairs})  # 1-1
        assert all(0 <= a < A.n_features and 0 <= b < A.n_features for a, b in pairs)
    longest = max(len(p) for p, _ in cands)
    assert any(len(p) == longest and all(a == b for a, b in p) for p, _ in cands)
    assert len(A.orientation_nodes) >= 3
    a, b, c = A.orientation_nodes[:3]
    assert A.handedness(a, b, c) == -A.handedness(b, a, c)
    with pytest.raises(symcorr.Error):
        A.handedness(0, 0, A.n_features)
    assert A.canonical_form_decided
    # Limb-root chirality: confident triples on the quadruped (the humanoid's limb roots lie in
    # one plane, so none of its triples is confident), antisymmetric like the handedness.
    Q = symcorr.prepare(str(demo / "quadruped.obj"))
    ends = [f for f in Q.orientation_nodes if Q.skeleton.kinds[Q.feature_nodes[f]] == "end"]
    triples = [(x, y, z) for i, x in enumerate(ends) for j, y in enumerate(ends[i + 1:], i + 1) for z in ends[j + 1:]]
    confident = [t for t in triples if abs(Q.root_handedness(*t)) >= 1.0]
    assert confident
    x, y, z = confident[0]
    assert Q.root_handedness(x, y, z) == -Q.root_handedness(y, x, z)
    with pytest.raises(symcorr.Error):
        Q.root_handedness(-1, 0, 1)


def test_prepared_shape_exposes_the_search_measures(symcorr, demo):
    A = symcorr.prepare(str(demo / "humanoid.obj"))
    F = A.n_features
    L, R = np.asarray(A.path_length), np.asarray(A.path_radius)
    assert L.shape == R.shape == (F, F)
    assert np.allclose(np.diag(L), 0.0) and np.allclose(L, L.T)  # one sub-skeleton: finite, symmetric
    assert np.all(L[~np.eye(F, dtype=bool)] > 0) and np.all(R > 0)
    C, T = np.asarray(A.centricity), np.asarray(A.trunk)
    assert C.shape == T.shape == (F,) and np.all((C > 0) & (C <= 1 + 1e-12))
    core_features = [f for f, n in enumerate(A.feature_nodes) if n in A.core_nodes]
    assert core_features and np.all(T[core_features] == 0.0)  # core nodes lie on the trunk
    assert np.all(T[[f for f in range(F) if f not in core_features]] > 0)
    assert 0 < A.core_share < 1 and np.allclose(A.part_share, 1.0)
    X, part = np.asarray(A.embedding_positions), np.asarray(A.embedding_part)
    assert X.shape == (A.skeleton.n_nodes, 3) and part.shape == (A.skeleton.n_nodes,) and np.all(part == 0)
    assert np.isfinite(X).all() and np.ptp(X, axis=0).min() > 0  # a 3-D spread, not a line
    stress = np.asarray(A.embedding_stress)
    assert stress.shape == (1,) and 0 <= stress[0] < 0.01  # a nearly isometric embedding: spatial test active


def test_symmetry_link_pairs_explain_the_symmetry_pairs(symcorr, demo):
    A = symcorr.prepare(str(demo / "humanoid.obj"))
    links = A.symmetry_link_pairs
    assert links, "the humanoid's legs and arms are symmetric link pairs"
    nodes = list(A.feature_nodes)
    for junction, a, b, score in links:
        assert 0.6 <= score <= 1.0 and a != b and junction not in (a, b)
    # Every symmetric pair of feature nodes comes from a link pair (possibly through the recursion
    # below a junction pair, whose far ends are then paired too).
    far = {frozenset((a, b)) for _, a, b, _ in links}
    paired = [frozenset((nodes[f], nodes[g])) for f, g in A.symmetry_pairs]
    assert paired and any(p in far for p in paired)


def test_icd_variants_keep_the_identity(symcorr, demo):
    V, F = symcorr.read_mesh(str(demo / "humanoid.obj"))
    for prep, tol in (({}, {}), ({}, {"icd_power": 1, "profile_scale": 0})):
        A = symcorr.prepare((V, F), options=prep)
        pairs = symcorr.match(A, A, tolerances=tol)["match_pairs"]
        assert len(pairs) == A.n_features and (pairs[:, 0] == pairs[:, 1]).all()
    with pytest.raises(Exception):
        symcorr.prepare((V, F), options={"ic_junction_rings": 1})  # removed in session 11: refused
    with pytest.raises(ValueError):
        symcorr.match(A, A, tolerances={"icd_ends_only": 1})  # removed in session 7: refused


def test_distance_profiles_pair_mirror_images(symcorr, demo):
    A = symcorr.prepare(str(demo / "humanoid.obj"))
    P = np.asarray(A.distance_profile)
    assert P.shape == (A.n_features, 64)
    assert np.all(np.diff(P, axis=1) >= 0) and np.all((P >= 0) & (P <= 1))
    # Symmetric partners (left and right hand, foot) see the surface alike; other features do not.
    pairs = [tuple(p) for p in A.symmetry_pairs]  # feature ids
    assert len(pairs) == 2
    d = lambda a, b: np.abs(P[a] - P[b]).mean()
    partners = {f for p in pairs for f in p}
    for a, b in pairs:
        others = [d(a, c) for c in range(A.n_features) if c not in (a, b) and c in partners]
        assert d(a, b) < 0.25 * min(others)
    B = symcorr.prepare(str(demo / "humanoid.obj"), options={"profile_bins": 16, "profile_range": 2})
    assert np.asarray(B.distance_profile).shape == (A.n_features, 16)
    with pytest.raises(ValueError):
        symcorr.prepare(str(demo / "humanoid.obj"), options={"profile_bins": 1})
    # The vote factor is a tolerance; switched off the identity is still found.
    r = symcorr.match(A, A, tolerances={"profile_scale": 0})
    assert (r["match_pairs"][:, 0] == r["match_pairs"][:, 1]).all()
    # Shapes prepared with different sampling still match (the factor is then left out).
    assert len(symcorr.match(A, B)["matches"]) > 0


def test_reported_handedness_does_not_depend_on_the_canonical_sample_count(symcorr, data_dir):
    """SHREC'07 human 3 (arms out): 32 farthest-point samples put its canonical form's third axis on
    the split of the arms, 40 on the torso's thickness, and the chirality of hand/foot triples
    flipped with it. With the check forms (CanonicalFormOptions::check_samples) a triple keeps a
    handedness only when every sampling agrees, so 32 and 36 main samples report no opposite signs."""
    import itertools
    import os

    V, F = symcorr.read_mesh(os.path.join(data_dir, "shrec07", "3.off"))
    skel = symcorr.extract_skeleton(V, F)[0]
    shapes = [symcorr.prepare((V, F), skeleton=skel, options={"canonical_samples": k}) for k in (32, 36)]
    plain = [symcorr.prepare((V, F), skeleton=skel, options={"canonical_samples": k, "canonical_checks": 0})
             for k in (32, 36)]
    nodes = shapes[0].orientation_nodes
    assert list(shapes[1].orientation_nodes) == list(nodes) and len(nodes) >= 5

    def signs(a, b):
        same = opposite = 0
        for t in itertools.combinations(nodes, 3):
            x, y = a.handedness(*t), b.handedness(*t)
            if x != 0 and y != 0:
                same += (x > 0) == (y > 0)
                opposite += (x > 0) != (y > 0)
        return same, opposite

    same, opposite = signs(*shapes)
    assert opposite == 0 and same >= 2, (same, opposite)
    # Without the checks the two samplings contradict each other (what the checks are for).
    plain_same, plain_opposite = signs(*plain)
    assert plain_opposite > 0, (plain_same, plain_opposite)

