//! The scalar series the mirror logs: entity path, legend name with unit, colour, value.
//! One table, so the viewer's styling, the blueprint's views and the tests read the same list.

use crate::engine::Signals;
use crate::physics::load::Load;

/// The net load's line width in the viewer, px (the others keep the viewer's default).
pub const NET_WIDTH_PX: f32 = 2.5;

pub struct Series {
    pub path: &'static str,
    /// Legend name, unit included (Rerun scalars carry no unit of their own).
    pub name: &'static str,
    pub rgb: [u8; 3],
    pub value: fn(&Signals) -> f64,
}

macro_rules! series {
    ($($path:literal, $name:literal, $rgb:expr, |$s:ident| $v:expr;)*) => {
        &[$(Series { path: $path, name: $name, rgb: $rgb, value: |$s: &Signals| $v },)*]
    };
}

// Colours follow the workbench's theme where it has one (cabin amber, vent cyan, ambient
// grey, set-point green). The three sun loads are yellow, orange and olive, apart (three
// yellows could not be told apart; userpass10 #32), and the net load is drawn wider
// (`NET_WIDTH_PX`), which told it from the grey ambient load where the two cross.
pub const SERIES: &[Series] = series![
    "/thermal/cabin_temp_c", "cabin (°C)", [255, 176, 0], |s| s.t_cabin_c;
    "/thermal/vent_temp_c", "vent (°C)", [0, 200, 255], |s| s.t_vent_c;
    "/thermal/ambient_temp_c", "ambient (°C)", [170, 170, 170], |s| s.out.t_amb_c;
    "/thermal/setpoint_c", "set-point (°C)", [80, 220, 100], |s| s.setpoint_c;
    "/thermal/evap_out_c", "evaporator out (°C)", [120, 140, 255], |s| s.t_evap_out_c;
    "/thermal/interior_mass_c", "interior mass (°C)", [200, 120, 60], |s| s.out.t_mass_c;
    "/thermal/roof_c", "roof (°C)", [230, 80, 80], |s| s.out.t_surf_c[0];
    "/thermal/windshield_c", "windshield (°C)", [150, 200, 230], |s| s.out.t_surf_c[1];
    "/humidity/cabin_rh", "cabin RH (0–1)", [255, 176, 0], |s| s.rh_cabin;
    "/humidity/vent_rh", "vent RH (0–1)", [0, 200, 255], |s| s.rh_vent;
    "/humidity/cabin_w_kg_kg", "cabin humidity ratio (kg/kg)", [200, 150, 60], |s| s.w_cabin_kg_kg;
    "/air/co2_ppm", "cabin CO₂ (ppm)", [160, 110, 220], |s| s.co2_ppm;
    "/convection/h_out_w_m2k", "outside h (W/m²K)", [90, 200, 200], |s| s.out.h_out_w_m2k;
    "/loads/q_met_w", "metabolic (W)", [240, 120, 160], |s| s.out.flows.loads[Load::Met];
    "/loads/q_dir_w", "sun direct (W)", [255, 210, 0], |s| s.out.flows.loads[Load::Dir];
    "/loads/q_dif_w", "sun diffuse (W)", [255, 140, 30], |s| s.out.flows.loads[Load::Dif];
    "/loads/q_ref_w", "sun reflected (W)", [150, 160, 30], |s| s.out.flows.loads[Load::Ref];
    "/loads/q_amb_w", "ambient (W)", [170, 170, 170], |s| s.out.flows.loads[Load::Amb];
    "/loads/q_exh_w", "exhaust (W)", [150, 90, 60], |s| s.out.flows.loads[Load::Exh];
    "/loads/q_eng_w", "engine (W)", [220, 90, 40], |s| s.out.flows.loads[Load::Eng];
    "/loads/q_ven_w", "ventilation (W)", [100, 180, 120], |s| s.out.flows.loads[Load::Ven];
    "/loads/q_hvac_w", "HVAC (W)", [0, 200, 255], |s| s.out.flows.loads[Load::Hvac];
    "/loads/q_tot_w", "net (W)", [255, 255, 255], |s| s.out.flows.loads[Load::Tot];
    "/hvac/fan_kg_s", "fan (kg/s)", [0, 200, 255], |s| s.out.fan_kg_s;
    "/hvac/recirc_frac", "recirculation (0–1)", [160, 110, 220], |s| s.out.recirc_frac;
    "/hvac/blend", "blend door (0–1)", [230, 80, 80], |s| s.out.blend;
    "/hvac/ac_on", "AC on (0/1)", [120, 140, 255], |s| if s.out.ac { 1.0 } else { 0.0 };
    "/hvac/q_evap_w", "evaporator (W)", [120, 140, 255], |s| s.out.flows.q_evap_w;
    "/hvac/q_heater_w", "heater (W)", [230, 80, 80], |s| s.out.flows.q_heater_w;
    "/hvac/p_compressor_w", "compressor (W)", [80, 120, 255], |s| s.out.flows.p_compressor_w;
    "/hvac/p_blower_w", "blower (W)", [0, 200, 255], |s| s.out.flows.p_blower_w;
    "/hvac/p_heater_w", "electric heater (W)", [255, 120, 60], |s| s.out.flows.p_heater_w;
    "/hvac/condensate_g_s", "condensate (g/s)", [60, 160, 255], |s| s.out.flows.condensate_kg_s * 1e3;
    "/vehicle/speed_mps", "speed (m/s)", [80, 220, 100], |s| s.speed_mps;
    "/vehicle/accel_mps2", "acceleration (m/s²)", [200, 200, 80], |s| s.accel_mps2;
    "/vehicle/rpm", "engine (rpm)", [220, 90, 40], |s| s.out.rpm;
    "/vehicle/gear", "gear", [170, 170, 170], |s| s.gear as f64;
];

#[cfg(test)]
mod tests {
    use super::SERIES;

    #[test]
    fn the_issue_s_paths_are_there_once() {
        let paths: Vec<&str> = SERIES.iter().map(|s| s.path).collect();
        for p in [
            "/thermal/cabin_temp_c",
            "/thermal/vent_temp_c",
            "/thermal/ambient_temp_c",
            "/thermal/setpoint_c",
            "/humidity/cabin_rh",
            "/humidity/vent_rh",
            "/air/co2_ppm",
            "/convection/h_out_w_m2k",
            "/loads/q_met_w",
            "/loads/q_dir_w",
            "/loads/q_dif_w",
            "/loads/q_ref_w",
            "/loads/q_amb_w",
            "/loads/q_exh_w",
            "/loads/q_eng_w",
            "/loads/q_ven_w",
            "/loads/q_hvac_w",
            "/vehicle/speed_mps",
            "/vehicle/rpm",
        ] {
            assert_eq!(paths.iter().filter(|&&q| q == p).count(), 1, "{p}");
        }
        assert!(paths.iter().any(|p| p.starts_with("/hvac/")));
    }

    /// Each load's series is at its trace column and logs that load.
    #[test]
    fn load_series_follow_the_load_table() {
        use crate::engine::Signals;
        use crate::physics::load::Load;
        let mut s = Signals::default();
        for (i, l) in Load::ALL.iter().enumerate() {
            s.out.flows.loads[*l] = 1.0 + i as f64;
        }
        for l in Load::ALL {
            let path = format!("/loads/{}", l.info().column);
            let series = SERIES.iter().find(|x| x.path == path).expect(&path);
            assert_eq!((series.value)(&s), s.out.flows.loads[l], "{path}");
        }
    }
}
