//! Water condensing on (and evaporating from) a glass inner surface, and the fogging signal.
//!
//! When the cabin air's dew point is above the glass's inner-surface temperature, vapour
//! diffuses to the glass and condenses there. The mass-transfer coefficient follows from the
//! inside convection coefficient by the Chilton–Colburn (Lewis) analogy,
//! `g = h / (c_p Le^⅔)` in kg/(m² s) per unit humidity-ratio difference (Incropera & DeWitt,
//! ch. 6), and the flux is `ṁ'' = g (W_air − W_sat(t_glass))`. The same law evaporates a
//! film back into drier air. The flux is positive onto the glass.
//!
//! Energy: the vapour leaves the air carrying `h_g(t_air)` per kg; the glass node receives the
//! latent heat and the vapour's sensible cooling, `h_g(t_air) − h_f(t_glass)`, and the film
//! keeps `h_f(t_glass)`. The three terms sum to zero (tested).

use super::psychro::{cp_moist, dew_point_c, h_liquid_j_kg, h_vapour_j_kg, pw_from_w, w_sat};
use serde::{Deserialize, Serialize};

/// Condensation parameters (config section `[condensation]`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct CondensationParams {
    /// Lewis number `Le = α/D` of water vapour in air: 0.87 from α = 22.5e−6 m²/s (air at
    /// 300 K) and D = 0.26e−4 m²/s (H₂O–air at 298 K), Incropera & DeWitt Tables A.4 and
    /// A.8 [src].
    pub lewis: f64,
    /// Film on the glass, g/m², above which it counts as fogged even when no longer
    /// condensing (a film of a few tenths of a gram per m² already scatters light) [eng].
    pub fog_film_g_m2: f64,
    /// Fogging risk is flagged when the glass is less than this above the cabin dew point, K
    /// [eng].
    pub risk_margin_k: f64,
}

impl Default for CondensationParams {
    fn default() -> Self {
        Self {
            lewis: 0.87,
            fog_film_g_m2: 0.5,
            risk_margin_k: 2.0,
        }
    }
}

impl CondensationParams {
    /// Mass-transfer coefficient from a convection coefficient, kg/(m² s) per kg/kg:
    /// `g = h / (c_p,moist Le^⅔)`.
    pub fn g_kg_m2s(&self, h_w_m2k: f64, w_air: f64) -> f64 {
        self.film_law().g_kg_m2s(h_w_m2k, w_air)
    }

    /// The film law's constants, computed once (the model derives them with its other
    /// constants: `Le^⅔` is a `powf`, which the compiler hoisted out of the glass loop into
    /// every evaluation).
    pub fn film_law(&self) -> FilmLaw {
        FilmLaw {
            lewis_23: self.lewis.powf(2.0 / 3.0),
            film_ref_g_m2: self.fog_film_g_m2.max(0.01),
        }
    }
}

/// What [`glass_flux_kg_s`] takes of [`CondensationParams`]: `Le^⅔`, and the film below
/// which a drying film slows, g/m² (the fogged threshold, at least 0.01).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FilmLaw {
    lewis_23: f64,
    film_ref_g_m2: f64,
}

impl FilmLaw {
    /// `g = h / (c_p,moist Le^⅔)`, kg/(m² s) per kg/kg.
    #[inline(always)]
    fn g_kg_m2s(&self, h_w_m2k: f64, w_air: f64) -> f64 {
        h_w_m2k / (cp_moist(w_air) * self.lewis_23)
    }
}

/// Water exchanged between the cabin air and one glass surface.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GlassWater {
    /// Water onto the glass, kg/s: > 0 condensing, < 0 the film evaporating.
    pub m_dot_kg_s: f64,
    /// Heat into the glass node, W: `ṁ (h_g(t_air) − h_f(t_glass))` (negative when the film
    /// evaporates and cools the glass).
    pub q_glass_w: f64,
    /// Enthalpy carried into the film, W: `ṁ h_f(t_glass)`.
    pub h_film_w: f64,
    /// Enthalpy into the cabin air, W: `−ṁ h_g(t_air)`.
    pub q_air_w: f64,
    /// The cabin air's dew point, °C.
    pub t_dew_c: f64,
    /// The glass is fogged: condensing now, or holding more film than `fog_film_g_m2`.
    pub fogged: bool,
    /// The glass is within `risk_margin_k` of the dew point (or below it).
    pub fog_risk: bool,
}

/// The water flux onto one glass, kg/s (> 0 condensing, < 0 a film evaporating), for the
/// model's step: no dew point (the signals compute it once). Evaporation needs a film and
/// slows as the film thins below the fogged threshold (a film breaks into drops that dry
/// from their edges), so a film dries out smoothly toward zero instead of past it.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
pub fn glass_flux_kg_s(
    w_air: f64,
    t_glass_c: f64,
    area_m2: f64,
    h_in_w_m2k: f64,
    film_kg: f64,
    p_pa: f64,
    law: &FilmLaw,
) -> f64 {
    let dw = w_air - w_sat(t_glass_c, p_pa);
    if dw > 0.0 {
        law.g_kg_m2s(h_in_w_m2k, w_air) * area_m2 * dw
    } else if film_kg > 0.0 {
        let film_ref_kg = area_m2 * law.film_ref_g_m2 * 1e-3;
        let wetted = (film_kg / film_ref_kg).min(1.0);
        law.g_kg_m2s(h_in_w_m2k, w_air) * area_m2 * dw * wetted
    } else {
        0.0
    }
}

/// The water flux between cabin air at `(t_air_c, w_air)` and a glass of `area_m2` whose
/// inner surface is at `t_glass_c` with inside convection `h_in_w_m2k`, holding `film_kg` of
/// water, with its heat and the fogging flags (see [`glass_flux_kg_s`]).
#[allow(clippy::too_many_arguments)]
pub fn glass_water(
    t_air_c: f64,
    w_air: f64,
    t_glass_c: f64,
    area_m2: f64,
    h_in_w_m2k: f64,
    film_kg: f64,
    p_pa: f64,
    params: &CondensationParams,
) -> GlassWater {
    let t_dew_c = dew_point_c(pw_from_w(w_air, p_pa));
    let law = params.film_law();
    let m_dot = glass_flux_kg_s(w_air, t_glass_c, area_m2, h_in_w_m2k, film_kg, p_pa, &law);
    let film_g_m2 = if area_m2 > 0.0 {
        film_kg * 1e3 / area_m2
    } else {
        0.0
    };
    GlassWater {
        m_dot_kg_s: m_dot,
        q_glass_w: m_dot * (h_vapour_j_kg(t_air_c) - h_liquid_j_kg(t_glass_c)),
        h_film_w: m_dot * h_liquid_j_kg(t_glass_c),
        q_air_w: -m_dot * h_vapour_j_kg(t_air_c),
        t_dew_c,
        fogged: m_dot > 0.0 || film_g_m2 > params.fog_film_g_m2,
        fog_risk: t_glass_c - t_dew_c < params.risk_margin_k,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::physics::psychro::{P_STD_PA, w_from_rh};

    const P: f64 = P_STD_PA;

    #[test]
    fn condensation_by_hand() {
        // Cabin 20 °C / 60 % (W 8.7345 g/kg, dew point 12.01 °C by PsychroLib) against a
        // windshield at 5 °C (W_sat 5.4019 g/kg), h_i 6 W/m²K, 1 m², Le 0.87:
        // g = 6 / ((1006 + 1860·0.0087345)·0.87^⅔) = 6.4405e−3 kg/m²s;
        // ṁ = g (8.7345 − 5.4019) g/kg = 0.021463 g/s;
        // q_glass = ṁ (2501e3 + 1860·20 − 4186·5) J/kg = 54.03 W; film ṁ·4186·5 = 0.449 W.
        let w = w_from_rh(20.0, 0.6, P);
        let p = CondensationParams::default();
        assert!((p.g_kg_m2s(6.0, w) - 6.4405e-3).abs() < 1e-7);
        let r = glass_water(20.0, w, 5.0, 1.0, 6.0, 0.0, P, &p);
        assert!(
            (r.m_dot_kg_s * 1e3 - 0.021463).abs() < 2e-6,
            "{}",
            r.m_dot_kg_s
        );
        assert!((r.q_glass_w - 54.028).abs() < 0.01, "{}", r.q_glass_w);
        assert!((r.h_film_w - 0.4492).abs() < 1e-3);
        assert!((r.t_dew_c - 12.007).abs() < 5e-3);
        assert!(r.fogged && r.fog_risk);
        // Energy: what the air loses the glass and the film gain.
        assert!((r.q_air_w + r.q_glass_w + r.h_film_w).abs() < 1e-12);
    }

    #[test]
    fn no_condensation_above_the_dew_point_and_a_film_dries() {
        let w = w_from_rh(20.0, 0.6, P);
        let p = CondensationParams::default();
        // Glass at 15 °C (above the 12.0 °C dew point), dry: nothing.
        let dry = glass_water(20.0, w, 15.0, 1.0, 6.0, 0.0, P, &p);
        assert_eq!(dry.m_dot_kg_s, 0.0);
        assert!(!dry.fogged && !dry.fog_risk);
        // 13 °C is within the 2 K margin: a risk, not yet fog.
        let near = glass_water(20.0, w, 13.0, 1.0, 6.0, 0.0, P, &p);
        assert!(near.fog_risk && !near.fogged && near.m_dot_kg_s == 0.0);
        // With 2 g of film at 15 °C (W_sat 10.6475 g/kg) it evaporates:
        // g (8.7345 − 10.6475) g/kg = −0.012320 g/s, and cools the glass.
        let wet = glass_water(20.0, w, 15.0, 1.0, 6.0, 0.002, P, &p);
        assert!(
            (wet.m_dot_kg_s * 1e3 + 0.012320).abs() < 2e-6,
            "{}",
            wet.m_dot_kg_s
        );
        assert!(wet.q_glass_w < 0.0 && wet.fogged);
        assert!((wet.q_air_w + wet.q_glass_w + wet.h_film_w).abs() < 1e-12);
        // A film thinner than the fogged threshold (0.5 g/m²) dries in proportion: 0.1 g on
        // 1 m² at a fifth of the rate.
        let thin = glass_flux_kg_s(w, 15.0, 1.0, 6.0, 1e-4, P, &p.film_law());
        assert!((thin - 0.2 * wet.m_dot_kg_s).abs() < 1e-15);
        assert_eq!(
            glass_flux_kg_s(w, 15.0, 1.0, 6.0, 0.0, P, &p.film_law()),
            0.0
        );
    }
}
