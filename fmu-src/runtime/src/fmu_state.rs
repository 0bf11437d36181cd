//! FMU state: a copy of everything an instance is, to go back to later or to move to another
//! instance (`fmi2GetFMUstate`, `fmi2SetFMUstate`, `fmi2FreeFMUstate` and the three
//! serialization functions of FMI 2.0, section 2.1.8).
//!
//! This module owns [`FmuState`], the snapshot, the [`Slave`] methods that take and restore it,
//! the registry of live state handles that the C boundary checks, and (in `format`) the
//! serialized form.
//!
//! # What a state contains
//! Every field of [`Slave`] that decides what the instance does next: the state-machine state,
//! the variable store, the continuous state, the time, start and stop time, tolerance, the last
//! successful time, the change flags (`inputs_changed`, `values_stale`, whether the exact
//! stepper's next step continues its last form), the chosen
//! [`Integrator`], the time stiffness was detected, and the memory of the error-controlled
//! integrators (Dormand–Prince: settings, the next step size, the controller's last error and
//! the stiffness test's counts; Rodas: settings, the next step size, Gustafsson's controller
//! memory; the exact stepper: its step clock, which decides the step length it integrates on a
//! host's clock). Not in it: the instance name and the logger with its debug switches (they belong to
//! the instance, not to the simulation), and caches — the linear form and the exact stepper's
//! `Φ`, `Γ` and harmonic solution. Restoring marks the linear form stale, so the next step asks
//! the model for it again and the exact stepper recomputes (or finds in its cache) the same
//! matrices from the same numbers: the bits are the same.
//!
//! **Invariant:** continuing from a restored state — in the same instance or in another instance
//! of the same FMU, from memory or from its serialized bytes — gives bitwise the results that
//! continuing from the original would have given.
//!
//! # Handles
//! An `fmi2FMUstate` is a boxed [`FmuState`] whose address is kept in a registry of this
//! library, like component pointers: a NULL, freed or foreign handle gets `fmi2Error`. A state
//! may be used with any instance of the same FMU (same GUID) and outlives the instance that made
//! it; `fmi2FreeFMUstate` frees it (with `*FMUstate == NULL` the call is ignored, as the standard
//! says). `fmi2GetFMUstate` and `fmi2DeSerializeFMUstate` with `*FMUstate != NULL` overwrite that
//! state in place.

pub mod format;

use std::sync::Mutex;

use crate::ffi::{fmi2Byte, fmi2FMUstate};
use crate::logging::Category;
use crate::model::Model;
use crate::slave::{FmiResult, Integrator, Slave};
use crate::solver::dopri5::Dopri5;
use crate::solver::step_clock::StepClock;
use crate::solver::rodas::Rodas;
use crate::model_exchange::EventIteration;
use crate::state_machine::{Call, Interface, State};
use crate::variables::Store;

/// A snapshot of an instance. Plain data: a new [`Slave`] field that decides what the instance
/// does next gets a field here, a line in `Slave::snapshot` and `Slave::restore`, and its
/// bytes in `format` (with a new format version).
#[derive(Debug, Clone)]
pub struct FmuState {
    /// Whose state this is: the model's GUID and identifier.
    pub(crate) guid: &'static str,
    pub(crate) model_identifier: &'static str,
    /// The interface the instance was instantiated for, and its state-machine state.
    pub(crate) interface: Interface,
    pub(crate) machine: State,
    pub(crate) store: Store,
    pub(crate) x: Vec<f64>,
    pub(crate) time: f64,
    pub(crate) start_time: f64,
    pub(crate) stop_time: Option<f64>,
    pub(crate) tolerance: Option<f64>,
    pub(crate) last_successful_time: f64,
    pub(crate) inputs_changed: bool,
    pub(crate) values_stale: bool,
    /// The form of the values is the exact stepper's last form
    /// ([`crate::solver::exact::ExactStepper::continues_with`]): it decides between the cached
    /// exponential and its action at the next step, so a restored instance must know it.
    pub(crate) exact_continues: bool,
    pub(crate) integrator: Integrator,
    pub(crate) stiff_since: Option<f64>,
    /// The integrators with their memory (their scratch vectors are rewritten before they are
    /// read, so only the settings and the memory are serialized).
    pub(crate) dopri5: Dopri5,
    pub(crate) rodas: Rodas,
    /// Events: the model asked to terminate (Co-Simulation), and Model Exchange's event
    /// iteration in progress.
    pub(crate) terminated: bool,
    pub(crate) event_iteration: EventIteration,
    /// Input derivatives set for the coming step: `(value reference, u̇)`.
    pub(crate) input_slopes: Vec<(u32, f64)>,
    /// The exact stepper's reference step and lag (`solver::step_clock`).
    pub(crate) exact_clock: StepClock,
}

impl FmuState {
    /// The FMU's time in this state.
    pub fn time(&self) -> f64 {
        self.time
    }

    /// The state-machine state the instance is in when this state is restored.
    pub fn machine_state(&self) -> State {
        self.machine
    }

    /// The GUID of the model this state belongs to.
    pub fn guid(&self) -> &'static str {
        self.guid
    }
}

impl<M: Model> Slave<M> {
    /// `fmi2GetFMUstate`: a copy of the instance's state.
    pub fn get_fmu_state(&mut self) -> FmiResult<FmuState> {
        self.check_state(Call::GetFmuState)?;
        self.debug(Category::Calls, || "fmi2GetFMUstate".into());
        Ok(self.snapshot())
    }

    /// `fmi2GetFMUstate` into an existing state, reusing its memory.
    pub fn get_fmu_state_into(&mut self, state: &mut FmuState) -> FmiResult {
        self.check_state(Call::GetFmuState)?;
        self.debug(Category::Calls, || "fmi2GetFMUstate (overwriting a state)".into());
        *state = self.snapshot();
        Ok(())
    }

    /// `fmi2SetFMUstate`: the instance becomes `state` (a state of this FMU, from any instance).
    /// A state of another model is rejected and changes nothing.
    pub fn set_fmu_state(&mut self, state: &FmuState) -> FmiResult {
        let call = Call::SetFmuState;
        self.check_state(call)?;
        self.check_belongs(call, state)?;
        self.debug(Category::Calls, || format!("fmi2SetFMUstate (t = {}, state {})", state.time, state.machine.name()));
        self.restore(state);
        Ok(())
    }

    /// `fmi2FreeFMUstate` on the instance's side: only the state machine is checked (the
    /// memory is the caller's to drop).
    pub fn free_fmu_state(&mut self) -> FmiResult {
        self.check_state(Call::FreeFmuState)?;
        self.debug(Category::Calls, || "fmi2FreeFMUstate".into());
        Ok(())
    }

    /// `fmi2SerializedFMUstateSize`.
    pub fn serialized_fmu_state_size(&mut self, state: &FmuState) -> FmiResult<usize> {
        let call = Call::SerializedFmuStateSize;
        self.check_state(call)?;
        self.check_belongs(call, state)?;
        Ok(format::encode(state).len())
    }

    /// `fmi2SerializeFMUstate`: the bytes of `state` in the format of `format`.
    pub fn serialize_fmu_state(&mut self, state: &FmuState) -> FmiResult<Vec<u8>> {
        let call = Call::SerializeFmuState;
        self.check_state(call)?;
        self.check_belongs(call, state)?;
        self.debug(Category::Calls, || "fmi2SerializeFMUstate".into());
        Ok(format::encode(state))
    }

    /// `fmi2DeSerializeFMUstate`: a state from bytes written by [`Slave::serialize_fmu_state`]
    /// of this FMU. Every check of [`format::decode`] applies; the instance is not touched.
    pub fn deserialize_fmu_state(&mut self, bytes: &[u8]) -> FmiResult<FmuState> {
        let call = Call::DeSerializeFmuState;
        self.check_state(call)?;
        match format::decode(bytes, self.model.info()) {
            Ok(state) => {
                self.debug(Category::Calls, || format!("fmi2DeSerializeFMUstate ({} bytes)", bytes.len()));
                Ok(state)
            }
            Err(why) => Err(self.error(call, why)),
        }
    }

    /// Rejects a state of another model (or of another build with different sizes).
    fn check_belongs(&mut self, call: Call, state: &FmuState) -> FmiResult {
        let info = self.model.info();
        if state.guid != info.guid {
            return Err(self.error(call, format!(
                "the FMU state belongs to model \"{}\" (GUID {}), not to this FMU \"{}\" (GUID {})",
                state.model_identifier, state.guid, info.model_identifier, info.guid)));
        }
        let (nr, ni, nb) = info.store_sizes();
        let (sr, si, sb) = (state.store.reals.len(), state.store.integers.len(), state.store.booleans.len());
        if (sr, si, sb, state.x.len()) != (nr, ni, nb, self.x.len()) {
            return Err(self.error(call, format!(
                "the FMU state holds {sr} Real, {si} Integer, {sb} Boolean values and {} states, \
                 this FMU has {nr}, {ni}, {nb} and {}", state.x.len(), self.x.len())));
        }
        if state.interface != self.interface {
            return Err(self.error(call, format!(
                "the FMU state was taken from an instance for {}, but this instance is for {}",
                state.interface.name(), self.interface.name())));
        }
        Ok(())
    }

    fn snapshot(&mut self) -> FmuState {
        self.settle_scale();
        let exact_continues = self.exact_continues();
        let info = self.model.info();
        FmuState {
            guid: info.guid,
            model_identifier: info.model_identifier,
            interface: self.interface,
            machine: self.state,
            store: self.store.clone(),
            x: self.x.clone(),
            time: self.time,
            start_time: self.start_time,
            stop_time: self.stop_time,
            tolerance: self.tolerance,
            last_successful_time: self.last_successful_time,
            inputs_changed: self.inputs_changed,
            values_stale: self.values_stale,
            exact_continues,
            integrator: self.integrator,
            stiff_since: self.stiff_since,
            dopri5: self.dopri5.clone(),
            rodas: self.rodas.clone(),
            terminated: self.events.terminated,
            event_iteration: self.event_iteration,
            input_slopes: self.input_derivatives.slopes.clone(),
            exact_clock: self.exact.clock(),
        }
    }

    fn restore(&mut self, s: &FmuState) {
        self.state = s.machine;
        self.store.reals.clone_from(&s.store.reals);
        self.store.integers.clone_from(&s.store.integers);
        self.store.booleans.clone_from(&s.store.booleans);
        self.x.clone_from(&s.x);
        self.time = s.time;
        self.start_time = s.start_time;
        self.stop_time = s.stop_time;
        self.tolerance = s.tolerance;
        self.last_successful_time = s.last_successful_time;
        self.inputs_changed = s.inputs_changed;
        self.values_stale = s.values_stale;
        self.integrator = s.integrator;
        self.stiff_since = s.stiff_since;
        self.dopri5.clone_from(&s.dopri5);
        self.rodas.clone_from(&s.rodas);
        self.peak.clear();
        self.events.terminated = s.terminated;
        self.event_iteration = s.event_iteration;
        self.input_derivatives.slopes.clone_from(&s.input_slopes);
        self.exact.set_clock(s.exact_clock);
        // Caches: asked for again on the next step, from the restored store.
        self.form_valid = false;
        match self.linear_form_of_store() {
            Some(form) if s.exact_continues => self.exact.set_last_form(&form),
            _ => self.exact.forget_last_form(),
        }
    }

    /// Whether the form the current values give is the exact stepper's last form (then its next
    /// step, under that form, takes the cached path). When it is not, the stepper forgets its
    /// last form, so that the original takes the action of the exponential at its next step as
    /// a restored copy will, whatever values are set before it.
    fn exact_continues(&mut self) -> bool {
        let continues = if self.form_valid {
            self.form_is_linear && self.exact.continues_with(&self.form)
        } else {
            self.linear_form_of_store().is_some_and(|form| self.exact.continues_with(&form))
        };
        if !continues {
            self.exact.forget_last_form();
        }
        continues
    }

    /// The model's linear form for the current values, under `Automatic`.
    fn linear_form_of_store(&self) -> Option<crate::model::LinearForm> {
        let mut form = crate::model::LinearForm::zeros(self.x.len());
        (self.integrator == Integrator::Automatic && self.model.linear_form(&self.store, &mut form)).then_some(form)
    }
}

// ----- handles at the C boundary ------------------------------------------------------------

/// Addresses of the live `fmi2FMUstate`s of this library.
static LIVE_STATES: Mutex<Vec<usize>> = Mutex::new(Vec::new());

fn live_states() -> std::sync::MutexGuard<'static, Vec<usize>> {
    LIVE_STATES.lock().unwrap_or_else(|poisoned| poisoned.into_inner())
}

fn is_live(handle: fmi2FMUstate) -> bool {
    !handle.is_null() && live_states().contains(&(handle as usize))
}

/// A new handle owning `state`.
fn register(state: FmuState) -> fmi2FMUstate {
    let handle = Box::into_raw(Box::new(state)) as fmi2FMUstate;
    live_states().push(handle as usize);
    handle
}

/// Takes a live handle out of the registry and frees its state.
fn release(handle: fmi2FMUstate) -> bool {
    let mut live = live_states();
    match live.iter().position(|&a| a == handle as usize) {
        Some(i) => {
            live.swap_remove(i);
            drop(live);
            // SAFETY: the address was in the registry, so it came from `Box::into_raw` in
            // `register` and has not been freed; it is removed first, so it is freed once.
            drop(unsafe { Box::from_raw(handle as *mut FmuState) });
            true
        }
        None => false,
    }
}

/// The state behind a handle, or an error naming what is wrong with it.
fn state_of<'a, M: Model>(s: &mut Slave<M>, call: Call, handle: fmi2FMUstate) -> FmiResult<&'a mut FmuState> {
    if handle.is_null() {
        return Err(s.reject(call, "FMUstate is NULL"));
    }
    if !is_live(handle) {
        return Err(s.reject(call, "FMUstate is not a live FMU state of this FMU (freed, or made by another library)"));
    }
    // SAFETY: a live handle points to the `FmuState` boxed in `register`, which stays allocated
    // until `fmi2FreeFMUstate`; the host may use a state from one thread at a time (FMI 2.0).
    Ok(unsafe { &mut *(handle as *mut FmuState) })
}

/// `*out` on entry: NULL (a new state is wanted) or a live state to overwrite.
unsafe fn existing<'a, M: Model>(s: &mut Slave<M>, call: Call, out: *mut fmi2FMUstate) -> FmiResult<Option<&'a mut FmuState>> {
    if out.is_null() {
        return Err(s.reject(call, "FMUstate (the pointer to the state handle) is NULL"));
    }
    // SAFETY: `out` is not NULL and points to an `fmi2FMUstate` of the host (FMI 2.0 contract).
    let handle = unsafe { *out };
    if handle.is_null() {
        return Ok(None);
    }
    if !is_live(handle) {
        return Err(s.reject(call, "*FMUstate is neither NULL nor a live FMU state of this FMU (freed, or made by another library)"));
    }
    state_of(s, call, handle).map(Some)
}

/// `fmi2GetFMUstate` behind the C ABI.
pub(crate) unsafe fn get_c<M: Model>(s: &mut Slave<M>, out: *mut fmi2FMUstate) -> FmiResult {
    let call = Call::GetFmuState;
    s.check_call(call)?;
    // SAFETY: `out` comes from the host as FMI 2.0's `FMUstate*`; `existing` checks it for NULL
    // and its target against the live handles before reading through it.
    match unsafe { existing(s, call, out)? } {
        Some(state) => s.get_fmu_state_into(state),
        None => {
            let state = s.get_fmu_state()?;
            // SAFETY: checked non-NULL by `existing`.
            unsafe { *out = register(state) };
            Ok(())
        }
    }
}

/// `fmi2SetFMUstate` behind the C ABI.
pub(crate) fn set_c<M: Model>(s: &mut Slave<M>, handle: fmi2FMUstate) -> FmiResult {
    let call = Call::SetFmuState;
    s.check_call(call)?;
    let state = state_of(s, call, handle)?;
    s.set_fmu_state(state)
}

/// `fmi2FreeFMUstate` behind the C ABI: frees the state and sets `*FMUstate = NULL`.
pub(crate) unsafe fn free_c<M: Model>(s: &mut Slave<M>, out: *mut fmi2FMUstate) -> FmiResult {
    let call = Call::FreeFmuState;
    s.check_call(call)?;
    if out.is_null() {
        return Err(s.reject(call, "FMUstate (the pointer to the state handle) is NULL"));
    }
    // SAFETY: `out` is not NULL and points to an `fmi2FMUstate` of the host (FMI 2.0 contract).
    let handle = unsafe { *out };
    if handle.is_null() {
        return s.free_fmu_state(); // "If a null pointer is provided, the call is ignored."
    }
    if !is_live(handle) {
        return Err(s.reject(call, "*FMUstate is not a live FMU state of this FMU (already freed, or made by another library)"));
    }
    s.free_fmu_state()?;
    release(handle);
    // SAFETY: as above.
    unsafe { *out = std::ptr::null_mut() };
    Ok(())
}

/// `fmi2SerializedFMUstateSize` behind the C ABI.
pub(crate) unsafe fn size_c<M: Model>(s: &mut Slave<M>, handle: fmi2FMUstate, size: *mut usize) -> FmiResult {
    let call = Call::SerializedFmuStateSize;
    s.check_call(call)?;
    let state = state_of(s, call, handle)?;
    if size.is_null() {
        return Err(s.reject(call, "size is NULL"));
    }
    let n = s.serialized_fmu_state_size(state)?;
    // SAFETY: `size` is not NULL and points to a `size_t` of the host.
    unsafe { *size = n };
    Ok(())
}

/// `fmi2SerializeFMUstate` behind the C ABI: `size` must be what `fmi2SerializedFMUstateSize`
/// said.
pub(crate) unsafe fn serialize_c<M: Model>(s: &mut Slave<M>, handle: fmi2FMUstate, bytes: *mut fmi2Byte, size: usize) -> FmiResult {
    let call = Call::SerializeFmuState;
    s.check_call(call)?;
    let state = state_of(s, call, handle)?;
    if bytes.is_null() {
        return Err(s.reject(call, "serializedState is NULL"));
    }
    let encoded = s.serialize_fmu_state(state)?;
    if encoded.len() != size {
        return Err(s.reject(call, format!(
            "size is {size} bytes, but this state serializes to {} bytes (ask fmi2SerializedFMUstateSize)", encoded.len())));
    }
    // SAFETY: the host provides `size` writable bytes at `bytes` (FMI 2.0 contract), and
    // `encoded` has exactly `size` bytes.
    unsafe { std::ptr::copy_nonoverlapping(encoded.as_ptr(), bytes as *mut u8, size) };
    Ok(())
}

/// `fmi2DeSerializeFMUstate` behind the C ABI.
pub(crate) unsafe fn deserialize_c<M: Model>(s: &mut Slave<M>, bytes: *const fmi2Byte, size: usize, out: *mut fmi2FMUstate) -> FmiResult {
    let call = Call::DeSerializeFmuState;
    s.check_call(call)?;
    if bytes.is_null() {
        return Err(s.reject(call, format!("serializedState is NULL (size {size})")));
    }
    // SAFETY: as in `get_c`: `existing` checks `out` and the handle it points to.
    let target = unsafe { existing(s, call, out)? };
    // SAFETY: the host provides `size` readable bytes at `bytes` (FMI 2.0 contract).
    let bytes = unsafe { std::slice::from_raw_parts(bytes as *const u8, size) };
    let state = s.deserialize_fmu_state(bytes)?;
    match target {
        Some(target) => *target = state,
        // SAFETY: checked non-NULL by `existing`.
        None => unsafe { *out = register(state) },
    }
    Ok(())
}

#[cfg(test)]
mod tests;
