//! `cabin compare`: its table is the difference of the individual runs, its figures exist for
//! every variant, and bad variant keys are named.

use cabin::report::compare::{self, CompareOptions, Variant};
use std::path::PathBuf;

fn opts(out: Option<PathBuf>) -> CompareOptions {
    CompareOptions {
        cycle: "us06".into(),
        sets: vec!["ambient.t_c=35".into()],
        variants: vec![
            Variant::parse("A", "convection.model=constant").unwrap(),
            Variant::parse("B", "convection.model=flat_plate,hvac.recirc=true").unwrap(),
            Variant::parse_named("ev:vehicle.powertrain=ev").unwrap(),
        ],
        out,
        cycles_dir: PathBuf::from("cycles"),
        ..Default::default()
    }
}

fn row<'a>(res: &'a compare::CompareResult, metric: &str) -> &'a [f64] {
    &res.rows
        .iter()
        .find(|r| r.metric == metric)
        .unwrap_or_else(|| panic!("no row {metric}"))
        .values
}

/// A number field of a summary file as written (Rust's reader is exact to the last digit).
fn field(json: &str, key: &str) -> Option<f64> {
    let at = json.find(&format!("\"{key}\": "))? + key.len() + 4;
    let text = json[at..].split([',', '\n']).next()?;
    text.trim().parse().ok()
}

/// Each variant's column is what a user gets from `cabin play` typed with the common and the
/// variant's settings: the real binary, its summary file read back. A variant run with
/// another's settings, without the common `--set`s, or a row taken from the wrong summary
/// field fails here.
#[test]
fn table_equals_the_play_a_user_types() {
    let res = compare::run(&opts(None)).unwrap();
    let d = crate::common::tmp("table_equals_play");
    let root = std::env::current_dir().unwrap();
    for (i, sets) in [
        vec!["ambient.t_c=35", "convection.model=constant"],
        vec![
            "ambient.t_c=35",
            "convection.model=flat_plate",
            "hvac.recirc=true",
        ],
        vec!["ambient.t_c=35", "vehicle.powertrain=ev"],
    ]
    .iter()
    .enumerate()
    {
        let file = d.join(format!("{i}.json"));
        let mut args = vec!["play", "-q", "--cycle", "us06", "--summary"];
        let name = file.display().to_string();
        args.push(&name);
        for set in sets {
            args.extend(["--set", set]);
        }
        let out = crate::common::cabin(&root, &args);
        assert!(out.status.success(), "{}", crate::common::stderr(&out));
        let s = std::fs::read_to_string(&file).unwrap();
        let f = |k: &str| field(&s, k).unwrap_or_else(|| panic!("{k} in {s}"));
        assert_eq!(row(&res, "AC compressor, kJ")[i], f("e_compressor_kj"));
        assert_eq!(row(&res, "cabin T final, °C")[i], f("t_cabin_final_c"));
        assert_eq!(row(&res, "evaporator, kJ")[i], f("e_evap_kj"));
        // A load's mean is play's energy over the duration (userpass7 #3: the rows' plain
        // mean, a short last step weighed as a whole one, was 0.5-1.3 % off on the lap).
        for l in cabin::physics::load::Load::NINE {
            let (label, key) = (l.info().label, l.info().key);
            let want = 1000.0 * f(&format!("{key}_kj")) / f("duration_s");
            let got = row(&res, &format!("{label} mean, W"))[i];
            assert!(
                (got - want).abs() <= 1e-9 * want.abs().max(1.0),
                "{label}: {got} against {want}"
            );
        }
        let fuel = row(&res, "HVAC fuel, L/100 km")[i];
        match field(&s, "fuel_hvac_l_per_100km") {
            Some(x) => assert_eq!(fuel, x),
            // No fuel (an EV): the summary has none and the table shows none.
            None => assert!(fuel.is_nan()),
        }
    }
    let _ = std::fs::remove_dir_all(&d);
    // Recirculation changes what the evaporator takes in: the difference is real.
    let e = row(&res, "evaporator, kJ");
    assert!((e[1] - e[0]).abs() > 10.0, "{e:?}");
    let table = compare::table(&res);
    assert!(
        table.contains("B−A")
            && table.contains("ev−A")
            && table.contains("\nev: vehicle.powertrain=ev")
            && !table.contains("C ev")
            && table.contains("EV range penalty"),
        "{table}"
    );
}

#[test]
fn outputs_and_figures_for_every_variant() {
    let dir = crate::common::tmp("outputs-figures");
    compare::run(&opts(Some(dir.clone()))).unwrap();
    for f in [
        "A.csv",
        "B.csv",
        "ev.csv",
        "summary.json",
        "report.html",
        "temperatures.svg",
        "humidity.svg",
        "co2.svg",
        "h_out.svg",
        "speed.svg",
        "psychrometric.svg",
        "temperatures_diff.svg",
        "humidity_diff.svg",
        "co2_diff.svg",
        "h_out_diff.svg",
    ] {
        let len = std::fs::metadata(dir.join(f)).map(|m| m.len()).unwrap_or(0);
        assert!(len > 500, "{f}: {len} bytes");
    }
    for v in ["A", "B", "ev"] {
        let svg = std::fs::read_to_string(dir.join(format!("loads_{v}.svg"))).unwrap();
        // Stacked: a band per load that is ever non-zero (exhaust and engine are zero for the EV).
        let bands = svg.matches("<polygon").count();
        assert!((6..=9).contains(&bands), "loads_{v}.svg: {bands} bands");
        assert!(
            svg.matches(',').count() > 6 * 1000,
            "loads_{v}.svg has its points"
        );
    }
    // Every figure also as PNG.
    for f in std::fs::read_dir(&dir)
        .unwrap()
        .filter_map(|e| e.ok())
        .map(|e| e.path())
    {
        if f.extension().is_some_and(|e| e == "svg") {
            let png = std::fs::read(f.with_extension("png")).unwrap();
            assert!(
                png.starts_with(b"\x89PNG") && png.len() > 5000,
                "{}",
                f.display()
            );
        }
    }
    let t = std::fs::read_to_string(dir.join("temperatures.svg")).unwrap();
    assert_eq!(t.matches("<polyline").count(), 6);
    // The difference figure: B − A and ev − A for cabin and vent.
    let d = std::fs::read_to_string(dir.join("temperatures_diff.svg")).unwrap();
    assert_eq!(d.matches("<polyline").count(), 4);
    assert!(
        d.contains("B − A cabin") && d.contains("ev − A vent"),
        "{d}"
    );
    // The psychrometric chart: RH lines labelled and cut at the chart's top, start and end
    // markers for every variant's cabin and vent, the ambient state.
    let p = std::fs::read_to_string(dir.join("psychrometric.svg")).unwrap();
    for l in ["100 %", "20 %", "A cabin", "A vent", "ambient"] {
        assert!(
            p.contains(&format!(">{l}")) || p.contains(&format!(", {l}")),
            "{l}"
        );
    }
    // Every mark names its variant (no bare "vent"), and the RH family has one legend row
    // (userpass10 #24: five grey "RH nn %" rows, two bare "vent" labels side by side).
    assert!(!p.contains(">vent") && !p.contains(", vent"), "{p}");
    assert_eq!(p.matches(">RH ").count(), 1, "{p}");
    // Markers for the states only (one shared start, the variants' ends), none for the RH
    // lines, whose labels stand alone.
    assert!(p.matches("<circle").count() >= 4, "{p}");
    assert!(!p.contains(r##"fill="#999999" stroke="#999999""##), "{p}");
    // No label over another: their boxes (11 px text, ~6 px a character) are apart.
    let boxes: Vec<(f64, f64, f64, f64)> = p
        .lines()
        .filter(|l| l.starts_with("<text") && l.contains(r#"font-size="11""#))
        .map(|l| {
            let attr = |name: &str| -> f64 {
                let i = l.find(&format!(" {name}=\"")).unwrap() + name.len() + 3;
                l[i..].split('"').next().unwrap().parse().unwrap()
            };
            let text = l.split('>').nth(1).unwrap().split('<').next().unwrap();
            let w = 6.0 * text.chars().count() as f64;
            let (x, y) = (attr("x"), attr("y"));
            let x0 = if l.contains("text-anchor=\"end\"") {
                x - w
            } else {
                x
            };
            (x0, y - 10.0, x0 + w, y)
        })
        .collect();
    assert!(boxes.len() >= 8, "{p}");
    for (i, a) in boxes.iter().enumerate() {
        for b in &boxes[i + 1..] {
            let apart = a.2 <= b.0 || b.2 <= a.0 || a.3 <= b.1 || b.3 <= a.1;
            assert!(apart, "labels overlap: {a:?} {b:?}\n{p}");
        }
    }
    let report = std::fs::read_to_string(dir.join("report.html")).unwrap();
    assert!(report.contains("<img src=\"loads_ev.svg\"") && report.contains("B−A"));
    // It explains itself: the run context, a written result, a real table with units.
    for want in [
        "<h2>Run context</h2>",
        "<h2>What changed most</h2>",
        "<th>unit</th>",
        "<td>sun direct mean</td><td>W</td>",
        "the HVAC draws",
        "Mechanism: ",
        "against A",
    ] {
        assert!(report.contains(want), "{want}");
    }
    assert!(!report.contains("<pre>"), "the table is a table");
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap();
    assert_eq!(s["variants"].as_array().unwrap().len(), 3);
}

#[test]
fn bad_variant_keys_are_named() {
    let mut o = opts(None);
    o.variants[1] = Variant::parse("B", "hvac.fan=0.1").unwrap();
    let e = compare::run(&o).err().unwrap();
    assert!(e.contains("variant B") && e.contains("hvac.fan"), "{e}");
    let mut o = opts(None);
    o.variants.truncate(1);
    assert!(compare::run(&o).err().unwrap().contains("at least two"));
}

/// Each column's mean over a variant's trace CSV (the rows the report saw, written by the
/// CSV writer, not its statistics).
fn csv_means(path: &std::path::Path) -> std::collections::HashMap<String, f64> {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let head: Vec<String> = lines.next().unwrap().split(',').map(String::from).collect();
    let mut sum = vec![0.0; head.len()];
    let mut n = 0.0;
    for l in lines {
        for (s, v) in sum.iter_mut().zip(l.split(',')) {
            *s += v.parse::<f64>().unwrap_or(f64::NAN);
        }
        n += 1.0;
    }
    head.into_iter()
        .zip(sum.into_iter().map(|s| s / n))
        .collect()
}

/// The report leads with what changed most (issue 24, item 8), on README's convection
/// example: the verdict comes before the context and the table, names h_out with its
/// change as the table has it, ranks the loads by how far their means moved (checked against
/// the variants' CSVs), and bounds the cabin's move by the air stream, ṁ c_p from the CSV's
/// blower flow.
#[test]
fn the_report_leads_with_what_changed_most() {
    let dir = crate::common::tmp("leads_with_most");
    let o = CompareOptions {
        cycle: "lap".into(),
        variants: vec![
            Variant::parse("A", "convection.model=constant").unwrap(),
            Variant::parse("B", "convection.model=flat_plate").unwrap(),
        ],
        out: Some(dir.clone()),
        cycles_dir: PathBuf::from("cycles"),
        ..Default::default()
    };
    let res = compare::run(&o).unwrap();
    let report = std::fs::read_to_string(dir.join("report.html")).unwrap();
    let most = report.find("<h2>What changed most</h2>").unwrap();
    assert!(most < report.find("<h2>Run context</h2>").unwrap());
    assert!(most < report.find("<h2>Numbers</h2>").unwrap());
    let h = row(&res, "h_out mean, W/m²K");
    let pct = 100.0 * (h[1] - h[0]) / h[0];
    assert!(pct > 50.0, "{pct}");
    let want = format!(
        "outside film coefficient h_out, {:.1} against {:.1} W/m²K (+{pct:.0} %)",
        h[1], h[0]
    );
    assert!(report.contains(&want), "{want}");
    // The loads in the order of how far their means moved.
    let (ma, mb) = (csv_means(&dir.join("A.csv")), csv_means(&dir.join("B.csv")));
    let cols = [
        ("sun direct", "q_dir_w"),
        ("sun diffuse", "q_dif_w"),
        ("sun reflect", "q_ref_w"),
        ("ambient", "q_amb_w"),
        ("ventilation", "q_ven_w"),
        ("hvac", "q_hvac_w"),
    ];
    let mut moved: Vec<(&str, f64)> = cols
        .iter()
        .map(|(n, c)| (*n, mb[*c] - ma[*c]))
        .filter(|(_, d)| d.abs() >= 0.6)
        .collect();
    moved.sort_by(|x, y| y.1.abs().total_cmp(&x.1.abs()));
    assert!(moved.len() >= 2, "{moved:?}");
    let list_at = report.find("largest change first: ").unwrap();
    let mut at = list_at;
    for (n, _) in &moved {
        let here = report[list_at..].find(&format!("{n} ")).unwrap() + list_at;
        assert!(
            here >= at,
            "{n} out of order in {}",
            &report[list_at..list_at + 120]
        );
        at = here;
    }
    // The mechanism, with the air stream's conductance: ṁ c_p of the CSV's blower flow.
    let g = ma["fan_kg_s"] * 1006.0;
    assert!(report.contains("Mechanism: h_out is the film"), "mechanism");
    assert!(report.contains(&format!("c_p = {g:.0} W/K")), "{g}");
    let t = row(&res, "cabin T final, °C");
    // The difference of the two values as shown (to 0.01 K), as the sentence gives them.
    let shown = |x: f64| format!("{x:.2}").parse::<f64>().unwrap();
    let want = format!(
        "the cabin air ends {:.2} K cooler ({:.2} against {:.2} °C",
        shown(t[0]) - shown(t[1]),
        t[1],
        t[0]
    );
    assert!(report.contains(&want), "{want}");
}

/// For an auto-mode variant the report shows what the controller ran, not the dashboard's
/// settings: the run context's fan, AC and recirculation are the means of the variant's
/// trace (its blower flow, compressor state and recirculated share), and the verdict says
/// the HVAC ran differently.
#[test]
fn an_auto_variant_shows_what_the_controller_ran() {
    let dir = crate::common::tmp("auto_ran");
    let o = CompareOptions {
        cycle: "lap".into(),
        sets: vec!["ambient.t_c=35".into()],
        variants: vec![
            Variant::parse("A", "control.mode=manual").unwrap(),
            Variant::parse("B", "control.mode=auto").unwrap(),
        ],
        out: Some(dir.clone()),
        cycles_dir: PathBuf::from("cycles"),
        ..Default::default()
    };
    compare::run(&o).unwrap();
    let report = std::fs::read_to_string(dir.join("report.html")).unwrap();
    let b = csv_means(&dir.join("B.csv"));
    let row_b = &report[report.find("<td class=w><b>B</b></td>").unwrap()..];
    let row_b = &row_b[..row_b.find("</tr>").unwrap()];
    let number_after = |s: &str, key: &str| -> f64 {
        let at = s.find(key).unwrap_or_else(|| panic!("{key} in {s}")) + key.len();
        s[at..].split(' ').next().unwrap().parse().unwrap()
    };
    let fan = number_after(row_b, ">ran ");
    assert!(
        (fan - b["fan_kg_s"]).abs() < 0.0015,
        "{fan} against {}",
        b["fan_kg_s"]
    );
    // The cells after the fan's: AC, then recirculation.
    let after_fan = &row_b[row_b.find("kg/s").unwrap()..];
    let ac = number_after(after_fan, ">ran ");
    assert!(
        (ac - 100.0 * b["ac"]).abs() < 0.6,
        "{ac} against {}",
        b["ac"]
    );
    let after_ac = &after_fan[after_fan.find(">ran ").unwrap() + 5..];
    let recirc = number_after(after_ac, ">ran ");
    assert!((recirc - 100.0 * b["recirc_frac"]).abs() < 0.6, "{recirc}");
    // The controller did not run the dashboard's 0.060 kg/s, fresh air.
    assert!((b["fan_kg_s"] - 0.06).abs() > 0.005 || b["recirc_frac"] > 0.05);
    assert!(
        report.contains("B's HVAC ran differently: blower"),
        "verdict"
    );
}

/// The mechanism names what moved the cabin. Recirculation in manual mode with another
/// convection model beside it: the coil holds the vents (the same vent temperature), so the
/// HVAC's heat flow into the cabin barely moves, against the wrong way, while the outside
/// film moves the other loads; the cabin follows those, which the report used to attribute
/// to the HVAC ("so the cabin air follows the HVAC").
#[test]
fn the_mechanism_names_the_loads_that_moved_the_cabin() {
    let dir = crate::common::tmp("mech_follows");
    let o = CompareOptions {
        cycle: "us06".into(),
        sets: vec!["ambient.t_c=35".into()],
        variants: vec![
            Variant::parse("A", "convection.model=constant").unwrap(),
            Variant::parse("B", "hvac.recirc=true").unwrap(),
        ],
        out: Some(dir.clone()),
        cycles_dir: PathBuf::from("cycles"),
        ..Default::default()
    };
    let res = compare::run(&o).unwrap();
    let report = std::fs::read_to_string(dir.join("report.html")).unwrap();
    let (ma, mb) = (csv_means(&dir.join("A.csv")), csv_means(&dir.join("B.csv")));
    let d_hvac = mb["q_hvac_w"] - ma["q_hvac_w"];
    let t = row(&res, "cabin T final, °C");
    // The premise, from the CSVs: the cabin went one way, the HVAC's own flow the other.
    assert!(t[1] < t[0] && d_hvac > 0.0, "{t:?} {d_hvac}");
    assert!((mb["t_vent_c"] - ma["t_vent_c"]).abs() < 1.0);
    assert!(report.contains("B's HVAC ran differently"), "cause");
    assert!(!report.contains("follows the HVAC"), "misattributed");
    assert!(
        report.contains("the cabin air follows the other loads, not the HVAC (the vents are"),
        "mechanism"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn repeat_zero_is_refused_as_play_refuses_it() {
    // `cabin compare --repeat 0` used to run the cycle once, exit 0.
    let d = crate::common::tmp("cmprepeat0");
    for cmd in ["compare", "play"] {
        let mut args = vec![cmd, "--cycle", "lap", "--repeat", "0"];
        if cmd == "compare" {
            args.extend(["--a", "", "--b", "ambient.t_c=35"]);
        }
        let o = crate::common::cabin(&d, &args);
        crate::common::fails_with(&o, &["--repeat must be at least 1"]);
        assert!(o.stdout.is_empty(), "{cmd}");
    }
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn an_out_that_is_a_file_is_named_as_one() {
    // `cabin compare --out x.csv` with x.csv a file used to fail with
    // "x.csv: File exists (os error 17)".
    let d = crate::common::tmp("cmpoutfile");
    std::fs::write(d.join("x.csv"), "keep\n").unwrap();
    let o = crate::common::cabin(
        &d,
        &[
            "compare",
            "--cycle",
            "lap",
            "--a",
            "",
            "--b",
            "ambient.t_c=35",
            "--out",
            "x.csv",
        ],
    );
    crate::common::fails_with(&o, &["--out x.csv: is a file, not a directory"]);
    assert_eq!(std::fs::read_to_string(d.join("x.csv")).unwrap(), "keep\n");
    let _ = std::fs::remove_dir_all(&d);
}

/// `--out` names the report's directory: it is made, but not its parents (a typo made a
/// tree of them, `/nonexistent/x` at the filesystem's root), as every other output refuses
/// a missing directory.
#[test]
fn an_out_in_a_missing_directory_is_refused() {
    let d = crate::common::tmp("cmpoutparent");
    let args = |out: &'static str| {
        [
            "compare",
            "--cycle",
            "lap",
            "--a",
            "",
            "--b",
            "ambient.t_c=35",
            "--out",
            out,
        ]
    };
    let o = crate::common::cabin(&d, &args("no/such/report"));
    crate::common::fails_with(&o, &["--out no/such/report", "no directory `no/such`"]);
    assert!(!d.join("no").exists(), "a parent was made");
    let o = crate::common::cabin(&d, &args("-"));
    crate::common::fails_with(&o, &["--out -", "not standard output"]);
    assert!(!d.join("-").exists(), "a directory `-` was made");
    let o = crate::common::cabin(&d, &args("report"));
    assert!(o.status.success(), "{}", crate::common::stderr(&o));
    assert!(d.join("report/report.html").is_file());
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn temperatures_in_celsius_have_a_difference_and_no_percentage() {
    // The % column was the difference over A's value in °C: 35 against 30 °C showed +16.7 %,
    // a cabin at −3.6 against 28.1 °C −112.8 %, numbers that depend on where °C puts zero.
    let o = CompareOptions {
        cycle: "lap".into(),
        variants: vec![
            Variant::parse("A", "ambient.t_c=30").unwrap(),
            Variant::parse("B", "ambient.t_c=35").unwrap(),
        ],
        cycles_dir: PathBuf::from("cycles"),
        ..Default::default()
    };
    let res = compare::run(&o).unwrap();
    let text = compare::table(&res);
    let mut celsius = 0;
    for line in text.lines().filter(|l| l.contains(", °C")) {
        let cells: Vec<&str> = line.split_whitespace().collect();
        // ... A  B  B−A  %: the difference is there (B is warmer everywhere), the % is "—".
        let n = cells.len();
        assert_eq!(cells[n - 1], "—", "{line}");
        assert!(cells[n - 2].starts_with('+'), "{line}");
        celsius += 1;
    }
    assert!(celsius >= 5, "{text}");
    // Other units keep theirs: the ambient load, W, moves and has a percentage.
    let amb = text
        .lines()
        .find(|l| l.starts_with("ambient mean, W"))
        .unwrap();
    assert!(
        amb.trim_end().ends_with(|c: char| c.is_ascii_digit()),
        "{amb}"
    );
}

#[test]
fn the_reports_tables_scroll_in_the_page_instead_of_widening_it() {
    // With five variants the run context and the numbers are wider than the page's 1000 px:
    // they widened the page (headless Chromium showed a scroll bar under the whole report
    // and the last columns cut off). Each table now sits in a box that scrolls on its own.
    let d = crate::common::tmp("cmpwide");
    let mut o = CompareOptions {
        cycle: "lap".into(),
        variants: vec![
            Variant::parse("A", "").unwrap(),
            Variant::parse("B", "ambient.t_c=35").unwrap(),
        ],
        out: Some(d.clone()),
        cycles_dir: PathBuf::from("cycles"),
        ..Default::default()
    };
    for n in [
        "c:ambient.t_c=20",
        "d:hvac.recirc=true",
        "e:vehicle.powertrain=ev",
    ] {
        o.variants.push(Variant::parse_named(n).unwrap());
    }
    compare::run(&o).unwrap();
    let html = std::fs::read_to_string(d.join("report.html")).unwrap();
    assert!(html.contains("div.wide{overflow-x:auto}"), "{html}");
    assert_eq!(html.matches("<table>").count(), 2);
    assert_eq!(
        html.matches("<div class=wide><table>").count(),
        2,
        "every table in a scrolling box"
    );
    assert_eq!(html.matches("</table></div>").count(), 2);
    let _ = std::fs::remove_dir_all(&d);
}

/// "The HVAC draws" is energy drawn: a heat pump against a PTC heater draws the heater's
/// electricity, not the heat it delivers (it read −6.8 %, the heat's change, where the
/// battery's HVAC energy fell by half); the table has both heater rows.
#[test]
fn the_hvac_draws_its_electricity_not_the_heat_it_delivers() {
    let dir = crate::common::tmp("draws_electricity");
    let o = CompareOptions {
        cycle: "us06".into(),
        sets: vec![
            "ambient.t_c=-10".into(),
            "vehicle.powertrain=ev".into(),
            "control.mode=auto".into(),
        ],
        variants: vec![
            Variant::parse("A", "ev.heater=ptc").unwrap(),
            Variant::parse("B", "ev.heater=heat_pump").unwrap(),
        ],
        out: Some(dir.clone()),
        cycles_dir: PathBuf::from("cycles"),
        ..Default::default()
    };
    let res = compare::run(&o).unwrap();
    let report = std::fs::read_to_string(dir.join("report.html")).unwrap();
    let drawn = |s: &cabin::engine::Summary| s.e_compressor_kj + s.e_heater_elec_kj + s.e_blower_kj;
    let (a, b) = (&res.results[0].summary, &res.results[1].summary);
    // The premise: the heat pump delivers about the same heat for much less electricity.
    assert!(
        b.e_heater_elec_kj < 0.8 * a.e_heater_elec_kj,
        "{} {}",
        a.e_heater_elec_kj,
        b.e_heater_elec_kj
    );
    let want = format!("the HVAC draws {:.0} against {:.0} kJ", drawn(b), drawn(a));
    assert!(report.contains(&want), "{want}");
    let heat = row(&res, "heater heat, kJ");
    let elec = row(&res, "heater electricity (PTC or heat pump), kJ");
    assert_eq!((heat[0], heat[1]), (a.e_heater_kj, b.e_heater_kj));
    assert_eq!((elec[0], elec[1]), (a.e_heater_elec_kj, b.e_heater_elec_kj));
    let _ = std::fs::remove_dir_all(&dir);
}

/// A probe's row names its own time: `--at 0.5` was labelled "at 0 s".
#[test]
fn probe_rows_name_their_own_time() {
    let mut o = opts(None);
    o.at_s = vec![0.5, 42.25, 60.0];
    let res = compare::run(&o).unwrap();
    for want in [
        "cabin T at 0.5 s, °C",
        "cabin T at 42.25 s, °C",
        "cabin RH at 60 s, %",
    ] {
        assert!(res.rows.iter().any(|r| r.metric == want), "{want}");
    }
}

/// An "AC off" variant has no time to comfort, and the report says it is not counted rather
/// than that the cabin never got there (the soak passes through the band; userpass4 #2);
/// the other variant, a parked EV in auto, cools its air to the set-point in 15 min but not
/// the operative temperature, and is said to be "never" (review30 #2: it said "in neither").
#[test]
fn a_variant_with_the_climate_control_off_has_no_time_to_comfort_counted() {
    let dir = crate::common::tmp("ttc_off");
    let o = CompareOptions {
        cycle: "park:900".into(),
        sets: vec![
            "ambient.t_c=42".into(),
            "vehicle.powertrain=ev".into(),
            "control.mode=auto".into(),
        ],
        variants: vec![
            Variant::parse("A", "control.setpoint_c=22").unwrap(),
            Variant::parse("B", "control.mode=off").unwrap(),
        ],
        out: Some(dir.clone()),
        cycles_dir: PathBuf::from("cycles"),
        ..Default::default()
    };
    let res = compare::run(&o).unwrap();
    let report = std::fs::read_to_string(dir.join("report.html")).unwrap();
    assert!(
        report.contains(
            "never comes within 1 K of the set-point in A; in B the time to comfort is not \
             counted (climate control off)."
        ),
        "{report}"
    );
    // The table keeps the times to comfort where a variant has none, and says why
    // (userpass7 #9: rows no variant had were dropped, and a dash stood for both).
    let table = compare::table(&res);
    let line = |metric: &str| {
        let l = table.lines().find(|l| l.starts_with(metric));
        l.unwrap_or_else(|| panic!("{metric} in {table}"))
            .to_string()
    };
    let op = line("time to comfort (operative), s");
    assert!(op.contains("never") && op.contains("not counted"), "{op}");
    // A's air gets there (412 s at this writing); B's is not counted.
    assert!(
        line("time to comfort (air), s").contains("not counted"),
        "{table}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// Variants A and B (`KEY=VALUE,…`) on `cycle` with the shared `sets`, no output folder.
fn a_against_b(cycle: &str, sets: &[&str], a: &str, b: &str) -> CompareOptions {
    CompareOptions {
        cycle: cycle.into(),
        sets: sets.iter().map(|s| s.to_string()).collect(),
        variants: vec![
            Variant::parse("A", a).unwrap(),
            Variant::parse("B", b).unwrap(),
        ],
        cycles_dir: PathBuf::from("cycles"),
        ..Default::default()
    }
}

/// A variant stopped by a signal before its cabin got there is not said to "never" get there
/// (the part that ran cannot show that): the verdict says where its run stopped, as the
/// table's "not yet" does (session 21's note left the sentences saying "never").
#[test]
fn an_interrupted_variant_is_not_said_never_to_reach_comfort() {
    let o = a_against_b(
        "park:300",
        &[
            "ambient.t_c=42",
            "vehicle.powertrain=ev",
            "control.mode=auto",
        ],
        "control.setpoint_c=22",
        "control.setpoint_c=20",
    );
    let mut res = compare::run(&o).unwrap();
    // An EV parked 300 s at 42 °C: neither operative temperature gets within 1 K.
    assert!(
        res.results
            .iter()
            .all(|r| r.summary.time_to_comfort_s.is_none())
    );
    let whole = compare::verdict(&res).join("\n");
    assert!(
        whole.contains("comes within 1 K of the set-point in neither."),
        "{whole}"
    );
    // The same numbers, A's run marked as stopped at its last step.
    res.results[0].interrupted = true;
    let cut = compare::verdict(&res).join("\n");
    assert!(
        cut.contains(
            "never comes within 1 K of the set-point in B; it does not come within 1 K of \
             the set-point in A before its run stopped at 300 s."
        ),
        "{cut}"
    );
    assert!(!cut.contains("in neither"), "{cut}");
}

/// Recirculation in manual mode: the coil holds the vents, so the heat into the cabin hardly
/// moves while the HVAC's energy falls by a third; the verdict says why (the coil's intake),
/// which it did not (userpass10 #18: "changes by ±0 W … follows the HVAC" and nothing on
/// the saving).
#[test]
fn recirculation_is_explained_by_what_the_coil_is_fed() {
    let o = a_against_b(
        "us06",
        &["ambient.t_c=35"],
        "hvac.recirc=false",
        "hvac.recirc=true",
    );
    let res = compare::run(&o).unwrap();
    let v = compare::verdict(&res).join("\n");
    assert!(
        v.contains("so the difference is in the air it is fed (90 % against 0 % recirculated)"),
        "{v}"
    );
    // The evaporator's energy is play's, and smaller with cabin air at the intake.
    let (a, b) = (&res.results[0].summary, &res.results[1].summary);
    assert!(
        b.e_evap_kj < 0.8 * a.e_evap_kj,
        "{} {}",
        b.e_evap_kj,
        a.e_evap_kj
    );
}

/// Auto against manual on hot US06: the HVAC's fuel moves by more than its energy, because
/// the blower's electricity passes the alternator; the verdict says so (userpass10 #19).
#[test]
fn fuel_and_energy_apart_are_explained_by_the_blower() {
    let o = a_against_b(
        "us06",
        &["ambient.t_c=35"],
        "control.mode=manual",
        "control.mode=auto",
    );
    let res = compare::run(&o).unwrap();
    let (a, b) = (&res.results[0].summary, &res.results[1].summary);
    let hvac = |s: &cabin::engine::Summary| s.e_compressor_kj + s.e_blower_kj + s.e_heater_elec_kj;
    let (df, de) = (
        b.fuel_hvac_l.unwrap() / a.fuel_hvac_l.unwrap() - 1.0,
        hvac(b) / hvac(a) - 1.0,
    );
    assert!(df - de > 0.05, "fuel {df} energy {de}");
    let v = compare::verdict(&res).join("\n");
    assert!(
        v.contains("a kJ of it costs more fuel than a kJ at the compressor's shaft"),
        "{v}"
    );
}

/// Both in auto and at the set-point at the end, the verdict says how the two got there
/// (the mean over the run and the time to air comfort, from the summaries), not that one
/// "ends 0.01 K warmer" and "follows the other loads" (userpass10 #21: a heat pump's slower
/// warm-up at −15 °C, 8 K colder at 342 s and 93 s later to comfort, went unsaid); and the
/// heat pump's electricity is named as its compressor's, apart from the AC's (#20).
#[test]
fn two_auto_runs_at_their_set_point_are_told_apart_by_the_way_there() {
    let o = a_against_b(
        "udds",
        &[
            "ambient.t_c=-15",
            "vehicle.powertrain=ev",
            "control.mode=auto",
        ],
        "ev.heater=ptc",
        "ev.heater=heat_pump",
    );
    let res = compare::run(&o).unwrap();
    let (a, b) = (&res.results[0].summary, &res.results[1].summary);
    // The premise: both end within 0.1 K of each other, B colder on the way and later.
    assert!((a.t_cabin_final_c - b.t_cabin_final_c).abs() < 0.1);
    let d_mean = b.t_cabin_mean_c - a.t_cabin_mean_c;
    let (ta, tb) = (
        a.time_to_air_comfort_s.unwrap(),
        b.time_to_air_comfort_s.unwrap(),
    );
    assert!(d_mean < -0.2 && tb > ta, "{d_mean} {ta} {tb}");
    let v = compare::verdict(&res).join("\n");
    let want = format!(
        "brings the cabin air to its set-point in both ({:.2} against {:.2} °C at the end), \
         but on the way it is {:.2} K colder on average",
        b.t_cabin_final_c,
        a.t_cabin_final_c,
        d_mean.abs()
    );
    assert!(v.contains(&want), "{want}\n{v}");
    let want = format!("after {tb:.0} against {ta:.0} s (+{:.0} s)", tb - ta);
    assert!(v.contains(&want), "{want}\n{v}");
    assert!(!v.contains("follows the other loads"), "{v}");
    assert!(!v.contains("ends 0."), "{v}");
    assert!(v.contains("in B the heat pump's compressor"), "{v}");
    // A colder cabin in winter is nearer the outside air, and loses less to it.
    assert!(
        v.contains("is nearer the outside air, so it exchanges less heat"),
        "{v}"
    );
}
