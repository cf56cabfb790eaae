//! `roadvib soil invert` (the soil-identification contract): a disba curve of a known profile
//! back to that profile, the outputs of the contract, the best model read by another command,
//! and bad inputs.

mod common;

use common::{json, roadvib, scratch, stderr};
use std::path::{Path, PathBuf};

/// `profile,frequency_hz,c_phase_m_s` of the disba fundamental-mode curves
/// (`crates/roadvib/tests/data/gen/disba_inversion_targets.py`).
fn disba_targets() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../roadvib/tests/data/inversion_targets.csv")
}

/// The disba curve of `profile` as an inversion input, `f_hz,c_phase_m_s`.
fn curve_csv(dir: &Path, profile: &str) -> PathBuf {
    let text = std::fs::read_to_string(disba_targets()).unwrap();
    let mut out = String::from("# disba fundamental mode\nf_hz,c_phase_m_s\n");
    for line in text
        .lines()
        .filter(|l| l.starts_with(&format!("{profile},")))
    {
        let v: Vec<&str> = line.split(',').collect();
        out += &format!("{},{}\n", v[1], v[2]);
    }
    let path = dir.join(format!("{profile}.csv"));
    std::fs::write(&path, out).unwrap();
    path
}

/// Data rows of a CSV output, parsed, and its header.
fn table(path: &Path) -> (String, Vec<Vec<f64>>) {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines().filter(|l| !l.starts_with('#'));
    let header = lines.next().unwrap().to_string();
    let rows = lines
        .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
        .collect();
    (header, rows)
}

/// disba's curve of 5 m at C_s = 150 m/s over 300 m/s (C_p = 2 C_s, 1900 kg/m³: the default
/// ν = 1/3 and density) comes back to 0.5 %: the curve is exact to disba's 1e-4 km/s root
/// tolerance, so the fit is as well. V_s30 = 30 / (5/150 + 25/300) = 257.14 m/s. The best
/// model, read by `soil dispersion`, gives the observed curve back.
#[test]
fn a_disba_curve_gives_its_profile_back_with_every_output() {
    let dir = scratch("invert");
    let curve = curve_csv(&dir, "one_layer");
    let out = dir.join("out");
    let o = roadvib(&[
        "soil",
        "invert",
        "--dispersion",
        curve.to_str().unwrap(),
        "--layers",
        "1",
        "--seed",
        "3",
        "--plot",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    for png in ["fit.png", "vs_profile.png"] {
        let bytes = std::fs::read(out.join(png)).unwrap();
        assert!(
            bytes.starts_with(b"\x89PNG") && bytes.len() > 10_000,
            "{png}"
        );
    }
    let summary = json(&out.join("summary.json"));
    assert_eq!(summary["kind"], "roadvib-soil-inversion-summary");
    let vs30 = summary["vs30_m_s"].as_f64().unwrap();
    assert!((vs30 / 257.142_857 - 1.0).abs() < 5e-3, "{vs30}");
    assert!(summary["misfit_rms_relative"].as_f64().unwrap() < 1e-3);
    let accepted = summary["models_accepted"].as_u64().unwrap() as usize;
    let (header, fit) = table(&out.join("fit.csv"));
    assert_eq!(header, "f_hz,c_observed_m_s,c_fit_m_s");
    assert_eq!(fit.len(), 25);
    let (header, ensemble) = table(&out.join("ensemble.csv"));
    assert_eq!(header, "misfit,thickness1_m,cs1_m_s,cs_halfspace_m_s");
    assert_eq!(ensemble.len(), accepted);
    let best = &ensemble[0];
    assert!((best[1] / 5.0 - 1.0).abs() < 5e-3, "{best:?}");
    assert!((best[2] / 150.0 - 1.0).abs() < 5e-3, "{best:?}");
    assert!((best[3] / 300.0 - 1.0).abs() < 5e-3, "{best:?}");
    assert!(
        ensemble.windows(2).all(|w| w[0][0] <= w[1][0]),
        "best first"
    );
    let (_, envelope) = table(&out.join("vs_envelope.csv"));
    let at_2m = envelope.iter().find(|r| r[0] == 2.0).unwrap();
    assert!(
        at_2m[1] <= 150.0 * 1.005 && at_2m[5] >= 150.0 * 0.995,
        "{at_2m:?}"
    );
    assert!(out.join("models/model_01.toml").exists());
    // The best model is a [soil] file: its dispersion at the data's frequencies is the data.
    let disp = dir.join("check.csv");
    let f_list: Vec<String> = fit.iter().map(|r| format!("{}", r[0])).collect();
    let o = roadvib(&[
        "soil",
        "dispersion",
        "--soil",
        out.join("best_soil.toml").to_str().unwrap(),
        "--f-hz",
        &f_list.join(","),
        "--out",
        disp.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let (_, check) = table(&disp);
    for (c, f) in check.iter().zip(&fit) {
        assert!((c[1] / f[1] - 1.0).abs() < 1e-3, "{c:?} vs {f:?}");
        assert!(
            (c[1] - f[2]).abs() < 1e-6 * f[2],
            "the fit column is the model's curve"
        );
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A missing curve, a malformed one and an impossible layer count name what is wrong.
#[test]
fn bad_inversion_inputs_are_named() {
    let dir = scratch("invert-bad");
    let out = dir.join("out");
    let missing = dir.join("missing.csv");
    let run = |curve: &Path, layers: &str| {
        roadvib(&[
            "soil",
            "invert",
            "--dispersion",
            curve.to_str().unwrap(),
            "--layers",
            layers,
            "--out",
            out.to_str().unwrap(),
        ])
    };
    let o = run(&missing, "1");
    assert!(!o.status.success());
    assert!(stderr(&o).contains("missing.csv"), "{}", stderr(&o));
    let bad = dir.join("bad.csv");
    std::fs::write(&bad, "f_hz,c_phase_m_s\n5,abc\n").unwrap();
    let o = run(&bad, "1");
    assert!(!o.status.success());
    assert!(
        stderr(&o).contains("bad.csv") && stderr(&o).contains("abc"),
        "{}",
        stderr(&o)
    );
    let curve = curve_csv(&dir, "one_layer");
    let o = run(&curve, "21");
    assert!(!o.status.success());
    assert!(
        stderr(&o).contains("layers") && stderr(&o).contains("21"),
        "{}",
        stderr(&o)
    );
    // The effective curve needs its set-ups, and they must be near:far with near < far.
    let with = |extra: &[&str]| {
        let mut args = vec![
            "soil",
            "invert",
            "--dispersion",
            curve.to_str().unwrap(),
            "--layers",
            "1",
            "--out",
            out.to_str().unwrap(),
        ];
        args.extend_from_slice(extra);
        roadvib(&args)
    };
    for (extra, message) in [
        (
            &["--forward", "effective"][..],
            "--forward effective needs --setups",
        ),
        (
            &["--setups", "1:2"][..],
            "--setups is for --forward effective only",
        ),
        (
            &["--forward", "effective", "--setups", "2:1"][..],
            "r2_m = 1: must be finite and > r1_m",
        ),
        (
            &["--forward", "effective", "--setups", "2-4"][..],
            "\"2-4\" is not near:far",
        ),
    ] {
        let o = with(extra);
        assert!(
            !o.status.success() && stderr(&o).contains(message),
            "{extra:?}: {}",
            stderr(&o)
        );
    }
    assert!(!out.exists(), "nothing written");
    std::fs::remove_dir_all(&dir).unwrap();
}
