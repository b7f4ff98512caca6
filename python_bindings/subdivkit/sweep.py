"""subdivkit.sweep: stress, compare and bench sweeps in-process, on a local process pool or on a
Dask cluster, resumable, with the same rows whatever runs them.

A sweep is the list of configurations a command iterates (``stress``: scheme x base x
placement; ``compare`` and ``bench``: scheme x base). The list and the work of one
configuration are defined once, in C++ (``_core.stress_plan`` and friends, the same code the
``subdivkit`` CLI runs); this module only decides where each configuration runs:

- ``client=None``: in this process, on ``threads`` threads (the C++ work releases the GIL);
- ``client="processes"``: on ``workers`` local worker processes;
- a ``dask.distributed.Client`` (or a scheduler address ``"tcp://host:8786"``): on its workers.

Rows go to the sweep's rows file (``output``, CSV) as each configuration finishes, one whole
block of rows per configuration; ``resume=True`` runs only the configurations the file lacks.
When the sweep ends the file is rewritten with the rows in configuration order, so a resumed
sweep ends with the same file as an uninterrupted one, whatever the backend (up to the timing
columns: ``worker`` and ``t_*``). A configuration whose worker process dies is retried once,
then reported failed with the reason; one that raises is reported failed at once (the same
input fails the same way). Either way the sweep goes on and says at the end what it could not
do (:attr:`SweepResult.failed`).

Dask is optional: without Debian's ``python3-dask`` and ``python3-distributed`` everything but
the Dask backend works, and that one says how to get them.

Command line (exit status 0: every configuration done; 1: some failed; 2: bad input or an
unreachable scheduler; 3: a file could not be written)::

    python3 -m subdivkit.sweep stress --scheduler tcp://host:8786 --resume -o stress.csv
"""

from __future__ import annotations

import argparse
import csv as _csv
import io as _io
import logging
import multiprocessing
import multiprocessing.connection
import os
import signal
import sys
import threading
import time
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field
from typing import Any, Callable, Optional, Sequence, Union

from . import _core

DASK_PACKAGES = "python3-dask python3-distributed"
DASK_HINT = (f"the Dask backend needs Dask: install Debian's {DASK_PACKAGES} "
             f"(sudo apt-get install {DASK_PACKAGES})")

#: Test-only fault injection, read by every worker when it starts a configuration: entries
#: separated by ``;``, each ``"<configuration key>"`` (kill the process running that
#: configuration with SIGKILL, every time) or ``"<key>@<path>"`` (only the first time: the file
#: at ``path`` records that it happened). Set it before the workers start.
KILL_ENV = "SUBDIVKIT_SWEEP_TEST_KILL"

_PLAN_MAKERS = {"stress": "stress_plan", "compare": "compare_plan", "bench": "bench_plan"}


class SweepError(Exception):
    """A sweep could not start or go on: bad options, an unreachable scheduler, no Dask."""


@dataclass
class SweepResult:
    """What a sweep did. ``rows``: every row now in the rows file (resumed ones included), in
    configuration order, as ``{column: CSV text}``; ``failed``: ``{configuration key: reason}``
    for what could not be done."""

    kind: str
    columns: list
    rows: list
    failed: dict = field(default_factory=dict)
    total: int = 0
    resumed: int = 0
    ran: int = 0
    seconds: float = 0.0
    output: Optional[str] = None

    def values(self, timings: bool = False) -> list:
        """The rows as tuples, without the timing columns (``worker``, ``t_*``) unless asked:
        what must be identical across backends."""
        keep = [c for c in self.columns if timings or not _core.is_timing_column(c)]
        return [tuple(r[c] for c in keep) for r in self.rows]

    def summary(self) -> str:
        done = self.total - len(self.failed)
        text = (f"{self.kind}: {done}/{self.total} configurations done ({self.resumed} from "
                f"the file, {self.ran} run now) in {self.seconds:.1f} s")
        if self.output:
            text += f"; rows in {self.output}"
        for key, reason in self.failed.items():
            text += f"\n  FAILED {key}: {reason}"
        return text


# --- what a worker runs ----------------------------------------------------------------------

_plans: dict = {}


def _plan(kind: str, options: dict):
    """The plan of ``kind`` with ``options``, made once per process."""
    if kind not in _PLAN_MAKERS or not hasattr(_core, _PLAN_MAKERS[kind]):
        raise SweepError(f"unknown sweep '{kind}' (expected "
                         f"{', '.join(k for k, f in _PLAN_MAKERS.items() if hasattr(_core, f))})")
    key = (kind, repr(sorted(options.items())))
    plan = _plans.get(key)
    if plan is None:
        plan = _plans[key] = getattr(_core, _PLAN_MAKERS[kind])(**options)
    return plan


def _worker_label() -> str:
    try:
        from distributed import get_worker
        return get_worker().address
    except (ImportError, ValueError):
        return _core.this_worker()


def _maybe_kill(key: str) -> None:
    for entry in os.environ.get(KILL_ENV, "").split(";"):
        target, _, marker = entry.partition("@")
        if target != key:
            continue
        if marker:
            try:
                os.close(os.open(marker, os.O_CREAT | os.O_EXCL | os.O_WRONLY))
            except FileExistsError:
                return
        os.kill(os.getpid(), signal.SIGKILL)


def run_batch(kind: str, options: dict, indices: Sequence[int]) -> list:
    """One task: runs configurations ``indices`` of the plan and returns, for each,
    ``(index, block, None)`` (block: its rows as the rows file holds them) or
    ``(index, None, reason)`` when it raised."""
    plan = _plan(kind, options)
    worker = _worker_label()
    out = []
    for i in indices:
        _maybe_kill(plan.keys[i])
        t0 = time.perf_counter()
        try:
            rows = plan.run(i)
        except (ValueError, RuntimeError, MemoryError, OSError) as e:
            out.append((i, None, f"{type(e).__name__}: {e}"))
            continue
        out.append((i, plan.block(i, rows, worker, (time.perf_counter() - t0) * 1e3), None))
    return out


# --- progress --------------------------------------------------------------------------------

def _duration(s: float) -> str:
    s = max(0, int(round(s)))
    return f"{s // 3600}h{s // 60 % 60:02d}m" if s >= 3600 else f"{s // 60}m{s % 60:02d}s"


class _Progress:
    def __init__(self, kind: str, total: int, done: int, to_run: int, enabled: bool):
        self.kind, self.total, self.done, self.to_run = kind, total, done, to_run
        self.failed = self.ran = 0
        self.enabled = enabled
        self.t0 = time.monotonic()

    def update(self, done: int, failed: int) -> None:
        self.ran += done + failed
        self.done += done
        self.failed += failed
        if not self.enabled:
            return
        elapsed = time.monotonic() - self.t0
        rate = self.ran / elapsed if elapsed > 0 else 0.0
        left = (self.to_run - self.ran) / rate if rate > 0 else float("inf")
        eta = _duration(left) if left != float("inf") else "?"
        sys.stderr.write(f"\r{self.kind}: {self.done}/{self.total} done, {self.failed} failed, "
                         f"{rate * 60:.1f}/min, {eta} left  ")
        sys.stderr.flush()

    def close(self) -> None:
        if self.enabled:
            sys.stderr.write("\n")
            sys.stderr.flush()


# --- backends --------------------------------------------------------------------------------
# Each takes the batches to run and `deliver(results)` (what run_batch returned) and
# `give_up(batch, reason)` for a batch whose worker died twice.

def _run_in_process(kind, options, batches, deliver, give_up, threads):
    # Each thread records its own results as soon as it has them; the first error (the rows
    # file could not be written) stops the threads from starting more.
    lock = threading.Lock()
    stop = threading.Event()

    def task(batch):
        if stop.is_set():
            return
        results = run_batch(kind, options, batch)
        with lock:
            try:
                deliver(results)
            except BaseException:
                stop.set()
                raise

    with ThreadPoolExecutor(max_workers=max(1, threads)) as pool:
        futures = [pool.submit(task, b) for b in batches]
    for f in futures:
        f.result()


def _pool_worker(conn, kind: str, options: dict) -> None:
    """A local worker process: runs the batches it is sent until it is sent None."""
    while True:
        batch = conn.recv()
        if batch is None:
            return
        conn.send(run_batch(kind, options, batch))


def _death(process) -> str:
    code = process.exitcode
    if code is not None and code < 0:
        try:
            return f"killed by {signal.Signals(-code).name}"
        except ValueError:
            return f"killed by signal {-code}"
    return f"exited with status {code}"


def _run_on_processes(kind, options, batches, deliver, give_up, workers):
    ctx = multiprocessing.get_context("spawn")
    pending = list(range(len(batches)))[::-1]  # a stack: pop() takes the first batch
    deaths: dict = {}
    idle: list = []
    busy: dict = {}  # connection -> (process, batch index)

    def start():
        parent, child = ctx.Pipe()
        p = ctx.Process(target=_pool_worker, args=(child, kind, options), daemon=True)
        p.start()
        child.close()
        idle.append((p, parent))

    for _ in range(max(1, min(workers, len(batches)))):
        start()
    try:
        while pending or busy:
            while pending and idle:
                p, conn = idle.pop()
                b = pending.pop()
                conn.send(batches[b])
                busy[conn] = (p, b)
            ready = multiprocessing.connection.wait(
                list(busy) + [p.sentinel for p, _ in busy.values()])
            for conn in [c for c in list(busy) if c in ready or busy[c][0].sentinel in ready]:
                p, b = busy.pop(conn)
                try:
                    results = conn.recv()
                except (EOFError, OSError):
                    results = None
                if results is not None:
                    deliver(results)
                    idle.append((p, conn))
                    continue
                p.join()
                conn.close()
                deaths[b] = deaths.get(b, 0) + 1
                reason = f"its worker process (pid {p.pid}) died: {_death(p)}"
                if deaths[b] <= 1:
                    pending.append(b)  # retried once, next
                else:
                    give_up(b, reason + ", on the retry as well")
                start()
    finally:
        for p, conn in idle + [(p, c) for c, (p, _) in busy.items()]:
            try:
                conn.send(None)
            except OSError:
                pass
        for p, conn in idle + [(p, c) for c, (p, _) in busy.items()]:
            p.join(timeout=5)
            if p.is_alive():
                p.kill()


def _import_distributed():
    try:
        import distributed
    except ImportError as e:
        raise SweepError(DASK_HINT) from e
    return distributed


def connect(address: str, timeout: float = 10.0):
    """A ``distributed.Client`` for the scheduler at ``address``; :class:`SweepError` naming
    the address when it cannot be reached within ``timeout`` seconds."""
    distributed = _import_distributed()
    quiet = [logging.getLogger(n) for n in ("distributed", "distributed.client",
                                            "distributed.comm", "distributed.core")]
    levels = [q.level for q in quiet]
    for q in quiet:
        q.setLevel(logging.CRITICAL)
    try:
        return distributed.Client(address, timeout=timeout, set_as_default=False)
    except (OSError, TimeoutError, ValueError) as e:
        detail = " ".join(str(e).split())
        raise SweepError(f"cannot reach the Dask scheduler at {address} within {timeout:g} s "
                         f"({detail})") from None
    finally:
        for q, level in zip(quiet, levels):
            q.setLevel(level)


#: The scheduler settings the sweep's retry rule needs: a task whose worker dies is retried
#: once (Dask's default: three times), and a worker holds only the tasks it is running (so a
#: dying worker takes no queued bystander's retry with it).
SCHEDULER_CONFIG = {"distributed.scheduler.allowed-failures": 1,
                    "distributed.scheduler.worker-saturation": 1.0}


def local_cluster(n_workers: int = 2, **kwargs):
    """A ``distributed.LocalCluster`` of ``n_workers`` single-threaded worker processes on the
    loopback address, its scheduler set up as :data:`SCHEDULER_CONFIG` says, its own log
    quiet but for errors that end it."""
    distributed = _import_distributed()
    import dask
    kwargs.setdefault("silence_logs", logging.CRITICAL)
    with dask.config.set(SCHEDULER_CONFIG):
        return distributed.LocalCluster(n_workers=n_workers, threads_per_worker=1,
                                        processes=True, host="127.0.0.1",
                                        dashboard_address=":0", **kwargs)


def _run_on_dask(kind, options, batches, deliver, give_up, client):
    distributed = _import_distributed()
    try:  # a lambda travels by value: the scheduler need not have subdivkit installed
        settings = client.run_on_scheduler(lambda dask_scheduler: (
            dask_scheduler.allowed_failures, float(dask_scheduler.WORKER_SATURATION)))
    except Exception as e:
        settings = (f"unknown ({type(e).__name__})", "unknown")
    if settings != (1, 1.0):
        logging.getLogger(__name__).warning(
            "the scheduler has allowed-failures %s and worker-saturation %s: a configuration "
            "whose worker dies is then not retried exactly once (start the scheduler with "
            "DASK_DISTRIBUTED__SCHEDULER__ALLOWED_FAILURES=1 and "
            "DASK_DISTRIBUTED__SCHEDULER__WORKER_SATURATION=1.0)", *settings)
    # As many tasks in flight as the cluster has threads: a worker then holds only the task it
    # runs, so when it dies no queued task is charged with its death.
    futures: dict = {}
    waiting = list(range(len(batches)))[::-1]
    done = distributed.as_completed(loop=client.loop)  # this client's, not a default one

    def top_up():
        slots = max(1, sum(client.nthreads().values()))
        while waiting and len(futures) < slots:
            n = waiting.pop()
            f = client.submit(run_batch, kind, options, list(batches[n]), pure=False)
            futures[f] = n
            done.add(f)

    top_up()
    for f in done:
        n = futures.pop(f)
        try:
            deliver(f.result())
        except distributed.KilledWorker as e:
            give_up(n, f"its worker died, on the retry as well ({e})")
        except Exception as e:  # the task could not run at all (e.g. not importable there)
            give_up(n, f"{type(e).__name__}: {e}")
        f.release()
        top_up()


# --- the sweep -------------------------------------------------------------------------------

Backend = Union[None, str, Any]


def run(kind: str, options: dict, client: Backend = None, output=None, resume: bool = False,
        batch: int = 1, threads: int = 0, workers: int = 0, progress: Optional[bool] = None,
        connect_timeout: float = 10.0) -> SweepResult:
    """Runs sweep ``kind`` (``"stress"``, ``"compare"``, ``"bench"``) of the plan made from
    ``options`` (the keyword arguments of ``_core.<kind>_plan``) on ``client``; see the module
    docstring. ``batch`` configurations go into one task (for small configurations whose run
    is shorter than a task's overhead); ``threads`` (in-process) and ``workers``
    (``"processes"``) default to every core; ``progress`` (None: when stderr is a terminal)
    shows done, failed, rate and time left on stderr."""
    if batch < 1:
        raise SweepError(f"batch {batch} is below 1")
    t0 = time.monotonic()
    plan = _plan(kind, options)
    journal = _core.SweepJournal(plan, None if output is None else os.fspath(output), resume)
    todo = [i for i in range(len(plan)) if not journal.done(i)]
    batches = [todo[k:k + batch] for k in range(0, len(todo), batch)]
    failed: dict = {}
    show = sys.stderr.isatty() if progress is None else progress
    prog = _Progress(kind, len(plan), journal.n_done, len(todo), show)

    def deliver(results):
        done = bad = 0
        for i, block, reason in results:
            if reason is None:
                journal.record(i, block)
                done += 1
            else:
                failed[i] = reason
                bad += 1
        prog.update(done, bad)

    def give_up(n, reason):
        for i in batches[n]:
            failed[i] = reason
        prog.update(0, len(batches[n]))

    cores = os.cpu_count() or 1
    own_client = None
    try:
        if client is None:
            _run_in_process(kind, options, batches, deliver, give_up, threads or cores)
        elif isinstance(client, str) and client == "processes":
            _run_on_processes(kind, options, batches, deliver, give_up, workers or cores)
        elif isinstance(client, str):
            own_client = client = connect(client, connect_timeout)
            _run_on_dask(kind, options, batches, deliver, give_up, client)
        else:
            _run_on_dask(kind, options, batches, deliver, give_up, client)
    finally:
        prog.close()
        if own_client is not None:
            own_client.close()
    journal.finish()
    columns = plan.header.split(",")
    rows = list(_csv.DictReader(_io.StringIO(journal.text())))
    return SweepResult(kind=kind, columns=columns, rows=rows,
                       failed={plan.keys[i]: failed[i] for i in sorted(failed)},
                       total=len(plan), resumed=journal.resumed, ran=len(todo),
                       seconds=time.monotonic() - t0,
                       output=None if output is None else os.fspath(output))


_RUN_DOC = """

    Backend and bookkeeping (keyword only): ``client`` (None, ``"processes"``, a
    ``dask.distributed.Client`` or a scheduler address), ``output`` (the rows file; None: rows
    in memory only), ``resume``, ``batch``, ``threads``, ``workers``, ``progress``,
    ``connect_timeout``; see :func:`run`. Returns a :class:`SweepResult`."""


def stress(schemes: Sequence[str] = ("midpoint", "centroid", "incenter"),
           bases: Sequence[str] = ("tetrahedron", "octahedron", "icosahedron"),
           precisions: Sequence[str] = ("float", "double"),
           radii: Sequence[float] = (1e-6, 1.0, 1e6), centres: Sequence = ("origin", "far"),
           rotations: int = 1, seed: int = 20240613, max_faces: int = 4_194_304,
           max_memory: int = 0, self_intersection_faces: int = 20_000, tolerance: float = 4.0,
           **backend) -> SweepResult:
    """``subdivkit stress`` as a sweep: one configuration per scheme x base x placement, each
    refining every precision (its rows: one per precision and level, the columns of
    ``subdivkit stress --format csv``). Arguments as for :func:`subdivkit.stress`;
    ``max_memory`` (bytes per configuration, 0: no limit) is the same on every worker, so
    the rows do not depend on where they ran."""
    options = dict(schemes=list(schemes), bases=list(bases), precisions=list(precisions),
                   radii=[float(r) for r in radii],
                   centres=[c if isinstance(c, str) else [float(x) for x in c] for c in centres],
                   rotations=rotations, seed=seed, max_faces=max_faces, max_memory=max_memory,
                   self_intersection_faces=self_intersection_faces, tolerance=tolerance)
    return run("stress", options, **backend)


def _names(x) -> str:
    return x if isinstance(x, str) else ",".join(x)


def _levels(x) -> str:
    if isinstance(x, str):
        return x
    if isinstance(x, int):
        return str(x)
    a, b = x
    return f"{a}-{b}"


def compare(schemes="ours", bases="tetrahedron", levels=(0, 5), normals="all", repeats: int = 1,
            quadrature_splits: int = 2, hausdorff_samples: int = 4096, normal_density: int = 4,
            **backend) -> SweepResult:
    """``subdivkit compare`` as a sweep: one configuration per scheme x base, its rows the
    levels (the columns of ``subdivkit compare --format csv``). Arguments as for
    :func:`subdivkit.compare`."""
    options = dict(schemes=_names(schemes), bases=_names(bases), levels=_levels(levels),
                   normals=_names(normals), repeats=repeats, quadrature_splits=quadrature_splits,
                   hausdorff_samples=hausdorff_samples, normal_density=normal_density)
    return run("compare", options, **backend)


def bench(schemes="all", bases="tetrahedron", levels=(0, 5), normals="all", repeats: int = 5,
          metric: str = "max_dev", render_size: int = 256, export: bool = True,
          **backend) -> SweepResult:
    """``subdivkit bench`` as a sweep: one configuration per scheme x base, its rows every
    level x normal method with the median time of each stage (the columns of ``subdivkit
    bench``'s CSV but ``pareto``, which depends on every row: see :func:`pareto_front`)."""
    options = dict(schemes=_names(schemes), bases=_names(bases), levels=_levels(levels),
                   normals=_names(normals), repeats=repeats, metric=metric,
                   render_size=render_size, export=export)
    return run("bench", options, **backend)


for _f in (stress, compare, bench):
    _f.__doc__ += _RUN_DOC


def pareto_front(result: SweepResult) -> list:
    """The bench rows no other row beats in both total time (``t_total_ms``) and ``error``,
    fastest first."""
    rows = sorted(result.rows, key=lambda r: (float(r["t_total_ms"]), float(r["error"])))
    front, best = [], float("inf")
    for r in rows:
        if float(r["error"]) < best:
            front.append(r)
            best = float(r["error"])
    return front


# --- command line ----------------------------------------------------------------------------

def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog="python3 -m subdivkit.sweep",
        description="Run a subdivkit stress, compare or bench sweep in-process, on local "
                    "worker processes or on a Dask cluster; rows are appended to -o as each "
                    "configuration finishes.")
    sub = p.add_subparsers(dest="kind", required=True)

    def common(s):
        where = s.add_mutually_exclusive_group()
        where.add_argument("--scheduler", metavar="ADDRESS",
                           help="Dask scheduler address, e.g. tcp://host:8786")
        where.add_argument("--processes", type=int, metavar="N",
                           help="run on N local worker processes")
        s.add_argument("--threads", type=int, default=0,
                       help="in-process threads (default: every core)")
        s.add_argument("-o", "--output", required=True, help="rows file (CSV)")
        s.add_argument("--resume", action="store_true",
                       help="keep the rows already in -o and run only what is missing")
        s.add_argument("--batch", type=int, default=1,
                       help="configurations per task (default 1)")
        s.add_argument("--connect-timeout", type=float, default=10.0,
                       help="seconds to wait for the scheduler (default 10)")

    def csv_list(t=str):
        return lambda s: [t(x) for x in s.split(",") if x]

    s = sub.add_parser("stress", help="numerical stress test (subdivkit stress)")
    s.add_argument("--schemes", type=csv_list(), default=["midpoint", "centroid", "incenter"])
    s.add_argument("--bases", type=csv_list(), default=["tetrahedron", "octahedron", "icosahedron"])
    s.add_argument("--precisions", type=csv_list(), default=["float", "double"])
    s.add_argument("--radii", type=csv_list(float), default=[1e-6, 1.0, 1e6])
    s.add_argument("--centres", type=csv_list(), default=["origin", "far"],
                   help="origin, far or x:y:z")
    s.add_argument("--rotations", type=int, default=1)
    s.add_argument("--seed", type=int, default=20240613)
    s.add_argument("--max-faces", type=int, default=4_194_304)
    s.add_argument("--max-memory", type=float, default=0,
                   help="MiB per configuration (default: no limit, the same on every worker)")
    s.add_argument("--self-intersection-faces", type=int, default=20_000)
    s.add_argument("--tolerance", type=float, default=4.0)
    common(s)

    for name, schemes, repeats in (("compare", "midpoint,centroid,incenter,sqrt3", 1),
                                   ("bench", "all", 5)):
        s = sub.add_parser(name, help=f"subdivkit {name}")
        s.add_argument("--schemes", default=schemes)
        s.add_argument("--bases", default="tetrahedron")
        s.add_argument("--levels", default="0-5")
        s.add_argument("--normals", default="all")
        s.add_argument("--repeats", type=int, default=repeats)
        if name == "compare":
            s.add_argument("--hausdorff-samples", type=int, default=4096)
            s.add_argument("--quadrature-splits", type=int, default=2)
            s.add_argument("--normal-density", type=int, default=4)
        else:
            s.add_argument("--metric", default="max_dev")
            s.add_argument("--render-size", type=int, default=256)
            s.add_argument("--no-export", action="store_true")
        common(s)
    return p


def _centre(text: str):
    if text in ("origin", "far"):
        return text
    parts = text.split(":")
    try:
        if len(parts) == 3:
            return [float(x) for x in parts]
    except ValueError:
        pass
    raise SweepError(f"--centres: '{text}' is not origin, far or x:y:z (e.g. 1e6:0:0)")


def main(argv: Optional[Sequence[str]] = None) -> int:
    args = _parser().parse_args(argv)
    backend = dict(output=args.output, resume=args.resume, batch=args.batch,
                   threads=args.threads, connect_timeout=args.connect_timeout)
    if args.scheduler:
        backend["client"] = args.scheduler
    elif args.processes is not None:
        if args.processes < 1:
            print(f"subdivkit.sweep: error: --processes {args.processes} is below 1",
                  file=sys.stderr)
            return 2
        backend.update(client="processes", workers=args.processes)
    try:
        if args.kind == "stress":
            if args.max_memory < 0:
                raise SweepError(f"--max-memory {args.max_memory:g} is negative")
            result = stress(args.schemes, args.bases, args.precisions, args.radii,
                            [_centre(c) for c in args.centres], args.rotations, args.seed,
                            args.max_faces, int(args.max_memory * 1024 * 1024),
                            args.self_intersection_faces, args.tolerance, **backend)
        elif args.kind == "compare":
            result = compare(args.schemes, args.bases, args.levels, args.normals, args.repeats,
                             args.quadrature_splits, args.hausdorff_samples,
                             args.normal_density, **backend)
        else:
            result = bench(args.schemes, args.bases, args.levels, args.normals, args.repeats,
                           args.metric, args.render_size, not args.no_export, **backend)
    except (SweepError, ValueError) as e:
        print(f"subdivkit.sweep: error: {' '.join(str(e).split())}", file=sys.stderr)
        return 2
    except OSError as e:
        print(f"subdivkit.sweep: error: {' '.join(str(e).split())}", file=sys.stderr)
        return 3
    except Exception as e:  # e.g. a Dask error the sweep cannot recover from
        detail = " ".join(str(e).split())
        print(f"subdivkit.sweep: error: {type(e).__name__}: {detail}", file=sys.stderr)
        return 1
    print(result.summary())
    return 1 if result.failed else 0


if __name__ == "__main__":
    # Run the imported module's main, so that what Dask pickles names subdivkit.sweep, not
    # __main__ (which the workers could not import).
    from subdivkit.sweep import main as _main
    sys.exit(_main())
