//! Runs in a weather file's weather (`--weather FILE --start MM-DDTHH:MM`): the boundary the
//! engine gives the model against the file's text read here by hand, the sun against pvlib,
//! a run across midnight and the year's end, the live workbench against the headless run,
//! and the flags against the config keys.

use crate::common::{cabin, live_summary_equals_play, tmp};
use cabin::config::ConfigBuilder;
use cabin::cycle;
use cabin::engine::{Engine, OUTDOOR_REFRESH_S};
use std::path::Path;

const TMY3: &str = "cycles/weather/723170TYA.CSV";
const EPW: &str = "cycles/weather/USA_IL_Chicago-OHare.Intl.AP.725300_TMY3.epw";

/// A TMY3 file's hourly column by its name, read with a plain split (value k ends at hour
/// k + 1 of the year).
fn tmy3_column(name: &str) -> Vec<f64> {
    let text = std::fs::read_to_string(TMY3).unwrap();
    let mut lines = text.lines().skip(1);
    let head: Vec<&str> = lines.next().unwrap().split(',').collect();
    let i = head.iter().position(|h| *h == name).unwrap();
    let v: Vec<f64> = lines
        .map(|l| l.split(',').nth(i).unwrap().parse().unwrap())
        .collect();
    assert_eq!(v.len(), 8760);
    v
}

/// A point-in-time hourly value at `t_h` hours of the year, linear between the stamps and
/// around the year's end (the typical year repeats), by hand.
fn at_stamps(v: &[f64], t_h: f64) -> f64 {
    let t = t_h.rem_euclid(8760.0);
    let i = t.floor() as usize;
    let f = t - i as f64;
    let a = v[(i + 8759) % 8760];
    let b = v[i % 8760];
    a + f * (b - a)
}

/// Humidity ratio from a dew point over liquid water (WMO-No. 8, 2018, Annex 4.B:
/// e = 6.112 exp(17.62 t / (243.12 + t)) hPa) and the pressure.
fn w_wmo(t_dew_c: f64, p_pa: f64) -> f64 {
    let e = 611.2 * (17.62 * t_dew_c / (243.12 + t_dew_c)).exp();
    0.621945 * e / (p_pa - e)
}

fn config(sets: &[&str]) -> cabin::config::Config {
    let mut b = ConfigBuilder::new();
    for s in sets {
        b.set(s).unwrap();
    }
    b.build().unwrap()
}

/// A run from Dec 31 23:50 (Greensboro, TMY3) through the year's end: at every boundary
/// (each 10 s of simulated time) the model's ambient air and pressure are the file's,
/// interpolated by hand; at 600 s the clock passes Dec 31 24:00 = Jan 1 00:00, where the
/// year's last record holds, then goes on toward Jan 1's first.
#[test]
fn a_run_across_the_year_end_has_the_files_air() {
    let cfg = config(&[
        &format!("weather.file={TMY3}"),
        "weather.start=12-31T23:50",
        "control.mode=auto",
    ]);
    let dry = tmy3_column("Dry-bulb (C)");
    let dew = tmy3_column("Dew-point (C)");
    let p_mbar = tmy3_column("Pressure (mbar)");
    let start_h = 8759.0 + 50.0 / 60.0;
    let mut e = Engine::new(cfg, cycle::load("udds", Path::new("cycles")).unwrap()).unwrap();
    let (mut next, mut seen, mut crossed) = (0.0, 0, false);
    let mut sum_c_s = 0.0;
    let (mut last_t, mut last_c) = (0.0, f64::NAN);
    loop {
        let s = e.signals();
        if s.time_s >= next {
            let t_h = start_h + s.time_s / 3600.0;
            let want = at_stamps(&dry, t_h);
            assert!(
                (s.out.t_amb_c - want).abs() < 1e-9,
                "{} s: {} vs the file's {want}",
                s.time_s,
                s.out.t_amb_c
            );
            let p = 100.0 * at_stamps(&p_mbar, t_h);
            assert!((e.model().p_pa() - p).abs() < 1e-6, "{} s", s.time_s);
            // Humidity: from the dew points, over water, to the WMO formula's 0.3 %.
            let dp = |k: usize| w_wmo(dew[k], 100.0 * p_mbar[k]);
            let w_file: Vec<f64> = (0..8760).map(dp).collect();
            let w = at_stamps(&w_file, t_h);
            let got = e.model().ambient().w;
            assert!((got - w).abs() / w < 3e-3, "{} s: W {got} vs {w}", s.time_s);
            if (599.0..611.0).contains(&s.time_s) {
                // Jan 1 00:00 to 00:10: between Dec 31 24:00 (the last record) and Jan 1
                // 01:00 (the first).
                let f = (s.time_s - 600.0) / 3600.0;
                let want = dry[8759] + f * (dry[0] - dry[8759]);
                assert!((s.out.t_amb_c - want).abs() < 1e-9);
                crossed = true;
            }
            if !last_c.is_nan() {
                sum_c_s += last_c * (s.time_s - last_t);
            }
            (last_t, last_c) = (s.time_s, s.out.t_amb_c);
            next = ((s.time_s / OUTDOOR_REFRESH_S).floor() + 1.0) * OUTDOOR_REFRESH_S;
            seen += 1;
        }
        if e.finished() {
            break;
        }
        e.advance();
    }
    assert!(crossed);
    assert!(seen >= 136, "{seen} boundaries in 1369 s");
    // The summary's ambient is the mean of the boundaries over the run.
    let dur = e.end_s();
    sum_c_s += last_c * (dur - last_t);
    let sum = e.summary(0.0);
    assert!(
        (sum.t_amb_c - sum_c_s / dur).abs() < 1e-9,
        "{} vs {}",
        sum.t_amb_c,
        sum_c_s / dur
    );
    // A boundary that moves conserves as a fixed one does: energy and water close (to the
    // round-off of the solver's differenced Jacobian of the flows, ~1e-12 of the throughput).
    assert!(
        sum.residual_energy_rel < 1e-10,
        "{}",
        sum.residual_energy_rel
    );
    assert!(
        sum.residual_water_g.abs() < 1e-9,
        "{}",
        sum.residual_water_g
    );
    // It was a cold night in Greensboro: the controller heated.
    assert!(dry[8759] < 10.0 && sum.e_heater_kj > 0.0, "{}", dry[8759]);
}

/// The sun of a run on the Chicago file, 10 and 20 min after Jul 21 14:00: pvlib 0.16.1's
/// solar position (NREL SPA, 41.98 N 87.92 W, UTC−6, 2023) gives elevation 54.8551° and
/// 53.1870°, azimuth 242.3703° and 245.1724°; the model's ASHRAE sun is within 1°
/// (src/weather/tests.rs). Its beam is the file's direct normal, not the clear sky's.
#[test]
fn a_run_has_pvlibs_sun_and_the_files_light() {
    let cfg = config(&[&format!("weather.file={EPW}"), "weather.start=07-21T14:00"]);
    let w = cabin::weather::Weather::load(Path::new(EPW)).unwrap();
    let mut e = Engine::new(cfg, cycle::load("udds", Path::new("cycles")).unwrap()).unwrap();
    let refs = [(600.0, 54.8551, 242.3703), (1200.0, 53.1870, 245.1724)];
    for (t, elev, az) in refs {
        while e.time_s() < t + 0.05 {
            e.advance();
        }
        let sun = e.model().sun();
        let (el, a) = (sun.altitude_rad.to_degrees(), sun.azimuth_rad.to_degrees());
        assert!((el - elev).abs() < 1.0, "{t} s: {el} vs pvlib {elev}");
        assert!((a - az).abs() < 1.0, "{t} s: {a} vs pvlib {az}");
        let s = w.at(201.0 * 24.0 + 14.0 + t / 3600.0);
        assert_eq!((sun.e_b_w_m2, sun.e_d_w_m2), (s.dni_w_m2, s.dhi_w_m2));
    }
    // The clear sky of the same place and time is another sun: the file's light is used.
    let clear = cabin::physics::sun::SunParams {
        latitude_deg: 41.98,
        longitude_deg: -87.92,
        utc_offset_h: -6.0,
        day_of_year: 202,
        clock_time_h: 14.0 + 1200.0 / 3600.0,
        ..Default::default()
    }
    .day()
    .at_run_time(0.0);
    assert!((clear.e_b_w_m2 - e.model().sun().e_b_w_m2).abs() > 1.0);
}

/// The workbench and `play` give the same run in the same weather, number for number.
#[test]
fn live_and_headless_runs_in_weather_agree() {
    let sets = vec![
        format!("weather.file={EPW}"),
        "weather.start=01-15T07:30".to_string(),
        "control.mode=auto".to_string(),
    ];
    let refs: Vec<&str> = sets.iter().map(String::as_str).collect();
    let cfg = config(&refs);
    let c = cycle::load("lap", Path::new("cycles")).unwrap();
    let a = cabin::tui::app::App::new(cfg, c, Path::new("cycles")).unwrap();
    let summary = live_summary_equals_play(a, sets);
    // A January morning in Chicago, not the configured 30 °C.
    assert!(summary.t_amb_c < 0.0, "{}", summary.t_amb_c);
}

/// `--weather FILE --start T` is `--set weather.file=FILE --set weather.start=T`, on play;
/// a bad start and a bad file are named.
#[test]
fn the_flags_are_the_config_keys() {
    let d = tmp("flags");
    let root = std::env::current_dir().unwrap();
    let run = |args: &[&str], name: &str| {
        let out = d.join(name);
        let mut a = vec!["play", "--cycle", "lap", "-q", "--summary"];
        let o = out.display().to_string();
        a.push(&o);
        a.extend_from_slice(args);
        let r = cabin(&root, &a);
        assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
        let mut v: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(out).unwrap()).unwrap();
        v.as_object_mut().unwrap().remove("wall_s");
        v
    };
    let flags = run(&["--weather", TMY3, "--start", "03-02T17:15"], "a.json");
    let keys = run(
        &[
            "--set",
            &format!("weather.file={TMY3}"),
            "--set",
            "weather.start=03-02T17:15",
        ],
        "b.json",
    );
    assert_eq!(flags, keys);
    let plain = run(&[], "c.json");
    assert_ne!(flags["t_amb_c"], plain["t_amb_c"]);
    let r = cabin(
        &root,
        &["play", "--weather", TMY3, "--start", "02-30T08:00", "-q"],
    );
    let e = String::from_utf8_lossy(&r.stderr);
    assert_eq!(r.status.code(), Some(2), "{e}");
    assert!(
        e.contains("for '--start") && e.contains("no day 30") && !e.contains("--set"),
        "{e}"
    );
    let bad = d.join("bad.epw");
    let text = std::fs::read_to_string(EPW).unwrap();
    let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
    let mut f: Vec<String> = lines[20].split(',').map(str::to_string).collect();
    f[6] = "hot".into();
    lines[20] = f.join(",");
    std::fs::write(&bad, lines.join("\n")).unwrap();
    let b = bad.display().to_string();
    let r = cabin(&root, &["play", "--weather", &b, "-q"]);
    let e = String::from_utf8_lossy(&r.stderr);
    assert_eq!(r.status.code(), Some(2), "{e}");
    assert!(
        e.contains("line 21") && e.contains("Dry Bulb Temperature") && !e.contains("panicked"),
        "{e}"
    );
    let _ = std::fs::remove_dir_all(&d);
}

/// A weather boundary that moves the air but not the wind: the outside film follows the new
/// air's viscosity and conductivity (the convection memo had kept the last hour's film for an
/// unchanged air speed). Parked, the constant free film, so the film is the forced one's
/// and the free 5 W/m²K's alone: the same as a model that started in the new air.
#[test]
fn a_weather_boundary_moves_the_film_with_the_air_at_the_same_wind() {
    use cabin::physics::model::{Kinematics, Model};
    use cabin::physics::outdoor::Outdoor;
    use cabin::physics::sun::SunState;
    let mut b = cabin::config::ConfigBuilder::new();
    b.set("convection.natural=constant").unwrap();
    let params = b.build().unwrap().model_params();
    let hour = |t_c: f64| Outdoor {
        t_c,
        rh: 0.5,
        p_pa: 101_325.0,
        wind_mps: 3.0,
        wind_from_deg: 90.0,
        sun: SunState::default(),
    };
    let k = Kinematics {
        parked: true,
        ..Default::default()
    };
    let film = |hours: &[f64]| {
        let mut m = Model::new(params.clone());
        for &t in hours {
            m.set_outdoor(&hour(t));
            m.step(1.0, &k, &k).unwrap();
        }
        m.out().h_out_w_m2k
    };
    let (moved, fresh) = (film(&[35.0, -20.0]), film(&[-20.0]));
    assert!(
        (moved / fresh - 1.0).abs() < 1e-12,
        "{moved} against {fresh}"
    );
    // And the two airs' films differ (denser, cold air: a larger forced film).
    assert!(fresh > film(&[35.0]) * 1.05, "{fresh}");
}
