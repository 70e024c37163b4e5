//! `cabin._native`: cabin's runs for Python. Each function takes what the command line
//! takes and returns plain columns and JSON; `cabin/__init__.py` makes the DataFrames. An
//! error is a `ValueError` carrying cabin's one-line message.

use cabin::output::csv::{COLUMNS, values};
use cabin::output::stdio::collect_warnings;
use cabin::report::shard::Shard;
use cabin::report::sweep::SweepOptions;
use cabin::run::RunOptions;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use std::path::PathBuf;
use std::sync::atomic::AtomicBool;

/// `f` on a thread of its own, off the interpreter (other Python threads run meanwhile),
/// while this thread looks for signals every 50 ms: Ctrl-C sets `stop`, which ends the run
/// as a signal ends `cabin play`'s, and once `f` has returned raises `KeyboardInterrupt`
/// (userpass16 #1: the run went on to its end holding the GIL, and only then was
/// interrupted).
fn interruptible<T: Send>(
    py: Python<'_>,
    stop: &AtomicBool,
    f: impl FnOnce() -> T + Send,
) -> PyResult<T> {
    use std::sync::atomic::Ordering;
    let done = AtomicBool::new(false);
    let me = std::thread::current();
    std::thread::scope(|scope| {
        let worker = scope.spawn(|| {
            let r = f();
            done.store(true, Ordering::SeqCst);
            me.unpark();
            r
        });
        let mut interrupted = None;
        while !done.load(Ordering::SeqCst) {
            py.detach(|| std::thread::park_timeout(std::time::Duration::from_millis(50)));
            if interrupted.is_none()
                && let Err(e) = py.check_signals()
            {
                stop.store(true, Ordering::SeqCst);
                interrupted = Some(e);
            }
        }
        let r = worker
            .join()
            .unwrap_or_else(|p| std::panic::resume_unwind(p));
        match interrupted {
            Some(e) => Err(e),
            None => Ok(r),
        }
    })
}

fn err(e: String) -> PyErr {
    PyValueError::new_err(e)
}

/// An error after warnings: both go to Python, the warnings first (the wrapper issues them
/// through `warnings`, then raises the message; they were lost; review33 #3).
fn err_after(e: String, warnings: &[String]) -> PyErr {
    PyValueError::new_err((e, warnings.to_vec()))
}

/// Run a cycle as `cabin play` does: the trace's columns (names and values, one per output
/// instant), the summary as JSON, and the names of the columns the CSV writes as whole
/// numbers (gear, flags).
#[pyfunction]
#[pyo3(signature = (cycle, configs, climate, sets, cycles_dir, rate_hz, repeat))]
#[allow(clippy::type_complexity, clippy::too_many_arguments)]
fn play(
    py: Python<'_>,
    cycle: String,
    configs: Vec<String>,
    climate: Option<String>,
    sets: Vec<String>,
    cycles_dir: String,
    rate_hz: f64,
    repeat: usize,
) -> PyResult<(
    Vec<&'static str>,
    Vec<Vec<f64>>,
    String,
    Vec<&'static str>,
    Vec<String>,
)> {
    let opts = RunOptions {
        cycle,
        configs: configs.into_iter().map(PathBuf::from).collect(),
        climate,
        sets,
        rate_hz,
        repeat,
        cycles_dir: PathBuf::from(cycles_dir),
        rerun: Some("off".into()),
        ..RunOptions::default()
    };
    let mut cols: Vec<Vec<f64>> = vec![Vec::new(); COLUMNS.len()];
    let mut observe = |s: &cabin::engine::Signals| {
        for (c, v) in cols.iter_mut().zip(values(s)) {
            c.push(v);
        }
    };
    let stop = AtomicBool::new(false);
    let (done, warnings) = interruptible(py, &stop, || {
        collect_warnings(|| cabin::play::run_observed(&opts, &stop, Some(&mut observe)))
    })?;
    let done = done.map_err(|e| err_after(e, &warnings))?;
    if let Some(why) = &done.summary.incomplete {
        return Err(err_after(why.clone(), &warnings));
    }
    let summary = serde_json::to_string(&done.summary).map_err(|e| err(e.to_string()))?;
    let names = COLUMNS.iter().map(|(n, _)| *n).collect();
    let whole = COLUMNS
        .iter()
        .filter(|(_, d)| *d == 0)
        .map(|(n, _)| *n)
        .collect();
    Ok((names, cols, summary, whole, warnings))
}

/// Run a grid as `cabin sweep` does (without `--out`): for each run, its number, cycle,
/// climate and grid values, and its summary as JSON; and the summary's columns as the
/// sweep's CSV has them (every run's, the optional ones too: an ICE-only grid has the EV
/// columns, empty).
#[pyfunction]
#[pyo3(signature = (cycles, climates, configs, sets, grid, cycles_dir, jobs))]
#[allow(clippy::type_complexity, clippy::too_many_arguments)]
fn sweep(
    py: Python<'_>,
    cycles: Vec<String>,
    climates: Vec<String>,
    configs: Vec<String>,
    sets: Vec<String>,
    grid: Vec<(String, Vec<String>)>,
    cycles_dir: String,
    jobs: usize,
) -> PyResult<(
    Vec<(usize, String, Option<String>, Vec<String>, String)>,
    Vec<String>,
    Vec<String>,
)> {
    let o = SweepOptions {
        cycles,
        climates,
        configs: configs.into_iter().map(PathBuf::from).collect(),
        sets,
        grid,
        jobs: jobs.max(1),
        out: None,
        cycles_dir: PathBuf::from(cycles_dir),
        progress: false,
        shard: Shard::default(),
    };
    for (key, values) in &o.grid {
        cabin::report::sweep::distinct(&format!("grid {key:?}"), values).map_err(err)?;
    }
    let stop = AtomicBool::new(false);
    let (r, warnings) = interruptible(py, &stop, || {
        collect_warnings(|| cabin::report::sweep::run_until(&o, &stop))
    })?;
    let r = r.map_err(|e| err_after(e, &warnings))?;
    if let Some(e) = r.errors.first() {
        return Err(err_after(e.clone(), &warnings));
    }
    let fields = r
        .summaries
        .first()
        .map(cabin::report::sweep::fields_of)
        .unwrap_or_default();
    let rows = r
        .jobs
        .iter()
        .zip(&r.summaries)
        .map(|(j, s)| {
            let values = j
                .sets
                .iter()
                .map(|kv| kv.split_once('=').map_or("", |x| x.1).to_string())
                .collect();
            let json = serde_json::to_string(s).map_err(|e| err(e.to_string()))?;
            Ok((j.run, j.cycle.clone(), j.climate.clone(), values, json))
        })
        .collect::<PyResult<_>>()?;
    Ok((rows, fields, warnings))
}

/// Every settable key: name, unit, default (as TOML writes it), what it allows, its range
/// with the defaults (when it has one), and config.toml's note.
#[pyfunction]
#[allow(clippy::type_complexity)]
fn keys() -> Vec<(
    String,
    &'static str,
    Option<String>,
    String,
    Option<(f64, f64)>,
    String,
)> {
    use cabin::cli::{Allowed, Bound};
    let value = |b: &Bound| match b {
        Bound::Fixed(x) => *x,
        Bound::Key { value, .. } => *value,
    };
    cabin::cli::keys()
        .into_iter()
        .map(|k| {
            let range = match &k.allowed {
                Allowed::Range { lo, hi } => Some((value(lo), value(hi))),
                _ => None,
            };
            (
                k.key,
                k.unit,
                k.default,
                k.allowed.to_string(),
                range,
                k.note,
            )
        })
        .collect()
}

/// `cabin keys PREFIX`'s refusal of a prefix that names nothing (a typo), with its list of
/// the sections; `None` when the prefix names something.
#[pyfunction]
fn keys_refusal(prefix: String) -> Option<String> {
    cabin::cli::listing(Some(&prefix)).err()
}

/// The drive cycles (shipped and in `cycles_dir`) with their statistics, as JSON, and a
/// warning for each file there that does not read (as `cabin cycles` warns; userpass16 #7).
#[pyfunction]
fn cycles(cycles_dir: String) -> PyResult<(String, Vec<String>)> {
    let list = cabin::cycle::list(std::path::Path::new(&cycles_dir));
    let ok: Vec<_> = list.iter().filter_map(|r| r.as_ref().ok()).collect();
    let bad = list
        .iter()
        .filter_map(|r| r.as_ref().err())
        .cloned()
        .collect();
    Ok((
        serde_json::to_string(&ok).map_err(|e| err(e.to_string()))?,
        bad,
    ))
}

#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(play, m)?)?;
    m.add_function(wrap_pyfunction!(sweep, m)?)?;
    m.add_function(wrap_pyfunction!(keys, m)?)?;
    m.add_function(wrap_pyfunction!(keys_refusal, m)?)?;
    m.add_function(wrap_pyfunction!(cycles, m)?)?;
    Ok(())
}
