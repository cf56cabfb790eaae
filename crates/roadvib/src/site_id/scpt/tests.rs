use super::*;
use crate::fourier::pulses::ricker;

/// Records of 0.2 s at `rate` of a 100 Hz Ricker pulse arriving at `t1` and `t2` (geometric
/// spreading 1/R), plus a deterministic pseudo-random noise of relative level `noise`.
fn records(rate: f64, t1: f64, t2: f64, r1: f64, r2: f64, noise: f64) -> (Vec<f64>, Vec<f64>) {
    let n = (0.2 * rate) as usize;
    let mut state = 12345_u64;
    let mut next = || {
        state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (state >> 11) as f64 / (1u64 << 53) as f64 - 0.5
    };
    let upper = (0..n)
        .map(|i| ricker(i as f64 / rate, t1, 100.0, 1.0 / r1) + noise / r1 * next())
        .collect();
    let lower = (0..n)
        .map(|i| ricker(i as f64 / rate, t2, 100.0, 1.0 / r2) + noise / r1 * next())
        .collect();
    (upper, lower)
}

/// A shot in a homogeneous soil of velocity `v` (straight rays exact): arrivals `R/v` plus a
/// trigger delay of 20 ms.
fn homogeneous_shot(v: f64, z1: f64, s: f64, rate: f64, noise: f64) -> Shot {
    let (r1, r2) = (slant_path_m(z1, s), slant_path_m(z1 + 1.0, s));
    let (upper, lower) = records(rate, 0.02 + r1 / v, 0.02 + r2 / v, r1, r2, noise);
    Shot {
        depth_upper_m: z1,
        depth_lower_m: z1 + 1.0,
        wave: Wave::S,
        upper,
        lower,
        sample_rate_hz: rate,
    }
}

/// Homogeneous soil, v_s = 180 m/s, source 1 m off the axis, geophones 1 m apart, 10 kHz:
/// both methods give 180 m/s at every depth 1–10 m. The delays are 4.6–5.5 ms (not whole
/// samples): the parabola through the cross-correlation peak leaves 2.3e-6 (measured) for
/// these 100 Hz pulses sampled 100 times per period, where the whole-sample lag alone would
/// be off by up to 1 %; the first-arrival picks (linear interpolation of the threshold
/// crossing, on the pulse's leading lobe) 1.6e-4.
#[test]
fn a_homogeneous_soil_gives_its_velocity_at_every_depth() {
    for depth in 1..=10 {
        let shot = homogeneous_shot(180.0, depth as f64, 1.0, 10_000.0, 0.0);
        let cc = interval_velocity(&shot, 1.0, DelayMethod::CrossCorrelation, 0.05).unwrap();
        assert!(
            (cc.velocity_m_s / 180.0 - 1.0).abs() < 5e-4,
            "{depth} m: {cc:?}"
        );
        assert!(cc.correlation > 0.999, "{cc:?}");
        let fa = DelayMethod::FirstArrival {
            fraction: DEFAULT_ARRIVAL_FRACTION,
        };
        let picks = interval_velocity(&shot, 1.0, fa, 0.05).unwrap();
        assert!(
            (picks.velocity_m_s / 180.0 - 1.0).abs() < 0.02,
            "{depth} m: {picks:?}"
        );
        // R₂ − R₁ by hand at 1 m: √5 − √2.
        if depth == 1 {
            assert!((cc.path_difference_m - (5f64.sqrt() - 2f64.sqrt())).abs() < 1e-15);
        }
    }
}

/// With uniform noise of ±2.5 % of the upper record's peak, the cross-correlation still gives
/// the velocity to 2e-3 (3.5e-4 measured), and its normalised peak drops below 1.
#[test]
fn noise_moves_the_cross_correlation_delay_little() {
    let shot = homogeneous_shot(180.0, 4.0, 1.0, 10_000.0, 0.05);
    let cc = interval_velocity(&shot, 1.0, DelayMethod::CrossCorrelation, 0.05).unwrap();
    assert!((cc.velocity_m_s / 180.0 - 1.0).abs() < 2e-3, "{cc:?}");
    assert!(cc.correlation > 0.9 && cc.correlation < 1.0, "{cc:?}");
}

/// Source on the axis (s = 0: straight rays exact for any layering): a two-layer soil,
/// v_s = 120 m/s to 3 m and 220 m/s below, v_p = 2 v_s, is read back interval by interval;
/// ν = 1/3 from v_p/v_s = 2; the layered model has the two velocities with the boundary at
/// 3 m and the deepest interval's velocities as the half-space.
#[test]
fn a_layered_soil_is_read_back_with_the_source_on_the_axis() {
    let slowness_time = |z: f64, v_top: f64, v_bottom: f64| {
        if z <= 3.0 {
            z / v_top
        } else {
            3.0 / v_top + (z - 3.0) / v_bottom
        }
    };
    let mut intervals = Vec::new();
    for (wave, factor) in [(Wave::S, 1.0), (Wave::P, 2.0)] {
        for top in 1..=5 {
            let (z1, z2) = (top as f64, top as f64 + 1.0);
            let (v1, v2) = (120.0 * factor, 220.0 * factor);
            let (t1, t2) = (slowness_time(z1, v1, v2), slowness_time(z2, v1, v2));
            let (upper, lower) = records(20_000.0, 0.02 + t1, 0.02 + t2, z1, z2, 0.0);
            let shot = Shot {
                depth_upper_m: z1,
                depth_lower_m: z2,
                wave,
                upper,
                lower,
                sample_rate_hz: 20_000.0,
            };
            intervals
                .push(interval_velocity(&shot, 0.0, DelayMethod::CrossCorrelation, 0.05).unwrap());
        }
    }
    let profile = profile_intervals(&intervals);
    assert_eq!(profile.len(), 5);
    for p in &profile {
        let want = if p.depth_bottom_m <= 3.0 {
            120.0
        } else {
            220.0
        };
        let vs = p.vs_m_s.unwrap();
        assert!((vs / want - 1.0).abs() < 1e-3, "{p:?}");
        assert!(
            (p.vp_m_s.unwrap() / (2.0 * want) - 1.0).abs() < 1e-3,
            "{p:?}"
        );
        assert!(
            (p.poisson_ratio().unwrap() - 1.0 / 3.0).abs() < 2e-3,
            "{p:?}"
        );
    }
    let model = layered_model(&profile, 1.0 / 3.0, 1900.0, 0.025).unwrap();
    // Layers 0–2, 2–3 (120 m/s), 3–4, 4–5 (220 m/s), then the half-space from 5 m.
    let layers = model.layers();
    assert_eq!(layers.len(), 4);
    assert_eq!(layers[0].thickness_m, 2.0);
    assert!((layers[1].cs_m_s / 120.0 - 1.0).abs() < 1e-3);
    assert!((layers[2].cs_m_s / 220.0 - 1.0).abs() < 1e-3);
    match model.base() {
        Base::Halfspace(h) => assert!((h.cs_m_s / 220.0 - 1.0).abs() < 1e-3),
        other => panic!("{other:?}"),
    }
}

/// Poisson's ratio from v_p/v_s by the closed form: 1/3 at 2, 0.25 at √3, 0 at √2 (limit),
/// NaN below.
#[test]
fn poisson_ratio_closed_form() {
    assert!((poisson_ratio(2.0, 1.0) - 1.0 / 3.0).abs() < 1e-15);
    assert!((poisson_ratio(3f64.sqrt(), 1.0) - 0.25).abs() < 1e-15);
    assert!(poisson_ratio(1.4, 1.0).is_nan());
}

/// A silent record, reversed depths and a lower geophone that hears the wave first are
/// errors that name the shot.
#[test]
fn bad_shots_are_named() {
    let mut shot = homogeneous_shot(180.0, 2.0, 1.0, 10_000.0, 0.0);
    shot.upper = vec![0.0; shot.upper.len()];
    let e = interval_velocity(&shot, 1.0, DelayMethod::CrossCorrelation, 0.05).unwrap_err();
    assert!(e.to_string().contains("shot at 2 m"), "{e}");
    let mut shot = homogeneous_shot(180.0, 2.0, 1.0, 10_000.0, 0.0);
    shot.depth_lower_m = 1.5;
    let e = interval_velocity(&shot, 1.0, DelayMethod::CrossCorrelation, 0.05).unwrap_err();
    assert!(e.to_string().contains("lower geophone"), "{e}");
    let mut shot = homogeneous_shot(180.0, 2.0, 1.0, 10_000.0, 0.0);
    std::mem::swap(&mut shot.upper, &mut shot.lower);
    let fa = DelayMethod::FirstArrival { fraction: 0.1 };
    let e = interval_velocity(&shot, 1.0, fa, 0.05).unwrap_err();
    assert!(e.to_string().contains("delay"), "{e}");
}
