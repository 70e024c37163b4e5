//! What the mirror draws: the world (road, ground grid), the car (body, glass, four turning
//! wheels, wheel-force arrows), the trajectory in segments, the scalar series and the events.

use super::car;
use super::frames::{self, CarFrames, WHEELS, f32s, xyzw};
use super::series::SERIES;
use super::{Frame, RerunParams};
use crate::engine::Engine;
use rerun::RecordingStream;

type R = Result<(), String>;

fn err(e: impl std::fmt::Display) -> String {
    e.to_string()
}

/// The timeline every entity is logged on: simulated seconds.
pub const TIMELINE: &str = "sim_time";

/// The wheel-force arrows, in the world frame (tyre forces act in the road's plane).
pub const FORCES: &str = "/world/wheel_forces";

/// The mass-centre trajectory's look: the cabin amber of the workbench, 2 points wide.
fn trail_style(strips: rerun::LineStrips3D) -> rerun::LineStrips3D {
    strips
        .with_colors([rerun::Color::from_rgb(255, 176, 0)])
        .with_radii([rerun::Radius::new_ui_points(2.0)])
}

/// What the logging thread needs to know of the run (copied out of the engine).
pub(super) struct SceneInfo {
    cycle: String,
    pub(super) road: Vec<[f64; 2]>,
    car: CarFrames,
    /// Frames per simulated second and per trajectory segment.
    rate_hz: f64,
    segment_frames: usize,
    force_m_per_n: f64,
}

impl SceneInfo {
    pub(super) fn of(engine: &Engine, p: &RerunParams) -> SceneInfo {
        SceneInfo {
            cycle: engine.cycle().name.clone(),
            road: engine.road_polyline(),
            car: CarFrames::of(&engine.params().vehicle),
            rate_hz: p.rate_hz,
            segment_frames: ((p.trail_segment_s * p.rate_hz).round() as usize).max(2),
            force_m_per_n: p.force_m_per_kn / 1000.0,
        }
    }
}

/// Where each wheel's spin is logged: a child of the wheel's (static, translated) frame.
/// The 0.36.3 viewer drops an entity's static translation once a rotation-only transform is
/// logged later on the same entity, which drew every tyre at the car's origin.
pub fn spin_path(wheel: &str) -> String {
    format!("/world/vehicle/{wheel}/spin")
}

pub(super) struct Scene {
    /// The trajectory: points of the open segment, and how many segments are closed.
    open: Vec<[f32; 3]>,
    closed: usize,
    segment_frames: usize,
    car: CarFrames,
    force_m_per_n: f64,
    /// Frames and steps waiting to go out as columns (one chunk per entity per batch, which
    /// costs a fraction of one `log` per value).
    batch: Batch,
}

#[derive(Default)]
struct Batch {
    frame_t: Vec<f64>,
    translation: Vec<[f32; 3]>,
    attitude: Vec<rerun::Quaternion>,
    spin: Vec<rerun::Quaternion>,
    /// Twelve per frame (three per wheel), in the world: contact points and vectors.
    force_origins: Vec<[f32; 3]>,
    forces: Vec<[f32; 3]>,
    head: Vec<Vec<[f32; 3]>>,
    step_t: Vec<f64>,
    /// One column per series.
    values: Vec<Vec<f64>>,
}

/// Most frames per batch (a simulated minute at 25 Hz); the logging thread also sends a
/// batch every 200 ms of wall time, so a paced run is seen live.
pub(super) const BATCH_FRAMES: usize = 1500;

impl Scene {
    pub(super) fn new(info: &SceneInfo) -> Scene {
        Scene {
            open: Vec::with_capacity(info.segment_frames + 1),
            closed: 0,
            segment_frames: info.segment_frames,
            car: info.car.clone(),
            force_m_per_n: info.force_m_per_n,
            batch: Batch {
                values: vec![Vec::new(); SERIES.len()],
                ..Default::default()
            },
        }
    }

    pub(super) fn log_static(&mut self, rec: &RecordingStream, info: &SceneInfo) -> R {
        rec.log_static("/world", &rerun::ViewCoordinates::RIGHT_HAND_Z_UP())
            .map_err(err)?;
        // The road, and a ground grid around it for scale (50 m squares, at most 100 lines
        // a side).
        let road: Vec<[f32; 3]> = info
            .road
            .iter()
            .map(|p| [p[0] as f32, p[1] as f32, 0.0])
            .collect();
        rec.log_static(
            "/world/road",
            &rerun::LineStrips3D::new([road])
                .with_radii([rerun::Radius::new_scene_units(3.5)])
                .with_colors([rerun::Color::from_rgb(70, 70, 78)]),
        )
        .map_err(err)?;
        let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
        for p in &info.road {
            for k in 0..2 {
                lo[k] = lo[k].min(p[k]);
                hi[k] = hi[k].max(p[k]);
            }
        }
        let span = (hi[0] - lo[0]).max(hi[1] - lo[1]).max(100.0);
        let step = (span / 100.0).max(50.0);
        let snap = |v: f64| (v / step).floor() * step;
        let (x0, y0) = (snap(lo[0] - step), snap(lo[1] - step));
        let (x1, y1) = (hi[0] + 2.0 * step, hi[1] + 2.0 * step);
        let mut grid = Vec::new();
        let mut x = x0;
        while x <= x1 {
            grid.push(vec![[x as f32, y0 as f32, 0.0], [x as f32, y1 as f32, 0.0]]);
            x += step;
        }
        let mut y = y0;
        while y <= y1 {
            grid.push(vec![[x0 as f32, y as f32, 0.0], [x1 as f32, y as f32, 0.0]]);
            y += step;
        }
        rec.log_static(
            "/world/ground",
            &rerun::LineStrips3D::new(grid)
                .with_radii([rerun::Radius::new_ui_points(0.5)])
                .with_colors([rerun::Color::from_unmultiplied_rgba(120, 120, 120, 120)]),
        )
        .map_err(err)?;

        // The car: a lofted body with wheel arches, a glasshouse, four wheels (tyre and a
        // spoke so turning shows).
        let (body, glass) = car::body(&info.car);
        let mesh = |m: &car::Mesh| {
            rerun::Mesh3D::new(m.positions.iter().copied())
                .with_vertex_normals(m.normals.iter().copied())
                .with_triangle_indices(m.triangles.iter().copied())
        };
        rec.log_static(
            "/world/vehicle/body",
            &mesh(&body).with_albedo_factor(rerun::Color::from_rgb(190, 30, 35).0),
        )
        .map_err(err)?;
        rec.log_static(
            "/world/vehicle/cabin",
            &mesh(&glass)
                .with_albedo_factor(rerun::Color::from_unmultiplied_rgba(120, 170, 220, 170).0),
        )
        .map_err(err)?;
        // Cylinders run along z; a quarter turn about x lays them along the axle (y).
        let axle = rerun::Quaternion::from_xyzw([
            std::f32::consts::FRAC_1_SQRT_2,
            0.0,
            0.0,
            std::f32::consts::FRAC_1_SQRT_2,
        ]);
        let r = info.car.wheel_radius_m;
        for (name, p) in WHEELS.iter().zip(info.car.wheels) {
            // The wheel's frame: translated once, never rotated; the spin is its child's.
            rec.log_static(
                format!("/world/vehicle/{name}"),
                &rerun::Transform3D::from_translation([p.x as f32, p.y as f32, p.z as f32]),
            )
            .map_err(err)?;
            let spin = spin_path(name);
            rec.log_static(
                format!("{spin}/tyre"),
                &rerun::Cylinders3D::from_lengths_and_radii([0.22f32], [r as f32])
                    .with_quaternions([axle])
                    .with_colors([rerun::Color::from_rgb(25, 25, 25)])
                    .with_fill_mode(rerun::FillMode::Solid),
            )
            .map_err(err)?;
            rec.log_static(
                format!("{spin}/spoke"),
                &rerun::Boxes3D::from_half_sizes([[0.06f32, 0.125, (0.85 * r) as f32]])
                    .with_colors([rerun::Color::from_rgb(220, 220, 220)])
                    .with_fill_mode(rerun::FillMode::Solid),
            )
            .map_err(err)?;
        }
        // The force triads' colours are logged once; frames carry their world origins
        // (the contact points) and vectors.
        let colors: Vec<rerun::Color> = (0..4)
            .flat_map(|_| {
                [
                    rerun::Color::from_rgb(60, 120, 255),
                    rerun::Color::from_rgb(230, 60, 60),
                    rerun::Color::from_rgb(60, 200, 90),
                ]
            })
            .collect();
        rec.log_static(
            FORCES,
            &rerun::Arrows3D::update_fields().with_colors(colors),
        )
        .map_err(err)?;
        rec.log_static(
            "/world/trajectory/head",
            &trail_style(rerun::LineStrips3D::update_fields()),
        )
        .map_err(err)?;
        for s in SERIES {
            let mut style = rerun::SeriesLines::new()
                .with_names([s.name])
                .with_colors([rerun::Color::from_rgb(s.rgb[0], s.rgb[1], s.rgb[2])]);
            if s.path == "/loads/q_tot_w" {
                style = style.with_widths([super::series::NET_WIDTH_PX]);
            }
            rec.log_static(s.path, &style).map_err(err)?;
        }
        rec.set_duration_secs(TIMELINE, 0.0);
        rec.log(
            "/events",
            &rerun::TextLog::new(format!(
                "mirror: cycle {}, {} frames per simulated second",
                info.cycle, info.rate_hz
            ))
            .with_level(rerun::TextLogLevel::INFO),
        )
        .map_err(err)?;
        Ok(())
    }

    /// Take a frame into the batch (sent when full, or by `flush`).
    pub(super) fn log_frame(&mut self, rec: &RecordingStream, f: &Frame) -> R {
        let b = &mut self.batch;
        if let Some(sig) = &f.signals {
            b.step_t.push(sig.time_s);
            for (col, s) in b.values.iter_mut().zip(SERIES) {
                col.push((s.value)(sig));
            }
        }
        b.frame_t.push(f.t_s);
        let att = frames::attitude(f.pose.yaw_rad, f.pitch_deg, f.roll_deg);
        let world = frames::body_to_world(f.pose.x_m, f.pose.y_m, att);
        b.translation
            .push([f.pose.x_m as f32, f.pose.y_m as f32, 0.0]);
        b.attitude.push(rerun::Quaternion::from_xyzw(xyzw(&att)));
        b.spin.push(rerun::Quaternion::from_xyzw(xyzw(&frames::spin(
            f.distance_m,
            self.car.wheel_radius_m,
        ))));
        // The thesis's force triads: vertical, longitudinal, lateral per tyre, drawn from
        // the contact patches in the world.
        let contacts = self.car.contacts_world(&world);
        let forces = self
            .car
            .forces_world(f.pose.yaw_rad, &f.wheel_forces_n, self.force_m_per_n);
        for (c, triad) in contacts.iter().zip(&forces) {
            for v in triad {
                b.force_origins.push([c.x as f32, c.y as f32, 0.0]);
                b.forces.push(f32s(v));
            }
        }
        self.trail(rec, f.t_s, [f.pose.x_m as f32, f.pose.y_m as f32, 0.05])?;
        if self.batch.frame_t.len() >= BATCH_FRAMES {
            self.flush(rec)?;
        }
        Ok(())
    }

    /// Send what the batch holds, as one chunk per entity.
    pub(super) fn flush(&mut self, rec: &RecordingStream) -> R {
        use rerun::TimeColumn;
        let b = &mut self.batch;
        if !b.step_t.is_empty() {
            let times = TimeColumn::new_duration_secs(TIMELINE, b.step_t.drain(..));
            for (col, s) in b.values.iter_mut().zip(SERIES) {
                let cols = rerun::Scalars::new(col.drain(..))
                    .columns_of_unit_batches()
                    .map_err(err)?;
                rec.send_columns(s.path, [times.clone()], cols)
                    .map_err(err)?;
            }
        }
        if b.frame_t.is_empty() {
            return Ok(());
        }
        let n = b.frame_t.len();
        let times = TimeColumn::new_duration_secs(TIMELINE, b.frame_t.drain(..));
        let body = rerun::Transform3D::update_fields()
            .with_many_translation(b.translation.drain(..))
            .with_many_quaternion(b.attitude.drain(..))
            .columns_of_unit_batches()
            .map_err(err)?;
        rec.send_columns("/world/vehicle", [times.clone()], body)
            .map_err(err)?;
        let spins: Vec<rerun::Quaternion> = b.spin.drain(..).collect();
        for name in WHEELS {
            let cols = rerun::Transform3D::update_fields()
                .with_many_quaternion(spins.iter().copied())
                .columns_of_unit_batches()
                .map_err(err)?;
            rec.send_columns(spin_path(name), [times.clone()], cols)
                .map_err(err)?;
        }
        let arrows = rerun::Arrows3D::update_fields()
            .with_origins(b.force_origins.drain(..))
            .with_vectors(b.forces.drain(..))
            .columns(std::iter::repeat_n(12, n))
            .map_err(err)?;
        rec.send_columns(FORCES, [times.clone()], arrows)
            .map_err(err)?;
        let heads = rerun::LineStrips3D::new(b.head.drain(..))
            .columns(std::iter::repeat_n(1, n))
            .map_err(err)?;
        rec.send_columns("/world/trajectory/head", [times], heads)
            .map_err(err)
    }

    /// The trajectory: each closed segment is logged once (at the time it closes) on its own
    /// entity; the open one is drawn as a light head (at most 5 points) every frame. Every
    /// frame adds a bounded amount, so the recording grows linearly with the run.
    fn trail(&mut self, rec: &RecordingStream, t_s: f64, p: [f32; 3]) -> R {
        self.open.push(p);
        if self.open.len() > self.segment_frames {
            rec.set_duration_secs(TIMELINE, t_s);
            self.close_segment(rec)?;
            self.open.push(p);
        }
        let stride = self.open.len().div_ceil(4).max(1);
        let mut head: Vec<[f32; 3]> = self.open.iter().step_by(stride).copied().collect();
        if head.last() != Some(&p) {
            head.push(p);
        }
        self.batch.head.push(head);
        Ok(())
    }

    pub(super) fn log_event(&mut self, rec: &RecordingStream, t_s: f64, text: &str) -> R {
        rec.set_duration_secs(TIMELINE, t_s);
        rec.log(
            "/events",
            &rerun::TextLog::new(text).with_level(rerun::TextLogLevel::INFO),
        )
        .map_err(err)
    }

    /// Send the batch and close the open trajectory segment.
    pub(super) fn finish(&mut self, rec: &RecordingStream) -> R {
        self.flush(rec)?;
        if self.open.len() >= 2 {
            self.close_segment(rec)?;
        }
        Ok(())
    }

    /// Log the open segment on its own entity, at the stream's current time, and start over.
    fn close_segment(&mut self, rec: &RecordingStream) -> R {
        rec.log(
            format!("/world/trajectory/{:05}", self.closed),
            &trail_style(rerun::LineStrips3D::new([self.open.as_slice()])),
        )
        .map_err(err)?;
        self.closed += 1;
        self.open.clear();
        Ok(())
    }
}
