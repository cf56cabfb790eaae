//! The scenario file: TOML tables `[vehicle]`, `[profile]`, `[road]`, `[soil]`,
//! `[computation]`, their serde types (each stage's `raw` module) and their validation into the
//! library's types. Only this module knows the file format; errors name the file, the dotted
//! key and the value at fault.

mod keys;
pub mod site;
pub mod source;

pub use keys::{RejectedKind, UnknownName};

pub use site::{load_site_scenario, ReceiverPoint, SiteError, SiteScenario};

pub use source::{
    load_source_scenario, load_vehicle_file, parse_source_scenario, RawComputation, SourceError,
    SourceScenario,
};

use crate::road::raw::{RawRoad, RawRoadError};
use crate::road::RoadSection;
use crate::soil::{RawSoil, SoilError, SoilProfile};
use serde::Deserialize;
use std::path::{Path, PathBuf};

/// Errors while reading a scenario file.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ScenarioError {
    /// The file could not be read.
    #[error("cannot read {file}: {cause}")]
    Io {
        /// The file.
        file: PathBuf,
        /// The cause.
        cause: std::io::Error,
    },
    /// The file is not valid TOML, or a key is unknown or of the wrong type.
    #[error("{file}: {message}")]
    Toml {
        /// The file.
        file: PathBuf,
        /// The parser's message (with line, column and key).
        message: String,
    },
    /// A key is not one of its table's, or a value not one of a fixed list.
    #[error("{file}: {name}")]
    Unknown {
        /// The file.
        file: PathBuf,
        /// The key or value, its table, the nearest allowed name and all of them (boxed: the
        /// error stays small on the happy path).
        name: Box<UnknownName>,
    },
    /// A table the command needs is missing.
    #[error("{file}: missing table [{table}]")]
    MissingTable {
        /// The file.
        file: PathBuf,
        /// The table.
        table: &'static str,
    },
    /// The `[vehicle]`, `[profile]` or `[computation]` table is invalid.
    #[error(transparent)]
    Source(#[from] SourceError),
    /// The `[receivers]` table or a site key is invalid.
    #[error(transparent)]
    Site(#[from] SiteError),
    /// The `[soil]` table is invalid.
    #[error("{file}: {cause}")]
    Soil {
        /// The file.
        file: PathBuf,
        /// The cause.
        cause: SoilError,
    },
    /// The `[road]` table is invalid.
    #[error("{file}: {cause}")]
    Road {
        /// The file.
        file: PathBuf,
        /// The cause.
        cause: RawRoadError,
    },
}

fn read(path: &Path) -> Result<String, ScenarioError> {
    std::fs::read_to_string(path).map_err(|cause| ScenarioError::Io {
        file: path.to_path_buf(),
        cause,
    })
}

/// The tables a scenario file may hold.
pub const TABLES: [&str; 6] = [
    "vehicle",
    "profile",
    "road",
    "soil",
    "receivers",
    "computation",
];

/// Turns a deserialization error at `path` (below the table `prefix`, or the document root)
/// into the scenario's error: unknown keys and values with their full dotted key, the nearest
/// valid name and the allowed ones; any other message prefixed by the key it concerns.
fn keyed_error(
    file: &Path,
    text: Option<&str>,
    prefix: &str,
    e: serde_path_to_error::Error<toml::de::Error>,
) -> ScenarioError {
    let at = keys::dotted_path(prefix, e.path());
    let inner = e.into_inner();
    let line = text
        .zip(inner.span())
        .map(|(t, span)| t[..span.start.min(t.len())].matches('\n').count() + 1);
    let Some(rejected) = keys::Rejected::from_message(inner.message()) else {
        let place = match (at.is_empty(), line) {
            (false, Some(l)) => format!("{at} (line {l}): "),
            (false, None) => format!("{at}: "),
            (true, Some(l)) => format!("line {l}: "),
            (true, None) => String::new(),
        };
        return ScenarioError::Toml {
            file: file.to_path_buf(),
            message: format!("{place}{}", inner.message()),
        };
    };
    let allowed: Vec<&str> = rejected.allowed.iter().map(String::as_str).collect();
    let nearest = keys::nearest(&rejected.name, &allowed).map(str::to_string);
    let name = match rejected.kind {
        // The path ends at the unknown key itself (it was read before being rejected).
        RejectedKind::Key => UnknownName {
            kind: RejectedKind::Key,
            table: match at.strip_suffix(rejected.name.as_str()) {
                Some(table) => table.strip_suffix('.').unwrap_or(table).to_string(),
                None => at,
            },
            key: rejected.name,
            value: None,
            nearest,
            allowed: rejected.allowed,
            line,
        },
        // An unknown enumeration value: the path ends at its key.
        RejectedKind::Value => {
            let (table, key) = match at.rsplit_once('.') {
                Some((t, k)) => (t.to_string(), k.to_string()),
                None => (String::new(), at),
            };
            UnknownName {
                kind: RejectedKind::Value,
                table,
                key,
                value: Some(rejected.name),
                nearest,
                allowed: rejected.allowed,
                line,
            }
        }
    };
    ScenarioError::Unknown {
        file: file.to_path_buf(),
        name: Box::new(name),
    }
}

fn parse<T: for<'de> Deserialize<'de>>(text: &str, file: &Path) -> Result<T, ScenarioError> {
    let toml_error = |e: toml::de::Error| ScenarioError::Toml {
        file: file.to_path_buf(),
        message: e.to_string(),
    };
    // Unknown top-level tables are errors with the nearest valid name: a misspelt optional
    // table would otherwise be ignored silently.
    let doc: toml::Table = toml::from_str(text).map_err(toml_error)?;
    if let Some(name) = doc.keys().find(|k| !TABLES.contains(&k.as_str())) {
        return Err(ScenarioError::Unknown {
            file: file.to_path_buf(),
            name: Box::new(UnknownName {
                kind: RejectedKind::Key,
                table: String::new(),
                key: name.clone(),
                value: None,
                nearest: keys::nearest(name, &TABLES).map(str::to_string),
                allowed: TABLES.iter().map(|t| t.to_string()).collect(),
                line: None,
            }),
        });
    }
    let de = toml::Deserializer::parse(text).map_err(toml_error)?;
    serde_path_to_error::deserialize(de).map_err(|e| keyed_error(file, Some(text), "", e))
}

/// Reads one table `[name]` of a TOML file as `T`, ignoring the file's other tables.
pub(crate) fn read_table<T: for<'de> Deserialize<'de>>(
    path: &Path,
    name: &'static str,
) -> Result<T, ScenarioError> {
    let mut doc: toml::Table = parse(&read(path)?, path)?;
    let value = doc
        .remove(name)
        .ok_or_else(|| ScenarioError::MissingTable {
            file: path.to_path_buf(),
            table: name,
        })?;
    serde_path_to_error::deserialize(value).map_err(|e| keyed_error(path, None, name, e))
}

/// Reads the `[road]` table of a TOML file (other tables are ignored).
pub fn load_road_file(path: &Path) -> Result<RoadSection, ScenarioError> {
    let road: RawRoad = read_table(path, "road")?;
    RoadSection::try_from(road).map_err(|cause| ScenarioError::Road {
        file: path.to_path_buf(),
        cause,
    })
}

/// Reads the `[soil]` table of a TOML file (other tables are ignored).
pub fn load_soil_file(path: &Path) -> Result<SoilProfile, ScenarioError> {
    let soil: RawSoil = read_table(path, "soil")?;
    SoilProfile::try_from(soil).map_err(|cause| ScenarioError::Soil {
        file: path.to_path_buf(),
        cause,
    })
}

#[cfg(test)]
mod tests;
