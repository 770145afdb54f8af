#!/usr/bin/env python3
"""Preparation time and peak memory against face count (issue 19, production-size meshes).

The meshes are CGAL's camel (Debian's libcgal-demo data, 19.5k faces) and its midpoint
subdivisions (x4 per level: 78k, 312k, 1.25M faces), written to a temporary folder. Each one is
prepared by `symcorr prepare MESH --cache TMP` in its own process, under `/usr/bin/time`.

    /usr/bin/python3 scripts/bench_large.py [--levels 0,1,2,3] [--out-md table.md] [--plot docs/images/large_meshes.png]
"""
import argparse
import os
import re
import shutil
import subprocess
import sys
import tarfile
import tempfile

import numpy as np

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), ".."))
sys.path.insert(0, os.path.join(ROOT, "build", "python"))
CLI = os.path.join(ROOT, "build", "bin", "symcorr")
DEMO = "/usr/share/doc/libcgal-demo/data.tar.gz"


def camel(folder):
    with tarfile.open(DEMO) as t:
        member = next(m for m in t.getmembers() if m.name.endswith("meshes/camel.off"))
        path = os.path.join(folder, "camel.off")
        with open(path, "wb") as f:
            f.write(t.extractfile(member).read())
    return path


def subdivide(V, F):
    """Midpoint subdivision: every triangle into four (shared edge midpoints)."""
    E = np.sort(np.concatenate([F[:, [0, 1]], F[:, [1, 2]], F[:, [2, 0]]]), axis=1)
    edges, inv = np.unique(E, axis=0, return_inverse=True)
    inv = inv.ravel()
    mid = len(V) + np.arange(len(edges))
    n = len(F)
    a, b, c = mid[inv[:n]], mid[inv[n:2 * n]], mid[inv[2 * n:]]
    F2 = np.concatenate([np.c_[F[:, 0], a, c], np.c_[a, F[:, 1], b], np.c_[c, b, F[:, 2]], np.c_[a, b, c]])
    return np.concatenate([V, (V[edges[:, 0]] + V[edges[:, 1]]) / 2]), F2


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--levels", default="0,1,2,3")
    ap.add_argument("--out-md")
    ap.add_argument("--plot")
    a = ap.parse_args()
    import symcorr

    work = tempfile.mkdtemp(prefix="symcorr_bench_large_")
    try:
        V, F = symcorr.read_mesh(camel(work))
        V, F = np.asarray(V, float), np.asarray(F, int)
        rows = []
        levels = sorted(int(x) for x in a.levels.split(","))
        for level in range(max(levels) + 1):
            if level in levels:
                path = os.path.join(work, f"camel_l{level}.off")
                symcorr.write_mesh(path, V, F)
                cache = os.path.join(work, f"cache{level}")
                r = subprocess.run(["/usr/bin/time", "-f", "TIME %e %M", CLI, "prepare", path, "--cache", cache],
                                   capture_output=True, text=True)
                m = re.search(r"TIME ([0-9.]+) ([0-9]+)", r.stderr)
                if r.returncode != 0 or not m:
                    sys.exit(f"prepare failed on level {level}: {r.stderr[-500:]}")
                rows.append((len(F), float(m.group(1)), int(m.group(2)) / 1024.0))
                print(f"| {len(F)} | {rows[-1][1]:.2f} | {rows[-1][2]:.0f} |", flush=True)
            V, F = subdivide(V, F)
        lines = ["| faces | prepare s | peak MB |", "|---:|---:|---:|"]
        lines += [f"| {f} | {t:.2f} | {mb:.0f} |" for f, t, mb in rows]
        text = "\n".join(lines)
        print(text)
        if a.out_md:
            with open(a.out_md, "w") as f:
                f.write(text + "\n")
        if a.plot:
            import matplotlib

            matplotlib.use("Agg")
            import matplotlib.pyplot as plt

            fig, ax = plt.subplots(figsize=(5.5, 3.4))
            x = [r[0] for r in rows]
            ax.plot(x, [r[1] for r in rows], "o-", color="C0", label="prepare time (s)")
            ax.set_xscale("log")
            ax.set_yscale("log")
            ax.set_xlabel("faces")
            ax.set_ylabel("seconds", color="C0")
            ax2 = ax.twinx()
            ax2.plot(x, [r[2] for r in rows], "s--", color="C1", label="peak memory (MB)")
            ax2.set_yscale("log")
            ax2.set_ylabel("MB", color="C1")
            ax.set_title("symcorr prepare, CGAL camel and its subdivisions")
            ax.grid(alpha=0.3)
            fig.tight_layout()
            fig.savefig(a.plot, dpi=110)
    finally:
        shutil.rmtree(work, ignore_errors=True)


if __name__ == "__main__":
    main()
