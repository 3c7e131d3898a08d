"""Fingerprint many files on a Dask cluster and store them, and join a store's shapes there
(docs/distributed.md).

    python3 -m shapeprint.distributed add STORE FILES... [--scheduler ADDRESS | --workers N]
    python3 -m shapeprint.distributed matrix STORE [--min R] [--block N] [--csv F] [...]

STORE is a store made by `shapeprint db init` (an SQLite file or a PostgreSQL URI); its parameters
are used. Workers fingerprint the files; with PostgreSQL each worker stores what it made (the
server takes concurrent writers), with SQLite the client stores the fingerprints in batches as
the single writer. Files whose name is already stored are skipped, so a run that was stopped
resumes where it was; a file that cannot be fingerprinted is named with its reason and skipped.
`matrix` tiles the store's resemblance matrix into blocks of N shapes; each worker reads the keys
of its two blocks from the store and sends back the pairs resembling at least R.
"""
import argparse
import csv
import os
import pathlib
import sys
import time

from . import _shapeprint

_stores = {}  # per worker process: one open store per location


def _store(location):
    if location not in _stores:
        _stores[location] = _shapeprint.Store(location)
    return _stores[location]


def _limit_threads(threads):
    _shapeprint.set_max_threads(threads)


def _fingerprint_file(location, path, write):
    """On a worker: (path, fingerprint or None, error or None); stored there when `write`."""
    try:
        store = _store(location)
        fingerprint = store.fingerprint(path)
        if write:
            try:
                store.add([fingerprint])
            except ValueError:
                # Stored already when this task ran before on a worker that was lost after its
                # transaction committed (Dask runs the task again): the file is in the store.
                if fingerprint.name not in store.names():
                    raise
            return path, None, None
        return path, fingerprint, None
    except (ValueError, OSError) as error:
        return path, None, str(error)


def add(location, files, scheduler=None, workers=2, batch=200, client=None, progress=True,
        threads_per_worker=None):
    """Fingerprints `files` on a Dask cluster and stores them in the store at `location`.

    The cluster: `client` (a distributed.Client), else the scheduler at `scheduler`, else a
    LocalCluster of `workers` processes sharing this machine's cores. `threads_per_worker` limits
    the threads of each worker's fingerprints (default: the cores each worker has). Returns
    {"stored", "already", "skipped": [(file, why)], "seconds"}.
    """
    from distributed import as_completed

    start = time.monotonic()
    location = str(location)
    store = _shapeprint.Store(location)
    stored = set(store.names())
    todo, names, skipped = [], set(), []
    for f in map(str, files):
        name = pathlib.Path(f).stem  # what the fingerprint will be called
        if name in stored:
            continue
        if name in names:
            skipped.append((f, f"another input is also named '{name}'"))
            continue
        names.add(name)
        todo.append(f)
    already = len(files) - len(todo) - len(skipped)
    write_on_workers = _shapeprint.is_server_location(location)

    client, cluster, owned = _cluster_client(client, scheduler, workers)
    if threads_per_worker is None and cluster is not None:
        threads_per_worker = max(1, (os.cpu_count() or 1) // workers)
    if threads_per_worker:
        client.run(_limit_threads, threads_per_worker)
    done, failed, pending = 0, 0, []
    try:
        futures = client.map(_fingerprint_file, [location] * len(todo), todo,
                             [write_on_workers] * len(todo), pure=False)
        for _, (path, fingerprint, error) in as_completed(futures, with_results=True):
            done += 1
            if error:
                failed += 1
                skipped.append((path, error))
                print(f"skipped {path}: {error}", file=sys.stderr)
            elif fingerprint is not None:
                pending.append(fingerprint)
                if len(pending) >= batch:
                    store.add(pending)
                    pending = []
            if progress and (done % 50 == 0 or done == len(todo)):
                print(f"fingerprinted {done} of {len(todo)}", file=sys.stderr)
        if pending:
            store.add(pending)
    finally:
        if owned:
            client.close()
            if cluster is not None:
                cluster.close()
    return {"stored": len(todo) - failed, "already": already, "skipped": skipped,
            "seconds": time.monotonic() - start}


def _block(location, rows, columns, min_resemblance):
    """On a worker: the pairs of one block of the matrix (Store.resemblance_block)."""
    return _store(location).resemblance_block(rows, columns, min_resemblance)


def _cluster_client(client, scheduler, workers):
    """(client, cluster we started or None, whether we own the client)."""
    from distributed import Client, LocalCluster

    if client is not None:
        return client, None, False
    if scheduler:
        return Client(scheduler), None, True
    cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                           dashboard_address=None)
    return Client(cluster), cluster, True


def matrix(location, min_resemblance=0.3, block=2000, scheduler=None, workers=2, client=None,
           progress=True):
    """The pairs of stored shapes whose estimated resemblance reaches `min_resemblance`, computed
    on a Dask cluster in blocks of `block` shapes (every pair once).

    Returns {"shapes", "blocks", "pairs": [(a, b, resemblance)] in the store's order,
    "seconds"}. The cluster as for add().
    """
    from distributed import as_completed

    if not 0 <= min_resemblance <= 1:
        raise ValueError(f"min_resemblance must be from 0 to 1, not {min_resemblance}")
    if block < 1:
        raise ValueError(f"block must be at least 1 shape, not {block}")
    start = time.monotonic()
    location = str(location)
    n = len(_shapeprint.Store(location))
    tiles = [((i, min(n, i + block)), (j, min(n, j + block)))
             for i in range(0, n, block) for j in range(i, n, block)]
    client, cluster, owned = _cluster_client(client, scheduler, workers)
    results = {}
    try:
        futures = {client.submit(_block, location, rows, columns, min_resemblance, pure=False):
                   (rows, columns) for rows, columns in tiles}
        for done, (future, pairs) in enumerate(as_completed(futures, with_results=True), 1):
            results[futures[future]] = pairs
            if progress and (done % 20 == 0 or done == len(tiles)):
                print(f"joined {done} of {len(tiles)} blocks", file=sys.stderr)
    finally:
        if owned:
            client.close()
            if cluster is not None:
                cluster.close()
    # In the store's order whatever order the blocks finished in: the result repeats.
    order = {name: k for k, name in enumerate(_shapeprint.Store(location).names())}
    pairs = sorted((p for tile in tiles for p in results[tile]),
                   key=lambda p: (order[p[0]], order[p[1]]))
    return {"shapes": n, "blocks": len(tiles), "pairs": pairs,
            "seconds": time.monotonic() - start}


def main(argv=None):
    parser = argparse.ArgumentParser(prog="python3 -m shapeprint.distributed",
                                     description=__doc__.split("\n\n")[0])
    commands = parser.add_subparsers(dest="command", required=True)
    command = commands.add_parser("add", help="fingerprint files on a Dask cluster and store them")
    command.add_argument("store", help="an SQLite file or a PostgreSQL URI made by `shapeprint db init`")
    command.add_argument("files", nargs="+", help="meshes, scans or .fp files")
    where = command.add_mutually_exclusive_group()
    where.add_argument("--scheduler", help="address of a running Dask scheduler (tcp://host:8786)")
    where.add_argument("--workers", type=int, default=2, help="local worker processes (default 2)")
    command.add_argument("--batch", type=int, default=200, help="shapes per SQLite transaction")
    command.add_argument("-q", "--quiet", action="store_true", help="no progress on stderr")
    join = commands.add_parser("matrix", help="the pairs of stored shapes resembling at least "
                               "--min, computed on a Dask cluster in blocks")
    join.add_argument("store", help="an SQLite file or a PostgreSQL URI made by `shapeprint db init`")
    join.add_argument("--min", type=float, default=0.3, help="least resemblance (default 0.3)")
    join.add_argument("--block", type=int, default=2000, help="shapes per block (default 2000)")
    join.add_argument("--csv", help="write a,b,resemblance rows here (default: stdout)")
    where = join.add_mutually_exclusive_group()
    where.add_argument("--scheduler", help="address of a running Dask scheduler (tcp://host:8786)")
    where.add_argument("--workers", type=int, default=2, help="local worker processes (default 2)")
    join.add_argument("-q", "--quiet", action="store_true", help="no progress on stderr")
    args = parser.parse_args(argv)
    try:
        if args.command == "matrix":
            return _print_matrix(args)
        result = add(args.store, args.files, scheduler=args.scheduler, workers=args.workers,
                     batch=args.batch, progress=not args.quiet)
    except (ValueError, OSError) as error:
        print(f"shapeprint: error: {error}", file=sys.stderr)
        return 1
    print(f"stored {result['stored']}, already stored {result['already']}, skipped "
          f"{len(result['skipped'])} in {result['seconds']:.1f} s", file=sys.stderr)
    return 1 if result["skipped"] else 0


def _print_matrix(args):
    result = matrix(args.store, min_resemblance=args.min, block=args.block,
                    scheduler=args.scheduler, workers=args.workers, progress=not args.quiet)
    out = open(args.csv, "w", encoding="utf-8", newline="") if args.csv else sys.stdout
    try:
        rows = csv.writer(out)  # quotes names holding commas
        rows.writerow(["a", "b", "resemblance"])
        for a, b, r in result["pairs"]:
            rows.writerow([a, b, f"{r:.4f}"])
    finally:
        if args.csv:
            out.close()
    print(f"{len(result['pairs'])} pairs resembling at least {args.min} among "
          f"{result['shapes']} shapes, {result['blocks']} blocks in {result['seconds']:.1f} s",
          file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
