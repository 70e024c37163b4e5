//! The model's state by name ([`Vars`]: cabin air, interior mass, each surface's two nodes,
//! coolant, coil, duct, …; the discrete parts beside it in [`State`]). The solver sees the
//! continuous part as one vector through one mapping, [`Vars::to_vec`] / [`Vars::from_vec`];
//! the index constants below are that mapping's, and only the solver's side (scales, bounds,
//! names in messages, the dense block) uses them.

use crate::physics::psychro::t_from_h;
use crate::physics::surface::{N_SURF, SOLAR_PARTS, Surface};

/// Cabin air enthalpy, J per kg dry air.
pub const H_CABIN: usize = 0;
/// Cabin humidity ratio, kg/kg.
pub const W_CABIN: usize = 1;
/// Cabin CO₂ mass ratio, kg/kg.
pub const C_CO2: usize = 2;
/// Interior mass temperature, °C.
pub const T_MASS: usize = 3;
/// Body inner-surface temperatures (what the cabin sees), °C (`N_SURF` of them).
pub const T_SURF: usize = 4;
/// Body outer-skin temperatures (what the sun and sky see), °C.
pub const T_SKIN: usize = T_SURF + N_SURF;
/// Engine coolant temperature (ICE), or the EV heater loop's, °C.
pub const T_COOLANT: usize = T_SKIN + N_SURF;
/// Evaporator core temperature, °C.
pub const T_EVAP: usize = T_COOLANT + 1;
/// HVAC case and duct temperature, °C.
pub const T_DUCT: usize = T_EVAP + 1;
/// The EV heater's capacity fraction after switching on, 0..1.
pub const HEAT_CAP: usize = T_DUCT + 1;
/// Water film on each glass's inner surface, kg (`GLASS` order).
pub const FILM: usize = HEAT_CAP + 1;
/// The automatic controller's PI integral of the discharge target, K.
pub const PI_INT: usize = FILM + N_GLASS;
/// Actuators after their lags: blower, kg/s; blend door and recirculation flap, 0..1.
pub const FAN: usize = PI_INT + 1;
pub const BLEND: usize = FAN + 1;
pub const RECIRC: usize = BLEND + 1;
/// The states every other state may depend on: the solver's dense block.
pub const N_MAIN: usize = RECIRC + 1;
/// The parts of each wall node's temperature driven by direct, diffuse and reflected sun, K:
/// component-major, each component the inner surfaces' then the skins'
/// (`T_SOL + c * 2 N_SURF + i`, `T_SOL + c * 2 N_SURF + N_SURF + i`). Nothing else depends
/// on them (they only split the walls' load by its cause), so they come last: the solver
/// solves them as 2 × 2 blocks below the dense one.
pub const T_SOL: usize = N_MAIN;
/// How many solar parts there are.
pub const N_SOL: usize = SOLAR_PARTS;
/// The glass surfaces, which can fog (`Vars::film_kg` in this order).
pub const GLASS: [Surface; N_GLASS] = [Surface::Windshield, Surface::RearGlass, Surface::SideGlass];
pub const N_GLASS: usize = 3;
/// Length of the continuous state.
pub const NX: usize = T_SOL + N_SOL;

/// What one unit of the solver's tolerance is worth in each state (the local error per step
/// is held below `sim.tol` of these): 1 K for every temperature and the controller's integral,
/// 1 kJ/kg of cabin enthalpy (≈ 1 K of air), 1 g/kg of humidity (≈ 5 % RH at 22 °C),
/// 10⁻⁴ kg/kg of CO₂ (66 ppm), 1 g of water on a glass, and a tenth of the actuators' and the
/// EV heater's travel (0.02 kg/s of blower).
pub const SCALE: [f64; NX] = {
    let mut s = [1.0; NX];
    s[H_CABIN] = 1000.0;
    s[W_CABIN] = 1e-3;
    s[C_CO2] = 1e-4;
    s[HEAT_CAP] = 0.1;
    let mut k = 0;
    while k < N_GLASS {
        s[FILM + k] = 1e-3;
        k += 1;
    }
    s[FAN] = 0.02;
    s[BLEND] = 0.1;
    s[RECIRC] = 0.1;
    s
};

/// What state `i` is, for messages (`solver: windshield inner temperature not finite`).
pub fn name(i: usize) -> String {
    use crate::physics::surface::SURFACE_NAMES;
    const SOL: [&str; 3] = ["direct", "diffuse", "reflected"];
    match i {
        H_CABIN => "cabin air enthalpy".into(),
        W_CABIN => "cabin humidity".into(),
        C_CO2 => "cabin CO₂".into(),
        T_MASS => "interior mass temperature".into(),
        _ if (T_SURF..T_SKIN).contains(&i) => {
            format!(
                "{} inner temperature",
                SURFACE_NAMES[i - T_SURF].replace('_', " ")
            )
        }
        _ if (T_SKIN..T_COOLANT).contains(&i) => {
            format!(
                "{} outer temperature",
                SURFACE_NAMES[i - T_SKIN].replace('_', " ")
            )
        }
        T_COOLANT => "coolant temperature".into(),
        T_EVAP => "evaporator temperature".into(),
        T_DUCT => "duct temperature".into(),
        HEAT_CAP => "EV heater capacity".into(),
        _ if (FILM..PI_INT).contains(&i) => {
            let k = GLASS[i - FILM];
            format!("{} water film", k.name().replace('_', " "))
        }
        PI_INT => "auto controller integral".into(),
        FAN => "blower flow".into(),
        BLEND => "blend door".into(),
        RECIRC => "recirculation flap".into(),
        _ if (T_SOL..NX).contains(&i) => {
            let j = i - T_SOL;
            let (c, r) = (j / (2 * N_SURF), j % (2 * N_SURF));
            let side = if r < N_SURF { "inner" } else { "outer" };
            let surf = SURFACE_NAMES[r % N_SURF].replace('_', " ");
            format!("{surf} {side} temperature's {} sun part", SOL[c])
        }
        _ => format!("state {i}"),
    }
}

/// The continuous state by name; the same shape holds its right-hand side (each field's
/// rate per second, or for a wall node the heat into it, W: `M ẋ = f`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Vars {
    /// Cabin air: enthalpy, J per kg dry air; humidity ratio, kg/kg; CO₂ mass ratio, kg/kg.
    pub h_cabin_j_kg: f64,
    pub w_cabin: f64,
    pub c_co2: f64,
    /// Interior mass (seats, dashboard, trim), °C.
    pub t_mass_c: f64,
    /// Each surface's inner node (what the cabin sees) and outer skin (what the sun and sky
    /// see), °C, indexed by [`Surface`].
    pub t_surf_c: [f64; N_SURF],
    pub t_skin_c: [f64; N_SURF],
    /// Engine coolant (ICE), or the EV heater loop, °C.
    pub t_coolant_c: f64,
    /// Evaporator core, and HVAC case and ducts, °C.
    pub t_evap_c: f64,
    pub t_duct_c: f64,
    /// The EV heater's capacity fraction after switching on, 0..1.
    pub heat_cap: f64,
    /// Water film on each glass's inner surface, kg ([`GLASS`] order).
    pub film_kg: [f64; N_GLASS],
    /// The automatic controller's PI integral of the discharge target, K.
    pub pi_int_k: f64,
    /// Actuators after their lags: blower, kg/s; blend door and recirculation flap, 0..1.
    pub fan_kg_s: f64,
    pub blend: f64,
    pub recirc_frac: f64,
    /// The parts of each wall node's temperature driven by direct, diffuse and reflected
    /// sun, K: component-major, each component the inner nodes' then the skins' (nothing
    /// depends on them: they split the walls' load by its cause).
    pub t_sol_k: [f64; N_SOL],
}

impl Default for Vars {
    fn default() -> Self {
        Vars::from_vec(&[0.0; NX])
    }
}

impl Vars {
    /// The vector the solver integrates (the one mapping, with [`from_vec`](Self::from_vec)).
    #[inline(always)]
    pub fn to_vec(&self) -> [f64; NX] {
        let mut x = [0.0; NX];
        x[H_CABIN] = self.h_cabin_j_kg;
        x[W_CABIN] = self.w_cabin;
        x[C_CO2] = self.c_co2;
        x[T_MASS] = self.t_mass_c;
        x[T_SURF..T_SKIN].copy_from_slice(&self.t_surf_c);
        x[T_SKIN..T_COOLANT].copy_from_slice(&self.t_skin_c);
        x[T_COOLANT] = self.t_coolant_c;
        x[T_EVAP] = self.t_evap_c;
        x[T_DUCT] = self.t_duct_c;
        x[HEAT_CAP] = self.heat_cap;
        x[FILM..PI_INT].copy_from_slice(&self.film_kg);
        x[PI_INT] = self.pi_int_k;
        x[FAN] = self.fan_kg_s;
        x[BLEND] = self.blend;
        x[RECIRC] = self.recirc_frac;
        x[T_SOL..].copy_from_slice(&self.t_sol_k);
        x
    }

    /// The named state of a solver vector.
    #[inline(always)]
    pub fn from_vec(x: &[f64; NX]) -> Vars {
        let arr = |a: usize| -> [f64; N_SURF] { x[a..a + N_SURF].try_into().unwrap() };
        Vars {
            h_cabin_j_kg: x[H_CABIN],
            w_cabin: x[W_CABIN],
            c_co2: x[C_CO2],
            t_mass_c: x[T_MASS],
            t_surf_c: arr(T_SURF),
            t_skin_c: arr(T_SKIN),
            t_coolant_c: x[T_COOLANT],
            t_evap_c: x[T_EVAP],
            t_duct_c: x[T_DUCT],
            heat_cap: x[HEAT_CAP],
            film_kg: x[FILM..PI_INT].try_into().unwrap(),
            pi_int_k: x[PI_INT],
            fan_kg_s: x[FAN],
            blend: x[BLEND],
            recirc_frac: x[RECIRC],
            t_sol_k: x[T_SOL..].try_into().unwrap(),
        }
    }

    /// Cabin air temperature, °C.
    pub fn t_cabin_c(&self) -> f64 {
        t_from_h(self.h_cabin_j_kg, self.w_cabin)
    }
}

/// The model's state (the controller's integrator and the sun are kept by the model).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct State {
    /// The continuous state.
    pub x: Vars,
    pub gear: usize,
    pub pitch_deg: f64,
    pub roll_deg: f64,
}

impl State {
    pub fn h_cabin_j_kg(&self) -> f64 {
        self.x.h_cabin_j_kg
    }
    pub fn w_cabin(&self) -> f64 {
        self.x.w_cabin
    }
    pub fn c_co2(&self) -> f64 {
        self.x.c_co2
    }
    pub fn t_mass_c(&self) -> f64 {
        self.x.t_mass_c
    }
    pub fn t_coolant_c(&self) -> f64 {
        self.x.t_coolant_c
    }
    pub fn t_evap_c(&self) -> f64 {
        self.x.t_evap_c
    }
    pub fn t_duct_c(&self) -> f64 {
        self.x.t_duct_c
    }
    /// Water on the glass, kg (a film evaporating may overshoot a hair below 0 in a step).
    pub fn film_kg(&self) -> f64 {
        self.x.film_kg.iter().sum()
    }
    /// Actuator positions after their lags.
    pub fn fan_kg_s(&self) -> f64 {
        self.x.fan_kg_s
    }
    pub fn blend(&self) -> f64 {
        self.x.blend
    }
    pub fn recirc_frac(&self) -> f64 {
        self.x.recirc_frac
    }
    pub fn t_surf_c(&self) -> [f64; N_SURF] {
        self.x.t_surf_c
    }
    pub fn t_skin_c(&self) -> [f64; N_SURF] {
        self.x.t_skin_c
    }
    pub fn t_cabin_c(&self) -> f64 {
        self.x.t_cabin_c()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The mapping is one-to-one: every slot of the vector is one named field (a value
    /// placed in each slot comes back from the names, and back into the same slot).
    #[test]
    fn the_mapping_covers_every_slot_once() {
        let x: [f64; NX] = std::array::from_fn(|i| i as f64 + 0.5);
        let v = Vars::from_vec(&x);
        assert_eq!(v.to_vec(), x);
        assert_eq!(
            v.t_surf_c[Surface::Windshield.index()],
            (T_SURF + 1) as f64 + 0.5
        );
        assert_eq!(v.film_kg[0], FILM as f64 + 0.5);
        assert_eq!(v.t_sol_k[N_SOL - 1], (NX - 1) as f64 + 0.5);
        assert_eq!(
            name(T_SURF + Surface::Windshield.index()),
            "windshield inner temperature"
        );
    }
}
