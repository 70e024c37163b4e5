//! x^0.8 for an x that changes a little from one call to the next (the turbulent flat
//! plate's Re^0.8, once a step): Newton's iteration for the inverse fifth root, started from
//! the last value, instead of a libm `pow` call, whose latency was an eighth of a step.
//! Agrees with `powf(0.8)` to a few units in the last place (a test checks); the last bit
//! may depend on the argument before (the caller memoises repeats).

/// The last argument and its inverse fifth root.
#[derive(Debug, Clone, Copy)]
pub struct WarmPow08 {
    x: f64,
    /// x^-0.2.
    z: f64,
}

impl Default for WarmPow08 {
    fn default() -> Self {
        WarmPow08 {
            x: f64::NAN,
            z: f64::NAN,
        }
    }
}

impl WarmPow08 {
    /// x^0.8 for x > 0.
    #[inline(always)]
    pub fn pow08(&mut self, x: f64) -> f64 {
        let d = x / self.x - 1.0;
        // Within 5 % of the last argument (false for the first call and for NaN).
        let z = if d.abs() <= 0.05 {
            // (1 + d)^-0.2 to third order (error ≤ 1.1e-5), then two Newton steps: the error
            // goes as 3ε², so 1e-5 → 4e-10 → round-off.
            let mut z = self.z * (1.0 + d * (-0.2 + d * (0.12 - 0.088 * d)));
            for _ in 0..2 {
                let z2 = z * z;
                let z5 = z2 * z2 * z;
                z += z * (1.0 - x * z5) * 0.2;
            }
            z
        } else {
            x.powf(-0.2)
        };
        self.x = x;
        self.z = z;
        x * z
    }
}

#[cfg(test)]
mod tests {
    use super::WarmPow08;

    fn rel(a: f64, b: f64) -> f64 {
        (a - b).abs() / b.abs()
    }

    #[test]
    fn follows_powf_through_small_steps_and_jumps() {
        let mut p = WarmPow08::default();
        let mut worst = 0.0f64;
        let mut x = 5.0e5;
        let mut s = 0x9e37_79b9_7f4a_7c15_u64;
        for i in 0..200_000 {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            let u = (s >> 11) as f64 / (1u64 << 53) as f64; // [0, 1)
            // Mostly the steps of a drive (up to ±6 % of x), sometimes a jump.
            x = if i % 997 == 0 {
                1e3 + u * 1e8
            } else {
                (x * (1.0 + 0.12 * (u - 0.5))).clamp(1.0, 1e9)
            };
            worst = worst.max(rel(p.pow08(x), x.powf(0.8)));
        }
        // `powf(0.8)` raises to the double nearest 0.8, 0.8 + 4.4e-17, which moves it by
        // 4.4e-17 ln x (8e-16 at x = 1e8) from x^(4/5): a few ulp either way is agreement.
        assert!(worst < 2e-15, "worst relative error {worst:e}");
    }
}
