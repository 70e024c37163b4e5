//! `cabin compare`: the same cycle under several variants (settings, models, vehicles), run in
//! parallel, each through a `Run`, and what differs — a table of A, B, B − A and %, per-variant traces,
//! figures and a report page.
//!
//! The parts: [`run`](run()) runs the variants and writes the outputs (`runs.rs`), the table
//! (`table.rs`), the figures (`figures.rs`), the psychrometric chart (`psychrometric.rs`),
//! the verdict (`verdict.rs`), the report page (`html.rs`), the history each variant keeps
//! (`trace.rs`).

mod figures;
mod html;
mod psychrometric;
mod runs;
mod table;
mod trace;
mod verdict;

pub use figures::figures;
pub use runs::{run, run_until};
pub use table::table;
pub use trace::{FIGURE_POINTS, Probe, Ran, Stats, Trace};
pub use verdict::verdict;

use figures::*;
use html::*;
use psychrometric::*;
use table::*;

use super::svg::{Label, Mark, Series, line_chart, line_chart_marked, stacked_area};
use crate::config::{Config, ConfigBuilder};
use crate::engine::{Signals, Summary};
use crate::physics::load::Load;
use crate::physics::psychro;
use crate::run::{self, Plan, Run};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::sync::atomic::AtomicBool;

/// A named set of `KEY=VALUE` overrides.
#[derive(Debug, Clone, PartialEq)]
pub struct Variant {
    pub name: String,
    pub sets: Vec<String>,
}

impl Variant {
    /// `KEY=VALUE,KEY=VALUE`; a piece without `=` belongs to the previous value (`[1,2]`).
    pub fn parse(name: &str, spec: &str) -> Result<Variant, String> {
        let mut sets: Vec<String> = Vec::new();
        for piece in spec.split(',') {
            match sets.last_mut() {
                Some(last) if !piece.contains('=') => {
                    last.push(',');
                    last.push_str(piece);
                }
                _ => sets.push(piece.trim().to_string()),
            }
        }
        if name.is_empty() || name.contains(['/', '\\']) {
            return Err(format!("variant name `{name}` must be a plain word"));
        }
        Ok(Variant {
            name: name.to_string(),
            sets: sets.into_iter().filter(|s| !s.is_empty()).collect(),
        })
    }

    /// `NAME:KEY=VALUE,...`
    pub fn parse_named(spec: &str) -> Result<Variant, String> {
        let (name, rest) = spec
            .split_once(':')
            .ok_or_else(|| format!("--variant {spec}: expected NAME:KEY=VALUE,..."))?;
        Variant::parse(name.trim(), rest)
    }
}

#[derive(Debug, Clone, Default)]
pub struct CompareOptions {
    pub cycle: String,
    pub configs: Vec<PathBuf>,
    /// A climate preset (`--climate`): over the config files, under `sets`.
    pub climate: Option<String>,
    pub sets: Vec<String>,
    pub variants: Vec<Variant>,
    /// Times (s) for the cabin temperature and RH rows; empty: quarter points of the cycle.
    pub at_s: Vec<f64>,
    pub out: Option<PathBuf>,
    pub cycles_dir: PathBuf,
    /// Drive the cycle this many times back to back (0 or 1: once).
    pub repeat: usize,
}

/// The names of the nine loads' series (their trace columns), in `Trace::loads`'s order.
pub const LOAD_LABELS: [&str; 9] = {
    let mut n = [""; 9];
    let mut i = 0;
    while i < 9 {
        n[i] = Load::NINE[i].info().column;
        i += 1;
    }
    n
};

/// What a variant ran under: the settings a reader needs to place its numbers.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Context {
    pub t_amb_c: f64,
    pub rh_amb: f64,
    pub sun: bool,
    pub fan_kg_s: f64,
    pub ac: bool,
    pub recirc: bool,
    /// Whether the heat comes from a heat pump (an EV with `ev.heater = heat_pump`): its
    /// electricity is a compressor's, which the AC's compressor figures do not include.
    pub heat_pump: bool,
    /// The controller's set-point, °C (auto's target).
    pub setpoint_c: f64,
}

#[derive(Debug, Clone)]
pub struct VariantResult {
    pub variant: Variant,
    pub summary: Summary,
    pub trace: Trace,
    pub context: Context,
    /// Barometric pressure of the run, Pa (for the psychrometric chart's lines).
    pub summary_p_pa: f64,
    /// Whether this variant's run was stopped before its end (a signal).
    pub interrupted: bool,
}

impl VariantResult {
    /// Mean of a load over the run, W: the energy `play` reports (the solver's integrated
    /// flows) over the duration, not an average of the trace's rows (which weighs a short last
    /// step like a whole one, and samples the flows once a row).
    pub fn load_mean_w(&self, l: Load) -> f64 {
        let s = &self.summary;
        if s.duration_s > 0.0 {
            1000.0 * s.loads_kj[l] / s.duration_s
        } else {
            f64::NAN
        }
    }
}

/// One row of the difference table.
#[derive(Debug, Clone, PartialEq)]
pub struct Row {
    pub metric: String,
    pub values: Vec<f64>,
    /// What a value that is not a number means, per variant ("never", "not counted"); `—`
    /// where this says nothing.
    pub why_none: Vec<Option<&'static str>>,
}

impl Row {
    /// Variant `i`'s value as shown in `unit`, or what its absence means.
    pub fn shown(&self, i: usize, unit: &str) -> String {
        match self.why_none.get(i).copied().flatten() {
            Some(why) if !self.values[i].is_finite() => why.to_string(),
            _ => table::num(self.values[i], unit),
        }
    }
}

pub struct CompareResult {
    pub results: Vec<VariantResult>,
    pub rows: Vec<Row>,
    /// Stopped by a signal: the results cover the part that ran.
    pub interrupted: bool,
}

impl CompareResult {
    /// Where an interrupted compare's variants stopped, each by name (`A 890048.0 s, B
    /// 900992.0 s`), and whether they stopped at different simulated times: the variants
    /// run side by side and a signal finds each at its own step, so their totals then cover
    /// different lengths of the cycle and do not compare.
    pub fn stops(&self) -> (String, bool) {
        let at: Vec<f64> = self.results.iter().map(|r| r.summary.duration_s).collect();
        let text = self
            .results
            .iter()
            .zip(&at)
            .map(|(r, t)| format!("{} {t:.1} s", r.variant.name))
            .collect::<Vec<_>>()
            .join(", ");
        let differ = at.iter().any(|t| (t - at[0]).abs() > 1e-9);
        (text, differ)
    }
}
