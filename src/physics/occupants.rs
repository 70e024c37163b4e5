//! Occupants: metabolic heat (DuBois area × activity), moisture and CO₂.

use serde::{Deserialize, Serialize};

/// Config section `[occupants]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct OccupantParams {
    /// People aboard, driver included.
    pub count: u32,
    /// Body mass and height of each, kg and m.
    pub mass_kg: f64,
    pub height_m: f64,
    /// Metabolic rate per DuBois area: driver and seated passenger, W/m² (ISO 8996).
    pub met_driver_w_m2: f64,
    pub met_passenger_w_m2: f64,
    /// Moisture given off by each, g/s (MathWorks example).
    pub moisture_g_s: f64,
    /// CO₂ given off by each, g/s (ASHRAE 62.1 at 1.2 met).
    pub co2_g_s: f64,
}

impl Default for OccupantParams {
    fn default() -> Self {
        Self {
            count: 1,
            mass_kg: 70.0,
            height_m: 1.75,
            met_driver_w_m2: 85.0,
            met_passenger_w_m2: 55.0,
            moisture_g_s: 0.04,
            co2_g_s: 0.0094,
        }
    }
}

/// DuBois body surface area, m²: 0.202 W^0.425 H^0.725.
pub fn dubois_area_m2(mass_kg: f64, height_m: f64) -> f64 {
    0.202 * mass_kg.powf(0.425) * height_m.powf(0.725)
}

impl OccupantParams {
    /// Total metabolic heat (sensible + latent), W.
    pub fn q_met_w(&self) -> f64 {
        if self.count == 0 {
            return 0.0;
        }
        let a = dubois_area_m2(self.mass_kg, self.height_m);
        a * (self.met_driver_w_m2 + (self.count - 1) as f64 * self.met_passenger_w_m2)
    }

    /// Water vapour given off, kg/s.
    pub fn moisture_kg_s(&self) -> f64 {
        self.count as f64 * self.moisture_g_s * 1e-3
    }

    /// CO₂ given off, kg/s.
    pub fn co2_kg_s(&self) -> f64 {
        self.count as f64 * self.co2_g_s * 1e-3
    }
}

/// What the occupants give off, constant for a run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Emissions {
    /// Metabolic heat, sensible and latent, W.
    pub q_met_w: f64,
    pub moisture_kg_s: f64,
    pub co2_kg_s: f64,
}

impl OccupantParams {
    pub fn emissions(&self) -> Emissions {
        Emissions {
            q_met_w: self.q_met_w(),
            moisture_kg_s: self.moisture_kg_s(),
            co2_kg_s: self.co2_kg_s(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dubois_and_metabolic_heat() {
        // docs/model.md, "The heat balance: nine loads": 70 kg, 1.75 m → 1.844 m² → 156.7 W driver, 101.4 W passenger.
        let a = dubois_area_m2(70.0, 1.75);
        assert!((a - 1.844).abs() < 1e-3, "{a}");
        let one = OccupantParams::default();
        assert!((one.q_met_w() - 156.7).abs() < 0.1);
        let two = OccupantParams {
            count: 2,
            ..Default::default()
        };
        assert!((two.q_met_w() - one.q_met_w() - 101.4).abs() < 0.1);
        let none = OccupantParams {
            count: 0,
            ..Default::default()
        };
        assert_eq!(none.q_met_w(), 0.0);
        assert_eq!(none.moisture_kg_s(), 0.0);
    }
}
