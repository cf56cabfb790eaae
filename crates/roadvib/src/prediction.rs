//! The prediction end to end (report §2.4, §3.5): axle loads of the source, transfer functions
//! of the site, the moving-load synthesis eq. (2.44) and the peak particle velocities.
//!
//! The site's transfer functions are computed apart ([`crate::transfer::site_transfer`]) so
//! that one site serves many vehicles, profiles and speeds: the synthesis runs on the table's
//! own `k_y` nodes ([`crate::moving_load::moving_load_response_on_nodes`]), whatever speed
//! their step was chosen for.

use crate::fourier::{Signal, Spectrum};
use crate::moving_load::{
    moving_load_response_on_nodes, AxleLoad, MovingLoadError, MovingLoadResponse, SiteTransfer,
};
use crate::response::{ppv, PeakRefinement, PpvSummary, ResponseError};
use crate::scenario::{ScenarioError, SiteScenario, SourceScenario};
use crate::transfer::{TransferError, TransferFunctions, TransferGridParams};
use crate::vehicle::AxleLoads;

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
        /// Source dt [s].
        source_dt_s: f64,
        /// Site N.
        site_n: usize,
        /// Site dt [s].
        site_dt_s: f64,
    },
    /// The synthesis failed.
    #[error(transparent)]
    MovingLoad(#[from] MovingLoadError),
    /// The peak values failed.
    #[error(transparent)]
    Response(#[from] ResponseError),
    /// The profile failed.
    #[error(transparent)]
    Profile(#[from] crate::profile::ProfileError),
}

/// The transfer functions of `site` on its frequencies and receivers, with the grid
/// parameters `grid` (for a moving load: [`TransferGridParams::for_moving_load`]).
pub fn site_transfer_functions(
    site: &SiteScenario,
    grid: &TransferGridParams,
) -> Result<TransferFunctions, TransferError> {
    crate::transfer::site_transfer_functions_with_progress(site, grid, &|_, _| {})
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

/// Everything a prediction produces.
#[derive(Debug, Clone)]
pub struct Prediction {
    /// The unevenness content felt by an axle at y = 0 at t = 0, eq. (2.13).
    pub unevenness: Spectrum,
    /// The dynamic axle loads.
    pub axle_loads: AxleLoads,
    /// The free-field displacement spectra per receiver and component, and the synthesis info.
    pub response: MovingLoadResponse,
    /// Particle velocity time histories per receiver `[v_x, v_y, v_z]` [m/s].
    pub velocity: Vec<[Signal; 3]>,
    /// Peak particle velocities per receiver.
    pub ppv: Vec<PpvSummary>,
}

/// Predicts the free-field vibration of `source` passing over the site whose transfer
/// functions are `transfer` (computed for `site` on its frequencies, with any `k_y` step: the
/// images of the loads along the road sit at `2π / dk_y`, and the synthesis warns when they
/// are too close).
pub fn predict(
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
    let unevenness = source.unevenness()?;
    let axle_loads = source.axle_loads(&unevenness)?;
    let y_m: Vec<f64> = site.receivers.iter().map(|r| r.y_m).collect();
    let site_tf = SiteTransfer::new(
        transfer,
        &y_m,
        source.grid,
        site.soil.min_surface_wave_velocity_m_s(),
    );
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
    let ppv = velocity
        .iter()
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
        .collect::<Result<Vec<_>, _>>()?;
    Ok(Prediction {
        unevenness,
        axle_loads,
        response,
        velocity,
        ppv,
    })
}

/// The TRRL estimate of eq. (1.1) for a receiver, with the report's medium-stiff sandy soil
/// (s = 0.94, n = −0.74, §3.5.2) and both wheel paths, or `None` for a profile without a
/// single height (measured, ISO 8608).
///
/// The distance is measured, as in §3.5.2–3.5.3, from the receiver to the nearest point where
/// the unevenness starts, on the wheel path `x_S`: the ramp starts `y = ±(L/2 + l)` of a
/// plateau (the report's `sqrt((x − 0.75)² + 6.20²)`), the ends `±L/2` of a bump, the joint
/// at `y = 0` (the report's `x − 0.75`).
pub fn trrl_estimate_m_s(
    source: &SourceScenario,
    x_source_m: f64,
    receiver: &crate::scenario::ReceiverPoint,
) -> Option<f64> {
    use crate::empirical::{
        source_receiver_distance_m, trrl_ppv_m_s, PlanPoint, TrrlSoil, WheelPaths,
    };
    use crate::profile::Unevenness;
    let (height_m, starts): (f64, Vec<f64>) = match &source.profile.unevenness {
        Unevenness::SinePlateau(p) => {
            let e = p.plateau_length_m / 2.0 + p.ramp_length_m;
            (p.height_m, vec![-e, e])
        }
        Unevenness::TrapezoidPlateau(p) => {
            let e = p.plateau_length_m / 2.0 + p.ramp_length_m;
            (p.height_m, vec![-e, e])
        }
        Unevenness::SineBump(b) => (b.height_m, vec![-b.length_m / 2.0, b.length_m / 2.0]),
        Unevenness::Joint(j) => (j.height_m, vec![0.0]),
        _ => return None,
    };
    let r = starts
        .iter()
        .map(|&y| {
            source_receiver_distance_m(
                PlanPoint {
                    x_m: receiver.x_m,
                    y_m: receiver.y_m,
                },
                PlanPoint {
                    x_m: x_source_m,
                    y_m: y,
                },
            )
        })
        .fold(f64::INFINITY, f64::min);
    trrl_ppv_m_s(
        height_m,
        source.speed_m_s,
        r,
        &TrrlSoil::MEDIUM_STIFF_SAND,
        WheelPaths::Both,
    )
    .ok()
}
