//! The prediction end to end (report §2.4, §3.5): axle loads of the source, transfer functions
//! of the site, the moving-load synthesis eq. (2.44), the peak particle velocities and the
//! post-processing of the velocity records.
//!
//! [`predict`] is the common case: a [`Scenario`] and [`PredictOptions`] (a site store, a
//! progress observer) give a [`Prediction`]. The site's transfer functions depend on the site
//! only, so one site serves many vehicles, profiles and speeds: [`predict_on_site`] takes them
//! computed apart ([`crate::transfer::transfer_functions`] or a
//! [`crate::transfer::store::SiteStore`]), and the synthesis runs on the table's own `k_y`
//! nodes ([`crate::moving_load::moving_load_response_on_nodes`]), whatever speed their step was
//! chosen for.

pub mod plan;
mod soil_ensemble;
mod stochastic;
mod summary;

pub use crate::response::quantiles::{Quantiles, QuantilesXyz};
pub use plan::{plan, CostEstimate, Plan, PlanError, PlanOptions, PlanWarning};
pub use soil_ensemble::{
    predict_soil_ensemble, AssessmentSpread, MemberOutcome, QuantileIntervals,
    QuantileIntervalsXyz, SoilEnsembleError, SoilEnsembleOptions, SoilEnsemblePrediction,
    SoilReceiverSummary, INTERVAL_Z,
};
pub use stochastic::{
    predict_monte_carlo, predict_statistics, predict_stochastic, random_road_psd, BandsXyz,
    PeakEstimate, StochasticMethod, StochasticOptions, StochasticPrediction,
    StochasticReceiverSummary, IMAGE_DISTANCE_FACTOR,
};
pub use summary::{ReceiverSummary, Xyz};

use crate::empirical::{trrl_estimate_m_s, EmpiricalError};
use crate::fourier::{Signal, Spectrum};
use crate::geometry::Receiver;
use crate::moving_load::{
    moving_load_response_on_nodes, AxleLoad, MovingLoadError, MovingLoadResponse, SiteTransfer,
};
use crate::progress::Observer;
use crate::response::{
    post_process, ppv, PeakRefinement, PostProcessed, PpvSummary, ResponseError,
};
use crate::scenario::{Scenario, ScenarioError, SiteScenario, SourceScenario};
use crate::transfer::store::SiteStore;
use crate::transfer::{transfer_functions, TransferError, TransferFunctions, TransferGridParams};
use crate::vehicle::{AxleLoads, AxleSummary, ContactModel, UnilateralParams};
use crate::warning::Warning;
use rayon::prelude::*;
use std::time::Instant;

/// Oversampling of the velocity records when their peaks are taken: the band-limited peak
/// between samples, within 2e-7 of the true peak of a 10 Hz burst at the report's dt
/// (`response::ppv` tests), where the raw samples miss it by 5 %.
pub const PPV_OVERSAMPLING: usize = 4;

/// Errors of the end-to-end prediction.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum PredictionError {
    /// The source or the site is inconsistent.
    #[error(transparent)]
    Scenario(#[from] ScenarioError),
    /// The source and the site use different time grids.
    #[error("the source's time grid (N = {source_n}, dt = {source_dt_s} s) differs from the site's (N = {site_n}, dt = {site_dt_s} s)")]
    GridMismatch {
        /// Source N.
        source_n: usize,
        /// Source dt \[s\].
        source_dt_s: f64,
        /// Site N.
        site_n: usize,
        /// Site dt \[s\].
        site_dt_s: f64,
    },
    /// The transfer functions cannot serve this site: other receivers or frequencies.
    #[error("the transfer functions were computed for {what} other than the site's")]
    TransferMismatch {
        /// What differs.
        what: &'static str,
    },
    /// The site's transfer functions failed.
    #[error("transfer functions of the site: {0}")]
    Transfer(#[from] TransferError),
    /// The synthesis failed.
    #[error(transparent)]
    MovingLoad(#[from] MovingLoadError),
    /// The peak values or the post-processing failed.
    #[error(transparent)]
    Response(#[from] ResponseError),
    /// The profile failed.
    #[error(transparent)]
    Profile(#[from] crate::profile::ProfileError),
    /// The TRRL estimate's inputs are outside its range.
    #[error("TRRL estimate: {0}")]
    Empirical(#[from] EmpiricalError),
    /// The request was refused before computing ([`plan()`]).
    #[error(transparent)]
    Plan(Box<PlanError>),
}

impl From<PlanError> for PredictionError {
    fn from(e: PlanError) -> Self {
        Self::Plan(Box::new(e))
    }
}

/// The grid parameters of `site`'s transfer functions for a vehicle at `speed_m_s`: the
/// defaults with the `k_y` step of [`SiteScenario::ky_step_rad_m`] (`2π / D` when the
/// scenario fixes the image distance `D`, else `2π df / v`).
pub fn site_grid_params(
    site: &SiteScenario,
    speed_m_s: f64,
) -> Result<TransferGridParams, TransferError> {
    let step = site.ky_step_rad_m(speed_m_s);
    if !(step.is_finite() && step > 0.0) {
        return Err(TransferError::BadParameter {
            name: "ky_step_rad_m",
            value: step,
            range: "finite and > 0 (a vehicle speed > 0)",
        });
    }
    Ok(TransferGridParams {
        ky_step_rad_m: step,
        ..TransferGridParams::default()
    })
}

/// Wall-clock time of the stages of a prediction \[s\].
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct StageTimings {
    /// The site's transfer functions: computed, or read from the store (0 in
    /// [`predict_on_site`], which is given them).
    pub site_s: f64,
    /// Axle loads, moving-load synthesis, velocities and PPV.
    pub synthesis_s: f64,
    /// Spectra, one-third octaves, running RMS ([`post_process`]).
    pub post_processing_s: f64,
}

/// Everything a prediction produces, receivers in the scenario's order.
#[derive(Debug, Clone)]
pub struct Prediction {
    /// The receivers.
    pub receivers: Vec<Receiver>,
    /// The unevenness content felt by an axle at y = 0 at t = 0, eq. (2.13).
    pub unevenness: Spectrum,
    /// The dynamic axle loads (of the FRF route, or of the time integration with unilateral
    /// tyres, [`SourceScenario::contact`]).
    pub axle_loads: AxleLoads,
    /// Per axle: the peak dynamic load and the intervals the wheel is off the road (none with
    /// linear contact: [`AxleLoads::loss_of_contact`] and the warnings say where the linear
    /// model's tyre would pull on the road).
    pub axles: Vec<AxleSummary>,
    /// The tyre–road contact model the axle loads were computed with.
    pub contact: ContactModel,
    /// The free-field displacement spectra per receiver and component, and the synthesis info.
    pub response: MovingLoadResponse,
    /// Particle velocity time histories per receiver `[v_x, v_y, v_z]` \[m/s\].
    pub velocity: Vec<[Signal; 3]>,
    /// Peak particle velocities per receiver (band-limited peaks, [`PPV_OVERSAMPLING`]).
    pub ppv: Vec<PpvSummary>,
    /// The TRRL estimate of the vertical PPV per receiver \[m/s\]
    /// ([`crate::empirical::trrl_estimate_m_s`]; `None` for profiles without one height and
    /// for buried receivers: eq. (1.1) is for the ground surface).
    pub trrl_ppv_z_m_s: Vec<Option<f64>>,
    /// Spectra, one-third octaves, running RMS and `KB_F` per receiver and component.
    pub post: PostProcessed,
    /// Warnings of every stage, in the order of the stages.
    pub warnings: Vec<Warning>,
    /// Whether the site's transfer functions came from the site store.
    pub site_from_store: bool,
    /// Stage timings.
    pub timings: StageTimings,
}

impl Prediction {
    /// One summary per receiver: the `receivers` array of `roadvib run`'s `summary.json`.
    pub fn receiver_summaries(&self) -> Vec<ReceiverSummary> {
        (0..self.receivers.len())
            .map(|r| ReceiverSummary::of(self, r))
            .collect()
    }
}

/// Predicts the free-field vibration of `source` passing over `site`, whose transfer
/// functions are `transfer` (computed on its frequencies at points that include the `(x,
/// depth)` of each of `site`'s receivers, usually [`SiteScenario::section_points`]; each
/// receiver is placed at its own `y`; with any `k_y`
/// step: the images of the loads along the road sit at `2π / dk_y`, and the synthesis warns
/// when they are too close). The table's warnings are not repeated in the result's: they
/// belong to whoever computed it.
pub fn predict_on_site(
    source: &SourceScenario,
    site: &SiteScenario,
    transfer: &TransferFunctions,
) -> Result<Prediction, PredictionError> {
    if source.grid.n != site.grid.n || source.grid.dt_s != site.grid.dt_s {
        return Err(PredictionError::GridMismatch {
            source_n: source.grid.n,
            source_dt_s: source.grid.dt_s,
            site_n: site.grid.n,
            site_dt_s: site.grid.dt_s,
        });
    }
    let started = Instant::now();
    let unevenness = source.unevenness()?;
    let (axle_loads, axles) = match source.contact {
        ContactModel::Linear => {
            let loads = source.axle_loads(&unevenness)?;
            let summaries = loads.summaries();
            (loads, summaries)
        }
        ContactModel::Unilateral => {
            let loads = source.unilateral_axle_loads(&UnilateralParams::default())?;
            (loads.axle_loads, loads.axles)
        }
    };
    // Each receiver takes the table's column of its (x, depth), placed at its own y.
    let site_tf = SiteTransfer::with_receivers(
        transfer,
        source.grid,
        site.soil.min_surface_wave_velocity_m_s(),
        &site.receivers,
    )
    .map_err(|_| PredictionError::TransferMismatch { what: "receivers" })?;
    let loads: Vec<AxleLoad> = axle_loads
        .axles
        .iter()
        .map(|a| AxleLoad {
            spectrum: a.spectrum.clone(),
            y0_m: a.initial_position_m,
        })
        .collect();
    let response = moving_load_response_on_nodes(&site_tf, &loads, source.speed_m_s)?;
    let velocity = response.velocity_time();
    // In parallel over the receivers (each peak is an oversampled transform); the first
    // failing receiver in order is the one reported.
    let ppv = velocity
        .par_iter()
        .map(|[x, y, z]| {
            ppv(
                x,
                y,
                z,
                PeakRefinement::Oversampled {
                    factor: PPV_OVERSAMPLING,
                },
            )
        })
        .collect::<Vec<_>>()
        .into_iter()
        .collect::<Result<Vec<_>, _>>()?;
    let trrl_ppv_z_m_s = site
        .receivers
        .iter()
        .map(|r| {
            // Eq. (1.1) predicts the vibration of the ground surface.
            if r.depth_m > 0.0 {
                return Ok(None);
            }
            trrl_estimate_m_s(
                &source.profile.unevenness,
                source.speed_m_s,
                site.x_source_m,
                r,
                &site.trrl_soil,
            )
        })
        .collect::<Result<Vec<_>, _>>()?;
    let synthesis_s = started.elapsed().as_secs_f64();
    let started = Instant::now();
    let post = post_process(&velocity)?;
    let post_processing_s = started.elapsed().as_secs_f64();

    let mut warnings: Vec<Warning> = axle_loads
        .warnings
        .iter()
        .cloned()
        .map(Warning::AxleLoads)
        .collect();
    warnings.extend(
        response
            .info
            .warnings
            .iter()
            .cloned()
            .map(Warning::Synthesis),
    );
    warnings.extend(post.warnings.iter().cloned().map(Warning::Bands));
    if post.band_range.is_none() {
        warnings.push(Warning::NoThirdOctaveBand {
            df_hz: source.grid.df_hz(),
            f_max_hz: source.grid.f_max_hz(),
        });
    }
    Ok(Prediction {
        receivers: site.receivers.clone(),
        unevenness,
        axle_loads,
        axles,
        contact: source.contact,
        response,
        velocity,
        ppv,
        trrl_ppv_z_m_s,
        post,
        warnings,
        site_from_store: false,
        timings: StageTimings {
            site_s: 0.0,
            synthesis_s,
            post_processing_s,
        },
    })
}

/// How [`predict`] runs.
#[derive(Clone, Copy, Default)]
pub struct PredictOptions<'a> {
    /// Where the site's transfer functions are looked up and kept (none: always computed,
    /// never stored).
    pub store: Option<&'a SiteStore>,
    /// Told the progress of the site's transfer functions, one unit per frequency.
    pub progress: Option<&'a dyn Observer>,
}

/// Predicts the free-field vibration of `scenario`: its site's transfer functions (from
/// `options.store` when it holds them, else computed and stored), then [`predict_on_site`].
/// The transfer functions' warnings come first in the result's. This is the deterministic
/// route whatever `[computation] method` says (a random road: one realization of it);
/// [`predict_statistics`] runs the scenario's method.
///
/// ```no_run
/// use roadvib::scenario::Scenario;
/// use roadvib::transfer::store::SiteStore;
/// use roadvib::{predict, PredictOptions};
///
/// let scenario = Scenario::from_path("examples/plateau_volvo_fe7.toml")?;
/// let store = SiteStore::new("cache");
/// let p = predict(&scenario, &PredictOptions { store: Some(&store), ..Default::default() })?;
/// println!("PPV z at {} m: {:.3} mm/s", p.receivers[0].x_m, p.ppv[0].z.ppv_m_s * 1e3);
/// # Ok::<(), roadvib::Error>(())
/// ```
pub fn predict(scenario: &Scenario, options: &PredictOptions) -> Result<Prediction, crate::Error> {
    let plan = plan::plan(scenario, &PlanOptions::default()).map_err(PredictionError::from)?;
    predict_planned(scenario, &plan, options)
}

/// [`predict`] after [`plan()`] (with the caller's [`PlanOptions`], e.g. a memory limit):
/// `plan` must be `scenario`'s; its warnings come first in the result's.
pub fn predict_planned(
    scenario: &Scenario,
    plan: &Plan,
    options: &PredictOptions,
) -> Result<Prediction, crate::Error> {
    let site = &scenario.site;
    let started = Instant::now();
    let grid = site_grid_params(site, scenario.source.speed_m_s).map_err(PredictionError::from)?;
    let omegas = site.transfer_omegas();
    let request = site.transfer_request(&omegas, grid);
    let (table, from_store, write_error) = match options.store {
        Some(store) => {
            let fetched = store
                .transfer_functions(&request, options.progress)
                .map_err(PredictionError::from)?;
            (fetched.table, fetched.from_store, fetched.write_error)
        }
        None => (
            transfer_functions(&request, options.progress).map_err(PredictionError::from)?,
            false,
            None,
        ),
    };
    let site_s = started.elapsed().as_secs_f64();
    let mut prediction = predict_on_site(&scenario.source, site, &table)?;
    let mut warnings: Vec<Warning> = plan.warnings.iter().cloned().map(Warning::Plan).collect();
    warnings.extend(table.info.warnings.iter().cloned().map(Warning::Transfer));
    if let (Some(store), Some(e)) = (options.store, write_error) {
        warnings.push(Warning::StoreNotWritten {
            dir: store.dir().to_path_buf(),
            cause: e.to_string(),
        });
    }
    warnings.append(&mut prediction.warnings);
    prediction.warnings = warnings;
    prediction.site_from_store = from_store;
    prediction.timings.site_s = site_s;
    Ok(prediction)
}
