//! Numbers as roadvib's tables write them: scientific notation with 10 significant digits,
//! exactly what `format!("{v:.9e}")` gives (`-1.234567890e-5`, `1.000000000e0`, `NaN`), but
//! several times faster for the values a table holds.
//!
//! A map's records are ≈ 10⁷ numbers, and the general exact formatting of the standard library
//! (`{:.9e}`) was most of the time of writing them. The digits are the exact decimal value of
//! the `f64` rounded half to even at 10 significant digits; for `1e-23 ≤ |v| < 1e10` they come
//! from one 128-bit product `m · 5^p` and a shift (`v = m 2^e`, `v 10^p = m 5^p 2^(e+p)`),
//! elsewhere (and for zeros, subnormals, NaN and infinities) from the standard library. The
//! tests compare both against `{:.9e}` on random values, ties and powers of ten.

/// Appends `v` as `format!("{v:.9e}")` would to `out`.
pub fn push_sci9(out: &mut Vec<u8>, v: f64) {
    match digits(v) {
        Some((q, exponent)) => {
            if v < 0.0 {
                out.push(b'-');
            }
            let mut d = [0_u8; 10];
            let mut q = q;
            for pair in d.chunks_exact_mut(2).rev() {
                let two = (q % 100) as usize;
                q /= 100;
                pair.copy_from_slice(&DIGIT_PAIRS[2 * two..2 * two + 2]);
            }
            out.push(d[0]);
            out.push(b'.');
            out.extend_from_slice(&d[1..]);
            out.push(b'e');
            let mut buf = [0_u8; 4];
            out.extend_from_slice(format_exponent(&mut buf, exponent));
        }
        None => {
            use std::io::Write;
            write!(out, "{v:.9e}").expect("writing into a Vec cannot fail");
        }
    }
}

/// The decimal exponent as `{:e}` writes it (`0`, `-5`, `12`), in `buf`.
fn format_exponent(buf: &mut [u8; 4], exponent: i32) -> &[u8] {
    let mut n = exponent.unsigned_abs();
    let mut at = buf.len();
    loop {
        at -= 1;
        buf[at] = b'0' + (n % 10) as u8;
        n /= 10;
        if n == 0 {
            break;
        }
    }
    if exponent < 0 {
        at -= 1;
        buf[at] = b'-';
    }
    &buf[at..]
}

/// Largest `p` with `5^p · 2^53 < 2^128`.
const MAX_P: i32 = 32;

/// `5^p` for `p = 0 … MAX_P`.
const POW5: [u128; MAX_P as usize + 1] = {
    let mut t = [1_u128; MAX_P as usize + 1];
    let mut p = 1;
    while p < t.len() {
        t[p] = t[p - 1] * 5;
        p += 1;
    }
    t
};

/// `"00" "01" … "99"`.
const DIGIT_PAIRS: [u8; 200] = {
    let mut t = [0_u8; 200];
    let mut n = 0;
    while n < 100 {
        t[2 * n] = b'0' + (n / 10) as u8;
        t[2 * n + 1] = b'0' + (n % 10) as u8;
        n += 1;
    }
    t
};

/// `(q, E)` with `10⁹ ≤ q < 10¹⁰` and `|v| ≈ q 10^(E−9)` rounded half to even, for the range
/// the fast path covers; `None` elsewhere.
fn digits(v: f64) -> Option<(u64, i32)> {
    let a = v.abs();
    if !(1e-23..1e10).contains(&a) {
        return None;
    }
    let bits = a.to_bits();
    let biased = ((bits >> 52) & 0x7ff) as i32;
    let m = u128::from((bits & ((1_u64 << 52) - 1)) | (1_u64 << 52));
    let e = biased - 1075;
    // E = floor(log10 a) is floor(log10 2^(e + 52)) or one more (a ∈ [2^(e+52), 2^(e+53))):
    // floor(x log10 2) = (x · 78913) >> 18 for |x| < 2000; the loop corrects up.
    let mut exponent = ((e + 52) * 78_913) >> 18;
    loop {
        let p = 9 - exponent;
        if !(0..=MAX_P).contains(&p) {
            return None;
        }
        // a 10^p = m 5^p 2^(e + p), exactly.
        let num = m * POW5[p as usize];
        let shift = e + p;
        let (floor, rem_cmp_half, odd) = if shift >= 0 {
            if shift >= 64 || num.leading_zeros() <= shift as u32 {
                return None;
            }
            let q = num << shift;
            (q, std::cmp::Ordering::Less, false)
        } else {
            let s = (-shift) as u32;
            if s >= 127 {
                return None;
            }
            let q = num >> s;
            let rem = num & ((1_u128 << s) - 1);
            let half = 1_u128 << (s - 1);
            (q, rem.cmp(&half), q & 1 == 1)
        };
        if floor >= 10_000_000_000 {
            exponent += 1;
            continue;
        }
        if floor < 1_000_000_000 {
            exponent -= 1;
            continue;
        }
        let up = match rem_cmp_half {
            std::cmp::Ordering::Greater => true,
            std::cmp::Ordering::Equal => odd,
            std::cmp::Ordering::Less => false,
        };
        let q = floor as u64 + u64::from(up);
        return Some(if q == 10_000_000_000 {
            (1_000_000_000, exponent + 1)
        } else {
            (q, exponent)
        });
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};

    fn check(v: f64) {
        let mut out = Vec::new();
        push_sci9(&mut out, v);
        assert_eq!(
            String::from_utf8(out).unwrap(),
            format!("{v:.9e}"),
            "{v:e} (bits {:#x})",
            v.to_bits()
        );
    }

    /// Log-uniform values over the fast path's range and beyond, both signs.
    #[test]
    fn equals_std_on_random_values() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        for _ in 0..300_000 {
            let v = 10_f64.powf(rng.random_range(-30.0..15.0));
            if (1e-22..1e10).contains(&v) {
                assert!(digits(v).is_some(), "{v:e} takes the slow path");
            }
            check(v);
            check(-v);
        }
        // Any bit pattern (NaN, infinities, subnormals, huge and tiny values).
        for _ in 0..100_000 {
            check(f64::from_bits(rng.random()));
        }
    }

    /// Exact ties at the 10th digit (short binary fractions, e.g. 2⁻¹⁵ = 3.0517578125e-5 has
    /// 11 digits ending in 5), integers, and the neighbours of powers of ten, where the estimate
    /// of the exponent and the carry into a new decade are decided.
    #[test]
    fn equals_std_on_ties_and_powers_of_ten() {
        for j in 0..80 {
            for k in 1..2000_u64 {
                check(k as f64 * 2_f64.powi(-j));
                check((k * 1_000_003) as f64 * 2_f64.powi(-j));
            }
        }
        for k in -30..12 {
            let p: f64 = format!("1e{k}").parse().unwrap();
            let mut v = p;
            for _ in 0..50 {
                v = f64::from_bits(v.to_bits() - 1);
                check(v);
            }
            let mut v = p;
            for _ in 0..50 {
                check(v);
                v = f64::from_bits(v.to_bits() + 1);
            }
            // Values rounding up into the next decade: 9.9999999995 · 10^k and around it.
            let r: f64 = format!("9.9999999995e{k}").parse().unwrap();
            let mut v = f64::from_bits(r.to_bits() - 20);
            for _ in 0..40 {
                check(v);
                v = f64::from_bits(v.to_bits() + 1);
            }
        }
        for v in [
            0.0,
            -0.0,
            1.0,
            -1.0,
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::MIN_POSITIVE,
            5e-324,
            f64::MAX,
        ] {
            check(v);
        }
    }
}
