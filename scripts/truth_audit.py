#!/usr/bin/env python3
"""Truth audit of the correspondence search: which pruning tests reject the ground truth.

For every harness pair (the pairs of scripts/evaluate.py) the ground-truth correspondence of the
feature nodes is built from the benchmark's ground truth: each source feature is paired with the
target feature of smallest geodesic error that the harness would score as correct, greedily 1-1
by error. That correspondence is then walked through the search (`symcorr.explain`) once with all
tests and once per test alone, which gives, per test, how many true pairs it rejects given the
true pairs before them in search order. Its ICD is printed beside the ICD of the engine's result.

A test that rejects many true pairs is too strict (or measures the wrong thing); the vote and the
SA iteration can only pick among the candidates the tests let through.

    python3 scripts/truth_audit.py --skeleton-cache /tmp/skcache [--categories tosca-intra] [--mode thesis]
        [--tolerances trunk_distance=0.8] [--out-md audit.md]
"""
import os
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)

import evaluate as EV  # noqa: E402  (imports symcorr, with the build/python fallback)
from evaluate import E, np, symcorr  # noqa: E402

TESTS = ["kind", "centricity", "trunk_distance", "path_length", "path_radius", "topology", "symmetry", "spatial",
         "orientation"]


def truth_pairs(ev_all):
    """Greedy 1-1 by error over the all-pairs evaluation: the correct pairs of smallest error."""
    cands = sorted((d["error"], d["source"], d["target"]) for d in ev_all["details"] if d.get("verdict") == "correct")
    used_s, used_t, out = set(), set(), []
    for _, f, g in cands:
        if f in used_s or g in used_t:
            continue
        used_s.add(f)
        used_t.add(g)
        out.append((f, g))
    return sorted(out)


def audit_pair(runner, job, mode, args):
    S = runner.mesh(job.base)
    T = runner.mesh(job.target)
    gt = E.build_ground_truth(runner.data, job.gt_spec, job.base, job.target, S.n, T.n)
    ps = runner.prepare(job.source, mode, job.gt_spec.split()[1])
    pt = runner.prepare(job.target, mode)
    if "error" in ps or "error" in pt:
        return {"error": "prepare failed"}
    P, Q = ps["shape"], pt["shape"]
    res = symcorr.match(P, Q, mode=mode, tolerances=args.tolerances)
    src, tgt = res["source"], res["target"]
    every = [{"source": f["id"], "target": g["id"]} for f in src["feature_nodes"] for g in tgt["feature_nodes"]]
    human_n = S.n if job.composite else None
    ev_all = E.evaluate(gt, every, src["feature_nodes"], tgt["feature_nodes"], S, T, human_n=human_n,
                        rho=args.rho, tau=args.tau)
    ev_res = E.evaluate(gt, res["matches"], src["feature_nodes"], tgt["feature_nodes"], S, T, human_n=human_n,
                        rho=args.rho, tau=args.tau)
    truth = truth_pairs(ev_all)
    row = {"truth": truth, "n_truth": len(truth), "result": [(m["source"], m["target"]) for m in res["matches"]],
           "precision": ev_res["precision_strict"], "matches": len(res["matches"])}
    row["icd_truth"] = symcorr.icd(P, Q, truth) if len(truth) >= 2 else None
    row["icd_result"] = symcorr.icd(P, Q, row["result"]) if len(row["result"]) >= 2 else None
    allv = symcorr.explain(P, Q, truth, mode=mode, tolerances=args.tolerances)
    row["first_failures"] = {}
    for v in allv:
        if v["failed"]:
            row["first_failures"][v["failed"]] = row["first_failures"].get(v["failed"], 0) + 1
    row["alone"] = {}
    active = [t for t in TESTS if not (mode == "electors" and t in ("trunk_distance", "symmetry", "orientation"))]
    for t in active:
        others = [o for o in TESTS + ["bound"] if o != t]
        vs = symcorr.explain(P, Q, truth, mode=mode, disable=others, tolerances=args.tolerances)
        row["alone"][t] = sum(1 for v in vs if v["failed"])
    return row


def main(argv=None):
    ap = EV.audit_arguments(__doc__.split("\n")[0], ",".join(EV.DEFAULT_CATEGORIES))
    ap.add_argument("--mode", default="thesis")
    t0 = time.perf_counter()
    args, runner, jobs = EV.audit_runner(ap, argv, "symcorr_audit_")
    lines = ["| category | source | target | truth pairs | first failures (all tests) | " +
             " | ".join(TESTS) + " | ICD truth | ICD result | P strict |",
             "|---|---|---|---:|---|" + "---:|" * len(TESTS) + "---:|---:|---:|"]
    totals = {t: 0 for t in TESTS}
    n_truth = n_lower = n_cmp = 0
    for job in jobs:
        row = audit_pair(runner, job, args.mode, args)
        if "error" in row:
            continue
        n_truth += row["n_truth"]
        for t, c in row["alone"].items():
            totals[t] += c
        it, ir = row["icd_truth"], row["icd_result"]
        if it is not None and ir is not None:
            n_cmp += 1
            n_lower += it < ir
        ff = ", ".join("%s %d" % kv for kv in sorted(row["first_failures"].items())) or "-"
        lines.append("| %s | %s | %s | %d | %s | %s | %s | %s | %s |" % (
            job.category, EV.mesh_label(job.source), EV.mesh_label(job.target), row["n_truth"], ff,
            " | ".join(str(row["alone"].get(t, "-")) for t in TESTS), EV.fmt(it, 4), EV.fmt(ir, 4),
            EV.fmt(row["precision"])))
        EV.log("%s %s -> %s: truth %d, alone %s" % (job.category, job.source, job.target, row["n_truth"],
                                                    row["alone"]))
    lines += ["", "True pairs rejected by each test alone (sum over pairs, %d true pairs): " % n_truth +
              ", ".join("%s %d" % kv for kv in totals.items()),
              "Truth ICD below the result's ICD on %d of %d pairs. Runtime %.1f s." % (
                  n_lower, n_cmp, time.perf_counter() - t0)]
    EV.emit_report("Truth audit (%s mode)" % args.mode, args, lines)
    return 0


if __name__ == "__main__":
    sys.exit(main())
