//! Input and output derivatives in Co-Simulation: `fmi2SetRealInputDerivatives` and
//! `fmi2GetRealOutputDerivatives` (FMI 2.0, section 4.2.1), and ramp inputs over a step.
//!
//! # Semantics
//!
//! - **Input derivatives** (`canInterpolateInputs="true"`): first derivatives only (order 1;
//!   order 0 is the value itself and not allowed, higher orders are rejected). The derivative
//!   `u̇` of a continuous Real input is taken, as the standard says, with respect to the beginning
//!   of the coming communication step: the step from `t₀` integrates with `u(t) = u₀ + u̇·(t − t₀)`,
//!   `u₀` being the input's value at `t₀`. Value and derivative may be set in either order at the
//!   communication point (a `fmi2SetReal` does not clear a derivative set at the same point).
//!   A derivative is consumed by the step it was set for: after `fmi2DoStep` the input holds the
//!   value the ramp reached, `u₀ + u̇·h` (so outputs read at the new time use the input the state
//!   was integrated with), and its derivative is zero again until the master sets a new one. A
//!   ramp whose end value leaves the input's `[min, max]` or fails the model's check rejects the
//!   step with `fmi2Error` before anything is integrated (the range is an interval, so the whole
//!   ramp is then inside it). `fmi2Reset` clears every derivative.
//! - **Output derivatives** (`maxOutputDerivativeOrder="1"`): the first time derivative of
//!   outputs at the FMU's current time, `dy/dt = ∂y/∂t + ∂y/∂x·ẋ + ∂y/∂u·u̇` with `u̇` the input
//!   derivatives currently set for the coming step (zero when none). Where the model provides
//!   [`Model::directional_derivative`], `∂y/∂x·ẋ + ∂y/∂u·u̇` is its exact answer and `∂y/∂t` a
//!   difference in time alone (exactly zero when time does not enter the outputs). Otherwise the
//!   whole derivative is a one-sided second-order difference along the trajectory direction
//!   `(1, ẋ, u̇)`: `(−3·y(0) + 4·y(ε) − y(2ε)) / 2ε` with `ε` = [`OUTPUT_DERIVATIVE_STEP`] — one-sided
//!   forward, so that at a kink (a table's breakpoint) it gives the slope of the coming step.
//!
//! # Integration with ramps
//!
//! When the model offers a linear form at `u₀`, the form is asked again along the ramp, at
//! `u₀ + s·u̇·h` for `s = 1, ½, ¼`. If `A` and the harmonic are the same and `b` is affine along
//! the ramp (the midpoint and quarter-point agree with the chord to rounding), the forcing is
//! `b(τ) = b₀ + b₁·τ` with `b₁ = (b(u₀ + u̇·h) − b₀)/h`, and the step is exact
//! ([`ExactStepper::step_with_ramp`](crate::solver::exact::ExactStepper::step_with_ramp)).
//! Otherwise (for the tractor: a ramping `omega`, `c_d` or `alpha_d` changes `A` or the
//! harmonic) the instance's error-controlled integrator runs with the ramp evaluated inside the
//! right-hand side — a scratch store whose ramping inputs hold `u₀ + u̇·(t − t₀)` at each stage
//! time — to the experiment's tolerance, as for any non-linear model.

use std::cell::RefCell;

use nalgebra::DVector;

use crate::model::{LinearForm, Model};
use crate::slave::{FmiResult, Kind, Slave};
use crate::state_machine::Call;
use crate::variables::{Causality, Store, Type, Variability};

/// The highest order of input derivative accepted (and of output derivative provided).
pub const MAX_DERIVATIVE_ORDER: i32 = 1;

/// Step of the numerical output derivative, in seconds along the trajectory.
pub const OUTPUT_DERIVATIVE_STEP: f64 = 1e-6;

/// Relative tolerance of the affinity test of `b` along a ramp.
const AFFINE_TOLERANCE: f64 = 1e-12;

/// The input derivatives set for the coming step, and scratch space for ramp integration.
#[derive(Debug, Default)]
pub(crate) struct InputDerivatives {
    /// `(value reference, u̇)` of every input with a non-zero derivative.
    pub(crate) slopes: Vec<(u32, f64)>,
    /// The store with the ramping inputs at an intermediate time (adaptive path).
    scratch: RefCell<Option<Store>>,
}

impl InputDerivatives {
    /// Forgets every derivative (`fmi2Reset`).
    pub(crate) fn clear(&mut self) {
        self.slopes.clear();
    }

    /// The derivative currently set for input `vr` (zero when none).
    pub(crate) fn slope(&self, vr: u32) -> f64 {
        self.slopes.iter().find(|(v, _)| *v == vr).map_or(0.0, |&(_, d)| d)
    }
}

/// One step's ramps: the inputs' values at the step's start and their slopes.
#[derive(Debug, Clone)]
pub(crate) struct Ramp {
    pub(crate) t0: f64,
    /// `(value reference, u₀, u̇)`.
    pub(crate) inputs: Vec<(u32, f64, f64)>,
    /// `b₁` when the step is exact with an affine ramp forcing.
    pub(crate) slope_of_b: Option<DVector<f64>>,
}

impl Ramp {
    /// Writes the ramping inputs at time `t` into `store`.
    pub(crate) fn apply(&self, store: &mut Store, t: f64) {
        for &(vr, u0, du) in &self.inputs {
            store.reals[vr as usize] = u0 + du * (t - self.t0);
        }
    }
}

/// The store seen by the right-hand side during a step: the slave's own, or with ramps the
/// scratch store holding the ramping inputs at the stage time.
pub(crate) struct RampedStore<'a> {
    store: &'a Store,
    ramp: Option<&'a Ramp>,
    scratch: &'a RefCell<Option<Store>>,
}

impl<'a> RampedStore<'a> {
    pub(crate) fn new(store: &'a Store, ramp: Option<&'a Ramp>, derivatives: &'a InputDerivatives) -> RampedStore<'a> {
        RampedStore { store, ramp, scratch: &derivatives.scratch }
    }

    /// Runs `body` with the store at time `t`.
    pub(crate) fn with<R>(&self, t: f64, body: impl FnOnce(&Store) -> R) -> R {
        match self.ramp {
            None => body(self.store),
            Some(ramp) => {
                let mut scratch = self.scratch.borrow_mut();
                let s = scratch.as_mut().expect("filled by begin_ramp");
                ramp.apply(s, t);
                body(s)
            }
        }
    }
}

impl<M: Model> Slave<M> {
    /// The first derivative currently set for input `vr` for the coming step (zero when none).
    pub fn input_derivative(&self, vr: u32) -> f64 {
        self.input_derivatives.slope(vr)
    }

    /// `fmi2SetRealInputDerivatives`. Checked whole before anything is stored.
    pub fn set_real_input_derivatives(&mut self, vrs: &[u32], orders: &[i32], values: &[f64]) -> FmiResult {
        let call = Call::SetRealInputDerivatives;
        self.check_references(call, Kind::Real, vrs, values.len())?;
        if orders.len() != vrs.len() {
            return Err(self.error(call, format!("{} value references but {} orders", vrs.len(), orders.len())));
        }
        for ((&vr, &order), &value) in vrs.iter().zip(orders).zip(values) {
            let v = self.index.variable(Kind::Real, vr).expect("references checked first");
            if v.causality != Causality::Input || v.variability != Variability::Continuous {
                return Err(self.error(call, format!(
                    "variable \"{}\" (causality {:?}, variability {:?}) is not a continuous input; only their derivatives can be set",
                    v.name, v.causality, v.variability)));
            }
            if let Some(why) = order_problem(order, "input") {
                return Err(self.error(call, format!("derivative of \"{}\": {why}", v.name)));
            }
            if !value.is_finite() {
                return Err(self.error(call, format!("derivative {value} of \"{}\" is not a finite number", v.name)));
            }
        }
        for (&vr, &value) in vrs.iter().zip(values) {
            let slopes = &mut self.input_derivatives.slopes;
            slopes.retain(|(v, _)| *v != vr);
            if value != 0.0 {
                slopes.push((vr, value));
            }
        }
        Ok(())
    }

    /// `fmi2GetRealOutputDerivatives`: first derivatives of outputs at the FMU's time.
    pub fn get_real_output_derivatives(&mut self, vrs: &[u32], orders: &[i32], values: &mut [f64]) -> FmiResult {
        let call = Call::GetRealOutputDerivatives;
        self.check_references(call, Kind::Real, vrs, values.len())?;
        if orders.len() != vrs.len() {
            return Err(self.error(call, format!("{} value references but {} orders", vrs.len(), orders.len())));
        }
        for (&vr, &order) in vrs.iter().zip(orders) {
            let v = self.index.variable(Kind::Real, vr).expect("references checked first");
            if v.causality != Causality::Output {
                return Err(self.error(call, format!(
                    "variable \"{}\" (causality {:?}) is not an output; only derivatives of outputs are provided",
                    v.name, v.causality)));
            }
            if let Some(why) = order_problem(order, "output") {
                return Err(self.error(call, format!("derivative of \"{}\": {why}", v.name)));
            }
        }
        self.refresh(call)?;
        let rates = self.real_rates();
        if let Some(&vr) = vrs.iter().find(|&&vr| !rates[vr as usize].is_finite()) {
            let name = self.index.variable(Kind::Real, vr).map_or("?", |v| v.name);
            return Err(self.error(call, format!("the derivative of \"{name}\" is not a finite number at t = {}", self.time)));
        }
        for (value, &vr) in values.iter_mut().zip(vrs) {
            *value = rates[vr as usize];
        }
        Ok(())
    }

    /// `d/dt` of every Real variable the model computes, along the trajectory at the current
    /// time (the rule is in the module documentation). Values must be fresh.
    fn real_rates(&self) -> Vec<f64> {
        let (t, x, store) = (self.time, &self.x, &self.store);
        let nr = store.reals.len();
        let mut dx = vec![0.0; x.len()];
        if !x.is_empty() {
            self.model.derivatives(store, t, x, &mut dx);
        }
        let mut du = vec![0.0; nr];
        for &(vr, d) in &self.input_derivatives.slopes {
            du[vr as usize] = d;
        }
        // A step that lands exactly on a representable time, so that t, x and u move together.
        let eps = (t + OUTPUT_DERIVATIVE_STEP) - t;
        let at = |s: f64, move_state: bool| {
            let mut shifted = store.clone();
            if move_state {
                for (r, d) in shifted.reals.iter_mut().zip(&du) {
                    *r += s * d;
                }
            }
            let xs: Vec<f64> = if move_state { x.iter().zip(&dx).map(|(xi, di)| xi + s * di).collect() } else { x.clone() };
            self.model.calculate_values(&mut shifted, t + s, &xs);
            shifted.reals
        };
        let mut out = vec![0.0; nr];
        if self.model.directional_derivative(store, t, x, &dx, &du, &mut out) {
            // ∂y/∂t: exactly zero when time does not enter the calculated values.
            let later = at(eps, false);
            for ((o, l), y) in out.iter_mut().zip(&later).zip(&store.reals) {
                if l != y {
                    *o += (l - y) / eps;
                }
            }
            return out;
        }
        let (y1, y2) = (at(eps, true), at(2.0 * eps, true));
        for (i, o) in out.iter_mut().enumerate() {
            *o = (-3.0 * store.reals[i] + 4.0 * y1[i] - y2[i]) / (2.0 * eps);
        }
        out
    }

    /// Before a step from `t0` over `step`: the ramps of the inputs with derivatives, checked at
    /// their end values (range and model check), or `None` when no derivative is set.
    pub(crate) fn begin_ramp(&mut self, call: Call, t0: f64, step: f64) -> FmiResult<Option<Ramp>> {
        if self.input_derivatives.slopes.is_empty() {
            return Ok(None);
        }
        let inputs: Vec<(u32, f64, f64)> =
            self.input_derivatives.slopes.iter().map(|&(vr, du)| (vr, self.store.reals[vr as usize], du)).collect();
        let ramp = Ramp { t0, inputs, slope_of_b: None };
        let mut end = self.store.clone();
        ramp.apply(&mut end, t0 + step);
        for &(vr, u0, du) in &ramp.inputs {
            let v = self.index.variable(Kind::Real, vr).expect("slopes hold Real inputs");
            let value = end.reals[vr as usize];
            let outside = match v.ty {
                Type::Real { min, max, .. } => min.is_some_and(|lo| value < lo) || max.is_some_and(|hi| value > hi),
                _ => false,
            };
            if !value.is_finite() || outside {
                return Err(self.error(call, format!(
                    "the ramp of input \"{}\" from {u0} with derivative {du} reaches {value} at the end of the step, outside its range",
                    v.name)));
            }
        }
        if let Err(why) = self.model.check(&end) {
            return Err(self.error(call, format!("with the input ramps at the end of the step: {why}")));
        }
        *self.input_derivatives.scratch.borrow_mut() = Some(self.store.clone());
        Ok(Some(ramp))
    }

    /// With a linear form at the step's start: finds whether the ramps enter it as an affine
    /// forcing `b₀ + b₁·τ` (A and harmonic unchanged along the ramp) and stores `b₁`.
    pub(crate) fn ramp_forcing(&self, ramp: &mut Ramp, step: f64) {
        if !self.form_is_linear {
            return;
        }
        let n = self.x.len();
        let form_at = |s: f64| {
            let mut store = self.store.clone();
            ramp.apply(&mut store, ramp.t0 + s * step);
            let mut form = LinearForm::zeros(n);
            form.harmonic.clone_from(&self.form.harmonic);
            self.model.linear_form(&store, &mut form).then_some(form)
        };
        let base = &self.form;
        let (Some(end), Some(mid), Some(quarter)) = (form_at(1.0), form_at(0.5), form_at(0.25)) else { return };
        let same = |f: &LinearForm| f.a == base.a && f.harmonic == base.harmonic;
        if !(same(&end) && same(&mid) && same(&quarter)) {
            return;
        }
        for (f, s) in [(&mid, 0.5), (&quarter, 0.25)] {
            for i in 0..n {
                let chord = base.b[i] + s * (end.b[i] - base.b[i]);
                let scale = base.b[i].abs().max(end.b[i].abs()).max(f64::MIN_POSITIVE);
                if (f.b[i] - chord).abs() > AFFINE_TOLERANCE * scale {
                    return;
                }
            }
        }
        ramp.slope_of_b = Some((&end.b - &base.b) / step);
    }

    /// After a step with `ramp` that reached `reached` (`complete`: the end of the step, where
    /// the inputs were checked): the inputs hold the ramp's value there, and the derivatives
    /// are consumed.
    pub(crate) fn end_ramp(&mut self, ramp: &Ramp, reached: f64, complete: bool) {
        ramp.apply(&mut self.store, reached);
        self.input_derivatives.slopes.clear();
        self.inputs_changed |= !complete;
        self.form_valid = false;
        self.values_stale = true;
    }
}

/// Why a derivative order is not accepted, if it is not.
fn order_problem(order: i32, what: &str) -> Option<String> {
    if order == 0 {
        Some(format!("order 0 is not allowed (the {what} value itself is read or set with fmi2GetReal/fmi2SetReal)"))
    } else if !(1..=MAX_DERIVATIVE_ORDER).contains(&order) {
        Some(format!("order {order} is not supported; this FMU handles {what} derivatives of order {MAX_DERIVATIVE_ORDER} only"))
    } else {
        None
    }
}
