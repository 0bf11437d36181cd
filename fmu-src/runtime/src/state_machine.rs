//! The FMI 2.0 state machines of Co-Simulation and Model Exchange, as tables.
//!
//! Each FMI function has, per interface type, a mask of the states in which the standard allows
//! a call: FMI 2.0 section 4.2.4 ("State Machine of Calling Sequence from Master to Slave") for
//! Co-Simulation, section 3.2.3 ("State Machine of Calling Sequence") for Model Exchange. The
//! functions of one interface have an empty mask in the other. The runtime checks the mask at
//! the top of every exported function; a call outside it gets `fmi2Error` and a log message
//! naming the call and the state, and changes nothing.

/// The interface type an instance was made for (`fmuType` of `fmi2Instantiate`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Interface {
    ModelExchange,
    CoSimulation,
}

impl Interface {
    /// The standard's name of the interface, for log messages.
    pub fn name(self) -> &'static str {
        match self {
            Interface::ModelExchange => "Model Exchange",
            Interface::CoSimulation => "Co-Simulation",
        }
    }
}

/// The states of an instance: the co-simulation states, the two Model Exchange modes and the
/// states both share.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[repr(u16)]
pub enum State {
    Instantiated = 1 << 0,
    InitializationMode = 1 << 1,
    StepComplete = 1 << 2,
    StepInProgress = 1 << 3,
    StepFailed = 1 << 4,
    StepCanceled = 1 << 5,
    Terminated = 1 << 6,
    Error = 1 << 7,
    Fatal = 1 << 8,
    /// Model Exchange: discrete variables may change, time stands still.
    EventMode = 1 << 9,
    /// Model Exchange: the host integrates the continuous states.
    ContinuousTimeMode = 1 << 10,
}

impl State {
    /// The standard's name of the state, for log messages.
    pub fn name(self) -> &'static str {
        match self {
            State::Instantiated => "Instantiated",
            State::InitializationMode => "InitializationMode",
            State::StepComplete => "StepComplete",
            State::StepInProgress => "StepInProgress",
            State::StepFailed => "StepFailed",
            State::StepCanceled => "StepCanceled",
            State::Terminated => "Terminated",
            State::Error => "Error",
            State::Fatal => "Fatal",
            State::EventMode => "EventMode",
            State::ContinuousTimeMode => "ContinuousTimeMode",
        }
    }
}

/// The FMI 2.0 functions that act on an instance.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Call {
    SetDebugLogging,
    FreeInstance,
    SetupExperiment,
    EnterInitializationMode,
    ExitInitializationMode,
    Terminate,
    Reset,
    GetReal,
    GetInteger,
    GetBoolean,
    GetString,
    SetReal,
    SetInteger,
    SetBoolean,
    SetString,
    GetFmuState,
    SetFmuState,
    FreeFmuState,
    SerializedFmuStateSize,
    SerializeFmuState,
    DeSerializeFmuState,
    GetDirectionalDerivative,
    SetRealInputDerivatives,
    GetRealOutputDerivatives,
    DoStep,
    CancelStep,
    GetStatus,
    GetRealStatus,
    GetIntegerStatus,
    GetBooleanStatus,
    GetStringStatus,
    EnterEventMode,
    NewDiscreteStates,
    EnterContinuousTimeMode,
    CompletedIntegratorStep,
    SetTime,
    SetContinuousStates,
    GetDerivatives,
    GetEventIndicators,
    GetContinuousStates,
    GetNominalsOfContinuousStates,
}

const INSTANTIATED: u16 = State::Instantiated as u16;
const INIT: u16 = State::InitializationMode as u16;
const COMPLETE: u16 = State::StepComplete as u16;
const IN_PROGRESS: u16 = State::StepInProgress as u16;
const FAILED: u16 = State::StepFailed as u16;
const CANCELED: u16 = State::StepCanceled as u16;
const TERMINATED: u16 = State::Terminated as u16;
const ERROR: u16 = State::Error as u16;
const EVENT: u16 = State::EventMode as u16;
const CONTINUOUS: u16 = State::ContinuousTimeMode as u16;

impl Call {
    /// The standard's name of the function.
    pub fn name(self) -> &'static str {
        match self {
            Call::SetDebugLogging => "fmi2SetDebugLogging",
            Call::FreeInstance => "fmi2FreeInstance",
            Call::SetupExperiment => "fmi2SetupExperiment",
            Call::EnterInitializationMode => "fmi2EnterInitializationMode",
            Call::ExitInitializationMode => "fmi2ExitInitializationMode",
            Call::Terminate => "fmi2Terminate",
            Call::Reset => "fmi2Reset",
            Call::GetReal => "fmi2GetReal",
            Call::GetInteger => "fmi2GetInteger",
            Call::GetBoolean => "fmi2GetBoolean",
            Call::GetString => "fmi2GetString",
            Call::SetReal => "fmi2SetReal",
            Call::SetInteger => "fmi2SetInteger",
            Call::SetBoolean => "fmi2SetBoolean",
            Call::SetString => "fmi2SetString",
            Call::GetFmuState => "fmi2GetFMUstate",
            Call::SetFmuState => "fmi2SetFMUstate",
            Call::FreeFmuState => "fmi2FreeFMUstate",
            Call::SerializedFmuStateSize => "fmi2SerializedFMUstateSize",
            Call::SerializeFmuState => "fmi2SerializeFMUstate",
            Call::DeSerializeFmuState => "fmi2DeSerializeFMUstate",
            Call::GetDirectionalDerivative => "fmi2GetDirectionalDerivative",
            Call::SetRealInputDerivatives => "fmi2SetRealInputDerivatives",
            Call::GetRealOutputDerivatives => "fmi2GetRealOutputDerivatives",
            Call::DoStep => "fmi2DoStep",
            Call::CancelStep => "fmi2CancelStep",
            Call::GetStatus => "fmi2GetStatus",
            Call::GetRealStatus => "fmi2GetRealStatus",
            Call::GetIntegerStatus => "fmi2GetIntegerStatus",
            Call::GetBooleanStatus => "fmi2GetBooleanStatus",
            Call::GetStringStatus => "fmi2GetStringStatus",
            Call::EnterEventMode => "fmi2EnterEventMode",
            Call::NewDiscreteStates => "fmi2NewDiscreteStates",
            Call::EnterContinuousTimeMode => "fmi2EnterContinuousTimeMode",
            Call::CompletedIntegratorStep => "fmi2CompletedIntegratorStep",
            Call::SetTime => "fmi2SetTime",
            Call::SetContinuousStates => "fmi2SetContinuousStates",
            Call::GetDerivatives => "fmi2GetDerivatives",
            Call::GetEventIndicators => "fmi2GetEventIndicators",
            Call::GetContinuousStates => "fmi2GetContinuousStates",
            Call::GetNominalsOfContinuousStates => "fmi2GetNominalsOfContinuousStates",
        }
    }

    /// The interface the function belongs to, or `None` for the functions common to both.
    pub fn interface(self) -> Option<Interface> {
        match self {
            Call::DoStep
            | Call::CancelStep
            | Call::GetStatus
            | Call::GetRealStatus
            | Call::GetIntegerStatus
            | Call::GetBooleanStatus
            | Call::GetStringStatus
            | Call::SetRealInputDerivatives
            | Call::GetRealOutputDerivatives => Some(Interface::CoSimulation),
            Call::EnterEventMode
            | Call::NewDiscreteStates
            | Call::EnterContinuousTimeMode
            | Call::CompletedIntegratorStep
            | Call::SetTime
            | Call::SetContinuousStates
            | Call::GetDerivatives
            | Call::GetEventIndicators
            | Call::GetContinuousStates
            | Call::GetNominalsOfContinuousStates => Some(Interface::ModelExchange),
            _ => None,
        }
    }

    /// The states in which the standard allows the call on an instance of `interface`; empty
    /// for a function of the other interface.
    #[inline]
    pub fn allowed_states(self, interface: Interface) -> u16 {
        match interface {
            Interface::CoSimulation => self.co_simulation_states(),
            Interface::ModelExchange => self.model_exchange_states(),
        }
    }

    /// The co-simulation table (FMI 2.0, section 4.2.4).
    fn co_simulation_states(self) -> u16 {
        const ANY_LIVE: u16 = INSTANTIATED | INIT | COMPLETE | IN_PROGRESS | FAILED | CANCELED | TERMINATED | ERROR;
        const STATEFUL: u16 = INSTANTIATED | INIT | COMPLETE | FAILED | CANCELED | TERMINATED | ERROR;
        const AFTER_INIT_START: u16 = INIT | COMPLETE | FAILED | CANCELED | TERMINATED | ERROR;
        match self {
            Call::SetDebugLogging => ANY_LIVE,
            Call::FreeInstance | Call::Reset => STATEFUL,
            Call::SetupExperiment | Call::EnterInitializationMode => INSTANTIATED,
            Call::ExitInitializationMode => INIT,
            Call::Terminate => COMPLETE | FAILED,
            Call::GetReal | Call::GetInteger | Call::GetBoolean | Call::GetString | Call::GetDirectionalDerivative => {
                AFTER_INIT_START
            }
            Call::SetReal | Call::SetInteger | Call::SetBoolean | Call::SetString | Call::SetRealInputDerivatives => {
                INSTANTIATED | INIT | COMPLETE
            }
            Call::GetFmuState
            | Call::SetFmuState
            | Call::FreeFmuState
            | Call::SerializedFmuStateSize
            | Call::SerializeFmuState
            | Call::DeSerializeFmuState => STATEFUL,
            Call::GetRealOutputDerivatives => COMPLETE | FAILED | CANCELED | TERMINATED | ERROR,
            Call::DoStep => COMPLETE,
            Call::CancelStep => IN_PROGRESS,
            Call::GetStatus
            | Call::GetRealStatus
            | Call::GetIntegerStatus
            | Call::GetBooleanStatus
            | Call::GetStringStatus => COMPLETE | IN_PROGRESS | FAILED | TERMINATED,
            Call::EnterEventMode
            | Call::NewDiscreteStates
            | Call::EnterContinuousTimeMode
            | Call::CompletedIntegratorStep
            | Call::SetTime
            | Call::SetContinuousStates
            | Call::GetDerivatives
            | Call::GetEventIndicators
            | Call::GetContinuousStates
            | Call::GetNominalsOfContinuousStates => 0,
        }
    }

    /// The Model Exchange table (FMI 2.0, section 3.2.3).
    fn model_exchange_states(self) -> u16 {
        const LIVE: u16 = INSTANTIATED | INIT | EVENT | CONTINUOUS | TERMINATED | ERROR;
        const READABLE: u16 = INIT | EVENT | CONTINUOUS | TERMINATED | ERROR;
        match self {
            Call::SetDebugLogging | Call::FreeInstance | Call::Reset => LIVE,
            Call::SetupExperiment | Call::EnterInitializationMode => INSTANTIATED,
            Call::ExitInitializationMode => INIT,
            Call::Terminate => EVENT | CONTINUOUS,
            Call::GetReal | Call::GetInteger | Call::GetBoolean | Call::GetString | Call::GetDirectionalDerivative => READABLE,
            // Which variables may be set depends on the state as well (checked per variable).
            Call::SetReal | Call::SetInteger | Call::SetBoolean | Call::SetString => INSTANTIATED | INIT | EVENT | CONTINUOUS,
            Call::GetFmuState
            | Call::SetFmuState
            | Call::FreeFmuState
            | Call::SerializedFmuStateSize
            | Call::SerializeFmuState
            | Call::DeSerializeFmuState => LIVE,
            Call::EnterEventMode => EVENT | CONTINUOUS,
            Call::NewDiscreteStates | Call::EnterContinuousTimeMode => EVENT,
            Call::CompletedIntegratorStep | Call::SetContinuousStates => CONTINUOUS,
            Call::SetTime => EVENT | CONTINUOUS,
            Call::GetEventIndicators | Call::GetContinuousStates => READABLE,
            Call::GetDerivatives => EVENT | CONTINUOUS | TERMINATED | ERROR,
            Call::GetNominalsOfContinuousStates => INSTANTIATED | EVENT | CONTINUOUS | TERMINATED | ERROR,
            Call::SetRealInputDerivatives
            | Call::GetRealOutputDerivatives
            | Call::DoStep
            | Call::CancelStep
            | Call::GetStatus
            | Call::GetRealStatus
            | Call::GetIntegerStatus
            | Call::GetBooleanStatus
            | Call::GetStringStatus => 0,
        }
    }

    /// Whether the standard allows the call in `state` of an instance of `interface`.
    #[inline]
    pub fn allowed_in(self, interface: Interface, state: State) -> bool {
        self.allowed_states(interface) & state as u16 != 0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const CS: Interface = Interface::CoSimulation;
    const ME: Interface = Interface::ModelExchange;

    const ALL_CALLS: [Call; 41] = [
        Call::SetDebugLogging, Call::FreeInstance, Call::SetupExperiment, Call::EnterInitializationMode,
        Call::ExitInitializationMode, Call::Terminate, Call::Reset, Call::GetReal, Call::GetInteger,
        Call::GetBoolean, Call::GetString, Call::SetReal, Call::SetInteger, Call::SetBoolean, Call::SetString,
        Call::GetFmuState, Call::SetFmuState, Call::FreeFmuState, Call::SerializedFmuStateSize,
        Call::SerializeFmuState, Call::DeSerializeFmuState, Call::GetDirectionalDerivative,
        Call::SetRealInputDerivatives, Call::GetRealOutputDerivatives, Call::DoStep, Call::CancelStep,
        Call::GetStatus, Call::GetRealStatus, Call::GetIntegerStatus, Call::GetBooleanStatus,
        Call::GetStringStatus, Call::EnterEventMode, Call::NewDiscreteStates, Call::EnterContinuousTimeMode,
        Call::CompletedIntegratorStep, Call::SetTime, Call::SetContinuousStates, Call::GetDerivatives,
        Call::GetEventIndicators, Call::GetContinuousStates, Call::GetNominalsOfContinuousStates,
    ];

    const CS_STATES: u16 = INSTANTIATED | INIT | COMPLETE | IN_PROGRESS | FAILED | CANCELED | TERMINATED | ERROR;
    const ME_STATES: u16 = INSTANTIATED | INIT | EVENT | CONTINUOUS | TERMINATED | ERROR;

    #[test]
    fn fatal_allows_nothing_but_is_never_entered_by_a_live_call() {
        for call in ALL_CALLS {
            for interface in [CS, ME] {
                assert!(!call.allowed_in(interface, State::Fatal), "{}", call.name());
            }
        }
    }

    #[test]
    fn each_interface_uses_only_its_own_states() {
        for call in ALL_CALLS {
            assert_eq!(call.allowed_states(CS) & !CS_STATES, 0, "{}", call.name());
            assert_eq!(call.allowed_states(ME) & !ME_STATES, 0, "{}", call.name());
        }
    }

    #[test]
    fn functions_of_the_other_interface_are_never_allowed() {
        for call in ALL_CALLS {
            match call.interface() {
                Some(Interface::CoSimulation) => {
                    assert_eq!(call.allowed_states(ME), 0, "{}", call.name());
                    assert_ne!(call.allowed_states(CS), 0, "{}", call.name());
                }
                Some(Interface::ModelExchange) => {
                    assert_eq!(call.allowed_states(CS), 0, "{}", call.name());
                    assert_ne!(call.allowed_states(ME), 0, "{}", call.name());
                }
                None => {
                    assert_ne!(call.allowed_states(CS), 0, "{}", call.name());
                    assert_ne!(call.allowed_states(ME), 0, "{}", call.name());
                }
            }
        }
        assert!(!Call::DoStep.allowed_in(ME, State::EventMode));
        assert!(!Call::SetTime.allowed_in(CS, State::StepComplete));
    }

    #[test]
    fn the_lifecycle_in_order_is_allowed() {
        assert!(Call::SetupExperiment.allowed_in(CS, State::Instantiated));
        assert!(Call::EnterInitializationMode.allowed_in(CS, State::Instantiated));
        assert!(Call::ExitInitializationMode.allowed_in(CS, State::InitializationMode));
        assert!(Call::DoStep.allowed_in(CS, State::StepComplete));
        assert!(Call::Terminate.allowed_in(CS, State::StepComplete));
        assert!(Call::Reset.allowed_in(CS, State::Terminated));
        assert!(Call::FreeInstance.allowed_in(CS, State::Terminated));
    }

    #[test]
    fn the_model_exchange_lifecycle_in_order_is_allowed() {
        let sequence = [
            (Call::SetupExperiment, State::Instantiated),
            (Call::GetNominalsOfContinuousStates, State::Instantiated),
            (Call::EnterInitializationMode, State::Instantiated),
            (Call::GetContinuousStates, State::InitializationMode),
            (Call::GetEventIndicators, State::InitializationMode),
            (Call::ExitInitializationMode, State::InitializationMode),
            (Call::NewDiscreteStates, State::EventMode),
            (Call::GetDerivatives, State::EventMode),
            (Call::EnterContinuousTimeMode, State::EventMode),
            (Call::SetTime, State::ContinuousTimeMode),
            (Call::SetContinuousStates, State::ContinuousTimeMode),
            (Call::GetDerivatives, State::ContinuousTimeMode),
            (Call::SetReal, State::ContinuousTimeMode),
            (Call::CompletedIntegratorStep, State::ContinuousTimeMode),
            (Call::GetEventIndicators, State::ContinuousTimeMode),
            (Call::EnterEventMode, State::ContinuousTimeMode),
            (Call::SetTime, State::EventMode),
            (Call::Terminate, State::EventMode),
            (Call::GetReal, State::Terminated),
            (Call::Reset, State::Terminated),
            (Call::FreeInstance, State::Instantiated),
        ];
        for (call, state) in sequence {
            assert!(call.allowed_in(ME, state), "{} in {}", call.name(), state.name());
        }
    }

    #[test]
    fn forbidden_calls() {
        assert!(!Call::DoStep.allowed_in(CS, State::Instantiated));
        assert!(!Call::DoStep.allowed_in(CS, State::StepFailed));
        assert!(!Call::GetReal.allowed_in(CS, State::Instantiated));
        assert!(!Call::SetReal.allowed_in(CS, State::Terminated));
        assert!(!Call::SetupExperiment.allowed_in(CS, State::StepComplete));
        assert!(!Call::ExitInitializationMode.allowed_in(CS, State::Instantiated));
        assert!(!Call::Terminate.allowed_in(CS, State::InitializationMode));
    }

    #[test]
    fn forbidden_model_exchange_calls() {
        // The continuous states are the host's only in Continuous-Time Mode.
        assert!(!Call::SetContinuousStates.allowed_in(ME, State::EventMode));
        assert!(!Call::SetContinuousStates.allowed_in(ME, State::InitializationMode));
        // Event iteration only in Event Mode.
        assert!(!Call::NewDiscreteStates.allowed_in(ME, State::ContinuousTimeMode));
        assert!(!Call::EnterContinuousTimeMode.allowed_in(ME, State::ContinuousTimeMode));
        assert!(!Call::CompletedIntegratorStep.allowed_in(ME, State::EventMode));
        // Nothing is evaluated before initialization starts; derivatives not during it.
        assert!(!Call::GetDerivatives.allowed_in(ME, State::Instantiated));
        assert!(!Call::GetDerivatives.allowed_in(ME, State::InitializationMode));
        assert!(!Call::GetEventIndicators.allowed_in(ME, State::Instantiated));
        assert!(!Call::GetNominalsOfContinuousStates.allowed_in(ME, State::InitializationMode));
        assert!(!Call::SetTime.allowed_in(ME, State::Instantiated));
        assert!(!Call::SetTime.allowed_in(ME, State::Terminated));
        assert!(!Call::Terminate.allowed_in(ME, State::InitializationMode));
        assert!(!Call::SetReal.allowed_in(ME, State::Terminated));
        assert!(!Call::EnterEventMode.allowed_in(ME, State::InitializationMode));
    }
}
