//! The crate's error: every module's error converts into [`Error`] (`?` works across
//! stages), and its message is the module's, which names the file, key or parameter and the
//! value at fault and what is allowed.

use crate::assess::AssessError;
use crate::empirical::EmpiricalError;
use crate::fourier::filter::FilterError;
use crate::fourier::FourierError;
use crate::interaction::InteractionError;
use crate::moving_load::MovingLoadError;
use crate::prediction::{PredictionError, SoilEnsembleError};
use crate::profile::ProfileError;
use crate::response::ResponseError;
use crate::road::raw::RawRoadError;
use crate::road::RoadError;
use crate::scenario::{ReceiverError, ScenarioError};
use crate::site_id::SiteIdError;
use crate::soil::{GreenError, HalfspaceError, SoilError};
use crate::stochastic::StochasticError;
use crate::sweep::{LimitError, SweepError};
use crate::transfer::TransferError;
use crate::vehicle::VehicleError;

/// Any error of the library.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A scenario file (its tables, keys and values).
    #[error(transparent)]
    Scenario(#[from] ScenarioError),
    /// The receivers of a scenario.
    #[error(transparent)]
    Receivers(#[from] ReceiverError),
    /// The end-to-end prediction.
    #[error(transparent)]
    Prediction(#[from] PredictionError),
    /// Transforms and grids.
    #[error(transparent)]
    Fourier(#[from] FourierError),
    /// Filters.
    #[error(transparent)]
    Filter(#[from] FilterError),
    /// Road profiles.
    #[error(transparent)]
    Profile(#[from] ProfileError),
    /// Vehicle models and axle loads.
    #[error(transparent)]
    Vehicle(#[from] VehicleError),
    /// Soil profiles and kernels.
    #[error(transparent)]
    Soil(#[from] SoilError),
    /// A homogeneous half-space's parameters.
    #[error(transparent)]
    Halfspace(#[from] HalfspaceError),
    /// Green's functions of the soil.
    #[error(transparent)]
    Green(#[from] GreenError),
    /// Road sections.
    #[error(transparent)]
    Road(#[from] RoadError),
    /// The `[road]` table.
    #[error(transparent)]
    RawRoad(#[from] RawRoadError),
    /// Road–soil interaction.
    #[error(transparent)]
    Interaction(#[from] InteractionError),
    /// Transfer functions.
    #[error(transparent)]
    Transfer(#[from] TransferError),
    /// The moving-load synthesis.
    #[error(transparent)]
    MovingLoad(#[from] MovingLoadError),
    /// Post-processing.
    #[error(transparent)]
    Response(#[from] ResponseError),
    /// The stochastic prediction.
    #[error(transparent)]
    Stochastic(#[from] StochasticError),
    /// The empirical formula.
    #[error(transparent)]
    Empirical(#[from] EmpiricalError),
    /// A parameter sweep that cannot be set up.
    #[error(transparent)]
    Sweep(#[from] SweepError),
    /// A limit analysis of a sweep.
    #[error(transparent)]
    Limit(#[from] LimitError),
    /// Soil identification.
    #[error(transparent)]
    SiteId(#[from] SiteIdError),
    /// The assessment against the standards.
    #[error(transparent)]
    Assess(#[from] AssessError),
    /// The prediction over the soil's uncertainty.
    #[error(transparent)]
    SoilEnsemble(#[from] SoilEnsembleError),
}
