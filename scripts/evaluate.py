#!/usr/bin/env python3
"""Evaluation harness of the correspondence engine (issue 3): both modes on the shared benchmark data.

Run from the repository root (the data are read in place from ../shared/data, never copied):

    PYTHONPATH=build/python /usr/bin/python3 scripts/evaluate.py --quick
    PYTHONPATH=build/python /usr/bin/python3 scripts/evaluate.py --out-md /tmp/eval.md --out-json /tmp/eval.json
    PYTHONPATH=build/python /usr/bin/python3 scripts/evaluate.py --self-check
    ... --rho 0.15          # sensitivity of "evaluable"/recall to the landmark radius (default 0.1)
    ... --categories dense  # the BCICP FAUST / TOSCA non-isometric rows

Pairs
-----
Read from ``<data>/pairs.tsv`` (category, source, target, ground-truth column). Default categories:
``tosca-intra``, ``quadruped-cross``, ``human-cross``, ``shrec-*`` and the harness's composites
``composite-*``; the BCICP "dense" rows (``faust``, ``tosca-noniso``) only when asked
(``--categories faust,tosca-noniso`` or ``dense`` or ``all``). The issue's cross-class humans
(david0, michael0, victoria0, gorilla1) are completed to all six combinations: the three not in
pairs.tsv are added (marked "+") with the landmark files of the same meshes in pairs.tsv.
Each SHREC'07 category is completed the same way to every pair of its meshes (source = the lower
number: human 1-4, ant 81-84, ..., six pairs each; ``--listed-pairs`` keeps only the two of
pairs.tsv). Two pairs per category are too few to tell a method from luck: the completion showed
SHREC human 1 -> 4 matched as its mirror image while every listed pair was right.
Every mesh is prepared once per mode (``symcorr.prepare``) and reused by all its pairs; every
(pair, mode) is matched with ``symcorr.match(P, Q, mode=..., orientation=True)``.

Ground truth (all distances are heat-method geodesics, ``symcorr.HeatMethodSolver``)
------------------------------------------------------------------------------------
Let s be the source feature's ``surface_vertex`` and t the matched target feature's, A_S and A_T
the surface areas, and "landmark of s" the landmark row k whose source vertex is geodesically
nearest to s (on the source), if it lies within 0.1·sqrt(A_S); otherwise s has no landmark.

* ``index`` rows (TOSCA same class): the image of s is target vertex s. Every match is evaluable.
  Flip image: the target landmark k' paired with the landmark k of s in ``<class>.sym.info``
  (only when s has a landmark).
* ``landmarks`` rows: the image of s is target landmark k (row k <-> row k; .pid/.vts first
  integer = 0-based vertex id; TOSCA quadrupeds and SHREC fourlegs share one 21-landmark scheme,
  humans one 36-landmark scheme). If s has no landmark the match is *unevaluable*: counted and
  reported, left out of precision. Flip image: target landmark k' (sym.info swap pair of k).
* ``octopus`` rows (SHREC 121-124): the two leg rows of ``corrs/7.sym.info`` are the leg
  junctions (1,3,...,15) and the leg tips (2,4,...,16) — checked against the names of
  ``corrs/c7.info`` — and 0 / 17 are the body centre top / bottom. Since the legs are numbered
  counter-clockwise from an arbitrary leg, the ground truth is known only up to the octopus's
  rotation (and reflection): a match whose source landmark is a leg junction (tip) is correct
  when t is near ANY leg junction (tip) of the target; the centres must go to the same centre.
  Strict = flip-allowed for the octopus. The JSON (and the table's note) also gives a stricter
  figure: the best single rotation of the leg numbering applied to all matches at once (and the
  best rotation-or-reflection).
* ``dense`` rows (BCICP, 1-based): like ``landmarks`` with every row a landmark; flip image from
  ``<target>.sym.vts``.

A match is correct ("strict") when the geodesic distance on the target from t to the image is
<= 0.25·sqrt(A_T); "flip allowed" also accepts the flip image. Precision = correct / evaluable.

Recall: a landmark k is *recoverable* when its source vertex lies within 0.1·sqrt(A_S) of some
source feature's surface vertex AND its target counterpart (for the octopus: any landmark of the
same type) within 0.1·sqrt(A_T) of some target feature's surface vertex. It is *recalled* when a
match (f, g) exists with f's surface vertex within 0.1·sqrt(A_S) of landmark k on the source and
g's within 0.25·sqrt(A_T) of its counterpart (flip recall: or of the swapped landmark).
Recall = recalled / recoverable; it is counted per landmark (not per match) so it cannot exceed 1.

Composites (built by the harness in a temporary directory, never in the repository)
------------------------------------------------------------------------------------
From a few human source meshes of pairs.tsv and the ground truth of their pairs.tsv rows
(SHREC'07 1->2: stick and two; 3->4: stick; TOSCA michael0->michael1: stick and two):
* ``composite-stick``: the human + a capsule (closed cylinder with hemispherical caps, length
  H/2, radius 0.018·H, H = heel-to-head-top height) through the right hand (fingers/palm,
  pointing forward) + a closed box under the feet whose top lies 0.012·H above the soles.
* ``composite-two``: two copies of the human, the second translated sideways so that its left
  hand sinks into the first copy's right hand.
Each is concatenated into one mesh (numpy), prepared and matched (as source) against the plain
target. Only source features on the human are evaluated, with the plain human's geodesics and
area. For ``composite-two`` "the human" is the copy that holds most of the matches (the first on a
tie; both copies are the same human, so either is a right answer) and the other copy is the prop.
Matches of other source features land "on the props" and are failures: the table gives their
count and the precision counting them as wrong.

Self-check (``--self-check``)
-----------------------------
For wolf0 (index), SHREC human 1 (landmarks) and SHREC octopus 121 (octopus): a synthetic
identity matching (every feature to itself) must give precision 1.0 strict and recall 1.0
(tests the ground-truth plumbing alone), the matcher on (P, P) should give 1.0 strict; a random
derangement is printed as a negative control; on wolf0->wolf1 an oracle matching (each source
feature to the target feature nearest its true image) and its left/right mirror (nearest to the
swapped landmark) check the flip logic, and index vs landmark ground truth are compared.

Output: a per-pair table, a composite table, a category × mode summary with thesis − electors,
preparation and matching times, harness diagnostics (landmarks never near a feature node,
suspicious surface vertices) and the wrong matches by landmark name — Markdown on stdout (and
``--out-md``), JSON with every match's verdict in ``--out-json``. Progress goes to stderr.
A pair that raises (``symcorr.Error`` or anything else) becomes an error row.
"""
import argparse
import datetime
import fnmatch
import itertools
import json
import math
import os
import random
import shutil
import sys
import tempfile
import time
import traceback

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(HERE)
sys.path.insert(0, HERE)

try:
    import symcorr
except ImportError as _ex:  # fall back to the in-tree build, and say so (it may be another build than meant)
    print("evaluate: cannot import symcorr from PYTHONPATH (%s); falling back to build/python" % _ex,
          file=sys.stderr)
    sys.path.insert(0, os.path.join(REPO, "build", "python"))
    import symcorr

import eval_lib as E  # noqa: E402

DEFAULT_CATEGORIES = ["all"]  # every category of pairs.tsv and the composites
DENSE_CATEGORIES = ["faust", "tosca-noniso"]
# (kind, base human). SHREC human 3 lies nearly horizontal with its hands at different heights, so a
# sideways shift cannot make its hands meet: it gets the stick only.
COMPOSITES = [("stick", "shrec07/1.off"), ("two", "shrec07/1.off"), ("stick", "shrec07/3.off"),
              ("stick", "tosca/michael0.off"), ("two", "tosca/michael0.off"),
              ("stick", "shrec07/9.off"), ("two", "shrec07/9.off"),
              ("stick", "tosca/michael6.off"), ("two", "tosca/michael6.off")]
QUICK = {("tosca/wolf0.off", "tosca/wolf1.off"), ("tosca/cat0.off", "tosca/cat1.off"),
         ("shrec07/1.off", "shrec07/2.off"), ("shrec07/381.off", "shrec07/382.off"),
         ("composite-stick:shrec07/1.off", "shrec07/2.off")}
TARGETS = {  # issue 15 "Targets" (validation half, thesis mode, strict precision; recall >= 0.8)
    "tosca-intra": 0.95, "scape": 0.95, "faust": 0.95, "": 0.85,
}


def log(*a):
    print(*a, file=sys.stderr, flush=True)


def mesh_label(key):
    if key.startswith("composite-"):
        kind, base = key.split(":", 1)
        return "%s(%s)" % (kind.replace("composite-", ""), os.path.basename(base).replace(".off", ""))
    return os.path.basename(key).replace(".off", "")


def audit_arguments(description, default_categories):
    """Command-line parser shared by the audit scripts (truth_audit.py, selection_audit.py)."""
    ap = argparse.ArgumentParser(description=description)
    ap.add_argument("--data", default=os.path.normpath(os.path.join(REPO, "..", "shared", "data")))
    ap.add_argument("--categories", default=default_categories)
    ap.add_argument("--skeleton-cache", metavar="DIR")
    ap.add_argument("--tolerances", default="", metavar="NAME=X,...")
    ap.add_argument("--rho", type=float, default=E.RHO)
    ap.add_argument("--tau", type=float, default=E.TAU)
    ap.add_argument("--out-md")
    return ap


def audit_runner(ap, argv, prefix):
    """Parse an audit's arguments and build its Runner and jobs: (args, runner, jobs)."""
    args = ap.parse_args(argv)
    try:
        args.tolerances = {k: float(v) for k, v in (t.split("=", 1) for t in args.tolerances.split(",") if t)}
    except ValueError:
        ap.error("--tolerances wants NAME=NUMBER,...")
    args.disable, args.no_orientation, args.prepare_options, args.perturb = [], False, {}, 1
    args.dense_options = {}
    args.dense_references = False
    if args.skeleton_cache:
        args.skeleton_cache = os.path.abspath(args.skeleton_cache)
        os.makedirs(args.skeleton_cache, exist_ok=True)
    runner = Runner(os.path.abspath(args.data), args, tempfile.mkdtemp(prefix=prefix))
    jobs = build_jobs(runner.data, [c for c in args.categories.split(",") if c], False)
    return args, runner, jobs


def emit_report(title, args, lines):
    """Print an audit's Markdown report and write it to --out-md when given."""
    text = "# %s%s\n\n" % (title, (", tolerances " + str(args.tolerances)) if args.tolerances else "") + \
        "\n".join(lines) + "\n"
    print(text)
    if args.out_md:
        open(args.out_md, "w").write(text)


def fmt(x, nd=2):
    if x is None:
        return "n/a"
    if isinstance(x, float):
        if math.isnan(x):
            return "n/a"
        return ("%." + str(nd) + "f") % x
    return str(x)


def signed(x):
    return "n/a" if x is None else "%+.2f" % x


# ----------------------------------------------------------------------------- pairs

class Job:
    def __init__(self, category, source, target, gt_spec, extra=False, composite=None, base=None):
        self.category = category
        self.source = source  # data-relative mesh path, or "composite-<kind>:<base>"
        self.target = target
        self.gt_spec = gt_spec
        self.extra = extra
        self.composite = composite
        self.base = base or source  # the plain mesh whose geometry/ground truth the source uses
        self.half = None  # "tuning", "validation" or "mixed" (set by build_jobs)


def read_pairs(data):
    rows = []
    with open(os.path.join(data, "pairs.tsv")) as fh:
        for line in fh:
            if not line.strip() or line.startswith("#"):
                continue
            cols = line.rstrip("\n").split("\t")
            if len(cols) < 4:
                continue
            rows.append(tuple(c.strip() for c in cols[:4]))
    return rows


def mesh_number(path):
    digits = "".join(c for c in os.path.basename(path) if c.isdigit())
    return (int(digits) if digits else -1, path)


# ----------------------------------------------------------------------------- tuning / validation split
#
# The pairs are split once, by mesh, into a tuning half and a validation half. Every mesh belongs to
# one half; a pair belongs to a half when both its meshes do ("mixed" pairs are left out of both
# and run only with --halves mixed). The rule, per mesh class (TOSCA: the name without its number;
# SHREC'07: the category, numbers in blocks of 20; SCAPE; FAUST): sort the class's meshes by number,
# the first half (rounded down) tunes, the rest validates. Where a class has only two meshes the
# split would leave neither half a pair, so the class goes whole to one half: wolf and gorilla tune
# (wolf0 is the source of three listed quadruped pairs whose other meshes tune, gorilla1 of a listed
# human pair), david and centaur validate. tosca-noniso's three meshes cannot give each half a pair:
# it validates. So the data of the first releases (TOSCA 0/1, SHREC'07 1-4, 81-84, ...) mostly tune,
# the later poses and subjects (TOSCA 6/7, 10/14, SHREC'07 9-12, 89-92, ..., FAUST subjects 4/5)
# validate: a rule tuned on one half meets other poses and subjects on the other.
# Within each half the categories whose ground truth covers any two meshes (SHREC'07 categories,
# TOSCA humans across classes, SCAPE, FAUST, tosca-noniso) are completed to every pair of the half.

HALVES = ("tuning", "validation")
WHOLE_CLASS_HALF = {"wolf": "tuning", "gorilla": "tuning", "david": "validation", "centaur": "validation",
                    "tosca-noniso": "validation"}


def mesh_class(path):
    """The class a mesh is split by (see the comment above)."""
    base = os.path.basename(path).split(".")[0]
    if path.startswith("shrec07/"):
        return "shrec%d" % ((int(base) - 1) // 20)
    if path.startswith("scape/"):
        return "scape"
    if path.startswith("bcicp/faust/"):
        return "faust"
    if path.startswith("bcicp/tosca_noniso/"):
        return "tosca-noniso"
    return base.rstrip("0123456789")


def mesh_halves(rows):
    """{mesh path: "tuning" | "validation"} for every mesh of pairs.tsv."""
    by_class = {}
    for _, s, t, _ in rows:
        for m in (s, t):
            by_class.setdefault(mesh_class(m), set()).add(m)
    half = {}
    for cls, meshes in by_class.items():
        ordered = sorted(meshes, key=mesh_number)
        if cls in WHOLE_CLASS_HALF:
            for m in ordered:
                half[m] = WHOLE_CLASS_HALF[cls]
            continue
        k = len(ordered) // 2
        for i, m in enumerate(ordered):
            half[m] = "tuning" if i < k else "validation"
    return half


def pair_half(halves, source, target):
    a, b = halves.get(source), halves.get(target)
    return a if a == b and a is not None else "mixed"


def build_jobs(data, categories, quick, shrec_all_pairs=True, halves_wanted=HALVES):
    rows = read_pairs(data)
    halves = mesh_halves(rows)
    jobs = [Job(*r) for r in rows]
    have = {(s, t) for _, s, t, _ in rows} | {(t, s) for _, s, t, _ in rows}

    def complete(cat, meshes, spec_of, skip=lambda a, b: False):
        """Add every pair of `meshes` in one half (source = the lower number) that is not listed."""
        for a, b in itertools.combinations(sorted(meshes, key=mesh_number), 2):
            if (a, b) in have or skip(a, b) or pair_half(halves, a, b) == "mixed":
                continue
            spec = spec_of(a, b)
            if spec:
                jobs.append(Job(cat, a, b, spec, extra=True))
                have.add((a, b))
                have.add((b, a))

    lm_of, sym_of, members, form_of = {}, {}, {}, {}
    for cat, s, t, spec in rows:
        toks = spec.split()
        members.setdefault(cat, [])
        for m in (s, t):
            if m not in members[cat]:
                members[cat].append(m)
        form_of.setdefault(cat, toks[0])
        if toks[0] in ("index", "landmarks", "octopus", "dense"):
            lm_of.setdefault(s, toks[1])
            lm_of.setdefault(t, toks[2])
            if len(toks) > 3:
                sym_of.setdefault(s, toks[3])
                sym_of.setdefault(cat, toks[3])
    # TOSCA humans across classes (the 36-landmark scheme): same-class pairs are tosca-intra's.
    def human_spec(a, b):
        sym = sym_of.get(a) or lm_of[a].replace(".pid", ".sym.info")
        if not os.path.exists(os.path.join(data, sym)):
            return None
        return "landmarks %s %s %s" % (lm_of[a], lm_of[b], sym)
    complete("human-cross", members.get("human-cross", []), human_spec,
             skip=lambda a, b: mesh_class(a) == mesh_class(b))
    if shrec_all_pairs:
        for cat in members:
            if cat.startswith("shrec-") and form_of[cat] in ("landmarks", "octopus"):
                complete(cat, members[cat], lambda a, b, c=cat: "%s %s %s" % (form_of[c], lm_of[a], lm_of[b]) +
                         (" " + sym_of[c] if c in sym_of else ""))
    for cat in ("scape", "faust", "tosca-noniso"):
        if cat in members:
            if form_of[cat] == "index":
                complete(cat, members[cat], lambda a, b, c=cat: "index %s %s %s" % (lm_of[a], lm_of[b], sym_of[c]))
            else:
                complete(cat, members[cat], lambda a, b: "dense %s %s" % (lm_of[a], lm_of[b]))
    # --- composites: from the pairs.tsv row of each base human
    for kind, base in COMPOSITES:
        row = next((r for r in rows if r[1] == base and r[0] in ("tosca-intra", "shrec-human")), None)
        if row is not None:
            jobs.append(Job("composite-" + kind, "composite-%s:%s" % (kind, base), row[2], row[3],
                            composite=kind, base=base))
    for j in jobs:
        j.half = pair_half(halves, j.base, j.target)
    pats = []
    for c in categories:
        if c == "all":
            pats += ["*"]
        elif c == "dense":
            pats += DENSE_CATEGORIES
        else:
            pats.append(c)
    jobs = [j for j in jobs if any(fnmatch.fnmatch(j.category, p) for p in pats) and j.half in halves_wanted]
    if quick:
        jobs = [j for j in jobs if (j.source, j.target) in QUICK]
    return jobs


# ----------------------------------------------------------------------------- runner

class Runner:
    def __init__(self, data, args, tmpdir):
        self.data = data
        self.args = args
        self.tmpdir = tmpdir
        self.meshes = {}  # key -> MeshData
        self.copy = 0  # --perturb: which noisy copy of every mesh is being matched
        self.prepared_by_copy = {0: {}}
        self.prepared = self.prepared_by_copy[0]  # (key, mode) -> dict(shape|error, seconds)
        self.composites = {}  # key -> (V, F, info, path)
        self.coverage = {}  # (key, mode, lmfile) -> (near, never)
        self.sanity = {}  # (key, mode) -> [issues]
        self.chirality = {}  # (key, landmark file) -> (landmark handedness sign, orientation sign)

    def set_copy(self, k):
        """Switch to noisy copy k (0 = the file as is); frees the shapes of the other copies."""
        for c, prep in self.prepared_by_copy.items():
            if c != k:
                for p in prep.values():
                    p.pop("shape", None)
        self.copy = k
        self.prepared = self.prepared_by_copy.setdefault(k, {})

    def offset(self, V):
        """Copy k: every vertex moved by a seeded random vector of at most 1e-6 x the bounding-box
        diagonal (about the rounding of a float32 file). Nothing a user could see changes, and the
        ground truth stays valid; the spread over copies is the engine's sensitivity to noise at
        that level, i.e. how much of a single result is luck. (Translations are not used: the
        skeleton's surface frame makes them exactly invariant.)"""
        if self.copy == 0:
            return V
        diag = float(np.linalg.norm(V.max(axis=0) - V.min(axis=0)))
        rng = np.random.default_rng(1000 + self.copy)
        return V + rng.uniform(-1.0, 1.0, size=V.shape) * (1e-6 * diag / np.sqrt(3.0))

    # -- meshes
    def mesh(self, key):
        if key not in self.meshes:
            V, F = symcorr.read_mesh(os.path.join(self.data, key))
            self.meshes[key] = E.MeshData(symcorr, key, V, F)
        return self.meshes[key]

    def composite(self, key, lm_rel):
        if key not in self.composites:
            kind, base = key.split(":", 1)
            M = self.mesh(base)
            L = E.read_ids(os.path.join(self.data, lm_rel))
            if len(L) < 36:
                raise ValueError("composite base %s has no 36-landmark human scheme" % base)
            build = E.stick_and_block if kind == "composite-stick" else E.two_humans
            V, F, info = build(M.V, M.F.astype(np.int64), L)
            path = os.path.join(self.tmpdir, mesh_label(key).replace("(", "_").replace(")", "") + ".off")
            symcorr.write_mesh(path, V, F)
            info["file"] = path
            info["vertices"] = len(V)
            info["faces"] = len(F)
            self.composites[key] = (V, F, info, path)
        return self.composites[key]

    def prepare(self, key, mode, lm_rel=None):
        k = (key, mode)
        if k not in self.prepared:
            t = time.perf_counter()
            try:
                if key.startswith("composite-"):
                    V, F, _, _ = self.composite(key, lm_rel)
                else:
                    M = self.mesh(key)
                    V, F = M.V, M.F.astype(np.int32)
                V = self.offset(V)
                skel = self._cached_skeleton(key, V, F)
                t = time.perf_counter()
                P = symcorr.prepare((V, F), mode=mode, name=key, skeleton=skel, options=self.args.prepare_options)
                dt = time.perf_counter() - t
                self.prepared[k] = {"shape": P, "seconds": dt, "n_features": P.n_features,
                                    "messages": list(P.messages), "vertices": len(V), "faces": len(F)}
                log("    prepared %s [%s]: %d features in %.2f s%s" % (
                    key, mode, P.n_features, dt, (" (" + "; ".join(P.messages) + ")") if P.messages else ""))
            except Exception as ex:  # symcorr.Error or anything else: cached as an error
                self.prepared[k] = {"error": "%s: %s" % (type(ex).__name__, ex),
                                    "seconds": time.perf_counter() - t}
                log("    prepare FAILED %s [%s]: %s" % (key, mode, self.prepared[k]["error"]))
        return self.prepared[k]

    def _cached_skeleton(self, key, V, F):
        """With --skeleton-cache: the mesh's skeleton from DIR (extracted and stored on first use).
        The cache file name holds a hash of the vertex and face arrays; a skeleton read back gives
        the same preparation as the extracted one (lossless JSON), only faster."""
        d = self.args.skeleton_cache
        if not d:
            return None
        import hashlib
        h = hashlib.sha1(np.ascontiguousarray(V, dtype=np.float64).tobytes())
        h.update(np.ascontiguousarray(F, dtype=np.int64).tobytes())
        path = os.path.join(d, "%s_%s.json" % (mesh_label(key).replace("(", "_").replace(")", ""), h.hexdigest()[:12]))
        if os.path.exists(path):
            return symcorr.read_skeleton(path)
        skel, _ = symcorr.extract_skeleton(V, F.astype(np.int32))
        symcorr.write_skeleton(path, skel, key)
        return skel

    # -- one pair in one mode
    def run(self, job, mode):
        t0 = time.perf_counter()
        row = {"category": job.category, "half": job.half, "source": job.source, "target": job.target, "mode": mode,
               "copy": self.copy,
               "extra": job.extra, "composite": job.composite, "gt": job.gt_spec}
        try:
            S = self.mesh(job.base)
            T = self.mesh(job.target)
            gt = E.build_ground_truth(self.data, job.gt_spec, job.base, job.target, S.n, T.n)
            row["gt_desc"] = gt.desc
            lm_rel = job.gt_spec.split()[1]
            ps = self.prepare(job.source, mode, lm_rel)
            pt = self.prepare(job.target, mode)
            row["prepare_source_s"] = ps.get("seconds")
            row["prepare_target_s"] = pt.get("seconds")
            if "error" in ps or "error" in pt:
                raise RuntimeError("prepare failed: " + "; ".join(p["error"] for p in (ps, pt) if "error" in p))
            tm = time.perf_counter()
            res = symcorr.match(ps["shape"], pt["shape"], mode=mode, orientation=not self.args.no_orientation,
                                disable=self.args.disable, tolerances=self.args.tolerances)
            row["match_ms"] = 1000.0 * (time.perf_counter() - tm)
            row["match_timings_ms"] = res.get("timings_ms", {})
            st = res.get("stats", {})
            row["stats"] = {k: st.get(k) for k in ("budget_hit", "work_budget_hit", "work", "icd_terms", "sa_work", "orientation_agree", "orientation_disagree", "limb_agree", "limb_disagree", "sides_undecided", "tree_nodes_visited", "candidates", "icd",
                                                    "sa_iterations", "sa_accepted", "sa_initial_paths")}
            row["messages"] = list(res.get("messages", []))
            src, tgt = res["source"], res["target"]
            row["oriented"] = [src.get("oriented"), tgt.get("oriented")]
            row["n_features"] = [len(src["feature_nodes"]), len(tgt["feature_nodes"])]
            human_n = S.n if job.composite else None
            graded = src["feature_nodes"]
            if job.composite == "two":
                # Both copies are the same human: "the human" is the copy that holds most of the
                # matches (the first on a tie), the other copy is the prop. Swap the copies' vertex
                # ranges when the second one holds more, so that it is graded as the human.
                sv = {f["id"]: int(f["surface_vertex"]) for f in graded}
                on_second = sum(1 for m in res["matches"] if S.n <= sv.get(m["source"], -1) < 2 * S.n)
                row["graded_copy"] = 2 if on_second > len(res["matches"]) - on_second else 1
                if row["graded_copy"] == 2:
                    graded = [dict(f, surface_vertex=(int(f["surface_vertex"]) - S.n
                                                      if int(f["surface_vertex"]) >= S.n
                                                      else int(f["surface_vertex"]) + S.n)) for f in graded]
            ev = E.evaluate(gt, res["matches"], graded, tgt["feature_nodes"], S, T, human_n=human_n,
                            rho=self.args.rho, tau=self.args.tau)
            row.update(ev)
            if job.composite and not self.args.no_dense_map:
                VC, FC, _, _ = self.composites[job.source]
                figure = np.zeros(len(VC), dtype=bool)
                first = S.n if row.get("graded_copy") == 2 else 0
                figure[first:first + S.n] = True
                row["partial_map"] = E.partial_map_accuracy(symcorr, res, ps["shape"], pt["shape"], VC, FC, T, figure,
                                                            dense_options=self.args.dense_options,
                                                         references=self.args.dense_references)
            if gt.form in ("index", "dense") and not job.composite and not self.args.no_dense_map:
                row["dense_map"] = E.dense_map_accuracy(symcorr, gt, res, S, T, tau=self.args.tau,
                                                         dense_options=self.args.dense_options,
                                                         references=self.args.dense_references)
            row["source_features"] = src["feature_nodes"]
            row["target_features"] = tgt["feature_nodes"]
            row["symmetry_pairs"] = [src.get("symmetry_pairs"), tgt.get("symmetry_pairs")]
            self._diagnose(job, mode, gt, src, tgt, S, T)
        except Exception as ex:
            row["error"] = "%s: %s" % (type(ex).__name__, ex)
            if not isinstance(ex, (symcorr.Error, RuntimeError)):
                row["traceback"] = traceback.format_exc()
        row["pair_s"] = time.perf_counter() - t0
        return row

    def _diagnose(self, job, mode, gt, src, tgt, S, T):
        lm_s, lm_t = job.gt_spec.split()[1], job.gt_spec.split()[2]
        n_src = self.composites[job.source][2]["vertices"] if job.composite else None
        for key, M, feats, L, names, lm, ntot, vc in (
                (job.source, S, src["feature_nodes"], gt.LS, gt.names_S, lm_s, n_src, src.get("vertex_count")),
                (job.target, T, tgt["feature_nodes"], gt.LT, gt.names_T, lm_t, None, tgt.get("vertex_count"))):
            ck = (key, mode, lm)
            nm = lambda k: names[k] if names and k < len(names) else "lm%d" % k  # noqa: E731
            if ck not in self.coverage and gt.form != "dense":
                near, never = E.landmark_coverage(names, L, feats, M, rho=self.args.rho)
                self.coverage[ck] = {"near": [nm(k) for k in near], "total": len(L), "never": [nm(k) for k in never],
                                     "scheme": tuple(names) if names else (lm,)}
            if (key, lm) not in self.chirality:
                self.chirality[(key, lm)] = (E.landmark_chirality(M.V, L, names),
                                             int(np.sign(E.signed_volume(M.V, M.F))))
            if (key, mode) not in self.sanity:
                self.sanity[(key, mode)] = E.feature_sanity(feats, M, vertex_count=vc, n_total=ntot)


# ----------------------------------------------------------------------------- report

def per_pair_table(rows):
    out = ["| half | category | source | target | mode | #matches | evaluable | unevaluable | P strict | P flip "
           "| R strict | R flip | prep src s | prep tgt s | match ms | pair s | note |",
           "|---|---|---|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|"]
    for r in rows:
        if r.get("composite"):
            continue
        note = []
        if r.get("error"):
            note.append("ERROR " + r["error"][:120])
        if r.get("octopus_consistent"):
            oc = r["octopus_consistent"]
            note.append("one rotation %s / +reflection %s" % (fmt(oc["precision_rotation"]),
                                                             fmt(oc["precision_rotation_or_reflection"])))
        if r.get("stats", {}).get("budget_hit"):
            note.append("budget hit")
        if r.get("warnings"):
            note.append("; ".join(r["warnings"]))
        out.append("| %s | %s | %s%s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s |" % (
            (r.get("half") or "-")[0].upper(), r["category"], mesh_label(r["source"]), " +" if r.get("extra") else "", mesh_label(r["target"]),
            r["mode"], fmt(r.get("matches")), fmt(r.get("evaluable")), fmt(r.get("unevaluable")),
            fmt(r.get("precision_strict")), fmt(r.get("precision_flip")), fmt(r.get("recall_strict")),
            fmt(r.get("recall_flip")), fmt(r.get("prepare_source_s")), fmt(r.get("prepare_target_s")),
            fmt(r.get("match_ms"), 1), fmt(r.get("pair_s"), 1), "; ".join(note)))
    return out


def plot_curves(rows, path):
    """Cumulative error curves of the dense maps (share of points within e·sqrt(A_T), e from 0 to
    0.25), averaged over the pairs of each half that have all four maps."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    thresholds = np.linspace(0.0, 0.25, 101)
    names = [("refined", "symcorr refined map"), ("landmark", "symcorr landmark map"),
             ("pyfm", "pyFM + ZoomOut"), ("nearest", "nearest vertex (bounding boxes)")]
    fig, axes = plt.subplots(1, len(HALVES), figsize=(5.5 * len(HALVES), 4.2), sharey=True)
    for ax, h in zip(np.atleast_1d(axes), HALVES):
        curves = [r["dense_map"]["curves"] for r in rows if r.get("half") == h and r.get("dense_map")
                  and set(k for k, _ in names) <= set(r["dense_map"].get("curves", {}))]
        for key, label in names:
            if curves:
                share = np.mean([[np.mean(np.asarray(c[key]) <= t) for t in thresholds] for c in curves], axis=0)
                ax.plot(thresholds, share, label=label)
        ax.set_title("%s half (%d pairs)" % (h, len(curves)))
        ax.set_xlabel("geodesic error / sqrt(area)")
        ax.grid(alpha=0.3)
    np.atleast_1d(axes)[0].set_ylabel("share of ground-truth points")
    np.atleast_1d(axes)[0].legend(loc="lower right", fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=110)


def composite_table(rows):
    rs = [r for r in rows if r.get("composite")]
    if not rs:
        return []
    out = ["| composite | target | mode | #matches | on human | evaluable | P strict | P flip | R strict "
           "| on props | P strict (props = wrong) | dense: figure mapped | dense: others unmapped "
           "| prep src s | match ms | note |",
           "|---|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|"]
    for r in rs:
        note = []
        if r.get("error"):
            note.append("ERROR " + r["error"][:120])
        if r.get("graded_copy") == 2:
            note.append("graded on the 2nd copy (it holds most matches)")
        pm = r.get("partial_map") or {}
        out.append("| %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s |" % (
            mesh_label(r["source"]), mesh_label(r["target"]), r["mode"], fmt(r.get("matches")),
            fmt(r.get("human_part_matches")), fmt(r.get("evaluable")), fmt(r.get("precision_strict")),
            fmt(r.get("precision_flip")), fmt(r.get("recall_strict")), fmt(r.get("prop_matches")),
            fmt(r.get("precision_strict_with_props")), fmt(pm.get("figure_mapped")), fmt(pm.get("others_unmapped")),
            fmt(r.get("prepare_source_s")),
            fmt(r.get("match_ms"), 1), "; ".join(note)))
    return out


def mean(xs):
    xs = [x for x in xs if x is not None]
    return sum(xs) / len(xs) if xs else None


def summarize(rows, modes):
    cats = []
    for r in rows:
        if r["category"] not in cats:
            cats.append(r["category"])
    summary = []
    for c in cats:
        entry = {"category": c, "pairs": len({(r["source"], r["target"]) for r in rows if r["category"] == c})}
        for m in modes:
            rs = [r for r in rows if r["category"] == c and r["mode"] == m]
            ok = [r for r in rs if not r.get("error")]
            ev = sum(r.get("evaluable", 0) for r in ok)
            entry[m] = {
                "errors": len(rs) - len(ok),
                "precision_strict": mean([r.get("precision_strict") for r in ok]),
                "precision_flip": mean([r.get("precision_flip") for r in ok]),
                "recall_strict": mean([r.get("recall_strict") for r in ok]),
                "recall_flip": mean([r.get("recall_flip") for r in ok]),
                "pooled_precision_strict": sum(r.get("correct_strict", 0) for r in ok) / ev if ev else None,
                "matches": sum(r.get("matches", 0) for r in ok),
                "evaluable": ev,
                "unevaluable": sum(r.get("unevaluable", 0) for r in ok),
                "prop_matches": sum(r.get("prop_matches", 0) for r in ok),
                "match_ms_mean": mean([r.get("match_ms") for r in ok]),
            }
        if "thesis" in modes and "electors" in modes:
            entry["diff"] = {}
            for k in ("precision_strict", "precision_flip", "recall_strict"):
                a, b = entry["thesis"][k], entry["electors"][k]
                entry["diff"][k] = None if a is None or b is None else a - b
        summary.append(entry)
    return summary


def robustness(all_rows, modes, copies):
    """Per category and mode: the category means of every copy, and their mean and sample sd."""
    per_copy = [summarize([r for r in all_rows if r["copy"] == k], modes) for k in range(copies)]
    out = []
    for e0 in per_copy[0]:
        c = e0["category"]
        entry = {"category": c, "pairs": e0["pairs"]}
        for m in modes:
            entry[m] = {}
            for key in ("precision_strict", "precision_flip", "recall_strict"):
                vals = [next(e for e in pc if e["category"] == c)[m][key] for pc in per_copy]
                vals = [v for v in vals if v is not None]
                mu = sum(vals) / len(vals) if vals else None
                sd = float(np.std(vals, ddof=1)) if len(vals) > 1 else None
                entry[m][key] = {"values": vals, "mean": mu, "sd": sd}
        out.append(entry)
    return out


def robustness_table(robust, modes, copies):
    head = "| category | pairs |" + "".join(" %s P strict | %s P flip | %s recall |" % (m, m, m) for m in modes)
    out = ["## Robustness: mean ± sd over %d copies with vertex noise of 1e-6 x the diagonal (scripts/evaluate.py --perturb %d)" % (copies, copies),
           "", head, "|---|---:|" + "---:|---:|---:|" * len(modes)]
    pm = lambda d: "-" if d["mean"] is None else "%.2f ± %.2f" % (d["mean"], d["sd"] or 0.0)  # noqa: E731
    for e in robust:
        line = "| %s | %d |" % (e["category"], e["pairs"])
        for m in modes:
            line += " %s | %s | %s |" % (pm(e[m]["precision_strict"]), pm(e[m]["precision_flip"]),
                                         pm(e[m]["recall_strict"]))
        out.append(line)
    allv = {m: [e[m]["precision_strict"]["mean"] for e in robust if e[m]["precision_strict"]["mean"] is not None]
            for m in modes}
    out += ["", "Mean over categories (P strict): " + ", ".join(
        "%s %.3f" % (m, sum(v) / len(v)) for m, v in allv.items() if v)]
    return out


def target_of(cat):
    return TARGETS.get(cat, TARGETS[""])


def halves_table(rows, modes):
    """Per half and mode: mean over categories (strict, flip, recall), the share of left/right flips
    among the evaluated matches, and the tuning - validation gap."""
    out = ["| half | mode | pairs | categories | mean P strict | mean P flip | mean recall | flips / evaluated "
           "| worst category (strict) |", "|---|---|---:|---:|---:|---:|---:|---:|---|"]
    means = {}
    for h in HALVES + ("mixed",):
        hr = [r for r in rows if r.get("half") == h]
        if not hr:
            continue
        for m in modes:
            summ = summarize([r for r in hr if r["mode"] == m], [m])
            ps = [(e[m]["precision_strict"], e["category"]) for e in summ if e[m]["precision_strict"] is not None]
            pf = [e[m]["precision_flip"] for e in summ if e[m]["precision_flip"] is not None]
            rc = [e[m]["recall_strict"] for e in summ if e[m]["recall_strict"] is not None]
            ok = [r for r in hr if r["mode"] == m and not r.get("error")]
            ev = sum(r.get("evaluable", 0) for r in ok)
            flips = sum(r.get("correct_flip", 0) - r.get("correct_strict", 0) for r in ok)
            mu = mean([p for p, _ in ps])
            means[(h, m)] = mu
            worst = min(ps) if ps else (None, "-")
            out.append("| %s | %s | %d | %d | %s | %s | %s | %s | %s %s |" % (
                h, m, len({(r["source"], r["target"]) for r in ok}), len(ps), fmt(mu, 3), fmt(mean(pf), 3),
                fmt(mean(rc), 3), "%d / %d = %.1f %%" % (flips, ev, 100.0 * flips / ev) if ev else "-",
                worst[1], fmt(worst[0])))
    for m in modes:
        a, b = means.get(("tuning", m)), means.get(("validation", m))
        if a is not None and b is not None:
            out += ["", "Tuning − validation gap (%s, mean P strict over categories): %+.3f" % (m, a - b)]
    dense = [r for r in rows if r.get("dense_map")]
    if dense:
        out += ["", "Dense maps of the result on the same-class pairs: the landmark map (`symcorr.landmark_maps`) and "
                "the refined surface map (`symcorr.dense_map`, ZoomOut from the landmark map). Share of %d "
                "ground-truth points within %.2f·sqrt(A_T) (target ≥ 0.95 on every pair) and within 0.1, mean "
                "error in sqrt(A_T); `flip` also accepts the left/right swap (dense ground truth only); time of the "
                "refined map (bases included)." % (dense[0]["dense_map"]["points"], E.TAU), "",
                "| half | category | source | target | mode | landmark ≤ 0.25 | ≤ 0.1 | (flip) | mean | "
                "refined ≤ 0.25 | ≤ 0.1 | (flip) | mean | time s |",
                "|---|---|---|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|"]
        for r in dense:
            d = r["dense_map"]
            out.append("| %s | %s | %s | %s | %s | %.2f | %.2f | %s | %.3f | %.2f | %.2f | %s | %.3f | %.2f |" % (
                r.get("half", "-"), r["category"], mesh_label(r["source"]), mesh_label(r["target"]), r["mode"],
                d["within"], d["within_01"], fmt(d.get("within_flip")), d["mean_error"],
                d["refined_within"], d["refined_within_01"], fmt(d.get("refined_within_flip")),
                d["refined_mean_error"], d["refined_s"]))
        refd = [r for r in dense if r["dense_map"].get("references")]
        if refd:
            out += ["", "Against references that do not use the match: pyFM (WKS descriptors, 35 eigenfunctions, "
                    "ZoomOut to 150; build/venv-bench) and the nearest vertex after aligning the bounding boxes "
                    "(Blender's Data Transfer on overlapping objects). ≤ 0.25 / ≤ 0.1 / mean error; time in s.", "",
                    "| half | category | source | target | refined | landmark | pyFM + ZoomOut | pyFM s | nearest vertex |",
                    "|---|---|---|---|---|---|---|---:|---|"]
            trio = lambda w, w1, me: "%.2f / %.2f / %.3f" % (w, w1, me)  # noqa: E731
            for r in refd:
                d = r["dense_map"]
                pf, nn = d["references"].get("pyfm"), d["references"]["nearest"]
                out.append("| %s | %s | %s | %s | %s | %s | %s | %s | %s |" % (
                    r.get("half", "-"), r["category"], mesh_label(r["source"]), mesh_label(r["target"]),
                    trio(d["refined_within"], d["refined_within_01"], d["refined_mean_error"]),
                    trio(d["within"], d["within_01"], d["mean_error"]),
                    trio(pf["within"], pf["within_01"], pf["mean_error"]) if pf else "-",
                    fmt(pf["seconds"], 1) if pf else "-", trio(nn["within"], nn["within_01"], nn["mean_error"])))
            for h in HALVES:
                hr = [r["dense_map"] for r in refd if r.get("half") == h and "pyfm" in r["dense_map"]["references"]]
                if hr:
                    better = sum(d["refined_mean_error"] <= d["references"]["pyfm"]["mean_error"] for d in hr)
                    out += ["", "%s: refined map's mean error ≤ pyFM + ZoomOut's on %d of %d pairs; mean errors: "
                            "refined %.3f, pyFM %.3f, landmark %.3f, nearest vertex %.3f." % (
                                h, better, len(hr), mean([d["refined_mean_error"] for d in hr]),
                                mean([d["references"]["pyfm"]["mean_error"] for d in hr]),
                                mean([d["mean_error"] for d in hr]),
                                mean([d["references"]["nearest"]["mean_error"] for d in hr]))]
        for h in HALVES:
            for m in modes:
                for key, label in (("within", "landmark map"), ("refined_within", "refined map")):
                    ds = [r["dense_map"][key] for r in dense if r.get("half") == h and r["mode"] == m]
                    if ds:
                        me = [r["dense_map"][key.replace("within", "mean_error")] for r in dense
                              if r.get("half") == h and r["mode"] == m]
                        out.append("")
                        out.append("%s, %s, %s: %d of %d same-class pairs ≥ 0.95 (mean %.3f, worst %.2f; "
                                   "mean error %.3f)." % (h, m, label, sum(d >= 0.95 for d in ds), len(ds),
                                                          sum(ds) / len(ds), min(ds), sum(me) / len(me)))
    return out


def summary_table(summary, modes):
    both = "thesis" in modes and "electors" in modes
    head = "| category | pairs |"
    sep = "|---|---:|"
    for m in modes:
        head += " %s P strict | %s P flip | %s recall |" % (m, m, m)
        sep += "---:|---:|---:|"
    if both:
        head += " Δ P strict | Δ P flip | Δ recall |"
        sep += "---:|---:|---:|"
    head += " target (thesis, strict; recall ≥ 0.8) | errors | unevaluable | on props |"
    sep += "---|---:|---:|---:|"
    out = [head, sep]
    for e in summary:
        line = "| %s | %d |" % (e["category"], e["pairs"])
        for m in modes:
            line += " %s | %s | %s |" % (fmt(e[m]["precision_strict"]), fmt(e[m]["precision_flip"]),
                                         fmt(e[m]["recall_strict"]))
        if both:
            line += " %s | %s | %s |" % (signed(e["diff"]["precision_strict"]), signed(e["diff"]["precision_flip"]),
                                         signed(e["diff"]["recall_strict"]))
        tgt = target_of(e["category"])
        th = e.get("thesis", {})
        if tgt is not None and th:
            met = (th.get("precision_strict") or 0) >= tgt and (th.get("recall_strict") or 0) >= 0.8
            if e["category"].startswith("composite-"):
                met = (th.get("precision_strict") or 0) >= tgt and th.get("prop_matches", 0) == 0
            line += " ≥ %.2f: %s |" % (tgt, "met" if met else "not met")
        else:
            line += " - |"
        line += " %s | %s | %s |" % ("/".join(str(e[m]["errors"]) for m in modes),
                                      "/".join(str(e[m]["unevaluable"]) for m in modes),
                                      "/".join(str(e[m]["prop_matches"]) for m in modes))
        out.append(line)
    return out


def prepare_table(runner, modes):
    keys = []
    for (k, m) in runner.prepared:
        if k not in keys:
            keys.append(k)
    head = "| mesh | #V | #F |" + "".join(" %s features | %s prepare s |" % (m, m) for m in modes) + " messages |"
    out = [head, "|---|---:|---:|" + "---:|---:|" * len(modes) + "---|"]
    for k in keys:
        p0 = next((runner.prepared[(k, m)] for m in modes if (k, m) in runner.prepared), {})
        line = "| %s | %s | %s |" % (mesh_label(k), fmt(p0.get("vertices")), fmt(p0.get("faces")))
        msgs = []
        for m in modes:
            p = runner.prepared.get((k, m), {})
            line += " %s | %s |" % (fmt(p.get("n_features")) if "error" not in p else "ERR", fmt(p.get("seconds")))
            if p.get("error"):
                msgs.append("%s: %s" % (m, p["error"]))
            elif p.get("messages"):
                msgs.append("%s: %s" % (m, "; ".join(p["messages"])))
        out.append(line + " %s |" % ("; ".join(sorted(set(msgs)))[:200]))
    return out


def failures_section(rows):
    out = []
    for r in rows:
        if r.get("error") or not r.get("details"):
            continue
        bad = [d for d in r["details"] if d.get("verdict") in ("wrong", "flip", "prop")]
        unev = [d for d in r["details"] if d.get("verdict") == "unevaluable"]
        if not bad and not unev:
            continue
        items = []
        for d in bad:
            if d["verdict"] == "prop":
                items.append("PROP f%d(%s)→%s" % (d["source"], d["source_kind"],
                                                  E.short_name(d.get("target_nearest_landmark"))))
                continue
            src = E.short_name(d["source_landmark"]) if d.get("source_landmark") else (
                "%s v%d (no landmark)" % (d["source_kind"], d["source_vertex"]))
            items.append("%s%s→%s (%.2f)" % ("FLIP " if d["verdict"] == "flip" else "", src,
                                             E.short_name(d.get("target_nearest_landmark")),
                                             d.get("error", float("nan"))))
        if unev:
            items.append("%d unevaluable (%s)" % (len(unev), ", ".join(
                "f%d %s %.2f" % (d["source"], d["source_kind"], d.get("source_landmark_dist") or float("nan"))
                for d in unev)))
        out.append("- %s→%s [%s]: %s" % (mesh_label(r["source"]), mesh_label(r["target"]), r["mode"],
                                          "; ".join(items)))
    return out


def diagnostics_section(runner):
    out = ["Landmarks within rho·sqrt(A) of some feature node's surface vertex (only these can count "
           "for recall or make a landmark-GT match evaluable); modes merged when equal:", ""]
    groups = {}
    for (key, mode, lm), c in runner.coverage.items():
        groups.setdefault((key, lm, tuple(c["near"])), []).append(mode)
    for (key, lm, near), ms in groups.items():
        c = runner.coverage[(key, ms[0], lm)]
        out.append("- %s [%s] (%s): %d/%d near: %s" % (
            mesh_label(key), ",".join(ms), os.path.basename(lm), len(near), c["total"],
            ", ".join(E.short_name(n) for n in near) or "-"))
    schemes = {}
    for (key, mode, lm), c in runner.coverage.items():
        sc = schemes.setdefault(c["scheme"], {"meshes": set(), "ever": set()})
        sc["meshes"].add(key)
        sc["ever"].update(c["near"])
    out += ["", "Landmarks never near a feature node on ANY mesh of their scheme (structurally unreachable "
            "for this feature-node definition):", ""]
    for scheme, sc in schemes.items():
        never = [n for n in scheme if n not in sc["ever"]]
        out.append("- %d-landmark scheme (%d meshes): %d never near: %s" % (
            len(scheme), len(sc["meshes"]), len(never), ", ".join(E.short_name(n) for n in never) or "-"))
    out += ["", "Landmark chirality: sign of (R−L)·(up×forward) from the landmarks (shoulders / front legs, "
            "head–crotch / back–belly, nose–back of head / mouth–tail) and the sign of the mesh's volume. One "
            "value per scheme on all meshes ⇒ left/right labels consistent, no mirrored mesh:", ""]
    by = {}
    for (key, lm), (c, o) in runner.chirality.items():
        if c is not None and not key.startswith("composite-"):
            by.setdefault((c[0], c[1], o), []).append(mesh_label(key))
    for (sc, c, o), ms in sorted(by.items()):
        out.append("- %s: chirality %+d, volume %+d: %s" % (sc, c, o, ", ".join(sorted(set(ms)))))
    merged = {}
    for (key, mode), v in runner.sanity.items():
        if v:
            merged.setdefault((key, tuple(v)), []).append(mode)
    out += ["", "Feature-node sanity (surface vertex range, duplicates, distance from the node > 0.15·sqrt(A)):", ""]
    if not merged:
        out.append("- no issues")
    for (key, v), ms in merged.items():
        out.append("- %s [%s]: %s" % (mesh_label(key), ",".join(ms), "; ".join(v)))
    return out


def render(rows, runner, modes, args, runtime, selfcheck=None):
    summary = summarize(rows, modes)
    md = ["# symcorr evaluation", ""]
    md.append("Data `%s`, modes %s, orientation test %s%s, %s. Runtime %.1f s. Protocol: scripts/evaluate.py docstring "
              "(correct ⇔ geodesic error ≤ %.2f·sqrt(A_target); landmark of a feature ⇔ within %.2f·sqrt(A_source)). "
              "`+` = pair added by the harness (not in pairs.tsv). R = recall (per landmark)." % (
                  args.data, ", ".join(modes), "off" if args.no_orientation else "on",
                  ((", disabled: " + ",".join(args.disable)) if args.disable else "") +
                  ((", tolerances: " + ",".join("%s=%g" % kv for kv in args.tolerances.items())) if args.tolerances else "") +
                  ((", prepare options: " + ",".join("%s=%g" % kv for kv in args.prepare_options.items()))
                   if args.prepare_options else ""),
                  datetime.datetime.now().strftime("%Y-%m-%d %H:%M"), runtime, args.tau, args.rho))
    md += ["", "## Per pair", ""] + per_pair_table(rows)
    ct = composite_table(rows)
    if ct:
        md += ["", "## Composite objects (source) against a plain human (target)", ""]
        md += ["Composite meshes: " + "; ".join("%s: %d V / %d F" % (mesh_label(k), v[2]["vertices"], v[2]["faces"])
                                              for k, v in runner.composites.items()), ""]
        md += ct
    md += ["", "## Halves (tuning / validation split, see the comment above mesh_halves)", ""]
    md += halves_table(rows, modes)
    for h in HALVES + ("mixed",):
        hr = [r for r in rows if r.get("half") == h]
        if hr:
            md += ["", "## Summary per category × mode, %s half (mean over pairs; Δ = thesis − electors)" % h, ""]
            md += summary_table(summarize(hr, modes), modes)
    md += ["", "## Per-shape preparation and matching time", ""] + prepare_table(runner, modes)
    for m in modes:
        ms = [r["match_ms"] for r in rows if r["mode"] == m and r.get("match_ms") is not None]
        if ms:
            md.append("")
            md.append("Matching (%s): mean %.1f ms, median %.1f ms, max %.1f ms over %d pairs." % (
                m, sum(ms) / len(ms), float(np.median(ms)), max(ms), len(ms)))
    md += ["", "## Harness diagnostics", ""] + diagnostics_section(runner)
    if not args.no_details:
        md += ["", "## Wrong matches (source landmark → nearest target landmark, error in sqrt(A_T))", ""]
        md += failures_section(rows) or ["- none"]
    if selfcheck:
        md += ["", "## Self-check", ""] + selfcheck["lines"]
    return "\n".join(md) + "\n", summary


# ----------------------------------------------------------------------------- self-check

def self_check(runner, modes):
    data = runner.data
    rows = {r[1]: r for r in read_pairs(data)}
    lines = []
    ok = True
    cases = [("tosca/wolf0.off", "index tosca/corrs/wolf.pid tosca/corrs/wolf.pid tosca/corrs/wolf.sym.info")]
    for mesh in ("shrec07/1.off", "shrec07/121.off"):
        spec = rows[mesh][3].split()
        lm = spec[1]
        if spec[0] == "octopus":
            cases.append((mesh, "octopus %s %s" % (lm, lm)))
        else:
            cases.append((mesh, "landmarks %s %s %s" % (lm, lm, spec[3])))
    lines.append("| mesh | ground truth | mode | identity (synthetic) P strict / R strict | matcher on (P, P): "
                 "#matches, P strict, P flip, identity map? | random derangement P strict |")
    lines.append("|---|---|---|---|---|---|")
    rng = random.Random(1)
    for mesh, spec in cases:
        M = runner.mesh(mesh)
        gt = E.build_ground_truth(data, spec, mesh, mesh, M.n, M.n)
        for mode in modes:
            p = runner.prepare(mesh, mode)
            if "error" in p:
                lines.append("| %s | %s | %s | prepare error: %s | | |" % (mesh, spec.split()[0], mode, p["error"]))
                ok = False
                continue
            res = symcorr.match(p["shape"], p["shape"], mode=mode)
            feats = res["source"]["feature_nodes"]
            ident = [{"source": f["id"], "target": f["id"]} for f in feats]
            ev_id = E.evaluate(gt, ident, feats, feats, M, M)
            ev_m = E.evaluate(gt, res["matches"], feats, res["target"]["feature_nodes"], M, M)
            is_id = all(m["source"] == m["target"] for m in res["matches"])
            ids = [f["id"] for f in feats]
            perm = ids[:]
            while len(perm) > 1 and any(a == b for a, b in zip(ids, perm)):
                rng.shuffle(perm)
            ev_r = E.evaluate(gt, [{"source": a, "target": b} for a, b in zip(ids, perm)], feats, feats, M, M)
            good = ev_id["precision_strict"] == 1.0 and ev_id["recall_strict"] in (1.0, None)
            ok &= good
            lines.append("| %s | %s | %s | %s / %s (%d evaluable)%s | %d, %s, %s, %s | %s |" % (
                mesh_label(mesh), spec.split()[0], mode, fmt(ev_id["precision_strict"]), fmt(ev_id["recall_strict"]),
                ev_id["evaluable"], "" if good else " **FAIL**", len(res["matches"]), fmt(ev_m["precision_strict"]),
                fmt(ev_m["precision_flip"]), "yes" if is_id and len(res["matches"]) == len(feats) else "no",
                fmt(ev_r["precision_strict"])))
    # oracle and mirrored oracle on wolf0 -> wolf1; index vs landmark ground truth
    S, T = runner.mesh("tosca/wolf0.off"), runner.mesh("tosca/wolf1.off")
    gti = E.build_ground_truth(data, cases[0][1], "tosca/wolf0.off", "tosca/wolf1.off", S.n, T.n)
    gtl = E.build_ground_truth(data, cases[0][1].replace("index", "landmarks"), "tosca/wolf0.off",
                               "tosca/wolf1.off", S.n, T.n)
    lines.append("")
    for mode in modes:
        P, Q = runner.prepare("tosca/wolf0.off", mode), runner.prepare("tosca/wolf1.off", mode)
        if "error" in P or "error" in Q:
            continue
        res = symcorr.match(P["shape"], Q["shape"], mode=mode)
        sf, tf = res["source"]["feature_nodes"], res["target"]["feature_nodes"]
        DT = T.dist_from([f["surface_vertex"] for f in tf])
        DS = S.dist_from([f["surface_vertex"] for f in sf])
        perm = E.sym_permutation(os.path.join(data, "tosca/corrs/wolf.sym.info"), len(gti.LS))
        oracle, mirror = [], []
        for f in sf:
            j = int(np.argmin(DT[f["surface_vertex"], :]))
            oracle.append({"source": f["id"], "target": tf[j]["id"]})
            col = DS[gti.LS, sf.index(f)]
            k = int(np.argmin(col))
            if col[k] <= E.RHO * S.sqrt_area and perm[k] != k:
                j2 = int(np.argmin(DT[gti.LT[perm[k]], :]))
                if DT[gti.LT[perm[k]], j2] <= E.RHO * T.sqrt_area:  # a target feature sits on the swapped landmark
                    mirror.append({"source": f["id"], "target": tf[j2]["id"]})
        eo = E.evaluate(gti, oracle, sf, tf, S, T)
        em = E.evaluate(gti, mirror, sf, tf, S, T)
        ei = E.evaluate(gti, res["matches"], sf, tf, S, T)
        el = E.evaluate(gtl, res["matches"], sf, tf, S, T)
        agree = sum(1 for a, b in zip(ei["details"], el["details"])
                    if b["verdict"] != "unevaluable" and (a["verdict"] == "correct") == (b["verdict"] == "correct"))
        n_l = sum(1 for b in el["details"] if b["verdict"] != "unevaluable")
        ok &= eo["precision_strict"] is not None and eo["precision_strict"] >= 0.9
        ok &= em["precision_flip"] in (None, 1.0)
        lines.append("- wolf0→wolf1 [%s]: oracle (nearest target feature to the true image) P strict %s, R strict %s; "
                     "mirrored oracle (to the target feature on the swapped landmark, %d matches) P strict %s, "
                     "P flip %s; matcher: index GT "
                     "P strict %s vs landmark GT %s (%d/%d landmark-evaluable verdicts agree)." % (
                         mode, fmt(eo["precision_strict"]), fmt(eo["recall_strict"]), len(mirror),
                         fmt(em["precision_strict"]), fmt(em["precision_flip"]), fmt(ei["precision_strict"]),
                         fmt(el["precision_strict"]), agree, n_l))
    lines.append("")
    lines.append("Ground-truth logic self-check: **%s**" % ("PASS" if ok else "FAIL"))
    return {"ok": ok, "lines": lines}


# ----------------------------------------------------------------------------- main

def jsonable(o):
    if isinstance(o, dict):
        return {str(k): jsonable(v) for k, v in o.items()}
    if isinstance(o, (list, tuple)):
        return [jsonable(v) for v in o]
    if isinstance(o, (np.integer,)):
        return int(o)
    if isinstance(o, (np.floating, float)):
        return None if not math.isfinite(float(o)) else float(o)
    return o


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--data", default=os.path.normpath(os.path.join(REPO, "..", "shared", "data")))
    ap.add_argument("--modes", default="thesis,electors")
    ap.add_argument("--categories", default=",".join(DEFAULT_CATEGORIES),
                    help="comma-separated category names or patterns (shrec-*, composite-*, dense, all)")
    ap.add_argument("--out-md")
    ap.add_argument("--out-json")
    ap.add_argument("--quick", action="store_true", help="wolf0-1, cat0-1, shrec 1-2, 381-382, one composite")
    ap.add_argument("--listed-pairs", action="store_true",
                    help="SHREC'07 categories: only the pairs of pairs.tsv (default: every pair of the category's meshes)")
    ap.add_argument("--halves", default="tuning,validation",
                    help="which halves of the tuning/validation split to run (tuning, validation, mixed)")
    ap.add_argument("--self-check", action="store_true", help="only the ground-truth self-check (identity etc.)")
    ap.add_argument("--no-orientation", action="store_true", help="match with the orientation test off")
    ap.add_argument("--rho", type=float, default=E.RHO, help="landmark radius, × sqrt(area) (default 0.1)")
    ap.add_argument("--tau", type=float, default=E.TAU, help="correctness radius, × sqrt(area) (default 0.25)")
    ap.add_argument("--disable", default="", help="comma-separated pruning tests to switch off")
    ap.add_argument("--tolerances", default="", metavar="NAME=X,...",
                    help="pruning tolerances passed to symcorr.match (centricity, trunk_distance, path_length, "
                         "path_radius, rotation_distortion, ...)")
    ap.add_argument("--prepare-options", default="", metavar="NAME=X,...",
                    help="preparation options passed to symcorr.prepare (canonical_samples, trunk_min_pairs, ...)")
    ap.add_argument("--dense-options", default="", metavar="NAME=X,...",
                    help="options of symcorr.dense_map for the refined map (basis_size, samples, proxy_vertices, "
                         "anchor_share, ...)")
    ap.add_argument("--dense-references", action="store_true",
                    help="also score pyFM + ZoomOut (build/venv-bench, minutes a pair) and the bounding-box nearest "
                         "vertex on the dense pairs, and plot the cumulative error curves (--curves-png)")
    ap.add_argument("--curves-png", metavar="FILE", help="with --dense-references: cumulative error curves plot")
    ap.add_argument("--no-details", action="store_true", help="leave the wrong-match listing out of the Markdown")
    ap.add_argument("--no-dense-map", action="store_true",
                    help="do not score the dense map of same-class pairs (index / dense ground truth)")
    ap.add_argument("--skeleton-cache", metavar="DIR",
                    help="read/store the extracted skeletons in DIR (outside the repo) to speed up repeated runs; "
                         "the measured preparation times then exclude the skeleton")
    ap.add_argument("--keep-composites", metavar="DIR", help="keep the composite meshes in DIR (outside the repo)")
    ap.add_argument("--perturb", type=int, default=1, metavar="K",
                    help="match K copies of every pair, copy k >= 1 with seeded vertex noise of at most 1e-6 of the "
                         "bounding-box diagonal; tables are of copy 0, plus mean ± sd over the copies per category "
                         "(default 1: no perturbation)")
    args = ap.parse_args(argv)
    args.data = os.path.abspath(args.data)
    args.disable = [d for d in args.disable.split(",") if d]
    try:
        args.tolerances = {k: float(v) for k, v in (t.split("=", 1) for t in args.tolerances.split(",") if t)}
        args.prepare_options = {k: float(v) for k, v in
                                (t.split("=", 1) for t in args.prepare_options.split(",") if t)}
        args.dense_options = {k: (float(v) if k == "anchor_share" else int(v)) for k, v in
                              (t.split("=", 1) for t in args.dense_options.split(",") if t)}
    except ValueError:
        ap.error("--tolerances / --prepare-options / --dense-options want NAME=NUMBER,...")
    modes = [m for m in args.modes.split(",") if m]
    args.halves = [h for h in args.halves.split(",") if h]
    if any(h not in HALVES + ("mixed",) for h in args.halves):
        ap.error("--halves takes tuning, validation, mixed")
    if not os.path.exists(os.path.join(args.data, "pairs.tsv")):
        ap.error("no pairs.tsv in %s" % args.data)
    if args.skeleton_cache:
        sc = os.path.abspath(args.skeleton_cache)
        if sc == REPO or sc.startswith(REPO + os.sep):
            ap.error("--skeleton-cache must be outside the repository")
        os.makedirs(sc, exist_ok=True)
        args.skeleton_cache = sc
    if args.keep_composites:
        kc = os.path.abspath(args.keep_composites)
        if kc == REPO or kc.startswith(REPO + os.sep):
            ap.error("--keep-composites must be outside the repository")
        os.makedirs(kc, exist_ok=True)
        tmpdir = kc
    else:
        tmpdir = tempfile.mkdtemp(prefix="symcorr_eval_")
    t_start = time.perf_counter()
    runner = Runner(args.data, args, tmpdir)
    try:
        if args.self_check:
            sc = self_check(runner, modes)
            text = "# symcorr evaluation: self-check\n\n" + "\n".join(sc["lines"]) + "\n"
            text += "\nRuntime %.1f s.\n" % (time.perf_counter() - t_start)
            print(text)
            if args.out_md:
                open(args.out_md, "w").write(text)
            if args.out_json:
                json.dump({"format": "symcorr.evaluate/1", "self_check": sc}, open(args.out_json, "w"), indent=1)
            return 0 if sc["ok"] else 1
        jobs = build_jobs(args.data, [c for c in args.categories.split(",") if c], args.quick,
                          shrec_all_pairs=not args.listed_pairs, halves_wanted=args.halves)
        log("evaluate: %d pairs × %d modes, data %s, symcorr module %s" % (
            len(jobs), len(modes), args.data, os.path.dirname(symcorr.__file__)))
        all_rows = []
        for copy in range(max(1, args.perturb)):
            runner.set_copy(copy)
            for i, job in enumerate(jobs):
                for mode in modes:
                    log("[%s%d/%d] %s %s -> %s [%s]" % ("copy %d, " % copy if args.perturb > 1 else "", i + 1,
                                                       len(jobs), job.category, job.source, job.target, mode))
                    r = runner.run(job, mode)
                    all_rows.append(r)
                    if r.get("error"):
                        log("    ERROR %s (%.1f s)" % (r["error"], r["pair_s"]))
                    else:
                        log("    %d matches, %d evaluable, P strict %s, P flip %s, R %s%s, match %.1f ms, pair %.1f s" % (
                            r["matches"], r["evaluable"], fmt(r["precision_strict"]), fmt(r["precision_flip"]),
                            fmt(r["recall_strict"]), (", on props %d" % r["prop_matches"]) if r.get("composite") else "",
                            r["match_ms"], r["pair_s"]))
        runner.set_copy(0)
        rows = [r for r in all_rows if r["copy"] == 0]
        runtime = time.perf_counter() - t_start
        text, summary = render(rows, runner, modes, args, runtime)
        robust = None
        if args.perturb > 1:
            robust = robustness(all_rows, modes, args.perturb)
            text += "\n" + "\n".join(robustness_table(robust, modes, args.perturb)) + "\n"
        print(text)
        if args.out_md:
            with open(args.out_md, "w") as fh:
                fh.write(text)
        if args.curves_png:
            plot_curves(rows, args.curves_png)
        if args.out_json:
            doc = {"format": "symcorr.evaluate/1", "data": args.data, "modes": modes,
                   "orientation": not args.no_orientation, "disable": args.disable,
                   "rho": args.rho, "tau": args.tau, "runtime_s": runtime, "pairs": rows, "summary": summary,
                   "perturb": args.perturb, "robustness": robust,
                   "perturbed_pairs": [r for r in all_rows if r["copy"] != 0],
                   "prepare": [dict({k: v for k, v in p.items() if k != "shape"}, mesh=k[0], mode=k[1])
                               for k, p in runner.prepared.items()],
                   "composites": {k: v[2] for k, v in runner.composites.items()},
                   "landmark_coverage": [dict({a: b for a, b in c.items() if a != "scheme"}, mesh=k[0],
                                              mode=k[1], landmarks=k[2]) for k, c in runner.coverage.items()],
                   "feature_sanity": [{"mesh": k[0], "mode": k[1], "issues": v} for k, v in runner.sanity.items()],
                   "landmark_chirality": [{"mesh": k[0], "landmarks": k[1], "scheme_chirality": v[0], "orientation": v[1]}
                                          for k, v in runner.chirality.items()]}
            with open(args.out_json, "w") as fh:
                json.dump(jsonable(doc), fh, indent=1)
        log("evaluate: done in %.1f s" % runtime)
        return 0
    finally:
        if not args.keep_composites:
            shutil.rmtree(tmpdir, ignore_errors=True)


if __name__ == "__main__":
    sys.exit(main())
