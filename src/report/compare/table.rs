//! The difference table: A, B, B − A and % per metric.

use super::*;

/// The difference table's rows. The times of the temperature and RH rows are the probes'
/// up to where the runs got (all of them unless a signal stopped the runs).
pub(super) fn table_rows(results: &[VariantResult]) -> Vec<Row> {
    let dur = results[0].summary.duration_s;
    let times: Vec<usize> = (0..results[0].trace.probes.len())
        .filter(|&k| results[0].trace.probes[k].t_s <= dur)
        .collect();
    let t_of = |k: usize| results[0].trace.probes[k].t_s;
    let mut rows = Vec::new();
    let mut row = |metric: String, f: &dyn Fn(&VariantResult) -> f64| {
        rows.push(Row {
            metric,
            values: results.iter().map(f).collect(),
            why_none: Vec::new(),
        });
    };
    // The probe's own time (to 0.01 s): `--at 0.5` was labelled "at 0 s".
    let at = |k: usize| crate::check::shown((t_of(k) * 100.0).round() / 100.0);
    for &k in &times {
        row(format!("cabin T at {} s, °C", at(k)), &|r| {
            r.trace.probes[k].value().0
        });
    }
    row("cabin T final, °C".into(), &|r| r.summary.t_cabin_final_c);
    for &k in &times {
        row(format!("cabin RH at {} s, %", at(k)), &|r| {
            r.trace.probes[k].value().1
        });
    }
    row("cabin RH final, %".into(), &|r| {
        100.0 * r.summary.rh_cabin_final
    });
    row("time to comfort (operative), s".into(), &|r| {
        r.summary.time_to_comfort_s.unwrap_or(f64::NAN)
    });
    // The air's own pull-down, which hot cases reach long before the operative comfort
    // (the walls' radiation): the only pull-down time most of them have.
    row("time to comfort (air), s".into(), &|r| {
        r.summary.time_to_air_comfort_s.unwrap_or(f64::NAN)
    });
    for (i, l) in Load::NINE.iter().enumerate() {
        let n = l.info().label;
        row(format!("{n} mean, W"), &|r| r.load_mean_w(*l));
        row(format!("{n} peak, W"), &|r| r.trace.stats.load_peak(i));
    }
    row("h_out mean, W/m²K".into(), &|r| r.trace.stats.h_out_mean());
    // What the HVAC ran (in auto the controller's choice, not the dashboard's settings).
    row("blower mean, kg/s".into(), &|r| r.trace.ran.fan_kg_s());
    row("recirculated mean, %".into(), &|r| {
        100.0 * r.trace.ran.recirc_frac()
    });
    row("AC compressor running, %".into(), &|r| {
        100.0 * r.trace.ran.compressor_on()
    });
    row("vent T mean, °C".into(), &|r| r.trace.ran.t_vent_c());
    row("evaporator, kJ".into(), &|r| r.summary.e_evap_kj);
    row("AC compressor, kJ".into(), &|r| r.summary.e_compressor_kj);
    row("heater heat, kJ".into(), &|r| r.summary.e_heater_kj);
    // A heat pump's electricity is its compressor's, booked here and not in the AC's rows
    // (userpass10 #20 read "compressor 0.0" for a heat pump as no compressor at all).
    row("heater electricity (PTC or heat pump), kJ".into(), &|r| {
        r.summary.e_heater_elec_kj
    });
    row("blower, kJ".into(), &|r| r.summary.e_blower_kj);
    row("condensate, g".into(), &|r| r.summary.condensate_g);
    // Fogging: when water first condensed on a glass, and what the glass holds at the end
    // (userpass9 #4: a heat pump against a PTC fogged 5 min sooner, shown nowhere).
    row("time to fog, s".into(), &|r| {
        r.summary.time_to_fog_s.unwrap_or(f64::NAN)
    });
    row("glass water, g".into(), &|r| r.summary.glass_water_g);
    row("HVAC fuel, L".into(), &|r| {
        r.summary.fuel_hvac_l.unwrap_or(f64::NAN)
    });
    row("HVAC fuel, L/100 km".into(), &|r| {
        r.summary.fuel_hvac_l_per_100km.unwrap_or(f64::NAN)
    });
    // The whole drive's fuel: between an AC-on and an AC-off variant its % is the AC's fuel
    // penalty as `procedure` and `validate` define it (`procedure::ac_fuel_penalty_pct`).
    row("traction fuel, L/100 km".into(), &|r| {
        r.summary.fuel_traction_l_per_100km.unwrap_or(f64::NAN)
    });
    row("fuel (traction and HVAC), L".into(), &|r| match (
        r.summary.fuel_traction_l,
        r.summary.fuel_hvac_l,
    ) {
        (Some(t), Some(h)) => t + h,
        _ => f64::NAN,
    });
    row("EV HVAC energy, kWh".into(), &|r| {
        r.summary.ev_hvac_kwh.unwrap_or(f64::NAN)
    });
    row("EV range penalty, %".into(), &|r| {
        r.summary.ev_range_penalty_pct.unwrap_or(f64::NAN)
    });
    // Rows no variant has (fuel of an all-EV comparison) say nothing.
    // The times to comfort are kept when no variant has one, saying why each has none: the
    // climate control could not condition the air, the run stopped first (a signal), or
    // the cabin never got there.
    let why = |r: &VariantResult| {
        Some(if !r.summary.comfort_counted {
            "not counted"
        } else if r.interrupted {
            "not yet"
        } else {
            "never"
        })
    };
    for r in rows
        .iter_mut()
        .filter(|r| r.metric.starts_with("time to comfort"))
    {
        r.why_none = results.iter().map(why).collect();
    }
    // No fogging is "never" (or "not yet" in a run stopped first), shown only where some
    // variant fogged: a row of "never"s says nothing.
    let fog_why = |r: &VariantResult| Some(if r.interrupted { "not yet" } else { "never" });
    for r in rows.iter_mut().filter(|r| r.metric == "time to fog, s") {
        if r.values.iter().any(|v| v.is_finite()) {
            r.why_none = results.iter().map(fog_why).collect();
        }
    }
    rows.retain(|r| !r.why_none.is_empty() || r.values.iter().any(|v| v.is_finite()));
    rows
}

/// A row's unit: what follows its metric's last comma.
pub(super) fn unit_of(metric: &str) -> &str {
    metric.rsplit_once(", ").map_or("", |(_, u)| u)
}

/// Decimals a unit is shown with, the same in every column of its row.
pub(super) fn decimals(unit: &str) -> usize {
    match unit {
        "L" | "kWh" | "kg/s" => 3,
        "°C" | "L/100 km" => 2,
        "%" | "kJ" | "g" | "W/m²K" => 1,
        _ => 0, // W, s, ppm
    }
}

pub(super) fn num(v: f64, unit: &str) -> String {
    if !v.is_finite() {
        "—".into()
    } else {
        let d = decimals(unit);
        let s = format!("{v:.d$}");
        // No "-0.0".
        if s.trim_start_matches('-')
            .chars()
            .all(|c| c == '0' || c == '.')
        {
            s.trim_start_matches('-').to_string()
        } else {
            s
        }
    }
}

/// The value `x` as the table shows it in `unit` (its decimals): differences of values shown
/// are taken of these, so that they agree with what is read beside them (39.8 against 39.9
/// read "0.0"; userpass10 #22).
pub(super) fn as_shown(x: f64, unit: &str) -> f64 {
    num(x, unit).parse::<f64>().unwrap_or(x)
}

/// B − A and its percentage of A for a row, as shown. A temperature in °C has no
/// percentage: its zero is arbitrary (35 against 30 °C would be +17 % in °C, +1.6 % in K,
/// and −3 against 28 °C −111 %), so only the difference in K says how far it moved.
pub(super) fn diff(row: &Row, i: usize) -> (String, String) {
    let unit = unit_of(&row.metric);
    let (a, v) = (row.values[0], row.values[i]);
    let d = v - a;
    // The difference of the values as shown, so that the columns agree; the % stays of the
    // values.
    let d_shown = if d.is_finite() {
        as_shown(v, unit) - as_shown(a, unit)
    } else {
        d
    };
    // Nor has a share in % (RH, recirculation: a relative change of a percentage read as
    // points), nor a value whose sign flips (a load that turns from heating to cooling:
    // −220 % says nothing the difference does not).
    let flips = a * v < 0.0;
    let pct = if unit != "°C" && unit != "%" && !flips && d.is_finite() && a.abs() > 1e-12 {
        let p = format!("{:+.1}", 100.0 * d / a.abs());
        if p == "+0.0" || p == "-0.0" {
            "0.0".into()
        } else {
            p
        }
    } else {
        "—".into()
    };
    let ds = num(d_shown, unit);
    let ds = if d_shown.is_finite() && d_shown > 0.0 && ds != num(0.0, unit) {
        format!("+{ds}")
    } else {
        ds
    };
    (ds, pct)
}

/// The difference table: each variant (A the reference, then B, …), then each later one
/// against A (− and %). A legend above names the letters.
pub fn table(res: &CompareResult) -> String {
    // Each variant by its one name (`--variant R:…` is R in the columns, R−A, the figures and
    // the verdict; it was "C R" and C−A here; userpass10 #23).
    let names: Vec<String> = res.results.iter().map(|r| r.variant.name.clone()).collect();
    let cw = names
        .iter()
        .map(|n| n.chars().count() + 2)
        .max()
        .unwrap_or(0)
        .max(12);
    // Wide enough for the longest "B−A" heading.
    let a_len = names[0].chars().count();
    let dw = names[1..]
        .iter()
        .map(|n| n.chars().count() + a_len + 3)
        .max()
        .unwrap_or(0)
        .max(12);
    let mut o = String::new();
    if res.interrupted {
        let (at, differ) = res.stops();
        let _ = writeln!(
            o,
            "interrupted: the variants stopped at {at}{}",
            if differ {
                " (different lengths of the cycle: the totals below do not compare)"
            } else {
                ""
            }
        );
    }
    for r in &res.results {
        let _ = writeln!(o, "{}: {}", r.variant.name, sets_text(&r.variant));
    }
    let mw = res
        .rows
        .iter()
        .map(|r| r.metric.chars().count() + 2)
        .max()
        .unwrap_or(26);
    let mut head = format!("{:<mw$}", "");
    for n in &names {
        let _ = write!(head, "{n:>cw$}");
    }
    for n in &names[1..] {
        let _ = write!(head, "{:>dw$}{:>9}", format!("{n}−{}", names[0]), "%");
    }
    let _ = writeln!(o, "{}", head.trim_end());
    for row in &res.rows {
        let unit = unit_of(&row.metric);
        let mut line = format!("{:<mw$}", row.metric);
        for i in 0..row.values.len() {
            let _ = write!(line, "{:>cw$}", row.shown(i, unit));
        }
        for i in 1..row.values.len() {
            let (d, pct) = diff(row, i);
            let _ = write!(line, "{d:>dw$}{pct:>9}");
        }
        let _ = writeln!(o, "{line}");
    }
    o
}

pub(super) fn sets_text(v: &Variant) -> String {
    if v.sets.is_empty() {
        "the configuration as given".into()
    } else {
        v.sets.join(", ")
    }
}
