//! FMI 2.0 Model Exchange on a [`Slave`]: the host integrates, the instance evaluates.
//!
//! An instance made for Model Exchange (`fmuType = fmi2ModelExchange`) never integrates: the
//! host's solver owns the time and the continuous state and hands them to the instance with
//! `fmi2SetTime` and `fmi2SetContinuousStates`; the instance answers with the state derivatives
//! ([`Model::derivatives`]), the event indicators ([`Model::event_indicators`]) and, through
//! `fmi2GetReal`, every calculated variable at that time and state ([`Model::calculate_values`]).
//! This module owns those functions and the event handling of FMI 2.0 chapter 3:
//!
//! - after `fmi2ExitInitializationMode` the instance is in Event Mode; `fmi2NewDiscreteStates`
//!   runs [`Model::event_update`] (on copies of the store and the state, so a failing update
//!   changes nothing) and reports the next time event ([`Model::next_time_event`]);
//! - event iteration at one instant is bounded: after [`MAX_EVENT_ITERATIONS`] updates that all
//!   asked for another one, `fmi2NewDiscreteStates` answers `fmi2Error`; and
//!   `fmi2EnterContinuousTimeMode` is refused while the last update asked for another;
//! - the runtime has no step events, so `fmi2CompletedIntegratorStep` never asks for Event Mode;
//!   state events are found by the host from sign changes of the event indicators, time events
//!   from `nextEventTime`.
//!
//! Bad input follows the house rule of the runtime: array lengths other than the model's counts,
//! NaN or infinite states or time get `fmi2Error` with a message naming the function and the
//! value, and change nothing. A derivative or event indicator the model evaluates to NaN or
//! infinity gets `fmi2Discard` (FMI 2.0, section 2.1.3, allows it for `fmi2GetDerivatives` and
//! `fmi2GetEventIndicators`: the host is to retry with a smaller step), with a message naming
//! the variable; nothing is written to the host's array then.

use crate::logging::{Category, LogSink};
use crate::model::Model;
use crate::slave::{FmiResult, Slave};
use crate::state_machine::{Call, Interface, State};
use crate::variables::{Causality, Type, Variability, Variable};
use crate::Status;

/// Updates at one event instant that may all ask for another (`newDiscreteStatesNeeded`)
/// before `fmi2NewDiscreteStates` gives up with `fmi2Error`.
pub const MAX_EVENT_ITERATIONS: usize = 100;

/// The event iteration in progress at the current instant.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub(crate) struct EventIteration {
    /// Consecutive updates at this instant that asked for another.
    pub(crate) updates: usize,
    /// The last `fmi2NewDiscreteStates` answered `newDiscreteStatesNeeded = fmi2True`.
    pub(crate) pending: bool,
}

/// The answer of `fmi2NewDiscreteStates` (the Rust form of `fmi2EventInfo`).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct EventInfo {
    pub new_discrete_states_needed: bool,
    pub terminate_simulation: bool,
    /// Always `false`: nominals are static on this runtime.
    pub nominals_of_continuous_states_changed: bool,
    pub values_of_continuous_states_changed: bool,
    /// The next time event, strictly after the current time.
    pub next_event_time: Option<f64>,
}

/// The answer of `fmi2CompletedIntegratorStep`.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct IntegratorStepOutcome {
    pub enter_event_mode: bool,
    pub terminate_simulation: bool,
}

/// FMI 2.0 lets a host set, in Continuous-Time Mode, only inputs of continuous variability
/// (section 3.2.3, the footnote of `fmi2SetReal` in that mode).
pub(crate) fn settable_in_continuous_time_mode(v: &Variable) -> bool {
    v.causality == Causality::Input && v.variability == Variability::Continuous
}

impl<M: Model> Slave<M> {
    /// `fmi2Instantiate` for either interface: an instance of `model` in state `Instantiated`.
    pub fn with_interface(
        model: M,
        interface: Interface,
        instance_name: &str,
        sink: Option<LogSink>,
        logging_on: bool,
    ) -> Slave<M> {
        let mut slave = Slave::with_model(model, instance_name, sink, logging_on);
        slave.interface = interface;
        slave
    }

    /// The interface this instance was instantiated for.
    pub fn interface(&self) -> Interface {
        self.interface
    }

    /// Checks parameters and inputs that changed since they were last checked.
    fn check_changed_inputs(&mut self, call: Call) -> FmiResult {
        if self.inputs_changed {
            if let Err(why) = self.model.check(&self.store) {
                return Err(self.error(call, why));
            }
            self.inputs_changed = false;
        }
        Ok(())
    }

    /// Rejects an array whose length is not the model's count of `what`.
    fn check_length(&mut self, call: Call, argument: &str, given: usize, expected: usize, what: &str) -> FmiResult {
        if given == expected {
            Ok(())
        } else {
            Err(self.error(call, format!("{argument} = {given}, but the model has {expected} {what}")))
        }
    }

    /// The name of continuous state `i`.
    fn state_name(&self, i: usize) -> &'static str {
        let vr = self.model.info().states[i];
        self.model.info().real(vr).map_or("?", |v| v.name)
    }

    /// The name of the derivative of continuous state `i` (the variable declared as its
    /// derivative, or `der(state)` when the model declares none).
    fn derivative_name(&self, i: usize) -> String {
        let info = self.model.info();
        let state = info.states[i];
        info.variables
            .iter()
            .find(|v| matches!(v.ty, Type::Real { derivative_of: Some(s), .. } if s == state))
            .map_or_else(|| format!("der({})", self.state_name(i)), |v| v.name.to_owned())
    }

    /// `fmi2EnterEventMode`: time stands still; a new event iteration begins.
    pub fn enter_event_mode(&mut self) -> FmiResult {
        self.check_state(Call::EnterEventMode)?;
        self.debug(Category::Calls, || "fmi2EnterEventMode".into());
        self.event_iteration = Default::default();
        self.state = State::EventMode;
        Ok(())
    }

    /// `fmi2NewDiscreteStates`: one update of the discrete variables at the current time.
    pub fn new_discrete_states(&mut self) -> FmiResult<EventInfo> {
        let call = Call::NewDiscreteStates;
        self.check_state(call)?;
        self.check_changed_inputs(call)?;
        let t = self.time;
        if self.event_iteration.updates >= MAX_EVENT_ITERATIONS {
            return Err(self.error(call, format!(
                "the event iteration at t = {t} did not settle: {MAX_EVENT_ITERATIONS} updates in a row asked for another")));
        }
        let (mut store, mut x) = (self.store.clone(), self.x.clone());
        let update = match self.model.event_update(&mut store, t, &mut x) {
            Ok(update) => update,
            Err(why) => return Err(self.error(call, why)),
        };
        if let Some(i) = x.iter().position(|v| !v.is_finite()) {
            let (name, value) = (self.state_name(i), x[i]);
            return Err(self.error(call, format!("the event update at t = {t} set state \"{name}\" to {value}")));
        }
        if let (true, Some(reason)) = (update.terminate, update.reason) {
            self.logger.log(Status::Warning, Category::StatusWarning, &format!("fmi2NewDiscreteStates: at t = {t} the model terminates the simulation: {reason}"));
        }
        let next_event_time = self.model.next_time_event(&store, t);
        if let Some(next) = next_event_time {
            if !(next.is_finite() && next > t) {
                return Err(self.error(call, format!("the model's next time event {next} is not a finite time after t = {t}")));
            }
        }
        self.store = store;
        self.x = x;
        self.values_stale = true;
        self.form_valid = false;
        self.event_iteration.pending = update.iterate;
        self.event_iteration.updates = if update.iterate { self.event_iteration.updates + 1 } else { 0 };
        let info = EventInfo {
            new_discrete_states_needed: update.iterate,
            terminate_simulation: update.terminate,
            nominals_of_continuous_states_changed: false,
            values_of_continuous_states_changed: update.states_changed,
            next_event_time,
        };
        self.debug(Category::Calls, || format!("fmi2NewDiscreteStates at t = {t}: {info:?}"));
        Ok(info)
    }

    /// `fmi2EnterContinuousTimeMode`, once the event iteration has settled.
    pub fn enter_continuous_time_mode(&mut self) -> FmiResult {
        let call = Call::EnterContinuousTimeMode;
        self.check_state(call)?;
        if self.event_iteration.pending {
            return Err(self.error(call, "the event iteration is not finished: the last fmi2NewDiscreteStates \
                returned newDiscreteStatesNeeded = fmi2True, so call it again first"));
        }
        self.debug(Category::Calls, || "fmi2EnterContinuousTimeMode".into());
        self.state = State::ContinuousTimeMode;
        Ok(())
    }

    /// `fmi2CompletedIntegratorStep`: models on this runtime have no step events and never ask
    /// to terminate between events.
    pub fn completed_integrator_step(&mut self, no_set_fmu_state_prior: bool) -> FmiResult<IntegratorStepOutcome> {
        let call = Call::CompletedIntegratorStep;
        self.check_state(call)?;
        let t = self.time;
        self.debug(Category::Calls, || format!(
            "fmi2CompletedIntegratorStep(noSetFMUStatePriorToCurrentPoint={no_set_fmu_state_prior}) at t = {t}"));
        // The model's assertions at each accepted integrator step.
        if self.model.has_assertions() {
            self.refresh(call)?;
            if let Err(message) = self.assertions(call, t) {
                self.state = State::Error;
                return Err(self.error(call, format!("at t = {t}, {message}")));
            }
        }
        Ok(IntegratorStepOutcome::default())
    }

    /// `fmi2SetTime`.
    pub fn set_time(&mut self, time: f64) -> FmiResult {
        let call = Call::SetTime;
        self.check_state(call)?;
        if !time.is_finite() {
            return Err(self.error(call, format!("time {time} is not a finite number")));
        }
        if time != self.time {
            self.time = time;
            self.last_successful_time = time;
            self.values_stale = true;
        }
        Ok(())
    }

    /// `fmi2SetContinuousStates`: `x` in the order of `ModelInfo::states`, all finite.
    pub fn set_continuous_states(&mut self, x: &[f64]) -> FmiResult {
        let call = Call::SetContinuousStates;
        self.check_state(call)?;
        self.check_length(call, "nx", x.len(), self.x.len(), "continuous states")?;
        if let Some(i) = x.iter().position(|v| !v.is_finite()) {
            let (name, value) = (self.state_name(i), x[i]);
            return Err(self.error(call, format!("x[{i}] = {value} for state \"{name}\" is not a finite number")));
        }
        if self.x != x {
            self.x.copy_from_slice(x);
            self.values_stale = true;
        }
        Ok(())
    }

    /// `fmi2GetContinuousStates`. During initialization, the state the current parameters and
    /// start values give.
    pub fn get_continuous_states(&mut self, x: &mut [f64]) -> FmiResult {
        let call = Call::GetContinuousStates;
        self.check_state(call)?;
        self.check_length(call, "nx", x.len(), self.x.len(), "continuous states")?;
        self.refresh(call)?;
        x.copy_from_slice(&self.x);
        Ok(())
    }

    /// `fmi2GetNominalsOfContinuousStates`: the `nominal` attributes of the states (1 where none
    /// is declared).
    pub fn get_nominals_of_continuous_states(&mut self, nominals: &mut [f64]) -> FmiResult {
        let call = Call::GetNominalsOfContinuousStates;
        self.check_state(call)?;
        self.check_length(call, "nx", nominals.len(), self.x.len(), "continuous states")?;
        nominals.copy_from_slice(&self.model.info().state_nominals());
        Ok(())
    }

    /// `fmi2GetDerivatives` at the current time, state and inputs.
    pub fn get_derivatives(&mut self, dx: &mut [f64]) -> FmiResult {
        let call = Call::GetDerivatives;
        self.check_state(call)?;
        self.check_length(call, "nx", dx.len(), self.x.len(), "continuous states")?;
        self.check_changed_inputs(call)?;
        let mut derivatives = vec![0.0; self.x.len()];
        self.model.derivatives(&self.store, self.time, &self.x, &mut derivatives);
        if let Some(i) = derivatives.iter().position(|v| !v.is_finite()) {
            let (name, value, t) = (self.derivative_name(i), derivatives[i], self.time);
            return Err(self.fail(call, Status::Discard, format!(
                "the derivative \"{name}\" is {value} at t = {t} for the current state and inputs")));
        }
        dx.copy_from_slice(&derivatives);
        Ok(())
    }

    /// `fmi2GetEventIndicators` at the current time, state and inputs (during initialization,
    /// at the initial state the current values give).
    pub fn get_event_indicators(&mut self, z: &mut [f64]) -> FmiResult {
        let call = Call::GetEventIndicators;
        self.check_state(call)?;
        let expected = self.model.info().event_indicators;
        self.check_length(call, "ni", z.len(), expected, "event indicators")?;
        if expected == 0 {
            return Ok(());
        }
        self.refresh(call)?;
        self.check_changed_inputs(call)?;
        let mut indicators = vec![0.0; expected];
        self.model.event_indicators(&self.store, self.time, &self.x, &mut indicators);
        if let Some(i) = indicators.iter().position(|v| !v.is_finite()) {
            let (value, t) = (indicators[i], self.time);
            return Err(self.fail(call, Status::Discard, format!("event indicator {i} is {value} at t = {t}")));
        }
        z.copy_from_slice(&indicators);
        Ok(())
    }
}

#[cfg(test)]
mod tests;
