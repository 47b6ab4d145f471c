"""Shared fixtures: the repository, the `wbv` binary the CLI parity tests
compare against, and a recursive comparison of result trees."""

import json
import math
import os
import subprocess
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
