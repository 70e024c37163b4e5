//! The digits of four trace numbers at once with AVX2: scaling, rounding and the
//! eight-digit split done in vector lanes, exactly as [`super::fmt::short`] does them one at
//! a time (the same operations on the same values, so the same bytes; a test compares).

use std::arch::x86_64::*;

/// Four numbers' digits: each lane's eight digits (bytes 0..=9, most significant lowest),
/// how many lead as zeros, its sign, and whether it fits eight digits at all (the rest go
/// to the scalar writer).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Four {
    pub raw: [u64; 4],
    pub lead: [u32; 4],
    /// Bit k: lane k is negative.
    pub neg: u32,
    /// Bit k: lane k rounds to fewer than nine digits (false for NaN and infinities).
    pub fits: u32,
}

/// `v[k]` scaled by `scale[k]` (10^decimals), rounded half away from zero, split into
/// digits.
///
/// # Safety
/// The CPU must have AVX2 (`is_x86_feature_detected!("avx2")`).
#[target_feature(enable = "avx2")]
pub fn four(v: &[f64; 4], scale: &[f64; 4]) -> Four {
    // SAFETY: each array holds the four doubles read (unaligned loads).
    let (v, scale) = unsafe { (_mm256_loadu_pd(v.as_ptr()), _mm256_loadu_pd(scale.as_ptr())) };
    let y = _mm256_mul_pd(v, scale);
    // Truncation and the exact remainder, as `round_i64`.
    let t = _mm256_round_pd::<{ _MM_FROUND_TO_ZERO | _MM_FROUND_NO_EXC }>(y);
    let r = _mm256_sub_pd(y, t);
    let one = _mm256_set1_pd(1.0);
    let up = _mm256_and_pd(_mm256_cmp_pd::<_CMP_GE_OQ>(r, _mm256_set1_pd(0.5)), one);
    let down = _mm256_and_pd(_mm256_cmp_pd::<_CMP_LE_OQ>(r, _mm256_set1_pd(-0.5)), one);
    let q = _mm256_sub_pd(_mm256_add_pd(t, up), down);
    let neg = _mm256_movemask_pd(_mm256_cmp_pd::<_CMP_LT_OQ>(q, _mm256_setzero_pd())) as u32;
    let abs = _mm256_andnot_pd(_mm256_set1_pd(-0.0), q);
    // NaN compares false: it does not fit.
    let fits_mask = _mm256_cmp_pd::<_CMP_LT_OQ>(abs, _mm256_set1_pd(1e8));
    let fits = _mm256_movemask_pd(fits_mask) as u32;
    // Lanes that do not fit are zeroed so the conversion stays defined.
    let n32 = _mm256_cvttpd_epi32(_mm256_and_pd(abs, fits_mask));
    let n = _mm256_cvtepu32_epi64(n32);
    // hi = n / 10^4 (n < 2^32: multiply by 0xD1B71759, shift by 45), lo = n mod 10^4;
    // then hi in the low 32 bits and lo in the high ones, as `eight_digits`.
    let hi = _mm256_srli_epi64::<45>(_mm256_mul_epu32(n, _mm256_set1_epi64x(0xD1B7_1759)));
    let lo = _mm256_sub_epi64(n, _mm256_mul_epu32(hi, _mm256_set1_epi64x(10_000)));
    let x = _mm256_or_si256(hi, _mm256_slli_epi64::<32>(lo));
    // Per 32-bit lane v < 10^4: v / 100 = (v · 5243) >> 19.
    let h = _mm256_srli_epi32::<19>(_mm256_mullo_epi32(x, _mm256_set1_epi32(5243)));
    let x = _mm256_or_si256(
        h,
        _mm256_slli_epi32::<16>(_mm256_sub_epi32(
            x,
            _mm256_mullo_epi32(h, _mm256_set1_epi32(100)),
        )),
    );
    // Per 16-bit lane v < 100: v / 10 = (v · 103) >> 10.
    let t = _mm256_srli_epi16::<10>(_mm256_mullo_epi16(x, _mm256_set1_epi16(103)));
    let raw = _mm256_or_si256(
        t,
        _mm256_slli_epi16::<8>(_mm256_sub_epi16(
            x,
            _mm256_mullo_epi16(t, _mm256_set1_epi16(10)),
        )),
    );
    // One bit per zero byte; a lane's leading zero digits are its low bytes' run of ones.
    let zeros = _mm256_movemask_epi8(_mm256_cmpeq_epi8(raw, _mm256_setzero_si256())) as u32;
    let mut out = [0u64; 4];
    // SAFETY: `out` holds the 32 bytes written (an unaligned store).
    unsafe { _mm256_storeu_si256(out.as_mut_ptr().cast(), raw) };
    let lead = |k: u32| (!(zeros >> (8 * k)) as u8).trailing_zeros();
    Four {
        raw: out,
        lead: [lead(0), lead(1), lead(2), lead(3)],
        neg,
        fits,
    }
}

#[cfg(test)]
mod tests {
    use super::four;
    use crate::output::fmt::{POW10, eight_digits};

    /// Every lane as the scalar path finds it: the same rounding, digits, zeros and sign.
    #[test]
    fn lanes_equal_the_scalar_split() {
        if !std::arch::is_x86_feature_detected!("avx2") {
            return;
        }
        let mut x = 0x9e37_79b9_7f4a_7c15_u64;
        let mut next = || {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            x
        };
        let special = [
            0.0,
            -0.0,
            0.5,
            -0.5,
            0.49999999999999994,
            99_999_999.5,
            -99_999_999.4,
            1e8,
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
            1e300,
            -1e-300,
            2.5,
            -2.5,
        ];
        let mut checked = 0;
        for i in 0..40_000 {
            let mut v = [0.0; 4];
            let mut scale = [0.0; 4];
            for k in 0..4 {
                let r = next();
                let d = (r >> 3) as usize % 8;
                scale[k] = POW10[d];
                v[k] = if i % 7 == 0 && k == 1 {
                    special[(r >> 9) as usize % special.len()] / scale[k]
                } else {
                    let mant = (r >> 11) as f64 / (1u64 << 53) as f64 - 0.5;
                    mant * 10f64.powi((r % 11) as i32)
                };
            }
            // SAFETY: AVX2 is present (checked above).
            let f = unsafe { four(&v, &scale) };
            for k in 0..4 {
                let y = v[k] * scale[k];
                let q = y.round();
                let fits = q.is_finite() && q.abs() < 1e8;
                assert_eq!(f.fits >> k & 1 == 1, fits, "{} x {}", v[k], scale[k]);
                if !fits {
                    continue;
                }
                let n = q.abs() as u32;
                let raw = eight_digits(n);
                assert_eq!(f.raw[k], raw, "{} x {}", v[k], scale[k]);
                assert_eq!(f.lead[k], raw.trailing_zeros() / 8);
                assert_eq!(f.neg >> k & 1 == 1, q < 0.0, "{} x {}", v[k], scale[k]);
                checked += 1;
            }
        }
        assert!(checked > 80_000, "{checked}");
    }
}
