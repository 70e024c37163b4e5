//! The commands: each a module with its clap arguments and its `run`. `main.rs` parses the
//! command line and dispatches here; a command prints its results (standard output) and
//! its warnings (standard error) and returns the exit status.

pub mod compare;
pub mod cycles;
pub mod keys;
pub mod play;
pub mod procedure;
pub mod sweep;
pub mod tui;
pub mod validate;

use crate::output::stdio::print;
use crate::stop::Stop;
use clap::Args;
use std::path::PathBuf;
use std::process::ExitCode;

/// Why a command failed.
pub enum Fail {
    Msg(String),
    /// Standard output could not be written.
    Stdout(std::io::Error),
}

impl From<String> for Fail {
    fn from(m: String) -> Fail {
        Fail::Msg(m)
    }
}

/// Print to standard output; a failure ends the command.
pub fn out(text: &str) -> Result<(), Fail> {
    print(text).map_err(Fail::Stdout)
}

/// The status of a run a signal stopped, or success.
pub fn status(stop: &Stop) -> ExitCode {
    if stop.requested() {
        ExitCode::from(stop.exit_code())
    } else {
        ExitCode::SUCCESS
    }
}

/// The folder `--cycle NAME` looks in besides the shipped cycles.
pub fn cycles_dir() -> PathBuf {
    PathBuf::from("cycles")
}

/// A count flag's value (`--repeat`, `--jobs`): a whole number; a negative one is said as
/// such (clap took `-1` for a flag: "unexpected argument '-1'"; userpass15 #7). Zero passes,
/// for the flag's own check to say what it needs.
pub fn count(s: &str) -> Result<usize, String> {
    match s.trim().parse::<usize>() {
        Ok(n) => Ok(n),
        Err(_) if s.trim().parse::<i128>().is_ok() => {
            Err("is negative: give a whole number of at least 1".into())
        }
        Err(_) => Err("not a whole number".into()),
    }
}

/// Worker threads: `jobs`, or every core.
pub fn threads(jobs: Option<usize>) -> usize {
    jobs.unwrap_or_else(|| {
        std::thread::available_parallelism()
            .map(|n| n.get())
            .unwrap_or(1)
    })
}

/// What compare and the workbench drive and with what: the cycle, the configuration, the
/// climate and weather (play and sweep name their cycles their own way).
#[derive(Args)]
pub struct RunArgs {
    /// Cycle name or path.
    #[arg(long, default_value = "lap")]
    pub cycle: String,
    #[command(flatten)]
    pub cfg: ConfigArgs,
    #[command(flatten)]
    pub weather: WeatherArgs,
}

impl RunArgs {
    /// The cycle, the configuration with the weather flags as `--set`s after the user's,
    /// and the climate named.
    pub fn resolve(self) -> (String, ConfigArgs, Option<String>) {
        let mut cfg = self.cfg;
        cfg.sets.extend(self.weather.sets());
        (self.cycle, cfg, self.weather.climate)
    }
}

/// The configuration every run takes.
#[derive(Args)]
pub struct ConfigArgs {
    /// Config file(s) overriding the defaults; later ones win.
    #[arg(long)]
    pub config: Vec<PathBuf>,
    /// Override one key, e.g. `--set ambient.t_c=35`; repeatable, the last wins; applied after
    /// the --config files. `cabin keys` lists every key with its unit, range and default.
    /// (Each command's help replaces this with where its own settings come in:
    /// `cabin::cli::set_help`.)
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub sets: Vec<String>,
}

/// Where and when: a named climate (before the `--set`s), a weather file along the run (sets
/// `weather.file` and `weather.start`, after the `--set`s).
#[derive(Args)]
pub struct WeatherArgs {
    /// A climate preset from `[climates]` (`cabin keys climates` lists them, e.g.
    /// `minneapolis_january`): its air and sun over the config files, under the `--set`s.
    #[arg(long, value_name = "NAME")]
    pub climate: Option<String>,
    /// Weather file (EnergyPlus EPW or NREL TMY3 CSV): the outdoor air, wind and sun follow it.
    #[arg(long, value_name = "FILE")]
    pub weather: Option<String>,
    /// Where the run starts in the file's year, local standard time (default 07-21T14:00).
    #[arg(long, value_name = "MM-DDTHH:MM", value_parser = start_time)]
    pub start: Option<String>,
}

/// `--start`'s text, checked as the start time it names: its error names `--start`, not the
/// `--set weather.start=` it becomes (userpass15 #10).
fn start_time(s: &str) -> Result<String, String> {
    crate::weather::Start::parse(s).map(|_| s.to_string())
}

impl WeatherArgs {
    /// The flags as `--set`s (TOML strings, so no path is read as a number).
    pub fn sets(&self) -> Vec<String> {
        let q = |s: &str| toml::Value::String(s.to_string()).to_string();
        let mut v = Vec::new();
        if let Some(f) = &self.weather {
            v.push(format!("weather.file={}", q(f)));
        }
        if let Some(s) = &self.start {
            v.push(format!("weather.start={}", q(s)));
        }
        v
    }
}
