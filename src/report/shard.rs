//! Sweeps over many machines: `--shard I/N` slices, the grid's identity each row carries,
//! resuming a shard from its own output, and `cabin sweep merge`.
//!
//! Every sweep row ends with three columns: `grid` (a hash of everything that decides the
//! runs: cycles and their files, climates, `--config` files, `--set`s, the grid, cabin's
//! version and a hash of its code), `runs` (the runs in the whole grid) and `shard` (`I/N`). Merge and resume check
//! them, so shards of different grids, or of the same grid cut differently, are never mixed.

use crate::output::rfc4180::{self, Records};
use std::collections::BTreeMap;
use std::fmt;
use std::io::{BufReader, Write};
use std::path::{Path, PathBuf};

/// The I-th of N slices of a grid, I from 0 (as Kubernetes' `JOB_COMPLETION_INDEX` and a
/// Slurm array `--array=0-(N-1)` number them). Run `r` (from 1) belongs to shard
/// `(r - 1) mod N`: round robin, so each shard gets its share of every cycle and climate
/// (the grid is ordered cycles outermost, and a contiguous cut would give one shard all the
/// long cycles).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    pub index: usize,
    pub count: usize,
}

impl Default for Shard {
    fn default() -> Self {
        Shard { index: 0, count: 1 }
    }
}

impl fmt::Display for Shard {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

impl std::str::FromStr for Shard {
    type Err = String;
    fn from_str(s: &str) -> Result<Shard, String> {
        let bad = || format!("--shard {s}: expected I/N with 0 <= I < N (I counts from 0)");
        let (i, n) = s.split_once('/').ok_or_else(bad)?;
        let index: usize = i.trim().parse().map_err(|_| bad())?;
        let count: usize = n.trim().parse().map_err(|_| bad())?;
        if count == 0 {
            return Err(format!("--shard {s}: N must be at least 1"));
        }
        if index >= count {
            return Err(format!(
                "--shard {s}: I counts from 0, so it must be below N = {count} (a Slurm array \
                 for {count} shards is --array=0-{}; a Kubernetes Indexed Job's \
                 JOB_COMPLETION_INDEX already counts from 0)",
                count - 1
            ));
        }
        Ok(Shard { index, count })
    }
}

impl Shard {
    /// Whether run `run` (from 1) is this shard's.
    pub fn owns(&self, run: usize) -> bool {
        run >= 1 && (run - 1) % self.count == self.index
    }

    /// The shard run `run` belongs to among `count`.
    pub fn of(run: usize, count: usize) -> Shard {
        Shard {
            index: (run.max(1) - 1) % count,
            count,
        }
    }
}

/// 64-bit FNV-1a: a hash that is the same on every machine and build (std's hasher is not
/// promised to be), which is all the grid's identity needs.
#[derive(Debug, Clone, Copy)]
pub struct Fnv(u64);

impl Default for Fnv {
    fn default() -> Self {
        Fnv(0xcbf2_9ce4_8422_2325)
    }
}

impl Fnv {
    pub fn bytes(&mut self, b: &[u8]) {
        for &x in b {
            self.0 ^= u64::from(x);
            self.0 = self.0.wrapping_mul(0x0100_0000_01b3);
        }
    }

    /// A field: its bytes then a separator, so ("ab", "c") and ("a", "bc") differ.
    pub fn field(&mut self, b: &[u8]) {
        self.bytes(&(b.len() as u64).to_le_bytes());
        self.bytes(b);
    }

    pub fn hex(&self) -> String {
        format!("{:016x}", self.0)
    }
}

/// The last three columns of every sweep row.
pub const ID_COLUMNS: [&str; 3] = ["grid", "runs", "shard"];

/// A row's place in its grid, from its last three fields.
#[derive(Debug, Clone, PartialEq)]
pub struct RowId {
    pub run: usize,
    pub grid: String,
    pub runs: usize,
    pub shard: Shard,
}

/// Read a row's run number (first field) and identity (last three) from its fields (an
/// RFC 4180 record split); `None` when malformed.
pub fn row_id(fields: &[String]) -> Option<RowId> {
    let run = fields.first()?.parse().ok()?;
    let mut back = fields.iter().rev();
    let shard = back.next()?.parse().ok()?;
    let runs = back.next()?.parse().ok()?;
    let grid = back.next()?.to_string();
    Some(RowId {
        run,
        grid,
        runs,
        shard,
    })
}

/// A record's identity, when it has the header's `cols` columns; else what is wrong with it,
/// naming the field (for `path:line: not a whole sweep row (…)`).
fn whole_row(text: &str, cols: usize) -> Result<RowId, String> {
    let bad = |why: String| format!("not a whole sweep row ({why})");
    let f = rfc4180::split(text).ok_or_else(|| bad("its quoting is not RFC 4180's".into()))?;
    if f.len() != cols {
        return Err(bad(format!("{} fields; the header has {cols}", f.len())));
    }
    row_id(&f).ok_or_else(|| {
        let (run, runs, shard) = (&f[0], &f[cols - 2], &f[cols - 1]);
        bad(if run.parse::<usize>().is_err() {
            format!("field `run` is {run:?}, not a run number")
        } else if runs.parse::<usize>().is_err() {
            format!("field `runs` is {runs:?}, not a count of runs")
        } else {
            format!("field `shard` is {shard:?}, not I/N")
        })
    })
}

/// The first field of a row, past its run, cycle and climate, that reads as a number but is
/// not a finite one, with its column's name: a run never writes one (a run whose state is not
/// finite stops with an error), so a merge or a resume that met one would pass on a NaN with
/// exit 0 (userpass12 #5: `NaN`, `inf` edited into a shard were merged).
fn not_finite(text: &str, header: &str) -> Option<(String, String)> {
    let (fields, names) = (rfc4180::split(text)?, rfc4180::split(header)?);
    let end = fields.len().saturating_sub(ID_COLUMNS.len());
    (3..end).find_map(|i| {
        let v = fields[i].trim();
        v.parse::<f64>()
            .ok()
            .filter(|x| !x.is_finite())
            .map(|_| (names.get(i).cloned().unwrap_or_default(), v.to_string()))
    })
}

/// The error for a row with a field [`not_finite`] found.
fn not_finite_error(at: &str, (col, v): (String, String)) -> String {
    format!(
        "{at}: field `{col}` is {v}: a run writes only finite numbers (an edited or damaged file?)"
    )
}

/// A header is a sweep's: `run` first and the identity columns last; its column count.
fn sweep_header(h: &str) -> Option<usize> {
    let cols = rfc4180::split(h)?;
    (cols.len() > 4 && cols[0] == "run" && cols[cols.len() - 3..] == ID_COLUMNS)
        .then_some(cols.len())
}

/// What an earlier run of the same shard left in its output.
#[derive(Debug, Default)]
pub struct Resume {
    /// The header found (without its line end), if any.
    pub header: Option<String>,
    /// The runs found complete, in file order.
    pub done: Vec<usize>,
    /// Bytes of whole lines; a partial last row after them was cut off.
    pub dropped_partial: bool,
}

/// Read `--out` for a resume: the runs already complete in it. A partial last row (the run
/// was killed mid-write) is cut off the file, to be redone. A file of another sweep (another
/// grid, or the same grid cut into other shards) is refused rather than overwritten. A file
/// that is not a regular one (a device, a pipe) holds nothing to resume.
pub fn resume(p: &Path, grid: &str, runs: usize, shard: Shard) -> Result<Resume, String> {
    let shown = p.display();
    let Ok(meta) = std::fs::metadata(p) else {
        return Ok(Resume::default());
    };
    if !meta.is_file() || meta.len() == 0 {
        return Ok(Resume::default());
    }
    let f = std::fs::File::open(p).map_err(|e| format!("--out {shown}: {e}"))?;
    let mut out = Resume::default();
    let mut whole: u64 = 0;
    let mut seen = vec![false; runs.div_ceil(shard.count)];
    let mut cols = 0;
    // Records, not lines: a quoted cycle file name may hold a line end (RFC 4180).
    for rec in Records::new(BufReader::new(f)) {
        let rec = rec.map_err(|e| format!("--out {shown}: {e}"))?;
        let n = rec.line;
        if !rec.whole {
            // Killed mid-row: the row is dropped and its run redone.
            out.dropped_partial = true;
            break;
        }
        let text = rec.text.as_str();
        if n == 1 {
            cols = sweep_header(text).ok_or_else(|| {
                format!(
                    "--out {shown}: is not a cabin sweep output (its header is not \
                     run,…,grid,runs,shard): refusing to overwrite it; remove it or choose \
                     another file"
                )
            })?;
            out.header = Some(text.to_string());
        } else {
            let id = whole_row(text, cols).map_err(|e| format!("--out {shown}:{n}: {e}"))?;
            if let Some(bad) = out.header.as_deref().and_then(|h| not_finite(text, h)) {
                return Err(not_finite_error(&format!("--out {shown}:{n}"), bad));
            }
            if id.grid != grid || id.runs != runs || id.shard != shard {
                return Err(format!(
                    "--out {shown}:{n}: a row of another sweep (grid {}, {} runs, shard {}; \
                     this one is grid {grid}, {runs} runs, shard {shard}): finished runs are \
                     not overwritten; remove the file or choose another --out",
                    id.grid, id.runs, id.shard
                ));
            }
            if !shard.owns(id.run) || id.run > runs {
                return Err(format!(
                    "--out {shown}:{n}: run {} is not shard {shard}'s",
                    id.run
                ));
            }
            let slot = (id.run - 1) / shard.count;
            if seen[slot] {
                return Err(format!("--out {shown}:{n}: run {} a second time", id.run));
            }
            seen[slot] = true;
            out.done.push(id.run);
        }
        whole += rec.bytes as u64;
    }
    if out.dropped_partial {
        let f = std::fs::OpenOptions::new()
            .write(true)
            .open(p)
            .map_err(|e| format!("--out {shown}: {e}"))?;
        f.set_len(whole)
            .map_err(|e| format!("--out {shown}: cutting off the partial last row: {e}"))?;
    }
    Ok(out)
}

/// What `cabin sweep merge` found and wrote.
#[derive(Debug)]
pub struct Merged {
    pub rows: usize,
    pub files: usize,
    pub shards: usize,
    pub grid: String,
}

/// Join shard files into one, rows in grid order. Every file must hold rows of one grid cut
/// the same way; every run of the grid must be there exactly once (a missing one names the
/// shard to rerun, a duplicate both places). The merged rows are held in memory (about the
/// file's size).
pub fn merge(files: &[PathBuf], out: &Path) -> Result<Merged, String> {
    if files.is_empty() {
        return Err("sweep merge: give the shard files to join".into());
    }
    let inputs: Vec<(&str, &Path)> = files.iter().map(|p| ("shard", p.as_path())).collect();
    crate::output::paths::check(&inputs, &[("--out", out)])?;
    let mut m = Merging::default();
    for p in files {
        m.file(p)?;
    }
    let (Some((h, _)), Some((g, runs, count))) = (m.header, m.grid) else {
        return Err("sweep merge: the files hold no rows".into());
    };
    let rows = m.rows;
    if rows.len() != runs {
        let missing: Vec<usize> = (1..=runs).filter(|r| !rows.contains_key(r)).collect();
        return Err(missing_runs(&missing, runs, count));
    }
    // Whole or not at all: a merge killed or failing mid-write keeps the previous file.
    crate::output::paths::write_whole("--out", out, |w| {
        writeln!(w, "{h}")?;
        for (l, _, _) in rows.values() {
            writeln!(w, "{l}")?;
        }
        Ok(())
    })?;
    Ok(Merged {
        rows: rows.len(),
        files: files.len(),
        shards: count,
        grid: g,
    })
}

/// The shard files read so far: the first header and its file, the grid of the first row
/// (id, runs, shards), and each run's row with where it was found.
#[derive(Default)]
struct Merging<'a> {
    header: Option<(String, &'a Path)>,
    grid: Option<(String, usize, usize)>,
    rows: BTreeMap<usize, (String, &'a Path, usize)>,
}

impl<'a> Merging<'a> {
    /// One shard file: its header the same as the first file's, each record a whole row of
    /// the same grid, of this file's shard, and of a run not seen before.
    fn file(&mut self, p: &'a Path) -> Result<(), String> {
        let shown = p.display();
        let f = std::fs::File::open(p).map_err(|e| format!("{shown}: {e}"))?;
        let partial = || {
            format!(
                "{shown}: the last row is partial (its shard was stopped while writing): \
                 rerun that shard, which resumes and completes it"
            )
        };
        // Records, not lines: a quoted cycle file name may hold a line end (RFC 4180).
        let mut records = Records::new(BufReader::new(f));
        let h = match records.next() {
            None => return Err(format!("{shown}: empty (its shard has not run)")),
            Some(r) => r.map_err(|e| format!("{shown}: {e}"))?,
        };
        if !h.whole {
            return Err(partial());
        }
        let h = h.text;
        let cols = sweep_header(&h).ok_or_else(|| format!("{shown}: not a cabin sweep output"))?;
        match &self.header {
            None => self.header = Some((h.clone(), p)),
            Some((h0, p0)) if *h0 != h => {
                return Err(format!(
                    "{shown}: its columns differ from {}'s: not the same sweep",
                    p0.display()
                ));
            }
            _ => {}
        }
        for rec in records {
            let rec = rec.map_err(|e| format!("{shown}: {e}"))?;
            if !rec.whole {
                return Err(partial());
            }
            let (at, l) = (rec.line, rec.text);
            let id = whole_row(&l, cols).map_err(|e| format!("{shown}:{at}: {e}"))?;
            if let Some(bad) = not_finite(&l, &h) {
                return Err(not_finite_error(&format!("{shown}:{at}"), bad));
            }
            self.row(id, l, p, at)?;
        }
        Ok(())
    }

    /// The row `l` of run `id.run`, found at `p:at`.
    fn row(&mut self, id: RowId, l: String, p: &'a Path, at: usize) -> Result<(), String> {
        let shown = p.display();
        match &self.grid {
            None => self.grid = Some((id.grid.clone(), id.runs, id.shard.count)),
            Some((g, r, n)) if *g != id.grid || *r != id.runs || *n != id.shard.count => {
                return Err(format!(
                    "{shown}:{at}: a row of grid {} ({} runs) in {} shards, but the \
                     first is of grid {g} ({r} runs) in {n} shards: not the same sweep",
                    id.grid, id.runs, id.shard.count
                ));
            }
            _ => {}
        }
        if id.run == 0 || id.run > id.runs || !id.shard.owns(id.run) {
            return Err(format!(
                "{shown}:{at}: run {} is not shard {}'s",
                id.run, id.shard
            ));
        }
        if let Some((_, q, at0)) = self.rows.get(&id.run) {
            return Err(format!(
                "run {} twice: {}:{at0} and {shown}:{at} (a shard given twice, or run \
                 twice into different files?)",
                id.run,
                q.display()
            ));
        }
        self.rows.insert(id.run, (l, p, at));
        Ok(())
    }
}

/// The error for the `missing` runs of a grid of `runs` in `count` shards: the first few
/// runs, and the shards to rerun.
fn missing_runs(missing: &[usize], runs: usize, count: usize) -> String {
    let mut shards: Vec<usize> = missing.iter().map(|&r| (r - 1) % count).collect();
    shards.sort_unstable();
    shards.dedup();
    let few: Vec<String> = missing.iter().take(8).map(|r| r.to_string()).collect();
    format!(
        "{} of {runs} runs missing (run {}{}): shard{} {} of {count} not complete; rerun \
         {} (a rerun resumes where it stopped) and merge again",
        missing.len(),
        few.join(", "),
        if missing.len() > few.len() {
            ", …"
        } else {
            ""
        },
        if shards.len() > 1 { "s" } else { "" },
        shards
            .iter()
            .take(16)
            .map(|s| s.to_string())
            .collect::<Vec<_>>()
            .join(", "),
        if shards.len() > 1 { "them" } else { "it" },
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shards_parse_from_zero_and_cut_round_robin() {
        assert_eq!("2/7".parse::<Shard>(), Ok(Shard { index: 2, count: 7 }));
        assert_eq!("0/1".parse::<Shard>(), Ok(Shard::default()));
        for bad in ["7/7", "1/0", "x/3", "3", "-1/3", "1/3/4"] {
            assert!(bad.parse::<Shard>().is_err(), "{bad}");
        }
        assert!("7/7".parse::<Shard>().unwrap_err().contains("--array=0-6"));
        // Every run in exactly one of N shards, whatever N.
        for n in 1..9 {
            for run in 1..50 {
                let owners = (0..n)
                    .filter(|&i| Shard { index: i, count: n }.owns(run))
                    .count();
                assert_eq!(owners, 1);
                assert!(Shard::of(run, n).owns(run));
            }
        }
    }

    #[test]
    fn fnv_matches_the_published_vectors() {
        // FNV-1a 64 test vectors (Fowler, Noll, Vo: draft-eastlake-fnv).
        let h = |s: &str| {
            let mut f = Fnv::default();
            f.bytes(s.as_bytes());
            f.hex()
        };
        assert_eq!(h(""), "cbf29ce484222325");
        assert_eq!(h("a"), "af63dc4c8601ec8c");
        assert_eq!(h("foobar"), "85944171f73967e8");
    }

    #[test]
    fn row_ids_read_back() {
        let f = |s: &str| rfc4180::split(s).unwrap();
        let id = row_id(&f("12,udds,,1.5,x,abc,40,3/7")).unwrap();
        assert_eq!(
            id,
            RowId {
                run: 12,
                grid: "abc".into(),
                runs: 40,
                shard: Shard { index: 3, count: 7 }
            }
        );
        assert!(row_id(&f("12,udds,abc,40")).is_none());
        // What is wrong is named (userpass12 #9).
        let e = |s: &str| whole_row(s, 8).unwrap_err();
        assert!(e("12,udds,abc,40").contains("4 fields; the header has 8"));
        assert!(e("x,udds,,1.5,x,abc,40,3/7").contains("field `run` is \"x\""));
        assert!(e("12,udds,,1.5,x,abc,4o,3/7").contains("field `runs` is \"4o\""));
        assert!(e("12,udds,,1.5,x,abc,40,3-7").contains("field `shard` is \"3-7\""));
        assert!(e("12,\"udds,,1.5,x,abc,40,3/7").contains("quoting is not RFC"));
        // A quoted cycle name with commas, quotes and a line end is one field.
        let id = row_id(&f("5,\"a,\"\"b\"\"\nc.csv\",,abc,40,0/1")).unwrap();
        assert_eq!((id.run, id.grid.as_str(), id.runs), (5, "abc", 40));
    }
}
