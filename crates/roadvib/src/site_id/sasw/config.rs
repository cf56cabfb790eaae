//! The configuration of `roadvib soil sasw`: the processing parameters and, per receiver pair,
//! its spacing and one record file per impact.
//!
//! ```toml
//! near_channel = "near"       # channel names in the record files
//! far_channel = "far"
//! sample_rate_hz = 1000       # only for CSV files without a t_s column
//! min_coherence = 0.9         # the defaults of SaswParams
//! min_relative_power = 1e-6
//! max_spacing_per_wavelength = 2.0   # d < 2 λ
//! min_spacing_per_wavelength = 0.333 # d > λ/3
//! f_min_hz = 1.0
//! f_max_hz = 200.0
//! bins_per_octave = 12
//!
//! [[setups]]
//! spacing_m = 2.0             # d, the far receiver's distance minus the near one's
//! files = ["d2_hit1.csv", "d2_hit2.csv"]   # CSV, MiniSEED or SAC, relative to this file
//! ```
//!
//! CSV channels without a unit are read as velocities; the unit does not enter the phase.

use super::{SaswParams, Setup};
use crate::measure::csv::CsvOptions;
use crate::measure::{config::read_records, Quantity};
use crate::site_id::config_files::{find_channel, read_toml, scaled_samples};
use crate::site_id::error::{check, in_file, SiteIdError};
use serde::Deserialize;
use std::path::{Path, PathBuf};

/// One receiver pair as written.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawSetup {
    /// Receiver spacing `d` \[m\].
    pub spacing_m: f64,
    /// One file per impact.
    pub files: Vec<PathBuf>,
}

/// The configuration as written (module doc).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawSaswConfig {
    /// Channel of the near receiver.
    pub near_channel: Option<String>,
    /// Channel of the far receiver.
    pub far_channel: Option<String>,
    /// Sample rate of CSV files without a time column \[Hz\].
    pub sample_rate_hz: Option<f64>,
    /// [`SaswParams::min_coherence`].
    pub min_coherence: Option<f64>,
    /// [`SaswParams::min_relative_power`].
    pub min_relative_power: Option<f64>,
    /// [`SaswParams::max_spacing_per_wavelength`].
    pub max_spacing_per_wavelength: Option<f64>,
    /// [`SaswParams::min_spacing_per_wavelength`].
    pub min_spacing_per_wavelength: Option<f64>,
    /// [`SaswParams::f_min_hz`].
    pub f_min_hz: Option<f64>,
    /// [`SaswParams::f_max_hz`].
    pub f_max_hz: Option<f64>,
    /// [`SaswParams::bins_per_octave`].
    pub bins_per_octave: Option<f64>,
    /// The receiver pairs.
    pub setups: Vec<RawSetup>,
}

/// The validated configuration, its records read.
#[derive(Debug, Clone, PartialEq)]
pub struct SaswConfig {
    /// The processing parameters.
    pub params: SaswParams,
    /// The set-ups with their impacts.
    pub setups: Vec<Setup>,
}

impl SaswConfig {
    /// Reads the configuration at `path` and its record files.
    pub fn from_path(path: &Path) -> Result<Self, SiteIdError> {
        let (raw, file): (RawSaswConfig, _) = read_toml(path)?;
        let d = SaswParams::default();
        let params = SaswParams {
            min_coherence: raw.min_coherence.unwrap_or(d.min_coherence),
            min_relative_power: raw.min_relative_power.unwrap_or(d.min_relative_power),
            max_spacing_per_wavelength: raw
                .max_spacing_per_wavelength
                .unwrap_or(d.max_spacing_per_wavelength),
            min_spacing_per_wavelength: raw
                .min_spacing_per_wavelength
                .unwrap_or(d.min_spacing_per_wavelength),
            f_min_hz: raw.f_min_hz.unwrap_or(d.f_min_hz),
            f_max_hz: raw.f_max_hz.unwrap_or(d.f_max_hz),
            bins_per_octave: raw.bins_per_octave.unwrap_or(d.bins_per_octave),
        };
        params.validate().map_err(|e| in_file(&file, e))?;
        if raw.setups.is_empty() {
            return Err(SiteIdError::TooFew {
                what: format!("{file}: [[setups]]"),
                count: 0,
                min: 1,
            });
        }
        let base = path.parent().unwrap_or(Path::new("."));
        let near = raw.near_channel.as_deref().unwrap_or("near");
        let far = raw.far_channel.as_deref().unwrap_or("far");
        let csv = CsvOptions {
            sample_rate_hz: raw.sample_rate_hz,
            quantity: Some(Quantity::Velocity),
        };
        let mut setups = Vec::with_capacity(raw.setups.len());
        for (i, s) in raw.setups.iter().enumerate() {
            let at = format!("{file}: setups[{i}]");
            check(
                &format!("{at}.spacing_m"),
                s.spacing_m,
                s.spacing_m > 0.0,
                "> 0",
            )?;
            if s.files.is_empty() {
                return Err(SiteIdError::TooFew {
                    what: format!("{at}.files"),
                    count: 0,
                    min: 1,
                });
            }
            let mut impacts = Vec::with_capacity(s.files.len());
            let mut sample_rate_hz = f64::NAN;
            for (j, f) in s.files.iter().enumerate() {
                let records = read_records(&base.join(f), &csv)?;
                let context = format!("{at} ({})", f.display());
                let near = find_channel(&records, near, &context)?;
                let far = find_channel(&records, far, &context)?;
                let rate = near.channel.sample_rate_hz;
                if j == 0 {
                    sample_rate_hz = rate;
                }
                if far.channel.sample_rate_hz != rate || rate != sample_rate_hz {
                    return Err(SiteIdError::Records {
                        context,
                        message: "the records of a set-up must share one sample rate".into(),
                    });
                }
                impacts.push((scaled_samples(near), scaled_samples(far)));
            }
            setups.push(Setup {
                spacing_m: s.spacing_m,
                impacts,
                sample_rate_hz,
            });
        }
        Ok(Self { params, setups })
    }
}
