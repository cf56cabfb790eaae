//! `roadvib run`: the prediction end to end (report §2.4, §3.5).

use crate::output::{ensure_dir, write_atomic, write_csv};
use anyhow::{bail, Context, Result};
use clap::Args;
use roadvib::prediction::{predict, site_grid_params, site_transfer_functions, trrl_estimate_m_s};
use roadvib::scenario::{load_site_scenario, load_source_scenario};
use std::path::{Path, PathBuf};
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
    /// Also draw PNG plots: PPV against distance with the TRRL estimate, and the vertical
    /// velocity time histories.
    #[arg(long)]
    plot: bool,
    /// Folder of the site cache (default: $ROADVIB_CACHE_DIR, else $XDG_CACHE_HOME/roadvib,
    /// else ~/.cache/roadvib). Delete the folder to clear the cache.
    #[arg(long)]
    cache_dir: Option<PathBuf>,
    /// Compute the site's transfer functions even if a cached copy exists, and store nothing.
    #[arg(long)]
    no_cache: bool,
    /// Print nothing but errors and warnings.
    #[arg(long)]
    quiet: bool,
}

/// Runs `run`.
pub fn run(args: RunArgs) -> Result<()> {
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
    let t0 = Instant::now();
    let source = load_source_scenario(&path)?;
    let site = load_site_scenario(&path)?;
    let grid = site_grid_params(&site, source.speed_m_s)?;
    let receivers = site.transfer_receivers();
    // The cache key: every input the transfer functions depend on, printed exactly.
    let key = format!(
        "roadvib {}\nsoil {:?}\nroad {:?}\nreceivers {:?}\nx_source_m {:?}\nn {} dt_s {:?}\ngrid {:?}",
        env!("CARGO_PKG_VERSION"),
        site.soil,
        site.road,
        receivers,
        site.x_source_m,
        site.grid.n,
        site.grid.dt_s,
        grid
    );
    let cache = (!args.no_cache).then(|| crate::cache::cache_dir(args.cache_dir.as_deref()));
    let cached = cache
        .as_deref()
        .and_then(|dir| crate::cache::load(dir, &key, &grid));
    let from_cache = cached.is_some();
    let tf = match cached {
        Some(tf) => tf,
        None => {
            let tf =
                site_transfer_functions(&site, &grid).context("transfer functions of the site")?;
            if let Some(dir) = cache.as_deref() {
                if let Err(e) = crate::cache::store(dir, &key, &tf) {
                    eprintln!("warning: the site cache could not be written: {e:#}");
                }
            }
            tf
        }
    };
    let t_site = t0.elapsed().as_secs_f64();
    let t1 = Instant::now();
    let prediction = predict(&source, &site, &tf)?;
    let t_synthesis = t1.elapsed().as_secs_f64();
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
    for w in &warnings {
        eprintln!("warning: {w}");
    }
    ensure_dir(&args.out)?;
    write_outputs(
        &args.out,
        &path,
        &source,
        &site,
        &prediction,
        &warnings,
        t_site,
        t_synthesis,
    )?;
    if args.plot {
        write_plots(&args.out, &source, &site, &prediction)?;
    }
    if !args.quiet {
        println!(
            "{} at {} m/s; site {:.2} s{}, synthesis {:.2} s",
            source.vehicle.name(),
            source.speed_m_s,
            t_site,
            if from_cache { " (cached)" } else { "" },
            t_synthesis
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

fn write_plots(
    dir: &Path,
    source: &roadvib::scenario::SourceScenario,
    site: &roadvib::scenario::SiteScenario,
    p: &roadvib::prediction::Prediction,
) -> Result<()> {
    use crate::plot::{line_plot, Figure, Scale, Series};
    let x: Vec<f64> = site.receivers.iter().map(|r| r.x_m).collect();
    let mm = |v: f64| v * MM_PER_M;
    let mut series = vec![
        Series {
            label: "PPV z".into(),
            x: &x,
            y: p.ppv.iter().map(|q| mm(q.z.ppv_m_s)).collect(),
        },
        Series {
            label: "PPV x".into(),
            x: &x,
            y: p.ppv.iter().map(|q| mm(q.x.ppv_m_s)).collect(),
        },
        Series {
            label: "PPV y".into(),
            x: &x,
            y: p.ppv.iter().map(|q| mm(q.y.ppv_m_s)).collect(),
        },
    ];
    let trrl: Vec<f64> = site
        .receivers
        .iter()
        .map(|r| trrl_estimate_m_s(source, site.x_source_m, r).map_or(f64::NAN, mm))
        .collect();
    if trrl.iter().any(|v| v.is_finite()) {
        series.push(Series {
            label: "TRRL eq. (1.1), z".into(),
            x: &x,
            y: trrl,
        });
    }
    line_plot(
        &dir.join("ppv_distance.png"),
        &Figure {
            title: format!(
                "Peak particle velocity, {} at {} m/s",
                source.vehicle.name(),
                source.speed_m_s
            ),
            x_label: "distance from the road axis x [m]".into(),
            y_label: "PPV [mm/s]".into(),
            y_scale: Scale::Log,
            series,
        },
    )?;
    let vz: Vec<&[f64]> = p.velocity.iter().map(|v| v[2].values.as_slice()).collect();
    let margin = (PLOT_MARGIN_S / source.grid.dt_s).ceil() as usize;
    let window = crate::plot::active_range(&vz, PLOT_WINDOW_FRACTION, margin);
    let times = source.grid.times_s()[window.clone()].to_vec();
    let series = site
        .receivers
        .iter()
        .zip(&p.velocity)
        .map(|(r, v)| Series {
            label: format!("x = {} m", r.x_m),
            x: &times,
            y: v[2].values[window.clone()].iter().map(|&u| mm(u)).collect(),
        })
        .collect();
    line_plot(
        &dir.join("velocity_z.png"),
        &Figure {
            title: "Vertical free-field velocity".into(),
            x_label: "time t [s]".into(),
            y_label: "v_z [mm/s]".into(),
            y_scale: Scale::Linear,
            series,
        },
    )
}

/// Velocities below this fraction of the peak are left out of the time plot's window.
const PLOT_WINDOW_FRACTION: f64 = 0.01;
/// Margin on both sides of the plotted window [s].
const PLOT_MARGIN_S: f64 = 0.5;

/// mm per m, for the human-facing table.
const MM_PER_M: f64 = 1e3;

#[allow(clippy::too_many_arguments)]
fn write_outputs(
    dir: &Path,
    scenario: &Path,
    source: &roadvib::scenario::SourceScenario,
    site: &roadvib::scenario::SiteScenario,
    p: &roadvib::prediction::Prediction,
    warnings: &[String],
    t_site: f64,
    t_synthesis: f64,
) -> Result<()> {
    let version = env!("CARGO_PKG_VERSION");
    let receivers: Vec<serde_json::Value> = site
        .receivers
        .iter()
        .zip(&p.ppv)
        .map(|(r, ppv)| {
            serde_json::json!({
                "x_m": r.x_m, "y_m": r.y_m, "depth_m": r.depth_m,
                "ppv_m_s": {"x": ppv.x.ppv_m_s, "y": ppv.y.ppv_m_s, "z": ppv.z.ppv_m_s},
                "ppv_vector_m_s": ppv.vector_sum.ppv_m_s,
                "trrl_ppv_z_m_s": trrl_estimate_m_s(source, site.x_source_m, r),
            })
        })
        .collect();
    let json = serde_json::json!({
        "receivers": receivers,
        "roadvib_version": version,
        "input": scenario.display().to_string(),
        "vehicle": source.vehicle.name(),
        "speed_m_s": source.speed_m_s,
        "x_source_m": site.x_source_m,
        "n_samples": source.grid.n,
        "dt_s": source.grid.dt_s,
        "trrl": {"s": 0.94, "n": -0.74, "wheel_paths": "both", "note": "report eq. (1.1), medium-stiff sandy soil (§3.5.2)"},
        "timings_s": {"site": t_site, "synthesis": t_synthesis},
        "warnings": warnings,
    });
    write_atomic(&dir.join("summary.json"), |out| {
        writeln!(out, "{}", serde_json::to_string_pretty(&json)?)?;
        Ok(())
    })?;
    let times = source.grid.times_s();
    let mut header = vec!["t_s".to_string()];
    for r in &site.receivers {
        for c in ["x", "y", "z"] {
            header.push(format!("v{c}_x{}_y{}_d{}_m_s", r.x_m, r.y_m, r.depth_m));
        }
    }
    let h: Vec<&str> = header.iter().map(String::as_str).collect();
    write_csv(
        &dir.join("velocity_time.csv"),
        &[
            format!("roadvib {version} run: {}", scenario.display()),
            "free-field particle velocity [m/s] per receiver, components x (across), y (along), z (up)".into(),
        ],
        &h,
        (0..times.len()).map(|j| {
            let mut row = vec![times[j]];
            for v in &p.velocity {
                row.extend(v.iter().map(|s| s.values[j]));
            }
            row
        }),
    )
}
