//! Sweeps on the §3.5.2 case on a short record (N = 128, dt = 0.05 s: 64 frequencies to
//! 10 Hz), so that a site costs a fraction of a second: cases against single predictions of
//! their own text, failed cases, the image distance, the grouping by site, the lines.

use super::*;
use crate::prediction::{ReceiverSummary, Xyz};
use crate::scenario::examples;
use crate::{predict, PredictOptions};

fn short_plateau() -> String {
    let mut d = ScenarioDocument::parse(examples::FE7_PLATEAU.text).unwrap();
    d.set("computation.n_samples", 128).unwrap();
    d.set("computation.dt_s", 0.05).unwrap();
    d.to_string()
}

fn sweep(axes: &[&str]) -> Sweep {
    let axes = axes.iter().map(|a| SweepAxis::parse(a).unwrap()).collect();
    Sweep::new(&short_plateau(), Path::new("."), "plateau.toml", axes).unwrap()
}

fn store(name: &str) -> (SiteStore, PathBuf) {
    let dir = std::env::temp_dir().join(format!("roadvib-sweep-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    (SiteStore::new(&dir), dir)
}

/// Cases in nested-loop order (first axis slowest), each text holding its values and the
/// sweep's image distance; a negative height is that case's scenario error, naming the key.
#[test]
fn cases_are_the_product_of_the_axes() {
    let s = sweep(&[
        "profile.height_m=0.12,-0.05",
        "vehicle.speed_m_s=8:14:3",
        "vehicle.contact=linear,unilateral",
    ]);
    assert_eq!(s.cases().len(), 12);
    let c = &s.cases()[7]; // height index 1, speed index 0, contact index 1
    assert_eq!(
        c.values,
        vec![
            SweepValue::Float(-0.05),
            SweepValue::Integer(8),
            SweepValue::Text("unilateral".into())
        ]
    );
    let e = c.scenario.as_ref().unwrap_err();
    assert_eq!(e.stage, CaseStage::Scenario);
    assert!(e.message.contains("profile.height_m"), "{}", e.message);
    let ok = s.cases()[5].scenario.as_ref().unwrap(); // 0.12 m, 14 m/s, unilateral
    assert_eq!(ok.source.speed_m_s, 14.0);
    assert_eq!(ok.source.contact, ContactModel::Unilateral);
    // v N dt of the fastest valid case: 14 m/s × 6.4 s.
    let d = s.image_distance_m().unwrap();
    assert!((d - 14.0 * 6.4).abs() < 1e-9 * d, "{d}");
    assert_eq!(ok.site.image_distance_m, Some(d));
    assert_eq!(s.image_distance_case(), Some(4));
    // The text is what a single run reads: it validates to the same scenario.
    let again = Scenario::parse(&s.cases()[5].text, Path::new("."), "x.toml").unwrap();
    assert_eq!(again.site.image_distance_m, Some(d));
    assert_eq!(again.source.speed_m_s, 14.0);
}

/// The image distance's step equals the fastest case's default step bit for bit, so that its
/// site entry is the default run's.
#[test]
fn image_distance_gives_the_default_step_exactly() {
    for v in [
        "13.9",
        "16.11111111111111",
        "5.555555555555555",
        "19.444444444444443",
    ] {
        let s = sweep(&[&format!("vehicle.speed_m_s={v}")]);
        let case = s.cases()[0].scenario.as_ref().unwrap();
        let speed: f64 = v.parse().unwrap();
        let mut default = case.site.clone();
        default.image_distance_m = None;
        assert_eq!(
            case.site.ky_step_rad_m(speed).to_bits(),
            default.ky_step_rad_m(speed).to_bits(),
            "{v} m/s"
        );
    }
    // A scenario that sets its image distance keeps it.
    let mut d = ScenarioDocument::parse(&short_plateau()).unwrap();
    d.set("computation.image_distance_m", 500.0).unwrap();
    let axes = vec![SweepAxis::parse("vehicle.speed_m_s=5,10").unwrap()];
    let s = Sweep::new(&d.to_string(), Path::new("."), "p.toml", axes).unwrap();
    assert_eq!(s.image_distance_m(), None);
    for c in s.cases() {
        assert_eq!(
            c.scenario.as_ref().unwrap().site.image_distance_m,
            Some(500.0)
        );
    }
}

/// Each case equals the single prediction of its own text (the sweep's image distance, N and
/// dt) bit for bit, the fastest case also the default run of the scenario at its speed (no
/// image distance, no store: its site computed apart); the broken case fails alone; one
/// site serves every speed.
#[test]
fn cases_equal_their_single_runs() {
    let s = sweep(&["vehicle.speed_m_s=8,14,-3,11"]);
    let (store, dir) = store("single");
    let options = SweepOptions {
        store: Some(&store),
        ..Default::default()
    };
    let results = s.run(&options);
    assert_eq!(results.sites.len(), 1, "one site for every speed");
    assert!(!results.sites[0].from_store);
    assert_eq!(results.sites[0].cases, vec![0, 1, 3]);
    let failed: Vec<usize> = results.failed().map(|(c, _)| c.index).collect();
    assert_eq!(failed, vec![2]);
    let e = results.cases[2].outcome.as_ref().unwrap_err();
    assert!(e.message.contains("speed_m_s"), "{}", e.message);
    assert_eq!(results.cases[2].site, None);
    for i in [0, 1, 3] {
        let case = &s.cases()[i];
        let scenario = Scenario::parse(&case.text, Path::new("."), "case.toml").unwrap();
        let single = predict(
            &scenario,
            &PredictOptions {
                store: Some(&store),
                progress: None,
            },
        )
        .unwrap();
        let swept = results.cases[i].outcome.as_ref().unwrap();
        assert_eq!(swept.receivers, single.receiver_summaries(), "case {i}");
        assert_eq!(swept.axles, single.axles, "case {i}");
        assert_eq!(swept.warnings, single.warnings, "case {i}");
    }
    // The fastest case (14 m/s) against the scenario's own default run, its site computed apart.
    let mut d = ScenarioDocument::parse(&short_plateau()).unwrap();
    d.set("vehicle.speed_m_s", 14.0).unwrap();
    let default = Scenario::parse(&d.to_string(), Path::new("."), "p.toml").unwrap();
    assert_eq!(default.site.image_distance_m, None);
    let single = predict(&default, &PredictOptions::default()).unwrap();
    let fastest = results.cases[1].outcome.as_ref().unwrap();
    assert_eq!(fastest.receivers, single.receiver_summaries());
    // Run again: the site comes from the store, the numbers are the same.
    let again = s.run(&options);
    assert!(again.sites[0].from_store);
    for (a, b) in again.cases.iter().zip(&results.cases) {
        assert_eq!(
            a.outcome.as_ref().map(|s| &s.receivers),
            b.outcome.as_ref().map(|s| &s.receivers)
        );
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A swept soil makes one site per value; a speed sweep on each shares it; unilateral contact
/// runs through the same chain; the observer hears every case.
#[test]
fn distinct_sites_are_computed_once_each() {
    struct Count(AtomicUsize, AtomicUsize);
    impl SweepObserver for Count {
        fn site_advanced(&self, _: usize, _: usize, _: usize, _: usize) {
            self.0.fetch_add(1, Ordering::Relaxed);
        }
        fn case_finished(&self, _: usize, _: usize) {
            self.1.fetch_add(1, Ordering::Relaxed);
        }
    }
    let count = Count(AtomicUsize::new(0), AtomicUsize::new(0));
    let s = sweep(&[
        "soil.halfspace.cs_m_s=150,200",
        "vehicle.speed_m_s=10,14",
        "vehicle.contact=linear,unilateral",
    ]);
    let results = s.run(&SweepOptions {
        observer: Some(&count),
        cases_at_once: 3,
        ..Default::default()
    });
    assert_eq!(results.sites.len(), 2);
    assert_eq!(results.sites[0].cases, vec![0, 1, 2, 3]);
    assert_eq!(results.sites[1].cases, vec![4, 5, 6, 7]);
    assert_eq!(results.failed().count(), 0);
    // 64 frequencies per site.
    assert_eq!(count.0.load(Ordering::Relaxed), 2 * 64);
    assert_eq!(count.1.load(Ordering::Relaxed), 8);
    let contact: Vec<ContactModel> = results
        .cases
        .iter()
        .map(|c| c.outcome.as_ref().unwrap().contact)
        .collect();
    assert_eq!(contact[0], ContactModel::Linear);
    assert_eq!(contact[1], ContactModel::Unilateral);
    // A stiffer soil moves less at the same speed and contact (half-space: PPV ~ 1/(ρ C_s²)
    // at low frequency; here just the direction, the numbers are the prediction's).
    let ppv = |i: usize| {
        results.cases[i].outcome.as_ref().unwrap().receivers[0]
            .ppv_m_s
            .z
    };
    assert!(ppv(4) < ppv(0), "{} vs {}", ppv(4), ppv(0));
}

/// Lines along an axis: the other axes fixed, the cases by increasing value.
#[test]
fn lines_run_along_one_axis_in_increasing_order() {
    let s = sweep(&[
        "vehicle.speed_m_s=14,8,11",
        "vehicle.contact=linear,unilateral",
    ]);
    let results = SweepResults {
        axes: s.axes().to_vec(),
        image_distance_m: s.image_distance_m(),
        cases: s
            .cases()
            .iter()
            .map(|c| CaseResult {
                index: c.index,
                values: c.values.clone(),
                site: None,
                outcome: Err(CaseError::new(CaseStage::Site, "not run")),
            })
            .collect(),
        sites: vec![],
        timings: SweepTimings::default(),
    };
    let speed = results.lines(0);
    assert_eq!(speed.len(), 2);
    // Speeds 14, 8, 11 are axis indices 0, 1, 2: increasing order 8, 11, 14.
    assert_eq!(speed[0].cases, vec![2, 4, 0]);
    assert_eq!(speed[1].cases, vec![3, 5, 1]);
    assert_eq!(
        speed[1].fixed,
        vec![(
            "vehicle.contact".to_string(),
            SweepValue::Text("unilateral".into())
        )]
    );
    let contact = results.lines(1);
    assert_eq!(contact.len(), 3);
    assert_eq!(contact[2].cases, vec![4, 5]);
}

fn summary(ppv_z: &[f64]) -> CaseSummary {
    CaseSummary {
        receivers: ppv_z
            .iter()
            .enumerate()
            .map(|(r, z)| ReceiverSummary {
                x_m: 8.0 * (r + 1) as f64,
                y_m: 0.0,
                depth_m: 0.0,
                ppv_m_s: Xyz {
                    x: 0.0,
                    y: 0.0,
                    z: *z,
                },
                ppv_vector_m_s: 2.0 * z,
                trrl_ppv_z_m_s: None,
                v_eff_max_m_s: Xyz {
                    x: 0.0,
                    y: 0.0,
                    z: 0.0,
                },
                v_eff_max_time_s: Xyz {
                    x: 0.0,
                    y: 0.0,
                    z: 0.0,
                },
                kb_f_max_m_s: Xyz {
                    x: 0.0,
                    y: 0.0,
                    z: 0.0,
                },
                energy_m2_s: Xyz {
                    x: 0.0,
                    y: 0.0,
                    z: 0.0,
                },
            })
            .collect(),
        axles: vec![],
        contact: ContactModel::Linear,
        warnings: vec![],
    }
}

/// The limit analysis of a sweep: per line and receiver, the failed case left out and listed,
/// crossings by hand.
#[test]
fn limit_lines_per_receiver_leave_failed_cases_out() {
    let axes = vec![SweepAxis::parse("vehicle.speed_m_s=5,10,15,20").unwrap()];
    // PPV z at two receivers [mm/s]; the 15 m/s case failed.
    let z = [[0.2, 0.1], [0.6, 0.2], [0.0, 0.0], [0.4, 0.7]];
    let cases = (0..4)
        .map(|i| CaseResult {
            index: i,
            values: vec![axes[0].values[i].clone()],
            site: Some(0),
            outcome: if i == 2 {
                Err(CaseError::new(CaseStage::Prediction, "failed"))
            } else {
                Ok(summary(&[z[i][0] * 1e-3, z[i][1] * 1e-3]))
            },
        })
        .collect();
    let results = SweepResults {
        axes,
        image_distance_m: None,
        cases,
        sites: vec![],
        timings: SweepTimings::default(),
    };
    let limit = PpvLimit {
        limit_m_s: 0.5e-3,
        component: LimitComponent::Z,
    };
    let lines = results.limit_lines(limit).unwrap();
    assert_eq!(lines.len(), 2);
    assert_eq!(lines[0].values, vec![5.0, 10.0, 20.0]);
    assert_eq!(lines[0].failed_values, vec![15.0]);
    // Receiver 0: 0.2 → 0.6 over 5..10 crosses at 8.75; 0.6 → 0.4 over 10..20 at 15.
    assert!(
        matches!(lines[0].crossings.first, FirstExceedance::Between { value, .. } if (value - 8.75).abs() < 1e-12)
    );
    assert!((lines[0].crossings.crossings[1].value - 15.0).abs() < 1e-12);
    // Receiver 1: 0.2 → 0.7 over 10..20: 0.3/0.5 → 16.
    assert!(
        matches!(lines[1].crossings.first, FirstExceedance::Between { value, .. } if (value - 16.0).abs() < 1e-12)
    );
    assert_eq!(lines[1].x_m, 16.0);
    let text = lines[0].to_string();
    assert!(
        text.starts_with("first exceeded at vehicle.speed_m_s = 8.7500 (between 5 and 10)"),
        "{text}"
    );
    assert!(
        text.contains("back within at 15.0000") && text.contains("failed cases left out: 15"),
        "{text}"
    );
    // On the vector sum (twice z here), receiver 1 runs 0.2, 0.4, 1.4 mm/s at 5, 10, 20 m/s:
    // it crosses at 10 + (0.5 − 0.4)/(1.4 − 0.4) · 10 = 11.
    let vector = results
        .limit_lines(PpvLimit {
            component: LimitComponent::Vector,
            ..limit
        })
        .unwrap();
    assert!(
        matches!(vector[1].crossings.first, FirstExceedance::Between { value, .. } if (value - 11.0).abs() < 1e-12)
    );
    assert!(results
        .limit_lines(PpvLimit {
            limit_m_s: -1.0,
            ..limit
        })
        .is_err());
}

#[test]
fn bad_sweeps_are_errors() {
    let new = |axes: Vec<SweepAxis>| Sweep::new(&short_plateau(), Path::new("."), "p", axes);
    assert!(matches!(new(vec![]), Err(SweepError::NoAxes)));
    let a = SweepAxis::parse("vehicle.speed_m_s=5,6").unwrap();
    assert!(matches!(
        new(vec![a.clone(), a]),
        Err(SweepError::DuplicateKey { .. })
    ));
    assert!(matches!(
        SweepAxis::parse("vehicle.speed_m_s=5,5"),
        Err(SweepError::DuplicateValue { .. })
    ));
    assert!(matches!(
        SweepAxis::parse("vehicle.speed_m_s"),
        Err(SweepError::Spec { .. })
    ));
    assert!(matches!(
        SweepAxis::parse("vehicle..speed=5"),
        Err(SweepError::Edit(EditError::BadKey { .. }))
    ));
    let e = SweepAxis::parse("vehicle.speed_m_s=5:x:1").unwrap_err();
    assert!(
        e.to_string().starts_with("vehicle.speed_m_s: `5:x:1`"),
        "{e}"
    );
    let big =
        |key: &str| SweepAxis::new(key, (0..1000).map(SweepValue::Integer).collect()).unwrap();
    assert!(matches!(
        new(vec![big("a.b"), big("a.c")]),
        Err(SweepError::TooManyCases {
            count: 1_000_000,
            ..
        })
    ));
    // An unknown key fails every case with the scenario's suggestion, but is not a sweep error.
    let s = sweep(&["vehicle.sped_m_s=5"]);
    let e = s.cases()[0].scenario.as_ref().unwrap_err();
    assert!(e.message.contains("did you mean"), "{}", e.message);
    assert_eq!(s.image_distance_m(), None);
}

/// A soil ensemble is refused: a sweep predicts one soil per case.
#[test]
fn a_soil_ensemble_is_refused() {
    let text = format!("{}\n[soil.uncertainty]\ncount = 4\n", short_plateau());
    let axes = vec![SweepAxis::parse("vehicle.speed_m_s=8,10").unwrap()];
    let e = Sweep::new(&text, Path::new("."), "p.toml", axes)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("soil.uncertainty") && e.contains("roadvib run"),
        "{e}"
    );
}
