//! The interactive workbench: the engine stepped in real time (or faster) under a virtual
//! clock, the HVAC under the keyboard, everything drawn in one terminal screen.

pub mod app;
pub mod keymap;
pub mod pacer;
pub mod theme;
pub mod ui;

use crate::stop::Stop;
use app::App;
use keymap::Keymap;
use ratatui::crossterm::event::{self, Event, KeyCode, KeyEventKind, KeyModifiers};
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::{self, RecvTimeoutError};
use std::time::{Duration, Instant};
use theme::Theme;

/// The UI draws at most this often.
pub const FRAME: Duration = Duration::from_nanos(33_333_333);

#[derive(Debug, Clone, Default)]
pub struct TuiOptions {
    pub cycle: String,
    pub configs: Vec<PathBuf>,
    /// `--climate NAME`: a preset from `[climates]`, between the config files and the sets.
    pub climate: Option<String>,
    pub sets: Vec<String>,
    pub record: Option<PathBuf>,
    pub out: Option<PathBuf>,
    pub rate_hz: f64,
    pub cycles_dir: PathBuf,
    /// `--rerun MODE`: overrides `rerun.mode`.
    pub rerun: Option<String>,
}

/// Run the workbench until the user quits or `stop` is set (SIGTERM, SIGHUP). The trace and
/// the recording are flushed on every way out; the terminal is restored, after a hang-up too
/// when it is still there, without blocking ([`restore_after_hangup`]; `stop` then says
/// SIGHUP).
pub fn run(opts: &TuiOptions, stop: &Stop) -> Result<(), String> {
    let cfg = crate::run::build_config_in(&opts.configs, opts.climate.as_deref(), &opts.sets)?;
    let keys = Keymap::new(&cfg.tui.keys)?;
    let cycle = crate::run::load_cycle(&opts.cycle, &opts.cycles_dir, 1)?;
    let mirror = mirror_params(opts, &cfg)?;
    let rate_hz = if opts.rate_hz > 0.0 {
        opts.rate_hz
    } else {
        1.0
    };
    crate::output::csv::RowClock::checked("--rate", rate_hz, cfg.sim.dt_s)?;
    check_paths(opts, &cfg, &mirror)?;
    if !std::io::stdout().is_terminal() {
        return Err(
            "the workbench needs a terminal; for a headless run use `cabin play --cycle NAME` \
                    (see `cabin play --help`)"
                .into(),
        );
    }
    // A recording named on the command line replaces a file there, and says so.
    let replaces = opts.record.as_ref().filter(|p| p.exists()).cloned();
    if let Some(p) = &opts.record {
        // Written at the end; a missing directory or a read-only file fails now.
        std::fs::OpenOptions::new()
            .append(true)
            .create(true)
            .open(p)
            .map_err(|e| format!("--record {}: {e}", p.display()))?;
    }
    let mut app = App::new(cfg, cycle, &opts.cycles_dir)?;
    if let Some(p) = &opts.out {
        app.stream_csv(p, rate_hz)?;
    }
    if let Some(p) = &opts.record {
        app.record_to(p);
    }
    app.set_session(
        &opts.cycle,
        crate::script::Session {
            config: opts
                .configs
                .iter()
                .map(|p| p.display().to_string())
                .collect(),
            climate: opts.climate.clone(),
            set: opts.sets.clone(),
            ..Default::default()
        },
    );
    if let Some(p) = &replaces {
        app.say(format!(
            "--record {}: the file there is replaced by this session's recording",
            p.display()
        ));
    }
    app.mirror_to(mirror)?;

    // From here the workbench answers signals itself (it restores the terminal first): the
    // headless exit that ended the loading above must not cut in.
    let _own_signals = crate::stop::finishing();
    let mut terminal = init_terminal().map_err(|e| format!("terminal: {e}"))?;
    let theme = Theme::from_env();
    // A panic restores the terminal (the hook) and still flushes the trace and the
    // recording before it carries on.
    let result = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
        event_loop(&mut terminal, &mut app, &keys, &theme, stop.flag())
    }));
    let gone = matches!(result, Ok(Ok(Ended::TerminalGone)));
    if gone && !stop.requested() {
        stop.request(Stop::SIGHUP);
    }
    if stop.hung_up() {
        // Its drop would show the cursor through stdout, which blocks on a terminal that no
        // longer reads, and, failing, print (and panic) on a dead stderr: it is not dropped.
        // The terminal is put back without waiting on it; the process ends soon after.
        std::mem::forget(terminal);
        restore_after_hangup();
    } else {
        let _ = terminal.show_cursor();
        drop(terminal);
        let _ = ratatui::try_restore();
    }
    let closed = app.close();
    if !stop.hung_up()
        && let Some(note) = app.outputs_note()
    {
        crate::output::stdio::warn(&note);
    }
    match result {
        Ok(r) => r.map(|_| ()).and(closed),
        Err(panic) => std::panic::resume_unwind(panic),
    }
}

/// The mirror's parameters: the config's, `--rerun` over its mode; a recording the config
/// names goes in the output folder (beside `--out`), as play's does
/// ([`placed`](crate::mirror::mode::placed)), and a name that leaves it is refused.
fn mirror_params(
    opts: &TuiOptions,
    cfg: &crate::config::Config,
) -> Result<crate::mirror::RerunParams, String> {
    let mut mirror = cfg.rerun.clone();
    if let Some(m) = &opts.rerun {
        mirror.mode = m.clone();
    }
    mirror.validate()?;
    let mode = mirror.mode.parse::<crate::mirror::Mode>()?;
    let typed = opts.rerun.is_some();
    if let crate::mirror::Mode::Save(p) =
        crate::mirror::mode::placed(mode, typed, opts.out.as_deref())?
    {
        mirror.mode = format!("save={}", p.display());
    }
    Ok(mirror)
}

/// The outputs (`--out`, `--record`, a Rerun recording) against the inputs (config files,
/// the cycle's, weather and track files) and each other, before any is opened.
fn check_paths(
    opts: &TuiOptions,
    cfg: &crate::config::Config,
    mirror: &crate::mirror::RerunParams,
) -> Result<(), String> {
    // The outputs against the inputs and each other, before any is opened.
    let read = crate::run::read_files(cfg, &opts.cycle, &opts.cycles_dir);
    let inputs = crate::run::inputs(&opts.configs, &read);
    let mut outputs: Vec<(&str, &Path)> = Vec::new();
    if let Some(p) = &opts.out {
        outputs.push(("--out", p));
    }
    if let Some(p) = &opts.record {
        outputs.push(("--record", p));
    }
    let save = match mirror.mode.parse::<crate::mirror::Mode>() {
        Ok(crate::mirror::Mode::Save(p)) => Some(p),
        _ => None,
    };
    if let Some(p) = &save {
        outputs.push(("--rerun save", p));
    }
    crate::output::paths::check(&inputs, &outputs)
}

/// After SIGHUP the terminal may still be there (`kill -HUP` from another shell, a tmux pane
/// that stays) or gone (an SSH drop): put it back as far as it takes it, never waiting on it.
/// Raw mode off is a `tcsetattr(TCSANOW)`, which writes nothing; the cursor shown and the
/// alternate screen left go through a fresh non-blocking descriptor of /dev/tty (an open file
/// description of its own, so the shell's stays blocking), for at most 100 ms; every error
/// is ignored, so a dead terminal neither hangs nor panics the exit.
fn restore_after_hangup() {
    let _ = ratatui::crossterm::terminal::disable_raw_mode();
    #[cfg(unix)]
    {
        use std::io::{ErrorKind, Write};
        use std::os::unix::fs::OpenOptionsExt;
        let Ok(mut tty) = std::fs::OpenOptions::new()
            .write(true)
            .custom_flags(libc::O_NONBLOCK | libc::O_NOCTTY)
            .open("/dev/tty")
        else {
            return;
        };
        // Show the cursor (DECTCEM), leave the alternate screen (xterm 1049).
        let mut rest: &[u8] = b"\x1b[?25h\x1b[?1049l";
        let until = Instant::now() + Duration::from_millis(100);
        while !rest.is_empty() && Instant::now() < until {
            match tty.write(rest) {
                Ok(0) => break,
                Ok(n) => rest = &rest[n..],
                Err(e) if matches!(e.kind(), ErrorKind::WouldBlock | ErrorKind::Interrupted) => {
                    std::thread::sleep(Duration::from_millis(5))
                }
                Err(_) => break,
            }
        }
    }
}

/// Raw mode and the alternate screen, with a panic hook that leaves them first. Unlike
/// `ratatui::init`'s hook, it never writes an error of its own: on a terminal that is gone
/// that write panics inside the hook, which aborts the process before the outputs are
/// flushed.
fn init_terminal() -> std::io::Result<ratatui::DefaultTerminal> {
    let hook = std::panic::take_hook();
    std::panic::set_hook(Box::new(move |info| {
        let _ = ratatui::try_restore();
        hook(info);
    }));
    ratatui::crossterm::terminal::enable_raw_mode()?;
    ratatui::crossterm::execute!(
        std::io::stdout(),
        ratatui::crossterm::terminal::EnterAlternateScreen
    )?;
    ratatui::Terminal::new(ratatui::backend::CrosstermBackend::new(std::io::stdout()))
}

/// A stop of the process from outside (SIGTSTP, or SIGSTOP and then SIGCONT: `kill -TSTP`,
/// a job control `fg`): the terminal is handed back in its normal modes while stopped and
/// taken again on resuming. Left to their defaults the shell got a terminal in raw mode on
/// the alternate screen, and `fg` gave the workbench back one in line mode, echoing keys over
/// a half-drawn screen (userpass12 #3). Ctrl-Z pressed in the workbench is a key (raw mode
/// sends no signal for it) and does nothing.
#[derive(Default)]
struct JobControl {
    suspend: std::sync::Arc<AtomicBool>,
    resumed: std::sync::Arc<AtomicBool>,
}

impl JobControl {
    fn on_signals() -> JobControl {
        let j = JobControl::default();
        #[cfg(unix)]
        {
            use signal_hook::consts::{SIGCONT, SIGTSTP};
            let _ = signal_hook::flag::register(SIGTSTP, std::sync::Arc::clone(&j.suspend));
            let _ = signal_hook::flag::register(SIGCONT, std::sync::Arc::clone(&j.resumed));
        }
        j
    }

    /// Stop (the terminal left first) when asked to; take the terminal again after a stop,
    /// ours or one from outside, and have the next draw paint the whole screen. Returns
    /// whether anything was done (the screen is then to be drawn).
    fn serve(&self, terminal: &mut ratatui::DefaultTerminal) -> std::io::Result<bool> {
        use ratatui::crossterm::{cursor, execute, terminal as term};
        let mut acted = false;
        if self.suspend.swap(false, Ordering::SeqCst) {
            let _ = execute!(std::io::stdout(), term::LeaveAlternateScreen, cursor::Show);
            let _ = term::disable_raw_mode();
            #[cfg(unix)]
            let _ = signal_hook::low_level::raise(signal_hook::consts::SIGSTOP);
            // Here again after the SIGCONT that resumed us.
            self.resumed.store(true, Ordering::SeqCst);
            acted = true;
        }
        if self.resumed.swap(false, Ordering::SeqCst) {
            term::enable_raw_mode()?;
            execute!(
                std::io::stdout(),
                term::EnterAlternateScreen,
                cursor::Hide,
                term::Clear(term::ClearType::All)
            )?;
            // A full repaint without `terminal.clear()` (its cursor query races the event
            // thread): the buffer the next frame is compared with is emptied.
            terminal.swap_buffers();
            acted = true;
        }
        Ok(acted)
    }
}

/// How the event loop ended.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Ended {
    /// Quit by the user (or a signal).
    Quit,
    /// The terminal went away (its reads failed): treated as a hang-up.
    TerminalGone,
}

fn event_loop(
    terminal: &mut ratatui::DefaultTerminal,
    app: &mut App,
    keys: &Keymap,
    theme: &Theme,
    stop: &AtomicBool,
) -> Result<Ended, String> {
    // Terminal events come from a reader thread, so a hung-up terminal (an SSH drop) cannot
    // hold the loop inside a blocking read: the loop still sees the SIGHUP flag and leaves.
    let (tx, events) = mpsc::channel();
    std::thread::spawn(move || {
        while let Ok(ev) = event::read() {
            if tx.send(ev).is_err() {
                break;
            }
        }
    });
    let jobs = JobControl::on_signals();
    let mut last = Instant::now();
    let mut last_draw = Instant::now() - FRAME;
    // Frames tick at FRAME intervals; between them the loop sleeps in `poll`.
    let mut next_tick = Instant::now();
    loop {
        // A signal is seen before the next draw: after a hang-up nothing more is drawn.
        if stop.load(Ordering::Relaxed) {
            return Ok(Ended::Quit);
        }
        match jobs.serve(terminal) {
            Ok(true) => app.dirty = true,
            Ok(false) => {}
            Err(_) => return Ok(Ended::TerminalGone),
        }
        if app.dirty && last_draw.elapsed() >= FRAME {
            // A terminal that cannot be drawn on is gone (a hang-up the signal has not
            // told yet).
            if terminal.draw(|f| ui::draw(f, app, keys, theme)).is_err() {
                return Ok(Ended::TerminalGone);
            }
            app.dirty = false;
            last_draw = Instant::now();
        }
        // Sleep until the next tick (or the next allowed draw); when nothing runs, wait for a
        // key, waking now and then only to notice a signal: no busy loop while paused.
        let idle = app.pacer.paused || app.summary.is_some() || app.picker.is_some();
        let now = Instant::now();
        let mut wake = if idle {
            now + Duration::from_millis(250)
        } else {
            next_tick
        };
        if app.dirty {
            wake = wake.min(last_draw + FRAME);
        }
        let mut next = events.recv_timeout(wake.saturating_duration_since(now));
        loop {
            match next {
                Ok(Event::Key(k)) if k.kind != KeyEventKind::Release => {
                    // Ctrl-C always quits, whatever is open or remapped.
                    if k.code == KeyCode::Char('c') && k.modifiers.contains(KeyModifiers::CONTROL) {
                        return Ok(Ended::Quit);
                    }
                    match keys.action(k) {
                        Some(a) => app.handle(a),
                        // The help popup says any key closes it: an unbound one too.
                        None if app.help => {
                            app.help = false;
                            app.dirty = true;
                        }
                        None => {}
                    }
                }
                // Not `terminal.clear()` here: it asks the terminal for the cursor's position,
                // whose answer the event thread takes, so each resize froze the workbench for
                // about a second (tried 24 Dec 2026, reverted).
                Ok(Event::Resize(_, _)) => app.dirty = true,
                Ok(_) => {}
                Err(RecvTimeoutError::Timeout) => break,
                // The terminal is gone (read failed): leave as on a hang-up.
                Err(RecvTimeoutError::Disconnected) => return Ok(Ended::TerminalGone),
            }
            next = events.recv_timeout(Duration::ZERO);
        }
        if app.quit || stop.load(Ordering::Relaxed) {
            return Ok(Ended::Quit);
        }
        app.expire_status();
        let now = Instant::now();
        if idle {
            last = now;
            next_tick = now;
        } else if now >= next_tick {
            // "max" gets most of a frame; what is left draws.
            app.tick(now - last, FRAME.mul_f64(0.7));
            last = now;
            next_tick = (next_tick + FRAME).max(now);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The workbench places a recording as play does (issue 23 item 8): a config's
    /// `save=FILE` beside `--out` (in the working directory without one), a name leaving that
    /// folder refused before anything opens; `--rerun save=PATH` typed as the user typed it.
    #[test]
    fn a_config_recording_goes_beside_the_trace() {
        let cfg = |mode: &str| {
            let mut c = crate::config::Config::default();
            c.rerun.mode = mode.into();
            c
        };
        let opts = |out: Option<&str>, rerun: Option<&str>| TuiOptions {
            out: out.map(PathBuf::from),
            rerun: rerun.map(String::from),
            ..Default::default()
        };
        let mode = |o: &TuiOptions, c: &str| mirror_params(o, &cfg(c)).map(|m| m.mode);
        let out = opts(Some("runs/t.csv"), None);
        assert_eq!(mode(&out, "save=x.rrd").unwrap(), "save=runs/x.rrd");
        assert_eq!(mode(&opts(None, None), "save=x.rrd").unwrap(), "save=x.rrd");
        assert_eq!(mode(&out, "off").unwrap(), "off");
        for bad in ["save=../x.rrd", "save=/tmp/x.rrd", "save=a/../../x.rrd"] {
            let e = mode(&out, bad).unwrap_err();
            assert!(
                e.contains("output folder (runs)") && e.contains("no `..`"),
                "{e}"
            );
        }
        let typed = opts(Some("runs/t.csv"), Some("save=../y.rrd"));
        assert_eq!(mode(&typed, "save=x.rrd").unwrap(), "save=../y.rrd");
    }
}
