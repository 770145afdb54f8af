#!/usr/bin/env python3
"""Render a mesh with its skeleton (JSON) to a PNG with matplotlib (headless).

usage: plot_skeleton.py MESH SKELETON.json OUT.png [--title T] [--views front,side,top]
Nodes are coloured by kind: end = red, junction = blue, regular = grey.
"""
import argparse
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "build", "python"))
import symcorr  # noqa: E402


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("mesh")
    ap.add_argument("skeleton")
    ap.add_argument("out")
    ap.add_argument("--title", default="")
    ap.add_argument("--views", default="front,side", help="comma list of front, side, top")
    a = ap.parse_args()
    V, F = symcorr.read_mesh(a.mesh)
    with open(a.skeleton) as f:
        sk = json.load(f)
    P = np.array([n["position"] for n in sk["nodes"]])
    kinds = [n["kind"] for n in sk["nodes"]]
    E = np.array(sk["edges"], dtype=int).reshape(-1, 2)
    views = {"front": (10, -90), "side": (10, 0), "top": (90, -90)}
    names = a.views.split(",")
    fig = plt.figure(figsize=(5 * len(names), 5), dpi=100)
    # PCA-free: use the mesh's own axes; equal aspect from the bbox.
    lo, hi = V.min(0), V.max(0)
    c, r = (lo + hi) / 2, (hi - lo).max() / 2
    sub = np.random.default_rng(0).choice(len(V), size=min(len(V), 6000), replace=False)
    for i, name in enumerate(names):
        ax = fig.add_subplot(1, len(names), i + 1, projection="3d")
        ax.scatter(V[sub, 0], V[sub, 1], V[sub, 2], s=0.3, c="0.75", alpha=0.25, depthshade=False)
        for e in E:
            ax.plot(P[e, 0], P[e, 1], P[e, 2], c="k", lw=1.2)
        col = {"end": "red", "junction": "blue", "regular": "0.5"}
        for k, size in (("regular", 2), ("junction", 30), ("end", 30)):
            idx = [j for j, kk in enumerate(kinds) if kk == k]
            if idx:
                ax.scatter(P[idx, 0], P[idx, 1], P[idx, 2], s=size, c=col[k], depthshade=False)
        ax.set_xlim(c[0] - r, c[0] + r)
        ax.set_ylim(c[1] - r, c[1] + r)
        ax.set_zlim(c[2] - r, c[2] + r)
        ax.view_init(*views[name])
        ax.set_axis_off()
        ax.set_title(f"{a.title} {name}".strip(), fontsize=9)
    plt.tight_layout()
    plt.savefig(a.out)


if __name__ == "__main__":
    main()
