//! The real binary under faults: a closed or full standard output, outputs that cannot be
//! written or would overwrite an input, and signals during `play`, `compare` and `sweep`.
//! Each ends with a clear message and a status that says what happened, never a panic, and
//! keeps what was done.

use crate::common::{
    cabin, command, no_panic, signal, stderr, tmp, trace_columns, wait_for_lines, whole_rows,
};
use std::fs;
use std::process::Stdio;

/// cabin with `args` writing into a pipe whose reader has gone (`cabin … | true`): its
/// status and its standard error. The pipe is made by a shell, so no child of another test
/// (forked from this process meanwhile) can hold its reading end open.
fn with_closed_stdout(dir: &std::path::Path, args: &[&str]) -> (Option<i32>, String) {
    let o = std::process::Command::new("sh")
        .current_dir(dir)
        .arg("-c")
        // The reader closes its end and says so; only then does cabin start.
        .arg(
            "rm -f closed; { while [ ! -e closed ]; do sleep 0.01; done; \
             \"$0\" \"$@\" 2>err.txt; echo $? > rc.txt; } | { exec 0<&-; touch closed; }",
        )
        .arg(env!("CARGO_BIN_EXE_cabin"))
        .args(args)
        .output()
        .unwrap();
    assert!(o.status.success());
    let rc = fs::read_to_string(dir.join("rc.txt")).unwrap();
    let err = fs::read_to_string(dir.join("err.txt")).unwrap();
    (rc.trim().parse().ok(), err)
}

#[test]
fn a_closed_pipe_is_a_write_error() {
    let d = tmp("pipe");
    for args in [
        &["cycles"][..],
        &["cycles", "--json"],
        &["play", "--cycle", "us06", "--summary", "s.json"],
        &["sweep", "--cycle", "us06,hwfet", "-q"],
        &[
            "compare",
            "--cycle",
            "us06",
            "--a",
            "hvac.ac=true",
            "--b",
            "hvac.ac=false",
        ],
    ] {
        let (code, err) = with_closed_stdout(&d, args);
        // The table is lost: said once on standard error, with the status of every other
        // write error (GNU tools: "write error: Broken pipe", nonzero), not 141 in silence.
        assert_eq!(code, Some(2), "{args:?}: {err}");
        assert_eq!(
            err, "error: write error: standard output: Broken pipe (os error 32)\n",
            "{args:?}"
        );
    }
    // The files were written whole before the table was lost.
    let s: serde_json::Value =
        serde_json::from_str(&fs::read_to_string(d.join("s.json")).unwrap()).unwrap();
    assert_eq!(s["duration_s"], 600.0);
}

/// `/dev/full` takes nothing: every write fails with ENOSPC (Linux has it always).
#[test]
#[cfg(target_os = "linux")]
fn a_full_disk_is_an_error() {
    let d = tmp("full");
    // `--help` and `--version` too (they exited 0 silently; userpass12 #11).
    for args in [
        &["cycles", "--json"][..],
        &["play", "--cycle", "us06"],
        &["--help"],
        &["play", "--help"],
        &["--version"],
    ] {
        let o = command(&d, args)
            .stdout(fs::File::create("/dev/full").unwrap())
            .output()
            .unwrap();
        no_panic(&o);
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        assert!(stderr(&o).contains("No space left"), "{}", stderr(&o));
    }
    for args in [
        &["sweep", "--cycle", "us06", "-q", "--out", "/dev/full"][..],
        &["play", "--cycle", "us06", "-q", "--out", "/dev/full"],
        &["play", "--cycle", "us06", "-q", "--summary", "/dev/full"],
    ] {
        let o = cabin(&d, args);
        no_panic(&o);
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        assert!(
            stderr(&o).contains("/dev/full") && stderr(&o).contains("No space left"),
            "{args:?}: {}",
            stderr(&o)
        );
        // The summary cut short is removed, but never a device (run as root, the failed
        // `--summary /dev/full` used to delete /dev/full itself).
        use std::os::unix::fs::FileTypeExt;
        let dev = fs::symlink_metadata("/dev/full").expect("/dev/full is still there");
        assert!(dev.file_type().is_char_device(), "{args:?}");
    }
}

/// Bad flags and bad output paths are refused before any output is opened: an existing file
/// named as an output keeps its content, and an input is never overwritten.
#[test]
fn outputs_are_checked_before_anything_is_written() {
    let d = tmp("outputs");
    let keep = "precious\n";
    fs::write(d.join("keep.csv"), keep).unwrap();
    fs::write(d.join("c.csv"), "time_s,speed_mps\n0,0\n10,5\n20,0\n").unwrap();
    for (args, want) in [
        (&["play", "--pace", "0", "--out", "keep.csv"][..], "--pace"),
        (&["play", "--rerun", "bogus", "--out", "keep.csv"], "bogus"),
        (
            &["play", "--rate", "1e300", "--out", "keep.csv"],
            "--rate 1e300",
        ),
        (
            &["play", "--out", "keep.csv", "--summary", "nodir/s.json"],
            "no directory `nodir`",
        ),
        (
            &["play", "--out", "keep.csv", "--summary", "keep.csv"],
            "same file",
        ),
        (
            &["play", "--cycle", "c.csv", "--out", "c.csv"],
            "is the --cycle file",
        ),
        (
            &["play", "--cycle", "c.csv", "--summary", "./c.csv"],
            "is the --cycle file",
        ),
        (
            &["sweep", "--cycle", "us06", "--out", "nodir/s.csv"],
            "no directory",
        ),
        (&["sweep", "--cycle", "us06", "--jobs", "0"], "--jobs 0"),
        (
            &[
                "compare", "--cycle", "us06", "--a", "", "--b", "", "--at=-5",
            ],
            "--at -5",
        ),
        (&["tui", "--rerun", "bogus", "--out", "keep.csv"], "bogus"),
        (&["tui", "--rate", "inf", "--out", "keep.csv"], "--rate inf"),
    ] {
        let o = cabin(&d, args);
        no_panic(&o);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
        assert!(stderr(&o).contains(want), "{args:?}: {}", stderr(&o));
        assert_eq!(
            fs::read_to_string(d.join("keep.csv")).unwrap(),
            keep,
            "{args:?}"
        );
    }
    assert!(
        fs::read_to_string(d.join("c.csv"))
            .unwrap()
            .starts_with("time_s")
    );
    assert!(!d.join("nodir").exists());
}

/// Hangs that used to need a kill: each of these ends at once with a message.
#[test]
fn runaway_numbers_are_refused() {
    let d = tmp("runaway");
    fs::write(d.join("far.csv"), "time_s,speed_mps\n0,0\n1e300,1\n").unwrap();
    fs::write(d.join("fast.csv"), "time_s,speed_mps\n0,0\n1,1e300\n").unwrap();
    fs::write(
        d.join("steep.csv"),
        "time_s,speed_mps,grade\n0,0,0\n1,1,1e300\n",
    )
    .unwrap();
    for (args, want) in [
        (
            &["play", "--rate", "1e9", "--out", "t.csv"][..],
            "one row per step",
        ),
        (&["play", "--repeat", "4000000000000000"], "longest run"),
        (&["play", "--pace", "1e-20"], "--pace 1e-20"),
        (
            &["play", "--cycle", "far.csv"],
            "far.csv: line 3: column `time_s`",
        ),
        (
            &["play", "--cycle", "fast.csv"],
            "fast.csv: line 3: column `speed_mps`",
        ),
        (
            &["play", "--cycle", "steep.csv"],
            "steep.csv: line 3: column `grade`",
        ),
    ] {
        let o = cabin(&d, args);
        no_panic(&o);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
        assert!(stderr(&o).contains(want), "{args:?}: {}", stderr(&o));
    }
}

/// Ctrl-C, SIGTERM, SIGHUP and SIGQUIT stop `play`, each with its own status, keeping whole
/// rows; the summary says it covers a part only (SIGQUIT's default lost both; userpass12 #4).
#[test]
fn play_stops_on_sigint_sigterm_and_sighup() {
    for (sig, code) in [("INT", 130), ("TERM", 143), ("HUP", 129), ("QUIT", 131)] {
        let d = tmp(&format!("play-{sig}"));
        let child = command(
            &d,
            &[
                "play",
                "--cycle",
                "udds",
                "--pace",
                "300",
                "--out",
                "t.csv",
                "--summary",
                "s.json",
                "-q",
            ],
        )
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
        // The header and a dozen rows: well under way, far from the end (1,369 rows).
        assert!(wait_for_lines(&d.join("t.csv"), 13), "{sig}: no rows");
        signal(&child, sig);
        let o = child.wait_with_output().unwrap();
        no_panic(&o);
        assert_eq!(o.status.code(), Some(code), "{sig}: {}", stderr(&o));
        assert!(stderr(&o).contains(&format!("SIG{sig}")), "{}", stderr(&o));
        let rows = whole_rows(&fs::read_to_string(d.join("t.csv")).unwrap());
        assert!(rows > 10 && rows < 1369, "{rows}");
        let s: serde_json::Value =
            serde_json::from_str(&fs::read_to_string(d.join("s.json")).unwrap()).unwrap();
        assert_eq!(s["interrupted"], true);
        let dur = s["duration_s"].as_f64().unwrap();
        assert!(dur > 10.0 && dur < 1369.0, "{dur}");
        // The trace ends where the run stopped, on the summary's final state (it ended a
        // row short: the summary at 42.0 s, the last row at 41.00).
        let cols = trace_columns(&fs::read_to_string(d.join("t.csv")).unwrap());
        let col = |name: &str| *cols[name].last().unwrap();
        assert!(
            (col("time_s") - dur).abs() < 0.005,
            "{sig}: {} against {dur}",
            col("time_s")
        );
        let t_final = s["t_cabin_final_c"].as_f64().unwrap();
        assert!(
            (col("t_cabin_c") - t_final).abs() < 1e-4,
            "{sig}: {t_final}"
        );
    }
}

/// A signal stops a sweep: the runs under way are dropped, the finished ones written whole,
/// in grid order with their run numbers, and the status says which signal.
#[test]
fn sweep_keeps_finished_runs_on_a_signal() {
    let d = tmp("sweep-int");
    // 400 runs of a few seconds each (steps of at most 0.01 s): far more than any machine
    // finishes before the signal, and the first done well inside the wait's minute even on
    // a loaded machine (at 0.001 s one run took more than that under load).
    let dts: Vec<String> = (0..400)
        .map(|i| format!("{}", 0.01 + i as f64 * 1e-7))
        .collect();
    let grid = format!("sim.dt_s={}", dts.join(","));
    let child = command(
        &d,
        &[
            "sweep", "--cycle", "udds", "--grid", &grid, "--jobs", "1", "--out", "runs.csv", "-q",
        ],
    )
    .stderr(Stdio::piped())
    .spawn()
    .unwrap();
    // The header and the first finished run.
    assert!(wait_for_lines(&d.join("runs.csv"), 2), "no finished run");
    signal(&child, "INT");
    let o = child.wait_with_output().unwrap();
    no_panic(&o);
    assert_eq!(o.status.code(), Some(130), "{}", stderr(&o));
    let csv = fs::read_to_string(d.join("runs.csv")).unwrap();
    let rows = whole_rows(&csv);
    assert!(
        rows < 400,
        "the sweep finished before the signal: {rows} rows"
    );
    assert!(
        stderr(&o).contains(&format!("{rows} of 400 runs finished")),
        "{}",
        stderr(&o)
    );
    for (i, l) in csv.lines().skip(1).enumerate() {
        assert!(l.starts_with(&format!("{},udds,", i + 1)), "{l}");
    }
}

/// A signal stops a compare: the table, the traces and summary.json cover the part that ran
/// and say so.
#[test]
fn compare_keeps_the_part_that_ran_on_a_signal() {
    let d = tmp("compare-term");
    let child = command(
        &d,
        &[
            "compare",
            "--cycle",
            "udds",
            "--repeat",
            "40",
            // The smallest step: ≈ 55 M steps a variant, many seconds on any machine.
            "--set",
            "sim.dt_s=0.001",
            "--a",
            "hvac.ac=true",
            "--b",
            "hvac.ac=false",
            "--out",
            "cmp",
        ],
    )
    .stdout(Stdio::piped())
    .stderr(Stdio::piped())
    .spawn()
    .unwrap();
    // Both variants stream their traces: A's header and first rows mean it is under way.
    assert!(wait_for_lines(&d.join("cmp/A.csv"), 3), "no rows");
    signal(&child, "TERM");
    let o = child.wait_with_output().unwrap();
    no_panic(&o);
    assert_eq!(o.status.code(), Some(143), "{}", stderr(&o));
    let table = String::from_utf8_lossy(&o.stdout);
    assert!(table.contains("cabin T final"), "{table}\n{}", stderr(&o));
    let s: serde_json::Value =
        serde_json::from_str(&fs::read_to_string(d.join("cmp/summary.json")).unwrap()).unwrap();
    assert_eq!(s["interrupted"], true);
    let dur = s["variants"][0]["summary"]["duration_s"].as_f64().unwrap();
    // Each variant's summary marked as play marks a stopped run's (it had no mark).
    for v in s["variants"].as_array().unwrap() {
        assert_eq!(v["summary"]["interrupted"], true, "{}", v["name"]);
    }
    assert!(dur > 0.0 && dur < 40.0 * 1369.0, "{dur}");
    for v in ["A", "B"] {
        whole_rows(&fs::read_to_string(d.join(format!("cmp/{v}.csv"))).unwrap());
    }
    // Each variant's stop named, in the summary, the table, the report and on stderr (the
    // variants run side by side, so a signal finds each at its own step).
    for (i, v) in ["A", "B"].iter().enumerate() {
        let at = s["variants"][i]["summary"]["duration_s"].as_f64().unwrap();
        assert_eq!(
            s["stopped_at_s"][v].as_f64(),
            Some(at),
            "{}",
            s["stopped_at_s"]
        );
        let named = format!("{v} {at:.1} s");
        let html = fs::read_to_string(d.join("cmp/report.html")).unwrap();
        assert!(
            table.contains(&named) && html.contains(&named),
            "{named}: {table}"
        );
        assert!(stderr(&o).contains(&named), "{named}: {}", stderr(&o));
    }
}

/// `--pace` holds to the end: paced only at each 64-step block's end, the lap's last 48 s
/// ran unpaced (6.4 s of wall time at `--pace 10` for 11.2 s due) and the trace came in
/// bursts. The lap (112.47 s) at `--pace 50` takes at least 2.25 s, and its rows reach the
/// file while it runs. (A lower bound on the wall time: a slow machine only adds to it.)
#[test]
fn a_paced_run_keeps_its_pace_to_the_end() {
    let d = tmp("pace");
    let start = std::time::Instant::now();
    let mut child = command(
        &d,
        &[
            "play", "--cycle", "lap", "--pace", "50", "--out", "t.csv", "-q",
        ],
    )
    .stderr(Stdio::piped())
    .spawn()
    .unwrap();
    assert!(wait_for_lines(&d.join("t.csv"), 21), "no rows");
    assert!(
        child.try_wait().unwrap().is_none(),
        "20 rows only once the run had ended"
    );
    let o = child.wait_with_output().unwrap();
    let wall_s = start.elapsed().as_secs_f64();
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        wall_s >= 112.47 / 50.0,
        "{wall_s} s of wall time at --pace 50"
    );
    // 0 … 112 s and the run's end, 112.47 s.
    assert_eq!(
        whole_rows(&fs::read_to_string(d.join("t.csv")).unwrap()),
        114
    );
}

/// A run stopped before its end (here by a recording's `until_s`, a change due at that
/// instant applied first) gives the same summary with a trace as without: its final signals (RH, comfort,
/// distance) are of the state it stopped in either way (they were the last step's start
/// without a trace), and the trace's last row is that state.
#[test]
fn a_stopped_run_s_summary_does_not_depend_on_its_trace() {
    let d = tmp("stopped-summary");
    fs::write(
        d.join("rec.toml"),
        "[session]\nset = [\"sim.dt_s=0.1\"]\n\n[[run]]\ncycle = \"udds\"\nbegan = \"start\"\nuntil_s = 30.5\n\n\
         [[run.at]]\ntime_s = 30.5\nhvac.fan_kg_s = 0.1\n",
    )
    .unwrap();
    let bare = cabin(
        &d,
        &["play", "--script", "rec.toml", "--summary", "a.json", "-q"],
    );
    assert!(bare.status.success(), "{}", stderr(&bare));
    let traced = cabin(
        &d,
        &[
            "play",
            "--script",
            "rec.toml",
            "--out",
            "t.csv",
            "--summary",
            "b.json",
            "-q",
        ],
    );
    assert!(traced.status.success(), "{}", stderr(&traced));
    let read = |f: &str| -> serde_json::Value {
        let mut v: serde_json::Value =
            serde_json::from_str(&fs::read_to_string(d.join(f)).unwrap()).unwrap();
        v.as_object_mut().unwrap().remove("wall_s");
        v
    };
    let (a, b) = (read("a.json"), read("b.json"));
    assert_eq!(a, b);
    assert_eq!(a["duration_s"], 30.5);
    let cols = trace_columns(&fs::read_to_string(d.join("t.csv")).unwrap());
    let col = |name: &str| *cols[name].last().unwrap();
    assert_eq!(col("time_s"), 30.5);
    assert!((col("rh_cabin") - a["rh_cabin_final"].as_f64().unwrap()).abs() < 1e-5);
    assert!((col("distance_m") - a["distance_m"].as_f64().unwrap()).abs() < 0.006);
    let _ = fs::remove_dir_all(&d);
}

/// A recorded session's own bad value is named where it was written, the script's
/// `[session]`, not as a `--set` the user never typed; a bad flag of the command line is named
/// as the flag, before any run's heading (userpass12 #9).
#[test]
fn a_session_s_bad_setting_is_named_by_the_script() {
    let d = tmp("session-setting");
    let write = |session: &str| {
        fs::write(
            d.join("rec.toml"),
            format!(
                "[session]\n{session}\n\n[[run]]\ncycle = \"udds\"\nbegan = \"start\"\nuntil_s = 30.5\n"
            ),
        )
        .unwrap();
    };
    let rec = |session: &str| {
        write(session);
        let o = cabin(&d, &["play", "--script", "rec.toml", "-q"]);
        assert_eq!(o.status.code(), Some(2), "{session}");
        no_panic(&o);
        stderr(&o)
    };
    let e = rec("set = [\"sim.dt_s=-1\"]");
    assert!(
        e.contains("rec.toml: [session] set: sim.dt_s = -1 is out of range")
            && !e.contains("--set"),
        "{e}"
    );
    let e = rec("set = [\"sim.bogus=1\"]");
    assert!(
        e.contains("rec.toml: [session] set: unknown key `sim.bogus`"),
        "{e}"
    );
    let e = rec("climate = \"mars\"");
    assert!(
        e.contains("rec.toml: [session] climate = \"mars\": unknown climate")
            && !e.contains("--climate"),
        "{e}"
    );
    let e = rec("config = [\"missing.toml\"]");
    assert!(
        e.contains("rec.toml: [session] config: missing.toml"),
        "{e}"
    );
    write("");
    let o = cabin(
        &d,
        &["play", "--script", "rec.toml", "--set", "sim.dt_s=-1"],
    );
    let e = stderr(&o);
    assert!(
        e.starts_with("error: --set sim.dt_s=-1: sim.dt_s = -1 is out of range"),
        "{e}"
    );
}

/// A replayed session's numbered outputs are checked, every run's, before the first run
/// writes anything: run 2's `t-2.csv` may be the cycle file (userpass15 #1: run 1's trace was
/// written, then run 2 refused).
#[test]
fn a_replay_s_numbered_output_is_checked_before_any_run() {
    let d = tmp("replay-numbered");
    fs::copy(
        concat!(env!("CARGO_MANIFEST_DIR"), "/cycles/sc03.csv"),
        d.join("t-2.csv"),
    )
    .unwrap();
    let before = fs::read(d.join("t-2.csv")).unwrap();
    let run = "[[run]]\ncycle = \"./t-2.csv\"\nbegan = \"start\"\nuntil_s = 20\n\n";
    fs::write(d.join("s.toml"), format!("[session]\n\n{run}{run}")).unwrap();
    let o = cabin(&d, &["play", "--script", "s.toml", "--out", "t.csv", "-q"]);
    assert_eq!(o.status.code(), Some(2));
    let e = stderr(&o);
    assert!(
        e.contains("--out (run 2's) t-2.csv is the --cycle file: refusing to overwrite an input"),
        "{e}"
    );
    assert!(
        !d.join("t.csv").exists(),
        "run 1 wrote its trace before the refusal"
    );
    assert_eq!(fs::read(d.join("t-2.csv")).unwrap(), before);
}
