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

/// A line on standard error, or nothing when it cannot be written (a closed or dead
/// terminal: there is no one left to tell).
pub fn warn(line: &str) {
    let mut e = io::stderr().lock();
    let _ = e.write_all(line.as_bytes());
    let _ = e.write_all(b"\n");
}

/// Text on standard error without a newline (progress lines), never panicking.
pub fn progress(text: &str) {
    let mut e = io::stderr().lock();
    let _ = e.write_all(text.as_bytes());
    let _ = e.flush();
}
