//! The `cabin` command line.

use cabin::output::stdio::{print, warn};
use cabin::play::{self, PlayOptions};
use cabin::stop::Stop;
use cabin::tui::TuiOptions;
use clap::{Args, Parser, Subcommand};
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Parser)]
#[command(
    name = "cabin",
    version,
    about = "Cabin heat-balance and moist-air HVAC workbench"
)]
struct Cli {
    #[command(subcommand)]
    cmd: Option<Cmd>,
}

/// The configuration every run takes.
#[derive(Args)]
struct ConfigArgs {
    /// Config file(s) overriding the defaults; later ones win.
    #[arg(long)]
    config: Vec<PathBuf>,
    /// Override one key, e.g. `--set ambient.t_c=35`; repeatable, the last wins; applied after
    /// the --config files. `cabin keys` lists every key with its unit, range and default.
    /// (Each command's help replaces this with where its own settings come in:
    /// `cabin::cli::set_help`.)
    #[arg(long = "set", value_name = "KEY=VALUE")]
    sets: Vec<String>,
}

/// Where and when: a named climate (before the `--set`s), a weather file along the run (sets
/// `weather.file` and `weather.start`, after the `--set`s).
#[derive(Args)]
struct WeatherArgs {
    /// A climate preset from `[climates]` (`cabin keys climates` lists them, e.g.
    /// `minneapolis_january`): its air and sun over the config files, under the `--set`s.
    #[arg(long, value_name = "NAME")]
    climate: Option<String>,
    /// Weather file (EnergyPlus EPW or NREL TMY3 CSV): the outdoor air, wind and sun follow it.
    #[arg(long, value_name = "FILE")]
    weather: Option<String>,
    /// Where the run starts in the file's year, local standard time (default 07-21T14:00).
    #[arg(long, value_name = "MM-DDTHH:MM")]
    start: Option<String>,
}

impl WeatherArgs {
    /// The flags as `--set`s (TOML strings, so no path is read as a number).
    fn sets(&self) -> Vec<String> {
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

#[derive(Subcommand)]
enum Cmd {
    /// The interactive workbench (also what `cabin` alone opens, on the lap).
    #[command(
        after_help = cabin::tui::keymap::cli_help(),
        mut_arg("sets", |a| a.help(cabin::cli::set_help::TUI))
    )]
    Tui {
        /// Cycle name or path.
        #[arg(long, default_value = "lap")]
        cycle: String,
        #[command(flatten)]
        cfg: ConfigArgs,
        #[command(flatten)]
        weather: WeatherArgs,
        /// Record the session's settings changes as a `play --script` file.
        #[arg(long)]
        record: Option<PathBuf>,
        /// Stream the trace as CSV, as `play --out` does.
        #[arg(long)]
        out: Option<PathBuf>,
        /// CSV rows per simulated second.
        #[arg(long, default_value_t = 1.0)]
        rate: f64,
        /// Mirror to Rerun: save[=FILE.rrd], serve[=ADDR], connect[=URL], spawn or off.
        #[arg(long, value_name = "MODE")]
        rerun: Option<String>,
    },
    /// Run a drive cycle headless: CSV trace, JSON summary, table on stdout.
    #[command(mut_arg("sets", |a| a.help(cabin::cli::set_help::PLAY)))]
    Play {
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
        #[arg(long)]
        rate: Option<f64>,
        /// Drive the cycle this many times back to back.
        #[arg(long, default_value_t = 1)]
        repeat: usize,
        /// Pace the run: simulated seconds per wall second (1 = real time).
        #[arg(long)]
        pace: Option<f64>,
        /// No progress bar and no table.
        #[arg(long, short)]
        quiet: bool,
        /// Mirror to Rerun: save[=FILE.rrd], serve[=ADDR], connect[=URL], spawn or off.
        #[arg(long, value_name = "MODE")]
        rerun: Option<String>,
    },
    /// An EPA air-conditioning test, AC on against AC off: `sc03` (40 CFR 86.160) or `ac17`
    /// (40 CFR 1066.845); prints the AC's fuel or range penalty (docs/cli.md).
    #[command(mut_arg("sets", |a| a.help(cabin::cli::set_help::PROCEDURE)))]
    Procedure {
        /// `sc03` or `ac17`.
        name: String,
        #[command(flatten)]
        cfg: ConfigArgs,
        /// Write the report as JSON.
        #[arg(long)]
        json: Option<PathBuf>,
    },
    /// Run variants of one cycle side by side and show what differs (table, traces, figures).
    #[command(mut_arg("sets", |a| a.help(cabin::cli::set_help::COMPARE)))]
    Compare {
        /// Cycle name or path.
        #[arg(long, default_value = "lap")]
        cycle: String,
        #[command(flatten)]
        cfg: ConfigArgs,
        #[command(flatten)]
        weather: WeatherArgs,
        /// Variant A: `KEY=VALUE,KEY=VALUE…` (empty: the defaults).
        #[arg(long, value_name = "KEY=VALUE,...")]
        a: Option<String>,
        /// Variant B.
        #[arg(long, value_name = "KEY=VALUE,...")]
        b: Option<String>,
        /// More variants: `NAME:KEY=VALUE,…` (repeatable).
        #[arg(long = "variant", value_name = "NAME:KEY=VALUE,...")]
        variants: Vec<String>,
        /// Times for the cabin temperature and RH rows, s (default: quarter points).
        #[arg(long, value_delimiter = ',')]
        at: Vec<f64>,
        /// Drive the cycle this many times back to back.
        #[arg(long, default_value_t = 1)]
        repeat: usize,
        /// Write per-variant CSVs, summary.json, SVG and PNG figures and report.html here.
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// Run a grid — cycles × climates × settings — on all cores, one CSV row per run.
    #[command(
        args_conflicts_with_subcommands = true,
        subcommand_negates_reqs = true,
        mut_arg("sets", |a| a.help(cabin::cli::set_help::SWEEP))
    )]
    Sweep {
        #[command(subcommand)]
        merge: Option<SweepCmd>,
        /// Cycles (comma-separated or repeated).
        #[arg(long, value_delimiter = ',', required = true)]
        cycle: Vec<String>,
        /// Climate presets from `[climates]` (comma-separated or repeated).
        #[arg(long, value_delimiter = ',')]
        climate: Vec<String>,
        /// Weather files (comma-separated or repeated): a grid dimension `weather.file`.
        #[arg(long, value_delimiter = ',', value_name = "FILE")]
        weather: Vec<String>,
        /// Starts in the weather year (comma-separated or repeated): a grid dimension
        /// `weather.start`.
        #[arg(long, value_delimiter = ',', value_name = "MM-DDTHH:MM")]
        start: Vec<String>,
        /// Days to start on, at each of --at: MM-DD, or MM-DD..MM-DD for every day of a
        /// range (across the year's end if it ends earlier), MM-DD..MM-DD/N for every Nth.
        #[arg(long, value_delimiter = ',', value_name = "MM-DD..MM-DD")]
        days: Vec<String>,
        /// Clock times for each of --days, e.g. `08:00,17:00` (a commute).
        #[arg(long, value_delimiter = ',', value_name = "HH:MM")]
        at: Vec<String>,
        /// A grid dimension `KEY=V1,V2,...` (repeatable).
        #[arg(long = "grid", value_name = "KEY=V1,V2,...")]
        grid: Vec<String>,
        #[command(flatten)]
        cfg: ConfigArgs,
        /// Worker threads (default: every core).
        #[arg(long)]
        jobs: Option<usize>,
        /// The CSV of runs (default: standard output), or `x.parquet`: Parquet, written when
        /// the sweep is complete from its CSV journal `x.parquet.csv`. Rows are appended as
        /// runs finish; a rerun into the same file skips the runs already in it (resume).
        #[arg(long)]
        out: Option<PathBuf>,
        /// Run only slice I of N (I from 0: `$SLURM_ARRAY_TASK_ID/$SLURM_ARRAY_TASK_COUNT`
        /// with `--array=0-(N-1)`, or `$JOB_COMPLETION_INDEX/N`); `cabin sweep merge` joins
        /// the slices.
        #[arg(long, value_name = "I/N", default_value = "0/1")]
        shard: cabin::report::shard::Shard,
        /// No progress line.
        #[arg(long, short)]
        quiet: bool,
    },
    /// Run the validation cases of docs/validation.md: model against published values, with
    /// the band and pass/fail; exits 1 when any check fails or cannot run. No --set: each
    /// case fixes its own settings (docs/validation.md lists them).
    Validate {
        /// Only the cases whose id contains this (e.g. `ev_`, `thesis`).
        #[arg(long)]
        only: Option<String>,
        /// Worker threads for the many-run cases (default: every core).
        #[arg(long)]
        jobs: Option<usize>,
        /// One line per check, the published figure beside the model's (about 135 columns;
        /// the default fits 80, the published figure under each row).
        #[arg(long)]
        wide: bool,
    },
    /// Every settable key with its unit, allowed range and default; the climates and the
    /// procedures.
    Keys {
        /// Only the keys starting with this (e.g. `hvac`, `ambient.t`).
        prefix: Option<String>,
    },
    /// List the available drive cycles with their statistics.
    Cycles {
        /// Print a JSON array instead of a table.
        #[arg(long)]
        json: bool,
    },
}

#[derive(Subcommand)]
enum SweepCmd {
    /// Join shard files into one (rows in grid order), checking every run of the grid is
    /// there exactly once.
    Merge {
        /// The shards' CSV (or Parquet: their journals are read) files.
        #[arg(required = true)]
        files: Vec<PathBuf>,
        /// The joined CSV, or `x.parquet` (with its journal `x.parquet.csv`).
        #[arg(long, required = true)]
        out: PathBuf,
    },
    /// A summary figure (SVG) of a sweep's CSV: a quantity against a numeric grid dimension,
    /// one line per cycle and climate (or the columns given), each point the mean of its runs.
    Plot {
        /// The sweep's (or the merged) CSV, or Parquet (its journal is read).
        file: PathBuf,
        /// The x axis: a numeric column, e.g. a grid dimension `ambient.t_c`, or `month` (of
        /// `weather.start`: with `--by weather.file`, HVAC energy by month and city).
        #[arg(long)]
        x: String,
        /// The y axis: a column or a sum `a+b` (default: the HVAC's energy).
        #[arg(long, default_value = cabin::report::sweep_plot::HVAC_ENERGY)]
        y: String,
        /// Columns whose values make the lines.
        #[arg(long, value_delimiter = ',', default_value = "cycle,climate")]
        by: Vec<String>,
        /// The SVG to write.
        #[arg(long, required = true)]
        out: PathBuf,
    },
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    match run(cli) {
        Ok(code) => code,
        Err(Fail::Msg(e)) => {
            warn(&format!("error: {e}"));
            ExitCode::from(2)
        }
        Err(Fail::Stdout(e)) if e.kind() == std::io::ErrorKind::BrokenPipe => {
            // The reader went away (`| head`): nothing to say, and no one to say it to; the
            // status is the one a process killed by SIGPIPE has.
            ExitCode::from(141)
        }
        Err(Fail::Stdout(e)) => {
            warn(&format!("error: standard output: {e}"));
            ExitCode::from(2)
        }
    }
}

/// Why a command failed.
enum Fail {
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
fn out(text: &str) -> Result<(), Fail> {
    print(text).map_err(Fail::Stdout)
}

/// The status of a run a signal stopped, or success.
fn status(stop: &Stop) -> ExitCode {
    if stop.requested() {
        ExitCode::from(stop.exit_code())
    } else {
        ExitCode::SUCCESS
    }
}

fn run(cli: Cli) -> Result<ExitCode, Fail> {
    let cycles_dir = PathBuf::from("cycles");
    match cli.cmd {
        None => {
            let opts = TuiOptions {
                cycle: "lap".into(),
                rate_hz: 1.0,
                cycles_dir,
                ..Default::default()
            };
            let stop = Stop::on_signals();
            cabin::tui::run(&opts, &stop)?;
            Ok(status(&stop))
        }
        Some(Cmd::Tui {
            cycle,
            mut cfg,
            weather,
            record,
            out,
            rate,
            rerun,
        }) => {
            cfg.sets.extend(weather.sets());
            let opts = TuiOptions {
                cycle,
                configs: cfg.config,
                climate: weather.climate,
                sets: cfg.sets,
                record,
                out,
                rate_hz: rate,
                cycles_dir,
                rerun,
            };
            let stop = Stop::on_signals();
            cabin::tui::run(&opts, &stop)?;
            Ok(status(&stop))
        }
        Some(Cmd::Procedure { name, cfg, json }) => {
            if let Some(path) = &json {
                // The report never replaces one of the files the procedure reads.
                let c = cabin::play::build_config(&cfg.config, &cfg.sets)?;
                let read = cabin::play::read_files(&c, "", &cycles_dir);
                let inputs: Vec<(&str, &std::path::Path)> = cfg
                    .config
                    .iter()
                    .map(|p| ("--config", p.as_path()))
                    .chain(read.iter().map(|(f, p)| (*f, p.as_path())))
                    .collect();
                cabin::output::paths::check(&inputs, &[("--json", path.as_path())])?;
            }
            let r = cabin::procedure::run_procedure(&name, &cfg.config, &cfg.sets)?;
            if let Some(path) = json {
                let text = serde_json::to_string_pretty(&r).map_err(|e| e.to_string())?;
                std::fs::write(&path, text + "\n")
                    .map_err(|e| format!("{}: {e}", path.display()))?;
            }
            out(&cabin::procedure::table(&r))?;
            Ok(ExitCode::SUCCESS)
        }
        Some(Cmd::Compare {
            cycle,
            mut cfg,
            weather,
            a,
            b,
            variants,
            at,
            repeat,
            out: dir,
        }) => {
            use cabin::report::compare::{self, CompareOptions, Variant};
            cfg.sets.extend(weather.sets());
            if let Some(name) = &weather.climate {
                // The preset under the --sets (and so under each variant's own settings).
                let mut sets = play::climate_sets(&cfg.config, &cfg.sets, name)?;
                sets.append(&mut cfg.sets);
                cfg.sets = sets;
            }
            let mut vs = Vec::new();
            if a.is_some() || b.is_some() {
                vs.push(Variant::parse("A", a.as_deref().unwrap_or(""))?);
                vs.push(Variant::parse("B", b.as_deref().unwrap_or(""))?);
            }
            for v in &variants {
                vs.push(Variant::parse_named(v)?);
            }
            let opts = CompareOptions {
                cycle,
                configs: cfg.config,
                sets: cfg.sets,
                variants: vs,
                at_s: at,
                out: dir.clone(),
                cycles_dir,
                repeat,
            };
            let stop = Stop::on_signals();
            let res = compare::run_until(&opts, stop.flag())?;
            out(&compare::table(&res))?;
            if let Some(d) = dir {
                out(&format!(
                    "wrote {} (report.html, summary.json, per-variant CSVs, SVG and PNG figures)\n",
                    d.display()
                ))?;
            }
            if stop.requested() {
                warn(&format!(
                    "stopped by {}: the variants stopped at {:.1} s; the table and outputs cover the part \
                     that ran",
                    stop.describe(),
                    res.results
                        .iter()
                        .map(|r| r.summary.duration_s)
                        .fold(f64::INFINITY, f64::min)
                ));
            }
            Ok(status(&stop))
        }
        Some(Cmd::Sweep {
            merge: Some(SweepCmd::Merge { files, out: to }),
            ..
        }) => {
            let m = cabin::report::sweep_parquet::merge(&files, &to)?;
            warn(&format!(
                "merged {} runs of grid {} ({} shards, {} files) into {}",
                m.rows,
                m.grid,
                m.shards,
                m.files,
                to.display()
            ));
            Ok(ExitCode::SUCCESS)
        }
        Some(Cmd::Sweep {
            merge:
                Some(SweepCmd::Plot {
                    file,
                    x,
                    y,
                    by,
                    out: to,
                }),
            ..
        }) => {
            use cabin::report::sweep_plot::{self, PlotOptions};
            cabin::output::paths::check(&[("FILE", file.as_path())], &[("--out", to.as_path())])?;
            let svg = sweep_plot::figure(&file, &PlotOptions { x, y, by })?;
            std::fs::write(&to, svg).map_err(|e| format!("--out {}: {e}", to.display()))?;
            warn(&format!("wrote {}", to.display()));
            Ok(ExitCode::SUCCESS)
        }
        Some(Cmd::Sweep {
            merge: None,
            cycle,
            climate,
            weather,
            start,
            days,
            at,
            grid,
            cfg,
            jobs,
            out: file,
            shard,
            quiet,
        }) => {
            use cabin::report::sweep::{self, SweepOptions};
            // The weather's axes first (outer), then the --grid dimensions.
            let mut axes = sweep::weather_axes(&weather, &start, &days, &at)?;
            for g in &grid {
                axes.push(sweep::parse_grid(g)?);
            }
            let grid = axes;
            if jobs == Some(0) {
                return Err(Fail::Msg(
                    "--jobs 0: give at least 1 worker thread (or leave it out for every core)"
                        .into(),
                ));
            }
            let jobs = jobs.unwrap_or_else(|| {
                std::thread::available_parallelism()
                    .map(|n| n.get())
                    .unwrap_or(1)
            });
            let opts = SweepOptions {
                cycles: cycle,
                climates: climate,
                configs: cfg.config,
                sets: cfg.sets,
                grid,
                jobs,
                out: file.clone(),
                cycles_dir,
                progress: !quiet,
                shard,
            };
            let stop = Stop::on_signals();
            let r = sweep::run_until(&opts, stop.flag())?;
            if file.is_none() {
                out(&sweep::csv(&opts, &r))?;
            }
            // The rows the output has: this sweep's and those a resume found.
            let n = r.finished + r.skipped;
            if let Some(p) = &r.parquet {
                warn(&format!(
                    "wrote {} ({n} rows; its CSV journal {} is what a rerun resumes)",
                    p.display(),
                    cabin::report::sweep_parquet::journal(p).display()
                ));
            } else if let Some(p) = file
                .as_ref()
                .filter(|p| cabin::report::sweep_parquet::is_parquet(p))
            {
                warn(&format!(
                    "{} not written: the sweep is not complete; the finished runs are in {} (rerun to resume)",
                    p.display(),
                    cabin::report::sweep_parquet::journal(p).display()
                ));
            }
            for e in &r.errors {
                warn(&format!("error: {e}"));
            }
            if !r.errors.is_empty() {
                warn(&format!(
                    "{} of {} runs failed; the {n} that finished are written",
                    r.errors.len(),
                    r.planned
                ));
                return Ok(ExitCode::from(2));
            }
            if stop.requested() {
                warn(&format!(
                    "stopped by {}: {n} of {} runs finished and written; the rest did not run to the end",
                    stop.describe(),
                    r.planned
                ));
            } else if !quiet {
                let k = r.finished;
                warn(&format!(
                    "{k} runs in {:.2} s on {} threads: {:.1} runs/s{}",
                    r.wall_s,
                    jobs.min(k.max(1)),
                    k as f64 / r.wall_s.max(1e-9),
                    if r.skipped > 0 {
                        format!(" ({} found done in the output and skipped)", r.skipped)
                    } else {
                        String::new()
                    }
                ));
            }
            Ok(status(&stop))
        }
        Some(Cmd::Validate { only, jobs, wide }) => {
            use cabin::validate;
            let cases: Vec<_> = validate::cases()
                .into_iter()
                .filter(|c| only.as_deref().is_none_or(|o| c.id.contains(o)))
                .collect();
            if cases.is_empty() {
                return Err(format!("no validation case matches {only:?}").into());
            }
            let jobs = jobs.unwrap_or_else(|| {
                std::thread::available_parallelism()
                    .map(|n| n.get())
                    .unwrap_or(1)
            });
            let rows = validate::run(&cases, &cycles_dir, jobs);
            let report = if wide {
                validate::table_wide(&rows)
            } else {
                validate::table(&rows)
            };
            out(&report)?;
            Ok(if rows.iter().all(|r| r.pass) {
                ExitCode::SUCCESS
            } else {
                ExitCode::from(1)
            })
        }
        Some(Cmd::Keys { prefix }) => {
            out(&cabin::cli::listing(prefix.as_deref()))?;
            Ok(ExitCode::SUCCESS)
        }
        Some(Cmd::Cycles { json }) => {
            let list = cabin::cycle::list(&cycles_dir);
            if json {
                let ok: Vec<_> = list.iter().filter_map(|r| r.as_ref().ok()).collect();
                out(&format!(
                    "{}\n",
                    serde_json::to_string_pretty(&ok).map_err(|e| e.to_string())?
                ))?;
            } else {
                let mut t = format!(
                    "{:<22} {:>9} {:>10} {:>10} {:>10} {:>6}  source\n",
                    "cycle", "duration", "distance", "max", "mean", "idle"
                );
                for s in list.iter().filter_map(|r| r.as_ref().ok()) {
                    t.push_str(&format!(
                        "{:<22} {:>7.0} s {:>7.2} km {:>5.1} km/h {:>5.1} km/h {:>5.1}%  {}\n",
                        s.name,
                        s.duration_s,
                        s.distance_m / 1e3,
                        s.max_speed_mps * 3.6,
                        s.mean_speed_mps * 3.6,
                        s.idle_share * 100.0,
                        s.source
                    ));
                }
                out(&t)?;
            }
            for e in list.iter().filter_map(|r| r.as_ref().err()) {
                warn(&format!("warning: {e}"));
            }
            Ok(ExitCode::SUCCESS)
        }
        Some(Cmd::Play {
            cycle,
            mut cfg,
            weather,
            script,
            out: trace,
            summary,
            rate,
            repeat,
            pace,
            quiet,
            rerun,
        }) => {
            cfg.sets.extend(weather.sets());
            // A signal ends the run cleanly: the CSV so far is flushed and the summary written,
            // marked as interrupted.
            let stop = Stop::on_signals();
            let opts = PlayOptions {
                cycle: cycle.clone().unwrap_or_else(|| "lap".into()),
                configs: cfg.config,
                climate: weather.climate,
                sets: cfg.sets,
                script,
                out: trace,
                summary,
                rate_hz: rate.unwrap_or(1.0),
                repeat,
                pace,
                progress: !quiet,
                cycles_dir,
                rerun,
                ..Default::default()
            };
            let plan = play::replay_plan(&opts, cycle.as_deref(), rate)?;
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
                if !quiet {
                    out(&cabin::output::summary::table(&r.summary))?;
                }
                if r.interrupted {
                    return Ok(ExitCode::from(stop.exit_code()));
                }
            }
            Ok(ExitCode::SUCCESS)
        }
    }
}
