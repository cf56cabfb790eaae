//! The `[soil]` table of the input file as written, before validation.
//!
//! ```toml
//! [[soil.layers]]
//! thickness_m = 0.46
//! density_kg_m3 = 1900
//! cs_m_s = 106
//! cp_m_s = 212
//! beta_s = 0.05
//! beta_p = 0.05
//! [soil.halfspace]          # or: [soil] rigid_base = true
//! density_kg_m3 = 2000
//! cs_m_s = 468
//! cp_m_s = 1968
//! beta_s = 0.025
//! beta_p = 0.025
//! ```
//!
//! A homogeneous half-space has no `[[soil.layers]]`. Exactly one of `[soil.halfspace]` and
//! `rigid_base = true` must be given.

use super::{Base, Halfspace, Layer, SoilError, SoilProfile};
use serde::Deserialize;

/// One `[[soil.layers]]` entry.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields, expecting = "a [[soil.layers]] table")]
pub struct RawLayer {
    /// Thickness \[m\].
    pub thickness_m: f64,
    /// Density [kg/m³].
    pub density_kg_m3: f64,
    /// Shear-wave velocity [m/s].
    pub cs_m_s: f64,
    /// Compressional-wave velocity [m/s].
    pub cp_m_s: f64,
    /// Hysteretic damping ratio in shear [-].
    pub beta_s: f64,
    /// Hysteretic damping ratio in volumetric deformation [-].
    pub beta_p: f64,
}

/// The `[soil.halfspace]` table.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields, expecting = "a [soil.halfspace] table")]
pub struct RawHalfspace {
    /// Density [kg/m³].
    pub density_kg_m3: f64,
    /// Shear-wave velocity [m/s].
    pub cs_m_s: f64,
    /// Compressional-wave velocity [m/s].
    pub cp_m_s: f64,
    /// Hysteretic damping ratio in shear [-].
    pub beta_s: f64,
    /// Hysteretic damping ratio in volumetric deformation [-].
    pub beta_p: f64,
}

/// The `[soil]` table.
#[derive(Debug, Clone, PartialEq, Default, Deserialize)]
#[serde(deny_unknown_fields, expecting = "a [soil] table")]
pub struct RawSoil {
    /// `[[soil.layers]]`, from the surface down (absent: a homogeneous half-space).
    #[serde(default)]
    pub layers: Vec<RawLayer>,
    /// `[soil.halfspace]`.
    #[serde(default)]
    pub halfspace: Option<RawHalfspace>,
    /// `rigid_base = true`: the last layer is built in at its base.
    #[serde(default)]
    pub rigid_base: Option<bool>,
    /// `allow_negative_poisson_ratio = true` accepts materials with `C_p < C_s sqrt(2)`
    /// (Poisson's ratio < 0), refused by default as a likely typo.
    #[serde(default)]
    pub allow_negative_poisson_ratio: Option<bool>,
    /// The ground scaling factor `s` of the TRRL formula, eq. (1.1) (default the report's
    /// medium-stiff sandy soil, [`crate::empirical::TrrlSoil::MEDIUM_STIFF_SAND`]); the
    /// layered model does not use it.
    #[serde(default)]
    pub trrl_s: Option<f64>,
    /// The attenuation exponent `n` of the TRRL formula (default as `trrl_s`).
    #[serde(default)]
    pub trrl_n: Option<f64>,
    /// `ensemble = "DIR"` or a list of files: the soil as an ensemble of profiles
    /// ([`super::uncertainty`]); read by the scenario, ignored in a soil file.
    #[serde(default)]
    pub ensemble: Option<super::uncertainty::RawSoilEnsemble>,
    /// `[soil.uncertainty]`: distributions of the layers' parameters around the profile.
    #[serde(default)]
    pub uncertainty: Option<super::uncertainty::ParametricSoil>,
}

impl RawSoil {
    /// Whether the table describes no profile of its own (no layer, no base): an ensemble's
    /// scenario may leave the profile to its members.
    pub fn has_no_profile(&self) -> bool {
        self.layers.is_empty() && self.halfspace.is_none() && self.rigid_base.is_none()
    }
}

impl TryFrom<RawSoil> for SoilProfile {
    type Error = SoilError;

    fn try_from(raw: RawSoil) -> Result<Self, SoilError> {
        let rigid_base = raw.rigid_base.unwrap_or(false);
        let base = match (raw.halfspace, rigid_base) {
            (Some(h), false) => Base::Halfspace(Halfspace {
                density_kg_m3: h.density_kg_m3,
                cs_m_s: h.cs_m_s,
                cp_m_s: h.cp_m_s,
                beta_s: h.beta_s,
                beta_p: h.beta_p,
            }),
            (None, true) => Base::Rigid,
            (halfspace, rigid_base) => {
                return Err(SoilError::BaseSpecification {
                    halfspace_given: halfspace.is_some(),
                    rigid_base,
                })
            }
        };
        let layers = raw
            .layers
            .iter()
            .map(|l| Layer {
                thickness_m: l.thickness_m,
                density_kg_m3: l.density_kg_m3,
                cs_m_s: l.cs_m_s,
                cp_m_s: l.cp_m_s,
                beta_s: l.beta_s,
                beta_p: l.beta_p,
            })
            .collect();
        let profile = SoilProfile::new(layers, base)?;
        if !raw.allow_negative_poisson_ratio.unwrap_or(false) {
            let halfspace = match profile.base() {
                Base::Halfspace(h) => Some(("soil.halfspace".to_string(), h.cs_m_s, h.cp_m_s)),
                Base::Rigid => None,
            };
            let materials = profile
                .layers()
                .iter()
                .enumerate()
                .map(|(i, l)| (format!("soil.layers[{i}]"), l.cs_m_s, l.cp_m_s))
                .chain(halfspace);
            for (key, cs_m_s, cp_m_s) in materials {
                let (cs2, cp2) = (cs_m_s * cs_m_s, cp_m_s * cp_m_s);
                let poisson_ratio = (cp2 - 2.0 * cs2) / (2.0 * (cp2 - cs2));
                if poisson_ratio < 0.0 {
                    return Err(SoilError::NegativePoissonRatio {
                        key,
                        cp_m_s,
                        cs_m_s,
                        poisson_ratio,
                        min_cp_m_s: cs_m_s * std::f64::consts::SQRT_2,
                    });
                }
            }
        }
        Ok(profile)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Deserialize)]
    #[serde(deny_unknown_fields)]
    struct File {
        soil: RawSoil,
    }

    fn parse(text: &str) -> Result<SoilProfile, SoilError> {
        let file: File = toml::from_str(text).expect("test TOML parses");
        SoilProfile::try_from(file.soil)
    }

    #[test]
    fn table_4_7_reads_from_toml() {
        let mut text = String::new();
        for l in SoilProfile::report_table_4_7().layers() {
            text += &format!(
                "[[soil.layers]]\nthickness_m = {}\ndensity_kg_m3 = {}\ncs_m_s = {}\n\
                 cp_m_s = {}\nbeta_s = {}\nbeta_p = {}\n",
                l.thickness_m, l.density_kg_m3, l.cs_m_s, l.cp_m_s, l.beta_s, l.beta_p
            );
        }
        text += "[soil.halfspace]\ndensity_kg_m3 = 2000\ncs_m_s = 468\ncp_m_s = 1968\n\
                 beta_s = 0.025\nbeta_p = 0.025\n";
        assert_eq!(parse(&text), Ok(SoilProfile::report_table_4_7()));
    }

    /// c_p = 200 m/s with c_s = 150 m/s: ν = (4 − 4.5)/(2 (4 − 2.25)) = −0.143.
    #[test]
    fn negative_poisson_ratio_is_refused_unless_allowed() {
        let soil = "[soil.halfspace]\ndensity_kg_m3 = 1800\ncs_m_s = 150\ncp_m_s = 200\n\
                    beta_s = 0.025\nbeta_p = 0.025\n";
        match parse(soil) {
            Err(SoilError::NegativePoissonRatio {
                key, poisson_ratio, ..
            }) => {
                assert_eq!(key, "soil.halfspace");
                assert!((poisson_ratio + 0.5 / 3.5).abs() < 1e-12, "{poisson_ratio}");
            }
            other => panic!("{other:?}"),
        }
        let allowed = format!("[soil]\nallow_negative_poisson_ratio = true\n{soil}");
        assert!(parse(&allowed).is_ok());
    }

    #[test]
    fn base_must_be_given_exactly_once_and_keys_are_checked() {
        let layer = "[[soil.layers]]\nthickness_m = 5\ndensity_kg_m3 = 1800\ncs_m_s = 150\n\
                     cp_m_s = 300\nbeta_s = 0.025\nbeta_p = 0.025\n";
        let rigid = format!("[soil]\nrigid_base = true\n{layer}");
        assert_eq!(parse(&rigid), Ok(SoilProfile::report_layer_on_rigid_base()));
        assert_eq!(
            parse(layer),
            Err(SoilError::BaseSpecification {
                halfspace_given: false,
                rigid_base: false
            })
        );
        let both = format!(
            "{rigid}[soil.halfspace]\ndensity_kg_m3 = 1800\ncs_m_s = 150\ncp_m_s = 300\n\
             beta_s = 0.0\nbeta_p = 0.0\n"
        );
        assert_eq!(
            parse(&both),
            Err(SoilError::BaseSpecification {
                halfspace_given: true,
                rigid_base: true
            })
        );
        let bad = rigid.replace("cs_m_s = 150", "cs_m_s = -5");
        assert_eq!(
            parse(&bad).unwrap_err().to_string(),
            "soil.layers[0].cs_m_s = -5: must be finite and > 0"
        );
        let unknown = format!("{rigid}colour = 3\n");
        assert!(toml::from_str::<File>(&unknown).is_err());
    }
}
