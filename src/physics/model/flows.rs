//! The flows one evaluation gives, by name. As rates they are W and kg/s; integrated over a
//! run (`Model::integrated`) the same fields hold J and kg.

use crate::physics::load::Loads;

/// What crosses the boundary of cabin air, interior and body: the terms the conservation
/// residuals are checked against.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Boundary {
    pub energy_w: f64,
    pub water_kg_s: f64,
    pub co2_kg_s: f64,
}

/// Every integrated flow.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Flows {
    /// The nine loads and their total (+ heats the cabin).
    pub loads: Loads,
    /// Heat the evaporator takes from the stream, W (≥ 0).
    pub q_evap_w: f64,
    /// Compressor and blower electrical power, W.
    pub p_compressor_w: f64,
    pub p_blower_w: f64,
    /// Heat the heater core gives the stream, W (≥ 0).
    pub q_heater_w: f64,
    /// Electrical heater power (EV), W; 0 for a coolant heater core.
    pub p_heater_w: f64,
    /// Water drained from the evaporator, kg/s.
    pub condensate_kg_s: f64,
    /// Water condensed onto the glass (net of films drying), kg/s.
    pub glass_water_kg_s: f64,
    /// Fog: water the cabin air held above saturation, condensed out of it, kg/s.
    pub fog_kg_s: f64,
    /// HVAC fuel (ICE), kg/s.
    pub fuel_hvac_kg_s: f64,
    /// Traction fuel (ICE): what driving the cycle burns without the HVAC, kg/s.
    pub fuel_traction_kg_s: f64,
    /// HVAC and driving battery power (EV), W.
    pub p_hvac_battery_w: f64,
    pub p_drive_battery_w: f64,
    /// Traction: the positive part of the wheel power, W.
    pub p_traction_w: f64,
    pub boundary: Boundary,
    /// Heat moving through the stores, W (the scale of the energy residual).
    pub throughput_w: f64,
}

/// How many numbers a [`Flows`] holds (the solver's quadrature works on them as a vector).
pub const NF: usize = 10 + 14 + 3;

/// The scalar fields of [`Flows`], listed once for `to_array` and `add_array`.
macro_rules! for_each_scalar {
    ($f:ident, $m:ident) => {
        $m!(
            $f,
            q_evap_w,
            p_compressor_w,
            p_blower_w,
            q_heater_w,
            p_heater_w,
            condensate_kg_s,
            glass_water_kg_s,
            fog_kg_s,
            fuel_hvac_kg_s,
            fuel_traction_kg_s,
            p_hvac_battery_w,
            p_drive_battery_w,
            p_traction_w,
            throughput_w
        )
    };
}

impl Flows {
    /// Every number, in a fixed order: the loads, the scalars, the boundary.
    #[inline(always)]
    pub fn to_array(&self) -> [f64; NF] {
        let mut a = [0.0; NF];
        a[..10].copy_from_slice(self.loads.as_slice());
        let mut k = 10;
        macro_rules! put {
            ($f:ident, $($n:ident),*) => { $( a[k] = $f.$n; k += 1; )* };
        }
        let f = self;
        for_each_scalar!(f, put);
        a[k] = f.boundary.energy_w;
        a[k + 1] = f.boundary.water_kg_s;
        a[k + 2] = f.boundary.co2_kg_s;
        a
    }

    /// `self += a`, number by number in [`to_array`](Self::to_array)'s order.
    #[inline(always)]
    pub fn add_array(&mut self, a: &[f64; NF]) {
        for (s, x) in self.loads.as_mut_slice().iter_mut().zip(&a[..10]) {
            *s += x;
        }
        let mut k = 10;
        macro_rules! add {
            ($f:ident, $($n:ident),*) => { $( $f.$n += a[k]; k += 1; )* };
        }
        let f = self;
        for_each_scalar!(f, add);
        f.boundary.energy_w += a[k];
        f.boundary.water_kg_s += a[k + 1];
        f.boundary.co2_kg_s += a[k + 2];
    }
}
