//! The CSV trace: one row per output interval, streamed through a buffer.

use super::fmt::{MAX_LEN, short, write_fixed};
use crate::engine::Signals;
use crate::physics::load::Load;
use std::io::Write;

/// Column names and decimals, in order. The first 31 are the documented minimum set.
pub const COLUMNS: [(&str, usize); 53] = [
    ("time_s", 2),
    ("speed_mps", 3),
    ("distance_m", 2),
    ("x_m", 2),
    ("y_m", 2),
    ("heading_deg", 2),
    ("rpm", 1),
    ("t_amb_c", 3),
    ("t_cabin_c", 4),
    ("rh_cabin", 5),
    ("w_cabin_kg_kg", 7),
    ("co2_ppm", 2),
    ("t_vent_c", 4),
    ("rh_vent", 5),
    ("h_out_w_m2k", 3),
    ("fan_kg_s", 5),
    (Load::Met.info().column, 2),
    (Load::Dir.info().column, 2),
    (Load::Dif.info().column, 2),
    (Load::Ref.info().column, 2),
    (Load::Amb.info().column, 2),
    (Load::Exh.info().column, 2),
    (Load::Eng.info().column, 2),
    (Load::Ven.info().column, 2),
    (Load::Hvac.info().column, 2),
    (Load::Tot.info().column, 2),
    ("q_evap_w", 2),
    ("condensate_g_s", 5),
    ("p_compressor_w", 2),
    ("p_blower_w", 2),
    ("p_heater_w", 2),
    ("q_heater_w", 2),
    ("accel_mps2", 4),
    ("gear", 0),
    ("pitch_deg", 4),
    ("roll_deg", 4),
    ("setpoint_c", 2),
    ("t_evap_out_c", 4),
    ("t_mass_c", 4),
    ("t_roof_c", 4),
    ("t_windshield_c", 4),
    ("t_coolant_c", 3),
    ("recirc_frac", 4),
    ("blend", 4),
    ("ac", 0),
    ("fuel_hvac_mg_s", 4),
    ("t_mrt_c", 4),
    ("t_op_c", 4),
    ("pmv", 4),
    ("ppd_pct", 3),
    ("t_roof_skin_c", 4),
    ("pmv_in_iso_range", 0),
    ("t_sunlit_c", 4),
];

/// The decimals of `time_s` for rows every `1/rate_hz` s of a run stepped at `dt_s`: the
/// column's 2 while both are at least 0.01 s, else as many as tell the rows (and the run's
/// last step) apart — 3 at the shortest step, 0.001 s (userpass15 #2: at 1000 Hz ten rows
/// shared each time).
pub fn time_decimals(rate_hz: f64, dt_s: f64) -> usize {
    let finest_s = (1.0 / rate_hz).min(dt_s);
    let needed = (-finest_s.log10() - 1e-9).ceil();
    if needed.is_finite() {
        (needed.max(0.0) as usize).clamp(COLUMNS[0].1, 9)
    } else {
        COLUMNS[0].1
    }
}

/// One row's numbers, in [`COLUMNS`]' order.
pub type Row = [f64; COLUMNS.len()];

/// One row's numbers, in [`COLUMNS`]' order (the Python module's columns too).
pub fn values(s: &Signals) -> Row {
    let o = &s.out;
    [
        s.time_s,
        s.speed_mps,
        s.distance_m,
        s.pose.x_m,
        s.pose.y_m,
        s.pose.yaw_rad.to_degrees(),
        o.rpm,
        o.t_amb_c,
        s.t_cabin_c,
        s.rh_cabin,
        s.w_cabin_kg_kg,
        s.co2_ppm,
        s.t_vent_c,
        s.rh_vent,
        o.h_out_w_m2k,
        o.fan_kg_s,
        o.flows.loads[Load::Met],
        o.flows.loads[Load::Dir],
        o.flows.loads[Load::Dif],
        o.flows.loads[Load::Ref],
        o.flows.loads[Load::Amb],
        o.flows.loads[Load::Exh],
        o.flows.loads[Load::Eng],
        o.flows.loads[Load::Ven],
        o.flows.loads[Load::Hvac],
        o.flows.loads[Load::Tot],
        o.flows.q_evap_w,
        o.flows.condensate_kg_s * 1e3,
        o.flows.p_compressor_w,
        o.flows.p_blower_w,
        o.flows.p_heater_w,
        o.flows.q_heater_w,
        s.accel_mps2,
        s.gear as f64,
        o.pitch_deg,
        o.roll_deg,
        s.setpoint_c,
        s.t_evap_out_c,
        o.t_mass_c,
        o.t_surf_c[0],
        o.t_surf_c[1],
        o.t_coolant_c,
        o.recirc_frac,
        o.blend,
        if o.ac { 1.0 } else { 0.0 },
        o.flows.fuel_hvac_kg_s * 1e6,
        s.comfort.t_mrt_c,
        s.comfort.t_op_c,
        s.comfort.pmv,
        s.comfort.ppd_pct,
        o.t_skin_c[0],
        if s.comfort.in_iso_range { 1.0 } else { 0.0 },
        s.t_sunlit_c,
    ]
}

/// When trace rows are due: at whole multiples of `1/rate` simulated seconds (counted, not
/// accumulated, so every consumer picks the same instants), each taken once.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RowClock {
    every_s: f64,
    next: u64,
    /// Slack for the float time of a step, s.
    tol_s: f64,
    /// The time of the last row taken, s.
    last_s: f64,
}

impl RowClock {
    pub fn new(rate_hz: f64, dt_s: f64) -> RowClock {
        RowClock {
            every_s: 1.0 / rate_hz,
            next: 0,
            tol_s: 1e-6 * dt_s,
            last_s: f64::NEG_INFINITY,
        }
    }

    /// A clock for a `--rate` given by the user: a positive number of rows per simulated
    /// second, at most one per step (rows are taken at steps; a faster rate is no finer).
    pub fn checked(flag: &str, rate_hz: f64, dt_s: f64) -> Result<RowClock, String> {
        let shown = crate::check::shown(rate_hz);
        if !(rate_hz.is_finite() && rate_hz > 0.0) {
            return Err(format!(
                "{flag} {shown} must be a positive number of rows per simulated second"
            ));
        }
        let most = 1.0 / dt_s;
        if rate_hz > most * (1.0 + 1e-9) {
            return Err(format!(
                "{flag} {shown}: at most one row per step, {} row{} per simulated second \
                 with sim.dt_s = {dt_s} (a shorter step, `--set sim.dt_s=…`, allows more)",
                crate::check::rounded(most),
                if most == 1.0 { "" } else { "s" }
            ));
        }
        Ok(RowClock::new(rate_hz, dt_s))
    }

    /// The earliest time the next row is due at, s (about: `due` decides).
    pub fn first_due_s(&self) -> f64 {
        self.next as f64 * self.every_s - self.tol_s
    }

    /// Whether a row is due at `t_s` (without taking it).
    pub fn due(&self, t_s: f64) -> bool {
        t_s + self.tol_s >= self.next as f64 * self.every_s
    }

    /// Whether a row is due at `t_s`; if so, the clock moves past it: to the first row
    /// after `t_s`, found from its estimate (not counted up row by row, which at a high rate
    /// or after a long step is a long loop).
    pub fn take(&mut self, t_s: f64) -> bool {
        if !self.due(t_s) {
            return false;
        }
        let x = t_s + self.tol_s;
        let past = |n: u64| n as f64 * self.every_s > x;
        let guess = (x / self.every_s).floor() + 1.0;
        let mut n = if guess > self.next as f64 {
            // Saturating: no time a run reaches is that far.
            guess as u64
        } else {
            self.next
        };
        while n > self.next && past(n - 1) {
            n -= 1;
        }
        while !past(n) {
            n += 1;
        }
        self.next = n;
        self.last_s = t_s;
        true
    }

    /// Whether the run's end at `t_s` gets a row: when one is due there (as [`take`]), or
    /// when the last row is earlier (a cycle that ends between two whole rows, the lap at
    /// 112.47 s: the trace ends on the run's last state, not the row before it).
    ///
    /// [`take`]: RowClock::take
    pub fn take_end(&mut self, t_s: f64) -> bool {
        if self.take(t_s) {
            return true;
        }
        if t_s > self.last_s + self.tol_s {
            self.last_s = t_s;
            return true;
        }
        false
    }
}

/// The longest row: every number at its longest, commas, newline.
const ROW_MAX: usize = COLUMNS.len() * (MAX_LEN + 1);

/// Rows are handed to the writer in batches of about this many bytes.
const BATCH: usize = 1 << 16;

/// Where a trace goes: a writer that can also be cut back to a length, so a failed write
/// (a full disk) leaves whole rows only.
pub trait Sink: Write {
    /// Drop everything after the first `len` bytes.
    fn cut(&mut self, len: u64) -> std::io::Result<()>;
}

impl Sink for std::fs::File {
    fn cut(&mut self, len: u64) -> std::io::Result<()> {
        use std::io::{Seek, SeekFrom};
        self.set_len(len)?;
        self.seek(SeekFrom::Start(len)).map(|_| ())
    }
}

impl Sink for Vec<u8> {
    fn cut(&mut self, len: u64) -> std::io::Result<()> {
        self.truncate(len as usize);
        Ok(())
    }
}

/// Streams rows to a [`Sink`] in batches of whole rows; memory stays one batch. When a write
/// fails the sink is cut back to the rows written whole before it, and every later write
/// fails: the trace is whole rows, up to a point.
pub struct CsvWriter<W: Sink> {
    w: W,
    row: Box<[u8; ROW_MAX]>,
    /// Whole rows not yet handed to `w`.
    batch: Vec<u8>,
    /// Bytes handed to `w` whole (the header and whole rows).
    written: u64,
    /// Rows handed to `w` whole.
    rows_written: u64,
    failed: Option<std::io::ErrorKind>,
    /// Each column's last value and its text: a value unchanged since the last row (the
    /// ambient, the set-point, the fan, the switches …) is copied, not formatted again.
    last: Box<[Formatted; COLUMNS.len()]>,
    /// The decimals of `time_s` ([`time_decimals`]); the others are [`COLUMNS`]'.
    time_decimals: usize,
    pub rows: u64,
}

#[derive(Clone, Copy)]
struct Formatted {
    bits: u64,
    len: usize,
    text: [u8; MAX_LEN],
}

impl CsvWriter<std::fs::File> {
    /// Create (or truncate) `path` and write the header, naming `flag` and the file in errors.
    pub fn create(flag: &str, path: &std::path::Path) -> Result<Self, String> {
        let f = super::paths::create(flag, path)?;
        CsvWriter::new(f).map_err(|e| format!("{flag} {}: {e}", path.display()))
    }
}

impl<W: Sink> CsvWriter<W> {
    pub fn new(w: W) -> std::io::Result<Self> {
        let header: Vec<&str> = COLUMNS.iter().map(|c| c.0).collect();
        let mut header = header.join(",");
        header.push('\n');
        // Start from 0 in every column, formatted with the column's decimals.
        let mut last = Box::new(
            [Formatted {
                bits: 0f64.to_bits(),
                len: 0,
                text: [0; MAX_LEN],
            }; COLUMNS.len()],
        );
        for (f, (_, d)) in last.iter_mut().zip(COLUMNS.iter()) {
            f.len = super::fmt::write_fixed(&mut f.text, 0.0, *d);
        }
        let mut c = CsvWriter {
            w,
            row: Box::new([0; ROW_MAX]),
            batch: Vec::with_capacity(BATCH + ROW_MAX),
            written: 0,
            rows_written: 0,
            failed: None,
            last,
            time_decimals: COLUMNS[0].1,
            rows: 0,
        };
        c.batch.extend_from_slice(header.as_bytes());
        c.hand_over(0)?;
        Ok(c)
    }

    /// `time_s` with `d` decimals instead of the column's 2 ([`time_decimals`]).
    pub fn with_time_decimals(mut self, d: usize) -> Self {
        self.time_decimals = d;
        let f = &mut self.last[0];
        f.len = super::fmt::write_fixed(&mut f.text, f64::from_bits(f.bits), d);
        self
    }

    /// Hand the batch (`rows` whole rows) to the writer; on a failure cut it back.
    fn hand_over(&mut self, rows: u64) -> std::io::Result<()> {
        if let Some(kind) = self.failed {
            return Err(std::io::Error::new(kind, "an earlier write failed"));
        }
        if self.batch.is_empty() {
            return Ok(());
        }
        match self.w.write_all(&self.batch) {
            Ok(()) => {
                self.written += self.batch.len() as u64;
                self.rows_written += rows;
                self.batch.clear();
                Ok(())
            }
            Err(e) => {
                self.failed = Some(e.kind());
                // A device or a pipe cannot be cut; a file can. Cut back, the batch's rows
                // are then offered one by one: a nearly full disk keeps the rows that fit,
                // not the rows before the batch (it kept none with 40 kB free).
                if self
                    .w
                    .flush()
                    .and_then(|_| self.w.cut(self.written))
                    .is_ok()
                {
                    self.salvage(rows);
                }
                self.batch.clear();
                Err(e)
            }
        }
    }

    /// After a failed batch cut back to `written`: write its lines one at a time until one
    /// fails, and cut back to the last whole one. `rows` of the batch's lines are rows (a
    /// first batch holds the header before them).
    fn salvage(&mut self, rows: u64) {
        let batch = std::mem::take(&mut self.batch);
        let header = batch.split_inclusive(|&b| b == b'\n').count() as u64 - rows;
        for (k, line) in batch.split_inclusive(|&b| b == b'\n').enumerate() {
            if self.w.write_all(line).and_then(|_| self.w.flush()).is_err() {
                let _ = self.w.cut(self.written);
                break;
            }
            self.written += line.len() as u64;
            if k as u64 >= header {
                self.rows_written += 1;
            }
        }
        self.batch = batch;
    }

    /// Rows that reached the writer whole (all of them after a successful flush).
    pub fn rows_written(&self) -> u64 {
        self.rows_written
    }

    pub fn write(&mut self, s: &Signals) -> std::io::Result<()> {
        self.write_values(&values(s))
    }

    /// The row of numbers `v` ([`values`]' order).
    pub fn write_values(&mut self, v: &Row) -> std::io::Result<()> {
        let row = &mut self.row[..];
        let mut n = 0;
        // Each column formatted, or its last text when the value is the same. One loop
        // (not a formatter per column): the code stays in the instruction caches.
        for (k, ((f, &x), &(_, decimals))) in self
            .last
            .iter_mut()
            .zip(v.iter())
            .zip(COLUMNS.iter())
            .enumerate()
        {
            let decimals = if k == 0 { self.time_decimals } else { decimals };
            let out: &mut [u8; MAX_LEN] = (&mut row[n..n + MAX_LEN]).try_into().unwrap();
            let bits = x.to_bits();
            if f.bits != bits {
                // The text goes from registers to the row and the memo; only a long number
                // is copied from the row.
                match short(x, decimals) {
                    Some(text) => {
                        f.len = text.put(out);
                        text.put(&mut f.text);
                    }
                    None => {
                        f.len = write_fixed(out, x, decimals);
                        f.text = *out;
                    }
                }
                f.bits = bits;
            } else {
                *out = f.text;
            }
            n += f.len;
            row[n] = b',';
            n += 1;
        }
        row[n - 1] = b'\n';
        self.rows += 1;
        self.batch.extend_from_slice(&row[..n]);
        if self.batch.len() >= BATCH {
            let pending = self.rows - self.rows_written;
            return self.hand_over(pending);
        }
        Ok(())
    }

    pub fn flush(&mut self) -> std::io::Result<()> {
        let pending = self.rows - self.rows_written;
        self.hand_over(pending)?;
        self.w.flush()
    }

    /// The sink, every row handed to it.
    pub fn into_inner(mut self) -> std::io::Result<W> {
        self.flush()?;
        Ok(self.w)
    }

    /// The sink as it is (after a failure: what was cut back to whole rows).
    #[cfg(test)]
    pub(crate) fn into_sink(self) -> W {
        self.w
    }
}

#[cfg(test)]
mod tests {
    use super::{COLUMNS, CsvWriter, RowClock, Sink};
    use crate::engine::Signals;
    use crate::physics::load::Load;
    use std::io::Write;

    /// A disk that fills up after `room` bytes: writes what fits, then fails.
    struct Full {
        data: Vec<u8>,
        room: usize,
    }

    impl Write for Full {
        fn write(&mut self, b: &[u8]) -> std::io::Result<usize> {
            let n = b.len().min(self.room - self.data.len());
            if n == 0 {
                return Err(std::io::Error::new(
                    std::io::ErrorKind::StorageFull,
                    "No space left on device",
                ));
            }
            self.data.extend_from_slice(&b[..n]);
            Ok(n)
        }
        fn flush(&mut self) -> std::io::Result<()> {
            Ok(())
        }
    }

    impl Sink for Full {
        fn cut(&mut self, len: u64) -> std::io::Result<()> {
            self.data.truncate(len as usize);
            Ok(())
        }
    }

    /// A full disk leaves the header and whole rows, as many as the writer says it wrote,
    /// and every write after the failure fails.
    #[test]
    fn a_full_disk_leaves_whole_rows() {
        // A room smaller than one batch kept no row (userpass12 #10): now every row that
        // fits, so the file ends within a row of the room.
        for room in [1_500, 40_000, 100_000, 150_001, 1_000_003] {
            let mut w = CsvWriter::new(Full {
                data: Vec::new(),
                room,
            })
            .unwrap();
            let mut failed_at = None;
            for i in 0..20_000 {
                let s = Signals {
                    time_s: i as f64 * 0.1,
                    t_cabin_c: 20.0 + (i % 97) as f64 * 0.013,
                    ..Default::default()
                };
                if w.write(&s).is_err() {
                    failed_at = Some(i);
                    break;
                }
            }
            assert!(failed_at.is_some(), "{room}");
            assert!(w.flush().is_err());
            let text = String::from_utf8(w.w.data.clone()).unwrap();
            assert!(text.ends_with('\n'), "{room}");
            let lines: Vec<&str> = text.lines().collect();
            assert!(lines[0].starts_with("time_s,speed_mps,"));
            assert_eq!(lines.len() as u64 - 1, w.rows_written());
            assert!(
                text.len() <= room
                    && room - text.len() <= lines.iter().map(|l| l.len()).max().unwrap() + 1,
                "{room} {}",
                text.len()
            );
            for l in &lines {
                assert_eq!(l.split(',').count(), COLUMNS.len(), "{l}");
            }
        }
    }

    /// `take` moves to the first row after the instant, as counting up row by row does, and
    /// stays quick at rates far above the step's (a row per step at most).
    /// Rows closer than 0.01 s get the decimals that tell them apart (userpass15 #2).
    #[test]
    fn time_has_the_decimals_the_rows_need() {
        use super::time_decimals;
        assert_eq!(time_decimals(1.0, 1.0), 2);
        assert_eq!(time_decimals(3.0, 0.1), 2);
        assert_eq!(time_decimals(100.0, 0.01), 2);
        assert_eq!(time_decimals(1000.0, 0.001), 3);
        assert_eq!(time_decimals(1.0, 0.002), 3);
        assert_eq!(time_decimals(500.0, 0.002), 3);
        let mut w = CsvWriter::new(Vec::new()).unwrap().with_time_decimals(3);
        let mut s = crate::engine::Signals::default();
        for k in 0..3 {
            s.time_s = k as f64 * 0.001;
            w.write(&s).unwrap();
        }
        w.flush().unwrap();
        let text = String::from_utf8(w.into_inner().unwrap()).unwrap();
        let times: Vec<&str> = text
            .lines()
            .skip(1)
            .map(|l| l.split(',').next().unwrap())
            .collect();
        assert_eq!(times, ["0.000", "0.001", "0.002"]);
    }

    #[test]
    fn row_clock_skips_to_the_next_row() {
        let mut x = 0x2545_f491_4f6c_dd1d_u64;
        let mut next = || {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            x
        };
        for _ in 0..2000 {
            let rate = [0.5, 1.0, 2.5, 3.7, 10.0, 0.013][(next() % 6) as usize];
            let dt = [0.1, 0.37, 0.05, 1.0][(next() % 4) as usize];
            let mut c = RowClock::new(rate, dt);
            let mut counted = c;
            let mut t = 0.0;
            for _ in 0..50 {
                t += (next() % 1000) as f64 * dt * 0.37;
                assert_eq!(c.take(t), counted.due(t));
                while counted.next as f64 * counted.every_s <= t + counted.tol_s {
                    counted.next += 1;
                }
                assert_eq!(c.next, counted.next, "{rate} {dt} {t}");
            }
        }
        // Ten million rows a second over a year of simulated time: one jump.
        let mut c = RowClock::new(1e7, 0.1);
        assert!(c.take(3.15e7) && c.next > 3.15e14 as u64 && !c.take(3.15e7));
        for bad in [0.0, -1.0, f64::NAN, f64::INFINITY, 1e300] {
            assert!(RowClock::checked("--rate", bad, 0.1).is_err(), "{bad}");
        }
        assert!(RowClock::checked("--rate", 10.0, 0.1).is_ok());
        let e = RowClock::checked("--rate", 11.0, 0.1).unwrap_err();
        assert!(
            e.contains("--rate 11") && e.contains("one row per step"),
            "{e}"
        );
    }

    /// The run's end gets a row of its own when it falls between two whole rows, once, and
    /// none more when a row is due there anyway or was just taken there.
    #[test]
    fn the_end_gets_a_row_between_whole_rows() {
        let mut c = RowClock::new(1.0, 1.0);
        for t in 0..=112 {
            assert!(c.take(t as f64));
        }
        assert!(c.take_end(112.474));
        assert!(!c.take_end(112.474));
        let mut c = RowClock::new(0.1, 1.0);
        for t in 0..1369 {
            c.take(t as f64);
        }
        // A row every 10 s: 1360 was the last, the end at 1369 has its own.
        assert!(c.take_end(1369.0));
        let mut c = RowClock::new(1.0, 1.0);
        assert!(c.take(5.0));
        assert!(!c.take_end(5.0));
        let mut c = RowClock::new(1.0, 1.0);
        assert!(c.take(5.0));
        assert!(c.take_end(6.0) && c.next == 7);
    }

    /// Rows written after others (columns copied from the last row when unchanged) are the
    /// rows a fresh writer writes.
    #[test]
    fn rows_do_not_depend_on_the_rows_before() {
        let row = |w: &mut CsvWriter<Vec<u8>>, s: &Signals| {
            w.flush().unwrap();
            w.w.clear();
            w.write(s).unwrap();
            w.flush().unwrap();
            String::from_utf8(w.w.clone()).unwrap()
        };
        let a = Signals {
            time_s: 12.0,
            t_cabin_c: 31.25,
            ..Default::default()
        };
        let mut b = a;
        b.t_cabin_c = -0.0;
        b.out.flows.loads[Load::Amb] = 1234.5678;
        b.gear = 3;
        let mut w = CsvWriter::new(Vec::new()).unwrap();
        for s in [a, b, b, a, Signals::default(), a] {
            let mut fresh = CsvWriter::new(Vec::new()).unwrap();
            assert_eq!(row(&mut w, &s), row(&mut fresh, &s));
        }
    }

    #[test]
    fn rows_fall_on_multiples_of_the_interval() {
        // 2.5 Hz with dt 0.1 s: rows at 0, 0.4, 0.8, 1.2 … (float step times, counted rows).
        let mut c = RowClock::new(2.5, 0.1);
        let due: Vec<u64> = (0..=20).filter(|&n| c.take(n as f64 * 0.1)).collect();
        assert_eq!(due, vec![0, 4, 8, 12, 16, 20]);
        // A time asked twice gives one row.
        let mut c = RowClock::new(1.0, 0.1);
        assert!(c.take(0.0) && !c.take(0.0) && !c.take(0.5) && c.take(1.0));
    }
}
