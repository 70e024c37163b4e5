//! The psychrometric chart of the variants' cabin and vent states.

use super::*;

/// The psychrometric chart: each variant's cabin (solid) and vent (dashed) states over the
/// run, from a hollow start marker to a filled end marker; the ambient state; RH lines cut
/// where they leave the chart, each labelled at its end.
pub(super) fn psychrometric(res: &CompareResult) -> (String, String, String) {
    let p_pa = res.results[0].summary_p_pa;
    let states: Vec<StateCurve> = res
        .results
        .iter()
        .enumerate()
        .flat_map(|(i, r)| {
            let t = &r.trace;
            let curve = |a: &[(f64, f64)], w: &[(f64, f64)]| -> Vec<(f64, f64)> {
                a.iter().zip(w).map(|(a, w)| (a.1, w.1 * 1e3)).collect()
            };
            [
                (i, "cabin", curve(&t.t_cabin, &t.w_cabin)),
                (i, "vent", curve(&t.t_vent, &t.w_vent)),
            ]
        })
        .collect();
    // The chart's extent: the states and the ambient, with a margin.
    let amb: Vec<(f64, f64)> = res
        .results
        .iter()
        .map(|r| {
            let t = r.context.t_amb_c;
            (t, psychro::w_from_rh(t, r.context.rh_amb, p_pa) * 1e3)
        })
        .collect();
    let pts = || states.iter().flat_map(|s| s.2.iter()).chain(amb.iter());
    let t_lo = pts().map(|p| p.0).fold(f64::INFINITY, f64::min).floor() - 3.0;
    let t_hi = pts().map(|p| p.0).fold(f64::NEG_INFINITY, f64::max).ceil() + 3.0;
    let w_hi = (pts().map(|p| p.1).fold(0.0, f64::max) * 1.25).max(8.0);
    let mut marks = Vec::new();
    let rh_lines: Vec<(f64, Vec<(f64, f64)>)> = [1.0, 0.8, 0.6, 0.4, 0.2]
        .iter()
        .map(|&rh| {
            let mut line = Vec::new();
            let n = 80;
            for k in 0..=n {
                let t = t_lo + (t_hi - t_lo) * k as f64 / n as f64;
                let w = psychro::w_from_rh(t, rh, p_pa) * 1e3;
                if w > w_hi {
                    // Cut where it leaves the chart (linear between the last two points).
                    if let Some(&(t0, w0)) = line.last() {
                        let f = (w_hi - w0) / (w - w0);
                        line.push((t0 + f * (t - t0), w_hi));
                    }
                    break;
                }
                line.push((t, w));
            }
            (rh, line)
        })
        .collect();
    // Each RH line's label at its end where it is free there, else further back along it.
    let labels: Vec<Label> = rh_lines
        .iter()
        .map(|(rh, line)| Label {
            at: line.iter().rev().step_by(3).copied().collect(),
            text: format!("{:.0} %", rh * 100.0),
            color: 9,
        })
        .collect();
    // One legend row for the RH family (each line carries its own label): five identical
    // grey "RH nn %" rows said nothing (userpass10 #24).
    let mut series: Vec<Series> = rh_lines
        .iter()
        .enumerate()
        .map(|(k, (_, pts))| Series {
            name: if k == 0 {
                "RH 20–100 % (labelled)".to_string()
            } else {
                String::new()
            },
            points: pts,
            dashed: true,
            color: 9,
        })
        .collect();
    for (i, label, pts) in &states {
        let name = &res.results[*i].variant.name;
        series.push(Series {
            name: format!("{name} {label}"),
            points: pts,
            dashed: *label == "vent",
            color: *i,
        });
        if let (Some(a), Some(b)) = (pts.first(), pts.last()) {
            // Every mark names its variant (two bare "vent" labels side by side could not be
            // told apart, userpass10 #24); marks on one spot share a label.
            let text = format!("{name} {label}");
            marks.push(Mark {
                x: a.0,
                y: a.1,
                label: text.clone(),
                color: *i,
                filled: false,
            });
            marks.push(Mark {
                x: b.0,
                y: b.1,
                label: text,
                color: *i,
                filled: true,
            });
        }
    }
    for (i, &(t, w)) in amb.iter().enumerate() {
        if i == 0
            || amb[..i]
                .iter()
                .all(|p| (p.0 - t).abs() + (p.1 - w).abs() > 1e-9)
        {
            marks.push(Mark {
                x: t,
                y: w,
                label: "ambient".into(),
                color: 7,
                filled: true,
            });
        }
    }
    let caption = "Psychrometric chart: cabin (solid) and vent (dashed) states, start ○ to end ●";
    (
        "psychrometric.svg".into(),
        caption.into(),
        line_chart_marked(
            caption,
            "dry bulb, °C",
            "W, g/kg dry air",
            &series,
            &marks,
            &labels,
        ),
    )
}
