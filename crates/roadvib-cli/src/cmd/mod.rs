//! One module per subcommand.

pub mod assess;
pub mod axle_loads;
pub mod cache;
pub mod compare;
pub mod measure;
pub mod road;
pub mod run;
pub mod site;
pub mod soil;
pub mod soil_damping;
pub mod soil_invert;
pub mod soil_sasw;
pub mod soil_scpt;
pub mod sweep;
pub mod vehicle;
pub mod vehicle_identify;
