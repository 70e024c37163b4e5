//! diffsol's BDF, TR-BDF2 and ESDIRK34 on the same model, for the solver comparison of issue
//! 20 (docs/model.md, "diffsol against ROS2"). Behind the `diffsol` feature: never in the
//! default build. `sim.integrator = "diffsol_bdf"` (or `diffsol_tr_bdf2`,
//! `diffsol_esdirk34`) integrates each piece of the cycle with diffsol instead of ROS2.
//!
//! The system handed over is `M ẋ = f(t, x)` on the model's continuous state followed by the
//! flows' quadratures (`ġ = F(t, x)`, mass 1, not error-controlled), so the integrated flows
//! and conservation come out as with ROS2. `f` is the same evaluation ROS2 uses
//! (`evaluate_with`), with the speed linear over the piece; the Jacobian–vector product is a
//! forward difference with the controller's commands held, as ROS2's Jacobian. One solver
//! lives through the run and stops on every piece's end (`set_stop_time`), so its history
//! and Jacobian carry over; only a state changed between pieces (fog condensed on the
//! glass) is handed back in, which restarts it.

use super::balance::Eval;
use super::flows::NF;
use super::memo::HCache;
use super::state::{NX, SCALE, T_SOL};
use super::{Derived, Integrator, Kinematics, ModelParams, State, evaluate_with};
use crate::physics::solar::Solar;
use crate::physics::surface::N_SURF;
use diffsol::{NalgebraLU, NalgebraMat, NalgebraVec, OdeBuilder, OdeSolverMethod, Vector};
use diffsol::{OdeEquationsImplicit, OdeSolverStopReason};
use std::cell::RefCell;
use std::rc::Rc;

/// States diffsol integrates: the model's, then the flows'.
const N: usize = NX + NF;

/// What the right-hand side reads besides the state: the model's parts for this piece.
pub(super) struct Ctx {
    pub p: ModelParams,
    pub d: Derived,
    pub st: State,
    pub memo: Option<(f64, Solar)>,
    pub hc: HCache,
    /// The piece: kinematics at its start and end, its length, s.
    pub k0: Kinematics,
    pub k1: Kinematics,
    pub dt: f64,
    scratch: Eval,
    /// Evaluations of the model so far.
    pub evals: u64,
}

impl Ctx {
    pub fn new(
        p: ModelParams,
        d: Derived,
        st: State,
        memo: Option<(f64, Solar)>,
        hc: HCache,
    ) -> Ctx {
        let k = Kinematics {
            t_s: 0.0,
            speed_mps: 0.0,
            accel_mps2: 0.0,
            a_lat_mps2: 0.0,
            grade: 0.0,
            grade_per_s: 0.0,
            yaw_rad: 0.0,
            parked: false,
        };
        Ctx {
            p,
            d,
            st,
            memo,
            hc,
            k0: k,
            k1: k,
            dt: 0.0,
            scratch: Eval::default(),
            evals: 0,
        }
    }

    /// The kinematics at time `t` inside the piece (clamped to it), as ROS2's.
    fn kin(&self, t: f64) -> Kinematics {
        let s = (t - self.k0.t_s).clamp(0.0, self.dt);
        self.k0.along(&self.k1, self.dt, s)
    }

    fn eval(
        &mut self,
        y: &[f64],
        t: f64,
        frozen: Option<(crate::physics::control::Commands, f64)>,
    ) {
        let x: &[f64; NX] = y[..NX].try_into().expect("N states");
        let k = self.kin(t);
        evaluate_with(
            &self.p,
            &self.d,
            &self.st,
            &self.memo,
            &mut self.hc,
            x,
            &k,
            frozen,
            &mut self.scratch,
        );
        self.evals += 1;
    }

    fn put(&self, out: &mut [f64]) {
        out[..NX].copy_from_slice(&self.scratch.rates);
        out[NX..].copy_from_slice(&self.scratch.out.flows.to_array());
    }

    /// `f(t, y)`.
    fn f(&mut self, y: &[f64], t: f64, out: &mut [f64]) {
        self.eval(y, t, None);
        self.put(out);
    }

    /// `J v` by a forward difference along `v`, the commands held at `y`'s (ROS2 holds them
    /// for its Jacobian too: a switch inside the difference would spike it).
    fn jv(&mut self, y: &[f64], t: f64, v: &[f64], out: &mut [f64]) {
        let mut vmax: f64 = 0.0;
        for i in 0..NX {
            vmax = vmax.max(v[i].abs() / y[i].abs().max(SCALE[i]));
        }
        if vmax == 0.0 {
            out.fill(0.0);
            return;
        }
        let eps = 1e-7 / vmax;
        self.eval(y, t, None);
        let frozen = Some(self.scratch.controls);
        let mut base = [0.0; N];
        self.put(&mut base);
        let mut yp = [0.0; N];
        for i in 0..N {
            yp[i] = y[i] + eps * v[i];
        }
        self.eval(&yp, t, frozen);
        self.put(out);
        for (o, b) in out.iter_mut().zip(&base) {
            *o = (*o - b) / eps;
        }
    }
}

/// A diffsol solver over the run: `advance(y, t_end, restart)` integrates from the solver's
/// time to `t_end`, from `y` if `restart` (else from where it stopped), and leaves the end
/// state in `y`. Returns (steps, rejected, linear-solver setups) so far.
type Advance = Box<dyn FnMut(&mut [f64; N], f64, bool) -> Result<(u64, u64, u64), String>>;

pub(super) struct Stepper {
    pub ctx: Rc<RefCell<Ctx>>,
    advance: Advance,
    /// The state at the end of the last piece as the solver left it (to see whether the
    /// model changed it between pieces).
    last: [f64; N],
    /// diffsol's work so far: steps, rejected steps, linear-solver setups.
    pub stats: (u64, u64, u64),
}

impl Stepper {
    /// A solver of `method` from state `x0` at time `t0`, with the wall capacities `mass`
    /// (all `N` rows), tolerance `tol` (absolute, in units of `state::SCALE`, as ROS2's).
    pub fn new(
        method: Integrator,
        ctx: Ctx,
        x0: &[f64; NX],
        t0: f64,
        mass: [f64; N],
        tol: f64,
    ) -> Result<Stepper, String> {
        let ctx = Rc::new(RefCell::new(ctx));
        let (c1, c2) = (ctx.clone(), ctx.clone());
        let mut y0 = [0.0; N];
        y0[..NX].copy_from_slice(x0);
        let atol: Vec<f64> = (0..N)
            .map(|i| if i < NX { tol * SCALE[i] } else { 1e12 })
            .collect();
        let problem = OdeBuilder::<NalgebraMat<f64>>::new()
            .t0(t0)
            .rtol(1e-12)
            .atol(atol)
            .rhs_implicit(
                move |x: &[f64], _p: &[f64], t: f64, y: &mut [f64]| c1.borrow_mut().f(x, t, y),
                move |x: &[f64], _p: &[f64], t: f64, v: &[f64], y: &mut [f64]| {
                    c2.borrow_mut().jv(x, t, v, y)
                },
            )
            .mass(
                move |v: &[f64], _p: &[f64], _t: f64, beta: f64, y: &mut [f64]| {
                    for i in 0..N {
                        y[i] = mass[i] * v[i] + beta * y[i];
                    }
                },
            )
            .init(
                move |_p: &[f64], _t: f64, y: &mut [f64]| y.copy_from_slice(&y0),
                N,
            )
            .build()
            .map_err(|e| format!("diffsol: {e}"))?;
        // The solver borrows its problem for the run: the problem lives as long as the
        // process (one per model; a comparison tool, not the default build).
        let problem: &'static _ = Box::leak(Box::new(problem));
        let advance = match method {
            Integrator::DiffsolBdf => wrap(problem.bdf::<NalgebraLU<f64>>()),
            Integrator::DiffsolTrBdf2 => wrap(problem.tr_bdf2::<NalgebraLU<f64>>()),
            Integrator::DiffsolEsdirk34 => wrap(problem.esdirk34::<NalgebraLU<f64>>()),
            _ => return Err("diffsol: not a diffsol method".into()),
        }?;
        Ok(Stepper {
            ctx,
            advance,
            last: y0,
            stats: (0, 0, 0),
        })
    }

    /// Integrate the piece set in `ctx` (k0, k1, dt) from `x`: the end state, and the flows
    /// integrated over the piece.
    pub fn piece(&mut self, x: &[f64; NX]) -> Result<([f64; NX], [f64; NF]), String> {
        let t_end = {
            let c = self.ctx.borrow();
            c.k0.t_s + c.dt
        };
        let mut y = self.last;
        let restart = y[..NX] != x[..];
        y[..NX].copy_from_slice(x);
        let g0: [f64; NF] = y[NX..].try_into().expect("NF flows");
        self.stats = (self.advance)(&mut y, t_end, restart)?;
        self.last = y;
        let xe: [f64; NX] = y[..NX].try_into().expect("NX states");
        let mut flows = [0.0; NF];
        for j in 0..NF {
            flows[j] = y[NX + j] - g0[j];
        }
        Ok((xe, flows))
    }
}

fn wrap<Eqn, S>(solver: Result<S, diffsol::DiffsolError>) -> Result<Advance, String>
where
    Eqn: OdeEquationsImplicit<T = f64, V = NalgebraVec<f64>> + 'static,
    S: OdeSolverMethod<'static, Eqn> + 'static,
{
    let mut s = solver.map_err(|e| format!("diffsol: {e}"))?;
    Ok(Box::new(
        move |y: &mut [f64; N], t_end: f64, restart: bool| {
            if restart {
                let ctx = *s.state().y.context();
                *s.state_mut().y = NalgebraVec::from_slice(&y[..], ctx);
            }
            if t_end > s.state().t {
                s.set_stop_time(t_end)
                    .map_err(|e| format!("diffsol: {e}"))?;
                loop {
                    match s.step().map_err(|e| format!("diffsol: {e}"))? {
                        OdeSolverStopReason::TstopReached => break,
                        _ => continue,
                    }
                }
            }
            let v = s.state().y.clone_as_vec();
            y.copy_from_slice(&v);
            let st = s.get_statistics();
            Ok((
                st.number_of_steps as u64,
                st.number_of_error_test_failures as u64,
                st.number_of_linear_solver_setups as u64,
            ))
        },
    ))
}

/// The mass diagonal of all `N` rows: the main states' (`mass_diag`), the solar parts'
/// capacities (from an evaluation's blocks), 1 for the flows.
pub(super) fn full_mass(main: &[f64], blocks: &super::solver::SolarBlocks) -> [f64; N] {
    let mut m = [1.0; N];
    m[..main.len()].copy_from_slice(main);
    for chunk in m[T_SOL..NX].chunks_exact_mut(2 * N_SURF) {
        let (a, b) = chunk.split_at_mut(N_SURF);
        a.copy_from_slice(&blocks.c_in_j_k);
        b.copy_from_slice(&blocks.c_out_j_k);
    }
    m
}

/// The model's handle on its diffsol solver: made at the first piece; a clone of the model
/// starts its own (from its state, at its next piece).
#[derive(Default)]
pub(super) struct Slot(pub Option<Stepper>);

impl Clone for Slot {
    fn clone(&self) -> Slot {
        Slot(None)
    }
}

impl std::fmt::Debug for Slot {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "diffsol::Slot({})",
            if self.0.is_some() { "running" } else { "empty" }
        )
    }
}
