//! Seismic cone penetration test (report §4.4.3, figs 4.15–4.16): interval velocities from
//! the delay between two geophones in the cone, the Poisson ratio from the shear and the
//! compression velocities, and a layered model from them.
//!
//! # Interval velocity
//!
//! A source at the surface, `s` from the cone's axis (a horizontal impact on a beam for shear
//! waves, a vertical one for compression waves), and two geophones in the cone at depths
//! `z₁ < z₂`. Along straight rays, the slant paths are `R = √(z² + s²)` and the interval
//! velocity is
//!
//! ```text
//! v = (R₂ − R₁) / Δt
//! ```
//!
//! with `Δt` the arrival at the lower geophone minus the arrival at the upper one. Straight
//! rays are exact in a homogeneous soil and, for any layering, with the source on the axis
//! (`s = 0`); with an offset, an interval next to a velocity contrast is biased (the usual
//! pseudo-interval limitation: keep `s` small against the depth).
//!
//! # Delay
//!
//! - [`DelayMethod::CrossCorrelation`]: the lag of the largest cross-correlation
//!   `r(τ) = Σ_n u₁[n] u₂[n + τ]` over `0 ≤ τ ≤ τ_max`, refined below one sample by the
//!   parabola through the peak and its neighbours, `δ = (r₋ − r₊) / (2 (r₋ − 2 r₀ + r₊))`
//!   (the records' own shapes are compared: no pick is needed).
//! - [`DelayMethod::FirstArrival`]: the first time each record's magnitude reaches a
//!   fraction of its largest magnitude, interpolated linearly between samples; `Δt` is the
//!   difference of the two picks.
//!
//! # Poisson's ratio
//!
//! From `r = v_p / v_s`: `ν = (r² − 2) / (2 (r² − 1))` (`r > √2`; `ν = 1/3` for `r = 2`).

pub mod config;

use super::error::{check, SiteIdError};
use crate::soil::{Base, Halfspace, Layer, SoilProfile};

/// Default fraction of the largest magnitude that marks a first arrival
/// ([`DelayMethod::FirstArrival`]).
pub const DEFAULT_ARRIVAL_FRACTION: f64 = 0.1;

/// Which wave a shot makes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Wave {
    /// Shear (horizontal impact).
    S,
    /// Compression (vertical impact).
    P,
}

/// How the delay between the geophones is measured (module doc).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum DelayMethod {
    /// Cross-correlation with sub-sample refinement.
    CrossCorrelation,
    /// First-arrival picks at `fraction` of each record's largest magnitude (`0 < fraction < 1`).
    FirstArrival {
        /// The threshold as a fraction of the largest magnitude.
        fraction: f64,
    },
}

/// One shot: the records of the two geophones.
#[derive(Debug, Clone, PartialEq)]
pub struct Shot {
    /// Depth of the upper geophone \[m\].
    pub depth_upper_m: f64,
    /// Depth of the lower geophone \[m\] (`>` the upper).
    pub depth_lower_m: f64,
    /// The wave.
    pub wave: Wave,
    /// The upper geophone's record (any unit; both records sampled together).
    pub upper: Vec<f64>,
    /// The lower geophone's record.
    pub lower: Vec<f64>,
    /// Sample rate \[Hz\].
    pub sample_rate_hz: f64,
}

/// The interval velocity of one shot.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Interval {
    /// Depth of the upper geophone \[m\].
    pub depth_top_m: f64,
    /// Depth of the lower geophone \[m\].
    pub depth_bottom_m: f64,
    /// The wave.
    pub wave: Wave,
    /// Arrival at the lower geophone minus arrival at the upper one \[s\].
    pub delay_s: f64,
    /// `R₂ − R₁` \[m\].
    pub path_difference_m: f64,
    /// `(R₂ − R₁) / Δt` \[m/s\].
    pub velocity_m_s: f64,
    /// Largest normalised cross-correlation of the two records (1: the same shape), for
    /// either method: a low value says the records are not the same arrival.
    pub correlation: f64,
}

/// `√(z² + s²)`.
pub fn slant_path_m(depth_m: f64, source_offset_m: f64) -> f64 {
    depth_m.hypot(source_offset_m)
}

/// `ν` from `v_p / v_s` (module doc); NaN when `v_p / v_s ≤ √2`.
pub fn poisson_ratio(vp_m_s: f64, vs_m_s: f64) -> f64 {
    let r2 = (vp_m_s / vs_m_s).powi(2);
    if r2 > 2.0 {
        (r2 - 2.0) / (2.0 * (r2 - 1.0))
    } else {
        f64::NAN
    }
}

/// The lag of the largest cross-correlation of `lower` against `upper` in `[0, max_lag]`
/// samples, refined by a parabola (module doc), and the normalised correlation there.
/// `None` if a record is silent or shorter than 3 samples.
pub fn cross_correlation_delay(upper: &[f64], lower: &[f64], max_lag: usize) -> Option<(f64, f64)> {
    let n = upper.len().min(lower.len());
    if n < 3 {
        return None;
    }
    let energy = |x: &[f64]| x[..n].iter().map(|v| v * v).sum::<f64>();
    let norm = (energy(upper) * energy(lower)).sqrt();
    if norm == 0.0 || !norm.is_finite() {
        return None;
    }
    let max_lag = max_lag.min(n - 1);
    let r = |lag: usize| -> f64 { (0..n - lag).map(|i| upper[i] * lower[i + lag]).sum() };
    let values: Vec<f64> = (0..=max_lag).map(r).collect();
    let (best, &peak) = values
        .iter()
        .enumerate()
        .max_by(|a, b| a.1.total_cmp(b.1))?;
    let shift = if best > 0 && best < max_lag {
        let (minus, plus) = (values[best - 1], values[best + 1]);
        let curvature = minus - 2.0 * peak + plus;
        if curvature < 0.0 {
            0.5 * (minus - plus) / curvature
        } else {
            0.0
        }
    } else {
        0.0
    };
    Some((best as f64 + shift, peak / norm))
}

/// The first time (in samples, interpolated) at which `|x|` reaches `fraction` of its largest
/// value; `None` for a silent record.
pub fn first_arrival(x: &[f64], fraction: f64) -> Option<f64> {
    let peak = x.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    if peak == 0.0 || !peak.is_finite() {
        return None;
    }
    let level = fraction * peak;
    let j = x.iter().position(|v| v.abs() >= level)?;
    if j == 0 {
        return Some(0.0);
    }
    let (a, b) = (x[j - 1].abs(), x[j].abs());
    Some((j - 1) as f64 + (level - a) / (b - a))
}

/// The interval velocity of `shot` with the source `source_offset_m` from the axis (module
/// doc). `max_delay_s`: the largest delay searched by cross-correlation.
pub fn interval_velocity(
    shot: &Shot,
    source_offset_m: f64,
    method: DelayMethod,
    max_delay_s: f64,
) -> Result<Interval, SiteIdError> {
    let at = format!("shot at {} m", shot.depth_upper_m);
    check(
        &format!("{at}: depth_upper_m"),
        shot.depth_upper_m,
        shot.depth_upper_m.is_finite() && shot.depth_upper_m >= 0.0,
        ">= 0",
    )?;
    check(
        &format!("{at}: depth of the lower geophone"),
        shot.depth_lower_m,
        shot.depth_lower_m > shot.depth_upper_m && shot.depth_lower_m.is_finite(),
        "> the upper geophone's depth",
    )?;
    check(
        "source_offset_m",
        source_offset_m,
        source_offset_m.is_finite() && source_offset_m >= 0.0,
        ">= 0",
    )?;
    check(
        &format!("{at}: sample rate"),
        shot.sample_rate_hz,
        shot.sample_rate_hz.is_finite() && shot.sample_rate_hz > 0.0,
        "> 0",
    )?;
    let dt = 1.0 / shot.sample_rate_hz;
    let silent = || SiteIdError::TooFew {
        what: format!("{at}: samples above zero in both records"),
        count: 0,
        min: 3,
    };
    let max_lag = (max_delay_s / dt).ceil().max(1.0) as usize;
    let (lag_cc, correlation) =
        cross_correlation_delay(&shot.upper, &shot.lower, max_lag).ok_or_else(silent)?;
    let delay_samples = match method {
        DelayMethod::CrossCorrelation => lag_cc,
        DelayMethod::FirstArrival { fraction } => {
            check(
                "first-arrival fraction",
                fraction,
                fraction > 0.0 && fraction < 1.0,
                "in (0, 1)",
            )?;
            let upper = first_arrival(&shot.upper, fraction).ok_or_else(silent)?;
            let lower = first_arrival(&shot.lower, fraction).ok_or_else(silent)?;
            lower - upper
        }
    };
    let delay_s = delay_samples * dt;
    let path_difference_m = slant_path_m(shot.depth_lower_m, source_offset_m)
        - slant_path_m(shot.depth_upper_m, source_offset_m);
    check(
        &format!("{at}: delay [s]"),
        delay_s,
        delay_s > 0.0,
        "> 0 (the lower geophone's arrival after the upper one's)",
    )?;
    Ok(Interval {
        depth_top_m: shot.depth_upper_m,
        depth_bottom_m: shot.depth_lower_m,
        wave: shot.wave,
        delay_s,
        path_difference_m,
        velocity_m_s: path_difference_m / delay_s,
        correlation,
    })
}

/// One depth interval of the profile: its shear and compression velocities where measured.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ProfileInterval {
    /// Top \[m\].
    pub depth_top_m: f64,
    /// Bottom \[m\].
    pub depth_bottom_m: f64,
    /// Shear velocity \[m/s\].
    pub vs_m_s: Option<f64>,
    /// Compression velocity \[m/s\].
    pub vp_m_s: Option<f64>,
}

impl ProfileInterval {
    /// Poisson's ratio where both velocities are known (NaN when `v_p/v_s ≤ √2`).
    pub fn poisson_ratio(&self) -> Option<f64> {
        Some(poisson_ratio(self.vp_m_s?, self.vs_m_s?))
    }
}

/// The S and P intervals of the same depths side by side, from the top down.
pub fn profile_intervals(intervals: &[Interval]) -> Vec<ProfileInterval> {
    let mut out: Vec<ProfileInterval> = Vec::new();
    let mut sorted = intervals.to_vec();
    sorted.sort_by(|a, b| a.depth_top_m.total_cmp(&b.depth_top_m));
    for i in sorted {
        let same = |p: &ProfileInterval| {
            p.depth_top_m == i.depth_top_m && p.depth_bottom_m == i.depth_bottom_m
        };
        let index = match out.iter().position(same) {
            Some(index) => index,
            None => {
                out.push(ProfileInterval {
                    depth_top_m: i.depth_top_m,
                    depth_bottom_m: i.depth_bottom_m,
                    vs_m_s: None,
                    vp_m_s: None,
                });
                out.len() - 1
            }
        };
        let p = &mut out[index];
        match i.wave {
            Wave::S => p.vs_m_s = Some(i.velocity_m_s),
            Wave::P => p.vp_m_s = Some(i.velocity_m_s),
        }
    }
    out
}

/// A layered model from the S intervals: a layer from the surface (or the previous
/// interval's bottom) to each interval's bottom with its `v_s`, the last interval's values
/// as the half-space. `v_p` is the interval's own, else from `default_poisson_ratio`;
/// `density_kg_m3` and `damping_ratio` for every material. Errors if the intervals overlap
/// or an interval has no shear velocity.
pub fn layered_model(
    intervals: &[ProfileInterval],
    default_poisson_ratio: f64,
    density_kg_m3: f64,
    damping_ratio: f64,
) -> Result<SoilProfile, SiteIdError> {
    let mut layers = Vec::new();
    let mut top_m = 0.0;
    for p in intervals {
        let Some(vs) = p.vs_m_s else {
            return Err(SiteIdError::TooFew {
                what: format!("shear-wave shots for the interval at {} m", p.depth_top_m),
                count: 0,
                min: 1,
            });
        };
        check(
            &format!("interval at {} m: depth_top_m", p.depth_top_m),
            p.depth_top_m,
            p.depth_top_m >= top_m - 1e-9,
            "at or below the previous interval's bottom (intervals must not overlap)",
        )?;
        let vp = p
            .vp_m_s
            .unwrap_or_else(|| super::bounds::cp_from_poisson(vs, default_poisson_ratio));
        layers.push(Layer {
            thickness_m: p.depth_bottom_m - top_m,
            density_kg_m3,
            cs_m_s: vs,
            cp_m_s: vp,
            beta_s: damping_ratio,
            beta_p: damping_ratio,
        });
        top_m = p.depth_bottom_m;
    }
    // The deepest interval's material continues down as the half-space.
    let Some(deepest) = layers.pop() else {
        return Err(SiteIdError::TooFew {
            what: "SCPT intervals with a shear velocity".into(),
            count: 0,
            min: 1,
        });
    };
    SoilProfile::new(
        layers,
        Base::Halfspace(Halfspace {
            density_kg_m3,
            cs_m_s: deepest.cs_m_s,
            cp_m_s: deepest.cp_m_s,
            beta_s: damping_ratio,
            beta_p: damping_ratio,
        }),
    )
    .map_err(SiteIdError::from)
}

#[cfg(test)]
mod tests;
