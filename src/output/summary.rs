//! The run summary as JSON and as a readable table.

use crate::config::Config;
use crate::engine::Summary;
use crate::physics::load::Load;
use serde::Serialize;
use std::fmt::Write;

/// How a run ended, as its summary says it: a complete run adds nothing; a partial one says
/// `"interrupted": true` or `"error": "…"` after the summary's fields.
#[derive(Debug, Clone, PartialEq, Default)]
pub enum Ending {
    #[default]
    Complete,
    /// Stopped by a signal: the summary covers the part that ran.
    Interrupted,
    /// Stopped by a failure (an output that could not be written, …).
    Error(String),
}

#[derive(Serialize)]
struct Marked<'a> {
    #[serde(flatten)]
    summary: &'a Summary,
    #[serde(skip_serializing_if = "std::ops::Not::not")]
    interrupted: bool,
    #[serde(skip_serializing_if = "Option::is_none")]
    error: Option<&'a str>,
}

pub fn to_json(s: &Summary) -> String {
    to_json_ended(s, &Ending::Complete)
}

/// The summary as JSON, marked partial unless the run was complete.
pub fn to_json_ended(s: &Summary, ending: &Ending) -> String {
    let m = Marked {
        summary: s,
        interrupted: *ending == Ending::Interrupted,
        error: match ending {
            Ending::Error(e) => Some(e),
            _ => None,
        },
    };
    let mut j = serde_json::to_string_pretty(&m).expect("summary serialises");
    j.push('\n');
    j
}

/// Why a run has no time to comfort counted (`Summary::comfort_counted` false).
pub fn not_counted_why(s: &Summary) -> &'static str {
    if s.control_mode == "off" {
        "climate control off"
    } else {
        "the climate control could not condition the air"
    }
}

/// The sun a run has, in words ("clear-sky sun at 14.0 h on day 202, 33.4° N").
pub fn sun_text(cfg: &Config) -> String {
    let sun = &cfg.model.sun;
    if !sun.enabled {
        "no sun".into()
    } else if sun.model == crate::physics::sun::SunModel::Fixed {
        format!("sun {:.0} W/m² from overhead", sun.fixed_w_m2)
    } else {
        format!(
            "clear-sky sun from {:.1} h on day {}, {:.1}° {}{}",
            sun.clock_time_h,
            sun.day_of_year,
            sun.latitude_deg.abs(),
            if sun.latitude_deg >= 0.0 { "N" } else { "S" },
            if sun.shaded { ", parked in shade" } else { "" }
        )
    }
}

/// What a run's air and sun are, in one line: setting only `ambient.t_c` keeps the
/// default climate's sun (a July afternoon in Phoenix), which moves the answer by as much as
/// the air does (userpass9 #5: a -7 °C EV's range penalty 27 % with it, 36 % without).
pub fn conditions(cfg: &Config) -> String {
    if !cfg.weather.file.is_empty() {
        return format!(
            "weather file {} from {} (air and sun from the file)",
            cfg.weather.file, cfg.weather.start
        );
    }
    let a = &cfg.model.ambient;
    format!(
        "air {:.1} °C, {:.0} % RH; {}",
        a.t_c,
        100.0 * a.rh,
        sun_text(cfg)
    )
}

/// A table for the terminal.
pub fn table(s: &Summary) -> String {
    table_in(s, None)
}

/// [`table`] with the run's [`conditions`] under its heading.
pub fn table_in(s: &Summary, conditions: Option<&str>) -> String {
    let mut o = String::new();
    let _ = writeln!(
        o,
        "cycle {}  ({} · {} control · h_out {})",
        s.cycle, s.powertrain, s.control_mode, s.convection_model
    );
    if let Some(c) = conditions {
        let _ = writeln!(o, "  {c}");
    }
    let _ = writeln!(
        o,
        "  {:.0} s, {:.2} km, {} steps of {} s, {:.3} s wall ({:.0}× real time)",
        s.duration_s,
        s.distance_m / 1e3,
        s.steps,
        s.dt_s,
        s.wall_s,
        if s.wall_s > 0.0 {
            s.duration_s / s.wall_s
        } else {
            f64::INFINITY
        }
    );
    let _ = writeln!(o, "cabin");
    let _ = writeln!(
        o,
        "  final {:.2} °C, {:.1} % RH, {:.0} ppm CO₂; max {:.2} °C, mean {:.2} °C (ambient {:.1} °C)",
        s.t_cabin_final_c,
        s.rh_cabin_final * 100.0,
        s.co2_final_ppm,
        s.t_cabin_max_c,
        s.t_cabin_mean_c,
        s.t_amb_c
    );
    let within = |t: Option<f64>| match t {
        Some(t) => format!("after {t:.0} s"),
        None => "never".into(),
    };
    if !s.comfort_counted {
        // Comfort is counted only while the climate control can condition the air ("never"
        // would say the cabin never passed through the band, which a soak does).
        let _ = writeln!(
            o,
            "  within 1 K of the set-point: not counted ({})",
            not_counted_why(s)
        );
    } else {
        let _ = writeln!(
            o,
            "  within 1 K of the set-point: operative {}, air {}",
            within(s.time_to_comfort_s),
            within(s.time_to_air_comfort_s)
        );
    }
    let _ = writeln!(
        o,
        "  driver at the end: radiant {:.2} °C, operative {:.2} °C, PMV {:.2}, PPD {:.0} %",
        s.t_mrt_final_c, s.t_op_final_c, s.pmv_final, s.ppd_final_pct
    );
    if !s.pmv_final_in_iso_range {
        let _ = writeln!(
            o,
            "  PMV/PPD outside ISO 7730's range (§4): an extrapolation, not a valid vote"
        );
    }
    for (level, t) in [
        (1000, s.co2_above_1000_ppm_s),
        (2000, s.co2_above_2000_ppm_s),
    ] {
        if let Some(t) = t {
            let _ = writeln!(o, "  CO₂ above {level} ppm after {t:.0} s");
        }
    }
    if let Some(b) = s.coolant_boiling_s.filter(|&b| b > 0.0) {
        let _ = writeln!(
            o,
            "  coolant boiled for {b:.0} s, held at its boiling point: the engine made more\n  \
             heat than the radiator sheds (engine.radiator_w_k, engine.coolant_boil_c)"
        );
    }
    let _ = writeln!(o, "heat balance over the run (kJ, + heats the cabin)");
    for l in Load::ALL {
        let (name, v) = (l.info().name, s.loads_kj[l]);
        let _ = writeln!(o, "  {name:<16} {v:>10.1}");
    }
    let _ = writeln!(o, "hvac energy (kJ)");
    let _ = writeln!(o, "  {:<16} {:>10.1}", "evaporator", s.e_evap_kj);
    let _ = writeln!(o, "  {:<16} {:>10.1}", "compressor", s.e_compressor_kj);
    let _ = writeln!(o, "  {:<16} {:>10.1}", "blower", s.e_blower_kj);
    let _ = writeln!(o, "  {:<16} {:>10.1}", "heater (heat)", s.e_heater_kj);
    if s.e_heater_elec_kj > 0.0 {
        let _ = writeln!(o, "  {:<16} {:>10.1}", "heater (elec.)", s.e_heater_elec_kj);
    }
    let _ = writeln!(o, "  {:<16} {:>10.1} g", "condensate", s.condensate_g);
    if let (Some(g), Some(l)) = (s.fuel_hvac_g, s.fuel_hvac_l) {
        // Per distance only where the car went somewhere (a parked phase alone: none).
        let per_km = match s.fuel_hvac_l_per_100km {
            Some(l100) => format!(" = {l100:.3} L/100 km"),
            None => " (no distance driven)".to_string(),
        };
        let _ = writeln!(o, "fuel for hvac: {g:.1} g = {l:.3} L{per_km}");
    }
    // The drive's own fuel beside it: the HVAC's share is not the AC's fuel penalty, which
    // compares a run with the AC off (userpass9 #3: only the HVAC's fuel was shown).
    if let (Some(l), Some(pct)) = (s.fuel_traction_l, s.fuel_hvac_pct) {
        let per_km = match s.fuel_traction_l_per_100km {
            Some(l100) => format!(" = {l100:.2} L/100 km"),
            None => String::new(),
        };
        let _ = writeln!(
            o,
            "fuel for traction: {l:.3} L{per_km}; hvac {pct:.1} % of it (not the AC penalty)"
        );
    }
    if let (Some(h), Some(d)) = (s.ev_hvac_kwh, s.ev_drive_kwh) {
        let penalty = match s.ev_range_penalty_pct {
            Some(p) => format!(" → range penalty {p:.1} %"),
            None if s.distance_m > 0.0 => {
                " (driving gave the battery energy back: no range penalty)".to_string()
            }
            None => " (no distance driven: no range penalty)".to_string(),
        };
        let _ = writeln!(o, "battery: hvac {h:.3} kWh, driving {d:.3} kWh{penalty}");
    }
    let _ = writeln!(
        o,
        "conservation residuals: energy {:.2e} J ({:.1e} of throughput), water {:.2e} g, CO₂ {:.2e} g",
        s.residual_energy_j, s.residual_energy_rel, s.residual_water_g, s.residual_co2_g
    );
    o
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A partial run's summary says so after the fields; a complete one is the plain summary.
    #[test]
    fn partial_summaries_are_marked() {
        let s = Summary {
            cycle: "c".into(),
            ..crate::engine::Engine::new(
                crate::config::Config::default(),
                crate::cycle::load("us06", std::path::Path::new(".")).unwrap(),
            )
            .unwrap()
            .summary(0.0)
        };
        let plain = serde_json::to_string_pretty(&s).unwrap() + "\n";
        assert_eq!(to_json(&s), plain);
        let v: serde_json::Value =
            serde_json::from_str(&to_json_ended(&s, &Ending::Interrupted)).unwrap();
        assert_eq!(v["interrupted"], true);
        assert_eq!(v["cycle"], "c");
        assert!(v.get("error").is_none());
        let e = to_json_ended(&s, &Ending::Error("t.csv: disk full".into()));
        let v: serde_json::Value = serde_json::from_str(&e).unwrap();
        assert_eq!(v["error"], "t.csv: disk full");
        assert!(v.get("interrupted").is_none());
        // The marker follows the summary's own fields, which keep their order.
        assert!(e.starts_with(plain.trim_end().trim_end_matches('}').trim_end()));
    }

    /// The text summary says when the coolant boiled, within 80 columns, and says nothing of
    /// it when it did not.
    #[test]
    fn a_boiled_coolant_is_told() {
        let mut s = crate::engine::Engine::new(
            crate::config::Config::default(),
            crate::cycle::load("us06", std::path::Path::new(".")).unwrap(),
        )
        .unwrap()
        .summary(0.0);
        s.coolant_boiling_s = Some(0.0);
        assert!(!table(&s).contains("boiled"));
        s.coolant_boiling_s = Some(419.0);
        let t = table(&s);
        assert!(t.contains("coolant boiled for 419 s"), "{t}");
        let at = t
            .lines()
            .position(|l| l.contains("coolant boiled"))
            .unwrap();
        let told: Vec<&str> = t.lines().skip(at).take(2).collect();
        assert!(told[1].contains("engine.radiator_w_k"), "{t}");
        assert!(told.iter().all(|l| l.chars().count() <= 80), "{told:?}");
    }
}
