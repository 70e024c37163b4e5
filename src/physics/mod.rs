//! The pure model: plain data and functions, no I/O, clock, terminal or Rerun.
//! One module per part; `model` couples them into one fixed-step state update.

pub mod cabin;
pub mod control;
pub mod convection;
pub mod economy;
pub mod hvac;
pub mod hx;
pub mod model;
pub mod occupants;
pub mod powertrain;
pub mod psychro;
pub mod sun;
pub mod surface;
pub mod vehicle;
pub mod ventilation;
pub mod warm_pow;
