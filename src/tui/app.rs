//! The workbench's state and behaviour, without a terminal: a pacer and UI state over a
//! [`Run`](crate::run::Run). Actions change the run's settings, `tick` runs the steps the
//! pacer asks for, a restart or a new cycle finishes the run and starts the next (its trace
//! and recording numbered), the recorder keeps every change. The run owns the engine, the
//! CSV trace, the Rerun mirror and the step time; its notes (a mirror's warnings, a trace
//! that could not be written) go to the status line. Everything here is testable with
//! injected durations.

use super::keymap::Action;
use super::pacer::{Pacer, Plan};
use crate::config::Config;
use crate::cycle::{self, Cycle};
use crate::engine::{Engine, Signals, Summary};
use crate::mirror::RerunParams;
use crate::physics::ModelParams;
use crate::physics::control::ControlMode;
use crate::physics::convection::ConvectionModel;
use crate::run::{self as run, State, step_time};
use crate::script::{Event, Run, Script, Session};
use crate::settings::Setting;
use std::collections::VecDeque;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

/// The dashboard's controls, in the order they are listed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Control {
    AmbientT,
    AmbientRh,
    Fan,
    Heat,
    Ac,
    Recirc,
    Setpoint,
}

pub const CONTROLS: [Control; 7] = [
    Control::AmbientT,
    Control::AmbientRh,
    Control::Fan,
    Control::Heat,
    Control::Ac,
    Control::Recirc,
    Control::Setpoint,
];

/// What the current control mode makes of a dashboard control: `None` when the model
/// takes the setting, else the word the dashboard shows it with — `auto` where the
/// controller runs it (auto mode's fan and blend door), `unused` where nothing does (the
/// set-point in manual; the heat dial and AC switch in ideal mode, whose source replaces coil
/// and core; all but the ambient and the flap in off mode, where recirculation still closes
/// the fresh-air intake). Auto mode still takes the AC switch (it allows the compressor) and
/// recirculation (it asks for it). A test holds this against
/// the model: changing an ignored control leaves the run unchanged.
/// The table is the one the command line warns from (`crate::inert`).
pub fn ignored_by(mode: ControlMode, c: Control) -> Option<&'static str> {
    use Control::*;
    let key = match c {
        AmbientT | AmbientRh => return None,
        Fan => "hvac.fan_kg_s",
        Heat => "hvac.heat",
        Ac => "hvac.ac",
        Recirc => "hvac.recirc",
        Setpoint => "control.setpoint_c",
    };
    crate::inert::why(mode, key)?;
    Some(if mode == ControlMode::Auto {
        "auto"
    } else {
        "unused"
    })
}

/// One sample of the charts' history.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample {
    pub t_s: f64,
    pub t_cabin_c: f64,
    pub t_vent_c: f64,
    pub t_amb_c: f64,
    pub setpoint_c: f64,
    pub rh_cabin: f64,
    pub rh_vent: f64,
    pub co2_ppm: f64,
}

/// Simulated seconds the charts show (or the whole cycle when it is shorter).
pub const WINDOW_S: f64 = 300.0;

/// How long a status message stays before the footer shows the keys again.
const STATUS_FOR: Duration = Duration::from_secs(6);
/// The least wall time the measured speed factor is taken over.
const METER_WINDOW: Duration = Duration::from_millis(500);

/// The measured speed factor's clock: the wall time ticked so far, and the instant and the
/// simulated time of the step that opened the window. The window runs from one step to a
/// later one, so it holds whole steps: taken over fixed half seconds of wall time with
/// 1 s steps, it held none or one, and 1× read "now 2.0×" or nothing.
#[derive(Debug, Clone, Copy, Default)]
struct Meter {
    clock: Duration,
    opened: Option<(Duration, f64)>,
}

pub struct App {
    /// The run under way (or at its end, on screen until a restart); `None` only after
    /// [`close`](App::close).
    live: Option<run::Run<'static>>,
    /// The cycle's speed over its whole duration, for the speed chart.
    pub trace: Vec<(f64, f64)>,
    base_cfg: Config,
    pub cycle_name: String,
    cycles_dir: PathBuf,
    pub pacer: Pacer,
    pub selected: usize,
    pub psychro: bool,
    /// Which chart the small screen shows: temperatures, humidity, CO₂.
    pub chart: usize,
    pub help: bool,
    /// Lines the end-of-cycle summary is scrolled by.
    pub scroll: u16,
    /// The cycle picker: names and the highlighted row.
    pub picker: Option<(Vec<String>, usize)>,
    pub history: VecDeque<Sample>,
    pub recording: bool,
    /// Every settings change since the cycle (re)started, at its step's time: a recording
    /// started mid-session writes them first, so its replay reproduces the session.
    pub recorded: Vec<Event>,
    pub record_path: Option<PathBuf>,
    /// Where the session runs (config files, climate, sets), for the recording's header.
    session: Option<Session>,
    /// How the current run began (`start`, `restart`, `new cycle`) and its cycle as
    /// `--cycle` takes it.
    began: &'static str,
    cycle_spec: String,
    /// The runs before this one, each with its changes: a recording holds them all.
    past_runs: Vec<Run>,
    /// `--out` and its rate: each run (a restart, a new cycle) gets a file of its own,
    /// numbered from the second (`t.csv`, `t-2.csv`, …), so none is lost or overwritten.
    csv_out: Option<(PathBuf, f64)>,
    /// The traces written so far and how each ended, for the note at the end.
    pub traces: Vec<String>,
    /// The run of the session: 1, then one more on each restart or cycle change.
    pub run: usize,
    pub status: String,
    /// When the status line was set: it gives way to the keys after a while.
    status_at: Option<Instant>,
    pub summary: Option<Summary>,
    pub quit: bool,
    /// Something changed since the last draw.
    pub dirty: bool,
    /// Simulated seconds per wall second between two steps at least half a second apart,
    /// measured.
    pub measured_factor: f64,
    meter: Meter,
    /// The Rerun mirror's settings (`--rerun`), when asked for: each run opens its own.
    mirror_params: Option<RerunParams>,
    /// Threshold events (CO₂, fogging) already shown.
    events_seen: usize,
    /// The error that stopped the run, already on the status line (not an error of the
    /// session's outputs when the run is finished).
    run_error: Option<String>,
}

impl App {
    pub fn new(cfg: Config, cycle: Cycle, cycles_dir: &Path) -> Result<App, String> {
        let name = cycle.name.clone();
        let mut plan = run::Plan::new(cfg.clone(), cycle);
        plan.rerun.mode = "off".into();
        plan.trace_error_stops = false;
        let live = run::Run::start(plan)?;
        let mut app = App {
            trace: speed_trace(live.engine().cycle()),
            live: Some(live),
            base_cfg: cfg,
            cycle_name: name.clone(),
            cycles_dir: cycles_dir.to_path_buf(),
            pacer: Pacer::default(),
            selected: 0,
            psychro: false,
            chart: 0,
            help: false,
            scroll: 0,
            picker: None,
            history: VecDeque::new(),
            recording: false,
            recorded: Vec::new(),
            record_path: None,
            session: None,
            began: "start",
            cycle_spec: name,
            past_runs: Vec::new(),
            csv_out: None,
            traces: Vec::new(),
            run: 1,
            status: String::new(),
            status_at: None,
            summary: None,
            quit: false,
            dirty: true,
            measured_factor: 0.0,
            meter: Meter::default(),
            mirror_params: None,
            events_seen: 0,
            run_error: None,
        };
        app.sample();
        Ok(app)
    }

    fn live(&self) -> &run::Run<'static> {
        self.live
            .as_ref()
            .expect("the workbench's run is used after close")
    }

    fn live_mut(&mut self) -> &mut run::Run<'static> {
        self.live
            .as_mut()
            .expect("the workbench's run is used after close")
    }

    /// The engine of the run on screen, to read (its model, signals, settings).
    pub fn engine(&self) -> &Engine {
        self.live().engine()
    }

    /// The plan of run `self.run` of the session on `cycle`: the configuration, the trace
    /// file of this run (`t.csv`, then `t-2.csv`, …), the mirror (a file gets a numbered
    /// sibling per run: a restart is a new recording). A trace row that cannot be written
    /// drops the trace with a note; nothing is said on standard error.
    fn plan(&self, cycle: Cycle, outputs: bool) -> run::Plan {
        let mut plan = run::Plan::new(self.base_cfg.clone(), cycle);
        plan.trace_error_stops = false;
        plan.rerun.mode = "off".into();
        if !outputs {
            return plan;
        }
        if let Some((p, rate)) = &self.csv_out {
            plan.out = Some(run::numbered(p, self.run));
            plan.rate_hz = *rate;
        }
        if let Some(mut p) = self.mirror_params.clone() {
            if self.run > 1
                && let Ok(crate::mirror::Mode::Save(path)) = p.mode.parse::<crate::mirror::Mode>()
            {
                let stem = path.file_stem().map(|s| s.to_string_lossy().into_owned());
                let name = format!("{}-{}.rrd", stem.unwrap_or_default(), self.run);
                p.mode = format!("save={}", path.with_file_name(name).display());
            }
            plan.rerun = p;
        }
        plan
    }

    /// The outputs of a run after the first (its numbered trace `t-2.csv`, its mirror's
    /// recording) against the session's inputs (its config files; the cycle's, weather and
    /// track files) and its `--record`: a numbered name may be one of them (userpass15 #1:
    /// `--cycle ./t-2.csv --out t.csv` and a restart wrote run 2's trace over the cycle).
    fn check_outputs(&self, plan: &run::Plan) -> Result<(), String> {
        let configs: Vec<PathBuf> = self
            .session
            .iter()
            .flat_map(|s| s.config.iter().map(PathBuf::from))
            .collect();
        let read = run::read_files(&self.base_cfg, &self.cycle_spec, &self.cycles_dir);
        let inputs = run::inputs(&configs, &read);
        let save = match plan.rerun.mode.parse::<crate::mirror::Mode>() {
            Ok(crate::mirror::Mode::Save(p)) => Some(p),
            _ => None,
        };
        let labels = ["--out", "--rerun save"].map(|f| format!("{f} (run {}'s)", self.run));
        let mut outputs: Vec<(&str, &Path)> = Vec::new();
        if let Some(p) = &plan.out {
            outputs.push((&labels[0], p));
        }
        if let Some(p) = &save {
            outputs.push((&labels[1], p));
        }
        if let Some(p) = &self.record_path {
            outputs.push(("--record", p));
        }
        crate::output::paths::check(&inputs, &outputs)
    }

    /// Start the session's first run over with its outputs (before any step: `--out` and
    /// `--rerun` are given after [`new`](Self::new)).
    fn reopen_first(&mut self) -> Result<(), String> {
        if self.engine().steps() > 0 {
            return Err("the workbench's outputs are set before its first step".into());
        }
        let cycle = self.engine().cycle().clone();
        let plan = self.plan(cycle, true);
        if let Some(old) = self.live.take() {
            // Nothing stepped, nothing written but a mirror's start: closed, not kept.
            let _ = old.finish();
        }
        self.live = Some(run::Run::start(plan)?);
        self.say_mirror();
        Ok(())
    }

    /// "Rerun: TARGET" on the status line when the run mirrors.
    fn say_mirror(&mut self) {
        if let Some(t) = self.live().mirror_target() {
            let msg = format!("Rerun: {t}");
            self.say(msg);
        }
    }

    /// Mirror the session to Rerun (`--rerun`); each restart opens a new recording.
    pub fn mirror_to(&mut self, params: RerunParams) -> Result<(), String> {
        self.mirror_params = Some(params);
        self.reopen_first()
    }

    /// Stream the trace to a CSV as the session runs (`--out`), at `rate_hz` rows per
    /// simulated second.
    pub fn stream_csv(&mut self, path: &Path, rate_hz: f64) -> Result<(), String> {
        crate::output::csv::RowClock::checked("--rate", rate_hz, self.engine().dt_s())?;
        self.csv_out = Some((path.to_path_buf(), rate_hz));
        self.reopen_first()
    }

    /// The trace file of the current run.
    pub fn trace_path(&self) -> Option<PathBuf> {
        self.csv_out
            .as_ref()
            .map(|(p, _)| crate::run::numbered(p, self.run))
    }

    /// Finish the run on screen (left where it is when before its end): its trace flushed
    /// and noted with its rows and how it ended (`complete` at the cycle's end, else the
    /// time it was left), its mirror closed. An error of the run already shown is not one of
    /// the session's outputs; a trace or recording that could not be written is.
    fn end_run(&mut self) -> Result<Vec<String>, String> {
        let Some(mut old) = self.live.take() else {
            return Ok(Vec::new());
        };
        let e = old.engine();
        let how = if e.finished() {
            "complete".to_string()
        } else {
            format!(
                "partial: {} to {:.1} s of {:.0} s",
                self.cycle_name,
                e.time_s(),
                e.end_s()
            )
        };
        let trace = old
            .writes_trace()
            .then(|| self.trace_path().unwrap_or_default());
        old.stop();
        // Ended first, so the rows are counted flushed.
        old.end();
        let rows = old.rows_written();
        let result = match old.finish() {
            Ok(f) => Ok(f.notes),
            Err(e) if self.run_error.as_ref() == Some(&e) => Ok(Vec::new()),
            Err(e) => Err(e),
        };
        if let Some(path) = trace {
            self.traces.push(format!(
                "{} (run {}: {rows} rows, {how})",
                path.display(),
                self.run
            ));
        }
        result
    }

    /// What the session wrote, for after the terminal is back: each trace with its rows and
    /// whether its run reached the cycle's end (one alone too: a quit leaves it partial).
    pub fn outputs_note(&self) -> Option<String> {
        let list: Vec<String> = self.traces.iter().map(|t| format!("  {t}")).collect();
        match list.len() {
            0 => None,
            1 => Some(format!("trace:\n{}", list[0])),
            _ => Some(format!("traces, one file per run:\n{}", list.join("\n"))),
        }
    }

    /// Record settings changes to a script file (`--record`), from the start.
    pub fn record_to(&mut self, path: &Path) {
        self.record_path = Some(path.to_path_buf());
        self.recording = true;
    }

    /// What the recording says of where the session runs: the cycle as `--cycle` named it,
    /// the config files, climate and `--set`s (the configuration's identity is added here).
    pub fn set_session(&mut self, cycle: &str, mut session: Session) {
        self.cycle_spec = cycle.to_string();
        session.config_id = Some(crate::script::config_id(&self.base_cfg));
        if let Some((_, rate)) = &self.csv_out {
            session.rate = Some(*rate);
        }
        self.session = Some(session);
    }

    /// The current run as a recording holds it: its cycle, how it began, its changes, and
    /// where it was left when that is before the cycle's end.
    fn this_run(&self) -> Run {
        Run {
            cycle: Some(self.cycle_spec.clone()),
            began: self.began.to_string(),
            until_s: (!self.engine().finished())
                .then(|| step_time(self.engine().steps(), self.engine().dt_s())),
            events: self.recorded.clone(),
        }
    }

    pub fn signals(&self) -> Signals {
        self.engine().signals()
    }

    /// Run what the pacer owes for `wall` of real time. `budget` bounds a "max" frame.
    pub fn tick(&mut self, wall: Duration, budget: Duration) {
        if self.summary.is_some() || self.picker.is_some() {
            return;
        }
        let t0 = self.engine().time_s();
        match self.pacer.plan(wall, self.engine().dt_s()) {
            Plan::Steps(n) => {
                for _ in 0..n {
                    if !self.step_once() {
                        break;
                    }
                }
            }
            Plan::Max => {
                let start = Instant::now();
                'frame: while start.elapsed() < budget {
                    for _ in 0..256 {
                        if !self.step_once() {
                            break 'frame;
                        }
                    }
                }
            }
        }
        // Measured speed from step to step, at least half a second apart (started over on a
        // speed change).
        self.meter.clock += wall;
        let t1 = self.engine().time_s();
        if t1 > t0 {
            self.show_reached();
        }
        if t1 > t0 {
            let now = self.meter.clock;
            match self.meter.opened {
                Some((w0, s0)) if now - w0 >= METER_WINDOW => {
                    self.measured_factor = (t1 - s0) / (now - w0).as_secs_f64();
                    self.meter.opened = Some((now, t1));
                    self.dirty = true;
                }
                Some(_) => {}
                None => self.meter.opened = Some((now, t1)),
            }
        }
        if self.engine().time_s() > t0 {
            self.dirty = true;
        }
    }

    /// One physics step with its outputs (the run's); false at the end of the cycle, or
    /// when the run stopped.
    pub fn step_once(&mut self) -> bool {
        if self.summary.is_some() {
            return false;
        }
        if self.engine().finished() {
            self.finish();
            return false;
        }
        let state = self.live_mut().step();
        for n in self.live_mut().take_notes() {
            self.say(n);
        }
        if state == State::Failed {
            // The run stops here; the trace so far is kept and the status says why.
            let err = self.live().error().unwrap_or_default().to_string();
            self.run_error = Some(err.clone());
            self.finish();
            self.say(format!("{err} — the run stopped (R restarts)"));
            return false;
        }
        let mut seen = self.events_seen;
        let news: Vec<String> = self
            .engine()
            .new_events(&mut seen)
            .iter()
            .map(|e| format!("{:.1} s: {}", e.t_s, e.text()))
            .collect();
        self.events_seen = seen;
        if let Some(last) = news.into_iter().last() {
            self.status = last;
        }
        if self
            .history
            .back()
            .is_none_or(|s| self.engine().time_s() - s.t_s >= 1.0)
        {
            self.sample();
        }
        if state != State::Running {
            self.finish();
            return false;
        }
        true
    }

    fn sample(&mut self) {
        let s = self.engine().signals();
        self.history.push_back(Sample {
            t_s: s.time_s,
            t_cabin_c: s.t_cabin_c,
            t_vent_c: s.t_vent_c,
            t_amb_c: s.out.t_amb_c,
            setpoint_c: s.setpoint_c,
            rh_cabin: s.rh_cabin,
            rh_vent: s.rh_vent,
            co2_ppm: s.co2_ppm,
        });
        while self
            .history
            .front()
            .is_some_and(|f| s.time_s - f.t_s > WINDOW_S)
        {
            self.history.pop_front();
        }
    }

    /// The run at its end: the last row, the trace flushed, the mirror's end, the summary
    /// on screen. The run stays open (in the viewer too) until a restart or quit.
    fn finish(&mut self) {
        if self.summary.is_none() {
            let summary = self.live_mut().end();
            self.summary = Some(summary);
            self.scroll = 0;
            // At speed max a restart runs to the end before the next screen: say so, with
            // the run's number, or the popup reads as the last run's (userpass10 #5).
            let msg = match (self.run, self.pacer.factor()) {
                (1, _) => "end of cycle: R restarts, L picks another, q quits".to_string(),
                (n, None) => format!(
                    "end of run {n}, at speed max at once: < slows the next; R restarts, L \
                     picks another, q quits"
                ),
                (n, Some(_)) => format!("end of run {n}: R restarts, L picks another, q quits"),
            };
            self.say(msg);
            for n in self.live_mut().take_notes() {
                self.say(n);
            }
            self.dirty = true;
        }
    }

    /// Apply a live setting now, record it, say so.
    pub fn set(&mut self, s: Setting) {
        match self.live_mut().apply_noted(&s, " (workbench)") {
            Ok(()) => {
                let t = step_time(self.engine().steps(), self.engine().dt_s());
                self.recorded.push(Event {
                    time_s: t,
                    setting: s,
                    line: 0,
                });
                self.say(format!("{:.1} s: {} = {}", t, s.key(), s.value_toml()));
                self.show_reached();
            }
            Err(e) => self.say(e),
        }
        self.dirty = true;
    }

    /// The panels at the instant the header names: the state reached evaluated (the
    /// engine's signals are otherwise those of the last step's start, a step behind).
    fn show_reached(&mut self) {
        if self.summary.is_none() && self.live.is_some() {
            self.live_mut().show_reached();
        }
    }

    /// Clear the status line once its message has shown for a few seconds; called every
    /// pass of the event loop, paused or not (from `tick` alone, a message stayed for the
    /// whole of a pause, hiding the heat balance's total row it had taken; userpass10 #3).
    pub fn expire_status(&mut self) {
        if self.status_at.is_some_and(|t| t.elapsed() >= STATUS_FOR) && self.summary.is_none() {
            self.status.clear();
            self.status_at = None;
            self.dirty = true;
        }
    }

    /// Put a message on the status line (for a few seconds).
    pub fn say(&mut self, msg: impl Into<String>) {
        self.status = msg.into();
        self.status_at = Some(Instant::now());
        self.dirty = true;
    }

    /// Whether the Rerun mirror is on (it turns itself off when the viewer goes away).
    pub fn mirroring(&self) -> bool {
        self.live.as_ref().is_some_and(|r| r.mirroring())
    }

    fn adjust(&mut self, c: Control, up: bool) {
        let cfg = self.engine().params();
        let sign = if up { 1.0 } else { -1.0 };
        // Each dial stops at its key's range (the key table's, bounds that are keys included).
        let clamp = |key: &str, v: f64| crate::physics::keys().clamp(cfg, key, v);
        let s = match c {
            Control::AmbientT => Setting::AmbientT(clamp("ambient.t_c", cfg.ambient.t_c + sign)),
            Control::AmbientRh => Setting::AmbientRh(clamp(
                "ambient.rh",
                round(cfg.ambient.rh + 0.05 * sign, 0.01),
            )),
            Control::Fan => Setting::Fan(clamp(
                "hvac.fan_kg_s",
                round(cfg.hvac.fan_kg_s + 0.01 * sign, 0.001),
            )),
            Control::Heat => {
                Setting::Heat(clamp("hvac.heat", round(cfg.hvac.heat + 0.1 * sign, 0.01)))
            }
            Control::Ac => Setting::Ac(!cfg.hvac.ac),
            Control::Recirc => Setting::Recirc(!cfg.hvac.recirc),
            Control::Setpoint => Setting::Setpoint(clamp(
                "control.setpoint_c",
                cfg.control.setpoint_c + 0.5 * sign,
            )),
        };
        self.set(s);
    }

    pub fn handle(&mut self, a: Action) {
        self.dirty = true;
        if let Some((names, row)) = self.picker.as_mut() {
            match a {
                Action::SelectPrev => *row = row.saturating_sub(1),
                Action::SelectNext => *row = (*row + 1).min(names.len().saturating_sub(1)),
                Action::Increase | Action::PickCycle | Action::Confirm => {
                    let name = names[*row].clone();
                    self.picker = None;
                    self.load_cycle(&name);
                }
                Action::Quit | Action::Help => self.picker = None,
                _ => {}
            }
            return;
        }
        // The summary scrolls; its other keys (restart, another cycle, quit) act as usual.
        if self.summary.is_some() {
            match a {
                Action::SelectPrev => {
                    self.scroll = self.scroll.saturating_sub(1);
                    return;
                }
                Action::SelectNext => {
                    self.scroll = self.scroll.saturating_add(1);
                    return;
                }
                _ => {}
            }
        }
        // Any key closes the help popup and does only that (q and Esc too: a second one
        // quits; Ctrl-C always quits, before any action).
        if self.help {
            self.help = false;
            return;
        }
        let cfg = self.engine().params();
        match a {
            Action::Quit => self.quit = true,
            Action::Pause => {
                self.pacer.toggle_pause();
                // A window across the pause would count its wall time.
                self.meter.opened = None;
            }
            Action::Slower => self.change_speed(false),
            Action::Faster => self.change_speed(true),
            Action::Confirm => {}
            Action::Step => {
                if self.pacer.paused {
                    self.step_once();
                    self.show_reached();
                }
            }
            Action::Restart => self.restart(),
            Action::PickCycle => self.open_picker(),
            Action::SelectPrev => {
                self.selected = (self.selected + CONTROLS.len() - 1) % CONTROLS.len()
            }
            Action::SelectNext => self.selected = (self.selected + 1) % CONTROLS.len(),
            Action::Increase => self.adjust(CONTROLS[self.selected], true),
            Action::Decrease => self.adjust(CONTROLS[self.selected], false),
            Action::ToggleAc => self.adjust(Control::Ac, true),
            Action::ToggleRecirc => self.adjust(Control::Recirc, true),
            Action::FanUp => self.adjust(Control::Fan, true),
            Action::FanDown => self.adjust(Control::Fan, false),
            Action::HeatUp => self.adjust(Control::Heat, true),
            Action::HeatDown => self.adjust(Control::Heat, false),
            Action::AmbientUp => self.adjust(Control::AmbientT, true),
            Action::AmbientDown => self.adjust(Control::AmbientT, false),
            Action::RhUp => self.adjust(Control::AmbientRh, true),
            Action::RhDown => self.adjust(Control::AmbientRh, false),
            Action::Convection => {
                let all = ConvectionModel::ALL;
                let i = all
                    .iter()
                    .position(|m| *m == cfg.convection.model)
                    .unwrap_or(0);
                self.set(Setting::Convection(all[(i + 1) % all.len()]));
            }
            Action::Mode => {
                let all = ControlMode::ALL;
                let i = all.iter().position(|m| *m == cfg.control.mode).unwrap_or(0);
                self.set(Setting::Mode(all[(i + 1) % all.len()]));
            }
            Action::Psychro => self.psychro = !self.psychro,
            Action::NextChart => self.chart = (self.chart + 1) % 3,
            Action::Record => self.toggle_record(),
            Action::Help => self.help = true,
        }
    }

    /// The cycle picker over the shipped cycles and the user's files, on the current one.
    fn open_picker(&mut self) {
        let mut names: Vec<String> = cycle::builtin_names()
            .iter()
            .map(|s| s.to_string())
            .collect();
        // The user's cycle files only (not the weather/routes/licenses folders).
        let mut extra: Vec<String> = cycle::user_files(&self.cycles_dir)
            .iter()
            .filter_map(|p| p.file_stem().map(|s| s.to_string_lossy().into_owned()))
            .filter(|n| !names.contains(n))
            .collect();
        extra.dedup();
        names.extend(extra);
        let row = names
            .iter()
            .position(|n| *n == self.cycle_name)
            .unwrap_or(0);
        self.picker = Some((names, row));
    }

    /// `w`: start recording (the changes so far first) or stop and save.
    fn toggle_record(&mut self) {
        if self.recording {
            self.recording = false;
            let msg = match self.save_recording() {
                Ok(Some(p)) => format!("recording saved to {}", p.display()),
                Ok(None) => "recording stopped".into(),
                Err(e) => e,
            };
            self.say(msg);
        } else {
            // A file of this session's is written again; another is never replaced:
            // the first free name of cabin-session.toml, cabin-session-2.toml, ….
            let mut note = String::new();
            if self.record_path.is_none() {
                let base = Path::new("cabin-session.toml");
                let free = (1..)
                    .map(|n| crate::run::numbered(base, n))
                    .find(|p| !p.exists())
                    .unwrap_or_else(|| base.to_path_buf());
                if free != base {
                    note = format!(" ({} exists, kept)", base.display());
                }
                self.record_path = Some(free);
            }
            self.recording = true;
            let path = self.record_path.clone().unwrap_or_default();
            let n =
                self.recorded.len() + self.past_runs.iter().map(|r| r.events.len()).sum::<usize>();
            let runs = self.past_runs.len() + 1;
            let changes = if n == 1 {
                "1 change".to_string()
            } else {
                format!("{n} changes")
            };
            self.say(match (n, runs) {
                (0, 1) => format!("recording to {}{note}", path.display()),
                (_, 1) => format!(
                    "recording to {}{note}, the {changes} since the start first",
                    path.display()
                ),
                _ => format!(
                    "recording to {}{note}, the session's {runs} runs ({changes}) first",
                    path.display()
                ),
            });
        }
    }

    fn change_speed(&mut self, up: bool) {
        let before = self.pacer.speed;
        if up {
            self.pacer.faster();
        } else {
            self.pacer.slower();
        }
        if self.pacer.speed != before {
            // The old speed's measurement says nothing of the new one.
            self.meter.opened = None;
            self.measured_factor = 0.0;
            if self.pacer.factor().is_none() {
                self.say("speed max: as fast as the machine goes, to the end of the cycle");
            }
        }
    }

    /// Write the recorded changes as a `play --script` file.
    pub fn save_recording(&mut self) -> Result<Option<PathBuf>, String> {
        let Some(p) = self.record_path.clone() else {
            return Ok(None);
        };
        let mut runs = self.past_runs.clone();
        runs.push(self.this_run());
        let script = Script {
            session: self.session.clone(),
            runs,
        };
        let name = p
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default();
        let text = script.to_toml().replacen("THIS_FILE", &name, 1);
        std::fs::write(&p, text).map_err(|e| format!("{}: {e}", p.display()))?;
        Ok(Some(p))
    }

    /// Flush what is being written (on every way out): the run finished (its trace, its
    /// mirror), the recording saved. The last call: the app has no run after it.
    pub fn close(&mut self) -> Result<(), String> {
        // Each output is closed even when another fails; the recording first, while the
        // run it ends with is there to say where it was left.
        let recording = if self.recording {
            self.save_recording().map(|_| ())
        } else {
            Ok(())
        };
        let ended = self.end_run();
        // The terminal is back by now (or gone): the mirror's warnings go to stderr, if
        // anywhere.
        let ended = ended.map(|notes| {
            for w in notes {
                crate::output::stdio::warn(&format!("warning: {w}"));
            }
        });
        ended.and(recording)
    }

    fn restart(&mut self) {
        let cycle = self.engine().cycle().clone();
        let spec = self.cycle_spec.clone();
        self.reset_with(cycle, &spec, "restart");
    }

    fn load_cycle(&mut self, name: &str) {
        match cycle::load(name, &self.cycles_dir) {
            Ok(c) => self.reset_with(c, name, "new cycle"),
            Err(e) => self.say(e),
        }
    }

    /// Start `cycle` over with the dashboard's settings as they are: the run that ends is
    /// finished (its trace kept and noted, its mirror closed); the next starts from the
    /// configuration and takes the changes at 0 s, as a replay of the recording does, with a
    /// trace and a recording of its own.
    fn reset_with(&mut self, cycle: Cycle, spec: &str, began: &'static str) {
        let keep = changed_settings(&self.base_cfg.model_params(), self.engine().params());
        // A cycle the configuration cannot run (its route, say) leaves the run as it is.
        if let Err(e) = Engine::new(self.base_cfg.clone(), cycle.clone()) {
            self.say(e);
            return;
        }
        let ended_run = self.this_run();
        let closed = self.end_run();
        self.run += 1;
        self.past_runs.push(ended_run);
        self.began = began;
        self.cycle_spec = spec.to_string();
        self.cycle_name = cycle.name.clone();
        self.recorded.clear();
        self.run_error = None;
        // The outputs of the new run; when one cannot be opened, the run goes on without
        // them and the status says why.
        let plan = self.plan(cycle.clone(), true);
        let (live, opened) = match self
            .check_outputs(&plan)
            .and_then(|()| run::Run::start(plan))
        {
            Ok(r) => (r, Ok(())),
            Err(e) => match run::Run::start(self.plan(cycle, false)) {
                Ok(r) => (r, Err(e)),
                Err(e2) => {
                    self.say(e2);
                    return;
                }
            },
        };
        self.live = Some(live);
        for s in &keep {
            if self.live_mut().apply_noted(s, " (workbench)").is_ok() {
                self.recorded.push(Event {
                    time_s: 0.0,
                    setting: *s,
                    line: 0,
                });
            }
        }
        // The panels at 0 s under the carried settings, not the configuration's.
        self.live_mut().show_reached();
        self.trace = speed_trace(self.engine().cycle());
        self.events_seen = 0;
        self.history.clear();
        self.summary = None;
        self.scroll = 0;
        self.sample();
        // A cycle from the picker is a new cycle, not a restart (userpass10 #16).
        let verb = if began == "restart" {
            "restarted"
        } else {
            "new cycle"
        };
        let mut msg = if keep.is_empty() {
            format!("{verb} {}", self.cycle_name)
        } else {
            format!(
                "{verb} {} with the dashboard's settings ({} changed from the config)",
                self.cycle_name,
                keep.len()
            )
        };
        // The start is soaked to the config's air, the dashboard's ambient a change at 0 s (as
        // the recording's replay applies it): said, lest a pull-down from the config's
        // temperature be read as one from the dashboard's (userpass15 #3).
        let base = self.base_cfg.model_params();
        if keep.iter().any(|s| s.key() == "ambient.t_c") && base.cabin.t_init_c.is_none() {
            msg = format!(
                "{msg}; the cabin starts at the config's {} °C (cabin.t_init_c sets it)",
                crate::check::shown(base.ambient.t_c)
            );
        }
        let problem = closed.as_ref().err().or(opened.as_ref().err()).cloned();
        match problem {
            Some(e) => msg = format!("{msg}; {e}"),
            None if self.csv_out.is_some() => {
                let p = self.trace_path().unwrap_or_default();
                msg = format!("{msg}; trace of run {} → {}", self.run, p.display());
            }
            None => {}
        }
        if let Ok(notes) = &closed
            && let Some(w) = notes.last()
        {
            msg = format!("{msg}; {w}");
        }
        self.say(msg);
        self.say_mirror();
    }
}

/// The dashboard's keys: what a cycle change carries over (the others follow the
/// configuration, or the weather file).
const DASHBOARD_KEYS: [&str; 9] = [
    "ambient.t_c",
    "ambient.rh",
    "hvac.fan_kg_s",
    "hvac.heat",
    "hvac.ac",
    "hvac.recirc",
    "control.mode",
    "control.setpoint_c",
    "convection.model",
];

/// The workbench's settings that differ between two configurations, as settings changes.
fn changed_settings(b: &ModelParams, n: &ModelParams) -> Vec<Setting> {
    Setting::current(n)
        .into_iter()
        .zip(Setting::current(b))
        .filter(|(now, base)| now != base && DASHBOARD_KEYS.contains(&now.key()))
        .map(|(now, _)| now)
        .collect()
}

/// At most 600 points of the speed trace, sampled evenly.
fn speed_trace(c: &Cycle) -> Vec<(f64, f64)> {
    let n = 600;
    let d = c.duration_s();
    let mut hint = 0;
    (0..=n)
        .map(|i| {
            let t = d * i as f64 / n as f64;
            let s = c.sample(t, hint);
            hint = s.index;
            (t, s.speed_mps)
        })
        .collect()
}

fn round(x: f64, q: f64) -> f64 {
    (x / q).round() * q
}

#[cfg(test)]
mod tests {
    use super::*;

    fn app() -> App {
        let c = cycle::load("lap", Path::new(".")).unwrap();
        App::new(Config::default(), c, Path::new("cycles")).unwrap()
    }

    /// A message leaves the status line after its few seconds while paused too, and not
    /// before them.
    #[test]
    fn a_status_message_expires_while_paused() {
        let mut a = app();
        a.handle(Action::Pause);
        assert!(a.pacer.paused);
        a.say("recording to x.toml");
        a.expire_status();
        assert_eq!(a.status, "recording to x.toml");
        a.status_at = Some(Instant::now() - STATUS_FOR);
        a.expire_status();
        assert!(a.status.is_empty());
    }

    #[test]
    fn key_actions_change_the_engine_settings() {
        let mut a = app();
        a.handle(Action::ToggleAc);
        assert!(!a.engine().params().hvac.ac);
        a.handle(Action::ToggleRecirc);
        assert!(a.engine().params().hvac.recirc);
        a.handle(Action::FanUp);
        assert!((a.engine().params().hvac.fan_kg_s - 0.07).abs() < 1e-12);
        a.handle(Action::HeatUp);
        assert!((a.engine().params().hvac.heat - 0.1).abs() < 1e-12);
        a.handle(Action::AmbientDown);
        assert_eq!(a.engine().params().ambient.t_c, 29.0);
        a.handle(Action::RhUp);
        assert!((a.engine().params().ambient.rh - 0.55).abs() < 1e-12);
        a.handle(Action::Mode);
        assert_eq!(a.engine().params().control.mode, ControlMode::Auto);
        a.handle(Action::Convection);
        assert_ne!(
            a.engine().params().convection.model,
            ConvectionModel::FlatPlate
        );
        // Select the set-point (the last control) and raise it.
        a.handle(Action::SelectPrev);
        a.handle(Action::Increase);
        assert_eq!(a.engine().params().control.setpoint_c, 22.5);
        // The fan never goes past the hardware.
        for _ in 0..30 {
            a.handle(Action::FanUp);
        }
        assert_eq!(
            a.engine().params().hvac.fan_kg_s,
            a.engine().params().hvac.fan_max_kg_s
        );
    }

    #[test]
    fn ticks_follow_the_pacer_and_stop_at_the_end() {
        let mut a = app();
        let frame = Duration::from_nanos(33_333_333);
        // One second of wall time at real time is one simulated second of steps.
        let per_s = (1.0 / a.engine().dt_s()).round() as u64;
        for _ in 0..30 {
            a.tick(frame, frame);
        }
        assert_eq!(a.engine().steps(), per_s);
        assert_eq!(a.signals().time_s, a.engine().time_s());
        a.handle(Action::Pause);
        a.tick(Duration::from_secs(1), frame);
        assert_eq!(a.engine().steps(), per_s);
        a.handle(Action::Step);
        assert_eq!(a.engine().steps(), per_s + 1);
        // The panels show the instant the header names (userpass7 #1: a step behind), and
        // what the trace's row for it will show: the next step's start.
        let shown = a.signals();
        assert_eq!(shown.time_s, a.engine().time_s());
        // The next step itself (without the panels' evaluation after it): its start, apart
        // from the store's energy, which is always the model's latest (`Model::out`).
        a.step_once();
        let mut start = a.engine().step_signals();
        start.out.stored_energy_j = shown.out.stored_energy_j;
        assert_eq!(start, shown);
        a.handle(Action::Pause);
        a.pacer.speed = crate::tui::pacer::SPEEDS.len() - 1;
        while a.summary.is_none() {
            a.tick(frame, Duration::from_millis(50));
        }
        assert!(a.engine().finished());
        let s = a.summary.as_ref().unwrap();
        assert_eq!(s.duration_s, a.engine().end_s());
        a.handle(Action::Restart);
        assert_eq!(a.engine().steps(), 0);
        assert!(a.summary.is_none());
    }
}
