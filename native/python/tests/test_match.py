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
    bad = subprocess.run([cli, "match", str(demo / "humanoid.obj")], capture_output=True, text=True)
    assert bad.returncode == 1
    missing = subprocess.run([cli, "match", "nope.off", "nope2.off"], capture_output=True, text=True)
    assert missing.returncode == 2
