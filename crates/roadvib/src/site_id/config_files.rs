//! What the configurations of the site tests share: reading a TOML file into its raw form and
//! picking a named channel out of the records of one file.

use super::error::{io, SiteIdError};
use crate::measure::Record;
use serde::de::DeserializeOwned;
use std::path::Path;

/// The TOML file at `path` as `T`, and its name for messages.
pub(crate) fn read_toml<T: DeserializeOwned>(path: &Path) -> Result<(T, String), SiteIdError> {
    let file = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|e| io(path, e))?;
    let raw = toml::from_str(&text).map_err(|e| SiteIdError::Config {
        file: file.clone(),
        message: e.to_string(),
    })?;
    Ok((raw, file))
}

/// The channel `name` of `records`; `context` names the entry and file in the error, which
/// lists the channels there are.
pub(crate) fn find_channel<'a>(
    records: &'a [Record],
    name: &str,
    context: &str,
) -> Result<&'a Record, SiteIdError> {
    records
        .iter()
        .find(|r| r.channel.name == name)
        .ok_or_else(|| SiteIdError::UnknownChannel {
            context: context.to_string(),
            channel: name.into(),
            available: records
                .iter()
                .map(|r| r.channel.name.as_str())
                .collect::<Vec<_>>()
                .join(", "),
        })
}

/// The samples of `record` in its channel's unit (times the channel's scale).
pub(crate) fn scaled_samples(record: &Record) -> Vec<f64> {
    let scale = record.channel.scale;
    record.values.iter().map(|v| v * scale).collect()
}
