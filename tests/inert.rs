//! The keys `cabin::inert` says a control mode does not read: each, at its default and at
//! another allowed value, gives the same summary in that mode (on a hot and a cold start of
//! UDDS), but for the times to comfort where the set-point is the comfort band. A claim the
//! model contradicts (a key some mode does read after all) fails here, so the warnings the
//! front ends print cannot tell a user that a key that moves the answer changes nothing.

use cabin::cli::{Allowed, keys};
use cabin::config::ConfigBuilder;
use cabin::cycle::{self, Cycle};
use cabin::engine::Engine;
use cabin::inert;
use cabin::physics::control::ControlMode;
use std::path::Path;

fn first_400_s() -> Cycle {
    let u = cycle::load("udds", Path::new("cycles")).unwrap();
    let n = u.time_s.iter().take_while(|t| **t <= 400.0).count();
    Cycle::new(
        "udds_400",
        u.time_s[..n].to_vec(),
        u.speed_mps[..n].to_vec(),
    )
}

/// The summary as JSON with the wall time (and, for the set-point, the comfort band's
/// times) left out.
fn summary(sets: &[String], comfort_too: bool) -> Option<serde_json::Value> {
    let mut b = ConfigBuilder::new();
    for s in sets {
        b.set(s).unwrap();
    }
    let cfg = b.build().ok()?;
    let mut e = Engine::new(cfg, first_400_s()).unwrap();
    while !e.finished() {
        e.advance();
    }
    let mut v = serde_json::to_value(e.summary(0.0)).unwrap();
    if comfort_too {
        for k in ["time_to_comfort_s", "time_to_air_comfort_s"] {
            v[k] = serde_json::Value::Null;
        }
    }
    Some(v)
}

/// Another value the key allows than its default (a range's point, the other boolean).
fn others(key: &str) -> Vec<String> {
    let k = keys().into_iter().find(|k| k.key == key).expect(key);
    match k.allowed {
        Allowed::Range { lo, hi } => [0.3, 0.6, 0.1, 0.9]
            .iter()
            .map(|u| format!("{}", lo.value() + u * (hi.value() - lo.value())))
            .collect(),
        Allowed::Bool => vec![format!("{}", k.default.as_deref() != Some("true"))],
        a => panic!("{key}: {a:?}"),
    }
}

#[test]
fn keys_said_not_read_in_a_mode_change_nothing_in_it() {
    let candidates: Vec<&str> = inert::AUTO_ONLY
        .iter()
        .chain(&inert::IDEAL_ONLY)
        .chain(&inert::DASHBOARD)
        .chain(&["hvac.ac", "control.setpoint_c"])
        .copied()
        .collect();
    let mut checked = 0;
    for mode in ControlMode::ALL {
        for key in &candidates {
            if inert::why(mode, key).is_none() {
                continue;
            }
            for climate in [
                ["ambient.t_c=35", "ambient.rh=0.5"],
                ["ambient.t_c=-10", "ambient.rh=0.5"],
            ] {
                let mut base: Vec<String> = climate.iter().map(|s| s.to_string()).collect();
                base.push(format!("control.mode=\"{}\"", mode.name()));
                let comfort_too = *key == "control.setpoint_c";
                let a = summary(&base, comfort_too).unwrap();
                // The first other value the checks accept with the rest.
                let b = others(key).into_iter().find_map(|v| {
                    let mut s = base.clone();
                    s.push(format!("{key}={v}"));
                    summary(&s, comfort_too).map(|b| (v, b))
                });
                let (v, b) = b.unwrap_or_else(|| panic!("{key}: no other value runs"));
                assert_eq!(a, b, "{key}={v} in {} mode at {}", mode.name(), climate[0]);
                checked += 1;
            }
        }
    }
    // Every mode has keys it does not read; a table that claimed nothing would pass above.
    assert!(checked >= 40, "{checked}");
}

/// A key read by the mode is not warned of; one no mode of the run reads is, once, naming
/// the flag, the key and the reason; a key some mode of the run reads is not.
#[test]
fn warnings_name_what_no_mode_reads() {
    use ControlMode::*;
    let sets = [
        ("--set", "hvac.fan_kg_s=0.1"),
        ("--grid", "hvac.fan_kg_s=0.12"),
        ("--set", "control.fan_max_kg_s=0.12"),
    ];
    let w = inert::warnings(&[Auto], sets);
    assert_eq!(w.len(), 1, "{w:?}");
    assert!(
        w[0].starts_with(
            "warning: --set hvac.fan_kg_s=0.1: control.mode auto does not read hvac.fan_kg_s"
        ),
        "{}",
        w[0]
    );
    assert!(inert::warnings(&[Manual], [("--set", "hvac.fan_kg_s=0.1")]).is_empty());
    let w = inert::warnings(&[Manual], [("--grid", "control.setpoint_c=20,24")]);
    assert!(
        w[0].ends_with("it changes only the times to comfort"),
        "{w:?}"
    );
    // A script that switches from off to auto reads the controller's keys in its auto part.
    assert!(inert::warnings(&[Off, Auto], [("--set", "control.fan_max_kg_s=0.1")]).is_empty());
    assert_eq!(
        inert::warnings(&[Off, Auto], [("--set", "hvac.heat=0.5")]).len(),
        1
    );
}

/// The front ends warn of such a key as the user set it (play, sweep's grid, procedure,
/// compare's variants) and run as before; a key the mode reads is not warned of.
#[test]
fn play_sweep_procedure_and_compare_warn_of_a_key_the_mode_does_not_read() {
    use crate::common::{cabin, stderr, tmp};
    let d = tmp("inert");
    // Each command runs as before; what it says on standard error.
    let said = |args: &[&str]| {
        let o = cabin(&d, args);
        assert!(o.status.success(), "{args:?}: {}", stderr(&o));
        stderr(&o)
    };
    let fan = "does not read hvac.fan_kg_s";
    let auto = ["--cycle", "park:60", "--set", "control.mode=auto"];
    let e = said(&[&["play"][..], &auto, &["--set", "hvac.fan_kg_s=0.1", "-q"]].concat());
    assert!(e.contains(fan), "{e}");
    let e = said(&[
        "play",
        "--cycle",
        "park:60",
        "--set",
        "hvac.fan_kg_s=0.1",
        "-q",
    ]);
    assert!(!e.contains("warning"), "{e}");
    let grid = ["--grid", "hvac.fan_kg_s=0.04,0.08", "--out", "s.csv"];
    let e = said(&[&["sweep"][..], &auto, &grid].concat());
    assert!(
        e.contains("warning: --grid hvac.fan_kg_s=0.04,0.08: control.mode auto"),
        "{e}"
    );
    let e = said(&["procedure", "ac17", "--set", "hvac.fan_kg_s=0.1"]);
    assert!(e.contains(fan), "{e}");
    let variants = [
        "--a",
        "hvac.fan_kg_s=0.1",
        "--b",
        "control.fan_max_kg_s=0.1",
    ];
    let e = said(&[&["compare"][..], &auto, &variants].concat());
    assert!(
        e.contains("variant A hvac.fan_kg_s=0.1") && !e.contains("variant B"),
        "{e}"
    );
    // A shared --set that only some variants ignore names them; one all ignore does not
    // (userpass11 #23: "control.mode off does not read hvac.ac" with B in manual).
    let shared = ["--cycle", "park:60", "--set", "hvac.ac=false"];
    let e = said(
        &[
            &["compare"][..],
            &shared,
            &["--a", "control.mode=off", "--b", "control.mode=manual"],
        ]
        .concat(),
    );
    assert!(
        e.contains(
            "warning: --set (in variant A) hvac.ac=false: control.mode off does not read hvac.ac"
        ),
        "{e}"
    );
    let e = said(
        &[
            &["compare"][..],
            &shared,
            &["--a", "control.mode=off", "--b", "control.mode=off"],
        ]
        .concat(),
    );
    assert!(
        e.contains("warning: --set hvac.ac=false: control.mode off"),
        "{e}"
    );
    assert_eq!(e.matches("warning").count(), 1, "{e}");
    let e = said(
        &[
            &["compare"][..],
            &shared,
            &["--a", "control.mode=manual", "--b", "control.mode=auto"],
        ]
        .concat(),
    );
    assert!(!e.contains("warning"), "{e}");
    let _ = std::fs::remove_dir_all(&d);
}
