//! The viewer's default layout: the road, a chase view of the car and the event log on the left, stacked time
//! series on the right (temperatures; humidity, CO₂ and convection; loads; HVAC powers and
//! the vehicle).

use rerun::RecordingStream;
use rerun::blueprint::{
    Blueprint, BlueprintActivation, ContainerLike, Horizontal, Spatial3DView, TextLogView,
    TimeSeriesView, Vertical,
};

fn series(name: &str, origin: &str) -> ContainerLike {
    TimeSeriesView::new(name).with_origin(origin).into()
}

pub(super) fn send(rec: &RecordingStream) -> Result<(), String> {
    // The whole road, and a chase view: a 3D view whose origin is the vehicle moves its
    // camera with the car, so the turning wheels and the force arrows stay in frame.
    let world: ContainerLike = Spatial3DView::new("Road").with_origin("/world").into();
    let chase: ContainerLike = Spatial3DView::new("Vehicle and wheel forces")
        .with_origin("/world/vehicle")
        .with_contents(["$origin/**"])
        .into();
    let events: ContainerLike = TextLogView::new("Events").with_origin("/events").into();
    let left = Vertical::new([world, chase, events]).with_row_shares([2.0, 2.0, 1.0]);
    let powers: ContainerLike = TimeSeriesView::new("HVAC powers (W)")
        .with_origin("/hvac")
        .with_contents([
            "$origin/q_evap_w",
            "$origin/q_heater_w",
            "$origin/p_compressor_w",
            "$origin/p_blower_w",
            "$origin/p_heater_w",
        ])
        .into();
    let vehicle: ContainerLike = TimeSeriesView::new("Speed (m/s)")
        .with_origin("/vehicle")
        .with_contents(["$origin/speed_mps"])
        .into();
    let right = Vertical::new([
        series("Temperatures (°C)", "/thermal"),
        Horizontal::new([
            series("Relative humidity", "/humidity"),
            series("CO₂ (ppm)", "/air"),
            series("Outside h (W/m²K)", "/convection"),
        ])
        .into(),
        series("Loads (W, + heats the cabin)", "/loads"),
        Horizontal::new([powers, vehicle]).into(),
    ])
    .with_row_shares([1.0, 1.0, 1.2, 1.0]);
    let root = Horizontal::new([left.into(), right.into()]).with_column_shares([1.0, 1.0]);
    Blueprint::new(root)
        .send(rec, BlueprintActivation::default())
        .map_err(|e| e.to_string())
}
