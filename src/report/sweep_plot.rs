//! `cabin sweep plot`: a summary figure of a sweep's CSV — a quantity (by default the HVAC's
//! energy) against one numeric grid dimension, one line per value of the others chosen (by
//! default cycle and climate), each point the mean over the runs that share it.

use crate::output::rfc4180::{self, Records};
use crate::report::svg::{self, Series};
use std::collections::BTreeMap;
use std::io::BufReader;
use std::path::Path;

/// The HVAC's energy: what the compressor, the blower and an electric heater draw, kJ.
pub const HVAC_ENERGY: &str = "e_compressor_kj+e_blower_kj+e_heater_elec_kj";

pub struct PlotOptions {
    /// The x axis: a numeric column (a grid dimension such as `ambient.t_c`), or `month`: the
    /// month of `weather.start` (a sweep over weather dates).
    pub x: String,
    /// The y axis: a column or a sum of columns `a+b+c`.
    pub y: String,
    /// Columns whose values make the lines (e.g. `cycle`, `climate`).
    pub by: Vec<String>,
}

/// The lines of a plot by their name.
pub type Lines = BTreeMap<String, Vec<(f64, f64)>>;

/// What a plot's title must say besides its lines: the grid dimensions (dotted keys) neither
/// the x axis nor a line, which each point's mean is taken over when they take more than one
/// value, and the `by` columns that are empty in every row (no climate in the sweep).
#[derive(Debug, Default, PartialEq)]
pub struct Over {
    pub averaged: Vec<String>,
    pub empty_by: Vec<String>,
}

/// Lines of `(x, mean y)` by the `by` columns' values, read from a sweep CSV in one pass
/// (memory: one sum per distinct line and x, not per row).
pub fn lines(p: &Path, o: &PlotOptions) -> Result<Lines, String> {
    Ok(lines_over(p, o)?.0)
}

/// [`lines`], and what the means are taken over ([`Over`]).
pub fn lines_over(p: &Path, o: &PlotOptions) -> Result<(Lines, Over), String> {
    // A Parquet output is read from its CSV journal.
    let journal;
    let p = if super::sweep_parquet::is_parquet(p) {
        journal = super::sweep_parquet::journal(p);
        journal.as_path()
    } else {
        p
    };
    let shown = p.display();
    let f = std::fs::File::open(p).map_err(|e| format!("{shown}: {e}"))?;
    // Records, not lines: a quoted cycle file name may hold a line end (RFC 4180).
    let mut rows = Records::new(BufReader::new(f));
    let head = rows
        .next()
        .ok_or_else(|| format!("{shown}: empty"))?
        .map_err(|e| format!("{shown}: {e}"))?;
    let head = rfc4180::split(&head.text).ok_or_else(|| format!("{shown}:1: not a header"))?;
    let cols: Vec<&str> = head.iter().map(String::as_str).collect();
    let col = |k: &str| {
        cols.iter().position(|c| *c == k).ok_or_else(|| {
            format!(
                "{shown}: no column `{k}` (columns: {})",
                cols.iter().take(12).copied().collect::<Vec<_>>().join(", ") + ", …"
            )
        })
    };
    // `month`: the month of a weather grid's start (`weather.start`, MM-DDTHH:MM).
    let (ix, month) = match col(&o.x) {
        Ok(i) => (i, false),
        Err(_) if o.x == "month" => (col("weather.start")?, true),
        Err(e) => return Err(e),
    };
    let iy: Vec<usize> =
        o.y.split('+')
            .map(|k| col(k.trim()))
            .collect::<Result<_, _>>()?;
    let iby: Vec<usize> = o.by.iter().map(|k| col(k)).collect::<Result<_, _>>()?;
    // The grid's other dimensions (their columns are the dotted keys; the summary's are not)
    // and the values each takes; whether each `by` column has any value.
    let mut others: BTreeMap<usize, std::collections::BTreeSet<String>> = cols
        .iter()
        .enumerate()
        .filter(|(k, c)| c.contains('.') && *k != ix && !iby.contains(k))
        .map(|(k, _)| (k, Default::default()))
        .collect();
    let mut by_given = vec![false; iby.len()];
    // (line, x as bits) -> (sum, n); x kept as its bits so equal values meet exactly.
    let mut acc: BTreeMap<(String, u64), (f64, f64, usize)> = BTreeMap::new();
    for r in rows {
        let r = r.map_err(|e| format!("{shown}: {e}"))?;
        let line_no = r.line;
        let fields = rfc4180::split(&r.text).unwrap_or_default();
        let f: Vec<&str> = fields.iter().map(String::as_str).collect();
        if f.len() != cols.len() {
            return Err(format!("{shown}:{line_no}: not a whole row"));
        }
        let num = |k: usize| -> Result<f64, String> {
            f[k].parse::<f64>().map_err(|_| {
                format!(
                    "{shown}:{line_no}: column `{}` = `{}` is not a number",
                    cols[k], f[k]
                )
            })
        };
        let x = if month {
            f[ix]
                .get(..2)
                .and_then(|m| m.parse::<f64>().ok())
                .ok_or_else(|| {
                    format!(
                        "{shown}:{line_no}: weather.start = `{}` is not MM-DDTHH:MM",
                        f[ix]
                    )
                })?
        } else {
            num(ix)?
        };
        // An empty field is no value (a fuel figure on an EV row, a time to comfort never
        // reached): in a sum it adds nothing (an ICE's electric heater), but a row with none
        // of the terms has no y and is left out of the mean, not drawn as 0.
        let mut y = 0.0;
        let mut given = false;
        for &k in &iy {
            if !f[k].is_empty() {
                y += num(k)?;
                given = true;
            }
        }
        if !given {
            continue;
        }
        for (k, seen) in others.iter_mut() {
            if seen.len() < 2 && !seen.contains(f[*k]) {
                seen.insert(f[*k].to_string());
            }
        }
        for (g, &k) in by_given.iter_mut().zip(&iby) {
            *g |= !f[k].is_empty();
        }
        let name = iby
            .iter()
            .map(|&k| f[k].rsplit('/').next().unwrap_or(f[k]))
            .filter(|s| !s.is_empty())
            .collect::<Vec<_>>()
            .join(" ");
        let e = acc.entry((name, x.to_bits())).or_insert((x, 0.0, 0));
        e.1 += y;
        e.2 += 1;
    }
    let mut out: BTreeMap<String, Vec<(f64, f64)>> = BTreeMap::new();
    for ((name, _), (x, sum, n)) in acc {
        out.entry(name).or_default().push((x, sum / n as f64));
    }
    for pts in out.values_mut() {
        pts.sort_by(|a, b| a.0.total_cmp(&b.0));
    }
    let over = Over {
        averaged: others
            .iter()
            .filter(|(_, seen)| seen.len() > 1)
            .map(|(k, _)| cols[*k].to_string())
            .collect(),
        empty_by: o
            .by
            .iter()
            .zip(&by_given)
            .filter(|(_, g)| !**g)
            .map(|(b, _)| b.clone())
            .collect(),
    };
    Ok((out, over))
}

/// The figure as SVG.
pub fn figure(p: &Path, o: &PlotOptions) -> Result<String, String> {
    let (lines, over) = lines_over(p, o)?;
    if lines.is_empty() {
        return Err(format!(
            "{}: no rows to plot (none has a value of {})",
            p.display(),
            o.y
        ));
    }
    let series: Vec<Series> = lines
        .iter()
        .enumerate()
        .map(|(i, (name, pts))| Series {
            name: if name.is_empty() {
                "all".into()
            } else {
                name.clone()
            },
            points: pts,
            dashed: i >= 10,
            color: i,
        })
        .collect();
    let y_label = if o.y == HVAC_ENERGY {
        "HVAC energy (compressor + blower + electric heater), kJ".to_string()
    } else {
        format!("{}, mean over the runs", o.y)
    };
    // The title names the lines' columns that have values (a sweep without climates is not
    // "by cycle and climate") and what each point averages over (userpass10 #27: ICE and EV
    // runs were averaged into one line without a word).
    let named: Vec<&str> =
        o.by.iter()
            .filter(|b| !over.empty_by.contains(b))
            .map(String::as_str)
            .collect();
    let mut by = if named.is_empty() {
        String::new()
    } else {
        format!(" by {}", named.join(" and "))
    };
    if !over.averaged.is_empty() {
        by += &format!(", mean over {}", over.averaged.join(" and "));
    }
    Ok(svg::line_chart(
        &format!("{}{by}", y_label.split(',').next().unwrap_or("")),
        &o.x,
        &y_label,
        &series,
    ))
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::PathBuf;

    /// `text` written as `s.csv` in a fresh folder of its own: the folder and the file.
    fn sweep_csv(tag: &str, text: &str) -> (PathBuf, PathBuf) {
        let d = std::env::temp_dir().join(format!("cabin-plot-{tag}-{}", std::process::id()));
        std::fs::create_dir_all(&d).unwrap();
        let p = d.join("s.csv");
        std::fs::write(&p, text).unwrap();
        (d, p)
    }

    #[test]
    fn means_by_line_and_x() {
        let (d, p) = sweep_csv(
            "means",
            "run,cycle,climate,ambient.t_c,e_a,e_b,grid,runs,shard\n\
             1,udds,,30,1,2,g,4,0/1\n\
             2,udds,,30,3,,g,4,0/1\n\
             3,udds,,35,5,1,g,4,0/1\n\
             4,cycles/x.csv,,30,10,0,g,4,0/1\n",
        );
        let o = PlotOptions {
            x: "ambient.t_c".into(),
            y: "e_a+e_b".into(),
            by: vec!["cycle".into(), "climate".into()],
        };
        let l = lines(&p, &o).unwrap();
        // udds at 30: (1+2 + 3+0)/2 = 3; at 35: 6. x.csv at 30: 10 (the path's file name).
        assert_eq!(l["udds"], vec![(30.0, 3.0), (35.0, 6.0)]);
        assert_eq!(l["x.csv"], vec![(30.0, 10.0)]);
        // No climate in any row: the title does not say "and climate".
        let (_, over) = lines_over(&p, &o).unwrap();
        assert_eq!(
            over,
            Over {
                averaged: vec![],
                empty_by: vec!["climate".into()]
            }
        );
        let _ = std::fs::remove_dir_all(&d);
    }

    /// A grid dimension that is neither the x axis nor a line is averaged over, and the
    /// title says so (ICE and EV runs made one line without a word, userpass10 #27); one
    /// that takes a single value is not named.
    #[test]
    fn what_the_points_average_over_is_named() {
        let (d, p) = sweep_csv(
            "over",
            "run,cycle,climate,ambient.t_c,vehicle.powertrain,sun.enabled,e_a\n\
             1,udds,,30,ice,true,1\n\
             2,udds,,30,ev,true,3\n",
        );
        let o = PlotOptions {
            x: "ambient.t_c".into(),
            y: "e_a".into(),
            by: vec!["cycle".into()],
        };
        let (l, over) = lines_over(&p, &o).unwrap();
        assert_eq!(l["udds"], vec![(30.0, 2.0)]);
        assert_eq!(over.averaged, vec!["vehicle.powertrain".to_string()]);
        let svg = figure(&p, &o).unwrap();
        assert!(
            svg.contains("by cycle, mean over vehicle.powertrain"),
            "{svg}"
        );
        let by_both = PlotOptions {
            by: vec!["cycle".into(), "vehicle.powertrain".into()],
            ..o
        };
        assert!(lines_over(&p, &by_both).unwrap().1.averaged.is_empty());
        let _ = std::fs::remove_dir_all(&d);
    }

    #[test]
    fn a_row_without_the_value_is_left_out_not_drawn_as_zero() {
        // time_to_comfort_s is empty for a run that never reached comfort: drawn as 0 s, a
        // line said "comfortable at once" for runs that never were.
        let (d, p) = sweep_csv(
            "empty",
            "run,cycle,climate,ambient.t_c,time_to_comfort_s,grid,runs,shard\n\
             1,udds,,25,37,g,4,0/1\n\
             2,udds,,25,,g,4,0/1\n\
             3,udds,,30,,g,4,0/1\n\
             4,lap,,25,,g,4,0/1\n",
        );
        let o = PlotOptions {
            x: "ambient.t_c".into(),
            y: "time_to_comfort_s".into(),
            by: vec!["cycle".into()],
        };
        let l = lines(&p, &o).unwrap();
        // udds at 25: the one run that has it, 37 s; at 30 and the lap: no point.
        assert_eq!(l["udds"], vec![(25.0, 37.0)]);
        assert!(!l.contains_key("lap"), "{l:?}");
        let only_lap = d.join("lap.csv");
        std::fs::write(
            &only_lap,
            "run,cycle,climate,ambient.t_c,time_to_comfort_s,grid,runs,shard\n\
             1,lap,,25,,g,1,0/1\n",
        )
        .unwrap();
        let e = figure(&only_lap, &o).unwrap_err();
        assert!(e.contains("none has a value of time_to_comfort_s"), "{e}");
        let _ = std::fs::remove_dir_all(&d);
    }

    #[test]
    fn by_month_and_city() {
        let d = std::env::temp_dir().join(format!("cabin-plot-month-{}", std::process::id()));
        std::fs::create_dir_all(&d).unwrap();
        let p = d.join("w.csv");
        std::fs::write(
            &p,
            "run,cycle,climate,weather.file,weather.start,e_a,grid,runs,shard\n\
             1,udds,,w/chicago.epw,01-15T08:00,4,g,4,0/1\n\
             2,udds,,w/chicago.epw,01-20T17:00,6,g,4,0/1\n\
             3,udds,,w/chicago.epw,07-15T08:00,1,g,4,0/1\n\
             4,udds,,w/phoenix.epw,07-15T08:00,9,g,4,0/1\n",
        )
        .unwrap();
        let o = PlotOptions {
            x: "month".into(),
            y: "e_a".into(),
            by: vec!["weather.file".into()],
        };
        let l = lines(&p, &o).unwrap();
        assert_eq!(l["chicago.epw"], vec![(1.0, 5.0), (7.0, 1.0)]);
        assert_eq!(l["phoenix.epw"], vec![(7.0, 9.0)]);
        let _ = std::fs::remove_dir_all(&d);
    }
}
