//! Global road roughness after ISO 8608 (the report §2.2.1, eq. 2.1, table 2.2): the class
//! PSDs and seeded Gaussian random realizations.
//!
//! # The class PSD
//!
//! ```text
//! S(k_y) = S(k_y0) (k_y / k_y0)^(−w),     w = 2,   k_y0 = 1 rad/m                     (2.1)
//! ```
//!
//! single-sided in `k_y` [rad/m]: the variance of the profile is `σ² = ∫_0^∞ S(k) dk`
//! (the double-sided PSD is `S/2`, the report §2.2.1). `S(k_y0)` is in m³; table 2.2 prints it
//! in units of 10⁻⁶ m³ (the table's header reads "×10⁶ m³", an inverted exponent: class A's mean
//! is 1·10⁻⁶ m³, which is ISO 8608's `G_d(n_0) = 16·10⁻⁶ m³` at `n_0 = 0.1 cycle/m` restated
//! for `k_0 = 1 rad/m`: `16·10⁻⁶ (1/(2π·0.1))^(−2) / (2π) = 1.006·10⁻⁶ m³`).
//!
//! # Realizations
//!
//! A record of length `L_r` starting at `y_s`, a sum of harmonics on the comb
//! `k_m = m Δk`, `Δk = 2π/L_r`, over the band `[k_min, k_max]`:
//!
//! ```text
//! u(y) = Σ_m σ_m [a_m cos(k_m (y − y_s)) + b_m sin(k_m (y − y_s))]      y_s ≤ y ≤ y_s + L_r
//! σ_m² = ∫ S(k) dk over [k_m − Δk/2, k_m + Δk/2] ∩ [k_min, k_max]
//!      = S(k_y0) k_y0² (1/k_lo − 1/k_hi)
//! a_m, b_m independent standard normal (seeded ChaCha8, Box–Muller)
//! ```
//!
//! and 0 outside the record (the flat road; the record's ends are steps of the local height).
//! `u(y)` is then a Gaussian process, as Dodds and Robson describe road roughness (the report
//! §2.2.1), with variance `Σ σ_m² = ∫_{k_min}^{k_max} S dk` exactly at every `y`. Because the
//! comb sits on the record's DFT wavenumbers, the periodogram of a record sampled on `N` points
//! with `N dy = L_r` (and `π/dy > k_max`) has, bin by bin, the expectation `σ_m²/Δk` and the
//! distribution `(σ_m²/Δk) χ²₂/2`: the tests use exactly this.
//!
//! The wavenumber content of a record is analytic: with `E(q) = L_r e^{i q L_r/2} sinc(q L_r/2)`,
//!
//! ```text
//! ũ(k) = e^{i k y_s} Σ_m σ_m [ ((a_m − i b_m)/2) E(k + k_m) + ((a_m + i b_m)/2) E(k − k_m) ]
//! ```

use super::error::{require_finite, require_positive, ProfileError};
use super::sinc::sinc;
use num_complex::Complex64;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::Deserialize;
use std::f64::consts::PI;

/// Reference wavenumber `k_y0` of eq. (2.1) and table 2.2 [rad/m].
pub const ISO8608_REFERENCE_WAVENUMBER_RAD_M: f64 = 1.0;

/// Exponent `w` of eq. (2.1) ("w equals 2", the report §2.2.1).
pub const ISO8608_WAVINESS: f64 = 2.0;

/// Lower end of the default band [rad/m]: 0.011 cycle/m (wavelength 91 m), the lowest
/// spatial frequency of the ISO 8608 classification range 0.011 … 2.83 cycle/m.
pub const ISO8608_DEFAULT_K_MIN_RAD_M: f64 = 2.0 * PI * 0.011;

/// Upper end of the default band [rad/m]: 2.83 cycle/m (wavelength 0.35 m), the highest
/// spatial frequency of the ISO 8608 classification range; it spans the report's range of
/// unevenness wavelengths 0.5 … 50 m (table 2.1).
pub const ISO8608_DEFAULT_K_MAX_RAD_M: f64 = 2.0 * PI * 2.83;

/// Table 2.2, `S(k_y0)` in 10⁻⁶ m³: (minimum, mean, maximum) for classes A … H.
const TABLE_2_2_MICRO_M3: [(f64, f64, f64); 8] = [
    (0.0, 1.0, 2.0),
    (2.0, 4.0, 8.0),
    (8.0, 16.0, 32.0),
    (32.0, 64.0, 128.0),
    (128.0, 256.0, 512.0),
    (512.0, 1024.0, 2048.0),
    (2048.0, 4096.0, 8192.0),
    (8192.0, 16384.0, 32768.0),
];

/// The unit of table 2.2 [m³].
const MICRO_M3: f64 = 1e-6;

/// ISO 8608 roughness class (table 2.2), A the smoothest.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[allow(missing_docs)]
pub enum RoughnessClass {
    A,
    B,
    C,
    D,
    E,
    F,
    G,
    H,
}

/// Which value of a class's range in table 2.2 to use.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ClassLevel {
    /// The class's lower limit (0 for class A).
    Minimum,
    /// The class mean of table 2.2 (the geometric mean of the limits for B … H), the default.
    #[default]
    Mean,
    /// The class's upper limit.
    Maximum,
}

impl RoughnessClass {
    /// All classes, A … H.
    pub const ALL: [Self; 8] = [
        Self::A,
        Self::B,
        Self::C,
        Self::D,
        Self::E,
        Self::F,
        Self::G,
        Self::H,
    ];

    /// `S(k_y0)` \[m³\] of table 2.2 at `level`.
    pub fn reference_psd_m3(self, level: ClassLevel) -> f64 {
        let (min, mean, max) = TABLE_2_2_MICRO_M3[self as usize];
        MICRO_M3
            * match level {
                ClassLevel::Minimum => min,
                ClassLevel::Mean => mean,
                ClassLevel::Maximum => max,
            }
    }

    /// Single-sided PSD `S(k_y)` \[m³\] of eq. (2.1) at `|ky|` [rad/m] (infinite at 0).
    pub fn psd_m3(self, level: ClassLevel, ky: f64) -> f64 {
        let ratio = ky.abs() / ISO8608_REFERENCE_WAVENUMBER_RAD_M;
        self.reference_psd_m3(level) * ratio.powf(-ISO8608_WAVINESS) // eq. (2.1)
    }

    /// `∫ S dk` over `[k_lo, k_hi]` \[m²\], `0 < k_lo <= k_hi`: `S(k_y0) k_y0² (1/k_lo − 1/k_hi)`
    /// for `w = 2`.
    pub fn band_variance_m2(self, level: ClassLevel, k_lo: f64, k_hi: f64) -> f64 {
        let k0 = ISO8608_REFERENCE_WAVENUMBER_RAD_M;
        self.reference_psd_m3(level) * k0 * k0 * (1.0 / k_lo - 1.0 / k_hi)
    }
}

/// The parameters of a random ISO 8608 record (module doc).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Iso8608Roughness {
    /// Roughness class.
    pub class: RoughnessClass,
    /// Value of the class range (default [`ClassLevel::Mean`]).
    pub level: ClassLevel,
    /// Lower end of the band [rad/m] (default [`ISO8608_DEFAULT_K_MIN_RAD_M`]).
    pub k_min_rad_m: f64,
    /// Upper end of the band [rad/m] (default [`ISO8608_DEFAULT_K_MAX_RAD_M`]).
    pub k_max_rad_m: f64,
    /// Record length `L_r` \[m\]; also fixes the comb step `Δk = 2π/L_r`.
    pub length_m: f64,
    /// Start `y_s` of the record \[m\] (default `−length_m/2`, centred on `y = 0`).
    pub y_start_m: f64,
    /// Seed of the random generator.
    pub seed: u64,
}

/// One harmonic `σ [a cos(k (y − y_s)) + b sin(k (y − y_s))]` of a realization.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Harmonic {
    /// Wavenumber `k_m` [rad/m].
    pub ky: f64,
    /// `σ_m a_m` \[m\].
    pub cos_amplitude_m: f64,
    /// `σ_m b_m` \[m\].
    pub sin_amplitude_m: f64,
    /// `σ_m²`, the band power this harmonic carries \[m²\].
    pub variance_m2: f64,
}

/// A seeded realization of [`Iso8608Roughness`] on its record.
#[derive(Debug, Clone, PartialEq)]
pub struct RoughnessRealization {
    /// The parameters it was drawn from.
    pub roughness: Iso8608Roughness,
    /// Comb index `m` of `harmonics[0]` (`k_m = m Δk`).
    pub first_index: usize,
    /// Its harmonics on consecutive comb wavenumbers `k_m`, `m = first_index, first_index + 1, …`.
    pub harmonics: Vec<Harmonic>,
}

impl Iso8608Roughness {
    /// A record of `length_m` metres of `class` (mean level), default band, centred on
    /// `y = 0`, drawn with `seed`; validated.
    pub fn new(class: RoughnessClass, length_m: f64, seed: u64) -> Result<Self, ProfileError> {
        let roughness = Self {
            class,
            level: ClassLevel::Mean,
            k_min_rad_m: ISO8608_DEFAULT_K_MIN_RAD_M,
            k_max_rad_m: ISO8608_DEFAULT_K_MAX_RAD_M,
            length_m,
            y_start_m: -length_m / 2.0,
            seed,
        };
        roughness.validate()?;
        Ok(roughness)
    }

    /// ```text
    /// 0 < k_min_rad_m < k_max_rad_m, finite
    /// length_m >= π / k_min_rad_m    (the lowest comb wavenumber Δk/2 must lie at or below k_min)
    /// y_start_m finite
    /// ```
    pub fn validate(&self) -> Result<(), ProfileError> {
        require_positive("k_min_rad_m", self.k_min_rad_m)?;
        require_positive("k_max_rad_m", self.k_max_rad_m)?;
        if self.k_min_rad_m >= self.k_max_rad_m {
            return Err(ProfileError::EmptyBand {
                key_min: "k_min_rad_m".into(),
                k_min_rad_m: self.k_min_rad_m,
                key_max: "k_max_rad_m".into(),
                k_max_rad_m: self.k_max_rad_m,
            });
        }
        require_positive("length_m", self.length_m)?;
        let min_length_m = PI / self.k_min_rad_m;
        if self.length_m < min_length_m {
            return Err(ProfileError::RecordTooShort {
                key: "length_m".into(),
                length_m: self.length_m,
                k_min_rad_m: self.k_min_rad_m,
                min_length_m,
            });
        }
        require_finite("y_start_m", self.y_start_m)
    }

    /// Comb step `Δk = 2π/L_r` [rad/m].
    pub fn comb_step_rad_m(&self) -> f64 {
        2.0 * PI / self.length_m
    }

    /// Single-sided PSD `S(k_y)` \[m³\] of this class and level, eq. (2.1).
    pub fn psd_m3(&self, ky: f64) -> f64 {
        self.class.psd_m3(self.level, ky)
    }

    /// Variance of the profile over the band, `∫_{k_min}^{k_max} S dk` \[m²\].
    pub fn band_variance_m2(&self) -> f64 {
        self.class
            .band_variance_m2(self.level, self.k_min_rad_m, self.k_max_rad_m)
    }

    /// Draws the realization (module doc). Deterministic for a given `seed`.
    ///
    /// Errors when the parameters do not pass [`Self::validate`].
    pub fn realize(&self) -> Result<RoughnessRealization, ProfileError> {
        self.validate()?;
        let dk = self.comb_step_rad_m();
        // Bins [(m − ½)Δk, (m + ½)Δk] that overlap the band; m >= 1 by the length check.
        let m_first = (self.k_min_rad_m / dk + 0.5).floor().max(1.0) as usize;
        let m_last = (self.k_max_rad_m / dk + 0.5).floor() as usize;
        let mut rng = ChaCha8Rng::seed_from_u64(self.seed);
        let harmonics = (m_first..=m_last)
            .map(|m| {
                let ky = m as f64 * dk;
                let k_lo = (ky - dk / 2.0).max(self.k_min_rad_m);
                // A last bin that only touches k_max carries no power (σ = 0); it is kept so
                // that the comb stays contiguous.
                let k_hi = (ky + dk / 2.0).min(self.k_max_rad_m).max(k_lo);
                let (a, b) = standard_normal_pair(&mut rng);
                let variance_m2 = self.class.band_variance_m2(self.level, k_lo, k_hi);
                let sigma = variance_m2.sqrt();
                Harmonic {
                    ky,
                    cos_amplitude_m: sigma * a,
                    sin_amplitude_m: sigma * b,
                    variance_m2,
                }
            })
            .collect();
        Ok(RoughnessRealization {
            roughness: *self,
            first_index: m_first,
            harmonics,
        })
    }
}

/// Two independent standard normal numbers by the Box–Muller transform.
pub(crate) fn standard_normal_pair(rng: &mut ChaCha8Rng) -> (f64, f64) {
    let u1: f64 = 1.0 - rng.random::<f64>(); // in (0, 1]: ln is finite
    let u2: f64 = rng.random::<f64>();
    let r = (-2.0 * u1.ln()).sqrt();
    let (s, c) = (2.0 * PI * u2).sin_cos();
    (r * c, r * s)
}

impl RoughnessRealization {
    /// `u(y)` \[m\] on the record, 0 outside it.
    pub fn height_m_at(&self, y_m: f64) -> f64 {
        let r = &self.roughness;
        let z = y_m - r.y_start_m;
        if !(0.0..=r.length_m).contains(&z) {
            return 0.0;
        }
        // e^{i k_m z} = e^{i m Δk z}: one rotation per harmonic instead of a sin_cos (the
        // comb is contiguous); the rounding grows as m ε, < 1e-13 for 1e3 harmonics.
        let step = Complex64::from_polar(1.0, r.comb_step_rad_m() * z);
        let mut phase =
            Complex64::from_polar(1.0, self.first_index as f64 * r.comb_step_rad_m() * z);
        let mut sum = 0.0;
        for h in &self.harmonics {
            sum += h.cos_amplitude_m * phase.re + h.sin_amplitude_m * phase.im;
            phase *= step;
        }
        sum
    }

    /// `ũ(k_y)` \[m²\] of the record (module doc).
    pub fn wavenumber_content(&self, ky: f64) -> Complex64 {
        let length = self.roughness.length_m;
        let e = |q: f64| Complex64::from_polar(length * sinc(q * length / 2.0), q * length / 2.0);
        let sum: Complex64 = self
            .harmonics
            .iter()
            .map(|h| {
                let (a, b) = (h.cos_amplitude_m, h.sin_amplitude_m);
                Complex64::new(a, -b) * 0.5 * e(ky + h.ky)
                    + Complex64::new(a, b) * 0.5 * e(ky - h.ky)
            })
            .sum();
        Complex64::from_polar(1.0, ky * self.roughness.y_start_m) * sum
    }

    /// Ensemble variance of the realization's process, `Σ σ_m²` \[m²\].
    pub fn variance_m2(&self) -> f64 {
        self.harmonics.iter().map(|h| h.variance_m2).sum()
    }

    /// First and last position of the record \[m\].
    pub fn extent_m(&self) -> (f64, f64) {
        let r = &self.roughness;
        (r.y_start_m, r.y_start_m + r.length_m)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fourier::{forward_space, SpaceGrid};

    /// The record sampled on its own period: N dy = L_r.
    fn sampled(realization: &RoughnessRealization, n: usize) -> (SpaceGrid, Vec<f64>) {
        let r = realization.roughness;
        let grid = SpaceGrid::new(n, r.length_m / n as f64, r.y_start_m).unwrap();
        let values = grid
            .positions_m()
            .iter()
            .map(|&y| realization.height_m_at(y))
            .collect();
        (grid, values)
    }

    /// Record of 204.8 m on 4096 points (dy = 0.05 m, Nyquist 62.8 rad/m > k_max = 17.8).
    const RECORD_M: f64 = 204.8;
    const POINTS: usize = 4096;

    #[test]
    fn class_psds_follow_table_2_2() {
        // Each class's mean is 4 times the previous one's, its limits 2x below and above the
        // mean (table 2.2), and the PSD falls as k^-2.
        for pair in RoughnessClass::ALL.windows(2) {
            for k in [0.1, 1.0, 7.0] {
                let ratio =
                    pair[1].psd_m3(ClassLevel::Mean, k) / pair[0].psd_m3(ClassLevel::Mean, k);
                assert!(
                    (ratio - 4.0).abs() < 1e-12,
                    "{:?}/{:?}: {ratio}",
                    pair[1],
                    pair[0]
                );
            }
            assert_eq!(
                pair[1].reference_psd_m3(ClassLevel::Minimum),
                pair[0].reference_psd_m3(ClassLevel::Maximum)
            );
        }
        for class in RoughnessClass::ALL {
            let mean = class.reference_psd_m3(ClassLevel::Mean);
            assert!((class.reference_psd_m3(ClassLevel::Maximum) - 2.0 * mean).abs() < 1e-18);
            assert!((class.psd_m3(ClassLevel::Mean, 2.0) - mean / 4.0).abs() < 1e-18);
        }
        assert_eq!(RoughnessClass::A.reference_psd_m3(ClassLevel::Mean), 1e-6);
        assert_eq!(
            RoughnessClass::H.reference_psd_m3(ClassLevel::Mean),
            16384e-6
        );
    }

    /// Same seed, next class: same draws, amplitudes ×2 (variance ×4), to rounding.
    #[test]
    fn realizations_scale_by_class() {
        let a = Iso8608Roughness::new(RoughnessClass::C, RECORD_M, 7)
            .unwrap()
            .realize()
            .unwrap();
        let b = Iso8608Roughness::new(RoughnessClass::D, RECORD_M, 7)
            .unwrap()
            .realize()
            .unwrap();
        for y in [-50.0, 0.0, 33.3] {
            assert!((b.height_m_at(y) - 2.0 * a.height_m_at(y)).abs() < 1e-14);
        }
        assert!((b.variance_m2() / a.variance_m2() - 4.0).abs() < 1e-12);
    }

    /// The harmonics carry exactly the band's power: Σ σ_m² = S0 (1/k_min − 1/k_max), the
    /// closed-form integral of eq. (2.1) (rounding of ~600 terms: 1e-12 relative).
    #[test]
    fn harmonic_powers_sum_to_band_integral() {
        let r = Iso8608Roughness::new(RoughnessClass::B, RECORD_M, 1).unwrap();
        let realization = r.realize().unwrap();
        let exact = 4e-6 * (1.0 / ISO8608_DEFAULT_K_MIN_RAD_M - 1.0 / ISO8608_DEFAULT_K_MAX_RAD_M);
        assert!((realization.variance_m2() - exact).abs() < 1e-12 * exact);
        let first = realization.harmonics[0].ky;
        let last = realization.harmonics[realization.harmonics.len() - 1].ky;
        let dk = r.comb_step_rad_m();
        assert!((first - ISO8608_DEFAULT_K_MIN_RAD_M).abs() <= dk / 2.0);
        assert!((last - ISO8608_DEFAULT_K_MAX_RAD_M).abs() <= dk / 2.0);
    }

    /// Spatial variance of sampled records vs ∫ S dk. On the record's own period the
    /// harmonics are orthogonal, so a record's mean square is exactly Σ σ_m² (a_m² + b_m²)/2:
    /// mean Σ σ_m² = ∫ S dk, variance Σ σ_m⁴ (Var[(a² + b²)/2] = 1). Averaged over R = 256
    /// seeds the standard deviation is sqrt(Σ σ_m⁴ / R) (2.1 % of ∫ S dk here: the lowest bins
    /// dominate); the bound is 5 of those (a sum of 256·579 independent χ² terms: the normal
    /// tail at 5σ is 6e-7).
    #[test]
    fn record_variance_equals_psd_integral() {
        let seeds = 256;
        let mut mean_square = 0.0;
        let mut sigma4 = 0.0;
        let mut expected = 0.0;
        for seed in 0..seeds {
            let realization = Iso8608Roughness::new(RoughnessClass::C, RECORD_M, seed)
                .unwrap()
                .realize()
                .unwrap();
            let (_, values) = sampled(&realization, POINTS);
            let mean = values.iter().sum::<f64>() / POINTS as f64;
            assert!(mean.abs() < 1e-12, "no DC harmonic: mean {mean}");
            mean_square += values.iter().map(|v| v * v).sum::<f64>() / POINTS as f64;
            sigma4 = realization
                .harmonics
                .iter()
                .map(|h| h.variance_m2.powi(2))
                .sum::<f64>();
            expected = realization.roughness.band_variance_m2();
        }
        mean_square /= seeds as f64;
        let tolerance = 5.0 * (sigma4 / seeds as f64).sqrt();
        assert!(
            (mean_square - expected).abs() < tolerance,
            "mean square {mean_square} vs ∫S dk = {expected} (± {tolerance})"
        );
        // The test must be able to fail: the tolerance is well below the effect of the
        // single-sided factor 2.
        assert!(tolerance < 0.12 * expected, "{tolerance} vs {expected}");
    }

    /// Averaged periodograms Ŝ(k_n) = |ũ(k_n)|²/(π L_r) over R = 32 seeds, in 8 groups of
    /// interior bins. Per bin and seed Ŝ/E[Ŝ] is χ²₂/2 (mean 1, variance 1); E[Ŝ] = σ_n²/Δk
    /// = S(k_n) k_n²/(k_n² − Δk²/4) from eq. (2.1) integrated over the bin. So the group mean
    /// of Ŝ/S(k_n) has mean ρ̄ = mean k_n²/(k_n² − Δk²/4) and standard deviation
    /// sqrt(Σρ_n²)/(n_g √R); the bound is 5 of those.
    #[test]
    fn averaged_periodogram_matches_class_psd() {
        let seeds = 32;
        let class = RoughnessClass::E;
        let probe = Iso8608Roughness::new(class, RECORD_M, 0).unwrap();
        let dk = probe.comb_step_rad_m();
        let harmonics = probe.realize().unwrap().harmonics;
        // Interior bins only (the first and last are cut by the band edges).
        let bins: Vec<usize> = harmonics[1..harmonics.len() - 1]
            .iter()
            .map(|h| (h.ky / dk).round() as usize)
            .collect();
        let mut ratio_sum = vec![0.0; bins.len()];
        for seed in 0..seeds {
            let realization = Iso8608Roughness::new(class, RECORD_M, seed)
                .unwrap()
                .realize()
                .unwrap();
            let (grid, values) = sampled(&realization, POINTS);
            let complex: Vec<Complex64> = values.iter().map(|&v| Complex64::new(v, 0.0)).collect();
            let spectrum = forward_space(grid, &complex).unwrap();
            for (sum, &m) in ratio_sum.iter_mut().zip(&bins) {
                let k = m as f64 * dk;
                let periodogram = spectrum[m].norm_sqr() / (PI * RECORD_M);
                *sum += periodogram / class.psd_m3(ClassLevel::Mean, k);
            }
        }
        let groups = 8;
        let size = bins.len() / groups;
        for g in 0..groups {
            let range = g * size..(g + 1) * size;
            let observed =
                ratio_sum[range.clone()].iter().sum::<f64>() / (size as f64 * seeds as f64);
            let rho: Vec<f64> = bins[range]
                .iter()
                .map(|&m| {
                    let k = m as f64 * dk;
                    k * k / (k * k - dk * dk / 4.0)
                })
                .collect();
            let expected = rho.iter().sum::<f64>() / size as f64;
            let sd = rho.iter().map(|r| r * r).sum::<f64>().sqrt()
                / (size as f64 * (seeds as f64).sqrt());
            assert!(
                (observed - expected).abs() < 5.0 * sd,
                "group {g}: Ŝ/S = {observed} vs {expected} ± {}",
                5.0 * sd
            );
            assert!(5.0 * sd < 0.15, "the test resolves a 15 % error: sd {sd}");
        }
    }

    /// The analytic record transform equals the scaled DFT of the record sampled on its own
    /// period at every bin: the harmonics are trigonometric polynomials of degree < N/2, for
    /// which the rectangle rule is exact; what remains is rounding of ~600 harmonics × 4096
    /// samples of size σ ≈ 0.01 m (1e-10 m² against values up to ≈ 1 m²).
    #[test]
    fn record_transform_matches_dft_of_samples() {
        let realization = Iso8608Roughness::new(RoughnessClass::D, RECORD_M, 3)
            .unwrap()
            .realize()
            .unwrap();
        let (grid, values) = sampled(&realization, POINTS);
        let complex: Vec<Complex64> = values.iter().map(|&v| Complex64::new(v, 0.0)).collect();
        let spectrum = forward_space(grid, &complex).unwrap();
        let ks = grid.wavenumbers_fft_order();
        for m in (0..grid.n).step_by(7) {
            let analytic = realization.wavenumber_content(ks[m]);
            assert!(
                (spectrum[m] - analytic).norm() < 1e-10,
                "k = {}: {} vs {analytic}",
                ks[m],
                spectrum[m]
            );
        }
        assert_eq!(realization.height_m_at(-RECORD_M), 0.0);
    }

    #[test]
    fn invalid_parameters_name_the_key() {
        assert!(matches!(
            Iso8608Roughness::new(RoughnessClass::A, 10.0, 0),
            Err(ProfileError::RecordTooShort { length_m, .. }) if length_m == 10.0
        ));
        let mut r = Iso8608Roughness::new(RoughnessClass::A, 100.0, 0).unwrap();
        r.k_max_rad_m = 0.01;
        assert!(matches!(r.validate(), Err(ProfileError::EmptyBand { .. })));
        r.k_max_rad_m = f64::NAN;
        assert!(
            matches!(r.validate(), Err(ProfileError::BadValue { ref key, .. }) if key == "k_max_rad_m")
        );
    }
}
