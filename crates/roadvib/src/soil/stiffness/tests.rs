//! Checks of the stiffness-matrix kernel against closed forms and exact properties.

use super::*;
use crate::soil::{Halfspace, Layer};
use std::f64::consts::PI;

/// The material of the report's §3.5 half-space (ν = 1/3).
fn report_material(beta: f64) -> Halfspace {
    Halfspace {
        density_kg_m3: 1800.0,
        cs_m_s: 150.0,
        cp_m_s: 300.0,
        beta_s: beta,
        beta_p: beta,
    }
}

fn as_layer(m: &Halfspace, thickness_m: f64) -> Layer {
    Layer {
        thickness_m,
        density_kg_m3: m.density_kg_m3,
        cs_m_s: m.cs_m_s,
        cp_m_s: m.cp_m_s,
        beta_s: m.beta_s,
        beta_p: m.beta_p,
    }
}

fn halfspace(m: Halfspace) -> SoilProfile {
    SoilProfile::new(vec![], Base::Halfspace(m)).unwrap()
}

fn rel(a: Complex64, b: Complex64) -> f64 {
    (a - b).norm() / b.norm()
}

/// `C_R / C_s = sqrt(ξ)` for ν = 1/3, ξ the root in (0, 1) of the Rayleigh cubic
/// `ξ³ − 8ξ² + 20ξ − 12 = 0` (`C_s²/C_p² = 1/4`), by bisection to full precision.
fn rayleigh_ratio_nu_one_third() -> f64 {
    let cubic = |xi: f64| ((xi - 8.0) * xi + 20.0) * xi - 12.0;
    let (mut lo, mut hi) = (0.5, 1.0);
    for _ in 0..100 {
        let mid = 0.5 * (lo + hi);
        if cubic(mid) < 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    (0.5 * (lo + hi)).sqrt()
}

/// Lamb's surface Green's function of a homogeneous half-space for an upward unit force,
/// in the convention of [`crate::soil::kernel`]:
///
/// ```text
/// F(k) = (2k² − k_s²)² − 4 k² ν_p ν_s                      (Rayleigh function)
/// G_z = −k_s² ν_p / (μ* F)
/// G_r = −k (2k² − k_s² − 2 ν_p ν_s) / (μ* F)
/// ```
///
/// Derived by hand from the potentials `φ = A exp(ν_p z)`, `ψ = B exp(ν_s z)` with
/// `σ_zz(0) = 1`, `σ_xz(0) = 0`; the static limit gives Boussinesq–Cerruti (test below).
fn lamb_surface(m: &Halfspace, k: f64, omega: Complex64) -> (Complex64, Complex64) {
    let w = Medium::new(&m.material()).waves(omega);
    let k2 = Complex64::from(k * k);
    let nu_p = radiating_sqrt(k2 - w.kp2);
    let nu_s = radiating_sqrt(k2 - w.ks2);
    let c = k2 * 2.0 - w.ks2;
    let f = c * c - k2 * nu_p * nu_s * 4.0;
    let gz = -w.ks2 * nu_p / (w.mu * f);
    let gr = -(c - nu_p * nu_s * 2.0) * k / (w.mu * f);
    (gz, gr)
}

#[test]
fn layer_matrices_are_symmetric() {
    // Exact property (reciprocity): K_tt, K_bb symmetric; with K_bt = K_tbᵀ the 4×4 is.
    let medium = Medium::new(&report_material(0.05).material());
    for (k, f_hz, h) in [
        (0.3, 10.0, 2.0),
        (5.0, 40.0, 0.5),
        (0.0, 25.0, 3.0),
        (1.2, 1.0, 8.0),
    ] {
        let omega = Complex64::new(2.0 * PI * f_hz, -0.3);
        let kl = layer_stiffness(&medium, h, k, omega);
        for b in [kl.tt, kl.bb] {
            let scale = b.0[0][0].norm() + b.0[1][1].norm();
            // rounding of a few dozen operations on O(scale) numbers, amplified by the
            // conditioning (k/k_s)² ≈ 10 of the class matrices at k = 5, 40 Hz
            assert!((b.0[0][1] - b.0[1][0]).norm() < 1e-12 * scale, "{b:?}");
        }
    }
}

/// (a) ω → 0 at the surface of a half-space: Boussinesq–Cerruti for an upward force.
///
/// The static surface displacements of an upward point force `F` are
/// `u_z = (1 − ν) F / (2π μ r)` (up) and `u_r = (1 − 2ν) F / (4π μ r)` (outward), whose
/// Hankel transforms (`∫₀^∞ J_n(kr) dk = 1/k`, n = 0, 1) with the contract's `1/2π` give
/// `G_z = (1 − ν)/(μ k)` and `G_r = (1 − 2ν)/(2 μ k)`.
#[test]
fn static_limit_is_boussinesq_cerruti() {
    for (cs, cp) in [(150.0, 300.0), (234.0, 984.0), (100.0, 173.3)] {
        let m = Halfspace {
            density_kg_m3: 1900.0,
            cs_m_s: cs,
            cp_m_s: cp,
            beta_s: 0.0,
            beta_p: 0.0,
        };
        let nu = m.poisson_ratio();
        let mu = m.shear_modulus_pa();
        let kernel = LayeredKernel::new(&halfspace(m), 0.0, 0.0).unwrap();
        for k in [0.01, 1.0, 30.0] {
            // ω/(k C_s) = 1e-4: the dynamic correction is O(1e-8) relative.
            let omega = Complex64::from(1e-4 * k * cs);
            let g = kernel.vertical_force(k, omega);
            let gz = (1.0 - nu) / (mu * k);
            let gr = (1.0 - 2.0 * nu) / (2.0 * mu * k);
            assert!(rel(g.uz, gz.into()) < 1e-6, "G_z {} vs {gz}", g.uz);
            assert!(rel(g.ur, gr.into()) < 1e-6, "G_r {} vs {gr}", g.ur);
        }
    }
}

/// (c) The stiffness result equals Lamb's closed form at the surface of a damped
/// half-space, with and without the half-space cut into layers of its own material.
#[test]
fn surface_response_matches_lamb_closed_form() {
    let m = report_material(0.025);
    let cut = SoilProfile::new(
        vec![as_layer(&m, 0.7), as_layer(&m, 2.0), as_layer(&m, 4.5)],
        Base::Halfspace(m),
    )
    .unwrap();
    let kernels = [
        LayeredKernel::new(&halfspace(m), 0.0, 0.0).unwrap(),
        LayeredKernel::new(&cut, 0.0, 0.0).unwrap(),
    ];
    let mut checked = 0;
    for f_hz in [0.5, 5.0, 20.0, 80.0] {
        for eta in [0.0, 2.0] {
            let omega = Complex64::new(2.0 * PI * f_hz, -eta);
            let ks = omega.re / m.cs_m_s;
            // below k_p, between k_p and k_s, around the Rayleigh pole, evanescent
            for ratio in [0.0, 0.2, 0.7, 0.99, 1.05, 1.07, 1.2, 2.0, 5.0] {
                let k = ratio * ks;
                let (gz, gr) = lamb_surface(&m, k, omega);
                for kernel in &kernels {
                    let g = kernel.vertical_force(k, omega);
                    // Both sides: O(10) operations, plus ε (k/k_s)² ≤ 25 ε cancellation.
                    assert!(
                        rel(g.uz, gz) < 1e-10,
                        "f {f_hz} k/ks {ratio}: {} vs {gz}",
                        g.uz
                    );
                    if k > 0.0 {
                        assert!(
                            rel(g.ur, gr) < 1e-10,
                            "f {f_hz} k/ks {ratio}: {} vs {gr}",
                            g.ur
                        );
                    } else {
                        assert_eq!(g.ur.norm(), 0.0); // G_r ~ k: no radial motion at k = 0
                    }
                    checked += 1;
                }
            }
        }
    }
    assert_eq!(checked, 4 * 2 * 9 * 2);
}

/// (b) n identical layers on the same half-space are the half-space, also for buried
/// sources and receivers and around the Rayleigh pole.
#[test]
fn identical_layers_reproduce_the_halfspace() {
    let m = report_material(0.025);
    let layers = [0.46, 0.67, 1.35, 5.72].map(|h| as_layer(&m, h)).to_vec();
    let cut = SoilProfile::new(layers, Base::Halfspace(m)).unwrap();
    let cr = rayleigh_ratio_nu_one_third() * m.cs_m_s;
    for (source_m, receiver_m) in [(0.0, 0.0), (0.0, 3.0), (1.13, 0.0), (2.0, 11.0), (9.0, 9.0)] {
        let whole = LayeredKernel::new(&halfspace(m), source_m, receiver_m).unwrap();
        let split = LayeredKernel::new(&cut, source_m, receiver_m).unwrap();
        for f_hz in [1.0, 12.0, 45.0] {
            let omega = Complex64::from(2.0 * PI * f_hz);
            let kr = omega.re / cr;
            for k in [
                0.0,
                0.3 * kr,
                0.999 * kr,
                kr,
                1.001 * kr,
                1.5 * kr,
                4.0 * kr,
            ] {
                let (a, b) = (
                    whole.vertical_force(k, omega),
                    split.vertical_force(k, omega),
                );
                // Both are exact solutions of one problem; only rounding differs. The scale
                // is the larger component (G_r vanishes at k = 0).
                let scale = a.uz.norm().max(a.ur.norm());
                assert!(
                    (a.uz - b.uz).norm() < 1e-8 * scale,
                    "{source_m} {receiver_m} {k}"
                );
                assert!(
                    (a.ur - b.ur).norm() < 1e-8 * scale,
                    "{source_m} {receiver_m} {k}"
                );
            }
        }
    }
}

/// (d) Large `k h` and high frequency: finite values, and at `k ≫ k_s` the surface response
/// tends to the static Boussinesq value of the top layer with complex moduli.
#[test]
fn large_kh_and_high_frequency_stay_finite() {
    let soil = SoilProfile::report_table_4_7();
    let top = soil.layers()[0];
    let h_min = soil
        .layers()
        .iter()
        .map(|l| l.thickness_m)
        .fold(f64::INFINITY, f64::min);
    for (source_m, receiver_m) in [(0.0, 0.0), (0.0, 3.0), (0.46, 20.0)] {
        let kernel = LayeredKernel::new(&soil, source_m, receiver_m).unwrap();
        for f_hz in [0.1, 50.0, 500.0] {
            for eta in [0.0, 5.0] {
                let omega = Complex64::new(2.0 * PI * f_hz, -eta);
                for kh in [1e-3, 1.0, 1e2, 1e3, 1e4] {
                    let g = kernel.vertical_force(kh / h_min, omega);
                    assert!(
                        g.uz.is_finite() && g.ur.is_finite(),
                        "{f_hz} Hz, kh {kh}: {g:?}"
                    );
                }
            }
        }
    }
    let kernel = LayeredKernel::new(&soil, 0.0, 0.0).unwrap();
    let k = 1e4 / top.thickness_m;
    let omega = Complex64::from(2.0 * PI * 500.0);
    let mu = Complex64::new(
        top.shear_modulus_pa(),
        2.0 * top.beta_s * top.shear_modulus_pa(),
    );
    let gz = (1.0 - top.poisson_ratio()) / (mu * k);
    // Dynamic correction O((k_s/k)²) ≈ 2e-6 at k = 2.2e4 rad/m, k_s = 30 rad/m.
    let g = kernel.vertical_force(k, omega);
    assert!(rel(g.uz, gz) < 1e-4, "{} vs {gz}", g.uz);
}

/// (e) Reciprocity: the vertical response at b to a vertical force at a equals the
/// vertical response at a to a vertical force at b (exact property).
#[test]
fn vertical_response_is_reciprocal() {
    let soil = SoilProfile::report_table_4_7();
    for (a, b) in [(0.0, 1.0), (0.46, 5.0), (1.7, 12.0), (3.3, 0.2)] {
        let ab = LayeredKernel::new(&soil, a, b).unwrap();
        let ba = LayeredKernel::new(&soil, b, a).unwrap();
        for f_hz in [2.0, 15.0, 60.0] {
            let omega = Complex64::new(2.0 * PI * f_hz, -1.0);
            for k in [0.0, 0.1, 0.5, 1.0, 3.0, 8.0] {
                let (g1, g2) = (
                    ab.vertical_force(k, omega).uz,
                    ba.vertical_force(k, omega).uz,
                );
                // two eliminations in different orders: rounding only
                // Two eliminations in different orders: rounding, amplified by the near
                // degeneracy of the P and S waves at k ≫ k_s (module doc: ε (k/k_s)²).
                let degeneracy = (k * 468.0 / omega.re).powi(2).max(1.0); // C_s,max = 468 m/s
                assert!(
                    rel(g1, g2) < 1e-12 * degeneracy,
                    "{a} {b} {f_hz} {k}: {g1} vs {g2}"
                );
            }
        }
    }
}

/// At `k = 0` the problem is one-dimensional (a rod with the constrained modulus):
///
/// ```text
/// half-space, force at depth d, surface receiver:  G_z = −i exp(−i k_p d) / ((λ+2μ)* k_p)
/// layer h on a rigid base, surface force and receiver: G_z = tan(k_p h) / ((λ+2μ)* k_p)
/// ```
#[test]
fn zero_wavenumber_is_the_one_dimensional_rod() {
    let m = report_material(0.025);
    let medium = Medium::new(&m.material());
    let modulus = Complex64::new(1.0, 2.0 * m.beta_p) * m.density_kg_m3 * m.cp_m_s * m.cp_m_s;
    let rigid = SoilProfile::report_layer_on_rigid_base();
    let h = rigid.layered_depth_m();
    for f_hz in [0.7, 9.0, 15.0, 33.0] {
        let omega = Complex64::new(2.0 * PI * f_hz, -0.5);
        let kp = medium.waves(omega).kp2.sqrt();
        for d in [0.0, 2.5, 7.0] {
            let g = LayeredKernel::new(&halfspace(m), d, 0.0)
                .unwrap()
                .vertical_force(0.0, omega);
            let exact = -Complex64::i() * (-Complex64::i() * kp * d).exp() / (modulus * kp);
            assert!(
                rel(g.uz, exact) < 1e-12,
                "{f_hz} Hz, d {d}: {} vs {exact}",
                g.uz
            );
        }
        let g = LayeredKernel::new(&rigid, 0.0, 0.0)
            .unwrap()
            .vertical_force(0.0, omega);
        let exact = (kp * h).tan() / (modulus * kp);
        assert!(rel(g.uz, exact) < 1e-12, "{f_hz} Hz: {} vs {exact}", g.uz);
    }
}

/// (f) A layer on a rigid base under a uniform static load (`k → 0`, `ω → 0`) compresses
/// like a 1D column: `G_z → h / (λ + 2μ)`.
#[test]
fn rigid_base_static_limit_is_one_dimensional_compression() {
    let layer = as_layer(&report_material(0.0), 5.0);
    let soil = SoilProfile::new(vec![layer], Base::Rigid).unwrap();
    let kernel = LayeredKernel::new(&soil, 0.0, 0.0).unwrap();
    let h = layer.thickness_m;
    let k = 1e-4 / h;
    // ω = k C_s / 2: k h and k_p h are 1e-4, corrections O(1e-8).
    let omega = Complex64::from(0.5 * k * layer.cs_m_s);
    let exact = h / (layer.density_kg_m3 * layer.cp_m_s * layer.cp_m_s);
    let g = kernel.vertical_force(k, omega);
    assert!(rel(g.uz, exact.into()) < 1e-6, "{} vs {exact}", g.uz);
}

#[test]
fn depths_are_checked() {
    let rigid = SoilProfile::report_layer_on_rigid_base();
    assert!(matches!(
        LayeredKernel::new(&rigid, 5.0, 0.0),
        Err(SoilError::DepthOutOfRange {
            key: "source_depth_m",
            ..
        })
    ));
    assert!(matches!(
        LayeredKernel::new(&rigid, 0.0, -1.0),
        Err(SoilError::DepthOutOfRange {
            key: "receiver_depth_m",
            ..
        })
    ));
    let kernel = LayeredKernel::new(&SoilProfile::report_table_4_7(), 0.46, 3.0).unwrap();
    assert_eq!(kernel.source_receiver_separation_m(), 3.0 - 0.46);
    assert_eq!(kernel.min_shear_velocity_m_s(), 106.0);
    assert_eq!(kernel.max_compressional_velocity_m_s(), 1968.0);
    assert_eq!(kernel.min_damping_ratio(), 0.025);
}

/// Horizontal loads, static limit: the wavenumber-domain form of Boussinesq–Cerruti at the
/// surface, `ũ_x = (1 − ν k_x²/k²) f_x / (μ k)` [Johnson 1985, ch. 3, transformed], i.e.
/// `ur_fr = (1 − ν)/(μ k)` and `ut_ft = 1/(μ k)`; the coupling terms are `±i (1 − 2ν)/(2 μ k)`.
#[test]
fn horizontal_load_static_limit() {
    let m = report_material(0.0);
    let (nu, mu) = (m.poisson_ratio(), m.shear_modulus_pa());
    let kernel = LayeredKernel::new(&halfspace(m), 0.0, 0.0).unwrap();
    for k in [0.05, 2.0] {
        let r = kernel.plane_wave_response(k, Complex64::from(1e-4 * k * m.cs_m_s));
        let i = Complex64::i();
        let coupling = (1.0 - 2.0 * nu) / (2.0 * mu * k);
        assert!(rel(r.ur_fr, ((1.0 - nu) / (mu * k)).into()) < 1e-6, "{r:?}");
        assert!(rel(r.ut_ft, (1.0 / (mu * k)).into()) < 1e-6, "{r:?}");
        assert!(rel(r.uz_fz, ((1.0 - nu) / (mu * k)).into()) < 1e-6, "{r:?}");
        assert!(rel(r.ur_fz, i * coupling) < 1e-6, "{r:?}");
        assert!(rel(r.uz_fr, -i * coupling) < 1e-6, "{r:?}");
    }
}

/// At `k = 0` radial and transverse loads both make a 1D shear rod: the P-SV and SH paths
/// must agree with it and with each other,
/// `−i/(μ* k_s)` on a half-space and `tan(k_s h)/(μ* k_s)` for a layer on a rigid base.
#[test]
fn horizontal_loads_at_zero_wavenumber_are_the_shear_rod() {
    let m = report_material(0.025);
    let mu = Complex64::new(1.0, 2.0 * m.beta_s) * m.shear_modulus_pa();
    let rigid = SoilProfile::report_layer_on_rigid_base();
    let h = rigid.layered_depth_m();
    for f_hz in [1.0, 7.5, 20.0] {
        let omega = Complex64::new(2.0 * PI * f_hz, -0.2);
        let ks = Medium::new(&m.material()).waves(omega).ks2.sqrt();
        let r = LayeredKernel::new(&halfspace(m), 0.0, 0.0)
            .unwrap()
            .plane_wave_response(0.0, omega);
        let exact = -Complex64::i() / (mu * ks);
        assert!(
            rel(r.ur_fr, exact) < 1e-12 && rel(r.ut_ft, exact) < 1e-12,
            "{r:?} vs {exact}"
        );
        let r = LayeredKernel::new(&rigid, 0.0, 0.0)
            .unwrap()
            .plane_wave_response(0.0, omega);
        let exact = (ks * h).tan() / (mu * ks);
        assert!(
            rel(r.ur_fr, exact) < 1e-12 && rel(r.ut_ft, exact) < 1e-12,
            "{r:?} vs {exact}"
        );
    }
}

/// Reciprocity of the full plane-wave tensor (`k → −k` flips the radial direction):
/// `uz_fr(a → b) = −ur_fz(b → a)`, `ur_fr` and `ut_ft` symmetric in `a ↔ b`; and identical
/// layers reproduce the half-space for every component.
#[test]
fn plane_wave_tensor_reciprocity_and_split_halfspace() {
    let soil = SoilProfile::report_table_4_7();
    let m = report_material(0.025);
    let cut = SoilProfile::new(
        [0.5, 1.5, 3.0].map(|h| as_layer(&m, h)).to_vec(),
        Base::Halfspace(m),
    )
    .unwrap();
    for (a, b) in [(0.0, 1.0), (0.46, 5.0), (3.3, 0.2)] {
        let ab = LayeredKernel::new(&soil, a, b).unwrap();
        let ba = LayeredKernel::new(&soil, b, a).unwrap();
        let whole = LayeredKernel::new(&halfspace(m), a, b).unwrap();
        let split = LayeredKernel::new(&cut, a, b).unwrap();
        for f_hz in [2.0, 15.0, 60.0] {
            let omega = Complex64::new(2.0 * PI * f_hz, -1.0);
            for k in [0.1, 0.5, 1.0, 3.0] {
                let (r1, r2) = (
                    ab.plane_wave_response(k, omega),
                    ba.plane_wave_response(k, omega),
                );
                // rounding amplified by the P/S degeneracy at k ≫ k_s (see above)
                let tol = 1e-12 * (k * 468.0 / omega.re).powi(2).max(1.0);
                assert!(rel(r1.uz_fr, -r2.ur_fz) < tol, "{a} {b} {f_hz} {k}");
                assert!(rel(r1.ur_fr, r2.ur_fr) < tol, "{a} {b} {f_hz} {k}");
                assert!(rel(r1.ut_ft, r2.ut_ft) < tol, "{a} {b} {f_hz} {k}");
                let (w, s) = (
                    whole.plane_wave_response(k, omega),
                    split.plane_wave_response(k, omega),
                );
                for (x, y) in [
                    (w.uz_fz, s.uz_fz),
                    (w.ur_fz, s.ur_fz),
                    (w.uz_fr, s.uz_fr),
                    (w.ur_fr, s.ur_fr),
                    (w.ut_ft, s.ut_ft),
                ] {
                    assert!(rel(y, x) < 1e-8, "{a} {b} {f_hz} {k}: {y} vs {x}");
                }
                // the vertical kernel is the first column of the tensor
                let g = ab.vertical_force(k, omega);
                assert!(
                    rel(g.uz, r1.uz_fz) < 1e-15 && rel(Complex64::i() * g.ur, r1.ur_fz) < 1e-15
                );
            }
        }
    }
}

/// The static limit is reached continuously, `ω = 0` included: on a half-space the result at
/// `ω = 0` is Boussinesq (real moduli, as `sgn 0 = 0`), and on table 4.7 (undamped, so that
/// the moduli do not jump at `ω = 0`) the kernel is continuous across the switch to the
/// extrapolation and down to `ω = 0` along the real and the imaginary axis.
#[test]
fn near_static_frequencies_are_continuous() {
    let m = report_material(0.0);
    let (nu, mu) = (m.poisson_ratio(), m.shear_modulus_pa());
    let kernel = LayeredKernel::new(&halfspace(m), 0.0, 0.0).unwrap();
    for k in [0.1, 10.0, 1e3] {
        let g = kernel.vertical_force(k, Complex64::ZERO);
        // Exact limit; extrapolation error (3e-3)⁶ and rounding ε·1e6.
        assert!(
            rel(g.uz, ((1.0 - nu) / (mu * k)).into()) < 1e-9,
            "{k}: {g:?}"
        );
        assert!(
            rel(g.ur, ((1.0 - 2.0 * nu) / (2.0 * mu * k)).into()) < 1e-9,
            "{k}: {g:?}"
        );
    }
    let table = SoilProfile::report_table_4_7();
    let undamped = |l: &Layer| Layer {
        beta_s: 0.0,
        beta_p: 0.0,
        ..*l
    };
    let Base::Halfspace(hs) = *table.base() else {
        panic!("table 4.7 ends on a half-space")
    };
    let soil = SoilProfile::new(
        table.layers().iter().map(undamped).collect(),
        Base::Halfspace(Halfspace {
            beta_s: 0.0,
            beta_p: 0.0,
            ..hs
        }),
    )
    .unwrap();
    for (source_m, receiver_m) in [(0.0, 0.0), (0.46, 0.0), (0.0, 3.0)] {
        let kernel = LayeredKernel::new(&soil, source_m, receiver_m).unwrap();
        for k in [0.05, 1.0, 30.0, 1e3] {
            let separation = (source_m - receiver_m).abs();
            if k * separation > 40.0 {
                continue; // exp(−k Δz) < 1e-17: nothing left to compare
            }
            // the switch to the extrapolation (C_s,max = 468 m/s for table 4.7)
            let threshold = STATIC_RATIO * k * 468.0 / (k * separation).max(1.0).sqrt();
            let scale = kernel.vertical_force(k, Complex64::ZERO);
            assert!(
                scale.uz.is_finite() && scale.ur.is_finite(),
                "{k}: {scale:?}"
            );
            let below = kernel.vertical_force(k, Complex64::from(threshold * (1.0 - 1e-12)));
            let above = kernel.vertical_force(k, Complex64::from(threshold * (1.0 + 1e-12)));
            let tiny = kernel.vertical_force(k, Complex64::from(threshold * 1e-6));
            let zero = kernel.vertical_force(k, Complex64::new(0.0, -threshold * 1e-6));
            // rounding of the direct evaluation ≈ 2e-10 max(1, k Δz) ≤ 1e-8 (STATIC_RATIO doc)
            assert!(
                rel(below.uz, above.uz) < 1e-8,
                "{k}: {below:?} vs {above:?}"
            );
            // G(ω) − G(0) = O(ω²) is 1e-12 of the change over the threshold
            for g in [tiny, zero] {
                assert!(
                    rel(g.uz, scale.uz) < 1e-8,
                    "{k} {source_m} {receiver_m}: {g:?} vs {scale:?}"
                );
            }
            if receiver_m == source_m {
                // a surface force pulls the surface up
                assert!(scale.uz.re > 0.0);
            }
        }
    }
}

/// A source and receiver deep in a half-space, where the surface echo has decayed by
/// `exp(−2 Re ν D) < 1e-40`, see the full space (Kelvin's problem in the wavenumber
/// domain): the two half-spaces above and below the source act in parallel, their coupling
/// terms cancel, and
///
/// ```text
/// uz_fz = (k²/ν_s − ν_p) / (2 ρ ω²),   ur_fr = (k²/ν_p − ν_s) / (2 ρ ω²),
/// ut_ft = 1 / (2 μ* ν_s),              ur_fz = uz_fr = 0
/// ```
///
/// (static limit of `uz_fz`: `(3 − 4ν) / (8 μ (1 − ν) k)`, the transform of Kelvin's
/// `u_z = (3 − 4ν) F / (16 π μ (1 − ν) r)` on the plane of the force).
#[test]
fn deep_source_sees_the_full_space() {
    let m = report_material(0.025);
    let depth_m = 400.0;
    let kernel = LayeredKernel::new(&halfspace(m), depth_m, depth_m).unwrap();
    let medium = Medium::new(&m.material());
    for f_hz in [5.0, 20.0, 70.0] {
        let omega = Complex64::new(2.0 * PI * f_hz, -0.5);
        let w = medium.waves(omega);
        for ratio in [1.2, 2.0, 6.0] {
            let k = ratio * omega.re / m.cs_m_s;
            let nu_p = radiating_sqrt(k * k - w.kp2);
            let nu_s = radiating_sqrt(k * k - w.ks2);
            assert!((-2.0 * nu_s.re * depth_m).exp() < 1e-40);
            let rho_w2 = omega * omega * m.density_kg_m3;
            let r = kernel.plane_wave_response(k, omega);
            let uz = (k * k / nu_s - nu_p) / (rho_w2 * 2.0);
            let ur = (k * k / nu_p - nu_s) / (rho_w2 * 2.0);
            let ut = 1.0 / (w.mu * nu_s * 2.0);
            // ν_p ν_s − k² cancels like (k/k_s)² ≤ 36 in the closed form: 1e-12
            assert!(
                rel(r.uz_fz, uz) < 1e-12,
                "{f_hz} {ratio}: {} vs {uz}",
                r.uz_fz
            );
            assert!(
                rel(r.ur_fr, ur) < 1e-12,
                "{f_hz} {ratio}: {} vs {ur}",
                r.ur_fr
            );
            assert!(
                rel(r.ut_ft, ut) < 1e-12,
                "{f_hz} {ratio}: {} vs {ut}",
                r.ut_ft
            );
            assert!(r.ur_fz.norm() < 1e-12 * uz.norm() && r.uz_fr.norm() < 1e-12 * uz.norm());
        }
    }
}

#[test]
fn principal_sqrt_matches_the_polar_route() {
    // Every quadrant, near both axes, over 40 decades of modulus: relative to |√z|.
    let mut worst: f64 = 0.0;
    for i in 0..400 {
        let r = 10f64.powf(-20.0 + 40.0 * i as f64 / 399.0);
        for j in 0..720 {
            let theta = -PI + (j as f64 + 0.5) * PI / 360.0;
            for tilt in [0.0, 1e-9, -1e-12] {
                let z = Complex64::from_polar(r, theta + tilt);
                let (got, exact) = (principal_sqrt(z), z.sqrt());
                worst = worst.max((got - exact).norm() / exact.norm());
            }
        }
    }
    for z in [
        Complex64::new(-4.0, 0.0),
        Complex64::new(-4.0, -0.0),
        Complex64::new(0.0, -2.0),
        Complex64::new(9.0, 0.0),
        Complex64::new(-1e-300, 1e-310),
        Complex64::new(-1.0, 1e-300),
        Complex64::new(-1.0, -1e-300),
    ] {
        let (got, exact) = (principal_sqrt(z), z.sqrt());
        assert!(
            (got - exact).norm() <= 4e-16 * exact.norm(),
            "{z}: {got} against {exact}"
        );
    }
    // Both routes round: the polar one through four functions. Measured 4.3e-16.
    assert!(worst <= 1e-15, "worst relative difference {worst:e}");
}
