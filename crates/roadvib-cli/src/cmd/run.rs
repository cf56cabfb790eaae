//! `roadvib run`: the prediction end to end (report §2.4, §3.5).

use crate::output::{ensure_dir, write_atomic};
use crate::progress::Progress;
use crate::run_plots::{write_plots, MAX_PLOTTED_RECEIVERS};
use crate::run_summary::{write_summary, RunInfo, Timings};
use crate::run_tables::{
    write_third_octave, write_velocity_spectrum, write_velocity_time, THIRD_OCTAVE_CSV,
    VELOCITY_SPECTRUM_CSV, VELOCITY_TIME_CSV,
};
use anyhow::{bail, Context, Result};
use clap::Args;
use roadvib::prediction::{predict, site_grid_params, trrl_estimate_m_s};
use roadvib::scenario::{load_site_scenario, load_source_scenario, SiteScenario};
use roadvib::transfer::{TransferError, TransferFunctions, TransferGridParams};
use std::path::PathBuf;
use std::time::Instant;

/// Built-in examples of `run`: (name, file in `examples/`, its text).
pub const EXAMPLES: [(&str, &str, &str); 1] = [(
    "fe7-plateau",
    "plateau_volvo_fe7.toml",
    include_str!("../../../../examples/plateau_volvo_fe7.toml"),
)];

/// Arguments of `run` (documented on the subcommand).
#[derive(Debug, Args)]
pub struct RunArgs {
    /// Scenario file (TOML) with [vehicle], [profile], [road], [soil], [receivers] and
    /// optionally [computation].
    #[arg(conflicts_with = "example")]
    scenario: Option<PathBuf>,
    /// A built-in example: fe7-plateau (report §3.5.2).
    #[arg(long)]
    example: Option<String>,
    /// Output folder.
    #[arg(long)]
    out: PathBuf,
    /// Also draw PNG figures: ppv_distance.png (PPV against distance, with the TRRL
    /// estimate), velocity_z.png (v_z of all receivers), velocity_rNN_xXm_yYm_dDm.png (v_x,
    /// v_y, v_z of receiver NN, counted from 0 in the scenario's order),
    /// velocity_spectrum_{x,y,z}.png (|v(f)| of all receivers, per component) and
    /// third_octave_z.png (band levels of v_z). With more than 12 receivers only 12, evenly
    /// spaced from the first to the last, get a figure of their own and a curve in the
    /// figures of all receivers (a note on stderr says so, summary.json lists them as
    /// plotted_receivers); the CSV files hold every receiver.
    #[arg(long)]
    plot: bool,
    /// Folder of the site cache (default: $ROADVIB_CACHE_DIR, else $XDG_CACHE_HOME/roadvib,
    /// else ~/.cache/roadvib). Delete the folder to clear the cache. The site (soil, road,
    /// receivers, grid) is stored without the speed: an entry serves every speed whose k_y
    /// step 2π df / v is a whole multiple of its own (v/2, v/3, …), and every speed when the
    /// scenario fixes [computation] image_distance_m.
    #[arg(long)]
    cache_dir: Option<PathBuf>,
    /// Compute the site's transfer functions even if a cached copy exists, and store nothing.
    #[arg(long)]
    no_cache: bool,
    /// Print nothing but errors and warnings: no table, no notes, no progress bar (the bar
    /// is also hidden when stderr is not a terminal).
    #[arg(long)]
    quiet: bool,
}

/// Runs `run`.
pub fn run(args: RunArgs) -> Result<()> {
    let t_start = Instant::now();
    let progress = Progress::new(args.quiet);
    let (path, _tmp) = match (&args.scenario, &args.example) {
        (Some(p), None) => (p.clone(), None),
        (None, Some(name)) => {
            let Some((_, file, text)) = EXAMPLES.iter().find(|(n, _, _)| n == name) else {
                let names: Vec<&str> = EXAMPLES.iter().map(|(n, _, _)| *n).collect();
                bail!(
                    "--example {name}: unknown; built-in examples are {}",
                    names.join(", ")
                );
            };
            // The loaders read files: the example is written to the output folder first.
            ensure_dir(&args.out)?;
            let p = args.out.join(file);
            write_atomic(&p, |out| {
                out.write_all(text.as_bytes())?;
                Ok(())
            })?;
            (p, Some(()))
        }
        _ => bail!("give a SCENARIO file or --example NAME"),
    };
    let mut timings = Timings::default();

    let t = Instant::now();
    let source = load_source_scenario(&path)?;
    let site = load_site_scenario(&path)?;
    let inputs = crate::inputs::input_files(&path)?;
    timings.scenario_s = t.elapsed().as_secs_f64();

    let t = Instant::now();
    let grid = site_grid_params(&site, source.speed_m_s)?;
    let (tf, from_cache) = site_transfer_cached(&args, &site, &grid, || {
        crate::progress::site_transfer_functions(&progress, &site, &grid)
    })?;
    timings.site_s = t.elapsed().as_secs_f64();

    let t = Instant::now();
    let prediction = progress.spinner("moving-load synthesis", || predict(&source, &site, &tf))?;
    timings.synthesis_s = t.elapsed().as_secs_f64();

    let t = Instant::now();
    let post = progress.spinner("spectra, one-third octaves, running RMS", || {
        crate::post::post_process(&prediction.velocity)
    })?;
    timings.post_processing_s = t.elapsed().as_secs_f64();

    let mut warnings: Vec<String> = prediction.axle_loads.warnings.clone();
    warnings.extend(tf.info.warnings.iter().map(|w| format!("transfer: {w:?}")));
    warnings.extend(
        prediction
            .response
            .info
            .warnings
            .iter()
            .map(|w| format!("synthesis: {w:?}")),
    );
    warnings.extend(post.warnings.iter().cloned());
    if post.band_range.is_none() {
        warnings.push(format!(
            "no one-third-octave band is resolved by the record (df = {} Hz, f_max = {} Hz): {THIRD_OCTAVE_CSV} not written",
            source.grid.df_hz(),
            source.grid.f_max_hz()
        ));
    }
    for w in &warnings {
        eprintln!("warning: {w}");
    }

    ensure_dir(&args.out)?;
    let t = Instant::now();
    let title = format!(
        "roadvib {} run: {}",
        env!("CARGO_PKG_VERSION"),
        path.display()
    );
    let mut outputs: Vec<String> = Vec::new();
    progress.spinner("writing the tables", || -> Result<()> {
        write_velocity_time(&args.out, &title, &site.receivers, &prediction.velocity)?;
        outputs.push(VELOCITY_TIME_CSV.into());
        write_velocity_spectrum(&args.out, &title, &site.receivers, &post)?;
        outputs.push(VELOCITY_SPECTRUM_CSV.into());
        if write_third_octave(&args.out, &title, &site.receivers, &post)? {
            outputs.push(THIRD_OCTAVE_CSV.into());
        }
        Ok(())
    })?;
    timings.outputs_s = t.elapsed().as_secs_f64();

    let mut plotted = None;
    if args.plot {
        let n = site.receivers.len();
        if n > MAX_PLOTTED_RECEIVERS && !args.quiet {
            eprintln!(
                "note: {n} receivers: figures for {MAX_PLOTTED_RECEIVERS} of them, evenly spaced (indices in summary.json, plotted_receivers); the CSV files hold all"
            );
        }
        let t = Instant::now();
        let (files, chosen) = progress.spinner("drawing the figures", || {
            write_plots(&args.out, &source, &site, &prediction, &post)
        })?;
        timings.plots_s = t.elapsed().as_secs_f64();
        outputs.extend(
            files
                .iter()
                .filter_map(|f| f.file_name())
                .map(|f| f.to_string_lossy().into_owned()),
        );
        plotted = Some(chosen);
    }
    timings.total_s = t_start.elapsed().as_secs_f64();
    write_summary(
        &args.out,
        &source,
        &site,
        &prediction,
        &post,
        &RunInfo {
            scenario: &path,
            inputs: &inputs,
            site_from_cache: from_cache,
            timings,
            outputs: &outputs,
            plotted_receivers: plotted.as_deref(),
            warnings: &warnings,
        },
    )?;

    if !args.quiet {
        println!(
            "{} at {} m/s; site {:.2} s{}, synthesis {:.2} s",
            source.vehicle.name(),
            source.speed_m_s,
            timings.site_s,
            if from_cache { " (cached)" } else { "" },
            timings.synthesis_s
        );
        println!(
            "{:>8} {:>8} {:>8}  {:>10} {:>10} {:>10}  {:>10}",
            "x [m]", "y [m]", "depth [m]", "PPV x", "PPV y", "PPV z", "TRRL z"
        );
        println!("{:>28}  {:>32}  {:>10}", "", "[mm/s]", "[mm/s]");
        for (r, p) in site.receivers.iter().zip(&prediction.ppv) {
            let trrl = trrl_estimate_m_s(&source, site.x_source_m, r)
                .map_or("-".to_string(), |v| format!("{:.2}", v * MM_PER_M));
            println!(
                "{:>8.2} {:>8.2} {:>8.2}  {:>10.3} {:>10.3} {:>10.3}  {:>10}",
                r.x_m,
                r.y_m,
                r.depth_m,
                p.x.ppv_m_s * MM_PER_M,
                p.y.ppv_m_s * MM_PER_M,
                p.z.ppv_m_s * MM_PER_M,
                trrl
            );
        }
        println!("results in {}", args.out.display());
    }
    Ok(())
}

/// The site's transfer functions from the cache, or computed by `compute` and stored; and
/// whether they came from the cache.
fn site_transfer_cached(
    args: &RunArgs,
    site: &SiteScenario,
    grid: &TransferGridParams,
    compute: impl FnOnce() -> Result<TransferFunctions, TransferError>,
) -> Result<(TransferFunctions, bool)> {
    let receivers = site.transfer_receivers();
    // The cache key: every input the transfer functions depend on, printed exactly, but the
    // k_y step (an entry serves every whole multiple of its step: crate::cache).
    let key_grid = TransferGridParams {
        ky_step_rad_m: 0.0,
        ..*grid
    };
    let key = format!(
        "roadvib {}\nsoil {:?}\nroad {:?}\nreceivers {:?}\nx_source_m {:?}\nn {} dt_s {:?}\ngrid {:?}",
        env!("CARGO_PKG_VERSION"),
        site.soil,
        site.road,
        receivers,
        site.x_source_m,
        site.grid.n,
        site.grid.dt_s,
        key_grid
    );
    let cache = (!args.no_cache).then(|| crate::cache::cache_dir(args.cache_dir.as_deref()));
    let cached = cache
        .as_deref()
        .and_then(|dir| crate::cache::load(dir, &key, grid));
    let from_cache = cached.is_some();
    let tf = match cached {
        Some(tf) => tf,
        None => {
            let tf = compute().context("transfer functions of the site")?;
            if let Some(dir) = cache.as_deref() {
                if let Err(e) = crate::cache::store(dir, &key, &tf) {
                    eprintln!("warning: the site cache could not be written: {e:#}");
                }
            }
            tf
        }
    };
    Ok((tf, from_cache))
}

/// mm per m, for the human-facing table.
const MM_PER_M: f64 = 1e3;
