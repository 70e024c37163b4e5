//! Configuration: every parameter of the model with its default, read from `config.toml`
//! files (which override only what they name) and `--set KEY=VALUE`, then validated once.
//!
//! The shipped `config.toml` documents the defaults and parses to exactly `Config::default()`.

use crate::check::{read_text, toml_error};
use crate::cycle::route::RouteParams;
use crate::engine::RunParams;
use crate::physics::ModelParams;
pub use crate::physics::model::Integrator;
use crate::schema::{Joint, Lim, Schema, Type, num, other};
use serde::{Deserialize, Serialize};
use std::sync::LazyLock;
use toml::{Table, Value};

/// The documented defaults, embedded so the binary runs anywhere.
pub const DEFAULT_CONFIG_TOML: &str = include_str!("../config.toml");

/// The largest config file read, bytes: the shipped one with every key and comment is
/// about 13 kB; a thousand climates would be well under 1 MB.
pub const MAX_CONFIG_BYTES: u64 = 4 << 20;

/// Keys that have no default value (absent means "derive it"), so they do not appear when
/// the defaults are serialised but are still known.
pub const OPTIONAL_KEYS: [&str; 7] = [
    "cabin.t_init_c",
    "engine.t_coolant_init_c",
    "comfort.clo",
    "convection.length_m",
    "convection.nu_m2_s",
    "convection.k_air_w_mk",
    "vehicle.air_density_kg_m3",
];

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SimParams {
    /// The engine's step, s: no solver step is longer, and the trace, scripts and the
    /// workbench see the run on its grid (0.001..1).
    pub dt_s: f64,
    /// Local error per solver step, in units of 1 K (1 kJ/kg, 1 g/kg …: docs/model.md,
    /// "Solver"); smaller is more accurate and slower.
    pub tol: f64,
    /// `ros2` (stiff-stable, error-controlled) or `rk4` (explicit at the fixed `dt_s`: the
    /// test oracle). Both conserve energy, water and CO₂ to round-off.
    pub integrator: Integrator,
}

impl Default for SimParams {
    fn default() -> Self {
        Self {
            dt_s: 1.0,
            tol: crate::physics::model::DEFAULT_TOL,
            integrator: Integrator::Ros2,
        }
    }
}

/// Every parameter of a run: the model's ([`ModelParams`], one `[section]` per part, flattened
/// so config.toml names them at the top level) and the application's.
///
/// No `deny_unknown_fields` here (serde cannot combine it with `flatten`): every section's
/// struct denies its own, and [`ConfigBuilder::build`] refuses a key the defaults do not
/// have before anything is deserialised.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct Config {
    pub sim: SimParams,
    #[serde(flatten)]
    pub model: ModelParams,
    pub route: RouteParams,
    /// A weather file along the run (`--weather FILE --start MM-DDTHH:MM`).
    pub weather: crate::weather::WeatherParams,
    pub rerun: crate::mirror::RerunParams,
    pub tui: TuiParams,
    /// Named climates for `cabin sweep --climate NAME`: each a table of overrides
    /// (`ambient.*`, `sun.*`, any key) applied on top of the rest of the config.
    #[serde(default = "default_climates")]
    pub climates: std::collections::BTreeMap<String, Table>,
}

fn climate(pairs: &[(&str, Value)]) -> Table {
    let mut t = Table::new();
    for (k, v) in pairs {
        insert_path(&mut t, k, v.clone());
    }
    t
}

/// Three climates to start from [eng]: the Phoenix check case at its hottest, a cold
/// Minneapolis morning, a mild spring noon.
pub fn default_climates() -> std::collections::BTreeMap<String, Table> {
    let f = Value::Float;
    let i = |n: i64| Value::Integer(n);
    let mut m = std::collections::BTreeMap::new();
    m.insert(
        "phoenix_july".to_string(),
        climate(&[
            ("ambient.t_c", f(42.0)),
            ("ambient.rh", f(0.15)),
            ("sun.latitude_deg", f(33.43)),
            ("sun.longitude_deg", f(-112.02)),
            ("sun.utc_offset_h", f(-7.0)),
            ("sun.day_of_year", i(202)),
            ("sun.clock_time_h", f(15.0)),
            ("sun.tau_b", f(crate::physics::sun::PHOENIX_JULY_TAU_B)),
            ("sun.tau_d", f(crate::physics::sun::PHOENIX_JULY_TAU_D)),
            // ASHRAE's wind at the 0.4 % dry bulb, brought to the car's height (to the cm/s,
            // as config.toml prints it).
            (
                "convection.wind_mps",
                f((crate::physics::outdoor::wind_at_car_mps(
                    crate::physics::sun::PHOENIX_JULY_WIND_10M_MPS,
                ) * 100.0)
                    .round()
                    / 100.0),
            ),
            (
                "convection.wind_from_deg",
                f(crate::physics::sun::PHOENIX_JULY_WIND_FROM_DEG),
            ),
        ]),
    );
    m.insert(
        "minneapolis_january".to_string(),
        climate(&[
            ("ambient.t_c", f(-15.0)),
            ("ambient.rh", f(0.7)),
            ("sun.latitude_deg", f(44.88)),
            ("sun.longitude_deg", f(-93.22)),
            ("sun.utc_offset_h", f(-6.0)),
            ("sun.day_of_year", i(15)),
            ("sun.clock_time_h", f(8.5)),
            ("sun.tau_b", f(0.334)),
            ("sun.tau_d", f(2.455)),
        ]),
    );
    // The EPA test cells: SC03 (40 CFR 86.160: 95 °F, 100 grains of water per pound of dry
    // air ≈ 40 % RH, 850 W/m²) and AC17 (40 CFR 1066.845: 77 °F, 50 grains ≈ 36 % RH,
    // 850 W/m²), the lamps straight overhead.
    let s = |x: &str| Value::String(x.to_string());
    m.insert(
        "sc03".to_string(),
        climate(&[
            ("ambient.t_c", f(35.0)),
            ("ambient.rh", f(0.4)),
            ("sun.model", s("fixed")),
            ("sun.fixed_w_m2", f(850.0)),
        ]),
    );
    m.insert(
        "ac17".to_string(),
        climate(&[
            ("ambient.t_c", f(25.0)),
            ("ambient.rh", f(0.36)),
            ("sun.model", s("fixed")),
            ("sun.fixed_w_m2", f(850.0)),
        ]),
    );
    m.insert(
        "mild_spring".to_string(),
        climate(&[
            ("ambient.t_c", f(18.0)),
            ("ambient.rh", f(0.6)),
            ("sun.day_of_year", i(105)),
            ("sun.clock_time_h", f(12.0)),
        ]),
    );
    m
}

/// The workbench (config section `[tui]`).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct TuiParams {
    /// Key remaps: action name → keys, e.g. `pause = ["p"]`; unnamed actions keep theirs.
    pub keys: std::collections::BTreeMap<String, Vec<String>>,
}

impl Default for Config {
    fn default() -> Self {
        Config {
            sim: Default::default(),
            model: Default::default(),
            route: Default::default(),
            weather: Default::default(),
            rerun: Default::default(),
            tui: Default::default(),
            climates: default_climates(),
        }
    }
}

/// The application's keys that are neither the model's nor the run's: the Rerun mirror.
pub fn keys() -> &'static Schema<Config> {
    static KEYS: LazyLock<Schema<Config>> = LazyLock::new(|| {
        Schema::new(
            vec![
                other(
                    "rerun.mode",
                    Type::Text("off, save[=FILE.rrd], serve[=ADDR], connect[=URL] or spawn"),
                    "the Rerun viewer: off, save to a file, serve, connect or spawn",
                ),
                num(
                    "rerun.rate_hz",
                    |c: &Config| c.rerun.rate_hz,
                    0.1,
                    1000.0,
                    "frames per simulated second (pose; signals at most once a step)",
                ),
                num(
                    "rerun.trail_segment_s",
                    |c: &Config| c.rerun.trail_segment_s,
                    0.1,
                    3600.0,
                    "trajectory line-strip segments, simulated s",
                ),
                num(
                    "rerun.force_m_per_kn",
                    |c: &Config| c.rerun.force_m_per_kn,
                    0.0,
                    10.0,
                    "wheel-force arrow length, m per kN",
                ),
            ],
            vec![Joint {
                keys: vec!["rerun.mode".into()],
                rule: "rerun.mode: one of the modes above".into(),
                check: Box::new(|c: &Config, _: &dyn Fn(&str) -> bool| c.rerun.validate()),
            }],
        )
    });
    &KEYS
}

/// Every key's row in the shipped config.toml's order: the run's ([`crate::engine::keys`]),
/// the model's ([`crate::physics::keys`]) and the application's ([`keys`]), each declared
/// once there.
pub fn key_rows() -> Vec<Row> {
    let mut rows: Vec<Row> = crate::engine::keys()
        .specs
        .iter()
        .map(|s| Row::of(s, &Config::default().run_params()))
        .chain(
            crate::physics::keys()
                .specs
                .iter()
                .map(|s| Row::of(s, &ModelParams::default())),
        )
        .chain(keys().specs.iter().map(|s| Row::of(s, &Config::default())))
        .collect();
    let place = order_in_config_toml();
    rows.sort_by_key(|r| place.get(r.key.as_str()).copied().unwrap_or(usize::MAX));
    rows
}

/// The joint constraints of all three tables: the keys each reads and its rule.
pub fn joint_rows() -> Vec<(Vec<String>, String)> {
    fn of<P>(s: &Schema<P>) -> impl Iterator<Item = (Vec<String>, String)> + '_ {
        s.joints.iter().map(|j| (j.keys.clone(), j.rule.clone()))
    }
    of(crate::engine::keys())
        .chain(of(crate::physics::keys()))
        .chain(of(keys()))
        .collect()
}

/// One key as the listings show it: its type and range with the bounds that are keys at
/// their values in the defaults.
#[derive(Debug, Clone, PartialEq)]
pub struct Row {
    pub key: String,
    pub unit: &'static str,
    pub meaning: &'static str,
    pub kind: RowKind,
}

/// A row's type.
#[derive(Debug, Clone, PartialEq)]
pub enum RowKind {
    Num {
        lo: Lim,
        hi: Lim,
        /// The bounds with the defaults.
        at: (f64, f64),
        whole: bool,
        /// The key has no default (absent: derived).
        optional: bool,
    },
    Bool,
    Choice(&'static [&'static str]),
    List(&'static str),
    Text(&'static str),
}

impl Row {
    fn of<P>(s: &crate::schema::Spec<P>, defaults: &P) -> Row {
        let kind = match &s.ty {
            Type::Num {
                get, lo, hi, whole, ..
            } => RowKind::Num {
                lo: *lo,
                hi: *hi,
                at: range_at(s),
                whole: *whole,
                optional: get(defaults).is_none(),
            },
            Type::Bool => RowKind::Bool,
            Type::Choice(w) => RowKind::Choice(w),
            Type::List(w) => RowKind::List(w),
            Type::Text(w) => RowKind::Text(w),
        };
        Row {
            key: s.key.clone(),
            unit: s.unit(),
            meaning: s.meaning,
            kind,
        }
    }
}

/// A row's range with the defaults: its key bounds at the defaults' values (looked up in
/// whichever table declares them).
fn range_at<P>(s: &crate::schema::Spec<P>) -> (f64, f64) {
    let Type::Num { lo, hi, .. } = &s.ty else {
        return (f64::NAN, f64::NAN);
    };
    let d = Config::default();
    let run = d.run_params();
    let at = |l: &Lim| match *l {
        Lim::At(v) => v,
        Lim::Key { key, plus } => {
            crate::engine::keys()
                .value(&run, key)
                .or_else(|| crate::physics::keys().value(&run.model, key))
                .or_else(|| keys().value(&d, key))
                .unwrap_or(f64::NAN)
                + plus
        }
    };
    (at(lo), at(hi))
}

/// Where each key stands in the shipped config.toml (its line, or its commented-out line for
/// a key without a default), for listings in the file's order.
fn order_in_config_toml() -> std::collections::HashMap<String, usize> {
    let mut section = String::new();
    let mut out = std::collections::HashMap::new();
    for raw in DEFAULT_CONFIG_TOML.lines() {
        let line = raw.trim();
        if let Some(head) = line.strip_prefix('[') {
            section = head.split(']').next().unwrap_or("").trim().to_string();
            continue;
        }
        let line = line.strip_prefix('#').map(str::trim).unwrap_or(line);
        let Some((k, _)) = line.split_once('=') else {
            continue;
        };
        let k = k.trim();
        if k.is_empty() || k.contains(' ') {
            continue;
        }
        let n = out.len();
        out.entry(format!("{section}.{k}")).or_insert(n);
    }
    out
}

impl Config {
    pub fn validate(&self) -> Result<(), String> {
        self.validate_set(&|_| false)
    }

    /// Every range and joint constraint of the three tables, naming among the keys a
    /// constraint reads the one `set` says the user set.
    pub fn validate_set(&self, set: &dyn Fn(&str) -> bool) -> Result<(), String> {
        self.run_params().validate_set(set)?;
        keys().check(self, set)
    }

    /// What the model takes of the config: its parameters, without the application's.
    pub fn model_params(&self) -> ModelParams {
        ModelParams {
            solver: crate::physics::model::SolverParams {
                integrator: self.sim.integrator,
                tol: self.sim.tol,
            },
            ..self.model.clone()
        }
    }

    /// What an engine takes of the config.
    pub fn run_params(&self) -> RunParams {
        RunParams {
            model: self.model_params(),
            route: self.route.clone(),
            dt_s: self.sim.dt_s,
            weather: self.weather.clone(),
        }
    }

    /// The defaults as a TOML table (the base every override is merged onto).
    pub fn default_table() -> Table {
        match Value::try_from(Config::default()) {
            Ok(Value::Table(t)) => t,
            _ => unreachable!("Config serialises to a table"),
        }
    }
}

impl From<Config> for RunParams {
    fn from(c: Config) -> RunParams {
        c.run_params()
    }
}

/// Builds a `Config` from layers: defaults, then files, then `--set` overrides.
#[derive(Debug, Clone, Default)]
pub struct ConfigBuilder {
    overrides: Table,
    /// Where each key came from, for messages: (dotted key, source, line).
    origins: Vec<(String, String, Option<usize>)>,
}

impl ConfigBuilder {
    pub fn new() -> Self {
        Self::default()
    }

    /// Layer a config file's text; `source` names it in messages.
    pub fn file_text(&mut self, source: &str, text: &str) -> Result<&mut Self, String> {
        let text = text.strip_prefix('\u{feff}').unwrap_or(text);
        let table: Table = text
            .parse()
            .map_err(|e: toml::de::Error| toml_error(source, text, &e))?;
        let mut leaves = Vec::new();
        flatten("", &table, &mut leaves);
        let lines = key_lines(text);
        for (key, _) in leaves {
            let line = lines.get(&key).copied();
            self.origins.push((key, source.to_string(), line));
        }
        merge(&mut self.overrides, table);
        Ok(self)
    }

    /// Layer a config file from disk (refused by its size when larger than any config).
    pub fn file(&mut self, path: &std::path::Path) -> Result<&mut Self, String> {
        let text = read_text(path, MAX_CONFIG_BYTES)?;
        self.file_text(&path.display().to_string(), &text)
    }

    /// Layer one `KEY=VALUE`.
    pub fn set(&mut self, assignment: &str) -> Result<&mut Self, String> {
        let (key, value) =
            parse_assignment(assignment).map_err(|e| format!("--set {assignment}: {e}"))?;
        let mut t = Table::new();
        insert_path(&mut t, &key, value);
        self.origins
            .push((key, format!("--set {assignment}"), None));
        merge(&mut self.overrides, t);
        Ok(self)
    }

    /// Layer one `KEY=VALUE` that came from `origin`, which messages name instead of a
    /// `--set` (a climate preset's key: its `[climates.NAME]` and where that was written).
    pub fn set_from(&mut self, assignment: &str, origin: &str) -> Result<&mut Self, String> {
        let (key, value) =
            parse_assignment(assignment).map_err(|e| format!("{origin}: {assignment}: {e}"))?;
        let mut t = Table::new();
        insert_path(&mut t, &key, value);
        self.origins.push((key, origin.to_string(), None));
        merge(&mut self.overrides, t);
        Ok(self)
    }

    /// Where climate preset `name`'s `key` was written: `[climates.NAME]` and, when a config
    /// file gave it, that file and line (the shipped presets are the defaults').
    pub fn preset_origin(&self, name: &str, key: &str) -> String {
        let dotted = format!("climates.{name}.{key}");
        match self.origins.iter().rev().find(|(k, _, _)| *k == dotted) {
            Some((_, src, Some(line))) => format!("[climates.{name}] in {src}: line {line}"),
            Some((_, src, None)) => format!("[climates.{name}] in {src}"),
            None => format!("[climates.{name}]"),
        }
    }

    pub fn build(&self) -> Result<Config, String> {
        if self.overrides.is_empty() {
            // Nothing to merge: the defaults themselves (no round trip through TOML).
            let cfg = Config::default();
            cfg.validate()?;
            return Ok(cfg);
        }
        let mut base = Config::default_table();
        let mut leaves = Vec::new();
        flatten("", &self.overrides, &mut leaves);
        for (key, _) in &leaves {
            if !key_known(&base, key) {
                return Err(format!(
                    "{}: unknown key `{key}`{}",
                    self.origin(key),
                    suggest(&base, key)
                ));
            }
        }
        merge(&mut base, self.overrides.clone());
        let cfg: Config = Value::Table(base.clone())
            .try_into()
            .map_err(|e: toml::de::Error| {
                // Find the leaf whose value the model cannot take, to name it.
                for (key, value) in &leaves {
                    let mut probe = Config::default_table();
                    let mut one = Table::new();
                    insert_path(&mut one, key, value.clone());
                    merge(&mut probe, one);
                    if let Err(e1) = Value::Table(probe).try_into::<Config>() {
                        let mut why = plain_type_error(e1.message());
                        // A choice given as a number: serde's "string or map" (an enum's
                        // forms) means nothing to a user; its choices do.
                        if why.starts_with("expected string or map")
                            && let Some(k) = crate::cli::keys().into_iter().find(|k| k.key == *key)
                        {
                            why = format!("expected one of {}", k.allowed);
                        }
                        return format!("{}: `{key}` = {value}: {why}", self.origin(key));
                    }
                }
                e.message().to_string()
            })?;
        let set = |k: &str| self.origins.iter().any(|(o, _, _)| o == k);
        cfg.validate_set(&set).map_err(|msg| {
            // "KEY = VALUE …" or "KEY: …" (weather.start's).
            let key = msg.split(' ').next().unwrap_or("").trim_end_matches(':');
            // The key the message is about, or else a key the user gave that it names (a
            // rule between two keys: `--set vehicle.gear_ratios=[2]` makes the upshift
            // speeds wrong, and was not named; userpass12 #9).
            let given = self
                .origins
                .iter()
                .rev()
                .find(|(k, _, _)| k == key)
                .or_else(|| self.origins.iter().rev().find(|(k, _, _)| names(&msg, k)));
            match given {
                Some((k, _, _)) => format!("{}: {msg}", self.origin(k)),
                None => msg,
            }
        })?;
        // `[tui.keys]` is checked with the rest, whichever command runs (a bad binding used
        // to pass `play` and stop only `tui`, without its file and line).
        crate::tui::keymap::Keymap::new(&cfg.tui.keys).map_err(|msg| {
            let given = self.origins.iter().rev().find(|(k, _, _)| {
                k.strip_prefix("tui.keys.").is_some_and(|action| {
                    msg.starts_with(&format!("{k}:")) || msg.contains(&format!("`{action}`"))
                })
            });
            match given {
                Some((k, _, _)) => format!("{}: {msg}", self.origin(k)),
                None => msg,
            }
        })?;
        Ok(cfg)
    }

    /// Where `key` was last given (`FILE: line N`, `--set …`), if a layer gave it.
    pub fn given_at(&self, key: &str) -> Option<String> {
        self.origins
            .iter()
            .any(|(k, _, _)| k == key)
            .then(|| self.origin(key))
    }

    fn origin(&self, key: &str) -> String {
        match self.origins.iter().rev().find(|(k, _, _)| k == key) {
            Some((_, src, Some(line))) => format!("{src}: line {line}"),
            Some((_, src, None)) => src.clone(),
            None => "config".into(),
        }
    }
}

/// Whether `msg` names `key` as a whole key (not `hvac.ac` inside `hvac.ac_lockout_c`).
fn names(msg: &str, key: &str) -> bool {
    let part = |c: Option<char>| c.is_some_and(|c| c.is_alphanumeric() || c == '_');
    msg.match_indices(key).any(|(i, _)| {
        let mut after = msg[i + key.len()..].chars();
        let next = after.next();
        // A full stop ends a sentence; a dot and more of a name continue the key.
        let longer = part(next) || (next == Some('.') && part(after.next()));
        let before = msg[..i].chars().next_back();
        !longer && !part(before) && before != Some('.')
    })
}

/// Split `a.b.c=VALUE`; VALUE is read as a TOML value (`true`, `0.1`, `"x"`, `[1, 2]`) or,
/// failing that, as a bare string (`control.mode=auto`).
pub fn parse_assignment(s: &str) -> Result<(String, Value), String> {
    let (k, v) = s.split_once('=').ok_or("expected KEY=VALUE")?;
    let key = k.trim();
    if key.is_empty() || key.split('.').any(|p| p.trim().is_empty()) {
        return Err(format!("bad key `{key}`"));
    }
    Ok((key.to_string(), parse_value(v.trim())))
}

/// A TOML value from text, or the text itself as a string.
pub fn parse_value(v: &str) -> Value {
    match format!("v = {v}").parse::<Table>() {
        Ok(mut t) => t.remove("v").unwrap_or(Value::String(v.into())),
        Err(_) => Value::String(v.to_string()),
    }
}

fn key_known(base: &Table, key: &str) -> bool {
    // Key remaps name actions, checked when the keymap is built.
    if OPTIONAL_KEYS.contains(&key) || key.starts_with("tui.keys.") || key.starts_with("climates.")
    {
        return true;
    }
    let mut cur = base;
    let parts: Vec<&str> = key.split('.').collect();
    for (i, p) in parts.iter().enumerate() {
        match cur.get(*p) {
            Some(Value::Table(t)) if i + 1 < parts.len() => cur = t,
            Some(Value::Table(_)) => return false, // a section given a plain value
            Some(_) => return i + 1 == parts.len(),
            None => return false,
        }
    }
    false
}

fn suggest(base: &Table, key: &str) -> String {
    let (section, _) = key.rsplit_once('.').unwrap_or(("", key));
    let mut cur = base;
    if !section.is_empty() {
        let mut path = Vec::new();
        for p in section.split('.') {
            match cur.get(p) {
                Some(Value::Table(t)) => {
                    cur = t;
                    path.push(p);
                }
                _ => {
                    // The section itself is unknown (`[ambiant]`): the nearest one there.
                    let tables = cur
                        .iter()
                        .filter(|(_, v)| v.is_table())
                        .map(|(k, _)| k.as_str());
                    return crate::cli::nearest(p, tables)
                        .map(|n| {
                            path.push(n);
                            format!("; did you mean `[{}]`?", path.join("."))
                        })
                        .unwrap_or_default();
                }
            }
        }
    }
    let mut names: Vec<String> = cur.keys().cloned().collect();
    for k in OPTIONAL_KEYS {
        if let Some((s, leaf)) = k.rsplit_once('.')
            && s == section
        {
            names.push(leaf.to_string());
        }
    }
    names.sort();
    let place = if section.is_empty() {
        "top level".to_string()
    } else {
        format!("[{section}]")
    };
    // The near miss first, as a script's error gives it (`hvac.recric` → `hvac.recirc`).
    let leaf = key.rsplit_once('.').map_or(key, |(_, l)| l);
    // A section given a value (`ambient = 5`) is not a misspelt key: "did you mean
    // `ambient`?" named the key itself (userpass12 #9).
    if cur.get(leaf).is_some_and(Value::is_table) {
        let full = if section.is_empty() {
            leaf.to_string()
        } else {
            format!("{section}.{leaf}")
        };
        return format!(
            "; `{full}` is a section (`[{full}]`), not a value: give its keys, e.g. `{full}.{}`",
            cur[leaf]
                .as_table()
                .and_then(|t| t
                    .iter()
                    .find(|(_, v)| !v.is_table())
                    .map(|(k, _)| k.clone()))
                .unwrap_or_default()
        );
    }
    let mean = crate::cli::nearest(leaf, names.iter().map(String::as_str))
        .map(|n| {
            let full = if section.is_empty() {
                n.to_string()
            } else {
                format!("{section}.{n}")
            };
            format!("; did you mean `{full}`?")
        })
        .unwrap_or_default();
    format!("{mean} (known keys in {place}: {})", names.join(", "))
}

/// Dotted paths of every leaf (non-table value) in a table.
pub fn flatten(prefix: &str, t: &Table, out: &mut Vec<(String, Value)>) {
    for (k, v) in t {
        let key = if prefix.is_empty() {
            k.clone()
        } else {
            format!("{prefix}.{k}")
        };
        match v {
            Value::Table(sub) => flatten(&key, sub, out),
            _ => out.push((key, v.clone())),
        }
    }
}

/// Deep-merge `over` into `base`; tables merge, everything else replaces.
pub fn merge(base: &mut Table, over: Table) {
    for (k, v) in over {
        match (base.get_mut(&k), v) {
            (Some(Value::Table(b)), Value::Table(o)) => merge(b, o),
            (_, v) => {
                base.insert(k, v);
            }
        }
    }
}

fn insert_path(t: &mut Table, key: &str, value: Value) {
    let mut parts = key.split('.').map(str::trim).peekable();
    let mut cur = t;
    while let Some(p) = parts.next() {
        if parts.peek().is_none() {
            cur.insert(p.to_string(), value);
            return;
        }
        let entry = cur
            .entry(p.to_string())
            .or_insert_with(|| Value::Table(Table::new()));
        if !entry.is_table() {
            *entry = Value::Table(Table::new());
        }
        cur = entry.as_table_mut().expect("just made a table");
    }
}

/// The line where each dotted key is first assigned in TOML text (tracking `[section]`
/// headers), in one pass: a file of many keys costs its length, not keys × length.
fn key_lines(text: &str) -> std::collections::HashMap<String, usize> {
    use crate::check::plain_key;
    let mut out = std::collections::HashMap::new();
    let mut section = String::new();
    for (i, raw) in text.lines().enumerate() {
        let line = raw.split('#').next().unwrap_or("").trim();
        if line.starts_with('[') {
            section = plain_key(line.trim_matches(|c| c == '[' || c == ']'));
            continue;
        }
        if let Some((k, _)) = line.split_once('=') {
            let k = plain_key(k);
            let full = if section.is_empty() {
                k
            } else {
                format!("{section}.{k}")
            };
            out.entry(full).or_insert(i + 1);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shipped_config_is_exactly_the_defaults() {
        let mut b = ConfigBuilder::new();
        b.file_text("config.toml", DEFAULT_CONFIG_TOML).unwrap();
        assert_eq!(b.build().unwrap(), Config::default());
        // And read strictly on its own, it names every key the defaults have.
        let strict: Config = toml::from_str(DEFAULT_CONFIG_TOML).unwrap();
        assert_eq!(strict, Config::default());
        let mut shipped = Vec::new();
        flatten(
            "",
            &DEFAULT_CONFIG_TOML.parse::<Table>().unwrap(),
            &mut shipped,
        );
        let mut all = Vec::new();
        flatten("", &Config::default_table(), &mut all);
        for (k, _) in &all {
            assert!(
                shipped.iter().any(|(s, _)| s == k),
                "config.toml does not document `{k}`"
            );
        }
    }

    #[test]
    fn user_file_overrides_only_what_it_names() {
        let mut b = ConfigBuilder::new();
        b.file_text(
            "user.toml",
            "[hvac]\nfan_kg_s = 0.1\n[surfaces.roof]\narea_m2 = 1.5\n",
        )
        .unwrap();
        let c = b.build().unwrap();
        let d = Config::default();
        assert_eq!(c.model.hvac.fan_kg_s, 0.1);
        assert_eq!(c.model.surfaces.roof.area_m2, 1.5);
        assert_eq!(c.model.surfaces.roof.mass_kg, d.model.surfaces.roof.mass_kg);
        assert_eq!(c.model.hvac.ac, d.model.hvac.ac);
    }

    #[test]
    fn required_keys_exist() {
        let mut b = ConfigBuilder::new();
        for s in [
            "ambient.t_c=35",
            "ambient.rh=0.4",
            "hvac.fan_kg_s=0.1",
            "hvac.heat=0.5",
            "hvac.ac=false",
            "hvac.recirc=true",
            "control.mode=auto",
            "control.setpoint_c=21",
            "convection.model=constant",
            "vehicle.powertrain=ev",
            "sim.dt_s=0.05",
            "cabin.t_init_c=60",
        ] {
            b.set(s).unwrap();
        }
        let c = b.build().unwrap();
        assert_eq!(c.model.ambient.t_c, 35.0);
        assert!(c.model.hvac.recirc && !c.model.hvac.ac);
        assert_eq!(
            c.model.control.mode,
            crate::physics::control::ControlMode::Auto
        );
        assert_eq!(c.model.cabin.t_init_c, Some(60.0));
        assert_eq!(c.sim.dt_s, 0.05);
    }

    /// A bad `[tui.keys]` is refused when the config is built, for every command, naming
    /// the file and line as every other key's error does (it used to pass `play` and stop
    /// `tui` with "tui.keys: `a` is bound to both …" alone).
    #[test]
    fn a_bad_key_binding_names_its_file_and_line() {
        for (text, line, want) in [
            (
                "[hvac]\nac = true\n[tui.keys]\npause = [\"a\"]\n",
                4,
                "bound to both",
            ),
            ("[tui.keys]\n\npaus = [\"z\"]\n", 3, "no such action"),
            (
                "[tui.keys]\npause = [\"ctrl-shift-foo\"]\n",
                2,
                "is not a key",
            ),
        ] {
            let mut b = ConfigBuilder::new();
            b.file_text("k.toml", text).unwrap();
            let e = b.build().unwrap_err();
            assert!(
                e.starts_with(&format!("k.toml: line {line}: tui.keys")) && e.contains(want),
                "{e}"
            );
        }
        let mut b = ConfigBuilder::new();
        b.file_text("k.toml", "[tui.keys]\npause = [\"z\"]\n")
            .unwrap();
        assert!(b.build().is_ok());
    }

    #[test]
    fn errors_name_file_line_key_and_value() {
        let mut b = ConfigBuilder::new();
        b.file_text("my.toml", "# comment\n[hvac]\nfan_kgs = 0.1\n")
            .unwrap();
        let e = b.build().unwrap_err();
        assert!(
            e.contains("my.toml: line 3") && e.contains("hvac.fan_kgs") && e.contains("fan_kg_s"),
            "{e}"
        );

        let mut b = ConfigBuilder::new();
        b.file_text("my.toml", "[hvac]\nheat = 1.5\n").unwrap();
        let e = b.build().unwrap_err();
        assert!(
            e.contains("my.toml: line 2") && e.contains("hvac.heat = 1.5"),
            "{e}"
        );

        let mut b = ConfigBuilder::new();
        b.file_text("my.toml", "[hvac]\n\nac = \"yes\"\n").unwrap();
        let e = b.build().unwrap_err();
        assert!(e.contains("line 3") && e.contains("hvac.ac"), "{e}");

        let mut b = ConfigBuilder::new();
        let e = b.file_text("my.toml", "[hvac\nac = true\n").unwrap_err();
        assert!(e.contains("my.toml: line 1"), "{e}");

        // A key given twice is named in full, at the line of its second assignment.
        let mut b = ConfigBuilder::new();
        let e = b
            .file_text("my.toml", "[hvac]\nac = true\n\nac = false\n")
            .unwrap_err();
        assert!(
            e.contains("my.toml: line 4") && e.contains("duplicate key `hvac.ac`"),
            "{e}"
        );

        let mut b = ConfigBuilder::new();
        b.set("control.mode=turbo").unwrap();
        let e = b.build().unwrap_err();
        assert!(
            e.contains("--set control.mode=turbo") && e.contains("control.mode"),
            "{e}"
        );

        let mut b = ConfigBuilder::new();
        b.set("sim.dt_s=5").unwrap();
        assert!(b.build().unwrap_err().contains("sim.dt_s = 5"));
        assert!(ConfigBuilder::new().set("novalue").is_err());
    }
}

/// serde's "invalid type: string \"abc\", expected f64" in plain words ("expected a number,
/// not the text \"abc\"").
fn plain_type_error(msg: &str) -> String {
    // A negative count: "invalid value: integer `-1`, expected u32".
    if let Some(rest) = msg.strip_prefix("invalid value: integer `")
        && let Some((got, want)) = rest.split_once("`, expected ")
        && want.starts_with('u')
    {
        return format!("expected a whole number of at least 0, not {got}");
    }
    let Some(rest) = msg.strip_prefix("invalid type: ") else {
        return msg.to_string();
    };
    let Some((got, want)) = rest.rsplit_once(", expected ") else {
        return msg.to_string();
    };
    if let Some(m) = crate::check::integer_too_large(msg) {
        return m;
    }
    // `--set key=99999999999999999999` falls back to text when TOML cannot hold it.
    if let Some(t) = got
        .strip_prefix("string \"")
        .and_then(|g| g.strip_suffix('"'))
        && !want.starts_with('f')
        && t.strip_prefix('-')
            .unwrap_or(t)
            .bytes()
            .all(|b| b.is_ascii_digit())
        && !t.is_empty()
        && t.parse::<i64>().is_err()
    {
        return format!(
            "{t} is too large a whole number (at most {} here)",
            i64::MAX
        );
    }
    // `--set key=1e400` falls back to text too: a number, but beyond any f64 (userpass15 #13).
    if let Some(t) = got
        .strip_prefix("string \"")
        .and_then(|g| g.strip_suffix('"'))
        && want.starts_with('f')
        && t.parse::<f64>().is_ok_and(f64::is_infinite)
        && !t.trim_start_matches(['+', '-']).starts_with(['i', 'I'])
    {
        return format!("{t} is beyond the largest number (about 1.8e308)");
    }
    let want = match want {
        "f64" | "f32" => "a number",
        "u8" | "u16" | "u32" | "u64" | "usize" | "i32" | "i64" => "a whole number",
        "a boolean" | "bool" => "true or false",
        w => w,
    };
    let got = got.replacen("string ", "the text ", 1);
    format!("expected {want}, not {got}")
}

#[cfg(test)]
mod plain_errors {
    #[test]
    fn a_word_for_a_number_says_expected_a_number() {
        let mut b = super::ConfigBuilder::new();
        b.set("ambient.t_c=abc").unwrap();
        let e = b.build().unwrap_err();
        assert!(e.contains("expected a number, not the text \"abc\""), "{e}");
        let mut b = crate::config::ConfigBuilder::new();
        b.set("ambient.t_c=1e400").unwrap();
        let e = b.build().unwrap_err();
        assert!(e.contains("1e400 is beyond the largest number"), "{e}");
        assert!(e.contains("ambient.t_c"), "{e}");
    }

    /// A whole number past TOML's 64 bits said "integer … as i128, expected any valid TOML
    /// value" from a file and "expected a whole number, not the text" from `--set`
    /// (userpass12 #9).
    #[test]
    fn a_whole_number_too_large_is_said_to_be() {
        let mut b = super::ConfigBuilder::new();
        let e = match b.file_text("c.toml", "[occupants]\ncount = 99999999999999999999\n") {
            Err(e) => e,
            Ok(b) => b.build().unwrap_err(),
        };
        assert!(e.contains("c.toml: line 2"), "{e}");
        assert!(
            e.contains("99999999999999999999 is too large a whole number"),
            "{e}"
        );
        let mut b = super::ConfigBuilder::new();
        b.set("occupants.count=99999999999999999999").unwrap();
        let e = b.build().unwrap_err();
        assert!(
            e.contains("occupants.count")
                && e.contains("99999999999999999999 is too large a whole number"),
            "{e}"
        );
        // A count above u32 but inside TOML's integers is out of the key's range as before.
        let mut b = super::ConfigBuilder::new();
        b.set("occupants.count=99999999999").unwrap();
        assert!(!b.build().unwrap_err().contains("too large a whole"));
    }

    /// A key whose change breaks a rule with another names where it was given (the
    /// upshift speeds a new gear count leaves wrong said no `--set`; userpass12 #9).
    #[test]
    fn a_rule_broken_by_another_key_names_that_key() {
        let mut b = super::ConfigBuilder::new();
        b.set("vehicle.gear_ratios=[2]").unwrap();
        let e = b.build().unwrap_err();
        assert!(
            e.starts_with("--set vehicle.gear_ratios=[2]: vehicle.upshift_kmh = "),
            "{e}"
        );
    }

    /// A bad `weather.start` in a file names its file and line (it said only
    /// "weather.start: …"; userpass12 #9).
    #[test]
    fn a_bad_weather_start_names_its_file_and_line() {
        let mut b = super::ConfigBuilder::new();
        b.file_text("w.toml", "# a\n[weather]\nstart = \"13-45T99:99\"\n")
            .unwrap();
        let e = b.build().unwrap_err();
        assert!(e.starts_with("w.toml: line 3: weather.start: "), "{e}");
    }

    /// `[control] mode = 2` used to say "expected string or map" (serde's enum forms).
    #[test]
    fn a_number_for_a_choice_lists_the_choices() {
        let mut b = super::ConfigBuilder::new();
        b.file_text("c.toml", "[control]\nmode = 2\n").unwrap();
        let e = b.build().unwrap_err();
        assert!(
            e.contains("c.toml: line 2")
                && e.contains("expected one of manual | auto | ideal | off"),
            "{e}"
        );
        assert!(!e.contains("map"), "{e}");
    }

    /// A mistyped section (`[ambiant]`) names the section meant.
    #[test]
    fn a_mistyped_section_names_the_section_meant() {
        let mut b = super::ConfigBuilder::new();
        b.file_text("c.toml", "[ambiant]\nt_c = 35\n").unwrap();
        let e = b.build().unwrap_err();
        assert!(e.contains("did you mean `[ambient]`"), "{e}");
    }

    /// A section given a value (`ambient = 5`) is said to be a section, not "did you mean
    /// `ambient`?" (userpass12 #9).
    #[test]
    fn a_section_given_a_value_is_named_a_section() {
        let mut b = super::ConfigBuilder::new();
        b.file_text("c.toml", "ambient = 5\n").unwrap();
        let e = b.build().unwrap_err();
        assert!(
            e.contains("`ambient` is a section (`[ambient]`), not a value"),
            "{e}"
        );
        assert!(!e.contains("did you mean `ambient`"), "{e}");
    }

    #[test]
    fn a_mistyped_key_names_the_key_meant() {
        let e = super::ConfigBuilder::new()
            .set("hvac.recric=true")
            .err()
            .or_else(|| {
                let mut b = super::ConfigBuilder::new();
                b.set("hvac.recric=true").unwrap();
                b.build().err()
            })
            .unwrap();
        assert!(e.contains("did you mean `hvac.recirc`?"), "{e}");
    }

    #[test]
    fn a_negative_count_says_what_is_allowed() {
        let mut b = super::ConfigBuilder::new();
        b.set("occupants.count=-1").unwrap();
        let e = b.build().unwrap_err();
        assert!(
            e.contains("occupants.count") && e.contains("a whole number of at least 0, not -1"),
            "{e}"
        );
    }
}
