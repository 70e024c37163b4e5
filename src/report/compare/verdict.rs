//! The verdict: what differs between the variants, in sentences, what changed most first.
//!
//! Each later variant against A, in this order: what the user compares them for (the cabin
//! air and the HVAC's energy), the larger change first; the difference behind it (the
//! quantity that changed most, relatively) and its effect on the cabin's heat balance, the
//! loads ranked by how much heat they moved; the mechanism in one sentence; then the cost
//! and the comfort.

use super::*;

/// What the HVAC draws over a run, kJ: the compressor's shaft work, the heater's
/// electricity (a PTC's heat, a heat pump's heat over its COP; none for an engine's heater
/// core, whose heat is the engine's waste) and the blower's.
fn hvac_kj(s: &Summary) -> f64 {
    s.e_compressor_kj + s.e_heater_elec_kj + s.e_blower_kj
}

/// A signed number with its unit, "+2 W" or "−3 W" (no "−0").
fn signed(v: f64, decimals: usize, unit: &str) -> String {
    let s = format!("{:.*}", decimals, v.abs());
    let zero = s.chars().all(|c| c == '0' || c == '.');
    let sign = if zero {
        "±"
    } else if v > 0.0 {
        "+"
    } else {
        "−"
    };
    format!("{sign}{s} {unit}").trim_end().to_string()
}

/// Both in auto, cabin airs this close at the end are the set-point held in both, K.
const SETPOINT_HELD_K: f64 = 0.1;
/// A cabin air this close to its set-point at the end is held there by the controller, K
/// (a pull-down at full power can end near the other variant's without reaching it).
const SETPOINT_NEAR_K: f64 = 0.5;
/// Mean cabin airs this far apart make the way to the set-point the story, K.
const MEAN_APART_K: f64 = 0.2;

/// `b` against `a` in percent of `a`, or None when `a` is about 0.
fn rel_pct(a: f64, b: f64) -> Option<f64> {
    (a.abs() > 1e-9 && a.is_finite() && b.is_finite()).then(|| 100.0 * (b - a) / a.abs())
}

/// What the HVAC ran in a variant (means over the run).
struct Ran {
    mode: String,
    fan_kg_s: f64,
    recirc_pct: f64,
    compressor_pct: f64,
    t_vent_c: f64,
}

impl Ran {
    fn of(r: &VariantResult) -> Ran {
        let x = &r.trace.ran;
        Ran {
            mode: r.summary.control_mode.clone(),
            fan_kg_s: x.fan_kg_s(),
            recirc_pct: 100.0 * x.recirc_frac(),
            compressor_pct: 100.0 * x.compressor_on(),
            t_vent_c: x.t_vent_c(),
        }
    }

    /// Whether the HVAC ran differently enough to be the story: another mode, 5 % more or
    /// less air, 5 points more or less recirculation or compressor time, or 1 K at the vents.
    fn differs(&self, o: &Ran) -> bool {
        self.mode != o.mode
            || rel_pct(o.fan_kg_s, self.fan_kg_s).is_some_and(|p| p.abs() >= 5.0)
            || (self.recirc_pct - o.recirc_pct).abs() >= 5.0
            || (self.compressor_pct - o.compressor_pct).abs() >= 5.0
            || (self.moves_air() && o.moves_air() && (self.t_vent_c - o.t_vent_c).abs() >= 1.0)
    }

    /// Whether any air came out of the vents: without, their "temperature" is the duct's,
    /// which follows the soak and says nothing of what the HVAC did (userpass9 #1).
    fn moves_air(&self) -> bool {
        self.fan_kg_s > 1e-6
    }

    fn text(&self) -> String {
        format!(
            "blower {:.3} kg/s, {:.0} % recirculated, AC compressor running {:.0} % of the time, \
             vents at {:.1} °C",
            self.fan_kg_s, self.recirc_pct, self.compressor_pct, self.t_vent_c
        )
    }
}

/// A few sentences on what the variants' numbers say, B (and C, …) against A, what changed
/// most first: one text per later variant, its parts on lines of their own (what is
/// compared; the cabin and the energy; what is behind it; the mechanism; the cost; the
/// comfort).
pub fn verdict(res: &CompareResult) -> Vec<String> {
    let a = &res.results[0];
    res.results[1..].iter().map(|b| against(a, b)).collect()
}

fn against(a: &VariantResult, b: &VariantResult) -> String {
    let (sa, sb) = (&a.summary, &b.summary);
    let (an, bn) = (&a.variant.name, &b.variant.name);
    let mut p = format!(
        "{bn} ({}) against {an} ({}).",
        sets_text(&b.variant),
        sets_text(&a.variant)
    );

    // 1. What the comparison is for, the larger change first: the cabin air (against how
    //    far A's cabin is from the outside air) and the HVAC's energy (against A's).
    // The end temperatures' difference as the two are shown (to 0.01 K), so that the text
    // agrees with itself ("0.03 K cooler (25.70 against 25.74 °C)").
    let dt = as_shown(sb.t_cabin_final_c, "°C") - as_shown(sa.t_cabin_final_c, "°C");
    let dt_mean = sb.t_cabin_mean_c - sa.t_cabin_mean_c;
    let (ea, eb) = (hvac_kj(sa), hvac_kj(sb));
    let ended = |d: f64| {
        if d.abs() < 0.005 {
            "the same".to_string()
        } else {
            format!(
                "{:.2} K {}",
                d.abs(),
                if d > 0.0 { "warmer" } else { "cooler" }
            )
        }
    };
    let (ra, rb) = (Ran::of(a), Ran::of(b));
    // Both in auto and at the set-point at the end: the end state is the controller's, so
    // the difference is in getting there (userpass10 #21: a heat pump's slower warm-up,
    // 8 K colder at 342 s and 93 s later to comfort, read "ends 0.01 K warmer").
    let held = |r: &VariantResult| {
        (r.summary.t_cabin_final_c - r.context.setpoint_c).abs() < SETPOINT_NEAR_K
    };
    let at_setpoint =
        ra.mode == "auto" && rb.mode == "auto" && dt.abs() < SETPOINT_HELD_K && held(a) && held(b);
    let cabin = if at_setpoint && dt_mean.abs() >= MEAN_APART_K {
        let later = match (sb.time_to_air_comfort_s, sa.time_to_air_comfort_s) {
            (Some(tb), Some(ta)) => format!(
                "; the air comes within 1 K of the set-point after {tb:.0} against {ta:.0} s \
                 ({})",
                signed(tb - ta, 0, "s")
            ),
            _ => String::new(),
        };
        format!(
            "the controller brings the cabin air to its set-point in both ({:.2} against {:.2} \
             °C at the end), but on the way it is {:.2} K {} on average over the run{later}",
            sb.t_cabin_final_c,
            sa.t_cabin_final_c,
            dt_mean.abs(),
            if dt_mean > 0.0 { "warmer" } else { "colder" }
        )
    } else {
        format!(
            "the cabin air ends {} ({:.2} against {:.2} °C; {} on average over the run)",
            ended(dt),
            sb.t_cabin_final_c,
            sa.t_cabin_final_c,
            signed(dt_mean, 2, "K")
        )
    };
    let heater = match (a.context.heat_pump, b.context.heat_pump) {
        (false, false) => "heater electricity".to_string(),
        (true, true) => "heat-pump electricity".to_string(),
        (false, true) => format!("heater electricity (in {bn} the heat pump's compressor)"),
        (true, false) => format!("heater electricity (in {an} the heat pump's compressor)"),
    };
    let energy = format!(
        "the HVAC draws {:.0} against {:.0} kJ ({}; AC compressor {:.0} against {:.0}, \
         {heater} {:.0} against {:.0}, blower {:.0} against {:.0} kJ)",
        eb,
        ea,
        rel_pct(ea, eb).map_or("—".into(), |x| signed(x, 1, "%")),
        sb.e_compressor_kj,
        sa.e_compressor_kj,
        sb.e_heater_elec_kj,
        sa.e_heater_elec_kj,
        sb.e_blower_kj,
        sa.e_blower_kj
    );
    let span_k = (a.context.t_amb_c - sa.t_cabin_final_c).abs().max(1.0);
    let score_t = if at_setpoint { dt_mean.abs() } else { dt.abs() } / span_k;
    let score_e = if ea.abs() > 1e-9 {
        (eb - ea).abs() / ea.abs()
    } else {
        (eb - ea).abs().min(1.0)
    };
    let (first, second) = if score_e > score_t {
        (energy, cabin)
    } else {
        (cabin, energy)
    };
    let _ = write!(p, "\nFor the cabin and the energy, {first}, and {second}.");

    // 2. The difference behind it: the quantity that changed most (relatively), and the
    //    loads ranked by the heat they moved.
    let loads: Vec<(&str, f64, f64)> = Load::NINE
        .iter()
        .map(|l| (l.info().label, a.load_mean_w(*l), b.load_mean_w(*l)))
        .collect();
    let hvac_k = Load::NINE
        .iter()
        .position(|l| *l == Load::Hvac)
        .unwrap_or(8);
    let d_hvac = loads[hvac_k].2 - loads[hvac_k].1;
    let d_loads: f64 = loads
        .iter()
        .enumerate()
        .filter(|(k, _)| *k != hvac_k)
        .map(|(_, (_, x, y))| y - x)
        .sum();
    let (ha, hb) = (a.trace.stats.h_out_mean(), b.trace.stats.h_out_mean());
    let h_pct = rel_pct(ha, hb).unwrap_or(0.0);
    let fan_pct = rel_pct(ra.fan_kg_s, rb.fan_kg_s).unwrap_or(0.0);
    let mut ranked: Vec<(&str, f64)> = loads
        .iter()
        .map(|(n, x, y)| (*n, y - x))
        .filter(|(_, d)| d.abs() >= 0.5)
        .collect();
    ranked.sort_by(|x, y| y.1.abs().total_cmp(&x.1.abs()));
    let effect = if ranked.is_empty() {
        "no load on the cabin moves by as much as 0.5 W on average".to_string()
    } else {
        let list: Vec<String> = ranked
            .iter()
            .take(5)
            .map(|(n, d)| format!("{n} {}", signed(*d, 0, "W")))
            .collect();
        format!(
            "the mean loads on the cabin, largest change first: {} (+ heats the cabin)",
            list.join(", ")
        )
    };
    let hvac_ran_differently = rb.differs(&ra);
    let cause = if hvac_ran_differently {
        format!(
            "{bn}'s HVAC ran differently: {} ({}) against {} ({})",
            rb.text(),
            rb.mode,
            ra.text(),
            ra.mode
        )
    } else if h_pct.abs() >= 10.0 && h_pct.abs() >= fan_pct.abs() {
        format!(
            "the largest relative difference is the outside film coefficient h_out, {hb:.1} \
             against {ha:.1} W/m²K ({})",
            signed(h_pct, 0, "%")
        )
    } else {
        "the HVAC ran the same way in both".to_string()
    };
    let _ = write!(p, "\nBehind it: {cause}; {effect}.");

    // 3. The mechanism, in one sentence.
    let amb = loads.iter().find(|(n, _, _)| *n == "ambient");
    let _ = write!(p, "\nMechanism: ");
    let hvac_abs = loads[hvac_k].1.abs();
    let share = if hvac_abs > 1e-9 {
        format!(
            ", {:.1} % of the {:.0} W the HVAC moves",
            100.0 * d_loads.abs() / hvac_abs,
            hvac_abs
        )
    } else {
        String::new()
    };
    // With the HVAC's settings held, a changed load leaves the cabin in the air stream:
    // at steady state T_cabin moves by ΔQ / (ṁ c_p) when the vents hold their temperature
    // (fresh air through the coil), less when the walls also take part.
    let g_w_k = ra.fan_kg_s * psychro::CP_DA_J_KGK;
    let held = !hvac_ran_differently && ra.mode == "manual" && ra.recirc_pct < 5.0;
    let bound = if held && g_w_k > 1.0 {
        format!(
            "; the air stream ({:.3} kg/s × c_p = {g_w_k:.0} W/K) carries it out, which at \
             steady state moves the cabin air by at most {:.2} K",
            ra.fan_kg_s,
            (d_loads / g_w_k).abs()
        )
    } else {
        String::new()
    };
    if hvac_ran_differently {
        // The cabin follows the HVAC only when the HVAC's own change is the larger and moves
        // it the way it went; otherwise the other loads moved it (e.g. recirculation in
        // manual mode: the coil holds the vents, so it changes the coil's load, and the
        // cabin moves with whatever else differs).
        let hvac_leads = d_hvac.abs() >= d_loads.abs() && (dt.abs() < 0.005 || d_hvac * dt > 0.0);
        let follows = if at_setpoint {
            // In auto the controller gives the cabin what its loads take, so neither
            // "follows" the other: the HVAC's change is the other loads' answered.
            if dt_mean.abs() >= MEAN_APART_K {
                // Nearer the outside air on average, the cabin exchanges less heat with it.
                let winter = sa.t_cabin_mean_c > a.context.t_amb_c;
                let nearer = (dt_mean < 0.0) == winter;
                format!(
                    "the controller answers the other loads, and they move with the cabin \
                     air: {bn}'s, {:.2} K {} on average, is {} the outside air, so it \
                     exchanges {} heat with it",
                    dt_mean.abs(),
                    if dt_mean > 0.0 { "warmer" } else { "colder" },
                    if nearer { "nearer" } else { "further from" },
                    if nearer { "less" } else { "more" }
                )
            } else {
                "the controller holds the cabin air at its set-point in both".to_string()
            }
        } else if hvac_leads && dt.abs() < 0.005 {
            // Nothing to follow: "follows the HVAC: it ends the same" read oddly (userpass9
            // #12). In auto the controller is why.
            if ra.mode == "auto" && rb.mode == "auto" {
                "the controller holds the cabin air at its set-point in both".to_string()
            } else {
                "the changes leave the cabin air where it was".to_string()
            }
        } else if hvac_leads {
            "the cabin air follows the HVAC".to_string()
        } else {
            let vents = if (rb.t_vent_c - ra.t_vent_c).abs() < 1.0 {
                format!(
                    " (the vents are within {:.2} K of each other: the HVAC's change is in \
                     what its coil takes from the intake, not in what reaches the cabin)",
                    (rb.t_vent_c - ra.t_vent_c).abs()
                )
            } else {
                String::new()
            };
            format!("the cabin air follows the other loads, not the HVAC{vents}")
        };
        // At the set-point in both the end says nothing more ("…: it ends 0.01 K warmer").
        let ends = if at_setpoint {
            String::new()
        } else {
            format!(": it ends {}", ended(dt))
        };
        let _ = write!(
            p,
            "the HVAC's own heat flow changes by {} while the other loads change by {} net, so \
             {follows}{ends}.",
            signed(d_hvac, 0, "W"),
            signed(d_loads, 0, "W"),
        );
        // The energy moved while the heat into the cabin did not: the change is in the air
        // the coil takes in (recirculation: the coil cools cabin air instead of outside air;
        // userpass10 #18 found a −43 % left unexplained).
        let e_pct = rel_pct(ea, eb).unwrap_or(0.0);
        let d_evap = sb.e_evap_kj - sa.e_evap_kj;
        let evap_mean_w = 1e3 * sa.e_evap_kj.abs() / sa.duration_s.max(1.0);
        if e_pct.abs() >= 5.0 && d_hvac.abs() < 0.05 * evap_mean_w {
            let _ = write!(
                p,
                " The HVAC's energy moves by {} with the heat it gives the cabin nearly the \
                 same: the coil takes {:.0} kJ from its intake in {bn} against {:.0} kJ in {an} \
                 ({}), so the difference is in the air it is fed ({:.0} % against {:.0} % \
                 recirculated), not in what reaches the cabin.",
                signed(e_pct, 1, "%"),
                sb.e_evap_kj,
                sa.e_evap_kj,
                signed(d_evap, 0, "kJ"),
                rb.recirc_pct,
                ra.recirc_pct
            );
        }
    } else if h_pct.abs() >= 10.0 {
        let sun: f64 = loads
            .iter()
            .filter(|(n, _, _)| n.starts_with("sun"))
            .map(|(_, x, y)| y - x)
            .sum();
        let amb_text = amb
            .and_then(|(_, x, y)| rel_pct(*x, *y).map(|pc| (y - x, pc)))
            .map_or(String::new(), |(d, pc)| {
                format!(
                    " the heat conducted in from outside by only {} ({}, the ambient load)",
                    signed(pc, 1, "%"),
                    signed(d, 0, "W")
                )
            });
        let _ = write!(
            p,
            "h_out is the film on the walls' and glass's outer side, in series with their \
             conduction and the inside film, so {} of it changes{amb_text} and sends more of the \
             sun the skins and glass absorb {} (sun {}); the loads' net {}{share}, is all that \
             reaches the cabin{bound}; the cabin air ends {}.",
            signed(h_pct, 0, "%"),
            // A stronger film takes more of the absorbed sun back outside; a weaker one
            // leaves more of it to the cabin (it said "less … into the cabin" beside a
            // positive sun load, userpass9 #1).
            if h_pct > 0.0 {
                "back outside"
            } else {
                "into the cabin"
            },
            signed(sun, 0, "W"),
            signed(d_loads, 0, "W"),
            ended(dt)
        );
    } else {
        let _ = write!(
            p,
            "the loads on the cabin change by {} net{share}, and the HVAC's own heat flow by \
             {}{bound}; the cabin air ends {}.",
            signed(d_loads, 0, "W"),
            signed(d_hvac, 0, "W"),
            ended(dt)
        );
    }

    // 4. What it costs: fuel for an engine, battery energy for an EV (each side its own).
    let cost = |s: &Summary| match (
        s.fuel_hvac_l,
        s.fuel_hvac_l_per_100km,
        s.ev_hvac_kwh,
        s.ev_range_penalty_pct,
    ) {
        (Some(l), Some(l100), _, _) => {
            Some(format!("{:.1} mL of fuel ({l100:.2} L/100 km)", l * 1e3))
        }
        (Some(l), None, _, _) => Some(format!("{:.1} mL of fuel", l * 1e3)),
        (_, _, Some(kwh), Some(pen)) => Some(format!(
            "{kwh:.3} kWh from the battery ({pen:.1} % of the range)"
        )),
        (_, _, Some(kwh), None) => Some(format!("{kwh:.3} kWh from the battery")),
        _ => None,
    };
    if let (Some(cb), Some(ca)) = (cost(sb), cost(sa)) {
        let _ = write!(p, "\nIt costs {cb} in {bn} against {ca} in {an}.");
        // Fuel and energy apart: the blower's electricity passes the alternator, so its kJ
        // costs more fuel than one at the compressor's shaft (economy::fuel_kg_s; userpass10
        // #19: energy +0.9 % beside fuel +12.1 %, unexplained).
        if let (Some(fb), Some(fa)) = (sb.fuel_hvac_l, sa.fuel_hvac_l) {
            let (f_pct, e_pct) = (rel_pct(fa, fb), rel_pct(ea, eb));
            if let (Some(f), Some(e)) = (f_pct, e_pct)
                && (f - e).abs() >= 5.0
                && (sb.e_blower_kj - sa.e_blower_kj).abs() >= 0.05 * ea.abs().max(1.0)
            {
                let _ = write!(
                    p,
                    " The fuel moves by {} against the energy's {}: the blower draws {:.0} \
                     against {:.0} kJ of electricity, and a kJ of it costs more fuel than a kJ \
                     at the compressor's shaft (it passes the alternator, \
                     engine.alternator_eff).",
                    signed(f, 1, "%"),
                    signed(e, 1, "%"),
                    sb.e_blower_kj,
                    sa.e_blower_kj
                );
            }
        }
    }
    // 5. Comfort is the operative temperature's (air and walls' radiation), which can stay
    //    off while the air is at the set-point: said so, not to read as a contradiction.
    // A variant whose climate control could not condition the air (off, an ICE parked with
    // its engine off, …) has no time counted (docs/cli.md).
    let uncounted = |s: &Summary| !s.comfort_counted;
    let why = crate::output::summary::not_counted_why;
    let op = "The operative temperature (air and the walls' radiation)";
    // A counted variant without a time either never got there or was stopped first (a
    // signal): "never" would claim what the part that ran cannot show.
    let not_within = |r: &VariantResult| {
        if r.interrupted {
            format!(
                "does not come within 1 K of the set-point in {} before its run stopped at \
                 {:.0} s",
                r.variant.name, r.summary.duration_s
            )
        } else {
            format!(
                "never comes within 1 K of the set-point in {}",
                r.variant.name
            )
        }
    };
    let _ = match (sb.time_to_comfort_s, sa.time_to_comfort_s) {
        _ if uncounted(sb) && uncounted(sa) => write!(
            p,
            "\nIn neither could the climate control condition the air: no time to comfort \
             is counted."
        ),
        (None, None) if uncounted(sb) || uncounted(sa) => {
            let (on, o, so) = if uncounted(sb) {
                (a, bn, sb)
            } else {
                (b, an, sa)
            };
            write!(
                p,
                "\n{op} {}; in {o} the time to comfort is not counted ({}).",
                not_within(on),
                why(so)
            )
        }
        (None, None) if !a.interrupted && !b.interrupted => {
            write!(p, "\n{op} comes within 1 K of the set-point in neither.")
        }
        (None, None) => write!(p, "\n{op} {}; it {}.", not_within(b), not_within(a)),
        (Some(tb), Some(ta)) => write!(
            p,
            "\n{op} comes within 1 K of the set-point after {tb:.0} s in {bn}, {ta:.0} s in {an}."
        ),
        (Some(tb), None) if uncounted(sa) => write!(
            p,
            "\n{op} comes within 1 K of the set-point after {tb:.0} s in {bn}; in {an} the \
             time to comfort is not counted ({}).",
            why(sa)
        ),
        (Some(tb), None) => write!(
            p,
            "\n{op} comes within 1 K of the set-point after {tb:.0} s in {bn}; it {}.",
            not_within(a)
        ),
        (None, Some(ta)) if uncounted(sb) => write!(
            p,
            "\nIn {bn} the time to comfort is not counted ({}); in {an} the operative \
             temperature comes within 1 K of the set-point after {ta:.0} s.",
            why(sb)
        ),
        (None, Some(ta)) => write!(
            p,
            "\n{op} {}; in {an} it does after {ta:.0} s.",
            not_within(b)
        ),
    };
    p
}
