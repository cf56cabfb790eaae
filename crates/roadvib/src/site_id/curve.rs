//! Experimental dispersion curves: points `(f, c)` with their uncertainty and mode, read from
//! roadvib's CSV or from the text output of geopsy's `gpdc`.
//!
//! # CSV (roadvib)
//!
//! ```text
//! # any number of comment lines
//! f_hz,c_phase_m_s,sigma_m_s,mode
//! 5.0,231.4,6.2,0
//! 6.0,218.9,5.1,0
//! ```
//!
//! `f_hz` and `c_phase_m_s` are required; `sigma_m_s` (one standard deviation of `c`, > 0) and
//! `mode` (0 = fundamental) are optional columns, in any order after a header that names
//! them. A missing or empty `sigma_m_s` means "not known": [`DispersionCurve::sigma_m_s`]
//! then takes [`DEFAULT_RELATIVE_SIGMA`] of `c`.
//!
//! # gpdc text (geopsy)
//!
//! The output of `gpdc` as documented by geopsy (geopsy.org, "Computing a theoretical
//! dispersion curve"): `#` comment lines, a line `# Mode n` before each mode's rows, and rows
//! `frequency slowness` (Hz, s/m) separated by spaces or tabs. Phase slowness is assumed
//! (`gpdc -group` writes group slowness, which this reader cannot tell apart).

use super::error::{check, in_file, io, SiteIdError};
use std::path::Path;

/// The standard deviation taken for points without one, as a fraction of their phase
/// velocity: 5 %, a typical scatter of field SASW dispersion points (set
/// [`DispersionPoint::sigma_m_s`] or the CSV column to use the data's own).
pub const DEFAULT_RELATIVE_SIGMA: f64 = 0.05;

/// One point of an experimental dispersion curve.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DispersionPoint {
    /// Frequency \[Hz\].
    pub frequency_hz: f64,
    /// Phase velocity \[m/s\].
    pub c_phase_m_s: f64,
    /// One standard deviation of the phase velocity \[m/s\], if known.
    pub sigma_m_s: Option<f64>,
    /// Mode (0 = fundamental).
    pub mode: usize,
}

impl DispersionPoint {
    /// Wavelength `λ = c / f` \[m\].
    pub fn wavelength_m(&self) -> f64 {
        self.c_phase_m_s / self.frequency_hz
    }
}

/// A validated dispersion curve: points sorted by mode, then frequency.
#[derive(Debug, Clone, PartialEq)]
pub struct DispersionCurve {
    points: Vec<DispersionPoint>,
}

/// The formats [`DispersionCurve::read`] knows.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CurveFormat {
    /// roadvib's CSV (module doc).
    Csv,
    /// geopsy `gpdc` text output (module doc).
    Gpdc,
}

impl DispersionCurve {
    /// A curve of `points` (at least 1): finite frequencies and velocities > 0, σ > 0 where
    /// given, no frequency twice for one mode.
    pub fn new(mut points: Vec<DispersionPoint>) -> Result<Self, SiteIdError> {
        if points.is_empty() {
            return Err(SiteIdError::TooFew {
                what: "dispersion points".into(),
                count: 0,
                min: 1,
            });
        }
        for (i, p) in points.iter().enumerate() {
            check(
                &format!("points[{i}].f_hz"),
                p.frequency_hz,
                p.frequency_hz > 0.0,
                "finite and > 0",
            )?;
            check(
                &format!("points[{i}].c_phase_m_s"),
                p.c_phase_m_s,
                p.c_phase_m_s > 0.0,
                "finite and > 0",
            )?;
            if let Some(s) = p.sigma_m_s {
                check(
                    &format!("points[{i}].sigma_m_s"),
                    s,
                    s > 0.0,
                    "finite and > 0",
                )?;
            }
        }
        points.sort_by(|a, b| {
            (a.mode, a.frequency_hz)
                .partial_cmp(&(b.mode, b.frequency_hz))
                .expect("finite")
        });
        if let Some(w) = points
            .windows(2)
            .find(|w| w[0].mode == w[1].mode && w[0].frequency_hz == w[1].frequency_hz)
        {
            return Err(SiteIdError::OutOfRange {
                key: format!("mode {} f_hz", w[0].mode),
                value: w[0].frequency_hz,
                allowed: "given once per mode".into(),
            });
        }
        Ok(Self { points })
    }

    /// The points, by mode then frequency.
    pub fn points(&self) -> &[DispersionPoint] {
        &self.points
    }

    /// The standard deviation of point `i` \[m/s\]: its own, else [`DEFAULT_RELATIVE_SIGMA`]
    /// of its velocity.
    ///
    /// # Panics
    /// If `i` is not a point of the curve.
    pub fn sigma_m_s(&self, i: usize) -> f64 {
        let p = &self.points[i];
        p.sigma_m_s
            .unwrap_or(DEFAULT_RELATIVE_SIGMA * p.c_phase_m_s)
    }

    /// Whether any point lacks its own σ.
    pub fn has_default_sigmas(&self) -> bool {
        self.points.iter().any(|p| p.sigma_m_s.is_none())
    }

    /// The modes present, in increasing order.
    pub fn modes(&self) -> Vec<usize> {
        let mut modes: Vec<usize> = self.points.iter().map(|p| p.mode).collect();
        modes.dedup();
        modes
    }

    /// Smallest and largest wavelength `c/f` \[m\].
    pub fn wavelength_range_m(&self) -> (f64, f64) {
        min_max(self.points.iter().map(DispersionPoint::wavelength_m))
    }

    /// Smallest and largest phase velocity \[m/s\].
    pub fn velocity_range_m_s(&self) -> (f64, f64) {
        min_max(self.points.iter().map(|p| p.c_phase_m_s))
    }

    /// Reads a curve file, choosing the format by its content: a first data line with
    /// commas is CSV, one with two numbers separated by blanks is gpdc text.
    pub fn read(path: &Path) -> Result<Self, SiteIdError> {
        let text = std::fs::read_to_string(path).map_err(|e| io(path, e))?;
        let file = path.display().to_string();
        match Self::format_of(&text) {
            CurveFormat::Csv => Self::parse_csv(&text, &file),
            CurveFormat::Gpdc => Self::parse_gpdc(&text, &file),
        }
    }

    /// The format of `text` (see [`Self::read`]).
    pub fn format_of(text: &str) -> CurveFormat {
        let first = text
            .lines()
            .map(str::trim)
            .find(|l| !l.is_empty() && !l.starts_with('#'));
        match first {
            Some(line) if !line.contains(',') && line.split_whitespace().count() >= 2 => {
                CurveFormat::Gpdc
            }
            _ => CurveFormat::Csv,
        }
    }

    /// Parses roadvib's CSV (module doc); `file` names it in errors.
    pub fn parse_csv(text: &str, file: &str) -> Result<Self, SiteIdError> {
        let mut lines = text
            .lines()
            .enumerate()
            .filter(|(_, l)| !l.trim().is_empty() && !l.trim_start().starts_with('#'));
        let (header_line, header) = lines.next().ok_or_else(|| SiteIdError::Line {
            file: file.into(),
            line: 1,
            message: "no header: expected f_hz,c_phase_m_s[,sigma_m_s][,mode]".into(),
        })?;
        let names: Vec<&str> = header.split(',').map(str::trim).collect();
        let column = |name: &str| names.iter().position(|n| *n == name);
        let bad_header = |message: String| SiteIdError::Line {
            file: file.into(),
            line: header_line + 1,
            message,
        };
        if let Some(unknown) = names
            .iter()
            .find(|n| !["f_hz", "c_phase_m_s", "sigma_m_s", "mode"].contains(n))
        {
            return Err(bad_header(format!(
                "unknown column \"{unknown}\"; allowed: f_hz, c_phase_m_s, sigma_m_s, mode"
            )));
        }
        let (Some(f_col), Some(c_col)) = (column("f_hz"), column("c_phase_m_s")) else {
            return Err(bad_header(
                "the columns f_hz and c_phase_m_s are required".into(),
            ));
        };
        let (sigma_col, mode_col) = (column("sigma_m_s"), column("mode"));
        let mut points = Vec::new();
        for (index, line) in lines {
            let fields: Vec<&str> = line.split(',').map(str::trim).collect();
            let error = |message: String| SiteIdError::Line {
                file: file.into(),
                line: index + 1,
                message,
            };
            if fields.len() != names.len() {
                return Err(error(format!(
                    "{} fields, the header has {}",
                    fields.len(),
                    names.len()
                )));
            }
            let number = |col: usize| {
                fields[col].parse::<f64>().map_err(|_| {
                    error(format!(
                        "{} = \"{}\" is not a number",
                        names[col], fields[col]
                    ))
                })
            };
            let sigma_m_s = match sigma_col {
                Some(col) if !fields[col].is_empty() => Some(number(col)?),
                _ => None,
            };
            let mode = match mode_col {
                Some(col) => fields[col].parse::<usize>().map_err(|_| {
                    error(format!(
                        "mode = \"{}\" is not a mode number (0, 1, …)",
                        fields[col]
                    ))
                })?,
                None => 0,
            };
            points.push(DispersionPoint {
                frequency_hz: number(f_col)?,
                c_phase_m_s: number(c_col)?,
                sigma_m_s,
                mode,
            });
        }
        Self::new(points).map_err(|e| in_file(file, e))
    }

    /// Parses gpdc text output (module doc); `file` names it in errors.
    pub fn parse_gpdc(text: &str, file: &str) -> Result<Self, SiteIdError> {
        let mut mode = 0;
        let mut points = Vec::new();
        for (index, line) in text.lines().enumerate() {
            let line = line.trim();
            let error = |message: String| SiteIdError::Line {
                file: file.into(),
                line: index + 1,
                message,
            };
            if let Some(comment) = line.strip_prefix('#') {
                let words: Vec<&str> = comment.split_whitespace().collect();
                if let ["Mode", n] = words.as_slice() {
                    mode = n
                        .parse()
                        .map_err(|_| error(format!("\"# Mode {n}\": not a mode number")))?;
                }
                continue;
            }
            if line.is_empty() {
                continue;
            }
            let values: Vec<f64> = line
                .split_whitespace()
                .map(|w| {
                    w.parse::<f64>()
                        .map_err(|_| error(format!("\"{w}\" is not a number")))
                })
                .collect::<Result<_, _>>()?;
            let [frequency_hz, slowness_s_m] = values[..] else {
                return Err(error(format!(
                    "{} values; a gpdc row is \"frequency slowness\"",
                    values.len()
                )));
            };
            if slowness_s_m.is_nan() || slowness_s_m <= 0.0 {
                return Err(error(format!("slowness {slowness_s_m} s/m must be > 0")));
            }
            points.push(DispersionPoint {
                frequency_hz,
                c_phase_m_s: 1.0 / slowness_s_m,
                sigma_m_s: None,
                mode,
            });
        }
        Self::new(points).map_err(|e| in_file(file, e))
    }

    /// The curve as roadvib CSV text (module doc), `comments` first as `#` lines.
    pub fn to_csv(&self, comments: &[String]) -> String {
        let mut out = String::new();
        for c in comments {
            out += &format!("# {c}\n");
        }
        out += "f_hz,c_phase_m_s,sigma_m_s,mode\n";
        for p in &self.points {
            let sigma = p.sigma_m_s.map_or(String::new(), |s| format!("{s}"));
            out += &format!(
                "{},{},{},{}\n",
                p.frequency_hz, p.c_phase_m_s, sigma, p.mode
            );
        }
        out
    }
}

fn min_max(values: impl Iterator<Item = f64>) -> (f64, f64) {
    values.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
        (lo.min(v), hi.max(v))
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn csv_with_comments_optional_columns_and_defaults() {
        let text =
            "# from a test\nf_hz,c_phase_m_s,sigma_m_s,mode\n10,200,4,0\n5,250,,0\n20,300,9,1\n";
        let c = DispersionCurve::parse_csv(text, "c.csv").unwrap();
        let f: Vec<f64> = c.points().iter().map(|p| p.frequency_hz).collect();
        assert_eq!(f, [5.0, 10.0, 20.0]); // sorted by mode, then frequency
        assert_eq!(c.sigma_m_s(0), 0.05 * 250.0);
        assert_eq!(c.sigma_m_s(1), 4.0);
        assert_eq!(c.modes(), [0, 1]);
        assert!(c.has_default_sigmas());
        assert_eq!(c.wavelength_range_m(), (15.0, 50.0));
        let again = DispersionCurve::parse_csv(&c.to_csv(&["x".into()]), "again.csv").unwrap();
        assert_eq!(again, c);
        let minimal = DispersionCurve::parse_csv("c_phase_m_s,f_hz\n200,10\n", "m.csv").unwrap();
        assert_eq!(minimal.points()[0].c_phase_m_s, 200.0);
        assert_eq!(minimal.points()[0].mode, 0);
    }

    #[test]
    fn csv_errors_name_file_line_and_value() {
        let e = |t: &str| {
            DispersionCurve::parse_csv(t, "c.csv")
                .unwrap_err()
                .to_string()
        };
        assert_eq!(
            e("f_hz,c_phase_m_s,speed\n1,2,3\n"),
            "c.csv, line 1: unknown column \"speed\"; allowed: f_hz, c_phase_m_s, sigma_m_s, mode"
        );
        assert_eq!(
            e("f_hz,c_phase_m_s\n1,abc\n"),
            "c.csv, line 2: c_phase_m_s = \"abc\" is not a number"
        );
        assert_eq!(
            e("f_hz,c_phase_m_s\n1\n"),
            "c.csv, line 2: 1 fields, the header has 2"
        );
        assert_eq!(
            e("f_hz,c_phase_m_s\n-1,200\n"),
            "c.csv: points[0].f_hz = -1: must be finite and > 0"
        );
        assert_eq!(
            e("f_hz,c_phase_m_s,sigma_m_s\n1,200,0\n"),
            "c.csv: points[0].sigma_m_s = 0: must be finite and > 0"
        );
        assert!(e("f_hz,c_phase_m_s\n1,200\n1,210\n").contains("given once per mode"));
        assert_eq!(
            e("# only\n"),
            "c.csv, line 1: no header: expected f_hz,c_phase_m_s[,sigma_m_s][,mode]"
        );
    }

    /// The layout of geopsy's documented example output ("Computing a theoretical dispersion
    /// curve": comment lines, `# Mode 0`, then `frequency slowness`).
    #[test]
    fn gpdc_output_reads_as_phase_velocity() {
        let text =
            "# My first model: two layers over a half-space\n# 2 Rayleigh dispersion mode(s)\n\
                    # CPU Time = 1 ms\n# Mode 0\n0.2 0.00107875907546066\n20 0.00526288933387501\n\
                    # Mode 1\n10\t0.0025\n";
        assert_eq!(DispersionCurve::format_of(text), CurveFormat::Gpdc);
        let c = DispersionCurve::parse_gpdc(text, "m.disp").unwrap();
        assert_eq!(c.points().len(), 3);
        assert!((c.points()[0].c_phase_m_s - 1.0 / 0.00107875907546066).abs() < 1e-9);
        assert_eq!((c.points()[2].mode, c.points()[2].c_phase_m_s), (1, 400.0));
        assert_eq!(
            DispersionCurve::parse_gpdc("# Mode 0\n1 2 3\n", "m.disp")
                .unwrap_err()
                .to_string(),
            "m.disp, line 2: 3 values; a gpdc row is \"frequency slowness\""
        );
        assert_eq!(
            DispersionCurve::format_of("# x\nf_hz,c_phase_m_s\n"),
            CurveFormat::Csv
        );
    }
}
