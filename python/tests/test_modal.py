"""Modal analysis against `drivetrain modal --json`."""

import numpy as np

from conftest import assert_close, cli_json


def test_twelve_reduced_frequencies_agree_with_the_cli(model):
    m = model.modal(12)
    cli = cli_json("modal", "--modes", "12")
    assert m.model == "reduced" and cli["model"] == "reduced"
    assert m.frequencies.shape == (12,)
    assert m.frequencies.dtype == np.float64
    assert np.all(np.diff(m.frequencies) >= 0) and m.frequencies[0] > 0
    np.testing.assert_allclose(m.frequencies, cli["frequencies_hz"], rtol=1e-12, atol=0)
    assert m.dofs == cli["dofs"]
    assert_close(m.summary, cli)


def test_mode_shapes(model):
    m = model.modal(12)
    assert m.shapes.shape == (12, len(m.shape_dofs))
    assert np.all(np.diff(m.shape_dofs) > 0)
    # every mode moves something
    assert np.all(np.abs(m.shapes).max(axis=1) > 0)


def test_default_is_twelve_reduced(model):
    m = model.modal()
    assert len(m.frequencies) == 12 and m.model == "reduced"


def test_repr_lists_the_frequencies(model):
    m = model.modal(3)
    text = repr(m)
    assert text.startswith("Modal(reduced model, 216 coordinates, 3 modes: [")
    assert f"{m.frequencies[0]:.3f}" in text and text.endswith("] Hz)")
    assert "shapes" not in text  # the arrays are attributes, not the repr


def test_reduction_cache(tmp_path):
    import flexdrive

    folder = tmp_path / "cache"
    off = flexdrive.Model.load("li2019-1p5mw", cache=False, cache_dir=folder).modal(12)
    assert not folder.exists()
    first = flexdrive.Model.load("li2019-1p5mw", cache_dir=folder).modal(12)
    entries = sorted(folder.iterdir())
    assert len(entries) == 3  # carrier, ring and system reductions
    again = flexdrive.Model.load("li2019-1p5mw", cache_dir=folder).modal(12)
    np.testing.assert_array_equal(first.frequencies, off.frequencies)
    np.testing.assert_array_equal(again.frequencies, first.frequencies)
    assert sorted(folder.iterdir()) == entries
