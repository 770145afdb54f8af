#!/usr/bin/env python3
"""Selection audit of the correspondence engine: is the search or the selection the bottleneck?

For every harness pair (the pairs of scripts/evaluate.py, copy 0) the search's candidates
(`symcorr.candidates`: the tree's leaves, lowest ICD first) are scored against the ground truth
(correct / wrong per pair, as the harness scores matches) and compared with the engine's result
(weighted vote + SA iteration):

* **result**: the engine's final correspondence;
* **oracle**: the candidate with most correct minus wrong pairs (what a perfect selection among the
  candidates could reach: when it is wrong too, the pruning tests or the ICD are to blame);
* **min ICD, longest** / **min ICD, ≥ longest − 1** / **min ICD**: simple alternative selections.

Per category the table gives correct / evaluable pairs of each rule, summed over the pairs.

    python3 scripts/selection_audit.py --skeleton-cache /tmp/skcache [--categories tosca-intra,quadruped-cross]
        [--tolerances NAME=X,...] [--out-md audit.md]
"""
import os
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)

import evaluate as EV  # noqa: E402  (imports symcorr, with the build/python fallback)
from evaluate import E, symcorr  # noqa: E402

RULES = ["result", "oracle", "min ICD, longest", "min ICD, >= longest - 1", "min ICD"]


def audit_pair(runner, job, args):
    """(result counts, candidate rows) of one pair; counts are (correct, evaluable)."""
    S = runner.mesh(job.base)
    T = runner.mesh(job.target)
    gt = E.build_ground_truth(runner.data, job.gt_spec, job.base, job.target, S.n, T.n)
    ps = runner.prepare(job.source, "thesis", job.gt_spec.split()[1])
    pt = runner.prepare(job.target, "thesis")
    if "error" in ps or "error" in pt:
        return None
    P, Q = ps["shape"], pt["shape"]
    res = symcorr.match(P, Q, tolerances=args.tolerances)
    src, tgt = res["source"], res["target"]
    every = [{"source": f["id"], "target": g["id"]} for f in src["feature_nodes"] for g in tgt["feature_nodes"]]
    ev = E.evaluate(gt, every, src["feature_nodes"], tgt["feature_nodes"], S, T,
                    human_n=S.n if job.composite else None, rho=args.rho, tau=args.tau)
    verdict = {(d["source"], d["target"]): d["verdict"] for d in ev["details"]}

    def score(pairs):
        v = [verdict.get((a, b)) for a, b in pairs]
        correct = sum(x == "correct" for x in v)
        return correct, correct + sum(x in ("wrong", "flip") for x in v)

    rows = []
    for pairs, icd in symcorr.candidates(P, Q, tolerances=args.tolerances):
        c, n = score(pairs)
        rows.append({"length": len(pairs), "icd": icd, "correct": c, "evaluable": n})
    return score([(m["source"], m["target"]) for m in res["matches"]]), rows


def select(rule, result, rows):
    if rule == "result":
        return result
    if not rows:
        return (0, 0)
    longest = max(r["length"] for r in rows)
    if rule == "oracle":
        best = max(rows, key=lambda r: (r["correct"] - (r["evaluable"] - r["correct"]), r["correct"]))
    elif rule == "min ICD, longest":
        best = min((r for r in rows if r["length"] == longest), key=lambda r: r["icd"])
    elif rule == "min ICD, >= longest - 1":
        best = min((r for r in rows if r["length"] >= longest - 1), key=lambda r: r["icd"])
    else:
        best = min(rows, key=lambda r: r["icd"])
    return best["correct"], best["evaluable"]


def main(argv=None):
    ap = EV.audit_arguments(__doc__.split("\n")[0],
                            ",".join(c for c in EV.DEFAULT_CATEGORIES if not c.startswith("composite")))
    t0 = time.perf_counter()
    args, runner, jobs = EV.audit_runner(ap, argv, "symcorr_selection_")
    totals, order = {}, []
    lines = ["| category | source | target | candidates | " + " | ".join(RULES) + " |",
             "|---|---|---|---:|" + "---:|" * len(RULES)]
    for job in jobs:
        out = audit_pair(runner, job, args)
        if out is None:
            continue
        result, rows = out
        picks = [select(rule, result, rows) for rule in RULES]
        if job.category not in totals:
            totals[job.category] = [[0, 0] for _ in RULES]
            order.append(job.category)
        for t, (c, n) in zip(totals[job.category], picks):
            t[0] += c
            t[1] += n
        lines.append("| %s | %s | %s | %d | %s |" % (job.category, EV.mesh_label(job.source), EV.mesh_label(job.target),
                                                     len(rows), " | ".join("%d/%d" % p for p in picks)))
        EV.log("%s %s -> %s: %s" % (job.category, job.source, job.target, picks))
    lines += ["", "Per category (correct / evaluable, summed over the pairs):", "",
              "| category | " + " | ".join(RULES) + " |", "|---|" + "---:|" * len(RULES)]
    for cat in order:
        lines.append("| %s | %s |" % (cat, " | ".join("%d/%d" % tuple(t) for t in totals[cat])))
    lines.append("\nRuntime %.1f s." % (time.perf_counter() - t0))
    EV.emit_report("Selection audit (thesis mode)", args, lines)
    return 0


if __name__ == "__main__":
    sys.exit(main())
