//! `cabin tui` (and `cabin` alone): the interactive workbench.

use super::{Fail, RunArgs, cycles_dir, status};
use crate::stop::Stop;
use crate::tui::TuiOptions;
use clap::Args;
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Args)]
pub struct TuiArgs {
    #[command(flatten)]
    run: RunArgs,
    /// Record the session's settings changes as a `play --script` file.
    #[arg(long)]
    record: Option<PathBuf>,
    /// Stream the trace as CSV, as `play --out` does.
    #[arg(long)]
    out: Option<PathBuf>,
    /// CSV rows per simulated second.
    #[arg(long, default_value_t = 1.0, allow_negative_numbers = true)]
    rate: f64,
    /// Mirror to Rerun: save[=FILE.rrd], serve[=ADDR], connect[=URL], spawn or off.
    #[arg(long, value_name = "MODE")]
    rerun: Option<String>,
}

/// The workbench on the lap with the defaults (`cabin` with no command).
pub fn run_default() -> Result<ExitCode, Fail> {
    let opts = TuiOptions {
        cycle: "lap".into(),
        rate_hz: 1.0,
        cycles_dir: cycles_dir(),
        ..Default::default()
    };
    // Headless until the terminal is the workbench's (`tui::run`): a signal while it
    // reads an input that blocks (a FIFO nobody writes) ends it, as it ends `play`.
    let stop = Stop::headless();
    crate::tui::run(&opts, &stop)?;
    Ok(status(&stop))
}

pub fn run(a: TuiArgs) -> Result<ExitCode, Fail> {
    let (cycle, cfg, climate) = a.run.resolve();
    let opts = TuiOptions {
        cycle,
        configs: cfg.config,
        climate,
        sets: cfg.sets,
        record: a.record,
        out: a.out,
        rate_hz: a.rate,
        cycles_dir: cycles_dir(),
        rerun: a.rerun,
    };
    // Headless until the terminal is the workbench's (`tui::run`): a signal while it
    // reads an input that blocks (a FIFO nobody writes) ends it, as it ends `play`.
    let stop = Stop::headless();
    crate::tui::run(&opts, &stop)?;
    Ok(status(&stop))
}
