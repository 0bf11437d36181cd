//! The C side of the Model Exchange functions (FMI 2.0, section 3.2): the same checks as the
//! rest of [`crate::abi`] — live component, NULL arrays and pointers, no unwinding — over the
//! methods of [`crate::model_exchange`]. The safety contract is the one of the parent module.

use super::{slice, slice_mut, with_slave};
use crate::ffi::*;
use crate::state_machine::Call;

pub unsafe fn enter_event_mode(c: fmi2Component) -> fmi2Status {
    with_slave(c, Call::EnterEventMode, |s| s.enter_event_mode())
}

pub unsafe fn new_discrete_states(c: fmi2Component, event_info: *mut fmi2EventInfo) -> fmi2Status {
    let call = Call::NewDiscreteStates;
    with_slave(c, call, |s| {
        if event_info.is_null() {
            return Err(s.reject(call, "fmi2EventInfo is NULL"));
        }
        let info = match s.new_discrete_states() {
            Ok(info) => info,
            Err(e) => {
                // The outputs are undefined after an error; a host that reads them anyway is
                // told to stop, not to iterate again.
                // SAFETY: a non-NULL pointer to the host's fmi2EventInfo (the FMI contract).
                *event_info = fmi2EventInfo {
                    new_discrete_states_needed: fmi2False,
                    terminate_simulation: fmi2True,
                    nominals_of_continuous_states_changed: fmi2False,
                    values_of_continuous_states_changed: fmi2False,
                    next_event_time_defined: fmi2False,
                    next_event_time: 0.0,
                };
                return Err(e);
            }
        };
        let flag = |b: bool| if b { fmi2True } else { fmi2False };
        // SAFETY: a non-NULL pointer to the host's fmi2EventInfo (the FMI contract).
        *event_info = fmi2EventInfo {
            new_discrete_states_needed: flag(info.new_discrete_states_needed),
            terminate_simulation: flag(info.terminate_simulation),
            nominals_of_continuous_states_changed: flag(info.nominals_of_continuous_states_changed),
            values_of_continuous_states_changed: flag(info.values_of_continuous_states_changed),
            next_event_time_defined: flag(info.next_event_time.is_some()),
            next_event_time: info.next_event_time.unwrap_or(0.0),
        };
        Ok(())
    })
}

pub unsafe fn enter_continuous_time_mode(c: fmi2Component) -> fmi2Status {
    with_slave(c, Call::EnterContinuousTimeMode, |s| s.enter_continuous_time_mode())
}

pub unsafe fn completed_integrator_step(
    c: fmi2Component,
    no_set_fmu_state_prior: fmi2Boolean,
    enter_event_mode: *mut fmi2Boolean,
    terminate_simulation: *mut fmi2Boolean,
) -> fmi2Status {
    let call = Call::CompletedIntegratorStep;
    with_slave(c, call, |s| {
        if enter_event_mode.is_null() || terminate_simulation.is_null() {
            let which = if enter_event_mode.is_null() { "enterEventMode" } else { "terminateSimulation" };
            return Err(s.reject(call, format!("{which} is NULL")));
        }
        let outcome = s.completed_integrator_step(no_set_fmu_state_prior != fmi2False)?;
        // SAFETY: both pointers are non-NULL and point to the host's fmi2Boolean variables.
        *enter_event_mode = if outcome.enter_event_mode { fmi2True } else { fmi2False };
        // SAFETY: as above.
        *terminate_simulation = if outcome.terminate_simulation { fmi2True } else { fmi2False };
        Ok(())
    })
}

pub unsafe fn set_time(c: fmi2Component, time: fmi2Real) -> fmi2Status {
    with_slave(c, Call::SetTime, |s| s.set_time(time))
}

pub unsafe fn set_continuous_states(c: fmi2Component, x: *const fmi2Real, nx: usize) -> fmi2Status {
    let call = Call::SetContinuousStates;
    with_slave(c, call, |s| {
        let x = slice(s, call, "x", x, nx)?;
        s.set_continuous_states(x)
    })
}

pub unsafe fn get_derivatives(c: fmi2Component, derivatives: *mut fmi2Real, nx: usize) -> fmi2Status {
    let call = Call::GetDerivatives;
    with_slave(c, call, |s| {
        let dx = slice_mut(s, call, "derivatives", derivatives, nx)?;
        s.get_derivatives(dx)
    })
}

pub unsafe fn get_event_indicators(c: fmi2Component, indicators: *mut fmi2Real, ni: usize) -> fmi2Status {
    let call = Call::GetEventIndicators;
    with_slave(c, call, |s| {
        let z = slice_mut(s, call, "eventIndicators", indicators, ni)?;
        s.get_event_indicators(z)
    })
}

pub unsafe fn get_continuous_states(c: fmi2Component, x: *mut fmi2Real, nx: usize) -> fmi2Status {
    let call = Call::GetContinuousStates;
    with_slave(c, call, |s| {
        let x = slice_mut(s, call, "x", x, nx)?;
        s.get_continuous_states(x)
    })
}

pub unsafe fn get_nominals_of_continuous_states(c: fmi2Component, nominals: *mut fmi2Real, nx: usize) -> fmi2Status {
    let call = Call::GetNominalsOfContinuousStates;
    with_slave(c, call, |s| {
        let nominals = slice_mut(s, call, "x_nominal", nominals, nx)?;
        s.get_nominals_of_continuous_states(nominals)
    })
}
