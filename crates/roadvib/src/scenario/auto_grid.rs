//! The number of samples chosen when `[computation] n_samples` is omitted: the shortest
//! power-of-two record (at the given or default `dt_s`) that holds the passage and the
//! waves it sends to the receivers.
//!
//! A record `N dt`, centred on t = 0, holds a passage when on it
//!
//! - the axle loads raise neither wrap-around nor profile-outside-window warnings (the
//!   vehicle's response has died out at both ends: [`crate::vehicle::axle_loads::WRAP_AROUND_FRACTION`]);
//! - the slowest surface wave ([`crate::soil::SoilProfile::min_surface_wave_velocity_m_s`])
//!   from the last active load (0.1 % of the peak load, as the synthesis counts it) reaches
//!   the farthest receiver before the record ends: the synthesis's wrap-around warning is
//!   then silent as well.
//!
//! The loads are those of the FRF route whatever `[vehicle] contact` says (their support is
//! the same to within the lift-off intervals).

use super::site::SiteScenario;
use super::source::SourceScenario;
use super::{ScenarioError, ScenarioErrorKind};
use crate::fourier::{inverse_real, TimeGrid};
use crate::vehicle::AxleLoadWarning;

/// Shortest record tried (N = 256).
pub const AUTO_N_SAMPLES_MIN: usize = 256;
/// Longest record tried (N = 2^18: 2.6 · 10⁵ samples, 44 min at the report's dt).
pub const AUTO_N_SAMPLES_MAX: usize = 1 << 18;
/// A load sample at this fraction of the largest marks the load as active (the synthesis's
/// [`crate::moving_load::diagnostics`] threshold).
const ACTIVE_FRACTION: f64 = 1e-3;

/// Whether the record `grid` holds the passage of `source` and its waves at `site`'s
/// receivers (module doc); errors of the source on that grid are passed on.
pub fn holds(
    source: &SourceScenario,
    site: &SiteScenario,
    grid: TimeGrid,
) -> Result<bool, ScenarioError> {
    let mut src = source.clone();
    src.grid = grid;
    let unevenness = src
        .unevenness()
        .map_err(|c| ScenarioError::new(&src.file, ScenarioErrorKind::Profile(c)))?;
    let loads = src.axle_loads(&unevenness)?;
    if loads.warnings.iter().any(|w| {
        matches!(
            w,
            AxleLoadWarning::WrapAround { .. } | AxleLoadWarning::Profile { .. }
        )
    }) {
        return Ok(false);
    }
    let mut signals = Vec::new();
    for a in &loads.axles {
        match inverse_real(&a.spectrum) {
            Ok(s) => signals.push((a.initial_position_m, s)),
            Err(_) => return Ok(false),
        }
    }
    let peak = signals
        .iter()
        .flat_map(|(_, s)| s.values.iter().map(|v| v.abs()))
        .fold(0.0, f64::max);
    // A soil ensemble's record must hold the slowest member's waves too.
    let slowest =
        site.soil_uncertainty
            .as_ref()
            .map_or(site.soil.min_surface_wave_velocity_m_s(), |u| {
                u.members
                    .iter()
                    .map(|m| m.soil.min_surface_wave_velocity_m_s())
                    .fold(site.soil.min_surface_wave_velocity_m_s(), f64::min)
            });
    let record_end_s = grid.t_start_s + grid.duration_s();
    for (y0, s) in &signals {
        let Some(last) = s
            .values
            .iter()
            .rposition(|v| v.abs() >= ACTIVE_FRACTION * peak)
        else {
            continue;
        };
        let t_last = grid.t_start_s + last as f64 * grid.dt_s;
        let y_load = y0 + source.speed_m_s * t_last;
        for r in &site.receivers {
            let d =
                ((r.x_m - site.x_source_m).powi(2) + (r.y_m - y_load).powi(2) + r.depth_m.powi(2))
                    .sqrt();
            if t_last + d / slowest > record_end_s {
                return Ok(false);
            }
        }
    }
    Ok(true)
}

/// The shortest power of two in `[AUTO_N_SAMPLES_MIN, AUTO_N_SAMPLES_MAX]` whose record at
/// `source.grid.dt_s` holds the passage (module doc).
pub fn auto_n_samples(
    source: &SourceScenario,
    site: &SiteScenario,
) -> Result<usize, ScenarioError> {
    let dt_s = source.grid.dt_s;
    let mut n = AUTO_N_SAMPLES_MIN;
    while n <= AUTO_N_SAMPLES_MAX {
        let grid = TimeGrid::centred(n, dt_s).map_err(|cause| {
            ScenarioError::new(
                &source.file,
                ScenarioErrorKind::Computation {
                    n_samples: n,
                    dt_s,
                    cause,
                },
            )
        })?;
        if holds(source, site, grid)? {
            return Ok(n);
        }
        n *= 2;
    }
    Err(ScenarioError::new(
        &source.file,
        ScenarioErrorKind::NoRecordLength {
            dt_s,
            n_max: AUTO_N_SAMPLES_MAX,
        },
    ))
}
