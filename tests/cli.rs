//! The real binary: play's outputs, determinism, scripts, cycles listing, and every kind of
//! bad input answered with a clear message (file, line, field) and no panic.

use crate::common::{cabin, fails_with, stderr, tmp};
use std::fs;

const REQUIRED: [&str; 31] = [
    "time_s",
    "speed_mps",
    "distance_m",
    "x_m",
    "y_m",
    "heading_deg",
    "rpm",
    "t_amb_c",
    "t_cabin_c",
    "rh_cabin",
    "w_cabin_kg_kg",
    "co2_ppm",
    "t_vent_c",
    "rh_vent",
    "h_out_w_m2k",
    "fan_kg_s",
    "q_met_w",
    "q_dir_w",
    "q_dif_w",
    "q_ref_w",
    "q_amb_w",
    "q_exh_w",
    "q_eng_w",
    "q_ven_w",
    "q_hvac_w",
    "q_tot_w",
    "q_evap_w",
    "condensate_g_s",
    "p_compressor_w",
    "p_blower_w",
    "p_heater_w",
];

#[test]
fn play_writes_trace_and_summary() {
    let d = tmp("play");
    let o = cabin(
        &d,
        &[
            "play",
            "--cycle",
            "us06",
            "--set",
            "ambient.t_c=35",
            "--out",
            "t.csv",
            "--summary",
            "s.json",
        ],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let table = String::from_utf8_lossy(&o.stdout);
    assert!(
        table.contains("fuel for hvac") && table.contains("L/100 km"),
        "{table}"
    );
    let csv = fs::read_to_string(d.join("t.csv")).unwrap();
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    for c in REQUIRED {
        assert!(header.contains(&c), "missing column {c}");
    }
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
        .collect();
    // 1 Hz over 600 s: rows at 0, 1, …, 600.
    assert_eq!(rows.len(), 601);
    let col = |n: &str| header.iter().position(|h| *h == n).unwrap();
    assert_eq!(rows[600][col("time_s")], 600.0);
    // The distance column ends at the cycle's distance (EPA: 12.89 km).
    assert!((rows[600][col("distance_m")] / 1e3 - 12.89).abs() < 0.01);
    let s: serde_json::Value =
        serde_json::from_str(&fs::read_to_string(d.join("s.json")).unwrap()).unwrap();
    // Each load's column, integrated over the run (trapezoids on the 1 Hz rows), is the energy
    // the summary totals step by step (0.1 s) on its own: the columns carry the loads the
    // model applied, in W. The 1 Hz sampling of US06's transients costs under 0.1 % of the
    // largest load's energy (0.015 % here); a swapped or mis-scaled column costs far more.
    let scale = ["q_amb", "q_ven", "q_hvac", "q_dir"]
        .iter()
        .map(|k| s[format!("{k}_kj")].as_f64().unwrap().abs())
        .fold(0.0, f64::max);
    for k in [
        "q_met", "q_dir", "q_dif", "q_ref", "q_amb", "q_exh", "q_eng", "q_ven", "q_hvac", "q_tot",
    ] {
        let (c, t) = (col(&format!("{k}_w")), col("time_s"));
        let kj: f64 = rows
            .windows(2)
            .map(|w| 0.5 * (w[0][c] + w[1][c]) * (w[1][t] - w[0][t]))
            .sum::<f64>()
            / 1e3;
        let total = s[format!("{k}_kj")].as_f64().unwrap();
        assert!(
            (kj - total).abs() <= 1e-3 * scale,
            "{k}: trace {kj:.1} kJ, summary {total:.1} kJ (scale {scale:.0} kJ)"
        );
    }
    for k in [
        "cycle",
        "duration_s",
        "distance_m",
        "steps",
        "wall_s",
        "t_cabin_final_c",
        "q_met_kj",
        "q_hvac_kj",
        "e_evap_kj",
        "e_compressor_kj",
        "e_blower_kj",
        "e_heater_kj",
        "fuel_hvac_l",
        "fuel_hvac_l_per_100km",
        "residual_energy_j",
        "residual_water_g",
        "residual_co2_g",
    ] {
        assert!(s.get(k).is_some(), "summary lacks {k}");
    }
    assert_eq!(s["steps"], 600);
    assert_eq!(s["cycle"], "us06");
    // US06 at 35 °C with AC on: a few tenths of a litre per 100 km to about 1 (mid-size sedan).
    let l100 = s["fuel_hvac_l_per_100km"].as_f64().unwrap();
    assert!(l100 > 0.2 && l100 < 1.2, "{l100}");
    // The final CSV row and the summary agree.
    let t_final = s["t_cabin_final_c"].as_f64().unwrap();
    assert!((rows[600][col("t_cabin_c")] - t_final).abs() < 1e-3);
    // An EV run reports range instead of fuel.
    let o = cabin(
        &d,
        &[
            "play",
            "--cycle",
            "us06",
            "--set",
            "vehicle.powertrain=ev",
            "--summary",
            "ev.json",
            "-q",
        ],
    );
    assert!(o.status.success());
    let s: serde_json::Value =
        serde_json::from_str(&fs::read_to_string(d.join("ev.json")).unwrap()).unwrap();
    assert!(s.get("fuel_hvac_l").is_none() && s["ev_range_penalty_pct"].as_f64().unwrap() > 0.0);
}

/// A car that never moved has no per-distance figures: L/100 km, the HVAC's share of the
/// traction fuel and the range penalty are absent (they were 0.0, 0.0 and 100 %), the fuel
/// and battery energy themselves are there, and the table says why.
#[test]
fn a_parked_run_has_no_per_distance_figures() {
    let d = tmp("parked-figures");
    for pt in ["ice", "ev"] {
        let o = cabin(
            &d,
            &[
                "play",
                "--cycle",
                "park:600",
                "--set",
                &format!("vehicle.powertrain={pt}"),
                "--set",
                "control.mode=auto",
                "--set",
                "ambient.t_c=35",
                "--summary",
                "s.json",
            ],
        );
        assert!(o.status.success(), "{}", stderr(&o));
        let s: serde_json::Value =
            serde_json::from_str(&fs::read_to_string(d.join("s.json")).unwrap()).unwrap();
        assert_eq!(s["distance_m"], 0.0);
        for k in [
            "fuel_hvac_l_per_100km",
            "fuel_traction_l_per_100km",
            "fuel_hvac_pct",
            "ev_range_penalty_pct",
        ] {
            assert!(s.get(k).is_none(), "{pt}: {k} = {}", s[k]);
        }
        let table = String::from_utf8_lossy(&o.stdout);
        assert!(table.contains("(no distance driven"), "{table}");
        match pt {
            "ice" => assert!(s["fuel_hvac_l"].as_f64().unwrap() > 0.0),
            _ => assert!(s["ev_hvac_kwh"].as_f64().unwrap() > 0.0),
        }
    }
}

/// An EV has no engine and no gearbox: its trace's `rpm` and `gear` are 0 (they showed an
/// idling 800 rpm and gears 1–6); an engine's turn with the speed.
#[test]
fn an_ev_shows_no_engine_speed_and_no_gear() {
    let d = tmp("ev-rpm");
    for pt in ["ev", "ice"] {
        let o = cabin(
            &d,
            &[
                "play",
                "--cycle",
                "lap",
                "--set",
                &format!("vehicle.powertrain={pt}"),
                "--out",
                "t.csv",
                "-q",
            ],
        );
        assert!(o.status.success(), "{}", stderr(&o));
        let c = crate::common::trace_columns(&fs::read_to_string(d.join("t.csv")).unwrap());
        let rows = c["rpm"].iter().zip(&c["gear"]).zip(&c["speed_mps"]);
        let moving: Vec<_> = rows.clone().filter(|(_, v)| **v > 5.0).collect();
        if pt == "ev" {
            assert!(
                rows.clone()
                    .all(|((rpm, gear), _)| *rpm == 0.0 && *gear == 0.0)
            );
        } else {
            assert!(moving.len() > 10);
            assert!(
                moving
                    .iter()
                    .all(|((rpm, gear), _)| **rpm > 700.0 && **gear >= 1.0)
            );
        }
    }
}

#[test]
fn same_inputs_same_bytes() {
    let d = tmp("det");
    for n in ["a", "b"] {
        let o = cabin(
            &d,
            &[
                "play",
                "--cycle",
                "lap",
                "--set",
                "control.mode=auto",
                "--out",
                &format!("{n}.csv"),
                "--summary",
                &format!("{n}.json"),
                "--rate",
                "10",
                "--set",
                "sim.dt_s=0.1",
                "-q",
            ],
        );
        assert!(o.status.success());
    }
    assert_eq!(
        fs::read(d.join("a.csv")).unwrap(),
        fs::read(d.join("b.csv")).unwrap()
    );
    let strip = |n: &str| {
        let mut v: serde_json::Value =
            serde_json::from_str(&fs::read_to_string(d.join(n)).unwrap()).unwrap();
        v.as_object_mut().unwrap().remove("wall_s");
        v
    };
    assert_eq!(strip("a.json"), strip("b.json"));
}

#[test]
fn scripts_change_settings_at_their_times() {
    let d = tmp("script");
    fs::write(
        d.join("s.toml"),
        "[[at]]\ntime_s = 20\nhvac.recirc = true\n\n[[at]]\ntime_s = 50\nhvac.fan_kg_s = 0.1\n",
    )
    .unwrap();
    let o = cabin(
        &d,
        &[
            "play", "--cycle", "lap", "--script", "s.toml", "--out", "t.csv", "-q",
        ],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let csv = fs::read_to_string(d.join("t.csv")).unwrap();
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
        .collect();
    let (fan, rec) = (
        header.iter().position(|h| *h == "fan_kg_s").unwrap(),
        header.iter().position(|h| *h == "recirc_frac").unwrap(),
    );
    assert_eq!(rows[19][rec], 0.0);
    assert!(rows[25][rec] > 0.85);
    assert!((rows[49][fan] - 0.06).abs() < 1e-9);
    assert!((rows[60][fan] - 0.1).abs() < 1e-4);
    // A bad script stops before the run and names its line.
    fs::write(d.join("bad.toml"), "[[at]]\ntime_s = 20\nhvac.heat = 4\n").unwrap();
    let o = cabin(
        &d,
        &[
            "play", "--cycle", "lap", "--script", "bad.toml", "--out", "x.csv",
        ],
    );
    fails_with(&o, &["bad.toml", "line 3", "hvac.heat = 4"]);
    fs::write(
        d.join("bad2.toml"),
        "[[at]]\ntime_s = 20\ncabin.volume_m3 = 4\n",
    )
    .unwrap();
    fails_with(
        &cabin(&d, &["play", "--script", "bad2.toml"]),
        &["bad2.toml", "line 3", "cannot change"],
    );
}

/// A script from a pipe is read once: `play` consults the script for the replay plan and
/// again for the run, and the second read of `/dev/stdin` found it empty, so the run went
/// on without its changes and exited 0. Turning the AC off at 10 s must cost the compressor
/// the same as the same script from a file, and well below the AC left on.
#[test]
fn a_script_from_a_pipe_is_applied() {
    use std::io::Write;
    let d = tmp("script-pipe");
    let text = "[[at]]\ntime_s = 10\nhvac.ac = false\n";
    fs::write(d.join("s.toml"), text).unwrap();
    let compressor_kj = |o: &std::process::Output, json: &str| {
        assert!(o.status.success(), "{}", stderr(o));
        let v: serde_json::Value =
            serde_json::from_str(&fs::read_to_string(d.join(json)).unwrap()).unwrap();
        v["e_compressor_kj"].as_f64().unwrap()
    };
    let play = ["play", "--cycle", "lap", "-q", "--summary"];
    let on = compressor_kj(&cabin(&d, &[&play[..], &["on.json"]].concat()), "on.json");
    let file = compressor_kj(
        &cabin(&d, &[&play[..], &["f.json", "--script", "s.toml"]].concat()),
        "f.json",
    );
    let mut child = crate::common::command(
        &d,
        &[&play[..], &["p.json", "--script", "/dev/stdin"]].concat(),
    )
    .stdin(std::process::Stdio::piped())
    .stdout(std::process::Stdio::piped())
    .stderr(std::process::Stdio::piped())
    .spawn()
    .unwrap();
    child
        .stdin
        .take()
        .unwrap()
        .write_all(text.as_bytes())
        .unwrap();
    let piped = compressor_kj(&child.wait_with_output().unwrap(), "p.json");
    assert!(
        file < 0.5 * on,
        "AC off at 10 s: {file} kJ against {on} kJ on"
    );
    assert_eq!(piped, file, "the piped script's run against the file's");
}

#[test]
fn cycles_lists_shipped_and_user_cycles() {
    let d = tmp("cycles");
    fs::create_dir_all(d.join("cycles")).unwrap();
    // A user drops an EPA-format schedule (seconds, mph) into cycles/ (LA92 is not shipped).
    let mut sc = String::from(
        "EPA LA92 Driving Schedule (test excerpt)\nTest Time, secs\tTarget Speed, mph\n",
    );
    for i in 0..=100 {
        let mph = if i < 50 {
            i as f64 * 0.5
        } else {
            (100 - i) as f64 * 0.5
        };
        sc.push_str(&format!("{i}\t{mph:.1}\n"));
    }
    fs::write(d.join("cycles/la92.txt"), sc).unwrap();
    let o = cabin(&d, &["cycles", "--json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let arr = v.as_array().unwrap();
    let names: Vec<&str> = arr.iter().map(|c| c["name"].as_str().unwrap()).collect();
    for n in [
        "udds",
        "ftp75",
        "us06",
        "hwfet",
        "wltc3b",
        "artemis_urban",
        "nedc",
        "lap",
        "sc03",
        "la92",
    ] {
        assert!(names.contains(&n), "{n} not listed: {names:?}");
    }
    for c in arr {
        for k in [
            "duration_s",
            "distance_m",
            "max_speed_mps",
            "mean_speed_mps",
        ] {
            assert!(c[k].as_f64().unwrap() > 0.0, "{k} of {}", c["name"]);
        }
    }
    let sc = arr.iter().find(|c| c["name"] == "la92").unwrap();
    assert_eq!(sc["duration_s"], 100.0);
    assert!((sc["max_speed_mps"].as_f64().unwrap() - 25.0 * 0.44704).abs() < 1e-9);
    let table = cabin(&d, &["cycles"]);
    assert!(String::from_utf8_lossy(&table.stdout).contains("wltc3b"));
    let o = cabin(
        &d,
        &["play", "--cycle", "la92", "-q", "--summary", "s.json"],
    );
    assert!(o.status.success(), "{}", stderr(&o));
}

#[test]
fn bad_cycle_input_is_reported_not_panicked() {
    let d = tmp("badcycle");
    let cases: [(&str, &str, &[&str]); 8] = [
        (
            "dup.csv",
            "time_s,speed_mps\n0,0\n1,2\n1,3\n",
            &["dup.csv", "line 4", "time_s", "duplicate"],
        ),
        (
            "back.csv",
            "time_s,speed_mps\n0,0\n2,2\n1,3\n",
            &["back.csv", "line 4", "backwards"],
        ),
        (
            "neg.csv",
            "time_s,speed_mps\n0,0\n1,-2\n",
            &["neg.csv", "line 3", "speed_mps", "negative"],
        ),
        (
            "nan.csv",
            "time_s,speed_mps\n0,0\n1,nan\n",
            &["nan.csv", "line 3", "finite"],
        ),
        (
            "cols.csv",
            "time_s,grade\n0,0\n1,0\n",
            &["cols.csv", "line 1", "no speed column"],
        ),
        (
            "unit.csv",
            "time_s,speed [knots]\n0,0\n1,1\n",
            &["unit.csv", "line 1", "unknown unit `knots`"],
        ),
        ("empty.csv", "", &["empty.csv", "empty file"]),
        (
            "short.csv",
            "time_s,speed_mps\n0,0\n1\n",
            &["short.csv", "line 3", "missing field"],
        ),
    ];
    for (name, text, parts) in cases {
        fs::write(d.join(name), text).unwrap();
        fails_with(&cabin(&d, &["play", "--cycle", name]), parts);
    }
    // BOM and CRLF are read.
    fs::write(
        d.join("bom.csv"),
        "\u{feff}time_s,speed_kmh\r\n0,0\r\n10,36\r\n20,0\r\n",
    )
    .unwrap();
    let o = cabin(
        &d,
        &["play", "--cycle", "bom.csv", "-q", "--summary", "b.json"],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let s: serde_json::Value =
        serde_json::from_str(&fs::read_to_string(d.join("b.json")).unwrap()).unwrap();
    assert!((s["distance_m"].as_f64().unwrap() - 100.0).abs() < 1e-9);
    fails_with(
        &cabin(&d, &["play", "--cycle", "nosuch"]),
        &["unknown cycle `nosuch`", "udds"],
    );
    fails_with(
        &cabin(&d, &["play", "--cycle", "./missing.csv"]),
        &["missing.csv"],
    );
}

#[test]
fn ten_million_rows_get_a_clear_error() {
    let d = tmp("huge");
    let p = d.join("huge.csv");
    {
        use std::io::Write;
        let mut f = std::io::BufWriter::new(fs::File::create(&p).unwrap());
        f.write_all(b"time_s,speed_mps\n").unwrap();
        let mut b = itoa::Buffer::new();
        for i in 0..10_000_000u32 {
            f.write_all(b.format(i).as_bytes()).unwrap();
            f.write_all(b",1\n").unwrap();
        }
    }
    fails_with(
        &cabin(&d, &["play", "--cycle", "huge.csv"]),
        &["huge.csv", "line 2000002", "too many rows"],
    );
    let _ = fs::remove_file(&p);
}

/// An input far larger than any real one is refused by its size, before it is read: a
/// config, a script, a cycle, a track given as the cycle and a track named in the config.
/// The files are sparse (their length set, nothing written), so the test costs no disk.
#[test]
fn huge_inputs_are_refused_by_their_size() {
    let d = tmp("huge-inputs");
    let sparse = |name: &str, bytes: u64| {
        fs::File::create(d.join(name))
            .unwrap()
            .set_len(bytes)
            .unwrap();
    };
    sparse("big.toml", 5 << 20);
    sparse("big_script.toml", 65 << 20);
    sparse("big.csv", 129 << 20);
    sparse("big_track.toml", 129 << 20);
    fs::write(
        d.join("uses_track.toml"),
        "[route]\nkind = \"track\"\ntrack = \"big_track.toml\"\n",
    )
    .unwrap();
    for (args, want) in [
        (&["play", "--config", "big.toml"][..], "big.toml: 5 MB"),
        (
            &["play", "--script", "big_script.toml"],
            "big_script.toml: 65 MB",
        ),
        (&["play", "--cycle", "big.csv"], "big.csv: 129 MB"),
        (
            &["play", "--cycle", "big_track.toml"],
            "big_track.toml: 129 MB",
        ),
        (
            &["play", "--cycle", "udds", "--config", "uses_track.toml"],
            "route.track: big_track.toml: 129 MB",
        ),
    ] {
        fails_with(&cabin(&d, args), &[want, "is larger than the"]);
    }
}

#[test]
fn bad_config_is_reported_with_file_line_and_key() {
    let d = tmp("badcfg");
    fs::write(d.join("c.toml"), "[hvac]\nfan_kg_s = 0.1\nfan_kgs = 0.2\n").unwrap();
    fails_with(
        &cabin(&d, &["play", "--config", "c.toml"]),
        &["c.toml", "line 3", "hvac.fan_kgs", "fan_kg_s"],
    );
    fs::write(d.join("r.toml"), "[ambient]\nrh = 1.5\n").unwrap();
    fails_with(
        &cabin(&d, &["play", "--config", "r.toml"]),
        &["r.toml", "line 2", "ambient.rh = 1.5"],
    );
    fails_with(
        &cabin(&d, &["play", "--set", "control.mode=turbo"]),
        &["control.mode", "turbo"],
    );
    fails_with(
        &cabin(&d, &["play", "--set", "sim.dt_s=0"]),
        &["sim.dt_s = 0"],
    );
    fails_with(&cabin(&d, &["play", "--rate", "0"]), &["--rate"]);
    // A key given twice is named, with the file and the line of the second.
    fs::write(
        d.join("dup.toml"),
        "[hvac]\nac = true\nfan_kg_s = 0.1\nac = false\n",
    )
    .unwrap();
    fails_with(
        &cabin(&d, &["play", "--config", "dup.toml"]),
        &["dup.toml: line 4", "duplicate key `hvac.ac`"],
    );
    fails_with(
        &cabin(&d, &["play", "--config", "nope.toml"]),
        &["nope.toml"],
    );
}

#[test]
fn the_workbench_without_a_terminal_points_to_play() {
    let d = tmp("notty");
    let o = cabin(&d, &["tui"]);
    fails_with(&o, &["needs a terminal", "cabin play"]);
    let o = cabin(&d, &[]);
    fails_with(&o, &["needs a terminal", "cabin play"]);
}

#[test]
fn duplicate_key_bindings_are_rejected() {
    let d = tmp("keys");
    fs::write(d.join("k.toml"), "[tui.keys]\npause = [\"a\"]\n").unwrap();
    fails_with(
        &cabin(&d, &["tui", "--config", "k.toml"]),
        &["`a`", "pause", "toggle_ac"],
    );
    fs::write(d.join("u.toml"), "[tui.keys]\nwarp = [\"x\"]\n").unwrap();
    fails_with(
        &cabin(&d, &["tui", "--config", "u.toml"]),
        &["tui.keys.warp", "no such action"],
    );
}

/// `--climate NAME` on play and compare is its preset's keys given as `--set`s (written out
/// here from config.rs's `minneapolis_january`), after the config files and under the
/// user's own `--set`s; an unknown name is refused with the nearest preset and the list.
#[test]
fn climate_presets_on_play_and_compare() {
    let d = tmp("climate");
    let preset = [
        "ambient.t_c=-15.0",
        "ambient.rh=0.7",
        "sun.latitude_deg=44.88",
        "sun.longitude_deg=-93.22",
        "sun.utc_offset_h=-6.0",
        "sun.day_of_year=15",
        "sun.clock_time_h=8.5",
        "sun.tau_b=0.334",
        "sun.tau_d=2.455",
    ];
    let mut by_hand = vec!["play", "--cycle", "lap", "-q", "--out", "hand.csv"];
    for s in &preset {
        by_hand.extend(["--set", s]);
    }
    by_hand.extend(["--set", "hvac.heat=0.5"]);
    let o = cabin(&d, &by_hand);
    assert!(o.status.success(), "{}", stderr(&o));
    // A config file under the preset: its ambient.t_c is the preset's to override.
    fs::write(d.join("c.toml"), "[ambient]\nt_c = 30.0\n").unwrap();
    let o = cabin(
        &d,
        &[
            "play",
            "--cycle",
            "lap",
            "-q",
            "--config",
            "c.toml",
            "--climate",
            "minneapolis_january",
            "--set",
            "hvac.heat=0.5",
            "--out",
            "named.csv",
        ],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let hand = fs::read(d.join("hand.csv")).unwrap();
    assert!(hand == fs::read(d.join("named.csv")).unwrap());
    // A --set wins over the preset.
    let o = cabin(
        &d,
        &[
            "play",
            "--cycle",
            "lap",
            "--climate",
            "minneapolis_january",
            "--set",
            "ambient.t_c=-20",
            "-q",
            "--summary",
            "s.json",
        ],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let s: serde_json::Value =
        serde_json::from_str(&fs::read_to_string(d.join("s.json")).unwrap()).unwrap();
    assert_eq!(s["t_amb_c"], -20.0);
    // compare: every variant under the preset.
    let o = cabin(
        &d,
        &[
            "compare",
            "--cycle",
            "lap",
            "--climate",
            "minneapolis_january",
            "--a",
            "hvac.heat=0.5",
            "--b",
            "hvac.heat=1",
            "--out",
            "cmp",
        ],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let a = fs::read(d.join("cmp/A.csv")).unwrap();
    assert!(a == hand, "variant A is not the preset's run");
    let o = cabin(&d, &["play", "--climate", "minneapolis_januar", "-q"]);
    fails_with(
        &o,
        &[
            "--climate minneapolis_januar: unknown climate; did you mean `minneapolis_january`?",
            "phoenix_july",
        ],
    );
}

/// A typo in a script key is named as one, with the key meant (issue 24: it said "cannot
/// change during a run").
#[test]
fn a_script_key_typo_names_the_key_meant() {
    let d = tmp("script-typo");
    fs::write(d.join("s.toml"), "[[at]]\ntime_s = 5\nhvac.recric = true\n").unwrap();
    let o = cabin(&d, &["play", "--script", "s.toml", "-q"]);
    fails_with(
        &o,
        &["s.toml: line 3: unknown key `hvac.recric`; did you mean `hvac.recirc`?"],
    );
}

/// A key of a user's `[climates.NAME]` that cannot be set used to be reported as a `--set`
/// the user never typed (`--set ambient.t_c=100: ...`), in play, compare and sweep alike; the
/// message now names the preset, its file and line.
#[test]
fn a_bad_climate_preset_key_is_named_by_its_file_and_line() {
    let d = crate::common::tmp("climateorigin");
    std::fs::write(
        d.join("mine.toml"),
        "[climates.mine]\nambient.rh = 0.3\nambient.t_c = 100\n",
    )
    .unwrap();
    std::fs::write(d.join("typo.toml"), "[climates.mine]\nambient.tc = 30\n").unwrap();
    let base = ["--cycle", "lap", "--climate", "mine", "-q"];
    for (file, what) in [
        ("mine.toml", "ambient.t_c = 100 is out of range"),
        ("typo.toml", "unknown key `ambient.tc`"),
    ] {
        let line = if file == "mine.toml" { 3 } else { 2 };
        let at = format!("[climates.mine] in {file}: line {line}");
        for cmd in [
            vec!["play"],
            vec!["sweep"],
            vec!["compare", "--a", "", "--b", "ambient.rh=0.5"],
        ] {
            let mut args = cmd.clone();
            args.extend(["--config", file]);
            args.extend(base.iter().filter(|a| cmd[0] != "compare" || **a != "-q"));
            let o = crate::common::cabin(&d, &args);
            crate::common::fails_with(&o, &[&at, what]);
            assert!(!crate::common::stderr(&o).contains("--set"), "{args:?}");
        }
    }
    // A --set over the preset's key wins, as before.
    let o = crate::common::cabin(
        &d,
        &[
            "play",
            "--config",
            "mine.toml",
            "--set",
            "ambient.t_c=30",
            "--cycle",
            "lap",
            "--climate",
            "mine",
            "-q",
        ],
    );
    assert!(o.status.success(), "{}", crate::common::stderr(&o));
    let _ = std::fs::remove_dir_all(&d);
}

/// `--start` picks where a weather file's year begins; without a file it changed nothing and
/// ran with exit 0 (the same answer for any date). play, compare and the workbench now say
/// so, as sweep does; with a weather file it runs.
#[test]
fn a_start_without_a_weather_file_is_refused() {
    let d = tmp("start-no-weather");
    for args in [
        &["play", "--cycle", "lap", "--start", "01-15T08:00", "-q"][..],
        &[
            "play",
            "--cycle",
            "lap",
            "--set",
            "weather.start=\"01-15T08:00\"",
            "-q",
        ][..],
        &[
            "compare",
            "--cycle",
            "lap",
            "--start",
            "01-15T08:00",
            "--a",
            "hvac.ac=true",
            "--b",
            "hvac.ac=false",
        ][..],
    ] {
        let o = cabin(&d, args);
        fails_with(&o, &["--start (weather.start) needs a weather file"]);
    }
    let epw = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("cycles/weather/USA_IL_Chicago-OHare.Intl.AP.725300_TMY3.epw");
    let o = cabin(
        &d,
        &[
            "play",
            "--cycle",
            "lap",
            "--weather",
            epw.to_str().unwrap(),
            "--start",
            "01-15T08:00",
            "-q",
        ],
    );
    assert!(o.status.success(), "{}", stderr(&o));
}

/// The summary's maximum cabin air is at least its final value and every row of the trace:
/// it was taken at each step's start only, so a cabin still warming at the end (a parked
/// car, an EV heating from −40 °C) had a maximum below its final value.
#[test]
fn the_maximum_air_includes_the_run_end() {
    let d = tmp("max-final");
    for (i, sets) in [
        &["--cycle", "park:600"][..],
        &[
            "--cycle",
            "udds",
            "--set",
            "ambient.t_c=-40",
            "--set",
            "control.mode=auto",
            "--set",
            "vehicle.powertrain=ev",
        ][..],
    ]
    .iter()
    .enumerate()
    {
        let (csv, json) = (format!("t{i}.csv"), format!("s{i}.json"));
        let args = [&["play", "-q", "--out", &csv, "--summary", &json][..], sets].concat();
        let o = cabin(&d, &args);
        assert!(o.status.success(), "{}", stderr(&o));
        let s: serde_json::Value =
            serde_json::from_str(&fs::read_to_string(d.join(&json)).unwrap()).unwrap();
        let (max, fin) = (
            s["t_cabin_max_c"].as_f64().unwrap(),
            s["t_cabin_final_c"].as_f64().unwrap(),
        );
        assert!(max >= fin, "{sets:?}: max {max} below the final {fin}");
        let trace = fs::read_to_string(d.join(&csv)).unwrap();
        let col = trace
            .lines()
            .next()
            .unwrap()
            .split(',')
            .position(|h| h == "t_cabin_c")
            .unwrap();
        for row in trace.lines().skip(1) {
            let t: f64 = row.split(',').nth(col).unwrap().parse().unwrap();
            // The trace carries four decimals.
            assert!(
                t <= max + 5e-5,
                "{sets:?}: a row at {t} above the max {max}"
            );
        }
    }
}

/// Two inputs a user types by habit, answered in words: `--out -` (a file named `-` was
/// written) and a directory given as the cycle ("no file" for a path that exists).
#[test]
fn a_dash_output_and_a_directory_cycle_are_named_as_such() {
    let d = tmp("dash-dir");
    let o = cabin(&d, &["play", "--cycle", "lap", "-q", "--out", "-"]);
    fails_with(&o, &["--out -", "not standard output"]);
    assert!(!d.join("-").exists());
    fs::create_dir_all(d.join("trips")).unwrap();
    let o = cabin(&d, &["play", "--cycle", "trips", "-q"]);
    assert!(!o.status.success());
    let o = cabin(&d, &["play", "--cycle", "./trips", "-q"]);
    fails_with(&o, &["./trips", "is a directory, not a cycle file"]);
}

/// `--repeat` joins passes only where one ends as the next starts: a cycle that ends moving
/// dropped to 0 between two samples, and an open route jumped back to its start.
#[test]
fn repeat_refuses_a_cycle_that_does_not_end_as_it_starts() {
    let d = tmp("repeat-open");
    fs::write(d.join("moving.csv"), "time_s,speed_mps\n0,0\n10,10\n").unwrap();
    let o = cabin(
        &d,
        &["play", "--cycle", "moving.csv", "--repeat", "2", "-q"],
    );
    fails_with(&o, &["--repeat 2", "ends at 10.00 m/s", "starts at 0.00"]);
    assert!(
        cabin(&d, &["play", "--cycle", "moving.csv", "-q"])
            .status
            .success()
    );
    fs::write(
        d.join("open.csv"),
        "time_s,speed_mps,x_m,y_m\n0,0,0,0\n10,10,50,0\n20,0,100,0\n",
    )
    .unwrap();
    let o = cabin(&d, &["play", "--cycle", "open.csv", "--repeat", "2", "-q"]);
    fails_with(&o, &["--repeat 2", "ends 100 m from where it starts"]);
    assert!(
        cabin(&d, &["play", "--cycle", "udds", "--repeat", "2", "-q"])
            .status
            .success()
    );
}

/// A script is read when a run is planned, not once per process: the Python module and
/// other library callers run again in the same process after the file changed.
#[test]
fn a_script_changed_between_two_runs_in_one_process_is_read_again() {
    let d = tmp("script-again");
    let script = d.join("s.toml");
    let run = |text: &str| {
        fs::write(&script, text).unwrap();
        let opts = cabin::run::RunOptions {
            cycle: "lap".into(),
            script: Some(script.clone()),
            cycles_dir: "cycles".into(),
            ..Default::default()
        };
        let stop = std::sync::atomic::AtomicBool::new(false);
        cabin::play::run(&opts, &stop)
            .unwrap()
            .summary
            .e_compressor_kj
    };
    let on = run("[[at]]\ntime_s = 10\nhvac.fan_kg_s = 0.07\n");
    let off = run("[[at]]\ntime_s = 10\nhvac.ac = false\n");
    assert!(
        off < 0.5 * on,
        "the second script's AC off: {off} kJ against {on} kJ"
    );
}

/// An EV down a long grade gives the battery energy back while it drives: the range penalty
/// is absent, and the table says why instead of "no distance driven" (userpass5 #7: 26.67 km
/// at -5 % said so).
#[test]
fn a_downhill_ev_says_why_it_has_no_range_penalty() {
    let d = tmp("downhill-ev");
    let mut csv = String::from("time_s,speed_mps,grade\n");
    for t in 0..=600 {
        let v = (t as f64).min(22.0);
        csv.push_str(&format!("{t},{v},-0.05\n"));
    }
    fs::write(d.join("down.csv"), csv).unwrap();
    let o = cabin(
        &d,
        &[
            "play",
            "--cycle",
            "down.csv",
            "--set",
            "vehicle.powertrain=ev",
            "--summary",
            "s.json",
        ],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let s: serde_json::Value =
        serde_json::from_str(&fs::read_to_string(d.join("s.json")).unwrap()).unwrap();
    assert!(
        s["distance_m"].as_f64().unwrap() > 12_000.0,
        "{}",
        s["distance_m"]
    );
    assert!(
        s["ev_drive_kwh"].as_f64().unwrap() < 0.0,
        "{}",
        s["ev_drive_kwh"]
    );
    assert!(s.get("ev_range_penalty_pct").is_none());
    let table = String::from_utf8_lossy(&o.stdout);
    assert!(
        table.contains("driving gave the battery energy back"),
        "{table}"
    );
    assert!(!table.contains("no distance driven"), "{table}");
}

/// A sample's grade is the road's at that instant, linear to the next as the speed is: a
/// climb that starts at 0 and is 0.1 from the next second on, at 20 m/s for 20 s, rises
/// `20 (∫₀¹ sin(atan 0.1t) dt + 19 sin(atan 0.1))` = 38.81 m, against 39.80 m at 0.1
/// throughout (a held first grade would give 19/20 of it: userpass6 #2). An EV with a
/// lossless drivetrain and full regeneration pays m g Δz for it, so the two climbs' drive
/// energies over the flat run's are in the ratio of their rises.
#[test]
fn the_grade_is_linear_between_samples() {
    let d = tmp("grade-linear");
    let write = |name: &str, grade: &dyn Fn(u32) -> f64| {
        let mut csv = String::from("time_s,speed_mps,grade\n");
        for t in 0..=20 {
            csv.push_str(&format!("{t},20,{}\n", grade(t)));
        }
        fs::write(d.join(name), csv).unwrap();
    };
    write("flat.csv", &|_| 0.0);
    write("step.csv", &|t| if t == 0 { 0.0 } else { 0.1 });
    write("const.csv", &|_| 0.1);
    let drive_kwh = |name: &str, dt: &str| {
        let o = cabin(
            &d,
            &[
                "play",
                "--cycle",
                name,
                "--set",
                dt,
                "--set",
                "vehicle.powertrain=ev",
                "--set",
                "vehicle.drivetrain_eff=1",
                "--set",
                "vehicle.regen_eff=1",
                "--set",
                "vehicle.ev_aux_w=0",
                "--set",
                "control.mode=off",
                "--summary",
                "s.json",
            ],
        );
        assert!(o.status.success(), "{}", stderr(&o));
        let s: serde_json::Value =
            serde_json::from_str(&fs::read_to_string(d.join("s.json")).unwrap()).unwrap();
        s["ev_drive_kwh"].as_f64().unwrap()
    };
    // Steps of the samples' second, and of 0.3 s (the grade then sampled inside a segment).
    for dt in ["sim.dt_s=1", "sim.dt_s=0.3"] {
        let flat = drive_kwh("flat.csv", dt);
        let ratio = (drive_kwh("step.csv", dt) - flat) / (drive_kwh("const.csv", dt) - flat);
        check_ratio(ratio, dt);
    }
}

fn check_ratio(ratio: f64, dt: &str) {
    // ∫₀¹ sin(atan 0.1t) dt = ∫₀¹ 0.1t/√(1 + 0.01t²) dt = 10 (√1.01 − 1), by hand.
    let f = |t: f64| (0.1 * t).atan().sin();
    let first_second = 10.0 * (1.01f64.sqrt() - 1.0);
    let expected = (first_second + 19.0 * f(1.0)) / (20.0 * f(1.0));
    assert!(
        (ratio - expected).abs() < 2e-3,
        "{dt}: climb ratio {ratio}, expected {expected} (a held grade: 0.95)"
    );
}

/// `cabin cycles` lists a GPX route's elevation gain and loss (docs/routes.md): the reference
/// straight climb rises 100 m (gpxpy's figures), a drive cycle has none.
#[test]
fn cabin_cycles_lists_a_routes_elevation() {
    let d = tmp("cycles-elevation");
    fs::create_dir_all(d.join("cycles")).unwrap();
    let src =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/reference/gpx_climb.gpx");
    fs::copy(src, d.join("cycles/climb.gpx")).unwrap();
    let o = cabin(&d, &["cycles", "--json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let list: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let by = |name: &str| {
        list.as_array()
            .unwrap()
            .iter()
            .find(|c| c["name"] == name)
            .unwrap_or_else(|| panic!("no {name}"))
            .clone()
    };
    let climb = by("climb");
    assert!((climb["elevation_gain_m"].as_f64().unwrap() - 100.0).abs() < 1e-9);
    assert_eq!(climb["elevation_loss_m"].as_f64(), Some(0.0));
    assert!(by("udds")["elevation_gain_m"].is_null());
    let o = cabin(&d, &["cycles"]);
    let table = String::from_utf8_lossy(&o.stdout);
    let line = table.lines().find(|l| l.starts_with("climb ")).unwrap();
    assert!(line.ends_with("(elevation +100 m, -0 m)"), "{line}");
}

/// A negative number given to a numeric flag is that flag's value, answered by its own
/// check, not clap's "unexpected argument '-5'" (userpass15 #7).
#[test]
fn negative_flag_values_get_the_flag_s_message() {
    let d = tmp("negative-flags");
    let run = |args: &[&str], parts: &[&str]| fails_with(&cabin(&d, args), parts);
    run(
        &["compare", "--cycle", "lap", "--at", "-5"],
        &["--at -5: times are seconds"],
    );
    run(
        &["play", "--cycle", "lap", "--pace", "-1", "-q"],
        &["--pace -1 must be"],
    );
    run(
        &["play", "--cycle", "lap", "--rate", "-2", "-q"],
        &["--rate -2 must be a positive"],
    );
    for args in [
        &["play", "--cycle", "lap", "--repeat", "-1", "-q"][..],
        &["sweep", "--cycle", "lap", "--jobs", "-2", "-q"],
    ] {
        run(args, &["is negative: give a whole number of at least 1"]);
    }
    // A flag's own value still may not be another flag.
    run(&["play", "--cycle", "lap", "--rate", "-q"], &["--rate"]);
}

/// A user's `cycles/udds.csv` that is not the shipped text is never read (the name runs the
/// shipped cycle): `cabin cycles` and `play --cycle udds` say so; the shipped file itself, as
/// a checkout has it, is not warned of (userpass15 #5).
#[test]
fn a_file_named_as_a_shipped_cycle_is_said_to_be_unused() {
    let d = tmp("shadowed");
    let root = env!("CARGO_MANIFEST_DIR");
    fs::create_dir_all(d.join("cycles")).unwrap();
    fs::copy(format!("{root}/cycles/udds.csv"), d.join("cycles/udds.csv")).unwrap();
    let quiet = cabin(&d, &["cycles"]);
    assert!(quiet.status.success());
    assert!(!stderr(&quiet).contains("not used"), "{}", stderr(&quiet));
    fs::copy(format!("{root}/cycles/sc03.csv"), d.join("cycles/udds.csv")).unwrap();
    let listed = cabin(&d, &["cycles"]);
    assert!(
        stderr(&listed).contains("cycles/udds.csv: not used: `udds` names the shipped cycle"),
        "{}",
        stderr(&listed)
    );
    let o = cabin(
        &d,
        &["play", "--cycle", "udds", "-q", "--summary", "s.json"],
    );
    assert!(o.status.success());
    assert!(
        stderr(&o).contains("--cycle udds runs the shipped cycle"),
        "{}",
        stderr(&o)
    );
    let s: serde_json::Value =
        serde_json::from_str(&fs::read_to_string(d.join("s.json")).unwrap()).unwrap();
    assert_eq!(s["duration_s"], 1369.0);
}
