use super::*;
use crate::geometry::Component;
use crate::soil::{green_2p5d, Green2p5d, HomogeneousHalfspace, LayeredKernel};
use num_complex::Complex64;
use std::f64::consts::PI;

/// [`transfer_functions`] with the kernels given ([`SiteSoil::Kernels`]).
fn with_kernels(
    surface: &dyn AxisymmetricKernel,
    buried: &[(f64, &dyn AxisymmetricKernel)],
    road: &RoadSection,
    x_source_m: f64,
    receivers: &[Receiver],
    omegas: &[f64],
    grid: &TransferGridParams,
) -> Result<TransferFunctions, TransferError> {
    let request = TransferRequest {
        soil: SiteSoil::Kernels { surface, buried },
        road,
        x_source_m,
        receivers,
        omegas,
        grid: *grid,
    };
    transfer_functions(&request, None)
}

/// [`transfer_functions`] on a layered profile ([`SiteSoil::Profile`]).
fn on_profile(
    soil: &SoilProfile,
    road: &RoadSection,
    x_source_m: f64,
    receivers: &[Receiver],
    omegas: &[f64],
    grid: &TransferGridParams,
) -> Result<TransferFunctions, TransferError> {
    let request = TransferRequest {
        soil: SiteSoil::Profile(soil),
        road,
        x_source_m,
        receivers,
        omegas,
        grid: *grid,
    };
    transfer_functions(&request, None)
}

mod reference;

/// The report's homogeneous soil (§3.5.1).
fn report_soil() -> HomogeneousHalfspace {
    HomogeneousHalfspace::new(1800.0, 150.0, 300.0, 0.025, 0.025).expect("valid soil")
}

/// Linear interpolation of a Green's function row at `x`.
fn interpolate(g: &Green2p5d, row: &[Complex64], x: f64) -> Complex64 {
    let dx = g.grid.dx_m;
    let m0 = (g.x_m.len() - 1) / 2;
    let u = x / dx + m0 as f64;
    let i = u.floor() as usize;
    let s = u - i as f64;
    row[i] * (1.0 - s) + row[i + 1] * s
}

/// A road of vanishing width without stiffness or mass passes the pulse straight to the
/// soil: `h̃_zi(ξ, k_y) → ũ_zi(ξ − x_S, k_y)`, the soil's point-load 2.5D Green's function.
/// At propagating k_y = 0, 0.11, 0.33 rad/m (< k_R = 0.45 rad/m). For 2B = 0.2 m the strip's finite width changes the field by `O((k B)²/6) ≈ 3e-4` at
/// 10 Hz (`k ≈ k_R = 0.45 rad/m`); linear interpolation of the reference row on its grid
/// adds `(π dx/λ)²/2 < 1e-4`. Tolerance 2e-3 of the largest |ũ| over the components.
#[test]
fn narrow_weightless_road_gives_point_load_green() {
    let soil = report_soil();
    let road = RoadSection::new(0.2, 0.0, 0.0, 0.0, 0.0).expect("valid");
    let grid = TransferGridParams {
        bem: BemParams {
            n_elements: 2,
            sub_cells_per_element: 2,
        },
        // The reference row below uses the soil module's own (tighter) grid defaults.
        green: Green2p5dParams::default(),
        ..TransferGridParams::default()
    };
    let receivers = [Receiver::new(8.0, 0.0, 0.0), Receiver::new(24.0, 0.0, 0.0)];
    let omega = 2.0 * PI * 10.0;
    let tf = with_kernels(&soil, &[], &road, 0.0, &receivers, &[omega], &grid).expect("valid site");
    let ky: Vec<f64> = [0, 5, 15].iter().map(|&j| tf.ky(j)).collect();
    let g = green_2p5d(
        &soil,
        &ky,
        Complex64::new(omega, 0.0),
        30.0,
        0.05,
        &Green2p5dParams::default(),
    )
    .expect("valid");
    for (row, &j) in [0usize, 5, 15].iter().enumerate() {
        for (r, rec) in receivers.iter().enumerate() {
            let h = tf.value(0, j, r);
            let expected = [
                interpolate(&g, &g.uxz[row], rec.x_m),
                interpolate(&g, &g.uyz[row], rec.x_m),
                interpolate(&g, &g.uzz[row], rec.x_m),
            ];
            let scale = expected.iter().fold(0.0_f64, |m, u| m.max(u.norm()));
            for c in 0..3 {
                let e = (h[c] - expected[c]).norm() / scale;
                assert!(
                    e < 2e-3,
                    "ky = {}, x = {}, component {c}: {e:.2e}",
                    ky[row],
                    rec.x_m
                );
            }
        }
    }
}

/// Table 3.1 equivalent section of the report (§3.5.1), 2B = 3 m.
fn report_road() -> RoadSection {
    RoadSection::new(3.0, 1.611e8, 3.282e3, 2.032e8, 2.605e3).expect("valid")
}

/// Largest difference between two tables relative to the largest |h̃| of each receiver and
/// component over `k_y` (so that the comparison is not dominated by zeros of h̃).
fn table_difference(a: &TransferFunctions, b: &TransferFunctions) -> f64 {
    let mut worst: f64 = 0.0;
    for w in 0..a.omega.len() {
        let n = a.n_ky[w].min(b.n_ky[w]);
        for r in 0..a.n_receivers() {
            for c in 0..3 {
                let scale = (0..n).fold(0.0_f64, |m, j| m.max(b.value(w, j, r)[c].norm()));
                for j in 0..n {
                    let e = (a.value(w, j, r)[c] - b.value(w, j, r)[c]).norm() / scale;
                    worst = worst.max(e);
                }
            }
        }
    }
    worst
}

/// The two integration routes of the Green's function (direct k_x sums with exact element
/// factors and analytic asymptote; FFT rows integrated over cells of Δ/m) agree on the
/// report's site, f = 3, 12, 35 Hz, receivers at 8 and 24 m, every tabulated k_y. The FFT
/// route's cell rule leaves ≈ 5e-3 on the impedance with m = 4
/// (`interaction::bem::tests::impedance_converges_with_sub_cells`); tolerance 1e-2 of the
/// largest |h̃| per receiver and component, and 1e-2 on K̃_s(k_y = 0).
#[test]
fn direct_and_fft_routes_agree() {
    let soil = report_soil();
    let receivers = [Receiver::new(8.0, 0.0, 0.0), Receiver::new(24.0, 0.0, 0.0)];
    let omegas: Vec<f64> = [3.0, 12.0, 35.0].iter().map(|f| 2.0 * PI * f).collect();
    let run = |route| {
        let grid = TransferGridParams {
            route,
            ..TransferGridParams::default()
        };
        with_kernels(&soil, &[], &report_road(), 0.5, &receivers, &omegas, &grid)
            .expect("valid site")
    };
    let direct = run(GreenRoute::DirectSum);
    let fft = run(GreenRoute::FftCells);
    let e = table_difference(&direct, &fft);
    let mut e_ks: f64 = 0.0;
    for w in 0..omegas.len() {
        for i in 0..2 {
            let (a, b) = (
                direct.info.kk_s_at_ky0[w][(i, i)],
                fft.info.kk_s_at_ky0[w][(i, i)],
            );
            e_ks = e_ks.max((a / b - 1.0).norm());
        }
    }
    eprintln!("direct vs FFT route: h̃ {e:.2e}, K_s(k_y = 0) {e_ks:.2e}");
    assert!(e < 1e-2, "{e:.3e}");
    assert!(e_ks < 1e-2, "{e_ks:.3e}");
}

/// The tabulated K̃_s(k_y, ω) is the impedance of each BEM solve: at k_y = 0 exactly the
/// matrix kept in `info`, on both routes; every (ω, k_y) row has one entry; and the vertical
/// term's imaginary part is positive (energy radiated into the soil for ω > 0).
#[test]
fn soil_impedance_is_tabulated_per_wavenumber() {
    let soil = report_soil();
    let receivers = [Receiver::new(8.0, 0.0, 0.0)];
    let omegas: Vec<f64> = [3.0, 12.0].iter().map(|f| 2.0 * PI * f).collect();
    for route in [GreenRoute::DirectSum, GreenRoute::FftCells] {
        let grid = TransferGridParams {
            route,
            ..TransferGridParams::default()
        };
        let t = with_kernels(&soil, &[], &report_road(), 0.5, &receivers, &omegas, &grid)
            .expect("valid site");
        assert_eq!(t.soil_impedance.len(), t.n_ky.iter().sum::<usize>());
        for w in 0..omegas.len() {
            let k0 = t.soil_impedance(w, 0).expect("computed tables hold K̃_s");
            assert_eq!(k0[0], t.info.kk_s_at_ky0[w][(0, 0)]);
            assert_eq!(k0[1], t.info.kk_s_at_ky0[w][(1, 1)]);
            for j in 0..t.n_ky[w] {
                assert!(
                    t.soil_impedance(w, j).unwrap()[0].im > 0.0,
                    "route {route:?}, w {w}, j {j}"
                );
            }
        }
    }
}

/// Receivers at 8, 24 and 40 m on the surface (table 3.2 distances).
fn receivers_8_24_40() -> Vec<Receiver> {
    [8.0, 24.0, 40.0]
        .iter()
        .map(|&x_m| Receiver::new(x_m, 0.0, 0.0))
        .collect()
}

/// The default k_x truncation, image tolerance and kernel table against every parameter
/// refined (k_max_factor and the table densities doubled, the image tolerance squared),
/// report site, f = 1, 12, 48 Hz, 8–40 m: measured ≤ 1.9e-4 (at 1 Hz); tolerance 5e-4 of
/// the largest |h̃| per receiver and component.
#[test]
fn default_grid_is_converged() {
    let soil = report_soil();
    let omegas: Vec<f64> = [1.0, 12.0, 48.0].iter().map(|f| 2.0 * PI * f).collect();
    let base = TransferGridParams::default();
    let refined = TransferGridParams {
        green: base.green.refined(),
        kernel_points_per_pole_width: 2.0 * base.kernel_points_per_pole_width,
        kernel_points_per_k_hi: 2.0 * base.kernel_points_per_k_hi,
        ..base
    };
    let run = |grid: &TransferGridParams| {
        with_kernels(
            &soil,
            &[],
            &report_road(),
            0.0,
            &receivers_8_24_40(),
            &omegas,
            grid,
        )
        .expect("valid site")
    };
    let e = table_difference(&run(&base), &run(&refined));
    eprintln!("default vs refined grid: {e:.2e}");
    assert!(e < 5e-4, "{e:.3e}");
}

/// Interpolation in k_y: near `k_y ≈ k_R` the transfer function varies on the scale of the
/// Rayleigh pole's width `≈ β k_R` (and the phase `sqrt(k_R² − k_y²) x` turns fast), so a
/// coarse table does not interpolate: measured at 5, 20, 45 Hz and 8 / 24 / 40 m, the cubic
/// error is 4.4e-1 / 6.5e-1 / 8.1e-1 of the largest |h̃| at dk_y = 0.02 rad/m, 4.3e-2 /
/// 6.9e-2 / 1.0e-1 at 0.005 and 5.8e-3 / 9.2e-3 / 1.3e-2 at 0.0025 (reference 0.00125).
/// The moving-load step must therefore use the table on its own grid
/// ([`TransferGridParams::for_moving_load`]), not interpolate. Here, at 20 Hz and 8 m: the
/// error falls by > 4 from dk_y = 0.005 to 0.0025 (cubic convergence once the pole is
/// resolved) and is < 2e-2 at 0.0025.
#[test]
fn ky_interpolation_converges_once_the_pole_is_resolved() {
    let soil = report_soil();
    let omegas = [2.0 * PI * 20.0];
    let receivers = [Receiver::new(8.0, 0.0, 0.0)];
    let run = |ky_step_rad_m| {
        let grid = TransferGridParams {
            ky_step_rad_m,
            ..TransferGridParams::default()
        };
        with_kernels(&soil, &[], &report_road(), 0.0, &receivers, &omegas, &grid)
            .expect("valid site")
    };
    let fine = run(0.00125);
    let error = |coarse: &TransferFunctions| {
        let mut worst: f64 = 0.0;
        for c in 0..3 {
            let n = fine.n_ky[0];
            let scale = (0..n).fold(0.0_f64, |m, j| m.max(fine.value(0, j, 0)[c].norm()));
            for j in 0..n {
                let h = coarse.at_ky(0, 0, fine.ky(j));
                worst = worst.max((h[c] - fine.value(0, j, 0)[c]).norm() / scale);
            }
        }
        worst
    };
    let (e1, e2) = (error(&run(0.005)), error(&run(0.0025)));
    eprintln!("k_y interpolation error at 20 Hz, 8 m: dk_y = 0.005: {e1:.2e}, 0.0025: {e2:.2e}");
    assert!(e1 / e2 > 4.0 && e2 < 2e-2, "{e1:.2e}, {e2:.2e}");
}

/// [`TransferGridParams::for_moving_load`] puts every `k_y = (ω − ω̃)/v` of two frequencies
/// of the record on the table's grid: the index is an integer to rounding.
#[test]
fn moving_load_wavenumbers_fall_on_the_grid() {
    let (df_hz, speed_m_s) = (1.0 / 20.48, 14.0); // §3.5.2: T = 20.48 s, v = 14 m/s
    let grid = TransferGridParams::for_moving_load(df_hz, speed_m_s).expect("valid");
    for (m, m_tilde) in [(3_i64, 1_i64), (1024, 1), (17, 900)] {
        let ky = 2.0 * PI * df_hz * (m - m_tilde) as f64 / speed_m_s;
        let j = ky.abs() / grid.ky_step_rad_m;
        assert!((j - j.round()).abs() < 1e-9, "{m}, {m_tilde}: {j}");
    }
}

/// Beyond the truncation k_y,max the waves are evanescent over the nearest receiver's
/// distance; the last tabulated |h̃| (at k_y,max + 2 dk_y) relative to the largest |h̃| of the
/// nearest receiver (8 m) must be below 1e-4: `exp(−n_e) = 8e-7` for the decay of the wave
/// part, times the slower algebraic decay of the static near field in k_y.
#[test]
fn ky_truncation_is_negligible() {
    let soil = report_soil();
    let omegas: Vec<f64> = [1.0, 10.0, 45.0].iter().map(|f| 2.0 * PI * f).collect();
    let tf = with_kernels(
        &soil,
        &[],
        &report_road(),
        0.0,
        &receivers_8_24_40(),
        &omegas,
        &TransferGridParams::default(),
    )
    .expect("valid site");
    for (w, omega) in omegas.iter().enumerate() {
        let n = tf.n_ky[w];
        for c in 0..3 {
            let scale = (0..n).fold(0.0_f64, |m, j| m.max(tf.value(w, j, 0)[c].norm()));
            let tail = tf.value(w, n - 1, 0)[c].norm() / scale;
            eprintln!(
                "f = {:.0} Hz, k_y,max = {:.2} rad/m, component {c}: tail {tail:.1e}",
                omega / (2.0 * PI),
                tf.info.ky_max_rad_m[w]
            );
            assert!(
                tail < 1e-4,
                "f = {}, component {c}: {tail:.2e}",
                omega / (2.0 * PI)
            );
        }
    }
}

/// The transfer functions converge with the number of elements: N = 6, 12, 24, 48 on the
/// report site (f = 10, 40 Hz, x_S = 0.5 m, 8–40 m). First order, as the impedance
/// (`interaction::bem::tests::impedance_converges_with_elements`): measured changes N → 2N
/// of 1.26e-1, 5.6e-2, 2.6e-2 of the largest |h̃| (worst over k_y, receivers, components).
/// Asserted: < 6e-2 at N = 12 → 24 and a fall by > 1.8 per doubling.
#[test]
fn transfer_converges_with_elements() {
    let soil = report_soil();
    let omegas: Vec<f64> = [10.0, 40.0].iter().map(|f| 2.0 * PI * f).collect();
    let tables: Vec<TransferFunctions> = [6, 12, 24, 48]
        .iter()
        .map(|&n_elements| {
            let grid = TransferGridParams {
                bem: BemParams {
                    n_elements,
                    ..BemParams::default()
                },
                ..TransferGridParams::default()
            };
            with_kernels(
                &soil,
                &[],
                &report_road(),
                0.5,
                &receivers_8_24_40(),
                &omegas,
                &grid,
            )
            .expect("valid site")
        })
        .collect();
    let changes: Vec<f64> = tables
        .windows(2)
        .map(|w| table_difference(&w[0], &w[1]))
        .collect();
    eprintln!("h̃ change N → 2N for N = 6, 12, 24: {changes:?}");
    assert!(changes[1] < 6e-2, "{changes:?}");
    for w in changes.windows(2) {
        assert!(w[0] / w[1] > 1.8, "{changes:?}");
    }
}

/// Impulse responses h_zz(x, y = 0, t) at 8 and 24 m (report site, table 3.1
/// road, x_S = 0): nothing may arrive before the P wave from the road's near edge,
/// `t_P = (x − B)/C_p`. Grid: N = 512, dt = 0.01 s (f ≤ 50 Hz, df = 0.195 Hz), Hann taper
/// (its pulse is ≈ 0.04 s wide), window t < t_P − 0.1 s. Hysteretic damping is not causal
/// (its modulus has no frequency dependence to balance the loss), and the band limit rings;
/// the measured precursor is 5.4e-3 (8 m) and 1.5e-2 (24 m) of the peak; the test bounds it
/// by 3e-2.
#[test]
fn impulse_responses_are_causal() {
    let soil = report_soil();
    let grid_t = crate::fourier::TimeGrid::centred(512, 0.01).expect("valid grid");
    let omegas: Vec<f64> = grid_t.omegas()[1..grid_t.n / 2].to_vec();
    let receivers = [Receiver::new(8.0, 0.0, 0.0), Receiver::new(24.0, 0.0, 0.0)];
    let tf = with_kernels(
        &soil,
        &[],
        &report_road(),
        0.0,
        &receivers,
        &omegas,
        &TransferGridParams::default(),
    )
    .expect("valid site");
    for (r, rec) in receivers.iter().enumerate() {
        let [_, _, z] = tf.impulse_response(r, 0.0, grid_t).expect("matching grid");
        let t = z.grid.times_s();
        let t_p = (rec.x_m - 1.5) / soil.cp_m_s;
        let peak = z.values.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
        let early = t
            .iter()
            .zip(&z.values)
            .filter(|(&ti, _)| ti < t_p - 0.1)
            .fold(0.0_f64, |m, (_, v)| m.max(v.abs()));
        eprintln!(
            "x = {} m: precursor before t_P − 0.1 s = {:.3} s: {:.2e} of the peak",
            rec.x_m,
            t_p - 0.1,
            early / peak
        );
        assert!(early < 3e-2 * peak, "x = {}: {:.3e}", rec.x_m, early / peak);
    }
}

/// A receiver at a depth goes through its own kernel (source at the surface, receiver at
/// 1 m, [`LayeredKernel`]) in both routes: direct sums without asymptote up to
/// `k|Δz| = 36`, and the FFT of [`crate::soil::green_2p5d`] with cells. Report soil, 10 Hz,
/// x = 8 m; tolerance 1e-2 of the largest |h̃| as in `direct_and_fft_routes_agree` (the
/// cell rule of the flexibility). Also: the layered kernel of the homogeneous profile and the
/// closed-form half-space give the same surface table (relative 1e-6: both exact, the
/// table's interpolation and rounding differ).
#[test]
fn buried_receiver_and_layered_kernel() {
    let soil = SoilProfile::report_homogeneous();
    let receivers = [Receiver::new(8.0, 0.0, 0.0), Receiver::new(8.0, 0.0, 1.0)];
    let omegas = [2.0 * PI * 10.0];
    let run = |route| {
        let grid = TransferGridParams {
            route,
            ..TransferGridParams::default()
        };
        on_profile(&soil, &report_road(), 0.0, &receivers, &omegas, &grid).expect("valid site")
    };
    let (direct, fft) = (run(GreenRoute::DirectSum), run(GreenRoute::FftCells));
    let e = table_difference(&direct, &fft);
    eprintln!("buried receiver, direct vs FFT route: {e:.2e}");
    assert!(e < 1e-2, "{e:.3e}");
    let closed_form = with_kernels(
        &report_soil(),
        &[],
        &report_road(),
        0.0,
        &receivers[..1],
        &omegas,
        &TransferGridParams::default(),
    )
    .expect("valid site");
    let mut worst: f64 = 0.0;
    for j in 0..closed_form.n_ky[0] {
        for c in 0..3 {
            let (a, b) = (direct.value(0, j, 0)[c], closed_form.value(0, j, 0)[c]);
            worst = worst.max((a - b).norm() / b.norm().max(1e-30));
        }
    }
    eprintln!("layered vs closed-form kernel: {worst:.2e}");
    assert!(worst < 1e-6, "{worst:.3e}");
}

/// The progress observer of [`transfer_functions`]: one call per frequency, `done` taking
/// every value 1 … total once and `total` the number of frequencies; the table is the one
/// computed without an observer (same arithmetic, bit for bit), and the scenario's request
/// ([`crate::scenario::SiteScenario::transfer_request`]) asks for the same table.
#[test]
fn progress_reports_each_frequency_once_and_changes_nothing() {
    use crate::fourier::TimeGrid;
    use crate::scenario::SiteScenario;
    use std::sync::Mutex;
    let site = SiteScenario {
        soil: SoilProfile::report_homogeneous(),
        soil_uncertainty: None,
        road: report_road(),
        receivers: vec![Receiver::surface(8.0)],
        section_points: vec![Receiver::surface(8.0)],
        receiver_grid: None,
        x_source_m: 0.75,
        speed_m_s: Some(14.0),
        grid: TimeGrid::centred(16, 0.04).expect("valid grid"), // 8 frequencies, 1.56–12.5 Hz
        image_distance_m: None,
        trrl_soil: crate::empirical::TrrlSoil::MEDIUM_STIFF_SAND,
        file: "inline.toml".into(),
    };
    let grid = TransferGridParams::for_moving_load(site.grid.df_hz(), 14.0).expect("valid");
    let calls = Mutex::new(Vec::new());
    let record = |done: usize, total: usize| calls.lock().expect("unpoisoned").push((done, total));
    let omegas = site.transfer_omegas();
    let request = site.transfer_request(&omegas, grid);
    let with = transfer_functions(&request, Some(&record)).expect("valid site");
    let mut calls = calls.into_inner().expect("unpoisoned");
    calls.sort_unstable();
    let expected: Vec<(usize, usize)> = (1..=omegas.len()).map(|d| (d, omegas.len())).collect();
    assert_eq!(calls, expected);
    let without = on_profile(
        &site.soil,
        &site.road,
        site.x_source_m,
        &site.receivers,
        &omegas,
        &grid,
    )
    .expect("valid site");
    assert_eq!(with, without);
}

/// A 1 m layer with C_s = 100 m/s on the report's half-space (§3.5.1): the soil below 1 m is
/// that half-space, so a road resting at 1 m has the closed-form impedance soil and receiver
/// kernels that are slower than it.
fn slow_top_layer_soil() -> SoilProfile {
    let layer = crate::soil::Layer {
        thickness_m: 1.0,
        density_kg_m3: 1800.0,
        cs_m_s: 100.0,
        cp_m_s: 200.0,
        beta_s: 0.025,
        beta_p: 0.025,
    };
    let base = *SoilProfile::report_homogeneous().base();
    SoilProfile::new(vec![layer], base).expect("valid profile")
}

/// A road resting at 1 m (soil model 2 of §4.6.1): impedance of the half-space below, the
/// tractions carried from 1 m depth to the surface receivers.
///
/// - Reciprocity (exact): the vertical displacement at the surface for a vertical load at
///   depth d equals that at depth d for the load at the surface, so h_zz of the surface
///   receivers equals h_zz of receivers at 1 m with the surface-to-depth kernel and the same
///   tractions. Both go through the same sums; the kernels come from different source and
///   receiver nodes of the layer solve, so they agree to rounding: tolerance 1e-8 of the
///   largest |h_zz| per receiver.
/// - The two routes (direct sums, FFT cells) agree within 1e-2 as in
///   `direct_and_fft_routes_agree`.
/// - The k_y range is that of the slowest kernel (the 100 m/s layer), not of the impedance soil.
#[test]
fn road_resting_below_the_surface() {
    let soil = slow_top_layer_soil();
    let road = report_road().with_base_depth_m(1.0).expect("valid depth");
    let at = |depth_m| [8.0, 24.0].map(|x_m| Receiver::new(x_m, 0.0, depth_m));
    let omega = 2.0 * PI * 10.0;
    let run = |route| {
        let grid = TransferGridParams {
            route,
            ..TransferGridParams::default()
        };
        on_profile(&soil, &road, 0.0, &at(0.0), &[omega], &grid).expect("valid site")
    };
    let direct = run(GreenRoute::DirectSum);
    assert!(
        direct.info.warnings.is_empty(),
        "{:?}",
        direct.info.warnings
    );
    let k_slowest = omega / (RAYLEIGH_TO_SHEAR_VELOCITY_MIN * 100.0);
    assert!(direct.info.ky_max_rad_m[0] >= k_slowest);

    let halfspace = SoilProfile::report_homogeneous();
    let impedance = LayeredKernel::new(&halfspace, 0.0, 0.0).expect("kernel");
    let down = LayeredKernel::new(&soil, 0.0, 1.0).expect("kernel");
    let reciprocal = with_kernels(
        &impedance,
        &[(1.0, &down)],
        &road,
        0.0,
        &at(1.0),
        &[omega],
        &TransferGridParams::default(),
    )
    .expect("valid site");
    let z = Component::Z.index();
    let n = direct.n_ky[0].min(reciprocal.n_ky[0]);
    for r in 0..2 {
        let scale = (0..n).fold(0.0_f64, |m, j| m.max(direct.value(0, j, r)[z].norm()));
        let worst = (0..n).fold(0.0_f64, |m, j| {
            m.max((direct.value(0, j, r)[z] - reciprocal.value(0, j, r)[z]).norm() / scale)
        });
        eprintln!("road at 1 m, reciprocity, receiver {r}: {worst:.2e}");
        assert!(worst < 1e-8, "receiver {r}: {worst:.3e}");
    }

    let fft = run(GreenRoute::FftCells);
    let e = table_difference(&direct, &fft);
    eprintln!("road at 1 m, direct vs FFT route: {e:.2e}");
    assert!(e < 1e-2, "{e:.3e}");
}

/// The road's base must lie on a layer interface: the impedance soil is the profile below it.
#[test]
fn road_base_off_an_interface_is_an_error() {
    let road = report_road().with_base_depth_m(0.5).expect("valid depth");
    let receivers = [Receiver::new(8.0, 0.0, 0.0)];
    let e = on_profile(
        &slow_top_layer_soil(),
        &road,
        0.0,
        &receivers,
        &[2.0 * PI * 10.0],
        &TransferGridParams::default(),
    )
    .unwrap_err();
    assert_eq!(
        e,
        TransferError::BaseDepthNotAnInterface {
            base_depth_m: 0.5,
            interfaces_m: vec![1.0]
        }
    );
    assert!(report_road().with_base_depth_m(-0.1).is_err());
    let road = report_road().with_base_depth_m(1.0).expect("valid depth");
    let on_base = [Receiver::new(8.0, 0.0, 1.0)];
    assert_eq!(
        on_profile(
            &slow_top_layer_soil(),
            &road,
            0.0,
            &on_base,
            &[2.0 * PI * 10.0],
            &TransferGridParams::default(),
        )
        .unwrap_err(),
        TransferError::ReceiverAtRoadBase { depth_m: 1.0 }
    );
}

/// Worst difference between the default table and the reference route at every `row_step`-th
/// `k_y` row, relative to the largest |h̃| of each receiver and component over all rows of the
/// default table.
fn worst_against_reference(
    tf: &TransferFunctions,
    site: &reference::ReferenceSite,
    row_step: usize,
) -> Vec<f64> {
    use rayon::prelude::*;
    (0..tf.omega.len())
        .map(|w| {
            let n = tf.n_ky[w];
            let rows: Vec<usize> = (0..n).step_by(row_step).collect();
            let reference: Vec<Vec<[Complex64; 3]>> = rows
                .par_iter()
                .map(|&j| reference::reference_row(site, tf.omega[w], tf.ky(j)))
                .collect();
            let mut worst: f64 = 0.0;
            for r in 0..tf.n_receivers() {
                for c in 0..3 {
                    let peak = (0..n).fold(0.0_f64, |m, j| m.max(tf.value(w, j, r)[c].norm()));
                    for (row, &j) in reference.iter().zip(&rows) {
                        worst = worst.max((tf.value(w, j, r)[c] - row[r][c]).norm() / peak);
                    }
                }
            }
            worst
        })
        .collect()
}

/// Table 4.7 with the table 3.1 road on its surface, receivers at 8, 24 and 48 m: the
/// default route against the reference route of `tests/reference.rs` (adaptive k_x
/// quadrature, no truncation or grid code shared) at 2, 5, 10 Hz (the body modes of
/// chapter 4, where the thin top layer delays the kernel's asymptote) and 25, 31, 35 Hz (the
/// band of the half-space's P branch point), every 12th k_y row. Tolerance 1e-4 of the
/// largest |h̃| per receiver and component; measured 1.7e-6, 7e-7, 4.5e-7 (2, 5, 10 Hz) and
/// 2.2e-6, 4.6e-6, 3.6e-6 (25, 31, 35 Hz). Before: 1.12 (2 Hz), 2.1e-2, 1.3e-3 (the sums
/// ended at 6 k_hi), 1.5e-3–2.5e-3 at 25–35 Hz (the one-point rule of the far elements'
/// asymptote); 8 kernel-table nodes per pole half-width left 3–8e-5 at 25–35 Hz.
#[test]
fn layered_site_matches_the_reference_route() {
    let soil = SoilProfile::report_table_4_7();
    let road = report_road();
    let receivers: Vec<Receiver> = [8.0, 24.0, 48.0]
        .iter()
        .map(|&x_m| Receiver::surface(x_m))
        .collect();
    let omegas: Vec<f64> = [2.0, 5.0, 10.0, 25.0, 31.0, 35.0]
        .iter()
        .map(|f| 2.0 * PI * f)
        .collect();
    let grid = TransferGridParams::default();
    let tf = on_profile(&soil, &road, 0.0, &receivers, &omegas, &grid).expect("valid site");
    assert!(tf.info.warnings.is_empty(), "{:?}", tf.info.warnings);
    let surface = LayeredKernel::new(&soil, 0.0, 0.0).expect("kernel");
    let site = reference::ReferenceSite {
        surface: &surface,
        top: crate::soil::reference::top_halfspace(&soil),
        own: vec![],
        road: &road,
        mesh: StripMesh::new(road.width_m, grid.bem.n_elements).expect("mesh"),
        x_source_m: 0.0,
        receivers,
    };
    let worst = worst_against_reference(&tf, &site, 12);
    eprintln!("layered site vs reference route, per frequency: {worst:?}");
    for (e, w) in worst.iter().zip(&omegas) {
        assert!(*e < 1e-4, "{} Hz: {e:.3e}", w / (2.0 * PI));
    }
}
