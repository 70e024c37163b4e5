//! Climate controllers: the dashboard's manual settings, an automatic climate controller
//! (a target discharge temperature from the cabin error and the ambient, as production
//! automatic climate controls compute it), the thesis's ideal pull-down load, and off.

use super::hvac::{HvacParams, flap};
use serde::{Deserialize, Serialize};

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ControlMode {
    /// The Simscape dashboard: fan, heat dial, AC and recirculation as set.
    Manual,
    /// An automatic climate controller holding `setpoint_c` (docs/model.md, "Controllers").
    Auto,
    /// The thesis's idealised AC load: the capacity a pull-down in `pulldown_s` needs.
    Ideal,
    /// Climate system off (a parked car, or the "AC off" run of a test): no blower, no
    /// compressor, no heat.
    Off,
}

impl ControlMode {
    pub const ALL: [ControlMode; 4] = [
        ControlMode::Manual,
        ControlMode::Auto,
        ControlMode::Ideal,
        ControlMode::Off,
    ];
    pub fn name(self) -> &'static str {
        match self {
            ControlMode::Manual => "manual",
            ControlMode::Auto => "auto",
            ControlMode::Ideal => "ideal",
            ControlMode::Off => "off",
        }
    }
}

/// Auto, cooling: when the flap takes cabin air instead of outside air.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RecircRule {
    /// Differential enthalpy (ASHRAE 90.1-2010 §6.5.1.1.3, an economizer's
    /// high-limit shut-off): recirculate while the outside air's enthalpy exceeds the
    /// cabin's, so the coil is fed whichever air costs it less.
    #[default]
    Enthalpy,
    /// Fixed dry bulb: recirculate while the ambient is `auto_recirc_above_k` above the
    /// set-point (cabin before 25 Dec 2026).
    DryBulb,
}

/// Config section `[control]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ControlParams {
    pub mode: ControlMode,
    /// Cabin set-point (auto) and comfort temperature T_comf (ideal), °C.
    pub setpoint_c: f64,
    /// Auto: PI gains of the target discharge temperature on the cabin error, K per K and
    /// K per K·s.
    pub kp_per_k: f64,
    pub ki_per_k_s: f64,
    /// Auto: ambient gain of the target discharge temperature, K per K of set-point above
    /// ambient (the walls' and the fresh air's load grow with it).
    pub ambient_gain: f64,
    /// Auto: bounds of the target discharge temperature, °C.
    pub discharge_min_c: f64,
    pub discharge_max_c: f64,
    /// Blower range the automatic mode uses, kg/s.
    pub fan_min_kg_s: f64,
    pub fan_max_kg_s: f64,
    /// Auto: the blower runs at `fan_min_kg_s` while the target discharge temperature is
    /// within `fan_low_dt_k` of the cabin and at `fan_max_kg_s` from `fan_full_dt_k` on
    /// (linear between), K: the heat delivered then grows monotonically with the target.
    pub fan_low_dt_k: f64,
    pub fan_full_dt_k: f64,
    /// Auto, heating: the blower is full from a target this far above the cabin, K (heating
    /// fresh air costs heat: more discharge temperature before more air).
    pub fan_full_heat_dt_k: f64,
    /// Auto, heating from a cold heat source: the blower stays at `fan_min_kg_s` until the
    /// heater core's hot side (coolant, or the EV heater loop) is [`BLOWER_RAMP_K`] below
    /// this (or below the target plus the core's approach, if lower) and reaches its
    /// objective speed at it, °C (the service manuals' cold-engine blower delay:
    /// docs/model.md, "Controllers").
    pub blower_warm_c: f64,
    /// Below this ambient temperature the automatic mode keeps the compressor off, °C.
    pub ac_lockout_c: f64,
    /// Auto: the compressor cools only when the discharge target is this far below the
    /// intake air, and the EV heater heats only when it is this far above the coil's
    /// outlet, K.
    pub cool_deadband_k: f64,
    /// Auto: dehumidify when the cabin's relative humidity is above this, 0..1.
    pub rh_max: f64,
    /// Auto: dehumidify (defog) when the cabin dew point is within this of the windshield's
    /// temperature, K; the evaporator is then held this far below the glass and below the
    /// cabin dew point.
    pub fog_margin_k: f64,
    /// Auto, cooling: when to recirculate (differential enthalpy or fixed dry bulb).
    pub auto_recirc: RecircRule,
    /// Auto, `auto_recirc = "dry_bulb"`: recirculate while cooling when the ambient is this
    /// much above the set-point, K; a negative value never does.
    pub auto_recirc_above_k: f64,
    /// Auto: recirculate partially while heating when the ambient is this much below the
    /// set-point, K, as far as the windshield's fogging margin allows (production controls
    /// with a windshield humidity sensor); a negative value never does.
    pub auto_recirc_below_k: f64,
    /// Auto, cold: the fogging slack (windshield − `fog_margin_k` − cabin dew point) over
    /// which the flap goes from fresh air to `hvac.recirc_fraction`, K.
    pub cold_recirc_band_k: f64,
    /// Pull-down time t_p of the ideal mode, s.
    pub pulldown_s: f64,
    /// Largest heating the ideal mode may ask for, W (cooling is bounded by the evaporator).
    pub ideal_heat_max_w: f64,
}

impl Default for ControlParams {
    fn default() -> Self {
        Self {
            mode: ControlMode::Manual,
            setpoint_c: 22.0,
            kp_per_k: 8.0,
            ki_per_k_s: 0.1,
            ambient_gain: 0.3,
            discharge_min_c: 0.0,
            discharge_max_c: 70.0,
            fan_min_kg_s: 0.02,
            fan_max_kg_s: 0.15,
            fan_low_dt_k: 2.0,
            fan_full_dt_k: 20.0,
            fan_full_heat_dt_k: 45.0,
            blower_warm_c: 50.0,
            ac_lockout_c: 3.0,
            cool_deadband_k: 0.5,
            rh_max: 0.6,
            fog_margin_k: 3.0,
            auto_recirc: RecircRule::Enthalpy,
            auto_recirc_above_k: 8.0,
            auto_recirc_below_k: 10.0,
            cold_recirc_band_k: 3.0,
            pulldown_s: 600.0,
            ideal_heat_max_w: 6000.0,
        }
    }
}

/// What the controller asks of the loop this step. The loop consumes it as given; the
/// evaporator's own physics decides how close its outlet gets to `t_evap_c`.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Commands {
    pub fan_kg_s: f64,
    pub blend: f64,
    /// Compressor on.
    pub ac: bool,
    /// Where the recirculation flap goes: the share of the intake drawn from the cabin.
    pub recirc_frac: f64,
    /// Evaporator temperature target while the compressor runs, °C.
    pub t_evap_c: f64,
    /// The EV heater loop's supply target while the blend door sends air through the core,
    /// °C: the automatic mode's discharge target plus the core's approach
    /// ([`HEATER_APPROACH_K`]), as far as the loop's own `ev.t_supply_c`; `+∞` is that supply
    /// temperature (the dashboard's heat dial); `−∞` holds the heater off (inside the
    /// heating deadband). The engine's coolant ignores it.
    pub t_heat_c: f64,
    /// The share of the discharge the mode doors send through the defroster onto the
    /// windshield, 0..1 (`hvac::defrost`).
    pub defrost_share: f64,
}

/// What the heater core needs between its hot side and the air it discharges, K: the
/// automatic mode asks for no discharge above the hot side less this, and an EV heater
/// loop held this far above the discharge target gives it.
pub const HEATER_APPROACH_K: f64 = 5.0;

/// The span over which the cold-start blower rises from its minimum to its objective speed
/// as the hot side warms, K: a ramp, not a switch, so the blower and the heat it draws from
/// the source settle instead of chattering (GM's "as the coolant warms up, the fan speed
/// will gradually increase").
pub const BLOWER_RAMP_K: f64 = 10.0;

/// The span of discharge target above its floor (`discharge_min_c`) over which the cooling
/// blower rises to full, K: production automatic controls run the blower from the target,
/// at its highest at the coldest target (Mazda service manuals, "Airflow volume control
/// [full-auto air conditioner]") [eng: the span].
pub const FAN_FLOOR_BAND_K: f64 = 2.0;

/// The spans over which the automatic mode's dehumidifying comes in past its thresholds
/// (the cabin dew point `fog_margin_k` below the glass, the RH `rh_max`): K of dew point and
/// a fraction of RH. Ramps, not switches, like the blower's [eng: the spans, small beside
/// the margin of 3 K and the RH band of production humidity control].
pub const DEHUMIDIFY_RAMP_K: f64 = 0.5;
pub const DEHUMIDIFY_RAMP_RH: f64 = 0.02;

/// The span of discharge target above the cabin over which the automatic mode doors go from
/// the face vents to floor mode with its defroster bleed (`hvac.defrost_share`), K: a ramp,
/// not a switch, like the blower's [eng].
pub const DEFROST_RAMP_K: f64 = 5.0;

/// How far before a bound (of the discharge target, or of the integral at ± the bounds'
/// span) the PI integral starts to slow, K: over this band its rate falls linearly to zero
/// instead of switching off at the bound. Conditional integration with a hard switch (Åström &
/// Hägglund, *Advanced PID Control*, ISA 2006, §3.5) makes the integral's rate jump where
/// the target meets its bound; while warming up, the state slides along that bound and the
/// rate flips at every evaluation, which an error-controlled solver can only follow with
/// rejected steps (a −7 °C EV UDDS in auto: 1,688 steps taken, 103 rejected, 38
/// Jacobians; with the band 1,520, 5 and 5). A quarter kelvin of target is below what the
/// controller shows (0.1 K) to move: the heater's energy by 0.04 %, the time to comfort by
/// 4 s [eng].
pub const ANTI_WINDUP_BAND_K: f64 = 0.25;

/// What the controller senses: the sensors of a production automatic climate control.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Sensed {
    pub t_cabin_c: f64,
    pub t_amb_c: f64,
    /// Cabin dew point, °C, and the windshield's temperature, °C (fogging risk).
    pub t_dew_cabin_c: f64,
    pub t_glass_c: f64,
    pub rh_cabin: f64,
    /// The air entering the evaporator (intake mix), °C.
    pub t_intake_c: f64,
    /// The heater core's hot side (coolant, or the EV heater loop) now, and warmed up
    /// (thermostat, or the loop's supply temperature), °C.
    pub t_hot_c: f64,
    pub t_hot_warm_c: f64,
    /// Moist-air enthalpy of the outside air and of the cabin's (return) air, J/kg dry air.
    pub h_amb_j_kg: f64,
    pub h_cabin_j_kg: f64,
}

/// The target discharge temperature TAO, °C, and the rate of the PI integral, K/s: the
/// set-point, an ambient feed-forward and a PI on the cabin error, bounded, with
/// conditional-integration anti-windup (softened over [`ANTI_WINDUP_BAND_K`]). The
/// controller is continuous (its integral is a state the solver integrates like any
/// other), so its answer does not depend on a step:
/// a production ECU samples at 10–100 Hz, far faster than the cabin's 16 s (docs/model.md,
/// "Solver").
pub fn discharge_target(p: &ControlParams, s: &Sensed, integral: f64) -> (f64, f64) {
    let e = s.t_cabin_c - p.setpoint_c;
    let base = p.setpoint_c + p.ambient_gain * (p.setpoint_c - s.t_amb_c);
    // No target above what the heater core can reach (a PTC loop at 60 °C cannot give
    // 70 °C air): the integral would wind up against it.
    // (`max` then `min`, not `clamp`: a discharge limit below the set-point is allowed.)
    let hi = (s.t_hot_warm_c - HEATER_APPROACH_K)
        .max(p.setpoint_c)
        .min(p.discharge_max_c);
    let lo = p.discharge_min_c.min(hi);
    let u = base - p.kp_per_k * e - integral;
    // Integrate only when that does not push further into a bound, nor the integral past
    // the span of the bounds.
    // Integration slows to nothing over the last `ANTI_WINDUP_BAND_K` before a bound, so the
    // rate is continuous: at either sign of `e` it is `ki e` times a factor in 0..1 (the two
    // sides meet at `e = 0`, where the rate is 0 anyway).
    let span = hi - lo;
    let room = |k: f64| (k / ANTI_WINDUP_BAND_K).clamp(0.0, 1.0);
    let share = if e > 0.0 {
        room(u - lo).min(room(span - integral))
    } else {
        room(hi - u).min(room(integral + span))
    };
    (u.clamp(lo, hi), p.ki_per_k_s * e * share)
}

/// The automatic controller's commands for a discharge target `tao_c` (the structure of a
/// production automatic climate control, docs/model.md "Controllers"): blower from the
/// target's distance from the cabin (the cabin error through the PI, and the load through
/// its integral); the compressor only to cool (target below the intake air) or to dehumidify (cabin
/// RH high, or the dew point near the windshield's temperature), never below the ambient
/// lock-out; the evaporator held at the discharge target (raised in mild weather) or lower
/// when dehumidifying; the blend door reheating only to the discharge target; the flap by
/// [`auto_recirc_frac`].
pub fn auto_commands(p: &ControlParams, h: &HvacParams, s: &Sensed, tao_c: f64) -> Commands {
    let dt = tao_c - s.t_cabin_c;
    let full = if dt > 0.0 {
        p.fan_full_heat_dt_k
    } else {
        p.fan_full_dt_k
    };
    let mut share = ((dt.abs() - p.fan_low_dt_k) / (full - p.fan_low_dt_k)).clamp(0.0, 1.0);
    let cool = tao_c < s.t_intake_c - p.cool_deadband_k;
    if cool {
        // Maximum cooling: a target at its floor asks for all the air there is, whatever its
        // distance from the cabin (from a 0 °C floor a cabin below 20 °C never reached
        // `fan_full_dt_k`, and settled above a low set-point with the blower in hand,
        // userpass5 #8); full over the last FAN_FLOOR_BAND_K above the floor.
        let at_floor = (p.discharge_min_c + FAN_FLOOR_BAND_K - tao_c) / FAN_FLOOR_BAND_K;
        share = share.max(at_floor.clamp(0.0, 1.0));
    }
    let mut fan = p.fan_min_kg_s + (p.fan_max_kg_s - p.fan_min_kg_s) * share;
    // Dehumidifying: from a dew point within `fog_margin_k` of the glass or an RH above
    // `rh_max`, as before, and in full DEHUMIDIFY_RAMP_K and DEHUMIDIFY_RAMP_RH past them: a
    // switch there held the cabin on the threshold, its coil target and reheat jumping at
    // every evaluation (a humid 30 °C day in auto, an EV: 29,962 steps for UDDS, 35,795
    // rejected; session 22).
    let fog_share =
        ((s.t_dew_cabin_c - (s.t_glass_c - p.fog_margin_k)) / DEHUMIDIFY_RAMP_K).clamp(0.0, 1.0);
    let rh_share = ((s.rh_cabin - p.rh_max) / DEHUMIDIFY_RAMP_RH).clamp(0.0, 1.0);
    let dry_share = fog_share.max(rh_share);
    let dehumidify = dry_share > 0.0;
    let ac = h.ac && s.t_amb_c > p.ac_lockout_c && (cool || dehumidify);
    // Evaporator target: the discharge target itself (no cooling below it), lower when
    // dehumidifying (as far as the share says: at its start the coil is at the intake's
    // temperature and takes nothing), never below the refrigerant's own limit.
    let mut t_evap = if cool { tao_c } else { s.t_intake_c };
    if dehumidify {
        let dry = (s.t_glass_c - p.fog_margin_k).min(s.t_dew_cabin_c - p.fog_margin_k);
        t_evap += dry_share * (t_evap.min(dry) - t_evap);
    }
    let t_evap = t_evap.max(h.t_evap_c);
    // The blend door: the share through the core that mixes the coil's outlet up to the
    // target, fed forward from the two temperatures (air-mix opening of the service
    // manuals).
    let t_coil = if ac { t_evap } else { s.t_intake_c };
    let blend = if tao_c <= t_coil {
        0.0
    } else if s.t_hot_c > t_coil + 1.0 {
        ((tao_c - t_coil) / (s.t_hot_c - t_coil)).clamp(0.0, 1.0)
    } else {
        1.0
    };
    // Heat asked of a cold heater blows cold air: the blower held low until the hot side is
    // warm — at `blower_warm_c`, or where it gives the target, whichever is lower (a loop
    // held just above a mild target is warm for it) — rising over the last BLOWER_RAMP_K.
    if tao_c > s.t_cabin_c && !cool {
        let t_warm = p.blower_warm_c.min(tao_c + HEATER_APPROACH_K);
        let ramp = ((s.t_hot_c - (t_warm - BLOWER_RAMP_K)) / BLOWER_RAMP_K).clamp(0.0, 1.0);
        fan = p.fan_min_kg_s + (fan - p.fan_min_kg_s) * ramp;
    }
    // The EV heater: its power modulated (PWM) to hold the loop just warm enough for the
    // target, and off while the target is inside the deadband above the coil's outlet (the
    // compressor's deadband, mirrored): a request of tens of watts does not warm a loop.
    let t_heat = if tao_c > t_coil + p.cool_deadband_k {
        tao_c + HEATER_APPROACH_K
    } else {
        f64::NEG_INFINITY
    };
    // The mode doors: heating goes to the floor, with part of the discharge through the
    // defroster onto the windshield (floor mode of the service manuals); cooling to the
    // face vents.
    let defrost_share = if cool {
        0.0
    } else {
        h.defrost_share * ((tao_c - s.t_cabin_c) / DEFROST_RAMP_K).clamp(0.0, 1.0)
    };
    Commands {
        fan_kg_s: fan,
        blend,
        ac,
        recirc_frac: auto_recirc_frac(p, h, s, cool, tao_c),
        t_evap_c: t_evap,
        t_heat_c: t_heat,
        defrost_share,
    }
}

/// The automatic flap. Cooling: cabin air while it costs the coil less than outside air —
/// `hvac.recirc_fraction · clamp((h_amb − h_cabin)/RECIRC_ENTHALPY_BAND_J_KG, 0, 1)`, the
/// differential-enthalpy rule of air-side economizers (ASHRAE 90.1-2010 §6.5.1.1.3), whose
/// switch sits where both intakes carry the same enthalpy, so the coil's load does not jump
/// at it — or, under `auto_recirc = "dry_bulb"`, fully above a fixed ambient. Heating in the
/// cold: as much cabin air as keeps the cabin's dew point clear of the windshield —
/// `hvac.recirc_fraction` with `cold_recirc_band_k` of slack beyond the fogging margin,
/// fresh air once the dew point is within `fog_margin_k` of the glass, so the occupants'
/// water leaves with the fresh air instead of on the glass (the partial recirculation that
/// production controls with a windshield humidity sensor use for heat-up in the cold,
/// docs/model.md "Controllers"). The dashboard's button recirculates always.
fn auto_recirc_frac(p: &ControlParams, h: &HvacParams, s: &Sensed, cool: bool, tao_c: f64) -> f64 {
    if h.recirc {
        return h.recirc_fraction;
    }
    match p.auto_recirc {
        // Cooling judged against the outside air, not the intake, which the flap itself
        // mixes: against the intake, recirculating could end the cooling that asked for it
        // and fresh air start it again, the command flipping at every evaluation (found by
        // review). Outside air the target would not have cooled is free cooling: fresh.
        RecircRule::Enthalpy => {
            let outside_needs_cooling =
                ((s.t_amb_c - p.cool_deadband_k - tao_c) / RECIRC_COOL_RAMP_K).clamp(0.0, 1.0);
            if outside_needs_cooling > 0.0 {
                let excess_j_kg = s.h_amb_j_kg - s.h_cabin_j_kg;
                let by_enthalpy = (excess_j_kg / RECIRC_ENTHALPY_BAND_J_KG).clamp(0.0, 1.0);
                return h.recirc_fraction * by_enthalpy * outside_needs_cooling;
            }
        }
        RecircRule::DryBulb if cool => {
            let hot =
                p.auto_recirc_above_k >= 0.0 && s.t_amb_c > p.setpoint_c + p.auto_recirc_above_k;
            return if hot { h.recirc_fraction } else { 0.0 };
        }
        RecircRule::DryBulb => {}
    }
    // Cold: in full from COLD_RECIRC_RAMP_K below the line on, over a ramp, not a switch
    // (a switch at the line made a cold UDDS's HVAC energy jump 31 % between an ambient of
    // 11.9999 and 12.0000 °C at the 22 °C set-point; userpass13 #3).
    let cold = if p.auto_recirc_below_k >= 0.0 {
        ((p.setpoint_c - p.auto_recirc_below_k - s.t_amb_c) / COLD_RECIRC_RAMP_K).clamp(0.0, 1.0)
    } else {
        0.0
    };
    if cold == 0.0 {
        return 0.0;
    }
    // A cabin to be cooled on a cold day takes fresh air, which cools it for nothing (the
    // economizer's rule, as above). Judged against the cabin air, not against the intake
    // the flap itself mixes, and over a ramp, not a switch: judged against the intake (the
    // compressor's `cool`), fresh air ended the cooling that recirculation had asked for and
    // recirculating started it again, the command flipping with the flap's own position
    // (a 10 °C day in auto at 22 °C: 71,368 steps for UDDS, 43,917 rejected; userpass10).
    let free_cooling =
        ((s.t_cabin_c - p.cool_deadband_k - tao_c) / RECIRC_COOL_RAMP_K).clamp(0.0, 1.0);
    let slack_k = s.t_glass_c - p.fog_margin_k - s.t_dew_cabin_c;
    h.recirc_fraction
        * cold
        * (slack_k / p.cold_recirc_band_k).clamp(0.0, 1.0)
        * (1.0 - free_cooling)
}

/// The span of ambient below `set-point − auto_recirc_below_k` over which the cold rule's
/// recirculation comes in, K [eng]: a ramp like the others of the flap.
const COLD_RECIRC_RAMP_K: f64 = 2.0;

/// The enthalpy excess of outside over cabin air over which the flap goes from fresh air to
/// `hvac.recirc_fraction` while cooling [eng]: 1 kJ/kg is 1 K of dry bulb, or 0.4 g/kg of
/// humidity, so the flap moves smoothly through the crossing instead of snapping (a step
/// of the command at the crossing would cost the solver short steps) and is fully over
/// well inside a pull-down.
const RECIRC_ENTHALPY_BAND_J_KG: f64 = 1000.0;

/// The span of target below the outside air (less `cool_deadband_k`) over which the
/// enthalpy rule comes in, K [eng]: a ramp, not a switch, like the blower's.
const RECIRC_COOL_RAMP_K: f64 = 1.0;

/// The commands at one state: the dashboard's settings (manual; ideal mode acts on the
/// supply instead, see [`ideal_source_w`]), the automatic controller's, or nothing (off);
/// with the rate of the automatic controller's integral, K/s (0 in the other modes).
#[inline(always)]
pub fn commands(p: &ControlParams, h: &HvacParams, s: &Sensed, integral: f64) -> (Commands, f64) {
    match p.mode {
        ControlMode::Manual | ControlMode::Ideal => (
            Commands {
                fan_kg_s: h.fan_kg_s,
                blend: h.heat,
                ac: h.ac,
                recirc_frac: flap::target(h, h.recirc),
                t_evap_c: h.t_evap_c,
                t_heat_c: f64::INFINITY,
                // The dashboard has no mode dial: all the air through the vents.
                defrost_share: 0.0,
            },
            0.0,
        ),
        ControlMode::Auto => {
            let (tao, rate) = discharge_target(p, s, integral);
            (auto_commands(p, h, s, tao), rate)
        }
        ControlMode::Off => (
            Commands {
                fan_kg_s: 0.0,
                blend: 0.0,
                ac: false,
                recirc_frac: flap::target(h, h.recirc),
                t_evap_c: h.t_evap_c,
                t_heat_c: f64::NEG_INFINITY,
                defrost_share: 0.0,
            },
            0.0,
        ),
    }
}

/// The ideal mode's sensible source in the supply duct, W (negative cools): what holds the
/// thesis's pull-down against `others_w`, the rest of the cabin's heat, bounded by the
/// evaporator's capacity and `ideal_heat_max_w`.
#[inline(always)]
pub fn ideal_source_w(
    p: &ControlParams,
    others_w: f64,
    capacity_j_k: f64,
    t_cabin_c: f64,
    tc_s: f64,
    evap_q_max_w: f64,
) -> f64 {
    ideal_q_w(others_w, capacity_j_k, t_cabin_c, p.setpoint_c, tc_s)
        .clamp(-evap_q_max_w, p.ideal_heat_max_w)
}

/// The thesis's pull-down time constant t_c = t_p / ln|T_0 − T_comf| (the log held ≥ 1 so a
/// start near comfort does not divide by ~0).
pub fn pulldown_tc_s(pulldown_s: f64, t0_c: f64, t_comf_c: f64) -> f64 {
    pulldown_s / (t0_c - t_comf_c).abs().ln().max(1.0)
}

/// Q_AC = −(Σ other loads) − C (T_c − T_comf)/t_c, W (negative cools).
pub fn ideal_q_w(other_loads_w: f64, c_j_k: f64, t_cabin_c: f64, t_comf_c: f64, tc_s: f64) -> f64 {
    -other_loads_w - c_j_k * (t_cabin_c - t_comf_c) / tc_s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn thesis_pulldown_time_constant() {
        // docs/model.md, "Controllers": T_0 60 °C, T_comf 25 °C, t_p 600 s → t_c 168.8 s.
        assert!((pulldown_tc_s(600.0, 60.0, 25.0) - 168.8).abs() < 0.05);
        assert_eq!(pulldown_tc_s(600.0, 25.5, 25.0), 600.0);
    }

    fn sensed(t_cabin_c: f64, t_amb_c: f64) -> Sensed {
        Sensed {
            t_cabin_c,
            t_amb_c,
            t_dew_cabin_c: 5.0,
            t_glass_c: t_amb_c,
            rh_cabin: 0.4,
            t_intake_c: t_amb_c,
            t_hot_c: 90.0,
            t_hot_warm_c: 90.0,
            // Both airs at 10 g/kg: the enthalpy differs by the dry bulb alone.
            h_amb_j_kg: crate::physics::psychro::enthalpy_j_kg(t_amb_c, 0.010),
            h_cabin_j_kg: crate::physics::psychro::enthalpy_j_kg(t_cabin_c, 0.010),
        }
    }

    /// Issue 21, item 5: a target a few tenths of a kelvin above the intake (tens of watts at
    /// the minimum blower) keeps the EV heater off; a real request holds the loop at the
    /// target plus the core's 5 K, not at the loop's 60 °C supply.
    #[test]
    fn ev_heater_held_off_in_the_deadband_and_modulated_beyond() {
        let (p, h) = (ControlParams::default(), HvacParams::default());
        let mut s = sensed(22.0, 22.0);
        s.t_intake_c = 22.0;
        // 0.4 K above a 22 °C intake with the AC off: inside the 0.5 K deadband.
        let c = auto_commands(&p, &h, &s, 22.4);
        assert_eq!(c.t_heat_c, f64::NEG_INFINITY, "{c:?}");
        // 3 K above: the loop is asked for 25 + 5 °C.
        let c = auto_commands(&p, &h, &s, 25.0);
        assert_eq!(c.t_heat_c, 30.0, "{c:?}");
        // The dashboard's heat dial heats to the loop's supply temperature; off, never.
        let (m, _) = commands(&ControlParams::default(), &h, &s, 0.0);
        assert_eq!(m.t_heat_c, f64::INFINITY);
        let off = ControlParams {
            mode: ControlMode::Off,
            ..Default::default()
        };
        assert_eq!(commands(&off, &h, &s, 0.0).0.t_heat_c, f64::NEG_INFINITY);
    }

    /// Issue 21, item 6: at a cold start the blower waits for the heat source, not for a
    /// source 10 K above a cold cabin: at −7 °C with the coolant at 12.5 °C (where the blower
    /// went full) it is at its minimum; it rises over the 10 K below 50 °C (the manuals'
    /// 49–56 °C) and is at its objective speed from there. A mild target needs less: the
    /// ramp ends at the target plus the core's 5 K.
    #[test]
    fn cold_start_blower_waits_for_the_heat_source() {
        let (p, h) = (ControlParams::default(), HvacParams::default());
        let at = |t_hot_c: f64, tao_c: f64| {
            let mut s = sensed(-5.0, -7.0);
            s.t_hot_c = t_hot_c;
            auto_commands(&p, &h, &s, tao_c).fan_kg_s
        };
        // 60 K above the cabin at 45 K for full heating blower: full once warm.
        assert_eq!(at(12.5, 55.0), p.fan_min_kg_s);
        assert_eq!(at(40.0, 55.0), p.fan_min_kg_s);
        assert!((at(45.0, 55.0) - 0.5 * (p.fan_min_kg_s + p.fan_max_kg_s)).abs() < 1e-12);
        assert_eq!(at(50.0, 55.0), p.fan_max_kg_s);
        assert_eq!(at(90.0, 55.0), p.fan_max_kg_s);
        // A target of 20 °C (25 K above the cabin): warm at 25 °C, half-way at 20 °C.
        let objective = p.fan_min_kg_s
            + (p.fan_max_kg_s - p.fan_min_kg_s) * (25.0 - p.fan_low_dt_k)
                / (p.fan_full_heat_dt_k - p.fan_low_dt_k);
        assert!((at(25.0, 20.0) - objective).abs() < 1e-12);
        let half = 0.5 * (p.fan_min_kg_s + objective);
        assert!((at(20.0, 20.0) - half).abs() < 1e-12);
    }

    #[test]
    fn discharge_target_saturates_without_winding_up() {
        let p = ControlParams::default();
        let s = sensed(50.0, 35.0);
        // 22 − 0.3·13 − 4·28 is far below the bound at once: the integral does not grow.
        assert_eq!(discharge_target(&p, &s, 0.0), (p.discharge_min_c, 0.0));
        // Unsaturated, it integrates ki·e; at the bounds' span it stops.
        let (_, r) = discharge_target(&p, &sensed(22.5, 22.0), 0.0);
        assert!((r - p.ki_per_k_s * 0.5).abs() < 1e-15, "{r}");
        let hi = p.discharge_max_c.min(90.0 - 5.0);
        let span = hi - p.discharge_min_c;
        assert_eq!(discharge_target(&p, &sensed(22.5, 22.0), span).1, 0.0);
        // At the set-point with no integral: set-point plus the ambient feed-forward.
        let (t, r) = discharge_target(&p, &sensed(22.0, -8.0), 0.0);
        assert!((t - (22.0 + 0.3 * 30.0)).abs() < 1e-12);
        assert_eq!(r, 0.0);
    }

    /// The integral's rate falls linearly to zero over the last quarter kelvin before the
    /// bound, so it has no jump for the solver to chatter on. A cabin at 12 °C with a 22 °C
    /// set-point in −8 °C air: e = −10, base 22 + 0.3·30 = 31, u = 31 + 8·10 − I = 111 − I
    /// against the 70 °C bound (`discharge_max_c`, below the 90 °C hot side less 5 K): on it
    /// while I ≤ 41, where the integral stands still; all of ki·e = −1 K/s from I = 41.25
    /// (u a quarter kelvin below the bound), half of it at I = 41.125.
    #[test]
    fn the_integral_slows_to_its_bound_without_a_jump() {
        let p = ControlParams::default();
        let s = sensed(12.0, -8.0);
        let rate = |i: f64| discharge_target(&p, &s, i).1;
        assert_eq!(discharge_target(&p, &s, 0.0), (70.0, 0.0));
        assert_eq!(rate(41.0), 0.0);
        assert!((rate(41.125) + 0.5).abs() < 1e-12, "{}", rate(41.125));
        assert!((rate(41.25) + 1.0).abs() < 1e-12, "{}", rate(41.25));
        assert_eq!(rate(50.0), -1.0);
        // Continuous across the band: no jump larger than its slope allows on a 1 mK grid.
        let (mut last, mut worst) = (rate(40.0), 0.0f64);
        for k in 1..=2000 {
            let r = rate(40.0 + 2.0 * k as f64 / 2000.0);
            worst = worst.max((r - last).abs());
            last = r;
        }
        // The slope is ki |e| / band (here 0.1 · 10 / 0.25 = 4 per K of integral).
        let slope = p.ki_per_k_s * 10.0 / ANTI_WINDUP_BAND_K;
        assert!(worst <= slope * 0.001 + 1e-12, "{worst}");
    }

    #[test]
    fn hot_pull_down_cools_at_full_blower_on_recirculation() {
        let (p, h) = (ControlParams::default(), HvacParams::default());
        let c = auto_commands(&p, &h, &sensed(30.0, 35.0), 0.0);
        assert!(c.ac && c.recirc_frac == h.recirc_fraction);
        assert_eq!(c.blend, 0.0);
        assert_eq!(c.fan_kg_s, p.fan_max_kg_s);
        assert_eq!(c.t_evap_c, h.t_evap_c);
    }

    /// userpass5 #8: a target at its floor runs the blower full, however near the cabin: a
    /// 16.7 °C cabin with a 0 °C target is 16.7 K away, under the 20 K of `fan_full_dt_k`
    /// (0.82 of the span), yet asks all the cooling there is; 1 K above the floor, half way.
    #[test]
    fn a_target_at_its_floor_runs_the_blower_full() {
        let (p, h) = (ControlParams::default(), HvacParams::default());
        let s = sensed(16.7, 20.0);
        assert_eq!(auto_commands(&p, &h, &s, 0.0).fan_kg_s, p.fan_max_kg_s);
        let by_distance = (16.7 - 1.0 - p.fan_low_dt_k) / (p.fan_full_dt_k - p.fan_low_dt_k);
        let half = 0.5f64.max(by_distance);
        let want = p.fan_min_kg_s + (p.fan_max_kg_s - p.fan_min_kg_s) * half;
        assert!((auto_commands(&p, &h, &s, 1.0).fan_kg_s - want).abs() < 1e-12);
        // 2 K above the floor and beyond: the distance rule alone.
        let c = auto_commands(&p, &h, &sensed(16.7, 20.0), 5.0);
        let d =
            ((16.7 - 5.0 - p.fan_low_dt_k) / (p.fan_full_dt_k - p.fan_low_dt_k)).clamp(0.0, 1.0);
        assert!(
            (c.fan_kg_s - (p.fan_min_kg_s + (p.fan_max_kg_s - p.fan_min_kg_s) * d)).abs() < 1e-12
        );
    }

    /// Differential enthalpy (ASHRAE 90.1-2010 §6.5.1.1.3): while cooling, outside air while
    /// it carries less enthalpy than the cabin's, cabin air once it carries more, and in
    /// between over 1 kJ/kg; humid outside air at the cabin's dry bulb is the dearer one.
    #[test]
    fn cooling_recirculates_by_differential_enthalpy() {
        use crate::physics::psychro::enthalpy_j_kg;
        let (p, h) = (ControlParams::default(), HvacParams::default());
        // A soaked cabin at 50 °C in 35 °C air: fresh air is the cheaper to cool.
        assert_eq!(
            auto_commands(&p, &h, &sensed(50.0, 35.0), 0.0).recirc_frac,
            0.0
        );
        // Cabin and ambient at the same state: the switch's fresh end.
        assert_eq!(
            auto_commands(&p, &h, &sensed(30.0, 30.0), 0.0).recirc_frac,
            0.0
        );
        // Ambient 0.25 K above at 10 g/kg: (1006 + 1.86 · 10) · 0.25 ≈ 256 J/kg, a quarter
        // of the band.
        let s = sensed(30.0, 30.25);
        let want = h.recirc_fraction * (s.h_amb_j_kg - s.h_cabin_j_kg) / 1000.0;
        assert!((want - h.recirc_fraction * 0.256).abs() < 0.002, "{want}");
        assert!((auto_commands(&p, &h, &s, 0.0).recirc_frac - want).abs() < 1e-12);
        // The same dry bulb, outside air at 16 g/kg against the cabin's 10: 15 kJ/kg more.
        let mut humid = sensed(30.0, 30.0);
        humid.h_amb_j_kg = enthalpy_j_kg(30.0, 0.016);
        assert_eq!(
            auto_commands(&p, &h, &humid, 0.0).recirc_frac,
            h.recirc_fraction
        );
        // The flap does not hang on the intake it mixes itself (review: a target between the
        // recirculated and the fresh intake flipped the command at every evaluation): only
        // on the outside air, fresh where the target would not cool it.
        let mut near = humid;
        near.t_cabin_c = 22.0;
        let at = |t_intake_c: f64, tao_c: f64| {
            let s = Sensed { t_intake_c, ..near };
            auto_commands(&p, &h, &s, tao_c).recirc_frac
        };
        assert_eq!(at(22.2, 23.0), at(30.0, 23.0));
        assert_eq!(at(22.2, 23.0), h.recirc_fraction);
        // Outside air at 30 °C: a 29 °C target (not 0.5 K below it) would not cool it: fresh;
        // 1 K further down the ramp is over.
        assert_eq!(at(22.2, 29.6), 0.0);
        assert!((at(22.2, 29.0) - 0.5 * h.recirc_fraction).abs() < 1e-12);
        // The fixed dry-bulb rule of before recirculates the soaked cabin (35 > 22 + 8) and
        // not a 29 °C day whatever its humidity.
        let dry_bulb = ControlParams {
            auto_recirc: RecircRule::DryBulb,
            ..ControlParams::default()
        };
        let c = auto_commands(&dry_bulb, &h, &sensed(50.0, 35.0), 0.0);
        assert_eq!(c.recirc_frac, h.recirc_fraction);
        let mut humid29 = sensed(30.0, 29.0);
        humid29.h_amb_j_kg = enthalpy_j_kg(29.0, 0.016);
        assert_eq!(auto_commands(&dry_bulb, &h, &humid29, 0.0).recirc_frac, 0.0);
        assert_eq!(
            auto_commands(&p, &h, &humid29, 0.0).recirc_frac,
            h.recirc_fraction
        );
    }

    #[test]
    fn mild_weather_raises_the_coil_and_never_reheats() {
        let (p, h) = (ControlParams::default(), HvacParams::default());
        // Cabin 0.5 K warm at 22 °C ambient: a target of 18 °C needs a little cooling, and
        // the coil is held at 18 °C, not 4 °C with reheat.
        let c = auto_commands(&p, &h, &sensed(22.5, 22.0), 18.0);
        assert!(c.ac);
        assert_eq!(c.t_evap_c, 18.0);
        assert_eq!(c.blend, 0.0);
        // Fan: 0.02 + 0.13 · (4.5 − 2)/18.
        assert!((c.fan_kg_s - (0.02 + 0.13 * 2.5 / 18.0)).abs() < 1e-12);
        // A target above the intake: no compressor, the core warms the air (90 °C coolant:
        // (25 − 22)/(90 − 22) of the flow).
        let c = auto_commands(&p, &h, &sensed(21.5, 22.0), 25.0);
        assert!(!c.ac);
        assert!((c.blend - 3.0 / 68.0).abs() < 1e-12);
    }

    #[test]
    fn compressor_runs_to_defog_and_reheats_only_then() {
        let (p, h) = (ControlParams::default(), HvacParams::default());
        // 10 °C outside, cabin dew point 9 °C against a 10 °C windshield: fogging risk.
        let mut s = sensed(22.0, 10.0);
        (s.t_dew_cabin_c, s.t_glass_c, s.t_intake_c) = (9.0, 10.0, 20.0);
        let c = auto_commands(&p, &h, &s, 30.0);
        assert!(c.ac);
        // Held 3 K below the glass and the dew point: 6 °C; reheated to 30 °C by the core.
        assert_eq!(c.t_evap_c, 6.0);
        assert!((c.blend - 24.0 / 84.0).abs() < 1e-12);
        // Below the lock-out the compressor stays off even then.
        s.t_amb_c = 0.0;
        assert!(!auto_commands(&p, &h, &s, 30.0).ac);
        // The dashboard's A/C button off: no compressor in auto either.
        let h_off = HvacParams {
            ac: false,
            ..HvacParams::default()
        };
        assert!(!auto_commands(&p, &h_off, &sensed(30.0, 35.0), 5.0).ac);
    }

    #[test]
    fn cold_heating_recirculates_as_far_as_the_windshield_allows() {
        let (p, h) = (ControlParams::default(), HvacParams::default());
        // −7 °C outside, cabin warm, heating: windshield 10 °C, cabin dew point 0 °C, so
        // 7 K of slack beyond the 3 K margin: the flap's full 0.9.
        let mut s = sensed(21.0, -7.0);
        (s.t_glass_c, s.t_dew_cabin_c) = (10.0, 0.0);
        assert_eq!(auto_commands(&p, &h, &s, 40.0).recirc_frac, 0.9);
        // Dew point 6 °C: 1 K of slack over the 3 K band, a third of it.
        s.t_dew_cabin_c = 6.0;
        let r = auto_commands(&p, &h, &s, 40.0).recirc_frac;
        assert!((r - 0.9 / 3.0).abs() < 1e-12, "{r}");
        // Within the margin (defogging): fresh air only.
        s.t_dew_cabin_c = 7.5;
        assert_eq!(auto_commands(&p, &h, &s, 40.0).recirc_frac, 0.0);
        // Not cold (15 °C is within 10 K of the 22 °C set-point), or switched off: fresh.
        let mut mild = sensed(21.0, 15.0);
        (mild.t_glass_c, mild.t_dew_cabin_c) = (15.0, 0.0);
        assert_eq!(auto_commands(&p, &h, &mild, 30.0).recirc_frac, 0.0);
        // Between 10 and 12 K below it, over the 2 K ramp: at 11 K, half; none at the line
        // itself (userpass13 #3: a switch there made the HVAC energy jump 31 %).
        for (t_amb_c, want) in [(12.0, 0.0), (11.0, 0.45), (10.0, 0.9), (11.9999, 0.000045)] {
            let mut c = sensed(21.0, t_amb_c);
            (c.t_glass_c, c.t_dew_cabin_c) = (15.0, 0.0);
            let r = auto_commands(&p, &h, &c, 30.0).recirc_frac;
            assert!((r - want).abs() < 1e-9, "{t_amb_c}: {r}");
        }
        let never = ControlParams {
            auto_recirc_below_k: -1.0,
            ..ControlParams::default()
        };
        (s.t_glass_c, s.t_dew_cabin_c) = (10.0, 0.0);
        assert_eq!(auto_commands(&never, &h, &s, 40.0).recirc_frac, 0.0);
    }

    #[test]
    fn heating_sends_the_defroster_share_onto_the_windshield() {
        let (p, h) = (ControlParams::default(), HvacParams::default());
        // Heating with the target 20 K above the cabin: floor mode, 20 % to the defroster.
        let s = sensed(20.0, -7.0);
        assert_eq!(auto_commands(&p, &h, &s, 40.0).defrost_share, 0.2);
        // 2 K above the cabin: two fifths of the 5 K ramp from the face vents.
        let d = auto_commands(&p, &h, &s, 22.0).defrost_share;
        assert!((d - 0.2 * 2.0 / 5.0).abs() < 1e-12, "{d}");
        // Cooling: the face vents only; and the dashboard has no mode dial.
        assert_eq!(
            auto_commands(&p, &h, &sensed(30.0, 35.0), 5.0).defrost_share,
            0.0
        );
        let manual = ControlParams {
            mode: ControlMode::Manual,
            ..ControlParams::default()
        };
        assert_eq!(commands(&manual, &h, &s, 0.0).0.defrost_share, 0.0);
    }

    #[test]
    fn off_mode_runs_nothing() {
        let p = ControlParams {
            mode: ControlMode::Off,
            ..ControlParams::default()
        };
        let (c, _) = commands(&p, &HvacParams::default(), &sensed(40.0, 35.0), 0.0);
        assert_eq!((c.fan_kg_s, c.blend, c.ac), (0.0, 0.0, false));
    }
}
