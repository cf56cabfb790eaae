//! `roadvib soil dispersion`, `roadvib soil green` (report §2.3, §4.4.3, §4.6.1), `roadvib
//! soil invert` ([`crate::cmd::soil_invert`]) `roadvib soil scpt` ([`crate::cmd::soil_scpt`]) and
//! `roadvib soil sasw` ([`crate::cmd::soil_sasw`]) and `roadvib soil damping`
//! ([`crate::cmd::soil_damping`]).

use crate::output::write_csv;
use crate::values::{parse_values, Values};
use anyhow::{bail, Context, Result};
use clap::{Args, Subcommand};
use roadvib::scenario::load_soil_file;
use roadvib::soil::{
    axisymmetric_green, rayleigh_dispersion, DispersionOptions, LayeredKernel, WavenumberGridParams,
};
use std::path::PathBuf;

/// Soil subcommands.
#[derive(Debug, Subcommand)]
pub enum SoilCommand {
    /// Rayleigh-wave dispersion of the layered soil: phase and group velocity per frequency.
    ///
    /// Columns: f_hz, c_phase_m_s, c_group_m_s of the fundamental mode, then
    /// mode<k>_c_phase_m_s, mode<k>_c_group_m_s for each higher mode (--modes); NaN where a
    /// mode does not exist (below its cut-off). Material damping is ignored; the profile must
    /// end in a half-space.
    Dispersion(DispersionArgs),
    /// Axisymmetric Green's functions: displacement at distance r per unit vertical harmonic
    /// point force (report §2.3, fig. 4.23 for table 4.7's soil models).
    ///
    /// Columns: f_hz, r_m, uz_re, uz_im, ur_re, ur_im: vertical (up) and radial (outwards)
    /// displacement [m] per unit upward force [N], with the Fourier convention
    /// f(ω) = ∫ f(t) exp(−iωt) dt. The wavenumber integrals use grids scaled to each frequency
    /// (defaults chosen by a convergence test); a warning is printed when a grid cannot
    /// resolve a receiver or a pole. Frequencies must be > 0 and the soil damped.
    Green(GreenArgs),
    /// A layered profile from an experimental dispersion curve (report §4.4.2–4.4.3, table
    /// 4.6): differential evolution over N layers on a half-space, the misfit weighted by the
    /// curve's σ, and the ensemble of models that fit within the data's uncertainty.
    ///
    /// Writes best_soil.toml (a [soil] table every roadvib command reads), fit.csv (f_hz,
    /// c_observed_m_s, c_fit_m_s), ensemble.csv (misfit, thickness<i>_m, cs<i>_m_s,
    /// cs_halfspace_m_s per accepted model, best first), vs_envelope.csv (V_s quantiles of
    /// the accepted models per depth), summary.json (misfit_rms_relative, vs30_m_s,
    /// models_accepted, …) and models/model_NN.toml (the 20 best accepted models).
    Invert(crate::cmd::soil_invert::InvertArgs),
    /// Interval velocities of a seismic cone penetration test (report §4.4.3, figs
    /// 4.15–4.16): per shot, the delay between the cone's two geophones (cross-correlation
    /// refined below one sample, or first-arrival picks) over the difference of the slant
    /// paths R = sqrt(z² + s²); shear waves from horizontal impacts, compression waves from
    /// vertical ones, Poisson's ratio where both are measured, and a layered model.
    ///
    /// Writes intervals.csv (depth_top_m, depth_bottom_m, vs_m_s, vp_m_s, poisson_ratio,
    /// delays and correlations), scpt_soil.toml (a [soil] table) and summary.json.
    Scpt(crate::cmd::soil_scpt::ScptArgs),
    /// The experimental dispersion curve of a SASW test (report §4.4.2–4.4.3): per receiver
    /// pair, the phase of the cross-spectrum averaged over the impacts, unwrapped, c = 2π f
    /// d / Δφ, kept where the coherence, the power and the wavelength filter (λ/3 < d < 2λ)
    /// allow; the set-ups combined per frequency bin with their scatter as σ.
    ///
    /// Writes dispersion.csv (f_hz, c_phase_m_s, sigma_m_s, mode: the input of soil invert),
    /// points.csv and summary.json.
    Sasw(crate::cmd::soil_sasw::SaswArgs),
    /// The material damping ratio from the attenuation of an impact's waves along a line of
    /// receivers (report §4.4.3): per frequency, the β (β_s = β_p in every material of the
    /// given elastic model) whose Green's functions decay over the receivers as the records'
    /// amplitudes do, the source spectrum eliminated; the mean over the frequencies with its
    /// standard error.
    ///
    /// Writes damping.csv (f_hz, beta, misfit, at_bound), damped_soil.toml (the model with
    /// that β) and summary.json (beta, beta_std_error, beta_scatter, …).
    Damping(crate::cmd::soil_damping::DampingArgs),
}

/// Arguments of `soil green`.
#[derive(Debug, Args)]
pub struct GreenArgs {
    /// TOML file with a [soil] table (a scenario file will do).
    #[arg(long)]
    soil: PathBuf,
    /// Receiver distances r [m]: a list (8,16,24) or start:stop:step.
    #[arg(long, value_parser = parse_values)]
    r_m: Values,
    /// Frequencies [Hz]: start:stop:step (e.g. 1:100:1) or a list.
    #[arg(long, value_parser = parse_values)]
    f_hz: Values,
    /// Depth of the point force [m] (0: at the surface; report §4.6.1's soil model 2 loads the
    /// interface between layers 1 and 2, at 0.46 m for table 4.7).
    #[arg(long, default_value_t = 0.0)]
    source_depth_m: f64,
    /// Depth of the receivers [m].
    #[arg(long, default_value_t = 0.0)]
    receiver_depth_m: f64,
    /// Output CSV file (a folder: green.csv inside it; missing folders are created).
    #[arg(long)]
    out: PathBuf,
}

/// Arguments of `soil dispersion`.
#[derive(Debug, Args)]
pub struct DispersionArgs {
    /// TOML file with a [soil] table (a scenario file will do).
    #[arg(long)]
    soil: PathBuf,
    /// Frequencies [Hz]: start:stop:step (e.g. 1:100:1) or a list (5,10,20).
    #[arg(long, value_parser = parse_values)]
    f_hz: Values,
    /// Number of modes (1 = fundamental only).
    #[arg(long, default_value_t = 1)]
    modes: usize,
    /// Output CSV file (a folder: dispersion.csv inside it; missing folders are created).
    #[arg(long)]
    out: PathBuf,
}

/// Runs a soil subcommand.
pub fn run(command: SoilCommand) -> Result<()> {
    match command {
        SoilCommand::Dispersion(args) => dispersion(args),
        SoilCommand::Green(args) => green(args),
        SoilCommand::Invert(args) => crate::cmd::soil_invert::invert_command(args),
        SoilCommand::Scpt(args) => crate::cmd::soil_scpt::scpt_command(args),
        SoilCommand::Sasw(args) => crate::cmd::soil_sasw::sasw_command(args),
        SoilCommand::Damping(args) => crate::cmd::soil_damping::damping_command(args),
    }
}

fn green(args: GreenArgs) -> Result<()> {
    let out = crate::outdir::file_target(&args.out, "green.csv")?;
    let soil = load_soil_file(&args.soil)?;
    let kernel = LayeredKernel::new(&soil, args.source_depth_m, args.receiver_depth_m)
        .context("--source-depth-m / --receiver-depth-m")?;
    let (r_m, f_hz) = (args.r_m.0, args.f_hz.0);
    let g = axisymmetric_green(&kernel, &r_m, &f_hz, &WavenumberGridParams::default())
        .with_context(|| format!("Green's functions of the soil of {}", args.soil.display()))?;
    for w in &g.info.warnings {
        eprintln!(
            "warning: Green's functions: {w}. Effect: that frequency's values are less accurate. To change: nearer receivers (--r-m) or lower frequencies (--f-hz) avoid it; no option refines this grid."
        );
    }
    let rows = (0..f_hz.len()).flat_map(|m| {
        let g = &g;
        let (f, r) = (&f_hz, &r_m);
        (0..r.len()).map(move |j| {
            let (uz, ur) = (g.uz[m][j], g.ur[m][j]);
            vec![f[m], r[j], uz.re, uz.im, ur.re, ur.im]
        })
    });
    let comments = vec![
        format!("roadvib {} soil green: {}", env!("CARGO_PKG_VERSION"), args.soil.display()),
        format!(
            "unit upward point force at depth {} m, receivers at depth {} m; displacement [m/N], up and outwards",
            args.source_depth_m, args.receiver_depth_m
        ),
    ];
    write_csv(
        &out,
        &comments,
        &["f_hz", "r_m", "uz_re", "uz_im", "ur_re", "ur_im"],
        rows,
    )?;
    eprintln!(
        "wrote {} ({} frequencies x {} receivers)",
        out.display(),
        f_hz.len(),
        r_m.len()
    );
    Ok(())
}

fn dispersion(args: DispersionArgs) -> Result<()> {
    let out = crate::outdir::file_target(&args.out, "dispersion.csv")?;
    let soil = load_soil_file(&args.soil)?;
    if args.modes == 0 {
        bail!("--modes 0: give at least 1");
    }
    let f_hz = args.f_hz.0;
    if f_hz.iter().any(|f| *f <= 0.0) {
        bail!("--f-hz: frequencies must be > 0");
    }
    let options = DispersionOptions {
        max_modes: args.modes,
        ..DispersionOptions::default()
    };
    let d = rayleigh_dispersion(&soil, &f_hz, &options)
        .with_context(|| format!("dispersion of the soil of {}", args.soil.display()))?;
    let mut header = vec![
        "f_hz".to_string(),
        "c_phase_m_s".into(),
        "c_group_m_s".into(),
    ];
    for k in 1..args.modes {
        header.push(format!("mode{k}_c_phase_m_s"));
        header.push(format!("mode{k}_c_group_m_s"));
    }
    let rows = f_hz.iter().map(|&f| {
        let mut row = vec![f];
        for k in 0..args.modes {
            let value = d.modes.get(k).and_then(|m| {
                m.frequency_hz
                    .iter()
                    .position(|&g| g == f)
                    .map(|i| (m.c_phase_m_s[i], m.c_group_m_s[i]))
            });
            let (c, g) = value.unwrap_or((f64::NAN, f64::NAN));
            row.extend([c, g]);
        }
        row
    });
    let comments = vec![
        format!(
            "roadvib {} soil dispersion: {}",
            env!("CARGO_PKG_VERSION"),
            args.soil.display()
        ),
        "Rayleigh modes of the undamped layered profile; NaN: the mode does not exist there".into(),
    ];
    let h: Vec<&str> = header.iter().map(String::as_str).collect();
    write_csv(&out, &comments, &h, rows)?;
    eprintln!("wrote {} ({} frequencies)", out.display(), f_hz.len());
    Ok(())
}
