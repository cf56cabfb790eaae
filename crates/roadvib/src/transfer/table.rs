//! The tabulated transfer functions of a site and their transforms.
//!
//! # Layout
//!
//! For frequency `ω_w`, receiver `r` and `k_y = j dk_y` (`j < n_ky[w]`), the three components
//! `h̃_zi`, `i = x, y, z`, are `values[offsets[w] + j · n_receivers + r]` ([`Component`] order).
//! Negative `k_y` follow from the symmetry of the site under `y → −y`: `h̃_zx`, `h̃_zz` are even
//! in `k_y`, `h̃_zy` is odd. Beyond the truncation `k_y,max(ω)` the table holds zero.
//!
//! # Transforms
//!
//! ```text
//! h_zi(x, y, ω) = (1/2π) ∫ h̃_zi(x, k_y, ω) exp(−i k_y y) dk_y                  (crate::fourier)
//!              = (1/π) ∫₀^∞ h̃ cos(k_y y) dk_y           (even: i = x, z)
//!              = −(i/π) ∫₀^∞ h̃ sin(k_y y) dk_y          (odd: i = y)
//! ```
//!
//! by the trapezoidal rule on the table's grid (the integrand has decayed at `k_y,max`), and
//! `h_zi(x, y, t)` by [`crate::fourier::inverse_real`].

use super::site::TransferGridParams;
use crate::fourier::{inverse_real, FourierError, Signal, Spectrum, TimeGrid};
use crate::geometry::{Component, Receiver};
use crate::soil::GreenWarning;
use nalgebra::Matrix2;
use num_complex::Complex64;
use std::f64::consts::PI;

/// A doubt about the accuracy of a transfer function.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum TransferWarning {
    /// A warning of the 2.5D Green's function.
    Green(GreenWarning),
}

impl std::fmt::Display for TransferWarning {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::Green(w) => write!(f, "Green's functions: {w}"),
        }
    }
}

/// Diagnostics of [`crate::transfer::transfer_functions`].
#[derive(Debug, Clone, PartialEq)]
pub struct TransferInfo {
    /// The parameters used.
    pub params: TransferGridParams,
    /// Truncation `k_y,max` per frequency \[rad/m\].
    pub ky_max_rad_m: Vec<f64>,
    /// Per frequency: FFT size of the 2.5D transform ([`crate::transfer::GreenRoute::FftCells`])
    /// or the largest number of `k_x` nodes of a sum ([`crate::transfer::GreenRoute::DirectSum`]).
    pub n_fft: Vec<usize>,
    /// Requested spacing of the Green's function grid `Δ/m` \[m\].
    pub dx_m: f64,
    /// Soil impedance `K̃_s` at `k_y = 0` per frequency (eq. 2.30).
    pub kk_s_at_ky0: Vec<Matrix2<Complex64>>,
    /// Warnings.
    pub warnings: Vec<TransferWarning>,
}

/// Transfer functions `h̃_zi(x, k_y, z, ω)` of a site (eq. 2.33) on their `(ω, k_y)` table,
/// for a unit upward pulse at `(x_source_m, 0)`; layout in the module doc. Units: m/N·m
/// (displacement per unit force, times length from the `k_y` transform).
#[derive(Debug, Clone, PartialEq)]
pub struct TransferFunctions {
    /// The receivers, in the order of the table.
    pub receivers: Vec<Receiver>,
    /// Circular frequencies ω \[rad/s\].
    pub omega: Vec<f64>,
    /// Position of the load on the road `x_S` \[m\].
    pub x_source_m: f64,
    /// `dk_y` \[rad/m\].
    pub ky_step_rad_m: f64,
    /// Number of `k_y ≥ 0` values per frequency.
    pub n_ky: Vec<usize>,
    /// Start of each frequency's block in `values` (one more entry than frequencies).
    pub offsets: Vec<usize>,
    /// `[h̃_zx, h̃_zy, h̃_zz]` per `(ω, k_y, receiver)`.
    pub values: Vec<[Complex64; 3]>,
    /// Diagonal of the soil impedance `K̃_s` (eq. 2.30) per `(ω, k_y)`: `[K̃_s(1,1), K̃_s(2,2)]`
    /// \[N/m per m, N m/rad per m\] (the off-diagonal terms vanish by symmetry); see
    /// [`Self::soil_impedance`]. Empty in a table read from the site store, which keeps only
    /// what the synthesis reads (`K̃_s(k_y = 0)` stays in [`TransferInfo::kk_s_at_ky0`]).
    pub soil_impedance: Vec<[Complex64; 2]>,
    /// Diagnostics.
    pub info: TransferInfo,
}

/// Weights of the cubic Lagrange interpolation at `s ∈ [0, 1]` between the nodes 1 and 2 of
/// the four nodes `−1, 0, 1, 2` (shifted so node 0 is the lower neighbour).
pub(crate) fn cubic_weights(s: f64) -> [f64; 4] {
    [
        -s * (s - 1.0) * (s - 2.0) / 6.0,
        (s + 1.0) * (s - 1.0) * (s - 2.0) / 2.0,
        -(s + 1.0) * s * (s - 2.0) / 2.0,
        (s + 1.0) * s * (s - 1.0) / 6.0,
    ]
}

impl TransferFunctions {
    /// Checks the layout of the module doc: one `n_ky`, `k_y,max`, FFT size and `K̃_s(k_y = 0)`
    /// per frequency, `offsets` from 0 in steps of `n_ky · n_receivers` ending at the length of
    /// `values`, one `K̃_s` per `(ω, k_y)` or none, finite positive frequencies and `k_y` step. Every
    /// table built outside [`crate::transfer::transfer_functions`] (the site store) is checked
    /// so: the accessors then cannot index out of range.
    pub fn validate(&self) -> Result<(), super::TransferError> {
        let bad = |what: &'static str| Err(super::TransferError::InconsistentTable { what });
        let n_w = self.omega.len();
        let n_r = self.receivers.len();
        if n_r == 0 || n_w == 0 {
            return bad("no receivers or no frequencies");
        }
        if !self.omega.iter().all(|w| w.is_finite() && *w > 0.0) {
            return bad("frequencies must be finite and > 0");
        }
        if !(self.ky_step_rad_m.is_finite() && self.ky_step_rad_m > 0.0) {
            return bad("k_y step must be finite and > 0");
        }
        if self.n_ky.len() != n_w
            || self.offsets.len() != n_w + 1
            || self.info.ky_max_rad_m.len() != n_w
            || self.info.n_fft.len() != n_w
            || self.info.kk_s_at_ky0.len() != n_w
        {
            return bad("per-frequency arrays of different lengths");
        }
        if self.offsets[0] != 0
            || (0..n_w).any(|w| self.offsets[w + 1] != self.offsets[w] + self.n_ky[w] * n_r)
            || self.offsets[n_w] != self.values.len()
        {
            return bad("offsets do not match n_ky × receivers");
        }
        if !self.soil_impedance.is_empty()
            && self.soil_impedance.len() != self.n_ky.iter().sum::<usize>()
        {
            return bad("soil impedance neither one per (ω, k_y) nor none");
        }
        if self.n_ky.contains(&0) {
            return bad("a frequency without k_y values");
        }
        Ok(())
    }

    /// Number of receivers.
    pub fn n_receivers(&self) -> usize {
        self.receivers.len()
    }

    /// `k_y` of grid index `j` \[rad/m\].
    pub fn ky(&self, j: usize) -> f64 {
        j as f64 * self.ky_step_rad_m
    }

    /// The tabulated `[h̃_zx, h̃_zy, h̃_zz]` at frequency index `w`, `k_y = j dk_y`, receiver `r`.
    ///
    /// # Panics
    ///
    /// If an index is out of range.
    pub fn value(&self, w: usize, j: usize, r: usize) -> [Complex64; 3] {
        assert!(j < self.n_ky[w], "k_y index {j} beyond {}", self.n_ky[w]);
        self.values[self.offsets[w] + j * self.n_receivers() + r]
    }

    /// The diagonal of `K̃_s(k_y = j dk_y, ω_w)`, eq. (2.30): vertical and rocking terms;
    /// `None` when the table does not hold them (read from the site store).
    ///
    /// # Panics
    ///
    /// If an index is out of range.
    pub fn soil_impedance(&self, w: usize, j: usize) -> Option<[Complex64; 2]> {
        assert!(j < self.n_ky[w], "k_y index {j} beyond {}", self.n_ky[w]);
        (!self.soil_impedance.is_empty())
            .then(|| self.soil_impedance[self.offsets[w] / self.n_receivers() + j])
    }

    /// The table on the coarser step `ky_step_rad_m = M dk_y` (`M` a whole number): every
    /// `M`-th node, the nodes [`crate::transfer::transfer_functions`] computes with that step (the
    /// same `(k_y, ω)` up to the rounding of `j M dk_y` against `j (M dk_y)`), up to
    /// `k_y,max(ω)` (which does not depend on the step) and as many of the guard nodes beyond
    /// it as this table holds: up to [`KY_GUARD_POINTS`](super::site) fewer than a direct
    /// computation, where `h̃` has decayed past the evanescent criterion. `None` when the step
    /// is not a multiple of this table's (to 1e-9) or the table stops short of `k_y,max`.
    pub fn with_ky_step(&self, ky_step_rad_m: f64) -> Option<TransferFunctions> {
        let ratio = ky_step_rad_m / self.ky_step_rad_m;
        let m = ratio.round();
        if !(m >= 1.0 && (ratio - m).abs() <= 1e-9 * ratio) {
            return None;
        }
        let m = m as usize;
        let n_r = self.n_receivers();
        let mut n_ky = Vec::with_capacity(self.omega.len());
        for (w, &ky_max) in self.info.ky_max_rad_m.iter().enumerate() {
            let n_direct =
                (ky_max / ky_step_rad_m).ceil() as usize + 1 + super::site::KY_GUARD_POINTS;
            let n = n_direct.min((self.n_ky[w] - 1) / m + 1);
            if ((n - 1) as f64) * ky_step_rad_m < ky_max * (1.0 - 1e-12) {
                return None;
            }
            n_ky.push(n);
        }
        let mut offsets = Vec::with_capacity(self.omega.len() + 1);
        let mut values = Vec::new();
        let mut soil_impedance = Vec::new();
        for (w, &n) in n_ky.iter().enumerate() {
            offsets.push(values.len());
            for j in 0..n {
                let start = self.offsets[w] + j * m * n_r;
                values.extend_from_slice(&self.values[start..start + n_r]);
                soil_impedance.extend(self.soil_impedance(w, j * m));
            }
        }
        offsets.push(values.len());
        let mut info = self.info.clone();
        info.params.ky_step_rad_m = ky_step_rad_m;
        Some(TransferFunctions {
            receivers: self.receivers.clone(),
            omega: self.omega.clone(),
            x_source_m: self.x_source_m,
            ky_step_rad_m,
            n_ky,
            offsets,
            values,
            soil_impedance,
            info,
        })
    }

    /// `h̃` at any `k_y` \[rad/m\] at frequency index `w`, receiver `r`: cubic interpolation on
    /// the table, parity for `k_y < 0`, zero beyond the last tabulated `k_y`.
    pub fn at_ky(&self, w: usize, r: usize, ky: f64) -> [Complex64; 3] {
        let zero = Complex64::new(0.0, 0.0);
        let n = self.n_ky[w];
        let u = ky.abs() / self.ky_step_rad_m;
        if u.is_nan() || u > (n - 1) as f64 {
            return [zero; 3];
        }
        let j = (u.floor() as usize).min(n.saturating_sub(2));
        let s = u - j as f64;
        let weights = cubic_weights(s);
        let mut h = [zero; 3];
        for (q, wq) in weights.iter().enumerate() {
            // Node index j − 1 + q; below 0 use the mirror −(j − 1 + q) with the parity.
            let node = j as i64 - 1 + q as i64;
            let (idx, mirror) = if node < 0 {
                ((-node) as usize, true)
            } else {
                (node as usize, false)
            };
            if idx >= n {
                continue; // beyond the table: zero (truncated)
            }
            let v = self.value(w, idx, r);
            for c in Component::ALL {
                let p = if mirror { c.ky_parity() } else { 1.0 };
                h[c.index()] += v[c.index()] * (wq * p);
            }
        }
        if ky < 0.0 {
            for c in Component::ALL {
                h[c.index()] *= c.ky_parity();
            }
        }
        h
    }

    /// `h_zi(x, y, ω_w)` of receiver `r` at the positions `y_m` along the road (module doc).
    pub fn in_space(&self, w: usize, r: usize, y_m: &[f64]) -> Vec<[Complex64; 3]> {
        let dk = self.ky_step_rad_m;
        y_m.iter()
            .map(|&y| {
                let mut u = [Complex64::new(0.0, 0.0); 3];
                for j in 0..self.n_ky[w] {
                    let weight = if j == 0 { 0.5 * dk } else { dk } / PI;
                    let v = self.value(w, j, r);
                    let (s, c) = (self.ky(j) * y).sin_cos();
                    u[0] += v[0] * (weight * c);
                    u[1] += v[1] * Complex64::new(0.0, -weight * s);
                    u[2] += v[2] * (weight * c);
                }
                u
            })
            .collect()
    }

    /// Impulse response `h_zi(x, y, t)` of receiver `r` at `y_m` on `grid`, for inspection.
    ///
    /// The table's frequencies must be `grid.omegas()[1..=n]` (the first `n` non-zero ones);
    /// higher bins of the grid are zero. The static bin `ω = 0` is not computed by the
    /// interaction step: it is given the real part of the first frequency's value, which
    /// fixes the mean of the record to the quasi-static level instead of zero. A Hann taper
    /// `cos²(π ω / 2ω_max)` over the computed band limits the ringing of the band limit.
    pub fn impulse_response(
        &self,
        r: usize,
        y_m: f64,
        grid: TimeGrid,
    ) -> Result<[Signal; 3], FourierError> {
        let omegas = grid.omegas();
        let n_w = self.omega.len();
        let dw = omegas[1];
        let matches = n_w < omegas.len()
            && self
                .omega
                .iter()
                .zip(&omegas[1..])
                .all(|(a, b)| (a - b).abs() <= 1e-9 * dw.max(*b));
        if !matches {
            return Err(FourierError::LengthMismatch {
                expected: omegas.len() - 1,
                actual: n_w,
            });
        }
        let omega_max = self.omega[n_w - 1] + dw;
        let mut spectra = [(); 3].map(|_| vec![Complex64::new(0.0, 0.0); omegas.len()]);
        for w in 0..n_w {
            let u = self.in_space(w, r, &[y_m])[0];
            let taper = (0.5 * PI * self.omega[w] / omega_max).cos().powi(2);
            for c in 0..3 {
                spectra[c][w + 1] = u[c] * taper;
            }
        }
        for s in spectra.iter_mut() {
            s[0] = Complex64::new(s[1].re, 0.0);
        }
        let [sx, sy, sz] = spectra;
        Ok([
            inverse_real(&Spectrum { grid, values: sx })?,
            inverse_real(&Spectrum { grid, values: sy })?,
            inverse_real(&Spectrum { grid, values: sz })?,
        ])
    }
}
