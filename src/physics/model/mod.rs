//! The coupled cabin model: state, per-run constants, and the fixed-step `step`.
//!
//! Every flux is evaluated from a state and applied to every store it leaves and enters, so
//! energy, water and CO₂ close to round-off each step (Heun's method averages two such
//! evaluations); the residuals are computed against independently summed boundary flows.

mod flux;
mod memo;

use super::control::{self, Commands, ControlMode, Pi};
use super::hvac::Air;
use super::psychro::{self, cp_moist, enthalpy_j_kg, t_from_h};
use super::sun::{SunDay, SunState};
use super::surface::{FACINGS, N_SURF, SurfaceConst};
use super::vehicle::Powertrain;
use crate::config::{Config, Integrator};
pub use flux::Applied;
use flux::{Eval, eval, irradiance};
use memo::{HCache, Irradiance, SunKey, SunView};

/// What the drive cycle and route give the model at one instant.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Kinematics {
    /// Simulated time since the start, s.
    pub t_s: f64,
    pub speed_mps: f64,
    pub accel_mps2: f64,
    /// Lateral acceleration, positive toward the left, m/s².
    pub a_lat_mps2: f64,
    /// Road grade (rise over run).
    pub grade: f64,
    /// Yaw of the vehicle, radians counter-clockwise from east.
    pub yaw_rad: f64,
}

/// The model's state.
#[derive(Debug, Clone, PartialEq)]
pub struct State {
    /// Cabin air enthalpy, J per kg dry air; humidity ratio, kg/kg; CO₂ mass ratio, kg/kg.
    pub h_cabin_j_kg: f64,
    pub w_cabin: f64,
    pub c_co2: f64,
    pub t_mass_c: f64,
    pub t_surf_c: [f64; N_SURF],
    /// The parts of each surface temperature driven by direct, diffuse and reflected sun, K.
    pub t_sol_k: [[f64; 3]; N_SURF],
    /// Actuator positions after their lags.
    pub fan_kg_s: f64,
    pub recirc_frac: f64,
    pub blend: f64,
    pub t_coolant_c: f64,
    pub gear: usize,
    pub pitch_deg: f64,
    pub roll_deg: f64,
    pub pi: Pi,
    /// The sun, refreshed once per simulated second (it moves 0.004° a second).
    sun: SunState,
    sun_t_s: f64,
}

/// Everything one step computed: loads, flows, powers. Signed: positive heats the cabin.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct StepOut {
    /// The state the fluxes were evaluated at (the start of the step).
    pub t_cabin_c: f64,
    pub w_cabin: f64,
    pub c_co2: f64,
    pub t_mass_c: f64,
    pub t_surf_c: [f64; N_SURF],
    pub t_coolant_c: f64,
    pub gear: usize,
    pub pitch_deg: f64,
    pub roll_deg: f64,
    pub t_amb_c: f64,
    pub h_out_w_m2k: f64,
    pub q_met_w: f64,
    pub q_dir_w: f64,
    pub q_dif_w: f64,
    pub q_ref_w: f64,
    pub q_amb_w: f64,
    pub q_exh_w: f64,
    pub q_eng_w: f64,
    pub q_ven_w: f64,
    pub q_ven_sens_w: f64,
    pub q_hvac_w: f64,
    /// Fresh-air part of `q_hvac_w`: (1 − r) ṁ (h_amb − h_cabin).
    pub q_hvac_fresh_w: f64,
    pub q_tot_w: f64,
    pub vent: Air,
    pub evap_out: Air,
    pub fan_kg_s: f64,
    pub recirc_frac: f64,
    pub blend: f64,
    pub ac: bool,
    pub infiltration_kg_s: f64,
    pub q_evap_w: f64,
    pub condensate_kg_s: f64,
    pub q_heater_w: f64,
    pub p_compressor_w: f64,
    pub p_blower_w: f64,
    /// Electrical heater power (EV), W; 0 for a coolant heater core.
    pub p_heater_w: f64,
    /// HVAC fuel (ICE), kg/s, or HVAC battery power (EV), W.
    pub fuel_hvac_kg_s: f64,
    pub p_hvac_battery_w: f64,
    pub p_wheel_w: f64,
    pub p_drive_battery_w: f64,
    pub rpm: f64,
    pub wheel_loads_n: [f64; 4],
    /// Stored energy, water and CO₂ after the step (for the run's relative residuals).
    pub stored_energy_j: f64,
}

/// Constants derived from the config; rebuilt when a live setting changes.
#[derive(Debug, Clone)]
pub(super) struct Derived {
    pub(super) p_pa: f64,
    pub(super) amb: Air,
    pub(super) c_amb: f64,

    pub(super) m_da_kg: f64,
    pub(super) c_mass_j_k: f64,
    pub(super) ha_mass_w_k: f64,
    pub(super) surf: [SurfaceConst; N_SURF],
    pub(super) q_met_w: f64,
    pub(super) moisture_kg_s: f64,
    pub(super) co2_kg_s: f64,
    pub(super) w_sat_evap: f64,
    pub(super) h_sat_evap: f64,
    pub(super) cop: f64,
    pub(super) ev_cop: f64,
    pub(super) sun_day: SunDay,
    pub(super) tc_ideal_s: f64,
    /// Inside conductance of each surface, W/K, and the inverse of its heat capacity.
    pub(super) g_in: [f64; N_SURF],
    pub(super) inv_c: [f64; N_SURF],
    pub(super) pr3: f64,
    pub(super) leak_per_mps: f64,
}

/// The model: parameters, derived constants and state.
#[derive(Debug, Clone)]
pub struct Model {
    pub cfg: Config,
    d: Derived,
    pub state: State,
    /// The flows at the state the last step started from (what a consumer shows).
    pub out: StepOut,
    /// The flows the last step applied (what totals integrate), with its residuals.
    pub applied: Applied,
    /// This step's and (AB2) the last step's evaluations; `cur` is where the next goes.
    evals: [Eval; 2],
    cur: usize,
    have_prev: bool,
    prev_dt: f64,
    /// Lag factors for the current dt: blower, blend, flap, body.
    lag_dt: f64,
    lag: [f64; 4],
    h_cache: HCache,
    /// Surface irradiance for the last (sun, heading): on a straight road it changes once a
    /// simulated second.
    irr_memo: Option<(SunKey, Irradiance)>,
}

fn derive(cfg: &Config, m_da_kg: f64, t0_cabin_c: f64) -> Derived {
    let p_pa = cfg.ambient.p_pa;
    let w_amb = psychro::w_from_rh(cfg.ambient.t_c, cfg.ambient.rh, p_pa);
    let s = cfg.surfaces.as_array();
    let surf = std::array::from_fn(|i| SurfaceConst::new(s[i], FACINGS[i]));
    let w_sat_evap = psychro::w_sat(cfg.hvac.t_evap_c, p_pa);
    Derived {
        p_pa,
        amb: Air::from_tw(cfg.ambient.t_c, w_amb),
        c_amb: psychro::co2_ratio_from_ppm(cfg.ambient.co2_ppm),

        m_da_kg,
        c_mass_j_k: cfg.cabin.interior_mass_kg * cfg.cabin.interior_cp_j_kgk,
        ha_mass_w_k: cfg.cabin.h_in_w_m2k * cfg.cabin.interior_area_m2,
        surf,
        q_met_w: cfg.occupants.q_met_w(),
        moisture_kg_s: cfg.occupants.moisture_kg_s(),
        co2_kg_s: cfg.occupants.co2_kg_s(),
        w_sat_evap,
        h_sat_evap: enthalpy_j_kg(cfg.hvac.t_evap_c, w_sat_evap),
        cop: cfg.hvac.cop(cfg.ambient.t_c),
        ev_cop: cfg.ev.cop(cfg.ambient.t_c),
        sun_day: cfg.sun.day(),
        g_in: std::array::from_fn(|i| {
            surf[i].area_m2 / (surf[i].r_half + 1.0 / cfg.cabin.h_in_w_m2k)
        }),
        inv_c: std::array::from_fn(|i| 1.0 / surf[i].c_j_k),
        pr3: cfg.convection.prandtl.cbrt(),
        leak_per_mps: cfg.ventilation.leak_coefficient(psychro::density_kg_m3(
            cfg.ambient.t_c,
            w_amb,
            p_pa,
        )),
        tc_ideal_s: control::pulldown_tc_s(
            cfg.control.pulldown_s,
            t0_cabin_c,
            cfg.control.setpoint_c,
        ),
    }
}

fn stored_energy(d: &Derived, s: &State) -> f64 {
    let mut e = d.m_da_kg * s.h_cabin_j_kg + d.c_mass_j_k * s.t_mass_c;
    for i in 0..N_SURF {
        e += d.surf[i].c_j_k * s.t_surf_c[i];
    }
    e
}

fn lag_factor(dt: f64, tau: f64) -> f64 {
    if tau <= 0.0 {
        1.0
    } else {
        1.0 - (-dt / tau).exp()
    }
}

impl Model {
    /// A model at its initial state: cabin, surfaces and interior at `cabin.t_init_c` (or the
    /// ambient), humidity and CO₂ of the ambient, actuators at their settings, coolant cold.
    pub fn new(cfg: Config) -> Self {
        let t0 = cfg.cabin.t_init_c.unwrap_or(cfg.ambient.t_c);
        let p_pa = cfg.ambient.p_pa;
        let w0 = psychro::w_from_rh(cfg.ambient.t_c, cfg.ambient.rh, p_pa);
        let m_da = psychro::dry_air_mass_kg(cfg.cabin.volume_m3, t0, w0, p_pa);
        let d = derive(&cfg, m_da, t0);
        let state = State {
            h_cabin_j_kg: enthalpy_j_kg(t0, w0),
            w_cabin: w0,
            c_co2: d.c_amb,
            t_mass_c: t0,
            t_surf_c: [t0; N_SURF],
            t_sol_k: [[0.0; 3]; N_SURF],
            fan_kg_s: 0.0,
            recirc_frac: 0.0,
            blend: 0.0,
            t_coolant_c: match cfg.vehicle.powertrain {
                Powertrain::Ice => cfg.engine.t_coolant_init_c.unwrap_or(cfg.ambient.t_c),
                Powertrain::Ev => cfg.ev.t_supply_c,
            },
            gear: 0,
            pitch_deg: 0.0,
            roll_deg: 0.0,
            pi: Pi::default(),
            sun: SunState::default(),
            sun_t_s: f64::NEG_INFINITY,
        };
        let mut m = Model {
            cfg,
            d,
            state,
            out: StepOut::default(),
            applied: Applied::default(),
            evals: [Eval::default(), Eval::default()],
            cur: 0,
            have_prev: false,
            prev_dt: 0.0,
            lag_dt: f64::NAN,
            lag: [1.0; 4],
            h_cache: HCache::new(),
            irr_memo: None,
        };
        // Actuators start where the controls are (the engine was not just switched on).
        let c = m.commands(0.0);
        m.state.fan_kg_s = c.fan_kg_s;
        m.state.blend = c.blend;
        m.state.recirc_frac = if c.recirc {
            m.cfg.hvac.recirc_fraction
        } else {
            0.0
        };
        m.state.pi = Pi::default();
        m.out.stored_energy_j = m.stored_energy_j();
        m
    }

    /// Re-derive constants after `cfg` changed between steps (a live setting).
    pub fn refresh(&mut self) {
        let t0 = self.cfg.cabin.t_init_c.unwrap_or(self.cfg.ambient.t_c);
        self.d = derive(&self.cfg, self.d.m_da_kg, t0);
        self.state.sun_t_s = f64::NEG_INFINITY;
        self.h_cache = HCache::new();
        self.irr_memo = None;
        self.have_prev = false;
    }

    pub fn t_cabin_c(&self) -> f64 {
        t_from_h(self.state.h_cabin_j_kg, self.state.w_cabin)
    }
    pub fn p_pa(&self) -> f64 {
        self.d.p_pa
    }
    pub fn ambient(&self) -> Air {
        self.d.amb
    }
    pub fn cabin_dry_air_kg(&self) -> f64 {
        self.d.m_da_kg
    }
    pub fn co2_ppm(&self) -> f64 {
        psychro::co2_ppm_from_ratio(self.state.c_co2)
    }
    /// Heat capacity the ideal controller pulls down: cabin air plus interior mass, J/K.
    pub fn cabin_capacity_j_k(&self) -> f64 {
        self.d.m_da_kg * cp_moist(self.state.w_cabin) + self.d.c_mass_j_k
    }

    /// Energy stored in cabin air, interior mass and body surfaces, J (0 °C, dry-air datum).
    pub fn stored_energy_j(&self) -> f64 {
        stored_energy(&self.d, &self.state)
    }

    /// Loop commands for this step from the controller (manual settings, or auto PI).
    fn commands(&mut self, dt: f64) -> Commands {
        let h = &self.cfg.hvac;
        match self.cfg.control.mode {
            ControlMode::Manual | ControlMode::Ideal => Commands {
                fan_kg_s: h.fan_kg_s,
                blend: h.heat,
                ac: h.ac,
                recirc: h.recirc,
            },
            ControlMode::Auto => {
                let t_c = self.t_cabin_c();
                let demand = self.state.pi.demand(&self.cfg.control, t_c, dt);
                control::auto_commands(&self.cfg.control, demand, self.d.amb.t_c, h.recirc)
            }
        }
    }

    /// Advance the state by `dt` seconds from kinematics `k0` (start of the step) to `k1`
    /// (its end): Heun's method (explicit trapezoid) on every flux. Both stages' fluxes are
    /// conservative, so their average is too; controller, gear and actuator lags are
    /// sampled once per step.
    pub fn step(&mut self, dt: f64, k0: &Kinematics, k1: &Kinematics) -> &StepOut {
        if dt != self.lag_dt {
            let h = &self.cfg.hvac;
            self.lag = [
                lag_factor(dt, h.blower_tau_s),
                lag_factor(dt, h.blend_tau_s),
                lag_factor(dt, h.flap_tau_s),
                lag_factor(dt, self.cfg.vehicle.body_tau_s),
            ];
            self.lag_dt = dt;
        }
        let cmd = self.commands(dt);
        let ideal = self.cfg.control.mode == ControlMode::Ideal;
        let e_before = self.out.stored_energy_j;
        // The sun moves 0.004° a second: refresh it once per simulated second.
        let s = &mut self.state;
        if k0.t_s - s.sun_t_s >= 1.0 || k0.t_s < s.sun_t_s {
            s.sun = self.d.sun_day.at_run_time(k0.t_s);
            s.sun_t_s = k0.t_s;
        }
        s.gear = self.cfg.vehicle.shift(s.gear, k0.speed_mps);
        let (sun, gear) = (s.sun, s.gear);
        // Sun on the surfaces, held over the step (at its start's heading).
        let key = (sun.azimuth_rad, sun.altitude_rad, k0.yaw_rad);
        let irr = match self.irr_memo {
            Some((k, irr)) if k == key => irr,
            _ => {
                let v0 = SunView::new(&sun, k0.yaw_rad);
                let irr = irradiance(&self.d, self.cfg.sun.ground_reflectance, &v0);
                self.irr_memo = Some((key, irr));
                irr
            }
        };
        // The state the step starts from, as consumers see it.
        let pre = Pre::of(&self.state);
        let d = &self.d;
        let cfg = &self.cfg;
        let h0 = self.h_cache.get(cfg, d.pr3, k0.speed_mps);
        let h1 = self.h_cache.get(cfg, d.pr3, k1.speed_mps);
        let cur = self.cur;
        eval(
            cfg,
            d,
            &self.state,
            k0,
            &cmd,
            ideal,
            &irr,
            gear,
            h0,
            &mut self.evals[cur],
        );
        // The fluxes applied this step: a weighted sum of conservative evaluations, so the
        // residuals stay at round-off whatever the weights.
        let (bound, throughput) = match cfg.sim.integrator {
            Integrator::Heun => {
                let e1 = &self.evals[cur];
                let mut pred = self.state.clone();
                e1.rates.apply(&mut pred, dt);
                let mut e2 = Eval::default();
                eval(cfg, d, &pred, k1, &cmd, ideal, &irr, gear, h1, &mut e2);
                e1.rates.apply(&mut self.state, 0.5 * dt);
                e2.rates.apply(&mut self.state, 0.5 * dt);
                self.applied.set(&e1.out, 0.5);
                self.applied.add(&e2.out, 0.5);
                self.have_prev = false;
                (
                    std::array::from_fn(|i| 0.5 * (e1.boundary[i] + e2.boundary[i]) * dt),
                    0.5 * (e1.throughput_w + e2.throughput_w) * dt,
                )
            }
            Integrator::Ab2 => {
                // Adams–Bashforth 2 on the last step's fluxes; Euler on the first step, after
                // a setting changed, and when dt changed.
                let (e1, e0) = if cur == 0 {
                    let (x, y) = self.evals.split_at_mut(1);
                    (&x[0], &y[0])
                } else {
                    let (x, y) = self.evals.split_at_mut(1);
                    (&y[0], &x[0])
                };
                let use_prev = self.have_prev && self.prev_dt == dt;
                self.have_prev = true;
                self.prev_dt = dt;
                self.cur ^= 1;
                if use_prev {
                    e1.rates.apply(&mut self.state, 1.5 * dt);
                    e0.rates.apply(&mut self.state, -0.5 * dt);
                    self.applied.set(&e1.out, 1.5);
                    self.applied.add(&e0.out, -0.5);
                    (
                        std::array::from_fn(|i| (1.5 * e1.boundary[i] - 0.5 * e0.boundary[i]) * dt),
                        (1.5 * e1.throughput_w - 0.5 * e0.throughput_w).abs() * dt,
                    )
                } else {
                    e1.rates.apply(&mut self.state, dt);
                    self.applied.set(&e1.out, 1.0);
                    (e1.boundary.map(|x| x * dt), e1.throughput_w * dt)
                }
            }
        };
        let s = &mut self.state;

        // Actuators and body attitude follow their targets.
        let [lb, lbl, lf, lbody] = self.lag;
        s.fan_kg_s += (cmd.fan_kg_s - s.fan_kg_s) * lb;
        s.blend += (cmd.blend - s.blend) * lbl;
        let r_target = if cmd.recirc {
            cfg.hvac.recirc_fraction
        } else {
            0.0
        };
        s.recirc_frac += (r_target - s.recirc_frac) * lf;
        let v = &cfg.vehicle;
        s.pitch_deg += (v.pitch_deg_per_mps2 * k0.accel_mps2 - s.pitch_deg) * lbody;
        s.roll_deg += (v.roll_deg_per_mps2 * k0.a_lat_mps2 - s.roll_deg) * lbody;

        // Conservation: what the stores gained against the boundary flows, summed
        // independently of the updates.
        let stored = stored_energy(d, s);
        let m_da = d.m_da_kg;
        let wheels = cfg.vehicle.wheel_loads_n(k0.accel_mps2, k0.a_lat_mps2);
        let o = &mut self.evals[cur].out;
        pre.write(o, gear);
        o.wheel_loads_n = wheels;
        o.stored_energy_j = stored;
        self.out.clone_from(o);
        let a = &mut self.applied;
        a.t_cabin_c = pre.t_cabin_c;
        a.residual_energy_j = (stored - e_before) - bound[0];
        a.residual_water_kg = m_da * (s.w_cabin - pre.w_cabin) - bound[1];
        a.residual_co2_kg = m_da * (s.c_co2 - pre.c_co2) - bound[2];
        a.throughput_energy_j = throughput;
        &self.out
    }
}

/// What consumers see of the state a step starts from.
#[derive(Debug, Clone, Copy)]
struct Pre {
    t_cabin_c: f64,
    w_cabin: f64,
    c_co2: f64,
    t_mass_c: f64,
    t_surf_c: [f64; N_SURF],
    t_coolant_c: f64,
    pitch_deg: f64,
    roll_deg: f64,
    fan_kg_s: f64,
    recirc_frac: f64,
    blend: f64,
}

impl Pre {
    fn of(s: &State) -> Pre {
        Pre {
            t_cabin_c: t_from_h(s.h_cabin_j_kg, s.w_cabin),
            w_cabin: s.w_cabin,
            c_co2: s.c_co2,
            t_mass_c: s.t_mass_c,
            t_surf_c: s.t_surf_c,
            t_coolant_c: s.t_coolant_c,
            pitch_deg: s.pitch_deg,
            roll_deg: s.roll_deg,
            fan_kg_s: s.fan_kg_s,
            recirc_frac: s.recirc_frac,
            blend: s.blend,
        }
    }

    fn write(&self, o: &mut StepOut, gear: usize) {
        o.t_cabin_c = self.t_cabin_c;
        o.w_cabin = self.w_cabin;
        o.c_co2 = self.c_co2;
        o.t_mass_c = self.t_mass_c;
        o.t_surf_c = self.t_surf_c;
        o.t_coolant_c = self.t_coolant_c;
        o.gear = gear;
        o.pitch_deg = self.pitch_deg;
        o.roll_deg = self.roll_deg;
        o.fan_kg_s = self.fan_kg_s;
        o.recirc_frac = self.recirc_frac;
        o.blend = self.blend;
    }
}
