//! Running the variants (each a `Run`, in parallel) and writing the report's files.

use super::*;
use crate::physics::control::ControlMode;
use crate::physics::hvac::heat_source::EvHeater;
use crate::physics::vehicle::Powertrain;

/// Run every variant (in parallel) and tabulate.
pub fn run(opts: &CompareOptions) -> Result<CompareResult, String> {
    run_until(opts, &AtomicBool::new(false))
}

/// [`run`] until `stop` is set (a signal): the variants then stop where they are, and the
/// table, traces and figures cover the part that ran (`summary.json` says
/// `"interrupted": true`).
pub fn run_until(opts: &CompareOptions, stop: &AtomicBool) -> Result<CompareResult, String> {
    check_variants(opts)?;
    let (cfgs, reruns, read) = variant_configs(opts)?;
    let cycle = run::load_cycle(&opts.cycle, &opts.cycles_dir, opts.repeat.max(1))?;
    let probe_times = probe_times(opts, cycle.duration_s());
    if let Some(dir) = &opts.out {
        check_outputs(opts, dir, &read, &reruns)?;
    }
    let (cycle, probe_times) = (&cycle, &probe_times);
    // The variants' runs poll `stop`; before them a signal ends at once (crate::stop).
    let watch = crate::stop::watch();
    let results: Vec<Result<VariantResult, String>> = std::thread::scope(|scope| {
        let handles: Vec<_> = opts
            .variants
            .iter()
            .zip(&reruns)
            .zip(cfgs)
            .map(|((v, rerun), cfg)| {
                scope.spawn(move || {
                    run_variant(opts, v, cfg, cycle, rerun.as_deref(), probe_times, stop)
                })
            })
            .collect();
        handles
            .into_iter()
            .map(|h| {
                h.join()
                    .unwrap_or_else(|_| Err("a variant's run panicked".into()))
            })
            .collect()
    });
    drop(watch);
    // Every variant that failed is named (a full disk cuts each trace short; only the
    // first was said).
    let (results, failed): (Vec<_>, Vec<_>) = results.into_iter().partition(Result::is_ok);
    if !failed.is_empty() {
        let msgs: Vec<String> = failed.into_iter().filter_map(Result::err).collect();
        return Err(msgs.join("\nerror: "));
    }
    let results: Vec<VariantResult> = results.into_iter().filter_map(Result::ok).collect();
    let interrupted = results.iter().any(|r| r.interrupted);
    let rows = table_rows(&results);
    let res = CompareResult {
        results,
        rows,
        interrupted,
    };
    if let Some(dir) = &opts.out {
        // One set: a signal while it is written lets it be finished (each file whole) rather
        // than leave a new summary.json beside no report.html, or an earlier compare's.
        let _finishing = crate::stop::finishing();
        write_outputs(dir, &opts.cycle, &res)?;
    }
    Ok(res)
}

/// The flags a compare checks before reading anything: the times, two variants at least,
/// their names different.
fn check_variants(opts: &CompareOptions) -> Result<(), String> {
    if let Some(t) = opts.at_s.iter().find(|t| !(t.is_finite() && **t >= 0.0)) {
        return Err(format!("--at {t}: times are seconds from the start, ≥ 0"));
    }
    if opts.variants.len() < 2 {
        return Err(
            "compare needs at least two variants (--a and --b, or --variant NAME:...)".into(),
        );
    }
    let mut names: Vec<&str> = opts.variants.iter().map(|v| v.name.as_str()).collect();
    names.sort();
    if names.windows(2).any(|w| w[0] == w[1]) {
        return Err("variant names must differ".into());
    }
    Ok(())
}

/// The files a run reads, by the flag that names them.
type Read = Vec<(&'static str, PathBuf)>;

/// The variants' configs, each one's own Rerun mode, and what they read.
type Built = (Vec<Config>, Vec<Option<String>>, Read);

/// Each variant's config, built once before anything runs (an error names the variant;
/// its run reads no file), its own Rerun mode when it mirrors, and what the variants read
/// (each its own weather or track, perhaps) for the output check.
fn variant_configs(opts: &CompareOptions) -> Result<Built, String> {
    let (mut cfgs, mut reruns, mut read) = (Vec::new(), Vec::new(), Vec::new());
    let preset = match &opts.climate {
        Some(name) => crate::run::climate_sets(&opts.configs, &opts.sets, name)?,
        None => Vec::new(),
    };
    let mut warned: Vec<String> = Vec::new();
    let mut modes: Vec<ControlMode> = Vec::new();
    for v in &opts.variants {
        let mut b = ConfigBuilder::new();
        for f in &opts.configs {
            b.file(f)?;
        }
        // The preset's keys named by their [climates.NAME] in messages, not as --sets.
        if let Some(name) = &opts.climate {
            for s in &preset {
                let key = s.split_once('=').map_or(s.as_str(), |(k, _)| k.trim());
                let origin = b.preset_origin(name, key);
                b.set_from(s, &origin)
                    .map_err(|e| format!("variant {}: {e}", v.name))?;
            }
        }
        let sets = collect_sets(opts, v);
        let own = format!("variant {}", v.name);
        for s in &opts.sets {
            b.set(s).map_err(|e| format!("variant {}: {e}", v.name))?;
        }
        // The variant's own keys are named as the variant's (the user wrote `--a` or
        // `--variant`, not `--set`).
        for s in &v.sets {
            b.set_from(s, &own)?;
        }
        let named = |e: String| {
            if e.starts_with(&own) {
                e
            } else {
                format!("{own}: {e}")
            }
        };
        let cfg = b.build().map_err(named)?;
        run::check_start(&cfg, &sets)?;
        // The variant's own keys warn at once, named by the variant; a shared --set is
        // weighed over every variant below.
        let mode = cfg.model.control.mode;
        let flagged = v.sets.iter().map(|s| (own.as_str(), s.as_str()));
        for w in crate::inert::warnings(&[mode], flagged) {
            if !warned.contains(&w) {
                crate::output::stdio::warn(&w);
                warned.push(w);
            }
        }
        modes.push(mode);
        cfgs.push(cfg);
    }
    // A shared --set that some variants' modes do not read: those variants are named (a
    // bare "control.mode off does not read hvac.ac" with variant B in manual, which reads it,
    // read as if it held for the whole comparison; userpass11 #23).
    for s in &opts.sets {
        let ignoring: Vec<&str> = opts
            .variants
            .iter()
            .zip(&modes)
            .filter(|(_, m)| !crate::inert::warnings(&[**m], [("--set", s.as_str())]).is_empty())
            .map(|(v, _)| v.name.as_str())
            .collect();
        if ignoring.is_empty() {
            continue;
        }
        let mut of: Vec<ControlMode> = Vec::new();
        for (v, m) in opts.variants.iter().zip(&modes) {
            if ignoring.contains(&v.name.as_str()) && !of.contains(m) {
                of.push(*m);
            }
        }
        let flag = if ignoring.len() == opts.variants.len() {
            "--set".to_string()
        } else {
            let and = if ignoring.len() == 1 {
                "variant"
            } else {
                "variants"
            };
            format!("--set (in {and} {})", ignoring.join(", "))
        };
        for w in crate::inert::warnings(&of, [(flag.as_str(), s.as_str())]) {
            crate::output::stdio::warn(&w);
        }
    }
    for (v, cfg) in opts.variants.iter().zip(&cfgs) {
        read.extend(run::read_files(cfg, &opts.cycle, &opts.cycles_dir));
        let n = opts.variants.len();
        reruns.push(
            crate::report::sweep::mode_per_run(
                &cfg.rerun.mode,
                &v.name,
                n,
                opts.out.as_deref().unwrap_or(Path::new("")),
            )
            .map_err(|e| format!("variant {}: {e}", v.name))?,
        );
    }
    Ok((cfgs, reruns, read))
}

/// The table's times, known before the runs so each variant takes its values as its rows
/// stream by: --at (those after the cycle's end warned of), or the cycle's quarter points.
fn probe_times(opts: &CompareOptions, dur: f64) -> Vec<f64> {
    for t in opts.at_s.iter().filter(|t| **t > dur) {
        crate::output::stdio::warn(&format!(
            "warning: --at {}: after the cycle's end ({} s), no row for it",
            crate::check::shown(*t),
            crate::check::rounded(dur)
        ));
    }
    if opts.at_s.is_empty() {
        [0.25, 0.5, 0.75]
            .iter()
            .map(|f| (f * dur).round())
            .collect()
    } else {
        opts.at_s.iter().copied().filter(|t| *t <= dur).collect()
    }
}

/// The report's files (and each variant's Rerun file) against the inputs, before any run;
/// the directory is made.
fn check_outputs(
    opts: &CompareOptions,
    dir: &Path,
    read: &Read,
    reruns: &[Option<String>],
) -> Result<(), String> {
    // --out names a directory: a file there (a CSV given by habit, as `play --out x.csv`) is
    // said so, not reported as "File exists".
    if dir.as_os_str() == "-" {
        return Err(
            "--out -: names a directory for the report, not standard output; give a \
             directory name"
                .into(),
        );
    }
    if dir.exists() && !dir.is_dir() {
        return Err(format!(
            "--out {}: is a file, not a directory (compare writes its report, traces and \
             figures into a directory)",
            dir.display()
        ));
    }
    // The report's own directory is made, not its parents: a typo in a path would leave a
    // tree of them (`/nonexistent/x` made `/nonexistent`), and every other output refuses a
    // missing directory.
    if !dir.is_dir() {
        let parent = dir.parent().filter(|p| !p.as_os_str().is_empty());
        if parent.is_some_and(|p| !p.is_dir()) {
            return Err(format!(
                "--out {}: no directory `{}` to make it in (create it first)",
                dir.display(),
                parent.map(|p| p.display().to_string()).unwrap_or_default()
            ));
        }
        std::fs::create_dir(dir).map_err(|e| format!("--out {}: {e}", dir.display()))?;
    }
    let inputs = crate::run::inputs(&opts.configs, read);
    let files: Vec<PathBuf> = opts
        .variants
        .iter()
        .map(|v| dir.join(format!("{}.csv", v.name)))
        .chain([dir.join("summary.json"), dir.join("report.html")])
        .chain(figure_files(&opts.variants).iter().map(|f| dir.join(f)))
        .collect();
    let mut outputs: Vec<(&str, &Path)> = files.iter().map(|p| ("--out", p.as_path())).collect();
    let saves: Vec<PathBuf> = reruns
        .iter()
        .flatten()
        .filter_map(|m| m.strip_prefix("save=").map(PathBuf::from))
        .collect();
    outputs.extend(saves.iter().map(|p| ("--rerun save", p.as_path())));
    crate::output::paths::check(&inputs, &outputs)
}

/// One variant's Run on its built config, its trace taken as the rows stream by, and
/// whether a signal stopped it.
fn run_variant(
    opts: &CompareOptions,
    v: &Variant,
    cfg: Config,
    cycle: &crate::cycle::Cycle,
    rerun: Option<&str>,
    probe_times: &[f64],
    stop: &AtomicBool,
) -> Result<VariantResult, String> {
    let p_pa = cfg.model.ambient.p_pa;
    let context = Context {
        t_amb_c: cfg.model.ambient.t_c,
        rh_amb: cfg.model.ambient.rh,
        sun: cfg.model.sun.enabled,
        fan_kg_s: cfg.model.hvac.fan_kg_s,
        ac: cfg.model.hvac.ac,
        recirc: cfg.model.hvac.recirc,
        heat_pump: cfg.model.vehicle.powertrain == Powertrain::Ev
            && cfg.model.ev.heater == EvHeater::HeatPump,
        setpoint_c: cfg.model.control.setpoint_c,
    };
    let mut plan = Plan::new(cfg, cycle.clone());
    plan.out = opts.out.as_ref().map(|d| d.join(format!("{}.csv", v.name)));
    if let Some(m) = rerun {
        plan.rerun.mode = m.to_string();
    }
    let mut trace = Trace::new(probe_times);
    let mut take = |s: &Signals| trace.push(s);
    let r = Run::start_with(plan, stop, Some(&mut take)).and_then(|mut run| {
        run.run_until(f64::INFINITY);
        run.finish()
    });
    let r = r.map_err(|e| format!("variant {}: {e}", v.name))?;
    trace.finish();
    Ok(VariantResult {
        variant: v.clone(),
        summary: r.summary,
        trace,
        context,
        summary_p_pa: p_pa,
        interrupted: r.interrupted,
    })
}

/// A variant's `--set`s: the common ones, then its own.
pub(super) fn collect_sets(opts: &CompareOptions, v: &Variant) -> Vec<String> {
    opts.sets.iter().chain(&v.sets).cloned().collect()
}

/// Every figure file [`write_outputs`] may write (as [`figures`] names them, each SVG with
/// its PNG), for the check of the outputs against the inputs before the runs.
pub(super) fn figure_files(variants: &[Variant]) -> Vec<String> {
    let mut stems: Vec<String> = ["temperatures", "humidity", "co2", "h_out"]
        .iter()
        .flat_map(|s| [s.to_string(), format!("{s}_diff")])
        .chain(["speed".to_string(), "psychrometric".to_string()])
        .collect();
    stems.extend(variants.iter().map(|v| format!("loads_{}", v.name)));
    stems
        .iter()
        .flat_map(|s| [format!("{s}.svg"), format!("{s}.png")])
        .collect()
}

pub(super) fn write_outputs(dir: &Path, cycle: &str, res: &CompareResult) -> Result<(), String> {
    // Each file whole or not at all (a full disk leaves no truncated figure or page: the
    // error names the file, and what was there before stays).
    let put = |name: &str, bytes: &[u8]| {
        crate::output::paths::write_whole("--out", &dir.join(name), |w| {
            std::io::Write::write_all(w, bytes)
        })
    };
    let w = |name: &str, text: &str| put(name, text.as_bytes());
    // summary.json: the variants' summaries and the table.
    let mut json = serde_json::json!({
        "cycle": cycle,
        "variants": res.results.iter().map(|r| {
            // Each summary marked as `play --summary` marks a stopped run's.
            let mut summary = serde_json::json!(r.summary);
            if r.interrupted {
                summary["interrupted"] = serde_json::Value::Bool(true);
            }
            serde_json::json!({ "name": r.variant.name, "sets": r.variant.sets, "summary": summary })
        }).collect::<Vec<_>>(),
        "table": res.rows.iter().map(|row| {
            let mut j = serde_json::json!({
                "metric": row.metric,
                "values": row.values.iter().map(|v| if v.is_finite() { serde_json::json!(v) } else { serde_json::Value::Null }).collect::<Vec<_>>(),
            });
            // What a null means, where the table says it ("never", "not counted").
            if !row.why_none.is_empty() {
                let why: Vec<Option<&str>> = row.values.iter().zip(&row.why_none)
                    .map(|(v, w)| if v.is_finite() { None } else { *w })
                    .collect();
                j["why_none"] = serde_json::json!(why);
            }
            j
        }).collect::<Vec<_>>(),
    });
    if res.interrupted {
        json["interrupted"] = serde_json::Value::Bool(true);
        // Each variant's own stop (its summary's duration_s), said where it is read.
        json["stopped_at_s"] = serde_json::json!(
            res.results
                .iter()
                .map(|r| (
                    r.variant.name.clone(),
                    serde_json::json!(r.summary.duration_s)
                ))
                .collect::<serde_json::Map<_, _>>()
        );
    }
    w(
        "summary.json",
        &format!(
            "{}\n",
            serde_json::to_string_pretty(&json).map_err(|e| e.to_string())?
        ),
    )?;
    let figures = figures(res);
    for (file, _, svg) in &figures {
        w(file, svg)?;
        let png = crate::report::svg::to_png(svg)?;
        put(&file.replace(".svg", ".png"), &png)?;
    }
    w("report.html", &report_html(cycle, res, &figures))?;
    Ok(())
}
