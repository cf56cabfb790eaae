"""The result objects (pickling, site tables, progress) and the lower stages against the
commands that write them: vehicle modes, axle-loads, soil green, soil dispersion, site
transfer."""

from __future__ import annotations

import json
import pickle

import numpy as np
import pytest

import roadvib
from conftest import EXAMPLES, as_printed, read_csv, run_cli


@pytest.fixture(scope="module")
def small(small_plateau_file):
    return roadvib.Scenario.from_file(small_plateau_file)


def test_prediction_pickles_and_a_site_table_gives_the_same_prediction(small, cache_dir):
    calls = []
    p = roadvib.predict(small, cache_dir=cache_dir, progress=lambda d, t: calls.append((d, t)), warn=False)
    q = pickle.loads(pickle.dumps(p))
    assert q.summary == p.summary and q.scenario == p.scenario
    for name in ("velocity_m_s", "band_level_db", "load_spectrum_n_s", "ppv_m_s"):
        np.testing.assert_array_equal(getattr(q, name), getattr(p, name))
    table = roadvib.site_table(small, cache_dir=cache_dir)
    assert table.site_id == small.site_id and table.from_store
    for speed in (9.0, 14.0):
        s = small.with_({"vehicle.speed_m_s": speed})
        on_table = roadvib.predict(s, site=table, warn=False)
        direct = roadvib.predict(s, cache_dir=False, warn=False)
        assert on_table.summary["receivers"] == direct.summary["receivers"]
        np.testing.assert_array_equal(on_table.velocity_m_s, direct.velocity_m_s)
    other = small.with_({"soil.halfspace.cs_m_s": 120.0})
    with pytest.raises(roadvib.ScenarioError, match="another site"):
        roadvib.predict(other, site=table)
    # Progress: one call per frequency when the site is computed.
    calls.clear()
    roadvib.predict(small.with_({"soil.halfspace.cs_m_s": 110.0}), cache_dir=False, warn=False,
                    progress=lambda d, t: calls.append((d, t)))
    assert len(calls) == 128 and sorted(d for d, _ in calls) == list(range(1, 129)) and calls[0][1] == 128


def test_warnings_are_issued_as_roadvib_warnings(small, cache_dir):
    with pytest.warns(roadvib.RoadvibWarning, match="axle loads: rear axle"):
        p = roadvib.predict(small, cache_dir=cache_dir)
    assert any("loses contact" in w for w in p.warnings)


def test_a_progress_callback_that_raises_stops_the_call_with_its_exception(small):
    def fail(done, total):
        raise RuntimeError("stop here")

    with pytest.raises(RuntimeError, match="stop here"):
        roadvib.predict(small.with_({"soil.halfspace.cs_m_s": 111.0}), cache_dir=False, progress=fail)


def test_vehicle_modes_equal_vehicle_modes_json():
    cli = json.loads(run_cli("vehicle", "modes", "--preset", "volvo-fe7", "--json").stdout)
    for source in ("volvo-fe7", roadvib.Scenario.from_file(EXAMPLES / "plateau_volvo_fe7.toml")):
        m = roadvib.vehicle.modes(source)
        assert m.vehicle == cli["vehicle"] and m.dofs == cli["dofs"]
        np.testing.assert_array_equal(m.frequency_hz, [x["frequency_hz"] for x in cli["modes"]])
        np.testing.assert_array_equal(m.shapes, [x["shape"] for x in cli["modes"]])
        assert m.descriptions == [x["description"] for x in cli["modes"]]
    # Report table 2.3: 1.3, 1.7, 9.0, 9.1 Hz (printed to 0.1 Hz).
    np.testing.assert_allclose(m.frequency_hz, [1.3, 1.7, 9.0, 9.1], atol=0.05)
    with pytest.raises(roadvib.VehicleError, match="volvo-fe7, volvo-fl6"):
        roadvib.vehicle.modes("volvo-fe9")


def test_axle_loads_equal_the_axle_loads_command(small_plateau_file, tmp_path):
    out = tmp_path / "loads"
    run_cli("axle-loads", "--scenario", str(small_plateau_file), "--out", str(out), "--quiet")
    a = roadvib.axle_loads(roadvib.Scenario.from_file(small_plateau_file))
    header, t = read_csv(out / "axle_loads_time.csv")
    assert header == ["t_s", "rear_dynamic_n", "rear_total_n", "front_dynamic_n", "front_total_n"]
    np.testing.assert_array_equal(t[:, 0], as_printed(a.time_s))
    np.testing.assert_array_equal(t[:, 1::2], as_printed(a.dynamic_load_n.T))
    np.testing.assert_array_equal(t[:, 2::2], as_printed(a.total_load_n.T))
    _, f = read_csv(out / "axle_loads_spectrum.csv")
    np.testing.assert_array_equal(f[:, 1], as_printed(a.unevenness_m_s.real))
    np.testing.assert_array_equal(f[:, 3::4], as_printed(a.frf_n_m.T.real))
    np.testing.assert_array_equal(f[:, 6::4], as_printed(a.load_spectrum_n_s.T.imag))
    summary = json.loads((out / "axle_loads_summary.json").read_text())
    assert [x["static_load_n"] for x in summary["axles"]] == list(a.static_load_n)
    assert a.warnings == summary["warnings"]
    assert a.dynamic_load_n.dtype == np.float64 and a.frf_n_m.dtype == np.complex128


def test_soil_green_and_dispersion_equal_the_soil_commands(tmp_path):
    soil = EXAMPLES / "soil_table_4_7.toml"
    run_cli("soil", "green", "--soil", str(soil), "--r-m", "8,16", "--f-hz", "5,20", "--source-depth-m", "0.46",
            "--out", str(tmp_path / "g.csv"))
    g = roadvib.soil.green(soil, [8, 16], [5, 20], source_depth_m=0.46)
    _, rows = read_csv(tmp_path / "g.csv")
    assert g.uz.shape == (2, 2) and g.uz.dtype == np.complex128
    np.testing.assert_array_equal(rows[:, 2], as_printed(g.uz.real.ravel()))
    np.testing.assert_array_equal(rows[:, 5], as_printed(g.ur.imag.ravel()))
    run_cli("soil", "dispersion", "--soil", str(soil), "--f-hz", "2,10,40", "--modes", "2", "--out", str(tmp_path / "d.csv"))
    d = roadvib.soil.dispersion(str(soil), [2, 10, 40], modes=2)
    _, rows = read_csv(tmp_path / "d.csv")
    np.testing.assert_array_equal(rows[:, 1], as_printed(d.c_phase_m_s[0]))
    np.testing.assert_array_equal(rows[:, 4], as_printed(d.c_group_m_s[1]))  # NaN where absent
    with pytest.raises(roadvib.SoilError, match="frequenc"):
        roadvib.soil.dispersion(soil, [0.0])


def test_site_transfer_equals_the_site_transfer_npy_files(small_plateau_file, tmp_path):
    out = tmp_path / "site"
    run_cli("site", "transfer", "--scenario", str(small_plateau_file), "--out", str(out), "--quiet")
    t = roadvib.site_transfer(roadvib.Scenario.from_file(small_plateau_file))
    np.testing.assert_array_equal(t.transfer, np.load(out / "transfer.npy"))
    np.testing.assert_array_equal(t.transfer_axes, np.load(out / "transfer_axes.npy"))
    np.testing.assert_array_equal(t.soil_impedance, np.load(out / "soil_impedance.npy"))
    np.testing.assert_array_equal(t.soil_impedance_axes, np.load(out / "soil_impedance_axes.npy"))
    summary = json.loads((out / "site_summary.json").read_text())
    assert t.ky_step_rad_m == summary["ky_step_rad_m"] and int(t.n_ky.sum()) == summary["n_ky_total"]


def test_site_transfer_through_a_store_keeps_the_soil_impedance(small_plateau_file, tmp_path):
    """Entries a prediction writes hold no K_s per (w, k_y) (the synthesis does not read it):
    for site_transfer such an entry is a miss; the entry it writes instead holds K_s and
    serves both, with the same numbers as a computation without a store."""
    scenario = roadvib.Scenario.from_file(small_plateau_file)
    cache = tmp_path / "cache"
    first = roadvib.predict(scenario, cache_dir=cache, warn=False)
    entries = sorted(cache.glob("site-*.bin"))
    assert len(entries) == 1
    size_without = entries[0].stat().st_size
    fresh = roadvib.site_transfer(scenario)
    t = roadvib.site_transfer(scenario, cache_dir=cache)
    assert not t.from_store
    assert entries[0].stat().st_size > size_without
    again = roadvib.site_transfer(scenario, cache_dir=cache)
    assert again.from_store
    for a in (t, again):
        np.testing.assert_array_equal(a.soil_impedance, fresh.soil_impedance)
        np.testing.assert_array_equal(a.transfer, fresh.transfer)
    assert not first.summary["site_from_cache"]
    second = roadvib.predict(scenario, cache_dir=cache, warn=False)
    assert second.summary["site_from_cache"]
    np.testing.assert_array_equal(second.velocity_m_s, first.velocity_m_s)
