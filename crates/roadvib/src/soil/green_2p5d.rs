//! The 2.5D Green's functions `ũ_zi(x, k_y, z, ω)` of a vertical point force: the third row of
//! the Green's tensor needed by the road–soil transfer functions, eqs. (2.32)–(2.33).
//!
//! # Transform
//!
//! With the Cartesian direction factors of [`crate::soil::kernel`] ([`cartesian_direction_factors`])
//!
//! ```text
//! ũ_zz(k_x, k_y) = G_z(k)          ũ_xz = i (k_x/k) G_r(k)          ũ_yz = i (k_y/k) G_r(k)
//! ũ_zi(x, k_y)   = (1/2π) ∫ ũ_zi(k_x, k_y) exp(−i k_x x) dk_x          k = sqrt(k_x² + k_y²)
//! ```
//!
//! evaluated by one FFT over the uniform grid `k_x = j dk_x`, `|j| < N/2`, for all
//! `x_m = m dx`, `dx = 2π/(N dk_x)`, at once. The discrete sum is periodic in `x` with the period
//! `L = 2π/dk_x`: the wrap-around distance is `π/dk_x`. An image at distance `L − |x|` is damped
//! by `exp(−δ k (L − 2|x|))` relative to the field at `x` (`δ k` the smallest attenuation of a
//! wave, [`crate::soil::grid::PoleBand`]), which sets
//!
//! ```text
//! dk_x = min( 2π / (2 x_max + ln(1/alias_tolerance) / (δ k_lo)),   (images, poles)
//!             wrap_safety_fraction · π / x_max )                   (x_max well inside π/dk_x)
//! ```
//!
//! The uniform (trapezoidal) rule converges geometrically for a pole at distance `δk` from the
//! real axis, with the same error `exp(−δ k L)`: the image criterion is the pole criterion.
//!
//! # Static asymptote
//!
//! At the surface, `ũ_zz ~ A_z/k` does not decay. The kernel's tail `k G = A + C/k²`
//! ([`crate::soil::grid::Asymptote`]) is matched to second order by functions with closed-form
//! transforms ([Gradshteyn & Ryzhik 2007] 3.754.2, 3.771.2, 3.723.2–3 and their derivatives in
//! `q²`), with `q = sqrt(k_y² + a²)`, `a = k_hi`, which are subtracted before the FFT:
//!
//! ```text
//! A_z (k_x² + q²)^{-1/2}        → (A_z/π) K₀(q|x|)
//! D_z (k_x² + q²)^{-3/2}        → (D_z/πq) |x| K₁(q|x|)          D_z = C_z + A_z a²/2
//! i A_r k_x / (k_x² + q²)       → (A_r/2) sign(x) exp(−q|x|)
//! i D_r k_x / (k_x² + q²)²      → (D_r/4q) x exp(−q|x|)           D_r = C_r + A_r a²
//! i A_r k_y / (k_x² + q²)       → (i A_r k_y/2q) exp(−q|x|)
//! i D_r k_y / (k_x² + q²)²      → (i D_r k_y/4q³) (1 + q|x|) exp(−q|x|)
//! ```
//!
//! The remainder then decays as `k⁻⁵`, so that truncating it at `k_x,max` costs
//! `O((k_hi/k_x,max)⁴)`; a first-order subtraction alone left errors of 1e-3 at 10 Hz.
//!
//! `K₀` is logarithmic at `x = 0`: the surface Green's function is singular at the source line.
//! The value returned at `x = 0` holds the mean of `(A_z/π) K₀(q|x|)` over the cell
//! `|x| < dx/2` (what a collocation over that cell needs), plus the regular part.
//! Buried receivers (`|Δz| > 0`) need no subtraction: their kernel decays as `exp(−k|Δz|)`,
//! and the grid extends to `k_x |Δz| ≥ EVANESCENT_NEPERS` (else a warning).
//!
//! # Cost
//!
//! `ky.len() × N/2` kernel evaluations (the spectra are even/odd in `k_x`) and three FFTs of
//! size `N` per `k_y`, in parallel over `k_y`. `N = 2 k_x,max/dk_x` grows with light damping
//! and a stiff half-space (small `δ k_lo`: fine `dk_x`) and with thin layers (late asymptotic
//! regime: large `k_x,max`). Measured on 2 cores, 512 `k_y`: 0.2–0.4 s per frequency for the
//! report's homogeneous soil (N ≈ 5000), 24–37 s for table 4.7 (N ≈ 40 000–80 000, 2.3 µs per
//! stiffness-kernel evaluation).
//!
//! # References
//!
//! - [Gradshteyn & Ryzhik 2007] I. S. Gradshteyn, I. M. Ryzhik, Table of Integrals, Series,
//!   and Products, 7th ed., Academic Press.
//! - [Abramowitz & Stegun 1964] M. Abramowitz, I. A. Stegun, Handbook of Mathematical
//!   Functions, NBS Applied Mathematics Series 55, §9.8.

use super::green::{validate_omegas, GreenError, GreenWarning};
use super::grid::{gauss_legendre, Asymptote, PoleBand, EVANESCENT_NEPERS};
use super::kernel::AxisymmetricKernel;
use num_complex::Complex64;
use rayon::prelude::*;
use rustfft::FftPlanner;
use std::f64::consts::PI;

/// `k G` is in its asymptotic regime `A + C/k²` once a doubling of `k` changes it by less than
/// 1 %: the second-order subtraction leaves `O(1e-2)²` of the tail there (the relative change
/// is `(3/4) C/(A k²)`, the neglected term `O((C/(A k²))²)`).
const ASYMPTOTIC_REGIME_TOLERANCE: f64 = 1e-2;

/// Numerical parameters of the 2.5D transform, see the module doc.
///
/// Defaults chosen by `soil::green_2p5d::tests::integral_over_ky_reproduces_axisymmetric`:
/// with them the k_y integral of the 2.5D result matches the Hankel transforms to < 1.3e-4
/// (x = 8 … 48 m, f = 2 … 40 Hz, report soil); `k_max_factor = 4` left 1e-3 at 40 Hz.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Green2p5dParams {
    /// `k_x,max ≥ k_max_factor · k_hi` (and `≥ π/dx`). ```text > 1 ```
    pub k_max_factor: f64,
    /// Relative size of the periodic images left at `x_max`. ```text (0, 1) ```
    pub alias_tolerance: f64,
    /// Largest `x_max / (π/dk_x)`. ```text (0, 1] ```
    pub wrap_safety_fraction: f64,
    /// Tolerance of the asymptote `A` ([`crate::soil::grid::Asymptote`]). ```text (0, 1) ```
    pub asymptote_tolerance: f64,
    /// Most doublings of `k` while looking for the asymptote. ```text ≥ 0 ```
    pub max_k_max_doublings: u32,
    /// Largest FFT size; beyond, `k_x,max` is reduced and a warning issued. ```text ≥ 16 ```
    pub max_fft_size: usize,
}

impl Default for Green2p5dParams {
    fn default() -> Self {
        Self {
            k_max_factor: 8.0,
            alias_tolerance: 1e-4,
            wrap_safety_fraction: 0.5,
            asymptote_tolerance: 1e-4,
            max_k_max_doublings: 20,
            max_fft_size: 1 << 20,
        }
    }
}

impl Green2p5dParams {
    /// Image tolerance squared, `k_x,max` doubled: the refinement of the convergence tests.
    pub fn refined(&self) -> Self {
        Self {
            k_max_factor: 2.0 * self.k_max_factor,
            alias_tolerance: self.alias_tolerance * self.alias_tolerance,
            wrap_safety_fraction: 0.5 * self.wrap_safety_fraction,
            asymptote_tolerance: 0.5 * self.asymptote_tolerance,
            max_k_max_doublings: self.max_k_max_doublings + 1,
            max_fft_size: 4 * self.max_fft_size,
        }
    }

    /// Checks the ranges the field docs give.
    pub fn validate(&self) -> Result<(), GreenError> {
        let bad = |name, value, range| Err(GreenError::BadSpatialGrid { name, value, range });
        if !(self.k_max_factor.is_finite() && self.k_max_factor > 1.0) {
            return bad("k_max_factor", self.k_max_factor, "> 1");
        }
        if !(self.alias_tolerance > 0.0 && self.alias_tolerance < 1.0) {
            return bad("alias_tolerance", self.alias_tolerance, "in (0, 1)");
        }
        if !(self.wrap_safety_fraction > 0.0 && self.wrap_safety_fraction <= 1.0) {
            return bad(
                "wrap_safety_fraction",
                self.wrap_safety_fraction,
                "in (0, 1]",
            );
        }
        if !(self.asymptote_tolerance > 0.0 && self.asymptote_tolerance < 1.0) {
            return bad("asymptote_tolerance", self.asymptote_tolerance, "in (0, 1)");
        }
        if self.max_fft_size < 16 {
            return bad("max_fft_size", self.max_fft_size as f64, ">= 16");
        }
        Ok(())
    }
}

/// The Cartesian direction factors `(i k_x/k, i k_y/k)` that turn `G_r` into `ũ_x`, `ũ_y`
/// ([`crate::soil::kernel`]); `(0, 0)` at `k = 0`, where `G_r` vanishes.
pub fn cartesian_direction_factors(kx: f64, ky: f64) -> (Complex64, Complex64) {
    let k = kx.hypot(ky);
    if k == 0.0 {
        return (Complex64::new(0.0, 0.0), Complex64::new(0.0, 0.0));
    }
    (Complex64::new(0.0, kx / k), Complex64::new(0.0, ky / k))
}

/// The FFT grid of one 2.5D transform.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FftGridSummary {
    /// Wavenumber step `dk_x` [rad/m].
    pub dkx: f64,
    /// FFT size `N`.
    pub n_fft: usize,
    /// Largest wavenumber `N dk_x / 2` [rad/m].
    pub kx_max: f64,
    /// Spacing of the output abscissae `dx = 2π/(N dk_x)` \[m\].
    pub dx_m: f64,
    /// Wrap-around distance `π/dk_x` \[m\].
    pub wrap_distance_m: f64,
    /// The pole band of the frequency.
    pub band: PoleBand,
    /// The static asymptote subtracted (zero for evanescent buried receivers).
    pub asymptote: Asymptote,
}

/// 2.5D Green's functions of a vertical unit force at one frequency.
#[derive(Debug, Clone, PartialEq)]
pub struct Green2p5d {
    /// Abscissae `x` \[m\], increasing, symmetric about 0, spacing `dx`.
    pub x_m: Vec<f64>,
    /// Wavenumbers `k_y` [rad/m].
    pub ky: Vec<f64>,
    /// Circular frequency ω [rad/s].
    pub omega: Complex64,
    /// `ũ_zz[k_y][x]` [m/N · m]: vertical displacement (up) per unit upward force. At the
    /// surface the sample at `x = 0` is not a point value (the function is log-singular
    /// there): it holds the mean of the singular `K₀` part over the FFT cell
    /// `|x| < grid.dx_m / 2` (not the caller's `dx_m`) plus the regular part at `x = 0`; the
    /// mixed value differs from the true cell mean by `O(dx²)` (0.2 % at `dx` = 0.4 m, 10 Hz,
    /// §3.5.1 soil).
    pub uzz: Vec<Vec<Complex64>>,
    /// `ũ_xz[k_y][x]` [m/N · m]: displacement along `x`.
    pub uxz: Vec<Vec<Complex64>>,
    /// `ũ_yz[k_y][x]` [m/N · m]: displacement along `y`.
    pub uyz: Vec<Vec<Complex64>>,
    /// The FFT grid used.
    pub grid: FftGridSummary,
    /// Warnings.
    pub warnings: Vec<GreenWarning>,
}

/// Smallest `N ≥ n` of the form `2^a 3^b`, sizes for which the FFT is fast.
fn fast_fft_size(n: usize) -> usize {
    let mut best = n.next_power_of_two();
    let mut p3 = 1;
    while p3 < best {
        let mut m = p3;
        while m < n {
            m *= 2;
        }
        best = best.min(m);
        p3 *= 3;
    }
    best
}

/// 2.5D Green's functions for all `ky` at one frequency `omega` (`Re ω ≥ 0`, `Im ω ≤ 0`),
/// for `|x| ≤ x_max_m` with a spacing of at most `dx_m`, see the module doc.
///
/// `dk_x` is chosen so that `x_max_m ≤ wrap_safety_fraction · π/dk_x` always holds (the
/// wrap-around distance `π/dk_x` is reported in the grid summary); a capped FFT size reduces
/// `k_x,max` instead, with a warning.
/// Convention: [`crate::fourier`] (`x → k_x` as `y → k_y`), [`crate::soil::kernel`].
pub fn green_2p5d(
    kernel: &impl AxisymmetricKernel,
    ky: &[f64],
    omega: Complex64,
    x_max_m: f64,
    dx_m: f64,
    params: &Green2p5dParams,
) -> Result<Green2p5d, GreenError> {
    params.validate()?;
    validate_omegas(kernel, &[omega])?;
    if ky.is_empty() {
        return Err(GreenError::Empty {
            what: "wavenumbers k_y",
        });
    }
    if let Some(&bad) = ky.iter().find(|k| !k.is_finite()) {
        return Err(GreenError::BadSpatialGrid {
            name: "ky",
            value: bad,
            range: "finite",
        });
    }
    if !(x_max_m.is_finite() && x_max_m > 0.0) {
        return Err(GreenError::BadSpatialGrid {
            name: "x_max_m",
            value: x_max_m,
            range: "> 0",
        });
    }
    if !(dx_m.is_finite() && dx_m > 0.0 && dx_m <= x_max_m) {
        return Err(GreenError::BadSpatialGrid {
            name: "dx_m",
            value: dx_m,
            range: "in (0, x_max_m]",
        });
    }
    let frequency_hz = omega.re / (2.0 * PI);
    let mut warnings = Vec::new();
    let band = PoleBand::new(kernel, omega);
    let attenuation = band.relative_width * band.k_lo; // smallest Im k of a wave [1/m]
    let image_length = 2.0 * x_max_m + (1.0 / params.alias_tolerance).ln() / attenuation;
    let dkx = (2.0 * PI / image_length).min(params.wrap_safety_fraction * PI / x_max_m);

    let dz = kernel.source_receiver_separation_m().abs();
    let asymptote = if dz > 0.0 {
        Asymptote::evanescent(0.0)
    } else {
        Asymptote::find(
            kernel,
            omega,
            params.k_max_factor * band.k_hi,
            params.asymptote_tolerance,
            params.max_k_max_doublings,
        )
    };
    if !asymptote.converged {
        warnings.push(GreenWarning::AsymptoteNotReached {
            frequency_hz,
            k_max: asymptote.k_max,
        });
    }
    let mut kx_wanted = (params.k_max_factor * band.k_hi).max(PI / dx_m);
    if dz > 0.0 {
        kx_wanted = kx_wanted.max(EVANESCENT_NEPERS / dz);
    } else {
        // The grid must reach the regime `k G ≈ A + C/k²` where the second-order subtraction
        // holds; in a layered soil that is where the layering has faded from the kernel.
        let regime = Asymptote::find(
            kernel,
            omega,
            params.k_max_factor * band.k_hi,
            ASYMPTOTIC_REGIME_TOLERANCE,
            params.max_k_max_doublings,
        );
        kx_wanted = kx_wanted.max(regime.k_max);
    }
    let n_wanted = fast_fft_size(2 * (kx_wanted / dkx).ceil() as usize);
    let n = n_wanted.min(params.max_fft_size);
    if n < n_wanted {
        warnings.push(GreenWarning::FftSizeCapped {
            frequency_hz,
            n_wanted,
            n_used: n,
        });
    }
    let kx_max = n as f64 * dkx / 2.0;
    let dx = 2.0 * PI / (n as f64 * dkx);
    let wrap_distance_m = PI / dkx;
    if dz > 0.0 && kx_max * dz < EVANESCENT_NEPERS {
        warnings.push(GreenWarning::TailNotEvanescent {
            frequency_hz,
            decay_nepers: kx_max * dz,
        });
    }
    let m_max = ((x_max_m / dx).ceil() as usize).min(n / 2 - 1);
    let x_m: Vec<f64> = (0..2 * m_max + 1)
        .map(|i| (i as f64 - m_max as f64) * dx)
        .collect();

    let fft = FftPlanner::new().plan_fft_forward(n);
    let a = band.k_hi;
    let (a_z, a_r) = (asymptote.a_z, asymptote.a_r);
    // Second-order terms of the subtraction, matched to k G = A + C/k² (module doc).
    let d_z = asymptote.c_z + 0.5 * a * a * a_z;
    let d_r = asymptote.c_r + a * a * a_r;
    let scale = dkx / (2.0 * PI);
    let cell_k0 = CellMeanK0::new();
    let rows: Vec<[Vec<Complex64>; 3]> = ky
        .par_iter()
        .map(|&ky| {
            let zero = Complex64::new(0.0, 0.0);
            let q2 = ky * ky + a * a;
            let q = q2.sqrt();
            let mut bz = vec![zero; n];
            let mut bx = vec![zero; n];
            let mut by = vec![zero; n];
            // The Nyquist bin j = N/2 stays zero: it has no mirror, and the spectra must stay
            // exactly even (ũ_zz, ũ_yz) or odd (ũ_xz) in k_x.
            // ũ_zz, ũ_yz are even and ũ_xz is odd in k_x: the kernel is evaluated for k_x ≥ 0
            // only and mirrored (half the kernel evaluations).
            for j in 0..n / 2 {
                let kx = j as f64 * dkx;
                let g = kernel.vertical_force(kx.hypot(ky), omega);
                let (cx, cy) = cartesian_direction_factors(kx, ky);
                let den = kx * kx + q2;
                let den2 = den * den;
                let vz = g.uz - a_z / den.sqrt() - d_z / (den * den.sqrt());
                let vx = cx * g.ur
                    - Complex64::new(0.0, kx / den) * a_r
                    - Complex64::new(0.0, kx / den2) * d_r;
                let vy = cy * g.ur
                    - Complex64::new(0.0, ky / den) * a_r
                    - Complex64::new(0.0, ky / den2) * d_r;
                (bz[j], bx[j], by[j]) = (vz, vx, vy);
                if j > 0 {
                    (bz[n - j], bx[n - j], by[n - j]) = (vz, -vx, vy);
                }
            }
            let mut scratch = vec![zero; fft.get_inplace_scratch_len()];
            for b in [&mut bz, &mut bx, &mut by] {
                fft.process_with_scratch(b, &mut scratch);
            }
            let mut row = [
                Vec::with_capacity(x_m.len()),
                Vec::with_capacity(x_m.len()),
                Vec::with_capacity(x_m.len()),
            ];
            for &x in &x_m {
                let m = (x / dx).round() as i64;
                let idx = if m < 0 {
                    (m + n as i64) as usize
                } else {
                    m as usize
                };
                let ax = x.abs();
                let k0 = if m == 0 {
                    cell_k0.mean(q, 0.5 * dx)
                } else {
                    bessel_k0(q * ax)
                };
                // |x| K₁(q|x|) → 1/q at x = 0.
                let x_k1 = if m == 0 {
                    1.0 / q
                } else {
                    ax * bessel_k1(q * ax)
                };
                let e = (-q * ax).exp();
                let sign = x.signum() * f64::from(m != 0);
                row[0].push(bz[idx] * scale + a_z * k0 / PI + d_z * x_k1 / (PI * q));
                row[1].push(bx[idx] * scale + a_r * 0.5 * sign * e + d_r * x * e / (4.0 * q));
                row[2].push(
                    by[idx] * scale
                        + Complex64::new(0.0, ky / (2.0 * q)) * a_r * e
                        + Complex64::new(0.0, ky * (1.0 + q * ax) / (4.0 * q * q * q)) * d_r * e,
                );
            }
            row
        })
        .collect();
    let mut uzz = Vec::with_capacity(ky.len());
    let mut uxz = Vec::with_capacity(ky.len());
    let mut uyz = Vec::with_capacity(ky.len());
    for [z, x, y] in rows {
        uzz.push(z);
        uxz.push(x);
        uyz.push(y);
    }
    Ok(Green2p5d {
        x_m,
        ky: ky.to_vec(),
        omega,
        uzz,
        uxz,
        uyz,
        grid: FftGridSummary {
            dkx,
            n_fft: n,
            kx_max,
            dx_m: dx,
            wrap_distance_m,
            band,
            asymptote,
        },
        warnings,
    })
}

/// Coefficients of `I₀(x)` in powers of `(x/3.75)²`, `|x| ≤ 3.75`, [Abramowitz & Stegun 1964]
/// 9.8.1 (|ε| < 1.6e-7).
const I0_SMALL: [f64; 7] = [
    1.0,
    3.515_622_9,
    3.089_942_4,
    1.206_749_2,
    0.265_973_2,
    0.036_076_8,
    0.004_581_3,
];

/// Coefficients of `K₀(x) + ln(x/2) I₀(x)` in powers of `(x/2)²`, `0 < x ≤ 2`,
/// [Abramowitz & Stegun 1964] 9.8.5 (|ε| < 1e-8).
const K0_SMALL: [f64; 7] = [
    -0.577_215_66,
    0.422_784_20,
    0.230_697_56,
    0.034_885_90,
    0.002_626_98,
    0.000_107_50,
    0.000_007_40,
];

/// Coefficients of `sqrt(x) exp(x) K₀(x)` in powers of `2/x`, `x ≥ 2`,
/// [Abramowitz & Stegun 1964] 9.8.6 (|ε| < 1.9e-7).
const K0_LARGE: [f64; 7] = [
    1.253_314_14,
    -0.078_323_58,
    0.021_895_68,
    -0.010_624_46,
    0.005_878_72,
    -0.002_515_40,
    0.000_532_08,
];

/// Coefficients of `I₁(x)/x` in powers of `(x/3.75)²`, `|x| ≤ 3.75`,
/// [Abramowitz & Stegun 1964] 9.8.3 (|ε| < 8e-9 · x).
const I1_SMALL: [f64; 7] = [
    0.5,
    0.878_905_94,
    0.514_988_69,
    0.150_849_34,
    0.026_587_33,
    0.003_015_32,
    0.000_324_11,
];

/// Coefficients of `x K₁(x) − x ln(x/2) I₁(x)` in powers of `(x/2)²`, `0 < x ≤ 2`,
/// [Abramowitz & Stegun 1964] 9.8.7 (|ε| < 8e-9).
const K1_SMALL: [f64; 7] = [
    1.0,
    0.154_431_44,
    -0.672_785_79,
    -0.181_568_97,
    -0.019_194_02,
    -0.001_104_04,
    -0.000_046_86,
];

/// Coefficients of `sqrt(x) exp(x) K₁(x)` in powers of `2/x`, `x ≥ 2`,
/// [Abramowitz & Stegun 1964] 9.8.8 (|ε| < 2.2e-7).
const K1_LARGE: [f64; 7] = [
    1.253_314_14,
    0.234_986_19,
    -0.036_556_20,
    0.015_042_68,
    -0.007_803_53,
    0.003_256_14,
    -0.000_682_45,
];

/// Modified Bessel function `K₁(x)`, `x > 0`, relative accuracy ≈ 2e-7
/// ([Abramowitz & Stegun 1964] 9.8.7–9.8.8).
pub fn bessel_k1(x: f64) -> f64 {
    if x <= 2.0 {
        let i1 = x * polynomial(&I1_SMALL, (x / 3.75).powi(2));
        (0.5 * x).ln() * i1 + polynomial(&K1_SMALL, 0.25 * x * x) / x
    } else {
        (-x).exp() / x.sqrt() * polynomial(&K1_LARGE, 2.0 / x)
    }
}

fn polynomial(coefficients: &[f64], t: f64) -> f64 {
    coefficients.iter().rev().fold(0.0, |acc, c| acc * t + c)
}

/// Modified Bessel function `K₀(x)`, `x > 0`, relative accuracy ≈ 2e-7
/// ([Abramowitz & Stegun 1964] 9.8.5–9.8.6).
pub fn bessel_k0(x: f64) -> f64 {
    if x <= 2.0 {
        let i0 = polynomial(&I0_SMALL, (x / 3.75).powi(2));
        -(0.5 * x).ln() * i0 + polynomial(&K0_SMALL, 0.25 * x * x)
    } else {
        (-x).exp() / x.sqrt() * polynomial(&K0_LARGE, 2.0 / x)
    }
}

/// Nodes of the cell mean of `K₀`: Gauss–Legendre on `s ∈ [0, 1]` with `x = h s⁴`, which
/// turns the logarithm at `x = 0` into the smooth `s³ ln s`.
const CELL_MEAN_NODES: usize = 16;

/// `(1/h) ∫₀^h K₀(q x) dx`, the mean of the logarithmic singularity over a cell.
struct CellMeanK0 {
    nodes: Vec<f64>,
    weights: Vec<f64>,
}

impl CellMeanK0 {
    fn new() -> Self {
        let (x, w) = gauss_legendre(CELL_MEAN_NODES);
        Self {
            nodes: x.iter().map(|x| 0.5 * (x + 1.0)).collect(),
            weights: w.iter().map(|w| 0.5 * w).collect(),
        }
    }

    fn mean(&self, q: f64, h: f64) -> f64 {
        self.nodes
            .iter()
            .zip(&self.weights)
            .map(|(&s, &w)| w * 4.0 * s.powi(3) * bessel_k0(q * h * s.powi(4)))
            .sum()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::soil::green::axisymmetric_green_complex;
    use crate::soil::grid::{WavenumberGrid, WavenumberGridParams, GAUSS_LEGENDRE_ORDER};
    use crate::soil::halfspace::HomogeneousHalfspace;

    /// The report's homogeneous soil (§4.4.3), β = 0.025.
    fn report_soil() -> HomogeneousHalfspace {
        HomogeneousHalfspace::new(1800.0, 150.0, 300.0, 0.025, 0.025).expect("valid soil")
    }

    /// `∫₀^∞ exp(−x cosh t) cosh(n t) dt = K_n(x)` ([Abramowitz & Stegun 1964] 9.6.24) by the
    /// trapezoidal rule, spectrally accurate for this analytic, fast-decaying integrand.
    fn k_oracle(n: i32, x: f64) -> f64 {
        let h = 1e-3;
        (0..20_000)
            .map(|i| {
                let t = i as f64 * h;
                let w = if i == 0 { 0.5 } else { 1.0 };
                w * h * (-x * t.cosh()).exp() * (f64::from(n) * t).cosh()
            })
            .sum()
    }

    /// K₀ and K₁ against the integral representation; tolerance 3e-7 for the polynomials'
    /// 1.9e-7 and 2.2e-7.
    #[test]
    fn bessel_k0_k1_match_integral_representation() {
        for x in [0.05, 0.5, 1.0, 2.0, 2.5, 6.0, 20.0] {
            let e0 = (bessel_k0(x) / k_oracle(0, x) - 1.0).abs();
            let e1 = (bessel_k1(x) / k_oracle(1, x) - 1.0).abs();
            assert!(e0 < 3e-7 && e1 < 3e-7, "x = {x}: K0 {e0:.1e}, K1 {e1:.1e}");
        }
    }

    #[test]
    fn direction_factors_are_unit_and_point_along_k() {
        let (cx, cy) = cartesian_direction_factors(3.0, -4.0);
        assert!((cx - Complex64::new(0.0, 0.6)).norm() < 1e-15);
        assert!((cy - Complex64::new(0.0, -0.8)).norm() < 1e-15);
        let (cx, cy) = cartesian_direction_factors(0.0, 0.0);
        assert_eq!((cx.norm(), cy.norm()), (0.0, 0.0));
    }

    /// Exact properties of the transform: ũ_zz and ũ_yz are even in x, ũ_xz is odd (the
    /// spectra are even/odd in k_x and the FFT keeps it to rounding: 1e-12 of the row's size).
    #[test]
    fn parity_in_x() {
        let soil = report_soil();
        let omega = Complex64::new(2.0 * PI * 10.0, 0.0);
        let g = green_2p5d(
            &soil,
            &[0.0, 0.3, 1.2],
            omega,
            48.0,
            0.5,
            &Green2p5dParams::default(),
        )
        .expect("valid request");
        let n = g.x_m.len();
        for row in 0..g.ky.len() {
            let scale = g.uzz[row]
                .iter()
                .skip(n / 2 + 1)
                .fold(0.0_f64, |a, u| a.max(u.norm()));
            for i in 0..n {
                let j = n - 1 - i;
                assert!((g.x_m[i] + g.x_m[j]).abs() < 1e-9);
                assert!((g.uzz[row][i] - g.uzz[row][j]).norm() < 1e-12 * scale);
                assert!((g.uyz[row][i] - g.uyz[row][j]).norm() < 1e-12 * scale);
                assert!((g.uxz[row][i] + g.uxz[row][j]).norm() < 1e-12 * scale);
            }
        }
        assert!(g.warnings.is_empty(), "{:?}", g.warnings);
    }

    /// The 2.5D result integrated over k_y reproduces the axisymmetric one at r = x, y = 0:
    ///
    /// ```text
    /// u_z(r = x) = (1/2π) ∫ ũ_zz(x, k_y) dk_y = (1/π) ∫₀^∞ ũ_zz(x, k_y) dk_y    (even in k_y)
    /// u_r(r = x) = (1/π) ∫₀^∞ ũ_xz(x, k_y) dk_y
    /// ```
    ///
    /// Two independent routes (FFT in k_x then Gauss–Legendre in k_y, against Hankel
    /// transforms): relative 1e-3 per receiver, x ≈ 8 … 48 m, f = 2, 10, 40 Hz.
    #[test]
    fn integral_over_ky_reproduces_axisymmetric() {
        for f_hz in [2.0, 10.0, 40.0] {
            check_ky_integral(&report_soil(), f_hz);
        }
    }

    fn check_ky_integral(soil: &impl AxisymmetricKernel, f_hz: f64) {
        let rule = gauss_legendre(GAUSS_LEGENDRE_ORDER);
        let omega = Complex64::new(2.0 * PI * f_hz, 0.0);
        let band = PoleBand::new(soil, omega);
        let (x_min, x_max) = (8.0, 48.0);
        // Beyond k_y² > k_hi² + (36/x_min)² the field is evanescent below exp(−36).
        let ky_max = band.k_hi.hypot(EVANESCENT_NEPERS / x_min);
        let ky_params = WavenumberGridParams::default();
        let ky_grid = WavenumberGrid::build(band, omega, ky_max, x_max, &ky_params, &rule);
        let g = green_2p5d(
            soil,
            &ky_grid.k,
            omega,
            x_max,
            1.0,
            &Green2p5dParams::default(),
        )
        .expect("valid request");
        assert!(g.warnings.is_empty(), "{:?}", g.warnings);
        let targets = [8.0, 16.0, 24.0, 32.0, 48.0];
        let cols: Vec<usize> = targets
            .iter()
            .map(|&x| {
                let i = g.x_m.iter().position(|&xm| xm >= x - 0.5 * g.grid.dx_m);
                i.expect("x inside the grid")
            })
            .collect();
        let r_m: Vec<f64> = cols.iter().map(|&i| g.x_m[i]).collect();
        let axi =
            axisymmetric_green_complex(soil, &r_m, &[omega], &WavenumberGridParams::default())
                .expect("valid request");
        for (c, &i) in cols.iter().enumerate() {
            let mut uz = Complex64::new(0.0, 0.0);
            let mut ux = Complex64::new(0.0, 0.0);
            for (row, &w) in ky_grid.weight.iter().enumerate() {
                uz += g.uzz[row][i] * w / PI;
                ux += g.uxz[row][i] * w / PI;
            }
            let ez = (uz / axi.uz[0][c] - 1.0).norm();
            let er = (ux / axi.ur[0][c] - 1.0).norm();
            eprintln!(
                "2.5D→3D f = {f_hz} Hz, x = {:.2} m: u_z {ez:.2e}, u_r {er:.2e} (N = {}, dkx = {:.2e}, {} k_y)",
                r_m[c], g.grid.n_fft, g.grid.dkx, g.ky.len()
            );
            assert!(
                ez < 1e-3 && er < 1e-3,
                "f = {f_hz} Hz, x = {}: {ez:.2e}, {er:.2e}",
                r_m[c]
            );
        }
    }

    /// A capped FFT size is reported, with both sizes.
    #[test]
    fn capped_fft_size_warns() {
        let soil = report_soil();
        let params = Green2p5dParams {
            max_fft_size: 256,
            ..Green2p5dParams::default()
        };
        let omega = Complex64::new(2.0 * PI * 10.0, 0.0);
        let g = green_2p5d(&soil, &[0.0], omega, 48.0, 0.5, &params).expect("valid request");
        assert!(
            matches!(
                g.warnings[0],
                GreenWarning::FftSizeCapped { n_used: 256, .. }
            ),
            "{:?}",
            g.warnings
        );
    }

    /// Table 4.7's layered soil: the 2.5D Green's functions against the axisymmetric ones
    /// transformed along the road ([`crate::soil::reference::green_2p5d_by_y_transform`],
    /// sharing no code with this module), at 31 Hz (the frequency of the P branch point's old
    /// grid error) and x ≈ 8 m, k_y from 0 to 1.5 k_hi. Criterion: 1e-4 of the largest |ũ|
    /// over k_y per component for k_y > 0 (the reference's truncation at 700 m leaves 8e-5 at
    /// k_hi/8 and ≤ 5e-5 from k_hi/4 on); 4e-4 at k_y = 0, where the half-space's P waves leave 2.9e-4 beyond
    /// 700 m (with the reference taken to 1400 m, 1.5e-5 at every k_y: the gap is the
    /// reference's). The default and the refined parameters agree to 2e-7 of the peak.
    #[test]
    fn layered_2p5d_is_the_y_transform_of_the_axisymmetric() {
        use crate::soil::reference::green_2p5d_by_y_transform;
        use crate::soil::{LayeredKernel, SoilProfile};
        let kernel = LayeredKernel::new(&SoilProfile::report_table_4_7(), 0.0, 0.0).unwrap();
        let omega = Complex64::new(2.0 * PI * 31.0, 0.0);
        let k_hi = PoleBand::new(&kernel, omega).k_hi;
        let ky: Vec<f64> = (0..=12).map(|j| j as f64 * 0.125 * k_hi).collect();
        let g = green_2p5d(&kernel, &ky, omega, 24.5, 0.5, &Green2p5dParams::default())
            .expect("valid request");
        assert!(g.warnings.is_empty(), "{:?}", g.warnings);
        let col = g
            .x_m
            .iter()
            .position(|x| (x - 8.0).abs() <= 0.5 * g.grid.dx_m)
            .unwrap();
        let reference = green_2p5d_by_y_transform(&kernel, g.x_m[col], &ky, omega, 700.0)
            .expect("valid request");
        let got = |row: usize| [g.uxz[row][col], g.uyz[row][col], g.uzz[row][col]];
        let peak: [f64; 3] = std::array::from_fn(|c| {
            reference
                .values
                .iter()
                .map(|v| v[c].norm())
                .fold(0.0, f64::max)
        });
        for (row, want) in reference.values.iter().enumerate() {
            let tolerance = if row == 0 { 4e-4 } else { 1e-4 };
            for c in 0..3 {
                let error = (got(row)[c] - want[c]).norm() / peak[c];
                assert!(
                    error <= tolerance,
                    "k_y = {:.3} k_hi, component {c}: {error:.2e} of the peak",
                    ky[row] / k_hi
                );
            }
        }
    }
}
