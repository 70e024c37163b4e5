//! The CSV trace written beside the run: the run's thread hands each row's numbers over in
//! chunks and goes on stepping while a thread of the trace's own formats and writes them.
//! A 1 Hz row costs about what a solver step does (53 numbers as text, ≈ 4,400 instructions,
//! beside the signals' ≈ 2,500); on a machine with a second core the run no longer waits for
//! it (README, "Issue 20", fifth round: the measured rates).
//!
//! The bytes are [`CsvWriter`]'s, which stays the plain version and the oracle: the same
//! rows through either give the same file (tested), and a failed write leaves whole rows as
//! it does. What the thread changes is *when* a failure is seen: at the first write after
//! the trace's thread met it (a few chunks later at most), with the count of whole rows
//! the trace kept.

use super::csv::{CsvWriter, Row, Sink, values};
use crate::engine::Signals;
use std::io;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::mpsc::{Receiver, SyncSender, sync_channel};
use std::sync::{Arc, Mutex};
use std::thread::JoinHandle;

/// Rows handed over at a time (≈ 27 kB of numbers: a row reaches the file about as soon as
/// through the plain writer's 64 kB batches, for a user who follows the trace live), and
/// chunks under way at most: the memory stays ≈ 0.5 MB whatever the run's length, and the
/// run waits when the disk is slower than the rows come.
const CHUNK_ROWS: usize = 64;
const CHUNKS_IN_FLIGHT: usize = 16;

enum Msg {
    Rows(Vec<Row>),
    /// Write out everything before this, then answer.
    Flush(SyncSender<()>),
}

/// What the trace's thread tells the run's.
struct Shared {
    /// Rows the sink took whole (`CsvWriter::rows_written`), after each chunk.
    rows_written: AtomicU64,
    /// A write failed: the thread has stopped, its error waits in `error`.
    failed: AtomicBool,
    error: Mutex<Option<io::Error>>,
}

/// [`CsvWriter`] on a thread of its own, with its interface: `write`, `flush`,
/// `rows_written`.
pub struct CsvPipe<W: Sink + Send + 'static> {
    tx: Option<SyncSender<Msg>>,
    chunk: Vec<Row>,
    shared: Arc<Shared>,
    worker: Option<JoinHandle<CsvWriter<W>>>,
    /// The kind of the error already returned once (later calls say "an earlier write
    /// failed", as `CsvWriter` does).
    failed_kind: Option<io::ErrorKind>,
}

impl CsvPipe<std::fs::File> {
    /// Create (or truncate) `path`, write the header and start the trace's thread, naming
    /// `flag` and the file in errors.
    /// `time_s` has `time_decimals` decimals ([`super::csv::time_decimals`]).
    pub fn create(
        flag: &str,
        path: &std::path::Path,
        time_decimals: usize,
    ) -> Result<Self, String> {
        let w = CsvWriter::create(flag, path)?.with_time_decimals(time_decimals);
        CsvPipe::new(w).map_err(|e| format!("{flag} {}: {e}", path.display()))
    }
}

impl<W: Sink + Send + 'static> CsvPipe<W> {
    /// Start writing `w`'s rows on a thread (`w` has written its header).
    pub fn new(w: CsvWriter<W>) -> io::Result<Self> {
        let shared = Arc::new(Shared {
            rows_written: AtomicU64::new(w.rows_written()),
            failed: AtomicBool::new(false),
            error: Mutex::new(None),
        });
        let (tx, rx) = sync_channel(CHUNKS_IN_FLIGHT);
        let s = Arc::clone(&shared);
        let worker = std::thread::Builder::new()
            .name("cabin-trace".into())
            .spawn(move || work(w, rx, &s))?;
        Ok(CsvPipe {
            tx: Some(tx),
            chunk: Vec::with_capacity(CHUNK_ROWS),
            shared,
            worker: Some(worker),
            failed_kind: None,
        })
    }

    /// Queue the row of `s`; an error is one the trace's thread met since the last call.
    pub fn write(&mut self, s: &Signals) -> io::Result<()> {
        if self.shared.failed.load(Ordering::Acquire) || self.failed_kind.is_some() {
            return Err(self.error());
        }
        self.chunk.push(values(s));
        if self.chunk.len() == CHUNK_ROWS {
            self.send_chunk()?;
        }
        Ok(())
    }

    /// Every row queued so far written and the sink flushed (or the error that stopped it).
    pub fn flush(&mut self) -> io::Result<()> {
        if self.failed_kind.is_some() {
            return Err(self.error());
        }
        self.send_chunk()?;
        let (reply, answer) = sync_channel(1);
        self.send(Msg::Flush(reply))?;
        // No answer: the thread stopped on an error (it answers every flush it reads).
        let _ = answer.recv();
        if self.shared.failed.load(Ordering::Acquire) {
            return Err(self.error());
        }
        Ok(())
    }

    /// Rows that reached the sink whole so far (all of them after a successful flush).
    pub fn rows_written(&self) -> u64 {
        self.shared.rows_written.load(Ordering::Acquire)
    }

    /// The rows queued so far written, the thread ended, and the writer back (its sink).
    pub fn into_writer(mut self) -> io::Result<CsvWriter<W>> {
        let flushed = self.flush();
        self.tx = None;
        let w = self.worker.take().expect("joined only here and in drop");
        let w = w
            .join()
            .map_err(|_| io::Error::other("the trace's thread panicked"))?;
        flushed.map(|()| w)
    }

    fn send_chunk(&mut self) -> io::Result<()> {
        if self.chunk.is_empty() {
            return Ok(());
        }
        let rows = std::mem::replace(&mut self.chunk, Vec::with_capacity(CHUNK_ROWS));
        self.send(Msg::Rows(rows))
    }

    fn send(&mut self, m: Msg) -> io::Result<()> {
        let sent = self.tx.as_ref().is_some_and(|tx| tx.send(m).is_ok());
        if sent { Ok(()) } else { Err(self.error()) }
    }

    /// The thread's error the first time, then "an earlier write failed" of its kind.
    fn error(&mut self) -> io::Error {
        if let Some(kind) = self.failed_kind {
            return io::Error::new(kind, "an earlier write failed");
        }
        let e = self
            .shared
            .error
            .lock()
            .map(|mut e| e.take())
            .unwrap_or(None)
            .unwrap_or_else(|| io::Error::other("the trace's thread stopped"));
        self.failed_kind = Some(e.kind());
        e
    }
}

impl<W: Sink + Send + 'static> Drop for CsvPipe<W> {
    /// The thread writes what it was handed and ends; rows still queued here are not
    /// written (as `CsvWriter` drops its batch without a flush).
    fn drop(&mut self) {
        self.tx = None;
        if let Some(w) = self.worker.take() {
            let _ = w.join();
        }
    }
}

/// The trace's thread: rows written as they come; on a failure the error is left for the
/// run's thread and the thread ends (so the run's next hand-over fails instead of waiting).
fn work<W: Sink>(mut w: CsvWriter<W>, rx: Receiver<Msg>, shared: &Shared) -> CsvWriter<W> {
    for m in rx {
        let (done, reply) = match m {
            Msg::Rows(rows) => (rows.iter().try_for_each(|v| w.write_values(v)), None),
            Msg::Flush(reply) => (w.flush(), Some(reply)),
        };
        shared
            .rows_written
            .store(w.rows_written(), Ordering::Release);
        if let Err(e) = done {
            if let Ok(mut slot) = shared.error.lock() {
                *slot = Some(e);
            }
            shared.failed.store(true, Ordering::Release);
            return w;
        }
        if let Some(r) = reply {
            let _ = r.send(());
        }
    }
    w
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::physics::load::Load;

    /// A sink that takes `room` bytes, then fails as a full disk does.
    struct Disk {
        data: Vec<u8>,
        room: usize,
    }

    impl io::Write for Disk {
        fn write(&mut self, b: &[u8]) -> io::Result<usize> {
            let n = b.len().min(self.room - self.data.len());
            if n == 0 {
                return Err(io::Error::new(
                    io::ErrorKind::StorageFull,
                    "No space left on device",
                ));
            }
            self.data.extend_from_slice(&b[..n]);
            Ok(n)
        }
        fn flush(&mut self) -> io::Result<()> {
            Ok(())
        }
    }

    impl Sink for Disk {
        fn cut(&mut self, len: u64) -> io::Result<()> {
            self.data.truncate(len as usize);
            Ok(())
        }
    }

    fn signals(i: usize) -> Signals {
        let mut s = Signals {
            time_s: i as f64,
            speed_mps: (i % 37) as f64 * 0.731,
            t_cabin_c: 20.0 + (i % 97) as f64 * 0.013,
            gear: i % 6,
            ..Default::default()
        };
        // Runs of an unchanged value (the writer copies its last text) and changes.
        s.out.flows.loads[Load::Amb] = if i % 50 < 25 {
            812.5
        } else {
            -3.25e-3 * i as f64
        };
        s
    }

    /// Through the thread the file is the one the plain writer writes, byte for byte, for
    /// any number of rows (chunks full, part-full, none).
    #[test]
    fn the_trace_is_the_plain_writers() {
        for n in [0, 1, 63, 64, 65, 3_000] {
            let mut plain = CsvWriter::new(Vec::new()).unwrap();
            let mut piped = CsvPipe::new(CsvWriter::new(Vec::new()).unwrap()).unwrap();
            for i in 0..n {
                plain.write(&signals(i)).unwrap();
                piped.write(&signals(i)).unwrap();
            }
            plain.flush().unwrap();
            piped.flush().unwrap();
            assert_eq!(piped.rows_written(), n as u64);
            let piped = piped.into_writer().unwrap().into_inner().unwrap();
            assert_eq!(piped, plain.into_inner().unwrap(), "{n} rows");
        }
    }

    /// A full disk: a write (or the flush) fails with the disk's error, every later one
    /// fails, and the trace is the header and whole rows, as many as `rows_written` says.
    #[test]
    fn a_full_disk_leaves_whole_rows() {
        for room in [100_000, 150_001, 1_000_003] {
            let disk = Disk {
                data: Vec::new(),
                room,
            };
            let mut w = CsvPipe::new(CsvWriter::new(disk).unwrap()).unwrap();
            let mut first = None;
            for i in 0..20_000 {
                if let Err(e) = w.write(&signals(i)) {
                    first = Some(e);
                    break;
                }
            }
            let first = match first {
                Some(e) => e,
                None => w.flush().unwrap_err(),
            };
            assert_eq!(first.kind(), io::ErrorKind::StorageFull, "{room}: {first}");
            assert!(first.to_string().contains("No space"), "{first}");
            let later = w.write(&signals(0)).unwrap_err();
            assert!(
                later.to_string().contains("earlier write failed"),
                "{later}"
            );
            assert!(w.flush().is_err());
            let rows = w.rows_written();
            let text = String::from_utf8(w.into_writer_data()).unwrap();
            assert!(text.ends_with('\n'), "{room}");
            let lines: Vec<&str> = text.lines().collect();
            assert!(lines[0].starts_with("time_s,speed_mps,"));
            assert_eq!(lines.len() as u64 - 1, rows, "{room}");
            assert!(text.len() <= room && text.len() > room - 70_000, "{room}");
        }
    }

    impl CsvPipe<Disk> {
        /// The disk's bytes once the thread has ended (after a failure).
        fn into_writer_data(mut self) -> Vec<u8> {
            self.tx = None;
            let w = self.worker.take().unwrap().join().unwrap();
            w.into_sink().data
        }
    }
}
