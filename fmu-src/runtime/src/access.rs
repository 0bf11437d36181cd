//! Reading and writing an instance's variables: `fmi2Get*` and `fmi2Set*` of every type.
//!
//! Every call is checked whole before anything is read or written — the state machine, the
//! lengths, each value reference (an O(1) look-up in the instance's `VariableIndex`), whether
//! the variable may be set in the current state and interface, NaN, infinity and the declared
//! range — so a bad one rejects the call and changes nothing. Reads first bring the calculated
//! variables up to date; a `Set*` that changes a value between steps or in initialization mode
//! recomputes them and is refused when one would be NaN or infinite (`crate::finite`).

use crate::model::Model;
use crate::slave::{FmiResult, Kind, RealAccess, Slave};
use crate::state_machine::{Call, State};
use crate::variables::{Type, Variable};

impl<M: Model> Slave<M> {

    /// Brings the calculated variables up to date before a read.
    pub(crate) fn refresh(&mut self, call: Call) -> FmiResult {
        if !self.values_stale {
            return Ok(());
        }
        if self.state == State::InitializationMode {
            // Outputs during initialization follow the current parameters and inputs.
            let (time, last) = (self.time, self.last_successful_time);
            self.initialize(call)?;
            self.inputs_changed = true; // re-check at exit: values may still change
            self.time = time;
            self.last_successful_time = last;
        } else {
            self.model.calculate_values(&mut self.store, self.time, &self.x);
            if let Some((name, value)) = self.first_non_finite() {
                return Err(self.error(call, format!("the variable {name} is {value}: no finite value at t = {}", self.time)));
            }
        }
        self.values_stale = false;
        Ok(())
    }

    /// Checks the state, the lengths and every value reference before anything is read or
    /// written, so that a bad one rejects the whole call.
    pub(crate) fn check_references(&mut self, call: Call, kind: Kind, vrs: &[u32], n_values: usize) -> FmiResult {
        self.check_state(call)?;
        if vrs.len() != n_values {
            return Err(self.error(call, format!("{} value references but {} values", vrs.len(), n_values)));
        }
        let real = |vr: u32| self.index.real_access.get(vr as usize).is_some_and(|a| a.0 & RealAccess::EXISTS != 0);
        if kind == Kind::Real && vrs.iter().all(|&vr| real(vr)) {
            return Ok(());
        }
        if let Some(&vr) = vrs.iter().find(|&&vr| self.index.variable(kind, vr).is_none()) {
            return Err(self.error(call, format!("no {} variable has value reference {vr}", kind.name())));
        }
        Ok(())
    }

    /// Whether variable `v` may be set in the current state.
    fn settable_now(&self, v: &Variable) -> bool {
        match self.state {
            State::StepComplete | State::EventMode => v.settable_while_stepping(),
            State::ContinuousTimeMode => crate::model_exchange::settable_in_continuous_time_mode(v),
            _ => v.settable_during_initialization(),
        }
    }

    /// Checks that every variable may be set in the current state.
    pub(crate) fn check_settable(&mut self, call: Call, kind: Kind, vrs: &[u32]) -> FmiResult {
        for &vr in vrs {
            let v = self.index.variable(kind, vr).expect("references checked first");
            if !self.settable_now(v) {
                let state = self.state.name();
                return Err(self.error(call, format!(
                    "variable \"{}\" (causality {:?}, variability {:?}) cannot be set in state {state}",
                    v.name, v.causality, v.variability)));
            }
        }
        Ok(())
    }

    /// Records that values changed: parameters and inputs must be checked again, the linear
    /// form rebuilt, calculated variables recomputed.
    pub(crate) fn values_set(&mut self) {
        self.inputs_changed = true;
        self.values_stale = true;
        self.form_valid = false;
    }

    /// The usual `fmi2GetReal`: current values of known references, checked whole, then
    /// copied. False, and nothing written, for any other call ([`Slave::get_real`] takes it).
    /// Cannot panic, so the C ABI runs it without its unwinding guard.
    #[inline]
    pub(crate) fn read_reals(&self, vrs: &[u32], values: &mut [f64]) -> bool {
        let reals = self.store.reals.as_slice();
        let access = &self.index.real_access[..reals.len().min(self.index.real_access.len())];
        let known = |vr: &u32| access.get(*vr as usize).is_some_and(|a| a.0 & RealAccess::EXISTS != 0);
        if self.values_stale || !Call::GetReal.allowed_in(self.interface, self.state) || vrs.len() != values.len() || !vrs.iter().all(known) {
            return false;
        }
        for (value, &vr) in values.iter_mut().zip(vrs) {
            // SAFETY: `known(vr)` held, so `vr < access.len() ≤ reals.len()`.
            *value = unsafe { *reals.get_unchecked(vr as usize) };
        }
        true
    }

    /// `fmi2GetReal`.
    pub fn get_real(&mut self, vrs: &[u32], values: &mut [f64]) -> FmiResult {
        if self.read_reals(vrs, values) {
            return Ok(());
        }
        let call = Call::GetReal;
        self.check_references(call, Kind::Real, vrs, values.len())?;
        self.refresh(call)?;
        for (value, &vr) in values.iter_mut().zip(vrs) {
            *value = self.store.reals[vr as usize];
        }
        Ok(())
    }

    /// Every check of `fmi2SetReal` in one pass, without a message: `Some(unchanged)` when the
    /// call is acceptable, `unchanged` when every value is the one the variable has (then
    /// nothing is to be done: a value the store holds passed these checks when it was set).
    /// The rules are those of [`Slave::check_settable`] and [`Slave::reject_real_values`], read
    /// from the index's table of flags and ranges.
    fn real_values_acceptable(&self, vrs: &[u32], values: &[f64]) -> Option<bool> {
        if !Call::SetReal.allowed_in(self.interface, self.state) || vrs.len() != values.len() {
            return None;
        }
        let settable = match self.state {
            State::StepComplete | State::EventMode => RealAccess::SETTABLE_STEPPING,
            State::ContinuousTimeMode => RealAccess::SETTABLE_CONTINUOUS_TIME,
            _ => RealAccess::SETTABLE_INITIALIZING,
        };
        let mut unchanged = true;
        let reals = self.store.reals.as_slice();
        let access = &self.index.real_access[..reals.len().min(self.index.real_access.len())];
        for (&vr, &value) in vrs.iter().zip(values) {
            let &(flags, min, max) = access.get(vr as usize)?;
            if flags & settable == 0 {
                return None;
            }
            // SAFETY: `access.get(vr)` is `Some`, so `vr < access.len() ≤ reals.len()`.
            if unsafe { *reals.get_unchecked(vr as usize) } == value {
                continue;
            }
            unchanged = false;
            // False for NaN; ±∞ pass the range but not `is_finite`.
            if !(value >= min && value <= max && value.is_finite()) {
                return None;
            }
        }
        Some(unchanged)
    }

    /// Whether `fmi2SetReal` would accept the call and change nothing: every variable may be set
    /// now and already has its value. Cannot panic, so the C ABI runs it without its unwinding
    /// guard and returns at once when it holds.
    #[inline]
    pub(crate) fn reals_unchanged(&self, vrs: &[u32], values: &[f64]) -> bool {
        self.real_values_acceptable(vrs, values) == Some(true)
    }

    /// `fmi2SetReal`. NaN, infinite and out-of-range values reject the whole call. Setting the
    /// values a variable already has changes nothing and costs one comparison each.
    pub fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> FmiResult {
        let call = Call::SetReal;
        match self.real_values_acceptable(vrs, values) {
            Some(true) => return Ok(()),
            Some(false) => {}
            None => self.reject_real_values(call, vrs, values)?,
        }
        self.save_snapshot();
        for (&vr, &value) in vrs.iter().zip(values) {
            self.store.reals[vr as usize] = value;
        }
        self.values_set();
        self.check_values_after_set(call)
    }

    /// The checks of `fmi2SetReal` one by one, failing with the message of the first that
    /// fails (the call was found not acceptable).
    fn reject_real_values(&mut self, call: Call, vrs: &[u32], values: &[f64]) -> FmiResult {
        self.check_references(call, Kind::Real, vrs, values.len())?;
        self.check_settable(call, Kind::Real, vrs)?;
        for (&vr, &value) in vrs.iter().zip(values) {
            let v = self.index.variable(Kind::Real, vr).expect("references checked first");
            if !value.is_finite() {
                return Err(self.error(call, format!("value {value} for \"{}\" is not a finite number", v.name)));
            }
            if let Type::Real { min, max, unit, .. } = v.ty {
                if min.is_some_and(|lo| value < lo) || max.is_some_and(|hi| value > hi) {
                    return Err(self.error(call, format!(
                        "value {} {} for \"{}\" is outside its range [{}, {}]", number(value),
                        unit.unwrap_or(""), v.name, number(min.unwrap_or(f64::NEG_INFINITY)), number(max.unwrap_or(f64::INFINITY)))));
                }
            }
        }
        Ok(())
    }

    /// `fmi2GetInteger`.
    pub fn get_integer(&mut self, vrs: &[u32], values: &mut [i32]) -> FmiResult {
        let call = Call::GetInteger;
        self.check_references(call, Kind::Integer, vrs, values.len())?;
        self.refresh(call)?;
        for (value, &vr) in values.iter_mut().zip(vrs) {
            *value = self.store.integers[vr as usize];
        }
        Ok(())
    }

    /// `fmi2SetInteger`. Out-of-range values reject the whole call.
    pub fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> FmiResult {
        let call = Call::SetInteger;
        self.check_references(call, Kind::Integer, vrs, values.len())?;
        self.check_settable(call, Kind::Integer, vrs)?;
        for (&vr, &value) in vrs.iter().zip(values) {
            let v = self.index.variable(Kind::Integer, vr).expect("references checked first");
            if let Type::Integer { min, max } = v.ty {
                if min.is_some_and(|lo| value < lo) || max.is_some_and(|hi| value > hi) {
                    return Err(self.error(call, format!(
                        "value {value} for \"{}\" is outside its range [{}, {}]",
                        v.name, min.unwrap_or(i32::MIN), max.unwrap_or(i32::MAX))));
                }
            }
        }
        self.save_snapshot();
        let previous: Vec<i32> = vrs.iter().map(|&vr| self.store.integers[vr as usize]).collect();
        for (&vr, &value) in vrs.iter().zip(values) {
            self.store.integers[vr as usize] = value;
        }
        self.values_set();
        self.check_values_after_set(call).inspect_err(|_| {
            for (&vr, &value) in vrs.iter().zip(&previous).rev() {
                self.store.integers[vr as usize] = value;
            }
        })
    }

    /// `fmi2GetBoolean`.
    pub fn get_boolean(&mut self, vrs: &[u32], values: &mut [bool]) -> FmiResult {
        let call = Call::GetBoolean;
        self.check_references(call, Kind::Boolean, vrs, values.len())?;
        self.refresh(call)?;
        for (value, &vr) in values.iter_mut().zip(vrs) {
            *value = self.store.booleans[vr as usize];
        }
        Ok(())
    }

    /// `fmi2SetBoolean`.
    pub fn set_boolean(&mut self, vrs: &[u32], values: &[bool]) -> FmiResult {
        let call = Call::SetBoolean;
        self.check_references(call, Kind::Boolean, vrs, values.len())?;
        self.check_settable(call, Kind::Boolean, vrs)?;
        self.save_snapshot();
        let previous: Vec<bool> = vrs.iter().map(|&vr| self.store.booleans[vr as usize]).collect();
        for (&vr, &value) in vrs.iter().zip(values) {
            self.store.booleans[vr as usize] = value;
        }
        self.values_set();
        self.check_values_after_set(call).inspect_err(|_| {
            for (&vr, &value) in vrs.iter().zip(&previous).rev() {
                self.store.booleans[vr as usize] = value;
            }
        })
    }

    /// `fmi2GetString` / `fmi2SetString`: models on this runtime have no String variables, so
    /// any value reference is unknown.
    pub fn check_strings(&mut self, call: Call, vrs: &[u32]) -> FmiResult {
        self.check_state(call)?;
        match vrs.first() {
            None => Ok(()),
            Some(vr) => Err(self.error(call, format!("no String variable has value reference {vr}"))),
        }
    }
}

/// `x` as a message shows it: plain where that is short, in exponent form for very small and
/// very large magnitudes (Rust's `{}` writes `f64::MIN_POSITIVE` with 300 zeros).
fn number(x: f64) -> String {
    if x != 0.0 && x.is_finite() && !(1e-4..1e16).contains(&x.abs()) {
        format!("{x:e}")
    } else {
        format!("{x}")
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn numbers_in_messages_are_short() {
        assert_eq!(super::number(f64::MIN_POSITIVE), "2.2250738585072014e-308");
        assert_eq!(super::number(300e3), "300000");
        assert_eq!(super::number(0.0), "0");
        assert_eq!(super::number(f64::INFINITY), "inf");
        assert_eq!(super::number(-2.5e20), "-2.5e20");
    }
}
