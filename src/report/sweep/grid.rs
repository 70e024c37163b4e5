//! The grid: its dimensions, its jobs (computed from their number), its identity, each
//! job's config.

use super::*;

/// One run of the grid.
#[derive(Debug, Clone, PartialEq)]
pub struct Job {
    pub cycle: String,
    pub climate: Option<String>,
    /// The grid's `KEY=VALUE` for this run, in grid order.
    pub sets: Vec<String>,
    /// Its number in the grid, from 1 (the CSV's `run`).
    pub run: usize,
}

/// `KEY=V1,V2,...` → (KEY, [V1, V2, ...]).
pub fn parse_grid(spec: &str) -> Result<(String, Vec<String>), String> {
    let (k, v) = spec
        .split_once('=')
        .ok_or_else(|| format!("--grid {spec}: expected KEY=V1,V2,..."))?;
    let values: Vec<String> = top_level(v)
        .into_iter()
        .map(|s| s.trim().to_string())
        .filter(|s| !s.is_empty())
        .collect();
    if k.trim().is_empty() || values.is_empty() {
        return Err(format!("--grid {spec}: expected KEY=V1,V2,..."));
    }
    distinct(&format!("--grid {spec}"), &values)?;
    Ok((k.trim().to_string(), values))
}

/// No value of a grid dimension given twice, as written or as the same number (1 and 1.0):
/// each of its runs would run twice, unsaid (userpass12 #13). `what` names the dimension.
pub fn distinct(what: &str, values: &[String]) -> Result<(), String> {
    let same = |a: &str, b: &str| {
        a == b || matches!((a.parse::<f64>(), b.parse::<f64>()), (Ok(x), Ok(y)) if x == y)
    };
    for (i, a) in values.iter().enumerate() {
        if let Some(b) = values[i + 1..].iter().find(|b| same(a, b)) {
            let again = if a == b {
                String::new()
            } else {
                format!(" (as {b})")
            };
            return Err(format!(
                "{what}: the value {a} is given twice{again}: its runs would run twice"
            ));
        }
    }
    Ok(())
}

/// `v` split at its commas outside brackets and quotes: a list-valued key's values stay whole
/// (`vehicle.gear_ratios=[4,2,1],[3,2,1]` is two values, as `compare` reads a list; it was
/// six, refused as "the value 2 is given twice"; userpass15 #4).
fn top_level(v: &str) -> Vec<&str> {
    let (mut out, mut depth, mut quoted, mut start) = (Vec::new(), 0i32, false, 0);
    for (i, c) in v.char_indices() {
        match c {
            '"' => quoted = !quoted,
            '[' if !quoted => depth += 1,
            ']' if !quoted => depth -= 1,
            ',' if !quoted && depth <= 0 => {
                out.push(&v[start..i]);
                start = i + 1;
            }
            _ => {}
        }
    }
    out.push(&v[start..]);
    out
}

/// The weather's grid dimensions from the sweep's flags: `weather.file` (the files), then
/// `weather.start` (the `--start`s, then each of `--days` at each of `--at`, days outer), each
/// only when given. Every start is checked here.
pub fn weather_axes(
    files: &[String],
    starts: &[String],
    days: &[String],
    at: &[String],
) -> Result<Vec<(String, Vec<String>)>, String> {
    use crate::weather::{Start, day_of_year, month_day};
    let mut axes = Vec::new();
    let files: Vec<String> = files
        .iter()
        .map(|f| f.trim().to_string())
        .filter(|f| !f.is_empty())
        .collect();
    if !files.is_empty() {
        axes.push(("weather.file".to_string(), files));
    }
    let mut all: Vec<String> = Vec::new();
    for s in starts.iter().map(|s| s.trim()).filter(|s| !s.is_empty()) {
        Start::parse(s).map_err(|e| format!("--start {e}"))?;
        all.push(s.to_string());
    }
    match (days.is_empty(), at.is_empty()) {
        (false, true) => return Err("--days needs --at: the clock times to start at".into()),
        (true, false) => return Err("--at needs --days: the days to start on".into()),
        _ => {}
    }
    let day = |d: &str, spec: &str| -> Result<u32, String> {
        let bad = || format!("--days {spec}: `{d}` is not a day MM-DD (e.g. 07-21)");
        let (m, dd) = d.trim().split_once('-').ok_or_else(bad)?;
        let (m, dd): (u32, u32) = (
            m.parse().map_err(|_| bad())?,
            dd.parse().map_err(|_| bad())?,
        );
        if (m, dd) == (2, 29) {
            return Err(format!(
                "--days {spec}: weather years have 365 days (no Feb 29)"
            ));
        }
        day_of_year(m, dd).ok_or_else(bad)
    };
    for spec in days.iter().map(|s| s.trim()).filter(|s| !s.is_empty()) {
        let (range, every) = match spec.split_once('/') {
            Some((r, n)) => {
                let n: u32 = n.trim().parse().ok().filter(|&n| n > 0).ok_or_else(|| {
                    format!("--days {spec}: `/{n}` must be a whole number of days, at least 1")
                })?;
                (r, n)
            }
            None => (spec, 1),
        };
        let (a, b) = match range.split_once("..") {
            Some((a, b)) => (day(a, spec)?, day(b, spec)?),
            None => (day(range, spec)?, day(range, spec)?),
        };
        // Across the year's end when the range ends before it starts (12-01..02-28).
        let n = (b + 365 - a) % 365 + 1;
        for k in (0..n).step_by(every as usize) {
            let (m, d) = month_day((a - 1 + k) % 365 + 1);
            for t in at.iter().map(|t| t.trim()).filter(|t| !t.is_empty()) {
                let s = format!("{m:02}-{d:02}T{t}");
                Start::parse(&s).map_err(|e| format!("--at {t}: {e}"))?;
                all.push(s);
            }
        }
    }
    if !all.is_empty() {
        axes.push(("weather.start".to_string(), all));
    }
    Ok(axes)
}

/// The weather files a sweep reads: each `weather.file` of the grid and the `--set`s.
pub(super) fn weather_files(o: &SweepOptions) -> Vec<PathBuf> {
    let unquote = |v: &str| match crate::config::parse_value(v) {
        toml::Value::String(s) => s,
        _ => v.to_string(),
    };
    let mut v: Vec<PathBuf> = Vec::new();
    for (k, vals) in &o.grid {
        if k == "weather.file" {
            v.extend(vals.iter().map(|x| PathBuf::from(unquote(x))));
        }
    }
    for s in &o.sets {
        if let Some(("weather.file", x)) = s.split_once('=').map(|(k, x)| (k.trim(), x)) {
            v.push(PathBuf::from(unquote(x.trim())));
        }
    }
    v.retain(|p| !p.as_os_str().is_empty());
    v
}

/// The number of runs in the grid: cycles × climates × each grid dimension's values.
pub fn grid_len(o: &SweepOptions) -> usize {
    o.grid
        .iter()
        .fold(o.cycles.len() * o.climates.len().max(1), |n, (_, v)| {
            n.saturating_mul(v.len())
        })
}

/// Run `run` (from 1) of the grid, cycles outermost, the last grid dimension innermost;
/// computed from its number, so a sweep of a million runs never holds the list.
pub fn job_at(o: &SweepOptions, run: usize) -> Job {
    let mut k = run - 1;
    let mut sets = vec![String::new(); o.grid.len()];
    for (d, (key, values)) in o.grid.iter().enumerate().rev() {
        sets[d] = format!("{key}={}", values[k % values.len()]);
        k /= values.len();
    }
    let nc = o.climates.len().max(1);
    let climate = o.climates.get(k % nc).cloned();
    k /= nc;
    Job {
        cycle: o.cycles[k].clone(),
        climate,
        sets,
        run,
    }
}

/// Every combination, cycles outermost.
pub fn jobs(o: &SweepOptions) -> Vec<Job> {
    (1..=grid_len(o)).map(|r| job_at(o, r)).collect()
}

/// The grid's identity (see [`shard`](super::shard)): a hash of everything that decides
/// its runs — cabin's version and its code (`CABIN_CODE_HASH`, build.rs: a hash of the
/// sources, embedded defaults, shipped cycles and locked dependencies, so rows of another
/// build's physics are never mixed in), the cycles (a cycle file's bytes too), the climates,
/// the `--config` files' bytes, the `--set`s and the grid.
pub fn grid_id(o: &SweepOptions) -> Result<String, String> {
    let mut h = Fnv::default();
    h.field(b"cabin sweep 1");
    h.field(env!("CARGO_PKG_VERSION").as_bytes());
    h.field(env!("CABIN_CODE_HASH").as_bytes());
    for c in &o.cycles {
        h.field(c.as_bytes());
        // Each file of a `+` sequence (the spec itself is no file).
        for p in c
            .split('+')
            .filter_map(|part| run::cycle_file(part.trim(), &o.cycles_dir))
        {
            h.field(&std::fs::read(&p).map_err(|e| format!("--cycle {}: {e}", p.display()))?);
        }
    }
    h.field(b"climates");
    for c in &o.climates {
        h.field(c.as_bytes());
    }
    h.field(b"configs");
    for p in &o.configs {
        h.field(&std::fs::read(p).map_err(|e| format!("--config {}: {e}", p.display()))?);
    }
    h.field(b"sets");
    for s in &o.sets {
        h.field(s.as_bytes());
    }
    h.field(b"weather");
    for p in weather_files(o) {
        h.field(&std::fs::read(&p).map_err(|e| format!("weather.file {}: {e}", p.display()))?);
    }
    h.field(b"grid");
    for (k, v) in &o.grid {
        h.field(k.as_bytes());
        for x in v {
            h.field(x.as_bytes());
        }
    }
    Ok(h.hex())
}

/// A climate preset's settings as `KEY=VALUE`s.
pub(super) type Preset = (String, Vec<String>);

/// The config files and the base `--set`s, read once: each job's config starts from it.
pub(super) fn base_builder(o: &SweepOptions) -> Result<ConfigBuilder, String> {
    let mut b = ConfigBuilder::new();
    for f in &o.configs {
        b.file(f)?;
    }
    for s in &o.sets {
        b.set(s)?;
    }
    Ok(b)
}

/// The config of one job: the files and base `--set`s (`base`), its climate's preset, the
/// base `--set`s again (`sets`: a `--set` overrides the preset, as in `play` and `compare`;
/// `base` holds them too, since a `--set` may define the preset), its grid point, each named
/// in an error as the user wrote it. Reads no file.
pub(super) fn job_config(
    base: &ConfigBuilder,
    sets: &[String],
    presets: &[Preset],
    j: &Job,
) -> Result<Config, String> {
    let mut b = base.clone();
    if let Some(c) = &j.climate
        && let Some((_, cs)) = presets.iter().find(|(n, _)| n == c)
    {
        for s in cs {
            let key = s.split_once('=').map_or(s.as_str(), |(k, _)| k.trim());
            let origin = base.preset_origin(c, key);
            b.set_from(s, &origin)?;
        }
        for s in sets {
            b.set(s)?;
        }
    }
    for s in &j.sets {
        b.set(s).map_err(|e| format!("--grid {s}: {e}"))?;
    }
    let what = [j.cycle.as_str()]
        .into_iter()
        .chain(j.climate.as_deref())
        .chain(j.sets.iter().map(String::as_str))
        .collect::<Vec<_>>()
        .join(" ");
    b.build()
        .map_err(|e| format!("run {} ({what}): {e}", j.run))
}

/// The Rerun mode of run `run` of a sweep (or a compare variant `tag`) mirroring to `mode`:
/// a file of its own, in the output folder `dir` (beside `--out`; see
/// [`save_in`](crate::mirror::mode::save_in), which refuses a name that leaves it), named
/// after the one given (`x.rrd` → `dir/x-run3.rrd`); several servers on one port cannot be,
/// so serving is refused when there is more than one run.
pub fn mode_per_run(
    mode: &str,
    tag: &str,
    runs: usize,
    dir: &Path,
) -> Result<Option<String>, String> {
    match mode.parse::<Mode>()? {
        Mode::Save(p) => {
            let p = crate::mirror::mode::save_in(dir, &p)?;
            let stem = p
                .file_stem()
                .map(|s| s.to_string_lossy().into_owned())
                .unwrap_or_default();
            let ext = p
                .extension()
                .map(|e| format!(".{}", e.to_string_lossy()))
                .unwrap_or_default();
            let file = p.with_file_name(format!("{stem}-{tag}{ext}"));
            Ok(Some(format!("save={}", file.display())))
        }
        Mode::Serve(a) if runs > 1 => Err(format!(
            "rerun.mode = serve={a}: {runs} runs cannot all serve on one port; use save=FILE.rrd \
             (a file per run) or connect"
        )),
        _ => Ok(None),
    }
}
