//! A [`BoxedModel`] answers every method as the model in it does, the ones with defaults
//! included: a model that overrides each method with an answer no default gives, called
//! directly and through the box.

use std::cell::RefCell;
use std::path::Path;

use nalgebra::DMatrix;

use super::*;
use crate::variables::{Causality, DefaultExperiment, Variability, Variable};

const VARIABLES: [Variable; 2] = [
    Variable::real("x", 0, Causality::Local, Variability::Continuous, "", ""),
    Variable::real("der(x)", 1, Causality::Local, Variability::Continuous, "", "").derivative_of(0),
];

static INFO: ModelInfo = ModelInfo {
    model_name: "Marked",
    model_identifier: "Marked",
    guid: "{marked}",
    description: "",
    author: "",
    version: "",
    variables: &VARIABLES,
    units: &[],
    default_experiment: DefaultExperiment { start_time: 0.0, stop_time: 1.0, tolerance: 1e-8, step_size: 0.1 },
    states: &[0],
    dependencies: &[],
    event_indicators: 1,
    internal_slots: (0, 0, 0),
};

/// Every method writes or returns something of its own, and records its name.
#[derive(Default)]
struct Marked {
    calls: RefCell<Vec<&'static str>>,
}

impl Marked {
    fn called(&self, name: &'static str) {
        self.calls.borrow_mut().push(name);
    }
}

impl Model for Marked {
    fn instantiate(_: Option<&Path>) -> Result<Self, String> {
        Ok(Marked::default())
    }
    fn info(&self) -> &'static ModelInfo {
        self.called("info");
        &INFO
    }
    fn check(&self, _: &Store) -> Result<(), String> {
        self.called("check");
        Err("check".into())
    }
    fn initial_state(&self, _: &Store, x: &mut [f64]) -> Result<(), String> {
        self.called("initial_state");
        x[0] = 2.0;
        Err("initial_state".into())
    }
    fn derivatives(&self, _: &Store, t: f64, x: &[f64], dx: &mut [f64]) {
        self.called("derivatives");
        dx[0] = t + x[0];
    }
    fn calculate_values(&self, store: &mut Store, t: f64, _: &[f64]) {
        self.called("calculate_values");
        store.reals[1] = t;
    }
    fn origin(&self, vr: u32) -> Option<&'static str> {
        self.called("origin");
        (vr == 1).then_some("origin")
    }
    fn check_assertions(&self, _: &Store, _: f64, warn: &mut dyn FnMut(&str)) -> Result<(), String> {
        self.called("check_assertions");
        warn("warned");
        Err("check_assertions".into())
    }
    fn has_assertions(&self) -> bool {
        self.called("has_assertions");
        true
    }
    fn linear_form(&self, _: &Store, form: &mut LinearForm) -> bool {
        self.called("linear_form");
        form.a[(0, 0)] = -3.0;
        true
    }
    fn jacobian(&self, _: &Store, _: f64, _: &[f64], jac: &mut DMatrix<f64>) -> bool {
        self.called("jacobian");
        jac[(0, 0)] = 4.0;
        true
    }
    fn is_stiff(&self, _: &Store) -> bool {
        self.called("is_stiff");
        true
    }
    fn directional_derivative(&self, _: &Store, _: f64, _: &[f64], dx: &[f64], _: &[f64], d_out: &mut [f64]) -> bool {
        self.called("directional_derivative");
        d_out[0] = dx[0];
        true
    }
    fn event_indicators(&self, _: &Store, t: f64, _: &[f64], z: &mut [f64]) {
        self.called("event_indicators");
        z[0] = t - 0.5;
    }
    fn next_time_event(&self, _: &Store, t: f64) -> Option<f64> {
        self.called("next_time_event");
        Some(t + 1.0)
    }
    fn initial_update(&self, _: &mut Store, _: f64, x: &mut [f64]) -> Result<(), String> {
        self.called("initial_update");
        x[0] = 5.0;
        Err("initial_update".into())
    }
    fn has_discrete_states(&self) -> bool {
        self.called("has_discrete_states");
        true
    }
    fn event_update(&self, _: &mut Store, _: f64, x: &mut [f64]) -> Result<EventUpdate, String> {
        self.called("event_update");
        x[0] = 6.0;
        Ok(EventUpdate { states_changed: true, iterate: true, terminate: true, reason: Some("event_update") })
    }
}

/// Calls every method of `model` and returns what each gave, as text.
fn answers(model: &dyn Model) -> Vec<String> {
    let mut store = Store::with_start_values(&INFO);
    let mut x = [1.0];
    let mut dx = [0.0];
    let mut out = Vec::new();
    out.push(format!("{:?}", model.info().model_name));
    out.push(format!("{:?}", model.check(&store)));
    out.push(format!("{:?} {x:?}", model.initial_state(&store, &mut x)));
    model.derivatives(&store, 0.25, &x, &mut dx);
    out.push(format!("{dx:?}"));
    model.calculate_values(&mut store, 0.75, &x);
    out.push(format!("{:?}", store.reals));
    out.push(format!("{:?}", model.origin(1)));
    let mut warnings = Vec::new();
    out.push(format!("{:?} {warnings:?}", model.check_assertions(&store, 0.0, &mut |w| warnings.push(w.to_owned()))));
    out.push(format!("{}", model.has_assertions()));
    let mut form = LinearForm::zeros(1);
    out.push(format!("{} {}", model.linear_form(&store, &mut form), form.a));
    let mut jac = DMatrix::zeros(1, 1);
    out.push(format!("{} {jac}", model.jacobian(&store, 0.0, &x, &mut jac)));
    out.push(format!("{}", model.is_stiff(&store)));
    let mut d_out = [0.0; 2];
    out.push(format!("{} {d_out:?}", model.directional_derivative(&store, 0.0, &x, &[7.0], &[0.0; 2], &mut d_out)));
    let mut z = [0.0];
    model.event_indicators(&store, 2.0, &x, &mut z);
    out.push(format!("{z:?}"));
    out.push(format!("{:?}", model.next_time_event(&store, 1.0)));
    out.push(format!("{:?} {x:?}", model.initial_update(&mut store, 0.0, &mut x)));
    out.push(format!("{}", model.has_discrete_states()));
    out.push(format!("{:?} {x:?}", model.event_update(&mut store, 0.0, &mut x)));
    out
}

#[test]
fn a_boxed_model_answers_every_method_as_its_model_does() {
    let direct = Marked::default();
    let expected = answers(&direct);
    let boxed: BoxedModel = Box::<Marked>::default();
    // Through `Model for BoxedModel`, as the runtime calls it.
    assert_eq!(answers(&boxed), expected);

    // Not one answer is a default's: each method of `Marked` was reached, in order.
    let names = direct.calls.borrow().clone();
    assert_eq!(names.len(), 17, "{names:?}");
    let mut distinct = names.clone();
    distinct.sort();
    distinct.dedup();
    assert_eq!(distinct.len(), 17, "{names:?}");
}

#[test]
fn a_boxed_model_is_made_by_its_factory_not_by_instantiate() {
    let factory: Factory = |resources| Marked::instantiate(resources).map(|m| Box::new(m) as BoxedModel);
    assert_eq!(factory(None).unwrap().info().model_identifier, "Marked");
    assert!(BoxedModel::instantiate(None).is_err());
}
