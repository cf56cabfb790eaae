//! Peak particle velocity (PPV) of the free-field velocity, report §3.5.2–3.5.4 ("the vertical
//! PPV equals 1.6 mm/s, 0.6 mm/s and 0.4 mm/s at 8 m, 24 m and 40 m").
//!
//! ```text
//! PPV_i       = max_t |v_i(t)|                          i = x, y, z
//! PPV_vector  = max_t sqrt(v_x(t)² + v_y(t)² + v_z(t)²)
//! ```
//!
//! # Peaks between samples
//!
//! The maximum over the samples underestimates the peak of the continuous signal: for a
//! component at frequency `f` sampled at `dt`, by up to `1 − cos(π f dt)` (5% at `f dt = 0.1`).
//! The free-field velocity of the model is band-limited (it is synthesised from its spectrum
//! up to `f_max = 1/(2 dt)`), so the continuous signal between samples is its trigonometric
//! interpolant. [`PeakRefinement::Oversampled`] evaluates that interpolant on a grid `factor`
//! times finer by zero-padding the spectrum ([`oversample`]) and then places a parabola through
//! the largest sample and its two neighbours. The interpolant is periodic over the record
//! `T = N dt`, like every signal obtained from the inverse FFT.
//!
//! # Derivatives
//!
//! Velocity and acceleration follow from the displacement spectrum by `∂/∂t ↔ iω`
//! (convention [`crate::fourier`]: `f(t) = (1/2π) ∫ f(ω) exp(+iωt) dω`):
//!
//! ```text
//! v(ω) = iω u(ω)          a(ω) = −ω² u(ω)
//! ```

use super::{check_finite, check_len, ResponseError};
use crate::fourier::{forward_real, inverse_real, FourierError, Signal, Spectrum, TimeGrid};
use crate::geometry::Component;
use num_complex::Complex64;

/// Largest oversampling factor of [`oversample`]: 64 × the report's `N = 4096` samples is a
/// 2-MB buffer; finer grids add nothing once the parabola's error (`∝ (dt/factor)³`) is at
/// rounding level.
pub const MAX_OVERSAMPLING: usize = 64;

/// The peak of `|v(t)|` and when it occurs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Peak {
    /// `max_t |v(t)|` [m/s].
    pub ppv_m_s: f64,
    /// The signed value `v(t_peak)` [m/s] (for the vector sum, the magnitude itself).
    pub velocity_m_s: f64,
    /// `t_peak` \[s\], on the signal's time axis.
    pub time_s: f64,
}

/// How peaks are read from sampled signals.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PeakRefinement {
    /// The largest sample; exact for the sampled record, low for the continuous signal.
    Samples,
    /// The peak of the band-limited interpolant, evaluated `factor` times finer and refined by
    /// a parabola through the largest fine sample and its two neighbours
    /// (`1 ..= MAX_OVERSAMPLING`).
    Oversampled {
        /// Oversampling factor (1 means: parabola through the raw samples only).
        factor: usize,
    },
}

/// PPV of the three components and of the vector sum.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PpvSummary {
    /// Peak of `|v_x|`.
    pub x: Peak,
    /// Peak of `|v_y|`.
    pub y: Peak,
    /// Peak of `|v_z|`.
    pub z: Peak,
    /// Peak of `sqrt(v_x² + v_y² + v_z²)`.
    pub vector_sum: Peak,
}

impl PpvSummary {
    /// The peak of one component.
    pub fn component(&self, component: Component) -> &Peak {
        match component {
            Component::X => &self.x,
            Component::Y => &self.y,
            Component::Z => &self.z,
        }
    }
}

/// Peak of `|v(t)|` over the samples.
///
/// Errors when the buffer length does not match the grid or a sample is not finite.
pub fn peak(signal: &Signal) -> Result<Peak, ResponseError> {
    check_signal(signal)?;
    let index = index_of_max_abs(&signal.values);
    let v = signal.values[index];
    Ok(Peak {
        ppv_m_s: v.abs(),
        velocity_m_s: v,
        time_s: time_of(&signal.grid, index as f64),
    })
}

/// Peak of `|v(t)|` of the band-limited interpolant: [`oversample`] by `factor`, then a
/// parabola through the largest sample and its neighbours (see the module doc).
///
/// Errors as [`peak`], and when `factor` is outside `1 ..= MAX_OVERSAMPLING`.
pub fn peak_refined(signal: &Signal, factor: usize) -> Result<Peak, ResponseError> {
    Ok(parabolic_peak(&oversample(signal, factor)?))
}

/// PPV of the components `x`, `y`, `z` (all on one grid) and of their vector sum.
///
/// Errors when the grids differ, a buffer does not match its grid, a sample is not finite, or
/// the oversampling factor is out of range.
///
/// # Example
///
/// ```
/// use roadvib::fourier::{Signal, TimeGrid};
/// use roadvib::response::{ppv, PeakRefinement};
///
/// let grid = TimeGrid::centred(512, 0.01)?;
/// let burst = |t: f64| 1e-3 * (-(t - 0.1234f64).powi(2) / 0.005).exp();
/// let z = Signal { grid, values: grid.times_s().into_iter().map(burst).collect() };
/// let zero = Signal { grid, values: vec![0.0; grid.n] };
/// let summary = ppv(&zero, &zero, &z, PeakRefinement::Oversampled { factor: 8 })?;
/// assert!((summary.z.ppv_m_s - 1e-3).abs() < 1e-9);
/// assert!((summary.z.time_s - 0.1234).abs() < 1e-5);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn ppv(
    x: &Signal,
    y: &Signal,
    z: &Signal,
    refinement: PeakRefinement,
) -> Result<PpvSummary, ResponseError> {
    check_same_grid(x, y, z)?;
    for signal in [x, y, z] {
        check_signal(signal)?;
    }
    let factor = match refinement {
        PeakRefinement::Samples => {
            return Ok(PpvSummary {
                x: peak(x)?,
                y: peak(y)?,
                z: peak(z)?,
                vector_sum: peak_of_magnitude(&x.grid, &x.values, &y.values, &z.values, false),
            })
        }
        PeakRefinement::Oversampled { factor } => factor,
    };
    let (fx, fy, fz) = (
        oversample(x, factor)?,
        oversample(y, factor)?,
        oversample(z, factor)?,
    );
    Ok(PpvSummary {
        x: parabolic_peak(&fx),
        y: parabolic_peak(&fy),
        z: parabolic_peak(&fz),
        vector_sum: peak_of_magnitude(&fx.grid, &fx.values, &fy.values, &fz.values, true),
    })
}

/// The band-limited (trigonometric) interpolant of `signal` on a grid `factor` times finer,
/// same start and duration: the spectrum is zero-padded above the original Nyquist frequency,
/// whose bin is split evenly between `±f_max` so that the interpolant stays real and passes
/// through every original sample.
///
/// Errors when `factor` is outside `1 ..= MAX_OVERSAMPLING`, the buffer does not match the
/// grid, or a sample is not finite.
pub fn oversample(signal: &Signal, factor: usize) -> Result<Signal, ResponseError> {
    if !(1..=MAX_OVERSAMPLING).contains(&factor) {
        return Err(ResponseError::BadOversampling {
            factor,
            max: MAX_OVERSAMPLING,
        });
    }
    check_signal(signal)?;
    if factor == 1 {
        return Ok(signal.clone());
    }
    let grid = signal.grid;
    let coarse = forward_real(signal)?;
    let fine_grid = TimeGrid::new(grid.n * factor, grid.dt_s / factor as f64, grid.t_start_s)?;
    let mut values = vec![Complex64::new(0.0, 0.0); fine_grid.n_frequencies()];
    values[..coarse.values.len()].copy_from_slice(&coarse.values);
    values[grid.n / 2] *= 0.5; // half at +f_max, the implied conjugate half at −f_max
    Ok(inverse_real(&Spectrum {
        grid: fine_grid,
        values,
    })?)
}

/// `∂/∂t ↔ iω`: the spectrum of the time derivative.
///
/// The Nyquist bin is set to zero: the band-limited interpolant of a sampled Nyquist component,
/// `cos(π (t − t_start)/dt)`, has a derivative that vanishes at every sample.
///
/// Errors when the buffer length does not match the grid.
pub fn time_derivative(spectrum: &Spectrum) -> Result<Spectrum, ResponseError> {
    let grid = spectrum.grid;
    check_len(grid.n_frequencies(), spectrum.values.len())?;
    let mut values: Vec<Complex64> = spectrum
        .values
        .iter()
        .zip(grid.omegas())
        .map(|(u, omega)| Complex64::new(0.0, omega) * u)
        .collect();
    let nyquist = values.len() - 1;
    values[nyquist] = Complex64::new(0.0, 0.0);
    Ok(Spectrum { grid, values })
}

/// Velocity spectrum `v(ω) = iω u(ω)` [m/s · s] from a displacement spectrum [m · s]; see
/// [`time_derivative`].
pub fn velocity_from_displacement(displacement: &Spectrum) -> Result<Spectrum, ResponseError> {
    time_derivative(displacement)
}

/// Acceleration spectrum `a(ω) = −ω² u(ω)` [m/s² · s] from a displacement spectrum [m · s].
///
/// Errors when the buffer length does not match the grid.
pub fn acceleration_from_displacement(displacement: &Spectrum) -> Result<Spectrum, ResponseError> {
    let grid = displacement.grid;
    check_len(grid.n_frequencies(), displacement.values.len())?;
    let values = displacement
        .values
        .iter()
        .zip(grid.omegas())
        .map(|(u, omega)| -omega * omega * u)
        .collect();
    Ok(Spectrum { grid, values })
}

fn check_signal(signal: &Signal) -> Result<(), ResponseError> {
    if signal.values.is_empty() {
        // A grid built field by field can skip TimeGrid::new's check; a peak needs a sample.
        return Err(FourierError::BadSampleCount { n: 0 }.into());
    }
    check_len(signal.grid.n, signal.values.len())?;
    check_finite(&signal.values)
}

/// Peak of `|v|` refined by the parabola through the largest sample and its neighbours.
fn parabolic_peak(fine: &Signal) -> Peak {
    let index = index_of_max_abs(&fine.values);
    let sign = fine.values[index].signum();
    let (offset, value) = parabolic_vertex(&fine.values, index, |v| sign * v);
    let v = sign * value;
    Peak {
        ppv_m_s: v.abs(),
        velocity_m_s: v,
        time_s: time_of(&fine.grid, index as f64 + offset),
    }
}

/// Time at a fractional sample index.
fn time_of(grid: &TimeGrid, index: f64) -> f64 {
    grid.t_start_s + index * grid.dt_s
}

fn index_of_max_abs(values: &[f64]) -> usize {
    let mut best = 0;
    for (j, v) in values.iter().enumerate() {
        if v.abs() > values[best].abs() {
            best = j;
        }
    }
    best
}

/// Vertex of the parabola through `g(values[i − 1]), g(values[i]), g(values[i + 1])` where
/// `i` is a local maximum of `g`: `(offset in samples, value)`. At the ends of the record the
/// sample itself is returned.
fn parabolic_vertex(values: &[f64], index: usize, g: impl Fn(f64) -> f64) -> (f64, f64) {
    if index == 0 || index + 1 >= values.len() {
        return (0.0, g(values[index]));
    }
    let (ym, y0, yp) = (g(values[index - 1]), g(values[index]), g(values[index + 1]));
    let curvature = ym - 2.0 * y0 + yp;
    if curvature >= 0.0 {
        return (0.0, y0); // flat top: no better estimate than the sample
    }
    let offset = 0.5 * (ym - yp) / curvature;
    (offset, y0 - 0.25 * (ym - yp) * offset)
}

fn peak_of_magnitude(grid: &TimeGrid, x: &[f64], y: &[f64], z: &[f64], refine: bool) -> Peak {
    let magnitude: Vec<f64> = x
        .iter()
        .zip(y)
        .zip(z)
        .map(|((a, b), c)| (a * a + b * b + c * c).sqrt())
        .collect();
    let index = index_of_max_abs(&magnitude);
    let (offset, value) = if refine {
        parabolic_vertex(&magnitude, index, |v| v)
    } else {
        (0.0, magnitude[index])
    };
    Peak {
        ppv_m_s: value,
        velocity_m_s: value,
        time_s: time_of(grid, index as f64 + offset),
    }
}

/// Errors unless `y` and `z` are on `x`'s grid (naming the first that is not).
pub(crate) fn check_same_grid(x: &Signal, y: &Signal, z: &Signal) -> Result<(), ResponseError> {
    for (component, signal) in [(Component::Y, y), (Component::Z, z)] {
        if signal.grid != x.grid {
            return Err(ResponseError::GridMismatch {
                component,
                expected: x.grid,
                actual: signal.grid,
            });
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    fn signal_from(grid: TimeGrid, f: impl Fn(f64) -> f64) -> Signal {
        Signal {
            grid,
            values: grid.times_s().into_iter().map(f).collect(),
        }
    }

    /// Gaussian-modulated tone: its peak is exactly 1 at `t0` (envelope and carrier peak
    /// together); band-limited to machine precision on the grids used below.
    fn tone_burst(t: f64, t0: f64, sigma: f64, f_hz: f64) -> f64 {
        (-(t - t0).powi(2) / (2.0 * sigma * sigma)).exp() * (2.0 * PI * f_hz * (t - t0)).cos()
    }

    #[test]
    fn sample_peak_is_max_abs_with_sign_and_time() {
        let grid = TimeGrid::new(8, 0.5, -1.0).unwrap();
        let s = Signal {
            grid,
            values: vec![0.1, -0.3, 0.2, -0.9, 0.85, 0.0, 0.4, -0.2],
        };
        let p = peak(&s).unwrap();
        assert_eq!(p.ppv_m_s, 0.9);
        assert_eq!(p.velocity_m_s, -0.9);
        assert_eq!(p.time_s, -1.0 + 3.0 * 0.5);
    }

    /// Vector sum of constructed components: at sample 2 the magnitude is sqrt(9+16+144) = 13,
    /// larger than any single component's peak.
    #[test]
    fn vector_sum_combines_components_at_equal_times() {
        let grid = TimeGrid::new(4, 0.1, 0.0).unwrap();
        let x = Signal {
            grid,
            values: vec![10.0, 0.0, 3.0, 0.0],
        };
        let y = Signal {
            grid,
            values: vec![0.0, 11.0, -4.0, 0.0],
        };
        let z = Signal {
            grid,
            values: vec![0.0, 0.0, 12.0, -12.5],
        };
        let s = ppv(&x, &y, &z, PeakRefinement::Samples).unwrap();
        assert_eq!(s.x.ppv_m_s, 10.0);
        assert_eq!(s.y.ppv_m_s, 11.0);
        assert_eq!(s.z.ppv_m_s, 12.5);
        assert_eq!(s.z.velocity_m_s, -12.5);
        assert_eq!(s.vector_sum.ppv_m_s, 13.0);
        assert!((s.vector_sum.time_s - 0.2).abs() < 1e-15);
        assert_eq!(s.component(Component::Y), &s.y);
    }

    #[test]
    fn oversampled_signal_passes_through_the_samples() {
        let grid = TimeGrid::new(64, 0.01, -0.3).unwrap();
        let s = signal_from(grid, |t| (t * 37.0).sin() + 0.3 * (t * 5.0).cos() + t);
        for factor in [1, 2, 5, 8] {
            let fine = oversample(&s, factor).unwrap();
            assert_eq!(fine.values.len(), 64 * factor);
            assert_eq!(fine.grid.t_start_s, grid.t_start_s);
            for (j, v) in s.values.iter().enumerate() {
                // Round trip through two FFTs: a few ε times the signal's size (≈ 1).
                assert!(
                    (fine.values[j * factor] - v).abs() < 1e-13,
                    "factor {factor}, j {j}"
                );
            }
        }
    }

    /// A tone with an integer number of periods in the record is its own trigonometric
    /// interpolant: the oversampled signal equals sin(2π f t + φ) between the samples too.
    #[test]
    fn oversampling_a_periodic_tone_is_exact_between_samples() {
        let grid = TimeGrid::new(128, 0.01, 0.0).unwrap(); // T = 1.28 s
        let f_hz = 9.0 / grid.duration_s(); // 9 periods in the record
        let phase = 0.7;
        let s = signal_from(grid, |t| (2.0 * PI * f_hz * t + phase).sin());
        let fine = oversample(&s, 7).unwrap();
        for (t, v) in fine.grid.times_s().iter().zip(&fine.values) {
            let exact = (2.0 * PI * f_hz * t + phase).sin();
            assert!((v - exact).abs() < 1e-13, "t = {t}: {v} vs {exact}");
        }
    }

    /// The burst's true peak (1 at t0) lies between samples: the raw samples miss it by
    /// ≈ 1 − cos(2π f 0.49 dt) ≈ 5%. The three-point parabola through the interpolant errs by
    /// at most max|v'''| h³/(9√3) (the remainder of quadratic interpolation, h = dt/factor);
    /// max|v'''| ≤ 2 (2π f)³ for this burst (product rule, envelope σ = 0.05 s), so the bound
    /// is 5e-4 at factor 4 and 8e-6 at factor 16. Its
    /// vertex is then within 2 sqrt(bound/κ) of t0, κ = (2π f)² + 1/σ² the curvature at t0.
    #[test]
    fn refined_peak_finds_the_peak_between_samples() {
        let grid = TimeGrid::centred(256, 0.01).unwrap();
        let (t0, sigma, f_hz) = (0.1049, 0.05, 10.0); // 0.49 dt after t = 0.10, off every grid
        let s = signal_from(grid, |t| tone_burst(t, t0, sigma, f_hz));
        let raw = peak(&s).unwrap();
        let raw_error = 1.0 - raw.ppv_m_s;
        assert!(raw_error > 0.04, "raw error {raw_error}");
        let third_derivative = 2.0 * (2.0 * PI * f_hz).powi(3);
        let curvature = (2.0 * PI * f_hz).powi(2) + 1.0 / (sigma * sigma);
        for factor in [4, 16] {
            let h = grid.dt_s / factor as f64;
            let bound = third_derivative * h.powi(3) / (9.0 * 3f64.sqrt());
            let refined = peak_refined(&s, factor).unwrap();
            let error = (refined.ppv_m_s - 1.0).abs();
            assert!(error < bound, "factor {factor}: {error} vs {bound}");
            assert!(error < 1e-2 * raw_error);
            let time_bound = 2.0 * (bound / curvature).sqrt();
            assert!((refined.time_s - t0).abs() < time_bound, "factor {factor}");
            assert!(refined.velocity_m_s > 0.0);
        }
    }

    /// Negative peaks of a refined vector: v(t) = −burst; magnitudes of the refined vector sum
    /// match the single nonzero component.
    #[test]
    fn refined_summary_handles_negative_peaks_and_vector_sum() {
        let grid = TimeGrid::centred(256, 0.01).unwrap();
        let x = signal_from(grid, |t| -0.5 * tone_burst(t, -0.2033, 0.06, 8.0));
        let zero = signal_from(grid, |_| 0.0);
        let s = ppv(&x, &zero, &zero, PeakRefinement::Oversampled { factor: 16 }).unwrap();
        // Same bound as above for an 8 Hz carrier (σ = 0.06 s) at factor 16:
        // 2 (2π·8)³ h³/(9√3) ≈ 4e-6, times the amplitude 0.5.
        assert!((s.x.ppv_m_s - 0.5).abs() < 0.5 * 4e-6);
        assert!(s.x.velocity_m_s < 0.0);
        // The magnitude of one nonzero component is |v_x|: the same parabola, bit for bit.
        assert_eq!(s.vector_sum.ppv_m_s, s.x.ppv_m_s);
        assert_eq!(s.z.ppv_m_s, 0.0);
    }

    #[test]
    fn bad_inputs_are_errors_with_values() {
        let grid = TimeGrid::new(4, 0.1, 0.0).unwrap();
        let good = Signal {
            grid,
            values: vec![0.0; 4],
        };
        let nan = Signal {
            grid,
            values: vec![0.0, f64::NAN, 0.0, 0.0],
        };
        assert!(matches!(
            peak(&nan),
            Err(ResponseError::NonFiniteSample { index: 1, .. })
        ));
        assert_eq!(
            oversample(&good, 0),
            Err(ResponseError::BadOversampling {
                factor: 0,
                max: MAX_OVERSAMPLING
            })
        );
        let other = Signal {
            grid: TimeGrid::new(4, 0.2, 0.0).unwrap(),
            values: vec![0.0; 4],
        };
        assert!(matches!(
            ppv(&good, &good, &other, PeakRefinement::Samples),
            Err(ResponseError::GridMismatch {
                component: Component::Z,
                ..
            })
        ));
    }

    /// u = exp(−t²/(2σ²)): v = −t/σ² u, a = (t²/σ⁴ − 1/σ²) u. The Gaussian is band-limited on
    /// this grid to machine precision, so the spectral derivative is exact to rounding
    /// (relative to the peaks |v| ≈ 0.61/σ = 6, |a| = 1/σ² = 100).
    #[test]
    fn derivatives_of_a_gaussian_displacement() {
        let grid = TimeGrid::centred(1024, 0.005).unwrap();
        let sigma = 0.1;
        let t1 = 0.31;
        let u = signal_from(grid, |t| (-(t - t1).powi(2) / (2.0 * sigma * sigma)).exp());
        let u_spec = forward_real(&u).unwrap();
        let v = inverse_real(&velocity_from_displacement(&u_spec).unwrap()).unwrap();
        let a = inverse_real(&acceleration_from_displacement(&u_spec).unwrap()).unwrap();
        for ((t, vj), aj) in grid.times_s().iter().zip(&v.values).zip(&a.values) {
            let s = t - t1;
            let g = (-s * s / (2.0 * sigma * sigma)).exp();
            let v_exact = -s / (sigma * sigma) * g;
            let a_exact = (s * s / sigma.powi(4) - 1.0 / (sigma * sigma)) * g;
            assert!((vj - v_exact).abs() < 1e-11, "t = {t}: v {vj} vs {v_exact}");
            assert!((aj - a_exact).abs() < 1e-9, "t = {t}: a {aj} vs {a_exact}");
        }
    }
}
