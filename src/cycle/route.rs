//! Where the vehicle is: a pose for every instant, from the cycle's own geometry (a lap track,
//! or x/y columns) or, for a bare speed trace, a configured route (a straight road, or laps
//! of a track).

use super::track::{Track, TrackDef};
use super::{Cycle, CycleSample, LAP_TOML};
use serde::{Deserialize, Serialize};

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RouteKind {
    /// A straight road at `heading_deg`.
    Straight,
    /// Laps of the track named by `track`.
    Track,
}

/// Where a cycle without geometry of its own is driven (config section `[route]`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RouteParams {
    pub kind: RouteKind,
    /// Heading of the straight road, degrees counter-clockwise from east (90 = north).
    pub heading_deg: f64,
    /// Track for `kind = "track"`: `lap` (the shipped circuit) or a track file's path.
    pub track: String,
}

impl Default for RouteParams {
    fn default() -> Self {
        Self {
            kind: RouteKind::Straight,
            heading_deg: 0.0,
            track: "lap".into(),
        }
    }
}

#[derive(Debug, Clone, PartialEq)]
pub enum Route {
    /// A straight road; the heading's sine and cosine are kept (the pose is asked every step).
    Straight {
        yaw_rad: f64,
        sin_cos: (f64, f64),
    },
    Track(Track),
    /// Positions per cycle sample with the yaw of each segment (held through stops).
    Xy {
        x: Vec<f64>,
        y: Vec<f64>,
        yaw: Vec<f64>,
    },
}

/// Pose and lateral acceleration at one instant.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Pose {
    pub x_m: f64,
    pub y_m: f64,
    /// Radians counter-clockwise from east.
    pub yaw_rad: f64,
    /// Positive toward the left, m/s².
    pub a_lat_mps2: f64,
}

impl Route {
    /// The route a cycle is driven on.
    pub fn for_cycle(c: &Cycle, p: &RouteParams) -> Result<Route, String> {
        if let Some(t) = &c.track {
            return Ok(Route::Track(t.clone()));
        }
        if let Some((x, y)) = &c.xy_m {
            let mut yaw = Vec::with_capacity(x.len());
            let mut last = p.heading_deg.to_radians();
            for i in 0..x.len() {
                let j = (i + 1).min(x.len() - 1);
                let i0 = if j == i { i.saturating_sub(1) } else { i };
                let (dx, dy) = (x[j] - x[i0], y[j] - y[i0]);
                if dx.hypot(dy) > 1e-6 {
                    last = dy.atan2(dx);
                }
                yaw.push(last);
            }
            return Ok(Route::Xy {
                x: x.clone(),
                y: y.clone(),
                yaw,
            });
        }
        match p.kind {
            RouteKind::Straight => {
                let yaw_rad = p.heading_deg.to_radians();
                Ok(Route::Straight {
                    yaw_rad,
                    sin_cos: yaw_rad.sin_cos(),
                })
            }
            RouteKind::Track => {
                let def = if p.track == "lap" {
                    TrackDef::parse("cycles/lap.toml", LAP_TOML)?
                } else {
                    let text = crate::check::read_text(
                        std::path::Path::new(&p.track),
                        super::MAX_CYCLE_BYTES,
                    )
                    .map_err(|e| format!("route.track: {e}"))?;
                    TrackDef::parse(&p.track, &text)?
                };
                Ok(Route::Track(
                    def.build()
                        .map_err(|e| format!("route.track = {}: {e}", p.track))?,
                ))
            }
        }
    }

    /// Yaw and lateral acceleration at a cycle sample (what the step needs of the pose): on
    /// a straight road without computing the position.
    #[inline(always)]
    pub fn heading(&self, cycle: &Cycle, s: &CycleSample, hint: &mut usize) -> (f64, f64) {
        match self {
            Route::Straight { yaw_rad, .. } => (*yaw_rad, 0.0),
            _ => {
                let p = self.pose(cycle, s, hint);
                (p.yaw_rad, p.a_lat_mps2)
            }
        }
    }

    /// Pose at a cycle sample; `hint` carries the track segment between calls.
    #[inline(always)]
    pub fn pose(&self, cycle: &Cycle, s: &CycleSample, hint: &mut usize) -> Pose {
        match self {
            Route::Straight { yaw_rad, sin_cos } => {
                let (sy, cy) = *sin_cos;
                Pose {
                    x_m: s.distance_m * cy,
                    y_m: s.distance_m * sy,
                    yaw_rad: *yaw_rad,
                    a_lat_mps2: 0.0,
                }
            }
            Route::Track(t) => {
                let (p, h) = t.at(s.distance_m, *hint);
                *hint = h;
                Pose {
                    x_m: p.x_m,
                    y_m: p.y_m,
                    yaw_rad: p.yaw_rad,
                    a_lat_mps2: s.speed_mps * s.speed_mps * p.curvature_1_m,
                }
            }
            Route::Xy { x, y, yaw } => {
                let i = s.index;
                let n = x.len();
                let j = (i + 1).min(n - 1);
                let (t0, t1) = (cycle.time_s[i], cycle.time_s[j]);
                let f = if t1 > t0 {
                    ((s.pass_t_s - t0) / (t1 - t0)).clamp(0.0, 1.0)
                } else {
                    0.0
                };
                let dyaw = (yaw[j] - yaw[i] + std::f64::consts::PI)
                    .rem_euclid(std::f64::consts::TAU)
                    - std::f64::consts::PI;
                let rate = if t1 > t0 { dyaw / (t1 - t0) } else { 0.0 };
                Pose {
                    x_m: x[i] + f * (x[j] - x[i]),
                    y_m: y[i] + f * (y[j] - y[i]),
                    yaw_rad: yaw[i] + f * dyaw,
                    a_lat_mps2: s.speed_mps * rate,
                }
            }
        }
    }
}

impl Route {
    /// The road as a polyline in the world plane, m: what a viewer draws under the car. A
    /// straight road runs from the start to the cycle's last distance; a track is one lap at
    /// 2 m spacing; x/y geometry is decimated to at most 10,000 points.
    pub fn polyline(&self, cycle: &Cycle) -> Vec<[f64; 2]> {
        match self {
            Route::Straight { sin_cos, .. } => {
                let d = cycle.total_distance_m().max(1.0);
                vec![[0.0, 0.0], [d * sin_cos.1, d * sin_cos.0]]
            }
            Route::Track(t) => {
                let n = ((t.length_m / 2.0).ceil() as usize).max(8);
                let mut hint = 0;
                (0..=n)
                    .map(|k| {
                        // The last point lands exactly on the start (a closed loop).
                        let s = (k as f64 * t.length_m / n as f64).min(t.length_m * (1.0 - 1e-12));
                        let (p, h) = t.at(if k == n { 0.0 } else { s }, hint);
                        hint = if k == n { 0 } else { h };
                        [p.x_m, p.y_m]
                    })
                    .collect()
            }
            Route::Xy { x, y, .. } => {
                let step = x.len().div_ceil(10_000).max(1);
                let mut pts: Vec<[f64; 2]> =
                    (0..x.len()).step_by(step).map(|i| [x[i], y[i]]).collect();
                if let (Some(&lx), Some(&ly)) = (x.last(), y.last())
                    && pts.last() != Some(&[lx, ly])
                {
                    pts.push([lx, ly]);
                }
                pts
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cycle::{Cycle, load};
    use std::path::Path;

    fn drive(c: &Cycle, r: &Route) -> Vec<Pose> {
        let mut hint = (0, 0);
        let mut out = Vec::new();
        for k in 0..=(c.duration_s() as usize) {
            let s = c.sample(k as f64, hint.0);
            hint.0 = s.index;
            out.push(r.pose(c, &s, &mut hint.1));
        }
        out
    }

    #[test]
    fn straight_road_follows_its_heading() {
        let c = load("us06", Path::new(".")).unwrap();
        let p = RouteParams {
            kind: RouteKind::Straight,
            heading_deg: 90.0,
            track: "lap".into(),
        };
        let r = Route::for_cycle(&c, &p).unwrap();
        let last = *drive(&c, &r).last().unwrap();
        assert!(last.x_m.abs() < 1e-6 && (last.y_m - c.total_distance_m()).abs() < 1e-6);
        assert_eq!(last.a_lat_mps2, 0.0);
    }

    #[test]
    fn bare_traces_can_lap_a_track() {
        let c = load("udds", Path::new(".")).unwrap();
        let p = RouteParams {
            kind: RouteKind::Track,
            heading_deg: 0.0,
            track: "lap".into(),
        };
        let r = Route::for_cycle(&c, &p).unwrap();
        let poses = drive(&c, &r);
        // The lap's bounding box (595 m main straight, ≈ 700 m tall) holds every pose, the
        // heading turns through corners and the car feels lateral acceleration in them.
        assert!(
            poses
                .iter()
                .all(|p| p.x_m > -50.0 && p.x_m < 700.0 && p.y_m > -100.0 && p.y_m < 800.0)
        );
        assert!(poses.iter().any(|p| p.a_lat_mps2 > 1.0));
        let yaws: Vec<f64> = poses.iter().map(|p| p.yaw_rad.sin()).collect();
        assert!(yaws.iter().any(|s| *s > 0.9) && yaws.iter().any(|s| *s < -0.9));
    }

    #[test]
    fn xy_columns_give_the_path() {
        let text = "time_s,speed_mps,x_m,y_m\n0,0,0,0\n10,10,50,50\n20,0,100,100\n";
        let c = crate::cycle::read::parse("xy", text).unwrap();
        let r = Route::for_cycle(&c, &RouteParams::default()).unwrap();
        let s = c.sample(15.0, 0);
        let mut h = 0;
        let p = r.pose(&c, &s, &mut h);
        assert!((p.x_m - 75.0).abs() < 1e-9 && (p.y_m - 75.0).abs() < 1e-9);
        assert!((p.yaw_rad - std::f64::consts::FRAC_PI_4).abs() < 1e-9);
    }
}
