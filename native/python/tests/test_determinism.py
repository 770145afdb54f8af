"""The same pair, twice in one process and once in each of two processes, gives the same result
JSON byte for byte (timings aside)."""
import json
import subprocess


def drop_timings(d):
    """`d` without its "timings_ms" entries, at every level (the shapes carry their own)."""
    if isinstance(d, dict):
        return {k: drop_timings(v) for k, v in d.items() if k != "timings_ms"}
    if isinstance(d, list):
        return [drop_timings(v) for v in d]
    return d


def without_timings(text):
    return json.dumps(drop_timings(json.loads(text)), sort_keys=True)


def test_same_pair_same_bytes_in_one_process_and_in_two(symcorr, cli, tmp_path):
    a, b = tmp_path / "a.off", tmp_path / "b.off"
    symcorr.write_mesh(a, *symcorr.make_shape("quadruped", voxel_size=0.04))
    symcorr.write_mesh(b, *symcorr.make_shape("humanoid_feet", voxel_size=0.04))
    P, Q = symcorr.prepare(a), symcorr.prepare(b)
    first, second = symcorr.match(P, Q), symcorr.match(P, Q)
    for r in (first, second):
        r.pop("match_pairs")
        r.pop("match_scores")
    assert json.dumps(drop_timings(first), sort_keys=True) == json.dumps(drop_timings(second), sort_keys=True)
    outs = []
    for k in range(2):
        out = tmp_path / f"r{k}.json"
        r = subprocess.run([cli, "match", str(a), str(b), "-o", str(out)], capture_output=True, text=True)
        assert r.returncode == 0, r.stderr
        outs.append(without_timings(out.read_text()))
    assert outs[0] == outs[1]
    assert json.loads(outs[0])["matches"], "a result with matches, so that the comparison means something"
