//! The scenario file: TOML tables `[vehicle]`, `[profile]`, `[road]`, `[soil]`,
//! `[receivers]`, `[computation]`, `[assessment]` (the standards to apply,
//! [`crate::assess::raw`]), their serde types (each stage's `raw` module) and their
//! validation into the library's types. Only this module knows the file format; errors name
//! the file, the dotted key and the value at fault.
//!
//! [`Scenario::from_path`] reads a file once and gives its source part ([`SourceScenario`]:
//! vehicle, profile, time grid), its site part ([`SiteScenario`]: soil, road, receivers, grids)
//! and the input files with their SHA-256 digests ([`InputFile`]: the scenario's bytes and every
//! file it references, a measured profile's CSV), read once too. Commands that need one part
//! read it alone ([`SourceScenario::from_path`], [`SiteScenario::from_path`]); single-table files
//! have [`load_road_file`], [`load_soil_file`] and [`load_vehicle_file`].

pub mod auto_grid;
pub mod computation;
pub mod edit;
pub mod examples;
mod inputs;
mod keys;
pub mod site;
pub mod source;

pub use computation::{ComputationMethod, MethodName};
pub use edit::{EditError, ScenarioDocument};
pub use inputs::{combined_sha256, sha256_hex, InputFile};
pub use keys::{RejectedKind, UnknownName};
pub use site::{ReceiverError, SiteScenario};
pub use source::{load_vehicle_file, RawComputation, SourceScenario};

use crate::assess::{AssessError, AssessmentRequest, RawAssessment};
use crate::empirical::EmpiricalError;
use crate::fourier::FourierError;
use crate::profile::raw::RawProfile;
use crate::profile::ProfileError;
use crate::road::raw::{RawRoad, RawRoadError};
use crate::road::RoadSection;
use crate::soil::uncertainty::UncertaintyError;
use crate::soil::{RawSoil, SoilError, SoilProfile};
use crate::vehicle::raw::RawVehicle;
use crate::vehicle::VehicleError;
use serde::Deserialize;
use site::RawReceivers;
use std::path::{Path, PathBuf};

/// An error of a scenario file: the file and what is wrong with it. Displayed as
/// `FILE: message` (`cannot read FILE: cause` when it cannot be read).
#[derive(Debug)]
pub struct ScenarioError {
    /// The file at fault (for [`Scenario::parse`], the name it was given).
    pub file: PathBuf,
    /// What is wrong.
    pub kind: ScenarioErrorKind,
}

impl ScenarioError {
    /// An error of `file`.
    pub fn new(file: &Path, kind: ScenarioErrorKind) -> Self {
        Self {
            file: file.to_path_buf(),
            kind,
        }
    }
}

impl std::fmt::Display for ScenarioError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match &self.kind {
            ScenarioErrorKind::Io(cause) => {
                write!(f, "cannot read {}: {cause}", self.file.display())
            }
            kind => write!(f, "{}: {kind}", self.file.display()),
        }
    }
}

impl std::error::Error for ScenarioError {}

/// What is wrong with a scenario file ([`ScenarioError`]).
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ScenarioErrorKind {
    /// The file could not be read.
    #[error("{0}")]
    Io(std::io::Error),
    /// The file is not valid TOML, or a key is of the wrong type.
    #[error("{message}")]
    Toml {
        /// The parser's message (with line, column and key).
        message: String,
    },
    /// A key is not one of its table's, or a value not one of a fixed list: the key or value,
    /// its table, the nearest allowed name and all of them (boxed: the error stays small on
    /// the happy path).
    #[error("{0}")]
    Unknown(Box<UnknownName>),
    /// A table the command needs is missing.
    #[error("missing table [{table}]")]
    MissingTable {
        /// The table.
        table: &'static str,
    },
    /// The `[vehicle]` table does not describe a vehicle.
    #[error("[vehicle]: {0}")]
    Vehicle(VehicleError),
    /// A `[vehicle]` key that the site reads is out of range.
    #[error("vehicle.{key} = {value}: must be {allowed}")]
    VehicleKey {
        /// The key.
        key: &'static str,
        /// The value (as written).
        value: String,
        /// Admissible values.
        allowed: &'static str,
    },
    /// The `[profile]` table is invalid.
    #[error("{0}")]
    Profile(ProfileError),
    /// `[computation]` does not give a valid time grid.
    #[error("computation.n_samples = {n_samples}, computation.dt_s = {dt_s}: {cause}")]
    Computation {
        /// Number of samples used (given or default).
        n_samples: usize,
        /// Time step used (given or default) \[s\].
        dt_s: f64,
        /// The cause.
        cause: FourierError,
    },
    /// `[computation] n_samples` is omitted and no record up to `n_max` samples holds the
    /// passage ([`auto_grid`]).
    #[error("computation.n_samples is omitted and no record of up to {n_max} samples at dt_s = {dt_s} s holds the passage and the waves to the farthest receiver: give computation.n_samples (and check the receivers' distances and the speed)")]
    NoRecordLength {
        /// The time step \[s\].
        dt_s: f64,
        /// The longest record tried.
        n_max: usize,
    },
    /// A `[computation]` key of the method is out of range or given where unused.
    #[error("computation.{key} = {value}: must be {allowed}")]
    ComputationKey {
        /// The key.
        key: &'static str,
        /// The value (as written).
        value: String,
        /// What is allowed.
        allowed: &'static str,
    },
    /// `[computation] image_distance_m` is not a positive length.
    #[error("computation.image_distance_m = {value}: must be a finite length > 0 m")]
    ImageDistance {
        /// The value.
        value: f64,
    },
    /// The `[receivers]` table is invalid.
    #[error("{0}")]
    Receivers(ReceiverError),
    /// The `[soil]` table is invalid.
    #[error("{0}")]
    Soil(SoilError),
    /// The `[road]` table is invalid.
    #[error("{0}")]
    Road(RawRoadError),
    /// The `[assessment]` table is invalid.
    #[error("{0}")]
    Assessment(AssessError),
    /// `[soil] trrl_s` or `trrl_n` is out of range.
    #[error("{0}")]
    Trrl(EmpiricalError),
    /// `[soil] ensemble` or `[soil.uncertainty]` is invalid.
    #[error("{0}")]
    SoilUncertainty(UncertaintyError),
    /// The folder of `[soil] ensemble = "DIR"` cannot be listed or holds no soil file.
    #[error("soil.ensemble: cannot take the members from {}: {cause}", folder.display())]
    EnsembleFolder {
        /// The folder.
        folder: PathBuf,
        /// Why.
        cause: String,
    },
    /// `[soil] ensemble` has too few or too many members.
    #[error(
        "soil.ensemble has {count} member(s): give 2 … {} soil files",
        crate::soil::uncertainty::MAX_MEMBERS
    )]
    EnsembleSize {
        /// Members found.
        count: usize,
    },
    /// A member file of `[soil] ensemble` cannot be read as a `[soil]` file.
    #[error("{key}: {cause}")]
    EnsembleFile {
        /// `soil.ensemble[i]`.
        key: String,
        /// The member file's error (it names the file).
        cause: Box<ScenarioError>,
    },
}

fn read(path: &Path) -> Result<Vec<u8>, ScenarioError> {
    std::fs::read(path).map_err(|cause| ScenarioError::new(path, ScenarioErrorKind::Io(cause)))
}

fn utf8<'a>(bytes: &'a [u8], path: &Path) -> Result<&'a str, ScenarioError> {
    std::str::from_utf8(bytes).map_err(|e| {
        ScenarioError::new(
            path,
            ScenarioErrorKind::Toml {
                message: format!("not UTF-8 text: {e}"),
            },
        )
    })
}

/// The tables a scenario file may hold.
pub const TABLES: [&str; 7] = [
    "vehicle",
    "profile",
    "road",
    "soil",
    "receivers",
    "computation",
    "assessment",
];

/// Every table of a scenario file as written; each part validates the tables it needs.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(expecting = "a scenario document")]
struct RawScenario {
    vehicle: Option<RawVehicle>,
    profile: Option<RawProfile>,
    road: Option<RawRoad>,
    soil: Option<RawSoil>,
    receivers: Option<RawReceivers>,
    computation: Option<RawComputation>,
    assessment: Option<RawAssessment>,
}

/// A scenario file read and validated once: the source and site parts and the input files.
///
/// ```
/// use roadvib::scenario::Scenario;
///
/// let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples/plateau_volvo_fe7.toml");
/// let scenario = Scenario::from_path(path)?;
/// assert_eq!(scenario.source.speed_m_s, 14.0);
/// assert_eq!(scenario.site.receivers.len(), 5);
/// assert_eq!(scenario.inputs[0].role, "scenario");
/// # Ok::<(), roadvib::scenario::ScenarioError>(())
/// ```
#[derive(Debug, Clone)]
pub struct Scenario {
    /// The file (or the name given to [`Scenario::parse`]), named in errors.
    pub file: PathBuf,
    /// Vehicle, speed, profile and time grid.
    pub source: SourceScenario,
    /// Soil, road, receivers, load position and grids.
    pub site: SiteScenario,
    /// The scenario's bytes and each file it references, with their SHA-256, in that order.
    pub inputs: Vec<InputFile>,
    /// The `[assessment]` table: the standards to apply to the prediction, if any.
    pub assessment: Option<AssessmentRequest>,
}

impl Scenario {
    /// Reads and validates the scenario file at `path`; a measured profile's CSV is resolved
    /// against the file's folder.
    pub fn from_path(path: impl AsRef<Path>) -> Result<Self, ScenarioError> {
        let path = path.as_ref();
        let bytes = read(path)?;
        let base_dir = path.parent().unwrap_or(Path::new("."));
        Self::parse_bytes(&bytes, base_dir, path)
    }

    /// Validates the scenario `text`; `file` names it in errors and in [`Self::inputs`], and
    /// `base_dir` resolves the files it references.
    pub fn parse(
        text: &str,
        base_dir: &Path,
        file: impl AsRef<Path>,
    ) -> Result<Self, ScenarioError> {
        Self::parse_bytes(text.as_bytes(), base_dir, file.as_ref())
    }

    fn parse_bytes(bytes: &[u8], base_dir: &Path, file: &Path) -> Result<Self, ScenarioError> {
        let mut inputs = vec![InputFile::of_bytes("scenario", file, bytes)];
        let raw: RawScenario = parse(utf8(bytes, file)?, file)?;
        let mut source = source::validate(&raw, base_dir, file, &mut inputs)?;
        let mut site = site::validate(&raw, base_dir, file, &mut inputs)?;
        if raw.computation.is_none_or(|c| c.n_samples.is_none()) {
            let n = auto_grid::auto_n_samples(&source, &site)?;
            let grid = crate::fourier::TimeGrid::centred(n, source.grid.dt_s).map_err(|cause| {
                ScenarioError::new(
                    file,
                    ScenarioErrorKind::Computation {
                        n_samples: n,
                        dt_s: source.grid.dt_s,
                        cause,
                    },
                )
            })?;
            source.grid = grid;
            site.grid = grid;
        }
        let assessment = validate_assessment(&raw, file)?;
        Ok(Self {
            file: file.to_path_buf(),
            source,
            site,
            inputs,
            assessment,
        })
    }

    /// The combined digest of [`Self::inputs`] ([`combined_sha256`]).
    pub fn inputs_sha256(&self) -> String {
        combined_sha256(&self.inputs)
    }
}

/// Validates the `[assessment]` table of `raw`, if any.
fn validate_assessment(
    raw: &RawScenario,
    file: &Path,
) -> Result<Option<AssessmentRequest>, ScenarioError> {
    raw.assessment
        .clone()
        .map(AssessmentRequest::try_from)
        .transpose()
        .map_err(|e| ScenarioError::new(file, ScenarioErrorKind::Assessment(e)))
}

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
        return ScenarioError::new(
            file,
            ScenarioErrorKind::Toml {
                message: format!("{place}{}", keys::plain_words(inner.message())),
            },
        );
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
    ScenarioError::new(file, ScenarioErrorKind::Unknown(Box::new(name)))
}

pub(crate) fn parse<T: for<'de> Deserialize<'de>>(
    text: &str,
    file: &Path,
) -> Result<T, ScenarioError> {
    let toml_error = |e: toml::de::Error| {
        ScenarioError::new(
            file,
            ScenarioErrorKind::Toml {
                message: e.to_string(),
            },
        )
    };
    // Unknown top-level tables are errors with the nearest valid name: a misspelt optional
    // table would otherwise be ignored silently.
    let doc: toml::Table = toml::from_str(text).map_err(toml_error)?;
    if let Some(name) = doc.keys().find(|k| !TABLES.contains(&k.as_str())) {
        return Err(ScenarioError::new(
            file,
            ScenarioErrorKind::Unknown(Box::new(UnknownName {
                kind: RejectedKind::Key,
                table: String::new(),
                key: name.clone(),
                value: None,
                nearest: keys::nearest(name, &TABLES).map(str::to_string),
                allowed: TABLES.iter().map(|t| t.to_string()).collect(),
                line: None,
            })),
        ));
    }
    let de = toml::Deserializer::parse(text).map_err(toml_error)?;
    serde_path_to_error::deserialize(de).map_err(|e| keyed_error(file, Some(text), "", e))
}

/// Reads one table `[name]` of a TOML file as `T`, ignoring the file's other tables.
pub(crate) fn read_table<T: for<'de> Deserialize<'de>>(
    path: &Path,
    name: &'static str,
) -> Result<T, ScenarioError> {
    read_table_bytes(&read(path)?, path, name)
}

/// [`read_table`] of the bytes read from `path`.
pub(crate) fn read_table_bytes<T: for<'de> Deserialize<'de>>(
    bytes: &[u8],
    path: &Path,
    name: &'static str,
) -> Result<T, ScenarioError> {
    let mut doc: toml::Table = parse(utf8(bytes, path)?, path)?;
    let value = doc
        .remove(name)
        .ok_or_else(|| ScenarioError::new(path, ScenarioErrorKind::MissingTable { table: name }))?;
    serde_path_to_error::deserialize(value).map_err(|e| keyed_error(path, None, name, e))
}

/// Reads the `[road]` table of a TOML file (other tables are ignored).
pub fn load_road_file(path: &Path) -> Result<RoadSection, ScenarioError> {
    let road: RawRoad = read_table(path, "road")?;
    RoadSection::try_from(road)
        .map_err(|cause| ScenarioError::new(path, ScenarioErrorKind::Road(cause)))
}

/// Reads the `[soil]` table of a TOML file (other tables are ignored).
pub fn load_soil_file(path: &Path) -> Result<SoilProfile, ScenarioError> {
    let soil: RawSoil = read_table(path, "soil")?;
    SoilProfile::try_from(soil)
        .map_err(|cause| ScenarioError::new(path, ScenarioErrorKind::Soil(cause)))
}

#[cfg(test)]
mod tests;
