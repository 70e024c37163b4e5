//! Golden traces: the 1 Hz CSV and the summary JSON (without `wall_s`) of reference runs,
//! byte for byte. They pin behaviour across refactors (issue 11: the core reshaped, every
//! trace unchanged). A commit that changes the physics on purpose regenerates them with
//! `CABIN_BLESS=1 cargo test --release golden` and says why.

use crate::common::{cabin, drive_session, replay, session_files, tmp};
use cabin::tui::app::App;
use std::path::{Path, PathBuf};

fn golden_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/golden")
}

fn bless() -> bool {
    std::env::var_os("CABIN_BLESS").is_some()
}

/// The summary as pretty JSON, without the wall-clock time (the only field that varies).
fn summary_text(path: &Path) -> String {
    let text = std::fs::read_to_string(path).unwrap();
    let mut v: serde_json::Value = serde_json::from_str(&text).unwrap();
    v.as_object_mut().unwrap().remove("wall_s");
    serde_json::to_string_pretty(&v).unwrap() + "\n"
}

/// `actual` equals the golden file `name`, or (blessing) becomes it.
fn check(name: &str, actual: &[u8]) {
    let path = golden_dir().join(name);
    if bless() {
        std::fs::write(&path, actual).unwrap();
        return;
    }
    let expected = std::fs::read(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    if expected != actual {
        let (e, a) = (
            String::from_utf8_lossy(&expected),
            String::from_utf8_lossy(actual),
        );
        let line = e.lines().zip(a.lines()).position(|(x, y)| x != y);
        match line {
            Some(i) => panic!(
                "{name} differs at line {}:\n  golden: {}\n  now:    {}",
                i + 1,
                e.lines().nth(i).unwrap(),
                a.lines().nth(i).unwrap()
            ),
            None => panic!("{name} differs in length: {} vs {} bytes", e.len(), a.len()),
        }
    }
}

/// `cabin play` with `args`, its CSV and summary against the golden files `name.*`.
fn golden_play(name: &str, args: &[&str]) {
    let dir = tmp(&format!("golden-{name}"));
    let mut all = vec!["play", "--quiet", "--out", "t.csv", "--summary", "s.json"];
    all.extend_from_slice(args);
    let o = cabin(&dir, &all);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    check(
        &format!("{name}.csv"),
        &std::fs::read(dir.join("t.csv")).unwrap(),
    );
    check(
        &format!("{name}.json"),
        summary_text(&dir.join("s.json")).as_bytes(),
    );
}

#[test]
fn golden_lap() {
    golden_play("lap", &["--cycle", "lap"]);
}

#[test]
fn golden_us06_hot_ac() {
    golden_play(
        "us06_hot_ac",
        &[
            "--cycle",
            "us06",
            "--set",
            "ambient.t_c=35",
            "--set",
            "hvac.ac=true",
        ],
    );
}

#[test]
fn golden_udds_cold_ev_heat_pump_auto() {
    golden_play(
        "udds_cold_ev_heat_pump_auto",
        &[
            "--cycle",
            "udds",
            "--set",
            "ambient.t_c=-10",
            "--set",
            "vehicle.powertrain=ev",
            "--set",
            "ev.heater=heat_pump",
            "--set",
            "control.mode=auto",
        ],
    );
}

#[test]
fn golden_wltc3b_recirc() {
    golden_play(
        "wltc3b_recirc",
        &["--cycle", "wltc3b", "--set", "hvac.recirc=true"],
    );
}

#[test]
fn golden_lap_scripted() {
    let script = golden_dir().join("lap_script.toml");
    golden_play(
        "lap_scripted",
        &["--cycle", "lap", "--script", script.to_str().unwrap()],
    );
}

#[test]
fn golden_us06_ideal_rk4() {
    golden_play(
        "us06_ideal_rk4",
        &[
            "--cycle",
            "us06",
            "--set",
            "control.mode=ideal",
            "--set",
            "sim.integrator=rk4",
            "--set",
            "sim.dt_s=0.05",
        ],
    );
}

#[test]
fn golden_ftp75_cold_ev_ptc_auto_odd_step() {
    golden_play(
        "ftp75_cold_ev_ptc_auto_odd_step",
        &[
            "--cycle",
            "ftp75",
            "--rate",
            "0.5",
            "--set",
            "ambient.t_c=-7",
            "--set",
            "vehicle.powertrain=ev",
            "--set",
            "control.mode=auto",
            "--set",
            "sim.dt_s=0.37",
        ],
    );
}

#[test]
fn golden_lap_auto_constant_h_recirc_heat() {
    golden_play(
        "lap_auto_constant_h",
        &[
            "--cycle",
            "lap",
            "--repeat",
            "3",
            "--set",
            "control.mode=auto",
            "--set",
            "convection.model=constant",
            "--set",
            "sun.enabled=false",
        ],
    );
}

/// A workbench session (keys at fixed steps) streams its trace and records its settings; the
/// live trace, the recording and its replay by `play --script` all equal their golden files.
#[test]
fn golden_tui_record_replay() {
    let dir = tmp("golden-tui");
    let (live_csv, script, replay_csv) = session_files(&dir);
    let cyc = cabin::cycle::load("lap", Path::new("cycles")).unwrap();
    let mut a = App::new(crate::common::tui_config(), cyc, Path::new("cycles")).unwrap();
    a.stream_csv(&live_csv, 1.0).unwrap();
    a.record_to(&script);
    drive_session(&mut a);
    a.close().unwrap();
    check("tui_live.csv", &std::fs::read(&live_csv).unwrap());
    check("tui_session.toml", &std::fs::read(&script).unwrap());
    replay(&golden_dir().join("tui_session.toml"), &replay_csv, 1.0);
    check("tui_live.csv", &std::fs::read(&replay_csv).unwrap());
}
