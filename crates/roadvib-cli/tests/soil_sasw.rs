//! `roadvib soil sasw`: records made with disba's curve of a known profile give that curve,
//! which `soil invert` turns back into the profile; bad configurations are named.

mod common;

use common::{json, roadvib, scratch, stderr, write_channels_csv};
use num_complex::Complex64;
use rustfft::FftPlanner;
use std::f64::consts::PI;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

const RATE_HZ: f64 = 1000.0;
const N: usize = 4096;

/// disba's fundamental mode of 1.5 m at 120 m/s and 3 m at 200 m/s over 350 m/s.
fn disba_two_layers() -> Vec<(f64, f64)> {
    let path =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../roadvib/tests/data/inversion_targets.csv");
    std::fs::read_to_string(path)
        .unwrap()
        .lines()
        .filter(|l| l.starts_with("two_layers,"))
        .map(|l| {
            let v: Vec<f64> = l.split(',').skip(1).map(|x| x.parse().unwrap()).collect();
            (v[0], v[1])
        })
        .collect()
}

fn phase_velocity(table: &[(f64, f64)], f: f64) -> f64 {
    if f <= table[0].0 {
        return table[0].1;
    }
    for w in table.windows(2) {
        if f <= w[1].0 {
            return w[0].1 + (f - w[0].0) / (w[1].0 - w[0].0) * (w[1].1 - w[0].1);
        }
    }
    table[table.len() - 1].1
}

/// The record at `x` of a field travelling at `c(f)`, flat spectrum to 100 Hz, amplitude
/// `gain` (an impact's strength).
fn record(table: &[(f64, f64)], x: f64, gain: f64) -> Vec<f64> {
    let mut s = vec![Complex64::new(0.0, 0.0); N];
    for m in 1..N / 2 {
        let f = m as f64 * RATE_HZ / N as f64;
        if f > 100.0 {
            break;
        }
        s[m] = Complex64::from_polar(gain, -2.0 * PI * f * x / phase_velocity(table, f));
        s[N - m] = s[m].conj();
    }
    FftPlanner::new().plan_fft_inverse(N).process(&mut s);
    s.iter().map(|c| c.re / N as f64).collect()
}

/// Set-ups d = 1, 2, 4, 8 m (near receiver at d), two impacts each, as CSV files and a
/// configuration with the filters' defaults but f_max_hz = 80 (disba's table ends there).
fn sasw_test(dir: &Path) -> PathBuf {
    let table = disba_two_layers();
    let mut config = String::from("f_max_hz = 80.0\n");
    for d in [1.0, 2.0, 4.0, 8.0] {
        let mut files = Vec::new();
        for (hit, gain) in [(1, 1.0), (2, 0.7)] {
            let (near, far) = (record(&table, d, gain), record(&table, 2.0 * d, gain));
            let mut text = String::from("t_s,near,far\n");
            for i in 0..N {
                writeln!(
                    text,
                    "{:.6},{:.12e},{:.12e}",
                    i as f64 / RATE_HZ,
                    near[i],
                    far[i]
                )
                .unwrap();
            }
            let name = format!("d{d}_hit{hit}.csv");
            std::fs::write(dir.join(&name), text).unwrap();
            files.push(format!("\"{name}\""));
        }
        writeln!(
            config,
            "[[setups]]\nspacing_m = {d}\nfiles = [{}]",
            files.join(", ")
        )
        .unwrap();
    }
    let path = dir.join("sasw.toml");
    std::fs::write(&path, config).unwrap();
    path
}

fn rows(path: &Path) -> Vec<Vec<f64>> {
    let text = std::fs::read_to_string(path).unwrap();
    text.lines()
        .filter(|l| !l.starts_with('#'))
        .skip(1)
        .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
        .collect()
}

/// The curve is disba's to 1 % per bin (the curve's own variation within a 1/12 octave);
/// inverted for two layers it gives back 1.5 m at 120 m/s and 3 m at 200 m/s over 350 m/s
/// (measured with seed 1: 1.493 m, 120.0, 2.993 m, 199.9 and 349.2 m/s): to 2 % in thickness
/// and 1 % in velocity, the binning's bias being the only error of a noise-free curve.
#[test]
fn disba_records_give_the_curve_and_the_profile_back() {
    let dir = scratch("sasw");
    let config = sasw_test(&dir);
    let out = dir.join("out");
    let o = roadvib(&[
        "soil",
        "sasw",
        config.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let table = disba_two_layers();
    let curve = rows(&out.join("dispersion.csv"));
    assert!(curve.len() > 20, "{} points", curve.len());
    for p in &curve {
        let want = phase_velocity(&table, p[0]);
        assert!((p[1] / want - 1.0).abs() < 0.01, "{p:?} vs {want}");
    }
    let summary = json(&out.join("summary.json"));
    assert_eq!(summary["setups"], 4);
    let inverted = dir.join("inverted");
    let o = roadvib(&[
        "soil",
        "invert",
        "--dispersion",
        out.join("dispersion.csv").to_str().unwrap(),
        "--layers",
        "2",
        "--out",
        inverted.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let best = &rows(&inverted.join("ensemble.csv"))[0];
    for (value, truth, tolerance) in [
        (best[1], 1.5, 0.02),
        (best[2], 120.0, 0.01),
        (best[3], 3.0, 0.02),
        (best[4], 200.0, 0.01),
        (best[5], 350.0, 0.01),
    ] {
        assert!((value / truth - 1.0).abs() < tolerance, "{best:?}");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A missing channel, a filter out of range and no set-up are named with the file.
#[test]
fn bad_sasw_configurations_are_named() {
    let dir = scratch("sasw-bad");
    sasw_test(&dir);
    let out = dir.join("out");
    let run = |config: &str| {
        let path = dir.join("bad.toml");
        std::fs::write(&path, config).unwrap();
        roadvib(&[
            "soil",
            "sasw",
            path.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ])
    };
    let setup = "[[setups]]\nspacing_m = 1\nfiles = [\"d1_hit1.csv\"]\n";
    let o = run(&format!("far_channel = \"r2\"\n{setup}"));
    let e = stderr(&o);
    assert!(
        !o.status.success() && e.contains("\"r2\"") && e.contains("d1_hit1.csv"),
        "{e}"
    );
    let o = run(&format!("min_coherence = 1.5\n{setup}"));
    let e = stderr(&o);
    assert!(
        !o.status.success() && e.contains("min_coherence") && e.contains("bad.toml"),
        "{e}"
    );
    let o = run("setups = []\n");
    let e = stderr(&o);
    assert!(!o.status.success() && e.contains("[[setups]]"), "{e}");
    assert!(!out.exists(), "nothing written");
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A line of ten receivers (§4.4.3: 2 … 48 m) in one file per impact: its 45 pairs give
/// disba's curve to 1 % per bin, and `polynomial_degree = 5` adds the smoothed curve (RMS
/// within 3 % and every point within 5 % of disba's; measured 2.2 % and 4.3 %: a fifth-order
/// polynomial in ln f does not follow this curve's knee and low-frequency plateau — on
/// disba's own 25 points it leaves 1.4 % RMS, 3.0 % worst, as NumPy's polyfit does too).
#[test]
fn a_line_of_receivers_and_its_polynomial_curve() {
    let dir = scratch("sasw-line");
    let table = disba_two_layers();
    let x = [2.0, 4.0, 6.0, 8.0, 12.0, 16.0, 24.0, 32.0, 40.0, 48.0];
    let records: Vec<Vec<f64>> = x.iter().map(|&xi| record(&table, xi, 1.0)).collect();
    let names: Vec<String> = x.iter().map(|xi| format!("r{xi}")).collect();
    write_channels_csv(&dir.join("line.csv"), RATE_HZ, &names, &records);
    let channels: Vec<String> = x.iter().map(|xi| format!("\"r{xi}\"")).collect();
    let distances: Vec<String> = x.iter().map(|xi| format!("{xi:.1}")).collect();
    let config = format!(
        "f_max_hz = 80.0\npolynomial_degree = 5\n[[lines]]\nchannels = [{}]\ndistances_m = [{}]\nfiles = [\"line.csv\"]\n",
        channels.join(", "),
        distances.join(", ")
    );
    let path = dir.join("line.toml");
    std::fs::write(&path, config).unwrap();
    let out = dir.join("out");
    let o = roadvib(&[
        "soil",
        "sasw",
        path.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(json(&out.join("summary.json"))["setups"], 45);
    for (file, max, rms) in [
        ("dispersion.csv", 0.01, 0.01),
        ("dispersion_polynomial.csv", 0.05, 0.03),
    ] {
        let curve = rows(&out.join(file));
        assert!(curve.len() > 20, "{file}: {} points", curve.len());
        let errors: Vec<f64> = curve
            .iter()
            .map(|p| p[1] / phase_velocity(&table, p[0]) - 1.0)
            .collect();
        let worst = errors.iter().fold(0.0_f64, |a, e| a.max(e.abs()));
        let root_mean_square =
            (errors.iter().map(|e| e * e).sum::<f64>() / errors.len() as f64).sqrt();
        assert!(
            worst < max && root_mean_square < rms,
            "{file}: worst {worst}, RMS {root_mean_square}"
        );
    }
    let bad = dir.join("bad.toml");
    std::fs::write(
        &bad,
        "[[lines]]\nchannels = [\"r2\", \"r4\"]\ndistances_m = [2.0]\nfiles = [\"line.csv\"]\n",
    )
    .unwrap();
    let o = roadvib(&[
        "soil",
        "sasw",
        bad.to_str().unwrap(),
        "--out",
        dir.join("o2").to_str().unwrap(),
    ]);
    assert!(
        !o.status.success() && stderr(&o).contains("2 channels but 1 distances_m"),
        "{}",
        stderr(&o)
    );
    std::fs::remove_dir_all(&dir).unwrap();
}
