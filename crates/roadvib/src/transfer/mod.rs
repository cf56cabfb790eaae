//! Road–free-field transfer functions `h̃_zi(x, k_y, z, ω)` (report §2.3.3, eq. 2.33): the
//! soil displacement at a receiver for a unit vertical pulse on the road, from the interface
//! tractions of [`crate::interaction`] and the 2.5D Green's functions of [`crate::soil`].
//!
//! - [`site`]: [`site_transfer`], the entry point: the whole `(k_y, ω)` table of one site,
//!   and the wavenumber grid strategy; [`site_transfer_with_progress`] reports the frequencies
//!   done as it goes.
//! - `direct`: the default route, element integrals and receivers by direct sums over `k_x`
//!   ([`GreenRoute::DirectSum`]); the alternative samples [`crate::soil::green_2p5d()`] on cells
//!   ([`GreenRoute::FftCells`]), and each checks the other in the tests.
//! - `road_base`: the kernels of a road on the surface or resting below it (soil models 1
//!   and 2 of §4.6.1).
//! - [`table`]: [`TransferFunctions`], the tabulated result that owns its axes, its
//!   interpolation in `k_y` and the inverse transforms to `(x, y, ω)` and to time.

mod direct;
mod kernel_table;
mod road_base;
pub mod site;
pub mod table;

pub use site::{
    site_transfer, site_transfer_functions_with_progress, site_transfer_with_progress,
    transfer_with_kernels, transfer_with_kernels_with_progress, GreenRoute, Receiver,
    TransferError, TransferGridParams,
};
pub use table::{Component, TransferFunctions, TransferInfo, TransferWarning};
