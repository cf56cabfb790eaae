//! Writing result files so that nothing is ever half-written: each file is written to a
//! temporary name in the same folder and renamed into place when complete.

use anyhow::{Context, Result};
use rayon::prelude::*;
use std::io::Write;
use std::path::{Path, PathBuf};

/// Writes `path` atomically ([`roadvib::files::write_atomic`]): nothing is left half-written,
/// and a failed write leaves neither the file nor its `.NAME.partial`.
pub fn write_atomic(path: &Path, write: impl FnOnce(&mut dyn Write) -> Result<()>) -> Result<()> {
    roadvib::files::write_atomic::<anyhow::Error>(path, write)
        .with_context(|| format!("cannot write {}", path.display()))
}

/// The temporary name used while `path` is being written: `.NAME.partial` beside it.
pub fn temporary_name(path: &Path) -> PathBuf {
    roadvib::files::partial_name(path)
}

/// A JSON document of the output `kind`: `body` (an object) with `kind`, `schema_version` and
/// the `units` of its quantity keys added ([`roadvib::outputs`]).
pub fn json_document(
    kind: &roadvib::outputs::OutputKind,
    body: serde_json::Value,
) -> serde_json::Value {
    let mut doc = match body {
        serde_json::Value::Object(map) => map,
        other => {
            let mut map = serde_json::Map::new();
            map.insert("value".into(), other);
            map
        }
    };
    doc.insert("kind".into(), kind.name.into());
    doc.insert("schema_version".into(), kind.schema_version.into());
    let units: serde_json::Map<String, serde_json::Value> = kind
        .units
        .iter()
        .map(|(k, u)| (k.to_string(), serde_json::Value::from(*u)))
        .collect();
    doc.insert("units".into(), units.into());
    serde_json::Value::Object(doc)
}

/// Writes the JSON document `doc` to `path` atomically, pretty-printed.
pub fn write_json(path: &Path, doc: &serde_json::Value) -> Result<()> {
    write_atomic(path, |out| {
        writeln!(out, "{}", serde_json::to_string_pretty(doc)?)?;
        Ok(())
    })
}

/// A CSV file with `#`-prefixed comment lines (what the file holds, units, conventions), one
/// header line and rows of numbers, written atomically.
pub fn write_csv(
    path: &Path,
    comments: &[String],
    header: &[&str],
    rows: impl Iterator<Item = Vec<f64>>,
) -> Result<()> {
    write_csv_with_integers(path, comments, header, &[], rows)
}

/// Rows of a CSV table formatted together (in parallel) before they are written.
const CSV_ROWS_PER_CHUNK: usize = 256;

/// [`write_csv`] with the columns named in `integer_columns` written as integers (`-1`, not
/// `-1.000000000e0`); their values must be whole numbers.
pub fn write_csv_with_integers(
    path: &Path,
    comments: &[String],
    header: &[&str],
    integer_columns: &[&str],
    rows: impl Iterator<Item = Vec<f64>>,
) -> Result<()> {
    let integer: Vec<bool> = header.iter().map(|h| integer_columns.contains(h)).collect();
    let format_rows = |rows: &[Vec<f64>]| -> Vec<u8> {
        use std::io::Write as _;
        let mut text = Vec::with_capacity(rows.iter().map(|r| r.len() * 17).sum());
        for row in rows {
            for (i, &v) in row.iter().enumerate() {
                if i > 0 {
                    text.push(b',');
                }
                if integer.get(i).copied().unwrap_or(false) && v.fract() == 0.0 {
                    write!(text, "{v:.0}").expect("writing into a Vec cannot fail");
                } else {
                    roadvib::files::scientific::push_sci9(&mut text, v);
                }
            }
            text.push(b'\n');
        }
        text
    };
    write_atomic(path, |out| {
        for line in comments {
            writeln!(out, "# {line}")?;
        }
        writeln!(out, "{}", header.join(","))?;
        // Formatting the numbers is most of the time of a large table (a map's records are
        // 10⁸ bytes): rows are formatted in parallel, a chunk at a time, and written in order.
        let mut rows = rows;
        loop {
            let chunk: Vec<Vec<f64>> = rows.by_ref().take(CSV_ROWS_PER_CHUNK).collect();
            if chunk.is_empty() {
                break;
            }
            let pieces: Vec<Vec<u8>> = chunk
                .par_chunks(CSV_ROWS_PER_CHUNK.div_ceil(16))
                .map(format_rows)
                .collect();
            for piece in pieces {
                out.write_all(&piece)?;
            }
        }
        Ok(())
    })
    .with_context(|| format!("writing {}", path.display()))
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::fs;

    #[test]
    fn failed_write_leaves_no_file_and_no_partial() {
        let dir = std::env::temp_dir().join(format!("roadvib-output-test-{}", std::process::id()));
        fs::create_dir_all(&dir).unwrap();
        let path = dir.join("a.csv");
        let err = write_atomic(&path, |out| {
            writeln!(out, "half")?;
            anyhow::bail!("boom")
        });
        assert!(err.is_err());
        assert!(!path.exists());
        assert!(!temporary_name(&path).exists());
        write_csv(
            &path,
            &["c".into()],
            &["a", "b"],
            vec![vec![1.0, 2.0]].into_iter(),
        )
        .unwrap();
        let text = fs::read_to_string(&path).unwrap();
        assert_eq!(text.lines().count(), 3);
        assert!(text.starts_with("# c\na,b\n1.0"));
        fs::remove_dir_all(&dir).unwrap();
    }
}

/// Element types of the `.npy` arrays roadvib writes.
pub enum NpyData<'a> {
    /// float64, little-endian (`<f8`).
    F64(&'a [f64]),
    /// complex128, little-endian (`<c16`), real part first.
    C128(&'a [num_complex::Complex64]),
}

/// Writes a C-ordered array in NumPy's `.npy` format, version 1.0 (readable by `numpy.load`),
/// atomically. The magic string, version, little-endian header length and the header
/// dictionary padded with spaces to a multiple of 64 bytes follow the format's specification
/// (numpy.lib.format).
pub fn write_npy(path: &Path, shape: &[usize], data: NpyData) -> Result<()> {
    let (descr, len) = match &data {
        NpyData::F64(d) => ("<f8", d.len()),
        NpyData::C128(d) => ("<c16", d.len()),
    };
    let expected: usize = shape.iter().product();
    anyhow::ensure!(
        expected == len,
        "npy shape {shape:?} does not hold {len} values"
    );
    let dims: Vec<String> = shape.iter().map(|n| n.to_string()).collect();
    let shape_text = if dims.len() == 1 {
        format!("({},)", dims[0])
    } else {
        format!("({})", dims.join(", "))
    };
    let mut header =
        format!("{{'descr': '{descr}', 'fortran_order': False, 'shape': {shape_text}, }}");
    // magic (6) + version (2) + header length (2) + header + '\n', to a multiple of 64.
    while (10 + header.len() + 1) % 64 != 0 {
        header.push(' ');
    }
    header.push('\n');
    write_atomic(path, |out| {
        out.write_all(b"\x93NUMPY\x01\x00")?;
        out.write_all(&(header.len() as u16).to_le_bytes())?;
        out.write_all(header.as_bytes())?;
        match data {
            NpyData::F64(d) => {
                for v in d {
                    out.write_all(&v.to_le_bytes())?;
                }
            }
            NpyData::C128(d) => {
                for v in d {
                    out.write_all(&v.re.to_le_bytes())?;
                    out.write_all(&v.im.to_le_bytes())?;
                }
            }
        }
        Ok(())
    })
    .with_context(|| format!("writing {}", path.display()))
}

#[cfg(test)]
mod npy_tests {
    use super::*;
    use std::fs;

    /// The header is 64-byte aligned and ends with a newline; the data follow it (format spec).
    #[test]
    fn npy_layout() {
        let dir = std::env::temp_dir().join(format!("roadvib-npy-{}", std::process::id()));
        fs::create_dir_all(&dir).unwrap();
        let p = dir.join("a.npy");
        let data = [
            num_complex::Complex64::new(1.5, -2.0),
            num_complex::Complex64::new(0.25, 4.0),
        ];
        write_npy(&p, &[2, 1], NpyData::C128(&data)).unwrap();
        let bytes = fs::read(&p).unwrap();
        assert_eq!(&bytes[..8], b"\x93NUMPY\x01\x00");
        let hlen = u16::from_le_bytes([bytes[8], bytes[9]]) as usize;
        assert_eq!((10 + hlen) % 64, 0);
        let header = std::str::from_utf8(&bytes[10..10 + hlen]).unwrap();
        assert!(header.starts_with("{'descr': '<c16', 'fortran_order': False, 'shape': (2, 1), }"));
        assert!(header.ends_with('\n'));
        let body = &bytes[10 + hlen..];
        assert_eq!(body.len(), 32);
        assert_eq!(f64::from_le_bytes(body[16..24].try_into().unwrap()), 0.25);
        assert!(write_npy(&p, &[3], NpyData::F64(&[1.0])).is_err());
        fs::remove_dir_all(&dir).unwrap();
    }
}
