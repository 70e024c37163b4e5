//! The parameter schema as data: each key declared once, with its type, its unit (from its
//! name: units are in the names), its range (a bound may be another key's value, plus an
//! offset), its one-line meaning, and the joint constraints between keys. The checks, `cabin
//! keys`, the workbench's clamps and docs/keys.md all read these tables; nothing parses a
//! range back out of a message.
//!
//! A table is generic over what it reads (`ModelParams` for the model's keys, `Config` for
//! the application's): each numeric row has a getter, so a check costs a few calls, not a
//! serialisation.
//!
//! It depends on nothing else in the crate but [`crate::check`], so any module may use it.

use std::collections::HashMap;

/// A range's end: a number, or another key's value plus `plus`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Lim {
    At(f64),
    Key { key: &'static str, plus: f64 },
}

impl From<f64> for Lim {
    fn from(v: f64) -> Lim {
        Lim::At(v)
    }
}

/// A bound that is `key`'s value.
pub fn key(key: &'static str) -> Lim {
    Lim::Key { key, plus: 0.0 }
}

/// A bound that is `key`'s value plus `plus`.
pub fn key_plus(key: &'static str, plus: f64) -> Lim {
    Lim::Key { key, plus }
}

type Get<P> = Box<dyn Fn(&P) -> Option<f64> + Send + Sync>;

/// What a key takes.
pub enum Type<P> {
    /// A number from `lo` to `hi`, both included; `None` from `get` when the key is absent
    /// (it has no default and is derived). `whole`: a whole number (a day, a count). `why`:
    /// the reason for the range, added to the error.
    Num {
        get: Get<P>,
        lo: Lim,
        hi: Lim,
        whole: bool,
        why: &'static str,
    },
    Bool,
    /// One of these words.
    Choice(&'static [&'static str]),
    /// A list; the words say what it must hold (its check is a [`Joint`] of its own).
    List(&'static str),
    /// Text, as these words describe it.
    Text(&'static str),
}

/// One key.
pub struct Spec<P> {
    /// Dotted, as `--set` takes it.
    pub key: String,
    pub ty: Type<P>,
    /// What it is, in one line.
    pub meaning: &'static str,
}

impl<P> Spec<P> {
    /// Its unit, from its name's suffix (`_c` °C, `_kg_s` kg/s, …); "" when it has none.
    pub fn unit(&self) -> &'static str {
        unit_of(&self.key)
    }
}

/// A constraint between keys that no one key's range states (absorptivity + transmissivity
/// at most 1; the air below boiling at the given pressure): the keys it reads, the rule as
/// `cabin keys` lists it, and its check, which answers the key to name (the one the user set
/// among `keys`, when `set` says so) and what to change.
pub struct Joint<P> {
    pub keys: Vec<String>,
    pub rule: String,
    #[allow(clippy::type_complexity)]
    pub check: Box<dyn Fn(&P, &dyn Fn(&str) -> bool) -> Result<(), String> + Send + Sync>,
}

/// A table: the keys in order and the joint constraints.
pub struct Schema<P> {
    pub specs: Vec<Spec<P>>,
    pub joints: Vec<Joint<P>>,
    index: HashMap<String, usize>,
    /// What a change of each key can break ([`Schema::check_key`]): the numeric keys whose
    /// range it bounds or that it is (in table order), and the joint constraints reading it.
    reach: HashMap<String, (Vec<usize>, Vec<usize>)>,
}

impl<P> Schema<P> {
    pub fn new(specs: Vec<Spec<P>>, joints: Vec<Joint<P>>) -> Schema<P> {
        let index: HashMap<String, usize> = specs
            .iter()
            .enumerate()
            .map(|(i, s)| (s.key.clone(), i))
            .collect();
        let mut reach: HashMap<String, (Vec<usize>, Vec<usize>)> = HashMap::new();
        for (i, s) in specs.iter().enumerate() {
            reach.entry(s.key.clone()).or_default().0.push(i);
            if let Type::Num { lo, hi, .. } = &s.ty {
                for l in [lo, hi] {
                    if let Lim::Key { key, .. } = l {
                        let r = &mut reach.entry(key.to_string()).or_default().0;
                        if r.last() != Some(&i) {
                            r.push(i);
                        }
                    }
                }
            }
        }
        for (j, c) in joints.iter().enumerate() {
            for k in &c.keys {
                reach.entry(k.clone()).or_default().1.push(j);
            }
        }
        for (specs, _) in reach.values_mut() {
            specs.sort_unstable();
            specs.dedup();
        }
        Schema {
            specs,
            joints,
            index,
            reach,
        }
    }

    pub fn get(&self, key: &str) -> Option<&Spec<P>> {
        self.index.get(key).map(|i| &self.specs[*i])
    }

    /// `key`'s value in `p` (a numeric key that is present).
    pub fn value(&self, p: &P, key: &str) -> Option<f64> {
        match &self.get(key)?.ty {
            Type::Num { get, .. } => get(p),
            _ => None,
        }
    }

    /// A bound's value in `p` (a key bound whose key is absent: no bound, `missing`).
    fn lim(&self, p: &P, l: Lim, missing: f64) -> f64 {
        match l {
            Lim::At(v) => v,
            Lim::Key { key, plus } => self.value(p, key).map_or(missing, |v| v + plus),
        }
    }

    /// `key`'s range in `p` (its key bounds at their values there).
    pub fn range(&self, p: &P, key: &str) -> Option<(f64, f64)> {
        match &self.get(key)?.ty {
            Type::Num { lo, hi, .. } => Some((
                self.lim(p, *lo, f64::NEG_INFINITY),
                self.lim(p, *hi, f64::INFINITY),
            )),
            _ => None,
        }
    }

    /// `v` inside `key`'s range in `p` (the workbench's clamp); `v` for a key with none.
    pub fn clamp(&self, p: &P, key: &str, v: f64) -> f64 {
        match self.range(p, key) {
            Some((lo, hi)) if lo <= hi => v.clamp(lo, hi),
            _ => v,
        }
    }

    /// Every range and joint constraint, the first failure as a message naming its key.
    /// First each key's fixed bounds (so that a key out of its own range is named as such),
    /// then the bounds that are other keys, then the joint constraints. `set` says which keys
    /// the user set: a bound broken by setting the key it follows names that key.
    pub fn check(&self, p: &P, set: &dyn Fn(&str) -> bool) -> Result<(), String> {
        for s in &self.specs {
            self.check_fixed(p, s)?;
        }
        for s in &self.specs {
            self.check_keyed(p, s, set)?;
        }
        for j in &self.joints {
            (j.check)(p, set)?;
        }
        Ok(())
    }

    /// [`check`](Self::check) after a change of `key` alone, in `p` that passed it before:
    /// only what that change can break — its own range, the ranges it bounds and the joint
    /// constraints that read it — in `check`'s order, so the first failure is the one
    /// `check` would give. A live change costs a few of these calls, not the whole table
    /// (a property test holds the two together). A key not in the table: the whole check.
    pub fn check_key(&self, p: &P, key: &str, set: &dyn Fn(&str) -> bool) -> Result<(), String> {
        let Some((specs, joints)) = self.reach.get(key) else {
            return self.check(p, set);
        };
        for &i in specs {
            self.check_fixed(p, &self.specs[i])?;
        }
        for &i in specs {
            self.check_keyed(p, &self.specs[i], set)?;
        }
        for &j in joints {
            (self.joints[j].check)(p, set)?;
        }
        Ok(())
    }

    /// A numeric key against the bounds of its range that are numbers.
    fn check_fixed(&self, p: &P, s: &Spec<P>) -> Result<(), String> {
        let Some((v, lo, hi, why)) = set_number(p, s) else {
            return Ok(());
        };
        let fixed = |l: &Lim, missing: f64| match l {
            Lim::At(x) => *x,
            Lim::Key { .. } => missing,
        };
        let (l, h) = (fixed(lo, f64::NEG_INFINITY), fixed(hi, f64::INFINITY));
        if !(v.is_finite() && v >= l && v <= h) {
            return Err(self.out_of_range(p, s, v, why));
        }
        Ok(())
    }

    /// A numeric key against the bounds of its range that are other keys.
    fn check_keyed(&self, p: &P, s: &Spec<P>, set: &dyn Fn(&str) -> bool) -> Result<(), String> {
        let Some((v, lo, hi, why)) = set_number(p, s) else {
            return Ok(());
        };
        for (bound, low) in [(lo, true), (hi, false)] {
            let Lim::Key { key: b, plus } = *bound else {
                continue;
            };
            let Some(bv) = self.value(p, b) else { continue };
            let ok = if low { v >= bv + plus } else { v <= bv + plus };
            if ok {
                continue;
            }
            if set(b) && !set(&s.key) {
                return Err(followed(&s.key, v, b, bv, plus, low));
            }
            return Err(self.out_of_range(p, s, v, why));
        }
        Ok(())
    }

    /// `key = v is out of range (allowed LO to HI)`, a bound that is a key shown as
    /// `cabin keys` shows it, then the reason.
    fn out_of_range(&self, p: &P, s: &Spec<P>, v: f64, why: &str) -> String {
        let Type::Num { lo, hi, .. } = &s.ty else {
            unreachable!("ranges are of numbers")
        };
        let show = |l: &Lim| match *l {
            Lim::At(x) => format!("{x}"),
            Lim::Key { key, plus } => {
                let at = self.value(p, key).map_or(String::new(), |x| {
                    format!(" ({})", crate::check::shown(x + plus))
                });
                format!("{}{at}", shown_bound(key, plus))
            }
        };
        let why = if why.is_empty() {
            String::new()
        } else {
            format!(": {why}")
        };
        format!(
            "{} = {} is out of range (allowed {} to {}){why}",
            s.key,
            crate::check::shown(v),
            show(lo),
            show(hi)
        )
    }
}

/// A numeric key's value and its range, reason included; `None` for a key of another type
/// or a number left unset.
fn set_number<'s, P>(p: &P, s: &'s Spec<P>) -> Option<(f64, &'s Lim, &'s Lim, &'static str)> {
    let Type::Num {
        get, lo, hi, why, ..
    } = &s.ty
    else {
        return None;
    };
    get(p).map(|v| (v, lo, hi, *why))
}

/// A bound that is another key, as `cabin keys` shows it: `key`, `key + d` or `key − d`.
fn shown_bound(key: &str, plus: f64) -> String {
    match plus {
        0.0 => key.to_string(),
        d if d > 0.0 => format!("{key} + {d}"),
        d => format!("{key} − {}", -d),
    }
}

/// The message when setting `b` broke the range of `k`, which follows `b`: names `b`, the
/// key the user set, and what to change.
fn followed(k: &str, v: f64, b: &str, bv: f64, plus: f64, low: bool) -> String {
    let n = crate::check::shown;
    let rel = shown_bound(b, plus);
    if low {
        format!(
            "{b} = {} is too high: {k} = {} must be at least {rel}; set {b} to at most {}, \
             or raise {k}",
            n(bv),
            n(v),
            n(v - plus)
        )
    } else {
        format!(
            "{b} = {} is too low: {k} = {} may be at most {rel}; set {b} to at least {}, \
             or lower {k}",
            n(bv),
            n(v),
            n(v - plus)
        )
    }
}

/// A numeric row: `key` from `lo` to `hi`.
pub fn num<P>(
    key: impl Into<String>,
    get: impl Fn(&P) -> f64 + Send + Sync + 'static,
    lo: impl Into<Lim>,
    hi: impl Into<Lim>,
    meaning: &'static str,
) -> Spec<P> {
    Spec {
        key: key.into(),
        ty: Type::Num {
            get: Box::new(move |p| Some(get(p))),
            lo: lo.into(),
            hi: hi.into(),
            whole: false,
            why: "",
        },
        meaning,
    }
}

/// A numeric row for a key without a default (absent: derived).
pub fn opt<P>(
    key: impl Into<String>,
    get: impl Fn(&P) -> Option<f64> + Send + Sync + 'static,
    lo: impl Into<Lim>,
    hi: impl Into<Lim>,
    meaning: &'static str,
) -> Spec<P> {
    Spec {
        key: key.into(),
        ty: Type::Num {
            get: Box::new(get),
            lo: lo.into(),
            hi: hi.into(),
            whole: false,
            why: "",
        },
        meaning,
    }
}

/// A row of another type.
pub fn other<P>(key: impl Into<String>, ty: Type<P>, meaning: &'static str) -> Spec<P> {
    Spec {
        key: key.into(),
        ty,
        meaning,
    }
}

impl<P> Spec<P> {
    /// A whole number (a day, a count).
    pub fn whole(mut self) -> Self {
        if let Type::Num { whole, .. } = &mut self.ty {
            *whole = true;
        }
        self
    }

    /// The range's reason, added to its error.
    pub fn why(mut self, reason: &'static str) -> Self {
        if let Type::Num { why, .. } = &mut self.ty {
            *why = reason;
        }
        self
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

#[cfg(test)]
mod tests {
    use super::*;

    struct P {
        a: f64,
        b: f64,
    }

    fn table() -> Schema<P> {
        Schema::new(
            vec![
                num("s.a", |p: &P| p.a, 0.0, key("s.b"), "a"),
                num("s.b", |p: &P| p.b, 1.0, 10.0, "b"),
            ],
            vec![],
        )
    }

    #[test]
    fn a_key_out_of_its_own_range_is_named_before_the_keys_it_follows() {
        let t = table();
        let none = |_: &str| false;
        assert!(t.check(&P { a: 2.0, b: 5.0 }, &none).is_ok());
        // b out of its own range: b is named, though a is then above it too.
        let e = t.check(&P { a: 2.0, b: 0.5 }, &none).unwrap_err();
        assert_eq!(e, "s.b = 0.5 is out of range (allowed 1 to 10)");
        // a above b: a is named with the bound that is b.
        let e = t.check(&P { a: 6.0, b: 5.0 }, &none).unwrap_err();
        assert_eq!(e, "s.a = 6 is out of range (allowed 0 to s.b (5))");
        // b set below a: b is named, and what to change.
        let e = t.check(&P { a: 6.0, b: 5.0 }, &|k| k == "s.b").unwrap_err();
        assert!(
            e.starts_with("s.b = 5 is too low: s.a = 6 may be at most s.b; set s.b to at least 6"),
            "{e}"
        );
        assert_eq!(t.range(&P { a: 0.0, b: 3.0 }, "s.a"), Some((0.0, 3.0)));
        assert_eq!(t.clamp(&P { a: 0.0, b: 3.0 }, "s.a", 7.0), 3.0);
        assert!(
            t.check(
                &P {
                    a: f64::NAN,
                    b: 5.0
                },
                &none
            )
            .is_err()
        );
    }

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
}
