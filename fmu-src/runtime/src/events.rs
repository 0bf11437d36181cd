//! State and time events inside `fmi2DoStep`.
//!
//! This module owns event handling within a communication step: detecting that an event
//! indicator changed its domain, locating the crossing, the event iteration at the event
//! instant, the guards that bound it, and the restart of the integration afterwards.
//!
//! **Detection.** An event indicator `zᵢ(t, x)` ([`Model::event_indicators`]) is in one of two
//! domains, `zᵢ > 0` or `zᵢ ≤ 0`; a state event happens when it passes from one to the other
//! (FMI 2.0, section 3.1). The indicators are evaluated at the start of the step and after
//! every accepted internal step of the integrator: of Dormand–Prince and Rodas as they choose
//! their steps, of the exact stepper on [`EXACT_SAMPLES`] equal sub-intervals of the
//! communication step. A domain change between two evaluations is an event in between; an
//! indicator that leaves its domain and comes back between two evaluations is not seen (the
//! limitation every event-locating integrator has).
//!
//! **Location.** Within the step `[a, b]` in which a domain changed, the state comes from the
//! integrator's continuous extension (Dormand–Prince's of order 4 and Rodas's, see
//! [`crate::solver`]) or, for the exact stepper, from an exact step of any length. The crossing
//! is bracketed and the bracket shrunk by the Illinois variant of regula falsi (M. Dowell,
//! P. Jarratt, "A modified regula falsi method for computing the root of an equation", BIT 11
//! (1971) 168–174): a secant point between the ends, the value at an end kept twice in a row
//! halved, and a bisection whenever two iterations did not halve the bracket. Every probe checks
//! all indicators, so the bracket always ends at the earliest domain change found. The result
//! is the right end of the final bracket, at most [`EVENT_TIME_TOLERANCE`] (or 4 ulp of the
//! time, if larger) after the crossing, where the indicator is already in its new domain.
//!
//! **Handling.** At the event time the runtime calls [`Model::event_update`] again while it
//! answers `iterate`, at most [`MAX_EVENT_ITERATIONS`] times; then asks the model again for its
//! linear form (discrete variables may have changed it), forgets the integrators' step-size
//! memory, takes the indicators after the event as the new reference domains, and integrates on
//! to the end of the communication step. Time events ([`Model::next_time_event`]) end an
//! internal step exactly at the time the model gave, and `event_update` receives that time.
//!
//! **Failure.** More than [`MAX_EVENTS_PER_STEP`] events in one communication step (chattering,
//! or the accumulating impacts of a Zeno model), more iterations than allowed, or an
//! `Err` from `event_update` stop the step at the event time before the update, with the state
//! and variables as they were there: `fmi2DoStep` returns `fmi2Discard` with a message and
//! `fmi2LastSuccessfulTime` at the event. When the model asks to terminate, the step ends at
//! the event with the update applied, `fmi2GetBooleanStatus(fmi2Terminated)` answers true and
//! `fmi2DoStep` returns `fmi2Discard` (FMI 2.0, section 4.2.3).

use crate::logging::Category;
use crate::model::Model;
use crate::slave::{Integrator, Slave, StepWork};
use crate::input_derivatives::Ramp;
use crate::solver::{Deadline, Halt, SolverError, Stats};

/// Events (state and time) allowed in one communication step.
pub const MAX_EVENTS_PER_STEP: usize = 1000;
/// Calls of [`Model::event_update`] allowed at one event instant.
pub const MAX_EVENT_ITERATIONS: usize = 100;
/// Width (s) to which the bracket of a crossing is shrunk (or 4 ulp of the time, if larger).
pub const EVENT_TIME_TOLERANCE: f64 = 1e-12;
/// Sub-intervals of a communication step on which the exact stepper evaluates the indicators.
pub const EXACT_SAMPLES: usize = 8;
/// Probes of the root finder before it settles for the bracket it has.
const MAX_ROOT_ITERATIONS: usize = 200;

/// Why a step with events stopped short of its end.
#[derive(Debug, Clone, PartialEq)]
pub enum StepFailure {
    /// The integrator failed.
    Solver(SolverError),
    /// More than [`MAX_EVENTS_PER_STEP`] events in the step.
    TooManyEvents { time: f64, events: usize },
    /// `event_update` still asked to iterate after [`MAX_EVENT_ITERATIONS`] calls.
    EventIteration { time: f64, iterations: usize },
    /// `event_update` rejected the event.
    Model { time: f64, message: String },
    /// The model asked to end the simulation at this time.
    Terminated { time: f64 },
}

impl StepFailure {
    /// The time the state was left at (`fmi2LastSuccessfulTime`).
    pub fn time(&self) -> f64 {
        match *self {
            StepFailure::Solver(e) => e.time(),
            StepFailure::TooManyEvents { time, .. }
            | StepFailure::EventIteration { time, .. }
            | StepFailure::Model { time, .. }
            | StepFailure::Terminated { time } => time,
        }
    }
}

impl std::fmt::Display for StepFailure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            StepFailure::Solver(e) => write!(f, "{e}"),
            StepFailure::TooManyEvents { time, events } => write!(
                f,
                "more than {events} events in one communication step (chattering or accumulating events?) at t = {time} s"
            ),
            StepFailure::EventIteration { time, iterations } => write!(
                f,
                "the event iteration at t = {time} s did not settle after {iterations} updates"
            ),
            StepFailure::Model { time, message } => write!(f, "the event update at t = {time} s failed: {message}"),
            StepFailure::Terminated { time } => write!(f, "the model terminated the simulation at t = {time} s"),
        }
    }
}

impl From<SolverError> for StepFailure {
    fn from(e: SolverError) -> StepFailure {
        StepFailure::Solver(e)
    }
}

/// The per-instance event data: whether the model terminated, and scratch space.
#[derive(Debug, Clone, Default)]
pub(crate) struct EventState {
    /// The model asked to terminate (`fmi2Terminated`).
    pub(crate) terminated: bool,
    /// Indicators at the start of the current internal step (the reference domains).
    z_ref: Vec<f64>,
    /// Indicators at its end.
    z_new: Vec<f64>,
    /// Indicators at a probe of the root finder.
    z_probe: Vec<f64>,
    /// State at the start of the current internal step (for exact steps of any length).
    x_start: Vec<f64>,
    x_probe: Vec<f64>,
}

/// Which integrator took the internal step in which a crossing is located.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Stepper {
    Exact,
    Explicit,
    Implicit,
}

/// How an internal integration ended.
enum Advance {
    /// At the end of the segment.
    Reached,
    /// An indicator changed its domain in the internal step `[a, b]`; the state is at `b`.
    Crossing { stepper: Stepper, a: f64, b: f64 },
    /// Dormand–Prince found the problem stiff at this time; the state is there.
    Stiff(f64),
}

fn domain(z: f64) -> bool {
    z > 0.0
}

fn first_change(reference: &[f64], z: &[f64]) -> Option<usize> {
    reference.iter().zip(z).position(|(&r, &v)| domain(r) != domain(v))
}

/// A stretch of time too short to integrate (below what the integrators can resolve).
fn negligible(t: f64, step: f64) -> f64 {
    64.0 * f64::EPSILON * t.abs().max(step)
}

/// The work of a step, summed over the integrations between events.
#[derive(Default)]
struct Work {
    explicit: Option<Stats>,
    implicit: Option<Stats>,
    exact: bool,
    /// Rounds of the event loop and exact sub-intervals so far, and the wall-clock limit they
    /// are held to (the same bounded work as the integrators', `crate::solver`).
    rounds: usize,
    deadline: Deadline,
}

impl Work {
    /// Counts one more round of work; `Err` when the call has used up its time.
    fn round(&mut self, time: f64, limit: std::time::Duration) -> Result<(), StepFailure> {
        self.rounds += 1;
        self.deadline.check(self.rounds, time, limit).map_err(StepFailure::Solver)
    }
}

impl<M: Model> Slave<M> {
    /// Integrates from `t` to `end` (a step of length `step`) as [`Slave::integrate`] does,
    /// handling the model's state and time events on the way (see the module documentation).
    /// A model without indicators and time events goes straight to [`Slave::integrate`].
    pub(crate) fn integrate_with_events(&mut self, t: f64, end: f64, step: f64, ramp: Option<&Ramp>) -> (Result<StepWork, StepFailure>, Option<f64>) {
        let indicators = self.model.info().event_indicators;
        let time_event = self.model.next_time_event(&self.store, t).is_some_and(|te| te <= end);
        if indicators == 0 && !time_event {
            let (outcome, switched) = self.integrate(t, end, step, ramp);
            return (outcome.map_err(StepFailure::Solver), switched);
        }
        if ramp.is_some() {
            let message = "input derivatives over a step with events are not supported: the inputs are held".to_owned();
            return (Err(StepFailure::Model { time: t, message }), None);
        }
        let mut switched = None;
        let outcome = self.step_with_events(t, end, step, &mut switched);
        (outcome, switched)
    }

    fn step_with_events(&mut self, t: f64, end: f64, step: f64, switched: &mut Option<f64>) -> Result<StepWork, StepFailure> {
        self.settle_scale();
        let n_z = self.model.info().event_indicators;
        let n = self.x.len();
        let ev = &mut self.events;
        for v in [&mut ev.z_ref, &mut ev.z_new, &mut ev.z_probe] {
            v.resize(n_z, 0.0);
        }
        ev.x_start.resize(n, 0.0);
        ev.x_probe.resize(n, 0.0);
        self.model.event_indicators(&self.store, t, &self.x, &mut self.events.z_ref);
        let mut work = Work::default();
        let mut now = t;
        let mut events = 0;
        while end - now > negligible(end, step) {
            work.round(now, self.dopri5.max_duration)?;
            // A time event due at `now` (the step before ended within rounding short of it) is
            // handled at once.
            let time_event = self.model.next_time_event(&self.store, now).filter(|&te| te <= end).map(|te| te.max(now));
            let segment_end = time_event.unwrap_or(end);
            let event_time = match self.advance(now, segment_end, step, &mut work, switched)? {
                Advance::Stiff(at) => {
                    now = at;
                    continue;
                }
                Advance::Reached => {
                    now = segment_end;
                    match time_event {
                        Some(te) => {
                            self.debug(Category::Solver, || format!("time event at t = {te} s"));
                            te
                        }
                        None => break,
                    }
                }
                Advance::Crossing { stepper, a, b } => {
                    let (te, indicator) = self.locate(stepper, a, b);
                    self.debug(Category::Solver, || format!(
                        "state event at t = {te} s: event indicator {indicator} changed its domain in the internal step {a} -> {b}"));
                    now = te;
                    te
                }
            };
            if events == MAX_EVENTS_PER_STEP {
                return Err(StepFailure::TooManyEvents { time: event_time, events });
            }
            events += 1;
            self.handle_event(event_time)?;
        }
        Ok(match (*switched, work.explicit, work.implicit) {
            (Some(at), explicit, implicit) => {
                StepWork::Switched { explicit: explicit.unwrap_or_default(), at, implicit: implicit.unwrap_or_default() }
            }
            (None, _, Some(implicit)) => StepWork::Implicit(implicit),
            (None, Some(explicit), None) => StepWork::Explicit(explicit),
            (None, None, None) if work.exact => StepWork::Exact,
            (None, None, None) => StepWork::Nothing,
        })
    }

    /// Integrates from `t0` towards `t1` with the integrator of the module rule in
    /// [`crate::slave`], evaluating the indicators after every internal step; stops at the
    /// first domain change.
    fn advance(&mut self, t0: f64, t1: f64, step: f64, work: &mut Work, switched: &mut Option<f64>) -> Result<Advance, StepFailure> {
        if t1 - t0 <= negligible(t1, step) {
            return Ok(Advance::Reached);
        }
        if self.form_is_linear || self.x.is_empty() {
            work.exact = true;
            return self.advance_exactly(t0, t1, step, work);
        }
        let implicit = match self.integrator {
            Integrator::RungeKutta => false,
            Integrator::Implicit => true,
            Integrator::Automatic => self.model_says_stiff || self.stiff_since.is_some() || switched.is_some(),
        };
        let watch = self.integrator == Integrator::Automatic;
        let Slave { model, store, x, dopri5, rodas, events, .. } = self;
        let (model, store) = (&*model, &*store);
        let f = |t: f64, x: &[f64], dx: &mut [f64]| model.derivatives(store, t, x, dx);
        let EventState { z_ref, z_new, .. } = events;
        let observe = |t: f64, x: &[f64]| {
            model.event_indicators(store, t, x, z_new);
            let changed = first_change(z_ref, z_new).is_some();
            if !changed {
                z_ref.copy_from_slice(z_new);
            }
            changed
        };
        let (stats, halt, stepper, start) = if implicit {
            let jacobian = |t: f64, x: &[f64], jac: &mut nalgebra::DMatrix<f64>| model.jacobian(store, t, x, jac);
            let (stats, halt) = rodas.integrate_observed(f, jacobian, t0, t1, x, observe)?;
            (stats, halt, Stepper::Implicit, rodas.dense_start())
        } else {
            let (stats, halt) = dopri5.integrate_observed(f, t0, t1, x, watch, observe)?;
            (stats, halt, Stepper::Explicit, dopri5.dense_start())
        };
        let total = if implicit { &mut work.implicit } else { &mut work.explicit };
        *total.get_or_insert_with(Stats::default) += stats;
        Ok(match halt {
            Halt::End => Advance::Reached,
            Halt::Stiff(at) => {
                *switched = Some(at);
                Advance::Stiff(at)
            }
            Halt::Observed(b) => Advance::Crossing { stepper, a: start, b },
        })
    }

    /// The exact stepper on the sub-intervals of [`EXACT_SAMPLES`] per communication step.
    fn advance_exactly(&mut self, t0: f64, t1: f64, step: f64, work: &mut Work) -> Result<Advance, StepFailure> {
        let sample = step / EXACT_SAMPLES as f64;
        let mut a = t0;
        while a < t1 {
            work.round(a, self.dopri5.max_duration)?;
            let mut b = (a + sample).min(t1);
            if t1 - b <= negligible(t1, step) {
                b = t1;
            }
            if b <= a {
                // The sub-interval vanished in rounding: no progress can be made.
                return Err(StepFailure::Solver(SolverError::StepSizeTooSmall { time: a, step: sample }));
            }
            self.events.x_start.copy_from_slice(&self.x);
            if !self.x.is_empty() {
                self.exact.step(&self.form, &mut self.x, b - a, a)?;
            }
            self.model.event_indicators(&self.store, b, &self.x, &mut self.events.z_new);
            if first_change(&self.events.z_ref, &self.events.z_new).is_some() {
                return Ok(Advance::Crossing { stepper: Stepper::Exact, a, b });
            }
            self.events.z_ref.copy_from_slice(&self.events.z_new);
            a = b;
        }
        Ok(Advance::Reached)
    }

    /// The state at `t` inside the internal step `[start, ·]` just taken by `stepper`, into
    /// `events.x_probe`.
    fn state_at(&mut self, stepper: Stepper, start: f64, t: f64) -> Result<(), SolverError> {
        let out = &mut self.events.x_probe;
        match stepper {
            Stepper::Explicit => self.dopri5.dense_output(t, out),
            Stepper::Implicit => self.rodas.dense_output(t, out),
            Stepper::Exact => {
                out.copy_from_slice(&self.events.x_start);
                if !out.is_empty() && t > start {
                    self.exact.step(&self.form, out, t - start, start)?;
                }
            }
        }
        Ok(())
    }

    /// Locates the earliest domain change in `[a, b]` (indicators `z_ref` at `a`, `z_new` at
    /// `b`) by the Illinois method; leaves the state at the returned time, the right end of the
    /// final bracket, and returns it with the index of the indicator that changed there.
    fn locate(&mut self, stepper: Stepper, a: f64, b: f64) -> (f64, usize) {
        let ev = &mut self.events;
        let mut target = first_change(&ev.z_ref, &ev.z_new).expect("a domain changed");
        let reference = ev.z_ref.clone();
        let mut z_a = ev.z_ref.clone();
        let mut z_b = ev.z_new.clone();
        let mut x_b = self.x.clone();
        let start = a;
        let (mut a, mut b) = (a, b);
        let (mut fa, mut fb) = (z_a[target], z_b[target]);
        // Which end was kept by the last iteration (Illinois), and the bracket widths before.
        let mut kept_a: Option<bool> = None;
        let mut widths = [f64::INFINITY; 2];
        for _ in 0..MAX_ROOT_ITERATIONS {
            let tol = EVENT_TIME_TOLERANCE.max(4.0 * f64::EPSILON * b.abs());
            let width = b - a;
            if width <= tol {
                break;
            }
            let slow = width > 0.5 * widths[0];
            widths = [widths[1], width];
            let secant = b - fb * (b - a) / (fb - fa);
            let mut c = if !slow && secant.is_finite() && secant > a && secant < b { secant } else { 0.5 * (a + b) };
            c = c.clamp(a + 0.25 * tol, b - 0.25 * tol);
            if self.state_at(stepper, start, c).is_err() {
                break; // an exact step that cannot be evaluated: settle for the bracket
            }
            let ev = &mut self.events;
            self.model.event_indicators(&self.store, c, &ev.x_probe, &mut ev.z_probe);
            match first_change(&reference, &ev.z_probe) {
                None => {
                    a = c;
                    z_a.copy_from_slice(&ev.z_probe);
                    fa = z_a[target];
                    if kept_a == Some(false) {
                        fb *= 0.5;
                    }
                    kept_a = Some(false);
                }
                Some(changed) => {
                    b = c;
                    z_b.copy_from_slice(&ev.z_probe);
                    x_b.copy_from_slice(&ev.x_probe);
                    if domain(z_b[target]) == domain(reference[target]) {
                        // Another indicator changed before this one: follow it.
                        target = changed;
                        (fa, fb) = (z_a[target], z_b[target]);
                        kept_a = None;
                    } else {
                        fb = z_b[target];
                        if kept_a == Some(true) {
                            fa *= 0.5;
                        }
                        kept_a = Some(true);
                    }
                }
            }
        }
        self.x.copy_from_slice(&x_b);
        (b, target)
    }

    /// The event iteration at `t` and the restart after it.
    pub(crate) fn handle_event(&mut self, t: f64) -> Result<(), StepFailure> {
        let (store, x) = (self.store.clone(), self.x.clone());
        let mut iterations = 0;
        loop {
            iterations += 1;
            match self.model.event_update(&mut self.store, t, &mut self.x) {
                Err(message) => {
                    (self.store, self.x) = (store, x);
                    return Err(StepFailure::Model { time: t, message });
                }
                Ok(update) if update.terminate => {
                    if let Some(reason) = update.reason {
                        self.logger.log(crate::Status::Warning, Category::StatusWarning, &format!("fmi2DoStep: at t = {t} the model terminates the simulation: {reason}"));
                    }
                    self.events.terminated = true;
                    self.form_valid = false;
                    return Err(StepFailure::Terminated { time: t });
                }
                Ok(update) if !update.iterate => break,
                Ok(_) if iterations == MAX_EVENT_ITERATIONS => {
                    (self.store, self.x) = (store, x);
                    return Err(StepFailure::EventIteration { time: t, iterations });
                }
                Ok(_) => {}
            }
        }
        // Discrete variables may have changed the equations: ask for the form again.
        self.ask_for_form();
        self.dopri5.restart();
        self.rodas.restart();
        self.model.event_indicators(&self.store, t, &self.x, &mut self.events.z_ref);
        Ok(())
    }
}
