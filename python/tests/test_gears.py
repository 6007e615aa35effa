"""The gear-train document against `drivetrain gears --json`."""

from conftest import cli_json


def test_rated_speed_equals_the_cli(model):
    g = model.gears()
    assert g == cli_json("gears")
    assert g["rpm"] == model.rated_rpm
    assert len(g["stages"]) == 3


def test_given_speed_equals_the_cli(model):
    assert model.gears(rpm=12.5) == cli_json("gears", "--rpm", "12.5")
