"""Rainflow counts against `drivetrain rainflow --json`."""

import numpy as np
import pytest

import flexdrive
from conftest import cli_json


@pytest.fixture(scope="module")
def series(tmp_path_factory):
    """A random load series of 20 s at 100 Hz, written as a CSV."""
    rng = np.random.default_rng(7)
    t = np.arange(2001) * 0.01
    x = np.cumsum(rng.normal(size=t.size)) + 3.0 * np.sin(2 * np.pi * 0.7 * t)
    p = tmp_path_factory.mktemp("rf") / "series.csv"
    with open(p, "w") as f:
        f.write("time_s,load\n")
        for a, b in zip(t, x):
            f.write(f"{float(a)!r},{float(b)!r}\n")
    return t, x, p


def test_the_documented_example():
    rf = flexdrive.rainflow([0.0, 2.0, 1.0, 3.0, 0.0])
    assert any(r == 1.0 and c == 1.0 for r, c in zip(rf.range, rf.count))
    assert rf.dels == {} and rf.matrix is None


def test_cycles_and_dels_agree_with_the_cli(series):
    t, x, p = series
    cli = cli_json("rainflow", str(p), "--channel", "load")
    rf = flexdrive.rainflow(x, n_eq=t[-1] - t[0])
    assert cli["n_eq"] == pytest.approx(20.0)
    assert len(rf.range) == len(cli["cycles"])
    np.testing.assert_array_equal(rf.range, [c["range"] for c in cli["cycles"]])
    np.testing.assert_array_equal(rf.mean, [c["mean"] for c in cli["cycles"]])
    np.testing.assert_array_equal(rf.count, [c["count"] for c in cli["cycles"]])
    assert rf.total_count == pytest.approx(sum(c["count"] for c in cli["cycles"]), rel=1e-12)
    for m, key in ((3.0, "m3"), (6.6, "m6.6"), (10.0, "m10")):
        assert rf.dels[m] == pytest.approx(cli["del"][key], rel=1e-12)


def test_range_mean_matrix_agrees_with_the_cli(series):
    _, x, p = series
    cli = cli_json("rainflow", str(p), "--channel", "load", "--bins", "6", "--neq", "20")
    rf = flexdrive.rainflow(x, bins=6)
    assert rf.matrix.shape == (6, 6)
    assert rf.matrix.sum() == pytest.approx(rf.total_count, rel=1e-12)
    rc = 0.5 * (rf.range_edges[1:] + rf.range_edges[:-1])
    mc = 0.5 * (rf.mean_edges[1:] + rf.mean_edges[:-1])
    cells = [(rc[i], mc[j], rf.matrix[i, j]) for i in range(6) for j in range(6) if rf.matrix[i, j] > 0]
    assert len(cells) == len(cli["cycles"])
    for (r, m, c), d in zip(cells, cli["cycles"]):
        assert r == pytest.approx(d["range"], rel=1e-12)
        assert m == pytest.approx(d["mean"], rel=1e-12, abs=1e-12)
        assert c == d["count"]


def test_gate_and_four_point():
    x = [0.0, 5.0, 4.9, 5.1, 0.0, 5.0]
    gated = flexdrive.rainflow(x, gate=0.5)
    assert all(r > 0.5 for r in gated.range)
    four = flexdrive.rainflow(x, method="four-point")
    assert four.total_count > 0
