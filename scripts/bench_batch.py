#!/usr/bin/env python3
"""Batch throughput of `symcorr.batch` (issue 19): pairs per second and memory per worker, with 1
and 2 Dask workers, 10 to 1000 pairs, cold and warm prepared-shape cache.

The library is the eight SCAPE meshes of the shared data (12.5k vertices, 25k faces), copied K
times into a temporary folder (distinct files, so every copy goes through the cache as a file of
its own; the data is never copied into the repository). Pairs are ordered pairs of distinct files
in a fixed shuffled order.

    PYTHONPATH=build/python /usr/bin/python3 scripts/bench_batch.py [--pairs 10,100,1000]
        [--workers 1,2] [--out-md table.md] [--plot docs/images/batch_throughput.png]

Prints a Markdown table (paste into docs/benchmarks.md).
"""
import argparse
import os
import random
import shutil
import sys
import tempfile
import time

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), ".."))
sys.path.insert(0, os.path.join(ROOT, "build", "python"))


def max_rss_mb():
    import resource

    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--data", default=os.path.join(ROOT, "..", "shared", "data"))
    ap.add_argument("--pairs", default="10,100,1000")
    ap.add_argument("--workers", default="1,2")
    ap.add_argument("--copies", type=int, default=5, help="copies of each mesh (default 5: 40 files)")
    ap.add_argument("--out-md")
    ap.add_argument("--plot")
    a = ap.parse_args()
    import symcorr
    from distributed import Client, LocalCluster

    from symcorr import batch

    meshes = sorted(os.path.join(a.data, "scape", f) for f in os.listdir(os.path.join(a.data, "scape"))
                    if f.endswith(".off"))
    if not meshes:
        sys.exit("no SCAPE meshes under " + a.data)
    work = tempfile.mkdtemp(prefix="symcorr_bench_batch_")
    try:
        files = []
        for k in range(a.copies):
            for m in meshes:
                f = os.path.join(work, "lib", f"c{k}_{os.path.basename(m)}")
                os.makedirs(os.path.dirname(f), exist_ok=True)
                shutil.copyfile(m, f)
                files.append(f)
        pairs = [(x, y) for x in files for y in files if x != y]
        random.Random(7).shuffle(pairs)
        sizes = [int(n) for n in a.pairs.split(",")]
        worker_counts = [int(n) for n in a.workers.split(",")]
        lines = []

        # Cold preparation of the distinct meshes, then a warm read of each.
        cache = os.path.join(work, "cache")
        t = time.perf_counter()
        for m in files[:len(meshes)]:
            symcorr.prepare(m, cache=cache)
        prep = (time.perf_counter() - t) / len(meshes)
        t = time.perf_counter()
        for m in files[:len(meshes)]:
            symcorr.prepare(m, cache=cache)
        warm_read = (time.perf_counter() - t) / len(meshes)
        entry_mb = sum(os.path.getsize(os.path.join(cache, e)) for e in os.listdir(cache)
                       if e.endswith(".symprep")) / len(meshes) / 2**20
        lines.append(f"Per shape (SCAPE, 25k faces): prepared in {prep:.2f} s; read from the cache in "
                     f"{1000 * warm_read:.1f} ms ({100 * warm_read / prep:.1f} % of preparing); entry "
                     f"{entry_mb:.2f} MB.")
        lines.append("")
        lines.append("| cache | workers | pairs | seconds | pairs/s | pairs/s per worker | peak memory per worker (MB) |")
        lines.append("|---|---:|---:|---:|---:|---:|---:|")
        rows = {}
        for workers in worker_counts:
            cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True, dashboard_address=None)
            client = Client(cluster)
            try:
                # Cold: an empty cache, the 40 files' preparation included (10 pairs touch most of them).
                for n in sizes:
                    for state in ("cold", "warm"):
                        if state == "cold" and n != sizes[0]:
                            continue
                        c = os.path.join(work, f"cache_cold_{workers}") if state == "cold" else cache
                        out = os.path.join(work, f"out_{state}_{workers}_{n}")
                        client.run(lambda: batch._SHAPES.clear())
                        t = time.perf_counter()
                        result = batch.run(pairs[:n], c, out, client=client)
                        dt = time.perf_counter() - t
                        bad = [r for r in result if r["status"] != "ok"]
                        if bad:
                            sys.exit(f"{len(bad)} pairs failed, first: {bad[0]['error']}")
                        mem = max(client.run(max_rss_mb).values())
                        rows[(state, workers, n)] = n / dt
                        lines.append(f"| {state} | {workers} | {n} | {dt:.2f} | {n / dt:.1f} | {n / dt / workers:.1f} | "
                                     f"{mem:.0f} |")
                        print(lines[-1], flush=True)
            finally:
                client.close()
                cluster.close()
        if len(worker_counts) >= 2 and ("warm", worker_counts[0], sizes[-1]) in rows:
            w0, w1 = worker_counts[0], worker_counts[1]
            lines.append("")
            lines.append(f"Warm, {sizes[-1]} pairs: {w1} workers {rows[('warm', w1, sizes[-1])] / rows[('warm', w0, sizes[-1])]:.2f}"
                         f"× the throughput of {w0}.")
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
            for workers in worker_counts:
                xs = [n for n in sizes if ("warm", workers, n) in rows]
                ax.plot(xs, [rows[("warm", workers, n)] for n in xs], "o-", label=f"{workers} worker(s), warm cache")
            ax.set_xscale("log")
            ax.set_xlabel("pairs in the batch")
            ax.set_ylabel("pairs / s")
            ax.set_title("symcorr.batch on SCAPE (25k faces)")
            ax.grid(alpha=0.3)
            ax.legend()
            fig.tight_layout()
            fig.savefig(a.plot, dpi=110)
    finally:
        shutil.rmtree(work, ignore_errors=True)


if __name__ == "__main__":
    main()
