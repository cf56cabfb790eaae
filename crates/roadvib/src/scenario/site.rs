//! The site part of a scenario: `[soil]`, `[road]`, `[receivers]`, the lateral position of the
//! load (`[vehicle] lateral_position_m`) and the grids, everything the transfer functions
//! depend on (report §2.3).
//!
//! ```toml
//! [receivers]
//! points = [ { x_m = 8.0, y_m = 0.0, depth_m = 0.0 }, { x_m = 16.0 } ]   # y_m, depth_m default 0
//! line = { x_from_m = 4.0, x_to_m = 48.0, x_step_m = 4.0, y_m = 0.0 }     # and/or a line
//! grid = { x_m = [4.0, 42.0, 2.0], y_m = [-40.0, 40.0, 2.0], depth_m = 0.0 } # and/or a map
//! ```
//!
//! A grid's points follow the points and the line, `x` outer and `y` inner
//! ([`ReceiverGrid`]). The transfer functions depend on `x` and depth only (the road is
//! invariant along `y`), so a site is computed on its distinct `(x, depth)`
//! ([`SiteScenario::section_points`]) and a grid costs its distinct `x` values, not its points.

use super::{parse, read, utf8, InputFile, RawScenario, ScenarioError, ScenarioErrorKind};
use crate::empirical::TrrlSoil;
use crate::fourier::TimeGrid;
use crate::geometry::Receiver;
use crate::road::RoadSection;
use crate::soil::uncertainty::{
    RawSoilEnsemble, SoilMember, SoilUncertainty, UncertaintyError, UncertaintySource,
};
use crate::soil::{RawSoil, SoilProfile};
use crate::transfer::{SiteSoil, TransferGridParams, TransferRequest};
use serde::Deserialize;
use std::path::{Path, PathBuf};

/// Most receivers a scenario may list (a line with a tiny step is a typo, not a request).
pub const MAX_RECEIVERS: usize = 10_000;

/// One receiver point as written.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(
    deny_unknown_fields,
    expecting = "a receiver point { x_m = …, y_m = …, depth_m = … }"
)]
pub struct RawPoint {
    /// Distance from the road axis, across the road \[m\].
    pub x_m: f64,
    /// Position along the road \[m\] (default 0).
    #[serde(default)]
    pub y_m: f64,
    /// Depth below the surface \[m\] (default 0).
    #[serde(default)]
    pub depth_m: f64,
}

/// A line of receivers across the road as written.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(
    deny_unknown_fields,
    expecting = "a line table { x_from_m = …, x_to_m = …, x_step_m = …, y_m = …, depth_m = … }"
)]
pub struct RawLine {
    /// First distance \[m\].
    pub x_from_m: f64,
    /// Last distance (included when on the step) \[m\].
    pub x_to_m: f64,
    /// Step \[m\], > 0.
    pub x_step_m: f64,
    /// Position along the road \[m\] (default 0).
    #[serde(default)]
    pub y_m: f64,
    /// Depth \[m\] (default 0).
    #[serde(default)]
    pub depth_m: f64,
}

/// The `[receivers]` table.
#[derive(Debug, Clone, PartialEq, Default, Deserialize)]
#[serde(deny_unknown_fields, expecting = "a [receivers] table")]
pub struct RawReceivers {
    /// Individual points.
    #[serde(default)]
    pub points: Vec<RawPoint>,
    /// A line of points.
    pub line: Option<RawLine>,
    /// A grid of points (a map).
    pub grid: Option<RawGrid>,
}

/// A grid of receivers as written: `[start, stop, step]` in `x` and `y`, one depth.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawGrid {
    /// `[start, stop, step]` across the road \[m\]; `stop` is included when on the step.
    pub x_m: [f64; 3],
    /// `[start, stop, step]` along the road \[m\].
    pub y_m: [f64; 3],
    /// Depth of every point \[m\] (default 0).
    #[serde(default)]
    pub depth_m: f64,
}

/// The grid of a site's receivers: where its points sit in [`SiteScenario::receivers`].
#[derive(Debug, Clone, PartialEq)]
pub struct ReceiverGrid {
    /// Index of the grid's first point in the site's receivers.
    pub first: usize,
    /// The distances across the road \[m\], increasing.
    pub x_m: Vec<f64>,
    /// The positions along the road \[m\], increasing.
    pub y_m: Vec<f64>,
    /// The depth \[m\].
    pub depth_m: f64,
}

impl ReceiverGrid {
    /// Number of points.
    pub fn len(&self) -> usize {
        self.x_m.len() * self.y_m.len()
    }

    /// Whether the grid has no point (never, for a validated grid).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Index in the site's receivers of the point `(x_m[i], y_m[j])`: `x` outer, `y` inner.
    pub fn index(&self, i: usize, j: usize) -> usize {
        self.first + i * self.y_m.len() + j
    }
}

/// `start, start + step, …` up to `stop` (included when on the step, to 1e-9 of a step), for
/// the range `key = [start, stop, step]`.
fn range(key: &str, [start, stop, step]: [f64; 3]) -> Result<Vec<f64>, ReceiverError> {
    check(format!("{key}[0]"), start, true, "finite")?;
    check(format!("{key}[2]"), step, step > 0.0, "finite and > 0")?;
    check(
        format!("{key}[1]"),
        stop,
        stop >= start,
        "finite and >= the start",
    )?;
    // 1e-9 of a step absorbs the rounding of (stop − start)/step.
    let count = ((stop - start) / step + 1e-9).floor() + 1.0;
    if count > MAX_RECEIVERS as f64 {
        return Err(ReceiverError::TooMany {
            count: count as usize,
        });
    }
    Ok((0..count as usize)
        .map(|i| start + i as f64 * step)
        .collect())
}

/// Errors of the receivers table.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ReceiverError {
    /// A value is out of range.
    #[error("{key} = {value}: must be {allowed}")]
    OutOfRange {
        /// Dotted key.
        key: String,
        /// Value given.
        value: f64,
        /// Admissible range.
        allowed: &'static str,
    },
    /// No receiver given.
    #[error(
        "[receivers] lists no receiver: give points = [...], line = {{...}} and/or grid = {{...}}"
    )]
    Empty,
    /// Too many receivers.
    #[error("[receivers] lists {count} receivers, more than {MAX_RECEIVERS}")]
    TooMany {
        /// Number listed.
        count: usize,
    },
    /// A line's stop is not a whole number of steps from its start: the last receiver
    /// would silently fall short of it.
    #[error("receivers.line.x_to_m = {x_to_m} is not a whole number of steps x_step_m = {x_step_m} from x_from_m = {x_from_m}: the line would stop at {last_m} m; give x_to_m = {last_m} or {next_m}, or a step that divides the span")]
    LineStopOffStep {
        /// First distance \[m\].
        x_from_m: f64,
        /// The stop given \[m\].
        x_to_m: f64,
        /// The step \[m\].
        x_step_m: f64,
        /// The last receiver the step reaches \[m\].
        last_m: f64,
        /// The first receiver beyond the stop \[m\].
        next_m: f64,
    },
    /// Two receivers at the same point: their CSV columns would carry the same name.
    #[error("receivers {first} and {second} (in the order points, then line) are both at x = {x_m} m, y = {y_m} m, depth = {depth_m} m: list each point once")]
    Duplicate {
        /// Index of the first.
        first: usize,
        /// Index of the second.
        second: usize,
        /// Distance \[m\].
        x_m: f64,
        /// Position along the road \[m\].
        y_m: f64,
        /// Depth \[m\].
        depth_m: f64,
    },
}

/// Relative tolerance (of a step) within which a line's stop counts as on the step: absorbs
/// the rounding of `(x_to − x_from) / x_step` written with decimals.
pub const LINE_STEP_TOLERANCE: f64 = 1e-9;

/// Two receivers closer than this in x, y and depth are the same point \[m\] (a micrometre:
/// far below any distance the transfer functions resolve).
pub const SAME_POINT_M: f64 = 1e-6;

/// The first pair of receivers at the same point ([`SAME_POINT_M`]), if any.
pub fn duplicate_receivers(receivers: &[Receiver]) -> Option<(usize, usize)> {
    let mut order: Vec<usize> = (0..receivers.len()).collect();
    order.sort_by(|&a, &b| receivers[a].x_m.total_cmp(&receivers[b].x_m));
    let same = |a: &Receiver, b: &Receiver| {
        (a.x_m - b.x_m).abs() < SAME_POINT_M
            && (a.y_m - b.y_m).abs() < SAME_POINT_M
            && (a.depth_m - b.depth_m).abs() < SAME_POINT_M
    };
    let mut found: Option<(usize, usize)> = None;
    for (k, &i) in order.iter().enumerate() {
        for &j in order[k + 1..].iter() {
            if receivers[j].x_m - receivers[i].x_m >= SAME_POINT_M {
                break;
            }
            if same(&receivers[i], &receivers[j]) {
                let pair = (i.min(j), i.max(j));
                if found.is_none_or(|f| pair < f) {
                    found = Some(pair);
                }
            }
        }
    }
    found
}

fn check(key: String, value: f64, ok: bool, allowed: &'static str) -> Result<(), ReceiverError> {
    if value.is_finite() && ok {
        Ok(())
    } else {
        Err(ReceiverError::OutOfRange {
            key,
            value,
            allowed,
        })
    }
}

impl RawReceivers {
    /// The receivers in the order of the table: the points, then the line.
    pub fn receivers(&self) -> Result<Vec<Receiver>, ReceiverError> {
        self.receivers_and_grid().map(|(r, _)| r)
    }

    /// The receivers in the order of the table (the points, the line, then the grid, `x`
    /// outer and `y` inner) and where the grid's points are.
    pub fn receivers_and_grid(
        &self,
    ) -> Result<(Vec<Receiver>, Option<ReceiverGrid>), ReceiverError> {
        let mut out = Vec::new();
        for (i, p) in self.points.iter().enumerate() {
            let key = |k: &str| format!("receivers.points[{i}].{k}");
            check(key("x_m"), p.x_m, true, "finite")?;
            check(key("y_m"), p.y_m, true, "finite")?;
            check(
                key("depth_m"),
                p.depth_m,
                p.depth_m >= 0.0,
                "finite and >= 0",
            )?;
            out.push(Receiver::new(p.x_m, p.y_m, p.depth_m));
        }
        if let Some(l) = self.line {
            check("receivers.line.x_from_m".into(), l.x_from_m, true, "finite")?;
            check(
                "receivers.line.x_step_m".into(),
                l.x_step_m,
                l.x_step_m > 0.0,
                "finite and > 0",
            )?;
            check(
                "receivers.line.x_to_m".into(),
                l.x_to_m,
                l.x_to_m >= l.x_from_m,
                "finite and >= x_from_m",
            )?;
            check("receivers.line.y_m".into(), l.y_m, true, "finite")?;
            check(
                "receivers.line.depth_m".into(),
                l.depth_m,
                l.depth_m >= 0.0,
                "finite and >= 0",
            )?;
            let steps = (l.x_to_m - l.x_from_m) / l.x_step_m;
            let count = (steps + LINE_STEP_TOLERANCE).floor() + 1.0;
            if count > MAX_RECEIVERS as f64 {
                return Err(ReceiverError::TooMany {
                    count: count as usize,
                });
            }
            if (steps - steps.round()).abs() > LINE_STEP_TOLERANCE {
                let last_m = l.x_from_m + (count - 1.0) * l.x_step_m;
                return Err(ReceiverError::LineStopOffStep {
                    x_from_m: l.x_from_m,
                    x_to_m: l.x_to_m,
                    x_step_m: l.x_step_m,
                    last_m,
                    next_m: last_m + l.x_step_m,
                });
            }
            out.extend(
                (0..count as usize)
                    .map(|i| Receiver::new(l.x_from_m + i as f64 * l.x_step_m, l.y_m, l.depth_m)),
            );
        }
        let mut grid = None;
        if let Some(g) = self.grid {
            let x_m = range("receivers.grid.x_m", g.x_m)?;
            let y_m = range("receivers.grid.y_m", g.y_m)?;
            check(
                "receivers.grid.depth_m".into(),
                g.depth_m,
                g.depth_m >= 0.0,
                "finite and >= 0",
            )?;
            let count = x_m.len() * y_m.len();
            if out.len() + count > MAX_RECEIVERS {
                return Err(ReceiverError::TooMany {
                    count: out.len() + count,
                });
            }
            let first = out.len();
            for &x in &x_m {
                out.extend(y_m.iter().map(|&y| Receiver::new(x, y, g.depth_m)));
            }
            grid = Some(ReceiverGrid {
                first,
                x_m,
                y_m,
                depth_m: g.depth_m,
            });
        }
        match out.len() {
            0 => Err(ReceiverError::Empty),
            n if n > MAX_RECEIVERS => Err(ReceiverError::TooMany { count: n }),
            _ => match duplicate_receivers(&out) {
                Some((first, second)) => Err(ReceiverError::Duplicate {
                    first,
                    second,
                    x_m: out[first].x_m,
                    y_m: out[first].y_m,
                    depth_m: out[first].depth_m,
                }),
                None => Ok((out, grid)),
            },
        }
    }
}

/// A validated site: what the transfer functions depend on.
#[derive(Debug, Clone)]
pub struct SiteScenario {
    /// The soil: the nominal profile (with `[soil] ensemble` and no profile of its own, the
    /// ensemble's first member).
    pub soil: SoilProfile,
    /// The soil's uncertainty (`[soil] ensemble` or `[soil.uncertainty]`), if given: the
    /// members a [`crate::prediction::predict_soil_ensemble`] runs on.
    pub soil_uncertainty: Option<SoilUncertainty>,
    /// The road section.
    pub road: RoadSection,
    /// The receivers.
    pub receivers: Vec<Receiver>,
    /// The distinct `(x, depth)` of the receivers in first-appearance order, `y = 0`: the points
    /// the transfer functions are computed at ([`section_points`]).
    pub section_points: Vec<Receiver>,
    /// Where the `[receivers] grid` points are among the receivers, if there is a grid.
    pub receiver_grid: Option<ReceiverGrid>,
    /// Lateral position x_S of the loads on the road \[m\] (`[vehicle] lateral_position_m`,
    /// default 0: the road axis).
    pub x_source_m: f64,
    /// Vehicle speed [m/s], if the scenario gives one (sets the `k_y` step `2π df / v`).
    pub speed_m_s: Option<f64>,
    /// The time grid (its frequencies are the transfer functions').
    pub grid: TimeGrid,
    /// `[computation] image_distance_m`, if given: the `k_y` step is then `2π / D` whatever
    /// the speed.
    pub image_distance_m: Option<f64>,
    /// The soil parameters of the TRRL estimate printed beside the prediction (`[soil]
    /// trrl_s`, `trrl_n`; default [`TrrlSoil::MEDIUM_STIFF_SAND`]).
    pub trrl_soil: TrrlSoil,
    /// The file.
    pub file: PathBuf,
}

impl SiteScenario {
    /// Reads the site tables (`[soil]`, `[road]`, `[receivers]`, `[computation]` and the
    /// load's position and speed in `[vehicle]`) of the scenario file at `path`; the other
    /// tables are checked for unknown keys but not validated. When `n_samples` is omitted
    /// and the file describes a passage (`[vehicle]` and `[profile]`), the grid is the one
    /// [`super::Scenario`] chooses ([`super::auto_grid`]), so that both read the same site.
    pub fn from_path(path: impl AsRef<Path>) -> Result<Self, ScenarioError> {
        let path = path.as_ref();
        let bytes = read(path)?;
        let raw: RawScenario = parse(utf8(&bytes, path)?, path)?;
        let auto = raw.computation.is_none_or(|c| c.n_samples.is_none());
        if auto && raw.vehicle.is_some() && raw.profile.is_some() {
            return Ok(super::Scenario::from_path(path)?.site);
        }
        validate(
            &raw,
            path.parent().unwrap_or(Path::new(".")),
            path,
            &mut Vec::new(),
        )
    }

    /// The request for this site's transfer functions at its [`Self::section_points`] (the
    /// distinct `(x, depth)` of its receivers) on the frequencies `omegas` (usually
    /// [`Self::transfer_omegas`]) with the grid parameters `grid` (usually
    /// [`crate::prediction::site_grid_params`]).
    pub fn transfer_request<'a>(
        &'a self,
        omegas: &'a [f64],
        grid: TransferGridParams,
    ) -> TransferRequest<'a> {
        TransferRequest {
            soil: SiteSoil::Profile(&self.soil),
            road: &self.road,
            x_source_m: self.x_source_m,
            receivers: &self.section_points,
            omegas,
            grid,
        }
    }

    /// The `k_y` step of the transfer functions [rad/m]: `2π / D` for a given image distance
    /// `D`, else `2π df / v` for the vehicle speed `speed_m_s` (the step of the wavenumbers
    /// `(ω − ω̃)/v` of eq. 2.44, the report's choice).
    pub fn ky_step_rad_m(&self, speed_m_s: f64) -> f64 {
        match self.image_distance_m {
            Some(d) => 2.0 * std::f64::consts::PI / d,
            None => 2.0 * std::f64::consts::PI * self.grid.df_hz() / speed_m_s,
        }
    }

    /// The frequencies of the transfer functions: the grid's one-sided `ω_m`, `m = 1 … N/2`
    /// (ω = 0 is not computed) [rad/s].
    pub fn transfer_omegas(&self) -> Vec<f64> {
        self.grid.omegas()[1..].to_vec()
    }

    /// The receivers as lines across the road: indices into [`Self::receivers`] grouped by
    /// equal `y` and depth, in first-appearance order, each sorted by `x` — what a curve of a
    /// quantity against the distance may join (joining depths or positions along the road
    /// would draw a profile that is none). Of a grid only its `y` line nearest the load
    /// (`y = 0`; the first of a tie) is taken: a map shows the rest.
    pub fn receiver_lines(&self) -> Vec<Vec<usize>> {
        let in_grid = |i: usize| {
            self.receiver_grid
                .as_ref()
                .is_some_and(|g| (g.first..g.first + g.len()).contains(&i))
        };
        let mut chosen: Vec<usize> = (0..self.receivers.len()).filter(|&i| !in_grid(i)).collect();
        if let Some(g) = &self.receiver_grid {
            let nearest = (0..g.y_m.len())
                .min_by(|&a, &b| g.y_m[a].abs().total_cmp(&g.y_m[b].abs()))
                .unwrap_or(0);
            chosen.extend((0..g.x_m.len()).map(|i| g.index(i, nearest)));
        }
        let mut lines: Vec<Vec<usize>> = Vec::new();
        for i in chosen {
            let r = &self.receivers[i];
            let on_line = |line: &&mut Vec<usize>| {
                let q = &self.receivers[line[0]];
                q.y_m == r.y_m && q.depth_m == r.depth_m
            };
            match lines.iter_mut().find(on_line) {
                Some(line) => line.push(i),
                None => lines.push(vec![i]),
            }
        }
        for line in &mut lines {
            line.sort_by(|&a, &b| self.receivers[a].x_m.total_cmp(&self.receivers[b].x_m));
        }
        lines
    }
}

/// The distinct `(x, depth)` of `receivers` ([`Receiver::same_section_point`]) in the order
/// they first appear, each with `y = 0`: the transfer functions of a site depend on these
/// only (the road is invariant along `y`).
pub fn section_points(receivers: &[Receiver]) -> Vec<Receiver> {
    let mut out: Vec<Receiver> = Vec::new();
    for r in receivers {
        if !out.iter().any(|p| p.same_section_point(r)) {
            out.push(Receiver::new(r.x_m, 0.0, r.depth_m));
        }
    }
    out
}

/// The members of `[soil] ensemble`: the files listed (relative to `base_dir`), or every
/// `*.toml` of the folder in name order, each read as a `[soil]` file and added to `inputs`.
fn ensemble_members(
    ensemble: &RawSoilEnsemble,
    base_dir: &Path,
    file: &Path,
    inputs: &mut Vec<InputFile>,
) -> Result<Vec<SoilMember>, ScenarioError> {
    let error = |kind| ScenarioError::new(file, kind);
    let listed: Vec<(String, PathBuf, f64)> = match ensemble {
        RawSoilEnsemble::Folder(folder) => {
            let dir = base_dir.join(folder);
            let entries = std::fs::read_dir(&dir).map_err(|cause| {
                error(ScenarioErrorKind::EnsembleFolder {
                    folder: dir.clone(),
                    cause: cause.to_string(),
                })
            })?;
            let mut files: Vec<PathBuf> = entries
                .filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|p| p.is_file() && p.extension().is_some_and(|x| x == "toml"))
                .collect();
            files.sort();
            if files.is_empty() {
                return Err(error(ScenarioErrorKind::EnsembleFolder {
                    folder: dir,
                    cause: "it holds no *.toml file".into(),
                }));
            }
            files
                .into_iter()
                .enumerate()
                .map(|(i, p)| (format!("soil.ensemble[{i}]"), p, 1.0))
                .collect()
        }
        RawSoilEnsemble::Files(list) => {
            let mut out = Vec::new();
            for (i, f) in list.iter().enumerate() {
                let weight = f.weight.unwrap_or(1.0);
                if !(weight.is_finite() && weight > 0.0) {
                    return Err(error(ScenarioErrorKind::SoilUncertainty(
                        UncertaintyError::BadValue {
                            key: format!("soil.ensemble[{i}].weight"),
                            value: weight,
                            allowed: "finite and > 0",
                        },
                    )));
                }
                out.push((
                    format!("soil.ensemble[{i}]"),
                    base_dir.join(&f.file),
                    weight,
                ));
            }
            out
        }
    };
    if !(2..=crate::soil::uncertainty::MAX_MEMBERS).contains(&listed.len()) {
        return Err(error(ScenarioErrorKind::EnsembleSize {
            count: listed.len(),
        }));
    }
    listed
        .into_iter()
        .map(|(key, path, weight)| {
            let member_error = |cause: ScenarioError| {
                error(ScenarioErrorKind::EnsembleFile {
                    key: key.clone(),
                    cause: Box::new(cause),
                })
            };
            let bytes = read(&path).map_err(member_error)?;
            let raw: RawSoil =
                super::read_table_bytes(&bytes, &path, "soil").map_err(member_error)?;
            let soil = SoilProfile::try_from(raw)
                .map_err(|c| member_error(ScenarioError::new(&path, ScenarioErrorKind::Soil(c))))?;
            inputs.push(InputFile::of_bytes(&key, &path, &bytes));
            Ok(SoilMember {
                label: path
                    .file_name()
                    .map_or(key.clone(), |n| n.to_string_lossy().into_owned()),
                weight,
                soil,
            })
        })
        .collect()
}

/// The nominal soil and its uncertainty of the `[soil]` table `raw_soil`.
fn soil_and_uncertainty(
    raw_soil: RawSoil,
    base_dir: &Path,
    file: &Path,
    inputs: &mut Vec<InputFile>,
) -> Result<(SoilProfile, Option<SoilUncertainty>), ScenarioError> {
    let error = |kind| ScenarioError::new(file, kind);
    let uncertain = |e| error(ScenarioErrorKind::SoilUncertainty(e));
    match (&raw_soil.ensemble, &raw_soil.uncertainty) {
        (Some(_), Some(_)) => Err(uncertain(UncertaintyError::Both)),
        (Some(ensemble), None) => {
            let members = ensemble_members(ensemble, base_dir, file, inputs)?;
            let soil = if raw_soil.has_no_profile() {
                members[0].soil.clone()
            } else {
                SoilProfile::try_from(raw_soil.clone())
                    .map_err(|c| error(ScenarioErrorKind::Soil(c)))?
            };
            let source = UncertaintySource::Ensemble;
            Ok((soil, Some(SoilUncertainty { source, members })))
        }
        (None, parametric) => {
            let soil = SoilProfile::try_from(raw_soil.clone())
                .map_err(|c| error(ScenarioErrorKind::Soil(c)))?;
            let uncertainty = match parametric {
                None => None,
                Some(p) => Some(SoilUncertainty {
                    members: p.sample(&soil).map_err(uncertain)?,
                    source: UncertaintySource::Parametric(p.clone()),
                }),
            };
            Ok((soil, uncertainty))
        }
    }
}

/// Validates the site tables of `raw` (read from `file`; files it references are resolved
/// against `base_dir` and added to `inputs`).
pub(super) fn validate(
    raw: &RawScenario,
    base_dir: &Path,
    file: &Path,
    inputs: &mut Vec<InputFile>,
) -> Result<SiteScenario, ScenarioError> {
    let error = |kind| ScenarioError::new(file, kind);
    let missing = |table| error(ScenarioErrorKind::MissingTable { table });
    let raw_soil = raw.soil.clone().ok_or_else(|| missing("soil"))?;
    let default_trrl = TrrlSoil::MEDIUM_STIFF_SAND;
    let trrl_soil = TrrlSoil::new(
        raw_soil.trrl_s.unwrap_or(default_trrl.s),
        raw_soil.trrl_n.unwrap_or(default_trrl.n),
    )
    .map_err(|c| error(ScenarioErrorKind::Trrl(c)))?;
    let (soil, soil_uncertainty) = soil_and_uncertainty(raw_soil, base_dir, file, inputs)?;
    let road = RoadSection::try_from(raw.road.clone().ok_or_else(|| missing("road"))?)
        .map_err(|c| error(ScenarioErrorKind::Road(c)))?;
    let (receivers, receiver_grid) = raw
        .receivers
        .as_ref()
        .ok_or_else(|| missing("receivers"))?
        .receivers_and_grid()
        .map_err(|c| error(ScenarioErrorKind::Receivers(c)))?;
    let vehicle = raw.vehicle.clone().unwrap_or_default();
    let bad = |key, value: f64, allowed| {
        error(ScenarioErrorKind::VehicleKey {
            key,
            value: value.to_string(),
            allowed,
        })
    };
    let given = vehicle
        .speed_m_s_given()
        .map_err(|c| error(ScenarioErrorKind::Vehicle(c.with_key_prefix("vehicle."))))?;
    let speed_m_s = match given {
        Some(s) if !(s.is_finite() && s > 0.0) => return Err(bad("speed_m_s", s, "a number > 0")),
        other => other,
    };
    let lateral_position_m = match vehicle.lateral_position_m {
        Some(x) if !x.is_finite() => return Err(bad("lateral_position_m", x, "a finite number")),
        other => other,
    };
    let computation = raw.computation.unwrap_or_default();
    let grid = computation.validated_grid(file)?;
    let image_distance_m = match computation.image_distance_m {
        None => None,
        Some(d) if d.is_finite() && d > 0.0 => Some(d),
        Some(value) => return Err(error(ScenarioErrorKind::ImageDistance { value })),
    };
    Ok(SiteScenario {
        soil,
        soil_uncertainty,
        road,
        section_points: section_points(&receivers),
        receivers,
        receiver_grid,
        x_source_m: lateral_position_m.unwrap_or(0.0),
        speed_m_s,
        grid,
        image_distance_m,
        trrl_soil,
        file: file.to_path_buf(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Debug, Deserialize)]
    struct Doc {
        receivers: RawReceivers,
    }

    #[test]
    fn points_then_line_in_order_with_defaults() {
        let doc: Doc = toml::from_str(
            "[receivers]\npoints = [ { x_m = 8.0 }, { x_m = 16.0, y_m = 2.0, depth_m = 1.0 } ]\nline = { x_from_m = 4.0, x_to_m = 12.0, x_step_m = 4.0, y_m = 1.0 }\n",
        )
        .unwrap();
        let r = doc.receivers.receivers().unwrap();
        let x: Vec<f64> = r.iter().map(|p| p.x_m).collect();
        assert_eq!(x, vec![8.0, 16.0, 4.0, 8.0, 12.0]);
        assert_eq!((r[1].y_m, r[1].depth_m), (2.0, 1.0));
        assert_eq!((r[0].y_m, r[0].depth_m), (0.0, 0.0));
    }

    /// The issue's cases: `8 … 40` by 8 from 0 stops at 38 silently; two identical points
    /// give two columns of the same name.
    #[test]
    fn line_stop_off_the_step_and_duplicates_are_errors() {
        let doc: Doc = toml::from_str(
            "[receivers]\nline = { x_from_m = 6.0, x_to_m = 40.0, x_step_m = 8.0 }\n",
        )
        .unwrap();
        match doc.receivers.receivers() {
            Err(ReceiverError::LineStopOffStep { last_m, next_m, .. }) => {
                assert_eq!((last_m, next_m), (38.0, 46.0));
            }
            other => panic!("{other:?}"),
        }
        // A decimal step that lands on the stop up to rounding is accepted: 0.1 × 3 ≠ 0.3.
        let doc: Doc = toml::from_str(
            "[receivers]\nline = { x_from_m = 8.0, x_to_m = 8.3, x_step_m = 0.1 }\n",
        )
        .unwrap();
        assert_eq!(doc.receivers.receivers().unwrap().len(), 4);
        let doc: Doc = toml::from_str(
            "[receivers]\npoints = [ { x_m = 8.0 }, { x_m = 16.0 }, { x_m = 8.0, y_m = 0.0 } ]\n",
        )
        .unwrap();
        assert_eq!(
            doc.receivers.receivers().map(|_| ()),
            Err(ReceiverError::Duplicate {
                first: 0,
                second: 2,
                x_m: 8.0,
                y_m: 0.0,
                depth_m: 0.0
            })
        );
        let e = toml::from_str::<Doc>("[receivers]\nline = \"8:40:8\"\n")
            .unwrap_err()
            .to_string();
        assert!(!e.contains("RawLine") && e.contains("a line table"), "{e}");
    }

    #[test]
    fn bad_receivers_name_the_key() {
        let doc: Doc = toml::from_str(
            "[receivers]\nline = { x_from_m = 4.0, x_to_m = 12.0, x_step_m = 0.0 }\n",
        )
        .unwrap();
        assert_eq!(
            doc.receivers.receivers().unwrap_err().to_string(),
            "receivers.line.x_step_m = 0: must be finite and > 0"
        );
        let doc: Doc =
            toml::from_str("[receivers]\npoints = [ { x_m = 8.0, depth_m = -1 } ]\n").unwrap();
        assert!(doc
            .receivers
            .receivers()
            .unwrap_err()
            .to_string()
            .starts_with("receivers.points[0].depth_m = -1"));
        assert_eq!(
            RawReceivers::default().receivers(),
            Err(ReceiverError::Empty)
        );
        assert!(toml::from_str::<Doc>("[receivers]\npoint = []\n")
            .unwrap_err()
            .to_string()
            .contains("unknown field `point`"));
    }
}
