//! Passage records for [`super::assess`] from the two places they come from: a
//! [`Prediction`] (one passage per receiver) and a velocity table in the format of `roadvib
//! run`'s `velocity_time.csv` (`t_s`, then columns `v{x,y,z}_x…_y…_d…_m_s`, each column's
//! direction and position read from its name), measured or predicted. Both go through the
//! same [`super::PassageAnalysis`], so a run's table reproduces the run's verdicts.

use super::{ReceiverRecord, ResultComponent};
use crate::fourier::{Signal, TimeGrid};
use crate::geometry::{Component, Receiver};
use crate::measure::csv::{read_csv_file, CsvOptions};
use crate::measure::{MeasureError, Quantity};
use crate::prediction::Prediction;
use std::path::Path;

/// One passage record per receiver of `prediction`, in its receivers' order; their counts
/// come from the request.
pub fn records_of_prediction(prediction: &Prediction) -> Vec<ReceiverRecord> {
    prediction
        .receivers
        .iter()
        .zip(&prediction.velocity)
        .zip(&prediction.ppv)
        .map(|((r, v), ppv)| {
            let mut record = ReceiverRecord::single(*r, v.clone());
            record.passages[0].ppv = Some(*ppv);
            record
        })
        .collect()
}

/// The component and position named by a velocity column, `v{c}_x{X}_y{Y}_d{D}_m_s` (the
/// names of `velocity_time.csv`: `vz_x8_y0_d0_m_s` is `v_z` at x = 8 m, y = 0, depth 0);
/// `None` for any other name.
pub fn parse_velocity_column(name: &str) -> Option<(Component, Receiver)> {
    let rest = name.strip_prefix('v')?.strip_suffix("_m_s")?;
    let (c, rest) = rest.split_at_checked(1)?;
    let component = match c {
        "x" => Component::X,
        "y" => Component::Y,
        "z" => Component::Z,
        _ => return None,
    };
    let rest = rest.strip_prefix("_x")?;
    let (x, rest) = rest.split_once("_y")?;
    let (y, d) = rest.split_once("_d")?;
    let position = Receiver::new(x.parse().ok()?, y.parse().ok()?, d.parse().ok()?);
    (position.x_m.is_finite()
        && position.y_m.is_finite()
        && position.depth_m.is_finite()
        && position.depth_m >= 0.0)
        .then_some((component, position))
}

/// The columns of one position of a velocity table and its record.
#[derive(Debug, Clone, PartialEq)]
pub struct TableRecord {
    /// The position part of the columns' names, `x8_y0_d0`.
    pub tag: String,
    /// The columns read, in component order.
    pub columns: Vec<String>,
    /// Which components the table holds; the others are zero in `record`, and
    /// [`keep_result`] drops the results on them.
    pub present: [bool; 3],
    /// The passage, its counts from the request.
    pub record: ReceiverRecord,
}

/// Whether a result on `component` concerns the components `present` (results on an absent
/// component are not reported; a combined component needs one of its parts).
pub fn keep_result(component: ResultComponent, present: [bool; 3]) -> bool {
    match component {
        ResultComponent::X => present[0],
        ResultComponent::Y => present[1],
        ResultComponent::Z => present[2],
        ResultComponent::MaxXy => present[0] || present[1],
        ResultComponent::MaxXyz => present.iter().any(|p| *p),
    }
}

/// Errors of reading a velocity table.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum VelocityTableError {
    /// The CSV could not be read.
    #[error(transparent)]
    Csv(#[from] MeasureError),
    /// A column's name does not give its direction and position.
    #[error("{file}: column \"{column}\" is not named v{{x,y,z}}_x…_y…_d…_m_s (as velocity_time.csv names them, e.g. vz_x8_y0_d0_m_s)")]
    ColumnName {
        /// The file.
        file: String,
        /// The column.
        column: String,
    },
    /// Two columns name the same component at the same position.
    #[error("{file}: column \"{column}\" repeats a component of its position")]
    RepeatedColumn {
        /// The file.
        file: String,
        /// The column.
        column: String,
    },
    /// The record's length or step gives no time grid (an odd number of samples, say).
    #[error("{file}: {cause}")]
    Grid {
        /// The file.
        file: String,
        /// Why.
        cause: crate::fourier::FourierError,
    },
}

/// Reads a velocity table (module doc) into one record per position, in the order the
/// positions first appear; components a position lacks are zero ([`TableRecord::present`]).
pub fn read_velocity_table(path: &Path) -> Result<Vec<TableRecord>, VelocityTableError> {
    let file = path.display().to_string();
    let channels = read_csv_file(
        path,
        &CsvOptions {
            sample_rate_hz: None,
            quantity: Some(Quantity::Velocity),
        },
    )?;
    let mut out: Vec<(Receiver, TableRecord)> = Vec::new();
    for channel in &channels {
        let name = &channel.channel.name;
        let (component, position) =
            parse_velocity_column(name).ok_or_else(|| VelocityTableError::ColumnName {
                file: file.clone(),
                column: name.clone(),
            })?;
        let (_, values) = channel.si_values()?;
        let grid = TimeGrid::new(
            values.len(),
            channel.channel.dt_s(),
            channel.channel.start_time_s,
        )
        .map_err(|cause| VelocityTableError::Grid {
            file: file.clone(),
            cause,
        })?;
        let index = match out.iter().position(|(p, _)| *p == position) {
            Some(i) => i,
            None => {
                let zero = Signal {
                    grid,
                    values: vec![0.0; grid.n],
                };
                let tag = name
                    .strip_prefix(&format!("v{}_", component.name()))
                    .and_then(|t| t.strip_suffix("_m_s"))
                    .unwrap_or(name)
                    .to_string();
                out.push((
                    position,
                    TableRecord {
                        tag,
                        columns: Vec::new(),
                        present: [false; 3],
                        record: ReceiverRecord::single(
                            position,
                            [zero.clone(), zero.clone(), zero],
                        ),
                    },
                ));
                out.len() - 1
            }
        };
        let entry = &mut out[index].1;
        let c = component.index();
        if entry.present[c] {
            return Err(VelocityTableError::RepeatedColumn {
                file: file.clone(),
                column: name.clone(),
            });
        }
        entry.present[c] = true;
        entry.columns.push(name.clone());
        entry.record.passages[0].velocity[c] = Signal { grid, values };
    }
    Ok(out.into_iter().map(|(_, t)| t).collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn column_names_give_direction_and_position() {
        assert_eq!(
            parse_velocity_column("vz_x8_y0_d0_m_s"),
            Some((Component::Z, Receiver::new(8.0, 0.0, 0.0)))
        );
        assert_eq!(
            parse_velocity_column("vy_x-4.5_y-12_d1.25_m_s"),
            Some((Component::Y, Receiver::new(-4.5, -12.0, 1.25)))
        );
        for bad in [
            "vq_x8_y0_d0_m_s",
            "vz_x8_y0_m_s",
            "vz_x8_y0_d-1_m_s",
            "az_x8_y0_d0_m_s",
            "FF2z",
        ] {
            assert_eq!(parse_velocity_column(bad), None, "{bad}");
        }
    }

    #[test]
    fn absent_components_drop_their_results_only() {
        let z_only = [false, false, true];
        assert!(keep_result(ResultComponent::Z, z_only));
        assert!(!keep_result(ResultComponent::X, z_only));
        assert!(!keep_result(ResultComponent::MaxXy, z_only));
        assert!(keep_result(ResultComponent::MaxXyz, z_only));
    }
}
