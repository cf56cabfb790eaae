//! Knowing the soil (report §4.4.2–4.4.3, §3.5.7, §5): the inversion of an experimental
//! dispersion curve for a layered profile, with the ensemble of profiles that fit as well,
//! their `V_s`-depth envelope, `V_s30`, and the models as roadvib `[soil]` tables.
//!
//! Where it sits: beside [`crate::soil`], whose profiles it estimates, with
//! [`crate::soil::rayleigh_modes`] (modes found by counting, so that no mode is skipped or
//! swapped) as the forward model.
//!
//! - [`curve`]: experimental dispersion curves (CSV, geopsy `gpdc` text).
//! - [`effective`]: the apparent phase velocity of a two-receiver test, all modes summed.
//! - [`bounds`], [`invert`](mod@invert): the parameter space and the inversion by differential
//!   evolution, with the accepted ensemble.
//! - [`profile`]: `V_s(z)`, `V_s30`, ensemble envelopes, models as `[soil]` TOML.
//! - [`outputs`]: the tables and the summary `roadvib soil invert` writes.
//! - [`sasw`]: the experimental dispersion curve from impact records at receiver pairs.
//! - [`scpt`]: interval velocities of a seismic cone penetration test, Poisson's ratio, a
//!   layered model.
//! - [`damping`]: the material damping ratio from the attenuation of an impact's waves along a
//!   line of receivers, against the layered model's own Green's functions.
//!
//! The commands are `roadvib soil sasw|invert|scpt|damping`; predictions over the ensemble a
//! soil estimate gives are [`crate::prediction::predict_soil_ensemble`].
//!
//! Units are SI; velocities in m/s, depths positive down from the surface.

pub mod bounds;
mod config_files;
pub mod curve;
pub mod damping;
pub mod effective;
pub mod error;
pub mod invert;
pub mod outputs;
pub mod profile;
pub mod sasw;
pub mod scpt;

pub use curve::{DispersionCurve, DispersionPoint};
pub use error::SiteIdError;
pub use invert::{invert, Forward, Inversion, InversionOptions};
