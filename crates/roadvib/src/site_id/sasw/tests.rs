use super::*;
use rustfft::FftPlanner;

/// disba's fundamental-mode curve of the two-layer profile (1.5 m at 120 m/s, 3 m at 200 m/s
/// over 350 m/s; `tests/data/inversion_targets.csv`), 4–80 Hz.
fn disba_two_layers() -> Vec<(f64, f64)> {
    include_str!("../../../tests/data/inversion_targets.csv")
        .lines()
        .filter(|l| l.starts_with("two_layers,"))
        .map(|l| {
            let v: Vec<f64> = l.split(',').skip(1).map(|x| x.parse().unwrap()).collect();
            (v[0], v[1])
        })
        .collect()
}

/// `c(f)` by linear interpolation of `table`, constant beyond its ends.
fn phase_velocity(table: &[(f64, f64)], f: f64) -> f64 {
    if f <= table[0].0 {
        return table[0].1;
    }
    for w in table.windows(2) {
        if f <= w[1].0 {
            let s = (f - w[0].0) / (w[1].0 - w[0].0);
            return w[0].1 + s * (w[1].1 - w[0].1);
        }
    }
    table[table.len() - 1].1
}

const RATE_HZ: f64 = 1000.0;
const N: usize = 4096;

/// The record at distance `x` of a wave field whose every frequency travels at `c(f)` of
/// `table`: `u(x, ω) = W(ω) exp(−i ω x / c(ω))` with a flat source spectrum up to 100 Hz,
/// plus `noise(m)` added to bin `m` (for the coherence test), transformed back.
fn record(table: &[(f64, f64)], x: f64, noise: impl Fn(usize) -> Complex64) -> Vec<f64> {
    let mut spectrum = vec![Complex64::new(0.0, 0.0); N];
    for m in 1..N / 2 {
        let f = m as f64 * RATE_HZ / N as f64;
        if f > 100.0 {
            break;
        }
        let phase = -2.0 * PI * f * x / phase_velocity(table, f);
        spectrum[m] = Complex64::from_polar(1.0, phase) + noise(m);
        spectrum[N - m] = spectrum[m].conj();
    }
    let ifft = FftPlanner::new().plan_fft_inverse(N);
    ifft.process(&mut spectrum);
    spectrum.iter().map(|c| c.re / N as f64).collect()
}

fn setup(table: &[(f64, f64)], x1: f64, d: f64) -> Setup {
    Setup {
        spacing_m: d,
        impacts: vec![(
            record(table, x1, |_| Complex64::new(0.0, 0.0)),
            record(table, x1 + d, |_| Complex64::new(0.0, 0.0)),
        )],
        sample_rate_hz: RATE_HZ,
    }
}

/// Receiver pairs at d = 1, 2, 4, 8 m (the near one at d, as in the report's set-ups): the
/// phase velocity of every kept point is the one the records were made with (to 1e-9: the
/// unwrapped phase is exact), every kept wavelength is within d/2 … 3d, and together the
/// set-ups cover 11.5 Hz (λ = 3 × 8 m at c ≈ 275 m/s) to the source's 100 Hz.
#[test]
fn the_phase_velocity_of_the_records_comes_back() {
    let table = disba_two_layers();
    let params = SaswParams::default();
    let mut all = Vec::new();
    for (i, d) in [1.0, 2.0, 4.0, 8.0].into_iter().enumerate() {
        let points = setup_points(&setup(&table, d, d), i, &params).unwrap();
        assert!(points.len() > 10, "d = {d}: {} points", points.len());
        for p in &points {
            let want = phase_velocity(&table, p.frequency_hz);
            assert!(
                (p.c_phase_m_s / want - 1.0).abs() < 1e-9,
                "d = {d}: {p:?} vs {want}"
            );
            let wavelength = p.c_phase_m_s / p.frequency_hz;
            assert!(wavelength >= d / 2.0 && wavelength <= 3.0 * d, "{p:?}");
            assert!((p.coherence - 1.0).abs() < 1e-12, "{p:?}");
        }
        all.extend(points);
    }
    let f_min = all
        .iter()
        .map(|p| p.frequency_hz)
        .fold(f64::INFINITY, f64::min);
    let f_max = all.iter().map(|p| p.frequency_hz).fold(0.0, f64::max);
    assert!(f_min < 12.0 && f_max > 99.0, "{f_min} … {f_max}");
    // The combined curve: per 1/12-octave bin the mean of the set-ups' points, within 1 % of
    // the curve at the bin's mean frequency (the curve's own variation within a bin).
    let curve = combined_curve(&all, &params).unwrap();
    for p in curve.points() {
        let want = phase_velocity(&table, p.frequency_hz);
        assert!((p.c_phase_m_s / want - 1.0).abs() < 0.01, "{p:?} vs {want}");
        assert!(p.sigma_m_s.unwrap() < 0.05 * p.c_phase_m_s, "{p:?}");
    }
}

/// Four impacts whose far records carry, above 50 Hz, a disturbance of random phase 3 times
/// the signal: γ² falls there (to ≈ 0.1 … 0.4) and no point above 50 Hz is kept; below,
/// γ² = 1 and the points stay.
#[test]
fn incoherent_frequencies_are_masked() {
    let table = disba_two_layers();
    let mut state = 7_u64;
    let mut random_phase = move || {
        state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        2.0 * PI * ((state >> 11) as f64 / (1u64 << 53) as f64)
    };
    let impacts = (0..4)
        .map(|_| {
            let phases: Vec<f64> = (0..N / 2).map(|_| random_phase()).collect();
            let noise = |m: usize| {
                if m as f64 * RATE_HZ / N as f64 > 50.0 {
                    Complex64::from_polar(3.0, phases[m])
                } else {
                    Complex64::new(0.0, 0.0)
                }
            };
            (
                record(&table, 4.0, |_| Complex64::new(0.0, 0.0)),
                record(&table, 8.0, noise),
            )
        })
        .collect();
    let s = Setup {
        spacing_m: 4.0,
        impacts,
        sample_rate_hz: RATE_HZ,
    };
    let points = setup_points(&s, 0, &SaswParams::default()).unwrap();
    assert!(
        points.iter().all(|p| p.frequency_hz <= 50.0),
        "{:?}",
        points.last()
    );
    assert!(points.iter().filter(|p| p.frequency_hz > 20.0).count() > 10);
    let unmasked = SaswParams {
        min_coherence: 0.0,
        ..SaswParams::default()
    };
    let all = setup_points(&s, 0, &unmasked).unwrap();
    assert!(all
        .iter()
        .any(|p| p.frequency_hz > 50.0 && p.coherence < 0.5));
}

/// No impacts, records of different lengths and a filter that keeps nothing are errors.
#[test]
fn bad_setups_are_named() {
    let params = SaswParams::default();
    let empty = Setup {
        spacing_m: 2.0,
        impacts: vec![],
        sample_rate_hz: RATE_HZ,
    };
    assert!(setup_points(&empty, 3, &params)
        .unwrap_err()
        .to_string()
        .contains("set-up 3"));
    let uneven = Setup {
        spacing_m: 2.0,
        impacts: vec![(vec![0.0; 16], vec![0.0; 15])],
        sample_rate_hz: RATE_HZ,
    };
    assert!(setup_points(&uneven, 0, &params).is_err());
    assert!(combined_curve(&[], &params)
        .unwrap_err()
        .to_string()
        .contains("filters"));
}

/// The report's line (§4.4.3: 10 receivers from 2 to 48 m, one impact recorded at all): its
/// 45 pairs give every combined point within 0.5 % of the curve the records were made with
/// (binning averages f and c over 1/12 octave), from 45 points per pair at most; only
/// neighbours give 9 set-ups and fewer points.
#[test]
fn a_line_of_receivers_gives_the_curve_back() {
    let table = disba_two_layers();
    let x = [2.0, 4.0, 6.0, 8.0, 12.0, 16.0, 24.0, 32.0, 40.0, 48.0];
    let impact: Vec<Vec<f64>> = x
        .iter()
        .map(|&xi| record(&table, xi, |_| Complex64::new(0.0, 0.0)))
        .collect();
    let params = SaswParams {
        f_max_hz: 80.0,
        ..SaswParams::default()
    };
    let setups = line_setups(&x, std::slice::from_ref(&impact), RATE_HZ, LinePairs::All).unwrap();
    assert_eq!(setups.len(), 45);
    assert_eq!(setups[44].spacing_m, 8.0);
    let mut points = Vec::new();
    for (i, s) in setups.iter().enumerate() {
        points.extend(setup_points(s, i, &params).unwrap());
    }
    let curve = combined_curve(&points, &params).unwrap();
    for p in curve.points() {
        let want = phase_velocity(&table, p.frequency_hz);
        assert!(
            (p.c_phase_m_s / want - 1.0).abs() < 5e-3,
            "{} Hz: {} vs {want}",
            p.frequency_hz,
            p.c_phase_m_s
        );
    }
    let adjacent = line_setups(&x, &[impact], RATE_HZ, LinePairs::Adjacent).unwrap();
    assert_eq!(adjacent.len(), 9);
    assert!(line_setups(
        &[4.0, 2.0],
        &[vec![vec![0.0; 8]; 2]],
        RATE_HZ,
        LinePairs::All
    )
    .unwrap_err()
    .to_string()
    .starts_with("distances_m[1] = 2"));
}

/// A degree-5 polynomial in ln f is reproduced to 1e-9; on the disba curve with 3 % noise
/// (seeded) the smoothed curve is nearer the truth than the noisy points (RMS error 1.8 %
/// against 3.4 %), the polynomial's bias on the clean curve is 1.4 % RMS (a fifth-order
/// polynomial in ln f does not follow this curve's knee closely: the report's smoother is a
/// crude one; asserted below 2 %), and the points' frequencies and σ are kept.
#[test]
fn the_polynomial_curve_smooths_and_reproduces_polynomials() {
    use rand::{Rng, SeedableRng};
    let poly = |f: f64| {
        let t = f.ln();
        300.0 - 40.0 * t + 3.0 * t * t - 0.2 * t.powi(3) + 0.01 * t.powi(4) - 0.001 * t.powi(5)
    };
    let exact: Vec<DispersionPoint> = (0..30)
        .map(|i| {
            let f = 4.0 * 1.1_f64.powi(i);
            DispersionPoint {
                frequency_hz: f,
                c_phase_m_s: poly(f),
                sigma_m_s: Some(5.0),
                mode: 0,
            }
        })
        .collect();
    let smooth = polynomial_curve(&DispersionCurve::new(exact.clone()).unwrap(), 5).unwrap();
    for (s, e) in smooth.points().iter().zip(&exact) {
        assert!((s.c_phase_m_s - e.c_phase_m_s).abs() < 1e-9 * e.c_phase_m_s);
        assert_eq!((s.frequency_hz, s.sigma_m_s), (e.frequency_hz, e.sigma_m_s));
    }
    let table = disba_two_layers();
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(2);
    let noisy: Vec<DispersionPoint> = table
        .iter()
        .map(|&(f, c)| DispersionPoint {
            frequency_hz: f,
            c_phase_m_s: c * (1.0 + 0.03 * (rng.random::<f64>() * 2.0 - 1.0) * 3f64.sqrt()),
            sigma_m_s: Some(0.03 * c),
            mode: 0,
        })
        .collect();
    let smooth = polynomial_curve(&DispersionCurve::new(noisy.clone()).unwrap(), 5).unwrap();
    let rms = |pts: &[DispersionPoint]| {
        (pts.iter()
            .zip(&table)
            .map(|(p, (_, c))| (p.c_phase_m_s / c - 1.0).powi(2))
            .sum::<f64>()
            / pts.len() as f64)
            .sqrt()
    };
    let (before, after) = (rms(&noisy), rms(smooth.points()));
    // Least squares with p = 6 coefficients through n = 25 points keeps about sqrt(p/n) = 0.49
    // of the noise; the rest is the polynomial's own bias on this curve (measured below).
    let clean: Vec<DispersionPoint> = table
        .iter()
        .map(|&(f, c)| DispersionPoint {
            frequency_hz: f,
            c_phase_m_s: c,
            sigma_m_s: Some(0.03 * c),
            mode: 0,
        })
        .collect();
    let bias = rms(polynomial_curve(&DispersionCurve::new(clean).unwrap(), 5)
        .unwrap()
        .points());
    assert!(bias < 0.02, "{bias}");
    assert!(after < 0.6 * before, "{after} vs {before} (bias {bias})");
    assert!(polynomial_curve(&DispersionCurve::new(exact[..6].to_vec()).unwrap(), 5).is_err());
}

/// Records of a vertical impact at `x1` and `x1 + d` made with the soil's own Green's
/// functions (all modes, body waves and the near field): `u_z(r, f)` times a flat source
/// spectrum to 100 Hz, transformed back (N = 4096 at 1 kHz).
fn green_setup(soil: &crate::soil::SoilProfile, x1: f64, d: f64) -> Setup {
    use crate::soil::{axisymmetric_green, LayeredKernel, WavenumberGridParams};
    let df = RATE_HZ / N as f64;
    let freqs: Vec<f64> = (1..)
        .map(|m| m as f64 * df)
        .take_while(|f| *f <= 100.0)
        .collect();
    let kernel = LayeredKernel::new(soil, 0.0, 0.0).unwrap();
    let g = axisymmetric_green(
        &kernel,
        &[x1, x1 + d],
        &freqs,
        &WavenumberGridParams::default(),
    )
    .unwrap();
    let record = |i: usize| {
        let mut s = vec![Complex64::new(0.0, 0.0); N];
        for m in 0..freqs.len() {
            s[m + 1] = g.uz[m][i];
            s[N - m - 1] = s[m + 1].conj();
        }
        FftPlanner::new().plan_fft_inverse(N).process(&mut s);
        s.iter().map(|c| c.re).collect::<Vec<f64>>()
    };
    Setup {
        spacing_m: d,
        impacts: vec![(record(0), record(1))],
        sample_rate_hz: RATE_HZ,
    }
}

/// On the §3.5.1 half-space (c_s = 150, c_p = 300 m/s, β = 0.025), records from its Green's
/// functions at (d, 2d), d = 2, 4, 8 m:
///
/// - every 8th kept point's phase velocity equals the two-station velocity of the
///   independent reference route ([`crate::soil::reference`], half-space closed form and
///   adaptive quadrature) within 1e-4: the processing adds nothing of its own;
/// - against the Rayleigh velocity c_R the points with λ ≤ 2d are low by up to 4.8 % (at
///   λ ≈ d, the same for every d: a homogeneous half-space scales with λ alone). That is the
///   body waves and near field of the exact solution at r_1 = d, not processing: the
///   reference route gives the same (−3.70 % at d = 2 m, 40 Hz). Within 1.5 % only for
///   λ ≤ 0.7 d; between 2d and 3d the bias grows to 7 % — the reason for the filter.
#[test]
fn green_records_of_a_halfspace_give_the_two_station_velocity() {
    use crate::soil::reference::{reference_green, ReferenceParams};
    let soil = crate::soil::SoilProfile::report_homogeneous();
    let c_r = crate::soil::rayleigh_velocity_halfspace(150.0, 300.0);
    let params = SaswParams {
        f_max_hz: 100.0,
        ..SaswParams::default()
    };
    let (mut within_2d, mut within_07d, mut beyond_2d, mut against_reference) =
        (0.0_f64, 0.0_f64, 0.0_f64, 0.0_f64);
    for d in [2.0, 4.0, 8.0] {
        let points = setup_points(&green_setup(&soil, d, d), 0, &params).unwrap();
        assert!(points.len() > 20, "d = {d}: {} points", points.len());
        for (i, p) in points.iter().enumerate() {
            let error = (p.c_phase_m_s / c_r - 1.0).abs();
            let lambda_per_d = p.c_phase_m_s / p.frequency_hz / d;
            if lambda_per_d <= 2.0 {
                within_2d = within_2d.max(error);
            } else {
                beyond_2d = beyond_2d.max(error);
            }
            if lambda_per_d <= 0.7 {
                within_07d = within_07d.max(error);
            }
            if i % 8 == 0 {
                let omega = Complex64::new(2.0 * PI * p.frequency_hz, 0.0);
                let g = reference_green(
                    &soil,
                    0.0,
                    0.0,
                    &[d, 2.0 * d],
                    omega,
                    &ReferenceParams::default(),
                )
                .unwrap();
                let dphi = unwrap_towards((g.uz[0] * g.uz[1].conj()).arg(), p.phase_rad);
                let c = 2.0 * PI * p.frequency_hz * d / dphi;
                against_reference = against_reference.max((p.c_phase_m_s / c - 1.0).abs());
            }
        }
    }
    assert!(against_reference < 1e-4, "{against_reference}");
    assert!(within_2d > 0.03 && within_2d < 0.055, "λ ≤ 2d: {within_2d}");
    assert!(within_07d < 0.015, "λ ≤ 0.7 d: {within_07d}");
    assert!(beyond_2d > within_2d, "2d < λ ≤ 3d: {beyond_2d}");
}

/// On a soft layer over stiffer soil (2 m at 120 m/s over 250 m/s), records from the Green's
/// functions give the apparent curve that the modal sum of [`crate::site_id::effective`]
/// predicts for the same receivers: within 4 % at every kept point with λ ≤ 2d (measured
/// 3.2 %; 0.5 % for λ < 0.8 d) except at 14–22 Hz, up to 18 % between 2d and 3d. What is
/// left is what the records hold and the normal-mode sum leaves out: the body waves and near
/// field (on the half-space, the test above: 4.8 %) and, at 14–22 Hz, the second mode below
/// its cut-off near 21 Hz (`soil dispersion --modes 2` of this soil: absent at 20 Hz, 248 m/s
/// at 22 Hz), a leaky mode that only the records carry: up to 10.4 % at d = 8 m.
#[test]
fn green_records_of_a_layered_soil_give_the_effective_curve() {
    use crate::site_id::effective::{unwrapped_phases, TwoReceiverSetup};
    use crate::soil::{Base, Halfspace, Layer, RayleighModes, SoilProfile};
    let soil = SoilProfile::new(
        vec![Layer {
            thickness_m: 2.0,
            density_kg_m3: 1800.0,
            cs_m_s: 120.0,
            cp_m_s: 240.0,
            beta_s: 0.02,
            beta_p: 0.02,
        }],
        Base::Halfspace(Halfspace {
            density_kg_m3: 1900.0,
            cs_m_s: 250.0,
            cp_m_s: 500.0,
            beta_s: 0.02,
            beta_p: 0.02,
        }),
    )
    .unwrap();
    let modes = RayleighModes::new(&soil).unwrap();
    let params = SaswParams {
        f_max_hz: 100.0,
        ..SaswParams::default()
    };
    let (mut worst, mut beyond, mut leaky) = (0.0_f64, 0.0_f64, 0.0_f64);
    for d in [2.0, 4.0, 8.0] {
        let points = setup_points(&green_setup(&soil, d, d), 0, &params).unwrap();
        assert!(points.len() > 20, "d = {d}: {} points", points.len());
        let freqs: Vec<f64> = points.iter().map(|p| p.frequency_hz).collect();
        let setup = TwoReceiverSetup::new(d, 2.0 * d).unwrap();
        let phases = unwrapped_phases(&soil, &modes, &freqs, &[setup]).unwrap();
        for (p, dphi) in points.iter().zip(&phases[0]) {
            let c_eff = 2.0 * PI * p.frequency_hz * d / dphi;
            let error = (p.c_phase_m_s / c_eff - 1.0).abs();
            let near_cut_off = (14.0..=22.0).contains(&p.frequency_hz);
            if p.c_phase_m_s / p.frequency_hz > 2.0 * d {
                beyond = beyond.max(error);
            } else if near_cut_off {
                leaky = leaky.max(error);
            } else {
                worst = worst.max(error);
            }
        }
    }
    assert!(worst < 0.04, "λ ≤ 2d: {worst}");
    assert!(leaky > worst && leaky < 0.12, "14–22 Hz: {leaky}");
    assert!(beyond > worst, "2d < λ ≤ 3d: {beyond}");
}
