//! Input and output derivatives through `Slave`, on two scalar models with closed-form
//! solutions under a ramp input `u(t) = u₀ + r·t`:
//!
//! - `Lag` (linear, the exact path): `ẋ = −a·x + u`, `y = x + c·u`. With `x(0) = x₀`,
//!   `x(t) = p(t) + (x₀ − p(0))·e^{−a·t}`, `p(t) = (u₀ + r·t)/a − r/a²`, and
//!   `ẏ = −a·x + u + c·r`.
//! - `Decay` (the input is the decay rate, so it enters `A`: the adaptive path): `ẋ = −u·x`,
//!   `y = x`, so `x(t) = x₀·e^{−(u₀·t + r·t²/2)}`.

use std::path::Path;
use std::sync::{Arc, Mutex};

use fmu_runtime::logging::LogSink;
use fmu_runtime::variables::{Causality::*, Initial, Variability::*};
use fmu_runtime::{DefaultExperiment, LinearForm, Model, ModelInfo, Slave, Status, Store, Variable};

const X: u32 = 0;
const U: u32 = 1;
const Y: u32 = 2;
const DER_X: u32 = 3;
const P: u32 = 4;

const A: f64 = 2.0;
const C: f64 = 0.5;
const X0: f64 = 1.0;

static VARIABLES: [Variable; 5] = [
    Variable::real("x", X, Local, Continuous, "1", "state").with_initial(Initial::Exact).with_start(X0),
    Variable::real("u", U, Input, Continuous, "1", "input").with_start(1.0).with_min(0.0),
    Variable::real("y", Y, Output, Continuous, "1", "output").with_initial(Initial::Calculated),
    Variable::real("der(x)", DER_X, Local, Continuous, "1", "").with_initial(Initial::Calculated).derivative_of(X),
    Variable::real("p", P, Parameter, Fixed, "1", "parameter").with_initial(Initial::Exact).with_start(1.0),
];

const fn info(name: &'static str) -> ModelInfo {
    ModelInfo {
        model_name: name,
        model_identifier: name,
        guid: "{input-derivatives-test-model}",
        description: "test model",
        author: "",
        version: "1",
        variables: &VARIABLES,
        units: &[],
        default_experiment: DefaultExperiment { start_time: 0.0, stop_time: 1.0, tolerance: 1e-8, step_size: 0.01 },
        states: &[X],
        dependencies: &[],
        event_indicators: 0,
        internal_slots: (0, 0, 0),
    }
}

static LAG: ModelInfo = info("Lag");
static DECAY: ModelInfo = info("Decay");

#[derive(Default)]
struct Lag;

impl Model for Lag {
    fn instantiate(_: Option<&Path>) -> Result<Self, String> {
        Ok(Lag)
    }
    fn info(&self) -> &'static ModelInfo {
        &LAG
    }
    fn check(&self, _: &Store) -> Result<(), String> {
        Ok(())
    }
    fn initial_state(&self, _: &Store, x: &mut [f64]) -> Result<(), String> {
        x[0] = X0;
        Ok(())
    }
    fn derivatives(&self, s: &Store, _: f64, x: &[f64], dx: &mut [f64]) {
        dx[0] = -A * x[0] + s.reals[U as usize];
    }
    fn calculate_values(&self, s: &mut Store, t: f64, x: &[f64]) {
        let mut dx = [0.0];
        self.derivatives(s, t, x, &mut dx);
        s.reals[X as usize] = x[0];
        s.reals[DER_X as usize] = dx[0];
        s.reals[Y as usize] = x[0] + C * s.reals[U as usize];
    }
    fn linear_form(&self, s: &Store, form: &mut LinearForm) -> bool {
        form.a[(0, 0)] = -A;
        form.b[0] = s.reals[U as usize];
        true
    }
}

#[derive(Default)]
struct Decay;

impl Model for Decay {
    fn instantiate(_: Option<&Path>) -> Result<Self, String> {
        Ok(Decay)
    }
    fn info(&self) -> &'static ModelInfo {
        &DECAY
    }
    fn check(&self, _: &Store) -> Result<(), String> {
        Ok(())
    }
    fn initial_state(&self, _: &Store, x: &mut [f64]) -> Result<(), String> {
        x[0] = X0;
        Ok(())
    }
    fn derivatives(&self, s: &Store, _: f64, x: &[f64], dx: &mut [f64]) {
        dx[0] = -s.reals[U as usize] * x[0];
    }
    fn calculate_values(&self, s: &mut Store, _: f64, x: &[f64]) {
        s.reals[X as usize] = x[0];
        s.reals[DER_X as usize] = -s.reals[U as usize] * x[0];
        s.reals[Y as usize] = x[0];
    }
    fn linear_form(&self, s: &Store, form: &mut LinearForm) -> bool {
        form.a[(0, 0)] = -s.reals[U as usize];
        form.b[0] = 0.0;
        true
    }
}

type Messages = Arc<Mutex<Vec<(Status, String)>>>;

fn started<M: Model + Default>(tolerance: f64) -> (Slave<M>, Messages) {
    let messages: Messages = Arc::default();
    let sink = messages.clone();
    let sink: LogSink = Box::new(move |status, _category: &str, message: &str| sink.lock().unwrap().push((status, message.to_owned())));
    let mut s = Slave::<M>::new("test", Some(sink), false);
    s.setup_experiment(Some(tolerance), 0.0, None).unwrap();
    s.enter_initialization_mode().unwrap();
    s.exit_initialization_mode().unwrap();
    (s, messages)
}

fn get<M: Model>(s: &mut Slave<M>, vr: u32) -> f64 {
    let mut v = [0.0];
    s.get_real(&[vr], &mut v).unwrap();
    v[0]
}

/// Steps to `t_end` in steps `h`, feeding `u(t) = u0 + r·t` as value (and derivative when
/// `ramp`) at each communication point.
fn run<M: Model>(s: &mut Slave<M>, u0: f64, r: f64, h: f64, t_end: f64, ramp: bool) {
    let n = (t_end / h).round() as usize;
    for i in 0..n {
        let t = i as f64 * h;
        s.set_real(&[U], &[u0 + r * t]).unwrap();
        if ramp {
            s.set_real_input_derivatives(&[U], &[1], &[r]).unwrap();
        }
        s.do_step(t, h).unwrap();
    }
}

fn lag_exact(u0: f64, r: f64, t: f64) -> f64 {
    let p = |t: f64| (u0 + r * t) / A - r / (A * A);
    p(t) + (X0 - p(0.0)) * (-A * t).exp()
}

#[test]
fn a_ramp_on_the_exact_path_is_integrated_exactly() {
    let (u0, r) = (1.0, 3.0);
    let (mut s, _) = started::<Lag>(1e-8);
    run(&mut s, u0, r, 0.1, 1.0, true);
    let x = get(&mut s, X);
    assert!((x - lag_exact(u0, r, 1.0)).abs() < 1e-13, "{x} vs {}", lag_exact(u0, r, 1.0));
    // After the step the input holds the ramp's end value and its derivative is consumed.
    assert!((get(&mut s, U) - (u0 + r * 1.0)).abs() < 1e-13);
    assert_eq!(s.input_derivative(U), 0.0);
    // Held constant, the same model is off by the first-order error of a sample-and-hold input.
    let (mut held, _) = started::<Lag>(1e-8);
    run(&mut held, u0, r, 0.1, 1.0, false);
    assert!((get(&mut held, X) - lag_exact(u0, r, 1.0)).abs() > 1e-3);
}

#[test]
fn a_ramp_in_the_system_matrix_runs_the_adaptive_integrator_to_tolerance() {
    let (u0, r): (f64, f64) = (0.5, 2.0);
    let exact = X0 * (-(u0 * 1.0 + r / 2.0)).exp();
    let (mut s, _) = started::<Decay>(1e-10);
    run(&mut s, u0, r, 0.1, 1.0, true);
    let x = get(&mut s, X);
    assert!((x - exact).abs() < 1e-8 * exact, "{x} vs {exact}");
    let (mut held, _) = started::<Decay>(1e-10);
    run(&mut held, u0, r, 0.1, 1.0, false);
    assert!((get(&mut held, X) - exact).abs() > 1e-3 * exact);
}

#[test]
fn output_derivative_includes_the_input_derivative() {
    let (mut s, _) = started::<Lag>(1e-8);
    s.do_step(0.0, 0.3).unwrap();
    s.set_real(&[U], &[2.0]).unwrap();
    s.set_real_input_derivatives(&[U], &[1], &[4.0]).unwrap();
    let mut dy = [0.0];
    s.get_real_output_derivatives(&[Y], &[1], &mut dy).unwrap();
    let x = get(&mut s, X);
    let expected = -A * x + 2.0 + C * 4.0;
    assert!((dy[0] - expected).abs() < 1e-7 * expected.abs(), "{} vs {expected}", dy[0]);
}

#[test]
fn a_ramp_leaving_the_input_range_rejects_the_step() {
    let (mut s, messages) = started::<Lag>(1e-8);
    s.set_real_input_derivatives(&[U], &[1], &[-20.0]).unwrap(); // from 1 to −1 over 0.1 s, min 0
    let before = (s.continuous_state().to_vec(), s.time());
    let e = s.do_step(0.0, 0.1).unwrap_err();
    assert_eq!(e.status, Status::Error);
    assert!(e.message.contains("\"u\"") && e.message.contains("range"), "{}", e.message);
    assert_eq!((s.continuous_state().to_vec(), s.time()), before);
    assert_eq!(messages.lock().unwrap().len(), 1);
    assert_eq!(s.input_derivative(U), -20.0, "a rejected step keeps the derivative");
}

#[test]
fn bad_input_derivatives_are_rejected_and_change_nothing() {
    let (mut s, messages) = started::<Lag>(1e-8);
    s.set_real_input_derivatives(&[U], &[1], &[1.5]).unwrap();
    type Case<'a> = (&'a [u32], &'a [i32], &'a [f64], &'a str);
    let cases: [Case; 6] = [
        (&[99], &[1], &[1.0], "value reference 99"),
        (&[Y], &[1], &[1.0], "not a continuous input"),
        (&[P], &[1], &[1.0], "not a continuous input"),
        (&[U], &[0], &[1.0], "order 0"),
        (&[U], &[2], &[1.0], "order 2"),
        (&[U], &[1], &[f64::NAN], "not a finite number"),
    ];
    for (i, (vrs, orders, values, why)) in cases.iter().enumerate() {
        let e = s.set_real_input_derivatives(vrs, orders, values).unwrap_err();
        assert_eq!(e.status, Status::Error);
        assert!(e.message.starts_with("fmi2SetRealInputDerivatives") && e.message.contains(why), "{}", e.message);
        assert_eq!(messages.lock().unwrap().len(), i + 1, "one message per rejected call");
        assert_eq!(s.input_derivative(U), 1.5, "nothing changed");
    }
    let e = s.set_real_input_derivatives(&[U], &[1, 1], &[1.0]).unwrap_err();
    assert_eq!(e.status, Status::Error);
    // Output derivatives: not an output, bad orders.
    let mut v = [7.0];
    for (vr, order, why) in [(U, 1, "not an output"), (99, 1, "value reference 99"), (Y, 0, "order 0"), (Y, 2, "order 2")] {
        let e = s.get_real_output_derivatives(&[vr], &[order], &mut v).unwrap_err();
        assert!(e.message.starts_with("fmi2GetRealOutputDerivatives") && e.message.contains(why), "{}", e.message);
        assert_eq!(v[0], 7.0);
    }
}

#[test]
fn output_derivatives_are_not_available_before_initialization_ends() {
    let mut s = Slave::<Lag>::new("test", None, false);
    s.enter_initialization_mode().unwrap();
    s.set_real_input_derivatives(&[U], &[1], &[2.0]).unwrap(); // allowed: applies to the first step
    let mut v = [0.0];
    assert!(s.get_real_output_derivatives(&[Y], &[1], &mut v).is_err());
    s.exit_initialization_mode().unwrap();
    s.do_step(0.0, 0.5).unwrap();
    assert!((get(&mut s, X) - lag_exact(1.0, 2.0, 0.5)).abs() < 1e-13);
    s.reset().unwrap();
    assert_eq!(s.input_derivative(U), 0.0, "reset clears derivatives");
}
