//! The report page, report.html.

use super::*;

/// Text for HTML, in content and in (double-quoted) attributes alike: a variant's name or a cycle's
/// (`x" onerror="alert(1)`) cannot end an attribute or open a tag.
pub(super) fn html(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// A file name as a relative URL: percent-encoded but for the characters a path segment
/// takes as they are (RFC 3986 unreserved), so `#`, `?`, `%` or a space in a variant's name
/// still name its figure.
pub(super) fn url_path(name: &str) -> String {
    let mut out = String::new();
    for b in name.bytes() {
        if b.is_ascii_alphanumeric() || matches!(b, b'-' | b'.' | b'_' | b'~') {
            out.push(b as char);
        } else {
            out.push_str(&format!("%{b:02X}"));
        }
    }
    out
}

pub(super) fn report_html(
    cycle: &str,
    res: &CompareResult,
    figures: &[(String, String, String)],
) -> String {
    let mut o = String::new();
    let _ = writeln!(
        o,
        "<!doctype html>\n<meta charset=\"utf-8\">\n<title>cabin compare: {}</title>",
        html(cycle)
    );
    let _ = writeln!(
        o,
        "<style>body{{font-family:sans-serif;max-width:1000px;margin:2em auto;line-height:1.4}}\
         table{{border-collapse:collapse;margin:1em 0}}\
         th,td{{padding:2px 6px;border-bottom:1px solid #ddd}}\
         th{{text-align:left;background:#f3f3f3}}\
         td.n,th.n{{text-align:right;font-variant-numeric:tabular-nums;white-space:nowrap}}\
         td.w{{white-space:nowrap}}li{{margin:0.3em 0}}\
         img{{max-width:100%}}div.wide{{overflow-x:auto}}</style>"
    );
    let s0 = &res.results[0].summary;
    let _ = writeln!(o, "<h1>cabin compare — {}</h1>", html(cycle));
    if res.interrupted {
        let (at, differ) = res.stops();
        let _ = writeln!(
            o,
            "<p><b>Interrupted: the runs stopped early ({}); these numbers cover only what \
             ran{}.</b></p>",
            html(&at),
            if differ {
                ", and the variants stopped at different times: their totals cover different \
                 lengths of the cycle and do not compare"
            } else {
                ""
            }
        );
    }
    let _ = writeln!(
        o,
        "<p>The {} cycle ({:.0} s, {:.2} km), each variant run by <code>cabin play</code> with \
         its own settings on top of the same configuration.</p>",
        html(&s0.cycle),
        s0.duration_s,
        s0.distance_m / 1e3
    );
    // What changed most, first.
    let _ = writeln!(o, "<h2>What changed most</h2>");
    for p in verdict(res) {
        let mut lines = p.lines();
        if let Some(head) = lines.next() {
            let _ = writeln!(o, "<p><b>{}</b></p>\n<ul>", html(head));
        }
        for l in lines {
            let _ = writeln!(o, "<li>{}</li>", html(l));
        }
        let _ = writeln!(o, "</ul>");
    }
    // The run context.
    let _ = writeln!(
        o,
        "<h2>Run context</h2>\n<div class=wide><table>\n<tr><th></th><th>settings</th><th>powertrain</th><th>control</th><th>convection</th><th class=n>ambient</th><th>sun</th><th class=n>fan</th><th>AC</th><th>recirculation</th><th class=n>vents</th></tr>"
    );
    for r in &res.results {
        let c = &r.context;
        let on = |b: bool| if b { "on" } else { "off" };
        // Manual mode runs the dashboard's settings; any other mode runs its own: what it
        // ran is shown (means over the run), not the settings it does not use.
        let (fan, ac, recirc) = if r.summary.control_mode == "manual" {
            (
                format!("{:.3} kg/s", c.fan_kg_s),
                on(c.ac).to_string(),
                on(c.recirc).to_string(),
            )
        } else {
            let x = &r.trace.ran;
            (
                format!("ran {:.3} kg/s", x.fan_kg_s()),
                format!("ran {:.0} %", 100.0 * x.compressor_on()),
                format!("ran {:.0} %", 100.0 * x.recirc_frac()),
            )
        };
        let _ = writeln!(
            o,
            "<tr><td class=w><b>{}</b></td><td>{}</td><td>{}</td><td>{}</td><td>{}</td>\
             <td class=n>{:.1} °C, {:.0} % RH</td><td>{}</td><td class=n>{}</td><td class=w>{}</td><td class=w>{}</td><td class=n>{:.1} °C</td></tr>",
            html(&r.variant.name),
            html(&sets_text(&r.variant)),
            html(&r.summary.powertrain),
            html(&r.summary.control_mode),
            html(&r.summary.convection_model),
            c.t_amb_c,
            c.rh_amb * 100.0,
            on(c.sun),
            html(&fan),
            html(&ac),
            html(&recirc),
            r.trace.ran.t_vent_c()
        );
    }
    // In a box of the page's width that scrolls: with five variants the tables are wider
    // than the page, and would widen it (a scroll bar for the whole report, the text cut).
    let _ = writeln!(o, "</table></div>");
    let _ = writeln!(
        o,
        "<p>Fan, AC and recirculation are the settings in manual mode; in any other mode the \
         controller sets them, and \"ran\" shows what it ran: the mean blower flow, the share of the \
         time the compressor ran, the mean recirculated share of the intake. Vents: the mean air \
         temperature at the vents.</p>"
    );
    // The table.
    let _ = write!(
        o,
        "<h2>Numbers</h2>\n<div class=wide><table>\n<tr><th>quantity</th><th>unit</th>"
    );
    for r in &res.results {
        let _ = write!(o, "<th class=n>{}</th>", html(&r.variant.name));
    }
    let a = &res.results[0].variant.name;
    for r in &res.results[1..] {
        let _ = write!(
            o,
            "<th class=n>{}</th><th class=n>%</th>",
            html(&format!("{}−{a}", r.variant.name))
        );
    }
    let _ = writeln!(o, "</tr>");
    for row in &res.rows {
        let unit = unit_of(&row.metric);
        let name = row
            .metric
            .rsplit_once(", ")
            .map_or(row.metric.as_str(), |(n, _)| n);
        let _ = write!(o, "<tr><td>{}</td><td>{}</td>", html(name), html(unit));
        for i in 0..row.values.len() {
            let _ = write!(o, "<td class=n>{}</td>", row.shown(i, unit));
        }
        for i in 1..row.values.len() {
            let (d, pct) = diff(row, i);
            let _ = write!(o, "<td class=n>{d}</td><td class=n>{pct}</td>");
        }
        let _ = writeln!(o, "</tr>");
    }
    let _ = writeln!(o, "</table></div>");
    for (file, caption, _) in figures {
        let _ = writeln!(
            o,
            "<h2>{}</h2>\n<img src=\"{}\" alt=\"{}\">",
            html(caption),
            html(&url_path(file)),
            html(caption)
        );
    }
    o
}
