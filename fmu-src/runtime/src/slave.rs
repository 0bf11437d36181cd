//! One FMU instance (a co-simulation slave or a model-exchange instance) as a safe Rust type.
//!
//! [`Slave`] owns everything an instance is — the variable store, the continuous state, the
//! time, the experiment settings, the integrators and the logger — and implements each FMI 2.0
//! call as a method returning `Result`: setup, initialization and stepping here, the other
//! calls in modules of their own (`access`: `fmi2Get*`/`fmi2Set*`; `model_exchange`,
//! `fmu_state`, `directional`, `input_derivatives`, `events`). The C ABI (`abi`) is a thin
//! layer over it, and Rust tools use it directly. Every method first checks the state machine;
//! a rejected call logs why, returns [`FmiError`] and changes nothing.
//!
//! Integration of a communication step, inputs held constant over it. The integrator is the
//! instance's [`Integrator`]; the rule of [`Integrator::Automatic`] is:
//!
//! 1. when the model offers a [`LinearForm`] for the current parameters and inputs, the step is
//!    exact ([`ExactStepper`]);
//! 2. otherwise, when the model says it is stiff ([`Model::is_stiff`]) or this instance has been
//!    found stiff earlier in the run, the implicit Rosenbrock method RODAS ([`Rodas`]) runs;
//! 3. otherwise the Dormand–Prince pair ([`Dopri5`]) runs with Hairer's stiffness test. When the
//!    test fires (the step size held at the explicit method's stability boundary, `h·ϱ > 3.25`,
//!    on 15 steps), the instance switches to RODAS from that time on — for the rest of the step
//!    and of the run, until `fmi2Reset` or a new initialization — and says so under `logSolver`.
//!
//! Both error-controlled integrators use the experiment's tolerance as `rtol` and
//! `atolᵢ = rtol · sᵢ` per state, with `sᵢ` the state's declared `nominal` or, where it declares
//! none, the largest magnitude the state has had in the run (at least [`scale::FLOOR`]); the
//! rule and why are in [`crate::solver::scale`].
//!
//! `fmi2DoStep` of a Co-Simulation instance takes a short path (`mapped_step`) when only the
//! state moves: the host's time is the instance's (within `TIME_SLACK`), the end is finite and
//! not past the stop time, no input changed since the last step, the linear form is valid, and
//! there are no input ramps, event indicators, time events or solver log. The step is then the
//! exact stepper's cached product ([`ExactStepper::advance_mapped`]); anything else, and a map
//! that does not apply, takes the general path (`any_step`). Both end in the same
//! `complete_step`, so they give the same bits and refuse the same steps.

use crate::ffi::Status;
use crate::input_derivatives::{InputDerivatives, Ramp, RampedStore};
use crate::events::StepFailure;
use crate::finite::Snapshot;
use crate::logging::{Category, LogSink, Logger};
use crate::model::{LinearForm, Model};
use crate::solver::dopri5::Dopri5;
use crate::solver::exact::ExactStepper;
use crate::solver::rodas::Rodas;
use crate::solver::{scale, SolverError, Stats};
use crate::state_machine::{Call, Interface, State};
use crate::variables::{ModelInfo, Store, Variable};

/// Relative tolerance of the error-controlled integrators when `fmi2SetupExperiment` defines
/// none.
pub const DEFAULT_TOLERANCE: f64 = 1e-8;

/// Relative slack when comparing the host's `currentCommunicationPoint` with the FMU's time, and
/// the end of a step with the stop time (hosts accumulate time in floating point). It scales
/// with the magnitude of the times compared only, never with the step size, so a long step
/// cannot hide a wrong start (at t = 0 the start must be exact).
const TIME_SLACK: f64 = 1e-9;

/// A rejected or failed call: its status (`Discard`, `Error` or `Fatal`) and the message that
/// was logged.
#[derive(Debug, Clone, PartialEq)]
pub struct FmiError {
    pub status: Status,
    pub message: String,
}

impl std::fmt::Display for FmiError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}: {}", self.status.name(), self.message)
    }
}

impl std::error::Error for FmiError {}

/// The result of an FMI call: the error boxed, so that a result is one word (the success of a
/// call, the common case, is a NULL pointer returned in a register).
pub type FmiResult<T = ()> = Result<T, Box<FmiError>>;

impl From<Box<FmiError>> for FmiError {
    fn from(error: Box<FmiError>) -> FmiError {
        *error
    }
}

/// Which integrator a step uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Integrator {
    /// Exact discretization where the model is linear; otherwise Dormand–Prince until the model
    /// is found (or says it is) stiff, then the implicit method. The rule is in the module
    /// documentation.
    Automatic,
    /// Always Dormand–Prince, without the stiffness test (to cross-check the exact path, or for
    /// a model that offers a linear form but is to be treated generally).
    RungeKutta,
    /// Always the implicit Rosenbrock method RODAS, with the model's Jacobian or finite
    /// differences (for stiff models; a linear form is not used).
    Implicit,
}

/// What integrated a step, for the solver log.
pub(crate) enum StepWork {
    Nothing,
    Exact,
    Explicit(Stats),
    Implicit(Stats),
    /// Dormand–Prince until stiffness was found at `at`, RODAS from there.
    Switched { explicit: Stats, at: f64, implicit: Stats },
}

/// The three value stores of FMI 2.0.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Kind {
    Real,
    Integer,
    Boolean,
}

impl Kind {
    pub(crate) fn name(self) -> &'static str {
        match self {
            Kind::Real => "Real",
            Kind::Integer => "Integer",
            Kind::Boolean => "Boolean",
        }
    }
}

/// The variable of each value reference, per type: an O(1) look-up for `fmi2Get*`/`fmi2Set*`.
pub(crate) struct VariableIndex {
    real: Vec<Option<&'static Variable>>,
    integer: Vec<Option<&'static Variable>>,
    boolean: Vec<Option<&'static Variable>>,
    /// For each Real value reference, what `fmi2GetReal`/`fmi2SetReal` check, in one place:
    /// which [`RealAccess`] flags it has and its declared range (`±∞` where none is declared).
    pub(crate) real_access: Vec<(u8, f64, f64)>,
}

/// Flags of [`VariableIndex::real_access`]: a Real variable has this value reference, and in
/// which states it may be set (the rules of [`Variable::settable_while_stepping`],
/// [`Variable::settable_during_initialization`] and Model Exchange's continuous-time mode).
pub(crate) struct RealAccess;

impl RealAccess {
    pub(crate) const EXISTS: u8 = 1;
    pub(crate) const SETTABLE_STEPPING: u8 = 2;
    pub(crate) const SETTABLE_INITIALIZING: u8 = 4;
    pub(crate) const SETTABLE_CONTINUOUS_TIME: u8 = 8;
}

impl VariableIndex {
    fn new(info: &'static ModelInfo) -> VariableIndex {
        let (nr, ni, nb) = info.store_sizes();
        let mut index = VariableIndex {
            real: vec![None; nr],
            integer: vec![None; ni],
            boolean: vec![None; nb],
            real_access: vec![(0, f64::NEG_INFINITY, f64::INFINITY); nr],
        };
        for v in info.variables {
            let slot = match v.ty {
                crate::variables::Type::Real { .. } => &mut index.real,
                crate::variables::Type::Integer { .. } => &mut index.integer,
                crate::variables::Type::Boolean => &mut index.boolean,
            };
            slot[v.value_reference as usize].get_or_insert(v);
        }
        for (access, v) in index.real_access.iter_mut().zip(&index.real) {
            let Some(v) = v else { continue };
            let flag = |on: bool, bit: u8| if on { bit } else { 0 };
            let flags = RealAccess::EXISTS
                | flag(v.settable_while_stepping(), RealAccess::SETTABLE_STEPPING)
                | flag(v.settable_during_initialization(), RealAccess::SETTABLE_INITIALIZING)
                | flag(crate::model_exchange::settable_in_continuous_time_mode(v), RealAccess::SETTABLE_CONTINUOUS_TIME);
            let (min, max) = match v.ty {
                crate::variables::Type::Real { min, max, .. } => (min.unwrap_or(f64::NEG_INFINITY), max.unwrap_or(f64::INFINITY)),
                _ => (f64::NEG_INFINITY, f64::INFINITY),
            };
            *access = (flags, min, max);
        }
        index
    }

    pub(crate) fn variable(&self, kind: Kind, vr: u32) -> Option<&'static Variable> {
        let table = match kind {
            Kind::Real => &self.real,
            Kind::Integer => &self.integer,
            Kind::Boolean => &self.boolean,
        };
        table.get(vr as usize).copied().flatten()
    }
}

/// An FMU instance of model `M`.
pub struct Slave<M: Model> {
    pub(crate) instance_name: String,
    /// Co-Simulation or Model Exchange: which state table applies.
    pub(crate) interface: Interface,
    pub(crate) state: State,
    pub(crate) store: Store,
    pub(crate) x: Vec<f64>,
    pub(crate) time: f64,
    pub(crate) start_time: f64,
    pub(crate) stop_time: Option<f64>,
    pub(crate) tolerance: Option<f64>,
    /// Parameters or inputs changed since they were last checked.
    pub(crate) inputs_changed: bool,
    /// Calculated variables are stale (an input changed after they were computed).
    pub(crate) values_stale: bool,
    /// `form` holds the model's answer to `linear_form` for the current parameters and inputs
    /// (`form_is_linear`).
    pub(crate) form_valid: bool,
    pub(crate) form_is_linear: bool,
    /// The model's [`Model::is_stiff`] hint for the current parameters and inputs (asked with
    /// the linear form, under `Automatic`).
    pub(crate) model_says_stiff: bool,
    /// When `Automatic` found this run stiff and switched to the implicit method.
    pub(crate) stiff_since: Option<f64>,
    pub(crate) index: VariableIndex,
    pub(crate) last_successful_time: f64,
    pub(crate) integrator: Integrator,
    pub(crate) dopri5: Dopri5,
    pub(crate) rodas: Rodas,
    pub(crate) exact: ExactStepper,
    /// The states' magnitudes not yet in the integrators' error scales ([`scale::Peak`]).
    pub(crate) peak: scale::Peak,
    pub(crate) form: LinearForm,
    /// Input derivatives set for the coming step (`fmi2SetRealInputDerivatives`).
    pub(crate) input_derivatives: InputDerivatives,
    pub(crate) logger: Logger,
    /// What a rejected call puts back ([`crate::finite`]).
    pub(crate) snapshot: Snapshot,
    /// Model Exchange: the event iteration in progress (`crate::model_exchange`).
    pub(crate) event_iteration: crate::model_exchange::EventIteration,
    pub(crate) model: M,
    /// Event handling inside steps ([`crate::events`]).
    pub(crate) events: crate::events::EventState,
}

impl<M: Model + Default> Slave<M> {
    /// A slave of a model that needs no resources, in state `Instantiated`.
    pub fn new(instance_name: &str, sink: Option<LogSink>, logging_on: bool) -> Slave<M> {
        Slave::with_model(M::default(), instance_name, sink, logging_on)
    }
}

impl<M: Model> Slave<M> {
    /// `fmi2Instantiate`: a slave of `model` in state `Instantiated` with the start values.
    pub fn with_model(model: M, instance_name: &str, sink: Option<LogSink>, logging_on: bool) -> Slave<M> {
        let info = model.info();
        let n = info.states.len();
        let mut slave = Slave {
            instance_name: instance_name.to_owned(),
            interface: Interface::CoSimulation,
            state: State::Instantiated,
            store: Store::with_start_values(info),
            x: vec![0.0; n],
            time: 0.0,
            start_time: 0.0,
            stop_time: None,
            tolerance: None,
            inputs_changed: true,
            values_stale: true,
            form_valid: false,
            form_is_linear: false,
            model_says_stiff: false,
            stiff_since: None,
            index: VariableIndex::new(info),
            last_successful_time: 0.0,
            integrator: Integrator::Automatic,
            dopri5: Dopri5::new(DEFAULT_TOLERANCE, vec![DEFAULT_TOLERANCE; n]),
            rodas: Rodas::new(DEFAULT_TOLERANCE, vec![DEFAULT_TOLERANCE; n]),
            exact: ExactStepper::new(),
            peak: scale::Peak::default(),
            form: LinearForm::zeros(n),
            input_derivatives: InputDerivatives::default(),
            logger: Logger::new(sink, logging_on),
            snapshot: Snapshot::default(),
            event_iteration: Default::default(),
            model,
            events: Default::default(),
        };
        slave.debug(Category::Calls, || format!("fmi2Instantiate(\"{instance_name}\")"));
        slave
    }

    /// The model of this instance.
    pub fn model(&self) -> &M {
        &self.model
    }

    pub fn instance_name(&self) -> &str {
        &self.instance_name
    }

    pub fn state(&self) -> State {
        self.state
    }

    /// The FMU's current time.
    pub fn time(&self) -> f64 {
        self.time
    }

    /// The continuous state vector, in the order of `ModelInfo::states`.
    pub fn continuous_state(&self) -> &[f64] {
        &self.x
    }

    /// Chooses the integrator for the following steps (the linear form and the model's
    /// stiffness hint are asked again, as they matter only under `Automatic`).
    pub fn set_integrator(&mut self, integrator: Integrator) {
        self.integrator = integrator;
        self.form_valid = false;
    }

    /// The time at which [`Integrator::Automatic`] found this run stiff and switched to the
    /// implicit method, if it did.
    pub fn stiffness_detected_at(&self) -> Option<f64> {
        self.stiff_since
    }

    /// Matrix exponentials computed by the exact integrator so far.
    pub fn exponentials_computed(&self) -> usize {
        self.exact.exponentials
    }

    // ----- logging and errors -------------------------------------------------------------

    #[inline]
    pub(crate) fn debug(&mut self, category: Category, message: impl FnOnce() -> String) {
        if self.logger.is_enabled(category) {
            let text = message();
            self.logger.log(Status::Ok, category, &text);
        }
    }

    /// Logs `message` under the category of `status` and returns the error.
    pub(crate) fn fail(&mut self, call: Call, status: Status, message: impl Into<String>) -> Box<FmiError> {
        let message = format!("{}: {}", call.name(), message.into());
        self.logger.log(status, Category::for_status(status), &message);
        Box::new(FmiError { status, message })
    }

    pub(crate) fn error(&mut self, call: Call, message: impl Into<String>) -> Box<FmiError> {
        self.fail(call, Status::Error, message)
    }

    #[inline]
    pub(crate) fn check_state(&mut self, call: Call) -> FmiResult {
        if call.allowed_in(self.interface, self.state) {
            Ok(())
        } else {
            Err(self.wrong_state(call))
        }
    }

    /// The error of a call not allowed in the instance's state or interface.
    #[cold]
    fn wrong_state(&mut self, call: Call) -> Box<FmiError> {
        if call.allowed_states(self.interface) == 0 {
            let (own, other) = (self.interface.name(), call.interface().map_or("other", |i| i.name()));
            self.error(call, format!("a {other} function, not available to an instance instantiated for {own}"))
        } else {
            let state = self.state.name();
            self.error(call, format!("not allowed in state {state}"))
        }
    }

    /// The answer to a call this FMU does not support (yet): `fmi2Error` with a message.
    pub fn unsupported(&mut self, call: Call, why: &str) -> Box<FmiError> {
        self.error(call, format!("not supported by this FMU ({why})"))
    }

    /// The answer to any call on an instance already `Fatal`: the message says so (the status
    /// is `fmi2Fatal` again); only `fmi2FreeInstance` is left to the host.
    pub fn still_fatal(&mut self, call: Call) -> Box<FmiError> {
        self.fail(call, Status::Fatal, "the instance is unusable after an earlier internal error; only fmi2FreeInstance is possible")
    }

    /// Marks the instance `Fatal` after an internal failure (a caught panic).
    pub fn enter_fatal(&mut self, call: Call, what: &str) -> Box<FmiError> {
        self.state = State::Fatal;
        self.fail(call, Status::Fatal, format!("internal error, the instance is unusable: {what}"))
    }

    // ----- setup ---------------------------------------------------------------------------

    /// `fmi2SetDebugLogging`.
    pub fn set_debug_logging(&mut self, on: bool, categories: &[&str]) -> FmiResult {
        let call = Call::SetDebugLogging;
        self.check_state(call)?;
        match self.logger.set_categories(on, categories) {
            Ok(()) => Ok(()),
            Err(name) => {
                let name = name.to_owned();
                Err(self.error(call, format!("unknown log category \"{name}\"; the FMU declares {}",
                    crate::logging::LOG_CATEGORIES.iter().map(|c| c.name).collect::<Vec<_>>().join(", "))))
            }
        }
    }

    /// `fmi2SetupExperiment`.
    pub fn setup_experiment(&mut self, tolerance: Option<f64>, start_time: f64, stop_time: Option<f64>) -> FmiResult {
        let call = Call::SetupExperiment;
        self.check_state(call)?;
        if let Some(tol) = tolerance {
            if !(tol.is_finite() && tol > 0.0 && tol < 1.0) {
                return Err(self.error(call, format!("tolerance {tol} must be a number in (0, 1)")));
            }
        }
        if !start_time.is_finite() {
            return Err(self.error(call, format!("startTime {start_time} is not a finite number")));
        }
        if let Some(stop) = stop_time {
            if !stop.is_finite() || stop < start_time {
                return Err(self.error(call, format!("stopTime {stop} must be a finite number not before startTime {start_time}")));
            }
        }
        self.debug(Category::Calls, || format!("fmi2SetupExperiment(tolerance={tolerance:?}, startTime={start_time}, stopTime={stop_time:?})"));
        self.tolerance = tolerance;
        self.start_time = start_time;
        self.stop_time = stop_time;
        self.time = start_time;
        self.last_successful_time = start_time;
        Ok(())
    }

    /// `fmi2EnterInitializationMode`.
    pub fn enter_initialization_mode(&mut self) -> FmiResult {
        self.check_state(Call::EnterInitializationMode)?;
        self.debug(Category::Calls, || "fmi2EnterInitializationMode".into());
        self.state = State::InitializationMode;
        self.values_stale = true;
        Ok(())
    }

    /// `fmi2ExitInitializationMode`: checks parameters, computes the initial state and the
    /// calculated variables.
    pub fn exit_initialization_mode(&mut self) -> FmiResult {
        let call = Call::ExitInitializationMode;
        self.check_state(call)?;
        self.initialize(call)?;
        self.debug(Category::Calls, || "fmi2ExitInitializationMode".into());
        let n = self.x.len();
        let rtol = self.tolerance.unwrap_or(DEFAULT_TOLERANCE);
        let info = self.model.info();
        let atol = scale::initial_tolerances(rtol, &scale::declared_nominals(info), &self.x);
        self.rodas = Rodas::new(rtol, atol.clone());
        self.dopri5 = Dopri5::new(rtol, atol);
        (self.rodas.follows, self.dopri5.follows) = (scale::follows_magnitude(info), scale::follows_magnitude(info));
        self.peak = scale::Peak::new(&self.dopri5.follows);
        self.stiff_since = None;
        self.form = LinearForm::zeros(n);
        self.form_valid = false;
        self.events.terminated = false;
        self.event_iteration = Default::default();
        self.state = match self.interface {
            Interface::CoSimulation => State::StepComplete,
            Interface::ModelExchange => State::EventMode,
        };
        Ok(())
    }

    /// Checks the parameters and computes the initial state and calculated values.
    pub(crate) fn initialize(&mut self, call: Call) -> FmiResult {
        if let Err(why) = self.model.check(&self.store) {
            return Err(self.error(call, why));
        }
        let mut x = vec![0.0; self.x.len()];
        if let Err(why) = self.model.initial_state(&self.store, &mut x) {
            return Err(self.error(call, why));
        }
        let previous = (std::mem::replace(&mut self.x, x), self.time, self.last_successful_time);
        self.time = self.start_time;
        self.last_successful_time = self.start_time;
        if let Err(why) = self.model.initial_update(&mut self.store, self.time, &mut self.x) {
            (self.x, self.time, self.last_successful_time) = previous;
            self.values_stale = true;
            return Err(self.error(call, format!("at the initial state, {why}")));
        }
        self.model.calculate_values(&mut self.store, self.time, &self.x);
        if let Some((name, value)) = self.first_non_finite() {
            (self.x, self.time, self.last_successful_time) = previous;
            self.values_stale = true;
            return Err(self.error(call, format!(
                "the variable {name} is {value} at the initial state: the parameters or inputs are out of the model's numerical range")));
        }
        if let Err(message) = self.assertions(call, self.time) {
            (self.x, self.time, self.last_successful_time) = previous;
            self.values_stale = true;
            return Err(self.error(call, format!("at the initial state, {message}")));
        }
        self.inputs_changed = false;
        self.values_stale = false;
        Ok(())
    }

    /// `fmi2Terminate`.
    pub fn terminate(&mut self) -> FmiResult {
        self.check_state(Call::Terminate)?;
        self.debug(Category::Calls, || "fmi2Terminate".into());
        self.state = State::Terminated;
        Ok(())
    }

    /// `fmi2Reset`: back to `Instantiated` with the start values; the debug-logging settings
    /// stay as they are.
    pub fn reset(&mut self) -> FmiResult {
        self.check_state(Call::Reset)?;
        self.debug(Category::Calls, || "fmi2Reset".into());
        let n = self.x.len();
        self.state = State::Instantiated;
        self.store = Store::with_start_values(self.model.info());
        self.x = vec![0.0; n];
        self.time = 0.0;
        self.start_time = 0.0;
        self.stop_time = None;
        self.tolerance = None;
        self.inputs_changed = true;
        self.values_stale = true;
        self.last_successful_time = 0.0;
        self.dopri5 = Dopri5::new(DEFAULT_TOLERANCE, vec![DEFAULT_TOLERANCE; n]);
        self.rodas = Rodas::new(DEFAULT_TOLERANCE, vec![DEFAULT_TOLERANCE; n]);
        self.stiff_since = None;
        self.exact = ExactStepper::new();
        self.form_valid = false;
        self.events.terminated = false;
        self.input_derivatives.clear();
        self.event_iteration = Default::default();
        Ok(())
    }

    // ----- stepping ------------------------------------------------------------------------

    /// `fmi2DoStep`: integrates from `current_communication_point` (which must be the FMU's
    /// time) over `step`. A step the integrator cannot complete to tolerance returns
    /// `fmi2Discard`, with the state and [`Slave::last_successful_time`] at the time reached.
    pub fn do_step(&mut self, current_communication_point: f64, step: f64) -> FmiResult {
        match self.mapped_step(current_communication_point, step) {
            Some(result) => result,
            None => self.any_step(current_communication_point, step),
        }
    }

    /// The common step of a run, taken without the general path's machinery: from the FMU's
    /// own time (up to the slack the general path allows), the inputs as checked before the last step, a linear form whose exact step map
    /// is formed for this length ([`ExactStepper::advance_mapped`]), no input ramps, no events
    /// and no solver log. `None` (and nothing changed) for any other step, which
    /// [`Slave::any_step`] takes with the same results.
    #[inline]
    fn mapped_step(&mut self, t: f64, step: f64) -> Option<FmiResult> {
        let end = t + step;
        let usual = Call::DoStep.allowed_in(self.interface, self.state)
            && (t == self.time || (t - self.time).abs() <= TIME_SLACK * self.time.abs().max(t.abs()))
            && step > 0.0
            && end.is_finite()
            && self.stop_time.is_none_or(|stop| end <= stop)
            && !self.inputs_changed
            && self.form_valid
            && self.form_is_linear
            && self.input_derivatives.slopes.is_empty()
            && self.model.info().event_indicators == 0
            && !self.logger.is_enabled(Category::Solver);
        if !usual || self.model.next_time_event(&self.store, t).is_some_and(|te| te <= end) {
            return None;
        }
        if self.snapshot.x_mut().len() != self.x.len() {
            self.save_state(); // sized once; the product hands back the start state below
        }
        let stepped = self.exact.advance_mapped(&mut self.x, step, t, &self.store.trig, self.snapshot.x_mut())?;
        self.peak.observe(&self.x);
        Some(match stepped {
            Ok(_) => self.complete_step(t, end, StepWork::Exact),
            Err(e) => self.step_not_completed(t, end, StepFailure::Solver(e)),
        })
    }

    /// Any step: [`Slave::do_step`] when [`Slave::mapped_step`] does not apply.
    fn any_step(&mut self, current_communication_point: f64, step: f64) -> FmiResult {
        let call = Call::DoStep;
        self.check_state(call)?;
        let t = current_communication_point;
        if !t.is_finite() || !step.is_finite() {
            return Err(self.error(call, format!("currentCommunicationPoint {t} and communicationStepSize {step} must be finite numbers")));
        }
        if step <= 0.0 {
            return Err(self.error(call, format!("communicationStepSize {step} must be positive")));
        }
        if (t - self.time).abs() > TIME_SLACK * self.time.abs().max(t.abs()) {
            let now = self.time;
            return Err(self.error(call, format!("currentCommunicationPoint {t} is not the FMU's time {now}")));
        }
        if let Some(stop) = self.stop_time {
            if t + step > stop + TIME_SLACK * stop.abs() {
                return Err(self.error(call, format!("a step to {} goes past the stopTime {stop} set in fmi2SetupExperiment", t + step)));
            }
        }
        let inputs_changed = self.inputs_changed;
        if inputs_changed {
            if let Err(why) = self.model.check(&self.store) {
                return Err(self.error(call, why));
            }
            self.inputs_changed = false;
        }
        let mut ramp = self.begin_ramp(call, t, step)?;
        let end = t + step;
        if !self.form_valid {
            self.ask_for_form();
        }
        self.save_state();
        // New inputs or parameters may switch discrete variables: an event at the step's start.
        if inputs_changed && self.model.has_discrete_states() {
            if let Err(e) = self.handle_event(t) {
                return self.step_not_completed(t, end, e);
            }
        }
        if let Some(r) = ramp.as_mut() {
            self.ramp_forcing(r, step);
        }
        let (outcome, switched) = self.integrate_with_events(t, end, step, ramp.as_ref());
        self.peak.observe(&self.x);
        if let Some(r) = &ramp {
            let reached = outcome.as_ref().map_or_else(|e| e.time(), |_| end);
            self.end_ramp(r, reached, outcome.is_ok());
        }
        if let Some(at) = switched {
            self.stiff_since = Some(at);
            self.debug(Category::Solver, || format!(
                "stiffness detected at t = {at} s: the Dormand-Prince step size was held at its stability \
                 boundary; integrating with the implicit method Rodas for the rest of the run"));
        }
        match outcome {
            Ok(work) => self.complete_step(t, end, work),
            Err(e) => self.step_not_completed(t, end, e),
        }
    }

    /// After the state was integrated from `t` to `end`: the calculated variables at `end`,
    /// or the step undone (`fmi2Discard`) when one of them is not finite.
    fn complete_step(&mut self, t: f64, end: f64, work: StepWork) -> FmiResult {
        let call = Call::DoStep;
        self.model.calculate_values(&mut self.store, end, &self.x);
        if let Some((name, value)) = self.first_non_finite() {
            self.restore_state();
            self.model.calculate_values(&mut self.store, t, &self.x);
            self.time = t;
            self.last_successful_time = t;
            self.values_stale = self.first_non_finite().is_some();
            self.form_valid = false;
            self.state = State::StepFailed;
            return Err(self.fail(call, Status::Discard, format!(
                "step {t} -> {end} not completed: the variable {name} would be {value} at its end; \
                 the FMU stays at t = {t}")));
        }
        if let Err(message) = self.assertions(call, end) {
            self.restore_state();
            self.model.calculate_values(&mut self.store, t, &self.x);
            self.time = t;
            self.last_successful_time = t;
            self.form_valid = false;
            self.state = State::Error;
            return Err(self.error(call, format!("step {t} -> {end} not completed: {message}")));
        }
        self.time = end;
        self.last_successful_time = end;
        self.values_stale = false;
        if self.logger.is_enabled(Category::Solver) {
            self.log_step_work(t, end, work);
        }
        Ok(())
    }

    /// The model's assertions at the values just computed, at time `t`: violated warnings
    /// logged, the first violated error returned ([`Model::check_assertions`]).
    #[inline]
    pub(crate) fn assertions(&mut self, call: Call, t: f64) -> Result<(), String> {
        let logger = &mut self.logger;
        let mut warn = |message: &str| logger.log(Status::Warning, Category::StatusWarning, &format!("{}: {message}", call.name()));
        self.model.check_assertions(&self.store, t, &mut warn)
    }

    #[cold]
    fn log_step_work(&mut self, t: f64, end: f64, work: StepWork) {
        let analytic = self.rodas.jacobian_is_analytic();
        self.debug(Category::Solver, || {
            let jacobian = if analytic { "the model's" } else { "finite differences" };
            let rodas = |s: &Stats| format!(
                "Rodas, {} accepted, {} rejected, {} evaluations, {} Jacobians ({jacobian}), {} LU decompositions",
                s.accepted, s.rejected, s.evaluations, s.jacobians, s.decompositions);
            let dopri = |s: &Stats| format!("Dormand-Prince, {} accepted, {} rejected, {} evaluations",
                s.accepted, s.rejected, s.evaluations);
            match work {
                StepWork::Nothing | StepWork::Exact => format!("step {t} -> {end}: exact discretization"),
                StepWork::Explicit(s) => format!("step {t} -> {end}: {}", dopri(&s)),
                StepWork::Implicit(s) => format!("step {t} -> {end}: {}", rodas(&s)),
                StepWork::Switched { explicit, at, implicit } => format!(
                    "step {t} -> {end}: {} to t = {at}, then {}", dopri(&explicit), rodas(&implicit)),
            }
        });
    }

    /// A step that stopped at the time `e` names: `fmi2Discard`, the FMU at that time.
    #[cold]
    fn step_not_completed(&mut self, t: f64, end: f64, e: StepFailure) -> FmiResult {
        self.time = e.time();
        self.last_successful_time = e.time();
        self.values_stale = true;
        self.form_valid = false;
        self.state = State::StepFailed;
        Err(self.fail(Call::DoStep, Status::Discard, format!(
            "step {t} -> {end} not completed: {e}; the FMU stopped at the last successful time {}", self.time)))
    }

    /// Asks the model for its linear form and stiffness hint for the current values (they
    /// matter only under `Automatic`), and tells the exact stepper its caches may be stale.
    pub(crate) fn ask_for_form(&mut self) {
        let automatic = self.integrator == Integrator::Automatic;
        self.form_is_linear = automatic && self.model.linear_form(&self.store, &mut self.form);
        self.model_says_stiff = automatic && !self.form_is_linear && self.model.is_stiff(&self.store);
        self.form_valid = true;
        self.exact.form_changed();
    }

    /// Integrates the state from `t` to `end` (a step of length `step`) with the integrator the
    /// rule in the module documentation chooses. Also returns the time at which `Automatic`
    /// found the run stiff, when that happened in this step. With input `ramp`s the step is exact
    /// only when they enter the linear form affinely (`input_derivatives`).
    pub(crate) fn integrate(&mut self, t: f64, end: f64, step: f64, ramp: Option<&Ramp>) -> (Result<StepWork, SolverError>, Option<f64>) {
        if self.x.is_empty() {
            return (Ok(StepWork::Nothing), None); // nothing to integrate: outputs are functions of time and inputs
        }
        if self.form_is_linear {
            match ramp {
                None => {
                    let stepped = self.exact.step_sharing(&self.form, &mut self.x, step, t, &self.store.trig);
                    return (stepped.map(|()| StepWork::Exact), None);
                }
                Some(Ramp { slope_of_b: Some(b1), .. }) => {
                    return (self.exact.step_with_ramp(&self.form, b1, &mut self.x, step, t).map(|()| StepWork::Exact), None)
                }
                Some(_) => {} // the ramp changes A or the harmonic: integrate it as a non-linear model
            }
        }
        self.settle_scale();
        let model = &self.model;
        let store = RampedStore::new(&self.store, ramp, &self.input_derivatives);
        let f = |t: f64, x: &[f64], dx: &mut [f64]| store.with(t, |s| model.derivatives(s, t, x, dx));
        let jacobian = |t: f64, x: &[f64], jac: &mut nalgebra::DMatrix<f64>| store.with(t, |s| model.jacobian(s, t, x, jac));
        let implicit = match self.integrator {
            Integrator::RungeKutta => {
                return (self.dopri5.integrate(f, t, end, &mut self.x).map(StepWork::Explicit), None);
            }
            Integrator::Implicit => true,
            Integrator::Automatic => self.model_says_stiff || self.stiff_since.is_some(),
        };
        if implicit {
            return (self.rodas.integrate(f, jacobian, t, end, &mut self.x).map(StepWork::Implicit), None);
        }
        match self.dopri5.integrate_watching_stiffness(f, t, end, &mut self.x) {
            Err(e) => (Err(e), None),
            Ok((explicit, None)) => (Ok(StepWork::Explicit(explicit)), None),
            Ok((explicit, Some(at))) => {
                let implicit = if at < end {
                    self.rodas.integrate(f, jacobian, at, end, &mut self.x)
                } else {
                    Ok(Stats::default())
                };
                (implicit.map(|implicit| StepWork::Switched { explicit, at, implicit }), Some(at))
            }
        }
    }

    /// Brings both integrators' error scales up to the states' magnitudes so far (before one
    /// of them integrates, and before an FMU state copies them).
    pub(crate) fn settle_scale(&mut self) {
        self.peak.settle(&mut self.dopri5, &mut self.rodas);
    }

    /// `fmi2GetRealStatus(fmi2LastSuccessfulTime)`.
    pub fn last_successful_time(&mut self) -> FmiResult<f64> {
        self.check_state(Call::GetRealStatus)?;
        Ok(self.last_successful_time)
    }

    /// `fmi2GetBooleanStatus(fmi2Terminated)`: whether the model asked, at an event inside the
    /// last step, to end the simulation (that step then returned `fmi2Discard`).
    pub fn terminated(&mut self) -> FmiResult<bool> {
        self.check_state(Call::GetBooleanStatus)?;
        Ok(self.events.terminated)
    }

    /// A status query whose kind carries no information here (asynchronous steps are not
    /// supported): `fmi2Discard` with a message, as the standard specifies.
    pub fn status_not_available(&mut self, call: Call, what: &str) -> Box<FmiError> {
        match self.check_state(call) {
            Err(e) => e,
            Ok(()) => self.fail(call, Status::Discard, format!("{what} is not available: this FMU does not run asynchronous steps")),
        }
    }

    /// Checks the state machine for `call`, logging the call: for the ABI's unsupported
    /// functions, which must still answer a wrong state as such.
    pub fn check_call(&mut self, call: Call) -> FmiResult {
        self.check_state(call)
    }

    /// The log sink receives `message` under `category`; used by the ABI for its own checks.
    pub fn reject(&mut self, call: Call, message: impl Into<String>) -> Box<FmiError> {
        self.error(call, message)
    }
}
