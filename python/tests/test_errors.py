"""Invalid options raise FlexdriveError with the library's messages."""

import numpy as np
import pytest

import flexdrive

Err = flexdrive.FlexdriveError


def test_bad_dt(model):
    with pytest.raises(Err, match=r"dt = 1 is outside"):
        model.simulate("tvms", duration=0.2, dt=1.0)
    with pytest.raises(Err, match=r"dt = -0.001 is outside"):
        model.simulate("tvms", duration=0.2, dt=-1e-3)
    with pytest.raises(Err, match=r"dt = NaN"):
        model.simulate("tvms", duration=0.2, dt=float("nan"))


def test_bad_duration(model):
    with pytest.raises(Err, match="duration"):
        model.simulate("tvms", duration=-1.0)


def test_unknown_excitation(model):
    with pytest.raises(Err, match="unknown excitation `foo`"):
        model.simulate("foo", duration=0.2)
    with pytest.raises(Err, match="unknown excitation `bar`"):
        model.simulate(["tvms", "bar"], duration=0.2)


def test_too_many_modes(model):
    with pytest.raises(Err, match="n = 5000: the reduced model has only 216 coordinates"):
        model.modal(5000)
    with pytest.raises(Err, match="outside 1 … 100000"):
        model.modal(0)
    with pytest.raises(Err, match="outside 1 … 100000"):
        model.modal(-3)


def test_unknown_model_kind(model):
    with pytest.raises(Err, match="expected \"reduced\" or \"full\""):
        model.modal(12, model="both")
    with pytest.raises(Err, match="expected \"reduced\" or \"full\""):
        model.simulate("tvms", duration=0.2, model="middle")


def test_bad_gear_speed(model):
    with pytest.raises(Err, match="rpm = -1 must be > 0"):
        model.gears(rpm=-1.0)


def test_resource_estimate_refuses_huge_runs(model):
    with pytest.raises(Err, match="FLEXDRIVE_MAX_MEMORY"):
        model.simulate("all", duration=90000.0)


def test_rainflow_errors():
    with pytest.raises(Err):
        flexdrive.rainflow([0.0, 1.0, float("nan"), 2.0])
    with pytest.raises(Err):
        flexdrive.rainflow([0.0, 1.0], gate=-1.0)
    with pytest.raises(Err):
        flexdrive.rainflow([0.0, 1.0, 0.0], n_eq=0.0)
    with pytest.raises(Err, match="three-point"):
        flexdrive.rainflow([0.0, 1.0], method="five-point")
    with pytest.raises(Err, match="1-D"):
        flexdrive.rainflow(np.zeros((2, 2)))


def test_bad_seed(model):
    with pytest.raises(Err, match="seed = -1: outside"):
        model.simulate("wt", duration=0.2, seed=-1)
