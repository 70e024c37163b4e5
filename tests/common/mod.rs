//! What the suites that drive the real binary share.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// The `cabin` binary with `args`, run in `dir`.
pub fn command(dir: &Path, args: &[&str]) -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_cabin"));
    c.current_dir(dir).args(args);
    c
}

/// Run it to the end.
pub fn cabin(dir: &Path, args: &[&str]) -> Output {
    command(dir, args).output().expect("runs")
}

/// A fresh directory for one test, named after its suite, the test and this process. The
/// first call removes what earlier runs of the suite left (a test that fails, or one that
/// keeps its files, leaves its directory behind: ≈ 40 MB a run once piled up in /tmp).
pub fn tmp(name: &str) -> PathBuf {
    static SWEPT: std::sync::Once = std::sync::Once::new();
    let suite = env!("CARGO_CRATE_NAME");
    SWEPT.call_once(|| remove_stale(&format!("cabin-{suite}-")));
    let d = std::env::temp_dir().join(format!("cabin-{suite}-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Remove the temporary directories `PREFIX…-PID` of suite processes no longer running
/// (Linux: a live process has /proc/PID; elsewhere nothing is removed).
fn remove_stale(prefix: &str) {
    if !Path::new("/proc/self").exists() {
        return;
    }
    let Ok(entries) = std::fs::read_dir(std::env::temp_dir()) else {
        return;
    };
    for e in entries.flatten() {
        let name = e.file_name().to_string_lossy().into_owned();
        let pid = name.rsplit('-').next().and_then(|p| p.parse::<u32>().ok());
        if let Some(pid) = pid.filter(|_| name.starts_with(prefix))
            && pid != std::process::id()
            && !Path::new(&format!("/proc/{pid}")).exists()
        {
            let _ = std::fs::remove_dir_all(e.path());
        }
    }
}

/// A trace CSV's columns by name, every row's number in each (the `play --out` format).
pub fn trace_columns(csv: &str) -> std::collections::HashMap<String, Vec<f64>> {
    let mut lines = csv.lines();
    let head: Vec<&str> = lines.next().expect("a header").split(',').collect();
    let mut cols: Vec<Vec<f64>> = vec![Vec::new(); head.len()];
    for l in lines {
        for (c, x) in cols.iter_mut().zip(l.split(',')) {
            c.push(x.parse().expect("a number"));
        }
    }
    head.into_iter().map(String::from).zip(cols).collect()
}

/// Its standard error as text.
pub fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// It did not panic (whatever else it did).
pub fn no_panic(o: &Output) {
    let e = stderr(o);
    assert!(!e.contains("panicked"), "{e}");
}

/// A failure with a message (exit 2), not a panic, its message containing every part.
pub fn fails_with(o: &Output, parts: &[&str]) {
    let e = stderr(o);
    assert_eq!(o.status.code(), Some(2), "exit code, stderr: {e}");
    assert!(!e.contains("panicked"), "{e}");
    for p in parts {
        assert!(e.contains(p), "`{p}` not in: {e}");
    }
}

/// Send `sig` (`INT`, `TERM`, `HUP`) to a running child.
pub fn signal(child: &std::process::Child, sig: &str) {
    let ok = Command::new("kill")
        .args([&format!("-{sig}"), &child.id().to_string()])
        .status()
        .unwrap();
    assert!(ok.success());
}

/// Every line of a CSV has the header's number of fields and the text ends with a newline;
/// its number of rows.
pub fn whole_rows(csv: &str) -> usize {
    assert!(
        csv.ends_with('\n'),
        "the last row is cut: {:?}",
        csv.lines().last()
    );
    let n = csv.lines().next().unwrap().split(',').count();
    for l in csv.lines() {
        assert_eq!(l.split(',').count(), n, "{l}");
    }
    csv.lines().count() - 1
}

/// The workbench session that the record → replay tests drive (golden and tui): keys at
/// fixed steps of the lap, several at one step, every kind of setting.
pub const SESSION_PLAN: [(u64, &[cabin::tui::keymap::Action]); 5] = {
    use cabin::tui::keymap::Action;
    [
        (137, &[Action::ToggleRecirc]),
        (300, &[Action::FanUp, Action::FanUp]),
        (451, &[Action::Mode]),
        (600, &[Action::AmbientUp, Action::RhDown]),
        (777, &[Action::Convection, Action::HeatUp]),
    ]
};

/// Run `a` to the end of its cycle, pressing [`SESSION_PLAN`]'s keys at their steps.
pub fn drive_session(a: &mut cabin::tui::app::App) {
    let mut k = 0;
    loop {
        if k < SESSION_PLAN.len() && a.engine().steps() == SESSION_PLAN[k].0 {
            for act in SESSION_PLAN[k].1 {
                a.handle(*act);
            }
            k += 1;
        }
        if !a.step_once() {
            break;
        }
    }
    assert_eq!(k, SESSION_PLAN.len(), "the cycle ended before the plan did");
}

/// The engine step the workbench tests run at, s: 0.1 s (an allowed value), so that keys land
/// between the default's 1 s steps and a trace has up to ten rows a second.
pub const TUI_DT_SET: &str = "sim.dt_s=0.1";

/// The defaults with the workbench tests' step.
pub fn tui_config() -> cabin::config::Config {
    let mut b = cabin::config::ConfigBuilder::new();
    b.set(TUI_DT_SET).unwrap();
    b.build().unwrap()
}

/// The files of a record → replay test in `dir`: the live trace, the recording, the replay.
pub fn session_files(dir: &Path) -> (PathBuf, PathBuf, PathBuf) {
    (
        dir.join("live.csv"),
        dir.join("session.toml"),
        dir.join("replay.csv"),
    )
}

/// `play --script SCRIPT --out OUT --rate RATE_HZ` on the lap with the defaults (how a
/// recorded session is replayed headless).
pub fn replay(script: &Path, out: &Path, rate_hz: f64) {
    replay_with(script, out, rate_hz, &[]);
}

/// [`replay`] with `--set`s of its own after the workbench's step (a weather file, say).
pub fn replay_with(script: &Path, out: &Path, rate_hz: f64, sets: &[&str]) {
    let opts = cabin::run::RunOptions {
        cycle: "lap".into(),
        script: Some(script.to_path_buf()),
        out: Some(out.to_path_buf()),
        sets: std::iter::once(TUI_DT_SET)
            .chain(sets.iter().copied())
            .map(String::from)
            .collect(),
        rate_hz,
        cycles_dir: PathBuf::from("cycles"),
        ..Default::default()
    };
    cabin::play::run(&opts, &std::sync::atomic::AtomicBool::new(false)).unwrap();
}

/// Wait until `path` holds at least `lines` whole lines (a run under way has reached that
/// far), polling every 20 ms, for at most 60 s: a fixed sleep before a signal was too short
/// on a loaded machine (the signal came before the first row, or before the handler).
/// Returns whether it got there.
pub fn wait_for_lines(path: &Path, lines: usize) -> bool {
    let start = std::time::Instant::now();
    while start.elapsed() < std::time::Duration::from_secs(60) {
        let n = std::fs::read_to_string(path)
            .map(|s| s.matches('\n').count())
            .unwrap_or(0);
        if n >= lines {
            return true;
        }
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    false
}

/// Run the workbench `app` to its end and `play` on the lap with the same `--set`s, and
/// assert their summaries agree (all but the wall time): a headless run and a live one with
/// the same inputs give the same numbers. Returns `play`'s summary.
pub fn live_summary_equals_play(
    mut app: cabin::tui::app::App,
    sets: Vec<String>,
) -> cabin::engine::Summary {
    while app.step_once() {}
    let mut live = serde_json::to_value(app.summary.as_ref().expect("a summary")).unwrap();
    let opts = cabin::run::RunOptions {
        cycle: "lap".into(),
        sets,
        cycles_dir: PathBuf::from("cycles"),
        ..Default::default()
    };
    let r = cabin::play::run(&opts, &std::sync::atomic::AtomicBool::new(false)).unwrap();
    let mut played = serde_json::to_value(&r.summary).unwrap();
    for v in [&mut live, &mut played] {
        v.as_object_mut().unwrap().remove("wall_s");
    }
    assert_eq!(live, played);
    r.summary
}
