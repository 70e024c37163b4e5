//! EPA air-conditioning test procedures as one command each (`cabin procedure sc03|ac17`,
//! docs/cli.md): the same soak-then-drive run with the AC on and with it off, and the AC's
//! fuel (ICE) or battery-energy (EV) penalty between them.
//!
//! - SC03 (40 CFR 86.160): a 10-minute soak with the engine off in the cell (35 °C, 40 % RH,
//!   850 W/m² overhead), then the 596 s SC03 schedule. The engine is warm (preconditioned).
//! - AC17 (40 CFR 1066.845; Sciance et al., SAE 2013-01-0569): a 30-minute solar soak
//!   (25 °C, 50 grains ≈ 36 % RH, 850 W/m²), then SC03 followed by HWFET.
//!
//! Both runs switch `control.mode` from `off` to `auto` (set-point 22 °C, the regulation's
//! 72 °F for automatic systems) at the end of the soak; the AC-off run with the compressor
//! off (`hvac.ac = false`), so the two differ in the compressor alone and the penalty
//! ([`ac_fuel_penalty_pct`]) is the AC's, not the blower's.
//!
//! Checked against the rules' text where it could be read (16 Dec 2026): 40 CFR 86.160-00(a)
//! gives SC03's cell (95 °F, 100 grains, 850 W/m², cooling air proportional to speed), the
//! 10-minute engine-off soak and the AC running during the preconditioning drive, which these
//! runs leave out (they soak from the cell's air: docs/validation.md, case 3). The AC17 text
//! (40 CFR 86.167-17, 1066.845) could not be retrieved; its figures here are Sciance et al.'s
//! and SAE's 2014 account (manual systems start at full cold and high blower and go to the
//! midpoints at the first idle of SC03; automatic systems run at 72 °F).

use crate::config::{Config, ConfigBuilder, flatten};
use crate::cycle;
use crate::engine::Summary;
use crate::physics::control::ControlMode;
use crate::run::{Plan, Run};
use crate::settings::Setting;
use serde::Serialize;
use std::path::Path;

/// One procedure's definition.
pub struct Procedure {
    pub name: &'static str,
    pub climate: &'static str,
    pub soak_s: f64,
    pub drive: &'static str,
}

pub const PROCEDURES: [Procedure; 2] = [
    Procedure {
        name: "sc03",
        climate: "sc03",
        soak_s: 600.0,
        drive: "sc03",
    },
    Procedure {
        name: "ac17",
        climate: "ac17",
        soak_s: 1800.0,
        drive: "sc03+hwfet",
    },
];

/// What a procedure reports.
#[derive(Debug, Clone, Serialize)]
pub struct Report {
    pub procedure: String,
    pub cycle: String,
    pub powertrain: String,
    pub distance_km: f64,
    /// ICE: fuel over the drive with the AC off and on, L, and the AC's penalty.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub fuel_off_l: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub fuel_on_l: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub ac_fuel_l_per_100km: Option<f64>,
    /// EV: battery energy over the drive with the AC off and on, kWh.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub energy_off_kwh: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub energy_on_kwh: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub ac_kwh_per_100km: Option<f64>,
    /// The AC's penalty, %: of the AC-off fuel (ICE, [`ac_fuel_penalty_pct`]), or of the
    /// range (EV: 1 − E_off/E_on).
    pub ac_penalty_pct: f64,
    pub t_cabin_end_soak_c: f64,
    pub t_cabin_final_on_c: f64,
    /// What was run: the cell's climate preset and the air, sun and set-point it ran at
    /// (after the user's files and settings), the soak, and those files and settings.
    pub climate: String,
    pub t_amb_c: f64,
    pub rh_amb: f64,
    pub sun: String,
    pub setpoint_c: f64,
    pub soak_s: f64,
    pub overrides: Vec<String>,
}

/// The base config with the procedure's climate, then the user's files and settings.
fn config(p: &Procedure, files: &[std::path::PathBuf], sets: &[String]) -> Result<Config, String> {
    let defaults = Config::default();
    let climate = defaults
        .climates
        .get(p.climate)
        .ok_or_else(|| format!("no climate `{}` in [climates]", p.climate))?;
    let mut b = ConfigBuilder::new();
    let mut leaves = Vec::new();
    flatten("", climate, &mut leaves);
    for (k, v) in leaves {
        b.set(&format!("{k}={v}"))?;
    }
    // Preconditioned: a warm engine; the cabin soaks from the cell's air.
    b.set("engine.t_coolant_init_c=90")?;
    b.set("control.setpoint_c=22")?;
    for f in files {
        b.file(f)?;
    }
    // A file's control mode or AC switch would be overridden without a word, as a `--set`'s
    // would (below): refused the same way, naming where it was given.
    for key in ["control.mode", "hvac.ac"] {
        if let Some(at) = b.given_at(key) {
            return Err(format!(
                "{at}: procedure {} sets {key} itself (the climate control off through the \
                 soak, then auto; the compressor on in one run and off in the other): leave it \
                 out of the file",
                p.name
            ));
        }
    }
    for s in sets {
        // What the procedure itself switches would be overridden without a word: refused.
        let key = s.split_once('=').map_or(s.as_str(), |(k, _)| k.trim());
        if key == "control.mode" || key == "hvac.ac" {
            return Err(format!(
                "--set {s}: procedure {} sets {key} itself (the climate control off through \
                 the soak, then auto; the compressor on in one run and off in the other, \
                 whose fuel the penalty compares): leave it out",
                p.name
            ));
        }
        b.set(s)?;
    }
    b.set("control.mode=\"off\"")?;
    let cfg = b.build()?;
    // A weather file would replace the cell's air and sun with a place's, hour by hour: the
    // run would no longer be the procedure it is reported as.
    if !cfg.weather.file.is_empty() {
        return Err(format!(
            "procedure {}: weather.file = {:?}: the procedure runs in its test cell's climate \
             (`{}`), not a weather file's; leave weather.file empty (a --config file may set it)",
            p.name, cfg.weather.file, p.climate
        ));
    }
    Ok(cfg)
}

/// The AC's fuel penalty, % — the one definition `cabin procedure` and `cabin validate`
/// share (docs/validation.md, case 3): the whole drive's fuel (traction and HVAC: compressor
/// and blower) with the AC on, over the same drive's with the AC off, minus one:
/// `100 (F_on − F_off) / F_off`. The AC-off run is the same run with the compressor off
/// (`hvac.ac = false`) and nothing else changed, so the blower it runs in both is not counted
/// as the AC's.
pub fn ac_fuel_penalty_pct(on: &Summary, off: &Summary) -> Result<f64, String> {
    let fuel = |s: &Summary| -> Result<f64, String> {
        Ok(s.fuel_traction_l.ok_or("not an ICE run")? + s.fuel_hvac_l.ok_or("not an ICE run")?)
    };
    let (f_on, f_off) = (fuel(on)?, fuel(off)?);
    if f_off <= 0.0 {
        return Err("the AC-off run burnt no fuel".into());
    }
    Ok(100.0 * (f_on - f_off) / f_off)
}

/// One run: soak off, then drive in the automatic mode, with the compressor on or off.
fn run(
    cfg: &Config,
    spec: &str,
    soak_s: f64,
    ac: bool,
    cycles_dir: &Path,
) -> Result<(Summary, f64), String> {
    let c = cycle::load(spec, cycles_dir)?;
    let mut run = Run::start(Plan::new(cfg.clone(), c))?;
    run.run_until(soak_s - 1e-9);
    let t_soak = run.engine().model().t_cabin_c();
    run.apply(&Setting::Ac(ac))?;
    run.apply(&Setting::Mode(ControlMode::Auto))?;
    run.run_until(f64::INFINITY);
    let summary = run
        .finish()
        .map_err(|err| format!("{spec}: {err}"))?
        .summary;
    Ok((summary, t_soak))
}

/// Run procedure `name` (AC on and AC off) and report, with the cycles of `./cycles`.
pub fn run_procedure(
    name: &str,
    files: &[std::path::PathBuf],
    sets: &[String],
) -> Result<Report, String> {
    run_procedure_in(name, files, sets, Path::new("cycles"))
}

/// [`run_procedure`] with the cycles of `cycles_dir` (`cabin validate` runs it so).
pub fn run_procedure_in(
    name: &str,
    files: &[std::path::PathBuf],
    sets: &[String],
    cycles_dir: &Path,
) -> Result<Report, String> {
    let p = PROCEDURES.iter().find(|p| p.name == name).ok_or_else(|| {
        let names: Vec<&str> = PROCEDURES.iter().map(|p| p.name).collect();
        format!("unknown procedure `{name}` (one of {})", names.join(", "))
    })?;
    let cfg = config(p, files, sets)?;
    // The soak runs off, the drive auto: a key neither reads changes nothing.
    use crate::physics::control::ControlMode;
    let flagged = sets.iter().map(|s| ("--set", s.as_str()));
    for w in crate::inert::warnings(&[ControlMode::Off, ControlMode::Auto], flagged) {
        crate::output::stdio::warn(&w);
    }
    let spec = format!("park:{}+{}", p.soak_s, p.drive);
    let (on, t_soak) = run(&cfg, &spec, p.soak_s, true, cycles_dir)?;
    let (off, _) = run(&cfg, &spec, p.soak_s, false, cycles_dir)?;
    let km = on.distance_m / 1e3;
    let mut r = Report {
        procedure: p.name.into(),
        cycle: spec,
        powertrain: on.powertrain.clone(),
        distance_km: km,
        fuel_off_l: None,
        fuel_on_l: None,
        ac_fuel_l_per_100km: None,
        energy_off_kwh: None,
        energy_on_kwh: None,
        ac_kwh_per_100km: None,
        ac_penalty_pct: 0.0,
        t_cabin_end_soak_c: t_soak,
        t_cabin_final_on_c: on.t_cabin_final_c,
        climate: p.climate.into(),
        t_amb_c: cfg.model.ambient.t_c,
        rh_amb: cfg.model.ambient.rh,
        sun: crate::output::summary::sun_text(&cfg),
        setpoint_c: cfg.model.control.setpoint_c,
        soak_s: p.soak_s,
        overrides: files
            .iter()
            .map(|f| format!("--config {}", f.display()))
            .chain(sets.iter().map(|s| format!("--set {s}")))
            .collect(),
    };
    let fuel = |s: &Summary| s.fuel_traction_l.unwrap_or(0.0) + s.fuel_hvac_l.unwrap_or(0.0);
    let energy = |s: &Summary| s.ev_drive_kwh.unwrap_or(0.0) + s.ev_hvac_kwh.unwrap_or(0.0);
    if on.powertrain == "ice" {
        let (f_on, f_off) = (fuel(&on), fuel(&off));
        r.fuel_on_l = Some(f_on);
        r.fuel_off_l = Some(f_off);
        r.ac_fuel_l_per_100km = Some((f_on - f_off) / km * 100.0);
        r.ac_penalty_pct = ac_fuel_penalty_pct(&on, &off)?;
    } else {
        let (e_on, e_off) = (energy(&on), energy(&off));
        r.energy_on_kwh = Some(e_on);
        r.energy_off_kwh = Some(e_off);
        r.ac_kwh_per_100km = Some((e_on - e_off) / km * 100.0);
        r.ac_penalty_pct = 100.0 * (1.0 - e_off / e_on);
    }
    Ok(r)
}

/// The report as a table.
pub fn table(r: &Report) -> String {
    let mut s = format!(
        "procedure {} ({}), {}, {:.2} km\n\
         run at {:.1} °C, {:.0} % RH, {} (climate {})\n\
         {:.0} s soak with the climate control off, then auto at {:.1} °C, AC on and off\n",
        r.procedure,
        r.cycle,
        r.powertrain,
        r.distance_km,
        r.t_amb_c,
        100.0 * r.rh_amb,
        r.sun,
        r.climate,
        r.soak_s,
        r.setpoint_c
    );
    if !r.overrides.is_empty() {
        s += &format!("your settings: {}\n", r.overrides.join(" "));
    }
    s += &format!(
        "cabin after the soak {:.1} °C, at the end (AC on) {:.1} °C\n",
        r.t_cabin_end_soak_c, r.t_cabin_final_on_c
    );
    if let (Some(off), Some(on), Some(l100)) = (r.fuel_off_l, r.fuel_on_l, r.ac_fuel_l_per_100km) {
        s += &format!(
            "fuel AC off {off:.3} L, AC on {on:.3} L: AC penalty {l100:.2} L/100 km, {:.1} %\n",
            r.ac_penalty_pct
        );
    }
    if let (Some(off), Some(on), Some(k100)) =
        (r.energy_off_kwh, r.energy_on_kwh, r.ac_kwh_per_100km)
    {
        s += &format!(
            "battery AC off {off:.3} kWh, AC on {on:.3} kWh: AC {k100:.2} kWh/100 km, range penalty {:.1} %\n",
            r.ac_penalty_pct
        );
    }
    s
}
