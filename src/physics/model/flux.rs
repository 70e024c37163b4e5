//! One evaluation of every heat, water and CO₂ flow at a state, and how evaluations combine.

use super::memo::SunView;
use super::{Derived, Kinematics, State, StepOut};
use crate::config::Config;
use crate::physics::control;
use crate::physics::control::Commands;
use crate::physics::economy;
use crate::physics::hvac::{self, Air};
use crate::physics::powertrain::{t_engine_c, t_exhaust_c};
use crate::physics::psychro::{self, cp_moist, h_liquid_j_kg, t_from_h};
use crate::physics::surface::{Facing, N_SURF};
use crate::physics::vehicle::Powertrain;

/// Direct, diffuse and reflected sun on each surface, W (its area included). Surface
/// bearings follow the vehicle's yaw.
pub(super) fn irradiance(d: &Derived, rho_g: f64, view: &SunView) -> [[f64; 3]; N_SURF] {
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
                crate::physics::sun::SurfaceIrradiance {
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

/// Time derivatives of the continuous state.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub(super) struct Rates {
    h_cabin: f64,
    w_cabin: f64,
    c_co2: f64,
    t_mass: f64,
    t_surf: [f64; N_SURF],
    t_sol: [[f64; 3]; N_SURF],
    t_coolant: f64,
}

impl Rates {
    pub(super) fn apply(&self, s: &mut State, dt: f64) {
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
pub(super) struct Eval {
    pub(super) rates: Rates,
    pub(super) out: StepOut,
    /// Energy (W), water (kg/s) and CO₂ (kg/s) crossing the boundary of cabin + body.
    pub(super) boundary: [f64; 3],
    pub(super) throughput_w: f64,
}

/// Every flux at state `s` under kinematics `k`, with the step's discrete inputs held.
#[allow(clippy::too_many_arguments)]
pub(super) fn eval(
    cfg: &Config,
    d: &Derived,
    s: &State,
    k: &Kinematics,
    cmd: &Commands,
    ideal: bool,
    irr: &[[f64; 3]; N_SURF],
    gear: usize,
    h_o: f64,
    dst: &mut Eval,
) {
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

    let o = &mut dst.out;
    macro_rules! set {
        ($($f:ident = $v:expr),* $(,)?) => { $( o.$f = $v; )* };
    }
    set!(
        t_amb_c = amb.t_c,
        h_out_w_m2k = h_o,
        q_met_w = d.q_met_w,
        q_dir_w = q_dir,
        q_dif_w = q_dif,
        q_ref_w = q_ref,
        q_amb_w = q_amb,
        q_exh_w = q_exh,
        q_eng_w = q_eng,
        q_ven_w = q_ven,
        q_ven_sens_w = q_ven_sens,
        q_hvac_w = q_hvac,
        q_hvac_fresh_w = q_hvac_fresh,
        q_tot_w = q_tot,
        vent = vent,
        evap_out = evap_out,
        ac = ac_on,
        infiltration_kg_s = m_inf,
        q_evap_w = q_evap,
        condensate_kg_s = cond,
        q_heater_w = q_heater,
        p_compressor_w = p_comp,
        p_blower_w = p_blower,
        p_heater_w = p_heater_elec,
        fuel_hvac_kg_s = fuel,
        p_hvac_battery_w = p_hvac_bat,
        p_wheel_w = p_wheel,
        p_drive_battery_w = p_drive_bat,
        rpm = rpm,
    );
    dst.rates = rates;
    dst.boundary = [boundary, water_boundary, co2_boundary];
    dst.throughput_w = q_out_sum.abs() + abs_sum + q_in_sum.abs() + q_air.abs();
}

/// The flows a step applied, weighted over its evaluations: what the run's totals integrate.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Applied {
    /// The nine loads and their sum, W, in the order of `engine::LOAD_NAMES`.
    pub loads_w: [f64; 10],
    pub q_evap_w: f64,
    pub p_compressor_w: f64,
    pub p_blower_w: f64,
    pub q_heater_w: f64,
    pub p_heater_w: f64,
    pub condensate_kg_s: f64,
    pub fuel_hvac_kg_s: f64,
    pub p_hvac_battery_w: f64,
    pub p_drive_battery_w: f64,
    pub p_wheel_w: f64,
    /// This step's conservation residuals: J, kg water, kg CO₂, and the heat that moved, J.
    pub residual_energy_j: f64,
    pub residual_water_kg: f64,
    pub residual_co2_kg: f64,
    pub throughput_energy_j: f64,
    /// Cabin temperature at the step's start, °C.
    pub t_cabin_c: f64,
}

impl Applied {
    /// Set to `w` times an evaluation's flows (`add` more for a weighted sum).
    pub(super) fn set(&mut self, o: &StepOut, w: f64) {
        *self = Applied {
            t_cabin_c: self.t_cabin_c,
            ..Default::default()
        };
        self.add(o, w);
    }

    pub(super) fn add(&mut self, o: &StepOut, w: f64) {
        let loads = [
            o.q_met_w, o.q_dir_w, o.q_dif_w, o.q_ref_w, o.q_amb_w, o.q_exh_w, o.q_eng_w, o.q_ven_w,
            o.q_hvac_w, o.q_tot_w,
        ];
        for (a, q) in self.loads_w.iter_mut().zip(loads) {
            *a += w * q;
        }
        self.q_evap_w += w * o.q_evap_w;
        self.p_compressor_w += w * o.p_compressor_w;
        self.p_blower_w += w * o.p_blower_w;
        self.q_heater_w += w * o.q_heater_w;
        self.p_heater_w += w * o.p_heater_w;
        self.condensate_kg_s += w * o.condensate_kg_s;
        self.fuel_hvac_kg_s += w * o.fuel_hvac_kg_s;
        self.p_hvac_battery_w += w * o.p_hvac_battery_w;
        self.p_drive_battery_w += w * o.p_drive_battery_w;
        self.p_wheel_w += w * o.p_wheel_w;
    }
}
