//! The engine: one owner of the model state, the cycle and the route, with `advance` on the
//! grid of `sim.dt_s` (the solver's steps inside). Every consumer (play, the TUI, the Rerun
//! sink, reports) goes through it.

use crate::cycle::route::{Pose, Route, RouteParams};
use crate::cycle::{Cycle, CycleSample, Segment};
use crate::physics::ModelParams;
use crate::physics::comfort::Comfort;
use crate::physics::control::ControlMode;
use crate::physics::economy;
use crate::physics::load::{Load, Loads};
use crate::physics::model::{Kinematics, Model, StepOut};
use crate::physics::outdoor::Outdoor;
use crate::physics::psychro;
use crate::physics::vehicle::Powertrain;
use crate::physics::{fmax, fmin};
use crate::schema::{Joint, Schema, Type, num, other};
use crate::settings::Setting;
use crate::weather::{Weather, WeatherParams};
use serde::Serialize;
use std::sync::{Arc, LazyLock};

/// Everything a consumer shows or writes at one instant (the start of the last step).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Signals {
    pub time_s: f64,
    pub speed_mps: f64,
    pub accel_mps2: f64,
    pub distance_m: f64,
    pub pose: Pose,
    pub rpm: f64,
    /// 1-based gear.
    pub gear: usize,
    pub t_cabin_c: f64,
    pub rh_cabin: f64,
    pub w_cabin_kg_kg: f64,
    pub co2_ppm: f64,
    pub t_vent_c: f64,
    pub rh_vent: f64,
    pub t_evap_out_c: f64,
    /// Evaporator core temperature, °C.
    pub t_coil_c: f64,
    /// Cabin dew point, °C; water condenses on a glass (or a film above
    /// `condensation.fog_film_g_m2` stays on it): fogged; a glass within
    /// `condensation.risk_margin_k` of the dew point: fogging risk.
    pub t_dew_c: f64,
    pub fogged: bool,
    pub fog_risk: bool,
    pub setpoint_c: f64,
    /// Vertical load on each wheel (front left, front right, rear left, rear right), N.
    pub wheel_loads_n: [f64; 4],
    /// The driver's mean radiant and operative temperature, PMV and PPD.
    pub comfort: Comfort,
    /// The sunlit interior surface (a level skin in the beam: dash top, parcel shelf), °C
    /// (`Model::sunlit_surface_c`).
    pub t_sunlit_c: f64,
    pub out: StepOut,
}

/// Kinematics given from outside instead of the cycle (an FMU importer's inputs) over one
/// [`Engine::advance_given`] step.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Given {
    /// Vehicle speed at the step's start and at its end, m/s (≥ 0; linear between, as on a
    /// cycle's segment).
    pub speed_mps: f64,
    pub speed_end_mps: f64,
    /// Longitudinal acceleration over the step, m/s² (positive speeding up).
    pub accel_mps2: f64,
    /// Road grade, rise over run (positive uphill).
    pub grade: f64,
    /// Heading, radians counter-clockwise from east (as `route.heading_deg`).
    pub yaw_rad: f64,
}

/// Running totals over the run, J and kg unless named otherwise.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Totals {
    pub residual_energy_j: f64,
    pub residual_energy_max_j: f64,
    pub residual_water_kg: f64,
    pub residual_water_max_kg: f64,
    pub residual_co2_kg: f64,
    pub residual_co2_max_kg: f64,
    pub t_cabin_max_c: f64,
    pub t_cabin_sum_c_s: f64,
    /// First time the operative temperature is within 1 K of the set-point, s.
    pub time_to_comfort_s: Option<f64>,
    /// First time the cabin air is within 1 K of the set-point, s.
    pub time_to_air_comfort_s: Option<f64>,
    /// Whether the climate control could condition the air at any step (the times to comfort
    /// are counted only then).
    pub conditioned: bool,
    /// First time cabin CO₂ is above each of [`CO2_LIMITS_PPM`], s.
    pub co2_above_s: [Option<f64>; 2],
    /// First time water condensed on a glass, s.
    pub time_to_fog_s: Option<f64>,
    /// Time an ICE's coolant spent past its boiling point, s.
    pub coolant_boiling_s: f64,
}

/// Cabin CO₂ levels an event marks, ppm: 1,000, the classic indoor-air guideline
/// (ASHRAE 62.1's ≈ 700 ppm above outdoor air), and 2,000, where drowsiness and impaired
/// decision-making are reported (Satish et al. 2012, Environ. Health Perspect. 120(12);
/// Hudda & Fruin 2018, Sci. Total Environ. 610–611, for cars on recirculation).
pub const CO2_LIMITS_PPM: [f64; 2] = [1000.0, 2000.0];

/// How far below a level CO₂ must fall before crossing it again is a new event, ppm (so a
/// level held at the limit does not chatter) [eng].
const CO2_REARM_PPM: f64 = 50.0;

/// A threshold the run crossed, at the start of the step that saw it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Event {
    pub t_s: f64,
    pub kind: EventKind,
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub enum EventKind {
    /// Cabin CO₂ rose above a level, ppm.
    Co2Above(f64),
    /// … and fell back below it.
    Co2Below(f64),
    /// A glass holds more water than `condensation.fog_film_g_m2`: visibly fogged.
    Fogged,
    /// … and every glass dried back below half of it.
    FogCleared,
    /// The cabin's dew point came within `condensation.risk_margin_k` of a glass's inner
    /// surface: fogging risk.
    FogRisk,
    /// … and fell 1 K further below every glass again.
    FogRiskGone,
}

impl Event {
    /// A line for an event log.
    pub fn text(&self) -> String {
        match self.kind {
            EventKind::Co2Above(l) => format!("cabin CO₂ above {l:.0} ppm"),
            EventKind::Co2Below(l) => format!("cabin CO₂ back below {l:.0} ppm"),
            EventKind::Fogged => "glass fogged".to_string(),
            EventKind::FogCleared => "glass clear again".to_string(),
            EventKind::FogRisk => "fogging risk on the glass".to_string(),
            EventKind::FogRiskGone => "fogging risk gone".to_string(),
        }
    }
}

/// Crossings of the event thresholds, watched step by step (three comparisons a step).
#[derive(Debug, Clone)]
struct Watch {
    /// The CO₂ levels and their re-arm levels as mass ratios, kg/kg.
    co2_on: [f64; 2],
    co2_off: [f64; 2],
    co2_high: [bool; 2],
    /// The film that marks fogged glass and the one below which it is clear again, g/m²
    /// (half of it: a film drying at the limit does not chatter [eng]).
    fog_on_g_m2: f64,
    fog_off_g_m2: f64,
    fogged: bool,
    /// Fogging risk: the margin to the coldest glass, K (re-armed 1 K further [eng]), and
    /// the pressure for the cabin's vapour pressure, Pa.
    risk_margin_k: f64,
    p_pa: f64,
    at_risk: bool,
    events: Vec<Event>,
}

impl Watch {
    fn new(fog_film_g_m2: f64, risk_margin_k: f64, p_pa: f64) -> Watch {
        Watch {
            co2_on: CO2_LIMITS_PPM.map(psychro::co2_ratio_from_ppm),
            co2_off: CO2_LIMITS_PPM.map(|l| psychro::co2_ratio_from_ppm(l - CO2_REARM_PPM)),
            co2_high: [false; 2],
            fog_on_g_m2: fog_film_g_m2,
            fog_off_g_m2: 0.5 * fog_film_g_m2,
            fogged: false,
            risk_margin_k,
            p_pa,
            at_risk: false,
            events: Vec::new(),
        }
    }

    /// Fogged glass: the thickest film on any glass against the two levels; fogging risk:
    /// the cabin's vapour pressure against saturation at the coldest glass less the margin
    /// (the dew point's test without solving for it: one saturation pressure a step).
    #[inline(always)]
    fn look_glass(&mut self, t_s: f64, film_max_g_m2: f64, t_glass_min_c: f64, w_cabin: f64) {
        let fog = if !self.fogged && film_max_g_m2 > self.fog_on_g_m2 {
            Some(EventKind::Fogged)
        } else if self.fogged && film_max_g_m2 < self.fog_off_g_m2 {
            Some(EventKind::FogCleared)
        } else {
            None
        };
        if let Some(kind) = fog {
            self.fogged = !self.fogged;
            self.events.push(Event { t_s, kind });
        }
        let p_w = psychro::pw_from_w(w_cabin, self.p_pa);
        let margin = self.risk_margin_k + if self.at_risk { 1.0 } else { 0.0 };
        let near = p_w > psychro::p_ws_pa(t_glass_min_c - margin);
        if near != self.at_risk {
            self.at_risk = near;
            let kind = if near {
                EventKind::FogRisk
            } else {
                EventKind::FogRiskGone
            };
            self.events.push(Event { t_s, kind });
        }
    }

    #[inline(always)]
    fn look(&mut self, tot: &mut Totals, t_s: f64, c_co2: f64) {
        for (i, &level) in CO2_LIMITS_PPM.iter().enumerate() {
            let kind = if !self.co2_high[i] && c_co2 > self.co2_on[i] {
                if tot.co2_above_s[i].is_none() {
                    tot.co2_above_s[i] = Some(t_s);
                }
                EventKind::Co2Above(level)
            } else if self.co2_high[i] && c_co2 < self.co2_off[i] {
                EventKind::Co2Below(level)
            } else {
                continue;
            };
            self.co2_high[i] = !self.co2_high[i];
            self.events.push(Event { t_s, kind });
        }
    }
}

pub struct Engine {
    model: Model,
    cycle: Cycle,
    route: Route,
    dt_s: f64,
    steps: u64,
    /// End of the run, s (the cycle's duration), and the steps it takes: the first n with
    /// n·dt ≥ end.
    end_s: f64,
    n_steps: u64,
    /// Where the cycle and track searches stand (the last instant sampled).
    segment: Segment,
    track_hint: usize,
    /// The instant `signals()` shows and the search positions that find it again (its
    /// cycle sample and pose are recomputed on request, not copied every step).
    last_t_s: f64,
    last_hint: (usize, usize),
    /// Kinematics at the end of the last step (at `next_t_s`): the start of the next.
    next_t_s: f64,
    next_k: Kinematics,
    next_hint: (usize, usize),
    totals: Totals,
    watch: Watch,
    initial_energy_j: f64,
    /// The weather file along the run, when there is one.
    outside: Option<Outside>,
    /// Why the run stopped before its end (the solver's one-line error), if it did.
    error: Option<String>,
    /// The signals of the last step's start, kept when the run ends (`signals()` then shows
    /// the end): a trace row due at that start shows them.
    last_step: Option<Box<Signals>>,
    /// Kinematics given from outside ([`Engine::advance_given`]), the time they reached and
    /// the distance driven under them: the cycle is not sampled once they are.
    given: Option<(Given, f64, f64)>,
    /// Step with the AVX2 build of `advance` (the CPU has it).
    #[cfg_attr(not(target_arch = "x86_64"), allow(dead_code))]
    wide: bool,
}

/// Whether this CPU runs the AVX2 builds (of the step, and of the trace rows).
pub(crate) fn wide_simd() -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        std::arch::is_x86_feature_detected!("avx2")
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        false
    }
}

/// What an engine takes to run a cycle: the model's parameters, where the cycle is driven,
/// the step and the weather file (if any). `Config` gives one (`Engine::new(config, cycle)`).
#[derive(Debug, Clone, PartialEq)]
pub struct RunParams {
    pub model: ModelParams,
    pub route: RouteParams,
    /// Fixed integration step, s.
    pub dt_s: f64,
    /// A weather file and the run's start in its year; with one, the outdoor air, wind and
    /// sun follow the file (`[ambient]`, `convection.wind_*` and the sun's place, time and
    /// sky give way to it).
    pub weather: WeatherParams,
}

impl RunParams {
    /// Every range and joint constraint of [`keys`] and of the model's keys; the first
    /// failure names its key.
    pub fn validate(&self) -> Result<(), String> {
        self.validate_set(&|_| false)
    }

    /// [`validate`](Self::validate), naming among the keys a constraint reads the one `set`
    /// says the user set.
    pub fn validate_set(&self, set: &dyn Fn(&str) -> bool) -> Result<(), String> {
        keys().check(self, set)?;
        self.model.validate_set(set)
    }
}

/// The keys of a run that are not the model's: the step, the route and the weather file.
pub fn keys() -> &'static Schema<RunParams> {
    static KEYS: LazyLock<Schema<RunParams>> = LazyLock::new(|| {
        Schema::new(
            vec![
                num(
                    "sim.dt_s",
                    |r: &RunParams| r.dt_s,
                    0.001,
                    1.0,
                    "engine step, s: no solver step is longer (0.001..1)",
                ),
                other(
                    "route.kind",
                    Type::Choice(&["straight", "track"]),
                    "a straight road or a track",
                ),
                num(
                    "route.heading_deg",
                    |r: &RunParams| r.route.heading_deg,
                    -360.0,
                    360.0,
                    "straight road, degrees CCW from east",
                ),
                other(
                    "route.track",
                    Type::Text("text"),
                    "track: `lap` or a track file",
                ),
                other(
                    "weather.file",
                    Type::Text("text"),
                    "EPW (.epw) or NREL TMY3 CSV; \"\" = none: [ambient], the wind and the sun as set",
                ),
                other(
                    "weather.start",
                    Type::Text("write MM-DDTHH:MM, e.g. 07-21T14:00 (local standard time)"),
                    "where the run starts in the file's year, MM-DDTHH:MM local standard time",
                ),
            ],
            vec![Joint {
                keys: vec!["weather.start".into()],
                rule: "weather.start: MM-DDTHH:MM, a day of the year and a time in it".into(),
                check: Box::new(|r: &RunParams, _: &dyn Fn(&str) -> bool| r.weather.validate()),
            }],
        )
    });
    &KEYS
}

/// How often the engine gives the model the weather of the moment, simulated s: as often as
/// the model moves its sun. Hourly records interpolated linearly move little in 10 s (a
/// 4 K/h swing: 0.011 K); between two boundaries the last one holds.
pub const OUTDOOR_REFRESH_S: f64 = 10.0;

/// A weather file along a run: the data (read once per process), where the run starts in
/// its year, when the next boundary is due, and the ambient so far for the summary's mean.
#[derive(Debug, Clone)]
struct Outside {
    weather: Arc<Weather>,
    start_h: f64,
    next_s: f64,
    /// The ambient of the boundary in force, since when, and the integral before it, °C·s.
    t_c: f64,
    since_s: f64,
    sum_c_s: f64,
}

impl Outside {
    /// The model takes the boundary at `t_s` (the start of a step), if one is due.
    #[inline(always)]
    fn refresh(&mut self, model: &mut Model, t_s: f64) {
        if t_s < self.next_s {
            return;
        }
        let o = self.weather.outdoor(self.start_h, t_s, &model.params().sun);
        model.set_outdoor(&o);
        self.sum_c_s += self.t_c * (t_s - self.since_s);
        (self.t_c, self.since_s) = (o.t_c, t_s);
        self.next_s = ((t_s / OUTDOOR_REFRESH_S).floor() + 1.0) * OUTDOOR_REFRESH_S;
    }

    /// Mean ambient over the run's first `dur_s`, °C.
    fn mean_t_c(&self, dur_s: f64) -> f64 {
        if dur_s > 0.0 {
            (self.sum_c_s + self.t_c * (dur_s - self.since_s)) / dur_s
        } else {
            self.t_c
        }
    }
}

impl Engine {
    /// The weather file's records the run reads, when it has one.
    pub fn weather(&self) -> Option<&Weather> {
        self.outside.as_ref().map(|o| &*o.weather)
    }

    pub fn new(run: impl Into<RunParams>, cycle: Cycle) -> Result<Engine, String> {
        let mut run = run.into();
        run.validate()?;
        let route = Route::for_cycle(&cycle, &run.route)?;
        let dt_s = run.dt_s;
        // With a weather file the run starts in the file's weather at its start: the cabin's
        // initial state (at the ambient unless set) too.
        let mut outside = None;
        let mut first = None;
        if let Some(weather) = run.weather.load()? {
            let start_h = run.weather.start_hour_of_year()?;
            let o: Outdoor = weather.outdoor(start_h, 0.0, &run.model.sun);
            o.apply_to(&mut run.model);
            // The sun's place and clock as the file's (shown; its position comes with `o`).
            run.model.sun = weather.sun_params(start_h, &run.model.sun);
            outside = Some(Outside {
                weather,
                start_h,
                next_s: OUTDOOR_REFRESH_S,
                t_c: o.t_c,
                since_s: 0.0,
                sum_c_s: 0.0,
            });
            first = Some(o);
        }
        let mut model = Model::new(run.model);
        if let Some(o) = &first {
            model.set_outdoor(o);
        }
        let cond = &model.params().condensation;
        let watch = Watch::new(cond.fog_film_g_m2, cond.risk_margin_k, model.p_pa());
        let end_s = cycle.duration_s();
        let mut e = Engine {
            initial_energy_j: model.stored_energy_j(),
            model,
            cycle,
            route,
            dt_s,
            steps: 0,
            end_s,
            n_steps: steps_to(end_s, dt_s),
            segment: Segment::default(),
            track_hint: 0,
            last_t_s: 0.0,
            last_hint: (0, 0),
            next_t_s: f64::NAN,
            next_k: Kinematics::default(),
            next_hint: (0, 0),
            totals: Totals {
                t_cabin_max_c: f64::NEG_INFINITY,
                ..Default::default()
            },
            watch,
            outside,
            error: None,
            last_step: None,
            given: None,
            wide: wide_simd(),
        };
        e.peek();
        Ok(e)
    }

    /// Simulated time of the state, s.
    pub fn time_s(&self) -> f64 {
        if let Some((_, t_s, _)) = self.given {
            return t_s;
        }
        (self.steps as f64 * self.dt_s).min(self.end_s)
    }

    /// The model's parameters as they stand (changed only through [`apply`](Self::apply)).
    pub fn params(&self) -> &ModelParams {
        self.model.params()
    }

    /// The model, to read (its state, stored energy, capacities).
    pub fn model(&self) -> &Model {
        &self.model
    }

    /// The drive cycle being run.
    pub fn cycle(&self) -> &Cycle {
        &self.cycle
    }

    /// Running totals over the run so far.
    pub fn totals(&self) -> &Totals {
        &self.totals
    }

    /// The thresholds crossed so far, in order.
    pub fn events(&self) -> &[Event] {
        &self.watch.events
    }

    /// The events after the first `*seen`, which becomes their count (a consumer's own
    /// bookmark, for an event log).
    pub fn new_events(&self, seen: &mut usize) -> &[Event] {
        let all = &self.watch.events;
        let new = &all[(*seen).min(all.len())..];
        *seen = all.len();
        new
    }

    pub fn steps(&self) -> u64 {
        self.steps
    }

    pub fn dt_s(&self) -> f64 {
        self.dt_s
    }

    pub fn end_s(&self) -> f64 {
        self.end_s
    }

    /// Whether the run is over: at its end, or stopped by an error ([`error`](Self::error)).
    pub fn finished(&self) -> bool {
        self.steps >= self.n_steps || self.error.is_some()
    }

    /// Why the run stopped early, if it did: the solver's one-line error (the state left
    /// physical bounds or stopped being finite), naming the simulated time and the node.
    pub fn error(&self) -> Option<&str> {
        self.error.as_deref()
    }

    /// The solver's work so far.
    pub fn solver_stats(&self) -> crate::physics::model::SolverStats {
        self.model.solver_stats()
    }

    /// Kinematics at `t_s`, sampled forward from the last hints.
    #[inline(always)]
    fn sample_at(&mut self, t_s: f64) -> Kinematics {
        let s = self.cycle.sample_in(t_s, &mut self.segment);
        let (yaw_rad, a_lat_mps2) = self.route.heading(&self.cycle, &s, &mut self.track_hint);
        Kinematics {
            t_s,
            speed_mps: s.speed_mps,
            accel_mps2: s.accel_mps2,
            a_lat_mps2,
            grade: s.grade,
            grade_per_s: s.grade_per_s,
            yaw_rad,
            parked: self.cycle.is_parked(s.pass_t_s),
        }
    }

    /// Cycle sample and pose of the instant `signals()` shows.
    fn last_kinematics(&self) -> (CycleSample, Pose) {
        if let Some((g, _, distance_m)) = self.given {
            let s = CycleSample {
                speed_mps: g.speed_end_mps,
                accel_mps2: g.accel_mps2,
                distance_m,
                grade: g.grade,
                grade_per_s: 0.0,
                index: 0,
                pass_t_s: self.last_t_s,
            };
            let pose = Pose {
                yaw_rad: g.yaw_rad,
                ..Pose::default()
            };
            return (s, pose);
        }
        self.kinematics_at(self.last_t_s, &mut self.last_hint.clone())
    }

    /// Cycle sample and pose at any instant (pure kinematics: no model state), for consumers
    /// that show motion finer than the step; `hint` holds their own search positions.
    pub fn kinematics_at(&self, t_s: f64, hint: &mut (usize, usize)) -> (CycleSample, Pose) {
        let s = self.cycle.sample(t_s.clamp(0.0, self.end_s), hint.0);
        hint.0 = s.index;
        let pose = self.route.pose(&self.cycle, &s, &mut hint.1);
        (s, pose)
    }

    /// The instant `signals()` shows, s (cheaper than building them).
    pub fn shown_time_s(&self) -> f64 {
        self.last_t_s
    }

    /// The road under the run, as a world-plane polyline, m.
    pub fn road_polyline(&self) -> Vec<[f64; 2]> {
        self.route.polyline(&self.cycle)
    }

    /// Kinematics at the start of a step at `t_s` (the last step's end, unless a step was
    /// shortened or this is the first).
    #[inline(always)]
    fn kinematics(&mut self, t_s: f64) -> Kinematics {
        if self.next_t_s != t_s {
            self.next_k = self.sample_at(t_s);
            self.next_hint = (self.segment.index(), self.track_hint);
            self.next_t_s = t_s;
        }
        self.last_hint = self.next_hint;
        self.last_t_s = t_s;
        self.next_k
    }

    /// Whether the kinematics come from outside ([`advance_given`](Self::advance_given)),
    /// which evaluates the state reached after each of its steps.
    pub fn is_given(&self) -> bool {
        self.given.is_some()
    }

    /// [`peek`](Self::peek) where a run stopped before its end: the weather's boundary due
    /// at this instant taken first, as the step that would start here takes it, so the
    /// state shown is that step's start.
    pub fn peek_at_stop(&mut self) {
        let t = self.time_s();
        if let Some(o) = &mut self.outside {
            o.refresh(&mut self.model, t);
        }
        self.peek();
    }

    /// Evaluate the fluxes at the current state without advancing (fills `signals()` before
    /// the first step and after the last).
    pub fn peek(&mut self) {
        let t = self.time_s();
        let k = self.kinematics(t);
        self.model.peek(&k);
    }

    /// One fixed step (shortened to land exactly on the cycle's end). No-op when finished.
    pub fn advance(&mut self) {
        self.advance_by(1);
    }

    /// `n` steps back to back (fewer if the run ends first): what `n` calls of `advance`
    /// do, without returning to the caller between them.
    pub fn advance_by(&mut self, n: u64) {
        #[cfg(target_arch = "x86_64")]
        if self.wide {
            // SAFETY: `wide` is set only when the CPU reports AVX2 (`wide_simd`).
            return unsafe { self.advance_by_avx2(n) };
        }
        self.advance_by_any(n);
    }

    /// The same steps compiled for AVX2: the array updates go four wide instead of two. No
    /// fused multiply-add (Rust never contracts `a * b + c`) and no reassociation, so the
    /// numbers are bit for bit those of the baseline build (a test checks).
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    fn advance_by_avx2(&mut self, n: u64) {
        self.advance_by_any(n);
    }

    #[inline(always)]
    fn advance_by_any(&mut self, n: u64) {
        let n = n.min(self.n_steps.saturating_sub(self.steps));
        for _ in 0..n {
            if self.error.is_some() {
                return;
            }
            self.advance_one();
        }
    }

    /// One step, inlined into each instruction-set variant of `advance_by`: the model is
    /// advanced piece by piece between the cycle's samples inside it (the speed is linear
    /// on each), so no solver step straddles a kink of the trace.
    #[inline(always)]
    fn advance_one(&mut self) {
        let t = self.steps as f64 * self.dt_s;
        let k0 = self.kinematics(t);
        if let Some(o) = &mut self.outside {
            o.refresh(&mut self.model, t);
        }
        let t1 = fmin((self.steps + 1) as f64 * self.dt_s, self.end_s);
        let (mut a, mut ka, mut first) = (t, k0, true);
        // The gear is chosen at the cycle's samples and at whole seconds, whatever the
        // step: at `sim.dt_s` 1 s (the default) that is every piece's start, and a finer
        // step shifts at the same instants, so its answer converges to the default's model
        // (a gear chosen at every 0.05 s put the converged run of a cold UDDS in auto
        // 0.23 K from the default's, which no tolerance closed; userpass13 #1).
        let mut at_sample = self.cycle.is_sample_time(a, self.segment.index());
        loop {
            let mut seg_end = self.cycle.segment_end_s(a, self.segment.index());
            if seg_end <= a + 1e-9 {
                at_sample = true;
                // On a sample within rounding (a lap's offset added to its times): the
                // piece starts in the next segment.
                let nudged = a + 1e-6;
                ka = self.sample_at(nudged);
                ka.t_s = a;
                seg_end = self.cycle.segment_end_s(nudged, self.segment.index());
            }
            // Pieces end at the cycle's samples and at whole seconds (a step that does not
            // divide 1 s, or samples off the whole seconds, would otherwise start no piece
            // at some whole seconds, and shift there later than the default's run).
            let whole = a.floor() + 1.0;
            let b = [seg_end, whole]
                .into_iter()
                .filter(|&x| x > a + 1e-9 && x < t1 - 1e-9)
                .fold(t1, f64::min);
            // The piece's end as its own segment reaches it (the left limit at a sample).
            let mut kb = ka;
            kb.t_s = b;
            kb.speed_mps = fmax(ka.speed_mps + ka.accel_mps2 * (b - a), 0.0);
            kb.grade = ka.grade + ka.grade_per_s * (b - a);
            let shift = at_sample || (a - a.round()).abs() <= 1e-9;
            let r = self.model.step_piece(b - a, &ka, &kb, first, shift);
            if let Err(e) = r {
                self.error = Some(e);
                return;
            }
            first = false;
            if b >= t1 {
                break;
            }
            a = b;
            ka = self.sample_at(a);
            at_sample = true;
        }
        self.next_k = self.sample_at(t1);
        self.next_hint = (self.segment.index(), self.track_hint);
        self.next_t_s = t1;
        self.steps += 1;
        self.after_step(t, t1);
        if self.finished() {
            self.last_step = Some(Box::new(self.signals()));
            self.peek();
        }
    }

    /// The totals and the event watch after a step from `t` to `t1`.
    #[inline(always)]
    fn after_step(&mut self, t: f64, t1: f64) {
        let dt = t1 - t;
        let setpoint = self.model.params().control.setpoint_c;
        let t_cabin_c = self.model.out_t_cabin_c();
        accumulate(&mut self.totals, &self.model, t_cabin_c, dt, t, setpoint);
        self.watch.look(&mut self.totals, t, self.model.out_c_co2());
        let (film, t_glass, w) = self.model.out_glass_state();
        self.watch.look_glass(t, film, t_glass, w);
    }

    /// Take a direct normal and a diffuse horizontal irradiance, W/m², from outside (an FMU
    /// importer's) in place of the sun's own from the next step on, `None` keeping that part
    /// the sun's ([`Model::set_irradiance`]); [`signals`](Self::signals) show them at once.
    pub fn set_irradiance(&mut self, dni_w_m2: Option<f64>, dhi_w_m2: Option<f64>) {
        if !self.model.set_irradiance(dni_w_m2, dhi_w_m2) {
            return;
        }
        self.peek_reached();
    }

    /// [`peek`](Self::peek) under the kinematics in force: the last given ones at the end
    /// of their step, or the cycle's (a display between steps, an FMU's outputs after an
    /// input changed).
    pub fn peek_reached(&mut self) {
        match self.given {
            Some((g, t_s, _)) => self.model.peek(&given_kinematics(&g, 1.0, t_s)),
            None => self.peek(),
        }
    }

    /// Advance by `dt_s` from [`time_s`](Self::time_s) under kinematics given from outside
    /// (an FMU importer's inputs over one communication step, of any length; the speed
    /// linear from `g.speed_mps` to `g.speed_end_mps`, the rest held): the model steps as in
    /// [`advance`](Self::advance), in pieces of at most
    /// `sim.dt_s` (the solver's steps within each), with the same totals, events and weather
    /// boundaries; the cycle is not sampled from the first such step on. Afterwards
    /// [`signals`](Self::signals) show the state reached, at the new time, under `g`.
    /// An error (the solver's, or a step that is not a positive number) stops the run.
    pub fn advance_given(&mut self, dt_s: f64, g: &Given) -> Result<(), String> {
        if let Some(e) = &self.error {
            return Err(e.clone());
        }
        if !(dt_s.is_finite() && dt_s > 0.0) {
            return Err(format!(
                "a step of {dt_s} s: must be a positive number of seconds"
            ));
        }
        let t0 = self.time_s();
        let mut d_m = match self.given {
            Some((_, _, d)) => d,
            None => self.last_kinematics().0.distance_m,
        };
        let n = (dt_s / self.dt_s * (1.0 - 1e-12)).ceil().max(1.0) as u64;
        let mut t = t0;
        for i in 1..=n {
            let t1 = if i == n {
                t0 + dt_s
            } else {
                t0 + dt_s * i as f64 / n as f64
            };
            if let Some(o) = &mut self.outside {
                o.refresh(&mut self.model, t);
            }
            let k0 = given_kinematics(g, (t - t0) / dt_s, t);
            let k1 = given_kinematics(g, (t1 - t0) / dt_s, t1);
            self.last_t_s = t;
            // The gear at the communication point (the importer's sample) and at whole
            // seconds, as a cycle's run chooses it: a finer `sim.dt_s` converges.
            let shift = i == 1 || (t - t.round()).abs() <= 1e-9;
            if let Err(e) = self.model.step_piece(t1 - t, &k0, &k1, true, shift) {
                self.error = Some(e.clone());
                return Err(e);
            }
            d_m += 0.5 * (k0.speed_mps + k1.speed_mps) * (t1 - t);
            self.given = Some((*g, t1, d_m));
            self.steps += 1;
            self.after_step(t, t1);
            t = t1;
        }
        self.last_t_s = t;
        self.model.peek(&given_kinematics(g, 1.0, t));
        Ok(())
    }
}

/// The model's kinematics at `t_s`, a fraction `f` through a step under `g` (no lateral
/// acceleration, never parked).
fn given_kinematics(g: &Given, f: f64, t_s: f64) -> Kinematics {
    Kinematics {
        t_s,
        speed_mps: fmax(g.speed_mps + (g.speed_end_mps - g.speed_mps) * f, 0.0),
        accel_mps2: g.accel_mps2,
        a_lat_mps2: 0.0,
        grade: g.grade,
        grade_per_s: 0.0,
        yaw_rad: g.yaw_rad,
        parked: false,
    }
}

/// The first n with n·dt ≥ end (exactly as the step loop computes time).
fn steps_to(end_s: f64, dt_s: f64) -> u64 {
    let mut n = (end_s / dt_s).ceil().max(0.0) as u64;
    while n > 0 && (n - 1) as f64 * dt_s >= end_s {
        n -= 1;
    }
    while (n as f64 * dt_s) < end_s {
        n += 1;
    }
    n
}

/// Whether the climate control can condition the cabin's air now: comfort is what it
/// brings, so a soak that passes through the band on its way up is no time to comfort
/// (userpass4 #2, review30 #1). Not with it off; not in an ICE parked with its engine off
/// (no compressor, no coolant flow); not in manual with the compressor off and the heat dial
/// at 0 (the blower only ventilates).
#[inline(always)]
fn conditions_the_air(m: &Model) -> bool {
    let p = m.params();
    match p.control.mode {
        ControlMode::Off => false,
        _ if m.out().engine_off => false,
        ControlMode::Manual => p.hvac.ac || p.hvac.heat > 0.0,
        ControlMode::Auto | ControlMode::Ideal => true,
    }
}

#[inline(always)]
fn accumulate(tot: &mut Totals, m: &Model, t_cabin_c: f64, dt: f64, t: f64, setpoint_c: f64) {
    let [r_e, r_w, r_c] = m.residuals();
    tot.residual_energy_j += r_e;
    tot.residual_energy_max_j = fmax(tot.residual_energy_max_j, r_e.abs());
    tot.residual_water_kg += r_w;
    tot.residual_water_max_kg = fmax(tot.residual_water_max_kg, r_w.abs());
    tot.residual_co2_kg += r_c;
    tot.residual_co2_max_kg = fmax(tot.residual_co2_max_kg, r_c.abs());
    tot.t_cabin_max_c = fmax(tot.t_cabin_max_c, t_cabin_c);
    tot.t_cabin_sum_c_s += t_cabin_c * dt;
    let on = conditions_the_air(m);
    tot.conditioned |= on;
    if on && tot.time_to_air_comfort_s.is_none() && (t_cabin_c - setpoint_c).abs() <= 1.0 {
        tot.time_to_air_comfort_s = Some(t);
    }
    // On the operative temperature (air and surfaces as the occupant feels them); computed
    // only until comfort is reached.
    if on && tot.time_to_comfort_s.is_none() && (m.out_t_operative_c() - setpoint_c).abs() <= 1.0 {
        tot.time_to_comfort_s = Some(t);
    }
    if tot.time_to_fog_s.is_none() && m.out_glass_condensing() {
        tot.time_to_fog_s = Some(t);
    }
    let p = m.params();
    if p.vehicle.powertrain == Powertrain::Ice && m.out().t_coolant_c > p.engine.coolant_boil_c {
        tot.coolant_boiling_s += dt;
    }
}

impl Engine {
    /// Apply a live setting between steps.
    pub fn apply(&mut self, s: &Setting) -> Result<(), String> {
        // What is shown stays what the last step computed, under its settings.
        self.model.change_params(|p| s.apply(p))
    }

    /// Apply the settings due at one step (a script's changes closer than a step apart) as
    /// one change: each checked in order as [`apply`](Self::apply) checks it, the model's
    /// derived parameters built once for all, so a step costs one rebuild however many
    /// changes it takes. The same parameters as applying them one by one (a test holds the
    /// two together). On the first one refused, those before it stay applied and its index
    /// comes with the message.
    pub fn apply_all<'s>(
        &mut self,
        settings: impl IntoIterator<Item = &'s Setting>,
    ) -> Result<(), (usize, String)> {
        let mut refused = None;
        self.model
            .change_params(|p| {
                for (i, s) in settings.into_iter().enumerate() {
                    if let Err(m) = s.apply(p) {
                        if i == 0 {
                            // Nothing changed: nothing is rebuilt, as for `apply`.
                            return Err(m);
                        }
                        refused = Some((i, m));
                        break;
                    }
                }
                Ok(())
            })
            .map_err(|m| (0, m))?;
        refused.map_or(Ok(()), Err)
    }

    /// The signals of the last step's start, also once the run has ended (when
    /// [`signals`](Self::signals) shows the end): what a trace row at that start writes.
    pub fn step_signals(&self) -> Signals {
        match &self.last_step {
            Some(s) => **s,
            None => self.signals(),
        }
    }

    /// The signals of the instant the last step started from (or the current one before the
    /// first step and after the last).
    pub fn signals(&self) -> Signals {
        let o = self.model.out();
        let p = self.model.p_pa();
        let (s, pose) = self.last_kinematics();
        let cond = &self.model.params().condensation;
        let t_dew_c = psychro::dew_point_c(psychro::pw_from_w(o.w_cabin, p));
        let comfort = self.model.comfort(&o);
        Signals {
            time_s: self.last_t_s,
            speed_mps: s.speed_mps,
            accel_mps2: s.accel_mps2,
            distance_m: s.distance_m,
            pose,
            rpm: o.rpm,
            // An EV has no gearbox: gear 0 (its single reduction is not a gear to show).
            gear: if self.model.params().vehicle.powertrain == Powertrain::Ice {
                o.gear + 1
            } else {
                0
            },
            t_cabin_c: o.t_cabin_c,
            rh_cabin: psychro::rh_from_w(o.t_cabin_c, o.w_cabin, p),
            w_cabin_kg_kg: o.w_cabin,
            co2_ppm: psychro::co2_ppm_from_ratio(o.c_co2),
            t_vent_c: o.vent.t_c,
            rh_vent: psychro::rh_from_w(o.vent.t_c, o.vent.w, p),
            t_evap_out_c: o.evap_out.t_c,
            t_coil_c: o.t_coil_c,
            t_dew_c,
            fogged: o.glass_condensing || o.film_g_m2.iter().any(|&f| f > cond.fog_film_g_m2),
            fog_risk: o
                .t_glass_in_c
                .iter()
                .any(|&t| t - t_dew_c < cond.risk_margin_k),
            setpoint_c: self.model.params().control.setpoint_c,
            wheel_loads_n: self
                .model
                .params()
                .vehicle
                .wheel_loads_n(s.accel_mps2, pose.a_lat_mps2),
            comfort,
            t_sunlit_c: self.model.sunlit_surface_seeing_c(&o, comfort.t_mrt_c),
            out: o,
        }
    }

    /// The run's summary so far.
    pub fn summary(&self, wall_s: f64) -> Summary {
        let cfg = self.model.params();
        let t = &self.totals;
        let dur = self.time_s();
        let dist = self.last_kinematics().0.distance_m.max(0.0);
        let kj = |j: f64| j / 1e3;
        let ice = cfg.vehicle.powertrain == Powertrain::Ice;
        let f = self.model.integrated();
        let fuel_l = f.fuel_hvac_kg_s / cfg.engine.fuel_density_kg_l;
        let traction_l = f.fuel_traction_kg_s / cfg.engine.fuel_density_kg_l;
        let stored_change = self.model.stored_energy_j() - self.initial_energy_j;
        let sig = self.signals();
        Summary {
            cycle: self.cycle.name.clone(),
            powertrain: if ice { "ice" } else { "ev" }.into(),
            control_mode: cfg.control.mode.name().into(),
            convection_model: cfg.convection.model.name().into(),
            duration_s: dur,
            distance_m: dist,
            steps: self.steps,
            dt_s: self.dt_s,
            solver_steps: self.model.solver_stats().steps,
            solver_rejected: self.model.solver_stats().rejected,
            solver_jacobians: self.model.solver_stats().jacobians,
            tol: cfg.solver.tol,
            incomplete: self.error.clone(),
            wall_s,
            t_amb_c: match &self.outside {
                Some(o) => o.mean_t_c(dur),
                None => cfg.ambient.t_c,
            },
            t_cabin_final_c: self.model.t_cabin_c(),
            rh_cabin_final: sig.rh_cabin,
            co2_final_ppm: self.model.co2_ppm(),
            // The grid's maximum takes each step's start; the run's end is the last instant.
            t_cabin_max_c: fmax(t.t_cabin_max_c, self.model.t_cabin_c()),
            t_cabin_mean_c: if dur > 0.0 {
                t.t_cabin_sum_c_s / dur
            } else {
                self.model.t_cabin_c()
            },
            time_to_comfort_s: t.time_to_comfort_s,
            time_to_air_comfort_s: t.time_to_air_comfort_s,
            comfort_counted: t.conditioned,
            t_mrt_final_c: sig.comfort.t_mrt_c,
            t_op_final_c: sig.comfort.t_op_c,
            pmv_final: sig.comfort.pmv,
            ppd_final_pct: sig.comfort.ppd_pct,
            pmv_final_in_iso_range: sig.comfort.in_iso_range,
            co2_above_1000_ppm_s: t.co2_above_s[0],
            co2_above_2000_ppm_s: t.co2_above_s[1],
            loads_kj: LoadsKj(f.loads.map(kj)),
            e_evap_kj: kj(f.q_evap_w),
            e_compressor_kj: kj(f.p_compressor_w),
            e_blower_kj: kj(f.p_blower_w),
            e_heater_kj: kj(f.q_heater_w),
            e_heater_elec_kj: kj(f.p_heater_w),
            condensate_g: f.condensate_kg_s * 1e3,
            glass_water_g: f.glass_water_kg_s * 1e3,
            fog_water_g: f.fog_kg_s * 1e3,
            time_to_fog_s: t.time_to_fog_s,
            coolant_boiling_s: ice.then_some(t.coolant_boiling_s),
            fuel_hvac_g: ice.then_some(f.fuel_hvac_kg_s * 1e3),
            fuel_hvac_l: ice.then_some(fuel_l),
            // Per distance, as a share of the traction fuel and of the range: none where
            // the car did not drive (a parked phase alone), not a 0 (or 100 %) that reads
            // as a result.
            fuel_hvac_l_per_100km: (ice && dist > 0.0).then(|| economy::l_per_100km(fuel_l, dist)),
            fuel_traction_l: ice.then_some(traction_l),
            fuel_traction_l_per_100km: (ice && dist > 0.0)
                .then(|| economy::l_per_100km(traction_l, dist)),
            fuel_hvac_pct: (ice && traction_l > 0.0).then(|| 100.0 * fuel_l / traction_l),
            ev_hvac_kwh: (!ice).then_some(f.p_hvac_battery_w / 3.6e6),
            ev_drive_kwh: (!ice).then_some(f.p_drive_battery_w / 3.6e6),
            ev_range_penalty_pct: (!ice && dist > 0.0 && f.p_drive_battery_w > 0.0)
                .then(|| economy::range_penalty_pct(f.p_drive_battery_w, f.p_hvac_battery_w)),
            residual_energy_j: t.residual_energy_j,
            residual_energy_max_step_j: t.residual_energy_max_j,
            residual_energy_rel: t.residual_energy_j.abs() / f.throughput_w.abs().max(1.0),
            residual_water_g: t.residual_water_kg * 1e3,
            residual_water_max_step_g: t.residual_water_max_kg * 1e3,
            residual_co2_g: t.residual_co2_kg * 1e3,
            residual_co2_max_step_g: t.residual_co2_max_kg * 1e3,
            stored_energy_change_kj: kj(stored_change),
            ideal_mode: cfg.control.mode == ControlMode::Ideal,
        }
    }
}

/// The summary of a run (`play --summary`), flat so sweeps can tabulate it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Summary {
    pub cycle: String,
    pub powertrain: String,
    pub control_mode: String,
    pub convection_model: String,
    pub duration_s: f64,
    pub distance_m: f64,
    pub steps: u64,
    pub dt_s: f64,
    /// The solver's work: steps accepted and rejected, Jacobians formed; and its tolerance
    /// (`sim.tol`).
    pub solver_steps: u64,
    pub solver_rejected: u64,
    pub solver_jacobians: u64,
    pub tol: f64,
    /// Why the run stopped before its end (the solver's error), when it did: the summary
    /// then covers the run up to that instant only.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub incomplete: Option<String>,
    pub wall_s: f64,
    /// The ambient, °C; with a weather file, its mean over the run.
    pub t_amb_c: f64,
    pub t_cabin_final_c: f64,
    pub rh_cabin_final: f64,
    pub co2_final_ppm: f64,
    pub t_cabin_max_c: f64,
    pub t_cabin_mean_c: f64,
    /// First time the operative temperature is within 1 K of the set-point, s.
    pub time_to_comfort_s: Option<f64>,
    /// First time the cabin air is within 1 K of the set-point, s.
    pub time_to_air_comfort_s: Option<f64>,
    /// Whether the climate control could condition the air at any step: without, the times
    /// to comfort are not counted, and the table and compare's verdict say so (not in JSON).
    #[serde(skip)]
    pub comfort_counted: bool,
    /// The driver at the end: mean radiant and operative temperature (°C), PMV, PPD (%).
    pub t_mrt_final_c: f64,
    pub t_op_final_c: f64,
    pub pmv_final: f64,
    pub ppd_final_pct: f64,
    /// Whether that PMV and its inputs lie in ISO 7730's range of application (§4: air
    /// 10–30 °C, mean radiant 10–40 °C, relative air speed 0–1 m/s, PMV −2…+2, …); outside
    /// it PMV and PPD are an extrapolation of Fanger's model, not a predicted vote.
    pub pmv_final_in_iso_range: bool,
    /// First time cabin CO₂ rose above 1,000 and 2,000 ppm, s.
    pub co2_above_1000_ppm_s: Option<f64>,
    pub co2_above_2000_ppm_s: Option<f64>,
    /// The nine loads and their total over the run, kJ (`q_met_kj` … `q_tot_kj`).
    #[serde(flatten)]
    pub loads_kj: LoadsKj,
    pub e_evap_kj: f64,
    pub e_compressor_kj: f64,
    pub e_blower_kj: f64,
    pub e_heater_kj: f64,
    pub e_heater_elec_kj: f64,
    pub condensate_g: f64,
    /// Water condensed onto the glass, net of what dried off (the films at the end), g.
    pub glass_water_g: f64,
    /// Water the cabin air held above saturation, condensed out as fog, g.
    pub fog_water_g: f64,
    /// First time water condensed on a glass, s.
    pub time_to_fog_s: Option<f64>,
    /// ICE: time the coolant spent past its boiling point (`engine.coolant_boil_c`), s; more
    /// than 0 when the engine made more heat than the radiator could shed.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub coolant_boiling_s: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub fuel_hvac_g: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub fuel_hvac_l: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub fuel_hvac_l_per_100km: Option<f64>,
    /// Traction fuel (ICE): what the cycle burns without the HVAC, L and L/100 km.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub fuel_traction_l: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub fuel_traction_l_per_100km: Option<f64>,
    /// The HVAC's fuel (compressor and blower) as a share of the traction fuel, %. Not the
    /// AC fuel penalty, which compares an AC-on run with an AC-off one
    /// (`procedure::ac_fuel_penalty_pct`, docs/validation.md case 3).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub fuel_hvac_pct: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub ev_hvac_kwh: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub ev_drive_kwh: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub ev_range_penalty_pct: Option<f64>,
    pub residual_energy_j: f64,
    pub residual_energy_max_step_j: f64,
    pub residual_energy_rel: f64,
    pub residual_water_g: f64,
    pub residual_water_max_step_g: f64,
    pub residual_co2_g: f64,
    pub residual_co2_max_step_g: f64,
    pub stored_energy_change_kj: f64,
    pub ideal_mode: bool,
}

/// Each load over a run, kJ; written as `q_met_kj` … `q_tot_kj`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LoadsKj(pub Loads);

impl std::ops::Index<Load> for LoadsKj {
    type Output = f64;
    fn index(&self, l: Load) -> &f64 {
        &self.0[l]
    }
}

impl Serialize for LoadsKj {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeMap;
        let mut m = s.serialize_map(Some(Load::ALL.len()))?;
        for (l, v) in self.0.iter() {
            m.serialize_entry(&format!("{}_kj", l.info().key), &v)?;
        }
        m.end()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The sun moved every 10 simulated seconds against the exact path (moved at every
    /// piece): a car parked for an hour of a July morning (08:00, the sun climbing about
    /// 12° in the hour, where its motion matters most) ends within 0.01 K of cabin air and
    /// 0.2 % of the solar heat (direct, diffuse, reflected) of the exact run. A sun that never moved after the start
    /// misses by far more, so the test can tell a stuck refresh.
    #[test]
    fn the_ten_second_sun_is_the_exact_sun() {
        let cfg =
            crate::run::build_config(&[], &["sun.clock_time_h=8".into(), "hvac.ac=false".into()])
                .unwrap();
        let parked = Cycle::new("parked", vec![0.0, 3600.0], vec![0.0, 0.0]);
        let run = |period_s: f64| {
            let mut e = Engine::new(cfg.clone(), parked.clone()).unwrap();
            e.model.set_sun_refresh_s(period_s);
            e.advance_by(3600);
            let s = e.summary(0.0);
            let l = &s.loads_kj;
            (
                s.t_cabin_final_c,
                l[Load::Dir] + l[Load::Dif] + l[Load::Ref],
            )
        };
        let (t_exact, sun_exact) = run(0.0);
        let (t_10, sun_10) = run(10.0);
        let (t_stuck, _) = run(f64::INFINITY);
        assert!((t_10 - t_exact).abs() < 0.01, "{t_10} against {t_exact} °C");
        let rel = (sun_10 - sun_exact).abs() / sun_exact;
        assert!(rel < 2e-3, "{sun_10} against {sun_exact} kJ of sun");
        assert!(
            (t_stuck - t_exact).abs() > 0.1,
            "stuck {t_stuck} against {t_exact} °C"
        );
    }
    use crate::config::ConfigBuilder;
    use std::path::Path;

    /// The AVX2 build of the step and the baseline one give the same bits at every step.
    /// On an x86-64 CPU without AVX2 the wide build cannot run, and the test fails rather
    /// than pass having compared nothing, unless CABIN_NO_AVX2=1 says the machine is known
    /// to lack it (other architectures have no wide build to compare).
    #[test]
    #[cfg(target_arch = "x86_64")]
    fn wide_and_baseline_steps_agree_bit_for_bit() {
        if !wide_simd() {
            assert!(
                std::env::var_os("CABIN_NO_AVX2").is_some(),
                "this CPU has no AVX2: the wide step is not tested here (CABIN_NO_AVX2=1 to accept that)"
            );
            return;
        }
        let dir = Path::new(env!("CARGO_MANIFEST_DIR"));
        let variants: [(&str, &[&str]); 3] = [
            ("udds", &[]),
            ("lap", &["control.mode=auto", "ambient.t_c=38"]),
            (
                "us06",
                &["vehicle.powertrain=ev", "ambient.t_c=-5", "sim.tol=0.001"],
            ),
        ];
        for (name, sets) in variants {
            let mut b = ConfigBuilder::default();
            for kv in sets {
                b.set(kv).unwrap();
            }
            let cfg = b.build().unwrap();
            let cycle = crate::cycle::load(name, dir).unwrap();
            let mut wide = Engine::new(cfg.clone(), cycle.clone()).unwrap();
            let mut base = Engine::new(cfg, cycle).unwrap();
            assert!(wide.wide);
            base.wide = false;
            while !wide.finished() {
                wide.advance();
                base.advance();
                assert_eq!(
                    wide.signals(),
                    base.signals(),
                    "{name} at {} s",
                    wide.time_s()
                );
                assert_eq!(wide.totals, base.totals, "{name} at {} s", wide.time_s());
                assert_eq!(wide.model.integrated(), base.model.integrated(), "{name}");
            }
            assert!(base.finished());
        }
    }

    /// Kinematics given step by step (an FMU's inputs) drive the model as the cycle does:
    /// on a steady 15 m/s cruise with the defaults the cabin air after 420 s, reached in
    /// communication steps
    /// of 0.1 s and of 7 s, is the cycle run's within the solver's stated accuracy
    /// (docs/model.md, "Solver": 0.05 K), and the distance is 15 m/s × 420 s.
    #[test]
    fn given_kinematics_drive_the_model_as_the_cycle_does() {
        let cfg = crate::config::Config::default();
        let cycle = Cycle::new("steady", vec![0.0, 600.0], vec![15.0, 15.0]);
        let mut by_cycle = Engine::new(cfg.clone(), cycle.clone()).unwrap();
        by_cycle.advance_by(420);
        by_cycle.peek();
        let want = by_cycle.signals().t_cabin_c;
        // The defaults' AC has pulled the cabin well below the 30 °C ambient by then.
        assert!(want < cfg.model.ambient.t_c - 2.0, "{want}");
        let g = Given {
            speed_mps: 15.0,
            speed_end_mps: 15.0,
            accel_mps2: 0.0,
            grade: 0.0,
            yaw_rad: cfg.route.heading_deg.to_radians(),
        };
        for (h, n) in [(0.1, 4200), (7.0, 60)] {
            let mut e = Engine::new(cfg.clone(), cycle.clone()).unwrap();
            for _ in 0..n {
                e.advance_given(h, &g).unwrap();
            }
            let s = e.signals();
            assert!((s.time_s - 420.0).abs() < 1e-9 && (e.time_s() - 420.0).abs() < 1e-9);
            assert!(
                (s.t_cabin_c - want).abs() < 0.05,
                "h {h}: {} against {want}",
                s.t_cabin_c
            );
            assert!(
                (s.distance_m - 6300.0).abs() < 1e-6,
                "h {h}: {}",
                s.distance_m
            );
            assert_eq!(s.speed_mps, 15.0);
        }
        // A first step of the smallest positive number, then ordinary ones: the second
        // hung, its steps divided into steps of 0 s (userpass14 #1).
        for tiny in [5e-324, 1e-310, 1e-17] {
            let mut e = Engine::new(cfg.clone(), cycle.clone()).unwrap();
            e.advance_given(tiny, &g).unwrap();
            e.advance_given(1.0, &g).unwrap();
            e.advance_given(0.5, &g).unwrap();
            assert!((e.time_s() - 1.5).abs() < 1e-12, "{tiny}: {}", e.time_s());
            assert!(
                e.solver_stats().steps < 40,
                "{tiny}: {:?}",
                e.solver_stats()
            );
        }
        let mut e = Engine::new(cfg, cycle).unwrap();
        for bad in [0.0, -1.0, f64::NAN, f64::INFINITY] {
            assert!(
                e.advance_given(bad, &g).unwrap_err().contains("positive"),
                "{bad}"
            );
        }
    }

    /// The gear changes at the same instants whatever `sim.dt_s` (the cycle's samples and
    /// whole seconds): a finer step converges to the default's model instead of a model
    /// that shifts up to a second earlier (userpass13 #1). UDDS's gear at every second, at
    /// steps of 1, 0.25 and 0.05 s.
    #[test]
    fn the_gear_does_not_depend_on_the_step() {
        let dir = Path::new(env!("CARGO_MANIFEST_DIR"));
        let cycle = crate::cycle::load("udds", dir).unwrap();
        let gears = |dt: &str| {
            let mut b = crate::config::ConfigBuilder::default();
            b.set(&format!("sim.dt_s={dt}")).unwrap();
            let mut e = Engine::new(b.build().unwrap(), cycle.clone()).unwrap();
            let mut g = Vec::new();
            while !e.finished() {
                e.advance();
                if (e.time_s() - e.time_s().round()).abs() < 1e-9 {
                    g.push(e.signals().gear);
                }
            }
            g
        };
        let one = gears("1");
        assert!(one.iter().max() >= Some(&4), "{:?}", one.iter().max());
        assert_eq!(gears("0.25"), one);
        assert_eq!(gears("0.05"), one);
        // A step that does not divide 1 s (0.4 s never starts a piece at the odd whole
        // seconds) on a cycle whose samples are half a second off them (review33 #2).
        let shifted = crate::cycle::load("park:0.5+udds", dir).unwrap();
        let gears_of = |dt: &str| {
            let mut b = crate::config::ConfigBuilder::default();
            b.set(&format!("sim.dt_s={dt}")).unwrap();
            let mut e = Engine::new(b.build().unwrap(), shifted.clone()).unwrap();
            let mut g = Vec::new();
            while !e.finished() {
                e.advance();
                let t = e.time_s();
                // The state reached, as a row shows it (`signals` alone shows the last
                // step's start: 1.6 s at 0.4 s steps, 1 s at 1 s steps).
                if (t - t.round()).abs() < 1e-9 && (t.round() as i64) % 2 == 0 {
                    e.peek();
                    g.push(e.signals().gear);
                }
            }
            g
        };
        assert_eq!(gears_of("0.4"), gears_of("1"));
    }

    /// Irradiance given from outside takes the place of the sun's (docs/model.md, "Sun"):
    /// DNI = DHI = 0 under the default clear sky is the run with the sun off; under the
    /// fixed overhead sun a DNI of 500 W/m² is the run of `sun.fixed_w_m2 = 500`; at 02:00
    /// (the sun below the horizon) a given beam reaches nothing, a given diffuse does.
    #[test]
    fn given_irradiance_replaces_the_suns() {
        use crate::physics::load::Load;
        let run = |sets: &[&str], dni: Option<f64>, dhi: Option<f64>| {
            let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
            let cfg = crate::run::build_config(&[], &sets).unwrap();
            let cycle = Cycle::new("steady", vec![0.0, 600.0], vec![10.0, 10.0]);
            let mut e = Engine::new(cfg, cycle).unwrap();
            e.set_irradiance(dni, dhi);
            let g = Given {
                speed_mps: 10.0,
                speed_end_mps: 10.0,
                ..Given::default()
            };
            for _ in 0..120 {
                e.advance_given(1.0, &g).unwrap();
            }
            e.signals()
        };
        let (dir, dif) = (
            |s: &Signals| s.out.flows.loads[Load::Dir],
            |s: &Signals| s.out.flows.loads[Load::Dif],
        );
        let dark = run(&["sun.enabled=false"], None, None);
        let zero = run(&[], Some(0.0), Some(0.0));
        let sunny = run(&[], None, None);
        assert!(dir(&sunny) > 100.0 && dif(&sunny) > 100.0, "{sunny:?}");
        assert_eq!((dir(&zero), dif(&zero)), (0.0, 0.0));
        assert!((zero.t_cabin_c - dark.t_cabin_c).abs() < 1e-9);
        assert!(sunny.t_cabin_c > dark.t_cabin_c + 0.1);
        // Given values under a switched-off sun change nothing.
        let off = run(&["sun.enabled=false"], Some(900.0), Some(200.0));
        assert_eq!(off.t_cabin_c, dark.t_cabin_c);
        let lamps = run(&["sun.model=fixed", "sun.fixed_w_m2=500"], None, None);
        let given = run(&["sun.model=fixed"], Some(500.0), None);
        assert!((given.t_cabin_c - lamps.t_cabin_c).abs() < 1e-9);
        assert!((dir(&given) - dir(&lamps)).abs() < 1e-9 && dir(&lamps) > 100.0);
        let night = run(&["sun.clock_time_h=2"], Some(800.0), Some(100.0));
        assert_eq!(dir(&night), 0.0);
        assert!(dif(&night) > 10.0, "{}", dif(&night));
        // Shown at once, before a step: the start's signals are those of the given sky.
        let cycle = Cycle::new("steady", vec![0.0, 600.0], vec![10.0, 10.0]);
        let mut e = Engine::new(crate::config::Config::default(), cycle).unwrap();
        assert!(dir(&e.signals()) > 100.0);
        e.set_irradiance(Some(0.0), Some(0.0));
        assert_eq!(dir(&e.signals()), 0.0);
    }

    /// A run of steps is the same steps one by one, and stops at the end of the run.
    #[test]
    fn advance_by_is_repeated_advance() {
        let dir = Path::new(env!("CARGO_MANIFEST_DIR"));
        let cycle = crate::cycle::load("lap", dir).unwrap();
        let cfg = crate::config::Config::default();
        let mut one = Engine::new(cfg.clone(), cycle.clone()).unwrap();
        let mut run = Engine::new(cfg, cycle).unwrap();
        while !run.finished() {
            run.advance_by(7);
            for _ in 0..7 {
                one.advance();
            }
            assert_eq!(one.steps(), run.steps());
            assert_eq!(one.signals(), run.signals());
            assert_eq!(one.totals, run.totals);
            assert_eq!(one.model.integrated(), run.model.integrated());
        }
        assert_eq!(run.steps(), steps_to(run.end_s(), run.dt_s()));
    }
}
