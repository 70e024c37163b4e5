//! Sweep output as Parquet (`--out x.parquet`, chosen by the extension), for grids too large
//! for a spreadsheet: one row per run, the CSV's columns with their types (whole numbers,
//! numbers, true/false, text; an empty CSV field is a null), readable by pandas, polars and
//! pyarrow.
//!
//! A Parquet file is written whole (its index is at the end), so the rows are kept in a CSV
//! journal beside it, `x.parquet.csv`, exactly as `--out x.csv` would keep them: appended as
//! runs finish, resumed after a kill, merged by `cabin sweep merge`. When the sweep (or the
//! shard) is complete, the journal is turned into `x.parquet` in two streaming passes (the
//! columns' types, then row groups of [`ROW_GROUP`] rows): memory stays flat in the grid's
//! size. The journal stays, so a rerun still resumes (and finds nothing to do).

#[cfg(feature = "parquet")]
use parquet::{
    basic::{LogicalType, Repetition, Type as Physical},
    data_type::{BoolType, ByteArray, ByteArrayType, DoubleType, Int64Type},
    file::metadata::KeyValue,
    file::properties::WriterProperties,
    file::writer::SerializedFileWriter,
    schema::types::Type,
};
use std::path::{Path, PathBuf};
#[cfg(feature = "parquet")]
use std::{io::BufReader, sync::Arc};

/// Refuse a Parquet output in a build without the `parquet` feature, before any run.
pub fn available(p: &Path) -> Result<(), String> {
    if cfg!(feature = "parquet") {
        Ok(())
    } else {
        Err(format!(
            "--out {}: this cabin was built without Parquet (cargo feature `parquet`, on by \
             default); write a .csv",
            p.display()
        ))
    }
}

/// Rows per row group: 8,192 rows of ~100 columns hold a few MB while they are gathered.
pub const ROW_GROUP: usize = 8192;

/// Whether `--out` names a Parquet file.
pub fn is_parquet(p: &Path) -> bool {
    p.extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("parquet"))
}

/// The CSV journal of a Parquet output: `x.parquet` → `x.parquet.csv`.
pub fn journal(p: &Path) -> PathBuf {
    let mut s = p.as_os_str().to_os_string();
    s.push(".csv");
    PathBuf::from(s)
}

/// `cabin sweep merge`: shards given as Parquet are read from their journals; a Parquet
/// `out` is written from the merged journal (`out` + `.csv`), which is kept.
pub fn merge(files: &[PathBuf], out: &Path) -> Result<super::shard::Merged, String> {
    let files: Vec<PathBuf> = files
        .iter()
        .map(|f| if is_parquet(f) { journal(f) } else { f.clone() })
        .collect();
    if !is_parquet(out) {
        return super::shard::merge(&files, out);
    }
    available(out)?;
    let j = journal(out);
    let m = super::shard::merge(&files, &j)?;
    csv_to_parquet(&j, out)?;
    Ok(m)
}

#[cfg(feature = "parquet")]
/// A column's type in the Parquet file.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Kind {
    Int,
    Bool,
    Double,
    Text,
}

#[cfg(feature = "parquet")]
/// Columns of a fixed type whatever their values: the run numbers are whole, the names and
/// the grid's identity text (a hash may look like a number).
fn fixed(name: &str) -> Option<Kind> {
    match name {
        "run" | "runs" | "steps" => Some(Kind::Int),
        "cycle" | "climate" | "grid" | "shard" | "powertrain" | "control_mode"
        | "convection_model" => Some(Kind::Text),
        _ => None,
    }
}

#[cfg(feature = "parquet")]
/// The narrowest type that holds every value seen so far (empty fields say nothing).
fn widen(k: Option<Kind>, v: &str) -> Option<Kind> {
    if v.is_empty() {
        return k;
    }
    let bool_ok = v == "true" || v == "false";
    let num_ok = v.parse::<f64>().is_ok();
    Some(match k {
        None if bool_ok => Kind::Bool,
        None if num_ok => Kind::Double,
        Some(Kind::Bool) if bool_ok => Kind::Bool,
        Some(Kind::Double) if num_ok => Kind::Double,
        _ => Kind::Text,
    })
}

#[cfg(feature = "parquet")]
/// The journal's records (RFC 4180: a quoted field may hold a line end) split into their
/// fields, each with the line it starts on (from 1), the file named in errors.
fn lines(csv: &Path) -> Result<impl Iterator<Item = Result<(usize, Vec<String>), String>>, String> {
    let shown = csv.display().to_string();
    let f = std::fs::File::open(csv).map_err(|e| format!("{shown}: {e}"))?;
    Ok(
        crate::output::rfc4180::Records::new(BufReader::new(f)).map(move |r| {
            let r = r.map_err(|e| format!("{shown}: {e}"))?;
            crate::output::rfc4180::split(&r.text)
                .filter(|_| r.whole)
                .map(|f| (r.line, f))
                .ok_or_else(|| format!("{shown}: line {}: not a whole row", r.line))
        }),
    )
}

/// Without the `parquet` feature: refused ([`available`]).
#[cfg(not(feature = "parquet"))]
pub fn csv_to_parquet(_csv: &Path, out: &Path) -> Result<usize, String> {
    available(out).map(|_| 0)
}

/// Write the sweep CSV `csv` as the Parquet file `out` (through `out` + `.tmp`, renamed when
/// whole, so `out` is never a half-written file; a failure — a full disk — removes the
/// temporary file, so nothing half-written is left beside it either). Returns the rows
/// written.
#[cfg(feature = "parquet")]
pub fn csv_to_parquet(csv: &Path, out: &Path) -> Result<usize, String> {
    let tmp = {
        let mut s = out.as_os_str().to_os_string();
        s.push(".tmp");
        PathBuf::from(s)
    };
    // A signal meanwhile removes the temporary file (crate::stop); the rename is
    // write_parquet's last step.
    let r = crate::stop::write_whole(&tmp, out, || Ok(write_parquet(csv, out, &tmp)), || Ok(()))
        .unwrap_or_else(|e| Err(e.to_string()));
    if r.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    r
}

#[cfg(feature = "parquet")]
fn write_parquet(csv: &Path, out: &Path, tmp: &Path) -> Result<usize, String> {
    let shown = csv.display().to_string();
    // Pass 1: the header and each column's type.
    let mut it = lines(csv)?;
    let head = match it.next() {
        Some(l) => l?.1,
        None => return Err(format!("{shown}: empty: no header")),
    };
    let names: Vec<String> = head;
    let mut kinds: Vec<Option<Kind>> = names.iter().map(|n| fixed(n)).collect();
    let mut rows = 0usize;
    for l in it {
        let (ln, f) = l?;
        if f.len() != names.len() {
            return Err(format!(
                "{shown}: line {ln}: {} fields, the header has {} (not a whole row)",
                f.len(),
                names.len()
            ));
        }
        for (k, v) in kinds.iter_mut().zip(f.iter().map(String::as_str)) {
            if fixed_kind_checked(*k, v).is_none() {
                *k = widen(*k, v);
            }
        }
        rows += 1;
    }
    // A column empty in every row: a number column of nulls.
    let kinds: Vec<Kind> = kinds
        .into_iter()
        .map(|k| k.unwrap_or(Kind::Double))
        .collect();
    // Pass 2: row groups.
    let schema = schema(&names, &kinds).map_err(|e| format!("{}: {e}", out.display()))?;
    let file = std::fs::File::create(tmp).map_err(|e| format!("--out {}: {e}", tmp.display()))?;
    let props = WriterProperties::builder()
        .set_created_by(format!("cabin {}", env!("CARGO_PKG_VERSION")))
        .set_key_value_metadata(Some(vec![KeyValue::new(
            "cabin.source".to_string(),
            "cabin sweep (one row per run; columns as the sweep's CSV)".to_string(),
        )]))
        .build();
    // An I/O error reaches us wrapped as "External: …": the prefix says nothing to a user.
    let pq = |e: parquet::errors::ParquetError| {
        let e = e.to_string();
        let e = e.strip_prefix("External: ").unwrap_or(&e).to_string();
        format!("--out {}: {e}", out.display())
    };
    let mut w = SerializedFileWriter::new(file, schema, Arc::new(props)).map_err(pq)?;
    let mut group: Vec<Column> = kinds.iter().map(|&k| Column::new(k)).collect();
    let mut in_group = 0;
    let mut written = 0;
    let flush =
        |group: &mut [Column], w: &mut SerializedFileWriter<std::fs::File>| -> Result<(), String> {
            let mut rg = w.next_row_group().map_err(pq)?;
            let mut c = 0;
            while let Some(mut col) = rg.next_column().map_err(pq)? {
                group[c].write(&mut col).map_err(pq)?;
                col.close().map_err(pq)?;
                c += 1;
            }
            rg.close().map_err(pq)?;
            Ok(())
        };
    for l in lines(csv)?.skip(1) {
        let (_, l) = l?;
        for (c, v) in group.iter_mut().zip(l.iter().map(String::as_str)) {
            c.push(v);
        }
        written += 1;
        in_group += 1;
        if in_group == ROW_GROUP {
            flush(&mut group, &mut w)?;
            in_group = 0;
        }
    }
    if in_group > 0 {
        flush(&mut group, &mut w)?;
    }
    w.close().map_err(pq)?;
    if written != rows {
        return Err(format!("{shown}: changed while it was written as Parquet"));
    }
    std::fs::rename(tmp, out).map_err(|e| format!("--out {}: {e}", out.display()))?;
    Ok(rows)
}

#[cfg(feature = "parquet")]
/// `Some` when a fixed column's value fits its type (so the type stays), `None` for a
/// column whose type is inferred. A fixed whole-number column with text in it is a broken
/// journal, but is then written as text rather than refused.
fn fixed_kind_checked(k: Option<Kind>, v: &str) -> Option<Kind> {
    match k {
        Some(Kind::Int) if v.is_empty() || v.parse::<i64>().is_ok() => k,
        Some(Kind::Text) => k,
        _ => None,
    }
}

#[cfg(feature = "parquet")]
/// One optional column per CSV column (the dotted grid keys kept as names).
fn schema(names: &[String], kinds: &[Kind]) -> parquet::errors::Result<Arc<Type>> {
    let fields = names
        .iter()
        .zip(kinds)
        .map(|(n, k)| {
            let (physical, logical) = match k {
                Kind::Int => (Physical::INT64, None),
                Kind::Bool => (Physical::BOOLEAN, None),
                Kind::Double => (Physical::DOUBLE, None),
                Kind::Text => (Physical::BYTE_ARRAY, Some(LogicalType::String)),
            };
            Type::primitive_type_builder(n, physical)
                .with_repetition(Repetition::OPTIONAL)
                .with_logical_type(logical)
                .build()
                .map(Arc::new)
        })
        .collect::<parquet::errors::Result<Vec<_>>>()?;
    Ok(Arc::new(
        Type::group_type_builder("cabin_sweep")
            .with_fields(fields)
            .build()?,
    ))
}

#[cfg(feature = "parquet")]
/// A row group's values of one column, parsed: the present ones and a definition level per
/// row (1 present, 0 null).
struct Column {
    defs: Vec<i16>,
    values: Values,
}

#[cfg(feature = "parquet")]
enum Values {
    Int(Vec<i64>),
    Bool(Vec<bool>),
    Double(Vec<f64>),
    Text(Vec<ByteArray>),
}

#[cfg(feature = "parquet")]
impl Column {
    fn new(kind: Kind) -> Column {
        Column {
            defs: Vec::new(),
            values: match kind {
                Kind::Int => Values::Int(Vec::new()),
                Kind::Bool => Values::Bool(Vec::new()),
                Kind::Double => Values::Double(Vec::new()),
                Kind::Text => Values::Text(Vec::new()),
            },
        }
    }

    /// One row's field (its text as the CSV has it; pass 1 chose a type that holds it).
    fn push(&mut self, v: &str) {
        self.defs.push(i16::from(!v.is_empty()));
        if v.is_empty() {
            return;
        }
        match &mut self.values {
            Values::Int(x) => x.push(v.parse().unwrap_or(0)),
            Values::Bool(x) => x.push(v == "true"),
            Values::Double(x) => x.push(v.parse().unwrap_or(f64::NAN)),
            Values::Text(x) => x.push(ByteArray::from(v)),
        }
    }

    /// Write the group's values and start the next group empty.
    fn write(
        &mut self,
        col: &mut parquet::file::writer::SerializedColumnWriter<'_>,
    ) -> parquet::errors::Result<()> {
        let d = Some(&self.defs[..]);
        match &mut self.values {
            Values::Int(x) => {
                col.typed::<Int64Type>().write_batch(x, d, None)?;
                x.clear();
            }
            Values::Bool(x) => {
                col.typed::<BoolType>().write_batch(x, d, None)?;
                x.clear();
            }
            Values::Double(x) => {
                col.typed::<DoubleType>().write_batch(x, d, None)?;
                x.clear();
            }
            Values::Text(x) => {
                col.typed::<ByteArrayType>().write_batch(x, d, None)?;
                x.clear();
            }
        }
        self.defs.clear();
        Ok(())
    }
}

#[cfg(all(test, feature = "parquet"))]
mod tests {
    use super::*;

    #[test]
    fn types_from_the_values() {
        assert_eq!(widen(None, ""), None);
        assert_eq!(widen(None, "1.5"), Some(Kind::Double));
        assert_eq!(widen(Some(Kind::Double), "2"), Some(Kind::Double));
        assert_eq!(widen(Some(Kind::Double), "ice"), Some(Kind::Text));
        assert_eq!(widen(None, "true"), Some(Kind::Bool));
        assert_eq!(widen(Some(Kind::Bool), "1"), Some(Kind::Text));
        assert_eq!(fixed("grid"), Some(Kind::Text));
        assert_eq!(fixed("run"), Some(Kind::Int));
        assert!(is_parquet(Path::new("a/b.PARQUET")) && !is_parquet(Path::new("b.csv")));
        assert_eq!(
            journal(Path::new("x/all.parquet")),
            PathBuf::from("x/all.parquet.csv")
        );
    }
}
