//! What the command line says about settings: every key a config file and `--set` take, with
//! its unit, what it allows and its default (`cabin keys`); the climate presets and the
//! procedures; and what `--set` does in each command.
//!
//! Nothing here is a copy that could drift: the keys are the defaults' own (and the optional
//! ones the config knows), a range is what the checks answer for a value far outside it, a
//! choice what the config answers for an unknown word, a unit follows the key's name (units
//! are in the names), a note is the shipped config.toml's comment on that key.

use crate::config::{Config, ConfigBuilder, DEFAULT_CONFIG_TOML, OPTIONAL_KEYS, flatten};
use std::fmt::Write;
use toml::Value;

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
        repeatable; applied after the --config files, before the run's --climate preset and \
        its --grid values (which win: grid a key rather than set it). `cabin keys` lists \
        every key";
    pub const PROCEDURE: &str = "Override one key for both runs, e.g. `--set \
        vehicle.powertrain=ev`; repeatable; applied after the procedure's test-cell climate, \
        its warm engine and 22 °C set-point, and the --config files. control.mode stays the \
        procedure's (off through the soak, then auto or off). `cabin keys` lists every key";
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

/// Units by the suffix of a key's last part, the longest suffix that matches winning.
const UNITS: [(&str, &str); 42] = [
    ("c", "°C"),
    ("k", "K"),
    ("s", "s"),
    ("h", "h"),
    ("deg", "°"),
    ("kmh", "km/h"),
    ("mps", "m/s"),
    ("m_s", "m/s"),
    ("mps2", "m/s²"),
    ("deg_per_mps2", "°/(m/s²)"),
    ("m", "m"),
    ("m2", "m²"),
    ("m3", "m³"),
    ("m2_s", "m²/s"),
    ("kg", "kg"),
    ("kg_s", "kg/s"),
    ("kg_m3", "kg/m³"),
    ("kg_l", "kg/L"),
    ("g_s", "g/s"),
    ("g_m2", "g/m²"),
    ("w", "W"),
    ("w_k", "W/K"),
    ("w_kg", "W/kg"),
    ("w_m2", "W/m²"),
    ("w_m2k", "W/(m²·K)"),
    ("w_mk", "W/(m·K)"),
    ("j_k", "J/K"),
    ("j_kg", "J/kg"),
    ("j_kgk", "J/(kg·K)"),
    ("pa", "Pa"),
    ("ppm", "ppm"),
    ("hz", "Hz"),
    ("rpm", "rpm"),
    ("per_k", "1/K"),
    ("per_k_s", "1/(K·s)"),
    ("m_per_kn", "m/kN"),
    ("tenths", "tenths"),
    ("pct", "%"),
    ("met", "met"),
    ("kwh", "kWh"),
    ("l", "L"),
    ("kn", "kN"),
];

/// A key's unit from its name: `t_c` °C, `fan_kg_s` kg/s, `work_met` met; "" without one.
pub fn unit_of(key: &str) -> &'static str {
    let leaf = key.rsplit('.').next().unwrap_or(key);
    UNITS
        .iter()
        .filter(|(suffix, _)| {
            leaf == *suffix
                || leaf
                    .strip_suffix(suffix)
                    .is_some_and(|head| head.ends_with('_'))
        })
        .max_by_key(|(suffix, _)| suffix.len())
        .map(|(_, u)| *u)
        .unwrap_or("")
}

/// A config from the defaults with `sets` (`KEY=VALUE`) over them, as `--set` builds it.
fn try_build(sets: &[(&str, &Value)]) -> Result<Config, String> {
    let mut b = ConfigBuilder::new();
    for (k, v) in sets {
        b.set(&format!("{k}={v}"))?;
    }
    b.build()
}

/// The range the checks give for `key` (with `others` set too), from the error for a value
/// far above any (a whole number for a key that takes one).
fn range_of(key: &str, others: &[(&str, &Value)]) -> Option<(f64, f64)> {
    let huge = [Value::Float(1e300), Value::Integer(i64::from(u32::MAX))];
    huge.iter().find_map(|h| {
        let mut sets = others.to_vec();
        sets.push((key, h));
        let e = try_build(&sets).err()?;
        // Only an error about this key says its range (another's would name that one).
        let own = &e[e.find(&format!("{key} = "))?..];
        crate::check::allowed_range(own)
    })
}

/// Words in backticks after "expected" in a config error: the choices serde lists.
fn choices(e: &str) -> Vec<String> {
    let Some(i) = e.find("expected") else {
        return Vec::new();
    };
    e[i..]
        .split('`')
        .skip(1)
        .step_by(2)
        .map(str::to_string)
        .collect()
}

/// What `key` takes, found by asking the config as `--set` would; a number's range with
/// fixed bounds here (see [`follows`]).
fn allowed_of(key: &str, default: Option<&Value>) -> Allowed {
    match default {
        Some(Value::Boolean(_)) => Allowed::Bool,
        Some(Value::Array(_)) => Allowed::List,
        Some(Value::String(_)) => {
            let probe = Value::String("?".into());
            match try_build(&[(key, &probe)]) {
                Ok(_) => Allowed::Text("text".into()),
                Err(e) => {
                    let words = choices(&e);
                    if words.is_empty() {
                        // A check of its own: its words say what it takes.
                        let hint = e.rsplit(": ").next().unwrap_or(&e);
                        Allowed::Text(hint.strip_prefix("expected ").unwrap_or(hint).into())
                    } else {
                        Allowed::OneOf(words)
                    }
                }
            }
        }
        _ => match range_of(key, &[]) {
            Some((lo, hi)) => Allowed::Range {
                lo: Bound::Fixed(lo),
                hi: Bound::Fixed(hi),
            },
            None => Allowed::Number,
        },
    }
}

/// A number key as [`follows`] moves it: its default and its own range.
struct Movable {
    key: String,
    unit: &'static str,
    default: f64,
    range: (f64, f64),
}

impl Movable {
    /// Its value nudged inward from its default by a millionth: inside its own range, and
    /// too little to trip another key's check that its default only just passes.
    fn moved(&self) -> f64 {
        let step = 1e-6 * (self.default.abs() + 1e-3);
        if self.default + step <= self.range.1 {
            self.default + step
        } else {
            self.default - step
        }
    }
}

/// The bounds of `key`'s range that are another key's value (`hvac.fan_kg_s` up to
/// `hvac.fan_max_kg_s`, `control.fan_full_dt_k` from `control.fan_low_dt_k` + 0.1): moving
/// that key moves the bound by as much. The candidates are the keys of the same unit (of
/// the same section when unitless); nudged all at once first, one by one only when a
/// bound moves.
fn follows(key: &str, (lo, hi): (f64, f64), movable: &[Movable]) -> (Bound, Bound) {
    let unit = unit_of(key);
    let section = |k: &str| k.rsplit_once('.').map(|s| s.0).unwrap_or("").to_string();
    let candidates: Vec<(&Movable, Value)> = movable
        .iter()
        .filter(|m| m.key != key && m.unit == unit)
        .filter(|m| !unit.is_empty() || section(&m.key) == section(key))
        .map(|m| (m, Value::Float(m.moved())))
        .filter(|(m, v)| v.as_float() != Some(m.default))
        .collect();
    let all: Vec<(&str, &Value)> = candidates
        .iter()
        .map(|(m, v)| (m.key.as_str(), v))
        .collect();
    let fixed = (Bound::Fixed(lo), Bound::Fixed(hi));
    if all.is_empty() || range_of(key, &all) == Some((lo, hi)) {
        return fixed;
    }
    let (mut low, mut high) = fixed;
    for (m, v) in &candidates {
        let Some((lo2, hi2)) = range_of(key, &[(m.key.as_str(), v)]) else {
            continue;
        };
        let moved = m.moved();
        let follow = |was: f64, now: f64| {
            let offset = was - m.default;
            let offset = if offset.abs() <= 1e-12 * (1.0 + was.abs()) {
                0.0
            } else {
                offset
            };
            let tracks = (now - (moved + offset)).abs() <= 1e-3 * (moved - m.default).abs();
            (now != was && tracks).then(|| Bound::Key {
                key: m.key.clone(),
                offset,
                value: was,
            })
        };
        if let Some(b) = follow(lo, lo2) {
            low = b;
        }
        if let Some(b) = follow(hi, hi2) {
            high = b;
        }
    }
    (low, high)
}

/// The comment config.toml gives each key (on its line, or on a commented-out line for a
/// key without a default).
fn notes() -> Vec<(String, String)> {
    let mut section = String::new();
    let mut out = Vec::new();
    for raw in DEFAULT_CONFIG_TOML.lines() {
        let line = raw.trim();
        if let Some(head) = line.strip_prefix('[') {
            // `[sun]   # a comment`
            section = head.split(']').next().unwrap_or("").trim().to_string();
            continue;
        }
        let line = line.strip_prefix('#').map(str::trim).unwrap_or(line);
        let Some((k, rest)) = line.split_once('=') else {
            continue;
        };
        let k = k.trim();
        if k.is_empty() || k.contains(' ') {
            continue;
        }
        let note = rest.split_once('#').map(|n| n.1.trim()).unwrap_or("");
        let full = if section.is_empty() {
            k.to_string()
        } else {
            format!("{section}.{k}")
        };
        out.push((full, note.to_string()));
    }
    out
}

/// Every key a config file and `--set` take (but the two open families, `tui.keys.ACTION`
/// and `climates.NAME.KEY`, which [`listing`] describes), in the shipped config.toml's
/// order.
pub fn keys() -> Vec<Key> {
    let mut defaults = Vec::new();
    flatten("", &Config::default_table(), &mut defaults);
    defaults.retain(|(k, _)| !k.starts_with("climates.") && !k.starts_with("tui.keys."));
    let mut names: Vec<(String, Option<Value>)> = defaults
        .into_iter()
        .map(|(k, v)| (k, Some(v)))
        .chain(OPTIONAL_KEYS.iter().map(|k| (k.to_string(), None)))
        .collect();
    let notes = notes();
    let place = |k: &str| notes.iter().position(|(n, _)| n == k).unwrap_or(usize::MAX);
    names.sort_by_key(|(k, _)| place(k));
    let mut keys: Vec<Key> = names
        .into_iter()
        .map(|(key, default)| Key {
            unit: unit_of(&key),
            allowed: allowed_of(&key, default.as_ref()),
            default: default.as_ref().map(Value::to_string),
            note: notes
                .iter()
                .find(|(k, _)| *k == key)
                .map(|(_, n)| n.clone())
                .unwrap_or_default(),
            key,
        })
        .collect();
    // The bounds that follow other keys, among the numbers with a default and a range.
    let movable: Vec<Movable> = keys
        .iter()
        .filter_map(|k| match (&k.allowed, k.default.as_deref()) {
            // Whole numbers (a day, a count) are not moved by halves.
            (Allowed::Range { lo, hi }, Some(d)) if d.parse::<i64>().is_err() => Some(Movable {
                key: k.key.clone(),
                unit: k.unit,
                default: d.parse().ok()?,
                range: (lo.value(), hi.value()),
            }),
            _ => None,
        })
        .collect();
    for k in &mut keys {
        if let Allowed::Range { lo, hi } = &k.allowed {
            let (lo, hi) = follows(&k.key, (lo.value(), hi.value()), &movable);
            k.allowed = Allowed::Range { lo, hi };
        }
    }
    keys
}

/// `cabin keys [PREFIX]`: the keys (those starting with `prefix`), then the climates and
/// the procedures.
pub fn listing(prefix: Option<&str>) -> String {
    let keys: Vec<Key> = keys()
        .into_iter()
        .filter(|k| prefix.is_none_or(|p| k.key.starts_with(p)))
        .collect();
    let mut o = String::from(
        "Every key a config file ([section] key = value) and --set KEY=VALUE take: its default, \
         its unit (from its name) and what it allows (the ranges its checks enforce; a bound \
         may be another key's value), with config.toml's note below.\n",
    );
    let width =
        |f: &dyn Fn(&Key) -> usize, cap: usize| keys.iter().map(f).max().unwrap_or(0).min(cap);
    let kw = width(&|k| k.key.chars().count(), 40).max(3);
    let dw = width(
        &|k| k.default.as_deref().map_or(4, |d| d.chars().count()),
        12,
    )
    .max(7);
    let uw = width(&|k| k.unit.chars().count(), 10).max(4);
    let pad = |s: &str, w: usize| format!("{s}{}", " ".repeat(w.saturating_sub(s.chars().count())));
    let _ = writeln!(
        o,
        "\n  {} {} {} allowed",
        pad("key", kw),
        pad("default", dw),
        pad("unit", uw)
    );
    let mut section = None;
    for k in &keys {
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
    if prefix.is_none_or(|p| "tui.keys".starts_with(p) || p.starts_with("tui.keys")) {
        let actions: Vec<&str> = crate::tui::keymap::TABLE.iter().map(|t| t.1).collect();
        let _ = writeln!(
            o,
            "[tui.keys]\n  ACTION = [\"KEY\", ...]: the workbench's keys for an action, one of: {}",
            actions.join(", ")
        );
    }
    if prefix.is_none_or(|p| "climates".starts_with(p) || p.starts_with("climates")) {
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
    o
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn units_come_from_the_names() {
        for (key, unit) in [
            ("ambient.t_c", "°C"),
            ("hvac.fan_kg_s", "kg/s"),
            ("comfort.air_speed_m_s", "m/s"),
            ("control.ki_per_k_s", "1/(K·s)"),
            ("vehicle.pitch_deg_per_mps2", "°/(m/s²)"),
            ("cabin.h_in_w_m2k", "W/(m²·K)"),
            ("surfaces.roof.cp_j_kgk", "J/(kg·K)"),
            ("comfort.work_met", "met"),
            ("ambient.rh", ""),
            ("vehicle.drag_coefficient", ""),
        ] {
            assert_eq!(unit_of(key), unit, "{key}");
        }
    }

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
