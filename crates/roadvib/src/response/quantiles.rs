//! Quantiles of a sample of results (an ensemble of soils, Monte Carlo realizations): the
//! 5/50/95 % levels that `summary`-type outputs report as
//! `"ppv_quantiles_m_s": {"x": {"p05", "p50", "p95"}, …}`, and a distribution-free
//! confidence interval of a quantile.
//!
//! # Definition
//!
//! For a sorted sample `v_1 ≤ … ≤ v_n` with weights `w_i > 0`, `C_i = w_1 + … + w_i`,
//! `W = C_n`, the point `v_i` sits at the probability
//!
//! ```text
//! p_i = (C_i − w_i/2 − w_1/2) / (W − w_1/2 − w_n/2)
//! ```
//!
//! and the quantile `Q(p)` interpolates linearly between these points (`p_1 = 0`,
//! `p_n = 1`). With equal weights `p_i = (i − 1)/(n − 1)`: Hyndman & Fan's type 7, the
//! default of NumPy's `quantile` and of R. A single value is every quantile.
//!
//! # Confidence interval of a quantile
//!
//! The number of sample values below the true `p`-quantile is binomial `(n, p)`; with its
//! normal approximation, the order statistics of ranks `⌊np − z σ⌋` and `⌈np + z σ⌉ + 1`,
//! `σ = sqrt(n p (1 − p))`, bracket the quantile with a confidence of about `Φ(z) − Φ(−z)`
//! ([Conover 1999] §3.2; `z = 1.96` for 95 %). The ranks are clamped to `1 … n`; the
//! approximation needs `n p (1 − p)` of a few units at least (about 100 samples for the 5 %
//! and 95 % quantiles).
//!
//! # References
//!
//! - [Hyndman & Fan 1996] R. J. Hyndman, Y. Fan, "Sample quantiles in statistical packages",
//!   The American Statistician 50(4), 361–365 (1996). doi:10.2307/2684934
//! - [Conover 1999] W. J. Conover, *Practical Nonparametric Statistics*, 3rd ed., Wiley
//!   (1999).

use serde::{Deserialize, Serialize};

/// The 5 %, 50 % and 95 % quantiles of a quantity.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Quantiles {
    /// 5 % quantile.
    pub p05: f64,
    /// Median.
    pub p50: f64,
    /// 95 % quantile.
    pub p95: f64,
}

impl Quantiles {
    /// The quantiles of an equally weighted sample (type 7); `None` if it is empty or holds
    /// a non-finite value.
    pub fn of(values: &[f64]) -> Option<Self> {
        Self::of_weighted(values, &vec![1.0; values.len()])
    }

    /// The quantiles of a weighted sample (module doc); `None` if it is empty, a value is
    /// not finite, or a weight is not finite and > 0 (or the lengths differ).
    pub fn of_weighted(values: &[f64], weights: &[f64]) -> Option<Self> {
        Some(Self {
            p05: weighted_quantile(values, weights, 0.05)?,
            p50: weighted_quantile(values, weights, 0.5)?,
            p95: weighted_quantile(values, weights, 0.95)?,
        })
    }
}

/// [`Quantiles`] of the three components of a vector quantity.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct QuantilesXyz {
    /// Across the road.
    pub x: Quantiles,
    /// Along the road.
    pub y: Quantiles,
    /// Up.
    pub z: Quantiles,
}

/// The `p`-quantile (`0 ≤ p ≤ 1`) of `values` with `weights` (module doc); `None` if the
/// sample is empty, a value is not finite, a weight is not finite and > 0, the lengths
/// differ or `p` is outside `[0, 1]`.
pub fn weighted_quantile(values: &[f64], weights: &[f64], p: f64) -> Option<f64> {
    let valid = !values.is_empty()
        && values.len() == weights.len()
        && (0.0..=1.0).contains(&p)
        && values.iter().all(|v| v.is_finite())
        && weights.iter().all(|w| w.is_finite() && *w > 0.0);
    if !valid {
        return None;
    }
    let mut pairs: Vec<(f64, f64)> = values
        .iter()
        .copied()
        .zip(weights.iter().copied())
        .collect();
    pairs.sort_by(|a, b| a.0.total_cmp(&b.0));
    let n = pairs.len();
    if n == 1 {
        return Some(pairs[0].0);
    }
    let total: f64 = pairs.iter().map(|(_, w)| w).sum();
    let (w_first, w_last) = (pairs[0].1, pairs[n - 1].1);
    let span = total - 0.5 * (w_first + w_last);
    let mut cumulative = 0.0;
    let positions: Vec<f64> = pairs
        .iter()
        .map(|&(_, w)| {
            cumulative += w;
            ((cumulative - 0.5 * w - 0.5 * w_first) / span).clamp(0.0, 1.0)
        })
        .collect();
    let upper = positions.partition_point(|&q| q < p).clamp(1, n - 1);
    let (p0, p1) = (positions[upper - 1], positions[upper]);
    let (v0, v1) = (pairs[upper - 1].0, pairs[upper].0);
    if p1 <= p0 {
        return Some(v1);
    }
    let t = ((p - p0) / (p1 - p0)).clamp(0.0, 1.0);
    Some(v0 + t * (v1 - v0))
}

/// A distribution-free confidence interval `(low, high)` of the `p`-quantile of an equally
/// weighted sample, with the normal quantile `z` (1.96: about 95 %; module doc). `None` for
/// an empty sample, a non-finite value, `p` outside `(0, 1)` or `z ≤ 0`.
pub fn quantile_interval(values: &[f64], p: f64, z: f64) -> Option<(f64, f64)> {
    if values.is_empty()
        || !(p > 0.0 && p < 1.0)
        || z.is_nan()
        || z <= 0.0
        || values.iter().any(|v| !v.is_finite())
    {
        return None;
    }
    let mut sorted = values.to_vec();
    sorted.sort_by(f64::total_cmp);
    let n = sorted.len() as f64;
    let sigma = (n * p * (1.0 - p)).sqrt();
    let low_rank = (n * p - z * sigma).floor().clamp(1.0, n);
    let high_rank = ((n * p + z * sigma).ceil() + 1.0).clamp(1.0, n);
    Some((
        sorted[low_rank as usize - 1],
        sorted[high_rank as usize - 1],
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// NumPy 2.2 `np.quantile(v, q)` (default method "linear" = type 7), worked by hand:
    /// for `[1, 2, 3, 4]`, `h = (n − 1) q` gives 1.15, 2.5, 3.85 at q = 0.05, 0.5, 0.95.
    #[test]
    fn equal_weights_are_type_7() {
        let q = Quantiles::of(&[4.0, 1.0, 3.0, 2.0]).unwrap();
        assert!(
            (q.p05 - 1.15).abs() < 1e-12
                && (q.p50 - 2.5).abs() < 1e-12
                && (q.p95 - 3.85).abs() < 1e-12,
            "{q:?}"
        );
        // 0..=100: the p-quantile is 100 p exactly
        let v: Vec<f64> = (0..=100).map(f64::from).collect();
        let q = Quantiles::of(&v).unwrap();
        assert!(
            (q.p05 - 5.0).abs() < 1e-9
                && (q.p50 - 50.0).abs() < 1e-9
                && (q.p95 - 95.0).abs() < 1e-9
        );
        assert_eq!(
            Quantiles::of(&[7.0]),
            Some(Quantiles {
                p05: 7.0,
                p50: 7.0,
                p95: 7.0
            })
        );
        assert_eq!(Quantiles::of(&[]), None);
        assert_eq!(Quantiles::of(&[1.0, f64::NAN]), None);
    }

    /// Integer weights equal repeated values up to the position rule: a weight of 2 on one
    /// value moves the median towards it; weights scale out.
    #[test]
    fn weights_shift_and_scale_out() {
        let v = [1.0, 2.0, 3.0];
        let even = weighted_quantile(&v, &[1.0, 1.0, 1.0], 0.5).unwrap();
        let heavy = weighted_quantile(&v, &[1.0, 1.0, 4.0], 0.5).unwrap();
        let scaled = weighted_quantile(&v, &[3.0, 3.0, 12.0], 0.5).unwrap();
        assert_eq!(even, 2.0);
        // positions 0, 1/3.5, 1: Q(0.5) = 2 + (0.5 − 1/3.5)/(1 − 1/3.5) = 2.3
        assert!((heavy - 2.3).abs() < 1e-12, "{heavy}");
        assert!((heavy - scaled).abs() < 1e-12);
        assert_eq!(weighted_quantile(&v, &[1.0, 0.0, 1.0], 0.5), None);
        assert_eq!(weighted_quantile(&v, &[1.0, 1.0], 0.5), None);
    }

    /// The 95 % interval of the median of 0..=1000 is about ±31 ranks (1.96 · sqrt(1001/4)).
    #[test]
    fn median_interval_width() {
        let v: Vec<f64> = (0..=1000).map(f64::from).collect();
        let (lo, hi) = quantile_interval(&v, 0.5, 1.96).unwrap();
        // ranks ⌊500.5 − 31.01⌋ = 469 and ⌈500.5 + 31.01⌉ + 1 = 533
        assert_eq!((lo, hi), (468.0, 532.0));
        assert_eq!(quantile_interval(&v, 1.0, 1.96), None);
    }
}
