//! Figures of `roadvib soil invert --plot`: the fit of the dispersion curve and the `V_s`
//! profile with the accepted models' envelope.

use crate::plot::Scale;
use crate::point_plot::{point_plot, Marker, PointFigure, PointSeries};
use anyhow::Result;
use roadvib::site_id::profile::{vs_at_depth_m_s, VsEnvelope};
use roadvib::site_id::Inversion;
use std::path::Path;

/// `fit.png` (observed phase velocities with ±σ bars as points, the best model's curve) and
/// `vs_profile.png` (V_s against depth: the best model, the accepted models' 5–95 % and
/// min–max envelopes).
pub fn write_inversion_plots(
    out: &Path,
    inversion: &Inversion,
    envelope: &VsEnvelope,
) -> Result<()> {
    let fit = &inversion.fit;
    let observed: Vec<(f64, f64)> = fit
        .iter()
        .map(|p| (p.frequency_hz, p.c_observed_m_s))
        .collect();
    let low: Vec<(f64, f64)> = fit
        .iter()
        .map(|p| (p.frequency_hz, p.c_observed_m_s - p.sigma_m_s))
        .collect();
    let high: Vec<(f64, f64)> = fit
        .iter()
        .map(|p| (p.frequency_hz, p.c_observed_m_s + p.sigma_m_s))
        .collect();
    let fitted: Vec<(f64, f64)> = fit.iter().map(|p| (p.frequency_hz, p.c_fit_m_s)).collect();
    let series = |label: &str, points: Vec<(f64, f64)>, marker, line, colour| PointSeries {
        label: label.to_string(),
        points,
        marker,
        line,
        colour,
    };
    point_plot(
        &out.join("fit.png"),
        &PointFigure {
            title: format!(
                "dispersion: observed and best model (relative RMS {:.2} %)",
                100.0 * inversion.misfit_rms_relative
            ),
            x_label: "f [Hz]".into(),
            y_label: "phase velocity [m/s]".into(),
            x_scale: Scale::Log,
            y_scale: Scale::Linear,
            x_range: None,
            y_range: None,
            series: vec![
                series("observed", observed, Some(Marker::Dot), false, 0),
                series("observed − σ", low, Some(Marker::Cross), false, 0),
                series("observed + σ", high, Some(Marker::Cross), false, 0),
                series("best model", fitted, None, true, 1),
            ],
        },
    )?;
    let depths = &envelope.depth_m;
    let best: Vec<f64> = depths
        .iter()
        .map(|&z| vs_at_depth_m_s(&inversion.best.profile, z).unwrap_or(f64::NAN))
        .collect();
    let curve = |values: &[f64]| -> Vec<(f64, f64)> {
        depths.iter().copied().zip(values.iter().copied()).collect()
    };
    point_plot(
        &out.join("vs_profile.png"),
        &PointFigure {
            title: format!(
                "V_s against depth: best model and {} accepted models",
                inversion.ensemble.len()
            ),
            x_label: "depth [m]".into(),
            y_label: "V_s [m/s]".into(),
            x_scale: Scale::Linear,
            y_scale: Scale::Linear,
            x_range: None,
            y_range: None,
            series: vec![
                series("best model", curve(&best), None, true, 1),
                series("accepted: 5 %", curve(&envelope.p05_m_s), None, true, 0),
                series("accepted: 95 %", curve(&envelope.p95_m_s), None, true, 0),
                series("accepted: min", curve(&envelope.min_m_s), None, true, 2),
                series("accepted: max", curve(&envelope.max_m_s), None, true, 2),
            ],
        },
    )
}
