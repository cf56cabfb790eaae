//! The kernel `(G_z, G_r)(k, ω)` of one frequency tabulated on `k` and interpolated: the
//! direct sums need it at `k = sqrt(k_x² + k_y²)` for every `(k_x, k_y)` node, which is
//! ~100 times more evaluations than distinct scales of the kernel.
//!
//! Three segments, each with cubic Lagrange interpolation in its own grid coordinate:
//!
//! ```text
//! [0, k_lo]         uniform, step h = δ k_lo / points_per_pole_width
//! [k_lo, k_band]    geometric, ratio 1 + δ / points_per_pole_width      k_band = k_hi (1 + m)
//! [k_band, k_end]   geometric, ratio 1 + 1 / points_per_k               (smooth, ~ A/k)
//! ```
//!
//! A pole at `k` has the half-width `δ k` (`δ` of [`crate::soil::grid::PoleBand`]), so the
//! geometric step `δ k / points_per_pole_width` samples every pole of the band, and the
//! branch points of the half-space (whose square roots are smoothed over `β k`), with
//! `points_per_pole_width` nodes per half-width; the cubic error of a Lorentzian is then
//! `~ (1/p)⁴/16` of its peak (1.5e-5 for p = 8, 1e-6 for the default 16; the half-space's
//! branch points, smoothed over `β k` only, leave up to 6.5e-6 on table 4.7). A uniform step
//! `δ k_lo / p` over the whole band, as before, costs `(k_hi/k_lo) / ln(k_hi/k_lo)` times more
//! evaluations: 10⁴ against 1.6·10³ per frequency for table 4.7, where
//! `C_p,max / C_s,min = 18.6`.

use crate::soil::grid::PoleBand;
use crate::soil::AxisymmetricKernel;
use num_complex::Complex64;

/// One segment of the table: `k(u) = k0 + h u` (uniform) or `k0 ρ^u` (geometric).
struct Segment {
    k0: f64,
    /// `1 / k0` (geometric segments).
    inv_k0: f64,
    /// Step `h` (uniform) or `ln ρ` (geometric).
    step: f64,
    /// `1 / step`.
    inv_step: f64,
    geometric: bool,
    /// Intervals; the values hold one node before and two after them.
    n: usize,
    /// Index of the segment's node `u = −1` in the value arrays.
    first: usize,
}

impl Segment {
    fn k_at(&self, u: f64) -> f64 {
        if self.geometric {
            self.k0 * (self.step * u).exp()
        } else {
            self.k0 + self.step * u
        }
    }

    /// The grid coordinate `u` of `k` (`k ≥ k0`); the geometric one through
    /// [`LnTable::ln`], which the sums call once per node.
    #[inline]
    fn coordinate(&self, k: f64, ln: &LnTable) -> f64 {
        if self.geometric {
            ln.ln(k * self.inv_k0) * self.inv_step
        } else {
            (k - self.k0) * self.inv_step
        }
    }
}

/// A tabulated kernel of one frequency.
pub(crate) struct KernelTable {
    segments: [Segment; 3],
    /// `[G_z, G_r]` at the nodes, side by side: one interpolation reads one run of memory.
    values: Vec<[Complex64; 2]>,
    k_end: f64,
    ln: &'static LnTable,
}

/// Cubic Lagrange weights of the nodes `i−1, i, i+1, i+2` at `s ∈ [0, 1]` between `i` and
/// `i+1`.
#[inline]
fn cubic_weights(s: f64) -> [f64; 4] {
    // Products by 1/6 and 1/2, not divisions: the sums call this once per node.
    const SIXTH: f64 = 1.0 / 6.0;
    let (a, b, c, d) = (s + 1.0, s, s - 1.0, s - 2.0);
    [
        -b * c * d * SIXTH,
        a * c * d * 0.5,
        -a * b * d * 0.5,
        a * b * c * SIXTH,
    ]
}

impl KernelTable {
    /// Tabulates `kernel` at `omega` up to `k_end` (≥ the largest `k` that will be asked),
    /// with `points_per_pole_width` nodes per pole half-width in the band and a step
    /// `k / points_per_k` beyond it.
    pub(crate) fn new(
        kernel: &(dyn AxisymmetricKernel + '_),
        band: &PoleBand,
        omega: Complex64,
        k_end: f64,
        points_per_pole_width: f64,
        points_per_k: f64,
    ) -> Self {
        let (_, k_band) = band.dense_interval();
        let k_lo = band.k_lo.min(k_band);
        let delta = band.relative_width;
        let h = delta * k_lo / points_per_pole_width;
        let n1 = ((k_lo / h).ceil() as usize).max(1);
        let h = k_lo / n1 as f64;
        let geometric = |k0: f64, k1: f64, ratio: f64| {
            let n = (((k1 / k0).ln() / ratio.ln()).ceil() as usize).max(1);
            (n, (k1 / k0).ln() / n as f64)
        };
        let (n2, step2) = geometric(
            k_lo,
            k_band.max(k_lo * (1.0 + 1e-9)),
            1.0 + delta / points_per_pole_width,
        );
        let k_end = k_end.max(k_band * (1.0 + 1e-9));
        let (n3, step3) = geometric(k_band, k_end, 1.0 + 1.0 / points_per_k);
        let mut first = 0;
        let mut segment = |k0: f64, step: f64, geometric, n| {
            let s = Segment {
                k0,
                inv_k0: 1.0 / k0,
                step,
                inv_step: 1.0 / step,
                geometric,
                n,
                first,
            };
            first += n + 4;
            s
        };
        let segments = [
            segment(0.0, h, false, n1),
            segment(k_lo, step2, true, n2),
            segment(k_band, step3, true, n3),
        ];
        let mut values = Vec::with_capacity(first);
        for s in &segments {
            // One node before the segment and two after it, so that every interval has four
            // neighbours in its own coordinate; the kernel is even (G_z) and odd (G_r) in k.
            for i in -1..=(s.n as i64 + 2) {
                let k = s.k_at(i as f64);
                let g = kernel.vertical_force(k.abs(), omega);
                values.push([g.uz, if k < 0.0 { -g.ur } else { g.ur }]);
            }
        }
        Self {
            segments,
            values,
            k_end,
            ln: LnTable::get(),
        }
    }

    /// `k = sqrt((m h)² + k_y²)` and `[G_z, G_r](k)` at the nodes `m = m0 … m1` of one
    /// `k_x` sum, into `k` and `values` (cleared first). A loop of its own, apart from the
    /// sums: each node's lookup is a long chain of dependent operations, and only a short
    /// loop body lets the processor run several nodes' chains at once.
    #[inline(always)]
    pub(crate) fn eval_nodes(
        &self,
        h: f64,
        (m0, m1): (usize, usize),
        k_y: f64,
        k: &mut Vec<f64>,
        values: &mut Vec<[Complex64; 2]>,
    ) {
        k.clear();
        k.extend((m0..=m1).map(|m| {
            let kx = m as f64 * h;
            (kx * kx + k_y * k_y).sqrt()
        }));
        values.clear();
        values.extend(k.iter().map(|&k| {
            let (uz, ur) = self.eval(k);
            [uz, ur]
        }));
    }

    /// `(G_z, G_r)` at `k` (0 ≤ k ≤ k_end).
    #[inline(always)]
    pub(crate) fn eval(&self, k: f64) -> (Complex64, Complex64) {
        assert!(
            k <= self.k_end * (1.0 + 1e-9),
            "k = {k} beyond the kernel table"
        );
        let s = if k < self.segments[1].k0 {
            &self.segments[0]
        } else if k < self.segments[2].k0 {
            &self.segments[1]
        } else {
            &self.segments[2]
        };
        let u = s.coordinate(k, self.ln).max(0.0);
        // u ≥ 0: the truncation is the floor (as i64: one instruction each way, as usize
        // is not).
        let i = (u as i64).min(s.n as i64 - 1);
        let w = cubic_weights(u - i as f64);
        let i = i as usize;
        let v = &self.values[s.first + i..s.first + i + 4];
        let mut g = [Complex64::new(0.0, 0.0); 2];
        for (vj, wj) in v.iter().zip(w) {
            g[0] += vj[0] * wj;
            g[1] += vj[1] * wj;
        }
        (g[0], g[1])
    }
}

/// Bits of the mantissa that index [`LnTable`].
const LN_TABLE_BITS: u32 = 8;

/// `ln x` of a positive normal `x` by a table of `ln c_j` at the centres `c_j` of
/// `2^LN_TABLE_BITS` intervals of the mantissa and the series of `ln(1 + r)`,
/// `|r| < 2^−(LN_TABLE_BITS+1)`, to `r⁵` (the next term is below `1e-17`): within a few units
/// of the last place of the library logarithm (test `ln_table_matches_the_library_logarithm`),
/// without its call and special cases, once per node of the sums.
pub(crate) struct LnTable {
    /// `(c_j, 1/c_j, ln c_j)`.
    centres: Vec<(f64, f64, f64)>,
}

impl LnTable {
    fn get() -> &'static LnTable {
        static TABLE: std::sync::OnceLock<LnTable> = std::sync::OnceLock::new();
        TABLE.get_or_init(|| {
            let n = 1usize << LN_TABLE_BITS;
            let centres = (0..n)
                .map(|j| {
                    let c = 1.0 + (j as f64 + 0.5) / n as f64;
                    (c, 1.0 / c, c.ln())
                })
                .collect();
            LnTable { centres }
        })
    }

    /// `ln x`, `x` positive and normal (not checked: the callers pass `k / k0 ≥ 1`).
    #[inline]
    fn ln(&self, x: f64) -> f64 {
        // ln 2 = LN2_HI + LN2_LO, LN2_HI with its last 21 mantissa bits zero: `e · LN2_HI` is
        // exact for |e| < 2^11.
        const LN2_HI: f64 = f64::from_bits(0x3fe6_2e42_fee0_0000);
        const LN2_LO: f64 = f64::from_bits(0x3dea_39ef_3579_3c76);
        let bits = x.to_bits();
        let exponent = ((bits >> 52) as i64 - 1023) as f64;
        let mantissa = bits & ((1u64 << 52) - 1);
        let (c, inv_c, ln_c) = self.centres[(mantissa >> (52 - LN_TABLE_BITS)) as usize];
        let m = f64::from_bits(mantissa | (1023u64 << 52));
        let r = (m - c) * inv_c;
        // r − r²/2 + r³/3 − r⁴/4 + r⁵/5 in three levels of dependent operations (Estrin).
        let r2 = r * r;
        let series = r + r2 * ((-0.5 + r * (1.0 / 3.0)) + r2 * (-0.25 + r * 0.2));
        exponent * LN2_HI + (ln_c + (series + exponent * LN2_LO))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ln_table_matches_the_library_logarithm() {
        let table = LnTable::get();
        let mut worst: f64 = 0.0;
        // Log-spaced over the normal range, and either side of every power of two and of the
        // table's interval edges near 1 (where ln x is small and only absolute error counts).
        let mut xs: Vec<f64> = (0..200_001)
            .map(|i| (-700.0 + 1400.0 * i as f64 / 200_000.0).exp())
            .collect();
        for e in -60..60 {
            let p = 2f64.powi(e);
            xs.extend([p, p * (1.0 + 1e-15), p * (1.0 - 1e-16), p * 1.999_999_999]);
        }
        for j in 0..(1 << LN_TABLE_BITS) {
            let edge = 1.0 + j as f64 / (1 << LN_TABLE_BITS) as f64;
            xs.extend([edge, edge * (1.0 + 3e-16), edge * (1.0 - 3e-16)]);
        }
        for x in xs {
            let exact = x.ln();
            let error = (table.ln(x) - exact).abs() / exact.abs().max(1.0);
            worst = worst.max(error);
        }
        // A few units of the last place: 2.2e-16 is one ulp of 1.
        assert!(worst <= 4.5e-16, "worst error {worst:e}");
    }

    #[test]
    fn the_table_follows_the_kernel_of_table_4_7_through_its_segments() {
        // The module doc's bound for a pole, (1/p)⁴/16 of its peak, is 1e-6 for the default
        // p = 16 (the nodes sit 1/p of a half-width apart); the branch points of the
        // half-space, square roots smoothed over β k only, are harder: measured 6.5e-6 just
        // above the S branch point at 3 Hz, 1.8e-6 at 31 Hz. Asserted against the kernel
        // itself between the nodes of every segment, relative to the largest |G| met.
        use crate::soil::{LayeredKernel, SoilProfile};
        let kernel = LayeredKernel::new(&SoilProfile::report_table_4_7(), 0.0, 0.0).unwrap();
        for f_hz in [3.0, 31.0] {
            let omega = Complex64::new(2.0 * std::f64::consts::PI * f_hz, 0.0);
            let band = PoleBand::new(&kernel, omega);
            let k_end = 12.0 * band.k_hi;
            let table = KernelTable::new(&kernel, &band, omega, k_end, 16.0, 64.0);
            let n = 40_000;
            let (mut peak, mut worst): (f64, f64) = (0.0, 0.0);
            for i in 0..=n {
                // An irrational stride: never on a node.
                let k = k_end * ((i as f64 * 0.618_033_988_749_895) % 1.0);
                let exact = kernel.vertical_force(k, omega);
                let (uz, ur) = table.eval(k);
                peak = peak.max(exact.uz.norm()).max(exact.ur.norm());
                worst = worst
                    .max((uz - exact.uz).norm())
                    .max((ur - exact.ur).norm());
            }
            assert!(
                worst <= 1e-5 * peak,
                "{f_hz} Hz: {:e} of the peak",
                worst / peak
            );
        }
    }
}
