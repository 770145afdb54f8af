"""Prepared-shape cache and batch runs (issue 19): CLI `prepare` / `batch`, `symcorr.batch` serial
and on a Dask LocalCluster, resumability after a kill, a lost worker, a corrupted entry, and two
batches sharing one cache."""
import glob
import json
import os
import signal
import subprocess
import sys
import threading
import time
import warnings

import pytest

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..", ".."))
PYTHONPATH = os.path.join(ROOT, "build", "python")


@pytest.fixture(scope="module")
def library(tmp_path_factory, symcorr):
    """Five generated shapes as files: two quadrupeds (one moved), a humanoid, a limbed body and a torus."""
    d = tmp_path_factory.mktemp("library")
    paths = []
    for name, kw in (("quadruped", {}), ("humanoid", {}), ("limbed", {"limbs": 5}), ("torus", {})):
        V, F = symcorr.make_shape(name, **kw)
        p = str(d / f"{name}.off")
        symcorr.write_mesh(p, V, F)
        paths.append(p)
    V, F = symcorr.make_shape("quadruped")
    V = V.copy()
    V[:, 0] += 0.5  # same shape, other place: another mesh to the cache
    p = str(d / "quadruped_moved.off")
    symcorr.write_mesh(p, V, F)
    paths.append(p)
    return paths


def run(cmd, **kw):
    env = dict(os.environ, PYTHONPATH=PYTHONPATH)
    return subprocess.run(cmd, capture_output=True, text=True, env=env, **kw)


def read_summary(out):
    with open(os.path.join(out, "summary.tsv")) as f:
        header, *rows = [line.rstrip("\n").split("\t") for line in f]
    return [dict(zip(header, r)) for r in rows]


def matches_of(path):
    with open(path) as f:
        return [(m["source"], m["target"]) for m in json.load(f)["matches"]]


def test_cli_prepare_then_batch_is_resumable_and_logs_failures(cli, library, tmp_path):
    cache, out = str(tmp_path / "cache"), str(tmp_path / "out")
    r = run([cli, "prepare", *library[:2], "--cache", cache])
    assert r.returncode == 0, r.stderr
    assert r.stdout.count(": prepared,") == 2
    assert len(glob.glob(os.path.join(cache, "*.symprep"))) == 2
    r = run([cli, "prepare", *library[:2], "--cache", cache])
    assert r.stdout.count(": in the cache,") == 2
    missing = str(tmp_path / "missing.off")
    r = run([cli, "batch", "--cache", cache, "--out", out, "--one-vs-all", library[0], library[1], missing, library[4]])
    assert r.returncode == 3, r.stdout + r.stderr  # one pair failed, the others ran
    rows = read_summary(out)
    assert [row["status"] for row in rows] == ["ok", "failed", "ok"]
    assert "does not exist" in rows[1]["error"]
    assert int(rows[0]["matches"]) > 0 and int(rows[2]["matches"]) > 0
    # quadruped -> its moved copy: the identity on every feature
    ident = matches_of(rows[2]["result"])
    assert ident and all(s == t for s, t in ident)
    first = {row["result"]: os.path.getmtime(row["result"]) for row in rows if row["status"] == "ok"}
    r = run([cli, "batch", "--cache", cache, "--out", out, "--one-vs-all", library[0], library[1], missing, library[4]])
    assert [row["status"] for row in read_summary(out)] == ["done", "failed", "done"]
    assert all(os.path.getmtime(f) == t for f, t in first.items())  # not rewritten
    assert not glob.glob(os.path.join(out, "*.part-*")) and not glob.glob(os.path.join(cache, "*.part-*"))


def test_cli_batch_usage_errors(cli, tmp_path, library):
    r = run([cli, "batch", "--out", str(tmp_path), "--all-pairs", *library[:2]])
    assert r.returncode == 1 and "--cache" in r.stderr
    r = run([cli, "batch", "--cache", str(tmp_path / "c"), "--out", str(tmp_path), "--all-pairs", library[0]])
    assert r.returncode == 1 and "at least two" in r.stderr
    bad = tmp_path / "pairs.txt"
    bad.write_text("a.off\n")
    r = run([cli, "batch", "--cache", str(tmp_path / "c"), "--out", str(tmp_path), "--pairs", str(bad)])
    assert r.returncode == 1 and "line 1" in r.stderr


def test_python_cache_rebuilds_a_corrupted_entry(symcorr, library, tmp_path):
    cache = str(tmp_path / "cache")
    a = symcorr.prepare(library[0], cache=cache)
    assert "cache_read" not in a.timings_ms
    (entry,) = glob.glob(os.path.join(cache, "*.symprep"))
    b = symcorr.prepare(library[0], cache=cache)
    assert "cache_read" in b.timings_ms and b.n_features == a.n_features
    with open(entry, "r+b") as f:
        f.seek(os.path.getsize(entry) // 2)
        f.write(b"\xff\x00\xff")
    with pytest.warns(RuntimeWarning, match="corrupted"):
        c = symcorr.prepare(library[0], cache=cache)
    assert c.n_features == a.n_features
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        d = symcorr.prepare(library[0], cache=cache)  # rebuilt: valid again
    assert "cache_read" in d.timings_ms
    # Other options: another entry, the first one untouched.
    symcorr.prepare(library[0], cache=cache, options={"canonical_samples": 28})
    assert len(glob.glob(os.path.join(cache, "*.symprep"))) == 2


def test_local_cluster_equals_serial_run(symcorr, library, tmp_path):
    pytest.importorskip("distributed")
    from symcorr import batch

    pairs = batch.all_pairs(library[:4]) + [(library[0], library[4])]
    serial = batch.run(pairs, tmp_path / "cache_s", tmp_path / "out_s", serial=True)
    dask = batch.run(pairs, tmp_path / "cache_d", tmp_path / "out_d", workers=2)
    assert [r["status"] for r in serial] == ["ok"] * len(pairs)
    assert [r["status"] for r in dask] == ["ok"] * len(pairs)
    for s, d in zip(serial, dask):
        assert (s["source"], s["target"]) == (d["source"], d["target"])
        assert matches_of(s["result"]) == matches_of(d["result"])
    # The cache each run filled holds the same entries (one per distinct mesh).
    names = lambda d: sorted(os.path.basename(p) for p in glob.glob(os.path.join(d, "*.symprep")))
    assert names(tmp_path / "cache_s") == names(tmp_path / "cache_d")
    assert len(names(tmp_path / "cache_s")) == 5


def test_a_killed_batch_keeps_its_results_and_a_rerun_does_only_the_rest(library, tmp_path):
    cache, out = str(tmp_path / "cache"), str(tmp_path / "out")
    quad, moved = library[0], library[4]  # one mesh content: the second pair needs no preparation
    others = [(a, b) for a in library for b in library if a != b and {a, b} != {quad, moved}]
    pairs = tmp_path / "pairs.txt"
    pairs.write_text("".join(f"{a} {b}\n" for a, b in [(quad, moved), (moved, quad)] + others))  # 20 pairs
    cmd = [sys.executable, "-m", "symcorr.batch", "--cache", cache, "--out", out, "--pairs", str(pairs), "--serial"]
    env = dict(os.environ, PYTHONPATH=PYTHONPATH)
    p = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, env=env)
    deadline = time.time() + 120
    # Killed once the first two results are there: the third pair waits for a shape's preparation.
    while time.time() < deadline and len(glob.glob(os.path.join(out, "*--*.json"))) < 2:
        time.sleep(0.01)
    p.send_signal(signal.SIGKILL)
    p.wait()
    kept = glob.glob(os.path.join(out, "*--*.json"))
    assert 2 <= len(kept) < 20
    for f in kept:
        matches_of(f)  # every file that exists is a whole result
    r = run(cmd)
    assert r.returncode == 0, r.stdout + r.stderr
    rows = read_summary(out)
    assert len(rows) == 20
    assert sum(row["status"] == "done" for row in rows) == len(kept)
    assert sum(row["status"] == "ok" for row in rows) == 20 - len(kept)


def test_a_lost_worker_loses_no_result(symcorr, library, tmp_path):
    pytest.importorskip("distributed")
    from distributed import Client, LocalCluster

    from symcorr import batch

    pairs = [(a, b) for a in library for b in library if a != b][:12]
    cluster = LocalCluster(n_workers=1, threads_per_worker=1, processes=True, dashboard_address=None)
    client = Client(cluster)
    try:
        out = tmp_path / "out"
        killed = []

        def kill_worker_once():  # as soon as the first shape is in the cache, the others still to do
            deadline = time.time() + 120
            while time.time() < deadline and not glob.glob(str(tmp_path / "cache" / "*.symprep")):
                time.sleep(0.01)
            for pid in client.run(os.getpid).values():
                os.kill(pid, signal.SIGKILL)
                killed.append(pid)

        t = threading.Thread(target=kill_worker_once)
        t.start()
        rows = batch.run(pairs, tmp_path / "cache", out, client=client)
        t.join()
        assert killed
        assert [r["status"] for r in rows] == ["ok"] * len(pairs), [r["error"] for r in rows]
        for r in rows:
            matches_of(r["result"])
    finally:
        client.close()
        cluster.close()


def test_two_batches_sharing_one_cache(cli, library, symcorr, tmp_path):
    cache = str(tmp_path / "cache")
    procs = [subprocess.Popen([cli, "batch", "--cache", cache, "--out", str(tmp_path / f"out{k}"), "--all-pairs",
                               *library[k:k + 4]], stdout=subprocess.PIPE, stderr=subprocess.PIPE) for k in (0, 1)]
    for p in procs:
        p.wait()
        assert p.returncode == 0, p.stderr.read()
    assert len(glob.glob(os.path.join(cache, "*.symprep"))) == 5
    assert not glob.glob(os.path.join(cache, "*.part-*"))
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # every entry valid
        for mesh in library:
            assert "cache_read" in symcorr.prepare(mesh, cache=cache).timings_ms


def test_cli_batch_dense_writes_each_pairs_vertex_map(cli, library, tmp_path):
    out = tmp_path / "out"
    r = run([cli, "batch", "--cache", str(tmp_path / "cache"), "--out", str(out), "--one-vs-all", library[0],
             library[4], library[3], "--dense"])
    assert r.returncode == 0, r.stderr
    results = {os.path.basename(p): json.load(open(p)) for p in glob.glob(str(out / "*.json"))}
    moved = results["quadruped--quadruped_moved.json"]  # same shape: a full map, onto the same places
    assert len(moved["vertex_map"]) == moved["source"]["vertex_count"]
    assert all(row is not None and len(row) == 4 for row in moved["vertex_map"])
    assert "projection" in moved["dense_timings_ms"]
    torus = results["quadruped--torus.json"]  # no common structure: no map, and the message says why
    if len(torus["matches"]) < 3:
        assert torus["vertex_map"] is None and any("no dense map" in m for m in torus["messages"])
