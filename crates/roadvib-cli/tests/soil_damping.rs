//! `roadvib soil damping` end to end: records of two impacts at the report's ten receivers
//! (2 … 48 m, §4.4.3), made with the layered soil's Green's functions at β = 0.03 and a
//! Ricker source, through the CSV reader, the spectra and the fit, give β back; bad
//! configurations are named. (The fit itself is checked against an independent route and a
//! closed form in the library's `site_id::damping` tests.)

mod common;

use common::{json, roadvib, scratch, stderr, write_channels_csv};
use num_complex::Complex64;
use roadvib::soil::{axisymmetric_green, LayeredKernel, SoilProfile, WavenumberGridParams};
use rustfft::FftPlanner;
use std::f64::consts::PI;
use std::fmt::Write as _;
use std::path::Path;

const RATE_HZ: f64 = 500.0;
const N: usize = 2048;
const DISTANCES_M: [f64; 10] = [2.0, 4.0, 6.0, 8.0, 12.0, 16.0, 24.0, 32.0, 40.0, 48.0];

fn soil_text(beta: f64) -> String {
    let layer = |h: f64, rho: f64, cs: f64| {
        format!(
            "[[soil.layers]]\nthickness_m = {h}\ndensity_kg_m3 = {rho}\ncs_m_s = {cs}\ncp_m_s = {}\nbeta_s = {beta}\nbeta_p = {beta}\n",
            2.0 * cs
        )
    };
    format!(
        "{}{}[soil.halfspace]\ndensity_kg_m3 = 2000\ncs_m_s = 350\ncp_m_s = 700\nbeta_s = {beta}\nbeta_p = {beta}\n",
        layer(2.0, 1800.0, 140.0),
        layer(4.0, 1900.0, 220.0)
    )
}

/// Velocity records `v_i(t)` of an impact of strength `gain` (Ricker pulse, 25 Hz) at the
/// receivers, from the soil's Green's functions at every bin to 60 Hz.
fn records(soil: &SoilProfile, gain: f64) -> Vec<Vec<f64>> {
    let df = RATE_HZ / N as f64;
    let m_max = (60.0 / df) as usize;
    let freqs: Vec<f64> = (1..=m_max).map(|m| m as f64 * df).collect();
    let kernel = LayeredKernel::new(soil, 0.0, 0.0).unwrap();
    let g = axisymmetric_green(
        &kernel,
        &DISTANCES_M,
        &freqs,
        &WavenumberGridParams::default(),
    )
    .unwrap();
    (0..DISTANCES_M.len())
        .map(|i| {
            let mut s = vec![Complex64::new(0.0, 0.0); N];
            for (m, f) in freqs.iter().enumerate() {
                let x = (f / 25.0).powi(2);
                let source = gain * x * (-x).exp();
                // velocity = iω u, and a delay of 0.5 s keeps the pulse inside the record
                let w = 2.0 * PI * f;
                s[m + 1] = Complex64::new(0.0, w)
                    * g.uz[m][i]
                    * source
                    * Complex64::from_polar(1.0, -w * 0.5);
                s[N - m - 1] = s[m + 1].conj();
            }
            FftPlanner::new().plan_fft_inverse(N).process(&mut s);
            s.iter().map(|c| c.re).collect()
        })
        .collect()
}

fn write_test(dir: &Path) {
    let truth = roadvib::scenario::load_soil_file(&{
        let p = dir.join("truth.toml");
        std::fs::write(&p, soil_text(0.03)).unwrap();
        p
    })
    .unwrap();
    std::fs::write(dir.join("elastic.toml"), soil_text(0.01)).unwrap();
    let mut config = String::from("soil = \"elastic.toml\"\nfiles = [\"hit1.csv\", \"hit2.csv\"]\nf_min_hz = 8.0\nf_max_hz = 50.0\nmax_frequencies = 8\n");
    for r in DISTANCES_M {
        writeln!(
            config,
            "[[receivers]]\nchannel = \"r{r}\"\ndistance_m = {r}"
        )
        .unwrap();
    }
    std::fs::write(dir.join("damping.toml"), config).unwrap();
    for (hit, gain) in [(1, 1.0), (2, 0.6)] {
        let names: Vec<String> = DISTANCES_M.iter().map(|r| format!("r{r}")).collect();
        write_channels_csv(
            &dir.join(format!("hit{hit}.csv")),
            RATE_HZ,
            &names,
            &records(&truth, gain),
        );
    }
}

#[test]
fn records_of_a_damped_layered_soil_give_its_damping_back() {
    let dir = scratch("soil-damping");
    write_test(&dir);
    let out = dir.join("out");
    let o = roadvib(&[
        "soil",
        "damping",
        dir.join("damping.toml").to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let s = json(&out.join("summary.json"));
    assert_eq!(s["kind"], "roadvib-soil-damping-summary");
    let beta = s["beta"].as_f64().unwrap();
    assert!((beta / 0.03 - 1.0).abs() < 0.01, "{beta}");
    assert_eq!(s["receivers"], 10);
    assert_eq!(s["impacts"], 2);
    let soil = roadvib::scenario::load_soil_file(&out.join("damped_soil.toml")).unwrap();
    assert!((soil.layers()[0].beta_s - beta).abs() < 1e-6);
    assert_eq!(soil.layers()[1].cs_m_s, 220.0);
    let table = std::fs::read_to_string(out.join("damping.csv")).unwrap();
    assert!(table.contains("f_hz,beta,misfit,at_bound"));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn bad_configurations_are_named() {
    let dir = scratch("soil-damping-bad");
    write_test(&dir);
    let config = std::fs::read_to_string(dir.join("damping.toml")).unwrap();
    let cases = [
        (
            "channel",
            config.replace("channel = \"r48\"", "channel = \"r49\""),
            "no channel \"r49\"",
        ),
        (
            "soil",
            config.replace("elastic.toml", "missing.toml"),
            "soil = \"missing.toml\"",
        ),
        (
            "beta",
            format!("beta_max = 0.7\n{config}"),
            "beta_max = 0.7: must be > beta_min and < 0.5",
        ),
        (
            "few",
            config
                .split("[[receivers]]")
                .take(3)
                .collect::<Vec<_>>()
                .join("[[receivers]]"),
            "[[receivers]]: 2 given, at least 3",
        ),
    ];
    for (name, text, message) in cases {
        let path = dir.join(format!("{name}.toml"));
        std::fs::write(&path, text).unwrap();
        let out = dir.join(format!("out_{name}"));
        let o = roadvib(&[
            "soil",
            "damping",
            path.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ]);
        let e = stderr(&o);
        assert!(!o.status.success() && e.contains(message), "{name}: {e}");
        assert!(!out.exists());
    }
    let _ = std::fs::remove_dir_all(&dir);
}
