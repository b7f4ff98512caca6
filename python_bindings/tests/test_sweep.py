"""subdivkit.sweep: the same rows whatever runs them (in-process, local processes, a Dask
LocalCluster on the loopback address), checked against the one-shot reports of
subdivkit.stress_report / subdivkit.compare_report (run_stress / run_sweep, a second code path);
worker deaths injected through the test-only hook; interrupted sweeps resumed; an unreachable
scheduler; no Dask installed."""

from __future__ import annotations

import csv
import io
import os
import socket
import subprocess
import sys
import time
from pathlib import Path

import pytest

import subdivkit
from subdivkit import _core, sweep

STRESS = dict(schemes=["midpoint", "incenter"], bases=["tetrahedron", "octahedron"],
              radii=[1.0, 1e6], centres=["origin"], rotations=0, max_faces=2048)
COMPARE = dict(schemes="midpoint,centroid,incenter,sqrt3", bases="tetrahedron", levels=(0, 3),
               hausdorff_samples=256)
COMPARE_CLI = ["--schemes", "midpoint,centroid,incenter,sqrt3", "--levels", "0-3",
               "--hausdorff-samples", "256"]


def csv_values(text: str) -> list:
    """Rows of a CSV text as tuples, without the timing columns (worker, t_*)."""
    rows = list(csv.DictReader(io.StringIO(text)))
    keep = [c for c in (rows[0] if rows else []) if not _core.is_timing_column(c)]
    return [tuple(r[c] for c in keep) for r in rows]


def own_columns(values: list, n: int) -> list:
    """The first n (the command's own) columns of each row."""
    return [v[:n] for v in values]


@pytest.fixture(scope="module")
def cluster():
    pytest.importorskip("distributed")
    from distributed import Client
    with sweep.local_cluster(n_workers=2) as lc, Client(lc) as client:
        yield client


@pytest.fixture(scope="module")
def reference():
    """The in-process sweeps, and the one-shot reports they must agree with."""
    return {"stress": sweep.stress(**STRESS, threads=2),
            "compare": sweep.compare(**COMPARE, threads=2)}


def test_in_process_rows_are_the_one_shot_reports(reference):
    stress_csv = subdivkit.stress_report(**STRESS, format="csv")
    got = reference["stress"].values()
    want = csv_values(stress_csv)
    assert got and own_columns(got, len(want[0])) == want
    n_timing = sum(_core.is_timing_column(c) for c in reference["compare"].columns)
    assert n_timing >= 4  # t_normals_* ..., t_subdivide_ms, t_metrics_ms, worker, t_config_ms
    compare_csv = subdivkit.compare_report(**COMPARE, format="csv")
    want = csv_values(compare_csv)
    assert own_columns(reference["compare"].values(), len(want[0])) == want
    # Negative control: other options give other rows, so the comparisons can fail.
    other = csv_values(subdivkit.compare_report(**{**COMPARE, "levels": (0, 2)}, format="csv"))
    assert own_columns(reference["compare"].values(), len(want[0])) != other


def test_dask_rows_equal_the_in_process_rows(cluster, reference, tmp_path):
    for kind, options in (("stress", STRESS), ("compare", COMPARE)):
        out = tmp_path / f"{kind}.csv"
        result = getattr(sweep, kind)(**options, client=cluster, output=out)
        assert not result.failed
        assert result.values() == reference[kind].values(), kind
        assert csv_values(out.read_text()) == reference[kind].values()
        workers = {r["worker"] for r in result.rows}
        assert all(w.startswith("tcp://127.0.0.1:") for w in workers), workers
        assert all(float(r["t_config_ms"]) > 0 for r in result.rows)


def test_module_command_on_a_scheduler_address(cluster, reference, tmp_path):
    """`python3 -m subdivkit.sweep ... --scheduler tcp://...` (its own Client, no default)."""
    out = tmp_path / "c.csv"
    r = run_module("compare", *COMPARE_CLI, "--scheduler", cluster.scheduler.address,
                   "--resume", "-o", str(out))
    assert r.returncode == 0, r.stderr
    assert "4/4 configurations done" in r.stdout
    assert csv_values(out.read_text()) == reference["compare"].values()


def test_process_pool_rows_equal_the_in_process_rows(reference):
    result = sweep.compare(**COMPARE, client="processes", workers=2)
    assert not result.failed and result.values() == reference["compare"].values()
    assert {r["worker"] for r in result.rows} != {r["worker"] for r in reference["compare"].rows}


def check_fault_run(result, reference, marker: Path, once: str, always: str):
    assert marker.exists(), "the hook never killed a worker at " + once
    assert list(result.failed) == [always]
    assert "died" in result.failed[always] and "retry" in result.failed[always]
    configs = [r["config"] for r in result.rows]
    keys = [r["config"] for r in reference.rows]
    assert always not in configs and once in configs
    # Nothing duplicated or lost: every other configuration's rows, once, in order.
    assert configs == [k for k in keys if k != always]
    want = [v for v, r in zip(reference.values(), reference.rows) if r["config"] != always]
    assert result.values() == want


def test_killed_workers_are_retried_once(reference, tmp_path):
    """One configuration's worker dies the first time only (the retry succeeds), another's
    every time (reported failed after its retry); the sweep completes."""
    pytest.importorskip("distributed")
    from distributed import Client
    once, always = "centroid/tetrahedron", "incenter/tetrahedron"
    for backend in ("dask", "processes"):
        marker = tmp_path / f"killed-{backend}"
        os.environ[sweep.KILL_ENV] = f"{once}@{marker};{always}"
        try:
            if backend == "dask":
                with sweep.local_cluster(n_workers=2) as lc, Client(lc) as client:
                    result = sweep.compare(**COMPARE, client=client, output=tmp_path / "d.csv")
                    client.wait_for_workers(2, timeout=30)  # let the nannies finish restarting
            else:
                result = sweep.compare(**COMPARE, client="processes", workers=2,
                                       output=tmp_path / "p.csv")
        finally:
            del os.environ[sweep.KILL_ENV]
        check_fault_run(result, reference["compare"], marker, once, always)


def run_module(*args, env=None, timeout=120):
    return subprocess.run([sys.executable, "-m", "subdivkit.sweep", *args], capture_output=True,
                          text=True, timeout=timeout, env={**os.environ, **(env or {})})


def test_interrupted_sweep_resumes_to_the_uninterrupted_file(tmp_path, reference, cli):
    whole = tmp_path / "whole.csv"
    r = run_module("compare", *COMPARE_CLI, "--threads", "1", "-o", str(whole))
    assert r.returncode == 0, r.stderr
    assert csv_values(whole.read_text()) == reference["compare"].values()

    # The sweep's own process is killed (SIGKILL, no cleanup) at its third configuration.
    cut = tmp_path / "cut.csv"
    r = run_module("compare", *COMPARE_CLI, "--threads", "1", "-o", str(cut),
                   env={sweep.KILL_ENV: "incenter/tetrahedron"})
    assert r.returncode == -9
    partial = cut.read_text()
    assert "\nincenter," not in partial and "\ncentroid," in partial
    with open(cut, "a") as f:  # and as if it had died in the middle of writing a row
        f.write("sqrt3,ours,tetrahedron,0,4,4,0.1")
    r = run_module("compare", *COMPARE_CLI, "-o", str(cut), "--resume")
    assert r.returncode == 0, r.stderr
    assert "(2 from the file, 2 run now)" in r.stdout
    assert csv_values(cut.read_text()) == csv_values(whole.read_text())

    # The C++ CLI's --resume writes the same file, and resumes the Python sweep's.
    cpp = tmp_path / "cpp.csv"
    r = subprocess.run([str(cli), "compare", *COMPARE_CLI, "--format", "csv", "--resume",
                        "-o", str(cpp)], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert csv_values(cpp.read_text()) == csv_values(whole.read_text())
    r = subprocess.run([str(cli), "compare", *COMPARE_CLI, "--format", "csv", "--resume",
                        "-o", str(whole)], capture_output=True, text=True)
    assert r.returncode == 0 and "(4 were in the file already)" in r.stdout, r.stdout + r.stderr


def test_resuming_another_sweeps_file_is_refused(tmp_path):
    out = tmp_path / "c.csv"
    sweep.compare(**COMPARE, output=out)
    before = out.read_bytes()
    r = run_module("compare", "--schemes", "midpoint", "--levels", "0-2", "--normals", "area",
                   "--resume", "-o", str(out))
    assert r.returncode == 2 and len(r.stderr.splitlines()) == 1, r.stderr
    assert "header" in r.stderr and str(out) in r.stderr
    assert out.read_bytes() == before


def test_unreachable_scheduler_fails_fast_naming_it():
    pytest.importorskip("distributed")
    with socket.socket() as s:  # a loopback port nobody listens on
        s.bind(("127.0.0.1", 0))
        address = f"tcp://127.0.0.1:{s.getsockname()[1]}"
    t0 = time.monotonic()
    r = run_module("stress", "--scheduler", address, "--connect-timeout", "2", "-o", "never.csv",
                   timeout=60)
    elapsed = time.monotonic() - t0
    assert r.returncode == 2, r.stderr
    assert r.stderr.count("\n") == 1 and address in r.stderr and "within 2 s" in r.stderr
    assert elapsed < 2 + 10, elapsed  # the timeout, plus starting Python and importing Dask


BLOCK_DASK = ("import sys\n"
              "for name in ('dask', 'distributed'): sys.modules[name] = None\n")


def test_works_without_dask_and_says_how_to_get_it():
    code = BLOCK_DASK + (
        "import subdivkit, subdivkit.sweep as s\n"
        "r = s.compare(schemes='midpoint', levels=(0, 1), normals='area')\n"
        "assert len(r.rows) == 2 and not r.failed\n"
        "try:\n"
        "    s.compare(schemes='midpoint', levels=(0, 1), client='tcp://127.0.0.1:8786')\n"
        "except s.SweepError as e:\n"
        "    print(e)\n")
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    assert r.returncode == 0, r.stderr
    assert "python3-dask python3-distributed" in r.stdout


def test_bench_sweep_rows_are_the_cli_bench_rows(tmp_path, cli):
    """bench as a sweep: the deterministic columns equal `subdivkit bench`'s CSV."""
    out = tmp_path / "bench.csv"
    r = subprocess.run([str(cli), "bench", "--schemes", "midpoint,sqrt3", "--levels", "0-2",
                        "--normals", "area,analytic", "--repeats", "1", "--render-size", "16",
                        "-o", str(out)], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    result = sweep.bench(schemes="midpoint,sqrt3", levels=(0, 2), normals="area,analytic",
                         repeats=1, render_size=16)
    want = csv_values(out.read_text())
    assert own_columns(result.values(), len(want[0]) - 1) == [w[:-1] for w in want]  # no pareto
    front = sweep.pareto_front(result)
    assert front and all(float(a["error"]) > float(b["error"]) for a, b in zip(front, front[1:]))
    # The CLI's --resume writes the sweep's rows file and still prints the Pareto front.
    resumed = tmp_path / "resumed.csv"
    r = subprocess.run([str(cli), "bench", "--schemes", "midpoint,sqrt3", "--levels", "0-2",
                        "--normals", "area,analytic", "--repeats", "1", "--render-size", "16",
                        "--target", "1", "--resume", "-o", str(resumed)],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert csv_values(resumed.read_text()) == result.values()
    assert "Pareto front" in r.stdout and "Fastest configuration" in r.stdout


def test_cli_stress_resume_writes_the_sweep_rows(tmp_path, cli, reference):
    out = tmp_path / "stress.csv"
    args = [str(cli), "stress", "--schemes", "midpoint,incenter", "--bases",
            "tetrahedron,octahedron", "--radii", "1,1e6", "--centres", "origin", "--rotations",
            "0", "--max-faces", "2048", "--format", "csv", "--resume", "-o", str(out)]
    r = subprocess.run(args, capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert csv_values(out.read_text()) == reference["stress"].values()
    workers = {row["worker"] for row in csv.DictReader(io.StringIO(out.read_text()))}
    assert len(workers) == 1 and workers.pop().startswith(socket.gethostname() + ":")


def test_cli_resume_bad_input_is_one_line_and_exit_2(cli, tmp_path):
    for extra, needle in ((["--format", "table", "-o", str(tmp_path / "t.txt")], "--format csv"),
                          (["--format", "csv"], "-o FILE")):
        r = subprocess.run([str(cli), "stress", "--max-faces", "16", "--resume", *extra],
                           capture_output=True, text=True)
        assert r.returncode == 2 and needle in r.stderr and len(r.stderr.splitlines()) == 1, \
            r.stderr
    assert not (tmp_path / "t.txt").exists()
