//! What the model needs to run, and nothing of the application's settings (the step, the
//! route, the mirror, the keys, the climates live in `config`, which builds these); and its
//! keys as data ([`keys`]): each declared once, with its range and meaning, which the check,
//! `cabin keys`, the workbench's clamps and docs/keys.md read.

use super::cabin::{AmbientParams, CabinParams};
use super::comfort::ComfortParams;
use super::condensation::CondensationParams;
use super::control::ControlParams;
use super::convection::ConvectionParams;
use super::glazing::{AngularGlass, GlazingParams};
use super::hvac::HvacParams;
use super::hvac::heat_source::{EvParams, MIN_CAPACITY_TAU_S};
use super::model::SolverParams;
use super::occupants::OccupantParams;
use super::powertrain::EngineParams;
use super::radiation::RadiationParams;
use super::sun::SunParams;
use super::surface::{SURFACE_NAMES, SurfaceParams, Surfaces};
use super::vehicle::VehicleParams;
use super::ventilation::VentilationParams;
use crate::schema::{Joint, Schema, Spec, Type, key, key_plus, num, opt, other};
use std::sync::LazyLock;

type M = ModelParams;

/// Every parameter of the model, by part (each section is the config section of its name).
/// The one list of the model's parts: [`Config`](crate::config::Config) holds it flattened,
/// so each part is a `[section]` of config.toml under its field's name.
#[derive(Debug, Clone, PartialEq, Default, serde::Serialize, serde::Deserialize)]
#[serde(default)]
pub struct ModelParams {
    /// How the model is integrated: config `sim.integrator`, `sim.tol`, filled in by
    /// [`Config::model_params`](crate::config::Config::model_params) (not a section).
    #[serde(skip)]
    pub solver: SolverParams,
    pub ambient: AmbientParams,
    pub cabin: CabinParams,
    pub surfaces: Surfaces,
    pub occupants: OccupantParams,
    pub ventilation: VentilationParams,
    pub hvac: HvacParams,
    pub control: ControlParams,
    pub convection: ConvectionParams,
    pub sun: SunParams,
    pub vehicle: VehicleParams,
    pub engine: EngineParams,
    pub ev: EvParams,
    pub condensation: CondensationParams,
    /// The occupant whose comfort the signals report (not part of the heat balance).
    pub comfort: ComfortParams,
    /// Long wave of the walls (config `[radiation]`) and glass optics (`[glazing]`).
    pub radiation: RadiationParams,
    pub glazing: GlazingParams,
}

impl ModelParams {
    /// Every range and joint constraint of [`keys`]; the first failure names its key.
    pub fn validate(&self) -> Result<(), String> {
        keys().check(self, &|_| false)
    }

    /// [`validate`](Self::validate), naming among the keys a constraint reads the one `set`
    /// says the user set.
    pub fn validate_set(&self, set: &dyn Fn(&str) -> bool) -> Result<(), String> {
        keys().check(self, set)
    }
}

/// The model's keys in the shipped config.toml's order, and the constraints between them.
pub fn keys() -> &'static Schema<ModelParams> {
    static KEYS: LazyLock<Schema<ModelParams>> = LazyLock::new(|| Schema::new(specs(), joints()));
    &KEYS
}

/// The capacity rises' limit: integrated with the run's fixed step (sim.dt_s, up to 1 s),
/// a first-order lag is followed only when its time constant is longer than the step; 0.01 s
/// with a 0.1 s step grew without bound and panicked. Two seconds holds for every step the
/// config allows.
/// The start's limit: moist air holds its water as vapour below the boiling point (99.97 °C
/// at 101325 Pa; lower pressures are a joint constraint with `ambient.p_pa`).
const T_INIT_WHY: &str = "the air must start below the boiling point (99.97 °C at 101325 Pa)";

const TAU_WHY: &str = "a faster rise is not followed by the fixed step (sim.dt_s up to 1 s)";

/// A wall's keys, for each of the six surfaces.
#[allow(clippy::type_complexity)]
const SURFACE_KEYS: [(fn(&SurfaceParams) -> f64, &str, f64, f64, &str); 9] = [
    (|s| s.area_m2, "area_m2", 0.0, 50.0, "area"),
    (
        |s| s.tilt_deg,
        "tilt_deg",
        0.0,
        180.0,
        "tilt from horizontal: 0 faces up, 90 vertical, 180 faces down",
    ),
    (
        |s| s.thickness_m,
        "thickness_m",
        0.0001,
        0.5,
        "wall thickness",
    ),
    (
        |s| s.k_w_mk,
        "k_w_mk",
        0.001,
        500.0,
        "thermal conductivity of the wall",
    ),
    (
        |s| s.mass_kg,
        "mass_kg",
        0.0,
        1000.0,
        "mass of the wall (both nodes)",
    ),
    (
        |s| s.cp_j_kgk,
        "cp_j_kgk",
        100.0,
        5000.0,
        "specific heat of the wall",
    ),
    (
        |s| s.absorptivity,
        "absorptivity",
        0.0,
        1.0,
        "solar absorptivity (glass: at normal incidence)",
    ),
    (
        |s| s.transmissivity,
        "transmissivity",
        0.0,
        1.0,
        "solar transmissivity, 0 for opaque panels (glass: at normal incidence)",
    ),
    (
        |s| s.outer_mass_fraction,
        "outer_mass_fraction",
        0.01,
        0.99,
        "share of the mass at the outer skin, the rest at the inner surface",
    ),
];

fn specs() -> Vec<Spec<ModelParams>> {
    let mut v = vec![
        num(
            "sim.tol",
            |p: &M| p.solver.tol,
            1e-7,
            0.1,
            "solver's local error per step, K (1e-7..0.1; docs/model.md \"Solver\")",
        ),
        other(
            "sim.integrator",
            Type::Choice(&["ros2", "rk4"]),
            "ros2 (stiff-stable, error-controlled) or rk4 (explicit at dt_s: the test oracle)",
        ),
        num(
            "ambient.t_c",
            |p: &M| p.ambient.t_c,
            -40.0,
            55.0,
            "outside dry bulb, °C (thesis default)",
        ),
        num(
            "ambient.rh",
            |p: &M| p.ambient.rh,
            0.0,
            1.0,
            "relative humidity 0..1 (thesis default)",
        ),
        num(
            "ambient.p_pa",
            |p: &M| p.ambient.p_pa,
            50000.0,
            110000.0,
            "barometric pressure, Pa",
        ),
        num(
            "ambient.co2_ppm",
            |p: &M| p.ambient.co2_ppm,
            0.0,
            5000.0,
            "outside CO₂, ppm",
        ),
        num(
            "cabin.volume_m3",
            |p: &M| p.cabin.volume_m3,
            0.5,
            50.0,
            "air volume [src: MathWorks Vehicle HVAC example]",
        ),
        opt(
            "cabin.t_init_c",
            |p: &M| p.cabin.t_init_c,
            -50.0,
            99.0,
            "initial cabin/interior/body temperature, °C; absent: ambient",
        )
        .why(T_INIT_WHY),
        num(
            "cabin.interior_mass_kg",
            |p: &M| p.cabin.interior_mass_kg,
            0.1,
            2000.0,
            "seats, dash, trim as one node [eng]",
        ),
        num(
            "cabin.interior_cp_j_kgk",
            |p: &M| p.cabin.interior_cp_j_kgk,
            100.0,
            5000.0,
            "specific heat of the interior mass",
        ),
        num(
            "cabin.interior_area_m2",
            |p: &M| p.cabin.interior_area_m2,
            0.0,
            100.0,
            "its area in contact with cabin air",
        ),
        num(
            "cabin.h_in_w_m2k",
            |p: &M| p.cabin.h_in_w_m2k,
            0.5,
            200.0,
            "inside convection, surfaces and interior [eng]",
        ),
        num(
            "cabin.sunlit_absorptance",
            |p: &M| p.cabin.sunlit_absorptance,
            0.0,
            1.0,
            "solar absorptance of the sunlit surface (dash top) [eng]",
        ),
        num(
            "cabin.sunlit_back_w_m2k",
            |p: &M| p.cabin.sunlit_back_w_m2k,
            0.0,
            200.0,
            "foam under the sunlit skin to the interior mass [eng]",
        ),
    ];
    for (i, name) in SURFACE_NAMES.iter().enumerate() {
        for (get, field, lo, hi, meaning) in SURFACE_KEYS {
            let at = move |p: &ModelParams| get(p.surfaces.as_array()[i]);
            v.push(num(format!("surfaces.{name}.{field}"), at, lo, hi, meaning));
        }
    }
    v.extend([
        num("occupants.count", |p: &M| p.occupants.count as f64, 0.0, 9.0, "people aboard, driver included").whole(),
        num("occupants.mass_kg", |p: &M| p.occupants.mass_kg, 10.0, 250.0, "body mass of each occupant"),
        num("occupants.height_m", |p: &M| p.occupants.height_m, 0.5, 2.5, "body height of each occupant (with 70 kg: DuBois area 1.844 m²)"),
        num("occupants.met_driver_w_m2", |p: &M| p.occupants.met_driver_w_m2, 0.0, 500.0, "metabolic rate of the driver per DuBois area (ISO 8996)"),
        num("occupants.met_passenger_w_m2", |p: &M| p.occupants.met_passenger_w_m2, 0.0, 500.0, "metabolic rate of a seated passenger per DuBois area (ISO 8996)"),
        num("occupants.moisture_g_s", |p: &M| p.occupants.moisture_g_s, 0.0, 1.0, "per person [src: MathWorks example]"),
        num("occupants.co2_g_s", |p: &M| p.occupants.co2_g_s, 0.0, 1.0, "per person, 1.2 met [src: ASHRAE 62.1]"),
        num("ventilation.leak_area_m2", |p: &M| p.ventilation.leak_area_m2, 0.0, 0.1, "effective leak area of the body [src: MathWorks example]"),
        num("ventilation.leak_cd", |p: &M| p.ventilation.leak_cd, 0.0, 1.0, "discharge coefficient of the leak area"),
        num("ventilation.leak_cp", |p: &M| p.ventilation.leak_cp, 0.0, 1.0, "share of ½ρV² across the leaks [eng]"),
        num("ventilation.infiltration_min_kg_s", |p: &M| p.ventilation.infiltration_min_kg_s, 0.0, 0.1, "the least infiltration, as when parked [eng]"),
        num("hvac.fan_kg_s", |p: &M| p.hvac.fan_kg_s, 0.0, key("hvac.fan_max_kg_s"), "dashboard: blower flow, kg/s (thesis default)"),
        num("hvac.heat", |p: &M| p.hvac.heat, 0.0, 1.0, "dashboard: heat dial = blend door 0..1"),
        other("hvac.ac", Type::Bool, "dashboard: compressor on"),
        other("hvac.recirc", Type::Bool, "dashboard: recirculation on"),
        num("hvac.recirc_fraction", |p: &M| p.hvac.recirc_fraction, 0.0, 1.0, "intake share from the cabin when recirc is on"),
        num("hvac.fan_max_kg_s", |p: &M| p.hvac.fan_max_kg_s, 0.01, 1.0, "blower hardware limit"),
        num("hvac.blower_p_max_w", |p: &M| p.hvac.blower_p_max_w, 0.0, 5000.0, "blower electrical power at fan_max (∝ flow²) [eng]"),
        num("hvac.blower_tau_s", |p: &M| p.hvac.blower_tau_s, 0.0, 600.0, "first-order lag of the blower"),
        num("hvac.blend_tau_s", |p: &M| p.hvac.blend_tau_s, 0.0, 600.0, "first-order lag of the blend door"),
        num("hvac.flap_tau_s", |p: &M| p.hvac.flap_tau_s, 0.0, 600.0, "first-order lag of the recirculation flap"),
        num("hvac.evap_ua_w_k", |p: &M| p.hvac.evap_ua_w_k, 0.0, 100000.0, "evaporator conductance to the air [src: MathWorks example]"),
        num("hvac.t_evap_c", |p: &M| p.hvac.t_evap_c, -10.0, 20.0, "refrigerant evaporating temperature"),
        num("hvac.evap_q_max_w", |p: &M| p.hvac.evap_q_max_w, 0.0, 100000.0, "compressor capacity [src: Fayazbakhsh & Bahrami]"),
        num("hvac.evap_c_j_k", |p: &M| p.hvac.evap_c_j_k, 10.0, 1000000.0, "evaporator core heat capacity: 1.6 kg Al + refrigerant + film [eng]"),
        num("hvac.evap_hold_tau_s", |p: &M| p.hvac.evap_hold_tau_s, 1.0, 600.0, "refrigerant side pulls the coil to t_evap_c in this time [eng]"),
        num("hvac.duct_c_j_k", |p: &M| p.hvac.duct_c_j_k, 10.0, 1000000.0, "HVAC case and ducts: ≈ 1.5 kg polypropylene [eng]"),
        num("hvac.duct_ua_w_k", |p: &M| p.hvac.duct_ua_w_k, 0.0, 10000.0, "their conductance to the supply air: ≈ 1 m² at 15 W/m²K [eng]"),
        num("hvac.defrost_share", |p: &M| p.hvac.defrost_share, 0.0, 1.0, "auto, heating (floor mode): discharge share through the defroster onto the windshield [eng: Ford manuals' 'a small amount']"),
        num("hvac.defrost_slot_w_m", |p: &M| p.hvac.defrost_slot_w_m, 0.002, 0.1, "defroster nozzle slot width (Martin 1977 slot jet) [eng]"),
        num("hvac.defrost_slot_len_m", |p: &M| p.hvac.defrost_slot_len_m, 0.1, 3.0, "defroster nozzles' total length across the dashboard [eng]"),
        num("hvac.heater_ua_w_k", |p: &M| p.hvac.heater_ua_w_k, 0.0, 100000.0, "heater core conductance to the air [src: MathWorks example]"),
        num("hvac.coolant_c_w_k", |p: &M| p.hvac.coolant_c_w_k, 1.0, 100000.0, "heater-core coolant capacity rate"),
        num("hvac.cop_carnot_fraction", |p: &M| p.hvac.cop_carnot_fraction, 0.05, 1.0, "COP = fraction × Carnot(T_evap, T_amb + lift) [eng]"),
        num("hvac.t_cond_above_amb_k", |p: &M| p.hvac.t_cond_above_amb_k, 1.0, 60.0, "condensing temperature above ambient"),
        num("hvac.cop_min", |p: &M| p.hvac.cop_min, 0.1, 20.0, "lowest compressor COP"),
        num("hvac.cop_max", |p: &M| p.hvac.cop_max, key("hvac.cop_min"), 20.0, "highest compressor COP"),
        other("control.mode", Type::Choice(&["manual", "auto", "ideal", "off"]), "climate control: manual dials, auto (the set-point), ideal, or off"),
        num("control.setpoint_c", |p: &M| p.control.setpoint_c, 10.0, 35.0, "auto set-point; T_comf of the ideal mode"),
        num("control.kp_per_k", |p: &M| p.control.kp_per_k, 0.0, 100.0, "K of discharge per K of cabin error"),
        num("control.ki_per_k_s", |p: &M| p.control.ki_per_k_s, 0.0, 10.0, "auto: integral gain, K of discharge per K·s of cabin error"),
        num("control.ambient_gain", |p: &M| p.control.ambient_gain, 0.0, 5.0, "K per K of set-point above ambient"),
        num("control.discharge_min_c", |p: &M| p.control.discharge_min_c, -20.0, 40.0, "auto: the lowest target discharge temperature (TAO)"),
        num("control.discharge_max_c", |p: &M| p.control.discharge_max_c, key("control.discharge_min_c"), 100.0, "auto: the highest target discharge temperature"),
        num("control.fan_min_kg_s", |p: &M| p.control.fan_min_kg_s, 0.0, key("hvac.fan_max_kg_s"), "auto: the lowest blower flow it uses"),
        num("control.fan_max_kg_s", |p: &M| p.control.fan_max_kg_s, key("control.fan_min_kg_s"), key("hvac.fan_max_kg_s"), "auto: the highest blower flow it uses"),
        num("control.fan_low_dt_k", |p: &M| p.control.fan_low_dt_k, 0.0, 50.0, "auto: blower at minimum while |TAO − T_cabin| < this, K"),
        num("control.fan_full_dt_k", |p: &M| p.control.fan_full_dt_k, key_plus("control.fan_low_dt_k", 0.1), 100.0, "auto: blower full from |TAO − T_cabin| = this, K (cooling)"),
        num("control.fan_full_heat_dt_k", |p: &M| p.control.fan_full_heat_dt_k, key_plus("control.fan_low_dt_k", 0.1), 100.0, "the same when heating (warmer air before more fresh air)"),
        num("control.blower_warm_c", |p: &M| p.control.blower_warm_c, 20.0, 100.0, "auto, heating: blower at minimum until the coolant/heater loop nears this, °C [src: Lincoln 1994 49 °C; Nissan 56 °C]"),
        num("control.ac_lockout_c", |p: &M| p.control.ac_lockout_c, -40.0, 40.0, "auto: no compressor below this ambient"),
        num("control.cool_deadband_k", |p: &M| p.control.cool_deadband_k, 0.0, 20.0, "auto: compressor cools when TAO < intake − this; EV heater off while TAO < coil outlet + this"),
        num("control.rh_max", |p: &M| p.control.rh_max, 0.1, 1.0, "auto: dehumidify above this cabin RH"),
        num("control.fog_margin_k", |p: &M| p.control.fog_margin_k, 0.0, 20.0, "auto: defog when cabin dew point > windshield − this"),
        other("control.auto_recirc", Type::Choice(&["enthalpy", "dry_bulb"]), "auto, cooling: recirculate while outside air's enthalpy > the cabin's (ASHRAE 90.1 differential enthalpy), or while ambient > set-point + auto_recirc_above_k"),
        num("control.auto_recirc_above_k", |p: &M| p.control.auto_recirc_above_k, -1.0, 50.0, "auto, auto_recirc = \"dry_bulb\": recirculate when ambient > set-point + this (−1: never)"),
        num("control.auto_recirc_below_k", |p: &M| p.control.auto_recirc_below_k, -1.0, 50.0, "auto: partial recirculation while heating when ambient < set-point − this, in full 2 K below it (−1: never)"),
        num("control.cold_recirc_band_k", |p: &M| p.control.cold_recirc_band_k, 0.1, 20.0, "auto: recirculation reaches hvac.recirc_fraction with this much fogging slack beyond fog_margin_k [eng]"),
        num("control.pulldown_s", |p: &M| p.control.pulldown_s, 1.0, 100000.0, "ideal: pull-down time t_p"),
        num("control.ideal_heat_max_w", |p: &M| p.control.ideal_heat_max_w, 0.0, 100000.0, "ideal: heating bound (cooling: evap_q_max_w)"),
        other("convection.model", Type::Choice(&["constant", "fayazbakhsh", "flat_plate_thesis", "flat_plate"]), "outside convection correlation"),
        num("convection.h_const_w_m2k", |p: &M| p.convection.h_const_w_m2k, 0.1, 500.0, "the constant model (thesis 20; MathWorks 40)"),
        num("convection.wind_mps", |p: &M| p.convection.wind_mps, 0.0, 50.0, "wind speed at the car, ≈ 1.5 m (the air over the body is the wind's velocity less the vehicle's)"),
        num("convection.wind_from_deg", |p: &M| p.convection.wind_from_deg, 0.0, 360.0, "where the wind blows from, ° from north"),
        opt("convection.length_m", |p: &M| p.convection.length_m, 0.05, 10.0, "flat_plate's plate length, m; absent: vehicle.length_m"),
        opt("convection.nu_m2_s", |p: &M| p.convection.nu_m2_s, 1e-6, 0.0001, "air kinematic viscosity, m²/s; absent: the ambient's (Sutherland's μ over its density)"),
        opt("convection.k_air_w_mk", |p: &M| p.convection.k_air_w_mk, 0.01, 0.1, "thermal conductivity of air; absent: the ambient's (Sutherland)"),
        num("convection.prandtl", |p: &M| p.convection.prandtl, 0.5, 1.0, "Prandtl number of air"),
        num("convection.re_crit", |p: &M| p.convection.re_crit, 10000.0, 10000000.0, "flat_plate transition; its mixed constant A follows from it"),
        num("convection.h_floor_thesis_w_m2k", |p: &M| p.convection.h_floor_thesis_w_m2k, 0.0, 50.0, "flat_plate_thesis floor (Simscape)"),
        other("convection.natural", Type::Choice(&["walton", "constant"]), "flat_plate's free film, added to the forced one as cubes: Walton's by each skin's tilt and excess over the air, or h_natural_w_m2k"),
        num("convection.h_natural_w_m2k", |p: &M| p.convection.h_natural_w_m2k, 0.0, 50.0, "flat_plate's free film under natural = \"constant\""),
        other("sun.enabled", Type::Bool, "sun on the vehicle at all"),
        num("sun.latitude_deg", |p: &M| p.sun.latitude_deg, -90.0, 90.0, "latitude, north positive"),
        num("sun.longitude_deg", |p: &M| p.sun.longitude_deg, -180.0, 180.0, "longitude, east positive"),
        num("sun.utc_offset_h", |p: &M| p.sun.utc_offset_h, -14.0, 14.0, "local standard time minus UTC"),
        num("sun.day_of_year", |p: &M| p.sun.day_of_year as f64, 1.0, 366.0, "day of the year, 1 = January 1").whole(),
        num("sun.clock_time_h", |p: &M| p.sun.clock_time_h, 0.0, 24.0, "local standard time at the start"),
        num("sun.tau_b", |p: &M| p.sun.tau_b, 0.1, 2.0, "ASHRAE 2009 clear-sky beam optical depth (default: Phoenix July, fitted to its TMY3 clear day)"),
        num("sun.tau_d", |p: &M| p.sun.tau_d, 0.5, 5.0, "ASHRAE clear-sky diffuse optical depth"),
        num("sun.ground_reflectance", |p: &M| p.sun.ground_reflectance, 0.0, 1.0, "albedo of the ground"),
        other("sun.model", Type::Choice(&["clear_sky", "fixed"]), "clear_sky, or fixed (a test cell's overhead lamps)"),
        num("sun.fixed_w_m2", |p: &M| p.sun.fixed_w_m2, 0.0, 1500.0, "fixed: beam straight down, W/m² (EPA SC03/AC17: 850)"),
        other("sun.shaded", Type::Bool, "parked in shade: no beam, the diffuse sky only"),
        other("vehicle.powertrain", Type::Choice(&["ice", "ev"]), "combustion engine (ice) or electric (ev)"),
        num("vehicle.mass_kg", |p: &M| p.vehicle.mass_kg, 100.0, 50000.0, "test mass"),
        num("vehicle.drag_coefficient", |p: &M| p.vehicle.drag_coefficient, 0.05, 2.0, "aerodynamic drag coefficient"),
        num("vehicle.frontal_area_m2", |p: &M| p.vehicle.frontal_area_m2, 0.3, 15.0, "frontal area"),
        num("vehicle.length_m", |p: &M| p.vehicle.length_m, 1.0, 25.0, "overall length: D-segment sedans 4.6–4.9 m [eng]"),
        num("vehicle.rolling_resistance", |p: &M| p.vehicle.rolling_resistance, 0.0, 0.1, "rolling resistance coefficient"),
        opt("vehicle.air_density_kg_m3", |p: &M| p.vehicle.air_density_kg_m3, 0.3, 2.0, "air density for the road load; absent: the ambient's (t_c, rh, p_pa)"),
        num("vehicle.wheel_radius_m", |p: &M| p.vehicle.wheel_radius_m, 0.1, 1.5, "rolling radius of the wheels"),
        other("vehicle.gear_ratios", Type::List("positive ratios, first gear first"), "gearbox ratios, first gear first"),
        num("vehicle.final_drive", |p: &M| p.vehicle.final_drive, 0.5, 20.0, "final drive ratio"),
        other("vehicle.upshift_kmh", Type::List("positive and increasing, one fewer than the gears"), "speeds of the upshifts, one fewer than the gears"),
        num("vehicle.downshift_hysteresis_kmh", |p: &M| p.vehicle.downshift_hysteresis_kmh, 0.0, 50.0, "a downshift comes this far below its upshift"),
        num("vehicle.idle_rpm", |p: &M| p.vehicle.idle_rpm, 100.0, 3000.0, "engine idle speed"),
        num("vehicle.drivetrain_eff", |p: &M| p.vehicle.drivetrain_eff, 0.1, 1.0, "drivetrain efficiency, wheel to shaft"),
        num("vehicle.regen_eff", |p: &M| p.vehicle.regen_eff, 0.0, 1.0, "EV: share of the braking energy recovered"),
        num("vehicle.ev_aux_w", |p: &M| p.vehicle.ev_aux_w, 0.0, 10000.0, "EV non-HVAC electrical load"),
        num("vehicle.cg_height_m", |p: &M| p.vehicle.cg_height_m, 0.1, 3.0, "height of the centre of gravity"),
        num("vehicle.wheelbase_m", |p: &M| p.vehicle.wheelbase_m, 1.0, 10.0, "wheelbase"),
        num("vehicle.track_m", |p: &M| p.vehicle.track_m, 0.5, 3.0, "track width"),
        num("vehicle.front_weight_fraction", |p: &M| p.vehicle.front_weight_fraction, 0.1, 0.9, "share of the weight on the front axle"),
        num("vehicle.pitch_deg_per_mps2", |p: &M| p.vehicle.pitch_deg_per_mps2, 0.0, 10.0, "body pitch per longitudinal acceleration, for the 3D view"),
        num("vehicle.roll_deg_per_mps2", |p: &M| p.vehicle.roll_deg_per_mps2, 0.0, 10.0, "body roll per lateral acceleration, for the 3D view"),
        num("vehicle.body_tau_s", |p: &M| p.vehicle.body_tau_s, 0.0, 10.0, "lag of the body attitude, for the 3D view"),
        opt("engine.t_coolant_init_c", |p: &M| p.engine.t_coolant_init_c, -50.0, 120.0, "coolant at the start, °C; absent: ambient (cold start); at most 120 °C, the lowest boiling point engine.coolant_boil_c allows"),
        num("engine.coolant_capacity_j_k", |p: &M| p.engine.coolant_capacity_j_k, 1000.0, 10000000.0, "heat capacity of the coolant loop"),
        num("engine.thermostat_c", |p: &M| p.engine.thermostat_c, 40.0, 120.0, "thermostat opening temperature; at most 120 °C, the lowest boiling point engine.coolant_boil_c allows"),
        num("engine.radiator_w_k", |p: &M| p.engine.radiator_w_k, 0.0, 100000.0, "radiator conductance to the ambient air, thermostat fully open: sheds open · this · (T_coolant − T_amb) [eng: ≈ 60 kW at 60 K]"),
        num("engine.thermostat_band_k", |p: &M| p.engine.thermostat_band_k, 1.0, 50.0, "the coolant's rise over thermostat_c that opens the thermostat fully [eng: wax elements 10–15 K]"),
        num("engine.coolant_boil_c", |p: &M| p.engine.coolant_boil_c, 120.0, 150.0, "boiling point of the coolant under its cap (50/50 glycol, 15 psi: 129 °C); past it the coolant boils off what the radiator cannot shed"),
        num("engine.coolant_fraction", |p: &M| p.engine.coolant_fraction, 0.0, 1.0, "share of fuel power to the coolant"),
        num("engine.idle_fuel_w", |p: &M| p.engine.idle_fuel_w, 0.0, 100000.0, "fuel power at idle (≈ 0.8 L/h)"),
        num("engine.eta_marginal", |p: &M| p.engine.eta_marginal, 0.05, 0.6, "marginal efficiency: fuel for extra shaft power"),
        num("engine.lhv_j_kg", |p: &M| p.engine.lhv_j_kg, 1000000.0, 150000000.0, "lower heating value of the fuel"),
        num("engine.fuel_density_kg_l", |p: &M| p.engine.fuel_density_kg_l, 0.1, 1.5, "fuel density"),
        num("engine.alternator_eff", |p: &M| p.engine.alternator_eff, 0.1, 1.0, "alternator efficiency (blower power from fuel)"),
        num("engine.exhaust_area_m2", |p: &M| p.engine.exhaust_area_m2, 0.0, 2.0, "area of the tunnel over the exhaust [eng]; at most 2 m², half a car's floor pan (with 100 W/(m²·K) its 200 W/K of a 400 °C pipe boiled the cabin air)"),
        num("engine.exhaust_u_w_m2k", |p: &M| p.engine.exhaust_u_w_m2k, 0.0, 15.0, "heat transfer coefficient of the exhaust tunnel; at most 15 W/(m²·K), a bare steel floor between forced films (insulated tunnels are ~2)"),
        num("engine.engine_area_m2", |p: &M| p.engine.engine_area_m2, 0.0, 2.0, "area of the firewall [eng]; at most 2 m², a firewall and toe board wall to wall (with 10 m² and 100 W/(m²·K) the engine boiled the cabin air)"),
        num("engine.engine_u_w_m2k", |p: &M| p.engine.engine_u_w_m2k, 0.0, 15.0, "heat transfer coefficient of the firewall; at most 15 W/(m²·K), bare steel between forced films (insulated firewalls are ~2)"),
        other("ev.heater", Type::Choice(&["ptc", "heat_pump"]), "the EV's cabin heater: ptc or heat_pump"),
        num("ev.t_supply_c", |p: &M| p.ev.t_supply_c, 20.0, 120.0, "heater loop supply to the heater core"),
        num("ev.heater_q_max_w", |p: &M| p.ev.heater_q_max_w, 0.0, 100000.0, "the EV heater's largest heat output"),
        other("ev.heat_pump_cop", Type::List("[t_c, cop] pairs, ascending in t_c, 0.5 ≤ cop ≤ 10"), "heat pump COP by ambient °C, [t_c, cop] pairs, at full capacity [src: Qin et al. 2014; doi:10.1177/1687814019845806]"),
        num("ev.loop_c_j_k", |p: &M| p.ev.loop_c_j_k, 100.0, 10000000.0, "heater loop: 2.5 L of 50 % glycol, heater, pipes, core [eng]"),
        num("ev.loop_hold_tau_s", |p: &M| p.ev.loop_hold_tau_s, 1.0, 3600.0, "the heater's control pulls the loop to t_supply_c in this time [eng]"),
        num("ev.ptc_tau_s", |p: &M| p.ev.ptc_tau_s, MIN_CAPACITY_TAU_S, 3600.0, "capacity rise after switching on: PTC in seconds [eng]").why(TAU_WHY),
        num("ev.heat_pump_tau_s", |p: &M| p.ev.heat_pump_tau_s, MIN_CAPACITY_TAU_S, 3600.0, "heat pump: minutes to build up its pressures [eng]").why(TAU_WHY),
        num("condensation.lewis", |p: &M| p.condensation.lewis, 0.5, 1.5, "Le of water vapour in air [src: Incropera & DeWitt A.4, A.8]"),
        num("condensation.fog_film_g_m2", |p: &M| p.condensation.fog_film_g_m2, 0.0, 1000.0, "a film above this counts as fogged [eng]"),
        num("condensation.risk_margin_k", |p: &M| p.condensation.risk_margin_k, 0.0, 20.0, "fogging risk: glass within this of the dew point [eng]"),
        num("comfort.met", |p: &M| p.comfort.met, 0.8, 4.0, "metabolic rate, met: ISO 7730 \"sedentary activity\" [src]"),
        num("comfort.work_met", |p: &M| p.comfort.work_met, 0.0, key("comfort.met"), "external work, met"),
        opt("comfort.clo", |p: &M| p.comfort.clo, 0.0, 2.0, "clothing, clo; absent: from the ambient (ASHRAE 55)"),
        num("comfort.air_speed_m_s", |p: &M| p.comfort.air_speed_m_s, 0.0, 1.0, "air speed at the occupant, m/s [eng]; PMV adds the body's movement, 0.3 (met − 1)"),
        other("radiation.sky_model", Type::Choice(&["berdahl_martin", "clark_allen"]), "sky long-wave model: berdahl_martin [src: Berdahl & Martin 1984] or clark_allen"),
        num("radiation.sky_cover_tenths", |p: &M| p.radiation.sky_cover_tenths, 0.0, 10.0, "opaque cloud 0..10: the sky's long wave (Walton, as EnergyPlus) and the clear-sky sun (Kasten & Czeplak 1980)"),
        num("radiation.emissivity_paint", |p: &M| p.radiation.emissivity_paint, 0.0, 1.0, "painted panels, outside [src]"),
        num("radiation.emissivity_glass", |p: &M| p.radiation.emissivity_glass, 0.0, 1.0, "soda-lime glass, both faces [src]"),
        num("radiation.emissivity_interior", |p: &M| p.radiation.emissivity_interior, 0.0, 1.0, "trim, seats: the panels' inner faces and the interior mass [eng]"),
        num("radiation.t_ground_above_air_k", |p: &M| p.radiation.t_ground_above_air_k, -30.0, 60.0, "road above the air (sunlit asphalt 10–20) [eng]"),
        num("glazing.refractive_index", |p: &M| p.glazing.refractive_index, 1.2, 2.5, "soda-lime glass [src: Duffie & Beckman]"),
    ]);
    v
}

/// The constraints between keys that no one range states.
fn joints() -> Vec<Joint<ModelParams>> {
    let mut v = vec![
        Joint {
            keys: vec!["cabin.t_init_c".into(), "ambient.p_pa".into()],
            rule: "cabin.t_init_c below the boiling point of water at ambient.p_pa \
                   (99.97 °C at 101325 Pa, 81.3 °C at 50000 Pa)"
                .into(),
            check: Box::new(|p: &M, set: &dyn Fn(&str) -> bool| {
                let Some(t) = p.cabin.t_init_c else {
                    return Ok(());
                };
                let pa = p.ambient.p_pa;
                // Moist air holds water as vapour only below the boiling point, where the
                // saturation pressure reaches the total pressure (ASHRAE Fundamentals ch. 1).
                let boil = super::psychro::dew_point_c(pa);
                if t < boil {
                    return Ok(());
                }
                let n = crate::check::shown;
                Err(if set("ambient.p_pa") && !set("cabin.t_init_c") {
                    let need = super::psychro::p_ws_exact_pa(t);
                    format!(
                        "ambient.p_pa = {}: water boils at {:.1} °C there, below cabin.t_init_c \
                         = {}; set ambient.p_pa above {:.0}, or lower cabin.t_init_c",
                        n(pa),
                        boil,
                        n(t),
                        need.ceil()
                    )
                } else {
                    format!(
                        "cabin.t_init_c = {}: water boils at {:.1} °C at ambient.p_pa = {}; set \
                         cabin.t_init_c below {:.1}, or raise ambient.p_pa",
                        n(t),
                        boil,
                        n(pa),
                        boil
                    )
                })
            }),
        },
        Joint {
            keys: vec!["vehicle.gear_ratios".into()],
            rule: "vehicle.gear_ratios: at least one, each positive".into(),
            check: Box::new(|p: &M, _: &dyn Fn(&str) -> bool| {
                let g = &p.vehicle.gear_ratios;
                if g.is_empty() || g.iter().any(|g| !(g.is_finite() && *g > 0.0)) {
                    return Err(format!(
                        "vehicle.gear_ratios = {g:?}: needs at least one positive ratio"
                    ));
                }
                Ok(())
            }),
        },
        Joint {
            keys: vec!["vehicle.upshift_kmh".into(), "vehicle.gear_ratios".into()],
            rule: "vehicle.upshift_kmh: one speed fewer than vehicle.gear_ratios has ratios, \
                   positive and increasing"
                .into(),
            check: Box::new(|p: &M, _: &dyn Fn(&str) -> bool| {
                let (up, g) = (&p.vehicle.upshift_kmh, &p.vehicle.gear_ratios);
                if up.len() + 1 != g.len() {
                    return Err(format!(
                        "vehicle.upshift_kmh = {up:?}: needs {} speeds for the {} gears of vehicle.gear_ratios",
                        g.len() - 1,
                        g.len()
                    ));
                }
                if up.windows(2).any(|w| w[1] <= w[0]) || up.iter().any(|v| *v <= 0.0) {
                    return Err(format!(
                        "vehicle.upshift_kmh = {up:?}: must be positive and increasing"
                    ));
                }
                Ok(())
            }),
        },
        Joint {
            keys: vec!["ev.heat_pump_cop".into()],
            rule: "ev.heat_pump_cop: [t_c, cop] pairs, at least one, ascending in t_c, \
                   0.5 ≤ cop ≤ 10"
                .into(),
            check: Box::new(|p: &M, _: &dyn Fn(&str) -> bool| {
                let c = &p.ev.heat_pump_cop;
                if c.is_empty()
                    || c.windows(2).any(|w| w[1][0] <= w[0][0])
                    || c.iter()
                        .any(|p| !(p[1] >= 0.5 && p[1] <= 10.0 && p[0].is_finite()))
                {
                    return Err(format!(
                        "ev.heat_pump_cop = {c:?}: needs [t_c, cop] pairs ascending in t_c with \
                         0.5 ≤ cop ≤ 10"
                    ));
                }
                Ok(())
            }),
        },
    ];
    for (i, name) in SURFACE_NAMES.iter().enumerate() {
        let a = format!("surfaces.{name}.absorptivity");
        let t = format!("surfaces.{name}.transmissivity");
        v.push(Joint {
            keys: vec![a.clone(), t.clone()],
            rule: format!("{a} + transmissivity at most 1 (the rest is reflected)"),
            check: Box::new(move |p: &M, set: &dyn Fn(&str) -> bool| {
                let s = p.surfaces.as_array()[i];
                let sum = s.absorptivity + s.transmissivity;
                if sum <= 1.0 {
                    return Ok(());
                }
                let n = crate::check::shown;
                // Name the one the user set (the transmissivity when both or neither).
                let (k, x, other, y) = if set(&a) && !set(&t) {
                    (&a, s.absorptivity, &t, s.transmissivity)
                } else {
                    (&t, s.transmissivity, &a, s.absorptivity)
                };
                Err(format!(
                    "{k} = {}: with {other} = {} the surface would absorb and pass {} of the \
                     sun (at most 1); set {k} to at most {}, or lower {other}",
                    n(x),
                    n(y),
                    crate::check::rounded(sum),
                    crate::check::rounded(1.0 - y)
                ))
            }),
        });
    }
    v.push(Joint {
        keys: SURFACE_NAMES
            .iter()
            .map(|n| format!("surfaces.{n}.transmissivity"))
            .chain(["glazing.refractive_index".to_string()])
            .collect(),
        rule: "surfaces.NAME.transmissivity at most what a pane of glazing.refractive_index \
               passes at normal incidence (0.917 at 1.526)"
            .into(),
        check: Box::new(|p: &M, _: &dyn Fn(&str) -> bool| {
            let g = &p.glazing;
            for (name, s) in SURFACE_NAMES.iter().zip(p.surfaces.as_array()) {
                if s.transmissivity > 0.0
                    && AngularGlass::new(g, s.transmissivity, s.absorptivity).is_none()
                {
                    return Err(format!(
                        "surfaces.{name}.transmissivity = {}: no pane of refractive index {} \
                         transmits that much at normal incidence",
                        s.transmissivity, g.refractive_index
                    ));
                }
            }
            Ok(())
        }),
    });
    v
}
