//! Memos for the step: outside convection by speed, the sun's trigonometry by heading.

use crate::config::Config;
use crate::physics::sun::SunState;
use crate::physics::surface::N_SURF;

/// Sun azimuth, altitude and vehicle yaw: what surface irradiance depends on.
pub(super) type SunKey = (f64, f64, f64);
/// Direct, diffuse and reflected sun on each surface, W.
pub(super) type Irradiance = [[f64; 3]; N_SURF];

/// The sun as one stage sees it: altitude and relative-azimuth sines and cosines.
#[derive(Debug, Clone, Copy, Default)]
pub(super) struct SunView {
    pub(super) sun: SunState,
    pub(super) lit: bool,
    pub(super) sin_b: f64,
    pub(super) cos_b: f64,
    pub(super) sin_da: f64,
    pub(super) cos_da: f64,
}

/// The last two outside-convection evaluations: a step's end speed is the next one's start.
#[derive(Debug, Clone, Default)]
pub(super) struct HCache {
    entries: [(f64, f64); 2],
    next: usize,
    model: Option<crate::physics::convection::ConvectionModel>,
}

impl HCache {
    pub(super) fn get(&mut self, cfg: &Config, pr3: f64, speed_mps: f64) -> f64 {
        let v = speed_mps + cfg.convection.wind_mps;
        if self.model == Some(cfg.convection.model) {
            for (s, h) in self.entries {
                if s == v {
                    return h;
                }
            }
        } else {
            self.model = Some(cfg.convection.model);
            self.entries = [(f64::NAN, 0.0); 2];
        }
        let h = cfg.convection.h_out_pr3(v, pr3);
        self.entries[self.next] = (v, h);
        self.next ^= 1;
        h
    }
}
