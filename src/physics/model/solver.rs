//! The solver: a stiff-stable, error-controlled Rosenbrock–W method (ROS2 of Verwer, Spee,
//! Blom & Hundsdorfer 1999, SIAM J. Sci. Comput. 20(4)) for the model in the form
//! `M ẋ = f(x)`, where `M` holds the walls' heat capacities (a wall without capacity is
//! quasi-steady: its row is an algebraic balance) and 1 elsewhere.
//!
//! One step of size τ, with `W = M − γ τ J` and γ = 1 + 1/√2:
//! `W k₁ = f(xₙ)`, `W k₂ = f(xₙ + τ k₁) − 2 M k₁`, `xₙ₊₁ = xₙ + τ (3/2 k₁ + 1/2 k₂)`.
//! It is second order for any `J` (a W-method), L-stable with the exact one, and
//! `τ (k₁ + k₂)/2` is the difference to the embedded linearly implicit Euler step: the
//! local error estimate. `J` is the dense finite-difference Jacobian of the states every
//! other state may depend on (`state::N_MAIN`), kept while steps succeed; the walls' solar
//! parts (which nothing depends on) are solved as exact 2 × 2 blocks.
//!
//! The integrated flows are the same method's quadrature of `F(x)` with `∂F/∂x` from the
//! same differences, so that whatever is conserved by each evaluation (energy, water, CO₂:
//! the stores gain what crosses the boundary) is conserved by the step to round-off.

use super::flows::NF;
use super::state::{FILM, N_MAIN, N_SOL, NX, PI_INT, SCALE, T_SOL, W_CABIN};
use crate::physics::surface::N_SURF;
use nalgebra::SMatrix;

/// γ of ROS2 (L-stable).
pub const GAMMA: f64 = 1.0 + std::f64::consts::FRAC_1_SQRT_2;

use super::dense::{self, Mat};

/// How far below dry a glass's film may end a step, kg (a milligram: the test oracle's
/// water residual of 1e-12 kg held only down to this; a microgram took steps of 0.1 ms whose
/// round-off broke it).
const FILM_BELOW_DRY_KG: f64 = 1e-6;

/// The solver's work over a run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct SolverStats {
    /// Steps accepted, and rejected (error above the tolerance: retried smaller).
    pub steps: u64,
    pub rejected: u64,
    /// Jacobians formed (each `N_MAIN` evaluations) and `W` factorised.
    pub jacobians: u64,
    pub factorisations: u64,
}

/// The solar parts' 2 × 2 blocks at one evaluation: per surface, the inner and outer node's
/// capacities and the conductances of their equations (`WallFlux::g_*`), W/K.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SolarBlocks {
    pub c_in_j_k: [f64; N_SURF],
    pub c_out_j_k: [f64; N_SURF],
    pub g_ii: [f64; N_SURF],
    pub g_oo: [f64; N_SURF],
    pub g_w: [f64; N_SURF],
}

impl SolarBlocks {
    /// Solve `(M − c J) k = r` for every solar part (`c = γ τ`), in place.
    #[inline(always)]
    fn solve(&self, c: f64, r: &mut [f64]) {
        for comp in r.chunks_exact_mut(2 * N_SURF) {
            let (r_in, r_out) = comp.split_at_mut(N_SURF);
            for i in 0..N_SURF {
                // J = [[−g_ii, g_w], [g_w, −g_oo]] on (θ_in, θ_out).
                let a = self.c_in_j_k[i] + c * self.g_ii[i];
                let b = -c * self.g_w[i];
                let d = self.c_out_j_k[i] + c * self.g_oo[i];
                let det = a * d - b * b;
                let (x, y) = (r_in[i], r_out[i]);
                r_in[i] = (d * x - b * y) / det;
                r_out[i] = (a * y - b * x) / det;
            }
        }
    }

    /// `M k` for the solar parts, in place.
    #[inline(always)]
    fn mass_times(&self, k: &mut [f64]) {
        for comp in k.chunks_exact_mut(2 * N_SURF) {
            let (k_in, k_out) = comp.split_at_mut(N_SURF);
            for i in 0..N_SURF {
                k_in[i] *= self.c_in_j_k[i];
                k_out[i] *= self.c_out_j_k[i];
            }
        }
    }
}

/// One evaluation as the solver sees it: the right-hand side `f` (M-form: heat for the
/// walls, rates elsewhere), the flows, and the solar blocks.
#[derive(Debug, Clone, Copy)]
pub struct Rhs {
    pub f: [f64; NX],
    pub flows: [f64; NF],
    pub blocks: SolarBlocks,
}

impl Rhs {
    #[inline(always)]
    pub(super) fn of(e: &super::balance::Eval) -> Rhs {
        Rhs {
            f: e.rates,
            flows: e.out.flows.to_array(),
            blocks: e.blocks,
        }
    }
}

/// Where the solver evaluates: at a step's start, at its end (stage 2), or near the start
/// for the Jacobian (the controller's commands held at the start's).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Stage {
    End,
    Jacobian,
}

/// The model's right-hand side as the solver asks for it: at a state, at a stage. A trait
/// rather than a closure so that its method is inlined into the step (and so into the
/// engine's AVX2 variant): a closure called from two places was left a function of its own,
/// compiled for the baseline instruction set, for half of all evaluations.
pub trait Evaluate {
    fn at(&mut self, x: &[f64; NX], stage: Stage) -> Rhs;
}

/// What a step did.
pub struct Step {
    /// The new state's continuous part.
    pub x: [f64; NX],
    /// The flows integrated over the step.
    pub flows: [f64; NF],
}

/// The solver's memory between steps: the Jacobian and the factorised `W`, the next step's
/// size, and its work so far.
#[derive(Debug, Clone)]
pub struct Ros2 {
    /// Tolerance on the local error per step, in units of `state::SCALE` (1 K, 1 kJ/kg …).
    pub tol: f64,
    jac: Box<Mat>,
    jac_flows: Box<SMatrix<f64, NF, N_MAIN>>,
    /// Whether `jac` is current, and the simulated time since it was formed, s.
    jac_ok: bool,
    jac_age_s: f64,
    /// `W⁻¹` for a step `lu_tau` (None: none formed since the Jacobian). The inverse, not the
    /// LU factors: `W` is formed again only when the Jacobian changes or the step leaves
    /// ½…2 × `lu_tau` (39 times in hot UDDS's 1,477 steps), and each of a step's two solves
    /// is then one product of 729 multiply-adds instead of the triangular sweeps through
    /// nalgebra's permuted LU (4,000 instructions each: a fifth of a run); both by
    /// `dense.rs`. NaN entries when `W` is singular: the stage is then not finite and the
    /// step is retried shorter.
    lu: Option<Box<Mat>>,
    lu_tau: f64,
    /// The step the error estimate suggests next, s.
    pub tau_next: f64,
    /// Whether the last attempt was rejected.
    rejected_last: bool,
    pub stats: SolverStats,
}

/// A Jacobian older than this is formed again (the convection and long-wave coefficients
/// move with speed and temperature), simulated s. A W-method is second order with any `J`;
/// a stale one costs only step size, and two rejections in a row or a weather boundary
/// form it again anyway (a live setting keeps it). Measured on hot UDDS: 300 s against 30 s changes the final
/// cabin air by 1 mK for 5 Jacobians instead of 45 (each 27 evaluations).
const JAC_MAX_AGE_S: f64 = 300.0;
/// The shortest step: below it a step is taken whatever its error (at a discontinuity of
/// the right-hand side: a switch of the compressor, a bound of the controller), s.
pub const TAU_MIN_S: f64 = 1e-4;

impl Ros2 {
    pub fn new(tol: f64) -> Ros2 {
        Ros2 {
            tol,
            jac: Box::new(Mat::zeros()),
            jac_flows: Box::new(SMatrix::zeros()),
            jac_ok: false,
            jac_age_s: 0.0,
            lu: None,
            lu_tau: f64::NAN,
            tau_next: f64::INFINITY,
            rejected_last: false,
            stats: SolverStats::default(),
        }
    }

    /// The model changed (a weather boundary): form the Jacobian again before the next
    /// step. (A live setting keeps it: `Model::change_params`.)
    pub fn invalidate(&mut self) {
        self.jac_ok = false;
    }

    /// Take one step of at most `tau` from `x` (its evaluation `r1`, with mass diagonal `m`),
    /// evaluating with `eval` (the state, and whether at the step's end). Returns the step
    /// and the size taken, or `None` with the size to retry.
    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
    pub fn try_step(
        &mut self,
        x: &[f64; NX],
        m: &[f64; N_MAIN],
        r1: &Rhs,
        tau: f64,
        eval: &mut impl Evaluate,
    ) -> Result<Step, f64> {
        if !self.jac_ok || self.jac_age_s > JAC_MAX_AGE_S {
            self.jacobian(x, r1, eval);
        }
        // `W` of a step within a factor of two of this one is kept: it is `M − γτJ̃` with
        // `J̃ = (τ_W/τ) J`, and ROS2 is second order for any `J̃` (a W-method); every part of
        // the step (the solar blocks, the flows) uses the same `γτ_W`, so conservation is
        // unchanged, and its damping of the stiffest modes stays strong (|R(∞)| ≤ 0.66 for
        // τ_W/τ in ½…2, 0 at 1).
        let keep = self.lu.is_some() && tau <= 2.0 * self.lu_tau && tau >= 0.5 * self.lu_tau;
        if !keep {
            let mut w = -(GAMMA * tau) * *self.jac;
            for (i, mi) in m.iter().enumerate() {
                w[(i, i)] += mi;
            }
            let inv = dense::invert(&w).unwrap_or(Mat::from_element(f64::NAN));
            self.lu = Some(Box::new(inv));
            self.lu_tau = tau;
            self.stats.factorisations += 1;
        }
        let lu = self.lu.as_ref().expect("factorised above");
        let c = GAMMA * self.lu_tau;
        // Stage 1.
        let k1 = solved(lu, &r1.blocks, c, &r1.f);
        // Stage 2 at the Euler prediction of the end.
        let x2: [f64; NX] = std::array::from_fn(|i| x[i] + tau * k1[i]);
        let r2 = eval.at(&x2, Stage::End);
        let mut mk1 = k1;
        for (v, mi) in mk1[..N_MAIN].iter_mut().zip(m) {
            *v *= mi;
        }
        r1.blocks.mass_times(&mut mk1[T_SOL..]);
        let rhs2: [f64; NX] = std::array::from_fn(|i| r2.f[i] - 2.0 * mk1[i]);
        let k2 = solved(lu, &r1.blocks, c, &rhs2);
        // The error against the embedded Euler step, in tolerance units.
        let mut err: f64 = 0.0;
        for i in 0..NX {
            let e = 0.5 * tau * (k1[i] + k2[i]);
            err = err.max(e.abs() / SCALE[i]);
        }
        // A stage that left the model's domain (the Euler prediction of a too-long step):
        // retried shorter, never taken.
        if !k1.iter().chain(&k2).all(|v| v.is_finite()) {
            err = f64::INFINITY;
        }
        let err = err / self.tol;
        // The next step from the error (order 2: the square root), bounded.
        let fac = if err > 0.0 {
            (0.9 / err.sqrt()).clamp(0.2, 4.0)
        } else {
            4.0
        };
        // Air drier than dry is no answer whatever the estimate: with fresh air at RH 0
        // drying the cabin toward W = 0 a W-step can pass zero by less than the tolerance
        // (a fuzz found −1e-9 kg/kg ending a run); a shorter step does not.
        let w_new = x[W_CABIN] + tau * (1.5 * k1[W_CABIN] + 0.5 * k2[W_CABIN]);
        // Nor less water on a glass than none: the W-step's coupling to the other states
        // could take a dry film to −50 mg (within the 1 g a tolerance unit allows), where
        // nothing evaporates and it stayed (userpass5 #6: −0.07 g at 40 °C, RH 1).
        let film_dry =
            (FILM..PI_INT).any(|i| x[i] + tau * (1.5 * k1[i] + 0.5 * k2[i]) < -FILM_BELOW_DRY_KG);
        let dries_past = w_new < 0.0 || film_dry;
        let too_large = err.is_nan() || err > 1.0 || dries_past;
        if too_large && tau > TAU_MIN_S {
            self.stats.rejected += 1;
            // Twice in a row, a stale Jacobian may be why: form it again (once is usually
            // the forcing of the cycle, which a smaller step resolves).
            if self.rejected_last && self.jac_age_s > 0.0 {
                self.jac_ok = false;
            }
            self.rejected_last = true;
            let retry = if dries_past {
                0.5 * tau
            } else if err.is_finite() {
                tau * fac
            } else {
                0.25 * tau
            };
            return Err(retry.max(TAU_MIN_S));
        }
        self.stats.steps += 1;
        self.rejected_last = false;
        self.jac_age_s += tau;
        // Never below the shortest step, which is taken whatever its error: a step cut
        // short to land on a piece's end (an importer's step of 5e-324 s) suggested one
        // as short, and the next piece, split into steps near it, divided by infinity
        // into steps of 0 s (userpass14 #1: a hang).
        self.tau_next = (tau * fac).max(TAU_MIN_S);
        if too_large {
            // Taken at the shortest step whatever its error. A wall without heat capacity
            // (an algebraic row) whose error does not shrink with the step is a Newton
            // iteration on its balance with the stale Jacobian, which can cycle for ever:
            // form it again (and, above, the next step is not let fall below the shortest:
            // each such step took it ×0.2 down to 1e-164 s, where `W` underflowed to NaN).
            self.jac_ok = false;
        }
        let mut out = *x;
        for i in 0..NX {
            out[i] += tau * (1.5 * k1[i] + 0.5 * k2[i]);
        }
        // The flows: F's stages with the same W, `k_F = F + γτ J_F k` (no solve). Their
        // weights 3/2, 1/2 with `k_F2 = F₂ − 2 k_F1 + γτ J_F k₂` sum to
        // `τ/2 (F₁ + F₂ + γτ J_F (k₁ + k₂))`: one product with `J_F`, not two.
        let ks: [f64; N_MAIN] = std::array::from_fn(|i| k1[i] + k2[i]);
        let d = dense::mul(&self.jac_flows, &ks);
        let mut flows = [0.0; NF];
        for j in 0..NF {
            flows[j] = 0.5 * tau * (r1.flows[j] + r2.flows[j] + c * d[j]);
        }
        Ok(Step { x: out, flows })
    }

    /// The Jacobian of `f` and of the flows over the main states by forward differences
    /// from `r1` at `x`.
    #[inline(always)]
    fn jacobian(&mut self, x: &[f64; NX], r1: &Rhs, eval: &mut impl Evaluate) {
        for j in 0..N_MAIN {
            let delta = 1e-7 * x[j].abs().max(SCALE[j]);
            let mut xp = *x;
            xp[j] += delta;
            let delta = xp[j] - x[j];
            let rp = eval.at(&xp, Stage::Jacobian);
            for i in 0..N_MAIN {
                self.jac[(i, j)] = (rp.f[i] - r1.f[i]) / delta;
            }
            for i in 0..NF {
                self.jac_flows[(i, j)] = (rp.flows[i] - r1.flows[i]) / delta;
            }
        }
        self.jac_ok = true;
        self.jac_age_s = 0.0;
        self.lu = None;
        self.stats.jacobians += 1;
    }
}

/// The rates `M⁻¹ f` (explicit methods need them; a wall without capacity has none).
#[inline(always)]
fn rates(f: &[f64; NX], m: &[f64; N_MAIN], b: &SolarBlocks) -> [f64; NX] {
    let mut r = *f;
    for (v, mi) in r[..N_MAIN].iter_mut().zip(m) {
        *v /= mi;
    }
    for comp in r[T_SOL..].chunks_exact_mut(2 * N_SURF) {
        let (r_in, r_out) = comp.split_at_mut(N_SURF);
        for i in 0..N_SURF {
            r_in[i] /= b.c_in_j_k[i];
            r_out[i] /= b.c_out_j_k[i];
        }
    }
    r
}

/// One step of the classical explicit Runge–Kutta 4 (the oracle of `Integrator::Rk4`): the
/// four evaluations weighted 1/6, 1/3, 1/3, 1/6, the flows with the same weights (each
/// evaluation conserves, so the step does). `km`, `kb`: the kinematics at the middle and
/// the end.
pub fn rk4<K>(
    x: &[f64; NX],
    m: &[f64; N_MAIN],
    r1: &Rhs,
    tau: f64,
    km: &K,
    kb: &K,
    eval: &mut impl FnMut(&[f64; NX], &K) -> Rhs,
) -> Step {
    let at = |x: &[f64; NX], r: &[f64; NX], h: f64| {
        let mut y = *x;
        for (a, b) in y.iter_mut().zip(r) {
            *a += h * b;
        }
        y
    };
    let d1 = rates(&r1.f, m, &r1.blocks);
    let r2 = eval(&at(x, &d1, 0.5 * tau), km);
    let d2 = rates(&r2.f, m, &r2.blocks);
    let r3 = eval(&at(x, &d2, 0.5 * tau), km);
    let d3 = rates(&r3.f, m, &r3.blocks);
    let r4 = eval(&at(x, &d3, tau), kb);
    let d4 = rates(&r4.f, m, &r4.blocks);
    let w = tau / 6.0;
    let mut out = *x;
    for i in 0..NX {
        out[i] += w * (d1[i] + 2.0 * d2[i] + 2.0 * d3[i] + d4[i]);
    }
    let flows: [f64; NF] = std::array::from_fn(|j| {
        w * (r1.flows[j] + 2.0 * r2.flows[j] + 2.0 * r3.flows[j] + r4.flows[j])
    });
    Step { x: out, flows }
}

/// `k` with `W k = r`: the main block by `W⁻¹`, the solar parts by their 2 × 2 blocks.
#[inline(always)]
fn solved(w_inv: &Mat, blocks: &SolarBlocks, c: f64, r: &[f64; NX]) -> [f64; NX] {
    let main: &[f64; N_MAIN] = r[..N_MAIN].try_into().expect("N_MAIN ≤ NX");
    let v = dense::mul(w_inv, main);
    let mut k = [0.0; NX];
    k[..N_MAIN].copy_from_slice(&v);
    k[T_SOL..].copy_from_slice(&r[T_SOL..]);
    blocks.solve(c, &mut k[T_SOL..]);
    k
}

const _: () = assert!(T_SOL + N_SOL == NX && T_SOL == N_MAIN);
