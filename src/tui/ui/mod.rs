//! The one screen: layout by size, and the popups (help, cycle picker, end-of-cycle summary).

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
    let [top, body, bottom] = Layout::vertical([
        Constraint::Length(1),
        Constraint::Min(0),
        Constraint::Length(1),
    ])
    .areas(area);
    header::header(f, top, app, th);
    header::footer(f, bottom, app, keys, th);

    let [left, right] =
        Layout::horizontal([Constraint::Percentage(52), Constraint::Percentage(48)]).areas(body);
    let big = body.height >= 40;
    let speed_h = if big { 10 } else { 6 };
    let energy_h = 4;
    let [speed, charts, energy] = Layout::vertical([
        Constraint::Length(speed_h),
        Constraint::Min(6),
        Constraint::Length(energy_h),
    ])
    .areas(left);
    charts::speed(f, speed, app, th);
    panels::energy(f, energy, app, th);
    if app.psychro {
        charts::psychro_chart(f, charts, app, th);
    } else if big {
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
    if big {
        // Room for the psychrometric chart beside everything else.
        let [loads, dash, psy] = Layout::vertical([
            Constraint::Length(12),
            Constraint::Length(9),
            Constraint::Min(8),
        ])
        .areas(right);
        panels::loads(f, loads, app, th);
        panels::dashboard(f, dash, app, th);
        charts::psychro_chart(f, psy, app, th);
    } else {
        let [loads, dash] =
            Layout::vertical([Constraint::Length(12), Constraint::Min(9)]).areas(right);
        panels::loads(f, loads, app, th);
        panels::dashboard(f, dash, app, th);
    }

    if app.help {
        help(f, area, keys, th);
    } else if let Some((names, row)) = &app.picker {
        picker(f, area, names, *row, th);
    } else if let Some(s) = &app.summary {
        let text = crate::output::summary::table(s);
        popup(
            f,
            area,
            " end of cycle — R restart · L another cycle · q quit ",
            &text,
            th,
        );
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

fn popup(f: &mut Frame, area: Rect, title: &str, text: &str, th: &Theme) {
    let lines: Vec<Line> = text.lines().map(|l| Line::from(l.to_string())).collect();
    let w = lines
        .iter()
        .map(|l| l.width() as u16)
        .max()
        .unwrap_or(20)
        .max(title.len() as u16)
        + 4;
    let r = centered(area, w, lines.len() as u16 + 2);
    f.render_widget(Clear, r);
    let block = Block::default()
        .borders(Borders::ALL)
        .title(Span::styled(title.to_string(), th.title()));
    f.render_widget(Paragraph::new(lines).block(block), r);
}

fn help(f: &mut Frame, area: Rect, keys: &Keymap, th: &Theme) {
    let rows: Vec<String> = keys
        .help()
        .iter()
        .map(|(k, d)| format!(" {k:<12} {d:<25}"))
        .collect();
    // Two columns when one does not fit the height.
    let per_col = if rows.len() + 2 > area.height as usize {
        rows.len().div_ceil(2)
    } else {
        rows.len()
    };
    let text: String = (0..per_col)
        .map(|i| match rows.get(i + per_col) {
            Some(right) => format!("{}{}\n", rows[i], right),
            None => format!("{}\n", rows[i]),
        })
        .collect();
    popup(
        f,
        area,
        " keys (remap in config.toml [tui.keys]) — any key closes ",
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
        .title(Span::styled(" cycle — ↑↓ then + or L ", th.title()));
    f.render_widget(Paragraph::new(lines).block(block), r);
}
