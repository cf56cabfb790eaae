//! `roadvib run` with the soil as an ensemble: a folder of soil files (what `soil invert`
//! writes under `models/`), its outputs against single runs of its members, and the requests
//! it refuses before computing.

mod common;

use common::{json, roadvib, scratch, stderr};
use std::path::Path;

/// The §3.5.2 plateau on a short record (N = 128, dt = 0.05 s) at 8 and 24 m, without its
/// `[soil]` table: each test adds its own.
fn scenario_without_soil() -> String {
    let text = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/plateau_volvo_fe7.toml"),
    )
    .unwrap();
    let start = text.find("[soil.halfspace]").unwrap();
    let end = text.find("[receivers]").unwrap();
    let text = format!("{}{}", &text[..start], &text[end..]);
    text.replace(
        "x_to_m = 40.0, x_step_m = 8.0",
        "x_to_m = 24.0, x_step_m = 16.0",
    )
    .replace("n_samples = 2048", "n_samples = 128")
    .replace("dt_s = 0.01", "dt_s = 0.05")
}

fn halfspace(cs_m_s: f64, beta: f64) -> String {
    format!(
        "[soil.halfspace]\ndensity_kg_m3 = 1800\ncs_m_s = {cs_m_s}\ncp_m_s = {}\nbeta_s = {beta}\nbeta_p = {beta}\n",
        2.0 * cs_m_s
    )
}

/// Three soils in a folder, plus a file that is not TOML (ignored): the run equals, per
/// member, `roadvib run` of that soil alone, the quantiles follow the members' PPV (type 7 on
/// three values: p50 the middle one), and the inputs' digests list the member files.
#[test]
fn a_folder_of_soils_runs_each_member_like_a_single_run() {
    let dir = scratch("soil-ensemble-folder");
    let models = dir.join("models");
    std::fs::create_dir(&models).unwrap();
    let soils = [(130.0, 0.025), (150.0, 0.03), (175.0, 0.02)];
    for (i, (cs, beta)) in soils.iter().enumerate() {
        std::fs::write(
            models.join(format!("model_{:02}.toml", i + 1)),
            halfspace(*cs, *beta),
        )
        .unwrap();
    }
    std::fs::write(models.join("notes.txt"), "not a soil").unwrap();
    let base = scenario_without_soil();
    let ensemble = dir.join("ensemble.toml");
    std::fs::write(
        &ensemble,
        format!("{base}\n[soil]\nensemble = \"models\"\n"),
    )
    .unwrap();
    let out = dir.join("out");
    let o = roadvib(&[
        "run",
        ensemble.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--no-cache",
        "--quiet",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let summary = json(&out.join("soil_ensemble_summary.json"));
    assert_eq!(summary["kind"], "roadvib-soil-ensemble-summary");
    assert_eq!(summary["soil_members"], 3);
    assert!(summary["note"].as_str().unwrap().contains("soil alone"));
    let files = summary["inputs"]["files"].as_array().unwrap();
    let roles: Vec<&str> = files.iter().map(|f| f["role"].as_str().unwrap()).collect();
    assert_eq!(
        roles,
        [
            "scenario",
            "soil.ensemble[0]",
            "soil.ensemble[1]",
            "soil.ensemble[2]"
        ]
    );
    assert!(files[1]["path"]
        .as_str()
        .unwrap()
        .ends_with("model_01.toml"));
    for name in ["ppv_members.csv", "soil_members.csv"] {
        assert!(out.join(name).is_file(), "{name}");
    }
    let mut single_z = Vec::new();
    for (i, (cs, beta)) in soils.iter().enumerate() {
        let one = dir.join(format!("one_{i}.toml"));
        std::fs::write(&one, format!("{base}\n{}", halfspace(*cs, *beta))).unwrap();
        let out_one = dir.join(format!("out_{i}"));
        let o = roadvib(&[
            "run",
            one.to_str().unwrap(),
            "--out",
            out_one.to_str().unwrap(),
            "--no-cache",
            "--quiet",
        ]);
        assert!(o.status.success(), "{}", stderr(&o));
        let s = json(&out_one.join("summary.json"));
        single_z.push(
            s["receivers"]
                .as_array()
                .unwrap()
                .iter()
                .map(|r| r["ppv_m_s"]["z"].as_f64().unwrap())
                .collect::<Vec<f64>>(),
        );
    }
    let members = std::fs::read_to_string(out.join("ppv_members.csv")).unwrap();
    let rows: Vec<Vec<f64>> = members
        .lines()
        .filter(|l| !l.starts_with('#') && !l.starts_with("member"))
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), 3);
    assert!(members.contains("# member 0: model_01.toml"), "{members}");
    for (i, row) in rows.iter().enumerate() {
        // columns: member, weight, then x, y, z, vector per receiver
        for (r, want) in single_z[i].iter().enumerate() {
            let got = row[2 + 4 * r + 2];
            assert!(
                (got - want).abs() <= 1e-9 * want,
                "member {i} receiver {r}: {got} vs {want}"
            );
        }
    }
    for (r, rec) in summary["receivers"].as_array().unwrap().iter().enumerate() {
        let q = &rec["ppv_quantiles_m_s"]["z"];
        let mut v: Vec<f64> = single_z.iter().map(|z| z[r]).collect();
        v.sort_by(f64::total_cmp);
        let p50 = q["p50"].as_f64().unwrap();
        assert!((p50 - v[1]).abs() <= 1e-9 * v[1], "{p50} vs {v:?}");
        // type 7 on three values: p05 = v1 + 0.1 (v2 − v1)
        let p05 = q["p05"].as_f64().unwrap();
        let want = v[0] + 0.1 * (v[1] - v[0]);
        assert!((p05 - want).abs() <= 1e-9 * want, "{p05} vs {want}");
    }
    let summary_run = std::fs::read_to_string(out.join("soil_members.csv")).unwrap();
    assert!(summary_run.contains("halfspace_cs_m_s"));
    let _ = std::fs::remove_dir_all(&dir);
}

/// Refused, with nothing written, naming what to change: `--warnings-as-errors` when a member
/// warns (the FE7's rear axle leaves the plateau's road in every member, with which members
/// in the message), `--report`, a statistical method, both
/// ensemble and distributions, a folder without soil files, a weight of 0, a member file with
/// a bad value.
#[test]
fn soil_ensembles_refuse_what_they_cannot_do() {
    let dir = scratch("soil-ensemble-refusals");
    let base = scenario_without_soil();
    let nominal = halfspace(150.0, 0.025);
    let spread = "[soil.uncertainty]\ncount = 4\n[soil.uncertainty.halfspace]\n\
                  cs_m_s = { distribution = \"lognormal\", cov = 0.1 }\n";
    std::fs::create_dir(dir.join("empty")).unwrap();
    std::fs::write(dir.join("good.toml"), halfspace(140.0, 0.02)).unwrap();
    std::fs::write(dir.join("bad.toml"), halfspace(-5.0, 0.02)).unwrap();
    let cases: [(&str, String, &[&str], &str); 7] = [
        (
            "warnings",
            format!("{base}\n{nominal}{spread}"),
            &["--warnings-as-errors"],
            "--warnings-as-errors: the soil members raised",
        ),
        ("report", format!("{base}\n{nominal}{spread}"), &["--report"], "--report and --ppv-limit-mm-s take one prediction"),
        (
            "method",
            format!("{base}\n{nominal}{spread}").replace("[computation]", "[computation]\nmethod = \"stochastic\""),
            &[],
            "computation.method = \"stochastic\" with a soil ensemble",
        ),
        (
            "both",
            format!("{base}\n[soil]\nensemble = \"empty\"\n{nominal}{spread}"),
            &[],
            "gives both ensemble and [soil.uncertainty]",
        ),
        ("empty", format!("{base}\n[soil]\nensemble = \"empty\"\n"), &[], "holds no *.toml file"),
        (
            "weight",
            format!("{base}\n[soil]\nensemble = [ {{ file = \"good.toml\", weight = 0.0 }}, {{ file = \"good.toml\" }} ]\n"),
            &[],
            "soil.ensemble[0].weight = 0: must be finite and > 0",
        ),
        (
            "member",
            format!("{base}\n[soil]\nensemble = [ {{ file = \"good.toml\" }}, {{ file = \"bad.toml\" }} ]\n"),
            &[],
            "soil.ensemble[1]: ",
        ),
    ];
    for (name, text, extra, message) in cases {
        let file = dir.join(format!("{name}.toml"));
        std::fs::write(&file, text).unwrap();
        let out = dir.join(format!("out_{name}"));
        let mut args = vec![
            "run",
            file.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
            "--no-cache",
        ];
        args.extend_from_slice(extra);
        let o = roadvib(&args);
        let e = stderr(&o);
        assert!(!o.status.success() && e.contains(message), "{name}: {e}");
        assert!(!out.exists(), "{name}: something was written");
        if name == "warnings" {
            assert!(e.contains("(soil members 0, 1, 2, 3: 4 of 4)"), "{e}");
        }
        if name == "member" {
            assert!(e.contains("bad.toml") && e.contains("cs_m_s = -5"), "{e}");
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
}
