//! Checks of user input shared by every layer that reads some (config, scripts, the model's
//! parameters, cycles and tracks, the mirror): a number's range, a file's size, a line for a
//! byte offset, a TOML error as `file: line N: message`, and numbers as messages show them.
//! It depends on nothing else in the crate, so any module may use it.

use std::path::Path;

/// `Err` naming the key and the value when `v` is outside `lo..=hi` or not finite.
pub fn check_range(key: &str, v: f64, lo: f64, hi: f64) -> Result<(), String> {
    if v.is_finite() && v >= lo && v <= hi {
        Ok(())
    } else {
        Err(format!(
            "{key} = {} is out of range (allowed {lo} to {hi})",
            shown(v)
        ))
    }
}

/// A field's text for a message: its first 40 characters and `…` when it is longer (a 5 MB
/// field was echoed whole; userpass12 #8).
pub fn excerpt(s: &str) -> String {
    match s.char_indices().nth(40) {
        Some((i, _)) => format!("{}…", &s[..i]),
        None => s.to_string(),
    }
}

/// 1-based line of a byte offset.
pub fn line_of(text: &str, offset: usize) -> usize {
    text[..offset.min(text.len())]
        .bytes()
        .filter(|b| *b == b'\n')
        .count()
        + 1
}

/// A number as a message shows it: as written for everyday sizes, in exponent form when
/// huge or tiny (`1e300`, not three hundred digits).
pub fn shown(x: f64) -> String {
    let a = x.abs();
    if x.is_finite() && a != 0.0 && !(1e-4..1e9).contains(&a) {
        format!("{x:e}")
    } else {
        format!("{x}")
    }
}

/// A computed number for a message, to nine decimals at most (`0.1`, not
/// `0.09999999999999998`; `112.47391338` s, not `112.47391338031052`): what the user types
/// back. Very large or small numbers as [`shown`].
pub fn rounded(x: f64) -> String {
    let a = x.abs();
    if !x.is_finite() || a == 0.0 || !(1e-4..1e9).contains(&a) {
        return shown(x);
    }
    let s = format!("{x:.9}");
    s.trim_end_matches('0').trim_end_matches('.').to_string()
}

/// A text file of at most `max` bytes, read whole; a larger one is refused by its size
/// before it is read (and a file that grows while read is cut at `max + 1` and refused).
pub fn read_text(p: &Path, max: u64) -> Result<String, String> {
    let bytes = read_bytes(p, max)?;
    // UTF-16 of ASCII text is valid UTF-8, a zero byte after each character.
    if let Some(m) = utf16(&bytes) {
        return Err(format!("{}: {m}", p.display()));
    }
    String::from_utf8(bytes).map_err(|e| {
        let at = e.utf8_error().valid_up_to();
        format!(
            "{}: line {}: not UTF-8 text (the byte 0x{:02x}; save the file as UTF-8)",
            p.display(),
            line_of(std::str::from_utf8(&e.as_bytes()[..at]).unwrap_or(""), at),
            e.as_bytes()[at]
        )
    })
}

/// "the file is UTF-16: …" when `bytes` start as UTF-16 text does: a byte-order mark, or
/// an ASCII character and a zero byte in either order (Windows' "Unicode" save).
pub fn utf16(bytes: &[u8]) -> Option<&'static str> {
    let bom = bytes.starts_with(&[0xff, 0xfe]) || bytes.starts_with(&[0xfe, 0xff]);
    let bare =
        matches!(bytes, [a, 0, ..] | [0, a, ..] if a.is_ascii_graphic() || a.is_ascii_whitespace());
    (bom || bare).then_some("the file is UTF-16: save it as UTF-8")
}

/// The bytes of a file of at most `max` bytes, as [`read_text`] reads them: refused by its
/// size when it has one, and read no further than `max + 1` bytes whatever it is (a device
/// such as `/dev/zero`, a pipe, a file still growing), so no input can fill the memory.
pub fn read_bytes(p: &Path, max: u64) -> Result<Vec<u8>, String> {
    let file = p.display();
    let meta = std::fs::metadata(p).map_err(|e| format!("{file}: {e}"))?;
    if meta.is_dir() {
        return Err(format!("{file}: is a directory, not a file"));
    }
    if meta.is_file() && meta.len() > max {
        return Err(format!(
            "{file}: {} is larger than the {} an input of this kind may be",
            size(meta.len()),
            size(max)
        ));
    }
    let mut bytes = Vec::new();
    use std::io::Read;
    std::fs::File::open(p)
        .and_then(|f| f.take(max + 1).read_to_end(&mut bytes))
        .map_err(|e| format!("{file}: {e}"))?;
    if bytes.len() as u64 > max {
        return Err(format!(
            "{file}: larger than the {} an input of this kind may be",
            size(max)
        ));
    }
    Ok(bytes)
}

/// A byte count in the unit a person reads it in (MB and kB of 2^20 and 2^10 bytes, to
/// one decimal where it is not whole).
fn size(bytes: u64) -> String {
    let unit = |div: u64, name: &str| {
        if bytes.is_multiple_of(div) {
            format!("{} {name}", bytes / div)
        } else {
            format!("{:.1} {name}", bytes as f64 / div as f64)
        }
    };
    if bytes >= 1 << 20 {
        unit(1 << 20, "MB")
    } else if bytes >= 1 << 10 {
        unit(1 << 10, "kB")
    } else {
        format!("{bytes} bytes")
    }
}

/// Where each line starts in a text, for line numbers by offset in O(log n).
pub struct Lines(Vec<usize>);

impl Lines {
    pub fn new(text: &str) -> Lines {
        let mut v = vec![0];
        v.extend(text.match_indices('\n').map(|(i, _)| i + 1));
        Lines(v)
    }

    /// The 1-based line of a byte offset.
    pub fn of(&self, offset: usize) -> usize {
        self.0.partition_point(|&s| s <= offset)
    }

    /// The byte offset where 1-based line `line` starts.
    pub fn start(&self, line: usize) -> usize {
        self.0[line.clamp(1, self.0.len()) - 1]
    }
}

/// A dotted key as written (`"hvac".ac`, `hvac . ac`) in its plain form (`hvac.ac`).
pub fn plain_key(k: &str) -> String {
    k.split('.')
        .map(|p| p.trim().trim_matches('"').trim_matches('\''))
        .collect::<Vec<_>>()
        .join(".")
}

/// A TOML error as `file: line N: message`. A duplicate key is named in full, with the
/// table it is in (`hvac.fan_kg_s` for a `fan_kg_s` under `[hvac]`; inside an array of
/// tables `[[at]]`, by its key within the element, `[at.control]`'s `mode` as
/// `control.mode`).
pub fn toml_error(file: &str, text: &str, e: &toml::de::Error) -> String {
    let mut msg = e.message().trim_end().to_string();
    let Some(s) = e.span() else {
        return format!("{file}: {msg}");
    };
    let lines = Lines::new(text);
    let line = lines.of(s.start);
    if msg.contains("duplicate key") && !msg.contains('`') {
        let here = text[lines.start(line)..].lines().next().unwrap_or("");
        let here = here.split('#').next().unwrap_or("").trim();
        let key = if here.starts_with('[') {
            // A table given twice: its header names it.
            Some(plain_key(here.trim_matches(['[', ']'])))
        } else {
            here.split_once('=').map(|(k, _)| {
                let k = plain_key(k);
                match table_at(text, lines.start(line)) {
                    Some(t) => format!("{t}.{k}"),
                    None => k,
                }
            })
        };
        if let Some(k) = key.filter(|k| !k.is_empty()) {
            msg = format!("{msg} `{k}`");
        }
    }
    if let Some(m) = integer_too_large(&msg) {
        msg = m;
    }
    format!("{file}: line {line}: {msg}")
}

/// TOML's integers are 64-bit: the parser reads a longer one as i128 and refuses it as
/// "invalid type: integer `N` as i128, expected any valid TOML value", in plain words.
pub fn integer_too_large(msg: &str) -> Option<String> {
    let n = msg
        .strip_prefix("invalid type: integer `")?
        .split_once("` as i128")?
        .0;
    Some(format!(
        "{n} is too large a whole number (at most {} here)",
        i64::MAX
    ))
}

/// The table (dotted) whose keys the text before `offset` is writing, `None` at the top
/// level or right under an array-of-tables header.
fn table_at(text: &str, offset: usize) -> Option<String> {
    let mut table: Option<String> = None;
    let mut array = String::new();
    for raw in text[..offset].lines() {
        let l = raw.split('#').next().unwrap_or("").trim();
        if l.starts_with("[[") {
            array = plain_key(l.trim_matches(['[', ']']));
            table = None;
        } else if l.starts_with('[') {
            let name = plain_key(l.trim_matches(['[', ']']));
            let within = name
                .strip_prefix(&format!("{array}."))
                .filter(|_| !array.is_empty());
            table = Some(within.map_or(name.clone(), str::to_string));
        }
    }
    table
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A text file that is not UTF-8 says where, or that it is UTF-16 (a cycle CSV, a
    /// config or a script said "invalid utf-8 sequence of 1 bytes from index 32";
    /// userpass12 #9).
    #[test]
    fn text_not_utf8_names_its_line_or_its_encoding() {
        let p = std::env::temp_dir().join(format!("cabin-check-utf-{}", std::process::id()));
        let read = |bytes: &[u8]| {
            std::fs::write(&p, bytes).unwrap();
            read_text(&p, 1000).unwrap_err()
        };
        let e = read(b"t_s,v\n0,0\n# caf\xe9\n");
        assert!(
            e.ends_with("line 3: not UTF-8 text (the byte 0xe9; save the file as UTF-8)"),
            "{e}"
        );
        let wide: Vec<u8> = "t_s,v\n"
            .encode_utf16()
            .flat_map(u16::to_le_bytes)
            .collect();
        for bom in [&[0xff, 0xfe][..], &[]] {
            let e = read(&[bom, &wide].concat());
            assert!(e.ends_with("the file is UTF-16: save it as UTF-8"), "{e}");
        }
        std::fs::remove_file(&p).unwrap();
        assert_eq!(utf16(b"t_s,v\n"), None);
        // A UTF-16 file that starts with a line end or a space (review33 #8).
        let blank: Vec<u8> = "\n t_s".encode_utf16().flat_map(u16::to_le_bytes).collect();
        assert!(utf16(&blank).is_some());
    }

    #[test]
    fn computed_numbers_are_rounded_for_messages() {
        assert_eq!(rounded(1.0 - 0.9), "0.1");
        assert_eq!(rounded(0.09999999999999998), "0.1");
        assert_eq!(rounded(112.47391338031052), "112.47391338");
        assert_eq!(rounded(1369.0), "1369");
        assert_eq!(rounded(-0.5), "-0.5");
        assert_eq!(rounded(2.5e-20), "2.5e-20");
        assert_eq!(rounded(0.0), "0");
    }

    #[test]
    fn message_numbers_stay_short() {
        assert_eq!(shown(1e300), "1e300");
        assert_eq!(shown(-2.5e-20), "-2.5e-20");
        assert_eq!(shown(1369.0), "1369");
        assert_eq!(shown(0.25), "0.25");
        assert_eq!(shown(f64::INFINITY), "inf");
        assert_eq!(shown(0.0), "0");
    }

    fn dup(text: &str) -> String {
        let e = text.parse::<toml::Table>().unwrap_err();
        toml_error("c.toml", text, &e)
    }

    #[test]
    fn duplicate_keys_are_named_with_their_table() {
        let e = dup("[hvac]\nfan_kg_s = 0.1\nac = true\nfan_kg_s = 0.2\n");
        assert!(e.starts_with("c.toml: line 4:"), "{e}");
        assert!(e.contains("`hvac.fan_kg_s`"), "{e}");
        let e = dup("sim.dt_s = 0.1\nsim.dt_s = 0.2\n");
        assert!(e.contains("line 2") && e.contains("`sim.dt_s`"), "{e}");
        let e = dup("[hvac]\nac = true\n\n[ambient]\nt_c = 1\n\n[hvac]\nheat = 0.5\n");
        assert!(e.contains("line 7") && e.contains("`hvac`"), "{e}");
        // In an array of tables, a key is named within its element.
        let e = dup("[[at]]\ntime_s = 1\n[at.control]\nmode = \"auto\"\nmode = \"off\"\n");
        assert!(e.contains("line 5") && e.contains("`control.mode`"), "{e}");
        let e = dup("[[at]]\ntime_s = 1\nhvac.ac = true\nhvac.ac = false\n");
        assert!(e.contains("line 4") && e.contains("`hvac.ac`"), "{e}");
    }

    #[test]
    fn large_files_are_refused_by_their_size() {
        let p = std::env::temp_dir().join(format!("cabin-check-size-{}", std::process::id()));
        std::fs::write(&p, vec![b'#'; 1000]).unwrap();
        let e = read_text(&p, 999).unwrap_err();
        assert!(e.contains("1000 bytes is larger than the 999 bytes"), "{e}");
        assert_eq!(read_text(&p, 1000).unwrap().len(), 1000);
        assert_eq!(size(5 << 20), "5 MB");
        assert_eq!(size(1536), "1.5 kB");
        let _ = std::fs::remove_file(&p);
    }
}
