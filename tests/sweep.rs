//! `cabin sweep`: every row is the single `play` run with the same settings.

use cabin::play::{self, PlayOptions};
use cabin::report::sweep::{self, SweepOptions};
use std::path::PathBuf;
use std::sync::atomic::AtomicBool;

fn opts() -> SweepOptions {
    SweepOptions {
        cycles: vec!["us06".into(), "hwfet".into()],
        climates: vec!["phoenix_july".into(), "minneapolis_january".into()],
        sets: vec!["control.mode=auto".into()],
        grid: vec![sweep::parse_grid("vehicle.powertrain=ice,ev").unwrap()],
        jobs: 2,
        cycles_dir: PathBuf::from("cycles"),
        ..Default::default()
    }
}

#[test]
fn rows_equal_single_runs() {
    let o = opts();
    let r = sweep::run(&o).unwrap();
    assert_eq!(r.summaries.len(), 8);
    let cfg = cabin::config::Config::default();
    for (j, s) in r.jobs.iter().zip(&r.summaries) {
        let mut sets = o.sets.clone();
        let mut leaves = Vec::new();
        cabin::config::flatten("", &cfg.climates[j.climate.as_ref().unwrap()], &mut leaves);
        sets.extend(leaves.into_iter().map(|(k, v)| format!("{k}={v}")));
        sets.extend(j.sets.iter().cloned());
        let po = PlayOptions {
            cycle: j.cycle.clone(),
            sets,
            cycles_dir: PathBuf::from("cycles"),
            ..Default::default()
        };
        let single = play::run(&po, &AtomicBool::new(false)).unwrap().summary;
        let strip = |x: &cabin::engine::Summary| {
            let mut v = serde_json::to_value(x).unwrap();
            v.as_object_mut().unwrap().remove("wall_s");
            v
        };
        assert_eq!(strip(s), strip(&single), "{j:?}");
    }
    // The climates matter: Minneapolis heats, Phoenix cools; the EV rows have a range penalty.
    assert!(r.summaries[0].e_evap_kj > 100.0 && r.summaries[2].e_heater_kj > 100.0);
    assert!(r.summaries[1].ev_range_penalty_pct.unwrap() > 0.0);
    let csv = sweep::csv(&o, &r);
    assert_eq!(csv.lines().count(), 9);
    assert!(csv.starts_with("run,cycle,climate,vehicle.powertrain,"));
}

#[test]
fn bad_input_is_named() {
    let mut o = opts();
    o.climates = vec!["atlantis".into()];
    let e = sweep::run(&o).err().unwrap();
    assert!(e.contains("atlantis") && e.contains("phoenix_july"), "{e}");
    let mut o = opts();
    o.grid = vec![sweep::parse_grid("hvac.fanspeed=1,2").unwrap()];
    let e = sweep::run(&o).err().unwrap();
    assert!(e.contains("hvac.fanspeed"), "{e}");
}
