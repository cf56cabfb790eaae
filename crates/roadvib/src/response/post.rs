//! Everything a prediction's velocity records give in one call ([`post_process`]): per
//! receiver and component the amplitude spectrum, one-third-octave band energies and RMS
//! values, the record's energy, the running RMS `v_eff(t)` (τ = 0.125 s, exponential) and
//! `KB_F(t)` (DIN 4150-2), with the band range chosen by [`band_range`] as a documented default.

use super::{
    amplitude_spectrum, band_spectrum, kb_f, running_rms, signal_energy, AmplitudeSpectrum,
    BandSpectrum, BandWarning, EnergySpectralDensity, ResponseError, RunningRms, ThirdOctaveBand,
    TAU_FAST_S,
};
use crate::fourier::{forward_real, Signal, TimeGrid};
use crate::geometry::Component;

/// Band number of the lowest one-third-octave band reported, the 1 Hz band (`k = −30`
/// relative to 1 kHz): the lower end of the DIN 4150-2 and ISO 2631-2 assessment range.
pub const LOWEST_BAND_INDEX: i32 = -30;

/// What one velocity record gives.
#[derive(Debug, Clone, PartialEq)]
pub struct ComponentResults {
    /// `|v̂(f)|` of the record \[m/s per Hz = m\] on the one-sided axis.
    pub spectrum: AmplitudeSpectrum,
    /// One-third-octave band energies and RMS, if the grid resolves any band.
    pub bands: Option<BandSpectrum>,
    /// Record energy `Σ v_j² dt` \[(m/s)² s\].
    pub energy_m2_s: f64,
    /// Running RMS with τ = [`TAU_FAST_S`].
    pub running_rms: RunningRms,
    /// `KB_F(t)`: KB-weighted running RMS (DIN 4150-2).
    pub kb_f: RunningRms,
}

/// A doubt raised by the band computation of one record.
#[derive(Debug, Clone, PartialEq)]
pub struct RecordBandWarning {
    /// Receiver index, in the order of the records.
    pub receiver: usize,
    /// The component.
    pub component: Component,
    /// What the band computation found.
    pub warning: BandWarning,
}

impl std::fmt::Display for RecordBandWarning {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "receiver {} v{}: {}",
            self.receiver, self.component, self.warning
        )
    }
}

/// The post-processed results of every receiver, `[x, y, z]` each ([`Component`] order).
#[derive(Debug, Clone, PartialEq)]
pub struct PostProcessed {
    /// Per receiver, in the order of the records.
    pub receivers: Vec<[ComponentResults; 3]>,
    /// Band numbers `first ..= last` of the one-third-octave tables, if any band is resolved.
    pub band_range: Option<(i32, i32)>,
    /// Doubts the band computation raised (none expected with [`band_range`]'s choice).
    pub warnings: Vec<RecordBandWarning>,
}

/// The bands worth tabulating on `grid`: from the 1 Hz band ([`LOWEST_BAND_INDEX`]), or the
/// lowest band at least two frequency bins wide if that is higher (a narrower band is shared
/// out of one or two bins, not resolved), up to the highest band whose upper edge is at most
/// `f_max` (a band cut by `f_max` would be short of energy). `None` when no band qualifies (a
/// very short record).
pub fn band_range(grid: TimeGrid) -> Option<(i32, i32)> {
    let (df_hz, f_max_hz) = (grid.df_hz(), grid.f_max_hz());
    let mut first = LOWEST_BAND_INDEX;
    while ThirdOctaveBand::new(first).width_hz() < 2.0 * df_hz {
        first += 1;
        if ThirdOctaveBand::new(first).lower_hz >= f_max_hz {
            return None;
        }
    }
    let top = ThirdOctaveBand::containing(f_max_hz).ok()?;
    let last = if top.upper_hz <= f_max_hz {
        top.index
    } else {
        top.index - 1
    };
    (first <= last).then_some((first, last))
}

/// The results of one velocity record with the bands `band_range` (from [`band_range`]).
pub fn component_results(
    signal: &Signal,
    band_range: Option<(i32, i32)>,
) -> Result<ComponentResults, ResponseError> {
    let spectrum = forward_real(signal)?;
    let esd = EnergySpectralDensity::from_spectrum(&spectrum)?;
    let bands = band_range
        .map(|(first, last)| band_spectrum(&esd, first, last))
        .transpose()?;
    Ok(ComponentResults {
        spectrum: amplitude_spectrum(&spectrum)?,
        bands,
        energy_m2_s: signal_energy(signal)?,
        running_rms: running_rms(signal, TAU_FAST_S)?,
        kb_f: kb_f(signal)?,
    })
}

/// Post-processes the velocity records `[v_x, v_y, v_z]` of every receiver (all on one grid)
/// with the bands of [`band_range`].
pub fn post_process(velocity: &[[Signal; 3]]) -> Result<PostProcessed, ResponseError> {
    use rayon::prelude::*;
    let band_range = velocity.first().and_then(|v| band_range(v[0].grid));
    // Receivers in parallel (a map has hundreds); the first failing one in order is reported.
    let receivers = velocity
        .par_iter()
        .map(|v| {
            let [x, y, z] = [&v[0], &v[1], &v[2]].map(|s| component_results(s, band_range));
            Ok([x?, y?, z?])
        })
        .collect::<Vec<Result<_, ResponseError>>>()
        .into_iter()
        .collect::<Result<Vec<_>, _>>()?;
    let mut warnings = Vec::new();
    for (r, results) in receivers.iter().enumerate() {
        for (c, component) in results.iter().zip(Component::ALL) {
            if let Some(b) = &c.bands {
                warnings.extend(b.warnings.iter().map(|w| RecordBandWarning {
                    receiver: r,
                    component,
                    warning: *w,
                }));
            }
        }
    }
    Ok(PostProcessed {
        receivers,
        band_range,
        warnings,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The report's grid (N = 2048, dt = 0.01 s: df = 0.0488 Hz, f_max = 50 Hz): the 1 Hz band
    /// (0.89–1.12 Hz, 0.23 Hz wide) is resolved; the 50 Hz band (44.7–56.2 Hz) crosses f_max,
    /// so the tables end with the 40 Hz band. N = 32, dt = 0.04 s (df = 0.78 Hz, f_max =
    /// 12.5 Hz): the lowest band 2 bins wide is the 8 Hz band (7.08–8.91 Hz, 1.83 Hz wide;
    /// the 6.3 Hz band is 1.46 Hz); the 12.5 Hz band (11.2–14.1 Hz) crosses f_max.
    #[test]
    fn band_range_keeps_resolved_complete_bands() {
        let report = TimeGrid::centred(2048, 0.01).unwrap();
        let (first, last) = band_range(report).unwrap();
        assert_eq!(ThirdOctaveBand::new(first).nominal_hz, 1.0);
        assert_eq!(ThirdOctaveBand::new(last).nominal_hz, 40.0);
        let short = TimeGrid::centred(32, 0.04).unwrap();
        let (first, last) = band_range(short).unwrap();
        assert_eq!(ThirdOctaveBand::new(first).nominal_hz, 8.0);
        assert_eq!(ThirdOctaveBand::new(last).nominal_hz, 10.0);
        // Four samples: df = 2.5 Hz, f_max = 5 Hz; no band is two bins wide below f_max.
        assert_eq!(band_range(TimeGrid::centred(4, 0.1).unwrap()), None);
    }

    /// Each component's results are those of the stage functions on that record, in the
    /// [`Component`] order (exact: the same calls).
    #[test]
    fn components_are_processed_in_order() {
        let grid = TimeGrid::centred(256, 0.01).unwrap();
        let record = |f_hz: f64, a: f64| Signal {
            grid,
            values: grid
                .times_s()
                .iter()
                .map(|t| a * (2.0 * std::f64::consts::PI * f_hz * t).sin() * (-t * t).exp())
                .collect(),
        };
        let v = [record(5.0, 1e-3), record(8.0, 2e-3), record(12.0, 3e-3)];
        let post = post_process(std::slice::from_ref(&v)).unwrap();
        assert_eq!(post.receivers.len(), 1);
        for (c, s) in post.receivers[0].iter().zip(&v) {
            assert_eq!(c.energy_m2_s, signal_energy(s).unwrap());
            assert_eq!(c.kb_f, kb_f(s).unwrap());
        }
        assert_eq!(post.band_range, band_range(grid));
        assert!(post.warnings.is_empty());
    }
}
