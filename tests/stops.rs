//! A signal stops every phase of a headless command (issue 23 item 9), not only the run
//! loop: while an input is read (a FIFO that never writes, a large route or script still
//! arriving), while a grid is checked, while an output blocks. Each test drives the real
//! binary, signals it once it is in that phase, and asserts the status the signal gives
//! during a run (130, 143), the message, and that nothing half-written is left. The bound
//! on the exit is generous (10 s, against milliseconds expected): it catches a signal
//! ignored, it measures nothing.
#![cfg(target_os = "linux")]

use crate::common::{command, no_panic, signal, stderr, tmp};
use std::fs;
use std::io::Write;
use std::path::Path;
use std::process::{Child, Output, Stdio};
use std::time::{Duration, Instant};

/// Make a FIFO at `p`.
fn mkfifo(p: &Path) {
    let ok = std::process::Command::new("mkfifo")
        .arg(p)
        .status()
        .unwrap();
    assert!(ok.success(), "mkfifo {}", p.display());
}

/// Wait until cabin's signal watcher (its thread `stop`) is running, so the signal reaches
/// cabin's handling and not the default action of a process still starting.
fn wait_ready(child: &mut Child) {
    let tasks = format!("/proc/{}/task", child.id());
    let t0 = Instant::now();
    while t0.elapsed() < Duration::from_secs(60) {
        let ready = fs::read_dir(&tasks).is_ok_and(|d| {
            d.flatten().any(|t| {
                fs::read_to_string(t.path().join("comm")).is_ok_and(|c| c.trim() == "stop")
            })
        });
        if ready {
            return;
        }
        if let Ok(Some(s)) = child.try_wait() {
            panic!("cabin ended before the signal: {s}");
        }
        std::thread::sleep(Duration::from_millis(10));
    }
    let _ = child.kill();
    panic!("cabin's signal watcher did not start");
}

/// The child's output once it has ended, at most `secs` after the signal (else it is killed
/// and the test fails: the signal was ignored).
fn ended_within(mut child: Child, secs: u64, what: &str) -> Output {
    let t0 = Instant::now();
    loop {
        match child.try_wait().unwrap() {
            Some(_) => return child.wait_with_output().unwrap(),
            None if t0.elapsed() > Duration::from_secs(secs) => {
                let _ = child.kill();
                let o = child.wait_with_output().unwrap();
                panic!(
                    "{what}: still running {secs} s after the signal: {}",
                    stderr(&o)
                );
            }
            None => std::thread::sleep(Duration::from_millis(20)),
        }
    }
}

/// `cabin args` in `d`, standard error captured.
fn spawn(d: &Path, args: &[&str]) -> Child {
    command(d, args)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap()
}

/// A weather file that is a FIFO nobody writes: the open blocks for ever, and SIGTERM
/// used to be ignored there (only SIGKILL ended it). Nothing is written.
#[test]
fn sigterm_stops_a_play_waiting_on_a_fifo_weather_file() {
    let d = tmp("fifo-weather");
    mkfifo(&d.join("w.epw"));
    let mut child = spawn(
        &d,
        &[
            "play",
            "--cycle",
            "us06",
            "--weather",
            "w.epw",
            "--out",
            "t.csv",
            "--summary",
            "s.json",
            "-q",
        ],
    );
    wait_ready(&mut child);
    // Time to reach the open (the signal would stop it as well before).
    std::thread::sleep(Duration::from_millis(300));
    signal(&child, "TERM");
    let o = ended_within(child, 10, "FIFO weather");
    no_panic(&o);
    assert_eq!(o.status.code(), Some(143), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("stopped by SIGTERM before the run"),
        "{}",
        stderr(&o)
    );
    assert!(!d.join("t.csv").exists() && !d.join("s.json").exists());
}

/// Feed `text` into the FIFO `p` from a thread and keep it open (the reader sees no end)
/// until `done` is dropped; returns once all but the pipe's buffer has been read.
fn feed_and_hold(p: &Path, text: String) -> std::sync::mpsc::Sender<()> {
    let (done, wait) = std::sync::mpsc::channel::<()>();
    let (fed, is_fed) = std::sync::mpsc::channel::<()>();
    let p = p.to_path_buf();
    std::thread::spawn(move || {
        let mut f = fs::OpenOptions::new().write(true).open(&p).unwrap();
        // The reader may stop reading (a signal): then the write fails, which is fine.
        let _ = f.write_all(text.as_bytes());
        let _ = fed.send(());
        let _ = wait.recv();
    });
    is_fed
        .recv_timeout(Duration::from_secs(120))
        .expect("the reader took the text");
    done
}

/// A large route being loaded (300,000 track points, 18 MB: more than a second to read on
/// this machine's kind): SIGINT as soon as cabin can take it ends the load with 130 and
/// nothing written. (Should the load have ended first, the run stops on it, with 130 too.)
#[test]
fn sigint_stops_a_play_loading_a_large_route() {
    let d = tmp("big-route");
    let mut text = String::from(
        "<?xml version=\"1.0\"?>\n<gpx version=\"1.1\" creator=\"test\" \
         xmlns=\"http://www.topografix.com/GPX/1/1\">\n<trk><trkseg>\n",
    );
    for i in 0..300_000 {
        let lon = 14.5 + i as f64 * 1e-5;
        text.push_str(&format!(
            "<trkpt lat=\"46.05\" lon=\"{lon:.6}\"><ele>300.0</ele></trkpt>\n"
        ));
    }
    text.push_str("</trkseg></trk></gpx>\n");
    fs::write(d.join("r.gpx"), text).unwrap();
    let mut child = spawn(&d, &["play", "--cycle", "r.gpx", "--out", "t.csv", "-q"]);
    wait_ready(&mut child);
    signal(&child, "INT");
    let o = ended_within(child, 10, "route loading");
    no_panic(&o);
    assert_eq!(o.status.code(), Some(130), "{}", stderr(&o));
    assert!(stderr(&o).contains("stopped by SIGINT"), "{}", stderr(&o));
    if stderr(&o).contains("before the run") {
        assert!(!d.join("t.csv").exists());
    }
}

/// A large script still being read (100,000 events, not yet ended): SIGTERM, 143.
#[test]
fn sigterm_stops_a_play_loading_a_large_script() {
    let d = tmp("big-script");
    let script = d.join("s.toml");
    mkfifo(&script);
    let mut child = spawn(
        &d,
        &[
            "play", "--cycle", "us06", "--script", "s.toml", "--out", "t.csv", "-q",
        ],
    );
    wait_ready(&mut child);
    let mut text = String::new();
    for i in 0..100_000 {
        text.push_str(&format!(
            "[[at]]\ntime_s = {}\nhvac.ac = {}\n",
            i as f64 * 0.005,
            i % 2 == 0
        ));
    }
    let hold = feed_and_hold(&script, text);
    signal(&child, "TERM");
    let o = ended_within(child, 10, "script loading");
    drop(hold);
    no_panic(&o);
    assert_eq!(o.status.code(), Some(143), "{}", stderr(&o));
    assert!(!d.join("t.csv").exists());
}

/// A grid of 90,000 runs: every job's configuration is checked before any runs. SIGINT
/// there (or in the first runs, on a fast machine) ends it with 130 and no rows.
#[test]
fn sigint_stops_a_sweep_checking_a_large_grid() {
    let d = tmp("big-grid");
    let fans: Vec<String> = (0..300)
        .map(|i| format!("{:.5}", 0.05 + i as f64 * 1e-4))
        .collect();
    let sets: Vec<String> = (0..300)
        .map(|i| format!("{:.3}", 18.0 + i as f64 * 0.01))
        .collect();
    let g1 = format!("hvac.fan_kg_s={}", fans.join(","));
    let g2 = format!("control.setpoint_c={}", sets.join(","));
    let mut child = spawn(
        &d,
        &[
            "sweep", "--cycle", "us06", "--grid", &g1, "--grid", &g2, "--out", "runs.csv", "-q",
        ],
    );
    wait_ready(&mut child);
    std::thread::sleep(Duration::from_millis(200));
    signal(&child, "INT");
    let o = ended_within(child, 10, "sweep checking");
    no_panic(&o);
    assert_eq!(o.status.code(), Some(130), "{}", stderr(&o));
    assert!(stderr(&o).contains("SIGINT"), "{}", stderr(&o));
    // At most the header: the runs take seconds each, none finished.
    let rows = fs::read_to_string(d.join("runs.csv")).map_or(0, |t| t.lines().count());
    assert!(rows <= 1, "{rows} lines");
}

/// A trace written into a FIFO whose reader never reads: the run blocks on a full pipe
/// inside its loop, so it cannot see the stop flag; the stop does not wait for it past 3 s:
/// 143, said so.
#[test]
fn sigterm_stops_a_play_blocked_writing_its_trace() {
    let d = tmp("fifo-trace");
    let fifo = d.join("t.csv");
    mkfifo(&fifo);
    // A reader that opens the FIFO and never reads, held until the test ends.
    let reader = std::thread::spawn(move || {
        let f = fs::File::open(&fifo).unwrap();
        std::thread::sleep(Duration::from_secs(30));
        drop(f);
    });
    let mut child = spawn(&d, &["play", "--cycle", "us06", "--out", "t.csv", "-q"]);
    wait_ready(&mut child);
    // 600 rows of some 400 bytes: the 64 kB pipe is full long before the end.
    std::thread::sleep(Duration::from_millis(1500));
    signal(&child, "TERM");
    let o = ended_within(child, 10, "trace FIFO");
    no_panic(&o);
    assert_eq!(o.status.code(), Some(143), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("stopped by SIGTERM and the run did not end within 3 s"),
        "{}",
        stderr(&o)
    );
    drop(reader);
}

/// A summary that is a FIFO nobody reads: the run opens its outputs before its first step,
/// and blocks there; SIGTERM ends it at once, 143.
#[test]
fn sigterm_stops_a_play_opening_a_fifo_summary() {
    let d = tmp("fifo-summary");
    mkfifo(&d.join("s.json"));
    let mut child = spawn(
        &d,
        &["play", "--cycle", "us06", "--summary", "s.json", "-q"],
    );
    wait_ready(&mut child);
    std::thread::sleep(Duration::from_millis(500));
    signal(&child, "TERM");
    let o = ended_within(child, 10, "summary FIFO");
    no_panic(&o);
    assert_eq!(o.status.code(), Some(143), "{}", stderr(&o));
    assert!(stderr(&o).contains("stopped by SIGTERM"), "{}", stderr(&o));
}

/// A merge writing into an output that blocks (a FIFO nobody reads): SIGTERM ends it at
/// once, 143.
#[test]
fn sigterm_stops_a_merge_blocked_on_its_output() {
    let d = tmp("fifo-merge");
    let o = crate::common::cabin(&d, &["sweep", "--cycle", "us06", "--out", "a.csv", "-q"]);
    assert!(o.status.success(), "{}", stderr(&o));
    mkfifo(&d.join("m.csv"));
    let mut child = spawn(&d, &["sweep", "merge", "a.csv", "--out", "m.csv"]);
    wait_ready(&mut child);
    std::thread::sleep(Duration::from_millis(300));
    signal(&child, "TERM");
    let o = ended_within(child, 10, "merge");
    no_panic(&o);
    assert_eq!(o.status.code(), Some(143), "{}", stderr(&o));
    assert!(stderr(&o).contains("stopped by SIGTERM"), "{}", stderr(&o));
    // The shard is as it was.
    crate::common::whole_rows(&fs::read_to_string(d.join("a.csv")).unwrap());
}

/// SIGINT while compare writes its report (the runs done, the figures being drawn): it used
/// to end at once with summary.json and some figures new, report.html not written (or an
/// earlier compare's left beside them), and "before the run, or after it: no file was being
/// written". Now the set is finished, whole, and the status still says SIGINT.
#[test]
fn sigint_while_compare_writes_its_report_finishes_the_set() {
    let d = tmp("compare-writing");
    // Ten UDDS back to back: the runs take a fraction of the figures' drawing.
    let cycle = ["udds"; 10].join("+");
    let mut child = spawn(
        &d,
        &[
            "compare",
            "--cycle",
            &cycle,
            "--a",
            "",
            "--b",
            "ambient.t_c=35",
            "--out",
            "r",
        ],
    );
    wait_ready(&mut child);
    // summary.json is the first file of the set: the report is being written from here.
    let t0 = Instant::now();
    while !d.join("r/summary.json").exists() {
        assert!(t0.elapsed() < Duration::from_secs(60), "no summary.json");
        if let Ok(Some(s)) = child.try_wait() {
            panic!("compare ended before summary.json: {s}");
        }
        std::thread::sleep(Duration::from_millis(2));
    }
    signal(&child, "INT");
    let o = ended_within(child, 10, "compare");
    no_panic(&o);
    let e = stderr(&o);
    // Finished before the signal landed (exit 0), or the signal waited for the set (130).
    match o.status.code() {
        Some(130) => assert!(e.contains("after the runs had ended"), "{e}"),
        Some(0) => {}
        c => panic!("status {c:?}: {e}"),
    }
    for f in [
        "report.html",
        "A.csv",
        "B.csv",
        "psychrometric.png",
        "loads_B.png",
    ] {
        assert!(d.join("r").join(f).exists(), "{f} missing: {e}");
    }
    let html = fs::read_to_string(d.join("r/report.html")).unwrap();
    // The page is whole: its last figure is there.
    assert!(html.contains("src=\"psychrometric.svg\""), "{html}");
    let _ = fs::remove_dir_all(&d);
}

/// A procedure stopped during its runs says so (it said "before the run, or after it"), with
/// its status, and writes no report (userpass12 #7).
#[test]
fn sigint_during_a_procedure_s_runs_says_where_it_stopped() {
    let d = tmp("procedure-stop");
    // A fine step: seconds of runs, so that the signal comes during them.
    let mut child = spawn(
        &d,
        &[
            "procedure",
            "ac17",
            "--set",
            "sim.dt_s=0.001",
            "--json",
            "p.json",
        ],
    );
    wait_ready(&mut child);
    std::thread::sleep(Duration::from_millis(800));
    signal(&child, "INT");
    let o = ended_within(child, 10, "procedure");
    no_panic(&o);
    assert_eq!(o.status.code(), Some(130), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("stopped by SIGINT during the procedure's two runs"),
        "{}",
        stderr(&o)
    );
    assert!(!d.join("p.json").exists());
}

/// The workbench reading an input that blocks (a config that is a FIFO nobody writes, read
/// before the terminal is taken): SIGINT used to be ignored there, and SIGTERM and SIGHUP
/// too; only SIGKILL ended it (userpass12 #2). It ends as `play` does.
#[test]
fn sigint_stops_the_workbench_waiting_on_a_fifo_config() {
    for (sig, code) in [("INT", 130), ("TERM", 143)] {
        let d = tmp(&format!("fifo-tui-{sig}"));
        mkfifo(&d.join("c.toml"));
        let mut child = spawn(&d, &["tui", "--config", "c.toml"]);
        wait_ready(&mut child);
        std::thread::sleep(Duration::from_millis(300));
        signal(&child, sig);
        let o = ended_within(child, 10, "FIFO config in the workbench");
        no_panic(&o);
        assert_eq!(o.status.code(), Some(code), "{}", stderr(&o));
        assert!(
            stderr(&o).contains(&format!("stopped by SIG{sig} before the run")),
            "{}",
            stderr(&o)
        );
    }
}
