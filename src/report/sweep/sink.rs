//! The `--out` file while the sweep runs.

use super::*;

/// `--out` while the sweep runs: rows are appended whole (one write each, unbuffered, so a
/// kill leaves at most a partial last row, which a resume cuts off), in the shard's order;
/// a run that finishes before one ahead of it waits in `pending` (a few rows: the runs under
/// way) and is written as soon as the gap closes, or at the end whatever is still open.
pub(super) struct Sink {
    pub(super) file: std::fs::File,
    pub(super) path: PathBuf,
    /// The header the file has (resumed) or was given; `None` until the first row.
    pub(super) header: Option<String>,
    pub(super) fields: Option<Vec<String>>,
    pub(super) next: usize,
    pub(super) pending: BTreeMap<usize, Option<String>>,
    pub(super) error: Option<String>,
    /// Runs the file holds whole: those a resume found, then each row written.
    pub(super) rows: usize,
}

impl Sink {
    /// One header or row. When it fails (a full disk), the partial row is cut off and the
    /// message says what the file holds and that a rerun resumes it (it said only "No
    /// space left on device", the partial row left in place).
    pub(super) fn write(&mut self, text: &str) {
        if self.error.is_some() {
            return;
        }
        let before = self.file.metadata().map(|m| m.len());
        match self.file.write_all(text.as_bytes()) {
            Ok(()) => self.rows += usize::from(self.header.is_some()),
            Err(e) => {
                let cut = before.and_then(|n| self.file.set_len(n));
                self.error = Some(format!(
                    "--out {}: {e}: it holds {} whole run{}{}; a rerun of the same command resumes it",
                    self.path.display(),
                    self.rows,
                    if self.rows == 1 { "" } else { "s" },
                    if cut.is_ok() {
                        ""
                    } else {
                        " and a partial last row, which the rerun cuts off"
                    }
                ));
            }
        }
    }

    /// Position `pos` of the to-do list is done (`None`: no row, failed or cut short).
    pub(super) fn done(
        &mut self,
        o: &SweepOptions,
        pos: usize,
        r: Option<(&Job, &Summary)>,
        id: &Grid,
    ) {
        let text = r.map(|(j, s)| {
            let fields = self.fields.get_or_insert_with(|| fields_of(s)).clone();
            let h = header(o, &fields);
            match &self.header {
                None => {
                    self.write(&format!("{h}\n"));
                    self.header = Some(h);
                }
                Some(old) if *old != h => {
                    self.error.get_or_insert(format!(
                        "--out {}: its columns are not this sweep's: remove it or choose \
                         another file",
                        self.path.display()
                    ));
                }
                _ => {}
            }
            row(j, s, &fields, &id.id, id.runs, id.shard)
        });
        self.pending.insert(pos, text);
        while let Some(t) = self.pending.remove(&self.next) {
            if let Some(t) = t {
                self.write(&t);
            }
            self.next += 1;
        }
    }

    /// The stragglers, past the gaps of runs that did not finish.
    pub(super) fn finish(&mut self) -> Result<(), String> {
        let rest: Vec<String> = std::mem::take(&mut self.pending)
            .into_values()
            .flatten()
            .collect();
        for t in rest {
            self.write(&t);
        }
        if self.error.is_none()
            && let Err(e) = self.file.sync_data()
            && e.kind() != std::io::ErrorKind::InvalidInput
        {
            self.error = Some(format!("--out {}: {e}", self.path.display()));
        }
        match self.error.take() {
            Some(e) => Err(e),
            None => Ok(()),
        }
    }
}

/// A grid's identity as the rows carry it.
pub(super) struct Grid {
    pub(super) id: String,
    pub(super) runs: usize,
    pub(super) shard: Shard,
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A write that fails (a full disk) says how many runs the file holds and that a rerun
    /// resumes it; nothing is written after it (userpass12 #10).
    #[cfg(target_os = "linux")]
    #[test]
    fn a_full_disk_says_what_the_file_holds() {
        let file = std::fs::OpenOptions::new()
            .append(true)
            .open("/dev/full")
            .unwrap();
        let mut s = Sink {
            file,
            path: PathBuf::from("sw.csv"),
            header: Some("run,x".into()),
            fields: None,
            next: 0,
            pending: BTreeMap::new(),
            error: None,
            rows: 7,
        };
        s.write("8,1\n");
        s.write("9,1\n");
        let e = s.finish().unwrap_err();
        assert!(
            e.starts_with("--out sw.csv: No space left on device")
                && e.contains("it holds 7 whole runs")
                && e.contains("a rerun of the same command resumes it"),
            "{e}"
        );
    }
}
