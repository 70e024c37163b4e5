//! NEDC generated from the UNECE Regulation 83 segment table: 4 × ECE-15 + EUDC.

use super::Cycle;

/// (duration s, speed at the end km/h): each segment ramps linearly from the previous speed.
const ECE15: [(f64, f64); 25] = [
    (11.0, 0.0),  // idle
    (4.0, 15.0),  // accelerate
    (8.0, 15.0),  // steady
    (2.0, 10.0),  // decelerate
    (3.0, 0.0),   // decelerate, clutch disengaged
    (21.0, 0.0),  // idle
    (5.0, 15.0),  // accelerate
    (2.0, 15.0),  // gear change
    (5.0, 32.0),  // accelerate
    (24.0, 32.0), // steady
    (8.0, 10.0),  // decelerate
    (3.0, 0.0),   // decelerate, clutch disengaged
    (21.0, 0.0),  // idle
    (5.0, 15.0),  // accelerate
    (2.0, 15.0),  // gear change
    (9.0, 35.0),  // accelerate
    (2.0, 35.0),  // gear change
    (8.0, 50.0),  // accelerate
    (12.0, 50.0), // steady
    (8.0, 35.0),  // decelerate
    (13.0, 35.0), // steady
    (2.0, 35.0),  // gear change
    (7.0, 10.0),  // decelerate
    (3.0, 0.0),   // decelerate, clutch disengaged
    (7.0, 0.0),   // idle
];

const EUDC: [(f64, f64); 21] = [
    (20.0, 0.0),
    (5.0, 15.0),
    (2.0, 15.0),
    (9.0, 35.0),
    (2.0, 35.0),
    (8.0, 50.0),
    (2.0, 50.0),
    (13.0, 70.0),
    (50.0, 70.0),
    (8.0, 50.0),
    (69.0, 50.0),
    (13.0, 70.0),
    (50.0, 70.0),
    (35.0, 100.0),
    (30.0, 100.0),
    (20.0, 120.0),
    (10.0, 120.0),
    (16.0, 80.0),
    (8.0, 50.0),
    (10.0, 0.0),
    (20.0, 0.0),
];

/// The NEDC at 1 Hz.
pub fn nedc() -> Cycle {
    let mut knots = vec![(0.0f64, 0.0f64)];
    let mut t = 0.0;
    for seg in ECE15
        .iter()
        .cycle()
        .take(4 * ECE15.len())
        .chain(EUDC.iter())
    {
        t += seg.0;
        knots.push((t, seg.1 / 3.6));
    }
    // Sample the piecewise-linear profile at whole seconds (every knot is a whole second).
    let total = t as usize;
    let mut times = Vec::with_capacity(total + 1);
    let mut speeds = Vec::with_capacity(total + 1);
    let mut k = 0;
    for s in 0..=total {
        let ts = s as f64;
        while k + 1 < knots.len() - 1 && knots[k + 1].0 <= ts {
            k += 1;
        }
        let (t0, v0) = knots[k];
        let (t1, v1) = knots[(k + 1).min(knots.len() - 1)];
        let v = if t1 > t0 {
            v0 + (v1 - v0) * (ts - t0) / (t1 - t0)
        } else {
            v1
        };
        times.push(ts);
        speeds.push(v);
    }
    Cycle::new("nedc", times, speeds)
}

#[cfg(test)]
mod tests {
    #[test]
    fn nedc_published_figures() {
        // UNECE R83: 1180 s, 11.03 km, max 120 km/h; ECE-15 195 s, EUDC 400 s.
        let c = super::nedc();
        assert_eq!(c.duration_s(), 1180.0);
        assert!(
            (c.total_distance_m() / 1e3 - 11.03).abs() < 0.01,
            "{}",
            c.total_distance_m()
        );
        let vmax = c.speed_mps.iter().cloned().fold(0.0, f64::max) * 3.6;
        assert!((vmax - 120.0).abs() < 1e-9);
        // The first ECE-15 ends at rest at 195 s and the EUDC starts with 20 s idle.
        assert_eq!(c.speed_mps[195], 0.0);
        assert!(c.speed_mps[780..=800].iter().all(|v| *v == 0.0));
        assert!((c.speed_mps[61] * 3.6 - 32.0).abs() < 1e-9);
    }
}
