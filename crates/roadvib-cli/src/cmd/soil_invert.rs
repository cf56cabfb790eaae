//! `roadvib soil invert`: a layered profile from an experimental dispersion curve (report
//! §4.4.2–4.4.3, table 4.6), with the ensemble of profiles that fit as well
//! ([`roadvib::site_id`]).

use crate::output::{json_document, write_atomic, write_csv, write_json};
use anyhow::{bail, Context, Result};
use clap::Args;
use roadvib::site_id::bounds::{ParameterSpace, RawBounds};
use roadvib::site_id::effective::TwoReceiverSetup;
use roadvib::site_id::outputs::{
    ensemble_columns, ensemble_envelope, ensemble_row, fit_rows, InversionSummary, FIT_COLUMNS,
};
use roadvib::site_id::profile::soil_toml;
use roadvib::site_id::{invert, DispersionCurve, Forward, InversionOptions};
use std::path::PathBuf;

/// Accepted models written as `[soil]` files under `models/` (the best first); all of them
/// are rows of `ensemble.csv`.
const MODEL_FILES_MAX: usize = 20;

/// Step of the `V_s`-depth envelope \[m\].
const ENVELOPE_STEP_M: f64 = 0.25;

/// Arguments of `soil invert`.
#[derive(Debug, Args)]
pub struct InvertArgs {
    /// The experimental curve: CSV `f_hz,c_phase_m_s[,sigma_m_s][,mode]` (`#` comment lines
    /// allowed; σ missing: 5 % of c) or a geopsy gpdc dispersion text file.
    #[arg(long)]
    dispersion: PathBuf,
    /// Number of layers over the half-space.
    #[arg(long)]
    layers: usize,
    /// TOML file of bounds (per layer: thickness_m, cs_m_s, poisson_ratio, density_kg_m3 as a
    /// number (fixed) or [low, high]; the same for [halfspace]; damping_ratio,
    /// low_velocity_layers). What it leaves out comes from the curve: thickness λ_min/4 …
    /// λ_max/2, C_s 0.7 c_min … 1.5 c_max (half-space 0.7 c_min … 2 c_max), ν = 1/3 and
    /// ρ = 1900 kg/m³ fixed, damping 0.025, C_s not decreasing with depth.
    #[arg(long)]
    bounds: Option<PathBuf>,
    /// Seed of the search (the same seed gives the same result on any number of threads).
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Independent runs of the differential evolution.
    #[arg(long, default_value_t = 3)]
    runs: usize,
    /// Most generations per run.
    #[arg(long, default_value_t = 150)]
    generations: usize,
    /// Members per population (default max(30, 10 × free parameters)).
    #[arg(long)]
    population: Option<usize>,
    /// The theoretical curve: "modal" (each point's mode from the counted root search, the
    /// report's choice) or "effective" (the apparent phase velocity a two-receiver test
    /// measures, all modes summed between the receivers of --setups; every point is taken as
    /// that one curve).
    #[arg(long, default_value = "modal", value_parser = ["modal", "effective"])]
    forward: String,
    /// With --forward effective: the receiver pairs of the test as near:far distances from
    /// the source in m, comma-separated (e.g. 1:2,2:4,4:8), each with the wavelength filter
    /// λ/3 < d < 2λ of its spacing d.
    #[arg(long)]
    setups: Option<String>,
    /// Also draw fit.png (observed ± σ and fitted curve) and vs_profile.png (the best model's
    /// V_s against depth with the accepted models' envelope).
    #[arg(long)]
    plot: bool,
    /// Output folder: best_soil.toml, fit.csv, ensemble.csv, vs_envelope.csv, summary.json
    /// and models/model_NN.toml (the best accepted models).
    #[arg(long)]
    out: PathBuf,
    /// Replace an output folder that holds files roadvib did not write.
    #[arg(long)]
    force: bool,
}

/// Runs `soil invert`.
pub fn invert_command(args: InvertArgs) -> Result<()> {
    crate::outdir::check_target(&args.out, args.force)?;
    crate::outdir::check_inputs_outside(
        &args.out,
        &[&args.dispersion]
            .into_iter()
            .chain(args.bounds.as_ref())
            .map(|p| p.as_path())
            .collect::<Vec<_>>(),
    )?;
    let curve = DispersionCurve::read(&args.dispersion)?;
    let raw = match &args.bounds {
        Some(path) => RawBounds::from_path(path)?,
        None => RawBounds::default(),
    };
    let space = ParameterSpace::from_bounds(&raw, &curve, args.layers)
        .with_context(|| format!("--layers {}", args.layers))?;
    let forward = match (args.forward.as_str(), &args.setups) {
        ("effective", Some(text)) => Forward::Effective(parse_setups(text)?),
        ("effective", None) => bail!(
            "--forward effective needs --setups near:far,… (the receiver distances of the test, e.g. 1:2,2:4,4:8)"
        ),
        (_, Some(_)) => bail!("--setups is for --forward effective only"),
        _ => Forward::Modal,
    };
    let options = InversionOptions {
        seed: args.seed,
        population: args.population,
        generations: args.generations,
        runs: args.runs,
        forward,
    };
    let inversion = invert(&curve, &space, &options).context("inversion")?;
    if inversion.converged.iter().any(|c| !c) {
        eprintln!(
            "warning: {} of {} runs did not converge within {} generations. Effect: the best model may not be the best there is. To change: --generations larger, or fewer --layers",
            inversion.converged.iter().filter(|c| !**c).count(),
            inversion.converged.len(),
            args.generations
        );
    }
    let staged = crate::outdir::Staged::new(&args.out, args.force)?;
    let out = staged.path().to_path_buf();
    let version = env!("CARGO_PKG_VERSION");
    let origin = format!(
        "roadvib {version} soil invert: {} --layers {} --seed {} --forward {}{}",
        args.dispersion.display(),
        args.layers,
        args.seed,
        args.forward,
        args.setups
            .as_ref()
            .map_or(String::new(), |s| format!(" --setups {s}"))
    );
    let best = &inversion.best;
    let best_comments = vec![
        origin.clone(),
        format!(
            "best model: misfit {:.4} (σ-weighted RMS), {:.3e} relative RMS",
            best.misfit, inversion.misfit_rms_relative
        ),
    ];
    write_text(
        &out.join("best_soil.toml"),
        &soil_toml(&best.profile, &best_comments),
    )?;
    write_csv(
        &out.join("fit.csv"),
        std::slice::from_ref(&origin),
        &FIT_COLUMNS,
        fit_rows(&inversion).into_iter(),
    )?;
    let columns = ensemble_columns(args.layers);
    let column_names: Vec<&str> = columns.iter().map(String::as_str).collect();
    write_csv(
        &out.join("ensemble.csv"),
        &[
            origin.clone(),
            format!(
                "accepted models (misfit <= {:.4}), best first",
                inversion.threshold_misfit
            ),
        ],
        &column_names,
        inversion.ensemble.iter().map(ensemble_row),
    )?;
    let depth_max_m = (1.5
        * best
            .profile
            .layers()
            .iter()
            .map(|l| l.thickness_m)
            .sum::<f64>())
    .max(30.0);
    let depths: Vec<f64> = (0..=(depth_max_m / ENVELOPE_STEP_M).ceil() as usize)
        .map(|i| i as f64 * ENVELOPE_STEP_M)
        .collect();
    let envelope = ensemble_envelope(&inversion, &depths);
    write_csv(
        &out.join("vs_envelope.csv"),
        &[
            origin.clone(),
            "V_s of the accepted models per depth".into(),
        ],
        &[
            "depth_m",
            "vs_min_m_s",
            "vs_p05_m_s",
            "vs_p50_m_s",
            "vs_p95_m_s",
            "vs_max_m_s",
        ],
        (0..depths.len()).map(|i| {
            vec![
                envelope.depth_m[i],
                envelope.min_m_s[i],
                envelope.p05_m_s[i],
                envelope.p50_m_s[i],
                envelope.p95_m_s[i],
                envelope.max_m_s[i],
            ]
        }),
    )?;
    let models = out.join("models");
    std::fs::create_dir(&models)
        .with_context(|| format!("cannot create the folder {}", models.display()))?;
    for (i, member) in inversion.ensemble.iter().take(MODEL_FILES_MAX).enumerate() {
        let comments = vec![
            origin.clone(),
            format!("accepted model {} (misfit {:.4})", i + 1, member.misfit),
        ];
        write_text(
            &models.join(format!("model_{:02}.toml", i + 1)),
            &soil_toml(&member.profile, &comments),
        )?;
    }
    if args.plot {
        crate::soil_plots::write_inversion_plots(&out, &inversion, &envelope)?;
    }
    let summary = InversionSummary::of(&inversion);
    let body = serde_json::to_value(&summary).context("the summary")?;
    write_json(
        &out.join("summary.json"),
        &json_document(&roadvib::outputs::SOIL_INVERSION_SUMMARY, body),
    )?;
    staged.commit()?;
    eprintln!(
        "wrote {} (best misfit {:.3}, relative RMS {:.2} %, V_s30 {}, {} models accepted)",
        args.out.display(),
        best.misfit,
        100.0 * inversion.misfit_rms_relative,
        summary
            .vs30_m_s
            .map_or("undefined".to_string(), |v| format!("{v:.0} m/s")),
        summary.models_accepted
    );
    Ok(())
}

/// `near:far,…` receiver distances \[m\] as two-receiver set-ups.
fn parse_setups(text: &str) -> Result<Vec<TwoReceiverSetup>> {
    text.split(',')
        .map(|pair| {
            let (a, b) = pair
                .split_once(':')
                .with_context(|| format!("--setups {text}: {pair:?} is not near:far (e.g. 2:4)"))?;
            let parse = |v: &str| {
                v.trim()
                    .parse::<f64>()
                    .with_context(|| format!("--setups {text}: {v:?} is not a distance in m"))
            };
            TwoReceiverSetup::new(parse(a)?, parse(b)?)
                .with_context(|| format!("--setups {text}: {pair}"))
        })
        .collect()
}

fn write_text(path: &std::path::Path, text: &str) -> Result<()> {
    write_atomic(path, |out| Ok(out.write_all(text.as_bytes())?))
}
