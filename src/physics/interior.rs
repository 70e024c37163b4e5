//! The interior mass: seats, dashboard and trim as one node (`cabin.interior_*`). It takes the
//! sun the glass transmits and gives heat to the cabin air by inside convection. The sunlit
//! surface (`cabin.sunlit_*`): the temperature of the thin skin of a level surface in the
//! beam (docs/model.md, "Interior").

use super::cabin::CabinParams;

/// The node's constants for a run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InteriorMass {
    /// Heat capacity, J/K, and its inverse.
    pub c_j_k: f64,
    pub inv_c: f64,
    /// Convective conductance to the cabin air, W/K: `h_in A`.
    pub ha_w_k: f64,
}

impl InteriorMass {
    pub fn new(c: &CabinParams) -> InteriorMass {
        InteriorMass {
            c_j_k: c.interior_mass_kg * c.interior_cp_j_kgk,
            inv_c: 1.0 / (c.interior_mass_kg * c.interior_cp_j_kgk),
            ha_w_k: c.h_in_w_m2k * c.interior_area_m2,
        }
    }

    /// Heat into the cabin air, W.
    #[inline(always)]
    pub fn to_air_w(&self, t_mass_c: f64, t_cabin_c: f64) -> f64 {
        self.ha_w_k * (t_mass_c - t_cabin_c)
    }

    /// Its temperature's rate, K/s: the transmitted sun in, convection to the air out.
    #[inline(always)]
    pub fn rate_k_s(&self, q_sun_w: f64, q_to_air_w: f64) -> f64 {
        (q_sun_w - q_to_air_w) * self.inv_c
    }
}

use super::radiation::h_rad_exact_w_m2k;

/// Temperature of a thin sunlit skin (a dashboard top, the parcel shelf), °C, at its
/// quasi-steady balance: what it absorbs, `absorbed_w_m2`, leaves by convection to the air
/// (`h_c_w_m2k`), by long wave to the surroundings at their mean radiant temperature
/// (`t_rad_c`, emissivity `emissivity`, the surroundings large against it) and by conduction
/// through the foam under it into the bulk (`u_back_w_m2k`):
/// `α E = h_c (t − t_air) + ε σ (T⁴ − T_r⁴) + U (t − t_bulk)`.
/// A 1 mm skin (≈ 1.5 kJ/(m² K)) against ≈ 20 W/(m² K) settles in ≈ 80 s, so after the
/// first minutes the steady value is its temperature. The long wave is linearised about the
/// mean of the skin and its surroundings and refined four times (the residual is below
/// 0.1 % of what it absorbs: tested against the exact fourth powers).
pub fn sunlit_surface_c(
    absorbed_w_m2: f64,
    t_air_c: f64,
    t_rad_c: f64,
    t_bulk_c: f64,
    h_c_w_m2k: f64,
    emissivity: f64,
    u_back_w_m2k: f64,
) -> f64 {
    let mut t_c = t_rad_c;
    for _ in 0..4 {
        // ε σ (T⁴ − T_r⁴) = h_r (T − T_r) with h_r = ε σ (T² + T_r²)(T + T_r).
        let h_r = h_rad_exact_w_m2k(emissivity, t_c, t_rad_c);
        t_c = (absorbed_w_m2 + h_c_w_m2k * t_air_c + h_r * t_rad_c + u_back_w_m2k * t_bulk_c)
            / (h_c_w_m2k + h_r + u_back_w_m2k);
    }
    t_c
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::physics::radiation::SIGMA_W_M2K4;

    const K0: f64 = 273.15;

    /// The skin's balance holds with the exact fourth powers (not the linearisation), and
    /// without sun a skin among surroundings at one temperature is at that temperature.
    #[test]
    fn sunlit_skin_balances_what_it_absorbs() {
        for (e, t_air, t_rad, t_bulk) in [
            (400.0, 60.0, 62.0, 65.0),
            (200.0, 50.0, 55.0, 52.0),
            (0.0, 30.0, 30.0, 30.0),
            (600.0, 20.0, 10.0, 25.0),
        ] {
            let t = sunlit_surface_c(e, t_air, t_rad, t_bulk, 8.0, 0.9, 2.0);
            let lw = 0.9 * SIGMA_W_M2K4 * ((t + K0).powi(4) - (t_rad + K0).powi(4));
            let out = 8.0 * (t - t_air) + lw + 2.0 * (t - t_bulk);
            assert!((out - e).abs() <= 1e-3 * e.max(1.0), "{e}: {out} at {t}");
        }
        assert!((sunlit_surface_c(0.0, 30.0, 30.0, 30.0, 8.0, 0.9, 2.0) - 30.0).abs() < 1e-12);
        // By hand: 360 W/m² on a skin among 60 °C surroundings, h_c 8, U 2, ε 0.9:
        // h_r ≈ 0.9 · 4σ · (345.6 K)³ ≈ 8.4, so ≈ 360 / 18.4 ≈ 19.6 K above them.
        let t = sunlit_surface_c(360.0, 60.0, 60.0, 60.0, 8.0, 0.9, 2.0);
        assert!((t - 79.6).abs() < 0.6, "{t}");
    }
}
