//! The charts: the cycle's speed trace with a cursor, temperatures, humidity and CO₂ over a
//! moving window, and the psychrometric chart with the loop's states moving on it.

use crate::physics::psychro;
use crate::tui::app::{App, Sample, WINDOW_S};
use crate::tui::theme::{Line as TLine, Theme};
use crate::tui::ui::fit;
use ratatui::Frame;
use ratatui::layout::Rect;
use ratatui::style::Style;
use ratatui::symbols::Marker;
use ratatui::text::{Line, Span};
use ratatui::widgets::canvas::{Canvas, Line as CLine, Points};
use ratatui::widgets::{Axis, Block, Borders, Chart, Dataset, GraphType};

fn ds<'a>(d: &'a [(f64, f64)], st: Style, marker: Marker) -> Dataset<'a> {
    Dataset::default()
        .data(d)
        .graph_type(GraphType::Line)
        .marker(marker)
        .style(st)
}

fn block<'a>(title: Line<'a>) -> Block<'a> {
    Block::default().borders(Borders::ALL).title(title)
}

fn bounds(series: &[&[(f64, f64)]], pad: f64) -> [f64; 2] {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for s in series {
        for &(_, y) in s.iter() {
            if y.is_finite() {
                lo = lo.min(y);
                hi = hi.max(y);
            }
        }
    }
    if !lo.is_finite() {
        return [0.0, 1.0];
    }
    let span = (hi - lo).max(pad);
    let mid = (hi + lo) / 2.0;
    [mid - 0.6 * span, mid + 0.6 * span]
}

/// Three labels on an axis: its ends and its middle.
fn ticks(b: [f64; 2], unit: &str) -> Vec<String> {
    let digits = if b[1] - b[0] < 3.0 { 1 } else { 0 };
    let f = |v: f64| format!("{v:.digits$}");
    vec![
        f(b[0]),
        f((b[0] + b[1]) / 2.0),
        format!("{}{unit}", f(b[1])),
    ]
}

/// A line's name at three lengths (long, short, shortest), for titles that must fit.
fn names(line: TLine) -> [&'static str; 3] {
    match line {
        TLine::Cabin => ["cabin", "cab", "C"],
        TLine::Vent => ["vent", "vent", "V"],
        TLine::Ambient => ["ambient", "amb", "A"],
        TLine::Setpoint => ["set", "set", "S"],
    }
}

/// One line of a window chart: which it is, its points, its value now as the title shows it.
struct Trace {
    line: TLine,
    points: Vec<(f64, f64)>,
    now: String,
}

/// A trace of the history over the window.
fn trace(app: &App, line: TLine, now: String, g: impl Fn(&Sample) -> f64) -> Trace {
    let points = app.history.iter().map(|s| (s.t_s, g(s))).collect();
    Trace { line, points, now }
}

/// The longest form of a title that fits `width` columns: the head, then each trace's
/// legend key (without colour), name and value.
fn title_fit<'a>(width: u16, head: &'a str, traces: &[Trace], th: &Theme) -> Line<'a> {
    let make = |k: usize| {
        let mut spans = vec![Span::styled(format!(" {head} "), th.title())];
        for t in traces {
            let name = names(t.line)[k];
            spans.push(Span::styled(
                format!("{}{name} {} ", th.key(t.line), t.now),
                th.line(t.line),
            ));
        }
        Line::from(spans)
    };
    fit(width.saturating_sub(2), vec![make(0), make(1), make(2)])
}

/// The loop's states as the psychrometric chart marks them: each letter in its colour, then
/// the rest of its name (`short`: "amb" for "ambient").
fn states_legend<'a>(th: &Theme, short: bool) -> Vec<Span<'a>> {
    let ambient = if short { "mb " } else { "mbient " };
    vec![
        Span::styled("A", th.ambient()),
        Span::raw(ambient),
        Span::styled("E", th.evap()),
        Span::raw("vap "),
        Span::styled("V", th.vent()),
        Span::raw("ent "),
        Span::styled("C", th.cabin()),
        Span::raw("abin "),
    ]
}

/// The whole cycle's speed with the current time marked.
pub fn speed(f: &mut Frame, area: Rect, app: &App, th: &Theme) {
    let s = app.signals();
    let t = app.engine().time_s();
    let vmax = app.trace.iter().map(|p| p.1).fold(1.0, f64::max);
    let cursor = [(t, 0.0), (t, vmax)];
    let kmh = s.speed_mps * 3.6;
    let head = || Span::styled(" speed ", th.title());
    // The title's forms, longest first (`fit` takes the first that fits). An EV has no
    // engine speed and no gear to show (its trace has 0 for both).
    let ev = app.engine().params().vehicle.powertrain != crate::physics::vehicle::Powertrain::Ice;
    let (rpm, gear) = (s.out.rpm, s.gear);
    let forms = if ev {
        vec![
            format!("{:.1} m/s ({kmh:.0} km/h) · electric ", s.speed_mps),
            format!("{kmh:.0} km/h "),
        ]
    } else {
        vec![
            format!(
                "{:.1} m/s ({kmh:.0} km/h) · {rpm:.0} rpm · gear {gear} ",
                s.speed_mps
            ),
            format!("{kmh:.0} km/h · {rpm:.0} rpm · gear {gear} "),
            format!("{kmh:.0} km/h · g{gear} "),
        ]
    };
    let title = fit(
        area.width.saturating_sub(2),
        forms
            .into_iter()
            .map(|text| Line::from(vec![head(), Span::raw(text)]))
            .collect(),
    );
    let end = app.engine().end_s().max(1.0);
    let x = Axis::default().bounds([0.0, end]).style(th.dim());
    // The small chart has no room for a time axis: the whole cycle is its width.
    let x = if area.height >= 9 {
        x.labels(ticks([0.0, end], " s"))
    } else {
        x
    };
    let chart = Chart::new(vec![
        ds(&app.trace, th.vent(), Marker::Braille),
        ds(&cursor, th.alert(), Marker::Braille),
    ])
    .block(block(title))
    .x_axis(x)
    .y_axis(
        Axis::default()
            .bounds([0.0, vmax * 1.05])
            .labels(["0".to_string(), format!("{:.0}", vmax * 1.05 * 3.6)])
            .style(th.dim()),
    );
    f.render_widget(chart, area);
}

/// The charts' time window: the last `WINDOW_S`, or the whole cycle when it is shorter.
fn window(app: &App) -> [f64; 2] {
    let span = WINDOW_S.min(app.engine().end_s()).max(1.0);
    let t = app.history.back().map(|s| s.t_s).unwrap_or(0.0);
    let lo = (t - span).max(0.0);
    [lo, lo + span]
}

/// A window chart's value axis: fixed bounds, or the traces' own (at least `pad` tall);
/// the unit after its top label.
enum YAxis {
    Fixed([f64; 2], &'static str),
    Fit(f64, &'static str),
}

/// A chart over the window: the title names the traces in order, and they are drawn in the
/// opposite order, so the first is on top; a time axis and labelled value ticks.
fn window_chart(
    f: &mut Frame,
    area: Rect,
    app: &App,
    th: &Theme,
    head: &str,
    traces: &[Trace],
    y_axis: YAxis,
) {
    let w = window(app);
    let (y, unit) = match y_axis {
        YAxis::Fixed(b, unit) => (b, unit),
        YAxis::Fit(pad, unit) => {
            let all: Vec<&[(f64, f64)]> = traces.iter().map(|t| t.points.as_slice()).collect();
            (bounds(&all, pad), unit)
        }
    };
    let data = traces
        .iter()
        .rev()
        .map(|t| ds(&t.points, th.line(t.line), th.marker(t.line)))
        .collect();
    let chart = Chart::new(data)
        .block(block(title_fit(area.width, head, traces, th)))
        .x_axis(
            Axis::default()
                .bounds(w)
                .labels(ticks(w, " s"))
                .style(th.dim()),
        )
        .y_axis(
            Axis::default()
                .bounds(y)
                .labels(ticks(y, unit))
                .style(th.dim()),
        );
    f.render_widget(chart, area);
}

/// Cabin, vent and ambient temperature and the set-point.
pub fn thermal(f: &mut Frame, area: Rect, app: &App, th: &Theme) {
    let sig = app.signals();
    let now = |v: f64| format!("{v:.1}");
    let traces = [
        trace(app, TLine::Cabin, now(sig.t_cabin_c), |s| s.t_cabin_c),
        trace(app, TLine::Vent, now(sig.t_vent_c), |s| s.t_vent_c),
        trace(app, TLine::Ambient, now(sig.out.t_amb_c), |s| s.t_amb_c),
        trace(app, TLine::Setpoint, now(sig.setpoint_c), |s| s.setpoint_c),
    ];
    window_chart(f, area, app, th, "°C", &traces, YAxis::Fit(4.0, "°"));
}

/// Cabin and vent relative humidity.
pub fn humidity(f: &mut Frame, area: Rect, app: &App, th: &Theme) {
    let sig = app.signals();
    // The vent's RH at most 100 %, as the chart always showed it.
    let vent = |rh: f64| 100.0 * rh.min(1.0);
    let now = |pct: f64| format!("{pct:.0}");
    let traces = [
        trace(app, TLine::Cabin, now(100.0 * sig.rh_cabin), |s| {
            100.0 * s.rh_cabin
        }),
        trace(app, TLine::Vent, now(vent(sig.rh_vent)), |s| {
            vent(s.rh_vent)
        }),
    ];
    let y = YAxis::Fixed([0.0, 100.0], "%");
    window_chart(f, area, app, th, "RH %", &traces, y);
}

/// Cabin CO₂ over the window, with the ambient level.
pub fn co2(f: &mut Frame, area: Rect, app: &App, th: &Theme) {
    let sig = app.signals();
    let amb_ppm = app.engine().params().ambient.co2_ppm;
    let w = window(app);
    let traces = [
        trace(app, TLine::Cabin, format!("{:.0}", sig.co2_ppm), |s| {
            s.co2_ppm
        }),
        Trace {
            line: TLine::Ambient,
            points: vec![(w[0], amb_ppm), (w[1], amb_ppm)],
            now: format!("{amb_ppm:.0}"),
        },
    ];
    window_chart(f, area, app, th, "CO₂ ppm", &traces, YAxis::Fit(100.0, ""));
}

/// The psychrometric chart: saturation and RH lines, and the ambient, evaporator-outlet,
/// vent and cabin states.
/// The psychrometric chart's axes from the states it shows (°C, g/kg): 5 K past the coldest
/// and warmest, on 5 °C steps and at least 30 K wide; humidity from 0 to a quarter above the
/// dampest, on 5 g/kg steps. The RH curves then cross the chart instead of running along its
/// top edge.
pub fn psychro_axes(states: impl Iterator<Item = (f64, f64)>) -> (f64, f64, f64) {
    let (mut t0, mut t1, mut w1) = (f64::INFINITY, f64::NEG_INFINITY, 0.0f64);
    for (t, w) in states.filter(|(t, w)| t.is_finite() && w.is_finite()) {
        t0 = t0.min(t);
        t1 = t1.max(t);
        w1 = w1.max(w);
    }
    if !t0.is_finite() {
        return (-10.0, 50.0, 30.0);
    }
    let t_lo = ((t0 - 5.0) / 5.0).floor() * 5.0;
    let t_hi = (((t1 + 5.0) / 5.0).ceil() * 5.0).max(t_lo + 30.0);
    let w_hi = ((w1 * 1.25 / 5.0).ceil() * 5.0).max(5.0);
    (t_lo, t_hi, w_hi)
}

/// An RH curve `w(t)` (g/kg) across [t_lo, t_hi], ending where it leaves the chart's top
/// (at the crossing, found by bisection) instead of running along it.
pub fn rh_curve(w: impl Fn(f64) -> f64, t_lo: f64, t_hi: f64, w_hi: f64) -> Vec<(f64, f64)> {
    let n = 60;
    let mut pts = Vec::new();
    for i in 0..=n {
        let t = t_lo + i as f64 * (t_hi - t_lo) / n as f64;
        let y = w(t);
        if y <= w_hi {
            pts.push((t, y));
            continue;
        }
        if let Some(&(ta, _)) = pts.last() {
            let (mut a, mut b) = (ta, t);
            for _ in 0..40 {
                let m = 0.5 * (a + b);
                if w(m) <= w_hi { a = m } else { b = m }
            }
            pts.push((a, w(a)));
        }
        break;
    }
    pts
}

pub fn psychro_chart(f: &mut Frame, area: Rect, app: &App, th: &Theme) {
    let p = app.engine().model().p_pa();
    let sig = app.signals();
    let o = &sig.out;
    let amb = app.engine().model().ambient();
    let states = [
        ("A", amb.t_c, amb.w, th.ambient()),
        ("E", o.evap_out.t_c, o.evap_out.w, th.evap()),
        ("V", o.vent.t_c, o.vent.w, th.vent()),
        ("C", sig.t_cabin_c, sig.w_cabin_kg_kg, th.cabin()),
    ];
    let (t_lo, t_hi, w_hi) = psychro_axes(states.iter().map(|s| (s.1, s.2 * 1e3)));
    let curves: Vec<(f64, Vec<(f64, f64)>)> = [1.0, 0.8, 0.6, 0.4, 0.2]
        .iter()
        .map(|&rh| {
            let w = |t: f64| psychro::w_from_rh(t, rh, p) * 1e3;
            (rh, rh_curve(w, t_lo, t_hi, w_hi))
        })
        .collect();
    let titled = |head: &'static str, axes: &'static str, short: bool| {
        let mut spans = vec![Span::styled(head, th.title()), Span::raw(axes)];
        spans.extend(states_legend(th, short));
        Line::from(spans)
    };
    let title = fit(
        area.width.saturating_sub(2),
        vec![
            titled(" psychrometric chart ", "W g/kg vs T °C · ", false),
            titled(" psychrometric ", "g/kg vs °C · ", true),
            // 80×24: the legend whole, the axes' units at their ends.
            titled(" psychro ", "", true),
        ],
    );
    let color = |s: Style| s.fg.unwrap_or(ratatui::style::Color::Reset);
    let dim = color(th.dim());
    let canvas = Canvas::default()
        .block(block(title))
        .marker(Marker::Braille)
        .x_bounds([t_lo, t_hi])
        .y_bounds([0.0, w_hi])
        .paint(move |ctx| {
            for (_, pts) in &curves {
                for w in pts.windows(2) {
                    ctx.draw(&CLine {
                        x1: w[0].0,
                        y1: w[0].1,
                        x2: w[1].0,
                        y2: w[1].1,
                        color: dim,
                    });
                }
            }
            // Label each curve where it crosses its own height (spread so they do not collide).
            for (k, (rh, pts)) in curves.iter().enumerate() {
                let level = (0.9 - 0.15 * k as f64) * w_hi;
                if let Some(q) = pts.iter().find(|q| q.1 >= level).or(pts.last()) {
                    ctx.print(q.0 + 0.8, q.1.min(level), format!("{:.0}", rh * 100.0));
                }
            }
            ctx.layer();
            for (label, t, w, st) in states {
                let pt = [(t, w * 1e3)];
                ctx.draw(&Points {
                    coords: &pt,
                    color: color(st),
                });
                ctx.print(t + 0.8, w * 1e3 + 0.8, Span::styled(label, st));
            }
            ctx.print(t_lo, w_hi, format!("{w_hi:.0} g/kg"));
            // Both ends of the temperature axis, so its range reads (userpass15 #13).
            ctx.print(t_lo, 0.0, format!("{t_lo:.0} °C"));
            ctx.print(t_hi - 8.0, 0.0, format!("{t_hi:.0} °C"));
        });
    f.render_widget(canvas, area);
}

#[cfg(test)]
mod psychro_tests {
    use super::*;

    /// The axes hold every state with room; the curves stay inside and end at the top edge
    /// rather than run along it (issue 24: they ran flat along the top).
    #[test]
    fn psychro_axes_follow_the_states() {
        let states = [(30.0, 13.3), (8.0, 6.5), (12.0, 7.0), (25.0, 10.0)];
        let (t_lo, t_hi, w_hi) = psychro_axes(states.iter().copied());
        assert_eq!((t_lo, t_hi, w_hi), (0.0, 35.0, 20.0));
        for (t, w) in states {
            assert!(t > t_lo && t < t_hi && w < w_hi);
        }
        let p = 101_325.0;
        let sat = rh_curve(|t| psychro::w_from_rh(t, 1.0, p) * 1e3, t_lo, t_hi, w_hi);
        assert!(sat.iter().all(|q| q.1 <= w_hi + 1e-9));
        let at_top = sat.iter().filter(|q| q.1 > w_hi - 0.05).count();
        assert_eq!(at_top, 1, "{sat:?}");
        // It ends where saturation is 20 g/kg: about 25 °C at sea level.
        let end = sat.last().unwrap().0;
        assert!((end - 25.0).abs() < 0.5, "{end}");
        // A winter morning: below zero on the axis.
        let (lo, hi, wh) = psychro_axes([(-15.0, 0.8), (-15.0, 0.8), (2.0, 1.0)].into_iter());
        assert_eq!((lo, hi, wh), (-20.0, 10.0, 5.0));
    }
}
