#!/usr/bin/python3
"""Render a season with Dask (Debian's python3-distributed) instead of Slurm:
one task per shard, on a local cluster of worker processes or on a running
Dask scheduler (docs/seasons.md). Each task loads the season in its worker
and renders one shard; frames already complete on disk are kept, so a task
that Dask re-runs after a lost worker only renders what is missing. After
the shards, `verify` checks every frame; the exit code is 1 if any is
missing or broken.

    /usr/bin/python3 dask_season.py data/seasons/demo/season.json --workers 2
    /usr/bin/python3 dask_season.py season.json --scheduler-file sched.json --shards 400
"""

import argparse
import os
import sys

from dask.distributed import Client, LocalCluster, as_completed

import beeview.season


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("manifest", help="season manifest (JSON)")
    ap.add_argument("--shards", type=int, default=0, help="shards (default: 2 per worker)")
    ap.add_argument("--workers", type=int, default=2, help="worker processes of the local cluster")
    ap.add_argument("--scheduler-file", help="use a running Dask cluster (dask scheduler --scheduler-file F)")
    ap.add_argument("--demo-triangles", type=int, default=1_000_000, help="demo terrain size (manifests without a scene)")
    args = ap.parse_args()
    if args.workers < 1 or args.shards < 0:
        ap.error("need --workers >= 1 and --shards >= 1 (or 0: two per worker)")
    manifest = os.path.abspath(args.manifest)  # workers may run in another folder, or on another machine

    # Load once here: a bad manifest fails before any worker starts.
    season = beeview.season.Season(manifest, demo_triangles=args.demo_triangles)
    n = args.shards or 2 * args.workers
    print(f"season {args.manifest}: {season.total_frames} frames in {len(season.flights)} flights, {n} shards")

    if args.scheduler_file:
        client, cluster = Client(scheduler_file=args.scheduler_file), None
    else:  # loopback only: Dask listens on 0.0.0.0 unless told otherwise
        cluster = LocalCluster(n_workers=args.workers, threads_per_worker=1, processes=True, host="127.0.0.1",
                               dashboard_address="127.0.0.1:0", worker_dashboard_address="127.0.0.1:0")
        client = Client(cluster)
    try:
        futures = [client.submit(beeview.season.render_shard, manifest, i, n, args.demo_triangles,
                                 key=f"beeview-shard-{i}-of-{n}", pure=False, retries=2) for i in range(n)]
        for future in as_completed(futures):
            r = future.result()  # a shard that failed twice more raises here
            print(f"{future.key}: {r['items']} frames ({r['rendered']} rendered, {r['kept']} already complete), "
                  f"{r['seconds']:.2f} s")
    finally:
        client.close()
        if cluster is not None:
            cluster.close()

    problems = season.verify()
    for p in problems:
        print(f"{p['path']}: {p['what']}")
    if problems:
        print(f"{len(problems)} frames missing or invalid", file=sys.stderr)
        return 1
    print(f"all {season.total_frames} frames present and complete")
    return 0


if __name__ == "__main__":
    sys.exit(main())
