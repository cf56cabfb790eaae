//! Material damping from the attenuation of surface waves with distance (report §4.4.3
//! names it the hardest soil parameter and its estimation from SASW data work in progress):
//! the spectral amplitudes of an impact at a line of receivers against the geometric
//! spreading of the layered model's own Green's functions.
//!
//! # Method
//!
//! Receivers at distances `r_1 < … < r_n` (`n ≥ 3`) from a vertical impact on the surface,
//! records of `M ≥ 1` impacts. Per frequency, the amplitude `A_i(f) = sqrt(mean |U_i(f)|²)`
//! over the impacts ([`receiver_amplitudes`]; velocity, acceleration or displacement alike:
//! their factor `iω` is common to every receiver). The model is the elastic profile given
//! (thicknesses, velocities, densities: e.g. from [`mod@crate::site_id::invert`]) with one
//! damping ratio `β` in every material (`β_s = β_p = β`), its vertical displacement
//! `G_i(β) = |u_z(r_i, f)|` of a unit vertical surface force
//! ([`crate::soil::axisymmetric_green`], all modes, body waves and the near field). The source
//! spectrum is unknown and common to all receivers, so it is eliminated by the mean of the
//! log residuals:
//!
//! ```text
//! e_i(β) = ln A_i − ln G_i(β),   m(β) = sqrt( (1/n) Σ (e_i − ē)² )
//! ```
//!
//! and `β(f)` minimizes `m` over `[beta_min, beta_max]`: a scan of [`SCAN_POINTS`] values
//! evenly spaced in `ln β` brackets the smallest, then a golden-section search narrows the
//! bracket to `beta_tolerance`.
//!
//! The estimate is the mean of `β(f)` over the frequencies used, with its scatter (standard
//! deviation) and the standard error of the mean (scatter / `sqrt(n_f)`). One equivalent `β`
//! is what the attenuation over the receivers' band resolves; a per-layer damping profile
//! needs `β(f)` inverted with each layer's share of the surface wave's energy (Rix et al.,
//! not done here).
//!
//! # References
//!
//! - G. J. Rix, C. G. Lai, A. W. Spang, "In situ measurement of damping ratio using surface
//!   waves", J. Geotech. Geoenviron. Eng. 126(5), 472–480 (2000).

use super::error::{check, check_band, SiteIdError};
use crate::fourier::{forward_real, Signal};
use crate::soil::{axisymmetric_green, LayeredKernel, SoilProfile, WavenumberGridParams};
use rayon::prelude::*;

pub mod config;

/// Values of `β` scanned (evenly in `ln β`) before the golden-section search.
pub const SCAN_POINTS: usize = 16;

/// Parameters of the estimate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DampingParams {
    /// Lowest frequency used \[Hz\].
    pub f_min_hz: f64,
    /// Highest frequency used \[Hz\].
    pub f_max_hz: f64,
    /// Most frequencies used (picked evenly in `ln f` from the bins with power): each costs
    /// about `SCAN_POINTS + 25` Green's functions.
    pub max_frequencies: usize,
    /// A bin is used when every receiver's power is at least this fraction (> 0) of its
    /// largest.
    pub min_relative_power: f64,
    /// Smallest `β` searched.
    pub beta_min: f64,
    /// Largest `β` searched.
    pub beta_max: f64,
    /// Width of the final bracket of `β`.
    pub beta_tolerance: f64,
}

impl Default for DampingParams {
    fn default() -> Self {
        Self {
            f_min_hz: 5.0,
            f_max_hz: 100.0,
            max_frequencies: 24,
            min_relative_power: 1e-4,
            beta_min: 0.002,
            beta_max: 0.2,
            beta_tolerance: 1e-5,
        }
    }
}

impl DampingParams {
    /// Checks the ranges.
    pub fn validate(&self) -> Result<(), SiteIdError> {
        check_band(self.f_min_hz, self.f_max_hz)?;
        check(
            "max_frequencies",
            self.max_frequencies as f64,
            self.max_frequencies >= 1,
            ">= 1",
        )?;
        check(
            "min_relative_power",
            self.min_relative_power,
            self.min_relative_power > 0.0 && self.min_relative_power < 1.0,
            "in (0, 1): a bin without power has no amplitude to fit",
        )?;
        check("beta_min", self.beta_min, self.beta_min > 0.0, "> 0")?;
        check(
            "beta_max",
            self.beta_max,
            self.beta_max > self.beta_min && self.beta_max < crate::soil::layer::MAX_DAMPING_RATIO,
            "> beta_min and < 0.5",
        )?;
        check(
            "beta_tolerance",
            self.beta_tolerance,
            self.beta_tolerance >= 1e-9 * self.beta_max,
            ">= 1e-9 beta_max (a finer bracket is below the rounding of β)",
        )
    }
}

/// `β` at one frequency.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DampingPoint {
    /// Frequency \[Hz\].
    pub frequency_hz: f64,
    /// The damping ratio that fits best.
    pub beta: f64,
    /// Its misfit `m(β)` (RMS of the log-amplitude residuals).
    pub misfit: f64,
    /// Whether the best `β` lies at an end of the search range (no minimum inside it).
    pub at_bound: bool,
}

/// The estimate (module doc).
#[derive(Debug, Clone, PartialEq)]
pub struct DampingEstimate {
    /// Per frequency.
    pub points: Vec<DampingPoint>,
    /// Mean of `β(f)` over the points not at a bound.
    pub beta: f64,
    /// Standard deviation of those `β(f)`.
    pub beta_scatter: f64,
    /// Standard error of the mean, `beta_scatter / sqrt(n)`.
    pub beta_std_error: f64,
    /// The profile with `β_s = β_p = beta` in every material.
    pub soil: SoilProfile,
}

/// The frequencies of the one-sided spectrum of `records[impact][receiver]` (all on one grid)
/// within `[f_min, f_max]` and the amplitudes `A[f][receiver]` (module doc) at the bins where
/// every receiver holds at least `min_relative_power` of its largest power in the band, at
/// most `max_frequencies` of them evenly in `ln f`.
pub fn receiver_amplitudes(
    records: &[Vec<Signal>],
    params: &DampingParams,
) -> Result<(Vec<f64>, Vec<Vec<f64>>), SiteIdError> {
    params.validate()?;
    let n_rec = records.first().map_or(0, Vec::len);
    if records.is_empty() || n_rec < 3 || records.iter().any(|r| r.len() != n_rec) {
        return Err(SiteIdError::TooFew {
            what: "records: impacts with the same receivers, each at 3 or more receivers".into(),
            count: n_rec,
            min: 3,
        });
    }
    let grid = records[0][0].grid;
    let mut power: Vec<Vec<f64>> = Vec::new(); // [receiver][bin]
    for i in 0..n_rec {
        let mut sum: Vec<f64> = Vec::new();
        for impact in records {
            if impact[i].grid != grid {
                return Err(SiteIdError::Records {
                    context: format!("receiver {i}"),
                    message: "every record must share one time grid (length and rate)".into(),
                });
            }
            let s = forward_real(&impact[i]).map_err(|e| SiteIdError::Records {
                context: format!("receiver {i}"),
                message: e.to_string(),
            })?;
            if sum.is_empty() {
                sum = vec![0.0; s.values.len()];
            }
            for (a, v) in sum.iter_mut().zip(&s.values) {
                *a += v.norm_sqr();
            }
        }
        power.push(sum.iter().map(|p| p / records.len() as f64).collect());
    }
    let df = grid.df_hz();
    let band: Vec<usize> = (1..power[0].len())
        .filter(|&m| {
            let f = m as f64 * df;
            f >= params.f_min_hz && f <= params.f_max_hz
        })
        .collect();
    let largest: Vec<f64> = power
        .iter()
        .map(|p| band.iter().map(|&m| p[m]).fold(0.0, f64::max))
        .collect();
    let usable: Vec<usize> = band
        .into_iter()
        .filter(|&m| {
            power
                .iter()
                .zip(&largest)
                .all(|(p, l)| *l > 0.0 && p[m] >= params.min_relative_power * l)
        })
        .collect();
    if usable.is_empty() {
        return Err(SiteIdError::Records {
            context: "records".into(),
            message: format!(
                "no frequency bin in {} … {} Hz holds power at every receiver",
                params.f_min_hz, params.f_max_hz
            ),
        });
    }
    let picked = pick_log_spaced(&usable, params.max_frequencies, df);
    let freqs = picked.iter().map(|&m| m as f64 * df).collect();
    let amps = picked
        .iter()
        .map(|&m| power.iter().map(|p| p[m].sqrt()).collect())
        .collect();
    Ok((freqs, amps))
}

/// At most `count` of the bins `usable` (increasing), the nearest to evenly spaced `ln f`.
fn pick_log_spaced(usable: &[usize], count: usize, df: f64) -> Vec<usize> {
    if usable.len() <= count {
        return usable.to_vec();
    }
    let (lo, hi) = (
        (usable[0] as f64 * df).ln(),
        (usable[usable.len() - 1] as f64 * df).ln(),
    );
    let mut out: Vec<usize> = (0..count)
        .map(|j| {
            let target = lo + (hi - lo) * j as f64 / (count - 1).max(1) as f64;
            *usable
                .iter()
                .min_by(|a, b| {
                    ((**a as f64 * df).ln() - target)
                        .abs()
                        .total_cmp(&((**b as f64 * df).ln() - target).abs())
                })
                .unwrap_or(&usable[0])
        })
        .collect();
    out.dedup();
    out
}

/// `m(β)` at one frequency (module doc).
fn misfit(
    soil: &SoilProfile,
    beta: f64,
    r_m: &[f64],
    frequency_hz: f64,
    ln_amplitudes: &[f64],
) -> Result<f64, SiteIdError> {
    let damped = soil.with_uniform_damping(beta)?;
    let kernel = LayeredKernel::new(&damped, 0.0, 0.0)?;
    let g = axisymmetric_green(
        &kernel,
        r_m,
        &[frequency_hz],
        &WavenumberGridParams::default(),
    )?;
    let e: Vec<f64> = ln_amplitudes
        .iter()
        .zip(&g.uz[0])
        .map(|(a, u)| a - u.norm().ln())
        .collect();
    let mean = e.iter().sum::<f64>() / e.len() as f64;
    Ok((e.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / e.len() as f64).sqrt())
}

/// The best `β` at one frequency: scan, then golden section (module doc).
fn fit_one(
    soil: &SoilProfile,
    r_m: &[f64],
    frequency_hz: f64,
    amplitudes: &[f64],
    params: &DampingParams,
) -> Result<DampingPoint, SiteIdError> {
    let ln_a: Vec<f64> = amplitudes.iter().map(|a| a.ln()).collect();
    let m = |beta: f64| misfit(soil, beta, r_m, frequency_hz, &ln_a);
    let (l0, l1) = (params.beta_min.ln(), params.beta_max.ln());
    let scan: Vec<f64> = (0..SCAN_POINTS)
        .map(|j| (l0 + (l1 - l0) * j as f64 / (SCAN_POINTS - 1) as f64).exp())
        .collect();
    let values = scan
        .iter()
        .map(|&b| m(b))
        .collect::<Result<Vec<f64>, _>>()?;
    let best = (0..SCAN_POINTS)
        .min_by(|&a, &b| values[a].total_cmp(&values[b]))
        .unwrap_or(0);
    let (mut a, mut b) = (
        scan[best.saturating_sub(1)],
        scan[(best + 1).min(SCAN_POINTS - 1)],
    );
    let ratio = (5.0_f64.sqrt() - 1.0) / 2.0;
    let (mut c, mut d) = (b - ratio * (b - a), a + ratio * (b - a));
    let (mut fc, mut fd) = (m(c)?, m(d)?);
    while b - a > params.beta_tolerance {
        if fc < fd {
            (b, d, fd) = (d, c, fc);
            c = b - ratio * (b - a);
            fc = m(c)?;
        } else {
            (a, c, fc) = (c, d, fd);
            d = a + ratio * (b - a);
            fd = m(d)?;
        }
    }
    let beta = 0.5 * (a + b);
    let at_bound = (best == 0 && beta - params.beta_min < 2.0 * params.beta_tolerance)
        || (best == SCAN_POINTS - 1 && params.beta_max - beta < 2.0 * params.beta_tolerance);
    Ok(DampingPoint {
        frequency_hz,
        beta,
        misfit: m(beta)?,
        at_bound,
    })
}

/// The damping estimate (module doc) of the amplitudes `amplitudes[f][receiver]` at
/// `frequencies_hz` and receiver distances `r_m`, against the elastic profile `soil`.
/// Frequencies in parallel.
pub fn estimate_damping(
    soil: &SoilProfile,
    r_m: &[f64],
    frequencies_hz: &[f64],
    amplitudes: &[Vec<f64>],
    params: &DampingParams,
) -> Result<DampingEstimate, SiteIdError> {
    params.validate()?;
    if r_m.len() < 3 {
        return Err(SiteIdError::TooFew {
            what: "receivers".into(),
            count: r_m.len(),
            min: 3,
        });
    }
    for (i, r) in r_m.iter().enumerate() {
        check(&format!("receivers[{i}].distance_m"), *r, *r > 0.0, "> 0")?;
    }
    if amplitudes.len() != frequencies_hz.len()
        || amplitudes
            .iter()
            .any(|a| a.len() != r_m.len() || a.iter().any(|v| !(v.is_finite() && *v > 0.0)))
    {
        return Err(SiteIdError::Records {
            context: "amplitudes".into(),
            message: "one positive amplitude per frequency and receiver is needed".into(),
        });
    }
    let points = frequencies_hz
        .par_iter()
        .zip(amplitudes)
        .map(|(&f, a)| fit_one(soil, r_m, f, a, params))
        .collect::<Result<Vec<_>, _>>()?;
    let inside: Vec<f64> = points
        .iter()
        .filter(|p| !p.at_bound)
        .map(|p| p.beta)
        .collect();
    if inside.is_empty() {
        return Err(SiteIdError::Records {
            context: "damping".into(),
            message: format!(
                "at every frequency the best damping ratio is at an end of [{}, {}]: widen beta_min/beta_max, or check the distances and the soil model",
                params.beta_min, params.beta_max
            ),
        });
    }
    let n = inside.len() as f64;
    let beta = inside.iter().sum::<f64>() / n;
    let beta_scatter = if inside.len() > 1 {
        (inside.iter().map(|b| (b - beta).powi(2)).sum::<f64>() / (n - 1.0)).sqrt()
    } else {
        0.0
    };
    Ok(DampingEstimate {
        points,
        beta,
        beta_scatter,
        beta_std_error: beta_scatter / n.sqrt(),
        soil: soil.with_uniform_damping(beta)?,
    })
}

#[cfg(test)]
mod tests;
