//! Headless playback: a cycle through the engine as fast as the machine allows (or paced),
//! with a script of settings changes, a streamed CSV and a summary.

use crate::config::{Config, ConfigBuilder};
use crate::cycle::{self, Cycle};
use crate::engine::{Engine, Summary};
use crate::mirror::Mirror;
use crate::output::csv::{CsvWriter, RowClock};
use crate::output::summary::Ending;
use crate::script::{Run, Script};
use std::io::{IsTerminal, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

#[derive(Debug, Clone)]
pub struct PlayOptions {
    pub cycle: String,
    pub configs: Vec<PathBuf>,
    /// `--climate NAME`: a preset from `[climates]`, applied after the config files and
    /// before the `--set`s.
    pub climate: Option<String>,
    pub sets: Vec<String>,
    pub script: Option<PathBuf>,
    /// Which run of the script plays (a recorded session has one per start, restart or
    /// cycle change; [`replay_plan`] makes the options of each).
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

impl Default for PlayOptions {
    fn default() -> Self {
        Self {
            cycle: "lap".into(),
            configs: Vec::new(),
            climate: None,
            sets: Vec::new(),
            script: None,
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
    match climate {
        None => build_config(files, sets),
        Some(name) => {
            let mut all = climate_sets(files, sets, name)?;
            all.extend(sets.iter().cloned());
            build_config(files, &all)
        }
    }
}

/// The `KEY=VALUE`s of climate preset `name` from `[climates]`: the shipped ones and any a
/// config file (or a `--set climates.NAME.KEY=…`) adds.
pub fn climate_sets(files: &[PathBuf], sets: &[String], name: &str) -> Result<Vec<String>, String> {
    let cfg = build_config(files, sets)?;
    let Some(preset) = cfg.climates.get(name) else {
        let known: Vec<&str> = cfg.climates.keys().map(String::as_str).collect();
        let near = crate::cli::nearest(name, known.iter().copied())
            .map(|n| format!("did you mean `{n}`? "))
            .unwrap_or_default();
        return Err(format!(
            "--climate {name}: unknown climate; {near}presets in [climates]: {} (`cabin keys \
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

use crate::check::shown;
pub use crate::cycle::MAX_RUN_S;

/// Load the cycle a run asks for, repeated.
pub fn load_cycle(spec: &str, cycles_dir: &Path, repeat: usize) -> Result<Cycle, String> {
    if repeat == 0 {
        return Err("--repeat must be at least 1".into());
    }
    let c = cycle::load(spec, cycles_dir)?;
    let total = c.duration_s() * repeat as f64;
    if total > MAX_RUN_S {
        return Err(format!(
            "--repeat {repeat}: {repeat} × {} s = {} s is longer than the longest run, {} s",
            shown(c.duration_s()),
            shown(total),
            shown(MAX_RUN_S)
        ));
    }
    Ok(c.repeated(repeat))
}

/// The files a run reads, by the flag that names them (for the output checks): the config
/// files, the script, and what [`read_files`] finds in the config and the cycle.
fn inputs<'a>(
    opts: &'a PlayOptions,
    read: &'a [(&'static str, PathBuf)],
) -> Vec<(&'a str, &'a Path)> {
    let mut v: Vec<(&str, &Path)> = opts
        .configs
        .iter()
        .map(|p| ("--config", p.as_path()))
        .collect();
    if let Some(p) = &opts.script {
        v.push(("--script", p));
    }
    v.extend(read.iter().map(|(f, p)| (*f, p.as_path())));
    v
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

/// One run of a replay: what it is (empty for a plain run) and its options.
pub struct PlannedRun {
    pub heading: String,
    pub opts: PlayOptions,
}

/// The runs `opts` plays. A plain run or timeline is one, on `opts`' cycle. A recorded
/// session (its `--script` names its runs' cycles) is one per run, each on its cycle, over
/// the session's config files, climate and `--set`s (the command line's come after them),
/// at the session's `--rate` unless `rate` is given, with outputs numbered from the second
/// run (`t.csv`, `t-2.csv`, … as the workbench wrote them). `cycle` is `--cycle` when given:
/// it must be the recorded one. A configuration that is not the recorded one is warned of.
pub fn replay_plan(
    opts: &PlayOptions,
    cycle: Option<&str>,
    rate: Option<f64>,
) -> Result<Vec<PlannedRun>, String> {
    let plain = || {
        Ok(vec![PlannedRun {
            heading: String::new(),
            opts: opts.clone(),
        }])
    };
    let Some(path) = &opts.script else {
        return plain();
    };
    let script = Script::load(path)?;
    if script.runs.iter().all(|r| r.cycle.is_none()) {
        return plain();
    }
    let name = path.display();
    let h = script.session.clone().unwrap_or_default();
    let n = script.runs.len();
    let mut plan = Vec::new();
    for (i, r) in script.runs.iter().enumerate() {
        let recorded = r.cycle.clone().unwrap_or_default();
        if let Some(c) = cycle
            && c != recorded
        {
            return Err(format!(
                "--cycle {c}: {name} records run {} on `{recorded}`; leave --cycle out to \
                 replay the session",
                i + 1
            ));
        }
        let mut o = opts.clone();
        o.cycle = recorded.clone();
        o.configs = h.config.iter().map(PathBuf::from).collect();
        o.configs.extend(opts.configs.iter().cloned());
        o.climate = opts.climate.clone().or_else(|| h.climate.clone());
        o.sets = h.set.clone();
        o.sets.extend(opts.sets.iter().cloned());
        if rate.is_none()
            && let Some(r) = h.rate
        {
            o.rate_hz = r;
        }
        o.script_run = i;
        let mut heading = String::new();
        if n > 1 {
            o.out = o.out.map(|p| numbered(&p, i + 1));
            o.summary = o.summary.map(|p| numbered(&p, i + 1));
            o.rerun = o.rerun.map(|m| match m.strip_prefix("save=") {
                Some(f) => format!("save={}", numbered(Path::new(f), i + 1).display()),
                None => m,
            });
            heading = format!("run {} of {n} ({}): {recorded}", i + 1, r.began);
        }
        if let Some(u) = r.until_s {
            if !heading.is_empty() {
                heading.push_str("; ");
            }
            heading.push_str(&format!(
                "left at {} s in the session, and here: the outputs stop there",
                shown(u)
            ));
        }
        plan.push(PlannedRun { heading, opts: o });
    }
    if let (Some(id), Some(first)) = (&h.config_id, plan.first()) {
        let o = &first.opts;
        let now =
            crate::script::config_id(&build_config_in(&o.configs, o.climate.as_deref(), &o.sets)?);
        if now != *id {
            crate::output::stdio::warn(&format!(
                "warning: {name}: the configuration is not the session's (config_id {now}, \
                 recorded {id}): a --config file changed, a flag was added, or cabin's \
                 defaults differ; the replay runs it but will not reproduce the session"
            ));
        }
    }
    Ok(plan)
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

pub struct PlayResult {
    pub summary: Summary,
    pub interrupted: bool,
    pub rows: u64,
}

/// Run a playback. `stop` ends it early (Ctrl-C): outputs written so far are flushed and the
/// summary covers the part that ran (and says so).
pub fn run(opts: &PlayOptions, stop: &AtomicBool) -> Result<PlayResult, String> {
    run_observed(opts, stop, None)
}

/// Check the flags given as numbers, before anything is read.
fn check_flags(opts: &PlayOptions) -> Result<(), String> {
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

/// The slowest `--pace`: a simulated second per thousand wall seconds.
pub const MIN_PACE: f64 = 1e-3;

/// [`run`], calling `observe` with the signals of every output instant (each `1/rate`
/// simulated seconds and the end), whether or not a CSV is written.
///
/// Every input is read and checked, and every output path checked, before any output is
/// opened; a failure during the run (an output that cannot be written) ends it, and the
/// summary, when it can still be written, says `"error"`.
pub fn run_observed(
    opts: &PlayOptions,
    stop: &AtomicBool,
    mut observe: Option<&mut dyn FnMut(&crate::engine::Signals)>,
) -> Result<PlayResult, String> {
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
            let s = Script::load(p)?;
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
        None => Run::default(),
    };
    // A recorded run left before the cycle's end stops where it was left.
    let until_steps = script.until_s.map(|u| (u / cfg.sim.dt_s).round() as u64);
    if let Some(e) = script.events.iter().find(|e| e.time_s > cycle.duration_s()) {
        crate::output::stdio::warn(&format!(
            "warning: {script_name}: line {}: time_s = {} is after the cycle's end ({} s); \
             changes from there on are never applied",
            e.line,
            e.time_s,
            cycle.duration_s()
        ));
    }
    let mut rerun = cfg.rerun.clone();
    if let Some(m) = &opts.rerun {
        rerun.mode = m.clone();
        rerun.validate()?;
    }
    let mode: crate::mirror::Mode = rerun
        .mode
        .parse()
        .map_err(|e| format!("--rerun {:?}: {e}", rerun.mode))?;
    let dt = cfg.sim.dt_s;
    let mut rows = if opts.out.is_some() || observe.is_some() {
        RowClock::checked("--rate", opts.rate_hz, dt)?
    } else {
        RowClock::new(opts.rate_hz, dt)
    };
    // The outputs against the inputs and each other, before any is opened.
    let read = read_files(&cfg, &opts.cycle, &opts.cycles_dir);
    let mut outputs: Vec<(&str, &Path)> = Vec::new();
    if let Some(p) = &opts.out {
        outputs.push(("--out", p));
    }
    if let Some(p) = &opts.summary {
        outputs.push(("--summary", p));
    }
    if let crate::mirror::Mode::Save(p) = &mode {
        outputs.push(("--rerun save", p));
    }
    crate::output::paths::check(&inputs(opts, &read), &outputs)?;
    let mut engine = Engine::new(cfg, cycle)?;

    // Opened now, written at the end: a missing directory or a read-only file fails here.
    let mut summary_file = match &opts.summary {
        Some(p) => Some(crate::output::paths::create("--summary", p)?),
        None => None,
    };
    let mut csv = match &opts.out {
        Some(p) => Some(CsvWriter::create("--out", p)?),
        None => None,
    };
    let mut mirror = Mirror::open(&rerun, &engine)?;
    // Threshold events (CO₂, fogging) the viewer has been told of.
    let mut logged = 0;
    if let Some(m) = mirror.as_mut() {
        m.event(0.0, format!("cycle {} start", engine.cycle().name));
        m.after_step(&engine);
    }
    let out_name = opts
        .out
        .as_ref()
        .map(|p| p.display().to_string())
        .unwrap_or_default();
    let io_err = |e: std::io::Error, rows: u64| {
        format!("--out {out_name}: {e} (the trace has its first {rows} rows, each whole)")
    };

    let start = Instant::now();
    let mut next_event = 0usize;
    let mut interrupted = false;
    let mut failure: Option<String> = None;
    let progress = opts.progress && std::io::stderr().is_terminal() && engine.end_s() / dt > 2e5;
    let mut last_progress = Instant::now();

    'run: while !engine.finished() && until_steps.is_none_or(|u| engine.steps() < u) {
        let t = engine.steps() as f64 * dt;
        while next_event < script.events.len() && event_due(script.events[next_event].time_s, t, dt)
        {
            let ev = &script.events[next_event];
            if let Err(m) = engine.apply(&ev.setting) {
                failure = Some(format!("{script_name}: line {}: {m}", ev.line));
                break 'run;
            }
            if let Some(m) = mirror.as_mut() {
                let (k, v) = (ev.setting.key(), ev.setting.value_toml());
                m.event(
                    ev.time_s,
                    format!("{k} = {v} ({script_name} line {})", ev.line),
                );
            }
            next_event += 1;
        }
        let wants_rows = csv.is_some() || observe.is_some();
        let n = if mirror.is_some() {
            1
        } else {
            let ev_s = script.events.get(next_event).map(|e| e.time_s);
            let n = run_length(engine.steps(), dt, ev_s, wants_rows.then_some(&rows));
            until_steps.map_or(n, |u| n.min(u - engine.steps()))
        };
        engine.advance_by(n);
        if engine.error().is_some() {
            // The solver stopped the run: what was written stays, the rest is marked below.
            break;
        }
        // The start of the last step run (what its signals show).
        let t = (engine.steps() - 1) as f64 * dt;
        if let Some(m) = mirror.as_mut() {
            m.after_step(&engine);
            for e in engine.new_events(&mut logged) {
                m.event(e.t_s, e.text());
            }
        }
        // Signals are assembled only for a consumer that takes them.
        if rows.take(t) && wants_rows {
            let s = engine.step_signals();
            if let Some(f) = observe.as_mut() {
                f(&s);
            }
            if let Some(w) = csv.as_mut()
                && let Err(e) = w.write(&s)
            {
                failure = Some(io_err(e, w.rows_written()));
                break;
            }
        }
        if engine.steps() & 0x3F == 0 {
            if let Some(m) = mirror.as_mut() {
                for w in m.warnings() {
                    crate::output::stdio::warn(&format!("warning: {w}"));
                }
            }
            if stop.load(Ordering::Relaxed) {
                interrupted = true;
                break;
            }
            if let Some(pace) = opts.pace {
                // Slept in short pieces, so a signal is seen within a fraction of a second.
                let due_s = engine.time_s() / pace;
                loop {
                    let left = due_s - start.elapsed().as_secs_f64();
                    if left <= 0.0 || stop.load(Ordering::Relaxed) {
                        break;
                    }
                    std::thread::sleep(Duration::from_secs_f64(left.min(0.05)));
                }
            }
            if progress && last_progress.elapsed() > Duration::from_millis(250) {
                last_progress = Instant::now();
                draw_progress(
                    engine.time_s(),
                    engine.end_s(),
                    start.elapsed().as_secs_f64(),
                );
            }
        }
    }
    // The solver's stop (a state no car reaches): the outputs say so, the exit is nonzero.
    if failure.is_none()
        && let Some(e) = engine.error()
    {
        failure = Some(e.to_string());
    }
    if !interrupted && failure.is_none() && engine.finished() {
        // The final instant, so the trace ends at the cycle's end.
        let s = engine.signals();
        if rows.take(s.time_s) {
            if let Some(f) = observe.as_mut() {
                f(&s);
            }
            if let Some(w) = csv.as_mut()
                && let Err(e) = w.write(&s)
            {
                failure = Some(io_err(e, w.rows_written()));
            }
        }
    }
    if progress {
        crate::output::stdio::progress("\r\x1b[2K");
    }
    if let Some(mut m) = mirror {
        let t = engine.time_s();
        m.after_step(&engine);
        m.event(
            t,
            if interrupted {
                format!("cycle {} interrupted", engine.cycle().name)
            } else {
                format!("cycle {} end", engine.cycle().name)
            },
        );
        // A served recording lives as long as the process: at a terminal, keep it up for a
        // viewer until Ctrl-C (scripts and pipes are not kept waiting).
        if m.serving() && !interrupted && failure.is_none() && std::io::stderr().is_terminal() {
            crate::output::stdio::warn(&format!(
                "Rerun: {}; the run is done, Ctrl-C ends serving",
                m.target
            ));
            while !stop.load(Ordering::Relaxed) {
                std::thread::sleep(Duration::from_millis(100));
            }
        }
        let (warnings, error) = m.close();
        for w in warnings {
            crate::output::stdio::warn(&format!("warning: {w}"));
        }
        // A recording cut short is an output not written: the run fails with it.
        if let Some(e) = error
            && failure.is_none()
        {
            failure = Some(e);
        }
    }
    let wall = start.elapsed().as_secs_f64();
    if let Some(w) = csv.as_mut()
        && let Err(e) = w.flush()
        && failure.is_none()
    {
        failure = Some(io_err(e, w.rows_written()));
    }
    let rows = csv.as_ref().map(|w| w.rows_written()).unwrap_or(0);
    let summary = engine.summary(wall);
    let ending = match (&failure, interrupted) {
        (Some(e), _) => Ending::Error(e.clone()),
        (None, true) => Ending::Interrupted,
        (None, false) => Ending::Complete,
    };
    if let (Some(p), Some(f)) = (&opts.summary, summary_file.as_mut()) {
        let text = crate::output::summary::to_json_ended(&summary, &ending);
        if let Err(e) = f.write_all(text.as_bytes()).and_then(|_| f.flush()) {
            // A summary cut short is no summary: none is left rather than a broken one. Only
            // a regular file is removed: `--summary /dev/full` run as root must not delete
            // the device.
            if std::fs::symlink_metadata(p).is_ok_and(|m| m.is_file()) {
                let _ = std::fs::remove_file(p);
            }
            let also = failure.map(|f| format!("; {f}")).unwrap_or_default();
            return Err(format!(
                "--summary {}: {e} (not written){also}",
                p.display()
            ));
        }
    }
    if let Some(f) = failure {
        return Err(f);
    }
    Ok(PlayResult {
        summary,
        interrupted,
        rows,
    })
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
        let due = |m: u64| event_due(e, m as f64 * dt, dt);
        end = first_true(s + 1, end, e / dt - EVENT_TOL_STEPS, due);
    }
    if let Some(r) = rows {
        // The first step a row follows, and that step included.
        let due = |j: u64| r.due(j as f64 * dt);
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
                if ev.is_some_and(|e| event_due(e, next as f64 * dt, dt))
                    || rows.is_some_and(|r| r.due((next - 1) as f64 * dt))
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
                let t = s as f64 * dt;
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
}
