//! `cabin sweep`: a grid of runs — cycles × climates × settings — on all cores, one CSV row per
//! run with its summary.
//!
//! The parts: the grid and its jobs (`grid.rs`), the workers that run them, each through a
//! `Run` (`workers.rs`), the CSV's columns and rows (`rows.rs`), the `--out` file the rows
//! are appended to in order (`sink.rs`).

mod grid;
mod rows;
mod sink;
mod workers;

pub use grid::{
    Job, distinct, grid_id, grid_len, job_at, jobs, mode_per_run, parse_grid, weather_axes,
};
pub use rows::{fields_of, number};
pub use workers::run_until;

use grid::*;
use rows::*;
use sink::*;

use crate::config::{Config, ConfigBuilder};
use crate::engine::Summary;
use crate::mirror::Mode;
use crate::report::shard::{self, Fnv, ID_COLUMNS, Shard};
use crate::report::sweep_parquet;
use crate::run::{self, Finished, Plan, Run};
use std::collections::BTreeMap;
use std::io::{IsTerminal, Write};
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

#[derive(Debug, Clone, Default)]
pub struct SweepOptions {
    pub cycles: Vec<String>,
    /// Climate preset names from `[climates]` (none: the config as it is).
    pub climates: Vec<String>,
    pub configs: Vec<PathBuf>,
    pub sets: Vec<String>,
    /// Grid dimensions: (key, values).
    pub grid: Vec<(String, Vec<String>)>,
    pub jobs: usize,
    pub out: Option<PathBuf>,
    pub cycles_dir: PathBuf,
    pub progress: bool,
    /// The slice of the grid to run (default 0/1: all of it).
    pub shard: Shard,
}

pub struct SweepResult {
    /// Without `--out`: the runs that finished, in grid order, and their summaries (with
    /// `--out` they go to the file as they finish, and these are empty).
    pub jobs: Vec<Job>,
    pub summaries: Vec<Summary>,
    /// Runs in this shard of the grid.
    pub planned: usize,
    /// Runs of the shard found complete in `--out` and skipped.
    pub skipped: usize,
    /// Runs that finished in this sweep.
    pub finished: usize,
    /// The Parquet file written (`--out x.parquet`, once the shard is complete).
    pub parquet: Option<PathBuf>,
    /// Runs that failed, with why (their rows are missing).
    pub errors: Vec<String>,
    pub wall_s: f64,
    /// The grid's identity, its size, the shard.
    pub grid: String,
    pub runs: usize,
    pub shard: Shard,
}

/// Run the grid on `jobs` threads; rows come back in grid order whatever finished first. A
/// failed run is an error (see [`run_until`] for a sweep that keeps the others).
pub fn run(o: &SweepOptions) -> Result<SweepResult, String> {
    let r = run_until(o, &AtomicBool::new(false))?;
    match r.errors.first() {
        Some(e) => Err(e.clone()),
        None => Ok(r),
    }
}

/// The rows a sweep without `--out` kept, as the file would have them.
pub fn csv(o: &SweepOptions, r: &SweepResult) -> String {
    let Some(first) = r.summaries.first() else {
        return format!("{}\n", header(o, &[]));
    };
    let fields = fields_of(first);
    let mut out = header(o, &fields);
    out.push('\n');
    for (j, s) in r.jobs.iter().zip(&r.summaries) {
        out.push_str(&row(j, s, &fields, &r.grid, r.runs, r.shard));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn grid_is_the_product() {
        let o = SweepOptions {
            cycles: vec!["udds".into(), "us06".into()],
            climates: vec!["hot".into(), "cold".into()],
            grid: vec![
                parse_grid("vehicle.powertrain=ice,ev").unwrap(),
                parse_grid("hvac.ac=true,false").unwrap(),
            ],
            ..Default::default()
        };
        let j = jobs(&o);
        assert_eq!(j.len(), 16);
        assert_eq!(j[0].sets, vec!["vehicle.powertrain=ice", "hvac.ac=true"]);
        assert_eq!(j[3].sets, vec!["vehicle.powertrain=ev", "hvac.ac=false"]);
        assert_eq!(j[15].cycle, "us06");
        assert_eq!((j[0].run, j[15].run), (1, 16));
        assert!(parse_grid("novalues=").is_err());
        // A list is one value (userpass15 #4); a quoted comma stays in its value.
        let (k, v) = parse_grid("vehicle.gear_ratios=[4,2,1], [3,2,1]").unwrap();
        assert_eq!(
            (k.as_str(), v),
            (
                "vehicle.gear_ratios",
                vec!["[4,2,1]".to_string(), "[3,2,1]".into()]
            )
        );
        let (_, v) = parse_grid("weather.file=\"a,b.epw\",c.epw").unwrap();
        assert_eq!(v, vec!["\"a,b.epw\"".to_string(), "c.epw".into()]);
    }

    #[test]
    fn weather_axes_from_the_flags() {
        let v = |x: &[&str]| x.iter().map(|s| s.to_string()).collect::<Vec<_>>();
        // Every day of a year at 08:00 and 17:00: a commute, 730 starts.
        let a = weather_axes(
            &v(&["a.epw", "b.csv"]),
            &[],
            &v(&["01-01..12-31"]),
            &v(&["08:00", "17:00"]),
        )
        .unwrap();
        assert_eq!(a[0], ("weather.file".to_string(), v(&["a.epw", "b.csv"])));
        assert_eq!(a[1].0, "weather.start");
        let s = &a[1].1;
        assert_eq!(s.len(), 730);
        assert_eq!(
            &s[..3],
            &v(&["01-01T08:00", "01-01T17:00", "01-02T08:00"])[..]
        );
        assert_eq!(s[2 * 58], "02-28T08:00");
        assert_eq!(s[2 * 59], "03-01T08:00");
        assert_eq!(s[729], "12-31T17:00");
        // Across the year's end, every 7th day; single days and explicit starts.
        let a = weather_axes(
            &[],
            &v(&["07-21T14:00"]),
            &v(&["12-25..01-10/7", "06-01"]),
            &v(&["12:00"]),
        )
        .unwrap();
        assert_eq!(a.len(), 1);
        assert_eq!(
            a[0].1,
            v(&[
                "07-21T14:00",
                "12-25T12:00",
                "01-01T12:00",
                "01-08T12:00",
                "06-01T12:00"
            ])
        );
        for (starts, days, at, msg) in [
            (v(&["7-21T14:00"]), vec![], vec![], "not a start time"),
            (vec![], v(&["02-29"]), v(&["08:00"]), "no Feb 29"),
            (vec![], v(&["13-01"]), v(&["08:00"]), "not a day"),
            (vec![], v(&["01-01..01-31/0"]), v(&["08:00"]), "at least 1"),
            (vec![], v(&["01-01"]), vec![], "--days needs --at"),
            (vec![], vec![], v(&["08:00"]), "--at needs --days"),
            (vec![], v(&["01-01"]), v(&["25:00"]), "00:00 to 23:59"),
        ] {
            let e = weather_axes(&[], &starts, &days, &at).unwrap_err();
            assert!(e.contains(msg), "{e}");
        }
        assert!(weather_axes(&[], &[], &[], &[]).unwrap().is_empty());
    }

    #[test]
    fn each_runs_recording_lies_beside_the_out_file() {
        let m = |mode: &str, dir: &str| mode_per_run(mode, "run3", 4, Path::new(dir));
        assert_eq!(
            m("save=r.rrd", "out").unwrap().unwrap(),
            "save=out/r-run3.rrd"
        );
        assert_eq!(m("save=r.rrd", "").unwrap().unwrap(), "save=r-run3.rrd");
        assert_eq!(m("save", "o").unwrap().unwrap(), "save=o/cabin-run3.rrd");
        assert!(
            m("save=../r.rrd", "out")
                .unwrap_err()
                .contains("output folder")
        );
        assert_eq!(m("off", "out").unwrap(), None);
        assert!(m("serve", "out").is_err());
    }

    #[test]
    fn numbers_keep_six_significant_digits() {
        assert_eq!(number(0.1 + 0.2), "0.3");
        assert_eq!(number(12_345.678), "12345.7");
        assert_eq!(number(-0.000_123_456_78), "-0.000123457");
        assert_eq!(number(1.234_567_89e-15), "1.23457e-15");
        assert_eq!(number(250.0), "250");
        assert_eq!(number(0.0), "0");
    }
}
