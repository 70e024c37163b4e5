//! cabin: a vehicle cabin heat-balance and moist-air HVAC workbench.
//!
//! Data flows one way: cycle + config → [`engine::Engine`] → [`engine::Signals`] → consumers
//! (CSV, summary, the TUI, the Rerun [`mirror`]). The model in [`physics`] is pure.

pub mod check;
pub mod cli;
pub mod cmd;
pub mod config;
pub mod cycle;
pub mod engine;
pub mod inert;
pub mod mirror;
pub mod output;
pub mod physics;
pub mod play;
pub mod procedure;
pub mod report;
pub mod run;
pub mod schema;
pub mod script;
pub mod settings;
pub mod stop;
pub mod tui;
pub mod validate;
pub mod weather;
