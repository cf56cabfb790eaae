"""Every example of examples/ through the package and through ``roadvib run``, on a coarse grid
(key edits, SMALL_GRID): the same summary and the same tables. The full-size §3.5.2 case is
test_contract.py's."""

from __future__ import annotations

import json

import numpy as np
import pytest

import roadvib
from conftest import (
    EXAMPLE_FILES,
    EXAMPLES,
    SMALL_GRID,
    SOIL_ENSEMBLE_EXAMPLE_FILES,
    STATISTICAL_EXAMPLE_FILES,
    as_printed,
    read_csv,
    run_cli,
)


@pytest.mark.parametrize("name", EXAMPLE_FILES)
def test_example_on_a_small_grid_equals_roadvib_run(name, cache_dir, tmp_path):
    small = roadvib.Scenario.from_file(EXAMPLES / name).with_(SMALL_GRID)
    path = tmp_path / name
    path.write_text(small.to_toml())
    scenario = roadvib.Scenario.from_file(path)
    p = roadvib.predict(scenario, cache_dir=cache_dir, warn=False)
    out = tmp_path / "out"
    run_cli("run", str(path), "--out", str(out), "--cache-dir", str(cache_dir), "--quiet")
    summary = json.loads((out / "summary.json").read_text())
    assert p.summary["receivers"] == summary["receivers"]
    assert p.summary["axles"] == summary["axles"]
    assert p.warnings == [w["message"] for w in summary["warnings"]]
    assert p.summary["warnings"] == summary["warnings"]
    assert summary["site_from_cache"] is True  # the package stored the site the command read
    _, t = read_csv(out / "velocity_time.csv")
    np.testing.assert_array_equal(t[:, 1:], as_printed(p.velocity_m_s.reshape(-1, p.time_s.size).T))
    _, f = read_csv(out / "velocity_spectrum.csv")
    np.testing.assert_array_equal(
        f[:, 1:], as_printed(p.velocity_spectrum_m_s_per_hz.reshape(-1, p.frequency_hz.size).T)
    )


@pytest.mark.parametrize("name", STATISTICAL_EXAMPLE_FILES)
def test_statistical_examples_are_refused_with_the_way_out(name, cache_dir):
    assert STATISTICAL_EXAMPLE_FILES, "the random-road examples are in examples/"
    scenario = roadvib.Scenario.from_file(EXAMPLES / name)
    with pytest.raises(roadvib.ScenarioError) as e:
        roadvib.predict(scenario, cache_dir=cache_dir, warn=False)
    assert "computation.method" in str(e.value) and "roadvib run" in str(e.value)


@pytest.mark.parametrize("name", SOIL_ENSEMBLE_EXAMPLE_FILES)
def test_soil_ensemble_examples_are_refused_with_the_way_out(name, cache_dir):
    assert (EXAMPLES / name).is_file()
    scenario = roadvib.Scenario.from_file(EXAMPLES / name)
    with pytest.raises(roadvib.ScenarioError) as e:
        roadvib.predict(scenario, cache_dir=cache_dir, warn=False)
    assert "[soil.uncertainty]" in str(e.value) and "roadvib run" in str(e.value)
