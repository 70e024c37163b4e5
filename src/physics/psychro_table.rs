//! The saturation pressure as a table (the one speed trick of the moist-air properties; the
//! closed form in `psychro` is its oracle): per 0.5 K interval the cubic Hermite polynomial
//! through the closed form's values and slopes at both ends. The grid has a node on the
//! triple point, and each interval takes the phase it lies in, so the kink between ice and
//! liquid is kept where it is.

use super::psychro::{T_TRIPLE_C, p_ws_side_pa};
use std::sync::LazyLock;

/// Grid spacing, K, and the first node, °C (a node falls on the triple point).
const H_K: f64 = 0.5;
const T0_C: f64 = T_TRIPLE_C - 200.0 * H_K;
/// Intervals: −99.99 … 200.01 °C.
const N: usize = 600;

/// Each interval's polynomial in `s = (t − t_i)/h`: `((c3 s + c2) s + c1) s + c0`, Pa.
static TABLE: LazyLock<Box<[[f64; 4]; N]>> = LazyLock::new(|| {
    let mut t = Box::new([[0.0; 4]; N]);
    for (i, c) in t.iter_mut().enumerate() {
        let (a, b) = (T0_C + i as f64 * H_K, T0_C + (i + 1) as f64 * H_K);
        // The interval's phase: ice below the triple point (its right end included).
        let liquid = a >= T_TRIPLE_C - 1e-9;
        let (p0, d0) = p_ws_side_pa(a, liquid);
        let (p1, d1) = p_ws_side_pa(b, liquid);
        let (m0, m1) = (d0 * H_K, d1 * H_K);
        *c = [
            p0,
            m0,
            3.0 * (p1 - p0) - 2.0 * m0 - m1,
            2.0 * (p0 - p1) + m0 + m1,
        ];
    }
    t
});

/// The interval `t_c` lies in, and where in it (`s` in [0, 1)); `None` outside the table
/// (or for NaN).
#[inline(always)]
fn locate(t_c: f64) -> Option<(&'static [f64; 4], f64)> {
    let u = (t_c - T0_C) / H_K;
    if !(0.0..N as f64).contains(&u) {
        return None;
    }
    // `u` is in [0, N), so its whole part is exact as an i32; x86-64 converts to and from
    // i32 in one instruction each, to and from usize in several.
    let i = u as i32;
    Some((&TABLE[i as usize], u - f64::from(i)))
}

/// The table's saturation pressure at `t_c`, Pa; `None` outside it (or for NaN).
#[inline]
pub fn p_ws_pa(t_c: f64) -> Option<f64> {
    let (c, s) = locate(t_c)?;
    Some(((c[3] * s + c[2]) * s + c[1]) * s + c[0])
}

/// The table's saturation pressure and its slope at `t_c`, Pa and Pa/K; `None` outside it.
#[inline]
pub fn p_ws_slope(t_c: f64) -> Option<(f64, f64)> {
    let (c, s) = locate(t_c)?;
    let p = ((c[3] * s + c[2]) * s + c[1]) * s + c[0];
    let dp = ((3.0 * c[3] * s + 2.0 * c[2]) * s + c[1]) / H_K;
    Some((p, dp))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::physics::psychro::p_ws_exact_pa;

    /// Within 2.5e-7 of the closed form everywhere in the table (the worst, 1.9e-7, at the
    /// cold end where the curve is steepest), at points between the nodes
    /// and on them, on both sides of the triple point; the closed form outside.
    #[test]
    fn the_table_is_the_closed_form_to_2_5e_7() {
        let mut worst: f64 = 0.0;
        let mut t = T0_C;
        while t < T0_C + N as f64 * H_K {
            let exact = p_ws_exact_pa(t);
            let rel = (p_ws_pa(t).unwrap() / exact - 1.0).abs();
            worst = worst.max(rel);
            t += 0.0173;
        }
        assert!(worst < 2.5e-7, "worst relative error {worst:e}");
        assert!(worst > 0.0, "a table, not the closed form");
        // Just below and at the triple point: ice, then liquid, as the closed form.
        for t in [T_TRIPLE_C - 1e-6, T_TRIPLE_C, 25.0, -40.0] {
            assert!(
                (p_ws_pa(t).unwrap() / p_ws_exact_pa(t) - 1.0).abs() < 2.5e-7,
                "{t}"
            );
        }
        assert_eq!(p_ws_pa(-150.0), None);
        assert_eq!(p_ws_pa(250.0), None);
        assert_eq!(p_ws_pa(f64::NAN), None);
        // A published point: 2.3392 kPa at 20 °C (ASHRAE HOF 2017 ch. 1, table 3).
        assert!((crate::physics::psychro::p_ws_pa(20.0) - 2339.2).abs() < 0.5);
    }
}
