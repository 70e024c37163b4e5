//! The workers: the jobs of the shard on `--jobs` threads, each a `Run` of built
//! parameters, with the progress line, resume and the Parquet file at the end.

use super::*;

/// `h:mm:ss`.
pub(super) fn clock(s: f64) -> String {
    let s = s.max(0.0).round() as u64;
    format!("{}:{:02}:{:02}", s / 3600, s / 60 % 60, s % 60)
}

/// [`run`] until `stop` is set (a signal): the runs under way then stop, no more start, and
/// the runs that finished are kept (and written to `--out`). A run that fails does not stop
/// the others; it is listed in `errors`. With `--out`, the runs of the shard already in the
/// file are skipped (a resume) and each new row is appended as its run finishes.
pub fn run_until(o: &SweepOptions, stop: &AtomicBool) -> Result<SweepResult, String> {
    let p = prepare(o)?;
    work(o, p, stop)
}

/// A sweep planned: every job's config checked, the cycles read, the resume found, the
/// `--out` file open. Nothing has run.
struct Prepared {
    builder: ConfigBuilder,
    presets: Vec<Preset>,
    cycles: BTreeMap<String, crate::cycle::Cycle>,
    id: Grid,
    /// Positions in the shard's to-do list → the grid's run numbers.
    todo: Vec<usize>,
    /// Each job's own Rerun mode, when it has one.
    reruns: Vec<Option<String>>,
    sink: Option<Mutex<Sink>>,
    /// The Parquet file to write at the end, and the CSV journal (or plain CSV) written.
    parquet: Option<PathBuf>,
    out_csv: Option<PathBuf>,
    skipped: usize,
}

/// Everything a sweep reads, checked before any run.
fn prepare(o: &SweepOptions) -> Result<Prepared, String> {
    if o.jobs == 0 {
        return Err("--jobs 0: give at least 1 worker thread".into());
    }
    check_dimensions(o)?;
    let builder = base_builder(o)?;
    let base = builder.build()?;
    let presets = presets(o, &base)?;
    let total = grid_len(o);
    if total == 0 {
        return Err("the sweep is empty: give at least one --cycle".into());
    }
    let shard = o.shard;
    if shard.index >= total {
        // Its file would stay empty, and a merge cannot tell an empty file from a shard that
        // never ran: refused before any file is made.
        return Err(format!(
            "--shard {shard}: the grid has {total} run{}, so shard {} would have none: use at \
             most {total} shard{}",
            if total == 1 { "" } else { "s" },
            shard.index,
            if total == 1 { "" } else { "s" },
        ));
    }
    let id = Grid {
        id: grid_id(o)?,
        runs: total,
        shard,
    };
    // The cycles' files (each part of a `+` sequence) and the base config's track, then
    // the weather files the grid and the `--set`s name.
    let mut read: Vec<(&str, PathBuf)> = o
        .cycles
        .iter()
        .flat_map(|c| run::read_files(&base, c, &o.cycles_dir))
        .filter(|(f, _)| *f != "--weather")
        .collect();
    read.extend(weather_files(o).into_iter().map(|p| ("--weather", p)));
    let inputs = run::inputs(&o.configs, &read);
    // Each cycle read once; a job takes a copy.
    let mut cycles = BTreeMap::new();
    for c in &o.cycles {
        cycles.insert(c.clone(), crate::cycle::load(c, &o.cycles_dir)?);
    }
    // A Parquet output's rows go to its CSV journal first (what resume reads).
    let parquet = o.out.clone().filter(|p| sweep_parquet::is_parquet(p));
    if let Some(p) = &parquet {
        sweep_parquet::available(p)?;
    }
    let out_csv = match &parquet {
        Some(p) => Some(sweep_parquet::journal(p)),
        None => o.out.clone(),
    };
    // What an earlier run of this shard finished is kept and skipped.
    let resumed = match &out_csv {
        Some(p) => {
            let mut outs = vec![("--out", p.as_path())];
            if let Some(q) = &parquet {
                outs.push(("--out", q.as_path()));
            }
            crate::output::paths::check(&inputs, &outs)?;
            shard::resume(p, &id.id, total, shard)?
        }
        None => shard::Resume::default(),
    };
    let mut skip = vec![false; total.div_ceil(shard.count)];
    for r in &resumed.done {
        skip[(r - 1) / shard.count] = true;
    }
    let todo: Vec<usize> = (shard.index + 1..=total)
        .step_by(shard.count)
        .filter(|r| !skip[(r - 1) / shard.count])
        .collect();
    drop(skip);
    // Every job's config is checked before any runs, and each job's own Rerun file decided.
    let mut reruns = Vec::with_capacity(todo.len());
    let mut modes = Vec::new();
    for &r in &todo {
        let j = job_at(o, r);
        let cfg = job_config(&builder, &o.sets, &presets, &j)?;
        if !modes.contains(&cfg.model.control.mode) {
            modes.push(cfg.model.control.mode);
        }
        // Start dates without a weather file mean nothing (the sun and air are the config's
        // whatever the date): the rows would differ in their label alone.
        if cfg.weather.file.is_empty() && o.grid.iter().any(|(k, _)| k == "weather.start") {
            return Err(format!(
                "run {} ({}): weather.start is a grid dimension (--start, --days/--at), but the \
                 run has no weather file: give --weather FILE (or weather.file), or leave the \
                 starts out",
                j.run, j.cycle
            ));
        }
        // Each weather file is read (and checked) once, before any run.
        cfg.weather
            .load()
            .map_err(|e| format!("run {} ({}): {e}", j.run, j.cycle))?;
        reruns.push(mode_per_run(
            &cfg.rerun.mode,
            &format!("run{}", j.run),
            total,
            &crate::mirror::mode::out_folder(o.out.as_deref()),
        )?);
    }
    // A key set or swept that no job's mode reads gives identical rows (userpass9 #2).
    let grid: Vec<String> = o
        .grid
        .iter()
        .map(|(k, vs)| format!("{k}={}", vs.join(",")))
        .collect();
    let flagged = o
        .sets
        .iter()
        .map(|s| ("--set", s.as_str()))
        .chain(grid.iter().map(|s| ("--grid", s.as_str())));
    for w in crate::inert::warnings(&modes, flagged) {
        crate::output::stdio::warn(&w);
    }
    // The CSV is opened now (a missing directory fails before any run), for appending.
    let sink = open_sink(&out_csv, resumed.header.clone(), resumed.done.len())?;
    Ok(Prepared {
        builder,
        presets,
        cycles,
        id,
        todo,
        reruns,
        sink,
        parquet,
        out_csv,
        skipped: resumed.done.len(),
    })
}

/// Each grid dimension has values and a key of its own: a key given twice would put two
/// columns of one name in the output, the later value winning in every run while the earlier
/// column still shows its own.
fn check_dimensions(o: &SweepOptions) -> Result<(), String> {
    for (i, (key, values)) in o.grid.iter().enumerate() {
        if values.is_empty() {
            return Err(format!("grid dimension `{key}` has no values"));
        }
        if o.grid[..i].iter().any(|(k, _)| k == key) {
            let weather = if key.starts_with("weather.") {
                " (--weather, --start and --days/--at are the dimensions weather.file and \
                 weather.start)"
            } else {
                ""
            };
            return Err(format!(
                "grid dimension `{key}` given twice{weather}: give all its values in one, \
                 `--grid {key}=V1,V2,...`"
            ));
        }
    }
    Ok(())
}

/// Run the prepared jobs on `o.jobs` threads until done or `stop`.
fn work(o: &SweepOptions, mut p: Prepared, stop: &AtomicBool) -> Result<SweepResult, String> {
    // The workers poll `stop` from here; while the grid is read and checked, a signal ends at
    // once (crate::stop).
    let watch = crate::stop::watch();
    let sink = p.sink.take();
    let threads = o.jobs.min(p.todo.len()).max(1);
    let shared = Shared::new(o, &p, stop, sink);
    std::thread::scope(|scope| {
        for _ in 0..threads {
            scope.spawn(|| shared.worker());
        }
    });
    if shared.show {
        crate::output::stdio::progress("\n");
    }
    let wall_s = shared.start.elapsed().as_secs_f64();
    let Shared {
        sink,
        kept,
        errors,
        finished,
        ..
    } = shared;
    let finished = finished.into_inner();
    if let Some(s) = sink {
        s.into_inner()
            .map_err(|_| "a sweep worker panicked".to_string())?
            .finish()?;
    }
    // The rows are flushed; a signal during the Parquet conversion removes its temporary
    // file and leaves the journal whole.
    drop(watch);
    let mut errors = errors
        .into_inner()
        .map_err(|_| "a sweep worker panicked".to_string())?;
    errors.sort();
    // The Parquet file once the shard is complete (a stopped or failed sweep leaves the
    // journal, which the next run resumes).
    let complete = errors.is_empty() && !stop.load(Ordering::Relaxed) && finished == p.todo.len();
    let parquet = match (&p.parquet, &p.out_csv) {
        (Some(p), Some(j)) if complete => {
            sweep_parquet::csv_to_parquet(j, p)?;
            Some(p.clone())
        }
        _ => None,
    };
    let (jobs, summaries) = whole_runs(kept)?;
    Ok(SweepResult {
        jobs,
        summaries,
        planned: p.todo.len() + p.skipped,
        skipped: p.skipped,
        finished,
        parquet,
        errors: errors.into_iter().map(|(_, e)| e).collect(),
        wall_s,
        grid: p.id.id.clone(),
        runs: p.id.runs,
        shard: p.id.shard,
    })
}

/// A job's outcome kept in memory (without `--out`), by its position in the to-do list.
type Outcome = Option<(Job, Result<Finished, String>)>;

/// What the workers share while they run: the next job to take, the counts, the rows'
/// sink (with `--out`) or the outcomes kept, the errors, the progress line.
struct Shared<'a> {
    o: &'a SweepOptions,
    p: &'a Prepared,
    stop: &'a AtomicBool,
    sink: Option<Mutex<Sink>>,
    next: AtomicUsize,
    done: AtomicUsize,
    /// Runs that finished whole (a row each).
    finished: AtomicUsize,
    /// The sink failed: no more runs start.
    abort: AtomicBool,
    kept: Mutex<Vec<Outcome>>,
    errors: Mutex<Vec<(usize, String)>>,
    start: std::time::Instant,
    shown: Mutex<std::time::Instant>,
    show: bool,
}

impl<'a> Shared<'a> {
    fn new(
        o: &'a SweepOptions,
        p: &'a Prepared,
        stop: &'a AtomicBool,
        sink: Option<Mutex<Sink>>,
    ) -> Shared<'a> {
        let kept = if sink.is_none() {
            (0..p.todo.len()).map(|_| None).collect()
        } else {
            Vec::new()
        };
        Shared {
            o,
            p,
            stop,
            sink,
            next: AtomicUsize::new(0),
            done: AtomicUsize::new(0),
            finished: AtomicUsize::new(0),
            abort: AtomicBool::new(false),
            kept: Mutex::new(kept),
            errors: Mutex::new(Vec::new()),
            start: std::time::Instant::now(),
            shown: Mutex::new(std::time::Instant::now()),
            show: o.progress && std::io::stderr().is_terminal() && !p.todo.is_empty(),
        }
    }

    /// One worker: take the next job until none is left, the stop is set or the sink
    /// failed.
    fn worker(&self) {
        let (o, p) = (self.o, self.p);
        loop {
            if self.stop.load(Ordering::Relaxed) || self.abort.load(Ordering::Relaxed) {
                break;
            }
            let pos = self.next.fetch_add(1, Ordering::Relaxed);
            if pos >= p.todo.len() {
                break;
            }
            let (j, r) = run_job(o, p, pos, self.stop);
            self.record(pos, j, r);
            let n = self.done.fetch_add(1, Ordering::Relaxed) + 1;
            if self.show {
                progress(n, p.todo.len(), p.skipped, self.start, &self.shown);
            }
        }
    }

    /// Job `pos`'s outcome: counted, its error listed, its row to the sink (or the outcome
    /// kept).
    fn record(&self, pos: usize, j: Job, r: Result<Finished, String>) {
        // A run cut short by the stop is not a row.
        let whole = matches!(&r, Ok(p) if !p.interrupted);
        if whole {
            self.finished.fetch_add(1, Ordering::Relaxed);
        }
        if let Err(e) = &r
            && let Ok(mut v) = self.errors.lock()
        {
            v.push((j.run, format!("run {} ({}): {e}", j.run, j.cycle)));
        }
        if let Some(s) = &self.sink {
            if let Ok(mut s) = s.lock() {
                let row = match &r {
                    Ok(p) if whole => Some((&j, &p.summary)),
                    _ => None,
                };
                s.done(self.o, pos, row, &self.p.id);
                if s.error.is_some() {
                    self.abort.store(true, Ordering::Relaxed);
                }
            }
        } else if let Ok(mut v) = self.kept.lock() {
            v[pos] = Some((j, r));
        }
    }
}

/// The jobs and summaries of the runs kept that finished whole, in the to-do list's order.
fn whole_runs(kept: Mutex<Vec<Outcome>>) -> Result<(Vec<Job>, Vec<Summary>), String> {
    let (mut jobs, mut summaries) = (Vec::new(), Vec::new());
    for (j, r) in kept
        .into_inner()
        .map_err(|_| "a sweep worker panicked".to_string())?
        .into_iter()
        .flatten()
    {
        if let Ok(p) = r
            && !p.interrupted
        {
            jobs.push(j);
            summaries.push(p.summary);
        }
    }
    Ok((jobs, summaries))
}

/// Job `pos` of the to-do list: its config from the built base (no file read), a copy of
/// its cycle, its own Rerun mode; run to the end or the stop.
fn run_job(
    o: &SweepOptions,
    p: &Prepared,
    pos: usize,
    stop: &AtomicBool,
) -> (Job, Result<Finished, String>) {
    let j = job_at(o, p.todo[pos]);
    let r = job_config(&p.builder, &o.sets, &p.presets, &j).and_then(|cfg| {
        let mut plan = Plan::new(cfg, p.cycles[&j.cycle].clone());
        if let Some(m) = &p.reruns[pos] {
            plan.rerun.mode = m.clone();
        }
        let mut run = Run::start_with(plan, stop, None)?;
        run.run_until(f64::INFINITY);
        run.finish()
    });
    (j, r)
}

/// The progress line after `n` of `todo` runs: a few updates a second at most (the
/// terminal is not the work).
fn progress(
    n: usize,
    todo: usize,
    skipped: usize,
    start: std::time::Instant,
    shown: &Mutex<std::time::Instant>,
) {
    let Ok(mut last) = shown.lock() else {
        return;
    };
    if last.elapsed().as_secs_f64() > 0.25 || n == todo {
        *last = std::time::Instant::now();
        let t = start.elapsed().as_secs_f64();
        let rate = n as f64 / t.max(1e-9);
        let eta = (todo - n) as f64 / rate.max(1e-12);
        crate::output::stdio::progress(&format!(
            "\r{n}/{todo} runs{}, {rate:.1} runs/s, ETA {}   ",
            if skipped > 0 {
                format!(" ({skipped} done before)")
            } else {
                String::new()
            },
            clock(eta)
        ));
    }
}

/// The climate presets the sweep names, as `KEY=VALUE`s.
fn presets(o: &SweepOptions, base: &Config) -> Result<Vec<Preset>, String> {
    let mut presets: Vec<Preset> = Vec::new();
    for c in &o.climates {
        let preset = base.climates.get(c).ok_or_else(|| {
            let known: Vec<&str> = base.climates.keys().map(String::as_str).collect();
            format!(
                "unknown climate `{c}` (presets in [climates]: {})",
                known.join(", ")
            )
        })?;
        let mut leaves = Vec::new();
        crate::config::flatten("", preset, &mut leaves);
        presets.push((
            c.clone(),
            leaves
                .into_iter()
                .map(|(k, v)| format!("{k}={v}"))
                .collect::<Vec<_>>(),
        ));
    }
    Ok(presets)
}

/// The CSV, opened before any run (a missing directory fails now), for appending.
fn open_sink(
    out_csv: &Option<PathBuf>,
    header: Option<String>,
    rows: usize,
) -> Result<Option<Mutex<Sink>>, String> {
    Ok(match out_csv {
        Some(p) => {
            let file = std::fs::OpenOptions::new()
                .create(true)
                .append(true)
                .open(p)
                .map_err(|e| format!("--out {}: {e}", p.display()))?;
            Some(Mutex::new(Sink {
                file,
                path: p.clone(),
                fields: None,
                header,
                next: 0,
                pending: BTreeMap::new(),
                error: None,
                rows,
            }))
        }
        None => None,
    })
}
