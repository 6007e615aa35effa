"""Speed sweeps against `drivetrain sweep` (sweep.csv)."""

import csv

import numpy as np
import pytest

import flexdrive
from conftest import run_cli


def test_sweep_agrees_with_the_cli(model, tmp_path):
    out = tmp_path / "sweep"
    run_cli(
        "sweep", "--rpm", "10:12:1", "--excitation", "tvms", "--duration", "0.3",
        "--skip", "0.1", "--out", str(out), "--quiet", "--json",
    )
    s = flexdrive.sweep(model, rpm=(10, 12, 1), excitation="tvms", duration=0.3, skip=0.1)
    np.testing.assert_array_equal(s.rpm, [10.0, 11.0, 12.0])
    with open(out / "sweep.csv", newline="") as f:
        rows = list(csv.reader(f))
    header, data = rows[0], np.array(rows[1:], dtype=float)
    np.testing.assert_array_equal(data[:, 0], s.rpm)
    columns = {f"{k}_hz": v for k, v in s.mesh_frequencies.items()}
    columns.update(s.amplitudes)
    assert header[1:] == list(columns)
    for k, name in enumerate(header[1:], start=1):
        np.testing.assert_allclose(data[:, k], columns[name], rtol=1e-12, err_msg=name)
    assert len(s.speeds) == 3 and s.speeds[0]["excitation"] == "tvms"


def test_sweep_by_name_and_string_range():
    s = flexdrive.sweep("li2019-1p5mw", rpm="11:11.5:0.5", duration=0.2, skip=0.05, jobs=1)
    assert list(s.rpm) == [11.0, 11.5]
    assert all(v.shape == (2,) for v in s.amplitudes.values())


def test_sweep_errors(model):
    with pytest.raises(flexdrive.FlexdriveError, match="need 0 < start"):
        flexdrive.sweep(model, rpm=(12, 10, 1))
    with pytest.raises(flexdrive.FlexdriveError, match="jobs = 0"):
        flexdrive.sweep(model, rpm=(10, 11, 1), jobs=0)
