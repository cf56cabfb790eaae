//! Checks before computing: what a prediction will cost and whether its request is
//! admissible, from the scenario alone, before anything heavy runs.
//!
//! [`plan`] refuses, with an error that names the key at fault and what would do:
//!
//! - an undamped soil (`beta_s = 0`): the surface-wave poles then lie on the wavenumber
//!   integration path, where no grid resolves them (the same error as `soil green`);
//! - a receiver on the road surface (`depth_m = 0`, `|x_m| ≤ B`): the transfer functions are
//!   the free field's, not the road's own response;
//! - a time step that cannot resolve the vehicle's modes (`f_max = 1/(2 dt)` below the
//!   highest undamped mode, the axle hop of §3.4, where the dynamic loads peak);
//! - a record that cannot hold the passage (the axles' travel over the profile) or the
//!   travel of the slowest surface wave from the road to the farthest receiver;
//! - a vehicle at or above the site's critical speed, the smallest phase velocity of the
//!   fundamental surface-wave mode on the record's frequencies (for a half-space, the
//!   Rayleigh velocity): the field then holds a Mach cone the model does not represent
//!   (trans- and supersonic loads are outside this model, report §2.4);
//! - a computation whose memory estimate exceeds the limit ([`PlanOptions::max_memory_bytes`]).
//!
//! and warns ([`PlanWarning`]) of a speed above [`CRITICAL_SPEED_WARNING_FRACTION`] of the
//! critical speed and of a tyre footprint longer than the profile's shortest feature.
//!
//! # The estimate
//!
//! [`CostEstimate`] counts what [`crate::transfer::transfer_functions`] will do, per frequency,
//! with the grid rules of [`crate::transfer::site`] and module `direct`: the `k_y` rows
//! (one BEM solve each), the kernel table nodes of each kernel, the `k_x` terms of the direct
//! sums, and the bytes of the table, the kernel tables (one per worker thread at a time) and
//! the records of the synthesis and post-processing. Memory is what the heap holds at the
//! peak: the per-frequency blocks and the assembled table together (the table is built by
//! appending the blocks), or, for a stored site, the file's bytes and the decoded table.
//! No time is estimated: the counts follow the grid rules, but their cost per term varies too
//! much with the site (the layered kernels' tails, the machine's load) for a figure a person
//! could plan by; the wavenumber-term count is the measure of work to compare runs by.

use super::site_grid_params;
use crate::profile::Unevenness;
use crate::scenario::{Scenario, SiteScenario};
use crate::soil::grid::{
    POLE_BAND_MARGIN_MAX, POLE_BAND_MARGIN_WIDTHS, RAYLEIGH_TO_SHEAR_VELOCITY_MIN,
};
use crate::soil::{fundamental_rayleigh_dispersion, Base, SoilProfile};
use crate::transfer::{TransferError, TransferGridParams};
use std::f64::consts::PI;
use std::fmt;

/// A speed at or above this fraction of the critical speed draws a warning: the received
/// frequencies ahead of the vehicle are then at least `1/(1 − 0.5) = 2` times the emitted
/// ones, and the quasi-static field of a moving load on a half-space is amplified by
/// `1/sqrt(1 − M²) ≥ 1.15` over the static one (Mach `M = v/C_R`), effects the report's
/// cases (`M ≤ 0.12`) never tested.
pub const CRITICAL_SPEED_WARNING_FRACTION: f64 = 0.5;

/// Frequencies at which the fundamental mode is sought for the critical speed, spaced
/// geometrically from the record's lowest to its highest frequency (the phase velocity is
/// smooth in frequency: its minimum is found within the spacing's 2–3 %).
pub const CRITICAL_SPEED_FREQUENCIES: usize = 48;

/// Heap of the process outside the computation (code, allocator, thread stacks) \[bytes\]:
/// the peak resident set of `roadvib run` on a site with one receiver and N = 64 was 6–8 MB.
pub const BASE_MEMORY_BYTES: u64 = 8 << 20;

/// Bytes per value of a record kept by the synthesis and post-processing, per sample and
/// component: the displacement and velocity spectra (complex, N/2 each), the velocity record,
/// its 4× oversampled copy for the peak (transient), the running RMS and KB-weighted
/// records, and the spectra of the post-processing (counted from `response::post_process`).
pub const RECORD_BYTES_PER_SAMPLE: u64 = 8 * (1 + 1 + 1 + 8 + 2 + 2 + 2);

/// Most frequencies whose grid is counted one by one; beyond, an even sample of them is
/// counted and scaled (the counts vary smoothly with the frequency).
const COUNTED_FREQUENCIES: usize = 4096;

/// Most `k_y` rows of one frequency whose `k_x` sums are counted one by one (then an even
/// sample, scaled).
const COUNTED_ROWS: usize = 1024;

/// Bytes of one `(k_y, section point)` value of the table: `[h_x, h_y, h_z]`, complex.
const TABLE_VALUE_BYTES: u64 = 48;
/// Bytes of one `k_y` row's soil impedance `[K_zz, K_θθ]`, complex.
const IMPEDANCE_ROW_BYTES: u64 = 32;
/// Bytes of one kernel table node: `G_z`, `G_r`, complex.
const KERNEL_NODE_BYTES: u64 = 32;
/// Bytes per `k_x` node of one row's sums: `r_z`, `r_x`, `r_y`, complex.
const KX_NODE_BYTES: u64 = 48;

/// How [`plan`] judges a request.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlanOptions {
    /// Refuse a computation whose peak memory estimate exceeds this \[bytes\] (`None`: no
    /// limit). Default: the machine's available memory ([`available_memory_bytes`]).
    pub max_memory_bytes: Option<u64>,
    /// Worker threads that hold a kernel table at the same time (default: rayon's).
    pub threads: usize,
}

impl Default for PlanOptions {
    fn default() -> Self {
        Self {
            max_memory_bytes: available_memory_bytes(),
            threads: rayon::current_num_threads().max(1),
        }
    }
}

/// The memory the system can give without swapping \[bytes\]: `MemAvailable` of
/// `/proc/meminfo` (Linux); `None` where it is not known.
pub fn available_memory_bytes() -> Option<u64> {
    let text = std::fs::read_to_string("/proc/meminfo").ok()?;
    let line = text.lines().find(|l| l.starts_with("MemAvailable:"))?;
    let kib: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kib * 1024)
}

/// Where the memory of a prediction goes \[bytes\].
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct MemoryEstimate {
    /// The site's transfer-function table (values and soil impedance).
    pub site_table_bytes: u64,
    /// The kernel tables and `k_x` sums of the frequencies computed at the same time.
    pub kernel_tables_bytes: u64,
    /// The records of the synthesis and the post-processing.
    pub records_bytes: u64,
    /// The process outside the computation ([`BASE_MEMORY_BYTES`]).
    pub base_bytes: u64,
}

impl MemoryEstimate {
    /// The peak: the table twice (its blocks and the assembled table, or a stored file and
    /// its decoding), the kernel tables while it is computed, then the records.
    pub fn peak_bytes(&self) -> u64 {
        let site = 2 * self.site_table_bytes + self.kernel_tables_bytes;
        let after = self.site_table_bytes + self.records_bytes;
        self.base_bytes + site.max(after)
    }

    /// The largest part, named as [`PlanError::MemoryExceeded`] says it.
    fn largest(&self) -> &'static str {
        let parts = [
            (
                2 * self.site_table_bytes,
                "the site's transfer-function table",
            ),
            (
                self.kernel_tables_bytes,
                "the kernel tables of the lowest frequencies",
            ),
            (self.records_bytes, "the velocity records"),
        ];
        parts.iter().max_by_key(|p| p.0).map_or("the site", |p| p.1)
    }
}

/// The work and memory of a prediction, counted from its grids before computing.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct CostEstimate {
    /// Frequencies of the site (`N/2`).
    pub frequencies: usize,
    /// Receivers.
    pub receivers: usize,
    /// `(k_y, ω)` rows of the table: one BEM solve each.
    pub bem_solves: u64,
    /// Kernel evaluations (table nodes of every kernel and frequency).
    pub kernel_evaluations: u64,
    /// `k_x` terms of the direct sums, times the elements and receivers each serves.
    pub kx_terms: u64,
    /// Memory.
    pub memory: MemoryEstimate,
    /// Sites to compute: the soil's members (1 without a soil ensemble), one after another,
    /// each costing about the counts above (of the nominal soil).
    pub soil_members: usize,
}

/// Bytes as a person reads them.
pub fn human_bytes(bytes: u64) -> String {
    let b = bytes as f64;
    match b {
        b if b >= 1e12 => format!("{:.1} TB", b / 1e12),
        b if b >= 1e9 => format!("{:.1} GB", b / 1e9),
        b if b >= 1e6 => format!("{:.0} MB", b / 1e6),
        b => format!("{:.0} kB", b / 1e3),
    }
}

impl fmt::Display for CostEstimate {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "site: {} frequencies x {} receivers, {} BEM solves, {:.1e} wavenumber terms if not cached; peak memory about {}",
            self.frequencies,
            self.receivers,
            self.bem_solves,
            self.kx_terms as f64,
            human_bytes(self.memory.peak_bytes())
        )?;
        if self.soil_members > 1 {
            write!(
                f,
                "; {} soil members, one such site each, computed one after another",
                self.soil_members
            )?;
        }
        Ok(())
    }
}

/// A doubtful but admissible request found before computing.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum PlanWarning {
    /// The vehicle drives above [`CRITICAL_SPEED_WARNING_FRACTION`] of the critical speed.
    SpeedNearCritical {
        /// Vehicle speed [m/s].
        speed_m_s: f64,
        /// The site's critical speed [m/s].
        critical_speed_m_s: f64,
    },
    /// The tyre footprint is longer than the profile's shortest feature: the enveloping
    /// filter then removes most of the feature's content.
    FootprintLongerThanFeature {
        /// `profile.tyre_footprint_m` \[m\].
        footprint_m: f64,
        /// The shortest feature \[m\].
        feature_m: f64,
        /// Its key (`profile.ramp_length_m`, `profile.length_m`).
        feature_key: &'static str,
    },
}

impl fmt::Display for PlanWarning {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::SpeedNearCritical {
                speed_m_s,
                critical_speed_m_s,
            } => write!(
                f,
                "the vehicle drives at {speed_m_s} m/s, {:.0} % of the site's critical speed {critical_speed_m_s:.1} m/s (slowest surface-wave phase velocity): Doppler shifts ahead of the vehicle exceed a factor 2 and the quasi-static field grows, a regime the report's cases (below 12 %) do not test; every output may be affected by an unknown amount; lower vehicle.speed_m_s below {:.1} m/s to stay in the tested regime",
                100.0 * speed_m_s / critical_speed_m_s,
                CRITICAL_SPEED_WARNING_FRACTION * critical_speed_m_s
            ),
            Self::FootprintLongerThanFeature {
                footprint_m,
                feature_m,
                feature_key,
            } => write!(
                f,
                "profile.tyre_footprint_m = {footprint_m} m is longer than {feature_key} = {feature_m} m: the tyre-enveloping filter (§3.4.2) removes most of that feature's content, and the axle loads, PPV and spectra drop accordingly; a footprint is 0.2–0.3 m for a truck tyre: check profile.tyre_footprint_m"
            ),
        }
    }
}

/// A request refused before computing.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum PlanError {
    /// A soil material has no shear damping.
    #[error("{key}.beta_s = {beta_s}: an undamped soil puts the surface-wave poles on the wavenumber integration path, where no grid resolves them; give beta_s > 0 (soils: 0.01–0.05; the report uses 0.025)")]
    UndampedSoil {
        /// The material (`soil.layers[0]`, `soil.halfspace`).
        key: String,
        /// Its `beta_s`.
        beta_s: f64,
    },
    /// A receiver on the road surface.
    #[error("receiver {index} at x = {x_m} m, depth 0 lies on the road surface (|x| <= B = {half_width_m} m): the model gives the free field beside the road, not the road's own response; place it at |x_m| > {half_width_m} m, or below the road with depth_m > 0")]
    ReceiverOnRoad {
        /// Index in the scenario's order.
        index: usize,
        /// Its distance \[m\].
        x_m: f64,
        /// The road's half-width B \[m\].
        half_width_m: f64,
    },
    /// The time step cannot resolve the vehicle's modes.
    #[error("computation.dt_s = {dt_s}: f_max = 1/(2 dt) = {f_max_hz:.4} Hz is below the vehicle's highest mode at {mode_hz:.2} Hz, where the dynamic axle loads peak; give dt_s <= {dt_needed_s:.4} (the report: 0.01)")]
    TimeStepTooCoarse {
        /// The step \[s\].
        dt_s: f64,
        /// Its Nyquist frequency \[Hz\].
        f_max_hz: f64,
        /// The highest vehicle mode \[Hz\].
        mode_hz: f64,
        /// A step that resolves it \[s\].
        dt_needed_s: f64,
    },
    /// The record cannot hold the passage or the waves' travel.
    #[error("computation.n_samples = {n_samples} at dt_s = {dt_s} s gives a {window_s:.4} s record, shorter than {what} ({needed_s:.3} s): give n_samples >= {n_needed} (or omit it: it is then chosen from the passage and the receivers)")]
    RecordTooShort {
        /// N.
        n_samples: usize,
        /// dt \[s\].
        dt_s: f64,
        /// `N dt` \[s\].
        window_s: f64,
        /// What it must hold.
        what: &'static str,
        /// How long that takes \[s\].
        needed_s: f64,
        /// The smallest power of two that holds it.
        n_needed: u64,
    },
    /// The vehicle drives at or above the site's critical speed.
    #[error("vehicle speed {speed_m_s} m/s is at or above the site's critical speed {critical_speed_m_s:.1} m/s (the slowest phase velocity of its surface waves, {what}): the loads outrun the waves and the field holds a Mach cone this model does not represent; give a speed below {critical_speed_m_s:.1} m/s (below {:.1} m/s to stay in the tested regime)", CRITICAL_SPEED_WARNING_FRACTION * critical_speed_m_s)]
    SpeedAtOrAboveCritical {
        /// The speed [m/s].
        speed_m_s: f64,
        /// The critical speed [m/s].
        critical_speed_m_s: f64,
        /// How it was found.
        what: &'static str,
    },
    /// The memory estimate exceeds the limit.
    #[error("the prediction needs about {} of memory ({largest} is the largest part: {frequencies} frequencies, {bem_solves} BEM solves), more than the limit of {}; reduce computation.n_samples, the receivers, or raise the limit (roadvib run --max-memory)", human_bytes(*estimate_bytes), human_bytes(*limit_bytes))]
    MemoryExceeded {
        /// Peak estimate \[bytes\].
        estimate_bytes: u64,
        /// The limit \[bytes\].
        limit_bytes: u64,
        /// The largest part.
        largest: &'static str,
        /// Frequencies of the site.
        frequencies: usize,
        /// BEM solves.
        bem_solves: u64,
    },
    /// The grid parameters of the site are out of range.
    #[error(transparent)]
    Grid(#[from] TransferError),
}

/// What [`plan`] found: the estimate, the critical speed and the warnings.
#[derive(Debug, Clone, PartialEq)]
pub struct Plan {
    /// Work and memory.
    pub estimate: CostEstimate,
    /// The site's critical speed [m/s] (module doc).
    pub critical_speed_m_s: f64,
    /// Doubts about the request.
    pub warnings: Vec<PlanWarning>,
}

/// Checks `scenario` and estimates its cost (module doc); errors for an inadmissible request.
///
/// ```
/// use roadvib::prediction::plan::{plan, PlanOptions};
/// use roadvib::scenario::{examples, Scenario};
///
/// let s = Scenario::parse(examples::FE7_PLATEAU.text, ".".as_ref(), "plateau.toml")?;
/// let p = plan(&s, &PlanOptions { max_memory_bytes: None, threads: 2 })?;
/// assert_eq!(p.estimate.frequencies, 1024);
/// assert!((p.critical_speed_m_s - 139.8).abs() < 0.2); // C_R of C_s = 150 m/s, ν = 1/3
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn plan(scenario: &Scenario, options: &PlanOptions) -> Result<Plan, PlanError> {
    let (source, site) = (&scenario.source, &scenario.site);
    check_site(site)?;
    let grid = source.grid;
    let mode_hz = source
        .vehicle
        .modes()
        .iter()
        .map(|m| m.frequency_hz)
        .fold(0.0, f64::max);
    if grid.f_max_hz() < mode_hz {
        return Err(PlanError::TimeStepTooCoarse {
            dt_s: grid.dt_s,
            f_max_hz: grid.f_max_hz(),
            mode_hz,
            dt_needed_s: 1.0 / (2.0 * mode_hz),
        });
    }
    check_record(scenario)?;

    let grid_params = site_grid_params(site, source.speed_m_s)?;
    let estimate = estimate(site, &grid_params, options.threads.max(1));
    check_memory(&estimate, options.max_memory_bytes)?;

    let (critical_speed_m_s, what) = critical_speed_m_s(&site.soil, grid.df_hz(), grid.f_max_hz());
    if source.speed_m_s >= critical_speed_m_s {
        return Err(PlanError::SpeedAtOrAboveCritical {
            speed_m_s: source.speed_m_s,
            critical_speed_m_s,
            what,
        });
    }
    let mut warnings = Vec::new();
    if source.speed_m_s >= CRITICAL_SPEED_WARNING_FRACTION * critical_speed_m_s {
        warnings.push(PlanWarning::SpeedNearCritical {
            speed_m_s: source.speed_m_s,
            critical_speed_m_s,
        });
    }
    if let Some(e) = &source.profile.enveloping {
        let feature = match &source.profile.unevenness {
            Unevenness::SineBump(b) => Some((b.length_m, "profile.length_m")),
            Unevenness::SinePlateau(p) => Some((p.ramp_length_m, "profile.ramp_length_m")),
            Unevenness::TrapezoidPlateau(p) => Some((p.ramp_length_m, "profile.ramp_length_m")),
            _ => None,
        };
        if let Some((feature_m, feature_key)) = feature {
            if e.footprint_m > feature_m {
                warnings.push(PlanWarning::FootprintLongerThanFeature {
                    footprint_m: e.footprint_m,
                    feature_m,
                    feature_key,
                });
            }
        }
    }
    Ok(Plan {
        estimate,
        critical_speed_m_s,
        warnings,
    })
}

/// The checks of the site alone (for commands that compute a site without a vehicle): a
/// damped soil and no receiver on the road surface.
pub fn check_site(site: &SiteScenario) -> Result<(), PlanError> {
    check_damping(&site.soil)?;
    let half_width_m = site.road.width_m / 2.0;
    if let Some((index, r)) = site
        .receivers
        .iter()
        .enumerate()
        .find(|(_, r)| r.depth_m == 0.0 && r.x_m.abs() <= half_width_m)
    {
        return Err(PlanError::ReceiverOnRoad {
            index,
            x_m: r.x_m,
            half_width_m,
        });
    }
    Ok(())
}

/// [`PlanError::MemoryExceeded`] when `estimate`'s peak exceeds `limit_bytes`.
pub fn check_memory(estimate: &CostEstimate, limit_bytes: Option<u64>) -> Result<(), PlanError> {
    let Some(limit_bytes) = limit_bytes else {
        return Ok(());
    };
    let estimate_bytes = estimate.memory.peak_bytes();
    if estimate_bytes > limit_bytes {
        return Err(PlanError::MemoryExceeded {
            estimate_bytes,
            limit_bytes,
            largest: estimate.memory.largest(),
            frequencies: estimate.frequencies,
            bem_solves: estimate.bem_solves,
        });
    }
    Ok(())
}

fn check_damping(soil: &SoilProfile) -> Result<(), PlanError> {
    let halfspace = match soil.base() {
        Base::Halfspace(h) => Some(("soil.halfspace".to_string(), h.beta_s)),
        Base::Rigid => None,
    };
    let materials = soil
        .layers()
        .iter()
        .enumerate()
        .map(|(i, l)| (format!("soil.layers[{i}]"), l.beta_s))
        .chain(halfspace);
    for (key, beta_s) in materials {
        if beta_s <= 0.0 {
            return Err(PlanError::UndampedSoil { key, beta_s });
        }
    }
    Ok(())
}

/// The smallest power of two (≥ 64) with `n dt ≥ needed_s`.
fn n_for(needed_s: f64, dt_s: f64) -> u64 {
    let n = (needed_s / dt_s).ceil().max(64.0);
    if n >= 2f64.powi(62) {
        return 1 << 62;
    }
    (n as u64).next_power_of_two()
}

/// The record must hold the axles' passage over the profile and the slowest surface wave's
/// travel from the road to the farthest receiver.
fn check_record(scenario: &Scenario) -> Result<(), PlanError> {
    let (source, site) = (&scenario.source, &scenario.site);
    let grid = source.grid;
    let window_s = grid.duration_s();
    let positions = source
        .vehicle
        .initial_positions_m(source.front_axle_y_at_t0_m);
    let axle_span_m = positions.iter().copied().fold(f64::NEG_INFINITY, f64::max)
        - positions.iter().copied().fold(f64::INFINITY, f64::min);
    let too_short = |what, needed_s: f64| PlanError::RecordTooShort {
        n_samples: grid.n,
        dt_s: grid.dt_s,
        window_s,
        what,
        needed_s,
        n_needed: n_for(needed_s, grid.dt_s),
    };
    // The statistical methods take the record's road window `v N dt` as the random road
    // (a mismatch with profile.length_m is their own warning): no passage to hold.
    let statistical = source.method != crate::scenario::ComputationMethod::Deterministic;
    if let Some((y0, y1)) = source
        .profile
        .unevenness
        .support_m()
        .filter(|_| !statistical)
    {
        let passage_s = (y1 - y0 + axle_span_m) / source.speed_m_s;
        if passage_s > window_s {
            return Err(too_short("the axles' passage over the profile", passage_s));
        }
    }
    let slowest = site.soil.min_surface_wave_velocity_m_s();
    let farthest_m = site
        .receivers
        .iter()
        .map(|r| (r.x_m - site.x_source_m).hypot(r.depth_m))
        .fold(0.0, f64::max);
    let travel_s = farthest_m / slowest;
    if travel_s > window_s {
        return Err(too_short(
            "the slowest surface wave's travel to the farthest receiver",
            travel_s,
        ));
    }
    Ok(())
}

/// The critical speed of `soil` over `[f_lo, f_hi]` and how it was found: the minimum phase
/// velocity of the fundamental Rayleigh mode at [`CRITICAL_SPEED_FREQUENCIES`] frequencies;
/// on a rigid base (no dispersion solver there) or where the solver fails, the smallest
/// Rayleigh velocity of the materials (a lower bound of the fundamental mode's phase
/// velocity at high frequency).
pub fn critical_speed_m_s(soil: &SoilProfile, f_lo_hz: f64, f_hi_hz: f64) -> (f64, &'static str) {
    let materials_cr = || {
        let halfspace = match soil.base() {
            Base::Halfspace(h) => Some((h.cs_m_s, h.cp_m_s)),
            Base::Rigid => None,
        };
        soil.layers()
            .iter()
            .map(|l| (l.cs_m_s, l.cp_m_s))
            .chain(halfspace)
            .map(|(cs, cp)| crate::soil::rayleigh_velocity_halfspace(cs, cp))
            .fold(f64::INFINITY, f64::min)
    };
    if soil.layers().is_empty() {
        return (materials_cr(), "the Rayleigh velocity of the half-space");
    }
    if matches!(soil.base(), Base::Rigid) {
        return (
            materials_cr(),
            "the smallest Rayleigh velocity of the layers",
        );
    }
    // Beyond a wavelength of a tenth of the thinnest layer the mode has reached its
    // high-frequency limit; no need to search further.
    let thinnest_m = soil
        .layers()
        .iter()
        .map(|l| l.thickness_m)
        .fold(f64::INFINITY, f64::min);
    let f_cap_hz = 10.0 * soil.max_compressional_velocity_m_s() / thinnest_m;
    let (lo, hi) = (f_lo_hz.max(1e-3), f_hi_hz.min(f_cap_hz));
    let n = CRITICAL_SPEED_FREQUENCIES;
    let freqs: Vec<f64> = if hi > lo {
        (0..n)
            .map(|i| lo * (hi / lo).powf(i as f64 / (n - 1) as f64))
            .collect()
    } else {
        vec![hi]
    };
    match fundamental_rayleigh_dispersion(soil, &freqs) {
        Ok(d) => {
            let c = d
                .modes
                .first()
                .map(|m| m.c_phase_m_s.iter().copied().fold(f64::INFINITY, f64::min))
                .unwrap_or(f64::INFINITY);
            if c.is_finite() {
                (c, "the minimum phase velocity of the fundamental mode")
            } else {
                (
                    materials_cr(),
                    "the smallest Rayleigh velocity of the materials",
                )
            }
        }
        Err(_) => (
            materials_cr(),
            "the smallest Rayleigh velocity of the materials",
        ),
    }
}

/// Counts the work and memory of `site` on `params` with `threads` workers, and of the
/// records of a prediction on its grid (module doc).
pub fn estimate(site: &SiteScenario, params: &TransferGridParams, threads: usize) -> CostEstimate {
    let soil = &site.soil;
    let n_r = site.receivers.len();
    // The transfer functions are computed at the distinct (x, depth) of the receivers (a map
    // costs its distinct x, not its points); the records are per receiver.
    let n_points = site.section_points.len();
    let n_f = site.grid.n / 2;
    let half_width_m = site.road.width_m / 2.0;
    let n_el = params.bem.n_elements.max(1);
    let delta = site.road.width_m / n_el as f64;
    let x_max_m = site
        .receivers
        .iter()
        .map(|r| r.x_m.abs() + half_width_m + delta)
        .fold(2.0 * half_width_m + delta, f64::max);
    let d_min_m = site
        .receivers
        .iter()
        .map(|r| (r.x_m.abs() - half_width_m).max(delta).hypot(r.depth_m))
        .fold(f64::INFINITY, f64::min);
    let cs_min = soil.min_shear_velocity_m_s();
    let cp_max = soil.max_compressional_velocity_m_s();
    let c_surface = soil.min_surface_wave_velocity_m_s();
    let beta = soil.min_damping_ratio().max(f64::MIN_POSITIVE);
    let mut depths: Vec<f64> = site.receivers.iter().map(|r| r.depth_m).collect();
    depths.sort_by(f64::total_cmp);
    depths.dedup();
    let base_m = site.road.base_depth_m;
    // Separations |Δz| of the receiver kernels from the road's base (surface receivers share
    // the impedance kernel when the road rests on the surface).
    let separations: Vec<f64> = depths
        .iter()
        .map(|d| (d - base_m).abs())
        .filter(|s| *s > 0.0)
        .collect();
    let g = params.green;
    let dky = params.ky_step_rad_m;
    let dkx_max = g.wrap_safety_fraction * PI / x_max_m;
    let margin = (POLE_BAND_MARGIN_WIDTHS * beta).min(POLE_BAND_MARGIN_MAX);

    let stride = (n_f / COUNTED_FREQUENCIES).max(1);
    let counted: Vec<usize> = (1..=n_f).step_by(stride).collect();
    let scale = n_f as f64 / counted.len().max(1) as f64;
    let (mut rows, mut nodes, mut terms, mut table_bytes) = (0.0, 0.0, 0.0, 0.0);
    let mut kernel_peak: f64 = 0.0;
    for &m in &counted {
        let omega = 2.0 * PI * m as f64 * site.grid.df_hz();
        let k_hi = omega / (RAYLEIGH_TO_SHEAR_VELOCITY_MIN * cs_min);
        let ky_max = k_hi.hypot(params.evanescent_nepers / d_min_m);
        let n_ky = (ky_max / dky).ceil() + 3.0;
        rows += n_ky;
        table_bytes +=
            n_ky * (n_points as f64 * TABLE_VALUE_BYTES as f64 + IMPEDANCE_ROW_BYTES as f64);
        // Kernel tables (module kernel_table): the pole band, then the tail.
        let (k_lo, k_band) = (omega / cp_max, omega / c_surface * (1.0 + margin));
        let h1 = beta * k_lo / params.kernel_points_per_pole_width;
        let n1 = k_band / h1;
        let h2 = (omega / c_surface) / params.kernel_points_per_k_hi;
        let k_sum = g.k_max_factor * omega / c_surface;
        let ky_last = (n_ky - 1.0) * dky;
        let tail = |k_end: f64| ((k_end + dkx_max).hypot(ky_last) - k_band).max(0.0) / h2 + 8.0;
        let mut n_nodes = n1 + tail(k_sum);
        for s in &separations {
            n_nodes += n1 + tail(k_sum.max(params.evanescent_nepers / s));
        }
        nodes += n_nodes;
        // The k_x sums of every row (module direct).
        let mut row_terms = 0.0;
        let mut widest: f64 = 0.0;
        let row_stride = (n_ky as usize / COUNTED_ROWS).max(1);
        for j in (0..n_ky as usize).step_by(row_stride) {
            let ky = j as f64 * dky;
            let att = (beta * k_lo.max(ky)).max((ky * ky - k_hi * k_hi).max(0.0).sqrt());
            let image = 2.0 * x_max_m + (1.0 / g.alias_tolerance).ln() / att;
            let dkx = (2.0 * PI / image).min(dkx_max);
            let m_max = (k_sum / dkx).ceil() + 1.0;
            widest = widest.max(m_max);
            row_terms += m_max * row_stride as f64;
        }
        terms += row_terms * (n_el + n_points) as f64;
        kernel_peak =
            kernel_peak.max(n_nodes * KERNEL_NODE_BYTES as f64 + widest * KX_NODE_BYTES as f64);
    }
    let threads_f = threads.min(n_f.max(1)) as f64;
    let kx_terms = terms * scale;
    let kernel_evaluations = nodes * scale;
    let n = site.grid.n as f64;
    let memory = MemoryEstimate {
        site_table_bytes: saturate(table_bytes * scale),
        kernel_tables_bytes: saturate(kernel_peak * threads_f),
        records_bytes: saturate(n * RECORD_BYTES_PER_SAMPLE as f64 * 3.0 * n_r as f64),
        base_bytes: BASE_MEMORY_BYTES,
    };
    CostEstimate {
        frequencies: n_f,
        receivers: n_r,
        bem_solves: saturate(rows * scale),
        kernel_evaluations: saturate(kernel_evaluations),
        kx_terms: saturate(kx_terms),
        memory,
        soil_members: site
            .soil_uncertainty
            .as_ref()
            .map_or(1, |u| u.members.len()),
    }
}

/// `x` as a count, saturating at `u64::MAX` (an absurd request stays absurd, never wraps).
fn saturate(x: f64) -> u64 {
    if x >= u64::MAX as f64 {
        u64::MAX
    } else {
        x.max(0.0) as u64
    }
}
