//! The model's state: the continuous part as one vector (integrated as a whole), the
//! discrete and lagged parts by name.

use crate::physics::psychro::t_from_h;
use crate::physics::surface::N_SURF;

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
pub const N_SOL: usize = 3 * 2 * N_SURF;
/// The glass surfaces (indices into the surfaces) that can fog.
pub const GLASS: [usize; N_GLASS] = [1, 2, 3];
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
            format!("{} water film", SURFACE_NAMES[k].replace('_', " "))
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

/// The model's state (the controller's integrator and the sun are kept by the model).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct State {
    /// The continuous state, indexed by the constants of this module.
    pub x: [f64; NX],
    pub gear: usize,
    pub pitch_deg: f64,
    pub roll_deg: f64,
}

impl State {
    pub fn h_cabin_j_kg(&self) -> f64 {
        self.x[H_CABIN]
    }
    pub fn w_cabin(&self) -> f64 {
        self.x[W_CABIN]
    }
    pub fn c_co2(&self) -> f64 {
        self.x[C_CO2]
    }
    pub fn t_mass_c(&self) -> f64 {
        self.x[T_MASS]
    }
    pub fn t_coolant_c(&self) -> f64 {
        self.x[T_COOLANT]
    }
    pub fn t_evap_c(&self) -> f64 {
        self.x[T_EVAP]
    }
    pub fn t_duct_c(&self) -> f64 {
        self.x[T_DUCT]
    }
    /// Water on the glass, kg (a film evaporating may overshoot a hair below 0 in a step).
    pub fn film_kg(&self) -> f64 {
        self.x[FILM..FILM + N_GLASS].iter().sum()
    }
    /// Actuator positions after their lags.
    pub fn fan_kg_s(&self) -> f64 {
        self.x[FAN]
    }
    pub fn blend(&self) -> f64 {
        self.x[BLEND]
    }
    pub fn recirc_frac(&self) -> f64 {
        self.x[RECIRC]
    }
    pub fn t_surf_c(&self) -> [f64; N_SURF] {
        std::array::from_fn(|i| self.x[T_SURF + i])
    }
    pub fn t_skin_c(&self) -> [f64; N_SURF] {
        std::array::from_fn(|i| self.x[T_SKIN + i])
    }
    pub fn t_cabin_c(&self) -> f64 {
        t_from_h(self.x[H_CABIN], self.x[W_CABIN])
    }
}
