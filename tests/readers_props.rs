//! Property tests of the weather and route readers on valid files with random edges (issue
//! 23 item 11): EPW and TMY3 years built from the shipped ones with a byte-order mark, CRLF,
//! a Latin-1 place name, missing-value codes in random fields, a record more or fewer than
//! 8,760, a leap day, hours written 0-23; GPX tracks with or without times (a leap day, the
//! year's end), elevations, a BOM, CRLF and a Latin-1 declaration. Each file read as a user's
//! is (from disk) either runs — a drive whose signals stay finite — or is refused with one
//! line naming the file.

use cabin::config::ConfigBuilder;
use cabin::cycle::gpx::{GpxParams, load as load_gpx};
use cabin::engine::Engine;
use cabin::weather::Weather;
use proptest::prelude::*;
use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn shipped(name: &str) -> Vec<String> {
    std::fs::read_to_string(root().join("cycles/weather").join(name))
        .unwrap()
        .lines()
        .map(str::to_string)
        .collect()
}

/// A file for one case of one property.
fn case_file(name: &str) -> PathBuf {
    static DIR: std::sync::OnceLock<PathBuf> = std::sync::OnceLock::new();
    DIR.get_or_init(|| crate::common::tmp("readers-props"))
        .join(name)
}

/// The edges a file may have, as bytes.
#[derive(Debug, Clone)]
struct Edges {
    bom: bool,
    crlf: bool,
}

fn bytes_of(lines: &[Vec<u8>], e: &Edges) -> Vec<u8> {
    let mut out = Vec::new();
    if e.bom {
        out.extend_from_slice(&[0xef, 0xbb, 0xbf]);
    }
    for l in lines {
        out.extend_from_slice(l);
        out.extend_from_slice(if e.crlf { b"\r\n" } else { b"\n" });
    }
    out
}

/// A short drive in the weather file `p`: every signal finite.
fn drive_in(p: &Path, start: &str) {
    let mut b = ConfigBuilder::new();
    let q = |s: &str| toml::Value::String(s.into()).to_string();
    b.set(&format!("weather.file={}", q(&p.display().to_string())))
        .unwrap();
    b.set(&format!("weather.start={}", q(start))).unwrap();
    let cfg = b.build().unwrap();
    let cycle = cabin::cycle::load("us06", &root().join("cycles")).unwrap();
    let mut e = Engine::new(cfg, cycle).unwrap();
    // Two simulated minutes.
    e.advance_by(1200);
    assert!(e.error().is_none(), "{:?}", e.error());
    let s = e.signals();
    for v in [
        s.t_cabin_c,
        s.rh_cabin,
        s.w_cabin_kg_kg,
        s.t_vent_c,
        s.out.t_amb_c,
    ] {
        assert!(v.is_finite(), "{s:?}");
    }
}

/// A refusal: one line, naming the file.
fn clear_error(p: &Path, e: &str) {
    assert!(e.starts_with(&p.display().to_string()), "{e}");
    assert!(!e.contains('\n'), "{e}");
}

/// An EPW record's fields with their missing codes (EnergyPlus Auxiliary Programs, the
/// weather data dictionary): dry bulb, dew point, RH, pressure, GHI, DNI, DHI, wind
/// direction, wind speed.
const EPW_MISSING: [(usize, &str); 9] = [
    (6, "99.9"),
    (7, "99.9"),
    (8, "999"),
    (9, "999999"),
    (13, "9999"),
    (14, "9999"),
    (15, "9999"),
    (20, "999"),
    (21, "999"),
];

#[derive(Debug, Clone)]
enum Count {
    Year,
    OneMore,
    OneFewer,
    LeapDay,
}

fn count() -> impl Strategy<Value = Count> {
    prop_oneof![
        Just(Count::Year),
        Just(Count::OneMore),
        Just(Count::OneFewer),
        Just(Count::LeapDay)
    ]
}

/// The records with `c` applied: `header` lines first, `leap` makes Feb 29's 24 records from
/// Feb 28's.
fn recount(
    lines: &[String],
    header: usize,
    c: &Count,
    leap: impl Fn(&str) -> String,
) -> Vec<String> {
    let (head, recs) = lines.split_at(header);
    let mut recs = recs.to_vec();
    match c {
        Count::Year => {}
        Count::OneMore => recs.push(recs[recs.len() - 1].clone()),
        Count::OneFewer => {
            recs.pop();
        }
        Count::LeapDay => {
            // Feb 28 is day 59: records 58 * 24 .. 59 * 24.
            let day: Vec<String> = recs[58 * 24..59 * 24].iter().map(|r| leap(r)).collect();
            recs.splice(59 * 24..59 * 24, day);
        }
    }
    head.iter().cloned().chain(recs).collect()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]

    /// An EPW year with random edges runs or is refused in one line naming the file.
    #[test]
    fn epw_years_run_or_are_refused_clearly(
        edges in (any::<bool>(), any::<bool>()).prop_map(|(bom, crlf)| Edges { bom, crlf }),
        latin1 in any::<bool>(),
        missing in prop::collection::vec((0usize..8760, 0usize..EPW_MISSING.len()), 0..30),
        c in count(),
        hours_from_0 in prop::bool::weighted(0.15),
        day in 1u32..=28,
    ) {
        let lines = shipped("USA_IL_Chicago-OHare.Intl.AP.725300_TMY3.epw");
        let mut lines = lines;
        for (rec, f) in &missing {
            let (field, code) = EPW_MISSING[*f];
            let mut v: Vec<String> = lines[8 + rec].split(',').map(str::to_string).collect();
            v[field] = code.to_string();
            lines[8 + rec] = v.join(",");
        }
        if hours_from_0 {
            for l in &mut lines[8..] {
                let mut v: Vec<String> = l.split(',').map(str::to_string).collect();
                v[3] = (v[3].parse::<u32>().unwrap() - 1).to_string();
                *l = v.join(",");
            }
        }
        let lines = recount(&lines, 8, &c, |r| {
            let mut v: Vec<String> = r.split(',').map(str::to_string).collect();
            v[2] = "29".into();
            v.join(",")
        });
        let mut bytes: Vec<Vec<u8>> = lines.into_iter().map(String::into_bytes).collect();
        if latin1 {
            // "Chicago Ohare" as "Chicago Ohäre", ä a single Latin-1 byte.
            bytes[0] = b"LOCATION,Chicago Oh\xe4re Intl Ap,IL,USA,TMY3,725300,41.98,-87.92,-6.0,201.0"
                .to_vec();
        }
        let p = case_file("w.epw");
        std::fs::write(&p, bytes_of(&bytes, &edges)).unwrap();
        match Weather::load(&p) {
            Ok(w) => {
                assert_eq!(w.hours.len(), 8760);
                drive_in(&p, &format!("07-{day:02}T14:00"));
            }
            Err(e) => {
                clear_error(&p, &e.to_string());
                // A year of 8,760 records, hours 1-24, is read whatever its BOM, line ends,
                // place name and missing codes (isolated codes are filled).
                prop_assert!(!matches!(c, Count::Year) || hours_from_0, "{e}");
            }
        }
    }

    /// A TMY3 year with random edges runs or is refused in one line naming the file.
    #[test]
    fn tmy3_years_run_or_are_refused_clearly(
        edges in (any::<bool>(), any::<bool>()).prop_map(|(bom, crlf)| Edges { bom, crlf }),
        c in count(),
        hour_00 in prop::bool::weighted(0.15),
        day in 1u32..=28,
    ) {
        let mut lines = shipped("723170TYA.CSV");
        if hour_00 {
            // The last hour of each day written as 00:00 of the same date.
            for l in &mut lines[2..] {
                if l.contains(",24:00,") {
                    *l = l.replacen(",24:00,", ",00:00,", 1);
                }
            }
        }
        let lines = recount(&lines, 2, &c, |r| r.replacen("02/28/", "02/29/", 1));
        let bytes: Vec<Vec<u8>> = lines.into_iter().map(String::into_bytes).collect();
        let p = case_file("w.csv");
        std::fs::write(&p, bytes_of(&bytes, &edges)).unwrap();
        match Weather::load(&p) {
            Ok(w) => {
                assert_eq!(w.hours.len(), 8760);
                drive_in(&p, &format!("01-{day:02}T08:00"));
            }
            Err(e) => {
                clear_error(&p, &e.to_string());
                prop_assert!(!matches!(c, Count::Year) || hour_00, "{e}");
            }
        }
    }
}

/// A GPX track: points a few metres to a few hundred apart, with times or not.
#[derive(Debug, Clone)]
struct Track {
    steps: Vec<(f64, f64, f64, u32)>,
    times: bool,
    start: usize,
    latin1: bool,
    edges: Edges,
}

/// Start instants: an ordinary day, a leap day and the last seconds of a year.
const STARTS: [&str; 3] = [
    "2021-07-14T09:00:",
    "2020-02-29T23:59:",
    "2019-12-31T23:59:",
];

fn track() -> impl Strategy<Value = Track> {
    (
        prop::collection::vec(
            (-4e-4..4e-4f64, -4e-4..4e-4f64, -2.0..2.0f64, 1u32..10),
            2..300,
        ),
        any::<bool>(),
        0usize..STARTS.len(),
        any::<bool>(),
        (any::<bool>(), any::<bool>()).prop_map(|(bom, crlf)| Edges { bom, crlf }),
    )
        .prop_map(|(steps, times, start, latin1, edges)| Track {
            steps,
            times,
            start,
            latin1,
            edges,
        })
}

/// The instant `s` seconds after `STARTS[i]`'s minute began plus 30 s.
fn stamp(i: usize, s: u32) -> String {
    // Whole days are not reached (at most 300 points × 9 s): carry into minutes and hours
    // by hand from the start's 23:59:30 or 09:00:30.
    let base = STARTS[i];
    let (date, clock) = base.split_once('T').unwrap();
    let h: u32 = clock[..2].parse().unwrap();
    let m: u32 = clock[3..5].parse().unwrap();
    let total = h * 3600 + m * 60 + 30 + s;
    let days = total / 86_400;
    let rest = total % 86_400;
    let date = match (days, date) {
        (0, d) => d.to_string(),
        (_, "2020-02-29") => "2020-03-01".into(),
        (_, "2019-12-31") => "2020-01-01".into(),
        (_, d) => d.to_string(),
    };
    format!(
        "{date}T{:02}:{:02}:{:02}Z",
        rest / 3600,
        rest / 60 % 60,
        rest % 60
    )
}

fn gpx_bytes(t: &Track) -> Vec<u8> {
    let mut lines: Vec<Vec<u8>> = Vec::new();
    let enc = if t.latin1 { "ISO-8859-1" } else { "UTF-8" };
    lines.push(format!("<?xml version=\"1.0\" encoding=\"{enc}\"?>").into_bytes());
    lines.push(
        b"<gpx version=\"1.1\" creator=\"props\" xmlns=\"http://www.topografix.com/GPX/1/1\">"
            .to_vec(),
    );
    let mut name = b"<trk><name>Vi".to_vec();
    // "é" in the encoding declared.
    name.extend_from_slice(if t.latin1 {
        b"\xe9"
    } else {
        "\u{e9}".as_bytes()
    });
    name.extend_from_slice(b"njan</name><trkseg>");
    lines.push(name);
    let (mut lat, mut lon, mut ele, mut s) = (45.27, 13.72, 300.0, 0);
    for (k, &(dlat, dlon, dele, ds)) in t.steps.iter().enumerate() {
        if k > 0 {
            lat += dlat;
            lon += dlon;
            ele += dele;
            s += ds;
        }
        let time = if t.times {
            format!("<time>{}</time>", stamp(t.start, s))
        } else {
            String::new()
        };
        lines.push(
            format!("<trkpt lat=\"{lat:.7}\" lon=\"{lon:.7}\"><ele>{ele:.2}</ele>{time}</trkpt>")
                .into_bytes(),
        );
    }
    lines.push(b"</trkseg></trk></gpx>".to_vec());
    // A BOM with a Latin-1 declaration contradicts itself: the reader refuses that, so the
    // BOM goes only on UTF-8 here.
    let edges = Edges {
        bom: t.edges.bom && !t.latin1,
        ..t.edges.clone()
    };
    bytes_of(&lines, &edges)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// A GPX track with random edges drives (finite signals, times rising, speeds within the
    /// limits) or is refused in one line naming the file.
    #[test]
    fn gpx_tracks_drive_or_are_refused_clearly(t in track()) {
        let p = case_file("r.gpx");
        std::fs::write(&p, gpx_bytes(&t)).unwrap();
        match load_gpx(&p, &GpxParams::default()) {
            Ok((c, _)) => {
                prop_assert_eq!(c.time_s[0], 0.0);
                prop_assert!(c.time_s.windows(2).all(|w| w[1] > w[0]));
                prop_assert!(c.speed_mps.iter().all(|v| v.is_finite() && *v >= 0.0));
                let cfg = ConfigBuilder::new().build().unwrap();
                let mut e = Engine::new(cfg, c).unwrap();
                e.advance_by(600);
                prop_assert!(e.error().is_none(), "{:?}", e.error());
                let s = e.signals();
                prop_assert!(s.t_cabin_c.is_finite() && s.speed_mps.is_finite(), "{s:?}");
            }
            Err(e) => clear_error(&p, &e),
        }
    }
}
