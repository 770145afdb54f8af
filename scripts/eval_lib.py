"""Ground truth, geodesic bookkeeping and composite-object builders for scripts/evaluate.py.

Everything here is pure numpy plus ``symcorr.HeatMethodSolver``; the protocol itself
(what counts as correct, evaluable, recalled) is documented in evaluate.py's docstring.
"""
import math
import os
import re

import time

import numpy as np

RHO = 0.1  # landmark-to-feature radius, in units of sqrt(area)
TAU = 0.25  # correctness radius on the target, in units of sqrt(area of the target)


# --------------------------------------------------------------------------- files

def read_ids(path, one_based=False):
    """First integer of every non-empty line (.vts / .pid / BCICP .vts) as 0-based vertex ids."""
    ids = []
    with open(path) as fh:
        for line in fh:
            line = line.strip()
            if not line or line.startswith("#"):
                continue
            ids.append(int(float(line.split()[0])))
    ids = np.asarray(ids, dtype=np.int64)
    return ids - 1 if one_based else ids


def read_sym(path):
    """A .sym.info file: rows of two ids are swap pairs, one id a self-symmetric landmark,
    three or more ids a group of mutually symmetric landmarks (SHREC octopus legs)."""
    pairs, selfs, groups = [], [], []
    with open(path) as fh:
        for line in fh:
            toks = [int(t) for t in line.split()]
            if len(toks) == 2:
                pairs.append(tuple(toks))
            elif len(toks) == 1:
                selfs.append(toks[0])
            elif len(toks) > 2:
                groups.append(toks)
    return pairs, selfs, groups


def sym_permutation(path, n):
    """Landmark permutation k -> k' of a left/right swap (identity for unpaired landmarks)."""
    perm = np.arange(n)
    if path is None:
        return perm
    pairs, _, _ = read_sym(path)
    for a, b in pairs:
        if a < n and b < n:
            perm[a], perm[b] = b, a
    return perm


def shrec_category(mesh_id):
    """SHREC'07 watertight models come in categories of 20: model 381 -> category 20."""
    return (int(mesh_id) - 1) // 20 + 1


def landmark_names(data, lm_rel):
    """Names of the landmarks of a landmark file, or None (BCICP dense rows have none)."""
    base = os.path.basename(lm_rel)
    stem = base.split(".")[0]
    folder = os.path.dirname(os.path.join(data, lm_rel))
    if stem.isdigit():
        info = os.path.join(folder, "c%d.info" % shrec_category(stem))
    else:
        info = os.path.join(folder, re.sub(r"\d+$", "", stem) + ".info")
    if not os.path.exists(info):
        return None
    names = {}
    with open(info) as fh:
        for line in fh:
            m = re.match(r"\s*(\d+)\s*:\s*(.*?)\s*$", line)
            if m:
                names[int(m.group(1))] = m.group(2)
    return [names.get(k, "#%d" % k) for k in range(max(names) + 1)] if names else None


_ABBREV = [
    (r"\(\s*\"right\" is to[^)]*\)", ""), (r"\(left side[^)]*\)", "L"), (r"\(right side\)", "R"),
    (r"\(inside\)", "in"), (r"\(outside\)", "out"), (r"\(upper\)", "up"), (r"\(bottom\)", "low"),
    (r"\(on the back[^)]*\)", "back"), (r"\(upper side\)", "up"), (r"\(bottom side\)", "low"),
    (r"\(middle\)", ""), (r"\bnect\b", "neck"), (r"\bjunction\b", "jn"), (r"\bleft\b", "L"),
    (r"\bright\b", "R"), (r"\bfront\b", "fr"), (r"\bback\b", "bk"), (r"\bouter\b", "out"),
    (r"\binner\b", "in"), (r"\bmiddle finger\b", "finger"), (r"\bto body\b", ""), (r"\bof( the)?\b", ""),
    (r"\bbetween\b", "betw"), (r"\bcenter\b", "ctr"), (r"[,\"()]", ""),
]


def short_name(name, width=40):
    """Compact landmark name: 'inner junction of front left leg to body' -> 'in jn fr L leg'."""
    if name is None:
        return "-"
    for pat, rep in _ABBREV:
        name = re.sub(pat, rep, name)
    name = re.sub(r"\s+", " ", name).strip()
    return name if len(name) <= width else name[: width - 1] + "~"


# --------------------------------------------------------------------------- geometry

def mesh_area(V, F):
    a = V[F[:, 1]] - V[F[:, 0]]
    b = V[F[:, 2]] - V[F[:, 0]]
    return 0.5 * float(np.linalg.norm(np.cross(a, b), axis=1).sum())


def mean_edge(V, F):
    return float(np.linalg.norm(V[F[:, 0]] - V[F[:, 1]], axis=1).mean())


def signed_volume(V, F):
    return float(np.einsum("ij,ij->i", V[F[:, 0]], np.cross(V[F[:, 1]], V[F[:, 2]])).sum() / 6.0)


class MeshData:
    """A mesh with its area and a lazily built heat-method solver; geodesic columns are cached
    per source vertex, so the distances from one feature's surface vertex are solved once."""

    def __init__(self, symcorr, key, V, F):
        self.symcorr = symcorr
        self.key = key
        self.V = np.asarray(V, dtype=float)
        self.F = np.asarray(F, dtype=np.int64)
        self.n = len(self.V)
        self.area = mesh_area(self.V, self.F)
        self.sqrt_area = math.sqrt(self.area)
        self._solver = None
        self._cols = {}
        self.solver_s = 0.0

    def solver(self):
        if self._solver is None:
            import time
            t = time.perf_counter()
            self._solver = self.symcorr.HeatMethodSolver(self.V, self.F)
            self.solver_s = time.perf_counter() - t
        return self._solver

    def dist_from(self, vertices):
        """#V × len(vertices) geodesic distances (column j from vertices[j]); +inf if unreachable."""
        vertices = [int(v) for v in vertices]
        missing = sorted({v for v in vertices if v not in self._cols and 0 <= v < self.n})
        if missing:
            D = np.asarray(self.solver().distances(missing), dtype=float).reshape(self.n, len(missing))
            for j, v in enumerate(missing):
                col = D[:, j].copy()
                col[~np.isfinite(col)] = np.inf
                self._cols[v] = col
        out = np.full((self.n, len(vertices)), np.inf)
        for j, v in enumerate(vertices):
            if v in self._cols:
                out[:, j] = self._cols[v]
        return out


# --------------------------------------------------------------------------- ground truth

class GroundTruth:
    """Ground truth of one (source, target) pair.

    ``LS[k]`` / ``LT[k]``: source / target vertex of landmark row k.
    ``strict_lm[k]``: target vertices that count as the image of landmark k (one vertex, or for
    the octopus all landmarks of the same type); ``swap_lm[k]``: the image under the left/right
    swap (the target landmark k' paired with k in sym.info); ``flip_lm[k]``: the union of both.
    ``form == "index"`` additionally uses vertex i <-> vertex i for precision.
    """

    def __init__(self, form, LS, LT, strict_lm, swap_lm, names_S=None, names_T=None, octo=None, desc=""):
        self.form = form
        self.LS = np.asarray(LS, dtype=np.int64)
        self.LT = np.asarray(LT, dtype=np.int64)
        self.strict_lm = [np.asarray(x, dtype=np.int64) for x in strict_lm]
        self.swap_lm = [np.asarray(x, dtype=np.int64) for x in swap_lm]
        self.flip_lm = [np.concatenate([a, b]) for a, b in zip(self.strict_lm, self.swap_lm)]
        self.names_S = names_S
        self.names_T = names_T
        self.octo = octo  # {"legs": [(junction, tip) per leg], "fixed": [...]} for the consistent-rotation figure
        self.desc = desc

    def name_S(self, k):
        if k is None:
            return None
        return self.names_S[k] if self.names_S and k < len(self.names_S) else "lm%d" % k

    def name_T(self, k):
        if k is None:
            return None
        return self.names_T[k] if self.names_T and k < len(self.names_T) else "lm%d" % k


def build_ground_truth(data, spec, src_rel, tgt_rel, n_src, n_tgt):
    """Parse the fourth pairs.tsv column ("index LA LB SYM", "landmarks LA LB SYM", "octopus LA LB",
    "dense VA VB") into a GroundTruth. Raises ValueError on inconsistent files."""
    toks = spec.split()
    form = toks[0]
    J = lambda p: os.path.join(data, p)  # noqa: E731
    if form in ("index", "landmarks"):
        la, lb = toks[1], toks[2]
        sym = toks[3] if len(toks) > 3 else None
        LS, LT = read_ids(J(la)), read_ids(J(lb))
        if len(LS) != len(LT):
            raise ValueError("landmark files %s and %s differ in length" % (la, lb))
        if form == "index" and n_src != n_tgt:
            raise ValueError("index ground truth needs equal vertex counts (%d vs %d)" % (n_src, n_tgt))
        perm = sym_permutation(J(sym) if sym else None, len(LS))
        strict = [[LT[k]] for k in range(len(LS))]
        swap = [[LT[perm[k]]] for k in range(len(LS))]
        gt = GroundTruth(form, LS, LT, strict, swap, landmark_names(data, la), landmark_names(data, lb),
                         desc="%s %s<->%s sym %s" % (form, la, lb, sym))
    elif form == "octopus":
        la, lb = toks[1], toks[2]
        LS, LT = read_ids(J(la)), read_ids(J(lb))
        if len(LS) != len(LT):
            raise ValueError("landmark files %s and %s differ in length" % (la, lb))
        cat = shrec_category(os.path.basename(la).split(".")[0])
        sym_path = os.path.join(os.path.dirname(J(la)), "%d.sym.info" % cat)
        _, selfs, groups = read_sym(sym_path)
        names_S = landmark_names(data, la)
        if len(groups) != 2 or len(groups[0]) != len(groups[1]):
            raise ValueError("%s: expected two leg rows of equal length" % sym_path)
        # Which row holds the junctions and which the tips: from the landmark names (c7.info).
        if names_S:
            for g, word in ((groups[0], "junction"), (groups[1], "tip")):
                if not all(word in names_S[k] for k in g):
                    raise ValueError("%s: leg row %s is not all '%s' landmarks" % (sym_path, g, word))
        cls = {k: [k] for k in range(len(LS))}
        for g in groups:
            for k in g:
                cls[k] = list(g)
        strict = [[LT[j] for j in cls[k]] for k in range(len(LS))]
        legs = list(zip(groups[0], groups[1]))  # leg i: (junction, tip), numbered counter-clockwise
        gt = GroundTruth(form, LS, LT, strict, strict, names_S, landmark_names(data, lb),
                         octo={"legs": legs, "fixed": selfs},
                         desc="octopus %s<->%s, legs up to rotation (%s)" % (la, lb, os.path.basename(sym_path)))
    elif form == "dense":
        va, vb = toks[1], toks[2]
        LS, LT = read_ids(J(va), one_based=True), read_ids(J(vb), one_based=True)
        symb = J(vb).replace(".vts", ".sym.vts")
        LTs = read_ids(symb, one_based=True) if os.path.exists(symb) else LT
        strict = [[LT[k]] for k in range(len(LS))]
        swap = [[LTs[k]] for k in range(len(LS))]
        gt = GroundTruth(form, LS, LT, strict, swap, desc="dense %s<->%s (flip: %s)" % (va, vb, os.path.basename(symb)))
    else:
        raise ValueError("unknown ground-truth form %r" % form)
    for arr, n, what in ((gt.LS, n_src, src_rel), (gt.LT, n_tgt, tgt_rel)):
        if len(arr) and (arr.min() < 0 or arr.max() >= n):
            raise ValueError("landmark vertex id out of range for %s" % what)
    return gt


def octopus_dihedral_maps(octo, n_lm):
    """The 16 maps of the octopus leg numbering (8 rotations, 8 reflections) as landmark permutations."""
    legs = octo["legs"]
    m = len(legs)
    maps = []
    for refl in (False, True):
        for r in range(m):
            perm = np.arange(n_lm)
            for i, (jn, tp) in enumerate(legs):
                t = (r - i) % m if refl else (i + r) % m
                perm[jn], perm[tp] = legs[t][0], legs[t][1]
            maps.append((refl, r, perm))
    return maps


def evaluate(gt, matches, src_feats, tgt_feats, S, T, human_n=None, rho=RHO, tau=TAU):
    """Score one match result.

    S, T: MeshData of the (plain) source and the target. ``src_feats`` / ``tgt_feats``: the
    feature_nodes lists of the result. ``human_n``: for composites, source vertices >= human_n
    belong to the props (or the second copy) and are not on S.
    """
    rS, rT = rho * S.sqrt_area, rho * T.sqrt_area
    tT = tau * T.sqrt_area
    src_by_id = {f["id"]: f for f in src_feats}
    tgt_by_id = {f["id"]: f for f in tgt_feats}
    limit = S.n if human_n is None else human_n
    warnings = []

    src_sv = {f["id"]: int(f["surface_vertex"]) for f in src_feats}
    tgt_sv = {f["id"]: int(f["surface_vertex"]) for f in tgt_feats}
    on_human = {i: 0 <= v < limit for i, v in src_sv.items()}
    bad_t = [i for i, v in tgt_sv.items() if not 0 <= v < T.n]
    if bad_t:
        warnings.append("target surface_vertex out of range for features %s" % bad_t)
    if human_n is None:
        bad_s = [i for i, v in src_sv.items() if not 0 <= v < S.n]
        if bad_s:
            warnings.append("source surface_vertex out of range for features %s" % bad_s)

    s_ids = [i for i in sorted(src_sv) if on_human[i]]
    t_ids = [i for i in sorted(tgt_sv) if 0 <= tgt_sv[i] < T.n]
    DS = S.dist_from([src_sv[i] for i in s_ids])  # #V_S × |s_ids|
    DT = T.dist_from([tgt_sv[i] for i in t_ids])
    s_col = {i: j for j, i in enumerate(s_ids)}
    t_col = {i: j for j, i in enumerate(t_ids)}
    nL = len(gt.LS)
    # landmark k <-> feature distances
    dSL = DS[gt.LS, :] if len(s_ids) else np.full((nL, 0), np.inf)  # nL × |s_ids|

    def nearest_src_landmark(fid):
        if fid not in s_col or nL == 0:
            return None, math.inf
        col = dSL[:, s_col[fid]]
        k = int(np.argmin(col))
        return k, float(col[k])

    def tdist(vertices, gid):
        """Geodesic distance on T from target feature gid to the nearest of `vertices`."""
        if gid not in t_col or len(vertices) == 0:
            return math.inf
        return float(DT[np.asarray(vertices, dtype=np.int64), t_col[gid]].min())

    def nearest_tgt_landmark(gid):
        if gid not in t_col or len(gt.LT) == 0:
            return None, math.inf
        col = DT[gt.LT, t_col[gid]]
        k = int(np.argmin(col))
        return k, float(col[k])

    details = []
    n_eval = n_strict = n_flip = n_unevaluable = n_off = 0
    for m in matches:
        f, g = m["source"], m["target"]
        d = {"source": f, "target": g, "score": m.get("score"),
             "source_kind": src_by_id.get(f, {}).get("kind"), "target_kind": tgt_by_id.get(g, {}).get("kind"),
             "source_vertex": src_sv.get(f), "target_vertex": tgt_sv.get(g)}
        kt, dkt = nearest_tgt_landmark(g)
        d["target_nearest_landmark"] = gt.name_T(kt)
        d["target_nearest_landmark_dist"] = dkt / T.sqrt_area if kt is not None else None
        if not on_human.get(f, False):
            if human_n is not None and src_sv.get(f, -1) >= human_n:
                d["verdict"] = "prop"
                n_off += 1
            else:
                d["verdict"] = "unevaluable"
                n_unevaluable += 1
            details.append(d)
            continue
        k, dk = nearest_src_landmark(f)
        near = k is not None and dk <= rS
        d["source_landmark"] = gt.name_S(k) if near else None
        d["source_landmark_dist"] = dk / S.sqrt_area if k is not None else None
        if gt.form == "index":
            e_strict = tdist([src_sv[f]], g)
        elif near:
            e_strict = tdist(gt.strict_lm[k], g)
        else:
            d["verdict"] = "unevaluable"
            n_unevaluable += 1
            details.append(d)
            continue
        e_flip = min(e_strict, tdist(gt.swap_lm[k], g)) if near else e_strict
        d["error"] = e_strict / T.sqrt_area
        d["error_flip"] = e_flip / T.sqrt_area
        n_eval += 1
        if e_strict <= tT:
            d["verdict"] = "correct"
            n_strict += 1
            n_flip += 1
        elif e_flip <= tT:
            d["verdict"] = "flip"
            n_flip += 1
        else:
            d["verdict"] = "wrong"
        details.append(d)

    # ---- recall: landmarks near a feature on both shapes
    s_near = (dSL <= rS) if len(s_ids) else np.zeros((nL, 0), bool)  # nL × |s_ids|
    recoverable, rec_strict, rec_flip = [], [], []
    human_matches = [(m["source"], m["target"]) for m in matches if on_human.get(m["source"], False)]
    for k in range(nL):
        if not s_near[k].any():
            continue
        tgt_close = any(tdist(gt.strict_lm[k], g) <= rT for g in t_ids)
        if not tgt_close:
            continue
        recoverable.append(k)
        ok_s = ok_f = False
        for f, g in human_matches:
            if f in s_col and s_near[k, s_col[f]]:
                if tdist(gt.strict_lm[k], g) <= tT:
                    ok_s = True
                if tdist(gt.flip_lm[k], g) <= tT:
                    ok_f = True
        if ok_s:
            rec_strict.append(k)
        if ok_f:
            rec_flip.append(k)

    out = {
        "matches": len(matches),
        "human_part_matches": len(matches) - n_off,
        "evaluable": n_eval,
        "unevaluable": n_unevaluable,
        "prop_matches": n_off,
        "correct_strict": n_strict,
        "correct_flip": n_flip,
        "precision_strict": n_strict / n_eval if n_eval else None,
        "precision_flip": n_flip / n_eval if n_eval else None,
        "recoverable_landmarks": len(recoverable),
        "recalled_strict": len(rec_strict),
        "recalled_flip": len(rec_flip),
        "recall_strict": len(rec_strict) / len(recoverable) if recoverable else None,
        "recall_flip": len(rec_flip) / len(recoverable) if recoverable else None,
        "details": details,
        "warnings": warnings,
    }
    if human_n is not None:
        denom = n_eval + n_off
        out["precision_strict_with_props"] = n_strict / denom if denom else None
    if gt.octo is not None:
        # Extra, stricter octopus figure: one rotation (or reflection) of the leg numbering for all matches.
        best = {False: (-1, None), True: (-1, None)}
        for refl, r, perm in octopus_dihedral_maps(gt.octo, nL):
            c = 0
            for d in details:
                if d.get("verdict") in ("correct", "flip", "wrong"):
                    f = d["source"]
                    k, dk = nearest_src_landmark(f)
                    if tdist([gt.LT[perm[k]]], d["target"]) <= tT:
                        c += 1
            if c > best[refl][0]:
                best[refl] = (c, r)
        c_rot, r_rot = best[False]
        c_any = max(best[False][0], best[True][0])
        out["octopus_consistent"] = {
            "best_rotation": r_rot, "correct_rotation": c_rot, "correct_rotation_or_reflection": c_any,
            "precision_rotation": c_rot / n_eval if n_eval else None,
            "precision_rotation_or_reflection": c_any / n_eval if n_eval else None,
        }
    return out


def landmark_coverage(gt_names, L, feats, M, limit=None, rho=RHO):
    """Which landmarks L of mesh M lie within rho·sqrt(area) of a feature surface vertex."""
    limit = M.n if limit is None else limit
    svs = [int(f["surface_vertex"]) for f in feats if 0 <= int(f["surface_vertex"]) < limit]
    if not svs:
        return [], list(range(len(L)))
    D = M.dist_from(svs)[np.asarray(L, dtype=np.int64), :]
    near = (D <= rho * M.sqrt_area).any(axis=1)
    return [k for k in range(len(L)) if near[k]], [k for k in range(len(L)) if not near[k]]


def feature_sanity(feats, M, vertex_count=None, n_total=None):
    """Harness-side checks of a feature list: out-of-range or duplicated surface vertices and
    surface vertices far (Euclidean) from their node position. ``n_total``: vertex count of the
    matched mesh when it is a composite whose first M.n vertices are M."""
    limit = M.n
    n_total = M.n if n_total is None else n_total
    issues = []
    svs = [int(f["surface_vertex"]) for f in feats]
    if vertex_count is not None and vertex_count != n_total:
        issues.append("result vertex_count %d != mesh vertex count %d" % (vertex_count, n_total))
    bad = [f["id"] for f in feats if not 0 <= int(f["surface_vertex"]) < n_total]
    if bad:
        issues.append("surface_vertex out of range: features %s" % bad)
    if n_total != M.n:
        off = [f["id"] for f in feats if M.n <= int(f["surface_vertex"]) < n_total]
        issues.append("%d of %d features off the human part (props / 2nd copy): %s" % (len(off), len(feats), off))
    odd = ["%d(%s)" % (f["id"], f.get("kind")) for f in feats if f.get("kind") not in ("end", "junction")]
    if odd:
        issues.append("feature nodes neither end nor junction: %s" % ", ".join(odd))
    seen = {}
    for f, v in zip(feats, svs):
        seen.setdefault(v, []).append(f["id"])
    dups = [ids for ids in seen.values() if len(ids) > 1]
    if dups:
        issues.append("features sharing a surface vertex: %s" % dups)
    far = []
    for f in feats:
        v = int(f["surface_vertex"])
        if 0 <= v < limit:
            dist = float(np.linalg.norm(np.asarray(f["position"]) - M.V[v])) / M.sqrt_area
            if dist > 0.15:
                far.append("%d(%s) %.2f" % (f["id"], f["kind"], dist))
    if far:
        issues.append("surface vertex > 0.15·sqrt(A) from its node: %s" % ", ".join(far))
    return issues


def landmark_chirality(V, L, names):
    """(scheme, sign of (right - left) · (up × forward)) from the landmarks of the human (36) or
    quadruped (21) scheme; None for other schemes. Equal signs on every mesh of a
    scheme mean consistent left/right labels and no mirrored mesh (else strict precision would be
    unreachable)."""
    if not names:
        return None
    P = V[np.asarray(L, dtype=np.int64)]
    if len(P) == 36 and "toe in right leg" in names[0]:
        lat, up, fwd = P[17] - P[18], P[33] - P[10], P[29] - P[24]  # shoulders R-L, head-crotch, nose-back of head
        scheme = "human-36"
    elif len(P) == 21 and "tip of head" in names[0]:
        lat, up, fwd = P[10] - P[4], P[12] - P[14], P[0] - P[13]  # front legs R-L, back-belly, mouth-tail
        scheme = "quadruped-21"
    else:
        return None
    t = float(lat @ np.cross(up, fwd))
    return scheme, int(np.sign(t))


# --------------------------------------------------------------------------- composites

def _unit(v):
    n = np.linalg.norm(v)
    return v / n if n > 0 else v


def _orient_convex(V, F, inside):
    """Orient the triangles of a convex closed mesh outward (normal points away from `inside`)."""
    a, b, c = V[F[:, 0]], V[F[:, 1]], V[F[:, 2]]
    n = np.cross(b - a, c - a)
    s = np.einsum("ij,ij->i", n, (a + b + c) / 3.0 - inside)
    F = F.copy()
    F[s < 0] = F[s < 0][:, [0, 2, 1]]
    return F


def capsule(p0, p1, radius, edge):
    """Closed capsule (cylinder with hemispherical caps) whose axis runs from p0 to p1."""
    p0, p1 = np.asarray(p0, float), np.asarray(p1, float)
    axis = p1 - p0
    L = float(np.linalg.norm(axis))
    z = _unit(axis)
    x = _unit(np.cross(z, [1.0, 0, 0] if abs(z[0]) < 0.9 else [0, 1.0, 0]))
    y = np.cross(z, x)
    n_around = max(12, int(math.ceil(2 * math.pi * radius / edge)))
    n_cap = max(3, int(math.ceil(0.5 * math.pi * radius / edge)))
    body = max(0.0, L - 2 * radius)
    n_len = max(1, int(math.ceil(body / edge)))
    rings = []  # (height along axis from p0, ring radius)
    for i in range(1, n_cap + 1):  # bottom cap, from near the pole to the equator
        t = -0.5 * math.pi + 0.5 * math.pi * i / n_cap
        rings.append((radius + radius * math.sin(t), radius * math.cos(t)))
    for i in range(1, n_len):
        rings.append((radius + body * i / n_len, radius))
    for i in range(0, n_cap):  # top cap, from the equator towards the pole
        t = 0.5 * math.pi * i / n_cap
        rings.append((radius + body + radius * math.sin(t), radius * math.cos(t)))
    verts = [p0]  # bottom pole (the capsule's end point p0)
    ang = np.linspace(0, 2 * math.pi, n_around, endpoint=False)
    for h, r in rings:
        for a in ang:
            verts.append(p0 + z * h + r * (math.cos(a) * x + math.sin(a) * y))
    verts.append(p0 + z * (body + 2 * radius))
    V = np.asarray(verts)
    faces = []
    nr = len(rings)
    ring = lambda i, j: 1 + i * n_around + (j % n_around)  # noqa: E731
    for j in range(n_around):
        faces.append((0, ring(0, j + 1), ring(0, j)))
        top = len(V) - 1
        faces.append((top, ring(nr - 1, j), ring(nr - 1, j + 1)))
    for i in range(nr - 1):
        for j in range(n_around):
            a, b, c, d = ring(i, j), ring(i, j + 1), ring(i + 1, j + 1), ring(i + 1, j)
            faces.append((a, b, c))
            faces.append((a, c, d))
    F = np.asarray(faces, dtype=np.int64)
    return V, _orient_convex(V, F, 0.5 * (p0 + V[-1]))


def box(center, axes, half, edge):
    """Closed box with a regular triangle grid on every face; axes: 3 orthonormal rows."""
    axes = np.asarray(axes, float)
    half = np.asarray(half, float)
    n = [max(1, int(math.ceil(2 * h / edge))) for h in half]
    index = {}
    verts = []

    def vid(i, j, k):
        key = (i, j, k)
        if key not in index:
            u = np.array([i / n[0], j / n[1], k / n[2]]) * 2 - 1
            index[key] = len(verts)
            verts.append(center + (u * half) @ axes)
        return index[key]

    faces = []
    for ax in range(3):
        o1, o2 = [a for a in range(3) if a != ax]
        for side in (0, n[ax]):
            for a in range(n[o1]):
                for b in range(n[o2]):
                    q = []
                    for da, db in ((0, 0), (1, 0), (1, 1), (0, 1)):
                        c = [0, 0, 0]
                        c[ax], c[o1], c[o2] = side, a + da, b + db
                        q.append(vid(*c))
                    faces.append((q[0], q[1], q[2]))
                    faces.append((q[0], q[2], q[3]))
    V = np.asarray(verts)
    F = np.asarray(faces, dtype=np.int64)
    return V, _orient_convex(V, F, np.asarray(center, float))


def human_frame(V, L):
    """Body frame from the 36-landmark human scheme (TOSCA/SHREC c1): up, lateral, forward, height."""
    P = V[L]
    feet = P[[0, 1, 2, 3]].mean(axis=0)
    up_v = P[33] - feet
    H = float(np.linalg.norm(up_v))
    up = _unit(up_v)
    lat = P[18] - P[17]  # shoulder right -> left
    lat = _unit(lat - up * (lat @ up))
    fwd = np.cross(up, lat)
    return up, lat, fwd, H


def merge(*parts):
    Vs, Fs, off = [], [], 0
    for V, F in parts:
        Vs.append(np.asarray(V, float))
        Fs.append(np.asarray(F, np.int64) + off)
        off += len(V)
    return np.concatenate(Vs), np.concatenate(Fs).astype(np.int32)


def stick_and_block(V, F, L):
    """The human plus a stick (capsule, length H/2) through the right hand and a box under the feet."""
    up, lat, fwd, H = human_frame(V, L)
    e = mean_edge(V, F)
    P = V[L]
    tip, elbow = P[11], P[13]
    forearm = _unit(tip - elbow)
    grip = tip - 0.12 * np.linalg.norm(tip - elbow) * forearm  # inside the fingers / palm
    d = fwd - forearm * (fwd @ forearm)
    d = _unit(d) if np.linalg.norm(d) > 1e-6 else _unit(np.cross(forearm, up))
    length, radius = 0.5 * H, 0.018 * H
    s0 = grip - 0.3 * length * d
    s1 = grip + 0.7 * length * d
    Vs, Fs = capsule(s0, s1, radius, max(1.5 * e, radius / 3))
    # block: top face 0.012·H above the lowest vertex near the feet, so the soles sink into it
    foot = P[[0, 1, 2, 3]]
    near_feet = np.min(np.linalg.norm(V[:, None, :] - foot[None, :, :], axis=2), axis=1) < 0.12 * H
    h_min = float((V[near_feet] @ up).min())
    top = h_min + 0.012 * H
    thick = 0.06 * H
    c_lat = foot @ lat
    c_fwd = foot @ fwd
    half = np.array([0.5 * (c_lat.max() - c_lat.min()) + 0.08 * H,
                     0.5 * (c_fwd.max() - c_fwd.min()) + 0.08 * H, 0.5 * thick])
    center = lat * c_lat.mean() + fwd * c_fwd.mean() + up * (top - 0.5 * thick)
    Vb, Fb = box(center, np.stack([lat, fwd, up]), half, max(2.0 * e, float(half.max()) / 30))
    Vc, Fc = merge((V, F), (Vs, Fs), (Vb, Fb))
    info = {"human_vertices": len(V), "stick_vertices": len(Vs), "block_vertices": len(Vb),
            "stick": {"from": s0.tolist(), "to": s1.tolist(), "radius": radius},
            "block": {"center": center.tolist(), "half_extents": half.tolist()}, "height": H}
    return Vc, Fc, info


def two_humans(V, F, L):
    """Two copies of the human; the second translated sideways so that its left hand sinks into the
    first copy's right hand (middle-finger tips 0.03·H past each other)."""
    _, _, _, H = human_frame(V, L)
    P = V[L]
    t = P[11] - P[12]  # left fingertip of copy 2 onto the right fingertip of copy 1
    t = t - 0.03 * H * _unit(t)
    Vc, Fc = merge((V, F), (V + t, F))
    return Vc, Fc, {"human_vertices": len(V), "translation": t.tolist(), "height": H}


# --------------------------------------------------------------------------- dense map

def dense_map_accuracy(symcorr, gt, result, S, T, rows=200, tau=TAU, dense_options=None, references=False):
    """The dense maps of a result scored like the Princeton protocol on ``rows`` ground-truth
    points spread evenly over the ground truth (every (n/rows)-th vertex of an ``index`` pair,
    every (k/rows)-th row of a ``dense`` pair): the landmark map (``symcorr.landmark_maps`` from
    the matched features' surface vertices, source → target) and the refined surface map
    (``symcorr.dense_map``; a point's error is the barycentric mix of its face corners' geodesic
    errors). For each: the share within tau·sqrt(A_T) (geodesic on the target), within 0.1, its
    mean error in sqrt(A_T) units and, for ``dense`` pairs, the share within tau of the truth or of
    its left/right swap. None when fewer than three matches.

    With ``references``, the same scores for two maps that do not use the match (under
    ``"references"``, with every point's error under ``"curves"`` for the cumulative plot): pyFM +
    ZoomOut (``pyfm_reference_map``) and the nearest vertex after aligning the bounding boxes (what
    Blender's Data Transfer does with overlapping objects)."""
    sv = {f["id"]: int(f["surface_vertex"]) for f in result["source"]["feature_nodes"]}
    tv = {f["id"]: int(f["surface_vertex"]) for f in result["target"]["feature_nodes"]}
    pairs = [(sv[m["source"]], tv[m["target"]]) for m in result["matches"]]
    if len({p for p in pairs}) < 3:
        return None
    FS, FT = S.F.astype(np.int32), T.F.astype(np.int32)
    _, to_target = symcorr.landmark_maps(S.V, FS, T.V, FT, pairs)
    to_target = np.asarray(to_target, dtype=np.int64)
    t0 = time.perf_counter()
    refined = symcorr.dense_map(S.V, FS, T.V, FT, pairs, **(dense_options or {}))
    refined_s = time.perf_counter() - t0
    if gt.form == "index":
        src = np.unique(np.linspace(0, S.n - 1, rows).astype(np.int64))
        truth, swap = src, None
    else:
        k = np.unique(np.linspace(0, len(gt.LS) - 1, rows).astype(np.int64))
        src = gt.LS[k]
        truth = np.array([gt.strict_lm[i][0] for i in k], dtype=np.int64)
        swap = np.array([gt.swap_lm[i][0] for i in k], dtype=np.int64)
    solver = T.solver()
    cols = np.arange(len(truth))
    face = np.asarray(refined["to_target"]["face"], dtype=np.int64)[src]
    bary = np.asarray(refined["to_target"]["barycentric"], dtype=float)[src]
    corners = FT[face]

    def errors(D):
        lm = D[to_target[src], cols] / T.sqrt_area
        rf = (D[corners, cols[:, None]] * bary).sum(axis=1) / T.sqrt_area
        return lm, rf

    D = np.asarray(solver.distances([int(v) for v in truth]), dtype=float).reshape(T.n, len(truth))
    err, rerr = errors(D)
    out = {"points": int(len(truth)), "within": float(np.mean(err <= tau)), "mean_error": float(np.mean(err)),
           "within_01": float(np.mean(err <= 0.1)),
           "refined_within": float(np.mean(rerr <= tau)), "refined_within_01": float(np.mean(rerr <= 0.1)),
           "refined_mean_error": float(np.mean(rerr)), "refined_s": refined_s,
           "refined_timings_ms": {k: float(v) for k, v in refined["timings_ms"].items()}}
    Ds = None
    if swap is not None:
        Ds = np.asarray(solver.distances([int(v) for v in swap]), dtype=float).reshape(T.n, len(swap))
        es, res = errors(Ds)
        out["within_flip"] = float(np.mean(np.minimum(err, es) <= tau))
        out["refined_within_flip"] = float(np.mean(np.minimum(rerr, res) <= tau))
    if references:
        out["curves"] = {"landmark": err.round(4).tolist(), "refined": rerr.round(4).tolist()}
        out["references"] = {}
        maps = {"nearest": (bbox_nearest_map(S.V, T.V), 0.0)}
        pyfm = pyfm_reference_map(S.V, S.F, T.V, T.F)
        if pyfm is not None:
            maps["pyfm"] = pyfm
        for name, (to_t, seconds) in maps.items():
            e = D[to_t[src], cols] / T.sqrt_area
            ref = {"within": float(np.mean(e <= tau)), "within_01": float(np.mean(e <= 0.1)),
                   "mean_error": float(np.mean(e)), "seconds": seconds}
            if Ds is not None:
                ref["within_flip"] = float(np.mean(np.minimum(e, Ds[to_t[src], cols] / T.sqrt_area) <= tau))
            out["references"][name] = ref
            out["curves"][name] = e.round(4).tolist()
    return out


def bbox_nearest_map(VS, VT):
    """For every source vertex the nearest target vertex once the source's bounding box is scaled
    and moved onto the target's (per axis): Blender's Data Transfer "nearest vertex" on two
    overlapping objects."""
    from scipy.spatial import cKDTree

    lo_s, hi_s, lo_t, hi_t = VS.min(axis=0), VS.max(axis=0), VT.min(axis=0), VT.max(axis=0)
    moved = lo_t + (VS - lo_s) * (hi_t - lo_t) / np.maximum(hi_s - lo_s, 1e-300)
    return cKDTree(VT).query(moved)[1].astype(np.int64)


def pyfm_reference_map(VS, FS, VT, FT):
    """pyFM + ZoomOut (scripts/pyfm_map.py) in build/venv-bench: (source → target vertex ids,
    seconds), or None when that environment is missing (scripts/setup.sh makes it)."""
    import subprocess
    import tempfile

    here = os.path.dirname(os.path.abspath(__file__))
    python = os.path.join(os.path.dirname(here), "build", "venv-bench", "bin", "python")
    if not os.path.exists(python):
        return None
    with tempfile.TemporaryDirectory(prefix="symcorr-pyfm-") as tmp:
        src, dst = os.path.join(tmp, "in.npz"), os.path.join(tmp, "out.npz")
        np.savez(src, VS=VS, FS=FS.astype(np.int64), VT=VT, FT=FT.astype(np.int64))
        subprocess.run([python, os.path.join(here, "pyfm_map.py"), src, dst], check=True,
                       stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        d = np.load(dst)
        return np.asarray(d["to_target"], dtype=np.int64), float(d["seconds"])


def partial_map_accuracy(symcorr, result, PS, PT, VC, FC, T, figure, dense_options=None):
    """The dense map of a composite's match restricted to the matched regions
    (``symcorr.matched_regions``): the share of the figure's vertices (``figure``: bool per
    composite vertex) that get an image, and of the other vertices (props, the second figure) that
    get none. None when fewer than three matches."""
    sv = {f["id"]: int(f["surface_vertex"]) for f in result["source"]["feature_nodes"]}
    tv = {f["id"]: int(f["surface_vertex"]) for f in result["target"]["feature_nodes"]}
    pairs = [(sv[m["source"]], tv[m["target"]]) for m in result["matches"]]
    if len(set(pairs)) < 3:
        return None
    rs, rt = symcorr.matched_regions(PS, PT, [(m["source"], m["target"]) for m in result["matches"]])
    d = symcorr.dense_map(VC, FC.astype(np.int32), T.V, T.F.astype(np.int32), pairs, source_region=rs,
                          target_region=rt, **(dense_options or {}))
    mapped = np.asarray(d["to_target"]["face"]) >= 0
    figure = np.asarray(figure, dtype=bool)
    return {"figure_mapped": float(np.mean(mapped[figure])), "others_unmapped": float(np.mean(~mapped[~figure])),
            "figure_region": float(np.mean(np.asarray(rs)[figure])),
            "others_outside_region": float(np.mean(~np.asarray(rs)[~figure]))}
