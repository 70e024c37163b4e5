//! `cabin sweep`: a grid of runs on all cores; `sweep merge` joins shards, `sweep plot`
//! draws a summary figure.

use super::{ConfigArgs, Fail, cycles_dir, out, status, threads};
use crate::output::stdio::warn;
use crate::report::sweep::{self, SweepOptions};
use crate::report::{sweep_parquet, sweep_plot};
use crate::stop::Stop;
use clap::{Args, Subcommand};
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Args)]
pub struct SweepArgs {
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
    #[arg(long, value_parser = super::count, allow_negative_numbers = true)]
    jobs: Option<usize>,
    /// The CSV of runs (default: standard output), or `x.parquet`: Parquet, written when
    /// the sweep is complete from its CSV journal `x.parquet.csv`. Rows are appended as
    /// runs finish; a rerun into the same file skips the runs already in it (resume).
    #[arg(long)]
    out: Option<PathBuf>,
    /// Run only slice I of N (I from 0: `$SLURM_ARRAY_TASK_ID/N` with `--array=0-(N-1)`,
    /// or `$JOB_COMPLETION_INDEX/N`; N written out, at most the grid's runs); `cabin sweep
    /// merge` joins the slices.
    #[arg(long, value_name = "I/N", default_value = "0/1")]
    shard: crate::report::shard::Shard,
    /// No progress line.
    #[arg(long, short)]
    quiet: bool,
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
        #[arg(long, default_value = sweep_plot::HVAC_ENERGY)]
        y: String,
        /// Columns whose values make the lines.
        #[arg(long, value_delimiter = ',', default_value = "cycle,climate")]
        by: Vec<String>,
        /// The SVG to write.
        #[arg(long, required = true)]
        out: PathBuf,
    },
}

pub fn run(a: SweepArgs) -> Result<ExitCode, Fail> {
    if a.merge.is_some() {
        // A merge or a plot polls no flag: a signal ends it at once, with its status, the
        // file it writes left as it was (crate::stop).
        let _ = Stop::headless();
    }
    match a.merge {
        Some(SweepCmd::Merge { files, out: to }) => merge(&files, &to),
        Some(SweepCmd::Plot {
            file,
            x,
            y,
            by,
            out: to,
        }) => {
            use sweep_plot::PlotOptions;
            // The figure is SVG: a `.png` or `.pdf` name got SVG inside, silently.
            if !to
                .extension()
                .is_some_and(|e| e.eq_ignore_ascii_case("svg"))
            {
                return Err(Fail::Msg(format!(
                    "--out {}: sweep plot writes an SVG figure; give the file the .svg \
                     extension",
                    to.display()
                )));
            }
            crate::output::paths::check(
                &[("plotted", file.as_path())],
                &[("--out", to.as_path())],
            )?;
            let svg = sweep_plot::figure(&file, &PlotOptions { x, y, by })?;
            crate::output::paths::write_whole("--out", &to, |w| {
                std::io::Write::write_all(w, svg.as_bytes())
            })?;
            warn(&format!("wrote {}", to.display()));
            Ok(ExitCode::SUCCESS)
        }
        None => grid(a),
    }
}

fn merge(files: &[PathBuf], to: &std::path::Path) -> Result<ExitCode, Fail> {
    let m = sweep_parquet::merge(files, to)?;
    warn(&format!(
        "merged {} runs of grid {} ({} shard{}, {} file{}) into {}",
        m.rows,
        m.grid,
        m.shards,
        if m.shards == 1 { "" } else { "s" },
        m.files,
        if m.files == 1 { "" } else { "s" },
        to.display()
    ));
    Ok(ExitCode::SUCCESS)
}

fn grid(a: SweepArgs) -> Result<ExitCode, Fail> {
    // The weather's axes first (outer), then the --grid dimensions.
    let mut axes = sweep::weather_axes(&a.weather, &a.start, &a.days, &a.at)?;
    for g in &a.grid {
        axes.push(sweep::parse_grid(g)?);
    }
    if a.jobs == Some(0) {
        return Err(Fail::Msg(
            "--jobs 0: give at least 1 worker thread (or leave it out for every core)".into(),
        ));
    }
    let jobs = threads(a.jobs);
    let quiet = a.quiet;
    let file = a.out;
    let opts = SweepOptions {
        cycles: a.cycle,
        climates: a.climate,
        configs: a.cfg.config,
        sets: a.cfg.sets,
        grid: axes,
        jobs,
        out: file.clone(),
        cycles_dir: cycles_dir(),
        progress: !quiet,
        shard: a.shard,
    };
    let stop = Stop::headless();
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
            sweep_parquet::journal(p).display()
        ));
    } else if let Some(p) = file.as_ref().filter(|p| sweep_parquet::is_parquet(p)) {
        warn(&format!(
            "{} not written: the sweep is not complete; the finished runs are in {} (rerun to resume)",
            p.display(),
            sweep_parquet::journal(p).display()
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
            "{k} run{} in {:.2} s on {} thread{}: {:.1} runs/s{}",
            if k == 1 { "" } else { "s" },
            r.wall_s,
            jobs.min(k.max(1)),
            if jobs.min(k.max(1)) == 1 { "" } else { "s" },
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
