use super::*;
use crate::geometry::Receiver;
use crate::road::RoadSection;
use crate::soil::SoilProfile;
use crate::transfer::{SiteSoil, TransferGridParams};

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("roadvib-store-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

fn road() -> RoadSection {
    RoadSection::new(3.0, 1.611e8, 3.282e3, 2.032e8, 2.605e3).unwrap() // table 3.1
}

const RECEIVERS: [Receiver; 2] = [Receiver::new(8.0, 0.0, 0.0), Receiver::new(24.0, 5.0, 1.5)];
const OMEGAS: [f64; 2] = [0.3, 0.6];

fn request<'a>(soil: &'a SoilProfile, road: &'a RoadSection, step: f64) -> TransferRequest<'a> {
    TransferRequest {
        soil: SiteSoil::Profile(soil),
        road,
        x_source_m: 0.75,
        receivers: &RECEIVERS,
        omegas: &OMEGAS,
        grid: TransferGridParams {
            ky_step_rad_m: step,
            ..TransferGridParams::default()
        },
    }
}

/// A table of the layout of [`TransferFunctions`] for `request`, `n_ky` nodes per frequency,
/// with distinct values.
fn table(request: &TransferRequest, n_ky: &[usize]) -> TransferFunctions {
    let c = |a: f64, b: f64| Complex64::new(a, b);
    let n_r = request.receivers.len();
    let mut offsets = vec![0];
    for n in n_ky {
        offsets.push(offsets.last().unwrap() + n * n_r);
    }
    let n_values = *offsets.last().unwrap();
    TransferFunctions {
        receivers: request.receivers.to_vec(),
        omega: request.omegas.to_vec(),
        x_source_m: request.x_source_m,
        ky_step_rad_m: request.grid.ky_step_rad_m,
        n_ky: n_ky.to_vec(),
        offsets,
        values: (0..n_values)
            .map(|i| {
                [
                    c(i as f64, -0.1),
                    c(0.0, 1e-9),
                    c(-3.5e-10, i as f64 * 1e-11),
                ]
            })
            .collect(),
        soil_impedance: (0..n_ky.iter().sum::<usize>())
            .map(|i| [c(1e8 + i as f64, 2e7), c(3e7, 4e6)])
            .collect(),
        info: TransferInfo {
            params: request.grid,
            ky_max_rad_m: n_ky
                .iter()
                .map(|&n| (n - 3) as f64 * request.grid.ky_step_rad_m)
                .collect(),
            n_fft: vec![800; n_ky.len()],
            dx_m: 0.0625,
            kk_s_at_ky0: vec![
                nalgebra::Matrix2::new(
                    c(1.0, 2.0),
                    c(0.0, 0.0),
                    c(0.0, 0.0),
                    c(3.0, 4.0)
                );
                n_ky.len()
            ],
            warnings: vec![],
        },
    }
}

/// `table` as the store gives it back: without the soil impedance per `(ω, k_y)`.
fn as_stored(table: &TransferFunctions) -> TransferFunctions {
    TransferFunctions {
        soil_impedance: Vec::new(),
        ..table.clone()
    }
}

/// A stored entry comes back bit for bit (but for `K̃_s` per `(ω, k_y)`, not stored); a flipped byte, a truncated file and a changed
/// input are each a miss, never a wrong result.
#[test]
fn round_trip_and_corruption_are_detected() {
    let store = SiteStore::new(scratch("round-trip"));
    let (soil, road) = (SoilProfile::report_homogeneous(), road());
    let req = request(&soil, &road, 0.0219);
    let t = table(&req, &[5, 4]);
    t.validate().unwrap();
    store.store(&req, &t).unwrap();
    assert_eq!(store.load(&req), Some(as_stored(&t)));
    // Another input: a receiver's distance, the load's position, a layer's damping, a grid
    // parameter, a frequency.
    let moved = [Receiver::new(8.0, 0.0, 0.0), Receiver::new(24.5, 5.0, 1.5)];
    let mut other = req;
    other.receivers = &moved;
    assert_eq!(store.load(&other), None, "receiver");
    let mut other = req;
    other.x_source_m = 0.0;
    assert_eq!(store.load(&other), None, "x_S");
    let mut other = req;
    other.grid.evanescent_nepers = 15.0;
    assert_eq!(store.load(&other), None, "grid");
    let omegas = [0.3, 0.600_000_000_000_000_1];
    let mut other = req;
    other.omegas = &omegas;
    assert_eq!(store.load(&other), None, "frequency");
    let damped = SoilProfile::new(soil.layers().to_vec(), {
        let mut base = *soil.base();
        if let crate::soil::Base::Halfspace(h) = &mut base {
            h.beta_s *= 1.5;
        }
        base
    })
    .unwrap();
    assert_eq!(store.load(&request(&damped, &road, 0.0219)), None, "soil");
    // The position along the road does not enter the transfer functions: the entry serves
    // receivers that differ only in y, with their own y.
    let along = [Receiver::new(8.0, -3.0, 0.0), Receiver::new(24.0, 0.0, 1.5)];
    let mut other = req;
    other.receivers = &along;
    assert_eq!(store.load(&other).unwrap().receivers, along);

    let key = SiteKey::of(&req).unwrap();
    let path = store.entry_path(&key, t.ky_step_rad_m);
    let mut bytes = std::fs::read(&path).unwrap();
    bytes[100] ^= 0x01;
    std::fs::write(&path, &bytes).unwrap();
    assert_eq!(store.load(&req), None, "flipped byte");
    store.store(&req, &t).unwrap();
    let bytes = std::fs::read(&path).unwrap();
    std::fs::write(&path, &bytes[..bytes.len() - 20]).unwrap();
    assert_eq!(store.load(&req), None, "truncated");
    // A flipped bit among the values (caught by the checksum alone), a byte appended, and a
    // length prefix claiming more than the file holds (refused before allocating).
    let mut flipped = bytes.clone();
    let at = bytes.len() - 204; // in the last h̃ value (the arrays after it take 200 bytes)
    flipped[at] ^= 0x10;
    std::fs::write(&path, &flipped).unwrap();
    assert_eq!(store.load(&req), None, "flipped value");
    let mut longer = bytes.clone();
    longer.push(0);
    std::fs::write(&path, &longer).unwrap();
    assert_eq!(store.load(&req), None, "appended byte");
    let mut huge = bytes.clone();
    let prefix = 8 + 8 + key.as_bytes().len();
    huge[prefix..prefix + 8].copy_from_slice(&(1_u64 << 60).to_le_bytes());
    std::fs::write(&path, &huge).unwrap();
    assert_eq!(store.load(&req), None, "length prefix beyond the file");
    std::fs::write(&path, &bytes).unwrap();
    assert_eq!(store.load(&req), Some(as_stored(&t)), "intact again");
    std::fs::remove_dir_all(store.dir()).unwrap();
}

/// FNV-1a over 8-byte little-endian words, then the remaining bytes: the definition of the
/// entries' checksum, written out independently of [`StreamingChecksum`].
fn checksum_by_definition(bytes: &[u8]) -> u64 {
    const PRIME: u64 = 0x0100_0000_01b3;
    let mut words = bytes.chunks_exact(8);
    let h = words.by_ref().fold(0xcbf2_9ce4_8422_2325_u64, |h, w| {
        (h ^ u64::from_le_bytes(w.try_into().unwrap())).wrapping_mul(PRIME)
    });
    words
        .remainder()
        .iter()
        .fold(h, |h, b| (h ^ u64::from(*b)).wrapping_mul(PRIME))
}

/// The checksum, of the whole or of bytes read in pieces of any length, is its definition.
#[test]
fn the_streaming_checksum_equals_the_whole_one() {
    let bytes: Vec<u8> = (0..1000_u32)
        .map(|i| (i.wrapping_mul(2_654_435_761) >> 13) as u8)
        .collect();
    for pieces in [&[1000][..], &[0, 3, 5, 8, 13, 971], &[7; 142], &[9, 1, 990]] {
        let mut sum = StreamingChecksum::new();
        let mut at = 0;
        for &n in pieces {
            let n = n.min(bytes.len() - at);
            sum.update(&bytes[at..at + n]);
            at += n;
        }
        sum.update(&bytes[at..]);
        assert_eq!(
            sum.finish(),
            checksum_by_definition(&bytes),
            "pieces {pieces:?}"
        );
    }
    for n in [0, 1, 7, 8, 9, 999] {
        assert_eq!(
            checksum(&bytes[..n]),
            checksum_by_definition(&bytes[..n]),
            "{n} bytes"
        );
    }
    assert_ne!(checksum(&bytes[..999]), checksum(&bytes));
}

/// `entry` (of two frequencies) as it was written before the soil impedance per `(ω, k_y)`
/// was left out: `kk_s` in its array, the checksum recomputed.
fn with_soil_impedance_array(entry: &[u8], kk_s: &[[Complex64; 2]]) -> Vec<u8> {
    // After the K̃_s array: k_y,max and n_fft (8 + 2 × 8 bytes each), K̃_s(k_y = 0) (8 + 2 × 64)
    // and the checksum (8).
    let tail = 24 + 24 + 136 + 8;
    let at = entry.len() - tail - 8;
    assert_eq!(entry[at..at + 8], [0; 8], "an empty K̃_s array");
    let mut bytes = entry[..at].to_vec();
    bytes.extend_from_slice(&(4 * kk_s.len() as u64).to_le_bytes());
    for c in kk_s.iter().flatten() {
        bytes.extend_from_slice(&c.re.to_le_bytes());
        bytes.extend_from_slice(&c.im.to_le_bytes());
    }
    bytes.extend_from_slice(&entry[at + 8..entry.len() - 8]);
    let sum = checksum(&bytes);
    bytes.extend_from_slice(&sum.to_le_bytes());
    bytes
}

/// The store keeps no `K̃_s` per `(ω, k_y)` unless asked (an empty array, 13 % of a
/// five-receiver entry saved); an entry written with it, in the same format before, is still
/// served (without it), and one whose `K̃_s` array has neither none nor one value per
/// `(ω, k_y)` is a miss.
#[test]
fn entries_with_and_without_the_soil_impedance_are_read() {
    let store = SiteStore::new(scratch("soil-impedance"));
    let (soil, road) = (SoilProfile::report_homogeneous(), road());
    let req = request(&soil, &road, 0.0219);
    let t = table(&req, &[5, 4]);
    store.store(&req, &t).unwrap();
    let key = SiteKey::of(&req).unwrap();
    let path = store.entry_path(&key, t.ky_step_rad_m);
    let new = std::fs::read(&path).unwrap();
    let old = with_soil_impedance_array(&new, &t.soil_impedance);
    assert_eq!(
        old.len(),
        new.len() + 9 * 32,
        "9 (ω, k_y) of 2 complex values"
    );
    std::fs::write(&path, &old).unwrap();
    assert_eq!(store.load(&req), Some(as_stored(&t)), "written with K̃_s");
    // A store that keeps K̃_s reads it back, misses an entry without it and then writes one
    // with it, which the other kind of store serves as well.
    let keeping = store.clone().keeping_soil_impedance();
    assert_eq!(keeping.load(&req), Some(t.clone()), "kept");
    std::fs::write(&path, &new).unwrap();
    assert_eq!(keeping.load(&req), None, "asked for, not stored");
    keeping.store(&req, &t).unwrap();
    assert_eq!(std::fs::read(&path).unwrap(), old, "the layout of before");
    assert_eq!(keeping.load(&req), Some(t.clone()));
    assert_eq!(store.load(&req), Some(as_stored(&t)));
    let short = with_soil_impedance_array(&new, &t.soil_impedance[1..]);
    std::fs::write(&path, &short).unwrap();
    assert_eq!(store.load(&req), None, "one K̃_s short");
    assert_eq!(keeping.load(&req), None, "one K̃_s short, kept");
    std::fs::remove_dir_all(store.dir()).unwrap();
}

/// An entry of another format at the entry's own path (the previous format's magic, or a
/// checksum that is right for bytes of another layout) is ignored, not misread; so is an
/// entry whose key was written by another model revision.
#[test]
fn entries_of_other_formats_and_revisions_are_ignored() {
    let store = SiteStore::new(scratch("formats"));
    let (soil, road) = (SoilProfile::report_homogeneous(), road());
    let req = request(&soil, &road, 0.0219);
    let t = table(&req, &[5, 4]);
    store.store(&req, &t).unwrap();
    let key = SiteKey::of(&req).unwrap();
    let path = store.entry_path(&key, t.ky_step_rad_m);
    let good = std::fs::read(&path).unwrap();
    // The same bytes under the previous magic, with a valid checksum.
    let mut old = good[..good.len() - 8].to_vec();
    old[..8].copy_from_slice(b"RVSITE03");
    let sum = checksum(&old);
    old.extend_from_slice(&sum.to_le_bytes());
    std::fs::write(&path, &old).unwrap();
    assert_eq!(store.load(&req), None, "old format");
    // Another revision: the stored key's revision field differs, checksum valid.
    let mut other = good[..good.len() - 8].to_vec();
    let at = 8 + 8 + 1 + "model_revision".len();
    other[at] ^= 0x7f;
    let sum = checksum(&other);
    other.extend_from_slice(&sum.to_le_bytes());
    std::fs::write(&path, &other).unwrap();
    assert_eq!(store.load(&req), None, "other revision");
    // A layout that fails validation (offsets shifted), checksum valid.
    let mut broken = t.clone();
    broken.offsets[1] += 1;
    let bytes = encode(&key, &broken, false);
    std::fs::write(&path, &bytes).unwrap();
    assert_eq!(store.load(&req), None, "inconsistent layout");
    std::fs::remove_dir_all(store.dir()).unwrap();
}

/// An entry serves a request whose step is a whole multiple of its own, with every M-th
/// node, and no other step; the entry with the request's own step is preferred.
#[test]
fn an_entry_serves_whole_multiples_of_its_step() {
    let store = SiteStore::new(scratch("multiples"));
    let (soil, road) = (SoilProfile::report_homogeneous(), road());
    let one = [Receiver::surface(8.0)];
    let fine = TransferRequest {
        receivers: &one,
        ..request(&soil, &road, 0.01)
    };
    // Step 0.01 rad/m, k_y,max 0.05 and 0.03 rad/m: 8 and 6 nodes (2 guard nodes).
    let mut t = table(&fine, &[8, 6]);
    t.info.ky_max_rad_m = vec![0.05, 0.03];
    store.store(&fine, &t).unwrap();
    let at = |step: f64| TransferRequest {
        grid: TransferGridParams {
            ky_step_rad_m: step,
            ..fine.grid
        },
        ..fine
    };
    let coarse = store.load(&at(0.02)).expect("a multiple is served");
    assert_eq!(coarse.ky_step_rad_m, 0.02);
    assert_eq!(coarse.info.params.ky_step_rad_m, 0.02);
    // Nodes 0, 2, 4, 6 (k_y ≤ 0.06 ≥ 0.05) and 0, 2, 4 (≤ 0.04 ≥ 0.03), of the 8 and 6.
    assert_eq!(coarse.n_ky, vec![4, 3]);
    let re: Vec<f64> = coarse.values.iter().map(|h| h[0].re).collect();
    assert_eq!(re, vec![0.0, 2.0, 4.0, 6.0, 8.0, 10.0, 12.0]);
    assert_eq!(coarse.soil_impedance(1, 2), None, "not stored");
    let in_memory = t.with_ky_step(0.02).expect("a multiple");
    assert_eq!(in_memory.soil_impedance(1, 2).unwrap()[0].re, 1e8 + 12.0);
    assert!(store.load(&at(0.015)).is_none(), "not a multiple");
    assert!(store.load(&at(0.005)).is_none(), "finer");
    // A run at the coarse step stores its own entry, preferred from then on.
    let mut own = coarse.clone();
    own.values[1][0] = Complex64::new(-1.0, 1.0);
    store.store(&at(0.02), &own).unwrap();
    assert_eq!(store.load(&at(0.02)), Some(own));
    assert_eq!(store.load(&fine), Some(as_stored(&t)));
    std::fs::remove_dir_all(store.dir()).unwrap();
}

/// The key is a pure function of the typed inputs: equal inputs give equal bytes (and so the
/// same file on every platform), a kernel-given soil has none, and the receivers' y is not
/// part of it.
#[test]
fn the_key_is_canonical() {
    let (soil, road) = (SoilProfile::report_homogeneous(), road());
    let a = SiteKey::of(&request(&soil, &road, 0.02)).unwrap();
    let b = SiteKey::of(&request(&soil.clone(), &road, 0.05)).unwrap();
    assert_eq!(a, b, "the k_y step is not in the key");
    assert_eq!(a.hash(), b.hash());
    let kernel =
        crate::soil::HomogeneousHalfspace::new(1800.0, 200.0, 400.0, 0.025, 0.025).unwrap();
    let by_kernel = TransferRequest {
        soil: SiteSoil::Kernels {
            surface: &kernel,
            buried: &[],
        },
        ..request(&soil, &road, 0.02)
    };
    assert!(SiteKey::of(&by_kernel).is_none());
    // Field names and values both count: the key starts with the revision.
    assert!(a.as_bytes().starts_with(b"\x0emodel_revision"));
}
