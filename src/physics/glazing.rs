//! Solar optics of a single glass pane versus the angle of incidence: Fresnel reflection at
//! both faces (both polarisations) with Bouguer absorption along the refracted path and the
//! multiple inter-reflections summed (Duffie & Beckman, Solar Engineering of Thermal
//! Processes, ch. 5). The model gives the *shape* of transmittance and absorptance against
//! angle; cabin scales it so normal incidence returns the configured τ and α of each glass.
//!
//! Angles in degrees or as cosines as named; all results are fractions of the incident beam.

use serde::{Deserialize, Serialize};

/// Glass optics parameters (config section `[glazing]`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct GlazingParams {
    /// Refractive index of the glass over the solar spectrum: 1.526 for soda-lime glass
    /// (Duffie & Beckman) [src].
    pub refractive_index: f64,
}

impl Default for GlazingParams {
    fn default() -> Self {
        Self {
            refractive_index: 1.526,
        }
    }
}

/// Transmittance, reflectance and absorptance of one pane for a beam (they sum to 1).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PaneOptics {
    pub tau: f64,
    pub rho: f64,
    pub alpha: f64,
}

/// A pane of refractive index `n` and absorption `KL` (extinction coefficient × thickness).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pane {
    pub n: f64,
    pub kl: f64,
}

impl Pane {
    /// Beam optics at an angle of incidence with cosine `cos_theta` (clamped to 0..1; at
    /// grazing incidence everything is reflected).
    pub fn optics(&self, cos_theta: f64) -> PaneOptics {
        let c1 = cos_theta.clamp(0.0, 1.0);
        if c1 <= 1e-9 {
            return PaneOptics {
                tau: 0.0,
                rho: 1.0,
                alpha: 0.0,
            };
        }
        let s1 = (1.0 - c1 * c1).sqrt();
        let s2 = s1 / self.n;
        let c2 = (1.0 - s2 * s2).sqrt();
        // Fresnel reflectances of one face for the two polarisations, written with the
        // cosines so normal incidence needs no special case: r⊥ = ((c1 − n c2)/(c1 + n c2))²,
        // r∥ = ((c2 − n c1)/(c2 + n c1))² (equal to the sin²/tan² forms).
        let r_perp = ((c1 - self.n * c2) / (c1 + self.n * c2)).powi(2);
        let r_par = ((c2 - self.n * c1) / (c2 + self.n * c1)).powi(2);
        let ta = (-self.kl / c2).exp();
        let mut out = PaneOptics {
            tau: 0.0,
            rho: 0.0,
            alpha: 0.0,
        };
        for r in [r_perp, r_par] {
            let d = 1.0 - (r * ta) * (r * ta);
            out.tau += 0.5 * ta * (1.0 - r) * (1.0 - r) / d;
            out.rho += 0.5 * (r + r * (1.0 - r) * (1.0 - r) * ta * ta / d);
            out.alpha += 0.5 * (1.0 - ta) * (1.0 - r) / (1.0 - r * ta);
        }
        out
    }

    /// The pane of index `n` whose normal-incidence transmittance is `tau_normal`, by
    /// bisection on KL. `None` when no absorbing pane has it (τ must lie in 0 < τ ≤ the
    /// non-absorbing pane's `(1 − r)/(1 + r)`, 0.917 at n = 1.526).
    pub fn with_normal_transmittance(n: f64, tau_normal: f64) -> Option<Pane> {
        let clear = Pane { n, kl: 0.0 }.optics(1.0).tau;
        if !(tau_normal > 0.0 && tau_normal <= clear) {
            return None;
        }
        let (mut lo, mut hi) = (0.0, 50.0);
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if (Pane { n, kl: mid }).optics(1.0).tau > tau_normal {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        Some(Pane {
            n,
            kl: 0.5 * (lo + hi),
        })
    }

    /// Hemispherical (isotropic diffuse) averages `2 ∫ x(θ) cos θ sin θ dθ` of τ and α
    /// (Simpson's rule in θ, 180 intervals).
    pub fn diffuse(&self) -> PaneOptics {
        const N: usize = 180;
        let h = std::f64::consts::FRAC_PI_2 / N as f64;
        let (mut tau, mut alpha) = (0.0, 0.0);
        for i in 0..=N {
            let th = i as f64 * h;
            let w = if i == 0 || i == N {
                1.0
            } else if i % 2 == 1 {
                4.0
            } else {
                2.0
            };
            let o = self.optics(th.cos());
            let k = w * 2.0 * th.cos() * th.sin();
            tau += k * o.tau;
            alpha += k * o.alpha;
        }
        tau *= h / 3.0;
        alpha *= h / 3.0;
        PaneOptics {
            tau,
            rho: 1.0 - tau - alpha,
            alpha,
        }
    }
}

/// A glass surface's configured normal-incidence τ and α, with the angular shape of the pane
/// that has that τ: `τ(θ) = τ_n · τ_pane(θ)/τ_pane(0)`, likewise α.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AngularGlass {
    tau_n: f64,
    alpha_n: f64,
    pane: Pane,
    pane_normal: PaneOptics,
    diffuse: PaneOptics,
}

impl AngularGlass {
    /// `None` when `tau_normal` is outside what a pane of this index can transmit (see
    /// [`Pane::with_normal_transmittance`]) or `alpha_normal` is not in 0..1 − τ_n.
    pub fn new(params: &GlazingParams, tau_normal: f64, alpha_normal: f64) -> Option<Self> {
        if !(0.0..=1.0 - tau_normal).contains(&alpha_normal) {
            return None;
        }
        let pane = Pane::with_normal_transmittance(params.refractive_index, tau_normal)?;
        Some(AngularGlass {
            tau_n: tau_normal,
            alpha_n: alpha_normal,
            pane,
            pane_normal: pane.optics(1.0),
            diffuse: pane.diffuse(),
        })
    }

    pub fn pane(&self) -> Pane {
        self.pane
    }

    /// Beam transmittance and absorptance at incidence cosine `cos_theta`.
    pub fn beam(&self, cos_theta: f64) -> (f64, f64) {
        let o = self.pane.optics(cos_theta);
        (
            self.tau_n * o.tau / self.pane_normal.tau,
            self.alpha_n * o.alpha / self.pane_normal.alpha.max(1e-12),
        )
    }

    /// Transmittance and absorptance for isotropic diffuse (sky and ground-reflected) light.
    pub fn diffuse(&self) -> (f64, f64) {
        (
            self.tau_n * self.diffuse.tau / self.pane_normal.tau,
            self.alpha_n * self.diffuse.alpha / self.pane_normal.alpha.max(1e-12),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cos_deg(d: f64) -> f64 {
        d.to_radians().cos()
    }

    #[test]
    fn fresnel_reflectance_as_in_duffie_and_beckman() {
        // D&B Example 5.1.1, n = 1.526: one face reflects ((n − 1)/(n + 1))² = 0.0434 at
        // normal incidence; at 60° θ₂ = 34.6°, r⊥ = sin²(θ₂ − θ₁)/sin²(θ₂ + θ₁) = 0.185 and
        // r∥ = tan²(θ₂ − θ₁)/tan²(θ₂ + θ₁) = 0.0014 (the book rounds to 0.001).
        let clear = Pane { n: 1.526, kl: 0.0 };
        // Non-absorbing pane: τ = ½ Σ (1 − r)/(1 + r) over the polarisations.
        let tau = |r: f64| (1.0 - r) / (1.0 + r);
        let r0 = (0.526f64 / 2.526).powi(2);
        assert!((r0 - 0.0434).abs() < 1e-4);
        assert!((clear.optics(1.0).tau - tau(r0)).abs() < 1e-12);
        let t60 = 0.5 * (tau(0.185_478) + tau(0.001_448));
        assert!((clear.optics(cos_deg(60.0)).tau - t60).abs() < 1e-5);
        assert_eq!(clear.optics(0.0).tau, 0.0);
    }

    /// ESP-r's optical database (ESRU, University of Strathclyde; values from WIS/WINDOW
    /// calculations), n = 1.52, direct transmittance and absorptance at 0, 40, 55, 70, 80°:
    /// clear glass 4 mm "SC_8985_04nb" and clear float 6 mm "SCF8783_06nb".
    const ESPR: [(f64, [f64; 5], [f64; 5]); 2] = [
        (
            0.819,
            [0.819, 0.802, 0.761, 0.621, 0.376],
            [0.106, 0.116, 0.124, 0.129, 0.125],
        ),
        (
            0.779,
            [0.779, 0.759, 0.717, 0.581, 0.348],
            [0.149, 0.163, 0.173, 0.179, 0.169],
        ),
    ];

    #[test]
    fn angular_transmittance_matches_published_glass() {
        let angles = [0.0, 40.0, 55.0, 70.0, 80.0];
        for (tau_n, taus, alphas) in ESPR {
            let pane = Pane::with_normal_transmittance(1.52, tau_n).unwrap();
            for ((&a, &t_want), &a_want) in angles.iter().zip(&taus).zip(&alphas) {
                let o = pane.optics(cos_deg(a));
                assert!(
                    (o.tau - t_want).abs() < 2e-3,
                    "τ({a}°) = {} vs {t_want}",
                    o.tau
                );
                assert!(
                    (o.alpha - a_want).abs() < 3e-3,
                    "α({a}°) = {} vs {a_want}",
                    o.alpha
                );
                assert!((o.tau + o.rho + o.alpha - 1.0).abs() < 1e-12);
            }
        }
    }

    #[test]
    fn configured_glass_keeps_its_normal_values() {
        // cabin's default glass: τ 0.5, α 0.3 at normal incidence.
        let g = AngularGlass::new(&GlazingParams::default(), 0.5, 0.3).unwrap();
        let (t, a) = g.beam(1.0);
        assert!((t - 0.5).abs() < 1e-12 && (a - 0.3).abs() < 1e-12);
        // τ falls monotonically with the angle; τ + α never exceeds 1.
        let mut last = 1.0;
        for d in 0..=90 {
            let (t, a) = g.beam(cos_deg(d as f64));
            assert!(t <= last + 1e-12, "{d}°");
            assert!(t + a <= 1.0 + 1e-12);
            last = t;
        }
        assert_eq!(g.beam(0.0).0, 0.0);
        // The pane with τ 0.5 at n 1.526 has KL ≈ 0.605 (absorbing, tinted glass).
        assert!((g.pane().kl - 0.605).abs() < 2e-3, "{}", g.pane().kl);
        // Out-of-range glass is refused, not extrapolated.
        assert!(AngularGlass::new(&GlazingParams::default(), 0.95, 0.0).is_none());
        assert!(AngularGlass::new(&GlazingParams::default(), 0.5, 0.6).is_none());
    }

    #[test]
    fn diffuse_transmittance_is_the_beam_value_near_sixty_degrees() {
        // D&B §5.4: for isotropic diffuse light a clear cover transmits about what a beam at
        // ≈ 60° does (the non-absorbing n = 1.526 pane: 0.845 hemispherical, 0.842 at 60°).
        let clear = Pane { n: 1.526, kl: 0.0 };
        let d = clear.diffuse();
        assert!((d.tau - clear.optics(0.5).tau).abs() < 5e-3, "{}", d.tau);
        assert!(d.alpha.abs() < 1e-12);
        // The integral of a constant is that constant: check the quadrature on a pane that
        // neither reflects nor absorbs (n = 1, KL = 0).
        let vacuum = Pane { n: 1.0, kl: 0.0 }.diffuse();
        assert!((vacuum.tau - 1.0).abs() < 1e-6);
    }
}
