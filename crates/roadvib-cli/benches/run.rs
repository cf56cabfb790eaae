//! The §3.5.2 prediction end to end (FE7 at 14 m/s over the sine-ramp plateau, road of table
//! 3.1, §3.5.1 half-space, 5 receivers, N = 2048, dt = 0.01 s), cold and warm.
//!
//! Run with `cargo bench -p roadvib-cli --bench run`. Each case runs the `roadvib` binary as a
//! user would (`run SCENARIO --out DIR --quiet`, outputs written, no plots) and prints the
//! fastest and the median wall-clock time of `REPEATS` runs:
//!
//! - cold: an empty cache folder, so the site's transfer functions are computed;
//! - warm, same site, another profile: the §3.5.4 plateau (l = 2.4 m) on the cached site;
//! - warm, another speed: 7 m/s, served by the 14 m/s entry (its k_y step divides 7 m/s's);
//! - warm, fixed image distance: `[computation] image_distance_m = 286.72` (the 14 m/s
//!   default), cold once at 14 m/s, then 11 m/s on that entry.
//!
//! The library stages are timed in `summary.json` (`timings_s`); the last lines print them for
//! the warm run.

use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Instant;

const REPEATS: usize = 5;

fn examples() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples")
}

fn run(scenario: &Path, out: &Path, cache: &Path) -> f64 {
    let t = Instant::now();
    let o = Command::new(env!("CARGO_BIN_EXE_roadvib"))
        .args(["run", scenario.to_str().expect("utf-8 path"), "--out"])
        .arg(out)
        .arg("--cache-dir")
        .arg(cache)
        .arg("--quiet")
        .output()
        .expect("roadvib runs");
    let elapsed = t.elapsed().as_secs_f64();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    elapsed
}

fn report(label: &str, mut times: Vec<f64>) {
    times.sort_by(f64::total_cmp);
    println!(
        "{label:<58} best {:>6.3} s, median {:>6.3} s ({} runs)",
        times[0],
        times[times.len() / 2],
        times.len()
    );
}

fn main() {
    let scratch = std::env::temp_dir().join(format!("roadvib-bench-run-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&scratch);
    std::fs::create_dir_all(&scratch).expect("scratch folder");
    let out = scratch.join("out");
    let short = examples().join("plateau_volvo_fe7.toml");
    let long = examples().join("plateau_long_ramps_volvo_fe7.toml");
    let text = std::fs::read_to_string(&short).expect("example");
    let write = |name: &str, text: String| {
        let p = scratch.join(name);
        std::fs::write(&p, text).expect("scenario written");
        p
    };
    let slow = write(
        "v7.toml",
        text.replace("speed_m_s = 14.0", "speed_m_s = 7.0"),
    );
    let fixed = |v: &str| {
        text.replace("speed_m_s = 14.0", &format!("speed_m_s = {v}"))
            .replace("[computation]", "[computation]\nimage_distance_m = 286.72")
    };
    let fixed14 = write("fixed14.toml", fixed("14.0"));
    let fixed11 = write("fixed11.toml", fixed("11.0"));

    let cold: Vec<f64> = (0..REPEATS)
        .map(|i| run(&short, &out, &scratch.join(format!("cold-{i}"))))
        .collect();
    report("cold (empty cache), §3.5.2", cold);

    let cache = scratch.join("cache");
    run(&short, &out, &cache);
    let warm_same: Vec<f64> = (0..REPEATS).map(|_| run(&short, &out, &cache)).collect();
    report("warm, same scenario", warm_same);
    let warm_profile: Vec<f64> = (0..REPEATS).map(|_| run(&long, &out, &cache)).collect();
    report("warm, another profile (§3.5.4, l = 2.4 m)", warm_profile);
    let warm_speed: Vec<f64> = (0..REPEATS).map(|_| run(&slow, &out, &cache)).collect();
    report(
        "warm, another speed (7 m/s on the 14 m/s entry)",
        warm_speed,
    );
    run(&fixed14, &out, &cache);
    let warm_fixed: Vec<f64> = (0..REPEATS).map(|_| run(&fixed11, &out, &cache)).collect();
    report(
        "warm, image_distance_m fixed: 11 m/s on the 14 m/s entry",
        warm_fixed,
    );

    let summary = std::fs::read_to_string(out.join("summary.json")).expect("summary");
    let json: serde_json::Value = serde_json::from_str(&summary).expect("json");
    assert_eq!(json["site_from_cache"], true);
    println!("stages of the last warm run [s]: {}", json["timings_s"]);
    let _ = std::fs::remove_dir_all(&scratch);
}
