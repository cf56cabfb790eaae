//! The direct wavenumber route: element flexibilities and receiver transfer functions by one
//! trapezoidal sum over `k_x` per `(k_y, ω)`, with the element integrals done analytically.
//!
//! The FFT route ([`crate::soil::green_2p5d()`] then cells) samples the Green's function on an
//! `x` grid fine enough for the elements (`dx = Δ/m`), which makes the FFT `π/dx / dk_x` long;
//! here the element integral is the exact factor `S(k_x) = 2 sin(k_x Δ/2)/k_x` of a uniform
//! traction, so the sum only has to reach the kernel's asymptote, and only the outputs that
//! are needed are formed: `N` flexibilities and the receivers. The sums end at
//! `K = max(k_max_factor · k_hi, k_A)`, `k_A` where `k G` has reached the asymptote that is
//! subtracted, `|k G − A − C/k²| ≤ asymptote_tolerance |A|` (`sum_end`): on a thin soft top layer
//! (table 4.7: 0.46 m at 106 m/s) the layering fades only as `exp(−2 k h₁)`, far beyond
//! `6 k_hi` at low frequencies.
//!
//! # Sums
//!
//! With the static asymptote of [`crate::soil::green_2p5d()`] subtracted (`q² = k_y² + a²`,
//! `a = k_hi`; the closed forms are those of that module doc), the remainders
//! `r_i(k_x) = ũ_zi(k_x, k_y) − asymptote_i` decay as `k⁻⁵` and
//!
//! ```text
//! F(d)  = (dk_x/π) Σ'_m r_z S cos(k_x d Δ)                  + ∫_elem (A_z/π) K₀ + (D_z/πq)|x| K₁
//! C, Sn = Σ_j t_j cos(k_x x_j),  Σ_j t_j sin(k_x x_j)
//! h_z   = (dk_x/π) Σ'_m r_z S [C cos(k_x ξ) + Sn sin(k_x ξ)]  + Σ_j t_j ∫_elem j (asymptote)
//! h_y   = the same with r_y (even in k_x)
//! h_x   = (dk_x/π) Σ'_m r_x S i [Sn cos(k_x ξ) − C sin(k_x ξ)] + … (odd in k_x)
//! ```
//!
//! (`Σ'`: half weight at `k_x = 0`; both signs of `k_x` folded onto `k_x ≥ 0`.) The step
//! `dk_x` follows the image criterion of the FFT route per `k_y`: the trapezoidal sum is
//! periodic in `x` with period `2π/dk_x`, and the images are damped by the smallest
//! attenuation in `x` of a wave at that `k_y`,
//!
//! ```text
//! att(k_y) = max( δ max(k_lo, k_y),  sqrt(max(0, k_y² − k_hi²)) )
//! dk_x     = min( 2π / (2 x_max + ln(1/alias_tolerance)/att),  wrap_safety_fraction π / x_max )
//! ```
//!
//! so that evanescent `k_y` (most of the table at low frequencies) need few nodes.
//!
//! # Tails
//!
//! The fine step is needed over the poles only, `k_x ≤ k_poles` (the upper edge of the
//! widest dense band, [`PoleBand::dense_interval`]); beyond, the integrand is smooth and its
//! spatial form is the evanescent near field, which decays at least as
//! `exp(−sqrt(k² − k_hi²) |x|)`: a step with the image criterion of that decay serves, up to
//! the Nyquist step `π / x_max` of the farthest receiver. Each sum is split by a C^∞
//! partition of unity into levels whose steps grow by `TAIL_STEP_GROWTH`: level `i` sums
//! `w_i ·` integrand, the weights rising and falling smoothly (`smooth_step_down`) so that
//! no level has an end correction; a blend of width `L` spreads the coarser level's images
//! by the transform of the step, which falls as `exp(−sqrt(2 L d))` at the image distance
//! `d` (`TAIL_WINDOW_RADIANS`). On table 4.7 the `k_y = 0` row of the lowest frequency
//! falls from 3.7·10⁵ nodes to 3·10³. Receivers
//! at a depth use their own kernel, without asymptote (it decays as `exp(−k|Δz|)`), summed
//! up to `max(K, n_e/|Δz|)`, where their integrand has decayed by the `n_e` nepers
//! ([`crate::transfer::TransferGridParams::evanescent_nepers`]) beyond which the table drops
//! evanescent waves in `k_y` as well.

use super::kernel_table::KernelTable;
use crate::interaction::{BemWorkspace, InteractionError, StripMesh};
use crate::road::{road_impedance, RoadSection};
use crate::soil::green_2p5d::{bessel_k0, bessel_k1};
use crate::soil::grid::{gauss_legendre, Asymptote, PoleBand};
use crate::soil::{AxisymmetricKernel, Green2p5dParams, GreenWarning};
use num_complex::Complex64;
use std::f64::consts::PI;

/// Gauss–Legendre nodes of an element integral of the asymptote near its singularity.
const NEAR_NODES: usize = 16;
/// Gauss–Legendre nodes of an element integral of the asymptote far from it
/// (`2Δ < ξ ≤ 8Δ`): four nodes, relative error `~ (Δ/2ξ)⁸/10⁴`. The midpoint rule used before
/// erred by `(Δ/ξ)²/24`, 4.6e-3 of the asymptote's part of the flexibility at `ξ = 3Δ`, which
/// left 1.5–2.5e-3 of the peak of h̃ on table 4.7 at 25–35 Hz
/// (`transfer::site::tests::layered_site_matches_the_reference_route`).
const FAR_NODES: usize = 4;
/// Nodes beyond `ξ > 8Δ` (the receivers): two, relative error `~ (Δ/ξ)⁴/270 ≤ 1e-7`.
const DISTANT_NODES: usize = 2;
/// An element is "far" beyond this many element widths from `x = 0`...
const FAR_ELEMENT_WIDTHS: f64 = 2.0;
/// ... and "distant" beyond this many.
const DISTANT_ELEMENT_WIDTHS: f64 = 8.0;

/// The subtracted asymptote of one `(k_y, ω)` (module doc).
#[derive(Debug, Clone, Copy)]
struct Subtraction {
    a_z: Complex64,
    d_z: Complex64,
    a_r: Complex64,
    d_r: Complex64,
    q: f64,
    ky: f64,
}

impl Subtraction {
    /// `[x, y, z]` components of the asymptote's spatial form at `x`.
    fn spatial(&self, x: f64) -> [Complex64; 3] {
        let (q, ax) = (self.q, x.abs());
        let e = (-q * ax).exp();
        let (k0, xk1) = if ax == 0.0 {
            (0.0, 1.0 / q) // K₀'s logarithm is integrable; the nodes never sit at 0
        } else {
            (bessel_k0(q * ax), ax * bessel_k1(q * ax))
        };
        let z = self.a_z * (k0 / PI) + self.d_z * (xk1 / (PI * q));
        let xc = self.a_r * (0.5 * x.signum() * e) + self.d_r * (x * e / (4.0 * q));
        let yc = self.a_r * Complex64::new(0.0, self.ky * e / (2.0 * q))
            + self.d_r * Complex64::new(0.0, self.ky * (1.0 + q * ax) * e / (4.0 * q * q * q));
        [xc, yc, z]
    }
}

/// Quadrature rules of the element integrals.
struct Rules {
    near: (Vec<f64>, Vec<f64>),
    far: (Vec<f64>, Vec<f64>),
    distant: (Vec<f64>, Vec<f64>),
}

impl Rules {
    fn new() -> Self {
        Self {
            near: gauss_legendre(NEAR_NODES),
            far: gauss_legendre(FAR_NODES),
            distant: gauss_legendre(DISTANT_NODES),
        }
    }

    /// `∫_lo^hi asymptote(x) dx`, split at the singularity `x = 0` with `x = h s⁴` on each side.
    fn integrate(&self, sub: &Subtraction, lo: f64, hi: f64, delta: f64) -> [Complex64; 3] {
        let mut out = [Complex64::new(0.0, 0.0); 3];
        let mut add = |v: [Complex64; 3], w: f64| {
            for c in 0..3 {
                out[c] += v[c] * w;
            }
        };
        if lo < 0.0 && hi > 0.0 {
            for (end, sign) in [(hi, 1.0), (-lo, -1.0)] {
                for (xi, wi) in self.near.0.iter().zip(&self.near.1) {
                    let s = 0.5 * (xi + 1.0);
                    let x = end * s.powi(4);
                    add(sub.spatial(sign * x), 0.5 * wi * end * 4.0 * s.powi(3));
                }
            }
        } else {
            let distance = lo.abs().min(hi.abs());
            let (nodes, weights) = if distance > DISTANT_ELEMENT_WIDTHS * delta {
                &self.distant
            } else if distance > FAR_ELEMENT_WIDTHS * delta {
                &self.far
            } else {
                &self.near
            };
            let (mid, half) = (0.5 * (lo + hi), 0.5 * (hi - lo));
            for (xi, wi) in nodes.iter().zip(weights) {
                add(sub.spatial(mid + half * xi), wi * half);
            }
        }
        out
    }
}

/// One group of receivers sharing a kernel: indices into the receiver list and distances.
pub(crate) struct ReceiverGroup<'a> {
    pub kernel: &'a (dyn AxisymmetricKernel + 'a),
    /// The kernel is not the impedance (surface) kernel: summed without the asymptote up to
    /// where `exp(−k |Δz|)` has decayed (buried receivers, loads below the surface).
    pub own_kernel: bool,
    pub indices: Vec<usize>,
    pub x_m: Vec<f64>,
}

/// Everything one frequency needs, fixed over its `k_y`.
pub(crate) struct FrequencySetup<'a> {
    pub surface: &'a (dyn AxisymmetricKernel + 'a),
    pub groups: &'a [ReceiverGroup<'a>],
    pub road: &'a RoadSection,
    pub mesh: StripMesh,
    pub x_source_m: f64,
    pub x_max_m: f64,
    pub params: Green2p5dParams,
    pub n_receivers: usize,
    pub kernel_points_per_pole_width: f64,
    pub kernel_points_per_k_hi: f64,
    /// Decay `n_e` [nepers] at which the sums of an own kernel end (module doc).
    pub evanescent_nepers: f64,
}

/// Results of one frequency.
pub(crate) struct DirectBlock {
    pub values: Vec<[Complex64; 3]>,
    pub kk_s: Vec<[Complex64; 2]>,
    pub n_nodes_max: usize,
    pub kk_s_at_ky0: nalgebra::Matrix2<Complex64>,
    pub warnings: Vec<GreenWarning>,
}

/// `h̃` at every `(k_y, receiver)` of one frequency by the direct route (module doc).
/// Compiled for AVX2 as well as the baseline and chosen at run time (as
/// `moving_load::nodes`): the same operations in the same order, no fused multiply–add, so
/// the same bits on every machine.
#[multiversion::multiversion(targets("x86_64+avx+avx2", "x86_64+avx"))]
pub(crate) fn direct_frequency(
    setup: &FrequencySetup,
    omega: f64,
    ky: &[f64],
) -> Result<DirectBlock, InteractionError> {
    let w = Complex64::new(omega, 0.0);
    let band = PoleBand::new(&setup.surface, w);
    let p = &setup.params;
    let asymptote = Asymptote::find(
        &setup.surface,
        w,
        p.k_max_factor * band.k_hi,
        p.asymptote_tolerance,
        p.max_k_max_doublings,
    );
    let mut warnings = Vec::new();
    if !asymptote.converged {
        warnings.push(GreenWarning::AsymptoteNotReached {
            frequency_hz: omega / (2.0 * PI),
            k_max: asymptote.k_max,
        });
    }
    let a = band.k_hi;
    let d_z = asymptote.c_z + 0.5 * a * a * asymptote.a_z;
    let d_r = asymptote.c_r + a * a * asymptote.a_r;
    // The sums end where the kernel has reached the asymptote they subtract (module doc).
    let k_sum = sum_end(
        &setup.surface,
        w,
        &asymptote,
        p.k_max_factor * band.k_hi,
        SUM_END_TOLERANCE,
    );
    let mesh = setup.mesh;
    let n = mesh.n_elements;
    let delta = mesh.element_width_m();
    let rules = Rules::new();
    let zero = Complex64::new(0.0, 0.0);
    let ky_last = ky.last().copied().unwrap_or(0.0);
    // The coarse step of the tails; the sums end at the first node beyond their limit.
    let dkx_max = p.wrap_safety_fraction * PI / setup.x_max_m;
    let table = |kernel, band: &PoleBand, k_end: f64| {
        KernelTable::new(
            kernel,
            band,
            w,
            (k_end + dkx_max.max(PI / setup.x_max_m)).hypot(ky_last),
            setup.kernel_points_per_pole_width,
            setup.kernel_points_per_k_hi,
        )
    };
    let surface_table = table(setup.surface, &band, k_sum);
    // Each own kernel is tabulated on its own pole band (its soil may be slower).
    let own_bands: Vec<Option<PoleBand>> = setup
        .groups
        .iter()
        .map(|g| g.own_kernel.then(|| PoleBand::new(&g.kernel, w)))
        .collect();
    let buried_tables: Vec<Option<KernelTable>> = setup
        .groups
        .iter()
        .zip(&own_bands)
        .map(|(g, b)| {
            b.as_ref()
                .map(|b| table(g.kernel, b, own_sum_end(g, k_sum, setup.evanescent_nepers)))
        })
        .collect();
    // The image criterion of the k_x step takes the widest band of all kernels.
    let wide = own_bands.iter().flatten().fold(band, |a, b| PoleBand {
        k_lo: a.k_lo.min(b.k_lo),
        k_hi: a.k_hi.max(b.k_hi),
        relative_width: a.relative_width.min(b.relative_width),
        branch_points: a.branch_points,
    });
    // Past every pole: the fine step is needed below `k_poles` only (module doc, "Tails").
    let k_poles = wide.dense_interval().1;
    let alias_nepers = (1.0 / p.alias_tolerance).ln();
    let mut values = vec![[zero; 3]; ky.len() * setup.n_receivers];
    let mut bem = BemWorkspace::new(mesh);
    let mut kk_s_at_ky0 = nalgebra::Matrix2::zeros();
    let mut kk_s = Vec::with_capacity(ky.len());
    let mut n_nodes_max = 0;
    let mut cos_d = vec![[0.0; COSINE_LANES]; n];
    let mut t_plus = Vec::with_capacity(n / 2);
    let mut t_minus = Vec::with_capacity(n / 2);
    let mut h = Vec::new();
    // Receiver phases exp(i k_x x_r) and their steps, per sum.
    let (mut phase, mut rot): (Vec<Complex64>, Vec<Complex64>) = (Vec::new(), Vec::new());
    // k and the kernel at the nodes of one sum (`KernelTable::eval_nodes`).
    let (mut node_k, mut node_g) = (Vec::new(), Vec::new());
    let mut surface_rem: Vec<Remainders> = Vec::new();
    let mut own_rem: Vec<Remainders> = Vec::new();
    // The surface remainders of `h_x`, `h_y` serve surface receivers only.
    let surface_receivers = setup.groups.iter().any(|g| !g.own_kernel);
    for (row, &k_y) in ky.iter().enumerate() {
        let att = (wide.relative_width * wide.k_lo.max(k_y))
            .max((k_y * k_y - wide.k_hi * wide.k_hi).max(0.0).sqrt());
        let image_length = 2.0 * setup.x_max_m + (1.0 / p.alias_tolerance).ln() / att;
        let dkx = (2.0 * PI / image_length).min(dkx_max);
        let q = (k_y * k_y + a * a).sqrt();
        let sub = Subtraction {
            a_z: asymptote.a_z,
            d_z,
            a_r: asymptote.a_r,
            d_r,
            q,
            ky: k_y,
        };
        let surface_grids = sub_grids(
            dkx,
            dkx_max,
            k_poles,
            wide.k_hi,
            k_sum,
            setup.x_max_m,
            alias_nepers,
        );
        n_nodes_max = n_nodes_max.max(surface_grids.iter().map(|g| g.m1 + 1 - g.m0).sum());
        surface_rem.clear();
        for g in &surface_grids {
            let mut r = Remainders::default();
            let mut half_angle = UnitRotation::new(g.m0, 0.5 * g.h * delta);
            surface_table.eval_nodes(g.h, (g.m0, g.m1), k_y, &mut node_k, &mut node_g);
            for ((m, &k), &[g_uz, g_ur]) in (g.m0..=g.m1).zip(&node_k).zip(&node_g) {
                let kx = m as f64 * g.h;
                // One division per node for the asymptote's powers of 1/sqrt(k_x² + q²).
                let inv_sq = 1.0 / (kx * kx + q * q).sqrt();
                let inv_den = inv_sq * inv_sq;
                let half = half_angle.next();
                let s = element_factor(kx, delta, half.im) * g.weight(m);
                r.cos_element
                    .push((half.re - half.im) * (half.re + half.im));
                r.z.push((g_uz - sub.a_z * inv_sq - sub.d_z * (inv_den * inv_sq)) * s);
                if !surface_receivers {
                    continue;
                }
                let (cx, cy) = direction_cosines(kx, k_y, k);
                let i = Complex64::new(0.0, 1.0);
                let (a_r, d_r) = (sub.a_r * inv_den, sub.d_r * (inv_den * inv_den));
                r.x.push(i * (g_ur * cx - (a_r + d_r) * kx) * s);
                r.y.push(i * (g_ur * cy - (a_r + d_r) * k_y) * s);
            }
            surface_rem.push(r);
        }
        // Flexibility, module doc.
        let flex = bem.flexibility_mut();
        for (d, f) in flex.iter_mut().enumerate() {
            let c = d as f64 * delta;
            *f = rules.integrate(&sub, c - 0.5 * delta, c + 0.5 * delta, delta)[2];
        }
        for r in &surface_rem {
            add_cosine_sums(flex, &mut cos_d, &r.z, &r.cos_element);
        }
        let kk_r = road_impedance(setup.road, k_y, omega);
        bem.solve_flexibility(&kk_r, setup.x_source_m, k_y, omega)?;
        if row == 0 {
            kk_s_at_ky0 = *bem.kk_s();
        }
        kk_s.push([bem.kk_s()[(0, 0)], bem.kk_s()[(1, 1)]]);
        let t = bem.tractions();
        t_plus.clear();
        t_minus.clear();
        for p in 0..n / 2 {
            t_plus.push(t[p] + t[n - 1 - p]);
            t_minus.push(t[p] - t[n - 1 - p]);
        }
        let t_middle = if n % 2 == 1 { t[n / 2] } else { zero };
        for (group, buried_table) in setup.groups.iter().zip(&buried_tables) {
            let n_r = group.x_m.len();
            h.clear();
            h.resize(n_r, [zero; 3]);
            let (grids, rem) = match buried_table {
                Some(table) => {
                    let k_end = own_sum_end(group, k_sum, setup.evanescent_nepers);
                    let grids = sub_grids(
                        dkx,
                        dkx_max,
                        k_poles,
                        wide.k_hi,
                        k_end,
                        setup.x_max_m,
                        alias_nepers,
                    );
                    own_rem.clear();
                    for g in &grids {
                        let mut r = Remainders::default();
                        let mut half_angle = UnitRotation::new(g.m0, 0.5 * g.h * delta);
                        table.eval_nodes(g.h, (g.m0, g.m1), k_y, &mut node_k, &mut node_g);
                        for ((m, &k), &[g_uz, g_ur]) in (g.m0..=g.m1).zip(&node_k).zip(&node_g) {
                            let kx = m as f64 * g.h;
                            let s = element_factor(kx, delta, half_angle.next().im) * g.weight(m);
                            let (cx, cy) = direction_cosines(kx, k_y, k);
                            let i = Complex64::new(0.0, 1.0);
                            r.z.push(g_uz * s);
                            r.x.push(i * g_ur * (cx * s));
                            r.y.push(i * g_ur * (cy * s));
                        }
                        own_rem.push(r);
                    }
                    (grids, &own_rem)
                }
                None => (surface_grids.clone(), &surface_rem),
            };
            for (g, r) in grids.iter().zip(rem) {
                // The surface remainders hold h_x, h_y only when a surface group reads them.
                debug_assert_eq!(r.x.len(), r.z.len());
                // exp(i k_x x_j) = exp(i k_x x_0) exp(i k_x Δ)^j, both advanced by one step
                // per node from the grid's first node.
                let k0 = g.m0 as f64 * g.h;
                let step_el = Complex64::from_polar(1.0, g.h * delta);
                let step_first = Complex64::from_polar(1.0, g.h * mesh.centre_m(0));
                let mut rot_el = Complex64::from_polar(1.0, k0 * delta);
                let mut e_first = Complex64::from_polar(1.0, k0 * mesh.centre_m(0));
                rot.clear();
                rot.extend(
                    group
                        .x_m
                        .iter()
                        .map(|&xr| Complex64::from_polar(1.0, g.h * xr)),
                );
                phase.clear();
                phase.extend(
                    group
                        .x_m
                        .iter()
                        .map(|&xr| Complex64::from_polar(1.0, k0 * xr)),
                );
                for ((vz, vx), vy) in r.z.iter().zip(&r.x).zip(&r.y) {
                    // C = Σ_j t_j cos(k_x x_j), Sn = Σ_j t_j sin(k_x x_j), by mirror pairs
                    // x_{N−1−p} = −x_p.
                    let mut e = e_first;
                    let (mut cc, mut ss) = (t_middle, zero);
                    for (tp, tm) in t_plus.iter().zip(&t_minus) {
                        cc += tp * e.re;
                        ss += tm * e.im;
                        e *= rot_el;
                    }
                    e_first *= step_first;
                    rot_el *= step_el;
                    // h_x += i v_x (Sn cos − C sin), h_y,z += v_y,z (C cos + Sn sin) at
                    // k_x x_r: the node's products first, then two real factors per receiver.
                    let ivx = Complex64::new(-vx.im, vx.re);
                    let at_cos = [ivx * ss, vy * cc, vz * cc];
                    let at_sin = [-(ivx * cc), vy * ss, vz * ss];
                    for ((hr, ph), rr) in h.iter_mut().zip(phase.iter_mut()).zip(&rot) {
                        let (c, s) = (ph.re, ph.im);
                        for ((hc, ac), bc) in hr.iter_mut().zip(at_cos).zip(at_sin) {
                            *hc += ac * c + bc * s;
                        }
                        *ph *= rr;
                    }
                }
            }
            if !group.own_kernel {
                for (ir, &xr) in group.x_m.iter().enumerate() {
                    for (j, tj) in t.iter().enumerate() {
                        let s = xr - mesh.centre_m(j);
                        let v = rules.integrate(&sub, s - 0.5 * delta, s + 0.5 * delta, delta);
                        for c in 0..3 {
                            h[ir][c] += tj * v[c];
                        }
                    }
                }
            }
            for (ir, &index) in group.indices.iter().enumerate() {
                values[row * setup.n_receivers + index] = h[ir];
            }
        }
    }
    Ok(DirectBlock {
        values,
        kk_s,
        n_nodes_max,
        kk_s_at_ky0,
        warnings,
    })
}

/// The remainders of one sub-grid, times the element factor and the node weight.
#[derive(Default)]
struct Remainders {
    z: Vec<Complex64>,
    x: Vec<Complex64>,
    y: Vec<Complex64>,
    /// `cos(k_x Δ)` at the nodes (surface kernel: the flexibility's cosine recurrences).
    cos_element: Vec<f64>,
}

/// `exp(i m θ)` for `m = m0, m0 + 1, …` by one complex product per step, taken afresh from
/// `sin`/`cos` every [`ROTATION_RESTART`] steps: the products drift by about an ulp each, so
/// the error stays below `ROTATION_RESTART` ulps (≤ 1e-14), against a `sin` call per node.
struct UnitRotation {
    theta: f64,
    m: usize,
    value: Complex64,
    step: Complex64,
}

/// Steps of [`UnitRotation`] between exact evaluations.
const ROTATION_RESTART: usize = 32;

impl UnitRotation {
    fn new(m0: usize, theta: f64) -> Self {
        Self {
            theta,
            m: m0,
            value: Complex64::from_polar(1.0, m0 as f64 * theta),
            step: Complex64::from_polar(1.0, theta),
        }
    }

    /// `exp(i m θ)` at the current `m`, then `m + 1`.
    #[inline]
    fn next(&mut self) -> Complex64 {
        let v = self.value;
        self.m += 1;
        self.value = if self.m % ROTATION_RESTART == 0 {
            Complex64::from_polar(1.0, self.m as f64 * self.theta)
        } else {
            v * self.step
        };
        v
    }
}

/// Nodes of one sum whose cosine recurrences run side by side ([`add_cosine_sums`]).
const COSINE_LANES: usize = 4;

/// `flex[d] += Σ_m r_m cos(m h δ d)`, `d = 0 … n−1`, over the nodes `m` of `grid` in ascending
/// order, `cos(dθ)` by the recurrence `cos(dθ) = 2 cos θ cos((d−1)θ) − cos((d−2)θ)`. The
/// recurrence is a chain of dependent operations per node; [`COSINE_LANES`] nodes run theirs
/// side by side (independent chains), and their terms are added to `flex[d]` in the order of
/// `m` as one node at a time would: the same operations in the same order, the same bits.
/// Inlined into each build of [`direct_frequency`].
#[inline(always)]
fn add_cosine_sums(
    flex: &mut [Complex64],
    cos_d: &mut [[f64; COSINE_LANES]],
    r_z: &[Complex64],
    cos_element: &[f64],
) {
    let n = cos_d.len();
    let mut chunks = r_z.chunks_exact(COSINE_LANES);
    for (i, rz) in chunks.by_ref().enumerate() {
        let c1: [f64; COSINE_LANES] = std::array::from_fn(|l| cos_element[i * COSINE_LANES + l]);
        cos_d[0] = [1.0; COSINE_LANES];
        if n > 1 {
            cos_d[1] = c1;
        }
        for d in 2..n {
            cos_d[d] = std::array::from_fn(|l| 2.0 * c1[l] * cos_d[d - 1][l] - cos_d[d - 2][l]);
        }
        for (f, c) in flex.iter_mut().zip(cos_d.iter()) {
            for l in 0..COSINE_LANES {
                *f += rz[l] * c[l];
            }
        }
    }
    let done = r_z.len() - chunks.remainder().len();
    for (rz, &c1) in chunks.remainder().iter().zip(&cos_element[done..]) {
        cos_d[0][0] = 1.0;
        if n > 1 {
            cos_d[1][0] = c1;
        }
        for d in 2..n {
            cos_d[d][0] = 2.0 * c1 * cos_d[d - 1][0] - cos_d[d - 2][0];
        }
        for (f, c) in flex.iter_mut().zip(cos_d.iter()) {
            *f += rz * c[0];
        }
    }
}

/// Nodes `k_x = m h`, `m = m0 … m1`, of one trapezoidal sum, with the partition of unity of
/// the module doc ("Tails").
#[derive(Debug, Clone, Copy)]
struct SubGrid {
    h: f64,
    m0: usize,
    m1: usize,
    /// `(k_a, k_b)`: the weight rises from 0 at `k_a` to 1 at `k_b` (`1 − w`).
    rise: Option<(f64, f64)>,
    /// `(k_a, k_b)`: the weight falls from 1 at `k_a` to 0 at `k_b` (`w`).
    fall: Option<(f64, f64)>,
}

impl SubGrid {
    /// Trapezoidal weight `h/π` (half at `k_x = 0`, both signs of `k_x` folded), windowed.
    fn weight(&self, m: usize) -> f64 {
        let kx = m as f64 * self.h;
        let mut weight = if m == 0 { 0.5 } else { 1.0 } * self.h / PI;
        if let Some((a, b)) = self.rise {
            weight *= 1.0 - smooth_step_down((kx - a) / (b - a));
        }
        if let Some((a, b)) = self.fall {
            weight *= smooth_step_down((kx - a) / (b - a));
        }
        weight
    }
}

/// A finer step is handed over to one at most this many times coarser.
const TAIL_STEP_GROWTH: f64 = 8.0;

/// A blend of width `L` is taken where the coarser sum's nearest image lies at `d` with
/// `L d ≥ TAIL_WINDOW_RADIANS`: the blend's transform falls as `exp(−sqrt(2 L d))`,
/// `exp(−20) = 2e-9` here (`transfer::site::tests::layered_site_matches_the_reference_route`
/// at 2 Hz).
const TAIL_WINDOW_RADIANS: f64 = 200.0;

/// The sums of one kernel up to `k_end` (module doc, "Tails"): the image step `dkx` up to
/// past the poles (`k_poles`), then steps growing by [`TAIL_STEP_GROWTH`] up to `h_max`, each
/// blended into the next; a level starting at `k` takes the step of the image criterion for
/// the evanescent decay `sqrt(k² − k_hi²)` of the slowest wave there
/// (`2π / (2 x_max + n_a / sqrt(k² − k_hi²))`, `n_a = ln(1/alias_tolerance)`).
fn sub_grids(
    dkx: f64,
    h_max: f64,
    k_poles: f64,
    k_hi: f64,
    k_end: f64,
    x_max_m: f64,
    alias_nepers: f64,
) -> Vec<SubGrid> {
    // Beyond the poles the sums only need the Nyquist step of the farthest receiver, with
    // images far enough for the evanescent field (below).
    let h_max = h_max.max(PI / x_max_m);
    let step_at = |k: f64, finer: f64| {
        let decay = (k * k - k_hi * k_hi).max(0.0).sqrt();
        let h = 2.0 * PI / (2.0 * x_max_m + alias_nepers / decay.max(f64::MIN_POSITIVE));
        h.min(h_max).min(TAIL_STEP_GROWTH * finer)
    };
    let mut grids = Vec::new();
    let (mut h, mut start, mut rise) = (dkx, 0.0, None);
    let mut k_a = k_poles;
    loop {
        let h_next = step_at(k_a, h);
        let k_b = k_a + TAIL_WINDOW_RADIANS / (2.0 * PI / h_next - x_max_m).max(x_max_m);
        if h_next <= 1.5 * h || k_b >= k_end {
            grids.push(SubGrid {
                h,
                m0: (start / h).floor() as usize,
                m1: (k_end / h).ceil() as usize,
                rise,
                fall: None,
            });
            return grids;
        }
        grids.push(SubGrid {
            h,
            m0: (start / h).floor() as usize,
            m1: (k_b / h).ceil() as usize,
            rise,
            fall: Some((k_a, k_b)),
        });
        (h, start, rise) = (h_next, k_a, Some((k_a, k_b)));
        k_a = k_b;
    }
}

/// The C^∞ step `1` for `t ≤ 0`, `0` for `t ≥ 1`, `φ(1 − t)/(φ(1 − t) + φ(t))` between,
/// `φ(t) = exp(−1/t)`.
fn smooth_step_down(t: f64) -> f64 {
    if t <= 0.0 {
        return 1.0;
    }
    if t >= 1.0 {
        return 0.0;
    }
    let (a, b) = ((-1.0 / (1.0 - t)).exp(), (-1.0 / t).exp());
    a / (a + b)
}

/// What the second-order subtraction may leave of `k G` where the sums end, relative to
/// `|A|`: chosen by `transfer::site::tests::layered_site_matches_the_reference_route`
/// (table 4.7, 2–10 Hz, where the thin top layer delays the asymptote): 1e-3 leaves
/// ≤ 2e-6 of the peak of h̃ there.
const SUM_END_TOLERANCE: f64 = 1e-3;

/// End `K` of the sums of the impedance kernel: doubling from `k_start`, the first `k` where
/// `|k G − A − C/k²| ≤ tolerance |A|` for both components (what the second-order
/// subtraction leaves; the `C/k²` term alone would push `K` to `~ 90 k_s` for 1e-4), and at
/// most the `k_max` at which `A` and `C` were taken.
fn sum_end(
    kernel: &impl AxisymmetricKernel,
    omega: Complex64,
    asymptote: &Asymptote,
    k_start: f64,
    tolerance: f64,
) -> f64 {
    let mut k = k_start;
    while k < asymptote.k_max {
        let g = kernel.vertical_force(k, omega);
        let residual = |g: Complex64, a: Complex64, c: Complex64| {
            (g * k - a - c / (k * k)).norm() / a.norm().max(f64::MIN_POSITIVE)
        };
        let worst = residual(g.uz, asymptote.a_z, asymptote.c_z).max(residual(
            g.ur,
            asymptote.a_r,
            asymptote.c_r,
        ));
        if worst <= tolerance {
            return k;
        }
        k *= 2.0;
    }
    k_start.max(asymptote.k_max)
}

/// End of the `k` sums of an own kernel: the impedance kernel's `K`, or where `exp(−k |Δz|)`
/// has decayed by `nepers` (`|Δz|` > 0, checked by the caller).
fn own_sum_end(group: &ReceiverGroup, k_sum: f64, nepers: f64) -> f64 {
    k_sum.max(nepers / group.kernel.source_receiver_separation_m())
}

/// `(k_x/k, k_y/k)`, `(0, 0)` at `k = 0`: one division.
#[inline]
fn direction_cosines(kx: f64, k_y: f64, k: f64) -> (f64, f64) {
    if k == 0.0 {
        (0.0, 0.0)
    } else {
        let inv_k = 1.0 / k;
        (kx * inv_k, k_y * inv_k)
    }
}

/// `∫_{−Δ/2}^{Δ/2} exp(i k_x x) dx = 2 sin(k_x Δ/2)/k_x`, given `sin(k_x Δ/2)`.
#[inline]
fn element_factor(kx: f64, delta: f64, sin_half: f64) -> f64 {
    let half = 0.5 * kx * delta;
    if half.abs() < 1e-8 {
        delta
    } else {
        delta * sin_half / half
    }
}
