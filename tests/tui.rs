//! The workbench without a terminal: ratatui's TestBackend snapshots at 80×24 and 160×48,
//! and the record → replay identity (a live session's recording, played back headless,
//! gives the same trace byte for byte).
//!
//! Snapshots live in `tests/snapshots/`; `UPDATE_SNAPSHOTS=1 cargo test --release --test tui`
//! rewrites them after an intended change (then look at the diff).

use crate::common::{drive_session, live_summary_equals_play, replay, session_files, tmp};
use cabin::config::Config;
use cabin::cycle;
use cabin::tui::app::App;
use cabin::tui::keymap::{Action, Keymap};
use cabin::tui::theme::Theme;
use cabin::tui::ui;
use ratatui::Terminal;
use ratatui::backend::TestBackend;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

fn app() -> App {
    let c = cycle::load("lap", Path::new("cycles")).unwrap();
    App::new(crate::common::tui_config(), c, Path::new("cycles")).unwrap()
}

/// The screen as text, one line per row.
fn render(app: &App, w: u16, h: u16) -> String {
    let keys = Keymap::new(&BTreeMap::new()).unwrap();
    let mut t = Terminal::new(TestBackend::new(w, h)).unwrap();
    t.draw(|f| ui::draw(f, app, &keys, &Theme::PLAIN)).unwrap();
    let buf = t.backend().buffer().clone();
    let mut out = String::new();
    for y in 0..h {
        for x in 0..w {
            out.push_str(buf[(x, y)].symbol());
        }
        out.push('\n');
    }
    out
}

fn snapshot(name: &str, screen: &str) {
    let p = PathBuf::from("tests/snapshots").join(format!("{name}.txt"));
    if std::env::var_os("UPDATE_SNAPSHOTS").is_some() {
        std::fs::create_dir_all(p.parent().unwrap()).unwrap();
        std::fs::write(&p, screen).unwrap();
        return;
    }
    let want = std::fs::read_to_string(&p)
        .unwrap_or_else(|_| panic!("no snapshot {}: run with UPDATE_SNAPSHOTS=1", p.display()));
    if want != screen {
        panic!(
            "{name} differs from {}:\n--- want\n{want}\n--- got\n{screen}",
            p.display()
        );
    }
}

/// Forty simulated seconds into the lap with the AC off and the fan raised.
fn session() -> App {
    let mut a = app();
    for _ in 0..200 {
        a.step_once();
    }
    a.handle(Action::ToggleAc);
    a.handle(Action::FanUp);
    for _ in 0..200 {
        a.step_once();
    }
    a
}

#[test]
fn main_screen_80x24_and_160x48() {
    let a = session();
    let small = render(&a, 80, 24);
    assert!(
        small.contains("heat balance")
            && small.contains("AC         off")
            && small.contains("0.070 kg/s"),
        "{small}"
    );
    assert!(small.contains("40.0/112 s"), "{small}");
    snapshot("main_80x24", &small);
    let big = render(&a, 160, 48);
    // The larger screen shows the temperature, humidity and CO₂ charts and the psychrometric one.
    assert!(
        big.contains("RH %") && big.contains("°C ⠤cabin") && big.contains("CO₂ ppm"),
        "{big}"
    );
    assert!(big.contains("psychrometric chart"), "{big}");
    // The small one cycles through them.
    let mut a = a;
    a.handle(Action::NextChart);
    assert!(render(&a, 80, 24).contains("RH %"));
    a.handle(Action::NextChart);
    assert!(render(&a, 80, 24).contains("CO₂ ppm"));
    snapshot("main_160x48", &big);
}

#[test]
fn help_popup_lists_every_action() {
    let mut a = session();
    a.handle(Action::Help);
    for (w, h, name) in [(80, 24, "help_80x24"), (160, 48, "help_160x48")] {
        let s = render(&a, w, h);
        for d in [
            "pause / resume",
            "AC on / off",
            "psychrometric chart",
            "record a script on/off",
            "quit",
        ] {
            assert!(s.contains(d), "{name} lacks `{d}`:\n{s}");
        }
        snapshot(name, &s);
    }
}

#[test]
fn psychrometric_view() {
    let mut a = session();
    a.handle(Action::Psychro);
    for (w, h, name) in [(80, 24, "psychro_80x24"), (160, 48, "psychro_160x48")] {
        let s = render(&a, w, h);
        // The title's legend whole, however narrow (at 80×24 "psychro" before it).
        assert!(s.contains("psychro") && s.contains("Cabin"), "{s}");
        snapshot(name, &s);
    }
}

#[test]
fn too_small_says_so() {
    let s = render(&app(), 60, 20);
    assert!(
        s.contains("terminal too small") && s.contains("need 80×24, have 60×20"),
        "{s}"
    );
}

#[test]
fn end_of_cycle_shows_the_summary() {
    let mut a = app();
    while a.step_once() {}
    let s = render(&a, 160, 48);
    assert!(
        s.contains("end of cycle") && s.contains("fuel for hvac"),
        "{s}"
    );
    let sum = a.summary.as_ref().unwrap();
    assert_eq!(sum.steps, a.engine().steps());
}

/// A live session recorded, then replayed by `play --script` with the same cycle and config:
/// identical trace.
#[test]
fn record_then_replay_is_identical() {
    let dir = tmp("tui-replay");
    let (live_csv, script, replay_csv) = session_files(&dir);
    let mut a = app();
    // A rate that does not divide a second evenly: both sides must pick the same instants.
    a.stream_csv(&live_csv, 2.5).unwrap();
    a.record_to(&script);
    drive_session(&mut a);
    a.close().unwrap();
    let text = std::fs::read_to_string(&script).unwrap();
    assert_eq!(text.matches("[[run.at]]").count(), 8, "{text}");
    replay(&script, &replay_csv, 2.5);
    let live = std::fs::read(&live_csv).unwrap();
    let replay = std::fs::read(&replay_csv).unwrap();
    assert!(live.len() > 1000);
    assert!(live == replay, "live and replayed traces differ");
}

/// With a weather file, a setting pressed at the instant of a weather update (every 10 s)
/// replays as it ran live, though the panels are evaluated between the steps (review31 #1:
/// that evaluation took the update ahead of the key, so live the key's ambient held for
/// 10 s where the replay let the weather override it at once). Stepped while paused, as a
/// user does, so the panels' evaluation runs after every step.
#[test]
fn a_key_at_a_weather_update_replays_as_live() {
    let dir = tmp("tui-weather-replay");
    let (live_csv, script, replay_csv) = session_files(&dir);
    let weather = "weather.file=\"cycles/weather/723170TYA.CSV\"";
    let mut b = cabin::config::ConfigBuilder::new();
    b.set(crate::common::TUI_DT_SET).unwrap();
    b.set(weather).unwrap();
    let c = cycle::load("lap", Path::new("cycles")).unwrap();
    let mut a = App::new(b.build().unwrap(), c, Path::new("cycles")).unwrap();
    a.stream_csv(&live_csv, 1.0).unwrap();
    a.record_to(&script);
    a.handle(Action::Pause);
    while a.engine().time_s() < 10.0 - 1e-9 {
        a.handle(Action::Step);
    }
    a.handle(Action::AmbientUp);
    a.handle(Action::Mode);
    for _ in 0..150 {
        a.handle(Action::Step);
    }
    a.close().unwrap();
    crate::common::replay_with(&script, &replay_csv, 1.0, &[weather]);
    let live = std::fs::read_to_string(&live_csv).unwrap();
    assert!(live.lines().count() > 20, "{live}");
    assert!(
        live == std::fs::read_to_string(&replay_csv).unwrap(),
        "live and replayed traces differ"
    );
}

/// The end-of-cycle summary has the numbers `play --summary` gives for the same run.
#[test]
fn end_summary_equals_play() {
    live_summary_equals_play(app(), vec![crate::common::TUI_DT_SET.to_string()]);
}

/// At 80×24 nothing a user needs is cut: the panels' titles and rows end inside their boxes.
#[test]
fn nothing_needed_is_cut_at_80x24() {
    let a = session();
    let s = render(&a, 80, 24);
    for want in [
        "gear 6",
        "W/m²K  ",
        "compressor off",
        "heater 0 kJ",
        "HVAC fuel ",
        " L/100 km",
        "22.0 °C (unused)",
        "20.0 s: hvac.fan_kg_s = 0.07   ? help",
    ] {
        assert!(s.contains(want), "`{want}` missing:\n{s}");
    }
    // The time axis spans the 112 s lap, with ticks.
    assert!(
        s.contains("0") && s.contains("56") && s.contains("112 s"),
        "{s}"
    );
}

/// The footer names what keys do in words.
#[test]
fn the_footer_says_words() {
    let s = render(&app(), 80, 24);
    let footer = s.lines().last().unwrap();
    for w in [
        "q quit",
        "Space pause",
        "↓ next",
        "+ raise",
        "a AC",
        "r recirc",
        "p psychro chart",
        "? help",
    ] {
        assert!(footer.contains(w), "`{w}` not in {footer:?}");
    }
    assert!(!footer.contains("toggle_"), "{footer:?}");
    // No Rerun mark without a mirror.
    assert!(!s.lines().next().unwrap().contains("rerun"), "{s}");
}

/// The end-of-cycle summary at 80×24 wraps to the screen and scrolls to its last line.
#[test]
fn the_summary_scrolls_at_80x24() {
    let mut a = app();
    while a.step_once() {}
    let full = cabin::output::summary::table(a.summary.as_ref().unwrap());
    let last_words: Vec<&str> = full.lines().last().unwrap().split_whitespace().collect();
    let mut seen = String::new();
    for _ in 0..60 {
        let s = render(&a, 80, 24);
        assert!(s.contains("end of cycle"), "{s}");
        for l in s.lines() {
            assert!(l.chars().count() <= 80);
        }
        seen.push_str(&s);
        a.handle(Action::SelectNext);
    }
    for w in ["fuel", "residual"] {
        assert!(seen.contains(w), "`{w}` never shown:\n{seen}");
    }
    assert!(
        last_words.iter().all(|w| seen.contains(w)),
        "{last_words:?}"
    );
}

/// Enter takes the highlighted cycle; a new cycle keeps the dashboard's settings.
#[test]
fn the_picker_takes_enter_and_keeps_the_settings() {
    let mut a = session(); // AC off, fan raised
    a.handle(Action::PickCycle);
    assert!(a.picker.is_some());
    a.handle(Action::SelectNext);
    let (names, row) = a.picker.clone().unwrap();
    a.handle(Action::Confirm);
    assert!(a.picker.is_none());
    assert_eq!(a.cycle_name, names[row]);
    assert_eq!(a.engine().steps(), 0);
    let cfg = a.engine().params();
    assert!(!cfg.hvac.ac);
    assert!((cfg.hvac.fan_kg_s - 0.07).abs() < 1e-12);
    assert!(
        a.status.contains("with the dashboard's settings"),
        "{}",
        a.status
    );
}

/// A recording started mid-session writes the changes made before it first, at their
/// times, so `play --script` reproduces the whole session byte for byte.
#[test]
fn a_recording_started_mid_session_replays_the_session() {
    let dir = tmp("tui-mid");
    let (live_csv, script, replay_csv) = session_files(&dir);
    let mut a = app();
    a.stream_csv(&live_csv, 1.0).unwrap();
    for _ in 0..137 {
        a.step_once();
    }
    a.handle(Action::ToggleAc);
    a.handle(Action::FanUp);
    for _ in 0..200 {
        a.step_once();
    }
    // Recording starts now, at 33.7 s.
    a.record_path = Some(script.clone());
    a.handle(Action::Record);
    assert!(a.recording);
    for _ in 0..100 {
        a.step_once();
    }
    a.handle(Action::ToggleRecirc);
    while a.step_once() {}
    a.close().unwrap();
    let text = std::fs::read_to_string(&script).unwrap();
    // The two early changes, at 13.7 s (written as the step's time, not 13.700000000000001),
    // then the recirculation at 43.7 s.
    assert_eq!(text.matches("time_s = 13.7\n").count(), 2, "{text}");
    assert!(text.contains("time_s = 43.7\nhvac.recirc = true"), "{text}");
    replay(&script, &replay_csv, 1.0);
    assert_eq!(
        std::fs::read(&live_csv).unwrap(),
        std::fs::read(&replay_csv).unwrap()
    );
}

/// A session of one run says what its trace holds too (userpass7 #8): a quit leaves it
/// partial, which only the list says.
#[test]
fn a_single_run_session_names_its_trace() {
    let dir = tmp("tui-single-trace");
    let out = dir.join("one.csv");
    let mut a = app();
    a.stream_csv(&out, 1.0).unwrap();
    for _ in 0..40 {
        a.step_once();
    }
    a.close().unwrap();
    let note = a.outputs_note().unwrap();
    assert!(note.starts_with("trace:\n"), "{note}");
    assert!(
        note.contains("one.csv (run 1: 5 rows, partial: lap to 4.0 s of 112 s)"),
        "{note}"
    );
}

/// A restart after the ambient changed says the cabin starts at the config's air, not the
/// dashboard's (userpass15 #3: a pull-down from 30 °C in 32 °C air was read as from 32 °C).
#[test]
fn a_restart_says_where_the_cabin_starts_when_the_ambient_changed() {
    let mut a = app();
    a.step_once();
    a.handle(Action::Restart);
    assert!(!a.status.contains("the cabin starts at"), "{}", a.status);
    a.handle(Action::AmbientUp);
    a.handle(Action::Restart);
    assert!(
        a.status.contains("the cabin starts at the config's")
            && a.status.contains("cabin.t_init_c"),
        "{}",
        a.status
    );
}

/// A later run's numbered trace is checked against the session's inputs: with the cycle
/// file named `live-2.csv` and `--out live.csv`, a restart runs on without a trace and says
/// why, and the cycle is left as it was (userpass15 #1: it was overwritten).
#[test]
fn a_numbered_trace_never_overwrites_the_cycle_file() {
    let dir = tmp("tui-numbered-input");
    let cyc = dir.join("live-2.csv");
    std::fs::copy("cycles/sc03.csv", &cyc).unwrap();
    let before = std::fs::read(&cyc).unwrap();
    let spec = cyc.display().to_string();
    let c = cycle::load(&spec, Path::new("cycles")).unwrap();
    let mut a = App::new(crate::common::tui_config(), c, Path::new("cycles")).unwrap();
    a.set_session(&spec, Default::default());
    a.stream_csv(&dir.join("live.csv"), 1.0).unwrap();
    for _ in 0..20 {
        a.step_once();
    }
    a.handle(Action::Restart);
    assert!(
        a.status
            .contains("live-2.csv is the --cycle file: refusing to overwrite an input"),
        "{}",
        a.status
    );
    for _ in 0..20 {
        a.step_once();
    }
    a.close().unwrap();
    assert_eq!(std::fs::read(&cyc).unwrap(), before);
}

/// A restart and a new cycle keep every run's trace: the first run's rows stay in the
/// `--out` file (whole, flushed, the same rows `play` gives up to where it was left), each
/// later run goes to a numbered file beside it (`live-2.csv`, `live-3.csv`), the same bytes
/// `play` writes for that run, and the status line and the closing note name them.
#[test]
fn restart_and_new_cycle_keep_every_trace() {
    let dir = tmp("tui-restart-trace");
    let live = dir.join("live.csv");
    let mut a = app();
    a.stream_csv(&live, 1.0).unwrap();
    for _ in 0..345 {
        a.step_once();
    }
    a.handle(Action::Restart);
    assert!(a.status.contains("live-2.csv"), "{}", a.status);
    while a.step_once() {}
    // Run 3: another cycle, from the picker, cut short by quitting.
    a.handle(Action::PickCycle);
    let (names, _) = a.picker.clone().unwrap();
    let row = names.iter().position(|n| n == "udds").unwrap();
    a.picker.as_mut().unwrap().1 = row;
    a.handle(Action::Confirm);
    assert_eq!(a.cycle_name, "udds");
    assert!(a.status.contains("live-3.csv"), "{}", a.status);
    for _ in 0..100 {
        a.step_once();
    }
    a.close().unwrap();

    let play_lap = dir.join("play.csv");
    replay_plain("lap", &play_lap);
    let whole = std::fs::read_to_string(&play_lap).unwrap();
    let first = std::fs::read_to_string(&live).unwrap();
    // Steps 0..345: rows at 0 … 34 s (the header first), then the state it was left in, at
    // 34.5 s, which the whole run has no row for.
    assert_eq!(crate::common::whole_rows(&first), 36);
    let (head, left) = first.trim_end().rsplit_once('\n').unwrap();
    assert!(whole.starts_with(head), "run 1 is not play's first rows");
    assert!(left.starts_with("34.50,"), "{left}");
    assert_eq!(
        std::fs::read_to_string(dir.join("live-2.csv")).unwrap(),
        whole
    );
    let third = std::fs::read_to_string(dir.join("live-3.csv")).unwrap();
    // 100 steps: rows at 0 … 9 s and the 10 s it was left at, which is play's own row there.
    assert_eq!(crate::common::whole_rows(&third), 11);
    let play_udds = dir.join("udds.csv");
    replay_plain("udds", &play_udds);
    assert!(
        std::fs::read_to_string(&play_udds)
            .unwrap()
            .starts_with(&third)
    );
    let note = a.outputs_note().unwrap();
    for want in [
        "live.csv (run 1: 36 rows, partial: lap to 34.5 s of 112 s)",
        "live-2.csv (run 2: 114 rows, complete)",
        "live-3.csv (run 3: 11 rows, partial: udds to 10.0 s of 1369 s)",
    ] {
        assert!(note.contains(want), "`{want}` not in {note}");
    }
}

/// `play --cycle CYCLE --out OUT` with the defaults.
fn replay_plain(cycle: &str, out: &Path) {
    let opts = cabin::run::RunOptions {
        cycle: cycle.into(),
        sets: vec![crate::common::TUI_DT_SET.to_string()],
        out: Some(out.to_path_buf()),
        cycles_dir: PathBuf::from("cycles"),
        ..Default::default()
    };
    cabin::play::run(&opts, &std::sync::atomic::AtomicBool::new(false)).unwrap();
}

/// After a restart the summary's wall time is the new run's, not the session's.
#[test]
fn a_restart_starts_the_wall_clock_over() {
    let mut a = app();
    std::thread::sleep(std::time::Duration::from_millis(400));
    a.handle(Action::Restart);
    while a.step_once() {}
    let wall = a.summary.as_ref().unwrap().wall_s;
    assert!(wall < 0.4, "{wall} s: counted from the launch");
}

/// What the dashboard calls ignored (`auto`, `unused`) is what the model ignores: in each
/// mode, changing an ignored control leaves the run bit for bit as it was, and changing a
/// used one changes it (on the lap, 30 °C, from the defaults: every control matters there;
/// a set-point of 29 °C keeps ideal mode off its capacity limit).
#[test]
fn the_dashboard_dims_what_the_mode_ignores() {
    use cabin::physics::control::ControlMode;
    use cabin::settings::Setting;
    use cabin::tui::app::{CONTROLS, Control, ignored_by};
    let run = |mode: ControlMode, change: Option<Setting>| {
        let mut e = cabin::engine::Engine::new(
            Config::default(),
            cycle::load("lap", Path::new("cycles")).unwrap(),
        )
        .unwrap();
        e.apply(&Setting::Mode(mode)).unwrap();
        if let Some(s) = change {
            e.apply(&s).unwrap();
        }
        let mut trace = Vec::new();
        for _ in 0..600 {
            e.advance();
            let s = e.signals();
            trace.push((
                s.t_cabin_c.to_bits(),
                s.rh_cabin.to_bits(),
                s.t_vent_c.to_bits(),
            ));
        }
        trace
    };
    for mode in ControlMode::ALL {
        let base = run(mode, None);
        for c in CONTROLS {
            let change = match c {
                Control::AmbientT => Setting::AmbientT(20.0),
                Control::AmbientRh => Setting::AmbientRh(0.9),
                Control::Fan => Setting::Fan(0.12),
                Control::Heat => Setting::Heat(0.8),
                Control::Ac => Setting::Ac(false),
                Control::Recirc => Setting::Recirc(true),
                Control::Setpoint => Setting::Setpoint(29.0),
            };
            let same = run(mode, Some(change)) == base;
            assert_eq!(
                same,
                ignored_by(mode, c).is_some(),
                "{} mode, {c:?}: the run {} but the dashboard says {:?}",
                mode.name(),
                if same { "does not change" } else { "changes" },
                ignored_by(mode, c)
            );
        }
    }
}

/// The dashboard's states are the model's: AC on at −15 °C with the compressor idle reads
/// `on → compr. off` and `compressor off`; in ideal mode the heat dial and AC say `(unused)`.
#[test]
fn the_dashboard_shows_the_model_s_states() {
    let cfg = cabin::run::build_config(&[], &["ambient.t_c=-15".into()]).unwrap();
    let c = cycle::load("lap", Path::new("cycles")).unwrap();
    let mut a = App::new(cfg, c, Path::new("cycles")).unwrap();
    for _ in 0..50 {
        a.step_once();
    }
    let s = render(&a, 80, 24);
    // The coil has nothing to cool at −15 °C: the switch is on, the compressor idle.
    assert_eq!(a.signals().out.flows.p_compressor_w, 0.0);
    assert!(a.engine().params().hvac.ac);
    assert!(s.contains("AC         on → compr. off"), "{s}");
    assert!(s.contains("compressor off"), "{s}");
    // At 30 °C it runs, and the row says how hard.
    for _ in 0..45 {
        a.handle(Action::AmbientUp);
    }
    for _ in 0..50 {
        a.step_once();
    }
    let kw = a.signals().out.flows.p_compressor_w / 1e3;
    assert!(kw > 0.0);
    let s = render(&a, 80, 24);
    assert!(s.contains(&format!("compressor {kw:.1} kW")), "{s}");
    assert!(s.contains("AC         on "), "{s}");
    a.handle(Action::Mode); // auto
    a.handle(Action::Mode); // ideal
    a.step_once();
    let s = render(&a, 80, 24);
    assert!(s.contains("heat dial  0.0 (unused)"), "{s}");
    assert!(s.contains("AC         on (unused)"), "{s}");
    assert!(!s.contains("set-point  22.0 °C (unused)"), "{s}");
}

/// At 80 columns the header never cuts `● REC` (issue 24: the long cycle and convection
/// names pushed it off the line): the rest gives way, the convection name shortened.
#[test]
fn the_header_keeps_the_recording_mark_at_80_columns() {
    let cfg =
        cabin::run::build_config(&[], &["convection.model=flat_plate_thesis".into()]).unwrap();
    let c = cycle::load("artemis_motorway150", Path::new("cycles")).unwrap();
    let mut a = App::new(cfg, c, Path::new("cycles")).unwrap();
    a.record_to(Path::new("x.toml"));
    a.measured_factor = 1.0;
    a.handle(Action::Slower);
    let top = render(&a, 80, 24).lines().next().unwrap().to_string();
    assert!(top.trim_end().ends_with("● REC"), "{top}");
    assert!(
        top.contains("artemis_motorway150") && top.contains("h:flat"),
        "{top}"
    );
    // With room, all of it.
    let wide = render(&a, 120, 30).lines().next().unwrap().to_string();
    assert!(
        wide.contains("h:flat_plate_thesis") && wide.trim_end().ends_with("● REC"),
        "{wide}"
    );
}

/// A key that closes the help popup does only that (issue 24: `?` then `a` turned the AC
/// off).
#[test]
fn closing_help_does_only_that() {
    let mut a = app();
    a.handle(Action::Help);
    assert!(a.help);
    a.handle(Action::ToggleAc);
    assert!(!a.help);
    assert!(a.engine().params().hvac.ac, "the key also toggled the AC");
    a.handle(Action::ToggleAc);
    assert!(!a.engine().params().hvac.ac);
}

/// At 120×40 the charts all show and the dashboard has no empty rows: the psychrometric
/// chart takes the column's rest; at 160×48 `p` never shows it twice.
#[test]
fn every_size_uses_its_rows() {
    let mut a = session();
    let s = render(&a, 120, 40);
    for want in ["°C ⠤cabin", "RH %", "CO₂ ppm", "psychrometric"] {
        assert!(s.contains(want), "`{want}` not shown at 120×40:\n{s}");
    }
    a.handle(Action::Psychro);
    let s = render(&a, 160, 48);
    assert_eq!(s.matches("psychrometric").count(), 1, "{s}");
    assert!(s.contains("°C ⠤cabin") && s.contains("CO₂ ppm"), "{s}");
}

/// The header's measured factor reads the pace the run keeps: with the default 1 s step it
/// was taken over fixed half seconds of wall time, which held no step or one, so 1× read
/// "now 2.0×" or nothing. Frames of 33 ms for 12 s at 1×, then 24 s at 0.5×.
#[test]
fn the_measured_factor_reads_the_pace_kept() {
    use std::time::Duration;
    let cfg = cabin::run::build_config(&[], &[]).unwrap();
    let c = cycle::load("lap", Path::new("cycles")).unwrap();
    let mut a = App::new(cfg, c, Path::new("cycles")).unwrap();
    assert_eq!(a.engine().dt_s(), 1.0);
    let frame = Duration::from_millis(33);
    let measured_after = |a: &mut App, frames: usize| {
        for _ in 0..frames {
            a.tick(frame, frame);
        }
        a.measured_factor
    };
    let at_1x = measured_after(&mut a, 360);
    assert!((at_1x - 1.0).abs() < 0.05, "1×: {at_1x}");
    a.handle(Action::Slower);
    let at_half = measured_after(&mut a, 720);
    assert!((at_half - 0.5).abs() < 0.03, "0.5×: {at_half}");
}

/// A long cycle file name gives way with an ellipsis at 80 columns: it cut the line at the
/// edge, mid-word ("runnin"), and the control mode and convection model were gone.
#[test]
fn a_long_cycle_name_is_shortened_not_cut() {
    let d = tmp("long-name");
    let name = "a_really_long_cycle_file_name_for_testing_header";
    let file = d.join(format!("{name}.csv"));
    std::fs::write(&file, "time_s,speed_mps\n0,0\n10,5\n20,0\n").unwrap();
    let c = cycle::load(file.to_str().unwrap(), Path::new("cycles")).unwrap();
    let mut a = App::new(crate::common::tui_config(), c, Path::new("cycles")).unwrap();
    a.record_to(Path::new("x.toml"));
    let top = render(&a, 80, 24).lines().next().unwrap().to_string();
    assert!(top.contains("running ") && top.contains("manual"), "{top}");
    assert!(
        top.contains('…') && top.trim_end().ends_with("● REC"),
        "{top}"
    );
}

/// An EV's speed panel shows no engine speed and no gear (it read "0 rpm · gear 0" once
/// the trace dropped the ICE's shift model for an EV; "800 rpm · gear 1" before that); an
/// engine's shows both.
#[test]
fn an_ev_s_speed_panel_has_no_rpm_or_gear() {
    for (pt, has) in [("ev", false), ("ice", true)] {
        let mut b = cabin::config::ConfigBuilder::new();
        b.set(crate::common::TUI_DT_SET).unwrap();
        b.set(&format!("vehicle.powertrain={pt}")).unwrap();
        let c = cycle::load("lap", Path::new("cycles")).unwrap();
        let mut a = App::new(b.build().unwrap(), c, Path::new("cycles")).unwrap();
        for _ in 0..200 {
            a.step_once();
        }
        let screen = render(&a, 80, 24);
        let top = screen.lines().nth(1).unwrap();
        assert!(top.contains("km/h"), "{top}");
        assert_eq!(
            top.contains("rpm") && top.contains("gear"),
            has,
            "{pt}: {top}"
        );
    }
}

/// An EV at the start of a drive: the energy panel's battery line fits the panel at 80×24
/// (it said "(no distance driven)", cut at "drive" by the panel's edge).
#[test]
fn an_ev_standing_still_says_so_within_the_panel() {
    let mut b = cabin::config::ConfigBuilder::new();
    b.set(crate::common::TUI_DT_SET).unwrap();
    b.set("vehicle.powertrain=ev").unwrap();
    b.set("control.mode=auto").unwrap();
    let c = cycle::load("udds", Path::new("cycles")).unwrap();
    let mut a = App::new(b.build().unwrap(), c, Path::new("cycles")).unwrap();
    for _ in 0..5 {
        a.step_once();
    }
    let screen = render(&a, 80, 24);
    let line = screen
        .lines()
        .find(|l| l.contains("HVAC battery"))
        .unwrap_or_else(|| panic!("{screen}"));
    assert!(line.contains("kWh (not moved) "), "{line}");
    assert!(
        line.contains("│ HVAC battery") && line.contains(")  "),
        "{line}"
    );
}

/// A restart at speed max runs to the end before the next screen; the popup and the status
/// line name the new run and say why it is over already, so that R does not look as if it
/// did nothing (userpass10 #5: the same popup came back with only its wall time changed).
#[test]
fn a_restart_at_speed_max_names_its_run() {
    let mut a = app();
    while a.step_once() {}
    let first = render(&a, 80, 24);
    assert!(
        first.contains(" end of cycle ") && !first.contains("run 2"),
        "{first}"
    );
    for _ in 0..10 {
        a.handle(Action::Faster);
    }
    assert!(a.pacer.factor().is_none(), "at max");
    a.handle(Action::Restart);
    assert!(a.summary.is_none(), "a new run");
    for _ in 0..1000 {
        if a.summary.is_some() {
            break;
        }
        a.tick(
            std::time::Duration::from_millis(40),
            std::time::Duration::from_secs(5),
        );
    }
    assert!(a.summary.is_some(), "ran to the end");
    let s = render(&a, 80, 24);
    assert!(s.contains(" end of cycle, run 2 "), "{s}");
    assert!(
        a.status
            .starts_with("end of run 2, at speed max at once: < slows the next"),
        "{}",
        a.status
    );
}
