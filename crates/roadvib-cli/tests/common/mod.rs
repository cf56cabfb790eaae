//! What the command's integration tests share: running the binary, a scratch folder, reading
//! its outputs. Each test binary uses a part of it.
#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// Runs `roadvib args` to completion.
pub fn roadvib(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_roadvib"))
        .args(args)
        .output()
        .expect("the roadvib binary runs")
}

/// An empty folder of this process named `name` under the system's temporary folder.
pub fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("roadvib-cli-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// The process's standard error as text.
pub fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// A JSON output file, parsed.
pub fn json(path: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

/// Writes `records` (one per channel, equal lengths) as a CSV file `t_s,<names>…` sampled
/// at `rate_hz`, the format `roadvib measure` and the site-test commands read.
pub fn write_channels_csv(path: &Path, rate_hz: f64, names: &[String], records: &[Vec<f64>]) {
    use std::fmt::Write as _;
    let mut text = format!("t_s,{}\n", names.join(","));
    for j in 0..records.first().map_or(0, Vec::len) {
        write!(text, "{:.6}", j as f64 / rate_hz).unwrap();
        for r in records {
            write!(text, ",{:.12e}", r[j]).unwrap();
        }
        text.push('\n');
    }
    std::fs::write(path, text).unwrap();
}
