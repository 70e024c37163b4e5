//! cabin as an FMI 3.0 co-simulation FMU: the C interface of the standard's `fmi3Functions.h`
//! over cabin's own [`Run`] (the loop `cabin play` steps), planned with [`Plan::given`] and
//! fed by the importer's inputs through [`Run::advance_given`] instead of a cycle file. Written by hand over the
//! header's signatures: docs/fmu.md says why no crate fits.
//!
//! Every call checks its instance and arguments; a bad value (a NaN input, a parameter out of
//! range, a config file that cannot be read) returns `fmi3Error` with cabin's one-line
//! message sent to the importer's logger, and nothing panics across the boundary (a panic
//! would be caught and reported the same way).

pub mod vars;

use cabin::config::Config;
use cabin::engine::{Engine, Given, Signals};
use cabin::run::{Plan, Run, State};
use cabin::settings::Setting;
use std::ffi::{CStr, CString, c_char, c_void};
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::PathBuf;
use std::sync::OnceLock;
use vars::{Input, Output, Ty};

type Status = i32;
const OK: Status = 0;
const WARNING: Status = 1;
const ERROR: Status = 3;

/// `fmi3LogMessageCallback`.
type LogFn = unsafe extern "C" fn(*mut c_void, Status, *const c_char, *const c_char);

/// Where an instance is in the FMI state machine (co-simulation, no event mode).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Phase {
    Instantiated,
    Initialization,
    Step,
    Terminated,
    /// A call failed in a way that leaves the run unusable (the solver stopped).
    Failed,
}

/// One FMU instance.
pub struct Instance {
    name: String,
    env: *mut c_void,
    log: Option<LogFn>,
    phase: Phase,
    config: CString,
    set: CString,
    start_s: f64,
    /// The stop time given to `fmi3EnterInitializationMode`, if any: no step past it.
    stop_s: Option<f64>,
    /// The inputs warned of as unread in the mode they were written in (once each).
    warned: [bool; Input::ALL.len()],
    /// Whether warnings are logged (`loggingOn`, `fmi3SetDebugLogging`; errors always are),
    /// and whether one was since the last call returned (which then returns fmi3Warning).
    log_warnings: bool,
    warned_now: bool,
    /// Each input's value (a Boolean as 0 or 1, the mode as its enumeration value), and
    /// whether the importer set it (an input it never set leaves the config's value).
    inputs: [f64; Input::ALL.len()],
    set_by_importer: [bool; Input::ALL.len()],
    /// The run, from `fmi3EnterInitializationMode` on.
    run: Option<Run<'static>>,
    signals: Signals,
    /// The speed input at the last communication point, where a step without an
    /// acceleration input starts its ramp, m/s.
    last_speed: Option<f64>,
}

fn outputs() -> &'static [Output] {
    static OUT: OnceLock<Vec<Output>> = OnceLock::new();
    OUT.get_or_init(vars::outputs)
}

fn output(vr: u32) -> Option<&'static Output> {
    let i = vr.checked_sub(vars::OUT_VR0)? as usize;
    outputs().get(i)
}

impl Instance {
    fn new(name: String, env: *mut c_void, log: Option<LogFn>) -> Instance {
        let cfg = Config::default();
        let mut inputs = [0.0; Input::ALL.len()];
        for i in Input::ALL {
            inputs[i as usize] = input_of_config(i, &cfg);
        }
        Instance {
            name,
            env,
            log,
            phase: Phase::Instantiated,
            config: CString::default(),
            set: CString::default(),
            start_s: 0.0,
            stop_s: None,
            warned: [false; Input::ALL.len()],
            log_warnings: true,
            warned_now: false,
            inputs,
            set_by_importer: [false; Input::ALL.len()],
            run: None,
            signals: Signals::default(),
            last_speed: None,
        }
    }

    /// Send an error to the importer's logger and return `fmi3Error`.
    fn fail(&self, msg: &str) -> Status {
        self.log_line(ERROR, c"logStatusError", msg);
        ERROR
    }

    /// A warning to the importer's logger (what the command line warns of on stderr: a
    /// key or an input the control mode does not read); the call itself succeeds.
    fn warn(&mut self, msg: &str) {
        self.warned_now = true;
        if self.log_warnings {
            self.log_line(WARNING, c"logStatusWarning", msg);
        }
    }

    fn log_line(&self, status: Status, category: &CStr, msg: &str) {
        if let Some(log) = self.log {
            // An instance named "" is named as the FMU (its messages read ": input …").
            let name = if self.name.is_empty() {
                "cabin"
            } else {
                &self.name
            };
            let text = format!("{name}: {msg}");
            let text = CString::new(text.replace('\0', " ")).unwrap_or_default();
            // SAFETY: the importer's callback, with its own environment and two C strings
            // that live through the call.
            unsafe { log(self.env, status, category.as_ptr(), text.as_ptr()) };
        }
    }

    fn result(&mut self, r: Result<(), String>) -> Status {
        match r {
            Ok(()) => self.ok(),
            Err(e) => self.fail(&e),
        }
    }

    /// fmi3OK, or fmi3Warning when the call logged a warning (FMI 3.0 pairs the two).
    fn ok(&mut self) -> Status {
        if std::mem::take(&mut self.warned_now) {
            WARNING
        } else {
            OK
        }
    }

    /// The config the parameters name: the file (if any), then the `set` lines, over the
    /// built-in defaults, exactly as `cabin play --config FILE --set KEY=VALUE` builds it.
    fn build_config(&self) -> Result<Config, String> {
        let path = self.config.to_string_lossy();
        let files: Vec<PathBuf> = if path.trim().is_empty() {
            Vec::new()
        } else {
            vec![PathBuf::from(path.trim())]
        };
        let sets: Vec<String> = self
            .set
            .to_string_lossy()
            .split([';', '\n'])
            .map(str::trim)
            .filter(|s| !s.is_empty())
            .map(String::from)
            .collect();
        cabin::run::build_config_named(&files, &sets, "parameter")
    }

    /// The engine of the run, once it exists.
    fn engine(&self) -> Option<&Engine> {
        self.run.as_ref().map(Run::engine)
    }

    /// Start the run on the parameters, then apply the inputs the importer set so far.
    fn start(&mut self) -> Result<(), String> {
        let cfg = self.build_config()?;
        // The importer drives the car: a track's turns would not be followed (userpass16 #3:
        // the track was read, then the run went straight, unsaid).
        if cfg.route.kind == cabin::cycle::route::RouteKind::Track {
            return Err(
                "parameter set: route.kind = \"track\": the FMU's car drives the \
                 importer's speed_mps and heading_deg, not a track's laps; leave route.kind \
                 \"straight\" and give the heading as the input heading_deg"
                    .into(),
            );
        }
        for i in Input::ALL {
            if !self.set_by_importer[i as usize] {
                self.inputs[i as usize] = input_of_config(i, &cfg);
            }
        }
        let mut run = Run::start(Plan::given(cfg))?;
        // What the start notes (a weather file's filled hours) goes to the importer's log, as
        // `cabin play` writes it on standard error (userpass16 #4: it was lost).
        for w in run.take_notes() {
            self.warn(&w);
        }
        self.run = Some(run);
        for i in Input::ALL {
            if self.set_by_importer[i as usize] {
                self.apply(i, self.inputs[i as usize])?;
            }
        }
        // Judged in the mode the run starts in, the importer's `control_mode` start value
        // applied (review33 #4): the config's keys, then the dashboard's start values.
        let mode = self.engine().map(|e| e.params().control.mode);
        let set = self.set.to_string_lossy().to_string();
        let sets = set
            .split([';', '\n'])
            .map(str::trim)
            .filter(|s| !s.is_empty());
        for w in cabin::inert::warnings(&Vec::from_iter(mode), sets.map(|s| ("parameter set", s))) {
            self.warn(w.strip_prefix("warning: ").unwrap_or(&w));
        }
        for i in Input::ALL {
            if self.set_by_importer[i as usize] {
                self.warn_unread(i);
            }
        }
        self.show_now();
        Ok(())
    }

    fn refresh(&mut self) {
        if let Some(e) = self.engine() {
            self.signals = e.signals();
        }
    }

    /// The state reached evaluated under the settings in force, into the outputs.
    fn show_now(&mut self) {
        if let Some(run) = self.run.as_mut() {
            run.show_reached();
        }
        self.refresh();
    }

    /// The kinematics over the next step of `h_s`. With an acceleration input the speed
    /// follows it through the step (from the speed input, never below 0), as on a cycle's
    /// segment; without one the speed ramps from the last communication point's input to
    /// this one's (a first-order hold a step behind), its slope the acceleration, so the
    /// powertrain's work on the car is its kinetic energy's change to round-off. (Holding
    /// the speed with the last step's change as its acceleration overstated that work by
    /// ½ m Δv² a step: +3 % of an ICE's traction fuel, +8 % of an EV's drive energy on UDDS
    /// at 1 s steps; userpass8 #1.)
    ///
    /// A deceleration that stops the car inside the step stops it there: the step is two
    /// pieces, slowing to rest in `v / |a|`, then standing (its speed 0, no acceleration),
    /// so the distance is `v² / 2|a|`, as `cabin play` drives such a cycle. Returns the
    /// pieces and their lengths.
    fn pieces(&self, h_s: f64) -> Vec<(f64, Given)> {
        let g = self.given(h_s);
        let a = g.accel_mps2;
        if !(self.set_by_importer[Input::Accel as usize] && a < 0.0) {
            return vec![(h_s, g)];
        }
        let t_stop_s = g.speed_mps / -a;
        // A stop within a nanosecond of the step's end is the step's end (0.3 m/s at
        // −0.1 m/s² stops at 2.9999999999999996 s of a 3 s step: no standing sliver).
        if t_stop_s >= h_s - 1e-9 {
            return vec![(h_s, g)];
        }
        let standing = Given {
            speed_mps: 0.0,
            speed_end_mps: 0.0,
            accel_mps2: 0.0,
            ..g
        };
        // A stop within a nanosecond of the step's start is a car at rest.
        if t_stop_s < 1e-9 {
            return vec![(h_s, standing)];
        }
        let slowing = Given {
            speed_end_mps: 0.0,
            ..g
        };
        vec![(t_stop_s, slowing), (h_s - t_stop_s, standing)]
    }

    fn given(&self, h_s: f64) -> Given {
        let v_in = self.inputs[Input::Speed as usize];
        let (speed_mps, accel_mps2, speed_end_mps) = if self.set_by_importer[Input::Accel as usize]
        {
            let a = self.inputs[Input::Accel as usize];
            (v_in, a, (v_in + a * h_s).max(0.0))
        } else {
            let v0 = self.last_speed.unwrap_or(v_in);
            (v0, (v_in - v0) / h_s, v_in)
        };
        Given {
            speed_mps,
            speed_end_mps,
            accel_mps2,
            grade: self.inputs[Input::Grade as usize],
            yaw_rad: self.inputs[Input::Heading as usize].to_radians(),
        }
    }

    /// Set an input: checked here, applied to the run (a setting between steps) once it
    /// exists.
    fn set_input(&mut self, i: Input, v: f64) -> Result<(), String> {
        let (_, name, unit, range, _) = i.info();
        if self.phase == Phase::Terminated {
            return Err(format!("input {name}: set in the Terminated state"));
        }
        if !v.is_finite() {
            return Err(format!("input {name} = {v}: not a finite number"));
        }
        // Any negative irradiance means "not given" (the config's sun), as a weather record's
        // missing-value marker (−999) does: it is held as −1.
        let v = if matches!(i, Input::Dni | Input::Dhi) {
            v.max(-1.0)
        } else {
            v
        };
        if let Some((lo, hi)) = range
            && matches!(
                i,
                Input::Speed
                    | Input::Accel
                    | Input::Grade
                    | Input::Heading
                    | Input::Dni
                    | Input::Dhi
            )
            && !(lo..=hi).contains(&v)
        {
            let unit = if unit == "1" { "" } else { unit };
            if matches!(i, Input::Dni | Input::Dhi) {
                return Err(format!(
                    "input {name} = {v}: at most {hi} {unit} (any negative value: not given)"
                ));
            }
            return Err(format!("input {name} = {v}: allowed {lo} to {hi} {unit}")
                .trim_end()
                .to_string());
        }
        // Before the run (the Instantiated state) the climate and dashboard inputs are held
        // to their fixed ranges as they are written, as they are during the run: a start
        // value out of range failed fmi3EnterInitializationMode instead (userpass14 #5).
        // The fan's range is the config's `hvac.fan_max_kg_s`, known at the start.
        if self.run.is_none()
            && let Some((lo, hi)) = range
            && matches!(
                i,
                Input::AmbientT | Input::AmbientRh | Input::Setpoint | Input::Heat
            )
            && !(lo..=hi).contains(&v)
        {
            let unit = if unit == "1" { "" } else { unit };
            return Err(format!("input {name} = {v}: allowed {lo} to {hi} {unit}")
                .trim_end()
                .to_string());
        }
        if self.run.is_none() && i == Input::Mode && vars::mode_of(v as i64).is_none() {
            return Err(format!("input control_mode = {v}: allowed 1 to 4"));
        }
        if self.run.is_some() {
            self.warn_unread(i);
            if self.apply(i, v)? {
                // The outputs show the change at once (the importer may read them before the
                // next step; userpass8 #4): the loads and the HVAC under the new setting. Only
                // on a change: an importer writing every input at every step costs no more.
                self.show_now();
            } else if matches!(i, Input::Dni | Input::Dhi) {
                // `set_irradiance` evaluated the state under them when they changed.
                self.refresh();
            }
        }
        self.inputs[i as usize] = v;
        self.set_by_importer[i as usize] = true;
        Ok(())
    }

    /// A dashboard input written in a mode that does not read it (the fan, the heat dial,
    /// the AC or recirculation buttons in auto, the set-point in manual) is warned of once.
    fn warn_unread(&mut self, i: Input) {
        let key = match i {
            Input::Fan => "hvac.fan_kg_s",
            Input::Heat => "hvac.heat",
            Input::Ac => "hvac.ac",
            Input::Recirc => "hvac.recirc",
            Input::Setpoint => "control.setpoint_c",
            _ => return,
        };
        let Some(mode) = self.engine().map(|e| e.params().control.mode) else {
            return;
        };
        if let Some(why) = cabin::inert::why(mode, key)
            && !self.warned[i as usize]
        {
            self.warned[i as usize] = true;
            self.warn(&format!(
                "input {}: control.mode {} does not read {key}: {why}",
                i.info().1,
                mode.name()
            ));
        }
    }

    /// An input as a setting of the run (the kinematic ones are read at each step). Returns
    /// whether a setting changed (not the irradiances: `set_irradiance` shows its own).
    fn apply(&mut self, i: Input, v: f64) -> Result<bool, String> {
        let Some(run) = self.run.as_mut() else {
            return Ok(false);
        };
        let setting = match i {
            Input::Speed | Input::Accel | Input::Grade | Input::Heading => return Ok(false),
            Input::Dni | Input::Dhi => {
                // Negative: not given (the config's sun).
                let given = |j: Input| {
                    let x = if j == i { v } else { self.inputs[j as usize] };
                    (x >= 0.0).then_some(x)
                };
                let (dni, dhi) = (given(Input::Dni), given(Input::Dhi));
                run.set_irradiance(dni, dhi);
                return Ok(false);
            }
            Input::AmbientT => Setting::AmbientT(v),
            Input::AmbientRh => Setting::AmbientRh(v),
            Input::Sun => Setting::Sun(v != 0.0),
            Input::Mode => match vars::mode_of(v as i64) {
                Some(m) => Setting::Mode(m),
                None => return Err(format!("input control_mode = {v}: allowed 1 to 4")),
            },
            Input::Setpoint => Setting::Setpoint(v),
            Input::Fan => Setting::Fan(v),
            Input::Heat => Setting::Heat(v),
            Input::Recirc => Setting::Recirc(v != 0.0),
            Input::Ac => Setting::Ac(v != 0.0),
        };
        // Unchanged settings are not applied again (each one re-derives the model's constants
        // and its Jacobian).
        if Setting::current(run.engine().params()).contains(&setting) {
            return Ok(false);
        }
        run.apply(&setting)
            .map_err(|e| format!("input {}: {e}", i.info().1))?;
        Ok(true)
    }

    fn do_step(&mut self, t: f64, h: f64) -> Result<(), String> {
        if self.phase != Phase::Step {
            return Err(format!("fmi3DoStep in the {:?} state", self.phase));
        }
        if !(h.is_finite() && h > 0.0) {
            return Err(format!(
                "communication step {h} s: must be a positive number"
            ));
        }
        let pieces = self.pieces(h);
        let speed_mps = self.inputs[Input::Speed as usize];
        let run = self
            .run
            .as_mut()
            .ok_or("fmi3DoStep before initialization")?;
        let now = self.start_s + run.time_s();
        // Relative to the time run, not to the clock's reading: at a start time of 1e9 s a
        // tolerance of 1e-6 of `now` let a step 500 s off through (userpass16 #9). The
        // second term is the round-off of the importer's sum at that magnitude.
        let tol = 1e-6 * run.time_s().max(1.0) + 1e-12 * now.abs();
        if !t.is_finite() || (t - now).abs() > tol {
            return Err(format!(
                "fmi3DoStep at t = {t} s, but the FMU is at t = {now} s"
            ));
        }
        // FMI 3.0 (fmi3EnterInitializationMode): past a defined stop time the FMU must
        // return fmi3Error.
        if let Some(stop) = self.stop_s
            && t + h > stop + 1e-9 * stop.abs().max(1.0)
        {
            return Err(format!(
                "fmi3DoStep from t = {t} s by {h} s: past the stop time {stop} s given to fmi3EnterInitializationMode"
            ));
        }
        let mut r = Ok(());
        for (h_piece, given) in &pieces {
            if run.advance_given(*h_piece, given) == State::Failed {
                r = Err(run.error().unwrap_or("the run failed").to_string());
                break;
            }
        }
        self.last_speed = Some(speed_mps);
        self.refresh();
        r
    }

    fn get_f64(&self, vr: u32) -> Result<f64, String> {
        if vr == vars::VR_TIME {
            return Ok(self.start_s + self.engine().map_or(0.0, Engine::time_s));
        }
        if let Some(i) = Input::from_vr(vr)
            && i.info().0 == Ty::Float64
        {
            return Ok(self.inputs[i as usize]);
        }
        match output(vr) {
            Some(o) if !o.is_bool() => match self.engine() {
                Some(e) => Ok(o.value(&self.signals, e)),
                None => Err(format!(
                    "output {} read before fmi3EnterInitializationMode",
                    o.name
                )),
            },
            _ => Err(format!("no Float64 variable has value reference {vr}")),
        }
    }

    fn get_bool(&self, vr: u32) -> Result<bool, String> {
        if let Some(i) = Input::from_vr(vr)
            && i.info().0 == Ty::Boolean
        {
            return Ok(self.inputs[i as usize] != 0.0);
        }
        match (output(vr), self.engine()) {
            (Some(o), Some(e)) if o.is_bool() => Ok(o.value(&self.signals, e) != 0.0),
            (Some(o), None) if o.is_bool() => Err(format!(
                "output {} read before fmi3EnterInitializationMode",
                o.name
            )),
            _ => Err(format!("no Boolean variable has value reference {vr}")),
        }
    }

    fn input_of(vr: u32, ty: Ty) -> Result<Input, String> {
        match Input::from_vr(vr) {
            Some(i) if i.info().0 == ty => Ok(i),
            _ => Err(format!("no {ty:?} input has value reference {vr}")),
        }
    }

    fn set_string(&mut self, vr: u32, v: &CStr) -> Result<(), String> {
        if !matches!(self.phase, Phase::Instantiated) {
            return Err(format!(
                "parameters config and set are fixed: set them before fmi3EnterInitializationMode (now {:?})",
                self.phase
            ));
        }
        match vr {
            vars::VR_CONFIG => self.config = v.to_owned(),
            vars::VR_SET => self.set = v.to_owned(),
            _ => return Err(format!("no String variable has value reference {vr}")),
        }
        Ok(())
    }
}

/// An input's value as the config gives it.
fn input_of_config(i: Input, cfg: &Config) -> f64 {
    let b = |v: bool| f64::from(u8::from(v));
    match i {
        Input::Speed | Input::Accel | Input::Grade => 0.0,
        Input::Heading => cfg.route.heading_deg,
        Input::AmbientT => cfg.model.ambient.t_c,
        Input::AmbientRh => cfg.model.ambient.rh,
        Input::Sun => b(cfg.model.sun.enabled),
        Input::Mode => vars::mode_value(cfg.model.control.mode) as f64,
        Input::Setpoint => cfg.model.control.setpoint_c,
        Input::Fan => cfg.model.hvac.fan_kg_s,
        Input::Heat => cfg.model.hvac.heat,
        Input::Recirc => b(cfg.model.hvac.recirc),
        Input::Ac => b(cfg.model.hvac.ac),
        Input::Dni | Input::Dhi => vars::NOT_GIVEN,
    }
}

/// Run `f` on the instance behind `instance`, catching a panic (reported as an error).
///
/// # Safety
/// `instance` is null or a pointer this library returned and has not freed.
unsafe fn with(instance: *mut c_void, f: impl FnOnce(&mut Instance) -> Status) -> Status {
    if instance.is_null() {
        return ERROR;
    }
    // SAFETY: as the function's contract says.
    let inst = unsafe { &mut *(instance as *mut Instance) };
    match catch_unwind(AssertUnwindSafe(|| f(&mut *inst))) {
        Ok(s) => s,
        Err(_) => {
            inst.phase = Phase::Failed;
            inst.fail("internal error (a panic in cabin): the instance is unusable")
        }
    }
}

/// The value references of a call, and its values, as slices.
///
/// # Safety
/// `p` is null with `n` = 0, or points to `n` readable elements.
unsafe fn slice<'a, T>(p: *const T, n: usize) -> &'a [T] {
    if n == 0 || p.is_null() {
        &[]
    } else {
        // SAFETY: as the function's contract says.
        unsafe { std::slice::from_raw_parts(p, n) }
    }
}

/// # Safety
/// As [`slice`], writable.
unsafe fn slice_mut<'a, T>(p: *mut T, n: usize) -> &'a mut [T] {
    if n == 0 || p.is_null() {
        &mut []
    } else {
        // SAFETY: as the function's contract says.
        unsafe { std::slice::from_raw_parts_mut(p, n) }
    }
}

fn cstr_arg<'a>(p: *const c_char) -> Option<&'a CStr> {
    // SAFETY: the importer passes a null or a NUL-terminated string.
    (!p.is_null()).then(|| unsafe { CStr::from_ptr(p) })
}

/// Get or set values one by one. Every value is tried: a refused one is reported (each
/// error logged) and leaves its variable as it was, and the others still take effect, so
/// what a call changes does not depend on the order of its references.
fn each<T>(
    inst: &mut Instance,
    vrs: &[u32],
    values: &mut [T],
    mut f: impl FnMut(&mut Instance, u32, &mut T) -> Result<(), String>,
) -> Status {
    if vrs.len() != values.len() {
        return inst.fail(&format!(
            "{} value references but {} values (arrays are not used by this FMU)",
            vrs.len(),
            values.len()
        ));
    }
    let mut status = OK;
    for (&vr, v) in vrs.iter().zip(values.iter_mut()) {
        if let Err(e) = f(inst, vr, v) {
            status = inst.fail(&e);
        }
    }
    // A warning logged on the way (an input the mode does not read) and no error.
    let warned = inst.ok();
    status.max(warned)
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi3GetVersion() -> *const c_char {
    c"3.0".as_ptr()
}

/// # Safety
/// FMI 3.0 `fmi3InstantiateCoSimulation`.
#[unsafe(no_mangle)]
#[allow(clippy::too_many_arguments)]
pub unsafe extern "C" fn fmi3InstantiateCoSimulation(
    instance_name: *const c_char,
    instantiation_token: *const c_char,
    _resource_path: *const c_char,
    _visible: bool,
    _logging_on: bool,
    event_mode_used: bool,
    _early_return_allowed: bool,
    _required_intermediate_variables: *const u32,
    _n_required_intermediate_variables: usize,
    instance_environment: *mut c_void,
    log_message: Option<LogFn>,
    _intermediate_update: *const c_void,
) -> *mut c_void {
    let name = cstr_arg(instance_name)
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "cabin".into());
    let inst = Instance::new(name, instance_environment, log_message);
    let token = cstr_arg(instantiation_token).map(|s| s.to_string_lossy().into_owned());
    if token.as_deref() != Some(vars::TOKEN) {
        // The token as written (it showed Rust's `Some("…")`; userpass16 #12).
        let given = match &token {
            Some(t) => format!("`{t}`"),
            None => "(none)".into(),
        };
        inst.fail(&format!(
            "instantiation token {given} is not this binary's `{}`: the modelDescription.xml is from another build",
            vars::TOKEN
        ));
        return std::ptr::null_mut();
    }
    if event_mode_used {
        inst.fail("event mode is not supported (hasEventMode=\"false\")");
        return std::ptr::null_mut();
    }
    Box::into_raw(Box::new(inst)) as *mut c_void
}

/// # Safety
/// FMI 3.0 `fmi3InstantiateModelExchange`: this FMU is co-simulation only.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3InstantiateModelExchange(
    instance_name: *const c_char,
    _instantiation_token: *const c_char,
    _resource_path: *const c_char,
    _visible: bool,
    _logging_on: bool,
    instance_environment: *mut c_void,
    log_message: Option<LogFn>,
) -> *mut c_void {
    let name = cstr_arg(instance_name)
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "cabin".into());
    Instance::new(name, instance_environment, log_message)
        .fail("this FMU is for co-simulation only: no model exchange");
    std::ptr::null_mut()
}

/// # Safety
/// FMI 3.0 `fmi3InstantiateScheduledExecution`: not supported.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3InstantiateScheduledExecution(
    instance_name: *const c_char,
    _instantiation_token: *const c_char,
    _resource_path: *const c_char,
    _visible: bool,
    _logging_on: bool,
    instance_environment: *mut c_void,
    log_message: Option<LogFn>,
) -> *mut c_void {
    let name = cstr_arg(instance_name)
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "cabin".into());
    Instance::new(name, instance_environment, log_message)
        .fail("this FMU is for co-simulation only: no scheduled execution");
    std::ptr::null_mut()
}

/// # Safety
/// FMI 3.0 `fmi3FreeInstance`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3FreeInstance(instance: *mut c_void) {
    if !instance.is_null() {
        // SAFETY: a pointer `fmi3InstantiateCoSimulation` returned, freed once.
        drop(unsafe { Box::from_raw(instance as *mut Instance) });
    }
}

/// # Safety
/// FMI 3.0 `fmi3SetDebugLogging`: switches the warnings (category `logStatusWarning`,
/// or every category when none is named); errors are always logged.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetDebugLogging(
    instance: *mut c_void,
    logging_on: bool,
    n_categories: usize,
    categories: *const *const c_char,
) -> Status {
    unsafe {
        with(instance, |inst| {
            let named = slice(categories, n_categories);
            let warnings = named.is_empty()
                || named
                    .iter()
                    .any(|&c| cstr_arg(c).is_some_and(|c| c.to_bytes() == b"logStatusWarning"));
            if warnings {
                inst.log_warnings = logging_on;
            }
            OK
        })
    }
}

/// # Safety
/// FMI 3.0 `fmi3EnterInitializationMode`: the run starts here, on the parameters.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3EnterInitializationMode(
    instance: *mut c_void,
    _tolerance_defined: bool,
    _tolerance: f64,
    start_time: f64,
    stop_time_defined: bool,
    stop_time: f64,
) -> Status {
    unsafe {
        with(instance, |inst| {
            if inst.phase != Phase::Instantiated {
                return inst.fail(&format!(
                    "fmi3EnterInitializationMode in the {:?} state",
                    inst.phase
                ));
            }
            if !start_time.is_finite() {
                return inst.fail(&format!("start time {start_time}: not a number"));
            }
            if stop_time_defined && (stop_time.is_nan() || stop_time < start_time) {
                return inst.fail(&format!(
                    "stop time {stop_time} s: before the start time {start_time} s"
                ));
            }
            inst.start_s = start_time;
            inst.stop_s = stop_time_defined.then_some(stop_time);
            let r = inst.start();
            if r.is_ok() {
                inst.phase = Phase::Initialization;
            }
            inst.result(r)
        })
    }
}

/// # Safety
/// FMI 3.0 `fmi3ExitInitializationMode`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3ExitInitializationMode(instance: *mut c_void) -> Status {
    unsafe {
        with(instance, |inst| {
            if inst.phase != Phase::Initialization {
                return inst.fail(&format!(
                    "fmi3ExitInitializationMode in the {:?} state",
                    inst.phase
                ));
            }
            inst.phase = Phase::Step;
            OK
        })
    }
}

/// # Safety
/// FMI 3.0 `fmi3EnterStepMode` (only after event mode, which this FMU has not).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3EnterStepMode(instance: *mut c_void) -> Status {
    unsafe {
        with(instance, |inst| match inst.phase {
            Phase::Step => OK,
            p => inst.fail(&format!("fmi3EnterStepMode in the {p:?} state")),
        })
    }
}

/// # Safety
/// FMI 3.0 `fmi3Terminate`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3Terminate(instance: *mut c_void) -> Status {
    unsafe {
        with(instance, |inst| {
            inst.phase = Phase::Terminated;
            OK
        })
    }
}

/// # Safety
/// FMI 3.0 `fmi3Reset`: back to the instantiated state with the start values.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3Reset(instance: *mut c_void) -> Status {
    unsafe {
        with(instance, |inst| {
            *inst = Instance::new(std::mem::take(&mut inst.name), inst.env, inst.log);
            OK
        })
    }
}

/// # Safety
/// FMI 3.0 `fmi3DoStep`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3DoStep(
    instance: *mut c_void,
    current_communication_point: f64,
    communication_step_size: f64,
    _no_set_fmu_state_prior_to_current_point: bool,
    event_handling_needed: *mut bool,
    terminate_simulation: *mut bool,
    early_return: *mut bool,
    last_successful_time: *mut f64,
) -> Status {
    unsafe {
        with(instance, |inst| {
            let r = inst.do_step(current_communication_point, communication_step_size);
            let now = inst.start_s + inst.engine().map_or(0.0, Engine::time_s);
            for (p, v) in [
                (event_handling_needed, false),
                (early_return, false),
                (terminate_simulation, r.is_err()),
            ] {
                if !p.is_null() {
                    *p = v;
                }
            }
            if !last_successful_time.is_null() {
                *last_successful_time = now;
            }
            if r.is_err()
                && inst
                    .run
                    .as_ref()
                    .is_some_and(|r| r.state() == State::Failed)
            {
                inst.phase = Phase::Failed;
            }
            inst.result(r)
        })
    }
}

/// # Safety
/// FMI 3.0 `fmi3GetFloat64`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetFloat64(
    instance: *mut c_void,
    vrs: *const u32,
    n_vrs: usize,
    values: *mut f64,
    n_values: usize,
) -> Status {
    unsafe {
        with(instance, |inst| {
            let (vrs, values) = (slice(vrs, n_vrs), slice_mut(values, n_values));
            each(inst, vrs, values, |inst, vr, v| {
                *v = inst.get_f64(vr)?;
                Ok(())
            })
        })
    }
}

/// # Safety
/// FMI 3.0 `fmi3SetFloat64`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetFloat64(
    instance: *mut c_void,
    vrs: *const u32,
    n_vrs: usize,
    values: *const f64,
    n_values: usize,
) -> Status {
    unsafe {
        with(instance, |inst| {
            let vrs = slice(vrs, n_vrs);
            let mut values = slice(values, n_values).to_vec();
            each(inst, vrs, &mut values, |inst, vr, v| {
                let i = Instance::input_of(vr, Ty::Float64)?;
                inst.set_input(i, *v)
            })
        })
    }
}

/// # Safety
/// FMI 3.0 `fmi3GetBoolean`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetBoolean(
    instance: *mut c_void,
    vrs: *const u32,
    n_vrs: usize,
    values: *mut bool,
    n_values: usize,
) -> Status {
    unsafe {
        with(instance, |inst| {
            let (vrs, values) = (slice(vrs, n_vrs), slice_mut(values, n_values));
            each(inst, vrs, values, |inst, vr, v| {
                *v = inst.get_bool(vr)?;
                Ok(())
            })
        })
    }
}

/// # Safety
/// FMI 3.0 `fmi3SetBoolean`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetBoolean(
    instance: *mut c_void,
    vrs: *const u32,
    n_vrs: usize,
    values: *const bool,
    n_values: usize,
) -> Status {
    unsafe {
        with(instance, |inst| {
            let vrs = slice(vrs, n_vrs);
            let mut values = slice(values, n_values).to_vec();
            each(inst, vrs, &mut values, |inst, vr, v| {
                let i = Instance::input_of(vr, Ty::Boolean)?;
                inst.set_input(i, f64::from(u8::from(*v)))
            })
        })
    }
}

/// # Safety
/// FMI 3.0 `fmi3GetInt64`: the control mode (an Enumeration).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetInt64(
    instance: *mut c_void,
    vrs: *const u32,
    n_vrs: usize,
    values: *mut i64,
    n_values: usize,
) -> Status {
    unsafe {
        with(instance, |inst| {
            let (vrs, values) = (slice(vrs, n_vrs), slice_mut(values, n_values));
            each(inst, vrs, values, |inst, vr, v| {
                let i = Instance::input_of(vr, Ty::Mode)?;
                *v = inst.inputs[i as usize] as i64;
                Ok(())
            })
        })
    }
}

/// # Safety
/// FMI 3.0 `fmi3SetInt64`: the control mode (an Enumeration, 1 manual … 4 off).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetInt64(
    instance: *mut c_void,
    vrs: *const u32,
    n_vrs: usize,
    values: *const i64,
    n_values: usize,
) -> Status {
    unsafe {
        with(instance, |inst| {
            let vrs = slice(vrs, n_vrs);
            let mut values = slice(values, n_values).to_vec();
            each(inst, vrs, &mut values, |inst, vr, v| {
                let i = Instance::input_of(vr, Ty::Mode)?;
                if vars::mode_of(*v).is_none() {
                    return Err(format!(
                        "input control_mode = {v}: allowed 1 (manual), 2 (auto), 3 (ideal), 4 (off)"
                    ));
                }
                inst.set_input(i, *v as f64)
            })
        })
    }
}

/// # Safety
/// FMI 3.0 `fmi3GetString`: the parameters `config` and `set`. The strings stay valid
/// until they are set again or the instance is freed.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetString(
    instance: *mut c_void,
    vrs: *const u32,
    n_vrs: usize,
    values: *mut *const c_char,
    n_values: usize,
) -> Status {
    unsafe {
        with(instance, |inst| {
            let (vrs, values) = (slice(vrs, n_vrs), slice_mut(values, n_values));
            each(inst, vrs, values, |inst, vr, v| {
                *v = match vr {
                    vars::VR_CONFIG => inst.config.as_ptr(),
                    vars::VR_SET => inst.set.as_ptr(),
                    _ => return Err(format!("no String variable has value reference {vr}")),
                };
                Ok(())
            })
        })
    }
}

/// # Safety
/// FMI 3.0 `fmi3SetString`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetString(
    instance: *mut c_void,
    vrs: *const u32,
    n_vrs: usize,
    values: *const *const c_char,
    n_values: usize,
) -> Status {
    unsafe {
        with(instance, |inst| {
            let vrs = slice(vrs, n_vrs);
            let mut values = slice(values, n_values).to_vec();
            each(inst, vrs, &mut values, |inst, vr, v| match cstr_arg(*v) {
                Some(s) => inst.set_string(vr, s),
                None => Err(format!("a null string for value reference {vr}")),
            })
        })
    }
}

/// The calls of the standard this FMU has no use for (types it has no variables of, model
/// exchange, clocks, FMU states, derivatives). Each logs what was called and returns
/// `fmi3Error`; the instance is the first argument of each, and the others are not read
/// (the C calling convention lets a callee ignore trailing arguments).
macro_rules! unsupported {
    ($($name:ident),* $(,)?) => {$(
        /// # Safety
        /// `instance` is null or an instance of this library.
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn $name(instance: *mut c_void) -> Status {
            unsafe {
                with(instance, |inst| {
                    inst.fail(concat!(stringify!($name), ": not supported by this FMU"))
                })
            }
        }
    )*};
}

unsupported!(
    fmi3EnterEventMode,
    fmi3GetFloat32,
    fmi3GetInt8,
    fmi3GetUInt8,
    fmi3GetInt16,
    fmi3GetUInt16,
    fmi3GetInt32,
    fmi3GetUInt32,
    fmi3GetUInt64,
    fmi3GetBinary,
    fmi3GetClock,
    fmi3SetFloat32,
    fmi3SetInt8,
    fmi3SetUInt8,
    fmi3SetInt16,
    fmi3SetUInt16,
    fmi3SetInt32,
    fmi3SetUInt32,
    fmi3SetUInt64,
    fmi3SetBinary,
    fmi3SetClock,
    fmi3GetNumberOfVariableDependencies,
    fmi3GetVariableDependencies,
    fmi3GetFMUState,
    fmi3SetFMUState,
    fmi3FreeFMUState,
    fmi3SerializedFMUStateSize,
    fmi3SerializeFMUState,
    fmi3DeserializeFMUState,
    fmi3GetDirectionalDerivative,
    fmi3GetAdjointDerivative,
    fmi3EnterConfigurationMode,
    fmi3ExitConfigurationMode,
    fmi3GetIntervalDecimal,
    fmi3GetIntervalFraction,
    fmi3GetShiftDecimal,
    fmi3GetShiftFraction,
    fmi3SetIntervalDecimal,
    fmi3SetIntervalFraction,
    fmi3SetShiftDecimal,
    fmi3SetShiftFraction,
    fmi3EvaluateDiscreteStates,
    fmi3UpdateDiscreteStates,
    fmi3EnterContinuousTimeMode,
    fmi3CompletedIntegratorStep,
    fmi3SetTime,
    fmi3SetContinuousStates,
    fmi3GetContinuousStateDerivatives,
    fmi3GetEventIndicators,
    fmi3GetContinuousStates,
    fmi3GetNominalsOfContinuousStates,
    fmi3GetNumberOfEventIndicators,
    fmi3GetNumberOfContinuousStates,
    fmi3GetOutputDerivatives,
    fmi3ActivateModelPartition,
);
