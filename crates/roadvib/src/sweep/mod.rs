//! Parameter sweeps: one scenario, any of its keys varied over a list of values, every
//! combination predicted (a Cartesian sweep), and where along a swept value the PPV crosses a
//! limit ([`limits`]). The question a road administration asks of a hump — up to which speed,
//! or which height, does it keep a site within a limit? — is a sweep over the speed or the
//! height; PPV against speed is not monotonic (the profile's spectral lobes sweep across the
//! axle-hop frequencies, report §4.5.3), so it needs the whole curve.
//!
//! # Cases
//!
//! A [`Sweep`] is built from a scenario's text and its [`SweepAxis`]es (`vehicle.speed_m_s =
//! 5:20:1`, `profile.height_m = 0.05,0.08,0.12`, `vehicle.preset = volvo-fe7,volvo-fl6`,
//! `vehicle.contact = linear,unilateral`, `soil.halfspace.cs_m_s = …`; values by
//! [`parse_values`]). Each combination is a [`SweepCase`]: the scenario's text with its keys
//! set ([`ScenarioDocument`], comments kept) and validated as any scenario
//! ([`Scenario::parse`]). Cases are numbered with the first axis varying slowest, as nested
//! loops in the order of the axes. A case whose text does not validate keeps its error
//! ([`CaseError`]) and the others run.
//!
//! # One image distance for the whole sweep
//!
//! The site's `k_y` step sets the distance `D = 2π / dk_y` of the loads' images along the road;
//! by default it follows the speed (`D = v N dt`, the report's choice), which would make every
//! speed a site of its own. A sweep fixes `D` once, `[computation] image_distance_m` in every
//! case that does not set it: `v N dt` of the case where it is largest (the fastest case when
//! the grid is not swept), so that the images lie at least as far as every case's own default
//! and one site serves every speed. The value is the `f64` whose step `2π / D` equals the
//! fastest case's default step `2π df / v` bit for bit, so that the fastest case *is* its
//! default single run (same site entry, same numbers). A case that sets `image_distance_m`
//! (the scenario or a swept key) keeps its own.
//!
//! # Running
//!
//! [`Sweep::run`] groups the cases by site (the site store's key and the `k_y` step): each
//! distinct site is fetched from the [`SiteStore`] or computed once, then its cases run
//! [`cases_at_once`](SweepOptions::cases_at_once) at a time ([`predict_on_site`], itself
//! parallel over frequencies and receivers). A case is the single prediction
//! [`crate::predict`] makes of its scenario text: the same table, the same numbers, the
//! table's warnings first. A failing site fails its cases, a failing (or panicking)
//! prediction its own case; the others complete. [`Sweep::run_with`] hands each
//! [`Prediction`] to the caller's function instead of summarising it.

pub mod limits;
mod values;

pub use limits::{
    limit_crossings, Crossing, CrossingDirection, FirstExceedance, LimitComponent, LimitCrossings,
    LimitError, LimitLine, PpvLimit,
};
pub use values::{parse_values, SweepValue, ValuesError, MAX_VALUES};

use crate::prediction::{predict_on_site, site_grid_params, Prediction, ReceiverSummary};
use crate::scenario::{EditError, Scenario, ScenarioDocument};
use crate::transfer::store::{SiteKey, SiteStore};
use crate::transfer::{transfer_functions, TransferFunctions};
use crate::vehicle::{AxleSummary, ContactModel};
use crate::warning::Warning;
use rayon::prelude::*;
use serde::Serialize;
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::str::FromStr;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Instant;

/// Most cases of one sweep (the product of the axes' lengths).
pub const MAX_CASES: usize = 100_000;

/// Cases predicted at the same time by default. Each prediction is parallel itself; on 2
/// cores, running the cases one after another (1) and two at a time (2) take the same time
/// within the bench's scatter, four at a time is slower: `cargo bench -p roadvib --bench sweep`
/// (README, performance).
pub const DEFAULT_CASES_AT_ONCE: usize = 2;

/// The key scenario files set to fix the distance of the loads' images.
const IMAGE_DISTANCE_KEY: &str = "computation.image_distance_m";

/// Units in the last place searched on either side of `v N dt` for the image distance whose
/// `k_y` step equals the default step bit for bit (one or two suffice: the two roundings
/// differ by at most an ulp each).
const IMAGE_DISTANCE_ULPS: u64 = 8;

/// A sweep that cannot be set up (a case that cannot be predicted is a [`CaseError`]).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum SweepError {
    /// A swept key is not given as `KEY=VALUES`.
    #[error("`{spec}`: a swept key is KEY=VALUES, e.g. vehicle.speed_m_s=5:20:1")]
    Spec {
        /// What was given.
        spec: String,
    },
    /// The values of a key cannot be read.
    #[error("{key}: {source}")]
    Values {
        /// The key.
        key: String,
        /// Why.
        source: ValuesError,
    },
    /// A key is not a dotted key, or the scenario text is not TOML.
    #[error(transparent)]
    Edit(#[from] EditError),
    /// The scenario's soil is an ensemble: a sweep predicts one soil per case.
    #[error("the scenario gives {key}: a sweep predicts one soil per case; sweep the nominal soil (remove {key}), or run each case's ensemble with `roadvib run`")]
    SoilEnsemble {
        /// `soil.ensemble` or `soil.uncertainty`.
        key: &'static str,
    },
    /// A key is swept twice.
    #[error("`{key}` is swept twice: give all its values in one list")]
    DuplicateKey {
        /// The key.
        key: String,
    },
    /// A key takes a value twice.
    #[error("`{key}` takes the value {value} twice")]
    DuplicateValue {
        /// The key.
        key: String,
        /// The value.
        value: String,
    },
    /// A key has no values.
    #[error("`{key}` has no values")]
    NoValues {
        /// The key.
        key: String,
    },
    /// No key is swept.
    #[error("nothing to sweep: give at least one KEY=VALUES")]
    NoAxes,
    /// The axes give more than [`MAX_CASES`] cases.
    #[error("the swept keys give {count} cases, more than {max}")]
    TooManyCases {
        /// Cases.
        count: usize,
        /// [`MAX_CASES`].
        max: usize,
    },
    /// The scenario file cannot be read.
    #[error("cannot read {}: {message}", file.display())]
    Read {
        /// The file.
        file: PathBuf,
        /// The cause.
        message: String,
    },
}

/// One swept key and its values.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SweepAxis {
    /// A dotted scenario key, as in error messages (`vehicle.speed_m_s`,
    /// `soil.layers[1].cs_m_s`).
    pub key: String,
    /// Its values, in the order given (at least one, no value twice).
    pub values: Vec<SweepValue>,
}

impl SweepAxis {
    /// The axis `key` over `values`: the key must be a dotted key, the values non-empty and
    /// distinct.
    pub fn new(key: impl Into<String>, values: Vec<SweepValue>) -> Result<Self, SweepError> {
        let key = key.into();
        // Checks the key's syntax (an empty document has no key to find).
        ScenarioDocument::parse("")?.get(&key)?;
        if values.is_empty() {
            return Err(SweepError::NoValues { key });
        }
        for (i, v) in values.iter().enumerate() {
            if values[..i].contains(v) {
                return Err(SweepError::DuplicateValue {
                    key,
                    value: v.to_string(),
                });
            }
        }
        Ok(Self { key, values })
    }

    /// Parses `KEY=VALUES` (values by [`parse_values`]).
    ///
    /// ```
    /// use roadvib::sweep::SweepAxis;
    ///
    /// let axis = SweepAxis::parse("vehicle.speed_m_s=5:20:1")?;
    /// assert_eq!((axis.key.as_str(), axis.values.len()), ("vehicle.speed_m_s", 16));
    /// # Ok::<(), roadvib::sweep::SweepError>(())
    /// ```
    pub fn parse(spec: &str) -> Result<Self, SweepError> {
        let (key, text) = spec.split_once('=').ok_or_else(|| SweepError::Spec {
            spec: spec.to_string(),
        })?;
        let key = key.trim();
        if key.is_empty() {
            return Err(SweepError::Spec {
                spec: spec.to_string(),
            });
        }
        let values = parse_values(text).map_err(|source| SweepError::Values {
            key: key.to_string(),
            source,
        })?;
        Self::new(key, values)
    }

    /// The values as numbers, when every value is one (integers and reals).
    pub fn numeric_values(&self) -> Option<Vec<f64>> {
        self.values.iter().map(SweepValue::as_f64).collect()
    }
}

impl FromStr for SweepAxis {
    type Err = SweepError;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Self::parse(s)
    }
}

/// The stage at which a case failed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum CaseStage {
    /// Its scenario: a key that cannot be set, or a value that does not validate.
    Scenario,
    /// The transfer functions of its site.
    Site,
    /// Its prediction on the site.
    Prediction,
}

/// Why a case has no result: the stage and the error's message (which names the file, key
/// and value at fault).
#[derive(Debug, Clone, PartialEq, Serialize, thiserror::Error)]
#[error("{message}")]
pub struct CaseError {
    /// Where it failed.
    pub stage: CaseStage,
    /// The message.
    pub message: String,
}

impl CaseError {
    fn new(stage: CaseStage, error: impl std::fmt::Display) -> Self {
        Self {
            stage,
            message: error.to_string(),
        }
    }
}

/// One combination of the swept values.
#[derive(Debug, Clone)]
pub struct SweepCase {
    /// Position in the sweep (first axis slowest).
    pub index: usize,
    /// One value per axis, in the axes' order.
    pub values: Vec<SweepValue>,
    /// The case's scenario text: the sweep's scenario with the values and the sweep's image
    /// distance set (what `roadvib run` of this case reads).
    pub text: String,
    /// The validated scenario, or why it is not valid.
    pub scenario: Result<Scenario, CaseError>,
}

/// A Cartesian sweep over keys of a scenario (module doc).
#[derive(Debug, Clone)]
pub struct Sweep {
    file: PathBuf,
    axes: Vec<SweepAxis>,
    cases: Vec<SweepCase>,
    image_distance_m: Option<f64>,
    image_distance_case: Option<usize>,
}

impl Sweep {
    /// The sweep of the scenario `text` over `axes`; `file` names the scenario in errors and
    /// `base_dir` resolves the files it references (as [`Scenario::parse`]).
    ///
    /// ```
    /// use roadvib::scenario::examples;
    /// use roadvib::sweep::{Sweep, SweepAxis};
    ///
    /// let axes = vec![
    ///     SweepAxis::parse("vehicle.speed_m_s=10,14")?,
    ///     SweepAxis::parse("profile.height_m=0.08,-0.12")?,
    /// ];
    /// let sweep = Sweep::new(examples::FE7_PLATEAU.text, ".".as_ref(), "plateau.toml", axes)?;
    /// assert_eq!(sweep.cases().len(), 4);
    /// assert!(sweep.cases()[3].scenario.is_err()); // 14 m/s, a negative height
    /// // The images of the loads at v N dt of the fastest case: 14 m/s × 20.48 s.
    /// assert!((sweep.image_distance_m().unwrap() - 286.72).abs() < 1e-9);
    /// # Ok::<(), roadvib::sweep::SweepError>(())
    /// ```
    pub fn new(
        text: &str,
        base_dir: &Path,
        file: impl AsRef<Path>,
        axes: Vec<SweepAxis>,
    ) -> Result<Self, SweepError> {
        let file = file.as_ref().to_path_buf();
        if axes.is_empty() {
            return Err(SweepError::NoAxes);
        }
        for (i, a) in axes.iter().enumerate() {
            if axes[..i].iter().any(|b| b.key == a.key) {
                return Err(SweepError::DuplicateKey { key: a.key.clone() });
            }
        }
        let doc = ScenarioDocument::parse(text)?;
        for key in ["soil.ensemble", "soil.uncertainty"] {
            if doc.get(key)?.is_some() {
                return Err(SweepError::SoilEnsemble { key });
            }
        }
        let count = axes
            .iter()
            .try_fold(1usize, |n, a| n.checked_mul(a.values.len()))
            .filter(|&n| n <= MAX_CASES)
            .ok_or_else(|| SweepError::TooManyCases {
                count: axes
                    .iter()
                    .map(|a| a.values.len())
                    .fold(1usize, usize::saturating_mul),
                max: MAX_CASES,
            })?;
        let base = ScenarioDocument::parse(text)?;

        // Each case's document with its values, and its scenario as it stands.
        let mut docs = Vec::with_capacity(count);
        let mut cases = Vec::with_capacity(count);
        for index in 0..count {
            let values: Vec<SweepValue> = digits(&axes, index)
                .into_iter()
                .zip(&axes)
                .map(|(d, a)| a.values[d].clone())
                .collect();
            let mut doc = base.clone();
            let edited = axes
                .iter()
                .zip(&values)
                .try_for_each(|(a, v)| doc.set(&a.key, v.to_toml()));
            let scenario = match edited {
                Ok(()) => Scenario::parse(&doc.to_string(), base_dir, &file)
                    .map_err(|e| CaseError::new(CaseStage::Scenario, e)),
                Err(e) => Err(CaseError::new(CaseStage::Scenario, e)),
            };
            cases.push(SweepCase {
                index,
                values,
                text: doc.to_string(),
                scenario,
            });
            docs.push(doc);
        }

        // The image distance: v N dt of the case where it is largest, among those that do
        // not set their own.
        let fastest = cases
            .iter()
            .filter_map(|c| {
                let s = c.scenario.as_ref().ok()?;
                s.site
                    .image_distance_m
                    .is_none()
                    .then(|| (c.index, s.source.speed_m_s * s.source.grid.duration_s()))
            })
            // The first of equals: the case a reader finds first in the table.
            .fold(None, |best: Option<(usize, f64)>, c| match best {
                Some(b) if b.1 >= c.1 => Some(b),
                _ => Some(c),
            });
        let image_distance_m = fastest.and_then(|(i, _)| {
            let s = cases[i].scenario.as_ref().ok()?;
            Some(image_distance_for_default_step(s))
        });
        if let Some(d) = image_distance_m {
            for (case, doc) in cases.iter_mut().zip(&mut docs) {
                let needs = matches!(&case.scenario, Ok(s) if s.site.image_distance_m.is_none());
                if !needs {
                    continue;
                }
                case.scenario = doc
                    .set(IMAGE_DISTANCE_KEY, d)
                    .map_err(|e| CaseError::new(CaseStage::Scenario, e))
                    .and_then(|()| {
                        Scenario::parse(&doc.to_string(), base_dir, &file)
                            .map_err(|e| CaseError::new(CaseStage::Scenario, e))
                    });
                case.text = doc.to_string();
            }
        }
        Ok(Self {
            file,
            axes,
            cases,
            image_distance_m,
            image_distance_case: fastest.map(|(i, _)| i),
        })
    }

    /// The sweep of the scenario file at `path` over `axes` (files it references are resolved
    /// against its folder).
    pub fn from_path(path: impl AsRef<Path>, axes: Vec<SweepAxis>) -> Result<Self, SweepError> {
        let path = path.as_ref();
        let text = std::fs::read_to_string(path).map_err(|e| SweepError::Read {
            file: path.to_path_buf(),
            message: e.to_string(),
        })?;
        Self::new(&text, path.parent().unwrap_or(Path::new(".")), path, axes)
    }

    /// The scenario file (or the name given to [`Self::new`]).
    pub fn file(&self) -> &Path {
        &self.file
    }

    /// The swept keys and their values.
    pub fn axes(&self) -> &[SweepAxis] {
        &self.axes
    }

    /// Every case, first axis slowest.
    pub fn cases(&self) -> &[SweepCase] {
        &self.cases
    }

    /// The image distance the sweep set in the cases that do not set their own \[m\] (`None`
    /// when every valid case sets its own, or none is valid).
    pub fn image_distance_m(&self) -> Option<f64> {
        self.image_distance_m
    }

    /// The case whose `v N dt` is the sweep's image distance (the fastest), if any.
    pub fn image_distance_case(&self) -> Option<usize> {
        self.image_distance_case
    }

    /// Runs every case (module doc) and summarises each ([`CaseSummary`]).
    pub fn run(&self, options: &SweepOptions) -> SweepResults {
        let run = self.run_with(options, |_, p| CaseSummary::of(p));
        SweepResults {
            axes: self.axes.clone(),
            image_distance_m: self.image_distance_m,
            cases: self
                .cases
                .iter()
                .zip(run.outcomes)
                .map(|(c, o)| CaseResult {
                    index: c.index,
                    values: c.values.clone(),
                    site: o.site,
                    outcome: o.result,
                })
                .collect(),
            sites: run.sites,
            timings: run.timings,
        }
    }

    /// Runs every case (module doc), giving each case's prediction to `summarise`; the
    /// outcomes are in the order of [`Self::cases`].
    pub fn run_with<T, F>(&self, options: &SweepOptions, summarise: F) -> SweepRun<T>
    where
        T: Send,
        F: Fn(&SweepCase, &Prediction) -> T + Sync,
    {
        let started = Instant::now();
        let total = self.cases.len();
        let done = AtomicUsize::new(0);
        let finished = || {
            let d = done.fetch_add(1, Ordering::Relaxed) + 1;
            if let Some(o) = options.observer {
                o.case_finished(d, total);
            }
        };
        let mut outcomes: Vec<Option<CaseOutcome<T>>> = (0..total).map(|_| None).collect();

        // Group the valid cases by site: the store's key and the k_y step.
        let mut groups: Vec<Vec<usize>> = Vec::new();
        let mut group_of: HashMap<(Vec<u8>, u64), usize> = HashMap::new();
        for case in &self.cases {
            let Ok(scenario) = &case.scenario else {
                continue;
            };
            let site = &scenario.site;
            let step = match site_grid_params(site, scenario.source.speed_m_s) {
                Ok(g) => g,
                Err(e) => {
                    outcomes[case.index] = Some(CaseOutcome::failed(CaseStage::Site, e));
                    continue;
                }
            };
            let omegas = site.transfer_omegas();
            let request = site.transfer_request(&omegas, step);
            let key = SiteKey::of(&request).map_or_else(Vec::new, |k| k.as_bytes().to_vec());
            let id = (key, step.ky_step_rad_m.to_bits());
            let next = groups.len();
            let g = *group_of.entry(id).or_insert(next);
            if g == next {
                groups.push(Vec::new());
            }
            groups[g].push(case.index);
        }
        for case in &self.cases {
            if let Err(e) = &case.scenario {
                outcomes[case.index] = Some(CaseOutcome {
                    site: None,
                    result: Err(e.clone()),
                });
                finished();
            } else if outcomes[case.index].is_some() {
                finished();
            }
        }

        let mut sites = Vec::with_capacity(groups.len());
        let mut cases_s = 0.0;
        let n_sites = groups.len();
        for (g, members) in groups.iter().enumerate() {
            let t = Instant::now();
            let first = self.cases[members[0]]
                .scenario
                .as_ref()
                .expect("grouped cases are valid");
            let fetched = fetch_site(first, options, |done, of| {
                if let Some(o) = options.observer {
                    o.site_advanced(g, n_sites, done, of);
                }
            });
            let site_s = t.elapsed().as_secs_f64();
            let (table, warnings, from_store) = match fetched {
                Ok(f) => f,
                Err(e) => {
                    for &i in members {
                        outcomes[i] = Some(CaseOutcome {
                            site: Some(g),
                            result: Err(e.clone()),
                        });
                        finished();
                    }
                    sites.push(SiteRun {
                        cases: members.clone(),
                        from_store: false,
                        site_s,
                        error: Some(e),
                    });
                    continue;
                }
            };
            let t = Instant::now();
            let chunk = options.cases_at_once.max(1);
            for batch in members.chunks(chunk) {
                let results: Vec<(usize, Result<T, CaseError>)> = batch
                    .par_iter()
                    .map(|&i| {
                        let case = &self.cases[i];
                        let result = predict_case(case, &table, &warnings, from_store, &summarise);
                        finished();
                        (i, result)
                    })
                    .collect();
                for (i, result) in results {
                    outcomes[i] = Some(CaseOutcome {
                        site: Some(g),
                        result,
                    });
                }
            }
            cases_s += t.elapsed().as_secs_f64();
            sites.push(SiteRun {
                cases: members.clone(),
                from_store,
                site_s,
                error: None,
            });
        }
        let sites_s = sites.iter().map(|s| s.site_s).sum();
        SweepRun {
            outcomes: outcomes
                .into_iter()
                .map(|o| o.expect("every case has an outcome"))
                .collect(),
            sites,
            timings: SweepTimings {
                sites_s,
                cases_s,
                total_s: started.elapsed().as_secs_f64(),
            },
        }
    }
}

/// The axis indices of case `index` (first axis slowest).
fn digits(axes: &[SweepAxis], mut index: usize) -> Vec<usize> {
    let mut d = vec![0; axes.len()];
    for (k, a) in axes.iter().enumerate().rev() {
        d[k] = index % a.values.len();
        index /= a.values.len();
    }
    d
}

/// The image distance `D` near `v N dt` of `scenario` whose `k_y` step `2π / D` equals its
/// default step `2π df / v` bit for bit ([`crate::scenario::SiteScenario::ky_step_rad_m`]
/// computes both), else `v N dt` itself.
fn image_distance_for_default_step(scenario: &Scenario) -> f64 {
    let speed = scenario.source.speed_m_s;
    let default_step = scenario.site.ky_step_rad_m(speed);
    let d0 = speed * scenario.source.grid.duration_s();
    let mut site = scenario.site.clone();
    let bits = d0.to_bits();
    (0..=IMAGE_DISTANCE_ULPS)
        .flat_map(|k| [bits + k, bits.saturating_sub(k)])
        .map(f64::from_bits)
        .find(|&d| {
            site.image_distance_m = Some(d);
            d.is_finite() && d > 0.0 && site.ky_step_rad_m(speed) == default_step
        })
        .unwrap_or(d0)
}

/// The site table of `scenario` from the store or computed, with the warnings that
/// [`crate::predict`] puts before the prediction's, and whether it came from the store.
fn fetch_site(
    scenario: &Scenario,
    options: &SweepOptions,
    progress: impl Fn(usize, usize) + Sync,
) -> Result<(TransferFunctions, Vec<Warning>, bool), CaseError> {
    let site = &scenario.site;
    let fail = |e: &dyn std::fmt::Display| CaseError::new(CaseStage::Site, e);
    let grid = site_grid_params(site, scenario.source.speed_m_s).map_err(|e| fail(&e))?;
    let omegas = site.transfer_omegas();
    let request = site.transfer_request(&omegas, grid);
    let (table, from_store, write_error) = match options.store {
        Some(store) => {
            let f = store
                .transfer_functions(&request, Some(&progress))
                .map_err(|e| fail(&e))?;
            (f.table, f.from_store, f.write_error)
        }
        None => (
            transfer_functions(&request, Some(&progress)).map_err(|e| fail(&e))?,
            false,
            None,
        ),
    };
    let mut warnings: Vec<Warning> = table
        .info
        .warnings
        .iter()
        .cloned()
        .map(Warning::Transfer)
        .collect();
    if let (Some(store), Some(e)) = (options.store, write_error) {
        warnings.push(Warning::StoreNotWritten {
            dir: store.dir().to_path_buf(),
            cause: e.to_string(),
        });
    }
    Ok((table, warnings, from_store))
}

/// One case on its site's table: [`predict_on_site`] with the site's warnings first, as
/// [`crate::predict`] gives it; a panic is this case's error, not the sweep's.
fn predict_case<T>(
    case: &SweepCase,
    table: &TransferFunctions,
    site_warnings: &[Warning],
    from_store: bool,
    summarise: &(impl Fn(&SweepCase, &Prediction) -> T + Sync),
) -> Result<T, CaseError> {
    let Ok(scenario) = &case.scenario else {
        unreachable!("only valid cases are predicted");
    };
    let run = || -> Result<T, CaseError> {
        let mut p = predict_on_site(&scenario.source, &scenario.site, table)
            .map_err(|e| CaseError::new(CaseStage::Prediction, crate::Error::from(e)))?;
        let mut warnings = site_warnings.to_vec();
        warnings.append(&mut p.warnings);
        p.warnings = warnings;
        p.site_from_store = from_store;
        Ok(summarise(case, &p))
    };
    std::panic::catch_unwind(std::panic::AssertUnwindSafe(run)).unwrap_or_else(|panic| {
        let what = panic
            .downcast_ref::<&str>()
            .map(|s| s.to_string())
            .or_else(|| panic.downcast_ref::<String>().cloned())
            .unwrap_or_default();
        Err(CaseError::new(
            CaseStage::Prediction,
            format!("internal error (please report it): {what}"),
        ))
    })
}

/// Told how a sweep advances (from worker threads: `Sync`). Both methods do nothing by
/// default.
pub trait SweepObserver: Sync {
    /// Site `site` (from 0) of `n_sites` is being computed: `done` of `total` frequencies
    /// (not called for a site read from the store).
    fn site_advanced(&self, site: usize, n_sites: usize, done: usize, total: usize) {
        let _ = (site, n_sites, done, total);
    }
    /// `done` of `total` cases are finished (failed ones included).
    fn case_finished(&self, done: usize, total: usize) {
        let _ = (done, total);
    }
}

/// How a sweep runs.
#[derive(Clone, Copy)]
pub struct SweepOptions<'a> {
    /// Where the sites' transfer functions are looked up and kept (none: computed once per
    /// distinct site, never stored).
    pub store: Option<&'a SiteStore>,
    /// Told the progress.
    pub observer: Option<&'a dyn SweepObserver>,
    /// Cases predicted at the same time (≥ 1; default [`DEFAULT_CASES_AT_ONCE`]).
    pub cases_at_once: usize,
}

impl Default for SweepOptions<'_> {
    fn default() -> Self {
        Self {
            store: None,
            observer: None,
            cases_at_once: DEFAULT_CASES_AT_ONCE,
        }
    }
}

/// One distinct site of a sweep.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SiteRun {
    /// The cases on it.
    pub cases: Vec<usize>,
    /// Whether its transfer functions came from the store.
    pub from_store: bool,
    /// Time to compute or read them \[s\].
    pub site_s: f64,
    /// Why they could not be had (its cases failed with it).
    pub error: Option<CaseError>,
}

/// Wall-clock time of a sweep \[s\].
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize)]
pub struct SweepTimings {
    /// Computing or reading the sites.
    pub sites_s: f64,
    /// Predicting the cases on them.
    pub cases_s: f64,
    /// Everything.
    pub total_s: f64,
}

/// The outcome of one case of [`Sweep::run_with`].
#[derive(Debug, Clone)]
pub struct CaseOutcome<T> {
    /// Index of its site in [`SweepRun::sites`] (none for a case whose scenario is invalid).
    pub site: Option<usize>,
    /// What the caller's function made of its prediction, or why there is none.
    pub result: Result<T, CaseError>,
}

impl<T> CaseOutcome<T> {
    fn failed(stage: CaseStage, e: impl std::fmt::Display) -> Self {
        Self {
            site: None,
            result: Err(CaseError::new(stage, e)),
        }
    }
}

/// What [`Sweep::run_with`] gives.
#[derive(Debug, Clone)]
pub struct SweepRun<T> {
    /// One per case, in the order of [`Sweep::cases`].
    pub outcomes: Vec<CaseOutcome<T>>,
    /// The distinct sites, in the order they were computed.
    pub sites: Vec<SiteRun>,
    /// Timings.
    pub timings: SweepTimings,
}

/// What a sweep keeps of one case's prediction.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CaseSummary {
    /// Per receiver, the `receivers` entry of `roadvib run`'s `summary.json`.
    pub receivers: Vec<ReceiverSummary>,
    /// Per axle: the peak dynamic load and the lift-off intervals.
    pub axles: Vec<AxleSummary>,
    /// The tyre–road contact model.
    pub contact: ContactModel,
    /// Warnings of every stage, the site's first.
    #[serde(serialize_with = "as_strings")]
    pub warnings: Vec<Warning>,
}

fn as_strings<S: serde::Serializer>(warnings: &[Warning], s: S) -> Result<S::Ok, S::Error> {
    s.collect_seq(warnings.iter().map(|w| w.to_string()))
}

impl CaseSummary {
    /// The summary of `prediction`.
    pub fn of(prediction: &Prediction) -> Self {
        Self {
            receivers: prediction.receiver_summaries(),
            axles: prediction.axles.clone(),
            contact: prediction.contact,
            warnings: prediction.warnings.clone(),
        }
    }

    /// Total time off the road over the axles \[s\] (0 with linear contact).
    pub fn airborne_s(&self) -> f64 {
        // From +0: an empty `sum()` of f64 is −0, which would print as "-0".
        self.axles
            .iter()
            .map(AxleSummary::airborne_s)
            .fold(0.0, |a, b| a + b)
    }
}

/// One case of [`SweepResults`].
#[derive(Debug, Clone)]
pub struct CaseResult {
    /// Position in the sweep.
    pub index: usize,
    /// One value per axis.
    pub values: Vec<SweepValue>,
    /// Index of its site in [`SweepResults::sites`].
    pub site: Option<usize>,
    /// Its summary, or why it has none.
    pub outcome: Result<CaseSummary, CaseError>,
}

/// Cases that differ only in the value of one axis, in increasing order of that value.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepLine {
    /// The other axes' values: `(key, value)` in the axes' order.
    pub fixed: Vec<(String, SweepValue)>,
    /// The cases, by increasing value of the axis (numeric axes; in the order given else).
    pub cases: Vec<usize>,
}

/// The results of [`Sweep::run`].
#[derive(Debug, Clone)]
pub struct SweepResults {
    /// The swept keys and their values.
    pub axes: Vec<SweepAxis>,
    /// The image distance set by the sweep \[m\] ([`Sweep::image_distance_m`]).
    pub image_distance_m: Option<f64>,
    /// Every case, first axis slowest.
    pub cases: Vec<CaseResult>,
    /// The distinct sites.
    pub sites: Vec<SiteRun>,
    /// Timings.
    pub timings: SweepTimings,
}

impl SweepResults {
    /// The cases along axis `axis`: one line per combination of the other axes' values, each
    /// case of the line differing in `axis` alone, sorted by its value when it is numeric.
    ///
    /// # Panics
    /// If `axis` is not an index of [`Self::axes`].
    pub fn lines(&self, axis: usize) -> Vec<SweepLine> {
        let numeric = self.axes[axis].numeric_values();
        let mut order: Vec<usize> = (0..self.axes[axis].values.len()).collect();
        if let Some(v) = &numeric {
            order.sort_by(|&a, &b| v[a].total_cmp(&v[b]));
        }
        let stride: usize = self.axes[axis + 1..]
            .iter()
            .map(|a| a.values.len())
            .product();
        self.cases
            .iter()
            .filter(|c| digits(&self.axes, c.index)[axis] == 0)
            .map(|c| SweepLine {
                fixed: self
                    .axes
                    .iter()
                    .zip(&c.values)
                    .enumerate()
                    .filter(|(k, _)| *k != axis)
                    .map(|(_, (a, v))| (a.key.clone(), v.clone()))
                    .collect(),
                cases: order.iter().map(|&d| c.index + d * stride).collect(),
            })
            .collect()
    }

    /// The cases that failed.
    pub fn failed(&self) -> impl Iterator<Item = (&CaseResult, &CaseError)> {
        self.cases
            .iter()
            .filter_map(|c| c.outcome.as_ref().err().map(|e| (c, e)))
    }
}

#[cfg(test)]
mod tests;
