//! `roadvib run`: the prediction end to end (report §2.4, §3.5), through the library's
//! [`roadvib::predict`].

use crate::outdir::{check_inputs_outside, check_target, Staged};
use crate::output::write_atomic;
use crate::progress::{parse_memory, Progress, ProgressMode};
use crate::run_plots::{write_plots, MAX_PLOTTED_RECEIVERS};
use crate::run_summary::{write_summary, RunInfo, Timings};
use crate::run_tables::{
    write_third_octave, write_velocity_spectrum, write_velocity_time, THIRD_OCTAVE_CSV,
    VELOCITY_SPECTRUM_CSV, VELOCITY_TIME_CSV,
};
use anyhow::{bail, Result};
use clap::Args;
use roadvib::prediction::{plan, predict_planned, PlanOptions};
use roadvib::scenario::Scenario;
use roadvib::transfer::store::{default_dir, SiteStore};
use roadvib::units::MM_PER_M;
use roadvib::PredictOptions;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Arguments of `run` (documented on the subcommand).
#[derive(Debug, Args)]
pub struct RunArgs {
    /// Scenario file (TOML) with [vehicle], [profile], [road], [soil], [receivers] and
    /// optionally [computation]. With [computation] method = "stochastic" (a random road:
    /// profile shape "iso8608" or "measured") or "monte-carlo" (realizations = N, seed =
    /// S: N deterministic runs on seeded ISO 8608 records), run writes rms_time.csv (RMS
    /// velocity against time per receiver and component) and stochastic_summary.json
    /// (maximum RMS, expected peak and its standard deviation, one-third-octave RMS; Monte
    /// Carlo adds the PPV quantiles); --plot draws rms_time_{x,y,z}.png. With [soil]
    /// ensemble = "DIR" (every *.toml soil file there, e.g. soil invert's models/) or a list
    /// of files with weights, or [soil.uncertainty] (distributions of c_s, beta and
    /// thickness per layer, count, seed), run predicts every soil member and writes
    /// soil_ensemble_summary.json (per receiver the 5/50/95 % PPV, "ppv_quantiles_m_s",
    /// with 95 % intervals, and the [assessment] quantities' quantiles: the spread due to
    /// the soil alone), ppv_members.csv and soil_members.csv; --plot draws
    /// ppv_quantiles_{z,vector}.png.
    #[arg(conflicts_with = "example")]
    scenario: Option<PathBuf>,
    /// A built-in example: fe7-plateau (report §3.5.2) or fe7-joint (§3.5.3).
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
    /// Also write report.html: one self-contained file (figures inline as SVG, no network,
    /// readable without JavaScript) with the inputs and their SHA-256, the model and its
    /// assumptions, the PPV table, the verdicts, the map and set-back distances, the time
    /// histories, spectra and one-third octaves of up to 4 receivers, every warning and the
    /// roadvib version.
    #[arg(long)]
    report: bool,
    /// A PPV limit [mm/s] for the set-back distances of a receiver grid (largest component
    /// PPV), beside the standards of [assessment].
    #[arg(long)]
    ppv_limit_mm_s: Option<f64>,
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
    /// Print nothing but errors: no table, no notes, no warnings (summary.json still lists
    /// them), no progress.
    #[arg(long)]
    quiet: bool,
    /// Progress on stderr: auto (a bar on a terminal, plain lines elsewhere once a stage
    /// runs for more than 2 s), always (from the start of every stage), never.
    #[arg(long, value_enum, default_value_t = ProgressMode::Auto)]
    progress: ProgressMode,
    /// Refuse, before computing, a run whose memory estimate exceeds this size (8G, 512M,
    /// bytes); default: the machine's available memory.
    #[arg(long, value_parser = parse_memory)]
    max_memory: Option<u64>,
    /// Fail (exit code 1, nothing written) when the run raises any warning.
    #[arg(long)]
    warnings_as_errors: bool,
    /// Replace --out even when it is a folder with files roadvib did not write.
    #[arg(long)]
    force: bool,
}

/// The scenario of `args`: the file given, or a built-in example, whose text is returned to
/// be written into the output folder so that the run's inputs lie beside its results.
fn scenario(args: &RunArgs) -> Result<(Scenario, Option<(&'static str, &'static str)>)> {
    match (&args.scenario, &args.example) {
        (Some(p), None) => Ok((Scenario::from_path(p)?, None)),
        (None, Some(name)) => {
            let example = roadvib::scenario::examples::find(name)?;
            let (file, text) = (example.file, example.text);
            let path = args.out.join(file);
            Ok((
                Scenario::parse(text, Path::new("."), &path)?,
                Some((file, text)),
            ))
        }
        _ => bail!("give a SCENARIO file or --example NAME"),
    }
}

/// Runs `run`.
pub fn run(args: RunArgs) -> Result<()> {
    let t_start = Instant::now();
    let progress = Progress::new(args.quiet, args.progress);
    let mut timings = Timings::default();

    // The whole request is checked before anything is computed: the output folder, the
    // scenario, then the plan (admissibility, memory).
    check_target(&args.out, args.force)?;
    if let Some(path) = &args.scenario {
        check_inputs_outside(&args.out, &[path])?;
    }
    let t = Instant::now();
    let (scenario, example) = scenario(&args)?;
    timings.scenario_s = t.elapsed().as_secs_f64();
    let (source, site) = (&scenario.source, &scenario.site);
    if site.soil_uncertainty.is_some() && (args.report || args.ppv_limit_mm_s.is_some()) {
        bail!(
            "{}: --report and --ppv-limit-mm-s take one prediction; with a soil ensemble the run writes the 5/50/95 % levels of the PPV and of the [assessment] quantities (soil_ensemble_summary.json): run without them, or remove the soil's uncertainty",
            scenario.file.display()
        );
    }
    let defaults = PlanOptions::default();
    let plan = plan(
        &scenario,
        &PlanOptions {
            max_memory_bytes: args.max_memory.or(defaults.max_memory_bytes),
            ..defaults
        },
    )?;
    progress.note(&format!("estimate: {}", plan.estimate));
    if args.warnings_as_errors && !plan.warnings.is_empty() {
        let list: Vec<String> = plan.warnings.iter().map(|w| format!("  {w}")).collect();
        bail!(
            "--warnings-as-errors: the scenario raises {} warning(s):\n{}",
            list.len(),
            list.join("\n")
        );
    }
    let staged = Staged::new(&args.out, args.force)?;
    let out = staged.path().to_path_buf();

    let store = (!args.no_cache)
        .then(|| SiteStore::new(args.cache_dir.clone().unwrap_or_else(default_dir)));
    let mut outputs: Vec<String> = Vec::new();
    if let Some((file, text)) = example {
        write_atomic(&out.join(file), |o| {
            o.write_all(text.as_bytes())?;
            Ok(())
        })?;
        outputs.push(file.to_string());
    }
    if site.soil_uncertainty.is_some() {
        crate::run_soil_ensemble::run(
            &scenario,
            &crate::run_soil_ensemble::EnsembleRun {
                out: &out,
                results_in: &args.out,
                plot: args.plot,
                store: store.as_ref(),
                progress: &progress,
                quiet: args.quiet,
                plan: PlanOptions {
                    max_memory_bytes: args.max_memory.or(defaults.max_memory_bytes),
                    ..defaults
                },
                warnings_as_errors: args.warnings_as_errors,
            },
        )?;
        return staged.commit();
    }
    if source.method != roadvib::scenario::ComputationMethod::Deterministic {
        crate::run_stochastic::run(
            &scenario,
            &out,
            &args.out,
            args.plot,
            store.as_ref(),
            &progress,
            args.quiet,
        )?;
        return staged.commit();
    }
    let prediction = progress.observed(
        site.transfer_omegas().len(),
        "site transfer functions",
        "frequencies",
        |observer| {
            predict_planned(
                &scenario,
                &plan,
                &PredictOptions {
                    store: store.as_ref(),
                    progress: Some(observer),
                },
            )
        },
    )?;
    timings.site_s = prediction.timings.site_s;
    timings.synthesis_s = prediction.timings.synthesis_s;
    timings.post_processing_s = prediction.timings.post_processing_s;

    if args.warnings_as_errors && !prediction.warnings.is_empty() {
        let list: Vec<String> = prediction
            .warnings
            .iter()
            .map(|w| format!("  {w}"))
            .collect();
        bail!(
            "--warnings-as-errors: the run raised {} warning(s), nothing was written:\n{}",
            list.len(),
            list.join("\n")
        );
    }
    if !args.quiet {
        for w in &prediction.warnings {
            eprintln!("warning: {w}");
        }
    }

    let t = Instant::now();
    let title = format!(
        "roadvib {} run: {}",
        env!("CARGO_PKG_VERSION"),
        scenario.file.display()
    );
    let post = &prediction.post;
    progress.spinner("writing the tables", || -> Result<()> {
        write_velocity_time(&out, &title, &site.receivers, &prediction.velocity)?;
        outputs.push(VELOCITY_TIME_CSV.into());
        write_velocity_spectrum(&out, &title, &site.receivers, post)?;
        outputs.push(VELOCITY_SPECTRUM_CSV.into());
        if write_third_octave(&out, &title, &site.receivers, post)? {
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
            write_plots(&out, source, site, &prediction)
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
    let t = Instant::now();
    let assessment = crate::run_assessment::write_run_assessment(
        &out,
        &title,
        &scenario,
        &prediction,
        args.ppv_limit_mm_s,
        &mut outputs,
    )?;
    timings.assessment_s = t.elapsed().as_secs_f64();
    if args.plot {
        outputs.extend(crate::run_maps::write_map_pngs(
            &out,
            site,
            &prediction,
            assessment.as_ref(),
            args.ppv_limit_mm_s,
        )?);
    }
    if args.report {
        let warnings: Vec<String> = prediction.warnings.iter().map(|w| w.to_string()).collect();
        crate::report::write_report(
            &out,
            &scenario,
            &prediction,
            assessment.as_ref(),
            args.ppv_limit_mm_s,
            &warnings,
        )?;
        outputs.push(crate::report::REPORT_HTML.into());
    }
    timings.total_s = t_start.elapsed().as_secs_f64();
    write_summary(
        &out,
        &scenario,
        &prediction,
        &RunInfo {
            timings,
            outputs: &outputs,
            plotted_receivers: plotted.as_deref(),
            plan: &plan,
        },
    )?;
    staged.commit()?;

    if !args.quiet {
        println!(
            "{} at {} m/s; site {:.2} s{}, synthesis {:.2} s",
            source.vehicle.name(),
            source.speed_m_s,
            timings.site_s,
            if prediction.site_from_store {
                " (cached)"
            } else {
                ""
            },
            timings.synthesis_s
        );
        println!(
            "{:>8} {:>8} {:>8}  {:>10} {:>10} {:>10}  {:>10}",
            "x [m]", "y [m]", "depth [m]", "PPV x", "PPV y", "PPV z", "TRRL z"
        );
        println!("{:>28}  {:>32}  {:>10}", "", "[mm/s]", "[mm/s]");
        for ((r, p), trrl) in site
            .receivers
            .iter()
            .zip(&prediction.ppv)
            .zip(&prediction.trrl_ppv_z_m_s)
        {
            let trrl = trrl.map_or("-".to_string(), |v| format!("{:.2}", v * MM_PER_M));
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
        if let Some(report) = &assessment {
            crate::run_assessment::print_verdicts(report, MAX_PLOTTED_RECEIVERS);
        }
        println!("results in {}", args.out.display());
    }
    Ok(())
}
