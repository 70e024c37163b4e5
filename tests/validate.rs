//! `cabin validate` through the real binary: each check's outcome as it stands on main (so a
//! passing case that regresses fails here), the exit code, and that a case that cannot run
//! says why and counts as a failure.

use crate::common::cabin;
use std::path::Path;

/// (case, figure, passes) as on main when this was last updated. When a fix makes a FAIL
/// pass, change it here (and docs/validation.md's table) in the same commit; when every check
/// passes, `cabin validate` exits 0 and the test says so.
const EXPECTED: [(&str, &str, bool); 20] = [
    ("parked_phoenix", "cabin air after 1 h", true),
    ("parked_phoenix", "hottest interior surface", true),
    ("parked_phoenix", "hottest node", true),
    ("ev_hot", "HVAC share of battery energy", true),
    ("ev_cold", "HVAC share, PTC", true),
    ("ev_cold", "heat pump HVAC energy below PTC", true),
    ("ev_mild", "HVAC share of battery energy", true),
    // The longer label first: a row is matched to the first label it starts with.
    ("sc03_ice", "AC fuel penalty, procedure sc03", true),
    ("sc03_ice", "AC fuel penalty", true),
    // The spread of the conditions the sources leave open (issue 21): the soak at 11:00–16:00
    // with and without one occupant, facing each way, in three winds: fails under the high sun
    // in a light wind (honestly: issue 21 item 1 is open).
    ("parked_spread", "cabin air after 1 h, lowest", true),
    ("parked_spread", "cabin air after 1 h, highest", false),
    ("parked_spread", "hottest interior 1 h, lowest", true),
    ("parked_spread", "hottest interior 1 h, highest", false),
    ("ev_cold_spread", "HVAC share, PTC, lowest", true),
    ("ev_cold_spread", "HVAC share, PTC, highest", true),
    ("thesis_ch5", "cabin warmer with h(V)", true),
    ("thesis_ch5", "cabin RH with h(V) lower", true),
    ("thesis_ch5_mathworks", "cabin warmer with h(V)", true),
    ("thesis_ch5_mathworks", "cabin RH with h(V) lower", true),
    ("no_supersaturation", "max rh_vent, rh_cabin", true),
];

/// The checks whose band is an engineering bound, not a published figure (issue 21, item 9):
/// a hand calculation (the roof), what the config's COP leaves room for, what a controller
/// must do in mild weather.
const ENGINEERING: [(&str, &str); 3] = [
    ("parked_phoenix", "hottest node"),
    ("ev_cold", "heat pump HVAC energy below PTC"),
    ("ev_mild", "HVAC share of battery energy"),
];

#[test]
fn validate_reports_each_case_as_on_main() {
    let out = cabin(Path::new(env!("CARGO_MANIFEST_DIR")), &["validate"]);
    let text = String::from_utf8_lossy(&out.stdout);
    let lines: Vec<&str> = text.lines().collect();
    let mut seen = 0;
    for (i, line) in lines.iter().enumerate().skip(1) {
        let Some((case, rest)) = line.split_once(' ') else {
            continue;
        };
        let Some(&(_, figure, want)) = EXPECTED
            .iter()
            .find(|(c, f, _)| *c == case && rest.trim_start().starts_with(f))
        else {
            continue;
        };
        seen += 1;
        let passes = line.ends_with(" pass");
        assert!(
            passes || line.ends_with(" FAIL"),
            "no verdict at the end of {case} / {figure}: {line}"
        );
        assert_eq!(passes, want, "{case} / {figure} changed:\n{line}\n\n{text}");
        // Under each row what the band stands on, a published figure or an engineering
        // reason (issue 21, item 9); under a check that could not run, why.
        let below = lines.get(i + 1).copied().unwrap_or("").trim_start();
        let want_basis = if ENGINEERING.contains(&(case, figure)) {
            "engineering: "
        } else {
            "published: "
        };
        assert!(below.starts_with(want_basis), "{line}\n{below}");
        if !passes && line.contains(" — ") {
            let why = lines.get(i + 2).copied().unwrap_or("");
            assert!(why.trim_start().starts_with("no figure: "), "{line}\n{why}");
        }
    }
    assert_eq!(
        seen,
        EXPECTED.len(),
        "checks missing from the report:\n{text}"
    );
    // At 80 columns no line wraps (issue 24: rows were ~135 wide, pass/fail mid-line).
    for l in &lines {
        assert!(
            l.chars().count() <= 80,
            "{} columns: {l}",
            l.chars().count()
        );
    }
    let all_pass = EXPECTED.iter().all(|e| e.2);
    assert_eq!(
        out.status.code(),
        Some(if all_pass { 0 } else { 1 }),
        "{text}"
    );
    let passed = EXPECTED.iter().filter(|e| e.2).count();
    assert!(
        text.contains(&format!("{passed} of {} checks pass", EXPECTED.len())),
        "{text}"
    );
}

/// One case alone, and an unknown case is an error (exit 2), not a silent pass.
#[test]
fn validate_runs_one_case_and_refuses_an_unknown_one() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"));
    let out = cabin(dir, &["validate", "--only", "ev_mild"]);
    let text = String::from_utf8_lossy(&out.stdout);
    // The header, the check, what its band stands on, the count.
    assert_eq!(text.lines().count(), 4, "{text}");
    assert!(
        text.contains("ev_mild") && text.contains("1 of 1 checks pass"),
        "{text}"
    );
    assert_eq!(out.status.code(), Some(0));
    // --wide: the band's basis on the check's own line, after the verdict (free text last).
    let out = cabin(dir, &["validate", "--only", "ev_mild", "--wide"]);
    let text = String::from_utf8_lossy(&out.stdout);
    assert_eq!(text.lines().count(), 3, "{text}");
    let row = text.lines().nth(1).unwrap();
    assert!(
        row.contains(" pass ")
            && row.find(" pass ") < row.find("engineering: 22 °C, no sun")
            && row.trim_end().ends_with("little else"),
        "{row}"
    );
    // --json: the same check for a script to read.
    let tmp = crate::common::tmp("validate-json");
    let json = tmp.join("v.json");
    let out = cabin(
        dir,
        &[
            "validate",
            "--only",
            "ev_mild",
            "--json",
            json.to_str().unwrap(),
        ],
    );
    assert_eq!(out.status.code(), Some(0));
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    let c = &v["checks"][0];
    assert_eq!(v["passed"], 1);
    assert_eq!(c["case"], "ev_mild");
    assert_eq!(c["basis"], "engineering");
    assert_eq!(c["pass"], true);
    let m = c["model"].as_f64().unwrap();
    assert!(
        m >= c["lo"].as_f64().unwrap() && m <= c["hi"].as_f64().unwrap(),
        "{c}"
    );
    // The number the wide table prints.
    assert!(text.contains(&format!("{m:.4}")), "{text}");
    let _ = std::fs::remove_dir_all(&tmp);
    let out = cabin(dir, &["validate", "--only", "nothing_like_this"]);
    assert_eq!(out.status.code(), Some(2));
    let e = String::from_utf8_lossy(&out.stderr);
    assert!(
        e.contains("--only nothing_like_this: no validation case") && e.contains("ev_mild"),
        "{e}"
    );
    assert!(!e.contains("Some("), "{e}");
}
