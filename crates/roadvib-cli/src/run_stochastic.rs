//! `roadvib run` for `[computation] method = "stochastic"` or `"monte-carlo"`: calls
//! [`roadvib::prediction::predict_statistics`] and writes `rms_time.csv`,
//! `stochastic_summary.json` and, with `--plot`, the RMS envelopes against time.

use crate::output::{json_document, write_csv, write_json};
use crate::plot::{line_plot, Figure, Scale, Series};
use crate::progress::Progress;
use crate::run_tables::receiver_tag;
use anyhow::{anyhow, Result};
use roadvib::prediction::{
    predict_statistics, StochasticMethod, StochasticOptions, StochasticPrediction,
};
use roadvib::scenario::Scenario;
use roadvib::transfer::store::SiteStore;
use roadvib::units::MM_PER_M;
use roadvib::{Component, PredictOptions};
use std::path::Path;

/// RMS velocity against time.
pub const RMS_TIME_CSV: &str = "rms_time.csv";
/// The per-receiver statistics.
pub const STOCHASTIC_SUMMARY_JSON: &str = "stochastic_summary.json";

/// Runs the statistical method of `scenario` and writes its files into `out` (the staging
/// folder of `results_in`, [`crate::outdir::Staged`]).
pub fn run(
    scenario: &Scenario,
    out: &Path,
    results_in: &Path,
    plot: bool,
    store: Option<&SiteStore>,
    progress: &Progress,
    quiet: bool,
) -> Result<()> {
    let site = &scenario.site;
    let realizations = match scenario.source.method {
        roadvib::scenario::ComputationMethod::MonteCarlo { realizations, .. } => realizations,
        _ => 0,
    };
    let prediction = progress
        .observed(
            site.transfer_omegas().len(),
            "site transfer functions",
            "frequencies",
            |observer| {
                let bar = progress.bar(realizations.max(1), "Monte Carlo", "realizations");
                let advance = |done: usize, _total: usize| bar.set_position(done as u64);
                let result = predict_statistics(
                    scenario,
                    &StochasticOptions {
                        predict: PredictOptions {
                            store,
                            progress: Some(observer),
                        },
                        realizations: (realizations > 0)
                            .then_some(&advance as &dyn roadvib::progress::Observer),
                        band_rms_time: false,
                    },
                );
                bar.finish_and_clear();
                result
            },
        )
        .ok_or_else(|| anyhow!("the deterministic method is not a statistical one"))??;
    if !quiet {
        for w in &prediction.warnings {
            eprintln!("warning: {w}");
        }
    }
    let title = format!(
        "roadvib {} run ({}): {}",
        env!("CARGO_PKG_VERSION"),
        method_name(prediction.method),
        scenario.file.display()
    );
    write_rms_time(out, &title, &prediction)?;
    let mut outputs = vec![
        RMS_TIME_CSV.to_string(),
        STOCHASTIC_SUMMARY_JSON.to_string(),
    ];
    if plot {
        outputs.extend(write_rms_plots(out, &prediction)?);
    }
    let mut summary = serde_json::json!({
        "method": method_name(prediction.method),
        "inputs": crate::run_summary::inputs_json(scenario),
        "speed_m_s": scenario.source.speed_m_s,
        "dt_s": prediction.grid.dt_s,
        "n_samples": prediction.grid.n,
        "site_from_store": prediction.site_from_store,
        "timings_s": {"site": prediction.timings.site_s, "statistics": prediction.timings.synthesis_s},
        "warnings": prediction.warnings.iter().map(|w| w.to_string()).collect::<Vec<_>>(),
        "outputs": outputs,
        "receivers": prediction.receiver_summaries(),
    });
    if let (Some(n), Some(map)) = (prediction.realizations, summary.as_object_mut()) {
        map.insert("realizations".into(), n.into());
    }
    write_json(
        &out.join(STOCHASTIC_SUMMARY_JSON),
        &json_document(&roadvib::outputs::STOCHASTIC_SUMMARY, summary),
    )?;
    if !quiet {
        print_table(scenario, &prediction);
        println!("results in {}", results_in.display());
    }
    Ok(())
}

fn method_name(method: StochasticMethod) -> &'static str {
    match method {
        StochasticMethod::Stochastic => "stochastic",
        StochasticMethod::MonteCarlo => "monte-carlo",
    }
}

/// `rms_time.csv`: `t_s`, then `rms_v{x,y,z}_<receiver>_m_s`; Monte Carlo adds the standard
/// error of each column, `se_v{x,y,z}_<receiver>_m_s`.
fn write_rms_time(out: &Path, title: &str, p: &StochasticPrediction) -> Result<()> {
    let mut header = vec!["t_s".to_string()];
    for r in &p.receivers {
        for c in Component::ALL {
            header.push(format!("rms_v{c}_{}_m_s", receiver_tag(r)));
        }
    }
    if p.rms_std_error_m_s.is_some() {
        for r in &p.receivers {
            for c in Component::ALL {
                header.push(format!("se_v{c}_{}_m_s", receiver_tag(r)));
            }
        }
    }
    let h: Vec<&str> = header.iter().map(String::as_str).collect();
    let times = p.grid.times_s();
    let what = match p.method {
        StochasticMethod::Stochastic => {
            "RMS particle velocity sigma_v(t) of the random road [m/s] (the stochastic route)"
                .to_string()
        }
        StochasticMethod::MonteCarlo => format!(
            "ensemble RMS particle velocity of {} realizations [m/s], then its standard error",
            p.realizations.unwrap_or(0)
        ),
    };
    write_csv(
        &out.join(RMS_TIME_CSV),
        &[
            title.to_string(),
            what,
            "components x (across), y (along), z (up)".into(),
        ],
        &h,
        (0..times.len()).map(|j| {
            let mut row = vec![times[j]];
            for rms in &p.rms_velocity_m_s {
                row.extend(rms.iter().map(|s| s[j]));
            }
            if let Some(se) = &p.rms_std_error_m_s {
                for e in se {
                    row.extend(e.iter().map(|s| s[j]));
                }
            }
            row
        }),
    )
}

/// `rms_time_{x,y,z}.png`: the RMS envelope of every receiver against time.
fn write_rms_plots(out: &Path, p: &StochasticPrediction) -> Result<Vec<String>> {
    let times = p.grid.times_s();
    let mut files = Vec::new();
    for (ci, c) in Component::ALL.iter().enumerate() {
        let name = format!("rms_time_{c}.png");
        let series = p
            .receivers
            .iter()
            .zip(&p.rms_velocity_m_s)
            .map(|(r, rms)| Series {
                label: format!("x = {} m, y = {} m, depth {} m", r.x_m, r.y_m, r.depth_m),
                x: &times,
                y: rms[ci].iter().map(|s| s * MM_PER_M).collect(),
            })
            .collect();
        line_plot(
            &out.join(&name),
            &Figure {
                title: format!("RMS particle velocity v{c} ({})", method_name(p.method)),
                x_label: "t [s]".into(),
                y_label: format!("RMS v{c} [mm/s]"),
                y_scale: Scale::Linear,
                series,
            },
        )?;
        files.push(name);
    }
    Ok(files)
}

fn print_table(scenario: &Scenario, p: &StochasticPrediction) {
    println!(
        "{} at {} m/s, {}{}; site {:.2} s{}, statistics {:.2} s",
        scenario.source.vehicle.name(),
        scenario.source.speed_m_s,
        method_name(p.method),
        p.realizations
            .map_or(String::new(), |n| format!(" ({n} realizations)")),
        p.timings.site_s,
        if p.site_from_store { " (cached)" } else { "" },
        p.timings.synthesis_s
    );
    println!(
        "{:>8} {:>8} {:>8}  {:>10} {:>10} {:>10}  {:>10} {:>10}",
        "x [m]", "y [m]", "depth [m]", "RMSmax x", "RMSmax y", "RMSmax z", "E[peak] z", "sd peak z"
    );
    println!("{:>28}  {:>54}", "", "[mm/s]");
    for (r, peaks) in p.receivers.iter().zip(&p.peaks) {
        println!(
            "{:>8.2} {:>8.2} {:>8.2}  {:>10.4} {:>10.4} {:>10.4}  {:>10.4} {:>10.4}",
            r.x_m,
            r.y_m,
            r.depth_m,
            peaks[0].rms_max_m_s * MM_PER_M,
            peaks[1].rms_max_m_s * MM_PER_M,
            peaks[2].rms_max_m_s * MM_PER_M,
            peaks[2].expected_peak_m_s * MM_PER_M,
            peaks[2].peak_std_m_s * MM_PER_M
        );
    }
}
