//! `roadvib.predict` and the site's transfer functions as an object (`SiteTable`) that a
//! sweep computes once and reuses for every case on the same site. The computation runs with
//! the GIL released; a Python progress callback is called from the library's worker threads,
//! each call taking the GIL for itself.

use crate::convert::{array, json_to_py, serde_to_py};
use crate::errors::{guarded, ScenarioError};
use crate::scenario::PyScenario;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use roadvib::prediction::{predict_on_site, site_grid_params, PredictionError};
use roadvib::response::octave::REFERENCE_VELOCITY_ISO_1683_M_S;
use roadvib::response::{level_db, ThirdOctaveBand, TAU_FAST_S};
use roadvib::transfer::store::{SiteKey, SiteStore};
use roadvib::transfer::{transfer_functions, TransferFunctions};
use roadvib::{predict, PredictOptions, Prediction, Warning};
use serde_json::json;
use std::path::PathBuf;
use std::sync::{Arc, Mutex};
use std::time::Instant;

/// A Python callable `progress(done, total)` as the library's observer; the first exception it
/// raises is kept (and raised when the computation is over) and stops further calls.
pub struct PyProgress {
    callback: Py<PyAny>,
    error: Mutex<Option<PyErr>>,
}

impl PyProgress {
    /// Wraps `callback`.
    pub fn new(callback: Py<PyAny>) -> Self {
        Self {
            callback,
            error: Mutex::new(None),
        }
    }

    /// The callback's first exception, if any.
    pub fn into_error(self) -> Option<PyErr> {
        self.error.into_inner().ok().flatten()
    }
}

impl roadvib::progress::Observer for PyProgress {
    fn advanced(&self, done: usize, total: usize) {
        let Ok(mut error) = self.error.lock() else {
            return;
        };
        if error.is_some() {
            return;
        }
        Python::attach(|py| {
            if let Err(e) = self.callback.call1(py, (done, total)) {
                *error = Some(e);
            }
        });
    }
}

/// Runs `f` without the GIL, reporting to `progress` if given; a library error or panic
/// becomes its exception, then the callback's own exception if it raised one.
pub fn computed<T: Send>(
    py: Python<'_>,
    progress: Option<Py<PyAny>>,
    f: impl FnOnce(Option<&dyn roadvib::progress::Observer>) -> Result<T, roadvib::Error> + Send,
) -> PyResult<T> {
    let observer = progress.map(PyProgress::new);
    let result = py.detach(|| {
        guarded(|| {
            f(observer
                .as_ref()
                .map(|o| o as &dyn roadvib::progress::Observer))
        })
    });
    if let Some(e) = observer.and_then(PyProgress::into_error) {
        return Err(e);
    }
    result
}

/// The transfer functions of one site, ready for every case on it (`roadvib.predict(...,
/// site=table)`): computed or read from a site store once.
#[pyclass(frozen, module = "roadvib", name = "SiteTable")]
pub struct SiteTable {
    table: Arc<TransferFunctions>,
    from_store: bool,
    store_warning: Option<Warning>,
    entry_name: Option<String>,
    site_s: f64,
}

#[pymethods]
impl SiteTable {
    /// The name of the site's store entry ([`PyScenario::site_entry_name`]): the scenarios
    /// this table serves have the same `site_id`.
    #[getter]
    fn site_id(&self) -> Option<String> {
        self.entry_name.clone()
    }

    /// Whether the table was read from the site store.
    #[getter]
    #[allow(clippy::wrong_self_convention)] // the Python attribute `from_store`, not a constructor
    fn from_store(&self) -> bool {
        self.from_store
    }

    /// Number of frequencies.
    #[getter]
    fn n_frequencies(&self) -> usize {
        self.table.omega.len()
    }

    /// Number of `(k_y, ω)` nodes.
    #[getter]
    fn n_nodes(&self) -> usize {
        self.table.n_ky.iter().sum()
    }

    fn __repr__(&self) -> String {
        format!(
            "SiteTable(site_id={:?}, frequencies={}, nodes={}, from_store={})",
            self.entry_name.as_deref().unwrap_or("-"),
            self.table.omega.len(),
            self.table.n_ky.iter().sum::<usize>(),
            if self.from_store { "True" } else { "False" }
        )
    }
}

fn store_of(cache_dir: Option<PathBuf>) -> Option<SiteStore> {
    cache_dir.map(SiteStore::new)
}

/// The site's transfer functions of `scenario`: from the store in `cache_dir` (after writing
/// `entry`, the bytes of the site's store entry, into it when it lacks them), else computed
/// (and stored there).
#[pyfunction]
#[pyo3(signature = (scenario, cache_dir = None, progress = None, entry = None))]
pub fn site_table(
    py: Python<'_>,
    scenario: &PyScenario,
    cache_dir: Option<PathBuf>,
    progress: Option<Py<PyAny>>,
    entry: Option<Vec<u8>>,
) -> PyResult<SiteTable> {
    let inner = scenario.inner.clone();
    let store = store_of(cache_dir);
    let entry_name = scenario.site_entry_name();
    let (table, from_store, store_warning, site_s) = computed(py, progress, |observer| {
        let site = &inner.site;
        let started = Instant::now();
        let grid = site_grid_params(site, inner.source.speed_m_s).map_err(PredictionError::from)?;
        let omegas = site.transfer_omegas();
        let request = site.transfer_request(&omegas, grid);
        match &store {
            Some(store) => {
                let mut warning = None;
                if let (Some(bytes), Some(key)) = (&entry, SiteKey::of(&request)) {
                    let path = store.entry_path(&key, grid.ky_step_rad_m);
                    if !path.exists() {
                        let written = std::fs::create_dir_all(store.dir()).and_then(|()| {
                            roadvib::files::write_atomic(&path, |out| out.write_all(bytes))
                        });
                        if let Err(e) = written {
                            warning = Some(Warning::StoreNotWritten {
                                dir: store.dir().to_path_buf(),
                                cause: e.to_string(),
                            });
                        }
                    }
                }
                let fetched = store
                    .transfer_functions(&request, observer)
                    .map_err(PredictionError::from)?;
                if let Some(e) = fetched.write_error {
                    warning = Some(Warning::StoreNotWritten {
                        dir: store.dir().to_path_buf(),
                        cause: e.to_string(),
                    });
                }
                let site_s = started.elapsed().as_secs_f64();
                Ok((fetched.table, fetched.from_store, warning, site_s))
            }
            None => {
                let table =
                    transfer_functions(&request, observer).map_err(PredictionError::from)?;
                Ok((table, false, None, started.elapsed().as_secs_f64()))
            }
        }
    })?;
    Ok(SiteTable {
        table: Arc::new(table),
        from_store,
        store_warning,
        entry_name,
        site_s,
    })
}

/// The bytes of the site store entry of `scenario`'s site in `cache_dir` (computed and stored
/// first if the store lacks it), to be installed in other stores ([`site_table`]'s `entry`);
/// `None` when the site cannot be stored (a table with warnings).
#[pyfunction]
#[pyo3(signature = (scenario, cache_dir, progress = None))]
pub fn site_entry(
    py: Python<'_>,
    scenario: &PyScenario,
    cache_dir: PathBuf,
    progress: Option<Py<PyAny>>,
) -> PyResult<Option<Vec<u8>>> {
    let inner = scenario.inner.clone();
    computed(py, progress, |observer| {
        let site = &inner.site;
        let store = SiteStore::new(cache_dir);
        let grid = site_grid_params(site, inner.source.speed_m_s).map_err(PredictionError::from)?;
        let omegas = site.transfer_omegas();
        let request = site.transfer_request(&omegas, grid);
        let Some(key) = SiteKey::of(&request) else {
            return Ok(None);
        };
        let path = store.entry_path(&key, grid.ky_step_rad_m);
        if !path.exists() {
            let fetched = store
                .transfer_functions(&request, observer)
                .map_err(PredictionError::from)?;
            if fetched.from_store {
                // Derived from an entry with a finer step: stored under this step too. A
                // failed write leaves no entry, and the workers compute the site themselves.
                if store.store(&request, &fetched.table).is_err() {
                    return Ok(None);
                }
            }
        }
        // A table with warnings is never stored: then there is no entry to pass on.
        Ok(std::fs::read(&path).ok())
    })
}

/// Runs the prediction of `scenario`: on `site` when given (a table of the same site), else
/// through the site store in `cache_dir` (none: computed, not stored). Returns the dict the
/// Python `Prediction` is built from.
#[pyfunction]
#[pyo3(signature = (scenario, cache_dir = None, progress = None, site = None))]
pub fn predict_arrays<'py>(
    py: Python<'py>,
    scenario: &PyScenario,
    cache_dir: Option<PathBuf>,
    progress: Option<Py<PyAny>>,
    site: Option<&SiteTable>,
) -> PyResult<Bound<'py, PyDict>> {
    let inner = scenario.inner.clone();
    let method = match inner.source.method {
        roadvib::scenario::ComputationMethod::Deterministic => None,
        roadvib::scenario::ComputationMethod::Stochastic => Some("stochastic"),
        roadvib::scenario::ComputationMethod::MonteCarlo { .. } => Some("monte-carlo"),
    };
    if let Some(method) = method {
        // A statistical scenario run through the deterministic route would quietly answer
        // for one realization of the road: refuse rather than mislead.
        return Err(ScenarioError::new_err(format!(
            "{}: computation.method = \"{method}\": the package runs the deterministic route \
             only; run this scenario with `roadvib run`, or set computation.method = \
             \"deterministic\" to predict one realization of the road",
            scenario.file.display()
        )));
    }
    if inner.site.soil_uncertainty.is_some() {
        // The nominal soil alone would hide the spread the scenario asks for.
        return Err(ScenarioError::new_err(format!(
            "{}: [soil] ensemble or [soil.uncertainty]: the package predicts one soil; run \
             this scenario with `roadvib run` for the 5/50/95 % levels over the soil's members, \
             or remove the soil's uncertainty to predict the nominal soil",
            scenario.file.display()
        )));
    }
    let started = Instant::now();
    let prediction = match site {
        Some(site) => {
            if site.entry_name != scenario.site_entry_name() {
                return Err(ScenarioError::new_err(format!(
                    "{}: the site table given is of another site ({:?}, the scenario's is {:?})",
                    scenario.file.display(),
                    site.entry_name,
                    scenario.site_entry_name()
                )));
            }
            let table = site.table.clone();
            let (from_store, store_warning, site_s) =
                (site.from_store, site.store_warning.clone(), site.site_s);
            computed(py, None, move |_| {
                let mut p = predict_on_site(&inner.source, &inner.site, &table)?;
                let mut warnings: Vec<Warning> = table
                    .info
                    .warnings
                    .iter()
                    .cloned()
                    .map(Warning::Transfer)
                    .collect();
                warnings.extend(store_warning);
                warnings.append(&mut p.warnings);
                p.warnings = warnings;
                p.site_from_store = from_store;
                p.timings.site_s = site_s;
                Ok(p)
            })?
        }
        None => {
            let store = store_of(cache_dir);
            computed(py, progress, |observer| {
                predict(
                    &inner,
                    &PredictOptions {
                        store: store.as_ref(),
                        progress: observer,
                    },
                )
            })?
        }
    };
    let rust_s = started.elapsed().as_secs_f64();
    let d = prediction_dict(py, &scenario.inner, &prediction)?;
    d.set_item("rust_s", rust_s)?;
    Ok(d)
}

/// The third-octave description of `summary.json` (`third_octave`).
fn third_octave_json(scenario: &roadvib::Scenario, p: &Prediction) -> serde_json::Value {
    match p.post.band_range {
        Some((first, last)) => json!({
            "first_band_nominal_hz": ThirdOctaveBand::new(first).nominal_hz,
            "last_band_nominal_hz": ThirdOctaveBand::new(last).nominal_hz,
            "n_bands": last - first + 1,
            "averaging_time_s": scenario.source.grid.duration_s(),
            "level_reference_m_s": REFERENCE_VELOCITY_ISO_1683_M_S,
        }),
        None => serde_json::Value::Null,
    }
}

/// Everything of `p` as NumPy arrays (receiver, component, time / frequency / band), the
/// summary as plain dicts (the `receivers` of `summary.json`, its other result keys).
fn prediction_dict<'py>(
    py: Python<'py>,
    scenario: &roadvib::Scenario,
    p: &Prediction,
) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    let n_r = p.receivers.len();
    let grid = scenario.source.grid;
    let n_t = grid.n;
    d.set_item(
        "x_m",
        array(py, n_r, p.receivers.iter().map(|r| r.x_m).collect())?,
    )?;
    d.set_item(
        "y_m",
        array(py, n_r, p.receivers.iter().map(|r| r.y_m).collect())?,
    )?;
    d.set_item(
        "depth_m",
        array(py, n_r, p.receivers.iter().map(|r| r.depth_m).collect())?,
    )?;
    d.set_item("time_s", array(py, n_t, grid.times_s())?)?;
    let velocity: Vec<f64> = p
        .velocity
        .iter()
        .flat_map(|v| v.iter().flat_map(|s| s.values.iter().copied()))
        .collect();
    d.set_item("velocity_m_s", array(py, (n_r, 3, n_t), velocity)?)?;

    let freqs = p
        .post
        .receivers
        .first()
        .map(|c| c[0].spectrum.frequencies_hz.clone())
        .unwrap_or_default();
    let n_f = freqs.len();
    d.set_item("frequency_hz", array(py, n_f, freqs)?)?;
    let amplitude: Vec<f64> = p
        .post
        .receivers
        .iter()
        .flat_map(|c| {
            c.iter()
                .flat_map(|s| s.spectrum.amplitude_m_s_per_hz.iter().copied())
        })
        .collect();
    d.set_item(
        "velocity_spectrum_m_s_per_hz",
        array(py, (n_r, 3, n_f), amplitude)?,
    )?;

    let bands: Vec<ThirdOctaveBand> = match p.post.band_range {
        Some((first, last)) => (first..=last).map(ThirdOctaveBand::new).collect(),
        None => Vec::new(),
    };
    let n_b = bands.len();
    d.set_item(
        "band_index",
        array(py, n_b, bands.iter().map(|b| b.index).collect())?,
    )?;
    d.set_item(
        "band_nominal_hz",
        array(py, n_b, bands.iter().map(|b| b.nominal_hz).collect())?,
    )?;
    d.set_item(
        "band_centre_hz",
        array(py, n_b, bands.iter().map(|b| b.centre_hz).collect())?,
    )?;
    d.set_item(
        "band_lower_hz",
        array(py, n_b, bands.iter().map(|b| b.lower_hz).collect())?,
    )?;
    d.set_item(
        "band_upper_hz",
        array(py, n_b, bands.iter().map(|b| b.upper_hz).collect())?,
    )?;
    let per_band = |f: &dyn Fn(&roadvib::response::BandSpectrum, usize) -> f64| -> Vec<f64> {
        p.post
            .receivers
            .iter()
            .flat_map(|c| {
                c.iter()
                    .flat_map(|s| (0..n_b).map(|i| s.bands.as_ref().map_or(f64::NAN, |b| f(b, i))))
            })
            .collect()
    };
    let reference = REFERENCE_VELOCITY_ISO_1683_M_S;
    d.set_item(
        "band_energy_m2_s",
        array(py, (n_r, 3, n_b), per_band(&|b, i| b.energy_m2_s[i]))?,
    )?;
    d.set_item(
        "band_rms_m_s",
        array(py, (n_r, 3, n_b), per_band(&|b, i| b.rms_m_s[i]))?,
    )?;
    d.set_item(
        "band_level_db",
        array(
            py,
            (n_r, 3, n_b),
            per_band(&|b, i| level_db(b.rms_m_s[i], reference)),
        )?,
    )?;

    let ppv: Vec<f64> = p
        .ppv
        .iter()
        .flat_map(|s| [s.x.ppv_m_s, s.y.ppv_m_s, s.z.ppv_m_s])
        .collect();
    d.set_item("ppv_m_s", array(py, (n_r, 3), ppv)?)?;
    d.set_item(
        "ppv_vector_m_s",
        array(
            py,
            n_r,
            p.ppv.iter().map(|s| s.vector_sum.ppv_m_s).collect(),
        )?,
    )?;
    d.set_item(
        "trrl_ppv_z_m_s",
        array(
            py,
            n_r,
            p.trrl_ppv_z_m_s
                .iter()
                .map(|v| v.unwrap_or(f64::NAN))
                .collect(),
        )?,
    )?;

    let loads = &p.axle_loads;
    crate::stages::set_axle_load_arrays(&d, loads)?;

    let warnings: Vec<String> = p.warnings.iter().map(|w| w.to_string()).collect();
    let warning_records: Vec<_> = p.warnings.iter().map(Warning::record).collect();
    let source = &scenario.source;
    let summary = json!({
        "receivers": p.receiver_summaries(),
        "axles": p.axles,
        "contact": p.contact.to_string(),
        "roadvib_version": roadvib_version(),
        "input": scenario.file.display().to_string(),
        "inputs": {"sha256": scenario.inputs_sha256()},
        "vehicle": source.vehicle.name(),
        "speed_m_s": source.speed_m_s,
        "x_source_m": scenario.site.x_source_m,
        "n_samples": grid.n,
        "dt_s": grid.dt_s,
        "site_from_cache": p.site_from_store,
        "running_rms": {"tau_s": TAU_FAST_S},
        "third_octave": third_octave_json(scenario, p),
        "timings_s": {
            "site": p.timings.site_s,
            "synthesis": p.timings.synthesis_s,
            "post_processing": p.timings.post_processing_s,
        },
        "warnings": warning_records,
    });
    d.set_item("summary", json_to_py(py, &summary)?)?;
    d.set_item("warnings", warnings)?;
    d.set_item("axles", serde_to_py(py, &p.axles)?)?;
    Ok(d)
}

/// The library's version (that of the workspace).
pub fn roadvib_version() -> &'static str {
    env!("CARGO_PKG_VERSION")
}
