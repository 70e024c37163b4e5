//! The one screen: layout by size, and the popups (help, cycle picker, end-of-cycle summary).
//!
//! At 80×24, the documented minimum, every title, the status line and the summary fit:
//! titles say less when their panel is narrow (see `fit`), the status line wraps onto a
//! second line, and the summary wraps and scrolls.

mod charts;
mod header;
mod panels;

use super::app::App;
use super::keymap::Keymap;
use super::theme::Theme;
use ratatui::Frame;
use ratatui::layout::{Constraint, Layout, Rect};
use ratatui::text::{Line, Span};
use ratatui::widgets::{Block, Borders, Clear, Paragraph, Wrap};

pub const MIN_W: u16 = 80;
pub const MIN_H: u16 = 24;

/// The first of `choices` (longest first) that fits `width` columns, else the last.
pub(crate) fn fit<'a>(width: u16, choices: Vec<Line<'a>>) -> Line<'a> {
    let n = choices.len();
    let mut last = None;
    for (i, l) in choices.into_iter().enumerate() {
        if l.width() <= width as usize || i + 1 == n {
            return l;
        }
        last = Some(l);
    }
    last.unwrap_or_default()
}

pub fn draw(f: &mut Frame, app: &App, keys: &Keymap, th: &Theme) {
    let area = f.area();
    if area.width < MIN_W || area.height < MIN_H {
        let msg = vec![
            Line::from(Span::styled("terminal too small", th.alert())),
            Line::from(format!(
                "need {MIN_W}×{MIN_H}, have {}×{}",
                area.width, area.height
            )),
            Line::from("enlarge the window, or press q to quit"),
        ];
        f.render_widget(Paragraph::new(msg).wrap(Wrap { trim: true }), area);
        return;
    }
    // A long status message takes a second line rather than being cut.
    let status_w = header::status_width(app);
    let bottom_h = if status_w > area.width as usize { 2 } else { 1 };
    let [top, body, bottom] = Layout::vertical([
        Constraint::Length(1),
        Constraint::Min(0),
        Constraint::Length(bottom_h),
    ])
    .areas(area);
    header::header(f, top, app, th);
    header::footer(f, bottom, app, keys, th);

    // The right column needs 36 columns for the dashboard's rows; the charts take the rest.
    let right_w = (body.width * 45 / 100).max(36);
    let [left, right] =
        Layout::horizontal([Constraint::Min(0), Constraint::Length(right_w)]).areas(body);
    let big = body.height >= 40;
    let speed_h = if big { 10 } else { 6 };
    let energy_h = 5;
    let [speed, charts, energy] = Layout::vertical([
        Constraint::Length(speed_h),
        Constraint::Min(6),
        Constraint::Length(energy_h),
    ])
    .areas(left);
    charts::speed(f, speed, app, th);
    panels::energy(f, energy, app, th);
    // The right column: the loads, the dashboard at its own height, and below them the
    // psychrometric chart when 8 rows are left for it (120×40 and larger), so no row of the
    // dashboard stands empty.
    let (loads_h, dash_h, psy_min) = (12, 10, 8);
    let psy_right = right.height >= loads_h + dash_h + psy_min;
    if psy_right {
        let [loads, dash, psy] = Layout::vertical([
            Constraint::Length(loads_h),
            Constraint::Length(dash_h),
            Constraint::Min(psy_min),
        ])
        .areas(right);
        panels::loads(f, loads, app, th);
        panels::dashboard(f, dash, app, th);
        charts::psychro_chart(f, psy, app, th);
    } else {
        let [loads, dash] =
            Layout::vertical([Constraint::Length(loads_h), Constraint::Min(dash_h)]).areas(right);
        panels::loads(f, loads, app, th);
        panels::dashboard(f, dash, app, th);
    }
    // The left charts: all three when they have 7 rows each, else the one `v` picks, or the
    // psychrometric chart (`p`) when the right column has no room for it (it is never shown
    // twice).
    if app.psychro && !psy_right {
        charts::psychro_chart(f, charts, app, th);
    } else if charts.height >= 21 {
        let [a, b, c] = Layout::vertical([
            Constraint::Percentage(44),
            Constraint::Percentage(28),
            Constraint::Percentage(28),
        ])
        .areas(charts);
        charts::thermal(f, a, app, th);
        charts::humidity(f, b, app, th);
        charts::co2(f, c, app, th);
    } else {
        match app.chart {
            0 => charts::thermal(f, charts, app, th),
            1 => charts::humidity(f, charts, app, th),
            _ => charts::co2(f, charts, app, th),
        }
    }

    if app.help {
        help(f, area, keys, th);
    } else if let Some((names, row)) = &app.picker {
        picker(f, area, names, *row, th);
    } else if let Some(s) = &app.summary {
        let text = crate::output::summary::table(s);
        summary(f, area, &text, app.scroll, app.run, th);
    }
}

fn centered(area: Rect, w: u16, h: u16) -> Rect {
    let w = w.min(area.width);
    let h = h.min(area.height);
    Rect {
        x: area.x + (area.width - w) / 2,
        y: area.y + (area.height - h) / 2,
        width: w,
        height: h,
    }
}

/// Break `text` into lines of at most `width` columns: a longer line breaks at spaces, its
/// rest indented under its start; lines that fit keep their alignment.
pub(crate) fn wrap(text: &str, width: usize) -> Vec<String> {
    let mut out = Vec::new();
    for line in text.lines() {
        if line.chars().count() <= width {
            out.push(line.to_string());
            continue;
        }
        let indent = line.len() - line.trim_start().len();
        let mut cur = " ".repeat(indent);
        let mut has_word = false;
        for word in words(line) {
            let word = word.as_str();
            let need = cur.chars().count() + usize::from(has_word) + word.chars().count();
            if has_word && need > width {
                out.push(std::mem::take(&mut cur));
                cur = " ".repeat(indent + 2);
                has_word = false;
            }
            if has_word {
                cur.push(' ');
            }
            cur.push_str(word);
            has_word = true;
        }
        out.push(cur);
    }
    out
}

/// A line's words, a unit kept with the number before it ("12 %", "after 30 s"), so a
/// wrap never leaves a unit at the start of a line.
fn words(line: &str) -> Vec<String> {
    let mut out: Vec<String> = Vec::new();
    for w in line.split_whitespace() {
        // A unit: short and not a number itself (%, °C, s, kJ, ppm).
        let unit = w.chars().count() <= 4 && !w.starts_with(|c: char| c.is_ascii_digit());
        match out.last_mut() {
            Some(prev) if unit && prev.ends_with(|c: char| c.is_ascii_digit()) => {
                prev.push(' ');
                prev.push_str(w);
            }
            _ => out.push(w.to_string()),
        }
    }
    out
}

/// The end-of-cycle summary: wrapped to the screen, scrolled with ↑↓.
/// `run`: the workbench's run number (1 the first): a restart's popup names its run, or one
/// that ended at once at speed max looked like the last (userpass10 #5).
fn summary(f: &mut Frame, area: Rect, text: &str, scroll: u16, run: usize, th: &Theme) {
    let widest = text.lines().map(|l| l.chars().count()).max().unwrap_or(20);
    let w = (widest as u16 + 4).min(area.width);
    let lines = wrap(text, w.saturating_sub(4) as usize);
    let h = (lines.len() as u16 + 2).min(area.height);
    let visible = h.saturating_sub(2) as usize;
    let max_scroll = lines.len().saturating_sub(visible);
    let top = (scroll as usize).min(max_scroll);
    let more = max_scroll > 0;
    let which = if run > 1 {
        format!(", run {run}")
    } else {
        String::new()
    };
    let title = if more {
        format!(
            " end of cycle{which} {}/{} ↑↓ · R restart · L cycle · q quit ",
            top + visible,
            lines.len()
        )
    } else {
        format!(" end of cycle{which} — R restart · L another cycle · q quit ")
    };
    let r = centered(area, w.max(title.chars().count() as u16 + 2), h);
    let shown: Vec<Line> = lines
        .iter()
        .skip(top)
        .map(|l| Line::from(format!(" {l}")))
        .collect();
    f.render_widget(Clear, r);
    let block = Block::default()
        .borders(Borders::ALL)
        .title(Span::styled(title, th.title()));
    f.render_widget(Paragraph::new(shown).block(block), r);
}

fn popup(f: &mut Frame, area: Rect, title: &str, text: &str, th: &Theme) {
    let lines: Vec<Line> = text.lines().map(|l| Line::from(l.to_string())).collect();
    let w = lines
        .iter()
        .map(|l| l.width() as u16)
        .max()
        .unwrap_or(20)
        .max(title.chars().count() as u16)
        + 2;
    let r = centered(area, w, lines.len() as u16 + 2);
    f.render_widget(Clear, r);
    let block = Block::default()
        .borders(Borders::ALL)
        .title(Span::styled(title.to_string(), th.title()));
    f.render_widget(Paragraph::new(lines).block(block), r);
}

fn help(f: &mut Frame, area: Rect, keys: &Keymap, th: &Theme) {
    let help = keys.help();
    let kw = help
        .iter()
        .map(|(k, _)| k.chars().count())
        .max()
        .unwrap_or(8);
    let dw = help
        .iter()
        .map(|(_, d)| d.chars().count())
        .max()
        .unwrap_or(20);
    // Two columns when one does not fit the height (the key column as wide as its keys).
    let two = help.len() + 2 > area.height as usize;
    let col = |(k, d): &(String, &str)| {
        let kpad = kw.saturating_sub(k.chars().count());
        let dpad = dw.saturating_sub(d.chars().count());
        format!(" {k}{} {d}{}", " ".repeat(kpad), " ".repeat(dpad))
    };
    let per_col = if two {
        help.len().div_ceil(2)
    } else {
        help.len()
    };
    let text: String = (0..per_col)
        .map(|i| match (two, help.get(i + per_col)) {
            (true, Some(right)) => format!("{}{}\n", col(&help[i]), col(right)),
            _ => format!("{}\n", col(&help[i])),
        })
        .collect();
    popup(
        f,
        area,
        " keys (remap in config.toml [tui.keys]) · any key closes ",
        &text,
        th,
    );
}

fn picker(f: &mut Frame, area: Rect, names: &[String], row: usize, th: &Theme) {
    let h = (names.len() as u16 + 2).min(area.height);
    let r = centered(area, 36, h);
    let skip = row.saturating_sub(h.saturating_sub(3) as usize);
    let lines: Vec<Line> = names
        .iter()
        .enumerate()
        .skip(skip)
        .map(|(i, n)| {
            let st = if i == row {
                th.selected()
            } else {
                Default::default()
            };
            Line::from(Span::styled(format!(" {n:<32}"), st))
        })
        .collect();
    f.render_widget(Clear, r);
    let block = Block::default()
        .borders(Borders::ALL)
        .title(Span::styled(" cycle · ↑↓ then Enter · Esc ", th.title()));
    f.render_widget(Paragraph::new(lines).block(block), r);
}

#[cfg(test)]
mod tests {
    use super::wrap;

    #[test]
    fn wrapping_keeps_every_word_within_the_width() {
        let text = "cabin\n  final 27.34 °C, 48.1 % RH, 612 ppm CO₂; max 31.20 °C, mean 28.91 °C (ambient 30.0 °C)";
        let lines = wrap(text, 40);
        assert_eq!(lines[0], "cabin");
        assert!(lines.iter().all(|l| l.chars().count() <= 40), "{lines:?}");
        assert!(lines[1].starts_with("  final"), "{lines:?}");
        assert!(lines[2].starts_with("    "), "{lines:?}");
        let words = |s: &str| s.split_whitespace().map(String::from).collect::<Vec<_>>();
        assert_eq!(words(&lines.join(" ")), words(text));
    }

    #[test]
    fn a_unit_stays_with_its_number() {
        let text = "  driver at the end: radiant 30.72 °C, operative 27.77 °C, PMV 0.58, PPD 12 %";
        for width in 30..text.len() {
            for l in wrap(text, width) {
                let t = l.trim_start();
                assert!(
                    !(t.starts_with('%') || t.starts_with("°C")),
                    "width {width}: `{l}`"
                );
            }
        }
    }
}
