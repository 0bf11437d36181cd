//! `fmi2GetDirectionalDerivative` for every model on the runtime: `dv_unknown = J·dv_known`
//! with `J = ∂(unknowns)/∂(knowns)` at the instance's current point.
//!
//! Which variables may be asked (FMI 2.0, sections 2.1.9 and 4.2.1), checked whole before
//! anything is computed:
//!
//! - outside initialization, the unknowns are calculated Reals — outputs (a state that is an
//!   output too), state derivatives, locals and calculated parameters, not the other states —
//!   and the knowns are the continuous states and the Real inputs;
//! - in initialization mode, the unknowns are the initial unknowns (calculated Reals and the
//!   states with a calculated initial value) and the knowns are the Real inputs and the Reals
//!   with `initial="exact"` (parameters, exact start values of states): the derivative then
//!   goes through the model's initial state (a static equilibrium, say).
//!
//! How the answer is computed, in order of preference (said under `logSolver`):
//!
//! 1. outside initialization, the model's own forward-mode derivative,
//!    [`Model::directional_derivative`] (exact);
//! 2. when every unknown is a state derivative and every known a state, `∂ẋ/∂x` from
//!    [`Model::jacobian`], or from the model's [`LinearForm`] (`A` plus the harmonic's
//!    `g·k·cos(k·x_p)` in the column of its phase state) — exact too;
//! 3. otherwise numerical differentiation along the seed direction: the central difference
//!    `(F(s) − F(−s))/(2s)` of `F(s) = unknowns(point + s·seed)`, extrapolated to `s → 0` by
//!    Ridders' method (C. J. F. Ridders, "Accurate computation of F′(x) and F′(x)F″(x)",
//!    Advances in Engineering Software 4 (1982) 75–76): a Neville tableau of central differences
//!    at steps shrinking by 1.4, each entry cancelling one more even power of `s`, the answer
//!    the entry whose neighbours agree best. The first step moves each known by 1 % of its
//!    scale, `max(|value|, nominal)`. The model is evaluated only where its check accepts the
//!    moved values: near the edge of its valid range the first step shrinks, and where one
//!    side is outside whatever the step (a parameter at its minimum of 0), the tableau is built
//!    of one-sided differences towards the other side (each entry then cancelling one more
//!    power of `s`).

use crate::logging::Category;
use crate::model::{LinearForm, Model};
use crate::slave::{FmiResult, Kind, Slave};
use crate::state_machine::{Call, State};
use crate::variables::{Causality, Initial, Store, Type, Variable, Variability};

/// Step reduction between rows of Ridders' tableau.
const RIDDERS_SHRINK: f64 = 1.4;
/// Rows of the tableau (so the last step is `1.4⁻⁹ ≈ 1/21` of the first).
const RIDDERS_ROWS: usize = 10;
/// A row whose diagonal moved by more than this multiple of the best error ends the search.
const RIDDERS_SAFE: f64 = 2.0;
/// The first step, as a fraction of each known's scale.
const FIRST_STEP: f64 = 0.01;

/// How often the first difference step is divided by 10 when the model cannot be evaluated
/// at it.
const MAX_FIRST_STEP_SHRINKS: usize = 12;

/// The difference scheme of the numerical derivative: central, or one-sided towards the sign
/// given (at the edge of the model's valid range).
#[derive(Debug, Clone, Copy, PartialEq)]
enum Scheme {
    Central,
    OneSided(f64),
}

/// A seed direction: the change of the state and of the store's Reals, and whether it is
/// taken through the initial state.
struct Seed<'a> {
    dx: &'a [f64],
    d_reals: &'a [f64],
    initializing: bool,
}

/// How an answer was obtained, for the solver log.
enum Method {
    Model,
    Jacobian,
    LinearForm,
    Numerical { error: f64 },
}

fn nominal(v: &Variable) -> f64 {
    match v.ty {
        Type::Real { nominal: Some(n), .. } => n.abs(),
        _ => 1.0,
    }
}

impl<M: Model> Slave<M> {
    /// `fmi2GetDirectionalDerivative`: writes `dv_unknown = ∂(unknowns)/∂(knowns) · dv_known`.
    /// The rules and the methods are in the module documentation; a rejected call writes
    /// nothing.
    pub fn get_directional_derivative(&mut self, unknowns: &[u32], knowns: &[u32], dv_known: &[f64], dv_unknown: &mut [f64]) -> FmiResult {
        let call = Call::GetDirectionalDerivative;
        self.check_state(call)?;
        if unknowns.len() != dv_unknown.len() || knowns.len() != dv_known.len() {
            return Err(self.error(call, format!(
                "{} unknowns with {} results, {} knowns with {} seeds: the lengths must agree",
                unknowns.len(), dv_unknown.len(), knowns.len(), dv_known.len())));
        }
        let initializing = self.state == State::InitializationMode;
        let info = self.model.info();
        for &vr in unknowns {
            let Some(v) = self.index.variable(Kind::Real, vr) else {
                return Err(self.error(call, format!("unknown: no Real variable has value reference {vr}")));
            };
            if let Err(why) = unknown_role(v, info.states.contains(&vr), initializing) {
                return Err(self.error(call, format!("unknown \"{}\" (value reference {vr}) {why}", v.name)));
            }
        }
        for (&vr, &seed) in knowns.iter().zip(dv_known) {
            let Some(v) = self.index.variable(Kind::Real, vr) else {
                return Err(self.error(call, format!("known: no Real variable has value reference {vr}")));
            };
            if let Err(why) = known_role(v, info.states.contains(&vr), initializing) {
                return Err(self.error(call, format!("known \"{}\" (value reference {vr}) {why}", v.name)));
            }
            if !seed.is_finite() {
                return Err(self.error(call, format!("seed {seed} for known \"{}\" is not a finite number", v.name)));
            }
        }
        self.refresh(call)?;
        // The seed as a change of the state and of the store's Reals.
        let mut dx = vec![0.0; self.x.len()];
        let mut d_reals = vec![0.0; self.store.reals.len()];
        for (&vr, &seed) in knowns.iter().zip(dv_known) {
            match info.states.iter().position(|&s| s == vr).filter(|_| !initializing) {
                Some(i) => dx[i] += seed,
                None => d_reals[vr as usize] += seed,
            }
        }
        let mut result = vec![0.0; unknowns.len()];
        let seed = Seed { dx: &dx, d_reals: &d_reals, initializing };
        let method = if initializing {
            self.numerical(unknowns, &seed, &mut result)
        } else {
            self.exact(unknowns, knowns, &dx, &d_reals, &mut result).unwrap_or_else(|| self.numerical(unknowns, &seed, &mut result))
        };
        if let Some(i) = result.iter().position(|r| !r.is_finite()) {
            let name = self.index.variable(Kind::Real, unknowns[i]).map_or("?", |v| v.name);
            return Err(self.error(call, format!(
                "the derivative of \"{name}\" is not a finite number at the current point (the model could not be evaluated near it)")));
        }
        dv_unknown.copy_from_slice(&result);
        self.debug(Category::Solver, || {
            let how = match method {
                Method::Model => "the model's exact forward-mode derivative".to_owned(),
                Method::Jacobian => "the model's Jacobian".to_owned(),
                Method::LinearForm => "the model's linear form".to_owned(),
                Method::Numerical { error } => format!(
                    "numerical differentiation (central differences with Ridders' extrapolation{}), estimated error {error:.1e}",
                    if initializing { ", through the initial state" } else { "" }),
            };
            format!("fmi2GetDirectionalDerivative: {} unknowns by {} knowns from {how}", unknowns.len(), knowns.len())
        });
        Ok(())
    }

    /// The exact methods 1 and 2 of the module documentation, when one applies.
    fn exact(&self, unknowns: &[u32], knowns: &[u32], dx: &[f64], d_reals: &[f64], result: &mut [f64]) -> Option<Method> {
        let info = self.model.info();
        let mut d_out = vec![0.0; self.store.reals.len()];
        if self.model.directional_derivative(&self.store, self.time, &self.x, dx, d_reals, &mut d_out) {
            for (r, &vr) in result.iter_mut().zip(unknowns) {
                *r = d_out[vr as usize];
            }
            return Some(Method::Model);
        }
        // ∂ẋ/∂x: every unknown a derivative, every known a state.
        let n = self.x.len();
        let state_of = |vr: u32| info.states.iter().position(|&s| s == vr);
        let rows: Option<Vec<usize>> = unknowns
            .iter()
            .map(|&vr| match self.index.variable(Kind::Real, vr)?.ty {
                Type::Real { derivative_of: Some(s), .. } => state_of(s),
                _ => None,
            })
            .collect();
        let rows = rows?;
        if n == 0 || !knowns.iter().all(|&vr| state_of(vr).is_some()) {
            return None;
        }
        let mut jac = nalgebra::DMatrix::zeros(n, n);
        let method = if self.model.jacobian(&self.store, self.time, &self.x, &mut jac) {
            Method::Jacobian
        } else {
            let mut form = LinearForm::zeros(n);
            if !self.model.linear_form(&self.store, &mut form) {
                return None;
            }
            jac = form.a;
            if let Some(h) = &form.harmonic {
                let slope = h.phase_factor * h.phase(&self.x).cos();
                for i in 0..n {
                    jac[(i, h.phase_state)] += h.g[i] * slope;
                }
            }
            Method::LinearForm
        };
        let dx = nalgebra::DVector::from_column_slice(dx);
        let d = jac * dx;
        for (r, &i) in result.iter_mut().zip(&rows) {
            *r = d[i];
        }
        Some(method)
    }

    /// The unknowns at `point + s·seed`: from the current state outside initialization, through
    /// the model's initial state in it.
    fn evaluate_at(&self, s: f64, seed: &Seed, unknowns: &[u32], scratch: &mut Store, out: &mut [f64]) -> bool {
        let (dx, d_reals, initializing) = (seed.dx, seed.d_reals, seed.initializing);
        for ((value, &base), &d) in scratch.reals.iter_mut().zip(&self.store.reals).zip(d_reals) {
            *value = base + s * d;
        }
        // A perturbed parameter or input may leave the model's valid range (a mass matrix that
        // is no longer positive definite, say): the model is only evaluated where its check
        // accepts the values.
        if self.model.check(scratch).is_err() {
            return false;
        }
        let mut x: Vec<f64> = self.x.iter().zip(dx).map(|(&x, &d)| x + s * d).collect();
        let time = if initializing {
            if self.model.initial_state(scratch, &mut x).is_err() {
                return false;
            }
            self.start_time
        } else {
            self.time
        };
        self.model.calculate_values(scratch, time, &x);
        for (i, &vr) in self.model.info().states.iter().enumerate() {
            scratch.reals[vr as usize] = x[i];
        }
        for (o, &vr) in out.iter_mut().zip(unknowns) {
            *o = scratch.reals[vr as usize];
        }
        out.iter().all(|o| o.is_finite())
    }

    /// Method 3: Ridders' extrapolation of central differences, per unknown.
    fn numerical(&self, unknowns: &[u32], seed: &Seed, result: &mut [f64]) -> Method {
        let (dx, d_reals) = (seed.dx, seed.d_reals);
        let info = self.model.info();
        // The first step: each known moves by FIRST_STEP of its scale.
        let mut reach = 0.0f64;
        for (i, &vr) in info.states.iter().enumerate() {
            if dx.get(i).is_some_and(|&d| d != 0.0) {
                let v = self.index.variable(Kind::Real, vr).expect("states are Real variables");
                reach = reach.max(dx[i].abs() / self.x[i].abs().max(nominal(v)));
            }
        }
        for (vr, &d) in d_reals.iter().enumerate() {
            if d != 0.0 {
                let scale = self.index.variable(Kind::Real, vr as u32).map_or(1.0, nominal).max(self.store.reals[vr].abs());
                reach = reach.max(d.abs() / scale);
            }
        }
        result.fill(0.0);
        if reach == 0.0 {
            return Method::Numerical { error: 0.0 };
        }
        let m = unknowns.len();
        let mut scratch = self.store.clone();
        let (mut plus, mut minus, mut here) = (vec![0.0; m], vec![0.0; m], vec![0.0; m]);
        // Central differences where the model can be evaluated on both sides of the point;
        // at the edge of its valid range (a parameter at its minimum of 0, say) one-sided
        // differences towards the side it accepts, whose error is of first order in the step.
        let scheme;
        let mut difference = |scheme: Scheme, s: f64, out: &mut Vec<f64>| -> bool {
            let ok = match scheme {
                Scheme::Central => {
                    self.evaluate_at(s, seed, unknowns, &mut scratch, &mut plus)
                        && self.evaluate_at(-s, seed, unknowns, &mut scratch, &mut minus)
                }
                Scheme::OneSided(sign) => {
                    self.evaluate_at(0.0, seed, unknowns, &mut scratch, &mut minus)
                        && self.evaluate_at(sign * s, seed, unknowns, &mut scratch, &mut here)
                }
            };
            for k in 0..m {
                out[k] = match (ok, scheme) {
                    (false, _) => f64::NAN,
                    (true, Scheme::Central) => (plus[k] - minus[k]) / (2.0 * s),
                    (true, Scheme::OneSided(sign)) => (here[k] - minus[k]) / (sign * s),
                };
            }
            ok
        };
        // tableau[j][k]: the j-times extrapolated estimate of the latest row, for unknown k.
        let mut step = FIRST_STEP / reach;
        let mut previous: Vec<Vec<f64>> = vec![vec![0.0; m]];
        // Near the edge of the valid range the first step may leave it: shrink it until it can
        // be evaluated, on both sides or on one, or give up (the caller reports a non-finite
        // derivative).
        let mut shrunk = 0;
        loop {
            let found = [Scheme::Central, Scheme::OneSided(1.0), Scheme::OneSided(-1.0)]
                .into_iter()
                .find(|&candidate| difference(candidate, step, &mut previous[0]));
            if let Some(found) = found {
                scheme = found;
                break;
            }
            shrunk += 1;
            if shrunk == MAX_FIRST_STEP_SHRINKS {
                result.fill(f64::NAN);
                return Method::Numerical { error: f64::INFINITY };
            }
            step /= 10.0;
        }
        let order = if scheme == Scheme::Central { 2 } else { 1 };
        let mut error = vec![f64::INFINITY; m];
        let mut done = vec![false; m];
        result.copy_from_slice(&previous[0]);
        for row in 1..RIDDERS_ROWS {
            step /= RIDDERS_SHRINK;
            let mut current = vec![vec![0.0; m]; row + 1];
            if !difference(scheme, step, &mut current[0]) {
                break;
            }
            let mut factor = RIDDERS_SHRINK.powi(order);
            for j in 1..=row {
                for k in 0..m {
                    current[j][k] = (current[j - 1][k] * factor - previous[j - 1][k]) / (factor - 1.0);
                }
                factor *= RIDDERS_SHRINK.powi(order);
                for k in 0..m {
                    if done[k] {
                        continue;
                    }
                    let e = (current[j][k] - current[j - 1][k]).abs().max((current[j][k] - previous[j - 1][k]).abs());
                    if e <= error[k] {
                        error[k] = e;
                        result[k] = current[j][k];
                    }
                }
            }
            for k in 0..m {
                if !done[k] && (current[row][k] - previous[row - 1][k]).abs() >= RIDDERS_SAFE * error[k] {
                    done[k] = true;
                }
            }
            previous = current;
            if done.iter().all(|&d| d) {
                break;
            }
        }
        Method::Numerical { error: error.iter().copied().fold(0.0, f64::max) }
    }
}

/// Whether `v` may be an unknown: a calculated Real (not a state outside initialization, not
/// a state with an exact start value in it).
fn unknown_role(v: &Variable, is_state: bool, initializing: bool) -> Result<(), &'static str> {
    match v.causality {
        Causality::Input => Err("is an input: only calculated variables are unknowns"),
        Causality::Parameter => Err("is a parameter: only calculated variables are unknowns"),
        Causality::Independent => Err("is the independent variable"),
        // A state that is an output is an unknown like any output (its derivative is the seed).
        _ if is_state && !initializing && v.causality != Causality::Output => {
            Err("is a continuous state, a known of the derivative, not an unknown")
        }
        _ if is_state && initializing && v.initial == Some(Initial::Exact) => Err("is a state with an exact start value, a known during initialization"),
        _ if v.variability == Variability::Constant => Err("is a constant"),
        _ => Ok(()),
    }
}

/// Whether `v` may be a known: a state or an input, and during initialization an input or a
/// Real with `initial="exact"` that the host may set.
fn known_role(v: &Variable, is_state: bool, initializing: bool) -> Result<(), &'static str> {
    if v.causality == Causality::Input {
        return Ok(());
    }
    if initializing {
        if v.initial == Some(Initial::Exact) && v.settable_during_initialization() {
            Ok(())
        } else {
            Err("is not a known during initialization: knowns are inputs and variables with initial=\"exact\"")
        }
    } else if is_state {
        Ok(())
    } else if v.causality == Causality::Output {
        Err("is an output: knowns are continuous states and inputs")
    } else if v.causality == Causality::Parameter {
        Err("is a parameter: parameters are knowns only in initialization mode")
    } else {
        Err("is neither a continuous state nor an input")
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::Harmonic;
    use crate::variables::{DefaultExperiment, ModelInfo};
    use std::sync::{Arc, Mutex};

    /// `ẋ0 = −2·x0 + 3·sin(2·x1) + u²`, `ẋ1 = 5`, `y = x0·u + exp(x1)`, starting at
    /// `x = (p/2, 0.3)`: linear in the state but for a harmonic of `x1`, which it declares as a
    /// linear form when `linear` (and otherwise not, so the runtime differentiates numerically).
    struct Test {
        linear: bool,
    }

    const VARIABLES: [Variable; 7] = [
        Variable::real("x0", 0, Causality::Local, Variability::Continuous, "", "").with_initial(Initial::Calculated),
        Variable::real("x1", 1, Causality::Local, Variability::Continuous, "", "").with_initial(Initial::Calculated),
        Variable::real("der(x0)", 2, Causality::Local, Variability::Continuous, "", "").with_initial(Initial::Calculated).derivative_of(0),
        Variable::real("der(x1)", 3, Causality::Local, Variability::Continuous, "", "").with_initial(Initial::Calculated).derivative_of(1),
        Variable::real("u", 4, Causality::Input, Variability::Continuous, "", "").with_start(1.5),
        Variable::real("p", 5, Causality::Parameter, Variability::Fixed, "", "").with_initial(Initial::Exact).with_start(2.0),
        Variable::real("y", 6, Causality::Output, Variability::Continuous, "", "").with_initial(Initial::Calculated),
    ];

    static INFO: ModelInfo = ModelInfo {
        model_name: "Test",
        model_identifier: "Test",
        guid: "{test}",
        description: "",
        author: "",
        version: "",
        variables: &VARIABLES,
        units: &[],
        default_experiment: DefaultExperiment { start_time: 0.0, stop_time: 1.0, tolerance: 1e-8, step_size: 0.1 },
        states: &[0, 1],
        dependencies: &[],
        event_indicators: 0,
        internal_slots: (0, 0, 0),
    };

    impl Model for Test {
        fn instantiate(_: Option<&std::path::Path>) -> Result<Self, String> {
            Ok(Test { linear: false })
        }
        fn info(&self) -> &'static ModelInfo {
            &INFO
        }
        fn check(&self, _: &Store) -> Result<(), String> {
            Ok(())
        }
        fn initial_state(&self, s: &Store, x: &mut [f64]) -> Result<(), String> {
            x[0] = s.reals[5] / 2.0;
            x[1] = 0.3;
            Ok(())
        }
        fn derivatives(&self, s: &Store, _t: f64, x: &[f64], dx: &mut [f64]) {
            let u = s.reals[4];
            dx[0] = -2.0 * x[0] + 3.0 * (2.0 * x[1]).sin() + u * u;
            dx[1] = 5.0;
        }
        fn calculate_values(&self, s: &mut Store, t: f64, x: &[f64]) {
            let mut dx = [0.0; 2];
            self.derivatives(s, t, x, &mut dx);
            s.reals[..2].copy_from_slice(x);
            s.reals[2..4].copy_from_slice(&dx);
            s.reals[6] = x[0] * s.reals[4] + x[1].exp();
        }
        fn linear_form(&self, s: &Store, form: &mut LinearForm) -> bool {
            if !self.linear {
                return false;
            }
            form.a[(0, 0)] = -2.0;
            form.b[0] = s.reals[4] * s.reals[4];
            form.b[1] = 5.0;
            form.harmonic = Some(Harmonic { g: nalgebra::DVector::from_vec(vec![3.0, 0.0]), frequency: 10.0, phase_state: 1, phase_factor: 2.0 });
            true
        }
    }

    fn slave(linear: bool, initialize: bool) -> (Slave<Test>, Arc<Mutex<Vec<String>>>) {
        let log = Arc::new(Mutex::new(Vec::new()));
        let sink = log.clone();
        let mut s = Slave::with_model(Test { linear }, "t", Some(Box::new(move |_, _, m: &str| sink.lock().unwrap().push(m.to_owned()))), true);
        s.set_debug_logging(true, &["logSolver"]).unwrap();
        s.setup_experiment(None, 0.0, None).unwrap();
        s.enter_initialization_mode().unwrap();
        if initialize {
            s.exit_initialization_mode().unwrap();
        }
        log.lock().unwrap().clear();
        (s, log)
    }

    fn derivative(s: &mut Slave<Test>, unknowns: &[u32], known: u32) -> Vec<f64> {
        let mut out = vec![0.0; unknowns.len()];
        s.get_directional_derivative(unknowns, &[known], &[1.0], &mut out).unwrap();
        out
    }

    #[track_caller]
    fn close(got: &[f64], want: &[f64], tolerance: f64) {
        for (g, w) in got.iter().zip(want) {
            assert!((g - w).abs() <= tolerance * w.abs().max(1.0), "got {got:?}, want {want:?}");
        }
    }

    #[test]
    fn numerical_derivatives_match_the_analytic_ones() {
        let (mut s, log) = slave(false, true);
        let (x0, x1, u): (f64, f64, f64) = (1.0, 0.3, 1.5);
        close(&derivative(&mut s, &[6, 2, 3], 0), &[u, -2.0, 0.0], 1e-10);
        close(&derivative(&mut s, &[6, 2, 3], 1), &[x1.exp(), 6.0 * (2.0 * x1).cos(), 0.0], 1e-10);
        close(&derivative(&mut s, &[6, 2], 4), &[x0, 2.0 * u], 1e-10);
        assert!(log.lock().unwrap().iter().all(|m| m.contains("numerical differentiation")), "{:?}", log.lock().unwrap());
        // A combined seed is the linear combination.
        let mut out = [0.0];
        s.get_directional_derivative(&[6], &[0, 4], &[2.0, -1.0], &mut out).unwrap();
        close(&out, &[2.0 * u - x0], 1e-10);
    }

    #[test]
    fn the_linear_form_gives_the_state_jacobian_with_its_harmonic() {
        let (mut s, log) = slave(true, true);
        let x1: f64 = 0.3;
        close(&derivative(&mut s, &[2, 3], 1), &[6.0 * (2.0 * x1).cos(), 0.0], 1e-15);
        assert!(log.lock().unwrap()[0].contains("linear form"), "{:?}", log.lock().unwrap());
        // An output is not a derivative: numerical differentiation answers.
        close(&derivative(&mut s, &[6], 1), &[x1.exp()], 1e-10);
    }

    #[test]
    fn initialization_derivatives_go_through_the_initial_state() {
        let (mut s, _) = slave(false, false);
        let u = 1.5;
        // x0 = p/2: y = x0·u + exp(x1), der(x0) = −2·x0 + …
        close(&derivative(&mut s, &[6, 0, 2], 5), &[u / 2.0, 0.5, -1.0], 1e-10);
        close(&derivative(&mut s, &[6, 2], 4), &[1.0, 2.0 * u], 1e-10);
        // The parameter is a known only here.
        s.exit_initialization_mode().unwrap();
        let e = s.get_directional_derivative(&[6], &[5], &[1.0], &mut [0.0]).unwrap_err();
        assert!(e.message.contains("parameters are knowns only in initialization mode"), "{e}");
    }

    #[test]
    fn bad_requests_are_rejected_and_write_nothing() {
        let (mut s, _) = slave(false, true);
        let mut out = [42.0];
        for (unknowns, knowns, seeds, fragment) in [
            (&[9][..], &[0][..], &[1.0][..], "no Real variable has value reference 9"),
            (&[0], &[1], &[1.0], "is a continuous state"),
            (&[4], &[1], &[1.0], "is an input"),
            (&[6], &[6], &[1.0], "is an output"),
            (&[6], &[2], &[1.0], "neither a continuous state nor an input"),
            (&[6], &[0], &[f64::INFINITY], "not a finite number"),
        ] {
            let e = s.get_directional_derivative(unknowns, knowns, seeds, &mut out).unwrap_err();
            assert!(e.message.contains(fragment) && e.message.starts_with("fmi2GetDirectionalDerivative"), "{e}");
            assert_eq!(out, [42.0]);
        }
        let e = s.get_directional_derivative(&[6], &[0, 1], &[1.0], &mut out).unwrap_err();
        assert!(e.message.contains("lengths must agree"), "{e}");
    }
}
