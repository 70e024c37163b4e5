//! The FMU's variables, listed once: the modelDescription.xml is written from this table and
//! the getters and setters read it, so a name, a unit and a value reference cannot drift
//! apart.

use cabin::config::Config;
use cabin::engine::{Engine, Signals};
use cabin::physics::control::ControlMode;
use cabin::physics::load::Load;
use cabin::physics::surface::{N_SURF, SURFACE_NAMES};
use cabin::physics::vehicle::Powertrain;
use std::fmt::Write;

/// The value reference of the independent variable (`time`).
pub const VR_TIME: u32 = 0;
/// The string parameters: a config file's path, and `KEY=VALUE` overrides.
pub const VR_CONFIG: u32 = 1;
pub const VR_SET: u32 = 2;

/// The inputs, by value reference.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Input {
    Speed,
    Accel,
    Grade,
    Heading,
    AmbientT,
    AmbientRh,
    Sun,
    Mode,
    Setpoint,
    Fan,
    Heat,
    Recirc,
    Ac,
    Dni,
    Dhi,
}

impl Input {
    /// In value-reference order; the irradiances came last, so the others kept theirs.
    pub const ALL: [Input; 15] = [
        Input::Speed,
        Input::Accel,
        Input::Grade,
        Input::Heading,
        Input::AmbientT,
        Input::AmbientRh,
        Input::Sun,
        Input::Mode,
        Input::Setpoint,
        Input::Fan,
        Input::Heat,
        Input::Recirc,
        Input::Ac,
        Input::Dni,
        Input::Dhi,
    ];

    /// First input's value reference; the others follow in [`Input::ALL`]'s order.
    pub const VR0: u32 = 10;

    pub fn vr(self) -> u32 {
        Self::VR0 + self as u32
    }

    pub fn from_vr(vr: u32) -> Option<Input> {
        Self::ALL.get(vr.checked_sub(Self::VR0)? as usize).copied()
    }

    /// Its type, name, unit, range and description.
    pub fn info(
        self,
    ) -> (
        Ty,
        &'static str,
        &'static str,
        Option<(f64, f64)>,
        &'static str,
    ) {
        match self {
            Input::Speed => (
                Ty::Float64,
                "speed_mps",
                "m/s",
                Some((0.0, 100.0)),
                "Vehicle speed at the communication point (followed through the step by accel_mps2 when that is set; else the step ramps from the last point's speed to this one)",
            ),
            Input::Accel => (
                Ty::Float64,
                "accel_mps2",
                "m/s2",
                Some((-20.0, 20.0)),
                "Longitudinal acceleration over the step, positive speeding up (traction power, engine heat); never set: the slope of the speed's ramp from the last point's speed",
            ),
            Input::Grade => (
                Ty::Float64,
                "grade",
                "1",
                Some((-1.0, 1.0)),
                "Road grade, rise over run, positive uphill",
            ),
            Input::Heading => (
                Ty::Float64,
                "heading_deg",
                "deg",
                Some((-360.0, 360.0)),
                "Vehicle heading, degrees counter-clockwise from east (the sun on each surface)",
            ),
            Input::AmbientT => (
                Ty::Float64,
                "t_amb_c",
                "degC",
                Some((-40.0, 55.0)),
                "Outside air dry-bulb temperature (config key ambient.t_c)",
            ),
            Input::AmbientRh => (
                Ty::Float64,
                "rh_amb",
                "1",
                Some((0.0, 1.0)),
                "Outside air relative humidity, 0..1 (config key ambient.rh)",
            ),
            Input::Sun => (
                Ty::Boolean,
                "sun_on",
                "",
                None,
                "Sun on (the configured clear sky or fixed sun, or dni_w_m2 and dhi_w_m2 when given) or off: no sun at all, whatever the irradiances (config key sun.enabled)",
            ),
            Input::Mode => (
                Ty::Mode,
                "control_mode",
                "",
                None,
                "Climate control: manual, auto (holds setpoint_c), ideal, off (control.mode)",
            ),
            Input::Setpoint => (
                Ty::Float64,
                "setpoint_c",
                "degC",
                Some((10.0, 35.0)),
                "Cabin temperature the automatic controller holds (control.setpoint_c)",
            ),
            Input::Fan => (
                Ty::Float64,
                "fan_kg_s",
                "kg/s",
                Some((0.0, 0.15)),
                "Blower air flow in manual mode, up to hvac.fan_max_kg_s (hvac.fan_kg_s)",
            ),
            Input::Heat => (
                Ty::Float64,
                "heat",
                "1",
                Some((0.0, 1.0)),
                "Heat dial in manual mode, 0 cold .. 1 full heat (hvac.heat)",
            ),
            Input::Recirc => (
                Ty::Boolean,
                "recirc",
                "",
                None,
                "Recirculation on (hvac.recirc)",
            ),
            Input::Ac => (
                Ty::Boolean,
                "ac",
                "",
                None,
                "AC (compressor) switch in manual mode (hvac.ac)",
            ),
            Input::Dni => (
                Ty::Float64,
                "dni_w_m2",
                "W/m2",
                Some((NOT_GIVEN, 1500.0)),
                "Direct normal irradiance (on a plane facing the sun), in place of the [sun] model's beam: the sun's position stays the config's (sun.latitude_deg, day_of_year, clock_time_h, advancing with time; straight overhead for sun.model=fixed), the beam counts only while the sun is above the horizon, and each surface takes it by its angle to the sun and heading_deg; sun_on=false switches all sun off. Negative (the start value, -1): the configured clear-sky or fixed beam",
            ),
            Input::Dhi => (
                Ty::Float64,
                "dhi_w_m2",
                "W/m2",
                Some((NOT_GIVEN, 1000.0)),
                "Diffuse horizontal irradiance (the sky's, on a horizontal plane), in place of the [sun] model's diffuse: each surface takes it by its tilt (ASHRAE HOF ch. 14), and the ground reflects dni_w_m2 x sin(altitude) + dhi_w_m2; sun_on=false switches all sun off. Negative (the start value, -1): the configured clear-sky diffuse",
            ),
        }
    }

    /// Its start value: the built-in default, as `cabin play` runs without a config.
    pub fn start(self, cfg: &Config) -> String {
        let b = |v: bool| v.to_string();
        match self {
            Input::Speed | Input::Accel | Input::Grade => "0".into(),
            Input::Heading => num(cfg.route.heading_deg),
            Input::AmbientT => num(cfg.model.ambient.t_c),
            Input::AmbientRh => num(cfg.model.ambient.rh),
            Input::Sun => b(cfg.model.sun.enabled),
            Input::Mode => mode_value(cfg.model.control.mode).to_string(),
            Input::Setpoint => num(cfg.model.control.setpoint_c),
            Input::Fan => num(cfg.model.hvac.fan_kg_s),
            Input::Heat => num(cfg.model.hvac.heat),
            Input::Recirc => b(cfg.model.hvac.recirc),
            Input::Ac => b(cfg.model.hvac.ac),
            Input::Dni | Input::Dhi => num(NOT_GIVEN),
        }
    }
}

/// The irradiance inputs' start value, W/m²: any negative value means not given (the
/// config's sun holds).
pub const NOT_GIVEN: f64 = -1.0;

/// An enumeration value of a control mode: 1.. in [`ControlMode::ALL`]'s order.
pub fn mode_value(m: ControlMode) -> i64 {
    ControlMode::ALL.iter().position(|&x| x == m).unwrap_or(0) as i64 + 1
}

pub fn mode_of(v: i64) -> Option<ControlMode> {
    ControlMode::ALL
        .get(usize::try_from(v.checked_sub(1)?).ok()?)
        .copied()
}

/// A variable's type as the FMU stores it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Ty {
    Float64,
    Boolean,
    /// The control mode, an Enumeration (read and written as Int64).
    Mode,
}

/// Where an output comes from.
#[derive(Debug, Clone, Copy)]
pub enum Src {
    Signal(fn(&Signals) -> f64),
    Surface(usize),
    Skin(usize),
    Load(Load),
    Energy(fn(&Engine) -> f64),
    Flag(fn(&Signals) -> bool),
}

/// An output: name, unit, source, description.
#[derive(Debug, Clone)]
pub struct Output {
    pub vr: u32,
    pub name: String,
    pub unit: &'static str,
    pub src: Src,
    pub description: String,
}

impl Output {
    pub fn is_bool(&self) -> bool {
        matches!(self.src, Src::Flag(_))
    }

    /// Its value now (a flag as 0 or 1).
    pub fn value(&self, s: &Signals, e: &Engine) -> f64 {
        match self.src {
            Src::Signal(f) => f(s),
            Src::Surface(i) => s.out.t_surf_c[i],
            Src::Skin(i) => s.out.t_skin_c[i],
            Src::Load(l) => s.out.flows.loads[l],
            Src::Energy(f) => f(e),
            Src::Flag(f) => f64::from(u8::from(f(s))),
        }
    }
}

/// The first output's value reference.
pub const OUT_VR0: u32 = 100;

fn fuel_l(e: &Engine, kg: f64) -> f64 {
    if e.params().vehicle.powertrain == Powertrain::Ice {
        kg / e.params().engine.fuel_density_kg_l
    } else {
        0.0
    }
}

fn ev_kwh(e: &Engine, j: f64) -> f64 {
    if e.params().vehicle.powertrain == Powertrain::Ice {
        0.0
    } else {
        j / 3.6e6
    }
}

/// Every output, in value-reference order.
pub fn outputs() -> Vec<Output> {
    let mut v: Vec<(String, &'static str, Src, String)> = Vec::new();
    let mut add = |name: &str, unit: &'static str, src: Src, d: &str| {
        v.push((name.to_string(), unit, src, d.to_string()))
    };
    add(
        "t_cabin_c",
        "degC",
        Src::Signal(|s| s.t_cabin_c),
        "Cabin air temperature (one well-mixed node)",
    );
    add(
        "rh_cabin",
        "1",
        Src::Signal(|s| s.rh_cabin),
        "Cabin air relative humidity, 0..1 (over ice below 0 degC, as the saturation pressure: docs/model.md)",
    );
    add(
        "w_cabin_kg_kg",
        "kg/kg",
        Src::Signal(|s| s.w_cabin_kg_kg),
        "Cabin air humidity ratio, kg water per kg dry air",
    );
    add(
        "co2_ppm",
        "ppm",
        Src::Signal(|s| s.co2_ppm),
        "Cabin CO2 by volume",
    );
    add(
        "t_vent_c",
        "degC",
        Src::Signal(|s| s.t_vent_c),
        "Air temperature at the vents",
    );
    add(
        "rh_vent",
        "1",
        Src::Signal(|s| s.rh_vent),
        "Relative humidity at the vents, 0..1 (over ice below 0 degC)",
    );
    add(
        "t_dew_c",
        "degC",
        Src::Signal(|s| s.t_dew_c),
        "Cabin air dew point (a frost point below 0 degC)",
    );
    add(
        "t_mass_c",
        "degC",
        Src::Signal(|s| s.out.t_mass_c),
        "Interior mass (seats, dash, trim) temperature",
    );
    for (i, name) in SURFACE_NAMES.iter().enumerate().take(N_SURF) {
        add(
            &format!("t_{name}_c"),
            "degC",
            Src::Surface(i),
            &format!(
                "Inner surface temperature of the {}",
                name.replace('_', " ")
            ),
        );
        add(
            &format!("t_{name}_skin_c"),
            "degC",
            Src::Skin(i),
            &format!("Outer skin temperature of the {}", name.replace('_', " ")),
        );
    }
    for l in Load::ALL {
        let info = l.info();
        let what = if l == Load::Tot {
            "Sum of the nine cabin loads".to_string()
        } else {
            format!("Cabin load: {}", info.name)
        };
        add(
            info.column,
            "W",
            Src::Load(l),
            &format!("{what} (positive heats the cabin)"),
        );
    }
    add(
        "q_evap_w",
        "W",
        Src::Signal(|s| s.out.flows.q_evap_w),
        "Heat the evaporator takes from the air stream (>= 0)",
    );
    add(
        "q_heater_w",
        "W",
        Src::Signal(|s| s.out.flows.q_heater_w),
        "Heat the heater core gives the air stream (>= 0)",
    );
    add(
        "p_compressor_w",
        "W",
        Src::Signal(|s| s.out.flows.p_compressor_w),
        "Compressor power (belt-driven on an ICE: taken from the engine; EV: electric)",
    );
    add(
        "p_blower_w",
        "W",
        Src::Signal(|s| s.out.flows.p_blower_w),
        "Blower electric power",
    );
    add(
        "p_heater_w",
        "W",
        Src::Signal(|s| s.out.flows.p_heater_w),
        "Electric heater power (EV; 0 for a coolant heater core)",
    );
    add(
        "blower_flow_kg_s",
        "kg/s",
        Src::Signal(|s| s.out.fan_kg_s),
        "Blower air flow after its lag",
    );
    add(
        "recirc_frac",
        "1",
        Src::Signal(|s| s.out.recirc_frac),
        "Recirculated share of the intake air after the flap's lag, 0..1",
    );
    add(
        "t_coil_c",
        "degC",
        Src::Signal(|s| s.t_coil_c),
        "Evaporator core temperature",
    );
    add(
        "t_coolant_c",
        "degC",
        Src::Signal(|s| s.out.t_coolant_c),
        "Engine coolant temperature (EV: the heater loop's)",
    );
    add(
        "fuel_hvac_l",
        "L",
        Src::Energy(|e| fuel_l(e, e.model().integrated().fuel_hvac_kg_s)),
        "Fuel the HVAC has burnt so far (ICE; 0 for an EV)",
    );
    add(
        "fuel_traction_l",
        "L",
        Src::Energy(|e| fuel_l(e, e.model().integrated().fuel_traction_kg_s)),
        "Fuel driving has burnt so far without the HVAC (ICE; 0 for an EV)",
    );
    add(
        "ev_hvac_kwh",
        "kWh",
        Src::Energy(|e| ev_kwh(e, e.model().integrated().p_hvac_battery_w)),
        "Battery energy the HVAC has used so far (EV; 0 for an ICE)",
    );
    add(
        "ev_drive_kwh",
        "kWh",
        Src::Energy(|e| ev_kwh(e, e.model().integrated().p_drive_battery_w)),
        "Battery energy driving has used so far (EV; 0 for an ICE)",
    );
    add(
        "t_mrt_c",
        "degC",
        Src::Signal(|s| s.comfort.t_mrt_c),
        "Driver's mean radiant temperature",
    );
    add(
        "t_op_c",
        "degC",
        Src::Signal(|s| s.comfort.t_op_c),
        "Driver's operative temperature",
    );
    add(
        "pmv",
        "1",
        Src::Signal(|s| s.comfort.pmv),
        "Predicted mean vote, ISO 7730 (-3 cold .. +3 hot)",
    );
    add(
        "ppd_pct",
        "%",
        Src::Signal(|s| s.comfort.ppd_pct),
        "Predicted percentage dissatisfied, ISO 7730",
    );
    add(
        "distance_m",
        "m",
        Src::Signal(|s| s.distance_m),
        "Distance driven so far",
    );
    add(
        "compressor_on",
        "",
        Src::Flag(|s| s.out.ac),
        "Whether the compressor runs",
    );
    add(
        "fogged",
        "",
        Src::Flag(|s| s.fogged),
        "Whether a glass is fogged",
    );
    v.into_iter()
        .enumerate()
        .map(|(i, (name, unit, src, description))| Output {
            vr: OUT_VR0 + i as u32,
            name,
            unit,
            src,
            description,
        })
        .collect()
}

/// A number as the XML writes it (the shortest text that reads back the same).
fn num(x: f64) -> String {
    format!("{x:?}")
}

fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// Units the variables use, with their SI base units, factor and offset.
const UNITS: [(&str, &str); 15] = [
    ("s", r#"s="1""#),
    ("m", r#"m="1""#),
    ("m/s", r#"m="1" s="-1""#),
    ("m/s2", r#"m="1" s="-2""#),
    ("deg", r#"rad="1" factor="0.017453292519943295""#),
    ("degC", r#"K="1" offset="273.15""#),
    ("W", r#"kg="1" m="2" s="-3""#),
    ("W/m2", r#"kg="1" s="-3""#),
    ("kg/s", r#"kg="1" s="-1""#),
    ("kg/kg", r#"factor="1""#),
    ("1", r#"factor="1""#),
    ("ppm", r#"factor="1e-06""#),
    ("%", r#"factor="0.01""#),
    ("L", r#"m="3" factor="0.001""#),
    ("kWh", r#"kg="1" m="2" s="-2" factor="3600000""#),
];

/// The token `fmi3InstantiateCoSimulation` checks (the model's variables are this build's).
pub const TOKEN: &str = concat!("{cabin-fmu-", env!("CARGO_PKG_VERSION"), "-issue25}");

/// The modelIdentifier: the shared library is binaries/x86_64-linux/cabin.so.
pub const MODEL_IDENTIFIER: &str = "cabin";

/// modelDescription.xml for this build.
pub fn model_description() -> String {
    let cfg = Config::default();
    let mut x = String::new();
    let w = &mut x;
    let _ = writeln!(w, r#"<?xml version="1.0" encoding="UTF-8"?>"#);
    let _ = writeln!(
        w,
        r#"<fmiModelDescription fmiVersion="3.0" modelName="cabin" instantiationToken="{TOKEN}" description="Vehicle cabin heat balance and moist-air HVAC: cabin's own engine (the code of `cabin play`), driven by the importer's speed, road, weather and HVAC settings" generationTool="cabin-fmu {}" version="{}" variableNamingConvention="flat">"#,
        env!("CARGO_PKG_VERSION"),
        env!("CARGO_PKG_VERSION")
    );
    let _ = writeln!(
        w,
        r#"  <CoSimulation modelIdentifier="{MODEL_IDENTIFIER}" canHandleVariableCommunicationStepSize="true" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="false" canSerializeFMUState="false" hasEventMode="false" providesIntermediateUpdate="false"/>"#
    );
    let _ = writeln!(w, "  <UnitDefinitions>");
    for (name, base) in UNITS {
        let _ = writeln!(
            w,
            r#"    <Unit name="{}"><BaseUnit {base}/></Unit>"#,
            esc(name)
        );
    }
    let _ = writeln!(w, "  </UnitDefinitions>");
    let _ = writeln!(w, "  <TypeDefinitions>");
    let _ = writeln!(w, r#"    <EnumerationType name="ControlMode">"#);
    for m in ControlMode::ALL {
        let _ = writeln!(
            w,
            r#"      <Item name="{}" value="{}"/>"#,
            m.name(),
            mode_value(m)
        );
    }
    let _ = writeln!(w, "    </EnumerationType>");
    let _ = writeln!(w, "  </TypeDefinitions>");
    let _ = writeln!(w, "  <LogCategories>");
    let _ = writeln!(
        w,
        r#"    <Category name="logStatusError" description="Why a call returned fmi3Error: cabin's one-line message"/>"#
    );
    let _ = writeln!(
        w,
        r#"    <Category name="logStatusWarning" description="What the command line warns of: a parameter key or an input the control mode does not read"/>"#
    );
    let _ = writeln!(w, "  </LogCategories>");
    let _ = writeln!(
        w,
        r#"  <DefaultExperiment startTime="0" stopTime="1369" stepSize="1"/>"#
    );
    let _ = writeln!(w, "  <ModelVariables>");
    let _ = writeln!(
        w,
        r#"    <Float64 name="time" valueReference="{VR_TIME}" causality="independent" variability="continuous" unit="s" description="Simulation time"/>"#
    );
    let _ = writeln!(
        w,
        r#"    <String name="config" valueReference="{VR_CONFIG}" causality="structuralParameter" variability="fixed" initial="exact" description="Path of a cabin config.toml (its keys over the built-in defaults); empty: the defaults, as `cabin play` without --config"><Start value=""/></String>"#
    );
    let _ = writeln!(
        w,
        r#"    <String name="set" valueReference="{VR_SET}" causality="structuralParameter" variability="fixed" initial="exact" description="Config keys over the file, as `--set`: KEY=VALUE separated by ';' or newlines (e.g. ambient.t_c=35; vehicle.powertrain=ev)"><Start value=""/></String>"#
    );
    for i in Input::ALL {
        let (ty, name, unit, range, d) = i.info();
        let start = i.start(&cfg);
        let vr = i.vr();
        match ty {
            Ty::Float64 => {
                // The irradiances take any negative value as "not given" (a weather
                // record's −999): no lower bound an importer would hold them to.
                let range = range
                    .map(|(lo, hi)| match i {
                        Input::Dni | Input::Dhi => format!(r#" max="{}""#, num(hi)),
                        _ => format!(r#" min="{}" max="{}""#, num(lo), num(hi)),
                    })
                    .unwrap_or_default();
                let _ = writeln!(
                    w,
                    r#"    <Float64 name="{name}" valueReference="{vr}" causality="input" variability="continuous" unit="{}"{range} start="{start}" description="{}"/>"#,
                    esc(unit),
                    esc(d)
                );
            }
            Ty::Boolean => {
                let _ = writeln!(
                    w,
                    r#"    <Boolean name="{name}" valueReference="{vr}" causality="input" variability="discrete" start="{start}" description="{}"/>"#,
                    esc(d)
                );
            }
            Ty::Mode => {
                let _ = writeln!(
                    w,
                    r#"    <Enumeration name="{name}" valueReference="{vr}" declaredType="ControlMode" causality="input" variability="discrete" start="{start}" description="{}"/>"#,
                    esc(d)
                );
            }
        }
    }
    let outs = outputs();
    for o in &outs {
        let (vr, name, d) = (o.vr, &o.name, esc(&o.description));
        if o.is_bool() {
            let _ = writeln!(
                w,
                r#"    <Boolean name="{name}" valueReference="{vr}" causality="output" variability="discrete" description="{d}"/>"#
            );
        } else {
            let _ = writeln!(
                w,
                r#"    <Float64 name="{name}" valueReference="{vr}" causality="output" variability="continuous" unit="{}" description="{d}"/>"#,
                esc(o.unit)
            );
        }
    }
    let _ = writeln!(w, "  </ModelVariables>");
    let _ = writeln!(w, "  <ModelStructure>");
    for o in &outs {
        let _ = writeln!(w, r#"    <Output valueReference="{}"/>"#, o.vr);
    }
    for o in &outs {
        let _ = writeln!(w, r#"    <InitialUnknown valueReference="{}"/>"#, o.vr);
    }
    let _ = writeln!(w, "  </ModelStructure>");
    let _ = writeln!(w, "</fmiModelDescription>");
    x
}
