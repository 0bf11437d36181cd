//! A step on the short path for exact steps (`Slave::mapped_step`) whose calculated variables
//! are not finite at its end is undone exactly as on the general path: `fmi2Discard`, the FMU
//! at the step's start, the state and the outputs of that time.
//!
//! `Growth`: `ẋ = x`, `x(0) = 1`, with the output `y = 10³⁰⁰·x`, which overflows once
//! `x > 1.8·10⁸`, between t = 19 and t = 20 (e¹⁹ = 1.8·10⁸ just below it, e²⁰ above). Steps of
//! 1 s: from the second one on the exact step is one product with the step map.

use std::path::Path;

use fmu_runtime::logging::LogSink;
use fmu_runtime::variables::{Causality::*, Initial, Variability::*};
use fmu_runtime::{DefaultExperiment, LinearForm, Model, ModelInfo, Slave, Status, Store, Variable};

const X: u32 = 0;
const Y: u32 = 1;
const DER_X: u32 = 2;
const GAIN: f64 = 1e300;

static VARIABLES: [Variable; 3] = [
    Variable::real("x", X, Local, Continuous, "1", "state").with_initial(Initial::Exact).with_start(1.0).with_nominal(1.0),
    Variable::real("y", Y, Output, Continuous, "1", "1e300 x").with_initial(Initial::Calculated),
    Variable::real("der(x)", DER_X, Local, Continuous, "1", "").with_initial(Initial::Calculated).derivative_of(X),
];

static GROWTH: ModelInfo = ModelInfo {
    model_name: "Growth",
    model_identifier: "Growth",
    guid: "{mapped-step-test-model}",
    description: "test model",
    author: "",
    version: "1",
    variables: &VARIABLES,
    units: &[],
    default_experiment: DefaultExperiment { start_time: 0.0, stop_time: 30.0, tolerance: 1e-8, step_size: 1.0 },
    states: &[X],
    dependencies: &[],
    event_indicators: 0,
    internal_slots: (0, 0, 0),
};

#[derive(Default)]
struct Growth;

impl Model for Growth {
    fn instantiate(_: Option<&Path>) -> Result<Self, String> {
        Ok(Growth)
    }
    fn info(&self) -> &'static ModelInfo {
        &GROWTH
    }
    fn check(&self, _: &Store) -> Result<(), String> {
        Ok(())
    }
    fn initial_state(&self, _: &Store, x: &mut [f64]) -> Result<(), String> {
        x[0] = 1.0;
        Ok(())
    }
    fn derivatives(&self, _: &Store, _: f64, x: &[f64], dx: &mut [f64]) {
        dx[0] = x[0];
    }
    fn calculate_values(&self, s: &mut Store, _: f64, x: &[f64]) {
        s.reals[X as usize] = x[0];
        s.reals[DER_X as usize] = x[0];
        s.reals[Y as usize] = GAIN * x[0];
    }
    fn linear_form(&self, _: &Store, form: &mut LinearForm) -> bool {
        form.a[(0, 0)] = 1.0;
        form.b[0] = 0.0;
        true
    }
}

/// Steps of 1 s until one is refused; the refusal, the time, the state and `y` after it.
fn run_until_refused(mut s: Slave<Growth>) -> (Status, String, f64, u64, u64) {
    s.setup_experiment(None, 0.0, None).unwrap();
    s.enter_initialization_mode().unwrap();
    s.exit_initialization_mode().unwrap();
    for k in 0..30 {
        let before = s.continuous_state()[0];
        if let Err(e) = s.do_step(k as f64, 1.0) {
            assert_eq!(s.continuous_state()[0].to_bits(), before.to_bits(), "the state is the step's start");
            let mut y = [0.0];
            s.get_real(&[Y], &mut y).unwrap();
            return (e.status, e.message, s.time(), s.continuous_state()[0].to_bits(), y[0].to_bits());
        }
    }
    panic!("no step refused");
}

#[test]
fn a_step_with_a_non_finite_output_is_undone_on_both_paths() {
    let quiet = run_until_refused(Slave::new("quiet", None, false));
    let sink: LogSink = Box::new(|_, _, _| {});
    let mut logging = Slave::new("logging", Some(sink), true);
    logging.set_debug_logging(true, &["logSolver"]).unwrap(); // always the general path
    let general = run_until_refused(logging);
    assert_eq!(quiet, general);
    let (status, message, time, x, y) = quiet;
    assert_eq!(status, Status::Discard);
    assert!(message.contains("\"y\" would be inf"), "{message}");
    assert_eq!(time, 19.0);
    let x = f64::from_bits(x);
    assert!((x / 19f64.exp() - 1.0).abs() < 1e-12, "x(19) = {x}");
    assert_eq!(f64::from_bits(y), GAIN * x, "y at the step's start");
}
