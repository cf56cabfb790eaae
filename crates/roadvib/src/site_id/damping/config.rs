//! The configuration of `roadvib soil damping`: the elastic soil model, the receivers' channels
//! and distances, one record file per impact, and the estimate's parameters.
//!
//! ```toml
//! soil = "best_soil.toml"          # a [soil] file (e.g. soil invert's); its damping is replaced
//! files = ["hit1.csv", "hit2.csv"] # one file per impact holding every receiver's channel
//! sample_rate_hz = 1000            # only for CSV files without a t_s column
//! f_min_hz = 5.0                   # the defaults of DampingParams
//! f_max_hz = 100.0
//! max_frequencies = 24
//! min_relative_power = 1e-4
//! beta_min = 0.002
//! beta_max = 0.2
//!
//! [[receivers]]                    # 3 or more, at their distance from the impact
//! channel = "r02"
//! distance_m = 2.0
//! ```
//!
//! Paths are relative to the configuration's folder. The channels' quantity and unit do not
//! enter (a common factor of every receiver).

use super::DampingParams;
use crate::fourier::{Signal, TimeGrid};
use crate::measure::csv::CsvOptions;
use crate::measure::{config::read_records, Quantity};
use crate::site_id::config_files::{find_channel, read_toml, scaled_samples};
use crate::site_id::error::{check, in_file, SiteIdError};
use crate::soil::SoilProfile;
use serde::Deserialize;
use std::path::{Path, PathBuf};

/// One receiver as written.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawReceiver {
    /// Channel name in the record files.
    pub channel: String,
    /// Distance from the impact \[m\].
    pub distance_m: f64,
}

/// The configuration as written (module doc).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawDampingConfig {
    /// The soil file.
    pub soil: PathBuf,
    /// One record file per impact.
    pub files: Vec<PathBuf>,
    /// Sample rate of CSV files without a time column \[Hz\].
    pub sample_rate_hz: Option<f64>,
    /// [`DampingParams::f_min_hz`].
    pub f_min_hz: Option<f64>,
    /// [`DampingParams::f_max_hz`].
    pub f_max_hz: Option<f64>,
    /// [`DampingParams::max_frequencies`].
    pub max_frequencies: Option<usize>,
    /// [`DampingParams::min_relative_power`].
    pub min_relative_power: Option<f64>,
    /// [`DampingParams::beta_min`].
    pub beta_min: Option<f64>,
    /// [`DampingParams::beta_max`].
    pub beta_max: Option<f64>,
    /// The receivers.
    pub receivers: Vec<RawReceiver>,
}

/// The validated configuration, its soil and records read.
#[derive(Debug, Clone)]
pub struct DampingConfig {
    /// The estimate's parameters.
    pub params: DampingParams,
    /// The elastic model.
    pub soil: SoilProfile,
    /// The soil file as given.
    pub soil_file: PathBuf,
    /// The receivers' distances \[m\], in the order of `receivers`.
    pub distances_m: Vec<f64>,
    /// `records[impact][receiver]`.
    pub records: Vec<Vec<Signal>>,
}

impl DampingConfig {
    /// Reads the configuration at `path`, its soil and its record files.
    pub fn from_path(path: &Path) -> Result<Self, SiteIdError> {
        let (raw, file): (RawDampingConfig, _) = read_toml(path)?;
        let d = DampingParams::default();
        let params = DampingParams {
            f_min_hz: raw.f_min_hz.unwrap_or(d.f_min_hz),
            f_max_hz: raw.f_max_hz.unwrap_or(d.f_max_hz),
            max_frequencies: raw.max_frequencies.unwrap_or(d.max_frequencies),
            min_relative_power: raw.min_relative_power.unwrap_or(d.min_relative_power),
            beta_min: raw.beta_min.unwrap_or(d.beta_min),
            beta_max: raw.beta_max.unwrap_or(d.beta_max),
            beta_tolerance: d.beta_tolerance,
        };
        params.validate().map_err(|e| in_file(&file, e))?;
        if raw.receivers.len() < 3 {
            return Err(SiteIdError::TooFew {
                what: format!("{file}: [[receivers]]"),
                count: raw.receivers.len(),
                min: 3,
            });
        }
        if raw.files.is_empty() {
            return Err(SiteIdError::TooFew {
                what: format!("{file}: files"),
                count: 0,
                min: 1,
            });
        }
        for (i, r) in raw.receivers.iter().enumerate() {
            check(
                &format!("{file}: receivers[{i}].distance_m"),
                r.distance_m,
                r.distance_m > 0.0,
                "> 0",
            )?;
        }
        let base = path.parent().unwrap_or(Path::new("."));
        let soil_path = base.join(&raw.soil);
        let soil =
            crate::scenario::load_soil_file(&soil_path).map_err(|e| SiteIdError::Config {
                file: file.clone(),
                message: format!("soil = {:?}: {e}", raw.soil.display().to_string()),
            })?;
        let csv = CsvOptions {
            sample_rate_hz: raw.sample_rate_hz,
            quantity: Some(Quantity::Velocity),
        };
        let mut records = Vec::with_capacity(raw.files.len());
        let mut grid: Option<TimeGrid> = None;
        for f in &raw.files {
            let context = format!("{file}: {}", f.display());
            let read = read_records(&base.join(f), &csv)?;
            let mut impact = Vec::with_capacity(raw.receivers.len());
            for r in &raw.receivers {
                let record = find_channel(&read, &r.channel, &context)?;
                let mut values = scaled_samples(record);
                values.truncate(values.len() & !1);
                let g = TimeGrid::new(values.len(), 1.0 / record.channel.sample_rate_hz, 0.0)
                    .map_err(|e| SiteIdError::Records {
                        context: format!("{context}, channel {}", r.channel),
                        message: e.to_string(),
                    })?;
                if grid.is_some_and(|first| first != g) {
                    return Err(SiteIdError::Records {
                        context: format!("{context}, channel {}", r.channel),
                        message: "every record must have the length and sample rate of the first"
                            .into(),
                    });
                }
                grid = Some(g);
                impact.push(Signal { grid: g, values });
            }
            records.push(impact);
        }
        Ok(Self {
            params,
            soil,
            soil_file: raw.soil,
            distances_m: raw.receivers.iter().map(|r| r.distance_m).collect(),
            records,
        })
    }
}
