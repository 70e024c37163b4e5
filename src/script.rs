//! Timelines of settings changes: read for `play --script`, written by a recorder.
//!
//! ```toml
//! [[at]]
//! time_s = 120.0
//! hvac.recirc = true
//!
//! [[at]]
//! time_s = 300.0
//! hvac.fan_kg_s = 0.1
//! control.mode = "auto"
//! ```
//!
//! A recorded session also says what it ran on, so `play --script` alone replays it: the
//! config files, climate and `--set`s, the configuration's identity, and each run — the
//! first, then one per restart or cycle change — with its cycle and its own changes (times
//! from the run's start):
//!
//! ```toml
//! [session]
//! config = ["my.toml"]
//! climate = "minneapolis_january"
//! set = ["hvac.heat=0.5"]
//! config_id = "8c1f0e9a4b7d2c35"
//!
//! [[run]]
//! cycle = "lap"
//! began = "start"
//!
//! [[run.at]]
//! time_s = 13.7
//! hvac.ac = false
//!
//! [[run]]
//! cycle = "udds"
//! began = "new cycle"
//! ```

use crate::check::{Lines, plain_key, shown, toml_error};
use crate::config::flatten;
use crate::settings::Setting;
use serde::Deserialize;
use toml::{Spanned, Table, Value};

/// The largest script file read, bytes (a million changes is about 40 MB).
pub const MAX_SCRIPT_BYTES: u64 = 64 << 20;

/// One change at a simulated time.
#[derive(Debug, Clone, PartialEq)]
pub struct Event {
    pub time_s: f64,
    pub setting: Setting,
    /// Line of its `[[at]]` block in the script (0 when made in code).
    pub line: usize,
}

/// A script: the changes of one run, or a recorded session of several runs.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Script {
    /// What a recording says of its session (none in a hand-written timeline).
    pub session: Option<Session>,
    /// The runs: one for a plain timeline (its cycle given on the command line), one per
    /// start, restart or cycle change for a recording. Never empty once parsed.
    pub runs: Vec<Run>,
}

/// One run of a script.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Run {
    /// The cycle it ran (a recording's runs each name theirs).
    pub cycle: Option<String>,
    /// How it began: `start`, `restart` or `new cycle`.
    pub began: String,
    /// Where it was left, s from its start, when that was before the cycle's end (a
    /// restart, a cycle change or quitting mid-cycle): a replay stops there too.
    pub until_s: Option<f64>,
    /// Changes in time order from the run's start (stable: same-time changes apply in the
    /// order written).
    pub events: Vec<Event>,
}

/// Where a recorded session ran: what `play` needs besides the runs to reproduce it.
#[derive(Debug, Clone, PartialEq, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Session {
    /// The `--config` files, in order, as given.
    #[serde(default)]
    pub config: Vec<String>,
    /// The `--climate` preset.
    pub climate: Option<String>,
    /// The `--set`s (with `--weather`/`--start` as theirs), in order.
    #[serde(default)]
    pub set: Vec<String>,
    /// The configuration's identity ([`config_id`]): a replay built differently says so.
    pub config_id: Option<String>,
    /// The `--rate` of the session's `--out`, so a replay's trace has the same rows.
    pub rate: Option<f64>,
}

/// The identity of a configuration: FNV-1a of every value it holds (its `Debug` text, which
/// prints each number exactly), the same on every machine.
pub fn config_id(cfg: &crate::config::Config) -> String {
    let mut h = crate::report::shard::Fnv::default();
    h.bytes(format!("{cfg:?}").as_bytes());
    h.hex()
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ScriptFile {
    #[serde(default)]
    at: Vec<Spanned<Table>>,
    session: Option<Session>,
    #[serde(default)]
    run: Vec<RunFile>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RunFile {
    cycle: String,
    #[serde(default)]
    began: Option<String>,
    until_s: Option<f64>,
    #[serde(default)]
    at: Vec<Spanned<Table>>,
}

/// Where every `[[at]]` block starts and the line of each key assigned in it (by its full
/// dotted key, sub-tables `[at.hvac]` included), in one pass over the text.
struct KeyLines {
    blocks: Vec<usize>,
    keys: std::collections::HashMap<(usize, String), usize>,
}

impl KeyLines {
    fn new(text: &str) -> KeyLines {
        let mut blocks = Vec::new();
        let mut keys = std::collections::HashMap::new();
        let mut section = String::new();
        // Whether the lines are inside a block (not `[session]` or a `[[run]]` header).
        let mut inside = false;
        for (i, raw) in text.lines().enumerate() {
            let line = raw.split('#').next().unwrap_or("").trim();
            if line.starts_with("[[") {
                let name = plain_key(line.trim_matches(['[', ']']));
                inside = name == "at" || name == "run.at";
                if inside {
                    blocks.push(i + 1);
                }
                section.clear();
            } else if line.starts_with('[') {
                // A sub-table of the block: `[at.hvac]` (`[run.at.hvac]`) holds `hvac.*`.
                let name = plain_key(line.trim_matches(['[', ']']));
                let sub = name
                    .strip_prefix("at.")
                    .or_else(|| name.strip_prefix("run.at."));
                inside = inside && sub.is_some();
                section = sub.unwrap_or(&name).to_string();
            } else if let Some((k, _)) = line.split_once('=')
                && inside
                && let Some(&block) = blocks.last()
            {
                let k = plain_key(k);
                let full = if section.is_empty() {
                    k
                } else {
                    format!("{section}.{k}")
                };
                keys.entry((block, full)).or_insert(i + 1);
            }
        }
        KeyLines { blocks, keys }
    }

    /// The `[[at]]` header at or before `line`.
    fn block_of(&self, line: usize) -> Option<usize> {
        let i = self.blocks.partition_point(|&b| b <= line);
        i.checked_sub(1).map(|i| self.blocks[i])
    }
}

/// A plain timeline of simple lines, read line by line: `[[at]]` headers, comments, blank
/// lines and `key = value` lines, each line read by the TOML reader on its own, so no
/// document of the whole file is built (about 3 KB an event for the whole-file reader; a
/// million changes took 3.1 GB). `None` for anything else — another header, a key before
/// the first block, a quoted key, an inline table, a value over several lines, a key given
/// twice, a bad value or time — which the whole-file reader then reads, and names. The
/// events, their order and their lines are the whole-file reader's (a property test holds
/// the two together).
fn parse_plain(text: &str) -> Option<Vec<Event>> {
    /// An `[[at]]` block so far: its header's line, its keys as a table, each key's line.
    type Block = (usize, Table, Vec<(String, usize)>);
    fn finish(b: Block, events: &mut Vec<Event>) -> Option<()> {
        let (_, mut t, lines) = b;
        let time = match t.remove("time_s")? {
            Value::Float(x) => x,
            Value::Integer(i) => i as f64,
            _ => return None,
        };
        if !(time.is_finite() && time >= 0.0) {
            return None;
        }
        let mut leaves = Vec::new();
        flatten("", &t, &mut leaves);
        if leaves.is_empty() {
            return None;
        }
        for (key, value) in leaves {
            let line = lines.iter().find(|(k, _)| *k == key).map(|(_, l)| *l)?;
            let setting = Setting::parse(&key, &value).ok()?;
            events.push(Event {
                time_s: time,
                setting,
                line,
            });
        }
        Some(())
    }
    let mut events = Vec::new();
    let mut block: Option<Block> = None;
    for (i, raw) in text.lines().enumerate() {
        let line = raw.trim();
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        if line.starts_with('[') {
            if line.split('#').next()?.trim() != "[[at]]" {
                return None;
            }
            if let Some(b) = block.take() {
                finish(b, &mut events)?;
            }
            block = Some((i + 1, Table::new(), Vec::new()));
            continue;
        }
        let (_, table, keys) = block.as_mut()?;
        let (written, _) = line.split_once('=')?;
        if written.contains(['"', '\'']) {
            return None;
        }
        let one: Table = line.parse().ok()?;
        let mut leaves = Vec::new();
        flatten("", &one, &mut leaves);
        let [(key, value)] = <[(String, Value); 1]>::try_from(leaves).ok()?;
        if plain_key(written) != key
            || keys.iter().any(|(k, _)| {
                *k == key
                    || k.strip_prefix(key.as_str())
                        .is_some_and(|r| r.starts_with('.'))
                    || key
                        .strip_prefix(k.as_str())
                        .is_some_and(|r| r.starts_with('.'))
            })
        {
            return None;
        }
        // Into the block's table as TOML nests a dotted key.
        let mut t = &mut *table;
        let mut parts: Vec<&str> = key.split('.').collect();
        let last = parts.pop()?;
        for p in parts {
            t = match t
                .entry(p.to_string())
                .or_insert_with(|| Value::Table(Table::new()))
            {
                Value::Table(sub) => sub,
                _ => return None,
            };
        }
        t.insert(last.to_string(), value);
        keys.push((key, i + 1));
    }
    if let Some(b) = block.take() {
        finish(b, &mut events)?;
    }
    events.sort_by(|a, b| a.time_s.total_cmp(&b.time_s));
    Some(events)
}

/// The first list of blocks (`at`, `run`, `run.at`) written as a single table (`[at]`).
fn single_brackets(text: &str) -> Option<&'static str> {
    text.lines().find_map(|l| {
        let l = l.trim();
        ["at", "run", "run.at"].into_iter().find(|t| {
            l.strip_prefix('[')
                .and_then(|r| r.strip_suffix(']'))
                .map(str::trim)
                == Some(t)
        })
    })
}

impl Script {
    pub fn parse(file: &str, text: &str) -> Result<Script, String> {
        let text = text.strip_prefix('\u{feff}').unwrap_or(text);
        match parse_plain(text) {
            Some(events) => Ok(Script::of_events(events)),
            None => Script::parse_document(file, text),
        }
    }

    /// [`Script::parse`] through a TOML document of the whole file: every form TOML allows,
    /// a recorded session's `[session]` and `[[run]]`s, and the messages for what is wrong.
    fn parse_document(file: &str, text: &str) -> Result<Script, String> {
        let f: ScriptFile = toml::from_str(text).map_err(|e| {
            let msg = toml_error(file, text, &e);
            // `[at]` (one table) for `[[at]]` (a block of the list): serde's "invalid type:
            // map, expected a sequence" does not say so (userpass15 #8).
            match single_brackets(text) {
                Some(t) if e.message().contains("expected a sequence") => format!(
                    "{msg}: `[{t}]` is a single table; the blocks of a list take two brackets, `[[{t}]]`"
                ),
                _ => msg,
            }
        })?;
        let lines = Lines::new(text);
        let key_lines = KeyLines::new(text);
        if f.run.is_empty() {
            if f.session.is_some() {
                return Err(format!(
                    "{file}: a [session] needs its runs: [[run]] blocks with `cycle`, each \
                     followed by its [[run.at]] changes"
                ));
            }
            let events = Self::blocks(file, f.at, &lines, &key_lines)?;
            return Ok(Script {
                session: None,
                runs: vec![Run {
                    cycle: None,
                    began: "start".into(),
                    until_s: None,
                    events,
                }],
            });
        }
        if !f.at.is_empty() {
            return Err(format!(
                "{file}: top-level [[at]] blocks beside [[run]]s: put each change under its \
                 run, as [[run.at]]"
            ));
        }
        let mut runs = Vec::new();
        for (i, r) in f.run.into_iter().enumerate() {
            let began = r
                .began
                .unwrap_or_else(|| if i == 0 { "start" } else { "restart" }.to_string());
            if !["start", "restart", "new cycle"].contains(&began.as_str()) {
                return Err(format!(
                    "{file}: run {}: began = {began:?}: one of \"start\", \"restart\", \"new cycle\"",
                    i + 1
                ));
            }
            if let Some(u) = r.until_s
                && !(u.is_finite() && u >= 0.0)
            {
                return Err(format!(
                    "{file}: run {}: until_s = {} must be a finite number ≥ 0",
                    i + 1,
                    shown(u)
                ));
            }
            runs.push(Run {
                cycle: Some(r.cycle),
                began,
                until_s: r.until_s,
                events: Self::blocks(file, r.at, &lines, &key_lines)?,
            });
        }
        Ok(Script {
            session: f.session,
            runs,
        })
    }

    /// The changes of `[[at]]` blocks, in time order.
    fn blocks(
        file: &str,
        at: Vec<Spanned<Table>>,
        lines: &Lines,
        key_lines: &KeyLines,
    ) -> Result<Vec<Event>, String> {
        let mut events = Vec::new();
        for block in at {
            // The block's `[[at]]` header: the span starts at its first key.
            let first = lines.of(block.span().start);
            let line = key_lines.block_of(first).unwrap_or(first);
            // A bad time is named at its own line, the block's when it is missing.
            let tline = key_lines
                .keys
                .get(&(line, "time_s".to_string()))
                .copied()
                .unwrap_or(line);
            let mut t = block.into_inner();
            let time = match t.remove("time_s") {
                Some(Value::Float(x)) => x,
                Some(Value::Integer(i)) => i as f64,
                Some(v) => {
                    return Err(format!(
                        "{file}: line {tline}: `time_s` takes a number, not {v}"
                    ));
                }
                None => {
                    return Err(format!(
                        "{file}: line {line}: an [[at]] block needs `time_s`"
                    ));
                }
            };
            if !(time.is_finite() && time >= 0.0) {
                return Err(format!(
                    "{file}: line {tline}: time_s = {} must be a finite number ≥ 0",
                    shown(time)
                ));
            }
            let mut leaves = Vec::new();
            flatten("", &t, &mut leaves);
            if leaves.is_empty() {
                return Err(format!(
                    "{file}: line {line}: an [[at]] block needs at least one setting"
                ));
            }
            for (key, value) in leaves {
                let kline = key_lines
                    .keys
                    .get(&(line, key.clone()))
                    .copied()
                    .unwrap_or(line);
                let setting = Setting::parse(&key, &value).map_err(|m| {
                    let m = unknown_key(&key).unwrap_or(m);
                    format!("{file}: line {kline}: {m}")
                })?;
                events.push(Event {
                    time_s: time,
                    setting,
                    line: kline,
                });
            }
        }
        events.sort_by(|a, b| a.time_s.total_cmp(&b.time_s));
        Ok(events)
    }

    /// A plain timeline: one run's changes (sorted by time here).
    pub fn of_events(mut events: Vec<Event>) -> Script {
        events.sort_by(|a, b| a.time_s.total_cmp(&b.time_s));
        Script {
            session: None,
            runs: vec![Run {
                cycle: None,
                began: "start".into(),
                until_s: None,
                events,
            }],
        }
    }

    /// The first run's changes (all of a plain timeline's).
    pub fn events(&self) -> &[Event] {
        self.runs
            .first()
            .map(|r| r.events.as_slice())
            .unwrap_or(&[])
    }

    /// Dry-run every change, in order, on a copy of the run's model parameters, so an
    /// out-of-range value stops the run before it starts, naming its line.
    pub fn check(&self, file: &str, cfg: &crate::config::Config) -> Result<(), String> {
        for r in &self.runs {
            r.check(file, cfg)?;
        }
        Ok(())
    }
}

impl Run {
    /// [`Script::check`] for one run.
    pub fn check(&self, file: &str, cfg: &crate::config::Config) -> Result<(), String> {
        let mut c = cfg.model_params();
        for e in &self.events {
            e.setting
                .apply(&mut c)
                .map_err(|m| format!("{file}: line {}: {m}", e.line))?;
        }
        Ok(())
    }
}

impl Script {
    pub fn load(path: &std::path::Path) -> Result<Script, String> {
        Script::parse(&path.display().to_string(), &Script::read(path)?)
    }

    /// A script's text, as [`load`](Script::load) reads it.
    pub fn read(path: &std::path::Path) -> Result<String, String> {
        crate::check::read_text(path, MAX_SCRIPT_BYTES)
    }

    /// The script as TOML, one `[[at]]` block per change, readable by [`Script::parse`]: a
    /// plain timeline as `[[at]]`s, a session as its `[session]` and `[[run]]`s.
    pub fn to_toml(&self) -> String {
        let block = |s: &mut String, head: &str, e: &Event| {
            s.push_str(&format!(
                "\n[[{head}]]\ntime_s = {}\n{} = {}\n",
                Value::Float(e.time_s),
                e.setting.key(),
                e.setting.value_toml()
            ));
        };
        let plain = self.session.is_none()
            && self.runs.len() <= 1
            && self.runs.iter().all(|r| r.cycle.is_none());
        if plain {
            let mut s = String::from("# cabin settings timeline (play --script)\n");
            for e in self.events() {
                block(&mut s, "at", e);
            }
            return s;
        }
        let q = |x: &str| Value::String(x.to_string()).to_string();
        let list = |v: &[String]| {
            let items: Vec<String> = v.iter().map(|x| q(x)).collect();
            format!("[{}]", items.join(", "))
        };
        let mut s = String::from(
            "# cabin session: where it ran, then each run (a restart or a new cycle starts\n\
             # one) with its settings changes at simulated times from the run's start.\n\
             # Replay: cabin play --script THIS_FILE [--out trace.csv]\n",
        );
        if let Some(h) = &self.session {
            s.push_str("\n[session]\n");
            s.push_str(&format!("config = {}\n", list(&h.config)));
            if let Some(c) = &h.climate {
                s.push_str(&format!("climate = {}\n", q(c)));
            }
            s.push_str(&format!("set = {}\n", list(&h.set)));
            if let Some(id) = &h.config_id {
                s.push_str(&format!("config_id = {}\n", q(id)));
            }
            if let Some(r) = h.rate {
                s.push_str(&format!("rate = {}\n", Value::Float(r)));
            }
        }
        for r in &self.runs {
            s.push_str(&format!(
                "\n[[run]]\ncycle = {}\nbegan = {}\n",
                q(r.cycle.as_deref().unwrap_or("lap")),
                q(&r.began)
            ));
            if let Some(u) = r.until_s {
                s.push_str(&format!("until_s = {}\n", Value::Float(u)));
            }
            for e in &r.events {
                block(&mut s, "run.at", e);
            }
        }
        s
    }
}

/// What to say of a key no config has: "unknown", with the live key (or else any key) it is
/// nearest to; `None` for a key the config knows (it just cannot change during a run).
fn unknown_key(key: &str) -> Option<String> {
    use crate::config::{Config, OPTIONAL_KEYS, flatten};
    let mut all = Vec::new();
    flatten("", &Config::default_table(), &mut all);
    let mut known: Vec<String> = all.into_iter().map(|(k, _)| k).collect();
    known.extend(OPTIONAL_KEYS.iter().map(|k| k.to_string()));
    if known.iter().any(|k| k == key)
        || key.starts_with("climates.")
        || key.starts_with("tui.keys.")
    {
        return None;
    }
    let live = crate::settings::LIVE_KEYS;
    let near = crate::cli::nearest(key, live)
        .or_else(|| crate::cli::nearest(key, known.iter().map(String::as_str)));
    Some(match near {
        Some(n) => format!("unknown key `{key}`; did you mean `{n}`?"),
        None => format!(
            "unknown key `{key}`; the keys that can change during a run: {}",
            live.join(", ")
        ),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::physics::control::ControlMode;
    use proptest::prelude::*;

    /// Lines a timeline may have: the plain ones and some that only the whole-file reader
    /// takes or refuses (quoted keys, inline tables, a second header form, bad values).
    fn piece() -> impl Strategy<Value = String> {
        prop_oneof![
            4 => Just("[[at]]".to_string()),
            1 => Just("[[ at ]]".to_string()),
            1 => Just("[at.hvac]".to_string()),
            1 => Just("[session]".to_string()),
            4 => (0u32..2000, any::<bool>()).prop_map(|(t, int)| if int {
                format!("time_s = {t}")
            } else {
                format!("time_s = {}.5", t)
            }),
            1 => Just("time_s = -1".to_string()),
            1 => Just("time_s = \"x\"".to_string()),
            3 => (0.0..0.3f64).prop_map(|x| format!("hvac.fan_kg_s = {x}")),
            2 => any::<bool>().prop_map(|b| format!("hvac.ac = {b} # a comment")),
            2 => (18.0..26.0f64).prop_map(|x| format!("control.setpoint_c = {x}")),
            1 => Just("control.mode = \"auto\"".to_string()),
            1 => Just("\"hvac.recirc\" = true".to_string()),
            1 => Just("hvac = { heat = 0.5 }".to_string()),
            1 => Just("hvac = 1".to_string()),
            1 => Just("hvac.fan = 0.1".to_string()),
            1 => Just("occupants.count = 3".to_string()),
            1 => Just("sun.enabled = \"\"\"".to_string()),
            2 => Just(String::new()),
            1 => Just("# note".to_string()),
        ]
    }

    /// `[at]` for `[[at]]` is said as such (userpass15 #8).
    #[test]
    fn single_brackets_are_named() {
        let e = Script::parse("s.toml", "[at]\ntime_s = 10\nhvac.ac = false\n").unwrap_err();
        assert!(
            e.contains("`[at]` is a single table") && e.contains("`[[at]]`"),
            "{e}"
        );
        assert_eq!(single_brackets("[[at]]\n[ run ]\n"), Some("run"));
        assert_eq!(single_brackets("[[at]]\n[[run.at]]\n"), None);
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(512))]

        /// The line reader gives the whole-file reader's events (times, settings, lines, in
        /// order) wherever it takes a file, and leaves to it every file it does not take.
        #[test]
        fn the_line_reader_is_the_document_reader(
            lines in prop::collection::vec(piece(), 0..30),
            crlf: bool,
        ) {
            let text = lines.join(if crlf { "\r\n" } else { "\n" });
            let doc = Script::parse_document("s.toml", &text);
            // Where it does not take a file, the answer is the document reader's, by
            // construction.
            if let Some(events) = parse_plain(&text) {
                let doc = doc.expect("what the line reader takes, the document reader takes");
                prop_assert_eq!(doc.events(), events.as_slice());
            }
        }
    }

    #[test]
    fn the_line_reader_takes_what_to_toml_writes() {
        let s = Script::of_events(
            (0..50)
                .map(|i| Event {
                    time_s: i as f64 * 0.7,
                    setting: if i % 2 == 0 {
                        Setting::Fan(0.01 * i as f64)
                    } else {
                        Setting::Mode(ControlMode::Auto)
                    },
                    line: 0,
                })
                .collect(),
        );
        let text = s.to_toml();
        let plain = parse_plain(&text).expect("a plain timeline");
        assert_eq!(plain.len(), 50);
        assert_eq!(
            Script::parse_document("s", &text).unwrap().events(),
            plain.as_slice()
        );
    }

    #[test]
    fn parse_sort_and_write_back() {
        let text = "[[at]]\ntime_s = 300\nhvac.fan_kg_s = 0.1\ncontrol.mode = \"auto\"\n\n[[at]]\ntime_s = 120.0\n\"hvac.recirc\" = true\n";
        let s = Script::parse("s.toml", text).unwrap();
        assert_eq!(s.events().len(), 3);
        assert_eq!(s.events()[0].time_s, 120.0);
        assert_eq!(s.events()[0].setting, Setting::Recirc(true));
        assert_eq!(s.events()[0].line, 8);
        let again = Script::parse("again", &s.to_toml()).unwrap();
        assert_eq!(
            again
                .events()
                .iter()
                .map(|e| (e.time_s, e.setting))
                .collect::<Vec<_>>(),
            s.events()
                .iter()
                .map(|e| (e.time_s, e.setting))
                .collect::<Vec<_>>()
        );
    }

    /// A recorded session reads back as written: its header, its runs in order with their
    /// cycles and beginnings, each run's changes with their own lines.
    #[test]
    fn sessions_round_trip() {
        let s = Script {
            session: Some(Session {
                config: vec!["my.toml".into()],
                climate: Some("mild_spring".into()),
                set: vec!["hvac.heat=0.5".into(), "weather.file=\"a b.epw\"".into()],
                config_id: Some("0123456789abcdef".into()),
                rate: Some(2.5),
            }),
            runs: vec![
                Run {
                    cycle: Some("lap".into()),
                    began: "start".into(),
                    until_s: Some(34.5),
                    events: vec![Event {
                        time_s: 13.7,
                        setting: Setting::Ac(false),
                        line: 0,
                    }],
                },
                Run {
                    cycle: Some("lap".into()),
                    began: "restart".into(),
                    until_s: None,
                    events: Vec::new(),
                },
                Run {
                    cycle: Some("udds".into()),
                    began: "new cycle".into(),
                    until_s: Some(10.0),
                    events: vec![Event {
                        time_s: 0.0,
                        setting: Setting::Fan(0.07),
                        line: 0,
                    }],
                },
            ],
        };
        let text = s.to_toml();
        let back = Script::parse("s.toml", &text).unwrap();
        assert_eq!(back.session, s.session);
        assert_eq!(back.runs.len(), 3);
        for (b, r) in back.runs.iter().zip(&s.runs) {
            assert_eq!(
                (&b.cycle, &b.began, b.until_s),
                (&r.cycle, &r.began, r.until_s)
            );
            let plain = |v: &[Event]| v.iter().map(|e| (e.time_s, e.setting)).collect::<Vec<_>>();
            assert_eq!(plain(&b.events), plain(&r.events));
        }
        let line = back.runs[2].events[0].line;
        assert_eq!(
            text.lines().nth(line - 1),
            Some("hvac.fan_kg_s = 0.07"),
            "{text}"
        );
        // A session's runs are [[run]]s; a loose [[at]] beside them is refused.
        let e = Script::parse(
            "s.toml",
            "[[at]]\ntime_s = 1\nhvac.ac = true\n[[run]]\ncycle = \"lap\"\n",
        )
        .unwrap_err();
        assert!(e.contains("[[run.at]]"), "{e}");
    }

    /// A key no config has is a typo, and the message names the nearest live key; a config
    /// key that cannot change during a run says so.
    #[test]
    fn unknown_keys_say_the_nearest() {
        let e = Script::parse("s.toml", "[[at]]\ntime_s = 1\nhvac.recric = true\n").unwrap_err();
        assert_eq!(
            e,
            "s.toml: line 3: unknown key `hvac.recric`; did you mean `hvac.recirc`?"
        );
        let e =
            Script::parse("s.toml", "[[at]]\ntime_s = 1\nvehicle.mass_kg = 1500\n").unwrap_err();
        assert!(
            e.contains("`vehicle.mass_kg` cannot change during a run"),
            "{e}"
        );
        let e = Script::parse("s.toml", "[[at]]\ntime_s = 1\nvehicle.mas_kg = 1500\n").unwrap_err();
        assert!(
            e.contains("unknown key `vehicle.mas_kg`; did you mean `vehicle.mass_kg`?"),
            "{e}"
        );
    }

    #[test]
    fn errors_name_the_line() {
        let e = Script::parse("s.toml", "[[at]]\ntime_s = 10\nhvac.fan = 0.1\n").unwrap_err();
        assert!(
            e.contains("s.toml: line 3") && e.contains("hvac.fan"),
            "{e}"
        );
        let e = Script::parse(
            "s.toml",
            "[[at]]\ntime_s = 10\nhvac.ac = true\n\n[[at]]\nhvac.ac = true\n",
        )
        .unwrap_err();
        assert!(e.contains("line 5") && e.contains("time_s"), "{e}");
        let s = Script::parse("s.toml", "[[at]]\ntime_s = 10\nhvac.heat = 3\n").unwrap();
        let e = s
            .check("s.toml", &crate::config::Config::default())
            .unwrap_err();
        assert!(e.contains("line 3") && e.contains("hvac.heat = 3"), "{e}");
        let e = Script::parse("s.toml", "[[at]\n").unwrap_err();
        assert!(e.contains("line 1"), "{e}");
        let e = Script::parse("s.toml", "[[at]]\ntime_s = -1\nhvac.ac = true\n").unwrap_err();
        assert!(
            e.contains("line 2: time_s = -1 must be a finite number ≥ 0"),
            "{e}"
        );
        let e = Script::parse("s.toml", "[[at]]\nhvac.ac = true\ntime_s = \"x\"\n").unwrap_err();
        assert!(e.contains("line 3: `time_s` takes a number"), "{e}");
        // Past u32: refused, not wrapped to 0 people.
        let e = Script::parse(
            "s.toml",
            "[[at]]\ntime_s = 1\noccupants.count = 4294967296\n",
        )
        .unwrap_err();
        assert!(e.contains("line 3") && e.contains("occupants.count"), "{e}");
        let e = Script::parse(
            "s.toml",
            "[[at]]\ntime_s = 1\nhvac.ac = true\nhvac.ac = false\n",
        )
        .unwrap_err();
        assert!(e.contains("line 4") && e.contains("`hvac.ac`"), "{e}");
    }

    /// Each change carries the line it is written on: dotted, quoted and spaced keys, keys in
    /// a sub-table, the same key in many blocks.
    #[test]
    fn changes_carry_their_own_lines() {
        let mut text = String::new();
        let mut want = Vec::new();
        for i in 0..300 {
            let at = text.lines().count() + 1;
            match i % 3 {
                0 => {
                    text.push_str(&format!("[[at]]\ntime_s = {i}\nhvac.ac = true\n"));
                    want.push((i as f64, at + 2));
                }
                1 => {
                    text.push_str(&format!(
                        "\n[[at]]  # a comment\n\"hvac\" . \"fan_kg_s\" = 0.05\ntime_s = {i}\n"
                    ));
                    want.push((i as f64, at + 2));
                }
                _ => {
                    text.push_str(&format!(
                        "[[at]]\ntime_s = {i}\n[at.control]\nmode = \"auto\"\nsetpoint_c = 21\n"
                    ));
                    want.push((i as f64, at + 3));
                    want.push((i as f64, at + 4));
                }
            }
        }
        let s = Script::parse("s.toml", &text).unwrap();
        let got: Vec<(f64, usize)> = s.events().iter().map(|e| (e.time_s, e.line)).collect();
        assert_eq!(got, want);
    }
}
