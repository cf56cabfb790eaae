//! The stochastic prediction end to end (report §2.4, refs [64, 76]): for a random road, the
//! RMS particle velocity against time during the passage, its maximum, the expected peak and
//! its spread, and one-third-octave RMS spectra, either from the spectra
//! ([`predict_stochastic`], [`crate::stochastic`]) or from an ensemble of deterministic runs
//! on independent seeded realizations ([`predict_monte_carlo`], the cross-check).

use super::{
    predict_on_site, site_grid_params, PredictOptions, PredictionError, StageTimings, Xyz,
};
use crate::fourier::TimeGrid;
use crate::geometry::Receiver;
use crate::profile::{ProfileConfig, Unevenness};
use crate::progress::Observer;
use crate::response::quantiles::{Quantiles, QuantilesXyz};
use crate::response::{band_range, band_spectrum, ThirdOctaveBand};
use crate::scenario::{ComputationMethod, Scenario, SiteScenario, SourceScenario};
use crate::stochastic::{
    nonstationary_peak, stochastic_response, welch_psd, AxleLoadSpectra, EnsembleStatistics,
    PpvStatistics, StochasticError, StochasticResponse, StochasticResponseOptions,
    StochasticWarning, UnevennessPsd, WELCH_SEGMENTS,
};
use crate::transfer::store::SiteStore;
use crate::transfer::{transfer_functions, TransferFunctions, TransferGridParams};
use crate::vehicle::ContactModel;
use crate::warning::Warning;
use rayon::prelude::*;
use serde::Serialize;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Instant;

/// Images of the random loads closer than this multiple of the farthest receiver distance
/// are warned about: 5 × 40 m = 200 m for the §3.5.2 site, where at 10 Hz the image's
/// surface waves have lost a factor `sqrt(5) exp(2π β f Δr / C_R) ≈ 13` (β = 0.025,
/// `Δr` = 160 m, `C_R` ≈ 140 m/s) against the vehicle's: 0.6 % of the variance.
pub const IMAGE_DISTANCE_FACTOR: f64 = 5.0;

/// Which statistical route produced a [`StochasticPrediction`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum StochasticMethod {
    /// The spectral route of [`crate::stochastic`].
    Stochastic,
    /// An ensemble of deterministic runs.
    MonteCarlo,
}

/// How the stochastic routes run.
#[derive(Clone, Copy, Default)]
pub struct StochasticOptions<'a> {
    /// The site store and the progress of the site's transfer functions.
    pub predict: PredictOptions<'a>,
    /// Told the progress of a Monte Carlo run, one unit per realization.
    pub realizations: Option<&'a dyn Observer>,
    /// Also the RMS against time per one-third-octave band (stochastic route only).
    pub band_rms_time: bool,
}

/// Peak statistics of one record: from the peak-factor model
/// ([`crate::stochastic::nonstationary_peak`]) or from the realizations' PPVs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PeakEstimate {
    /// Largest RMS over the record \[m/s\].
    pub rms_max_m_s: f64,
    /// Time of the largest RMS \[s\].
    pub rms_max_time_s: f64,
    /// Expected peak `E[max |v|]` \[m/s\].
    pub expected_peak_m_s: f64,
    /// Standard deviation of the peak \[m/s\].
    pub peak_std_m_s: f64,
}

/// The result of a stochastic or Monte Carlo prediction, receivers in the scenario's order.
#[derive(Debug, Clone)]
pub struct StochasticPrediction {
    /// The route.
    pub method: StochasticMethod,
    /// The receivers.
    pub receivers: Vec<Receiver>,
    /// The record's grid.
    pub grid: TimeGrid,
    /// RMS particle velocity `σ_v(t_j)` per receiver and component \[m/s\] (Monte Carlo: the
    /// ensemble RMS).
    pub rms_velocity_m_s: Vec<[Vec<f64>; 3]>,
    /// Monte Carlo: the standard error of the ensemble RMS \[m/s\].
    pub rms_std_error_m_s: Option<Vec<[Vec<f64>; 3]>>,
    /// Per receiver and component.
    pub peaks: Vec<[PeakEstimate; 3]>,
    /// The one-third-octave bands of the spectra (none when the grid resolves none).
    pub bands: Vec<ThirdOctaveBand>,
    /// Expected RMS per band over the record, `sqrt(E[E_k] / T)` \[m/s\].
    pub third_octave_rms_m_s: Vec<[Vec<f64>; 3]>,
    /// The stochastic route's spectra of the source.
    pub axle_load_spectra: Option<AxleLoadSpectra>,
    /// The stochastic route's response statistics (accelerations, energy spectra, band RMS
    /// against time if asked).
    pub response: Option<StochasticResponse>,
    /// Monte Carlo: the PPV distribution per receiver and component.
    pub ppv: Option<Vec<[PpvStatistics; 3]>>,
    /// Monte Carlo: the number of realizations.
    pub realizations: Option<usize>,
    /// Monte Carlo: the ensemble's sums, PPVs and record energies per realization.
    pub ensemble: Option<EnsembleStatistics>,
    /// Warnings of every stage.
    pub warnings: Vec<Warning>,
    /// Whether the site's transfer functions came from the site store.
    pub site_from_store: bool,
    /// Stage timings (`synthesis_s`: the statistics).
    pub timings: StageTimings,
}

/// One-third-octave RMS spectra of a receiver.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BandsXyz {
    /// Exact mid-band frequencies \[Hz\].
    pub centre_hz: Vec<f64>,
    /// `v_x` per band \[m/s\].
    pub x: Vec<f64>,
    /// `v_y` per band \[m/s\].
    pub y: Vec<f64>,
    /// `v_z` per band \[m/s\].
    pub z: Vec<f64>,
}

/// What a stochastic prediction gives at one receiver: the `receivers` array of
/// `stochastic_summary.json`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StochasticReceiverSummary {
    /// Distance from the road axis \[m\].
    pub x_m: f64,
    /// Position along the road \[m\].
    pub y_m: f64,
    /// Depth \[m\].
    pub depth_m: f64,
    /// Largest RMS velocity over the record \[m/s\].
    pub rms_max_m_s: Xyz,
    /// Expected peak velocity \[m/s\] (Monte Carlo: the mean PPV).
    pub expected_peak_m_s: Xyz,
    /// Standard deviation of the peak \[m/s\].
    pub peak_std_m_s: Xyz,
    /// Expected one-third-octave RMS over the record \[m/s\].
    pub third_octave_rms_m_s: BandsXyz,
    /// Monte Carlo: 5/50/95 % quantiles of the PPV \[m/s\].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub ppv_quantiles_m_s: Option<QuantilesXyz>,
    /// Monte Carlo: standard error of the mean PPV \[m/s\].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub ppv_mean_std_error_m_s: Option<Xyz>,
}

impl StochasticPrediction {
    /// One summary per receiver.
    pub fn receiver_summaries(&self) -> Vec<StochasticReceiverSummary> {
        self.receivers
            .iter()
            .enumerate()
            .map(|(r, receiver)| {
                let p = &self.peaks[r];
                let xyz = |f: &dyn Fn(&PeakEstimate) -> f64| Xyz {
                    x: f(&p[0]),
                    y: f(&p[1]),
                    z: f(&p[2]),
                };
                let bands = &self.third_octave_rms_m_s[r];
                let quantiles = self.ppv.as_ref().map(|ppv| {
                    let q = |c: usize| Quantiles {
                        p05: ppv[r][c].quantiles[0].value,
                        p50: ppv[r][c].quantiles[1].value,
                        p95: ppv[r][c].quantiles[2].value,
                    };
                    QuantilesXyz {
                        x: q(0),
                        y: q(1),
                        z: q(2),
                    }
                });
                StochasticReceiverSummary {
                    x_m: receiver.x_m,
                    y_m: receiver.y_m,
                    depth_m: receiver.depth_m,
                    rms_max_m_s: xyz(&|e| e.rms_max_m_s),
                    expected_peak_m_s: xyz(&|e| e.expected_peak_m_s),
                    peak_std_m_s: xyz(&|e| e.peak_std_m_s),
                    third_octave_rms_m_s: BandsXyz {
                        centre_hz: self.bands.iter().map(|b| b.centre_hz).collect(),
                        x: bands[0].clone(),
                        y: bands[1].clone(),
                        z: bands[2].clone(),
                    },
                    ppv_quantiles_m_s: quantiles,
                    ppv_mean_std_error_m_s: self.ppv.as_ref().map(|ppv| Xyz {
                        x: ppv[r][0].mean_std_error,
                        y: ppv[r][1].mean_std_error,
                        z: ppv[r][2].mean_std_error,
                    }),
                }
            })
            .collect()
    }
}

/// The unevenness PSD of a random road profile: an ISO 8608 record's class and band, or
/// Welch's estimate ([`WELCH_SEGMENTS`]) of a measured profile; other shapes are not random.
pub fn random_road_psd(profile: &ProfileConfig) -> Result<UnevennessPsd, StochasticError> {
    match &profile.unevenness {
        Unevenness::Iso8608(r) => Ok(UnevennessPsd::Iso8608 {
            class: r.roughness.class,
            level: r.roughness.level,
            k_min_rad_m: r.roughness.k_min_rad_m,
            k_max_rad_m: r.roughness.k_max_rad_m,
        }),
        Unevenness::Measured(m) => Ok(UnevennessPsd::Table(welch_psd(m, WELCH_SEGMENTS)?)),
        _ => Err(StochasticError::NotRandomRoad),
    }
}

/// The site's transfer functions for `params`, from `store` when it holds them.
fn site_table(
    site: &SiteScenario,
    params: TransferGridParams,
    options: &PredictOptions,
    warnings: &mut Vec<Warning>,
) -> Result<(TransferFunctions, bool), crate::Error> {
    let omegas = site.transfer_omegas();
    let request = site.transfer_request(&omegas, params);
    let (table, from_store) = match options.store {
        Some(store) => {
            let fetched = store
                .transfer_functions(&request, options.progress)
                .map_err(PredictionError::from)?;
            if let Some(e) = fetched.write_error {
                warnings.push(Warning::StoreNotWritten {
                    dir: SiteStore::dir(store).to_path_buf(),
                    cause: e.to_string(),
                });
            }
            (fetched.table, fetched.from_store)
        }
        None => (
            transfer_functions(&request, options.progress).map_err(PredictionError::from)?,
            false,
        ),
    };
    warnings.extend(table.info.warnings.iter().cloned().map(Warning::Transfer));
    Ok((table, from_store))
}

/// The warnings every statistical route shares: images of the loads near the receivers, and
/// an ISO record other than the road driven during the record.
fn route_warnings(source: &SourceScenario, site: &SiteScenario) -> Vec<Warning> {
    let mut warnings = Vec::new();
    let window_m = source.speed_m_s * source.grid.duration_s();
    let farthest_m = site
        .receivers
        .iter()
        .map(|r| (r.x_m - site.x_source_m).hypot(r.depth_m) + r.y_m.abs())
        .fold(0.0, f64::max);
    if window_m < IMAGE_DISTANCE_FACTOR * farthest_m {
        warnings.push(Warning::Stochastic(StochasticWarning::ImagesClose {
            image_distance_m: window_m,
            farthest_m,
        }));
    }
    if let Unevenness::Iso8608(r) = &source.profile.unevenness {
        if (r.roughness.length_m - window_m).abs() > 1e-6 * window_m {
            warnings.push(Warning::Stochastic(StochasticWarning::RecordLength {
                length_m: r.roughness.length_m,
                window_m,
            }));
        }
    }
    warnings
}

/// The stochastic route (module doc of [`crate::stochastic`]) on `scenario`: the spectra of
/// the source from the profile's PSD ([`random_road_psd`]), the site's transfer functions on
/// the `k_y` step `2π df / v` (from `options.predict.store` when it holds them or a finer
/// table of the same site), the RMS velocity against time, the expected peak from the
/// non-stationary peak-factor model and the expected one-third-octave RMS.
///
/// Errors when the vehicle does not use linear contact (the spectral route needs the FRFs;
/// Monte Carlo runs take any contact model) or the profile is not random.
pub fn predict_stochastic(
    scenario: &Scenario,
    options: &StochasticOptions,
) -> Result<StochasticPrediction, crate::Error> {
    let (source, site) = (&scenario.source, &scenario.site);
    if source.contact != ContactModel::Linear {
        return Err(StochasticError::NeedsLinearContact.into());
    }
    let psd = random_road_psd(&source.profile)?;
    let started = Instant::now();
    let mut warnings = Vec::new();
    let params = TransferGridParams {
        ky_step_rad_m: 2.0 * std::f64::consts::PI * source.grid.df_hz() / source.speed_m_s,
        ..TransferGridParams::default()
    };
    let (table, from_store) = site_table(site, params, &options.predict, &mut warnings)?;
    let site_s = started.elapsed().as_secs_f64();
    let started = Instant::now();
    let spectra = AxleLoadSpectra::new(
        &source.vehicle,
        &psd,
        source.profile.enveloping.as_ref(),
        source.speed_m_s,
        source.front_axle_y_at_t0_m,
        source.grid,
    )?;
    let response = stochastic_response(
        &table,
        &spectra,
        &site.receivers,
        &StochasticResponseOptions {
            band_rms_time: options.band_rms_time,
        },
    )?;
    let times = source.grid.times_s();
    let dt = source.grid.dt_s;
    let peaks = (0..site.receivers.len())
        .map(|r| {
            std::array::from_fn(|c| {
                let sv = &response.rms_velocity_m_s[r][c];
                let stats = nonstationary_peak(
                    sv,
                    &response.rms_acceleration_m_s2[r][c],
                    &response.velocity_acceleration_covariance[r][c],
                    dt,
                );
                let (j_max, rms_max) = argmax(sv);
                PeakEstimate {
                    rms_max_m_s: rms_max,
                    rms_max_time_s: times[j_max],
                    expected_peak_m_s: stats.expected_peak,
                    peak_std_m_s: stats.peak_std,
                }
            })
        })
        .collect();
    let (bands, third_octave_rms_m_s) = match band_range(source.grid) {
        Some((first, last)) => {
            let bands = (first..=last).map(ThirdOctaveBand::new).collect();
            let rms = response
                .energy_spectral_density
                .iter()
                .map(|esd| {
                    let [x, y, z] = esd
                        .each_ref()
                        .map(|e| band_spectrum(e, first, last).map(|b| b.rms_m_s));
                    Ok([x?, y?, z?])
                })
                .collect::<Result<Vec<_>, StochasticError>>()?;
            (bands, rms)
        }
        None => (
            Vec::new(),
            vec![std::array::from_fn(|_| Vec::new()); site.receivers.len()],
        ),
    };
    warnings.extend(route_warnings(source, site));
    Ok(StochasticPrediction {
        method: StochasticMethod::Stochastic,
        receivers: site.receivers.clone(),
        grid: source.grid,
        rms_velocity_m_s: response.rms_velocity_m_s.clone(),
        rms_std_error_m_s: None,
        peaks,
        bands,
        third_octave_rms_m_s,
        axle_load_spectra: Some(spectra),
        response: Some(response),
        ppv: None,
        realizations: None,
        ensemble: None,
        warnings,
        site_from_store: from_store,
        timings: StageTimings {
            site_s,
            synthesis_s: started.elapsed().as_secs_f64(),
            post_processing_s: 0.0,
        },
    })
}

fn argmax(values: &[f64]) -> (usize, f64) {
    values.iter().enumerate().fold(
        (0, f64::NEG_INFINITY),
        |b, (j, &v)| if v > b.1 { (j, v) } else { b },
    )
}

/// The source of realization `seed`: the scenario's ISO 8608 record drawn anew.
fn realization(source: &SourceScenario, seed: u64) -> Result<SourceScenario, crate::Error> {
    let Unevenness::Iso8608(r) = &source.profile.unevenness else {
        return Err(StochasticError::MonteCarloNeedsIso8608.into());
    };
    let mut roughness = r.roughness;
    roughness.seed = seed;
    let mut out = source.clone();
    out.profile.unevenness = Unevenness::Iso8608(roughness.realize()?);
    Ok(out)
}

/// The Monte Carlo route: `realizations` deterministic runs ([`predict_on_site`], the
/// deterministic route itself) on the scenario's ISO 8608 record drawn with the seeds
/// `seed, seed + 1, …` (default: the profile's seed), in parallel, reporting each finished
/// realization to `options.realizations`; the ensemble RMS against time with its standard
/// error, the PPV distribution per receiver and component, and the mean one-third-octave
/// energies. The warnings are those of the first realization, plus a count of the
/// realizations in which a wheel would lose contact.
///
/// Errors when the profile is not an ISO 8608 record or `realizations < 2`.
pub fn predict_monte_carlo(
    scenario: &Scenario,
    realizations: usize,
    seed: Option<u64>,
    options: &StochasticOptions,
) -> Result<StochasticPrediction, crate::Error> {
    let (source, site) = (&scenario.source, &scenario.site);
    if realizations < 2 {
        return Err(StochasticError::BadValue {
            what: "computation.realizations",
            value: realizations as f64,
            allowed: ">= 2",
        }
        .into());
    }
    let Unevenness::Iso8608(r) = &source.profile.unevenness else {
        return Err(StochasticError::MonteCarloNeedsIso8608.into());
    };
    let seed = seed.unwrap_or(r.roughness.seed);
    let started = Instant::now();
    let mut warnings = Vec::new();
    let params = site_grid_params(site, source.speed_m_s).map_err(PredictionError::from)?;
    let (table, from_store) = site_table(site, params, &options.predict, &mut warnings)?;
    let site_s = started.elapsed().as_secs_f64();
    let started = Instant::now();
    let n_rec = site.receivers.len();
    let n_bands = band_range(source.grid).map_or(0, |(a, b)| (b - a + 1) as usize);
    let done = AtomicUsize::new(0);
    let run = |i: usize| -> Result<(crate::prediction::Prediction, bool), crate::Error> {
        let source_i = realization(source, seed.wrapping_add(i as u64))?;
        let p = predict_on_site(&source_i, site, &table)?;
        let lost = !p.axle_loads.loss_of_contact().is_empty()
            || p.axles.iter().any(|a| !a.liftoff.is_empty());
        if let Some(observer) = options.realizations {
            observer.advanced(done.fetch_add(1, Ordering::Relaxed) + 1, realizations);
        }
        Ok((p, lost))
    };
    let add = |stats: &mut EnsembleStatistics, p: &crate::prediction::Prediction| {
        let velocity: Vec<[&[f64]; 3]> = p
            .velocity
            .iter()
            .map(|v| [&v[0].values[..], &v[1].values[..], &v[2].values[..]])
            .collect();
        let bands: Vec<[&[f64]; 3]> = p
            .post
            .receivers
            .iter()
            .map(|c| {
                c.each_ref()
                    .map(|c| c.bands.as_ref().map_or(&[][..], |b| &b.energy_m2_s[..]))
            })
            .collect();
        let ppv: Vec<[f64; 3]> = p
            .ppv
            .iter()
            .map(|s| [s.x.ppv_m_s, s.y.ppv_m_s, s.z.ppv_m_s])
            .collect();
        let energy: Vec<[f64; 3]> = p
            .post
            .receivers
            .iter()
            .map(|c| c.each_ref().map(|c| c.energy_m2_s))
            .collect();
        stats.add(&velocity, &bands, &ppv, &energy);
    };
    let (first, first_lost) = run(0)?;
    warnings.extend(first.warnings.iter().cloned());
    let mut stats = EnsembleStatistics::new(n_rec, source.grid.n, n_bands);
    add(&mut stats, &first);
    let (rest, lost) = (1..realizations)
        .into_par_iter()
        .try_fold(
            || {
                (
                    EnsembleStatistics::new(n_rec, source.grid.n, n_bands),
                    0usize,
                )
            },
            |(mut acc, lost), i| {
                let (p, l) = run(i)?;
                add(&mut acc, &p);
                Ok::<_, crate::Error>((acc, lost + usize::from(l)))
            },
        )
        .try_reduce(
            || {
                (
                    EnsembleStatistics::new(n_rec, source.grid.n, n_bands),
                    0usize,
                )
            },
            |a, b| Ok((a.0.merge(b.0), a.1 + b.1)),
        )?;
    let stats = stats.merge(rest);
    let lost = lost + usize::from(first_lost);
    if lost > 0 {
        warnings.push(Warning::Stochastic(StochasticWarning::LossOfContact {
            realizations: lost,
            of: realizations,
        }));
    }
    warnings.extend(route_warnings(source, site));
    let (rms, se) = stats.rms();
    let times = source.grid.times_s();
    let ppv: Vec<[PpvStatistics; 3]> = stats
        .ppv_m_s
        .iter()
        .map(|c| c.each_ref().map(|v| PpvStatistics::of(v)))
        .collect();
    let peaks = (0..n_rec)
        .map(|r| {
            std::array::from_fn(|c| {
                let (j, rms_max) = argmax(&rms[r][c]);
                PeakEstimate {
                    rms_max_m_s: rms_max,
                    rms_max_time_s: times[j],
                    expected_peak_m_s: ppv[r][c].mean,
                    peak_std_m_s: ppv[r][c].std,
                }
            })
        })
        .collect();
    let duration = source.grid.duration_s();
    let count = stats.realizations as f64;
    let third_octave_rms_m_s = stats
        .sum_band_energy_m2_s
        .iter()
        .map(|c| {
            c.each_ref()
                .map(|e| e.iter().map(|s| (s / count / duration).sqrt()).collect())
        })
        .collect();
    Ok(StochasticPrediction {
        method: StochasticMethod::MonteCarlo,
        receivers: site.receivers.clone(),
        grid: source.grid,
        rms_velocity_m_s: rms,
        rms_std_error_m_s: Some(se),
        peaks,
        bands: band_range(source.grid)
            .map(|(a, b)| (a..=b).map(ThirdOctaveBand::new).collect())
            .unwrap_or_default(),
        third_octave_rms_m_s,
        axle_load_spectra: None,
        response: None,
        ppv: Some(ppv),
        realizations: Some(stats.realizations),
        ensemble: Some(stats),
        warnings,
        site_from_store: from_store,
        timings: StageTimings {
            site_s,
            synthesis_s: started.elapsed().as_secs_f64(),
            post_processing_s: 0.0,
        },
    })
}

/// Dispatches on `scenario.source.method`: `None` for the deterministic method (call
/// [`super::predict`]), else the stochastic or Monte Carlo prediction.
pub fn predict_statistics(
    scenario: &Scenario,
    options: &StochasticOptions,
) -> Option<Result<StochasticPrediction, crate::Error>> {
    match scenario.source.method {
        ComputationMethod::Deterministic => None,
        ComputationMethod::Stochastic => Some(predict_stochastic(scenario, options)),
        ComputationMethod::MonteCarlo { realizations, seed } => {
            Some(predict_monte_carlo(scenario, realizations, seed, options))
        }
    }
}
