//! Leakage and infiltration: outside air pushed in through body gaps by the ram pressure of
//! driving, at least a still-air minimum. The same flow leaves at the cabin state.

use crate::physics::fmax;
use serde::{Deserialize, Serialize};

/// Config section `[ventilation]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct VentilationParams {
    /// Effective leak area, m², and its discharge coefficient (MathWorks example: 4e-3, 0.8).
    pub leak_area_m2: f64,
    pub leak_cd: f64,
    /// Share of the dynamic pressure ½ρV² that drives flow through the leaks [eng].
    pub leak_cp: f64,
    /// Infiltration when parked (stack effect, gusts), kg/s [eng].
    pub infiltration_min_kg_s: f64,
}

impl Default for VentilationParams {
    fn default() -> Self {
        Self {
            leak_area_m2: 4e-3,
            leak_cd: 0.8,
            leak_cp: 0.02,
            infiltration_min_kg_s: 0.002,
        }
    }
}

impl VentilationParams {
    /// ṁ = ρ C_d A √(2 Δp / ρ) with Δp = c_p ½ρV²  ⇒  ρ C_d A √c_p V; kg/s.
    pub fn infiltration_kg_s(&self, rho_kg_m3: f64, air_speed_mps: f64) -> f64 {
        (self.leak_coefficient(rho_kg_m3) * air_speed_mps.abs()).max(self.infiltration_min_kg_s)
    }

    /// ρ C_d A √c_p: infiltration per m/s of air speed, kg/m.
    pub fn leak_coefficient(&self, rho_kg_m3: f64) -> f64 {
        rho_kg_m3 * self.leak_cd * self.leak_area_m2 * self.leak_cp.sqrt()
    }
}

/// The leaks for a run: infiltration per m/s of air speed and the parked minimum.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Leakage {
    pub kg_per_m: f64,
    pub min_kg_s: f64,
}

impl Leakage {
    /// At the ambient's density, kg/m³.
    pub fn new(v: &VentilationParams, rho_kg_m3: f64) -> Leakage {
        Leakage {
            kg_per_m: v.leak_coefficient(rho_kg_m3),
            min_kg_s: v.infiltration_min_kg_s,
        }
    }

    /// Infiltration at an air speed over the body, kg/s (dry air).
    #[inline(always)]
    pub fn m_dot_kg_s(&self, air_speed_mps: f64) -> f64 {
        fmax(self.kg_per_m * air_speed_mps.abs(), self.min_kg_s)
    }
}

/// The ventilation load `Q_ven = ṁ_inf (h_amb − h_c)`, W: outside air in, cabin air out.
#[inline(always)]
pub fn load_w(m_inf_kg_s: f64, h_amb_j_kg: f64, h_cabin_j_kg: f64) -> f64 {
    m_inf_kg_s * (h_amb_j_kg - h_cabin_j_kg)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn orifice_flow_from_ram_pressure() {
        let p = VentilationParams::default();
        assert_eq!(p.infiltration_kg_s(1.2, 0.0), 0.002);
        // 30 m/s: Δp = 0.02 × ½ 1.2 30² = 10.8 Pa; v = √(2 × 10.8 / 1.2) = 4.24 m/s.
        let want = 1.2 * 0.8 * 4e-3 * (2.0f64 * 10.8 / 1.2).sqrt();
        assert!((p.infiltration_kg_s(1.2, 30.0) - want).abs() < 1e-12);
    }
}
