//! The horizontally layered soil profile: layers on a half-space or on a rigid base
//! (report §2.3, §3.5.7, §4.4.3), validated once at construction.
//!
//! Each material is given by its density `ρ`, shear and compressional wave velocities
//! `C_s`, `C_p` and hysteretic damping ratios `β_s`, `β_p` (the moduli become
//! `μ (1 + 2 i β_s)` and `(λ + 2μ)(1 + 2 i β_p)`, see `DESIGN.md`).
//!
//! ```text
//! μ = ρ C_s²        λ + 2μ = ρ C_p²        ν = (C_p² − 2 C_s²) / (2 (C_p² − C_s²))
//! ν ∈ (−1, 0.5)  ⇔  C_p > C_s sqrt(4/3)   (positive bulk modulus λ + 2μ/3)
//! ```

use super::SoilError;

/// Largest admissible hysteretic damping ratio (exclusive). Above it the complex modulus
/// `μ (1 + 2 i β)` has a loss factor `2β ≥ 1`, far outside soil behaviour and outside the
/// small-damping reading of the report (§4.4.3 uses 0.025–0.05).
pub const MAX_DAMPING_RATIO: f64 = 0.5;

/// One horizontal layer of the soil profile.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Layer {
    /// Thickness `d` \[m\].
    pub thickness_m: f64,
    /// Density `ρ` [kg/m³].
    pub density_kg_m3: f64,
    /// Shear-wave velocity `C_s` [m/s].
    pub cs_m_s: f64,
    /// Compressional-wave velocity `C_p` [m/s].
    pub cp_m_s: f64,
    /// Hysteretic damping ratio in shear `β_s` [-].
    pub beta_s: f64,
    /// Hysteretic damping ratio in volumetric deformation `β_p` [-].
    pub beta_p: f64,
}

/// The homogeneous half-space under the layers.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Halfspace {
    /// Density `ρ` [kg/m³].
    pub density_kg_m3: f64,
    /// Shear-wave velocity `C_s` [m/s].
    pub cs_m_s: f64,
    /// Compressional-wave velocity `C_p` [m/s].
    pub cp_m_s: f64,
    /// Hysteretic damping ratio in shear `β_s` [-].
    pub beta_s: f64,
    /// Hysteretic damping ratio in volumetric deformation `β_p` [-].
    pub beta_p: f64,
}

/// What lies under the last layer.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Base {
    /// A visco-elastic half-space (waves radiate downwards).
    Halfspace(Halfspace),
    /// A rigid bedrock: zero displacement at the bottom of the last layer
    /// (report §3.5.7, case (b): "a layer built in at its base").
    Rigid,
}

/// A validated layered profile: layers from the surface down, then the base.
#[derive(Debug, Clone, PartialEq)]
pub struct SoilProfile {
    layers: Vec<Layer>,
    base: Base,
}

/// Material constants shared by layers and the half-space.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Material {
    pub(crate) density_kg_m3: f64,
    pub(crate) cs_m_s: f64,
    pub(crate) cp_m_s: f64,
    pub(crate) beta_s: f64,
    pub(crate) beta_p: f64,
}

impl Material {
    fn validate(&self, prefix: &str) -> Result<(), SoilError> {
        positive(prefix, "density_kg_m3", self.density_kg_m3)?;
        positive(prefix, "cs_m_s", self.cs_m_s)?;
        positive(prefix, "cp_m_s", self.cp_m_s)?;
        damping(prefix, "beta_s", self.beta_s)?;
        damping(prefix, "beta_p", self.beta_p)?;
        let min_cp_m_s = self.cs_m_s * (4.0_f64 / 3.0).sqrt();
        if self.cp_m_s <= min_cp_m_s {
            return Err(SoilError::PoissonRatio {
                key: format!("{prefix}.cp_m_s"),
                cp_m_s: self.cp_m_s,
                cs_m_s: self.cs_m_s,
                min_cp_m_s,
            });
        }
        Ok(())
    }

    /// Shear modulus `μ = ρ C_s²` [Pa].
    pub(crate) fn shear_modulus_pa(&self) -> f64 {
        self.density_kg_m3 * self.cs_m_s * self.cs_m_s
    }

    /// Constrained (P-wave) modulus `λ + 2μ = ρ C_p²` [Pa].
    pub(crate) fn constrained_modulus_pa(&self) -> f64 {
        self.density_kg_m3 * self.cp_m_s * self.cp_m_s
    }

    fn poisson_ratio(&self) -> f64 {
        let (cs2, cp2) = (self.cs_m_s * self.cs_m_s, self.cp_m_s * self.cp_m_s);
        (cp2 - 2.0 * cs2) / (2.0 * (cp2 - cs2))
    }
}

fn positive(prefix: &str, name: &str, value: f64) -> Result<(), SoilError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(SoilError::OutOfRange {
            key: format!("{prefix}.{name}"),
            value,
            admissible: "finite and > 0",
        })
    }
}

fn damping(prefix: &str, name: &str, value: f64) -> Result<(), SoilError> {
    if value.is_finite() && (0.0..MAX_DAMPING_RATIO).contains(&value) {
        Ok(())
    } else {
        Err(SoilError::OutOfRange {
            key: format!("{prefix}.{name}"),
            value,
            admissible: "in [0, 0.5)",
        })
    }
}

impl Layer {
    pub(crate) fn material(&self) -> Material {
        Material {
            density_kg_m3: self.density_kg_m3,
            cs_m_s: self.cs_m_s,
            cp_m_s: self.cp_m_s,
            beta_s: self.beta_s,
            beta_p: self.beta_p,
        }
    }

    /// Poisson's ratio `ν = (C_p² − 2 C_s²) / (2 (C_p² − C_s²))` [-].
    pub fn poisson_ratio(&self) -> f64 {
        self.material().poisson_ratio()
    }

    /// Shear modulus `μ = ρ C_s²` \[Pa\] (undamped).
    pub fn shear_modulus_pa(&self) -> f64 {
        self.material().shear_modulus_pa()
    }
}

impl Halfspace {
    pub(crate) fn material(&self) -> Material {
        Material {
            density_kg_m3: self.density_kg_m3,
            cs_m_s: self.cs_m_s,
            cp_m_s: self.cp_m_s,
            beta_s: self.beta_s,
            beta_p: self.beta_p,
        }
    }

    /// Poisson's ratio `ν = (C_p² − 2 C_s²) / (2 (C_p² − C_s²))` [-].
    pub fn poisson_ratio(&self) -> f64 {
        self.material().poisson_ratio()
    }

    /// Shear modulus `μ = ρ C_s²` \[Pa\] (undamped).
    pub fn shear_modulus_pa(&self) -> f64 {
        self.material().shear_modulus_pa()
    }
}

impl SoilProfile {
    /// A validated profile.
    ///
    /// Every layer and the half-space need finite values with `thickness_m`, `density_kg_m3`,
    /// `cs_m_s`, `cp_m_s` > 0, `cp_m_s > cs_m_s·sqrt(4/3)` (Poisson's ratio in (−1, 0.5)) and
    /// `beta_s`, `beta_p` in `[0, 0.5)`. A rigid base needs at least one layer. The error
    /// names the key at fault, e.g. `soil.layers[2].cs_m_s`.
    pub fn new(layers: Vec<Layer>, base: Base) -> Result<Self, SoilError> {
        Self::validated(layers, base)
    }

    /// The same profile with the damping ratio `beta` in shear and compression in every
    /// material (0: the elastic profile); errors when `beta` is outside `[0, 0.5)`.
    pub fn with_uniform_damping(&self, beta: f64) -> Result<Self, SoilError> {
        let layers = self
            .layers
            .iter()
            .map(|l| Layer {
                beta_s: beta,
                beta_p: beta,
                ..*l
            })
            .collect();
        let base = match self.base {
            Base::Halfspace(h) => Base::Halfspace(Halfspace {
                beta_s: beta,
                beta_p: beta,
                ..h
            }),
            Base::Rigid => Base::Rigid,
        };
        Self::validated(layers, base)
    }

    fn validated(layers: Vec<Layer>, base: Base) -> Result<Self, SoilError> {
        for (index, layer) in layers.iter().enumerate() {
            let prefix = format!("soil.layers[{index}]");
            positive(&prefix, "thickness_m", layer.thickness_m)?;
            layer.material().validate(&prefix)?;
        }
        match base {
            Base::Halfspace(halfspace) => halfspace.material().validate("soil.halfspace")?,
            Base::Rigid if layers.is_empty() => return Err(SoilError::RigidBaseWithoutLayers),
            Base::Rigid => {}
        }
        Ok(Self { layers, base })
    }

    /// The layers, from the surface down.
    pub fn layers(&self) -> &[Layer] {
        &self.layers
    }

    /// The base under the last layer.
    pub fn base(&self) -> &Base {
        &self.base
    }

    /// Depth of the bottom of the last layer \[m\] (0 for a homogeneous half-space).
    pub fn layered_depth_m(&self) -> f64 {
        self.layers.iter().map(|l| l.thickness_m).sum()
    }

    /// All materials of the profile, layers first, then the half-space if any.
    pub(crate) fn materials(&self) -> impl Iterator<Item = Material> + '_ {
        let halfspace = match self.base {
            Base::Halfspace(h) => Some(h.material()),
            Base::Rigid => None,
        };
        self.layers.iter().map(Layer::material).chain(halfspace)
    }

    /// Smallest shear-wave velocity of all materials [m/s].
    pub fn min_shear_velocity_m_s(&self) -> f64 {
        self.materials()
            .map(|m| m.cs_m_s)
            .fold(f64::INFINITY, f64::min)
    }

    /// Largest compressional-wave velocity of all materials [m/s].
    pub fn max_compressional_velocity_m_s(&self) -> f64 {
        self.materials().map(|m| m.cp_m_s).fold(0.0, f64::max)
    }

    /// Smallest shear damping ratio `β_s` of all materials [-] (the surface-wave poles are
    /// damped by shear; see [`crate::soil::AxisymmetricKernel::min_damping_ratio`]).
    pub fn min_damping_ratio(&self) -> f64 {
        self.materials()
            .map(|m| m.beta_s)
            .fold(f64::INFINITY, f64::min)
    }

    /// Lower bound of the surface-wave phase velocities [m/s]: the smallest of
    /// `0.87 C_s` and the Rayleigh velocity `C_R` over all materials (the two differ only for
    /// negative Poisson's ratios, where `C_R/C_s < 0.874`).
    pub fn min_surface_wave_velocity_m_s(&self) -> f64 {
        self.materials()
            .map(|m| {
                let cr = super::dispersion::rayleigh_velocity_halfspace(m.cs_m_s, m.cp_m_s);
                cr.min(super::grid::RAYLEIGH_TO_SHEAR_VELOCITY_MIN * m.cs_m_s)
            })
            .fold(f64::INFINITY, f64::min)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every material takes the damping ratio; the rest of the profile is kept; out of range
    /// is the validation's error.
    #[test]
    fn uniform_damping_replaces_every_materials_ratio() {
        let soil = SoilProfile::report_table_4_7();
        let d = soil.with_uniform_damping(0.04).unwrap();
        for (a, b) in soil.layers().iter().zip(d.layers()) {
            assert_eq!((b.beta_s, b.beta_p), (0.04, 0.04));
            assert_eq!(
                (a.thickness_m, a.cs_m_s, a.cp_m_s),
                (b.thickness_m, b.cs_m_s, b.cp_m_s)
            );
        }
        assert!(matches!(d.base(), Base::Halfspace(h) if h.beta_s == 0.04 && h.beta_p == 0.04));
        assert!(soil.with_uniform_damping(0.5).is_err());
        let rigid = SoilProfile::report_layer_on_rigid_base()
            .with_uniform_damping(0.0)
            .unwrap();
        assert_eq!(rigid.base(), &Base::Rigid);
    }

    fn layer() -> Layer {
        Layer {
            thickness_m: 2.0,
            density_kg_m3: 1800.0,
            cs_m_s: 150.0,
            cp_m_s: 300.0,
            beta_s: 0.025,
            beta_p: 0.025,
        }
    }

    #[test]
    fn errors_name_the_layer_and_key() {
        let mut bad = layer();
        bad.cs_m_s = -5.0;
        let err = SoilProfile::new(vec![layer(), layer(), bad], Base::Rigid).unwrap_err();
        assert_eq!(
            err.to_string(),
            "soil.layers[2].cs_m_s = -5: must be finite and > 0"
        );

        let mut bad = layer();
        bad.beta_p = 0.5;
        let err = SoilProfile::new(vec![bad], Base::Rigid).unwrap_err();
        assert_eq!(
            err.to_string(),
            "soil.layers[0].beta_p = 0.5: must be in [0, 0.5)"
        );

        let mut bad = layer();
        bad.thickness_m = f64::NAN;
        assert!(matches!(
            SoilProfile::new(vec![bad], Base::Rigid),
            Err(SoilError::OutOfRange { ref key, .. }) if key == "soil.layers[0].thickness_m"
        ));
        assert_eq!(
            SoilProfile::new(vec![], Base::Rigid),
            Err(SoilError::RigidBaseWithoutLayers)
        );
    }

    #[test]
    fn poisson_ratio_bound_is_cp_over_cs_sqrt_four_thirds() {
        // ν → −1 exactly at C_p/C_s = sqrt(4/3): that value is rejected, just above accepted.
        let ratio = (4.0_f64 / 3.0).sqrt();
        let mut m = layer();
        m.cp_m_s = m.cs_m_s * ratio;
        assert!(matches!(
            SoilProfile::new(vec![m], Base::Rigid),
            Err(SoilError::PoissonRatio { .. })
        ));
        m.cp_m_s = m.cs_m_s * ratio * (1.0 + 1e-9);
        let profile = SoilProfile::new(vec![m], Base::Rigid).unwrap();
        // ν(C_p/C_s → sqrt(4/3)) → −1 (closed form above).
        assert!((profile.layers()[0].poisson_ratio() + 1.0).abs() < 1e-7);
        // C_p = 2 C_s gives ν = 1/3 exactly (table 4.7, layers 1–3).
        assert!((layer().poisson_ratio() - 1.0 / 3.0).abs() < 1e-15);
        // μ = ρ C_s² = 1800 · 150² = 40.5 MPa.
        assert_eq!(layer().shear_modulus_pa(), 40.5e6);
    }
}
