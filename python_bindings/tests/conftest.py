"""Shared fixtures: the C++ CLI (set by ctest as SUBDIVKIT_CLI), the source tree, and small meshes."""

from __future__ import annotations

import math
import os
import subprocess
from pathlib import Path

import numpy as np
import pytest


def pytest_sessionfinish(session, exitstatus):
    """With SUBDIVKIT_NO_SKIPS=1 (tools/run-tests.sh sets it) a skipped test fails the run:
    there every dependency is supposed to be installed, so a skip hides a missing one."""
    if os.environ.get("SUBDIVKIT_NO_SKIPS") != "1" or exitstatus != 0:
        return
    reporter = session.config.pluginmanager.get_plugin("terminalreporter")
    skipped = reporter.stats.get("skipped", []) if reporter else []
    if skipped:
        for report in skipped:
            print(f"\nskipped (counted as a failure, SUBDIVKIT_NO_SKIPS=1): {report.nodeid}: "
                  f"{report.longrepr[-1] if isinstance(report.longrepr, tuple) else report.longrepr}")
        session.exitstatus = 1


@pytest.fixture(scope="session")
def cli() -> Path:
    path = os.environ.get("SUBDIVKIT_CLI")
    if not path:
        pytest.skip("SUBDIVKIT_CLI is not set (ctest sets it to the built CLI)")
    assert Path(path).is_file(), f"SUBDIVKIT_CLI={path} does not exist; build the subdivkit_cli target"
    return Path(path)


@pytest.fixture(scope="session")
def run_cli(cli):
    def run(*args: str) -> subprocess.CompletedProcess:
        result = subprocess.run([str(cli), *args], capture_output=True, text=True)
        assert result.returncode == 0, f"subdivkit {' '.join(args)} failed: {result.stderr}"
        return result
    return run


@pytest.fixture(scope="session")
def source_dir() -> Path:
    return Path(os.environ.get("SUBDIVKIT_SOURCE_DIR", Path(__file__).resolve().parents[2]))


@pytest.fixture
def right_triangle():
    """A = (0,0,0), B = (4,0,0), C = (0,3,0): sides |BC| = 5, |CA| = 3, |AB| = 4."""
    return (np.array([[0.0, 0.0, 0.0], [4.0, 0.0, 0.0], [0.0, 3.0, 0.0]]),
            np.array([[0, 1, 2]], dtype=np.int32))


@pytest.fixture
def cube():
    """The cube [-1, 1]^3, two triangles per side, counter-clockwise from outside."""
    v = np.array([[1 if i & 1 else -1, 1 if i & 2 else -1, 1 if i & 4 else -1]
                  for i in range(8)], dtype=np.float64)
    quads = [(0, 2, 3, 1), (4, 5, 7, 6), (0, 1, 5, 4), (2, 6, 7, 3), (0, 4, 6, 2), (1, 3, 7, 5)]
    f = np.array([t for q in quads for t in ((q[0], q[1], q[2]), (q[0], q[2], q[3]))],
                 dtype=np.int32)
    return v, f
