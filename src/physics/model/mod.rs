//! The coupled cabin model: parameters, per-run constants of each part, the state, and the
//! fixed-step `step`.
//!
//! Every flux is evaluated from a state and applied to every store it leaves and enters
//! (`balance.rs`), so energy, water and CO₂ close to round-off each step (Heun's method
//! averages two such evaluations, AB2 weighs this step's and the last's); the residuals are
//! computed against independently summed boundary flows.

mod balance;
mod dense;
#[cfg(feature = "diffsol")]
mod diffsol_cmp;
mod flows;
mod memo;
pub mod solver;
pub mod state;

use super::ModelParams;
use super::cabin::AirNode;
use super::comfort;
use super::condensation::FilmLaw;
use super::control::{self, ControlMode};
use super::convection::Convection;
use super::hvac::defrost::Defrost;
use super::hvac::duct::Duct;
use super::hvac::evaporator::Coil;
use super::hvac::heat_source::HeaterLoop;
use super::hvac::heater_core::HeaterCore;
use super::hvac::ideal::IdealSupply;
use super::hvac::{Air, flap};
use super::interior::InteriorMass;
use super::occupants::Emissions;
use super::powertrain::Firewall;
use super::psychro::{self, cp_moist, enthalpy_j_kg, h_liquid_j_kg, t_from_h};
use super::solar::{Solar, SunView};
use super::sun::{SunDay, SunState};
use super::surface::{N_SURF, WallEnv, Walls};
use super::vehicle::Powertrain;
use super::ventilation::Leakage;
use balance::{Eval, Inputs, eval};
pub use flows::{Boundary, Flows};
use memo::HCache;
use serde::{Deserialize, Serialize};
pub use solver::SolverStats;
use solver::{Rhs, Ros2};
pub use state::State;
use state::{N_GLASS, N_MAIN, NX, Vars};

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Integrator {
    /// The Rosenbrock–W method ROS2 with error control (`solver.rs`): stiff-stable, steps
    /// as long as `sim.tol` allows, never longer than `sim.dt_s`.
    Ros2,
    /// Classical explicit Runge–Kutta 4 at the fixed step `sim.dt_s`, no error control: the
    /// plain method kept as the solver's test oracle (stable only for steps below the
    /// fastest time constant; walls need heat capacity).
    Rk4,
    /// diffsol's variable-order BDF (`diffsol_cmp.rs`; the solver comparison, only with the
    /// `diffsol` feature).
    #[cfg(feature = "diffsol")]
    DiffsolBdf,
    /// diffsol's TR-BDF2 (ESDIRK, order 2).
    #[cfg(feature = "diffsol")]
    DiffsolTrBdf2,
    /// diffsol's ESDIRK34 (order 3).
    #[cfg(feature = "diffsol")]
    DiffsolEsdirk34,
}

/// How the model is integrated (config `[sim]` without the step).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SolverParams {
    pub integrator: Integrator,
    /// Local error per step, in units of `state::SCALE` (`sim.tol`).
    pub tol: f64,
}

impl Default for SolverParams {
    fn default() -> Self {
        SolverParams {
            integrator: Integrator::Ros2,
            tol: DEFAULT_TOL,
        }
    }
}

/// The default tolerance: the cabin air within 0.05 K of the converged answer on the
/// checked cases (docs/model.md, "Solver").
pub const DEFAULT_TOL: f64 = 0.05;

/// What the drive cycle and route give the model at one instant.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Kinematics {
    /// Simulated time since the start, s.
    pub t_s: f64,
    pub speed_mps: f64,
    pub accel_mps2: f64,
    /// Lateral acceleration, positive toward the left, m/s².
    pub a_lat_mps2: f64,
    /// Road grade (rise over run), and how fast it changes (the cycle's is linear between
    /// its samples), 1/s.
    pub grade: f64,
    pub grade_per_s: f64,
    /// Yaw of the vehicle, radians counter-clockwise from east.
    pub yaw_rad: f64,
    /// Parked with the engine off (a `park:` phase): no engine or exhaust heat, no idle
    /// fuel, no belt-driven compressor.
    pub parked: bool,
}

impl Kinematics {
    /// The kinematics `s` seconds into a piece of `dt` seconds that starts here and ends at
    /// `end`: the cycle's speed and grade are linear between its samples, the rest is held.
    #[inline(always)]
    pub fn along(&self, end: &Kinematics, dt: f64, s: f64) -> Kinematics {
        let mut k = *self;
        k.t_s = self.t_s + s;
        if dt > 0.0 {
            let f = s / dt;
            k.speed_mps = self.speed_mps + (end.speed_mps - self.speed_mps) * f;
            k.grade = self.grade + (end.grade - self.grade) * f;
        }
        k
    }
}

/// What a step shows: the state it started from, and every flow evaluated there. Signed:
/// positive heats the cabin.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct StepOut {
    /// The state the fluxes were evaluated at (the start of the step).
    pub t_cabin_c: f64,
    pub w_cabin: f64,
    pub c_co2: f64,
    pub t_mass_c: f64,
    pub t_surf_c: [f64; N_SURF],
    /// The walls' outer skins, °C.
    pub t_skin_c: [f64; N_SURF],
    pub t_coolant_c: f64,
    pub gear: usize,
    pub pitch_deg: f64,
    pub roll_deg: f64,
    /// Actuators after their lags: blower, recirculation flap, blend door.
    pub fan_kg_s: f64,
    pub recirc_frac: f64,
    pub blend: f64,
    pub t_amb_c: f64,
    /// The outside film over the skins' area (forced and free parts), W/(m² K).
    pub h_out_w_m2k: f64,
    /// The loads and every other integrated flow.
    pub flows: Flows,
    /// The air at the vents (its vapour part) and leaving the coil.
    pub vent: Air,
    pub evap_out: Air,
    /// Evaporator core and duct temperatures, °C.
    pub t_coil_c: f64,
    pub t_duct_c: f64,
    /// Inner-surface temperatures of the glass (windshield, rear, side), °C, their films,
    /// g/m², and whether water condenses on any of them now.
    pub t_glass_in_c: [f64; N_GLASS],
    pub film_g_m2: [f64; N_GLASS],
    pub glass_condensing: bool,
    /// Whether the compressor runs (the AC switch, or ideal mode cooling).
    pub ac: bool,
    pub infiltration_kg_s: f64,
    /// Wheel power (negative braking), W.
    pub p_wheel_w: f64,
    pub rpm: f64,
    /// An ICE parked with its engine off: no compressor, no engine heat, no coolant flow.
    pub engine_off: bool,
    /// Stored energy after the step, J.
    pub stored_energy_j: f64,
}

impl StepOut {
    /// The state's own values: the continuous `x`, the gear and the body's attitude (pitch,
    /// roll), degrees (the flows are filled by the evaluation).
    #[inline(always)]
    fn show_state(&mut self, x: &Vars, gear: usize, attitude_deg: (f64, f64), t_amb_c: f64) {
        self.w_cabin = x.w_cabin;
        self.c_co2 = x.c_co2;
        self.t_mass_c = x.t_mass_c;
        self.t_surf_c = x.t_surf_c;
        self.t_skin_c = x.t_skin_c;
        self.t_coolant_c = x.t_coolant_c;
        self.t_coil_c = x.t_evap_c;
        self.t_duct_c = x.t_duct_c;
        self.gear = gear;
        (self.pitch_deg, self.roll_deg) = attitude_deg;
        self.t_amb_c = t_amb_c;
    }
}

/// Constants of each part, derived from the parameters; derived again when a live setting
/// changes.
#[derive(Debug, Clone)]
pub(super) struct Derived {
    pub(super) p_pa: f64,
    pub(super) amb: Air,
    /// Ambient CO₂ mass ratio, kg/kg.
    pub(super) c_amb: f64,
    pub(super) air: AirNode,
    pub(super) interior: InteriorMass,
    pub(super) walls: Walls,
    pub(super) people: Emissions,
    pub(super) leakage: Leakage,
    pub(super) coil: Coil,
    pub(super) duct: Duct,
    pub(super) heater_core: HeaterCore,
    pub(super) ideal: IdealSupply,
    pub(super) defrost: Defrost,
    pub(super) heater_loop: HeaterLoop,
    pub(super) firewall: Firewall,
    /// Water onto the glass: the film law's constants.
    pub(super) film: FilmLaw,
    /// Compressor COP and the EV heater's, at the ambient.
    pub(super) cop: f64,
    pub(super) ev_cop: f64,
    pub(super) sun_day: SunDay,
    /// The ideal mode's pull-down time constant, s.
    pub(super) tc_ideal_s: f64,
    /// Outside convection: the model's constants and the wind.
    pub(super) conv: Convection,
    /// The air density of the aerodynamic drag: `vehicle.air_density_kg_m3`, or the
    /// ambient's, kg/m³.
    pub(super) rho_drag_kg_m3: f64,
}

fn derive(p: &ModelParams, air: AirNode, t0_cabin_c: f64) -> Derived {
    derive_with(p, air, t0_cabin_c, |env| Walls::new(&p.surfaces, env))
}

/// [`derive`] with the walls built by `walls` from their environment (a weather boundary
/// moves only their outside temperatures: `Walls::set_outside`).
fn derive_with(
    p: &ModelParams,
    air: AirNode,
    t0_cabin_c: f64,
    walls: impl FnOnce(&WallEnv) -> Walls,
) -> Derived {
    let p_pa = p.ambient.p_pa;
    let w_amb = psychro::w_from_rh(p.ambient.t_c, p.ambient.rh, p_pa);
    let rho_amb = psychro::density_kg_m3(p.ambient.t_c, w_amb, p_pa);
    Derived {
        p_pa,
        amb: Air::from_tw(p.ambient.t_c, w_amb),
        c_amb: psychro::co2_ratio_from_ppm(p.ambient.co2_ppm),
        air,
        interior: InteriorMass::new(&p.cabin),
        walls: walls(&WallEnv {
            radiation: &p.radiation,
            glazing: &p.glazing,
            h_in_w_m2k: p.cabin.h_in_w_m2k,
            interior_area_m2: p.cabin.interior_area_m2,
            t_amb_c: p.ambient.t_c,
            t_dew_c: psychro::dew_point_c(psychro::pw_from_w(w_amb, p_pa)),
        }),
        people: p
            .occupants
            .emissions(p.comfort.clo_at(p.ambient.t_c), p.comfort.air_speed_m_s),
        leakage: Leakage::new(&p.ventilation, rho_amb),
        coil: Coil::new(&p.hvac, p_pa),
        duct: Duct::new(&p.hvac, p_pa),
        heater_core: HeaterCore::new(&p.hvac),
        ideal: IdealSupply::new(&p.hvac, p.control.ideal_heat_max_w, p_pa),
        defrost: Defrost::new(&p.hvac, p.surfaces.windshield.area_m2),
        heater_loop: HeaterLoop::new(&p.ev),
        firewall: Firewall::new(&p.engine, p.ambient.t_c),
        film: p.condensation.film_law(),
        cop: p.hvac.cop(p.ambient.t_c),
        ev_cop: p.ev.cop(p.ambient.t_c),
        sun_day: p.sun.day().under_cover(p.radiation.sky_cover_tenths),
        tc_ideal_s: control::pulldown_tc_s(p.control.pulldown_s, t0_cabin_c, p.control.setpoint_c),
        conv: Convection::in_ambient(&p.convection, p.vehicle.length_m, p.ambient.t_c, rho_amb),
        rho_drag_kg_m3: p.vehicle.air_density_kg_m3.unwrap_or(rho_amb),
    }
}

fn stored_energy(d: &Derived, s: &State) -> f64 {
    let x = &s.x;
    let air_and_mass = d.air.m_da_kg * x.h_cabin_j_kg + d.interior.c_j_k * x.t_mass_c;
    let hvac = d.coil.c_j_k * x.t_evap_c + d.duct.c_j_k * x.t_duct_c;
    d.walls
        .add_stored_energy_j(air_and_mass + hvac, &x.t_surf_c, &x.t_skin_c)
}

/// Water stored in the cabin air and the glass films, kg.
fn stored_water(d: &Derived, s: &State) -> f64 {
    d.air.m_da_kg * s.w_cabin() + s.film_kg()
}

/// Cabin air held above saturation (a step that cooled it faster than its water could
/// condense on the glass) condenses as fog at constant enthalpy (`psychro::saturate_excess`),
/// its latent heat warming the air; the droplets settle out of the air (onto the interior:
/// not tracked further) with the liquid's enthalpy. Returns the water removed, kg, and its
/// enthalpy, J.
#[inline(always)]
fn condense_fog(d: &Derived, x: &mut Vars) -> (f64, f64) {
    let (h, w) = (x.h_cabin_j_kg, x.w_cabin);
    let t = t_from_h(h, w);
    if w <= psychro::w_sat(t, d.p_pa) {
        return (0.0, 0.0);
    }
    let (t_sat, w_sat) = psychro::saturate_excess(t, w, d.p_pa);
    let liquid = w - w_sat;
    x.w_cabin = w_sat;
    x.h_cabin_j_kg = h - liquid * h_liquid_j_kg(t_sat);
    let m_kg = d.air.m_da_kg * liquid;
    (m_kg, m_kg * h_liquid_j_kg(t_sat))
}

/// How often the sun's position is recomputed, simulated s.
const SUN_REFRESH_S: f64 = 10.0;

/// The share of its way to a target a first-order lag `tau` goes in `dt` (exact).
fn lag_factor(dt: f64, tau: f64) -> f64 {
    if tau <= 0.0 {
        1.0
    } else {
        1.0 - (-dt / tau).exp()
    }
}

/// The mass diagonal of the main states (`M ẋ = f`): the walls' heat capacities, J/K, and
/// 1 for the rest.
fn mass_diag(d: &Derived) -> [f64; N_MAIN] {
    // The walls' capacities in their slots, 1 elsewhere (through the one mapping).
    let mut m = Vars::from_vec(&[1.0; NX]);
    (m.t_surf_c, m.t_skin_c) = (d.walls.c_in_j_k, d.walls.c_out_j_k);
    m.to_vec()[..N_MAIN].try_into().unwrap()
}

/// Plausible bounds of the states a step checks, by kind: beyond them the answer is not a
/// car's (cabin air −100…250 °C; walls, interior, coolant, coil and ducts −150…600 °C).
#[inline(always)]
fn out_of_bounds(i: usize, v: f64) -> bool {
    let (lo, hi) = BOUNDS[i];
    // Also true for NaN (every comparison false) and ±∞ (beyond ±f64::MAX).
    !(lo <= v && v <= hi)
}

/// [`out_of_bounds`]'s range of each state, as a table (a `match` on the index every step
/// was ~1,000 instructions of a step's ~16,000): the temperatures above, every other state
/// only finite.
const BOUNDS: [(f64, f64); NX] = {
    use state::{T_COOLANT, T_DUCT, T_EVAP, T_MASS, T_SURF};
    let mut b = [(f64::MIN, f64::MAX); NX];
    let mut i = 0;
    while i < NX {
        if i == T_MASS || i == T_COOLANT || i == T_EVAP || i == T_DUCT {
            b[i] = (-150.0, 600.0);
        }
        if i >= T_SURF && i < T_COOLANT {
            b[i] = (-150.0, 600.0);
        }
        i += 1;
    }
    b
};

/// The model: parameters, derived constants, state and the solver.
#[derive(Debug, Clone)]
pub struct Model {
    params: ModelParams,
    d: Derived,
    state: State,
    /// The speeds the current gear holds between, km/h (`Vehicle::gear_band_kmh`).
    gear_band_kmh: (f64, f64),
    /// The sun, refreshed every `SUN_REFRESH_S` simulated seconds.
    sun: SunState,
    sun_t_s: f64,
    /// The refresh period in unit tests, which compare it with the exact path (every piece).
    #[cfg(test)]
    sun_refresh_s: f64,
    /// The sun of the last outdoor boundary (`set_outdoor`), in place of the clear sky.
    given_sun: Option<SunState>,
    /// Direct normal and diffuse horizontal irradiance given from outside
    /// (`set_irradiance`), W/m², in place of the sun's own.
    given_irradiance: (Option<f64>, Option<f64>),
    /// Every flow integrated over the run so far (as the steps applied them), J and kg.
    integrated: Flows,
    /// The last step's conservation residuals: J, kg water, kg CO₂.
    residuals: [f64; 3],
    /// Stored energy after the last step, J.
    stored_j: f64,
    /// The evaluation at the start of the last step (what consumers see).
    shown: Eval,
    solver: Ros2,
    /// The body's attitude lag for the current dt.
    lag_dt: f64,
    lag_body: f64,
    h_cache: HCache,
    /// Sun on the surfaces for the sun of `sun_t_s` and a heading (radians): on a straight
    /// road it changes when the sun is moved, every `SUN_REFRESH_S`.
    solar_memo: Option<(f64, Solar)>,
    #[cfg(feature = "diffsol")]
    diffsol: diffsol_cmp::Slot,
}

impl Model {
    /// A model at its initial state: cabin, surfaces and interior at `cabin.t_init_c` (or the
    /// ambient), humidity and CO₂ of the ambient, actuators at their settings, coolant cold.
    /// A cabin that starts colder than the ambient's dew point holds at most saturated air
    /// (the rest condensed as it cooled): the ambient's humidity ratio, capped there.
    pub fn new(params: ModelParams) -> Self {
        let p = &params;
        let t0 = p.cabin.t_init_c.unwrap_or(p.ambient.t_c);
        let p_pa = p.ambient.p_pa;
        let w_amb = psychro::w_from_rh(p.ambient.t_c, p.ambient.rh, p_pa);
        // (At or above the boiling point any humidity is below saturation.)
        let w0 = if psychro::p_ws_pa(t0) < p_pa {
            w_amb.min(psychro::w_sat(t0, p_pa))
        } else {
            w_amb
        };
        let d = derive(p, AirNode::new(&p.cabin, t0, w0, p_pa), t0);
        let x = Vars {
            h_cabin_j_kg: enthalpy_j_kg(t0, w0),
            w_cabin: w0,
            c_co2: d.c_amb,
            t_mass_c: t0,
            t_surf_c: [t0; N_SURF],
            t_skin_c: [t0; N_SURF],
            // A cold start: the EV's heater loop at the ambient too.
            t_coolant_c: match p.vehicle.powertrain {
                Powertrain::Ice => p.engine.t_coolant_init_c.unwrap_or(p.ambient.t_c),
                Powertrain::Ev => p.ambient.t_c,
            },
            ..Vars::default()
        };
        let state = State {
            x,
            gear: 0,
            pitch_deg: 0.0,
            roll_deg: 0.0,
        };
        let tol = p.solver.tol;
        let mut m = Model {
            params,
            d,
            state,
            gear_band_kmh: (f64::INFINITY, f64::NEG_INFINITY),
            sun: SunState::default(),
            sun_t_s: f64::NEG_INFINITY,
            #[cfg(test)]
            sun_refresh_s: SUN_REFRESH_S,
            given_sun: None,
            given_irradiance: (None, None),
            integrated: Flows::default(),
            residuals: [0.0; 3],
            stored_j: 0.0,
            shown: Eval::default(),
            solver: Ros2::new(tol),
            lag_dt: f64::NAN,
            lag_body: 1.0,
            h_cache: HCache::new(),
            solar_memo: None,
            #[cfg(feature = "diffsol")]
            diffsol: diffsol_cmp::Slot::default(),
        };
        // Actuators start where the controls are (the engine was not just switched on).
        let c = balance::commands_at(&m.params, &m.d, &m.state);
        let s = &mut m.state;
        (s.x.fan_kg_s, s.x.blend, s.x.recirc_frac) = (c.fan_kg_s, c.blend, c.recirc_frac);
        // The coil and the ducts start at the intake's temperature (soaked with it).
        let cabin0 = Air::from_tw(t0, w0);
        let t_intake = flap::intake(cabin0, m.d.amb, c.recirc_frac).t_c;
        (s.x.t_evap_c, s.x.t_duct_c) = (t_intake, t_intake);
        m.stored_j = m.stored_energy_j();
        m
    }

    /// The parameters the model runs with.
    pub fn params(&self) -> &ModelParams {
        &self.params
    }

    /// Change the parameters between steps (a live setting) with `change`, which validates
    /// them; on success the constants are derived again, on error nothing changed. What
    /// consumers see stays the last step's.
    pub fn change_params(
        &mut self,
        change: impl FnOnce(&mut ModelParams) -> Result<(), String>,
    ) -> Result<(), String> {
        // What the walls are built from besides the outside air.
        let walls_of = |p: &ModelParams| {
            (
                p.surfaces.clone(),
                p.radiation.clone(),
                p.glazing.clone(),
                p.cabin.h_in_w_m2k,
                p.cabin.interior_area_m2,
            )
        };
        let walls_before = walls_of(&self.params);
        change(&mut self.params)?;
        let t0 = self
            .params
            .cabin
            .t_init_c
            .unwrap_or(self.params.ambient.t_c);
        // A change that leaves the walls' own parameters (every live setting) keeps their
        // glass optics, the costly part of building them, and moves only what the outside
        // air sets (`Walls::set_outside`: a test holds it to `Walls::new`).
        self.d = if walls_of(&self.params) == walls_before {
            let kept = self.d.walls.clone();
            derive_with(&self.params, self.d.air, t0, |env| {
                let mut w = kept;
                w.set_outside(&self.params.surfaces, env);
                w
            })
        } else {
            derive(&self.params, self.d.air, t0)
        };
        self.sun_t_s = f64::NEG_INFINITY;
        self.gear_band_kmh = (f64::INFINITY, f64::NEG_INFINITY);
        self.h_cache = HCache::new();
        self.solar_memo = None;
        self.solver.tol = self.params.solver.tol;
        // The solver's Jacobian is kept: ROS2 is second order with any (a W-method), a stale
        // one costs only step size, and the age rule and two rejections in a row form it
        // again (forming it was 27 evaluations, ~30 µs of the ~35 µs a change cost; the
        // answers stay within the solver's accuracy: docs/model.md, "Solver").
        #[cfg(feature = "diffsol")]
        {
            self.diffsol = diffsol_cmp::Slot::default();
        }
        Ok(())
    }

    /// Take a new outdoor boundary between steps (a weather file's air, wind and sun): the
    /// parameters' ambient and wind become its, the constants that depend on them are derived
    /// again, and its sun replaces the clear sky from the next step on. Unlike a setting, the
    /// ideal mode's pull-down time (of the start) and the convection memo's warm start are
    /// kept: the boundary moves on, as the sun does. The memo's last film is not: it depends
    /// on the ambient air's properties as well as on the air speed.
    pub fn set_outdoor(&mut self, o: &super::outdoor::Outdoor) {
        o.apply_to(&mut self.params);
        let (p, d) = (&self.params, &self.d);
        let tc_ideal_s = d.tc_ideal_s;
        self.d = derive_with(p, d.air, 0.0, |env| {
            let mut w = d.walls.clone();
            w.set_outside(&p.surfaces, env);
            w
        });
        self.d.tc_ideal_s = tc_ideal_s;
        self.h_cache.forget_last();
        self.given_sun = Some(o.sun);
        self.sun_t_s = f64::NEG_INFINITY;
        self.solver.invalidate();
    }

    /// Take a direct normal (`dni_w_m2`) and a diffuse horizontal (`dhi_w_m2`) irradiance,
    /// W/m², from outside (an FMU importer's) in place of the sun's own beam and diffuse
    /// (clear sky, fixed, or a weather file's); `None` keeps that part the sun's. The sun's
    /// position stays the model's, the beam counts only while the sun is above the horizon
    /// (as a weather file's), and a sun switched off (`sun.enabled = false`) stays off: the
    /// surfaces take them by ASHRAE HOF 2009 ch. 14 as they take the clear sky's. A change
    /// takes effect from the next step (the sun is taken again then); whether it was one.
    pub fn set_irradiance(&mut self, dni_w_m2: Option<f64>, dhi_w_m2: Option<f64>) -> bool {
        if (dni_w_m2, dhi_w_m2) == self.given_irradiance {
            return false;
        }
        self.given_irradiance = (dni_w_m2, dhi_w_m2);
        self.sun_t_s = f64::NEG_INFINITY;
        true
    }

    /// Every flow integrated over the run so far, J and kg.
    pub fn integrated(&self) -> &Flows {
        &self.integrated
    }

    /// The last step's conservation residuals: J, kg water, kg CO₂.
    pub fn residuals(&self) -> [f64; 3] {
        self.residuals
    }

    /// The solver's work so far.
    pub fn solver_stats(&self) -> SolverStats {
        self.solver.stats
    }

    /// The state now.
    pub fn state(&self) -> &State {
        &self.state
    }

    pub fn t_cabin_c(&self) -> f64 {
        self.state().t_cabin_c()
    }
    pub fn p_pa(&self) -> f64 {
        self.d.p_pa
    }
    pub fn ambient(&self) -> Air {
        self.d.amb
    }
    /// The sun of the last step (clear sky, fixed, or the outdoor boundary's).
    pub fn sun(&self) -> SunState {
        self.sun
    }
    pub fn cabin_dry_air_kg(&self) -> f64 {
        self.d.air.m_da_kg
    }
    pub fn co2_ppm(&self) -> f64 {
        psychro::co2_ppm_from_ratio(self.state().c_co2())
    }
    /// Heat capacity the ideal controller pulls down: cabin air plus interior mass, J/K.
    pub fn cabin_capacity_j_k(&self) -> f64 {
        self.d.air.m_da_kg * cp_moist(self.state().w_cabin()) + self.d.interior.c_j_k
    }

    /// Energy stored in cabin air, interior mass and body surfaces, J (0 °C, dry-air datum).
    pub fn stored_energy_j(&self) -> f64 {
        stored_energy(&self.d, self.state())
    }

    /// What the last step computed at the state it started from (or what [`peek`](Self::peek)
    /// computed at the current one).
    pub fn out(&self) -> StepOut {
        let mut o = self.shown.out;
        o.stored_energy_j = self.stored_j;
        o
    }

    /// Mean radiant temperature the occupant sees at the state `o` shows, °C: the fourth-power
    /// mean of the body surfaces' inner faces and the interior mass (seats, dash, trim),
    /// weighted by area as EnergyPlus's zone-averaged MRT approximates the view factors
    /// (docs/model.md, "Comfort").
    #[inline(always)]
    pub fn mean_radiant_c(&self, o: &StepOut) -> f64 {
        let w = &self.d.walls;
        // The faces, then the mass (as an array: a chained iterator cost about twice the sum).
        let mut seen = [(o.t_mass_c, self.params.cabin.interior_area_m2); N_SURF + 1];
        for (i, face) in seen[..N_SURF].iter_mut().enumerate() {
            *face = (w.inner_face_c(i, o.t_surf_c[i], o.t_cabin_c), w.area_m2[i]);
        }
        comfort::mean_radiant_temperature_c(seen).unwrap_or(o.t_cabin_c)
    }

    /// The sunlit interior surface at the state `o` shows, °C: a level skin in the beam
    /// through the best-placed pane (`Solar::sunlit_beam_w_m2`) plus the interior's mean
    /// share of the transmitted diffuse and ground-reflected sun, at its steady balance with
    /// the cabin air, the surroundings' mean radiant temperature and the bulk under it
    /// (`interior::sunlit_surface_c`). A figure of the state, not a node of the balance: the
    /// balance gives all transmitted sun to the bulk (docs/model.md, "Interior"). Without sun
    /// (or before the first step) the skin settles between the air, its surroundings and
    /// the bulk.
    pub fn sunlit_surface_c(&self, o: &StepOut) -> f64 {
        self.sunlit_surface_seeing_c(o, self.mean_radiant_c(o))
    }

    /// [`sunlit_surface_c`](Self::sunlit_surface_c) with the mean radiant temperature
    /// `t_mrt_c` already known (the signals have it from the comfort assessment).
    pub fn sunlit_surface_seeing_c(&self, o: &StepOut, t_mrt_c: f64) -> f64 {
        let c = &self.params.cabin;
        let e_w_m2 = match &self.solar_memo {
            Some((_, sol)) => {
                let diffuse = (sol.trans_w[1] + sol.trans_w[2]) / c.interior_area_m2.max(1e-9);
                sol.sunlit_beam_w_m2 + diffuse
            }
            None => 0.0,
        };
        crate::physics::interior::sunlit_surface_c(
            c.sunlit_absorptance * e_w_m2,
            o.t_cabin_c,
            t_mrt_c,
            o.t_mass_c,
            c.h_in_w_m2k,
            self.params.radiation.emissivity_interior,
            c.sunlit_back_w_m2k,
        )
    }

    /// The occupant's comfort at the state `o` shows (ISO 7730, `comfort.*`).
    pub fn comfort(&self, o: &StepOut) -> comfort::Comfort {
        let p_w = psychro::pw_from_w(o.w_cabin, self.d.p_pa);
        let t_mrt = self.mean_radiant_c(o);
        comfort::assess(o.t_cabin_c, t_mrt, p_w, o.t_amb_c, &self.params.comfort)
    }

    /// Operative temperature of [`out`](Self::out), °C (ISO 7726, `comfort.air_speed_m_s`).
    pub fn out_t_operative_c(&self) -> f64 {
        let o = &self.shown.out;
        let v = self.params.comfort.air_speed_m_s;
        comfort::operative_temperature_c(o.t_cabin_c, self.mean_radiant_c(o), v)
    }

    /// Cabin CO₂ of [`out`](Self::out), kg/kg dry air.
    pub fn out_c_co2(&self) -> f64 {
        self.shown.out.c_co2
    }

    /// Whether water condenses on a glass in [`out`](Self::out) (without copying it).
    pub fn out_glass_condensing(&self) -> bool {
        self.shown.out.glass_condensing
    }

    /// The glass in [`out`](Self::out): the thickest water film on any glass, g/m², the
    /// coldest glass's inner surface, °C, and the cabin's humidity ratio, kg/kg.
    pub fn out_glass_state(&self) -> (f64, f64, f64) {
        let o = &self.shown.out;
        let film = o.film_g_m2.iter().fold(0.0, |a: f64, &b| a.max(b));
        let t_min = o.t_glass_in_c.iter().fold(f64::INFINITY, |a, &b| a.min(b));
        (film, t_min, o.w_cabin)
    }

    /// Cabin temperature of [`out`](Self::out), °C.
    pub fn out_t_cabin_c(&self) -> f64 {
        self.shown.out.t_cabin_c
    }

    /// Make [`out`](Self::out) show the flows at the current state without stepping (before
    /// the first step and after the last).
    pub fn peek(&mut self, k: &Kinematics) {
        self.refresh_solar(k.t_s, k.yaw_rad);
        // The gear only where a step starting here would choose it too (a whole second):
        // the workbench peeks at every frame, and a shift there was kept by the steps that
        // followed, so the run's numbers moved with the frames (review33 #1).
        if (k.t_s - k.t_s.round()).abs() <= 1e-9 {
            self.shift(k.speed_mps);
        }
        let mut e = Eval::default();
        let x = self.state.x.to_vec();
        self.evaluate(&x, k, &mut e);
        self.shown = e;
    }

    /// How often the sun moves, simulated s: [`SUN_REFRESH_S`] (a unit test may set another).
    #[cfg(not(test))]
    #[inline(always)]
    fn sun_refresh_s(&self) -> f64 {
        SUN_REFRESH_S
    }

    #[cfg(test)]
    fn sun_refresh_s(&self) -> f64 {
        self.sun_refresh_s
    }

    /// Move the sun every `period_s` instead (0: at every piece, the exact path), for the
    /// tests that hold the refresh against it.
    #[cfg(test)]
    pub(crate) fn set_sun_refresh_s(&mut self, period_s: f64) {
        self.sun_refresh_s = period_s;
    }

    /// Sun on the surfaces at the step's start (sun and heading), memoised.
    #[inline(always)]
    fn refresh_solar(&mut self, t_s: f64, yaw_rad: f64) {
        // The sun moves 0.04° in 10 s (surface irradiance by well under 0.1 %): refresh
        // it every 10 simulated seconds.
        let moved = t_s - self.sun_t_s >= self.sun_refresh_s() || t_s < self.sun_t_s;
        if moved {
            let mut sun = match self.given_sun {
                Some(sun) => sun,
                None => self.d.sun_day.at_run_time(t_s),
            };
            if self.params.sun.enabled {
                let (dni, dhi) = self.given_irradiance;
                if let Some(e_b) = dni {
                    sun.e_b_w_m2 = if sun.altitude_rad > 0.0 { e_b } else { 0.0 };
                }
                if let Some(e_d) = dhi {
                    // A measured diffuse, spread over the sky as the clear sky's (as before).
                    sun.e_d_w_m2 = e_d;
                    sun.iso_share = 0.0;
                }
            }
            // A weather file's or an FMU's sun is measured under its own sky (the clear sky's
            // cloud is in `at_run_time`); in shade, none has a beam.
            self.sun = if self.params.sun.shaded {
                sun.in_shade()
            } else {
                sun
            };
            self.sun_t_s = t_s;
        }
        // The memo holds for its heading until the sun moves.
        if moved || !matches!(&self.solar_memo, Some((y, _)) if *y == yaw_rad) {
            let view = SunView::new(&self.sun, yaw_rad);
            let rho_g = self.params.sun.ground_reflectance;
            self.solar_memo = Some((yaw_rad, Solar::new(&self.d.walls, rho_g, &view)));
        }
    }

    /// One piece by diffsol (the solver comparison): the solver made at the first piece and
    /// after a setting changed, the model's parts handed over each piece.
    #[cfg(feature = "diffsol")]
    fn diffsol_piece(
        &mut self,
        x: &[f64; NX],
        mass: &[f64; N_MAIN],
        e1: &Eval,
        ka: &Kinematics,
        kb: &Kinematics,
        dt: f64,
    ) -> Result<solver::Step, String> {
        let method = self.params.solver.integrator;
        if self.diffsol.0.is_none() {
            let ctx = diffsol_cmp::Ctx::new(
                self.params.clone(),
                self.d.clone(),
                self.state,
                self.solar_memo,
                self.h_cache.clone(),
            );
            let m = diffsol_cmp::full_mass(mass, &e1.blocks);
            let st = diffsol_cmp::Stepper::new(method, ctx, x, ka.t_s, m, self.params.solver.tol)?;
            self.diffsol.0 = Some(st);
        }
        let st = self.diffsol.0.as_mut().expect("made above");
        {
            let mut c = st.ctx.borrow_mut();
            c.p.clone_from(&self.params);
            c.d.clone_from(&self.d);
            c.st = self.state;
            c.memo.clone_from(&self.solar_memo);
            (c.k0, c.k1, c.dt) = (*ka, *kb, dt);
        }
        let (xe, flows) = st.piece(x)?;
        let (steps, rejected, setups) = st.stats;
        let s = &mut self.solver.stats;
        (s.steps, s.rejected, s.jacobians, s.factorisations) = (steps, rejected, setups, setups);
        Ok(solver::Step { x: xe, flows })
    }

    /// The gearbox: searched only when the speed leaves the current gear's band.
    #[inline(always)]
    fn shift(&mut self, speed_mps: f64) {
        let kmh = speed_mps * 3.6;
        let (lo, hi) = self.gear_band_kmh;
        if !(kmh >= lo && kmh < hi) {
            let v = &self.params.vehicle;
            self.state.gear = v.shift(self.state.gear, speed_mps);
            self.gear_band_kmh = v.gear_band_kmh(self.state.gear);
        }
    }

    /// One evaluation at continuous state `x` and kinematics `k` (the discrete parts, the
    /// sun and the convection memo as they stand).
    #[inline(always)]
    fn evaluate(&mut self, x: &[f64; NX], k: &Kinematics, dst: &mut Eval) {
        let (p, d, st, memo) = (&self.params, &self.d, &self.state, &self.solar_memo);
        evaluate_with(p, d, st, memo, &mut self.h_cache, x, k, None, dst);
    }

    /// Advance the state by `dt` seconds from kinematics `k0` (start) to `k1` (end; the
    /// speed and the grade are linear between them, the acceleration, heading and parking `k0`'s:
    /// the engine gives one piece of the cycle between two of its samples). The solver
    /// takes as many steps as the tolerance needs (`solver.rs`); gear, sun and the body's
    /// attitude are sampled once at the start. The evaluation at the start is what
    /// [`out`](Self::out) shows. A state that is not finite, or a temperature beyond
    /// physical bounds, stops the run: the error names the simulated time and the node.
    #[inline(never)]
    pub fn step(&mut self, dt: f64, k0: &Kinematics, k1: &Kinematics) -> Result<(), String> {
        self.step_piece(dt, k0, k1, true, true)
    }

    /// [`step`](Self::step), or (`show` false) a later piece of one engine step, whose
    /// start consumers do not see (they see the first piece's); the gear is chosen at its
    /// start only when `shift` (the engine: at the cycle's samples and whole seconds). Inlined into the engine's
    /// loop so that it is compiled into each of its instruction-set variants
    /// (`Engine::advance_by`): the solver's dense products and eliminations then run four
    /// numbers wide where the CPU allows (≈ 10 % of a hot UDDS's instructions).
    #[inline(always)]
    pub(crate) fn step_piece(
        &mut self,
        dt: f64,
        k0: &Kinematics,
        k1: &Kinematics,
        show: bool,
        shift: bool,
    ) -> Result<(), String> {
        if dt != self.lag_dt {
            self.lag_body = lag_factor(dt, self.params.vehicle.body_tau_s);
            self.lag_dt = dt;
        }
        self.refresh_solar(k0.t_s, k0.yaw_rad);
        if shift {
            self.shift(k0.speed_mps);
        }
        let e_before = self.stored_j;
        let (w_before, c_before) = (stored_water(&self.d, &self.state), self.state.c_co2());
        let mass = mass_diag(&self.d);
        let kin_at = |s: f64| k0.along(k1, dt, s);
        let mut bound = [0.0; 3];
        let mut fog = (0.0, 0.0);
        let mut s0 = 0.0;
        let mut first = show;
        let mut e1 = Eval::default();
        let mut tmp = Eval::default();
        while s0 < dt {
            let remaining = dt - s0;
            let ka = kin_at(s0);
            let x = self.state.x.to_vec();
            self.evaluate(&x, &ka, &mut e1);
            if first {
                self.shown = e1;
                first = false;
            }
            let kin = |s: f64| kin_at(s0 + s);
            let (step, tau) = self.sub_step(&x, &mass, &e1, &ka, &kin, remaining, &mut tmp)?;
            self.state.x = Vars::from_vec(&step.x);
            let (fog_kg, fog_j) = condense_fog(&self.d, &mut self.state.x);
            let s1 = if remaining - tau <= 1e-12 * dt {
                dt
            } else {
                s0 + tau
            };
            // A state out of bounds is not taken: the run stops on the last accepted one
            // (what the summary's final values then show), its flows not counted.
            self.reject_out_of_bounds(&x, k0.t_s + s1)?;
            self.integrated.add_array(&step.flows);
            let nb = step.flows.len() - 3;
            for (b, f) in bound.iter_mut().zip(&step.flows[nb..]) {
                *b += f;
            }
            self.integrated.fog_kg_s += fog_kg;
            fog = (fog.0 + fog_kg, fog.1 + fog_j);
            s0 = s1;
        }

        // The body's attitude follows its targets (shown only).
        let (v, s, l) = (&self.params.vehicle, &mut self.state, self.lag_body);
        s.pitch_deg += (v.pitch_deg_per_mps2 * k0.accel_mps2 - s.pitch_deg) * l;
        s.roll_deg += (v.roll_deg_per_mps2 * k0.a_lat_mps2 - s.roll_deg) * l;

        // Conservation: what the stores gained against the boundary flows, summed
        // independently of the updates.
        let d = &self.d;
        let stored = stored_energy(d, s);
        self.residuals = [
            (stored - e_before) - (bound[0] - fog.1),
            stored_water(d, s) - w_before - (bound[1] - fog.0),
            d.air.m_da_kg * (s.c_co2() - c_before) - bound[2],
        ];
        self.stored_j = stored;
        Ok(())
    }

    /// One sub-step of the integrator set, from state `x` (its evaluation `e1`, at the
    /// kinematics `ka`) toward the piece's end `remaining` seconds on (`kin(s)`: the
    /// kinematics `s` seconds on): the step and the size taken.
    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
    fn sub_step(
        &mut self,
        x: &[f64; NX],
        mass: &[f64; N_MAIN],
        e1: &Eval,
        ka: &Kinematics,
        kin: &impl Fn(f64) -> Kinematics,
        remaining: f64,
        tmp: &mut Eval,
    ) -> Result<(solver::Step, f64), String> {
        let r1 = Rhs::of(e1);
        Ok(match self.params.solver.integrator {
            Integrator::Ros2 => {
                // Land on the piece's end in equal steps near the suggested size.
                let suggest = self.solver.tau_next.min(remaining);
                let mut tau = remaining / (remaining / suggest).ceil().max(1.0);
                let step = loop {
                    let mut f = Stages {
                        p: &self.params,
                        d: &self.d,
                        st: &self.state,
                        memo: &self.solar_memo,
                        hc: &mut self.h_cache,
                        ka: *ka,
                        kb: kin(tau),
                        frozen: e1.controls,
                        dst: &mut *tmp,
                    };
                    match self.solver.try_step(x, mass, &r1, tau, &mut f) {
                        Ok(st) => break st,
                        Err(t) => tau = t.min(remaining),
                    }
                };
                (step, tau)
            }
            #[cfg(feature = "diffsol")]
            Integrator::DiffsolBdf | Integrator::DiffsolTrBdf2 | Integrator::DiffsolEsdirk34 => {
                let step = self.diffsol_piece(x, mass, e1, ka, &kin(remaining), remaining)?;
                (step, remaining)
            }
            Integrator::Rk4 => {
                let tau = remaining;
                let (km, kb) = (kin(0.5 * tau), kin(tau));
                let (p, d, st, memo) = (&self.params, &self.d, &self.state, &self.solar_memo);
                let hc = &mut self.h_cache;
                let mut f = |xx: &[f64; NX], k: &Kinematics| {
                    evaluate_with(p, d, st, memo, hc, xx, k, None, tmp);
                    Rhs::of(tmp)
                };
                let st = solver::rk4(x, mass, &r1, tau, &km, &kb, &mut f);
                self.solver.stats.steps += 1;
                (st, tau)
            }
        })
    }

    /// The state just stepped to, checked: a node not finite or beyond its bounds, or the
    /// cabin air beyond −100…250 °C, puts the state back to `x_start` and stops the run
    /// with an error naming the node and the time `t_s`.
    #[inline(always)]
    fn reject_out_of_bounds(&mut self, x_start: &[f64; NX], t_s: f64) -> Result<(), String> {
        let xv = self.state.x.to_vec();
        if let Some(i) = (0..NX).find(|&i| out_of_bounds(i, xv[i])) {
            let v = xv[i];
            let what = if v.is_finite() {
                format!("{v:.4e} out of physical range")
            } else {
                "not finite".to_string()
            };
            self.state.x = Vars::from_vec(x_start);
            return Err(format!(
                "solver: {} {what} at t = {:.3} s (the inputs give a state no car \
                 reaches; check the values set)",
                state::name(i),
                t_s
            ));
        }
        let t_air = self.state.t_cabin_c();
        let w = self.state.w_cabin();
        if !(-100.0..=250.0).contains(&t_air) || w.is_nan() || w < -1e-9 {
            self.state.x = Vars::from_vec(x_start);
            return Err(format!(
                "solver: cabin air at {t_air:.1} °C, humidity {w:.4} kg/kg, out of physical \
                 range at t = {:.3} s",
                t_s
            ));
        }
        // CO₂ is a trace gas in the model's air (its properties are dry air's and water's):
        // a sealed cabin whose occupants breathe for hours left it at 311 million ppm, 31,000 %
        // by volume, with exit 0 (userpass14 #15). A tenth of the air is far past that
        // assumption and past what people survive (NIOSH's IDLH: 40,000 ppm).
        let ppm = crate::physics::psychro::co2_ppm_from_ratio(self.state.c_co2());
        if ppm > MAX_CO2_PPM {
            self.state.x = Vars::from_vec(x_start);
            return Err(format!(
                "solver: cabin CO₂ at {ppm:.0} ppm, a tenth of the air, at t = {t_s:.3} s: beyond what the model holds (CO₂ a trace gas) and what people survive; the cabin barely exchanges its air (check ventilation.infiltration_min_kg_s, ventilation.leak_area_m2, hvac.recirc_fraction and the fan)"
            ));
        }
        Ok(())
    }
}

/// The most CO₂ the model holds, ppm (10 % of the air by volume).
const MAX_CO2_PPM: f64 = 100_000.0;

/// The evaluations of one ROS2 step: at its end (stage 2, kinematics `kb`) and near its
/// start for the Jacobian (kinematics `ka`, the controller's commands held at `frozen`).
struct Stages<'a> {
    p: &'a ModelParams,
    d: &'a Derived,
    st: &'a State,
    memo: &'a Option<(f64, Solar)>,
    hc: &'a mut HCache,
    ka: Kinematics,
    kb: Kinematics,
    frozen: (control::Commands, f64),
    dst: &'a mut Eval,
}

impl solver::Evaluate for Stages<'_> {
    #[inline(always)]
    fn at(&mut self, x: &[f64; NX], stage: solver::Stage) -> Rhs {
        let (k, fz) = match stage {
            solver::Stage::End => (&self.kb, None),
            solver::Stage::Jacobian => (&self.ka, Some(self.frozen)),
        };
        evaluate_with(
            self.p, self.d, self.st, self.memo, self.hc, x, k, fz, self.dst,
        );
        Rhs::of(self.dst)
    }
}

/// One evaluation at continuous state `x` with the model's discrete parts `st` (gear,
/// attitude), its sun `memo` and convection memo `hc`, into `dst`.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn evaluate_with(
    p: &ModelParams,
    d: &Derived,
    st: &State,
    memo: &Option<(f64, Solar)>,
    hc: &mut HCache,
    x: &[f64; NX],
    k: &Kinematics,
    frozen: Option<(control::Commands, f64)>,
    dst: &mut Eval,
) {
    let Some((_, sol)) = memo else {
        unreachable!("refresh_solar fills the memo")
    };
    let v = d.conv.air_speed_mps(k.speed_mps, k.yaw_rad);
    let h_forced = hc.get(&d.conv, v);
    let inputs = Inputs {
        p,
        d,
        k,
        ideal: p.control.mode == ControlMode::Ideal,
        sol,
        h_forced,
        v_air_mps: v,
        gear: st.gear,
        attitude_deg: (st.pitch_deg, st.roll_deg),
        frozen,
    };
    // The evaluation reads the continuous state by name (the one mapping), the discrete
    // parts from `inputs`.
    eval(&inputs, &Vars::from_vec(x), dst);
}
