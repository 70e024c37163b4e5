//! `cabin play`: a drive cycle headless (or a recorded session's runs).

use super::{ConfigArgs, Fail, WeatherArgs, cycles_dir, out};
use crate::output::stdio::warn;
use crate::play;
use crate::run::RunOptions;
use crate::stop::Stop;
use clap::Args;
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Args)]
pub struct PlayArgs {
    /// Cycle name (`cabin cycles` lists them) or a path to a CSV/EPA text/track file
    /// (default: lap, or the cycles a recorded --script names).
    #[arg(long)]
    cycle: Option<String>,
    #[command(flatten)]
    cfg: ConfigArgs,
    #[command(flatten)]
    weather: WeatherArgs,
    /// TOML timeline of settings changes at simulated times, or a workbench recording
    /// (`tui --record`, `w`), which replays its whole session on its own: its cycles,
    /// config files, climate and --sets, each restart and cycle change.
    #[arg(long)]
    script: Option<PathBuf>,
    /// Write the trace as CSV (streamed); a session's later runs beside it (t-2.csv, …).
    #[arg(long)]
    out: Option<PathBuf>,
    /// Write the summary as JSON.
    #[arg(long)]
    summary: Option<PathBuf>,
    /// CSV rows per simulated second (default 1, or a recording's).
    #[arg(long, allow_negative_numbers = true)]
    rate: Option<f64>,
    /// Drive the cycle this many times back to back.
    #[arg(long, default_value_t = 1, value_parser = super::count, allow_negative_numbers = true)]
    repeat: usize,
    /// Pace the run: simulated seconds per wall second (1 = real time).
    #[arg(long, allow_negative_numbers = true)]
    pace: Option<f64>,
    /// No progress bar and no table.
    #[arg(long, short)]
    quiet: bool,
    /// Mirror to Rerun: save[=FILE.rrd], serve[=ADDR], connect[=URL], spawn or off.
    #[arg(long, value_name = "MODE")]
    rerun: Option<String>,
}

pub fn run(a: PlayArgs) -> Result<ExitCode, Fail> {
    let mut cfg = a.cfg;
    cfg.sets.extend(a.weather.sets());
    // A signal ends the run cleanly: the CSV so far is flushed and the summary written,
    // marked as interrupted.
    let stop = Stop::headless();
    let mut opts = RunOptions {
        cycle: a.cycle.clone().unwrap_or_else(|| "lap".into()),
        configs: cfg.config,
        climate: a.weather.climate,
        sets: cfg.sets,
        script: a.script,
        out: a.out,
        summary: a.summary,
        rate_hz: a.rate.unwrap_or(1.0),
        repeat: a.repeat,
        pace: a.pace,
        progress: !a.quiet,
        cycles_dir: cycles_dir(),
        rerun: a.rerun,
        ..Default::default()
    };
    // Read once: the plan and each run consult the script (a pipe gives its text once).
    if let Some(p) = &opts.script {
        opts.script_text = Some(crate::script::Script::read(p)?.into());
    }
    let plan = play::replay_plan(&opts, a.cycle.as_deref(), a.rate)?;
    for run in &plan {
        if !run.heading.is_empty() {
            warn(&run.heading);
        }
        let r = play::run(&run.opts, stop.flag())?;
        if r.interrupted {
            warn(&format!(
                "stopped by {} at {:.1} s; the outputs cover the part that ran",
                stop.describe(),
                r.summary.duration_s
            ));
        }
        if !a.quiet {
            out(&crate::output::summary::table_in(
                &r.summary,
                Some(&r.conditions),
            ))?;
        }
        if r.interrupted {
            return Ok(ExitCode::from(stop.exit_code()));
        }
    }
    Ok(ExitCode::SUCCESS)
}
