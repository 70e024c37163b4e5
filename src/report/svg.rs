//! Line charts as SVG: axes with ticks, one polyline per series, a legend. Plain text, no
//! fonts or rasteriser needed, identical bytes for identical data.

use std::fmt::Write;

/// Colours that stay apart on white and in print (Okabe–Ito).
const PALETTE: [&str; 10] = [
    "#0072B2", "#D55E00", "#009E73", "#CC79A7", "#E69F00", "#56B4E9", "#F0E442", "#000000",
    "#7F3C8D", "#999999",
];

pub struct Series<'a> {
    pub name: String,
    pub points: &'a [(f64, f64)],
    /// Dashed (e.g. a second quantity of the same variant).
    pub dashed: bool,
    /// Index into the palette.
    pub color: usize,
}

/// "Nice" tick step for a span: 1, 2 or 5 × 10^k, about `n` ticks.
fn tick_step(span: f64, n: f64) -> f64 {
    let raw = (span / n).max(1e-12);
    let mag = 10f64.powf(raw.log10().floor());
    let f = raw / mag;
    mag * if f < 1.5 {
        1.0
    } else if f < 3.5 {
        2.0
    } else if f < 7.5 {
        5.0
    } else {
        10.0
    }
}

/// Text for SVG, in content and in (double-quoted) attributes alike.
fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// One stacked band: colour, name, lower and upper edge.
type Band = (usize, String, Vec<(f64, f64)>, Vec<(f64, f64)>);

/// A stacked-area chart: positive series stack upward from zero, negative ones downward, so
/// the envelope is the total gain and the total loss at each instant. All series share x.
pub fn stacked_area(title: &str, x_label: &str, y_label: &str, series: &[Series]) -> String {
    let n = series.iter().map(|s| s.points.len()).min().unwrap_or(0);
    let mut up = vec![0.0; n];
    let mut down = vec![0.0; n];
    let mut bands: Vec<Band> = Vec::new();
    for s in series {
        let mut lo = Vec::with_capacity(n);
        let mut hi = Vec::with_capacity(n);
        for k in 0..n {
            let (x, y) = s.points[k];
            let base = if y >= 0.0 { &mut up[k] } else { &mut down[k] };
            lo.push((x, *base));
            *base += y;
            hi.push((x, *base));
        }
        bands.push((s.color, s.name.clone(), lo, hi));
    }
    // Reuse the line chart's frame with the envelopes, then fill each band.
    let env_up: Vec<(f64, f64)> = (0..n).map(|k| (series[0].points[k].0, up[k])).collect();
    let env_down: Vec<(f64, f64)> = (0..n).map(|k| (series[0].points[k].0, down[k])).collect();
    let frame = [
        Series {
            name: "total gain".into(),
            points: &env_up,
            dashed: false,
            color: 7,
        },
        Series {
            name: "total loss".into(),
            points: &env_down,
            dashed: true,
            color: 7,
        },
    ];
    let (svg, map) = chart(title, x_label, y_label, &frame);
    let mut fills = String::new();
    for (color, name, lo, hi) in &bands {
        if hi.iter().zip(lo).all(|(a, b)| (a.1 - b.1).abs() < 1e-9) {
            continue;
        }
        let mut d = String::new();
        for (k, p) in hi.iter().chain(lo.iter().rev()).enumerate() {
            let (px, py) = map(p.0, p.1);
            let _ = write!(d, "{}{px:.1},{py:.1}", if k == 0 { "" } else { " " });
        }
        let c = PALETTE[color % PALETTE.len()];
        let _ = writeln!(
            fills,
            r#"<polygon fill="{c}" fill-opacity="0.75" stroke="none" points="{d}"><title>{}</title></polygon>"#,
            esc(name)
        );
    }
    // Legend for the bands, below the frame's.
    let mut legend = String::new();
    for (i, (color, name, _, _)) in bands.iter().enumerate() {
        let c = PALETTE[color % PALETTE.len()];
        let ly = 40.0 + 14.0 + 18.0 * (i + 2) as f64;
        let _ = writeln!(
            legend,
            r#"<rect x="724" y="{}" width="24" height="10" fill="{c}" fill-opacity="0.75"/>"#,
            ly - 6.0
        );
        let _ = writeln!(
            legend,
            r#"<text x="754" y="{}">{}</text>"#,
            ly + 4.0,
            esc(name)
        );
    }
    // Fills go under the envelope lines: insert them before the first polyline.
    let at = svg.find("<polyline").unwrap_or(svg.len() - 7);
    format!(
        "{}{}{}{}",
        &svg[..at],
        fills,
        &svg[at..svg.len() - 7],
        legend
    ) + "</svg>\n"
}

/// A line chart of `series`, `x_label` and `y_label` on the axes.
pub fn line_chart(title: &str, x_label: &str, y_label: &str, series: &[Series]) -> String {
    chart(title, x_label, y_label, series).0
}

/// A point drawn over a chart: a marker and a label beside it.
pub struct Mark {
    pub x: f64,
    pub y: f64,
    pub label: String,
    /// Index into the palette.
    pub color: usize,
    /// Filled (an end) or hollow (a start).
    pub filled: bool,
}

/// A line's label without a marker (an RH line's "60 %"): set left of and above the first
/// of `at` (data coordinates, most wanted first) where it is inside the frame and clear of
/// the labels and markers placed before it.
pub struct Label {
    pub at: Vec<(f64, f64)>,
    pub text: String,
    /// Index into the palette.
    pub color: usize,
}

/// The legend's text starts this far right of the frame, px; at 12 px sans-serif a character
/// is about this wide (DejaVu Sans's mean advance, 0.55 em, rounded up); labels longer than
/// this many characters are cut with an ellipsis.
const LEGEND_X: f64 = 44.0;
const LEGEND_CHAR_W: f64 = 7.0;
const LEGEND_CHARS: usize = 48;

/// The plot frame's pixel bounds, as `chart` draws it: left, top, right, bottom.
const FRAME: [f64; 4] = [70.0, 40.0, 900.0 - 190.0, 420.0 - 50.0];
/// 11 px sans-serif: about this wide a character, this tall a line.
const CHAR_W: f64 = 6.2;
const LINE_H: f64 = 13.0;

/// A box: x0, y0, x1, y1 (pixels, y down).
type Rect = [f64; 4];

/// The box of `text` at (x, baseline y) with an SVG text-anchor of start or end.
fn text_box(x: f64, y: f64, text: &str, end: bool) -> Rect {
    let w = CHAR_W * text.chars().count() as f64;
    let x0 = if end { x - w } else { x };
    [x0, y - LINE_H + 3.0, x0 + w, y + 3.0]
}

fn overlaps(a: &Rect, b: &Rect) -> bool {
    a[0] < b[2] && b[0] < a[2] && a[1] < b[3] && b[1] < a[3]
}

fn inside_frame(r: &Rect) -> bool {
    r[0] >= FRAME[0] + 2.0
        && r[2] <= FRAME[2] - 2.0
        && r[1] >= FRAME[1] + 1.0
        && r[3] <= FRAME[3] - 1.0
}

/// The first candidate (x, baseline y, anchored at the end) whose box is inside the frame
/// and clear of `taken`, else the first; its box is then taken.
fn place(candidates: &[(f64, f64, bool)], text: &str, taken: &mut Vec<Rect>) -> (f64, f64, bool) {
    let free = |c: &&(f64, f64, bool)| {
        let b = text_box(c.0, c.1, text, c.2);
        inside_frame(&b) && !taken.iter().any(|t| overlaps(t, &b))
    };
    let chosen = *candidates.iter().find(free).unwrap_or(&candidates[0]);
    taken.push(text_box(chosen.0, chosen.1, text, chosen.2));
    chosen
}

/// A line chart with marks (labelled points) and marker-less labels over it; no label is
/// set over another or over a marker when there is a free place for it.
pub fn line_chart_marked(
    title: &str,
    x_label: &str,
    y_label: &str,
    series: &[Series],
    marks: &[Mark],
    labels: &[Label],
) -> String {
    let (svg, map) = chart(title, x_label, y_label, series);
    // Marks on (nearly) the same pixel share one marker and one label.
    let mut merged: Vec<(f64, f64, Vec<String>, &Mark)> = Vec::new();
    for m in marks {
        if !(m.x.is_finite() && m.y.is_finite()) {
            continue;
        }
        let (px, py) = map(m.x, m.y);
        match merged
            .iter_mut()
            .find(|(x, y, _, _)| (x - px).abs() < 6.0 && (y - py).abs() < 6.0)
        {
            Some((_, _, labels, _)) => {
                if !m.label.is_empty() && !labels.contains(&m.label) {
                    labels.push(m.label.clone());
                }
            }
            None => merged.push((px, py, vec![m.label.clone()], m)),
        }
    }
    let mut o = String::new();
    // The markers first: labels keep clear of all of them.
    let mut taken: Vec<Rect> = merged
        .iter()
        .map(|(px, py, _, _)| [px - 5.0, py - 5.0, px + 5.0, py + 5.0])
        .collect();
    for (px, py, _, m) in &merged {
        let c = PALETTE[m.color % PALETTE.len()];
        let fill = if m.filled { c } else { "white" };
        let _ = writeln!(
            o,
            r#"<circle cx="{px:.1}" cy="{py:.1}" r="4.5" fill="{fill}" stroke="{c}" stroke-width="2"/>"#
        );
    }
    for (px, py, labels, m) in merged {
        let label = labels
            .into_iter()
            .filter(|l| !l.is_empty())
            .collect::<Vec<_>>()
            .join(", ");
        if label.is_empty() {
            continue;
        }
        // Right of the plot's middle a label goes left of its marker; starts above their
        // marker, ends below; then the other side, then further away.
        let end = px > (FRAME[0] + FRAME[2]) / 2.0;
        let x = if end { px - 7.0 } else { px + 7.0 };
        let (near, far) = if m.filled { (16.0, -6.0) } else { (-6.0, 16.0) };
        let mut cands = Vec::new();
        for k in 0..5 {
            let step = LINE_H * k as f64;
            cands.push((x, py + near + near.signum() * step, end));
            cands.push((x, py + far + far.signum() * step, end));
        }
        cands.push((if end { px + 7.0 } else { px - 7.0 }, py + 4.0, !end));
        let (x, y, end) = place(&cands, &label, &mut taken);
        let c = PALETTE[m.color % PALETTE.len()];
        let anchor = if end { "end" } else { "start" };
        let _ = writeln!(
            o,
            r#"<text x="{x:.1}" y="{y:.1}" fill="{c}" font-size="11" text-anchor="{anchor}">{}</text>"#,
            esc(&label)
        );
    }
    for l in labels {
        let cands: Vec<(f64, f64, bool)> =
            l.at.iter()
                .filter(|p| p.0.is_finite() && p.1.is_finite())
                .map(|&(x, y)| {
                    let (px, py) = map(x, y);
                    // Left of and above the point, kept below the frame's top edge.
                    (px - 4.0, (py - 4.0).max(FRAME[1] + LINE_H), true)
                })
                .collect();
        if cands.is_empty() {
            continue;
        }
        let (x, y, _) = place(&cands, &l.text, &mut taken);
        let c = PALETTE[l.color % PALETTE.len()];
        let _ = writeln!(
            o,
            r#"<text x="{x:.1}" y="{y:.1}" fill="{c}" font-size="11" text-anchor="end">{}</text>"#,
            esc(&l.text)
        );
    }
    format!("{}{o}</svg>\n", &svg[..svg.len() - 7])
}

/// The chart and its data → pixel map.
fn chart(
    title: &str,
    x_label: &str,
    y_label: &str,
    series: &[Series],
) -> (String, impl Fn(f64, f64) -> (f64, f64)) {
    // The legend, right of the frame, one row per series: a longer label (a long variant or
    // cycle name) widens the figure and more rows lengthen it, the frame staying as it is, so
    // that no label runs off the image. A label is cut at LEGEND_CHARS.
    let longest = series
        .iter()
        .map(|s| s.name.chars().count().min(LEGEND_CHARS))
        .max()
        .unwrap_or(0) as f64;
    let extra_w = (LEGEND_X + LEGEND_CHAR_W * longest + 10.0 - 190.0).max(0.0);
    // A series without a name (one of a family the first names) has no legend row.
    let rows = series.iter().filter(|s| !s.name.is_empty()).count();
    let extra_h = (40.0 + 14.0 + 18.0 * rows as f64 - 420.0).max(0.0);
    let (w, h) = (900.0 + extra_w, 420.0 + extra_h);
    let (l, r, t, b) = (70.0, 190.0 + extra_w, 40.0, 50.0 + extra_h);
    let (mut x0, mut x1, mut y0, mut y1) = (
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
    );
    for s in series {
        for &(x, y) in s.points {
            if x.is_finite() && y.is_finite() {
                x0 = x0.min(x);
                x1 = x1.max(x);
                y0 = y0.min(y);
                y1 = y1.max(y);
            }
        }
    }
    if !x0.is_finite() {
        (x0, x1, y0, y1) = (0.0, 1.0, 0.0, 1.0);
    }
    if x1 - x0 < 1e-9 {
        x1 = x0 + 1.0;
    }
    let pad = ((y1 - y0) * 0.05).max(1e-6);
    let (y0, y1) = if y1 - y0 < 1e-9 {
        (y0 - 1.0, y1 + 1.0)
    } else {
        (y0 - pad, y1 + pad)
    };
    let sx = move |x: f64| l + (x - x0) / (x1 - x0) * (w - l - r);
    let sy = move |y: f64| h - b - (y - y0) / (y1 - y0) * (h - t - b);
    let mut o = String::new();
    let _ = writeln!(
        o,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" viewBox="0 0 {w} {h}" font-family="sans-serif" font-size="12">"#
    );
    let _ = writeln!(o, r#"<rect width="{w}" height="{h}" fill="white"/>"#);
    let _ = writeln!(
        o,
        r#"<text x="{}" y="22" font-size="15" font-weight="bold">{}</text>"#,
        l,
        esc(title)
    );
    // Grid and ticks.
    let xs = tick_step(x1 - x0, 8.0);
    let mut x = (x0 / xs).ceil() * xs;
    while x <= x1 + 1e-9 {
        let px = sx(x);
        let _ = writeln!(
            o,
            r##"<line x1="{px:.1}" y1="{t}" x2="{px:.1}" y2="{}" stroke="#e6e6e6"/>"##,
            h - b
        );
        let _ = writeln!(
            o,
            r#"<text x="{px:.1}" y="{}" text-anchor="middle">{}</text>"#,
            h - b + 16.0,
            fmt_tick(x, xs)
        );
        x += xs;
    }
    let ys = tick_step(y1 - y0, 6.0);
    let mut y = (y0 / ys).ceil() * ys;
    while y <= y1 + 1e-9 {
        let py = sy(y);
        let _ = writeln!(
            o,
            r##"<line x1="{l}" y1="{py:.1}" x2="{}" y2="{py:.1}" stroke="#e6e6e6"/>"##,
            w - r
        );
        let _ = writeln!(
            o,
            r#"<text x="{}" y="{:.1}" text-anchor="end">{}</text>"#,
            l - 6.0,
            py + 4.0,
            fmt_tick(y, ys)
        );
        y += ys;
    }
    let _ = writeln!(
        o,
        r##"<rect x="{l}" y="{t}" width="{}" height="{}" fill="none" stroke="#444"/>"##,
        w - l - r,
        h - t - b
    );
    let _ = writeln!(
        o,
        r#"<text x="{:.1}" y="{}" text-anchor="middle">{}</text>"#,
        (l + w - r) / 2.0,
        h - b + 38.0,
        esc(x_label)
    );
    let _ = writeln!(
        o,
        r#"<text x="16" y="{:.1}" text-anchor="middle" transform="rotate(-90 16 {:.1})">{}</text>"#,
        (t + h - b) / 2.0,
        (t + h - b) / 2.0,
        esc(y_label)
    );
    let mut row = 0;
    for s in series {
        let color = PALETTE[s.color % PALETTE.len()];
        let mut d = String::new();
        for (k, &(x, y)) in s
            .points
            .iter()
            .filter(|p| p.0.is_finite() && p.1.is_finite())
            .enumerate()
        {
            let _ = write!(
                d,
                "{}{:.1},{:.1}",
                if k == 0 { "" } else { " " },
                sx(x),
                sy(y)
            );
        }
        let dash = if s.dashed {
            r#" stroke-dasharray="6 4""#
        } else {
            ""
        };
        let _ = writeln!(
            o,
            r#"<polyline fill="none" stroke="{color}" stroke-width="1.6"{dash} points="{d}"/>"#
        );
        // A series of one point (a sweep's group with one run) is a line of no length,
        // which draws nothing: it gets a dot.
        let mut finite = s
            .points
            .iter()
            .filter(|p| p.0.is_finite() && p.1.is_finite());
        if let (Some(&(x, y)), None) = (finite.next(), finite.next()) {
            let _ = writeln!(
                o,
                r#"<circle cx="{:.1}" cy="{:.1}" r="3.5" fill="{color}"/>"#,
                sx(x),
                sy(y)
            );
        }
        if s.name.is_empty() {
            continue;
        }
        let ly = t + 14.0 + 18.0 * row as f64;
        row += 1;
        let lx = w - r + 14.0;
        let _ = writeln!(
            o,
            r#"<line x1="{lx}" y1="{ly}" x2="{}" y2="{ly}" stroke="{color}" stroke-width="2"{dash}/>"#,
            lx + 24.0
        );
        let name: String = if s.name.chars().count() > LEGEND_CHARS {
            s.name.chars().take(LEGEND_CHARS - 1).chain(['…']).collect()
        } else {
            s.name.clone()
        };
        let _ = writeln!(
            o,
            r#"<text x="{}" y="{}">{}</text>"#,
            lx + 30.0,
            ly + 4.0,
            esc(&name)
        );
    }
    o.push_str("</svg>\n");
    (o, move |x: f64, y: f64| (sx(x), sy(y)))
}

/// Render an SVG to PNG (resvg: text with the system's fonts; without any installed, the
/// lines and fills still render).
pub fn to_png(svg: &str) -> Result<Vec<u8>, String> {
    use resvg::{tiny_skia, usvg};
    let mut opt = usvg::Options::default();
    let db = opt.fontdb_mut();
    db.load_system_fonts();
    // "sans-serif" resolves to Arial unless told: use a sans face this machine has.
    let has = |name: &str| {
        db.faces()
            .any(|f| f.families.iter().any(|(n, _)| n == name))
    };
    let family = [
        "DejaVu Sans",
        "Liberation Sans",
        "Noto Sans",
        "Arial",
        "Helvetica",
    ]
    .into_iter()
    .find(|n| has(n))
    .map(str::to_string)
    .or_else(|| {
        db.faces()
            .next()
            .and_then(|f| f.families.first().map(|(n, _)| n.clone()))
    });
    if let Some(f) = family {
        db.set_sans_serif_family(f);
    }
    let tree = usvg::Tree::from_str(svg, &opt).map_err(|e| format!("svg: {e}"))?;
    let size = tree.size().to_int_size();
    let mut pixmap =
        tiny_skia::Pixmap::new(size.width(), size.height()).ok_or("svg: empty image")?;
    resvg::render(&tree, tiny_skia::Transform::default(), &mut pixmap.as_mut());
    pixmap.encode_png().map_err(|e| format!("png: {e}"))
}

fn fmt_tick(v: f64, step: f64) -> String {
    let decimals = if step >= 1.0 {
        0
    } else {
        (-step.log10().floor()) as usize
    };
    let s = format!("{v:.decimals$}");
    // A tick at zero computed as −1e−17 (or −0.0) prints as "-0.00": drop the sign of a zero
    // at any number of decimals.
    match s.strip_prefix('-') {
        Some(r) if r.chars().all(|c| c == '0' || c == '.') => r.to_string(),
        _ => s,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ticks_are_round_numbers() {
        assert_eq!(tick_step(100.0, 8.0), 10.0);
        assert_eq!(tick_step(1369.0, 8.0), 200.0);
        assert_eq!(tick_step(0.7, 6.0), 0.1);
        assert_eq!(fmt_tick(0.30000000000000004, 0.1), "0.3");
        // Zero is unsigned whatever the step (compare's difference figures showed "-0.00"
        // and "-0.0" at their zero ticks); negative ticks keep their sign.
        assert_eq!(fmt_tick(-1e-17, 0.01), "0.00");
        assert_eq!(fmt_tick(-0.0, 0.2), "0.0");
        assert_eq!(fmt_tick(-0.0, 5.0), "0");
        assert_eq!(fmt_tick(-0.005, 0.005), "-0.005");
        assert_eq!(fmt_tick(-10.0, 5.0), "-10");
    }

    #[test]
    fn the_legend_fits_in_the_figure() {
        // A five-variant compare's legend ran off the 900 px figure at
        // "ev_heat_pump_long_nar|"; short labels keep the figure as it was.
        let pts = [(0.0, 1.0), (1.0, 2.0)];
        let s = |name: &str| Series {
            name: name.into(),
            points: &pts,
            dashed: false,
            color: 0,
        };
        let size = |svg: &str| -> (f64, f64) {
            let f = |k: &str| {
                let i = svg.find(&format!("{k}=\"")).unwrap() + k.len() + 2;
                svg[i..].split('"').next().unwrap().parse().unwrap()
            };
            (f("width"), f("height"))
        };
        assert_eq!(
            size(&line_chart("t", "x", "y", &[s("A cabin")])),
            (900.0, 420.0)
        );
        let long = "ev_heat_pump_long_name cabin";
        let svg = line_chart("t", "x", "y", &[s("A cabin"), s(long)]);
        let (w, _) = size(&svg);
        // The text starts 44 px right of the frame (710 px) and needs 7 px a character.
        assert!(710.0 + 44.0 + 7.0 * long.chars().count() as f64 <= w, "{w}");
        assert!(svg.contains(long));
        // The frame is where it was: the x axis still spans 70..710.
        assert!(
            svg.contains(r#"<rect x="70" y="40" width="640" height="330""#),
            "{svg}"
        );
        // Forty series: the legend's last row is inside the image.
        let many: Vec<Series> = (0..40).map(|_| s("udds")).collect();
        let (_, h) = size(&line_chart("t", "x", "y", &many));
        assert!(40.0 + 14.0 + 18.0 * 39.0 + 4.0 < h, "{h}");
        // A series without a name draws its line and takes no legend row.
        let svg = line_chart("t", "x", "y", &[s("A cabin"), s("")]);
        assert_eq!(svg.matches("<polyline").count(), 2);
        assert_eq!(svg.matches("<text x=\"754\"").count(), 1, "{svg}");
        // A name past 48 characters is cut with an ellipsis.
        let huge = "udds+".repeat(20);
        let svg = line_chart("t", "x", "y", &[s(&huge)]);
        assert!(svg.contains('…') && !svg.contains(&huge));
    }

    #[test]
    fn chart_has_a_polyline_per_series() {
        let a = [(0.0, 1.0), (1.0, 2.0)];
        let b = [(0.0, 3.0), (1.0, 1.0)];
        let svg = line_chart(
            "t < x & y",
            "time, s",
            "°C",
            &[
                Series {
                    name: "a".into(),
                    points: &a,
                    dashed: false,
                    color: 0,
                },
                Series {
                    name: "b".into(),
                    points: &b,
                    dashed: true,
                    color: 1,
                },
            ],
        );
        assert_eq!(svg.matches("<polyline").count(), 2);
        assert!(svg.contains("t &lt; x &amp; y") && svg.ends_with("</svg>\n"));
        assert!(!svg.contains("<circle"), "two-point series need no dots");
    }

    /// A series of one point was a polyline of no length: nothing drawn. It gets a dot, at
    /// the point, in its colour.
    #[test]
    fn a_series_of_one_point_is_drawn_as_a_dot() {
        let one = [(f64::NAN, 0.0), (2.0, 5.0)];
        let two = [(0.0, 0.0), (4.0, 10.0)];
        let svg = line_chart(
            "one",
            "x",
            "y",
            &[
                Series {
                    name: "two".into(),
                    points: &two,
                    dashed: false,
                    color: 0,
                },
                Series {
                    name: "one".into(),
                    points: &one,
                    dashed: false,
                    color: 1,
                },
            ],
        );
        let dots: Vec<&str> = svg.lines().filter(|l| l.starts_with("<circle")).collect();
        assert_eq!(dots.len(), 1, "{svg}");
        assert!(
            dots[0].contains(&format!("fill=\"{}\"", PALETTE[1])),
            "{}",
            dots[0]
        );
        // At the middle of the plot: halfway along both axes of the two-point series.
        let line = svg
            .lines()
            .find(|l| l.starts_with("<polyline") && l.contains(PALETTE[0]))
            .unwrap();
        let pts: Vec<(f64, f64)> = line
            .split("points=\"")
            .nth(1)
            .unwrap()
            .trim_end_matches("\"/>")
            .split(' ')
            .map(|p| {
                let (x, y) = p.split_once(',').unwrap();
                (x.parse().unwrap(), y.parse().unwrap())
            })
            .collect();
        let attr = |n: &str| -> f64 {
            let i = dots[0].find(&format!(" {n}=\"")).unwrap() + n.len() + 3;
            dots[0][i..].split('"').next().unwrap().parse().unwrap()
        };
        assert!(
            (attr("cx") - (pts[0].0 + pts[1].0) / 2.0).abs() < 0.11,
            "{}",
            dots[0]
        );
        assert!(
            (attr("cy") - (pts[0].1 + pts[1].1) / 2.0).abs() < 0.11,
            "{}",
            dots[0]
        );
    }
}
