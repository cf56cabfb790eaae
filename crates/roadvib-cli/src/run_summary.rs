//! `summary.json` of `roadvib run`: the DESIGN.md contract (`{"receivers": [{"x_m", "y_m",
//! "depth_m", "ppv_m_s": {"x", "y", "z"}}, …], …}` in the scenario's receiver order) and
//! everything else a run should be traceable by: criteria values, the inputs' digests, the
//! command line, timings, the output files and the warnings.

use crate::inputs::{combined_sha256, InputFile};
use crate::output::write_atomic;
use crate::post::{ComponentResults, PostProcessed};
use anyhow::Result;
use roadvib::prediction::{trrl_estimate_m_s, Prediction};
use roadvib::response::octave::REFERENCE_VELOCITY_ISO_1683_M_S;
use roadvib::response::{ThirdOctaveBand, TAU_FAST_S};
use roadvib::scenario::{SiteScenario, SourceScenario};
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
    /// `prediction::predict`: axle loads, moving-load synthesis, velocities and PPV.
    pub synthesis_s: f64,
    /// Spectra, one-third octaves, running RMS.
    pub post_processing_s: f64,
    /// Writing the CSV files.
    pub outputs_s: f64,
    /// Drawing the figures (0 without `--plot`).
    pub plots_s: f64,
    /// From the start of the run to the writing of `summary.json`.
    pub total_s: f64,
}

/// What describes a run beyond its results.
pub struct RunInfo<'a> {
    /// The scenario file read.
    pub scenario: &'a Path,
    /// Its digest and those of the files it references.
    pub inputs: &'a [InputFile],
    /// Whether the site's transfer functions came from the cache.
    pub site_from_cache: bool,
    /// Stage timings.
    pub timings: Timings,
    /// Files written besides `summary.json`, relative to the output folder.
    pub outputs: &'a [String],
    /// Receivers drawn in the figures (`--plot`), if any.
    pub plotted_receivers: Option<&'a [usize]>,
    /// Warnings of every stage.
    pub warnings: &'a [String],
}

fn xyz(c: &[ComponentResults; 3], f: impl Fn(&ComponentResults) -> f64) -> Value {
    json!({"x": f(&c[0]), "y": f(&c[1]), "z": f(&c[2])})
}

/// Writes `summary.json` into `dir`.
pub fn write_summary(
    dir: &Path,
    source: &SourceScenario,
    site: &SiteScenario,
    p: &Prediction,
    post: &PostProcessed,
    info: &RunInfo,
) -> Result<()> {
    let receivers: Vec<Value> = site
        .receivers
        .iter()
        .zip(&p.ppv)
        .zip(&post.receivers)
        .map(|((r, ppv), c)| {
            json!({
                "x_m": r.x_m, "y_m": r.y_m, "depth_m": r.depth_m,
                "ppv_m_s": {"x": ppv.x.ppv_m_s, "y": ppv.y.ppv_m_s, "z": ppv.z.ppv_m_s},
                "ppv_vector_m_s": ppv.vector_sum.ppv_m_s,
                "trrl_ppv_z_m_s": trrl_estimate_m_s(source, site.x_source_m, r),
                "v_eff_max_m_s": xyz(c, |s| s.running_rms.max_m_s),
                "v_eff_max_time_s": xyz(c, |s| s.running_rms.time_of_max_s),
                "kb_f_max_m_s": xyz(c, |s| s.kb_f.max_m_s),
                "energy_m2_s": xyz(c, |s| s.energy_m2_s),
            })
        })
        .collect();
    let third_octave = post.band_range.map(|(first, last)| {
        json!({
            "first_band_nominal_hz": ThirdOctaveBand::new(first).nominal_hz,
            "last_band_nominal_hz": ThirdOctaveBand::new(last).nominal_hz,
            "n_bands": last - first + 1,
            "averaging_time_s": source.grid.duration_s(),
            "level_reference_m_s": REFERENCE_VELOCITY_ISO_1683_M_S,
        })
    });
    let files: Vec<Value> = info
        .inputs
        .iter()
        .map(|f| {
            json!({"role": f.role, "path": f.path.display().to_string(),
                   "size_bytes": f.size_bytes, "sha256": f.sha256})
        })
        .collect();
    let t = info.timings;
    let command_line: Vec<String> = std::env::args_os()
        .map(|a| a.to_string_lossy().into_owned())
        .collect();
    let summary = json!({
        "receivers": receivers,
        "roadvib_version": env!("CARGO_PKG_VERSION"),
        "command_line": command_line,
        "input": info.scenario.display().to_string(),
        "inputs": {
            "sha256": combined_sha256(info.inputs),
            "note": "sha256 of the lines '<file sha256>  <role>' (one per file, in this order, each ending in a newline): the same bytes give the same digest wherever the files lie",
            "files": files,
        },
        "vehicle": source.vehicle.name(),
        "speed_m_s": source.speed_m_s,
        "x_source_m": site.x_source_m,
        "n_samples": source.grid.n,
        "dt_s": source.grid.dt_s,
        "site_from_cache": info.site_from_cache,
        "running_rms": {
            "tau_s": TAU_FAST_S,
            "note": "v_eff(t)^2 = (1/tau) * integral of v(s)^2 exp(-(t - s)/tau) ds over s <= t, exponential 'fast' time weighting, the record preceded by rest; v_eff_max is its maximum over the record, kb_f_max the same after the DIN 4150-2 KB weighting (high-pass at 5.6 Hz)",
        },
        "third_octave": third_octave,
        "trrl": {"s": 0.94, "n": -0.74, "wheel_paths": "both", "note": "report eq. (1.1), medium-stiff sandy soil (§3.5.2)"},
        "timings_s": {
            "scenario": t.scenario_s,
            "site": t.site_s,
            "synthesis": t.synthesis_s,
            "post_processing": t.post_processing_s,
            "outputs": t.outputs_s,
            "plots": t.plots_s,
            "total": t.total_s,
        },
        "outputs": info.outputs,
        "plotted_receivers": info.plotted_receivers,
        "warnings": info.warnings,
    });
    write_atomic(&dir.join(SUMMARY_JSON), |out| {
        writeln!(out, "{}", serde_json::to_string_pretty(&summary)?)?;
        Ok(())
    })
}
