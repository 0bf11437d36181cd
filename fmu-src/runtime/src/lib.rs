//! The FMI 2.0 runtime, Co-Simulation and Model Exchange, written once for every FMU of the
//! project.
//!
//! A model implements [`Model`] (its static interface as a [`ModelInfo`], its equations as pure
//! functions); `export_fmi2!(MyModel)` in the model's `cdylib` then exports the complete FMI 2.0
//! common, co-simulation and model-exchange C API for it, so one binary serves both interfaces.
//! The runtime owns:
//!
//! - [`ffi`]: the C types of the standard;
//! - [`state_machine`]: which call is legal in which state, as a table;
//! - [`logging`]: log categories and the host's logger;
//! - [`slave`]: an instance as a safe Rust type — setup, initialization, stepping;
//! - `access`: its `fmi2Get*`/`fmi2Set*`, checked whole before a value is touched;
//! - [`model_exchange`]: the Model Exchange functions of an instance — time, states,
//!   derivatives, event indicators, event iteration;
//! - [`fmu_state`]: FMU state — snapshots of an instance, their handles and serialized form;
//! - [`guid`]: a model's GUID derived from its interface at compile time;
//! - [`solver`]: the integrators used inside `fmi2DoStep` (with bounded work);
//! - [`events`]: state and time events inside `fmi2DoStep`;
//! - `finite`: the guard that no NaN or infinite value reaches the host;
//! - [`abi`]: the C boundary — pointer checks, panics caught, statuses (Model Exchange in
//!   `abi/model_exchange.rs`).
//!
//! This crate has no XML, zip or importer code, and it is all an FMU binary links besides its
//! model and nalgebra.

pub mod abi;
mod access;
mod directional;
pub mod events;
pub mod ffi;
pub mod fmu_state;
pub mod guid;
pub mod input_derivatives;
pub(crate) mod finite;
pub mod logging;
pub mod model;
pub mod model_exchange;
pub(crate) mod registry;
pub mod slave;
pub mod solver;
pub mod state_machine;
pub mod variables;

/// The linear algebra of the model contract (`DMatrix` in `Model::jacobian`), for generated models.
pub use nalgebra;
pub use ffi::Status;
pub use model::{BoxedModel, EventUpdate, Factory, Harmonic, LinearForm, Model};
pub use fmu_state::FmuState;
pub use model_exchange::{EventInfo, IntegratorStepOutcome};
pub use slave::{FmiError, FmiResult, Integrator, Slave};
pub use state_machine::Interface;
pub use variables::{
    content_guid,
    Causality, DefaultExperiment, Dependency, DependencyKind, DisplayUnit, Initial, LogCategory, ModelInfo, SinCosMemo, Start, Store, Type, Unit,
    Variability, Variable,
};

/// Exports the FMI 2.0 common, co-simulation and model-exchange functions for model type `$model`.
///
/// Use once, at the root of a `cdylib` crate: `fmu_runtime::export_fmi2!(TractorEngine);`
#[macro_export]
macro_rules! export_fmi2 {
    ($model:ty) => {
        mod fmi2_exports {
            #![allow(non_snake_case, clippy::missing_safety_doc)]
            use super::*;
            use std::ffi::c_char;
            use $crate::abi;
            use $crate::ffi::*;

            /// The model of a new instance, boxed for the runtime's C ABI.
            fn factory(resources: Option<&std::path::Path>) -> Result<$crate::model::BoxedModel, String> {
                <$model as $crate::Model>::instantiate(resources).map(|model| Box::new(model) as $crate::model::BoxedModel)
            }

            #[no_mangle]
            pub extern "C" fn fmi2GetTypesPlatform() -> *const c_char {
                abi::get_types_platform()
            }
            #[no_mangle]
            pub extern "C" fn fmi2GetVersion() -> *const c_char {
                abi::get_version()
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetDebugLogging(c: fmi2Component, on: fmi2Boolean, n: usize, categories: *const fmi2String) -> fmi2Status {
                abi::set_debug_logging(c, on, n, categories)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2Instantiate(name: fmi2String, fmu_type: fmi2Type, guid: fmi2String, resources: fmi2String,
                functions: *const fmi2CallbackFunctions, visible: fmi2Boolean, logging_on: fmi2Boolean) -> fmi2Component {
                abi::instantiate(factory, name, fmu_type, guid, resources, functions, visible, logging_on)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2FreeInstance(c: fmi2Component) {
                abi::free_instance(c)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetupExperiment(c: fmi2Component, tolerance_defined: fmi2Boolean, tolerance: fmi2Real,
                start_time: fmi2Real, stop_time_defined: fmi2Boolean, stop_time: fmi2Real) -> fmi2Status {
                abi::setup_experiment(c, tolerance_defined, tolerance, start_time, stop_time_defined, stop_time)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2EnterInitializationMode(c: fmi2Component) -> fmi2Status {
                abi::enter_initialization_mode(c)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2ExitInitializationMode(c: fmi2Component) -> fmi2Status {
                abi::exit_initialization_mode(c)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2Terminate(c: fmi2Component) -> fmi2Status {
                abi::terminate(c)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2Reset(c: fmi2Component) -> fmi2Status {
                abi::reset(c)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetReal(c: fmi2Component, vr: *const fmi2ValueReference, n: usize, value: *mut fmi2Real) -> fmi2Status {
                abi::get_real(c, vr, n, value)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetInteger(c: fmi2Component, vr: *const fmi2ValueReference, n: usize, value: *mut fmi2Integer) -> fmi2Status {
                abi::get_integer(c, vr, n, value)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetBoolean(c: fmi2Component, vr: *const fmi2ValueReference, n: usize, value: *mut fmi2Boolean) -> fmi2Status {
                abi::get_boolean(c, vr, n, value)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetString(c: fmi2Component, vr: *const fmi2ValueReference, n: usize, value: *mut fmi2String) -> fmi2Status {
                abi::get_string(c, vr, n, value)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetReal(c: fmi2Component, vr: *const fmi2ValueReference, n: usize, value: *const fmi2Real) -> fmi2Status {
                abi::set_real(c, vr, n, value)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetInteger(c: fmi2Component, vr: *const fmi2ValueReference, n: usize, value: *const fmi2Integer) -> fmi2Status {
                abi::set_integer(c, vr, n, value)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetBoolean(c: fmi2Component, vr: *const fmi2ValueReference, n: usize, value: *const fmi2Boolean) -> fmi2Status {
                abi::set_boolean(c, vr, n, value)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetString(c: fmi2Component, vr: *const fmi2ValueReference, n: usize, value: *const fmi2String) -> fmi2Status {
                abi::set_string(c, vr, n, value)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetFMUstate(c: fmi2Component, state: *mut fmi2FMUstate) -> fmi2Status {
                abi::get_fmu_state(c, state)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetFMUstate(c: fmi2Component, state: fmi2FMUstate) -> fmi2Status {
                abi::set_fmu_state(c, state)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2FreeFMUstate(c: fmi2Component, state: *mut fmi2FMUstate) -> fmi2Status {
                abi::free_fmu_state(c, state)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SerializedFMUstateSize(c: fmi2Component, state: fmi2FMUstate, size: *mut usize) -> fmi2Status {
                abi::serialized_fmu_state_size(c, state, size)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SerializeFMUstate(c: fmi2Component, state: fmi2FMUstate, bytes: *mut fmi2Byte, size: usize) -> fmi2Status {
                abi::serialize_fmu_state(c, state, bytes, size)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2DeSerializeFMUstate(c: fmi2Component, bytes: *const fmi2Byte, size: usize, state: *mut fmi2FMUstate) -> fmi2Status {
                abi::deserialize_fmu_state(c, bytes, size, state)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetDirectionalDerivative(c: fmi2Component, unknowns: *const fmi2ValueReference, n_unknowns: usize,
                knowns: *const fmi2ValueReference, n_knowns: usize, dv_known: *const fmi2Real, dv_unknown: *mut fmi2Real) -> fmi2Status {
                abi::get_directional_derivative(c, unknowns, n_unknowns, knowns, n_knowns, dv_known, dv_unknown)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetRealInputDerivatives(c: fmi2Component, vr: *const fmi2ValueReference, n: usize,
                order: *const fmi2Integer, value: *const fmi2Real) -> fmi2Status {
                abi::set_real_input_derivatives(c, vr, n, order, value)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(c: fmi2Component, vr: *const fmi2ValueReference, n: usize,
                order: *const fmi2Integer, value: *mut fmi2Real) -> fmi2Status {
                abi::get_real_output_derivatives(c, vr, n, order, value)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2DoStep(c: fmi2Component, point: fmi2Real, step: fmi2Real, no_set_prior: fmi2Boolean) -> fmi2Status {
                abi::do_step(c, point, step, no_set_prior)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2CancelStep(c: fmi2Component) -> fmi2Status {
                abi::cancel_step(c)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetStatus(c: fmi2Component, kind: fmi2StatusKind, value: *mut fmi2Status) -> fmi2Status {
                abi::get_status(c, kind, value)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetRealStatus(c: fmi2Component, kind: fmi2StatusKind, value: *mut fmi2Real) -> fmi2Status {
                abi::get_real_status(c, kind, value)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetIntegerStatus(c: fmi2Component, kind: fmi2StatusKind, value: *mut fmi2Integer) -> fmi2Status {
                abi::get_integer_status(c, kind, value)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetBooleanStatus(c: fmi2Component, kind: fmi2StatusKind, value: *mut fmi2Boolean) -> fmi2Status {
                abi::get_boolean_status(c, kind, value)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetStringStatus(c: fmi2Component, kind: fmi2StatusKind, value: *mut fmi2String) -> fmi2Status {
                abi::get_string_status(c, kind, value)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2EnterEventMode(c: fmi2Component) -> fmi2Status {
                abi::enter_event_mode(c)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2NewDiscreteStates(c: fmi2Component, event_info: *mut fmi2EventInfo) -> fmi2Status {
                abi::new_discrete_states(c, event_info)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2EnterContinuousTimeMode(c: fmi2Component) -> fmi2Status {
                abi::enter_continuous_time_mode(c)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2CompletedIntegratorStep(c: fmi2Component, no_set_prior: fmi2Boolean,
                enter_event_mode: *mut fmi2Boolean, terminate_simulation: *mut fmi2Boolean) -> fmi2Status {
                abi::completed_integrator_step(c, no_set_prior, enter_event_mode, terminate_simulation)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetTime(c: fmi2Component, time: fmi2Real) -> fmi2Status {
                abi::set_time(c, time)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetContinuousStates(c: fmi2Component, x: *const fmi2Real, nx: usize) -> fmi2Status {
                abi::set_continuous_states(c, x, nx)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetDerivatives(c: fmi2Component, derivatives: *mut fmi2Real, nx: usize) -> fmi2Status {
                abi::get_derivatives(c, derivatives, nx)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetEventIndicators(c: fmi2Component, indicators: *mut fmi2Real, ni: usize) -> fmi2Status {
                abi::get_event_indicators(c, indicators, ni)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetContinuousStates(c: fmi2Component, x: *mut fmi2Real, nx: usize) -> fmi2Status {
                abi::get_continuous_states(c, x, nx)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetNominalsOfContinuousStates(c: fmi2Component, x_nominal: *mut fmi2Real, nx: usize) -> fmi2Status {
                abi::get_nominals_of_continuous_states(c, x_nominal, nx)
            }
        }
    };
}

/// The names of all functions [`export_fmi2!`] exports: every function of FMI 2.0, common,
/// Model Exchange and Co-Simulation (the lists of `fmi2-sys`), for tests that check a binary.
pub fn exported_functions() -> impl Iterator<Item = &'static str> {
    let lists = [fmi2_sys::COMMON_FUNCTIONS, fmi2_sys::MODEL_EXCHANGE_FUNCTIONS, fmi2_sys::CO_SIMULATION_FUNCTIONS];
    lists.into_iter().flatten().copied()
}
