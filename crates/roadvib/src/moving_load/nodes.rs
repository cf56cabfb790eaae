//! The moving-load synthesis on a site table's own wavenumber nodes: eq. (2.43) sampled at
//! `k_q = q Δk` of the table, with the loads' spectra taken between the record's frequencies.
//!
//! # Why a second form
//!
//! Eq. (2.44) on the emitted grid ([`super::synthesis`]) needs `h̃` at `k_j = j Δω / v`: a
//! table computed for one speed serves no other without interpolating `h̃` in `k_y`, which
//! fails where the Rayleigh pole makes it vary over `≈ β k_R` (narrower than `Δk` at low
//! frequencies). Eq. (2.43) turns the roles round:
//!
//! ```text
//! û_i(ω_m) = (Δk / 2π) Σ_k Σ_q ĝ_k(ω_m − k_q v) h̃_zi(k_q, ω_m) exp[−i k_q (ξ₂ − y_k)],   k_q = q Δk
//! ```
//!
//! `h̃` is used exactly where the table holds it, at any speed; `ĝ_k` is needed at
//! `Ω = ω_m − k_q v`, between the record's frequencies, and comes from
//! `emitted::ContinuousLoads` (the zero-padded transform interpolated with its
//! phase centred on the load, error bound there). When `Δk = Δω / v` every `Ω` is a record
//! frequency and the sum is the emitted-grid sum of [`super::synthesis`] term by term.
//!
//! Images along the road sit at `D = 2π / Δk`, set by the table, whatever the speed; the
//! record's periodicity `T` (wrap-around) is that of the loads' grid, as before.

use super::diagnostics::{self, SynthesisInfo};
use super::emitted::ContinuousLoads;
use super::site::SiteTransfer;
use super::synthesis::{AxleLoad, MovingLoadResponse};
use super::transfer::{TransferFunction, KY_PARITY};
use super::MovingLoadError;
use num_complex::Complex64;
use rayon::prelude::*;
use std::f64::consts::PI;

/// Displacement of every receiver of `site` due to the axle loads moving at `speed_m_s`
/// towards `+y`, by eq. (2.43) on the table's own `k_y` nodes (module doc): valid for any
/// speed, whatever speed the table's step was chosen for.
///
/// Cost: per receiver frequency, one interpolated `ĝ` per axle and node in the loads' band,
/// then per receiver one complex multiply–add per axle and node; parallel over `ω_m`.
///
/// Errors on a speed that is not finite and positive, no axles, axles on different grids or
/// on another grid than the table.
pub fn moving_load_response_on_nodes(
    site: &SiteTransfer<'_>,
    axles: &[AxleLoad],
    speed_m_s: f64,
) -> Result<MovingLoadResponse, MovingLoadError> {
    let params = super::SynthesisParams::default();
    let grid = super::synthesis::check_inputs(site, axles, speed_m_s, &params)?;
    let table = site.table();
    let dk = table.ky_step_rad_m;
    let d_omega = 2.0 * PI * grid.df_hz();
    let omega_nyquist = d_omega * (grid.n / 2) as f64;
    // The loads' band as on the emitted grid: beyond it they vanish to rounding.
    let omega_band = (d_omega * (diagnostics::band_edge(axles) + 1) as f64).min(omega_nyquist);
    let omega_max = omega_nyquist;
    let ky_needed = (omega_max + omega_band) / speed_m_s;
    let info0 = diagnostics::assess(site, axles, speed_m_s, 1, ky_needed, dk)?;
    let (t_first, t_last) = info0.load_active_s;
    let loads = ContinuousLoads::new(axles, 0.5 * (t_first + t_last))?;

    let n_rec = site.n_receivers();
    let n_columns = table.receivers.len();
    let n_axles = axles.len();
    let scale = dk / (2.0 * PI);
    let (offsets, phase_steps) = super::synthesis::path_offsets(site, axles, dk);
    // The loads' phases depend on a receiver's y alone: receivers at one y (a map's x line)
    // share their source terms, computed once per frequency with the same operations in the
    // same order as per receiver, so the result is the same to the bit.
    let (group_of, group_first) = receivers_by_y(site);
    // A receiver's table column is its (x, depth): the receivers of one column (a map's y line)
    // take each node of the table once. The truncation diagnostic depends on the column alone.
    let layout = ColumnLayout::of(site, &group_of);
    let n_groups = group_first.len();
    // Tolerance for an Ω on the Nyquist frequency (trapezoidal weight 1/2 there, as on the
    // emitted grid).
    let on_nyquist = 1e-9 * d_omega;

    let omegas = grid.omegas();
    let per_frequency: Vec<(Vec<[Complex64; 3]>, f64)> = omegas
        .par_iter()
        .enumerate()
        .map_init(
            || Buffers {
                window: Vec::new(),
                phase: vec![Complex64::new(0.0, 0.0); n_axles],
                sources: Sources::default(),
                h_column: Vec::new(),
            },
            |buffers: &mut Buffers, (m, &omega)| {
                let Buffers {
                    window,
                    phase,
                    sources,
                    h_column,
                } = buffers;
                let mut out = vec![[Complex64::new(0.0, 0.0); 3]; n_rec];
                let w = site.row_of_index(m);
                let n_ky = table.n_ky[w] as i64;
                // |ω_m − k_q v| ≤ Ω_band and |q| < n_ky; the 1e-9 keeps a node on the band's
                // edge (the Nyquist frequency, say) that rounding would put a hair beyond.
                let q_lo = ((omega - omega_band) / (speed_m_s * dk) - 1e-9).ceil() as i64;
                let q_hi = ((omega + omega_band) / (speed_m_s * dk) + 1e-9).floor() as i64;
                let (q_lo, q_hi) = (q_lo.max(1 - n_ky), q_hi.min(n_ky - 1));
                let truncated = ky_needed > (n_ky - 1) as f64 * dk;
                if q_lo > q_hi {
                    return (out, 0.0);
                }
                let len = (q_hi - q_lo + 1) as usize;
                // ĝ_k(ω_m − k_q v) for the nodes in range, axle-major.
                window.clear();
                for a in 0..n_axles {
                    for q in q_lo..=q_hi {
                        let big_omega = omega - q as f64 * dk * speed_m_s;
                        let mut g = loads.at(a, big_omega);
                        if (big_omega.abs() - omega_nyquist).abs() <= on_nyquist {
                            g *= 0.5;
                        }
                        window.push(g);
                    }
                }
                let block = &table.values[table.offsets[w]..table.offsets[w + 1]];
                // Σ_k ĝ_k exp[−i k_q (ξ₂ − y_k)] per receiver y and node.
                let k_lo = q_lo as f64 * dk;
                // Node-major, real and imaginary parts apart: sources.re[i_q n_groups + group].
                sources.reset(len * n_groups);
                for (g, &rec) in group_first.iter().enumerate() {
                    let offsets = &offsets[rec * n_axles..(rec + 1) * n_axles];
                    let steps = &phase_steps[rec * n_axles..(rec + 1) * n_axles];
                    for (p, offset) in phase.iter_mut().zip(offsets) {
                        *p = Complex64::from_polar(scale, -k_lo * offset);
                    }
                    for i_q in 0..len {
                        let mut source = Complex64::new(0.0, 0.0);
                        for (a, (p, step)) in phase.iter_mut().zip(steps).enumerate() {
                            source += window[a * len + i_q] * *p;
                            *p *= step;
                        }
                        sources.re[i_q * n_groups + g] = source.re;
                        sources.im[i_q * n_groups + g] = source.im;
                    }
                }
                // Each receiver sums its nodes in ascending q with the operations of
                // `Complex64`'s `*` and `+=`, as one receiver at a time would (the same bits).
                let edge_ratio = sum_nodes(
                    &mut out,
                    h_column,
                    block,
                    n_columns,
                    sources,
                    n_groups,
                    &layout,
                    q_lo..=q_hi,
                    truncated.then_some((n_ky - 1) as u64),
                );
                (out, edge_ratio)
            },
        )
        .collect();
    let (displacement, worst_m, edge_ratio) = super::synthesis::assemble(grid, &per_frequency);
    let info: SynthesisInfo = info0.with_truncation(
        ky_needed,
        site.ky_max_rad_m(omegas[worst_m]),
        edge_ratio,
        grid.frequencies_hz()[worst_m],
    );
    Ok(MovingLoadResponse { displacement, info })
}

/// Receivers of one column summed together, in the lanes of a vector register.
const LANES: usize = 4;

/// The node sums of one frequency (eq. 2.43's inner sum): every receiver's
/// `Σ_q source(q, y) h̃(q, column)` in ascending `q`, into `out`. A column's `h̃` is gathered
/// once (parity applied) and its receivers of consecutive y groups are summed [`LANES`] at a
/// time with the sums in registers. Compiled for AVX2 as well as the baseline and chosen at run
/// time: the same operations in the same order (no fused multiply–add), so the same bits on
/// every machine, twice the width where the CPU has it.
///
/// With `edge_node` (the table's last node, where the table ends before the loads' band
/// does), returns the largest over the columns of |h̃| there against its largest over the
/// nodes in range (the parity does not change |h̃|); else 0.
#[multiversion::multiversion(targets("x86_64+avx+avx2", "x86_64+avx"))]
#[allow(clippy::too_many_arguments)]
fn sum_nodes(
    out: &mut [[Complex64; 3]],
    h_column: &mut Vec<[Complex64; 3]>,
    block: &[[Complex64; 3]],
    n_columns: usize,
    sources: &Sources,
    n_groups: usize,
    layout: &ColumnLayout,
    nodes: std::ops::RangeInclusive<i64>,
    edge_node: Option<u64>,
) -> f64 {
    let mut edge_ratio: f64 = 0.0;
    for (i_c, &column) in layout.columns.iter().enumerate() {
        h_column.clear();
        h_column.extend(nodes.clone().map(|q| {
            let node = block[q.unsigned_abs() as usize * n_columns + column];
            if q < 0 {
                std::array::from_fn(|c| node[c] * KY_PARITY[c])
            } else {
                node
            }
        }));
        if let Some(edge_node) = edge_node {
            let (mut peak, mut edge): (f64, f64) = (0.0, 0.0);
            for (q, h) in nodes.clone().zip(h_column.iter()) {
                let size = h.iter().map(|c| c.norm_sqr()).sum::<f64>();
                peak = peak.max(size);
                if q.unsigned_abs() == edge_node {
                    edge = edge.max(size);
                }
            }
            if peak > 0.0 {
                edge_ratio = edge_ratio.max((edge / peak).sqrt());
            }
        }
        let receivers = &layout.receiver_of_slot[layout.slots[i_c].clone()];
        let groups = &layout.group_of_slot[layout.slots[i_c].clone()];
        match layout.first_group[i_c] {
            Some(g0) => {
                let mut chunks = receivers.chunks_exact(LANES);
                for (k, chunk) in chunks.by_ref().enumerate() {
                    let sums = lane_sums::<LANES>(h_column, sources, n_groups, g0 + k * LANES);
                    for (&rec, sum) in chunk.iter().zip(sums) {
                        out[rec] = sum;
                    }
                }
                let rest = chunks.remainder();
                let first = g0 + receivers.len() - rest.len();
                for (j, &rec) in rest.iter().enumerate() {
                    out[rec] = lane_sums::<1>(h_column, sources, n_groups, first + j)[0];
                }
            }
            None => {
                for (&rec, &g) in receivers.iter().zip(groups) {
                    out[rec] = lane_sums::<1>(h_column, sources, n_groups, g)[0];
                }
            }
        }
    }
    edge_ratio
}

/// `Σ_q source(q, g + l) h(q)` for the `L` consecutive groups `g, g + 1, …`, in ascending `q`
/// with `Complex64`'s `*` then `+=` per component, the sums kept in registers (inlined, so into
/// [`sum_nodes`]' AVX version too).
#[inline(always)]
fn lane_sums<const L: usize>(
    h_column: &[[Complex64; 3]],
    sources: &Sources,
    n_groups: usize,
    g: usize,
) -> [[Complex64; 3]; L] {
    let mut re = [[0.0_f64; L]; 3];
    let mut im = [[0.0_f64; L]; 3];
    for (i_q, h) in h_column.iter().enumerate() {
        let at = i_q * n_groups + g;
        let (s_re, s_im) = (&sources.re[at..at + L], &sources.im[at..at + L]);
        for c in 0..3 {
            let (h_re, h_im) = (h[c].re, h[c].im);
            for l in 0..L {
                re[c][l] += s_re[l] * h_re - s_im[l] * h_im;
                im[c][l] += s_re[l] * h_im + s_im[l] * h_re;
            }
        }
    }
    std::array::from_fn(|l| std::array::from_fn(|c| Complex64::new(re[c][l], im[c][l])))
}

/// Per-thread buffers of the synthesis: the loads' spectra on the nodes, the running phases
/// of the axles, the source terms per receiver y, one column's `h̃` on the nodes.
struct Buffers {
    window: Vec<Complex64>,
    phase: Vec<Complex64>,
    sources: Sources,
    h_column: Vec<[Complex64; 3]>,
}

/// Source terms per (node, receiver y), real and imaginary parts apart.
#[derive(Default)]
struct Sources {
    re: Vec<f64>,
    im: Vec<f64>,
}

impl Sources {
    fn reset(&mut self, n: usize) {
        for v in [&mut self.re, &mut self.im] {
            v.clear();
            v.resize(n, 0.0);
        }
    }
}

/// The receivers ordered by table column (a receiver's (x, depth)), each column's receivers in
/// a contiguous range of slots: a column's slots take each node of the table once.
struct ColumnLayout {
    /// The distinct columns, ascending.
    columns: Vec<usize>,
    /// The slots of each column's receivers.
    slots: Vec<std::ops::Range<usize>>,
    /// The receiver in each slot.
    receiver_of_slot: Vec<usize>,
    /// The y group of each slot's receiver.
    group_of_slot: Vec<usize>,
    /// Where a column's receivers have consecutive y groups `g0, g0 + 1, …` (a map's y line),
    /// `g0`: their sources are then one contiguous slice.
    first_group: Vec<Option<usize>>,
}

impl ColumnLayout {
    fn of(site: &SiteTransfer<'_>, group_of: &[usize]) -> Self {
        let mut columns: Vec<usize> = (0..site.n_receivers()).map(|r| site.column(r)).collect();
        columns.sort_unstable();
        columns.dedup();
        let mut layout = ColumnLayout {
            slots: Vec::with_capacity(columns.len()),
            receiver_of_slot: Vec::with_capacity(site.n_receivers()),
            group_of_slot: Vec::with_capacity(site.n_receivers()),
            first_group: Vec::with_capacity(columns.len()),
            columns,
        };
        for &column in &layout.columns {
            let start = layout.receiver_of_slot.len();
            layout
                .receiver_of_slot
                .extend((0..site.n_receivers()).filter(|&r| site.column(r) == column));
            let groups: Vec<usize> = layout.receiver_of_slot[start..]
                .iter()
                .map(|&r| group_of[r])
                .collect();
            let consecutive = groups.windows(2).all(|w| w[1] == w[0] + 1);
            layout.first_group.push(consecutive.then_some(groups[0]));
            layout.group_of_slot.extend(groups);
            layout.slots.push(start..layout.receiver_of_slot.len());
        }
        layout
    }
}

/// The receivers grouped by their y (bit for bit): the group of each receiver and the first
/// receiver of each group.
fn receivers_by_y(site: &SiteTransfer<'_>) -> (Vec<usize>, Vec<usize>) {
    let mut first_of_y: Vec<(u64, usize)> = Vec::new();
    let group_of = (0..site.n_receivers())
        .map(|rec| {
            let y = site.receiver(rec).y_m.to_bits();
            match first_of_y.iter().position(|(b, _)| *b == y) {
                Some(g) => g,
                None => {
                    first_of_y.push((y, rec));
                    first_of_y.len() - 1
                }
            }
        })
        .collect();
    (
        group_of,
        first_of_y.into_iter().map(|(_, rec)| rec).collect(),
    )
}
