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
//! polynomial_degree = 5       # optional: also the curve smoothed by this polynomial in ln f
//!
//! [[setups]]
//! spacing_m = 2.0             # d, the far receiver's distance minus the near one's
//! files = ["d2_hit1.csv", "d2_hit2.csv"]   # CSV, MiniSEED or SAC, relative to this file
//!
//! [[lines]]                   # and/or a line of receivers (§4.4.3), every impact at all
//! channels = ["r02", "r04", "r06"]
//! distances_m = [2.0, 4.0, 6.0]            # from the source, increasing
//! files = ["line_hit1.csv"]
//! pairs = "all"               # every pair (default) or "adjacent"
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

/// A line of receivers as written.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawLine {
    /// Channel names, nearest the source first.
    pub channels: Vec<String>,
    /// Their distances from the source \[m\].
    pub distances_m: Vec<f64>,
    /// One file per impact.
    pub files: Vec<PathBuf>,
    /// `"all"` (default) or `"adjacent"`.
    pub pairs: Option<RawPairs>,
}

/// `pairs` of a line.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum RawPairs {
    /// Every pair.
    All,
    /// Neighbours only.
    Adjacent,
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
    /// Degree of the smoothing polynomial, if one is wanted.
    pub polynomial_degree: Option<usize>,
    /// The receiver pairs.
    #[serde(default)]
    pub setups: Vec<RawSetup>,
    /// Lines of receivers.
    #[serde(default)]
    pub lines: Vec<RawLine>,
}

/// The validated configuration, its records read.
#[derive(Debug, Clone, PartialEq)]
pub struct SaswConfig {
    /// The processing parameters.
    pub params: SaswParams,
    /// The set-ups with their impacts (the pairs, then each line's pairs).
    pub setups: Vec<Setup>,
    /// Degree of the smoothing polynomial, if one is wanted.
    pub polynomial_degree: Option<usize>,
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
        if let Some(degree) = raw.polynomial_degree {
            check(
                &format!("{file}: polynomial_degree"),
                degree as f64,
                (1..=10).contains(&degree),
                "1 … 10",
            )?;
        }
        if raw.setups.is_empty() && raw.lines.is_empty() {
            return Err(SiteIdError::TooFew {
                what: format!("{file}: [[setups]] and [[lines]]"),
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
        for (i, line) in raw.lines.iter().enumerate() {
            let at = format!("{file}: lines[{i}]");
            if line.channels.len() != line.distances_m.len() {
                return Err(SiteIdError::Config {
                    file: file.clone(),
                    message: format!(
                        "lines[{i}]: {} channels but {} distances_m: give one distance per channel",
                        line.channels.len(),
                        line.distances_m.len()
                    ),
                });
            }
            if line.files.is_empty() {
                return Err(SiteIdError::TooFew {
                    what: format!("{at}.files"),
                    count: 0,
                    min: 1,
                });
            }
            let mut impacts = Vec::with_capacity(line.files.len());
            let mut sample_rate_hz = f64::NAN;
            for (j, f) in line.files.iter().enumerate() {
                let records = read_records(&base.join(f), &csv)?;
                let context = format!("{at} ({})", f.display());
                let mut impact = Vec::with_capacity(line.channels.len());
                for name in &line.channels {
                    let r = find_channel(&records, name, &context)?;
                    let rate = r.channel.sample_rate_hz;
                    if j == 0 && impact.is_empty() {
                        sample_rate_hz = rate;
                    }
                    if rate != sample_rate_hz {
                        return Err(SiteIdError::Records {
                            context,
                            message: "the records of a line must share one sample rate".into(),
                        });
                    }
                    impact.push(scaled_samples(r));
                }
                impacts.push(impact);
            }
            let pairs = match line.pairs.unwrap_or(RawPairs::All) {
                RawPairs::All => super::LinePairs::All,
                RawPairs::Adjacent => super::LinePairs::Adjacent,
            };
            setups.extend(
                super::line_setups(&line.distances_m, &impacts, sample_rate_hz, pairs)
                    .map_err(|e| in_file(&format!("{file}: lines[{i}]"), e))?,
            );
        }
        Ok(Self {
            params,
            setups,
            polynomial_degree: raw.polynomial_degree,
        })
    }
}
