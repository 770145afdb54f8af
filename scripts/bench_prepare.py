#!/usr/bin/env python3
"""Per-shape preparation and per-pair matching times, beside the thesis's Table 4.1.

    PYTHONPATH=build/python /usr/bin/python3 scripts/bench_prepare.py [--data ../shared/data] [--out-md FILE]

Each shape is prepared once (skeleton, symmetry + structure diagnosis + per-feature measures =
"shape analysis", least-squares MDS, IC table = surface geodesics + table, orientation), then every
pair of shapes of the list is matched in thesis mode. Timings are wall-clock, one thread. The
thesis's figures (Intel Core2 Duo E6750, single thread) are printed beside ours for the models it
lists; its meshes are not ours, so the face counts differ.
"""
import argparse
import os
import statistics
import sys
import tarfile
import tempfile
import time

import symcorr

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), ".."))
# (label, mesh path relative to the data folder or cgal:<name>, thesis model, faces, analysis s, MDS s, IC s)
THESIS = {
    "Wolf": (9420, 0.70, 8.8, 22.4), "Dog": (18112, 1.696, 19.9, 122.9), "Cat": (6756, 0.3, 3.5, 11.0),
    "Horse": (19848, 2.1, 28.4, 128.0), "Cow": (4170, 0.2, 2.2, 3.9), "Octopuses1": (14498, 2.9, 33.5, 61.6),
    "Octopuses2": (12324, 2.7, 31.4, 41.8), "Armadillo": (20000, 1.0, 9.5, 165.6),
}
SHAPES = [  # thesis model: the same animal; "same mesh" in the table when the face counts agree too
    ("SHREC 384", "shrec07/384.off", "Wolf"), ("wolf0", "tosca/wolf0.off", "Wolf"), ("dog0", "tosca/dog0.off", "Dog"),
    ("cat0", "tosca/cat0.off", "Cat"), ("horse0", "tosca/horse0.off", "Horse"), ("cow (CGAL)", "cgal:cow", "Cow"),
    ("SHREC 122", "shrec07/122.off", "Octopuses1"), ("SHREC 121", "shrec07/121.off", "Octopuses2"),
    ("SHREC 281", "shrec07/281.off", "Armadillo"), ("SHREC 2", "shrec07/2.off", ""),
]
CGAL_DATA = "/usr/share/doc/libcgal-dev/data.tar.gz"


def resolve(path, data, tmp):
    if path.startswith("cgal:"):
        name = f"data/meshes/{path[5:]}.off"
        if not os.path.exists(CGAL_DATA):
            return None
        with tarfile.open(CGAL_DATA) as t:
            t.extract(name, tmp)
        return os.path.join(tmp, name)
    p = os.path.join(data, path)
    return p if os.path.exists(p) else None


def ms(t, *keys):
    return sum(t.get(k, 0.0) for k in keys)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--data", default=os.path.join(ROOT, "..", "shared", "data"))
    ap.add_argument("--out-md")
    a = ap.parse_args()
    rows, prepared = [], []
    with tempfile.TemporaryDirectory() as tmp:
        for label, path, model in SHAPES:
            f = resolve(path, a.data, tmp)
            if f is None:
                print(f"skip {label}: {path} not found", file=sys.stderr)
                continue
            V, F = symcorr.read_mesh(f)
            t0 = time.perf_counter()
            p = symcorr.prepare((V, F), name=label)
            wall = 1000 * (time.perf_counter() - t0)
            t = p.timings_ms
            rows.append((label, len(F), model, t, wall, p.n_features))
            prepared.append(p)
            print(f"{label}: {len(F)} faces, {wall:.0f} ms", file=sys.stderr)
    match_ms = []
    for i, p in enumerate(prepared):
        for q in prepared[i + 1:]:
            t0 = time.perf_counter()
            symcorr.match(p, q)
            match_ms.append(1000 * (time.perf_counter() - t0))

    out = ["| shape | faces | features | skeleton (s) | shape analysis (s) | MDS (s) | IC (s) | orientation (s) "
           "| total (s) | thesis model | thesis faces | thesis analysis (s) | thesis MDS (s) | thesis IC (s) |",
           "|---|---:|---:|---:|---:|---:|---:|---:|---:|---|---:|---:|---:|---:|"]
    for label, faces, model, t, wall, nf in rows:
        th = THESIS.get(model)
        same = " (same mesh)" if th and th[0] == faces else ""
        thesis = f"{model}{same} | {th[0]} | {th[1]:.1f} | {th[2]:.1f} | {th[3]:.1f}" if th else "— | | | |"
        out.append(f"| {label} | {faces} | {nf} | {ms(t, 'skeleton') / 1000:.2f} | "
                   f"{ms(t, 'symmetry', 'diagnosis', 'measures') / 1000:.3f} | {ms(t, 'mds') / 1000:.3f} | "
                   f"{ms(t, 'surface_geodesics', 'ic_table') / 1000:.3f} | {ms(t, 'orientation') / 1000:.3f} | "
                   f"**{wall / 1000:.2f}** | {thesis} |")
    if match_ms:
        out.append("")
        out.append(f"Matching (thesis mode), {len(match_ms)} pairs of the shapes above: mean "
                   f"{statistics.mean(match_ms):.1f} ms, median {statistics.median(match_ms):.1f} ms, "
                   f"max {max(match_ms):.1f} ms (the thesis: under 2 s per pair).")
    text = "\n".join(out)
    print(text)
    if a.out_md:
        with open(a.out_md, "w") as fh:
            fh.write(text + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
