//! `summary.json` of `roadvib run`: the DESIGN.md contract (`{"receivers": [{"x_m", "y_m",
//! "depth_m", "ppv_m_s": {"x", "y", "z"}}, …], …}` in the scenario's receiver order, from the
//! library's [`roadvib::prediction::ReceiverSummary`]) and everything else a run should be
//! traceable by: the inputs' digests, the command line, timings, the output files and the
//! warnings; `kind`, `schema_version` and `units` ([`roadvib::outputs::RUN_SUMMARY`]).

use crate::output::{json_document, write_json};
use anyhow::Result;
use roadvib::outputs::RUN_SUMMARY;
use roadvib::response::octave::REFERENCE_VELOCITY_ISO_1683_M_S;
use roadvib::response::{ThirdOctaveBand, TAU_FAST_S};
use roadvib::{Prediction, Scenario};
use serde_json::{json, Value};
use std::path::Path;

/// The file name.
pub const SUMMARY_JSON: &str = "summary.json";

/// Wall-clock time of each stage of a run [s].
#[derive(Debug, Clone, Copy, Default)]
pub struct Timings {
    /// Reading and validating the scenario, and hashing the inputs.
    pub scenario_s: f64,
    /// The site's transfer functions: computed, or read from the cache.
    pub site_s: f64,
    /// Axle loads, moving-load synthesis, velocities and PPV.
    pub synthesis_s: f64,
    /// Spectra, one-third octaves, running RMS.
    pub post_processing_s: f64,
    /// Writing the CSV files.
    pub outputs_s: f64,
    /// Drawing the figures (0 without `--plot`).
    pub plots_s: f64,
    /// The verdicts of `[assessment]` and the set-back distances, with `assessment.json`
    /// (0 without either).
    pub assessment_s: f64,
    /// From the start of the run to the writing of `summary.json`.
    pub total_s: f64,
}

/// What describes a run beyond its results.
pub struct RunInfo<'a> {
    /// Stage timings.
    pub timings: Timings,
    /// Files written besides `summary.json`, relative to the output folder.
    pub outputs: &'a [String],
    /// Receivers drawn in the figures (`--plot`), if any.
    pub plotted_receivers: Option<&'a [usize]>,
    /// The checks before computing: the cost estimate goes into the summary.
    pub plan: &'a roadvib::prediction::Plan,
}

/// Writes `summary.json` into `dir`.
pub fn write_summary(
    dir: &Path,
    scenario: &Scenario,
    p: &Prediction,
    info: &RunInfo,
) -> Result<()> {
    let (source, site) = (&scenario.source, &scenario.site);
    let third_octave = p.post.band_range.map(|(first, last)| {
        json!({
            "first_band_nominal_hz": ThirdOctaveBand::new(first).nominal_hz,
            "last_band_nominal_hz": ThirdOctaveBand::new(last).nominal_hz,
            "n_bands": last - first + 1,
            "averaging_time_s": source.grid.duration_s(),
            "level_reference_m_s": REFERENCE_VELOCITY_ISO_1683_M_S,
        })
    });
    let t = info.timings;
    let command_line: Vec<String> = std::env::args_os()
        .map(|a| a.to_string_lossy().into_owned())
        .collect();
    let summary = json!({
        "receivers": p.receiver_summaries(),
        "axles": p.axles,
        "contact": p.contact.to_string(),
        "roadvib_version": env!("CARGO_PKG_VERSION"),
        "command_line": command_line,
        "input": scenario.file.display().to_string(),
        "inputs": inputs_json(scenario),
        "vehicle": source.vehicle.name(),
        "speed_m_s": source.speed_m_s,
        "x_source_m": site.x_source_m,
        "n_samples": source.grid.n,
        "dt_s": source.grid.dt_s,
        "site_from_cache": p.site_from_store,
        "running_rms": {
            "tau_s": TAU_FAST_S,
            "note": "v_eff(t)^2 = (1/tau) * integral of v(s)^2 exp(-(t - s)/tau) ds over s <= t, exponential 'fast' time weighting, the record preceded by rest; v_eff_max is its maximum over the record, kb_f_max the same after the DIN 4150-2 KB weighting (high-pass at 5.6 Hz)",
        },
        "third_octave": third_octave,
        "trrl": {
            "s": site.trrl_soil.s,
            "n": site.trrl_soil.n,
            "wheel_paths": "both",
            "note": if site.trrl_soil == roadvib::empirical::TrrlSoil::MEDIUM_STIFF_SAND {
                "report eq. (1.1) with the report's medium-stiff sandy soil (§3.5.2), the default: set [soil] trrl_s and trrl_n for another ground; null for buried receivers (the formula is for the ground surface) and profiles without one height"
            } else {
                "report eq. (1.1) with [soil] trrl_s and trrl_n as given; null for buried receivers (the formula is for the ground surface) and profiles without one height"
            },
        },
        "ppv": {
            "oversampling": roadvib::prediction::PPV_OVERSAMPLING,
            "note": "band-limited peak between samples: each record is interpolated by its own spectrum (zero-padded to 4 N samples) and the largest |v| of the interpolated record is taken; the largest sample of velocity_time.csv can be lower (by up to about 20 % for a short pulse at the Nyquist limit)",
        },
        "estimate": {
            "frequencies": info.plan.estimate.frequencies,
            "bem_solves": info.plan.estimate.bem_solves,
            "kx_terms": info.plan.estimate.kx_terms,
            "peak_memory_bytes": info.plan.estimate.memory.peak_bytes(),
            "critical_speed_m_s": info.plan.critical_speed_m_s,
        },
        "timings_s": {
            "scenario": t.scenario_s,
            "site": t.site_s,
            "synthesis": t.synthesis_s,
            "post_processing": t.post_processing_s,
            "outputs": t.outputs_s,
            "plots": t.plots_s,
            "assessment": t.assessment_s,
            "total": t.total_s,
        },
        "outputs": info.outputs,
        "plotted_receivers": info.plotted_receivers,
        "warnings": p.warnings.iter().map(roadvib::Warning::record).collect::<Vec<_>>(),
    });
    write_json(
        &dir.join(SUMMARY_JSON),
        &json_document(&RUN_SUMMARY, summary),
    )
}

/// The `inputs` object of a run's summary: the combined digest and every input file (the
/// scenario, a measured profile, the soil ensemble's members) with its SHA-256.
pub fn inputs_json(scenario: &Scenario) -> Value {
    let files: Vec<Value> = scenario
        .inputs
        .iter()
        .map(|f| {
            json!({"role": f.role, "path": f.path.display().to_string(),
                   "size_bytes": f.size_bytes, "sha256": f.sha256})
        })
        .collect();
    json!({
        "sha256": scenario.inputs_sha256(),
        "note": "sha256 of the lines '<file sha256>  <role>' (one per file, in this order, each ending in a newline): the same bytes give the same digest wherever the files lie",
        "files": files,
    })
}
