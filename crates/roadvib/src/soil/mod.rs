//! The horizontally layered visco-elastic half-space (report §2.3, §4.4.3): Green's functions
//! in the frequency–wavenumber domain and the spatial forms built from them.
//!
//! - [`layer`]: the profile (layers on a half-space or a rigid base), validated;
//!   [`raw`]: its `[soil]` input table; presets of the report in `presets`.
//! - [`stiffness`]: the exact stiffness matrices of the layers [Kausel & Roësset 1981] and
//!   [`LayeredKernel`], the `(k_r, ω)` kernel of [`kernel`] for any source and receiver depth,
//!   with [`LayeredKernel::plane_wave_response`] for horizontal loads too (P-SV and SH).
//! - [`dispersion`]: the Rayleigh velocity of a half-space and the Rayleigh dispersion curves
//!   of a layered profile from the same stiffness matrices.
//! - [`rayleigh_modes`]: the same modes found by counting them (Wittrick–Williams), a root
//!   search that cannot skip or swap modes.
//! - [`halfspace`]: the closed-form surface kernel of a homogeneous half-space (reference).
//! - [`grid`]: wavenumber quadrature grids and the static asymptote of the kernel.
//! - [`green`]: axisymmetric Green's functions `u_z(r, ω)`, `u_r(r, ω)`.
//! - [`green_2p5d`](mod@green_2p5d): the 2.5D Green's functions `ũ_zi(x, k_y, ω)` of eqs. (2.32)–(2.33).
//! - [`uncertainty`]: the soil as an ensemble of profiles, read or drawn from distributions.

mod block;
pub mod dispersion;
pub mod error;
pub mod green;
pub mod green_2p5d;
pub mod grid;
pub mod halfspace;
pub mod kernel;
pub mod layer;
#[cfg(test)]
mod pekeris;
mod presets;
pub mod raw;
pub mod rayleigh_modes;
pub mod reference;
mod roots;
pub mod stiffness;
pub mod tabulated;
pub mod uncertainty;

pub use dispersion::{
    fundamental_rayleigh_dispersion, rayleigh_dispersion, rayleigh_velocity_halfspace, Dispersion,
    DispersionOptions,
};
pub use error::SoilError;
pub use green::{
    axisymmetric_green, axisymmetric_green_complex, AxisymmetricGreen, GreenError, GreenInfo,
    GreenWarning,
};
pub use green_2p5d::{cartesian_direction_factors, green_2p5d, Green2p5d, Green2p5dParams};
pub use grid::WavenumberGridParams;
pub use halfspace::{HalfspaceError, HomogeneousHalfspace};
pub use kernel::{AxisymmetricKernel, VerticalLoadKernel};
pub use layer::{Base, Halfspace, Layer, SoilProfile};
pub use raw::RawSoil;
pub use rayleigh_modes::RayleighModes;
pub use stiffness::{LayeredKernel, PlaneWaveResponse};
pub use tabulated::{TabulatedKernel, TabulationParams};
