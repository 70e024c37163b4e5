//! The heat balance at a glance, the HVAC dashboard and the energy so far.

use crate::physics::ModelParams;
use crate::physics::load::Load;
use crate::physics::model::StepOut;
use crate::tui::app::{App, CONTROLS, Control, ignored_by};
use crate::tui::theme::Theme;
use ratatui::Frame;
use ratatui::layout::Rect;
use ratatui::text::{Line, Span};
use ratatui::widgets::{Block, Borders, Paragraph};

/// The distance from which the HVAC's fuel is shown per 100 km and an EV's range penalty
/// as a share, m: before it, a few millilitres over a few metres read as hundreds of
/// L/100 km.
const MIN_PER_KM_M: f64 = 500.0;

/// `v`, or 0 when it rounds to zero watts: "-0" is no value (userpass10 #8).
fn unsigned_zero(v: f64) -> f64 {
    if v.abs() < 0.5 { 0.0 } else { v }
}

/// The nine loads as signed bars around a centre line, with their sum and h_out.
pub fn loads(f: &mut Frame, area: Rect, app: &App, th: &Theme) {
    let o = app.signals().out;
    let values = Load::NINE.map(|l| o.flows.loads[l]);
    let labels = Load::NINE.map(|l| l.info().label);
    let inner = area.width.saturating_sub(2) as usize;
    // name (11) value (8) then the bar space, split either side of the centre.
    let bar = inner.saturating_sub(21);
    let half = (bar / 2).max(1);
    let scale = values.iter().fold(100.0f64, |m, v| m.max(v.abs()));
    let mut lines = Vec::new();
    for (name, v) in labels.iter().zip(values) {
        let n = ((v.abs() / scale) * half as f64).round() as usize;
        let (left, right) = if v < 0.0 {
            (
                format!(
                    "{}{}",
                    " ".repeat(half - n.min(half)),
                    "█".repeat(n.min(half))
                ),
                " ".repeat(half),
            )
        } else {
            (
                " ".repeat(half),
                format!(
                    "{}{}",
                    "█".repeat(n.min(half)),
                    " ".repeat(half - n.min(half))
                ),
            )
        };
        let st = if v < 0.0 { th.cools() } else { th.heats() };
        lines.push(Line::from(vec![
            Span::raw(format!("{name:<11}")),
            Span::styled(format!("{:>7.0} ", unsigned_zero(v)), st),
            Span::styled(left, th.cools()),
            Span::styled("│", th.dim()),
            Span::styled(right, th.heats()),
        ]));
    }
    lines.push(Line::from(vec![
        Span::styled(format!("{:<6}", Load::Tot.info().label), th.title()),
        Span::styled(
            format!("{:>7.0} W", unsigned_zero(o.flows.loads[Load::Tot])),
            th.title(),
        ),
        Span::styled(format!(" · h_out {:.0} W/m²K", o.h_out_w_m2k), th.dim()),
    ]));
    let title = Line::from(vec![
        Span::styled(" heat balance, W ", th.title()),
        Span::styled("(+ heats) ", th.dim()),
    ]);
    f.render_widget(
        Paragraph::new(lines).block(Block::default().borders(Borders::ALL).title(title)),
        area,
    );
}

/// The Simscape dashboard: the controls as set, the selected one highlighted. A control the
/// current mode ignores is dimmed and says so (`auto`, `unused`: [`ignored_by`]); where the
/// controller runs something other than the setting (auto mode's fan, blend door, compressor
/// and recirculation), the row says what runs. States come from the model's signals: the
/// compressor runs when it draws power, not when the switch is on.
pub fn dashboard(f: &mut Frame, area: Rect, app: &App, th: &Theme) {
    let cfg = app.engine().params();
    let sig = app.signals();
    let o = &sig.out;
    let mode = cfg.control.mode;
    let compressor_w = o.flows.p_compressor_w;
    let compressing = compressor_w > 0.0;
    let mut lines = Vec::new();
    for (i, c) in CONTROLS.iter().enumerate() {
        let ignored = ignored_by(mode, *c);
        let (name, value, key) = control_row(*c, ignored, cfg, o);
        let st = if i == app.selected {
            th.selected()
        } else if ignored.is_some() {
            th.dim()
        } else {
            Default::default()
        };
        lines.push(Line::from(vec![
            Span::styled(format!(" {name:<11}{value:<18}"), st),
            Span::styled(format!("{key:>4}"), th.dim()),
        ]));
    }
    let compressor = if compressing {
        format!("compressor {:.1} kW", compressor_w / 1e3)
    } else {
        "compressor off".to_string()
    };
    lines.push(Line::from(Span::styled(
        format!(" vent {:.1} °C · {compressor}", sig.t_vent_c),
        th.dim(),
    )));
    let title = Line::from(vec![
        Span::styled(" HVAC ", th.title()),
        Span::raw(format!(
            "{} control{} ",
            mode.name(),
            if sig.fogged {
                " · glass fogged"
            } else if sig.fog_risk {
                " · fog risk"
            } else {
                ""
            }
        )),
    ]);
    f.render_widget(
        Paragraph::new(lines).block(Block::default().borders(Borders::ALL).title(title)),
        area,
    );
}

/// One control's row: its name, its value as set (and what runs instead, or why it is
/// ignored: `ignored`), and its keys.
fn control_row(
    c: Control,
    ignored: Option<&str>,
    cfg: &ModelParams,
    o: &StepOut,
) -> (&'static str, String, &'static str) {
    let on_off = |b: bool| if b { "on" } else { "off" };
    let compressing = o.flows.p_compressor_w > 0.0;
    match c {
        Control::AmbientT => ("ambient T", format!("{:.1} °C", cfg.ambient.t_c), "t/T"),
        Control::AmbientRh => (
            "ambient RH",
            format!("{:.0} %", cfg.ambient.rh * 100.0),
            "u/U",
        ),
        Control::Fan => {
            let set = cfg.hvac.fan_kg_s;
            let v = match ignored {
                Some("auto") => format!("auto {:.3} kg/s", o.fan_kg_s),
                Some(w) => format!("{set:.3} kg/s, {w}"),
                None if (o.fan_kg_s - set).abs() > 5e-4 => {
                    format!("{set:.3} → {:.3} kg/s", o.fan_kg_s)
                }
                None => format!("{set:.3} kg/s"),
            };
            ("fan", v, "f/F")
        }
        Control::Heat => {
            let v = match ignored {
                Some("auto") => format!("auto, blend {:.2}", o.blend),
                Some(w) => format!("{:.1} ({w})", cfg.hvac.heat),
                None => format!("{:.1}", cfg.hvac.heat),
            };
            ("heat dial", v, "e/E")
        }
        Control::Ac => {
            let v = match ignored {
                Some(w) => format!("{} ({w})", on_off(cfg.hvac.ac)),
                None if compressing != cfg.hvac.ac => {
                    format!("{} → compr. {}", on_off(cfg.hvac.ac), on_off(compressing))
                }
                None => on_off(cfg.hvac.ac).to_string(),
            };
            ("AC", v, "a")
        }
        Control::Recirc => {
            let set = if cfg.hvac.recirc { 1.0 } else { 0.0 };
            let v = match ignored {
                Some(w) => format!("{} ({w})", on_off(cfg.hvac.recirc)),
                None if (o.recirc_frac - set).abs() > 0.005 => format!(
                    "{} → {:.0} %",
                    on_off(cfg.hvac.recirc),
                    o.recirc_frac * 100.0
                ),
                None => on_off(cfg.hvac.recirc).to_string(),
            };
            ("recirc", v, "r")
        }
        Control::Setpoint => {
            let v = match ignored {
                Some(w) => format!("{:.1} °C ({w})", cfg.control.setpoint_c),
                None => format!("{:.1} °C", cfg.control.setpoint_c),
            };
            ("set-point", v, "+/-")
        }
    }
}

/// Energy so far: evaporator, compressor, blower, heater; fuel or battery.
pub fn energy(f: &mut Frame, area: Rect, app: &App, th: &Theme) {
    let s = app.engine().summary(0.0);
    let inner = area.width.saturating_sub(2);
    let kj = |n: &str, v: f64| format!("{n} {v:.0} kJ");
    let parts = [
        kj("evaporator", s.e_evap_kj),
        kj("compressor", s.e_compressor_kj),
        kj("blower", s.e_blower_kj),
        kj("heater", s.e_heater_kj),
        format!("water {:.0} g", s.condensate_g),
    ];
    // As many per line as fit.
    let mut lines: Vec<Line> = Vec::new();
    let mut cur = String::new();
    for p in parts {
        if !cur.is_empty() && cur.chars().count() + 3 + p.chars().count() > inner as usize {
            lines.push(Line::from(std::mem::take(&mut cur)));
        }
        cur = if cur.is_empty() {
            format!(" {p}")
        } else {
            format!("{cur} · {p}")
        };
    }
    lines.push(Line::from(cur));
    lines.push(
        match (
            s.fuel_hvac_l,
            s.fuel_hvac_l_per_100km,
            s.ev_hvac_kwh,
            s.ev_range_penalty_pct,
        ) {
            // Per distance once there is some: over the first metres 4.5 mL read as
            // 673 L/100 km (userpass10 #2).
            (Some(l), Some(l100), _, _) if s.distance_m >= MIN_PER_KM_M => Line::from(format!(
                " HVAC fuel {:.1} mL · {:.2} L/100 km",
                l * 1e3,
                l100
            )),
            (Some(l), Some(_), _, _) => Line::from(format!(
                " HVAC fuel {:.1} mL ({:.0} m driven)",
                l * 1e3,
                s.distance_m
            )),
            (Some(l), None, _, _) => {
                Line::from(format!(" HVAC fuel {:.1} mL (no distance driven)", l * 1e3))
            }
            (_, _, Some(kwh), Some(p)) if s.distance_m >= MIN_PER_KM_M => {
                Line::from(format!(" HVAC battery {kwh:.3} kWh · range −{p:.1} %"))
            }
            (_, _, Some(kwh), Some(_)) => Line::from(format!(
                " HVAC battery {kwh:.3} kWh ({:.0} m driven)",
                s.distance_m
            )),
            // Short enough for the panel at 80 columns (42 inside).
            (_, _, Some(kwh), None) if s.distance_m > 0.0 => {
                Line::from(format!(" HVAC battery {kwh:.3} kWh (net regen)"))
            }
            (_, _, Some(kwh), None) => {
                Line::from(format!(" HVAC battery {kwh:.3} kWh (not moved)"))
            }
            _ => Line::from(""),
        },
    );
    let title = Line::from(Span::styled(" energy so far ", th.title()));
    f.render_widget(
        Paragraph::new(lines).block(Block::default().borders(Borders::ALL).title(title)),
        area,
    );
}
