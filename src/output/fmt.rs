//! Fast fixed-decimal number formatting for traces: integer arithmetic into a stack buffer,
//! one copy per number, no allocation, identical bytes on every platform.

const POW10: [f64; 10] = [1.0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9];

/// Room for the longest number (19 digits, point, sign).
const HALF: usize = 32;

/// "00", "01", … "99": two digits per division.
const PAIRS: [u8; 200] = {
    let mut t = [0u8; 200];
    let mut i = 0;
    while i < 100 {
        t[2 * i] = b'0' + (i / 10) as u8;
        t[2 * i + 1] = b'0' + (i % 10) as u8;
        i += 1;
    }
    t
};

/// `y` rounded half away from zero (as `f64::round`), for |y| < 9.2e18. Truncation and the
/// exact remainder instead of `round`, which baseline x86-64 has no instruction for.
#[inline]
fn round_i64(y: f64) -> i64 {
    let t = y as i64;
    let r = y - t as f64; // exact: t is y's integer part
    if r >= 0.5 {
        t + 1
    } else if r <= -0.5 {
        t - 1
    } else {
        t
    }
}

/// Write exactly `digits` low digits of `n` (zero-padded) before `pos`, two at a time, and
/// drop them from `n`.
#[inline]
fn put(buf: &mut [u8; 2 * HALF], n: &mut u64, pos: &mut usize, digits: usize) {
    let mut left = digits;
    while left >= 2 {
        let d = (*n % 100) as usize;
        *n /= 100;
        *pos -= 2;
        buf[*pos..*pos + 2].copy_from_slice(&PAIRS[2 * d..2 * d + 2]);
        left -= 2;
    }
    if left == 1 {
        *pos -= 1;
        buf[*pos] = b'0' + (*n % 10) as u8;
        *n /= 10;
    }
}

/// Append `v` with `decimals` (0..=9) digits after the point. Non-finite values are written
/// as `nan`, `inf` or `-inf`; a value that rounds to zero has no sign.
pub fn push_fixed(out: &mut Vec<u8>, v: f64, decimals: usize) {
    if !v.is_finite() {
        out.extend_from_slice(if v.is_nan() {
            b"nan"
        } else if v > 0.0 {
            b"inf"
        } else {
            b"-inf"
        });
        return;
    }
    let decimals = decimals.min(9);
    let scaled = v * POW10[decimals];
    if scaled.abs() >= 9.0e18 {
        // Too large for fixed point: the shortest exact form instead.
        out.extend_from_slice(format!("{v:e}").as_bytes());
        return;
    }
    let q = round_i64(scaled);
    // Digits are written backwards from the middle of the buffer, so a fixed-size copy of
    // 32 bytes from the first digit on (inlined, unlike a variable-length copy) carries them.
    let mut buf = [0u8; 2 * HALF];
    let mut pos = HALF;
    let mut n = q.unsigned_abs();
    if decimals > 0 {
        put(&mut buf, &mut n, &mut pos, decimals);
        pos -= 1;
        buf[pos] = b'.';
    }
    // The integer part: at least one digit, pairs only while two remain (no leading zero).
    loop {
        if n >= 10 {
            put(&mut buf, &mut n, &mut pos, 2);
        } else {
            put(&mut buf, &mut n, &mut pos, 1);
        }
        if n == 0 {
            break;
        }
    }
    if q < 0 {
        pos -= 1;
        buf[pos] = b'-';
    }
    let start = out.len();
    out.extend_from_slice(&buf[pos..pos + HALF]);
    out.truncate(start + HALF - pos);
}

#[cfg(test)]
mod tests {
    use super::push_fixed;

    fn f(v: f64, d: usize) -> String {
        let mut o = Vec::new();
        push_fixed(&mut o, v, d);
        String::from_utf8(o).unwrap()
    }

    #[test]
    fn formats_like_std() {
        for &v in &[
            0.0,
            1.5,
            -1.5,
            123.456789,
            -0.0004,
            0.0104,
            99.99951,
            1e6 + 0.26,
            -273.16,
        ] {
            for d in [0, 1, 3, 4, 6] {
                let want = format!("{v:.d$}");
                let want = if want
                    .trim_start_matches('-')
                    .trim_start_matches(['0', '.'])
                    .is_empty()
                {
                    want.trim_start_matches('-').to_string()
                } else {
                    want
                };
                assert_eq!(f(v, d), want, "{v} {d}");
            }
        }
        // A spread of magnitudes, signs and roundings against std.
        let mut x = 0x2545_f491_4f6c_dd1d_u64;
        for _ in 0..20_000 {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            let mant = (x >> 11) as f64 / (1u64 << 53) as f64 - 0.5;
            let v = mant * 10f64.powi((x % 13) as i32);
            let d = (x >> 5) as usize % 8;
            // Reference: the scaled product rounded by `f64::round`, digits by std.
            let q = (v * 10f64.powi(d as i32)).round() as i64;
            let digits = format!("{:0w$}", q.unsigned_abs(), w = d + 1);
            let (int, frac) = digits.split_at(digits.len() - d);
            let sign = if q < 0 { "-" } else { "" };
            let want = if d == 0 {
                format!("{sign}{int}")
            } else {
                format!("{sign}{int}.{frac}")
            };
            assert_eq!(f(v, d), want, "{v} {d}");
        }
        assert_eq!(f(f64::NAN, 2), "nan");
        assert_eq!(f(f64::NEG_INFINITY, 2), "-inf");
    }
}
