//! The configuration of `roadvib soil scpt`: the test's geometry, the method, and one record
//! file per shot.
//!
//! ```toml
//! source_offset_m = 1.0          # s: the source's distance from the cone's axis
//! geophone_spacing_m = 1.0       # the lower geophone this far below the upper one
//! method = "cross-correlation"   # or "first-arrival"
//! arrival_fraction = 0.1         # first-arrival threshold, of each record's largest |value|
//! max_delay_s = 0.05             # largest delay searched
//! upper_channel = "upper"        # channel names in the record files
//! lower_channel = "lower"
//! sample_rate_hz = 10000         # only for CSV files without a t_s column
//! poisson_ratio = 0.333          # for intervals without a P-wave shot (model only)
//! density_kg_m3 = 1900           # of the model written
//! damping_ratio = 0.025          # of the model written
//!
//! [[shots]]
//! depth_m = 1.0                  # depth of the upper geophone
//! wave = "s"                     # "s" (horizontal impact) or "p" (vertical impact)
//! file = "s_01m.csv"             # CSV, MiniSEED or SAC, relative to this file
//! ```
//!
//! Every key but `shots` is optional (the values above are the defaults, but
//! `source_offset_m`, which is required). CSV channels without a unit are read as velocities
//! (geophones); the unit does not enter the delays.

use super::{DelayMethod, Shot, Wave, DEFAULT_ARRIVAL_FRACTION};
use crate::measure::csv::CsvOptions;
use crate::measure::{config::read_records, Quantity};
use crate::site_id::config_files::{find_channel, read_toml, scaled_samples};
use crate::site_id::error::{check, SiteIdError};
use serde::Deserialize;
use std::path::{Path, PathBuf};

/// One shot as written.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawShot {
    /// Depth of the upper geophone \[m\].
    pub depth_m: f64,
    /// `"s"` or `"p"`.
    pub wave: String,
    /// The record file.
    pub file: PathBuf,
}

/// The configuration as written (module doc).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawScptConfig {
    /// The source's distance from the cone's axis \[m\].
    pub source_offset_m: f64,
    /// Vertical distance of the two geophones \[m\].
    pub geophone_spacing_m: Option<f64>,
    /// `"cross-correlation"` or `"first-arrival"`.
    pub method: Option<String>,
    /// First-arrival threshold.
    pub arrival_fraction: Option<f64>,
    /// Largest delay searched \[s\].
    pub max_delay_s: Option<f64>,
    /// Channel of the upper geophone.
    pub upper_channel: Option<String>,
    /// Channel of the lower geophone.
    pub lower_channel: Option<String>,
    /// Sample rate of CSV files without a time column \[Hz\].
    pub sample_rate_hz: Option<f64>,
    /// Poisson's ratio of intervals without a P-wave shot.
    pub poisson_ratio: Option<f64>,
    /// Density of the model \[kg/m³\].
    pub density_kg_m3: Option<f64>,
    /// Damping ratio of the model.
    pub damping_ratio: Option<f64>,
    /// The shots.
    pub shots: Vec<RawShot>,
}

/// The validated configuration, its shots read.
#[derive(Debug, Clone, PartialEq)]
pub struct ScptConfig {
    /// The source's distance from the cone's axis \[m\].
    pub source_offset_m: f64,
    /// The delay method.
    pub method: DelayMethod,
    /// Largest delay searched \[s\].
    pub max_delay_s: f64,
    /// Poisson's ratio of intervals without a P-wave shot.
    pub poisson_ratio: f64,
    /// Density of the model \[kg/m³\].
    pub density_kg_m3: f64,
    /// Damping ratio of the model.
    pub damping_ratio: f64,
    /// The shots, with their records.
    pub shots: Vec<Shot>,
}

impl ScptConfig {
    /// Reads the configuration at `path` and its record files.
    pub fn from_path(path: &Path) -> Result<Self, SiteIdError> {
        let (raw, file): (RawScptConfig, _) = read_toml(path)?;
        let base = path.parent().unwrap_or(Path::new("."));
        let key = |k: &str| format!("{file}: {k}");
        check(
            &key("source_offset_m"),
            raw.source_offset_m,
            raw.source_offset_m >= 0.0,
            ">= 0",
        )?;
        let spacing = raw.geophone_spacing_m.unwrap_or(1.0);
        check(&key("geophone_spacing_m"), spacing, spacing > 0.0, "> 0")?;
        let fraction = raw.arrival_fraction.unwrap_or(DEFAULT_ARRIVAL_FRACTION);
        check(
            &key("arrival_fraction"),
            fraction,
            fraction > 0.0 && fraction < 1.0,
            "in (0, 1)",
        )?;
        let method = match raw.method.as_deref().unwrap_or("cross-correlation") {
            "cross-correlation" => DelayMethod::CrossCorrelation,
            "first-arrival" => DelayMethod::FirstArrival { fraction },
            other => {
                return Err(SiteIdError::Config {
                    file,
                    message: format!(
                        "method = \"{other}\": allowed \"cross-correlation\", \"first-arrival\""
                    ),
                })
            }
        };
        let max_delay_s = raw.max_delay_s.unwrap_or(0.05);
        check(&key("max_delay_s"), max_delay_s, max_delay_s > 0.0, "> 0")?;
        let poisson_ratio = raw.poisson_ratio.unwrap_or(1.0 / 3.0);
        check(
            &key("poisson_ratio"),
            poisson_ratio,
            (0.0..0.5).contains(&poisson_ratio),
            "in [0, 0.5)",
        )?;
        let density_kg_m3 = raw.density_kg_m3.unwrap_or(1900.0);
        check(
            &key("density_kg_m3"),
            density_kg_m3,
            density_kg_m3 > 0.0,
            "> 0",
        )?;
        let damping_ratio = raw.damping_ratio.unwrap_or(0.025);
        check(
            &key("damping_ratio"),
            damping_ratio,
            (0.0..0.5).contains(&damping_ratio),
            "in [0, 0.5)",
        )?;
        if raw.shots.is_empty() {
            return Err(SiteIdError::TooFew {
                what: format!("{file}: [[shots]]"),
                count: 0,
                min: 1,
            });
        }
        let upper = raw.upper_channel.as_deref().unwrap_or("upper");
        let lower = raw.lower_channel.as_deref().unwrap_or("lower");
        let csv = CsvOptions {
            sample_rate_hz: raw.sample_rate_hz,
            quantity: Some(Quantity::Velocity),
        };
        let mut shots = Vec::with_capacity(raw.shots.len());
        for (i, s) in raw.shots.iter().enumerate() {
            let at = format!("{file}: shots[{i}]");
            check(
                &format!("{at}.depth_m"),
                s.depth_m,
                s.depth_m >= 0.0,
                ">= 0",
            )?;
            let wave = match s.wave.as_str() {
                "s" | "S" => Wave::S,
                "p" | "P" => Wave::P,
                other => {
                    return Err(SiteIdError::Config {
                        file: file.clone(),
                        message: format!("shots[{i}].wave = \"{other}\": allowed \"s\", \"p\""),
                    })
                }
            };
            let records = read_records(&base.join(&s.file), &csv)?;
            let context = format!("{at} ({})", s.file.display());
            let u = find_channel(&records, upper, &context)?;
            let l = find_channel(&records, lower, &context)?;
            if u.channel.sample_rate_hz != l.channel.sample_rate_hz
                || u.channel.start_time_s != l.channel.start_time_s
            {
                return Err(SiteIdError::Records {
                    context,
                    message:
                        "the two geophones' records have different sample rates or start times"
                            .into(),
                });
            }
            shots.push(Shot {
                depth_upper_m: s.depth_m,
                depth_lower_m: s.depth_m + spacing,
                wave,
                upper: scaled_samples(u),
                lower: scaled_samples(l),
                sample_rate_hz: u.channel.sample_rate_hz,
            });
        }
        Ok(Self {
            source_offset_m: raw.source_offset_m,
            method,
            max_delay_s,
            poisson_ratio,
            density_kg_m3,
            damping_ratio,
            shots,
        })
    }
}
