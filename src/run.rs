//! One run of the model: the only loop that steps an [`Engine`] for a command.
//!
//! A run is planned once, then stepped, then finished:
//!
//! ```text
//! Plan::resolve(&RunOptions)   config (files, climate preset, --sets), cycle, script, Rerun
//!   or Plan::new(cfg, cycle)   mode, every input and output path checked — nothing written
//! Run::start(plan)             the Engine, the sinks opened (CSV, summary, Rerun mirror)
//! run.apply(&setting)          a settings change between steps
//! run.run_until(t_s)           steps until the step starting at or after t_s (or the end,
//!                              a signal, an error) — as often as wanted
//! run.finish()                 the last row, the sinks flushed and closed, the summary
//!                              written and marked complete / interrupted / error -> Finished
//! ```
//!
//! `play`, `compare` (one Run per variant), `sweep` (one per job, from built parameters),
//! `validate` and `procedure` drive a Run; so can a library user (an FMU, a Python module):
//! [`Plan::new`] takes an in-memory [`Config`] and [`Cycle`], touches no file or terminal,
//! prints nothing and keeps no process-global state. A run driven from outside (the FMU:
//! an importer's speed, road and sky in place of a cycle's samples) is planned with
//! [`Plan::given`] and stepped with [`Run::advance_given`]. A signal stops a run through the flag
//! given to [`Run::start_with`] (polled every 64 steps); [`Run::start`] takes none.
//!
//! Step time has one definition, [`step_time`]: the start of step `n` is `n · dt`, rounded to
//! the nanosecond. Rows, script events and recordings are all timed by it.

use crate::check::shown;
use crate::config::{Config, ConfigBuilder};
use crate::cycle::{self, Cycle};
use crate::engine::{Engine, Given, Signals, Summary};
use crate::mirror::{Mirror, Mode, RerunParams};
use crate::output::csv::RowClock;
use crate::output::csv_pipe::CsvPipe;
use crate::output::summary::Ending;
use crate::script::{self, Script};
use crate::settings::Setting;
use std::fs::File;
use std::io::{IsTerminal, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

pub use crate::cycle::MAX_RUN_S;

/// The start of step `n` of `dt_s`, s: `n · dt` rounded to the nanosecond (137 × 0.1 s is
/// 13.7, not 13.700000000000001). The one definition every consumer uses.
pub fn step_time(n: u64, dt_s: f64) -> f64 {
    (n as f64 * dt_s * 1e9).round() / 1e9
}

/// What a run is asked to be, as the command line names it (files by path). [`Plan::resolve`]
/// reads and checks it.
#[derive(Debug, Clone)]
pub struct RunOptions {
    pub cycle: String,
    pub configs: Vec<PathBuf>,
    /// `--climate NAME`: a preset from `[climates]`, applied after the config files and
    /// before the `--set`s.
    pub climate: Option<String>,
    pub sets: Vec<String>,
    pub script: Option<PathBuf>,
    /// The script's text when the caller has read it already (`play` reads it once before
    /// its plan: the plan and each run consult it, and a script from a pipe, `--script
    /// <(…)` or `/dev/stdin`, has its text only once); `None`: read from `script`.
    pub script_text: Option<std::sync::Arc<str>>,
    /// Which run of the script plays (a recorded session has one per start, restart or
    /// cycle change; `play::replay_plan` makes the options of each).
    pub script_run: usize,
    pub out: Option<PathBuf>,
    pub summary: Option<PathBuf>,
    /// CSV rows per simulated second.
    pub rate_hz: f64,
    pub repeat: usize,
    /// Simulated seconds per wall second to pace at; `None` runs flat out.
    pub pace: Option<f64>,
    pub progress: bool,
    pub cycles_dir: PathBuf,
    /// `--rerun MODE`: overrides `rerun.mode`.
    pub rerun: Option<String>,
}

impl RunOptions {
    /// The script at `path` (`script`): from `script_text` when it was read already.
    pub fn load_script(&self, path: &Path) -> Result<Script, String> {
        match &self.script_text {
            Some(t) => Script::parse(&path.display().to_string(), t),
            None => Script::load(path),
        }
    }
}

impl Default for RunOptions {
    fn default() -> Self {
        Self {
            cycle: "lap".into(),
            configs: Vec::new(),
            climate: None,
            sets: Vec::new(),
            script: None,
            script_text: None,
            script_run: 0,
            out: None,
            summary: None,
            rate_hz: 1.0,
            repeat: 1,
            pace: None,
            progress: false,
            cycles_dir: PathBuf::from("cycles"),
            rerun: None,
        }
    }
}

/// Build a config from files and `--set`s over the defaults.
pub fn build_config(files: &[PathBuf], sets: &[String]) -> Result<Config, String> {
    let mut b = ConfigBuilder::new();
    for f in files {
        b.file(f)?;
    }
    for s in sets {
        b.set(s)?;
    }
    b.build()
}

/// Build a config from files, a climate preset (`--climate`) and `--set`s, in that order:
/// the preset's keys override the files, a `--set` overrides the preset.
pub fn build_config_in(
    files: &[PathBuf],
    climate: Option<&str>,
    sets: &[String],
) -> Result<Config, String> {
    let cfg = build_layered(files, climate, sets)?;
    check_start(&cfg, sets)?;
    Ok(cfg)
}

/// [`build_config_in`] without a climate preset, the sets and files named in messages by
/// `origin` (the FMU's `parameter`: "parameter set: ambient.t_c = 90 is out of range …")
/// instead of as the `--set`s of a command line the FMU does not have (userpass16 #12).
pub fn build_config_named(
    files: &[PathBuf],
    sets: &[String],
    origin: &str,
) -> Result<Config, String> {
    let cfg = build_named(files, None, sets, Some(origin))?;
    check_start(&cfg, sets)?;
    Ok(cfg)
}

/// A start date given (`--start`, a `--set weather.start=`) without a weather file means
/// nothing (the air and sun are the config's whatever the date): said, not silently
/// ignored, as sweep says it.
pub fn check_start(cfg: &Config, sets: &[String]) -> Result<(), String> {
    let start_given = sets.iter().any(|s| {
        s.split_once('=')
            .is_some_and(|(k, _)| k.trim() == "weather.start")
    });
    if start_given && cfg.weather.file.is_empty() {
        return Err(
            "--start (weather.start) needs a weather file: give --weather FILE (or \
             weather.file); without one the air and the sun are [ambient] and [sun] whatever \
             the date (the sun's day and hour are sun.day_of_year and sun.clock_time_h)"
                .into(),
        );
    }
    Ok(())
}

/// The config files, then the climate preset's keys, then the `--set`s.
fn build_layered(
    files: &[PathBuf],
    climate: Option<&str>,
    sets: &[String],
) -> Result<Config, String> {
    build_named(files, climate, sets, None)
}

/// [`build_layered`], its climate and sets named in messages by `origin` when given (a
/// recorded session's `[session]`) instead of as the `--climate` and `--set`s the user typed.
fn build_named(
    files: &[PathBuf],
    climate: Option<&str>,
    sets: &[String],
    origin: Option<&str>,
) -> Result<Config, String> {
    let Some(name) = climate else {
        let Some(origin) = origin else {
            return build_config(files, sets);
        };
        let mut b = ConfigBuilder::new();
        for f in files {
            b.file(f).map_err(|e| format!("{origin} config: {e}"))?;
        }
        for s in sets {
            b.set_from(s, &format!("{origin} set"))?;
        }
        return b.build();
    };
    let label = match origin {
        Some(o) => format!("{o} climate = {name:?}"),
        None => format!("--climate {name}"),
    };
    let preset = climate_sets_labelled(files, sets, name, &label)?;
    let mut b = ConfigBuilder::new();
    for f in files {
        b.file(f)?;
    }
    // Each preset key named by its [climates.NAME] (and file and line) in messages,
    // not as a --set the user never typed.
    for s in &preset {
        let key = s.split_once('=').map_or(s.as_str(), |(k, _)| k.trim());
        let origin = b.preset_origin(name, key);
        b.set_from(s, &origin)?;
    }
    for s in sets {
        match origin {
            Some(o) => b.set_from(s, &format!("{o} set"))?,
            None => b.set(s)?,
        };
    }
    b.build()
}

/// A recorded session's own layer (its `config` files, `climate` and `set`s) checked before
/// the command line's flags are added to it: a bad value there is named by `origin` (the
/// script's `[session]`), not as a `--set` the user never typed (userpass12 #9).
pub fn check_session_layer(
    files: &[PathBuf],
    climate: Option<&str>,
    sets: &[String],
    origin: &str,
) -> Result<(), String> {
    // The sets without the climate first, as the preset's lookup reads them.
    build_named(files, None, sets, Some(origin))?;
    build_named(files, climate, sets, Some(origin)).map(|_| ())
}

/// The `KEY=VALUE`s of climate preset `name` from `[climates]`: the shipped ones and any a
/// config file (or a `--set climates.NAME.KEY=…`) adds.
pub fn climate_sets(files: &[PathBuf], sets: &[String], name: &str) -> Result<Vec<String>, String> {
    climate_sets_labelled(files, sets, name, &format!("--climate {name}"))
}

/// [`climate_sets`], an unknown `name` named in the message by `label`.
fn climate_sets_labelled(
    files: &[PathBuf],
    sets: &[String],
    name: &str,
    label: &str,
) -> Result<Vec<String>, String> {
    let cfg = build_config(files, sets)?;
    let Some(preset) = cfg.climates.get(name) else {
        let known: Vec<&str> = cfg.climates.keys().map(String::as_str).collect();
        let near = crate::cli::nearest(name, known.iter().copied())
            .map(|n| format!("did you mean `{n}`? "))
            .unwrap_or_default();
        return Err(format!(
            "{label}: unknown climate; {near}presets in [climates]: {} (`cabin keys \
             climates` lists them; add your own as [climates.NAME] in a config file)",
            known.join(", ")
        ));
    };
    let mut leaves = Vec::new();
    crate::config::flatten("", preset, &mut leaves);
    Ok(leaves
        .into_iter()
        .map(|(k, v)| format!("{k}={v}"))
        .collect())
}

/// Load the cycle a run asks for, repeated.
pub fn load_cycle(spec: &str, cycles_dir: &Path, repeat: usize) -> Result<Cycle, String> {
    if repeat == 0 {
        return Err("--repeat must be at least 1".into());
    }
    let c = cycle::load(spec, cycles_dir)?;
    // A user's file named as a shipped cycle is not the one that runs: said.
    let shadowed = cycle::shadowed(cycles_dir);
    for phase in spec.split('+').map(str::trim) {
        if let Some(p) = shadowed
            .iter()
            .find(|p| p.file_stem().is_some_and(|s| s == phase))
        {
            crate::output::stdio::warn(&format!(
                "warning: --cycle {phase} runs the shipped cycle; {}",
                cycle::shadowed_note(p)
            ));
        }
    }
    let total = c.duration_s() * repeat as f64;
    if total > MAX_RUN_S {
        return Err(format!(
            "--repeat {repeat}: {repeat} × {} s = {} s is longer than the longest run, {} s",
            shown(c.duration_s()),
            shown(total),
            shown(MAX_RUN_S)
        ));
    }
    if repeat > 1 {
        // Each pass starts where the last ended: a cycle that ends moving would drop to its
        // start's speed between two samples, a route whose positions do not close would
        // jump back (as `A+B` refuses a phase that does not start as the last ended).
        let (v0, v1) = (c.speed_mps[0], *c.speed_mps.last().unwrap_or(&0.0));
        if (v1 - v0).abs() > 0.01 {
            return Err(format!(
                "--repeat {repeat}: `{}` ends at {v1:.2} m/s and starts at {v0:.2} m/s, so \
                 each pass would jump between them; only a cycle that ends as it starts (at \
                 rest) repeats",
                c.name
            ));
        }
        if let Some((xs, ys)) = &c.xy_m
            && let (Some(x0), Some(y0), Some(x1), Some(y1)) =
                (xs.first(), ys.first(), xs.last(), ys.last())
        {
            let gap_m = (x1 - x0).hypot(y1 - y0);
            if gap_m > 5.0 {
                return Err(format!(
                    "--repeat {repeat}: `{}` ends {gap_m:.0} m from where it starts, so each \
                     pass would jump back; only a closed route repeats",
                    c.name
                ));
            }
        }
    }
    Ok(c.repeated(repeat))
}

/// The files a run of `cfg` on the cycle `spec` reads besides its config files and script,
/// by what names them: each cycle file of the spec (a `+` sequence may name several), the
/// weather file, and the route's track file. Every command checks its outputs against
/// these before it writes anything (an output never replaces an input).
pub fn read_files(cfg: &Config, spec: &str, cycles_dir: &Path) -> Vec<(&'static str, PathBuf)> {
    let mut v: Vec<(&'static str, PathBuf)> = spec
        .split('+')
        .filter_map(|c| cycle_file(c.trim(), cycles_dir))
        .map(|p| ("--cycle", p))
        .collect();
    if !cfg.weather.file.is_empty() {
        v.push(("--weather", PathBuf::from(&cfg.weather.file)));
    }
    if cfg.route.kind == crate::cycle::route::RouteKind::Track && cfg.route.track != "lap" {
        v.push(("route.track", PathBuf::from(&cfg.route.track)));
    }
    v
}

/// The inputs a command checks its outputs against: the `--config` files, then the files
/// of [`read_files`] by what names them.
pub fn inputs<'a>(
    configs: &'a [PathBuf],
    read: &'a [(&'static str, PathBuf)],
) -> Vec<(&'a str, &'a Path)> {
    configs
        .iter()
        .map(|p| ("--config", p.as_path()))
        .chain(read.iter().map(|(f, p)| (*f, p.as_path())))
        .collect()
}

/// The file `--cycle` names, when it is a file (not a shipped or generated cycle).
pub fn cycle_file(spec: &str, cycles_dir: &Path) -> Option<PathBuf> {
    if cycle::builtin_names().contains(&spec) {
        return None;
    }
    if spec.contains('/') || spec.contains('.') {
        return Some(PathBuf::from(spec));
    }
    cycle::CYCLE_EXTENSIONS
        .iter()
        .map(|e| cycles_dir.join(format!("{spec}.{e}")))
        .find(|p| p.is_file())
}

/// The file of run `n` of a session writing to `path`: `path` itself for the first, then
/// `t-2.csv`, `t-3.csv`, … beside it (the workbench's restarts, a multi-run replay).
pub fn numbered(path: &Path, n: usize) -> PathBuf {
    if n <= 1 {
        return path.to_path_buf();
    }
    let stem = path
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    let name = match path.extension() {
        Some(e) => format!("{stem}-{n}.{}", e.to_string_lossy()),
        None => format!("{stem}-{n}"),
    };
    path.with_file_name(name)
}

/// The slowest `--pace`: a simulated second per thousand wall seconds.
pub const MIN_PACE: f64 = 1e-3;

/// A run resolved: everything read and checked, nothing written yet.
#[derive(Debug, Clone)]
pub struct Plan {
    pub cfg: Config,
    pub cycle: Cycle,
    /// The timed settings changes (empty without a script) and the script's name for
    /// messages.
    pub script: script::Run,
    pub script_name: String,
    /// The Rerun mirror's settings with the mode resolved (`--rerun` over `rerun.mode`).
    pub rerun: RerunParams,
    /// The CSV trace and the JSON summary to write.
    pub out: Option<PathBuf>,
    pub summary: Option<PathBuf>,
    /// Rows per simulated second for the CSV and the observer.
    pub rate_hz: f64,
    /// Simulated seconds per wall second to pace at; `None` runs flat out.
    pub pace: Option<f64>,
    /// A progress bar on standard error when it is a terminal and the run is long.
    pub progress: bool,
    /// Warnings (a mirror's, serving at the end) go to standard error; off for a library
    /// user, who takes them with [`Run::take_notes`] (the workbench's status line).
    pub speak: bool,
    /// A trace row that cannot be written fails the run (`true`, every headless command);
    /// `false` (the workbench) drops the trace with a note and runs on.
    pub trace_error_stops: bool,
}

impl Plan {
    /// A run of `cfg` on `cycle` from memory: no script, no outputs, silent.
    pub fn new(cfg: Config, cycle: Cycle) -> Plan {
        let rerun = cfg.rerun.clone();
        Plan {
            cfg,
            cycle,
            script: script::Run::default(),
            script_name: String::new(),
            rerun,
            out: None,
            summary: None,
            rate_hz: 1.0,
            pace: None,
            progress: false,
            speak: false,
            trace_error_stops: true,
        }
    }

    /// A run of `cfg` driven from outside ([`Run::advance_given`]): no cycle file, the
    /// engine's cycle a standstill as long as the longest run ([`MAX_RUN_S`]), which the
    /// given kinematics replace from the first step on; no script, no outputs, silent.
    pub fn given(cfg: Config) -> Plan {
        let standstill = Cycle::new("given inputs", vec![0.0, MAX_RUN_S], vec![0.0, 0.0]);
        Plan::new(cfg, standstill)
    }

    /// Read and check everything `opts` names: the flags given as numbers, the config (files,
    /// climate, `--set`s), the cycle, the script, the Rerun mode, and every output path
    /// against the inputs and each other. Nothing is written.
    pub fn resolve(opts: &RunOptions) -> Result<Plan, String> {
        check_flags(opts)?;
        let cfg = build_config_in(&opts.configs, opts.climate.as_deref(), &opts.sets)?;
        let cycle = load_cycle(&opts.cycle, &opts.cycles_dir, opts.repeat)?;
        let script_name = opts
            .script
            .as_ref()
            .map(|p| p.display().to_string())
            .unwrap_or_default();
        let script = match &opts.script {
            Some(p) => {
                let s = opts.load_script(p)?;
                let run = s.runs.get(opts.script_run).cloned().ok_or_else(|| {
                    format!(
                        "{script_name}: no run {} (it has {})",
                        opts.script_run + 1,
                        s.runs.len()
                    )
                })?;
                run.check(&script_name, &cfg)?;
                run
            }
            None => script::Run::default(),
        };
        // A `--set` of a key no mode of the run reads (the script may switch modes).
        let mut modes = vec![cfg.model.control.mode];
        for e in &script.events {
            if let crate::settings::Setting::Mode(m) = e.setting
                && !modes.contains(&m)
            {
                modes.push(m);
            }
        }
        let sets = opts.sets.iter().map(|s| ("--set", s.as_str()));
        for w in crate::inert::warnings(&modes, sets) {
            crate::output::stdio::warn(&w);
        }
        if let Some(e) = script.events.iter().find(|e| e.time_s > cycle.duration_s()) {
            crate::output::stdio::warn(&format!(
                "warning: {script_name}: line {}: this change (time_s = {}) is after the cycle's end \
                 ({} s); changes from there on are never applied",
                e.line,
                crate::check::shown(e.time_s),
                crate::check::rounded(cycle.duration_s())
            ));
        }
        let mut rerun = cfg.rerun.clone();
        if let Some(m) = &opts.rerun {
            rerun.mode = m.clone();
            rerun.validate()?;
        }
        let mode: Mode = rerun
            .mode
            .parse()
            .map_err(|e| format!("--rerun {:?}: {e}", rerun.mode))?;
        // A recording a config names goes in the output folder, never outside it.
        let mode = crate::mirror::mode::placed(mode, opts.rerun.is_some(), opts.out.as_deref())?;
        if let Mode::Save(p) = &mode {
            rerun.mode = format!("save={}", p.display());
        }
        // The outputs against the inputs and each other, before any is opened.
        let read = read_files(&cfg, &opts.cycle, &opts.cycles_dir);
        let mut inputs = inputs(&opts.configs, &read);
        if let Some(p) = &opts.script {
            inputs.push(("--script", p));
        }
        let mut outputs: Vec<(&str, &Path)> = Vec::new();
        if let Some(p) = &opts.out {
            outputs.push(("--out", p));
        }
        if let Some(p) = &opts.summary {
            outputs.push(("--summary", p));
        }
        if let Mode::Save(p) = &mode {
            outputs.push(("--rerun save", p));
        }
        crate::output::paths::check(&inputs, &outputs)?;
        Ok(Plan {
            cfg,
            cycle,
            script,
            script_name,
            rerun,
            out: opts.out.clone(),
            summary: opts.summary.clone(),
            rate_hz: opts.rate_hz,
            pace: opts.pace,
            progress: opts.progress,
            speak: true,
            trace_error_stops: true,
        })
    }
}

/// Check the flags given as numbers, before anything is read.
fn check_flags(opts: &RunOptions) -> Result<(), String> {
    if !(opts.rate_hz.is_finite() && opts.rate_hz > 0.0) {
        return Err(format!(
            "--rate {} must be a positive number of rows per simulated second",
            shown(opts.rate_hz)
        ));
    }
    if let Some(p) = opts.pace
        && !(p.is_finite() && p >= MIN_PACE)
    {
        return Err(format!(
            "--pace {} must be a number of simulated seconds per wall second, at least {MIN_PACE}",
            shown(p)
        ));
    }
    Ok(())
}

/// How a run ended and what it wrote.
pub struct Finished {
    pub summary: Summary,
    /// Stopped by the stop flag (a signal): the summary covers the part that ran.
    pub interrupted: bool,
    /// Rows written to the CSV trace.
    pub rows: u64,
    /// The notes not yet taken ([`Run::take_notes`]) of a run that does not speak.
    pub notes: Vec<String>,
    /// The run's air and sun in words (`output::summary::conditions`), for its table.
    pub conditions: String,
}

/// Where a run stands after [`Run::run_until`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum State {
    /// At the time asked for, more to run.
    Running,
    /// At the cycle's end (or where a recorded run was left).
    Done,
    /// The stop flag was seen.
    Stopped,
    /// An error ended it ([`Run::finish`] returns it).
    Failed,
}

/// A stop flag nothing sets, for runs started without one.
static NEVER: AtomicBool = AtomicBool::new(false);

/// A run under way: the engine, the script, the sinks. See the module's documentation.
pub struct Run<'o> {
    engine: Engine,
    plan_script: script::Run,
    script_name: String,
    /// Events of the script applied so far.
    next_event: usize,
    /// The step a recorded run was left at, when before the cycle's end.
    until_steps: Option<u64>,
    rows: RowClock,
    csv: Option<CsvPipe<File>>,
    out_name: String,
    summary_path: Option<PathBuf>,
    summary_file: Option<File>,
    mirror: Option<Mirror>,
    /// Threshold events (CO₂, fogging) the mirror has been told of.
    logged: usize,
    observe: Option<&'o mut dyn FnMut(&Signals)>,
    stop: &'o AtomicBool,
    pace: Option<f64>,
    progress: bool,
    last_progress: Instant,
    speak: bool,
    trace_error_stops: bool,
    /// Warnings and dropped-trace notes of a run that does not speak, oldest first.
    notes: Vec<String>,
    /// [`end`](Run::end) has run: the last row, the flush and the mirror's end are done.
    ended: bool,
    conditions: String,
    ended_summary: Option<Summary>,
    start: Instant,
    interrupted: bool,
    failure: Option<String>,
}

/// The most notes a run keeps for its consumer; older ones give way.
const MAX_NOTES: usize = 32;

impl Run<'static> {
    /// Start `plan` with no stop flag and no observer.
    pub fn start(plan: Plan) -> Result<Run<'static>, String> {
        Run::start_with(plan, &NEVER, None)
    }
}

impl<'o> Run<'o> {
    /// Start `plan`: the engine built and the outputs opened (a missing directory or a
    /// read-only file fails here, before a step). `stop` ends the run early when set;
    /// `observe` is called with the signals of every output instant (each `1/rate` simulated
    /// seconds and the end), whether or not a CSV is written.
    pub fn start_with(
        plan: Plan,
        stop: &'o AtomicBool,
        observe: Option<&'o mut dyn FnMut(&Signals)>,
    ) -> Result<Run<'o>, String> {
        let dt = plan.cfg.sim.dt_s;
        // A recorded run left before the cycle's end stops where it was left.
        let until_steps = plan.script.until_s.map(|u| (u / dt).round() as u64);
        let rows = if plan.out.is_some() || observe.is_some() {
            RowClock::checked("--rate", plan.rate_hz, dt)?
        } else {
            // No trace: the rows are the summary's samples, at most one a step (a rate of
            // 1e17 made the clock count 1e17 rows a simulated second, and the run never
            // ended; userpass12 #1). The rate itself was checked positive by the caller.
            RowClock::new(plan.rate_hz.min(1.0 / dt), dt)
        };
        let conditions = crate::output::summary::conditions(&plan.cfg);
        let weather_file = plan.cfg.weather.file.clone();
        let engine = Engine::new(plan.cfg, plan.cycle)?;
        // Opened now, written at the end: a missing directory or a read-only file fails here.
        let summary_file = match &plan.summary {
            Some(p) => Some(crate::output::paths::create("--summary", p)?),
            None => None,
        };
        let csv = match &plan.out {
            Some(p) => Some(CsvPipe::create(
                "--out",
                p,
                crate::output::csv::time_decimals(plan.rate_hz, dt),
            )?),
            None => None,
        };
        let mut mirror = Mirror::open(&plan.rerun, &engine)?;
        if let Some(m) = mirror.as_mut() {
            m.event(0.0, format!("cycle {} start", engine.cycle().name));
            m.after_step(&engine);
        }
        let progress =
            plan.progress && std::io::stderr().is_terminal() && engine.end_s() / dt > 2e5;
        // What the weather file left missing (its format's missing codes, empty fields) and
        // the run reads as filled: said, not taken silently (userpass12 #6).
        let filled: Vec<String> = engine
            .weather()
            .map(|w| {
                w.filled
                    .iter()
                    .map(|(field, n)| {
                        format!(
                            "weather.file {}: {field}: {n} hour{} missing (empty, or at the \
                             format's missing code), filled (docs/weather.md)",
                            weather_file,
                            if *n == 1 { "" } else { "s" }
                        )
                    })
                    .collect()
            })
            .unwrap_or_default();
        let mut run = Run {
            engine,
            plan_script: plan.script,
            script_name: plan.script_name,
            next_event: 0,
            until_steps,
            rows,
            csv,
            out_name: plan
                .out
                .as_ref()
                .map(|p| p.display().to_string())
                .unwrap_or_default(),
            summary_path: plan.summary,
            summary_file,
            mirror,
            logged: 0,
            observe,
            stop,
            pace: plan.pace,
            progress,
            last_progress: Instant::now(),
            speak: plan.speak,
            trace_error_stops: plan.trace_error_stops,
            notes: Vec::new(),
            ended: false,
            conditions,
            ended_summary: None,
            start: Instant::now(),
            interrupted: false,
            failure: None,
        };
        for f in filled {
            run.note(f);
        }
        Ok(run)
    }

    /// The engine, to read (its model, signals, totals).
    pub fn engine(&self) -> &Engine {
        &self.engine
    }

    /// Simulated time of the state, s.
    pub fn time_s(&self) -> f64 {
        self.engine.time_s()
    }

    /// Apply a settings change now, between steps (the mirror's event log says so).
    pub fn apply(&mut self, s: &Setting) -> Result<(), String> {
        self.apply_noted(s, "")
    }

    /// [`apply`](Self::apply), the mirror's event followed by `note` (` (workbench)`).
    pub fn apply_noted(&mut self, s: &Setting, note: &str) -> Result<(), String> {
        self.engine.apply(s)?;
        let t = step_time(self.engine.steps(), self.engine.dt_s());
        if let Some(m) = self.mirror.as_mut() {
            m.event(t, format!("{} = {}{note}", s.key(), s.value_toml()));
        }
        Ok(())
    }

    /// The Rerun mirror's target (a file, an address) while it is on.
    pub fn mirror_target(&self) -> Option<&str> {
        self.mirror.as_ref().map(|m| m.target.as_str())
    }

    /// Whether the Rerun mirror is on (it turns itself off when the viewer goes away).
    pub fn mirroring(&self) -> bool {
        self.mirror.as_ref().is_some_and(|m| m.active())
    }

    /// Rows written to the CSV trace so far (none without one).
    pub fn rows_written(&self) -> u64 {
        self.csv.as_ref().map(|w| w.rows_written()).unwrap_or(0)
    }

    /// Whether a CSV trace is being written (a dropped one is not).
    pub fn writes_trace(&self) -> bool {
        self.csv.is_some()
    }

    /// The warnings and notes since the last call, oldest first, of a run that does not
    /// speak (a mirror's warnings, a dropped trace).
    pub fn take_notes(&mut self) -> Vec<String> {
        std::mem::take(&mut self.notes)
    }

    fn note(&mut self, msg: String) {
        if self.speak {
            crate::output::stdio::warn(&format!("warning: {msg}"));
        } else {
            if self.notes.len() == MAX_NOTES {
                self.notes.remove(0);
            }
            self.notes.push(msg);
        }
    }

    /// Leave the run where it is, as a signal does: [`finish`](Self::finish) marks it
    /// interrupted (the workbench's restart, new cycle or quit before the end).
    pub fn stop(&mut self) {
        if !self.ended {
            self.interrupted = true;
        }
    }

    /// A row that cannot be written: the run fails, or (the workbench) the trace is
    /// dropped with a note and the run goes on.
    fn trace_failed(&mut self, e: std::io::Error) {
        let rows = self.rows_written();
        let msg = self.io_err(e, rows);
        if self.trace_error_stops {
            self.failure = Some(msg);
        } else {
            self.csv = None;
            self.note(format!("trace: {msg}"));
        }
    }

    /// Take a direct normal and a diffuse horizontal irradiance, W/m², from outside in place
    /// of the sun's own (an FMU importer's; `None` keeps that part the sun's):
    /// [`Engine::set_irradiance`].
    pub fn set_irradiance(&mut self, dni_w_m2: Option<f64>, dhi_w_m2: Option<f64>) {
        self.engine.set_irradiance(dni_w_m2, dhi_w_m2);
    }

    fn io_err(&self, e: std::io::Error, rows: u64) -> String {
        format!(
            "--out {}: {e} (the trace has its first {rows} rows, each whole)",
            self.out_name
        )
    }

    /// Whether the run can take another step.
    fn can_step(&self) -> bool {
        self.ended_summary.is_none()
            && self.failure.is_none()
            && !self.interrupted
            && !self.engine.finished()
            && self.until_steps.is_none_or(|u| self.engine.steps() < u)
    }

    /// Why the run failed, when it did ([`State::Failed`]): the message [`finish`](Self::finish)
    /// returns.
    pub fn error(&self) -> Option<&str> {
        self.failure.as_deref().or(self.engine.error())
    }

    /// Where the run stands.
    pub fn state(&self) -> State {
        if self.failure.is_some() || self.engine.error().is_some() {
            State::Failed
        } else if self.interrupted {
            State::Stopped
        } else if self.can_step() {
            State::Running
        } else {
            State::Done
        }
    }

    /// Step until the step starting at or after `t_s` (`f64::INFINITY`: to the end), the
    /// cycle's end, where a recorded run was left, the stop flag or an error; the script's
    /// changes are applied as they fall due, rows written and observed as they fall due.
    pub fn run_until(&mut self, t_s: f64) -> State {
        let dt = self.engine.dt_s();
        // The first step whose start is at or after t_s (saturating: INFINITY is the end).
        let target = (t_s / dt - 1e-9).ceil().max(0.0) as u64;
        self.run_to_step(target)
    }

    /// Advance `dt_s` (any positive length) under kinematics given from outside instead of
    /// the cycle's samples (an FMU importer's inputs over one communication step; settings
    /// change between such steps through [`apply`](Self::apply)): the engine's
    /// [`Engine::advance_given`], in pieces of at most `sim.dt_s`, then what follows a block
    /// of cycle steps — the mirror's frame and events, a row for the CSV and the observer
    /// when one is due, the stop flag. A script's events are not applied (the importer sets
    /// the settings); the run ends on an error or the stop flag, not at a cycle's end.
    pub fn advance_given(&mut self, dt_s: f64, g: &Given) -> State {
        if self.failure.is_some() || self.interrupted {
            return self.state();
        }
        // The start's row before the first step, then the row due at each step's end.
        self.given_row();
        if self.failure.is_some() {
            return self.state();
        }
        if let Err(e) = self.engine.advance_given(dt_s, g) {
            self.failure = Some(e);
            return self.state();
        }
        if let Some(m) = self.mirror.as_mut() {
            m.after_step(&self.engine);
            for e in self.engine.new_events(&mut self.logged) {
                m.event(e.t_s, e.text());
            }
        }
        self.given_row();
        self.block_end();
        self.state()
    }

    /// The row of the instant reached under given kinematics, when one is due.
    fn given_row(&mut self) {
        if !((self.csv.is_some() || self.observe.is_some()) && self.rows.take(self.time_s())) {
            return;
        }
        let s = self.engine.signals();
        if let Some(f) = self.observe.as_mut() {
            f(&s);
        }
        if let Some(w) = self.csv.as_mut()
            && let Err(e) = w.write(&s)
        {
            self.trace_failed(e);
        }
    }

    /// Evaluate the state reached, for a display between steps (the workbench's panels,
    /// between frames and while paused; an FMU's outputs after an input), so that
    /// `signals()` shows the instant `time_s()` names instead of the last step's start. Nothing is taken that the step starting here
    /// takes: no weather update and no script event due at this instant (a live setting at
    /// the same instant comes before them, as its replay has it; review31 #1), so at such an
    /// instant the panels show the outside air of the update before. The run's numbers do not
    /// move: each step evaluates its start afresh, and rows are written from its own.
    pub fn show_reached(&mut self) {
        let e = &self.engine;
        if self.ended || self.failure.is_some() || e.finished() || e.error().is_some() {
            return;
        }
        self.engine.peek_reached();
    }

    /// One step (with what falls due at it), for a consumer that watches every step.
    pub fn step(&mut self) -> State {
        self.run_to_step(self.engine.steps() + 1)
    }

    /// [`run_until`](Self::run_until) the state after `target` steps.
    fn run_to_step(&mut self, target: u64) -> State {
        while self.can_step() && self.engine.steps() < target {
            self.step_block(target);
        }
        // The solver's stop (a state no car reaches): the outputs say so, the exit is nonzero.
        if self.failure.is_none()
            && let Some(e) = self.engine.error()
        {
            self.failure = Some(e.to_string());
        }
        self.state()
    }

    /// The script's events due at the current step, applied as one change (changes closer
    /// than a step apart merge: in file order, the last of a key wins, one rebuild for them
    /// all); a failing one is the run's failure.
    fn apply_due_events(&mut self) {
        let dt = self.engine.dt_s();
        let t = step_time(self.engine.steps(), dt);
        let events = &self.plan_script.events;
        let first = self.next_event;
        while self.next_event < events.len() && event_due(events[self.next_event].time_s, t, dt) {
            self.next_event += 1;
        }
        let due = &events[first..self.next_event];
        if !due.is_empty() {
            let applied = match self.engine.apply_all(due.iter().map(|e| &e.setting)) {
                Ok(()) => due.len(),
                Err((i, m)) => {
                    self.failure = Some(format!("{}: line {}: {m}", self.script_name, due[i].line));
                    i
                }
            };
            if let Some(m) = self.mirror.as_mut() {
                for ev in &due[..applied] {
                    let (k, v) = (ev.setting.key(), ev.setting.value_toml());
                    m.event(
                        ev.time_s,
                        format!("{k} = {v} ({} line {})", self.script_name, ev.line),
                    );
                }
            }
        }
    }

    /// The script's events due at the current step, then a run of steps up to the next row,
    /// event, 64-step block or `target`, with its outputs; the stop, pace and progress
    /// checks at each block's end.
    fn step_block(&mut self, target: u64) {
        self.apply_due_events();
        if self.failure.is_some() {
            return;
        }
        let dt = self.engine.dt_s();
        let events = &self.plan_script.events;
        let wants_rows = self.csv.is_some() || self.observe.is_some();
        // A mirror, and a paced run, go one step at a time (a paced run waits after each:
        // paced only at a block's end, the last 1-63 steps of a run went at full speed and
        // the rows came in 64-step bursts).
        let n = if self.mirror.is_some() || self.pace.is_some() {
            1
        } else {
            let ev_s = events.get(self.next_event).map(|e| e.time_s);
            let n = run_length(
                self.engine.steps(),
                dt,
                ev_s,
                wants_rows.then_some(&self.rows),
            );
            let limit = self.until_steps.unwrap_or(u64::MAX).min(target);
            n.min(limit - self.engine.steps())
        };
        self.engine.advance_by(n);
        if self.engine.error().is_some() {
            // The solver stopped the run: what was written stays, the rest is marked.
            return;
        }
        // The start of the last step run (what its signals show).
        let t = step_time(self.engine.steps() - 1, dt);
        if let Some(m) = self.mirror.as_mut() {
            m.after_step(&self.engine);
            for e in self.engine.new_events(&mut self.logged) {
                m.event(e.t_s, e.text());
            }
        }
        // Signals are assembled only for a consumer that takes them.
        if self.rows.take(t) && wants_rows {
            let s = self.engine.step_signals();
            if let Some(f) = self.observe.as_mut() {
                f(&s);
            }
            if let Some(w) = self.csv.as_mut()
                && let Err(e) = w.write(&s)
            {
                self.trace_failed(e);
                if self.failure.is_some() {
                    return;
                }
            }
        }
        if self.pace.is_some() {
            self.wait_for_pace();
        }
        if self.engine.steps() & 0x3F == 0 {
            self.block_end();
        }
    }

    /// Wait until the wall clock reaches the simulated time at the pace, in short sleeps (so
    /// a signal is seen within a fraction of a second). Rows written so far are flushed
    /// before a wait, so a `tail -f` of the trace keeps up with the run.
    fn wait_for_pace(&mut self) {
        let Some(pace) = self.pace else { return };
        let due_s = self.engine.time_s() / pace;
        if due_s - self.start.elapsed().as_secs_f64() <= 0.0 {
            return;
        }
        if let Some(w) = self.csv.as_mut()
            && let Err(e) = w.flush()
        {
            self.trace_failed(e);
        }
        loop {
            if self.stop.load(Ordering::Relaxed) {
                // Seen now, not at the block's end (at pace 1, a minute of steps away).
                self.interrupted = true;
                return;
            }
            let left = due_s - self.start.elapsed().as_secs_f64();
            if left <= 0.0 {
                break;
            }
            std::thread::sleep(Duration::from_secs_f64(left.min(0.05)));
        }
    }

    /// The checks at the end of a 64-step block: the mirror's warnings, the stop flag, the
    /// progress bar (the pace is kept after every step: `wait_for_pace`).
    fn block_end(&mut self) {
        if let Some(w) = self.mirror.as_mut().map(|m| m.warnings()) {
            for w in w {
                self.note(w);
            }
        }
        if self.stop.load(Ordering::Relaxed) {
            self.interrupted = true;
            return;
        }
        if self.progress && self.last_progress.elapsed() > Duration::from_millis(250) {
            self.last_progress = Instant::now();
            draw_progress(
                self.engine.time_s(),
                self.engine.end_s(),
                self.start.elapsed().as_secs_f64(),
            );
        }
    }

    /// Bring the run to its end without closing it: the final instant's row (at the cycle's
    /// end), the CSV flushed, the mirror's last frame and its end event; the summary, at the
    /// wall time so far. The mirror stays open (the workbench keeps a finished run on screen
    /// and in the viewer until a restart or quit). Only the first call does anything; later
    /// ones return the same summary.
    pub fn end(&mut self) -> Summary {
        if let Some(s) = &self.ended_summary {
            return s.clone();
        }
        self.ended = true;
        if self.failure.is_none()
            && let Some(e) = self.engine.error()
        {
            self.failure = Some(e.to_string());
        }
        let stopped = !self.engine.finished() && !self.engine.is_given();
        if self.failure.is_none() && stopped {
            // What was due at this instant is in force, as for the step that would have
            // started here (a recording's change at the time it was left: live, the key
            // press applied it before the quit). Then the state reached is evaluated: the
            // trace's last row and the summary's final signals (RH, comfort, distance) show
            // it, with or without a trace.
            self.apply_due_events();
            if self.failure.is_none() {
                self.engine.peek_at_stop();
            }
        }
        let wants_rows = self.csv.is_some() || self.observe.is_some();
        if self.failure.is_none() && wants_rows {
            // The final instant, so the trace ends where the run ended: at the cycle's end
            // (between two whole rows too), where a signal, the workbench or a recording's
            // `until_s` left it. A row shows the signals of the step that starts at its
            // instant, which a stopped run never takes: the state reached is evaluated above
            // (as the engine does at a cycle's end, and after each step under given
            // kinematics), or the trace ended a row short of the summary. A replay stopped by
            // `until_s` ends the same way, so it stays the recording's trace byte for byte.
            let s = self.engine.signals();
            if self.rows.take_end(s.time_s) {
                if let Some(f) = self.observe.as_mut() {
                    f(&s);
                }
                if let Some(w) = self.csv.as_mut()
                    && let Err(e) = w.write(&s)
                {
                    self.trace_failed(e);
                }
            }
        }
        if let Some(m) = self.mirror.as_mut() {
            m.after_step(&self.engine);
            let name = &self.engine.cycle().name;
            m.event(
                self.engine.time_s(),
                if self.interrupted {
                    format!("cycle {name} interrupted")
                } else {
                    format!("cycle {name} end")
                },
            );
        }
        let wall = self.start.elapsed().as_secs_f64();
        if let Some(w) = self.csv.as_mut()
            && let Err(e) = w.flush()
            && (self.failure.is_none() || !self.trace_error_stops)
        {
            self.trace_failed(e);
        }
        let summary = self.engine.summary(wall);
        self.ended_summary = Some(summary.clone());
        summary
    }

    /// End the run ([`end`](Self::end)), clear the progress bar, close the mirror, write the
    /// summary marked (complete, interrupted, or the error). An error during the run is
    /// returned after the summary is written; a summary that cannot be written is none
    /// (removed) and an error.
    pub fn finish(mut self) -> Result<Finished, String> {
        let summary = self.end();
        let interrupted = self.interrupted;
        if self.progress {
            crate::output::stdio::progress("\r\x1b[2K");
        }
        if let Some(m) = self.mirror.take() {
            self.close_mirror(m);
        }
        let rows = self.rows_written();
        let ending = match (&self.failure, interrupted) {
            (Some(e), _) => Ending::Error(e.clone()),
            (None, true) => Ending::Interrupted,
            (None, false) => Ending::Complete,
        };
        if let (Some(p), Some(f)) = (&self.summary_path, self.summary_file.as_mut()) {
            let text = crate::output::summary::to_json_ended(&summary, &ending);
            if let Err(e) = f.write_all(text.as_bytes()).and_then(|_| f.flush()) {
                // A summary cut short is no summary: none is left rather than a broken one.
                // Only a regular file is removed: `--summary /dev/full` run as root must not
                // delete the device.
                if std::fs::symlink_metadata(p).is_ok_and(|m| m.is_file()) {
                    let _ = std::fs::remove_file(p);
                }
                let also = self.failure.map(|f| format!("; {f}")).unwrap_or_default();
                return Err(format!(
                    "--summary {}: {e} (not written){also}",
                    p.display()
                ));
            }
        }
        if let Some(f) = self.failure {
            return Err(f);
        }
        Ok(Finished {
            summary,
            interrupted,
            rows,
            notes: self.notes,
            conditions: self.conditions,
        })
    }

    /// The mirror closed (its last frame and event sent by [`end`](Self::end)); a recording
    /// cut short is an output not written: the run fails with it.
    fn close_mirror(&mut self, m: Mirror) {
        // A served recording lives as long as the process: at a terminal, keep it up for a
        // viewer until Ctrl-C (scripts and pipes are not kept waiting).
        if self.speak
            && m.serving()
            && !self.interrupted
            && self.failure.is_none()
            && std::io::stderr().is_terminal()
        {
            crate::output::stdio::warn(&format!(
                "Rerun: {}; the run is done, Ctrl-C ends serving",
                m.target
            ));
            while !self.stop.load(Ordering::Relaxed) {
                std::thread::sleep(Duration::from_millis(100));
            }
        }
        let (warnings, error) = m.close();
        for w in warnings {
            self.note(w);
        }
        if let Some(e) = error
            && self.failure.is_none()
        {
            self.failure = Some(e);
        }
    }
}

/// How far past a step's time an event still counts as due at it, in steps (the event's
/// time written in a script need not be a float multiple of dt).
const EVENT_TOL_STEPS: f64 = 1e-9;

/// Whether a script event at `event_s` is due at a step starting at `t_s`.
fn event_due(event_s: f64, t_s: f64, dt: f64) -> bool {
    event_s <= t_s + EVENT_TOL_STEPS * dt
}

/// How many steps from step `s` can run back to back: no row is due after any but the last
/// (when rows are taken), no script event is due before any but the first, and they stay
/// inside one 64-step block (the stop, pace and progress checks come after its last step).
fn run_length(s: u64, dt: f64, event_s: Option<f64>, rows: Option<&RowClock>) -> u64 {
    let mut end = (s | 0x3F) + 1;
    if let Some(e) = event_s {
        // The first step the event is due before (the loop's own test).
        let due = |m: u64| event_due(e, step_time(m, dt), dt);
        end = first_true(s + 1, end, e / dt - EVENT_TOL_STEPS, due);
    }
    if let Some(r) = rows {
        // The first step a row follows, and that step included.
        let due = |j: u64| r.due(step_time(j, dt));
        end = end.min(first_true(s, end, r.first_due_s() / dt, due) + 1);
    }
    end - s
}

/// The first j in [from, limit) with `pred(j)` (or `limit`), for a predicate that stays true
/// once true, searched from the estimate `guess` (exact steps, found in one or two tests).
fn first_true(from: u64, limit: u64, guess: f64, pred: impl Fn(u64) -> bool) -> u64 {
    let mut j = if guess > from as f64 {
        (guess as u64).clamp(from, limit)
    } else {
        from
    };
    while j > from && pred(j - 1) {
        j -= 1;
    }
    while j < limit && !pred(j) {
        j += 1;
    }
    j
}

fn draw_progress(t: f64, end: f64, wall: f64) {
    let f = (t / end).clamp(0.0, 1.0);
    let w = 30;
    let n = (f * w as f64) as usize;
    crate::output::stdio::progress(&format!(
        "\r[{}{}] {:>3.0}%  {:.0}/{:.0} s simulated  {:.0}× real time",
        "#".repeat(n),
        " ".repeat(w - n),
        f * 100.0,
        t,
        end,
        t / wall.max(1e-9)
    ));
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn runs_of_steps_end_at_rows_events_and_blocks() {
        let dt = 0.1;
        // Nothing due: to the end of the 64-step block.
        assert_eq!(run_length(0, dt, None, None), 64);
        assert_eq!(run_length(60, dt, None, None), 4);
        assert_eq!(run_length(63, dt, None, None), 1);
        // An event at 1.0 s is applied before step 10: steps 3..=9 run, then it.
        assert_eq!(run_length(3, dt, Some(1.0), None), 7);
        assert_eq!(run_length(10, dt, Some(2.0), None), 10);
        // 1 Hz rows: the row of t = 1 s follows step 10.
        let mut rows = RowClock::new(1.0, dt);
        assert!(rows.take(0.0));
        assert_eq!(run_length(1, dt, None, Some(&rows)), 10);
        assert_eq!(run_length(10, dt, None, Some(&rows)), 1);
        // The earliest of them wins.
        assert_eq!(run_length(1, dt, Some(0.5), Some(&rows)), 4);
    }

    /// The run length found from estimates is the step-by-step one, for odd steps, rates
    /// and event times.
    #[test]
    fn runs_of_steps_match_a_step_by_step_search() {
        let linear = |s: u64, dt: f64, ev: Option<f64>, rows: Option<&RowClock>| {
            let block_end = (s | 0x3F) + 1;
            let mut n = 1;
            while s + n < block_end {
                let next = s + n;
                if ev.is_some_and(|e| event_due(e, step_time(next, dt), dt))
                    || rows.is_some_and(|r| r.due(step_time(next - 1, dt)))
                {
                    break;
                }
                n += 1;
            }
            n
        };
        for (dt, rate) in [(0.1, 1.0), (0.37, 2.5), (0.05, 3.7), (1.0, 10.0)] {
            let mut rows = RowClock::new(rate, dt);
            for s in 0..3000u64 {
                let t = step_time(s, dt);
                let ev = Some(t + (s % 17) as f64 * 0.093);
                for e in [None, ev] {
                    for r in [None, Some(&rows)] {
                        assert_eq!(run_length(s, dt, e, r), linear(s, dt, e, r), "{s} {dt}");
                    }
                }
                rows.take(t);
            }
        }
    }

    /// A run driven from outside goes as the cycle run of the same drive: a steady 15 m/s
    /// cruise given in 0.5 s pieces ends, after 60 s, within the solver's stated accuracy
    /// (docs/model.md, "Solver": 0.05 K) of the cabin air of that cruise as a cycle, at
    /// 15 m/s × 60 s = 900 m, with one observed row per second from the start (61 rows),
    /// each at its second.
    #[test]
    fn a_given_run_goes_as_the_cycle_of_the_same_drive() {
        let cfg = Config::default();
        let cycle = Cycle::new("steady", vec![0.0, 60.0], vec![15.0, 15.0]);
        let mut by_cycle = Run::start(Plan::new(cfg.clone(), cycle)).unwrap();
        assert_eq!(by_cycle.run_until(f64::INFINITY), State::Done);
        let want = by_cycle.finish().unwrap().summary;
        let mut times = Vec::new();
        let mut observe = |s: &Signals| times.push(s.time_s);
        let mut run =
            Run::start_with(Plan::given(cfg.clone()), &NEVER, Some(&mut observe)).unwrap();
        let g = Given {
            speed_mps: 15.0,
            speed_end_mps: 15.0,
            accel_mps2: 0.0,
            grade: 0.0,
            yaw_rad: cfg.route.heading_deg.to_radians(),
        };
        for _ in 0..120 {
            assert_eq!(run.advance_given(0.5, &g), State::Running);
        }
        assert!((run.time_s() - 60.0).abs() < 1e-9, "{}", run.time_s());
        let got = run.finish().unwrap().summary;
        assert!(
            (got.t_cabin_final_c - want.t_cabin_final_c).abs() < 0.05,
            "{} against {}",
            got.t_cabin_final_c,
            want.t_cabin_final_c
        );
        assert!((got.distance_m - 900.0).abs() < 1e-6, "{}", got.distance_m);
        assert_eq!(times.len(), 61);
        for (i, t) in times.iter().enumerate() {
            assert!((t - i as f64).abs() < 1e-9, "row {i} at {t}");
        }
    }

    /// A given step that is not a positive length fails the run with the reason, and the
    /// run takes no step after it.
    #[test]
    fn a_given_run_fails_on_a_step_of_no_length() {
        let mut run = Run::start(Plan::given(Config::default())).unwrap();
        assert_eq!(
            run.advance_given(f64::NAN, &Given::default()),
            State::Failed
        );
        assert!(
            run.error().unwrap().contains("positive"),
            "{:?}",
            run.error()
        );
        assert_eq!(run.advance_given(1.0, &Given::default()), State::Failed);
        assert_eq!(run.time_s(), 0.0);
        assert!(run.finish().is_err());
    }

    /// Stepping to a time in pieces ends where one call does, at the first step starting at
    /// or after it (a bug in the target's rounding would stop a step short or long).
    #[test]
    fn run_until_stops_at_the_step_at_or_after_the_time() {
        let cfg = build_config(&[], &["sim.dt_s=0.1".into()]).unwrap();
        let cycle = cycle::load("lap", Path::new("cycles")).unwrap();
        let mut run = Run::start(Plan::new(cfg.clone(), cycle.clone())).unwrap();
        assert_eq!(run.run_until(1.0), State::Running);
        // 10 steps of 0.1 s reach 1.0 s exactly (10 × 0.1 is 1.0 only after the rounding).
        assert_eq!(run.engine().steps(), 10);
        assert_eq!(run.run_until(1.05), State::Running);
        assert_eq!(run.engine().steps(), 11);
        assert_eq!(run.run_until(1.05), State::Running);
        assert_eq!(run.engine().steps(), 11, "no step when already there");
        assert_eq!(run.run_until(f64::INFINITY), State::Done);
        let pieces = run.finish().unwrap().summary;
        let mut whole = Run::start(Plan::new(cfg, cycle)).unwrap();
        whole.run_until(f64::INFINITY);
        let whole = whole.finish().unwrap().summary;
        assert_eq!(pieces.steps, whole.steps);
        assert_eq!(
            pieces.t_cabin_final_c.to_bits(),
            whole.t_cabin_final_c.to_bits()
        );
    }
}
