"""Time of the dense surface map (docs/dense_map.md) per step, on real pairs read in place from
../shared/data: the per-shape preparation (symcorr.dense_shape: proxy, basis, heat solver) and the
pair's work after it (symcorr.dense_map_prepared: landmark map, ZoomOut, projection), best of
``--repeat`` runs. Prints a Markdown table for docs/benchmarks.md.

    PYTHONPATH=build/python /usr/bin/python3 scripts/bench_dense_time.py [--data DIR] [--repeat 3]
"""
import argparse
import os
import time

import symcorr

PAIRS = [("bcicp/faust/tr_reg_040.off", "bcicp/faust/tr_reg_041.off"), ("scape/mesh000.off", "scape/mesh001.off"),
         ("tosca/horse0.off", "tosca/horse5.off"), ("tosca/cat0.off", "tosca/cat1.off"),
         ("tosca/michael0.off", "tosca/michael1.off")]


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--data", default=os.path.join(here, "..", "..", "shared", "data"))
    ap.add_argument("--repeat", type=int, default=3)
    args = ap.parse_args()
    print("| pair | vertices | shape preparation ms (each) | landmark map ms | ZoomOut ms | projection ms "
          "| pair after preparation s |")
    print("|---|---:|---:|---:|---:|---:|---:|")
    for a, b in PAIRS:
        pa, pb = os.path.join(args.data, a), os.path.join(args.data, b)
        VS, FS = symcorr.read_mesh(pa)
        VT, FT = symcorr.read_mesh(pb)
        r = symcorr.match(pa, pb)
        sv = {f["id"]: f["surface_vertex"] for f in r["source"]["feature_nodes"]}
        tv = {f["id"]: f["surface_vertex"] for f in r["target"]["feature_nodes"]}
        pairs = [(sv[m["source"]], tv[m["target"]]) for m in r["matches"]]
        S, T = symcorr.dense_shape(VS, FS), symcorr.dense_shape(VT, FT)
        best, steps = None, None
        for _ in range(args.repeat):
            t0 = time.perf_counter()
            d = symcorr.dense_map_prepared(S, T, pairs)
            dt = time.perf_counter() - t0
            if best is None or dt < best:
                best, steps = dt, d["timings_ms"]
        print("| %s → %s | %d / %d | %.0f / %.0f | %.0f | %.0f | %.0f | %.2f |" % (
            os.path.basename(a)[:-4], os.path.basename(b)[:-4], len(VS), len(VT), S.prepare_ms, T.prepare_ms,
            steps["landmark_map"], steps["zoomout"], steps["projection"], best))


if __name__ == "__main__":
    main()
