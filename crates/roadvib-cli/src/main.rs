//! The `roadvib` command: a thin shell over the `roadvib` library. Arguments are parsed here,
//! inputs go through the library's validated types, results are written by [`output`] and
//! [`plot`]; no physics lives in this crate.

mod cmd;
mod identify_plots;
mod measure_plots;
mod measure_tables;
mod outdir;
mod output;
mod plot;
mod point_plot;
mod progress;
mod report;
mod run_assessment;
mod run_maps;
mod run_plots;
mod run_soil_ensemble;
mod run_stochastic;
mod run_summary;
mod run_tables;
mod soil_plots;
mod sweep_plots;
mod sweep_tables;
mod values;

use clap::{Parser, Subcommand};
use std::process::ExitCode;

/// roadvib: ground vibrations caused by road traffic.
///
/// Units are SI (m, s, kg, N, Hz) unless a name says otherwise; z points up and forces on the
/// road are positive upwards, so the static axle loads are negative.
#[derive(Debug, Parser)]
#[command(name = "roadvib", version, about, long_about)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Predict the free-field vibration of a vehicle passage: axle loads, site transfer
    /// functions, moving-load synthesis, peak particle velocities (report §2.4, §3.5).
    ///
    /// Prints the PPV table with the TRRL estimate of eq. (1.1) and writes to --out
    /// (receivers in the scenario's order; columns named by component and position, e.g.
    /// vz_x8_y0_d0_m_s; CSV files begin with # lines saying what they hold):
    ///
    /// summary.json: {"receivers": [{"x_m", "y_m", "depth_m", "ppv_m_s": {"x", "y", "z"},
    /// "ppv_vector_m_s" (PPV of the vector sum), "trrl_ppv_z_m_s", "v_eff_max_m_s" and
    /// "v_eff_max_time_s" (running RMS, τ = 0.125 s exponential), "kb_f_max_m_s" (DIN 4150-2
    /// KB_F,max), "energy_m2_s" (Σ v² dt of each record)}, …], "inputs" (SHA-256 of the scenario's bytes and of a measured profile's
    /// CSV, and their combination), "roadvib_version", "command_line", "site_from_cache",
    /// "timings_s" (scenario, site, synthesis = axle loads + moving-load synthesis + PPV,
    /// post_processing, outputs, plots, total),
    /// "third_octave" (band range), "outputs", "warnings", …}; written last.
    ///
    /// velocity_time.csv: t_s, then the particle velocity v_x, v_y, v_z [m/s] per receiver.
    ///
    /// velocity_spectrum.csv: f_hz (0 … f_max in steps df), then |v(f)| [m/s per Hz = m] per
    /// receiver and component: the one-sided amplitude of v(f) = ∫ v(t) exp(−i2πft) dt of
    /// the records above.
    ///
    /// third_octave.csv: one-third-octave bands (base-10, IEC 61260-1): band_index, nominal_hz,
    /// centre_hz, lower_hz, upper_hz, then per receiver and component the band energy
    /// [(m/s)² s], the RMS over the record [m/s] and its level [dB re 1e-9 m/s]; bands from 1
    /// Hz (or the lowest band two frequency bins wide) to the highest band below f_max.
    ///
    /// With [assessment] in the scenario (or --ppv-limit-mm-s): assessment.json, {"note",
    /// "receivers": [{"x_m", "y_m", "depth_m", "results": [{"standard", "quantity",
    /// "component", "value", "unit", "limits", "limit", "verdict", "band", "margin",
    /// "note"}]}], "setback_m": [{"standard", "y_m", "distance_m", "status"}]}, and a verdict
    /// table on stdout. Predictions are free-field values: foundation, floor and room values
    /// need a building transfer not modelled here.
    ///
    /// [receivers] grid = { x_m = [start, stop, step], y_m = [start, stop, step], depth_m = 0 }
    /// evaluates a map at the cost of its distinct x values: ppv_map.csv (x_m, y_m, depth_m,
    /// ppv_x_m_s, ppv_y_m_s, ppv_z_m_s, ppv_vector_m_s per grid point) and the set-back
    /// distance per standard and grid line in assessment.json ("status": distance,
    /// passes-everywhere, never-passes or undecided).
    ///
    /// With --plot, PNG figures (see --plot). Progress on stderr follows the site's transfer
    /// functions (--progress; hidden with --quiet); a cost estimate is printed first.
    ///
    /// Before computing, the run is checked (library: roadvib::prediction::plan): the output
    /// folder (a file, or a folder with files roadvib did not write, is refused unless
    /// --force), the scenario, an undamped soil, receivers on the road surface, a record or
    /// time step that cannot hold the passage or resolve the vehicle, a speed at or above the
    /// site's critical speed (the slowest surface-wave phase velocity), and the memory
    /// estimate against --max-memory. The results are written into a fresh folder beside
    /// --out that replaces it only when complete. Omitting [computation] n_samples lets
    /// roadvib choose the shortest record (a power of two) that holds the passage and the
    /// waves to the farthest receiver.
    ///
    /// Tyre contact ([vehicle] contact): "linear" (default) is the report's FRF route, whose
    /// tyre force may turn positive (a warning names the axle and the time); "unilateral"
    /// integrates the vehicle in time with tyres that can leave the road (Newmark, events at
    /// lift-off and landing); a hysteretic suspension (the FE7's) is replaced there by the
    /// equivalent viscous damper at each axle's axle-hop frequency, which a warning states.
    /// summary.json gets per axle the peak dynamic load and the lift-off intervals ("axles").
    ///
    /// The site's transfer functions are cached on disk under a hash of exactly the site
    /// inputs (soil, road, receivers, x_S, grid, k_y step, so the speed too): a run that
    /// changes only the vehicle or the profile reuses them.
    Run(cmd::run::RunArgs),
    /// Verdicts of the vibration standards on velocity records (DIN 4150-3, DIN 4150-2, SBR A
    /// and B, NS 8176, FTA, BS 6472-1).
    ///
    /// Reads a CSV file in the format of velocity_time.csv (t_s, then columns
    /// v{x,y,z}_x…_y…_d…_m_s in m/s, the name giving each column's direction and position;
    /// measured records renamed so work too), groups the columns by position and applies the
    /// same engine as `run` (the same band-limited PPV): `assess` on a run's
    /// velocity_time.csv reproduces that run's assessment.json (to the 10 digits the CSV
    /// keeps). A missing input a standard needs (passage counts, area class) gives
    /// assess-further with a note naming it. Results on components the file lacks are left
    /// out. Predictions are free-field values: foundation, floor and room values need a
    /// building transfer not modelled here (every result's note says so).
    ///
    /// With --json: {"note", "records": [{"column" (the position, x8_y0_d0), "columns",
    /// "x_m", "y_m", "depth_m", "results": [{"standard", "quantity", "component", "value",
    /// "unit", "limits", "limit", "verdict", "band", "margin", "note"}]}]}.
    Assess(cmd::assess::AssessArgs),
    /// Sweep scenario keys: every combination of the values given with --vary predicted as
    /// `run` predicts one scenario, and where the PPV crosses a limit.
    ///
    /// Example (the FL6 of chapter 4 at 20, 25, …, 70 km/h, both contact models):
    /// roadvib sweep examples/fl6_hemptinne_speed_sweep.toml --vary
    /// vehicle.speed_m_s=5.555555555555555:19.444444444444443:1.3888888888888888 --vary
    /// vehicle.contact=linear,unilateral --ppv-limit-mm-s 1 --out out/sweep --plot
    ///
    /// --vary KEY=VALUES, once per key. KEY is a scenario key as error messages spell it
    /// (vehicle.speed_m_s, profile.height_m, vehicle.preset, vehicle.contact,
    /// soil.halfspace.cs_m_s, soil.layers[1].cs_m_s, road.layers[0].youngs_modulus_pa,
    /// computation.n_samples, …); a key the scenario does not know fails every case, naming
    /// the nearest valid one. VALUES is a comma-separated list whose items are numbers,
    /// true/false, strings (volvo-fe7; double quotes keep a comma or colon inside one) or
    /// ranges start:stop:step: inclusive of stop (within 1e-9 of a step), integers when every
    /// part is one (5:20:1 is 5, 6, …, 20), else rounded to the decimals written
    /// (0.05:0.12:0.01 is 0.05, 0.06, …, 0.12), counting down with a negative step
    /// (20:5:-5); items mix (5:10:1,15,20). At most 100000 values per key.
    ///
    /// Limit (--ppv-limit-mm-s L [--component x|y|z|vector], default vector): along each
    /// numeric swept key, for each receiver and each combination of the other keys' values,
    /// the PPV against the key is checked against L. PPV against speed is not monotonic (the
    /// profile's spectral lobes sweep across the axle-hop frequencies, report §4.5.3), so
    /// the first exceedance above the smallest swept value is reported, interpolated
    /// linearly between the two sweep points on either side of L, with every further
    /// crossing (up and down) listed; it is flagged when it lies at an end of the sweep:
    /// exceeded at the smallest value already (the crossing, if any, lies below the sweep),
    /// or never reached (above the largest value, if anywhere). Failed cases are left out of
    /// the curve. A crossing is only as good as the sweep is fine against the lobes: a finer
    /// sweep around it refines it.
    ///
    /// Each case is the scenario with its keys set (comments kept) and validated as any
    /// scenario; a case whose values are invalid (a negative height), or whose prediction
    /// fails, is reported in its row and the others run. Cases are numbered as nested loops
    /// over the --vary keys, the first slowest.
    ///
    /// The images of the loads along the road are fixed once for the whole sweep:
    /// [computation] image_distance_m = v N dt of the fastest case, in every case whose
    /// scenario does not set its own, so that one site serves every speed (the speed enters
    /// the site only through the k_y step 2π / D). Each case then equals `roadvib run` of its
    /// scenario with that image_distance_m (and its N and dt), and the fastest case equals its
    /// default single run. Distinct sites (a swept soil, road or receiver) are computed once
    /// each, through the site cache as in `run`; cases run two at a time.
    ///
    /// Writes to --out:
    ///
    /// sweep.csv: # lines, then one column per swept key named by the key, then receiver
    /// (index in the scenario's order, from 0), x_m, y_m, depth_m, ppv_x_m_s, ppv_y_m_s,
    /// ppv_z_m_s, ppv_vector_m_s [m/s], airborne_s (total time off the road over the axles
    /// [s], unilateral contact), error (empty when the case ran; a failed case has one row
    /// with empty receiver and result columns). One row per case and receiver.
    ///
    /// sweep.json: the swept keys, image_distance_m, the sites (from the cache or computed,
    /// time), per case its values, speed, grid, contact, the receivers' entries of
    /// summary.json, the axles (peak dynamic load, lift-off intervals), airborne_s, warnings
    /// and error; "limit" with --ppv-limit-mm-s; written last.
    ///
    /// With --plot, the figures listed under --plot. A progress bar on stderr follows the
    /// cases (and a site being computed); --quiet hides it and the table. Unilateral contact
    /// is that of `run` (a hysteretic suspension replaced by its equivalent viscous damper at
    /// the axle-hop frequency, which a warning states).
    Sweep(cmd::sweep::SweepArgs),
    /// Vehicle models: undamped modes and frequency response functions (report §2.2).
    #[command(subcommand)]
    Vehicle(cmd::vehicle::VehicleCommand),
    /// Dynamic axle loads of a vehicle passing over a road profile (report §2.2.5, §3.4).
    ///
    /// Reads [vehicle] (preset or model, speed_m_s, optional front_axle_y_at_t0_m), [profile]
    /// (shape and its dimensions, optional tyre_footprint_m) and [computation] (n_samples,
    /// dt_s; default the report's 2048 × 0.01 s) from a scenario file, and writes to --out:
    /// axle_loads_time.csv (t_s and per axle the dynamic and total load [N]; forces on the
    /// road, positive upwards), axle_loads_spectrum.csv (f_hz, the unevenness content û(ω)
    /// [m s] felt by an axle at y = 0 at t = 0, per axle the combined FRF [N/m] and ĝ_k(ω)
    /// [N s]), axle_loads_summary.json (static loads, peak dynamic loads, warnings) and, with --plot,
    /// axle_loads_time.png and axle_loads_spectrum.png.
    AxleLoads(cmd::axle_loads::AxleLoadsArgs),
    /// Layered soil: Rayleigh dispersion and Green's functions (report §2.3), and the soil from
    /// site tests: SASW curves, their inversion, SCPT interval velocities (§4.4.2–4.4.3).
    #[command(subcommand)]
    Soil(cmd::soil::SoilCommand),
    /// The site: road–soil interaction and road–free-field transfer functions (report §2.3).
    #[command(subcommand)]
    Site(cmd::site::SiteCommand),
    /// Road cross-sections: equivalent beam properties (report §2.3.2).
    #[command(subcommand)]
    Road(cmd::road::RoadCommand),
    /// The site cache: list, clear, or prune it to a size.
    #[command(subcommand)]
    Cache(cmd::cache::CacheCommand),
    /// Measured vibrations: records processed as the report's chapter 4 does (§4.3).
    #[command(subcommand)]
    Measure(cmd::measure::MeasureCommand),
    /// Compare a prediction with processed measurements (report §4.7, figures 4.24–4.30).
    ///
    /// Reads RUN_DIR (--predicted: velocity_time.csv and summary.json of `roadvib run`) and
    /// PROCESSED_DIR (--measured: those of `roadvib measure process`). Each measured channel
    /// is compared with one predicted record: by --map CHANNEL=RECEIVER; else by the receiver
    /// in the channel's name when it is named as the run's records (vz_x8_y0_d0); else by
    /// the x_m, y_m, depth_m and direction its channel table gave (summary.json of the
    /// processed folder). Channels without a partner are listed on stderr.
    ///
    /// Both records go through the band-pass the measurement was processed with (its
    /// summary.json; the report's 2–125 Hz otherwise), its upper edge lowered to the common
    /// band min(f_l, f_max of the prediction, f_max of the measurement), each record
    /// resampled by an integer factor so that edge stays below 0.4 of its rate; PPV by the
    /// prediction's estimator on both. Their time origins need not agree: PPV and band
    /// energies do not depend on them.
    ///
    /// Writes to --out: compare.json ({"pairs": [{"channel", "receiver", "x_m", "y_m",
    /// "depth_m", "component", "distance_m", "ppv_measured_m_s", "ppv_predicted_m_s",
    /// "ppv_ratio" (predicted / measured), "band_hz", "band_differences": [{"nominal_hz",
    /// "difference_db"}]}, …], "statistics": {"all", "per_component"}: {"count",
    /// "geometric_mean_ratio", "spread_factor", "share_within_factor_2"}, …});
    /// compare_ppv.csv (one row per pair); compare_third_octave.csv (band energy levels
    /// [dB re (1e-9 m/s)² s] of both and their difference 10 log10(E_pred / E_meas) [dB]);
    /// compare_statistics.csv; with --plot the figures (see --plot).
    Compare(cmd::compare::CompareArgs),
}

fn run() -> anyhow::Result<ExitCode> {
    let cli = Cli::parse();
    match cli.command {
        Command::Run(a) => cmd::run::run(a)?,
        Command::Assess(a) => cmd::assess::run(a)?,
        Command::Sweep(a) => cmd::sweep::run(a)?,
        Command::Vehicle(c) => cmd::vehicle::run(c)?,
        Command::AxleLoads(a) => cmd::axle_loads::run(a)?,
        Command::Soil(c) => cmd::soil::run(c)?,
        Command::Road(c) => cmd::road::run(c)?,
        Command::Site(c) => cmd::site::run(c)?,
        Command::Cache(c) => cmd::cache::run(c)?,
        Command::Measure(c) => cmd::measure::run(c)?,
        Command::Compare(a) => cmd::compare::run(a)?,
    }
    Ok(ExitCode::SUCCESS)
}

fn main() -> ExitCode {
    match run() {
        Ok(code) => code,
        Err(err) => {
            eprintln!("error: {err:#}");
            ExitCode::FAILURE
        }
    }
}
