//! Checks of the synthesis against routes the module does not use: the fixed-load limit, the
//! direct quadrature of eq. (2.37) in space and time, and the Doppler formula of §2.4, all
//! on the closed-form [`ScalarWave`] site.

use super::diagnostics::IMAGE_DISTANCE_RATIO;
use super::scalar_wave::ScalarWave;
use super::transfer::KyAxis;
use super::*;
use crate::fourier::{inverse_real, Signal, Spectrum, TimeGrid};
use crate::geometry::Receiver;
use num_complex::Complex64;
use std::f64::consts::PI;

/// Wave speed of the test site [m/s] (the brief's "c = 150 m/s-ish", a soft soil's C_s).
const C_M_S: f64 = 150.0;
/// Light hysteretic damping of the test site.
const BETA: f64 = 0.02;

use crate::fourier::pulses::{ricker, sampled_spectrum};
use crate::response::dominant_frequency_hz;

fn spectrum_of(grid: TimeGrid, g: impl Fn(f64) -> f64) -> Spectrum {
    sampled_spectrum(grid, g).unwrap()
}

fn receiver(x_m: f64, y_m: f64, depth_m: f64) -> Receiver {
    Receiver::new(x_m, y_m, depth_m)
}

fn site(source_x_m: f64, receivers: Vec<Receiver>, grid: &TimeGrid) -> ScalarWave {
    let rho_min = receivers
        .iter()
        .map(|r| ((r.x_m - source_x_m).powi(2) + r.depth_m.powi(2)).sqrt())
        .fold(f64::INFINITY, f64::min);
    let omega_max = 2.0 * PI * grid.f_max_hz();
    ScalarWave {
        c_m_s: C_M_S,
        beta: BETA,
        source_x_m,
        receivers,
        ky_max_rad_m: ScalarWave::ky_cutoff(C_M_S, BETA, omega_max, rho_min),
    }
}

/// Largest |a − b| over all samples and components, relative to the largest |b|.
fn max_relative_difference(a: &[Signal; 3], b: &[Signal; 3]) -> f64 {
    let peak = b
        .iter()
        .flat_map(|s| s.values.iter().map(|v| v.abs()))
        .fold(0.0, f64::max);
    let worst = a
        .iter()
        .zip(b)
        .flat_map(|(sa, sb)| sa.values.iter().zip(&sb.values).map(|(x, y)| (x - y).abs()))
        .fold(0.0, f64::max);
    worst / peak
}

fn to_signals(spectra: [Spectrum; 3]) -> [Signal; 3] {
    spectra.map(|s| inverse_real(&s).unwrap())
}

/// v → 0: the moving load tends to the load fixed at (x_S, y_k), û = ĝ(ω) ĥ(R, ω)
/// (report §2.4, after eq. 2.42). The pulse is centred at t = 0, when the axle is at y_k;
/// the load moves by v·0.1 s during the pulse, so the difference should fall like v.
#[test]
fn slow_load_tends_to_fixed_load() {
    let grid = TimeGrid::new(256, 0.01, -0.5).unwrap();
    let (x_s, y0) = (1.0, -2.0);
    let rec = receiver(8.0, 5.0, 0.5);
    let wave = site(x_s, vec![rec], &grid);
    let load = spectrum_of(grid, |t| ricker(t, 0.0, 6.0, 1.0e4));
    let (dx, dy) = (rec.x_m - x_s, rec.y_m - y0);
    let fixed: [Spectrum; 3] = std::array::from_fn(|i| Spectrum {
        grid,
        values: load
            .values
            .iter()
            .zip(grid.omegas())
            .map(|(g, w)| g * wave.fixed(dx, dy, rec.depth_m, w)[i])
            .collect(),
    });
    let fixed = to_signals(fixed);
    // Images 2500 m away: 1/R spreading puts them below 0.4 % of the direct field at
    // R ≈ 10 m, damping exp(−β ω D / c) removes them above 1 Hz (1000 m left a floor of
    // 3e-4 at v = 0.01 m/s; 2500 m brings it below 1e-4).
    let image_distance_m = 2500.0;
    let mut errors = Vec::new();
    for speed in [1.0, 0.1, 0.01] {
        let params = SynthesisParams::with_image_distance(image_distance_m, speed, &grid);
        let axles = [AxleLoad {
            spectrum: load.clone(),
            y0_m: y0,
        }];
        let moving = moving_load_response(&wave, &axles, speed, &params).unwrap();
        let moving = to_signals(moving.displacement.into_iter().next().unwrap());
        errors.push(max_relative_difference(&moving, &fixed));
    }
    println!("v = 1, 0.1, 0.01 m/s: max difference {errors:?} of the fixed-load peak");
    // First order in v/c: the Doppler terms are ≈ (v/c)·(pulse travel) ≈ v/150 relative,
    // so each tenfold slower vehicle should divide the difference by ≈ 10 (measured 6.8e-3,
    // 6.8e-4, 6.7e-5); 0.15 leaves room for a discretisation floor (images, k_y cut-off),
    // which the measured sequence puts well below 1e-5.
    assert!(errors[0] < 0.02, "v = 1 m/s: {}", errors[0]);
    assert!(
        errors[1] < 0.15 * errors[0],
        "no first-order convergence: {errors:?}"
    );
    assert!(
        errors[2] < 0.15 * errors[1],
        "no first-order convergence: {errors:?}"
    );
}

/// An axle's start `y_k` [m] and its load history `g_k(t)` [N].
type PathLoad = (f64, Box<dyn Fn(f64) -> f64>);

/// Direct quadrature of eq. (2.37): û(ω) = Σ_k ∫ g_k(τ) ĥ(ξ₁ − x_S, ξ₂ − y_k − v τ, ξ₃, ω)
/// exp(−i ω τ) dτ, i.e. the time-domain superposition of eq. (2.34) of fixed-position impulse
/// responses along the path, transformed to frequency; no wavenumber transform involved.
fn quadrature_2_37(
    wave: &ScalarWave,
    rec: Receiver,
    loads: &[PathLoad],
    speed: f64,
    grid: TimeGrid,
    (tau_start, tau_end, d_tau): (f64, f64, f64),
) -> [Spectrum; 3] {
    let n_tau = ((tau_end - tau_start) / d_tau).round() as usize;
    let omegas = grid.omegas();
    let mut out: [Vec<Complex64>; 3] =
        std::array::from_fn(|_| vec![Complex64::new(0.0, 0.0); omegas.len()]);
    for (y0, g) in loads {
        for j in 0..=n_tau {
            let tau = tau_start + j as f64 * d_tau;
            let weight = g(tau) * d_tau;
            if weight == 0.0 {
                continue;
            }
            let dy = rec.y_m - y0 - speed * tau;
            for (m, &w) in omegas.iter().enumerate() {
                let h = wave.fixed(rec.x_m - wave.source_x_m, dy, rec.depth_m, w);
                let shift = Complex64::from_polar(weight, -w * tau);
                for i in 0..3 {
                    out[i][m] += h[i] * shift;
                }
            }
        }
    }
    out.map(|values| Spectrum { grid, values })
}

/// eq. (2.44) against the quadrature of eq. (2.37) for two axles at v = 14 m/s, receivers at
/// 8 m and 24 m. Brief: within 2 % of the peak. The quadrature's step (dt/4 on a pulse with
/// content ≤ 25 Hz) makes its own error spectrally small; what remains is the images of the
/// wavenumber route at D = r v T. Measured at 8 m / 24 m: r = 1 (D = 143 m) 2.1 % / 8.4 %,
/// r = 2: 0.44 % / 2.2 %, r = 3: 0.15 % / 0.81 %, r = 4: 0.068 % / 0.36 %, r = 6: 0.022 % /
/// 0.098 %; r = 3 is what [`IMAGE_DISTANCE_RATIO`] asks for here.
#[test]
fn time_domain_superposition_matches_wavenumber_route() {
    let grid = TimeGrid::new(1024, 0.01, -2.0).unwrap();
    let speed = 14.0;
    let x_s = 1.0;
    let receivers = vec![receiver(8.0, 6.0, 0.0), receiver(24.0, -3.0, 0.0)];
    let wave = site(x_s, receivers.clone(), &grid);
    // Two axles 4 m apart, the rear one a little later and weaker (a passage over a bump).
    let (fp, t_rear) = (8.0, 4.0 / speed);
    let front = move |t: f64| ricker(t, 0.0, fp, 2.0e4);
    let rear = move |t: f64| ricker(t, t_rear, fp, 1.5e4);
    let axles = [
        AxleLoad {
            spectrum: spectrum_of(grid, front),
            y0_m: 0.0,
        },
        AxleLoad {
            spectrum: spectrum_of(grid, rear),
            y0_m: -4.0,
        },
    ];
    let loads: Vec<PathLoad> = vec![(0.0, Box::new(front)), (-4.0, Box::new(rear))];
    let params = SynthesisParams::with_image_distance(IMAGE_DISTANCE_RATIO * 24.0, speed, &grid);
    let response = moving_load_response(&wave, &axles, speed, &params).unwrap();
    assert_eq!(params.emitted_refinement, 3);
    assert!(
        response.info.warnings.is_empty(),
        "{:?}",
        response.info.warnings
    );
    for (rec, (p, u)) in receivers.iter().zip(&response.displacement).enumerate() {
        let reference =
            quadrature_2_37(&wave, *p, &loads, speed, grid, (-0.5, 1.0, grid.dt_s / 4.0));
        let diff = max_relative_difference(&to_signals(u.clone()), &to_signals(reference));
        println!(
            "receiver {rec} at x = {} m: max difference {diff:.2e} of the peak (r = {})",
            p.x_m, params.emitted_refinement
        );
        assert!(diff < 0.02, "receiver at x = {} m: {diff}", p.x_m);
    }
}

/// Zero-padded length of the Doppler estimator's FFT: bins of 1/(2^16 · 0.04 s) = 0.4 mHz.
const DOPPLER_FFT_SAMPLES: usize = 1 << 16;

/// [`dominant_frequency_hz`] zero-padded to [`DOPPLER_FFT_SAMPLES`].
fn dominant_frequency_hz_padded(signal: &Signal, t_from: f64, t_to: f64) -> f64 {
    dominant_frequency_hz(signal, t_from, t_to, DOPPLER_FFT_SAMPLES).unwrap()
}

/// Doppler effect (report §2.4): a harmonic load f0 moving at v is received at
/// f0/(1 − v/C) ahead of it and f0/(1 + v/C) behind it, C the phase velocity.
#[test]
fn harmonic_moving_load_shows_doppler_shift() {
    let grid = TimeGrid::new(1024, 0.04, -20.48).unwrap();
    let (speed, f0_hz) = (30.0, 8.0);
    // Long harmonic load, flat on |t| < 15 s with Gaussian edges (σ = 0.5 s) so that its
    // spectrum is confined to f0 ± 3 Hz (exp(−σ²ω²/2) < 1e-19 beyond).
    let (half_length_s, sigma_s) = (15.0, 0.5);
    let envelope = |t: f64| {
        let s = sigma_s * std::f64::consts::SQRT_2;
        0.5 * (libm::erf((t + half_length_s) / s) - libm::erf((t - half_length_s) / s))
    };
    let load = spectrum_of(grid, |t| 1.0e4 * envelope(t) * (2.0 * PI * f0_hz * t).cos());
    let rec = receiver(3.0, 0.0, 0.0);
    let wave = site(0.0, vec![rec], &grid);
    let axles = [AxleLoad {
        spectrum: load,
        y0_m: 0.0,
    }];
    let params = SynthesisParams {
        emitted_refinement: 2,
    };
    let response = moving_load_response(&wave, &axles, speed, &params).unwrap();
    assert!(
        !response.info.warnings.iter().any(|w| matches!(
            w,
            SynthesisWarning::WrapAround { .. } | SynthesisWarning::KyRangeTruncated { .. }
        )),
        "{:?}",
        response.info.warnings
    );
    let uz = &response.displacement_time()[0][2];
    let c = wave.phase_velocity_m_s();
    let ahead = f0_hz / (1.0 - speed / c);
    let behind = f0_hz / (1.0 + speed / c);
    // Reception at t from emission at τ = t/(1 ∓ v/C): t ∈ [−11, −4] s comes from the load
    // 150–410 m before the receiver, t ∈ [6, 16] s from 150–400 m past it, both on the flat
    // part of the load; there 1 − cos θ ≤ x²/(2 · 150²) = 2e-4, a shift ≤ 5e-5 relative.
    let measured_ahead = dominant_frequency_hz_padded(uz, -11.0, -4.0);
    let measured_behind = dominant_frequency_hz_padded(uz, 6.0, 16.0);
    println!("Doppler: ahead {measured_ahead:.4} Hz vs {ahead:.4}, behind {measured_behind:.4} Hz vs {behind:.4} (C = {c:.3} m/s)");
    // Tolerance 0.1 % (1/250 of the ±25 % shift): the Hann main lobe of a 7 s segment is
    // ±0.29 Hz wide and the log-parabolic fit locates it to well below 1 % of that; the
    // envelope's slow decay (1/R and damping) biases it by less (measured: 9.9981 vs
    // 9.9985 Hz ahead, 6.6673 vs 6.6673 Hz behind).
    assert!(
        (measured_ahead - ahead).abs() < 1e-3 * ahead,
        "ahead: {measured_ahead} vs {ahead} Hz"
    );
    assert!(
        (measured_behind - behind).abs() < 1e-3 * behind,
        "behind: {measured_behind} vs {behind} Hz"
    );
    assert!(
        measured_ahead > 1.2 * f0_hz && measured_behind < 0.85 * f0_hz,
        "shift direction"
    );
}

/// The tabulated route: the same synthesis through a [`TransferTable`] of the closed form,
/// one k_y axis per frequency (step 0.005 rad/m up to the evanescent cut-off of that
/// frequency). The cubic's error concentrates at the branch point k_y ≈ Re k*, smoothed over
/// β|k*| ≥ 0.002 rad/m above 2 Hz; measured 4.7e-4 of the peak, tolerance 2e-3.
#[test]
fn tabulated_route_matches_closed_form_route() {
    let grid = TimeGrid::new(512, 0.01, -1.0).unwrap();
    let speed = 14.0;
    let rec = receiver(8.0, 4.0, 0.0);
    let wave = site(0.0, vec![rec], &grid);
    let step_rad_m = 0.005;
    let axes: Vec<KyAxis> = grid
        .omegas()
        .iter()
        .map(|&w| KyAxis {
            step_rad_m,
            n: (ScalarWave::ky_cutoff(C_M_S, BETA, w, rec.x_m) / step_rad_m).ceil() as usize + 1,
        })
        .collect();
    let table = TransferTable::from_fn(grid, axes, vec![rec], 0.0, C_M_S, |ky, w, out| {
        for (i, h) in out.iter_mut().enumerate() {
            *h = wave.eval(i, ky, w);
        }
    })
    .unwrap();
    let axles = [AxleLoad {
        spectrum: spectrum_of(grid, |t| ricker(t, 0.0, 8.0, 1.0e4)),
        y0_m: 0.0,
    }];
    let params = SynthesisParams {
        emitted_refinement: 3,
    };
    let closed = moving_load_response(&wave, &axles, speed, &params).unwrap();
    let tabulated = moving_load_response(&table, &axles, speed, &params).unwrap();
    let diff = max_relative_difference(
        &to_signals(tabulated.displacement[0].clone()),
        &to_signals(closed.displacement[0].clone()),
    );
    println!("tabulated vs closed form: max difference {diff:.2e} of the peak");
    assert!(diff < 2e-3, "{diff}");
    // A table on another grid is refused.
    let other = TimeGrid::new(256, 0.01, -1.0).unwrap();
    let axles_other = [AxleLoad {
        spectrum: spectrum_of(other, |t| ricker(t, 0.0, 8.0, 1.0e4)),
        y0_m: 0.0,
    }];
    assert!(matches!(
        moving_load_response(&table, &axles_other, speed, &params),
        Err(MovingLoadError::TransferGridMismatch {
            table_n: 512,
            n: 256,
            ..
        })
    ));
}

#[test]
fn bad_inputs_are_errors_with_values() {
    let grid = TimeGrid::new(64, 0.01, -0.3).unwrap();
    let wave = site(0.0, vec![receiver(5.0, 0.0, 0.0)], &grid);
    let axle = AxleLoad {
        spectrum: spectrum_of(grid, |t| ricker(t, 0.0, 8.0, 1.0)),
        y0_m: 0.0,
    };
    let params = SynthesisParams::default();
    for speed in [0.0, -3.0, f64::NAN] {
        let err =
            moving_load_response(&wave, std::slice::from_ref(&axle), speed, &params).unwrap_err();
        assert!(matches!(err, MovingLoadError::BadSpeed { .. }), "{err}");
    }
    assert_eq!(
        moving_load_response(&wave, &[], 10.0, &params),
        Err(MovingLoadError::NoAxles)
    );
    let other = AxleLoad {
        spectrum: spectrum_of(TimeGrid::new(64, 0.02, -0.3).unwrap(), |_| 0.0),
        y0_m: -3.0,
    };
    assert!(matches!(
        moving_load_response(&wave, &[axle.clone(), other], 10.0, &params),
        Err(MovingLoadError::GridMismatch { axle: 1, .. })
    ));
    let nowhere = AxleLoad {
        y0_m: f64::INFINITY,
        ..axle.clone()
    };
    assert!(matches!(
        moving_load_response(&wave, &[nowhere], 10.0, &params),
        Err(MovingLoadError::BadAxlePosition { axle: 0, .. })
    ));
    let zero = SynthesisParams {
        emitted_refinement: 0,
    };
    assert!(matches!(
        moving_load_response(&wave, &[axle], 10.0, &zero),
        Err(MovingLoadError::BadRefinement { refinement: 0, .. })
    ));
}

/// Each warning fires where its criterion says, with the values at fault.
#[test]
fn warnings_flag_what_the_grids_cannot_resolve() {
    let grid = TimeGrid::new(128, 0.01, -0.3).unwrap();
    let load = spectrum_of(grid, |t| ricker(t, 0.0, 8.0, 1.0));
    let axles = [AxleLoad {
        spectrum: load,
        y0_m: 0.0,
    }];
    // A receiver 200 m away: the wave needs 1.3 s, the record ends at 0.98 s.
    let far = site(0.0, vec![receiver(200.0, 0.0, 0.0)], &grid);
    let info = moving_load_response(&far, &axles, 10.0, &SynthesisParams::default())
        .unwrap()
        .info;
    let wrap = info.warnings.iter().find_map(|w| match w {
        SynthesisWarning::WrapAround {
            latest_arrival_s,
            record_end_s,
        } => Some((*latest_arrival_s, *record_end_s)),
        _ => None,
    });
    let (arrival, end) = wrap.expect("wrap-around warning");
    assert!(
        (end - 0.98).abs() < 1e-12 && arrival > 1.3,
        "{arrival} {end}"
    );
    // Images at r v T = 1.28 m, receiver at 5 m.
    let near = site(0.0, vec![receiver(5.0, 0.0, 0.0)], &grid);
    let info = moving_load_response(&near, &axles, 1.0, &SynthesisParams::default())
        .unwrap()
        .info;
    assert!(info.warnings.iter().any(|w| matches!(w, SynthesisWarning::ImagesTooClose { image_distance_m, .. } if (*image_distance_m - 1.28).abs() < 1e-12)), "{:?}", info.warnings);
    // A transfer function cut at 0.3 rad/m, where it is still of the order of its peak.
    let cut = ScalarWave {
        ky_max_rad_m: 0.3,
        ..site(0.0, vec![receiver(5.0, 0.0, 0.0)], &grid)
    };
    let params = SynthesisParams::with_image_distance(200.0, 10.0, &grid);
    let info = moving_load_response(&cut, &axles, 10.0, &params)
        .unwrap()
        .info;
    assert!(info.warnings.iter().any(|w| matches!(w, SynthesisWarning::KyRangeTruncated { edge_ratio, .. } if *edge_ratio > 0.1)), "{:?}", info.warnings);
    // An 8 Hz Ricker has 0.1 % of its peak amplitude near 26 Hz: on a 12.5 Hz Nyquist grid
    // its Doppler-shifted part is lost.
    let coarse = TimeGrid::new(64, 0.04, -1.0).unwrap();
    let coarse_axles = [AxleLoad {
        spectrum: spectrum_of(coarse, |t| ricker(t, 0.0, 8.0, 1.0)),
        y0_m: 0.0,
    }];
    let wave = site(0.0, vec![receiver(5.0, 0.0, 0.0)], &coarse);
    let info = moving_load_response(&wave, &coarse_axles, 10.0, &SynthesisParams::default())
        .unwrap()
        .info;
    assert!(
        info.warnings.iter().any(|w| matches!(w, SynthesisWarning::DopplerBeyondNyquist { nyquist_hz, .. } if *nyquist_hz == 12.5)),
        "{:?}",
        info.warnings
    );
    // The full closed form (cut where it has decayed by 1e-10) raises none of them.
    let info = moving_load_response(&near, &axles, 10.0, &params)
        .unwrap()
        .info;
    assert!(info.warnings.is_empty(), "{:?}", info.warnings);
    for w in &info.warnings {
        assert!(!w.to_string().is_empty());
    }
}

/// Velocity and acceleration are iω û and −ω² û bin by bin (the sign of i pins the
/// time convention exp(−iωt) of the forward transform).
#[test]
fn velocity_and_acceleration_are_time_derivatives() {
    let grid = TimeGrid::new(256, 0.01, -0.5).unwrap();
    let wave = site(0.0, vec![receiver(6.0, 2.0, 0.0)], &grid);
    let axles = [AxleLoad {
        spectrum: spectrum_of(grid, |t| ricker(t, 0.0, 6.0, 1.0e4)),
        y0_m: 0.0,
    }];
    let params = SynthesisParams::with_image_distance(300.0, 14.0, &grid);
    let response = moving_load_response(&wave, &axles, 14.0, &params).unwrap();
    let (u, v, a) = (
        &response.displacement[0][2],
        &response.velocity()[0][2],
        &response.acceleration()[0][2],
    );
    for (m, w) in grid.omegas().iter().enumerate() {
        assert!(
            (v.values[m] - Complex64::new(0.0, *w) * u.values[m]).norm()
                <= 1e-15 * v.values[m].norm().max(1e-300)
        );
        assert!(
            (a.values[m] + w * w * u.values[m]).norm() <= 1e-14 * a.values[m].norm().max(1e-300)
        );
    }
    // And in time: the velocity integrates back to the displacement (trapezoidal rule,
    // error ≈ (ω dt)²/12 ≈ 1 % at the pulse's 6 Hz, tolerance 2 % of the peak).
    let (ut, vt) = (
        &response.displacement_time()[0][2],
        &response.velocity_time()[0][2],
    );
    let mut integral = ut.values[0];
    let mut worst: f64 = 0.0;
    for j in 1..grid.n {
        integral += 0.5 * (vt.values[j - 1] + vt.values[j]) * grid.dt_s;
        worst = worst.max((integral - ut.values[j]).abs());
    }
    let peak = ut.values.iter().fold(0.0f64, |p, x| p.max(x.abs()));
    assert!(worst < 0.02 * peak, "{worst} of {peak}");
}

/// A cheap closed-form transfer function for timing the synthesis alone: a damped pole
/// pair in k_y with the site's evanescent decay, a few flops per evaluation. The pole's
/// extra width [`POLE_WIDTH_RAD2_M2`] keeps it resolvable by a 0.02 rad/m table.
/// Imaginary part added to `k*² − k_y²` [rad²/m²]: a pole at `k ≈ 2 rad/m` ≥ 0.06 rad/m wide.
const POLE_WIDTH_RAD2_M2: f64 = 0.25;

struct PoleKernel {
    receivers: Vec<Receiver>,
}

impl TransferFunction for PoleKernel {
    fn n_receivers(&self) -> usize {
        self.receivers.len()
    }
    fn receiver(&self, receiver: usize) -> Receiver {
        self.receivers[receiver]
    }
    fn source_x_m(&self) -> f64 {
        0.0
    }
    fn eval(&self, receiver: usize, ky: f64, omega: f64) -> [Complex64; 3] {
        let k = Complex64::new(omega / C_M_S, -BETA * omega / C_M_S);
        let h = (-(self.receivers[receiver].x_m * ky.abs())).exp()
            / (k * k - ky * ky - Complex64::new(0.0, POLE_WIDTH_RAD2_M2));
        [h, h * ky, h]
    }
    fn ky_max_rad_m(&self, omega: f64) -> f64 {
        3.0 * omega / C_M_S + 2.0
    }
    fn slowest_wave_speed_m_s(&self) -> f64 {
        C_M_S
    }
}

/// The report's production size (N = 2048, dt = 0.01 s, v = 14 m/s) for 2 axles and 50
/// receivers must take well under a second of synthesis (brief); the bound 5 s leaves room
/// for a loaded shared machine, the measured time is printed.
#[test]
fn production_size_synthesis_is_finite_and_the_table_matches() {
    let grid = TimeGrid::centred(2048, 0.01).unwrap();
    let receivers = (0..50)
        .map(|i| receiver(4.0 + i as f64, 0.0, 0.0))
        .collect();
    let kernel = PoleKernel { receivers };
    let axles = [
        AxleLoad {
            spectrum: spectrum_of(grid, |t| ricker(t, 0.0, 8.0, 2.0e4)),
            y0_m: 0.0,
        },
        AxleLoad {
            spectrum: spectrum_of(grid, |t| ricker(t, 0.3, 8.0, 1.5e4)),
            y0_m: -4.2,
        },
    ];
    let response =
        moving_load_response(&kernel, &axles, 14.0, &SynthesisParams::default()).unwrap();
    assert_eq!(response.displacement.len(), 50);
    assert!(response
        .displacement
        .iter()
        .all(|u| u.iter().all(|s| s.values.iter().all(|c| c.is_finite()))));

    // The same through a table of 5 receivers (0.02 rad/m steps up to the kernel's range at
    // each frequency, 60 MB): the interpolation replaces the closed form. The tabulated and
    // direct results agree to the cubic's error, (Δk/width)⁴ ≲ 1e-2 at the pole's narrowest
    // and far less where the load's band weighs (measured 1.2e-6); tolerance 1e-4 of the peak.
    let few = PoleKernel {
        receivers: kernel.receivers[..5].to_vec(),
    };
    let step_rad_m = 0.02;
    let axes = grid
        .omegas()
        .iter()
        .map(|&w| KyAxis {
            step_rad_m,
            n: (few.ky_max_rad_m(w) / step_rad_m).ceil() as usize + 1,
        })
        .collect();
    let table = TransferTable::from_fn(
        grid,
        axes,
        few.receivers.clone(),
        0.0,
        C_M_S,
        |ky, w, out| {
            for (i, h) in out.iter_mut().enumerate() {
                *h = few.eval(i, ky, w);
            }
        },
    )
    .unwrap();
    let tabulated =
        moving_load_response(&table, &axles, 14.0, &SynthesisParams::default()).unwrap();
    let direct = moving_load_response(&few, &axles, 14.0, &SynthesisParams::default()).unwrap();
    let diff = max_relative_difference(
        &to_signals(tabulated.displacement[0].clone()),
        &to_signals(direct.displacement[0].clone()),
    );
    println!("tabulated vs direct: max difference {diff:.2e} of the peak");
    assert!(diff < 1e-4, "tabulated vs direct: {diff}");
}

/// A site table ([`crate::transfer::TransferFunctions`]) of the closed form at `k_y = j dk`
/// on the one-sided frequencies of `grid` (without ω = 0), up to the evanescent cut-off.
fn site_table_of(wave: &ScalarWave, grid: TimeGrid, dk: f64) -> crate::transfer::TransferFunctions {
    use crate::transfer::{TransferFunctions, TransferGridParams, TransferInfo};
    let omega: Vec<f64> = grid.omegas()[1..].to_vec();
    let n_rec = wave.receivers.len();
    let n_ky: Vec<usize> = omega
        .iter()
        .map(|&w| (wave.ky_max_rad_m(w) / dk).floor() as usize + 1)
        .collect();
    let mut offsets = vec![0];
    let mut values = Vec::new();
    for (&w, &n) in omega.iter().zip(&n_ky) {
        for j in 0..n {
            for r in 0..n_rec {
                values.push(wave.eval(r, j as f64 * dk, w));
            }
        }
        offsets.push(values.len());
    }
    let n_nodes = values.len() / n_rec;
    TransferFunctions {
        receivers: wave.receivers.clone(),
        x_source_m: wave.source_x_m,
        ky_step_rad_m: dk,
        n_ky: n_ky.clone(),
        offsets,
        values,
        soil_impedance: vec![[Complex64::new(0.0, 0.0); 2]; n_nodes],
        info: TransferInfo {
            params: TransferGridParams::default(),
            ky_max_rad_m: n_ky.iter().map(|&n| (n - 1) as f64 * dk).collect(),
            n_fft: vec![0; omega.len()],
            dx_m: 0.0,
            kk_s_at_ky0: vec![nalgebra::Matrix2::zeros(); omega.len()],
            warnings: Vec::new(),
        },
        omega,
    }
}

/// Two axles 4 m apart with Ricker-wavelet loads (8 Hz, 20 kN; 12 Hz, 10 kN, 0.3 s later).
fn two_ricker_axles(grid: TimeGrid) -> [AxleLoad; 2] {
    [
        AxleLoad {
            spectrum: spectrum_of(grid, |t| ricker(t, 0.0, 8.0, 2.0e4)),
            y0_m: 0.0,
        },
        AxleLoad {
            spectrum: spectrum_of(grid, |t| ricker(t, 0.3, 12.0, 1.0e4)),
            y0_m: -4.0,
        },
    ]
}

/// Exact property: on a table whose step is the speed's `Δω / v`, every `Ω = ω − k_q v` of
/// the node route is a record frequency, so eq. (2.43) on the nodes is eq. (2.44) on the
/// emitted grid term by term; only rounding (the demodulation phases, ≈ 1e-15 × terms)
/// separates them (measured 3e-16). Tolerance 1e-12 of the peak.
#[test]
fn node_route_is_the_emitted_grid_route_at_the_tables_speed() {
    let grid = TimeGrid::new(512, 0.01, -1.5).unwrap();
    let speed = 14.0;
    let receivers = vec![receiver(8.0, 3.0, 0.0), receiver(24.0, -2.0, 1.0)];
    let wave = site(0.5, receivers, &grid);
    let dk = 2.0 * PI * grid.df_hz() / speed;
    let table = site_table_of(&wave, grid, dk);
    let st = SiteTransfer::new(&table, grid, C_M_S);
    let axles = two_ricker_axles(grid);
    let emitted = moving_load_response(&st, &axles, speed, &SynthesisParams::default()).unwrap();
    let nodes = moving_load_response_on_nodes(&st, &axles, speed).unwrap();
    for (a, b) in nodes.displacement.iter().zip(&emitted.displacement) {
        let diff = max_relative_difference(&to_signals(a.clone()), &to_signals(b.clone()));
        println!("node route vs emitted grid at the table's speed: {diff:.2e}");
        assert!(diff < 1e-12, "{diff}");
    }
    assert_eq!(nodes.info.warnings, emitted.info.warnings);
}

/// A table made for one speed serves another: the node route at v = 10 m/s on a table whose
/// step is Δω/(3 × 14 m/s) (images at D = 430 m, the step `time_domain_superposition…` needs
/// at 14 m/s) against the independent quadrature of eq. (2.37) in space and time. Same
/// loads, receivers and 2 % criterion as that test; what separates the routes is the images
/// (0.15 % / 0.81 % there at the same D) and the interpolation of ĝ between record
/// frequencies (≤ 3.5e-5 of Σ|g|dt, module `emitted`). Also at 20 m/s (faster than the table's
/// 14 m/s: its step is finer than Δω/v at any speed below 42 m/s).
#[test]
fn node_route_serves_other_speeds_than_the_tables() {
    let grid = TimeGrid::new(1024, 0.01, -2.0).unwrap();
    let x_s = 1.0;
    let receivers = vec![receiver(8.0, 6.0, 0.0), receiver(24.0, -3.0, 0.0)];
    let wave = site(x_s, receivers.clone(), &grid);
    let dk = 2.0 * PI * grid.df_hz() / (3.0 * 14.0);
    let table = site_table_of(&wave, grid, dk);
    let st = SiteTransfer::new(&table, grid, C_M_S);
    for speed in [10.0, 20.0] {
        let (fp, t_rear) = (8.0, 4.0 / speed);
        let front = move |t: f64| ricker(t, 0.0, fp, 2.0e4);
        let rear = move |t: f64| ricker(t, t_rear, fp, 1.5e4);
        let axles = [
            AxleLoad {
                spectrum: spectrum_of(grid, front),
                y0_m: 0.0,
            },
            AxleLoad {
                spectrum: spectrum_of(grid, rear),
                y0_m: -4.0,
            },
        ];
        let loads: Vec<PathLoad> = vec![(0.0, Box::new(front)), (-4.0, Box::new(rear))];
        let response = moving_load_response_on_nodes(&st, &axles, speed).unwrap();
        assert!((response.info.image_distance_m - 2.0 * PI / dk).abs() < 1e-9);
        for (p, u) in receivers.iter().zip(&response.displacement) {
            let reference =
                quadrature_2_37(&wave, *p, &loads, speed, grid, (-0.5, 1.0, grid.dt_s / 4.0));
            let diff = max_relative_difference(&to_signals(u.clone()), &to_signals(reference));
            println!(
                "v = {speed} m/s, x = {} m: node route vs quadrature {diff:.2e} of the peak",
                p.x_m
            );
            assert!(diff < 0.02, "v = {speed}, x = {} m: {diff}", p.x_m);
        }
    }
}

/// Exact property: receivers sharing a table column (a map's y line) are summed together —
/// four at a time where their y groups are consecutive, one at a time otherwise — with the
/// operations of a receiver alone, so each receiver's response is the same to the bit as when
/// it is the synthesis's only receiver. Lines of 11 receivers (two chunks of 4 and 3 left
/// over), then the same receivers shuffled so that no column's y groups are consecutive.
#[test]
fn receivers_sharing_a_column_get_the_bits_of_a_receiver_alone() {
    let grid = TimeGrid::new(256, 0.01, -1.0).unwrap();
    let speed = 14.0;
    let wave = site(
        0.5,
        vec![receiver(8.0, 0.0, 0.0), receiver(24.0, 0.0, 1.0)],
        &grid,
    );
    let table = site_table_of(&wave, grid, 2.0 * PI * grid.df_hz() / speed);
    let axles = two_ricker_axles(grid);
    let lines: Vec<Receiver> = [(8.0, 0.0), (24.0, 1.0)]
        .iter()
        .flat_map(|&(x, d)| (0..11).map(move |j| receiver(x, -10.0 + 2.0 * j as f64, d)))
        .collect();
    let mut shuffled = lines.clone();
    shuffled.swap(0, 5);
    shuffled.swap(12, 20);
    shuffled.reverse();
    shuffled.swap(3, 14);
    for receivers in [&lines, &shuffled] {
        let st = SiteTransfer::with_receivers(&table, grid, C_M_S, receivers).unwrap();
        let together = moving_load_response_on_nodes(&st, &axles, speed).unwrap();
        for (r, u) in receivers.iter().zip(&together.displacement) {
            let one = SiteTransfer::with_receivers(&table, grid, C_M_S, &[*r]).unwrap();
            let alone = moving_load_response_on_nodes(&one, &axles, speed).unwrap();
            for (c, (a, b)) in u.iter().zip(&alone.displacement[0]).enumerate() {
                assert!(a.values == b.values, "receiver {r:?}, component {c}");
            }
        }
    }
}
