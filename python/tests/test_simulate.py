"""Simulations against `drivetrain simulate --json --out`."""

import csv
import threading
import time

import numpy as np
import pytest

import flexdrive
from conftest import ROOT, assert_close, cli_json, run_cli

WALL_TIMES = ("wall_seconds", "model_build_seconds")


@pytest.fixture(scope="module")
def short_run(model, tmp_path_factory):
    """A 0.2 s run under tvms and tower shadow, by Python and by the CLI."""
    out = tmp_path_factory.mktemp("cli") / "run"
    text = run_cli(
        "simulate", "--excitation", "tvms,ts", "--duration", "0.2",
        "--out", str(out), "--quiet", "--json",
    )
    import json

    cli = json.loads(text)
    py = model.simulate(["tvms", "ts"], duration=0.2)
    return py, cli, out


def test_summary_agrees_with_the_cli(short_run):
    py, cli, _ = short_run
    a = {k: v for k, v in py.summary.items() if k not in WALL_TIMES}
    b = {k: v for k, v in cli.items() if k not in WALL_TIMES}
    assert set(py.summary) == set(cli)
    assert_close(a, b)
    assert py.summary["excitation"] == "tvms,ts"
    assert py.summary["duration_s"] == 0.2


def test_channel_lengths_are_those_the_summary_implies(short_run):
    py, _, _ = short_run
    s = py.summary
    every = round(s["output_interval_s"] / s["dt_s"])
    samples = s["steps"] // every + 1
    assert samples == round(s["duration_s"] / s["output_interval_s"]) + 1
    assert py.time.shape == (samples,)
    np.testing.assert_allclose(np.diff(py.time), s["output_interval_s"], rtol=1e-9)
    assert set(py.channels) == set(s["channels"])
    for name, x in py.channels.items():
        assert x.shape == (samples,), name
        assert x.dtype == np.float64


def test_channels_equal_the_cli_csv(short_run):
    py, _, out = short_run
    with open(out / "timeseries.csv", newline="") as f:
        rows = list(csv.reader(f))
    header, data = rows[0], np.array(rows[1:], dtype=float)
    assert header[0] == "time_s"
    assert header[1:] == list(py.channels)
    # the CSV prints every number in its shortest round-trip form: equal
    np.testing.assert_array_equal(data[:, 0], py.time)
    for k, name in enumerate(header[1:], start=1):
        np.testing.assert_array_equal(data[:, k], py.channels[name], err_msg=name)


def test_channel_statistics_match_the_summary(short_run):
    py, _, _ = short_run
    s = py.summary
    k0 = int(np.ceil(s["skipped_transient_s"] / s["output_interval_s"] - 1e-9))
    for name in ("gear4.theta_z", "sun.theta_z"):
        y = py.channels[name][k0:]
        c = s["channels"][name]
        assert c["amplitude"] == pytest.approx(0.5 * (y.max() - y.min()), rel=1e-12)
        assert c["mean"] == pytest.approx(y.mean(), rel=1e-9)


def test_string_and_list_excitations_are_the_same(model):
    a = model.simulate("tvms", duration=0.1)
    b = model.simulate(["tvms"], duration=0.1, progress=True)
    np.testing.assert_array_equal(a.channels["gear4.theta_z"], b.channels["gear4.theta_z"])


def test_to_dataframe(short_run):
    py, _, _ = short_run
    try:
        import pandas  # noqa: F401
    except ImportError:
        with pytest.raises(ImportError, match="pip install pandas"):
            py.to_dataframe()
        return
    df = py.to_dataframe()
    assert list(df.columns) == list(py.channels)
    assert df.index.name == "time_s" and len(df) == len(py.time)


def test_the_gil_is_released(model):
    """Another Python thread keeps running during a long simulation."""
    model.simulate("tvms", duration=0.05)  # model built beforehand
    done = threading.Event()
    span = {}

    def work():
        t0 = time.perf_counter()
        model.simulate("tvms", duration=4.0)
        span["run"] = time.perf_counter() - t0
        done.set()

    th = threading.Thread(target=work)
    last, gap = time.perf_counter(), 0.0
    th.start()
    while not done.is_set():
        sum(range(1000))
        now = time.perf_counter()
        gap, last = max(gap, now - last), now
    th.join()
    assert span["run"] > 0.1
    assert gap < 0.5 * span["run"], (gap, span["run"])


def test_every_override_agrees_with_the_cli(model):
    import json

    args = dict(duration=0.3, dt=1e-4, rpm=15.0, seed=5, wind=9.0)
    cli = json.loads(run_cli(
        "simulate", "--excitation", "wt,tvms", "--duration", "0.3", "--dt", "0.0001",
        "--rpm", "15", "--seed", "5", "--wind", "9", "--quiet", "--json",
    ))
    py = model.simulate("wt,tvms", **args).summary
    assert py["rpm"] == 15.0 and py["dt_s"] == 1e-4 and py["excitation"] == "tvms,wt"
    assert_close(
        {k: v for k, v in py.items() if k not in WALL_TIMES},
        {k: v for k, v in cli.items() if k not in WALL_TIMES},
    )


TEST24 = ROOT / "crates" / "platform" / "tests" / "data" / "openfast" / "Test24.outb"


def test_openfast_run_agrees_with_the_cli():
    """`simulate(openfast=...)` is `drivetrain simulate --openfast`: same
    summary (wall times aside), the OpenFAST part and the rotor channel."""
    m = flexdrive.Model.load("nrel-5mw")
    s = m.simulate(openfast=TEST24, start=20.0, duration=3.0)
    cli = cli_json(
        "simulate", "--config", "nrel-5mw", "--openfast", str(TEST24),
        "--start", "20", "--duration", "3", "--quiet",
    )
    for d in (s.summary, cli):
        for k in ("wall_seconds", "model_build_seconds"):
            d.pop(k)
        d["openfast"].pop("file")
    assert_close(s.summary, cli)
    assert s.summary["excitation"] == "tvms"
    assert s.summary["openfast"]["start_s"] == 20.0
    assert "rotor.theta_z" in s.channels


def test_openfast_refuses_what_the_file_replaces():
    m = flexdrive.Model.load("nrel-5mw")
    with pytest.raises(flexdrive.FlexdriveError, match="do not apply"):
        m.simulate(openfast=TEST24, rpm=10.0)
    with pytest.raises(flexdrive.FlexdriveError, match="only tvms"):
        m.simulate(openfast=TEST24, excitation="tvms,wt", duration=1.0)
    with pytest.raises(flexdrive.FlexdriveError, match="tooth-contact"):
        m.simulate(duration=0.5, tooth_contact="elastic")


def test_tooth_contact_agrees_with_the_cli(model):
    s = model.simulate(excitation="all", duration=1.0, wind=5.0, tooth_contact="separation")
    cli = cli_json(
        "simulate", "--excitation", "all", "--duration", "1", "--wind", "5",
        "--tooth-contact", "separation", "--quiet",
    )
    for d in (s.summary, cli):
        for k in ("wall_seconds", "model_build_seconds"):
            d.pop(k)
    assert_close(s.summary, cli)
    assert s.summary["tooth_contact"] == {"law": "separation"}


def test_modal_cutoff_agrees_with_the_cli(model):
    s = model.simulate(excitation="tvms,ts", duration=0.5, modal_cutoff=6)
    cli = cli_json(
        "simulate", "--excitation", "tvms,ts", "--duration", "0.5",
        "--modal-cutoff", "6", "--quiet",
    )
    for d in (s.summary, cli):
        for k in ("wall_seconds", "model_build_seconds"):
            d.pop(k)
    assert_close(s.summary, cli)
    t = s.summary["modal_truncation"]
    assert t["kept_modes"] + t["residual_modes"] == s.summary["dofs"]
    assert "modal_truncation" not in model.simulate(duration=0.2, modal_cutoff="none").summary
    with pytest.raises(flexdrive.FlexdriveError, match="modal cut-off"):
        model.simulate(duration=0.2, modal_cutoff="half")
    with pytest.raises(flexdrive.FlexdriveError, match="modal-cutoff"):
        model.simulate(duration=0.2, modal_cutoff=-1.0)
