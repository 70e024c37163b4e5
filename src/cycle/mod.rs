//! Drive cycles: speed against time, read from files or generated, with derived distance and
//! statistics, and sampled by the engine at any instant.

pub mod gpx;
pub mod lap;
pub mod nedc;
pub mod read;
pub mod route;
pub mod sequence;
pub mod track;

use serde::Serialize;
use std::path::{Path, PathBuf};

pub use read::CycleError;

/// The longest run, simulated seconds (about 31.7 years): a cycle (or its repetition) that is
/// longer is refused, so step counts and times stay exact and every loop over them ends.
pub const MAX_RUN_S: f64 = 1e9;

/// The fastest speed a cycle may ask for, m/s (540 km/h; as a track's `v_max_mps`).
pub const MAX_SPEED_MPS: f64 = 150.0;
/// The largest speed change between two samples a cycle may have, m/s²: 6 g, past what any
/// car reaches (a Formula 1 car brakes at about 5-6 g on its downforce; a road car's tyres
/// give about 1 g). A trace beyond it has the wrong time unit (milliseconds read as
/// seconds) or a glitch, and would be driven as given: 50,000 m/s² cost 2.7 mL of fuel in
/// 0.2 ms.
pub const MAX_ACCEL_MPS2: f64 = 6.0 * 9.806_65;

/// The steepest grade, rise over run (45°).
pub const MAX_GRADE: f64 = 1.0;

/// The largest position coordinate, m.
pub const MAX_XY_M: f64 = 1e7;

/// A drive cycle: strictly increasing times from 0, speeds ≥ 0, optional grade and geometry.
#[derive(Debug, Clone, PartialEq)]
pub struct Cycle {
    pub name: String,
    pub time_s: Vec<f64>,
    pub speed_mps: Vec<f64>,
    /// Road grade per sample (rise over run); empty means flat.
    pub grade: Vec<f64>,
    /// Position per sample, m, when the file gives it.
    pub xy_m: Option<(Vec<f64>, Vec<f64>)>,
    /// The track a generated lap runs on (its pose comes from distance along it).
    pub track: Option<track::Track>,
    /// Cumulative distance at each sample (trapezoid rule), m.
    pub distance_m: Vec<f64>,
    /// Times the samples are driven back to back (`--repeat`).
    pub laps: usize,
    /// Parked phases (at rest, engine off) as spans of a pass, s (`park:SECONDS`).
    pub parked_s: Vec<(f64, f64)>,
    /// A GPX route's elevation gain and loss over one pass, m, as gpxpy reports them
    /// (`GpxRoute::elevation_gain_loss_m`); None for other cycles.
    pub elevation_gain_loss_m: Option<(f64, f64)>,
}

/// A segment of the cycle remembered between samples (`Cycle::sample_in`); the default
/// holds none.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Segment {
    /// Start of the segment's lap, s, and the distance before it, m.
    lap_t0_s: f64,
    lap_d_m: f64,
    /// The segment's span within a pass, s (empty when none is held).
    lo_s: f64,
    hi_s: f64,
    v0_mps: f64,
    a_mps2: f64,
    d0_m: f64,
    /// Grade at the segment's start, and its change per second (linear, as the speed).
    grade: f64,
    grade_per_s: f64,
    /// The segment's index: where a search starts.
    index: usize,
}

impl Segment {
    /// Index of the segment last sampled.
    pub fn index(&self) -> usize {
        self.index
    }
}

impl Default for Segment {
    fn default() -> Self {
        Segment {
            lap_t0_s: 0.0,
            lap_d_m: 0.0,
            lo_s: f64::INFINITY,
            hi_s: f64::NEG_INFINITY,
            v0_mps: 0.0,
            a_mps2: 0.0,
            d0_m: 0.0,
            grade: 0.0,
            grade_per_s: 0.0,
            index: 0,
        }
    }
}

/// Speed and distance `tau` seconds into a segment that starts at `v0_mps` and `d0_m` with
/// constant acceleration (speed linear between samples).
#[inline(always)]
fn along(v0_mps: f64, a_mps2: f64, d0_m: f64, tau: f64) -> (f64, f64) {
    (
        v0_mps + a_mps2 * tau,
        d0_m + v0_mps * tau + 0.5 * a_mps2 * tau * tau,
    )
}

/// Where the cycle is at one instant.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct CycleSample {
    pub speed_mps: f64,
    pub accel_mps2: f64,
    pub distance_m: f64,
    pub grade: f64,
    /// How fast the grade changes here (linear between samples), 1/s.
    pub grade_per_s: f64,
    /// Index of the segment the instant falls in, and the time within the pass.
    pub index: usize,
    pub pass_t_s: f64,
}

/// Published-style statistics of a cycle.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CycleStats {
    pub name: String,
    pub duration_s: f64,
    pub distance_m: f64,
    pub max_speed_mps: f64,
    pub mean_speed_mps: f64,
    /// Share of the time spent standing (speed below 0.1 m/s), 0..1.
    pub idle_share: f64,
    pub samples: usize,
    pub source: String,
    /// A GPX route's elevation gain and loss, m, as gpxpy reports them (null for other
    /// cycles: their grades are the road's, not a log's elevations).
    pub elevation_gain_m: Option<f64>,
    pub elevation_loss_m: Option<f64>,
}

impl Cycle {
    /// Build from validated columns; fills the distance.
    pub fn new(name: impl Into<String>, time_s: Vec<f64>, speed_mps: Vec<f64>) -> Self {
        let mut c = Cycle {
            name: name.into(),
            time_s,
            speed_mps,
            grade: Vec::new(),
            xy_m: None,
            track: None,
            distance_m: Vec::new(),
            laps: 1,
            parked_s: Vec::new(),
            elevation_gain_loss_m: None,
        };
        c.fill_distance();
        c
    }

    pub fn fill_distance(&mut self) {
        let mut d = Vec::with_capacity(self.time_s.len());
        let mut acc = 0.0;
        d.push(0.0);
        for i in 1..self.time_s.len() {
            acc += 0.5
                * (self.speed_mps[i] + self.speed_mps[i - 1])
                * (self.time_s[i] - self.time_s[i - 1]);
            d.push(acc);
        }
        self.distance_m = d;
    }

    pub fn duration_s(&self) -> f64 {
        self.pass_s() * self.laps as f64
    }

    pub fn total_distance_m(&self) -> f64 {
        *self.distance_m.last().unwrap_or(&0.0) * self.laps as f64
    }

    /// The cycle driven `n` times back to back. The samples are not copied: a long
    /// repetition costs no memory.
    pub fn repeated(&self, n: usize) -> Cycle {
        let mut c = self.clone();
        c.laps = self.laps.saturating_mul(n.max(1));
        if c.laps > 1 {
            c.name = format!("{}x{}", self.name, c.laps);
        }
        c
    }

    /// Whether the instant `pass_t_s` into a pass falls in a parked phase (engine off).
    #[inline(always)]
    pub fn is_parked(&self, pass_t_s: f64) -> bool {
        self.parked_s
            .iter()
            .any(|&(a, b)| pass_t_s >= a && pass_t_s < b)
    }

    /// Duration of one pass over the samples, s.
    fn pass_s(&self) -> f64 {
        *self.time_s.last().unwrap_or(&0.0)
    }

    /// Sample at time `t_s`, starting the segment search at `hint` (the last index), so a
    /// forward-stepping caller pays O(1). Outside the cycle the end values hold, at rest.
    #[inline(always)]
    pub fn sample(&self, t_s: f64, hint: usize) -> CycleSample {
        if self.laps > 1 {
            let k = self.lap_of(t_s);
            let mut s = self.sample_pass(t_s - k as f64 * self.pass_s(), hint);
            s.distance_m += k as f64 * self.distance_m[self.distance_m.len() - 1];
            return s;
        }
        self.sample_pass(t_s, hint)
    }

    /// The lap (0-based) an instant falls in.
    #[inline(always)]
    fn lap_of(&self, t_s: f64) -> usize {
        let pass = self.pass_s();
        if self.laps == 1 || t_s < pass {
            0
        } else {
            // Truncation is the floor here (t ≥ 0), without a libm call.
            ((t_s / pass) as usize).min(self.laps - 1)
        }
    }

    /// The end of the segment `t_s` falls in (the next sample's time, in the run's time),
    /// s; infinite beyond the last sample. The speed is linear up to it: a solver step
    /// that lands there never straddles a kink of the trace.
    pub fn segment_end_s(&self, t_s: f64, hint: usize) -> f64 {
        let k = self.lap_of(t_s);
        let off = k as f64 * self.pass_s();
        let s = self.sample_pass(t_s - off, hint);
        match self.time_s.get(s.index + 1) {
            Some(&t) if t_s - off < self.pass_s() => off + t,
            _ => f64::INFINITY,
        }
    }

    /// Whether `t_s` is one of the cycle's samples (in the run's time, within 1 ns).
    pub fn is_sample_time(&self, t_s: f64, hint: usize) -> bool {
        let k = self.lap_of(t_s);
        let tp = t_s - k as f64 * self.pass_s();
        let s = self.sample_pass(tp, hint);
        [s.index, s.index + 1]
            .iter()
            .filter_map(|&i| self.time_s.get(i))
            .any(|&ts| (ts - tp).abs() <= 1e-9)
    }

    /// [`sample`](Self::sample) for a caller stepping forward that keeps `seg`: inside the
    /// segment found last, the sample is a few multiplies (no search, no lap division), with
    /// exactly `sample`'s numbers. First and last segments of a pass always take the full
    /// path, so the lap found by division cannot differ near a lap's ends.
    #[inline(always)]
    pub fn sample_in(&self, t_s: f64, seg: &mut Segment) -> CycleSample {
        let tp = t_s - seg.lap_t0_s;
        if tp >= seg.lo_s && tp < seg.hi_s {
            let (speed_mps, distance_m) = along(seg.v0_mps, seg.a_mps2, seg.d0_m, tp - seg.lo_s);
            return CycleSample {
                speed_mps,
                accel_mps2: seg.a_mps2,
                distance_m: distance_m + seg.lap_d_m,
                grade: seg.grade + seg.grade_per_s * (tp - seg.lo_s),
                grade_per_s: seg.grade_per_s,
                index: seg.index,
                pass_t_s: tp,
            };
        }
        let s = self.sample(t_s, seg.index);
        *seg = self.segment_of(t_s, &s);
        s
    }

    /// The segment a sample at `t_s` fell in, as `sample_in` keeps it.
    fn segment_of(&self, t_s: f64, s: &CycleSample) -> Segment {
        let (n, i) = (self.time_s.len(), s.index);
        if i == 0 || i + 2 >= n {
            return Segment {
                index: i,
                ..Segment::default()
            };
        }
        // The lap exactly as `sample` finds it; the rest from the sample itself.
        let k = self.lap_of(t_s);
        Segment {
            lap_t0_s: k as f64 * self.pass_s(),
            lap_d_m: k as f64 * self.distance_m[n - 1],
            lo_s: self.time_s[i],
            hi_s: self.time_s[i + 1],
            v0_mps: self.speed_mps[i],
            a_mps2: s.accel_mps2,
            d0_m: self.distance_m[i],
            grade: self.grade.get(i).copied().unwrap_or(0.0),
            grade_per_s: s.grade_per_s,
            index: i,
        }
    }

    #[inline(always)]
    fn sample_pass(&self, t_s: f64, hint: usize) -> CycleSample {
        let n = self.time_s.len();
        if t_s >= self.time_s[n - 1] {
            return CycleSample {
                speed_mps: self.speed_mps[n - 1],
                accel_mps2: 0.0,
                distance_m: self.distance_m[n - 1]
                    + self.speed_mps[n - 1] * (t_s - self.time_s[n - 1]),
                grade: self.grade.last().copied().unwrap_or(0.0),
                grade_per_s: 0.0,
                index: n - 1,
                pass_t_s: t_s,
            };
        }
        let mut i = hint.min(n - 2);
        if self.time_s[i] > t_s {
            i = self.time_s.partition_point(|&x| x <= t_s).saturating_sub(1);
        }
        while self.time_s[i + 1] <= t_s {
            i += 1;
        }
        let (t0, t1) = (self.time_s[i], self.time_s[i + 1]);
        let (v0, v1) = (self.speed_mps[i], self.speed_mps[i + 1]);
        let a = (v1 - v0) / (t1 - t0);
        let (speed_mps, distance_m) = along(v0, a, self.distance_m[i], t_s - t0);
        CycleSample {
            speed_mps,
            accel_mps2: a,
            distance_m,
            grade: self.grade.get(i).copied().unwrap_or(0.0)
                + self.grade_slope_per_s(i) * (t_s - t0),
            grade_per_s: self.grade_slope_per_s(i),
            index: i,
            pass_t_s: t_s,
        }
    }

    /// How fast the grade changes through segment `i`, 1/s: each sample's grade is the
    /// road's there (a route's is centred on the point), so between samples it is linear as
    /// the speed is, and the climb `∫ v·grade dt` is the trapezoid's, not a left sum that
    /// was 3.5 % off a hilly route's net rise (userpass6 #2). 0 without grades.
    #[inline(always)]
    fn grade_slope_per_s(&self, i: usize) -> f64 {
        match (self.grade.get(i), self.grade.get(i + 1)) {
            (Some(g0), Some(g1)) => (g1 - g0) / (self.time_s[i + 1] - self.time_s[i]),
            _ => 0.0,
        }
    }

    pub fn stats(&self, source: &str) -> CycleStats {
        let dur = self.pass_s();
        let mut idle = 0.0;
        for i in 1..self.time_s.len() {
            // Time within each segment below 0.1 m/s (linear between samples).
            let (v0, v1) = (self.speed_mps[i - 1], self.speed_mps[i]);
            let dt = self.time_s[i] - self.time_s[i - 1];
            let lim = 0.1;
            idle += if v0 < lim && v1 < lim {
                dt
            } else if v0 >= lim && v1 >= lim {
                0.0
            } else {
                dt * ((lim - v0.min(v1)) / (v0 - v1).abs())
            };
        }
        let dist = *self.distance_m.last().unwrap_or(&0.0);
        let laps = self.laps as f64;
        CycleStats {
            name: self.name.clone(),
            duration_s: dur * laps,
            distance_m: dist * laps,
            max_speed_mps: self.speed_mps.iter().cloned().fold(0.0, f64::max),
            mean_speed_mps: if dur > 0.0 { dist / dur } else { 0.0 },
            idle_share: if dur > 0.0 { idle / dur } else { 0.0 },
            samples: self.time_s.len(),
            source: source.to_string(),
            elevation_gain_m: self.elevation_gain_loss_m.map(|(u, _)| u * laps),
            elevation_loss_m: self.elevation_gain_loss_m.map(|(_, d)| d * laps),
        }
    }
}

/// A shipped cycle: its name, description and CSV text, read when loaded (microseconds).
pub struct Shipped {
    pub name: &'static str,
    pub about: &'static str,
    pub text: &'static str,
}

macro_rules! shipped {
    ($name:literal, $about:literal, $file:literal) => {
        Shipped {
            name: $name,
            about: $about,
            text: include_str!($file),
        }
    };
}

/// The shipped cycles, embedded.
pub const SHIPPED: [Shipped; 10] = [
    shipped!("udds", "EPA UDDS (FTP-72), city", "../../cycles/udds.csv"),
    shipped!(
        "ftp75",
        "EPA FTP-75 (UDDS + first 505 s)",
        "../../cycles/ftp75.csv"
    ),
    shipped!(
        "us06",
        "EPA US06 (SFTP), aggressive",
        "../../cycles/us06.csv"
    ),
    shipped!("hwfet", "EPA HWFET, highway", "../../cycles/hwfet.csv"),
    shipped!(
        "sc03",
        "EPA SC03 (SFTP), air conditioning",
        "../../cycles/sc03.csv"
    ),
    shipped!("wltc3b", "WLTC class 3b", "../../cycles/wltc3b.csv"),
    shipped!(
        "artemis_urban",
        "CADC / Artemis urban",
        "../../cycles/artemis_urban.csv"
    ),
    shipped!(
        "artemis_road",
        "CADC / Artemis rural road",
        "../../cycles/artemis_road.csv"
    ),
    shipped!(
        "artemis_motorway130",
        "CADC / Artemis motorway 130",
        "../../cycles/artemis_motorway130.csv"
    ),
    shipped!(
        "artemis_motorway150",
        "CADC / Artemis motorway 150",
        "../../cycles/artemis_motorway150.csv"
    ),
];

/// The shipped lap track definition.
pub const LAP_TOML: &str = include_str!("../../cycles/lap.toml");

/// Names every `--cycle` accepts without a path, generated ones included.
pub fn builtin_names() -> Vec<&'static str> {
    let mut v: Vec<&str> = SHIPPED.iter().map(|s| s.name).collect();
    v.push("nedc");
    v.push("lap");
    v
}

/// Load a cycle by shipped name, by a name in the user's `cycles/` folder (`NAME.csv` or
/// `NAME.txt`, e.g. the EPA's `la92.txt`), or by path; a parked phase `park:SECONDS`; or a
/// sequence of those joined by `+` (`park:1800+sc03+hwfet`).
pub fn load(spec: &str, cycles_dir: &Path) -> Result<Cycle, String> {
    if !spec.contains('+') {
        return load_one(spec, cycles_dir);
    }
    let phases: Vec<&str> = spec.split('+').map(str::trim).collect();
    if let Some(k) = phases.iter().position(|p| p.is_empty()) {
        // `udds+` or `udds++hwfet` used to say "unknown cycle ``".
        return Err(format!(
            "--cycle {spec}: phase {} of {} is empty: join cycles as `A+B` (e.g. `park:600+us06`)",
            k + 1,
            phases.len()
        ));
    }
    let parts = phases
        .iter()
        .map(|s| load_one(s, cycles_dir))
        .collect::<Result<Vec<_>, _>>()?;
    sequence::join(spec, parts)
}

/// One phase of [`load`].
fn load_one(spec: &str, cycles_dir: &Path) -> Result<Cycle, String> {
    if let Some(c) = sequence::parse_park(spec) {
        return c;
    }
    if let Some(s) = SHIPPED.iter().find(|s| s.name == spec) {
        return read::parse(s.name, s.text).map_err(|e| {
            CycleError {
                file: format!("cycles/{}.csv", s.name),
                ..e
            }
            .to_string()
        });
    }
    match spec {
        "nedc" => return Ok(nedc::nedc()),
        "lap" => {
            let t = track::TrackDef::parse("cycles/lap.toml", LAP_TOML)?;
            return lap::lap_cycle("lap", &t).map_err(|e| format!("cycles/lap.toml: {e}"));
        }
        _ => {}
    }
    let candidates: Vec<PathBuf> = if spec.contains('/') || spec.contains('.') {
        vec![PathBuf::from(spec)]
    } else {
        vec![
            cycles_dir.join(format!("{spec}.csv")),
            cycles_dir.join(format!("{spec}.txt")),
            cycles_dir.join(format!("{spec}.toml")),
            cycles_dir.join(format!("{spec}.gpx")),
        ]
    };
    for p in &candidates {
        match std::fs::metadata(p) {
            Ok(m) if m.is_dir() => {
                return Err(format!(
                    "{}: is a directory, not a cycle file (a CSV, an EPA text, a track TOML \
                     or a GPX route)",
                    p.display()
                ));
            }
            // A file, or a pipe (`--cycle <(…)`): read as one.
            Ok(_) => return load_path(p),
            // A file that is there but cannot be reached (a symbolic link's loop, a
            // directory without search permission) is not an unknown cycle.
            Err(e) if e.kind() != std::io::ErrorKind::NotFound => {
                return Err(format!("{}: {e}", p.display()));
            }
            Err(_) => {}
        }
    }
    Err(format!(
        "unknown cycle `{spec}`: not one of {} and no file {}",
        builtin_names().join(", "),
        candidates
            .iter()
            .map(|p| p.display().to_string())
            .collect::<Vec<_>>()
            .join(" or ")
    ))
}

/// The largest cycle file read, bytes (two million rows of 1 Hz CSV are about 25 MB).
pub const MAX_CYCLE_BYTES: u64 = 128 << 20;

/// Load a cycle file: a CSV or EPA text trace, a `.toml` track (driven as a lap), or a `.gpx`
/// route (its speed from the timestamps or the limits, its plane for the pose: Route::Xy).
pub fn load_path(p: &Path) -> Result<Cycle, String> {
    if p.extension().is_some_and(|e| e.eq_ignore_ascii_case("gpx")) {
        return gpx::load(p, &gpx::GpxParams::default()).map(|(c, _)| c);
    }
    let file = p.display().to_string();
    let name = p
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| file.clone());
    let text = crate::check::read_text(p, MAX_CYCLE_BYTES)?;
    if p.extension().is_some_and(|e| e == "toml") {
        let t = track::TrackDef::parse(&file, &text)?;
        return lap::lap_cycle(&name, &t).map_err(|e| format!("{file}: {e}"));
    }
    read::parse(&name, &text).map_err(|e| CycleError { file, ..e }.to_string())
}

/// The extensions a cycle file may have.
pub const CYCLE_EXTENSIONS: [&str; 4] = ["csv", "txt", "toml", "gpx"];

/// The files in `cycles_dir` with a cycle's extension (not the `weather/`, `routes/` or
/// `licenses/` folders, nor PROVENANCE.md), each with its stem, sorted.
fn cycle_files(cycles_dir: &Path) -> Vec<(PathBuf, String)> {
    let Ok(rd) = std::fs::read_dir(cycles_dir) else {
        return Vec::new();
    };
    let mut out: Vec<(PathBuf, String)> = rd
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| {
            p.is_file()
                && p.extension()
                    .is_some_and(|e| CYCLE_EXTENSIONS.iter().any(|x| e.eq_ignore_ascii_case(x)))
        })
        .map(|p| {
            let stem = p.file_stem().map(|s| s.to_string_lossy().into_owned());
            (p, stem.unwrap_or_default())
        })
        .collect();
    out.sort();
    out
}

/// The user's cycle files in `cycles_dir` that are not shipped ones, sorted.
pub fn user_files(cycles_dir: &Path) -> Vec<PathBuf> {
    cycle_files(cycles_dir)
        .into_iter()
        .filter(|(_, stem)| !builtin_names().contains(&stem.as_str()))
        .map(|(p, _)| p)
        .collect()
}

/// Every cycle `cabin cycles` lists: the shipped and generated ones, then the user's files in
/// `cycles_dir` that are not shipped ones.
pub fn list(cycles_dir: &Path) -> Vec<Result<CycleStats, String>> {
    let mut out = Vec::new();
    for name in builtin_names() {
        out.push(load(name, cycles_dir).map(|c| c.stats("shipped")));
    }
    for p in user_files(cycles_dir) {
        out.push(load_path(&p).map(|c| c.stats(&p.display().to_string())));
    }
    out.extend(shadowed(cycles_dir).iter().map(|p| Err(shadowed_note(p))));
    out
}

/// The files in `cycles_dir` named as a shipped cycle (`cycles/udds.csv`) but not its text: the
/// name runs the shipped cycle, so such a file is never read (userpass15 #5: a measured
/// variant saved as `udds.csv` ran EPA's trace, unsaid). The shipped files themselves, as a
/// checkout of cabin has them in `cycles/`, are not.
pub fn shadowed(cycles_dir: &Path) -> Vec<PathBuf> {
    cycle_files(cycles_dir)
        .into_iter()
        .filter(|(p, stem)| {
            if !builtin_names().contains(&stem.as_str()) {
                return false;
            }
            let shipped = match SHIPPED.iter().find(|s| s.name == stem) {
                Some(s) => Some(s.text.as_bytes()),
                None if stem == "lap" => Some(LAP_TOML.as_bytes()),
                None => None,
            };
            std::fs::read(p).ok().as_deref() != shipped
        })
        .map(|(p, _)| p)
        .collect()
}

/// What [`shadowed`] says of a file.
pub fn shadowed_note(p: &Path) -> String {
    let name = p
        .file_stem()
        .map(|s| s.to_string_lossy())
        .unwrap_or_default();
    format!(
        "{}: not used: `{name}` names the shipped cycle; give the file as --cycle ./{} (or \
         rename it)",
        p.display(),
        p.display()
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    fn stats(name: &str) -> CycleStats {
        load(name, Path::new("/nonexistent"))
            .unwrap()
            .stats("shipped")
    }

    /// An empty phase is named as one ("unknown cycle ``" said nothing of the `+`).
    #[test]
    fn an_empty_phase_of_a_sequence_is_named() {
        for (spec, k, n) in [("udds+", 2, 2), ("udds++hwfet", 2, 3), ("+us06", 1, 2)] {
            let e = load(spec, Path::new("/nonexistent")).unwrap_err();
            assert!(
                e.contains(&format!("phase {k} of {n} is empty")),
                "{spec}: {e}"
            );
        }
        assert!(load("udds + hwfet", Path::new("/nonexistent")).is_ok());
    }

    /// A cycle file that is there but cannot be read is named with the reason, not called
    /// unknown (a symbolic link's loop said "unknown cycle … and no file"; userpass12 #9).
    #[cfg(unix)]
    #[test]
    fn a_link_loop_is_not_an_unknown_cycle() {
        let dir = std::env::temp_dir().join(format!("cabin-cycle-loop-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let (a, b) = (dir.join("l1.csv"), dir.join("l2.csv"));
        std::os::unix::fs::symlink(&b, &a).unwrap();
        std::os::unix::fs::symlink(&a, &b).unwrap();
        let e = load(a.to_str().unwrap(), Path::new("/nonexistent")).unwrap_err();
        std::fs::remove_dir_all(&dir).unwrap();
        assert!(!e.contains("unknown cycle"), "{e}");
        assert!(
            e.contains("l1.csv: ") && e.contains("symbolic links"),
            "{e}"
        );
        // A file that is not there is still an unknown cycle.
        let e = load("./nosuch.csv", Path::new("/nonexistent")).unwrap_err();
        assert!(e.contains("unknown cycle `./nosuch.csv`"), "{e}");
    }

    #[test]
    fn shipped_cycles_match_published_figures() {
        // (name, duration s, distance km, max km/h) — EPA and UNECE figures (PROVENANCE.md).
        let want = [
            ("udds", 1369.0, 11.99, 91.25),
            ("hwfet", 765.0, 16.51, 96.4),
            ("us06", 600.0, 12.89, 129.2),
            ("ftp75", 1874.0, 17.77, 91.25),
            ("wltc3b", 1800.0, 23.27, 131.3),
            ("artemis_urban", 993.0, 4.87, 57.7),
            ("artemis_road", 1081.0, 17.27, 111.5),
            ("artemis_motorway130", 1067.0, 28.74, 131.8),
            ("artemis_motorway150", 1067.0, 29.55, 150.4),
        ];
        for (name, dur, km, vmax) in want {
            let s = stats(name);
            assert_eq!(s.duration_s, dur, "{name}");
            assert!(
                (s.distance_m / 1e3 - km).abs() < 0.01,
                "{name}: {} km",
                s.distance_m / 1e3
            );
            assert!(
                (s.max_speed_mps * 3.6 - vmax).abs() < 0.15,
                "{name}: {} km/h",
                s.max_speed_mps * 3.6
            );
        }
        // SC03: the EPA schedule is 596 s, 3.58 mi (5.76 km), max 54.8 mph (88.2 km/h),
        // average 21.6 mph (34.8 km/h), about 19 % idling; the shipped file pads it with idle
        // to 600 s (the car stops at 593 s), so the average is over the first 596 s.
        let c = load("sc03", Path::new("/nonexistent")).unwrap();
        let s = c.stats("shipped");
        assert_eq!(s.duration_s, 600.0);
        assert!(
            (s.distance_m / 1609.344 - 3.58).abs() < 0.005,
            "{} mi",
            s.distance_m / 1609.344
        );
        assert!((s.distance_m / 1e3 - 5.76).abs() < 0.005);
        assert!((s.max_speed_mps / 0.44704 - 54.8).abs() < 1e-6);
        let moving_end = c.time_s[c.speed_mps.iter().rposition(|&v| v > 0.0).unwrap()];
        assert!(moving_end <= 596.0, "{moving_end}");
        let mean_mph = s.distance_m / 596.0 / 0.44704;
        assert!((mean_mph - 21.6).abs() < 0.05, "{mean_mph} mph");
        assert!(
            s.idle_share > 0.17 && s.idle_share < 0.21,
            "{}",
            s.idle_share
        );
        // UDDS: EPA gives an average of 31.5 km/h (19.6 mph) and about 19 % standing.
        let u = stats("udds");
        assert!((u.mean_speed_mps * 3.6 - 31.5).abs() < 0.1);
        assert!(
            u.idle_share > 0.17 && u.idle_share < 0.20,
            "{}",
            u.idle_share
        );
    }

    #[test]
    fn sampling_is_continuous_and_integrates_to_the_distance() {
        let c = load("udds", Path::new(".")).unwrap();
        let mut hint = 0;
        let (mut d_num, mut last) = (0.0, c.sample(0.0, 0));
        let dt = 0.1;
        for k in 1..=13690 {
            let s = c.sample(k as f64 * dt, hint);
            hint = s.index;
            d_num += 0.5 * (s.speed_mps + last.speed_mps) * dt;
            assert!((s.distance_m - last.distance_m) >= -1e-9);
            last = s;
        }
        assert!((last.distance_m - c.total_distance_m()).abs() < 1e-6);
        assert!((d_num - c.total_distance_m()).abs() < 1e-6);
        // A hint past the instant still finds it.
        let s = c.sample(5.5, 1000);
        assert_eq!(s.index, 5);
    }

    #[test]
    fn repeat_concatenates() {
        let c = load("us06", Path::new(".")).unwrap();
        let r = c.repeated(3);
        assert_eq!(r.duration_s(), 1800.0);
        assert!((r.total_distance_m() - 3.0 * c.total_distance_m()).abs() < 1e-6);
        assert_eq!(r.stats("x").duration_s, 1800.0);
        // Distance runs on continuously over the joins; the second pass replays the first.
        let mut hint = 0;
        let mut last = 0.0;
        for k in 0..=18000 {
            let s = r.sample(k as f64 * 0.1, hint);
            hint = s.index;
            assert!(s.distance_m >= last - 1e-9);
            last = s.distance_m;
        }
        assert!((last - r.total_distance_m()).abs() < 1e-6);
        let (a, b) = (r.sample(123.4, 0), r.sample(723.4, 0));
        assert!((a.speed_mps - b.speed_mps).abs() < 1e-12);
        assert!((b.distance_m - a.distance_m - c.total_distance_m()).abs() < 1e-6);
    }

    /// The remembered segment gives `sample`'s numbers exactly, through lap ends, at
    /// steps that do not divide the samples, and after a jump back.
    #[test]
    fn segment_sampling_is_sample() {
        let dir = Path::new(env!("CARGO_MANIFEST_DIR"));
        for (name, laps, dt) in [
            ("udds", 3, 0.1),
            ("hwfet", 2, 0.37),
            ("us06", 1, 0.25),
            ("graded", 2, 0.3),
        ] {
            let c = if name == "graded" {
                // A grade that changes every sample: inside a segment it is linear.
                let mut c = load("hwfet", dir).unwrap();
                c.grade = (0..c.time_s.len())
                    .map(|i| 0.05 * (i as f64 * 0.7).sin())
                    .collect();
                c.repeated(laps)
            } else {
                load(name, dir).unwrap().repeated(laps)
            };
            let mut seg = Segment::default();
            let n = (c.duration_s() / dt).ceil() as u64 + 3;
            for k in 0..n {
                let t = k as f64 * dt;
                assert_eq!(c.sample_in(t, &mut seg), c.sample(t, 0), "{name} at {t} s");
            }
            for t in [5.0, 700.3, 0.0, 1e9] {
                assert_eq!(c.sample_in(t, &mut seg), c.sample(t, 0), "{name} at {t} s");
            }
        }
    }

    /// Between two samples the grade is their linear interpolation, and its rate their
    /// difference over the time between.
    #[test]
    fn the_grade_is_linear_inside_a_segment() {
        let mut c = Cycle::new("g", vec![0.0, 2.0, 4.0], vec![10.0, 10.0, 10.0]);
        c.grade = vec![0.0, 0.1, -0.1];
        let mut seg = Segment::default();
        for (t, g, rate) in [(0.5, 0.025, 0.05), (1.5, 0.075, 0.05), (3.0, 0.0, -0.1)] {
            for s in [c.sample(t, 0), c.sample_in(t, &mut seg)] {
                assert!((s.grade - g).abs() < 1e-15, "{t}: {s:?}");
                assert!((s.grade_per_s - rate).abs() < 1e-15, "{t}: {s:?}");
            }
        }
    }
}
