//! `cabin sweep`: a grid of runs — cycles × climates × settings — on all cores, one CSV row per
//! run with its summary.

use crate::config::ConfigBuilder;
use crate::engine::Summary;
use crate::play::{self, PlayOptions};
use std::io::{IsTerminal, Write};
use std::path::PathBuf;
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
}

/// One run of the grid.
#[derive(Debug, Clone, PartialEq)]
pub struct Job {
    pub cycle: String,
    pub climate: Option<String>,
    /// The grid's `KEY=VALUE` for this run, in grid order.
    pub sets: Vec<String>,
}

/// `KEY=V1,V2,...` → (KEY, [V1, V2, ...]).
pub fn parse_grid(spec: &str) -> Result<(String, Vec<String>), String> {
    let (k, v) = spec
        .split_once('=')
        .ok_or_else(|| format!("--grid {spec}: expected KEY=V1,V2,..."))?;
    let values: Vec<String> = v
        .split(',')
        .map(|s| s.trim().to_string())
        .filter(|s| !s.is_empty())
        .collect();
    if k.trim().is_empty() || values.is_empty() {
        return Err(format!("--grid {spec}: expected KEY=V1,V2,..."));
    }
    Ok((k.trim().to_string(), values))
}

/// Every combination, cycles outermost.
pub fn jobs(o: &SweepOptions) -> Vec<Job> {
    let climates: Vec<Option<String>> = if o.climates.is_empty() {
        vec![None]
    } else {
        o.climates.iter().cloned().map(Some).collect()
    };
    let mut combos: Vec<Vec<String>> = vec![Vec::new()];
    for (k, values) in &o.grid {
        combos = combos
            .into_iter()
            .flat_map(|c| {
                values
                    .iter()
                    .map(move |v| [c.clone(), vec![format!("{k}={v}")]].concat())
            })
            .collect();
    }
    let mut out = Vec::new();
    for cycle in &o.cycles {
        for climate in &climates {
            for c in &combos {
                out.push(Job {
                    cycle: cycle.clone(),
                    climate: climate.clone(),
                    sets: c.clone(),
                });
            }
        }
    }
    out
}

/// The `--set`s a job runs with: the base ones, its climate's preset, its grid point.
fn job_sets(o: &SweepOptions, climate_sets: &[(String, Vec<String>)], j: &Job) -> Vec<String> {
    let mut s = o.sets.clone();
    if let Some(c) = &j.climate
        && let Some((_, cs)) = climate_sets.iter().find(|(n, _)| n == c)
    {
        s.extend(cs.iter().cloned());
    }
    s.extend(j.sets.iter().cloned());
    s
}

pub struct SweepResult {
    pub jobs: Vec<Job>,
    pub summaries: Vec<Summary>,
    pub wall_s: f64,
}

/// Run the grid on `jobs` threads; rows come back in grid order whatever finished first.
pub fn run(o: &SweepOptions) -> Result<SweepResult, String> {
    let base = {
        let mut b = ConfigBuilder::new();
        for f in &o.configs {
            b.file(f)?;
        }
        for s in &o.sets {
            b.set(s)?;
        }
        b.build()?
    };
    let mut climate_sets = Vec::new();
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
        climate_sets.push((
            c.clone(),
            leaves
                .into_iter()
                .map(|(k, v)| format!("{k}={v}"))
                .collect::<Vec<_>>(),
        ));
    }
    let all = jobs(o);
    if all.is_empty() {
        return Err("the sweep is empty: give at least one --cycle".into());
    }
    // Every job's config is checked (and every cycle loaded) before any runs.
    for j in &all {
        let mut b = ConfigBuilder::new();
        for f in &o.configs {
            b.file(f)?;
        }
        for s in job_sets(o, &climate_sets, j) {
            b.set(&s)?;
        }
        b.build()
            .map_err(|e| format!("{} {}: {e}", j.cycle, j.sets.join(" ")))?;
    }
    for c in &o.cycles {
        crate::cycle::load(c, &o.cycles_dir)?;
    }
    let start = std::time::Instant::now();
    let next = AtomicUsize::new(0);
    let done = AtomicUsize::new(0);
    let results: Mutex<Vec<Option<Result<Summary, String>>>> = Mutex::new(vec![None; all.len()]);
    let stop = AtomicBool::new(false);
    let threads = o.jobs.max(1).min(all.len());
    let show = o.progress && std::io::stderr().is_terminal();
    std::thread::scope(|scope| {
        for _ in 0..threads {
            scope.spawn(|| {
                loop {
                    let i = next.fetch_add(1, Ordering::Relaxed);
                    if i >= all.len() {
                        break;
                    }
                    let j = &all[i];
                    let po = PlayOptions {
                        cycle: j.cycle.clone(),
                        configs: o.configs.clone(),
                        sets: job_sets(o, &climate_sets, j),
                        cycles_dir: o.cycles_dir.clone(),
                        ..Default::default()
                    };
                    let r = play::run(&po, &stop).map(|r| r.summary);
                    if let Ok(mut v) = results.lock() {
                        v[i] = Some(r);
                    }
                    let n = done.fetch_add(1, Ordering::Relaxed) + 1;
                    if show {
                        eprint!("\r{n}/{} runs", all.len());
                    }
                }
            });
        }
    });
    if show {
        eprintln!();
    }
    let wall_s = start.elapsed().as_secs_f64();
    let summaries = results
        .into_inner()
        .map_err(|_| "a sweep worker panicked".to_string())?
        .into_iter()
        .map(|r| r.unwrap_or_else(|| Err("a run did not finish".into())))
        .collect::<Result<Vec<_>, _>>()?;
    let res = SweepResult {
        jobs: all,
        summaries,
        wall_s,
    };
    if let Some(p) = &o.out {
        let f = std::fs::File::create(p).map_err(|e| format!("{}: {e}", p.display()))?;
        let mut w = std::io::BufWriter::new(f);
        w.write_all(csv(o, &res).as_bytes())
            .map_err(|e| format!("{}: {e}", p.display()))?;
    }
    Ok(res)
}

/// One row per run: cycle, climate, the grid's values, then every summary field.
pub fn csv(o: &SweepOptions, r: &SweepResult) -> String {
    let mut fields: Vec<String> = Vec::new();
    let rows: Vec<serde_json::Map<String, serde_json::Value>> = r
        .summaries
        .iter()
        .map(|s| match serde_json::to_value(s) {
            Ok(serde_json::Value::Object(m)) => m,
            _ => serde_json::Map::new(),
        })
        .collect();
    for m in &rows {
        for k in m.keys() {
            if !fields.contains(k) && k != "cycle" {
                fields.push(k.clone());
            }
        }
    }
    let mut out = String::from("run,cycle,climate");
    for (k, _) in &o.grid {
        out.push(',');
        out.push_str(k);
    }
    for f in &fields {
        out.push(',');
        out.push_str(f);
    }
    out.push('\n');
    for (i, (j, m)) in r.jobs.iter().zip(&rows).enumerate() {
        out.push_str(&format!(
            "{},{},{}",
            i + 1,
            j.cycle,
            j.climate.as_deref().unwrap_or("")
        ));
        for s in &j.sets {
            out.push(',');
            out.push_str(s.split_once('=').map(|x| x.1).unwrap_or(""));
        }
        for f in &fields {
            out.push(',');
            match m.get(f) {
                Some(serde_json::Value::String(s)) => out.push_str(s),
                Some(serde_json::Value::Null) | None => {}
                Some(v) => out.push_str(&v.to_string()),
            }
        }
        out.push('\n');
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
        assert!(parse_grid("novalues=").is_err());
    }
}
