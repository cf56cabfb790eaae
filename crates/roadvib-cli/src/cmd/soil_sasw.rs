//! `roadvib soil sasw`: the experimental dispersion curve from impact records at receiver
//! pairs ([`roadvib::site_id::sasw`]), ready for `roadvib soil invert`.

use crate::output::{json_document, write_atomic, write_csv, write_json};
use anyhow::{Context, Result};
use clap::Args;
use roadvib::site_id::sasw::config::SaswConfig;
use roadvib::site_id::sasw::{combined_curve, polynomial_curve, setup_points};
use std::path::PathBuf;

/// Arguments of `soil sasw`.
#[derive(Debug, Args)]
pub struct SaswArgs {
    /// TOML configuration: near_channel/far_channel ("near", "far"), the filters
    /// (min_coherence 0.9, min_relative_power 1e-6, λ/3 < d < 2λ, f_min_hz 1, f_max_hz 200,
    /// bins_per_octave 12), [[setups]] with spacing_m and files (one per impact; CSV,
    /// MiniSEED or SAC, relative to the configuration) and/or [[lines]] of receivers with
    /// channels, distances_m, files and pairs ("all" or "adjacent"), and polynomial_degree
    /// for a smoothed curve (the report's is 5).
    config: PathBuf,
    /// Output folder: dispersion.csv (f_hz, c_phase_m_s, sigma_m_s, mode: the input of soil
    /// invert), dispersion_polynomial.csv (with polynomial_degree), points.csv (every kept
    /// point of every set-up) and summary.json.
    #[arg(long)]
    out: PathBuf,
    /// Replace an output folder that holds files roadvib did not write.
    #[arg(long)]
    force: bool,
}

/// Runs `soil sasw`.
pub fn sasw_command(args: SaswArgs) -> Result<()> {
    crate::outdir::check_target(&args.out, args.force)?;
    crate::outdir::check_inputs_outside(&args.out, &[args.config.as_path()])?;
    let config = SaswConfig::from_path(&args.config)?;
    let mut points = Vec::new();
    let mut empty = Vec::new();
    for (i, setup) in config.setups.iter().enumerate() {
        let kept = setup_points(setup, i, &config.params)
            .with_context(|| args.config.display().to_string())?;
        if kept.is_empty() {
            empty.push(format!("{i} (d = {} m)", setup.spacing_m));
        }
        points.extend(kept);
    }
    if !empty.is_empty() {
        eprintln!(
            "warning: {} of {} set-ups keep no point: {}. Effect: they add nothing to the curve. To change: check their records, or widen the filters (min_coherence, the wavelength limits, f_min_hz/f_max_hz)",
            empty.len(),
            config.setups.len(),
            empty.join(", ")
        );
    }
    let curve = combined_curve(&points, &config.params)
        .with_context(|| format!("the dispersion curve of {}", args.config.display()))?;
    let smooth = config
        .polynomial_degree
        .map(|degree| polynomial_curve(&curve, degree))
        .transpose()
        .with_context(|| format!("the polynomial curve of {}", args.config.display()))?;
    let staged = crate::outdir::Staged::new(&args.out, args.force)?;
    let out = staged.path().to_path_buf();
    let origin = format!(
        "roadvib {} soil sasw: {}",
        env!("CARGO_PKG_VERSION"),
        args.config.display()
    );
    let comments = vec![
        origin.clone(),
        format!(
            "mean and scatter of the set-ups' points per 1/{} octave",
            config.params.bins_per_octave
        ),
    ];
    let text = curve.to_csv(&comments);
    write_atomic(&out.join("dispersion.csv"), |w| {
        Ok(w.write_all(text.as_bytes())?)
    })?;
    if let (Some(smooth), Some(degree)) = (&smooth, config.polynomial_degree) {
        let text = smooth.to_csv(&[
            origin.clone(),
            format!(
                "dispersion.csv smoothed by a polynomial of degree {degree} in ln f (ordinary least squares; the points' sigma kept)"
            ),
        ]);
        write_atomic(&out.join("dispersion_polynomial.csv"), |w| {
            Ok(w.write_all(text.as_bytes())?)
        })?;
    }
    write_csv(
        &out.join("points.csv"),
        &[
            origin,
            "every point kept by the coherence, power and wavelength filters".into(),
        ],
        &[
            "setup",
            "spacing_m",
            "f_hz",
            "c_phase_m_s",
            "phase_rad",
            "coherence",
        ],
        points.iter().map(|p| {
            vec![
                p.setup as f64,
                config.setups[p.setup].spacing_m,
                p.frequency_hz,
                p.c_phase_m_s,
                p.phase_rad,
                p.coherence,
            ]
        }),
    )?;
    let f: Vec<f64> = curve.points().iter().map(|p| p.frequency_hz).collect();
    let body = serde_json::json!({
        "setups": config.setups.len(),
        "points_kept": points.len(),
        "curve_points": f.len(),
        "f_range_hz": [f.first(), f.last()],
    });
    write_json(
        &out.join("summary.json"),
        &json_document(&roadvib::outputs::SOIL_SASW_SUMMARY, body),
    )?;
    staged.commit()?;
    eprintln!(
        "wrote {} ({} points of {} set-ups, a curve of {} points)",
        args.out.display(),
        points.len(),
        config.setups.len(),
        f.len()
    );
    Ok(())
}
