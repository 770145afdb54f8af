#!/usr/bin/env python3
"""Figures of the correspondence engine, rendered from generated shapes.

usage: PYTHONPATH=build/python python3 docs/engine_figures.py DEMO_DIR OUT_DIR
DEMO_DIR holds quadruped.obj and humanoid.obj from `symcorr demo --out DEMO_DIR`.
Writes OUT_DIR/symmetry_humanoid.png, symmetry_quadruped.png, match_humanoid.png,
canonical_form.png (the oriented canonical form of the orientation test) and distance_profile.png
(the geodesic distance profiles of the vote factor), from generated shapes only.
"""
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import symcorr  # noqa: E402


def draw_skeleton(ax, sk, color_values=None, offset=(0, 0, 0), cmap="viridis"):
    P = np.asarray(sk.positions) + np.asarray(offset)
    for a, b in np.asarray(sk.edges):
        ax.plot(P[[a, b], 0], P[[a, b], 2], c="0.3", lw=1)
    if color_values is not None:
        sc = ax.scatter(P[:, 0], P[:, 2], c=color_values, s=8, cmap=cmap, zorder=3)
        return P, sc
    return P, None


def mesh_points(ax, V, offset=(0, 0, 0)):
    V = V + np.asarray(offset)
    sub = np.random.default_rng(0).choice(len(V), size=min(len(V), 5000), replace=False)
    ax.scatter(V[sub, 0], V[sub, 2], s=0.2, c="0.85", zorder=0)


def symmetry_figure(path, out, title):
    V, F = symcorr.read_mesh(path)
    S = symcorr.prepare((V, F), name=title)
    sk = S.skeleton
    fig, ax = plt.subplots(figsize=(6, 6), dpi=110)
    mesh_points(ax, V)
    P, sc = draw_skeleton(ax, sk, np.asarray(S.node_symmetry_score))
    for path_nodes in S.core_paths:
        ax.plot(P[path_nodes, 0], P[path_nodes, 2], c="red", lw=3, label="core path (symmetry axis)")
    feats = np.asarray(S.feature_nodes)
    for a, b in S.symmetry_pairs:
        pa, pb = P[feats[a]], P[feats[b]]
        ax.plot([pa[0], pb[0]], [pa[2], pb[2]], "--", c="tab:orange", lw=1.5, label="symmetry pair")
    for g in S.symmetry_groups:
        ax.scatter(P[g, 0], P[g, 2], s=60, facecolors="none", edgecolors="tab:purple", label="group similarity")
    h, labels = ax.get_legend_handles_labels()
    uniq = dict(zip(labels, h))
    ax.legend(uniq.values(), uniq.keys(), loc="lower right", fontsize=8)
    fig.colorbar(sc, ax=ax, shrink=0.6, label="junction-span votes")
    ax.set_aspect("equal")
    ax.axis("off")
    ax.set_title(f"{title}: {len(S.core_paths)} axis, {len(S.symmetry_pairs)} pairs, "
                 f"{len(S.symmetry_groups)} groups (front view, x-z)", fontsize=9)
    fig.tight_layout()
    fig.savefig(out)
    plt.close(fig)


def draw_match(ax, V, A, V2, B, result, off):
    """Both shapes side by side (the target shifted by `off`), their skeletons and one link per match."""
    mesh_points(ax, V)
    mesh_points(ax, V2, off)
    PA, _ = draw_skeleton(ax, A.skeleton)
    draw_skeleton(ax, B.skeleton, offset=off)
    sa, sb = np.asarray(A.surface_vertices), np.asarray(B.surface_vertices)
    cmap = plt.get_cmap("tab10")
    for i, (s, t) in enumerate(result["match_pairs"]):
        p, q = V[sa[s]], V2[sb[t]] + off
        ax.plot([p[0], q[0]], [p[2], q[2]], c=cmap(i % 10), lw=1.5)
        ax.scatter([p[0], q[0]], [p[2], q[2]], color=cmap(i % 10), s=25, zorder=4)
    return PA


def match_figure(path, out):
    V, F = symcorr.read_mesh(path)
    # Target: the same shape with the arms lowered would be nicer; here the mirrored copy
    # shifted sideways, so that a left/right flip would show as crossing links.
    V2 = V.copy()
    V2[:, 0] = -V2[:, 0]
    F2 = F[:, [0, 2, 1]]
    A = symcorr.prepare((V, F), name="source")
    B = symcorr.prepare((V2, F2), name="target (mirrored copy)")
    r = symcorr.match(A, B)
    off = np.array([2.2, 0, 0])
    fig, ax = plt.subplots(figsize=(8, 5), dpi=110)
    draw_match(ax, V, A, V2, B, r, off)
    ax.set_aspect("equal")
    ax.axis("off")
    ax.set_title(f"{len(r['matches'])} matches (thesis mode, orientation test on): links join "
                 "each source feature to its target", fontsize=9)
    fig.tight_layout()
    fig.savefig(out)
    plt.close(fig)


def canonical_form_figure(out):
    """Generated quadruped and humanoid with feet, each beside its oriented canonical form and the
    canonical form of its left/right mirror image; colour = the original x (left/right)."""
    fig = plt.figure(figsize=(12, 7.2))
    for row, name in enumerate(("quadruped", "humanoid_feet")):
        V, F = symcorr.make_shape(name, 0.03)
        Vm = V.copy()
        Vm[:, 0 if name == "humanoid_feet" else 1] *= -1  # left/right mirror
        Fm = F[:, [0, 2, 1]].copy()
        side = V[:, 0] if name == "humanoid_feet" else V[:, 1]
        panels = [("input", V, None), ("canonical form", None, symcorr.oriented_canonical_form(V, F)),
                  ("canonical form of the mirror image", None, symcorr.oriented_canonical_form(Vm, Fm))]
        for col, (title, P, cf) in enumerate(panels):
            ax = fig.add_subplot(2, 3, 3 * row + col + 1, projection="3d")
            X = P if P is not None else cf["positions"]
            c = side if col < 2 else -side  # mirror: the same vertex is on the other side
            step = max(1, len(X) // 4000)
            ax.scatter(X[::step, 0], X[::step, 1], X[::step, 2], c=c[::step], cmap="coolwarm", s=2)
            if cf is not None:
                title += "\naxes 1, 2, %d; volume ratio %.2f" % (cf["third_axis"] + 1, cf["volume_ratio"])
            ax.set_title("%s: %s" % (name, title), fontsize=9)
            ax.set_box_aspect(np.ptp(X, axis=0) + 1e-9)
            ax.set_axis_off()
    fig.suptitle("Oriented canonical form. Colour: left/right in space of each vertex in the mesh it comes from. "
                 "The forms of a shape and of its mirror image put each spatial side in the same place\n(the "
                 "frame follows the surface orientation), so a vertex and its mirror copy land on opposite sides "
                 "and the handedness of matched triples flips.", fontsize=10)
    fig.tight_layout()
    fig.savefig(out, dpi=100)
    plt.close(fig)


def distance_profile_figure(path, out):
    """Quadruped's end features with their geodesic distance profiles and the dissimilarity of a
    correspondence turned by 180 degrees (front paws on hind paws, head on tail)."""
    V, F = symcorr.read_mesh(path)
    S = symcorr.prepare((V, F), name="quadruped")
    P = np.asarray(S.distance_profile)
    sv = np.asarray(S.surface_vertices)
    ends = [f for f, n in enumerate(S.feature_nodes) if S.skeleton.kinds[n] == "end"]
    X = V[sv]

    def pick(x, z):  # end feature nearest to a side-view spot (x, z)
        return min(ends, key=lambda f: (X[f, 0] - x) ** 2 + (X[f, 2] - z) ** 2 + 0.5 * X[f, 1] ** 2 * (x != 0))

    front = sorted([f for f in ends if X[f, 0] > 0.2 and X[f, 2] < 0.3], key=lambda f: X[f, 1])
    hind = sorted([f for f in ends if X[f, 0] < -0.2 and X[f, 2] < 0.3], key=lambda f: X[f, 1])
    head, tail = pick(1.1, 1.3), pick(-1.25, 0.5)
    named = [("front paw", front[-1], "tab:blue"), ("front paw (mirror)", front[0], "tab:cyan"),
             ("hind paw", hind[-1], "tab:red"), ("hind paw (mirror)", hind[0], "tab:orange"),
             ("head", head, "tab:green"), ("tail tip", tail, "tab:purple")]
    t = np.linspace(0, 3, P.shape[1])
    fig, axs = plt.subplots(1, 3, figsize=(15, 4.8), gridspec_kw={"width_ratios": [1.1, 1.3, 1]})
    ax = axs[0]
    sub = np.random.default_rng(0).choice(len(V), size=min(len(V), 6000), replace=False)
    ax.scatter(V[sub, 0], V[sub, 1], s=0.2, c="0.85", zorder=0)
    for name, f, c in named:
        ax.scatter(X[f, 0], X[f, 1], s=60, c=c, edgecolor="k", zorder=4, label=name)
    ax.set_aspect("equal")
    ax.set_axis_off()
    ax.set_title("generated quadruped (top view): end features", fontsize=10)
    ax.legend(fontsize=8, loc="lower center", ncol=3, bbox_to_anchor=(0.5, -0.35))
    ax = axs[1]
    keep = t <= 2.0
    for name, f, c in named:
        ax.plot(t[keep], 100 * (P[f] - P[front[-1]])[keep], c=c, lw=2 if "mirror" not in name else 1,
                ls="-" if "mirror" not in name else "--", label=name)
    ax.set_xlabel("t = geodesic distance / its area-weighted mean")
    ax.set_ylabel("F(t) - F_front paw(t)   [% of the area]")
    ax.set_title("distance profiles F, minus the front paw's\n(mirror images coincide; F itself rises from 0 to 1)",
                 fontsize=10)
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    ax = axs[2]
    D = np.abs(P[:, None, :] - P[None, :, :]).mean(axis=2)
    right = [(front[-1], front[-1]), (front[0], front[0]), (hind[-1], hind[-1]), (hind[0], hind[0]),
             (head, head), (tail, tail)]
    turned = [(front[-1], hind[0]), (front[0], hind[-1]), (hind[-1], front[0]), (hind[0], front[-1]),
              (head, tail), (tail, head)]
    labels = ["front paw", "front paw'", "hind paw", "hind paw'", "head", "tail"]
    w = 0.38
    xs = np.arange(len(labels))
    ax.bar(xs - w / 2, [100 * D[a, b] for a, b in right], w, label="right correspondence (identity): 0")
    ax.bar(xs + w / 2, [100 * D[a, b] for a, b in turned], w, label="turned by 180 degrees")
    ax.set_xticks(xs)
    ax.set_xticklabels(labels, fontsize=8, rotation=20)
    mean_turned = np.mean([D[a, b] for a, b in turned])
    ax.set_title("profile dissimilarity x 100 of each pair\nvote factor of the turned candidate:\n"
                 "exp(-%.4f / 0.01) = %.2f, of the right one 1" % (mean_turned, np.exp(-mean_turned / 0.01)), fontsize=10)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out, dpi=100)
    plt.close(fig)


def main():
    demo, out = sys.argv[1], sys.argv[2]
    os.makedirs(out, exist_ok=True)
    symmetry_figure(os.path.join(demo, "humanoid.obj"), os.path.join(out, "symmetry_humanoid.png"), "humanoid")
    symmetry_figure(os.path.join(demo, "quadruped.obj"), os.path.join(out, "symmetry_quadruped.png"), "quadruped")
    match_figure(os.path.join(demo, "humanoid.obj"), os.path.join(out, "match_humanoid.png"))
    canonical_form_figure(os.path.join(out, "canonical_form.png"))
    distance_profile_figure(os.path.join(demo, "quadruped.obj"), os.path.join(out, "distance_profile.png"))


if __name__ == "__main__":
    main()
