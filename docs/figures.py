#!/usr/bin/env python3
"""Figures of the docs (headless matplotlib). Called by docs/make_figures.sh.

  figures.py panels OUT.png --cols N --panel "mesh=M.obj;skel=S.json;view=front;title=T" ...
  figures.py pipeline OUT.png
  figures.py bench TABLE.md OUT.png

Panel keys: mesh (required), skel (skeleton JSON, optional), view (front = seen
from -y, side = seen from +x, top = seen from +z, oblique), title, patch_from
(faces with index >= this are drawn as hole patches), boundary=1 (draw edges
used by one non-degenerate face, and circle edges used by three or more), zoom
(default 1), center=x,y,z (world point at the panel centre).
Meshes are read with the project's own reader (symcorr.read_mesh). Surfaces
are drawn translucent so the skeleton inside stays visible; nodes: end = red,
junction = blue, regular = small grey dots; joint edges dashed magenta.
"""
import argparse
import json
import math
import os
import re
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.collections import LineCollection, PolyCollection  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402
from matplotlib.patches import FancyArrowPatch, FancyBboxPatch  # noqa: E402

KIND_COLOUR = {"end": "#d62728", "junction": "#1f4fd6", "regular": "0.35"}
JOINT_COLOUR = "#d400d4"
BOUNDARY_COLOUR = "#ff8c00"
NONMANIFOLD_COLOUR = "#00a0a0"
PATCH_COLOUR = np.array([1.0, 0.78, 0.1])
SURFACE_COLOUR = np.array([0.62, 0.70, 0.80])

# (azimuth, elevation) in degrees, as matplotlib's view_init: the camera sits in direction
# (cos el cos az, cos el sin az, sin el) from the shape. z is up in every non-top view.
VIEWS = {"front": (-90.0, 0.0), "side": (0.0, 0.0), "top": (-90.0, 90.0), "oblique": (-60.0, 28.0)}


def camera(view):
    az, el = (math.radians(a) for a in VIEWS[view])
    c = np.array([math.cos(el) * math.cos(az), math.cos(el) * math.sin(az), math.sin(el)])
    d = -c  # viewing direction
    up_hint = np.array([0.0, 0.0, 1.0]) if abs(el) < math.radians(80) else np.array([-math.cos(az), -math.sin(az), 0.0])
    right = np.cross(d, up_hint)
    right /= np.linalg.norm(right)
    up = np.cross(right, d)
    return right, up, d


def edges_by_use(F, V):
    """(boundary edges, non-manifold edges) of the non-degenerate faces."""
    tri = V[F]
    area = 0.5 * np.linalg.norm(np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0]), axis=1)
    diag = np.linalg.norm(V.max(0) - V.min(0))
    G = F[area > 1e-14 * diag * diag]  # as validate_mesh: degenerate faces do not count
    e = np.sort(np.concatenate([G[:, [0, 1]], G[:, [1, 2]], G[:, [2, 0]]]), axis=1)
    u, cnt = np.unique(e, axis=0, return_counts=True)
    return u[cnt == 1], u[cnt >= 3]


def draw_axes_triad(ax, right, up, d, xy, size):
    for vec, name in ((np.eye(3)[0], "x"), (np.eye(3)[1], "y"), (np.eye(3)[2], "z")):
        p = np.array([vec @ right, vec @ up]) * size
        if np.linalg.norm(p) < 0.15 * size:  # axis along the viewing direction
            sym = "\u2297" if vec @ d > 0 else "\u2299"  # into / out of the picture
            ax.text(xy[0] + 1.6 * size, xy[1] + 1.0 * size, sym + name, fontsize=7, color="0.3",
                    ha="center", va="center")
            continue
        ax.annotate("", xy=(xy[0] + p[0], xy[1] + p[1]), xytext=xy,
                    arrowprops=dict(arrowstyle="->", color="0.3", lw=0.8))
        ax.text(xy[0] + 1.25 * p[0], xy[1] + 1.25 * p[1], name, fontsize=7, color="0.3",
                ha="center", va="center")


def draw_panel(ax, spec, symcorr):
    V, F = symcorr.read_mesh(spec["mesh"])
    V = np.asarray(V, float)
    F = np.asarray(F, int)
    right, up, d = camera(spec.get("view", "front"))
    uv = np.stack([V @ right, V @ up], axis=1)
    depth = V @ d
    tri = V[F]
    n = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
    nn = np.linalg.norm(n, axis=1)
    n = n / np.maximum(nn, 1e-300)[:, None]
    shade = 0.35 + 0.65 * np.abs(n @ d)
    base = np.tile(SURFACE_COLOUR, (len(F), 1))
    alpha = np.full(len(F), 0.22)
    if "patch_from" in spec:
        pf = int(spec["patch_from"])
        base[pf:] = PATCH_COLOUR
        alpha[pf:] = 0.95
    col = np.concatenate([base * shade[:, None], alpha[:, None]], axis=1)
    order = np.argsort(-depth[F].mean(axis=1))  # far to near (painter)
    ax.add_collection(PolyCollection(uv[F[order]], facecolors=col[order], edgecolors="none", zorder=1))
    nme = []
    if spec.get("boundary") == "1":
        be, nme = edges_by_use(F, V)
        if len(be):
            ax.add_collection(LineCollection(uv[be], colors=BOUNDARY_COLOUR, linewidths=1.6, zorder=2))
        if len(nme):
            ax.add_collection(LineCollection(uv[nme], colors=NONMANIFOLD_COLOUR, linewidths=2.5, zorder=2))
            ax.scatter(uv[nme].reshape(-1, 2)[:, 0], uv[nme].reshape(-1, 2)[:, 1], s=60, facecolors="none",
                       edgecolors=NONMANIFOLD_COLOUR, linewidths=1.2, zorder=2)
    lo, hi = uv.min(0), uv.max(0)
    joint = set()
    stats = ""
    if "skel" in spec:
        with open(spec["skel"]) as f:
            sk = json.load(f)
        P = np.array([nd["position"] for nd in sk["nodes"]], float)
        kinds = [nd["kind"] for nd in sk["nodes"]]
        E = np.array(sk["edges"], int).reshape(-1, 2)
        joint = set(sk.get("joint_edges", []))
        puv = np.stack([P @ right, P @ up], axis=1)
        normal = [i for i in range(len(E)) if i not in joint]
        ax.add_collection(LineCollection(puv[E[normal]], colors="k", linewidths=1.4, zorder=3))
        if joint:
            ax.add_collection(LineCollection(puv[E[sorted(joint)]], colors=JOINT_COLOUR, linewidths=2.4,
                                             linestyles=(0, (3, 1.5)), zorder=4))
        for k, s in (("regular", 2), ("junction", 26), ("end", 26)):
            idx = [i for i, kk in enumerate(kinds) if kk == k]
            if idx:
                ax.scatter(puv[idx, 0], puv[idx, 1], s=s, c=KIND_COLOUR[k], zorder=5,
                           edgecolors="white" if k != "regular" else "none", linewidths=0.5)
        st = sk.get("stats", {})
        if st:
            stats = (f"{st['nodes']} nodes, {st['ends']} ends, {st['junctions']} junctions, {st['loops']} loop(s)"
                     + (f", {len(joint)} joint edge(s)" if joint else ""))
    c, r = (lo + hi) / 2, (hi - lo).max() / 2 * 1.08 / float(spec.get("zoom", 1.0))
    if "center" in spec:  # world point to centre the panel on (x,y,z)
        w = np.array([float(t) for t in spec["center"].split(",")])
        c = np.array([w @ right, w @ up])
    ax.set_xlim(c[0] - r, c[0] + r)
    ax.set_ylim(c[1] - r, c[1] + r)
    ax.set_aspect("equal")
    ax.set_axis_off()
    draw_axes_triad(ax, right, up, d, (c[0] - 0.85 * r, c[1] - 0.85 * r), 0.11 * r)
    ax.set_title(spec.get("title", "") + ("\n" + stats if stats else ""), fontsize=9)
    return {"joint": bool(joint), "nonmanifold": len(nme) > 0}


def cmd_panels(a):
    sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "build", "python"))
    import symcorr

    specs = [dict(kv.split("=", 1) for kv in p.split(";") if kv) for p in a.panel]
    cols = a.cols or len(specs)
    rows = math.ceil(len(specs) / cols)
    fig, axes = plt.subplots(rows, cols, figsize=(a.size * cols, (a.size + 0.55) * rows + 0.4), dpi=110, squeeze=False)
    for ax in axes.flat[len(specs):]:
        ax.set_axis_off()
    flags = [draw_panel(ax, spec, symcorr) for ax, spec in zip(axes.flat, specs)]
    handles = [Line2D([], [], marker="o", ls="", color=KIND_COLOUR["end"], label="end node"),
               Line2D([], [], marker="o", ls="", color=KIND_COLOUR["junction"], label="junction node"),
               Line2D([], [], color="k", label="skeleton edge")]
    if any(f["joint"] for f in flags):
        handles.append(Line2D([], [], color=JOINT_COLOUR, ls=(0, (3, 1.5)), lw=2.4, label="joint edge"))
    if any(s.get("boundary") == "1" for s in specs):
        handles.append(Line2D([], [], color=BOUNDARY_COLOUR, lw=1.6, label="boundary edge"))
    if any(f["nonmanifold"] for f in flags):
        handles.append(Line2D([], [], color=NONMANIFOLD_COLOUR, marker="o", mfc="none", lw=2.5,
                              label="non-manifold edge (circled)"))
    if any("patch_from" in s for s in specs):
        handles.append(Line2D([], [], marker="s", ls="", color=PATCH_COLOUR, label="hole patch"))
    fig.legend(handles=handles, loc="lower center", ncol=len(handles), fontsize=8, frameon=False)
    if a.suptitle:
        fig.suptitle(a.suptitle, fontsize=11)
    fig.tight_layout(rect=(0, 0.4 / fig.get_figheight(), 1, 0.96 if a.suptitle else 1), h_pad=1.5)
    fig.savefig(a.out)


# ---------------------------------------------------------------------------
# Pipeline block diagram
# ---------------------------------------------------------------------------

def folder_state(name):
    """True: committed stage folder; "wip": files only in the working tree; False: no files yet."""
    import subprocess

    root = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
    dirs = [f"native/include/symcorr/{name}", f"native/src/{name}"] if name not in ("cli", "python", "addon") else (
        [f"native/{name}"] if name != "addon" else ["addon"])
    tracked = subprocess.run(["git", "-C", root, "ls-files", "--", *dirs], capture_output=True, text=True).stdout
    if tracked.strip():
        return True
    present = any(files for d in dirs if os.path.isdir(os.path.join(root, d))
                  for _, _, files in os.walk(os.path.join(root, d)))
    return "wip" if present else False


def cmd_pipeline(a):
    fig, ax = plt.subplots(figsize=(13, 11.2), dpi=110)
    ax.set_xlim(0, 13)
    ax.set_ylim(0, 11.2)
    ax.set_axis_off()
    W, H = 2.6, 0.78
    ok = {n: folder_state(n) is True for n in
          ("features", "symmetry", "diagnosis", "embedding", "voting", "search", "refine", "pipeline")}

    # state: True = exists (committed foundation), "wip" = headers in the working tree, False = planned
    STYLE = {True: ("#dff0d8", "#2e7d32", "-"), "wip": ("#fff4d6", "#b26a00", (0, (6, 2))),
             False: ("#f4f4f4", "0.55", (0, (3, 2)))}

    def box(x, y, title, folder, built, w=W, h=H):
        fc, ec, ls = STYLE[built]
        ax.add_patch(FancyBboxPatch((x - w / 2, y - h / 2), w, h, boxstyle="round,pad=0.02,rounding_size=0.08",
                                    fc=fc, ec=ec, lw=1.6, ls=ls))
        ax.text(x, y + 0.14, title, ha="center", va="center", fontsize=10, weight="bold")
        ax.text(x, y - 0.18, folder, ha="center", va="center", fontsize=8.5, family="monospace", color=ec)

    def arrow(p, q, label="", built=True, at=None, ha="left", rad=0.0, fs=9):
        ax.add_patch(FancyArrowPatch(p, q, arrowstyle="-|>", mutation_scale=14, lw=1.4,
                                     color="0.15" if built else "0.5", connectionstyle=f"arc3,rad={rad}",
                                     ls="-" if built else (0, (4, 2)), shrinkA=2, shrinkB=2))
        if label:
            mx, my = at if at else ((p[0] + q[0]) / 2 + 0.12, (p[1] + q[1]) / 2)
            ax.text(mx, my, label, ha=ha, va="center", fontsize=fs, style="italic",
                    color="#1a237e" if built else "0.3")

    def down(x, y_from, y_to, label, built):
        arrow((x, y_from - H / 2), (x, y_to + H / 2), label, built)

    # left column: per shape
    xl = 2.3
    ys = [10.45, 9.15, 7.85, 6.55, 5.25, 3.95, 2.65]
    ax.text(xl, 11.0, "per shape (once; reusable across pairs)", ha="center", fontsize=11, weight="bold")
    ax.text(xl, ys[0], "mesh file  .obj .off .ply .stl", ha="center", va="center", fontsize=10)
    box(xl, ys[1], "read + validate", "io/", folder_state("io"))
    box(xl, ys[2], "curve skeleton", "skeleton/", folder_state("skeleton"))
    box(xl, ys[3], "feature nodes", "features/", folder_state("features"))
    box(xl, ys[4], "symmetry detection", "symmetry/", folder_state("symmetry"))
    box(xl, ys[5], "structure diagnosis", "diagnosis/", folder_state("diagnosis"))
    box(xl, ys[6], "least-squares MDS", "embedding/", folder_state("embedding"))
    arrow((xl, ys[0] - 0.2), (xl, ys[1] + H / 2), "path")
    down(xl, ys[1], ys[2], "TriangleMesh + MeshReport", True)
    down(xl, ys[2], ys[3], "Skeleton", True)
    down(xl, ys[3], ys[4], "FeatureNodes", ok["features"])
    down(xl, ys[4], ys[5], "SymmetryInfo", ok["symmetry"])
    down(xl, ys[5], ys[6], "Structure", ok["diagnosis"])
    arrow((xl, ys[6] - H / 2), (xl, 1.55), "Embedding", ok["embedding"])
    ax.text(xl, 1.3, "prepared shape:  Skeleton, FeatureNodes, SymmetryInfo,\nStructure, Embedding, IC table",
            ha="center", va="top", fontsize=9, color="0.2")

    # middle column: geodesics service
    xm = 6.4
    box(xm, ys[2], "geodesics", "geodesics/", folder_state("geodesics"))
    ax.text(xm, ys[2] - 0.55, "heat method on the surface,\nDijkstra on the skeleton graph", ha="center", va="top",
            fontsize=8.5, color="0.25")
    box(xm, ys[4], "IC tables", "voting/ (per shape)", folder_state("voting"))
    arrow((xl + W / 2, ys[1]), (xm - 0.5, ys[2] + H / 2), "TriangleMesh", True, at=(xm - 1.1, ys[1] - 0.05), rad=-0.2)
    arrow((xm, ys[2] - 1.05), (xm, ys[4] + H / 2), "heat distances of\nfeature nodes", ok["voting"], at=(xm + 0.12, ys[3] - 0.1))
    arrow((xl + W / 2, ys[3]), (xm - W / 2, ys[4] + 0.15), "", ok["features"])
    arrow((xl + W / 2, ys[2]), (xm - W / 2, ys[2]), "Skeleton", True, at=(xl + W / 2 + 0.3, ys[2] + 0.17), fs=8)
    arrow((xm - 1.25, ys[2] - 1.05), (xl + W / 2, ys[6] + 0.12), "skeleton graph\ndistances", ok["embedding"],
          at=(4.25, 4.0), fs=8)

    # right column: per pair
    xr = 10.5
    ax.text(xr, 11.0, "per pair (source, target)", ha="center", fontsize=11, weight="bold")
    ax.text(xr, ys[1], "two prepared shapes", ha="center", va="center", fontsize=10)
    box(xr, ys[2], "combinatorial search", "search/", folder_state("search"))
    box(xr, ys[3], "weighted voting", "voting/", folder_state("voting"))
    box(xr, ys[4], "SA iteration", "refine/", folder_state("refine"))
    box(xr, ys[5], "chain + result", "pipeline/", folder_state("pipeline"))
    arrow((xr, ys[1] - 0.2), (xr, ys[2] + H / 2), "", ok["search"])
    down(xr, ys[2], ys[3], "candidate correspondences", ok["search"])
    down(xr, ys[3], ys[4], "voted candidates (ICD weights)", ok["voting"])
    down(xr, ys[4], ys[5], "matches", ok["refine"])
    arrow((xr, ys[5] - H / 2), (xr, ys[6] + 0.2), "", ok["pipeline"])
    ax.text(xr, ys[6], "result JSON  symcorr.match/1", ha="center", va="center", fontsize=10)
    arrow((xm + W / 2, ys[4]), (xr - W / 2, ys[3] - 0.1), "IC table", ok["voting"], at=(7.95, ys[4] + 0.62))

    ax.text(9.0, 1.5, "front ends: cli/ (symcorr), python/ (import symcorr),\naddon/ (Blender: imports the module; "
            "operators in issue 4)\ncore/: TriangleMesh, exceptions, timings, progress,\nk-d tree, topology;  "
            "shapes/: procedural test shapes", ha="center", va="top", fontsize=9, color="0.2")
    handles = [FancyBboxPatch((0, 0), 1, 1, fc=fc, ec=ec, lw=1.6, ls=ls) for fc, ec, ls in STYLE.values()]
    ax.legend(handles, ["exists (committed)", "in progress (files only in the working tree)",
                        "planned (no files yet)"],
              loc="lower center", bbox_to_anchor=(0.5, -0.01), ncol=3, fontsize=10, frameon=False)
    fig.tight_layout()
    fig.savefig(a.out)


# ---------------------------------------------------------------------------
# Benchmark chart from the markdown table printed by symcorr_bench
# ---------------------------------------------------------------------------

def cmd_bench(a):
    rows = []
    with open(a.table) as f:
        for line in f:
            cells = [c.strip().strip("*") for c in line.strip().strip("|").split("|")]
            if len(cells) == 15 and re.match(r"^\d+$", cells[1]):
                rows.append(cells)
    rows.sort(key=lambda c: int(c[1]))
    faces = np.array([int(c[1]) for c in rows])
    stages = ["validate", "proxy", "decimate", "contract", "map+clean+join", "rest (refine_map)"]
    cols = [6, 7, 8, 9, 10]
    colours = ["#9e9e9e", "#ff9800", "#42a5f5", "#1565c0", "#66bb6a", "#ab47bc"]
    data = np.array([[float(c[i]) for i in cols] for c in rows])
    total = np.array([float(c[11]) for c in rows])
    data = np.concatenate([data, np.maximum(total - data.sum(axis=1), 0)[:, None]], axis=1)
    peak = np.array([float(c[14]) for c in rows])
    fig, (ax, ax2) = plt.subplots(1, 2, figsize=(14, 5.2), dpi=110, gridspec_kw=dict(width_ratios=[3, 1]))
    x = np.arange(len(rows))
    bottom = np.zeros(len(rows))
    for s, k, colr in zip(stages, range(len(stages)), colours):
        ax.bar(x, data[:, k], bottom=bottom, color=colr, label=s, width=0.8)
        bottom += data[:, k]
    names = [f"{c[0]} ({int(c[1]) // 1000}k{', ' + c[2] if c[2] != 'direct' else ''})" for c in rows]
    ax.set_xticks(x)
    ax.set_xticklabels(names, rotation=70, ha="right", fontsize=7)
    ax.axhline(1000, color="#2e7d32", ls="--", lw=1)
    ax.text(-0.5, 1040, "1 s target (20k faces, closed)", color="#2e7d32", fontsize=8)
    ax.axhline(3000, color="#c62828", ls="--", lw=1)
    ax.text(-0.5, 3040, "3 s target (TOSCA cat0, open)", color="#c62828", fontsize=8)
    ax.set_ylabel("wall time (ms, without reading)")
    ax.set_ylim(0, max(3000.0, total.max()) * 1.12)
    ax.set_title("extract_skeleton per stage, meshes sorted by face count", fontsize=10)
    ax.legend(fontsize=8, loc="upper left", bbox_to_anchor=(0.0, 0.86), ncol=3)
    ax2.scatter(faces / 1000, peak, s=14, c="#1565c0")
    ax2.axhline(500, color="#c62828", ls="--", lw=1)
    ax2.text(faces.min() / 1000, 480, "500 MB target", color="#c62828", fontsize=8, va="top")
    ax2.set_ylim(0, 540)
    ax2.set_xlabel("faces (thousands)")
    ax2.set_ylabel("peak resident memory of the run (MB)")
    ax2.set_title("peak memory (read + skeleton + heat)", fontsize=10)
    fig.tight_layout()
    fig.savefig(a.out)


def main():
    ap = argparse.ArgumentParser()
    sub = ap.add_subparsers(dest="cmd", required=True)
    p = sub.add_parser("panels")
    p.add_argument("out")
    p.add_argument("--panel", action="append", required=True)
    p.add_argument("--cols", type=int, default=0)
    p.add_argument("--size", type=float, default=4.2)
    p.add_argument("--suptitle", default="")
    p = sub.add_parser("pipeline")
    p.add_argument("out")
    p = sub.add_parser("bench")
    p.add_argument("table")
    p.add_argument("out")
    a = ap.parse_args()
    {"panels": cmd_panels, "pipeline": cmd_pipeline, "bench": cmd_bench}[a.cmd](a)


if __name__ == "__main__":
    main()
