//! The real binary in a real terminal (tmux): keys change what a person sees, and the
//! terminal comes back restored after `q` and after SIGTERM. tmux must be installed
//! (`.ci/run` installs it).

use std::process::Command;
use std::thread::sleep;
use std::time::{Duration, Instant};

struct Tmux {
    socket: String,
}

impl Tmux {
    fn new(name: &str, cmd: &str) -> Tmux {
        let socket = format!("cabin-{name}-{}", std::process::id());
        let t = Tmux { socket };
        let ok = t.run(&["new-session", "-d", "-s", "s", "-x", "100", "-y", "30", cmd]);
        assert!(
            ok.status.success(),
            "tmux new-session: {}",
            String::from_utf8_lossy(&ok.stderr)
        );
        t
    }

    fn run(&self, args: &[&str]) -> std::process::Output {
        Command::new("tmux")
            .arg("-L")
            .arg(&self.socket)
            .args(args)
            .output()
            .expect("tmux is installed")
    }

    fn screen(&self) -> String {
        String::from_utf8_lossy(&self.run(&["capture-pane", "-p", "-t", "s"]).stdout).into_owned()
    }

    fn keys(&self, k: &str) {
        self.run(&["send-keys", "-t", "s", k]);
    }

    fn format(&self, f: &str) -> String {
        String::from_utf8_lossy(&self.run(&["display-message", "-p", "-t", "s", f]).stdout)
            .trim()
            .to_string()
    }

    /// The pid of cabin, the child of the pane's shell.
    fn cabin_pid(&self) -> String {
        let shell = self.format("#{pane_pid}");
        let child = Command::new("pgrep").args(["-P", &shell]).output().unwrap();
        let pid = String::from_utf8_lossy(&child.stdout)
            .lines()
            .next()
            .unwrap_or("")
            .trim()
            .to_string();
        assert!(!pid.is_empty(), "no cabin process under the pane's shell");
        pid
    }

    /// Wait until the screen satisfies `ok`, up to 10 s.
    fn wait(&self, what: &str, ok: impl Fn(&str) -> bool) -> String {
        let start = Instant::now();
        loop {
            let s = self.screen();
            if ok(&s) {
                return s;
            }
            if start.elapsed() > Duration::from_secs(10) {
                panic!("timed out waiting for {what}; the screen:\n{s}");
            }
            sleep(Duration::from_millis(100));
        }
    }
}

impl Drop for Tmux {
    fn drop(&mut self) {
        let _ = self.run(&["kill-server"]);
    }
}

fn bin() -> &'static str {
    env!("CARGO_BIN_EXE_cabin")
}

#[test]
fn keys_change_the_screen_and_q_restores_the_terminal() {
    let t = Tmux::new(
        "keys",
        &format!(
            "cd {} && {} tui --cycle udds; echo CABIN-EXITED-$?; sleep 30",
            env!("CARGO_MANIFEST_DIR"),
            bin()
        ),
    );
    t.wait("the workbench", |s| {
        s.contains("heat balance") && s.contains("running")
    });
    assert_eq!(
        t.format("#{alternate_on}"),
        "1",
        "the workbench uses the alternate screen"
    );
    t.keys("a");
    t.wait("AC off", |s| s.contains("AC         off"));
    t.keys("F");
    t.wait("the fan raised", |s| s.contains("0.070 kg/s"));
    t.keys("Space");
    let paused = t.wait("paused", |s| s.contains("paused"));
    assert!(
        paused.contains("hvac.fan_kg_s = 0.07") || paused.contains("0.070 kg/s"),
        "{paused}"
    );
    // Paused means paused: simulated time stands still.
    let time = |s: &str| {
        s.lines()
            .next()
            .unwrap_or("")
            .split_whitespace()
            .find(|w| w.contains("/1369"))
            .map(str::to_string)
    };
    let t1 = time(&paused);
    sleep(Duration::from_millis(600));
    assert_eq!(time(&t.screen()), t1);
    t.keys("q");
    let after = t.wait("the exit", |s| s.contains("CABIN-EXITED-0"));
    assert!(
        !after.contains("heat balance"),
        "the workbench is still on screen:\n{after}"
    );
    assert_eq!(t.format("#{alternate_on}"), "0", "alternate screen left");
    assert_eq!(t.format("#{cursor_flag}"), "1", "cursor shown again");
}

#[test]
fn sigterm_restores_the_terminal_and_flushes_the_trace() {
    let dir = crate::common::tmp("tmux-term");
    let csv = dir.join("t.csv");
    let t = Tmux::new(
        "term",
        &format!(
            "{} tui --cycle hwfet --out {}; echo CABIN-EXITED-$?; sleep 30",
            bin(),
            csv.display()
        ),
    );
    t.wait("the workbench", |s| s.contains("heat balance"));
    sleep(Duration::from_millis(2500));
    let pid = t.cabin_pid();
    Command::new("kill").args(["-TERM", &pid]).status().unwrap();
    // 128 + 15: the status says the session was ended by SIGTERM.
    t.wait("the exit", |s| s.contains("CABIN-EXITED-143"));
    assert_eq!(t.format("#{alternate_on}"), "0");
    let text = std::fs::read_to_string(&csv).unwrap();
    assert!(text.lines().count() >= 2, "the trace was flushed: {text}");
    assert!(text.ends_with('\n'));
}

/// Killing the terminal's server hangs up the pty, as an SSH drop does: cabin ends within
/// seconds, flushes its trace (whole rows) and its recording (with the change made by a key),
/// writes nothing to the dead terminal (no panic, no abort) and says SIGHUP in its status.
#[test]
fn a_hang_up_keeps_the_trace_and_the_recording() {
    let dir = crate::common::tmp("tmux-hup");
    // The shell ignores the hang-up so it can wait for cabin and write down its status
    // (cabin installs its own handler, which an inherited "ignore" does not disable).
    let t = Tmux::new(
        "hup",
        &format!(
            "cd {} && trap '' HUP; {} tui --cycle us06 --out t.csv --record r.toml 2>err.txt; \
             echo $? > status; sleep 30",
            dir.display(),
            bin()
        ),
    );
    t.wait("the workbench", |s| s.contains("heat balance"));
    t.keys("a");
    t.wait("AC off", |s| s.contains("AC         off"));
    sleep(Duration::from_millis(1500));
    let pid = t.cabin_pid();
    t.run(&["kill-server"]);
    let start = Instant::now();
    while !dir.join("status").exists() {
        assert!(
            start.elapsed() < Duration::from_secs(10),
            "cabin {pid} did not end after the hang-up"
        );
        sleep(Duration::from_millis(100));
    }
    sleep(Duration::from_millis(100));
    let status = std::fs::read_to_string(dir.join("status")).unwrap();
    let err = std::fs::read_to_string(dir.join("err.txt")).unwrap_or_default();
    assert_eq!(status.trim(), "129", "stderr: {err}");
    assert!(!err.contains("panicked"), "{err}");
    let csv = std::fs::read_to_string(dir.join("t.csv")).unwrap();
    assert!(csv.lines().count() >= 2 && csv.ends_with('\n'), "{csv}");
    let fields = csv.lines().next().unwrap().split(',').count();
    assert!(csv.lines().all(|l| l.split(',').count() == fields));
    let rec = std::fs::read_to_string(dir.join("r.toml")).unwrap();
    assert!(rec.contains("hvac.ac = false"), "{rec}");
    let _ = std::fs::remove_dir_all(&dir);
}

/// `tui --out t.csv`, a restart, quit: the first run's rows stay in t.csv, the second run's
/// are in t-2.csv, and the note after the terminal is back names both (issue 24: the trace
/// was the header alone).
#[test]
fn a_restart_keeps_the_trace_in_numbered_files() {
    let dir = crate::common::tmp("tmux-restart");
    let t = Tmux::new(
        "restart",
        &format!(
            "cd {} && {} tui --cycle udds --out t.csv 2>err.txt; echo CABIN-EXITED-$?; \
             cat err.txt; sleep 30",
            dir.display(),
            bin()
        ),
    );
    t.wait("the workbench", |s| s.contains("heat balance"));
    assert!(crate::common::wait_for_lines(&dir.join("t.csv"), 1));
    sleep(Duration::from_millis(2500));
    t.keys("R");
    t.wait("the restart", |s| s.contains("t-2.csv"));
    sleep(Duration::from_millis(2500));
    t.keys("q");
    // The note is printed after the exit status, by `cat`.
    let after = t.wait("the exit and the note", |s| {
        s.contains("CABIN-EXITED-0") && s.contains("t-2.csv (run 2:")
    });
    let first = std::fs::read_to_string(dir.join("t.csv")).unwrap();
    let second = std::fs::read_to_string(dir.join("t-2.csv")).unwrap();
    assert!(crate::common::whole_rows(&first) >= 2, "{first}");
    assert!(crate::common::whole_rows(&second) >= 2, "{second}");
    // Both start at 0 s: two runs, not one cut in two.
    for csv in [&first, &second] {
        assert!(csv.lines().nth(1).unwrap().starts_with("0.00,"), "{csv}");
    }
    assert!(after.contains("t.csv (run 1:"), "{after}");
    let _ = std::fs::remove_dir_all(&dir);
}

/// A session of three runs — the start, a restart, another cycle — with a climate, a --set
/// and keys in each, recorded with `w` (a cabin-session.toml already there is kept, the
/// recording goes to cabin-session-2.toml and the status line says so): `cabin play
/// --script` with nothing else replays every run byte for byte as the live traces have it.
#[test]
fn a_recorded_session_replays_itself() {
    let dir = crate::common::tmp("tmux-session");
    std::fs::write(dir.join("cabin-session.toml"), "# someone's\n").unwrap();
    let t = Tmux::new(
        "session",
        &format!(
            "cd {} && {} tui --cycle udds --climate mild_spring --set hvac.heat=0.3 \
             --out t.csv --rate 1; echo CABIN-EXITED-$?; sleep 30",
            dir.display(),
            bin()
        ),
    );
    t.wait("the workbench", |s| s.contains("heat balance"));
    sleep(Duration::from_millis(1200));
    t.keys("a");
    t.wait("AC off", |s| s.contains("AC         off"));
    t.keys("w");
    t.wait("the recording's file", |s| {
        s.contains("cabin-session-2.toml") && s.contains("cabin-session.toml exists, kept")
    });
    sleep(Duration::from_millis(1200));
    t.keys("R");
    t.wait("the restart", |s| s.contains("t-2.csv"));
    sleep(Duration::from_millis(800));
    t.keys("F");
    t.wait("the fan raised", |s| s.contains("0.070 kg/s"));
    sleep(Duration::from_millis(800));
    t.keys("L");
    t.wait("the picker", |s| s.contains("Enter"));
    t.keys("j");
    t.keys("Enter");
    t.wait("the new cycle", |s| s.contains("t-3.csv"));
    sleep(Duration::from_millis(1200));
    t.keys("r");
    sleep(Duration::from_millis(800));
    t.keys("q");
    t.wait("the exit", |s| s.contains("CABIN-EXITED-0"));
    assert_eq!(
        std::fs::read_to_string(dir.join("cabin-session.toml")).unwrap(),
        "# someone's\n"
    );
    let rec = std::fs::read_to_string(dir.join("cabin-session-2.toml")).unwrap();
    assert_eq!(rec.matches("[[run]]").count(), 3, "{rec}");
    assert!(rec.contains("climate = \"mild_spring\""), "{rec}");
    let o = crate::common::cabin(
        &dir,
        &[
            "play",
            "--script",
            "cabin-session-2.toml",
            "--out",
            "p.csv",
            "-q",
        ],
    );
    assert!(o.status.success(), "{}", crate::common::stderr(&o));
    assert!(
        !crate::common::stderr(&o).contains("warning"),
        "{}",
        crate::common::stderr(&o)
    );
    for (live, replay) in [
        ("t.csv", "p.csv"),
        ("t-2.csv", "p-2.csv"),
        ("t-3.csv", "p-3.csv"),
    ] {
        let live = std::fs::read(dir.join(live)).unwrap();
        assert!(live.len() > 500);
        assert!(
            live == std::fs::read(dir.join(replay)).unwrap(),
            "{replay} is not the live {rec}"
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// Issue 23, item 10: `kill -HUP` from another shell while the terminal stays (a tmux pane):
/// cabin ends with 129 and leaves the terminal as it found it — not raw (`icanon`, `echo` in
/// `stty -a`), the cursor shown, the alternate screen left. (Before, the pane stayed raw,
/// `-icanon -echo`, with the cursor hidden on the alternate screen.)
#[test]
fn a_hang_up_with_the_terminal_still_there_restores_it() {
    let dir = crate::common::tmp("tmux-hup-tty");
    let t = Tmux::new(
        "hup-tty",
        &format!(
            "cd {} && {} tui --cycle udds 2>err.txt; echo CABIN-EXITED-$?; stty -a > stty.txt; \
             sleep 30",
            dir.display(),
            bin()
        ),
    );
    t.wait("the workbench", |s| s.contains("heat balance"));
    let pid = t.cabin_pid();
    Command::new("kill").args(["-HUP", &pid]).status().unwrap();
    t.wait("the exit", |s| s.contains("CABIN-EXITED-129"));
    assert_eq!(t.format("#{alternate_on}"), "0", "alternate screen left");
    assert_eq!(t.format("#{cursor_flag}"), "1", "cursor shown again");
    let start = Instant::now();
    while !std::fs::read_to_string(dir.join("stty.txt")).is_ok_and(|s| s.contains("icanon")) {
        assert!(start.elapsed() < Duration::from_secs(10), "no stty -a");
        sleep(Duration::from_millis(100));
    }
    let stty = std::fs::read_to_string(dir.join("stty.txt")).unwrap();
    let words: Vec<&str> = stty.split_whitespace().collect();
    for w in ["icanon", "echo"] {
        assert!(
            words.contains(&w),
            "`{w}` not set, raw mode left on: {stty}"
        );
    }
    let err = std::fs::read_to_string(dir.join("err.txt")).unwrap_or_default();
    assert!(!err.contains("panicked"), "{err}");
    let _ = std::fs::remove_dir_all(&dir);
}

/// A stop from outside (`kill -TSTP`, then the shell's `fg`): the shell gets its terminal back
/// while the workbench is stopped, and `fg` gives the workbench its screen and its raw keys
/// again (a single `a` turns the AC off, no Enter needed). It came back in line mode, keys
/// echoed over a half-drawn screen (userpass12 #3).
#[test]
fn a_stop_and_fg_give_the_terminal_back_and_take_it_again() {
    let t = Tmux::new("jobs", "bash --norc --noprofile -i");
    t.wait("a prompt", |s| !s.trim().is_empty());
    // (A list's rest is dropped when its job stops, so no `; echo` after it.)
    t.keys(&format!(
        "cd {} && {} tui --cycle udds",
        env!("CARGO_MANIFEST_DIR"),
        bin()
    ));
    t.keys("Enter");
    t.wait("the workbench", |s| {
        s.contains("heat balance") && s.contains("running")
    });
    let pid = t.cabin_pid();
    Command::new("kill").args(["-TSTP", &pid]).status().unwrap();
    t.wait("the shell's job stopped", |s| s.contains("Stopped"));
    assert_eq!(t.format("#{alternate_on}"), "0", "alternate screen left");
    t.keys("fg");
    t.keys("Enter");
    t.wait("the workbench again", |s| {
        s.contains("heat balance") && s.contains("AC         on")
    });
    assert_eq!(t.format("#{alternate_on}"), "1");
    t.keys("a");
    t.wait("AC off from one key", |s| s.contains("AC         off"));
    t.keys("q");
    t.wait("the exit", |s| !s.contains("heat balance"));
    assert_eq!(t.format("#{alternate_on}"), "0");
    t.keys("echo CABIN-EXITED-$?");
    t.keys("Enter");
    t.wait("the status", |s| s.contains("CABIN-EXITED-0"));
}
