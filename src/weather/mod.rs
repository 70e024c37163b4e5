//! Weather files: a year of hourly weather at one place, read from EnergyPlus EPW
//! ([`epw`]) or NREL TMY3 CSV ([`tmy3`]), and interpolated to any instant of a run.
//!
//! Time is local standard time of the file's time zone (no daylight saving), in hours from
//! Jan 1 00:00 of a 365-day year; a run that passes Dec 31 24:00 goes on at Jan 1 (the year
//! wraps). Both formats stamp each record with the hour that *ends* it (hour 1 = 00:00–01:00):
//! temperatures, humidity, pressure and wind are the values at the stamp, the irradiances
//! are the energy of the hour before it (Wh/m², i.e. the hour's mean W/m²), so they are
//! placed at the middle of their hour. Between those points every quantity is linear in
//! time (wind direction along the shorter arc). docs/model.md gives the sources.

pub mod epw;
pub mod tmy3;

use crate::physics::psychro;
use serde::{Deserialize, Serialize};
use std::collections::HashMap;
use std::fmt;
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex, OnceLock};
use std::time::SystemTime;

/// Records in a (365-day) year of hourly data.
pub const HOURS_PER_YEAR: usize = 8760;
/// The longest run of missing hours filled by interpolation; a longer gap is refused.
pub const MAX_GAP_H: usize = 24;
/// Weather files larger than this are refused before reading (a year of EPW is ≈ 1.6 MB).
pub const MAX_FILE_BYTES: u64 = 64 << 20;

/// A weather input error with the file, line and field it concerns.
#[derive(Debug, Clone, PartialEq)]
pub struct WeatherError {
    pub file: String,
    pub line: Option<usize>,
    pub field: Option<String>,
    pub msg: String,
}

impl fmt::Display for WeatherError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.file)?;
        if let Some(l) = self.line {
            write!(f, ": line {l}")?;
        }
        if let Some(c) = &self.field {
            write!(f, ": field `{c}`")?;
        }
        write!(f, ": {}", self.msg)
    }
}

impl std::error::Error for WeatherError {}

pub(crate) fn err(
    file: &str,
    line: Option<usize>,
    field: Option<&str>,
    msg: impl Into<String>,
) -> WeatherError {
    WeatherError {
        file: file.to_string(),
        line,
        field: field.map(str::to_string),
        msg: msg.into(),
    }
}

/// Where the weather was observed.
#[derive(Debug, Clone, PartialEq)]
pub struct Location {
    pub name: String,
    /// Degrees north.
    pub latitude_deg: f64,
    /// Degrees east (west negative), as both formats give it.
    pub longitude_deg: f64,
    /// The file's time zone: hours from UTC of its local standard time.
    pub utc_offset_h: f64,
    pub elevation_m: f64,
}

/// Which reader a file was read with.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    Epw,
    Tmy3,
}

/// One hourly record after missing values were filled (signs and units as the names say).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Hour {
    /// Calendar stamp of the record: the hour (1..=24) ends at the stamp.
    pub month: u32,
    pub day: u32,
    pub hour: u32,
    /// Line of the file it was read from.
    pub line: usize,
    pub t_dry_c: f64,
    /// As the file gives it; NaN where the file had none (humidity then came from RH).
    pub t_dew_c: f64,
    /// As the file gives it, 0..1.1; NaN where missing.
    pub rh: f64,
    pub p_pa: f64,
    /// Humidity ratio, kg water per kg dry air: from the dew point, or from RH without it
    /// (both over liquid water, as the files mean them).
    pub w_kg_kg: f64,
    /// Hour-ending irradiances, W/m² (mean over the hour).
    pub ghi_w_m2: f64,
    pub dni_w_m2: f64,
    pub dhi_w_m2: f64,
    pub wind_mps: f64,
    /// Meteorological convention: where the wind comes *from*, degrees clockwise from north.
    pub wind_from_deg: f64,
}

/// The weather at one instant.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct WeatherSample {
    pub t_dry_c: f64,
    /// Dew point over liquid water (the meteorological one), °C.
    pub t_dew_c: f64,
    /// Relative humidity, 0..1, as the model defines it (`psychro::rh_from_w`: over ice below
    /// 0 °C), so `psychro::w_from_rh(t_dry_c, rh, p_pa)` gives back `w_kg_kg`.
    pub rh: f64,
    pub w_kg_kg: f64,
    pub p_pa: f64,
    pub ghi_w_m2: f64,
    pub dni_w_m2: f64,
    pub dhi_w_m2: f64,
    pub wind_mps: f64,
    /// Where the wind comes from, degrees clockwise from north (0..360).
    pub wind_from_deg: f64,
}

/// A year of hourly weather.
#[derive(Debug, Clone, PartialEq)]
pub struct Weather {
    pub file: String,
    pub format: Format,
    pub location: Location,
    /// Exactly [`HOURS_PER_YEAR`] records, Jan 1 hour 1 to Dec 31 hour 24.
    pub hours: Vec<Hour>,
    /// What was filled: (field, hours filled by interpolation, or by the standard atmosphere).
    pub filled: Vec<(String, usize)>,
}

/// Days in each month of the 365-day year the files use.
const MONTH_DAYS: [u32; 12] = [31, 28, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31];

/// Day of the year (1-based) of a date in a 365-day year; `None` for a day that is not in it
/// (Feb 29 included).
pub fn day_of_year(month: u32, day: u32) -> Option<u32> {
    if !(1..=12).contains(&month) || day == 0 || day > MONTH_DAYS[month as usize - 1] {
        return None;
    }
    Some(MONTH_DAYS[..month as usize - 1].iter().sum::<u32>() + day)
}

/// Month and day of a day of the year (1..=365).
pub fn month_day(doy: u32) -> (u32, u32) {
    let mut d = doy;
    for (m, &n) in MONTH_DAYS.iter().enumerate() {
        if d <= n {
            return (m as u32 + 1, d);
        }
        d -= n;
    }
    (12, 31)
}

/// When a run starts in the weather year: `MM-DDTHH:MM`, local standard time of the file.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Start {
    pub month: u32,
    pub day: u32,
    pub hour: u32,
    pub minute: u32,
}

impl Start {
    pub fn parse(s: &str) -> Result<Start, String> {
        let bad = || {
            format!(
                "`{s}` is not a start time: write MM-DDTHH:MM, e.g. 07-21T14:00 (local standard time)"
            )
        };
        let b = s.trim().as_bytes();
        if b.len() != 11 || b[2] != b'-' || b[5] != b'T' || b[8] != b':' {
            return Err(bad());
        }
        let num = |i: usize| -> Result<u32, String> {
            match (b[i], b[i + 1]) {
                (x @ b'0'..=b'9', y @ b'0'..=b'9') => Ok(((x - b'0') * 10 + (y - b'0')) as u32),
                _ => Err(bad()),
            }
        };
        let st = Start {
            month: num(0)?,
            day: num(3)?,
            hour: num(6)?,
            minute: num(9)?,
        };
        if !(1..=12).contains(&st.month) {
            return Err(format!("`{s}`: month {} is not 01 to 12", st.month));
        }
        if st.month == 2 && st.day == 29 {
            return Err(format!(
                "`{s}`: weather years have 365 days (no Feb 29); start on 02-28 or 03-01"
            ));
        }
        if day_of_year(st.month, st.day).is_none() {
            return Err(format!("`{s}`: month {} has no day {}", st.month, st.day));
        }
        if st.hour > 23 || st.minute > 59 {
            return Err(format!(
                "`{s}`: the time must be 00:00 to 23:59 (write 24:00 as the next day's 00:00)"
            ));
        }
        Ok(st)
    }

    /// Hours from Jan 1 00:00.
    pub fn hour_of_year(&self) -> f64 {
        let doy = day_of_year(self.month, self.day).unwrap_or(1);
        ((doy - 1) * 24 + self.hour) as f64 + self.minute as f64 / 60.0
    }
}

/// Day of the year (1..=365) and clock time (0..24 h, local standard) of an hour of the
/// year, wrapped into the year: what the sun's position needs.
pub fn calendar(t_year_h: f64) -> (u32, f64) {
    let t = t_year_h.rem_euclid(HOURS_PER_YEAR as f64);
    let day = (t / 24.0).floor().min(364.0);
    (day as u32 + 1, t - day * 24.0)
}

/// The weather file and the start of the run in it (config section `[weather]`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct WeatherParams {
    /// An EPW (`.epw`) or TMY3 CSV file; empty means none (the configured ambient and the
    /// clear-sky sun).
    pub file: String,
    /// Where in the file's year the run starts, `MM-DDTHH:MM` local standard time.
    pub start: String,
}

impl Default for WeatherParams {
    fn default() -> Self {
        WeatherParams {
            file: String::new(),
            start: "07-21T14:00".into(),
        }
    }
}

impl WeatherParams {
    pub fn validate(&self) -> Result<(), String> {
        Start::parse(&self.start).map_err(|m| format!("weather.start: {m}"))?;
        Ok(())
    }

    /// The start as hours from Jan 1 00:00.
    pub fn start_hour_of_year(&self) -> Result<f64, String> {
        Start::parse(&self.start)
            .map(|s| s.hour_of_year())
            .map_err(|m| format!("weather.start: {m}"))
    }

    /// Read the file, when one is named (once per process: [`Weather::shared`]).
    pub fn load(&self) -> Result<Option<Arc<Weather>>, String> {
        if self.file.is_empty() {
            return Ok(None);
        }
        Weather::shared(Path::new(&self.file))
            .map(Some)
            .map_err(|e| format!("weather.file: {e}"))
    }
}

/// The quantities each record holds, in the order of [`Raw::values`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Q {
    Dry = 0,
    Dew,
    Rh,
    P,
    Ghi,
    Dni,
    Dhi,
    WindDir,
    WindSpeed,
}

pub(crate) const NQ: usize = 9;

/// A value column of the records, as both readers read it: its name in the format's
/// documentation (and in messages), the quantity, the limits in the file's units (the EPW
/// dictionary's) and the factor to SI.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Column {
    pub name: &'static str,
    pub q: Q,
    pub lo: f64,
    pub hi: f64,
    pub scale: f64,
    /// Why the limits are where they are, when narrower than the format's own (every value
    /// inside them runs to a finite end; the message gives this after the range).
    pub why: &'static str,
}

/// The reasons for the limits both readers narrow from the EPW dictionary's.
pub(crate) const WHY_AIR_C: &str = "the highest air temperature ever measured is 56.7 °C";
pub(crate) const WHY_P: &str =
    "the model's range (ambient.p_pa): 50 kPa is about 5,600 m up, above the highest roads";
pub(crate) const WHY_SUN: &str = "the sun gives at most 1,412 W/m² above the atmosphere (the format's 9,999 is its missing code)";
/// The highest station: its standard atmosphere (50.5 kPa) is within the pressure limit.
pub(crate) const MAX_ELEVATION_M: f64 = 5500.0;
pub(crate) const WHY_ELEVATION: &str =
    "the standard atmosphere above 5,500 m is below the 50 kPa the model takes";

impl Column {
    /// This column's value in a record's field `text`: `None` when `missing` says the number
    /// read is the format's missing code, else within the limits, in SI units.
    pub(crate) fn read(
        &self,
        file: &str,
        line: usize,
        text: &str,
        missing: impl Fn(f64) -> bool,
    ) -> Result<Option<f64>, WeatherError> {
        let x = number(file, line, self.name, text)?;
        if missing(x) {
            return Ok(None);
        }
        Ok(Some(
            in_range_why(file, line, self.name, x, self.lo, self.hi, self.why)? * self.scale,
        ))
    }
}

/// The columns' names by quantity (for the messages of [`Weather::assemble`]).
pub(crate) fn names<'a>(cols: impl IntoIterator<Item = &'a Column>) -> [&'static str; NQ] {
    let mut n = [""; NQ];
    for c in cols {
        n[c.q as usize] = c.name;
    }
    n
}

/// A reader's guard against a file longer than a year (read no further than needed to say so).
pub(crate) fn check_count(file: &str, line: usize, records: usize) -> Result<(), WeatherError> {
    if records > HOURS_PER_YEAR + 24 {
        return Err(err(
            file,
            Some(line),
            None,
            "more records than a year of hourly data",
        ));
    }
    Ok(())
}

/// A record as a reader found it: `None` for a missing value.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Raw {
    pub line: usize,
    pub month: u32,
    pub day: u32,
    pub hour: u32,
    /// Indexed by [`Q`]; units already SI (°C, fraction, Pa, W/m², degrees, m/s).
    pub values: [Option<f64>; NQ],
}

/// Standard-atmosphere pressure at an elevation, Pa (ASHRAE HOF 2017 ch. 1 eq. 3).
pub fn p_standard_pa(elevation_m: f64) -> f64 {
    psychro::P_STD_PA * (1.0 - 2.255_77e-5 * elevation_m).powf(5.2559)
}

/// The records, a leap day left out, are the year's hours in order: Jan 1 hour 1 to Dec 31
/// hour 24, neither more nor fewer.
fn check_the_year(file: &str, raws: &[Raw]) -> Result<(), WeatherError> {
    for (k, r) in raws.iter().enumerate() {
        if k >= HOURS_PER_YEAR {
            return Err(err(
                file,
                Some(r.line),
                None,
                format!("more than {HOURS_PER_YEAR} hourly records: a weather file holds one year"),
            ));
        }
        let (m, d) = month_day(k as u32 / 24 + 1);
        let h = k as u32 % 24 + 1;
        if (r.month, r.day, r.hour) != (m, d, h) {
            return Err(err(
                file,
                Some(r.line),
                None,
                format!(
                    "expected the record of {m:02}/{d:02} hour {h}, found {:02}/{:02} hour {} \
                     (records must be hourly, in order, from Jan 1 hour 1 to Dec 31 hour 24)",
                    r.month, r.day, r.hour
                ),
            ));
        }
    }
    if raws.len() < HOURS_PER_YEAR {
        return Err(err(
            file,
            raws.last().map(|r| r.line),
            None,
            format!(
                "the data end after {} hourly records: a weather file must cover the year ({HOURS_PER_YEAR} hours)",
                raws.len()
            ),
        ));
    }
    Ok(())
}

/// The humidity ratio of each record, kg/kg: from the dew point, else from RH, else filled
/// between neighbours; what was derived or filled is added to `filled`.
fn humidity_ratios(
    file: &str,
    raws: &[Raw],
    names: [&str; NQ],
    t_dry: &[f64],
    p: &[f64],
    filled: &mut Vec<(String, usize)>,
) -> Result<Vec<Option<f64>>, WeatherError> {
    // Both are relative to liquid water, also below 0 °C (the meteorological convention).
    let mut w: Vec<Option<f64>> = raws
        .iter()
        .enumerate()
        .map(
            |(k, r)| match (r.values[Q::Dew as usize], r.values[Q::Rh as usize]) {
                (Some(dp), _) => Some(psychro::w_from_pw(p_ws_water_pa(dp), p[k])),
                (None, Some(rh)) => Some(psychro::w_from_pw(rh * p_ws_water_pa(t_dry[k]), p[k])),
                (None, None) => None,
            },
        )
        .collect();
    let from_rh = raws
        .iter()
        .filter(|r| r.values[Q::Dew as usize].is_none() && r.values[Q::Rh as usize].is_some())
        .count();
    if from_rh > 0 {
        filled.push((
            format!(
                "{} (humidity from {})",
                names[Q::Dew as usize],
                names[Q::Rh as usize]
            ),
            from_rh,
        ));
    }
    let n = fill_gaps(&mut w, false).map_err(|(i, msg)| {
        err(
            file,
            Some(raws[i].line),
            Some(names[Q::Dew as usize]),
            format!("{msg} (and so is `{}`)", names[Q::Rh as usize]),
        )
    })?;
    if n > 0 {
        filled.push((
            format!("{} and {}", names[Q::Dew as usize], names[Q::Rh as usize]),
            n,
        ));
    }
    Ok(w)
}

impl Weather {
    /// Read a weather file: EPW by its `.epw` extension or its `LOCATION` first line, TMY3
    /// CSV otherwise.
    pub fn load(p: &Path) -> Result<Weather, WeatherError> {
        let file = p.display().to_string();
        // Read no further than the limit whatever the file is (`/dev/zero`, a pipe).
        let bytes = crate::check::read_bytes(p, MAX_FILE_BYTES).map_err(|e| {
            let msg = e.strip_prefix(&format!("{file}: ")).unwrap_or(&e);
            err(
                &file,
                None,
                None,
                format!("{msg} (a year of hourly EPW is about 1.6 MB)"),
            )
        })?;
        // EPW files from some converters are Latin-1 in their place names: decode lossily
        // rather than refuse (the numbers are ASCII).
        if let Some(m) = crate::check::utf16(&bytes) {
            return Err(err(&file, Some(1), None, m.to_string()));
        }
        let text = String::from_utf8_lossy(&bytes);
        Weather::parse(&file, &text)
    }

    /// [`load`](Self::load) once per process: every run of a sweep (and each restart of the
    /// workbench) that names the same file shares one reading of it. A file that changed on
    /// disk since (its length or modification time) is read again.
    pub fn shared(p: &Path) -> Result<Arc<Weather>, WeatherError> {
        type Cache = HashMap<PathBuf, (u64, Option<SystemTime>, Arc<Weather>)>;
        static CACHE: OnceLock<Mutex<Cache>> = OnceLock::new();
        let file = p.display().to_string();
        let meta = std::fs::metadata(p).map_err(|e| err(&file, None, None, e.to_string()))?;
        let stamp = (meta.len(), meta.modified().ok());
        // Held while a file is read, so threads asking for it at once read it once.
        let mut cache = CACHE
            .get_or_init(Default::default)
            .lock()
            .unwrap_or_else(|e| e.into_inner());
        if let Some((len, modified, w)) = cache.get(p)
            && (*len, *modified) == stamp
        {
            return Ok(w.clone());
        }
        let w = Arc::new(Weather::load(p)?);
        cache.insert(p.to_path_buf(), (stamp.0, stamp.1, w.clone()));
        Ok(w)
    }

    /// Parse a weather file's text (`file` names it in messages).
    pub fn parse(file: &str, text: &str) -> Result<Weather, WeatherError> {
        let text = text.strip_prefix('\u{feff}').unwrap_or(text);
        let is_epw = file.to_ascii_lowercase().ends_with(".epw")
            || text
                .trim_start()
                .to_ascii_uppercase()
                .starts_with("LOCATION");
        if is_epw {
            epw::parse(file, text)
        } else {
            tmy3::parse(file, text)
        }
    }

    /// Check the records form the year, fill what is missing, derive the humidity ratio.
    pub(crate) fn assemble(
        file: &str,
        format: Format,
        location: Location,
        raws: Vec<Raw>,
        names: [&str; NQ],
    ) -> Result<Weather, WeatherError> {
        // A leap day in an actual-year file is left out: dates keep their meaning.
        let raws: Vec<Raw> = raws
            .into_iter()
            .filter(|r| !(r.month == 2 && r.day == 29))
            .collect();
        check_the_year(file, &raws)?;
        let lines: Vec<usize> = raws.iter().map(|r| r.line).collect();
        let mut filled = Vec::new();
        let mut column = |q: Q, circular: bool| -> Result<Vec<f64>, WeatherError> {
            let mut v: Vec<Option<f64>> = raws.iter().map(|r| r.values[q as usize]).collect();
            let n = fill_gaps(&mut v, circular)
                .map_err(|(i, msg)| err(file, Some(lines[i]), Some(names[q as usize]), msg))?;
            if n > 0 {
                filled.push((names[q as usize].to_string(), n));
            }
            Ok(v.into_iter().map(|x| x.unwrap_or(f64::NAN)).collect())
        };
        let t_dry = column(Q::Dry, false)?;
        let ghi = column(Q::Ghi, false)?;
        let dni = column(Q::Dni, false)?;
        let dhi = column(Q::Dhi, false)?;
        let wind = column(Q::WindSpeed, false)?;
        let wdir = column(Q::WindDir, true)?;
        let p = if raws.iter().all(|r| r.values[Q::P as usize].is_none()) {
            // No pressure at all: the standard atmosphere at the station's elevation.
            filled.push((
                format!("{} (standard atmosphere)", names[Q::P as usize]),
                HOURS_PER_YEAR,
            ));
            vec![p_standard_pa(location.elevation_m); HOURS_PER_YEAR]
        } else {
            column(Q::P, false)?
        };
        let w = humidity_ratios(file, &raws, names, &t_dry, &p, &mut filled)?;
        let hours = raws
            .iter()
            .enumerate()
            .map(|(k, r)| Hour {
                month: r.month,
                day: r.day,
                hour: r.hour,
                line: r.line,
                t_dry_c: t_dry[k],
                t_dew_c: r.values[Q::Dew as usize].unwrap_or(f64::NAN),
                rh: r.values[Q::Rh as usize].unwrap_or(f64::NAN),
                p_pa: p[k],
                w_kg_kg: w[k].unwrap_or(f64::NAN),
                ghi_w_m2: ghi[k],
                dni_w_m2: dni[k],
                dhi_w_m2: dhi[k],
                wind_mps: wind[k],
                wind_from_deg: wdir[k],
            })
            .collect();
        Ok(Weather {
            file: file.to_string(),
            format,
            location,
            hours,
            filled,
        })
    }

    /// The weather `t_year_h` hours after Jan 1 00:00 (wrapped into the year).
    pub fn at(&self, t_year_h: f64) -> WeatherSample {
        let n = HOURS_PER_YEAR;
        let h = &self.hours;
        let t = t_year_h.rem_euclid(n as f64);
        // Values at the stamps: stamp i (hours) is the end of record i − 1.
        let i = (t.floor() as usize).min(n - 1);
        let f = t - i as f64;
        let (a, b) = (&h[(i + n - 1) % n], &h[i]);
        let lin = |x: f64, y: f64| x + f * (y - x);
        // Irradiances at the middle of their hour: record j at j + 0.5 h.
        let u = (t - 0.5).rem_euclid(n as f64);
        let j = (u.floor() as usize).min(n - 1);
        let g = u - j as f64;
        let (c, d) = (&h[j], &h[(j + 1) % n]);
        let mid = |x: f64, y: f64| x + g * (y - x);
        let t_dry_c = lin(a.t_dry_c, b.t_dry_c);
        let p_pa = lin(a.p_pa, b.p_pa);
        // Capped at saturation as the model defines it (over ice below 0 °C), so outside air
        // never enters the model supersaturated.
        let w_kg_kg = lin(a.w_kg_kg, b.w_kg_kg).min(psychro::w_sat(t_dry_c, p_pa));
        WeatherSample {
            t_dry_c,
            t_dew_c: dew_point_water_c(psychro::pw_from_w(w_kg_kg, p_pa)),
            rh: psychro::rh_from_w(t_dry_c, w_kg_kg, p_pa).min(1.0),
            w_kg_kg,
            p_pa,
            ghi_w_m2: mid(c.ghi_w_m2, d.ghi_w_m2),
            dni_w_m2: mid(c.dni_w_m2, d.dni_w_m2),
            dhi_w_m2: mid(c.dhi_w_m2, d.dhi_w_m2),
            wind_mps: lin(a.wind_mps, b.wind_mps),
            wind_from_deg: lerp_deg(a.wind_from_deg, b.wind_from_deg, f),
        }
    }

    /// The sun's place and start for a run from `start_h` (hours of the year): the file's
    /// location and time zone, the start's day and clock; the rest (sky, ground) from `base`.
    pub fn sun_params(
        &self,
        start_h: f64,
        base: &crate::physics::sun::SunParams,
    ) -> crate::physics::sun::SunParams {
        let (day_of_year, clock_time_h) = calendar(start_h);
        crate::physics::sun::SunParams {
            latitude_deg: self.location.latitude_deg,
            longitude_deg: self.location.longitude_deg,
            utc_offset_h: self.location.utc_offset_h,
            day_of_year,
            clock_time_h,
            ..base.clone()
        }
    }

    /// The weather `t_run_s` seconds into a run that starts at `start_h` (hours of the year).
    pub fn at_run(&self, start_h: f64, t_run_s: f64) -> WeatherSample {
        self.at(start_h + t_run_s / 3600.0)
    }

    /// The outdoor boundary `t_run_s` seconds into a run from `start_h` (hours of the year):
    /// the air, wind and irradiance interpolated from the file ([`at`](Self::at)), the sun's
    /// position at the file's station on that instant's own day and clock (so a run across
    /// midnight or the year's end moves to the next day's declination), by the model's sun
    /// (`physics::sun`, ASHRAE HOF 2009 ch. 14). The file's direct normal and diffuse
    /// horizontal irradiance replace the clear sky; the beam is taken as 0 while the sun is
    /// below the horizon (an hour's mean at its middle can straddle sunrise). `sun` gives the
    /// rest: with `enabled = false` there is no sun at all, as without a file. The wind keeps
    /// its meteorological convention, which is `convection.wind_from_deg`'s.
    pub fn outdoor(
        &self,
        start_h: f64,
        t_run_s: f64,
        sun: &crate::physics::sun::SunParams,
    ) -> crate::physics::outdoor::Outdoor {
        use crate::physics::sun::{SunModel, SunState};
        let t_h = start_h + t_run_s / 3600.0;
        let w = self.at(t_h);
        let sun = if sun.enabled {
            let at = crate::physics::sun::SunParams {
                model: SunModel::ClearSky,
                ..self.sun_params(t_h, sun)
            };
            let pos = at.day().at_run_time(0.0);
            SunState {
                altitude_rad: pos.altitude_rad,
                azimuth_rad: pos.azimuth_rad,
                e_b_w_m2: if pos.altitude_rad > 0.0 {
                    w.dni_w_m2
                } else {
                    0.0
                },
                e_d_w_m2: w.dhi_w_m2,
                iso_share: 0.0,
            }
        } else {
            SunState::default()
        };
        crate::physics::outdoor::Outdoor {
            t_c: w.t_dry_c,
            rh: w.rh,
            p_pa: w.p_pa,
            wind_mps: crate::physics::outdoor::wind_at_car_mps(w.wind_mps),
            wind_from_deg: w.wind_from_deg,
            sun,
        }
    }
}

/// Saturation vapour pressure over liquid water, supercooled below 0 °C, Pa: the
/// Hyland–Wexler (1983) water equation (ASHRAE HOF 2017 ch. 1 eq. 6; its authors give it for
/// 173.15–473.15 K). Weather files give dew point and RH over water at every temperature
/// (WMO-No. 8, 2018, Annex 4.B), which `psychro::p_ws_pa` (over ice below 0.01 °C, right
/// for the air's saturation) is not.
pub fn p_ws_water_pa(t_c: f64) -> f64 {
    let t = t_c + 273.15;
    (-5.800_220_6e3 / t + 1.391_499_3 - 4.864_023_9e-2 * t + 4.176_476_8e-5 * t * t
        - 1.445_209_3e-8 * t * t * t
        + 6.545_967_3 * t.ln())
    .exp()
}

/// Dew point over liquid water from the vapour pressure, °C: [`p_ws_water_pa`] inverted by
/// Newton's method on ln p (smooth; a few steps from the Magnus guess).
pub fn dew_point_water_c(p_w_pa: f64) -> f64 {
    if p_w_pa <= 0.0 {
        return f64::NEG_INFINITY;
    }
    let target = p_w_pa.ln();
    let g = (p_w_pa / 611.2).ln();
    let mut t = 243.12 * g / (17.62 - g);
    for _ in 0..30 {
        let d = 1e-4;
        let f = p_ws_water_pa(t).ln() - target;
        let df = (p_ws_water_pa(t + d).ln() - p_ws_water_pa(t - d).ln()) / (2.0 * d);
        let step = f / df;
        t -= step;
        if step.abs() < 1e-10 {
            break;
        }
    }
    t
}

/// Angle between `a` and `b` (degrees) along the shorter arc, in 0..360.
fn lerp_deg(a: f64, b: f64, f: f64) -> f64 {
    let d = (b - a + 540.0).rem_euclid(360.0) - 180.0;
    (a + f * d).rem_euclid(360.0)
}

/// Fill missing values by linear interpolation in time between the nearest present values
/// either side, across the year's end (the year repeats); `circular` for angles (degrees,
/// along the shorter arc). Returns how many were filled, or the index where a gap longer
/// than [`MAX_GAP_H`] starts (every value missing: index 0) with a message.
fn fill_gaps(v: &mut [Option<f64>], circular: bool) -> Result<usize, (usize, String)> {
    let n = v.len();
    let present: Vec<usize> = (0..n).filter(|&i| v[i].is_some()).collect();
    if present.is_empty() {
        return Err((0, "missing in every record".into()));
    }
    let mut filled = 0;
    for (m, &k) in present.iter().enumerate() {
        // The next present value, the first one again past the year's end.
        let j = present.get(m + 1).copied().unwrap_or(present[0] + n);
        let missing = j - k - 1;
        if missing == 0 {
            continue;
        }
        if missing > MAX_GAP_H {
            return Err((
                (k + 1) % n,
                format!(
                    "missing for {missing} consecutive hours from here (at most {MAX_GAP_H} are filled by interpolation)"
                ),
            ));
        }
        let (a, b) = (v[k].unwrap_or(0.0), v[j % n].unwrap_or(0.0));
        for s in 1..=missing {
            let f = s as f64 / (missing + 1) as f64;
            v[(k + s) % n] = Some(if circular {
                lerp_deg(a, b, f)
            } else {
                a + f * (b - a)
            });
            filled += 1;
        }
    }
    Ok(filled)
}

/// Split one CSV line, honouring double quotes (only header lines have them).
pub(crate) fn split_quoted(line: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut cur = String::new();
    let mut quoted = false;
    for c in line.chars() {
        match c {
            '"' => quoted = !quoted,
            ',' if !quoted => out.push(std::mem::take(&mut cur)),
            _ => cur.push(c),
        }
    }
    out.push(cur);
    out
}

/// A number in a field, or an error naming the line and field.
pub(crate) fn number(file: &str, line: usize, field: &str, s: &str) -> Result<f64, WeatherError> {
    let t = s.trim();
    match t.parse::<f64>() {
        Ok(x) if x.is_finite() => Ok(x),
        _ => Err(err(
            file,
            Some(line),
            Some(field),
            if t.is_empty() {
                "empty: expected a number".to_string()
            } else {
                format!("`{}` is not a number", crate::check::excerpt(t))
            },
        )),
    }
}

/// `x` inside `lo..=hi`, or an error naming the line, field and range.
pub(crate) fn in_range(
    file: &str,
    line: usize,
    field: &str,
    x: f64,
    lo: f64,
    hi: f64,
) -> Result<f64, WeatherError> {
    in_range_why(file, line, field, x, lo, hi, "")
}

/// [`in_range`] with the reason for the range after it (none when `why` is empty).
pub(crate) fn in_range_why(
    file: &str,
    line: usize,
    field: &str,
    x: f64,
    lo: f64,
    hi: f64,
    why: &str,
) -> Result<f64, WeatherError> {
    if x >= lo && x <= hi {
        Ok(x)
    } else {
        let why = if why.is_empty() {
            String::new()
        } else {
            format!(": {why}")
        };
        Err(err(
            file,
            Some(line),
            Some(field),
            format!(
                "{} is out of range (allowed {lo} to {hi}){why}",
                crate::check::shown(x)
            ),
        ))
    }
}

/// A record with other than `want` fields, named by its line: a field too few or too many
/// moves every value after it into the wrong column, so neither is read.
pub(crate) fn check_fields(
    file: &str,
    line: usize,
    found: usize,
    want: usize,
    what: &str,
    next: Option<&str>,
) -> Result<(), WeatherError> {
    match found.cmp(&want) {
        std::cmp::Ordering::Equal => Ok(()),
        std::cmp::Ordering::Less => Err(err(
            file,
            Some(line),
            next,
            format!("missing field: {what} has {want} fields, found {found}"),
        )),
        std::cmp::Ordering::Greater => Err(err(
            file,
            Some(line),
            None,
            format!(
                "{what} has {want} fields, found {found} (a comma too many moves every value after it)"
            ),
        )),
    }
}

#[cfg(test)]
mod tests;
