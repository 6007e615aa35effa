"""Shared fixtures: the repository root, the `drivetrain` CLI the package is
compared with (FLEXDRIVE_CLI, default target/release/drivetrain) and one
loaded built-in model per test session."""

import json
import math
import os
import subprocess
from pathlib import Path

import pytest

import flexdrive

ROOT = Path(__file__).resolve().parents[2]


def cli_path() -> Path:
    """The CLI binary; a missing binary is a failure, not a skip."""
    p = Path(os.environ.get("FLEXDRIVE_CLI", ROOT / "target" / "release" / "drivetrain"))
    if not p.is_absolute():
        p = ROOT / p
    assert p.is_file(), f"{p}: no drivetrain binary (cargo build --release -p drivetrain, or set FLEXDRIVE_CLI)"
    return p


def run_cli(*args: str) -> str:
    """Run the CLI; its stdout (it must succeed)."""
    r = subprocess.run([str(cli_path()), *args], capture_output=True, text=True, check=False)
    assert r.returncode == 0, f"drivetrain {' '.join(args)}: {r.stderr}"
    return r.stdout


def cli_json(*args: str):
    """The one JSON document the CLI prints with --json."""
    return json.loads(run_cli(*args, "--json"))


def assert_close(a, b, rel: float = 1e-12, path: str = "") -> None:
    """Recursive equality of two JSON documents, numbers to `rel`."""
    if isinstance(a, dict):
        assert isinstance(b, dict) and a.keys() == b.keys(), f"{path}: keys {set(a) ^ set(b)}"
        for k in a:
            assert_close(a[k], b[k], rel, f"{path}.{k}")
    elif isinstance(a, list):
        assert isinstance(b, list) and len(a) == len(b), f"{path}: lengths"
        for k, (x, y) in enumerate(zip(a, b)):
            assert_close(x, y, rel, f"{path}[{k}]")
    elif isinstance(a, float) or isinstance(b, float):
        assert math.isclose(a, b, rel_tol=rel, abs_tol=0.0) or a == b, f"{path}: {a} vs {b}"
    else:
        assert a == b, f"{path}: {a!r} vs {b!r}"


@pytest.fixture(scope="session")
def model() -> flexdrive.Model:
    """The built-in 1.5 MW model (built once for the session)."""
    return flexdrive.Model.load("li2019-1p5mw")
