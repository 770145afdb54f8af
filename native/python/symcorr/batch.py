"""Batch matching over a shape library, serially or on Dask distributed.

The work units are ``prepare(shape)`` — one per distinct mesh, its result stored in the
prepared-shape cache — and ``match(pair)``, which runs once both of its shapes are prepared and
writes the pair's result JSON. The cache directory is the only state the workers share: every
file (cache entry, result, summary) is written under a temporary name and renamed, so workers
never see or leave half a file, and two batches sharing one cache do not corrupt it.

The run is resumable: a pair whose result file exists (and parses) is not matched again, so a
batch that was killed completes only the rest when run again. A pair that fails is reported in
the summary with its error and never stops the batch.

Python::

    from symcorr import batch
    rows = batch.run([("a.off", "b.off"), ("a.off", "c.off")], "cache/", "out/")   # LocalCluster
    rows = batch.run(pairs, "cache/", "out/", client=my_client)    # any distributed.Client
    rows = batch.run(pairs, "cache/", "out/", serial=True)         # in this process, no Dask

Command line (the flags of ``symcorr batch``, plus where to run)::

    python -m symcorr.batch --cache DIR --out DIR (--pairs FILE | --one-vs-all S T... | --all-pairs M...)
                            [--mode thesis|electors] [--workers N | --scheduler ADDRESS | --serial]
"""
import argparse
import hashlib
import json
import os
import sys
import time

SUMMARY_COLUMNS = ("source", "target", "result", "status", "matches", "seconds", "error")


# --- pairs and result names ----------------------------------------------------------------------

def read_pairs_file(path):
    """Pairs of a pairs file: one ``SOURCE TARGET`` per line, ``#`` comments, paths relative to
    the file's folder (the format of ``symcorr batch --pairs``)."""
    folder = os.path.dirname(os.fspath(path))
    pairs = []
    with open(path, encoding="utf-8") as f:
        for number, line in enumerate(f, 1):
            fields = line.split("#", 1)[0].split()
            if not fields:
                continue
            if len(fields) < 2:
                raise ValueError(f"pairs file '{path}', line {number}: expected SOURCE TARGET")
            pairs.append(tuple(p if os.path.isabs(p) or not folder else os.path.join(folder, p) for p in fields[:2]))
    if not pairs:
        raise ValueError(f"pairs file '{path}' lists no pair")
    return pairs


def one_vs_all(source, targets):
    return [(source, t) for t in targets]


def all_pairs(meshes):
    return [(meshes[i], meshes[j]) for i in range(len(meshes)) for j in range(i + 1, len(meshes))]


def _stem(path):
    return os.path.splitext(os.path.basename(os.fspath(path)))[0]


def result_names(pairs, out_dir):
    """(source, target, result file) per distinct pair: ``OUT/<source stem>--<target stem>.json``,
    with a hash of the two paths appended where stems collide."""
    base = [f"{_stem(s)}--{_stem(t)}" for s, t in pairs]
    count = {}
    for b in base:
        count[b] = count.get(b, 0) + 1
    jobs, seen = [], set()
    for (s, t), b in zip(pairs, base):
        name = b
        if count[b] > 1:
            digest = hashlib.sha1((os.path.abspath(s) + "\n" + os.path.abspath(t)).encode()).hexdigest()[:8]
            name = f"{b}-{digest}"
        if name in seen:
            continue
        seen.add(name)
        jobs.append((os.fspath(s), os.fspath(t), os.path.join(os.fspath(out_dir), name + ".json")))
    return jobs


# --- work units (run on the workers) -------------------------------------------------------------

def _write_atomically(path, text):
    tmp = f"{path}.part-{os.getpid()}-{time.monotonic_ns()}"
    try:
        with open(tmp, "w", encoding="utf-8") as f:
            f.write(text)
        os.replace(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.remove(tmp)


def existing_result(path):
    """Number of matches of a result written earlier, or None when there is no usable one."""
    try:
        with open(path, encoding="utf-8") as f:
            data = json.load(f)
        return len(data["matches"]) if isinstance(data.get("matches"), list) else None
    except (OSError, ValueError, KeyError, AttributeError):
        return None


def prepare_unit(mesh, cache_dir, mode="thesis"):
    """Prepare one mesh into the cache. Returns None, or the error message when it failed."""
    import symcorr

    try:
        symcorr.prepare(mesh, mode=mode, cache=cache_dir)
        return None
    except Exception as e:  # reported per pair, never raised into the scheduler
        return f"{type(e).__name__}: {e}"


_SHAPES = {}  # per worker process: the last prepared shapes read, by file stamp (see _shape)
_SHAPES_SIZE = 16


def _shape(path, cache_dir, mode):
    """Prepared shape of a file through the cache, kept in this process while its file is unchanged
    (a one-vs-all source is read once per worker)."""
    import symcorr

    st = os.stat(path)
    key = (os.path.realpath(path), st.st_size, st.st_mtime_ns, os.path.abspath(cache_dir), mode)
    shape = _SHAPES.pop(key, None)
    if shape is None:
        shape = symcorr.prepare(path, mode=mode, cache=cache_dir)
    _SHAPES[key] = shape  # most recent last
    while len(_SHAPES) > _SHAPES_SIZE:
        _SHAPES.pop(next(iter(_SHAPES)))
    return shape


def match_unit(source, target, result, cache_dir, mode="thesis", *prepare_errors):
    """Match one pair through the cache and write its result JSON; returns the summary row."""
    import symcorr

    start = time.perf_counter()
    row = {"source": source, "target": target, "result": result, "status": "ok", "matches": "", "error": ""}
    done = existing_result(result)
    if done is not None:
        row.update(status="done", matches=done)
    else:
        errors = [e for e in prepare_errors if e]
        try:
            if errors:
                raise RuntimeError(errors[0])
            P = _shape(source, cache_dir, mode)
            Q = _shape(target, cache_dir, mode)
            # The native JSON text as it is (what symcorr.match parses), with symcorr.match's defaults.
            text = symcorr._native._match_prepared(P, Q, mode, True, True, 300000, [], {})
            _write_atomically(result, text)
            row["matches"] = len(json.loads(text)["matches"])
        except Exception as e:
            row.update(status="failed", error=str(e).replace("\t", " ").replace("\n", " "))
    row["seconds"] = round(time.perf_counter() - start, 3)
    return row


def match_chunk(units, cache_dir, mode, meshes, *prepare_errors):
    """``match_unit`` for several pairs; ``prepare_errors`` are those of ``meshes``, in order."""
    errors = dict(zip(meshes, prepare_errors))
    return [match_unit(s, t, res, cache_dir, mode, errors[s], errors[t]) for s, t, res in units]


# --- driver --------------------------------------------------------------------------------------

def write_summary(rows, out_dir):
    lines = ["\t".join(SUMMARY_COLUMNS)]
    for r in rows:
        lines.append("\t".join(str(r[c]) for c in SUMMARY_COLUMNS))
    path = os.path.join(os.fspath(out_dir), "summary.tsv")
    _write_atomically(path, "\n".join(lines) + "\n")
    return path


def run(pairs, cache_dir, out_dir, client=None, mode="thesis", serial=False, workers=None, progress=None):
    """Match every pair; returns the summary rows (dicts with the columns of ``summary.tsv``) in
    the order of ``pairs``.

    ``client``: a ``distributed.Client`` to run on; None starts a ``LocalCluster`` with
    ``workers`` single-threaded worker processes (default: the CPU count) for this call.
    ``serial=True`` runs in this process without Dask (same results). ``progress(done, total,
    row)`` is called as pairs finish.
    """
    cache_dir, out_dir = os.fspath(cache_dir), os.fspath(out_dir)
    os.makedirs(cache_dir, exist_ok=True)
    os.makedirs(out_dir, exist_ok=True)
    jobs = result_names(pairs, out_dir)
    rows = [None] * len(jobs)
    finished = 0

    def report(i, row):
        nonlocal finished
        rows[i] = row
        finished += 1
        if progress:
            progress(finished, len(jobs), row)
        if finished % 16 == 0 or finished == len(jobs):
            write_summary([r for r in rows if r is not None], out_dir)

    # Pairs done by an earlier run cost no task at all.
    todo = []
    for i, (s, t, res) in enumerate(jobs):
        done = existing_result(res)
        if done is not None:
            report(i, {"source": s, "target": t, "result": res, "status": "done", "matches": done, "seconds": 0.0,
                       "error": ""})
        else:
            todo.append(i)
    meshes = sorted({m for i in todo for m in jobs[i][:2]})

    if serial:  # each shape prepared when a pair first needs it, so results come out early
        errors = {}
        for i in todo:
            s, t, res = jobs[i]
            for m in (s, t):
                if m not in errors:
                    errors[m] = prepare_unit(m, cache_dir, mode)
            report(i, match_unit(s, t, res, cache_dir, mode, errors[s], errors[t]))
    elif todo:
        own_cluster = None
        if client is None:
            from distributed import Client, LocalCluster

            own_cluster = LocalCluster(n_workers=workers or os.cpu_count() or 1, threads_per_worker=1,
                                       processes=True, dashboard_address=None)
            client = Client(own_cluster)
        try:
            from distributed import as_completed

            prepared = {m: client.submit(prepare_unit, m, cache_dir, mode, key=f"prepare-{_task_id(m, mode)}",
                                         pure=False) for m in meshes}
            # Pairs go to the workers in small chunks: one task per pair costs the scheduler more
            # than the match itself once the shapes are in the cache (about 3 ms a pair).
            n_workers = max(1, len(client.scheduler_info().get("workers", {})))
            size = max(1, min(32, len(todo) // (8 * n_workers)))
            futures = {}
            for c in range(0, len(todo), size):
                chunk = todo[c:c + size]
                units = [jobs[i] for i in chunk]
                needs = sorted({m for s, t, _ in units for m in (s, t)})
                f = client.submit(match_chunk, units, cache_dir, mode, needs, *[prepared[m] for m in needs],
                                  key=f"match-{_task_id(units[0][2], mode)}", pure=False)
                futures[f] = chunk
            for f in as_completed(list(futures)):
                chunk = futures[f]
                try:
                    chunk_rows = f.result()
                except Exception as e:  # a worker lost too often, a scheduler failure
                    chunk_rows = [{"source": s, "target": t, "result": res, "status": "failed", "matches": "",
                                   "seconds": 0.0, "error": f"{type(e).__name__}: {e}"}
                                  for s, t, res in (jobs[i] for i in chunk)]
                for i, row in zip(chunk, chunk_rows):
                    report(i, row)
        finally:
            if own_cluster is not None:
                client.close()
                own_cluster.close()
    write_summary(rows, out_dir)
    return rows


def _task_id(text, mode):
    return hashlib.sha1(f"{mode}\n{os.path.abspath(text)}\n{time.monotonic_ns()}".encode()).hexdigest()[:16]


# --- command line --------------------------------------------------------------------------------

def main(argv=None):
    p = argparse.ArgumentParser(prog="python -m symcorr.batch",
                                description="Match many pairs through the prepared-shape cache on Dask distributed "
                                            "(flags as for 'symcorr batch').")
    p.add_argument("meshes", nargs="*")
    p.add_argument("--cache", required=True, help="prepared-shape cache directory")
    p.add_argument("--out", required=True, help="result folder")
    which = p.add_mutually_exclusive_group(required=True)
    which.add_argument("--pairs", help="pairs file: SOURCE TARGET per line")
    which.add_argument("--one-vs-all", action="store_true", help="first mesh against each of the others")
    which.add_argument("--all-pairs", action="store_true", help="every unordered pair of the meshes")
    p.add_argument("--mode", default="thesis", choices=("thesis", "electors"))
    where = p.add_mutually_exclusive_group()
    where.add_argument("--scheduler", help="address of a running Dask scheduler (tcp://host:8786)")
    where.add_argument("--workers", type=int, help="worker processes of the local cluster (default: CPU count)")
    where.add_argument("--serial", action="store_true", help="run in this process, without Dask")
    a = p.parse_args(argv)
    if a.pairs:
        if a.meshes:
            p.error("--pairs FILE takes no MESH arguments")
        pairs = read_pairs_file(a.pairs)
    elif a.one_vs_all:
        if len(a.meshes) < 2:
            p.error("--one-vs-all expects SOURCE and at least one TARGET")
        pairs = one_vs_all(a.meshes[0], a.meshes[1:])
    else:
        if len(a.meshes) < 2:
            p.error("--all-pairs expects at least two meshes")
        pairs = all_pairs(a.meshes)
    if a.workers is not None and a.workers < 1:
        p.error("--workers must be >= 1")
    client = None
    if a.scheduler:
        from distributed import Client

        client = Client(a.scheduler)

    def show(done, total, row):
        what = f"FAILED: {row['error']}" if row["status"] == "failed" else f"{row['matches']} matches" + (
            " (done earlier)" if row["status"] == "done" else "")
        print(f"[{done}/{total}] {row['source']} -> {row['target']}: {what}, {row['seconds']} s", flush=True)

    rows = run(pairs, a.cache, a.out, client=client, mode=a.mode, serial=a.serial, workers=a.workers, progress=show)
    failed = sum(r["status"] == "failed" for r in rows)
    print(f"{len(rows)} pairs: {sum(r['status'] == 'ok' for r in rows)} matched, "
          f"{sum(r['status'] == 'done' for r in rows)} done earlier, {failed} failed -> "
          f"{os.path.join(a.out, 'summary.tsv')}")
    return 3 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
