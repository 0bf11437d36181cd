//! Finite answers only: the guard that keeps NaN and infinity away from the host.
//!
//! Every Real of the store is scanned whenever the calculated variables are recomputed:
//!
//! - after initialization (`fmi2ExitInitializationMode`, and reads in initialization mode);
//! - after every communication step — the calculated variables are computed right after the
//!   integration instead of at the next read, so that the step itself can fail;
//! - after an `fmi2Set*` that changed a value in initialization mode or between steps, when
//!   the model's [`Model::check`] accepts the new values (a check that fails is reported, as
//!   before, by the next `fmi2DoStep` or `fmi2ExitInitializationMode`: parameters may pass
//!   through inconsistent combinations while a host sets them one by one).
//!
//! A value that is NaN or infinite fails the call and names the variable: `fmi2Error` for a
//! `Set*` or initialization, with everything the call touched restored from a [`Snapshot`]
//! taken before it; `fmi2Discard` for a step, with the state put back where the step began
//! (`fmi2LastSuccessfulTime` is the step's start).
//!
//! Cost on the hot path: one copy of the Reals (`Set*`) or of the state vector (`fmi2DoStep`)
//! into buffers the instance keeps, and one branch-free scan of the Reals' exponent bits (the
//! variable is looked for only when one is not finite); nothing is allocated.

use crate::model::Model;
use crate::slave::{FmiResult, Kind, Slave};
use crate::state_machine::{Call, State};

/// What a rejected call must put back: the Reals (calculated variables included), the state
/// vector, the times and the bookkeeping flags. The buffers are reused from call to call.
#[derive(Debug, Clone, Default)]
pub(crate) struct Snapshot {
    reals: Vec<f64>,
    x: Vec<f64>,
    time: f64,
    last_successful_time: f64,
    inputs_changed: bool,
    values_stale: bool,
    form_valid: bool,
}

/// Whether every value is finite, by a scan without branches the compiler vectorizes: a value
/// is NaN or infinite exactly when its exponent bits are all ones, and then adding one to the
/// exponent field carries into the sign bit, which an OR of all values keeps (integer
/// operations of one cycle each, no chain of floating-point additions).
fn all_finite(values: &[f64]) -> bool {
    const EXPONENT: u64 = 0x7ff0_0000_0000_0000;
    const EXPONENT_ONE: u64 = 1 << 52;
    let carried = values.iter().fold(0u64, |acc, v| acc | ((v.to_bits() & EXPONENT) + EXPONENT_ONE));
    carried >> 63 == 0
}

impl<M: Model> Slave<M> {
    /// The first Real variable whose value is NaN or infinite, with that value.
    pub(crate) fn first_non_finite(&self) -> Option<(&'static str, f64)> {
        if all_finite(&self.store.reals) {
            return None;
        }
        let (vr, &value) = self.store.reals.iter().enumerate().find(|(_, v)| !v.is_finite())?;
        let name = self.index.variable(Kind::Real, vr as u32).map_or("<no variable>", |v| v.name);
        Some((name, value))
    }

    /// Copies what a `Set*` may change (see [`Snapshot`]).
    pub(crate) fn save_snapshot(&mut self) {
        let s = &mut self.snapshot;
        s.reals.clone_from(&self.store.reals);
        s.x.clone_from(&self.x);
        s.time = self.time;
        s.last_successful_time = self.last_successful_time;
        s.inputs_changed = self.inputs_changed;
        s.values_stale = self.values_stale;
        s.form_valid = self.form_valid;
    }

    /// Puts back what [`Slave::save_snapshot`] copied.
    pub(crate) fn restore_snapshot(&mut self) {
        let s = &self.snapshot;
        self.store.reals.clone_from(&s.reals);
        self.x.clone_from(&s.x);
        self.time = s.time;
        self.last_successful_time = s.last_successful_time;
        self.inputs_changed = s.inputs_changed;
        self.values_stale = s.values_stale;
        self.form_valid = s.form_valid;
    }

    /// Copies the state vector at the start of a step.
    pub(crate) fn save_state(&mut self) {
        self.snapshot.x.clone_from(&self.x);
    }

    /// Puts back the state vector saved by [`Slave::save_state`].
    pub(crate) fn restore_state(&mut self) {
        self.x.clone_from(&self.snapshot.x);
    }

    /// After a `Set*` wrote its values (with [`Slave::save_snapshot`] taken before): recomputes
    /// the calculated variables where they are defined and rejects the call, restoring the
    /// snapshot, when one of them is not finite. The caller has already marked the values
    /// changed.
    pub(crate) fn check_values_after_set(&mut self, call: Call) -> FmiResult {
        if !matches!(self.state, State::InitializationMode | State::StepComplete) {
            return Ok(()); // nothing is calculated before initialization
        }
        if self.model.check(&self.store).is_err() {
            return Ok(()); // reported by the call that needs consistent values
        }
        if self.state == State::StepComplete {
            self.inputs_changed = false; // checked: the next step need not check them again
        }
        if self.state == State::InitializationMode {
            // Outputs during initialization follow the initial state of the current values.
            let mut x = vec![0.0; self.x.len()];
            if self.model.initial_state(&self.store, &mut x).is_err() {
                return Ok(()); // reported by fmi2ExitInitializationMode
            }
            self.x = x;
            self.time = self.start_time;
        }
        self.model.calculate_values(&mut self.store, self.time, &self.x);
        if let Some((name, value)) = self.first_non_finite() {
            self.restore_snapshot();
            return Err(self.error(call, format!(
                "rejected: with these values the variable \"{name}\" would be {value}; nothing was changed")));
        }
        if self.state == State::StepComplete {
            self.values_stale = false;
        } else {
            self.time = self.snapshot.time;
            self.last_successful_time = self.snapshot.last_successful_time;
            self.values_stale = false;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::all_finite;

    #[test]
    fn the_scan_finds_every_non_finite_value_at_every_position() {
        for n in 0..11 {
            let mut values: Vec<f64> = (0..n).map(|i| f64::MAX * if i % 2 == 0 { 1.0 } else { -1.0 }).collect();
            assert!(all_finite(&values), "{n} finite values, the largest magnitudes included");
            for i in 0..n {
                for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
                    let keep = values[i];
                    values[i] = bad;
                    assert!(!all_finite(&values), "{bad} at {i} of {n}");
                    values[i] = keep;
                }
            }
        }
        // +∞ and −∞ together must not cancel.
        assert!(!all_finite(&[f64::INFINITY, f64::NEG_INFINITY]));
    }
}
