//! Writing files so that nothing is ever half-written: the bytes go to a temporary file beside
//! the target (`.NAME.partial`), which is synced and renamed into place only when complete, and
//! removed when writing fails. A rename within one folder is atomic on POSIX file systems, so
//! a reader sees the old file or the new one, never a part.

pub mod scientific;

use std::fs;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

/// The temporary name used while `path` is being written: `.NAME.partial` beside it.
pub fn partial_name(path: &Path) -> PathBuf {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    path.with_file_name(format!(".{name}.partial"))
}

/// Writes `path` atomically (module doc): `write` fills a buffered temporary file; on success
/// it is synced and renamed to `path`, on failure removed. The error of `write` is returned as
/// it is, so a caller can carry its own error type through `E: From<std::io::Error>`.
pub fn write_atomic<E: From<std::io::Error>>(
    path: &Path,
    write: impl FnOnce(&mut dyn Write) -> Result<(), E>,
) -> Result<(), E> {
    let tmp = partial_name(path);
    let result = (|| -> Result<(), E> {
        let file = fs::File::create(&tmp)?;
        let mut out = BufWriter::new(file);
        write(&mut out)?;
        let file = out.into_inner().map_err(|e| e.into_error())?;
        file.sync_all()?;
        Ok(())
    })();
    match result {
        Ok(()) => fs::rename(&tmp, path).map_err(|e| {
            let _ = fs::remove_file(&tmp);
            E::from(e)
        }),
        Err(e) => {
            let _ = fs::remove_file(&tmp);
            Err(e)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_failed_write_leaves_neither_file_nor_partial() {
        let dir = std::env::temp_dir().join(format!("roadvib-files-{}", std::process::id()));
        fs::create_dir_all(&dir).unwrap();
        let path = dir.join("a.bin");
        let err = write_atomic(&path, |out| {
            out.write_all(b"half")?;
            Err(std::io::Error::other("boom"))
        });
        assert!(err.is_err());
        assert!(!path.exists() && !partial_name(&path).exists());
        write_atomic::<std::io::Error>(&path, |out| out.write_all(b"whole")).unwrap();
        assert_eq!(fs::read(&path).unwrap(), b"whole");
        assert!(!partial_name(&path).exists());
        fs::remove_dir_all(&dir).unwrap();
    }
}
