//! The damping estimate against amplitudes the estimator's route did not make: the
//! half-space-subtracted adaptive reference of [`crate::soil::reference`] for a layered soil
//! (exact and with noise), and the closed-form far-field Rayleigh wave of a half-space.

use super::*;
use crate::soil::reference::{reference_green, ReferenceParams};
use crate::soil::{rayleigh_velocity_halfspace, Base, Halfspace, Layer};
use num_complex::Complex64;
use rand::SeedableRng;
use std::f64::consts::PI;

/// The ten receivers of the report's soil test (§4.4.3: 2 … 48 m).
const DISTANCES_M: [f64; 10] = [2.0, 4.0, 6.0, 8.0, 12.0, 16.0, 24.0, 32.0, 40.0, 48.0];

/// Two layers over a half-space, every material damped with `beta`.
fn layered(beta: f64) -> SoilProfile {
    let layer = |thickness_m, density_kg_m3, cs_m_s: f64| Layer {
        thickness_m,
        density_kg_m3,
        cs_m_s,
        cp_m_s: 2.0 * cs_m_s,
        beta_s: beta,
        beta_p: beta,
    };
    SoilProfile::new(
        vec![layer(2.0, 1800.0, 140.0), layer(4.0, 1900.0, 220.0)],
        Base::Halfspace(Halfspace {
            density_kg_m3: 2000.0,
            cs_m_s: 350.0,
            cp_m_s: 700.0,
            beta_s: beta,
            beta_p: beta,
        }),
    )
    .unwrap()
}

/// |S(f)| of a Ricker pulse of centre frequency 25 Hz: the unknown source spectrum.
fn source(f: f64) -> f64 {
    let x = (f / 25.0).powi(2);
    x * (-x).exp() + 1e-3
}

fn reference_amplitudes(soil: &SoilProfile, frequencies_hz: &[f64]) -> Vec<Vec<f64>> {
    frequencies_hz
        .iter()
        .map(|&f| {
            let g = reference_green(
                soil,
                0.0,
                0.0,
                &DISTANCES_M,
                Complex64::new(2.0 * PI * f, 0.0),
                &ReferenceParams::default(),
            )
            .unwrap();
            assert!(g.converged);
            g.uz.iter().map(|u| source(f) * u.norm()).collect()
        })
        .collect()
}

/// Exact amplitudes of the independent route: β = 0.03 comes back at every frequency within
/// 1e-3 of itself (the routes agree to ~1e-5 in amplitude, which moves β by far less), and
/// the elastic profile is kept.
#[test]
fn recovers_beta_from_the_reference_route() {
    let truth = 0.03;
    let freqs = [8.0, 15.0, 25.0, 40.0];
    let amps = reference_amplitudes(&layered(truth), &freqs);
    let est = estimate_damping(
        &layered(0.0),
        &DISTANCES_M,
        &freqs,
        &amps,
        &DampingParams::default(),
    )
    .unwrap();
    for p in &est.points {
        assert!(!p.at_bound);
        assert!(
            (p.beta / truth - 1.0).abs() < 1e-3,
            "{} Hz: beta {} (misfit {})",
            p.frequency_hz,
            p.beta,
            p.misfit
        );
        assert!(p.misfit < 1e-3, "{}", p.misfit);
    }
    assert!((est.beta / truth - 1.0).abs() < 1e-3);
    assert_eq!(est.soil, layered(est.beta));
}

/// 5 % lognormal noise on every amplitude (seeded): the mean β is within 4 standard errors
/// of the truth, and the standard error is an honest size (within a factor 4 of the spread
/// the noise alone would give, checked by its ratio to the truth below 10 %).
#[test]
fn noisy_amplitudes_give_beta_within_its_standard_error() {
    let truth = 0.04;
    let freqs = [6.0, 9.0, 12.0, 16.0, 20.0, 25.0, 30.0, 36.0, 42.0, 50.0];
    let mut amps = reference_amplitudes(&layered(truth), &freqs);
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
    for row in &mut amps {
        for a in row.iter_mut() {
            *a *= (0.05 * crate::profile::iso8608::standard_normal_pair(&mut rng).0).exp();
        }
    }
    let est = estimate_damping(
        &layered(0.0),
        &DISTANCES_M,
        &freqs,
        &amps,
        &DampingParams::default(),
    )
    .unwrap();
    assert!(
        (est.beta - truth).abs() < 4.0 * est.beta_std_error,
        "{} ± {}",
        est.beta,
        est.beta_std_error
    );
    assert!(est.beta_std_error / truth < 0.1, "{}", est.beta_std_error);
    assert!(est.beta_std_error > 0.0);
}

/// Far-field Rayleigh waves of a damped half-space, `A(r) = r^{−1/2} e^{−α r}` with
/// `α = −Im(ω / (c_R sqrt(1 + 2iβ)))` (every velocity scales by `sqrt(1 + 2iβ)`), at 40–120 m
/// and 30–50 Hz (r ≥ 8.6 Rayleigh wavelengths): β = 0.025 within 1.5 % (measured 0.6, 0.02,
/// 0.9 %). What is left is the body waves, which the model holds and the closed form does
/// not: at the surface they decay as r^−2 against the Rayleigh wave's r^−1/2 but are damped
/// less (the P wave's e^{−β k_p r} with k_p ≈ k_R / 2), so they stay at 1–3 % of the
/// amplitudes (the misfit m); at 16–64 m and 25–40 Hz the same check gives 1–6 %.
#[test]
fn recovers_beta_of_the_closed_form_rayleigh_wave() {
    let truth = 0.025;
    let (cs, cp) = (150.0, 300.0);
    let c_r = rayleigh_velocity_halfspace(cs, cp);
    let r_m: [f64; 9] = [40.0, 50.0, 60.0, 70.0, 80.0, 90.0, 100.0, 110.0, 120.0];
    let freqs = [30.0, 40.0, 50.0];
    let amps: Vec<Vec<f64>> = freqs
        .iter()
        .map(|&f| {
            let k =
                Complex64::new(2.0 * PI * f, 0.0) / (c_r * Complex64::new(1.0, 2.0 * truth).sqrt());
            let alpha = -k.im;
            r_m.iter()
                .map(|&r| source(f) * r.powf(-0.5) * (-alpha * r).exp())
                .collect()
        })
        .collect();
    let soil = SoilProfile::new(
        vec![],
        Base::Halfspace(Halfspace {
            density_kg_m3: 1800.0,
            cs_m_s: cs,
            cp_m_s: cp,
            beta_s: 0.0,
            beta_p: 0.0,
        }),
    )
    .unwrap();
    let est = estimate_damping(&soil, &r_m, &freqs, &amps, &DampingParams::default()).unwrap();
    for p in &est.points {
        assert!(
            (p.beta / truth - 1.0).abs() < 0.015,
            "{} Hz: {}",
            p.frequency_hz,
            p.beta
        );
    }
}

#[test]
fn bad_requests_are_named() {
    let soil = layered(0.0);
    let e = estimate_damping(
        &soil,
        &[2.0, 4.0],
        &[10.0],
        &[vec![1.0, 0.5]],
        &DampingParams::default(),
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("receivers: 2 given, at least 3"), "{e}");
    let bad = DampingParams {
        beta_max: 0.6,
        ..DampingParams::default()
    };
    let e = estimate_damping(&soil, &DISTANCES_M, &[10.0], &[vec![1.0; 10]], &bad)
        .unwrap_err()
        .to_string();
    assert!(e.starts_with("beta_max = 0.6"), "{e}");
    let e = estimate_damping(
        &soil,
        &DISTANCES_M,
        &[10.0],
        &[vec![0.0; 10]],
        &DampingParams::default(),
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("positive amplitude"), "{e}");
}
