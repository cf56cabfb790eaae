//! The site cache: transfer functions depend on the site only (soil, road, receivers, load
//! position, time grid, `k_y` step and numerical parameters), so `roadvib run` stores them on
//! disk under a hash of exactly those inputs and reuses them when only the vehicle, the
//! profile or the speed changes.
//!
//! The `k_y` step is kept out of the key: the synthesis runs on the table's own nodes at any
//! speed, and an entry serves every run whose step is a whole multiple of its own
//! ([`TransferFunctions::with_ky_step`]: the nodes a cold run would compute). With the
//! default step `2π df / v` a site computed at one speed thus serves that speed and `v/2`,
//! `v/3`, …; a scenario that fixes `[computation] image_distance_m` has one step for every
//! speed. Entries of one site are `site-<hash of the key>-<bits of the step>.bin`.
//!
//! An entry never serves stale results: the full description of the site inputs (`key`, the
//! `Debug` text of every input, which prints `f64` exactly) is stored in the entry and compared
//! on load, not just its hash. A truncated or corrupt entry fails its length checks or its
//! checksum and is recomputed. Entries with warnings are not stored (warnings are not
//! serialised, and a doubtful result should be recomputed and seen).
//!
//! Format (little-endian): `RVSITE03`, key (u64 length + UTF-8), then the arrays of
//! [`TransferFunctions`] each as u64 length + values, then the u64 checksum of all preceding
//! bytes ([`checksum`]). Version 02 keyed entries without the `k_y` step and holds tables
//! computed after the change of the below-surface truncation; 03 has the word-wise checksum.
//! Entries of other versions are never read.

use anyhow::{Context, Result};
use num_complex::Complex64;
use roadvib::transfer::{Receiver, TransferFunctions, TransferGridParams, TransferInfo};
use std::path::{Path, PathBuf};

const MAGIC: &[u8; 8] = b"RVSITE03";

/// The cache folder: `--cache-dir`, else `$ROADVIB_CACHE_DIR`, else `$XDG_CACHE_HOME/roadvib`,
/// else `$HOME/.cache/roadvib`, else `.roadvib-cache` in the working directory.
pub fn cache_dir(flag: Option<&Path>) -> PathBuf {
    if let Some(p) = flag {
        return p.to_path_buf();
    }
    if let Some(p) = std::env::var_os("ROADVIB_CACHE_DIR") {
        return PathBuf::from(p);
    }
    if let Some(p) = std::env::var_os("XDG_CACHE_HOME") {
        return PathBuf::from(p).join("roadvib");
    }
    if let Some(p) = std::env::var_os("HOME") {
        return PathBuf::from(p).join(".cache").join("roadvib");
    }
    PathBuf::from(".roadvib-cache")
}

/// The entry's checksum: FNV-1a over 8-byte little-endian words (then the remaining
/// bytes), eight times fewer multiplications than byte-wise FNV-1a for a 30 MB table; any
/// changed byte changes its word and so, but for a 2^-64 chance, the sum.
fn checksum(bytes: &[u8]) -> u64 {
    let mut words = bytes.chunks_exact(8);
    let h = words.by_ref().fold(0xcbf2_9ce4_8422_2325_u64, |h, w| {
        (h ^ u64::from_le_bytes(w.try_into().expect("8 bytes"))).wrapping_mul(0x0100_0000_01b3)
    });
    words
        .remainder()
        .iter()
        .fold(h, |h, b| (h ^ *b as u64).wrapping_mul(0x0100_0000_01b3))
}

/// FNV-1a, 64 bits.
fn fnv1a(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325, |h, b| {
        (h ^ *b as u64).wrapping_mul(0x0100_0000_01b3)
    })
}

/// The file of the entry for `key` (the site without its `k_y` step) with step `ky_step_rad_m`.
pub fn entry_path(dir: &Path, key: &str, ky_step_rad_m: f64) -> PathBuf {
    dir.join(format!(
        "{}{:016x}.bin",
        entry_prefix(key),
        ky_step_rad_m.to_bits()
    ))
}

/// The start of the file names of every entry of the site `key`.
fn entry_prefix(key: &str) -> String {
    format!("site-{:016x}-", fnv1a(key.as_bytes()))
}

struct Writer(Vec<u8>);

impl Writer {
    fn u64(&mut self, v: u64) {
        self.0.extend_from_slice(&v.to_le_bytes());
    }
    fn f64s(&mut self, v: impl ExactSizeIterator<Item = f64>) {
        self.u64(v.len() as u64);
        for x in v {
            self.0.extend_from_slice(&x.to_le_bytes());
        }
    }
}

struct Reader<'a> {
    bytes: &'a [u8],
    at: usize,
}

impl Reader<'_> {
    fn take(&mut self, n: usize) -> Option<&[u8]> {
        let end = self.at.checked_add(n)?;
        let s = self.bytes.get(self.at..end)?;
        self.at = end;
        Some(s)
    }
    fn u64(&mut self) -> Option<u64> {
        Some(u64::from_le_bytes(self.take(8)?.try_into().ok()?))
    }
    /// An array of f64 as written by [`Writer::f64s`], read as complex `[re, im]` groups of
    /// `N`: one pass over the bytes, no intermediate vectors (the table is ≈ 30 MB).
    fn complex_arrays<const N: usize>(&mut self) -> Option<Vec<[Complex64; N]>> {
        let n = usize::try_from(self.u64()?).ok()?;
        if n % (2 * N) != 0 {
            return None;
        }
        let raw = self.take(n.checked_mul(8)?)?;
        let f = |b: &[u8]| f64::from_le_bytes(b.try_into().expect("8 bytes"));
        Some(
            raw.chunks_exact(16 * N)
                .map(|c| {
                    std::array::from_fn(|i| {
                        Complex64::new(f(&c[16 * i..16 * i + 8]), f(&c[16 * i + 8..16 * i + 16]))
                    })
                })
                .collect(),
        )
    }
    fn f64s(&mut self) -> Option<Vec<f64>> {
        let n = usize::try_from(self.u64()?).ok()?;
        let raw = self.take(n.checked_mul(8)?)?;
        Some(
            raw.chunks_exact(8)
                .map(|c| f64::from_le_bytes(c.try_into().expect("8 bytes")))
                .collect(),
        )
    }
}

fn complexes(v: &[f64]) -> Vec<Complex64> {
    v.chunks_exact(2)
        .map(|c| Complex64::new(c[0], c[1]))
        .collect()
}

/// Stores `tf` for `key` (atomically); does nothing for a result with warnings.
pub fn store(dir: &Path, key: &str, tf: &TransferFunctions) -> Result<()> {
    if !tf.info.warnings.is_empty() {
        return Ok(());
    }
    std::fs::create_dir_all(dir)
        .with_context(|| format!("cannot create the cache folder {}", dir.display()))?;
    let mut w = Writer(MAGIC.to_vec());
    w.u64(key.len() as u64);
    w.0.extend_from_slice(key.as_bytes());
    w.f64s(
        tf.receivers
            .iter()
            .flat_map(|r| [r.x_m, r.depth_m])
            .collect::<Vec<_>>()
            .into_iter(),
    );
    w.f64s(tf.omega.iter().copied());
    w.f64s([tf.x_source_m, tf.ky_step_rad_m, tf.info.dx_m].into_iter());
    w.f64s(tf.n_ky.iter().map(|&n| n as f64));
    w.f64s(tf.offsets.iter().map(|&n| n as f64));
    w.f64s(
        tf.values
            .iter()
            .flat_map(|h| h.iter().flat_map(|c| [c.re, c.im]))
            .collect::<Vec<_>>()
            .into_iter(),
    );
    w.f64s(
        tf.soil_impedance
            .iter()
            .flat_map(|k| k.iter().flat_map(|c| [c.re, c.im]))
            .collect::<Vec<_>>()
            .into_iter(),
    );
    w.f64s(tf.info.ky_max_rad_m.iter().copied());
    w.f64s(tf.info.n_fft.iter().map(|&n| n as f64));
    w.f64s(
        tf.info
            .kk_s_at_ky0
            .iter()
            .flat_map(|m| m.iter().flat_map(|c| [c.re, c.im]))
            .collect::<Vec<_>>()
            .into_iter(),
    );
    let sum = checksum(&w.0);
    w.u64(sum);
    let path = entry_path(dir, key, tf.ky_step_rad_m);
    crate::output::write_atomic(&path, |out| {
        out.write_all(&w.0)?;
        Ok(())
    })
}

/// The transfer functions of the site `key` on the grid `params`, from an entry of the same
/// site whose `k_y` step divides `params.ky_step_rad_m` (its own step first), or `None` when
/// there is none; entries for another key, truncated or corrupt are never used.
pub fn load(dir: &Path, key: &str, params: &TransferGridParams) -> Option<TransferFunctions> {
    let exact = entry_path(dir, key, params.ky_step_rad_m);
    let prefix = entry_prefix(key);
    let mut others: Vec<PathBuf> = std::fs::read_dir(dir)
        .ok()?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| {
            p != &exact
                && p.file_name()
                    .and_then(|n| n.to_str())
                    .is_some_and(|n| n.starts_with(&prefix) && n.ends_with(".bin"))
        })
        .collect();
    others.sort();
    std::iter::once(exact)
        .chain(others)
        .filter_map(|path| read_entry(&path, key, params))
        .find_map(|tf| {
            if tf.ky_step_rad_m == params.ky_step_rad_m {
                Some(tf)
            } else {
                tf.with_ky_step(params.ky_step_rad_m)
            }
        })
}

/// The entry at `path` if it is intact and for `key`, with `params` but its own `k_y` step.
fn read_entry(path: &Path, key: &str, params: &TransferGridParams) -> Option<TransferFunctions> {
    let bytes = std::fs::read(path).ok()?;
    let (body, sum) = bytes.split_at(bytes.len().checked_sub(8)?);
    if checksum(body) != u64::from_le_bytes(sum.try_into().ok()?) {
        return None;
    }
    let mut r = Reader { bytes: body, at: 0 };
    if r.take(8)? != MAGIC {
        return None;
    }
    let n = usize::try_from(r.u64()?).ok()?;
    if r.take(n)? != key.as_bytes() {
        return None;
    }
    let receivers: Vec<Receiver> = r
        .f64s()?
        .chunks_exact(2)
        .map(|c| Receiver {
            x_m: c[0],
            depth_m: c[1],
        })
        .collect();
    let omega = r.f64s()?;
    let scalars = r.f64s()?;
    let n_ky: Vec<usize> = r.f64s()?.iter().map(|&v| v as usize).collect();
    let offsets: Vec<usize> = r.f64s()?.iter().map(|&v| v as usize).collect();
    let values: Vec<[Complex64; 3]> = r.complex_arrays()?;
    let soil_impedance: Vec<[Complex64; 2]> = r.complex_arrays()?;
    let ky_max_rad_m = r.f64s()?;
    let n_fft: Vec<usize> = r.f64s()?.iter().map(|&v| v as usize).collect();
    let kk_s_at_ky0 = complexes(&r.f64s()?)
        .chunks_exact(4)
        .map(nalgebra::Matrix2::from_column_slice)
        .collect();
    let consistent = r.at == body.len()
        && scalars.len() == 3
        && n_ky.len() == omega.len()
        && offsets.len() == omega.len() + 1
        && offsets.last() == Some(&values.len())
        && soil_impedance.len() == n_ky.iter().sum::<usize>()
        && values.len() == soil_impedance.len() * receivers.len();
    let params = TransferGridParams {
        ky_step_rad_m: scalars.get(1).copied()?,
        ..*params
    };
    consistent.then(|| TransferFunctions {
        receivers,
        omega,
        x_source_m: scalars[0],
        ky_step_rad_m: scalars[1],
        n_ky,
        offsets,
        values,
        soil_impedance,
        info: TransferInfo {
            params,
            ky_max_rad_m,
            n_fft,
            dx_m: scalars[2],
            kk_s_at_ky0,
            warnings: Vec::new(),
        },
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn table() -> TransferFunctions {
        let c = |a: f64, b: f64| Complex64::new(a, b);
        TransferFunctions {
            receivers: vec![
                Receiver {
                    x_m: 8.0,
                    depth_m: 0.0,
                },
                Receiver {
                    x_m: 24.0,
                    depth_m: 1.5,
                },
            ],
            omega: vec![0.3, 0.6],
            x_source_m: 0.75,
            ky_step_rad_m: 0.0219,
            n_ky: vec![2, 1],
            offsets: vec![0, 4, 6],
            values: (0..6)
                .map(|i| {
                    [
                        c(i as f64, -0.1),
                        c(0.0, 1e-9),
                        c(-3.5e-10, i as f64 * 1e-11),
                    ]
                })
                .collect(),
            soil_impedance: vec![[c(1e8, 2e7), c(3e7, 4e6)]; 3],
            info: TransferInfo {
                params: TransferGridParams {
                    ky_step_rad_m: 0.0219,
                    ..TransferGridParams::default()
                },
                ky_max_rad_m: vec![0.0219, 0.0],
                n_fft: vec![800, 400],
                dx_m: 0.0625,
                kk_s_at_ky0: vec![
                    nalgebra::Matrix2::new(
                        c(1.0, 2.0),
                        c(0.0, 0.0),
                        c(0.0, 0.0),
                        c(3.0, 4.0)
                    );
                    2
                ],
                warnings: vec![],
            },
        }
    }

    /// A stored entry comes back bit for bit; another key, a flipped byte or a truncated file
    /// is a miss, never a wrong result.
    #[test]
    fn round_trip_and_corruption_are_detected() {
        let dir = std::env::temp_dir().join(format!("roadvib-cache-test-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        let t = table();
        let params = TransferGridParams {
            ky_step_rad_m: t.ky_step_rad_m,
            ..TransferGridParams::default()
        };
        store(&dir, "site A", &t).unwrap();
        assert_eq!(load(&dir, "site A", &params), Some(t.clone()));
        assert_eq!(load(&dir, "site B", &params), None);
        let path = entry_path(&dir, "site A", t.ky_step_rad_m);
        let mut bytes = std::fs::read(&path).unwrap();
        bytes[100] ^= 0x01;
        std::fs::write(&path, &bytes).unwrap();
        assert_eq!(load(&dir, "site A", &params), None, "flipped byte");
        store(&dir, "site A", &t).unwrap();
        let bytes = std::fs::read(&path).unwrap();
        std::fs::write(&path, &bytes[..bytes.len() - 20]).unwrap();
        assert_eq!(load(&dir, "site A", &params), None, "truncated");
        std::fs::remove_dir_all(&dir).unwrap();
    }

    /// An entry serves a run whose step is a whole multiple of its own, with every M-th
    /// node, and no other step; the entry with the run's own step is preferred.
    #[test]
    fn an_entry_serves_whole_multiples_of_its_step() {
        let dir = std::env::temp_dir().join(format!("roadvib-cache-mult-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        let c = |a: f64| Complex64::new(a, -a);
        // Two frequencies, one receiver, step 0.01 rad/m, k_y,max 0.05 and 0.03 rad/m: 8 and
        // 6 nodes (with the 2 guard nodes of a direct computation).
        let n_ky = vec![8, 6];
        let values: Vec<[Complex64; 3]> = (0..14).map(|i| [c(i as f64), c(0.0), c(1.0)]).collect();
        let t = TransferFunctions {
            receivers: vec![Receiver {
                x_m: 8.0,
                depth_m: 0.0,
            }],
            omega: vec![0.3, 0.6],
            x_source_m: 0.75,
            ky_step_rad_m: 0.01,
            n_ky,
            offsets: vec![0, 8, 14],
            values,
            soil_impedance: (0..14).map(|i| [c(i as f64), c(2.0)]).collect(),
            info: TransferInfo {
                params: TransferGridParams {
                    ky_step_rad_m: 0.01,
                    ..TransferGridParams::default()
                },
                ky_max_rad_m: vec![0.05, 0.03],
                n_fft: vec![8, 8],
                dx_m: 0.0625,
                kk_s_at_ky0: vec![nalgebra::Matrix2::zeros(); 2],
                warnings: vec![],
            },
        };
        store(&dir, "site", &t).unwrap();
        let with_step = |s: f64| TransferGridParams {
            ky_step_rad_m: s,
            ..TransferGridParams::default()
        };
        let coarse = load(&dir, "site", &with_step(0.02)).expect("a multiple is served");
        assert_eq!(coarse.ky_step_rad_m, 0.02);
        assert_eq!(coarse.info.params.ky_step_rad_m, 0.02);
        // Nodes 0, 2, 4, 6 (k_y ≤ 0.06 ≥ 0.05) and 0, 2, 4 (≤ 0.04 ≥ 0.03), of the 8 and 6.
        assert_eq!(coarse.n_ky, vec![4, 3]);
        let re: Vec<f64> = coarse.values.iter().map(|h| h[0].re).collect();
        assert_eq!(re, vec![0.0, 2.0, 4.0, 6.0, 8.0, 10.0, 12.0]);
        assert_eq!(coarse.soil_impedance(1, 2)[0].re, 12.0);
        assert!(
            load(&dir, "site", &with_step(0.015)).is_none(),
            "not a multiple"
        );
        assert!(load(&dir, "site", &with_step(0.005)).is_none(), "finer");
        // A run at the coarse step stores its own entry, preferred from then on.
        let mut own = coarse.clone();
        own.values[1][0] = c(-1.0);
        store(&dir, "site", &own).unwrap();
        assert_eq!(load(&dir, "site", &with_step(0.02)), Some(own));
        assert_eq!(load(&dir, "site", &with_step(0.01)), Some(t));
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
