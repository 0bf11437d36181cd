//! Events inside `fmi2DoStep`, through `Slave`, against analytic event times.
//!
//! - [`stop`]: an undamped oscillator `ẍ = −ω²x` released from `x = 1` against a rigid stop at
//!   its equilibrium `x = 0` with restitution `e`. Between impacts the motion is a half sine of
//!   the natural frequency whatever its amplitude, so the impacts are at
//!   `t_k = π/(2ω) + k·π/ω` — not polynomial in time, so the continuous extensions of
//!   Dormand–Prince and Rodas are exercised, and linear between events, so the exact stepper is
//!   too;
//! - [`kicks`]: a mass in uniform motion whose velocity grows by 1 m/s at every multiple of a
//!   period `T` (time events), `x(t) = t + Σ_{kT ≤ t} (t − kT)`, optionally terminating at the
//!   n-th kick.

use std::cell::RefCell;
use std::path::Path;

use fmu_runtime::{
    Causality, DefaultExperiment, EventUpdate, Integrator, LinearForm, Model, ModelInfo, Slave, Status, Store, Variability,
    Variable,
};

static VARIABLES: [Variable; 2] = [
    Variable::real("x", 0, Causality::Output, Variability::Continuous, "m", "position").with_start(0.0),
    Variable::real("v", 1, Causality::Output, Variability::Continuous, "m/s", "velocity").with_start(0.0),
];

const fn info(name: &'static str, event_indicators: usize) -> ModelInfo {
    ModelInfo {
        model_name: name,
        model_identifier: name,
        guid: "{event-test-model}",
        description: "a test model with events",
        author: "",
        version: "1",
        variables: &VARIABLES,
        units: &[],
        default_experiment: DefaultExperiment { start_time: 0.0, stop_time: 1.0, tolerance: 1e-10, step_size: 1e-2 },
        states: &[0, 1],
        dependencies: &[],
        event_indicators,
        internal_slots: (0, 0, 0),
    }
}

static STOP_INFO: ModelInfo = info("Stop", 1);
static KICKS_INFO: ModelInfo = info("Kicks", 0);

fn store_state(store: &mut Store, x: &[f64]) {
    store.reals[0] = x[0];
    store.reals[1] = x[1];
}

/// The oscillator against a stop.
struct Stop {
    omega: f64,
    e: f64,
    /// Offer the linear form (the exact stepper under `Automatic`).
    linear: bool,
    /// Answer `iterate` at every update (to exercise the iteration guard).
    iterate_forever: bool,
    impacts: RefCell<Vec<f64>>,
}

impl Stop {
    fn new(linear: bool) -> Stop {
        Stop { omega: 40.0, e: 0.8, linear, iterate_forever: false, impacts: RefCell::new(Vec::new()) }
    }

    /// The k-th impact time (k from 0).
    fn impact(&self, k: usize) -> f64 {
        std::f64::consts::PI * (0.5 + k as f64) / self.omega
    }

    /// The analytic position at `t`.
    fn position(&self, t: f64) -> f64 {
        if t < self.impact(0) {
            return (self.omega * t).cos();
        }
        let k = ((t - self.impact(0)) * self.omega / std::f64::consts::PI).floor() as i32;
        self.e.powi(k + 1) * (self.omega * (t - self.impact(k as usize))).sin()
    }
}

impl Model for Stop {
    fn instantiate(_resources: Option<&Path>) -> Result<Self, String> {
        Ok(Stop::new(true))
    }
    fn info(&self) -> &'static ModelInfo {
        &STOP_INFO
    }
    fn check(&self, _store: &Store) -> Result<(), String> {
        Ok(())
    }
    fn initial_state(&self, _store: &Store, x: &mut [f64]) -> Result<(), String> {
        x.copy_from_slice(&[1.0, 0.0]);
        Ok(())
    }
    fn derivatives(&self, _store: &Store, _t: f64, x: &[f64], dx: &mut [f64]) {
        dx[0] = x[1];
        dx[1] = -self.omega * self.omega * x[0];
    }
    fn calculate_values(&self, store: &mut Store, _t: f64, x: &[f64]) {
        store_state(store, x);
    }
    fn linear_form(&self, _store: &Store, form: &mut LinearForm) -> bool {
        form.a[(0, 1)] = 1.0;
        form.a[(1, 0)] = -self.omega * self.omega;
        self.linear
    }
    fn event_indicators(&self, _store: &Store, _t: f64, x: &[f64], z: &mut [f64]) {
        z[0] = x[0];
    }
    fn event_update(&self, _store: &mut Store, t: f64, x: &mut [f64]) -> Result<EventUpdate, String> {
        let mut update = EventUpdate { iterate: self.iterate_forever, ..EventUpdate::default() };
        if x[0] <= 0.0 && x[1] < 0.0 {
            // At the stop, leaving it: the smallest positive position keeps the indicator in
            // the domain it leaves the stop into.
            x[0] = f64::MIN_POSITIVE;
            x[1] *= -self.e;
            self.impacts.borrow_mut().push(t);
            update.states_changed = true;
        }
        Ok(update)
    }
}

/// The kicked mass.
struct Kicks {
    period: f64,
    linear: bool,
    terminate_after: Option<usize>,
    kicks: RefCell<Vec<f64>>,
}

impl Kicks {
    fn new(linear: bool) -> Kicks {
        Kicks { period: 0.0137, linear, terminate_after: None, kicks: RefCell::new(Vec::new()) }
    }

    fn kick(&self, k: usize) -> f64 {
        k as f64 * self.period
    }
}

impl Model for Kicks {
    fn instantiate(_resources: Option<&Path>) -> Result<Self, String> {
        Ok(Kicks::new(true))
    }
    fn info(&self) -> &'static ModelInfo {
        &KICKS_INFO
    }
    fn check(&self, _store: &Store) -> Result<(), String> {
        Ok(())
    }
    fn initial_state(&self, _store: &Store, x: &mut [f64]) -> Result<(), String> {
        x.copy_from_slice(&[0.0, 1.0]);
        Ok(())
    }
    fn derivatives(&self, _store: &Store, _t: f64, x: &[f64], dx: &mut [f64]) {
        dx[0] = x[1];
        dx[1] = 0.0;
    }
    fn calculate_values(&self, store: &mut Store, _t: f64, x: &[f64]) {
        store_state(store, x);
    }
    fn linear_form(&self, _store: &Store, form: &mut LinearForm) -> bool {
        form.a[(0, 1)] = 1.0;
        self.linear
    }
    fn next_time_event(&self, _store: &Store, t: f64) -> Option<f64> {
        let mut k = (t / self.period).floor().max(0.0) as usize;
        while self.kick(k) <= t {
            k += 1;
        }
        Some(self.kick(k))
    }
    fn event_update(&self, _store: &mut Store, t: f64, x: &mut [f64]) -> Result<EventUpdate, String> {
        x[1] += 1.0;
        let mut kicks = self.kicks.borrow_mut();
        kicks.push(t);
        Ok(EventUpdate { states_changed: true, terminate: Some(kicks.len()) == self.terminate_after, ..EventUpdate::default() })
    }
}

const INTEGRATORS: [(Integrator, bool, &str); 3] = [
    (Integrator::Automatic, true, "exact"),
    (Integrator::RungeKutta, false, "Dormand-Prince"),
    (Integrator::Implicit, false, "Rodas"),
];

fn initialized<M: Model>(model: M, integrator: Integrator, stop_time: f64) -> Slave<M> {
    let mut slave = Slave::with_model(model, "events", None, false);
    slave.set_integrator(integrator);
    slave.setup_experiment(Some(1e-10), 0.0, Some(stop_time)).unwrap();
    slave.enter_initialization_mode().unwrap();
    slave.exit_initialization_mode().unwrap();
    slave
}

#[test]
fn impacts_against_a_stop_are_at_the_analytic_times() {
    for (integrator, linear, name) in INTEGRATORS {
        for step in [1e-3, 1e-2, 0.1] {
            let t_end = 1.0;
            let mut slave = initialized(Stop::new(linear), integrator, t_end);
            let steps = (t_end / step).round() as usize;
            let mut most_in_one_step = 0;
            for i in 0..steps {
                let before = slave.model().impacts.borrow().len();
                slave.do_step(i as f64 * step, step).unwrap_or_else(|e| panic!("{name}, step {step}: {e}"));
                most_in_one_step = most_in_one_step.max(slave.model().impacts.borrow().len() - before);
            }
            let model = slave.model();
            let impacts = model.impacts.borrow();
            let worst = impacts.iter().enumerate().map(|(k, &t)| (t - model.impact(k)).abs()).fold(0.0, f64::max);
            eprintln!("{name}, step {step}: {} impacts within {worst:.1e} s of the analytic times", impacts.len());
            let expected = (0..).take_while(|&k| model.impact(k) <= t_end).count();
            assert_eq!(impacts.len(), expected, "{name}, step {step}: impacts {impacts:?}");
            for (k, &t) in impacts.iter().enumerate() {
                assert!((t - model.impact(k)).abs() <= 1e-9, "{name}, step {step}: impact {k} at {t}, analytic {}", model.impact(k));
            }
            if step == 0.1 {
                // Impacts are π/ω = 0.0785 s apart: some step of 0.1 s holds two.
                assert_eq!(most_in_one_step, 2, "{name}");
            }
            let x = slave.continuous_state()[0];
            assert!((x - model.position(t_end)).abs() < 1e-7, "{name}, step {step}: x = {x}, analytic {}", model.position(t_end));
        }
    }
}

#[test]
fn time_events_land_exactly() {
    for (integrator, linear, name) in INTEGRATORS {
        for step in [1e-3, 1e-2, 0.1] {
            let t_end = 0.3;
            let mut slave = initialized(Kicks::new(linear), integrator, t_end);
            let steps = (t_end / step).round() as usize;
            for i in 0..steps {
                slave.do_step(i as f64 * step, step).unwrap_or_else(|e| panic!("{name}, step {step}: {e}"));
            }
            let model = slave.model();
            let kicks = model.kicks.borrow();
            let expected: Vec<f64> = (1..).map(|k| model.kick(k)).take_while(|&t| t <= slave.time()).collect();
            assert_eq!(*kicks, expected, "{name}, step {step}: time events at exactly k·T");
            let t = slave.time();
            let x = t + expected.iter().map(|&tk| t - tk).sum::<f64>();
            assert!((slave.continuous_state()[0] - x).abs() < 1e-12, "{name}, step {step}: {} vs {x}", slave.continuous_state()[0]);
        }
    }
}

#[test]
fn terminate_ends_the_step_at_the_event() {
    for (integrator, linear, name) in INTEGRATORS {
        let mut model = Kicks::new(linear);
        model.terminate_after = Some(3);
        let mut slave = initialized(model, integrator, 1.0);
        assert!(!slave.terminated().unwrap());
        let e = slave.do_step(0.0, 0.1).unwrap_err();
        assert_eq!(e.status, Status::Discard, "{name}: {e}");
        assert!(e.message.contains("terminated the simulation"), "{name}: {e}");
        let at = 3.0 * 0.0137;
        assert_eq!(slave.last_successful_time().unwrap(), at, "{name}");
        assert!(slave.terminated().unwrap(), "{name}");
        let x = slave.continuous_state();
        // Moved at 1, 2, 3 m/s between the kicks, and kicked to 4 m/s at the end.
        assert!((x[0] - 0.0137 * 6.0).abs() < 1e-12 && x[1] == 4.0, "{name}: {x:?}");
    }
}

#[test]
fn endless_event_iteration_is_discarded_at_the_event() {
    for (integrator, linear, name) in INTEGRATORS {
        let mut model = Stop::new(linear);
        model.iterate_forever = true;
        let mut slave = initialized(model, integrator, 1.0);
        let e = slave.do_step(0.0, 0.1).unwrap_err();
        assert_eq!(e.status, Status::Discard, "{name}: {e}");
        assert!(e.message.contains("did not settle after 100 updates"), "{name}: {e}");
        let at = slave.last_successful_time().unwrap();
        assert!((at - slave.model().impact(0)).abs() < 1e-9, "{name}: {at}");
        // The state is that before the update: at the stop, still moving into it.
        let x = slave.continuous_state();
        assert!(x[0].abs() < 1e-9 && x[1] < -39.0, "{name}: {x:?}");
        assert!(!slave.terminated().unwrap());
    }
}
