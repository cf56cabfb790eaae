//! A second, independent route to the axisymmetric Green's functions of a layered soil, for
//! checks: slow, error-controlled, and sharing no grid code with [`crate::soil::green`].
//! [`green_2p5d_by_y_transform`] gives the 2.5D ones from the axisymmetric ones, by a route
//! that shares nothing with [`mod@crate::soil::green_2p5d`].
//!
//! # Scheme
//!
//! At the surface (source and receiver at `z = 0`) the layered kernel tends, for `k → ∞`, to
//! the kernel of a homogeneous half-space of the top layer's material
//! ([`HomogeneousHalfspace`], closed form): the layers below are felt through
//! `exp(−2 k h₁)` only. That half-space is subtracted in the wavenumber domain and its own
//! transform is added, so that
//!
//! ```text
//! u_z(r) = (1/2π) ∫₀^∞ k (G_z − G_z,top) J₀(k r) dk  +  u_z,top(r)
//! u_r(r) = (1/2π) ∫₀^∞ k (G_r − G_r,top) J₁(k r) dk  +  u_r,top(r)
//! ```
//!
//! where the first integrands decay exponentially. The half-space of the top layer has
//! `k G = A + C/k² + O(k⁻⁴)` (`A`, `C` by Richardson extrapolation of `k G` at
//! `k₁ = RICHARDSON_K_OVER_KS · |k_s|` and `2 k₁`); with `a = |k_s|` the terms
//!
//! ```text
//! A + C k/(k² + a²)^{3/2}       → (A/r + C e^{−a r}/a)          (J₀, [Gradshteyn & Ryzhik 2007] 6.511.1, 6.565.4)
//! A + C k²/(k² + a²)²           → (A/r + C (r/2) K₀(a r))       (J₁, 6.512.3, 6.565.4)
//! ```
//!
//! are subtracted from `k G_top` and transformed in closed form; the rest decays as `k⁻⁴`.
//! For a buried source or receiver (`Δz ≠ 0`) the kernel decays as `exp(−k |Δz|)` and is
//! integrated as it is.
//!
//! Each integral is computed by globally adaptive Gauss–Kronrod quadrature (7/15 points,
//! [Piessens et al. 1983]): the panel of largest error estimate `|K₁₅ − G₇|` is bisected
//! until the estimates sum to `tolerance` times the integral of the absolute integrand, per
//! component. The first partition only keeps panels from being blind to a narrow pole:
//! widths `min(π/r_max, δ · max(k, k_p,min))` with `δ` the damping of the poles. The
//! integration runs over `[0, K]`, `K` doubled until the integration-by-parts bound of the
//! tail, `|f(K)| sqrt(2/(π K r_min))/r_min`, is below the same tolerance.
//!
//! # References
//!
//! - [Gradshteyn & Ryzhik 2007] I. S. Gradshteyn, I. M. Ryzhik, Table of Integrals, Series,
//!   and Products, 7th ed., Academic Press.
//! - [Piessens et al. 1983] R. Piessens, E. de Doncker-Kapenga, C. W. Überhuber,
//!   D. K. Kahaner, QUADPACK, Springer. doi:10.1007/978-3-642-61786-7

mod y_transform;

pub use y_transform::{
    green_2p5d_by_y_transform, YTransform, Y_TRANSFORM_ORDER, Y_TRANSFORM_PANEL_M,
};

use super::green_2p5d::bessel_k0;
use super::halfspace::HomogeneousHalfspace;
use super::kernel::AxisymmetricKernel;
use super::{Base, LayeredKernel, SoilError, SoilProfile};
use num_complex::Complex64;
use std::cmp::Ordering;
use std::collections::BinaryHeap;
use std::f64::consts::PI;

/// Kronrod nodes on `[0, 1]` (the negatives are the other half), [Piessens et al. 1983].
const XGK: [f64; 8] = [
    0.991_455_371_120_812_6,
    0.949_107_912_342_758_5,
    0.864_864_423_359_769_1,
    0.741_531_185_599_394_4,
    0.586_087_235_467_691_1,
    0.405_845_151_377_397_2,
    0.207_784_955_007_898_5,
    0.0,
];
/// Kronrod weights of [`XGK`].
const WGK: [f64; 8] = [
    0.022_935_322_010_529_22,
    0.063_092_092_629_978_55,
    0.104_790_010_322_250_2,
    0.140_653_259_715_525_9,
    0.169_004_726_639_267_9,
    0.190_350_578_064_785_4,
    0.204_432_940_075_298_9,
    0.209_482_141_084_727_8,
];
/// Gauss weights of the 7-point rule on the odd Kronrod nodes `XGK[1], XGK[3], XGK[5], 0`.
const WG: [f64; 4] = [
    0.129_484_966_168_869_7,
    0.279_705_391_489_276_7,
    0.381_830_050_505_118_9,
    0.417_959_183_673_469_4,
];

/// Richardson extrapolation of the half-space's `k G` starts at this multiple of `|k_s|`:
/// the `O(k⁻⁴)` term left in `A` is `(|k_s|/k₁)⁴ ≈ 1e-12` relative.
const RICHARDSON_K_OVER_KS: f64 = 1e3;

/// Smallest relative pole width of the first partition (an undamped soil at a real
/// frequency has none; a complex frequency gives one).
const MIN_RELATIVE_WIDTH: f64 = 1e-3;

/// Parameters of the reference route.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReferenceParams {
    /// Target of the summed error estimates, relative to `∫ |integrand|` of each component.
    /// ```text (0, 1) ```
    pub tolerance: f64,
    /// Most panels of one adaptive integral. ```text ≥ 1 ```
    pub max_panels: usize,
}

impl Default for ReferenceParams {
    /// `tolerance = 1e-8`: tightening it a hundredfold moves `u_z` of table 4.7 at 8 m by
    /// less than 1e-7 relative at 2, 10, 31, 60 and 100 Hz, and the two routes of
    /// `soil::green::tests::table_4_7_matches_the_reference_route_at_every_frequency` agree
    /// to 4e-8 of the peak with a buried source.
    fn default() -> Self {
        Self {
            tolerance: 1e-8,
            max_panels: 400_000,
        }
    }
}

/// Errors of the reference route.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ReferenceError {
    /// The soil or the depths are not valid.
    #[error(transparent)]
    Soil(#[from] SoilError),
    /// A buried source and receiver at the same depth need a full-space subtraction, which
    /// this route does not have.
    #[error("source and receiver at the same depth {depth_m} m below the surface: the reference route handles the surface (both at 0) or different depths only")]
    SameDepthBelowSurface {
        /// The common depth \[m\].
        depth_m: f64,
    },
    /// A receiver distance is not finite and positive.
    #[error("receiver {index}: r = {r_m} m must be finite and > 0")]
    BadDistance {
        /// Index of the receiver.
        index: usize,
        /// Its distance \[m\].
        r_m: f64,
    },
}

/// The reference displacements at one frequency.
#[derive(Debug, Clone, PartialEq)]
pub struct ReferenceGreen {
    /// `u_z(r)` per receiver, up, per unit upward force \[m/N\].
    pub uz: Vec<Complex64>,
    /// `u_r(r)` per receiver, away from the axis \[m/N\].
    pub ur: Vec<Complex64>,
    /// Kernel evaluations spent.
    pub n_evaluations: usize,
    /// Whether every adaptive integral met its tolerance within `max_panels`.
    pub converged: bool,
}

/// Reference `u_z`, `u_r` at distances `r_m` of a unit upward force at `source_depth_m` in
/// `soil`, observed at `receiver_depth_m`, at the frequency `omega` (`Re ω ≥ 0`,
/// `Im ω ≤ 0`, damped soil or `Im ω < 0`); see the module doc.
pub fn reference_green(
    soil: &SoilProfile,
    source_depth_m: f64,
    receiver_depth_m: f64,
    r_m: &[f64],
    omega: Complex64,
    params: &ReferenceParams,
) -> Result<ReferenceGreen, ReferenceError> {
    for (index, &r) in r_m.iter().enumerate() {
        if !(r.is_finite() && r > 0.0) {
            return Err(ReferenceError::BadDistance { index, r_m: r });
        }
    }
    let kernel = LayeredKernel::new(soil, source_depth_m, receiver_depth_m)?;
    if source_depth_m != receiver_depth_m {
        let f = |k: f64| {
            let g = kernel.vertical_force(k, omega);
            [g.uz * k, g.ur * k]
        };
        let part = hankel(&f, &kernel, r_m, omega, params);
        return Ok(ReferenceGreen {
            uz: part.uz.iter().map(|v| v / (2.0 * PI)).collect(),
            ur: part.ur.iter().map(|v| v / (2.0 * PI)).collect(),
            ..part
        });
    }
    if source_depth_m != 0.0 {
        return Err(ReferenceError::SameDepthBelowSurface {
            depth_m: source_depth_m,
        });
    }
    let top = top_halfspace(soil);
    let mut result = reference_green_halfspace(&top, r_m, omega, params);
    if soil.layers().is_empty() {
        return Ok(result);
    }
    let f = |k: f64| {
        let (g, h) = (
            kernel.vertical_force(k, omega),
            top.vertical_force(k, omega),
        );
        [(g.uz - h.uz) * k, (g.ur - h.ur) * k]
    };
    let part = hankel(&f, &kernel, r_m, omega, params);
    for j in 0..r_m.len() {
        result.uz[j] += part.uz[j] / (2.0 * PI);
        result.ur[j] += part.ur[j] / (2.0 * PI);
    }
    result.n_evaluations += part.n_evaluations;
    result.converged &= part.converged;
    Ok(result)
}

/// The homogeneous half-space of the top layer's material (of the half-space itself for a
/// profile without layers).
pub fn top_halfspace(soil: &SoilProfile) -> HomogeneousHalfspace {
    let m = match (soil.layers().first(), soil.base()) {
        (Some(layer), _) => layer.material(),
        (None, Base::Halfspace(h)) => h.material(),
        (None, Base::Rigid) => unreachable!("a profile on a rigid base has a layer"),
    };
    HomogeneousHalfspace::new(m.density_kg_m3, m.cs_m_s, m.cp_m_s, m.beta_s, m.beta_p)
        .expect("a validated layer is a valid half-space")
}

/// Reference surface displacements of a homogeneous half-space (module doc, second-order
/// static subtraction).
pub fn reference_green_halfspace(
    soil: &HomogeneousHalfspace,
    r_m: &[f64],
    omega: Complex64,
    params: &ReferenceParams,
) -> ReferenceGreen {
    let (mu, _) = soil.complex_moduli(omega);
    let ks = (soil.density_kg_m3 * omega * omega / mu).sqrt().norm();
    let g = |k: f64| {
        let v = soil.vertical_force(k, omega);
        [v.uz * k, v.ur * k]
    };
    // k G = A + C/k² + E/k⁴: A = (4 g(2k₁) − g(k₁))/3, C = 4 k₁² (g(k₁) − g(2k₁))/3.
    let k1 = RICHARDSON_K_OVER_KS * ks;
    let (g1, g2) = (g(k1), g(2.0 * k1));
    let a_coef = [(4.0 * g2[0] - g1[0]) / 3.0, (4.0 * g2[1] - g1[1]) / 3.0];
    let c_coef = [
        4.0 * k1 * k1 * (g1[0] - g2[0]) / 3.0,
        4.0 * k1 * k1 * (g1[1] - g2[1]) / 3.0,
    ];
    let a = ks;
    let f = |k: f64| {
        let v = g(k);
        let s = k * k + a * a;
        [
            v[0] - a_coef[0] - c_coef[0] * (k / (s * s.sqrt())),
            v[1] - a_coef[1] - c_coef[1] * (k * k / (s * s)),
        ]
    };
    let part = hankel(&f, soil, r_m, omega, params);
    let uz = r_m
        .iter()
        .zip(&part.uz)
        .map(|(&r, v)| (v + a_coef[0] / r + c_coef[0] * ((-a * r).exp() / a)) / (2.0 * PI))
        .collect();
    let ur = r_m
        .iter()
        .zip(&part.ur)
        .map(|(&r, v)| (v + a_coef[1] / r + c_coef[1] * (0.5 * r * bessel_k0(a * r))) / (2.0 * PI))
        .collect();
    ReferenceGreen { uz, ur, ..part }
}

/// `∫₀^∞ f_z(k) J₀(k r) dk` and `∫₀^∞ f_r(k) J₁(k r) dk` for every `r` (module doc).
fn hankel(
    f: &dyn Fn(f64) -> [Complex64; 2],
    kernel: &impl AxisymmetricKernel,
    r_m: &[f64],
    omega: Complex64,
    params: &ReferenceParams,
) -> ReferenceGreen {
    let n_r = r_m.len();
    let r_max = r_m.iter().fold(0.0_f64, |a, &r| a.max(r));
    let r_min = r_m.iter().fold(f64::INFINITY, |a, &r| a.min(r));
    let w = omega.norm();
    let delta = (kernel.min_damping_ratio() + omega.im.abs() / w).max(MIN_RELATIVE_WIDTH);
    let k_floor = w / kernel.max_compressional_velocity_m_s();
    let integrand = |k: f64, out: &mut [Complex64]| {
        let v = f(k);
        for (j, &r) in r_m.iter().enumerate() {
            out[j] = v[0] * libm::j0(k * r);
            out[n_r + j] = v[1] * libm::j1(k * r);
        }
    };
    let partition = |a: f64, b: f64| {
        let mut edges = vec![a];
        let mut k = a;
        while k < b {
            k = (k + (PI / r_max).min(delta * k.max(k_floor))).min(b);
            edges.push(k);
        }
        edges
    };
    // Past every pole and branch point: twice the slowest wave's wavenumber.
    let mut k_end = 2.0 * w / kernel.min_shear_velocity_m_s();
    let first = adaptive(
        &integrand,
        2 * n_r,
        &partition(0.0, k_end),
        params.tolerance,
        params.max_panels,
    );
    let mut values = first.values;
    let mut n_evaluations = first.n_evaluations;
    let mut converged = first.converged;
    let scale = first.scale;
    let min_scale = scale.iter().fold(f64::INFINITY, |a, &s| a.min(s));
    loop {
        let v = f(k_end);
        let tail = v[0].norm().max(v[1].norm()) * (2.0 / (PI * k_end * r_min)).sqrt() / r_min;
        if tail <= params.tolerance * min_scale {
            break;
        }
        let more = adaptive_with_scale(
            &integrand,
            2 * n_r,
            &partition(k_end, 2.0 * k_end),
            params.tolerance,
            params.max_panels,
            &scale,
        );
        for (a, b) in values.iter_mut().zip(&more.values) {
            *a += b;
        }
        n_evaluations += more.n_evaluations;
        converged &= more.converged;
        k_end *= 2.0;
    }
    ReferenceGreen {
        uz: values[..n_r].to_vec(),
        ur: values[n_r..].to_vec(),
        n_evaluations,
        converged,
    }
}

/// An adaptive integral of a vector of `n` components (module doc).
#[derive(Debug, Clone, PartialEq)]
pub struct AdaptiveIntegral {
    /// `∫ f_c` per component.
    pub values: Vec<Complex64>,
    /// `∫ |f_c|` per component over the first partition (the error scale).
    pub scale: Vec<f64>,
    /// Evaluations of `f`.
    pub n_evaluations: usize,
    /// Whether the summed error estimates met the tolerance within `max_panels`.
    pub converged: bool,
}

/// `∫ f` over `[edges[0], edges[last]]` by globally adaptive Gauss–Kronrod 7/15, starting
/// from the panels between consecutive `edges`; `f(x, out)` writes the `n` components at `x`.
/// The error estimates `|K₁₅ − G₇|` are divided by `∫ |f_c|` of each component and summed
/// over the panels until the sum is below `params.tolerance`.
pub fn integrate_adaptive(
    f: &dyn Fn(f64, &mut [Complex64]),
    n: usize,
    edges: &[f64],
    params: &ReferenceParams,
) -> AdaptiveIntegral {
    let a = adaptive(f, n, edges, params.tolerance, params.max_panels);
    AdaptiveIntegral {
        values: a.values,
        scale: a.scale,
        n_evaluations: a.n_evaluations,
        converged: a.converged,
    }
}

/// As [`integrate_adaptive`], with the error scale of each component given (for a piece of
/// an integral whose scale is set by the rest).
pub fn integrate_adaptive_scaled(
    f: &dyn Fn(f64, &mut [Complex64]),
    n: usize,
    edges: &[f64],
    params: &ReferenceParams,
    scale: &[f64],
) -> AdaptiveIntegral {
    let a = adaptive_with_scale(f, n, edges, params.tolerance, params.max_panels, scale);
    AdaptiveIntegral {
        values: a.values,
        scale: a.scale,
        n_evaluations: a.n_evaluations,
        converged: a.converged,
    }
}

/// One panel of the adaptive quadrature.
struct Panel {
    a: f64,
    b: f64,
    value: Vec<Complex64>,
    error: f64,
}

impl PartialEq for Panel {
    fn eq(&self, other: &Self) -> bool {
        self.error == other.error
    }
}
impl Eq for Panel {}
impl PartialOrd for Panel {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}
impl Ord for Panel {
    fn cmp(&self, other: &Self) -> Ordering {
        self.error.total_cmp(&other.error)
    }
}

/// Result of one adaptive integral.
struct Adaptive {
    values: Vec<Complex64>,
    /// `∫ |integrand|` per component (K15 on the first partition).
    scale: Vec<f64>,
    n_evaluations: usize,
    converged: bool,
}

/// Gauss–Kronrod 7/15 on `[a, b]`: the K15 value, the |K15 − G7| per component, and the K15
/// integral of the absolute values.
fn gauss_kronrod(
    f: &dyn Fn(f64, &mut [Complex64]),
    n: usize,
    a: f64,
    b: f64,
    buffer: &mut [Complex64],
) -> (Vec<Complex64>, Vec<f64>, Vec<f64>) {
    let (mid, half) = (0.5 * (a + b), 0.5 * (b - a));
    let zero = Complex64::new(0.0, 0.0);
    let mut kronrod = vec![zero; n];
    let mut gauss = vec![zero; n];
    let mut abs = vec![0.0; n];
    for (i, (&x, &wk)) in XGK.iter().zip(&WGK).enumerate() {
        let wg = if i % 2 == 1 { WG[i / 2] } else { 0.0 };
        let signs: &[f64] = if x == 0.0 { &[1.0] } else { &[1.0, -1.0] };
        for &s in signs {
            f(mid + s * half * x, buffer);
            for c in 0..n {
                kronrod[c] += buffer[c] * wk;
                gauss[c] += buffer[c] * wg;
                abs[c] += buffer[c].norm() * wk;
            }
        }
    }
    let error = (0..n)
        .map(|c| ((kronrod[c] - gauss[c]) * half).norm())
        .collect();
    (
        kronrod.iter().map(|v| v * half).collect(),
        error,
        abs.iter().map(|v| v * half).collect(),
    )
}

fn adaptive(
    f: &dyn Fn(f64, &mut [Complex64]),
    n: usize,
    edges: &[f64],
    tolerance: f64,
    max_panels: usize,
) -> Adaptive {
    let mut buffer = vec![Complex64::new(0.0, 0.0); n];
    let mut scale = vec![0.0; n];
    for w in edges.windows(2) {
        let (_, _, abs) = gauss_kronrod(f, n, w[0], w[1], &mut buffer);
        for (s, a) in scale.iter_mut().zip(abs) {
            *s += a;
        }
    }
    for s in &mut scale {
        *s = s.max(f64::MIN_POSITIVE);
    }
    let mut result = adaptive_with_scale(f, n, edges, tolerance, max_panels, &scale);
    result.n_evaluations += 15 * (edges.len() - 1);
    result
}

fn adaptive_with_scale(
    f: &dyn Fn(f64, &mut [Complex64]),
    n: usize,
    edges: &[f64],
    tolerance: f64,
    max_panels: usize,
    scale: &[f64],
) -> Adaptive {
    let mut buffer = vec![Complex64::new(0.0, 0.0); n];
    let normalized = |error: &[f64]| {
        error
            .iter()
            .zip(scale)
            .map(|(e, s)| e / s)
            .fold(0.0, f64::max)
    };
    let mut heap = BinaryHeap::new();
    let mut total = 0.0;
    for w in edges.windows(2) {
        let (value, error, _) = gauss_kronrod(f, n, w[0], w[1], &mut buffer);
        let error = normalized(&error);
        total += error;
        heap.push(Panel {
            a: w[0],
            b: w[1],
            value,
            error,
        });
    }
    let mut n_evaluations = 15 * (edges.len() - 1);
    while total > tolerance && heap.len() < max_panels {
        let worst = heap.pop().expect("at least one panel");
        total -= worst.error;
        let m = 0.5 * (worst.a + worst.b);
        for (a, b) in [(worst.a, m), (m, worst.b)] {
            let (value, error, _) = gauss_kronrod(f, n, a, b, &mut buffer);
            let error = normalized(&error);
            total += error;
            heap.push(Panel { a, b, value, error });
        }
        n_evaluations += 30;
    }
    let mut values = vec![Complex64::new(0.0, 0.0); n];
    for p in heap.iter() {
        for (v, x) in values.iter_mut().zip(&p.value) {
            *v += x;
        }
    }
    Adaptive {
        values,
        scale: scale.to_vec(),
        n_evaluations,
        converged: total <= tolerance,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// K15 integrates polynomials of degree ≤ 22 exactly, G7 those of degree ≤ 13: the error
    /// estimate of x¹³ vanishes and ∫₀¹ x²² dx = 1/23.
    #[test]
    fn gauss_kronrod_constants() {
        let mut buffer = vec![Complex64::new(0.0, 0.0); 2];
        let f = |x: f64, out: &mut [Complex64]| {
            out[0] = Complex64::from(x.powi(22));
            out[1] = Complex64::from(x.powi(13));
        };
        let (value, error, _) = gauss_kronrod(&f, 2, 0.0, 1.0, &mut buffer);
        assert!((value[0].re - 1.0 / 23.0).abs() < 1e-15, "{}", value[0]);
        assert!((value[1].re - 1.0 / 14.0).abs() < 1e-15, "{}", value[1]);
        assert!(error[1] < 1e-15, "{}", error[1]);
    }
}
