//! The site store: transfer functions depend on the site only (soil, road, receivers' `x` and
//! depth, load position, frequencies, grid parameters), so a caller can keep them on disk and
//! reuse them when only the vehicle, the profile or the speed changes. The caller chooses the
//! folder ([`SiteStore::new`]; [`default_dir`] gives the usual one).
//!
//! # Keys and entries
//!
//! An entry is keyed by the canonical description of its inputs ([`SiteKey`], built from the
//! typed inputs, stable across runs and platforms) and holds that description in full, compared
//! on load: a changed input is a miss even if the 64-bit hash of the file name collided. The
//! key starts with [`MODEL_REVISION`], which every change that alters transfer functions bumps,
//! so a numerical fix never serves tables computed before it.
//!
//! The `k_y` step is kept out of the key: the synthesis runs on the table's own nodes at any
//! speed, and an entry serves every request whose step is a whole multiple of its own
//! ([`TransferFunctions::with_ky_step`]: the nodes a direct computation would give). With the
//! default step `2π df / v` a site computed at one speed serves that speed and `v/2`, `v/3`,
//! …; a fixed image distance (`[computation] image_distance_m`) gives one step for every speed.
//! Entries of one site are `site-<hash of the key>-<bits of the step>.bin`.
//!
//! A truncated or corrupt entry fails its checksum or its length checks and is a miss; the
//! table read back passes [`TransferFunctions::validate`]. Tables with warnings are not stored
//! (warnings are not serialised, and a doubtful result should be recomputed and seen).
//!
//! # Format
//!
//! Little-endian: [`FORMAT`] (8 bytes); the key (u64 length + bytes); then, each as u64
//! length + values, the `f64` arrays `[ky_step, dx_m]`, `n_ky`, `offsets`, the values
//! `(re, im)` of `h̃`, of `K̃_s`, `k_y,max`, `n_fft` and `K̃_s(k_y = 0)`; then the u64
//! checksum of all preceding bytes ([`checksum`]). The receivers, frequencies and `x_S` are
//! those of the key. Entries of other formats (`RVSITE03` and earlier, keyed by text) are
//! never read.
//!
//! The `K̃_s` array is written empty unless the store keeps the soil impedance
//! ([`SiteStore::keeping_soil_impedance`]): the synthesis reads `h̃` and `K̃_s(k_y = 0)` only,
//! and the soil impedance per `(ω, k_y)` would add 2 values per 3 × receivers values of `h̃`
//! (13 % of a five-receiver entry). A store that keeps it treats an entry without it as a miss
//! (and replaces it by one with it, which serves both kinds of store); a store that does not
//! drops it on reading ([`TransferFunctions::soil_impedance`] is `None`).

mod housekeeping;
mod key;

pub use housekeeping::{Removed, StoreEntry};
pub use key::SiteKey;

use super::{transfer_functions, TransferError, TransferFunctions, TransferInfo, TransferRequest};
use crate::progress::Observer;
use num_complex::Complex64;
use std::path::{Path, PathBuf};

/// Revision of the numerical model of the transfer functions: an entry of another revision is
/// a miss. Bump it with every change that alters a transfer function (grids, truncations,
/// kernels, BEM), and say so in the CHANGELOG.
pub const MODEL_REVISION: u32 = 2;

/// The first 8 bytes of an entry: the format version.
pub const FORMAT: &[u8; 8] = b"RVSITE04";

/// The usual store folder: `$ROADVIB_CACHE_DIR`, else `$XDG_CACHE_HOME/roadvib`, else
/// `$HOME/.cache/roadvib`, else `.roadvib-cache` in the working directory.
pub fn default_dir() -> PathBuf {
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

/// An entry's checksum: FNV-1a over 8-byte little-endian words (then the remaining bytes),
/// eight times fewer multiplications than byte-wise FNV-1a for a 30 MB table; any changed byte
/// changes its word and so, but for a 2⁻⁶⁴ chance, the sum.
pub fn checksum(bytes: &[u8]) -> u64 {
    let mut sum = StreamingChecksum::new();
    sum.update(bytes);
    sum.finish()
}

/// Where a table came from ([`SiteStore::transfer_functions`]).
#[derive(Debug)]
pub struct Fetched {
    /// The transfer functions.
    pub table: TransferFunctions,
    /// Whether they were read from the store.
    pub from_store: bool,
    /// Why a computed table could not be stored, if it could not (the result is unaffected).
    pub write_error: Option<std::io::Error>,
}

/// A folder of site-store entries (module doc).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SiteStore {
    dir: PathBuf,
    keep_soil_impedance: bool,
}

impl SiteStore {
    /// The store in `dir` (created when the first entry is written).
    pub fn new(dir: impl Into<PathBuf>) -> Self {
        Self {
            dir: dir.into(),
            keep_soil_impedance: false,
        }
    }

    /// The same store, keeping the soil impedance `K̃_s` per `(ω, k_y)` in the tables it reads
    /// and writes (module doc): for callers that read [`TransferFunctions::soil_impedance`].
    pub fn keeping_soil_impedance(self) -> Self {
        Self {
            keep_soil_impedance: true,
            ..self
        }
    }

    /// The store's folder.
    pub fn dir(&self) -> &Path {
        &self.dir
    }

    /// The file of the entry for `key` with `k_y` step `ky_step_rad_m`.
    pub fn entry_path(&self, key: &SiteKey, ky_step_rad_m: f64) -> PathBuf {
        self.dir.join(format!(
            "{}{:016x}.bin",
            entry_prefix(key),
            ky_step_rad_m.to_bits()
        ))
    }

    /// The transfer functions of `request`: from an entry of the same site whose `k_y` step
    /// divides the request's (its own step first), else computed
    /// ([`transfer_functions`], reporting to `progress`) and stored.
    pub fn transfer_functions(
        &self,
        request: &TransferRequest,
        progress: Option<&dyn Observer>,
    ) -> Result<Fetched, TransferError> {
        if let Some(table) = self.load(request) {
            return Ok(Fetched {
                table,
                from_store: true,
                write_error: None,
            });
        }
        let table = transfer_functions(request, progress)?;
        let write_error = self.store(request, &table).err();
        Ok(Fetched {
            table,
            from_store: false,
            write_error,
        })
    }

    /// The transfer functions of `request` from the store, or `None` when no entry serves it;
    /// entries of another site, format or revision, truncated or corrupt are never used.
    pub fn load(&self, request: &TransferRequest) -> Option<TransferFunctions> {
        let key = SiteKey::of(request)?;
        let step = request.grid.ky_step_rad_m;
        let exact = self.entry_path(&key, step);
        let prefix = entry_prefix(&key);
        let mut others: Vec<PathBuf> = std::fs::read_dir(&self.dir)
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
            .filter_map(|path| read_entry(&path, &key, request, self.keep_soil_impedance))
            .find_map(|tf| {
                if tf.ky_step_rad_m == step {
                    Some(tf)
                } else {
                    tf.with_ky_step(step)
                }
            })
    }

    /// Stores `table`, computed for `request`, atomically; does nothing for a table with
    /// warnings or a request whose soil is given as kernels (no key).
    pub fn store(
        &self,
        request: &TransferRequest,
        table: &TransferFunctions,
    ) -> Result<(), std::io::Error> {
        let Some(key) = SiteKey::of(request) else {
            return Ok(());
        };
        if !table.info.warnings.is_empty() {
            return Ok(());
        }
        std::fs::create_dir_all(&self.dir)?;
        let bytes = encode(&key, table, self.keep_soil_impedance);
        crate::files::write_atomic(&self.entry_path(&key, table.ky_step_rad_m), |out| {
            out.write_all(&bytes)
        })
    }
}

/// The start of the file names of every entry of the site `key`.
fn entry_prefix(key: &SiteKey) -> String {
    format!("site-{:016x}-", key.hash())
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
    fn complexes<'a>(&mut self, n: usize, v: impl Iterator<Item = &'a Complex64>) {
        self.u64(2 * n as u64);
        for c in v {
            self.0.extend_from_slice(&c.re.to_le_bytes());
            self.0.extend_from_slice(&c.im.to_le_bytes());
        }
    }
}

fn encode(key: &SiteKey, tf: &TransferFunctions, keep_soil_impedance: bool) -> Vec<u8> {
    let mut w = Writer(FORMAT.to_vec());
    w.u64(key.as_bytes().len() as u64);
    w.0.extend_from_slice(key.as_bytes());
    w.f64s([tf.ky_step_rad_m, tf.info.dx_m].into_iter());
    w.f64s(tf.n_ky.iter().map(|&n| n as f64));
    w.f64s(tf.offsets.iter().map(|&n| n as f64));
    w.complexes(3 * tf.values.len(), tf.values.iter().flatten());
    let kk_s: &[[Complex64; 2]] = if keep_soil_impedance {
        &tf.soil_impedance
    } else {
        &[] // not stored (module doc)
    };
    w.complexes(2 * kk_s.len(), kk_s.iter().flatten());
    w.f64s(tf.info.ky_max_rad_m.iter().copied());
    w.f64s(tf.info.n_fft.iter().map(|&n| n as f64));
    let kk = &tf.info.kk_s_at_ky0;
    w.complexes(4 * kk.len(), kk.iter().flat_map(|m| m.iter()));
    let sum = checksum(&w.0);
    w.u64(sum);
    w.0
}

/// [`checksum`] of bytes given in pieces of any length: the same value as over their
/// concatenation (the test checks it against a byte-wise rendering of the definition).
#[derive(Debug, Clone)]
struct StreamingChecksum {
    h: u64,
    pending: [u8; 8],
    n_pending: usize,
}

impl StreamingChecksum {
    const PRIME: u64 = 0x0100_0000_01b3;

    fn new() -> Self {
        Self {
            h: 0xcbf2_9ce4_8422_2325,
            pending: [0; 8],
            n_pending: 0,
        }
    }

    fn update(&mut self, mut bytes: &[u8]) {
        if self.n_pending > 0 {
            let n = (8 - self.n_pending).min(bytes.len());
            self.pending[self.n_pending..self.n_pending + n].copy_from_slice(&bytes[..n]);
            self.n_pending += n;
            bytes = &bytes[n..];
            if self.n_pending < 8 {
                return;
            }
            self.h = (self.h ^ u64::from_le_bytes(self.pending)).wrapping_mul(Self::PRIME);
            self.n_pending = 0;
        }
        let mut words = bytes.chunks_exact(8);
        self.h = words.by_ref().fold(self.h, |h, w| {
            let word = u64::from_le_bytes([w[0], w[1], w[2], w[3], w[4], w[5], w[6], w[7]]);
            (h ^ word).wrapping_mul(Self::PRIME)
        });
        let rest = words.remainder();
        self.pending[..rest.len()].copy_from_slice(rest);
        self.n_pending = rest.len();
    }

    fn finish(&self) -> u64 {
        self.pending[..self.n_pending]
            .iter()
            .fold(self.h, |h, b| (h ^ u64::from(*b)).wrapping_mul(Self::PRIME))
    }
}

/// An entry read in order, each array straight into its final vector (a map's table is
/// ≈ 300 MB: no copy of the file in memory), every byte but the last 8 summed on the way.
struct Reader {
    file: std::io::BufReader<std::fs::File>,
    /// Bytes of the body (the file without its checksum) not yet read.
    left: u64,
    sum: StreamingChecksum,
}

impl Reader {
    fn open(path: &Path) -> Option<Self> {
        let file = std::fs::File::open(path).ok()?;
        let len = file.metadata().ok()?.len();
        Some(Self {
            file: std::io::BufReader::with_capacity(1 << 16, file),
            left: len.checked_sub(8)?,
            sum: StreamingChecksum::new(),
        })
    }

    fn fill(&mut self, buf: &mut [u8]) -> Option<()> {
        use std::io::Read;
        self.left = self.left.checked_sub(buf.len() as u64)?;
        self.file.read_exact(buf).ok()?;
        self.sum.update(buf);
        Some(())
    }

    fn take(&mut self, n: usize) -> Option<Vec<u8>> {
        if n as u64 > self.left {
            return None;
        }
        let mut v = vec![0; n];
        self.fill(&mut v)?;
        Some(v)
    }

    fn u64(&mut self) -> Option<u64> {
        let mut b = [0; 8];
        self.fill(&mut b)?;
        Some(u64::from_le_bytes(b))
    }

    /// The trailing checksum (not itself summed); nothing may follow it.
    fn u64_checksum(&mut self) -> Option<u64> {
        use std::io::Read;
        let mut b = [0; 8];
        self.file.read_exact(&mut b).ok()?;
        let mut rest = [0; 1];
        if self.file.read(&mut rest).ok()? != 0 {
            return None;
        }
        Some(u64::from_le_bytes(b))
    }

    /// The length prefix of an array of `f64`, as a count of `group`s, checked against what
    /// is left of the file before anything is allocated.
    fn length(&mut self, group: usize) -> Option<usize> {
        let n = usize::try_from(self.u64()?).ok()?;
        if n % group != 0 || (n as u64).checked_mul(8)? > self.left {
            return None;
        }
        Some(n / group)
    }

    fn f64s(&mut self) -> Option<Vec<f64>> {
        let n = self.length(1)?;
        let mut v = vec![0.0_f64; n];
        self.values_into(&mut v)?;
        Some(v)
    }

    /// Counts stored as `f64` (exact below 2⁵³).
    fn counts(&mut self) -> Option<Vec<usize>> {
        self.f64s()?
            .into_iter()
            .map(|v| (v >= 0.0 && v.fract() == 0.0 && v < 9.0e15).then_some(v as usize))
            .collect()
    }

    /// Complex values in groups of `N`, read into the vector's own memory.
    fn complex_arrays<const N: usize>(&mut self) -> Option<Vec<[Complex64; N]>> {
        let n = self.length(2 * N)?;
        let mut v = vec![[Complex64::new(0.0, 0.0); N]; n];
        self.values_into(&mut v)?;
        Some(v)
    }

    /// Little-endian `f64` values into `values` (plain `f64`s underneath: `[Complex64; N]` is
    /// `2N` of them).
    fn values_into<T: bytemuck::Pod>(&mut self, values: &mut [T]) -> Option<()> {
        let bytes: &mut [u8] = bytemuck::cast_slice_mut(values);
        self.fill(bytes)?;
        if cfg!(target_endian = "big") {
            for w in bytes.chunks_exact_mut(8) {
                w.reverse();
            }
        }
        Some(())
    }
}

/// The entry at `path` if it is intact and for `key`, with the request's receivers,
/// frequencies, `x_S` and grid parameters but its own `k_y` step.
/// `keep_soil_impedance`: an entry without `K̃_s` per `(ω, k_y)` is a miss; without it, an
/// entry's `K̃_s` is dropped.
fn read_entry(
    path: &Path,
    key: &SiteKey,
    request: &TransferRequest,
    keep_soil_impedance: bool,
) -> Option<TransferFunctions> {
    let mut r = Reader::open(path)?;
    if r.take(8)? != FORMAT {
        return None;
    }
    let n = usize::try_from(r.u64()?).ok()?;
    if r.take(n)? != key.as_bytes() {
        return None;
    }
    let scalars = r.f64s()?;
    let [ky_step_rad_m, dx_m] = scalars.as_slice() else {
        return None;
    };
    let n_ky = r.counts()?;
    let offsets = r.counts()?;
    let values: Vec<[Complex64; 3]> = r.complex_arrays()?;
    let mut soil_impedance: Vec<[Complex64; 2]> = r.complex_arrays()?;
    let ky_max_rad_m = r.f64s()?;
    let n_fft = r.counts()?;
    let kk_s_at_ky0 = r
        .complex_arrays::<4>()?
        .iter()
        .map(|m| nalgebra::Matrix2::from_column_slice(m))
        .collect();
    if r.left != 0 || r.sum.finish() != r.u64_checksum()? {
        return None;
    }
    let held = !soil_impedance.is_empty();
    if held && soil_impedance.len() != n_ky.iter().sum::<usize>() {
        return None;
    }
    match (keep_soil_impedance, held) {
        (true, false) => return None, // asked for, not in the entry
        (false, true) => soil_impedance = Vec::new(), // in the entry, not asked for
        _ => {}
    }
    let tf = TransferFunctions {
        receivers: request.receivers.to_vec(),
        omega: request.omegas.to_vec(),
        x_source_m: request.x_source_m,
        ky_step_rad_m: *ky_step_rad_m,
        n_ky,
        offsets,
        values,
        soil_impedance,
        info: TransferInfo {
            params: super::TransferGridParams {
                ky_step_rad_m: *ky_step_rad_m,
                ..request.grid
            },
            ky_max_rad_m,
            n_fft,
            dx_m: *dx_m,
            kk_s_at_ky0,
            warnings: Vec::new(),
        },
    };
    tf.validate().ok()?;
    Some(tf)
}

#[cfg(test)]
mod tests;
