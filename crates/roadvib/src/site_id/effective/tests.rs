//! The modal sum against roadvib's Green's functions (wavenumber integration, all modes and
//! body waves) and its limits.

use super::*;
use crate::soil::{
    axisymmetric_green, rayleigh_velocity_halfspace, Halfspace, Layer, WavenumberGridParams,
};

fn halfspace(cs_m_s: f64, beta: f64) -> SoilProfile {
    SoilProfile::new(
        vec![],
        Base::Halfspace(Halfspace {
            density_kg_m3: 1800.0,
            cs_m_s,
            cp_m_s: 2.0 * cs_m_s,
            beta_s: beta,
            beta_p: beta,
        }),
    )
    .unwrap()
}

/// A 5 m layer (C_s = 150 m/s) on a half-space (300 m/s), uniform damping β: the report's
/// §3.5.7 case (c).
pub(crate) fn layer_on_halfspace(beta: f64) -> SoilProfile {
    SoilProfile::new(
        vec![Layer {
            thickness_m: 5.0,
            density_kg_m3: 1800.0,
            cs_m_s: 150.0,
            cp_m_s: 300.0,
            beta_s: beta,
            beta_p: beta,
        }],
        Base::Halfspace(Halfspace {
            density_kg_m3: 1800.0,
            cs_m_s: 300.0,
            cp_m_s: 600.0,
            beta_s: beta,
            beta_p: beta,
        }),
    )
    .unwrap()
}

/// On a half-space the modal sum is the Rayleigh pole alone. Far from the source (r ≥ 10 λ)
/// it must match the full Green's function, whose body waves decay as r⁻² against the
/// surface wave's r^(−1/2): (λ/r)^(3/2) ≤ 3 % at 10 λ, 1 % at 20 λ. Amplitude and phase
/// are compared (|Δu|/|u|).
#[test]
fn halfspace_modal_sum_is_the_far_field_of_the_green_function() {
    let soil = halfspace(150.0, 0.01);
    let modes = RayleighModes::new(&soil).unwrap();
    let kernel_elastic =
        LayeredKernel::new(&soil.with_uniform_damping(0.0).unwrap(), 0.0, 0.0).unwrap();
    let damped = LayeredKernel::new(&soil, 0.0, 0.0).unwrap();
    let f_hz = 25.0;
    let lambda = rayleigh_velocity_halfspace(150.0, 300.0) / f_hz;
    let r_m = [10.0 * lambda, 20.0 * lambda];
    let g = axisymmetric_green(&damped, &r_m, &[f_hz], &WavenumberGridParams::default()).unwrap();
    let terms = modal_terms(&soil, &kernel_elastic, &modes, f_hz, &[]);
    assert_eq!(terms.wavenumber_rad_m.len(), 1);
    for (j, (&r, bound)) in r_m.iter().zip([0.04, 0.015]).enumerate() {
        let (full, modal) = (g.uz[0][j], terms.uz(r));
        let error = (modal - full).norm() / full.norm();
        assert!(error < bound, "r = {r:.1} m: |Δu|/|u| = {error:.4}");
    }
}

/// On a half-space the effective velocity of a receiver pair is C_R to the near-field
/// bias of H₀⁽²⁾: within 1 % for λ ≤ 2 d with r₁ = d (common mid-point), more beyond.
#[test]
fn halfspace_effective_velocity_is_the_rayleigh_velocity_for_short_waves() {
    let soil = halfspace(150.0, 0.0);
    let modes = RayleighModes::new(&soil).unwrap();
    let cr = rayleigh_velocity_halfspace(150.0, 300.0);
    let setup = TwoReceiverSetup::new(4.0, 8.0).unwrap();
    // λ = 2d = 8 m at f = c_R / 8 m; λ = d/2 at 4 c_R/d.
    let f: Vec<f64> = [cr / 8.0, cr / 6.0, cr / 4.0, cr / 2.0].to_vec();
    let points: Vec<(f64, f64)> = f.iter().map(|&f| (f, cr)).collect();
    let c = effective_velocities(&soil, &modes, &points, &[setup]).unwrap();
    for (c, f) in c.iter().zip(&f) {
        let c = c.unwrap();
        assert!((c / cr - 1.0).abs() < 0.01, "{f} Hz: {c} vs {cr}");
    }
    // at λ = 6 d the bias exceeds 1 %: the reason for the wavelength filter
    let long =
        effective_velocities(&soil, &modes, &[(cr / 24.0, cr)], &[setup]).unwrap()[0].unwrap();
    assert!((long / cr - 1.0).abs() > 0.01, "{long} vs {cr}");
}

/// Where only the fundamental mode exists (low frequency on the layer over a half-space),
/// the effective velocity of widely spaced receivers is the fundamental mode's phase
/// velocity, up to the H₀ bias ≤ 1/(8 k r₁) relative.
#[test]
fn one_mode_gives_its_own_phase_velocity() {
    let soil = layer_on_halfspace(0.0);
    let modes = RayleighModes::new(&soil).unwrap();
    let f_hz = 8.0;
    assert_eq!(modes.mode_count(f_hz), 1);
    let c0 = modes.phase_velocity(f_hz, 0, None).unwrap();
    let setup = TwoReceiverSetup::new(30.0, 60.0).unwrap();
    let c = effective_velocities(&soil, &modes, &[(f_hz, c0)], &[setup]).unwrap()[0].unwrap();
    let bias = 1.0 / (8.0 * (2.0 * PI * f_hz / c0) * 30.0);
    assert!(
        (c / c0 - 1.0).abs() < bias,
        "{c} vs {c0} (bias bound {bias:e})"
    );
}
