//! `cabin play`: a cycle (or a recorded session's runs) through a [`Run`] as fast as the
//! machine allows (or paced), with a script of settings changes, a streamed CSV and a
//! summary.

use crate::check::shown;
use crate::engine::Signals;
use crate::run::{Finished, Plan, Run, RunOptions, build_config_in, numbered};
use std::path::{Path, PathBuf};
use std::sync::atomic::AtomicBool;

/// One run of a replay: what it is (empty for a plain run) and its options.
pub struct PlannedRun {
    pub heading: String,
    pub opts: RunOptions,
}

/// The runs `opts` plays. A plain run or timeline is one, on `opts`' cycle. A recorded
/// session (its `--script` names its runs' cycles) is one per run, each on its cycle, over
/// the session's config files, climate and `--set`s (the command line's come after them),
/// at the session's `--rate` unless `rate` is given, with outputs numbered from the second
/// run (`t.csv`, `t-2.csv`, … as the workbench wrote them). `cycle` is `--cycle` when given:
/// it must be the recorded one. A configuration that is not the recorded one is warned of.
pub fn replay_plan(
    opts: &RunOptions,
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
    let script = opts.load_script(path)?;
    if script.runs.iter().all(|r| r.cycle.is_none()) {
        return plain();
    }
    let name = path.display();
    let h = script.session.clone().unwrap_or_default();
    let session_configs: Vec<PathBuf> = h.config.iter().map(PathBuf::from).collect();
    crate::run::check_session_layer(
        &session_configs,
        h.climate.as_deref(),
        &h.set,
        &format!("{name}: [session]"),
    )?;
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
        o.configs = session_configs.clone();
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
    // Every run is built of the same layers (only its cycle differs): checked once here, so a
    // bad flag is said before any run's heading is.
    let Some(first) = plan.first() else {
        return Ok(plan);
    };
    let o = &first.opts;
    let cfg = build_config_in(&o.configs, o.climate.as_deref(), &o.sets)?;
    if n > 1 {
        check_numbered(&plan, &cfg, path)?;
    }
    if let Some(id) = &h.config_id {
        let now = crate::script::config_id(&cfg);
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

/// Every run's outputs (numbered from the second: `t-2.csv`) against every run's inputs, the
/// script and each other, before the first run opens any: a numbered name may be an input
/// (userpass15 #1: run 1 was written, then run 2 refused its `t-2.csv`, the cycle file).
fn check_numbered(
    plan: &[PlannedRun],
    cfg: &crate::config::Config,
    script: &Path,
) -> Result<(), String> {
    let mut read = Vec::new();
    for r in plan {
        read.extend(crate::run::read_files(
            cfg,
            &r.opts.cycle,
            &r.opts.cycles_dir,
        ));
    }
    let configs = plan.first().map_or(&[][..], |r| &r.opts.configs[..]);
    let mut inputs = crate::run::inputs(configs, &read);
    inputs.push(("--script", script));
    let saves: Vec<Option<PathBuf>> = plan
        .iter()
        .map(|r| {
            r.opts
                .rerun
                .as_deref()
                .and_then(|m| m.strip_prefix("save="))
                .map(PathBuf::from)
        })
        .collect();
    // Each named by its run: `--out (run 2's)` when the user typed --out t.csv.
    let labels: Vec<[String; 3]> = (1..=plan.len())
        .map(|i| ["--out", "--summary", "--rerun save"].map(|f| format!("{f} (run {i}'s)")))
        .collect();
    let mut outputs: Vec<(&str, &Path)> = Vec::new();
    for ((r, save), l) in plan.iter().zip(&saves).zip(&labels) {
        if let Some(p) = &r.opts.out {
            outputs.push((&l[0], p));
        }
        if let Some(p) = &r.opts.summary {
            outputs.push((&l[1], p));
        }
        if let Some(p) = save {
            outputs.push((&l[2], p));
        }
    }
    crate::output::paths::check(&inputs, &outputs)
}

/// Run a playback. `stop` ends it early (Ctrl-C): outputs written so far are flushed and the
/// summary covers the part that ran (and says so).
pub fn run(opts: &RunOptions, stop: &AtomicBool) -> Result<Finished, String> {
    run_observed(opts, stop, None)
}

/// [`run`], calling `observe` with the signals of every output instant (each `1/rate`
/// simulated seconds and the end), whether or not a CSV is written.
///
/// Every input is read and checked, and every output path checked, before any output is
/// opened; a failure during the run (an output that cannot be written) ends it, and the
/// summary, when it can still be written, says `"error"`.
pub fn run_observed<'a>(
    opts: &RunOptions,
    stop: &'a AtomicBool,
    observe: Option<&'a mut dyn FnMut(&Signals)>,
) -> Result<Finished, String> {
    let mut run = Run::start_with(Plan::resolve(opts)?, stop, observe)?;
    // From here to the summary the run polls `stop`; while the inputs are read and checked
    // and the outputs opened, a signal ends at once (crate::stop).
    let _watch = crate::stop::watch();
    run.run_until(f64::INFINITY);
    run.finish()
}
