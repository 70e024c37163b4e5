//! EnergyPlus weather (EPW) files: eight header lines (`LOCATION` first, `DATA PERIODS`
//! last), then one comma-separated record per hour. Field numbers, units, limits and
//! missing codes after the EPW data dictionary (EnergyPlus "Auxiliary Programs", Weather
//! Converter, "EnergyPlus Weather File (EPW) Data Dictionary").

use super::{
    Column, Format, Location, MAX_ELEVATION_M, NQ, Q, Raw, WHY_AIR_C, WHY_ELEVATION, WHY_P,
    WHY_SUN, Weather, WeatherError, check_count, check_fields, err, in_range, in_range_why, names,
    number,
};

/// `LOCATION,City,State,Country,Source,WMO,Latitude,Longitude,TimeZone,Elevation`.
const LOCATION_FIELDS: usize = 10;

/// A data field read: its place in a record (0-based; 35 fields in all), the code that means
/// missing (a value at or above it), and its column (name in the dictionary, quantity, the
/// dictionary's limits, factor to SI: RH % → fraction).
struct Field {
    index: usize,
    missing_at: f64,
    col: Column,
}

const FIELDS: [Field; NQ] = [
    Field {
        index: 6,
        missing_at: 99.9,
        col: Column {
            name: "Dry Bulb Temperature",
            q: Q::Dry,
            lo: -70.0,
            hi: 60.0,
            scale: 1.0,
            why: WHY_AIR_C,
        },
    },
    Field {
        index: 7,
        missing_at: 99.9,
        col: Column {
            name: "Dew Point Temperature",
            q: Q::Dew,
            lo: -70.0,
            hi: 60.0,
            scale: 1.0,
            why: WHY_AIR_C,
        },
    },
    Field {
        index: 8,
        missing_at: 999.0,
        col: Column {
            name: "Relative Humidity",
            q: Q::Rh,
            lo: 0.0,
            hi: 110.0,
            scale: 0.01,
            why: "",
        },
    },
    Field {
        index: 9,
        missing_at: 999_999.0,
        col: Column {
            name: "Atmospheric Station Pressure",
            q: Q::P,
            lo: 50_000.0,
            hi: 110_000.0,
            scale: 1.0,
            why: WHY_P,
        },
    },
    Field {
        index: 13,
        missing_at: 9999.0,
        col: Column {
            name: "Global Horizontal Radiation",
            q: Q::Ghi,
            lo: 0.0,
            hi: 1500.0,
            scale: 1.0,
            why: WHY_SUN,
        },
    },
    Field {
        index: 14,
        missing_at: 9999.0,
        col: Column {
            name: "Direct Normal Radiation",
            q: Q::Dni,
            lo: 0.0,
            hi: 1500.0,
            scale: 1.0,
            why: WHY_SUN,
        },
    },
    Field {
        index: 15,
        missing_at: 9999.0,
        col: Column {
            name: "Diffuse Horizontal Radiation",
            q: Q::Dhi,
            lo: 0.0,
            hi: 1500.0,
            scale: 1.0,
            why: WHY_SUN,
        },
    },
    Field {
        index: 20,
        missing_at: 999.0,
        col: Column {
            name: "Wind Direction",
            q: Q::WindDir,
            lo: 0.0,
            hi: 360.0,
            scale: 1.0,
            why: "",
        },
    },
    Field {
        index: 21,
        missing_at: 999.0,
        col: Column {
            name: "Wind Speed",
            q: Q::WindSpeed,
            lo: 0.0,
            hi: 40.0,
            scale: 1.0,
            why: "",
        },
    },
];

/// Fields in a record: year to minute, the source and uncertainty flags, and the 29 values.
const RECORD_FIELDS: usize = 35;

pub fn parse(file: &str, text: &str) -> Result<Weather, WeatherError> {
    let mut lines = text.lines().enumerate().map(|(i, l)| (i + 1, l));
    let Some((_, first)) = lines.next() else {
        return Err(err(
            file,
            None,
            None,
            "empty file: expected an EPW file (LOCATION, ...)",
        ));
    };
    let location = location(file, first)?;
    // Header lines up to DATA PERIODS.
    let mut data_periods = false;
    for (ln, l) in lines.by_ref() {
        let key = l
            .split(',')
            .next()
            .unwrap_or("")
            .trim()
            .to_ascii_uppercase();
        if key == "DATA PERIODS" {
            let f: Vec<&str> = l.split(',').collect();
            let per_hour = f.get(2).map(|s| s.trim()).unwrap_or("");
            if per_hour != "1" {
                return Err(err(
                    file,
                    Some(ln),
                    Some("Number of Records per Hour"),
                    format!("`{per_hour}`: only hourly EPW files (1 record per hour) are read"),
                ));
            }
            data_periods = true;
            break;
        }
        if key.starts_with(|c: char| c.is_ascii_digit()) {
            return Err(err(
                file,
                Some(ln),
                None,
                "a data record before the DATA PERIODS header line",
            ));
        }
    }
    if !data_periods {
        return Err(err(
            file,
            None,
            None,
            "no DATA PERIODS header line (an EPW file has eight header lines)",
        ));
    }
    let mut raws = Vec::with_capacity(super::HOURS_PER_YEAR);
    let mut fields: Vec<&str> = Vec::with_capacity(35);
    for (ln, l) in lines {
        if l.trim().is_empty() {
            continue;
        }
        check_count(file, ln, raws.len())?;
        fields.clear();
        fields.extend(l.split(','));
        check_fields(file, ln, fields.len(), RECORD_FIELDS, "a record", None)?;
        let int = |i: usize, name: &str, lo: f64, hi: f64| -> Result<u32, WeatherError> {
            let x = number(file, ln, name, fields[i])?;
            if x.fract() != 0.0 {
                return Err(err(
                    file,
                    Some(ln),
                    Some(name),
                    format!("`{}` is not a whole number", fields[i].trim()),
                ));
            }
            Ok(in_range(file, ln, name, x, lo, hi)? as u32)
        };
        let month = int(1, "Month", 1.0, 12.0)?;
        let day = int(2, "Day", 1.0, 31.0)?;
        let hour = int(3, "Hour", 1.0, 24.0)?;
        let mut values = [None; NQ];
        for f in &FIELDS {
            let s = fields[f.index];
            // An empty field is missing too (some converters leave them blank).
            if !s.trim().is_empty() {
                values[f.col.q as usize] = f.col.read(file, ln, s, |x| x >= f.missing_at)?;
            }
        }
        raws.push(Raw {
            line: ln,
            month,
            day,
            hour,
            values,
        });
    }
    let names = names(FIELDS.iter().map(|f| &f.col));
    Weather::assemble(file, Format::Epw, location, raws, names)
}

fn location(file: &str, line: &str) -> Result<Location, WeatherError> {
    let f: Vec<&str> = line.split(',').collect();
    if !f[0].trim().eq_ignore_ascii_case("LOCATION") {
        return Err(err(
            file,
            Some(1),
            None,
            "not an EPW file: the first line must be LOCATION,City,State,Country,Source,WMO,Latitude,Longitude,TimeZone,Elevation",
        ));
    }
    check_fields(file, 1, f.len(), LOCATION_FIELDS, "LOCATION", None)?;
    let num = |i: usize, name: &str, lo: f64, hi: f64| -> Result<f64, WeatherError> {
        let x = number(file, 1, name, f[i])?;
        in_range(file, 1, name, x, lo, hi)
    };
    Ok(Location {
        name: [f[1], f[2], f[3]]
            .iter()
            .map(|s| s.trim())
            .filter(|s| !s.is_empty() && *s != "-")
            .collect::<Vec<_>>()
            .join(", "),
        latitude_deg: num(6, "Latitude", -90.0, 90.0)?,
        longitude_deg: num(7, "Longitude", -180.0, 180.0)?,
        utc_offset_h: num(8, "TimeZone", -12.0, 14.0)?,
        elevation_m: in_range_why(
            file,
            1,
            "Elevation",
            number(file, 1, "Elevation", f[9])?,
            -1000.0,
            MAX_ELEVATION_M,
            WHY_ELEVATION,
        )?,
    })
}
