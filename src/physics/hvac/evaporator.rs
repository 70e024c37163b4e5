//! The evaporator: a lumped coil (fins, tubes, the refrigerant and the water film in it) at a
//! temperature of its own, which the stream crossing it cools toward (docs/model.md, "The
//! HVAC loop"). The air side is the apparatus-dew-point / bypass-factor outlet of
//! `physics/coil.rs` with the surface at the coil's temperature, so the outlet is never
//! supersaturated and the water the surface condenses drains at its temperature. The
//! refrigerant side takes heat from the coil while the compressor runs: as much as holds the
//! coil at the evaporating temperature `hvac.t_evap_c` (the expansion valve and the
//! compressor's displacement control close that loop in `hvac.evap_hold_tau_s`), never more
//! than the compressor's capacity `hvac.evap_q_max_w`. After a hot soak the coil starts at
//! the intake temperature and the compressor pulls it down at full capacity: the vents blow
//! warm at first.

use super::{Air, HvacParams};
use crate::physics::coil::{self, CoilOutlet};
use crate::physics::psychro::h_liquid_j_kg;

/// What the coil does to the stream and what it takes from its refrigerant at one state.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct EvapResult {
    pub out: Air,
    /// Heat the coil takes from the stream, W (negative: a coil warmer than the air warms it).
    pub q_air_w: f64,
    /// Heat the refrigerant takes from the coil, W (≥ 0): the compressor's evaporator duty.
    pub q_refrigerant_w: f64,
    /// Water condensed and drained, kg/s, and the enthalpy it carries away, W.
    pub condensate_kg_s: f64,
    pub condensate_h_w: f64,
    /// The coil's temperature rate, K/s.
    pub rate_k_s: f64,
}

/// The coil's constants for a run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Coil {
    pub ua_w_k: f64,
    /// Evaporating temperature the compressor holds the coil at, °C.
    pub t_c: f64,
    pub q_max_w: f64,
    /// Heat capacity of the lumped coil, J/K, and its inverse.
    pub c_j_k: f64,
    inv_c: f64,
    /// `c_j_k / hvac.evap_hold_tau_s`, W/K: how hard the refrigerant side pulls the coil
    /// toward the evaporating temperature.
    hold_w_k: f64,
    p_pa: f64,
}

impl Coil {
    pub fn new(h: &HvacParams, p_pa: f64) -> Coil {
        Coil {
            ua_w_k: h.evap_ua_w_k,
            t_c: h.t_evap_c,
            q_max_w: h.evap_q_max_w,
            c_j_k: h.evap_c_j_k,
            inv_c: 1.0 / h.evap_c_j_k,
            hold_w_k: h.evap_c_j_k / h.evap_hold_tau_s.max(1e-3),
            p_pa,
        }
    }

    /// The same coil held at another evaporating temperature (the controller's command).
    #[inline(always)]
    pub fn at(&self, t_evap_c: f64) -> Coil {
        Coil {
            t_c: t_evap_c,
            ..*self
        }
    }

    /// The refrigerant side's duty, W: what holds the coil (at `t_coil_c`, taking `q_air_w`
    /// from the air) at the evaporating temperature, bounded by 0 and the capacity.
    #[inline(always)]
    pub fn refrigerant_w(&self, q_air_w: f64, t_coil_c: f64) -> f64 {
        (q_air_w + self.hold_w_k * (t_coil_c - self.t_c)).clamp(0.0, self.q_max_w)
    }

    /// The stream of `m_dot` kg/s entering at `inlet` crosses the coil at `t_coil_c`; the
    /// compressor runs when `compressor` is true.
    #[inline(always)]
    pub fn exchange(&self, m_dot: f64, inlet: Air, t_coil_c: f64, compressor: bool) -> EvapResult {
        let o: CoilOutlet = if m_dot > 0.0 {
            coil::at_surface(m_dot, inlet.t_c, inlet.w, self.p_pa, self.ua_w_k, t_coil_c)
        } else {
            return self.idle(inlet, t_coil_c, compressor);
        };
        let q_ref = if compressor {
            self.refrigerant_w(o.q_w, t_coil_c)
        } else {
            0.0
        };
        EvapResult {
            out: Air {
                t_c: o.t_c,
                w: o.w,
                h_j_kg: o.h_j_kg,
            },
            q_air_w: o.q_w,
            q_refrigerant_w: q_ref,
            condensate_kg_s: o.condensate_kg_s,
            condensate_h_w: o.condensate_kg_s * h_liquid_j_kg(t_coil_c),
            rate_k_s: (o.q_w - q_ref) * self.inv_c,
        }
    }

    /// No flow: the coil exchanges nothing with the air (the box's natural convection is
    /// neglected) and the compressor may still pull it down.
    fn idle(&self, inlet: Air, t_coil_c: f64, compressor: bool) -> EvapResult {
        let q_ref = if compressor {
            self.refrigerant_w(0.0, t_coil_c)
        } else {
            0.0
        };
        EvapResult {
            out: inlet,
            q_refrigerant_w: q_ref,
            rate_k_s: -q_ref * self.inv_c,
            ..Default::default()
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::physics::psychro::{P_STD_PA, enthalpy_j_kg, rh_from_w, w_from_rh};

    fn coil() -> Coil {
        Coil::new(&HvacParams::default(), P_STD_PA)
    }

    #[test]
    fn at_the_evaporating_temperature_it_is_the_mathworks_coil() {
        // Coil at 4 °C, fresh 30 °C / 50 % at 0.06 kg/s, UA 400: the PsychroLib reference of
        // coil.rs (scripts/coil_reference.py): 4.040 °C, 2841.0 W, 0.4958 g/s. Held there,
        // the refrigerant takes exactly what the air gives (rate 0).
        let inlet = Air::from_tw(30.0, w_from_rh(30.0, 0.5, P_STD_PA));
        let r = coil().exchange(0.06, inlet, 4.0, true);
        assert!((r.out.t_c - 4.040371).abs() < 2e-3, "{}", r.out.t_c);
        assert!((r.q_air_w - 2840.96).abs() < 0.5, "{}", r.q_air_w);
        assert!((r.condensate_kg_s * 1e3 - 0.495822).abs() < 2e-4);
        assert_eq!(r.q_refrigerant_w, r.q_air_w);
        assert_eq!(r.rate_k_s, 0.0);
        // Energy and water of the stream close: in = out + coil + condensate.
        let e = 0.06 * inlet.h_j_kg - 0.06 * r.out.h_j_kg - r.q_air_w - r.condensate_h_w;
        assert!(e.abs() < 1e-8);
        assert!((0.06 * (inlet.w - r.out.w) - r.condensate_kg_s).abs() < 1e-15);
    }

    #[test]
    fn a_hot_coil_is_pulled_down_at_capacity() {
        // After a soak the coil is at the intake's 30 °C: the air passes unchanged, and the
        // compressor takes its 6 kW capacity from the 2,000 J/K coil: −3 K/s.
        let c = coil();
        let inlet = Air::from_tw(30.0, w_from_rh(30.0, 0.5, P_STD_PA));
        let r = c.exchange(0.06, inlet, 30.0, true);
        assert!(r.q_air_w.abs() < 1e-9 && (r.out.t_c - 30.0).abs() < 1e-9);
        assert_eq!(r.q_refrigerant_w, 6000.0);
        assert!((r.rate_k_s + 6000.0 / c.c_j_k).abs() < 1e-12);
        // Compressor off: a cold coil warms toward the air, warming nothing above the air,
        // and a coil warmer than the air warms it on temperature alone.
        let off = c.exchange(0.06, inlet, 10.0, false);
        assert!(off.q_refrigerant_w == 0.0 && off.rate_k_s > 0.0 && off.q_air_w > 0.0);
        assert!(rh_from_w(off.out.t_c, off.out.w, P_STD_PA) <= 1.0 + 1e-12);
        let warm = c.exchange(0.06, Air::from_tw(10.0, 0.005), 40.0, false);
        assert!(warm.q_air_w < 0.0 && warm.out.t_c > 10.0 && warm.out.t_c < 40.0);
        assert_eq!((warm.out.w, warm.condensate_kg_s), (0.005, 0.0));
        let cp: f64 = 1006.0 + 1860.0 * 0.005;
        let eps = 1.0 - (-400.0 / (0.06 * cp)).exp();
        assert!((warm.out.t_c - (10.0 + eps * 30.0)).abs() < 1e-9);
        let e = 0.06 * (enthalpy_j_kg(10.0, 0.005) - warm.out.h_j_kg) - warm.q_air_w;
        assert!(e.abs() < 1e-9);
    }
}
