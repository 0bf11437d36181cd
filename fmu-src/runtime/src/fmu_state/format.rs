//! The serialized form of an [`FmuState`] (`fmi2SerializeFMUstate`, `fmi2DeSerializeFMUstate`),
//! and its checks.
//!
//! # Format, version 3
//! All numbers little-endian; `f64` as its IEEE 754 bits; an optional number is a presence byte
//! (0 or 1) followed by 8 bytes (all zero when absent); a text is a `u32` byte count and UTF-8.
//!
//! | bytes | content |
//! |---|---|
//! | 8 | magic `FMU-RTS` and a zero byte |
//! | 4 | format version, `u32` (1) |
//! | 8 | total length of the serialized state in bytes, checksum included, `u64` |
//! | text | the model's GUID |
//! | text | the model identifier |
//! | 4 × 4 | `u32` counts: Real, Integer and Boolean values in the store, continuous states (n) |
//! | 1 | interface: 0 Model Exchange, 1 Co-Simulation |
//! | 1 | state-machine state (code of [`state_code`]) |
//! | 1 | integrator: 0 automatic, 1 Runge–Kutta, 2 implicit |
//! | 1 | flags: bit 0 parameters/inputs changed since checked, bit 1 calculated values stale, bit 2 the model asked to terminate, bit 3 an event iteration asks for another update, bit 4 the exact stepper's next step continues its last form |
//! | 8 | consecutive event updates at the current instant, `u64` |
//! | 3 × 8 | time, start time, last successful time |
//! | 3 × 9 | optional: stop time, tolerance, time stiffness was detected |
//! | 8 per value | the store's Reals (`f64`) |
//! | 4 per value | the store's Integers (`i32`) |
//! | 1 per value | the store's Booleans (0 or 1) |
//! | 8 n | the continuous state |
//! | 8 + 8 n + 8 + 9 + 8 + 8 + 8 | Dormand–Prince: rtol, atol (the error scale reached so far, `solver::scale`), step limit, optional next step, last error, stiff and non-stiff step counts |
//! | 8 + 8 n + 8 + 9 + 1 + 16 + 1 | Rodas: rtol, atol (as for Dormand–Prince), step limit, optional next step, optional last accepted step and its error (one presence byte, two `f64`), Jacobian-was-analytic |
//! | 4 + 12 per input | input derivatives for the coming step: a `u32` count, then per input its value reference (`u32`) and u̇ (`f64`) |
//! | 9 + 8 + 8 | the exact stepper's step clock: optional reference step, lag, steps integrated with the reference (`u64`) |
//! | 8 | 64-bit FNV-1a hash of every byte before it |
//!
//! # Checks
//! [`decode`] refuses, with a message naming what is wrong: a wrong magic, an unknown version,
//! a length other than the header's (truncated or extended bytes), a wrong checksum, the GUID or
//! model identifier of another model, counts other than this model's, a state-machine state in
//! which no state can be taken, unknown codes or flags, presence and Boolean bytes other than 0
//! or 1, and numbers that cannot be: non-finite times, state, tolerances, step sizes or controller
//! memory, a non-finite or out-of-range parameter or input, a stop time before the start time.
//! A single changed byte always changes the FNV-1a hash (each step of the hash is a bijection of
//! its 64-bit state), so corruption is caught even where the value would look plausible.

use crate::fmu_state::FmuState;
use crate::slave::Integrator;
use crate::solver::dopri5::Dopri5;
use crate::solver::step_clock::StepClock;
use crate::solver::rodas::Rodas;
use crate::model_exchange::EventIteration;
use crate::state_machine::{Call, Interface, State};
use crate::variables::{Causality, ModelInfo, Store, Type};

/// The first bytes of every serialized state of this runtime.
pub const MAGIC: [u8; 8] = *b"FMU-RTS\0";
/// The format this runtime writes and reads.
pub const VERSION: u32 = 3;
/// Magic, version and length.
const HEADER: usize = 8 + 4 + 8;
const CHECKSUM: usize = 8;

/// 64-bit FNV-1a.
fn fnv1a(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325, |h, &b| (h ^ b as u64).wrapping_mul(0x0000_0100_0000_01b3))
}

/// The code of a state-machine state in the serialized form. Exhaustive, so a new state must be
/// given a code here (and in `state_of_code`).
pub fn state_code(state: State) -> u8 {
    match state {
        State::Instantiated => 0,
        State::InitializationMode => 1,
        State::StepComplete => 2,
        State::StepInProgress => 3,
        State::StepFailed => 4,
        State::StepCanceled => 5,
        State::Terminated => 6,
        State::Error => 7,
        State::Fatal => 8,
        State::EventMode => 9,
        State::ContinuousTimeMode => 10,
    }
}

fn state_of_code(code: u8) -> Option<State> {
    [
        State::Instantiated,
        State::InitializationMode,
        State::StepComplete,
        State::StepInProgress,
        State::StepFailed,
        State::StepCanceled,
        State::Terminated,
        State::Error,
        State::Fatal,
        State::EventMode,
        State::ContinuousTimeMode,
    ]
    .into_iter()
    .find(|&s| state_code(s) == code)
}

fn integrator_code(integrator: Integrator) -> u8 {
    match integrator {
        Integrator::Automatic => 0,
        Integrator::RungeKutta => 1,
        Integrator::Implicit => 2,
    }
}

struct Writer(Vec<u8>);

impl Writer {
    fn bytes(&mut self, b: &[u8]) {
        self.0.extend_from_slice(b);
    }
    fn u8(&mut self, v: u8) {
        self.0.push(v);
    }
    fn u32(&mut self, v: usize) {
        self.bytes(&u32::try_from(v).expect("sizes of a model fit in 32 bits").to_le_bytes());
    }
    fn u64(&mut self, v: u64) {
        self.bytes(&v.to_le_bytes());
    }
    fn f64(&mut self, v: f64) {
        self.bytes(&v.to_le_bytes());
    }
    fn opt(&mut self, v: Option<f64>) {
        self.u8(v.is_some() as u8);
        self.f64(v.unwrap_or(0.0));
    }
    fn text(&mut self, s: &str) {
        self.u32(s.len());
        self.bytes(s.as_bytes());
    }
}

/// The serialized bytes of `state`.
pub fn encode(state: &FmuState) -> Vec<u8> {
    let mut w = Writer(Vec::with_capacity(256 + 8 * state.store.reals.len()));
    w.bytes(&MAGIC);
    w.bytes(&VERSION.to_le_bytes());
    w.u64(0); // the length, filled in below
    w.text(state.guid);
    w.text(state.model_identifier);
    for n in [state.store.reals.len(), state.store.integers.len(), state.store.booleans.len(), state.x.len()] {
        w.u32(n);
    }
    w.u8(match state.interface {
        Interface::ModelExchange => 0,
        Interface::CoSimulation => 1,
    });
    w.u8(state_code(state.machine));
    w.u8(integrator_code(state.integrator));
    w.u8(state.inputs_changed as u8
        | (state.values_stale as u8) << 1
        | (state.terminated as u8) << 2
        | (state.event_iteration.pending as u8) << 3
        | (state.exact_continues as u8) << 4);
    w.u64(state.event_iteration.updates as u64);
    for t in [state.time, state.start_time, state.last_successful_time] {
        w.f64(t);
    }
    for t in [state.stop_time, state.tolerance, state.stiff_since] {
        w.opt(t);
    }
    state.store.reals.iter().for_each(|&v| w.f64(v));
    state.store.integers.iter().for_each(|&v| w.bytes(&v.to_le_bytes()));
    state.store.booleans.iter().for_each(|&v| w.u8(v as u8));
    state.x.iter().for_each(|&v| w.f64(v));
    let d = &state.dopri5;
    w.f64(d.rtol);
    d.atol.iter().for_each(|&v| w.f64(v));
    w.u64(d.max_steps as u64);
    w.opt(d.next_step);
    w.f64(d.err_old);
    w.u64(d.stiff_steps as u64);
    w.u64(d.non_stiff_steps as u64);
    let r = &state.rodas;
    w.f64(r.rtol);
    r.atol.iter().for_each(|&v| w.f64(v));
    w.u64(r.max_steps as u64);
    w.opt(r.next_step);
    w.u8(r.last_accepted.is_some() as u8);
    let (h, err) = r.last_accepted.unwrap_or((0.0, 0.0));
    w.f64(h);
    w.f64(err);
    w.u8(r.analytic_jacobian as u8);
    w.u32(state.input_slopes.len());
    for &(vr, slope) in &state.input_slopes {
        w.bytes(&vr.to_le_bytes());
        w.f64(slope);
    }
    w.opt(state.exact_clock.reference);
    w.f64(state.exact_clock.lag);
    w.u64(state.exact_clock.reused);
    let length = (w.0.len() + CHECKSUM) as u64;
    w.0[12..20].copy_from_slice(&length.to_le_bytes());
    let sum = fnv1a(&w.0);
    w.u64(sum);
    w.0
}

/// Reads the body of a serialized state; every error names the field.
struct Reader<'a> {
    bytes: &'a [u8],
    at: usize,
}

type Check<T> = Result<T, String>;

impl<'a> Reader<'a> {
    fn take(&mut self, n: usize, what: &str) -> Check<&'a [u8]> {
        match self.at.checked_add(n).filter(|&end| end <= self.bytes.len()) {
            Some(end) => {
                let b = &self.bytes[self.at..end];
                self.at = end;
                Ok(b)
            }
            None => Err(format!("the serialized state ends inside {what}")),
        }
    }
    fn array<const N: usize>(&mut self, what: &str) -> Check<[u8; N]> {
        Ok(self.take(N, what)?.try_into().expect("took N bytes"))
    }
    fn u8(&mut self, what: &str) -> Check<u8> {
        Ok(self.take(1, what)?[0])
    }
    fn flag(&mut self, what: &str) -> Check<bool> {
        match self.u8(what)? {
            0 => Ok(false),
            1 => Ok(true),
            other => Err(format!("{what} is the byte {other}, not 0 or 1")),
        }
    }
    fn u32(&mut self, what: &str) -> Check<usize> {
        Ok(u32::from_le_bytes(self.array(what)?) as usize)
    }
    fn u64(&mut self, what: &str) -> Check<u64> {
        Ok(u64::from_le_bytes(self.array(what)?))
    }
    fn count(&mut self, what: &str) -> Check<usize> {
        usize::try_from(self.u64(what)?).map_err(|_| format!("{what} does not fit this platform"))
    }
    fn f64(&mut self, what: &str) -> Check<f64> {
        Ok(f64::from_le_bytes(self.array(what)?))
    }
    fn finite(&mut self, what: &str) -> Check<f64> {
        let v = self.f64(what)?;
        if v.is_finite() {
            Ok(v)
        } else {
            Err(format!("{what} is {v}, not a finite number"))
        }
    }
    fn positive(&mut self, what: &str) -> Check<f64> {
        let v = self.finite(what)?;
        if v > 0.0 {
            Ok(v)
        } else {
            Err(format!("{what} is {v}, not positive"))
        }
    }
    fn opt(&mut self, what: &str, read: fn(&mut Self, &str) -> Check<f64>) -> Check<Option<f64>> {
        if self.flag(&format!("the presence byte of {what}"))? {
            read(self, what).map(Some)
        } else if self.f64(what)?.to_bits() != 0 {
            Err(format!("{what} is absent but its bytes are not zero"))
        } else {
            Ok(None)
        }
    }
    fn text(&mut self, what: &str) -> Check<&'a str> {
        let n = self.u32(&format!("the length of {what}"))?;
        std::str::from_utf8(self.take(n, what)?).map_err(|_| format!("{what} is not UTF-8"))
    }
    fn tolerance(&mut self, what: &str) -> Check<f64> {
        let v = self.positive(what)?;
        if v < 1.0 {
            Ok(v)
        } else {
            Err(format!("{what} is {v}, not in (0, 1)"))
        }
    }
    fn atol(&mut self, n: usize, what: &str) -> Check<Vec<f64>> {
        (0..n)
            .map(|i| {
                let v = self.finite(&format!("{what}[{i}]"))?;
                if v >= 0.0 {
                    Ok(v)
                } else {
                    Err(format!("{what}[{i}] is {v}, negative"))
                }
            })
            .collect()
    }
    fn step_limit(&mut self, what: &str) -> Check<usize> {
        match self.count(what)? {
            0 => Err(format!("{what} is 0")),
            n => Ok(n),
        }
    }
}

/// A state of the model described by `info` from `bytes`, with every check of the module
/// documentation; the error says what is wrong.
pub fn decode(bytes: &[u8], info: &'static ModelInfo) -> Check<FmuState> {
    if bytes.len() < MAGIC.len() || bytes[..MAGIC.len()] != MAGIC {
        return Err(format!(
            "the {} bytes are not a serialized FMU state of this runtime (they do not start with the magic bytes \"FMU-RTS\\0\")",
            bytes.len()));
    }
    if bytes.len() < HEADER + CHECKSUM {
        return Err(format!("the serialized state is truncated: {} bytes, fewer than its header and checksum", bytes.len()));
    }
    let version = u32::from_le_bytes(bytes[8..12].try_into().expect("4 bytes"));
    if version != VERSION {
        return Err(format!("the serialized state has format version {version}; this FMU reads version {VERSION}"));
    }
    let declared = u64::from_le_bytes(bytes[12..20].try_into().expect("8 bytes"));
    if declared != bytes.len() as u64 {
        return Err(format!(
            "the serialized state is {} bytes long but its header says {declared}: it was truncated or extended",
            bytes.len()));
    }
    let (body, sum) = bytes.split_at(bytes.len() - CHECKSUM);
    let stored = u64::from_le_bytes(sum.try_into().expect("8 bytes"));
    if fnv1a(body) != stored {
        return Err("the checksum of the serialized state does not match its contents: the bytes were changed".into());
    }
    let mut r = Reader { bytes: body, at: HEADER };
    let guid = r.text("the GUID")?;
    let identifier = r.text("the model identifier")?;
    if guid != info.guid || identifier != info.model_identifier {
        return Err(format!(
            "the state was serialized by model \"{identifier}\" (GUID {guid}), not by this FMU \"{}\" (GUID {})",
            info.model_identifier, info.guid));
    }
    let (nr, ni, nb) = info.store_sizes();
    let nx = info.states.len();
    let counts = [r.u32("the Real count")?, r.u32("the Integer count")?, r.u32("the Boolean count")?, r.u32("the state count")?];
    if counts != [nr, ni, nb, nx] {
        return Err(format!(
            "the state holds {} Real, {} Integer, {} Boolean values and {} states; this FMU has {nr}, {ni}, {nb} and {nx}",
            counts[0], counts[1], counts[2], counts[3]));
    }
    let interface = match r.u8("the interface")? {
        0 => Interface::ModelExchange,
        1 => Interface::CoSimulation,
        other => return Err(format!("the interface code {other} is not 0 (Model Exchange) or 1 (Co-Simulation)")),
    };
    let code = r.u8("the state-machine state")?;
    let machine = state_of_code(code).ok_or_else(|| format!("the state-machine state code {code} is not a state"))?;
    if !Call::GetFmuState.allowed_in(interface, machine) {
        return Err(format!("the state-machine state {} is not one in which an FMU state can be taken", machine.name()));
    }
    let integrator = match r.u8("the integrator")? {
        0 => Integrator::Automatic,
        1 => Integrator::RungeKutta,
        2 => Integrator::Implicit,
        other => return Err(format!("the integrator code {other} is not 0, 1 or 2")),
    };
    let flags = r.u8("the flags")?;
    if flags > 0b1_1111 {
        return Err(format!("the flags byte {flags:#04x} has bits other than 0 to 4 set"));
    }
    let event_updates = r.count("the event update count")?;
    let time = r.finite("the time")?;
    let start_time = r.finite("the start time")?;
    let last_successful_time = r.finite("the last successful time")?;
    let stop_time = r.opt("the stop time", Reader::finite)?;
    if let Some(stop) = stop_time.filter(|&stop| stop < start_time) {
        return Err(format!("the stop time {stop} is before the start time {start_time}"));
    }
    let tolerance = r.opt("the tolerance", Reader::tolerance)?;
    let stiff_since = r.opt("the time stiffness was detected", Reader::finite)?;
    let store = Store {
        reals: (0..nr).map(|i| r.f64(&format!("Real value {i}"))).collect::<Check<_>>()?,
        integers: (0..ni).map(|i| Ok(i32::from_le_bytes(r.array(&format!("Integer value {i}"))?))).collect::<Check<_>>()?,
        booleans: (0..nb).map(|i| r.flag(&format!("Boolean value {i}"))).collect::<Check<_>>()?,
        trig: Default::default(),
    };
    check_settable_values(&store, info)?;
    let x = (0..nx).map(|i| r.finite(&format!("continuous state x[{i}]"))).collect::<Check<Vec<f64>>>()?;

    let rtol = r.tolerance("the Dormand-Prince rtol")?;
    let mut dopri5 = Dopri5::new(rtol, r.atol(nx, "the Dormand-Prince atol")?);
    dopri5.follows = crate::solver::scale::follows_magnitude(info);
    dopri5.max_steps = r.step_limit("the Dormand-Prince step limit")?;
    dopri5.next_step = r.opt("the Dormand-Prince next step size", Reader::positive)?;
    dopri5.err_old = r.positive("the Dormand-Prince last error")?;
    dopri5.stiff_steps = r.count("the stiff step count")?;
    dopri5.non_stiff_steps = r.count("the non-stiff step count")?;

    let rtol = r.tolerance("the Rodas rtol")?;
    let mut rodas = Rodas::new(rtol, r.atol(nx, "the Rodas atol")?);
    rodas.follows = crate::solver::scale::follows_magnitude(info);
    rodas.max_steps = r.step_limit("the Rodas step limit")?;
    rodas.next_step = r.opt("the Rodas next step size", Reader::positive)?;
    let accepted = r.flag("the presence byte of the Rodas controller memory")?;
    let (h, err) = (r.f64("the Rodas last accepted step")?, r.f64("the Rodas last accepted error")?);
    rodas.last_accepted = match accepted {
        true if h.is_finite() && h > 0.0 && err.is_finite() && err > 0.0 => Some((h, err)),
        true => return Err(format!("the Rodas controller memory (step {h}, error {err}) is not two positive numbers")),
        false if h.to_bits() == 0 && err.to_bits() == 0 => None,
        false => return Err("the Rodas controller memory is absent but its bytes are not zero".into()),
    };
    rodas.analytic_jacobian = r.flag("the Rodas Jacobian flag")?;
    let n_slopes = r.u32("the number of input derivatives")?;
    let mut input_slopes = Vec::with_capacity(n_slopes.min(nr));
    for i in 0..n_slopes {
        let vr = u32::from_le_bytes(r.array(&format!("the value reference of input derivative {i}"))?);
        let is_input = info.real(vr).is_some_and(|v| v.causality == Causality::Input);
        if !is_input {
            return Err(format!("input derivative {i} names value reference {vr}, which is not a Real input of this FMU"));
        }
        input_slopes.push((vr, r.finite(&format!("input derivative {i}"))?));
    }
    let exact_clock = StepClock {
        reference: r.opt("the exact stepper's reference step", Reader::positive)?,
        lag: r.finite("the exact stepper's lag")?,
        reused: r.u64("the exact stepper's step count")?,
    };
    if r.at != body.len() {
        return Err(format!("{} unexpected bytes follow the last field of the serialized state", body.len() - r.at));
    }
    Ok(FmuState {
        guid: info.guid,
        model_identifier: info.model_identifier,
        interface,
        machine,
        store,
        x,
        time,
        start_time,
        stop_time,
        tolerance,
        last_successful_time,
        inputs_changed: flags & 1 != 0,
        values_stale: flags & 2 != 0,
        exact_continues: flags & 16 != 0,
        integrator,
        stiff_since,
        dopri5,
        rodas,
        terminated: flags & 4 != 0,
        event_iteration: EventIteration { updates: event_updates, pending: flags & 8 != 0 },
        input_slopes,
        exact_clock,
    })
}

/// Parameters and inputs must hold what `fmi2Set*` would have accepted: finite and in range.
/// (Calculated values may be anything a model computed, NaN included.)
fn check_settable_values(store: &Store, info: &ModelInfo) -> Check<()> {
    for v in info.variables.iter().filter(|v| matches!(v.causality, Causality::Parameter | Causality::Input)) {
        let i = v.value_reference as usize;
        match v.ty {
            Type::Real { min, max, .. } => {
                let value = store.reals[i];
                if !value.is_finite() {
                    return Err(format!("the value of \"{}\" is {value}, not a finite number", v.name));
                }
                if min.is_some_and(|lo| value < lo) || max.is_some_and(|hi| value > hi) {
                    return Err(format!("the value {value} of \"{}\" is outside its range", v.name));
                }
            }
            Type::Integer { min, max } => {
                let value = store.integers[i];
                if min.is_some_and(|lo| value < lo) || max.is_some_and(|hi| value > hi) {
                    return Err(format!("the value {value} of \"{}\" is outside its range", v.name));
                }
            }
            Type::Boolean => {}
        }
    }
    Ok(())
}
