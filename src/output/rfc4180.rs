//! CSV fields and records as RFC 4180 has them: a field holding a comma, a double quote, a
//! CR or an LF is enclosed in double quotes, and a quote inside it is doubled (`a"b` →
//! `"a""b"`). A user's string (a cycle file, a climate, a grid value) can then neither add a
//! column nor end a record, and Python's `csv`, pandas and polars read it back as written.
//!
//! A quoted field may hold a line end, so a record is not always one line: [`Records`] reads
//! whole records (lines joined while a quote is open), and [`split`] cuts one into its fields.

use std::borrow::Cow;
use std::io::BufRead;

/// `s` as a CSV field: as it is when it needs no quotes, else quoted with its quotes doubled.
pub fn field(s: &str) -> Cow<'_, str> {
    if s.contains([',', '"', '\r', '\n']) {
        Cow::Owned(format!("\"{}\"", s.replace('"', "\"\"")))
    } else {
        Cow::Borrowed(s)
    }
}

/// The fields of one record (without its line end), quotes removed and doubled quotes
/// undone; `None` when a quote is left open or text follows a closing quote (`"a"b`).
pub fn split(record: &str) -> Option<Vec<String>> {
    let mut out = Vec::new();
    let mut cur = String::new();
    let mut chars = record.chars().peekable();
    loop {
        // One field, at its start.
        if chars.peek() == Some(&'"') {
            chars.next();
            loop {
                match chars.next()? {
                    '"' if chars.peek() == Some(&'"') => {
                        chars.next();
                        cur.push('"');
                    }
                    '"' => break,
                    c => cur.push(c),
                }
            }
            match chars.next() {
                None => {
                    out.push(cur);
                    return Some(out);
                }
                Some(',') => out.push(std::mem::take(&mut cur)),
                Some(_) => return None,
            }
        } else {
            loop {
                match chars.next() {
                    None => {
                        out.push(cur);
                        return Some(out);
                    }
                    Some(',') => {
                        out.push(std::mem::take(&mut cur));
                        break;
                    }
                    Some(c) => cur.push(c),
                }
            }
        }
    }
}

/// Whether `text` leaves a quoted field open (an odd count of quotes: a doubled quote counts
/// two, an enclosing pair two).
fn open_quote(text: &[u8]) -> bool {
    text.iter().filter(|&&b| b == b'"').count() % 2 == 1
}

/// One record as read: its text without the final line end, the line it starts on (from 1),
/// the bytes it took, and whether it ended with a line end outside quotes (a record cut off
/// by a kill has not).
#[derive(Debug, Clone, PartialEq)]
pub struct Record {
    pub text: String,
    pub line: usize,
    pub bytes: usize,
    pub whole: bool,
}

/// The records of a CSV file, read line by line (memory: one record).
pub struct Records<R> {
    r: R,
    line: usize,
}

impl<R: BufRead> Records<R> {
    pub fn new(r: R) -> Self {
        Records { r, line: 0 }
    }
}

impl<R: BufRead> Iterator for Records<R> {
    type Item = std::io::Result<Record>;

    fn next(&mut self) -> Option<Self::Item> {
        // Bytes first, text after: a row cut off by a kill may end inside a multibyte
        // character, and is then partial, not "not UTF-8".
        let mut raw = Vec::new();
        let start = self.line + 1;
        loop {
            let k = match self.r.read_until(b'\n', &mut raw) {
                Ok(k) => k,
                Err(e) => return Some(Err(e)),
            };
            if k == 0 || !raw.ends_with(b"\n") {
                // The end: nothing more, a record without its line end, or a quote left open
                // to the end. Its text is kept as far as it is text.
                if k > 0 {
                    self.line += 1;
                }
                return (!raw.is_empty()).then(|| {
                    Ok(Record {
                        text: String::from_utf8_lossy(&raw).into_owned(),
                        line: start,
                        bytes: raw.len(),
                        whole: false,
                    })
                });
            }
            self.line += 1;
            if !open_quote(&raw) {
                break;
            }
        }
        let bytes = raw.len();
        let Ok(mut text) = String::from_utf8(raw) else {
            // Named by its line (it said "stream did not contain valid UTF-8").
            return Some(Err(std::io::Error::new(
                std::io::ErrorKind::InvalidData,
                format!(
                    "line {start}: not UTF-8 text (a UTF-16 or Latin-1 file? save it as UTF-8)"
                ),
            )));
        };
        let end = text.trim_end_matches('\n').trim_end_matches('\r').len();
        text.truncate(end);
        Some(Ok(Record {
            text,
            line: start,
            bytes,
            whole: true,
        }))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// RFC 4180 §2 rules 5–7, by the RFC's own examples.
    #[test]
    fn fields_are_quoted_as_the_rfc_says() {
        assert_eq!(field("aaa"), "aaa");
        assert_eq!(field("b,bb"), "\"b,bb\"");
        assert_eq!(field("b\"bb"), "\"b\"\"bb\"");
        assert_eq!(field("b\r\nbb"), "\"b\r\nbb\"");
        assert_eq!(field("\"x"), "\"\"\"x\"");
        assert_eq!(field(""), "");
    }

    #[test]
    fn records_split_into_what_was_written() {
        assert_eq!(
            split("\"aaa\",\"b\r\nbb\",\"ccc\"").unwrap(),
            ["aaa", "b\r\nbb", "ccc"]
        );
        assert_eq!(split("zzz,yyy,xxx").unwrap(), ["zzz", "yyy", "xxx"]);
        assert_eq!(
            split("\"aaa\",\"b\"\"bb\",ccc").unwrap(),
            ["aaa", "b\"bb", "ccc"]
        );
        assert_eq!(split(",,").unwrap(), ["", "", ""]);
        assert_eq!(split("").unwrap(), [""]);
        assert_eq!(split("\"open,a"), None);
        assert_eq!(split("\"a\"b,c"), None);
    }

    #[test]
    fn a_quoted_line_end_stays_in_its_record() {
        let text = "h1,h2\n1,\"a\nb\"\n2,c\n3,\"cut";
        let r: Vec<Record> = Records::new(text.as_bytes()).map(|r| r.unwrap()).collect();
        assert_eq!(r.len(), 4);
        assert_eq!(
            (r[1].text.as_str(), r[1].line, r[1].whole),
            ("1,\"a\nb\"", 2, true)
        );
        assert_eq!((r[2].text.as_str(), r[2].line, r[2].bytes), ("2,c", 4, 4));
        assert!(!r[3].whole);
        assert_eq!(r.iter().map(|r| r.bytes).sum::<usize>(), text.len());
    }

    /// A record that is not UTF-8 is named by its line (userpass12 #9).
    #[test]
    fn a_record_not_utf8_names_its_line() {
        let bytes: &[u8] = b"h1,h2\n1,2\n3,caf\xe9\n";
        let r: Vec<_> = Records::new(bytes).collect();
        let e = r[2].as_ref().unwrap_err().to_string();
        assert!(e.starts_with("line 3: not UTF-8 text"), "{e}");
    }

    /// A kill mid-write may cut a row inside a multibyte character: that row is partial (to
    /// be cut off and redone), not an error (review33 #10).
    #[test]
    fn a_row_cut_inside_a_character_is_partial() {
        let row = "1,caf\u{e9}.csv\n";
        let cut = &row.as_bytes()[..row.find('\u{e9}').unwrap() + 1]; // the é's first byte
        let bytes = [b"h1,h2\n".as_slice(), cut].concat();
        let r: Vec<_> = Records::new(bytes.as_slice()).collect();
        assert_eq!(r.len(), 2);
        let last = r[1].as_ref().unwrap();
        assert!(!last.whole);
        assert_eq!(last.bytes, cut.len());
        assert_eq!(last.line, 2);
    }
}
