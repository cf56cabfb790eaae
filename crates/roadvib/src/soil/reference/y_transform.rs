//! The 2.5D Green's functions of a vertical point force by a route that shares nothing with
//! [`mod@crate::soil::green_2p5d`]: the axisymmetric Green's functions ([`axisymmetric_green_complex`])
//! on the line `x = const` and their Fourier transform along it by quadrature,
//!
//! ```text
//! ũ_zz(x, k_y) = ∫ u_z(r) e^{+i k_y y} dy = 2 ∫₀^Y u_z(r) cos(k_y y) dy
//! ũ_xz(x, k_y) = 2 ∫₀^Y u_r(r) (x/r) cos(k_y y) dy                         r = √(x² + y²)
//! ũ_yz(x, k_y) = 2i ∫₀^Y u_r(r) (y/r) sin(k_y y) dy
//! ```
//!
//! (the convention of [`crate::fourier`]; `u_z` even and `u_r y/r` odd in `y`), by
//! Gauss–Legendre rules of [`Y_TRANSFORM_ORDER`] points on panels of [`Y_TRANSFORM_PANEL_M`].
//!
//! # Truncation
//!
//! The integrals stop at `Y`: what lies beyond is damped only by the material damping of each
//! arrival, `exp(−Im k · Y)`. Slow waves die within a few hundred metres, but the fastest
//! arrivals do not: on table 4.7's soil at 31 Hz the half-space's P waves (c_p ≈ 2000 m/s,
//! `Im k_p = k_p β_p ≈ 0.0025 rad/m`) leave 2.9e-4 of the peak of `ũ_zz(k_y = 0)` beyond
//! `Y = 700 m` and 1.5e-5 beyond 1400 m. For `k_y` well above `k_p` the oscillation of
//! `cos(k_y y)` cancels the tail (5e-5 of the peak at `k_y = k_hi/4`, `Y = 700 m`). The cost
//! grows as `Y²` (the axisymmetric route's wavenumber step falls as `1/r_max`).

use crate::soil::green::{axisymmetric_green_complex, GreenError};
use crate::soil::grid::{gauss_legendre, WavenumberGridParams};
use crate::soil::kernel::AxisymmetricKernel;
use num_complex::Complex64;

/// Gauss–Legendre points per panel of the `y` quadrature.
pub const Y_TRANSFORM_ORDER: usize = 16;

/// Panel length of the `y` quadrature \[m\]: 16 points integrate `exp(i κ y)` over a panel
/// to ≈ 1e-13 for `κ L ≤ 10` (`(κL/2)^{32}/32!`), i.e. `κ ≤ 5 rad/m` — the fundamental mode of
/// table 4.7's soil at 31 Hz (2 rad/m) with `k_y` up to 1.5 times it.
pub const Y_TRANSFORM_PANEL_M: f64 = 2.0;

/// `[ũ_xz, ũ_yz, ũ_zz]` per `k_y`, at one `x` and frequency (module doc).
#[derive(Debug, Clone)]
pub struct YTransform {
    /// `[ũ_xz, ũ_yz, ũ_zz](x, k_y)` per `k_y` of the request \[m/N per rad/m\].
    pub values: Vec<[Complex64; 3]>,
    /// Number of distances `r` at which the axisymmetric Green's functions were computed.
    pub n_distances: usize,
}

/// The 2.5D Green's functions of `kernel` at `x_m` (≠ 0), the wavenumbers `ky_rad_m` and
/// the circular frequency `omega`, integrating along the line to `y_max_m` (module doc; a
/// whole number of panels, at least one).
pub fn green_2p5d_by_y_transform(
    kernel: &impl AxisymmetricKernel,
    x_m: f64,
    ky_rad_m: &[f64],
    omega: Complex64,
    y_max_m: f64,
) -> Result<YTransform, GreenError> {
    let (nodes, weights) = gauss_legendre(Y_TRANSFORM_ORDER);
    let n_panels = (y_max_m / Y_TRANSFORM_PANEL_M).ceil().max(1.0) as usize;
    let mut y = Vec::with_capacity(n_panels * Y_TRANSFORM_ORDER);
    let mut w = Vec::with_capacity(n_panels * Y_TRANSFORM_ORDER);
    for p in 0..n_panels {
        for (t, wt) in nodes.iter().zip(&weights) {
            y.push((p as f64 + 0.5 * (t + 1.0)) * Y_TRANSFORM_PANEL_M);
            w.push(Y_TRANSFORM_PANEL_M * wt); // 2 × the panel's half length
        }
    }
    let r: Vec<f64> = y.iter().map(|y| x_m.hypot(*y)).collect();
    let g = axisymmetric_green_complex(kernel, &r, &[omega], &WavenumberGridParams::default())?;
    let (uz, ur) = (&g.uz[0], &g.ur[0]);
    let values = ky_rad_m
        .iter()
        .map(|&k| {
            let mut sums = [Complex64::new(0.0, 0.0); 3];
            for j in 0..y.len() {
                let (sin, cos) = (k * y[j]).sin_cos();
                sums[0] += ur[j] * (w[j] * cos * x_m / r[j]);
                sums[1] += ur[j] * Complex64::new(0.0, w[j] * sin * y[j] / r[j]);
                sums[2] += uz[j] * (w[j] * cos);
            }
            sums
        })
        .collect();
    Ok(YTransform {
        values,
        n_distances: r.len(),
    })
}
