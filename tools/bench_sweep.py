#!/usr/bin/python3
"""Wall time of a stress sweep in-process against a 2-worker Dask LocalCluster (and the local
process pool), and Dask's per-task overhead on the smallest configurations, batched or not.

    PYTHONPATH=build/python /usr/bin/python3 tools/bench_sweep.py [--max-faces N] [--repeats R]

Not a unit test: take timings under the build lock (flock /work/coord/build.lock ...), on an
otherwise quiet machine, and report the load (uptime) with them. Each figure is the median of
--repeats runs. The sweep is the default `subdivkit stress` sweep (108 configurations: 3
schemes x 3 bases x 12 placements, both precisions each) with --max-faces lowered from
4194304 so that it finishes in minutes; say which value you used.

busy = the sum of the configurations' own run times as their workers measured them
(t_config_ms); overhead per task = (wall time x workers - busy) / tasks: what a task costs
beyond its work, idle workers at the end of the sweep included.
"""

from __future__ import annotations

import argparse
import os
import statistics
import sys
import time

from subdivkit import sweep


def timed(fn, repeats):
    walls, result = [], None
    for _ in range(repeats):
        t0 = time.perf_counter()
        result = fn()
        walls.append(time.perf_counter() - t0)
    return statistics.median(walls), result


def busy_s(result):
    per_config = {r["config"]: float(r["t_config_ms"]) for r in result.rows}
    return sum(per_config.values()) / 1e3


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--max-faces", type=int, default=65536)
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--workers", type=int, default=2)
    args = ap.parse_args()
    from distributed import Client

    print(f"load before: {' '.join(f'{x:.2f}' for x in os.getloadavg())}")
    w = args.workers
    with sweep.local_cluster(n_workers=w) as lc, Client(lc) as client:
        runs = []
        for name, backend in (("in-process", dict(threads=w)),
                              ("processes", dict(client="processes", workers=w)),
                              ("dask", dict(client=client))):
            wall, result = timed(lambda: sweep.stress(max_faces=args.max_faces, **backend,
                                                      progress=False), args.repeats)
            assert not result.failed, result.failed
            runs.append((name, wall, result))
        ref = runs[0][2].values()
        assert all(r.values() == ref for _, _, r in runs), "backends disagree"
        n = runs[0][2].total
        one_thread = busy_s(runs[0][2])
        print(f"\nstress sweep, default options but --max-faces {args.max_faces}: {n} "
              f"configurations, {len(ref)} rows (identical on every backend), {w} workers, "
              f"median of {args.repeats} runs")
        print(f"{'backend':<11} {'wall s':>8} {'busy s':>8} {'overhead/task ms':>17} "
              f"{'speed-up':>9}")
        for name, wall, result in runs:
            over = max(0.0, wall * w - busy_s(result)) / n * 1e3
            print(f"{name:<11} {wall:8.2f} {busy_s(result):8.2f} {over:17.1f} "
                  f"{one_thread / wall:9.2f}")
        print("(speed-up: the in-process run's busy time, i.e. one configuration at a time, "
              "over the wall time)")

        print(f"\nsmallest configurations (--max-faces 4: level 0 only), {n} of them:")
        print(f"{'backend':<11} {'batch':>5} {'tasks':>5} {'wall s':>8} {'busy s':>8} "
              f"{'overhead/task ms':>17}")
        for name, backend in (("in-process", dict(threads=w)), ("dask", dict(client=client))):
            for batch in (1, 12):
                wall, result = timed(lambda: sweep.stress(max_faces=4, **backend, batch=batch,
                                                          progress=False), args.repeats)
                tasks = -(-n // batch)
                over = max(0.0, wall * w - busy_s(result)) / tasks * 1e3
                print(f"{name:<11} {batch:5d} {tasks:5d} {wall:8.3f} {busy_s(result):8.3f} "
                      f"{over:17.2f}")
    print(f"\nload after: {' '.join(f'{x:.2f}' for x in os.getloadavg())}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
