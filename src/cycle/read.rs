//! Readers for speed traces: CSV whose header names the units (the project's
//! `time_s,speed_mps`, `speed [km/h]`, `speed_mph`, …), FASTSim's column names, and the EPA's
//! published schedule text (two header lines, then seconds and mph, tab separated).

use super::{Cycle, MAX_GRADE, MAX_RUN_S, MAX_SPEED_MPS, MAX_XY_M};
use crate::check::shown;
use std::fmt;

/// The most rows a cycle file may have (≈ 23 days at 1 Hz); longer is refused, not truncated.
pub const MAX_ROWS: usize = 2_000_000;

/// A cycle input error with the file, line and field it concerns.
#[derive(Debug, Clone, PartialEq)]
pub struct CycleError {
    pub file: String,
    pub line: Option<usize>,
    pub field: Option<String>,
    pub msg: String,
}

impl fmt::Display for CycleError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.file)?;
        if let Some(l) = self.line {
            write!(f, ": line {l}")?;
        }
        if let Some(c) = &self.field {
            write!(f, ": column `{c}`")?;
        }
        write!(f, ": {}", self.msg)
    }
}

fn err(line: Option<usize>, field: Option<&str>, msg: impl Into<String>) -> CycleError {
    CycleError {
        file: String::new(),
        line,
        field: field.map(str::to_string),
        msg: msg.into(),
    }
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Role {
    Time,
    Speed,
    Grade,
    X,
    Y,
}

/// Recognise a header cell: its role and the factor to SI (s, m/s, fraction, m).
fn column(cell: &str) -> Result<Option<(Role, f64)>, String> {
    let c = cell.trim().trim_matches('"').trim().to_ascii_lowercase();
    // FASTSim names first.
    match c.as_str() {
        "cycsecs" | "time_seconds" => return Ok(Some((Role::Time, 1.0))),
        "cycmps" | "speed_meters_per_second" => return Ok(Some((Role::Speed, 1.0))),
        "cycgrade" => return Ok(Some((Role::Grade, 1.0))),
        _ => {}
    }
    // `name [unit]`, `name (unit)`, `name_unit`, or a bare name.
    let (name, unit) = if let Some(i) = c.find(['[', '(']) {
        let unit = c[i + 1..].trim_end_matches([']', ')']).trim().to_string();
        (c[..i].trim().to_string(), Some(unit))
    } else {
        match c.split_once('_') {
            Some((n, u)) => (n.to_string(), Some(u.to_string())),
            None => (c.clone(), None),
        }
    };
    let role = match name.as_str() {
        "time" | "t" => Role::Time,
        "speed" | "v" | "velocity" => Role::Speed,
        "grade" => Role::Grade,
        "x" => Role::X,
        "y" => Role::Y,
        _ => return Ok(None),
    };
    let unit = unit.as_deref().map(|u| u.replace(' ', ""));
    let factor = match (role, unit.as_deref()) {
        (Role::Time, None | Some("s" | "sec" | "secs" | "seconds")) => 1.0,
        (Role::Time, Some("min")) => 60.0,
        (Role::Time, Some("h")) => 3600.0,
        (Role::Speed, Some("mps" | "m/s" | "ms" | "meters_per_second")) => 1.0,
        (Role::Speed, Some("kmh" | "km/h" | "kph" | "kmph")) => 1.0 / 3.6,
        (Role::Speed, Some("mph" | "mi/h")) => 0.447_04,
        (Role::Speed, None) => {
            return Err(
                "names no unit: write `speed_mps`, `speed_kmh`, `speed_mph` or `speed [km/h]`"
                    .into(),
            );
        }
        (Role::Grade, None | Some("frac" | "fraction" | "-")) => 1.0,
        (Role::Grade, Some("%" | "pct" | "percent")) => 0.01,
        (Role::X | Role::Y, None | Some("m")) => 1.0,
        (Role::X | Role::Y, Some("km")) => 1000.0,
        (_, Some(u)) => {
            let known = match role {
                Role::Time => "s, min, h",
                Role::Speed => "m/s, km/h, mph",
                Role::Grade => "fraction, %",
                Role::X | Role::Y => "m, km",
            };
            return Err(format!("unknown unit `{u}` (known: {known})"));
        }
    };
    Ok(Some((role, factor)))
}

/// Parse a trace's text. Errors carry line and column; the caller adds the file name.
pub fn parse(name: &str, text: &str) -> Result<Cycle, CycleError> {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let mut lines = text
        .lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty());
    let Some((h_idx, header)) = lines.next() else {
        return Err(err(
            None,
            None,
            "empty file: expected a header such as `time_s,speed_mps` and rows",
        ));
    };
    let h_ln = h_idx + 1;
    if text.contains('\r') && !text.contains('\n') {
        return Err(err(
            Some(1),
            None,
            "the lines end in CR only (old Mac text): save the file with LF or CRLF line ends",
        ));
    }
    if !header.contains(',') {
        not_other_separators(header, h_ln)?;
    }
    let cells: Vec<&str> = header.split(',').collect();
    let mut roles = Vec::with_capacity(cells.len());
    let mut any_recognised = false;
    for cell in &cells {
        let r = column(cell).map_err(|m| err(Some(h_ln), Some(cell.trim()), m))?;
        any_recognised |= r.is_some();
        roles.push(r);
    }
    if !any_recognised || cells.len() < 2 {
        return parse_epa(name, text);
    }
    let cols = Columns::of(&roles, &cells, h_ln)?;
    let names: Vec<String> = cells
        .iter()
        .map(|c| c.trim().trim_matches('"').to_string())
        .collect();
    let mut rows = Rows::default();
    // One buffer for every row's fields (no allocation per row).
    let mut fields: Vec<&str> = Vec::with_capacity(cells.len());
    for (idx, line) in lines {
        fields.clear();
        fields.extend(line.split(','));
        rows.row(&cols, &names, &fields, idx + 1)?;
    }
    let Rows { t, v, g, xs, ys } = rows;
    finish(name, t, v, g, cols.ix.map(|_| (xs, ys)))
}

/// A header without commas that is separated by semicolons, tabs or bars is refused with
/// what cabin reads (a tab-separated header naming no column may still be the EPA's text).
fn not_other_separators(header: &str, h_ln: usize) -> Result<(), CycleError> {
    for (sep, what) in [(';', "semicolons"), ('\t', "tabs"), ('|', "bars")] {
        if header.contains(sep)
            && (sep != '\t'
                || header
                    .split('\t')
                    .any(|c| column(c).is_ok_and(|r| r.is_some())))
        {
            return Err(err(
                Some(h_ln),
                None,
                format!(
                    "the columns are separated by {what}: cabin reads comma-separated \
                     columns with `.` as the decimal point (e.g. `time_s,speed_mps`)"
                ),
            ));
        }
    }
    Ok(())
}

/// Where each role's column is (time and speed required; x and y both or neither), with
/// each column's unit factor.
struct Columns {
    it: usize,
    iv: usize,
    ig: Option<usize>,
    ix: Option<usize>,
    iy: Option<usize>,
    factors: Vec<f64>,
}

impl Columns {
    /// The columns of the header `cells` (at line `h_ln`) by their `roles`: one per role
    /// (a second one would be ignored silently).
    fn of(
        roles: &[Option<(Role, f64)>],
        cells: &[&str],
        h_ln: usize,
    ) -> Result<Columns, CycleError> {
        for (i, r) in roles.iter().enumerate() {
            if let Some((role, _)) = r
                && let Some(j) = roles[..i]
                    .iter()
                    .position(|q| q.map(|q| q.0) == Some(*role))
            {
                return Err(err(
                    Some(h_ln),
                    Some(cells[i].trim()),
                    format!(
                        "a second {role:?} column (column {}; `{}` is column {}): give each once",
                        i + 1,
                        cells[j].trim(),
                        j + 1
                    )
                    .to_lowercase(),
                ));
            }
        }
        let find = |role: Role| roles.iter().position(|r| r.map(|r| r.0) == Some(role));
        let it = find(Role::Time).ok_or_else(|| {
            err(
                Some(h_ln),
                None,
                "missing column: no time column (e.g. `time_s`)",
            )
        })?;
        let iv = find(Role::Speed).ok_or_else(|| {
            err(
                Some(h_ln),
                None,
                "missing column: no speed column (e.g. `speed_mps`)",
            )
        })?;
        let (ix, iy) = (find(Role::X), find(Role::Y));
        if ix.is_some() != iy.is_some() {
            return Err(err(
                Some(h_ln),
                None,
                "missing column: give both `x_m` and `y_m` or neither",
            ));
        }
        Ok(Columns {
            it,
            iv,
            ig: find(Role::Grade),
            ix,
            iy,
            factors: roles
                .iter()
                .map(|r| r.map(|r| r.1).unwrap_or(1.0))
                .collect(),
        })
    }
}

/// The rows read so far: time, s; speed, m/s; grade; position, m.
#[derive(Default)]
struct Rows {
    t: Vec<f64>,
    v: Vec<f64>,
    g: Vec<f64>,
    xs: Vec<f64>,
    ys: Vec<f64>,
}

impl Rows {
    /// The row at line `ln` split into `fields`: as many as the header's `names`, each
    /// value a finite number within its bounds.
    fn row(
        &mut self,
        c: &Columns,
        names: &[String],
        fields: &[&str],
        ln: usize,
    ) -> Result<(), CycleError> {
        if self.t.len() >= MAX_ROWS {
            return Err(err(
                Some(ln),
                None,
                format!("too many rows: a cycle may have at most {MAX_ROWS}"),
            ));
        }
        if fields.len() > names.len() {
            return Err(err(
                Some(ln),
                None,
                format!(
                    "{} fields where the header has {}: a decimal comma (`1,5`)? cabin reads \
                     `.` as the decimal point",
                    fields.len(),
                    names.len()
                ),
            ));
        }
        if fields.len() < names.len() {
            return Err(err(
                Some(ln),
                names.get(fields.len()).map(String::as_str),
                format!(
                    "missing field: expected {} fields, found {}",
                    names.len(),
                    fields.len()
                ),
            ));
        }
        let num = |i: usize| -> Result<f64, CycleError> {
            let s = fields[i].trim().trim_matches('"');
            let x: f64 = s.parse().map_err(|_| {
                err(
                    Some(ln),
                    Some(&names[i]),
                    format!("`{}` is not a number", crate::check::excerpt(s)),
                )
            })?;
            if !x.is_finite() {
                return Err(err(
                    Some(ln),
                    Some(&names[i]),
                    format!("`{}` is not a finite number", crate::check::excerpt(s)),
                ));
            }
            Ok(x)
        };
        let ti = num(c.it)? * c.factors[c.it];
        let vi = num(c.iv)? * c.factors[c.iv];
        let (it, iv) = (&names[c.it], &names[c.iv]);
        push_row(&mut self.t, &mut self.v, ti, vi, ln, it, iv)?;
        // A value past `limit` in magnitude is refused, naming its column.
        let within = |i: usize, limit: f64, what: &str| -> Result<f64, CycleError> {
            let x = num(i)? * c.factors[i];
            if x.abs() > limit {
                return Err(err(
                    Some(ln),
                    Some(&names[i]),
                    format!("{what} {} is beyond ±{}", shown(x), shown(limit)),
                ));
            }
            Ok(x)
        };
        if let Some(i) = c.ig {
            self.g.push(within(i, MAX_GRADE, "grade (rise over run)")?);
        }
        if let (Some(a), Some(b)) = (c.ix, c.iy) {
            self.xs.push(within(a, MAX_XY_M, "position, m,")?);
            self.ys.push(within(b, MAX_XY_M, "position, m,")?);
        }
        Ok(())
    }
}

fn push_row(
    t: &mut Vec<f64>,
    v: &mut Vec<f64>,
    ti: f64,
    vi: f64,
    ln: usize,
    tn: &str,
    vn: &str,
) -> Result<(), CycleError> {
    if ti < 0.0 {
        return Err(err(
            Some(ln),
            Some(tn),
            format!("negative time {}", shown(ti)),
        ));
    }
    if ti > MAX_RUN_S {
        return Err(err(
            Some(ln),
            Some(tn),
            format!(
                "time {} s is past the longest run, {} s",
                shown(ti),
                shown(MAX_RUN_S)
            ),
        ));
    }
    if vi < 0.0 {
        return Err(err(
            Some(ln),
            Some(vn),
            format!("negative speed {}", shown(vi)),
        ));
    }
    if vi > MAX_SPEED_MPS {
        return Err(err(
            Some(ln),
            Some(vn),
            format!(
                "speed {} m/s is faster than {MAX_SPEED_MPS} m/s ({} km/h): is the unit right?",
                shown(vi),
                MAX_SPEED_MPS * 3.6
            ),
        ));
    }
    if let Some(&last) = t.last() {
        if ti == last {
            return Err(err(
                Some(ln),
                Some(tn),
                format!("duplicate time {ti} s (the previous row has it too)"),
            ));
        }
        if ti < last {
            return Err(err(
                Some(ln),
                Some(tn),
                format!("time goes backwards: {ti} s after {last} s"),
            ));
        }
        if let Some(&lv) = v.last() {
            let a = (vi - lv) / (ti - last);
            if a.abs() > super::MAX_ACCEL_MPS2 {
                return Err(err(
                    Some(ln),
                    Some(vn),
                    format!(
                        "the speed changes from {} to {} m/s in {} s: {} m/s², past the 6 g \
                         no car reaches; are the times in seconds and the speeds in the \
                         header's unit?",
                        crate::check::rounded(lv),
                        crate::check::rounded(vi),
                        crate::check::rounded(ti - last),
                        crate::check::rounded(a)
                    ),
                ));
            }
        }
    }
    t.push(ti);
    v.push(vi);
    Ok(())
}

fn finish(
    name: &str,
    mut t: Vec<f64>,
    v: Vec<f64>,
    g: Vec<f64>,
    xy: Option<(Vec<f64>, Vec<f64>)>,
) -> Result<Cycle, CycleError> {
    if t.len() < 2 {
        return Err(err(
            None,
            None,
            format!("needs at least two rows of data, found {}", t.len()),
        ));
    }
    // A trace that starts later than 0 is shifted to start at 0.
    let t0 = t[0];
    if t0 != 0.0 {
        for x in &mut t {
            *x -= t0;
        }
    }
    let mut c = Cycle::new(name, t, v);
    c.grade = g;
    c.xy_m = xy;
    Ok(c)
}

/// The EPA's schedule text: up to two header lines (the schedule's name, then the columns
/// with the speed's unit: `Test Time, secs<TAB>Target Speed, mph`), then `seconds<TAB>speed`
/// rows. A file without a header says no unit and is refused.
fn parse_epa(name: &str, text: &str) -> Result<Cycle, CycleError> {
    let mut body = text
        .lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty())
        .peekable();
    // The header lines: those before the first line that starts with a number.
    let starts_with_number = |l: &str| {
        l.split(['\t', ' ', ','])
            .find(|f| !f.trim().is_empty())
            .is_some_and(|f| f.trim().parse::<f64>().is_ok())
    };
    let mut header: Vec<(usize, &str)> = Vec::new();
    while let Some(&(i, l)) = body.peek() {
        if starts_with_number(l) {
            break;
        }
        if header.len() == 2 {
            return Err(no_epa_header());
        }
        header.push((i, l));
        body.next();
    }
    if header.is_empty() {
        return Err(no_epa_header());
    }
    let (unit, factor) = epa_speed_unit(&header)?;
    let mut t = Vec::new();
    let mut v = Vec::new();
    for (idx, line) in body {
        let ln = idx + 1;
        if t.len() >= MAX_ROWS {
            return Err(err(
                Some(ln),
                None,
                format!("too many rows: a cycle may have at most {MAX_ROWS}"),
            ));
        }
        let (ti, vi) = epa_row(line, ln, unit)?;
        push_row(&mut t, &mut v, ti, vi * factor, ln, "seconds", unit)?;
    }
    if t.is_empty() {
        return Err(no_epa_header());
    }
    finish(name, t, v, Vec::new(), None)
}

/// The error for a text that is neither a CSV with a header nor the EPA's text.
fn no_epa_header() -> CycleError {
    err(
        Some(1),
        None,
        "no recognised header: expected CSV columns such as `time_s,speed_mps` (units in \
         the names) or the EPA's header lines (the schedule's name, then `Test Time, secs` \
         and `Target Speed, mph`) before seconds and speeds",
    )
}

/// The speed's unit and its factor to m/s, from the EPA header's words.
fn epa_speed_unit(header: &[(usize, &str)]) -> Result<(&'static str, f64), CycleError> {
    let words: String = header
        .iter()
        .map(|(_, l)| l.to_ascii_lowercase())
        .collect::<Vec<_>>()
        .join(" ");
    let has = |u: &str| {
        words
            .split(|c: char| !(c.is_ascii_alphanumeric() || c == '/'))
            .any(|w| w == u)
    };
    if has("mph") {
        Ok(("mph", 0.447_04))
    } else if has("km/h") || has("kph") || has("kmh") {
        Ok(("km/h", 1.0 / 3.6))
    } else if has("m/s") || has("mps") {
        Ok(("m/s", 1.0))
    } else {
        let (i, _) = *header.last().unwrap_or(&(0, ""));
        Err(err(
            Some(i + 1),
            None,
            "the header names no speed unit: write `mph`, `km/h` or `m/s` in it",
        ))
    }
}

/// One EPA row at line `ln`: seconds and the speed in `unit` (not yet converted).
fn epa_row(line: &str, ln: usize, unit: &str) -> Result<(f64, f64), CycleError> {
    let f: Vec<&str> = line
        .split(['\t', ' ', ','])
        .filter(|s| !s.trim().is_empty())
        .collect();
    if f.len() != 2 {
        return Err(err(
            Some(ln),
            None,
            format!(
                "expected seconds and {unit}, found {} fields{}",
                f.len(),
                if f.len() > 2 {
                    " (a decimal comma? the decimal point is `.`)"
                } else {
                    ""
                }
            ),
        ));
    }
    let parse = |s: &str, field: &str| -> Result<f64, CycleError> {
        let x: f64 = s.trim().parse().map_err(|_| {
            err(
                Some(ln),
                Some(field),
                format!("`{}` is not a number", crate::check::excerpt(s.trim())),
            )
        })?;
        if !x.is_finite() {
            return Err(err(
                Some(ln),
                Some(field),
                format!(
                    "`{}` is not a finite number",
                    crate::check::excerpt(s.trim())
                ),
            ));
        }
        Ok(x)
    };
    Ok((parse(f[0], "seconds")?, parse(f[1], unit)?))
}

#[cfg(test)]
mod tests {

    use super::*;

    /// Line ends (LF, CRLF, a last CR), blank lines of spaces and tabs, the columns in either
    /// order and decimals without a leading or trailing digit, as written.
    #[test]
    fn line_ends_blank_lines_and_column_order() {
        for (text, t, v) in [
            (
                "time_s,speed_mps\r\n0,0\r\n1,2.5\r\n2,3\r",
                &[0.0, 1.0, 2.0][..],
                &[0.0, 2.5, 3.0][..],
            ),
            (
                "time_s,speed_mps\n0,0\n\n  \t \n1,2.5\r\n \r\n2,-0\n\n",
                &[0.0, 1.0, 2.0],
                &[0.0, 2.5, 0.0],
            ),
            (
                "speed_mps,time_s\n0,0\n2.25,1\n3,2",
                &[0.0, 1.0, 2.0],
                &[0.0, 2.25, 3.0],
            ),
            (
                "time_s,speed_mps\n0,0\n1,.5\n2,5.\n3,0.000001\n",
                &[0.0, 1.0, 2.0, 3.0],
                &[0.0, 0.5, 5.0, 1e-6],
            ),
        ] {
            let c = parse("e", text).unwrap();
            assert_eq!((&c.time_s[..], &c.speed_mps[..]), (t, v), "{text:?}");
        }
    }

    fn e(text: &str) -> String {
        parse("x", text).unwrap_err().to_string()
    }

    #[test]
    fn unit_headers() {
        let a = parse("a", "time_s,speed_mps\n0,0\n1,10\n").unwrap();
        let b = parse("b", "Time [s],Speed [km/h]\n0,0\n1,36\n").unwrap();
        let c = parse("c", "time (s), speed (mph)\n0,0\n1,22.369362920544\n").unwrap();
        let d = parse("d", "time_s,speed_kmh,grade\n0,0,0\n1,36,0.02\n").unwrap();
        for k in [&a, &b, &c, &d] {
            assert!((k.speed_mps[1] - 10.0).abs() < 1e-9, "{}", k.name);
        }
        assert_eq!(d.grade, vec![0.0, 0.02]);
        let xy = parse("xy", "time_s,speed_mps,x_m,y_m\n0,0,0,0\n1,1,1,0\n").unwrap();
        assert_eq!(xy.xy_m.unwrap().0, vec![0.0, 1.0]);
    }

    #[test]
    fn fastsim_formats() {
        let v3 = parse(
            "v3",
            "time_seconds,speed_meters_per_second,grade\n0,0,0\n1,2,0\n",
        )
        .unwrap();
        assert_eq!(v3.speed_mps, vec![0.0, 2.0]);
        let v2 = parse(
            "v2",
            "cycSecs,cycMps,cycGrade,cycRoadType\n0,0,0,0\n1,3,0,0\n",
        )
        .unwrap();
        assert_eq!(v2.speed_mps, vec![0.0, 3.0]);
    }

    #[test]
    fn epa_text() {
        let t = "EPA SC03 Driving Schedule\nTest Time, secs\tTarget Speed, mph\n0\t0.0\n1\t0.0\n2\t10.0\n";
        let c = parse("sc03", t).unwrap();
        assert_eq!(c.time_s, vec![0.0, 1.0, 2.0]);
        assert!((c.speed_mps[2] - 4.4704).abs() < 1e-12);
    }

    /// The EPA's layout by what its header says: one or two header lines, the unit from the
    /// header; no header (no unit) is refused rather than read as mph.
    #[test]
    fn epa_headers_give_the_unit() {
        let one = parse("a", "Time secs\tSpeed km/h\n0\t0\n1\t36\n2\t72\n").unwrap();
        assert_eq!(one.time_s, vec![0.0, 1.0, 2.0]);
        assert_eq!(one.speed_mps, vec![0.0, 10.0, 20.0]);
        let two = parse("b", "Some schedule\nseconds\tm/s\n5\t0\n6\t3\n").unwrap();
        assert_eq!(
            (two.time_s.clone(), two.speed_mps),
            (vec![0.0, 1.0], vec![0.0, 3.0])
        );
        let m = e("0\t0\n1\t10\n2\t20\n");
        assert!(
            m.contains("line 1") && m.contains("no recognised header"),
            "{m}"
        );
        let m = e("EPA X\nTime, secs\tSpeed\n0\t0\n1\t10\n");
        assert!(m.contains("line 2") && m.contains("no speed unit"), "{m}");
        let m = e("EPA X\nsecs\tmph\n0\t0\n1\t10,5\n");
        assert!(m.contains("line 4") && m.contains("decimal comma"), "{m}");
    }

    /// Files that are not what they seem are refused with what was found.
    #[test]
    fn separators_duplicates_and_decimal_commas_are_named() {
        let m = e("time_s;speed_mps\n0;0\n1;5\n");
        assert!(m.contains("line 1") && m.contains("semicolons"), "{m}");
        let m = e("time_s\tspeed_mps\n0\t0\n1\t5\n");
        assert!(m.contains("tabs"), "{m}");
        let m = e("time_s,speed_mps\r0,0\r1,5\r");
        assert!(m.contains("CR only"), "{m}");
        let m = e("time_s,speed_mps\n0,0\n1,2,5\n");
        assert!(m.contains("line 3") && m.contains("decimal comma"), "{m}");
        let m = e("time_s,speed_mps,speed_kmh\n0,0,0\n1,2,7.2\n");
        assert!(
            m.contains("line 1") && m.contains("`speed_kmh`") && m.contains("second speed"),
            "{m}"
        );
        let m = e("time_s,speed_mps,t_s\n0,0,0\n1,2,1\n");
        assert!(
            m.contains("second time") && m.contains("`time_s` is column 1"),
            "{m}"
        );
    }

    #[test]
    fn bom_and_crlf_are_read() {
        let c = parse("b", "\u{feff}time_s,speed_mps\r\n0,0\r\n1,5\r\n").unwrap();
        assert_eq!(c.speed_mps, vec![0.0, 5.0]);
    }

    #[test]
    fn bad_input_names_line_and_field() {
        assert!(e("").contains("empty file"));
        assert!(e("\n\n").contains("empty file"));
        let m = e("time_s,speed_mps\n0,0\n1,5\n1,6\n");
        assert!(
            m.contains("line 4") && m.contains("time_s") && m.contains("duplicate"),
            "{m}"
        );
        let m = e("time_s,speed_mps\n0,0\n2,5\n1,6\n");
        assert!(m.contains("line 4") && m.contains("backwards"), "{m}");
        let m = e("time_s,speed_mps\n0,0\n1,-5\n");
        assert!(
            m.contains("line 3") && m.contains("speed_mps") && m.contains("negative"),
            "{m}"
        );
        let m = e("time_s,speed_mps\n0,0\n1,NaN\n");
        assert!(m.contains("line 3") && m.contains("finite"), "{m}");
        // A jump no car makes (times in ms read as s: 50,000 m/s²), named by its line; a
        // Formula 1 car's 5 g braking passes.
        let m = e("time_s,speed_mps\n0,0\n0.0001,5\n0.0002,0\n");
        assert!(
            m.contains("line 3") && m.contains("speed_mps") && m.contains("past the 6 g"),
            "{m}"
        );
        assert!(parse("f1", "time_s,speed_mps\n0,80\n1,31\n2,31\n").is_ok());
        let m = e("time_s,speed_mps\n0,0\n1,abc\n");
        assert!(
            m.contains("line 3") && m.contains("`abc` is not a number"),
            "{m}"
        );
        let m = e("time_s,speed_mps\n0,0\n1\n");
        assert!(m.contains("line 3") && m.contains("missing field"), "{m}");
        let m = e("time_s,grade\n0,0\n1,0\n");
        assert!(m.contains("line 1") && m.contains("no speed column"), "{m}");
        let m = e("time_s,speed [furlong/fortnight]\n0,0\n");
        assert!(
            m.contains("line 1") && m.contains("unknown unit `furlong/fortnight`"),
            "{m}"
        );
        let m = e("time_s,speed\n0,0\n");
        assert!(m.contains("names no unit"), "{m}");
        let m = e("hello,world\nfoo,bar\nbaz,qux\n");
        assert!(
            m.contains("line 1") && m.contains("no recognised header"),
            "{m}"
        );
        let m = e("time_s,speed_mps\n0,0\n");
        assert!(m.contains("at least two rows"), "{m}");
    }

    #[test]
    fn more_rows_than_the_limit_are_refused() {
        let mut s = String::from("time_s,speed_mps\n");
        s.reserve(MAX_ROWS * 12 + 64);
        for i in 0..=MAX_ROWS {
            s.push_str(itoa::Buffer::new().format(i));
            s.push_str(",1\n");
        }
        let m = e(&s);
        assert!(
            m.contains(&format!("line {}", MAX_ROWS + 2)) && m.contains("too many rows"),
            "{m}"
        );
    }
}
