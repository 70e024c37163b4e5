//! The driver's comfort in the signals and the summary: mean radiant and operative
//! temperature, PMV/PPD, time to comfort on the operative temperature, CO₂ events.

use cabin::config::{Config, ConfigBuilder};
use cabin::cycle::{self, Cycle};
use cabin::engine::{Engine, EventKind, Signals};
use cabin::play;
use cabin::run::RunOptions;
use std::path::Path;
use std::sync::atomic::AtomicBool;

fn config(sets: &[&str]) -> Config {
    let mut b = ConfigBuilder::new();
    for s in sets {
        b.set(s).unwrap();
    }
    b.build().unwrap()
}

/// Every step's signals of a play run (10 rows a second at the default 0.1 s step).
fn observed(cycle: &str, repeat: usize, sets: &[&str]) -> (Vec<Signals>, cabin::engine::Summary) {
    let opts = RunOptions {
        cycle: cycle.into(),
        sets: std::iter::once("sim.dt_s=0.1")
            .chain(sets.iter().copied())
            .map(|s| s.to_string())
            .collect(),
        rate_hz: 10.0,
        repeat,
        ..Default::default()
    };
    let mut rows = Vec::new();
    let mut take = |s: &Signals| rows.push(*s);
    let r = play::run_observed(&opts, &AtomicBool::new(false), Some(&mut take)).unwrap();
    (rows, r.summary)
}

/// A cabin at one temperature throughout: the radiant and operative temperatures are that
/// temperature, and the PMV is pythermalcomfort's for it.
#[test]
fn uniform_cabin_comfort_is_pythermalcomfort_s() {
    let cfg = config(&[
        "ambient.t_c=24",
        "ambient.rh=0.5",
        "sun.enabled=false",
        "comfort.air_speed_m_s=0.2",
    ]);
    let e = Engine::new(cfg, Cycle::new("parked", vec![0.0, 10.0], vec![0.0; 2])).unwrap();
    let c = e.signals().comfort;
    assert!((c.t_mrt_c - 24.0).abs() < 1e-9, "{}", c.t_mrt_c);
    assert!((c.t_op_c - 24.0).abs() < 1e-9, "{}", c.t_op_c);
    // pythermalcomfort 4.8.1 pmv_ppd_iso(tdb=24, tr=24, vr=v_relative(0.2, 1.2) = 0.26,
    // rh=50.0297 (PsychroLib's vapour pressure at 24 °C, 50 % through ISO 7730's saturation
    // formula), met=1.2, clo=clo_tout(24) unrounded = 0.47654, limit_inputs=False,
    // round_output=False): −0.688109, PPD 14.9546 (−0.559423 and 11.5533 at vr 0.2, the
    // air's own speed, before the body's movement was counted).
    assert!((c.pmv + 0.688109).abs() < 2e-3, "PMV {}", c.pmv);
    assert!((c.ppd_pct - 14.9546).abs() < 0.05, "PPD {}", c.ppd_pct);
    assert!(c.in_iso_range);
}

/// After a sun soak the mean radiant temperature is the area-weighted fourth-power mean of
/// the surfaces' inner faces and the interior mass, computed here by hand from the nodes.
#[test]
fn mean_radiant_temperature_by_hand_after_a_soak() {
    let cfg = config(&["ambient.t_c=35"]);
    let p = cfg.model_params();
    let mut e = Engine::new(cfg, Cycle::new("parked", vec![0.0, 600.0], vec![0.0; 2])).unwrap();
    while !e.finished() {
        e.advance();
    }
    let s = e.signals();
    let o = &s.out;
    let (mut sw, mut s4) = (0.0, 0.0);
    for (i, sp) in p.surfaces.as_array().iter().enumerate() {
        // Inner face: the two-node wall's inner node is the surface itself.
        let face = o.t_surf_c[i];
        sw += sp.area_m2;
        s4 += sp.area_m2 * (face + 273.15).powi(4);
    }
    sw += p.cabin.interior_area_m2;
    s4 += p.cabin.interior_area_m2 * (o.t_mass_c + 273.15).powi(4);
    let want = (s4 / sw).powf(0.25) - 273.15;
    assert!(
        (s.comfort.t_mrt_c - want).abs() < 1e-9,
        "{} vs {want}",
        s.comfort.t_mrt_c
    );
    // The soaked surfaces are above the air; the operative temperature lies between, nearer
    // the air at 0.2 m/s (weights √2 : 1).
    assert!(s.comfort.t_mrt_c > o.t_cabin_c + 1.0);
    let t_op = (o.t_cabin_c * 2f64.sqrt() + s.comfort.t_mrt_c) / (1.0 + 2f64.sqrt());
    assert!((s.comfort.t_op_c - t_op).abs() < 1e-9);
}

/// Time to comfort is the first instant the operative temperature is within 1 K of the
/// set-point; in a pull-down from a soak that is much later than the air's (the interior
/// and the walls stay warm long after the air is cooled).
#[test]
fn time_to_comfort_is_on_the_operative_temperature() {
    let sets = [
        "control.mode=auto",
        "cabin.t_init_c=40",
        "ambient.t_c=22",
        "sun.enabled=false",
    ];
    let (rows, s) = observed("us06", 4, &sets);
    let first = |f: &dyn Fn(&Signals) -> f64| {
        rows.iter()
            .find(|r| (f(r) - r.setpoint_c).abs() <= 1.0)
            .map(|r| r.time_s)
    };
    let op = first(&|r| r.comfort.t_op_c).expect("reaches comfort");
    let air = first(&|r| r.t_cabin_c).expect("air reaches comfort");
    assert!((s.time_to_comfort_s.unwrap() - op).abs() < 1e-9, "{s:?}");
    assert!(
        (s.time_to_air_comfort_s.unwrap() - air).abs() < 1e-9,
        "{s:?}"
    );
    assert!(op > air + 300.0, "operative {op} s, air {air} s");
}

/// CO₂ events: on recirculation with four aboard the cabin passes 1,000 and then 2,000 ppm;
/// each event, and the summary's first time, is the first step above the level.
#[test]
fn co2_events_mark_the_first_step_above_each_level() {
    let sets = ["hvac.recirc=true", "occupants.count=4", "sun.enabled=false"];
    let (rows, s) = observed("udds", 1, &sets);
    let first_above = |l: f64| rows.iter().find(|r| r.co2_ppm > l).map(|r| r.time_s);
    let t1 = first_above(1000.0).expect("passes 1000 ppm");
    let t2 = first_above(2000.0).expect("passes 2000 ppm");
    assert_eq!(s.co2_above_1000_ppm_s, Some(t1));
    assert_eq!(s.co2_above_2000_ppm_s, Some(t2));
    // On the same 0.1 s grid as the rows.
    let cfg = config(&["sim.dt_s=0.1", sets[0], sets[1], sets[2]]);
    let mut e = Engine::new(cfg, cycle::load("udds", Path::new(".")).unwrap()).unwrap();
    while !e.finished() {
        e.advance();
    }
    let ev: Vec<_> = e.events().iter().map(|e| (e.t_s, e.kind)).collect();
    assert_eq!(
        ev,
        vec![
            (t1, EventKind::Co2Above(1000.0)),
            (t2, EventKind::Co2Above(2000.0))
        ]
    );
    // With fresh air the same cabin stays near the outside 400 ppm: no event.
    let (_, fresh) = observed("udds", 1, &["occupants.count=4", "sun.enabled=false"]);
    assert_eq!(fresh.co2_above_1000_ppm_s, None);
}

/// PMV outside ISO 7730's range of application (§4: air 10–30 °C, mean radiant 10–40 °C,
/// PMV −2…+2, …) is flagged in the summary, its table and every trace row; inside it, not. A
/// 20-min soak at 42 °C under the Phoenix sun leaves the air above 50 °C (the standard's air
/// limit is 30 °C); a closed car at 24 °C with no sun is inside every limit (PMV −0.69,
/// pythermalcomfort's, above).
#[test]
fn pmv_outside_iso_7730_is_flagged() {
    let col = cabin::output::csv::COLUMNS
        .iter()
        .position(|(n, _)| *n == "pmv_in_iso_range")
        .expect("the trace has the flag");
    let hot = [
        "ambient.t_c=42",
        "ambient.rh=0.15",
        "sun.clock_time_h=15",
        "control.mode=off",
        "occupants.count=0",
    ];
    let (rows, s) = observed("park:1200", 1, &hot);
    assert!(s.t_cabin_final_c > 50.0 && s.pmv_final > 2.0, "{s:?}");
    assert!(!s.pmv_final_in_iso_range);
    let last = rows.last().unwrap();
    assert_eq!(cabin::output::csv::values(last)[col], 0.0);
    let table = cabin::output::summary::table(&s);
    assert!(
        table.contains("outside ISO 7730's range (§4): an extrapolation"),
        "{table}"
    );
    let json = cabin::output::summary::to_json(&s);
    assert!(json.contains("\"pmv_final_in_iso_range\": false"), "{json}");

    let mild = ["ambient.t_c=24", "ambient.rh=0.5", "sun.enabled=false"];
    let (rows, s) = observed("park:60", 1, &mild);
    assert!(s.pmv_final_in_iso_range, "{s:?}");
    assert!(
        rows.iter()
            .all(|r| cabin::output::csv::values(r)[col] == 1.0)
    );
    assert!(!cabin::output::summary::table(&s).contains("ISO 7730"));
}

/// A soak warms through the comfort band (20 → 42 °C past the 22 °C set-point) and brings no
/// comfort where the climate control cannot condition the air: with it off, in an ICE parked
/// with its engine off (auto: no compressor), in manual with the compressor off and the heat
/// dial at 0. A parked EV in auto, from a 42 °C soak, cools to the set-point: its time counts.
#[test]
fn no_time_to_comfort_where_the_climate_control_cannot_condition_the_air() {
    let soak = ["cabin.t_init_c=20", "ambient.t_c=42", "occupants.count=0"];
    let with = |more: &[&str]| {
        let mut sets = soak.to_vec();
        sets.extend_from_slice(more);
        observed("park:900", 1, &sets)
    };
    for (more, why) in [
        (&["control.mode=off"][..], "climate control off"),
        (
            &["control.mode=auto"],
            "the climate control could not condition the air",
        ),
        (
            &["control.mode=manual", "hvac.ac=false", "hvac.heat=0"],
            "the climate control could not condition the air",
        ),
    ] {
        let (rows, s) = with(more);
        let passed = rows
            .iter()
            .any(|r| (r.t_cabin_c - r.setpoint_c).abs() <= 1.0);
        assert!(passed, "{more:?}: the soak passes through the band");
        assert!(
            rows.last().unwrap().t_cabin_c > 30.0,
            "{more:?}: and leaves it"
        );
        assert_eq!(s.time_to_comfort_s, None, "{more:?}: {s:?}");
        assert_eq!(s.time_to_air_comfort_s, None, "{more:?}: {s:?}");
        // The table says why there is none rather than "never".
        let t = cabin::output::summary::table(&s);
        assert!(
            t.contains(&format!("within 1 K of the set-point: not counted ({why})")),
            "{t}"
        );
    }
    let (rows, ev) = with(&[
        "control.mode=auto",
        "vehicle.powertrain=ev",
        "cabin.t_init_c=42",
    ]);
    let air = ev
        .time_to_air_comfort_s
        .expect("the EV cools to the set-point");
    let first = rows
        .iter()
        .find(|r| (r.t_cabin_c - r.setpoint_c).abs() <= 1.0)
        .map(|r| r.time_s);
    assert!((first.unwrap() - air).abs() < 1e-9, "{first:?} {air}");
    assert!((rows.last().unwrap().t_cabin_c - 22.0).abs() < 1.0);
    assert!(cabin::output::summary::table(&ev).contains("air after"));
}
