//! The soil as an estimate with its spread: an ensemble of profiles (the accepted models of a
//! dispersion inversion, [`mod@crate::site_id::invert`]) or distributions of the layers'
//! parameters around a nominal profile, sampled into members. A prediction runs once per
//! member ([`crate::prediction::predict_soil_ensemble`]); the spread of its results is the
//! spread due to the soil alone.
//!
//! ```toml
//! [soil]
//! ensemble = "inversion/models"          # every *.toml in the folder, equal weights; or
//! # ensemble = [ { file = "a.toml", weight = 2.0 }, { file = "b.toml" } ]   # weight default 1
//!
//! [soil.uncertainty]                     # or: distributions around [[soil.layers]]
//! count = 64                             # members (2 … 10 000)
//! seed = 1                               # default 1
//! [[soil.uncertainty.layers]]            # one per [[soil.layers]], in order; a key left out is fixed
//! cs_m_s = { distribution = "lognormal", cov = 0.10 }
//! thickness_m = { distribution = "uniform", min = 0.4, max = 0.6 }
//! beta = { distribution = "lognormal", cov = 0.30 }
//! [soil.uncertainty.halfspace]           # cs_m_s and beta only
//! cs_m_s = { distribution = "lognormal", cov = 0.05 }
//! ```
//!
//! A folder of `soil invert` holds its 20 best accepted models: their spread is that of the
//! best fits, and 20 members give wide intervals for the 5 % and 95 % quantiles
//! ([`crate::prediction::predict_soil_ensemble`]); distributions draw any count.
//!
//! # Distributions
//!
//! - `lognormal`, `cov = V`: the nominal value times `exp(σ z)`, `σ = sqrt(ln(1 + V²))`, `z`
//!   standard normal: median the nominal value, coefficient of variation `V` (the mean is
//!   `sqrt(1 + V²)` times the median). `V = 0` gives the nominal value exactly.
//! - `uniform`, `min`, `max`: uniform on `[min, max]` (absolute values; `min = max` is fixed).
//!
//! Per member, `c_s` and `c_p` of a material are scaled together (the Poisson ratio is held,
//! so `c_p` follows `c_s`), as are `β_s` and `β_p` (`beta` draws `β_s`; their ratio is held).
//! The density is held.
//!
//! # Sampling
//!
//! Member `i` draws from its own ChaCha8 stream (`seed`, stream `i`), a standard normal `z`
//! per layer and parameter in a fixed order (thickness, `c_s`, `β`), whether the parameter
//! varies or not; a uniform is drawn as `Φ(z)` (a Gaussian copula). So the first `n` members
//! of a larger count are the members of count `n`, and a parameter added to the table does
//! not change the draws of the others.

use super::{Base, Layer, SoilError, SoilProfile};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde::Deserialize;

/// Most members a soil ensemble may hold.
pub const MAX_MEMBERS: usize = 10_000;

/// `seed` when `[soil.uncertainty]` gives none.
pub const DEFAULT_SEED: u64 = 1;

/// `[soil] ensemble` as written: a folder or a list of files with weights.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(
    untagged,
    expecting = "a folder name (\"DIR\") or a list of files [ { file = \"a.toml\", weight = 1.0 }, … ]"
)]
pub enum RawSoilEnsemble {
    /// Every `*.toml` file of the folder, equal weights.
    Folder(String),
    /// The files listed.
    Files(Vec<RawEnsembleFile>),
}

/// One file of `[soil] ensemble = [ … ]`.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawEnsembleFile {
    /// A file with a `[soil]` table (relative to the scenario's folder).
    pub file: String,
    /// Its weight (default 1), > 0.
    #[serde(default)]
    pub weight: Option<f64>,
}

/// A distribution of one parameter (module doc).
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(
    tag = "distribution",
    rename_all = "lowercase",
    deny_unknown_fields,
    expecting = "a distribution { distribution = \"lognormal\", cov = … } or { distribution = \"uniform\", min = …, max = … }"
)]
pub enum Distribution {
    /// Median the nominal value, coefficient of variation `cov`.
    Lognormal {
        /// Coefficient of variation, `>= 0`.
        cov: f64,
    },
    /// Uniform between `min` and `max` (absolute values).
    Uniform {
        /// Lower end.
        min: f64,
        /// Upper end, `>= min`.
        max: f64,
    },
}

impl Distribution {
    /// The value of `nominal` for the standard normal draw `z`.
    pub fn value(&self, nominal: f64, z: f64) -> f64 {
        match *self {
            Self::Lognormal { cov } => {
                if cov == 0.0 {
                    return nominal;
                }
                nominal * ((1.0 + cov * cov).ln().sqrt() * z).exp()
            }
            Self::Uniform { min, max } => {
                if min == max {
                    return min;
                }
                let u = 0.5 * libm::erfc(-z / std::f64::consts::SQRT_2);
                min + u * (max - min)
            }
        }
    }

    fn check(&self, key: &str, positive: bool) -> Result<(), UncertaintyError> {
        let bad = |key: String, value: f64, allowed: &'static str| {
            Err(UncertaintyError::BadValue {
                key,
                value,
                allowed,
            })
        };
        match *self {
            Self::Lognormal { cov } if !(cov.is_finite() && cov >= 0.0) => {
                bad(format!("{key}.cov"), cov, "finite and >= 0")
            }
            Self::Uniform { min, .. } if !(min.is_finite() && (min > 0.0 || !positive)) => bad(
                format!("{key}.min"),
                min,
                if positive {
                    "finite and > 0"
                } else {
                    "finite and >= 0"
                },
            ),
            Self::Uniform { min, max } if !(max.is_finite() && max >= min) => {
                bad(format!("{key}.max"), max, "finite and >= min")
            }
            Self::Uniform { min, .. } if min < 0.0 => bad(format!("{key}.min"), min, ">= 0"),
            _ => Ok(()),
        }
    }
}

/// `[[soil.uncertainty.layers]]`: the distributions of one layer's parameters.
#[derive(Debug, Clone, Copy, PartialEq, Default, Deserialize)]
#[serde(deny_unknown_fields, expecting = "a [[soil.uncertainty.layers]] table")]
pub struct LayerSpread {
    /// Thickness \[m\].
    #[serde(default)]
    pub thickness_m: Option<Distribution>,
    /// Shear-wave velocity \[m/s\] (`c_p` follows).
    #[serde(default)]
    pub cs_m_s: Option<Distribution>,
    /// Damping ratio `β_s` (`β_p` follows).
    #[serde(default)]
    pub beta: Option<Distribution>,
}

/// `[soil.uncertainty.halfspace]`: the half-space has no thickness.
#[derive(Debug, Clone, Copy, PartialEq, Default, Deserialize)]
#[serde(
    deny_unknown_fields,
    expecting = "a [soil.uncertainty.halfspace] table"
)]
pub struct HalfspaceSpread {
    /// Shear-wave velocity \[m/s\] (`c_p` follows).
    #[serde(default)]
    pub cs_m_s: Option<Distribution>,
    /// Damping ratio `β_s` (`β_p` follows).
    #[serde(default)]
    pub beta: Option<Distribution>,
}

/// `[soil.uncertainty]` as written (module doc).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields, expecting = "a [soil.uncertainty] table")]
pub struct ParametricSoil {
    /// Number of members.
    pub count: usize,
    /// Seed of the draws (default [`DEFAULT_SEED`]).
    #[serde(default)]
    pub seed: Option<u64>,
    /// One entry per layer of the nominal profile, or none.
    #[serde(default)]
    pub layers: Vec<LayerSpread>,
    /// The half-space's.
    #[serde(default)]
    pub halfspace: Option<HalfspaceSpread>,
}

/// One soil of an ensemble.
#[derive(Debug, Clone, PartialEq)]
pub struct SoilMember {
    /// What it is: the file it was read from, or `member NNN` of a sampled ensemble.
    pub label: String,
    /// Its weight (> 0; the quantiles are weighted).
    pub weight: f64,
    /// The profile.
    pub soil: SoilProfile,
}

/// Where the members of a [`SoilUncertainty`] come from.
#[derive(Debug, Clone, PartialEq)]
pub enum UncertaintySource {
    /// Profiles read from files (`[soil] ensemble`).
    Ensemble,
    /// Distributions around the nominal profile (`[soil.uncertainty]`).
    Parametric(ParametricSoil),
}

/// The soil's uncertainty of a scenario: its members, drawn or read when the scenario is read.
#[derive(Debug, Clone, PartialEq)]
pub struct SoilUncertainty {
    /// Where the members come from.
    pub source: UncertaintySource,
    /// The members, each with its weight.
    pub members: Vec<SoilMember>,
}

impl SoilUncertainty {
    /// Whether every member has the same weight (the quantiles' confidence intervals assume
    /// it).
    pub fn equally_weighted(&self) -> bool {
        self.members
            .iter()
            .all(|m| m.weight == self.members[0].weight)
    }
}

/// Errors of the soil's uncertainty.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum UncertaintyError {
    /// A value is out of range.
    #[error("{key} = {value}: must be {allowed}")]
    BadValue {
        /// Dotted key.
        key: String,
        /// The value.
        value: f64,
        /// What is allowed.
        allowed: &'static str,
    },
    /// The count of members is out of range.
    #[error("soil.uncertainty.count = {count}: must be 2 … {MAX_MEMBERS}")]
    Count {
        /// The count given.
        count: usize,
    },
    /// The layers' distributions do not match the profile's layers.
    #[error("[[soil.uncertainty.layers]] has {given} entries for {layers} [[soil.layers]]: give one per layer, in the same order (an empty table {{}} for a fixed layer)")]
    LayerCount {
        /// Entries given.
        given: usize,
        /// Layers of the profile.
        layers: usize,
    },
    /// A half-space distribution on a profile on a rigid base.
    #[error("[soil.uncertainty.halfspace] is given but the profile has a rigid base (soil.rigid_base = true): remove it")]
    NoHalfspace,
    /// Both `ensemble` and `[soil.uncertainty]` are given.
    #[error("[soil] gives both ensemble and [soil.uncertainty]: give one of them")]
    Both,
    /// A drawn member is not a valid profile.
    #[error("soil member {member} (seed {seed}): {cause}; narrow the distributions")]
    Member {
        /// Index of the member (from 0).
        member: usize,
        /// The seed.
        seed: u64,
        /// What is wrong with it.
        cause: SoilError,
    },
}

impl ParametricSoil {
    /// Checks the table against the nominal profile and draws its members (module doc).
    pub fn sample(&self, nominal: &SoilProfile) -> Result<Vec<SoilMember>, UncertaintyError> {
        if !(2..=MAX_MEMBERS).contains(&self.count) {
            return Err(UncertaintyError::Count { count: self.count });
        }
        let layers = nominal.layers().len();
        if !self.layers.is_empty() && self.layers.len() != layers {
            return Err(UncertaintyError::LayerCount {
                given: self.layers.len(),
                layers,
            });
        }
        if self.halfspace.is_some() && matches!(nominal.base(), Base::Rigid) {
            return Err(UncertaintyError::NoHalfspace);
        }
        for (i, l) in self.layers.iter().enumerate() {
            let key = |k: &str| format!("soil.uncertainty.layers[{i}].{k}");
            check(&l.thickness_m, &key("thickness_m"), true)?;
            check(&l.cs_m_s, &key("cs_m_s"), true)?;
            check(&l.beta, &key("beta"), false)?;
        }
        if let Some(h) = &self.halfspace {
            check(&h.cs_m_s, "soil.uncertainty.halfspace.cs_m_s", true)?;
            check(&h.beta, "soil.uncertainty.halfspace.beta", false)?;
        }
        let seed = self.seed.unwrap_or(DEFAULT_SEED);
        (0..self.count)
            .map(|member| {
                let soil = self.member(nominal, seed, member).map_err(|cause| {
                    UncertaintyError::Member {
                        member,
                        seed,
                        cause,
                    }
                })?;
                Ok(SoilMember {
                    label: format!("member {member:03}"),
                    weight: 1.0,
                    soil,
                })
            })
            .collect()
    }

    /// Member `member` of the draws with `seed` (module doc).
    fn member(
        &self,
        nominal: &SoilProfile,
        seed: u64,
        member: usize,
    ) -> Result<SoilProfile, SoilError> {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        rng.set_stream(member as u64);
        let mut z = move || crate::profile::iso8608::standard_normal_pair(&mut rng).0;
        let fixed = LayerSpread::default();
        let layers = nominal
            .layers()
            .iter()
            .enumerate()
            .map(|(i, l)| {
                let spread = self.layers.get(i).unwrap_or(&fixed);
                let (z_h, z_c, z_b) = (z(), z(), z());
                let mut out = *l;
                if let Some(d) = &spread.thickness_m {
                    out.thickness_m = d.value(l.thickness_m, z_h);
                }
                (out.cs_m_s, out.cp_m_s) = scaled(spread.cs_m_s, l.cs_m_s, l.cp_m_s, z_c);
                (out.beta_s, out.beta_p) = scaled(spread.beta, l.beta_s, l.beta_p, z_b);
                out
            })
            .collect::<Vec<Layer>>();
        let base = match nominal.base() {
            Base::Rigid => Base::Rigid,
            Base::Halfspace(h) => {
                let spread = self.halfspace.unwrap_or_default();
                let (_, z_c, z_b) = (z(), z(), z());
                let mut out = *h;
                (out.cs_m_s, out.cp_m_s) = scaled(spread.cs_m_s, h.cs_m_s, h.cp_m_s, z_c);
                (out.beta_s, out.beta_p) = scaled(spread.beta, h.beta_s, h.beta_p, z_b);
                Base::Halfspace(out)
            }
        };
        SoilProfile::new(layers, base)
    }
}

fn check(d: &Option<Distribution>, key: &str, positive: bool) -> Result<(), UncertaintyError> {
    d.as_ref().map_or(Ok(()), |d| d.check(key, positive))
}

/// `(a, b)` with `a` drawn from `d` and `b` scaled by the same ratio (`c_p` with `c_s`,
/// `β_p` with `β_s`); `b` takes `a`'s value when `a` is 0.
fn scaled(d: Option<Distribution>, a: f64, b: f64, z: f64) -> (f64, f64) {
    match d {
        None => (a, b),
        Some(d) => {
            let drawn = d.value(a, z);
            if drawn == a {
                (a, b)
            } else if a > 0.0 {
                (drawn, b * (drawn / a))
            } else {
                (drawn, drawn)
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::soil::Halfspace;

    fn nominal() -> SoilProfile {
        SoilProfile::report_table_4_7()
    }

    fn parse(text: &str) -> ParametricSoil {
        toml::from_str(text).expect("test TOML parses")
    }

    /// cov = 0 and min = max are the nominal profile, bit for bit.
    #[test]
    fn zero_spread_is_the_nominal_profile() {
        let soil = SoilProfile::report_table_4_7();
        let h = soil.layers()[2].thickness_m;
        let spread = parse(&format!(
            "count = 3\n[[layers]]\ncs_m_s = {{ distribution = \"lognormal\", cov = 0.0 }}\n\
             [[layers]]\n[[layers]]\nthickness_m = {{ distribution = \"uniform\", min = {h}, max = {h} }}\n\
             [[layers]]\n[halfspace]\nbeta = {{ distribution = \"lognormal\", cov = 0.0 }}\n"
        ));
        for m in spread.sample(&soil).unwrap() {
            assert_eq!(m.soil, soil);
            assert_eq!(m.weight, 1.0);
        }
    }

    /// The log of a lognormal `c_s` has mean ln(c_s) and standard deviation sqrt(ln(1+V²)),
    /// within the sampling error of 2000 members (4 standard errors); `c_p/c_s` and the
    /// density are held; a uniform thickness stays within its ends and has mean (a+b)/2 and
    /// variance (b−a)²/12.
    #[test]
    fn draws_follow_their_distributions() {
        let spread = parse(
            "count = 2000\nseed = 7\n[[layers]]\ncs_m_s = { distribution = \"lognormal\", cov = 0.2 }\n\
             thickness_m = { distribution = \"uniform\", min = 0.3, max = 0.6 }\n\
             [[layers]]\n[[layers]]\n[[layers]]\n",
        );
        let soil = nominal();
        let members = spread.sample(&soil).unwrap();
        let l0 = soil.layers()[0];
        let ln: Vec<f64> = members
            .iter()
            .map(|m| (m.soil.layers()[0].cs_m_s / l0.cs_m_s).ln())
            .collect();
        let n = ln.len() as f64;
        let mean = ln.iter().sum::<f64>() / n;
        let var = ln.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1.0);
        let sigma = (1.0_f64 + 0.04).ln().sqrt();
        assert!(mean.abs() < 4.0 * sigma / n.sqrt(), "{mean}");
        // the variance of a normal sample's variance is 2σ⁴/(n−1)
        assert!(
            (var - sigma * sigma).abs() < 4.0 * sigma * sigma * (2.0 / (n - 1.0)).sqrt(),
            "{var} vs {}",
            sigma * sigma
        );
        let h: Vec<f64> = members
            .iter()
            .map(|m| m.soil.layers()[0].thickness_m)
            .collect();
        assert!(h.iter().all(|&v| (0.3..=0.6).contains(&v)));
        let mean_h = h.iter().sum::<f64>() / n;
        let var_h = h.iter().map(|v| (v - mean_h).powi(2)).sum::<f64>() / (n - 1.0);
        let var_u = 0.3_f64 * 0.3 / 12.0;
        assert!((mean_h - 0.45).abs() < 4.0 * (var_u / n).sqrt(), "{mean_h}");
        // var of a uniform sample variance: (μ4 − σ⁴)/n with μ4 = (b−a)⁴/80
        let var_var = (0.3_f64.powi(4) / 80.0 - var_u * var_u) / n;
        assert!((var_h - var_u).abs() < 4.0 * var_var.sqrt(), "{var_h}");
        for m in &members {
            let l = m.soil.layers()[0];
            assert!((l.cp_m_s / l.cs_m_s - l0.cp_m_s / l0.cs_m_s).abs() < 1e-12);
            assert_eq!(l.density_kg_m3, l0.density_kg_m3);
            assert_eq!(m.soil.layers()[1], soil.layers()[1]);
            assert_eq!(m.soil.base(), soil.base());
        }
    }

    /// The members of count n are the first n of a larger count; another seed draws others.
    #[test]
    fn members_are_nested_in_the_count_and_follow_the_seed() {
        let text = "seed = 3\n[halfspace]\ncs_m_s = { distribution = \"lognormal\", cov = 0.1 }\n";
        let small = parse(&format!("count = 4\n{text}"))
            .sample(&nominal())
            .unwrap();
        let large = parse(&format!("count = 40\n{text}"))
            .sample(&nominal())
            .unwrap();
        assert_eq!(small[..], large[..4]);
        let other = parse(&format!(
            "count = 4\n{}",
            text.replace("seed = 3", "seed = 4")
        ))
        .sample(&nominal())
        .unwrap();
        assert_ne!(small[0].soil, other[0].soil);
        let cs = |m: &SoilMember| match m.soil.base() {
            Base::Halfspace(Halfspace { cs_m_s, .. }) => *cs_m_s,
            Base::Rigid => f64::NAN,
        };
        assert_ne!(cs(&small[0]), cs(&small[1]));
    }

    #[test]
    fn bad_tables_name_the_key() {
        let e = |text: &str| parse(text).sample(&nominal()).unwrap_err().to_string();
        assert_eq!(
            e("count = 1\n"),
            "soil.uncertainty.count = 1: must be 2 … 10000"
        );
        assert!(e("count = 4\n[[layers]]\n").contains("has 1 entries for 4 [[soil.layers]]"));
        assert_eq!(
            e("count = 4\n[halfspace]\ncs_m_s = { distribution = \"lognormal\", cov = -0.1 }\n"),
            "soil.uncertainty.halfspace.cs_m_s.cov = -0.1: must be finite and >= 0"
        );
        assert_eq!(
            e("count = 4\n[halfspace]\nbeta = { distribution = \"uniform\", min = 0.05, max = 0.01 }\n"),
            "soil.uncertainty.halfspace.beta.max = 0.01: must be finite and >= min"
        );
        // a uniform damping up to 0.6 makes members with β ≥ 0.5: the member is named
        let msg = e("count = 50\n[halfspace]\nbeta = { distribution = \"uniform\", min = 0.4, max = 0.6 }\n");
        assert!(
            msg.starts_with("soil member ") && msg.contains("beta_s"),
            "{msg}"
        );
        assert!(toml::from_str::<ParametricSoil>(
            "count = 4\n[halfspace]\nthickness_m = { distribution = \"lognormal\", cov = 0.1 }\n"
        )
        .is_err());
        assert!(toml::from_str::<ParametricSoil>(
            "count = 4\n[halfspace]\ncs_m_s = { distribution = \"normal\", cov = 0.1 }\n"
        )
        .is_err());
    }
}
