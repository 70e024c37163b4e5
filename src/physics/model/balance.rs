//! One evaluation of the model at a state: the heat, water and CO₂ balance of docs/model.md
//! ("The heat balance: nine loads", "The HVAC loop", "Economy"), composed from the parts'
//! own equations (`surface.rs`, `interior.rs`, `powertrain.rs`, `ventilation.rs`, `hvac/`,
//! `control.rs`, `economy.rs`, `cabin.rs`). Every flux is applied to every store it leaves
//! and enters, so each evaluation conserves energy, water and CO₂; the boundary terms are
//! summed on their own to check that.

use super::flows::{Boundary, Flows};
use super::solver::SolarBlocks;
use super::state::{GLASS, N_GLASS, NX, State, Vars};
use super::{Derived, Kinematics, StepOut};
use crate::physics::control::ControlMode;
use crate::physics::hvac::duct::DuctIn;
use crate::physics::hvac::evaporator::{Coil, EvapIn};
use crate::physics::hvac::heat_source::LoopIn;
use crate::physics::hvac::heater_core::CoreIn;
use crate::physics::hvac::ideal::IdealIn;
use crate::physics::hvac::{Air, blend, blower, flap, heat_source};
use crate::physics::load::Loads;
use crate::physics::psychro::{self, cp_moist, h_vapour_j_kg};
use crate::physics::solar::Solar;
use crate::physics::surface::{N_SURF, Surface, WallFlux, WallRates, WallState};
use crate::physics::vehicle::Powertrain;
use crate::physics::{ModelParams, condensation, control, economy, fmax, powertrain, ventilation};

/// One evaluation: the state's rates (what the integrator applies) and everything a
/// consumer sees of it.
#[derive(Debug, Clone, Copy)]
pub(super) struct Eval {
    /// The right-hand side `f` of `M ẋ = f`: heat into each wall node, W; rates elsewhere.
    pub(super) rates: [f64; NX],
    pub(super) out: StepOut,
    /// The walls' coefficients the solver's solar blocks take.
    pub(super) blocks: SolarBlocks,
    /// The controller's commands and integral rate at this state.
    pub(super) controls: (control::Commands, f64),
}

impl Default for Eval {
    fn default() -> Self {
        Eval {
            rates: [0.0; NX],
            out: StepOut::default(),
            blocks: SolarBlocks::default(),
            controls: (control::Commands::default(), 0.0),
        }
    }
}

/// What the step holds while it evaluates: the inputs besides the state.
pub(super) struct Inputs<'a> {
    pub(super) p: &'a ModelParams,
    pub(super) d: &'a Derived,
    pub(super) k: &'a Kinematics,
    /// Whether the ideal mode acts.
    pub(super) ideal: bool,
    pub(super) sol: &'a Solar,
    /// The forced part of the outside film, W/(m² K) (the walls add the free part).
    pub(super) h_forced: f64,
    /// Air speed over the body (vehicle and wind), m/s.
    pub(super) v_air_mps: f64,
    /// The model's discrete state: the gear, and the body's attitude (pitch, roll), degrees
    /// (shown only). The continuous state is `eval`'s own argument.
    pub(super) gear: usize,
    pub(super) attitude_deg: (f64, f64),
    /// The controller's commands and integral rate held as they are (the solver's Jacobian
    /// differentiates the plant, not the control law's switches: a command that jumps at the
    /// set-point would make it a spike).
    pub(super) frozen: Option<(control::Commands, f64)>,
}

/// What the HVAC loop does at one state.
struct LoopOut {
    p_blower_w: f64,
    evap_out: Air,
    /// What enters the cabin (vapour and any mist), and its vapour part as shown.
    vent: Air,
    vent_shown: Air,
    /// Heat the refrigerant takes (the compressor's duty), W.
    q_evap_w: f64,
    /// Water drained from the coil, kg/s, and the enthalpy it carries away, W.
    condensate_kg_s: f64,
    condensate_h_w: f64,
    /// Heat the heater core gives the stream, W; and the EV heater gives its loop, W.
    q_heater_w: f64,
    q_source_w: f64,
    /// Heat an ICE's coolant gives the heater, W: the core's heat in manual and auto; in the
    /// ideal mode no more than a real core could take from the coolant as it is (the rest of
    /// the ideal heat comes from no store, as the ideal cooling's does).
    q_coolant_w: f64,
    /// `Q_hvac = ṁ (h_vent − h_c)`, W.
    q_hvac_w: f64,
    ac: bool,
    /// Rates of the coil, the ducts, and the EV heater loop and its capacity.
    coil_rate_k_s: f64,
    duct_rate_k_s: f64,
    loop_rate_k_s: f64,
    cap_rate_1_s: f64,
}

/// Water onto the glass at one state.
struct GlassOut {
    /// Onto the glass, kg/s (net, negative when films dry), and the enthalpy it takes from
    /// the air, W.
    m_dot_kg_s: f64,
    h_w: f64,
    /// The glasses' inner-surface temperatures, °C.
    t_inner_c: [f64; N_GLASS],
    film_g_m2: [f64; N_GLASS],
    condensing: bool,
}

/// What the controller and the actuators make of one state: the positions the loop runs
/// with (after the actuators' lags; a lag of 0 follows the command at once), the compressor
/// switch, the coil at its commanded evaporating temperature and the compressor's COP
/// there, and the rates of the controller's integral and of the lagged actuators.
struct Controls {
    cmd: control::Commands,
    pi_rate: f64,
    fan_kg_s: f64,
    blend: f64,
    recirc_frac: f64,
    ac: bool,
    coil: Coil,
    cop: f64,
    rates: [f64; 4],
}

/// The controller at state `x` (manual settings, auto, off) with what its sensors see.
#[inline(always)]
fn controls(
    p: &ModelParams,
    d: &Derived,
    parked: bool,
    x: &Vars,
    cabin: Air,
    frozen: Option<(control::Commands, f64)>,
) -> Controls {
    let ice = p.vehicle.powertrain == Powertrain::Ice;
    let sensed = if frozen.is_none() && p.control.mode == ControlMode::Auto {
        let t_c = cabin.t_c;
        let pw = psychro::pw_from_w(cabin.w, d.p_pa);
        let r = x.recirc_frac;
        control::Sensed {
            t_cabin_c: t_c,
            t_amb_c: d.amb.t_c,
            t_dew_cabin_c: psychro::dew_point_c(pw),
            t_glass_c: x.t_surf_c[Surface::Windshield.index()],
            rh_cabin: pw / psychro::p_ws_pa(t_c),
            t_intake_c: r * t_c + (1.0 - r) * d.amb.t_c,
            t_hot_c: heat_source::hot_side(x.t_coolant_c).t_c,
            t_hot_warm_c: if ice {
                p.engine.thermostat_c
            } else {
                p.ev.t_supply_c
            },
            h_amb_j_kg: d.amb.h_j_kg,
            h_cabin_j_kg: cabin.h_j_kg,
        }
    } else {
        control::Sensed::default()
    };
    let (cmd, pi_rate) = match frozen {
        Some(f) => f,
        None => control::commands(&p.control, &p.hvac, &sensed, x.pi_int_k),
    };
    let h = &p.hvac;
    // A lagged actuator moves toward its command; one without a lag is at it.
    let follow = |x: f64, target: f64, tau: f64| {
        if tau > 0.0 {
            (x, (target - x) / tau)
        } else {
            (target, 0.0)
        }
    };
    let (fan, r_fan) = follow(x.fan_kg_s, cmd.fan_kg_s, h.blower_tau_s);
    let (bl, r_bl) = follow(x.blend, cmd.blend, h.blend_tau_s);
    let (rc, r_rc) = follow(x.recirc_frac, cmd.recirc_frac, h.flap_tau_s);
    let (coil, cop) = if cmd.t_evap_c == d.coil.t_c {
        (d.coil, d.cop)
    } else {
        (d.coil.at(cmd.t_evap_c), h.cop_at(cmd.t_evap_c, d.amb.t_c))
    };
    Controls {
        cmd,
        pi_rate,
        fan_kg_s: fan,
        blend: bl,
        recirc_frac: rc,
        // A belt-driven compressor stops with the engine.
        ac: cmd.ac && !(ice && parked),
        coil,
        cop,
        rates: [pi_rate, r_fan, r_bl, r_rc],
    }
}

/// The controller's commands at state `s` (the actuators start at them).
pub(super) fn commands_at(p: &ModelParams, d: &Derived, s: &State) -> control::Commands {
    let cabin = Air::from_hw(s.x.h_cabin_j_kg, s.x.w_cabin);
    controls(p, d, false, &s.x, cabin, None).cmd
}

/// Every flux at continuous state `x`, into `dst`.
#[inline(always)]
pub(super) fn eval(i: &Inputs, x: &Vars, dst: &mut Eval) {
    let (p, d, k, sol) = (i.p, i.d, i.k, i.sol);
    let (h_c, w_c, c_c) = (x.h_cabin_j_kg, x.w_cabin, x.c_co2);
    let cabin = Air::from_hw(h_c, w_c);
    let t_c = cabin.t_c;
    let amb = d.amb;
    let ice = p.vehicle.powertrain == Powertrain::Ice;
    let ctl = controls(p, d, k.parked, x, cabin, i.frozen);
    dst.controls = (ctl.cmd, ctl.pi_rate);
    // The right-hand side by name; the solver takes it as a vector (the end of this function).
    let mut r_ = Vars::default();
    let rates = &mut r_;

    // Leakage, by the ram pressure of the air over the body.
    let m_inf = d.leakage.m_dot_kg_s(i.v_air_mps);
    // The HVAC loop first: the defroster's share of what it discharges blows onto the
    // windshield (floor mode). The ideal mode holds against the walls' heat, so it runs
    // after them; it has no ducts and no defroster.
    let lp_real = (!i.ideal).then(|| hvac_loop(i, x, &ctl, cabin, m_inf, 0.0, ice));
    let jet = defrost_jet(d, &ctl, lp_real.as_ref(), t_c);

    // Walls: what each inner surface pushes into the cabin (air and interior mass); the solar
    // loads by superposition, the ambient load what the rest pushes (transmitted sun goes to
    // the interior mass).
    let walls = walls(i, x, t_c, jet, rates);
    let (abs, trans) = (&sol.abs_part_w, sol.trans_w);
    let [q_dir, q_dif, q_ref] =
        d.walls
            .solar_parts(&walls, &x.t_sol_k, abs, trans, &mut rates.t_sol_k);
    solar_blocks(d, &walls, &mut dst.blocks);
    // Water condensing on (or drying from) the glass: the air loses the vapour's enthalpy,
    // the glass node gains it (the film's own enthalpy is lumped with the glass); part of
    // the ambient load, as the surfaces' exchange with the air.
    let glass = glass_water(i, x, cabin, rates);
    let q_walls = walls.q_in_w + walls.q_mass_w;
    let q_amb = q_walls - (q_dir + q_dif + q_ref - sol.trans_sum_w) - glass.h_w;
    let q_mass = d.interior.to_air_w(x.t_mass_c, t_c);

    // Powertrain heat through firewall and tunnel (ICE).
    let (rpm, q_exh, q_eng) = firewall(i, x, t_c, ice);

    let q_ven = ventilation::load_w(m_inf, amb.h_j_kg, h_c);

    // The HVAC loop, then what it and the drive cost.
    // The occupants' heat and water: as configured, or sweat in air too warm to shed it dry.
    let (q_met, m_people) = d
        .people
        .heat_and_water(t_c, psychro::pw_from_w(w_c, d.p_pa));
    let q_other = q_met + q_dir + q_dif + q_ref + q_amb + q_exh + q_eng + q_ven;
    let lp = match lp_real {
        Some(lp) => lp,
        None => hvac_loop(i, x, &ctl, cabin, m_inf, q_other, ice),
    };
    let p_wheel = p
        .vehicle
        .road_load_n(d.rho_drag_kg_m3, k.speed_mps, k.accel_mps2, k.grade)
        * k.speed_mps;
    let cost = costs(i, &lp, ctl.cop, p_wheel, ice, k.parked);

    // The stores: cabin air (heat, water, CO₂), interior mass, coolant, coil and ducts.
    let (m, r) = (ctl.fan_kg_s, ctl.recirc_frac);
    let q_air = lp.q_hvac_w + q_ven + walls.q_in_w + q_mass + q_met + q_exh + q_eng - glass.h_w;
    let people = &d.people;
    let c_vent = flap::intake_co2(c_c, d.c_amb, r);
    let dw = m * (lp.vent.w - w_c) + m_inf * (amb.w - w_c) + m_people - glass.m_dot_kg_s;
    let dc = m * (c_vent - c_c) + m_inf * (d.c_amb - c_c) + people.co2_kg_s;
    [rates.h_cabin_j_kg, rates.w_cabin, rates.c_co2] = d.air.rates(q_air, dw, dc);
    rates.t_mass_c = d
        .interior
        .rate_k_s(sol.trans_sum_w + walls.q_mass_w, q_mass);
    hvac_store_rates(i, x, &ctl, &lp, &cost, p_wheel, rates);
    dst.rates = r_.to_vec();

    // What crossed the boundary, and what a consumer sees.
    let m_fresh = (1.0 - r) * m;
    let boundary = boundary(
        d,
        sol,
        x,
        walls.q_out_w,
        q_exh,
        q_eng,
        m_inf,
        m_fresh,
        &lp,
        (q_met, m_people),
    );
    let loads = Loads::new(
        q_met,
        q_dir,
        q_dif,
        q_ref,
        q_amb,
        q_exh,
        q_eng,
        q_ven,
        lp.q_hvac_w,
    );
    let o = &mut dst.out;
    o.flows = flows(loads, &lp, &cost, p_wheel, boundary);
    o.flows.glass_water_kg_s = glass.m_dot_kg_s;
    o.flows.throughput_w = walls.q_out_w.abs() + sol.abs_sum_w + q_walls.abs() + q_air.abs();
    o.t_cabin_c = t_c;
    o.infiltration_kg_s = m_inf;
    o.p_wheel_w = p_wheel;
    o.rpm = rpm;
    o.engine_off = ice && k.parked;
    o.h_out_w_m2k = walls.g_conv_w_k / i.d.walls.area_out_m2;
    (o.vent, o.evap_out, o.ac) = (lp.vent_shown, lp.evap_out, lp.ac);
    (o.t_glass_in_c, o.film_g_m2) = (glass.t_inner_c, glass.film_g_m2);
    o.glass_condensing = glass.condensing;
    o.show_state(x, i.gear, i.attitude_deg, amb.t_c);
    (o.fan_kg_s, o.blend, o.recirc_frac) = (ctl.fan_kg_s, ctl.blend, ctl.recirc_frac);
}

/// The defroster's jet onto the windshield (floor mode, the real loop with flow): each inner
/// surface's conductance to it, W/K, and its temperature, °C (none: the cabin air's).
#[inline(always)]
fn defrost_jet(
    d: &Derived,
    ctl: &Controls,
    lp: Option<&LoopOut>,
    t_c: f64,
) -> ([f64; N_SURF], f64) {
    match lp {
        Some(lp) if ctl.fan_kg_s > 0.0 => {
            let m_def = ctl.cmd.defrost_share * ctl.fan_kg_s;
            let mut g = [0.0; N_SURF];
            g[Surface::Windshield.index()] = d.defrost.conductance_w_k(m_def, lp.vent.w);
            (g, lp.vent.t_c)
        }
        _ => ([0.0; N_SURF], t_c),
    }
}

/// The walls' coefficients the solver's solar blocks take, into `b` (field by field: a
/// whole block built and moved was a `memcpy` call at every evaluation).
#[inline(always)]
fn solar_blocks(d: &Derived, w: &WallFlux, b: &mut SolarBlocks) {
    (b.c_in_j_k, b.c_out_j_k) = (d.walls.c_in_j_k, d.walls.c_out_j_k);
    (b.g_ii, b.g_oo, b.g_w) = (w.g_ii, w.g_oo, w.g_w);
}

/// The rates of the HVAC's stores and the powertrain's: the coolant (ICE: its warm-up; EV:
/// the heater loop), the coil, the ducts, the EV heater's capacity, and the controller's
/// integral and the lagged actuators.
#[inline(always)]
fn hvac_store_rates(
    i: &Inputs,
    x: &Vars,
    ctl: &Controls,
    lp: &LoopOut,
    cost: &economy::Costs,
    p_wheel: f64,
    rates: &mut Vars,
) {
    rates.t_coolant_c = if i.p.vehicle.powertrain == Powertrain::Ice {
        coolant_rate_k_s(i, lp, cost, p_wheel, x.t_coolant_c, i.k.parked)
    } else {
        lp.loop_rate_k_s
    };
    rates.t_evap_c = lp.coil_rate_k_s;
    rates.t_duct_c = lp.duct_rate_k_s;
    rates.heat_cap = lp.cap_rate_1_s;
    [
        rates.pi_int_k,
        rates.fan_kg_s,
        rates.blend,
        rates.recirc_frac,
    ] = ctl.rates;
}

/// Engine speed, and the exhaust and engine heat through tunnel and firewall, W (ICE; none
/// while parked, the engine off).
#[inline(always)]
fn firewall(i: &Inputs, x: &Vars, t_c: f64, ice: bool) -> (f64, f64, f64) {
    let (p, d, k) = (i.p, i.d, i.k);
    // An engine's speed: none parked (the engine off), none in an EV (no engine).
    let rpm = if k.parked || !ice {
        0.0
    } else {
        p.vehicle.rpm(i.gear, k.speed_mps)
    };
    let (q_exh, q_eng) = if ice && !k.parked {
        d.firewall.heat_w(rpm, t_c, x.t_coolant_c)
    } else {
        (0.0, 0.0)
    };
    (rpm, q_exh, q_eng)
}

/// The walls' node equations; writes the nodes' rates. `jet` is the defroster's conductance
/// onto each inner surface, W/K, and its temperature, °C.
#[inline(always)]
fn walls(
    i: &Inputs,
    x: &Vars,
    t_c: f64,
    (jet_w_k, t_jet_c): ([f64; N_SURF], f64),
    rates: &mut Vars,
) -> WallFlux {
    let (d, sol) = (i.d, i.sol);
    let w = WallState {
        t_in_c: &x.t_surf_c,
        t_out_c: &x.t_skin_c,
        t_air_c: t_c,
        t_mass_c: x.t_mass_c,
        jet_w_k,
        t_jet_c,
    };
    let r = WallRates {
        r_in: &mut rates.t_surf_c,
        r_out: &mut rates.t_skin_c,
    };
    d.walls
        .flux(&w, d.amb.t_c, i.h_forced, d.conv.natural, &sol.abs_w, r)
}

/// Compressor, heater and fuel or battery power at this state; parked, the drive costs
/// nothing (engine off, no idle fuel; an EV's auxiliaries off).
#[inline(always)]
fn costs(
    i: &Inputs,
    lp: &LoopOut,
    cop: f64,
    p_wheel_w: f64,
    ice: bool,
    parked: bool,
) -> economy::Costs {
    let (p, d) = (i.p, i.d);
    let p_comp = economy::compressor_w(lp.q_evap_w, cop);
    if ice {
        let mut c = economy::ice_costs(&p.engine, p_comp, lp.p_blower_w);
        if !parked {
            c.fuel_traction_kg_s = economy::traction_fuel_kg_s(&p.engine, &p.vehicle, p_wheel_w);
        }
        c
    } else {
        let p_heater = heat_source::electric_w(lp.q_source_w, d.ev_cop);
        let mut c = economy::ev_costs(&p.vehicle, p_wheel_w, p_comp, lp.p_blower_w, p_heater);
        if parked {
            c.p_drive_battery_w = 0.0;
        }
        c
    }
}

/// The coolant's warm-up (ICE), K/s; with the engine off (parked) no waste heat enters.
#[inline(always)]
fn coolant_rate_k_s(
    i: &Inputs,
    lp: &LoopOut,
    c: &economy::Costs,
    p_wheel: f64,
    t: f64,
    parked: bool,
) -> f64 {
    let (e, eff) = (&i.p.engine, i.p.vehicle.drivetrain_eff);
    let (t_amb, v_air) = (i.d.amb.t_c, i.v_air_mps);
    let (p_comp, p_blower, q_heater) = (c.p_compressor_w, lp.p_blower_w, lp.q_coolant_w);
    if parked {
        let off = powertrain::EngineParams {
            idle_fuel_w: 0.0,
            ..e.clone()
        };
        return powertrain::coolant_rate_k_s(&off, t_amb, v_air, eff, 0.0, 0.0, 0.0, q_heater, t);
    }
    powertrain::coolant_rate_k_s(e, t_amb, v_air, eff, p_wheel, p_comp, p_blower, q_heater, t)
}

/// The integrated flows of one evaluation (the throughput is added by the caller).
#[inline(always)]
fn flows(loads: Loads, lp: &LoopOut, c: &economy::Costs, p_wheel: f64, b: Boundary) -> Flows {
    Flows {
        loads,
        q_evap_w: lp.q_evap_w,
        p_compressor_w: c.p_compressor_w,
        p_blower_w: lp.p_blower_w,
        q_heater_w: lp.q_heater_w,
        p_heater_w: c.p_heater_w,
        condensate_kg_s: lp.condensate_kg_s,
        glass_water_kg_s: 0.0,
        fog_kg_s: 0.0,
        fuel_hvac_kg_s: c.fuel_hvac_kg_s,
        fuel_traction_kg_s: c.fuel_traction_kg_s,
        p_hvac_battery_w: c.p_hvac_battery_w,
        p_drive_battery_w: c.p_drive_battery_w,
        p_traction_w: fmax(p_wheel, 0.0),
        boundary: b,
        throughput_w: 0.0,
    }
}

/// The loop: intake through the recirculation flap, blower, evaporator coil (its own
/// temperature; the compressor runs with the AC), blend door and heater core, then the
/// ducts to the vents; in ideal mode a realisable supply (`hvac/ideal.rs`) in
/// place of coil, core and ducts. `q_other_w` is the rest of the cabin's heat (ideal mode
/// holds against it).
#[inline(always)]
fn hvac_loop(
    i: &Inputs,
    x: &Vars,
    c: &Controls,
    cabin: Air,
    m_inf: f64,
    q_other_w: f64,
    ice: bool,
) -> LoopOut {
    let (p, d) = (i.p, i.d);
    let m = c.fan_kg_s;
    let p_blower = p.hvac.blower_power_w(m);
    // What reaches the evaporator: the intake mix, warmed by the blower motor.
    let blown = if m > 0.0 {
        blower::blown(flap::intake(cabin, d.amb, c.recirc_frac), p_blower, m)
    } else {
        cabin
    };
    let mut o = LoopOut {
        p_blower_w: p_blower,
        evap_out: blown,
        vent: cabin,
        vent_shown: cabin,
        q_evap_w: 0.0,
        condensate_kg_s: 0.0,
        condensate_h_w: 0.0,
        q_heater_w: 0.0,
        q_source_w: 0.0,
        q_coolant_w: 0.0,
        q_hvac_w: 0.0,
        ac: c.ac,
        coil_rate_k_s: 0.0,
        duct_rate_k_s: 0.0,
        loop_rate_k_s: 0.0,
        cap_rate_1_s: 0.0,
    };
    if i.ideal {
        // The hottest water a heater core gets: an ICE's coolant as its thermostat holds
        // it, an EV's loop at its supply temperature. (The warm coolant's own temperature
        // is not the bound: the thesis's ideal load stays a load even before warm-up.)
        let t_hot_c = if ice {
            p.engine.thermostat_c
        } else {
            p.ev.t_supply_c
        };
        ideal_loop(i, m, cabin, blown, m_inf, q_other_w, t_hot_c, &mut o);
        if ice && m > 0.0 {
            // A coolant colder than the air gives nothing (it was drawn to −150 °C, the
            // state's bound, at engine.coolant_fraction 0 in −20 °C air).
            let core = d.heater_core.solve(&CoreIn {
                m_dot_kg_s: m,
                inlet: blown,
                t_hot_c: x.t_coolant_c,
                q_max_w: f64::INFINITY,
            });
            o.q_coolant_w = o.q_heater_w.min(core);
        }
        return o;
    }
    let ev = c.coil.solve(&EvapIn {
        m_dot_kg_s: m,
        inlet: blown,
        t_coil_c: x.t_evap_c,
        compressor: c.ac,
    });
    (o.evap_out, o.q_evap_w) = (ev.out, ev.q_refrigerant_w);
    (o.condensate_kg_s, o.condensate_h_w) = (ev.condensate_kg_s, ev.condensate_h_w);
    o.coil_rate_k_s = ev.rate_k_s;
    let hot = heat_source::hot_side(x.t_coolant_c);
    if m > 0.0 {
        o.q_heater_w = d.heater_core.solve(&CoreIn {
            m_dot_kg_s: blend::through_core(c.blend, m),
            inlet: o.evap_out,
            t_hot_c: hot.t_c,
            q_max_w: hot.q_max_w,
        });
        // Heater then mixing behind the blend door, by enthalpy; then the ducts.
        let duct = d.duct.solve(&DuctIn {
            m_dot_kg_s: m,
            supply: blend::vent(o.evap_out, o.q_heater_w, m),
            t_duct_c: x.t_duct_c,
        });
        (o.vent, o.vent_shown, o.duct_rate_k_s) = (duct.vent, duct.shown, duct.rate_k_s);
        o.q_hvac_w = m * (o.vent.h_j_kg - cabin.h_j_kg);
        o.q_coolant_w = o.q_heater_w;
    }
    if !ice {
        // The EV heater runs while the blend door sends air through the core and the
        // controller asks for heat, toward the loop temperature it asks for.
        let t_target = c.cmd.t_heat_c;
        let demand = c.blend > 1e-3 && m > 0.0 && t_target > f64::NEG_INFINITY;
        let l = d.heater_loop.solve(&LoopIn {
            demand,
            t_target_c: t_target,
            q_core_w: o.q_heater_w,
            t_loop_c: x.t_coolant_c,
            cap_frac: x.heat_cap,
        });
        (o.q_source_w, o.loop_rate_k_s, o.cap_rate_1_s) =
            (l.q_source_w, l.t_rate_k_s, l.cap_rate_1_s);
    }
    o
}

/// The ideal mode: its sensible request made realisable (heating at constant humidity, never
/// above the hot water `t_hot_c`; cooling to the dew point and along saturation, never below
/// the coil's evaporating temperature; within the capacities); with no flow it acts on the
/// cabin directly (heating only from water hotter than the cabin air).
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn ideal_loop(
    i: &Inputs,
    m: f64,
    cabin: Air,
    blown: Air,
    m_inf: f64,
    q_other_w: f64,
    t_hot_c: f64,
    o: &mut LoopOut,
) {
    let d = i.d;
    let q_ideal = ideal_source_w(i, m, cabin, blown, m_inf, q_other_w);
    if m <= 0.0 {
        let q_ideal = if q_ideal > 0.0 && t_hot_c <= cabin.t_c {
            0.0
        } else {
            q_ideal
        };
        o.q_evap_w = (-q_ideal).max(0.0);
        (o.q_heater_w, o.q_source_w) = (q_ideal.max(0.0), q_ideal.max(0.0));
        o.ac = q_ideal < 0.0;
        o.q_hvac_w = q_ideal;
        return;
    }
    let sup = d.ideal.solve(&IdealIn {
        m_dot_kg_s: m,
        inlet: blown,
        q_sensible_w: q_ideal,
        t_hot_c,
    });
    let out = sup.out;
    (o.evap_out, o.vent, o.vent_shown) = (out, out, out);
    o.q_evap_w = sup.q_cool_w;
    (o.q_heater_w, o.q_source_w) = (sup.q_heat_w, sup.q_heat_w);
    o.condensate_kg_s = sup.condensate_kg_s;
    o.condensate_h_w = sup.condensate_h_w;
    o.ac = sup.q_cool_w > 0.0;
    o.q_hvac_w = m * (out.h_j_kg - cabin.h_j_kg);
}

/// Magnus's dew point over water, °C (a screen, not the psychrometrics).
#[inline(always)]
fn magnus_dew_point_c(w: f64, p_pa: f64) -> f64 {
    let g = (psychro::pw_from_w(w, p_pa).max(1e-6) / 610.94).ln();
    243.04 * g / (17.625 - g)
}

/// Water condensing on each glass's inner surface (or its film drying) by
/// `condensation::glass_flux_kg_s`; writes the films' rates and adds the heat to the glass
/// nodes' rates. The inner surface is the node seen through the inner half of the pane:
/// `t_s = t_c + G_in (t_node − t_c)/(A h_i)`.
#[inline(always)]
fn glass_water(i: &Inputs, x: &Vars, cabin: Air, rates: &mut Vars) -> GlassOut {
    let (p, d) = (i.p, i.d);
    let walls = &d.walls;
    let h_in = p.cabin.h_in_w_m2k;
    let h_g = h_vapour_j_kg(cabin.t_c);
    let mut g = GlassOut {
        m_dot_kg_s: 0.0,
        h_w: 0.0,
        t_inner_c: [0.0; N_GLASS],
        film_g_m2: [0.0; N_GLASS],
        condensing: false,
    };
    // A dry glass well above the dew point exchanges nothing: screened by Magnus's dew point
    // over water (one logarithm), at most 4.3 K below the Hyland–Wexler frost point at −60 °C
    // and 0.7 K below the dew point at 100 °C (checked against PsychroLib), so 8 K is safe.
    let t_dry_above_c = magnus_dew_point_c(cabin.w, d.p_pa) + 8.0;
    for (j, glass) in GLASS.iter().enumerate() {
        let k = glass.index();
        let area = walls.area_m2[k];
        let t_node = x.t_surf_c[k];
        if area <= 0.0 {
            // No such glass (area 0 is allowed): no surface, no water.
            rates.film_kg[j] = 0.0;
            g.t_inner_c[j] = t_node;
            continue;
        }
        let t_s = cabin.t_c + walls.g_in_w_k[k] * (t_node - cabin.t_c) / (area * h_in);
        let film = x.film_kg[j];
        let m_dot = if film <= 0.0 && t_s > t_dry_above_c {
            0.0
        } else {
            condensation::glass_flux_kg_s(cabin.w, t_s, area, h_in, film, d.p_pa, &d.film)
        };
        rates.film_kg[j] = m_dot;
        rates.t_surf_c[k] += m_dot * h_g;
        g.m_dot_kg_s += m_dot;
        g.t_inner_c[j] = t_s;
        g.film_g_m2[j] = film.max(0.0) * 1e3 / area;
        g.condensing |= m_dot > 0.0;
    }
    g.h_w = g.m_dot_kg_s * h_g;
    g
}

/// The ideal mode's source, W: the cabin's other heat is the other loads with the blown
/// supply's, less the latent part (latent gains change the enthalpy, not the temperature).
#[inline(always)]
fn ideal_source_w(i: &Inputs, m: f64, cabin: Air, blown: Air, m_inf: f64, q_other: f64) -> f64 {
    let (p, d) = (i.p, i.d);
    let (t_c, w_c) = (cabin.t_c, cabin.w);
    let supply = m * (blown.h_j_kg - cabin.h_j_kg);
    let m_people = d
        .people
        .heat_and_water(t_c, psychro::pw_from_w(w_c, d.p_pa))
        .1;
    let dw_rate = m * (blown.w - w_c) + m_inf * (d.amb.w - w_c) + m_people;
    let latent = dw_rate * psychro::h_vapour_j_kg(t_c);
    let others = q_other + supply - latent;
    let capacity = d.air.m_da_kg * cp_moist(w_c) + d.interior.c_j_k;
    control::ideal_source_w(
        &p.control,
        others,
        capacity,
        t_c,
        d.tc_ideal_s,
        p.hvac.evap_q_max_w,
    )
}

/// Energy, water and CO₂ crossing the boundary of cabin air, interior and body, summed on
/// their own (dry air leaving = fresh air entering).
#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn boundary(
    d: &Derived,
    sol: &Solar,
    x: &Vars,
    q_out_w: f64,
    q_exh: f64,
    q_eng: f64,
    m_inf: f64,
    m_fresh: f64,
    lp: &LoopOut,
    (q_met, m_people): (f64, f64),
) -> Boundary {
    let (amb, people) = (&d.amb, &d.people);
    let (h_c, w_c, c_c) = (x.h_cabin_j_kg, x.w_cabin, x.c_co2);
    let m_out = m_fresh + m_inf;
    let loop_boundary = m_fresh * amb.h_j_kg - m_fresh * h_c + lp.p_blower_w + lp.q_heater_w
        - lp.q_evap_w
        - lp.condensate_h_w;
    Boundary {
        energy_w: q_out_w
            + sol.abs_sum_w
            + sol.trans_sum_w
            + q_met
            + q_exh
            + q_eng
            + m_inf * amb.h_j_kg
            - m_inf * h_c
            + loop_boundary,
        water_kg_s: m_out * amb.w - m_out * w_c + m_people - lp.condensate_kg_s,
        co2_kg_s: m_out * d.c_amb - m_out * c_c + people.co2_kg_s,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::physics::condensation::CondensationParams;

    /// The dry-glass screen against the exact path: a dry glass the screen passes over (its
    /// inner surface above Magnus's dew point + 8 K) is one on which the exact flux,
    /// `condensation::glass_flux_kg_s` with the Hyland–Wexler saturation, is exactly zero,
    /// for dew (frost) points from −60 to 60 °C at 50 kPa and at 1 atm; and the screen stays
    /// more than 3 K above the exact dew point (the screen's comment: Magnus at most 4.3 K
    /// below the frost point at −60 °C). Would catch a margin cut below Magnus's error
    /// (at 0 K the cold glass that takes frost would be skipped) or Magnus's constants
    /// mistyped (17.625, 243.04 °C, 610.94 Pa: Alduchov & Eskridge 1996).
    #[test]
    fn the_dry_glass_screen_skips_only_glass_that_takes_no_water() {
        let cp = CondensationParams::default();
        for p_pa in [50_000.0, 101_325.0] {
            for i in 0..=240 {
                let t_dew_c = -60.0 + 0.5 * i as f64;
                let w = psychro::w_from_pw(psychro::p_ws_exact_pa(t_dew_c), p_pa);
                let exact_dew_c = psychro::dew_point_c(psychro::pw_from_w(w, p_pa));
                let t_screen_c = magnus_dew_point_c(w, p_pa) + 8.0;
                let t_s = t_screen_c + 1e-9;
                let flux =
                    condensation::glass_flux_kg_s(w, t_s, 1.0, 5.0, 0.0, p_pa, &cp.film_law());
                assert_eq!(
                    flux, 0.0,
                    "dew {t_dew_c} °C at {p_pa} Pa: glass at {t_s} °C"
                );
                assert!(
                    t_screen_c - exact_dew_c > 3.0,
                    "dew {exact_dew_c} °C, screen {t_screen_c} °C at {p_pa} Pa"
                );
            }
        }
    }
}
