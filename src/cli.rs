//! What the command line says about settings: every key a config file and `--set` take, with
//! its unit, what it allows and its default (`cabin keys`); the climate presets and the
//! procedures; and what `--set` does in each command.
//!
//! Nothing here is a copy that could drift: the keys, their ranges, choices and meanings are
//! the key tables' (`config::key_rows`), which the checks read too; a unit follows the key's
//! name (units are in the names); a default is the defaults' own.

use crate::config::{Config, RowKind, flatten, joint_rows, key_rows};
use crate::schema::Lim;
use std::fmt::Write;

/// `--set`'s help for each command: where its values go among the command's own settings.
pub mod set_help {
    pub const PLAY: &str = "Override one key, e.g. `--set ambient.t_c=35`; repeatable, the \
        last wins; applied after the --config files and the --climate preset, before the \
        --script's timed changes. \
        `cabin keys` lists every key with its unit, range and default";
    pub const TUI: &str = "Override one key, e.g. `--set ambient.t_c=35`; repeatable, the \
        last wins; applied after the --config files and the --climate preset, as the session \
        starts (the dashboard \
        changes what it shows from there). `cabin keys` lists every key";
    pub const COMPARE: &str = "Override one key for every variant, e.g. `--set ambient.t_c=35`; \
        repeatable; applied after the --config files and the --climate preset, before each \
        variant's own --a/--b/\
        --variant settings (which win). `cabin keys` lists every key";
    pub const SWEEP: &str = "Override one key for every run, e.g. `--set control.mode=auto`; \
        repeatable; applied after the --config files and the run's --climate preset (as in \
        play), before its --grid values (which win: grid a key rather than set it). `cabin \
        keys` lists every key";
    pub const PROCEDURE: &str = "Override one key for both runs, e.g. `--set \
        vehicle.powertrain=ev`; repeatable; applied after the procedure's test-cell climate, \
        its warm engine and 22 °C set-point, and the --config files. control.mode stays the \
        procedure's (off through the soak, then auto in both runs, the AC-off one with the \
        compressor off). `cabin keys` lists every key";
}

/// One settable key.
#[derive(Debug, Clone, PartialEq)]
pub struct Key {
    /// Dotted, as `--set` takes it.
    pub key: String,
    /// From the name's suffix (`_c` °C, `_kg_s` kg/s, …); empty when the name has none.
    pub unit: &'static str,
    pub allowed: Allowed,
    /// As TOML writes it; `None` for a key without a default (absent: derived).
    pub default: Option<String>,
    /// The shipped config.toml's comment on the key.
    pub note: String,
}

/// What a key takes.
#[derive(Debug, Clone, PartialEq)]
pub enum Allowed {
    /// A number from `lo` to `hi`, both included.
    Range {
        lo: Bound,
        hi: Bound,
    },
    /// A number the checks put no range on.
    Number,
    /// One of these words.
    OneOf(Vec<String>),
    Bool,
    /// A list (its form as the default shows it).
    List,
    /// Text, as the check describes it.
    Text(String),
}

/// A range's end: a number, or another key's value plus an offset (`value`: the bound with
/// the defaults).
#[derive(Debug, Clone, PartialEq)]
pub enum Bound {
    Fixed(f64),
    Key {
        key: String,
        offset: f64,
        value: f64,
    },
}

impl Bound {
    /// The bound with the defaults.
    pub fn value(&self) -> f64 {
        match self {
            Bound::Fixed(v) | Bound::Key { value: v, .. } => *v,
        }
    }
}

impl std::fmt::Display for Bound {
    fn fmt(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        let n = crate::report::sweep::number;
        match self {
            Bound::Fixed(v) => f.write_str(&n(*v)),
            Bound::Key { key, offset, value } if *offset == 0.0 => {
                write!(f, "{key} ({})", n(*value))
            }
            Bound::Key { key, offset, value } => {
                let sign = if *offset > 0.0 { '+' } else { '−' };
                write!(f, "{key} {sign} {} ({})", n(offset.abs()), n(*value))
            }
        }
    }
}

impl std::fmt::Display for Allowed {
    fn fmt(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        match self {
            Allowed::Range { lo, hi } => write!(f, "{lo} to {hi}"),
            Allowed::Number => f.write_str("any number"),
            Allowed::OneOf(w) => f.write_str(&w.join(" | ")),
            Allowed::Bool => f.write_str("true | false"),
            Allowed::List => f.write_str("a list"),
            Allowed::Text(t) => f.write_str(t),
        }
    }
}

pub use crate::schema::unit_of;

/// Every key a config file and `--set` take (but the two open families, `tui.keys.ACTION`
/// and `climates.NAME.KEY`, which [`listing`] describes), in the shipped config.toml's
/// order, as the key tables declare them ([`crate::config::key_rows`]).
pub fn keys() -> Vec<Key> {
    let mut defaults = Vec::new();
    flatten("", &Config::default_table(), &mut defaults);
    key_rows()
        .into_iter()
        .map(|r| {
            let default = defaults
                .iter()
                .find(|(k, _)| *k == r.key)
                .map(|(_, v)| v.to_string());
            let bound = |l: Lim, value: f64| match l {
                Lim::At(v) => Bound::Fixed(v),
                Lim::Key { key, plus } => Bound::Key {
                    key: key.to_string(),
                    offset: plus,
                    value,
                },
            };
            let allowed = match r.kind {
                RowKind::Num { lo, hi, at, .. } => Allowed::Range {
                    lo: bound(lo, at.0),
                    hi: bound(hi, at.1),
                },
                RowKind::Bool => Allowed::Bool,
                RowKind::Choice(w) => Allowed::OneOf(w.iter().map(|w| w.to_string()).collect()),
                RowKind::List(_) => Allowed::List,
                RowKind::Text(t) => Allowed::Text(t.to_string()),
            };
            Key {
                unit: r.unit,
                allowed,
                default,
                note: r.meaning.to_string(),
                key: r.key,
            }
        })
        .collect()
}

/// The constraints between keys, as `cabin keys` lists them: each bound that is another key
/// (`hvac.fan_kg_s ≤ hvac.fan_max_kg_s`), then the joint rules; with the keys each reads.
pub fn constraints() -> Vec<(Vec<String>, String)> {
    let mut out = Vec::new();
    for r in key_rows() {
        let RowKind::Num { lo, hi, .. } = r.kind else {
            continue;
        };
        for (l, sign) in [(lo, '≥'), (hi, '≤')] {
            if let Lim::Key { key, plus } = l {
                let plus = match plus {
                    0.0 => String::new(),
                    d if d > 0.0 => format!(" + {d}"),
                    d => format!(" − {}", -d),
                };
                out.push((
                    vec![r.key.clone(), key.to_string()],
                    format!("{} {sign} {key}{plus}", r.key),
                ));
            }
        }
    }
    out.extend(joint_rows());
    out
}

/// `cabin keys [PREFIX]`: the keys (those starting with `prefix`), then the climates and
/// the procedures.
pub fn listing(prefix: Option<&str>) -> Result<String, String> {
    let all = keys();
    let keys: Vec<Key> = all
        .iter()
        .filter(|k| prefix.is_none_or(|p| k.key.starts_with(p)))
        .cloned()
        .collect();
    let rules: Vec<String> = constraints()
        .into_iter()
        .filter(|(keys, _)| prefix.is_none_or(|p| keys.iter().any(|k| k.starts_with(p))))
        .map(|(_, rule)| rule)
        .collect();
    let tui_keys = prefix.is_none_or(|p| "tui.keys".starts_with(p) || p.starts_with("tui.keys"));
    // `cabin keys climates` the climates, `procedures` the procedures (userpass7 #10: each
    // printed both).
    let names = |s: &str| prefix.is_none_or(|p| s.starts_with(p) || p.starts_with(s));
    let (climates, procedures) = (names("climates"), names("procedures"));
    let presets = climates || procedures;
    if let Some(p) = prefix
        && keys.is_empty()
        && rules.is_empty()
        && !tui_keys
        && !presets
    {
        // A typo lists nothing: say so rather than print an empty table with exit 0.
        let mut sections: Vec<&str> = all
            .iter()
            .map(|k| k.key.split('.').next().unwrap_or(""))
            .chain(["climates", "procedures", "tui.keys"])
            .collect();
        sections.sort_unstable();
        sections.dedup();
        return Err(format!(
            "cabin keys {p}: no key starts with `{p}` (the sections: {})",
            sections.join(", ")
        ));
    }
    let mut o = String::from(
        "Every key a config file ([section] key = value) and --set KEY=VALUE take: its default, \
         its unit (from its name) and what it allows (the ranges its checks enforce; a bound \
         may be another key's value), with config.toml's note below.\n",
    );
    if !keys.is_empty() {
        key_table(&mut o, &keys);
    }
    if !rules.is_empty() {
        let _ = writeln!(
            o,
            "\nConstraints between keys, checked before a run (an error names the key you set \
             and what to change):"
        );
        for r in rules {
            let _ = writeln!(o, "    {r}");
        }
    }
    if tui_keys {
        let actions: Vec<&str> = crate::tui::keymap::TABLE.iter().map(|t| t.1).collect();
        let _ = writeln!(
            o,
            "[tui.keys]\n  ACTION = [\"KEY\", ...]: the workbench's keys for an action, one of: {}",
            actions.join(", ")
        );
    }
    if climates {
        climate_list(&mut o);
    }
    if procedures {
        procedure_list(&mut o);
    }
    Ok(o)
}

/// `s` padded with spaces to `w` characters.
fn pad(s: &str, w: usize) -> String {
    format!("{s}{}", " ".repeat(w.saturating_sub(s.chars().count())))
}

/// The keys' table: a header, then each key under its `[section]` with its default, unit,
/// what it allows and config.toml's note, in columns as wide as the longest (capped).
fn key_table(o: &mut String, keys: &[Key]) {
    let width =
        |f: &dyn Fn(&Key) -> usize, cap: usize| keys.iter().map(f).max().unwrap_or(0).min(cap);
    let kw = width(&|k| k.key.chars().count(), 40).max(3);
    let dw = width(
        &|k| k.default.as_deref().map_or(4, |d| d.chars().count()),
        12,
    )
    .max(7);
    let uw = width(&|k| k.unit.chars().count(), 10).max(4);
    let _ = writeln!(
        o,
        "\n  {} {} {} allowed",
        pad("key", kw),
        pad("default", dw),
        pad("unit", uw)
    );
    let mut section = None;
    for k in keys {
        let sec = k.key.rsplit_once('.').map(|s| s.0).unwrap_or("");
        if section != Some(sec) {
            let _ = writeln!(o, "[{sec}]");
            section = Some(sec);
        }
        let default = k.default.as_deref().unwrap_or("none");
        let _ = writeln!(
            o,
            "  {} {} {} {}",
            pad(&k.key, kw),
            pad(default, dw),
            pad(k.unit, uw),
            k.allowed
        );
        let note = match (&k.default, k.note.is_empty()) {
            (None, true) => "no default: derived when absent",
            _ => &k.note,
        };
        if !note.is_empty() {
            let _ = writeln!(o, "      {note}");
        }
    }
}

/// The shipped climates, each as the `KEY=VALUE`s it sets.
fn climate_list(o: &mut String) {
    let _ = writeln!(
        o,
        "\nClimates: `--climate NAME` in play, tui, compare and sweep, `climate=NAME` in \
         validation cases; add your \
         own as [climates.NAME] in a config file, any of the keys above."
    );
    let cfg = Config::default();
    let nw = cfg.climates.keys().map(|n| n.len()).max().unwrap_or(8);
    for (name, table) in &cfg.climates {
        let mut leaves = Vec::new();
        flatten("", table, &mut leaves);
        let sets: Vec<String> = leaves.iter().map(|(k, v)| format!("{k}={v}")).collect();
        let _ = writeln!(o, "  {} {}", pad(name, nw), sets.join(" "));
    }
}

/// The procedures, their names padded as the climates' are (one column when both print).
fn procedure_list(o: &mut String) {
    let nw = Config::default()
        .climates
        .keys()
        .map(|n| n.len())
        .max()
        .unwrap_or(8);
    let _ = writeln!(
        o,
        "\nProcedures: `cabin procedure NAME`, AC on against AC off."
    );
    for p in &crate::procedure::PROCEDURES {
        let _ = writeln!(
            o,
            "  {} climate {}, {:.0} s soak, then {}",
            pad(p.name, nw),
            p.climate,
            p.soak_s,
            p.drive
        );
    }
}

/// docs/keys.md: every key as a Markdown table (key, default, unit, allowed, meaning), then
/// the constraints between keys, from the same tables as `cabin keys` (a test holds the file
/// to it; `CABIN_BLESS=1` rewrites it).
pub fn markdown() -> String {
    let mut o = String::from(
        "# Keys\n\nEvery key a config file (`[section] key = value`) and `--set KEY=VALUE` \
         take, generated from the key tables (`src/physics/params.rs` for the model, \
         `src/engine.rs` for the run, `src/config.rs` for the application) that the checks, \
         `cabin keys` and the workbench's dials read. A bound may be another key's value \
         (its value with the defaults in brackets). Do not edit by hand: \
         `CABIN_BLESS=1 cargo test --release --no-default-features keys::` rewrites it.\n",
    );
    let cell = |s: &str| s.replace('|', "\\|");
    let mut section = None;
    for k in keys() {
        let sec = k
            .key
            .rsplit_once('.')
            .map(|s| s.0)
            .unwrap_or("")
            .to_string();
        if section.as_ref() != Some(&sec) {
            let _ = write!(
                o,
                "\n## [{sec}]\n\n| key | default | unit | allowed | meaning |\n|---|---|---|---|---|\n"
            );
            section = Some(sec);
        }
        let _ = writeln!(
            o,
            "| `{}` | {} | {} | {} | {} |",
            k.key,
            cell(k.default.as_deref().unwrap_or("none (derived)")),
            k.unit,
            cell(&k.allowed.to_string()),
            cell(&k.note)
        );
    }
    o.push_str("\n## Constraints between keys\n\nChecked before a run; an error names the key you set and what to change.\n\n");
    for (_, rule) in constraints() {
        let _ = writeln!(o, "- {rule}");
    }
    o
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ranges_and_choices_are_the_checks() {
        let keys = keys();
        let get = |k: &str| {
            keys.iter()
                .find(|x| x.key == k)
                .unwrap_or_else(|| panic!("{k}"))
        };
        // The numbers of ambient's check (physics/cabin.rs): −40 to 55 °C.
        assert_eq!(
            get("ambient.t_c").allowed,
            Allowed::Range {
                lo: Bound::Fixed(-40.0),
                hi: Bound::Fixed(55.0)
            }
        );
        assert_eq!(get("ambient.t_c").default.as_deref(), Some("30.0"));
        // A bound that is another key's value says so.
        assert_eq!(
            get("hvac.fan_kg_s").allowed,
            Allowed::Range {
                lo: Bound::Fixed(0.0),
                hi: Bound::Key {
                    key: "hvac.fan_max_kg_s".into(),
                    offset: 0.0,
                    value: 0.15
                }
            }
        );
        match &get("hvac.cop_max").allowed {
            Allowed::Range { lo, .. } => {
                assert!(
                    matches!(lo, Bound::Key { key, .. } if key == "hvac.cop_min"),
                    "{lo}"
                )
            }
            a => panic!("{a:?}"),
        }
        // Across sections, and with an offset.
        assert_eq!(
            get("control.fan_max_kg_s").allowed.to_string(),
            "control.fan_min_kg_s (0.02) to hvac.fan_max_kg_s (0.15)"
        );
        assert_eq!(
            get("control.fan_full_dt_k").allowed.to_string(),
            "control.fan_low_dt_k + 0.1 (2.1) to 100"
        );
        // A bound that only happens to equal a neighbour's default does not.
        match &get("surfaces.roof.absorptivity").allowed {
            Allowed::Range { lo, hi } => {
                assert_eq!((lo, hi), (&Bound::Fixed(0.0), &Bound::Fixed(1.0)))
            }
            a => panic!("{a:?}"),
        }
        match &get("control.mode").allowed {
            Allowed::OneOf(w) => {
                for m in ["manual", "auto", "ideal", "off"] {
                    assert!(w.iter().any(|x| x == m), "{w:?}");
                }
            }
            a => panic!("{a:?}"),
        }
        // A whole number's range.
        assert_eq!(
            get("sun.day_of_year").allowed,
            Allowed::Range {
                lo: Bound::Fixed(1.0),
                hi: Bound::Fixed(366.0)
            }
        );
        assert_eq!(get("hvac.ac").allowed, Allowed::Bool);
        assert!(get("cabin.t_init_c").default.is_none());
        assert!(matches!(
            get("cabin.t_init_c").allowed,
            Allowed::Range { .. }
        ));
        assert!(get("sim.dt_s").note.contains("engine step"));
    }
}

/// The candidate closest to `word` by edits (insert, delete, change, swap two neighbours),
/// when it is close enough to be a typo of it: at most a third of its letters, at least one.
pub fn nearest<'a>(word: &str, candidates: impl IntoIterator<Item = &'a str>) -> Option<&'a str> {
    let most = (word.chars().count() / 3).max(1);
    candidates
        .into_iter()
        .map(|c| (edits(word, c), c))
        .filter(|(d, _)| *d <= most)
        .min_by_key(|(d, _)| *d)
        .map(|(_, c)| c)
}

/// Edits from `a` to `b`: inserts, deletes, changes and swaps of neighbours (optimal string
/// alignment), by characters.
fn edits(a: &str, b: &str) -> usize {
    let a: Vec<char> = a.chars().collect();
    let b: Vec<char> = b.chars().collect();
    let w = b.len() + 1;
    let mut d = vec![0usize; (a.len() + 1) * w];
    for i in 0..=a.len() {
        for j in 0..=b.len() {
            d[i * w + j] = if i == 0 || j == 0 {
                i + j
            } else {
                let change = usize::from(a[i - 1] != b[j - 1]);
                let mut best = (d[(i - 1) * w + j] + 1)
                    .min(d[i * w + j - 1] + 1)
                    .min(d[(i - 1) * w + j - 1] + change);
                if i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1] {
                    best = best.min(d[(i - 2) * w + j - 2] + 1);
                }
                best
            };
        }
    }
    d[a.len() * w + b.len()]
}

#[cfg(test)]
mod nearest_tests {
    use super::*;

    #[test]
    fn typos_find_their_word() {
        let live = crate::settings::LIVE_KEYS;
        assert_eq!(nearest("hvac.recric", live), Some("hvac.recirc"));
        assert_eq!(nearest("hvac.fan_kg", live), Some("hvac.fan_kg_s"));
        assert_eq!(nearest("contrl.mode", live), Some("control.mode"));
        assert_eq!(nearest("vehicle.mass_kg", live), None);
        assert_eq!(
            nearest("phoenix_juli", ["phoenix_july", "mild_spring"]),
            Some("phoenix_july")
        );
        assert_eq!(edits("ab", "ba"), 1);
        assert_eq!(edits("kitten", "sitting"), 3);
        assert_eq!(edits("", "abc"), 3);
    }
}
