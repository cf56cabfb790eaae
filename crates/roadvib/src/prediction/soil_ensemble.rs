//! The prediction over the soil's uncertainty ([`crate::soil::uncertainty`]): the
//! deterministic prediction ([`super::predict`], the same route bit for bit) once per soil
//! member, through the site store, and per receiver the 5/50/95 % quantiles of the PPV and of
//! the assessment quantities over the members, weighted by the members' weights
//! ([`crate::response::quantiles`]). The spread is the spread due to the soil alone: the
//! vehicle, the road and its profile are those of the scenario in every member.
//!
//! Members run one after another, each on every core (the site's transfer functions in
//! parallel over frequencies, then the synthesis): one member's transfer table is in memory
//! at a time, the size a single run needs.
//!
//! # Sampling error
//!
//! With equally weighted members, each quantile comes with the distribution-free 95 %
//! interval of [`crate::response::quantiles::quantile_interval`] (`z = 1.96`): the range that
//! holds the quantile of an unlimited ensemble with about 95 % confidence. Its width is the
//! sampling error of the count used; it needs `n p (1 − p)` of a few units (about 100
//! members for the 5 % and 95 % quantiles).

use super::plan::{plan, PlanOptions};
use super::{predict_planned, PredictOptions, Prediction, StageTimings};
use crate::assess::of_prediction::assess_prediction;
use crate::assess::{Quantity, ResultComponent, Standard, Unit, Verdict};
use crate::geometry::Receiver;
use crate::progress::Observer;
use crate::response::quantiles::{quantile_interval, Quantiles, QuantilesXyz};
use crate::scenario::Scenario;
use crate::soil::uncertainty::SoilUncertainty;
use crate::warning::Warning;
use serde::Serialize;

/// The normal quantile of the quantiles' confidence intervals (95 %).
pub const INTERVAL_Z: f64 = 1.96;

/// How [`predict_soil_ensemble`] runs.
#[derive(Clone, Copy, Default)]
pub struct SoilEnsembleOptions<'a> {
    /// The site store (one entry per member) and the progress of each member's transfer
    /// functions.
    pub predict: PredictOptions<'a>,
    /// Told the progress over the members, one unit per member.
    pub members: Option<&'a dyn Observer>,
    /// The checks every member is planned with before any is computed (the caller's memory
    /// limit).
    pub plan: PlanOptions,
}

/// What one member gave.
#[derive(Debug, Clone, PartialEq)]
pub struct MemberOutcome {
    /// The member's label (its file, or `member NNN`).
    pub label: String,
    /// Its weight.
    pub weight: f64,
    /// Per receiver: PPV of `v_x`, `v_y`, `v_z` and of the vector sum \[m/s\].
    pub ppv_m_s: Vec<[f64; 4]>,
    /// Whether its transfer functions came from the site store.
    pub site_from_store: bool,
}

/// 95 % confidence intervals `(low, high)` of the 5, 50 and 95 % quantiles.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct QuantileIntervals {
    /// Of the 5 % quantile.
    pub p05: (f64, f64),
    /// Of the median.
    pub p50: (f64, f64),
    /// Of the 95 % quantile.
    pub p95: (f64, f64),
}

impl QuantileIntervals {
    fn of(values: &[f64]) -> Option<Self> {
        Some(Self {
            p05: quantile_interval(values, 0.05, INTERVAL_Z)?,
            p50: quantile_interval(values, 0.5, INTERVAL_Z)?,
            p95: quantile_interval(values, 0.95, INTERVAL_Z)?,
        })
    }
}

/// Per component.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct QuantileIntervalsXyz {
    /// Across the road.
    pub x: QuantileIntervals,
    /// Along the road.
    pub y: QuantileIntervals,
    /// Up.
    pub z: QuantileIntervals,
}

/// The spread over the members of one assessment quantity at a receiver.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AssessmentSpread {
    /// The standard.
    pub standard: Standard,
    /// The quantity.
    pub quantity: Quantity,
    /// Its component.
    pub component: ResultComponent,
    /// The unit of the quantiles.
    pub unit: Unit,
    /// 5/50/95 % quantiles of its value over the members.
    pub quantiles: Quantiles,
    /// The weighted fraction of the members whose verdict is a failure.
    pub fail_fraction: f64,
}

/// The spread at one receiver: the `receivers` array of `soil_ensemble_summary.json`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SoilReceiverSummary {
    /// Distance from the road axis \[m\].
    pub x_m: f64,
    /// Position along the road \[m\].
    pub y_m: f64,
    /// Depth \[m\].
    pub depth_m: f64,
    /// 5/50/95 % quantiles of the PPV per component over the members \[m/s\].
    pub ppv_quantiles_m_s: QuantilesXyz,
    /// The same of the vector-sum PPV \[m/s\].
    pub ppv_vector_quantiles_m_s: Quantiles,
    /// Equally weighted members: the 95 % intervals of those quantiles (module doc) \[m/s\].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub ppv_quantile_intervals_m_s: Option<QuantileIntervalsXyz>,
    /// The assessment quantities' spread (empty without `[assessment]`).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub assessment: Vec<AssessmentSpread>,
}

/// The result of [`predict_soil_ensemble`].
#[derive(Debug, Clone)]
pub struct SoilEnsemblePrediction {
    /// The receivers.
    pub receivers: Vec<Receiver>,
    /// One outcome per member, in the members' order.
    pub members: Vec<MemberOutcome>,
    /// Per receiver, the spread over the members.
    pub summaries: Vec<SoilReceiverSummary>,
    /// The warnings of the members, each kind once (as the first member to raise it words
    /// it: the numbers of other members differ a little).
    pub warnings: Vec<Warning>,
    /// For each of `warnings`, the members (indices) that raised that kind.
    pub warning_members: Vec<Vec<usize>>,
    /// Summed over the members: the sites (`site_s`) and the rest (`synthesis_s`).
    pub timings: StageTimings,
}

impl SoilEnsemblePrediction {
    /// How many members' transfer functions came from the site store.
    pub fn members_from_store(&self) -> usize {
        self.members.iter().filter(|m| m.site_from_store).count()
    }
}

/// Errors of the soil-ensemble prediction.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum SoilEnsembleError {
    /// The scenario has no soil uncertainty.
    #[error("the scenario gives neither [soil] ensemble nor [soil.uncertainty]")]
    NoUncertainty,
    /// A statistical road with a soil ensemble.
    #[error("computation.method = \"{method}\" with a soil ensemble: the soil's spread is computed on the deterministic route only (one realization of the road per member); set computation.method = \"deterministic\" or remove the soil's uncertainty")]
    StatisticalMethod {
        /// The method.
        method: &'static str,
    },
    /// A member's PPV is not a finite number.
    #[error("soil member {index} ({label}): the PPV at receiver {receiver} is {value}: check that member's soil")]
    NotFinite {
        /// Its index.
        index: usize,
        /// Its label.
        label: String,
        /// The receiver's index.
        receiver: usize,
        /// The value.
        value: f64,
    },
    /// A member failed.
    #[error("soil member {index} ({label}): {cause}")]
    Member {
        /// Its index.
        index: usize,
        /// Its label.
        label: String,
        /// Why.
        cause: Box<crate::Error>,
    },
}

/// Runs the deterministic prediction of `scenario` on every member of its soil's
/// uncertainty (module doc) and gives the spread per receiver.
pub fn predict_soil_ensemble(
    scenario: &Scenario,
    options: &SoilEnsembleOptions,
) -> Result<SoilEnsemblePrediction, crate::Error> {
    use crate::scenario::ComputationMethod;
    let uncertainty: &SoilUncertainty = scenario
        .site
        .soil_uncertainty
        .as_ref()
        .ok_or(SoilEnsembleError::NoUncertainty)?;
    match scenario.source.method {
        ComputationMethod::Deterministic => {}
        ComputationMethod::Stochastic => {
            return Err(SoilEnsembleError::StatisticalMethod {
                method: "stochastic",
            }
            .into())
        }
        ComputationMethod::MonteCarlo { .. } => {
            return Err(SoilEnsembleError::StatisticalMethod {
                method: "monte-carlo",
            }
            .into())
        }
    }
    let mut base = scenario.clone();
    base.site.soil_uncertainty = None;
    let total = uncertainty.members.len();
    let failed = |index: usize, cause: crate::Error| SoilEnsembleError::Member {
        index,
        label: uncertainty.members[index].label.clone(),
        cause: Box::new(cause),
    };
    // Every member is checked before any is computed: a member refused by the plan (memory,
    // critical speed) stops the run before the others' work.
    let mut planned = Vec::with_capacity(total);
    for (index, member) in uncertainty.members.iter().enumerate() {
        let mut one = base.clone();
        one.site.soil = member.soil.clone();
        let checked = plan(&one, &options.plan)
            .map_err(|e| failed(index, super::PredictionError::from(e).into()))?;
        planned.push((one, checked));
    }
    let mut members = Vec::with_capacity(total);
    let mut assessments = Vec::with_capacity(total);
    let mut warnings: Vec<Warning> = Vec::new();
    let mut warning_members: Vec<Vec<usize>> = Vec::new();
    let mut timings = StageTimings::default();
    for (index, (member, (one, checked))) in uncertainty.members.iter().zip(planned).enumerate() {
        let p: Prediction =
            predict_planned(&one, &checked, &options.predict).map_err(|e| failed(index, e))?;
        for w in &p.warnings {
            match warnings.iter().position(|k| k.code() == w.code()) {
                Some(k) => {
                    if warning_members[k].last() != Some(&index) {
                        warning_members[k].push(index);
                    }
                }
                None => {
                    warnings.push(w.clone());
                    warning_members.push(vec![index]);
                }
            }
        }
        let not_finite = p.ppv.iter().enumerate().find_map(|(r, s)| {
            [s.x.ppv_m_s, s.y.ppv_m_s, s.z.ppv_m_s, s.vector_sum.ppv_m_s]
                .into_iter()
                .find(|v| !v.is_finite())
                .map(|v| (r, v))
        });
        if let Some((receiver, value)) = not_finite {
            return Err(SoilEnsembleError::NotFinite {
                index,
                label: member.label.clone(),
                receiver,
                value,
            }
            .into());
        }
        timings.site_s += p.timings.site_s;
        timings.synthesis_s += p.timings.synthesis_s;
        timings.post_processing_s += p.timings.post_processing_s;
        if let Some(request) = &scenario.assessment {
            let report = assess_prediction(Some(request), &one.site, &p, None)
                .map_err(|e| failed(index, crate::Error::from(e)))?;
            assessments.push(report);
        }
        members.push(MemberOutcome {
            label: member.label.clone(),
            weight: member.weight,
            ppv_m_s: p
                .ppv
                .iter()
                .map(|s| [s.x.ppv_m_s, s.y.ppv_m_s, s.z.ppv_m_s, s.vector_sum.ppv_m_s])
                .collect(),
            site_from_store: p.site_from_store,
        });
        if let Some(observer) = options.members {
            observer.advanced(index + 1, total);
        }
    }
    let weights: Vec<f64> = members.iter().map(|m| m.weight).collect();
    let equal = uncertainty.equally_weighted();
    let summaries = scenario
        .site
        .receivers
        .iter()
        .enumerate()
        .map(|(r, receiver)| {
            let column =
                |c: usize| -> Vec<f64> { members.iter().map(|m| m.ppv_m_s[r][c]).collect() };
            let q = |c: usize| Quantiles::of_weighted(&column(c), &weights);
            let interval = |c: usize| QuantileIntervals::of(&column(c));
            let nan = Quantiles {
                p05: f64::NAN,
                p50: f64::NAN,
                p95: f64::NAN,
            };
            SoilReceiverSummary {
                x_m: receiver.x_m,
                y_m: receiver.y_m,
                depth_m: receiver.depth_m,
                ppv_quantiles_m_s: QuantilesXyz {
                    x: q(0).unwrap_or(nan),
                    y: q(1).unwrap_or(nan),
                    z: q(2).unwrap_or(nan),
                },
                ppv_vector_quantiles_m_s: q(3).unwrap_or(nan),
                ppv_quantile_intervals_m_s: if equal {
                    interval(0)
                        .zip(interval(1))
                        .zip(interval(2))
                        .map(|((x, y), z)| QuantileIntervalsXyz { x, y, z })
                } else {
                    None
                },
                assessment: assessment_spread(&assessments, r, &weights),
            }
        })
        .collect();
    Ok(SoilEnsemblePrediction {
        receivers: scenario.site.receivers.clone(),
        members,
        summaries,
        warnings,
        warning_members,
        timings,
    })
}

/// The spread of every assessment quantity at receiver `r` that each member's report holds
/// (matched by standard, quantity and component).
fn assessment_spread(
    reports: &[crate::assess::AssessmentReport],
    r: usize,
    weights: &[f64],
) -> Vec<AssessmentSpread> {
    let Some(first) = reports.first().and_then(|f| f.receivers.get(r)) else {
        return Vec::new();
    };
    let total: f64 = weights.iter().sum();
    first
        .results
        .iter()
        .filter_map(|head| {
            let same = |a: &&crate::assess::AssessmentResult| {
                a.standard == head.standard
                    && a.quantity == head.quantity
                    && a.component == head.component
            };
            let found: Option<Vec<&crate::assess::AssessmentResult>> = reports
                .iter()
                .map(|rep| {
                    rep.receivers
                        .get(r)
                        .and_then(|x| x.results.iter().find(same))
                })
                .collect();
            let found = found?;
            let values: Vec<f64> = found.iter().map(|a| a.value).collect();
            let fail: f64 = found
                .iter()
                .zip(weights)
                .filter(|(a, _)| a.verdict == Verdict::Fail)
                .map(|(_, w)| w)
                .sum();
            Some(AssessmentSpread {
                standard: head.standard,
                quantity: head.quantity,
                component: head.component,
                unit: head.unit,
                quantiles: Quantiles::of_weighted(&values, weights)?,
                fail_fraction: fail / total,
            })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::prediction::predict;
    use crate::scenario::{examples, ScenarioDocument};
    use crate::soil::{Base, SoilProfile};
    use std::path::Path;

    /// The §3.5.2 case on a short record (N = 128, dt = 0.05 s: 64 frequencies to 10 Hz), two
    /// receivers, so that a member costs a fraction of a second.
    fn short_plateau(extra: &str) -> Scenario {
        let mut d = ScenarioDocument::parse(examples::FE7_PLATEAU.text).unwrap();
        d.set("computation.n_samples", 128).unwrap();
        d.set("computation.dt_s", 0.05).unwrap();
        let text = d.to_string().replace(
            "x_to_m = 40.0, x_step_m = 8.0",
            "x_to_m = 24.0, x_step_m = 16.0",
        );
        assert!(text.contains("x_step_m = 16.0"));
        Scenario::parse(&format!("{text}\n{extra}"), Path::new("."), "plateau.toml").unwrap()
    }

    fn halfspace_cs(soil: &SoilProfile) -> f64 {
        match soil.base() {
            Base::Halfspace(h) => h.cs_m_s,
            Base::Rigid => f64::NAN,
        }
    }

    /// With zero spread every member is the deterministic run, bit for bit, and so are its
    /// quantiles.
    #[test]
    fn zero_spread_is_the_deterministic_run() {
        let s = short_plateau(
            "[soil.uncertainty]\ncount = 3\n[soil.uncertainty.halfspace]\n\
             cs_m_s = { distribution = \"lognormal\", cov = 0.0 }\n",
        );
        let mut nominal = s.clone();
        nominal.site.soil_uncertainty = None;
        let p = predict(&nominal, &PredictOptions::default()).unwrap();
        let e = predict_soil_ensemble(&s, &SoilEnsembleOptions::default()).unwrap();
        assert_eq!(e.members.len(), 3);
        for m in &e.members {
            for (got, want) in m.ppv_m_s.iter().zip(&p.ppv) {
                assert_eq!(
                    *got,
                    [
                        want.x.ppv_m_s,
                        want.y.ppv_m_s,
                        want.z.ppv_m_s,
                        want.vector_sum.ppv_m_s
                    ]
                );
            }
        }
        for (summary, want) in e.summaries.iter().zip(&p.ppv) {
            let q = summary.ppv_quantiles_m_s.z;
            assert_eq!(
                (q.p05, q.p50, q.p95),
                (want.z.ppv_m_s, want.z.ppv_m_s, want.z.ppv_m_s)
            );
        }
    }

    /// One uncertain parameter, the half-space's `c_s` (lognormal, V = 0.1). Where the PPV
    /// falls monotonically with `c_s` (checked on the members themselves: their order by
    /// PPV is the reverse of their order by `c_s`), the PPV's p-quantile is the PPV of the
    /// soil at the `(1 − p)`-quantile of `c_s`, `c_s0 exp(σ Φ⁻¹(1 − p))`: three deterministic
    /// runs, a route that knows nothing of sampling or quantiles. Each must lie in the 95 %
    /// interval of the ensemble's quantile (64 members). At 8 m the premise holds; at 24 m it
    /// does not (the PPV has local maxima near `c_s` = 141 and 173 m/s on this short record),
    /// so that receiver is only checked for the premise's failure being real, not hidden.
    #[test]
    fn quantiles_are_the_runs_at_the_quantiles_of_a_monotone_parameter() {
        let cov = 0.1_f64;
        let s = short_plateau(&format!(
            "[soil.uncertainty]\ncount = 64\nseed = 11\n[soil.uncertainty.halfspace]\n\
             cs_m_s = {{ distribution = \"lognormal\", cov = {cov} }}\n"
        ));
        let e = predict_soil_ensemble(&s, &SoilEnsembleOptions::default()).unwrap();
        let members = &s.site.soil_uncertainty.as_ref().unwrap().members;
        let cs: Vec<f64> = members.iter().map(|m| halfspace_cs(&m.soil)).collect();
        let sigma = (1.0 + cov * cov).ln().sqrt();
        // Φ⁻¹(0.95) = 1.6448536
        let z95 = 1.644_853_626_951_472_2;
        let c0 = halfspace_cs(&s.site.soil);
        let at = |cs_m_s: f64| {
            let mut one = s.clone();
            one.site.soil_uncertainty = None;
            let text = format!(
                "[soil.uncertainty]\ncount = 2\n[soil.uncertainty.halfspace]\n\
                 cs_m_s = {{ distribution = \"uniform\", min = {cs_m_s}, max = {cs_m_s} }}\n"
            );
            let fixed = short_plateau(&text);
            one.site.soil = fixed.site.soil_uncertainty.unwrap().members[0].soil.clone();
            predict(&one, &PredictOptions::default()).unwrap()
        };
        let runs = [
            at(c0 * (sigma * z95).exp()),
            at(c0),
            at(c0 * (-sigma * z95).exp()),
        ];
        let mut order: Vec<usize> = (0..cs.len()).collect();
        order.sort_by(|&a, &b| cs[a].total_cmp(&cs[b]));
        let ppv_z = |r: usize| -> Vec<f64> { e.members.iter().map(|m| m.ppv_m_s[r][2]).collect() };
        let monotone = |r: usize| {
            let v = ppv_z(r);
            order.windows(2).all(|w| v[w[0]] >= v[w[1]])
        };
        assert!(monotone(0) && !monotone(1));
        for (r, summary) in e.summaries.iter().enumerate().take(1) {
            let q = summary.ppv_quantiles_m_s.z;
            let ci = summary.ppv_quantile_intervals_m_s.unwrap().z;
            let want = [
                runs[0].ppv[r].z.ppv_m_s,
                runs[1].ppv[r].z.ppv_m_s,
                runs[2].ppv[r].z.ppv_m_s,
            ];
            for ((got, (lo, hi)), want) in [q.p05, q.p50, q.p95]
                .into_iter()
                .zip([ci.p05, ci.p50, ci.p95])
                .zip(want)
            {
                assert!(
                    lo <= want && want <= hi,
                    "receiver {r}: {want} outside [{lo}, {hi}] (quantile {got})"
                );
            }
        }
    }
}
