//! Keys the run's control mode does not read. Setting one is allowed (a config may serve
//! several modes, a script may switch modes), but a sweep over it gives identical rows and a
//! `--set` of it changes nothing, which users took for an answer (userpass9 #2: the manual
//! blower `hvac.fan_kg_s` swept under `control.mode = "auto"`). So the front ends warn of a
//! key the user named that no mode of the run reads. Each claim is held by a test that runs
//! the key at two values and finds the summaries equal (`tests/keys.rs`).

use crate::physics::control::ControlMode;

/// The automatic controller's own keys: read in `auto` only.
pub const AUTO_ONLY: [&str; 10] = [
    "control.kp_per_k",
    "control.ki_per_k_s",
    "control.ambient_gain",
    "control.discharge_min_c",
    "control.discharge_max_c",
    "control.fan_min_kg_s",
    "control.fan_max_kg_s",
    "control.fan_low_dt_k",
    "control.fan_full_dt_k",
    "control.fan_full_heat_dt_k",
];

/// The ideal mode's own keys.
pub const IDEAL_ONLY: [&str; 2] = ["control.pulldown_s", "control.ideal_heat_max_w"];

/// The dashboard's blower and heat dial: manual reads both, ideal the blower; auto sets both
/// itself, off runs neither (the TUI's dashboard dims them from the same table,
/// `tui::app::ignored_by`).
pub const DASHBOARD: [&str; 2] = ["hvac.fan_kg_s", "hvac.heat"];

/// Why `key` is not read in `mode`, or None when it is (or when this does not know).
pub fn why(mode: ControlMode, key: &str) -> Option<&'static str> {
    use ControlMode::*;
    let key = key.trim();
    if AUTO_ONLY.contains(&key) && mode != Auto {
        return Some("it is the automatic controller's (control.mode = \"auto\")");
    }
    if IDEAL_ONLY.contains(&key) && mode != Ideal {
        return Some("it is the ideal mode's (control.mode = \"ideal\")");
    }
    match (mode, key) {
        (Auto, k) if DASHBOARD.contains(&k) => Some(
            "the automatic controller sets the blower and the blend door itself (the blower \
             within control.fan_min_kg_s … control.fan_max_kg_s); hvac.fan_kg_s and hvac.heat \
             are the manual mode's",
        ),
        (Ideal, "hvac.heat" | "hvac.ac") => {
            Some("the ideal mode's source in the supply duct replaces the coil and the heater core")
        }
        (Off, k) if DASHBOARD.contains(&k) || k == "hvac.ac" || k == "control.setpoint_c" => {
            Some("the climate control is off (no blower, compressor or heat; no comfort counted)")
        }
        (Manual, "control.setpoint_c") => Some(
            "in manual mode the set-point is only the band the times to comfort are counted \
             in; the HVAC runs at the dashboard's hvac.fan_kg_s, hvac.heat and hvac.ac",
        ),
        _ => None,
    }
}

/// One warning per key of `sets` (`KEY=VALUE`, as the user wrote them, each under `flag`)
/// that none of `modes` reads; each key once.
pub fn warnings<'a>(
    modes: &[ControlMode],
    sets: impl IntoIterator<Item = (&'a str, &'a str)>,
) -> Vec<String> {
    let mut seen: Vec<&str> = Vec::new();
    let mut out = Vec::new();
    for (flag, s) in sets {
        let key = s.split_once('=').map_or(s, |(k, _)| k).trim();
        if seen.contains(&key) || modes.is_empty() {
            continue;
        }
        let reasons: Vec<&str> = modes.iter().filter_map(|m| why(*m, key)).collect();
        if reasons.len() == modes.len() {
            seen.push(key);
            let names: Vec<&str> = modes.iter().map(|m| m.name()).collect();
            // The set-point in manual still sets the comfort band the times are counted in.
            let effect = if key == "control.setpoint_c" && modes.contains(&ControlMode::Manual) {
                "it changes only the times to comfort"
            } else {
                "it changes nothing here"
            };
            out.push(format!(
                "warning: {flag} {s}: control.mode {} does not read {key}: {}; {effect}",
                names.join(" / "),
                reasons[0]
            ));
        }
    }
    out
}
