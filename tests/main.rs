//! The integration suites, as modules of one test binary: each `tests/*.rs` file used to be
//! its own binary, and each linked the whole Rerun SDK (issue 16: nine links → three).

mod common;

mod cli;
mod comfort;
mod compare;
mod control;
mod extremes;
mod faults;
mod fuzz_seeds;
mod golden;
mod hardening;
mod hvac;
mod inert;
mod keys;
mod physics;
mod procedure;
mod props;
mod readers_props;
#[cfg(feature = "rerun")]
mod rerun;
mod routes;
mod stops;
mod sweep;
mod tmux;
mod tui;
mod validate;
mod weather;
