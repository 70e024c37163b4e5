//! Fast fixed-decimal number formatting for traces: integer arithmetic and `itoa`, no
//! allocation, identical bytes on every platform.

const POW10: [f64; 10] = [1.0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9];
const POW10_U: [u64; 10] = [
    1,
    10,
    100,
    1000,
    10_000,
    100_000,
    1_000_000,
    10_000_000,
    100_000_000,
    1_000_000_000,
];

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
    let scaled = (v * POW10[decimals]).round();
    if scaled.abs() >= 9.0e18 {
        // Too large for fixed point: the shortest exact form instead.
        out.extend_from_slice(format!("{v:e}").as_bytes());
        return;
    }
    let q = scaled as i64;
    if q < 0 {
        out.push(b'-');
    }
    let q = q.unsigned_abs();
    let mut b = itoa::Buffer::new();
    if decimals == 0 {
        out.extend_from_slice(b.format(q).as_bytes());
        return;
    }
    let p = POW10_U[decimals];
    out.extend_from_slice(b.format(q / p).as_bytes());
    out.push(b'.');
    let frac = q % p;
    let s = b.format(frac);
    for _ in s.len()..decimals {
        out.push(b'0');
    }
    out.extend_from_slice(s.as_bytes());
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
        assert_eq!(f(f64::NAN, 2), "nan");
        assert_eq!(f(f64::NEG_INFINITY, 2), "-inf");
    }
}
