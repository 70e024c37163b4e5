//! The GPX reader against gpxpy and pyproj's WGS84 geodesics (reference values written by
//! scripts/gpx_reference.py into tests/reference/), on a real car route no one here wrote
//! (gpxpy's test file) and on generated routes with a known answer.

use super::*;
use crate::cycle::route::Route;
use std::path::PathBuf;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The reference row for a file: (points, gpxpy length, haversine, geodesic, up, down,
/// duration).
fn reference(file: &str) -> (usize, [f64; 5], Option<f64>) {
    let t = std::fs::read_to_string(root().join("tests/reference/gpx_reference.csv")).unwrap();
    let row = t
        .lines()
        .skip(1)
        .find(|l| l.starts_with(&format!("{file},")))
        .unwrap_or_else(|| panic!("no reference for {file}"));
    let f: Vec<&str> = row.split(',').collect();
    let num = |i: usize| f[i].parse::<f64>().unwrap();
    (
        f[1].parse().unwrap(),
        [num(2), num(3), num(4), num(5), num(6)],
        f[7].parse().ok(),
    )
}

fn load_file(rel: &str) -> (Cycle, GpxRoute) {
    load(&root().join(rel), &GpxParams::default()).unwrap()
}

fn poses(c: &Cycle) -> Vec<crate::cycle::route::Pose> {
    let r = Route::for_cycle(c, &crate::cycle::route::RouteParams::default()).unwrap();
    let (mut seg, mut h) = (0, 0);
    (0..=(c.duration_s() as usize))
        .map(|k| {
            let s = c.sample(k as f64, seg);
            seg = s.index;
            r.pose(c, &s, &mut h)
        })
        .collect()
}

#[test]
fn real_car_route_matches_gpxpy_and_the_geodesic() {
    let rel = "cycles/routes/around-visnjan-with-car.gpx";
    let (points, [gpxpy_len, haversine, geodesic, up, down], duration) = reference(rel);
    let (c, r) = load_file(rel);
    assert_eq!(r.x_m.len(), points);
    // Length: the WGS84 geodesic's to 1e-6; gpxpy's sphere (radius 6378.137 km) differs by
    // the ellipsoid's radii at 45° N (≈ 0.1–0.3 %).
    assert!(
        (r.length_m() - geodesic).abs() / geodesic < 1e-6,
        "{} vs {geodesic}",
        r.length_m()
    );
    for g in [gpxpy_len, haversine] {
        assert!(
            (r.length_m() - g).abs() / g < 3e-3,
            "{} vs gpxpy {g}",
            r.length_m()
        );
    }
    // Elevation gain and loss as gpxpy reports them.
    let (u, d) = r.elevation_gain_loss_m();
    assert!(
        (u - up).abs() < 1e-9 && (d - down).abs() < 1e-9,
        "{u} {d} vs {up} {down}"
    );
    // And `cabin cycles` lists them (userpass6 #1: docs/routes.md said so, nothing did).
    let st = c.stats("file");
    assert_eq!(
        (st.elevation_gain_m, st.elevation_loss_m),
        (Some(u), Some(d))
    );
    // Duration: the file's 514 s, and the cycle lasts as long.
    assert_eq!(r.duration_s(), duration);
    assert_eq!(c.duration_s(), 514.0);
    // The smoothed speeds cover the route's length (to the ends' one-sided windows) and
    // stay in a car's range (the log's fastest step is 208 m in 8 s: 26 m/s).
    assert!(
        (c.total_distance_m() - geodesic).abs() / geodesic < 0.01,
        "{}",
        c.total_distance_m()
    );
    let vmax = c.speed_mps.iter().cloned().fold(0.0, f64::max);
    assert!(vmax > 20.0 && vmax < 27.0, "{vmax}");
    // Grades of a road (the route climbs and falls ≈ 50 m over 2.7 km).
    let gmax = c.grade.iter().map(|g| g.abs()).fold(0.0, f64::max);
    eprintln!(
        "visnjan: length {} m (geodesic {geodesic}, gpxpy {gpxpy_len}), max |grade| {gmax}, top speed {vmax} m/s",
        r.length_m()
    );
    assert!(gmax < 0.15, "{gmax}");
    // The pose follows the route: it ends where the route ends (to the distance the
    // smoothed speeds lose), and every pose is finite.
    let p = poses(&c);
    assert!(
        p.iter()
            .all(|q| q.x_m.is_finite() && q.y_m.is_finite() && q.yaw_rad.is_finite())
    );
    let last = p.last().unwrap();
    let (xe, ye) = (*r.x_m.last().unwrap(), *r.y_m.last().unwrap());
    assert!(
        (last.x_m - xe).hypot(last.y_m - ye) < 0.01 * geodesic,
        "{last:?} vs {xe} {ye}"
    );
}

/// A 100 m circle (no times, flat): its length, closure, and the speed the lateral limit
/// allows (√(a·r) = 17.3 m/s at 3 m/s²), felt as that lateral acceleration.
#[test]
fn generated_circle_has_the_known_answer() {
    let rel = "tests/reference/gpx_circle.gpx";
    let (_, [.., geodesic, up, _], duration) = reference(rel);
    let p = GpxParams::default();
    let (c, r) = load_file(rel);
    assert!(
        (r.length_m() - geodesic).abs() / geodesic < 1e-6,
        "{} vs {geodesic}",
        r.length_m()
    );
    // 180 chords of a 100 m circle: 2·180·100·sin(1°).
    let chords = 2.0 * 180.0 * 100.0 * 1f64.to_radians().sin();
    assert!(
        (r.length_m() - chords).abs() < 0.01,
        "{} vs {chords}",
        r.length_m()
    );
    // The unrolled loop ends tan φ · A / M from its start (the module's notes): the
    // polygon's area A = ½·180·r²·sin 2°, M the meridian radius at 46.05° N.
    let (x0, y0) = (r.x_m[0], r.y_m[0]);
    let (xn, yn) = (*r.x_m.last().unwrap(), *r.y_m.last().unwrap());
    let lat = 46.05f64.to_radians();
    let e2 = 6.694_38e-3;
    let m = 6_378_137.0 * (1.0 - e2) / (1.0 - e2 * lat.sin().powi(2)).powf(1.5);
    let area = 0.5 * 180.0 * 100.0f64.powi(2) * 2f64.to_radians().sin();
    let gap = (xn - x0).hypot(yn - y0);
    eprintln!(
        "circle: closes within {gap} m, tan φ A / M = {}",
        lat.tan() * area / m
    );
    assert!(
        (gap - lat.tan() * area / m).abs() < 5e-4,
        "closes within {gap} m"
    );
    assert_eq!(up, 0.0);
    assert_eq!(r.elevation_gain_loss_m(), (0.0, 0.0));
    assert_eq!(duration, None);
    assert!(r.duration_s().is_none());
    // From rest to rest; the cruise is the lateral limit's (the polygon's curvature is
    // 2 sin(1°)/chord = 1/r to 5e-5).
    let v_corner = (p.a_lat_max_mps2 * 100.0).sqrt();
    let vmax = c.speed_mps.iter().cloned().fold(0.0, f64::max);
    assert!(
        (vmax - v_corner).abs() / v_corner < 0.01,
        "{vmax} vs {v_corner}"
    );
    assert_eq!(c.speed_mps[0], 0.0);
    assert_eq!(*c.speed_mps.last().unwrap(), 0.0);
    assert!(
        (c.total_distance_m() - r.length_m()).abs() < 0.5,
        "{}",
        c.total_distance_m()
    );
    // Acceleration and braking within their limits.
    for i in 1..c.time_s.len() {
        let a = (c.speed_mps[i] - c.speed_mps[i - 1]) / (c.time_s[i] - c.time_s[i - 1]);
        assert!(
            a <= p.a_accel_max_mps2 * 1.02 && a >= -p.a_brake_max_mps2 * 1.02,
            "{a}"
        );
    }
    // The route turns clockwise once (azimuths rising from north), and at the cruise the
    // car feels v²/r toward the centre (negative: to the right).
    let ps = poses(&c);
    let turn: f64 = ps
        .windows(2)
        .map(|w| {
            (w[1].yaw_rad - w[0].yaw_rad + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU)
                - std::f64::consts::PI
        })
        .sum();
    assert!(
        (turn + std::f64::consts::TAU).abs() < 0.3,
        "turned {turn} rad"
    );
    let mid = ps[ps.len() / 2];
    assert!(
        (mid.a_lat_mps2 + p.a_lat_max_mps2).abs() < 0.15,
        "{}",
        mid.a_lat_mps2
    );
}

/// 2 km due north at 5 %, 20 m/s by its timestamps.
#[test]
fn generated_straight_climb_has_the_known_answer() {
    let rel = "tests/reference/gpx_climb.gpx";
    let (_, [.., geodesic, up, down], duration) = reference(rel);
    let (c, r) = load_file(rel);
    assert!((geodesic - 2000.0).abs() < 1e-3);
    assert!((r.length_m() - 2000.0).abs() < 1e-3, "{}", r.length_m());
    assert!(r.x_m.iter().all(|x| x.abs() < 1e-6));
    assert_eq!((up, down), (100.0, 0.0));
    let (u, d) = r.elevation_gain_loss_m();
    assert!((u - 100.0).abs() < 1e-9 && d.abs() < 1e-9);
    assert_eq!(
        (duration, r.duration_s(), c.duration_s()),
        (Some(100.0), Some(100.0), 100.0)
    );
    for i in 0..c.time_s.len() {
        let t = c.time_s[i];
        // Away from the ends (half the 5 s window) speed and grade are exact.
        if (3.0..=97.0).contains(&t) {
            // (The file's coordinates carry 1e-10°, ≈ 1e-5 m.)
            assert!(
                (c.speed_mps[i] - 20.0).abs() < 1e-4,
                "v({t}) = {}",
                c.speed_mps[i]
            );
        }
        if (30.0..=1970.0).contains(&c.distance_m[i]) {
            assert!(
                (c.grade[i] - 0.05).abs() < 1e-6,
                "grade({t}) = {}",
                c.grade[i]
            );
        }
    }
    let ps = poses(&c);
    let mid = ps[50];
    assert!(
        (mid.yaw_rad - std::f64::consts::FRAC_PI_2).abs() < 1e-6,
        "{}",
        mid.yaw_rad
    );
    assert!(mid.a_lat_mps2.abs() < 1e-6);
    assert!((mid.y_m - c.sample(50.0, 0).distance_m).abs() < 1e-6);
}

#[test]
fn times_read_as_utc_seconds() {
    let t = |s: &str| iso8601_s(s).ok();
    assert_eq!(t("1970-01-01T00:00:00Z"), Some(0.0));
    assert_eq!(t("2020-12-18T06:15:50Z"), Some(1_608_272_150.0));
    assert_eq!(t("2020-12-18T07:15:50+01:00"), Some(1_608_272_150.0));
    assert_eq!(t("2020-12-18T06:15:50"), Some(1_608_272_150.0));
    assert_eq!(t("2000-02-29T23:00:00Z"), Some(951_865_200.0));
    let f = t("1901-12-13T20:45:52.2073437Z").unwrap();
    assert!((f + 2_147_483_647.792_656_3).abs() < 1e-6, "{f}");
    // Python's calendar.timegm: 24:00 is the next midnight; leap days where they are.
    assert_eq!(t("2020-12-18T24:00:00Z"), Some(1_608_336_000.0));
    assert_eq!(t("2000-02-29T00:00:00Z"), Some(951_782_400.0));
    assert_eq!(t("2024-02-29T12:00:00Z"), Some(1_709_208_000.0));
    // A leap second is the next minute's first.
    assert_eq!(t("1999-12-31T23:59:60Z"), Some(946_684_800.0));
    for bad in [
        "2020-12-18",
        "2020-13-18T06:15:50Z",
        "2020-12-18T06:15:50Q",
        "yesterday",
        "2020-12-18T06:15:50.",
    ] {
        assert_eq!(t(bad), None, "{bad}");
    }
    // Dates that do not exist are refused, not moved into the next month.
    for (bad, why) in [
        (
            "2020-02-31T00:00:00Z",
            "has no day 31: month 2 of 2020 has 29 days",
        ),
        (
            "2019-02-29T00:00:00Z",
            "has no day 29: month 2 of 2019 has 28 days",
        ),
        ("1900-02-29T00:00:00Z", "month 2 of 1900 has 28 days"),
        ("2020-04-31T00:00:00Z", "month 4 of 2020 has 30 days"),
        ("2020-04-00T00:00:00Z", "has no day 0"),
        ("2020-04-01T24:00:01Z", "has no time of day 24:00:01"),
        ("2020-04-01T12:60:00Z", "has no time of day"),
        ("2020-04-01T12:00:00+15:00", "at most ±14:00"),
        ("2020-04-01T12:00:00+01:60", "at most ±14:00"),
    ] {
        let e = iso8601_s(bad).unwrap_err();
        assert!(e.contains(why), "{bad}: {e}");
    }
}

fn gpx(points: &str) -> String {
    format!(
        "<?xml version=\"1.0\"?>\n<gpx version=\"1.1\" xmlns=\"http://www.topografix.com/GPX/1/1\">\n<trk><trkseg>\n{points}</trkseg></trk>\n</gpx>\n"
    )
}

fn fail(text: &str) -> CycleError {
    parse(text)
        .and_then(|t| GpxRoute::from_track(&t))
        .unwrap_err()
}

#[test]
fn bad_gpx_files_name_the_line() {
    let ok =
        "<trkpt lat=\"45.0\" lon=\"13.0\"><ele>1</ele><time>2020-01-01T00:00:00Z</time></trkpt>\n";
    let e = fail("<gpx><trk>");
    assert!(e.msg.starts_with("not well-formed XML"), "{e}");
    let e = fail("<kml/>");
    assert!(e.msg.contains("root element is <kml>"), "{e}");
    let e = fail(&gpx(&format!("{ok}<trkpt lon=\"13.0\"/>\n")));
    assert_eq!(e.line, Some(5));
    assert!(e.msg.contains("no `lat`"), "{e}");
    let e = fail(&gpx(&format!("{ok}<trkpt lat=\"95\" lon=\"13.0\"/>\n")));
    assert!(e.msg.contains("lat = 95 is out of range"), "{e}");
    let e = fail(&gpx(&format!("{ok}<trkpt lat=\"45.001\" lon=\"east\"/>\n")));
    assert!(e.msg.contains("`east` is not a number"), "{e}");
    let e = fail(&gpx(&format!(
        "{ok}<trkpt lat=\"45.001\" lon=\"13\">\n<ele>high</ele></trkpt>\n"
    )));
    assert_eq!(e.line, Some(6));
    let e = fail(&gpx(&format!(
        "{ok}<trkpt lat=\"45.001\" lon=\"13\"><time>noon</time></trkpt>\n"
    )));
    assert!(e.msg.contains("`noon` is not a date"), "{e}");
    let e = fail(&gpx(&format!(
        "{ok}<trkpt lat=\"45.001\" lon=\"13\">\n<time>2020-02-31T00:00:00Z</time></trkpt>\n"
    )));
    assert_eq!(e.line, Some(6));
    assert!(
        e.msg
            .contains("<time> `2020-02-31T00:00:00Z` has no day 31"),
        "{e}"
    );
    let back = "<trkpt lat=\"45.001\" lon=\"13\"><time>2019-12-31T23:59:00Z</time></trkpt>\n";
    let e = fail(&gpx(&format!("{ok}{back}")));
    assert_eq!(e.line, Some(5));
    assert!(e.msg.contains("goes back 60.000 s"), "{e}");
    let same = "<trkpt lat=\"45.001\" lon=\"13\"><time>2020-01-01T00:00:00Z</time></trkpt>\n";
    assert!(
        fail(&gpx(&format!("{ok}{same}")))
            .msg
            .contains("same <time>")
    );
    assert!(fail(&gpx(ok)).msg.contains("at least two track points"));
    // A planner's <rte> is said to be one (userpass15 #13).
    let rte = "<?xml version=\"1.0\"?>\n<gpx version=\"1.1\" creator=\"t\"><rte>\
               <rtept lat=\"45\" lon=\"13\"/><rtept lat=\"45.01\" lon=\"13\"/></rte></gpx>\n";
    let e = parse(rte).unwrap_err();
    assert!(
        e.msg
            .contains("found 0; the file has 2 <rtept> points of a planned route"),
        "{e}"
    );
    let e = fail(&gpx(&format!("{ok}{ok}")));
    assert!(e.msg.contains("all in one place"), "{e}");
    // A real file with its tracks 12.7 km apart (gpxpy's korita-zbevnica.gpx): refused at
    // the first point of the far segment.
    let t =
        std::fs::read_to_string(root().join("tests/reference/gpx_korita-zbevnica.gpx")).unwrap();
    let e = fail(&t);
    assert!(
        e.msg.contains("12") && e.msg.contains("m from where the one before ends"),
        "{e}"
    );
    let line = e.line.unwrap();
    assert!(
        t.lines().nth(line - 1).unwrap().contains("<trkpt"),
        "line {line}"
    );
    // Through `load`, with the file's name.
    let e = load(
        &root().join("tests/reference/gpx_korita-zbevnica.gpx"),
        &GpxParams::default(),
    )
    .unwrap_err();
    assert!(e.contains("gpx_korita-zbevnica.gpx: line "), "{e}");
}

/// A GPX written on one line (as many exporters write it): every point is on line 1, so
/// each point's error also names its number.
#[test]
fn errors_in_a_one_line_file_name_the_track_point() {
    let pt = |lat: &str, t: &str| {
        format!(
            "<trkpt lat=\"{lat}\" lon=\"13\"><ele>1</ele><time>2020-01-01T00:00:{t}Z</time></trkpt>"
        )
    };
    let one_line = |pts: &str| {
        format!(
            "<?xml version=\"1.0\"?><gpx version=\"1.1\"><trk><trkseg>{pts}</trkseg></trk></gpx>"
        )
    };
    let (a, b) = (pt("45.0", "00"), pt("45.001", "10"));
    for (third, want) in [
        (pt("145.002", "20"), "lat = 145.002 is out of range"),
        (pt("45.002", "05"), "<time> goes back"),
        (
            "<trkpt lat=\"45.002\" lon=\"13\"><ele>x</ele></trkpt>".to_string(),
            "<ele> `x` is not a number",
        ),
        (pt("46.0", "11"), "faster than"),
    ] {
        let e = fail(&one_line(&format!("{a}{b}{third}")));
        assert_eq!(e.line, Some(1), "{e}");
        assert!(
            e.msg.contains(want) && e.msg.ends_with("(track point 3)"),
            "{e}"
        );
    }
    // A point without a time among timed ones: the second.
    let e = fail(&one_line(&format!(
        "{a}<trkpt lat=\"45.001\" lon=\"13\"/>{}",
        pt("45.002", "20")
    )));
    assert!(
        e.msg.contains("has no <time>") && e.msg.ends_with("(track point 2)"),
        "{e}"
    );
}

/// Without times on some points the route is driven with the generated profile; missing
/// elevations are interpolated along it.
#[test]
fn partial_times_and_elevations() {
    // Times on some points only: the first point without one is named (it used to drop every
    // time and drive the log as a planned route, saying nothing).
    let e = fail(&gpx(
        "<trkpt lat=\"45.0\" lon=\"13.0\"><time>2020-01-01T00:00:00Z</time></trkpt>\n\
               <trkpt lat=\"45.001\" lon=\"13.0\"><time>2020-01-01T00:00:10Z</time></trkpt>\n\
               <trkpt lat=\"45.002\" lon=\"13.0\"></trkpt>\n",
    ));
    assert_eq!(e.line, Some(6), "{e}");
    assert!(
        e.msg
            .contains("no <time>, though 2 of the 3 points have one"),
        "{e}"
    );
    let pts = "<trkpt lat=\"45.0\" lon=\"13.0\"><ele>100</ele></trkpt>\n\
               <trkpt lat=\"45.001\" lon=\"13.0\"></trkpt>\n\
               <trkpt lat=\"45.002\" lon=\"13.0\"><ele>120</ele></trkpt>\n";
    let r = GpxRoute::from_track(&parse(&gpx(pts)).unwrap()).unwrap();
    assert!(r.t_s.is_none());
    // The middle point is halfway: 110 m.
    assert!((r.z_m[1] - 110.0).abs() < 1e-6, "{}", r.z_m[1]);
    let c = r.to_cycle("x", &GpxParams::default()).unwrap();
    assert_eq!(c.speed_mps[0], 0.0);
    assert!(
        c.grade
            .iter()
            .any(|g| (g - 20.0 / r.length_m()).abs() < 1e-3)
    );
    assert!(GpxParams::default().validate().is_ok());
    let bad = GpxParams {
        smoothing_s: -1.0,
        ..GpxParams::default()
    };
    assert!(bad.validate().unwrap_err().contains("gpx.smoothing_s"));
}

/// A timed point line: latitude (longitude 13°), time, elevation.
fn pt(lat: f64, time: &str, ele: f64) -> String {
    format!("<trkpt lat=\"{lat}\" lon=\"13\"><ele>{ele}</ele><time>{time}</time></trkpt>\n")
}

fn drive(text: &str) -> Result<Cycle, CycleError> {
    let r = GpxRoute::from_track(&parse(text)?)?;
    r.to_cycle("x", &GpxParams::default())
}

/// The limits every cycle keeps hold for a route, named by the point's line (issue 23):
/// 0.01° of latitude is 1,111 m (the meridian arc at 45°: 111,132 m per degree).
#[test]
fn routes_keep_the_limits_of_cycles() {
    let t0 = "2020-01-01T00:00:00Z";
    // 1,111 m in 10 s (111 m/s) drives; in 1 s (a GPS glitch) it is refused at its line.
    let ok = gpx(&format!(
        "{}{}{}",
        pt(45.0, t0, 10.0),
        pt(45.01, "2020-01-01T00:00:10Z", 10.0),
        pt(45.011, "2020-01-01T00:00:20Z", 10.0)
    ));
    let c = drive(&ok).unwrap();
    assert!(c.speed_mps.iter().all(|&v| v <= 150.0));
    let glitch = gpx(&format!(
        "{}{}{}",
        pt(45.0, t0, 10.0),
        pt(45.01, "2020-01-01T00:00:01Z", 10.0),
        pt(45.0101, "2020-01-01T00:00:20Z", 10.0)
    ));
    let e = drive(&glitch).unwrap_err();
    assert_eq!(e.line, Some(5), "{e}");
    assert!(
        e.msg.contains("1111 m from the one before, 1 s later"),
        "{e}"
    );
    // 1,000 km in a second.
    let jump = gpx(&format!(
        "{}{}",
        pt(40.0, t0, 0.0),
        pt(49.0, "2020-01-01T00:00:01Z", 0.0)
    ));
    assert!(
        drive(&jump)
            .unwrap_err()
            .msg
            .contains("faster than the 150 m/s")
    );
    // Two points 120 years apart, or one in the year 9999: refused before any sample is made.
    for late in ["2140-01-01T00:00:00Z", "9999-12-31T23:59:59Z"] {
        let far = gpx(&format!("{}{}", pt(45.0, t0, 0.0), pt(45.001, late, 0.0)));
        let e = drive(&far).unwrap_err();
        assert_eq!(e.line, Some(5), "{e}");
        assert!(
            e.msg.contains("days after the first point's (line 4)"),
            "{e}"
        );
        assert!(e.msg.contains("at most 2000000 s (23.1 days)"), "{e}");
    }
    // 23 days drive (a parked logger), 24 do not.
    let long = gpx(&format!(
        "{}{}",
        pt(45.0, t0, 0.0),
        pt(45.001, "2020-01-23T00:00:00Z", 0.0)
    ));
    assert_eq!(drive(&long).unwrap().duration_s(), 22.0 * 86_400.0);
    // An elevation glitch: 500 m up over 111 m of road (grade 4.5 over the 50 m window).
    let steep = gpx(&format!(
        "{}{}{}",
        pt(45.0, t0, 0.0),
        pt(45.001, "2020-01-01T00:00:10Z", 500.0),
        pt(45.002, "2020-01-01T00:00:20Z", 500.0)
    ));
    let e = drive(&steep).unwrap_err();
    assert!(e.msg.contains("steeper than the 1 (45°)"), "{e}");
    assert!(matches!(e.line, Some(4 | 5)), "{e}");
    // A spike narrower than the 50 m window, in a route of 67 m (7 points 11.1 m apart):
    // every window the samples take has both its ends on the flat road beside it, so it
    // was driven flat (userpass12 #12). It is refused at its own line, 4,900 m over 25 m.
    let points = |ele: &dyn Fn(usize) -> f64| {
        (0..7)
            .map(|k| {
                let t = format!("2020-01-01T00:00:{:02}Z", 10 * k);
                pt(45.0 + 1e-4 * k as f64, &t, ele(k))
            })
            .collect::<String>()
    };
    let spike = gpx(&points(&|k| if k == 3 { 5000.0 } else { 100.0 }));
    let e = drive(&spike).unwrap_err();
    assert_eq!(e.line, Some(7), "{e}");
    assert!(
        e.msg.contains("this point is 4900 m above the road 33 m "),
        "{e}"
    );
    // GPS elevation noise of ±3 m a point is a road, not a glitch.
    let noisy = gpx(&points(&|k| if k % 2 == 0 { 103.0 } else { 97.0 }));
    assert!(drive(&noisy).is_ok());
    // Fixes at one place before the drive (a logger waiting for its altitude): only the
    // last is on the road, as the grade takes it (review33 #5).
    let road: String = (0..7)
        .map(|k| {
            let t = format!("2020-01-01T00:01:{:02}Z", 10 * k);
            pt(45.0 + 1e-4 * k as f64, &t, 120.0)
        })
        .collect();
    let waiting = gpx(&format!(
        "{}{}{road}",
        pt(45.0, "2020-01-01T00:00:00Z", 0.0),
        pt(45.0, "2020-01-01T00:00:01Z", 0.0)
    ));
    assert!(drive(&waiting).is_ok(), "{:?}", drive(&waiting).err());
}

/// ISO-8859-1 files are read when they say so; other encodings are refused by name.
#[test]
fn latin1_files_are_read_when_declared() {
    let body = "<gpx><trk><name>Caf\u{e9} M\u{fc}ller</name><trkseg>\n\
                <trkpt lat=\"45\" lon=\"13\"/><trkpt lat=\"45.001\" lon=\"13\"/>\n\
                </trkseg></trk></gpx>\n";
    let latin1: Vec<u8> = format!("<?xml version=\"1.0\" encoding=\"ISO-8859-1\"?>\n{body}")
        .chars()
        .map(|c| u8::try_from(u32::from(c)).unwrap())
        .collect();
    assert!(latin1.contains(&0xe9) && std::str::from_utf8(&latin1).is_err());
    let t = parse(&decode(&latin1).unwrap()).unwrap();
    assert_eq!(t.name, "Café Müller");
    // The same text as UTF-8 (declared so, or not at all, with a byte-order mark).
    for head in ["<?xml version='1.0' encoding='utf-8'?>\n", "\u{feff}"] {
        let utf8 = format!("{head}{body}");
        assert_eq!(
            parse(&decode(utf8.as_bytes()).unwrap()).unwrap().name,
            "Café Müller"
        );
    }
    // Latin-1 bytes with no declaration: not UTF-8, at the line of the first bad byte.
    let bare = &latin1[latin1.iter().position(|&b| b == b'\n').unwrap() + 1..];
    let e = decode(bare).unwrap_err();
    assert_eq!(e.line, Some(1), "{e}");
    assert!(
        e.msg.contains("not UTF-8") && e.msg.contains("ISO-8859-1"),
        "{e}"
    );
    let e = decode(b"<?xml version=\"1.0\" encoding=\"Shift_JIS\"?><gpx/>").unwrap_err();
    assert!(e.msg.contains("encoding `Shift_JIS` is not read"), "{e}");
    let e = decode(&[0xff, 0xfe, b'<', 0]).unwrap_err();
    assert!(e.msg.contains("UTF-16"), "{e}");
}

/// Deep nesting is refused at its line (it overflowed roxmltree's stack), and a file of
/// more points than are read is refused at the first one too many, in one linear pass.
#[test]
fn deep_and_huge_files_are_refused_by_their_line() {
    let deep = gpx(&format!(
        "<trkpt lat=\"45\" lon=\"13\">\n<extensions>\n{}</trkpt>\n",
        "<x>".repeat(20_000)
    ));
    let e = parse(&deep).unwrap_err();
    assert!(e.msg.contains("nested more than 256 deep"), "{e}");
    assert_eq!(e.line, Some(6));
    let mut pts = String::with_capacity((MAX_POINTS + 1) * 40);
    for k in 0..=MAX_POINTS {
        use std::fmt::Write;
        let _ = writeln!(
            pts,
            "<trkpt lat=\"{}\" lon=\"13\"/>",
            45.0 + k as f64 * 1e-6
        );
    }
    let e = parse(&gpx(&pts)).unwrap_err();
    assert!(e.msg.contains("too many track points"), "{e}");
    assert_eq!(e.line, Some(4 + MAX_POINTS));
}

/// Namespaced names, points in extensions that are not track points, a second track's
/// name, comments and CDATA read as XML says.
#[test]
fn xml_forms_read_as_xml_says() {
    let text = "<?xml version=\"1.0\"?>\n<!-- a comment -->\n<g:gpx xmlns:g=\"http://www.topografix.com/GPX/1/1\">\n\
                <g:trk><g:name><![CDATA[A & B]]></g:name><g:trkseg>\n\
                <g:trkpt lat='45' lon=\"13\"><g:ele>1<!-- m -->0</g:ele><g:extensions><g:trkpt lat=\"1\" lon=\"1\"/></g:extensions></g:trkpt>\n\
                <g:trkpt lat=\"45.001\" lon=\"13\" note=\"a > b\"><g:ele>2&#48;</g:ele></g:trkpt>\n\
                </g:trkseg></g:trk><g:trk><g:name>second</g:name></g:trk></g:gpx>\n";
    let t = parse(text).unwrap();
    assert_eq!(t.name, "A & B");
    assert_eq!(t.points.len(), 2);
    assert_eq!(t.points[0].ele_m, Some(10.0));
    assert_eq!(t.points[1].ele_m, Some(20.0));
    assert_eq!((t.points[0].line, t.points[1].line), (5, 6));
    assert_eq!(t.segments, 1);
}
