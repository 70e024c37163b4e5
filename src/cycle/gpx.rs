//! GPX routes: the track points (`<trkpt lat lon>` with `<ele>` and `<time>`) of a GPX 1.0
//! or 1.1 file (what phones, GPS loggers and route planners export), made into a drive
//! cycle with its geometry: speed against time, grade, and the route in the plane.
//!
//! - **Plane.** The route is unrolled onto a local east-north plane step by step: each step
//!   between two points by its east and north components on the WGS84 ellipsoid at the
//!   step's mid-latitude (Δn = M·Δφ, Δe = N·cos φ·Δλ, with the meridian radius M and the
//!   prime-vertical radius N), from the first point at the origin. Lengths and headings
//!   (against local north, as the sun and the wind need them) are right to (step/R)² —
//!   below 10⁻⁹ for the ≤ 200 m steps of a GPS log, so a route's length is the geodesic's
//!   to within that per step. The price: east at one latitude is not parallel to east at
//!   another (the meridians converge), so the plane is not a map far away, and a closed
//!   loop ends tan φ · A / M from its start (A its area: 5 mm for a 100 m circle at 46° N,
//!   16 m for a 10 km square), which only a drawing of the route would show.
//! - **With times**, distance along the route against time is sampled at 1 Hz (linear in
//!   time between points) and the speed is its centred difference over a window of
//!   `smoothing_s` (a moving average of the speed; one-sided within half a window of the
//!   ends), which takes out GPS position noise.
//! - **Without times**, the speed is the quickest profile within a lateral-acceleration
//!   limit through the route's curvature, a climbing limit on grades (specific power), a
//!   speed limit, and acceleration and braking limits, from rest to rest (as the lap).
//! - **Grade** is the elevation difference over `grade_window_m` of distance, centred (moved
//!   inside the route near its ends).
//! - **Elevation gain** is reported as gpxpy and GPS tools do: the sum of rises of the
//!   elevations smoothed 0.3/0.4/0.3 over neighbouring points.
//!
//! docs/model.md gives the sources; docs/routes.md the use.

use super::read::CycleError;
use super::{Cycle, MAX_GRADE, MAX_SPEED_MPS};
use crate::check::shown;
use serde::{Deserialize, Serialize};
use std::path::Path;

/// WGS84 semi-major axis, m, and first eccentricity squared (NIMA TR8350.2).
const WGS84_A_M: f64 = 6_378_137.0;
const WGS84_E2: f64 = 6.694_379_990_14e-3;
const G_MPS2: f64 = 9.806_65;
/// GPX files larger than this are refused before reading.
pub const MAX_FILE_BYTES: u64 = 256 << 20;
/// Segments further apart than this are not joined (the route would jump): refused.
pub const MAX_JOIN_M: f64 = 500.0;
/// The most track points read (≈ 23 days at 1 Hz, like the cycle readers' row limit).
pub const MAX_POINTS: usize = 2_000_000;
/// The longest time from a timed route's first point to its last, s: its drive is sampled
/// at 1 Hz, so this bounds the samples as the cycle readers' row limit does (≈ 23 days).
pub const MAX_TIMED_S: f64 = 2_000_000.0;
/// The time resolution a step's implied speed is allowed: GPX times are often whole
/// seconds, so two points a true 1.9 s apart may be stamped 1 s apart.
const TIME_RESOLUTION_S: f64 = 1.0;
/// The most distance cells of a generated profile (1 m each up to 2,000 km of route;
/// longer routes get longer cells).
const MAX_CELLS: usize = 2_000_000;

/// How a GPX route becomes a drive (config-section style: serde, defaults, validation).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct GpxParams {
    /// Width of the moving average of the speed from timestamps, s.
    pub smoothing_s: f64,
    /// Distance over which the grade is taken, m (centred).
    pub grade_window_m: f64,
    /// Without times: top speed, m/s.
    pub speed_limit_mps: f64,
    /// Without times: lateral acceleration held through bends, m/s².
    pub a_lat_max_mps2: f64,
    /// Without times: acceleration and braking limits, m/s².
    pub a_accel_max_mps2: f64,
    pub a_brake_max_mps2: f64,
    /// Without times: power per unit mass available for climbing, W/kg (speed on a grade
    /// at most this / (g · grade)).
    pub climb_w_kg: f64,
    /// Without times: distance over which the curvature is taken, m (centred).
    pub curvature_window_m: f64,
}

impl Default for GpxParams {
    fn default() -> Self {
        GpxParams {
            smoothing_s: 5.0,
            grade_window_m: 50.0,
            // 90 km/h: a rural road.
            speed_limit_mps: 25.0,
            // What drivers hold on public roads (≈ 0.3 g).
            a_lat_max_mps2: 3.0,
            a_accel_max_mps2: 1.5,
            a_brake_max_mps2: 2.5,
            // ≈ 15 kW for a 1.5 t car.
            climb_w_kg: 10.0,
            curvature_window_m: 20.0,
        }
    }
}

impl GpxParams {
    pub fn validate(&self) -> Result<(), String> {
        use crate::check::check_range as r;
        r("gpx.smoothing_s", self.smoothing_s, 0.0, 120.0)?;
        r("gpx.grade_window_m", self.grade_window_m, 1.0, 2000.0)?;
        r("gpx.speed_limit_mps", self.speed_limit_mps, 1.0, 150.0)?;
        r("gpx.a_lat_max_mps2", self.a_lat_max_mps2, 0.1, 50.0)?;
        r("gpx.a_accel_max_mps2", self.a_accel_max_mps2, 0.1, 30.0)?;
        r("gpx.a_brake_max_mps2", self.a_brake_max_mps2, 0.1, 50.0)?;
        r("gpx.climb_w_kg", self.climb_w_kg, 0.1, 1000.0)?;
        r(
            "gpx.curvature_window_m",
            self.curvature_window_m,
            1.0,
            1000.0,
        )
    }
}

/// A track point as read.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrackPoint {
    pub lat_deg: f64,
    pub lon_deg: f64,
    pub ele_m: Option<f64>,
    /// Seconds since 1970-01-01T00:00Z.
    pub time_s: Option<f64>,
    /// Line of the `<trkpt>` in the file.
    pub line: usize,
}

/// The track points of a file, all tracks and segments in document order.
#[derive(Debug, Clone, PartialEq)]
pub struct Track {
    pub name: String,
    pub points: Vec<TrackPoint>,
    /// Segments that had points (joined in order: the road between two is taken straight).
    pub segments: usize,
    /// Index of the first point of each segment after the first.
    pub segment_starts: Vec<usize>,
}

/// A route on the plane (see the module's notes): per point, its position, elevation and
/// distance along the route, and its time when the file gives every point one.
#[derive(Debug, Clone, PartialEq)]
pub struct GpxRoute {
    pub name: String,
    pub origin_lat_deg: f64,
    pub origin_lon_deg: f64,
    pub x_m: Vec<f64>,
    pub y_m: Vec<f64>,
    /// Elevation, m (missing ones interpolated along the route; 0 when the file has none).
    pub z_m: Vec<f64>,
    /// Horizontal distance from the first point, m.
    pub s_m: Vec<f64>,
    /// Seconds from the first point, when every point has a time.
    pub t_s: Option<Vec<f64>>,
    pub has_elevation: bool,
    pub segments: usize,
    /// Line of each point in the file, for messages.
    pub lines: Vec<usize>,
}

fn err(line: Option<usize>, msg: impl Into<String>) -> CycleError {
    CycleError {
        file: String::new(),
        line,
        field: None,
        msg: msg.into(),
    }
}

/// An error at track point `k` (from 0) of `p`: its line and its number, which a file
/// written on one line (many exporters do) needs, every point there being on line 1.
fn point_err(p: &[TrackPoint], k: usize, msg: impl Into<String>) -> CycleError {
    err(
        Some(p[k].line),
        format!("{} (track point {})", msg.into(), k + 1),
    )
}

/// A parse error inside the `n`th track point (from 1) gets its number.
fn in_point(mut e: CycleError, n: usize) -> CycleError {
    if ["<trkpt>", "<ele>", "<time>"]
        .iter()
        .any(|t| e.msg.starts_with(t))
    {
        e.msg = format!("{} (track point {n})", e.msg);
    }
    e
}

/// The longest name kept for a track, characters (the rest is cut).
const MAX_NAME_CHARS: usize = 200;

/// What is being read inside a `<trkpt>`.
#[derive(Clone, Copy, PartialEq)]
enum Field {
    Ele,
    Time,
    Name,
}

/// Read the track points of a GPX text. Errors carry the line; the caller adds the file.
/// One pass over the text (see `xml`): a track point's `<ele>` and `<time>` are its first
/// ones among its children, the name is the first `<trk>`'s `<name>`, and the points are
/// the `<trkpt>` children of every `<trkseg>` in document order.
pub fn parse(text: &str) -> Result<Track, CycleError> {
    use xml::Event;
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let mut r = xml::Reader::new(text);
    let mut g = Reading::default();
    loop {
        let ev = match r.next() {
            Ok(Some(ev)) => ev,
            Ok(None) => break,
            Err(e) => {
                let line = r.line(e.pos);
                return Err(err(Some(line), format!("not well-formed XML: {}", e.msg)));
            }
        };
        match ev {
            Event::Start {
                name,
                attrs,
                empty,
                pos,
            } => {
                let n = g.points.len() + 1;
                g.start(&mut r, name, attrs, empty, pos)
                    .map_err(|e| in_point(e, n))?
            }
            Event::Text(t) => g.text(&t),
            Event::End { .. } => {
                let n = g.points.len() + 1;
                g.end().map_err(|e| in_point(e, n))?
            }
        }
    }
    let points = g.points;
    if points.len() < 2 {
        // A route planner's export is a <rte> of <rtept>s, not the drive (userpass15 #13).
        let planned = match (points.len(), g.route_points) {
            (0, n) if n > 0 => format!(
                "; the file has {n} <rtept> point{} of a planned route (<rte>): cabin reads a \
                 track, the drive as recorded — export the route as a track",
                if n == 1 { "" } else { "s" }
            ),
            _ => String::new(),
        };
        return Err(err(
            None,
            format!(
                "a route needs at least two track points (<trk><trkseg><trkpt>), found {}{planned}",
                points.len()
            ),
        ));
    }
    Ok(Track {
        name: g.name.unwrap_or_default(),
        points,
        segments: g.segments,
        segment_starts: g.segment_starts,
    })
}

/// A GPX text being read: the open elements by local name, the `<trkseg>` each point is
/// in, the first track's name, the point being read and the field inside it, and the
/// points and segments kept so far.
#[derive(Default)]
struct Reading<'t> {
    stack: Vec<&'t str>,
    seg_id: usize,
    point_seg: Option<usize>,
    name: Option<String>,
    trk_depth: Option<usize>,
    point: Option<(TrackPoint, usize)>,
    /// The field being read: which, its element's depth and line, and its text so far.
    field: Option<(Field, usize, usize, String)>,
    got_ele: bool,
    got_time: bool,
    points: Vec<TrackPoint>,
    segment_starts: Vec<usize>,
    segments: usize,
    /// `<rte><rtept>`s seen (a planned route, which is not read: said when it is all there is).
    route_points: usize,
}

impl<'t> Reading<'t> {
    /// A start tag `<qname …>` at `pos` (`empty`: `<qname …/>`).
    fn start(
        &mut self,
        r: &mut xml::Reader,
        qname: &'t str,
        attrs: xml::Attrs,
        empty: bool,
        pos: usize,
    ) -> Result<(), CycleError> {
        let local = xml::local_name(qname);
        let depth = self.stack.len();
        if depth == 0 && local != "gpx" {
            return Err(err(
                Some(r.line(pos)),
                format!("not a GPX file: the root element is <{qname}>, not <gpx>"),
            ));
        }
        let parent = self.stack.last().copied();
        if local == "trkseg" {
            self.seg_id += 1;
        }
        if local == "trk" && self.trk_depth.is_none() && self.name.is_none() {
            self.trk_depth = Some(depth);
        }
        if self.field.is_none() && !empty {
            let which = match (&self.point, local) {
                (Some((_, d)), "ele") if depth == d + 1 && !self.got_ele => Some(Field::Ele),
                (Some((_, d)), "time") if depth == d + 1 && !self.got_time => Some(Field::Time),
                (None, "name")
                    if self.name.is_none() && self.trk_depth.is_some_and(|d| depth == d + 1) =>
                {
                    Some(Field::Name)
                }
                _ => None,
            };
            if let Some(w) = which {
                self.field = Some((w, depth + 1, r.line(pos), String::new()));
            }
        }
        if local == "rtept" && parent == Some("rte") {
            self.route_points += 1;
        }
        if local == "trkpt" && parent == Some("trkseg") && self.point.is_none() {
            let ln = r.line(pos);
            if self.points.len() >= MAX_POINTS {
                return Err(err(
                    Some(ln),
                    format!("too many track points: at most {MAX_POINTS} are read"),
                ));
            }
            let p = TrackPoint {
                lat_deg: coord(&attrs, "lat", 90.0, ln)?,
                lon_deg: coord(&attrs, "lon", 180.0, ln)?,
                ele_m: None,
                time_s: None,
                line: ln,
            };
            (self.got_ele, self.got_time) = (false, false);
            self.point = Some((p, depth));
        }
        if empty {
            self.close_point(depth);
        } else {
            self.stack.push(local);
        }
        Ok(())
    }

    /// Character data: kept while a field is read at its own depth (bounded).
    fn text(&mut self, t: &str) {
        if let Some((_, d, _, buf)) = &mut self.field
            && self.stack.len() == *d
            && buf.len() <= 4 * MAX_NAME_CHARS
        {
            buf.push_str(t);
        }
    }

    /// An end tag: the field it closes is read, the track or point it closes ends.
    fn end(&mut self) -> Result<(), CycleError> {
        let depth = self.stack.len() - 1;
        let local = self.stack.pop().unwrap_or("");
        if let Some((which, _, line, buf)) = self.field.take_if(|f| f.1 == depth + 1) {
            let s = buf.trim();
            match (which, &mut self.point) {
                (Field::Ele, Some((p, _))) => {
                    self.got_ele = true;
                    p.ele_m = Some(elevation_m(s, line)?);
                }
                (Field::Time, Some((p, _))) => {
                    self.got_time = true;
                    p.time_s = Some(iso8601_s(s).map_err(|why| {
                        err(
                            Some(line),
                            format!("<time> `{}` {why}", crate::check::excerpt(s)),
                        )
                    })?);
                }
                (Field::Name, _) => {
                    self.name = Some(s.chars().take(MAX_NAME_CHARS).collect());
                }
                _ => {}
            }
        }
        if self.trk_depth == Some(depth) && local == "trk" {
            self.trk_depth = None;
            self.name.get_or_insert_with(String::new);
        }
        self.close_point(depth);
        Ok(())
    }

    /// The point opened at `depth`, if this closes it, is kept.
    fn close_point(&mut self, depth: usize) {
        if let Some((p, _)) = self.point.take_if(|(_, d)| *d == depth) {
            self.points.push(p);
            push_segment(
                &mut self.point_seg,
                self.seg_id,
                &self.points,
                &mut self.segments,
                &mut self.segment_starts,
            );
        }
    }
}

/// A `<trkpt>`'s coordinate `attr` (at line `ln`), a number within ±`lim` degrees.
fn coord(attrs: &xml::Attrs, attr: &str, lim: f64, ln: usize) -> Result<f64, CycleError> {
    let s = attrs
        .get(attr)
        .map_err(|e| err(Some(ln), format!("not well-formed XML: {}", e.msg)))?
        .ok_or_else(|| err(Some(ln), format!("<trkpt> has no `{attr}` attribute")))?;
    match s.trim().parse::<f64>() {
        Ok(x) if x.is_finite() && x.abs() <= lim => Ok(x),
        Ok(x) => Err(err(
            Some(ln),
            format!(
                "<trkpt> {attr} = {} is out of range (allowed -{lim} to {lim})",
                crate::check::shown(x)
            ),
        )),
        Err(_) => Err(err(
            Some(ln),
            format!(
                "<trkpt> {attr} = `{}` is not a number",
                crate::check::excerpt(&s)
            ),
        )),
    }
}

/// An `<ele>` (at `line`): metres, −500 to 9000.
fn elevation_m(s: &str, line: usize) -> Result<f64, CycleError> {
    match s.parse::<f64>() {
        Ok(x) if x.is_finite() && (-500.0..=9000.0).contains(&x) => Ok(x),
        Ok(x) => Err(err(
            Some(line),
            format!(
                "<ele> {} m is out of range (allowed -500 to 9000)",
                crate::check::shown(x)
            ),
        )),
        Err(_) => Err(err(
            Some(line),
            format!("<ele> `{}` is not a number", crate::check::excerpt(s)),
        )),
    }
}

/// Count a segment when the point just kept is the first of its `<trkseg>`.
fn push_segment(
    point_seg: &mut Option<usize>,
    seg_id: usize,
    points: &[TrackPoint],
    segments: &mut usize,
    segment_starts: &mut Vec<usize>,
) {
    if *point_seg != Some(seg_id) {
        if *segments > 0 {
            segment_starts.push(points.len() - 1);
        }
        *segments += 1;
        *point_seg = Some(seg_id);
    }
}

/// A value as a message quotes it: cut after 40 characters.
/// Days in a month of the proleptic Gregorian calendar.
fn days_in_month(y: i64, mo: i64) -> i64 {
    match mo {
        2 if y % 4 == 0 && (y % 100 != 0 || y % 400 == 0) => 29,
        2 => 28,
        4 | 6 | 9 | 11 => 30,
        _ => 31,
    }
}

/// Seconds since the Unix epoch of an ISO 8601 / XML Schema dateTime (`Z`, an offset, or
/// none: GPX times are UTC); the error says what is wrong with it, after the text quoted.
/// The date must exist (no 31 February), hours run 0–23 (24:00:00 is the next midnight),
/// a 60th second is a leap second, offsets are at most ±14:00.
fn iso8601_s(s: &str) -> Result<f64, String> {
    let like = || "is not a date and time like 2020-12-18T06:15:50Z".to_string();
    let b = s.as_bytes();
    let int = |r: std::ops::Range<usize>| -> Option<i64> {
        let t = s.get(r)?;
        t.bytes()
            .all(|c| c.is_ascii_digit())
            .then(|| t.parse().ok())?
    };
    if b.len() < 19 || b[4] != b'-' || b[7] != b'-' || !matches!(b[10], b'T' | b't' | b' ') {
        return Err(like());
    }
    if b[13] != b':' || b[16] != b':' {
        return Err(like());
    }
    let ymd = (int(0..4), int(5..7), int(8..10));
    let hms = (int(11..13), int(14..16), int(17..19));
    let ((Some(y), Some(mo), Some(d)), (Some(h), Some(mi), Some(sec))) = (ymd, hms) else {
        return Err(like());
    };
    if !(1..=12).contains(&mo) {
        return Err(format!("has no month {mo}"));
    }
    if !(1..=days_in_month(y, mo)).contains(&d) {
        return Err(format!(
            "has no day {d}: month {mo} of {y} has {} days",
            days_in_month(y, mo)
        ));
    }
    if h > 24 || mi > 59 || sec > 60 || (h == 24 && (mi, sec) != (0, 0)) {
        return Err(format!("has no time of day {h:02}:{mi:02}:{sec:02}"));
    }
    let mut i = 19;
    let mut frac = 0.0;
    if b.get(i) == Some(&b'.') {
        let j = (i + 1..b.len())
            .find(|&k| !b[k].is_ascii_digit())
            .unwrap_or(b.len());
        if j == i + 1 {
            return Err(like());
        }
        frac = format!("0.{}", &s[i + 1..j]).parse().map_err(|_| like())?;
        i = j;
    }
    let offset_s = match b.get(i) {
        None => 0,
        Some(b'Z' | b'z') if i + 1 == b.len() => 0,
        Some(&c @ (b'+' | b'-')) if b.len() == i + 6 && b[i + 3] == b':' => {
            let (Some(oh), Some(om)) = (int(i + 1..i + 3), int(i + 4..i + 6)) else {
                return Err(like());
            };
            if om > 59 || oh * 60 + om > 14 * 60 {
                return Err(format!("has the offset {}: at most ±14:00", &s[i..]));
            }
            let o = oh * 3600 + om * 60;
            if c == b'+' { o } else { -o }
        }
        _ => return Err(like()),
    };
    // Days from the civil date (H. Hinnant's algorithm).
    let (yy, m) = if mo <= 2 {
        (y - 1, mo + 9)
    } else {
        (y, mo - 3)
    };
    let era = yy.div_euclid(400);
    let yoe = yy - era * 400;
    let doy = (153 * m + 2) / 5 + d - 1;
    let doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
    let days = era * 146_097 + doe - 719_468;
    Ok((days * 86_400 + h * 3600 + mi * 60 + sec - offset_s) as f64 + frac)
}

/// The step `i` of an ascending `xs` (at least two values) that holds `x`: the last with
/// `xs[i] ≤ x`, at most the last step; `hint` is the one found last time, so a walk
/// forward costs one comparison a call and any other jump a binary search (never a scan
/// from the start, which made loading a long route quadratic).
fn step_at(xs: &[f64], x: f64, hint: usize) -> usize {
    let last = xs.len() - 2;
    let holds = |i: usize| xs[i] <= x && (i == last || x < xs[i + 1]);
    let i = hint.min(last);
    if holds(i) {
        i
    } else if i < last && holds(i + 1) {
        i + 1
    } else {
        xs.partition_point(|&v| v <= x).saturating_sub(1).min(last)
    }
}

/// Meridian and prime-vertical radii of curvature of WGS84 at a latitude, m.
fn radii_m(lat_rad: f64) -> (f64, f64) {
    let s2 = lat_rad.sin().powi(2);
    let w = (1.0 - WGS84_E2 * s2).sqrt();
    (WGS84_A_M * (1.0 - WGS84_E2) / (w * w * w), WGS84_A_M / w)
}

/// East and north of the first point, m, and the distance along the route, m, per point.
type Plane = (Vec<f64>, Vec<f64>, Vec<f64>);

/// The track's points on the plane. A segment may start at most `MAX_JOIN_M` from where
/// the one before ends; the route must be at least 1 m long.
fn unroll(t: &Track) -> Result<Plane, CycleError> {
    let p = &t.points;
    let n = p.len();
    let (mut x, mut y, mut s) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    for k in 1..n {
        let (a, b) = (&p[k - 1], &p[k]);
        let lat_m = 0.5 * (a.lat_deg + b.lat_deg).to_radians();
        let (m, nn) = radii_m(lat_m);
        // The shorter way across ±180°.
        let dlon = (b.lon_deg - a.lon_deg + 540.0).rem_euclid(360.0) - 180.0;
        let de = nn * lat_m.cos() * dlon.to_radians();
        let dn = m * (b.lat_deg - a.lat_deg).to_radians();
        if t.segment_starts.contains(&k) && de.hypot(dn) > MAX_JOIN_M {
            return Err(point_err(
                p,
                k,
                format!(
                    "this track segment starts {:.0} m from where the one before ends (at most {MAX_JOIN_M} m are joined by a straight road): keep one continuous route in the file",
                    de.hypot(dn)
                ),
            ));
        }
        x[k] = x[k - 1] + de;
        y[k] = y[k - 1] + dn;
        s[k] = s[k - 1] + de.hypot(dn);
    }
    if s[n - 1] < 1.0 {
        return Err(err(
            Some(p[0].line),
            format!(
                "the route is {:.2} m long: its points are (nearly) all in one place",
                s[n - 1]
            ),
        ));
    }
    Ok((x, y, s))
}

/// Each point's elevation, m: missing ones linear in distance between the nearest given
/// ones (all 0 when none is given); and whether any was given.
fn elevations_m(p: &[TrackPoint], s: &[f64]) -> (Vec<f64>, bool) {
    let n = p.len();
    let given: Vec<usize> = (0..n).filter(|&k| p[k].ele_m.is_some()).collect();
    let z: Vec<f64> = if given.is_empty() {
        vec![0.0; n]
    } else {
        (0..n)
            .map(|k| {
                let ele = |i: usize| p[i].ele_m.unwrap_or(0.0);
                let j = given.partition_point(|&g| g < k);
                match (j.checked_sub(1).map(|i| given[i]), given.get(j).copied()) {
                    (_, Some(hi)) if hi == k => ele(k),
                    (Some(lo), Some(hi)) if s[hi] > s[lo] => {
                        ele(lo) + (s[k] - s[lo]) / (s[hi] - s[lo]) * (ele(hi) - ele(lo))
                    }
                    (Some(lo), _) => ele(lo),
                    (None, Some(hi)) => ele(hi),
                    (None, None) => 0.0,
                }
            })
            .collect()
    };
    (z, !given.is_empty())
}

/// The points' times from the first, s, when every point has one (else `None`). They must
/// not go back, stay within the longest drive, and no step may be faster than a cycle may
/// drive (to the times' resolution): checked here, before the 1 Hz samples are made from
/// them.
fn times_s(p: &[TrackPoint], s: &[f64]) -> Result<Option<Vec<f64>>, CycleError> {
    let n = p.len();
    // Times on some points and not others (a log with a dropped <time>) would silently
    // become a planned route with a generated speed: the point is named instead.
    let timed = p.iter().filter(|q| q.time_s.is_some()).count();
    if let Some(k) = p
        .iter()
        .position(|q| q.time_s.is_none())
        .filter(|_| timed > 0)
    {
        return Err(point_err(
            p,
            k,
            format!(
                "this point has no <time>, though {timed} of the {n} points have one: give every point its time (a log), or none (a planned route, driven with a generated speed profile)"
            ),
        ));
    }
    let t_s = if timed == n {
        let t0 = p[0].time_s.unwrap_or(0.0);
        let mut ts = Vec::with_capacity(n);
        for k in 0..n {
            let tk = p[k].time_s.unwrap_or(0.0) - t0;
            if k > 0 && tk < ts[k - 1] {
                return Err(point_err(
                    p,
                    k,
                    format!(
                        "<time> goes back {:.3} s from the point before",
                        ts[k - 1] - tk
                    ),
                ));
            }
            if tk > MAX_TIMED_S {
                return Err(point_err(
                    p,
                    k,
                    format!(
                        "<time> is {:.1} days after the first point's (line {}): a timed route may last at most {MAX_TIMED_S} s ({:.1} days)",
                        tk / 86_400.0,
                        p[0].line,
                        MAX_TIMED_S / 86_400.0
                    ),
                ));
            }
            if k > 0 {
                let (ds, dt) = (s[k] - s[k - 1], tk - ts[k - 1]);
                if ds > MAX_SPEED_MPS * (dt + TIME_RESOLUTION_S) {
                    return Err(point_err(
                        p,
                        k,
                        format!(
                            "this point is {} m from the one before, {} s later: faster than the {MAX_SPEED_MPS} m/s ({} km/h) a cycle may drive (a GPS glitch? remove the point)",
                            shown(ds.round()),
                            shown(dt),
                            MAX_SPEED_MPS * 3.6
                        ),
                    ));
                }
            }
            ts.push(tk);
        }
        if ts[n - 1] <= 0.0 {
            return Err(err(
                Some(p[0].line),
                "every track point has the same <time>: remove the times to drive the route with a generated speed profile",
            ));
        }
        Some(ts)
    } else {
        None
    };
    Ok(t_s)
}

impl GpxRoute {
    /// Unroll a track onto the plane (see the module's notes).
    pub fn from_track(t: &Track) -> Result<GpxRoute, CycleError> {
        let p = &t.points;
        let (x, y, s) = unroll(t)?;
        let (z, has_elevation) = elevations_m(p, &s);
        let t_s = times_s(p, &s)?;
        Ok(GpxRoute {
            name: t.name.clone(),
            origin_lat_deg: p[0].lat_deg,
            origin_lon_deg: p[0].lon_deg,
            x_m: x,
            y_m: y,
            z_m: z,
            s_m: s,
            t_s,
            has_elevation,
            segments: t.segments,
            lines: p.iter().map(|q| q.line).collect(),
        })
    }

    /// Horizontal length, m.
    pub fn length_m(&self) -> f64 {
        *self.s_m.last().unwrap_or(&0.0)
    }

    /// Time from the first point to the last, s (when the file has times).
    pub fn duration_s(&self) -> Option<f64> {
        self.t_s.as_ref().and_then(|t| t.last().copied())
    }

    /// Total rise and fall of the elevations smoothed 0.3/0.4/0.3 over neighbouring points
    /// (the convention of gpxpy and GPS tools), m.
    pub fn elevation_gain_loss_m(&self) -> (f64, f64) {
        let z = &self.z_m;
        let n = z.len();
        let sm = |k: usize| {
            if k == 0 || k + 1 == n {
                z[k]
            } else {
                0.3 * z[k - 1] + 0.4 * z[k] + 0.3 * z[k + 1]
            }
        };
        let (mut up, mut down) = (0.0, 0.0);
        for k in 1..n {
            let d = sm(k) - sm(k - 1);
            if d > 0.0 {
                up += d;
            } else {
                down -= d;
            }
        }
        (up, down)
    }

    /// Position and elevation at distance `d` along the route (clamped to it); `hint` is
    /// the step found last time.
    fn at(&self, d: f64, hint: &mut usize) -> (f64, f64, f64) {
        let s = &self.s_m;
        let n = s.len();
        let d = d.clamp(0.0, s[n - 1]);
        let i = step_at(s, d, *hint);
        *hint = i;
        let span = s[i + 1] - s[i];
        let f = if span > 0.0 { (d - s[i]) / span } else { 0.0 };
        let lerp = |v: &[f64]| v[i] + f * (v[i + 1] - v[i]);
        (lerp(&self.x_m), lerp(&self.y_m), lerp(&self.z_m))
    }

    /// Grade (rise over run) at distance `d`: the elevation difference over a window
    /// centred on it, moved inside the route within half a window of its ends (a shorter
    /// window there would magnify the elevation noise).
    /// `hints` are the steps found last time for the window's ends.
    fn grade_at(&self, d: f64, window_m: f64, hints: &mut (usize, usize)) -> f64 {
        let len = self.length_m();
        let w = window_m.min(len);
        let a = (d - 0.5 * w).clamp(0.0, len - w);
        let b = a + w;
        if b - a < 1e-9 {
            return 0.0;
        }
        let (mut ha, mut hb) = *hints;
        let za = self.at(a, &mut ha).2;
        let zb = self.at(b, &mut hb).2;
        *hints = (ha, hb);
        (zb - za) / (b - a)
    }

    /// Every point against the road a grade window before and after it: a spike
    /// narrower than the window can sit inside every window the samples take, both ends on
    /// the road beside it, and be driven flat (a 4,900 m spike in a 66 m route was), while
    /// the same spike in a longer route was refused by the grade the samples took.
    fn refuse_spikes(&self, window_m: f64) -> Result<(), CycleError> {
        // Over the window itself, as sensitive as the grade the samples take (half a window
        // refused a 26 m step that drove), within half the route when it is shorter.
        let len = self.length_m();
        let h = window_m.min(0.5 * len);
        if h < 1e-9 {
            return Ok(());
        }
        // The steepest point is named: its neighbours see it inside their half windows.
        let (mut hint, mut worst) = (0, None::<(usize, f64, f64, f64)>);
        for (k, (&d, &z)) in self.s_m.iter().zip(&self.z_m).enumerate() {
            // Of fixes at one place only the last is on the road (`at` takes it).
            if self.s_m.get(k + 1) == Some(&d) {
                continue;
            }
            for e in [d - h, d + h] {
                if !(-1e-9..=len + 1e-9).contains(&e) {
                    continue;
                }
                let g = (z - self.at(e, &mut hint).2) / h;
                if g.is_nan() || worst.is_none_or(|w| g.abs() > w.1.abs()) {
                    worst = Some((k, g, d, e));
                }
                if g.is_nan() {
                    break;
                }
            }
        }
        match worst {
            Some((k, g, d, e)) if g.is_nan() || g.abs() > MAX_GRADE => Err(err(
                Some(self.lines[k]),
                format!(
                    "<ele>: this point is {} m {} the road {} m {} it (grade {}), steeper than the {MAX_GRADE} (45°) a cycle may drive (an elevation glitch? fix or remove the point's <ele>)",
                    shown((g.abs() * h).round()),
                    if g >= 0.0 { "above" } else { "below" },
                    shown(h.round()),
                    if e < d { "before" } else { "after" },
                    shown((g.abs() * 1000.0).round() / 1000.0)
                ),
            )),
            _ => Ok(()),
        }
    }

    /// Speed against time: from the timestamps when there are, else generated.
    fn speed_profile(&self, p: &GpxParams) -> Result<(Vec<f64>, Vec<f64>), CycleError> {
        match &self.t_s {
            Some(t) => Ok(self.timed_profile(t, p.smoothing_s)),
            None => self.generated_profile(p),
        }
    }

    /// The line of the point nearest distance `d` along the route.
    fn line_at_distance(&self, d: f64) -> usize {
        let k = self
            .s_m
            .partition_point(|&x| x < d)
            .min(self.lines.len() - 1);
        self.lines[k]
    }

    /// Distance against time at 1 Hz (linear in time between points; the last point's
    /// time ends the cycle), speed the centred difference over `window_s`.
    fn timed_profile(&self, t: &[f64], window_s: f64) -> (Vec<f64>, Vec<f64>) {
        let s = &self.s_m;
        let total = t[t.len() - 1];
        let dist = |tq: f64, hint: &mut usize| -> f64 {
            let tq = tq.clamp(0.0, total);
            let i = step_at(t, tq, *hint);
            *hint = i;
            let span = t[i + 1] - t[i];
            // Points at one instant: the distance steps (held at the later point).
            if span <= 0.0 {
                return s[i + 1];
            }
            s[i] + (tq - t[i]) / span * (s[i + 1] - s[i])
        };
        let steps = total.floor() as usize;
        let mut times: Vec<f64> = (0..=steps).map(|k| k as f64).collect();
        if total - steps as f64 > 1e-9 {
            times.push(total);
        }
        let half = 0.5 * window_s.max(1e-3);
        let (mut h1, mut h2) = (0, 0);
        let speeds = times
            .iter()
            .map(|&tq| {
                let (a, b) = ((tq - half).max(0.0), (tq + half).min(total));
                if b - a < 1e-9 {
                    return 0.0;
                }
                ((dist(b, &mut h2) - dist(a, &mut h1)) / (b - a)).max(0.0)
            })
            .collect();
        (times, speeds)
    }

    /// The quickest speed within the limits, from rest to rest, sampled at 1 Hz; refused
    /// when it would last longer than a timed route may (checked before the samples are
    /// made).
    fn generated_profile(&self, p: &GpxParams) -> Result<(Vec<f64>, Vec<f64>), CycleError> {
        const DS_M: f64 = 1.0;
        let len = self.length_m();
        let n = ((len / DS_M).ceil() as usize).clamp(1, MAX_CELLS);
        let ds = len / n as f64;
        // Heading along the route: each step's at its middle, unwrapped, linear between
        // (so a polygon's corners are spread over the steps beside them); the curvature
        // is its change over the window.
        let (mut mids, mut headings) = (Vec::new(), Vec::<f64>::new());
        for k in 1..self.s_m.len() {
            let (dx, dy) = (self.x_m[k] - self.x_m[k - 1], self.y_m[k] - self.y_m[k - 1]);
            if dx.hypot(dy) < 1e-6 {
                continue;
            }
            let raw = dy.atan2(dx);
            let h = match headings.last() {
                None => raw,
                Some(&l) => {
                    use std::f64::consts::{PI, TAU};
                    l + ((raw - l + PI).rem_euclid(TAU) - PI)
                }
            };
            mids.push(0.5 * (self.s_m[k] + self.s_m[k - 1]));
            headings.push(h);
        }
        let psi = |d: f64| -> f64 {
            let j = mids.partition_point(|&m| m <= d);
            if j == 0 {
                return headings[0];
            }
            if j == mids.len() {
                return headings[j - 1];
            }
            let f = (d - mids[j - 1]) / (mids[j] - mids[j - 1]);
            headings[j - 1] + f * (headings[j] - headings[j - 1])
        };
        let wk = p.curvature_window_m.min(len);
        let mut vlim = vec![p.speed_limit_mps; n + 1];
        let mut hints = (0, 0);
        for (i, v) in vlim.iter_mut().enumerate() {
            let d = i as f64 * ds;
            let a = (d - 0.5 * wk).clamp(0.0, len - wk);
            let k = (psi(a + wk) - psi(a)).abs() / wk;
            if k > 0.0 {
                *v = v.min((p.a_lat_max_mps2 / k).sqrt());
            }
            let g = self.grade_at(d, p.grade_window_m, &mut hints);
            if g > 0.0 {
                *v = v.min(p.climb_w_kg / (G_MPS2 * g));
            }
        }
        let (a_acc, a_brk) = (p.a_accel_max_mps2, p.a_brake_max_mps2);
        let (v, t) = super::lap::rest_to_rest(&vlim, ds, a_acc, a_brk);
        let total = t[n];
        if total.is_nan() || total > MAX_TIMED_S {
            return Err(err(
                None,
                format!(
                    "the route ({:.0} km) would take {:.1} days to drive within the limits: at most {MAX_TIMED_S} s ({:.1} days)",
                    len / 1000.0,
                    total / 86_400.0,
                    MAX_TIMED_S / 86_400.0
                ),
            ));
        }
        let (mut times, mut speeds) = (Vec::new(), Vec::new());
        let mut j = 0;
        let mut k = 0usize;
        loop {
            let ts = k as f64;
            if ts >= total - 1e-9 {
                break;
            }
            while t[j + 1] < ts {
                j += 1;
            }
            let f = (ts - t[j]) / (t[j + 1] - t[j]);
            times.push(ts);
            speeds.push(v[j] + f * (v[j + 1] - v[j]));
            k += 1;
        }
        times.push(total);
        speeds.push(0.0);
        Ok((times, speeds))
    }

    /// The drive: speed against time, and per sample the grade and the position at the
    /// distance the speeds have covered (so the pose agrees with the cycle's distance).
    /// Speeds and grades are held to the limits of every cycle (`MAX_SPEED_MPS`,
    /// `MAX_GRADE`), a violation named by the line of the point where it is.
    pub fn to_cycle(&self, name: &str, p: &GpxParams) -> Result<Cycle, CycleError> {
        if self.has_elevation {
            self.refuse_spikes(p.grade_window_m)?;
        }
        let (t, v) = self.speed_profile(p)?;
        if let Some(k) = v.iter().position(|&x| x.is_nan() || x > MAX_SPEED_MPS) {
            let line = match &self.t_s {
                Some(ts) => self.lines[ts.partition_point(|&x| x < t[k]).min(ts.len() - 1)],
                None => self.lines[0],
            };
            return Err(err(
                Some(line),
                format!(
                    "the speed here, {} m/s over {} s, is faster than the {MAX_SPEED_MPS} m/s ({} km/h) a cycle may drive (a GPS glitch? remove the point)",
                    shown((v[k] * 10.0).round() / 10.0),
                    p.smoothing_s,
                    MAX_SPEED_MPS * 3.6
                ),
            ));
        }
        // Times from 0, at least two samples (a route is ≥ 1 m long and a timed one lasts).
        let mut c = Cycle::new(name, t, v);
        let (mut xs, mut ys, mut gs) = (Vec::new(), Vec::new(), Vec::new());
        let (mut hint, mut hints) = (0, (0, 0));
        for &d in &c.distance_m {
            let (x, y, _) = self.at(d, &mut hint);
            xs.push(x);
            ys.push(y);
            let g = if self.has_elevation {
                self.grade_at(d, p.grade_window_m, &mut hints)
            } else {
                0.0
            };
            if g.is_nan() || g.abs() > MAX_GRADE {
                return Err(err(
                    Some(self.line_at_distance(d)),
                    format!(
                        "<ele>: the grade here is {} (rise over run over {} m), steeper than the {MAX_GRADE} (45°) a cycle may drive (an elevation glitch? fix or remove the point's <ele>)",
                        shown((g * 1000.0).round() / 1000.0),
                        p.grade_window_m.min(self.length_m()).round()
                    ),
                ));
            }
            gs.push(g);
        }
        c.grade = gs;
        c.xy_m = Some((xs, ys));
        Ok(c)
    }
}

/// The text of a GPX file's bytes: UTF-8 (a byte-order mark is dropped), or ISO-8859-1
/// (Latin-1, each byte its character) when the XML declaration names it; other encodings
/// are refused by name.
pub fn decode(bytes: &[u8]) -> Result<std::borrow::Cow<'_, str>, CycleError> {
    use std::borrow::Cow;
    if bytes.starts_with(&[0xff, 0xfe]) || bytes.starts_with(&[0xfe, 0xff]) {
        return Err(err(
            Some(1),
            "the file is UTF-16: save it as UTF-8 (or ISO-8859-1)",
        ));
    }
    let bom = bytes.starts_with(&[0xef, 0xbb, 0xbf]);
    let body = if bom { &bytes[3..] } else { bytes };
    let encoding = declared_encoding(body);
    let latin1 = [
        "iso-8859-1",
        "iso8859-1",
        "iso_8859-1",
        "latin1",
        "latin-1",
        "l1",
    ];
    match encoding.as_deref().map(str::to_ascii_lowercase) {
        None => {}
        Some(e) if e == "utf-8" || e == "utf8" || e == "us-ascii" || e == "ascii" => {}
        Some(e) if latin1.contains(&e.as_str()) => {
            if bom {
                return Err(err(
                    Some(1),
                    "a UTF-8 byte-order mark, but the declaration says ISO-8859-1",
                ));
            }
            return Ok(Cow::Owned(body.iter().map(|&b| b as char).collect()));
        }
        Some(_) => {
            return Err(err(
                Some(1),
                format!(
                    "encoding `{}` is not read: save the file as UTF-8 (or ISO-8859-1)",
                    crate::check::excerpt(encoding.as_deref().unwrap_or(""))
                ),
            ));
        }
    }
    match std::str::from_utf8(body) {
        Ok(t) => Ok(Cow::Borrowed(t)),
        Err(e) => {
            let at = e.valid_up_to();
            let line = body[..at].iter().filter(|&&b| b == b'\n').count() + 1;
            Err(err(
                Some(line),
                "not UTF-8 text (and no `encoding=\"ISO-8859-1\"` in the XML declaration)",
            ))
        }
    }
}

/// The `encoding` of an XML declaration at the start of the bytes, if there is one.
fn declared_encoding(b: &[u8]) -> Option<String> {
    if !b.starts_with(b"<?xml") {
        return None;
    }
    let head = &b[..b.len().min(1024)];
    let end = head.windows(2).position(|w| w == b"?>")?;
    let decl = std::str::from_utf8(&head[5..end]).ok()?;
    let at = decl.find("encoding")?;
    let rest = decl[at + "encoding".len()..]
        .trim_start()
        .strip_prefix('=')?
        .trim_start();
    let q = rest.chars().next().filter(|c| matches!(c, '"' | '\''))?;
    let value = &rest[1..];
    Some(value[..value.find(q)?].to_string())
}

/// Read a GPX file into a drive cycle with its route (what `--cycle route.gpx` will load).
pub fn load(path: &Path, p: &GpxParams) -> Result<(Cycle, GpxRoute), String> {
    let file = path.display().to_string();
    let with_file = |e: CycleError| {
        CycleError {
            file: file.clone(),
            ..e
        }
        .to_string()
    };
    let bytes = crate::check::read_bytes(path, MAX_FILE_BYTES)?;
    let text = decode(&bytes).map_err(with_file)?;
    let track = parse(&text).map_err(with_file)?;
    let route = GpxRoute::from_track(&track).map_err(with_file)?;
    let name = path
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| file.clone());
    let mut cycle = route.to_cycle(&name, p).map_err(with_file)?;
    cycle.elevation_gain_loss_m = Some(route.elevation_gain_loss_m());
    Ok((cycle, route))
}

#[cfg(test)]
mod tests;
mod xml;
