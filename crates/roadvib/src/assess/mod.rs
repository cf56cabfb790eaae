//! Verdicts of the vibration standards on velocity records: whether a passage (a prediction or
//! a measured record) is acceptable next to a building, against the criteria a country uses.
//!
//! One file per standard, each holding its quantity, its limit table with provenance and its
//! decision procedure; [`weighting`] holds the frequency weightings they share:
//!
//! | standard | file | quantity | decides |
//! |---|---|---|---|
//! | DIN 4150-3:2016 (structures) | [`din4150_3`] | PPV per component at its dominant frequency | pass / fail |
//! | DIN 4150-2:1999 (people) | [`din4150_2`] | `KB_F,max`, `KB_FTr` | pass / fail / assess further |
//! | SBR guideline A (damage) | [`sbr`] | PPV per component | pass / fail |
//! | SBR guideline B (nuisance) | [`sbr`] | `V_eff,max`, `V_per` | pass / fail |
//! | NS 8176:2017 | [`ns8176`] | `v_w,95` | class A–D, pass / fail against a required class |
//! | FTA manual 2018 | [`fta`] | `L_v` \[VdB\], overall and per band | pass / fail |
//! | BS 6472-1:2008 | [`bs6472`] | VDV day / night | a band of adverse comment |
//!
//! # Inputs
//!
//! [`assess`] takes an [`AssessmentRequest`] (validated from the scenario's `[assessment]`
//! table, [`raw::RawAssessment`]) and, per receiver, one or more passage records: the three
//! velocity components `[v_x, v_y, v_z]` \[m/s\] on one [`TimeGrid`](crate::fourier::TimeGrid)
//! with, optionally, how often that passage occurs by day and by night. Predictions and
//! measured records go through the same code; peaks are the band-limited oversampled peaks of
//! the prediction ([`ppv()`](crate::response::ppv()) with
//! [`PPV_OVERSAMPLING`](crate::prediction::PPV_OVERSAMPLING)).
//!
//! # Free-field values
//!
//! A prediction is a free-field velocity. The standards' limits apply at a foundation, on a
//! floor or in a room; the transfer from the free field into the building is not modelled here.
//! Every result says so in its note, and a user who knows a free-field-to-building factor for a
//! standard can give it ([`BuildingFactors`]): the quantity, linear in the velocity, is scaled by
//! it (`L_v` is raised by `20 log10(factor)`).
//!
//! # Output
//!
//! Per receiver a list of [`AssessmentResult`]s, serialisable (`serde::Serialize`) to the
//! `assessment.json` contract of the issue:
//! `{"receivers": [{"x_m", "y_m", "depth_m", "results": [{"standard", "quantity", "component",
//! "value", "unit", "limits", "limit", "verdict", "band", "margin", "note"}]}]}` with
//! [`AssessmentReport`]. A missing input that a standard needs gives
//! [`Verdict::AssessFurther`] with a note that names it, never a default guessed in its place.
//!
//! A value exactly at a limit passes: the standards require that a limit is not exceeded.

pub mod bs6472;
pub mod din4150_2;
pub mod din4150_3;
pub mod fta;
pub mod ns8176;
pub mod of_prediction;
pub mod raw;
pub mod records;
pub mod sbr;
pub mod setback;
pub mod weighting;

pub mod analysis;

pub use analysis::{Needs, PassageAnalysis};
pub use raw::{
    AreaClass, BuildingCategory, BuildingFunction, Duration, FtaDetailedCriterion, LandUse,
    Ns8176Class, Period, RawAssessment, SbrVibrationType, Standard,
};

use crate::fourier::Signal;
use crate::geometry::Receiver;
use crate::response::ResponseError;
use rayon::prelude::*;
use serde::Serialize;
use std::collections::BTreeMap;

/// Millimetres per metre: the standards' limits are in mm/s.
pub const MM_PER_M: f64 = 1000.0;

/// The note every result carries about the free field.
pub const FREE_FIELD_NOTE: &str =
    "free-field value: foundation, floor and room values need a building transfer not modelled here";

/// The outcome of a decision procedure.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Verdict {
    /// The limit is not exceeded.
    Pass,
    /// The limit is exceeded.
    Fail,
    /// The procedure needs more than the record gives: an input that is missing, a second
    /// quantity, or a graded standard that sets no pass/fail (the note says which).
    AssessFurther,
}

/// The graded outcome of standards that classify rather than pass or fail.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Band {
    /// BS 6472-1:2008 table 1: below the lowest range, adverse comment is not expected.
    AdverseCommentNotExpected,
    /// BS 6472-1:2008 table 1: low probability of adverse comment.
    LowProbabilityOfAdverseComment,
    /// BS 6472-1:2008 table 1: adverse comment possible.
    AdverseCommentPossible,
    /// BS 6472-1:2008 table 1: adverse comment probable.
    AdverseCommentProbable,
    /// BS 6472-1:2008 table 1: above the highest range, adverse comment very likely.
    AdverseCommentVeryLikely,
    /// NS 8176:2017 vibration class A.
    ClassA,
    /// NS 8176:2017 vibration class B.
    ClassB,
    /// NS 8176:2017 vibration class C.
    ClassC,
    /// NS 8176:2017 vibration class D.
    ClassD,
    /// NS 8176:2017: above the class D limit.
    WorseThanClassD,
}

/// The quantity a result evaluates.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Quantity {
    /// Peak particle velocity (band-limited peak of `|v_i(t)|`).
    Ppv,
    /// DIN 4150-2 maximum weighted vibration strength `KB_F,max`.
    KbFMax,
    /// DIN 4150-2 rating vibration strength `KB_FTr` of an assessment period.
    KbFTr,
    /// SBR-B maximum effective vibration strength `V_eff,max`.
    VEffMax,
    /// SBR-B vibration strength over the assessment period `V_per`.
    VPer,
    /// NS 8176 statistical maximum weighted velocity `v_w,95`.
    VW95,
    /// FTA vibration velocity level `L_v` of the whole record.
    Lv,
    /// FTA vibration velocity level of the one-third-octave band that comes closest to its
    /// criterion.
    LvBand,
    /// BS 6472-1 vibration dose value of an assessment period.
    Vdv,
}

/// The unit of a result's value and limits.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub enum Unit {
    /// Millimetres per second.
    #[serde(rename = "mm/s")]
    MillimetrePerSecond,
    /// Dimensionless (DIN 4150-2 `KB`, SBR-B `V`: numerically the weighted velocity in mm/s).
    #[serde(rename = "1")]
    Dimensionless,
    /// Decibels re 1 µin/s (FTA).
    #[serde(rename = "VdB")]
    VelocityDecibel,
    /// m/s^1.75 (vibration dose value).
    #[serde(rename = "m/s^1.75")]
    MetrePerSecondPow175,
}

/// Which velocity component a result is for.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum ResultComponent {
    /// Horizontal, across the road.
    X,
    /// Horizontal, along the road.
    Y,
    /// Vertical.
    Z,
    /// The larger of the two horizontal components.
    MaxXy,
    /// The largest of the three components (the note names it).
    MaxXyz,
}

/// One threshold of a decision procedure, in the result's unit.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Threshold {
    /// The standard's name for it (`A_u`, `guide value at 12.5 Hz`, …).
    pub name: String,
    /// Its value.
    pub value: f64,
}

impl Threshold {
    /// A named threshold.
    pub fn new(name: impl Into<String>, value: f64) -> Self {
        Self {
            name: name.into(),
            value,
        }
    }
}

/// One verdict of one standard on one quantity.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AssessmentResult {
    /// The standard.
    pub standard: Standard,
    /// The quantity evaluated.
    pub quantity: Quantity,
    /// The component it is evaluated on.
    pub component: ResultComponent,
    /// Its value, in `unit`.
    pub value: f64,
    /// The unit of `value`, `limits` and `limit`.
    pub unit: Unit,
    /// Every threshold the procedure used for this quantity.
    pub limits: Vec<Threshold>,
    /// The threshold that decided, if one did.
    pub limit: Option<f64>,
    /// The verdict.
    pub verdict: Verdict,
    /// The band, for graded standards.
    pub band: Option<Band>,
    /// `value / limit`, when a limit decided.
    pub margin: Option<f64>,
    /// How the verdict came about, what is missing, and the free-field caveat.
    pub note: String,
}

impl AssessmentResult {
    /// A result whose `margin` follows from `value` and `limit`.
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn new(
        standard: Standard,
        quantity: Quantity,
        component: ResultComponent,
        value: f64,
        unit: Unit,
        limits: Vec<Threshold>,
        limit: Option<f64>,
        verdict: Verdict,
        note: String,
    ) -> Self {
        Self {
            standard,
            quantity,
            component,
            value,
            unit,
            limits,
            limit,
            verdict,
            band: None,
            margin: limit.filter(|l| *l > 0.0).map(|l| value / l),
            note,
        }
    }
}

/// Pass when `value <= limit` (a limit that is not exceeded is kept), fail above.
pub fn verdict_at_most(value: f64, limit: f64) -> Verdict {
    if value <= limit {
        Verdict::Pass
    } else {
        Verdict::Fail
    }
}

/// How many times a passage occurs in each assessment period of a day.
///
/// Each standard reads "day" and "night" as its own periods (DIN 4150-2: 06–22 h and 22–06 h;
/// SBR-B: 07–23 h "day and evening" and 23–07 h; BS 6472-1: 07–23 h and 23–07 h).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PassageCounts {
    /// Passages in the day period (`None`: not known).
    pub day: Option<f64>,
    /// Passages in the night period (`None`: not known).
    pub night: Option<f64>,
}

impl PassageCounts {
    /// The count of `period`.
    pub fn of(&self, period: Period) -> Option<f64> {
        match period {
            Period::Day => self.day,
            Period::Night => self.night,
        }
    }
}

/// One passage at a receiver: the velocity record and how often it occurs.
#[derive(Debug, Clone, PartialEq)]
pub struct PassageRecord {
    /// `[v_x, v_y, v_z]` \[m/s\] on one grid.
    pub velocity: [Signal; 3],
    /// Occurrences per period; `None` takes the request's counts when the receiver has this
    /// passage only.
    pub counts: Option<PassageCounts>,
    /// The PPV of `velocity` when it is already known (a prediction's, computed as the
    /// analysis would: [`crate::response::ppv()`] with [`crate::prediction::PPV_OVERSAMPLING`]);
    /// `None`: computed by the assessment.
    pub ppv: Option<crate::response::PpvSummary>,
}

/// The passages recorded or predicted at one receiver.
#[derive(Debug, Clone, PartialEq)]
pub struct ReceiverRecord {
    /// Where the receiver is.
    pub position: Receiver,
    /// Its passages (one for a single vehicle; one per vehicle and speed for a fleet).
    pub passages: Vec<PassageRecord>,
}

impl ReceiverRecord {
    /// One passage whose counts come from the request.
    pub fn single(position: Receiver, velocity: [Signal; 3]) -> Self {
        Self {
            position,
            passages: vec![PassageRecord {
                velocity,
                counts: None,
                ppv: None,
            }],
        }
    }
}

/// Free-field-to-building factors a user knows, by standard.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct BuildingFactors {
    /// Factor on the free-field quantity per standard (DIN 4150-3: to the foundation).
    pub per_standard: BTreeMap<Standard, f64>,
    /// DIN 4150-3: free field to the top floor (horizontal).
    pub din4150_3_top_floor: Option<f64>,
    /// DIN 4150-3: free field to the floor slabs (vertical).
    pub din4150_3_floor: Option<f64>,
}

impl BuildingFactors {
    /// The factor of `standard`, if given.
    pub fn of(&self, standard: Standard) -> Option<f64> {
        self.per_standard.get(&standard).copied()
    }
}

/// The validated `[assessment]` table: which standards and what each needs to know.
#[derive(Debug, Clone, PartialEq)]
pub struct AssessmentRequest {
    /// The standards to apply, in output order.
    pub standards: Vec<Standard>,
    /// DIN 4150-3 building line / SBR-A building category.
    pub building: Option<BuildingCategory>,
    /// DIN 4150-3: short-term or long-term vibration.
    pub duration: Option<Duration>,
    /// SBR-A vibration type.
    pub sbr_vibration_type: Option<SbrVibrationType>,
    /// DIN 4150-2 area class of table 1.
    pub area: Option<AreaClass>,
    /// SBR-B building function.
    pub building_function: Option<BuildingFunction>,
    /// FTA land-use category.
    pub land_use: Option<LandUse>,
    /// FTA detailed-analysis criterion for the one-third-octave bands.
    pub fta_detailed_criterion: Option<FtaDetailedCriterion>,
    /// NS 8176: the class the building must meet.
    pub ns8176_required_class: Option<Ns8176Class>,
    /// Passages per period when a receiver's single passage carries no counts.
    pub passages: PassageCounts,
    /// The assessment periods to evaluate.
    pub periods: Vec<Period>,
    /// Free-field-to-building factors.
    pub factors: BuildingFactors,
}

impl AssessmentRequest {
    /// A request for `standards` with nothing else known: both periods, no counts, no factors.
    pub fn new(standards: Vec<Standard>) -> Self {
        Self {
            standards,
            building: None,
            duration: None,
            sbr_vibration_type: None,
            area: None,
            building_function: None,
            land_use: None,
            fta_detailed_criterion: None,
            ns8176_required_class: None,
            passages: PassageCounts::default(),
            periods: vec![Period::Day, Period::Night],
            factors: BuildingFactors::default(),
        }
    }
}

/// The verdicts at one receiver.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ReceiverAssessment {
    /// Distance from the road axis \[m\].
    pub x_m: f64,
    /// Position along the road \[m\].
    pub y_m: f64,
    /// Depth \[m\].
    pub depth_m: f64,
    /// The results, standard by standard in the request's order.
    pub results: Vec<AssessmentResult>,
}

/// The `assessment.json` document: `{"note", "receivers": [...], "setback_m": [...]}`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AssessmentReport {
    /// [`FREE_FIELD_NOTE`]: predictions are free-field values.
    pub note: &'static str,
    /// One entry per receiver, in the order of the records.
    pub receivers: Vec<ReceiverAssessment>,
    /// Set-back distances per criterion and grid line ([`setback`]; empty without a grid).
    pub setback_m: Vec<setback::Setback>,
}

/// Errors of the assessment.
#[derive(Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum AssessError {
    /// `[assessment]` lists no standard.
    #[error("assessment.standards is empty: list one or more of din4150-3, din4150-2, sbr-a, sbr-b, ns8176, fta, bs6472")]
    NoStandards,
    /// A standard is listed twice.
    #[error("assessment.standards lists {standard:?} twice")]
    DuplicateStandard {
        /// The repeated standard.
        standard: Standard,
    },
    /// `[assessment]` lists no period.
    #[error("assessment.periods is empty: list day, night or both")]
    NoPeriods,
    /// A passage count is negative or not finite.
    #[error("assessment.{key}: {value} passages must be finite and >= 0")]
    BadCount {
        /// The key at fault.
        key: String,
        /// Its value.
        value: f64,
    },
    /// A free-field-to-building factor is not finite and positive.
    #[error("assessment.{key}: factor {value} must be finite and > 0")]
    BadFactor {
        /// The key at fault.
        key: String,
        /// Its value.
        value: f64,
    },
    /// A receiver has no passage record.
    #[error("receiver {receiver} has no passage record")]
    NoPassages {
        /// Receiver index.
        receiver: usize,
    },
    /// A record could not be post-processed.
    #[error("receiver {receiver}, passage {passage}: {source}")]
    Record {
        /// Receiver index.
        receiver: usize,
        /// Passage index.
        passage: usize,
        /// What failed.
        source: ResponseError,
    },
}

/// What every standard sees of one receiver: its passages analysed once.
#[derive(Debug, Clone)]
pub struct ReceiverContext<'a> {
    /// The request.
    pub request: &'a AssessmentRequest,
    /// The analysed passages with their counts resolved (`None`: not known).
    pub passages: Vec<(PassageAnalysis, Option<PassageCounts>)>,
}

/// The `(component, value)` with the largest value; z (2) with 0 when there is none, and the
/// earlier on a tie.
pub fn largest_of(values: impl IntoIterator<Item = (usize, f64)>) -> (usize, f64) {
    values
        .into_iter()
        .fold((2, 0.0), |best, x| if x.1 > best.1 { x } else { best })
}

impl ReceiverContext<'_> {
    /// The free-field note plus the factor applied, if any.
    pub fn factor_note(&self, standard: Standard) -> (f64, String) {
        match self.request.factors.of(standard) {
            Some(f) => (
                f,
                format!("{FREE_FIELD_NOTE}; scaled by the given free-field-to-building factor {f}"),
            ),
            None => (1.0, FREE_FIELD_NOTE.to_string()),
        }
    }

    /// Per passage, the component with the largest KB-weighted `KB_F,max` and that maximum
    /// scaled by `factor`, in mm/s (DIN 4150-2 KB_FTi, SBR B V_eff,max per passage).
    pub fn kb_f_max_per_passage_mm_s(&self, factor: f64) -> Vec<(usize, f64)> {
        self.passages
            .iter()
            .map(|(p, _)| {
                let (i, v) = PassageAnalysis::largest(&p.kb_f_max_m_s);
                (i, v * factor * MM_PER_M)
            })
            .collect()
    }

    /// The passages' counts in `period`, or `None` when any is unknown.
    pub fn counts(&self, period: Period) -> Option<Vec<f64>> {
        self.passages
            .iter()
            .map(|(_, c)| c.and_then(|c| c.of(period)))
            .collect()
    }
}

/// The verdicts of `request`'s standards on each receiver's passages.
///
/// Errors when a receiver has no passage or a record is unusable (grids of the components
/// differ, a sample is not finite).
///
/// # Example
///
/// ```
/// use roadvib::assess::{assess, AssessmentRequest, ReceiverRecord, Standard, Verdict};
/// use roadvib::Receiver;
/// use roadvib::fourier::{Signal, TimeGrid};
///
/// let grid = TimeGrid::centred(2048, 0.01)?;
/// let burst = |t: f64| 1e-3 * (-(t / 0.1).powi(2)).exp() * (2.0 * std::f64::consts::PI * 12.0 * t).cos();
/// let z = Signal { grid, values: grid.times_s().into_iter().map(burst).collect() };
/// let zero = Signal { grid, values: vec![0.0; grid.n] };
/// let position = Receiver::new(8.0, 0.0, 0.0);
/// let mut request = AssessmentRequest::new(vec![Standard::Din4150_3]);
/// request.building = Some(roadvib::assess::BuildingCategory::Residential);
/// request.duration = Some(roadvib::assess::Duration::ShortTerm);
/// let out = assess(&request, &[ReceiverRecord::single(position, [zero.clone(), zero, z])])?;
/// let vertical = &out[0].results[2]; // x, y, z at the foundation
/// assert_eq!(vertical.verdict, Verdict::Pass); // 1 mm/s against 5.6 mm/s at 12 Hz
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn assess(
    request: &AssessmentRequest,
    records: &[ReceiverRecord],
) -> Result<Vec<ReceiverAssessment>, AssessError> {
    // In parallel (a map assesses hundreds of points); the first failing receiver in order is
    // the one reported, as in a serial loop.
    let results: Vec<Result<ReceiverAssessment, AssessError>> = records
        .par_iter()
        .enumerate()
        .map(|(receiver, record)| {
            assess_receiver(request, receiver, record, analysis::Needs::of(request))
        })
        .collect();
    results.into_iter().collect()
}

/// [`assess`] wrapped as the `assessment.json` document.
pub fn assess_report(
    request: &AssessmentRequest,
    records: &[ReceiverRecord],
) -> Result<AssessmentReport, AssessError> {
    Ok(AssessmentReport {
        note: FREE_FIELD_NOTE,
        receivers: assess(request, records)?,
        setback_m: Vec::new(),
    })
}

/// Analyse a receiver's passages and resolve their counts.
fn receiver_context<'a>(
    request: &'a AssessmentRequest,
    receiver: usize,
    record: &ReceiverRecord,
    needs: analysis::Needs,
) -> Result<ReceiverContext<'a>, AssessError> {
    if record.passages.is_empty() {
        return Err(AssessError::NoPassages { receiver });
    }
    let single = record.passages.len() == 1;
    let mut passages = Vec::with_capacity(record.passages.len());
    for (passage, p) in record.passages.iter().enumerate() {
        let analysis =
            PassageAnalysis::analyse(&p.velocity, p.ppv.as_ref(), needs).map_err(|source| {
                AssessError::Record {
                    receiver,
                    passage,
                    source,
                }
            })?;
        let counts = match p.counts {
            Some(c) => Some(c),
            None if single => Some(request.passages),
            None => None,
        };
        passages.push((analysis, counts));
    }
    Ok(ReceiverContext { request, passages })
}

/// The verdicts of `request`'s standards on one receiver, its passages analysed for `needs`
/// (at least [`analysis::Needs::of`] the request).
fn assess_receiver(
    request: &AssessmentRequest,
    receiver: usize,
    record: &ReceiverRecord,
    needs: analysis::Needs,
) -> Result<ReceiverAssessment, AssessError> {
    let context = receiver_context(request, receiver, record, needs)?;
    let mut results = Vec::new();
    for standard in &request.standards {
        let first = results.len();
        results.extend(match standard {
            Standard::Din4150_3 => din4150_3::assess(&context),
            Standard::Din4150_2 => din4150_2::assess(&context),
            Standard::SbrA => sbr::assess_part_a(&context),
            Standard::SbrB => sbr::assess_part_b(&context),
            Standard::Ns8176 => ns8176::assess(&context),
            Standard::Fta => fta::assess(&context),
            Standard::Bs6472 => bs6472::assess(&context),
        });
        for r in &mut results[first..] {
            r.note = format!("{}; {}", r.note, provenance(*standard));
        }
    }
    Ok(ReceiverAssessment {
        x_m: record.position.x_m,
        y_m: record.position.y_m,
        depth_m: record.position.depth_m,
        results,
    })
}

/// Where a standard's numbers come from and which of them could not be confirmed against a
/// public source: appended to every result's note (the module docs of the standards give the
/// sources).
pub fn provenance(standard: Standard) -> &'static str {
    match standard {
        Standard::Din4150_3 => "values: table 1 as reproduced in secondary sources (floor slabs 20 mm/s in an instrument manual); the 2016 text and the long-term values are unconfirmed",
        Standard::Din4150_2 => "values: table 1 as an instrument maker's summary lists them; road traffic without rest-period weighting (6.5.2, T_e2 = 0, per the HLNUG summary)",
        Standard::SbrA => "values: the DIN 4150-3 curves the guideline builds on; SBR A's own table is unconfirmed",
        Standard::SbrB => "values: table 1 as reproduced by Dutch consultants; unconfirmed against the guideline's text",
        Standard::Ns8176 => "values: the class limits and the minimum of 15 passages are unconfirmed against NS 8176:2017 (only the four classes A-D and class C's role are)",
        Standard::Fta => "values: frequent and infrequent criteria as in the manual's published table; the occasional-events column (30-70 per day) is unconfirmed",
        Standard::Bs6472 => "values: table 1 (residential buildings) as reproduced in secondary sources",
    }
}

/// The two-threshold procedure shared by DIN 4150-2 (`A_u`, `A_o`, `A_r`, §6.3) and SBR-B
/// (`A1`, `A2`, `A3`): the maximum passes at or below the lower threshold, fails above the upper
/// one; in between the rating quantity decides against the third threshold.
///
/// Returns the result on the maximum and, when it lies between the thresholds, the result on
/// the rating quantity (`None` as rating value: not computable, the note says why).
#[allow(clippy::too_many_arguments)]
pub(crate) fn two_tier(
    standard: Standard,
    (max_quantity, rating_quantity): (Quantity, Quantity),
    component: ResultComponent,
    max_value: f64,
    rating: Result<f64, String>,
    (lower_name, lower): (&str, f64),
    (upper_name, upper): (&str, f64),
    (rating_name, rating_limit): (&str, f64),
    note: &str,
) -> Vec<AssessmentResult> {
    let limits = vec![
        Threshold::new(lower_name, lower),
        Threshold::new(upper_name, upper),
        Threshold::new(rating_name, rating_limit),
    ];
    let unit = Unit::Dimensionless;
    if max_value <= lower {
        return vec![AssessmentResult::new(
            standard,
            max_quantity,
            component,
            max_value,
            unit,
            limits,
            Some(lower),
            Verdict::Pass,
            format!("at or below {lower_name}; {note}"),
        )];
    }
    if max_value > upper {
        return vec![AssessmentResult::new(
            standard,
            max_quantity,
            component,
            max_value,
            unit,
            limits,
            Some(upper),
            Verdict::Fail,
            format!("above {upper_name}; {note}"),
        )];
    }
    let first = AssessmentResult::new(
        standard,
        max_quantity,
        component,
        max_value,
        unit,
        limits.clone(),
        Some(upper),
        Verdict::AssessFurther,
        format!("between {lower_name} and {upper_name}: the rating value against {rating_name} decides; {note}"),
    );
    let second = match rating {
        Ok(value) => AssessmentResult::new(
            standard,
            rating_quantity,
            component,
            value,
            unit,
            limits,
            Some(rating_limit),
            verdict_at_most(value, rating_limit),
            format!("decides, as {lower_name} < maximum <= {upper_name}; {note}"),
        ),
        Err(missing) => AssessmentResult::new(
            standard,
            rating_quantity,
            component,
            f64::NAN,
            unit,
            limits,
            None,
            Verdict::AssessFurther,
            format!("not computable: {missing}; {note}"),
        ),
    };
    vec![first, second]
}

#[cfg(test)]
pub(crate) mod tests_common {
    //! Synthetic records shared by the standards' tests.
    use super::*;
    use crate::fourier::TimeGrid;
    use std::f64::consts::PI;

    /// The report's grid (§3.5.2): N = 2048, dt = 0.01 s, centred on t = 0.
    pub fn report_grid() -> TimeGrid {
        TimeGrid::centred(2048, 0.01).unwrap()
    }

    /// A record whose component `component` is `A exp(−t²/(2σ²)) cos(2π f t)`, σ = 0.3 s, its
    /// peak `A` exactly on the sample t = 0; the other components are zero.
    pub fn burst_record(amplitude_m_s: f64, f_hz: f64, component: usize) -> ReceiverRecord {
        let grid = report_grid();
        let sigma = 0.3;
        let burst = Signal {
            grid,
            values: grid
                .times_s()
                .iter()
                .map(|t| {
                    amplitude_m_s
                        * (-t * t / (2.0 * sigma * sigma)).exp()
                        * (2.0 * PI * f_hz * t).cos()
                })
                .collect(),
        };
        let zero = Signal {
            grid,
            values: vec![0.0; grid.n],
        };
        let mut velocity = [zero.clone(), zero.clone(), zero];
        velocity[component] = burst;
        ReceiverRecord::single(Receiver::new(8.0, 0.0, 0.0), velocity)
    }

    /// The context the standards see for `record`.
    pub fn context_for<'a>(
        request: &'a AssessmentRequest,
        record: &ReceiverRecord,
    ) -> ReceiverContext<'a> {
        receiver_context(request, 0, record, analysis::Needs::of(request)).unwrap()
    }
}

#[cfg(test)]
mod tests {
    use super::tests_common::burst_record;
    use super::*;

    fn full_request() -> AssessmentRequest {
        let raw: RawAssessment = toml::from_str(
            r#"
standards = ["din4150-3", "din4150-2", "sbr-a", "sbr-b", "ns8176", "fta", "bs6472"]
building = "residential"
duration = "short-term"
vibration_type = "short-term"
area = "residential"
building_function = "residential"
land_use = "category-2"
fta_detailed_criterion = "residential-night"
ns8176_class = "c"
passages_day = 800
passages_night = 60
"#,
        )
        .unwrap();
        AssessmentRequest::try_from(raw).unwrap()
    }

    /// Exact property: each standard alone, and all together, give the same results when the
    /// passages are analysed for what the request reads ([`analysis::Needs::of`]) as for every
    /// quantity, and with the PPV given (as a prediction gives it) as with it computed: a
    /// standard reading a quantity its needs leave out would see NaN and differ. Records with
    /// the burst on each component, at 8 and 40 Hz.
    #[test]
    fn analysing_only_what_the_standards_read_changes_no_result() {
        let full = full_request();
        let mut requests: Vec<AssessmentRequest> = full
            .standards
            .iter()
            .map(|&s| AssessmentRequest {
                standards: vec![s],
                ..full.clone()
            })
            .collect();
        requests.push(full.clone());
        let mut without_detail = full.clone();
        without_detail.fta_detailed_criterion = None;
        requests.push(without_detail);
        for (component, f_hz) in [(0, 8.0), (1, 40.0), (2, 8.0), (2, 40.0)] {
            let record = tests_common::burst_record(2e-3, f_hz, component);
            let velocity = &record.passages[0].velocity;
            let ppv = crate::response::ppv(
                &velocity[0],
                &velocity[1],
                &velocity[2],
                crate::response::PeakRefinement::Oversampled {
                    factor: crate::prediction::PPV_OVERSAMPLING,
                },
            )
            .unwrap();
            let mut with_ppv = record.clone();
            with_ppv.passages[0].ppv = Some(ppv);
            for request in &requests {
                let needs = analysis::Needs::of(request);
                let all = assess_receiver(request, 0, &record, analysis::Needs::ALL).unwrap();
                let some = assess_receiver(request, 0, &record, needs).unwrap();
                let given = assess_receiver(request, 0, &with_ppv, needs).unwrap();
                assert_eq!(some, all, "{:?}, needs {needs:?}", request.standards);
                assert_eq!(given, all, "{:?}, PPV given", request.standards);
            }
        }
        assert_ne!(analysis::Needs::of(&requests[0]), analysis::Needs::ALL);
    }

    /// All seven standards on one record serialise to the issue's contract: the receiver keys,
    /// and every result with its eleven keys, the standards' names and the verdict spellings.
    #[test]
    fn report_serialises_to_the_contract() {
        let request = full_request();
        let records = [burst_record(0.5e-3, 12.0, 2), burst_record(2e-3, 20.0, 0)];
        let report = assess_report(&request, &records).unwrap();
        let json = serde_json::to_value(&report).unwrap();
        let receivers = json["receivers"].as_array().unwrap();
        assert_eq!(receivers.len(), 2);
        for receiver in receivers {
            for key in ["x_m", "y_m", "depth_m"] {
                assert!(receiver[key].is_number(), "{key}");
            }
            let results = receiver["results"].as_array().unwrap();
            let mut standards: Vec<&str> = results
                .iter()
                .map(|r| r["standard"].as_str().unwrap())
                .collect();
            standards.dedup();
            assert_eq!(
                standards,
                [
                    "din4150-3",
                    "din4150-2",
                    "sbr-a",
                    "sbr-b",
                    "ns8176",
                    "fta",
                    "bs6472"
                ]
            );
            for r in results {
                let object = r.as_object().unwrap();
                let mut keys: Vec<&str> = object.keys().map(|k| k.as_str()).collect();
                keys.sort_unstable();
                assert_eq!(
                    keys,
                    [
                        "band",
                        "component",
                        "limit",
                        "limits",
                        "margin",
                        "note",
                        "quantity",
                        "standard",
                        "unit",
                        "value",
                        "verdict"
                    ]
                );
                let verdict = r["verdict"].as_str().unwrap();
                assert!(
                    ["pass", "fail", "assess-further"].contains(&verdict),
                    "{verdict}"
                );
                assert!(r["note"].as_str().unwrap().contains("free-field"), "{r}");
                if let (Some(v), Some(l), Some(m)) = (
                    r["value"].as_f64(),
                    r["limit"].as_f64(),
                    r["margin"].as_f64(),
                ) {
                    assert!((m - v / l).abs() < 1e-12 * m.abs().max(1.0));
                }
            }
        }
        let bs = receivers[0]["results"]
            .as_array()
            .unwrap()
            .iter()
            .find(|r| r["standard"] == "bs6472")
            .unwrap();
        assert!(bs["band"].is_string());
        assert_eq!(bs["unit"], "m/s^1.75");
    }

    /// Records with differing component grids and receivers without passages are errors that
    /// name the receiver.
    #[test]
    fn unusable_records_are_errors() {
        let request = full_request();
        let mut record = burst_record(1e-3, 10.0, 2);
        record.passages[0].velocity[1].grid =
            crate::fourier::TimeGrid::new(2048, 0.02, 0.0).unwrap();
        let err = assess(&request, &[burst_record(1e-3, 10.0, 2), record]).unwrap_err();
        assert!(
            matches!(
                err,
                AssessError::Record {
                    receiver: 1,
                    passage: 0,
                    ..
                }
            ),
            "{err}"
        );
        let empty = ReceiverRecord {
            position: Receiver::new(1.0, 0.0, 0.0),
            passages: vec![],
        };
        assert_eq!(
            assess(&request, &[empty]),
            Err(AssessError::NoPassages { receiver: 0 })
        );
    }

    /// A fleet: two passage records with their own counts; the request's counts are not used
    /// for them, and a fleet member without counts makes the rating values assess-further.
    #[test]
    fn fleet_counts_come_from_the_passages() {
        let mut request = AssessmentRequest::new(vec![Standard::Bs6472]);
        request.periods = vec![Period::Night];
        request.passages.night = Some(1e6); // ignored: each passage has counts
        let a = burst_record(1e-3, 8.0, 2).passages.remove(0);
        let b = burst_record(2e-3, 8.0, 2).passages.remove(0);
        let counts = |night| {
            Some(PassageCounts {
                day: Some(0.0),
                night: Some(night),
            })
        };
        let record = ReceiverRecord {
            position: Receiver::new(8.0, 0.0, 0.0),
            passages: vec![
                PassageRecord {
                    counts: counts(10.0),
                    ..a.clone()
                },
                PassageRecord {
                    counts: counts(1.0),
                    ..b.clone()
                },
            ],
        };
        let out = assess(&request, std::slice::from_ref(&record)).unwrap();
        let single = PassageAnalysis::new(&a.velocity).unwrap().vdv_m_s175[2];
        // VDV is linear in amplitude: the second passage's VDV is twice the first's.
        let exact = (10.0 * single.powi(4) + (2.0 * single).powi(4)).powf(0.25);
        assert!((out[0].results[0].value - exact).abs() < 1e-12 * exact);
        let mut partial = record;
        partial.passages[1].counts = None;
        let out = assess(&request, &[partial]).unwrap();
        assert!(out[0].results[0].note.contains("missing input"));
    }
}
