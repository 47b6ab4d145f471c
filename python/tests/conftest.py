"""Shared fixtures: the repository, the `wbv` binary the CLI parity tests
compare against, and a recursive comparison of result trees."""

import json
import math
import os
import subprocess
import threading
import time
from pathlib import Path

import numpy as np
import pytest

REPO = Path(__file__).resolve().parents[2]
CORPUS = REPO / "tests" / "corpus" / "csv"
LOGS = REPO / "profiles" / "logs"


def _binary():
    override = os.environ.get("WBV_BIN")
    if override:
        return Path(override)
    return REPO / "target" / "release" / "wbv"


@pytest.fixture(scope="session")
def wbv_bin():
    """The release CLI (built by `cargo test --release` / `cargo build --release`).
    Missing in CI is a failure, not a skip."""
    b = _binary()
    if not b.exists():
        msg = f"{b} not found: run `cargo build --release` first (or set WBV_BIN)"
        if os.environ.get("CI"):
            pytest.fail(msg)
        pytest.skip(msg)
    return b


def run_cli(wbv_bin, *args):
    """Run the CLI; returns (exit code, stdout, stderr)."""
    p = subprocess.run(
        [str(wbv_bin), *map(str, args)], capture_output=True, text=True, cwd=REPO
    )
    return p.returncode, p.stdout, p.stderr


def cli_json(wbv_bin, *args):
    code, out, err = run_cli(wbv_bin, *args, "--format", "json")
    assert code == 0, err
    return json.loads(out)


def assert_same(py, cli, tol=1e-12, path="$", skip=()):
    """Same keys, same strings, numbers equal to `tol` (relative, absolute
    below 1); numpy arrays compared with the CLI's lists."""
    if isinstance(py, np.ndarray):
        py = py.tolist()
    if isinstance(cli, dict):
        assert isinstance(py, dict), f"{path}: {type(py).__name__}, CLI has an object"
        assert sorted(py) == sorted(cli), f"{path}: keys {sorted(py)} != CLI {sorted(cli)}"
        for k in cli:
            if k not in skip:
                assert_same(py[k], cli[k], tol, f"{path}.{k}", skip)
    elif isinstance(cli, list):
        assert isinstance(py, list), f"{path}: {type(py).__name__}, CLI has a list"
        assert len(py) == len(cli), f"{path}: length {len(py)} != CLI {len(cli)}"
        for i, (a, b) in enumerate(zip(py, cli)):
            assert_same(a, b, tol, f"{path}[{i}]", skip)
    elif isinstance(cli, bool) or cli is None or isinstance(cli, str):
        assert py == cli, f"{path}: {py!r} != CLI {cli!r}"
    elif isinstance(cli, (int, float)):
        assert isinstance(py, (int, float)) and not isinstance(py, bool), f"{path}: {py!r}"
        assert math.isclose(py, cli, rel_tol=tol, abs_tol=tol), f"{path}: {py!r} != CLI {cli!r}"
    else:
        raise AssertionError(f"{path}: unexpected CLI value {cli!r}")


def assert_releases_gil(call):
    """Run `call()` in a thread while the main thread ticks every 1 ms: with
    the GIL held by the call the main thread would get a tick or two at most.
    Returns the call's result."""
    span = {}

    def work():
        span["start"] = time.perf_counter()
        span["result"] = call()
        span["end"] = time.perf_counter()

    t = threading.Thread(target=work)
    ticks = []
    t.start()
    while t.is_alive():
        ticks.append(time.perf_counter())
        time.sleep(0.001)
    t.join()
    during = [x for x in ticks if span["start"] < x < span["end"]]
    assert span["end"] - span["start"] > 0.05, "call too short to tell"
    assert len(during) >= 10, f"{len(during)} ticks during {span['end'] - span['start']:.2f} s"
    return span["result"]
