//! Stopping a run on a signal: SIGINT (Ctrl-C), SIGTERM, SIGHUP (a closed terminal, an SSH
//! drop) and SIGQUIT (`kill -3`, which some supervisors send) set a flag the run loops poll,
//! so they end cleanly with their outputs flushed and marked; the exit status then says which
//! signal it was (128 + its number, the shell's convention: 130, 143, 129, 131). A second signal does not cut the clean-up short (a hang-up is
//! often followed by a SIGTERM, and the flush is what keeps the work).
//!
//! A headless command ([`Stop::headless`]) also stops where no loop polls the flag: while it
//! reads its inputs (a large route or script, a FIFO that never writes), checks them, or
//! writes a file whole. A signal there ends the process at once with the same status, the
//! files being written whole ([`write_whole`]) removed, so that what was written before is
//! kept and nothing half-written is left. The run loops say they poll with [`watch`].

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::{Arc, Mutex, MutexGuard};

#[cfg(unix)]
use signal_hook::consts::{SIGHUP, SIGINT, SIGQUIT, SIGTERM};
#[cfg(not(unix))]
const SIGQUIT: i32 = 3;
#[cfg(not(unix))]
const SIGINT: i32 = 2;
#[cfg(not(unix))]
const SIGTERM: i32 = 15;
#[cfg(not(unix))]
const SIGHUP: i32 = 1;

/// The signals that stop a run cleanly (SIGQUIT's default, a core dump with the terminal in
/// the TUI's raw mode and the trace and recording lost, was no way to end; userpass12 #4).
#[cfg(unix)]
const STOPPING: [i32; 4] = [SIGINT, SIGTERM, SIGHUP, SIGQUIT];

/// The stop flag and the signal that set it.
#[derive(Debug, Clone, Default)]
pub struct Stop {
    flag: Arc<AtomicBool>,
    signal: Arc<AtomicUsize>,
}

impl Stop {
    /// A flag no signal sets (tests, or code that stops runs itself).
    pub fn new() -> Stop {
        Stop::default()
    }

    /// A flag SIGINT, SIGTERM, SIGHUP and SIGQUIT set. Registration failing (no signals on this
    /// platform) leaves a flag that only [`Stop::request`] sets.
    pub fn on_signals() -> Stop {
        let s = Stop::default();
        #[cfg(unix)]
        for sig in STOPPING {
            let _ = signal_hook::flag::register_usize(sig, Arc::clone(&s.signal), sig as usize);
            let _ = signal_hook::flag::register(sig, Arc::clone(&s.flag));
        }
        s
    }

    /// [`Stop::on_signals`] for a command with no terminal to restore: a signal that comes
    /// while no loop [`watch`]es the flag (loading, checking, writing a file whole) ends the
    /// process at once, with the status a run would have, the temporary files of
    /// [`write_whole`] removed and one line on standard error saying so.
    pub fn headless() -> Stop {
        let s = Stop::on_signals();
        #[cfg(unix)]
        for sig in STOPPING {
            let _ = signal_hook::flag::register(sig, Arc::clone(&SIGNALLED));
        }
        #[cfg(unix)]
        if let Ok(mut signals) = signal_hook::iterator::Signals::new(STOPPING) {
            let _ = std::thread::Builder::new()
                .name("stop".into())
                .spawn(move || {
                    for sig in signals.forever() {
                        exit_unless_watched(sig);
                    }
                });
        }
        s
    }

    /// The flag the run loops poll.
    pub fn flag(&self) -> &AtomicBool {
        &self.flag
    }

    /// Whether a stop was asked for.
    pub fn requested(&self) -> bool {
        self.flag.load(Ordering::Relaxed)
    }

    /// The signal numbers, for code that asks for a stop itself.
    pub const SIGHUP: i32 = SIGHUP;

    /// Ask for a stop as if by `signal` (0: no signal).
    pub fn request(&self, signal: i32) {
        self.signal.store(signal.max(0) as usize, Ordering::SeqCst);
        self.flag.store(true, Ordering::SeqCst);
    }

    /// The signal that asked for the stop, if one did.
    pub fn signal(&self) -> Option<i32> {
        match self.signal.load(Ordering::SeqCst) {
            0 => None,
            s => Some(s as i32),
        }
    }

    /// Whether the stop came from a hang-up: the terminal is gone, write nothing to it.
    pub fn hung_up(&self) -> bool {
        self.signal() == Some(SIGHUP)
    }

    /// The exit status for a run the stop cut short: 128 + the signal (130 without one, as
    /// for Ctrl-C).
    pub fn exit_code(&self) -> u8 {
        let sig = self.signal().unwrap_or(SIGINT);
        u8::try_from(128 + sig).unwrap_or(130)
    }

    /// What stopped the run, for messages.
    pub fn describe(&self) -> &'static str {
        match self.signal() {
            Some(SIGTERM) => "SIGTERM",
            Some(SIGHUP) => "SIGHUP",
            Some(SIGINT) => "SIGINT",
            Some(SIGQUIT) => "SIGQUIT",
            _ => "a stop request",
        }
    }
}

/// What a signal interrupts outside the run loops: how many loops poll the flag now, whether
/// a loop has ended with a signal already in (it stopped its run for it), and the temporary
/// files being written.
struct Phase {
    watchers: usize,
    handled: bool,
    /// Each temporary file and the file it becomes.
    writing: Vec<(PathBuf, PathBuf)>,
    /// What the command is doing where no loop polls (for the message), if it said.
    doing: Option<&'static str>,
}

static PHASE: Mutex<Phase> = Mutex::new(Phase {
    watchers: 0,
    handled: false,
    writing: Vec::new(),
    doing: None,
});

/// Say what the command does from now until the [`Doing`] is dropped, for the message of a
/// signal that ends it there ("stopped by SIGINT during the procedure's runs …": it said
/// "before the run, or after it" of a procedure stopped in the middle of its runs;
/// userpass12 #7).
pub fn doing(what: &'static str) -> Doing {
    phase().doing = Some(what);
    Doing(())
}

/// See [`doing`].
#[must_use = "the phase is said only while this is held"]
pub struct Doing(());

impl Drop for Doing {
    fn drop(&mut self) {
        phase().doing = None;
    }
}

/// Set by the signal handler itself, at the instant a signal comes (the thread that acts on
/// it may run much later on a loaded machine).
static SIGNALLED: std::sync::LazyLock<Arc<AtomicBool>> =
    std::sync::LazyLock::new(|| Arc::new(AtomicBool::new(false)));

/// What the signal thread does with a signal in a headless command.
#[derive(Debug, PartialEq, Eq)]
enum OnSignal {
    /// A loop watches the flag: it stops the run; end the process only if it does not in time.
    Deadline,
    /// A loop already stopped its run for a signal and the clean-up is writing the outputs:
    /// neither this signal nor a second one cuts it short.
    Ignore,
    /// Nothing polls the flag (reading, checking, writing a file whole): end now.
    Exit,
}

fn on_signal(p: &Phase) -> OnSignal {
    if p.watchers > 0 {
        OnSignal::Deadline
    } else if p.handled {
        OnSignal::Ignore
    } else {
        OnSignal::Exit
    }
}

fn phase() -> MutexGuard<'static, Phase> {
    PHASE.lock().unwrap_or_else(|e| e.into_inner())
}

/// While held, a loop polls the stop flag: a signal sets it and the loop ends the run with
/// its outputs flushed and marked (see [`Stop::headless`]).
#[must_use = "the loop watches the flag only while this is held"]
pub struct Watch(());

/// Say that a run loop polls the flag from now until the [`Watch`] is dropped.
pub fn watch() -> Watch {
    phase().watchers += 1;
    Watch(())
}

impl Drop for Watch {
    fn drop(&mut self) {
        let mut p = phase();
        p.watchers = p.watchers.saturating_sub(1);
        // The signal came while this loop polled: the loop has stopped for it. Its thread
        // may not have been scheduled yet; when it is, it must not end the clean-up.
        if SIGNALLED.load(Ordering::SeqCst) {
            p.handled = true;
        }
    }
}

/// While held, the outputs of runs that have ended are written as one set (compare's
/// report): a signal then is taken as one a loop stopped for — the stop flag and the exit
/// status say it, and the set is finished rather than cut between its files.
#[must_use = "the set is finished only while this is held"]
pub struct Finishing {
    was_handled: bool,
}

/// Say that a set of outputs is written from now until the [`Finishing`] is dropped.
pub fn finishing() -> Finishing {
    let mut p = phase();
    let was_handled = p.handled;
    p.handled = true;
    Finishing { was_handled }
}

impl Drop for Finishing {
    fn drop(&mut self) {
        phase().handled = self.was_handled || SIGNALLED.load(Ordering::SeqCst);
    }
}

/// A signal in a headless command: ignored here while a loop watches the flag (the loop
/// stops the run) and once a loop has stopped for one (its clean-up writes the outputs);
/// else the temporary files are removed and the process ends with 128 + `sig`. The lock is held to the exit, so no temporary file is renamed into place
/// meanwhile.
#[cfg(unix)]
fn exit_unless_watched(sig: i32) {
    let p = phase();
    match on_signal(&p) {
        OnSignal::Exit => exit_now(p, sig, false),
        OnSignal::Ignore => {}
        OnSignal::Deadline => {
            drop(p);
            // A loop that does not end its run in time (an output that blocks: a FIFO with no
            // reader) is not waited for.
            let _ = std::thread::Builder::new()
                .name("stop-deadline".into())
                .spawn(move || {
                    std::thread::sleep(CLEAN_UP_S);
                    let p = phase();
                    if p.watchers > 0 {
                        exit_now(p, sig, true);
                    }
                });
        }
    }
}

/// How long a watched loop may take to end its run after a signal (it polls every 64 steps
/// and flushes: milliseconds).
#[cfg(unix)]
const CLEAN_UP_S: std::time::Duration = std::time::Duration::from_secs(3);

/// End the process for `sig`, the temporary files of [`write_whole`] removed (the lock
/// `p` held to the end); `late`: a run loop did not end its run in time.
#[cfg(unix)]
fn exit_now(p: MutexGuard<'static, Phase>, sig: i32, late: bool) -> ! {
    for (t, _) in &p.writing {
        let _ = std::fs::remove_file(t);
    }
    let s = Stop::new();
    s.request(sig);
    if !s.hung_up() {
        let what = match p.writing.first() {
            Some((_, f)) => format!(
                "while writing {}: not written (a file it replaces is as it was)",
                f.display()
            ),
            None if late => format!(
                "and the run did not end within {} s (an output that blocks?): its outputs \
                 may be incomplete",
                CLEAN_UP_S.as_secs()
            ),
            None => match p.doing {
                Some(what) => format!("during {what}"),
                None => "before the run, or after it: no file was being written".into(),
            },
        };
        crate::output::stdio::warn(&format!("stopped by {} {what}", s.describe()));
    }
    std::process::exit(i32::from(s.exit_code()));
}

/// Write the temporary file `tmp` (that is to become `target`) with `write`, then put it in
/// place with `commit`: a signal meanwhile (in a headless command) removes `tmp` before the
/// process ends. `commit` runs under the lock the signal's exit takes, so the file is either
/// renamed whole or removed.
pub fn write_whole<T>(
    tmp: &Path,
    target: &Path,
    write: impl FnOnce() -> std::io::Result<T>,
    commit: impl FnOnce() -> std::io::Result<()>,
) -> std::io::Result<T> {
    phase()
        .writing
        .push((tmp.to_path_buf(), target.to_path_buf()));
    let forget = |p: &mut Phase| {
        if let Some(i) = p.writing.iter().position(|(t, _)| t == tmp) {
            p.writing.swap_remove(i);
        }
    };
    let r = write();
    let mut p = phase();
    let r = r.and_then(|v| commit().map(|_| v));
    forget(&mut p);
    r
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The race a loaded machine showed (1 in ~10 interrupted compares lost summary.json):
    /// the handler sets the flag, the loops stop and the outputs are being written before the
    /// signal thread runs; with no loop watching any more it ended the process mid-write.
    /// A loop that ended with the signal in marks it handled, and the thread then leaves the
    /// clean-up alone; a signal before any loop, or after a run that ended on its own, still
    /// ends the process at once.
    #[test]
    fn a_signal_a_loop_stopped_for_does_not_end_the_clean_up() {
        let at = |watchers, handled| Phase {
            watchers,
            handled,
            writing: vec![(PathBuf::from("s.tmp"), PathBuf::from("s.json"))],
            doing: None,
        };
        assert_eq!(on_signal(&at(1, false)), OnSignal::Deadline);
        assert_eq!(on_signal(&at(2, true)), OnSignal::Deadline);
        assert_eq!(on_signal(&at(0, true)), OnSignal::Ignore);
        assert_eq!(on_signal(&at(0, false)), OnSignal::Exit);
    }

    #[test]
    fn exit_codes_follow_the_shell_convention() {
        let s = Stop::new();
        assert!(!s.requested() && s.signal().is_none());
        s.request(15);
        assert!(s.requested());
        assert_eq!((s.exit_code(), s.describe()), (143, "SIGTERM"));
        assert_eq!(Stop::SIGHUP, 1);
        let s = Stop::new();
        s.request(1);
        assert!(s.hung_up() && s.exit_code() == 129);
        let s = Stop::new();
        s.request(0);
        assert_eq!(s.exit_code(), 130);
    }
}
