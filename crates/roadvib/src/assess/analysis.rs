//! The quantities of one passage record that the standards evaluate, computed once per
//! passage and shared by every standard ([`PassageAnalysis`]).

use super::weighting::{weight_velocity_spectrum, Weighting};
use super::{AssessmentRequest, Standard};
use crate::fourier::{forward_real, inverse_real, Signal, Spectrum};
use crate::prediction::PPV_OVERSAMPLING;
use crate::response::{
    kb_weighting, ppv, running_rms, PeakRefinement, PpvSummary, ResponseError, ThirdOctaveBand,
    TAU_FAST_S,
};
use num_complex::Complex64;

/// Time constant of the "slow" exponential running RMS \[s\]: NS 8176:2017 (`v_w`, "slow") and
/// the 1 s RMS of the FTA manual's `L_v` (as a sound level meter's S time weighting).
pub const TAU_SLOW_S: f64 = 1.0;

/// Band number of the lowest one-third-octave band analysed (1 Hz, FTA criteria's range).
pub const LOWEST_BAND_INDEX: i32 = -30;
/// Band number of the highest one-third-octave band analysed (80 Hz).
pub const HIGHEST_BAND_INDEX: i32 = -11;

/// One passage's velocity record reduced to what the standards need; component order x, y, z.
#[derive(Debug, Clone, PartialEq)]
pub struct PassageAnalysis {
    /// Band-limited peaks (oversampled by [`PPV_OVERSAMPLING`]).
    pub ppv: PpvSummary,
    /// Frequency of the largest amplitude-spectrum value (DC excluded) per component \[Hz\].
    pub dominant_frequency_hz: [f64; 3],
    /// `KB_F,max` per component \[m/s\]: KB weighting, running RMS with τ = 0.125 s. (This and
    /// the next quantities are NaN when analysed for a request that does not read them,
    /// [`Needs`].)
    pub kb_f_max_m_s: [f64; 3],
    /// Maximum of the `W_m`-velocity-weighted running RMS, τ = 1 s, per component \[m/s\].
    pub wm_v_max_m_s: [f64; 3],
    /// Maximum of the unweighted running RMS, τ = 1 s, per component \[m/s\].
    pub rms_slow_max_m_s: [f64; 3],
    /// Per one-third-octave band (1 Hz to 80 Hz, those with their centre below the Nyquist
    /// frequency): the maximum of the band's running RMS, τ = 1 s, per component \[m/s\].
    /// Empty when analysed for a request that does not read them ([`Self::analyse`]).
    pub bands: Vec<(ThirdOctaveBand, [f64; 3])>,
    /// Vibration dose value `(∫ a_w⁴ dt)^¼` per component, `W_d` on x and y, `W_b` on z
    /// \[m/s^1.75\].
    pub vdv_m_s175: [f64; 3],
}

fn weighted(spectrum: &Spectrum, weighting: Weighting) -> Result<Signal, ResponseError> {
    Ok(inverse_real(&weight_velocity_spectrum(
        spectrum, weighting,
    ))?)
}

/// `(Σ a_j⁴ dt)^¼`: the VDV integral of the sampled weighted acceleration.
pub fn vibration_dose_value(acceleration: &Signal) -> f64 {
    let sum: f64 = acceleration.values.iter().map(|a| a.powi(4)).sum();
    (sum * acceleration.grid.dt_s).powf(0.25)
}

/// The ideal band-pass `[f_1, f_2)` of a spectrum.
fn band_pass(spectrum: &Spectrum, band: &ThirdOctaveBand) -> Spectrum {
    let grid = spectrum.grid;
    let values = spectrum
        .values
        .iter()
        .zip(grid.frequencies_hz())
        .map(|(v, f)| {
            if f >= band.lower_hz && f < band.upper_hz {
                *v
            } else {
                Complex64::new(0.0, 0.0)
            }
        })
        .collect();
    Spectrum { grid, values }
}

/// What an analysis computes beyond the PPV and the dominant frequencies: the quantities the
/// requested standards read (a map assesses hundreds of points, and each weighted quantity is
/// a transform and a running RMS per component).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Needs {
    /// [`PassageAnalysis::kb_f_max_m_s`] (DIN 4150-2, SBR B).
    pub kb_f: bool,
    /// [`PassageAnalysis::wm_v_max_m_s`] (NS 8176).
    pub wm_v: bool,
    /// [`PassageAnalysis::rms_slow_max_m_s`] (FTA).
    pub rms_slow: bool,
    /// [`PassageAnalysis::bands`] (FTA's detailed criterion).
    pub bands: bool,
    /// [`PassageAnalysis::vdv_m_s175`] (BS 6472).
    pub vdv: bool,
}

impl Needs {
    /// Every quantity.
    pub const ALL: Self = Self {
        kb_f: true,
        wm_v: true,
        rms_slow: true,
        bands: true,
        vdv: true,
    };

    /// What the standards of `request` read (DIN 4150-3 and SBR A the PPV and dominant
    /// frequencies only, which every analysis has).
    pub fn of(request: &AssessmentRequest) -> Self {
        let wants = |s: Standard| request.standards.contains(&s);
        Self {
            kb_f: wants(Standard::Din4150_2) || wants(Standard::SbrB),
            wm_v: wants(Standard::Ns8176),
            rms_slow: wants(Standard::Fta),
            bands: wants(Standard::Fta) && request.fta_detailed_criterion.is_some(),
            vdv: wants(Standard::Bs6472),
        }
    }
}

impl PassageAnalysis {
    /// Analyse `[v_x, v_y, v_z]` \[m/s\]: every quantity.
    ///
    /// Errors when the grids differ, a buffer does not match its grid or a sample is not finite.
    pub fn new(velocity: &[Signal; 3]) -> Result<Self, ResponseError> {
        Self::analyse(velocity, None, Needs::ALL)
    }

    /// [`Self::new`] for the quantities in `needs` (the others NaN, [`Self::bands`] empty),
    /// with the PPV `known_ppv` when it is already known — [`ppv()`] of the same record with
    /// [`PPV_OVERSAMPLING`], as a prediction's [`crate::Prediction::ppv`] — instead of
    /// computing it again.
    pub fn analyse(
        velocity: &[Signal; 3],
        known_ppv: Option<&PpvSummary>,
        needs: Needs,
    ) -> Result<Self, ResponseError> {
        let [x, y, z] = velocity;
        let ppv = match known_ppv {
            Some(p) => {
                crate::response::ppv::check_same_grid(x, y, z)?;
                *p
            }
            None => ppv(
                x,
                y,
                z,
                PeakRefinement::Oversampled {
                    factor: PPV_OVERSAMPLING,
                },
            )?,
        };
        let grid = x.grid;
        let bands: Vec<ThirdOctaveBand> = (LOWEST_BAND_INDEX..=HIGHEST_BAND_INDEX)
            .map(ThirdOctaveBand::new)
            .filter(|b| needs.bands && b.centre_hz < grid.f_max_hz())
            .collect();
        let mut out = Self {
            ppv,
            dominant_frequency_hz: [0.0; 3],
            kb_f_max_m_s: [f64::NAN; 3],
            wm_v_max_m_s: [f64::NAN; 3],
            rms_slow_max_m_s: [f64::NAN; 3],
            bands: bands.iter().map(|b| (*b, [0.0; 3])).collect(),
            vdv_m_s175: [f64::NAN; 3],
        };
        for (i, signal) in velocity.iter().enumerate() {
            let spectrum = forward_real(signal)?;
            let frequencies = grid.frequencies_hz();
            let mut best = 1;
            for m in 1..spectrum.values.len() {
                if spectrum.values[m].norm() > spectrum.values[best].norm() {
                    best = m;
                }
            }
            out.dominant_frequency_hz[i] = frequencies.get(best).copied().unwrap_or(0.0);
            // The unweighted running RMS checks every sample is finite, whether or not its
            // value is read.
            let rms_slow = running_rms(signal, TAU_SLOW_S)?.max_m_s;
            if needs.rms_slow {
                out.rms_slow_max_m_s[i] = rms_slow;
            }
            if needs.kb_f {
                let kb = inverse_real(&kb_weighting(&spectrum)?)?;
                out.kb_f_max_m_s[i] = running_rms(&kb, TAU_FAST_S)?.max_m_s;
            }
            if needs.wm_v {
                out.wm_v_max_m_s[i] =
                    running_rms(&weighted(&spectrum, Weighting::WmVelocity)?, TAU_SLOW_S)?.max_m_s;
            }
            for (band, values) in out.bands.iter_mut() {
                let filtered = inverse_real(&band_pass(&spectrum, band))?;
                values[i] = running_rms(&filtered, TAU_SLOW_S)?.max_m_s;
            }
            if needs.vdv {
                let dose_weighting = if i == 2 { Weighting::Wb } else { Weighting::Wd };
                out.vdv_m_s175[i] = vibration_dose_value(&weighted(&spectrum, dose_weighting)?);
            }
        }
        Ok(out)
    }

    /// Index (0 = x, 1 = y, 2 = z) and value of the largest of three per-component values.
    pub fn largest(values: &[f64; 3]) -> (usize, f64) {
        let mut best = 0;
        for i in 1..3 {
            if values[i] > values[best] {
                best = i;
            }
        }
        (best, values[best])
    }

    /// The PPV of component `i` (0 = x, 1 = y, 2 = z) \[m/s\].
    pub fn ppv_m_s(&self, i: usize) -> f64 {
        [self.ppv.x.ppv_m_s, self.ppv.y.ppv_m_s, self.ppv.z.ppv_m_s][i]
    }
}

/// The axis name (`x`, `y`, `z`) of component index `i`.
pub fn axis_name(i: usize) -> &'static str {
    ["x", "y", "z"][i]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fourier::TimeGrid;
    use std::f64::consts::PI;

    /// VDV of a stationary sine over whole periods: `∫ A⁴ sin⁴ dt = 3 A⁴ T / 8`; the sample sum
    /// of sin⁴ over whole periods is exact (its harmonics up to 4f are below the sampling rate).
    #[test]
    fn vdv_of_a_sine_is_the_closed_form() {
        let grid = TimeGrid::new(2000, 0.001, 0.0).unwrap();
        let (a, f) = (0.3, 10.0);
        let s = Signal {
            grid,
            values: grid
                .times_s()
                .iter()
                .map(|t| a * (2.0 * PI * f * t).sin())
                .collect(),
        };
        let exact = (3.0 * a.powi(4) * grid.duration_s() / 8.0).powf(0.25);
        assert!((vibration_dose_value(&s) - exact).abs() < 1e-14 * exact.max(1.0));
    }

    /// A weighted tone: the VDV of `W_b` applied to the acceleration of `v = A sin(ωt)` is
    /// `(3/8 (A ω |W_b|)⁴ T)^¼`, the tone being on a bin (periodic over the record).
    #[test]
    fn weighted_vdv_of_a_velocity_tone() {
        let grid = TimeGrid::new(2048, 0.01, 0.0).unwrap();
        let m = 164;
        let f = m as f64 * grid.df_hz(); // 8.0 Hz
        let omega = 2.0 * PI * f;
        let a = 1e-3;
        let tone = Signal {
            grid,
            values: grid
                .times_s()
                .iter()
                .map(|t| a * (omega * t).sin())
                .collect(),
        };
        let zero = Signal {
            grid,
            values: vec![0.0; grid.n],
        };
        let analysis = PassageAnalysis::new(&[zero.clone(), zero.clone(), tone.clone()]).unwrap();
        let amplitude = a * omega * Weighting::Wb.at_hz(f).norm();
        let exact = (3.0 * amplitude.powi(4) * grid.duration_s() / 8.0).powf(0.25);
        let got = analysis.vdv_m_s175[2];
        assert!((got - exact).abs() < 1e-12, "{got} vs {exact}");
        assert_eq!(analysis.vdv_m_s175[0], 0.0);
        assert!((analysis.dominant_frequency_hz[2] - f).abs() < 1e-12);

        // Without the bands every other quantity is the same to the bit; the 8 Hz tone's
        // energy is in the 8 Hz band (RMS a/√2 once the 1 s running RMS has settled).
        let without = PassageAnalysis::analyse(
            &[zero.clone(), zero, tone],
            None,
            Needs {
                bands: false,
                ..Needs::ALL
            },
        )
        .unwrap();
        assert!(without.bands.is_empty());
        let band_8 = analysis
            .bands
            .iter()
            .find(|(b, _)| b.nominal_hz == 8.0)
            .expect("an 8 Hz band")
            .1[2];
        assert!((band_8 / (a / 2f64.sqrt()) - 1.0).abs() < 0.05, "{band_8}");
        assert_eq!(
            PassageAnalysis {
                bands: Vec::new(),
                ..analysis
            },
            without
        );
    }
}
