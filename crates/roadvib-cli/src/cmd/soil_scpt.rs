//! `roadvib soil scpt`: interval velocities of a seismic cone penetration test, Poisson's
//! ratio and a layered model ([`roadvib::site_id::scpt`]).

use crate::output::{json_document, write_atomic, write_csv, write_json};
use anyhow::{Context, Result};
use clap::Args;
use roadvib::site_id::profile::{soil_toml, stacked_profile, vs30_m_s, vs_at_depth_m_s};
use roadvib::site_id::scpt::config::ScptConfig;
use roadvib::site_id::scpt::{interval_velocity, layered_model, profile_intervals, Wave};
use std::path::PathBuf;

/// Depth step of scpt_vs_sasw.csv \[m\].
const COMPARISON_STEP_M: f64 = 0.1;

/// Below this normalised correlation the two records of a shot are said not to look alike.
const LOW_CORRELATION: f64 = 0.7;

/// Arguments of `soil scpt`.
#[derive(Debug, Args)]
pub struct ScptArgs {
    /// TOML configuration: source_offset_m, geophone_spacing_m (1), method
    /// ("cross-correlation" or "first-arrival"), upper_channel/lower_channel ("upper",
    /// "lower"), and [[shots]] with depth_m (the upper geophone), wave ("s" or "p") and file
    /// (CSV, MiniSEED or SAC, relative to the configuration).
    config: PathBuf,
    /// A [soil] file from the surface waves (e.g. soil invert's best_soil.toml of the SASW
    /// curve): also write scpt_vs_sasw.csv (V_s of both per depth over the cone's range) and
    /// combined_soil.toml, the SCPT model down to the deepest interval's bottom and the SASW
    /// model below it (report §4.4.3, fig. 4.16).
    #[arg(long)]
    sasw_soil: Option<PathBuf>,
    /// Output folder: intervals.csv, scpt_soil.toml, summary.json (and with --sasw-soil
    /// scpt_vs_sasw.csv, combined_soil.toml).
    #[arg(long)]
    out: PathBuf,
    /// Replace an output folder that holds files roadvib did not write.
    #[arg(long)]
    force: bool,
}

/// Runs `soil scpt`.
pub fn scpt_command(args: ScptArgs) -> Result<()> {
    crate::outdir::check_target(&args.out, args.force)?;
    crate::outdir::check_inputs_outside(
        &args.out,
        &[args.config.as_path()]
            .into_iter()
            .chain(args.sasw_soil.as_deref())
            .collect::<Vec<_>>(),
    )?;
    let config = ScptConfig::from_path(&args.config)?;
    let sasw = args
        .sasw_soil
        .as_deref()
        .map(roadvib::scenario::load_soil_file)
        .transpose()?;
    let mut intervals = Vec::with_capacity(config.shots.len());
    for shot in &config.shots {
        let interval = interval_velocity(
            shot,
            config.source_offset_m,
            config.method,
            config.max_delay_s,
        )
        .with_context(|| args.config.display().to_string())?;
        if interval.correlation < LOW_CORRELATION {
            eprintln!(
                "warning: the {} shot at {} m: its two records correlate at {:.2} only. Effect: the delay may not be that of one arrival. To change: check the records (trigger, channels), or use method = \"first-arrival\"",
                if shot.wave == Wave::S { "S" } else { "P" },
                shot.depth_upper_m,
                interval.correlation
            );
        }
        intervals.push(interval);
    }
    let profile = profile_intervals(&intervals);
    let model = layered_model(
        &profile,
        config.poisson_ratio,
        config.density_kg_m3,
        config.damping_ratio,
    )
    .with_context(|| format!("the layered model of {}", args.config.display()))?;
    let cone_depth_m = profile.last().map_or(0.0, |p| p.depth_bottom_m);
    let combined = sasw
        .as_ref()
        .map(|lower| stacked_profile(&model, cone_depth_m, lower))
        .transpose()
        .context("the combined SCPT and SASW model")?;
    let staged = crate::outdir::Staged::new(&args.out, args.force)?;
    let out = staged.path().to_path_buf();
    let origin = format!(
        "roadvib {} soil scpt: {}",
        env!("CARGO_PKG_VERSION"),
        args.config.display()
    );
    let delay = |top: f64, bottom: f64, wave: Wave| {
        intervals
            .iter()
            .find(|i| i.depth_top_m == top && i.depth_bottom_m == bottom && i.wave == wave)
            .map_or([f64::NAN; 2], |i| [i.delay_s, i.correlation])
    };
    write_csv(
        &out.join("intervals.csv"),
        &[
            origin.clone(),
            format!(
                "interval velocities (R2 - R1)/dt, R = sqrt(z^2 + s^2), s = {} m; NaN: no shot of that wave",
                config.source_offset_m
            ),
        ],
        &[
            "depth_top_m",
            "depth_bottom_m",
            "vs_m_s",
            "vp_m_s",
            "poisson_ratio",
            "delay_s_s",
            "delay_p_s",
            "correlation_s",
            "correlation_p",
        ],
        profile.iter().map(|p| {
            let [ds, cs] = delay(p.depth_top_m, p.depth_bottom_m, Wave::S);
            let [dp, cp] = delay(p.depth_top_m, p.depth_bottom_m, Wave::P);
            vec![
                p.depth_top_m,
                p.depth_bottom_m,
                p.vs_m_s.unwrap_or(f64::NAN),
                p.vp_m_s.unwrap_or(f64::NAN),
                p.poisson_ratio().unwrap_or(f64::NAN),
                ds,
                dp,
                cs,
                cp,
            ]
        }),
    )?;
    let comments = vec![
        origin.clone(),
        "layers to each interval's bottom with its velocities; the deepest interval's as the half-space".into(),
    ];
    let text = soil_toml(&model, &comments);
    write_atomic(&out.join("scpt_soil.toml"), |w| {
        Ok(w.write_all(text.as_bytes())?)
    })?;
    let mut vs_difference = None;
    if let (Some(sasw), Some(combined), Some(path)) = (&sasw, &combined, &args.sasw_soil) {
        let depths: Vec<f64> = (0..)
            .map(|i| i as f64 * COMPARISON_STEP_M)
            .take_while(|z| *z < cone_depth_m)
            .collect();
        let rows: Vec<Vec<f64>> = depths
            .iter()
            .map(|&z| {
                let at = |s| vs_at_depth_m_s(s, z).unwrap_or(f64::NAN);
                vec![z, at(&model), at(sasw)]
            })
            .collect();
        let n = rows.len().max(1) as f64;
        vs_difference = Some(
            (rows
                .iter()
                .map(|r| (r[2] / r[1] - 1.0).powi(2))
                .sum::<f64>()
                / n)
                .sqrt(),
        );
        write_csv(
            &out.join("scpt_vs_sasw.csv"),
            &[
                origin.clone(),
                format!("V_s of the SCPT model and of {} per depth", path.display()),
            ],
            &["depth_m", "vs_scpt_m_s", "vs_sasw_m_s"],
            rows.into_iter(),
        )?;
        let text = soil_toml(
            combined,
            &[
                origin.clone(),
                format!(
                    "the SCPT model to {cone_depth_m} m (the deepest interval's bottom), {} below",
                    path.display()
                ),
            ],
        );
        write_atomic(&out.join("combined_soil.toml"), |w| {
            Ok(w.write_all(text.as_bytes())?)
        })?;
    }
    let body = serde_json::json!({
        "vs_difference_rms_relative": vs_difference,
        "intervals": profile.len(),
        "shots": intervals.len(),
        "vs30_m_s": vs30_m_s(&model),
        "vs_range_m_s": [
            profile.iter().filter_map(|p| p.vs_m_s).fold(f64::INFINITY, f64::min),
            profile.iter().filter_map(|p| p.vs_m_s).fold(f64::NEG_INFINITY, f64::max),
        ],
        "source_offset_m": config.source_offset_m,
    });
    write_json(
        &out.join("summary.json"),
        &json_document(&roadvib::outputs::SOIL_SCPT_SUMMARY, body),
    )?;
    staged.commit()?;
    eprintln!(
        "wrote {} ({} intervals from {} shots)",
        args.out.display(),
        profile.len(),
        intervals.len()
    );
    Ok(())
}
