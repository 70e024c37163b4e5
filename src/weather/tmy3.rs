//! NREL TMY3 CSV files: line 1 the site (USAF number, name, state, time zone, latitude,
//! longitude, elevation), line 2 the column names, then 8760 hourly records stamped
//! `MM/DD/YYYY,HH:MM` (01:00 to 24:00, hour ending, local standard time). Each value column
//! is followed by its source flag and uncertainty columns. After Wilcox and Marion, *Users
//! Manual for TMY3 Data Sets*, NREL/TP-581-43156 (2008), and the NSRDB's flag tables.

use super::{
    Column, Format, Location, MAX_ELEVATION_M, NQ, Q, Raw, WHY_AIR_C, WHY_ELEVATION, WHY_P,
    WHY_SUN, Weather, WeatherError, check_count, check_fields, err, in_range, in_range_why, number,
    split_quoted,
};

/// The NSRDB's code for a missing value.
const MISSING: f64 = -9900.0;

/// The columns read, found by their header name: quantity, limits (as the EPW dictionary's,
/// in the file's units) and the factor to SI.
const COLUMNS: [Column; NQ] = [
    Column {
        name: "Dry-bulb (C)",
        q: Q::Dry,
        lo: -70.0,
        hi: 60.0,
        scale: 1.0,
        why: WHY_AIR_C,
    },
    Column {
        name: "Dew-point (C)",
        q: Q::Dew,
        lo: -70.0,
        hi: 60.0,
        scale: 1.0,
        why: WHY_AIR_C,
    },
    Column {
        name: "RHum (%)",
        q: Q::Rh,
        lo: 0.0,
        hi: 110.0,
        scale: 0.01,
        why: "",
    },
    Column {
        name: "Pressure (mbar)",
        q: Q::P,
        lo: 500.0,
        hi: 1100.0,
        scale: 100.0,
        why: WHY_P,
    },
    Column {
        name: "GHI (W/m^2)",
        q: Q::Ghi,
        lo: 0.0,
        hi: 1500.0,
        scale: 1.0,
        why: WHY_SUN,
    },
    Column {
        name: "DNI (W/m^2)",
        q: Q::Dni,
        lo: 0.0,
        hi: 1500.0,
        scale: 1.0,
        why: WHY_SUN,
    },
    Column {
        name: "DHI (W/m^2)",
        q: Q::Dhi,
        lo: 0.0,
        hi: 1500.0,
        scale: 1.0,
        why: WHY_SUN,
    },
    Column {
        name: "Wdir (degrees)",
        q: Q::WindDir,
        lo: 0.0,
        hi: 360.0,
        scale: 1.0,
        why: "",
    },
    Column {
        name: "Wspd (m/s)",
        q: Q::WindSpeed,
        lo: 0.0,
        hi: 40.0,
        scale: 1.0,
        why: "",
    },
];

pub fn parse(file: &str, text: &str) -> Result<Weather, WeatherError> {
    let mut lines = text.lines().enumerate().map(|(i, l)| (i + 1, l));
    let Some((_, site)) = lines.next() else {
        return Err(err(
            file,
            None,
            None,
            "empty file: expected a TMY3 CSV file (a site line, a column line, hourly rows)",
        ));
    };
    let location = location(file, site)?;
    let Some((hl, header)) = lines.next() else {
        return Err(err(
            file,
            Some(2),
            None,
            "missing the column names line (line 2 of a TMY3 file)",
        ));
    };
    let names: Vec<String> = split_quoted(header)
        .into_iter()
        .map(|s| s.trim().to_string())
        .collect();
    let find = |name: &str| -> Result<usize, WeatherError> {
        names.iter().position(|n| n == name).ok_or_else(|| {
            err(
                file,
                Some(hl),
                Some(name),
                "missing column (line 2 must name the TMY3 columns)",
            )
        })
    };
    let i_date = find("Date (MM/DD/YYYY)")?;
    let i_time = find("Time (HH:MM)")?;
    let mut cols = [0usize; NQ];
    for (k, c) in COLUMNS.iter().enumerate() {
        cols[k] = find(c.name)?;
    }
    let mut raws = Vec::with_capacity(super::HOURS_PER_YEAR);
    let mut fields: Vec<&str> = Vec::with_capacity(names.len());
    for (ln, l) in lines {
        if l.trim().is_empty() {
            continue;
        }
        check_count(file, ln, raws.len())?;
        fields.clear();
        fields.extend(l.split(','));
        let next = names.get(fields.len()).map(String::as_str);
        check_fields(file, ln, fields.len(), names.len(), "a record", next)?;
        let (month, day) = date(file, ln, fields[i_date])?;
        let hour = time(file, ln, fields[i_time])?;
        let mut values = [None; NQ];
        for (c, &i) in COLUMNS.iter().zip(&cols) {
            // Missing: the NSRDB code, or the source flag `?` (NSRDB: "used mostly for
            // missing data") in the column after the value.
            let flagged = fields.get(i + 1).is_some_and(|s| s.trim() == "?");
            values[c.q as usize] = c.read(file, ln, fields[i], |x| flagged || x == MISSING)?;
        }
        raws.push(Raw {
            line: ln,
            month,
            day,
            hour,
            values,
        });
    }
    Weather::assemble(file, Format::Tmy3, location, raws, super::names(&COLUMNS))
}

fn location(file: &str, line: &str) -> Result<Location, WeatherError> {
    let f = split_quoted(line);
    const NAMES: [&str; 7] = [
        "USAF",
        "Name",
        "State",
        "TZ",
        "latitude",
        "longitude",
        "altitude",
    ];
    check_fields(
        file,
        1,
        f.len(),
        NAMES.len(),
        "the site line (USAF, name, state, time zone, latitude, longitude, elevation)",
        None,
    )?;
    let num = |i: usize, lo: f64, hi: f64| -> Result<f64, WeatherError> {
        let x = number(file, 1, NAMES[i], &f[i])?;
        in_range(file, 1, NAMES[i], x, lo, hi)
    };
    Ok(Location {
        name: format!("{}, {}", f[1].trim(), f[2].trim()),
        utc_offset_h: num(3, -12.0, 14.0)?,
        latitude_deg: num(4, -90.0, 90.0)?,
        longitude_deg: num(5, -180.0, 180.0)?,
        elevation_m: in_range_why(
            file,
            1,
            NAMES[6],
            number(file, 1, NAMES[6], &f[6])?,
            -1000.0,
            MAX_ELEVATION_M,
            WHY_ELEVATION,
        )?,
    })
}

/// `MM/DD/YYYY` → month and day (the year is the source year of that month: not used).
fn date(file: &str, ln: usize, s: &str) -> Result<(u32, u32), WeatherError> {
    let field = "Date (MM/DD/YYYY)";
    let bad = || {
        err(
            file,
            Some(ln),
            Some(field),
            format!("`{}` is not a date MM/DD/YYYY", s.trim()),
        )
    };
    let mut p = s.trim().split('/');
    let (Some(m), Some(d), Some(y), None) = (p.next(), p.next(), p.next(), p.next()) else {
        return Err(bad());
    };
    let (m, d): (u32, u32) = (m.parse().map_err(|_| bad())?, d.parse().map_err(|_| bad())?);
    y.parse::<u32>().map_err(|_| bad())?;
    if !(1..=12).contains(&m) || !(1..=31).contains(&d) {
        return Err(bad());
    }
    Ok((m, d))
}

/// `HH:MM` (01:00..24:00, on the hour) → the hour 1..=24.
fn time(file: &str, ln: usize, s: &str) -> Result<u32, WeatherError> {
    let field = "Time (HH:MM)";
    let bad = || {
        err(
            file,
            Some(ln),
            Some(field),
            format!("`{}` is not an hour-ending time 01:00 to 24:00", s.trim()),
        )
    };
    let (h, m) = s.trim().split_once(':').ok_or_else(bad)?;
    let (h, m): (u32, u32) = (h.parse().map_err(|_| bad())?, m.parse().map_err(|_| bad())?);
    if m != 0 || !(1..=24).contains(&h) {
        return Err(bad());
    }
    Ok(h)
}
