//! The coupled cabin model: state, per-run constants, and the fixed-step `step`.
//!
//! Every flux is evaluated from a state and applied to every store it leaves and enters, so
//! energy, water and CO₂ close to round-off each step (Heun's method averages two such
//! evaluations); the residuals are computed against independently summed boundary flows.

use super::control::{self, Commands, ControlMode, Pi};
use super::economy;
use super::hvac::{self, Air};
use super::powertrain::{t_engine_c, t_exhaust_c};
use super::psychro::{self, cp_moist, enthalpy_j_kg, h_liquid_j_kg, t_from_h};
use super::sun::{SunDay, SunState};
use super::surface::{FACINGS, Facing, N_SURF, SurfaceConst};
use super::vehicle::Powertrain;
use crate::config::{Config, Integrator};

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
    /// This step's conservation residuals: J, kg water, kg CO₂.
    pub residual_energy_j: f64,
    pub residual_water_kg: f64,
    pub residual_co2_kg: f64,
    /// Stored energy, water and CO₂ after the step (for the run's relative residuals).
    pub stored_energy_j: f64,
    pub throughput_energy_j: f64,
}

/// Constants derived from the config; rebuilt when a live setting changes.
#[derive(Debug, Clone)]
struct Derived {
    p_pa: f64,
    amb: Air,
    c_amb: f64,

    m_da_kg: f64,
    c_mass_j_k: f64,
    ha_mass_w_k: f64,
    surf: [SurfaceConst; N_SURF],
    q_met_w: f64,
    moisture_kg_s: f64,
    co2_kg_s: f64,
    w_sat_evap: f64,
    h_sat_evap: f64,
    cop: f64,
    ev_cop: f64,
    sun_day: SunDay,
    tc_ideal_s: f64,
    /// Inside conductance of each surface, W/K, and the inverse of its heat capacity.
    g_in: [f64; N_SURF],
    inv_c: [f64; N_SURF],
    pr3: f64,
    leak_per_mps: f64,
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
    pub applied: StepOut,
    /// This step's and (AB2) the last step's evaluations; `cur` is where the next goes.
    evals: [Eval; 2],
    cur: usize,
    have_prev: bool,
    prev_dt: f64,
    /// Lag factors for the current dt: blower, blend, flap, body.
    lag_dt: f64,
    lag: [f64; 4],
    h_cache: HCache,
    sun_memo: [(SunKey, SunView); 2],
    sun_memo_next: usize,
    /// Surface irradiance for the last (sun, heading): on a straight road it changes once a
    /// simulated second.
    irr_memo: Option<(SunKey, Irradiance)>,
}

/// Direct, diffuse and reflected sun on each surface, W (its area included). Surface
/// bearings follow the vehicle's yaw.
fn irradiance(d: &Derived, rho_g: f64, view: &SunView) -> [[f64; 3]; N_SURF] {
    let SunView {
        sun,
        lit,
        sin_b,
        cos_b,
        sin_da,
        cos_da,
    } = *view;
    let mut out = [[0.0; 3]; N_SURF];
    if !lit {
        return out;
    }
    for (o, sc) in out.iter_mut().zip(&d.surf) {
        let irr = |cos_daz: f64| {
            sun.on_surface_fast(sin_b, cos_b, sc.cos_tilt, sc.sin_tilt, cos_daz, rho_g)
        };
        let e = match sc.facing {
            Facing::Front | Facing::Level => irr(cos_da),
            Facing::Rear => irr(-cos_da),
            Facing::Sides => {
                let (l, r) = (irr(-sin_da), irr(sin_da));
                super::sun::SurfaceIrradiance {
                    direct: 0.5 * (l.direct + r.direct),
                    diffuse: 0.5 * (l.diffuse + r.diffuse),
                    reflected: 0.5 * (l.reflected + r.reflected),
                }
            }
        };
        *o = [
            e.direct * sc.area_m2,
            e.diffuse * sc.area_m2,
            e.reflected * sc.area_m2,
        ];
    }
    out
}

/// Sun azimuth, altitude and vehicle yaw: what surface irradiance depends on.
type SunKey = (f64, f64, f64);
/// Direct, diffuse and reflected sun on each surface, W.
type Irradiance = [[f64; 3]; N_SURF];

/// The sun as one stage sees it: altitude and relative-azimuth sines and cosines.
#[derive(Debug, Clone, Copy, Default)]
struct SunView {
    sun: SunState,
    lit: bool,
    sin_b: f64,
    cos_b: f64,
    sin_da: f64,
    cos_da: f64,
}

/// The last two outside-convection evaluations: a step's end speed is the next one's start.
#[derive(Debug, Clone, Default)]
struct HCache {
    entries: [(f64, f64); 2],
    next: usize,
    model: Option<super::convection::ConvectionModel>,
}

impl HCache {
    fn get(&mut self, cfg: &Config, pr3: f64, speed_mps: f64) -> f64 {
        let v = speed_mps + cfg.convection.wind_mps;
        if self.model == Some(cfg.convection.model) {
            for (s, h) in self.entries {
                if s == v {
                    return h;
                }
            }
        } else {
            self.model = Some(cfg.convection.model);
            self.entries = [(f64::NAN, 0.0); 2];
        }
        let h = cfg.convection.h_out_pr3(v, pr3);
        self.entries[self.next] = (v, h);
        self.next ^= 1;
        h
    }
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
            applied: StepOut::default(),
            evals: [Eval::default(), Eval::default()],
            cur: 0,
            have_prev: false,
            prev_dt: 0.0,
            lag_dt: f64::NAN,
            lag: [1.0; 4],
            h_cache: HCache::default(),
            sun_memo: [((f64::NAN, 0.0, 0.0), SunView::default()); 2],
            sun_memo_next: 0,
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
        self.h_cache = HCache::default();
        self.sun_memo = [((f64::NAN, 0.0, 0.0), SunView::default()); 2];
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

    /// The sun relative to a vehicle at `yaw_rad`, memoising the trigonometry (the sun is
    /// refreshed once a second and on a straight road the yaw never changes).
    fn sun_view(&mut self, sun: &SunState, yaw_rad: f64) -> SunView {
        let lit = sun.e_b_w_m2 > 0.0 || sun.e_d_w_m2 > 0.0;
        if !lit {
            return SunView {
                sun: *sun,
                ..Default::default()
            };
        }
        let key = (sun.azimuth_rad, sun.altitude_rad, yaw_rad);
        if let Some(v) = self.sun_memo.iter().find(|(k, _)| *k == key).map(|e| e.1) {
            return v;
        }
        let (sin_b, cos_b) = sun.altitude_rad.sin_cos();
        let front_bearing = std::f64::consts::FRAC_PI_2 - yaw_rad;
        let (sin_da, cos_da) = (sun.azimuth_rad - front_bearing).sin_cos();
        let v = SunView {
            sun: *sun,
            lit,
            sin_b,
            cos_b,
            sin_da,
            cos_da,
        };
        self.sun_memo[self.sun_memo_next] = (key, v);
        self.sun_memo_next ^= 1;
        v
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
                let v0 = self.sun_view(&sun, k0.yaw_rad);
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
        self.evals[cur] = eval(cfg, d, &self.state, k0, &cmd, ideal, &irr, gear, h0);
        // The fluxes applied this step: a weighted sum of conservative evaluations, so the
        // residuals stay at round-off whatever the weights.
        let (bound, throughput) = match cfg.sim.integrator {
            Integrator::Heun => {
                let e1 = &self.evals[cur];
                let mut pred = self.state.clone();
                e1.rates.apply(&mut pred, dt);
                let e2 = eval(cfg, d, &pred, k1, &cmd, ideal, &irr, gear, h1);
                e1.rates.apply(&mut self.state, 0.5 * dt);
                e2.rates.apply(&mut self.state, 0.5 * dt);
                combine_into(&mut self.applied, &e1.out, &e2.out, 0.5, 0.5);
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
                    combine_into(&mut self.applied, &e1.out, &e0.out, 1.5, -0.5);
                    (
                        std::array::from_fn(|i| (1.5 * e1.boundary[i] - 0.5 * e0.boundary[i]) * dt),
                        (1.5 * e1.throughput_w - 0.5 * e0.throughput_w).abs() * dt,
                    )
                } else {
                    e1.rates.apply(&mut self.state, dt);
                    self.applied.clone_from(&e1.out);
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
        self.out.clone_from(&self.evals[cur].out);
        for o in [&mut self.out, &mut self.applied] {
            pre.write(o, gear);
            o.wheel_loads_n = wheels;
            o.stored_energy_j = stored;
        }
        let a = &mut self.applied;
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

/// Time derivatives of the continuous state.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
struct Rates {
    h_cabin: f64,
    w_cabin: f64,
    c_co2: f64,
    t_mass: f64,
    t_surf: [f64; N_SURF],
    t_sol: [[f64; 3]; N_SURF],
    t_coolant: f64,
}

impl Rates {
    fn apply(&self, s: &mut State, dt: f64) {
        s.h_cabin_j_kg += self.h_cabin * dt;
        s.w_cabin += self.w_cabin * dt;
        s.c_co2 += self.c_co2 * dt;
        s.t_mass_c += self.t_mass * dt;
        for (t, r) in s.t_surf_c.iter_mut().zip(self.t_surf) {
            *t += r * dt;
        }
        for (rises, rates) in s.t_sol_k.iter_mut().zip(self.t_sol) {
            for (t, r) in rises.iter_mut().zip(rates) {
                *t += r * dt;
            }
        }
        s.t_coolant_c += self.t_coolant * dt;
    }
}

/// One evaluation of every flux at a state.
#[derive(Debug, Clone, Default)]
struct Eval {
    rates: Rates,
    out: StepOut,
    /// Energy (W), water (kg/s) and CO₂ (kg/s) crossing the boundary of cabin + body.
    boundary: [f64; 3],
    throughput_w: f64,
}

/// Every flux at state `s` under kinematics `k`, with the step's discrete inputs held.
#[allow(clippy::too_many_arguments)]
fn eval(
    cfg: &Config,
    d: &Derived,
    s: &State,
    k: &Kinematics,
    cmd: &Commands,
    ideal: bool,
    irr: &[[f64; 3]; N_SURF],
    gear: usize,
    h_o: f64,
) -> Eval {
    let inv_h_o = 1.0 / h_o;
    let t_c = t_from_h(s.h_cabin_j_kg, s.w_cabin);
    let amb = d.amb;

    let air_speed = k.speed_mps + cfg.convection.wind_mps;

    // Solar heat through a surface is told apart from ambient heat by superposition: the
    // node equation is linear, so the node's temperature is the sum of a part driven by
    // each sun component (starting at 0) and the rest. What each part pushes into the
    // cabin is that load; the ambient load is what the rest pushes.
    let (mut q_sol, mut q_in_sum, mut q_out_sum) = ([0.0; 3], 0.0, 0.0);
    let (mut abs_sum, mut trans_sum) = (0.0, 0.0);
    let mut rate_surf = [0.0; N_SURF];
    let mut rate_sol = [[0.0; 3]; N_SURF];
    for (i, sc) in d.surf.iter().enumerate() {
        let irr_w = irr[i];
        let g_out = sc.area_m2 / (inv_h_o + sc.r_half);
        let g_in = d.g_in[i];
        let t_s = s.t_surf_c[i];
        let q_out = g_out * (amb.t_c - t_s);
        let q_in = g_in * (t_s - t_c);
        let mut absorbed = 0.0;
        for c in 0..3 {
            let a = sc.absorptivity * irr_w[c];
            let tr = sc.transmissivity * irr_w[c];
            let rise = s.t_sol_k[i][c];
            q_sol[c] += tr + g_in * rise;
            rate_sol[i][c] = (a - (g_out + g_in) * rise) * d.inv_c[i];
            absorbed += a;
            trans_sum += tr;
        }
        q_in_sum += q_in;
        q_out_sum += q_out;
        abs_sum += absorbed;
        rate_surf[i] = (q_out + absorbed - q_in) * d.inv_c[i];
    }
    let [q_dir, q_dif, q_ref] = q_sol;
    // What the surfaces push in minus their solar parts (transmitted sun goes to the mass).
    let q_amb = q_in_sum - (q_dir + q_dif + q_ref - trans_sum);
    let q_mass_to_air = d.ha_mass_w_k * (s.t_mass_c - t_c);

    // Powertrain heat through firewall and tunnel.
    let rpm = cfg.vehicle.rpm(gear, k.speed_mps);
    let (q_exh, q_eng) = match cfg.vehicle.powertrain {
        Powertrain::Ice => (
            cfg.engine.exhaust_area_m2 * cfg.engine.exhaust_u_w_m2k * (t_exhaust_c(rpm) - t_c),
            cfg.engine.engine_area_m2 * cfg.engine.engine_u_w_m2k * (t_engine_c(rpm) - t_c),
        ),
        Powertrain::Ev => (0.0, 0.0),
    };

    // Leakage.
    let m_inf = (d.leak_per_mps * air_speed.abs()).max(cfg.ventilation.infiltration_min_kg_s);
    let q_ven = m_inf * (amb.h_j_kg - s.h_cabin_j_kg);
    let q_ven_sens = m_inf * cp_moist(s.w_cabin) * (amb.t_c - t_c);

    // The loop.
    let cabin_air = Air {
        t_c,
        w: s.w_cabin,
        h_j_kg: s.h_cabin_j_kg,
    };
    let m = s.fan_kg_s;
    let r = s.recirc_frac;
    let p_blower = cfg.hvac.blower_power_w(m);
    let (mut q_evap, mut cond, mut q_heater) = (0.0, 0.0, 0.0);
    let mut ac_on = cmd.ac;
    // What reaches the evaporator: the intake mix, warmed by the blower motor.
    let blown = if m > 0.0 {
        let mix = cabin_air.mix(amb, 1.0 - r);
        Air::from_hw(mix.h_j_kg + p_blower / m, mix.w)
    } else {
        cabin_air
    };
    let mut evap_out = blown;
    let mut q_ideal = 0.0;
    if ideal {
        // The thesis's ideal AC: a sensible source in the supply duct sized so the cabin
        // follows the pull-down; the air passes the box otherwise unconditioned. Latent
        // gains change the enthalpy, not the temperature, so they leave "other loads".
        let supply = m * (blown.h_j_kg - s.h_cabin_j_kg);
        let dw_rate = m * (blown.w - s.w_cabin) + m_inf * (amb.w - s.w_cabin) + d.moisture_kg_s;
        let latent = dw_rate * psychro::h_vapour_j_kg(t_c);
        let others =
            d.q_met_w + q_dir + q_dif + q_ref + q_amb + q_exh + q_eng + q_ven + supply - latent;
        q_ideal = control::ideal_q_w(
            others,
            d.m_da_kg * cp_moist(s.w_cabin) + d.c_mass_j_k,
            t_c,
            cfg.control.setpoint_c,
            d.tc_ideal_s,
        )
        .clamp(-cfg.hvac.evap_q_max_w, cfg.control.ideal_heat_max_w);
        q_evap = (-q_ideal).max(0.0);
        q_heater = q_ideal.max(0.0);
        ac_on = q_ideal < 0.0;
    } else if m > 0.0 {
        if cmd.ac {
            let ev = hvac::evaporator(
                m,
                blown,
                cfg.hvac.evap_ua_w_k,
                cfg.hvac.t_evap_c,
                d.w_sat_evap,
                d.h_sat_evap,
                cfg.hvac.evap_q_max_w,
            );
            evap_out = ev.out;
            q_evap = ev.q_w;
            cond = ev.condensate_kg_s;
        }
        let (t_hot, q_hot_max) = match cfg.vehicle.powertrain {
            Powertrain::Ice => (s.t_coolant_c, f64::INFINITY),
            Powertrain::Ev => (cfg.ev.t_supply_c, cfg.ev.heater_q_max_w),
        };
        q_heater = hvac::heater_core_q(
            s.blend * m,
            evap_out,
            cfg.hvac.heater_ua_w_k,
            t_hot,
            cfg.hvac.coolant_c_w_k,
            q_hot_max,
        );
    }
    // Heater (or the ideal source) then mixing behind the blend door, by enthalpy.
    let (vent, q_hvac) = if m > 0.0 {
        let v = Air::from_hw(
            evap_out.h_j_kg + (q_heater + q_ideal.min(0.0)) / m,
            evap_out.w,
        );
        (v, m * (v.h_j_kg - s.h_cabin_j_kg))
    } else {
        (cabin_air, q_ideal)
    };
    let c_vent = s.c_co2 + (1.0 - r) * (d.c_amb - s.c_co2);
    let m_fresh = (1.0 - r) * m;
    let q_hvac_fresh = m_fresh * (amb.h_j_kg - s.h_cabin_j_kg);

    let q_tot = d.q_met_w + q_dir + q_dif + q_ref + q_amb + q_exh + q_eng + q_ven + q_hvac;

    // Economy.
    let p_comp = if q_evap > 0.0 { q_evap / d.cop } else { 0.0 };
    let p_wheel = cfg.vehicle.road_load_n(k.speed_mps, k.accel_mps2, k.grade) * k.speed_mps;
    let (fuel, p_heater_elec, p_hvac_bat, p_drive_bat) = match cfg.vehicle.powertrain {
        Powertrain::Ice => (
            economy::fuel_kg_s(&cfg.engine, p_comp, p_blower),
            0.0,
            0.0,
            0.0,
        ),
        Powertrain::Ev => {
            let ph = q_heater / d.ev_cop;
            let drive = economy::battery_drive_w(
                p_wheel,
                cfg.vehicle.drivetrain_eff,
                cfg.vehicle.regen_eff,
            ) + cfg.vehicle.ev_aux_w;
            (0.0, ph, p_comp + p_blower + ph, drive)
        }
    };

    // Rates of the cabin air, humidity, CO₂, interior, body and coolant.
    let m_da = d.m_da_kg;
    let q_air = q_hvac + q_ven + q_in_sum + q_mass_to_air + d.q_met_w + q_exh + q_eng;
    let dw_rate = m * (vent.w - s.w_cabin) + m_inf * (amb.w - s.w_cabin) + d.moisture_kg_s;
    let dc_rate = m * (c_vent - s.c_co2) + m_inf * (d.c_amb - s.c_co2) + d.co2_kg_s;
    let t_coolant = if cfg.vehicle.powertrain == Powertrain::Ice {
        // Warm-up: waste heat in, heater core and radiator out.
        let e = &cfg.engine;
        let p_shaft =
            p_wheel.max(0.0) / cfg.vehicle.drivetrain_eff + p_comp + p_blower / e.alternator_eff;
        let q_waste = e.coolant_fraction * (e.idle_fuel_w + p_shaft / e.eta_marginal);
        let q_rad = e.radiator_w_k * (s.t_coolant_c - e.thermostat_c).max(0.0);
        (q_waste - q_heater - q_rad) / e.coolant_capacity_j_k
    } else {
        0.0
    };
    let rates = Rates {
        h_cabin: q_air / m_da,
        w_cabin: dw_rate / m_da,
        c_co2: dc_rate / m_da,
        t_mass: (trans_sum - q_mass_to_air) / d.c_mass_j_k,
        t_surf: rate_surf,
        t_sol: rate_sol,
        t_coolant,
    };

    // Boundary flows of cabin air, interior and body, summed on their own.
    let h_cond = h_liquid_j_kg(cfg.hvac.t_evap_c);
    let m_out = m_fresh + m_inf; // dry air leaving = fresh air entering
    let loop_boundary = m_fresh * amb.h_j_kg - m_fresh * cabin_air.h_j_kg + p_blower + q_heater
        - q_evap
        - cond * h_cond;
    let boundary = q_out_sum + abs_sum + trans_sum + d.q_met_w + q_exh + q_eng + m_inf * amb.h_j_kg
        - m_inf * cabin_air.h_j_kg
        + loop_boundary;
    let water_boundary = m_out * amb.w - m_out * s.w_cabin + d.moisture_kg_s - cond;
    let co2_boundary = m_out * d.c_amb - m_out * s.c_co2 + d.co2_kg_s;

    let out = StepOut {
        t_amb_c: amb.t_c,
        h_out_w_m2k: h_o,
        q_met_w: d.q_met_w,
        q_dir_w: q_dir,
        q_dif_w: q_dif,
        q_ref_w: q_ref,
        q_amb_w: q_amb,
        q_exh_w: q_exh,
        q_eng_w: q_eng,
        q_ven_w: q_ven,
        q_ven_sens_w: q_ven_sens,
        q_hvac_w: q_hvac,
        q_hvac_fresh_w: q_hvac_fresh,
        q_tot_w: q_tot,
        vent,
        evap_out,
        ac: ac_on,
        infiltration_kg_s: m_inf,
        q_evap_w: q_evap,
        condensate_kg_s: cond,
        q_heater_w: q_heater,
        p_compressor_w: p_comp,
        p_blower_w: p_blower,
        p_heater_w: p_heater_elec,
        fuel_hvac_kg_s: fuel,
        p_hvac_battery_w: p_hvac_bat,
        p_wheel_w: p_wheel,
        p_drive_battery_w: p_drive_bat,
        rpm,
        ..Default::default()
    };
    Eval {
        rates,
        out,
        boundary: [boundary, water_boundary, co2_boundary],
        throughput_w: q_out_sum.abs() + abs_sum + q_in_sum.abs() + q_air.abs(),
    }
}

/// `wa a + wb b` of two evaluations' flows (what a step applied); states and flags from `a`.
fn combine_into(o: &mut StepOut, a: &StepOut, b: &StepOut, wa: f64, wb: f64) {
    let m = |x: f64, y: f64| wa * x + wb * y;
    let air = |x: Air, y: Air| Air {
        t_c: m(x.t_c, y.t_c),
        w: m(x.w, y.w),
        h_j_kg: m(x.h_j_kg, y.h_j_kg),
    };
    o.clone_from(a);
    macro_rules! avg {
        ($($f:ident),*) => { $( o.$f = m(a.$f, b.$f); )* };
    }
    avg!(
        h_out_w_m2k,
        q_dir_w,
        q_dif_w,
        q_ref_w,
        q_amb_w,
        q_exh_w,
        q_eng_w,
        q_ven_w,
        q_ven_sens_w,
        q_hvac_w,
        q_hvac_fresh_w,
        q_tot_w,
        infiltration_kg_s,
        q_evap_w,
        condensate_kg_s,
        q_heater_w,
        p_compressor_w,
        p_blower_w,
        p_heater_w,
        fuel_hvac_kg_s,
        p_hvac_battery_w,
        p_wheel_w,
        p_drive_battery_w,
        rpm
    );
    o.vent = air(a.vent, b.vent);
    o.evap_out = air(a.evap_out, b.evap_out);
}
