//! `cabin compare`: variants of one cycle side by side.

use super::{Fail, RunArgs, cycles_dir, out, status};
use crate::output::stdio::warn;
use crate::report::compare::{self, CompareOptions, Variant};
use crate::stop::Stop;
use clap::Args;
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Args)]
pub struct CompareArgs {
    #[command(flatten)]
    run: RunArgs,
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
    #[arg(long, value_delimiter = ',', allow_negative_numbers = true)]
    at: Vec<f64>,
    /// Drive the cycle this many times back to back.
    #[arg(long, default_value_t = 1, value_parser = super::count, allow_negative_numbers = true)]
    repeat: usize,
    /// Write per-variant CSVs, summary.json, SVG and PNG figures and report.html here.
    #[arg(long)]
    out: Option<PathBuf>,
}

pub fn run(a: CompareArgs) -> Result<ExitCode, Fail> {
    if a.repeat == 0 {
        // As `play` says it (the library takes 0 for once; a user who types 0 meant something).
        return Err(Fail::Msg("--repeat must be at least 1".into()));
    }
    // The climate preset goes under the --sets (and so under each variant's own settings).
    let (cycle, cfg, climate) = a.run.resolve();
    let mut vs = Vec::new();
    if a.a.is_some() || a.b.is_some() {
        vs.push(Variant::parse("A", a.a.as_deref().unwrap_or(""))?);
        vs.push(Variant::parse("B", a.b.as_deref().unwrap_or(""))?);
    }
    for v in &a.variants {
        vs.push(Variant::parse_named(v)?);
    }
    let dir = a.out;
    let opts = CompareOptions {
        cycle,
        configs: cfg.config,
        climate,
        sets: cfg.sets,
        variants: vs,
        at_s: a.at,
        out: dir.clone(),
        cycles_dir: cycles_dir(),
        repeat: a.repeat,
    };
    let stop = Stop::headless();
    let res = compare::run_until(&opts, stop.flag())?;
    out(&compare::table(&res))?;
    if let Some(d) = dir {
        out(&format!(
            "wrote {} (report.html, summary.json, per-variant CSVs, SVG and PNG figures)\n",
            d.display()
        ))?;
    }
    if stop.requested() && !res.interrupted {
        // The signal came after the runs, while the report was written: it was finished.
        warn(&format!(
            "stopped by {} after the runs had ended: the table and outputs are complete",
            stop.describe()
        ));
    } else if stop.requested() {
        let (at, differ) = res.stops();
        warn(&format!(
            "stopped by {}: the variants stopped at {at}; the table and outputs cover the part \
             that ran{}",
            stop.describe(),
            if differ {
                " (different lengths of the cycle: their totals do not compare)"
            } else {
                ""
            }
        ));
    }
    Ok(status(&stop))
}
