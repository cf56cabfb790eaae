//! `roadvib soil damping`: the soil's material damping ratio from the attenuation of an
//! impact's waves along a line of receivers ([`roadvib::site_id::damping`]).

use crate::output::{json_document, write_atomic, write_csv_with_integers, write_json};
use anyhow::{Context, Result};
use clap::Args;
use roadvib::site_id::damping::config::DampingConfig;
use roadvib::site_id::damping::{estimate_damping, receiver_amplitudes};
use roadvib::site_id::profile::soil_toml;
use std::path::PathBuf;

/// Arguments of `soil damping`.
#[derive(Debug, Args)]
pub struct DampingArgs {
    /// TOML configuration: soil (a [soil] file: the elastic model, e.g. soil invert's
    /// best_soil.toml), files (one record file per impact, CSV, MiniSEED or SAC, every
    /// receiver a channel), [[receivers]] with channel and distance_m (3 or more), and
    /// optionally sample_rate_hz, f_min_hz (5), f_max_hz (100), max_frequencies (24),
    /// min_relative_power (1e-4), beta_min (0.002), beta_max (0.2). Paths relative to it.
    config: PathBuf,
    /// Output folder: damping.csv, damped_soil.toml, summary.json.
    #[arg(long)]
    out: PathBuf,
    /// Replace an output folder that holds files roadvib did not write.
    #[arg(long)]
    force: bool,
}

/// Runs `soil damping`.
pub fn damping_command(args: DampingArgs) -> Result<()> {
    crate::outdir::check_target(&args.out, args.force)?;
    crate::outdir::check_inputs_outside(&args.out, &[args.config.as_path()])?;
    let config = DampingConfig::from_path(&args.config)?;
    let soil_path = args
        .config
        .parent()
        .unwrap_or(std::path::Path::new("."))
        .join(&config.soil_file);
    crate::outdir::check_inputs_outside(&args.out, &[soil_path.as_path()])?;
    let (frequencies, amplitudes) = receiver_amplitudes(&config.records, &config.params)
        .with_context(|| args.config.display().to_string())?;
    let estimate = estimate_damping(
        &config.soil,
        &config.distances_m,
        &frequencies,
        &amplitudes,
        &config.params,
    )
    .with_context(|| args.config.display().to_string())?;
    let at_bound = estimate.points.iter().filter(|p| p.at_bound).count();
    if at_bound > 0 {
        eprintln!(
            "warning: at {at_bound} of {} frequencies the best damping ratio is at an end of [{}, {}]; they are left out of the mean. Effect: the estimate rests on the other frequencies. To change: widen beta_min/beta_max, or narrow f_min_hz/f_max_hz to where the records hold the waves",
            estimate.points.len(),
            config.params.beta_min,
            config.params.beta_max
        );
    }
    let staged = crate::outdir::Staged::new(&args.out, args.force)?;
    let out = staged.path().to_path_buf();
    let origin = format!(
        "roadvib {} soil damping: {}",
        env!("CARGO_PKG_VERSION"),
        args.config.display()
    );
    write_csv_with_integers(
        &out.join("damping.csv"),
        &[
            origin.clone(),
            "per frequency: the damping ratio beta (beta_s = beta_p in every material) whose Green's functions fit the amplitudes' decay best; misfit: RMS of the log-amplitude residuals; at_bound 1: no minimum inside the range (left out of the mean)".into(),
        ],
        &["f_hz", "beta", "misfit", "at_bound"],
        &["at_bound"],
        estimate.points.iter().map(|p| {
            vec![p.frequency_hz, p.beta, p.misfit, f64::from(u8::from(p.at_bound))]
        }),
    )?;
    let comments = vec![
        origin.clone(),
        format!(
            "the elastic model of {} with the damping ratio {:.5} ± {:.5} (standard error) in every material",
            config.soil_file.display(),
            estimate.beta,
            estimate.beta_std_error
        ),
    ];
    let text = soil_toml(&estimate.soil, &comments);
    write_atomic(&out.join("damped_soil.toml"), |w| {
        Ok(w.write_all(text.as_bytes())?)
    })?;
    let used = estimate.points.len() - at_bound;
    let body = serde_json::json!({
        "beta": estimate.beta,
        "beta_std_error": estimate.beta_std_error,
        "beta_scatter": estimate.beta_scatter,
        "frequencies_used": used,
        "frequencies_at_bound": at_bound,
        "f_range_hz": [
            frequencies.first().copied().unwrap_or(f64::NAN),
            frequencies.last().copied().unwrap_or(f64::NAN),
        ],
        "receivers": config.distances_m.len(),
        "impacts": config.records.len(),
        "note": "one equivalent damping ratio for every material (beta_s = beta_p): what the attenuation over the receivers' band resolves",
    });
    write_json(
        &out.join("summary.json"),
        &json_document(&roadvib::outputs::SOIL_DAMPING_SUMMARY, body),
    )?;
    staged.commit()?;
    eprintln!(
        "wrote {} (beta = {:.4} ± {:.4} from {used} frequencies, {} receivers, {} impacts)",
        args.out.display(),
        estimate.beta,
        estimate.beta_std_error,
        config.distances_m.len(),
        config.records.len()
    );
    Ok(())
}
