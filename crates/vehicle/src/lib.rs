//! The yawlab plant: a four-wheel vehicle on Magic Formula tires.
//!
//! - [`Vehicle`]: parameters, tires and the equations of motion ([`plant`] documents them);
//!   [`Vehicle::step`] advances a [`VehicleState`] by a fixed step (RK4) with a
//!   [`VehicleInput`] on a [`Road`], allocating nothing; [`Vehicle::step_batch`] steps many.
//! - [`VehicleParams`]: the parameters, read from TOML ([`load_vehicle`], presets
//!   `seed_car`, `sedan` and `ev_awd`), validated with errors naming the key.
//! - [`bicycle::SingleTrack`]: the linear single-track model derived from the same
//!   parameters, for references and prediction (steady-state yaw rate, understeer gradient,
//!   continuous and discrete state-space matrices).
//!
//! Axes ISO 8855 (x forward, y left, z up), SI units, angles in radians, f64 state.
#![warn(missing_docs)]
// VehicleError carries file, key and value; it is only built while loading parameters.
#![allow(clippy::result_large_err)]

pub mod bicycle;
mod corner;
mod error;
mod input;
mod output;
mod params;
pub mod plant;
mod preset;
mod road;
mod state;
mod validate;

pub use corner::{mirror_wheels, Corner, FL, FR, RL, RR};
pub use error::VehicleError;
pub use input::VehicleInput;
pub use output::{VehicleOutputs, WheelOutputs};
pub use params::{
    AeroParams, BrakeParams, DrivenAxles, GeometryParams, MassParams, PowertrainKind,
    PowertrainParams, SlipDynamicsParam, SteeringParams, SuspensionParams, TireParams,
    VehicleParams, WheelParams,
};
pub use plant::{
    Vehicle, DEFAULT_STEP_S, GRAVITY_MPS2, LOAD_TRANSFER_LAG_S, LOW_SPEED_DAMPING_RATIO,
};
pub use preset::{
    load_vehicle, load_vehicle_files, load_vehicle_parts, preset_names, preset_toml,
    shipped_tire_names, shipped_tire_text, vehicle_params_from_toml, VehicleFiles,
};
pub use road::{Friction, FrictionPatch, Road};
pub use state::{VehicleState, STATE_LEN};
