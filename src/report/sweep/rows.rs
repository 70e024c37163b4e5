//! The CSV's columns (the grid's, then the summary's fields) and a run's row.

use super::*;
use crate::output::rfc4180::field;

/// The summary's fields that describe the run rather than its result, in the order the rows
/// give them (after the grid's own inputs); the results follow in the summary's order, the
/// wall-clock time last.
pub(super) const INPUT_FIELDS: [&str; 9] = [
    "powertrain",
    "control_mode",
    "convection_model",
    "ideal_mode",
    "t_amb_c",
    "dt_s",
    "duration_s",
    "distance_m",
    "steps",
];

/// Every summary field a row has (the optional ones too, so every row of every shard has
/// the same columns), `cycle` aside (the row has its own): inputs first, then results.
pub fn fields_of(s: &Summary) -> Vec<String> {
    let mut full = s.clone();
    for f in [
        &mut full.coolant_boiling_s,
        &mut full.fuel_hvac_g,
        &mut full.fuel_hvac_l,
        &mut full.fuel_hvac_l_per_100km,
        &mut full.fuel_traction_l,
        &mut full.fuel_traction_l_per_100km,
        &mut full.fuel_hvac_pct,
        &mut full.ev_hvac_kwh,
        &mut full.ev_drive_kwh,
        &mut full.ev_range_penalty_pct,
    ] {
        f.get_or_insert(0.0);
    }
    let all = declared_order(&full);
    let results = all
        .iter()
        .filter(|k| *k != "cycle" && *k != "wall_s" && !INPUT_FIELDS.contains(&k.as_str()));
    INPUT_FIELDS
        .iter()
        .filter(|k| all.iter().any(|a| a == *k))
        .map(|k| k.to_string())
        .chain(results.cloned())
        .chain(std::iter::once("wall_s".to_string()))
        .collect()
}

/// The summary's keys in the order it declares them (a `serde_json::Map` sorts them; the
/// text serde writes keeps the struct's order).
pub(super) fn declared_order(s: &Summary) -> Vec<String> {
    struct Keys(Vec<String>);
    impl<'de> serde::Deserialize<'de> for Keys {
        fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Keys, D::Error> {
            struct V;
            impl<'de> serde::de::Visitor<'de> for V {
                type Value = Keys;
                fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                    f.write_str("a map")
                }
                fn visit_map<A: serde::de::MapAccess<'de>>(
                    self,
                    mut m: A,
                ) -> Result<Keys, A::Error> {
                    let mut keys = Vec::new();
                    while let Some((k, serde::de::IgnoredAny)) = m.next_entry::<String, _>()? {
                        keys.push(k);
                    }
                    Ok(Keys(keys))
                }
            }
            d.deserialize_map(V)
        }
    }
    serde_json::to_string(s)
        .ok()
        .and_then(|t| serde_json::from_str::<Keys>(&t).ok())
        .map(|k| k.0)
        .unwrap_or_default()
}

/// A result as the CSV gives it: six significant digits, so the float noise of the sums
/// (`0.30000000000000004`) does not reach the file; exponent form when huge or tiny.
pub fn number(v: f64) -> String {
    if !v.is_finite() {
        return v.to_string();
    }
    let rounded: f64 = format!("{v:.5e}").parse().unwrap_or(v);
    crate::output::fmt::shown(rounded)
}

/// The header: run, cycle, climate, the grid's keys, the summary's fields (inputs, results,
/// wall time), the identity.
pub(super) fn header(o: &SweepOptions, fields: &[String]) -> String {
    let mut out = String::from("run,cycle,climate");
    for (k, _) in &o.grid {
        out.push(',');
        out.push_str(&field(k));
    }
    for f in fields.iter().map(String::as_str).chain(ID_COLUMNS) {
        out.push(',');
        out.push_str(&field(f));
    }
    out
}

/// One row, with its line end.
pub(super) fn row(
    j: &Job,
    s: &Summary,
    fields: &[String],
    id: &str,
    runs: usize,
    shard: Shard,
) -> String {
    let m = match serde_json::to_value(s) {
        Ok(serde_json::Value::Object(m)) => m,
        _ => serde_json::Map::new(),
    };
    // The user's strings (a cycle file, a climate, a grid value) quoted per RFC 4180.
    let mut out = format!(
        "{},{},{}",
        j.run,
        field(&j.cycle),
        field(j.climate.as_deref().unwrap_or(""))
    );
    for s in &j.sets {
        out.push(',');
        out.push_str(&field(s.split_once('=').map(|x| x.1).unwrap_or("")));
    }
    for f in fields {
        out.push(',');
        match m.get(f) {
            Some(serde_json::Value::String(s)) => out.push_str(&field(s)),
            Some(serde_json::Value::Null) | None => {}
            Some(serde_json::Value::Number(n)) if n.is_f64() => {
                out.push_str(&number(n.as_f64().unwrap_or(f64::NAN)))
            }
            Some(v) => out.push_str(&v.to_string()),
        }
    }
    out.push_str(&format!(",{id},{runs},{shard}\n"));
    out
}
