//! `roadvib run` for a scenario with `[soil] ensemble` or `[soil.uncertainty]`: calls
//! [`roadvib::prediction::predict_soil_ensemble`] and writes `soil_ensemble_summary.json`,
//! `ppv_members.csv`, `soil_members.csv` and, with `--plot`, the PPV quantiles against the
//! distance.

use crate::output::{json_document, write_csv_with_integers, write_json};
use crate::plot::{line_plot, Figure, Scale, Series};
use crate::progress::Progress;
use crate::run_tables::receiver_tag;
use anyhow::Result;
use roadvib::prediction::{
    predict_soil_ensemble, PlanOptions, SoilEnsembleOptions, SoilEnsemblePrediction,
};
use roadvib::scenario::Scenario;
use roadvib::soil::uncertainty::{SoilUncertainty, UncertaintySource};
use roadvib::soil::{Base, SoilProfile};
use roadvib::transfer::store::SiteStore;
use roadvib::units::MM_PER_M;
use roadvib::PredictOptions;
use std::path::Path;

/// The spread per receiver.
pub const SOIL_ENSEMBLE_SUMMARY_JSON: &str = "soil_ensemble_summary.json";
/// The PPV of every member.
pub const PPV_MEMBERS_CSV: &str = "ppv_members.csv";
/// The soil of every member.
pub const SOIL_MEMBERS_CSV: &str = "soil_members.csv";
/// What the spread is, in every output.
pub const SPREAD_NOTE: &str = "the spread due to the soil alone: vehicle, road and profile are the scenario's in every member";

/// How `run` runs a soil ensemble: the command's options.
pub struct EnsembleRun<'a> {
    /// The staging folder the files go to ([`crate::outdir::Staged`]).
    pub out: &'a Path,
    /// The folder named to the user.
    pub results_in: &'a Path,
    /// Draw the figures.
    pub plot: bool,
    /// The site store.
    pub store: Option<&'a SiteStore>,
    /// Progress on stderr.
    pub progress: &'a Progress,
    /// No table or warnings on the terminal.
    pub quiet: bool,
    /// The checks every member is planned with.
    pub plan: PlanOptions,
    /// Refuse to write when a member warns.
    pub warnings_as_errors: bool,
}

/// Runs the soil ensemble of `scenario` and writes its files.
pub fn run(scenario: &Scenario, options: &EnsembleRun) -> Result<()> {
    let EnsembleRun {
        out,
        results_in,
        plot,
        store,
        progress,
        quiet,
        plan,
        warnings_as_errors,
    } = *options;
    let Some(uncertainty) = &scenario.site.soil_uncertainty else {
        anyhow::bail!("the scenario has no soil ensemble");
    };
    let total = uncertainty.members.len();
    let bar = progress.bar(total, "soil members", "members");
    let advance = |done: usize, _total: usize| bar.set_position(done as u64);
    let result = predict_soil_ensemble(
        scenario,
        &SoilEnsembleOptions {
            predict: PredictOptions {
                store,
                progress: None,
            },
            members: Some(&advance),
            plan,
        },
    );
    bar.finish_and_clear();
    let prediction = result?;
    let messages: Vec<String> = prediction
        .warnings
        .iter()
        .zip(&prediction.warning_members)
        .map(|(w, m)| {
            format!(
                "{w} (soil members {}: {} of {total})",
                member_list(m),
                m.len()
            )
        })
        .collect();
    if warnings_as_errors && !messages.is_empty() {
        anyhow::bail!(
            "--warnings-as-errors: the soil members raised {} kind(s) of warning, nothing was written:\n{}",
            messages.len(),
            messages.iter().map(|m| format!("  {m}")).collect::<Vec<_>>().join("\n")
        );
    }
    if !quiet {
        for m in &messages {
            eprintln!("warning: {m}");
        }
    }
    let title = format!(
        "roadvib {} run (soil ensemble of {total}): {}",
        env!("CARGO_PKG_VERSION"),
        scenario.file.display()
    );
    let from_files = uncertainty.source == UncertaintySource::Ensemble;
    write_ppv_members(out, &title, &prediction, from_files)?;
    write_soil_members(out, &title, uncertainty)?;
    let mut outputs = vec![
        SOIL_ENSEMBLE_SUMMARY_JSON.to_string(),
        PPV_MEMBERS_CSV.to_string(),
        SOIL_MEMBERS_CSV.to_string(),
    ];
    if plot {
        outputs.extend(write_quantile_plots(out, scenario, &prediction)?);
    }
    let source = match &uncertainty.source {
        UncertaintySource::Ensemble => serde_json::json!({"kind": "ensemble"}),
        UncertaintySource::Parametric(p) => serde_json::json!({
            "kind": "parametric",
            "seed": p.seed.unwrap_or(roadvib::soil::uncertainty::DEFAULT_SEED),
        }),
    };
    let summary = serde_json::json!({
        "note": SPREAD_NOTE,
        "inputs": crate::run_summary::inputs_json(scenario),
        "soil_members": total,
        "members_from_store": prediction.members_from_store(),
        "equally_weighted": uncertainty.equally_weighted(),
        "quantile_interval_confidence": 0.95,
        "soil_uncertainty": source,
        "speed_m_s": scenario.source.speed_m_s,
        "dt_s": scenario.source.grid.dt_s,
        "n_samples": scenario.source.grid.n,
        "timings_s": {"sites": prediction.timings.site_s, "synthesis": prediction.timings.synthesis_s},
        "warnings": messages,
        "outputs": outputs,
        "receivers": prediction.summaries,
    });
    write_json(
        &out.join(SOIL_ENSEMBLE_SUMMARY_JSON),
        &json_document(&roadvib::outputs::SOIL_ENSEMBLE_SUMMARY, summary),
    )?;
    if !quiet {
        print_table(scenario, &prediction, total);
        println!("results in {}", results_in.display());
    }
    Ok(())
}

/// Member indices as `0, 3, 7` (the first 10, then `…`).
fn member_list(members: &[usize]) -> String {
    let mut text: Vec<String> = members.iter().take(10).map(|m| m.to_string()).collect();
    if members.len() > 10 {
        text.push("…".into());
    }
    text.join(", ")
}

/// `ppv_members.csv`: `member, weight`, then `ppv_{x,y,z,vector}_<receiver>_m_s`.
/// With `from_files`, comment lines name each member's file.
fn write_ppv_members(
    out: &Path,
    title: &str,
    p: &SoilEnsemblePrediction,
    from_files: bool,
) -> Result<()> {
    let mut header = vec!["member".to_string(), "weight".to_string()];
    for r in &p.receivers {
        for c in ["x", "y", "z", "vector"] {
            header.push(format!("ppv_{c}_{}_m_s", receiver_tag(r)));
        }
    }
    let h: Vec<&str> = header.iter().map(String::as_str).collect();
    let labels: Vec<String> = p
        .members
        .iter()
        .enumerate()
        .map(|(i, m)| format!("member {i}: {}", m.label))
        .collect();
    let mut comments = vec![
        title.to_string(),
        format!("PPV of every soil member [m/s]; {SPREAD_NOTE}"),
    ];
    if from_files {
        comments.extend(labels);
    }
    write_csv_with_integers(
        &out.join(PPV_MEMBERS_CSV),
        &comments,
        &h,
        &["member"],
        p.members.iter().enumerate().map(|(i, m)| {
            let mut row = vec![i as f64, m.weight];
            row.extend(m.ppv_m_s.iter().flatten());
            row
        }),
    )
}

/// `soil_members.csv`: `member, weight`, then per layer `h, ρ, c_s, c_p, β_s, β_p`, then the
/// half-space's `ρ, c_s, c_p, β_s, β_p` (members of one profile shape: the same number of
/// layers; an ensemble of mixed shapes gets the widest, empty cells as NaN).
fn write_soil_members(out: &Path, title: &str, u: &SoilUncertainty) -> Result<()> {
    let layers = u
        .members
        .iter()
        .map(|m| m.soil.layers().len())
        .max()
        .unwrap_or(0);
    let mut header = vec!["member".to_string(), "weight".to_string()];
    for i in 0..layers {
        for k in [
            "thickness_m",
            "density_kg_m3",
            "cs_m_s",
            "cp_m_s",
            "beta_s",
            "beta_p",
        ] {
            header.push(format!("layer{}_{k}", i + 1));
        }
    }
    for k in ["density_kg_m3", "cs_m_s", "cp_m_s", "beta_s", "beta_p"] {
        header.push(format!("halfspace_{k}"));
    }
    let h: Vec<&str> = header.iter().map(String::as_str).collect();
    let row = |i: usize, weight: f64, soil: &SoilProfile| {
        let mut row = vec![i as f64, weight];
        for j in 0..layers {
            match soil.layers().get(j) {
                Some(l) => row.extend([
                    l.thickness_m,
                    l.density_kg_m3,
                    l.cs_m_s,
                    l.cp_m_s,
                    l.beta_s,
                    l.beta_p,
                ]),
                None => row.extend([f64::NAN; 6]),
            }
        }
        match soil.base() {
            Base::Halfspace(h) => {
                row.extend([h.density_kg_m3, h.cs_m_s, h.cp_m_s, h.beta_s, h.beta_p])
            }
            Base::Rigid => row.extend([f64::NAN; 5]),
        }
        row
    };
    write_csv_with_integers(
        &out.join(SOIL_MEMBERS_CSV),
        &[
            title.to_string(),
            "the soil of every member; a member with fewer layers, or a rigid base, has NaN columns".into(),
        ],
        &h,
        &["member"],
        u.members
            .iter()
            .enumerate()
            .map(|(i, m)| row(i, m.weight, &m.soil)),
    )
}

/// `ppv_quantiles_{z,vector}.png`: the 5/50/95 % PPV against the distance on each line of
/// receivers ([`roadvib::scenario::SiteScenario::receiver_lines`]) with two or more points.
fn write_quantile_plots(
    out: &Path,
    scenario: &Scenario,
    p: &SoilEnsemblePrediction,
) -> Result<Vec<String>> {
    let lines: Vec<Vec<usize>> = scenario
        .site
        .receiver_lines()
        .into_iter()
        .filter(|l| l.len() >= 2)
        .collect();
    if lines.is_empty() {
        return Ok(Vec::new());
    }
    let xs: Vec<Vec<f64>> = lines
        .iter()
        .map(|l| l.iter().map(|&i| p.receivers[i].x_m).collect())
        .collect();
    let mut files = Vec::new();
    for which in ["z", "vector"] {
        let name = format!("ppv_quantiles_{which}.png");
        let mut series = Vec::new();
        for (line, x) in lines.iter().zip(&xs) {
            let r0 = &p.receivers[line[0]];
            for (level, label) in [(0, "5 %"), (1, "50 %"), (2, "95 %")] {
                let y = line
                    .iter()
                    .map(|&i| {
                        let s = &p.summaries[i];
                        let q = if which == "z" {
                            s.ppv_quantiles_m_s.z
                        } else {
                            s.ppv_vector_quantiles_m_s
                        };
                        [q.p05, q.p50, q.p95][level] * MM_PER_M
                    })
                    .collect();
                series.push(Series {
                    label: format!("{label}, y = {} m, depth {} m", r0.y_m, r0.depth_m),
                    x,
                    y,
                });
            }
        }
        line_plot(
            &out.join(&name),
            &Figure {
                title: format!(
                    "PPV {which}: 5/50/95 % over {} soil members",
                    p.members.len()
                ),
                x_label: "distance from the road axis [m]".into(),
                y_label: format!("PPV {which} [mm/s]"),
                y_scale: Scale::Log,
                series,
            },
        )?;
        files.push(name);
    }
    Ok(files)
}

fn print_table(scenario: &Scenario, p: &SoilEnsemblePrediction, members: usize) {
    println!(
        "{} at {} m/s over {members} soil members ({} from the cache); sites {:.2} s, synthesis {:.2} s",
        scenario.source.vehicle.name(),
        scenario.source.speed_m_s,
        p.members_from_store(),
        p.timings.site_s,
        p.timings.synthesis_s
    );
    println!("{SPREAD_NOTE}");
    println!(
        "{:>8} {:>8} {:>8}  {:>10} {:>10} {:>10}  {:>10} {:>10} {:>10}",
        "x [m]",
        "y [m]",
        "depth [m]",
        "z 5 %",
        "z 50 %",
        "z 95 %",
        "vec 5 %",
        "vec 50 %",
        "vec 95 %"
    );
    println!("{:>28}  {:>65}", "", "PPV [mm/s]");
    for s in &p.summaries {
        let (z, v) = (s.ppv_quantiles_m_s.z, s.ppv_vector_quantiles_m_s);
        println!(
            "{:>8.2} {:>8.2} {:>8.2}  {:>10.3} {:>10.3} {:>10.3}  {:>10.3} {:>10.3} {:>10.3}",
            s.x_m,
            s.y_m,
            s.depth_m,
            z.p05 * MM_PER_M,
            z.p50 * MM_PER_M,
            z.p95 * MM_PER_M,
            v.p05 * MM_PER_M,
            v.p50 * MM_PER_M,
            v.p95 * MM_PER_M
        );
    }
}
