//! What an inversion writes (the `roadvib soil invert` contract): the fit table, the ensemble
//! table (misfit, then thickness and `C_s` per layer, then the half-space's `C_s`), the
//! `V_s`-depth envelope and the summary. The shells only write these rows and fields.

use super::invert::{Inversion, Member};
use super::profile::{vs30_m_s, vs_envelope, VsEnvelope};
use crate::soil::Base;
use serde::Serialize;

/// Columns of the fit table, one row per data point.
pub const FIT_COLUMNS: [&str; 3] = ["f_hz", "c_observed_m_s", "c_fit_m_s"];

/// Rows of the fit table ([`FIT_COLUMNS`]).
pub fn fit_rows(inversion: &Inversion) -> Vec<Vec<f64>> {
    inversion
        .fit
        .iter()
        .map(|p| vec![p.frequency_hz, p.c_observed_m_s, p.c_fit_m_s])
        .collect()
}

/// Columns of the ensemble table for `layers` layers: `misfit`, `thickness<i>_m`,
/// `cs<i>_m_s` per layer (from 1 at the surface), `cs_halfspace_m_s`.
pub fn ensemble_columns(layers: usize) -> Vec<String> {
    let mut columns = vec!["misfit".to_string()];
    for i in 1..=layers {
        columns.push(format!("thickness{i}_m"));
        columns.push(format!("cs{i}_m_s"));
    }
    columns.push("cs_halfspace_m_s".into());
    columns
}

/// The ensemble row of `member` ([`ensemble_columns`]; NaN for the half-space's `C_s` of a
/// profile on a rigid base, which an inversion does not produce).
pub fn ensemble_row(member: &Member) -> Vec<f64> {
    let mut row = vec![member.misfit];
    for layer in member.profile.layers() {
        row.extend([layer.thickness_m, layer.cs_m_s]);
    }
    row.push(match member.profile.base() {
        Base::Halfspace(h) => h.cs_m_s,
        _ => f64::NAN,
    });
    row
}

/// The `V_s`-depth envelope of the accepted models at `depths_m` (the best model alone when
/// none but it was accepted).
pub fn ensemble_envelope(inversion: &Inversion, depths_m: &[f64]) -> VsEnvelope {
    let members: Vec<_> = if inversion.ensemble.is_empty() {
        vec![&inversion.best.profile]
    } else {
        inversion.ensemble.iter().map(|m| &m.profile).collect()
    };
    vs_envelope(&members, depths_m)
}

/// The summary of an inversion (`summary.json`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct InversionSummary {
    /// `sqrt((1/N) Σ ((ĉ_i − c_i)/c_i)²)` of the best model.
    pub misfit_rms_relative: f64,
    /// `V_s30` of the best model \[m/s\] (`None` if it is not defined: a rigid base above 30 m).
    pub vs30_m_s: Option<f64>,
    /// Models accepted (misfit within the data's uncertainty, [`mod@crate::site_id::invert`]).
    pub models_accepted: usize,
    /// The best model's σ-weighted misfit `m`.
    pub misfit_best: f64,
    /// The acceptance threshold on `m`.
    pub threshold_misfit: f64,
    /// `V_s30` of the accepted models: smallest and largest \[m/s\].
    pub vs30_range_m_s: Option<[f64; 2]>,
    /// Models evaluated.
    pub evaluations: usize,
    /// Whether each run converged before its last generation.
    pub converged: Vec<bool>,
}

impl InversionSummary {
    /// The summary of `inversion`.
    pub fn of(inversion: &Inversion) -> Self {
        let vs30: Vec<f64> = inversion
            .ensemble
            .iter()
            .filter_map(|m| vs30_m_s(&m.profile))
            .collect();
        let vs30_range_m_s = (!vs30.is_empty()).then(|| {
            [
                vs30.iter().copied().fold(f64::INFINITY, f64::min),
                vs30.iter().copied().fold(f64::NEG_INFINITY, f64::max),
            ]
        });
        Self {
            misfit_rms_relative: inversion.misfit_rms_relative,
            vs30_m_s: vs30_m_s(&inversion.best.profile),
            models_accepted: inversion.ensemble.len(),
            misfit_best: inversion.best.misfit,
            threshold_misfit: inversion.threshold_misfit,
            vs30_range_m_s,
            evaluations: inversion.evaluations,
            converged: inversion.converged.clone(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::site_id::bounds::ParameterSpace;
    use crate::site_id::{invert, DispersionCurve, DispersionPoint, InversionOptions};
    use crate::soil::{Halfspace, Layer, RayleighModes, SoilProfile};

    /// A short inversion of a one-layer curve: the tables have one row per point and per
    /// accepted model, the rows hold the members' own numbers, the summary agrees with them.
    #[test]
    fn tables_and_summary_follow_the_inversion() {
        let truth = SoilProfile::new(
            vec![Layer {
                thickness_m: 3.0,
                density_kg_m3: 1900.0,
                cs_m_s: 150.0,
                cp_m_s: 300.0,
                beta_s: 0.025,
                beta_p: 0.025,
            }],
            Base::Halfspace(Halfspace {
                density_kg_m3: 1900.0,
                cs_m_s: 300.0,
                cp_m_s: 600.0,
                beta_s: 0.025,
                beta_p: 0.025,
            }),
        )
        .unwrap();
        let f: Vec<f64> = (0..12).map(|i| 5.0 + 5.0 * f64::from(i)).collect();
        let c = RayleighModes::new(&truth).unwrap().curve(&f, 0);
        let points = f
            .iter()
            .zip(&c)
            .map(|(&frequency_hz, &c)| DispersionPoint {
                frequency_hz,
                c_phase_m_s: c.expect("the fundamental mode exists"),
                sigma_m_s: None,
                mode: 0,
            })
            .collect();
        let curve = DispersionCurve::new(points).unwrap();
        let space = ParameterSpace::from_curve(&curve, 1).unwrap();
        let options = InversionOptions {
            runs: 1,
            generations: 20,
            population: Some(20),
            ..InversionOptions::default()
        };
        let inversion = invert(&curve, &space, &options).unwrap();
        let fit = fit_rows(&inversion);
        assert_eq!(fit.len(), 12);
        assert_eq!(fit[3][0], 20.0);
        assert_eq!(fit[3][1], c[3].unwrap());
        let columns = ensemble_columns(1);
        assert_eq!(
            columns,
            ["misfit", "thickness1_m", "cs1_m_s", "cs_halfspace_m_s"]
        );
        for member in &inversion.ensemble {
            let row = ensemble_row(member);
            assert_eq!(row.len(), columns.len());
            assert_eq!(row[0], member.misfit);
            assert!(row[0] <= inversion.threshold_misfit);
        }
        let summary = InversionSummary::of(&inversion);
        assert_eq!(summary.models_accepted, inversion.ensemble.len());
        assert!(summary.models_accepted >= 1);
        let [low, high] = summary.vs30_range_m_s.unwrap();
        let best = summary.vs30_m_s.unwrap();
        assert!(low <= best && best <= high, "{low} {best} {high}");
        // V_s30 of the truth, by hand: 30 / (3/150 + 27/300) = 272.7 m/s; 5 % noise-free
        // fit within a few per cent.
        assert!(
            (best / (30.0 / (3.0 / 150.0 + 27.0 / 300.0)) - 1.0).abs() < 0.03,
            "{best}"
        );
        let envelope = ensemble_envelope(&inversion, &[1.0, 10.0]);
        assert!(envelope.min_m_s[0] <= envelope.max_m_s[0]);
    }
}
