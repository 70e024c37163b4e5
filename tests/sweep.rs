//! `cabin sweep`: every row is the single `play` run with the same settings.

use crate::common;
use cabin::play;
use cabin::report::shard;
use cabin::report::sweep::{self, SweepOptions};
use cabin::run::RunOptions;
use std::path::{Path, PathBuf};
use std::sync::atomic::AtomicBool;

fn opts() -> SweepOptions {
    SweepOptions {
        cycles: vec!["us06".into(), "hwfet".into()],
        climates: vec!["phoenix_july".into(), "minneapolis_january".into()],
        // A key the climates set too: the `--set` wins over the preset, as in `play`.
        sets: vec!["control.mode=auto".into(), "ambient.rh=0.3".into()],
        grid: vec![sweep::parse_grid("vehicle.powertrain=ice,ev").unwrap()],
        jobs: 2,
        cycles_dir: PathBuf::from("cycles"),
        ..Default::default()
    }
}

/// Each row is what a user gets from `cabin play` typed with the row's settings, the climate
/// by name (`--climate`), the grid point as a `--set`: the real binary, its own parsing and
/// preset lookup, its summary file read back. A job given another job's climate or grid
/// point, a preset key dropped or applied in another order than `--climate` applies it, or
/// a row built from the wrong summary fails here.
#[test]
fn rows_equal_the_play_a_user_types() {
    let o = opts();
    let r = sweep::run(&o).unwrap();
    assert_eq!(r.summaries.len(), 8);
    let d = common::tmp("rows_equal_play");
    let root = std::env::current_dir().unwrap();
    for (j, s) in r.jobs.iter().zip(&r.summaries) {
        let file = d.join(format!("run{}.json", j.run));
        let mut args = vec![
            "play".to_string(),
            "-q".into(),
            "--cycle".into(),
            j.cycle.clone(),
            "--climate".into(),
            j.climate.clone().unwrap(),
            "--summary".into(),
            file.display().to_string(),
        ];
        for set in o.sets.iter().chain(&j.sets) {
            args.extend(["--set".to_string(), set.clone()]);
        }
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        let out = common::cabin(&root, &args);
        assert!(out.status.success(), "{j:?}: {}", common::stderr(&out));
        let mut single: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(&file).unwrap()).unwrap();
        let single = single.as_object_mut().unwrap();
        // A complete run's summary carries no `interrupted` or `error` mark.
        assert!(!single.contains_key("interrupted") && !single.contains_key("error"));
        single.remove("wall_s");
        // Both sides as text read back (serde_json's reader is not exact to the last digit;
        // the same text reads the same).
        let mut row: serde_json::Value =
            serde_json::from_str(&serde_json::to_string(s).unwrap()).unwrap();
        row.as_object_mut().unwrap().remove("wall_s");
        assert_eq!(row, serde_json::Value::Object(single.clone()), "{j:?}");
    }
    let _ = std::fs::remove_dir_all(&d);
    // The climates matter: Minneapolis heats, Phoenix cools; the EV rows have a range penalty.
    assert!(r.summaries[0].e_evap_kj > 100.0 && r.summaries[2].e_heater_kj > 100.0);
    assert!(r.summaries[1].ev_range_penalty_pct.unwrap() > 0.0);
    let csv = sweep::csv(&o, &r);
    assert_eq!(csv.lines().count(), 9);
    assert!(csv.starts_with("run,cycle,climate,vehicle.powertrain,"));
    // Inputs, then results, the clock and the identity last.
    let head: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    let at = |c: &str| head.iter().position(|h| *h == c).unwrap_or(usize::MAX);
    let order = [
        "vehicle.powertrain",
        "powertrain",
        "control_mode",
        "t_amb_c",
        "duration_s",
        "steps",
        "t_cabin_final_c",
        "e_evap_kj",
        "ev_range_penalty_pct",
        "residual_energy_j",
    ];
    for w in order.windows(2) {
        assert!(at(w[0]) < at(w[1]), "{} before {}: {head:?}", w[0], w[1]);
    }
    assert_eq!(head[head.len() - 4..], ["wall_s", "grid", "runs", "shard"]);
    // No float noise: every decimal number has at most six significant digits.
    let summary_cols = at("powertrain")..head.len() - 3;
    for line in csv.lines().skip(1) {
        let f: Vec<&str> = line.split(',').collect();
        for cell in &f[summary_cols.clone()] {
            if cell.parse::<f64>().is_err() || !cell.contains('.') {
                continue;
            }
            let mantissa = cell.split(['e', 'E']).next().unwrap();
            let digits = mantissa
                .chars()
                .filter(char::is_ascii_digit)
                .skip_while(|c| *c == '0')
                .count();
            assert!(digits <= 6, "{cell} in {line}");
        }
    }
}

/// The columns are every field any run's summary has, whichever powertrain runs first: with
/// an EV first the ICE rows lost their traction fuel (three fields added to the summary
/// after the list of optional ones), and two shards of one grid had different headers.
#[test]
fn the_columns_hold_every_summary_field_whichever_run_comes_first() {
    let mut heads = Vec::new();
    for grid in ["vehicle.powertrain=ev,ice", "vehicle.powertrain=ice,ev"] {
        let o = SweepOptions {
            cycles: vec!["lap".into()],
            grid: vec![sweep::parse_grid(grid).unwrap()],
            jobs: 1,
            cycles_dir: PathBuf::from("cycles"),
            ..Default::default()
        };
        let r = sweep::run(&o).unwrap();
        let csv = sweep::csv(&o, &r);
        let head: Vec<String> = csv
            .lines()
            .next()
            .unwrap()
            .split(',')
            .map(String::from)
            .collect();
        for s in &r.summaries {
            let v = serde_json::to_value(s).unwrap();
            for k in v.as_object().unwrap().keys() {
                assert!(
                    k == "cycle" || head.contains(k),
                    "{grid}: `{k}` of the {} run is not a column",
                    s.powertrain
                );
            }
        }
        let mut sorted = head.clone();
        sorted.retain(|h| h != "vehicle.powertrain");
        heads.push(sorted);
    }
    assert_eq!(heads[0], heads[1]);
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

/// A small grid on a short cycle: 2 cycles × 2 climates × 3 fan settings = 12 runs.
fn small(dir: &std::path::Path) -> SweepOptions {
    let cyc = dir.join("short.csv");
    let mut text = String::from("time_s,speed_mps\n");
    for t in 0..=40 {
        let v = if (5..=35).contains(&t) { 10.0 } else { 0.0 };
        text.push_str(&format!("{t},{v}\n"));
    }
    std::fs::write(&cyc, text).unwrap();
    SweepOptions {
        cycles: vec![cyc.display().to_string(), "lap".into()],
        climates: vec!["phoenix_july".into(), "minneapolis_january".into()],
        sets: vec!["control.mode=auto".into()],
        grid: vec![sweep::parse_grid("sim.dt_s=0.05,0.1,0.2").unwrap()],
        jobs: 2,
        cycles_dir: PathBuf::from("cycles"),
        ..Default::default()
    }
}

/// The rows of a sweep CSV by column name, `wall_s` (the clock) and `shard` (which slice ran
/// it) left out: what must be the same however the grid was cut.
fn rows_of(text: &str) -> Vec<Vec<String>> {
    let mut lines = text.lines();
    let head: Vec<&str> = lines.next().unwrap().split(',').collect();
    let keep: Vec<usize> = (0..head.len())
        .filter(|&i| head[i] != "wall_s" && head[i] != "shard")
        .collect();
    let mut out = vec![keep.iter().map(|&i| head[i].to_string()).collect()];
    for l in lines {
        let f: Vec<&str> = l.split(',').collect();
        assert_eq!(f.len(), head.len(), "{l}");
        out.push(keep.iter().map(|&i| f[i].to_string()).collect());
    }
    out
}

#[test]
fn shards_merge_to_the_unsharded_sweep_row_for_row() {
    let d = common::tmp("shards");
    let mut o = small(&d);
    o.out = Some(d.join("all.csv"));
    let all = sweep::run(&o).unwrap();
    assert_eq!((all.planned, all.finished, all.skipped), (12, 12, 0));
    let whole = std::fs::read_to_string(d.join("all.csv")).unwrap();
    let want = rows_of(&whole);
    assert_eq!(want.len(), 13);
    // Rows in grid order, each with its number, cycle and grid value as the grid lists them.
    for (i, r) in want[1..].iter().enumerate() {
        assert_eq!(r[0], (i + 1).to_string());
        assert_eq!(r[1].ends_with("short.csv"), i < 6, "{r:?}");
        assert_eq!(r[3], ["0.05", "0.1", "0.2"][i % 3]);
    }
    let mut seen_runs = 0;
    for n in [1usize, 2, 3, 7] {
        let mut files = Vec::new();
        for i in 0..n {
            let mut s = small(&d);
            s.shard = format!("{i}/{n}").parse().unwrap();
            let f = d.join(format!("s{i}of{n}.csv"));
            s.out = Some(f.clone());
            let r = sweep::run(&s).unwrap();
            // Round robin: shard i has runs i+1, i+1+n, ...
            assert_eq!(r.finished, (12 + n - 1 - i) / n, "{i}/{n}");
            seen_runs += r.finished;
            files.push(f);
        }
        let merged = d.join(format!("merged{n}.csv"));
        let m = shard::merge(&files, &merged).unwrap();
        assert_eq!((m.rows, m.shards), (12, n));
        assert_eq!(
            rows_of(&std::fs::read_to_string(&merged).unwrap()),
            want,
            "N = {n}"
        );
        if n > 1 {
            // A shard missing is named; a shard given twice is a duplicate.
            let e = shard::merge(&files[1..], &d.join("x.csv")).unwrap_err();
            assert!(
                e.contains(&format!("shard 0 of {n}")) && e.contains("run 1"),
                "{e}"
            );
            let mut twice = files.clone();
            twice.push(files[0].clone());
            let e = shard::merge(&twice, &d.join("x.csv")).unwrap_err();
            assert!(e.contains("run 1 twice"), "{e}");
        }
    }
    assert_eq!(seen_runs, 4 * 12);
    // Shards of another grid (one more fan setting: other run numbers) do not mix.
    let mut other = small(&d);
    other.grid = vec![sweep::parse_grid("sim.dt_s=0.05,0.1,0.25").unwrap()];
    other.shard = "1/2".parse().unwrap();
    other.out = Some(d.join("other.csv"));
    sweep::run(&other).unwrap();
    let e = shard::merge(
        &[d.join("s0of2.csv"), d.join("other.csv")],
        &d.join("x.csv"),
    )
    .unwrap_err();
    assert!(e.contains("not the same sweep"), "{e}");
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn a_rerun_resumes_and_redoes_only_what_is_missing() {
    let d = common::tmp("resume");
    let mut o = small(&d);
    o.shard = "1/3".parse().unwrap();
    let f = d.join("s.csv");
    o.out = Some(f.clone());
    let first = sweep::run(&o).unwrap();
    assert_eq!(first.finished, 4);
    let full = std::fs::read_to_string(&f).unwrap();
    // A rerun of a complete shard runs nothing.
    let again = sweep::run(&o).unwrap();
    assert_eq!((again.finished, again.skipped), (0, 4));
    assert_eq!(std::fs::read_to_string(&f).unwrap(), full);
    // Killed mid-row, with a row lost before it: the partial row is cut off, and the two
    // runs redone.
    let lines: Vec<&str> = full.lines().collect();
    let cut = format!(
        "{}\n{}\n{}\n{}",
        lines[0],
        lines[1],
        lines[3],
        &lines[4][..lines[4].len() / 2]
    );
    std::fs::write(&f, cut).unwrap();
    let r = sweep::run(&o).unwrap();
    assert_eq!((r.finished, r.skipped), (2, 2));
    let text = std::fs::read_to_string(&f).unwrap();
    let mut got = rows_of(&text);
    got[1..].sort_by_key(|r| r[0].parse::<usize>().unwrap());
    assert_eq!(got, rows_of(&full));
    // Another sweep's file is not overwritten.
    let mut other = small(&d);
    other.shard = "0/3".parse().unwrap();
    other.out = Some(f.clone());
    let e = sweep::run(&other).err().unwrap();
    assert!(
        e.contains("another sweep") && e.contains("shard 1/3"),
        "{e}"
    );
    std::fs::write(&f, "time_s,speed_mps\n0,0\n").unwrap();
    let e = sweep::run(&o).err().unwrap();
    assert!(e.contains("not a cabin sweep output"), "{e}");
    let _ = std::fs::remove_dir_all(&d);
}

/// A grid over weather — two cities (a TMY3 and an EPW file) × three days across the year's
/// end × two clock times — shards and merges like any other, row for row; each row is the
/// single run in its weather.
#[test]
fn shards_of_a_weather_grid_merge_to_the_unsharded_sweep() {
    const TMY3: &str = "cycles/weather/723170TYA.CSV";
    const EPW: &str = "cycles/weather/USA_IL_Chicago-OHare.Intl.AP.725300_TMY3.epw";
    let d = common::tmp("weather-shards");
    let grid = |d: &std::path::Path| {
        let mut o = small(d);
        o.cycles.truncate(1);
        o.climates.clear();
        o.grid = sweep::weather_axes(
            &[TMY3.into(), EPW.into()],
            &[],
            &["12-30..01-01".into()],
            &["08:00".into(), "17:00".into()],
        )
        .unwrap();
        o
    };
    let mut o = grid(&d);
    o.out = Some(d.join("all.csv"));
    let all = sweep::run(&o).unwrap();
    assert_eq!(all.finished, 12);
    let whole = std::fs::read_to_string(d.join("all.csv")).unwrap();
    let want = rows_of(&whole);
    assert_eq!(
        &want[0][..5],
        ["run", "cycle", "climate", "weather.file", "weather.start"]
    );
    let starts: Vec<&str> = want[1..7].iter().map(|r| r[4].as_str()).collect();
    assert_eq!(
        starts,
        [
            "12-30T08:00",
            "12-30T17:00",
            "12-31T08:00",
            "12-31T17:00",
            "01-01T08:00",
            "01-01T17:00"
        ]
    );
    assert!(want[1..7].iter().all(|r| r[3] == TMY3) && want[7..].iter().all(|r| r[3] == EPW));
    for n in [2usize, 5] {
        let mut files = Vec::new();
        for i in 0..n {
            let mut s = grid(&d);
            s.shard = format!("{i}/{n}").parse().unwrap();
            let f = d.join(format!("w{i}of{n}.csv"));
            s.out = Some(f.clone());
            sweep::run(&s).unwrap();
            files.push(f);
        }
        let merged = d.join(format!("wmerged{n}.csv"));
        shard::merge(&files, &merged).unwrap();
        assert_eq!(
            rows_of(&std::fs::read_to_string(&merged).unwrap()),
            want,
            "N = {n}"
        );
    }
    // Row 8 (Chicago, Dec 30 17:00) is the single run with those settings.
    let head = &want[0];
    let col = |k: &str| head.iter().position(|h| h == k).unwrap();
    let mut sets = o.sets.clone();
    sets.extend([
        format!("weather.file={EPW}"),
        "weather.start=12-30T17:00".into(),
    ]);
    let po = RunOptions {
        cycle: o.cycles[0].clone(),
        sets,
        cycles_dir: PathBuf::from("cycles"),
        ..Default::default()
    };
    let single = play::run(&po, &AtomicBool::new(false)).unwrap().summary;
    let row = &want[8];
    let t: f64 = row[col("t_amb_c")].parse().unwrap();
    assert!(
        (t - single.t_amb_c).abs() <= 1e-5 * single.t_amb_c.abs().max(1.0),
        "{t} vs {}",
        single.t_amb_c
    );
    let e: f64 = row[col("e_heater_kj")].parse().unwrap();
    assert!((e - single.e_heater_kj).abs() <= 1e-5 * single.e_heater_kj.abs().max(1.0));
    let _ = std::fs::remove_dir_all(&d);
}

/// `--out x.parquet`: the rows go to the CSV journal `x.parquet.csv` as they finish (resumable,
/// as any `--out`), and the Parquet file is written once the shard is complete; a merge of
/// Parquet shards reads their journals and writes Parquet. (scripts/check_parquet.py reads the
/// file with pyarrow, pandas and polars against its journal; .ci/run runs it.)
#[cfg(feature = "parquet")]
#[test]
fn parquet_output_is_written_from_a_resumable_journal() {
    use cabin::report::sweep_parquet::journal;
    let d = common::tmp("parquet");
    let mut o = small(&d);
    o.out = Some(d.join("all.csv"));
    sweep::run(&o).unwrap();
    let want = rows_of(&std::fs::read_to_string(d.join("all.csv")).unwrap());
    let pq = d.join("all.parquet");
    o.out = Some(pq.clone());
    let r = sweep::run(&o).unwrap();
    assert_eq!(r.parquet.as_deref(), Some(pq.as_path()));
    assert_eq!(
        rows_of(&std::fs::read_to_string(journal(&pq)).unwrap()),
        want
    );
    let bytes = std::fs::read(&pq).unwrap();
    assert!(bytes.starts_with(b"PAR1") && bytes.ends_with(b"PAR1"));
    // The row count and columns in the file's own metadata, by the parquet crate's reader.
    use parquet::file::reader::{FileReader, SerializedFileReader};
    let meta = |p: &std::path::Path| {
        let f = SerializedFileReader::new(std::fs::File::open(p).unwrap()).unwrap();
        let m = f.metadata().file_metadata().clone();
        let names: Vec<String> = m
            .schema_descr()
            .columns()
            .iter()
            .map(|c| c.name().to_string())
            .collect();
        (m.num_rows(), names)
    };
    let (n, names) = meta(&pq);
    assert_eq!(n, 12);
    let head = std::fs::read_to_string(journal(&pq)).unwrap();
    let cols: Vec<&str> = head.lines().next().unwrap().split(',').collect();
    assert_eq!(names, cols);
    // A rerun finds every run done and writes the same rows again.
    let again = sweep::run(&o).unwrap();
    assert_eq!((again.finished, again.skipped), (0, 12));
    assert_eq!(meta(&pq).0, 12);
    // Shards as Parquet, merged into Parquet.
    let mut files = Vec::new();
    for i in 0..3 {
        let mut s = small(&d);
        s.shard = format!("{i}/3").parse().unwrap();
        let f = d.join(format!("p{i}.parquet"));
        s.out = Some(f.clone());
        sweep::run(&s).unwrap();
        assert_eq!(meta(&f).0, 4);
        files.push(f);
    }
    let merged = d.join("merged.parquet");
    cabin::report::sweep_parquet::merge(&files, &merged).unwrap();
    assert_eq!(meta(&merged).0, 12);
    assert_eq!(
        rows_of(&std::fs::read_to_string(journal(&merged)).unwrap()),
        want
    );
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn a_shard_past_the_grid_is_refused_before_any_file_and_the_others_merge() {
    // 2 runs in 3 shards: shard 2 would own none. Its empty file used to stop the merge of
    // every shard's file ("empty (its shard has not run)").
    let d = common::tmp("emptyshard");
    let grid = [
        "sweep",
        "--cycle",
        "lap",
        "--grid",
        "ambient.t_c=25,30",
        "-q",
    ];
    for i in 0..2 {
        let f = format!("s{i}.csv");
        let shard = format!("{i}/3");
        let o = common::cabin(&d, &[&grid[..], &["--shard", &shard, "--out", &f]].concat());
        assert!(o.status.success(), "{}", common::stderr(&o));
    }
    let o = common::cabin(
        &d,
        &[&grid[..], &["--shard", "2/3", "--out", "s2.csv"]].concat(),
    );
    common::fails_with(&o, &["--shard 2/3", "2 runs", "at most 2 shards"]);
    assert!(!d.join("s2.csv").exists());
    // Without --out too (it used to print a header of the identity columns alone).
    let o = common::cabin(&d, &[&grid[..], &["--shard", "2/3"]].concat());
    common::fails_with(&o, &["--shard 2/3"]);
    assert!(o.stdout.is_empty());
    let o = common::cabin(
        &d,
        &["sweep", "merge", "s0.csv", "s1.csv", "--out", "all.csv"],
    );
    assert!(o.status.success(), "{}", common::stderr(&o));
    let all = std::fs::read_to_string(d.join("all.csv")).unwrap();
    assert_eq!(common::whole_rows(&all), 2);
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn a_grid_key_given_twice_is_refused() {
    // `--grid ambient.t_c=30,35 --grid ambient.t_c=20` used to run both rows at 20 °C
    // (t_amb_c 20) under two `ambient.t_c` columns reading 30 and 35.
    let d = common::tmp("gridtwice");
    let o = common::cabin(
        &d,
        &[
            "sweep",
            "--cycle",
            "lap",
            "--grid",
            "ambient.t_c=30,35",
            "--grid",
            "ambient.t_c=20",
            "-q",
        ],
    );
    common::fails_with(&o, &["`ambient.t_c` given twice"]);
    assert!(o.stdout.is_empty());
    // A value twice in one --grid (userpass12 #13: run twice, unsaid), as written or as the
    // same number.
    for (grid, want) in [
        (
            "hvac.ac=true,false,true",
            "the value true is given twice: its runs would run twice",
        ),
        ("ambient.t_c=1,2,1.0", "the value 1 is given twice (as 1.0)"),
    ] {
        let o = common::cabin(&d, &["sweep", "--cycle", "lap", "--grid", grid, "-q"]);
        common::fails_with(&o, &[want]);
    }
    let w = "cycles/weather/723170TYA.CSV";
    let o = common::cabin(
        Path::new(env!("CARGO_MANIFEST_DIR")),
        &[
            "sweep",
            "--cycle",
            "lap",
            "--weather",
            w,
            "--grid",
            &format!("weather.file={w}"),
            "-q",
        ],
    );
    common::fails_with(&o, &["`weather.file` given twice", "--weather"]);
    // A dimension with no values (the library's grid, as Python's `grid={"k": []}` gives
    // it) is named, not taken for a sweep without cycles.
    let mut o = opts();
    o.grid = vec![("ambient.t_c".into(), vec![])];
    let e = sweep::run(&o).err().unwrap();
    assert!(e.contains("`ambient.t_c` has no values"), "{e}");
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn start_dates_without_a_weather_file_are_refused() {
    // `sweep --days 01-01,07-01 --at 08:00` without --weather used to run, exit 0, rows
    // labelled January and July with the same cabin to the last digit.
    let d = common::tmp("startsnofile");
    let o = common::cabin(
        &d,
        &[
            "sweep",
            "--cycle",
            "lap",
            "--days",
            "01-01,07-01",
            "--at",
            "08:00",
            "-q",
        ],
    );
    common::fails_with(
        &o,
        &["weather.start is a grid dimension", "no weather file"],
    );
    assert!(o.stdout.is_empty());
    // With a file (here from a --set, as a config file would give it) the starts are real.
    let w = Path::new(env!("CARGO_MANIFEST_DIR")).join("cycles/weather/723170TYA.CSV");
    let o = common::cabin(
        &d,
        &[
            "sweep",
            "--cycle",
            "lap",
            "--set",
            &format!("weather.file={:?}", w.display().to_string()),
            "--start",
            "01-15T08:00,07-15T08:00",
            "-q",
        ],
    );
    assert!(o.status.success(), "{}", common::stderr(&o));
    let rows = rows_of(&String::from_utf8_lossy(&o.stdout));
    let t = rows[0].iter().position(|c| c == "t_amb_c").unwrap();
    assert_ne!(rows[1][t], rows[2][t], "January and July differ");
    let _ = std::fs::remove_dir_all(&d);
}

/// `sweep plot` writes SVG, and a name of another kind is refused (`x.png` got SVG inside).
#[test]
fn sweep_plot_refuses_a_name_that_is_not_svg() {
    let d = common::tmp("plot-ext");
    let o = common::cabin(
        &d,
        &[
            "sweep",
            "--cycle",
            "lap",
            "--grid",
            "ambient.t_c=20,30",
            "-q",
            "--out",
            "s.csv",
        ],
    );
    assert!(o.status.success(), "{}", common::stderr(&o));
    let plot = |out: &str| {
        common::cabin(
            &d,
            &["sweep", "plot", "s.csv", "--x", "ambient.t_c", "--out", out],
        )
    };
    common::fails_with(&plot("x.png"), &["--out x.png", "SVG", ".svg"]);
    assert!(!d.join("x.png").exists());
    let o = plot("x.svg");
    assert!(o.status.success(), "{}", common::stderr(&o));
    assert!(
        std::fs::read_to_string(d.join("x.svg"))
            .unwrap()
            .starts_with("<svg")
    );
    let _ = std::fs::remove_dir_all(&d);
}

/// A shard with a result that is not a finite number (edited, or damaged) is refused by the
/// merge and by a resume, naming its file, line and column: a run never writes one, and
/// they passed a `NaN` on with exit 0 (userpass12 #5).
#[test]
fn a_merge_or_resume_refuses_a_result_that_is_not_finite() {
    let d = common::tmp("nan-merge");
    let mut files = Vec::new();
    for i in 0..2 {
        let mut s = small(&d);
        s.shard = format!("{i}/2").parse().unwrap();
        let f = d.join(format!("s{i}.csv"));
        s.out = Some(f.clone());
        sweep::run(&s).unwrap();
        files.push(f);
    }
    let good = std::fs::read_to_string(&files[0]).unwrap();
    let head: Vec<&str> = good.lines().next().unwrap().split(',').collect();
    let col = head.iter().position(|c| *c == "t_cabin_final_c").unwrap();
    for bad in ["NaN", "inf", "-inf"] {
        let mut lines: Vec<String> = good.lines().map(String::from).collect();
        let mut f: Vec<String> = lines[2].split(',').map(String::from).collect();
        f[col] = bad.into();
        lines[2] = f.join(",");
        std::fs::write(&files[0], lines.join("\n") + "\n").unwrap();
        let e = shard::merge(&files, &d.join("m.csv")).unwrap_err();
        let at = format!("{}:3: field `t_cabin_final_c` is {bad}", files[0].display());
        assert!(e.contains(&at), "{e}");
        assert!(!d.join("m.csv").exists(), "nothing merged");
        let mut s = small(&d);
        s.shard = "0/2".parse().unwrap();
        s.out = Some(files[0].clone());
        let e = sweep::run(&s).err().unwrap();
        assert!(e.contains(":3: field `t_cabin_final_c`"), "{e}");
    }
    // The file as the run wrote it merges.
    std::fs::write(&files[0], &good).unwrap();
    assert_eq!(shard::merge(&files, &d.join("m.csv")).unwrap().rows, 12);
    let _ = std::fs::remove_dir_all(&d);
}
