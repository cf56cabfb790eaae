//! `roadvib soil scpt`: records of a homogeneous soil with closed-form arrival times back to
//! its velocities, the model read by another command, and bad configurations.

mod common;

use common::{json, roadvib, scratch, stderr};
use roadvib::fourier::pulses::ricker;
use std::fmt::Write as _;
use std::path::Path;

const RATE_HZ: f64 = 10_000.0;

/// A CSV record file `t_s,upper,lower` (velocities) of 100 Hz Ricker pulses arriving at
/// `t1` and `t2` (0.2 s, 10 kHz).
fn shot_csv(path: &Path, t1: f64, t2: f64) {
    let ricker = |t: f64, t0: f64| ricker(t, t0, 100.0, 1.0);
    let mut text = String::from("t_s,upper,lower\n");
    for i in 0..2000 {
        let t = i as f64 / RATE_HZ;
        writeln!(
            text,
            "{t:.6},{:.9e},{:.9e}",
            ricker(t, t1),
            0.8 * ricker(t, t2)
        )
        .unwrap();
    }
    std::fs::write(path, text).unwrap();
}

/// Shots at 1–4 m in a homogeneous soil (v_s = 180 m/s, v_p = 360 m/s), source 1.2 m off
/// the axis, geophones 1 m apart; the configuration at `dir/scpt.toml`.
fn homogeneous_test(dir: &Path) -> std::path::PathBuf {
    let mut config = String::from("source_offset_m = 1.2\n");
    for depth in 1..=4 {
        for (wave, v) in [("s", 180.0), ("p", 360.0)] {
            let z = depth as f64;
            let (r1, r2) = ((z * z + 1.44_f64).sqrt(), ((z + 1.0).powi(2) + 1.44).sqrt());
            let name = format!("{wave}_{depth}m.csv");
            shot_csv(&dir.join(&name), 0.02 + r1 / v, 0.02 + r2 / v);
            write!(
                config,
                "[[shots]]\ndepth_m = {z}\nwave = \"{wave}\"\nfile = \"{name}\"\n"
            )
            .unwrap();
        }
    }
    let path = dir.join("scpt.toml");
    std::fs::write(&path, config).unwrap();
    path
}

fn rows(path: &Path) -> (String, Vec<Vec<f64>>) {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines().filter(|l| !l.starts_with('#'));
    let header = lines.next().unwrap().to_string();
    (
        header,
        lines
            .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
            .collect(),
    )
}

/// Every interval gives 180 and 360 m/s to 1e-4 (straight rays are exact in a homogeneous
/// soil), ν = 1/3 from v_p/v_s = 2; the model, read by `soil dispersion`, has the Rayleigh
/// velocity of its half-space: C_R/C_s = 0.932526 for ν = 1/3 (the root of the Rayleigh
/// cubic ξ³ − 8ξ² + 20ξ − 12 = 0, ξ = (C_R/C_s)²).
#[test]
fn homogeneous_records_give_their_velocities_and_a_model() {
    let dir = scratch("scpt");
    let config = homogeneous_test(&dir);
    let out = dir.join("out");
    let o = roadvib(&[
        "soil",
        "scpt",
        config.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let (header, intervals) = rows(&out.join("intervals.csv"));
    assert_eq!(
        header,
        "depth_top_m,depth_bottom_m,vs_m_s,vp_m_s,poisson_ratio,delay_s_s,delay_p_s,correlation_s,correlation_p"
    );
    assert_eq!(intervals.len(), 4);
    for (i, r) in intervals.iter().enumerate() {
        assert_eq!(r[0], (i + 1) as f64);
        assert!((r[2] / 180.0 - 1.0).abs() < 1e-4, "{r:?}");
        assert!((r[3] / 360.0 - 1.0).abs() < 1e-4, "{r:?}");
        assert!((r[4] - 1.0 / 3.0).abs() < 1e-4, "{r:?}");
        assert!(r[7] > 0.999 && r[8] > 0.999, "{r:?}");
    }
    let summary = json(&out.join("summary.json"));
    assert_eq!(summary["kind"], "roadvib-soil-scpt-summary");
    assert_eq!(summary["intervals"], 4);
    let disp = dir.join("d.csv");
    let o = roadvib(&[
        "soil",
        "dispersion",
        "--soil",
        out.join("scpt_soil.toml").to_str().unwrap(),
        "--f-hz",
        "20,40",
        "--out",
        disp.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let (_, d) = rows(&disp);
    for r in &d {
        assert!((r[1] / (0.932526 * 180.0) - 1.0).abs() < 2e-4, "{r:?}");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

/// With the surface waves' model (here the §3.5.1 half-space, 150 m/s): the comparison per
/// depth over the cone's range (0 … 5 m, the deepest interval's bottom) and the combined
/// model, SCPT's 180 m/s above 5 m and the SASW model below.
#[test]
fn scpt_and_sasw_models_are_compared_and_combined() {
    let dir = scratch("scpt-sasw");
    let config = homogeneous_test(&dir);
    let sasw = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../examples/soil_homogeneous.toml");
    let out = dir.join("out");
    let o = roadvib(&[
        "soil",
        "scpt",
        config.to_str().unwrap(),
        "--sasw-soil",
        sasw.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let (header, table) = rows(&out.join("scpt_vs_sasw.csv"));
    assert_eq!(header, "depth_m,vs_scpt_m_s,vs_sasw_m_s");
    assert_eq!(table.len(), 50);
    for r in &table {
        assert!((r[1] / 180.0 - 1.0).abs() < 1e-4 && r[2] == 150.0, "{r:?}");
    }
    let summary = json(&out.join("summary.json"));
    let difference = summary["vs_difference_rms_relative"].as_f64().unwrap();
    assert!(
        (difference - (1.0 - 150.0 / 180.0)).abs() < 1e-4,
        "{difference}"
    );
    let combined = roadvib::scenario::load_soil_file(&out.join("combined_soil.toml")).unwrap();
    let vs = |z: f64| roadvib::site_id::profile::vs_at_depth_m_s(&combined, z).unwrap();
    assert!((vs(4.9) / 180.0 - 1.0).abs() < 1e-4);
    assert_eq!(vs(5.0), 150.0);
    assert_eq!(vs(40.0), 150.0);
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A channel that is not in the file, an unknown wave and a missing record file are named.
#[test]
fn bad_scpt_configurations_are_named() {
    let dir = scratch("scpt-bad");
    homogeneous_test(&dir);
    let out = dir.join("out");
    let run = |config: &str| {
        let path = dir.join("bad.toml");
        std::fs::write(&path, config).unwrap();
        roadvib(&[
            "soil",
            "scpt",
            path.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ])
    };
    let shot = "[[shots]]\ndepth_m = 1\nwave = \"s\"\nfile = \"s_1m.csv\"\n";
    let o = run(&format!(
        "source_offset_m = 1.2\nupper_channel = \"top\"\n{shot}"
    ));
    assert!(!o.status.success());
    let e = stderr(&o);
    assert!(
        e.contains("\"top\"") && e.contains("upper, lower") && e.contains("s_1m.csv"),
        "{e}"
    );
    let o = run(&format!(
        "source_offset_m = 1.2\n{}",
        shot.replace("\"s\"", "\"sh\"")
    ));
    let e = stderr(&o);
    assert!(
        !o.status.success() && e.contains("\"sh\"") && e.contains("bad.toml"),
        "{e}"
    );
    let o = run(&format!(
        "source_offset_m = 1.2\n{}",
        shot.replace("s_1m", "nothere")
    ));
    let e = stderr(&o);
    assert!(!o.status.success() && e.contains("nothere.csv"), "{e}");
    let o = run(shot);
    let e = stderr(&o);
    assert!(!o.status.success() && e.contains("source_offset_m"), "{e}");
    assert!(!out.exists(), "nothing written");
    std::fs::remove_dir_all(&dir).unwrap();
}
