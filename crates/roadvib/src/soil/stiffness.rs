//! Exact dynamic stiffness matrices of layers and of the half-space for P-SV waves in the
//! `(k, ω)` domain [Kausel & Roësset 1981], assembled and solved for a vertical point load at
//! any depth: [`LayeredKernel`], the kernel of [`crate::soil::kernel`].
//!
//! # Symbols
//!
//! | code      | symbol                         | meaning                                 | unit  |
//! |-----------|--------------------------------|-----------------------------------------|-------|
//! | `k`       | `k = k_r`                      | horizontal (radial) wavenumber          | rad/m |
//! | `omega`   | `ω`                            | circular frequency, may be complex      | rad/s |
//! | `mu`      | `μ* = μ (1 + 2 i β_s sgn Re ω)` | complex shear modulus                   | Pa    |
//! | `m`       | `(λ+2μ)* = ρ C_p² (1 + 2 i β_p sgn Re ω)` | complex constrained modulus  | Pa    |
//! | `ks2`     | `k_s² = ρ ω² / μ*`             | shear wavenumber squared                | 1/m²  |
//! | `kp2`     | `k_p² = ρ ω² / (λ+2μ)*`        | compressional wavenumber squared        | 1/m²  |
//! | `nu_s`    | `ν_s = sqrt(k² − k_s²)`, `Re ≥ 0` | vertical S exponent                  | 1/m   |
//! | `nu_p`    | `ν_p = sqrt(k² − k_p²)`, `Re ≥ 0` | vertical P exponent                  | 1/m   |
//! | `c`       | `2k² − k_s²`                   |                                         | 1/m²  |
//! | `h`       | layer thickness                |                                         | m     |
//!
//! # Convention (mapping to [`crate::soil::kernel`])
//!
//! The plane-wave component of the 3D field along `k = (k, 0)` varies as `exp(−i k x)`
//! (the inverse of the space transform of [`crate::fourier`]). With `z` up, the P-SV
//! unknowns and nodal forces per interface are
//!
//! ```text
//! ũ_x = i U,   ũ_z = W,          σ̃_xz = i T,   σ̃_zz = S,          external force (i F_x, F_z)
//! ```
//!
//! so that every coefficient is a function of `k²`, `ν²` and `k` with no factor `i` left,
//! and the stiffness matrices are symmetric. By the kernel contract `ũ_x = i (k_x/k) G_r`,
//! `ũ_z = G_z`: for a unit upward force (`F_z = 1`, `F_x = 0`) at the source node,
//! `G_z = W` and `G_r = U` at the receiver node.
//!
//! Formulations such as [Kausel & Roësset 1981] measure `z` downwards, transform with the
//! opposite sign of `i k x` and attach the factor `i` to another component. Going from such a
//! formulation to this one flips the sign of the vertical unknowns and forces, and with it the
//! sign of the off-diagonal (x–z) entries of every block, and conjugates `i` in the
//! horizontal ones. To avoid a transcription with sign mappings, the matrices here are derived
//! from the field equations in this convention; the tests pin the signs against Lamb's closed
//! form (upward force → upward surface displacement, outward radial displacement) and the
//! Boussinesq–Cerruti static limit.
//!
//! # Layer matrix with decaying exponentials only
//!
//! Within a layer, with `η` measured from its mid-plane (up), the waves split into the part
//! with `U` even and `W` odd in `η` (class I) and the part with `U` odd and `W` even
//! (class II). Per class, `(U, W)` and `(T, S)` at the top face follow from two columns,
//!
//! ```text
//! class I :  D_I  = [ −k ch_p     −ch_s      ]    F_I  = [ −2μk nsh_p   −μ c shn_s ]
//!                   [  nsh_p       k shn_s   ]           [  μ c ch_p     2μk ch_s  ]
//! class II:  D_II = [ −k shn_p    −nsh_s     ]    F_II = [ −2μk ch_p    −μ c ch_s  ]
//!                   [  ch_p        k ch_s    ]           [  μ c shn_p    2μk nsh_s ]
//!
//! ch = cosh(ν h/2),  nsh = ν sinh(ν h/2),  shn = sinh(ν h/2)/ν      (each × exp(−Re ν h/2))
//! K_I = F_I D_I⁻¹,   K_II = F_II D_II⁻¹
//! ```
//!
//! `ch`, `nsh`, `shn` are even in `ν` (the branch of a layer's square root does not matter)
//! and regular at `ν = 0`; the common factor `exp(−Re ν h/2)` of a column cancels in
//! `F D⁻¹` and keeps every number bounded (`exp(−2x)` only), so `k h` up to 1e4 and beyond is
//! safe. The 4×4 layer matrix on `(U_top, W_top, U_bot, W_bot)` is
//!
//! ```text
//! K_tt = (K_I + K_II)/2,   K_bb = P K_tt P,   K_tb = (K_I − K_II)/2 · P,   K_bt = K_tbᵀ,
//! P = diag(1, −1)
//! ```
//!
//! The half-space (below `z = 0`, waves `exp(+ν z)`, `Re ν ≥ 0`, and `Im ν ≥ 0` on the
//! real axis for outgoing waves with `exp(+iωt)`):
//!
//! ```text
//! Δ = ν_p ν_s − k²
//! K_hs = μ* [ −k_s² ν_p/Δ          −k (2 + k_s²/Δ) ]
//!           [ −k (2 + k_s²/Δ)      −k_s² ν_s/Δ     ]
//! ```
//!
//! `Δ → 0` when `ω → 0`; it is evaluated as `(k_p² k_s² − k² (k_p² + k_s²)) / (ν_p ν_s + k²)`
//! to avoid the cancellation. In the layers the P and S columns also merge as `ω → 0`; the
//! relative rounding error grows like `ε (k/k_s)²` (≈ 1e-8 at `k = 1e4 k_s`).
//!
//! # Assembly and solution
//!
//! Interfaces are inserted at the source and receiver depths. The block-tridiagonal system is
//! condensed from the surface down to the source (`Y`, the stiffness of the part above) and
//! from the base up to the source (`Z`, the part below), with the 2×2 transfer matrices that
//! carry the source displacement to the receiver accumulated on the way: each layer matrix is
//! built once per `(k, ω)` and nothing is allocated.
//!
//! ```text
//! Y_0 = 0,      Y_{i+1} = K_bb − K_bt (K_tt + Y_i)⁻¹ K_tb          (layer i between nodes i, i+1)
//! Z_n = K_hs,   Z_i     = K_tt − K_tb (K_bb + Z_{i+1})⁻¹ K_bt       (rigid base: Z_{n−1} = K_tt)
//! (Y_s + Z_s) d_s = f,   d_{i+1} = −(K_bb + Z_{i+1})⁻¹ K_bt d_i,   d_{i−1} = −(K_tt + Y_{i−1})⁻¹ K_tb d_i
//! ```
//!
//! SH waves (transverse displacement `ũ_t`, horizontal loads) use the scalar layer stiffness
//! of `sh_layer_stiffness` with the same condensation; [`LayeredKernel::plane_wave_response`]
//! gives all components for vertical and horizontal point forces.
//!
//! # References
//!
//! - [Johnson 1985] K. L. Johnson, *Contact Mechanics*, Cambridge University Press (1985):
//!   Boussinesq–Cerruti solutions (ch. 3).
//! - [Kausel & Roësset 1981] E. Kausel, J. M. Roësset, "Stiffness matrices for layered
//!   soils", Bull. Seism. Soc. Am. 71(6), 1743–1761 (1981).

use super::block::{Block, M2};
use super::layer::Material;
use super::{AxisymmetricKernel, Base, SoilError, SoilProfile, VerticalLoadKernel};
use num_complex::Complex64;

/// Source or receiver depths closer than this to an interface are put on the interface \[m\]:
/// it avoids sliver layers whose stiffness `μ/h` would swamp the system (1 µm is far below
/// any wavelength or layer thickness of interest).
pub const DEPTH_MERGE_TOLERANCE_M: f64 = 1e-6;

/// Above this `Re(ν h/2)` for both waves the layer is "thick": its coupling block is formed
/// without cancellation (`thick_layer_stiffness`); below it the coupling is at least
/// `exp(−2)` of the diagonal and the plain difference is accurate.
const THICK_ARGUMENT: f64 = 1.0;

/// Below `|ω| = STATIC_RATIO · k · C_s,max / sqrt(max(1, k Δz))` the P-SV flexibility is
/// extrapolated from larger frequencies (see `LayeredKernel::psv_flexibility`): rounding
/// there is `ε max(1, k Δz) / STATIC_RATIO² ≈ 2e-10 max(1, k Δz)`, the extrapolation error
/// `≈ (3 STATIC_RATIO C_s,max/C_s,min)⁶ ≈ 2e-12` for table 4.7 (`C_s,max/C_s,min = 4.4`).
/// Test `near_static_frequencies_are_continuous`.
const STATIC_RATIO: f64 = 1e-3;

/// Material constants of one sublayer or of the half-space, as the kernel uses them.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Medium {
    rho: f64,
    mu: f64,
    m: f64,
    /// `μ (1 + 2 i β_s)` and `ρ / μ(1 + 2 i β_s)`, for `Re ω > 0` (conjugates for `Re ω < 0`).
    mu_damped: Complex64,
    rho_over_mu_damped: Complex64,
    /// `ρ / (λ + 2μ)(1 + 2 i β_p)`, for `Re ω > 0`.
    rho_over_m_damped: Complex64,
}

/// Moduli and wavenumbers of a medium at one frequency.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Waves {
    pub(crate) mu: Complex64,
    pub(crate) ks2: Complex64,
    pub(crate) kp2: Complex64,
}

impl Medium {
    pub(crate) fn new(material: &Material) -> Self {
        Self::from_moduli(
            material.density_kg_m3,
            material.shear_modulus_pa(),
            material.constrained_modulus_pa(),
            material.beta_s,
            material.beta_p,
        )
    }

    fn from_moduli(rho: f64, mu: f64, m: f64, beta_s: f64, beta_p: f64) -> Self {
        let mu_damped = Complex64::new(mu, 2.0 * beta_s * mu);
        let m_damped = Complex64::new(m, 2.0 * beta_p * m);
        Self {
            rho,
            mu,
            m,
            mu_damped,
            rho_over_mu_damped: rho / mu_damped,
            rho_over_m_damped: rho / m_damped,
        }
    }

    /// The same medium without material damping (dispersion curves of the elastic profile).
    pub(crate) fn undamped(&self) -> Self {
        Self::from_moduli(self.rho, self.mu, self.m, 0.0, 0.0)
    }

    /// Undamped shear modulus `μ` [Pa].
    pub(crate) fn shear_modulus_pa(&self) -> f64 {
        self.mu
    }

    /// Hysteretic moduli `μ (1 + 2 i β_s sgn Re ω)`, `(λ+2μ)(1 + 2 i β_p sgn Re ω)`
    /// (`sgn 0 = 0`: a purely imaginary `ω` gives real moduli and a real response), and
    /// `k_s² = ρ ω²/μ*`, `k_p² = ρ ω²/(λ+2μ)*`.
    pub(crate) fn waves(&self, omega: Complex64) -> Waves {
        let w2 = omega * omega;
        let (mu, rho_over_mu, rho_over_m) = if omega.re > 0.0 {
            (
                self.mu_damped,
                self.rho_over_mu_damped,
                self.rho_over_m_damped,
            )
        } else if omega.re < 0.0 {
            (
                self.mu_damped.conj(),
                self.rho_over_mu_damped.conj(),
                self.rho_over_m_damped.conj(),
            )
        } else {
            (
                Complex64::from(self.mu),
                Complex64::from(self.rho / self.mu),
                Complex64::from(self.rho / self.m),
            )
        };
        Waves {
            mu,
            ks2: w2 * rho_over_mu,
            kp2: w2 * rho_over_m,
        }
    }
}

/// `cosh x`, `ν sinh x`, `sinh x / ν` at `x = ν h/2`, all times `exp(−Re x)`.
#[derive(Debug, Clone, Copy)]
struct Hyperbolic {
    ch: Complex64,
    nsh: Complex64,
    shn: Complex64,
}

/// `ν` on the principal branch (`Re ν ≥ 0`); the functions are even in `ν`.
///
/// With `x = a + i b`, `E = exp(−2a)` taken as `1 + expm1(−2a)` (accurate for small `a`,
/// bounded for large `a`):
///
/// ```text
/// cosh x · e^{−a} = ((1+E)/2 cos b,  (1−E)/2 sin b)
/// sinh x · e^{−a} = ((1−E)/2 cos b,  (1+E)/2 sin b)
/// ```
fn hyperbolic(nu: Complex64, h: f64) -> Hyperbolic {
    let x = nu * (h / 2.0);
    let em = (-2.0 * x.re).exp_m1();
    let (cosh_a, sinh_a) = (1.0 + 0.5 * em, -0.5 * em);
    let (sin_b, cos_b) = x.im.sin_cos();
    let ch = Complex64::new(cosh_a * cos_b, sinh_a * sin_b);
    let sh = Complex64::new(sinh_a * cos_b, cosh_a * sin_b);
    let shn = if nu == Complex64::ZERO {
        Complex64::new(h / 2.0, 0.0)
    } else {
        sh / nu
    };
    Hyperbolic {
        ch,
        nsh: nu * sh,
        shn,
    }
}

/// The blocks of a layer's 4×4 stiffness matrix (`K_bt = K_tbᵀ`), and
/// `det D_I · det D_II`, which cancels the poles of the layer matrix (used by the dispersion
/// secular function).
#[derive(Debug, Clone, Copy)]
pub(crate) struct LayerStiffness {
    pub(crate) tt: M2,
    pub(crate) tb: M2,
    pub(crate) bb: M2,
    pub(crate) det_d: Complex64,
}

/// The exact stiffness of a layer of thickness `h` (module doc, classes I and II).
pub(crate) fn layer_stiffness(medium: &Medium, h: f64, k: f64, omega: Complex64) -> LayerStiffness {
    let w = medium.waves(omega);
    let k2 = Complex64::from(k * k);
    let (nu_p2, nu_s2) = (k2 - w.kp2, k2 - w.ks2);
    let (nu_p, nu_s) = (principal_sqrt(nu_p2), principal_sqrt(nu_s2));
    if (nu_p.re * h / 2.0).min(nu_s.re * h / 2.0) >= THICK_ARGUMENT {
        return thick_layer_stiffness(&w, nu_p, nu_s, h, k);
    }
    let p = hyperbolic(nu_p, h);
    let s = hyperbolic(nu_s, h);
    let mu = w.mu;
    let mu_c = mu * (k2 * 2.0 - w.ks2);
    let two_mu_k = mu * (2.0 * k);
    let k = Complex64::from(k);

    let d1 = M2::new(-k * p.ch, -s.ch, p.nsh, k * s.shn);
    let f1 = M2::new(
        -two_mu_k * p.nsh,
        -mu_c * s.shn,
        mu_c * p.ch,
        two_mu_k * s.ch,
    );
    let d2 = M2::new(-k * p.shn, -s.nsh, p.ch, k * s.ch);
    let f2 = M2::new(
        -two_mu_k * p.ch,
        -mu_c * s.ch,
        mu_c * p.shn,
        two_mu_k * s.nsh,
    );

    let (det1, det2) = (d1.det(), d2.det());
    let k1 = (f1 * d1.adjugate()).scale(det1.inv());
    let k2 = (f2 * d2.adjugate()).scale(det2.inv());
    assemble(k1 + k2, k1 - k2, det1 * det2)
}

/// `K_tt = (K_I + K_II)/2`, `K_tb = (K_I − K_II)/2 · P`, `K_bb = P K_tt P` from the sum and
/// the difference of the class matrices.
fn assemble(sum: M2, diff: M2, det_d: Complex64) -> LayerStiffness {
    let half = Complex64::from(0.5);
    let sum = sum.scale(half);
    let [[t00, t01], [t10, t11]] = sum.0;
    let [[d00, d01], [d10, d11]] = diff.scale(half).0;
    LayerStiffness {
        tt: sum,
        tb: M2::new(d00, -d01, d10, -d11),
        bb: M2::new(t00, -t01, -t10, t11),
        det_d,
    }
}

/// The layer matrix when both waves decay by `exp(−2 Re x) ≤ exp(−2)` across the layer.
///
/// `K_I − K_II` is then small (`∝ exp(−2x)`), and forming it as a difference would lose its
/// relative accuracy. With the waves `v` decaying downwards from the top and `w` decaying
/// upwards from the bottom (both seen at the top face), `D_{I,II} = (V_d ± X)/2`,
/// `F_{I,II} = (V_f ± Y)/2`, `X = W_d E`, `Y = W_f E`, `E = diag(e^{−2x_p}, −e^{−2x_s})`:
///
/// ```text
/// K_I − K_II = −½ V_f D_I⁻¹ X D_II⁻¹ + ½ Y (D_I⁻¹ + D_II⁻¹)
/// ```
///
/// which carries the factor `E` explicitly. The columns here are those of the general case
/// times `ν_s` (class I, S) and `ν_p` (class II, P); `det_d` is divided by `ν_p ν_s` to stay
/// continuous with it.
fn thick_layer_stiffness(
    w: &Waves,
    nu_p: Complex64,
    nu_s: Complex64,
    h: f64,
    k: f64,
) -> LayerStiffness {
    let e_p = (-nu_p * h).exp();
    let e_s = (-nu_s * h).exp();
    let mu_c = w.mu * (2.0 * k * k - w.ks2);
    let two_mu_k = w.mu * (2.0 * k);
    let k = Complex64::from(k);
    let vd = M2::new(-k, -nu_s, nu_p, k);
    let vf = M2::new(-two_mu_k * nu_p, -mu_c, mu_c, two_mu_k * nu_s);
    let wd = M2::new(-k, nu_s, -nu_p, k);
    let wf = M2::new(two_mu_k * nu_p, -mu_c, mu_c, -two_mu_k * nu_s);
    let ee = M2::new(e_p, Complex64::ZERO, Complex64::ZERO, -e_s);
    let (x, y) = (wd * ee, wf * ee);
    let half = Complex64::from(0.5);
    let (d1, d2) = ((vd + x).scale(half), (vd - x).scale(half));
    let (f1, f2) = ((vf + y).scale(half), (vf - y).scale(half));
    let (det1, det2) = (d1.det(), d2.det());
    let d1_inv = d1.adjugate().scale(det1.inv());
    let d2_inv = d2.adjugate().scale(det2.inv());
    let k1 = f1 * d1_inv;
    let k2 = f2 * d2_inv;
    let diff = (vf * d1_inv * x * d2_inv).scale(-half) + (y * (d1_inv + d2_inv)).scale(half);
    assemble(k1 + k2, diff, det1 * det2 / (nu_p * nu_s))
}

/// The principal square root (branch cut on the negative real axis, continuous from above,
/// as [`Complex64::sqrt`]), algebraically: `t = sqrt((|z| + |Re z|)/2)`, then `(t, Im z/2t)` or
/// `(|Im z|/2t, ±t)`. One `hypot` and one real root against `Complex64::sqrt`'s polar route
/// (`hypot`, `atan2`, `sin`, `cos`); the kernel takes two per layer and wavenumber. Within a
/// few ulps of it (test `principal_sqrt_matches_the_polar_route`).
#[inline]
pub(crate) fn principal_sqrt(z: Complex64) -> Complex64 {
    if z.im == 0.0 || z.re == 0.0 || !(z.re.is_finite() && z.im.is_finite()) {
        // The axes (signed zeros) and non-finite values: the library's own cases.
        return z.sqrt();
    }
    let t = (0.5 * (z.norm() + z.re.abs())).sqrt();
    if z.re > 0.0 {
        Complex64::new(t, z.im / (2.0 * t))
    } else {
        Complex64::new(z.im.abs() / (2.0 * t), t.copysign(z.im))
    }
}

/// `ν = sqrt(ν²)` with `Re ν ≥ 0` and, on the imaginary axis, `Im ν ≥ 0` (outgoing waves for
/// `exp(+iωt)`; the limit of vanishing damping).
pub(crate) fn radiating_sqrt(nu2: Complex64) -> Complex64 {
    let nu = principal_sqrt(nu2);
    if nu.re == 0.0 && nu.im < 0.0 {
        -nu
    } else {
        nu
    }
}

/// The half-space's 2×2 stiffness at its top face and `Δ = ν_p ν_s − k² = det D` (module doc).
pub(crate) fn halfspace_stiffness(medium: &Medium, k: f64, omega: Complex64) -> (M2, Complex64) {
    let w = medium.waves(omega);
    let k2 = Complex64::from(k * k);
    let nu_p = radiating_sqrt(k2 - w.kp2);
    let nu_s = radiating_sqrt(k2 - w.ks2);
    let product = nu_p * nu_s;
    let delta = if (product + k2).norm() >= (product - k2).norm() {
        (w.kp2 * w.ks2 - k2 * (w.kp2 + w.ks2)) / (product + k2)
    } else {
        product - k2
    };
    let off = -w.mu * k * (2.0 + w.ks2 / delta);
    let kk = M2::new(
        -w.mu * w.ks2 * nu_p / delta,
        off,
        off,
        -w.mu * w.ks2 * nu_s / delta,
    );
    (kk, delta)
}

/// The blocks of one layer's stiffness (`K_bt = K_tbᵀ`).
#[derive(Debug, Clone, Copy)]
pub(crate) struct LayerBlocks<B> {
    pub(crate) tt: B,
    pub(crate) tb: B,
    pub(crate) bb: B,
}

/// SH stiffness of a layer for the transverse displacement `ũ_t` and force `σ̃_yz`:
///
/// ```text
/// K = μ* ν / sinh(ν h) [ cosh(ν h)   −1        ]      ν = ν_s
///                      [ −1          cosh(ν h) ]
/// ```
///
/// with `μ ν / sinh(ν h) = μ exp(−Re ν h) / shn` and `ν coth(ν h) = ch / shn` from
/// `hyperbolic` at the full thickness: no cancellation and no overflow.
pub(crate) fn sh_layer_stiffness(
    medium: &Medium,
    h: f64,
    k: f64,
    omega: Complex64,
) -> LayerBlocks<Complex64> {
    let w = medium.waves(omega);
    let nu = principal_sqrt(k * k - w.ks2);
    let full = hyperbolic(nu, 2.0 * h); // x = ν h
    let tt = w.mu * full.ch / full.shn;
    let tb = -w.mu * (-(nu.re * h)).exp() / full.shn;
    LayerBlocks { tt, tb, bb: tt }
}

/// SH stiffness `μ* ν_s` of the half-space at its top face.
pub(crate) fn sh_halfspace_stiffness(medium: &Medium, k: f64, omega: Complex64) -> Complex64 {
    let w = medium.waves(omega);
    w.mu * radiating_sqrt(k * k - w.ks2)
}

/// A layer between two nodes of the assembled system.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct SubLayer {
    pub(crate) medium: Medium,
    pub(crate) thickness_m: f64,
}

/// What is under the last node.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum BaseMedium {
    Halfspace(Medium),
    Rigid,
}

/// The profile cut at the given extra depths: sublayers from the surface down, the base,
/// and the node index of each extra depth.
pub(crate) fn discretize<const N: usize>(
    soil: &SoilProfile,
    depths_m: [f64; N],
) -> (Vec<SubLayer>, BaseMedium, [usize; N]) {
    let mut nodes_m = vec![0.0];
    let mut bottom_m = 0.0;
    for layer in soil.layers() {
        bottom_m += layer.thickness_m;
        nodes_m.push(bottom_m);
    }
    for &depth in &depths_m {
        if nodes_m
            .iter()
            .all(|n| (n - depth).abs() > DEPTH_MERGE_TOLERANCE_M)
        {
            nodes_m.push(depth);
        }
    }
    nodes_m.sort_by(f64::total_cmp);
    let base = match soil.base() {
        Base::Halfspace(h) => BaseMedium::Halfspace(Medium::new(&h.material())),
        Base::Rigid => BaseMedium::Rigid,
    };
    let material_at = |depth_m: f64| {
        let mut top_m = 0.0;
        for layer in soil.layers() {
            if depth_m < top_m + layer.thickness_m {
                return Medium::new(&layer.material());
            }
            top_m += layer.thickness_m;
        }
        match base {
            BaseMedium::Halfspace(m) => m,
            BaseMedium::Rigid => unreachable!("depths are checked above a rigid base"),
        }
    };
    let sublayers = nodes_m
        .windows(2)
        .map(|w| SubLayer {
            medium: material_at((w[0] + w[1]) / 2.0),
            thickness_m: w[1] - w[0],
        })
        .collect();
    let index = depths_m.map(|depth| {
        nodes_m
            .iter()
            .position(|n| (n - depth).abs() <= DEPTH_MERGE_TOLERANCE_M)
            .expect("every extra depth is a node")
    });
    (sublayers, base, index)
}

/// The `(k_r, ω)` kernel of a layered soil for a vertical point force at `source_depth_m`,
/// observed at `receiver_depth_m` (module doc; convention of [`crate::soil::kernel`]).
///
/// Built once per (profile, source depth, receiver depth); [`AxisymmetricKernel::vertical_force`]
/// then allocates nothing (about 1 µs per `(k, ω)` for table 4.7 with a surface source).
///
/// # Accuracy
///
/// Relative rounding is a few `1e-15` away from the static regime. For `k ≫ k_s` it grows
/// like `ε (k C_s/|ω|)²` until `|ω|` reaches the near-static threshold of
/// `psv_flexibility` (at most ≈ 2e-10 `max(1, k Δz)`), below which the result, `ω = 0`
/// included, is extrapolated in `ω²`. `k = 0` is exact (1D waves) for `ω ≠ 0`; `k = 0` with
/// `ω = 0` (a uniform static load) is not finite on a half-space and is not handled.
/// Hysteretic moduli jump at `Re ω = 0` by design (`sgn 0 = 0`).
#[derive(Debug, Clone, PartialEq)]
pub struct LayeredKernel {
    sublayers: Vec<SubLayer>,
    base: BaseMedium,
    source_node: usize,
    receiver_node: usize,
    source_depth_m: f64,
    receiver_depth_m: f64,
    min_cs_m_s: f64,
    max_cs_m_s: f64,
    max_cp_m_s: f64,
    min_beta: f64,
    min_surface_wave_m_s: f64,
    branch_point_velocities: Option<[Complex64; 2]>,
}

impl LayeredKernel {
    /// The kernel for a source and a receiver at the given depths (≥ 0, positive down).
    ///
    /// Depths within [`DEPTH_MERGE_TOLERANCE_M`] of an interface are taken on it. A depth in
    /// the half-space is allowed; on a rigid base, depths must lie above the base.
    pub fn new(
        soil: &SoilProfile,
        source_depth_m: f64,
        receiver_depth_m: f64,
    ) -> Result<Self, SoilError> {
        let max_depth_m = match soil.base() {
            Base::Halfspace(_) => f64::INFINITY,
            Base::Rigid => soil.layered_depth_m() - DEPTH_MERGE_TOLERANCE_M,
        };
        for (key, depth_m) in [
            ("source_depth_m", source_depth_m),
            ("receiver_depth_m", receiver_depth_m),
        ] {
            if !(depth_m.is_finite() && depth_m >= 0.0 && depth_m < max_depth_m) {
                return Err(SoilError::DepthOutOfRange {
                    key,
                    depth_m,
                    max_depth_m: soil.layered_depth_m().max(max_depth_m),
                });
            }
        }
        let (sublayers, base, [source_node, receiver_node]) =
            discretize(soil, [source_depth_m, receiver_depth_m]);
        Ok(Self {
            sublayers,
            base,
            source_node,
            receiver_node,
            source_depth_m,
            receiver_depth_m,
            min_cs_m_s: soil.min_shear_velocity_m_s(),
            max_cs_m_s: soil.materials().map(|m| m.cs_m_s).fold(0.0, f64::max),
            max_cp_m_s: soil.max_compressional_velocity_m_s(),
            min_beta: soil.min_damping_ratio(),
            min_surface_wave_m_s: soil.min_surface_wave_velocity_m_s(),
            branch_point_velocities: match soil.base() {
                Base::Halfspace(h) => Some([
                    super::kernel::complex_velocity(h.cp_m_s, h.beta_p),
                    super::kernel::complex_velocity(h.cs_m_s, h.beta_s),
                ]),
                Base::Rigid => None,
            },
        })
    }

    /// The flexibility `H_rs = ∂d_r/∂f_s` between the source and the receiver node (module doc,
    /// "Assembly and solution"), for any kind of block: 2×2 for P-SV, scalar for SH.
    fn flexibility<B: Block>(
        &self,
        layer: impl Fn(&SubLayer) -> LayerBlocks<B>,
        base: Option<B>,
    ) -> B {
        let (s, r) = (self.source_node, self.receiver_node);
        let mut transfer = B::IDENTITY;

        let mut y = B::ZERO;
        for (i, sublayer) in self.sublayers[..s].iter().enumerate() {
            let kl = layer(sublayer);
            let x = (kl.tt + y).left_solve(&kl.tb);
            if i >= r {
                transfer = transfer * (-x); // d_i = −(K_tt + Y_i)⁻¹ K_tb d_{i+1}
            }
            y = kl.bb - kl.tb.transposed() * x;
        }

        let mut z = base;
        for (i, sublayer) in self.sublayers.iter().enumerate().skip(s).rev() {
            let kl = layer(sublayer);
            let (z_top, down) = match z {
                Some(z_bottom) => {
                    let x = (kl.bb + z_bottom).left_solve(&kl.tb.transposed());
                    (kl.tt - kl.tb * x, -x) // d_{i+1} = −(K_bb + Z_{i+1})⁻¹ K_bt d_i
                }
                None => (kl.tt, B::ZERO),
            };
            if i < r {
                transfer = transfer * down;
            }
            z = Some(z_top);
        }
        let z = z.expect("a rigid base has at least one layer below the source");
        transfer * (y + z).left_solve(&B::IDENTITY)
    }

    /// P-SV flexibility: `(U, W)` at the receiver per `(T, S)` nodal force at the source.
    ///
    /// Near the static limit, `|ω| < ω_0`, the P and S columns of the layer matrices merge
    /// (rounding `ε (k C_s/ω)²`, and a singular basis at `ω = 0`). There the flexibility,
    /// analytic in `ω²` at fixed `k > 0`, is extrapolated from the three frequencies
    /// `j ω_0 ω/|ω|`, `j = 1, 2, 3` (the same ray keeps the sign of `Re ω`, hence the
    /// hysteretic moduli; `ω = 0` takes the imaginary ray, real moduli) by Lagrange
    /// interpolation in `ω²`. The response decays like `exp(−ν Δz)` with
    /// `ν ≈ k − k_s²/2k`, so its expansion in `ω²` has the parameter `(ω/k C_s)² k Δz`:
    ///
    /// ```text
    /// ω_0 = STATIC_RATIO · k · C_s,max / sqrt(max(1, k Δz))
    /// H(ω²) = Σ_j L_j(ω²) H(ω_j²)
    /// error ≈ ((3 ω_0 / k C_s,min)² max(1, k Δz))³ + ε (k C_s,max / ω_0)²
    /// ```
    fn psv_flexibility(&self, k: f64, omega: Complex64) -> M2 {
        let decay = (k * self.source_receiver_separation_m()).max(1.0);
        let omega_static = STATIC_RATIO * k * self.max_cs_m_s / decay.sqrt();
        if k == 0.0 || omega.norm() >= omega_static {
            return self.psv_flexibility_direct(k, omega);
        }
        let direction = if omega == Complex64::ZERO {
            -Complex64::i()
        } else {
            omega / omega.norm()
        };
        let nodes = [1.0, 2.0, 3.0].map(|j| direction * (j * omega_static));
        let t = omega * omega;
        let ts = nodes.map(|w| w * w);
        let mut h = M2::ZERO;
        for (j, &node) in nodes.iter().enumerate() {
            let mut weight = Complex64::ONE;
            for (m, &tm) in ts.iter().enumerate() {
                if m != j {
                    weight *= (t - tm) / (ts[j] - tm);
                }
            }
            h = h + self.psv_flexibility_direct(k, node).scale(weight);
        }
        h
    }

    /// P-SV flexibility from the layer matrices at `ω` itself.
    fn psv_flexibility_direct(&self, k: f64, omega: Complex64) -> M2 {
        let base = match self.base {
            BaseMedium::Halfspace(m) => Some(halfspace_stiffness(&m, k, omega).0),
            BaseMedium::Rigid => None,
        };
        self.flexibility(
            |l| {
                let kl = layer_stiffness(&l.medium, l.thickness_m, k, omega);
                LayerBlocks {
                    tt: kl.tt,
                    tb: kl.tb,
                    bb: kl.bb,
                }
            },
            base,
        )
    }

    /// SH flexibility: transverse displacement at the receiver per transverse force.
    fn sh_flexibility(&self, k: f64, omega: Complex64) -> Complex64 {
        let base = match self.base {
            BaseMedium::Halfspace(m) => Some(sh_halfspace_stiffness(&m, k, omega)),
            BaseMedium::Rigid => None,
        };
        self.flexibility(
            |l| sh_layer_stiffness(&l.medium, l.thickness_m, k, omega),
            base,
        )
    }

    /// All components of the response to a point force in the frame of the plane wave
    /// (`e_r` along the horizontal wavevector, `e_t = e_z × e_r`, `e_z` up), at the
    /// receiver per unit force at the source, in the wavenumber domain.
    ///
    /// The Cartesian tensor follows by rotation with `cos θ = k_x/k`, `sin θ = k_y/k`, e.g.
    /// `ũ_x/f_x = cos²θ ur_fr + sin²θ ut_ft`, `ũ_x/f_z = cos θ ur_fz`. For a vertical force,
    /// `uz_fz = G_z` and `ur_fz = i G_r` of [`crate::soil::kernel`].
    pub fn plane_wave_response(&self, kr: f64, omega: Complex64) -> PlaneWaveResponse {
        let h = self.psv_flexibility(kr, omega).0;
        let i = Complex64::i();
        // ũ_r = i U, σ̃_xz = i T: a unit radial force is T = −i; a unit vertical force S = 1.
        PlaneWaveResponse {
            uz_fz: h[1][1],
            ur_fz: i * h[0][1],
            uz_fr: -i * h[1][0],
            ur_fr: h[0][0],
            ut_ft: self.sh_flexibility(kr, omega),
        }
    }
}

/// The response to a point force in the frame of one plane wave (see
/// [`LayeredKernel::plane_wave_response`]); each entry is a displacement per unit force
/// [m/N·m²].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlaneWaveResponse {
    /// Vertical displacement per vertical force (`G_z`).
    pub uz_fz: Complex64,
    /// Radial displacement per vertical force (`i G_r`).
    pub ur_fz: Complex64,
    /// Vertical displacement per radial force (`−ur_fz` with source and receiver swapped).
    pub uz_fr: Complex64,
    /// Radial displacement per radial force (P-SV).
    pub ur_fr: Complex64,
    /// Transverse displacement per transverse force (SH).
    pub ut_ft: Complex64,
}

impl AxisymmetricKernel for LayeredKernel {
    fn vertical_force(&self, kr: f64, omega: Complex64) -> VerticalLoadKernel {
        // a unit upward force is the nodal force (T, S) = (0, 1): the second column of H
        let h = self.psv_flexibility(kr, omega).0;
        VerticalLoadKernel {
            uz: h[1][1],
            ur: h[0][1],
        }
    }

    fn min_shear_velocity_m_s(&self) -> f64 {
        self.min_cs_m_s
    }

    fn max_compressional_velocity_m_s(&self) -> f64 {
        self.max_cp_m_s
    }

    fn min_damping_ratio(&self) -> f64 {
        self.min_beta
    }

    fn min_surface_wave_velocity_m_s(&self) -> f64 {
        self.min_surface_wave_m_s
    }

    fn source_receiver_separation_m(&self) -> f64 {
        (self.source_depth_m - self.receiver_depth_m).abs()
    }

    fn branch_point_velocities(&self) -> Option<[Complex64; 2]> {
        self.branch_point_velocities
    }
}

#[cfg(test)]
mod tests;
