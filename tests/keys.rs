//! `cabin keys` through the real binary: it lists exactly the keys `--set` takes (the shipped
//! config.toml and `--set`'s own "known keys" answer are the references), each range as the
//! checks enforce it; and each command's `--set` help says where its values go.

use crate::common::{cabin, tmp};
use cabin::cli::Allowed;
use cabin::config::ConfigBuilder;
use std::collections::{BTreeMap, BTreeSet};

/// The keys config.toml documents with their values there: `key = value` lines, and the
/// commented-out `# key = value` lines of the keys without a default, under their section.
fn documented() -> BTreeMap<String, String> {
    let text = std::fs::read_to_string("config.toml").unwrap();
    let mut section = String::new();
    let mut out = BTreeMap::new();
    for raw in text.lines() {
        let line = raw.trim();
        if let Some(s) = line.strip_prefix('[') {
            section = s.split(']').next().unwrap().to_string();
            continue;
        }
        let line = line.strip_prefix("# ").unwrap_or(line);
        let Some((k, v)) = line.split_once(" = ") else {
            continue;
        };
        let k = k.trim();
        if k.contains(' ') || section.starts_with("climates") || section.starts_with("tui.keys") {
            continue;
        }
        let v = v.split(" #").next().unwrap().trim();
        out.insert(format!("{section}.{k}"), v.to_string());
    }
    out
}

/// The keys a listing names: the first word of its key rows.
fn listed(text: &str) -> BTreeSet<String> {
    text.lines()
        .filter(|l| l.starts_with("  ") && !l.starts_with("   "))
        .filter_map(|l| l.split_whitespace().next())
        .filter(|w| {
            w.contains('.')
                && w.chars()
                    .all(|c| c.is_ascii_lowercase() || "._0123456789".contains(c))
        })
        .map(str::to_string)
        .collect()
}

#[test]
fn the_listing_names_exactly_the_keys_set_takes() {
    let d = tmp("keys");
    let o = cabin(&d, &["keys"]);
    assert!(o.status.success());
    let text = String::from_utf8(o.stdout).unwrap();
    let shown = listed(&text);
    let doc = documented();
    let doc_keys: BTreeSet<String> = doc.keys().cloned().collect();
    assert_eq!(
        shown.difference(&doc_keys).collect::<Vec<_>>(),
        Vec::<&String>::new(),
        "listed but not in config.toml"
    );
    assert_eq!(
        doc_keys.difference(&shown).collect::<Vec<_>>(),
        Vec::<&String>::new(),
        "in config.toml but not listed"
    );
    // Every listed key is taken by --set (with config.toml's value).
    for (k, v) in &doc {
        let mut b = ConfigBuilder::new();
        b.set(&format!("{k}={v}")).unwrap();
        b.build().unwrap_or_else(|e| panic!("--set {k}={v}: {e}"));
    }
    // And --set takes nothing else: per section, the keys its "unknown key" answer knows are
    // the listed ones.
    let sections: BTreeSet<&str> = shown
        .iter()
        .filter_map(|k| k.rsplit_once('.'))
        .map(|s| s.0)
        .collect();
    for sec in sections {
        let mut b = ConfigBuilder::new();
        b.set(&format!("{sec}.no_such_key=1")).unwrap();
        let e = b.build().unwrap_err();
        let known: BTreeSet<String> = e
            .rsplit_once(": ")
            .unwrap()
            .1
            .trim_end_matches(')')
            .split(", ")
            .map(|leaf| format!("{sec}.{leaf}"))
            // A nested section is a name there too (surfaces → roof, …).
            .filter(|k| !shown.iter().any(|s| s.starts_with(&format!("{k}."))))
            .collect();
        let here: BTreeSet<String> = shown
            .iter()
            .filter(|k| k.rsplit_once('.').map(|s| s.0) == Some(sec))
            .cloned()
            .collect();
        assert_eq!(known, here, "[{sec}]: {e}");
    }
    // The climates and procedures are there, and the open families are described.
    for w in [
        "phoenix_july",
        "minneapolis_january",
        "sc03",
        "ac17",
        "[tui.keys]",
        "pause",
    ] {
        assert!(text.contains(w), "{w}");
    }
    // A prefix narrows it.
    let o = cabin(&d, &["keys", "ambient"]);
    let some = listed(&String::from_utf8(o.stdout).unwrap());
    assert!(some.contains("ambient.t_c") && some.iter().all(|k| k.starts_with("ambient")));
    let _ = std::fs::remove_dir_all(&d);
}

/// `--set KEY=V`'s error, if there is one.
fn error_for(key: &str, v: f64, integer: bool) -> Option<String> {
    let mut b = ConfigBuilder::new();
    let v = if integer {
        format!("{}", v as i64)
    } else {
        format!("{v:e}")
    };
    b.set(&format!("{key}={v}")).unwrap();
    b.build().err()
}

/// Whether `--set KEY=V` is refused, naming KEY.
fn refused(key: &str, v: f64, integer: bool) -> bool {
    error_for(key, v, integer).is_some_and(|e| e.contains(key))
}

/// Whether `--set KEY=V` is refused for KEY's range.
fn out_of_range(key: &str, v: f64, integer: bool) -> bool {
    error_for(key, v, integer)
        .is_some_and(|e| e.contains(&format!("{key} = ")) && e.contains("out of range"))
}

#[test]
fn each_listed_range_is_what_set_enforces() {
    let mut ranges = 0;
    for k in cabin::cli::keys() {
        let Allowed::Range { lo, hi } = &k.allowed else {
            continue;
        };
        let integer = k
            .default
            .as_deref()
            .is_some_and(|d| d.parse::<i64>().is_ok());
        let (lo, hi) = (lo.value(), hi.value());
        let step = |v: f64| {
            if integer {
                1.0
            } else {
                (v.abs() * 1e-6).max(1e-9)
            }
        };
        // Just outside is refused for this key's range; at the bound, not for its range.
        assert!(
            out_of_range(&k.key, hi + step(hi), integer),
            "{} above {hi}",
            k.key
        );
        // (Below 0, a whole number is not even a number of its type.)
        let below = if integer && lo == 0.0 {
            refused(&k.key, -1.0, integer)
        } else {
            out_of_range(&k.key, lo - step(lo), integer)
        };
        assert!(below, "{} below {lo}", k.key);
        assert!(!out_of_range(&k.key, hi, integer), "{} at {hi}", k.key);
        assert!(!out_of_range(&k.key, lo, integer), "{} at {lo}", k.key);
        ranges += 1;
    }
    assert!(ranges > 150, "{ranges}");
}

/// The help of `--set` in `cabin CMD --help`.
fn set_help(cmd: &str) -> String {
    let d = tmp(&format!("help-{cmd}"));
    let o = cabin(&d, &[cmd, "--help"]);
    let _ = std::fs::remove_dir_all(&d);
    let text = String::from_utf8(o.stdout).unwrap();
    let mut lines = text
        .lines()
        .skip_while(|l| !l.trim_start().starts_with("--set"));
    let mut out = String::new();
    if let Some(first) = lines.next() {
        out.push_str(first);
        for l in lines.take_while(|l| !l.trim_start().starts_with('-')) {
            out.push(' ');
            out.push_str(l.trim());
        }
    }
    out
}

#[test]
fn set_help_says_where_each_command_puts_it() {
    for (cmd, says, not) in [
        ("play", "--script", "variant"),
        ("tui", "session", "variant"),
        ("compare", "variant", "--grid"),
        ("sweep", "--grid", "variant"),
        ("procedure", "soak", "variant"),
    ] {
        let h = set_help(cmd);
        assert!(h.contains(says) && h.contains("cabin keys"), "{cmd}: {h}");
        assert!(!h.contains(not), "{cmd}: {h}");
    }
    assert_eq!(set_help("validate"), "");
}

/// Issue 23, item 3, through the real binary: pairs of values each allowed that cannot run
/// together are refused before the run (exit 2, nothing written), by the key the user set and
/// with what to change; and `cabin keys` lists these constraints. Before, `cabin.t_init_c`
/// above the boiling point at a low `ambient.p_pa` started a run that failed, and
/// `--set hvac.cop_min=20` was answered "hvac.cop_max = 6 is out of range (allowed 20 to 20)".
#[test]
fn joint_constraints_are_listed_and_name_the_key_set() {
    let d = tmp("joint");
    let cases: [(&[&str], &[&str]); 6] = [
        (
            &["cabin.t_init_c=90", "ambient.p_pa=50000"],
            &[
                "--set cabin.t_init_c=90: cabin.t_init_c = 90",
                "81.3 °C",
                "below 81.3",
            ],
        ),
        (
            &["ambient.p_pa=50000", "cabin.t_init_c=100"],
            &[
                "cabin.t_init_c = 100 is out of range (allowed -50 to 99)",
                "boiling",
            ],
        ),
        (
            &["hvac.cop_min=20"],
            &[
                "--set hvac.cop_min=20: hvac.cop_min = 20 is too high",
                "at most 6",
            ],
        ),
        (
            &["hvac.fan_max_kg_s=0.05"],
            &[
                "--set hvac.fan_max_kg_s=0.05: hvac.fan_max_kg_s",
                "at least 0.06",
            ],
        ),
        (
            &["surfaces.windshield.transmissivity=0.8"],
            &["windshield.transmissivity = 0.8", "at most 0.7"],
        ),
        (
            &["hvac.fan_kg_s=0.2"],
            &["hvac.fan_kg_s = 0.2 is out of range (allowed 0 to hvac.fan_max_kg_s (0.15))"],
        ),
    ];
    for (sets, wanted) in cases {
        let out = d.join("t.csv");
        let mut args = vec![
            "play",
            "--cycle",
            "lap",
            "-q",
            "--out",
            out.to_str().unwrap(),
        ];
        for s in sets {
            args.extend(["--set", s]);
        }
        let o = cabin(&d, &args);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{sets:?}: {err}");
        for w in wanted {
            assert!(err.contains(w), "{sets:?}: wanted {w:?} in {err}");
        }
        assert!(
            !err.contains("allowed 20 to 20") && err.lines().count() == 1,
            "{err}"
        );
        assert!(!out.exists(), "{sets:?} wrote the trace");
    }
    // A value set in a config file is named with its file and line.
    let cfg = d.join("c.toml");
    std::fs::write(&cfg, "[hvac]\ncop_min = 20.0\n").unwrap();
    let o = cabin(
        &d,
        &[
            "play",
            "--cycle",
            "lap",
            "-q",
            "--config",
            cfg.to_str().unwrap(),
        ],
    );
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("c.toml: line 2: hvac.cop_min = 20 is too high"),
        "{err}"
    );
    // The listing says so before anyone tries.
    let o = cabin(&d, &["keys"]);
    let text = String::from_utf8(o.stdout).unwrap();
    for rule in [
        "hvac.fan_kg_s ≤ hvac.fan_max_kg_s",
        "hvac.cop_max ≥ hvac.cop_min",
        "control.fan_full_dt_k ≥ control.fan_low_dt_k + 0.1",
        "surfaces.windshield.absorptivity + transmissivity at most 1",
        "cabin.t_init_c below the boiling point of water at ambient.p_pa",
    ] {
        assert!(text.contains(rule), "{rule}");
    }
    let _ = std::fs::remove_dir_all(&d);
}

/// A bound that is another key's value follows that key: with that key moved so as to widen
/// the range, a value beyond the old bound but inside the new one is taken, and one beyond
/// the new bound refused. Catches a table row whose bound names a key the check does not
/// read, and a getter that reads another field than its key's.
#[test]
fn a_bound_that_is_a_key_moves_with_it() {
    let mut moved = 0;
    for k in cabin::cli::keys() {
        let Allowed::Range { lo, hi } = &k.allowed else {
            continue;
        };
        for (b, low) in [(lo, true), (hi, false)] {
            let cabin::cli::Bound::Key { key, offset, value } = b else {
                continue;
            };
            // Outward: down for a lower bound, up for an upper one.
            let out = if low { -1.0 } else { 1.0 };
            let d = (value.abs() * 0.1).max(0.01);
            let build = |v: f64| {
                let mut c = ConfigBuilder::new();
                c.set(&format!("{key}={:e}", value - offset + out * d))
                    .unwrap();
                c.set(&format!("{}={v:e}", k.key)).unwrap();
                c.build()
            };
            // (Unless a third key's constraint refuses it: then that key is named.)
            if let Err(e) = build(value + out * d / 2.0) {
                let third = e
                    .split([' ', ',', ';', '(', ')', '=', ':'])
                    .any(|w| w.contains('.') && w != k.key && w != key && w.contains('_'));
                assert!(third, "{}: {e}", k.key);
            }
            let e = build(value + out * d * 1.5).unwrap_err();
            assert!(
                e.contains(&k.key) && e.contains(key.as_str()),
                "{}: {e}",
                k.key
            );
            moved += 1;
        }
    }
    assert!(moved >= 8, "{moved}");
}

/// docs/keys.md is the key tables' (a regression pin of the generated text: rewritten with
/// `CABIN_BLESS=1` when a key changes).
#[test]
fn the_docs_key_table_is_the_tables() {
    let want = cabin::cli::markdown();
    if std::env::var_os("CABIN_BLESS").is_some() {
        std::fs::write("docs/keys.md", &want).unwrap();
    }
    let have = std::fs::read_to_string("docs/keys.md").unwrap_or_default();
    assert!(
        have == want,
        "docs/keys.md is not what the key tables say: CABIN_BLESS=1 rewrites it"
    );
}

#[test]
fn a_prefix_that_names_nothing_is_an_error_and_the_presets_are_found_by_name() {
    // `cabin keys hvac.fanspeed` (a typo) used to print an empty table with exit 0.
    let d = tmp("keysnone");
    let o = cabin(&d, &["keys", "hvac.fanspeed"]);
    crate::common::fails_with(&o, &["no key starts with `hvac.fanspeed`", "hvac, "]);
    assert!(o.stdout.is_empty());
    // A prefix of keys lists them (and no other); `climates` and `procedures` (the help
    // names both) list the presets, without an empty key table above them.
    let o = cabin(&d, &["keys", "hvac.fan"]);
    assert!(o.status.success());
    let text = String::from_utf8_lossy(&o.stdout);
    assert_eq!(
        listed(&text),
        ["hvac.fan_kg_s", "hvac.fan_max_kg_s"]
            .map(String::from)
            .into()
    );
    // Each the one it names (userpass7 #10: both printed both).
    for (p, want, not) in [
        ("climates", "phoenix_july", "1800 s soak"),
        ("procedures", "1800 s soak", "phoenix_july"),
    ] {
        let o = cabin(&d, &["keys", p]);
        let text = String::from_utf8_lossy(&o.stdout);
        assert!(o.status.success() && text.contains(want), "{p}: {text}");
        assert!(!text.contains(not), "{p}: {text}");
        assert!(!text.contains("key default unit allowed"), "{p}: {text}");
    }
    let _ = std::fs::remove_dir_all(&d);
}
