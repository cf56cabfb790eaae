//! The kernels of a site, for a road on the surface or resting below it (soil model 2 of
//! report §4.6.1).
//!
//! A road on the surface (`base_depth_m = 0`) has one soil: the surface kernel serves the
//! boundary elements (the soil impedance) and the surface receivers, and a buried receiver
//! has the kernel from the surface to its depth.
//!
//! A road resting at `d = base_depth_m` replaces the soil above that depth, which the report
//! handles in two models (§4.6.1, figure 4.22): the soil impedance is that of the layers below
//! `d` as a half-space of their own (model 1, "the influence of the top layer is discarded");
//! the transfer functions carry the interface tractions, as loads at depth `d` of the full
//! profile, to the receivers on its surface or below (model 2, "the Green's functions for a
//! vertical impulse load at the interface between the layers 1 and 2"). So every receiver
//! depth, the surface included, gets the kernel of the full profile from `d` to that depth.

use super::site::TransferError;
use crate::road::RoadSection;
use crate::soil::{LayeredKernel, SoilProfile};

/// Relative tolerance on `base_depth_m` against a layer interface (the depths are sums of the
/// thicknesses written in the file).
const INTERFACE_TOLERANCE: f64 = 1e-9;

/// The kernels of one site: the impedance kernel and one receiver kernel per depth.
pub(crate) struct SiteKernels {
    /// Source and receiver at the road–soil interface of the soil below the road.
    pub impedance: LayeredKernel,
    /// `(receiver depth, kernel from the road's base to it)`: every depth > 0 for a road on
    /// the surface, every receiver depth (0 included) for a road resting below it.
    pub receivers: Vec<(f64, LayeredKernel)>,
}

/// The soil below `depth_m` of `soil`, as a profile of its own; `depth_m` must be 0 or the
/// depth of a layer interface.
pub(crate) fn soil_below(soil: &SoilProfile, depth_m: f64) -> Result<SoilProfile, TransferError> {
    if depth_m == 0.0 {
        return Ok(soil.clone());
    }
    let mut interfaces_m = Vec::with_capacity(soil.layers().len());
    let mut top_m = 0.0;
    for layer in soil.layers() {
        top_m += layer.thickness_m;
        interfaces_m.push(top_m);
    }
    let tolerance = INTERFACE_TOLERANCE * depth_m.max(1.0);
    match interfaces_m
        .iter()
        .position(|z| (z - depth_m).abs() <= tolerance)
    {
        Some(i) => Ok(SoilProfile::new(
            soil.layers()[i + 1..].to_vec(),
            *soil.base(),
        )?),
        None => Err(TransferError::BaseDepthNotAnInterface {
            base_depth_m: depth_m,
            interfaces_m,
        }),
    }
}

/// The kernels of `soil` for `road` (its [`RoadSection::base_depth_m`]) and receivers at
/// `depths_m` (any order, repeats allowed), module doc.
pub(crate) fn site_kernels(
    soil: &SoilProfile,
    road: &RoadSection,
    depths_m: &[f64],
) -> Result<SiteKernels, TransferError> {
    let base_m = road.base_depth_m;
    if let Some(&depth_m) = depths_m.iter().find(|&&d| base_m > 0.0 && d == base_m) {
        return Err(TransferError::ReceiverAtRoadBase { depth_m });
    }
    let impedance = LayeredKernel::new(&soil_below(soil, base_m)?, 0.0, 0.0)?;
    let mut depths: Vec<f64> = depths_m
        .iter()
        .copied()
        .filter(|&d| base_m > 0.0 || d > 0.0)
        .collect();
    depths.sort_by(f64::total_cmp);
    depths.dedup();
    let receivers = depths
        .iter()
        .map(|&d| LayeredKernel::new(soil, base_m, d).map(|k| (d, k)))
        .collect::<Result<_, _>>()?;
    Ok(SiteKernels {
        impedance,
        receivers,
    })
}
