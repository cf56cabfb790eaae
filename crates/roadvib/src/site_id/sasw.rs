//! Spectral analysis of surface waves (report §4.4.2–4.4.3): the experimental dispersion curve
//! from records of an impact at two receivers, in one or several set-ups.
//!
//! # One set-up
//!
//! Receivers at distances `x₁ < x₂` from the source on one line, `d = x₂ − x₁`, records of
//! `M ≥ 1` impacts. With `U₁, U₂` the spectra of one impact's records (the convention of
//! [`crate::fourier`], `∫ u(t) e^{−iωt} dt`), the averaged cross- and auto-spectra
//!
//! ```text
//! G₁₂ = Σ conj(U₁) U₂,   G₁₁ = Σ |U₁|²,   G₂₂ = Σ |U₂|²,   γ² = |G₁₂|² / (G₁₁ G₂₂)
//! ```
//!
//! ([`crate::fourier::forward_real`]; a record of odd length loses its last sample) give the
//! phase difference `Δφ(f) = −arg G₁₂` (a delay `τ` is `e^{−iωτ}`), unwrapped from the
//! lowest frequency up (jumps of more than π taken as 2π), and the phase velocity
//!
//! ```text
//! c(f) = 2π f d / Δφ(f)
//! ```
//!
//! Kept are the points with `γ² ≥ min_coherence` (with one impact `γ² = 1`: no masking),
//! with both auto-spectra at least `min_relative_power` of their largest value (60 dB down by
//! default: below, a bin holds no signal, whatever its coherence), and with a wavelength `λ = c/f` within the filter `d / max_spacing_per_wavelength ≤ λ ≤ d /
//! min_spacing_per_wavelength`: the conventional criterion `λ/3 < d < 2λ` [Heisey et al.
//! 1982] by default — shorter waves are attenuated and their phase ambiguous, longer ones
//! not yet surface waves at the near receiver.
//!
//! # Several set-ups
//!
//! The points of every set-up are gathered in frequency bins `bins_per_octave` to the octave;
//! per bin with a point, the curve's `c` is their mean and `σ` their standard deviation
//! (the scatter between set-ups and within the bin), or [`SINGLE_POINT_SIGMA_FRACTION`] of
//! `c` for a bin of one point, and at least 0.1 % of `c` (points that agree exactly would
//! otherwise weigh infinitely in the misfit). That curve is the input of
//! [`mod@crate::site_id::invert`].
//!
//! # A line of receivers
//!
//! Receivers at distances `x_1 < … < x_n` from the source on one line, every impact recorded at
//! all of them (report §4.4.3: a falling weight, 10 receivers from 2 to 48 m): each pair
//! `(x_i, x_j)`, `i < j`, is a set-up of spacing `x_j − x_i` ([`line_setups`]; every pair, or
//! only neighbours), and the wavelength filter picks for each frequency the pairs that resolve
//! it.
//!
//! # A smooth curve
//!
//! The report draws a fifth-order polynomial through the dispersion points (fig. 4.14):
//! [`polynomial_curve`] fits `c` as a polynomial in `ln f` by ordinary least squares (every
//! point alike: the bins' σ of a few set-ups are too uneven to weigh a smoother with — a bin
//! where many exact pairs agree would pin the curve), the points' own σ kept, a smooth
//! input for the inversion.
//!
//! # References
//!
//! - [Heisey et al. 1982] J. S. Heisey, K. H. Stokoe, A. H. Meyer, "Moduli of pavement
//!   systems from spectral analysis of surface waves", Transportation Research Record 852,
//!   22–31 (1982).

pub mod config;

use super::curve::{DispersionCurve, DispersionPoint};
use super::effective::unwrap_towards;
use super::error::{check, check_band, SiteIdError};
use crate::fourier::{forward_real, Signal, TimeGrid};
use num_complex::Complex64;
use std::f64::consts::PI;

/// `σ` of a bin holding a single point, as a fraction of its `c` (the inversion's own default
/// for a curve without σ).
pub const SINGLE_POINT_SIGMA_FRACTION: f64 = 0.05;

/// Parameters of the processing (module doc).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SaswParams {
    /// Smallest coherence `γ²` kept. ```text [0, 1] ```
    pub min_coherence: f64,
    /// Smallest power of a bin, in both auto-spectra, relative to their largest. ```text [0, 1) ```
    pub min_relative_power: f64,
    /// Wavelength filter: `λ ≥ d / max_spacing_per_wavelength` (default 2: `d < 2λ`).
    pub max_spacing_per_wavelength: f64,
    /// Wavelength filter: `λ ≤ d / min_spacing_per_wavelength` (default 1/3: `d > λ/3`).
    pub min_spacing_per_wavelength: f64,
    /// Lowest frequency kept \[Hz\].
    pub f_min_hz: f64,
    /// Highest frequency kept \[Hz\].
    pub f_max_hz: f64,
    /// Frequency bins per octave of the combined curve.
    pub bins_per_octave: f64,
}

impl Default for SaswParams {
    fn default() -> Self {
        Self {
            min_coherence: 0.9,
            min_relative_power: 1e-6,
            max_spacing_per_wavelength: 2.0,
            min_spacing_per_wavelength: 1.0 / 3.0,
            f_min_hz: 1.0,
            f_max_hz: 200.0,
            bins_per_octave: 12.0,
        }
    }
}

impl SaswParams {
    /// Checks the ranges the field docs give.
    pub fn validate(&self) -> Result<(), SiteIdError> {
        check(
            "min_coherence",
            self.min_coherence,
            (0.0..=1.0).contains(&self.min_coherence),
            "in [0, 1]",
        )?;
        check(
            "min_relative_power",
            self.min_relative_power,
            (0.0..1.0).contains(&self.min_relative_power),
            "in [0, 1)",
        )?;
        check(
            "min_spacing_per_wavelength",
            self.min_spacing_per_wavelength,
            self.min_spacing_per_wavelength > 0.0,
            "> 0",
        )?;
        check(
            "max_spacing_per_wavelength",
            self.max_spacing_per_wavelength,
            self.max_spacing_per_wavelength > self.min_spacing_per_wavelength,
            "> min_spacing_per_wavelength",
        )?;
        check_band(self.f_min_hz, self.f_max_hz)?;
        check(
            "bins_per_octave",
            self.bins_per_octave,
            self.bins_per_octave > 0.0,
            "> 0",
        )
    }
}

/// One receiver pair and its impacts.
#[derive(Debug, Clone, PartialEq)]
pub struct Setup {
    /// `d = x₂ − x₁` \[m\].
    pub spacing_m: f64,
    /// Per impact: the near and the far receiver's records (same length and rate).
    pub impacts: Vec<(Vec<f64>, Vec<f64>)>,
    /// Sample rate \[Hz\].
    pub sample_rate_hz: f64,
}

/// One kept point of a set-up.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SaswPoint {
    /// Index of the set-up.
    pub setup: usize,
    /// Frequency \[Hz\].
    pub frequency_hz: f64,
    /// Phase velocity \[m/s\].
    pub c_phase_m_s: f64,
    /// Unwrapped phase difference \[rad\].
    pub phase_rad: f64,
    /// Coherence `γ²`.
    pub coherence: f64,
}

/// The points of `setup` (index `index`) that pass the masks (module doc).
pub fn setup_points(
    setup: &Setup,
    index: usize,
    params: &SaswParams,
) -> Result<Vec<SaswPoint>, SiteIdError> {
    params.validate()?;
    let at = format!("set-up {index}");
    check(
        &format!("{at}: spacing_m"),
        setup.spacing_m,
        setup.spacing_m > 0.0,
        "> 0",
    )?;
    check(
        &format!("{at}: sample rate"),
        setup.sample_rate_hz,
        setup.sample_rate_hz > 0.0,
        "> 0",
    )?;
    let Some(n) = setup.impacts.first().map(|(a, _)| a.len()) else {
        return Err(SiteIdError::TooFew {
            what: format!("{at}: impacts"),
            count: 0,
            min: 1,
        });
    };
    if n < 8
        || setup
            .impacts
            .iter()
            .any(|(a, b)| a.len() != n || b.len() != n)
    {
        return Err(SiteIdError::Records {
            context: at,
            message: format!(
                "every record of a set-up must have the same length of at least 8 samples (the first has {n})"
            ),
        });
    }
    let n = n - n % 2;
    let grid =
        TimeGrid::new(n, 1.0 / setup.sample_rate_hz, 0.0).map_err(|e| SiteIdError::Records {
            context: at.clone(),
            message: e.to_string(),
        })?;
    let spectrum = |x: &[f64]| {
        let signal = Signal {
            grid,
            values: x[..n].to_vec(),
        };
        forward_real(&signal)
            .map(|s| s.values)
            .map_err(|e| SiteIdError::Records {
                context: at.clone(),
                message: e.to_string(),
            })
    };
    let n_f = n / 2 + 1;
    let mut g12 = vec![Complex64::new(0.0, 0.0); n_f];
    let mut g11 = vec![0.0; n_f];
    let mut g22 = vec![0.0; n_f];
    for (near, far) in &setup.impacts {
        let (u1, u2) = (spectrum(near)?, spectrum(far)?);
        for m in 0..n_f {
            g12[m] += u1[m].conj() * u2[m];
            g11[m] += u1[m].norm_sqr();
            g22[m] += u2[m].norm_sqr();
        }
    }
    let df = setup.sample_rate_hz / n as f64;
    let floor = |g: &[f64]| params.min_relative_power * g.iter().copied().fold(0.0, f64::max);
    let (floor_1, floor_2) = (floor(&g11), floor(&g22));
    let d = setup.spacing_m;
    let mut points = Vec::new();
    let mut unwrapped = 0.0; // Δφ(0) = 0
    for m in 1..n_f {
        unwrapped = unwrap_towards(-g12[m].arg(), unwrapped);
        let f = m as f64 * df;
        let denominator = g11[m] * g22[m];
        let coherence = if denominator > 0.0 {
            g12[m].norm_sqr() / denominator
        } else {
            0.0
        };
        if f < params.f_min_hz || f > params.f_max_hz || unwrapped <= 0.0 {
            continue;
        }
        let c = 2.0 * PI * f * d / unwrapped;
        let wavelength = c / f;
        if coherence >= params.min_coherence
            && g11[m] > floor_1
            && g22[m] > floor_2
            && wavelength >= d / params.max_spacing_per_wavelength
            && wavelength <= d / params.min_spacing_per_wavelength
        {
            points.push(SaswPoint {
                setup: index,
                frequency_hz: f,
                c_phase_m_s: c,
                phase_rad: unwrapped,
                coherence,
            });
        }
    }
    Ok(points)
}

/// Which receiver pairs of a line are set-ups.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LinePairs {
    /// Every pair `i < j`.
    All,
    /// Neighbours `(i, i + 1)` only.
    Adjacent,
}

/// The set-ups of a line of receivers (module doc): `records[impact][receiver]` at
/// `distances_m` (increasing, > 0), one sample rate.
pub fn line_setups(
    distances_m: &[f64],
    records: &[Vec<Vec<f64>>],
    sample_rate_hz: f64,
    pairs: LinePairs,
) -> Result<Vec<Setup>, SiteIdError> {
    if distances_m.len() < 2 {
        return Err(SiteIdError::TooFew {
            what: "receivers of the line".into(),
            count: distances_m.len(),
            min: 2,
        });
    }
    for (i, x) in distances_m.iter().enumerate() {
        let previous = if i == 0 { 0.0 } else { distances_m[i - 1] };
        check(
            &format!("distances_m[{i}]"),
            *x,
            *x > previous,
            "> 0 and greater than the previous receiver's",
        )?;
    }
    if records.is_empty() || records.iter().any(|r| r.len() != distances_m.len()) {
        return Err(SiteIdError::Records {
            context: "line".into(),
            message: format!(
                "every impact needs a record at each of the {} receivers",
                distances_m.len()
            ),
        });
    }
    let n = distances_m.len();
    let mut out = Vec::new();
    for i in 0..n {
        for j in i + 1..n {
            if pairs == LinePairs::Adjacent && j != i + 1 {
                continue;
            }
            out.push(Setup {
                spacing_m: distances_m[j] - distances_m[i],
                impacts: records
                    .iter()
                    .map(|r| (r[i].clone(), r[j].clone()))
                    .collect(),
                sample_rate_hz,
            });
        }
    }
    Ok(out)
}

/// `curve` smoothed by a polynomial of `degree` in `ln f` (module doc), at the curve's own
/// frequencies; errors when the curve has no more points than coefficients.
pub fn polynomial_curve(
    curve: &DispersionCurve,
    degree: usize,
) -> Result<DispersionCurve, SiteIdError> {
    let points = curve.points();
    if points.len() <= degree + 1 {
        return Err(SiteIdError::TooFew {
            what: format!("dispersion points for a polynomial of degree {degree}"),
            count: points.len(),
            min: degree + 2,
        });
    }
    // ln f centred and scaled to [−1, 1] keeps the normal equations' columns comparable.
    let ln_f: Vec<f64> = points.iter().map(|p| p.frequency_hz.ln()).collect();
    let (lo, hi) = ln_f
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
            (a.min(v), b.max(v))
        });
    let (mid, half) = (0.5 * (lo + hi), (0.5 * (hi - lo)).max(f64::MIN_POSITIVE));
    let t: Vec<f64> = ln_f.iter().map(|v| (v - mid) / half).collect();
    let a = nalgebra::DMatrix::from_fn(points.len(), degree + 1, |i, k| t[i].powi(k as i32));
    let b = nalgebra::DVector::from_fn(points.len(), |i, _| points[i].c_phase_m_s);
    let coefficients = a
        .svd(true, true)
        .solve(&b, 1e-12)
        .map_err(|e| SiteIdError::Records {
            context: "polynomial curve".into(),
            message: e.to_string(),
        })?;
    let smooth = points
        .iter()
        .zip(&t)
        .map(|(p, &ti)| DispersionPoint {
            c_phase_m_s: (0..=degree)
                .map(|k| coefficients[k] * ti.powi(k as i32))
                .sum(),
            ..*p
        })
        .collect();
    DispersionCurve::new(smooth)
}

/// The experimental curve of `points` (module doc: bins, mean, scatter); errors when no point
/// is left.
pub fn combined_curve(
    points: &[SaswPoint],
    params: &SaswParams,
) -> Result<DispersionCurve, SiteIdError> {
    params.validate()?;
    let bin = |f: f64| ((f / params.f_min_hz).log2() * params.bins_per_octave).floor() as i64;
    let mut bins: std::collections::BTreeMap<i64, Vec<&SaswPoint>> = Default::default();
    for p in points {
        bins.entry(bin(p.frequency_hz)).or_default().push(p);
    }
    let curve: Vec<DispersionPoint> = bins
        .values()
        .map(|members| {
            let n = members.len() as f64;
            let f = members.iter().map(|p| p.frequency_hz).sum::<f64>() / n;
            let c = members.iter().map(|p| p.c_phase_m_s).sum::<f64>() / n;
            let sigma = if members.len() > 1 {
                (members
                    .iter()
                    .map(|p| (p.c_phase_m_s - c).powi(2))
                    .sum::<f64>()
                    / (n - 1.0))
                    .sqrt()
            } else {
                SINGLE_POINT_SIGMA_FRACTION * c
            };
            DispersionPoint {
                frequency_hz: f,
                c_phase_m_s: c,
                sigma_m_s: Some(sigma.max(1e-3 * c)),
                mode: 0,
            }
        })
        .collect();
    if curve.is_empty() {
        return Err(SiteIdError::TooFew {
            what: "dispersion points that pass the coherence and wavelength filters".into(),
            count: 0,
            min: 1,
        });
    }
    DispersionCurve::new(curve)
}

#[cfg(test)]
mod tests;
