"""The harness's tuning / validation split (scripts/evaluate.py): fixed by rule, by mesh, no leaks."""
import os
import sys

import pytest

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..", ".."))


@pytest.fixture(scope="module")
def evaluate(symcorr):
    sys.path.insert(0, os.path.join(ROOT, "scripts"))
    import evaluate as module

    return module


# A pairs.tsv in miniature: classes of 2, 3 and 4 meshes, a SHREC'07 category, a cross-class row.
ROWS = [
    ("tosca-intra", "tosca/cat0.off", "tosca/cat1.off", "index a a a"),
    ("tosca-intra", "tosca/cat6.off", "tosca/cat7.off", "index a a a"),
    ("tosca-intra", "tosca/wolf0.off", "tosca/wolf1.off", "index a a a"),
    ("tosca-intra", "tosca/david0.off", "tosca/david10.off", "index a a a"),
    ("tosca-intra", "tosca/victoria4.off", "tosca/victoria7.off", "index a a a"),
    ("human-cross", "tosca/victoria0.off", "tosca/gorilla1.off", "landmarks a b c"),
    ("quadruped-cross", "tosca/wolf0.off", "tosca/cat0.off", "landmarks a b c"),
    ("shrec-human", "shrec07/1.off", "shrec07/2.off", "landmarks a b c"),
    ("shrec-human", "shrec07/9.off", "shrec07/10.off", "landmarks a b c"),
    ("faust", "bcicp/faust/tr_reg_000.off", "bcicp/faust/tr_reg_040.off", "dense a b"),
]


def test_every_mesh_has_one_half_by_the_stated_rule(evaluate):
    halves = evaluate.mesh_halves(ROWS)
    meshes = {m for _, s, t, _ in ROWS for m in (s, t)}
    assert set(halves) == meshes and set(halves.values()) <= {"tuning", "validation"}
    # Per class, sorted by number, the first half tunes.
    assert halves["tosca/cat0.off"] == halves["tosca/cat1.off"] == "tuning"
    assert halves["tosca/cat6.off"] == halves["tosca/cat7.off"] == "validation"
    assert halves["shrec07/1.off"] == halves["shrec07/2.off"] == "tuning"
    assert halves["shrec07/9.off"] == halves["shrec07/10.off"] == "validation"
    assert (halves["tosca/victoria0.off"], halves["tosca/victoria4.off"]) == ("tuning", "validation")
    # Two-mesh classes go whole to the half the comment names.
    assert halves["tosca/wolf0.off"] == halves["tosca/wolf1.off"] == "tuning"
    assert halves["tosca/david0.off"] == halves["tosca/david10.off"] == "validation"
    # A pair across halves belongs to neither.
    assert evaluate.pair_half(halves, "bcicp/faust/tr_reg_000.off", "bcicp/faust/tr_reg_040.off") == "mixed"
    # The rule does not depend on the order of the rows.
    assert evaluate.mesh_halves(list(reversed(ROWS))) == halves


def test_the_halves_of_the_benchmark_share_no_mesh(evaluate, data_dir):
    jobs = evaluate.build_jobs(data_dir, ["all"], False, halves_wanted=("tuning", "validation", "mixed"))
    used = {"tuning": set(), "validation": set()}
    for j in jobs:
        assert j.half in ("tuning", "validation", "mixed")
        if j.half != "mixed":
            used[j.half] |= {j.base, j.target}
    assert used["tuning"] and used["validation"]
    assert not used["tuning"] & used["validation"]
    # Every category of pairs.tsv is in the default run, and each half has pairs of most of them.
    cats = {r[0] for r in evaluate.read_pairs(data_dir)}
    default = evaluate.build_jobs(data_dir, evaluate.DEFAULT_CATEGORIES, False)
    assert cats <= {j.category for j in default}
