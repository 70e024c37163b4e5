//! The virtual clock that decouples physics steps from drawing: pause, a speed factor and
//! "max", with a clamp so that a slow frame cannot make the simulation spiral. Fed wall-clock
//! durations by the caller, so tests inject them.

use std::time::Duration;

/// Speed factors, in simulated seconds per wall second; `None` is "as fast as frames allow".
pub const SPEEDS: [Option<f64>; 7] = [
    Some(0.5),
    Some(1.0),
    Some(2.0),
    Some(5.0),
    Some(10.0),
    Some(60.0),
    None,
];

/// Longest wall time one frame may account for: a stall is not caught up.
pub const MAX_FRAME: Duration = Duration::from_millis(250);

#[derive(Debug, Clone, PartialEq)]
pub struct Pacer {
    pub speed: usize,
    pub paused: bool,
    /// Simulated time owed to the virtual clock, s.
    debt_s: f64,
}

/// What a frame should do.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Plan {
    /// Run exactly this many steps.
    Steps(u64),
    /// Run steps until the frame's time budget is spent.
    Max,
}

impl Default for Pacer {
    fn default() -> Self {
        Pacer {
            speed: 1,
            paused: false,
            debt_s: 0.0,
        }
    }
}

impl Pacer {
    pub fn factor(&self) -> Option<f64> {
        SPEEDS[self.speed]
    }

    pub fn label(&self) -> String {
        match self.factor() {
            Some(f) if f < 1.0 => format!("{f}×"),
            Some(f) => format!("{f:.0}×"),
            None => "max".into(),
        }
    }

    pub fn faster(&mut self) {
        self.speed = (self.speed + 1).min(SPEEDS.len() - 1);
    }

    pub fn slower(&mut self) {
        self.speed = self.speed.saturating_sub(1);
    }

    pub fn toggle_pause(&mut self) {
        self.paused = !self.paused;
        self.debt_s = 0.0;
    }

    /// The steps of `dt_s` owed after `wall` of real time.
    pub fn plan(&mut self, wall: Duration, dt_s: f64) -> Plan {
        if self.paused {
            self.debt_s = 0.0;
            return Plan::Steps(0);
        }
        let Some(f) = self.factor() else {
            self.debt_s = 0.0;
            return Plan::Max;
        };
        self.debt_s += wall.min(MAX_FRAME).as_secs_f64() * f;
        // A frame stream that adds up to a whole step (30 × 33.3 ms) should give it.
        let n = (self.debt_s / dt_s + 1e-6).floor();
        self.debt_s -= n * dt_s;
        Plan::Steps(n as u64)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const FRAME: Duration = Duration::from_nanos(33_333_333);

    #[test]
    fn real_time_runs_ten_steps_a_second() {
        let mut p = Pacer::default();
        let mut steps = 0;
        for _ in 0..30 {
            if let Plan::Steps(n) = p.plan(FRAME, 0.1) {
                steps += n;
            }
        }
        assert_eq!(steps, 10);
    }

    #[test]
    fn factors_scale_and_pause_stops() {
        let mut p = Pacer::default();
        p.faster();
        p.faster();
        p.faster(); // 10×
        assert_eq!(p.label(), "10×");
        let total: u64 = (0..30)
            .map(|_| {
                if let Plan::Steps(n) = p.plan(FRAME, 0.1) {
                    n
                } else {
                    0
                }
            })
            .sum();
        // 30 frames of 33.33 ms are 9.9999999 s: 100 steps, less one for the lost nanoseconds.
        assert!((99..=100).contains(&total), "{total}");
        p.toggle_pause();
        assert_eq!(p.plan(Duration::from_secs(3), 0.1), Plan::Steps(0));
        p.toggle_pause();
        // The debt was dropped while paused: nothing is owed for the pause.
        assert_eq!(p.plan(Duration::ZERO, 0.1), Plan::Steps(0));
        p.slower();
        p.slower();
        p.slower();
        p.slower();
        assert_eq!(p.label(), "0.5×");
        p.speed = SPEEDS.len() - 1;
        assert_eq!(p.plan(FRAME, 0.1), Plan::Max);
        p.faster();
        assert_eq!(p.label(), "max");
    }

    #[test]
    fn a_stalled_frame_is_clamped() {
        let mut p = Pacer::default();
        // Five seconds lost (a suspended terminal): only 250 ms are made up at 1×.
        assert_eq!(p.plan(Duration::from_secs(5), 0.1), Plan::Steps(2));
        assert_eq!(p.plan(Duration::from_millis(50), 0.1), Plan::Steps(1));
    }
}
