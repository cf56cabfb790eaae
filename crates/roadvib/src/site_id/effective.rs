//! The effective (apparent) phase velocity a two-receiver test measures on a layered soil:
//! the phase difference of the vertical surface motion between two receivers when all the
//! Rayleigh modes arrive together (report §4.4.3; the "apparent" curve of SASW on irregular
//! profiles, where no single mode dominates).
//!
//! # Modal sum
//!
//! The vertical surface displacement of a vertical point load (convention of
//! [`crate::soil::kernel`]) is `u_z(r) = (1/2π) ∫₀^∞ G_z(k) J₀(kr) k dk`. With
//! `J₀ = (H₀⁽¹⁾ + H₀⁽²⁾)/2`, the contour closed in the lower half-plane (`exp(+iωt)`: the
//! damped poles lie just below the real axis, `H₀⁽²⁾(kr) ~ e^{−ikr}` decays there) and the
//! branch-cut (body-wave) integrals left out, the surface-wave part is
//!
//! ```text
//! u_z(r) ≈ −(i/2) Σ_m k_m R_m H₀⁽²⁾(k_m r) e^{−α_m r},     R_m = Res_{k = k_m} G_z(k)
//! ```
//!
//! with `k_m = ω/c_m` the modes of the elastic profile ([`RayleighModes`]) and `R_m =
//! 1/(d(1/G_z)/dk)` at `k_m` by central differences of relative step
//! [`RESIDUE_STEP`]. `H₀⁽²⁾` is kept whole (no far-field form), so the cylindrical spreading's
//! phase is in the sum. Material damping enters to first order: a uniform hysteretic ratio
//! `β` (`μ(1 + 2iβ)` and `(λ + 2μ)(1 + 2iβ)` in every material) scales every complex
//! velocity by `1 + iβ`, so `k_m(ω) → k_m(ω/(1 + iβ)) ≈ k_m − iβω/c_g,m`: the phase velocity is
//! unchanged to first order and each mode decays as `α_m = β ω / c_g,m` with its group velocity.
//! `β` is the mean of `β_s` over the materials (exact to first order when the profile's damping
//! is uniform with `β_s = β_p`; an approximation otherwise).
//!
//! # The measured phase
//!
//! For receivers at `r_1 < r_2`, `Δφ(f) = arg u_z(r_1) − arg u_z(r_2)`, unwrapped along the
//! frequency from `f_0` where `Δφ < π/2` for any mode, in steps in which no mode's phase
//! advances by more than `π/2` — as SASW processing unwraps a measured cross-spectrum. The effective phase velocity is `c = 2π f (r_2 − r_1)/Δφ`.
//!
//! # References
//!
//! - [Lai & Rix 1998] C. G. Lai, G. J. Rix, *Simultaneous inversion of Rayleigh phase
//!   velocity and attenuation for near-surface site characterization*, Report GIT-CEE/
//!   GEO-98-2, Georgia Institute of Technology (1998): the effective phase velocity of the
//!   modal superposition.

use super::error::{check, SiteIdError};
use crate::soil::kernel::AxisymmetricKernel;
use crate::soil::{Base, LayeredKernel, RayleighModes, SoilProfile};
use num_complex::Complex64;
use std::f64::consts::PI;

/// Relative step of the central difference that gives a mode's residue (the pole is simple;
/// the difference's error is `O(step²)` of the residue's curvature, rounding `O(ε/step)`).
pub const RESIDUE_STEP: f64 = 1e-6;

/// The default wavelength filter of a two-receiver set-up, `λ ∈ [d/2, 3d]` for a receiver
/// spacing `d` ([Heisey et al. 1982]: `λ/3 < d < 2λ`).
pub const DEFAULT_LAMBDA_PER_SPACING: (f64, f64) = (0.5, 3.0);

/// Two receivers on a line through the source, at `r_1 < r_2`, and the wavelengths they are
/// used for.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TwoReceiverSetup {
    /// Distance of the near receiver from the source \[m\].
    pub r1_m: f64,
    /// Distance of the far receiver \[m\].
    pub r2_m: f64,
    /// Wavelengths admitted, as multiples of the spacing `r_2 − r_1`: `(low, high)`.
    pub lambda_per_spacing: (f64, f64),
}

impl TwoReceiverSetup {
    /// A set-up with the default filter [`DEFAULT_LAMBDA_PER_SPACING`]; errors unless
    /// `0 < r1_m < r2_m`.
    pub fn new(r1_m: f64, r2_m: f64) -> Result<Self, SiteIdError> {
        check("r1_m", r1_m, r1_m > 0.0, "finite and > 0")?;
        check("r2_m", r2_m, r2_m > r1_m, "finite and > r1_m")?;
        Ok(Self {
            r1_m,
            r2_m,
            lambda_per_spacing: DEFAULT_LAMBDA_PER_SPACING,
        })
    }

    /// Receiver spacing `d = r_2 − r_1` \[m\].
    pub fn spacing_m(&self) -> f64 {
        self.r2_m - self.r1_m
    }

    /// Whether the filter admits the wavelength `lambda_m`.
    pub fn admits(&self, lambda_m: f64) -> bool {
        let d = self.spacing_m();
        lambda_m >= self.lambda_per_spacing.0 * d && lambda_m <= self.lambda_per_spacing.1 * d
    }
}

/// The surface-wave modes of a profile at one frequency, ready for the modal sum.
#[derive(Debug, Clone, PartialEq)]
pub struct ModalTerms {
    /// Frequency \[Hz\].
    pub frequency_hz: f64,
    /// `k_m` per mode [rad/m].
    pub wavenumber_rad_m: Vec<f64>,
    /// `k_m R_m`, the weight of `H₀⁽²⁾(k_m r)` up to `−i/2` [m/N].
    pub weight: Vec<f64>,
    /// `α_m` [1/m].
    pub attenuation_1_m: Vec<f64>,
}

impl ModalTerms {
    /// `u_z(r)` of the modal sum (module doc) [m/N].
    pub fn uz(&self, r_m: f64) -> Complex64 {
        let mut sum = Complex64::ZERO;
        for ((&k, &w), &a) in self
            .wavenumber_rad_m
            .iter()
            .zip(&self.weight)
            .zip(&self.attenuation_1_m)
        {
            let x = k * r_m;
            let hankel2 = Complex64::new(libm::j0(x), -libm::y0(x));
            sum += hankel2 * (w * (-a * r_m).exp());
        }
        sum * Complex64::new(0.0, -0.5)
    }
}

/// The modal terms of `profile` at `frequency_hz`, with the modes of `modes` (built from the
/// same profile) started from `guesses` (the previous frequency's phase velocities, if any).
pub fn modal_terms(
    profile: &SoilProfile,
    kernel: &LayeredKernel,
    modes: &RayleighModes,
    frequency_hz: f64,
    guesses: &[f64],
) -> ModalTerms {
    let omega = 2.0 * PI * frequency_hz;
    let w = Complex64::from(omega);
    let beta = mean_shear_damping(profile);
    let n = modes.mode_count(frequency_hz);
    let mut terms = ModalTerms {
        frequency_hz,
        wavenumber_rad_m: Vec::with_capacity(n),
        weight: Vec::with_capacity(n),
        attenuation_1_m: Vec::with_capacity(n),
    };
    for m in 0..n {
        let Some(c) = modes.phase_velocity(frequency_hz, m, guesses.get(m).copied()) else {
            continue;
        };
        let k = omega / c;
        let dk = RESIDUE_STEP * k;
        let inverse = |k: f64| 1.0 / kernel.vertical_force(k, w).uz.re;
        let residue = 2.0 * dk / (inverse(k + dk) - inverse(k - dk));
        terms.wavenumber_rad_m.push(k);
        terms.weight.push(k * residue);
        terms
            .attenuation_1_m
            .push(beta * omega / modes.group_velocity(frequency_hz, c));
    }
    terms
}

/// The mean of `β_s` over the layers and the half-space (module doc).
fn mean_shear_damping(profile: &SoilProfile) -> f64 {
    let mut values: Vec<f64> = profile.layers().iter().map(|l| l.beta_s).collect();
    if let Base::Halfspace(h) = profile.base() {
        values.push(h.beta_s);
    }
    values.iter().sum::<f64>() / values.len() as f64
}

/// Effective phase velocities (module doc) of `profile` for the points `(f, c_observed)`:
/// per point, the mean over the `setups` whose filter admits the observed wavelength (the
/// nearest set-up in `log(λ/d)` if none does). `None` where the unwrapped phase is not
/// positive. `modes` must be built from `profile`.
pub fn effective_velocities(
    profile: &SoilProfile,
    modes: &RayleighModes,
    points: &[(f64, f64)],
    setups: &[TwoReceiverSetup],
) -> Result<Vec<Option<f64>>, SiteIdError> {
    if setups.is_empty() || points.is_empty() {
        return Ok(vec![None; points.len()]);
    }
    let mut frequencies: Vec<f64> = points.iter().map(|p| p.0).collect();
    frequencies.sort_by(f64::total_cmp);
    frequencies.dedup();
    let phases = unwrapped_phases(profile, modes, &frequencies, setups)?;
    Ok(points
        .iter()
        .map(|&(f, c_obs)| {
            let lambda = c_obs / f;
            let index = frequencies.partition_point(|&x| x < f);
            let mut chosen: Vec<usize> = (0..setups.len())
                .filter(|&s| setups[s].admits(lambda))
                .collect();
            if chosen.is_empty() {
                let distance = |s: &TwoReceiverSetup| (lambda / s.spacing_m()).ln().abs();
                let nearest = (0..setups.len())
                    .min_by(|&a, &b| distance(&setups[a]).total_cmp(&distance(&setups[b])))
                    .expect("setups is not empty");
                chosen.push(nearest);
            }
            let velocities: Vec<f64> = chosen
                .iter()
                .filter_map(|&s| {
                    let dphi = phases[s][index];
                    (dphi > 0.0).then(|| 2.0 * PI * f * setups[s].spacing_m() / dphi)
                })
                .collect();
            (!velocities.is_empty())
                .then(|| velocities.iter().sum::<f64>() / velocities.len() as f64)
        })
        .collect())
}

/// `Δφ` per set-up at each of `frequencies` (sorted), unwrapped along a grid from `f_0`
/// (module doc).
pub fn unwrapped_phases(
    profile: &SoilProfile,
    modes: &RayleighModes,
    frequencies: &[f64],
    setups: &[TwoReceiverSetup],
) -> Result<Vec<Vec<f64>>, SiteIdError> {
    // Without damping: the kernel whose residues are the elastic modes'.
    let kernel = LayeredKernel::new(&profile.with_uniform_damping(0.0)?, 0.0, 0.0)?;
    let slowest = profile.min_surface_wave_velocity_m_s();
    let spacing = setups
        .iter()
        .map(TwoReceiverSetup::spacing_m)
        .fold(0.0, f64::max);
    let reach = setups.iter().map(|s| s.r2_m).fold(0.0, f64::max);
    // A mode's phase at r_2 advances by k r_2 ≤ 2π f r_2 / c_slowest: steps of π/2 at most.
    let step_hz = slowest / (4.0 * reach);
    let f0 = (slowest / (4.0 * spacing)).min(frequencies[0]);
    let mut grid = vec![f0];
    for &f in frequencies {
        let last = *grid.last().expect("grid starts with f0");
        let steps = ((f - last) / step_hz).ceil().max(0.0) as usize;
        for j in 1..steps {
            grid.push(last + (f - last) * j as f64 / steps as f64);
        }
        grid.push(f);
    }
    grid.dedup();
    let mut out = vec![Vec::with_capacity(frequencies.len()); setups.len()];
    let mut unwrapped = vec![0.0; setups.len()];
    let mut guesses: Vec<f64> = Vec::new();
    let mut next = 0;
    for (g, &f) in grid.iter().enumerate() {
        let terms = modal_terms(profile, &kernel, modes, f, &guesses);
        guesses = terms
            .wavenumber_rad_m
            .iter()
            .map(|k| 2.0 * PI * f / k)
            .collect();
        for (s, setup) in setups.iter().enumerate() {
            let raw = (terms.uz(setup.r1_m) * terms.uz(setup.r2_m).conj()).arg();
            unwrapped[s] = if g == 0 {
                raw
            } else {
                unwrap_towards(raw, unwrapped[s])
            };
        }
        while next < frequencies.len() && frequencies[next] <= f {
            for s in 0..setups.len() {
                out[s].push(unwrapped[s]);
            }
            next += 1;
        }
    }
    Ok(out)
}

/// The value `raw + 2πn` nearest to `previous`.
pub(crate) fn unwrap_towards(raw: f64, previous: f64) -> f64 {
    raw + 2.0 * PI * ((previous - raw) / (2.0 * PI)).round()
}

#[cfg(test)]
pub(crate) mod tests;
