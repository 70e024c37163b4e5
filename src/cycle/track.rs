//! Closed test circuits built from straights and arcs, with pose by distance along them.

use serde::Deserialize;

/// One piece of track: a straight, or an arc (angle positive turning left).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SegmentDef {
    #[serde(default)]
    pub straight_m: Option<f64>,
    #[serde(default)]
    pub arc_radius_m: Option<f64>,
    #[serde(default)]
    pub arc_angle_deg: Option<f64>,
}

/// A track file (`cycles/lap.toml`): the lap limits and the segments.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TrackDef {
    pub name: String,
    /// Lateral acceleration the driver holds through corners, m/s².
    pub a_lat_max_mps2: f64,
    /// Longitudinal acceleration and braking limits, m/s².
    pub a_accel_max_mps2: f64,
    pub a_brake_max_mps2: f64,
    /// Top speed, m/s.
    pub v_max_mps: f64,
    /// Heading of the first segment, degrees counter-clockwise from east.
    #[serde(default)]
    pub start_heading_deg: f64,
    pub segment: Vec<SegmentDef>,
}

#[derive(Debug, Clone, Copy, PartialEq)]
struct Seg {
    s0: f64,
    len: f64,
    /// Curvature, 1/m (positive left).
    k: f64,
    x0: f64,
    y0: f64,
    yaw0: f64,
}

/// A built track: segments laid end to end from the origin.
#[derive(Debug, Clone, PartialEq)]
pub struct Track {
    segs: Vec<Seg>,
    pub length_m: f64,
}

/// Pose on the track.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct TrackPose {
    pub x_m: f64,
    pub y_m: f64,
    pub yaw_rad: f64,
    pub curvature_1_m: f64,
}

/// The shortest and longest lap, m: shorter has no room to speed up and brake; longer than
/// any circuit (the Nordschleife with the GP track is 25 km) only costs memory.
pub const MIN_LENGTH_M: f64 = 10.0;
pub const MAX_LENGTH_M: f64 = 50_000.0;

/// The shortest straight, m (a zero-length piece is a typo, not a track).
pub const MIN_STRAIGHT_M: f64 = 0.1;

impl TrackDef {
    pub fn parse(file: &str, text: &str) -> Result<TrackDef, String> {
        let d: TrackDef =
            toml::from_str(text).map_err(|e| crate::check::toml_error(file, text, &e))?;
        d.validate().map_err(|(seg, m)| {
            // The line of the segment's `[[segment]]` header, found in one pass; of a limit
            // out of range, the line of its key before the first segment (userpass15 #9).
            let line = match seg {
                Some(n) => text
                    .lines()
                    .enumerate()
                    .filter(|(_, l)| l.trim_start().starts_with("[[segment]]"))
                    .nth(n)
                    .map(|(i, _)| i + 1),
                None => top_key_line(text, &m),
            };
            match line {
                Some(l) => format!("{file}: line {l}: {m}"),
                None => format!("{file}: {m}"),
            }
        })?;
        Ok(d)
    }

    /// The limits checked, each problem with the index of its segment when it has one.
    /// A limit's message starts with its key (`v_max_mps = 0 is out of range …`).
    fn validate(&self) -> Result<(), (Option<usize>, String)> {
        use crate::check::check_range as r;
        let top = |e: String| (None, e);
        r("a_lat_max_mps2", self.a_lat_max_mps2, 0.1, 50.0).map_err(top)?;
        r("a_accel_max_mps2", self.a_accel_max_mps2, 0.1, 30.0).map_err(top)?;
        r("a_brake_max_mps2", self.a_brake_max_mps2, 0.1, 50.0).map_err(top)?;
        r("v_max_mps", self.v_max_mps, 1.0, 150.0).map_err(top)?;
        r("start_heading_deg", self.start_heading_deg, -360.0, 360.0).map_err(top)?;
        if self.segment.is_empty() {
            return Err(top("a track needs at least one [[segment]]".into()));
        }
        let mut length = 0.0;
        for (i, s) in self.segment.iter().enumerate() {
            let n = i + 1;
            let at = |e: String| (Some(i), e);
            match (s.straight_m, s.arc_radius_m, s.arc_angle_deg) {
                (Some(l), None, None) => {
                    r(&format!("segment {n}: straight_m"), l, MIN_STRAIGHT_M, 1e5).map_err(at)?;
                    length += l;
                }
                (None, Some(rad), Some(a)) => {
                    r(&format!("segment {n}: arc_radius_m"), rad, 1.0, 1e5).map_err(at)?;
                    r(&format!("segment {n}: arc_angle_deg"), a, -720.0, 720.0).map_err(at)?;
                    if a == 0.0 {
                        return Err(at(format!(
                            "segment {n}: arc_angle_deg = 0 turns nowhere; write a straight"
                        )));
                    }
                    length += rad * a.to_radians().abs();
                }
                _ => {
                    return Err(at(format!(
                        "segment {n}: give either `straight_m` or both `arc_radius_m` and `arc_angle_deg`"
                    )));
                }
            }
        }
        if !(MIN_LENGTH_M..=MAX_LENGTH_M).contains(&length) {
            return Err(top(format!(
                "the track is {length:.3} m long; a lap is {MIN_LENGTH_M} to {MAX_LENGTH_M} m"
            )));
        }
        Ok(())
    }

    /// Lay the segments out; a lap track must close on itself (within 0.5 m and 0.5°).
    pub fn build(&self) -> Result<Track, String> {
        self.validate().map_err(|(_, m)| m)?;
        let mut segs = Vec::with_capacity(self.segment.len());
        let (mut x, mut y, mut yaw, mut s) = (0.0, 0.0, self.start_heading_deg.to_radians(), 0.0);
        for d in &self.segment {
            let (len, k) = match (d.straight_m, d.arc_radius_m, d.arc_angle_deg) {
                (Some(l), _, _) => (l, 0.0),
                (None, Some(r), Some(a)) => (r * a.to_radians().abs(), a.signum() / r),
                _ => unreachable!("validated"),
            };
            let seg = Seg {
                s0: s,
                len,
                k,
                x0: x,
                y0: y,
                yaw0: yaw,
            };
            let end = seg.at(len);
            segs.push(seg);
            x = end.x_m;
            y = end.y_m;
            yaw = end.yaw_rad;
            s += len;
        }
        let gap = (x * x + y * y).sqrt();
        let turn = (yaw - self.start_heading_deg.to_radians()).to_degrees();
        let turn_err = (turn - 360.0 * (turn / 360.0).round()).abs();
        // Written so that a NaN anywhere fails it.
        if !(gap <= 0.5 && turn_err <= 0.5) {
            return Err(format!(
                "track `{}` does not close: it ends {gap:.2} m from its start, heading {turn_err:.2}° off",
                self.name
            ));
        }
        Ok(Track { segs, length_m: s })
    }
}

impl Seg {
    fn at(&self, u: f64) -> TrackPose {
        let (sy, cy) = self.yaw0.sin_cos();
        if self.k == 0.0 {
            return TrackPose {
                x_m: self.x0 + u * cy,
                y_m: self.y0 + u * sy,
                yaw_rad: self.yaw0,
                curvature_1_m: 0.0,
            };
        }
        let yaw = self.yaw0 + self.k * u;
        let r = 1.0 / self.k;
        TrackPose {
            x_m: self.x0 + r * (yaw.sin() - sy),
            y_m: self.y0 - r * (yaw.cos() - cy),
            yaw_rad: yaw,
            curvature_1_m: self.k,
        }
    }
}

impl Track {
    /// Pose at distance `s` along the track (wrapping for later laps); `hint` is the segment
    /// index found last time, for O(1) forward stepping. Returns the pose and the index.
    pub fn at(&self, s: f64, hint: usize) -> (TrackPose, usize) {
        let s = s.rem_euclid(self.length_m);
        let mut i = hint.min(self.segs.len() - 1);
        if self.segs[i].s0 > s {
            i = 0;
        }
        while i + 1 < self.segs.len() && self.segs[i + 1].s0 <= s {
            i += 1;
        }
        let seg = &self.segs[i];
        (seg.at((s - seg.s0).min(seg.len)), i)
    }

    /// Curvature at distance `s` (no wrap), 1/m, searching from the segment `hint` (updated):
    /// a caller moving forward pays for each segment once.
    pub fn curvature(&self, s: f64, hint: &mut usize) -> f64 {
        let (p, i) = self.at(s, *hint);
        *hint = i;
        p.curvature_1_m
    }
}

/// The line of the top-level key a message starts with (`a_accel_max_mps2 = 0 is out of
/// range …`), written before the first `[[segment]]`; `None` when there is none.
fn top_key_line(text: &str, message: &str) -> Option<usize> {
    let key = message.split([' ', '=']).next().filter(|k| !k.is_empty())?;
    for (i, l) in text.lines().enumerate() {
        let l = l.trim_start();
        if l.starts_with('[') {
            return None;
        }
        if l.strip_prefix(key)
            .is_some_and(|r| r.trim_start().starts_with('='))
        {
            return Some(i + 1);
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A limit out of range is named by its line, as a segment's problem is (userpass15 #9).
    #[test]
    fn a_limit_out_of_range_names_its_line() {
        let text = "name = \"t\"\na_lat_max_mps2 = 6.0\na_accel_max_mps2 = 0\n\
                    a_brake_max_mps2 = 5.0\nv_max_mps = 38.0\n[[segment]]\n\
                    arc_radius_m = 50\narc_angle_deg = 360\n";
        let e = TrackDef::parse("t.toml", text).unwrap_err();
        assert!(
            e.starts_with("t.toml: line 3: a_accel_max_mps2 = 0 is out of range"),
            "{e}"
        );
        let fixed = text.replace("max_mps2 = 0\n", "max_mps2 = 2\n");
        let e = TrackDef::parse("t.toml", &fixed.replace("38.0", "0.5")).unwrap_err();
        assert!(e.starts_with("t.toml: line 5: v_max_mps"), "{e}");
    }

    #[test]
    fn a_circle_closes_and_poses_lie_on_it() {
        let d = TrackDef {
            name: "c".into(),
            a_lat_max_mps2: 5.0,
            a_accel_max_mps2: 2.0,
            a_brake_max_mps2: 4.0,
            v_max_mps: 30.0,
            start_heading_deg: 0.0,
            segment: vec![SegmentDef {
                straight_m: None,
                arc_radius_m: Some(50.0),
                arc_angle_deg: Some(360.0),
            }],
        };
        let t = d.build().unwrap();
        assert!((t.length_m - 100.0 * std::f64::consts::PI).abs() < 1e-9);
        for i in 0..100 {
            let (p, _) = t.at(i as f64 * 3.0, 0);
            // Centre at (0, 50).
            assert!(((p.x_m).hypot(p.y_m - 50.0) - 50.0).abs() < 1e-9);
        }
        let open = TrackDef {
            segment: vec![SegmentDef {
                straight_m: Some(10.0),
                arc_radius_m: None,
                arc_angle_deg: None,
            }],
            ..d
        };
        assert!(open.build().unwrap_err().contains("does not close"));
    }

    fn track(text: &str) -> Result<Track, String> {
        let head = "name = \"t\"\na_lat_max_mps2 = 5\na_accel_max_mps2 = 2\n\
                    a_brake_max_mps2 = 4\nv_max_mps = 30\n";
        // As a lap loads it: the file named in every error.
        TrackDef::parse("t.toml", &format!("{head}{text}"))?
            .build()
            .map_err(|e| format!("t.toml: {e}"))
    }

    /// Bad tracks are refused with the file, the line of the segment and the key: a heading
    /// that is not a number would make every pose NaN and pass the closure test.
    #[test]
    fn bad_tracks_name_the_line_and_key() {
        let circle = "[[segment]]\narc_radius_m = 50\narc_angle_deg = 360\n";
        assert!(track(circle).is_ok());
        for (text, want) in [
            (
                format!("start_heading_deg = nan\n{circle}"),
                "start_heading_deg = NaN",
            ),
            (
                format!("start_heading_deg = inf\n{circle}"),
                "start_heading_deg = inf",
            ),
            (
                format!("{circle}[[segment]]\nstraight_m = 0\n"),
                "line 9: segment 2: straight_m = 0",
            ),
            (
                "[[segment]]\narc_radius_m = 1\narc_angle_deg = 360\n".into(),
                "6.283 m long",
            ),
            (
                "[[segment]]\narc_radius_m = 50\narc_angle_deg = 0\n".into(),
                "line 6: segment 1: arc_angle_deg = 0",
            ),
            ("[[segment]]\nstraight_m = 100\n".into(), "does not close"),
        ] {
            let e = track(&text).unwrap_err();
            assert!(e.contains("t.toml") && e.contains(want), "{want}: {e}");
        }
        // A thousand turns of 720° at 100 km radius would be 1.3 million km of lap.
        let huge = "[[segment]]\narc_radius_m = 100000\narc_angle_deg = 720\n".repeat(1000);
        assert!(track(&huge).unwrap_err().contains("long"));
    }

    /// Poses by distance with a hint: forward sweeps over many segments find the pose the
    /// search from the start finds.
    #[test]
    fn hinted_lookups_are_the_full_search() {
        let mut text = String::new();
        for _ in 0..400 {
            text.push_str("[[segment]]\nstraight_m = 1\n[[segment]]\narc_radius_m = 10\narc_angle_deg = 0.9\n");
        }
        let t = track(&text).unwrap();
        let mut hint = 0;
        let mut k = 0;
        while (k as f64) * 0.37 < t.length_m {
            let s = k as f64 * 0.37;
            let c = t.curvature(s, &mut hint);
            assert_eq!(c, t.at(s, 0).0.curvature_1_m);
            k += 1;
        }
    }
}
