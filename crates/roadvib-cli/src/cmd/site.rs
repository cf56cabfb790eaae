//! `roadvib site transfer`: the road–free-field transfer functions of a site (report §2.3).

use crate::output::{json_document, write_csv, write_json, write_npy, NpyData};
use anyhow::{bail, Context, Result};
use clap::{Args, Subcommand};
use num_complex::Complex64;
use roadvib::scenario::SiteScenario;
use roadvib::transfer::transfer_functions;
use std::f64::consts::PI;
use std::path::PathBuf;
use std::time::Instant;

/// Site subcommands.
#[derive(Debug, Subcommand)]
pub enum SiteCommand {
    /// Road–free-field transfer functions h̃_zi(x, k_y, z, ω) (eq. 2.33) and the soil
    /// impedance K̃_s(k_y, ω) (eq. 2.30) by boundary elements on the road–soil interface.
    ///
    /// Reads [soil], [road], [receivers] and [computation] from the scenario, and from
    /// [vehicle] lateral_position_m (x_S, where the unit pulse acts across the road; default 0)
    /// and speed_m_s (the k_y step 2π df / v that the moving-load step needs; or
    /// --speed-m-s). Frequencies are the record's one-sided f_m = m df, m = 1 … N/2 (ω = 0 is
    /// not computed); k_y runs from 0 up to where the transfer functions have decayed
    /// (negative k_y follow by parity: x, z even, y odd). Writes to --out:
    /// soil_impedance.csv (f_hz, ky_rad_m, kzz_re, kzz_im, kyy_re, kyy_im: vertical [N/m²]
    /// and rocking [N m/(rad m)] terms), transfer.csv (f_hz, ky_rad_m, x_m, depth_m, then re/im
    /// of h_zx, h_zy, h_zz [m/N per m]), the same as NumPy arrays (transfer.npy: complex128
    /// (rows, 3) = h_zx, h_zy, h_zz; transfer_axes.npy: float64 (rows, 4) = f_hz, ky_rad_m,
    /// x_m, depth_m; soil_impedance.npy: complex128 (rows, 2); soil_impedance_axes.npy:
    /// float64 (rows, 2) = f_hz, ky_rad_m), impulse_responses.csv (t_s and h_zx, h_zy, h_zz
    /// [m/N s] per receiver at y = 0, for inspection) and site_summary.json. A progress bar
    /// on stderr follows the frequencies.
    Transfer(TransferArgs),
}

/// Arguments of `site transfer`.
#[derive(Debug, Args)]
pub struct TransferArgs {
    /// Scenario file (TOML).
    #[arg(long)]
    scenario: PathBuf,
    /// Vehicle speed for the k_y step [m/s] (overrides [vehicle] speed_m_s).
    #[arg(long)]
    speed_m_s: Option<f64>,
    /// Output folder.
    #[arg(long)]
    out: PathBuf,
    /// Print nothing but errors (no warnings, no progress).
    #[arg(long)]
    quiet: bool,
    /// Progress on stderr: auto, always or never (see `roadvib run --help`).
    #[arg(long, value_enum, default_value_t = crate::progress::ProgressMode::Auto)]
    progress: crate::progress::ProgressMode,
    /// Refuse, before computing, a site whose memory estimate exceeds this size (8G, 512M);
    /// default: the machine's available memory.
    #[arg(long, value_parser = crate::progress::parse_memory)]
    max_memory: Option<u64>,
    /// Replace --out even when it is a folder with files roadvib did not write.
    #[arg(long)]
    force: bool,
}

/// Runs a site subcommand.
pub fn run(command: SiteCommand) -> Result<()> {
    match command {
        SiteCommand::Transfer(args) => transfer(args),
    }
}

fn transfer(args: TransferArgs) -> Result<()> {
    crate::outdir::check_target(&args.out, args.force)?;
    let site = SiteScenario::from_path(&args.scenario)?;
    if site.soil_uncertainty.is_some() {
        bail!(
            "{}: [soil] ensemble or [soil.uncertainty]: site transfer tabulates one soil; give a scenario with one soil (a member's file, or the nominal soil without the uncertainty)",
            args.scenario.display()
        );
    }
    roadvib::prediction::plan::check_site(&site)?;
    let speed = match (args.speed_m_s, site.speed_m_s) {
        (Some(v), _) | (None, Some(v)) => v,
        (None, None) => bail!(
            "{}: the k_y step needs a speed: give [vehicle] speed_m_s or --speed-m-s",
            args.scenario.display()
        ),
    };
    if !(speed.is_finite() && speed > 0.0) {
        bail!("--speed-m-s {speed}: the vehicle speed must be finite and > 0");
    }
    let grid = roadvib::prediction::site_grid_params(&site, speed)?;
    let defaults = roadvib::prediction::PlanOptions::default();
    let estimate = roadvib::prediction::plan::estimate(&site, &grid, defaults.threads);
    roadvib::prediction::plan::check_memory(
        &estimate,
        args.max_memory.or(defaults.max_memory_bytes),
    )?;
    let progress = crate::progress::Progress::new(args.quiet, args.progress);
    progress.note(&format!("estimate: {estimate}"));
    let staged = crate::outdir::Staged::new(&args.out, args.force)?;
    let out = staged.path().to_path_buf();
    let start = Instant::now();
    let omegas = site.transfer_omegas();
    let request = site.transfer_request(&omegas, grid);
    let tf = progress
        .observed(
            omegas.len(),
            "site transfer functions",
            "frequencies",
            |o| transfer_functions(&request, Some(o)),
        )
        .with_context(|| {
            format!(
                "transfer functions of the site of {}",
                args.scenario.display()
            )
        })?;
    let seconds = start.elapsed().as_secs_f64();
    if !args.quiet {
        for w in &tf.info.warnings {
            eprintln!("warning: {}", roadvib::Warning::Transfer(w.clone()));
        }
    }
    let version = env!("CARGO_PKG_VERSION");
    let origin = args.scenario.display().to_string();
    let n_r = tf.n_receivers();
    let f_hz = |w: usize| tf.omega[w] / (2.0 * PI);

    // Soil impedance.
    let mut imp_axes = Vec::new();
    let mut imp = Vec::new();
    for w in 0..tf.omega.len() {
        for j in 0..tf.n_ky[w] {
            imp_axes.extend([f_hz(w), tf.ky(j)]);
            // Computed here (transfer_functions), not read from the store: always held.
            let Some(kk_s) = tf.soil_impedance(w, j) else {
                bail!(
                    "the transfer functions hold no soil impedance (a table from the site store)"
                );
            };
            imp.extend(kk_s);
        }
    }
    let comments = vec![
        format!("roadvib {version} site transfer: {origin}"),
        "soil impedance K_s(k_y, w) of the road-soil interface, eq. (2.30): diagonal terms (vertical, rocking)".into(),
    ];
    write_csv(
        &out.join("soil_impedance.csv"),
        &comments,
        &["f_hz", "ky_rad_m", "kzz_re", "kzz_im", "kyy_re", "kyy_im"],
        imp_axes
            .chunks(2)
            .zip(imp.chunks(2))
            .map(|(a, k)| vec![a[0], a[1], k[0].re, k[0].im, k[1].re, k[1].im]),
    )?;
    let n_imp = imp.len() / 2;
    write_npy(
        &out.join("soil_impedance.npy"),
        &[n_imp, 2],
        NpyData::C128(&imp),
    )?;
    write_npy(
        &out.join("soil_impedance_axes.npy"),
        &[n_imp, 2],
        NpyData::F64(&imp_axes),
    )?;

    // Transfer functions.
    let mut axes = Vec::with_capacity(tf.values.len() * 4);
    let mut values: Vec<Complex64> = Vec::with_capacity(tf.values.len() * 3);
    for w in 0..tf.omega.len() {
        for j in 0..tf.n_ky[w] {
            for (r, rec) in tf.receivers.iter().enumerate() {
                axes.extend([f_hz(w), tf.ky(j), rec.x_m, rec.depth_m]);
                values.extend(tf.value(w, j, r));
            }
        }
    }
    let rows = axes.len() / 4;
    let comments = vec![
        format!("roadvib {version} site transfer: {origin}"),
        format!(
            "transfer functions h_zi(x, k_y, z, w), eq. (2.33): displacement i per unit upward pulse at x_S = {} m on the road [m/N per m]; k_y >= 0 (x, z even, y odd in k_y)",
            tf.x_source_m
        ),
    ];
    write_csv(
        &out.join("transfer.csv"),
        &comments,
        &[
            "f_hz", "ky_rad_m", "x_m", "depth_m", "hzx_re", "hzx_im", "hzy_re", "hzy_im", "hzz_re",
            "hzz_im",
        ],
        axes.chunks(4).zip(values.chunks(3)).map(|(a, h)| {
            vec![
                a[0], a[1], a[2], a[3], h[0].re, h[0].im, h[1].re, h[1].im, h[2].re, h[2].im,
            ]
        }),
    )?;
    write_npy(
        &out.join("transfer.npy"),
        &[rows, 3],
        NpyData::C128(&values),
    )?;
    write_npy(
        &out.join("transfer_axes.npy"),
        &[rows, 4],
        NpyData::F64(&axes),
    )?;

    // Impulse responses at y = 0, for inspection.
    let responses: Vec<_> = (0..n_r)
        .map(|r| tf.impulse_response(r, 0.0, site.grid))
        .collect::<Result<_, _>>()?;
    let times = site.grid.times_s();
    let mut header = vec!["t_s".to_string()];
    for rec in &tf.receivers {
        for c in ["x", "y", "z"] {
            header.push(format!("h_z{c}_x{}_d{}", rec.x_m, rec.depth_m));
        }
    }
    let h: Vec<&str> = header.iter().map(String::as_str).collect();
    write_csv(
        &out.join("impulse_responses.csv"),
        &[
            format!("roadvib {version} site transfer: {origin}"),
            "impulse responses h_zi(x, y = 0, z, t) [m/N s] (cos^2-tapered band limit; hysteretic damping makes them slightly acausal)".into(),
        ],
        &h,
        (0..times.len()).map(|j| {
            let mut row = vec![times[j]];
            for resp in &responses {
                row.extend(resp.iter().map(|s| s.values[j]));
            }
            row
        }),
    )?;

    let json = serde_json::json!({
        "roadvib_version": version,
        "input": origin,
        "x_source_m": tf.x_source_m,
        "speed_m_s": speed,
        "ky_step_rad_m": tf.ky_step_rad_m,
        "n_frequencies": tf.omega.len(),
        "n_ky_total": tf.n_ky.iter().sum::<usize>(),
        "receivers": site.receivers.iter().map(|r| serde_json::json!({"x_m": r.x_m, "y_m": r.y_m, "depth_m": r.depth_m})).collect::<Vec<_>>(),
        "compute_seconds": seconds,
        "warnings": tf.info.warnings.iter().map(|w| w.to_string()).collect::<Vec<_>>(),
    });
    write_json(
        &out.join("site_summary.json"),
        &json_document(&roadvib::outputs::SITE_SUMMARY, json),
    )?;
    staged.commit()?;
    if !args.quiet {
        println!(
            "{} frequencies x {} k_y (total) x {} receivers in {seconds:.2} s; results in {}",
            tf.omega.len(),
            tf.n_ky.iter().sum::<usize>(),
            n_r,
            args.out.display()
        );
    }
    Ok(())
}
