//! The lower stages for research use, each the library call the matching `roadvib` command
//! makes: vehicle modes (`vehicle modes`), axle loads (`axle-loads`), Green's functions and
//! dispersion of a layered soil (`soil green`, `soil dispersion`) and a site's transfer
//! functions (`site transfer`), returned as dicts of NumPy arrays.

use crate::convert::array;
use crate::errors::{guarded, RoadvibError, ScenarioError};
use crate::predict::computed;
use crate::scenario::PyScenario;
use num_complex::Complex64;
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyString};
use roadvib::prediction::{site_grid_params, PredictionError};
use roadvib::scenario::{load_soil_file, load_vehicle_file};
use roadvib::soil::{
    axisymmetric_green, rayleigh_dispersion, DispersionOptions, LayeredKernel, SoilProfile,
    WavenumberGridParams,
};
use roadvib::transfer::store::SiteStore;
use roadvib::transfer::transfer_functions;
use roadvib::vehicle::{AxleLoads, Preset, Vehicle};
use std::f64::consts::PI;
use std::path::PathBuf;

/// A vehicle from a scenario (its `[vehicle]`), a preset name (`"volvo-fe7"`) or a TOML file
/// with a `[vehicle]` table (a `pathlib.Path` or `os.PathLike`).
fn vehicle_of(source: &Bound<'_, PyAny>) -> PyResult<Vehicle> {
    if let Ok(s) = source.cast::<PyScenario>() {
        return Ok(s.get().inner.source.vehicle.clone());
    }
    if let Ok(name) = source.cast::<PyString>() {
        let name = name.to_str()?.to_string();
        return guarded(|| Ok(Vehicle::preset(name.parse::<Preset>()?)?));
    }
    if let Ok(path) = source.extract::<PathBuf>() {
        return guarded(|| Ok(load_vehicle_file(&path)?));
    }
    Err(PyTypeError::new_err(
        "a vehicle is a Scenario, a preset name (str) or a TOML file (pathlib.Path)",
    ))
}

/// A soil profile from a scenario (its `[soil]`) or a TOML file with a `[soil]` table.
fn soil_of(source: &Bound<'_, PyAny>) -> PyResult<SoilProfile> {
    if let Ok(s) = source.cast::<PyScenario>() {
        return Ok(s.get().inner.site.soil.clone());
    }
    if let Ok(path) = source.extract::<PathBuf>() {
        return guarded(|| Ok(load_soil_file(&path)?));
    }
    Err(PyTypeError::new_err(
        "a soil is a Scenario or a TOML file with a [soil] table (str or pathlib.Path)",
    ))
}

/// Undamped modes of a vehicle (eq. 2.3), sorted by frequency: `vehicle`, `dofs`,
/// `frequency_hz` (modes,), `shapes` (modes, dofs) mass-normalised, `descriptions`.
#[pyfunction]
pub fn vehicle_modes<'py>(
    py: Python<'py>,
    vehicle: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyDict>> {
    let vehicle = vehicle_of(vehicle)?;
    let modes = guarded(|| Ok(vehicle.modes()))?;
    let n_dof = vehicle.dof_names().len();
    let d = PyDict::new(py);
    d.set_item("vehicle", vehicle.name())?;
    d.set_item("dofs", vehicle.dof_names().to_vec())?;
    d.set_item(
        "frequency_hz",
        array(
            py,
            modes.len(),
            modes.iter().map(|m| m.frequency_hz).collect(),
        )?,
    )?;
    d.set_item(
        "shapes",
        array(
            py,
            (modes.len(), n_dof),
            modes.iter().flat_map(|m| m.shape.iter().copied()).collect(),
        )?,
    )?;
    d.set_item(
        "descriptions",
        modes
            .iter()
            .map(|m| m.description.clone())
            .collect::<Vec<_>>(),
    )?;
    Ok(d)
}

/// The per-axle arrays a prediction and the axle-load stage both return: `axle_names`,
/// `static_load_n` (axle), `dynamic_load_n` (axle, time) \[N\] and `load_spectrum_n_s`
/// (axle, frequency) \[N s\].
pub fn set_axle_load_arrays(d: &Bound<'_, PyDict>, loads: &AxleLoads) -> PyResult<()> {
    let py = d.py();
    let n_a = loads.axles.len();
    let n_t = loads.grid.n;
    let n_spec = loads.axles.first().map_or(0, |a| a.spectrum.values.len());
    let names: Vec<&str> = loads.axles.iter().map(|a| a.name.as_str()).collect();
    d.set_item("axle_names", names)?;
    d.set_item(
        "static_load_n",
        array(
            py,
            n_a,
            loads.axles.iter().map(|a| a.static_load_n).collect(),
        )?,
    )?;
    d.set_item(
        "dynamic_load_n",
        array(
            py,
            (n_a, n_t),
            loads
                .axles
                .iter()
                .flat_map(|a| a.dynamic_load_n.values.iter().copied())
                .collect(),
        )?,
    )?;
    d.set_item(
        "load_spectrum_n_s",
        array::<Complex64, _>(
            py,
            (n_a, n_spec),
            loads
                .axles
                .iter()
                .flat_map(|a| a.spectrum.values.iter().copied())
                .collect(),
        )?,
    )?;
    Ok(())
}

/// Dynamic axle loads of the scenario's vehicle over its profile (FRF route, eqs. 2.11–2.14):
/// what `roadvib axle-loads` writes.
#[pyfunction]
#[pyo3(signature = (scenario, speed_m_s = None))]
pub fn axle_loads<'py>(
    py: Python<'py>,
    scenario: &PyScenario,
    speed_m_s: Option<f64>,
) -> PyResult<Bound<'py, PyDict>> {
    let mut source = scenario.inner.source.clone();
    if let Some(v) = speed_m_s {
        if !(v.is_finite() && v > 0.0) {
            return Err(ScenarioError::new_err(format!(
                "speed_m_s = {v}: the vehicle speed must be finite and > 0"
            )));
        }
        source.speed_m_s = v;
    }
    let (unevenness, loads) = computed(py, None, |_| {
        let unevenness = source.unevenness()?;
        let loads = source.axle_loads(&unevenness)?;
        Ok((unevenness, loads))
    })?;
    let n_t = loads.grid.n;
    let n_a = loads.axles.len();
    let freqs = loads.grid.frequencies_hz();
    let n_f = freqs.len();
    let d = PyDict::new(py);
    d.set_item("vehicle", source.vehicle.name())?;
    d.set_item("speed_m_s", loads.speed_m_s)?;
    d.set_item("front_axle_y_at_t0_m", loads.front_axle_y_at_t0_m)?;
    d.set_item("time_s", array(py, n_t, loads.times_s())?)?;
    d.set_item("frequency_hz", array(py, n_f, freqs)?)?;
    set_axle_load_arrays(&d, &loads)?;
    d.set_item(
        "initial_position_m",
        array(
            py,
            n_a,
            loads.axles.iter().map(|a| a.initial_position_m).collect(),
        )?,
    )?;
    d.set_item(
        "total_load_n",
        array(
            py,
            (n_a, n_t),
            loads.axles.iter().flat_map(|a| a.total_load_n()).collect(),
        )?,
    )?;
    d.set_item(
        "unevenness_m_s",
        array::<Complex64, _>(py, n_f, unevenness.values.clone())?,
    )?;
    d.set_item(
        "frf_n_m",
        array::<Complex64, _>(
            py,
            (n_a, n_f),
            loads
                .axles
                .iter()
                .flat_map(|a| a.frf.iter().copied())
                .collect(),
        )?,
    )?;
    d.set_item(
        "warnings",
        loads
            .warnings
            .iter()
            .map(|w| roadvib::Warning::AxleLoads(w.clone()).to_string())
            .collect::<Vec<_>>(),
    )?;
    Ok(d)
}

/// Axisymmetric Green's functions of a layered soil per unit vertical point force (what
/// `roadvib soil green` writes): `uz`, `ur` (frequency, r) complex \[m/N\].
#[pyfunction]
#[pyo3(signature = (soil, r_m, f_hz, source_depth_m = 0.0, receiver_depth_m = 0.0))]
pub fn soil_green<'py>(
    py: Python<'py>,
    soil: &Bound<'py, PyAny>,
    r_m: Vec<f64>,
    f_hz: Vec<f64>,
    source_depth_m: f64,
    receiver_depth_m: f64,
) -> PyResult<Bound<'py, PyDict>> {
    let soil = soil_of(soil)?;
    let (r, f) = (r_m.clone(), f_hz.clone());
    let g = computed(py, None, move |_| {
        let kernel = LayeredKernel::new(&soil, source_depth_m, receiver_depth_m)?;
        Ok(axisymmetric_green(
            &kernel,
            &r,
            &f,
            &WavenumberGridParams::default(),
        )?)
    })?;
    let (n_f, n_r) = (f_hz.len(), r_m.len());
    let d = PyDict::new(py);
    d.set_item("frequency_hz", array(py, n_f, f_hz)?)?;
    d.set_item("r_m", array(py, n_r, r_m)?)?;
    d.set_item("source_depth_m", source_depth_m)?;
    d.set_item("receiver_depth_m", receiver_depth_m)?;
    d.set_item(
        "uz",
        array::<Complex64, _>(py, (n_f, n_r), g.uz.iter().flatten().copied().collect())?,
    )?;
    d.set_item(
        "ur",
        array::<Complex64, _>(py, (n_f, n_r), g.ur.iter().flatten().copied().collect())?,
    )?;
    d.set_item(
        "warnings",
        g.info
            .warnings
            .iter()
            .map(|w| w.to_string())
            .collect::<Vec<_>>(),
    )?;
    Ok(d)
}

/// Rayleigh-wave dispersion of a layered soil (what `roadvib soil dispersion` writes):
/// `c_phase_m_s`, `c_group_m_s` (mode, frequency), NaN where a mode does not exist.
#[pyfunction]
#[pyo3(signature = (soil, f_hz, modes = 1))]
pub fn soil_dispersion<'py>(
    py: Python<'py>,
    soil: &Bound<'py, PyAny>,
    f_hz: Vec<f64>,
    modes: usize,
) -> PyResult<Bound<'py, PyDict>> {
    let soil = soil_of(soil)?;
    if modes == 0 {
        return Err(PyValueError::new_err("modes = 0: give at least 1"));
    }
    let f = f_hz.clone();
    let dispersion = computed(py, None, move |_| {
        let options = DispersionOptions {
            max_modes: modes,
            ..DispersionOptions::default()
        };
        Ok(rayleigh_dispersion(&soil, &f, &options)?)
    })?;
    let n_f = f_hz.len();
    let mut phase = vec![f64::NAN; modes * n_f];
    let mut group = vec![f64::NAN; modes * n_f];
    for k in 0..modes {
        let Some(curve) = dispersion.modes.get(k) else {
            continue;
        };
        for (m, f) in f_hz.iter().enumerate() {
            if let Some(i) = curve.frequency_hz.iter().position(|g| g == f) {
                phase[k * n_f + m] = curve.c_phase_m_s[i];
                group[k * n_f + m] = curve.c_group_m_s[i];
            }
        }
    }
    let d = PyDict::new(py);
    d.set_item("frequency_hz", array(py, n_f, f_hz)?)?;
    d.set_item("c_phase_m_s", array(py, (modes, n_f), phase)?)?;
    d.set_item("c_group_m_s", array(py, (modes, n_f), group)?)?;
    Ok(d)
}

/// The road–free-field transfer functions of the scenario's site and the soil impedance (what
/// `roadvib site transfer` writes as `.npy`): rows of `(f_hz, ky_rad_m, x_m, depth_m)` with
/// `h_zx, h_zy, h_zz` \[m/N per m\], rows of `(f_hz, ky_rad_m)` with `K_zz, K_yy`.
#[pyfunction]
#[pyo3(signature = (scenario, speed_m_s = None, cache_dir = None, progress = None))]
pub fn site_transfer<'py>(
    py: Python<'py>,
    scenario: &PyScenario,
    speed_m_s: Option<f64>,
    cache_dir: Option<PathBuf>,
    progress: Option<Py<PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    let inner = scenario.inner.clone();
    let site = &inner.site;
    let speed = match speed_m_s.or(site.speed_m_s) {
        Some(v) => v,
        None => {
            return Err(ScenarioError::new_err(format!(
                "{}: the k_y step needs a speed: give [vehicle] speed_m_s or speed_m_s",
                scenario.file.display()
            )))
        }
    };
    if !(speed.is_finite() && speed > 0.0) {
        return Err(ScenarioError::new_err(format!(
            "speed_m_s = {speed}: the vehicle speed must be finite and > 0"
        )));
    }
    // This stage returns K̃_s per (ω, k_y): a store that keeps it (a miss on entries without).
    let store = cache_dir.map(|dir| SiteStore::new(dir).keeping_soil_impedance());
    let (tf, from_store) = computed(py, progress, |observer| {
        let grid = site_grid_params(site, speed).map_err(PredictionError::from)?;
        let omegas = site.transfer_omegas();
        let request = site.transfer_request(&omegas, grid);
        Ok(match &store {
            Some(store) => {
                let fetched = store
                    .transfer_functions(&request, observer)
                    .map_err(PredictionError::from)?;
                (fetched.table, fetched.from_store)
            }
            None => (transfer_functions(&request, observer)?, false),
        })
    })?;
    let f_hz = |w: usize| tf.omega[w] / (2.0 * PI);
    let mut imp_axes = Vec::new();
    let mut imp = Vec::new();
    let mut axes = Vec::new();
    let mut values = Vec::new();
    for w in 0..tf.omega.len() {
        for j in 0..tf.n_ky[w] {
            imp_axes.extend([f_hz(w), tf.ky(j)]);
            let Some(kk_s) = tf.soil_impedance(w, j) else {
                return Err(RoadvibError::new_err(
                    "the site table holds no soil impedance K_s(k_y, w)",
                ));
            };
            imp.extend(kk_s);
            for (r, rec) in tf.receivers.iter().enumerate() {
                axes.extend([f_hz(w), tf.ky(j), rec.x_m, rec.depth_m]);
                values.extend(tf.value(w, j, r));
            }
        }
    }
    let (rows, imp_rows) = (axes.len() / 4, imp_axes.len() / 2);
    let d = PyDict::new(py);
    d.set_item("speed_m_s", speed)?;
    d.set_item("x_source_m", tf.x_source_m)?;
    d.set_item("ky_step_rad_m", tf.ky_step_rad_m)?;
    d.set_item(
        "frequency_hz",
        array(
            py,
            tf.omega.len(),
            tf.omega.iter().map(|w| w / (2.0 * PI)).collect(),
        )?,
    )?;
    d.set_item(
        "n_ky",
        array(
            py,
            tf.n_ky.len(),
            tf.n_ky.iter().map(|&n| n as u64).collect(),
        )?,
    )?;
    d.set_item("transfer", array::<Complex64, _>(py, (rows, 3), values)?)?;
    d.set_item("transfer_axes", array(py, (rows, 4), axes)?)?;
    d.set_item(
        "soil_impedance",
        array::<Complex64, _>(py, (imp_rows, 2), imp)?,
    )?;
    d.set_item("soil_impedance_axes", array(py, (imp_rows, 2), imp_axes)?)?;
    d.set_item("from_store", from_store)?;
    d.set_item(
        "warnings",
        tf.info
            .warnings
            .iter()
            .map(|w| w.to_string())
            .collect::<Vec<_>>(),
    )?;
    Ok(d)
}
