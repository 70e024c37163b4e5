//! `cabin procedure sc03|ac17`: one command, AC on against AC off (issue 12).

use crate::common::{cabin, tmp};

/// The SC03 procedure runs from the binary, reports a positive AC penalty, and its figures
/// add up by hand: the penalty in L/100 km is the fuel difference over the distance, and in
/// % the difference over the AC-off fuel.
#[test]
fn sc03_and_ac17_report_a_positive_penalty_that_adds_up() {
    let dir = tmp("procedure");
    for name in ["sc03", "ac17"] {
        let json = dir.join(format!("{name}.json"));
        let out = cabin(&dir, &["procedure", name, "--json", json.to_str().unwrap()]);
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let stdout = String::from_utf8_lossy(&out.stdout);
        assert!(stdout.contains("AC penalty"), "{stdout}");
        let r: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
        let (on, off) = (
            r["fuel_on_l"].as_f64().unwrap(),
            r["fuel_off_l"].as_f64().unwrap(),
        );
        let km = r["distance_km"].as_f64().unwrap();
        let pct = r["ac_penalty_pct"].as_f64().unwrap();
        assert!(on > off && off > 0.0, "{on} {off}");
        assert!(
            (r["ac_fuel_l_per_100km"].as_f64().unwrap() - (on - off) / km * 100.0).abs() < 1e-9
        );
        assert!((pct - 100.0 * (on - off) / off).abs() < 1e-9);
        // Cycle distances: SC03 5.76 km; SC03 + HWFET 5.76 + 16.51 km.
        let want = if name == "sc03" { 5.76 } else { 22.27 };
        assert!((km - want).abs() < 0.01, "{km}");
    }
    let bad = cabin(&dir, &["procedure", "ftp"]);
    assert_eq!(bad.status.code(), Some(2));
}

/// A weather file (from --set or a --config file) used to replace the cell's 35 °C and
/// 850 W/m² with the file's hours: `procedure sc03` in Chicago's January reported the cabin
/// at −6.7 °C after the soak and an AC penalty of 0.00 L/100 km, exit 0. It is refused.
#[test]
fn a_weather_file_is_refused_not_run_as_the_procedure() {
    let dir = tmp("procedure-weather");
    let epw = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("cycles/weather/USA_IL_Chicago-OHare.Intl.AP.725300_TMY3.epw");
    let conf = dir.join("city.toml");
    std::fs::write(
        &conf,
        format!("[weather]\nfile = {:?}\n", epw.display().to_string()),
    )
    .unwrap();
    let set = format!("weather.file={:?}", epw.display().to_string());
    for args in [
        vec!["procedure", "sc03", "--set", set.as_str()],
        vec!["procedure", "ac17", "--config", conf.to_str().unwrap()],
    ] {
        let o = cabin(&dir, &args);
        crate::common::fails_with(&o, &["weather.file", "test cell's climate"]);
        assert!(o.stdout.is_empty(), "{args:?}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// What the procedure switches itself is refused as a `--set`: `hvac.ac=false` and
/// `control.mode=manual` gave the unchanged result without a word.
#[test]
fn a_set_of_what_the_procedure_switches_is_refused() {
    let dir = crate::common::tmp("procedure-own-keys");
    for set in ["hvac.ac=false", "control.mode=manual"] {
        let o = cabin(&dir, &["procedure", "sc03", "--set", set]);
        crate::common::fails_with(&o, &[set, "sets", "itself", "leave it out"]);
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// The report says what was run: the cell's air and sun, the soak, the set-point, and the
/// user's own settings (a 24 °C set-point read like the standard test); a config file that
/// sets what the procedure switches itself is refused, as a `--set` of it is.
#[test]
fn the_report_says_what_was_run() {
    let d = crate::common::tmp("proc-what");
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let o = crate::common::cabin(
        root,
        &["procedure", "sc03", "--set", "control.setpoint_c=24"],
    );
    assert!(o.status.success(), "{}", crate::common::stderr(&o));
    let text = String::from_utf8_lossy(&o.stdout);
    for want in [
        "run at 35.0 °C, 40 % RH, sun 850 W/m² from overhead (climate sc03)",
        "600 s soak with the climate control off, then auto at 24.0 °C",
        "your settings: --set control.setpoint_c=24",
    ] {
        assert!(text.contains(want), "`{want}` not in\n{text}");
    }
    assert!(text.lines().all(|l| l.chars().count() <= 80), "{text}");
    let f = d.join("manual.toml");
    std::fs::write(&f, "[control]\nmode = \"manual\"\n").unwrap();
    let o = crate::common::cabin(
        root,
        &["procedure", "sc03", "--config", f.to_str().unwrap()],
    );
    assert_eq!(o.status.code(), Some(2));
    assert!(
        crate::common::stderr(&o).contains("manual.toml: line 2: procedure sc03 sets control.mode"),
        "{}",
        crate::common::stderr(&o)
    );
    let _ = std::fs::remove_dir_all(&d);
}
