//! Shear-velocity profiles of layered models: `V_s(z)`, the time-averaged `V_s,z` and
//! `V_s30`, the envelope of an ensemble, and the models written as roadvib `[soil]` tables
//! or geopsy model text.
//!
//! ```text
//! V_s,z = z / ∫₀^z dz'/V_s(z')        V_s30 = V_s,z at z = 30 m
//! ```
//!
//! (`V_s30` as in Eurocode 8, EN 1998-1 §3.1.2, eq. 3.1: the travel-time average over the
//! top 30 m.)

use crate::response::quantiles::weighted_quantile;
use crate::soil::{Base, SoilProfile};

/// Shear velocity at depth `depth_m` \[m/s\] (the layer below an interface at the interface;
/// `None` below a rigid base).
pub fn vs_at_depth_m_s(soil: &SoilProfile, depth_m: f64) -> Option<f64> {
    let mut top_m = 0.0;
    for layer in soil.layers() {
        if depth_m < top_m + layer.thickness_m {
            return Some(layer.cs_m_s);
        }
        top_m += layer.thickness_m;
    }
    match soil.base() {
        Base::Halfspace(h) => Some(h.cs_m_s),
        Base::Rigid => None,
    }
}

/// Travel-time averaged shear velocity over the top `depth_m` metres (module doc) \[m/s\];
/// `None` if `depth_m` reaches a rigid base or is not > 0.
pub fn time_averaged_vs_m_s(soil: &SoilProfile, depth_m: f64) -> Option<f64> {
    if depth_m.is_nan() || depth_m <= 0.0 {
        return None;
    }
    let mut travel_s = 0.0;
    let mut top_m = 0.0;
    for layer in soil.layers() {
        let bottom_m = (top_m + layer.thickness_m).min(depth_m);
        travel_s += (bottom_m - top_m) / layer.cs_m_s;
        top_m += layer.thickness_m;
        if top_m >= depth_m {
            return Some(depth_m / travel_s);
        }
    }
    match soil.base() {
        Base::Halfspace(h) => Some(depth_m / (travel_s + (depth_m - top_m) / h.cs_m_s)),
        Base::Rigid => None,
    }
}

/// `upper` down to `depth_m` and `lower` below it: the profile the report draws from SCPT
/// near the surface and SASW deeper (§4.4.3, fig. 4.16). `upper`'s layers are cut at
/// `depth_m` (its half-space continues as a layer when it is shallower), `lower`'s layers
/// below `depth_m` follow with `lower`'s base. Errors when `depth_m` is not > 0 or reaches a
/// rigid base of `upper`.
pub fn stacked_profile(
    upper: &SoilProfile,
    depth_m: f64,
    lower: &SoilProfile,
) -> Result<SoilProfile, crate::site_id::SiteIdError> {
    use crate::soil::{Layer, SoilError};
    crate::site_id::error::check("depth_m", depth_m, depth_m > 0.0, "> 0")?;
    let as_layer = |base: &Base, thickness_m: f64| match base {
        Base::Halfspace(h) => Ok(Layer {
            thickness_m,
            density_kg_m3: h.density_kg_m3,
            cs_m_s: h.cs_m_s,
            cp_m_s: h.cp_m_s,
            beta_s: h.beta_s,
            beta_p: h.beta_p,
        }),
        Base::Rigid => Err(SoilError::OutOfRange {
            key: "depth_m".into(),
            value: depth_m,
            admissible: "above the rigid base of the upper profile",
        }),
    };
    // The layers of `soil` between `from_m` and `to_m`, its base material filling the rest.
    let slice = |soil: &SoilProfile, from_m: f64, to_m: f64| -> Result<Vec<Layer>, SoilError> {
        let mut out = Vec::new();
        let mut top_m: f64 = 0.0;
        for l in soil.layers() {
            let (a, b) = (top_m.max(from_m), (top_m + l.thickness_m).min(to_m));
            if b > a {
                out.push(Layer {
                    thickness_m: b - a,
                    ..*l
                });
            }
            top_m += l.thickness_m;
        }
        let a = top_m.max(from_m);
        if to_m.is_finite() && to_m > a {
            out.push(as_layer(soil.base(), to_m - a)?);
        }
        Ok(out)
    };
    if matches!(lower.base(), Base::Rigid) && lower.layered_depth_m() <= depth_m {
        return Err(SoilError::OutOfRange {
            key: "depth_m".into(),
            value: depth_m,
            admissible: "above the rigid base of the lower profile",
        }
        .into());
    }
    let mut layers = slice(upper, 0.0, depth_m)?;
    layers.extend(slice(lower, depth_m, f64::INFINITY)?);
    Ok(SoilProfile::new(layers, *lower.base())?)
}

/// `V_s30` \[m/s\] (module doc).
pub fn vs30_m_s(soil: &SoilProfile) -> Option<f64> {
    time_averaged_vs_m_s(soil, 30.0)
}

/// The `V_s`-depth envelope of an ensemble on a depth grid.
#[derive(Debug, Clone, PartialEq)]
pub struct VsEnvelope {
    /// Depths \[m\].
    pub depth_m: Vec<f64>,
    /// Smallest `V_s` of the members per depth \[m/s\].
    pub min_m_s: Vec<f64>,
    /// 5 % quantile \[m/s\].
    pub p05_m_s: Vec<f64>,
    /// Median \[m/s\].
    pub p50_m_s: Vec<f64>,
    /// 95 % quantile \[m/s\].
    pub p95_m_s: Vec<f64>,
    /// Largest \[m/s\].
    pub max_m_s: Vec<f64>,
}

/// The envelope of `members` (equal weights) at `depths_m` (quantiles as
/// [`weighted_quantile`]). Members on a rigid base count only above it.
///
/// # Panics
/// If `members` is empty.
pub fn vs_envelope(members: &[&SoilProfile], depths_m: &[f64]) -> VsEnvelope {
    assert!(!members.is_empty(), "vs_envelope: no members");
    let mut e = VsEnvelope {
        depth_m: depths_m.to_vec(),
        min_m_s: Vec::new(),
        p05_m_s: Vec::new(),
        p50_m_s: Vec::new(),
        p95_m_s: Vec::new(),
        max_m_s: Vec::new(),
    };
    for &z in depths_m {
        let values: Vec<f64> = members
            .iter()
            .filter_map(|m| vs_at_depth_m_s(m, z))
            .collect();
        let weights = vec![1.0; values.len()];
        let q = |p| weighted_quantile(&values, &weights, p).unwrap_or(f64::NAN);
        e.min_m_s
            .push(values.iter().copied().fold(f64::INFINITY, f64::min));
        e.max_m_s
            .push(values.iter().copied().fold(f64::NEG_INFINITY, f64::max));
        e.p05_m_s.push(q(0.05));
        e.p50_m_s.push(q(0.5));
        e.p95_m_s.push(q(0.95));
    }
    e
}

/// `soil` as a roadvib `[soil]` table (the format of [`crate::soil::raw`]), each of
/// `comments` as a `#` line first. Numbers are written in the shortest form that reads back
/// to the same `f64`.
pub fn soil_toml(soil: &SoilProfile, comments: &[String]) -> String {
    let mut out = String::new();
    for c in comments {
        out += &format!("# {c}\n");
    }
    out += "[soil]\n";
    if matches!(soil.base(), Base::Rigid) {
        out += "rigid_base = true\n";
    }
    for l in soil.layers() {
        out += &format!(
            "\n[[soil.layers]]\nthickness_m = {}\ndensity_kg_m3 = {}\ncs_m_s = {}\ncp_m_s = {}\nbeta_s = {}\nbeta_p = {}\n",
            toml_number(l.thickness_m),
            toml_number(l.density_kg_m3),
            toml_number(l.cs_m_s),
            toml_number(l.cp_m_s),
            toml_number(l.beta_s),
            toml_number(l.beta_p)
        );
    }
    if let Base::Halfspace(h) = soil.base() {
        out += &format!(
            "\n[soil.halfspace]\ndensity_kg_m3 = {}\ncs_m_s = {}\ncp_m_s = {}\nbeta_s = {}\nbeta_p = {}\n",
            toml_number(h.density_kg_m3),
            toml_number(h.cs_m_s),
            toml_number(h.cp_m_s),
            toml_number(h.beta_s),
            toml_number(h.beta_p)
        );
    }
    out
}

/// A finite `f64` as a TOML float (`{}` is the shortest round-trip form; TOML needs a
/// decimal point or exponent to read a float, `{:?}` gives one).
fn toml_number(v: f64) -> String {
    format!("{v:?}")
}

/// `soil` in geopsy's layered-model text (`gpdc` input, as documented by geopsy: the number
/// of layers including the half-space, then `thickness Vp Vs density` per layer in m, m/s,
/// kg/m³, the half-space with thickness 0). `None` for a profile on a rigid base, which the
/// format cannot hold.
pub fn gpdc_model_text(soil: &SoilProfile) -> Option<String> {
    let Base::Halfspace(h) = soil.base() else {
        return None;
    };
    let mut out = format!("{}\n", soil.layers().len() + 1);
    for l in soil.layers() {
        out += &format!(
            "{} {} {} {}\n",
            l.thickness_m, l.cp_m_s, l.cs_m_s, l.density_kg_m3
        );
    }
    out += &format!("0 {} {} {}\n", h.cp_m_s, h.cs_m_s, h.density_kg_m3);
    Some(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::soil::raw::RawSoil;

    /// Table 4.7 above 3 m, the §3.5.1 half-space below: V_s at every depth is the upper
    /// profile's above the cut and the lower one's below; a cut below the upper profile's
    /// layers extends its half-space; a rigid base cannot be cut through.
    #[test]
    fn stacked_profile_takes_each_part_on_its_side_of_the_cut() {
        let (upper, lower) = (
            SoilProfile::report_table_4_7(),
            SoilProfile::report_homogeneous(),
        );
        let stacked = stacked_profile(&upper, 3.0, &lower).unwrap();
        for i in 0..200 {
            let z = 0.05 * i as f64;
            let want = if z < 3.0 {
                vs_at_depth_m_s(&upper, z)
            } else {
                vs_at_depth_m_s(&lower, z)
            };
            assert_eq!(vs_at_depth_m_s(&stacked, z), want, "{z} m");
        }
        assert!((stacked.layered_depth_m() - 3.0).abs() < 1e-12);
        let deep = stacked_profile(&upper, 12.0, &lower).unwrap();
        assert_eq!(vs_at_depth_m_s(&deep, 11.0), Some(468.0));
        assert_eq!(vs_at_depth_m_s(&deep, 12.5), Some(150.0));
        assert!(stacked_profile(&SoilProfile::report_layer_on_rigid_base(), 8.0, &lower).is_err());
        assert!(stacked_profile(&upper, 0.0, &lower).is_err());
        // the rigid base of §3.5.7's layer lies at 5 m: a cut at 6 m would move it
        assert!(stacked_profile(&upper, 6.0, &SoilProfile::report_layer_on_rigid_base()).is_err());
    }

    #[test]
    fn vs30_of_table_4_7_by_hand() {
        let soil = SoilProfile::report_table_4_7();
        // 0.46/106 + 0.67/162 + 1.35/210 + 5.72/234 + (30 − 8.2)/468 s over 30 m
        let t = 0.46 / 106.0 + 0.67 / 162.0 + 1.35 / 210.0 + 5.72 / 234.0 + 21.8 / 468.0;
        assert!((vs30_m_s(&soil).unwrap() - 30.0 / t).abs() < 1e-9);
        assert_eq!(vs_at_depth_m_s(&soil, 0.0), Some(106.0));
        assert_eq!(vs_at_depth_m_s(&soil, 0.46), Some(162.0));
        assert_eq!(vs_at_depth_m_s(&soil, 100.0), Some(468.0));
        assert!((time_averaged_vs_m_s(&soil, 0.3).unwrap() - 106.0).abs() < 1e-12);
        assert_eq!(
            time_averaged_vs_m_s(&SoilProfile::report_layer_on_rigid_base(), 30.0),
            None
        );
    }

    #[test]
    fn soil_toml_reads_back_identically() {
        #[derive(serde::Deserialize)]
        struct File {
            soil: RawSoil,
        }
        for soil in [
            SoilProfile::report_table_4_7(),
            SoilProfile::report_layer_on_rigid_base(),
        ] {
            let text = soil_toml(&soil, &["a comment".into()]);
            let back: File = toml::from_str(&text).unwrap();
            assert_eq!(SoilProfile::try_from(back.soil).unwrap(), soil);
        }
        let gpdc = gpdc_model_text(&SoilProfile::report_table_4_7()).unwrap();
        assert!(gpdc.starts_with("5\n0.46 212 106 1900\n"));
        assert!(gpdc.ends_with("0 1968 468 2000\n"));
    }

    #[test]
    fn envelope_bounds_its_members() {
        let (a, b) = (
            SoilProfile::report_table_4_7(),
            SoilProfile::report_layer_on_halfspace(),
        );
        let e = vs_envelope(&[&a, &b], &[0.0, 3.0, 20.0]);
        assert_eq!(e.min_m_s, [106.0, 150.0, 300.0]);
        assert_eq!(e.max_m_s, [150.0, 234.0, 468.0]);
        assert!(e.p50_m_s.iter().zip(&e.min_m_s).all(|(m, lo)| m >= lo));
    }
}
