"""Loading descriptions: built-in names, paths, and the errors."""

from pathlib import Path

import pytest

import flexdrive
from conftest import ROOT

PAPER = ROOT / "crates" / "drivetrain" / "data" / "paper_1p5mw.toml"


def test_builtin(model):
    assert model.source == "<built-in li2019-1p5mw>"
    assert model.rated_rpm == 17.2
    assert "li2019-1p5mw" in flexdrive.builtin_models()


def test_path_str_and_pathlike():
    for source in (str(PAPER), PAPER):
        m = flexdrive.Model.load(source)
        assert m.source == str(PAPER)
        assert "[turbine]" in m.to_toml()


def test_the_path_and_the_builtin_agree(model):
    m = flexdrive.Model.load(PAPER)
    assert list(m.modal(4).frequencies) == list(model.modal(4).frequencies)


def test_error_class():
    assert issubclass(flexdrive.FlexdriveError, ValueError)
    assert issubclass(flexdrive.FlexdriveError, Exception)
    assert flexdrive.FlexdriveError.__module__ == "flexdrive"


def test_unknown_name():
    with pytest.raises(flexdrive.FlexdriveError, match="neither a built-in model"):
        flexdrive.Model.load("no-such-model")


def test_missing_file(tmp_path: Path):
    p = tmp_path / "missing.toml"
    with pytest.raises(flexdrive.FlexdriveError, match="cannot read"):
        flexdrive.Model.load(p)


def test_toml_syntax_error_gives_file_line_col(tmp_path: Path):
    p = tmp_path / "bad.toml"
    p.write_text("[turbine]\nrated_rotor_speed_rpm = = 3\n")
    with pytest.raises(flexdrive.FlexdriveError) as e:
        flexdrive.Model.load(p)
    assert f"{p}:2:25:" in str(e.value)


def test_invalid_value_gives_file_line(tmp_path: Path):
    text = PAPER.read_text()
    assert "rated_rotor_speed_rpm = 17.2" in text
    line = text[: text.index("rated_rotor_speed_rpm = 17.2")].count("\n") + 1
    p = tmp_path / "negative.toml"
    p.write_text(text.replace("rated_rotor_speed_rpm = 17.2", "rated_rotor_speed_rpm = -17.2"))
    with pytest.raises(flexdrive.FlexdriveError) as e:
        flexdrive.Model.load(p)
    msg = str(e.value)
    assert f"{p}:{line}:" in msg and "rated_rotor_speed_rpm = -17.2 must be > 0" in msg
