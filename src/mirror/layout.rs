//! The viewer's default layout, sized for a 1600×900 window: the road, a chase view of the
//! car and the event log on the left; on the right the two plots with many series side by side
//! and tall enough that every legend entry shows (temperatures, 8; loads, 10), then a row of
//! four (relative humidity, humidity ratio, CO₂, outside convection) and a row of three (HVAC
//! heat, electric power, speed), each tall enough for several y labels. Quantities of different
//! units never share an axis, and titles are short enough for the narrow panels. The blueprint,
//! selection and time panels start collapsed, so the plots have the window's width.
//!
//! The plots' time axis: a recording opened later shows the whole run (the viewer's own
//! default for more than 60 s of data is the 60 s around the time cursor); a live viewer
//! shows 0 to five minutes ([`super::view::LIVE_WINDOW_S`]) while the run is younger than
//! that (the data start at the left edge and fill the plot), then from five minutes before
//! the time cursor to the newest data (the last minutes while the cursor follows the run); a
//! live run shorter than the window shows 0 to its end.
//!
//! The 0.36.3 viewer shows a clone of the blueprint it was sent, so a time axis changed later
//! reaches it only with a new blueprint: the mirror sends the layout again when the run
//! passes five minutes ([`Window::after`]). A layout changed by hand in a live viewer during
//! the run's first five minutes goes back to this one then.

use super::scene::FORCES;
use super::series::SERIES;
use super::view::{Window, straight_road_eye};
use rerun::RecordingStream;
use rerun::blueprint::components::PanelState;
use rerun::blueprint::{
    Blueprint, BlueprintActivation, BlueprintPanel, ContainerLike, Horizontal, SelectionPanel,
    Spatial3DView, TextLogView, TimePanel, TimeSeriesView, Vertical,
};
use rerun::datatypes::{TimeInt, TimeRange, TimeRangeBoundary};
use rerun::external::re_log_types::BlueprintActivationCommand;
use rerun::external::re_sdk_types::blueprint::archetypes::{EyeControls3D, PlotLegend, TimeAxis};
use rerun::log::LogMsg;

/// The plots' view range for a window.
fn range(window: Window) -> TimeRange {
    let ns = |s: f64| TimeInt((s * 1e9).round() as i64);
    match window {
        Window::Whole => TimeRange::EVERYTHING,
        Window::Cycle(end_s) | Window::Filling(end_s) => TimeRange {
            start: TimeRangeBoundary::Absolute(ns(0.0)),
            end: TimeRangeBoundary::Absolute(ns(end_s)),
        },
        Window::Trailing(span_s) => TimeRange {
            start: TimeRangeBoundary::CursorRelative(ns(-span_s)),
            end: TimeRangeBoundary::Infinite,
        },
    }
}

/// A plot's blueprint path (for its time axis and legend) and how many series it shows.
type Plot = (String, usize);

/// A time-series view; its blueprint path and series count are kept in `plots`.
fn series(plots: &mut Vec<Plot>, name: &str, origin: &str, contents: &[&str]) -> ContainerLike {
    let v = TimeSeriesView::new(name).with_origin(origin);
    let c: ContainerLike = if contents.is_empty() {
        v.into()
    } else {
        v.with_contents(contents.iter().map(|c| format!("$origin/{c}")))
            .into()
    };
    let shown = if contents.is_empty() {
        let under = format!("{origin}/");
        SERIES.iter().filter(|s| s.path.starts_with(&under)).count()
    } else {
        contents.len()
    };
    if let ContainerLike::View(view) = &c {
        plots.push((view.blueprint_path().to_string(), shown));
    }
    c
}

pub(super) fn send(rec: &RecordingStream, window: Window, road: &[[f64; 2]]) -> Result<(), String> {
    let mut plots = Vec::new();
    let p = &mut plots;
    // The whole road, and a chase view: a 3D view whose origin is the vehicle moves its
    // camera with the car, so the turning wheels stay in frame; the force arrows are in the
    // world frame and drawn there relative to the car.
    let world: ContainerLike = Spatial3DView::new("Road").with_origin("/world").into();
    let road_eye = match (&world, straight_road_eye(road)) {
        (ContainerLike::View(view), Some((eye, target))) => Some((
            view.blueprint_path().to_string(),
            EyeControls3D::new()
                .with_position(eye)
                .with_look_target(target)
                .with_eye_up([0.0f32, 0.0, 1.0]),
        )),
        _ => None,
    };
    let chase: ContainerLike = Spatial3DView::new("Vehicle and wheel forces")
        .with_origin("/world/vehicle")
        .with_contents(["$origin/**".to_string(), FORCES.to_string()])
        .into();
    let events: ContainerLike = TextLogView::new("Events").with_origin("/events").into();
    let left = Vertical::new([world, chase, events]).with_row_shares([2.0, 2.0, 1.0]);
    // Heights at 1600×900 (about 845 px for the views, 22 px of each a title and 20 px its
    // time labels, 23 px a legend row): the top row ~375 px, the legends of 8 and 10 series
    // need ~260 and ~300; the rows below ~235 px each.
    let right = Vertical::new([
        Horizontal::new([
            series(p, "Temperatures (°C)", "/thermal", &[]),
            series(p, "Loads (W, + heats the cabin)", "/loads", &[]),
        ])
        .into(),
        Horizontal::new([
            series(p, "RH (0–1)", "/humidity", &["cabin_rh", "vent_rh"]),
            series(p, "Humidity (kg/kg)", "/humidity", &["cabin_w_kg_kg"]),
            series(p, "CO₂ (ppm)", "/air", &[]),
            series(p, "Outside h (W/m²K)", "/convection", &[]),
        ])
        .into(),
        Horizontal::new([
            series(p, "HVAC heat (W)", "/hvac", &["q_evap_w", "q_heater_w"]),
            series(
                p,
                "Electric (W)",
                "/hvac",
                &["p_compressor_w", "p_blower_w", "p_heater_w"],
            ),
            series(p, "Speed (m/s)", "/vehicle", &["speed_mps"]),
        ])
        .into(),
    ])
    .with_row_shares([1.6, 1.0, 1.0]);
    let root = Horizontal::new([left.into(), right.into()]).with_column_shares([1.0, 1.6]);
    let blueprint = Blueprint::new(root)
        .with_blueprint_panel(BlueprintPanel::from_state(PanelState::Collapsed))
        .with_selection_panel(SelectionPanel::from_state(PanelState::Collapsed))
        .with_time_panel(TimePanel::new().with_state(PanelState::Collapsed));
    send_with_properties(rec, &blueprint, &plots, range(window), road_eye)
        .map_err(|e| e.to_string())
}

/// Send `blueprint` with each plot's time axis set to `range`, the legend of a plot of one
/// series hidden (its title names it, and the legend covered the data's lower left:
/// userpass10 #31), and the road view's eye when one is given. The SDK's views have no setters for these view properties (0.36.3), so the
/// blueprint's messages are taken from a stream in memory, and each property is logged into
/// the same blueprint store, at the path the viewer reads it from (`view/ID/TimeAxis`,
/// `view/ID/EyeControls3D`), before the blueprint is activated.
fn send_with_properties(
    rec: &RecordingStream,
    blueprint: &Blueprint,
    plots: &[Plot],
    range: TimeRange,
    road_eye: Option<(String, EyeControls3D)>,
) -> rerun::RecordingStreamResult<()> {
    let (capture, taken) = rerun::RecordingStreamBuilder::new("cabin").memory()?;
    blueprint.send(&capture, BlueprintActivation::default())?;
    let mut msgs: Vec<LogMsg> = taken
        .take()
        .into_iter()
        .filter(|m| !matches!(m, LogMsg::BlueprintActivationCommand(_)))
        .filter(|m| m.store_id().is_blueprint())
        .collect();
    let Some(id) = msgs.first().map(|m| m.store_id().clone()) else {
        return Ok(());
    };
    let (props, taken) = rerun::RecordingStreamBuilder::new(id.application_id().clone())
        .recording_id(id.recording_id().clone())
        .blueprint()
        .memory()?;
    props.set_time_sequence("blueprint", 0);
    for (path, shown) in plots {
        props.log(
            format!("{path}/TimeAxis"),
            &TimeAxis::new().with_view_range(range),
        )?;
        if *shown == 1 {
            props.log(
                format!("{path}/PlotLegend"),
                &PlotLegend::new().with_visible(false),
            )?;
        }
    }
    if let Some((path, eye)) = road_eye {
        props.log(format!("{path}/EyeControls3D"), &eye)?;
    }
    msgs.extend(
        taken
            .take()
            .into_iter()
            .filter(|m| matches!(m, LogMsg::ArrowMsg(..)) && *m.store_id() == id),
    );
    rec.send_blueprint(
        msgs,
        BlueprintActivationCommand {
            blueprint_id: id,
            make_active: true,
            make_default: true,
        },
    );
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mirror::Mode;

    #[test]
    fn a_file_shows_the_whole_run_a_live_viewer_a_window() {
        let save = Mode::Save("x.rrd".into());
        assert_eq!(range(Window::of(&save, 1369.0)), TimeRange::EVERYTHING);
        // Nanoseconds on the duration timeline, relative to the cursor when trailing.
        assert_eq!(
            range(Window::Trailing(300.0)).start,
            TimeRangeBoundary::CursorRelative(TimeInt(-300_000_000_000))
        );
        assert_eq!(
            range(Window::Trailing(300.0)).end,
            TimeRangeBoundary::Infinite
        );
        assert_eq!(
            range(Window::Cycle(112.0)).end,
            TimeRangeBoundary::Absolute(TimeInt(112_000_000_000))
        );
        // A long live run starts at the data: 0 to 300 s, not 300 s before a cursor near 0.
        assert_eq!(
            range(Window::of(&Mode::Spawn, 600.0)),
            TimeRange {
                start: TimeRangeBoundary::Absolute(TimeInt(0)),
                end: TimeRangeBoundary::Absolute(TimeInt(300_000_000_000)),
            }
        );
    }
}
