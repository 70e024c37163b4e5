//! Standard output and error that never panic: `print!` and `eprintln!` panic when the stream
//! is closed (`cabin cycles | head -1`), full (`>/dev/full`) or a hung-up terminal.

use std::io::{self, Write};
use std::path::Path;
use std::sync::atomic::{AtomicBool, Ordering};

/// Standard output was closed when cabin started (`cabin keys >&-`).
static STDOUT_CLOSED: AtomicBool = AtomicBool::new(false);

/// At start-up: whether standard output was closed (`cabin keys >&-`), so that printing to
/// it is a write error. Rust's runtime puts /dev/null, opened read-write, on a closed
/// standard stream before `main` (so no file cabin opens can take its number and receive the
/// table), and its writes then succeed: `cabin keys >&-` exited 0 having printed nothing,
/// where GNU tools say "write error: Bad file descriptor". That /dev/null is told from a
/// user's `>/dev/null` by its access mode: a shell opens a redirection write-only. (Linux,
/// through /proc; elsewhere nothing is known and nothing changes.)
pub fn guard_standard_streams() {
    let null = std::fs::read_link("/proc/self/fd/1").is_ok_and(|p| p == Path::new("/dev/null"));
    let read_write = std::fs::read_to_string("/proc/self/fdinfo/1").is_ok_and(|t| {
        t.lines()
            .find_map(|l| l.strip_prefix("flags:"))
            .and_then(|f| u32::from_str_radix(f.trim(), 8).ok())
            .is_some_and(|f| f & 0o3 == 0o2)
    });
    if null && read_write {
        STDOUT_CLOSED.store(true, Ordering::Relaxed);
    }
}

/// Whether standard output was closed at start-up ([`guard_standard_streams`]).
pub fn stdout_closed() -> bool {
    STDOUT_CLOSED.load(Ordering::Relaxed)
}

/// Write `text` to standard output and flush it, reporting what failed.
pub fn print(text: &str) -> io::Result<()> {
    if STDOUT_CLOSED.load(Ordering::Relaxed) && !text.is_empty() {
        // EBADF, as a write to the closed descriptor fails.
        return Err(io::Error::from_raw_os_error(9));
    }
    let mut out = io::stdout().lock();
    out.write_all(text.as_bytes())?;
    out.flush()
}

/// Where warnings go while [`collect_warnings`] runs (every thread's: a sweep's workers
/// warn too); `None`: standard error.
static COLLECTED: std::sync::Mutex<Option<Vec<String>>> = std::sync::Mutex::new(None);

/// A line on standard error, or nothing when it cannot be written (a closed or dead
/// terminal: there is no one left to tell); taken instead while [`collect_warnings`] runs.
pub fn warn(line: &str) {
    if let Ok(mut c) = COLLECTED.lock()
        && let Some(lines) = c.as_mut()
    {
        lines.push(line.to_string());
        return;
    }
    let mut e = io::stderr().lock();
    let _ = e.write_all(line.as_bytes());
    let _ = e.write_all(b"\n");
}

/// `f`, with the warnings it gives taken instead of written, for a host that shows them its
/// own way (Python's `warnings`). One collection at a time: a second waits for the first.
pub fn collect_warnings<T>(f: impl FnOnce() -> T) -> (T, Vec<String>) {
    static ONE: std::sync::Mutex<()> = std::sync::Mutex::new(());
    // Standard error again when `f` ends, returning or not.
    struct Restore;
    impl Drop for Restore {
        fn drop(&mut self) {
            COLLECTED.lock().unwrap_or_else(|p| p.into_inner()).take();
        }
    }
    let _one = ONE.lock().unwrap_or_else(|p| p.into_inner());
    *COLLECTED.lock().unwrap_or_else(|p| p.into_inner()) = Some(Vec::new());
    let restore = Restore;
    let r = f();
    let lines = COLLECTED
        .lock()
        .unwrap_or_else(|p| p.into_inner())
        .replace(Vec::new())
        .unwrap_or_default();
    drop(restore);
    (r, lines)
}

/// Text on standard error without a newline (progress lines), never panicking.
pub fn progress(text: &str) {
    let mut e = io::stderr().lock();
    let _ = e.write_all(text.as_bytes());
    let _ = e.flush();
}

#[cfg(test)]
mod tests {
    /// Warnings given inside are returned, on any thread; after it they go to stderr again.
    #[test]
    fn warnings_are_collected_while_asked() {
        let (n, lines) = super::collect_warnings(|| {
            super::warn("warning: one");
            std::thread::scope(|s| {
                s.spawn(|| super::warn("warning: two"));
            });
            7
        });
        assert_eq!(
            (n, lines),
            (7, vec!["warning: one".into(), "warning: two".into()])
        );
        assert!(super::COLLECTED.lock().unwrap().is_none());
    }
}
