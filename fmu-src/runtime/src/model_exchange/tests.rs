//! The Model Exchange functions of [`Slave`] on a small model with a known solution: an
//! undamped oscillator `ẍ = −ω²·x + F/m` with one event indicator (`x`), a time event at every
//! whole second and an event counter, driven the way a host's integrator drives it.

use std::sync::{Arc, Mutex};

use crate::model::{EventUpdate, Model};
use crate::slave::Slave;
use crate::state_machine::{Interface, State};
use crate::variables::{Causality::*, DefaultExperiment, Initial, ModelInfo, Store, Variability::*, Variable};
use crate::Status;

const X: u32 = 0;
const V: u32 = 1;
const DER_X: u32 = 2;
const DER_V: u32 = 3;
const OMEGA: u32 = 4;
const MASS: u32 = 5;
const FORCE: u32 = 6;
const ENERGY: u32 = 7;
/// Integer value references.
const EVENTS: u32 = 0;
const CHATTER: u32 = 1;
const GEAR: u32 = 2;

static VARIABLES: [Variable; 11] = [
    Variable::real("x", X, Output, Continuous, "m", "position").with_initial(Initial::Exact).with_start(1.0).with_nominal(0.5),
    Variable::real("v", V, Output, Continuous, "m/s", "velocity").with_initial(Initial::Exact).with_start(0.0),
    Variable::real("der(x)", DER_X, Local, Continuous, "m/s", "").derivative_of(X),
    Variable::real("der(v)", DER_V, Local, Continuous, "m/s2", "").derivative_of(V),
    Variable::real("omega", OMEGA, Parameter, Tunable, "rad/s", "").with_initial(Initial::Exact).with_start(2.0),
    Variable::real("m", MASS, Parameter, Fixed, "kg", "").with_initial(Initial::Exact).with_start(1.0),
    Variable::real("F", FORCE, Input, Continuous, "N", "").with_start(0.0),
    Variable::real("E", ENERGY, Output, Continuous, "J", "energy per unit mass"),
    Variable::integer("events", EVENTS, Output, Discrete, "event updates so far"),
    Variable::integer("chatter", CHATTER, Parameter, Tunable, "1: every update asks for another")
        .with_initial(Initial::Exact).with_integer_start(0),
    Variable::integer("gear", GEAR, Input, Discrete, "").with_integer_start(1),
];

static INFO: ModelInfo = ModelInfo {
    model_name: "Oscillator",
    model_identifier: "Oscillator",
    guid: "{oscillator}",
    description: "",
    author: "",
    version: "1",
    variables: &VARIABLES,
    units: &[],
    default_experiment: DefaultExperiment { start_time: 0.0, stop_time: 1.0, tolerance: 1e-8, step_size: 1e-3 },
    states: &[X, V],
    dependencies: &[],
    event_indicators: 1,
    internal_slots: (0, 0, 0),
};

#[derive(Default)]
struct Oscillator;

impl Model for Oscillator {
    fn instantiate(_: Option<&std::path::Path>) -> Result<Self, String> {
        Ok(Oscillator)
    }
    fn info(&self) -> &'static ModelInfo {
        &INFO
    }
    fn check(&self, store: &Store) -> Result<(), String> {
        if store.reals[OMEGA as usize] < 0.0 {
            return Err("omega must not be negative".into());
        }
        Ok(())
    }
    fn initial_state(&self, store: &Store, x: &mut [f64]) -> Result<(), String> {
        x.copy_from_slice(&[store.reals[X as usize], store.reals[V as usize]]);
        Ok(())
    }
    fn derivatives(&self, store: &Store, _t: f64, x: &[f64], dx: &mut [f64]) {
        let (omega, m, force) = (store.reals[OMEGA as usize], store.reals[MASS as usize], store.reals[FORCE as usize]);
        dx[0] = x[1];
        // Outside |F| ≤ 1e6 N the model has no answer (a model outside its domain).
        dx[1] = if force.abs() > 1e6 { f64::NAN } else { -omega * omega * x[0] + force / m };
    }
    fn calculate_values(&self, store: &mut Store, t: f64, x: &[f64]) {
        let mut dx = [0.0; 2];
        self.derivatives(store, t, x, &mut dx);
        let omega = store.reals[OMEGA as usize];
        store.reals[X as usize] = x[0];
        store.reals[V as usize] = x[1];
        store.reals[DER_X as usize] = dx[0];
        store.reals[DER_V as usize] = dx[1];
        store.reals[ENERGY as usize] = 0.5 * (x[1] * x[1] + omega * omega * x[0] * x[0]);
    }
    fn event_indicators(&self, _store: &Store, _t: f64, x: &[f64], z: &mut [f64]) {
        z[0] = x[0];
    }
    fn next_time_event(&self, _store: &Store, t: f64) -> Option<f64> {
        Some(t.floor() + 1.0)
    }
    fn event_update(&self, store: &mut Store, _t: f64, _x: &mut [f64]) -> Result<EventUpdate, String> {
        store.integers[EVENTS as usize] += 1;
        Ok(EventUpdate { iterate: store.integers[CHATTER as usize] == 1, ..Default::default() })
    }
}

type Messages = Arc<Mutex<Vec<(Status, String)>>>;

fn instance(interface: Interface) -> (Slave<Oscillator>, Messages) {
    let log: Messages = Arc::default();
    let sink = log.clone();
    let slave = Slave::with_interface(
        Oscillator,
        interface,
        "osc",
        Some(Box::new(move |s: Status, _: &str, m: &str| sink.lock().unwrap().push((s, m.to_owned())))),
        false,
    );
    (slave, log)
}

/// An ME instance in Event Mode at t = 0.
fn in_event_mode() -> (Slave<Oscillator>, Messages) {
    let (mut s, log) = instance(Interface::ModelExchange);
    s.setup_experiment(None, 0.0, None).unwrap();
    s.enter_initialization_mode().unwrap();
    s.exit_initialization_mode().unwrap();
    (s, log)
}

/// The one message logged since the last call, with its status.
#[track_caller]
fn one_message(log: &Messages, status: Status, fragments: &[&str]) {
    let messages = std::mem::take(&mut *log.lock().unwrap());
    assert_eq!(messages.len(), 1, "{messages:?}");
    assert_eq!(messages[0].0, status, "{messages:?}");
    for f in fragments {
        assert!(messages[0].1.contains(f), "{:?} lacks {f:?}", messages[0].1);
    }
}

#[test]
fn the_lifecycle_reaches_each_mode() {
    let (mut s, _) = instance(Interface::ModelExchange);
    assert_eq!(s.interface(), Interface::ModelExchange);
    let mut nominals = [0.0; 2];
    s.get_nominals_of_continuous_states(&mut nominals).unwrap();
    assert_eq!(nominals, [0.5, 1.0]);
    s.enter_initialization_mode().unwrap();
    s.set_real(&[X], &[0.25]).unwrap();
    let mut x = [0.0; 2];
    s.get_continuous_states(&mut x).unwrap();
    assert_eq!(x, [0.25, 0.0], "the initial state follows the start values set");
    let mut z = [0.0];
    s.get_event_indicators(&mut z).unwrap();
    assert_eq!(z, [0.25]);
    s.exit_initialization_mode().unwrap();
    assert_eq!(s.state(), State::EventMode);
    let info = s.new_discrete_states().unwrap();
    assert!(!info.new_discrete_states_needed && !info.terminate_simulation);
    assert_eq!(info.next_event_time, Some(1.0));
    s.enter_continuous_time_mode().unwrap();
    assert_eq!(s.state(), State::ContinuousTimeMode);
    assert_eq!(s.completed_integrator_step(true).unwrap(), Default::default());
    s.enter_event_mode().unwrap();
    assert_eq!(s.state(), State::EventMode);
    s.terminate().unwrap();
    assert_eq!(s.state(), State::Terminated);
    let mut events = [0];
    s.get_integer(&[EVENTS], &mut events).unwrap();
    assert_eq!(events, [1]);
    s.reset().unwrap();
    assert_eq!((s.state(), s.interface()), (State::Instantiated, Interface::ModelExchange));
}

#[test]
fn derivatives_and_values_follow_the_time_and_state_the_host_sets() {
    let (mut s, _) = in_event_mode();
    s.enter_continuous_time_mode().unwrap();
    s.set_time(0.3).unwrap();
    s.set_continuous_states(&[0.5, -1.5]).unwrap();
    let mut dx = [0.0; 2];
    s.get_derivatives(&mut dx).unwrap();
    assert_eq!(dx, [-1.5, -4.0 * 0.5]);
    let mut values = [0.0; 4];
    s.get_real(&[X, DER_V, ENERGY, V], &mut values).unwrap();
    assert_eq!(values, [0.5, -2.0, 0.5 * (1.5 * 1.5 + 4.0 * 0.25), -1.5]);
    assert_eq!(s.time(), 0.3);
    // An input changes the derivatives at once.
    s.set_real(&[FORCE], &[3.0]).unwrap();
    s.get_derivatives(&mut dx).unwrap();
    assert_eq!(dx, [-1.5, -2.0 + 3.0]);
}

#[test]
fn a_host_integrator_on_the_derivatives_reproduces_the_analytic_solution() {
    // Classical Runge-Kutta over the ME interface, h = 1e-3, to t = 2 s: x(t) = cos(2t).
    let (mut s, _) = in_event_mode();
    s.enter_continuous_time_mode().unwrap();
    let h = 1e-3;
    let mut x = [0.0; 2];
    s.get_continuous_states(&mut x).unwrap();
    let f = |s: &mut Slave<Oscillator>, t: f64, x: [f64; 2]| {
        s.set_time(t).unwrap();
        s.set_continuous_states(&x).unwrap();
        let mut dx = [0.0; 2];
        s.get_derivatives(&mut dx).unwrap();
        dx
    };
    for k in 0..2000 {
        let t = k as f64 * h;
        let add = |a: [f64; 2], b: [f64; 2], c: f64| [a[0] + c * b[0], a[1] + c * b[1]];
        let k1 = f(&mut s, t, x);
        let k2 = f(&mut s, t + h / 2.0, add(x, k1, h / 2.0));
        let k3 = f(&mut s, t + h / 2.0, add(x, k2, h / 2.0));
        let k4 = f(&mut s, t + h, add(x, k3, h));
        for i in 0..2 {
            x[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        }
        s.set_time(t + h).unwrap();
        s.set_continuous_states(&x).unwrap();
        assert!(!s.completed_integrator_step(true).unwrap().enter_event_mode);
    }
    let mut y = [0.0; 2];
    s.get_real(&[X, V], &mut y).unwrap();
    assert!((y[0] - 4.0f64.cos()).abs() < 1e-11, "x(2) = {} vs {}", y[0], 4.0f64.cos());
    assert!((y[1] + 2.0 * 4.0f64.sin()).abs() < 1e-11, "v(2) = {}", y[1]);
}

#[test]
fn functions_of_the_other_interface_are_refused() {
    let (mut me, log) = in_event_mode();
    let e = me.do_step(0.0, 1e-3).unwrap_err();
    assert_eq!(e.status, Status::Error);
    one_message(&log, Status::Error, &["fmi2DoStep", "Co-Simulation function", "Model Exchange"]);
    assert!(me.last_successful_time().is_err());
    one_message(&log, Status::Error, &["fmi2GetRealStatus", "Co-Simulation function"]);
    assert_eq!(me.state(), State::EventMode);

    let (mut cs, log) = instance(Interface::CoSimulation);
    cs.enter_initialization_mode().unwrap();
    cs.exit_initialization_mode().unwrap();
    assert_eq!(cs.state(), State::StepComplete);
    assert!(cs.set_time(1.0).is_err());
    one_message(&log, Status::Error, &["fmi2SetTime", "Model Exchange function", "Co-Simulation"]);
    assert!(cs.get_derivatives(&mut [0.0; 2]).is_err());
    one_message(&log, Status::Error, &["fmi2GetDerivatives", "Model Exchange function"]);
    assert_eq!(cs.time(), 0.0);
}

#[test]
fn wrong_states_wrong_sizes_and_non_finite_numbers_are_rejected_and_change_nothing() {
    let (mut s, log) = in_event_mode();
    // Continuous states are set in Continuous-Time Mode only.
    assert!(s.set_continuous_states(&[0.1, 0.2]).is_err());
    one_message(&log, Status::Error, &["fmi2SetContinuousStates", "not allowed in state EventMode"]);
    assert!(s.completed_integrator_step(true).is_err());
    one_message(&log, Status::Error, &["fmi2CompletedIntegratorStep", "EventMode"]);
    s.enter_continuous_time_mode().unwrap();
    assert!(s.new_discrete_states().is_err());
    one_message(&log, Status::Error, &["fmi2NewDiscreteStates", "not allowed in state ContinuousTimeMode"]);

    assert!(s.set_continuous_states(&[0.1, 0.2, 0.3]).is_err());
    one_message(&log, Status::Error, &["nx = 3", "2 continuous states"]);
    assert!(s.set_continuous_states(&[0.1, f64::NAN]).is_err());
    one_message(&log, Status::Error, &["x[1] = NaN", "\"v\""]);
    assert!(s.set_time(f64::INFINITY).is_err());
    one_message(&log, Status::Error, &["fmi2SetTime", "time inf"]);
    let mut dx = [7.0; 3];
    assert!(s.get_derivatives(&mut dx).is_err());
    one_message(&log, Status::Error, &["fmi2GetDerivatives", "nx = 3"]);
    assert_eq!(dx, [7.0; 3]);
    assert!(s.get_event_indicators(&mut [0.0; 2]).is_err());
    one_message(&log, Status::Error, &["ni = 2", "1 event indicators"]);
    assert!(s.get_continuous_states(&mut [0.0; 1]).is_err());
    one_message(&log, Status::Error, &["fmi2GetContinuousStates", "nx = 1"]);
    assert!(s.get_nominals_of_continuous_states(&mut [0.0; 0]).is_err());
    one_message(&log, Status::Error, &["fmi2GetNominalsOfContinuousStates", "nx = 0"]);
    assert_eq!((s.time(), s.continuous_state()), (0.0, &[1.0, 0.0][..]), "nothing changed");

    // A model that evaluates to NaN: fmi2Discard naming the derivative, and nothing written.
    s.set_real(&[FORCE], &[2e6]).unwrap();
    let mut dx = [7.0; 2];
    let e = s.get_derivatives(&mut dx).unwrap_err();
    assert_eq!(e.status, Status::Discard);
    one_message(&log, Status::Discard, &["fmi2GetDerivatives", "\"der(v)\" is NaN"]);
    assert_eq!(dx, [7.0; 2]);
}

#[test]
fn which_variables_may_be_set_depends_on_the_mode() {
    let (mut s, log) = in_event_mode();
    // Event Mode: inputs and tunable parameters, not fixed parameters.
    s.set_real(&[OMEGA], &[3.0]).unwrap();
    s.set_integer(&[GEAR], &[2]).unwrap();
    s.set_real(&[FORCE], &[1.0]).unwrap();
    assert!(s.set_real(&[MASS], &[2.0]).is_err());
    one_message(&log, Status::Error, &["\"m\"", "cannot be set in state EventMode"]);
    // Continuous-Time Mode: continuous inputs only.
    s.enter_continuous_time_mode().unwrap();
    s.set_real(&[FORCE], &[2.0]).unwrap();
    assert!(s.set_real(&[OMEGA], &[4.0]).is_err());
    one_message(&log, Status::Error, &["\"omega\"", "cannot be set in state ContinuousTimeMode"]);
    assert!(s.set_integer(&[GEAR], &[3]).is_err());
    one_message(&log, Status::Error, &["\"gear\"", "ContinuousTimeMode"]);
    let mut dx = [0.0; 2];
    s.get_derivatives(&mut dx).unwrap();
    assert_eq!(dx, [0.0, -9.0 + 2.0], "omega = 3 from Event Mode, F = 2");
    // A tunable parameter the model refuses: the derivatives are refused with its reason.
    s.enter_event_mode().unwrap();
    s.set_real(&[OMEGA], &[-1.0]).unwrap();
    assert!(s.get_derivatives(&mut dx).is_err());
    one_message(&log, Status::Error, &["fmi2GetDerivatives", "omega must not be negative"]);
}

#[test]
fn event_iteration_is_bounded_and_must_settle_before_continuous_time() {
    let (mut s, log) = in_event_mode();
    s.set_integer(&[CHATTER], &[1]).unwrap();
    for _ in 0..super::MAX_EVENT_ITERATIONS {
        assert!(s.new_discrete_states().unwrap().new_discrete_states_needed);
    }
    assert!(s.enter_continuous_time_mode().is_err());
    one_message(&log, Status::Error, &["fmi2EnterContinuousTimeMode", "newDiscreteStatesNeeded"]);
    let mut events = [0];
    s.get_integer(&[EVENTS], &mut events).unwrap();
    assert_eq!(events[0], super::MAX_EVENT_ITERATIONS as i32);
    assert!(s.new_discrete_states().is_err());
    one_message(&log, Status::Error, &["fmi2NewDiscreteStates", "did not settle", "100 updates"]);
    s.get_integer(&[EVENTS], &mut events).unwrap();
    assert_eq!(events[0], super::MAX_EVENT_ITERATIONS as i32, "the refused update changed nothing");
    assert_eq!(s.state(), State::EventMode);
    // A settled iteration lets the host go on.
    let (mut s, _) = in_event_mode();
    s.set_integer(&[CHATTER], &[1]).unwrap();
    assert!(s.new_discrete_states().unwrap().new_discrete_states_needed);
    s.set_integer(&[CHATTER], &[0]).unwrap();
    assert!(!s.new_discrete_states().unwrap().new_discrete_states_needed);
    s.enter_continuous_time_mode().unwrap();
}

#[test]
fn time_events_are_reported_after_the_current_time() {
    let (mut s, _) = in_event_mode();
    s.enter_continuous_time_mode().unwrap();
    s.set_time(1.0).unwrap();
    s.enter_event_mode().unwrap();
    let info = s.new_discrete_states().unwrap();
    assert_eq!(info.next_event_time, Some(2.0));
}
