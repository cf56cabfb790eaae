//! The axle loads on the emitted-frequency grid `ω̃_n = n Δω / r` of eq. (2.44).

use super::synthesis::AxleLoad;
use super::MovingLoadError;
use crate::fourier::{forward_real, inverse_real, Signal, TimeGrid};
use crate::transfer::table::cubic_weights;
use num_complex::Complex64;

/// Largest zero-padded record `r N` [samples] transformed by FFT (64 MiB of spectrum per
/// axle). Longer ones (slow vehicles, `r ∝ 1/v`) are summed directly at the few emitted
/// frequencies each receiver frequency needs.
pub const EMITTED_FFT_MAX_SAMPLES: usize = 1 << 22;

/// `ĝ_k(ω̃_n)` for `n ≥ 0` of every axle, either tabulated or summed on demand.
///
/// Both forms are the transform of the record zero-padded to `r N` samples: the exact
/// `ĝ(ω̃) = Σ_j g(t_j) exp(−i ω̃ t_j) dt` of a load that vanishes outside its record.
pub(super) enum EmittedSpectra {
    /// Zero-padded FFT: `values[k][n]`, `n = 0 … rN/2`.
    Tabulated(Vec<Vec<Complex64>>),
    /// Samples `g_k(t_j)` of the records (and their grid), summed at each `ω̃` needed.
    Direct {
        /// Record of each axle.
        records: Vec<Vec<f64>>,
        /// The records' grid.
        grid: TimeGrid,
        /// Emitted step `Δω / r` [rad/s].
        d_omega_e: f64,
    },
}

impl EmittedSpectra {
    pub(super) fn new(axles: &[AxleLoad], refinement: usize) -> Result<Self, MovingLoadError> {
        if refinement == 1 {
            return Ok(Self::Tabulated(
                axles.iter().map(|a| a.spectrum.values.clone()).collect(),
            ));
        }
        let grid = axles[0].spectrum.grid;
        let records = axles
            .iter()
            .map(|a| inverse_real(&a.spectrum).map(|s| s.values))
            .collect::<Result<Vec<_>, _>>()?;
        let n_fine = grid.n * refinement;
        if n_fine > EMITTED_FFT_MAX_SAMPLES {
            let d_omega_e = 2.0 * std::f64::consts::PI * grid.df_hz() / refinement as f64;
            return Ok(Self::Direct {
                records,
                grid,
                d_omega_e,
            });
        }
        let fine = TimeGrid::new(n_fine, grid.dt_s, grid.t_start_s)?;
        let values = records
            .into_iter()
            .map(|mut record| {
                record.resize(n_fine, 0.0);
                forward_real(&Signal {
                    grid: fine,
                    values: record,
                })
                .map(|s| s.values)
            })
            .collect::<Result<Vec<_>, _>>()?;
        Ok(Self::Tabulated(values))
    }

    /// Writes `w_n ĝ_axle(ω̃_n)` for `n = n_lo … n_lo + out.len() − 1` (either sign) into `out`,
    /// with `ĝ(−ω̃) = conj ĝ(ω̃)` and the trapezoidal weight `w_n = 1/2` at `|n| = n_half`
    /// (the emitted Nyquist bin, shared by both ends of the two-sided sum).
    pub(super) fn fill(&self, axle: usize, n_lo: i64, n_half: usize, out: &mut [Complex64]) {
        match self {
            Self::Tabulated(values) => {
                for (offset, g) in out.iter_mut().enumerate() {
                    let n = n_lo + offset as i64;
                    let index = n.unsigned_abs() as usize;
                    let value = values[axle][index];
                    *g = if n < 0 { value.conj() } else { value };
                }
            }
            Self::Direct {
                records,
                grid,
                d_omega_e,
            } => {
                out.fill(Complex64::new(0.0, 0.0));
                for (j, &sample) in records[axle].iter().enumerate() {
                    if sample == 0.0 {
                        continue;
                    }
                    let t = grid.t_start_s + j as f64 * grid.dt_s;
                    // exp(−i ω̃_n t_j) along n by recurrence, restarted per sample.
                    let mut phase =
                        Complex64::from_polar(sample * grid.dt_s, -(n_lo as f64) * d_omega_e * t);
                    let step = Complex64::from_polar(1.0, -d_omega_e * t);
                    for g in out.iter_mut() {
                        *g += phase;
                        phase *= step;
                    }
                }
            }
        }
        for (offset, g) in out.iter_mut().enumerate() {
            if (n_lo + offset as i64).unsigned_abs() as usize == n_half {
                *g *= 0.5;
            }
        }
    }
}

/// Zero-padding factor of [`ContinuousLoads`]: the load spectra are tabulated at `Δω / 16`.
pub const LOAD_SPECTRUM_PADDING: usize = 16;

/// `ĝ_k(Ω)` of every axle at any emitted frequency `Ω`, for the synthesis on a table's own
/// wavenumber nodes, where `Ω = ω − k_y v` falls between the record's frequencies.
///
/// `ĝ(Ω) = Σ_j g(t_j) exp(−i Ω t_j) dt`, the transform of a load that vanishes outside its
/// record, is tabulated by the record zero-padded to `P N` samples
/// ([`LOAD_SPECTRUM_PADDING`]) and interpolated by the cubic Lagrange polynomial after the
/// phase `exp(−i Ω t_c)` of the load's centre `t_c` is taken out. What remains is a sum of
/// `exp(−i Ω (t_j − t_c))` with `|t_j − t_c| ≤ τ`, so between nodes `Δω/P` apart the phase
/// turns by at most `θ = τ Δω / P`, and the cubic's error is below
/// `(9/16) θ⁴ / 4! ≈ 0.023 θ⁴` of `Σ |g_j| dt`: `3.5e-5` for `τ = T/2` and `P = 16`, far
/// less for a load active over a part of its record. On the record's own frequencies
/// (`Ω = m Δω`) the value is the record's spectrum to rounding.
pub(super) struct ContinuousLoads {
    /// Demodulated `ĝ_k(n δ) exp(+i n δ t_c)`, `n = 0 … P N / 2`, per axle.
    values: Vec<Vec<Complex64>>,
    /// Node step `δ = Δω / P` [rad/s].
    step_rad_s: f64,
    /// `t_c` [s].
    centre_s: f64,
    /// `P N`: the period of the node index (the transform of a sampled record repeats in
    /// `Ω` with period `2π / dt = P N δ`, up to a phase).
    period: usize,
    /// `t_0 / dt`, the record's start in samples.
    start_over_dt: f64,
}

impl ContinuousLoads {
    /// Tabulates the loads of `axles` (one grid) with their phase centred at `centre_s`.
    pub(super) fn new(axles: &[AxleLoad], centre_s: f64) -> Result<Self, MovingLoadError> {
        let grid = axles[0].spectrum.grid;
        let period = grid.n * LOAD_SPECTRUM_PADDING;
        let fine = TimeGrid::new(period, grid.dt_s, grid.t_start_s)?;
        let step_rad_s = 2.0 * std::f64::consts::PI * fine.df_hz();
        let values = axles
            .iter()
            .map(|a| {
                let mut record = inverse_real(&a.spectrum)?.values;
                record.resize(period, 0.0);
                let spectrum = forward_real(&Signal {
                    grid: fine,
                    values: record,
                })?;
                Ok(spectrum
                    .values
                    .iter()
                    .enumerate()
                    .map(|(n, g)| g * Complex64::from_polar(1.0, n as f64 * step_rad_s * centre_s))
                    .collect())
            })
            .collect::<Result<Vec<Vec<Complex64>>, MovingLoadError>>()?;
        Ok(Self {
            values,
            step_rad_s,
            centre_s,
            period,
            start_over_dt: grid.t_start_s / grid.dt_s,
        })
    }

    /// Demodulated node `n` of any sign, `ĝ(n δ) exp(+i n δ t_c)`. Within one period,
    /// `ĝ(−Ω) = conj ĝ(Ω)` for a real load (the demodulation keeps that symmetry); beyond the
    /// record's Nyquist frequency the transform of the samples repeats with period
    /// `2π/dt = P N δ` up to the phase `exp(−i 2π t_0 / dt)` of the record's start `t_0`.
    fn node(&self, axle: usize, n: i64) -> Complex64 {
        let p = self.period as i64;
        if n.abs() <= p / 2 {
            let v = self.values[axle][n.unsigned_abs() as usize];
            return if n < 0 { v.conj() } else { v };
        }
        let m = n.rem_euclid(p);
        let wraps = (n - m) / p;
        let dt_c = self.step_rad_s * self.centre_s;
        // ĝ(m δ), from the stored demodulated values.
        let (raw, extra) = if m <= p / 2 {
            let v = self.values[axle][m as usize];
            (v * Complex64::from_polar(1.0, -(m as f64) * dt_c), 0)
        } else {
            // ĝ(m δ) = ĝ((m − P N) δ + 2π/dt) = conj ĝ((P N − m) δ) exp(−i 2π t_0/dt).
            let v = self.values[axle][(p - m) as usize];
            (
                (v * Complex64::from_polar(1.0, -((p - m) as f64) * dt_c)).conj(),
                1,
            )
        };
        let phase = -2.0 * std::f64::consts::PI * (wraps + extra) as f64 * self.start_over_dt;
        raw * Complex64::from_polar(1.0, phase + n as f64 * dt_c)
    }

    /// `ĝ_axle(Ω)` [N·s].
    pub(super) fn at(&self, axle: usize, omega_rad_s: f64) -> Complex64 {
        let u = omega_rad_s / self.step_rad_s;
        let i = u.floor();
        let weights = cubic_weights(u - i);
        let i = i as i64;
        let mut g = Complex64::new(0.0, 0.0);
        for (q, w) in weights.iter().enumerate() {
            if *w != 0.0 {
                g += self.node(axle, i - 1 + q as i64) * *w;
            }
        }
        g * Complex64::from_polar(1.0, -omega_rad_s * self.centre_s)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The two forms are the same sums (zero-padded FFT vs direct DTFT): they must agree to
    /// rounding, ≈ 1e-16 × √(rN) × the load's L1 norm; 1e-10 of the peak leaves margin.
    #[test]
    fn direct_sums_agree_with_zero_padded_fft() {
        let grid = TimeGrid::new(64, 0.01, -0.2).unwrap();
        let values: Vec<f64> = grid
            .times_s()
            .iter()
            .map(|t| (-(t / 0.05).powi(2)).exp() * (40.0 * t).sin())
            .collect();
        let spectrum = forward_real(&Signal { grid, values }).unwrap();
        let axles = [AxleLoad {
            spectrum,
            y0_m: 0.0,
        }];
        let refinement = 5;
        let tabulated = EmittedSpectra::new(&axles, refinement).unwrap();
        assert!(matches!(tabulated, EmittedSpectra::Tabulated(_)));
        let direct = EmittedSpectra::Direct {
            records: vec![inverse_real(&axles[0].spectrum).unwrap().values],
            grid,
            d_omega_e: 2.0 * std::f64::consts::PI * grid.df_hz() / refinement as f64,
        };
        let n_half = grid.n * refinement / 2;
        let n_lo = -(n_half as i64);
        let len = 2 * n_half + 1;
        let (mut a, mut b) = (
            vec![Complex64::new(0.0, 0.0); len],
            vec![Complex64::new(0.0, 0.0); len],
        );
        tabulated.fill(0, n_lo, n_half, &mut a);
        direct.fill(0, n_lo, n_half, &mut b);
        let peak = a.iter().map(|c| c.norm()).fold(0.0, f64::max);
        let worst = a
            .iter()
            .zip(&b)
            .map(|(x, y)| (x - y).norm())
            .fold(0.0, f64::max);
        assert!(
            peak > 0.0 && worst < 1e-10 * peak,
            "worst {worst} of {peak}"
        );
        // Every r-th refined bin is a bin of the record's own spectrum.
        for (m, g) in axles[0].spectrum.values.iter().enumerate().take(grid.n / 2) {
            let index = (m * refinement) as i64 - n_lo;
            assert!((a[index as usize] - g).norm() < 1e-12 * peak, "bin {m}");
        }
        // ĝ(−ω̃) = conj ĝ(ω̃).
        assert!((a[n_half - 7] - a[n_half + 7].conj()).norm() < 1e-15 * peak);
    }

    /// [`ContinuousLoads`] against the direct transform `Σ_j g(t_j) exp(−i Ω t_j) dt` at
    /// frequencies between the record's, including beyond the Nyquist frequency (the
    /// periodic branch) and negative ones. A pulse of half-width ≈ 0.1 s centred 0.4 s after
    /// the record's start: with τ = max |t_j − t_c| = T − 0.4 s the bound of the type's doc is
    /// 0.023 θ⁴ Σ|g| dt, θ = τ Δω / 16; measured and asserted against that bound. On record
    /// frequencies the value must be the spectrum's to rounding.
    #[test]
    fn continuous_loads_interpolate_within_their_bound() {
        let grid = TimeGrid::new(128, 0.01, -0.4).unwrap();
        let values: Vec<f64> = grid
            .times_s()
            .iter()
            .map(|t| (-(t / 0.05).powi(2)).exp() * (60.0 * t).cos())
            .collect();
        let l1: f64 = values.iter().map(|v| v.abs() * grid.dt_s).sum();
        let record = values.clone();
        let spectrum = forward_real(&Signal { grid, values }).unwrap();
        let axles = [AxleLoad {
            spectrum: spectrum.clone(),
            y0_m: 0.0,
        }];
        let centre = 0.0;
        let loads = ContinuousLoads::new(&axles, centre).unwrap();
        let direct = |omega: f64| -> Complex64 {
            record
                .iter()
                .enumerate()
                .map(|(j, g)| {
                    let t = grid.t_start_s + j as f64 * grid.dt_s;
                    Complex64::from_polar(g * grid.dt_s, -omega * t)
                })
                .sum()
        };
        let d_omega = 2.0 * std::f64::consts::PI * grid.df_hz();
        let tau = grid.duration_s() - 0.4;
        let theta = tau * d_omega / LOAD_SPECTRUM_PADDING as f64;
        let bound = 0.0234 * theta.powi(4) * l1;
        let mut worst: f64 = 0.0;
        for i in -700..700 {
            let omega = (i as f64 + 0.37) * d_omega / 5.0;
            worst = worst.max((loads.at(0, omega) - direct(omega)).norm());
        }
        println!("worst {worst:.3e}, bound {bound:.3e}, Σ|g|dt {l1:.3e}");
        assert!(worst < bound, "worst {worst}, bound {bound}");
        for (m, g) in spectrum.values.iter().enumerate() {
            let omega = m as f64 * d_omega;
            assert!((loads.at(0, omega) - g).norm() < 1e-13 * l1, "bin {m}");
            assert!(
                (loads.at(0, -omega) - g.conj()).norm() < 1e-13 * l1,
                "bin −{m}"
            );
        }
    }
}
