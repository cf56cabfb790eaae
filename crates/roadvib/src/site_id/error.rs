//! Errors of [`crate::site_id`]: each variant names the file, row, key or parameter at fault,
//! its value and what is allowed.

use crate::measure::MeasureError;
use crate::soil::{GreenError, SoilError};

/// Errors of soil identification.
#[derive(Debug, thiserror::Error, PartialEq)]
#[non_exhaustive]
pub enum SiteIdError {
    /// A file could not be read or written.
    #[error("{file}: {message}")]
    Io {
        /// File name as given.
        file: String,
        /// What the system said.
        message: String,
    },
    /// A line of a text file cannot be read.
    #[error("{file}, line {line}: {message}")]
    Line {
        /// File name.
        file: String,
        /// Line number (from 1).
        line: usize,
        /// What is wrong.
        message: String,
    },
    /// A configuration file is not valid TOML or has an unknown or mistyped key.
    #[error("{file}: {message}")]
    Config {
        /// File name.
        file: String,
        /// The parser's message (with the key).
        message: String,
    },
    /// A value is out of its admissible range.
    #[error("{key} = {value}: must be {allowed}")]
    OutOfRange {
        /// The key or parameter (dotted, as in its file).
        key: String,
        /// The value at fault.
        value: f64,
        /// The admissible range.
        allowed: String,
    },
    /// Too few of something to go on.
    #[error("{what}: {count} given, at least {min} needed")]
    TooFew {
        /// What is counted.
        what: String,
        /// How many there are.
        count: usize,
        /// How many are needed.
        min: usize,
    },
    /// A channel named in a configuration is not in the records.
    #[error("{context}: no channel \"{channel}\" in the records (channels: {available})")]
    UnknownChannel {
        /// Where it was named.
        context: String,
        /// The channel name.
        channel: String,
        /// The channels read.
        available: String,
    },
    /// Records that must share a time axis do not.
    #[error("{context}: {message}")]
    Records {
        /// Which records.
        context: String,
        /// What differs.
        message: String,
    },
    /// Measurement records.
    #[error(transparent)]
    Measure(#[from] MeasureError),
    /// Soil profiles and dispersion.
    #[error(transparent)]
    Soil(#[from] SoilError),
    /// Green's functions of the soil.
    #[error(transparent)]
    Green(#[from] GreenError),
}

/// `Err(OutOfRange)` unless `ok`.
pub(crate) fn check(key: &str, value: f64, ok: bool, allowed: &str) -> Result<(), SiteIdError> {
    if ok && value.is_finite() {
        Ok(())
    } else {
        Err(SiteIdError::OutOfRange {
            key: key.to_string(),
            value,
            allowed: allowed.to_string(),
        })
    }
}

/// An I/O error of `file`.
/// Checks a frequency band `f_min_hz > 0`, `f_max_hz > f_min_hz`.
pub(crate) fn check_band(f_min_hz: f64, f_max_hz: f64) -> Result<(), SiteIdError> {
    check("f_min_hz", f_min_hz, f_min_hz > 0.0, "> 0")?;
    check("f_max_hz", f_max_hz, f_max_hz > f_min_hz, "> f_min_hz")
}

pub(crate) fn io(file: &std::path::Path, e: impl std::fmt::Display) -> SiteIdError {
    SiteIdError::Io {
        file: file.display().to_string(),
        message: e.to_string(),
    }
}

/// `e` with `file` in front of the key or count it names.
pub(crate) fn in_file(file: &str, e: SiteIdError) -> SiteIdError {
    match e {
        SiteIdError::OutOfRange {
            key,
            value,
            allowed,
        } => SiteIdError::OutOfRange {
            key: format!("{file}: {key}"),
            value,
            allowed,
        },
        SiteIdError::TooFew { what, count, min } => SiteIdError::TooFew {
            what: format!("{file}: {what}"),
            count,
            min,
        },
        other => other,
    }
}
